//! Tyre forces over a crossing: their extremes, and lift-off flagged.

use vbi_solver::bridge::profile::IsoClass;
use vbi_solver::crossing::scenario::Scenario;

#[test]
fn a_rigid_truck_on_class_h_at_120_kmh_lifts_off_and_is_warned_about() {
    let s = Scenario {
        vehicle: "rigid-2".into(),
        spans: 2,
        speed_kmh: 120.0,
        roughness: Some(IsoClass::H),
        ..Scenario::default()
    };
    let run = s.run(true).unwrap();
    let h = run.crossing.history.as_ref().unwrap();
    assert_eq!(run.crossing.tyres.len(), 2);
    for (t, col) in run.crossing.tyres.iter().zip(&h.tyre_force) {
        // The extremes are those of the recorded history, an independent path.
        let lo = col.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = col.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!((t.min_force_n, t.max_force_n), (lo, hi));
        assert_eq!(t.lift_off, lo < 0.0);
        assert_eq!(t.vehicle, "rigid-2");
    }
    let lifted: Vec<_> = run.crossing.lifted_tyres().collect();
    assert!(!lifted.is_empty(), "{:?}", run.crossing.tyres);
    for t in lifted {
        let w = run
            .warnings
            .iter()
            .find(|w| w.subject == format!("tyre `{}`", t.axle))
            .expect("a warning per lifted tyre");
        assert!(
            w.message.contains("lifts off") && w.message.contains("glued"),
            "{w}"
        );
    }
}

#[test]
fn at_walking_speed_on_a_smooth_road_tyre_forces_stay_the_static_loads() {
    // Rigid-2 (statically determinate on its two axles: its wheel forces do not depend on the
    // shape of the road) at 5 km/h, no hog, no roughness. The only departure from the static
    // loads is inertia: the tyres roll over the deck's own deflection (about 1 mm over 28 m,
    // curvature ~1e-5 /m, v^2 kappa ~ 2e-5 m/s^2) and over its slope kink at the supports
    // (about 1e-4: a vertical velocity jump v 1e-4 = 1.4e-4 m/s, a tyre force of
    // sqrt(k_t m_axle) 1.4e-4 ~ 7 N). 1e-3 of the static load (~50 N and more) bounds both.
    let s = Scenario {
        vehicle: "rigid-2".into(),
        spans: 1,
        speed_kmh: 5.0,
        hog_mm: Some(0.0),
        ..Scenario::default()
    };
    let run = s.run(false).unwrap();
    assert!(run.warnings.is_empty(), "{:?}", run.warnings);
    for t in &run.crossing.tyres {
        println!("{t:?}");
        assert!(!t.lift_off);
        let w = t.static_load_n;
        assert!((t.min_force_n - w).abs() <= 1e-3 * w, "{t:?}");
        assert!((t.max_force_n - w).abs() <= 1e-3 * w, "{t:?}");
    }
}
