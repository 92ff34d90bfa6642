//! The `FastStepper` against the plain dense assembly of the whole coupled system.

use crate::common;

use kane_core::StaticLoads;
use kane_core::numeric::LinearVehicle;
use nalgebra::DMatrix;
use vbi_solver::bridge::profile::{Hog, IsoClass, RoadProfile, Roughness};
use vbi_solver::bridge::span::{Damping, Span};
use vbi_solver::bridge::viaduct::Viaduct;
use vbi_solver::crossing::coupling::CoupledSystem;
use vbi_solver::crossing::integrate::{DenseStepper, FastStepper, Newmark, Stepper};

fn system(ct: f64) -> CoupledSystem {
    system_with(common::half_car(ct))
}

fn system_with(vehicle: LinearVehicle) -> CoupledSystem {
    // Three unequal spans with different modes and damping so every structural case occurs:
    // tyres on two spans at once, free spans behind, spans ahead at rest, joints.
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
            modes: 6,
            damping: Damping::rayleigh_from_two(5.0, 40.0, 0.03),
        },
        Span {
            length_m: 15.0,
            mass_per_length: 9000.0,
            flexural_rigidity: 6.0e9,
            modes: 3,
            damping: Damping::PerMode(vec![0.01, 0.02]),
        },
    ];
    let v = Viaduct::new(&spans, 6.0, 4.0).unwrap();
    let r = Roughness::new(IsoClass::C, 11);
    let p = RoadProfile::new(&v, Hog::Sine(0.02), Some(&r)).unwrap();
    CoupledSystem::new(vehicle, v, p, 20.0).unwrap()
}

fn compare(sys: &CoupledSystem, nm: Newmark) {
    let dt = 5.0e-4;
    let mut fast = FastStepper::new(sys, nm, dt).unwrap();
    let mut dense = DenseStepper::new(sys, nm, dt).unwrap();
    let steps = (sys.duration() / dt).ceil() as usize;
    let mut worst = 0.0f64;
    // Scale of each unknown: its largest magnitude over the run (modal coordinates and vehicle
    // DOFs differ by orders of magnitude, so compare relative to each one's own scale).
    let n = sys.total_dofs();
    let mut hist_f = Vec::with_capacity(steps);
    let mut hist_d = Vec::with_capacity(steps);
    for _ in 0..steps {
        fast.step().unwrap();
        dense.step().unwrap();
        let (a, b) = (fast.state(), dense.state());
        hist_f.push((a.u.to_vec(), a.tyre_forces.to_vec()));
        hist_d.push((b.u.to_vec(), b.tyre_forces.to_vec()));
    }
    for j in 0..n {
        let scale = hist_d
            .iter()
            .map(|h| h.0[j].abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        for (f, d) in hist_f.iter().zip(&hist_d) {
            let r = (f.0[j] - d.0[j]).abs() / scale;
            worst = worst.max(r);
        }
    }
    for i in 0..sys.tyres() {
        let scale = hist_d.iter().map(|h| h.1[i].abs()).fold(0.0, f64::max);
        for (f, d) in hist_f.iter().zip(&hist_d) {
            worst = worst.max((f.1[i] - d.1[i]).abs() / scale);
        }
    }
    // Both solve the same linear equations each step, one by an exact Woodbury/Schur reduction,
    // one by LU of the full matrix; the difference is round-off, amplified slowly over the run.
    assert!(worst < 1e-9, "largest relative difference {worst:e}");
}

#[test]
fn fast_and_dense_histories_agree_to_1e_9() {
    compare(&system(0.0), Newmark::default());
}

#[test]
fn agree_with_tyre_damping_and_other_newmark_parameters() {
    compare(
        &system(800.0),
        Newmark {
            beta: 0.3025,
            gamma: 0.6,
        },
    );
}

/// Each step of the dense reference taken from the `FastStepper`'s state: the largest
/// one-step difference, relative to each unknown's largest magnitude over the run.
fn one_step_difference(sys: &CoupledSystem) -> f64 {
    let dt = 5.0e-4;
    let mut fast = FastStepper::new(sys, Newmark::default(), dt).unwrap();
    let mut dense = DenseStepper::new(sys, Newmark::default(), dt).unwrap();
    let steps = (sys.duration() / dt).ceil() as usize;
    let (mut hist_f, mut hist_d) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
    for _ in 0..steps {
        dense.set_state(&fast.state()).unwrap();
        fast.step().unwrap();
        dense.step().unwrap();
        hist_f.push(fast.state().u.to_vec());
        hist_d.push(dense.state().u.to_vec());
    }
    let mut worst = 0.0f64;
    for j in 0..sys.total_dofs() {
        let scale = hist_d.iter().map(|h| h[j].abs()).fold(1e-300, f64::max);
        for (f, d) in hist_f.iter().zip(&hist_d) {
            worst = worst.max((f[j] - d[j]).abs() / scale);
        }
    }
    worst
}

/// The B-double with its tyres reversed and interleaved.
fn shuffled_b_double() -> LinearVehicle {
    let mut v = vbi_solver::vehicle::linear("b-double", Some(StaticLoads::Given))
        .expect("built-in vehicle");
    let n = v.tyres.len();
    v.tyres = (0..n)
        .map(|k| v.tyres[if k % 2 == 0 { n - 1 - k / 2 } else { k / 2 }].clone())
        .collect();
    v
}

#[test]
fn agree_for_nine_tyres_listed_out_of_driving_order() {
    // The B-double (9 tyres over 25 m) stands on up to three of these short spans at once, so
    // the contact system has several groups and more than two chunks of lanes; its tyres
    // are reversed and interleaved so the stepper's internal driving order differs from theirs.
    let v = shuffled_b_double();
    // Over the whole run the two round-offs drift apart like a random walk (1.9e-9 on the
    // tractor pitch after 6,000 steps, the same with the earlier unpadded kernel), so compare
    // single steps from one state: two factorizations of the same equations agree to the
    // round-off of one solve (measured 2.8e-14; the bound leaves a factor of ~400 for other
    // compilers and targets while still catching any wrong term, which shows at 1e-6 or more).
    let worst = one_step_difference(&system_with(v));
    assert!(
        worst < 1e-11,
        "largest one-step relative difference {worst:e}"
    );
}

#[test]
fn agree_for_tyres_under_a_rigid_body() {
    // No axle masses: each tyre couples to bounce and pitch (a coupling row that is not a unit
    // vector). Six tyres at levers symmetric about the centre of gravity, so equal static loads
    // are in equilibrium; K = sum k_t g g^T, C = sum c_t g g^T.
    let (m, i, kt, ct) = (20000.0, 90000.0, 1.5e6, 3000.0);
    let levers = [-4.8, -3.5, -2.2, 2.2, 3.5, 4.8];
    let mut k = DMatrix::zeros(2, 2);
    let mut c = DMatrix::zeros(2, 2);
    let tyres = levers
        .iter()
        .map(|&l| {
            let g = [1.0, l];
            for a in 0..2 {
                for b in 0..2 {
                    k[(a, b)] += kt * g[a] * g[b];
                    c[(a, b)] += ct * g[a] * g[b];
                }
            }
            kane_core::numeric::Tyre {
                axle: format!("tyre{l}"),
                dof: None,
                coupling: g.to_vec(),
                offset_m: 4.8 - l,
                lateral_m: 0.0,
                tyre_stiffness: kt,
                tyre_damping: ct,
                static_load_n: m * common::G / levers.len() as f64,
            }
        })
        .collect();
    let v = LinearVehicle {
        name: "rigid".into(),
        dofs: vec!["body.bounce".into(), "body.pitch".into()],
        mass: DMatrix::from_row_slice(2, 2, &[m, 0.0, 0.0, i]),
        damping: c,
        stiffness: k,
        tyres,
    };
    compare(&system_with(v), Newmark::default());
}

#[test]
fn avx2_and_portable_builds_of_the_step_are_bit_identical() {
    // Same operations in the same order (no reassociation), only the register width differs
    // and how a fused multiply-add is computed: an instruction in the AVX2+FMA build, the
    // runtime's `fma` in the portable one, both rounded once. On a CPU without AVX2 and FMA
    // both runs take the portable build. Nine
    // tyres in three chunks of lanes over up to three spans; and spans that twist under a 3-D
    // truck in a lane (the torsional rows' second recurrence).
    let truck = vbi_solver::vehicle::linear("sa5-3d", None).expect("built-in vehicle");
    for sys in [
        system_with(shuffled_b_double()),
        twisting_system(truck, 0.8),
    ] {
        bit_identical(&sys);
    }
}

fn bit_identical(sys: &CoupledSystem) {
    let dt = 5.0e-4;
    let mut wide = FastStepper::new(sys, Newmark::default(), dt).unwrap();
    let mut portable = FastStepper::new(sys, Newmark::default(), dt)
        .unwrap()
        .portable();
    for _ in 0..(sys.duration() / dt).ceil() as usize {
        wide.step().unwrap();
        portable.step().unwrap();
        let (a, b) = (wide.state(), portable.state());
        assert!(a.u.iter().zip(b.u).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert!(
            a.tyre_forces
                .iter()
                .zip(b.tyre_forces)
                .all(|(x, y)| x.to_bits() == y.to_bits())
        );
    }
}

/// The spans of [`system_with`] as one girder continuous over its supports.
fn continuous_system(vehicle: LinearVehicle) -> CoupledSystem {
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
    let r = Roughness::new(IsoClass::C, 11);
    let p = RoadProfile::new(&v, Hog::Sine(0.02), Some(&r)).unwrap();
    CoupledSystem::new(vehicle, v, p, 20.0).unwrap()
}

#[test]
fn agree_on_a_continuous_girder() {
    // One sampled block over three unequal spans: the stepper's Hermite shapes at the tyres
    // against the dense assembly's, with every tyre on one block (one full contact system).
    compare(
        &continuous_system(common::half_car(0.0)),
        Newmark::default(),
    );
    assert!(one_step_difference(&continuous_system(shuffled_b_double())) < 1e-11);
}

/// The spans of [`system_with`] twisting, with two independent wheel tracks of roughness and
/// the vehicle `lane` m left of the deck's centre line.
fn twisting_system(vehicle: LinearVehicle, lane: f64) -> CoupledSystem {
    let plain = system_with(vehicle.clone());
    let v = plain
        .viaduct
        .with_torsion(vbi_solver::bridge::span::Torsion {
            rigidity: 3.0e9,
            polar_inertia: 5.0e4,
        })
        .unwrap();
    let r = Roughness {
        tracks: vbi_solver::bridge::profile::RoughnessTracks::Correlated { coherence: 0.4 },
        ..Roughness::new(IsoClass::C, 11)
    };
    let p = RoadProfile::new(&v, Hog::Sine(0.02), Some(&r)).unwrap();
    CoupledSystem::new(vehicle, v, p, 20.0)
        .unwrap()
        .with_lane_offset(lane)
        .unwrap()
}

#[test]
fn agree_on_spans_that_twist_under_wheels_in_a_lane_on_two_wheel_tracks() {
    // The torsional rows of each span's block (shapes y_i theta_n(x_i), the recurrence
    // started from y_i sin) and each wheel's own track of the road, against the dense
    // assembly of the same shapes: a half car whose tyres stand at two lateral positions,
    // over the whole run as the plane cases above, and a 3-D articulated truck (10 wheels in
    // three chunks of lanes) step by step.
    let mut v = common::half_car(400.0);
    v.tyres[0].lateral_m = 0.9;
    v.tyres[1].lateral_m = -0.7;
    compare(&twisting_system(v, 1.1), Newmark::default());
    let truck = vbi_solver::vehicle::linear("sa5-3d", None).expect("built-in vehicle");
    let worst = one_step_difference(&twisting_system(truck, -1.6));
    assert!(
        worst < 1e-11,
        "largest one-step relative difference {worst:e}"
    );
}
