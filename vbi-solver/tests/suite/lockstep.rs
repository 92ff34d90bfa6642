//! Crossings stepped together in the lanes of a `Lockstep` against each crossing stepped alone
//! by its own `FastStepper`.

use crate::common;

use kane_core::StaticLoads;
use kane_core::numeric::LinearVehicle;
use vbi_solver::bridge::profile::{Hog, IsoClass, RoadProfile, Roughness};
use vbi_solver::bridge::span::Span;
use vbi_solver::bridge::viaduct::Viaduct;
use vbi_solver::crossing::coupling::{Contact, CoupledSystem};
use vbi_solver::crossing::integrate::{
    FastStepper, LOCKSTEP_WIDTH, Lockstep, Newmark, Stepper, default_dt,
};

fn b_double() -> LinearVehicle {
    vbi_solver::vehicle::linear("b-double", Some(StaticLoads::Given)).expect("built-in vehicle")
}

/// `n` equal spans of `length` m with 10 modes, hog `hog` m, a road of `class` (or smooth), at
/// `kmh`.
fn system(
    n: usize,
    length: f64,
    zeta: f64,
    hog: f64,
    class: Option<IsoClass>,
    kmh: f64,
) -> CoupledSystem {
    let span = Span {
        length_m: length,
        ..common::paper_span(10, zeta)
    };
    let v = Viaduct::new(&vec![span; n], 8.0, 5.0).unwrap();
    let r = class.map(|c| Roughness::new(c, 7));
    let p = RoadProfile::new(&v, Hog::Sine(hog), r.as_ref()).unwrap();
    CoupledSystem::new(b_double(), v, p, kmh / 3.6).unwrap()
}

/// Whether two states are the same numbers (`==`, so +0 and -0 are one).
fn same(a: &FastStepper<'_>, b: &FastStepper<'_>) -> bool {
    let (a, b) = (a.state(), b.state());
    let eq = |x: &[f64], y: &[f64]| x.len() == y.len() && x.iter().zip(y).all(|(p, q)| p == q);
    a.step == b.step
        && a.time == b.time
        && eq(a.u, b.u)
        && eq(a.v, b.v)
        && eq(a.a, b.a)
        && eq(a.tyre_forces, b.tyre_forces)
        && eq(a.tyre_x, b.tyre_x)
        && a.tyre_span == b.tyre_span
        && a.span_active == b.span_active
}

#[test]
fn a_lockstep_lane_is_its_fast_stepper_bit_for_bit() {
    // Five crossings of the B-double that differ in everything a lane may differ in: span
    // count and length (on 12 m spans it stands on three at once), damping, hog, road class,
    // speed and so time step; the fifth takes the lane the shortest run leaves. Each lane does
    // the single stepper's operations in its order, so every state must be equal exactly:
    // any reordered sum or a wrong mask shows in the last bits within a few steps.
    let systems = [
        system(15, 28.0, 0.02, 0.07, None, 100.0),
        system(3, 28.0, 0.02, 0.07, Some(IsoClass::B), 60.0),
        system(4, 12.0, 0.015, 0.03, Some(IsoClass::C), 80.0),
        system(2, 28.0, 0.005, 0.0, None, 117.0),
        system(1, 28.0, 0.02, 0.07, Some(IsoClass::B), 45.0),
    ];
    let nm = Newmark::default();
    fn steppers(sys: &CoupledSystem, nm: Newmark) -> (FastStepper<'_>, FastStepper<'_>, usize) {
        let dt = default_dt(sys);
        let f = FastStepper::new(sys, nm, dt).unwrap();
        (f.clone(), f, (sys.duration() / dt).ceil() as usize)
    }
    let mut runs: Vec<_> = systems.iter().map(|s| steppers(s, nm)).collect();
    let mut lock = Lockstep::like(&runs[0].0).expect("the B-double over simple spans fits");
    let mut queue: Vec<usize> = (0..runs.len()).rev().collect();
    let mut in_lane = [usize::MAX; LOCKSTEP_WIDTH];
    let mut alone: Vec<Option<FastStepper<'_>>> = runs.iter().map(|r| Some(r.1.clone())).collect();
    let mut done = 0;
    let mut compared = 0usize;
    loop {
        for (l, slot) in in_lane.iter_mut().enumerate() {
            if lock.lane(l).is_none()
                && let Some(k) = queue.pop()
            {
                assert!(lock.fits(&runs[k].0));
                lock.load(l, runs[k].0.clone());
                *slot = k;
            }
        }
        if lock.is_empty() {
            break;
        }
        let out = lock.step();
        for l in 0..LOCKSTEP_WIDTH {
            let Some(f) = lock.lane(l) else { continue };
            let k = in_lane[l];
            out[l].as_ref().expect("the lane steps");
            let a = alone[k].as_mut().unwrap();
            a.step().unwrap();
            assert!(
                same(f, a),
                "crossing {k} in lane {l} differs from its own stepper at step {}",
                f.state().step
            );
            compared += 1;
            if f.state().step == runs[k].2 {
                lock.take(l);
                alone[k] = None;
                done += 1;
            }
        }
    }
    assert_eq!(done, runs.len());
    // The whole of every run was compared (about 16,000 steps for the longest).
    let total: usize = runs.iter_mut().map(|r| r.2).sum();
    assert_eq!(compared, total);
}

#[test]
fn only_crossings_of_the_lanes_form_take_a_lane() {
    let simple = system(3, 28.0, 0.02, 0.07, None, 80.0);
    let dt = default_dt(&simple);
    let f = FastStepper::new(&simple, Newmark::default(), dt).unwrap();
    assert!(f.lockstep_ready());
    // Unequal spans are not alike; separating tyres and damped tyres change the step's form.
    let mut spans = vec![common::paper_span(10, 0.02); 3];
    spans[1].length_m = 20.0;
    let v = Viaduct::new(&spans, 8.0, 5.0).unwrap();
    let p = RoadProfile::new(&v, Hog::Sine(0.07), None).unwrap();
    let unequal = CoupledSystem::new(b_double(), v, p, 80.0 / 3.6).unwrap();
    let mut separating = simple.clone();
    separating.contact = Contact::Separating;
    let damped = {
        let v = Viaduct::new(&[common::paper_span(10, 0.02)], 8.0, 5.0).unwrap();
        let p = RoadProfile::new(&v, Hog::Sine(0.0), None).unwrap();
        CoupledSystem::new(common::half_car(2000.0), v, p, 20.0).unwrap()
    };
    for sys in [&unequal, &separating, &damped] {
        let f = FastStepper::new(sys, Newmark::default(), 1e-3).unwrap();
        assert!(!f.lockstep_ready());
        assert!(Lockstep::like(&f).is_none());
    }
    // Another shape (the half car's tyres and DOFs against the B-double's) does not fit.
    let lock = Lockstep::like(&f).unwrap();
    let v = Viaduct::new(&[common::paper_span(10, 0.02)], 8.0, 5.0).unwrap();
    let p = RoadProfile::new(&v, Hog::Sine(0.0), None).unwrap();
    let other = CoupledSystem::new(common::half_car(0.0), v, p, 20.0).unwrap();
    let g = FastStepper::new(&other, Newmark::default(), 1e-3).unwrap();
    assert!(g.lockstep_ready() && !lock.fits(&g));
}

#[test]
fn lockstep_crossings_are_the_crossings_run_alone() {
    // Nine crossings of two shapes (five B-doubles fill the four lanes and refill one; two SA5s
    // are too few for lanes and go alone), with one that takes no lane (unequal spans) and one
    // with histories: each result, spans and tyres, must be the one `cross` gives alone, to
    // the bit (`==` on every number), in the order given.
    use vbi_solver::crossing::response::{CrossingOptions, cross, cross_lockstep};
    let sa5 = |kmh: f64| {
        let v = Viaduct::new(&vec![common::paper_span(10, 0.02); 2], 8.0, 5.0).unwrap();
        let r = Roughness::new(IsoClass::B, 3);
        let p = RoadProfile::new(&v, Hog::Sine(0.07), Some(&r)).unwrap();
        let truck = vbi_solver::vehicle::linear("sa5", Some(StaticLoads::Given)).unwrap();
        CoupledSystem::new(truck, v, p, kmh / 3.6).unwrap()
    };
    let mut spans = vec![common::paper_span(10, 0.02); 3];
    spans[1].length_m = 20.0;
    let v = Viaduct::new(&spans, 8.0, 5.0).unwrap();
    let p = RoadProfile::new(&v, Hog::Sine(0.07), None).unwrap();
    let unequal = CoupledSystem::new(b_double(), v, p, 80.0 / 3.6).unwrap();
    let systems = [
        system(15, 28.0, 0.02, 0.07, None, 100.0),
        sa5(70.0),
        system(3, 28.0, 0.02, 0.07, Some(IsoClass::B), 60.0),
        unequal,
        system(4, 12.0, 0.015, 0.03, Some(IsoClass::C), 80.0),
        sa5(110.0),
        system(2, 28.0, 0.005, 0.0, None, 117.0),
        system(1, 28.0, 0.02, 0.07, Some(IsoClass::B), 45.0),
        system(15, 28.0, 0.02, 0.07, None, 80.0),
    ];
    let plain = CrossingOptions::default();
    let history = CrossingOptions {
        history: true,
        ..CrossingOptions::default()
    };
    let cases: Vec<(&CoupledSystem, &CrossingOptions)> = systems
        .iter()
        .enumerate()
        .map(|(k, s)| (s, if k == 2 { &history } else { &plain }))
        .collect();
    // All but the unequal spans and the history can take lanes: seven, in two shapes.
    let laned = cases
        .iter()
        .filter(|(s, o)| {
            !o.history
                && FastStepper::new(s, Newmark::default(), default_dt(s))
                    .unwrap()
                    .lockstep_ready()
        })
        .count();
    assert_eq!(laned, 7);
    let together = cross_lockstep(&cases);
    assert_eq!(together.len(), cases.len());
    for (k, (&(sys, opts), got)) in cases.iter().zip(&together).enumerate() {
        let want = cross(sys, opts).unwrap();
        let got = got.as_ref().unwrap();
        assert_eq!(got.span_results, want.span_results, "case {k}: spans");
        assert_eq!(got.tyres, want.tyres, "case {k}: tyres");
        assert_eq!((got.dt, got.steps), (want.dt, want.steps), "case {k}");
        assert_eq!(got.history.is_some(), want.history.is_some(), "case {k}");
    }
}
