//! A scenario runs what it says: its own vehicle with its own (or the vehicle's) static loads,
//! and what it records when written back is what ran.

use kane_core::StaticLoads;
use vbi_solver::crossing::scenario::Scenario;
use vbi_solver::study::Study;

fn loads(s: &Scenario) -> Vec<f64> {
    let sys = s.system().unwrap();
    sys.vehicle.tyres.iter().map(|t| t.static_load_n).collect()
}

#[test]
fn system_resolves_the_scenario_vehicle_and_its_static_loads() {
    let sa5 = Scenario {
        vehicle: "sa5".into(),
        spans: 1,
        ..Scenario::default()
    };
    assert_eq!(sa5.system().unwrap().vehicle.name, "sa5");
    // The quarter car declares `Equilibrium` and has no axle loads: `None` takes its choice.
    let q = Scenario {
        vehicle: "quarter-car".into(),
        spans: 1,
        ..Scenario::default()
    };
    assert_eq!(q.resolved_static_loads().unwrap(), StaticLoads::Equilibrium);
    q.system().unwrap();
    // An explicit choice overrides the vehicle's: the B-double's Table 1 loads (`Given`, its
    // own) and its equilibrium loads are different wheel forces.
    let with = |l| Scenario {
        static_loads: l,
        spans: 1,
        ..Scenario::default()
    };
    let own = loads(&with(None));
    assert_eq!(own, loads(&with(Some(StaticLoads::Given))));
    let eq = loads(&with(Some(StaticLoads::Equilibrium)));
    let expect: Vec<f64> = vbi_solver::vehicle::linear("b-double", Some(StaticLoads::Equilibrium))
        .unwrap()
        .tyres
        .iter()
        .map(|t| t.static_load_n)
        .collect();
    assert_eq!(eq, expect);
    assert_ne!(eq, own);
}

#[test]
fn a_caller_supplied_vehicle_is_recorded_by_its_name() {
    let mut s = Scenario {
        spans: 1,
        static_loads: Some(StaticLoads::Equilibrium),
        ..Scenario::default()
    };
    let v = vbi_solver::vehicle::linear("sa6", None).unwrap();
    s.system_with(v).unwrap();
    assert_eq!(s.vehicle, "sa6");
    // The loads are those the supplied model carries, not the scenario's former choice.
    assert_eq!(s.static_loads, None);
    assert!(!s.to_ron().contains("static_loads"));
}

#[test]
fn static_loads_read_from_old_files_and_written_back_as_they_were() {
    let given = Scenario::from_ron("(static_loads: Given)").unwrap();
    assert_eq!(given.static_loads, Some(StaticLoads::Given));
    assert!(given.to_ron().contains("static_loads: Given,"));
    assert_eq!(Scenario::from_ron(&given.to_ron()).unwrap(), given);
    let own = Scenario::from_ron("(spans: 2)").unwrap();
    assert_eq!(own.static_loads, None);
    assert_eq!(Scenario::from_ron(&own.to_ron()).unwrap(), own);
    // The paper's study files (written before the field became optional) read and write back
    // to the same text, so their cases keep their identities and their data stay valid. They
    // say `roughness_joints: Independent`, the paper's roughness (its Sec. 5).
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/results/data");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "ron") {
            let text = std::fs::read_to_string(&p).unwrap();
            let st = Study::from_ron(&text).unwrap();
            assert_eq!(st.base.static_loads, Some(StaticLoads::Given), "{p:?}");
            assert_eq!(st.to_ron().trim_end(), text.trim_end(), "{p:?}");
            n += 1;
        }
    }
    assert_eq!(n, 7);
}

#[test]
fn a_run_with_given_loads_off_the_mass_carries_a_warning() {
    // The paper's SA6 with its Table 1 loads (1.7 % more than its Table 2 masses): the run
    // succeeds and says so; with its equilibrium loads it has nothing to say about loads.
    let run = |loads| {
        Scenario {
            vehicle: "sa6".into(),
            static_loads: Some(loads),
            spans: 1,
            ..Scenario::default()
        }
        .run(false)
        .unwrap()
    };
    let given = run(StaticLoads::Given);
    let subjects: Vec<&str> = given.warnings.iter().map(|w| w.subject.as_str()).collect();
    assert!(
        subjects.contains(&"vehicle `sa6`: axle_loads_kg"),
        "{subjects:?}"
    );
    let own = run(StaticLoads::Equilibrium);
    assert!(
        own.warnings
            .iter()
            .all(|w| !w.subject.contains("axle_loads_kg")),
        "{:?}",
        own.warnings
    );
}

/// A rough road reaches every tyre over the whole run: on the default continuous road the
/// elevation under any tyre, from where the rearmost starts (behind the front axle at the
/// first support) to where the front ends (beyond the last support), changes from one 5 mm
/// point to the next by no more than its slope allows. (A defect found by trying it: behind
/// the approach and beyond the departure the road was flat, so each rear tyre met a step of
/// some 5 mm of Class B roughness at the first support and each front tyre fell off one at
/// the last, while the others were still on the spans: jolts of 18-30 kN in one step.)
#[test]
fn a_rough_road_reaches_every_tyre_without_a_step() {
    use vbi_solver::bridge::profile::IsoClass;
    for (approach, departure) in [(0.0, 0.0), (10.0, 5.0)] {
        let s = Scenario {
            vehicle: "sa5".into(),
            spans: 2,
            span_length_m: 20.0,
            roughness: Some(IsoClass::B),
            approach_m: approach,
            departure_m: departure,
            ..Scenario::default()
        };
        let sys = s.system().unwrap();
        let rear = (sys.vehicle.tyres.iter().map(|t| t.offset_m)).fold(0.0, f64::max);
        assert!(
            rear > 10.0,
            "a semi-trailer: its rear axle {rear} m behind the front"
        );
        let (from, to) = (-approach - rear, 40.0 + departure + rear);
        let dx = 0.005;
        let n = ((to - from) / dx) as usize;
        let xs = (0..=n).map(|i| from + i as f64 * dx);
        let road: Vec<(f64, f64)> = xs.map(|x| sys.profile.eval(x)).collect();
        // Each 5 mm change bounded by the steepest slope anywhere on the road (the sampled
        // road is piecewise linear between 20 mm points, its slope interpolated likewise, so
        // a cell's secant can exceed the slopes at its ends but not the largest one), with 10 %
        // to spare: a step of the roughness height, millimetres, is some 20 times that.
        let steepest = road.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
        let allowed = 1.1 * dx * steepest;
        let worst = (road.windows(2))
            .map(|w| (w[1].0 - w[0].0).abs() / allowed)
            .fold(0.0, f64::max);
        assert!(
            worst <= 1.0,
            "approach {approach} m: a jump {worst} times what the slope allows"
        );
        // Rough all the way: the road under the rearmost tyre at the start is not flat.
        assert!(sys.profile.eval(from + 0.01).0 != 0.0);
    }
}
