//! Torsional responses of a crossing: the twist at every midspan and the moments of the deck's
//! edge girders, bending plus torsion, by a stated distribution rule.
//!
//! **Twist** `theta` (rad, positive when the deck's left side rises) at midspan: on a span that
//! twists (`bridge::span::Torsion`) from its torsional modes, by the recovery the bending
//! moment uses ([`StaticMethod`]): mode acceleration
//! `theta = -sum_i F_i e_i IL(L/2, a_i) / GJ - sum_n theta_n(L/2) (eta_n'' + 2 zeta_n omega_n
//! eta_n') / omega_n^2` (the static twist under point torques `F e` is the moment influence
//! line over `GJ`: both solve `-u'' = load` with `u = 0` at the supports), or mode
//! displacement `sum_n theta_n(L/2) eta_n`; on a modal file's deck with wheel tracks, the
//! rotation between its outermost tracks by mode displacement.
//!
//! **Edge girders** by Courbon's rule ([`DeckGirders`]): `M_j = M / n + y_j M_e / sum_k y_k^2`,
//! with `M` the deck's bending moment and `M_e = sum_i F_i e_i IL_M(x, a_i)` the moment of the
//! loads times their eccentricities (N m^2). On a span that twists, the dynamic `M_e` is `-GJ theta`: by the
//! torsion equation it is the eccentric moment of the tyre torques net of the deck's torsional
//! inertia and damping, and it is the static one at rest. On a span without torsion data the
//! deck is taken rigid in torsion (Courbon's own assumption) and `M_e` is the quasi-static
//! one of the instantaneous tyre forces.
//!
//! **History columns** ([`TwistObserver`]): `theta{k}_rad`, the midspan twist of every span
//! `k` that twists, then with `deck_girders` `Mleft{k}_nm` and `Mright{k}_nm`, the edge
//! girders' midspan moments of every span, after the sections' columns. They are the values
//! the run's extremes are taken from, so their extremes are the run's.

use std::io;

use serde::{Deserialize, Serialize};

use crate::bridge::block::BlockShape;
pub use crate::bridge::deck::DeckGirders;
use crate::bridge::span::{SpanModel, moment_influence};
use crate::crossing::coupling::CoupledSystem;
use crate::crossing::history::{Layout, Observer, Sample};
use crate::crossing::integrate::State;
use crate::crossing::response::StaticMethod;
use crate::crossing::static_search::{self, Search};

/// The peaks of one edge girder over a crossing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EdgeMoment {
    /// Largest total moment at midspan, N m (sagging positive).
    pub max_total_moment_nm: f64,
    /// Largest static moment at midspan, N m, under the static wheel loads by the same rule.
    pub max_static_moment_nm: f64,
    /// Their ratio, the edge girder's dynamic amplification.
    pub daf: f64,
}

/// The torsional results of one span.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpanTorsion {
    /// Span index, 1-based.
    pub index: usize,
    /// Largest magnitude of the midspan twist, rad; `None` where the span does not twist.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_abs_twist_rad: Option<f64>,
    /// Largest magnitude of the static midspan twist under the static wheel loads, rad (a
    /// span with torsion data only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_static_abs_twist_rad: Option<f64>,
    /// The left edge girder (`y > 0`), with `deck_girders`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub left_edge: Option<EdgeMoment>,
    /// The right edge girder, with `deck_girders`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub right_edge: Option<EdgeMoment>,
}

/// How a span's twist is had.
#[derive(Clone, Debug)]
enum Twist {
    /// Torsional modes of a simple span: factors on the block's torsional rows.
    Modes {
        rows: std::ops::Range<usize>,
        theta: Vec<f64>,
        twozw: Vec<f64>,
        inv_w2: Vec<f64>,
        rigidity: f64,
    },
    /// A modal file's tracks: factors on every mode of the block.
    Tracks(Vec<f64>),
    /// None.
    Rigid,
}

/// One span's probe.
#[derive(Clone, Debug)]
struct Probe {
    block: usize,
    /// Start of the span, global m, and its length.
    start: f64,
    length: f64,
    twist: Twist,
}

/// Evaluates every span's twist and eccentric moment from a [`State`].
#[derive(Clone, Debug)]
pub struct TwistProbes {
    probes: Vec<Probe>,
    offs: Vec<usize>,
    method: StaticMethod,
    /// Each tyre's lateral position on the deck, m (the vehicle's tyre order).
    lateral: Vec<f64>,
    girders: Option<DeckGirders>,
}

/// The torsional peaks a run has recorded so far, per span.
#[derive(Clone, Debug, PartialEq)]
pub struct TorsionPeaks {
    /// Largest |twist|, rad.
    pub twist: Vec<f64>,
    /// Largest moment of the left and right edge girders, N m.
    pub edge: Vec<[f64; 2]>,
}

impl TorsionPeaks {
    /// The peaks of the first `spans` spans.
    pub fn first_spans(&self, spans: usize) -> TorsionPeaks {
        TorsionPeaks {
            twist: self.twist[..spans].to_vec(),
            edge: self.edge[..spans].to_vec(),
        }
    }
}

impl TwistProbes {
    /// Probes of `sys`, or `None` when nothing torsional is asked for (no span twists and no
    /// girders are given): the crossing then reports no torsional results.
    pub fn new(
        sys: &CoupledSystem,
        method: StaticMethod,
        girders: Option<DeckGirders>,
    ) -> Option<TwistProbes> {
        let via = &sys.viaduct;
        if girders.is_none() && !via.blocks.iter().any(|b| b.twists()) {
            return None;
        }
        let probes = (0..via.len())
            .map(|k| {
                let b = via.block_of_span(k);
                let blk = &via.blocks[b];
                let l = via.span_length(k);
                let x = via.supports[k] - blk.start + l / 2.0;
                let twist = match (&blk.shape, blk.twist_factors(x)) {
                    (BlockShape::Sine(s), Some(f)) => {
                        let rows = blk.torsion_modes();
                        let t = s.torsion.as_ref().expect("a twisting sine block");
                        Twist::Modes {
                            theta: f[rows.clone()].to_vec(),
                            twozw: t
                                .omega
                                .iter()
                                .zip(&t.zeta)
                                .map(|(w, z)| 2.0 * z * w)
                                .collect(),
                            inv_w2: t.omega.iter().map(|w| 1.0 / (w * w)).collect(),
                            rigidity: t.torsion.rigidity,
                            rows,
                        }
                    }
                    (BlockShape::Sampled(_), Some(f)) => Twist::Tracks(f),
                    _ => Twist::Rigid,
                };
                Probe {
                    block: b,
                    start: via.supports[k],
                    length: l,
                    twist,
                }
            })
            .collect();
        Some(TwistProbes {
            probes,
            offs: (0..via.blocks.len()).map(|k| sys.block_offset(k)).collect(),
            method,
            lateral: (0..sys.tyres()).map(|i| sys.tyre_lateral(i)).collect(),
            girders,
        })
    }

    /// No peaks yet, for every span.
    pub fn no_peaks(&self) -> TorsionPeaks {
        let n = self.probes.len();
        TorsionPeaks {
            twist: vec![0.0; n],
            edge: vec![[f64::NEG_INFINITY; 2]; n],
        }
    }

    /// The eccentric moment `sum_i F_i e_i IL_M(L/2, a_i)` of the tyres on span `k`, N m^2.
    fn eccentric_moment(&self, p: &Probe, state: &State<'_>) -> f64 {
        let mut me = 0.0;
        for (i, ((&s, &x), &f)) in state
            .tyre_block
            .iter()
            .zip(state.tyre_x)
            .zip(state.tyre_forces)
            .enumerate()
        {
            if s == p.block {
                me += f * self.lateral[i] * moment_influence(p.length, p.length / 2.0, x - p.start);
            }
        }
        me
    }

    /// Midspan twist of span `k` (rad; `None` where it does not twist) and its eccentric
    /// moment (N m^2; `None` off a simple span) in `state`.
    pub fn eval(&self, k: usize, state: &State<'_>) -> (Option<f64>, Option<f64>) {
        let p = &self.probes[k];
        let o = self.offs[p.block];
        match &p.twist {
            Twist::Modes {
                rows,
                theta,
                twozw,
                inv_w2,
                rigidity,
            } => {
                let r = o + rows.start..o + rows.end;
                let (eta, etd, etdd) = (&state.u[r.clone()], &state.v[r.clone()], &state.a[r]);
                let th = match self.method {
                    StaticMethod::Modal => theta.iter().zip(eta).map(|(t, e)| t * e).sum(),
                    StaticMethod::Exact => {
                        let mut th = -self.eccentric_moment(p, state) / rigidity;
                        for n in 0..theta.len() {
                            th -= theta[n] * (etdd[n] + twozw[n] * etd[n]) * inv_w2[n];
                        }
                        th
                    }
                };
                (Some(th), Some(-rigidity * th))
            }
            Twist::Tracks(f) => {
                let eta = &state.u[o..o + f.len()];
                (Some(f.iter().zip(eta).map(|(a, b)| a * b).sum()), None)
            }
            Twist::Rigid => (None, Some(self.eccentric_moment(p, state))),
        }
    }

    /// Record span `k` with its bending moment `moment` (N m) into `pk`.
    pub fn record(&self, k: usize, state: &State<'_>, moment: f64, pk: &mut TorsionPeaks) {
        let (th, me) = self.eval(k, state);
        if let Some(th) = th {
            pk.twist[k] = pk.twist[k].max(th.abs());
        }
        if let (Some(g), Some(me)) = (&self.girders, me) {
            let e = g.edge_moments(moment, me);
            for (peak, e) in pk.edge[k].iter_mut().zip(e) {
                *peak = peak.max(e);
            }
        }
    }

    /// A span at rest (not reached, or retired) into `pk`: zero twist and edge moments.
    pub fn record_rest(&self, k: usize, pk: &mut TorsionPeaks) {
        if self.girders.is_some() {
            for peak in &mut pk.edge[k] {
                *peak = peak.max(0.0);
            }
        }
    }

    /// Whether span `k`'s free vibration with no load on it can no longer raise its torsional
    /// peaks in `pk`, given `mb`, a bound on its future midspan bending moment: the torsional
    /// modal energy does not grow either, so `|theta| <= sum_n |theta_n| A_n` with `A_n =
    /// sqrt(eta_n^2 + (eta_n' / omega_n)^2)`.
    pub fn settled(&self, k: usize, state: &State<'_>, mb: f64, pk: &TorsionPeaks) -> bool {
        let p = &self.probes[k];
        let o = self.offs[p.block];
        let tb = match &p.twist {
            Twist::Modes {
                rows,
                theta,
                inv_w2,
                ..
            } => (0..theta.len())
                .map(|n| {
                    let (e, ed) = (state.u[o + rows.start + n], state.v[o + rows.start + n]);
                    theta[n].abs() * (e * e + ed * ed * inv_w2[n]).sqrt()
                })
                .sum::<f64>(),
            // Only blocks of one span retire, and a modal file's is over the whole deck.
            Twist::Tracks(_) => return false,
            Twist::Rigid => 0.0,
        };
        let rigidity = match &p.twist {
            Twist::Modes { rigidity, .. } => *rigidity,
            _ => 0.0,
        };
        let twist_ok = matches!(p.twist, Twist::Rigid) || tb < pk.twist[k];
        let edge_ok = self.girders.is_none_or(|g| {
            let bound = mb / g.count as f64 + g.edge_y() / g.sum_y2() * rigidity * tb;
            pk.edge[k].iter().all(|&e| bound < e)
        });
        twist_ok && edge_ok
    }

    /// The results of every span from the peaks of a run.
    pub fn results(&self, sys: &CoupledSystem, pk: &TorsionPeaks) -> Vec<SpanTorsion> {
        (0..self.probes.len())
            .map(|k| {
                let p = &self.probes[k];
                let twists = !matches!(p.twist, Twist::Rigid);
                let stat = static_torsion(sys, self, k);
                let edge = |s: usize| {
                    self.girders.map(|_| EdgeMoment {
                        max_total_moment_nm: pk.edge[k][s],
                        max_static_moment_nm: stat.edge[s],
                        daf: pk.edge[k][s] / stat.edge[s],
                    })
                };
                SpanTorsion {
                    index: k + 1,
                    max_abs_twist_rad: twists.then_some(pk.twist[k]),
                    max_static_abs_twist_rad: stat.twist,
                    left_edge: edge(0),
                    right_edge: edge(1),
                }
            })
            .collect()
    }
}

/// The static torsional peaks of one span.
struct StaticTorsion {
    twist: Option<f64>,
    edge: [f64; 2],
}

/// The static midspan moment and eccentric moment at one value of a static search's
/// parameter (the front axle's position, or the run's time).
type MomentsAt<'a> = dyn Fn(f64) -> (f64, f64) + 'a;

/// The static peaks of span `k` under the static wheel loads driven across (under traffic,
/// every vehicle's at each instant of the run): its largest
/// |twist| (a span with torsional modes) and its edge girders' largest moments, by the
/// probes' recovery (exact influence lines, or the truncated modal series of the retained
/// modes with [`StaticMethod::Modal`]). The exact lines are piecewise linear in the vehicle's
/// position, so their extremes are at a tyre on a support or at midspan, searched exactly; the
/// modal series are maximized over those points and a scan of 4000 positions.
fn static_torsion(sys: &CoupledSystem, tp: &TwistProbes, k: usize) -> StaticTorsion {
    let p = &tp.probes[k];
    let blk = &sys.viaduct.blocks[p.block];
    let tyres = &sys.vehicle.tyres;
    let l = p.length;
    let span: Option<&SpanModel> = blk.sine_model();
    let modal = tp.method == StaticMethod::Modal;
    // Per unit downward load at local `a`: the midspan moment, and the midspan twist per unit
    // eccentricity times -GJ (the eccentric moment per N m of torque).
    let moment = |a: f64| -> f64 {
        match span {
            Some(s) if modal => {
                if (0.0..=l).contains(&a) {
                    s.moment_influence_modal(l / 2.0, a)
                } else {
                    0.0
                }
            }
            _ => moment_influence(l, l / 2.0, a),
        }
    };
    let eccentric = |a: f64| -> f64 {
        match (&p.twist, span) {
            (Twist::Modes { .. }, _) if modal && !(0.0..=l).contains(&a) => 0.0,
            (Twist::Modes { theta, inv_w2, .. }, Some(s)) if modal => {
                // -GJ sum_n theta_n(L/2) theta_n(a) / omega_n^2 per unit torque.
                let t = s.torsion.as_ref().expect("torsional modes");
                let mut th = vec![0.0; theta.len()];
                s.twist_shapes_into(a, &mut th);
                t.torsion.rigidity
                    * (0..theta.len())
                        .map(|n| theta[n] * th[n] * inv_w2[n])
                        .sum::<f64>()
            }
            // Exact, or a deck rigid in torsion: the exact line.
            _ => moment_influence(l, l / 2.0, a),
        }
    };
    let rigidity = match &p.twist {
        Twist::Modes { rigidity, .. } => Some(*rigidity),
        _ => None,
    };
    // The midspan moment and eccentric moment with tyre i at `local(i)` from the span's start.
    let at_places = |local: &dyn Fn(usize) -> f64| -> (f64, f64) {
        let (mut m, mut me) = (0.0, 0.0);
        for (i, c) in tyres.iter().enumerate() {
            let a = local(i);
            m += c.static_load_n * moment(a);
            me += c.static_load_n * tp.lateral[i] * eccentric(a);
        }
        (m, me)
    };
    let lines = static_search::Lines {
        region: (p.start, p.start + l),
        breaks: &[p.start, p.start + l / 2.0, p.start + l],
        jumps: false,
        piecewise_linear: !modal,
    };
    // One vehicle from the approach: over its front axle X from the span's start, tyre i at
    // X - offset_i; traffic: over the run's instants, every tyre at its place.
    let (xs, at): (Vec<f64>, Box<MomentsAt>) = match static_search::search(sys, lines) {
        Search::Front => {
            let mut xs: Vec<f64> = tyres
                .iter()
                .flat_map(|c| [0.0, l / 2.0, l].map(|b| b + c.offset_m))
                .collect();
            if modal {
                let max_off = tyres.iter().map(|c| c.offset_m).fold(0.0, f64::max);
                let n = 4000;
                xs.extend((0..=n).map(|i| (l + max_off) * i as f64 / n as f64));
            }
            (xs, Box::new(move |x| at_places(&|i| x - tyres[i].offset_m)))
        }
        Search::Time(instants) => (
            instants.points,
            Box::new(move |t| at_places(&|i| sys.tyre_position(i, t) - p.start)),
        ),
    };
    let (mut twist, mut edge) = (0.0f64, [f64::NEG_INFINITY; 2]);
    for &x in &xs {
        let (m, me) = at(x);
        if let Some(gj) = rigidity {
            twist = twist.max((me / gj).abs());
        }
        if let Some(g) = &tp.girders {
            let e = g.edge_moments(m, me);
            edge = [edge[0].max(e[0]), edge[1].max(e[1])];
        }
    }
    StaticTorsion {
        twist: rigidity.map(|_| twist),
        edge,
    }
}

/// An observer that adds the twist and edge-girder columns of [`TwistProbes`] (see the module
/// docs) to the history `inner` records, computed from each sample's state as the run's
/// extremes are; without probes it passes everything through.
pub struct TwistObserver<'o> {
    inner: &'o mut dyn Observer,
    probes: Option<TwistProbes>,
    /// The spans that twist, 0-based.
    twisting: Vec<usize>,
    /// The sample's other columns, then these.
    row: Vec<f64>,
}

impl<'o> TwistObserver<'o> {
    /// `inner` with the columns of `probes`, if any.
    pub fn new(inner: &'o mut dyn Observer, probes: Option<TwistProbes>) -> TwistObserver<'o> {
        let twisting = probes.as_ref().map_or(Vec::new(), |p| {
            (0..p.probes.len())
                .filter(|&k| !matches!(p.probes[k].twist, Twist::Rigid))
                .collect()
        });
        TwistObserver {
            inner,
            probes,
            twisting,
            row: Vec::new(),
        }
    }

    /// The names of the columns this observer adds.
    pub fn columns(&self) -> Vec<String> {
        let Some(p) = &self.probes else {
            return Vec::new();
        };
        let mut c: Vec<String> = self
            .twisting
            .iter()
            .map(|k| format!("theta{}_rad", k + 1))
            .collect();
        if p.girders.is_some() {
            for k in 1..=p.probes.len() {
                c.push(format!("Mleft{k}_nm"));
                c.push(format!("Mright{k}_nm"));
            }
        }
        c
    }
}

impl Observer for TwistObserver<'_> {
    fn records(&self) -> bool {
        self.inner.records()
    }

    fn begin(&mut self, layout: &Layout) -> io::Result<()> {
        let mut layout = layout.clone();
        layout.sections.extend(self.columns());
        self.inner.begin(&layout)
    }

    fn sample(&mut self, sample: &Sample<'_>) -> io::Result<()> {
        let (Some(p), Some(st)) = (&self.probes, sample.state) else {
            return self.inner.sample(sample);
        };
        self.row.clear();
        self.row.extend_from_slice(sample.sections);
        // A span at rest (not reached, or retired) has no twist and no edge moment, as the
        // run records it.
        let active = |k: usize| st.span_active[k];
        for &k in &self.twisting {
            let th = if active(k) { p.eval(k, st).0 } else { None };
            self.row.push(th.unwrap_or(0.0));
        }
        if let Some(g) = &p.girders {
            for k in 0..p.probes.len() {
                let e = match active(k) {
                    true => match p.eval(k, st).1 {
                        Some(me) => g.edge_moments(sample.midspan[k].moment, me),
                        None => [0.0; 2],
                    },
                    false => [0.0; 2],
                };
                self.row.extend(e);
            }
        }
        let row = std::mem::take(&mut self.row);
        let r = self.inner.sample(&Sample {
            sections: &row,
            ..*sample
        });
        self.row = row;
        r
    }

    fn progress(&mut self, step: usize, steps: usize) {
        self.inner.progress(step, steps);
    }
}
