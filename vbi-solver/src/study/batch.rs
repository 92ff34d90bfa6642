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

// Numeric kernels index parallel arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use kane_core::numeric::LinearVehicle;

use crate::bridge::profile::{Hog, RoadProfile, Roughness};
use crate::crossing::coupling::CoupledSystem;
use crate::crossing::integrate::{FastStepper, IntegrationError, Stepper, default_dt};
use crate::crossing::response::{
    Crossing, Midspan, MidspanProbes, SpanResult, cross, cross_lockstep, static_peaks,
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

/// Midspan histories of one component crossing: `m[k * n + step]` for span `k` of `n` steps.
struct Histories {
    n: usize,
    m: Vec<f64>,
    y: Vec<f64>,
    a: Vec<f64>,
}

fn record(
    sys: &CoupledSystem,
    stepper: &mut FastStepper<'_>,
    steps: usize,
    probes: &MidspanProbes,
) -> Result<Histories, IntegrationError> {
    let ns = sys.viaduct.len();
    let n = steps + 1;
    let mut h = Histories {
        n,
        m: vec![0.0; ns * n],
        y: vec![0.0; ns * n],
        a: vec![0.0; ns * n],
    };
    let mut put = |st: &crate::crossing::integrate::State<'_>, step: usize| {
        for k in 0..ns {
            let r = if st.span_active[k] {
                probes.eval(k, st)
            } else {
                Midspan::default()
            };
            h.m[k * n + step] = r.moment;
            h.y[k * n + step] = r.deflection;
            h.a[k * n + step] = r.acceleration;
        }
    };
    put(&stepper.state(), 0);
    for step in 1..n {
        stepper.step()?;
        put(&stepper.state(), step);
    }
    Ok(h)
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
        && s.contact == crate::crossing::coupling::Contact::Linear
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
}

/// Per-span results of every scenario in `cases`, which must share [`group_key`]; in the order
/// given. A case's numbers depend only on the case and `mode` (each component crossing depends
/// only on the group's shared part, the unit hog and its own seed).
pub fn run_group(
    cases: &[Scenario],
    vehicle: &LinearVehicle,
    mode: Mode,
) -> Result<GroupResult, BatchError> {
    let Some(first) = cases.first() else {
        return Ok(GroupResult {
            dt: 0.0,
            case_results: Vec::new(),
        });
    };
    let key = group_key(first);
    if cases.iter().any(|c| group_key(c) != key) {
        return Err(BatchError::Mismatch(
            "cases differ in more than hog height and seed".into(),
        ));
    }
    match mode {
        Mode::Direct => {
            let mut dt = 0.0;
            let mut spans = Vec::with_capacity(cases.len());
            for c in cases {
                let r = direct(c, vehicle)?;
                dt = r.dt;
                spans.push(r.span_results);
            }
            Ok(GroupResult {
                dt,
                case_results: spans,
            })
        }
        Mode::Superpose => {
            if !cases.iter().all(|c| batchable(c) && uniform_hog(c)) {
                return Err(BatchError::Mismatch(
                    "superposition needs sine hogs of one height on every span".into(),
                ));
            }
            let any_hog = cases
                .iter()
                .any(|c| hog_heights(c).iter().any(|&h| h != 0.0));
            superpose(cases, vehicle, &seeds_of(cases), any_hog)
        }
    }
}

fn superpose(
    cases: &[Scenario],
    vehicle: &LinearVehicle,
    seeds: &[u64],
    any_hog: bool,
) -> Result<GroupResult, BatchError> {
    let first = &cases[0];
    // The time step of the full system (the roughness raises the governing frequency); the
    // components must all use it.
    let dt = time_step(first, vehicle)?;
    let viaduct = first.viaduct()?;
    let ns = viaduct.len();
    let opts = first.options(false);
    let weightless = {
        let mut v = vehicle.clone();
        for c in &mut v.tyres {
            c.static_load_n = 0.0;
        }
        v
    };
    let flat = RoadProfile::smooth(&viaduct);
    let speed = first.speed_ms();
    let run = |veh: &LinearVehicle,
               profile: RoadProfile|
     -> Result<(Histories, CoupledSystem), BatchError> {
        // In the case's lane, as its own crossing (`Scenario::couple`): a modal file's
        // shapes along the wheel tracks see where the wheels run.
        let sys = CoupledSystem::new(veh.clone(), viaduct.clone(), profile, speed)
            .and_then(|s| s.with_lane_offset(first.lane_offset_m))
            .map_err(ScenarioError::from)?;
        let steps = (sys.duration() / dt).ceil() as usize;
        let probes = MidspanProbes::new(&sys, opts.static_method);
        let mut st = FastStepper::new(&sys, opts.newmark, dt)?;
        let h = record(&sys, &mut st, steps, &probes)?;
        drop(st);
        Ok((h, sys))
    };
    let (hw, sys_w) = run(vehicle, flat)?;
    // Unit hog: 1 mm on every span.
    let unit = vec![1.0e-3; ns];
    let hh = if any_hog {
        let hogs: Vec<Hog> = unit.iter().map(|&h| Hog::Sine(h)).collect();
        let p = RoadProfile::with_hogs(&viaduct, &hogs, None).map_err(ScenarioError::from)?;
        Some(run(&weightless, p)?.0)
    } else {
        None
    };
    let mut hr = Vec::with_capacity(seeds.len());
    if let Some(class) = first.roughness {
        for &seed in seeds {
            let hogs = vec![Hog::None; ns];
            // Each wheel track's road as the case's own (`Scenario::profile`).
            let r = Roughness {
                joints: first.roughness_joints,
                tracks: first.roughness_tracks,
                ..Roughness::new(class, seed)
            };
            let p =
                RoadProfile::with_hogs(&viaduct, &hogs, Some(&r)).map_err(ScenarioError::from)?;
            hr.push(run(&weightless, p)?.0);
        }
    }
    // Static peaks: depend on the static loads and the spans only.
    let mut statics: Vec<(f64, f64)> = Vec::with_capacity(ns);
    for k in 0..ns {
        if k > 0
            && sys_w.viaduct.is_simple()
            && sys_w.viaduct.spans[k] == sys_w.viaduct.spans[k - 1]
        {
            statics.push(statics[k - 1]);
        } else {
            statics.push(static_peaks(&sys_w, k, opts.static_method));
        }
    }
    let n = hw.n;
    let mut out = Vec::with_capacity(cases.len());
    for c in cases {
        let h = hog_heights(c);
        // Scale of the unit hog: the hog in mm (the same on every span, checked by the mode).
        let scale = h[0] / unit[0];
        let r = if c.roughness.is_some() {
            let j = seeds
                .iter()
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
                if let Some(hh) = &hh {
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
            let (ms, ys) = statics[k];
            spans.push(SpanResult {
                index: k + 1,
                daf: mm / ms,
                daf_deflection: my / ys,
                max_total_moment_nm: mm,
                max_static_moment_nm: ms,
                max_total_deflection_m: my,
                max_static_deflection_m: ys,
                max_abs_acceleration: ma,
            });
        }
        out.push(spans);
    }
    Ok(GroupResult {
        dt,
        case_results: out,
    })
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
    let sys = full.couple(vehicle.clone())?;
    let dt = time_step(&full, vehicle)?;
    let opts = full.options(false);
    let probes = MidspanProbes::new(&sys, opts.static_method);
    let ns = n_max;
    let mut main = FastStepper::new(&sys, opts.newmark, dt)?;
    let steps = (sys.duration() / dt).ceil() as usize;
    // Peaks per span: moment, downward deflection, |acceleration|.
    let mut peaks = vec![(f64::NEG_INFINITY, f64::NEG_INFINITY, 0.0f64); ns];
    fn record(
        probes: &MidspanProbes,
        st: &crate::crossing::integrate::State<'_>,
        peaks: &mut [(f64, f64, f64)],
    ) {
        for (k, p) in peaks.iter_mut().enumerate() {
            let r = if st.span_active[k] {
                probes.eval(k, st)
            } else {
                Midspan::default()
            };
            p.0 = p.0.max(r.moment);
            p.1 = p.1.max(-r.deflection);
            p.2 = p.2.max(r.acceleration.abs());
        }
    }
    record(&probes, &main.state(), &mut peaks);
    let ends: Vec<f64> = (0..ns).map(|k| sys.viaduct.supports[k + 1]).collect();
    let motion = sys.traffic.members[0].motion;
    let front = |t: f64| motion.front(t);
    let mut statics: Vec<(f64, f64)> = Vec::with_capacity(ns);
    for k in 0..ns {
        if k > 0 {
            statics.push(statics[0]);
        } else {
            statics.push(static_peaks(&sys, 0, opts.static_method));
        }
    }
    let result = |n: usize, peaks: &[(f64, f64, f64)]| -> Vec<SpanResult> {
        (0..n)
            .map(|k| {
                let (mm, my, ma) = peaks[k];
                let (ms, ys) = statics[k];
                SpanResult {
                    index: k + 1,
                    daf: mm / ms,
                    daf_deflection: my / ys,
                    max_total_moment_nm: mm,
                    max_static_moment_nm: ms,
                    max_total_deflection_m: my,
                    max_static_deflection_m: ys,
                    max_abs_acceleration: ma,
                }
            })
            .collect()
    };
    let mut out: Vec<Vec<SpanResult>> = vec![Vec::new(); ns];
    let mut next = 1; // the shortest viaduct not yet branched off
    for j in 0..=steps {
        if j > 0 {
            main.step()?;
            record(&probes, &main.state(), &mut peaks);
        }
        // Branch every n whose last common step this is: the front axle is still on span n
        // now and leaves it during the next step.
        while next < ns && front((j + 1) as f64 * dt) > ends[next - 1] {
            let n = next;
            let sn = with(n);
            let sys_n = sn.couple(vehicle.clone())?;
            let probes_n = MidspanProbes::new(&sys_n, opts.static_method);
            let mut st = FastStepper::new(&sys_n, opts.newmark, dt)?;
            st.set_state(&main.state())?;
            let mut pk = peaks[..n].to_vec();
            let steps_n = (sys_n.duration() / dt).ceil() as usize;
            for _ in j + 1..=steps_n {
                st.step()?;
                record(&probes_n, &st.state(), &mut pk);
            }
            out[n - 1] = result(n, &pk);
            next += 1;
        }
    }
    out[ns - 1] = result(ns, &peaks);
    Ok(GroupResult {
        dt,
        case_results: out,
    })
}
