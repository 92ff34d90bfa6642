//! The structured stepper against the plain dense assembly of the whole coupled system.

mod common;

use vbi_solver::bridge::{Damping, Span};
use vbi_solver::coupling::CoupledSystem;
use vbi_solver::integrate::{DenseStepper, FastStepper, Newmark, Stepper};
use vbi_solver::profile::{Hog, IsoClass, RoadProfile, Roughness};
use vbi_solver::viaduct::Viaduct;

fn system(ct: f64) -> CoupledSystem {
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
    CoupledSystem::new(common::half_car(ct), v, p, 20.0).unwrap()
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
        hist_f.push((a.u.to_vec(), a.contact_forces.to_vec()));
        hist_d.push((b.u.to_vec(), b.contact_forces.to_vec()));
    }
    for j in 0..n {
        let scale = hist_d
            .iter()
            .map(|h| h.0[j].abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        for (f, d) in hist_f.iter().zip(&hist_d) {
            worst = worst.max((f.0[j] - d.0[j]).abs() / scale);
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
fn structured_and_dense_histories_agree_to_1e_9() {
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
