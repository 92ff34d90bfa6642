//! The rules of a vehicle description: every problem is reported, each at its place, and the
//! RON loader says on which line.

use kane_core::model::ModelError;
use kane_core::validate::{Item, Place, Problems, Range, Rule};
use kane_core::{StaticLoads, Vehicle};

const QUARTER: &str = r#"Vehicle(name: "q", parameters: {"k": 2.0e5},
    units: [Unit(name: "body", mass: 400.0)],
    axles: [Axle(name: "wheel", unit: "body", x: 0.0, role: Steer, mass: Some(40.0),
                 suspension: Some(SpringDamper(stiffness: 2.0e4)),
                 tyre: SpringDamper(stiffness: "k"))])"#;

fn parse(src: &str) -> Vehicle {
    ron::from_str(src).expect("the test's RON parses")
}

fn problems(v: &Vehicle) -> Problems {
    v.check().expect_err("the description breaks rules")
}

#[test]
fn every_problem_is_reported_at_its_place() {
    let mut v = parse(QUARTER);
    v.units[0].mass = (-1.0).into();
    v.axles[0].tyre.damping = (-5.0).into();
    v.axles[0].unit = "bdy".into();
    let p = problems(&v);
    let got: Vec<(Place, Rule)> = p
        .list
        .iter()
        .map(|p| (p.place.clone(), p.rule.clone()))
        .collect();
    assert_eq!(
        got,
        [
            (
                Place::field(Item::Unit("body".into()), "mass"),
                Rule::OutOfRange {
                    range: Range::Mass,
                    value: -1.0
                }
            ),
            (
                Place::field(Item::Axle("wheel".into()), "unit"),
                Rule::UnknownUnit {
                    name: "bdy".into(),
                    hint: " (did you mean `body`?)".into()
                }
            ),
            (
                Place::field(Item::Axle("wheel".into()), "tyre.damping"),
                Rule::OutOfRange {
                    range: Range::Damping,
                    value: -5.0
                }
            ),
        ]
    );
    let text = p.to_string();
    assert!(text.starts_with("vehicle `q` has 3 problems:"), "{text}");
    assert!(
        text.contains("unit `body`: mass must be positive and finite, got -1"),
        "{text}"
    );
    assert!(
        text.contains("axle `wheel`: tyre damping must be non-negative"),
        "{text}"
    );
}

#[test]
fn a_bad_parameter_is_reported_once_at_the_parameter() {
    let mut v = parse(QUARTER);
    v.parameters.insert("k".into(), 0.0);
    v.axles[0].suspension.as_mut().unwrap().stiffness = kane_core::model::Value::Param("k".into());
    v.axles[0].mass = Some(kane_core::model::Value::Param("k".into()));
    let p = problems(&v);
    assert_eq!(p.list.len(), 1, "{p}");
    assert_eq!(p.list[0].place, Place::item(Item::Parameter("k".into())));
    let Rule::ParameterOutOfRange { value, uses } = &p.list[0].rule else {
        panic!("{p}");
    };
    assert_eq!(*value, 0.0);
    let fields: Vec<_> = uses.iter().map(|(place, _)| place.field.unwrap()).collect();
    assert_eq!(fields, ["mass", "suspension.stiffness", "tyre.stiffness"]);
    // The RON path keeps naming the field that the value breaks.
    assert!(
        p.to_string()
            .contains("axle `wheel`: tyre stiffness must be positive"),
        "{p}"
    );
}

#[test]
fn missing_axle_loads_and_unused_parameters_have_their_own_rules() {
    let mut v = parse(QUARTER);
    v.static_loads = StaticLoads::Given;
    v.parameters.insert("spare".into(), 1.0);
    let rules: Vec<_> = problems(&v)
        .list
        .into_iter()
        .map(|p| (p.place, p.rule))
        .collect();
    assert_eq!(
        rules,
        [
            (
                Place::field(Item::Axle("wheel".into()), "axle_loads_kg"),
                Rule::MissingAxleLoad
            ),
            (
                Place::item(Item::Parameter("spare".into())),
                Rule::UnusedParameter
            ),
        ]
    );
}

#[test]
fn given_loads_asked_of_a_vehicle_without_them_is_its_own_error() {
    let d = kane_core::derive(&parse(QUARTER)).unwrap();
    let e = d
        .linear_vehicle_with(&d.defaults(), StaticLoads::Given)
        .unwrap_err();
    assert_eq!(
        e,
        ModelError::NoGivenLoads {
            vehicle: "q".into()
        }
    );
}

#[test]
fn a_unit_without_enough_supports_is_a_problem_before_any_numbers() {
    let mut v = parse(QUARTER);
    v.units[0].pitch_inertia = Some(100.0.into());
    let p = problems(&v);
    assert_eq!(
        p.list[0].rule,
        Rule::Unsupported {
            supports: 1,
            towed: false
        }
    );
    assert!(
        p.to_string().contains("`body.pitch` is unrestrained"),
        "{p}"
    );
}

#[test]
fn the_ron_loader_names_the_file_and_the_line_of_each_problem() {
    let src = QUARTER
        .replace("mass: 400.0", "mass: -400.0")
        .replace("stiffness: 2.0e4", "\n   stiffness: -2.0e4");
    let e = Vehicle::from_ron_named(&src, "q.ron").unwrap_err();
    let ModelError::Invalid(p) = &e else {
        panic!("{e}")
    };
    let lines: Vec<_> = p.list.iter().map(|p| p.line).collect();
    assert_eq!(lines, [Some(2), Some(5)], "{e}");
    let text = e.to_string();
    assert!(
        text.starts_with("q.ron: vehicle `q` has 2 problems:"),
        "{text}"
    );
    assert!(
        text.contains("line 2: unit `body`: mass must be positive"),
        "{text}"
    );
    assert!(
        text.contains("line 5: axle `wheel`: suspension stiffness must be positive"),
        "{text}"
    );
}

#[test]
fn a_parameter_problem_points_at_the_parameter_line() {
    let src = QUARTER.replace("{\"k\": 2.0e5}", "{\n  \"k\": -2.0e5,\n}");
    let e = Vehicle::from_ron_named(&src, "q.ron").unwrap_err();
    let ModelError::Invalid(p) = &e else {
        panic!("{e}")
    };
    assert_eq!(p.list[0].line, Some(2), "{e}");
    // A string in code has no file to open at a line.
    let e = Vehicle::from_ron(&src).unwrap_err();
    assert_eq!(
        e.to_string(),
        "parameter `k` is -200000, but axle `wheel`: tyre stiffness must be positive and finite"
    );
}

/// The message of `src` read as the file `q.ron`.
fn file_error(src: &str) -> String {
    Vehicle::from_ron_named(src, "q.ron")
        .expect_err("the description is refused")
        .to_string()
}

#[test]
fn a_tyre_stiffness_of_1e300_is_refused_at_its_field_not_by_the_modes() {
    // On the matrices, k = 1e300 drowns every other stiffness and the modal check called the
    // body's bounce an unrestrained mechanism and advised axles. The field check names it.
    let src = QUARTER.replace(r#"{"k": 2.0e5}"#, r#"{"k": 1e300}"#);
    let e = file_error(&src);
    assert!(
        e.contains(
            "parameter `k` is 1e+300, but axle `wheel`: tyre stiffness must be at most 1e+12 N/m"
        ),
        "{e}"
    );
    assert!(e.starts_with("q.ron: line 1:"), "{e}");
    assert!(!e.contains("unrestrained"), "{e}");
    let src = QUARTER.replace("stiffness: 2.0e4", "stiffness: 1e-300");
    let e = file_error(&src);
    assert!(
        e.contains("axle `wheel`: suspension stiffness must be at least 1 N/m, got 1e-300"),
        "{e}"
    );
}

#[test]
fn gravity_outside_a_sane_range_is_refused() {
    for (g, want) in [
        ("1e300", "gravity must be at most 30 m/s^2, got 1e+300"),
        ("981.0", "gravity must be at most 30 m/s^2, got 981"),
        ("0.001", "gravity must be at least 1 m/s^2, got 0.001"),
    ] {
        let src = QUARTER.replace(r#"name: "q","#, &format!(r#"name: "q", gravity: {g},"#));
        let e = file_error(&src);
        assert!(e.contains(want), "{e}");
    }
}

#[test]
fn an_axle_1_km_from_its_unit_is_refused_naming_the_axle() {
    let src = QUARTER.replace("x: 0.0", "x: -1000.0");
    let e = file_error(&src);
    assert_eq!(
        e,
        "q.ron: line 3: axle `wheel`: x must be at least -30 m, got -1000"
    );
}

#[test]
fn given_loads_of_1_kg_are_refused_by_their_sum() {
    // 1 kg under a 440 kg quarter car (400 kg body, 40 kg axle): the static wheel load would
    // carry 0.2 % of the weight, and every DAF would divide by a static response 440 times too
    // small (the bug: a DAF of 581). The sum rule refuses a gap above 20 %.
    let src = QUARTER.replace(
        "units:",
        "static_loads: Given, axle_loads_kg: {\"wheel\": 1.0}, units:",
    );
    let e = file_error(&src);
    assert!(
        e.contains("axle_loads_kg: the given axle loads sum to 1 kg but the vehicle's units and axles weigh 440 kg, 99.77 % apart"),
        "{e}"
    );
    // 10 % apart: accepted by the check (a run warns, `vbi_solver::vehicle`).
    let v = parse(&src.replace("1.0}", "484.0}"));
    assert!(v.check().is_ok());
    let sum = v.given_load_sum().unwrap();
    assert_eq!((sum.given_kg, sum.mass_kg), (484.0, 440.0));
    assert!((sum.gap() - 0.1).abs() < 1e-12);
}

#[test]
fn a_duplicated_key_is_refused_naming_the_key_and_its_line() {
    // serde's maps keep the last value of a repeated key: the first `k` would silently vanish.
    let src = QUARTER.replace(
        r#"parameters: {"k": 2.0e5},"#,
        "parameters: {\"k\": 2.0e5,\n  \"k\": 3.0e5},",
    );
    let e = file_error(&src);
    assert!(e.starts_with("q.ron: line 2, column"), "{e}");
    assert!(e.contains("duplicate key `k`"), "{e}");
    let src = QUARTER.replace(
        "units:",
        "static_loads: Given,\n axle_loads_kg: {\"wheel\": 440.0, \"wheel\": 1.0}, units:",
    );
    let e = file_error(&src);
    assert!(e.starts_with("q.ron: line 3, column"), "{e}");
    assert!(e.contains("duplicate key `wheel`"), "{e}");
}
