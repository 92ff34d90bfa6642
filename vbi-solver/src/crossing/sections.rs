//! Responses at sections anywhere along the bridge (`sections_m`): the extreme sagging and
//! hogging moments, shears, deflections and accelerations at each section, their static
//! counterparts, and the DAF of the same sign.
//!
//! The moment, shear and deflection are recovered as at midspan ([`MidspanProbes`]): by mode
//! acceleration with the exact static influence lines of the bridge model (closed forms of a
//! simple span, the statically indeterminate lines of a continuous girder), or by mode
//! displacement where the model defines no lines (a modal file) or the scenario asks for it
//! ([`StaticMethod::Modal`]). The static extremes are those of the same lines under the
//! vehicle's static axle loads at every position (under traffic, every vehicle's at each
//! instant of the run: [`crate::crossing::static_search`]).
//!
//! The shear is `V = dM/dx`, positive when the part of the deck left of the section is pushed
//! up. Under a load it jumps; the jump is taken on the left of the section, so a section on a
//! support gives the shear just left of it (the span before), except the first support, which
//! gives the shear just right of it (its reaction). Mode acceleration carries the inertia of
//! each mode to the shear as to the moment: `-v_j / omega_j^2` on a simple span (`v_j` the
//! modal shear, exact), the integral of the girder's shear line against the mode's inertia
//! load on a girder ([`inertia_coefficients`]). By mode displacement the shear of sampled
//! shapes is the slope of their interpolated moments, constant over an element: coarse, which
//! is why the lines are the default.
//!
//! DAF at a section is the dynamic extreme over the static extreme of the same sign: sagging
//! (`max / max_static`) where the static sagging moment dominates, hogging (`min /
//! min_static`, over a pier) where the hogging one does. A static extreme near zero makes
//! that ratio meaningless; the DAF is then `None` and a [`Warning`] says why.
//!
//! The sections are crossed in a run of their own beside the one of the midspans, so that
//! the default run (midspans only) stays what it was, bit for bit.
//!
//! [`MidspanProbes`]: crate::crossing::response::MidspanProbes

// Numeric kernels index parallel arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use std::io;

use kane_core::digits::Sig;
use serde::{Deserialize, Serialize};

use crate::bridge::block::BlockShape;
use crate::bridge::girder::SectionLines;
use crate::bridge::span::{deflection_influence, moment_influence, shear_influence};
use crate::bridge::viaduct::Statics;
use crate::crossing::coupling::CoupledSystem;
use crate::crossing::history::{Layout, Observer, Sample};
use crate::crossing::inertia::inertia_coefficients;
use crate::crossing::integrate::{FastStepper, IntegrationError, Newmark, State, Stepper};
use crate::crossing::reactions::{ReactionProbes, ReactionResult};
use crate::crossing::response::StaticMethod;
use crate::crossing::static_search::{self, Search, scan_max};
use crate::warning::Warning;

/// A static extreme smaller than this fraction of `W L` (the vehicle's weight times the length
/// of the section's span, the scale of any moment it causes there) is "about zero": a DAF over
/// it is refused (the moment at an end support is zero up to round-off, and dividing by it
/// gives noise).
pub const NEGLIGIBLE_STATIC: f64 = 1e-6;

/// The extremes at one section over a crossing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SectionResult {
    /// The section, m from the first support.
    pub x_m: f64,
    /// Largest (sagging) total moment, N m.
    pub max_moment_nm: f64,
    /// Least (hogging, negative) total moment, N m.
    pub min_moment_nm: f64,
    /// Largest static moment under the static axle loads, N m.
    pub max_static_moment_nm: f64,
    /// Least static moment, N m.
    pub min_static_moment_nm: f64,
    /// Largest total shear force, N (`dM/dx`: the part left of the section pushed up).
    pub max_shear_n: f64,
    /// Least total shear force, N.
    pub min_shear_n: f64,
    /// Largest static shear force, N.
    pub max_static_shear_n: f64,
    /// Least static shear force, N.
    pub min_static_shear_n: f64,
    /// Largest downward total deflection, m (downward positive).
    pub max_deflection_m: f64,
    /// Least downward total deflection (largest upward is its negative), m.
    pub min_deflection_m: f64,
    /// Largest static downward deflection, m.
    pub max_static_deflection_m: f64,
    /// Least static downward deflection (negative: the section lifts under a load elsewhere,
    /// as next to a pier), m.
    pub min_static_deflection_m: f64,
    /// Largest acceleration magnitude, m/s^2.
    pub max_abs_acceleration_ms2: f64,
    /// Which extreme the DAF is of: `sagging` or `hogging` (the larger static magnitude).
    pub daf_sign: String,
    /// Dynamic over static extreme of that sign; `None` when the static extreme is about zero.
    pub daf: Option<f64>,
}

/// Why a section is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SectionError {
    /// Outside the bridge or not finite.
    #[error("section {x} m is not on the bridge (0 to {length} m from the first support)")]
    OffBridge {
        /// The section given, m.
        x: f64,
        /// The bridge's length, m.
        length: f64,
    },
}

/// Influence lines at one section, local to its block.
#[derive(Clone, Debug)]
enum Lines {
    /// A simple span of length `l` and rigidity `ei`, the section at `x` on it.
    Simple { l: f64, x: f64, ei: f64 },
    /// A continuous girder's section.
    Girder(std::sync::Arc<SectionLines>),
    /// Only the modal series (mode displacement).
    Modal,
}

/// Per-section factors, precomputed once.
#[derive(Clone, Debug)]
struct Probe {
    x: f64,
    /// Length of the span holding the section, m.
    span_m: f64,
    block: usize,
    block_start: f64,
    offset: usize,
    phi: Vec<f64>,
    mfac: Vec<f64>,
    corr: Vec<f64>,
    /// Shear per modal unit (mode displacement).
    vfac: Vec<f64>,
    /// Shear per unit modal inertia (mode acceleration).
    vcorr: Vec<f64>,
    twozw: Vec<f64>,
    inv_w2: Vec<f64>,
    lines: Lines,
}

/// A quantity at a section, or its influence per unit downward load.
#[derive(Clone, Copy, Debug, Default)]
struct Response {
    /// Moment, N m (sagging positive).
    moment: f64,
    /// Shear, N (`dM/dx`).
    shear: f64,
    /// Downward deflection, m.
    deflection: f64,
}

/// The static extremes (least, largest) at a section over every position of the vehicle.
#[derive(Clone, Copy, Debug)]
struct StaticExtremes {
    moment: (f64, f64),
    shear: (f64, f64),
    deflection: (f64, f64),
}

impl Probe {
    fn new(sys: &CoupledSystem, x: f64, method: StaticMethod) -> Result<Probe, SectionError> {
        let via = &sys.viaduct;
        let length = *via.supports.last().unwrap();
        if !(x.is_finite() && (0.0..=length).contains(&x)) {
            return Err(SectionError::OffBridge { x, length });
        }
        // The span holding x (the earlier one at an inner support of simple spans).
        let k = via.supports[1..]
            .partition_point(|&s| s < x)
            .min(via.len() - 1);
        let b = via.block_of_span(k);
        let blk = &via.blocks[b];
        let xl = x - blk.start;
        let inv_w2: Vec<f64> = blk.omega.iter().map(|w| 1.0 / (w * w)).collect();
        let twozw = (0..blk.modes())
            .map(|j| 2.0 * blk.zeta[j] * blk.omega[j])
            .collect();
        let mfac = blk.moment_factors(xl);
        let corr = mfac.iter().zip(&inv_w2).map(|(m, i)| -m * i).collect();
        let vfac = blk.shear_factors(xl);
        let lines = match (method, &blk.shape, &via.statics) {
            (StaticMethod::Modal, _, _) => Lines::Modal,
            (_, BlockShape::Sine(s), _) => Lines::Simple {
                l: s.length(),
                x: xl,
                ei: s.span.flexural_rigidity,
            },
            (_, BlockShape::Sampled(_), Statics::Girder(g)) => {
                Lines::Girder(g.section(nearest_node(&g.nodes, xl)))
            }
            _ => Lines::Modal,
        };
        let vcorr = match &lines {
            Lines::Girder(g) => inertia_coefficients(via, blk, &g.nodes, |a| g.shear(a)),
            // Exact for sines: the static shear of the load mu phi_j, mu A cos(k x) / k.
            _ => vfac.iter().zip(&inv_w2).map(|(v, i)| -v * i).collect(),
        };
        Ok(Probe {
            x,
            span_m: via.span_length(k),
            block: b,
            block_start: blk.start,
            offset: sys.block_offset(b),
            phi: blk.shapes(xl),
            mfac,
            corr,
            vfac,
            vcorr,
            twozw,
            inv_w2,
            lines,
        })
    }

    /// Moment, shear and downward deflection per unit downward load at `a` (block-local).
    fn influence(&self, a: f64) -> Response {
        match &self.lines {
            Lines::Simple { l, x, ei } => Response {
                moment: moment_influence(*l, *x, a),
                shear: shear_influence(*l, *x, a),
                deflection: deflection_influence(*l, *ei, *x, a),
            },
            Lines::Girder(g) => Response {
                moment: g.moment(a),
                shear: g.shear(a),
                deflection: g.deflection(a),
            },
            Lines::Modal => unreachable!("the modal series has no lines here"),
        }
    }

    /// The response and the acceleration (m/s^2, upward) at the section in `st`.
    fn eval(&self, st: &State<'_>) -> (Response, f64) {
        let o = self.offset;
        let m = self.phi.len();
        let (eta, etd, etdd) = (&st.u[o..o + m], &st.v[o..o + m], &st.a[o..o + m]);
        let (mut mo, mut sh, mut de, mut acc) = (0.0, 0.0, 0.0, 0.0);
        if matches!(self.lines, Lines::Modal) {
            for j in 0..m {
                acc += self.phi[j] * etdd[j];
                mo += self.mfac[j] * eta[j];
                sh += self.vfac[j] * eta[j];
                de -= self.phi[j] * eta[j];
            }
        } else {
            for j in 0..m {
                let inert = etdd[j] + self.twozw[j] * etd[j];
                acc += self.phi[j] * etdd[j];
                mo += self.corr[j] * inert;
                sh += self.vcorr[j] * inert;
                de += self.phi[j] * inert * self.inv_w2[j];
            }
            for ((&s, &x), &f) in st.tyre_block.iter().zip(st.tyre_x).zip(st.tyre_forces) {
                if s == self.block {
                    let i = self.influence(x - self.block_start);
                    mo += f * i.moment;
                    sh += f * i.shear;
                    de += f * i.deflection;
                }
            }
        }
        let r = Response {
            moment: mo,
            shear: sh,
            deflection: de,
        };
        (r, acc)
    }

    /// The static moment, shear and downward deflection at this section with the vehicle's
    /// front axle at `front` (block-local), by the probe's recovery.
    fn static_at(&self, sys: &CoupledSystem, front: f64) -> Response {
        let loads = sys.vehicle.tyres.iter();
        self.static_of(sys, loads.map(|c| (c.static_load_n, front - c.offset_m)))
    }

    /// The static response at this section under the traffic's static loads at time `t`.
    fn static_at_time(&self, sys: &CoupledSystem, t: f64) -> Response {
        let start = sys.viaduct.blocks[self.block].start;
        let loads = sys.vehicle.tyres.iter().enumerate();
        self.static_of(
            sys,
            loads.map(|(i, c)| (c.static_load_n, sys.tyre_position(i, t) - start)),
        )
    }

    /// The static response at this section to `(load, block-local position)` pairs.
    fn static_of(&self, sys: &CoupledSystem, loads: impl Iterator<Item = (f64, f64)>) -> Response {
        let blk = &sys.viaduct.blocks[self.block];
        let mut r = Response::default();
        for (load, a) in loads {
            if !(0.0..=blk.length()).contains(&a) {
                continue;
            }
            let i = match &self.lines {
                Lines::Modal => {
                    // The static limit of the modal series.
                    let phi = blk.shapes(a);
                    let mut i = Response::default();
                    for j in 0..phi.len() {
                        i.moment -= self.mfac[j] * phi[j] * self.inv_w2[j];
                        i.shear -= self.vfac[j] * phi[j] * self.inv_w2[j];
                        i.deflection += self.phi[j] * phi[j] * self.inv_w2[j];
                    }
                    i
                }
                _ => self.influence(a),
            };
            r.moment += load * i.moment;
            r.shear += load * i.shear;
            r.deflection += load * i.deflection;
        }
        r
    }

    /// The static extremes over every position of the vehicle: the breakpoints of the lines
    /// (a tyre over a support or over the section, where a simple span's piecewise-linear
    /// moment has its extremes; for the shear, which jumps there, either side of each), a scan
    /// of 4000 positions over the block (0.1 m on 15 continuous spans of 28 m), and a
    /// golden-section refinement of the best of each ([`scan_max`]).
    fn static_extremes(&self, sys: &CoupledSystem) -> StaticExtremes {
        let via = &sys.viaduct;
        let blk = &via.blocks[self.block];
        let lb = blk.length();
        let global: Vec<f64> = blk
            .spans
            .clone()
            .map(|s| via.supports[s])
            .chain([blk.start + lb, self.x])
            .collect();
        let lines = |jumps| static_search::Lines {
            region: (blk.start, blk.start + lb),
            breaks: &global,
            jumps,
            piecewise_linear: false,
        };
        if let Search::Time(at_passes) = static_search::search(sys, lines(false)) {
            // Under traffic: over the run's instants (with a hair either side of each pass
            // for the shear).
            let sides = static_search::instants(sys, lines(true));
            let at = |t| self.static_at_time(sys, t);
            return StaticExtremes {
                moment: (
                    at_passes.min(&|t| at(t).moment),
                    at_passes.max(&|t| at(t).moment),
                ),
                shear: (sides.min(&|t| at(t).shear), sides.max(&|t| at(t).shear)),
                deflection: (
                    at_passes.min(&|t| at(t).deflection),
                    at_passes.max(&|t| at(t).deflection),
                ),
            };
        }
        let tyres = &sys.vehicle.tyres;
        let max_off = tyres.iter().map(|c| c.offset_m).fold(0.0, f64::max);
        let mut points: Vec<f64> = Vec::new();
        let breaks: Vec<f64> = blk
            .spans
            .clone()
            .map(|s| via.supports[s] - blk.start)
            .chain([lb, self.x - blk.start])
            .collect();
        for c in tyres {
            for &b in &breaks {
                points.push(b + c.offset_m);
            }
        }
        let n = 4000;
        points.extend((0..=n).map(|i| (lb + max_off) * i as f64 / n as f64));
        let h = (lb + max_off) / n as f64;
        // A load a hair either side of a jump of the shear line (1e-9 of the block: the line's
        // slope changes the value by 1e-9 of the load).
        let eps = 1e-9 * lb;
        let mut sides = points.clone();
        for c in tyres {
            for &b in &breaks {
                sides.extend([b + c.offset_m - eps, b + c.offset_m + eps]);
            }
        }
        let at = |p| self.static_at(sys, p);
        let all = (f64::NEG_INFINITY, f64::INFINITY);
        let m_max = scan_max(&|p| at(p).moment, &points, h, all);
        let m_min = -scan_max(&|p| -at(p).moment, &points, h, all);
        let y_max = scan_max(&|p| at(p).deflection, &points, h, all);
        let y_min = -scan_max(&|p| -at(p).deflection, &points, h, all);
        let v_max = scan_max(&|p| at(p).shear, &sides, h, all);
        let v_min = -scan_max(&|p| -at(p).shear, &sides, h, all);
        StaticExtremes {
            moment: (m_min, m_max),
            shear: (v_min, v_max),
            deflection: (y_min, y_max),
        }
    }
}

/// The node of a girder mesh nearest `x` (its influence lines of deflection need one).
fn nearest_node(nodes: &[f64], x: f64) -> usize {
    let k = nodes.partition_point(|&p| p < x);
    if k > 0 && (k == nodes.len() || (x - nodes[k - 1]) < (nodes[k] - x)) {
        k - 1
    } else {
        k
    }
}

/// What [`cross_sections`] finds.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionsRun {
    /// The extremes at each section, in the order given.
    pub sections: Vec<SectionResult>,
    /// The extremes of every support's reaction (empty for a modal file, which has no
    /// reaction lines).
    pub reactions: Vec<ReactionResult>,
    /// The DAFs refused, and why.
    pub warnings: Vec<Warning>,
    /// How many blocks the run retired before its end (changing no extreme); 0 for a run
    /// that records a history.
    pub retired_blocks: usize,
}

/// Extremes over the instants recorded so far, per quantity.
#[derive(Clone, Debug)]
struct Extremes {
    max: Vec<f64>,
    min: Vec<f64>,
}

impl Extremes {
    fn none(n: usize) -> Extremes {
        Extremes {
            max: vec![f64::NEG_INFINITY; n],
            min: vec![f64::INFINITY; n],
        }
    }

    fn add(&mut self, i: usize, v: f64) {
        self.max[i] = self.max[i].max(v);
        self.min[i] = self.min[i].min(v);
    }
}

/// A quantity the sections' run watches, for the retirement of blocks.
#[derive(Clone, Copy, Debug)]
enum Watched {
    Moment(usize),
    Shear(usize),
    Deflection(usize),
    Acceleration(usize),
    Reaction(usize),
}

/// One block's part of a watched quantity once no tyre loads it: `|Q_b| <= sum_j coef_j A_j`
/// with `A_j = sqrt(eta_j^2 + (eta_j' / omega_j)^2)`, which a free mode's energy never lets
/// grow (zeta >= 0). In free vibration `eta'' + 2 zeta omega eta' = -omega^2 eta`, so a
/// mode-acceleration term `c_j (eta'' + 2 zeta omega eta')` is `-c_j omega^2 eta_j`; an
/// acceleration `phi_j eta''` is at most `|phi_j| omega^2 (1 + 2 zeta) A_j`.
#[derive(Clone, Debug)]
struct FreePart {
    block: usize,
    offset: usize,
    coef: Vec<f64>,
}

/// The sections' and reactions' extremes as a run records them instant by instant, with their
/// values at the last instant: the columns a history adds for `sections_m`. Fed by
/// [`cross_sections`]'s own run, or by the observed run of a scenario through
/// [`SectionsObserver`]: the same states, since both runs are the same `FastStepper` at the
/// same step. The history's run retires no block; [`cross_sections`] retires a block only
/// where that changes no extreme ([`SectionsTap::retirable`]), so the two give the same
/// extremes bit for bit.
#[derive(Clone, Debug)]
pub struct SectionsTap {
    probes: Vec<Probe>,
    reactions: Option<ReactionProbes>,
    /// Every watched quantity with the parts of its free vibration per block.
    watched: Vec<(Watched, Vec<FreePart>)>,
    /// Per block, the watched quantities it has a part in.
    by_block: Vec<Vec<usize>>,
    moment: Extremes,
    shear: Extremes,
    deflection: Extremes,
    acceleration: Vec<f64>,
    reaction: Extremes,
    /// Per section moment, shear, upward deflection, upward acceleration; then per support
    /// its reaction.
    now: Vec<f64>,
}

impl SectionsTap {
    /// The probes of `sections` (m from the first support) and of every support of `sys`.
    pub fn new(
        sys: &CoupledSystem,
        method: StaticMethod,
        sections: &[f64],
    ) -> Result<SectionsTap, SectionError> {
        let probes = sections
            .iter()
            .map(|&x| Probe::new(sys, x, method))
            .collect::<Result<Vec<_>, _>>()?;
        let reactions = ReactionProbes::new(sys);
        let (ns, nr) = (
            probes.len(),
            reactions.as_ref().map_or(0, ReactionProbes::len),
        );
        let blocks = &sys.viaduct.blocks;
        let w2 = |b: usize| blocks[b].omega.iter().map(|w| w * w).collect::<Vec<_>>();
        let abs_times = |c: &[f64], f: &[f64]| -> Vec<f64> {
            c.iter().zip(f).map(|(c, f)| (c * f).abs()).collect()
        };
        let mut watched = Vec::new();
        for (i, p) in probes.iter().enumerate() {
            let (b, o) = (p.block, p.offset);
            let part = |coef| {
                vec![FreePart {
                    block: b,
                    offset: o,
                    coef,
                }]
            };
            let ones = vec![1.0; p.phi.len()];
            let shear = match p.lines {
                Lines::Modal => abs_times(&p.vfac, &ones),
                _ => abs_times(&p.vcorr, &w2(b)),
            };
            let accel: Vec<f64> = (0..p.phi.len())
                .map(|j| {
                    (p.phi[j] * blocks[b].omega[j].powi(2)).abs()
                        * (1.0 + p.twozw[j] / blocks[b].omega[j])
                })
                .collect();
            watched.extend([
                (Watched::Moment(i), part(abs_times(&p.mfac, &ones))),
                (Watched::Shear(i), part(shear)),
                (Watched::Deflection(i), part(abs_times(&p.phi, &ones))),
                (Watched::Acceleration(i), part(accel)),
            ]);
        }
        if let Some(rp) = &reactions {
            for s in 0..nr {
                let parts = rp
                    .terms(s)
                    .map(|(block, offset, c)| FreePart {
                        block,
                        offset,
                        coef: abs_times(c, &w2(block)),
                    })
                    .collect();
                watched.push((Watched::Reaction(s), parts));
            }
        }
        let mut by_block = vec![Vec::new(); blocks.len()];
        for (q, (_, parts)) in watched.iter().enumerate() {
            for part in parts {
                by_block[part.block].push(q);
            }
        }
        Ok(SectionsTap {
            probes,
            reactions,
            watched,
            by_block,
            moment: Extremes::none(ns),
            shear: Extremes::none(ns),
            deflection: Extremes::none(ns),
            acceleration: vec![0.0; ns],
            reaction: Extremes::none(nr),
            now: vec![0.0; 4 * ns + nr],
        })
    }

    /// Forget what was recorded (a run starts again).
    pub fn reset(&mut self) {
        let (ns, nr) = (self.probes.len(), self.reaction.max.len());
        self.moment = Extremes::none(ns);
        self.shear = Extremes::none(ns);
        self.deflection = Extremes::none(ns);
        self.acceleration.fill(0.0);
        self.reaction = Extremes::none(nr);
    }

    /// The history's column names, in the order of [`SectionsTap::values`]: per section
    /// `M_x{x}_nm` (sagging +), `V_x{x}_n` (`dM/dx`), `y_x{x}_m` and `a_x{x}_ms2` (upward +,
    /// as the midspans' columns), `x` as given in `sections_m`; then per support `R{s}_n`
    /// (upward +, 1-based from the first support).
    pub fn columns(&self) -> Vec<String> {
        let mut c = Vec::with_capacity(self.now.len());
        for p in &self.probes {
            let x = p.x;
            c.extend([
                format!("M_x{x}_nm"),
                format!("V_x{x}_n"),
                format!("y_x{x}_m"),
                format!("a_x{x}_ms2"),
            ]);
        }
        c.extend((1..=self.reaction.max.len()).map(|s| format!("R{s}_n")));
        c
    }

    /// The values at the last instant recorded.
    pub fn values(&self) -> &[f64] {
        &self.now
    }

    /// Record the instant `st`. A section on a block not integrated (not reached, so at rest,
    /// or retired) records zeros, as a midspan does.
    pub fn record(&mut self, st: &State<'_>) {
        let ns = self.probes.len();
        for (i, p) in self.probes.iter().enumerate() {
            let (r, a) = if st.block_active[p.block] {
                p.eval(st)
            } else {
                (Response::default(), 0.0)
            };
            self.moment.add(i, r.moment);
            self.shear.add(i, r.shear);
            self.deflection.add(i, r.deflection);
            self.acceleration[i] = self.acceleration[i].max(a.abs());
            self.now[4 * i..4 * i + 4].copy_from_slice(&[r.moment, r.shear, -r.deflection, a]);
        }
        if let Some(rp) = &self.reactions {
            let now = &mut self.now[4 * ns..];
            rp.eval_into(st, now);
            for (s, &r) in now.iter().enumerate() {
                self.reaction.add(s, r);
            }
        }
    }

    /// Whether no tyre is on block `b` of `sys` at `st` or will be: every vehicle of the
    /// traffic is done with it ([`crate::crossing::traffic::Member::done_with`]: its rear
    /// axle has passed the block the way it drives, or it stops before reaching it).
    fn left_behind(&self, sys: &CoupledSystem, st: &State<'_>, b: usize) -> bool {
        let via = &sys.viaduct;
        let spans = &via.blocks[b].spans;
        let (a, e) = (via.supports[spans.start], via.supports[spans.end]);
        sys.traffic
            .members
            .iter()
            .all(|m| m.done_with(a, e, st.time))
    }

    /// The margin within which a watched quantity can no longer move an extreme.
    fn margin(&self, q: Watched) -> f64 {
        let inside = |e: &Extremes, i: usize| e.max[i].min(-e.min[i]);
        match q {
            Watched::Moment(i) => inside(&self.moment, i),
            Watched::Shear(i) => inside(&self.shear, i),
            Watched::Deflection(i) => inside(&self.deflection, i),
            Watched::Acceleration(i) => self.acceleration[i],
            Watched::Reaction(s) => inside(&self.reaction, s),
        }
    }

    /// The blocks of one span that can be retired at `st` without changing any extreme,
    /// given those `retired` already: block `b` goes when every quantity it has a part in
    /// has only parts on blocks left behind by the vehicle (or retired), whose free bounds
    /// (`FreePart`) together stay strictly inside the quantity's recorded extremes (both
    /// ways: the least and the largest). Then neither the true value (all parts) nor the one
    /// recorded after retirement (the parts left) can reach an extreme again. As the
    /// midspans' retirement ([`crate::crossing::response`]), this keeps a long viaduct's run
    /// proportional to its length; a support between two simple spans holds a block until
    /// the vehicle has left the next one too. An undamped mode never falls inside, so an
    /// undamped viaduct keeps every block to the end.
    pub fn retirable(&self, sys: &CoupledSystem, st: &State<'_>, retired: &[bool]) -> Vec<usize> {
        let blocks = &sys.viaduct.blocks;
        let bound = |p: &FreePart| -> f64 {
            let w = &blocks[p.block].omega;
            (0..p.coef.len())
                .map(|j| {
                    let (u, v) = (st.u[p.offset + j], st.v[p.offset + j] / w[j]);
                    p.coef[j] * (u * u + v * v).sqrt()
                })
                .sum()
        };
        (0..blocks.len())
            .filter(|&b| {
                !retired[b]
                    && st.block_active[b]
                    && blocks[b].spans.len() == 1
                    && self.left_behind(sys, st, b)
                    && self.by_block[b].iter().all(|&q| {
                        let (what, parts) = &self.watched[q];
                        let mut sum = 0.0;
                        for p in parts.iter().filter(|p| !retired[p.block]) {
                            if !self.left_behind(sys, st, p.block) {
                                return false;
                            }
                            if st.block_active[p.block] {
                                sum += bound(p);
                            }
                        }
                        sum < self.margin(*what)
                    })
            })
            .collect()
    }

    /// The extremes recorded, with the static ones of `sys` and the DAFs (and the warnings
    /// about those refused).
    pub fn finish(&self, sys: &CoupledSystem) -> SectionsRun {
        let mut warnings = Vec::new();
        let weight: f64 = sys.vehicle.tyres.iter().map(|c| c.static_load_n).sum();
        let sections = self
            .probes
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let ext = p.static_extremes(sys);
                let (smin, smax) = ext.moment;
                let hogging = -smin > smax;
                let (sign, dynamic, stat) = if hogging {
                    ("hogging", self.moment.min[i], smin)
                } else {
                    ("sagging", self.moment.max[i], smax)
                };
                let daf = if stat.abs() > NEGLIGIBLE_STATIC * weight.abs() * p.span_m {
                    Some(dynamic / stat)
                } else {
                    warnings.push(Warning::new(
                        format!("section {} m", Sig(p.x)),
                        format!(
                            "no DAF: its static {sign} moment is about zero ({} N m), so the \
                             ratio of the dynamic one to it would be noise",
                            Sig(stat)
                        ),
                    ));
                    None
                };
                SectionResult {
                    x_m: p.x,
                    max_moment_nm: self.moment.max[i],
                    min_moment_nm: self.moment.min[i],
                    max_static_moment_nm: smax,
                    min_static_moment_nm: smin,
                    max_shear_n: self.shear.max[i],
                    min_shear_n: self.shear.min[i],
                    max_static_shear_n: ext.shear.1,
                    min_static_shear_n: ext.shear.0,
                    max_deflection_m: self.deflection.max[i],
                    min_deflection_m: self.deflection.min[i],
                    max_static_deflection_m: ext.deflection.1,
                    min_static_deflection_m: ext.deflection.0,
                    max_abs_acceleration_ms2: self.acceleration[i],
                    daf_sign: sign.into(),
                    daf,
                }
            })
            .collect();
        let reactions = match &self.reactions {
            Some(rp) => (0..rp.len())
                .map(|s| {
                    let (smin, smax) = rp.static_extremes(sys, s);
                    ReactionResult {
                        support: s + 1,
                        x_m: rp.x(s),
                        max_reaction_n: self.reaction.max[s],
                        min_reaction_n: self.reaction.min[s],
                        max_static_reaction_n: smax,
                        min_static_reaction_n: smin,
                    }
                })
                .collect(),
            None => Vec::new(),
        };
        SectionsRun {
            sections,
            reactions,
            warnings,
            retired_blocks: 0,
        }
    }
}

/// The extremes at `sections` (m from the first support) and of every support's reaction over
/// a crossing of `sys` at step `dt`, in a run of their own, and the warnings about DAFs
/// refused.
pub fn cross_sections(
    sys: &CoupledSystem,
    newmark: Newmark,
    dt: f64,
    method: StaticMethod,
    sections: &[f64],
) -> Result<SectionsRun, SectionsError> {
    let mut tap = SectionsTap::new(sys, method, sections)?;
    let mut stepper = FastStepper::new(sys, newmark, dt)?;
    let steps = (sys.duration() / dt).ceil() as usize;
    let mut retired = vec![false; sys.viaduct.blocks.len()];
    tap.record(&stepper.state());
    for _ in 0..steps {
        stepper.step()?;
        let st = stepper.state();
        tap.record(&st);
        // As often as the midspans' run looks (a bound costs about one evaluation).
        if st.step.is_multiple_of(16) {
            let now = tap.retirable(sys, &st, &retired);
            for b in now {
                retired[b] = stepper.retire_block(b);
            }
        }
    }
    let mut run = tap.finish(sys);
    run.retired_blocks = retired.iter().filter(|&&r| r).count();
    Ok(run)
}

/// An observer that adds the columns of a [`SectionsTap`] to the history `inner` records,
/// computing them from each sample's state; without a tap it passes everything through.
pub struct SectionsObserver<'o> {
    inner: &'o mut dyn Observer,
    /// The tap, whose extremes are those of the last run begun.
    pub tap: Option<SectionsTap>,
}

impl<'o> SectionsObserver<'o> {
    /// `inner` with the columns of `tap`, if any.
    pub fn new(inner: &'o mut dyn Observer, tap: Option<SectionsTap>) -> SectionsObserver<'o> {
        SectionsObserver { inner, tap }
    }
}

impl Observer for SectionsObserver<'_> {
    fn records(&self) -> bool {
        self.inner.records()
    }

    fn begin(&mut self, layout: &Layout) -> io::Result<()> {
        match &mut self.tap {
            Some(tap) => {
                tap.reset();
                let mut layout = layout.clone();
                layout.sections.extend(tap.columns());
                self.inner.begin(&layout)
            }
            None => self.inner.begin(layout),
        }
    }

    fn sample(&mut self, sample: &Sample<'_>) -> io::Result<()> {
        match (&mut self.tap, sample.state) {
            (Some(tap), Some(st)) => {
                tap.record(st);
                self.inner.sample(&Sample {
                    sections: tap.values(),
                    ..*sample
                })
            }
            _ => self.inner.sample(sample),
        }
    }

    fn progress(&mut self, step: usize, steps: usize) {
        self.inner.progress(step, steps);
    }
}

/// Why the sections could not be crossed.
#[derive(Debug, thiserror::Error)]
pub enum SectionsError {
    /// A section is unusable.
    #[error(transparent)]
    Section(#[from] SectionError),
    /// The integration failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
}
