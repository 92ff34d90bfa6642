//! Responses of a crossing: midspan histories per span, peaks, DAF per span (paper Eq. 44) and
//! VAF (paper Eq. 45).
//!
//! Recovery of the midspan moment and deflection is one explicit choice, [`StaticMethod`], used
//! consistently in the numerator and the denominator of every DAF:
//!
//! - [`StaticMethod::Exact`] (default): the total response by the **mode-acceleration** method
//!   (exact influence line of the instantaneous tyre forces on the span plus the truncated modal
//!   inertia/damping correction), the static response from the exact influence line of the static
//!   axle loads. Few modes give accurate moments; at crawl speed on a smooth road DAF -> 1.
//! - [`StaticMethod::Modal`]: both by plain mode displacement with the retained modes (the
//!   static response is the same truncated series). Consistent, but the moment itself carries
//!   the truncation error (about 0.7 % at 10 modes for the paper's trucks, docs/errata.md).

// Numeric kernels index parallel arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use kane_core::parse::ParseChoiceError;
use serde::{Deserialize, Serialize};

use crate::bridge::block::BlockShape;
use crate::bridge::girder::SectionLines;
use crate::bridge::span::{deflection_influence, moment_influence};
use crate::bridge::viaduct::Statics;
use crate::crossing::block_probes::{BlockProbes, SpanProbe};
use crate::crossing::coupling::CoupledSystem;
pub use crate::crossing::history::{History, Midspan};
use crate::crossing::history::{Layout, Observer, PROGRESS_EVERY, Sample, Unobserved};
use crate::crossing::integrate::{
    FastStepper, IntegrationError, Newmark, State, Stepper, default_dt,
};
use crate::crossing::lane_runs::{Run, Stepping, step_all};
use crate::crossing::static_search::{self, golden};
use crate::crossing::torsion::{SpanTorsion, TorsionPeaks, TwistProbes};
use crate::crossing::traffic::Direction;

/// How moments and deflections are recovered (numerator and denominator alike).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum StaticMethod {
    /// Mode acceleration for the total, exact influence lines for the static response.
    #[default]
    Exact,
    /// Mode displacement with the retained modes for both.
    Modal,
}

impl std::str::FromStr for StaticMethod {
    type Err = ParseChoiceError;

    /// `exact` or `modal`, in any case.
    fn from_str(s: &str) -> Result<StaticMethod, ParseChoiceError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "exact" => Ok(StaticMethod::Exact),
            "modal" => Ok(StaticMethod::Modal),
            _ => Err(ParseChoiceError {
                given: s.to_string(),
                expected: "`exact` or `modal`",
            }),
        }
    }
}

/// The static influence lines a probe adds the tyre forces through.
#[derive(Clone, Debug)]
enum Lines {
    /// Midspan of a simple span starting at global `start`, length `l`: closed forms.
    SimpleMidspan { l: f64, start: f64, inv_48ei: f64 },
    /// A section of a continuous girder (block-local positions).
    Girder(Arc<SectionLines>),
    /// None but the modal series: the probe recovers by mode displacement.
    ModalSeries,
}

/// Precomputed midspan factors of one span.
#[derive(Clone, Debug)]
struct Probe {
    /// The block the span belongs to, and the start of that block.
    block: usize,
    block_start: f64,
    phi: Vec<f64>,
    mfac: Vec<f64>,
    corr: Vec<f64>,
    twozw: Vec<f64>,
    inv_w2: Vec<f64>,
    lines: Lines,
}

/// Evaluates midspan responses of every span from a [`State`].
#[derive(Clone, Debug)]
pub struct MidspanProbes {
    probes: Vec<Probe>,
    method: StaticMethod,
    offs: Vec<usize>,
    /// The blocks over several spans, whose midspans are recovered together.
    groups: Vec<BlockProbes>,
    /// Per span, whether one of `groups` recovers it.
    grouped: Vec<bool>,
}

/// The node of `nodes` at `x` (a midspan of a girder mesh, which has one there).
fn node_at(nodes: &[f64], x: f64) -> usize {
    let k = nodes.partition_point(|&p| p < x);
    if k > 0 && (x - nodes[k - 1]).abs() < (nodes.get(k).copied().unwrap_or(f64::MAX) - x).abs() {
        k - 1
    } else {
        k.min(nodes.len() - 1)
    }
}

/// The blocks of `sys` over several spans, each with its spans' `probes` laid out to be
/// recovered together, and per span whether one of them recovers it.
fn block_groups(
    sys: &CoupledSystem,
    probes: &[Probe],
    offs: &[usize],
    method: StaticMethod,
) -> (Vec<BlockProbes>, Vec<bool>) {
    let via = &sys.viaduct;
    let mut grouped = vec![false; probes.len()];
    let groups = (0..via.blocks.len())
        .filter(|&b| via.blocks[b].spans.len() > 1)
        .map(|b| {
            let spans: Vec<(usize, SpanProbe<'_>)> = via.blocks[b]
                .spans
                .clone()
                .map(|k| {
                    grouped[k] = true;
                    let p = &probes[k];
                    let probe = match (&p.lines, method) {
                        (Lines::Girder(g), StaticMethod::Exact) => SpanProbe {
                            phi: &p.phi,
                            moment: &p.corr,
                            lines: Some(&**g),
                        },
                        _ => SpanProbe {
                            phi: &p.phi,
                            moment: &p.mfac,
                            lines: None,
                        },
                    };
                    (k, probe)
                })
                .collect();
            let first = &probes[spans[0].0];
            let at = (b, first.block_start, offs[b]);
            BlockProbes::new(at, &spans, (&first.twozw, &first.inv_w2))
        })
        .collect();
    (groups, grouped)
}

impl MidspanProbes {
    /// Probes at the midspan of every span of `sys`.
    pub fn new(sys: &CoupledSystem, method: StaticMethod) -> MidspanProbes {
        let via = &sys.viaduct;
        let probes = (0..via.len())
            .map(|k| {
                let b = via.block_of_span(k);
                let blk = &via.blocks[b];
                let l = via.span_length(k);
                // The midspan, local to the block.
                let x = via.supports[k] - blk.start + l / 2.0;
                let twozw = (0..blk.modes())
                    .map(|j| 2.0 * blk.zeta[j] * blk.omega[j])
                    .collect();
                let inv_w2: Vec<f64> = blk.omega.iter().map(|w| 1.0 / (w * w)).collect();
                match (&blk.shape, &via.statics) {
                    (BlockShape::Sine(s), _) => Probe {
                        block: b,
                        block_start: blk.start,
                        phi: s.shapes(x),
                        mfac: s.moment_factors(x),
                        corr: s.moment_correction_factors(x),
                        twozw,
                        inv_w2,
                        lines: Lines::SimpleMidspan {
                            l: s.length(),
                            start: via.supports[k],
                            inv_48ei: 1.0 / (48.0 * s.span.flexural_rigidity),
                        },
                    },
                    (BlockShape::Sampled(_), statics) => {
                        let mfac = blk.moment_factors(x);
                        let corr = mfac.iter().zip(&inv_w2).map(|(m, i)| -m * i).collect();
                        let lines = match statics {
                            Statics::Girder(g) => Lines::Girder(g.section(node_at(&g.nodes, x))),
                            _ => Lines::ModalSeries,
                        };
                        Probe {
                            block: b,
                            block_start: blk.start,
                            phi: blk.shapes(x),
                            mfac,
                            corr,
                            twozw,
                            inv_w2,
                            lines,
                        }
                    }
                }
            })
            .collect::<Vec<Probe>>();
        let offs: Vec<usize> = (0..via.blocks.len()).map(|k| sys.block_offset(k)).collect();
        let (groups, grouped) = block_groups(sys, &probes, &offs, method);
        MidspanProbes {
            probes,
            method,
            offs,
            groups,
            grouped,
        }
    }

    /// Midspan response of every span in `state` into `out` (one per span): what
    /// [`MidspanProbes::eval`] gives for an active span, zero for an inactive one. The spans
    /// of a block over several are recovered together (`block_probes`), the others one by one.
    pub fn eval_all(&self, state: &State<'_>, out: &mut [Midspan]) {
        self.eval_groups(state, out);
        for (k, o) in out.iter_mut().enumerate() {
            *o = match state.span_active[k] {
                true => self.response(k, state, o),
                false => Midspan::default(),
            };
        }
    }

    /// The spans of the blocks over several, recovered together into `out` (one per span);
    /// the other spans' entries are left as they are. With [`MidspanProbes::response`], for a
    /// caller that visits the spans itself.
    pub fn eval_groups(&self, state: &State<'_>, out: &mut [Midspan]) {
        for g in &self.groups {
            if g.spans().iter().any(|&k| state.span_active[k]) {
                g.eval(state, out);
            }
        }
    }

    /// Active span `k`'s response in `state`, given `grouped`, what
    /// [`MidspanProbes::eval_groups`] recovered for it at this instant.
    #[inline]
    pub fn response(&self, k: usize, state: &State<'_>, grouped: &Midspan) -> Midspan {
        match self.grouped[k] {
            true => *grouped,
            false => self.eval(k, state),
        }
    }

    /// The blocks over several spans, recovered together.
    #[cfg(test)]
    pub(crate) fn groups(&self) -> &[BlockProbes] {
        &self.groups
    }

    /// The block whose modes give span `k`'s response.
    pub fn block(&self, k: usize) -> usize {
        self.probes[k].block
    }

    /// Bounds on the future midspan moment, downward deflection and acceleration magnitude of
    /// span `k` while its block carries no load (see [`run`]).
    pub fn free_bounds(&self, k: usize, state: &State<'_>) -> (f64, f64, f64) {
        let p = &self.probes[k];
        let o = self.offs[p.block];
        let (mut mb, mut yb, mut ab) = (0.0, 0.0, 0.0);
        for j in 0..p.phi.len() {
            let (e, ed) = (state.u[o + j], state.v[o + j]);
            let a = (e * e + ed * ed * p.inv_w2[j]).sqrt();
            mb += p.mfac[j].abs() * a;
            yb += p.phi[j].abs() * a;
            ab += p.phi[j].abs() * a / p.inv_w2[j]
                + p.phi[j].abs() * p.twozw[j] * a / p.inv_w2[j].sqrt();
        }
        (mb, yb, ab)
    }

    /// Midspan response of span `k` in `state`.
    pub fn eval(&self, k: usize, state: &State<'_>) -> Midspan {
        let p = &self.probes[k];
        let o = self.offs[p.block];
        let m = p.phi.len();
        let (eta, etd, eta_dd) = (&state.u[o..o + m], &state.v[o..o + m], &state.a[o..o + m]);
        // One pass over the modes, each sum with its own accumulator (no bounds checks).
        let (mut acc, mut mo, mut de) = (0.0, 0.0, 0.0);
        let modal = matches!(p.lines, Lines::ModalSeries);
        match self.method {
            StaticMethod::Modal => {
                for (((phi, mf), e), a) in p.phi.iter().zip(&p.mfac).zip(eta).zip(eta_dd) {
                    acc += phi * a;
                    mo += mf * e;
                    de += phi * e;
                }
            }
            StaticMethod::Exact if modal => {
                for (((phi, mf), e), a) in p.phi.iter().zip(&p.mfac).zip(eta).zip(eta_dd) {
                    acc += phi * a;
                    mo += mf * e;
                    de += phi * e;
                }
            }
            StaticMethod::Exact => {
                let modes = p.phi.iter().zip(&p.corr).zip(&p.twozw).zip(&p.inv_w2);
                for ((((phi, corr), tzw), iw2), (v, a)) in modes.zip(etd.iter().zip(eta_dd)) {
                    let inert = a + tzw * v;
                    acc += phi * a;
                    mo += corr * inert;
                    de -= phi * inert * iw2;
                }
                let tyres = state.tyre_block.iter().zip(state.tyre_x);
                match &p.lines {
                    Lines::SimpleMidspan { l, start, inv_48ei } => {
                        for ((&s, &x), &f) in tyres.zip(state.tyre_forces) {
                            if s == p.block {
                                // Midspan influence lines (docs/closed-forms.md) with
                                // b = min(a, L - a): M = b/2, w = b (3 L^2 - 4 b^2) / (48 EI);
                                // no division per step.
                                let a = x - start;
                                let b = a.min(l - a).max(0.0);
                                mo += f * 0.5 * b;
                                de -= f * b * (3.0 * l * l - 4.0 * b * b) * inv_48ei;
                            }
                        }
                    }
                    Lines::Girder(lines) => {
                        for ((&s, &x), &f) in tyres.zip(state.tyre_forces) {
                            if s == p.block {
                                let a = x - p.block_start;
                                mo += f * lines.moment(a);
                                de -= f * lines.deflection(a);
                            }
                        }
                    }
                    Lines::ModalSeries => unreachable!("recovered by mode displacement above"),
                }
            }
        }
        Midspan {
            moment: mo,
            deflection: de,
            acceleration: acc,
        }
    }
}

/// Largest static midspan moment (N m) and downward deflection (m) of span `k` under the static
/// axle loads of the vehicle driven across the bridge, by the chosen recovery: the static
/// response of the same loads, on whatever bridge model (exact influence lines of a simple
/// span or of a continuous girder; the modal series of a modal file). A simple span's exact
/// moment is piecewise linear in the vehicle position, so its maximum is at a breakpoint (a
/// tyre at a support or at midspan), searched exactly; everything else is maximized by a scan
/// (4000 positions over the block) refined by golden section.
pub fn static_peaks(sys: &CoupledSystem, k: usize, method: StaticMethod) -> (f64, f64) {
    let via = &sys.viaduct;
    let b = via.block_of_span(k);
    let blk = &via.blocks[b];
    // The influence lines of the section at a position relative to the block's start and a
    // lateral position (which only a modal file's wheel tracks see).
    type Line = Box<dyn Fn(f64, f64) -> f64>;
    let lb = blk.length();
    let x = via.supports[k] - blk.start + via.span_length(k) / 2.0;
    let (mi, di): (Line, Line) = match (&blk.shape, method, &via.statics) {
        (BlockShape::Sine(span), StaticMethod::Exact, _) => {
            let (l, ei) = (span.length(), span.span.flexural_rigidity);
            (
                Box::new(move |a, _| moment_influence(l, l / 2.0, a)),
                Box::new(move |a, _| deflection_influence(l, ei, l / 2.0, a)),
            )
        }
        (BlockShape::Sine(span), StaticMethod::Modal, _) => {
            let l = span.length();
            let s1 = span.clone();
            let s2 = span.clone();
            (
                Box::new(move |a, _| {
                    if (0.0..=l).contains(&a) {
                        s1.moment_influence_modal(l / 2.0, a)
                    } else {
                        0.0
                    }
                }),
                Box::new(move |a, _| {
                    if (0.0..=l).contains(&a) {
                        s2.deflection_influence_modal(l / 2.0, a)
                    } else {
                        0.0
                    }
                }),
            )
        }
        (BlockShape::Sampled(_), StaticMethod::Exact, Statics::Girder(g)) => {
            let lines = g.section(node_at(&g.nodes, x));
            let l2 = lines.clone();
            (
                Box::new(move |a, _| lines.moment(a)),
                Box::new(move |a, _| l2.deflection(a)),
            )
        }
        (BlockShape::Sampled(_), _, _) => {
            // The static limit of the modal series: -sum_j m_j(x) phi_j(a) / omega_j^2 and
            // sum_j phi_j(x) phi_j(a) / omega_j^2.
            let inv_w2: Vec<f64> = blk.omega.iter().map(|w| 1.0 / (w * w)).collect();
            let mfac: Vec<f64> = blk
                .moment_factors(x)
                .iter()
                .zip(&inv_w2)
                .map(|(m, i)| m * i)
                .collect();
            let phix: Vec<f64> = blk
                .shapes(x)
                .iter()
                .zip(&inv_w2)
                .map(|(p, i)| p * i)
                .collect();
            let (b1, b2) = (blk.clone(), blk.clone());
            let at = |b: &crate::bridge::block::ModalBlock, a: f64, y: f64| {
                let mut v = vec![0.0; b.modes()];
                b.shapes_at(a, y, &mut v);
                v
            };
            (
                Box::new(move |a, y| -crate::bridge::span::dot(&at(&b1, a, y), &mfac)),
                Box::new(move |a, y| crate::bridge::span::dot(&at(&b2, a, y), &phix)),
            )
        }
    };
    // Breakpoints of the lines: the supports of the block and the section.
    let mut breaks: Vec<f64> = blk
        .spans
        .clone()
        .map(|s| via.supports[s] - blk.start)
        .chain([x, lb])
        .collect();
    if blk.spans.len() == 1 {
        breaks = vec![0.0, lb / 2.0, lb];
    }
    let exact = method == StaticMethod::Exact && blk.sine_model().is_some();
    let lines = (&*mi, &*di);
    if sys.traffic.len() != 1 {
        return traffic_peaks(sys, blk.start, lb, &breaks, lines, exact);
    }
    let peaks = || one_vehicle_peaks(sys, blk.start, lb, &breaks, lines, exact);
    match (&blk.shape, method, &via.statics) {
        // A girder's exact lines: their scan is the costly one, and the girder's other crossings
        // with this vehicle (other speeds, hogs, roads) ask for the same peaks again.
        (BlockShape::Sampled(_), StaticMethod::Exact, Statics::Girder(g)) => {
            let mut key = vec![node_at(&g.nodes, x) as u64];
            key.extend(one_vehicle_key(sys, blk.start, lb, &breaks, exact));
            g.peaks(key, peaks)
        }
        _ => peaks(),
    }
}

/// The front positions, relative to the block's start, that one vehicle reaches over its run:
/// unbounded on the side it comes from when it starts before the block, and on the side it
/// leaves by unless it stops.
fn one_vehicle_reach(sys: &CoupledSystem, block_start: f64, lb: f64) -> (f64, f64) {
    let m = &sys.traffic.members[0];
    let (x0, x1) = (m.motion.front(0.0), m.motion.front(m.end_time));
    let stops = m.motion.stop_time().is_some_and(|t| t < m.end_time);
    match m.motion.direction {
        Direction::Forward => (
            if x0 <= block_start {
                f64::NEG_INFINITY
            } else {
                x0 - block_start
            },
            if stops {
                x1 - block_start
            } else {
                f64::INFINITY
            },
        ),
        Direction::Backward => (
            if stops {
                x1 - block_start
            } else {
                f64::NEG_INFINITY
            },
            if x0 >= block_start + lb {
                f64::INFINITY
            } else {
                x0 - block_start
            },
        ),
    }
}

/// The bits of every input of [`one_vehicle_peaks`] but its lines: the block's length and
/// breakpoints, the reach of the run ([`one_vehicle_reach`]: a crossing that enters and
/// leaves the block has the same reach at every speed), the vehicle's length and direction,
/// each tyre's static load, offset and lateral position, and whether the breakpoints are exact.
fn one_vehicle_key(
    sys: &CoupledSystem,
    block_start: f64,
    lb: f64,
    breaks: &[f64],
    exact: bool,
) -> Vec<u64> {
    let m = &sys.traffic.members[0];
    let (r0, r1) = one_vehicle_reach(sys, block_start, lb);
    let forward = matches!(m.motion.direction, Direction::Forward);
    let mut key = vec![
        lb.to_bits(),
        breaks.len() as u64,
        r0.to_bits(),
        r1.to_bits(),
        m.length.to_bits(),
        u64::from(forward),
        u64::from(exact),
    ];
    key.extend(breaks.iter().map(|b| b.to_bits()));
    for (i, c) in sys.vehicle.tyres.iter().enumerate() {
        key.extend([
            c.static_load_n.to_bits(),
            c.offset_m.to_bits(),
            sys.tyre_lateral(i).to_bits(),
        ]);
    }
    key
}

/// A section's static influence line at a position along its block and a lateral position.
type InfluenceLine = dyn Fn(f64, f64) -> f64;

/// [`static_peaks`] of one vehicle: the largest static response over the positions `X` of its
/// front axle (relative to the block's start) that it reaches over the run. Tyre `i` stands at
/// `X - offset_i` driving forward, `X + offset_i` backward.
fn one_vehicle_peaks(
    sys: &CoupledSystem,
    block_start: f64,
    lb: f64,
    breaks: &[f64],
    (mi, di): (&InfluenceLine, &InfluenceLine),
    exact: bool,
) -> (f64, f64) {
    let tyres = &sys.vehicle.tyres;
    let m = &sys.traffic.members[0];
    let sign = match m.motion.direction {
        Direction::Forward => 1.0,
        Direction::Backward => -1.0,
    };
    let (r0, r1) = one_vehicle_reach(sys, block_start, lb);
    let total = |f: &dyn Fn(f64, f64) -> f64, x: f64| -> f64 {
        tyres
            .iter()
            .enumerate()
            .map(|(i, c)| c.static_load_n * f(x - sign * c.offset_m, sys.tyre_lateral(i)))
            .sum()
    };
    let max_off = m.length;
    // 4000 positions over the block: 7 mm on a 28 m span, 0.1 m on 15 continuous ones, where
    // the lines are smooth between the breakpoints (searched exactly) and the golden section
    // refines the best.
    let scan = 4000;
    let maximize = |f: &dyn Fn(f64, f64) -> f64, exact_breaks: bool| -> f64 {
        let mut best = (0.0f64, f64::NEG_INFINITY);
        let mut consider = |x: f64| {
            if x < r0 || x > r1 {
                return;
            }
            let v = total(f, x);
            if v > best.1 {
                best = (x, v);
            }
        };
        for c in tyres {
            for &b in breaks {
                consider(b + sign * c.offset_m);
            }
        }
        // Where it starts on the block or stops on it.
        for x in [r0, r1] {
            if x.is_finite() {
                consider(x);
            }
        }
        if exact_breaks {
            return best.1.max(0.0);
        }
        let n = scan;
        let (lo, hi) = match m.motion.direction {
            Direction::Forward => (0.0, lb + max_off),
            Direction::Backward => (-max_off, lb),
        };
        let (lo, hi) = (lo.max(r0), hi.min(r1));
        if lo >= hi {
            return best.1.max(0.0);
        }
        for i in 0..=n {
            consider(lo + (hi - lo) * i as f64 / n as f64);
        }
        // Golden-section refinement around the best point.
        let h = (hi - lo) / n as f64;
        let bracket = ((best.0 - h).max(r0), (best.0 + h).min(r1));
        golden(&|x| total(f, x), bracket, best.1)
    };
    (maximize(mi, exact), maximize(di, false))
}

/// [`static_peaks`] of traffic: the largest static response over the run's time, every
/// vehicle's static loads at its positions at each instant, at the instants of
/// [`static_search::instants`] (exact for a simple span's moment under vehicles at constant
/// speed, where the response is piecewise linear in time between a tyre's passes of the
/// breakpoints).
fn traffic_peaks(
    sys: &CoupledSystem,
    block_start: f64,
    lb: f64,
    breaks: &[f64],
    (mi, di): (&InfluenceLine, &InfluenceLine),
    exact: bool,
) -> (f64, f64) {
    let tyres = &sys.vehicle.tyres;
    let total = |f: &InfluenceLine, t: f64| -> f64 {
        let mut sum = 0.0;
        for (i, c) in tyres.iter().enumerate() {
            let x = sys.tyre_position(i, t) - block_start;
            sum += c.static_load_n * f(x, sys.tyre_lateral(i));
        }
        sum
    };
    let global: Vec<f64> = breaks.iter().map(|b| block_start + b).collect();
    let lines = |piecewise_linear| static_search::Lines {
        region: (block_start, block_start + lb),
        breaks: &global,
        jumps: false,
        piecewise_linear,
    };
    let peak = |f: &InfluenceLine, piecewise_linear| {
        static_search::instants(sys, lines(piecewise_linear))
            .max(&|t| total(f, t))
            .max(0.0)
    };
    (peak(mi, exact), peak(di, false))
}

/// Peaks and amplification of one span.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpanResult {
    /// Span index, 1-based.
    pub index: usize,
    /// Dynamic amplification of the midspan moment (max total / max static).
    pub daf: f64,
    /// Dynamic amplification of the midspan deflection (max downward total / max static).
    pub daf_deflection: f64,
    /// Largest total midspan moment over the traverse, N m.
    pub max_total_moment_nm: f64,
    /// Largest static midspan moment, N m.
    pub max_static_moment_nm: f64,
    /// Largest downward total midspan deflection, m.
    pub max_total_deflection_m: f64,
    /// Largest static downward midspan deflection, m.
    pub max_static_deflection_m: f64,
    /// Largest midspan acceleration magnitude, m/s^2. Serialized with its unit suffix, as
    /// every other field and the sweep CSV's column; documents written before read back.
    #[serde(rename = "max_abs_acceleration_ms2", alias = "max_abs_acceleration")]
    pub max_abs_acceleration: f64,
}

impl SpanResult {
    /// Span `index`'s result from its peaks `(moment, downward deflection, |acceleration|)`
    /// and its static peaks `(moment, deflection)`.
    pub fn from_peaks(index: usize, (mm, my, ma): (f64, f64, f64), (ms, ys): (f64, f64)) -> Self {
        SpanResult {
            index,
            daf: mm / ms,
            daf_deflection: my / ys,
            max_total_moment_nm: mm,
            max_static_moment_nm: ms,
            max_total_deflection_m: my,
            max_static_deflection_m: ys,
            max_abs_acceleration: ma,
        }
    }
}

/// Options of a crossing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CrossingOptions {
    /// Time step, s; `None` for [`default_dt`].
    pub dt: Option<f64>,
    /// Newmark parameters.
    pub newmark: Newmark,
    /// Moment and deflection recovery.
    pub static_method: StaticMethod,
    /// Keep full time histories.
    pub history: bool,
}

impl Default for CrossingOptions {
    fn default() -> Self {
        CrossingOptions {
            dt: None,
            newmark: Newmark::default(),
            static_method: StaticMethod::Exact,
            history: false,
        }
    }
}

/// The least and largest force of one tyre on the road over a crossing (static load plus
/// dynamic part), and whether it lifted off.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TyreForces {
    /// The vehicle's name.
    pub vehicle: String,
    /// The vehicle's place in the traffic (1-based), when there are several vehicles.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle_index: Option<usize>,
    /// The tyre's axle.
    pub axle: String,
    /// Its static load, N.
    pub static_load_n: f64,
    /// Least total force, N (compression positive).
    pub min_force_n: f64,
    /// Largest total force, N.
    pub max_force_n: f64,
    /// Whether the force became tensile: the linear model then holds the tyre glued to the
    /// road, which a real tyre is not, so the response after that instant is not physical.
    /// Always false with separating tyres (`Contact::Separating`), which leave the road.
    pub lift_off: bool,
    /// With separating tyres, the time the tyre spent in the air over the run, s (its leaving
    /// and landing located inside their steps); `None` with glued ones.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_in_air_s: Option<f64>,
}

/// Every tyre's [`TyreForces`] of a crossing of `sys` from its least and largest force
/// (`min`, `max`, N, the vehicle's tyre order) and, with separating tyres, its time in the air
/// (`air`). One place decides what a lift-off is, for a crossing run alone and for one
/// composed from superposed components or branched off a longer viaduct.
pub(crate) fn tyre_forces(
    sys: &CoupledSystem,
    min: &[f64],
    max: &[f64],
    air: Option<&[f64]>,
) -> Vec<TyreForces> {
    let separating = sys.contact == crate::crossing::coupling::Contact::Separating;
    (sys.vehicle.tyres.iter().enumerate())
        .map(|(i, c)| TyreForces {
            vehicle: sys.traffic.member_of(i).name.clone(),
            vehicle_index: (sys.traffic.len() > 1).then(|| sys.traffic.tyre_member[i] + 1),
            axle: c.axle.clone(),
            static_load_n: c.static_load_n,
            min_force_n: min[i],
            max_force_n: max[i],
            lift_off: !separating && min[i] < 0.0,
            time_in_air_s: separating
                .then(|| air.expect("a run of separating tyres reports its time in the air")[i]),
        })
        .collect()
}

/// Result of a crossing.
#[derive(Clone, Debug)]
pub struct Crossing {
    /// Per-span peaks and DAF, in driving order.
    pub span_results: Vec<SpanResult>,
    /// Time step used, s.
    pub dt: f64,
    /// Number of steps.
    pub steps: usize,
    /// Least and largest force of every tyre, the vehicle's tyre order.
    pub tyres: Vec<TyreForces>,
    /// Per span, the torsional results (twist, edge girders) where the bridge twists or has
    /// `deck_girders`; empty otherwise.
    pub torsion: Vec<SpanTorsion>,
    /// Histories when requested ([`CrossingOptions::history`] with [`cross`] or [`run`]).
    pub history: Option<History>,
}

impl Crossing {
    /// Largest DAF over the spans.
    pub fn max_daf(&self) -> f64 {
        self.span_results
            .iter()
            .map(|s| s.daf)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The tyres that lifted off.
    pub fn lifted_tyres(&self) -> impl Iterator<Item = &TyreForces> {
        self.tyres.iter().filter(|t| t.lift_off)
    }
}

/// Viaduct amplification factor (paper Eq. 45): the largest span DAF over the DAF of the
/// equivalent single span.
pub fn vaf(viaduct: &Crossing, single_span_daf: f64) -> f64 {
    viaduct.max_daf() / single_span_daf
}

/// Why an observed crossing ([`cross_observed`]) stopped.
#[derive(Debug, thiserror::Error)]
pub enum CrossError {
    /// The integration failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// The observer could not take a sample (writing the history).
    #[error("writing the time history")]
    History(#[source] std::io::Error),
}

/// Drive the vehicle across with the `FastStepper` and collect peaks (and histories).
pub fn cross(sys: &CoupledSystem, opts: &CrossingOptions) -> Result<Crossing, IntegrationError> {
    let dt = opts.dt.unwrap_or_else(|| default_dt(sys));
    let mut stepper = FastStepper::new(sys, opts.newmark, dt)?;
    run(sys, &mut stepper, opts)
}

/// Crossings of several systems: those a [`Lockstep`](crate::crossing::integrate::Lockstep)
/// lane takes ([`FastStepper::lockstep_ready`]) stepped together, four at a time, the others
/// one at a time as [`cross`] runs them; the results in the order of `cases`. A lane is its own
/// crossing's `FastStepper` and records it as [`cross`] does, so every result is bit for bit the
/// one [`cross`] gives (the test `lockstep_crossings_are_the_crossings_run_alone`), and does not
/// depend on which crossings share the lanes.
pub fn cross_lockstep(
    cases: &[(&CoupledSystem, &CrossingOptions)],
) -> Vec<Result<Crossing, IntegrationError>> {
    /// A crossing in the lanes: its case, time step and steps, and what it has recorded.
    struct Laned<'a> {
        case: usize,
        dt: f64,
        steps: usize,
        rec: Recorder<'a>,
    }
    let mut out: Vec<Option<Result<Crossing, IntegrationError>>> =
        (0..cases.len()).map(|_| None).collect();
    let mut runs = Vec::new();
    for (case, &(sys, opts)) in cases.iter().enumerate() {
        let dt = opts.dt.unwrap_or_else(|| default_dt(sys));
        match FastStepper::new(sys, opts.newmark, dt) {
            Err(e) => out[case] = Some(Err(e)),
            Ok(f) if !opts.history && f.lockstep_ready() => {
                let mut rec = Recorder::new(sys, opts.static_method, false, None);
                rec.record(&f.state(), &mut Unobserved)
                    .expect("an unobserved record");
                let steps = (sys.duration() / dt).ceil() as usize;
                runs.push(Run {
                    stepper: f,
                    end: steps,
                    tag: Laned {
                        case,
                        dt,
                        steps,
                        rec,
                    },
                });
            }
            Ok(mut f) => out[case] = Some(run(sys, &mut f, opts)),
        }
    }
    // As `drive` records a run without histories: every instant, and spans retired.
    let mut to_retire = Vec::new();
    let mut watch = |t: &mut Laned<'_>, f: &mut FastStepper<'_>, _: &mut Vec<_>| {
        let st = f.state();
        t.rec
            .record(&st, &mut Unobserved)
            .expect("an unobserved record");
        t.rec.retirements(&st, &mut to_retire);
        for b in to_retire.drain(..) {
            f.retire_block(b);
        }
        Ok(())
    };
    for (t, r) in step_all(runs, Stepping::Lanes, &mut watch) {
        let (sys, opts) = cases[t.case];
        let statics = span_statics(sys, opts.static_method);
        // Lanes take glued tyres only, which report no time in the air.
        out[t.case] = Some(r.map(|()| t.rec.finish(&statics, t.dt, t.steps, None)));
    }
    out.into_iter()
        .map(|r| r.expect("every case was crossed"))
        .collect()
}

/// [`cross`] watched by `obs` (histories streamed to it, progress), without in-memory
/// histories whatever [`CrossingOptions::history`] says.
pub fn cross_observed(
    sys: &CoupledSystem,
    opts: &CrossingOptions,
    obs: &mut dyn Observer,
) -> Result<Crossing, CrossError> {
    let dt = opts.dt.unwrap_or_else(|| default_dt(sys));
    let mut stepper = FastStepper::new(sys, opts.newmark, dt)?;
    run_observed(sys, &mut stepper, opts.static_method, obs)
}

/// Drive any [`Stepper`] to the end of the run and collect peaks (and, with
/// [`CrossingOptions::history`], histories in memory).
pub fn run(
    sys: &CoupledSystem,
    stepper: &mut dyn Stepper,
    opts: &CrossingOptions,
) -> Result<Crossing, IntegrationError> {
    let unwrap = |r: Result<Crossing, CrossError>| {
        r.map_err(|e| match e {
            CrossError::Integration(e) => e,
            // Neither observer below ever fails to take a sample.
            CrossError::History(e) => unreachable!("in-memory history: {e}"),
        })
    };
    if opts.history {
        let mut h = History::default();
        let mut c = unwrap(run_observed(sys, stepper, opts.static_method, &mut h))?;
        c.history = Some(h);
        Ok(c)
    } else {
        unwrap(run_observed(
            sys,
            stepper,
            opts.static_method,
            &mut Unobserved,
        ))
    }
}

/// Drive any [`Stepper`] to the end of the run, collect peaks and tyre force extremes, and
/// hand every instant to `obs` if it [`Observer::records`].
pub fn run_observed(
    sys: &CoupledSystem,
    stepper: &mut dyn Stepper,
    static_method: StaticMethod,
    obs: &mut dyn Observer,
) -> Result<Crossing, CrossError> {
    drive(sys, stepper, static_method, obs, Share::default())
}

/// The peaks a run has recorded so far: per span the largest midspan moment, downward
/// deflection and acceleration magnitude, per tyre the least and largest force.
#[derive(Clone, Debug, PartialEq)]
pub struct Peaks {
    /// Per span, N m.
    pub moment: Vec<f64>,
    /// Per span, m (downward positive).
    pub deflection: Vec<f64>,
    /// Per span, m/s^2.
    pub acceleration: Vec<f64>,
    /// Per tyre, N.
    pub force_min: Vec<f64>,
    /// Per tyre, N.
    pub force_max: Vec<f64>,
    /// The torsional peaks, where the crossing records them.
    pub torsion: Option<TorsionPeaks>,
}

impl Peaks {
    /// Nothing recorded yet, for `spans` spans and `tyres` tyres.
    fn none(spans: usize, tyres: usize) -> Peaks {
        Peaks {
            moment: vec![f64::NEG_INFINITY; spans],
            deflection: vec![f64::NEG_INFINITY; spans],
            acceleration: vec![0.0; spans],
            force_min: vec![f64::INFINITY; tyres],
            force_max: vec![f64::NEG_INFINITY; tyres],
            torsion: None,
        }
    }

    /// The peaks of the first `spans` spans (and every tyre).
    pub fn first_spans(&self, spans: usize) -> Peaks {
        Peaks {
            moment: self.moment[..spans].to_vec(),
            deflection: self.deflection[..spans].to_vec(),
            acceleration: self.acceleration[..spans].to_vec(),
            torsion: self.torsion.as_ref().map(|t| t.first_spans(spans)),
            ..self.clone()
        }
    }
}

/// The static peaks of every span of a system ([`span_statics`]), computed once by the first
/// run that needs them, on whichever thread it runs: runs at other time steps, and runs of a
/// system whose first spans are these (the VAF's single span of simply-supported spans), take
/// them from here.
#[derive(Debug)]
pub struct StaticPeaks<'a> {
    sys: &'a CoupledSystem,
    method: StaticMethod,
    cell: std::sync::OnceLock<Vec<(f64, f64)>>,
}

impl<'a> StaticPeaks<'a> {
    /// The static peaks of `sys`'s spans by `method`, not computed yet.
    pub fn new(sys: &'a CoupledSystem, method: StaticMethod) -> StaticPeaks<'a> {
        StaticPeaks {
            sys,
            method,
            cell: std::sync::OnceLock::new(),
        }
    }

    /// Every span's (moment, deflection), computed on the first call.
    pub fn get(&self) -> &[(f64, f64)] {
        self.cell
            .get_or_init(|| span_statics(self.sys, self.method))
    }
}

/// What a run takes from, and hands to, runs that share part of its work ([`run_shared`]).
pub struct Share<'f, S: ?Sized> {
    /// The static peaks of a system whose first spans are this run's (with its recovery
    /// method), when they are shared; else the run computes its own.
    pub statics: Option<&'f StaticPeaks<'f>>,
    /// The peaks another run recorded up to the stepper's current state, which this run
    /// continues (the stepper was continued with [`FastStepper::continue_from`]); `None` for
    /// a run from the start.
    pub from: Option<Peaks>,
    /// After this step, the stepper and the peaks so far are handed to the callback.
    pub fork: Option<(usize, Fork<'f, S>)>,
}

/// The callback of [`Share::fork`].
pub type Fork<'f, S> = &'f mut dyn FnMut(&S, &Peaks);

impl<S: ?Sized> Default for Share<'_, S> {
    fn default() -> Self {
        Share {
            statics: None,
            from: None,
            fork: None,
        }
    }
}

/// [`run_observed`] with a [`FastStepper`], sharing work with other runs as `share` says:
/// `Scenario::run` crosses the VAF's single span as the viaduct's run until the vehicle
/// reaches span 2, and only the rest on its own.
pub fn run_shared<'s>(
    sys: &CoupledSystem,
    stepper: &mut FastStepper<'s>,
    static_method: StaticMethod,
    obs: &mut dyn Observer,
    share: Share<'_, FastStepper<'s>>,
) -> Result<Crossing, CrossError> {
    drive(sys, stepper, static_method, obs, share)
}

/// The static peaks (moment, deflection) of every span ([`static_peaks`]); equal consecutive
/// simple spans that one vehicle crosses whole have equal ones, computed once.
pub fn span_statics(sys: &CoupledSystem, static_method: StaticMethod) -> Vec<(f64, f64)> {
    let mut statics: Vec<(f64, f64)> = Vec::with_capacity(sys.viaduct.len());
    let whole = |k: usize| crosses_whole(sys, k);
    for k in 0..sys.viaduct.len() {
        if k > 0
            && sys.viaduct.is_simple()
            && sys.viaduct.spans[k] == sys.viaduct.spans[k - 1]
            && whole(k)
            && whole(k - 1)
        {
            statics.push(statics[k - 1]);
        } else {
            statics.push(static_peaks(sys, k, static_method));
        }
    }
    statics
}

/// Whether the traffic is one vehicle that crosses span `k` from before it to beyond it.
fn crosses_whole(sys: &CoupledSystem, k: usize) -> bool {
    let [m] = sys.traffic.members.as_slice() else {
        return false;
    };
    let (a, b) = (sys.viaduct.supports[k], sys.viaduct.supports[k + 1]);
    let (x0, x1) = (m.motion.front(0.0), m.motion.front(m.end_time));
    match m.motion.direction {
        Direction::Forward => x0 <= a && x1 - m.length >= b,
        Direction::Backward => x0 >= b && x1 + m.length <= a,
    }
}

/// What a run records at each instant, and when a span it has left is retired: the per-step
/// part of [`drive`], shared with [`cross_lockstep`] so that a crossing stepped in a lane is
/// recorded exactly as one stepped alone.
struct Recorder<'a> {
    sys: &'a CoupledSystem,
    probes: MidspanProbes,
    twist: Option<TwistProbes>,
    pk: Peaks,
    /// Whether every instant goes to an observer that records (histories: no retirement).
    records: bool,
    mid: Vec<Midspan>,
    /// The grouped spans' responses at the instant being recorded (`eval_groups`).
    now: Vec<Midspan>,
    /// An inactive span (not reached, or retired) records zeros; without histories one record
    /// of them is enough, so such a span costs nothing after its first.
    zeros_recorded: Vec<bool>,
    /// Per span, whether it is a block of its own (only those retire), and whether retired.
    lone: Vec<bool>,
    retired: Vec<bool>,
}

impl<'a> Recorder<'a> {
    fn new(
        sys: &'a CoupledSystem,
        static_method: StaticMethod,
        records: bool,
        from: Option<Peaks>,
    ) -> Recorder<'a> {
        let ns = sys.viaduct.len();
        let probes = MidspanProbes::new(sys, static_method);
        let twist = TwistProbes::new(sys, static_method, sys.viaduct.deck_girders);
        let pk = from.unwrap_or_else(|| Peaks {
            torsion: twist.as_ref().map(TwistProbes::no_peaks),
            ..Peaks::none(ns, sys.tyres())
        });
        let lone = (0..ns)
            .map(|k| sys.viaduct.blocks[probes.block(k)].spans.len() == 1)
            .collect();
        Recorder {
            sys,
            probes,
            twist,
            pk,
            records,
            mid: vec![Midspan::default(); if records { ns } else { 0 }],
            now: vec![Midspan::default(); ns],
            zeros_recorded: vec![false; ns],
            lone,
            retired: vec![false; ns],
        }
    }

    /// Record the instant `st`: the midspan peaks of every span, the tyre force extremes, and
    /// the sample for `obs` when it records.
    fn record(&mut self, st: &State<'_>, obs: &mut dyn Observer) -> Result<(), CrossError> {
        self.probes.eval_groups(st, &mut self.now);
        let (twist, pk) = (&self.twist, &mut self.pk);
        let (max_m, max_y, max_a) = (&mut pk.moment, &mut pk.deflection, &mut pk.acceleration);
        for k in 0..max_m.len() {
            let r = if st.span_active[k] {
                let r = self.probes.response(k, st, &self.now[k]);
                if let (Some(tp), Some(tk)) = (twist, &mut pk.torsion) {
                    tp.record(k, st, r.moment, tk);
                }
                r
            } else if !self.records && self.zeros_recorded[k] {
                continue;
            } else {
                self.zeros_recorded[k] = true;
                if let (Some(tp), Some(tk)) = (twist, &mut pk.torsion) {
                    tp.record_rest(k, tk);
                }
                Midspan::default()
            };
            max_m[k] = max_m[k].max(r.moment);
            max_y[k] = max_y[k].max(-r.deflection);
            max_a[k] = max_a[k].max(r.acceleration.abs());
            if self.records {
                self.mid[k] = r;
            }
        }
        // A few tyres: the extremes of their forces cost a compare each per step.
        let (fmin, fmax) = (&mut pk.force_min, &mut pk.force_max);
        for ((lo, hi), &f) in fmin.iter_mut().zip(fmax.iter_mut()).zip(st.tyre_forces) {
            *lo = lo.min(f);
            *hi = hi.max(f);
        }
        if self.records {
            obs.sample(&Sample {
                time: st.time,
                midspan: &self.mid,
                tyre_forces: st.tyre_forces,
                vehicle: &st.u[..self.sys.vehicle_dofs()],
                sections: &[],
                state: Some(st),
            })
            .map_err(CrossError::History)?;
        }
        Ok(())
    }

    /// The blocks to retire after the instant `st` (checked every 16 steps, without
    /// histories): a span the vehicle has left is retired once its free vibration can no
    /// longer raise any recorded peak. With no load on it, the modal energy
    /// (eta'^2 + w^2 eta^2)/2 does not grow (zeta >= 0), so |eta_j| <= A_j = sqrt(eta_j^2 +
    /// (eta_j'/w_j)^2) for ever after, the moment is bounded by sum |m_j| A_j, the deflection
    /// by sum |phi_j| A_j and the acceleration by sum |phi_j| w_j^2 (1 + 2 zeta_j) A_j. Only a
    /// block of one span retires (a block over several is loaded to the end).
    fn retirements(&mut self, st: &State<'_>, out: &mut Vec<usize>) {
        if self.records || !st.step.is_multiple_of(16) {
            return;
        }
        let sys = self.sys;
        for k in 0..self.retired.len() {
            if self.retired[k] || !self.lone[k] || !st.span_active[k] {
                continue;
            }
            let (a, b) = (sys.viaduct.supports[k], sys.viaduct.supports[k + 1]);
            if !sys
                .traffic
                .members
                .iter()
                .all(|m| m.done_with(a, b, st.time))
            {
                continue;
            }
            let (mb, yb, ab) = self.probes.free_bounds(k, st);
            let settled = match (&self.twist, &self.pk.torsion) {
                (Some(tp), Some(tk)) => tp.settled(k, st, mb, tk),
                _ => true,
            };
            let pk = &self.pk;
            if mb < pk.moment[k] && yb < pk.deflection[k] && ab < pk.acceleration[k] && settled {
                self.retired[k] = true;
                out.push(self.probes.block(k));
            }
        }
    }

    /// The crossing's result, from the peaks recorded, the spans' static peaks `statics`, and
    /// the tyres' time in the air at the end (`air`, needed with separating tyres).
    fn finish(
        self,
        statics: &[(f64, f64)],
        dt: f64,
        steps: usize,
        air: Option<&[f64]>,
    ) -> Crossing {
        let sys = self.sys;
        let pk = &self.pk;
        let (max_m, max_y, max_a) = (&pk.moment, &pk.deflection, &pk.acceleration);
        let spans = (0..max_m.len())
            .map(|k| SpanResult::from_peaks(k + 1, (max_m[k], max_y[k], max_a[k]), statics[k]))
            .collect();
        let tyres = tyre_forces(sys, &pk.force_min, &pk.force_max, air);
        let torsion = match (&self.twist, &pk.torsion) {
            (Some(tp), Some(tk)) => tp.results(sys, tk),
            _ => Vec::new(),
        };
        Crossing {
            span_results: spans,
            dt,
            steps,
            tyres,
            torsion,
            history: None,
        }
    }
}

fn drive<S: Stepper + ?Sized>(
    sys: &CoupledSystem,
    stepper: &mut S,
    static_method: StaticMethod,
    obs: &mut dyn Observer,
    mut share: Share<'_, S>,
) -> Result<Crossing, CrossError> {
    let dt = stepper.dt();
    let steps = (sys.duration() / dt).ceil() as usize;
    let ns = sys.viaduct.len();
    let continued = share.from.is_some();
    let records = obs.records();
    let mut rec = Recorder::new(sys, static_method, records, share.from.take());
    if records {
        obs.begin(&Layout {
            spans: ns,
            tyre_names: (sys.vehicle.tyres.iter().enumerate())
                .map(|(i, c)| sys.traffic.tyre_label(i, &c.label()))
                .collect(),
            vehicle_names: sys.vehicle.dofs.clone(),
            sections: Vec::new(),
        })
        .map_err(CrossError::History)?;
    }
    // A continued run starts from a state the other run recorded.
    if !continued {
        rec.record(&stepper.state(), obs)?;
    }
    // Without histories, spans the vehicle has left retire (`Recorder::retirements`).
    let mut to_retire = Vec::with_capacity(ns);
    for n in stepper.state().step..steps {
        stepper.step()?;
        let st = stepper.state();
        rec.record(&st, obs)?;
        if n % PROGRESS_EVERY == 0 {
            obs.progress(n, steps);
        }
        rec.retirements(&st, &mut to_retire);
        for b in to_retire.drain(..) {
            stepper.retire_block(b);
        }
        if let Some((at, fork)) = &mut share.fork
            && n + 1 == *at
        {
            fork(stepper, &rec.pk);
        }
    }
    obs.progress(steps, steps);
    let statics = match share.statics {
        Some(s) => s.get()[..ns].to_vec(),
        None => span_statics(sys, static_method),
    };
    Ok(rec.finish(&statics, dt, steps, Some(stepper.state().tyre_air_time)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bridge::girder_cache::clear_thread;
    use crate::bridge::profile::IsoClass;
    use crate::crossing::scenario::{BridgeModel, Scenario};

    /// A continuous girder's static peaks under a vehicle are kept with its lines, and the
    /// girder's next crossing with that vehicle at another speed, hog and road takes them
    /// (they do not depend on those); they are the peaks of a model built afresh, to the bit,
    /// and another vehicle computes its own.
    #[test]
    fn a_girders_static_peaks_are_kept_across_its_crossings() {
        // The second case also starts before the girder: the run's reach is the same.
        let case = |vehicle: &str, speed_kmh: f64, hog_mm: f64, road: Option<IsoClass>| Scenario {
            vehicle: vehicle.into(),
            spans: 3,
            span_length_m: 24.0,
            modes: 3,
            speed_kmh,
            hog_mm: Some(hog_mm),
            roughness: road,
            approach_m: if road.is_some() { 3.0 } else { 0.0 },
            bridge: BridgeModel::Continuous,
            ..Default::default()
        };
        let statics = |sys: &CoupledSystem| match &sys.viaduct.statics {
            Statics::Girder(g) => g.clone(),
            _ => panic!("a continuous girder has its statics"),
        };
        let bits = |p: &[(f64, f64)]| -> Vec<[u64; 2]> {
            p.iter().map(|(m, d)| [m.to_bits(), d.to_bits()]).collect()
        };
        clear_thread();
        let slow = case("sa5", 60.0, 0.0, None).system().unwrap();
        let g = statics(&slow);
        let first = span_statics(&slow, StaticMethod::Exact);
        assert_eq!(g.kept_peaks(), 3, "one per span");
        let other = case("sa5", 97.0, 50.0, Some(IsoClass::C)).system().unwrap();
        assert!(
            Arc::ptr_eq(&statics(&other), &g),
            "the girder's model is kept"
        );
        let kept = span_statics(&other, StaticMethod::Exact);
        assert_eq!(g.kept_peaks(), 3, "taken, not computed again");
        assert_eq!(bits(&kept), bits(&first));
        clear_thread();
        let fresh = case("sa5", 97.0, 50.0, Some(IsoClass::C)).system().unwrap();
        assert!(!Arc::ptr_eq(&statics(&fresh), &g));
        assert_eq!(
            bits(&span_statics(&fresh, StaticMethod::Exact)),
            bits(&kept)
        );
        let heavier = case("b-double", 60.0, 0.0, None).system().unwrap();
        let g2 = statics(&heavier);
        let b = span_statics(&heavier, StaticMethod::Exact);
        assert_eq!(
            g2.kept_peaks(),
            6,
            "a vehicle's own peaks beside the first one's"
        );
        assert_ne!(bits(&b), bits(&kept), "the B-double's peaks are its own");
    }
}
