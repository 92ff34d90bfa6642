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
