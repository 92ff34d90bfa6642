//! Crossing benchmarks: the `FastStepper` on the two target cases, and the dense
//! faer reference on the same systems for the speed-up. Run with
//! `cargo bench -p vbi-solver --bench crossing`.

use kane_core::StaticLoads;
use vbi_solver::crossing::coupling::CoupledSystem;
use vbi_solver::crossing::integrate::{DenseStepper, FastStepper, Newmark, Stepper};
use vbi_solver::crossing::response::{CrossingOptions, cross, run};
use vbi_solver::crossing::scenario::Scenario;

fn main() {
    divan::main();
}

fn system(name: &str, spans: usize, kmh: f64) -> CoupledSystem {
    let s = Scenario {
        vehicle: name.into(),
        static_loads: Some(StaticLoads::Given),
        spans,
        speed_kmh: kmh,
        ..Scenario::default()
    };
    s.system().unwrap()
}

fn opts() -> CrossingOptions {
    CrossingOptions {
        dt: Some(1.0e-3),
        ..Default::default()
    }
}

/// SA5 over one 28 m span at 80 km/h, dt 1 ms: whole crossing including static peaks.
#[divan::bench(sample_count = 50)]
fn sa5_one_span_80kmh(b: divan::Bencher) {
    let sys = system("sa5", 1, 80.0);
    b.bench(|| cross(divan::black_box(&sys), &opts()).unwrap().max_daf());
}

/// B-double over 15 spans of 28 m at 100 km/h, dt 1 ms (about 16,000 steps).
#[divan::bench(sample_count = 20)]
fn bdouble_15_spans_100kmh(b: divan::Bencher) {
    let sys = system("b-double", 15, 100.0);
    b.bench(|| cross(divan::black_box(&sys), &opts()).unwrap().max_daf());
}

/// The 3-D B-double (18 wheels) 1.75 m off the centre line over 15 spans that twist (10
/// bending and 10 torsional modes each), with edge girders: the cost of torsion against
/// `bdouble_15_spans_100kmh`.
#[divan::bench(sample_count = 20)]
fn bdouble_3d_15_twisting_spans_100kmh(b: divan::Bencher) {
    let sys = Scenario {
        vehicle: "b-double-3d".into(),
        static_loads: Some(StaticLoads::Given),
        lane_offset_m: 1.75,
        torsional_rigidity_nm2: Some(2.5e10),
        polar_inertia_kg_m: Some(1.66e5),
        deck_girders: Some(vbi_solver::bridge::deck::DeckGirders {
            count: 5,
            spacing_m: 2.5,
        }),
        ..Scenario::default()
    }
    .system()
    .unwrap();
    b.bench(|| cross(divan::black_box(&sys), &opts()).unwrap().max_daf());
}

/// The same crossing with the portable build of the step (no AVX2), for the gain of the
/// AVX2 build (bit-identical results).
#[divan::bench(sample_count = 20)]
fn bdouble_15_spans_100kmh_portable(b: divan::Bencher) {
    let sys = system("b-double", 15, 100.0);
    b.bench(|| {
        let mut st = FastStepper::new(&sys, Newmark::default(), 1.0e-3)
            .unwrap()
            .portable();
        run(divan::black_box(&sys), &mut st, &opts())
            .unwrap()
            .max_daf()
    });
}

/// The B-double stepping loop alone over 15 spans (no recovery, no static peaks).
#[divan::bench(sample_count = 20)]
fn bdouble_15_spans_steps_only(b: divan::Bencher) {
    let sys = system("b-double", 15, 100.0);
    let steps = (sys.duration() / 1.0e-3).ceil() as usize;
    b.bench(|| {
        let mut st = FastStepper::new(&sys, Newmark::default(), 1.0e-3).unwrap();
        for _ in 0..steps {
            st.step().unwrap();
        }
        st.state().u[0]
    });
}

/// 1000 steps of the dense faer reference, B-double on one span (23 unknowns).
#[divan::bench(sample_count = 5)]
fn dense_bdouble_one_span_1000_steps(b: divan::Bencher) {
    let sys = system("b-double", 1, 100.0);
    b.bench(|| {
        let mut st = DenseStepper::new(&sys, Newmark::default(), 1.0e-3).unwrap();
        for _ in 0..1000 {
            st.step().unwrap();
        }
        st.state().u[0]
    });
}

/// 1000 steps of the `FastStepper`, B-double on one span, for the ratio with the above.
#[divan::bench(sample_count = 20)]
fn fast_bdouble_one_span_1000_steps(b: divan::Bencher) {
    let sys = system("b-double", 1, 100.0);
    b.bench(|| {
        let mut st = FastStepper::new(&sys, Newmark::default(), 1.0e-3).unwrap();
        for _ in 0..1000 {
            st.step().unwrap();
        }
        st.state().u[0]
    });
}

/// 100 steps of the dense reference over 15 spans (163 unknowns).
#[divan::bench(sample_count = 5)]
fn dense_bdouble_15_spans_100_steps(b: divan::Bencher) {
    let sys = system("b-double", 15, 100.0);
    b.bench(|| {
        let mut st = DenseStepper::new(&sys, Newmark::default(), 1.0e-3).unwrap();
        for _ in 0..100 {
            st.step().unwrap();
        }
        st.state().u[0]
    });
}

/// The paper's 15 spans of 28 m (10 modes each) as one continuous girder.
fn continuous() -> Scenario {
    Scenario {
        vehicle: "b-double".into(),
        static_loads: Some(StaticLoads::Given),
        bridge: vbi_solver::crossing::scenario::BridgeModel::Continuous,
        ..Scenario::default()
    }
}

/// Its modes: 600 elements (1186 unknowns), 150 modes, and the exact static lines.
#[divan::bench(sample_count = 5)]
fn continuous_girder_15_spans_modes(b: divan::Bencher) {
    let s = continuous();
    b.bench(|| s.viaduct().unwrap().total_modes());
}

/// The B-double across it at 100 km/h, dt 1 ms: one sampled block of 150 modes under every
/// tyre on the bridge.
#[divan::bench(sample_count = 10)]
fn bdouble_15_continuous_spans_100kmh(b: divan::Bencher) {
    let sys = continuous().system().unwrap();
    b.bench(|| cross(divan::black_box(&sys), &opts()).unwrap().max_daf());
}

/// The sections' own run of the B-double over `spans` simple spans at 100 km/h, dt 1 ms, a
/// section at midspan of span 8 and every support's reaction.
fn sections_run(b: divan::Bencher, spans: usize) {
    let sys = system("b-double", spans, 100.0);
    b.bench(|| {
        vbi_solver::crossing::sections::cross_sections(
            divan::black_box(&sys),
            Newmark::default(),
            1.0e-3,
            vbi_solver::crossing::response::StaticMethod::Exact,
            &[210.0],
        )
        .unwrap()
        .retired_blocks
    });
}

/// Four B-doubles in a platoon, 10 m from the rear axle of one to the front axle of the next,
/// over 15 spans at 100 km/h, dt 1 ms: compare with `bdouble_15_spans_100kmh`, one truck.
#[divan::bench(sample_count = 10)]
fn platoon_4_bdouble_15_spans_100kmh(b: divan::Bencher) {
    let s = Scenario {
        vehicle: "b-double".into(),
        static_loads: Some(StaticLoads::Given),
        platoon: Some(vbi_solver::crossing::scenario::Platoon {
            vehicles: 4,
            gap_m: 10.0,
        }),
        ..Scenario::default()
    };
    let sys = s.system().unwrap();
    b.bench(|| cross(divan::black_box(&sys), &opts()).unwrap().max_daf());
}

/// The sections' run over 15 spans. Against `bdouble_15_spans_100kmh` (the midspans' run),
/// the cost of `sections_m`.
#[divan::bench(sample_count = 20)]
fn bdouble_15_spans_100kmh_sections(b: divan::Bencher) {
    sections_run(b, 15);
}

/// The same over 150 spans: the spans the vehicle has left are retired once they can move no
/// extreme, so the cost grows with the length, not its square (some 15 times the 15 spans'
/// cost, 0.74 s against 0.05 s on the reference machine, not 100 times: a span stays until
/// its free vibration has decayed inside the extremes, some ten spans behind the vehicle at
/// 0.5 % damping).
#[divan::bench(sample_count = 5)]
fn bdouble_150_spans_100kmh_sections(b: divan::Bencher) {
    sections_run(b, 150);
}

/// Four B-double crossings of the 15 spans at 94, 96, 98 and 100 km/h, dt 1 ms, stepping
/// only (no recording): one after the other by their own `FastStepper`s.
#[divan::bench(sample_count = 10)]
fn four_bdouble_15_spans_steps_alone(b: divan::Bencher) {
    let systems: Vec<CoupledSystem> = [94.0, 96.0, 98.0, 100.0]
        .map(|v| system("b-double", 15, v))
        .into();
    b.bench(|| {
        let mut s = 0.0;
        for sys in &systems {
            let mut st = FastStepper::new(sys, Newmark::default(), 1.0e-3).unwrap();
            for _ in 0..(sys.duration() / 1.0e-3).ceil() as usize {
                st.step().unwrap();
            }
            s += st.state().u[0];
        }
        s
    });
}

/// The same four crossings stepped together in the lanes of a `Lockstep` (bit for bit the
/// same states).
#[divan::bench(sample_count = 10)]
fn four_bdouble_15_spans_steps_lockstep(b: divan::Bencher) {
    use vbi_solver::crossing::integrate::Lockstep;
    let systems: Vec<CoupledSystem> = [94.0, 96.0, 98.0, 100.0]
        .map(|v| system("b-double", 15, v))
        .into();
    b.bench(|| {
        let steppers: Vec<FastStepper<'_>> = systems
            .iter()
            .map(|sys| FastStepper::new(sys, Newmark::default(), 1.0e-3).unwrap())
            .collect();
        let ends: Vec<usize> = systems
            .iter()
            .map(|sys| (sys.duration() / 1.0e-3).ceil() as usize)
            .collect();
        let mut lock = Lockstep::like(&steppers[0]).unwrap();
        for (l, st) in steppers.into_iter().enumerate() {
            lock.load(l, st);
        }
        let mut s = 0.0;
        while !lock.is_empty() {
            for r in lock.step() {
                r.unwrap();
            }
            for (l, &end) in ends.iter().enumerate() {
                if lock.lane(l).is_some_and(|f| f.state().step == end) {
                    s += lock.take(l).unwrap().state().u[0];
                }
            }
        }
        s
    });
}

/// Four whole B-double crossings of the 15 spans (94-100 km/h, dt 1 ms, recording, span
/// retirement, static peaks), one after the other by `cross`.
#[divan::bench(sample_count = 10)]
fn four_bdouble_15_spans_alone(b: divan::Bencher) {
    let systems: Vec<CoupledSystem> = [94.0, 96.0, 98.0, 100.0]
        .map(|v| system("b-double", 15, v))
        .into();
    b.bench(|| {
        systems
            .iter()
            .map(|sys| cross(sys, &opts()).unwrap().max_daf())
            .sum::<f64>()
    });
}

/// The same four crossings through `cross_lockstep` (bit for bit the same results).
#[divan::bench(sample_count = 10)]
fn four_bdouble_15_spans_lockstep(b: divan::Bencher) {
    let systems: Vec<CoupledSystem> = [94.0, 96.0, 98.0, 100.0]
        .map(|v| system("b-double", 15, v))
        .into();
    let o = opts();
    let cases: Vec<(&CoupledSystem, &CrossingOptions)> = systems.iter().map(|s| (s, &o)).collect();
    b.bench(|| {
        vbi_solver::crossing::response::cross_lockstep(&cases)
            .into_iter()
            .map(|r| r.unwrap().max_daf())
            .sum::<f64>()
    });
}
