//! Every macro-declared vehicle against the run-time derivation of its RON file.
//!
//! The independent source is the RON file read at run time and derived by
//! `kane_core::derive` (no macro involved). Both paths run the same engine, and the generated
//! straight-line code performs the tape's operations in the tape's order, so the results agree
//! to rounding; 1e-12 relative to the largest entry of each matrix leaves room only for the
//! compiler's constant folding, never for a wrong entry.

use kane_core::StaticLoads;
use kane_core::numeric::{LinearVehicle, VehicleModel};
use nalgebra::DMatrix;

const TOL: f64 = 1e-12;

fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, what: &str) {
    assert_eq!(a.shape(), b.shape(), "{what}: shape");
    let scale = b.amax().max(1.0);
    let err = (a - b).amax();
    assert!(
        err <= TOL * scale,
        "{what}: max |diff| {err:e} vs scale {scale:e}"
    );
}

fn same_vehicle(a: &LinearVehicle, b: &LinearVehicle, what: &str) {
    assert_eq!(a.dofs, b.dofs, "{what}: DOF names");
    close(&a.mass, &b.mass, &format!("{what}: M"));
    close(&a.damping, &b.damping, &format!("{what}: C"));
    close(&a.stiffness, &b.stiffness, &format!("{what}: K"));
    assert_eq!(a.contacts.len(), b.contacts.len(), "{what}: contacts");
    let load = b.total_static_load().abs().max(1.0);
    for (x, y) in a.contacts.iter().zip(&b.contacts) {
        assert_eq!(x.axle, y.axle, "{what}: contact order");
        assert_eq!(x.dof, y.dof, "{what}: contact DOF");
        assert!(
            (x.offset_m - y.offset_m).abs() <= TOL * 100.0,
            "{what}: offset"
        );
        assert!((x.tyre_stiffness - y.tyre_stiffness).abs() <= TOL * y.tyre_stiffness);
        assert!((x.tyre_damping - y.tyre_damping).abs() <= TOL * y.tyre_damping.max(1.0));
        assert!(
            (x.static_load_n - y.static_load_n).abs() <= TOL * load,
            "{what}: static load on {}: {} vs {}",
            x.axle,
            x.static_load_n,
            y.static_load_n
        );
        for (p, q) in x.coupling.iter().zip(&y.coupling) {
            assert!((p - q).abs() <= TOL * 10.0, "{what}: coupling");
        }
    }
}

fn check<V: VehicleModel>(registry_name: &str)
where
    V::Params: Default,
{
    let ron = vehicles::by_name(registry_name).expect("registered");
    let d = kane_core::derive(&ron).expect("RON derives");
    // Same description (the macro's `model()` is what the RON file says).
    assert_eq!(V::model(), ron, "{registry_name}: description");
    assert_eq!(V::DOF, d.dofs.len());
    assert_eq!(
        V::dof_names(),
        d.dofs.iter().map(String::as_str).collect::<Vec<_>>()
    );
    let p = V::Params::default();
    assert_eq!(
        V::parameter_values(&p),
        d.defaults(),
        "{registry_name}: parameter order"
    );
    let mut choices = vec![StaticLoads::Equilibrium];
    if d.has_given_loads() {
        choices.push(StaticLoads::Given);
    }
    for loads in choices {
        let a = V::linear_with(&p, loads).expect("macro vehicle");
        let b = d
            .linear_vehicle_with(&d.defaults(), loads)
            .expect("RON vehicle");
        same_vehicle(&a, &b, &format!("{registry_name} ({loads:?})"));
    }
}

#[test]
fn b_double() {
    check::<vehicles::BDouble>("b-double");
    // The fixed-size matrices are the same numbers as the LinearVehicle's.
    let p = vehicles::BDoubleParams::default();
    let v = vehicles::BDouble::default_linear();
    let m = vehicles::BDouble::mass(&p);
    assert_eq!(DMatrix::from_iterator(13, 13, m.iter().copied()), v.mass);
    let (kw, _) = v.input_matrices();
    let kw_fixed = vehicles::BDouble::input_stiffness(&p);
    // v's columns are sorted front to rear; the B-double's axles are declared front to rear.
    close(
        &DMatrix::from_iterator(13, 9, kw_fixed.iter().copied()),
        &kw,
        "K_w",
    );
}

#[test]
fn sa6() {
    check::<vehicles::Sa6>("sa6");
}

#[test]
fn sa5() {
    check::<vehicles::Sa5>("sa5");
}

#[test]
fn changed_parameters_follow_without_recompiling() {
    // Doubling a parameter in the struct must match the RON path with the same change.
    let ron = vehicles::by_name("b-double").unwrap();
    let d = kane_core::derive(&ron).unwrap();
    let mut p = vehicles::BDoubleParams::default();
    p.k_s_trailer *= 2.0;
    p.tractor_mass += 100.0;
    let mut values = d.defaults();
    for (v, par) in values.iter_mut().zip(&d.parameters) {
        if par.name == "k_s_trailer" {
            *v *= 2.0;
        }
        if par.name == "tractor.mass" {
            *v += 100.0;
        }
    }
    let a = vehicles::BDouble::linear(&p).unwrap();
    let b = d.linear_vehicle_with(&values, StaticLoads::Given).unwrap();
    same_vehicle(&a, &b, "b-double with changed parameters");
}

#[test]
fn verification_vehicles() {
    check::<vehicles::SprungMass>("sprung-mass");
    check::<vehicles::QuarterCar>("quarter-car");
}

#[test]
fn trucks() {
    check::<vehicles::Rigid2>("rigid-2");
    check::<vehicles::Rigid3>("rigid-3");
    check::<vehicles::ADouble>("a-double");
    check::<vehicles::BTriple>("b-triple");
}

#[test]
fn every_registered_vehicle_has_a_macro_twin() {
    // Keeps the list above complete when a vehicle is registered.
    let covered = [
        "b-double",
        "sa6",
        "sa5",
        "sprung-mass",
        "quarter-car",
        "rigid-2",
        "rigid-3",
        "a-double",
        "b-triple",
    ];
    assert_eq!(vehicles::names(), covered);
}

#[test]
fn btrain_3_is_the_b_triple() {
    let mut b = vehicles::btrain(3);
    let t = vehicles::BTriple::model();
    assert_eq!(b.units, t.units);
    assert_eq!(b.hitches, t.hitches);
    assert_eq!(b.axles, t.axles);
    assert_eq!(b.parameters, t.parameters);
    b.name = t.name.clone();
    b.description = t.description.clone();
    assert_eq!(b, t);
}

#[test]
fn btrain_2_has_the_b_double_matrices() {
    // The same numbers under other axle names: the RON B-double is the independent source.
    let a = vehicles::btrain(2).linear().unwrap();
    let ron = vehicles::by_name("b-double").unwrap();
    let b = kane_core::derive(&ron)
        .unwrap()
        .linear_vehicle_with(
            &kane_core::derive(&ron).unwrap().defaults(),
            StaticLoads::Equilibrium,
        )
        .unwrap();
    close(&a.mass, &b.mass, "M");
    close(&a.damping, &b.damping, "C");
    close(&a.stiffness, &b.stiffness, "K");
    assert_eq!(vehicles::by_name("b-train-5").unwrap().axles.len(), 3 + 15);
    assert_eq!(vehicles::btrain(5).linear().unwrap().dofs.len(), 5 + 4 * 5);
}

#[test]
fn params_read_from_a_file_change_the_numbers() {
    // A parameter file need list only what it changes; the rest keep the declared values.
    let p: vehicles::BDoubleParams =
        serde_json::from_str(r#"{ "k_s_trailer": 2000000.0, "tractor_mass": 6650.0 }"#).unwrap();
    let mut expected = vehicles::BDoubleParams::default();
    assert!(expected.set("k_s_trailer", 2.0e6));
    assert!(expected.set("tractor.mass", 6650.0));
    assert_eq!(p, expected);
    assert_eq!(vehicles::BDouble::mass(&p)[(0, 0)], 6650.0 + 18397.0 + 27375.0);
    // Unknown fields are refused rather than ignored.
    assert!(serde_json::from_str::<vehicles::BDoubleParams>(r#"{ "k_s_trailr": 1.0 }"#).is_err());
    // Written and read back unchanged.
    let text = serde_json::to_string(&p).unwrap();
    assert_eq!(serde_json::from_str::<vehicles::BDoubleParams>(&text).unwrap(), p);
}
