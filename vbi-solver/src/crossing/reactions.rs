//! Support reactions by mode acceleration: the exact static reaction of the instantaneous tyre
//! forces plus the modal inertia and damping forces carried to the support,
//! `R_s = sum_i F_i IL_s(a_i) + sum_j c_sj (eta_j'' + 2 zeta_j omega_j eta_j')` with
//! `c_sj = integral of IL_s(a) mu(a) phi_j(a) da` (the reaction of the mode's inertia load;
//! the mode-displacement series of the static part is replaced by its exact sum, as for the
//! moments). Upward positive; a support between two simple spans carries both spans' ends.
//!
//! Defined where the bridge model has exact reaction lines: simple spans (closed forms) and a
//! continuous girder (its static solve); a modal file carries no stiffness and no mass
//! distribution to integrate, so it has none.

// Numeric kernels index parallel arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::bridge::block::BlockShape;
use crate::bridge::girder::GirderStatics;
use crate::bridge::viaduct::Statics;
use crate::crossing::coupling::CoupledSystem;
use crate::crossing::inertia::inertia_coefficients;
use crate::crossing::integrate::State;
use crate::crossing::static_search::{self, Search, scan_max};

/// The extremes of one support's reaction over a crossing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReactionResult {
    /// The support, 1-based from the first (one more than the spans).
    pub support: usize,
    /// Its position, m from the first support.
    pub x_m: f64,
    /// Largest upward total reaction, N.
    pub max_reaction_n: f64,
    /// Least upward total reaction (negative: the support holds the deck down), N.
    pub min_reaction_n: f64,
    /// Largest static reaction under the static axle loads, N.
    pub max_static_reaction_n: f64,
    /// Least static reaction, N.
    pub min_static_reaction_n: f64,
}

/// The reaction influence line of one support from one block.
#[derive(Clone, Debug)]
enum Line {
    /// The left (`left`) or right end of a simple span `[start, start + l]`.
    SpanEnd { start: f64, l: f64, left: bool },
    /// Support `s` of a continuous girder starting at `start`.
    Girder {
        statics: Arc<GirderStatics>,
        s: usize,
        start: f64,
    },
}

impl Line {
    /// Upward reaction per unit downward load at global `x`.
    fn at(&self, x: f64) -> f64 {
        match self {
            Line::SpanEnd { start, l, left } => {
                let a = x - start;
                if !(0.0..=*l).contains(&a) {
                    0.0
                } else if *left {
                    (l - a) / l
                } else {
                    a / l
                }
            }
            Line::Girder { statics, s, start } => statics.reaction(*s, x - start),
        }
    }

    /// Whether a load at global `x` is on the block of this line.
    fn covers(&self, x: f64) -> bool {
        match self {
            Line::SpanEnd { start, l, .. } => (0.0..=*l).contains(&(x - start)),
            Line::Girder { statics, start, .. } => {
                (0.0..=*statics.nodes.last().unwrap()).contains(&(x - start))
            }
        }
    }
}

/// One block's share of a support's reaction.
#[derive(Clone, Debug)]
struct Term {
    block: usize,
    offset: usize,
    corr: Vec<f64>,
    twozw: Vec<f64>,
    line: Line,
}

/// Evaluates every support's reaction from a [`State`].
#[derive(Clone, Debug)]
pub struct ReactionProbes {
    supports: Vec<(f64, Vec<Term>)>,
}

impl ReactionProbes {
    /// The probes of every support of `sys`, or `None` where the bridge model has no exact
    /// reaction lines (a modal file).
    pub fn new(sys: &CoupledSystem) -> Option<ReactionProbes> {
        let via = &sys.viaduct;
        let mut supports: Vec<(f64, Vec<Term>)> =
            via.supports.iter().map(|&x| (x, Vec::new())).collect();
        for (b, blk) in via.blocks.iter().enumerate() {
            let twozw: Vec<f64> = (0..blk.modes())
                .map(|j| 2.0 * blk.zeta[j] * blk.omega[j])
                .collect();
            let offset = sys.block_offset(b);
            match (&blk.shape, &via.statics) {
                (BlockShape::Sine(s), _) => {
                    // c_j = mu A / k_j at the left end, (-1)^(j+1) mu A / k_j at the right:
                    // the integrals of (L - a) / L and a / L against mu A sin(k_j a).
                    let k0 = blk.spans.start;
                    let (mu, l) = (s.span.mass_per_length, s.length());
                    // A torsional mode's inertia is a torque about the centre line: it
                    // loads no support vertically (zeros after the bending modes).
                    let mut left: Vec<f64> = (1..=s.modes())
                        .map(|j| mu * s.amplitude * l / (j as f64 * PI))
                        .collect();
                    left.resize(blk.modes(), 0.0);
                    let right: Vec<f64> = left
                        .iter()
                        .enumerate()
                        .map(|(j, c)| if j % 2 == 0 { *c } else { -c })
                        .collect();
                    for (support, corr, is_left) in [(k0, left, true), (k0 + 1, right, false)] {
                        supports[support].1.push(Term {
                            block: b,
                            offset,
                            corr,
                            twozw: twozw.clone(),
                            line: Line::SpanEnd {
                                start: blk.start,
                                l,
                                left: is_left,
                            },
                        });
                    }
                }
                (BlockShape::Sampled(_), Statics::Girder(g)) => {
                    for s in 0..g.supports.len() {
                        let line = Line::Girder {
                            statics: g.clone(),
                            s,
                            start: blk.start,
                        };
                        let corr =
                            inertia_coefficients(via, blk, &g.nodes, |a| line.at(a + blk.start));
                        supports[s].1.push(Term {
                            block: b,
                            offset,
                            corr,
                            twozw: twozw.clone(),
                            line,
                        });
                    }
                }
                (BlockShape::Sampled(_), _) => return None,
            }
        }
        Some(ReactionProbes { supports })
    }

    /// Number of supports.
    pub fn len(&self) -> usize {
        self.supports.len()
    }

    /// Always false (a bridge has at least two supports); for symmetry with `len`.
    pub fn is_empty(&self) -> bool {
        self.supports.is_empty()
    }

    /// Every support's upward reaction in `st`, N, into `out`. A block not reached yet is at
    /// rest and unloaded (a tyre's arrival activates it), so its terms are skipped: the cost of
    /// a step follows the blocks under way, not the length of the viaduct.
    pub fn eval_into(&self, st: &State<'_>, out: &mut [f64]) {
        for ((_, terms), r) in self.supports.iter().zip(out.iter_mut()) {
            *r = 0.0;
            for t in terms {
                if !st.block_active[t.block] {
                    continue;
                }
                let o = t.offset;
                for j in 0..t.corr.len() {
                    *r += t.corr[j] * (st.a[o + j] + t.twozw[j] * st.v[o + j]);
                }
                for ((&b, &x), &f) in st.tyre_block.iter().zip(st.tyre_x).zip(st.tyre_forces) {
                    if b == t.block {
                        *r += f * t.line.at(x);
                    }
                }
            }
        }
    }

    /// The static reaction of support `s` with the front axle at global `front`. A tyre over
    /// the support between two simple spans loads one of them (the first), as in the run.
    fn static_at(&self, sys: &CoupledSystem, s: usize, front: f64) -> f64 {
        let loads = sys.vehicle.tyres.iter();
        self.static_of(s, loads.map(|c| (c.static_load_n, front - c.offset_m)))
    }

    /// The static reaction of support `s` to `(load, global position)` pairs.
    fn static_of(&self, s: usize, loads: impl Iterator<Item = (f64, f64)>) -> f64 {
        let mut r = 0.0;
        for (load, x) in loads {
            if let Some(t) = self.supports[s].1.iter().find(|t| t.line.covers(x)) {
                r += load * t.line.at(x);
            }
        }
        r
    }

    /// The (least, largest) static reaction of support `s` over every position of the vehicle:
    /// a tyre over each support (the breakpoints of the lines, where a simple span's piecewise
    /// linear reaction has its extremes), a scan of 4000 positions and a golden-section
    /// refinement of each extreme. Under traffic, over the run's instants, every vehicle's
    /// static loads at their places ([`static_search`]).
    pub fn static_extremes(&self, sys: &CoupledSystem, s: usize) -> (f64, f64) {
        let via = &sys.viaduct;
        let tyres = &sys.vehicle.tyres;
        let end = *via.supports.last().unwrap();
        let lines = static_search::Lines {
            region: (via.supports[0], end),
            breaks: &via.supports,
            jumps: false,
            piecewise_linear: false,
        };
        if let Search::Time(at) = static_search::search(sys, lines) {
            let f = |t: f64| {
                let loads = tyres.iter().enumerate();
                self.static_of(
                    s,
                    loads.map(|(i, c)| (c.static_load_n, sys.tyre_position(i, t))),
                )
            };
            return (at.min(&f), at.max(&f));
        }
        let max_off = tyres.iter().map(|c| c.offset_m).fold(0.0, f64::max);
        let mut points: Vec<f64> = Vec::new();
        for c in tyres {
            points.extend(via.supports.iter().map(|x| x + c.offset_m));
        }
        let n = 4000;
        points.extend((0..=n).map(|i| (end + max_off) * i as f64 / n as f64));
        let h = (end + max_off) / n as f64;
        let f = |p: f64| self.static_at(sys, s, p);
        let all = (f64::NEG_INFINITY, f64::INFINITY);
        (
            -scan_max(&|p| -f(p), &points, h, all),
            scan_max(&f, &points, h, all),
        )
    }

    /// Support `s`'s terms as (block, offset of its modal coordinates, `c_j` per mode): its
    /// reaction's free-vibration part is `sum_j c_j (eta_j'' + 2 zeta_j omega_j eta_j')`.
    pub(crate) fn terms(&self, s: usize) -> impl Iterator<Item = (usize, usize, &[f64])> {
        self.supports[s]
            .1
            .iter()
            .map(|t| (t.block, t.offset, t.corr.as_slice()))
    }

    /// The position of support `s`, m.
    pub fn x(&self, s: usize) -> f64 {
        self.supports[s].0
    }
}
