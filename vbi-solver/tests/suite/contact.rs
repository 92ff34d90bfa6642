//! Contact beyond the glued linear tyre: separating tyres against an independent event-driven
//! quarter car, and the convective tyre-damping term against an independent modal solution,
//! both written here.

use crate::common;

use std::f64::consts::PI;

use kane_core::numeric::{LinearVehicle, Tyre};
use nalgebra::DMatrix;
use vbi_solver::bridge::profile::{Hog, IsoClass, RoadProfile, Table};
use vbi_solver::bridge::span::{Damping, Span};
use vbi_solver::bridge::viaduct::Viaduct;
use vbi_solver::crossing::coupling::{Contact, CoupledSystem};
use vbi_solver::crossing::integrate::{DenseStepper, FastStepper, Newmark, Stepper};
use vbi_solver::crossing::scenario::{Scenario, UNLOADED_DAF};
use vbi_solver::crossing::traffic::{Direction, Motion};

/// The right-hand side `s' = f(t, s)` of a first-order system, written into its last argument.
type Rhs<'a> = &'a dyn Fn(f64, &[f64], &mut [f64]);

/// One classical Runge-Kutta step of `f` from `(t, s)` over `h`.
fn rk4_step(f: Rhs<'_>, t: f64, s: &[f64], h: f64) -> Vec<f64> {
    let n = s.len();
    let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let add = |a: &[f64], k: &[f64], c: f64| -> Vec<f64> {
        a.iter().zip(k).map(|(a, k)| a + c * k).collect()
    };
    f(t, s, &mut k1);
    f(t + 0.5 * h, &add(s, &k1, 0.5 * h), &mut k2);
    f(t + 0.5 * h, &add(s, &k2, 0.5 * h), &mut k3);
    f(t + h, &add(s, &k3, h), &mut k4);
    (0..n)
        .map(|a| s[a] + h / 6.0 * (k1[a] + 2.0 * k2[a] + 2.0 * k3[a] + k4[a]))
        .collect()
}

// ---------------------------------------------------------------------------------------
// Separating tyres: a quarter car thrown off a bump on the rigid approach.

/// Quarter car: body (mass MB) on a suspension (KS, CS) over an axle (MA) on a tyre (KT and a
/// damping `ct`); its tyre carries the static load of both masses.
const MB: f64 = 4000.0;
const MA: f64 = 700.0;
const KS: f64 = 4.0e5;
const CS: f64 = 1.0e4;
const KT: f64 = 1.75e6;
/// Speed, m/s, and the start of the vehicle (the start of the approach).
const VQ: f64 = 20.0;
const X0: f64 = -30.0;
/// A trapezoidal bump on the approach: up 50 mm over 0.4 m from x = -20 m, flat for 0.4 m,
/// down over 0.4 m (its kinks at 0.5, 0.52, 0.54 and 0.56 s, on both time grids).
const BUMP: [(f64, f64); 4] = [(-20.0, 0.0), (-19.6, 0.05), (-19.2, 0.05), (-18.8, 0.0)];

fn bouncing_quarter_car(ct: f64) -> LinearVehicle {
    LinearVehicle {
        name: "bouncing-quarter-car".into(),
        dofs: vec!["body.bounce".into(), "axle.bounce".into()],
        mass: DMatrix::from_row_slice(2, 2, &[MB, 0.0, 0.0, MA]),
        damping: DMatrix::from_row_slice(2, 2, &[CS, -CS, -CS, CS + ct]),
        stiffness: DMatrix::from_row_slice(2, 2, &[KS, -KS, -KS, KS + KT]),
        tyres: vec![Tyre {
            axle: "axle".into(),
            dof: Some(1),
            coupling: vec![0.0, 1.0],
            offset_m: 0.0,
            lateral_m: 0.0,
            tyre_stiffness: KT,
            tyre_damping: ct,
            static_load_n: (MB + MA) * common::G,
        }],
    }
}

/// The road of the undamped quarter car, the trapezoid [`BUMP`]; of a damped one a cosine
/// bump as high and as long (50 mm over 1.2 m from x = -20 m) sampled every 0.1 mm, whose
/// slope has no kinks. The tyre damper's force follows the road's rate, which a table holds
/// piecewise constant: the stepper samples it at the steps' ends, the Runge-Kutta reference
/// integrates through its jumps, so the two differ by up to the damper times a jump of the
/// rate (`c r'' dx v`: 3e3 x 27 x 0.025 x 1e-4 x 20 = 4 N here; 41 N sampled every
/// millimetre, 7.5 kN at a kink of the trapezoid). That is the road's sampling, not the
/// contact's.
fn road(ct: f64) -> Table {
    let (x, y): (Vec<f64>, Vec<f64>) = if ct == 0.0 {
        BUMP.iter().copied().unzip()
    } else {
        (0..=12000)
            .map(|k| {
                let s = k as f64 * 1e-4;
                (-20.0 + s, 0.025 * (1.0 - (2.0 * PI * s / 1.2).cos()))
            })
            .unzip()
    };
    Table::new(x, y).unwrap()
}

/// The road under the tyre at time `t`: elevation and its rate.
fn bump(road: &Table, t: f64) -> (f64, f64) {
    let (r, slope) = road.eval(X0 + VQ * t);
    (r, slope * VQ)
}

/// The event-driven reference: state `[zb, zb', za, za']` from static equilibrium, the tyre
/// force `F = W + KT (r - za) + ct (r' - za')` while in contact and zero in the air; the
/// contact changes where the indicator `min(W + KT (r - za), F)` crosses zero (the no-tension
/// tyre: it leaves when `F` falls below zero, lands when its spring and `F` push again),
/// located by bisection on the RK4 step. Returns the force at every multiple of `h` and the
/// instants of the changes.
fn event_driven(ct: f64, t_end: f64, h: f64) -> (Vec<f64>, Vec<f64>) {
    let w = (MB + MA) * common::G;
    let road = road(ct);
    let force = |t: f64, s: &[f64]| {
        let (r, rd) = bump(&road, t);
        w + KT * (r - s[2]) + ct * (rd - s[3])
    };
    let spring = |t: f64, s: &[f64]| (w + KT * (bump(&road, t).0 - s[2])).min(force(t, s));
    let eom = |contact: bool| {
        move |t: f64, s: &[f64], out: &mut [f64]| {
            let susp = KS * (s[0] - s[2]) + CS * (s[1] - s[3]);
            // The dynamic part of the tyre force: -W in the air.
            let tyre = if contact { force(t, s) - w } else { -w };
            out[0] = s[1];
            out[1] = -susp / MB;
            out[2] = s[3];
            out[3] = (susp + tyre) / MA;
        }
    };
    let (mut s, mut t, mut contact) = (vec![0.0; 4], 0.0, true);
    let mut forces = Vec::new();
    let mut events = Vec::new();
    let steps = (t_end / h).round() as usize;
    for n in 0..steps {
        let t1 = (n + 1) as f64 * h;
        loop {
            let f = eom(contact);
            let next = rk4_step(&f, t, &s, t1 - t);
            let changed = if contact {
                spring(t1, &next) < 0.0
            } else {
                spring(t1, &next) > 0.0
            };
            if !changed {
                (s, t) = (next, t1);
                break;
            }
            // Bisection for the crossing inside [t, t1]: the sign at the end of a step of tau.
            let (mut lo, mut hi) = (0.0, t1 - t);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                let sm = rk4_step(&f, t, &s, mid);
                let flipped = if contact {
                    spring(t + mid, &sm) < 0.0
                } else {
                    spring(t + mid, &sm) > 0.0
                };
                if flipped { hi = mid } else { lo = mid }
            }
            s = rk4_step(&f, t, &s, hi);
            t += hi;
            events.push(t);
            contact = !contact;
        }
        forces.push(if contact { force(t, &s) } else { 0.0 });
    }
    (forces, events)
}

fn bump_system(contact: Contact, ct: f64) -> CoupledSystem {
    let span = common::paper_span(5, 0.02);
    let v = Viaduct::uniform(&span, 1, -X0, 0.0).unwrap();
    let p = RoadProfile::smooth(&v).with_extra(road(ct));
    CoupledSystem::new(bouncing_quarter_car(ct), v, p, VQ)
        .unwrap()
        .with_contact(contact)
}

/// The separating quarter car with tyre damping `ct` over the bump against [`event_driven`]:
/// the instants it leaves and lands, and the largest force error and the force's peak.
fn bounce(ct: f64, dt: f64) -> (Vec<f64>, Vec<f64>, f64, f64) {
    // Up to 1.2 s: the bump at 0.5-0.56 s, the wheel's flights after it, the approach's end
    // (the bridge) not reached before 1.5 s.
    let (t_end, h) = (1.2, 1.0e-5);
    let (reference, events) = event_driven(ct, t_end, h);
    assert!(
        events.len() >= 2,
        "the wheel must leave and land: {events:?}"
    );
    let sys = bump_system(Contact::Separating, ct);
    let mut st = FastStepper::new(&sys, Newmark::default(), dt).unwrap();
    let every = (dt / h).round() as usize;
    let (mut ours, mut worst, mut peak) = (Vec::new(), 0.0f64, 0.0f64);
    let (mut was_air, mut air_before) = (false, 0.0);
    for n in 1..=(t_end / dt).round() as usize {
        st.step().unwrap();
        let s = st.state();
        let (air, t_air, t) = (s.tyre_airborne[0], s.tyre_air_time[0], s.time);
        // The instants inside the step from the time in the air it added: it left `t_air -
        // air_before` before the step's end, or landed that long after its start.
        if air && !was_air {
            ours.push(t - (t_air - air_before));
        } else if !air && was_air {
            ours.push(t - dt + (t_air - air_before));
        }
        (was_air, air_before) = (air, t_air);
        let f = reference[n * every - 1];
        worst = worst.max((s.tyre_forces[0] - f).abs());
        peak = peak.max(f.abs());
        if air {
            assert_eq!(s.tyre_forces[0], 0.0, "a tyre in the air carries nothing");
        }
    }
    println!("events {events:?} ours {ours:?}; force error {worst:e} of peak {peak:e}");
    assert_eq!(ours.len(), events.len(), "{ours:?} vs {events:?}");
    (ours, events, worst, peak)
}

#[test]
fn a_quarter_car_thrown_off_a_bump_leaves_and_lands_as_an_event_driven_solution_does() {
    let dt = 2.0e-4;
    let (ours, events, worst, peak) = bounce(0.0, dt);
    // Newmark's average acceleration at dt = 2e-4 s errs on the phase of the wheel hop
    // (omega = sqrt((KS + KT) / MA) = 55 rad/s, omega dt = 0.011) by (omega dt)^2 / 12 = 1e-5
    // relative: 1e-5 / omega ~ 2e-7 s per radian of hop before an event; the instant is then
    // located by linear interpolation of the force to O(dt^3 omega^2 / 8) ~ 3e-9 s.
    // Measured: 3.5e-7 s and 1.4e-7 s. A hundredth of the step (2e-6 s) bounds both; a
    // contact switched at the steps' ends would be off by up to a whole step.
    for (a, b) in ours.iter().zip(&events) {
        assert!((a - b).abs() < dt / 100.0, "event at {a} s vs {b} s");
    }
    // The force follows the reference to that phase error times the force's rate (KT times
    // the wheel's speed against the road, ~1e8 N/s after landing, times ~2e-7 s: ~20 N)
    // plus the interpolation's: measured 2.3 N, 1.9e-5 of the 121 kN peak. 2e-4 of the peak
    // bounds it; the step-wise switch was off by 7 % (a bug this caught).
    assert!(
        worst < 2e-4 * peak,
        "force error {worst:e} of peak {peak:e}"
    );
}

#[test]
fn a_damped_tyre_leaves_while_its_spring_still_pushes_and_lands_when_both_push() {
    // 3 kN s/m on the tyre, over the smooth bump of [`road`]: its damper pulls the force to
    // zero before the spring is relaxed, and the wheel lands when spring and damper push
    // again. The same bounds as undamped: the events are located the same way, on an
    // indicator as smooth, and the road's sampling adds 4 N (see [`road`]). Measured: the
    // instants 4.4e-7 s and 5.3e-7 s off, the force 4.1 N (3.7e-5 of its peak); every
    // millimetre instead of 0.1 mm, ten times that, as the sampling error says.
    let dt = 2.0e-4;
    let (ours, events, worst, peak) = bounce(3.0e3, dt);
    for (a, b) in ours.iter().zip(&events) {
        assert!((a - b).abs() < dt / 100.0, "event at {a} s vs {b} s");
    }
    assert!(
        worst < 2e-4 * peak,
        "force error {worst:e} of peak {peak:e}"
    );
}

#[test]
fn the_same_bump_with_glued_tyres_pulls_the_wheel_down_instead() {
    // Independent of the event location: the linear tyre goes into tension where the
    // separating one leaves, so the two runs part at the first event.
    let (t_end, dt) = (1.2, 2.0e-4);
    let mut lo = [f64::INFINITY; 2];
    for (k, c) in [Contact::Linear, Contact::Separating]
        .into_iter()
        .enumerate()
    {
        let sys = bump_system(c, 0.0);
        let mut st = FastStepper::new(&sys, Newmark::default(), dt).unwrap();
        for _ in 0..(t_end / dt).round() as usize {
            st.step().unwrap();
            lo[k] = lo[k].min(st.state().tyre_forces[0]);
        }
    }
    assert!(lo[0] < -1e4, "glued: least force {} N", lo[0]);
    assert_eq!(lo[1], 0.0, "separating: least force {} N", lo[1]);
}

#[test]
fn separating_tyres_that_never_lift_give_the_linear_run_bit_for_bit() {
    // The paper's case (the B-double over 15 spans at 100 km/h, hog L/400, a smooth road): no
    // tyre lifts, so every step is the linear step.
    let base = Scenario::default();
    let lin = base.run(false).unwrap();
    let sep = Scenario {
        contact: Contact::Separating,
        ..base
    }
    .run(false)
    .unwrap();
    assert_eq!(lin.crossing.span_results, sep.crossing.span_results);
    assert_eq!(lin.single_span_daf.to_bits(), sep.single_span_daf.to_bits());
    assert_eq!(lin.vaf.to_bits(), sep.vaf.to_bits());
    for (a, b) in lin.crossing.tyres.iter().zip(&sep.crossing.tyres) {
        assert_eq!(a.min_force_n.to_bits(), b.min_force_n.to_bits());
        assert_eq!(a.max_force_n.to_bits(), b.max_force_n.to_bits());
        assert_eq!((a.time_in_air_s, b.time_in_air_s), (None, Some(0.0)));
    }
}

#[test]
fn a_rigid_truck_on_class_h_leaves_the_road_and_lands_without_a_warning() {
    // The case whose glued tyres go into tension (tyre_forces.rs): with separating tyres the
    // least force is zero, the time in the air is reported, and nothing warns of lift-off.
    let base = Scenario {
        vehicle: "rigid-2".into(),
        spans: 2,
        speed_kmh: 120.0,
        roughness: Some(IsoClass::H),
        ..Scenario::default()
    };
    let lin = base.run(false).unwrap();
    assert!(lin.crossing.lifted_tyres().count() > 0);
    let run = Scenario {
        contact: Contact::Separating,
        ..base
    }
    .run(true)
    .unwrap();
    assert!(
        !run.warnings.iter().any(|w| w.message.contains("lifts off")),
        "{:?}",
        run.warnings
    );
    let h = run.crossing.history.as_ref().unwrap();
    let mut flew = false;
    for (t, col) in run.crossing.tyres.iter().zip(&h.tyre_force) {
        assert!(!t.lift_off);
        assert!(t.min_force_n >= 0.0, "{t:?}");
        let air = t.time_in_air_s.unwrap();
        // The samples at zero force (in the air at a step's end) span the time in the air to
        // within a step per flight.
        let zero = col.iter().filter(|&&f| f == 0.0).count() as f64 * run.crossing.dt;
        let flights = col
            .windows(2)
            .filter(|w| w[0] != 0.0 && w[1] == 0.0)
            .count() as f64;
        assert!(
            (zero - air).abs() <= (flights + 1.0) * run.crossing.dt,
            "{} s in the air, {} s of zero samples",
            air,
            zero
        );
        flew |= air > 0.0;
    }
    assert!(flew, "{:?}", run.crossing.tyres);
    // Landing hurts less than being pulled down by a glued tyre: the DAF stays finite and
    // below the glued run's.
    let (d_lin, d_sep) = (lin.crossing.max_daf(), run.crossing.max_daf());
    assert!(
        d_sep.is_finite() && d_sep < d_lin,
        "{d_sep} vs glued {d_lin}"
    );
}

// ---------------------------------------------------------------------------------------
// The convective tyre-damping term.

const L: f64 = 28.0;
const MU: f64 = 19929.0;
const EI: f64 = 6.6e10;
const N: usize = 5;
const ZETA: f64 = 0.02;
const M: f64 = 10_000.0;
const K: f64 = 4.0e6;
/// A heavily damped tyre: 2e5 N s/m, half of critical on the mass.
const C: f64 = 2.0e5;
const V: f64 = 20.0;

/// A damped-tyre sprung mass crossing the paper's span, state `[z, z', eta, eta']`. The force
/// on the deck is `F = M g + K (y - z) + C (y_t - z')` with `y = sum phi_j eta_j` under the
/// mass and its rate `y_t = sum phi_j eta_j' + V sum phi_j' eta_j` (`convective` = 1), or
/// without the second sum (`convective` = 0, as the paper's Appendix C).
fn damped_rhs(convective: f64) -> impl Fn(f64, &[f64], &mut [f64]) {
    move |t, s, out| {
        let x = V * t;
        let on = (0.0..=L).contains(&x);
        let a = (2.0 / (MU * L)).sqrt();
        let (mut y, mut yt) = (0.0, 0.0);
        if on {
            for j in 1..=N {
                let k = j as f64 * PI / L;
                y += a * (k * x).sin() * s[1 + j];
                yt += a * (k * x).sin() * s[1 + N + j]
                    + convective * V * a * k * (k * x).cos() * s[1 + j];
            }
        }
        let dynamic = K * (y - s[0]) + C * (yt - s[1]);
        out[0] = s[1];
        out[1] = dynamic / M;
        for j in 1..=N {
            let k = j as f64 * PI / L;
            let w = k * k * (EI / MU).sqrt();
            let phi = if on { a * (k * x).sin() } else { 0.0 };
            out[1 + j] = s[1 + N + j];
            out[1 + N + j] =
                -2.0 * ZETA * w * s[1 + N + j] - w * w * s[1 + j] - (M * common::G + dynamic) * phi;
        }
    }
}

/// The reference over the crossing at steps of `h`: mass displacement and midspan deflection.
fn damped_reference(convective: f64, h: f64) -> Vec<(f64, f64)> {
    let f = damped_rhs(convective);
    let mut s = vec![0.0; 2 + 2 * N];
    let a = (2.0 / (MU * L)).sqrt();
    let steps = (L / V / h).round() as usize;
    (0..steps)
        .map(|n| {
            s = rk4_step(&f, n as f64 * h, &s, h);
            let mid: f64 = (1..=N)
                .map(|j| a * (j as f64 * PI / 2.0).sin() * s[1 + j])
                .sum();
            (s[0], mid)
        })
        .collect()
}

#[test]
fn a_damped_tyre_feels_the_decks_slope_times_its_speed_as_an_independent_solution_does() {
    let h = 2.0e-5;
    let with = damped_reference(1.0, h);
    let without = damped_reference(0.0, h);
    let span = common::paper_span(N, ZETA);
    let v = Viaduct::uniform(&span, 1, 0.0, 0.0).unwrap();
    let p = RoadProfile::smooth(&v);
    let sys = CoupledSystem::new(common::sprung_mass(M, K, C), v, p, V).unwrap();
    let dt = 1.0e-4;
    let every = (dt / h).round() as usize;
    let mut fast = FastStepper::new(&sys, Newmark::default(), dt).unwrap();
    let mut dense = DenseStepper::new(&sys, Newmark::default(), dt).unwrap();
    let (mut err, mut moved, mut apart, mut peak) = ([0.0f64; 2], [0.0f64; 2], 0.0f64, [0.0f64; 2]);
    for n in 1..=(L / V / dt).round() as usize {
        fast.step().unwrap();
        dense.step().unwrap();
        let (sf, sd) = (fast.state(), dense.state());
        let y = |u: &[f64]| sys.viaduct.blocks[0].deflection(&u[1..1 + N], L / 2.0);
        let ours = [sf.u[0], y(sf.u)];
        let (w, wo) = (with[n * every - 1], without[n * every - 1]);
        for (k, (r, r0)) in [(w.0, wo.0), (w.1, wo.1)].into_iter().enumerate() {
            err[k] = err[k].max((ours[k] - r).abs());
            moved[k] = moved[k].max((r - r0).abs());
            peak[k] = peak[k].max(r.abs());
        }
        apart = apart.max((y(sf.u) - y(sd.u)).abs() / peak[1].max(1e-300));
    }
    println!("error {err:?}, moved by the term {moved:?}, peaks {peak:?}, fast-dense {apart:e}");
    // Newmark at 1e-4 s against RK4 at 2e-5 s: a period error (omega dt)^2/12 below 1e-6 for
    // the coupled frequencies (3-4 Hz) and omega_5 dt = 0.057 for the highest mode; 2e-4 of
    // the peak bounds the difference.
    for k in 0..2 {
        assert!(
            err[k] < 2e-4 * peak[k],
            "{k}: error {:e} of peak {:e}",
            err[k],
            peak[k]
        );
        // The term moves the response by much more than that (measured: the mass by 6 % of
        // its peak, 4.4e-5 m, and the midspan by 0.07 %, 5.1e-7 m, against errors of 4e-10
        // m), so the test tells its presence.
        assert!(
            moved[k] > 100.0 * err[k],
            "{k}: moved {:e}, error {:e}",
            moved[k],
            err[k]
        );
    }
    // The dense reference includes the term too and agrees to round-off.
    assert!(apart < 1e-9, "fast vs dense {apart:e}");
}

/// A three-span continuous girder under the half car with damped tyres: the slopes of the
/// sampled Hermite shapes in the convective term.
#[test]
fn fast_and_dense_agree_with_damped_tyres_on_a_continuous_girder() {
    let spans: Vec<Span> = [
        (12.0, 8000.0, 4.0e9),
        (9.0, 7000.0, 3.0e9),
        (15.0, 9000.0, 6.0e9),
    ]
    .into_iter()
    .map(|(l, mu, ei)| Span {
        length_m: l,
        mass_per_length: mu,
        flexural_rigidity: ei,
        modes: 3,
        damping: Damping::Ratio(0.02),
    })
    .collect();
    let v = Viaduct::continuous(&spans, 8, 6.0, 4.0).unwrap();
    let p = RoadProfile::new(&v, vbi_solver::bridge::profile::Hog::Sine(0.02), None).unwrap();
    let sys = CoupledSystem::new(common::half_car(2.0e4), v, p, 20.0).unwrap();
    let dt = 5.0e-4;
    let mut fast = FastStepper::new(&sys, Newmark::default(), dt).unwrap();
    let mut dense = DenseStepper::new(&sys, Newmark::default(), dt).unwrap();
    let (mut worst, mut scale) = (0.0f64, 0.0f64);
    for _ in 0..(sys.duration() / dt).ceil() as usize {
        fast.step().unwrap();
        dense.step().unwrap();
        for (a, b) in fast
            .state()
            .tyre_forces
            .iter()
            .zip(dense.state().tyre_forces)
        {
            worst = worst.max((a - b).abs());
            scale = scale.max(b.abs());
        }
    }
    // The same equations solved two ways: round-off, slowly amplified (as fast_vs_dense).
    assert!(worst < 1e-9 * scale, "{worst:e} of {scale:e}");
}

#[test]
fn block_slopes_are_the_derivatives_of_the_shapes() {
    // Central differences of the shapes at h = 1e-4 m err by h^2 phi''' / 6, far below 1e-6 of
    // the slopes here, on a sine span (closed form) and a continuous girder (Hermite).
    // The span that twists is read 1.5 m left of the centre line, where its torsional rows
    // are `y theta_n(x)`.
    let span = common::paper_span(6, 0.02);
    let sine = Viaduct::uniform(&span, 1, 0.0, 0.0).unwrap();
    let twisting = Viaduct::uniform(&span, 1, 0.0, 0.0)
        .unwrap()
        .with_torsion(vbi_solver::bridge::span::Torsion {
            rigidity: 5.0e9,
            polar_inertia: 2.0e5,
        })
        .unwrap();
    let cont = Viaduct::continuous(&[span.clone(), span], 8, 0.0, 0.0).unwrap();
    for (via, y) in [(&sine, 0.0), (&twisting, 1.5), (&cont, 0.0)] {
        let b = &via.blocks[0];
        let m = b.modes();
        for &x in &[0.3, 7.7, 13.0, 20.1, 27.5] {
            let hh = 1e-4;
            let (mut s, mut a, mut c) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
            b.slopes_at(x, y, &mut s);
            b.shapes_at(x + hh, y, &mut a);
            b.shapes_at(x - hh, y, &mut c);
            let top = s.iter().fold(0.0f64, |t, v| t.max(v.abs()));
            for j in 0..m {
                let fd = (a[j] - c[j]) / (2.0 * hh);
                assert!(
                    (fd - s[j]).abs() < 1e-6 * top,
                    "x {x} mode {j}: {} vs {fd}",
                    s[j]
                );
            }
        }
    }
}

/// A cosine bump 50 mm high over 1.2 m centred on `x_c`, sampled every 0.1 mm.
fn bump_at(x_c: f64) -> Table {
    let (x, y): (Vec<f64>, Vec<f64>) = (0..=12000)
        .map(|k| {
            let s = k as f64 * 1e-4;
            (x_c - 0.6 + s, 0.025 * (1.0 - (2.0 * PI * s / 1.2).cos()))
        })
        .unzip();
    Table::new(x, y).unwrap()
}

/// Traffic with separating, damped tyres over a continuous girder and its mirror image: a
/// half car driving forward from the approach and another (other tyre damping) driving
/// backward from a standing start on the deck, thrown off a bump over an interior support
/// (a support and an element boundary of the sampled shapes). The mirrored run (every
/// direction reversed, spans, bump and starts mirrored) must give each tyre the same force,
/// flight and time in the air at every step: the convective term `c_i v_i N'_i.eta` changes
/// sign with both the velocity and the mirrored slope, so any sign slip in one direction
/// shows here.
#[test]
fn separating_damped_traffic_backward_over_the_mirrored_girder_equals_forward() {
    let props = [
        (12.0, 8000.0, 4.0e9),
        (9.0, 7000.0, 3.0e9),
        (15.0, 9000.0, 6.0e9),
    ];
    let girder = |p: &[(f64, f64, f64)]| -> Vec<Span> {
        p.iter()
            .map(|&(l, mu, ei)| Span {
                length_m: l,
                mass_per_length: mu,
                flexural_rigidity: ei,
                modes: 3,
                damping: Damping::Ratio(0.02),
            })
            .collect()
    };
    let length: f64 = props.iter().map(|p| p.0).sum();
    let mirrored: Vec<_> = props.iter().rev().copied().collect();
    let motion = |start: f64, speed: f64, direction: Direction| Motion {
        start,
        speed,
        accel: 0.0,
        direction,
    };
    let system = |p: &[(f64, f64, f64)], support: f64, dirs: [Direction; 2], starts: [f64; 2]| {
        let v = Viaduct::continuous(&girder(p), 8, 6.0, 6.0).unwrap();
        let road = RoadProfile::new(&v, Hog::None, None)
            .unwrap()
            .with_extra(bump_at(support));
        CoupledSystem::with_traffic(
            vec![
                (common::half_car(2.0e4), motion(starts[0], 20.0, dirs[0])),
                (common::half_car(5.0e3), motion(starts[1], 15.0, dirs[1])),
            ],
            v,
            road,
            6.0,
        )
        .unwrap()
        .with_contact(Contact::Separating)
    };
    use Direction::{Backward, Forward};
    // No tyre on a node of the bump's table at a step's end (the road's rate, piecewise
    // constant there, would take either side), nor on a support (where the road is smooth, but
    // the step ends on a joint of both runs).
    let (bump, start) = (12.000_05, 30.3);
    let a = system(&props, bump, [Forward, Backward], [-6.0, start]);
    let b = system(
        &mirrored,
        length - bump,
        [Backward, Forward],
        [length + 6.0, length - start],
    );
    let dt = 5.0e-4;
    let mut sa = FastStepper::new(&a, Newmark::default(), dt).unwrap();
    let mut sb = FastStepper::new(&b, Newmark::default(), dt).unwrap();
    let steps = (a.duration() / dt).ceil() as usize;
    assert_eq!(steps, (b.duration() / dt).ceil() as usize);
    let (mut worst, mut peak, mut flights) = (0.0f64, 0.0f64, 0);
    let mut was = [false; 4];
    for _ in 0..steps {
        sa.step().unwrap();
        sb.step().unwrap();
        let (x, y) = (sa.state(), sb.state());
        for (i, was) in was.iter_mut().enumerate() {
            worst = worst.max((x.tyre_forces[i] - y.tyre_forces[i]).abs());
            peak = peak.max(x.tyre_forces[i].abs());
            assert_eq!(
                x.tyre_airborne[i], y.tyre_airborne[i],
                "tyre {i} at {}",
                x.time
            );
            assert!((x.tyre_air_time[i] - y.tyre_air_time[i]).abs() < 1e-9);
            flights += usize::from(x.tyre_airborne[i] && !*was);
            *was = x.tyre_airborne[i];
        }
    }
    assert!(
        flights >= 2,
        "the bump must throw tyres off: {flights} flights"
    );
    // The same equations on mirrored girders: eigenvectors and phases differ in their last
    // bits (as in the traffic's mirror test): 1e-11 of the peak force measured.
    assert!(worst < 1e-9 * peak, "{worst:e} of {peak:e}");
}

/// Vehicles interact only through the deck: with separating tyres, a damped quarter car thrown
/// off a bump on the approach (it leaves and lands there, [`bounce`]) while a half car that
/// started on the deck crosses it must fly as it does alone, and the half car must be loaded
/// as it is alone, until the quarter car reaches the bridge. The quarter car's flight is
/// its own bit for bit; the half car's forces move by 2.5e-5 N of 1.1e5 N (measured): a
/// tyre's event splits the step of the whole system, so the half car takes two Newmark
/// sub-steps there instead of one (a truncation-level change, not a coupling).
#[test]
fn a_tyre_flying_on_the_approach_leaves_the_traffic_on_the_deck_as_it_is_alone() {
    let ct = 3.0e3;
    let span = common::paper_span(5, 0.02);
    let v = Viaduct::uniform(&span, 2, -X0, 10.0).unwrap();
    let road = RoadProfile::smooth(&v).with_extra(bump_at(-19.4));
    let quarter = (bouncing_quarter_car(ct), Motion::constant(X0, VQ));
    let half = (
        common::half_car(2.0e4),
        Motion {
            start: 5.0,
            speed: 15.0,
            accel: 0.0,
            direction: Direction::Forward,
        },
    );
    let system = |vehicles| {
        CoupledSystem::with_traffic(vehicles, v.clone(), road.clone(), 10.0)
            .unwrap()
            .with_contact(Contact::Separating)
    };
    let both = system(vec![half.clone(), quarter.clone()]);
    let (half_alone, quarter_alone) = (system(vec![half]), system(vec![quarter]));
    let dt = 5.0e-4;
    let mut s = FastStepper::new(&both, Newmark::default(), dt).unwrap();
    let mut h = FastStepper::new(&half_alone, Newmark::default(), dt).unwrap();
    let mut q = FastStepper::new(&quarter_alone, Newmark::default(), dt).unwrap();
    // The quarter car reaches the bridge at -X0 / VQ = 1.5 s.
    let (mut worst, mut peak, mut flew) = (0.0f64, 0.0f64, false);
    for _ in 0..(1.45 / dt) as usize {
        s.step().unwrap();
        h.step().unwrap();
        q.step().unwrap();
        let (s, h, q) = (s.state(), h.state(), q.state());
        let alone = [h.tyre_forces[0], h.tyre_forces[1], q.tyre_forces[0]];
        for (a, b) in s.tyre_forces.iter().zip(alone) {
            worst = worst.max((a - b).abs());
            peak = peak.max(b.abs());
        }
        assert_eq!(s.tyre_airborne[2], q.tyre_airborne[0], "at {}", s.time);
        assert_eq!(s.tyre_air_time[2], q.tyre_air_time[0]);
        flew |= q.tyre_airborne[0];
        assert!(h.tyre_block[0] != vbi_solver::crossing::integrate::OFF_BRIDGE);
    }
    assert!(flew, "the bump must throw the quarter car off");
    assert!(worst <= 1e-9 * peak, "{worst:e} of {peak:e}");
}

/// A stepper continued from another while a tyre is in the air (how a sweep over the number
/// of spans branches its shorter viaducts off the longest with separating tyres,
/// `prefix_viaducts`) goes on as the other does, bit for bit, also when the tyre lands in the
/// first step after the branch. (`set_state`, which takes the tyre forces for the contact
/// indicators, put that landing at the step's start: 17.6 us less in the air.)
#[test]
fn a_stepper_continued_with_a_tyre_in_the_air_goes_on_as_the_original() {
    let s = Scenario {
        vehicle: "rigid-2".into(),
        spans: 2,
        speed_kmh: 120.0,
        roughness: Some(IsoClass::H),
        contact: Contact::Separating,
        ..Scenario::default()
    };
    let sys = s.system().unwrap();
    let dt = 2.0e-4;
    // The step in which a tyre first lands (after a flight of some steps).
    let mut probe = FastStepper::new(&sys, Newmark::default(), dt).unwrap();
    let (mut n, mut was) = (0usize, false);
    loop {
        probe.step().unwrap();
        n += 1;
        let air = probe.state().tyre_airborne[0];
        if was && !air {
            break;
        }
        was = air;
    }
    // Branched at the start of that step, and at the start of the one before.
    for back in [1, 2] {
        check_branch(&sys, dt, n - back);
    }
}

fn check_branch(sys: &CoupledSystem, dt: f64, at: usize) {
    let mut main = FastStepper::new(sys, Newmark::default(), dt).unwrap();
    for _ in 0..at {
        main.step().unwrap();
    }
    assert!(main.state().tyre_airborne[0]);
    let mut branch = FastStepper::new(sys, Newmark::default(), dt).unwrap();
    branch.continue_from(&main).unwrap();
    for _ in 0..2000 {
        main.step().unwrap();
        branch.step().unwrap();
        let (a, b) = (main.state(), branch.state());
        assert_eq!(
            a.tyre_forces, b.tyre_forces,
            "branched at step {at}, at {} s",
            a.time
        );
        assert_eq!(a.tyre_air_time, b.tyre_air_time, "branched at step {at}");
    }
}

#[test]
fn a_span_the_truck_flies_over_is_flagged_and_one_it_lands_on_is_not() {
    // The rigid truck on class H at 130 km/h over two 16 m spans (seed 2): thrown off the
    // road on span 1, its tyres are in the air for 0.8 s (29 m at 36 m/s), over all of span 2,
    // whose midspan then sees almost none of its weight (DAF 1e-3). That number measures a
    // flight, so it carries a warning naming the span; span 1, where it lands (DAF 2.8), does
    // not, nor does a glued or smooth run.
    let run = Scenario {
        vehicle: "rigid-2".into(),
        spans: 2,
        span_length_m: 16.0,
        speed_kmh: 130.0,
        roughness: Some(IsoClass::H),
        seed: 2,
        contact: Contact::Separating,
        ..Scenario::default()
    }
    .run(false)
    .unwrap();
    let daf: Vec<f64> = run.crossing.span_results.iter().map(|r| r.daf).collect();
    assert!(daf[1] < UNLOADED_DAF && daf[0] > 1.0, "{daf:?}");
    let flagged: Vec<&str> = run
        .warnings
        .iter()
        .filter(|w| w.message.contains("in the air"))
        .map(|w| w.subject.as_str())
        .collect();
    assert_eq!(flagged, ["span 2"], "{:?}", run.warnings);
    let default = Scenario::default().run(false).unwrap();
    assert!(default.warnings.is_empty(), "{:?}", default.warnings);
}

/// A tyre's time in the air counts only while its vehicle is integrated: a vehicle whose part
/// of the run has ended stays as it was (docs/concepts.md), and a tyre it left in the air is
/// not in flight for the rest of the run. (A defect found by trying it: the first SA5 of a
/// platoon of three on a Class E road, its part ended at 1.3 s of a 3.0 s run, reported a
/// tyre 2.1 s in the air.)
#[test]
fn a_vehicle_whose_part_has_ended_adds_no_time_in_the_air() {
    let s = Scenario {
        vehicle: "sa5".into(),
        spans: 1,
        span_length_m: 20.0,
        speed_kmh: 90.0,
        platoon: Some(vbi_solver::crossing::scenario::Platoon {
            vehicles: 3,
            gap_m: 8.0,
        }),
        roughness: Some(IsoClass::E),
        contact: Contact::Separating,
        ..Scenario::default()
    };
    let sys = s.system().unwrap();
    let run = s.run(false).unwrap();
    let mut flew = false;
    for (i, t) in run.crossing.tyres.iter().enumerate() {
        let air = t
            .time_in_air_s
            .expect("separating tyres report their time in the air");
        flew |= air > 0.0;
        // Within its vehicle's part of the run, to a step.
        let end = sys.traffic.member_of(i).end_time;
        assert!(
            air <= end + run.crossing.dt,
            "tyre {i} ({}): {air} s in the air, its vehicle integrated for {end} s",
            t.axle
        );
    }
    assert!(flew, "the case has tyres in the air");
}
