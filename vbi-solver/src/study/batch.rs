//! Many crossings of one vehicle over one span layout at one speed, by superposition.
//!
//! The coupled system is linear in its loads and in its road profile, and for a given vehicle,
//! span layout, speed and time step the sequence of system matrices (tyre positions, shape
//! vectors, contact matrix and its factorization) is the same whatever the hog height or the
//! roughness realization. Every response of a case with hog height `h` and roughness
//! realization `s` is therefore
//!
//! ```text
//! x(t) = x_W(t) + (h / h_1) x_H(t) + x_R(s)(t)
//! ```
//!
//! with `x_W` the crossing under the static wheel loads on a flat road, `x_H` the crossing of
//! the weightless vehicle over the unit hog `h_1` (the same shape on every span), and `x_R(s)`
//! the crossing of the weightless vehicle over realization `s` alone. The midspan moment,
//! deflection and acceleration are linear in the state and the tyre forces (both recoveries of
//! [`StaticMethod`](crate::crossing::response::StaticMethod)), so a group of `n_h` hogs times `n_s`
//! realizations costs `2 + n_s` crossings that keep their histories, plus a pass over the
//! histories per case, instead of `n_h n_s` crossings. The test `tests/batch.rs` proves the
//! shortcut gives the same DAFs as direct runs.
//!
//! Groups with no more cases than components are run directly ([`crate::crossing::response::cross`]),
//! which keeps the solver's retirement of spans the vehicle has left.
//!
//! The crossings here run in SIMD lanes (`crossing::lane_runs`, four crossings of one shape a
//! [`Lockstep`](crate::crossing::integrate::Lockstep)): a group's component crossings, and
//! with [`superpose_many`] those of several groups of one vehicle; the long crossing of
//! [`prefix_viaducts`], its branches as they leave it, and with [`prefix_viaducts_many`] the
//! long crossings of several items side by side. This is exact, not an approximation: a
//! crossing in a lane is bit for bit its own [`FastStepper`] stepped alone, and each crossing's
//! histories or peaks are recorded from its own states only, so the results equal those of
//! [`Stepping::Alone`] to the last bit (test
//! `superposed_groups_and_prefix_viaducts_in_lanes_are_their_steppers_alone`).

// Numeric kernels index parallel arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use kane_core::numeric::LinearVehicle;

use crate::bridge::profile::{Hog, RoadProfile, Roughness};
use crate::crossing::coupling::{Contact, CoupledSystem};
use crate::crossing::integrate::{FastStepper, IntegrationError, State, Stepper, default_dt};
pub use crate::crossing::lane_runs::Stepping;
use crate::crossing::lane_runs::{Run, step_all};
use crate::crossing::response::{
    Crossing, CrossingOptions, Midspan, MidspanProbes, SpanResult, TyreForces, cross,
    cross_lockstep, static_peaks, tyre_forces,
};
use crate::crossing::scenario::{Scenario, ScenarioError};

/// Why a batch failed.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    /// A scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The integration failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// The cases do not share what the batch shares.
    #[error("batch: {0}")]
    Mismatch(String),
}

/// Per-span hog heights (m) of a scenario.
fn hog_heights(s: &Scenario) -> Vec<f64> {
    s.lengths()
        .iter()
        .map(|l| s.hog_mm.map_or(l / 400.0, |h| h / 1000.0))
        .collect()
}

/// Whether `s` can be batched: one vehicle, sine hogs only, no extra profile table, glued
/// tyres (separating ones are not linear, so their crossings do not superpose).
pub fn batchable(s: &Scenario) -> bool {
    s.hog_csv.is_none()
        && s.profile_csv.is_none()
        && !s.has_traffic()
        && s.contact == Contact::Linear
}

/// The part of a scenario that a batch shares: everything but hog height and seed.
pub fn group_key(s: &Scenario) -> String {
    let mut g = s.clone();
    g.hog_mm = Some(0.0);
    g.seed = 0;
    g.to_ron()
}

/// Time step of scenario `s` with `vehicle` (its own `dt_s` or the default rule).
pub fn time_step(s: &Scenario, vehicle: &LinearVehicle) -> Result<f64, BatchError> {
    Ok(match s.dt_s {
        Some(dt) => dt,
        None => default_dt(&s.couple(vehicle.clone())?),
    })
}

/// One crossing run directly, as `vbi run` does.
pub fn direct(s: &Scenario, vehicle: &LinearVehicle) -> Result<Crossing, BatchError> {
    let sys = s.couple(vehicle.clone())?;
    Ok(cross(&sys, &s.options(false))?)
}

/// [`direct`] for each of `cases`, the crossings of one shape stepped together in SIMD lanes
/// ([`cross_lockstep`]): each result bit for bit the one [`direct`] gives, in the order given.
pub fn direct_many(
    cases: &[&Scenario],
    vehicle: &LinearVehicle,
) -> Vec<Result<Crossing, BatchError>> {
    let systems: Vec<Result<CoupledSystem, ScenarioError>> =
        cases.iter().map(|s| s.couple(vehicle.clone())).collect();
    let opts: Vec<_> = cases.iter().map(|s| s.options(false)).collect();
    let pairs: Vec<_> = systems
        .iter()
        .zip(&opts)
        .filter_map(|(s, o)| s.as_ref().ok().map(|s| (s, o)))
        .collect();
    let mut crossed = cross_lockstep(&pairs).into_iter();
    systems
        .into_iter()
        .map(|s| match s {
            Err(e) => Err(e.into()),
            Ok(_) => Ok(crossed.next().expect("a crossing per system")?),
        })
        .collect()
}

/// How a group is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// One crossing per case.
    Direct,
    /// Component crossings and superposition.
    Superpose,
}

/// Whether a case's hog is a multiple of the unit hog (1 mm on every span).
fn uniform_hog(s: &Scenario) -> bool {
    let h = hog_heights(s);
    h.iter().all(|&x| x == h[0])
}

/// Seeds of the roughness realizations of a group (first occurrence order).
fn seeds_of(cases: &[Scenario]) -> Vec<u64> {
    let mut seeds: Vec<u64> = Vec::new();
    if cases.first().is_some_and(|c| c.roughness.is_some()) {
        for c in cases {
            if !seeds.contains(&c.seed) {
                seeds.push(c.seed);
            }
        }
    }
    seeds
}

/// Component crossings superposition needs for `cases`: static loads, unit hog, one per seed.
fn components(cases: &[Scenario]) -> usize {
    let any_hog = cases
        .iter()
        .any(|c| hog_heights(c).iter().any(|&h| h != 0.0));
    1 + usize::from(any_hog) + seeds_of(cases).len()
}

/// The mode for a whole group (decide on the full group, then run any subset of it with that
/// mode, so a resumed or sharded sweep computes every case the same way): superposition when
/// it needs fewer crossings than the cases and every case can be superposed.
pub fn plan(group: &[Scenario]) -> Mode {
    if group.len() > components(group) && group.iter().all(|c| batchable(c) && uniform_hog(c)) {
        Mode::Superpose
    } else {
        Mode::Direct
    }
}

/// Crossings needed for `cases` under `mode`: `(crossings, cases)`.
pub fn cost(cases: &[Scenario], mode: Mode) -> (usize, usize) {
    match mode {
        Mode::Direct => (cases.len(), cases.len()),
        Mode::Superpose => (components(cases), cases.len()),
    }
}

/// Result of a group: the time step used and the per-span results of each case, in order.
#[derive(Clone, Debug)]
pub struct GroupResult {
    /// Time step, s.
    pub dt: f64,
    /// Per-span results of each case, in the order of the cases.
    pub case_results: Vec<Vec<SpanResult>>,
    /// Each case's tyre forces over its crossing (least and largest, whether a tyre lifted
    /// off), in the order of the cases: what says that a case's DAFs are those of a glued
    /// model whose tyres pulled on the road.
    pub tyres: Vec<Vec<TyreForces>>,
}

/// Per-span results of every scenario in `cases`, which must share [`group_key`]; in the order
/// given. A case's numbers depend only on the case and `mode` (each component crossing depends
/// only on the group's shared part, the unit hog and its own seed).
pub fn run_group(
    cases: &[Scenario],
    vehicle: &LinearVehicle,
    mode: Mode,
) -> Result<GroupResult, BatchError> {
    if cases.is_empty() {
        return Ok(GroupResult {
            dt: 0.0,
            case_results: Vec::new(),
            tyres: Vec::new(),
        });
    }
    match mode {
        Mode::Direct => {
            same_group(cases)?;
            let mut dt = 0.0;
            let (mut spans, mut tyres) = (Vec::new(), Vec::new());
            for c in cases {
                let r = direct(c, vehicle)?;
                dt = r.dt;
                spans.push(r.span_results);
                tyres.push(r.tyres);
            }
            Ok(GroupResult {
                dt,
                case_results: spans,
                tyres,
            })
        }
        Mode::Superpose => superpose_many(&[cases], vehicle, Stepping::Lanes)
            .pop()
            .expect("a result per group"),
    }
}

/// Refuse `cases` that do not share [`group_key`].
fn same_group(cases: &[Scenario]) -> Result<(), BatchError> {
    let key = cases.first().map(group_key);
    if cases.iter().any(|c| Some(group_key(c)) != key) {
        return Err(BatchError::Mismatch(
            "cases differ in more than hog height and seed".into(),
        ));
    }
    Ok(())
}

/// Midspan and tyre-force histories of one component crossing: `m[k * n + step]` for span
/// `k` of `n` steps, `f[i * n + step]` for tyre `i`.
struct Histories {
    n: usize,
    m: Vec<f64>,
    y: Vec<f64>,
    a: Vec<f64>,
    f: Vec<f64>,
    /// Every span's response at the instant being put.
    now: Vec<Midspan>,
}

impl Histories {
    /// Zero histories of `ns` spans and `nt` tyres over `n` instants.
    fn new(ns: usize, nt: usize, n: usize) -> Histories {
        Histories {
            n,
            m: vec![0.0; ns * n],
            y: vec![0.0; ns * n],
            a: vec![0.0; ns * n],
            f: vec![0.0; nt * n],
            now: vec![Midspan::default(); ns],
        }
    }

    /// Record the instant `st` (at its step) from the midspans `probes`.
    fn put(&mut self, probes: &MidspanProbes, st: &State<'_>) {
        let (n, step) = (self.n, st.step);
        probes.eval_all(st, &mut self.now);
        for (k, r) in self.now.iter().enumerate() {
            self.m[k * n + step] = r.moment;
            self.y[k * n + step] = r.deflection;
            self.a[k * n + step] = r.acceleration;
        }
        for (i, &f) in st.tyre_forces.iter().enumerate() {
            self.f[i * n + step] = f;
        }
    }
}

/// The unit hog: 1 mm on every span.
const UNIT_HOG_M: f64 = 1.0e-3;

/// A superposed group before its components are crossed.
struct Superposition<'c> {
    cases: &'c [Scenario],
    seeds: Vec<u64>,
    dt: f64,
    opts: CrossingOptions,
    /// The component crossings: the static loads on a flat road, then the weightless vehicle
    /// over the unit hog (when a case has a hog), then over each seed's roughness.
    systems: Vec<CoupledSystem>,
    /// Whether `systems[1]` is the unit hog's.
    any_hog: bool,
}

/// The component systems of the group `cases`, checked for superposition.
fn superposition<'c>(
    cases: &'c [Scenario],
    vehicle: &LinearVehicle,
) -> Result<Superposition<'c>, BatchError> {
    let Some(first) = cases.first() else {
        return Err(BatchError::Mismatch("a group without cases".into()));
    };
    same_group(cases)?;
    if !cases.iter().all(|c| batchable(c) && uniform_hog(c)) {
        return Err(BatchError::Mismatch(
            "superposition needs sine hogs of one height on every span".into(),
        ));
    }
    let any_hog = cases
        .iter()
        .any(|c| hog_heights(c).iter().any(|&h| h != 0.0));
    let seeds = seeds_of(cases);
    // The time step of the full system (the roughness raises the governing frequency); the
    // components must all use it.
    let dt = time_step(first, vehicle)?;
    let viaduct = first.viaduct()?;
    let ns = viaduct.len();
    let weightless = {
        let mut v = vehicle.clone();
        for c in &mut v.tyres {
            c.static_load_n = 0.0;
        }
        v
    };
    let speed = first.speed_ms();
    let couple = |veh: &LinearVehicle, profile: RoadProfile| {
        // In the case's lane, as its own crossing (`Scenario::couple`): a modal file's
        // shapes along the wheel tracks see where the wheels run.
        CoupledSystem::new(veh.clone(), viaduct.clone(), profile, speed)
            .and_then(|s| s.with_lane_offset(first.lane_offset_m))
            .map_err(ScenarioError::from)
    };
    let mut systems = vec![couple(vehicle, RoadProfile::smooth(&viaduct))?];
    if any_hog {
        let hogs = vec![Hog::Sine(UNIT_HOG_M); ns];
        let p = RoadProfile::with_hogs(&viaduct, &hogs, None).map_err(ScenarioError::from)?;
        systems.push(couple(&weightless, p)?);
    }
    if let Some(class) = first.roughness {
        for &seed in &seeds {
            let hogs = vec![Hog::None; ns];
            // Each wheel track's road as the case's own (`Scenario::profile`).
            let r = Roughness {
                joints: first.roughness_joints,
                tracks: first.roughness_tracks,
                ..Roughness::new(class, seed)
            };
            let p =
                RoadProfile::with_hogs(&viaduct, &hogs, Some(&r)).map_err(ScenarioError::from)?;
            systems.push(couple(&weightless, p)?);
        }
    }
    Ok(Superposition {
        cases,
        seeds,
        dt,
        opts: first.options(false),
        systems,
        any_hog,
    })
}

/// [`run_group`] by superposition for each of `groups` (every group's cases sharing
/// [`group_key`], superposable): all their component crossings stepped as `stepping` says
/// (in lanes, a sweep's consecutive groups share them). The results, in the order of the
/// groups, are bit for bit the same either way.
pub fn superpose_many(
    groups: &[&[Scenario]],
    vehicle: &LinearVehicle,
    stepping: Stepping,
) -> Vec<Result<GroupResult, BatchError>> {
    let parts: Vec<_> = groups.iter().map(|g| superposition(g, vehicle)).collect();
    let probes: Vec<Vec<MidspanProbes>> = parts
        .iter()
        .map(|p| match p {
            Ok(p) => (p.systems.iter())
                .map(|s| MidspanProbes::new(s, p.opts.static_method))
                .collect(),
            Err(_) => Vec::new(),
        })
        .collect();
    // Per group, its components' histories, or its first failure (in component order).
    let mut hists: Vec<Vec<Option<Histories>>> = Vec::with_capacity(parts.len());
    let mut failed: Vec<Option<(usize, IntegrationError)>> = parts.iter().map(|_| None).collect();
    let mut runs = Vec::new();
    for (g, p) in parts.iter().enumerate() {
        let Ok(p) = p else {
            hists.push(Vec::new());
            continue;
        };
        hists.push(p.systems.iter().map(|_| None).collect());
        let mut mine = Vec::with_capacity(p.systems.len());
        for (c, sys) in p.systems.iter().enumerate() {
            match FastStepper::new(sys, p.opts.newmark, p.dt) {
                Ok(f) => {
                    let steps = (sys.duration() / p.dt).ceil() as usize;
                    let nt = sys.vehicle.tyres.len();
                    let mut h = Histories::new(sys.viaduct.len(), nt, steps + 1);
                    h.put(&probes[g][c], &f.state());
                    mine.push(Run {
                        stepper: f,
                        end: steps,
                        tag: (g, c, h),
                    });
                }
                Err(e) => {
                    failed[g] = Some((c, e));
                    mine.clear();
                    break;
                }
            }
        }
        runs.extend(mine);
    }
    let mut watch = |t: &mut (usize, usize, Histories), f: &mut FastStepper<'_>, _: &mut Vec<_>| {
        t.2.put(&probes[t.0][t.1], &f.state());
        Ok(())
    };
    for ((g, c, h), r) in step_all(runs, stepping, &mut watch) {
        match r {
            Ok(()) => hists[g][c] = Some(h),
            Err(e) => {
                if failed[g].as_ref().is_none_or(|(c0, _)| c < *c0) {
                    failed[g] = Some((c, e));
                }
            }
        }
    }
    parts
        .into_iter()
        .zip(hists)
        .zip(failed)
        .map(|((p, h), failed)| {
            let p = p?;
            if let Some((_, e)) = failed {
                return Err(e.into());
            }
            let h: Vec<Histories> = h
                .into_iter()
                .map(|h| h.expect("every component crossed"))
                .collect();
            Ok(combine(&p, &h))
        })
        .collect()
}

/// Each tyre's least and largest force over a superposed group's crossing on one road, for
/// every hog scale of `scales`: the force of tyre `i` at instant `t` is
/// `f(t, s) = w(t) + s h(t) + r(t)` (weight, unit hog scaled by `s`, road; `h` none without a
/// hog, `r` none on a smooth road), the least and largest exactly those of a search of every
/// instant.
///
/// Searching every instant for every scale costs `scales x steps` per tyre, more than the
/// crossings for a Fig. 5 group of 71 hogs. So the instants are taken in blocks of
/// [`FORCE_BLOCK`], each with the range of `w + r` and of `h` over it, which bound its forces
/// at any scale from below and above; a scale searches the block of the lowest bound, then
/// only the blocks whose bound is below the least force found. The
/// bounds are widened by 1e-9 of the forces' size, far more than the round-off between the
/// bound and the force, so no block that holds the least force is passed over. Per tyre,
/// `(least, largest)` per scale.
fn force_extremes(
    w: &Histories,
    h: Option<&Histories>,
    r: Option<&Histories>,
    scales: &[f64],
) -> Vec<Vec<(f64, f64)>> {
    let n = w.n;
    let nt = w.f.len() / n;
    let blocks = n.div_ceil(FORCE_BLOCK);
    (0..nt)
        .map(|i| {
            let o = i * n;
            let f = |t: usize, s: f64| {
                let mut f = w.f[o + t];
                if let Some(h) = h {
                    f += s * h.f[o + t];
                }
                if let Some(r) = r {
                    f += r.f[o + t];
                }
                f
            };
            // Per block, the ranges of `w + r` and `h`.
            let range = |x: &dyn Fn(usize) -> f64, b: usize| {
                let ts = b * FORCE_BLOCK..((b + 1) * FORCE_BLOCK).min(n);
                ts.map(x)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        (lo.min(v), hi.max(v))
                    })
            };
            let base = |t: usize| w.f[o + t] + r.map_or(0.0, |r| r.f[o + t]);
            let unit = |t: usize| h.map_or(0.0, |h| h.f[o + t]);
            let a: Vec<(f64, f64)> = (0..blocks).map(|b| range(&base, b)).collect();
            let u: Vec<(f64, f64)> = (0..blocks).map(|b| range(&unit, b)).collect();
            let big = |x: (f64, f64)| x.0.abs().max(x.1.abs());
            let (a_size, u_size) = (
                a.iter().copied().map(big).fold(0.0, f64::max),
                u.iter().copied().map(big).fold(0.0, f64::max),
            );
            // Each block's bound at one scale and sign, reused.
            let mut bounds = vec![0.0; blocks];
            scales
                .iter()
                .map(|&s| {
                    let margin = 1e-9 * (a_size + s.abs() * u_size);
                    let mut out = (f64::INFINITY, f64::NEG_INFINITY);
                    for sign in [1.0, -1.0] {
                        // The least `sign f` of block `b` is at least `bound(b)`.
                        let bound = |b: usize| {
                            let (a, u) = (a[b], u[b]);
                            let (a, u) = if sign > 0.0 {
                                (a, u)
                            } else {
                                ((-a.1, -a.0), (-u.1, -u.0))
                            };
                            a.0 + if s >= 0.0 { s * u.0 } else { s * u.1 } - margin
                        };
                        let search = |b: usize| {
                            (b * FORCE_BLOCK..((b + 1) * FORCE_BLOCK).min(n))
                                .map(|t| sign * f(t, s))
                                .fold(f64::INFINITY, f64::min)
                        };
                        for (b, x) in bounds.iter_mut().enumerate() {
                            *x = bound(b);
                        }
                        let first = (0..blocks)
                            .min_by(|&x, &y| bounds[x].total_cmp(&bounds[y]))
                            .expect("a crossing has instants");
                        let mut least = search(first);
                        for b in 0..blocks {
                            if b != first && bounds[b] <= least {
                                least = least.min(search(b));
                            }
                        }
                        if sign > 0.0 {
                            out.0 = least;
                        } else {
                            out.1 = -least;
                        }
                    }
                    out
                })
                .collect()
        })
        .collect()
}

/// Instants per block of [`force_extremes`]: about the square root of a crossing's steps, so
/// that the bounds and the blocks searched cost alike.
const FORCE_BLOCK: usize = 32;

/// Each case of a superposed group from its components' histories `h` (in the order of
/// [`Superposition::systems`]).
fn combine(p: &Superposition<'_>, h: &[Histories]) -> GroupResult {
    let sys_w = &p.systems[0];
    let ns = sys_w.viaduct.len();
    let (hw, hh) = (&h[0], p.any_hog.then(|| &h[1]));
    let hr = &h[1 + usize::from(p.any_hog)..];
    // Static peaks: depend on the static loads and the spans only.
    let mut statics: Vec<(f64, f64)> = Vec::with_capacity(ns);
    for k in 0..ns {
        if k > 0
            && sys_w.viaduct.is_simple()
            && sys_w.viaduct.spans[k] == sys_w.viaduct.spans[k - 1]
        {
            statics.push(statics[k - 1]);
        } else {
            statics.push(static_peaks(sys_w, k, p.opts.static_method));
        }
    }
    let n = hw.n;
    // The scale of the unit hog in case `c`: its hog in mm (the same on every span, checked by
    // the mode); 0 where the group has no hog component.
    let scale_of = |c: &Scenario| {
        if hh.is_some() {
            hog_heights(c)[0] / UNIT_HOG_M
        } else {
            0.0
        }
    };
    // Per road of the group (the smooth road, or each seed's), the hog scales of its cases
    // and each tyre's extreme forces at each.
    type Road = (Option<u64>, Vec<f64>, Vec<Vec<(f64, f64)>>);
    let roads: Vec<Road> = {
        let seeds: Vec<Option<u64>> = if hr.is_empty() {
            vec![None]
        } else {
            p.seeds.iter().copied().map(Some).collect()
        };
        (seeds.iter().enumerate())
            .map(|(j, &seed)| {
                let on = |c: &&Scenario| seed.is_none_or(|s| c.seed == s);
                let mut scales: Vec<f64> = (p.cases.iter().filter(on)).map(scale_of).collect();
                scales.sort_by(f64::total_cmp);
                scales.dedup();
                let r = seed.map(|_| &hr[j]);
                let extremes = force_extremes(hw, hh, r, &scales);
                (seed, scales, extremes)
            })
            .collect()
    };
    let mut out = Vec::with_capacity(p.cases.len());
    let mut tyres = Vec::with_capacity(p.cases.len());
    for c in p.cases {
        let scale = scale_of(c);
        let r = if c.roughness.is_some() {
            let j = (p.seeds.iter())
                .position(|&s| s == c.seed)
                .expect("seed collected");
            Some(&hr[j])
        } else {
            None
        };
        let mut spans = Vec::with_capacity(ns);
        for k in 0..ns {
            let (mut mm, mut my, mut ma) = (f64::NEG_INFINITY, f64::NEG_INFINITY, 0.0f64);
            let o = k * n;
            for t in o..o + n {
                let (mut m, mut y, mut a) = (hw.m[t], hw.y[t], hw.a[t]);
                if let Some(hh) = hh {
                    m += scale * hh.m[t];
                    y += scale * hh.y[t];
                    a += scale * hh.a[t];
                }
                if let Some(r) = r {
                    m += r.m[t];
                    y += r.y[t];
                    a += r.a[t];
                }
                mm = mm.max(m);
                my = my.max(-y);
                ma = ma.max(a.abs());
            }
            spans.push(SpanResult::from_peaks(k + 1, (mm, my, ma), statics[k]));
        }
        out.push(spans);
        // The tyre forces are linear in the loads and the road as the midspan responses are.
        let (_, scales, extremes) = (roads.iter())
            .find(|(seed, _, _)| seed.is_none_or(|s| s == c.seed))
            .expect("road collected");
        let k = (scales.iter().position(|&x| x == scale)).expect("scale collected");
        let (lo, hi): (Vec<f64>, Vec<f64>) = extremes.iter().map(|e| e[k]).unzip();
        tyres.push(tyre_forces(sys_w, &lo, &hi, None));
    }
    GroupResult {
        dt: p.dt,
        case_results: out,
        tyres,
    }
}

/// Per-span results of the viaducts of `1..=n_max` equal spans of `s` (its `spans` ignored,
/// one vehicle),
/// from one crossing of the `n_max`-span viaduct: the `n`-span crossing is the same as the
/// long one until the front axle leaves span `n` (later spans are untouched), so at that step
/// the state is handed to a stepper of the `n`-span system ([`FastStepper::set_state`]), which
/// finishes the `n`-span run. Costs about one long crossing plus `n_max - 1` tails of one
/// vehicle length, instead of `n_max (n_max + 1) / 2` span crossings. Result `n - 1` is the
/// `n`-span viaduct. `tests/study.rs` checks it against direct runs.
pub fn prefix_viaducts(
    s: &Scenario,
    vehicle: &LinearVehicle,
    n_max: usize,
) -> Result<GroupResult, BatchError> {
    prefix_viaducts_many(&[(s, n_max)], vehicle, Stepping::Lanes)
        .pop()
        .expect("a result per item")
}

/// Peaks per span of a prefix run: moment, downward deflection, |acceleration|.
type Peaks = Vec<(f64, f64, f64)>;

/// One item of [`prefix_viaducts_many`] before it is crossed.
struct Prefix {
    dt: f64,
    opts: CrossingOptions,
    /// `systems[n - 1]`: the viaduct of `n` spans; the last is the long crossing's.
    systems: Vec<CoupledSystem>,
    probes: Vec<MidspanProbes>,
    /// Where each span ends, m.
    ends: Vec<f64>,
    /// The static peaks of a span (all are alike).
    statics: (f64, f64),
}

/// The systems of the viaducts of `1..=n_max` equal spans of `s`, checked for branching.
fn prefix(s: &Scenario, vehicle: &LinearVehicle, n_max: usize) -> Result<Prefix, BatchError> {
    if s.span_lengths_m.is_some() || s.span_properties.is_some() || n_max == 0 {
        return Err(BatchError::Mismatch(
            "prefix viaducts need equal spans (`spans`, `span_length_m`)".into(),
        ));
    }
    if s.has_traffic() {
        return Err(BatchError::Mismatch(
            "prefix viaducts need one vehicle (no `traffic`, no `platoon`)".into(),
        ));
    }
    if !s.bridge.is_simple() {
        // The first spans of a longer continuous girder are not a shorter girder.
        return Err(BatchError::Mismatch(
            "prefix viaducts need simple spans (`bridge: Simple`)".into(),
        ));
    }
    let with = |n: usize| {
        let mut c = s.clone();
        c.spans = n;
        c
    };
    let full = with(n_max);
    let dt = time_step(&full, vehicle)?;
    let opts = full.options(false);
    let systems = (1..=n_max)
        .map(|n| with(n).couple(vehicle.clone()))
        .collect::<Result<Vec<_>, _>>()?;
    let sys = &systems[n_max - 1];
    Ok(Prefix {
        dt,
        probes: (systems.iter())
            .map(|s| MidspanProbes::new(s, opts.static_method))
            .collect(),
        ends: (0..n_max).map(|k| sys.viaduct.supports[k + 1]).collect(),
        statics: static_peaks(sys, 0, opts.static_method),
        opts,
        systems,
    })
}

/// A run of a prefix item: the item, the spans of its viaduct, its peaks and each tyre's
/// least and largest force so far (and with separating tyres their time in the air, else
/// empty), and (the long crossing's) the shortest viaduct not yet branched off.
struct PrefixRun {
    item: usize,
    n: usize,
    peaks: Peaks,
    force_min: Vec<f64>,
    force_max: Vec<f64>,
    air: Vec<f64>,
    next: usize,
}

impl Prefix {
    /// Record the instant `st` of `run` into its peaks.
    fn record(&self, run: &mut PrefixRun, st: &State<'_>) {
        let probes = &self.probes[run.n - 1];
        for (k, p) in run.peaks.iter_mut().enumerate() {
            let r = if st.span_active[k] {
                probes.eval(k, st)
            } else {
                Midspan::default()
            };
            p.0 = p.0.max(r.moment);
            p.1 = p.1.max(-r.deflection);
            p.2 = p.2.max(r.acceleration.abs());
        }
        for (i, &f) in st.tyre_forces.iter().enumerate() {
            run.force_min[i] = run.force_min[i].min(f);
            run.force_max[i] = run.force_max[i].max(f);
        }
        if !run.air.is_empty() {
            run.air.copy_from_slice(st.tyre_air_time);
        }
    }

    /// Branch off the long crossing `main` (of `run`) every `n` whose last common step this
    /// is: the front axle is still on span `n` now and leaves it during the next step.
    fn branch<'s>(
        &'s self,
        run: &mut PrefixRun,
        main: &FastStepper<'_>,
        born: &mut Vec<Run<'s, PrefixRun>>,
    ) -> Result<(), IntegrationError> {
        let ns = self.systems.len();
        let motion = self.systems[ns - 1].traffic.members[0].motion;
        let j = main.state().step;
        while run.next < ns && motion.front((j + 1) as f64 * self.dt) > self.ends[run.next - 1] {
            let n = run.next;
            let sys = &self.systems[n - 1];
            let mut st = FastStepper::new(sys, self.opts.newmark, self.dt)?;
            st.set_state(&main.state())?;
            born.push(Run {
                stepper: st,
                end: (sys.duration() / self.dt).ceil() as usize,
                tag: PrefixRun {
                    item: run.item,
                    n,
                    peaks: run.peaks[..n].to_vec(),
                    force_min: run.force_min.clone(),
                    force_max: run.force_max.clone(),
                    air: run.air.clone(),
                    next: ns,
                },
            });
            run.next += 1;
        }
        Ok(())
    }

    /// The per-span results of a viaduct from its run's peaks.
    fn result(&self, peaks: &[(f64, f64, f64)]) -> Vec<SpanResult> {
        (peaks.iter().enumerate())
            .map(|(k, &p)| SpanResult::from_peaks(k + 1, p, self.statics))
            .collect()
    }
}

/// [`prefix_viaducts`] for each `(scenario, n_max)` of `items` (one vehicle): the long
/// crossings and their branches stepped as `stepping` says (in lanes, the long crossings of
/// several items side by side, branches taking lanes as they leave). The results, in the order
/// of the items, are bit for bit the same either way.
pub fn prefix_viaducts_many(
    items: &[(&Scenario, usize)],
    vehicle: &LinearVehicle,
    stepping: Stepping,
) -> Vec<Result<GroupResult, BatchError>> {
    let parts: Vec<_> = (items.iter())
        .map(|&(s, n_max)| prefix(s, vehicle, n_max))
        .collect();
    let mut failed: Vec<Option<IntegrationError>> = parts.iter().map(|_| None).collect();
    let mut runs = Vec::new();
    for (i, p) in parts.iter().enumerate() {
        let Ok(p) = p else { continue };
        let ns = p.systems.len();
        let sys = &p.systems[ns - 1];
        let started = FastStepper::new(sys, p.opts.newmark, p.dt).and_then(|f| {
            let nt = sys.vehicle.tyres.len();
            let mut run = PrefixRun {
                item: i,
                n: ns,
                peaks: vec![(f64::NEG_INFINITY, f64::NEG_INFINITY, 0.0); ns],
                force_min: vec![f64::INFINITY; nt],
                force_max: vec![f64::NEG_INFINITY; nt],
                air: match sys.contact {
                    Contact::Separating => vec![0.0; nt],
                    Contact::Linear => Vec::new(),
                },
                next: 1,
            };
            p.record(&mut run, &f.state());
            let mut born = Vec::new();
            p.branch(&mut run, &f, &mut born)?;
            born.push(Run {
                stepper: f,
                end: (sys.duration() / p.dt).ceil() as usize,
                tag: run,
            });
            Ok(born)
        });
        match started {
            Ok(r) => runs.extend(r),
            Err(e) => failed[i] = Some(e),
        }
    }
    let mut watch = |run: &mut PrefixRun, f: &mut FastStepper<'_>, born: &mut Vec<_>| {
        let Ok(p) = &parts[run.item] else {
            unreachable!("only items that start run")
        };
        p.record(run, &f.state());
        if run.n == p.systems.len() {
            p.branch(run, f, born)?;
        }
        Ok(())
    };
    // Per item, per viaduct of `n` spans (`n - 1`), its span results and tyre forces.
    type Viaducts = Vec<(Vec<SpanResult>, Vec<TyreForces>)>;
    let mut out: Vec<Viaducts> = (parts.iter())
        .map(|p| {
            p.as_ref()
                .map_or(Vec::new(), |p| vec![Default::default(); p.systems.len()])
        })
        .collect();
    for (run, r) in step_all(runs, stepping, &mut watch) {
        match r {
            Ok(()) => {
                let Ok(p) = &parts[run.item] else {
                    unreachable!("only items that start run")
                };
                let (lo, hi) = (&run.force_min, &run.force_max);
                let air = (!run.air.is_empty()).then_some(&run.air[..]);
                out[run.item][run.n - 1] = (
                    p.result(&run.peaks),
                    tyre_forces(&p.systems[run.n - 1], lo, hi, air),
                );
            }
            Err(e) => {
                failed[run.item].get_or_insert(e);
            }
        }
    }
    parts
        .into_iter()
        .zip(out)
        .zip(failed)
        .map(|((p, out), failed)| {
            let p = p?;
            if let Some(e) = failed {
                return Err(e.into());
            }
            let (case_results, tyres) = out.into_iter().unzip();
            Ok(GroupResult {
                dt: p.dt,
                case_results,
                tyres,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// Histories of one span and `nt` tyres over `n` instants whose forces are `force(i, t)`.
    fn forces(nt: usize, n: usize, force: impl Fn(usize, usize) -> f64) -> Histories {
        let mut h = Histories::new(1, nt, n);
        for i in 0..nt {
            for t in 0..n {
                h.f[i * n + t] = force(i, t);
            }
        }
        h
    }

    /// The block search gives every scale's least and largest force bit for bit as a search
    /// of every instant does: smooth oscillating histories (whose least instant moves with the
    /// scale, and jumps between troughs), noise, plateaus of equal values, a length that is
    /// not a whole number of blocks, negative scales (sags), and no hog or no road.
    #[test]
    fn block_search_of_the_tyre_forces_is_that_of_every_instant() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (nt, n) = (3, 1000 + 17);
        let noise: Vec<f64> = (0..nt * n)
            .map(|_| 2.0 * rng.random::<f64>() - 1.0)
            .collect();
        let w = forces(nt, n, |i, t| {
            let x = t as f64 * 0.01;
            4.0e4 + 3.0e3 * (2.1 * x + i as f64).sin() + 500.0 * (13.0 * x).cos()
        });
        let h = forces(nt, n, |i, t| {
            let x = t as f64 * 0.01;
            if i == 2 && t > 300 && t < 500 {
                20.0 // a plateau: ties between instants
            } else {
                -60.0 * (0.7 * x).sin() + 35.0 * (5.3 * x + 1.0).cos()
            }
        });
        let r = forces(nt, n, |i, t| 800.0 * noise[i * n + t]);
        let scales: Vec<f64> = (-20..=70).map(f64::from).collect();
        for (hh, rr) in [(Some(&h), Some(&r)), (Some(&h), None), (None, Some(&r))] {
            let got = force_extremes(&w, hh, rr, &scales);
            for i in 0..nt {
                for (k, &s) in scales.iter().enumerate() {
                    let f = |t: usize| {
                        let mut f = w.f[i * n + t];
                        if let Some(h) = hh {
                            f += s * h.f[i * n + t];
                        }
                        if let Some(r) = rr {
                            f += r.f[i * n + t];
                        }
                        f
                    };
                    let lo = (0..n).map(f).fold(f64::INFINITY, f64::min);
                    let hi = (0..n).map(f).fold(f64::NEG_INFINITY, f64::max);
                    assert_eq!(got[i][k], (lo, hi), "tyre {i} scale {s}");
                }
            }
        }
    }
}
