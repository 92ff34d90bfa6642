//! Traffic: several vehicles, each with its own start, speed, acceleration and direction,
//! against today's single vehicle, Frýba's closed form, an independent ODE solution, the
//! dense reference, a mirrored bridge and the kinematics of a stop.

use crate::closed_forms::fryba_midspan;
use crate::common;

use std::f64::consts::PI;

use vbi_solver::bridge::profile::{Hog, IsoClass, RoadProfile, Roughness};
use vbi_solver::bridge::span::{Damping, Span};
use vbi_solver::bridge::viaduct::Viaduct;
use vbi_solver::crossing::coupling::CoupledSystem;
use vbi_solver::crossing::integrate::{DenseStepper, FastStepper, Newmark, Stepper};
use vbi_solver::crossing::response::{StaticMethod, static_peaks};
use vbi_solver::crossing::scenario::{BridgeModel, Platoon, Scenario, TrafficVehicle};
use vbi_solver::crossing::traffic::{Direction, Motion, SETTLE_PERIODS};

fn one(vehicle: &str, start_m: f64, speed_kmh: f64) -> TrafficVehicle {
    TrafficVehicle {
        vehicle: vehicle.into(),
        start_m,
        speed_kmh,
        accel_ms2: 0.0,
        direction: Direction::Forward,
        static_loads: None,
    }
}

#[test]
fn one_vehicle_through_traffic_equals_the_scenario_bit_for_bit() {
    // The same vehicle, start and speed as a `traffic` of one and as a platoon of one: every
    // number of the run (compared as f64 with ==) must be that of the scenario without them.
    let d = Scenario::default;
    let cases = [
        Scenario { spans: 3, ..d() },
        Scenario {
            vehicle: "sa6".into(),
            span_lengths_m: Some(vec![20.0, 35.0, 25.0]),
            roughness: Some(IsoClass::C),
            approach_m: 30.0,
            departure_m: 5.0,
            seed: 3,
            ..d()
        },
        Scenario {
            vehicle: "sa5".into(),
            spans: 3,
            modes: 5,
            bridge: BridgeModel::Continuous,
            speed_kmh: 80.0,
            roughness: Some(IsoClass::B),
            approach_m: 12.0,
            ..d()
        },
    ];
    for s in cases {
        let alone = s.run(true).unwrap();
        let traffic = Scenario {
            traffic: Some(vec![one(&s.vehicle, -s.approach_m, s.speed_kmh)]),
            ..s.clone()
        };
        let platoon = Scenario {
            platoon: Some(Platoon {
                vehicles: 1,
                gap_m: 7.0,
            }),
            ..s.clone()
        };
        for other in [traffic, platoon] {
            let r = other.run(true).unwrap();
            let label = format!("{} over {:?}", s.vehicle, s.lengths());
            assert_eq!(
                r.crossing.span_results, alone.crossing.span_results,
                "{label}"
            );
            assert_eq!(r.crossing.tyres, alone.crossing.tyres, "{label}");
            assert_eq!(r.crossing.steps, alone.crossing.steps, "{label}");
            assert_eq!(r.single_span_daf, alone.single_span_daf, "{label}");
            assert_eq!(r.vaf, alone.vaf, "{label}");
            assert_eq!(r.step_check, alone.step_check, "{label}");
            let (a, b) = (
                r.crossing.history.as_ref().unwrap(),
                alone.crossing.history.as_ref().unwrap(),
            );
            assert_eq!(a.time, b.time, "{label}");
            assert_eq!(a.tyre_force, b.tyre_force, "{label}");
            assert_eq!(a.vehicle, b.vehicle, "{label}");
        }
    }
}

#[test]
fn moving_forces_match_the_sum_of_frybas_closed_forms() {
    // Three constant forces on the paper's undamped span: A from the first support at
    // 25 m/s, B from 6 m before it at 30 m/s (it enters at t = 0.2 s and gains on A), C from
    // the far support backward at 20 m/s. The beam is linear, so the midspan deflection is the
    // sum of each force's Frýba solution shifted to its entry; driven backward, a force's
    // midspan response is the forward one (the even modes vanish at midspan, the odd ones are
    // symmetric). Compared until A leaves (t = 1.12 s), all three on the span from 0.2 s.
    let modes = 10;
    let span = common::paper_span(modes, 0.0);
    let v = Viaduct::uniform(&span, 1, 0.0, 0.0).unwrap();
    let prof = RoadProfile::smooth(&v);
    let (pa, pb, pc) = (100.0e3, 80.0e3, 120.0e3);
    let forward = |start, speed| Motion::constant(start, speed);
    let backward = Motion {
        direction: Direction::Backward,
        ..Motion::constant(28.0, 20.0)
    };
    let sys = CoupledSystem::with_traffic(
        vec![
            (common::moving_force(pa), forward(0.0, 25.0)),
            (common::moving_force(pb), forward(-6.0, 30.0)),
            (common::moving_force(pc), backward),
        ],
        v,
        prof,
        0.0,
    )
    .unwrap();
    // dt = 1e-4 s as the single-force test: Newmark's period error is ~4e-7 for mode 1.
    let dt = 1.0e-4;
    let mut st = FastStepper::new(&sys, Newmark::default(), dt).unwrap();
    let o = sys.block_offset(0);
    let model = &sys.viaduct.blocks[0];
    let shifted = |p: f64, c: f64, t0: f64, t: f64| {
        if t > t0 {
            fryba_midspan(p, c, t - t0, modes)
        } else {
            0.0
        }
    };
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    while st.state().time + dt <= 28.0 / 25.0 {
        st.step().unwrap();
        let s = st.state();
        let t = s.time;
        let ours = -model.deflection(&s.u[o..o + modes], 14.0);
        let exact =
            shifted(pa, 25.0, 0.0, t) + shifted(pb, 30.0, 0.2, t) + shifted(pc, 20.0, 0.0, t);
        worst = worst.max((ours - exact).abs());
        peak = peak.max(exact);
    }
    // As the single-force test: the soft tyres change the forces by < 1e-7 N and Newmark's
    // error is ~1e-6 relative, so 0.1 % of the peak bounds what must be round-off. B's entry
    // at 0.2 s falls on a step (2000 dt).
    assert!(worst < 1e-3 * peak, "error {worst:e} vs peak {peak:e}");
    // More than any one force's static midspan deflection (P L^3 / 48 EI = 0.83 mm for C).
    assert!(
        peak > 1.5e-3,
        "the three forces load the span together: {peak}"
    );
}

const L: f64 = 28.0;
const MU: f64 = 19929.0;
const EI: f64 = 6.6e10;
const N: usize = 10;
const ZETA: f64 = 0.02;

/// The two sprung masses of the accelerating test: mass, stiffness, and position of each at
/// time `t` written here from the equations of motion (not the solver's kinematics).
const MASS: [f64; 2] = [10_000.0, 15_000.0];
const STIFF: [f64; 2] = [4.0e6, 6.0e6];
fn positions(t: f64) -> [f64; 2] {
    // A: from the first support at 10 m/s, accelerating at 2 m/s^2.
    let a = 10.0 * t + t * t;
    // B: from the far support backward at 15 m/s, braking at 5 m/s^2: at rest from t = 3 s,
    // 22.5 m on.
    let tb = t.min(3.0);
    let b = L - (15.0 * tb - 2.5 * tb * tb);
    [a, b]
}

/// State `[z_A, z_B, z_A', z_B', eta_1..N, eta_1'..N']`: each mass `m z'' = k (y(x) - z)`,
/// the deck `eta_j'' + 2 zeta w_j eta_j' + w_j^2 eta_j = -sum F phi_j(x)` with the force of a
/// mass on the deck `F = m g + k (y(x) - z)` while it is on the span.
fn rhs(t: f64, s: &[f64], out: &mut [f64]) {
    let x = positions(t);
    let phi = |j: usize, x: f64| {
        if (0.0..=L).contains(&x) {
            (2.0 / (MU * L)).sqrt() * ((j as f64) * PI * x / L).sin()
        } else {
            0.0
        }
    };
    let eta = &s[4..4 + N];
    let mut modal = [0.0; N];
    for k in 0..2 {
        let y: f64 = (1..=N).map(|j| phi(j, x[k]) * eta[j - 1]).sum();
        out[k] = s[2 + k];
        out[2 + k] = STIFF[k] * (y - s[k]) / MASS[k];
        let f = MASS[k] * common::G + STIFF[k] * (y - s[k]);
        for j in 1..=N {
            modal[j - 1] -= f * phi(j, x[k]);
        }
    }
    for j in 1..=N {
        let w = (j as f64 * PI / L).powi(2) * (EI / MU).sqrt();
        let (e, ed) = (s[4 + j - 1], s[4 + N + j - 1]);
        out[4 + j - 1] = ed;
        out[4 + N + j - 1] = -2.0 * ZETA * w * ed - w * w * e + modal[j - 1];
    }
}

/// Classical Runge-Kutta of [`rhs`] to `t_end` at step `h`: per step `(t, z_A, z_B, midspan)`.
fn rk4(t_end: f64, h: f64) -> Vec<(f64, f64, f64, f64)> {
    let n = 4 + 2 * N;
    let mut s = vec![0.0; n];
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
    );
    let mut out = Vec::new();
    for i in 0..(t_end / h).round() as usize {
        let t = i as f64 * h;
        rhs(t, &s, &mut k1);
        for a in 0..n {
            tmp[a] = s[a] + 0.5 * h * k1[a];
        }
        rhs(t + 0.5 * h, &tmp, &mut k2);
        for a in 0..n {
            tmp[a] = s[a] + 0.5 * h * k2[a];
        }
        rhs(t + 0.5 * h, &tmp, &mut k3);
        for a in 0..n {
            tmp[a] = s[a] + h * k3[a];
        }
        rhs(t + h, &tmp, &mut k4);
        for a in 0..n {
            s[a] += h / 6.0 * (k1[a] + 2.0 * k2[a] + 2.0 * k3[a] + k4[a]);
        }
        let mid: f64 = (1..=N)
            .map(|j| (2.0 / (MU * L)).sqrt() * (j as f64 * PI / 2.0).sin() * s[4 + j - 1])
            .sum();
        out.push(((i + 1) as f64 * h, s[0], s[1], mid));
    }
    out
}

#[test]
fn an_accelerating_and_a_braking_sprung_mass_match_an_independent_solution() {
    // A accelerates forward off the span (it leaves at t = 2.28 s), B drives backward and
    // brakes to a stop on the span at t = 3 s; both load the deck together until A leaves.
    // Their forces vanish at the supports with the mode shapes, so the RK4 reference needs no
    // event at A's exit.
    let h = 2.0e-5;
    let t_end = 3.6;
    let reference = rk4(t_end, h);
    let span = common::paper_span(N, ZETA);
    let v = Viaduct::uniform(&span, 1, 0.0, 0.0).unwrap();
    let p = RoadProfile::smooth(&v);
    let motion = |start, speed, accel, direction| Motion {
        start,
        speed,
        accel,
        direction,
    };
    let sys = CoupledSystem::with_traffic(
        vec![
            (
                common::sprung_mass(MASS[0], STIFF[0], 0.0),
                motion(0.0, 10.0, 2.0, Direction::Forward),
            ),
            (
                common::sprung_mass(MASS[1], STIFF[1], 0.0),
                motion(L, 15.0, -5.0, Direction::Backward),
            ),
        ],
        v,
        p,
        0.0,
    )
    .unwrap();
    let dt = 1.0e-4;
    let mut st = FastStepper::new(&sys, Newmark::default(), dt).unwrap();
    let every = (dt / h).round() as usize;
    let a_leaves = (-10.0 + (100.0f64 + 4.0 * L).sqrt()) / 2.0;
    let o = sys.block_offset(0);
    let (mut ea, mut eb, mut ey) = (0.0f64, 0.0f64, 0.0f64);
    let (mut pa, mut pb, mut py) = (0.0f64, 0.0f64, 0.0f64);
    for n in 1..=(t_end / dt).round() as usize {
        st.step().unwrap();
        let s = st.state();
        let (t, za, zb, y) = reference[n * every - 1];
        assert!((t - s.time).abs() < 1e-9);
        // The solver's tyre positions are the kinematics written here.
        let x = positions(s.time);
        assert!((s.tyre_x[1] - x[1]).abs() < 1e-9, "B at t = {t}");
        let ours_y = sys.viaduct.blocks[0].deflection(&s.u[o..o + N], 14.0);
        if s.time < a_leaves {
            assert!((s.tyre_x[0] - x[0]).abs() < 1e-9, "A at t = {t}");
            ea = ea.max((s.u[0] - za).abs());
            pa = pa.max(za.abs());
        }
        eb = eb.max((s.u[1] - zb).abs());
        ey = ey.max((ours_y - y).abs());
        pb = pb.max(zb.abs());
        py = py.max(y.abs());
    }
    // As the single sprung mass: Newmark at 1e-4 s has a period error ~1e-6 at the coupled
    // frequencies and resolves every retained mode; RK4 at 2e-5 s is exact to ~1e-9, and its
    // step over A's exit (a kink of A's modal forces, not a jump) costs O(h^2) there.
    assert!(ea < 1e-3 * pa, "A: {ea:e} vs peak {pa:e}");
    assert!(eb < 1e-3 * pb, "B: {eb:e} vs peak {pb:e}");
    assert!(ey < 1e-3 * py, "midspan: {ey:e} vs peak {py:e}");
}

/// Three unequal spans (the fast-vs-dense viaduct) or one girder continuous over them.
fn viaduct(continuous: bool) -> Viaduct {
    let spans = [
        Span {
            length_m: 12.0,
            mass_per_length: 8000.0,
            flexural_rigidity: 4.0e9,
            modes: 4,
            damping: Damping::Ratio(0.02),
        },
        Span {
            length_m: 9.0,
            mass_per_length: 7000.0,
            flexural_rigidity: 3.0e9,
            modes: 4,
            damping: Damping::Ratio(0.03),
        },
        Span {
            length_m: 15.0,
            mass_per_length: 9000.0,
            flexural_rigidity: 6.0e9,
            modes: 3,
            damping: Damping::Ratio(0.01),
        },
    ];
    if continuous {
        Viaduct::continuous(&spans, 16, 6.0, 4.0).unwrap()
    } else {
        Viaduct::new(&spans, 6.0, 4.0).unwrap()
    }
}

#[test]
fn traffic_agrees_with_the_dense_reference() {
    // A half car accelerating forward, a quarter car overtaking it, and a damped half car
    // driving backward and braking, over a rough road: tyres of several vehicles on one span,
    // vehicles off the bridge, lanes reordered as they pass, a backward tyre landing exactly
    // on a joint (x = 12 m at t = 2 s, where the hog's slope jumps: the structured step must
    // take the earlier span, as the dense assembly does). Compared until the first vehicle's
    // part of the run ends (after it the structured step stops integrating that vehicle, off
    // the bridge, and the dense reference does not).
    for continuous in [false, true] {
        let v = viaduct(continuous);
        let r = Roughness::new(IsoClass::C, 11);
        let p = RoadProfile::new(&v, Hog::Sine(0.02), Some(&r)).unwrap();
        let m = |start, speed, accel, direction| Motion {
            start,
            speed,
            accel,
            direction,
        };
        let sys = CoupledSystem::with_traffic(
            vec![
                (
                    common::half_car(0.0),
                    m(-6.0, 14.0, 1.5, Direction::Forward),
                ),
                (
                    common::quarter_car(),
                    m(-20.0, 25.0, 0.0, Direction::Forward),
                ),
                (
                    common::half_car(800.0),
                    m(40.0, 16.0, -2.0, Direction::Backward),
                ),
            ],
            v,
            p,
            4.0,
        )
        .unwrap();
        let dt = 5.0e-4;
        let mut fast = FastStepper::new(&sys, Newmark::default(), dt).unwrap();
        let mut dense = DenseStepper::new(&sys, Newmark::default(), dt).unwrap();
        let first_end = sys
            .traffic
            .members
            .iter()
            .map(|m| m.end_time)
            .fold(f64::INFINITY, f64::min);
        let steps = (first_end / dt).floor() as usize;
        let (mut hf, mut hd) = (Vec::new(), Vec::new());
        for _ in 0..steps {
            fast.step().unwrap();
            dense.step().unwrap();
            let (a, b) = (fast.state(), dense.state());
            hf.push((a.u.to_vec(), a.tyre_forces.to_vec()));
            hd.push((b.u.to_vec(), b.tyre_forces.to_vec()));
        }
        let mut worst = 0.0f64;
        for j in 0..sys.total_dofs() {
            let scale = hd.iter().map(|h| h.0[j].abs()).fold(1e-300, f64::max);
            for (f, d) in hf.iter().zip(&hd) {
                worst = worst.max((f.0[j] - d.0[j]).abs() / scale);
            }
        }
        for i in 0..sys.tyres() {
            let scale = hd.iter().map(|h| h.1[i].abs()).fold(0.0, f64::max);
            for (f, d) in hf.iter().zip(&hd) {
                worst = worst.max((f.1[i] - d.1[i]).abs() / scale);
            }
        }
        // As for one vehicle: the same linear equations solved by an exact reduction and by
        // LU of the full matrix, round-off amplified slowly over the run.
        assert!(worst < 1e-9, "continuous {continuous}: {worst:e}");
    }
}

#[test]
fn backward_over_the_mirrored_bridge_equals_forward() {
    // A B-double forward over spans of 20, 30 and 25 m and backward over 25, 30 and 20 m from
    // the far end, at constant speed (phases rotated per step) and accelerating (phases set
    // every step), on the sine hogs (symmetric on each span): every span's results must be
    // those of its mirror image.
    for accel in [0.0, 0.6] {
        let forward = Scenario {
            span_lengths_m: Some(vec![20.0, 30.0, 25.0]),
            dt_s: Some(1.0e-3),
            traffic: Some(vec![TrafficVehicle {
                accel_ms2: accel,
                ..one("b-double", -3.0, 72.0)
            }]),
            ..Scenario::default()
        };
        let backward = Scenario {
            span_lengths_m: Some(vec![25.0, 30.0, 20.0]),
            traffic: Some(vec![TrafficVehicle {
                accel_ms2: accel,
                direction: Direction::Backward,
                ..one("b-double", 78.0, 72.0)
            }]),
            ..forward.clone()
        };
        let (f, b) = (
            vbi_solver::crossing::response::cross(
                &forward.system().unwrap(),
                &forward.options(false),
            )
            .unwrap(),
            vbi_solver::crossing::response::cross(
                &backward.system().unwrap(),
                &backward.options(false),
            )
            .unwrap(),
        );
        assert_eq!(f.steps, b.steps);
        for (x, y) in f.span_results.iter().zip(b.span_results.iter().rev()) {
            // The same arithmetic on mirrored positions: the phases pi x / L and pi (L - x) / L
            // differ in their last bits, which the run carries to ~1e-12 relative.
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs();
            assert!(close(x.daf, y.daf), "accel {accel}: {} vs {}", x.daf, y.daf);
            assert!(close(x.max_static_moment_nm, y.max_static_moment_nm));
            assert!(close(x.max_total_deflection_m, y.max_total_deflection_m));
            assert!(close(x.max_abs_acceleration, y.max_abs_acceleration));
        }
        for (x, y) in f.tyres.iter().zip(&b.tyres) {
            assert!((x.max_force_n - y.max_force_n).abs() < 1e-6 * x.max_force_n);
        }
    }
}

#[test]
fn a_stopped_vehicle_stays_stopped() {
    // An SA6 from 10 m before the bridge at 60 km/h braking at 3 m/s^2 stops after
    // v^2 / (2 a) = 46.30 m, at t = v / a = 5.556 s, its front axle 8.30 m into span 2: it
    // stays there, the run goes on for SETTLE_PERIODS of the slowest vibration, and the static
    // reference of span 2 is its loads where it stopped (each axle only moved toward midspan,
    // so the static moment there grew to the end).
    let s = Scenario {
        vehicle: "sa6".into(),
        spans: 2,
        traffic: Some(vec![TrafficVehicle {
            accel_ms2: -3.0,
            ..one("sa6", -10.0, 60.0)
        }]),
        ..Scenario::default()
    };
    let sys = s.system().unwrap();
    let v0 = 60.0 / 3.6;
    let (t_stop, x_stop) = (v0 / 3.0, -10.0 + v0 * v0 / 6.0);
    let m = &sys.traffic.members[0];
    let f_bridge = sys.viaduct.blocks[0].frequency_hz(1);
    let f_vehicle = sys.vehicle.modes().unwrap().frequencies_hz[0];
    let settle = SETTLE_PERIODS / f_bridge.min(f_vehicle);
    assert!((m.end_time - (t_stop + settle)).abs() < 1e-12);
    let dt = 1.0e-3;
    let mut st = FastStepper::new(&sys, Newmark::default(), dt).unwrap();
    let steps = (sys.duration() / dt).ceil() as usize;
    let mut last = f64::NAN;
    for _ in 0..steps {
        st.step().unwrap();
        let s = st.state();
        if s.time >= t_stop {
            // The front tyre (tyre 0, offset 0) stands still, exactly.
            assert!((s.tyre_x[0] - x_stop).abs() < 1e-9, "t = {}", s.time);
            if last.is_finite() {
                assert_eq!(s.tyre_x[0], last);
            }
            last = s.tyre_x[0];
        }
    }
    let (ms, _) = static_peaks(&sys, 1, StaticMethod::Exact);
    let want: f64 = sys
        .vehicle
        .tyres
        .iter()
        .map(|c| {
            let a = x_stop - c.offset_m - 28.0;
            let b = a.min(28.0 - a);
            if (0.0..=28.0).contains(&a) {
                c.static_load_n * b / 2.0
            } else {
                0.0
            }
        })
        .sum();
    // The position method evaluates the stop exactly (the end of the reach is a candidate only
    // through the breakpoints; the scan's last point is the stop): 1e-12 relative.
    assert!((ms / want - 1.0).abs() < 1e-9, "{ms} vs {want}");
}

#[test]
fn a_platoon_keeps_its_gap_from_rear_axle_to_front_axle() {
    let s = Scenario {
        vehicle: "sa6".into(),
        spans: 2,
        approach_m: 4.0,
        platoon: Some(Platoon {
            vehicles: 3,
            gap_m: 12.5,
        }),
        ..Scenario::default()
    };
    let sys = s.system().unwrap();
    assert_eq!(sys.traffic.len(), 3);
    let t = 0.7;
    let ms = &sys.traffic.members;
    assert_eq!(ms[0].motion.start, -4.0);
    for k in 1..3 {
        let gap = ms[k - 1].rear_x(t) - ms[k].motion.front(t);
        assert!((gap - 12.5).abs() < 1e-12, "{gap}");
    }
    // The approach extends to the last vehicle's front axle.
    assert!((sys.viaduct.approach_m - (4.0 + 2.0 * (ms[0].length + 12.5))).abs() < 1e-12);
}

#[test]
fn several_vehicles_raise_the_static_reference_by_superposition() {
    // Two SA6s at the same constant speed 40 m apart: the static reference of a span is the
    // largest over time of the sum of both vehicles' static moments, which on a 28 m span,
    // where only one vehicle fits at a time, is one vehicle's (exact: the candidates are the
    // instants a tyre passes a support or midspan). On one 60 m span, where both fit, it is
    // larger than one's.
    let lone = |l: f64| Scenario {
        vehicle: "sa6".into(),
        spans: 1,
        span_length_m: l,
        ..Scenario::default()
    };
    let pair = |l: f64, gap: f64| Scenario {
        platoon: Some(Platoon {
            vehicles: 2,
            gap_m: gap,
        }),
        ..lone(l)
    };
    let m = |s: &Scenario| static_peaks(&s.system().unwrap(), 0, StaticMethod::Exact).0;
    let one_28 = m(&lone(28.0));
    assert!((m(&pair(28.0, 40.0)) / one_28 - 1.0).abs() < 1e-12);
    assert!(m(&pair(60.0, 5.0)) > 1.2 * m(&lone(60.0)));
}

#[test]
fn bad_traffic_is_refused_naming_the_field() {
    let d = Scenario::default;
    let cases: Vec<(Scenario, &str)> = vec![
        (
            Scenario {
                traffic: Some(vec![]),
                ..d()
            },
            "scenario field `traffic`: holds 0 vehicles",
        ),
        (
            Scenario {
                traffic: Some(vec![TrafficVehicle {
                    accel_ms2: 30.0,
                    ..one("sa6", 0.0, 60.0)
                }]),
                ..d()
            },
            "scenario field `traffic`: vehicle 1: field `accel_ms2`: 30 m/s^2",
        ),
        (
            Scenario {
                traffic: Some(vec![one("sa6", 0.0, 60.0), one("sa6", f64::NAN, 60.0)]),
                ..d()
            },
            "scenario field `traffic`: vehicle 2: field `start_m`",
        ),
        (
            Scenario {
                traffic: Some(vec![one("sa6", 0.0, -5.0)]),
                ..d()
            },
            "scenario field `traffic`: vehicle 1: field `speed_kmh`: -5 km/h",
        ),
        (
            Scenario {
                platoon: Some(Platoon {
                    vehicles: 0,
                    gap_m: 5.0,
                }),
                ..d()
            },
            "scenario field `platoon`: `vehicles` = 0",
        ),
        (
            Scenario {
                platoon: Some(Platoon {
                    vehicles: 2,
                    gap_m: 5.0,
                }),
                traffic: Some(vec![one("sa6", 0.0, 60.0)]),
                ..d()
            },
            "scenario field `platoon`: copies",
        ),
    ];
    for (s, want) in cases {
        let e = s.validate().unwrap_err().to_string();
        assert!(e.starts_with(want), "{e}");
    }
    // RON spells a traffic vehicle as a struct; unknown fields are refused.
    let s = Scenario::from_ron(
        "(traffic: Some([(vehicle: \"sa6\", start_m: -5.0, speed_kmh: 60.0, direction: Backward)]))",
    )
    .unwrap();
    assert_eq!(s.traffic.unwrap()[0].direction, Direction::Backward);
    let e = Scenario::from_ron("(traffic: Some([(vehicle: \"sa6\", start: 0.0)]))")
        .unwrap_err()
        .to_string();
    assert!(e.contains("start"), "{e}");
}

/// The reference for sections under traffic: the moment and downward
/// deflection at `x` of an undamped simple span of the paper's (`L`, `MU`, `EI`, `modes`
/// modes) under a force `p` entering at `t0` at speed `c` (Frýba, ch. 1: the exact static part
/// plus each mode's dynamic remainder while the force is on the span, `q_j - q_j,static =
/// 2 p / (mu L) [sin(W t) (1 / (w^2 - W^2) - 1 / w^2) - W / (w (w^2 - W^2)) sin(w t)]`), and
/// each mode's free vibration from its state at the exit once it has left (the static part
/// is then zero: the moment is the modal series `EI k^2 sin(k x) q_j`).
fn fryba_with_exit(p: f64, c: f64, t0: f64, x: f64, t: f64, modes: usize) -> (f64, f64) {
    use vbi_solver::bridge::span::{deflection_influence, moment_influence};
    let tau = t - t0;
    if tau <= 0.0 {
        return (0.0, 0.0);
    }
    let exit = L / c;
    let on = tau <= exit;
    let (mut m, mut y) = if on {
        (
            p * moment_influence(L, x, c * tau),
            p * deflection_influence(L, EI, x, c * tau),
        )
    } else {
        (0.0, 0.0)
    };
    for j in 1..=modes {
        let k = j as f64 * PI / L;
        let w = k * k * (EI / MU).sqrt();
        let om = k * c;
        let amp = 2.0 * p / (MU * L * (w * w - om * om));
        let d = if on {
            let q = amp * ((om * tau).sin() - om / w * (w * tau).sin());
            q - 2.0 * p / (MU * L * w * w) * (om * tau).sin()
        } else {
            let q = amp * ((om * exit).sin() - om / w * (w * exit).sin());
            let qd = amp * om * ((om * exit).cos() - (w * exit).cos());
            let s = tau - exit;
            q * (w * s).cos() + qd / w * (w * s).sin()
        };
        m += EI * k * k * (k * x).sin() * d;
        y += (k * x).sin() * d;
    }
    (m, y)
}

#[test]
fn sections_under_two_forces_match_the_sum_of_frybas_solutions() {
    use vbi_solver::crossing::sections::cross_sections;
    // Two forces, 100 kN and 80 kN, 7 m apart at the same speed (alpha = 0.25) over the
    // paper's undamped span, and 10 m of departure: the quarter point's extremes over the run
    // against the sum of both forces' solutions sampled at the same instants (the beam is
    // linear), through both forces' free vibration after they leave.
    let modes = 10;
    let span = common::paper_span(modes, 0.0);
    let f1 = span.model().unwrap().frequency_hz(1);
    let c = 0.25 * 2.0 * f1 * L;
    let (p1, p2, d, x) = (100.0e3, 80.0e3, 7.0, L / 4.0);
    let v = Viaduct::uniform(&span, 1, 0.0, 0.0).unwrap();
    let prof = RoadProfile::smooth(&v);
    let sys = CoupledSystem::with_traffic(
        vec![
            (common::moving_force(p1), Motion::constant(0.0, c)),
            (common::moving_force(p2), Motion::constant(-d, c)),
        ],
        v,
        prof,
        10.0,
    )
    .unwrap();
    // dt = 2.5e-5 s as the single force's section test (the moment carries mode 10, whose
    // Newmark period error at this step is 2.7e-4).
    let dt = 2.5e-5;
    let run = cross_sections(&sys, Newmark::default(), dt, StaticMethod::Exact, &[x]).unwrap();
    let r = &run.sections[0];
    let steps = (sys.duration() / dt).ceil() as usize;
    let (mut m_max, mut m_min, mut y_max) = (0.0f64, 0.0f64, 0.0f64);
    for n in 0..=steps {
        let t = n as f64 * dt;
        let (ma, ya) = fryba_with_exit(p1, c, 0.0, x, t, modes);
        let (mb, yb) = fryba_with_exit(p2, c, d / c, x, t, modes);
        m_max = m_max.max(ma + mb);
        m_min = m_min.min(ma + mb);
        y_max = y_max.max(ya + yb);
    }
    // As the single force's test: the soft tyres change the forces by < 1e-7 N and Newmark's
    // error is ~1e-6 relative, so 1e-4 of the peak bounds what must be round-off and step
    // error.
    assert!(
        (r.max_moment_nm / m_max - 1.0).abs() < 1e-4,
        "{} vs {m_max}",
        r.max_moment_nm
    );
    assert!((r.min_moment_nm - m_min).abs() < 1e-4 * m_max);
    assert!((r.max_deflection_m / y_max - 1.0).abs() < 1e-4);
    // The static reference is both forces' (closed form in the next test): the second at the
    // section with the first at midspan, P2 3L/16 + P1 L/8.
    let stat = p2 * 3.0 * L / 16.0 + p1 * L / 8.0;
    assert!((r.max_static_moment_nm / stat - 1.0).abs() < 1e-9);
    assert_eq!(r.daf, Some(r.max_moment_nm / r.max_static_moment_nm));
    assert!(
        r.max_moment_nm > 0.9 * stat,
        "both forces on the span together"
    );
}

#[test]
fn the_static_references_of_sections_reactions_and_twist_follow_the_traffic() {
    use vbi_solver::bridge::span::{Torsion, deflection_influence};
    use vbi_solver::crossing::response::{CrossingOptions, cross};
    use vbi_solver::crossing::sections::cross_sections;
    // Closed forms of a simple span's lines (hand derivation), for two equal forces P a
    // quarter span apart (d = L/4) driving forward at the same speed, at lateral e on a span
    // that twists, and for one force driving backward from the far support:
    // - moment at x = L/4: the rear force at the section and the front one at midspan,
    //   P (3L/16 + L/8) = 5 P L / 16 (the front one at the section gives 3 P L / 16 only);
    //   one force either way: 3 P L / 16;
    // - shear at x (dM/dx): both just right of it, P (3/4 + 1/2) = 5 P / 4; the front one just
    //   left of it (the rear one then off the span), -P / 4; one force: 3 P / 4 and -P / 4;
    // - each end support: the rear force on it and the front one d inside, P (1 + 3/4);
    //   one force: P;
    // - the twist at midspan (the moment line over GJ times the torque P e): the front force
    //   at midspan and the rear one at L/4, P e (L/4 + L/8) / GJ; one force: P e L / (4 GJ).
    // Before this, the static references stood every force at the first one's place.
    let (p, e, d, x) = (100.0e3, 1.5, L / 4.0, L / 4.0);
    let gj = 2.5e10;
    let twisting = || {
        Viaduct::new(&[common::paper_span(10, 0.005)], 0.0, 0.0)
            .unwrap()
            .with_torsion(Torsion {
                rigidity: gj,
                polar_inertia: 1.66e5,
            })
            .unwrap()
    };
    let backward = Motion {
        direction: Direction::Backward,
        ..Motion::constant(L, 20.0)
    };
    let cases = [
        (
            "pair",
            vec![
                (common::moving_force(p), Motion::constant(0.0, 20.0)),
                (common::moving_force(p), Motion::constant(-d, 20.0)),
            ],
            [5.0 * p * L / 16.0, 1.25 * p, -0.25 * p, 1.75 * p],
            3.0 * p * e * L / (8.0 * gj),
        ),
        (
            "backward",
            vec![(common::moving_force(p), backward)],
            [3.0 * p * L / 16.0, 0.75 * p, -0.25 * p, p],
            p * e * L / (4.0 * gj),
        ),
    ];
    for (name, traffic, [moment, v_max, v_min, reaction], twist) in cases {
        let via = twisting();
        let prof = RoadProfile::smooth(&via);
        let sys = CoupledSystem::with_traffic(traffic, via, prof, 0.0)
            .unwrap()
            .with_lane_offset(e)
            .unwrap();
        let run =
            cross_sections(&sys, Newmark::default(), 1e-3, StaticMethod::Exact, &[x]).unwrap();
        let r = &run.sections[0];
        // The extremes are at a force on a breakpoint (exactly a candidate instant), or a
        // hair (1e-9 of the span) beside it for the shear: 1e-8 relative.
        assert!(
            (r.max_static_moment_nm / moment - 1.0).abs() < 1e-9,
            "{name}: {} vs {moment}",
            r.max_static_moment_nm
        );
        assert_eq!(r.min_static_moment_nm, 0.0, "{name}");
        assert!((r.max_static_shear_n / v_max - 1.0).abs() < 1e-8, "{name}");
        assert!((r.min_static_shear_n / v_min - 1.0).abs() < 1e-8, "{name}");
        for s in &run.reactions {
            assert!(
                (s.max_static_reaction_n / reaction - 1.0).abs() < 1e-9,
                "{name}: support {} {} vs {reaction}",
                s.support,
                s.max_static_reaction_n
            );
            assert!(s.min_static_reaction_n.abs() < 1e-9 * p, "{name}");
        }
        // The deflection line is smooth: the reference is a scan of 200 001 positions of
        // the front force (spacing 0.17 mm: the peak is missed by at most its curvature times
        // the spacing squared, 1e-9 of it).
        let fronts: Vec<f64> = sys.traffic.members.iter().map(|m| m.motion.start).collect();
        let n = 200_000;
        let y_ref = (0..=n)
            .map(|k| {
                let s = 2.0 * L * k as f64 / n as f64;
                fronts
                    .iter()
                    .map(|&f0| {
                        // Forward: the front force at s - (its lag d); backward: at L - s.
                        let a = if name == "backward" { L - s } else { s + f0 };
                        if (0.0..=L).contains(&a) {
                            p * deflection_influence(L, EI, x, a)
                        } else {
                            0.0
                        }
                    })
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        assert!(
            (r.max_static_deflection_m / y_ref - 1.0).abs() < 1e-7,
            "{name}: {} vs {y_ref}",
            r.max_static_deflection_m
        );
        let c = cross(&sys, &CrossingOptions::default()).unwrap();
        let st = c.torsion[0].max_static_abs_twist_rad.unwrap();
        assert!(
            (st / twist - 1.0).abs() < 1e-9,
            "{name}: twist {st} vs {twist}"
        );
    }
}
