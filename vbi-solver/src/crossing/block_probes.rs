//! The midspans of a block that covers several spans (a continuous girder, a modal file's
//! deck), recovered together.
//!
//! On such a block every span's midspan sums run over the same modes (all of the block's,
//! `modes per span x spans`) and the same tyres, so recovering the spans one by one walks the
//! block's modal state once per span, with three serial sums each, and locates every tyre in
//! the mesh once per span and influence line. Here the spans lie across the lanes of a chunk
//! (mode-major and node-major tables, four spans to a chunk): one pass over the modes carries
//! every span's sums in registers, and each tyre is located once per instant. Each span's sums
//! are the one-span recovery's ([`MidspanProbes::eval`](super::response::MidspanProbes::eval)),
//! term for term in the same order, so the results are the same to the bit (test
//! `block_probes_equal_the_one_span_recovery`).

// Numeric kernels index parallel arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use crate::bridge::block::NodeIndex;
use crate::bridge::girder::SectionLines;
use crate::crossing::history::Midspan;
use crate::crossing::integrate::State;

/// Spans to a chunk: four `f64`, one AVX register.
const LANES: usize = 4;

/// Chunks whose sums stay in registers through one pass over the modes (three sums a chunk).
const MAX_CHUNKS: usize = 4;

/// One span's part of a block, as its one-span probe holds it.
pub(crate) struct SpanProbe<'a> {
    /// Mode shapes at the midspan.
    pub phi: &'a [f64],
    /// The moment factors of the modes (recovery by mode displacement: no `lines`) or their
    /// inertia-and-damping corrections (by mode acceleration: with `lines`).
    pub moment: &'a [f64],
    /// The section's exact static influence lines, which the tyre forces go through (mode
    /// acceleration); `None` for mode displacement.
    pub lines: Option<&'a SectionLines>,
}

/// Influence lines of the block's midspans at the mesh nodes, node-major across the spans.
#[derive(Clone, Debug)]
struct NodeLines {
    index: Arc<NodeIndex>,
    /// Each span's section, m from the block's start (padding lanes: 0).
    x: Vec<f64>,
    /// Moment lines (without the `max(x - a, 0)` term) and deflection lines: values and
    /// slopes, `[n * width + lane]`.
    mv: Vec<f64>,
    ms: Vec<f64>,
    dv: Vec<f64>,
    ds: Vec<f64>,
}

/// The midspans of one block over several spans.
#[derive(Clone, Debug)]
pub(crate) struct BlockProbes {
    block: usize,
    block_start: f64,
    /// Where the block's modal coordinates start in the state.
    offset: usize,
    /// The spans, in lane order.
    spans: Vec<usize>,
    /// Lanes: the span count rounded up to whole chunks.
    width: usize,
    modes: usize,
    /// Mode-major across the spans, `[j * width + lane]` (padding lanes: 0).
    phi: Vec<f64>,
    moment: Vec<f64>,
    /// Per mode, the block's `2 zeta omega` and `1 / omega^2` (every span's alike).
    twozw: Vec<f64>,
    inv_w2: Vec<f64>,
    /// The exact lines of a recovery by mode acceleration; `None`: by mode displacement.
    lines: Option<NodeLines>,
    /// Whether the CPU runs the AVX2 build.
    wide: bool,
}

impl BlockProbes {
    /// The midspans `spans` (span indices, with their probes) of block `block`, which starts
    /// at `block_start` and whose modal coordinates start at `offset` in the state; `twozw`
    /// and `inv_w2` are the block's per mode. The probes recover by mode acceleration if they
    /// carry `lines` (all of them), by mode displacement if none does.
    pub fn new(
        (block, block_start, offset): (usize, f64, usize),
        spans: &[(usize, SpanProbe<'_>)],
        (twozw, inv_w2): (&[f64], &[f64]),
    ) -> BlockProbes {
        let width = spans.len().next_multiple_of(LANES);
        let modes = twozw.len();
        let mut phi = vec![0.0; modes * width];
        let mut moment = vec![0.0; modes * width];
        for (lane, (_, p)) in spans.iter().enumerate() {
            for j in 0..modes {
                phi[j * width + lane] = p.phi[j];
                moment[j * width + lane] = p.moment[j];
            }
        }
        let lines = spans[0].1.lines.map(|first| {
            let nn = first.nodes.len();
            let mut l = NodeLines {
                index: first.index().clone(),
                x: vec![0.0; width],
                mv: vec![0.0; nn * width],
                ms: vec![0.0; nn * width],
                dv: vec![0.0; nn * width],
                ds: vec![0.0; nn * width],
            };
            for (lane, (_, p)) in spans.iter().enumerate() {
                let s = p
                    .lines
                    .expect("every probe of a block carries lines, or none");
                assert_eq!(
                    s.nodes,
                    l.index.nodes(),
                    "the sections of one girder share its mesh"
                );
                l.x[lane] = s.x;
                let ((mv, ms), (dv, ds)) = (s.moment_nodes(), s.deflection_nodes());
                for n in 0..nn {
                    let o = n * width + lane;
                    (l.mv[o], l.ms[o], l.dv[o], l.ds[o]) = (mv[n], ms[n], dv[n], ds[n]);
                }
            }
            l
        });
        BlockProbes {
            block,
            block_start,
            offset,
            spans: spans.iter().map(|(k, _)| *k).collect(),
            width,
            modes,
            phi,
            moment,
            twozw: twozw.to_vec(),
            inv_w2: inv_w2.to_vec(),
            lines,
            wide: crate::crossing::integrate::cpu_has_avx2(),
        }
    }

    /// The spans it recovers.
    pub fn spans(&self) -> &[usize] {
        &self.spans
    }

    /// Every one of its spans' midspan response in `state`, into `out[span]`.
    pub fn eval(&self, state: &State<'_>, out: &mut [Midspan]) {
        #[cfg(target_arch = "x86_64")]
        if self.wide {
            // SAFETY: `wide` is set only where the CPU has AVX2.
            return unsafe { self.eval_avx2(state, out) };
        }
        self.eval_lanes(state, out);
    }

    /// [`BlockProbes::eval`] compiled for AVX2 (no fused multiply-add: the same results).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn eval_avx2(&self, state: &State<'_>, out: &mut [Midspan]) {
        self.eval_lanes(state, out);
    }

    #[inline(always)]
    fn eval_lanes(&self, state: &State<'_>, out: &mut [Midspan]) {
        let mut lo = 0;
        while lo < self.width {
            let chunks = ((self.width - lo) / LANES).min(MAX_CHUNKS);
            match chunks {
                1 => self.eval_chunks::<1>(lo, state, out),
                2 => self.eval_chunks::<2>(lo, state, out),
                3 => self.eval_chunks::<3>(lo, state, out),
                _ => self.eval_chunks::<MAX_CHUNKS>(lo, state, out),
            }
            lo += chunks * LANES;
        }
    }

    /// The spans of the `C` chunks from lane `lo`.
    #[inline(always)]
    fn eval_chunks<const C: usize>(&self, lo: usize, state: &State<'_>, out: &mut [Midspan]) {
        let (m, o) = (self.modes, self.offset);
        let (eta, etd, eta_dd) = (&state.u[o..o + m], &state.v[o..o + m], &state.a[o..o + m]);
        let mut acc = [[0.0; LANES]; C];
        let mut mo = [[0.0; LANES]; C];
        let mut de = [[0.0; LANES]; C];
        // Per mode, what its moment factor and its shape multiply: mode displacement adds
        // `m eta` and `phi eta` (times one, exactly); mode acceleration `corr inert` and
        // `-phi inert / omega^2` (`de + phi inert (-1/w^2)` is `de - phi inert / w^2` to the
        // bit: negation is exact).
        let displacement = self.lines.is_none();
        for j in 0..m {
            let a = eta_dd[j];
            let (x, z) = match displacement {
                true => (eta[j], 1.0),
                false => (a + self.twozw[j] * etd[j], -self.inv_w2[j]),
            };
            let (phi, f) = (
                self.chunks::<C>(&self.phi, j, lo),
                self.chunks::<C>(&self.moment, j, lo),
            );
            for c in 0..C {
                for l in 0..LANES {
                    acc[c][l] += phi[c][l] * a;
                }
                for l in 0..LANES {
                    mo[c][l] += f[c][l] * x;
                }
                for l in 0..LANES {
                    de[c][l] += phi[c][l] * x * z;
                }
            }
        }
        if let Some(lines) = &self.lines {
            self.add_tyres::<C>(lines, lo, state, (&mut mo, &mut de));
        }
        for c in 0..C {
            for l in 0..LANES {
                if let Some(&k) = self.spans.get(lo + c * LANES + l) {
                    out[k] = Midspan {
                        moment: mo[c][l],
                        deflection: de[c][l],
                        acceleration: acc[c][l],
                    };
                }
            }
        }
    }

    /// Row `j` of a mode-major table, the `C` chunks from lane `lo`.
    #[inline(always)]
    fn chunks<const C: usize>(&self, table: &[f64], j: usize, lo: usize) -> [[f64; LANES]; C] {
        let row = &table[j * self.width + lo..j * self.width + lo + C * LANES];
        std::array::from_fn(|c| std::array::from_fn(|l| row[c * LANES + l]))
    }

    /// The tyre forces on the block through the exact lines, as
    /// [`SectionLines::moment`] and [`SectionLines::deflection`] evaluate them; each tyre
    /// located in the mesh once, by its index.
    #[inline(always)]
    fn add_tyres<const C: usize>(
        &self,
        lines: &NodeLines,
        lo: usize,
        state: &State<'_>,
        (mo, de): (&mut [[f64; LANES]; C], &mut [[f64; LANES]; C]),
    ) {
        let (w, last) = (self.width, *lines.index.nodes().last().unwrap_or(&0.0));
        let x = &lines.x[lo..lo + C * LANES];
        let tyres = state.tyre_block.iter().zip(state.tyre_x);
        for ((&s, &tx), &f) in tyres.zip(state.tyre_forces) {
            if s != self.block {
                continue;
            }
            let a = tx - self.block_start;
            if !(0.0..=last).contains(&a) {
                // Both lines are zero off the girder.
                for c in 0..C {
                    for l in 0..LANES {
                        mo[c][l] += f * 0.0;
                        de[c][l] -= f * 0.0;
                    }
                }
                continue;
            }
            let h = lines.index.locate(a);
            let (n0, n1) = (h.node * w + lo, (h.node + 1) * w + lo);
            let [h0, h1, h2, h3] = h.h;
            for c in 0..C {
                for l in 0..LANES {
                    let i = c * LANES + l;
                    let mv = h0 * lines.mv[n0 + i]
                        + h1 * lines.ms[n0 + i]
                        + h2 * lines.mv[n1 + i]
                        + h3 * lines.ms[n1 + i];
                    let dv = h0 * lines.dv[n0 + i]
                        + h1 * lines.ds[n0 + i]
                        + h2 * lines.dv[n1 + i]
                        + h3 * lines.ds[n1 + i];
                    mo[c][l] += f * (mv - (x[i] - a).max(0.0));
                    de[c][l] -= f * dv;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crossing::integrate::{FastStepper, Newmark, Stepper};
    use crate::crossing::response::{MidspanProbes, StaticMethod};
    use crate::crossing::scenario::{BridgeModel, Scenario};

    #[test]
    fn the_avx2_build_recovers_what_the_portable_one_does() {
        // No fused multiply-add in either build, so the two give the same bits at every
        // instant of a crossing of five continuous spans (a chunk and a lane), both recoveries.
        for method in [StaticMethod::Exact, StaticMethod::Modal] {
            let s = Scenario {
                spans: 5,
                span_length_m: 20.0,
                modes: 2,
                bridge: BridgeModel::Continuous,
                static_method: method,
                ..Default::default()
            };
            let sys = s.system().unwrap();
            let probes = MidspanProbes::new(&sys, method);
            let group = &probes.groups()[0];
            assert_eq!(group.spans(), &[0, 1, 2, 3, 4]);
            let mut st = FastStepper::new(&sys, Newmark::default(), 2e-3).unwrap();
            let (mut wide, mut portable) =
                (vec![Midspan::default(); 5], vec![Midspan::default(); 5]);
            let bits = |m: &[Midspan]| -> Vec<u64> {
                m.iter()
                    .flat_map(|r| [r.moment, r.deflection, r.acceleration].map(f64::to_bits))
                    .collect()
            };
            let mut peak = 0.0f64;
            while st.state().time < sys.duration() {
                st.step().unwrap();
                let state = st.state();
                group.eval(&state, &mut wide);
                group.eval_lanes(&state, &mut portable);
                assert_eq!(bits(&wide), bits(&portable), "step {}", state.step);
                peak = peak.max(wide[2].moment);
            }
            // The B-double's static moment at a 20 m midspan is of order 1e6 N m.
            assert!(peak > 1e5, "the girder was loaded: {peak}");
        }
    }
}
