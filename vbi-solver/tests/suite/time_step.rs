//! The time step of a crossing: the default rule, the step check that verifies it, and the
//! refusal of speeds and steps that the step or the retained modes cannot resolve.

use std::path::PathBuf;

use vbi_solver::crossing::response::cross;
use vbi_solver::crossing::scenario::{STEP_CHECK_TOLERANCE, Scenario};

/// The B-double's description with every tyre stiffness set to `kt`, written into `dir`.
fn stiff_b_double(dir: &std::path::Path, kt: f64) -> PathBuf {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../vehicles/ron/b-double.ron"
    ))
    .unwrap();
    let mut out = String::new();
    for line in text.lines() {
        if line.trim_start().starts_with("\"k_t_") {
            let (name, _) = line.split_once(':').unwrap();
            out.push_str(&format!("{name}: {kt:e},\n"));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    let p = dir.join("stiff.ron");
    std::fs::write(&p, out).unwrap();
    p
}

/// Max DAF of `s` crossed at `dt`.
fn max_daf_at(s: &Scenario, dt: f64) -> f64 {
    let mut s = s.clone();
    s.dt_s = Some(dt);
    cross(&s.system().unwrap(), &s.options(false))
        .unwrap()
        .max_daf()
}

#[test]
fn stiff_tyres_default_step_is_halved_until_the_daf_is_converged() {
    // Stiff tyres put the axle hop at high frequency, nearly undamped (no tyre damping), so it
    // rings through the whole crossing. With 1e12 N/m tyres the old default step (20 per
    // period of the hop, 8.3 µs) gave a max DAF of 1.507 over 3 spans against 1.622
    // converged, without a word. 1e10 N/m (hop 10 times slower, the same steps a period)
    // shows the same and costs a hundredth; the step check halves the step until two steps
    // agree within the tolerance.
    let dir = tempfile::tempdir().unwrap();
    let s = Scenario {
        vehicle: stiff_b_double(dir.path(), 1e10).display().to_string(),
        spans: 3,
        ..Scenario::default()
    };
    let run = s.run(false).unwrap();
    let check = &run.step_check;
    assert!(check.passed(), "{check:?}");
    assert!(check.halvings > 0, "{check:?}");
    assert!(run.warnings.iter().all(|w| w.subject != "dt"));
    // Converged reference: two further halvings below the step that ran, which agree with
    // each other to a fifth of the tolerance (asserted), so the reference is good to that.
    let (r1, r2) = (
        max_daf_at(&s, check.dt_s / 2.0),
        max_daf_at(&s, check.dt_s / 4.0),
    );
    assert!((r1 - r2).abs() < STEP_CHECK_TOLERANCE / 5.0, "{r1} {r2}");
    let daf = run.crossing.max_daf();
    assert!(
        (daf - r2).abs() <= STEP_CHECK_TOLERANCE,
        "DAF {daf} at {} s against {r2} converged",
        check.dt_s
    );
}

#[test]
fn the_step_check_warns_on_a_coarse_user_step_and_keeps_it() {
    // The stiff B-double over 3 spans at the old default step (20 a period of the axle hop:
    // 83 µs for 1e10 N/m tyres), set by the user: the DAF moves by more than the tolerance
    // against twice that step.
    let dir = tempfile::tempdir().unwrap();
    let s = Scenario {
        vehicle: stiff_b_double(dir.path(), 1e10).display().to_string(),
        spans: 3,
        dt_s: Some(8.3e-5),
        ..Scenario::default()
    };
    let run = s.run(false).unwrap();
    let check = &run.step_check;
    assert_eq!(check.dt_s, 8.3e-5, "a user step is kept");
    assert_eq!(check.halvings, 0);
    assert!(!check.passed(), "{check:?}");
    let w = run
        .warnings
        .iter()
        .find(|w| w.subject == "dt")
        .expect("a dt warning");
    assert!(w.message.contains("not converged"), "{w}");
    // The change is the difference of the two runs' DAFs, recomputed here.
    let other = max_daf_at(&s, check.compared_dt_s);
    let this = max_daf_at(&s, check.dt_s);
    assert!(check.max_daf_change >= (this - other).abs() - 1e-12);
}

#[test]
fn the_default_step_at_500_kmh_is_within_the_documented_bound() {
    // The old 1 ms default was 4.7e-3 off at 500 km/h; the transit rule (28 mm per step on
    // 28 m spans) brings it to the 3e-4 of docs/validation.md. Reference: dt / 4 and dt / 8,
    // which agree to 1e-4 (asserted).
    let s = Scenario {
        spans: 3,
        speed_kmh: 500.0,
        ..Scenario::default()
    };
    let run = s.run(false).unwrap();
    assert!(run.step_check.passed(), "{:?}", run.step_check);
    let dt = run.crossing.dt;
    let (r1, r2) = (max_daf_at(&s, dt / 4.0), max_daf_at(&s, dt / 8.0));
    assert!((r1 - r2).abs() < 1e-4, "{r1} {r2}");
    let err = (run.crossing.max_daf() - r2).abs();
    assert!(err < 5e-4, "error {err} at dt {dt}");
}

#[test]
fn a_speed_beyond_the_retained_modes_is_refused_naming_the_speed() {
    // 1e6 km/h is beyond any vehicle: refused by the scenario's own bound.
    let e = Scenario {
        speed_kmh: 1e6,
        ..Scenario::default()
    }
    .run(false)
    .unwrap_err()
    .to_string();
    assert!(e.contains("`speed_kmh`"), "{e}");
    // With one mode retained, the limit is the half-wave of mode 1 (28 m) crossed in its
    // period (1/3.646 Hz): 102.1 m/s = 367.5 km/h (a tenth of the 3675 km/h of 10 modes,
    // since L f_m / m = m L f_1).
    let e = Scenario {
        speed_kmh: 500.0,
        modes: 1,
        ..Scenario::default()
    }
    .run(false)
    .unwrap_err()
    .to_string();
    assert!(e.contains("`speed_kmh` = 500:"), "{e}");
    assert!(e.contains("modes"), "{e}");
    assert!(e.contains("367.5 km/h"), "{e}");
    // Just below it runs.
    Scenario {
        speed_kmh: 360.0,
        modes: 1,
        spans: 1,
        ..Scenario::default()
    }
    .run(false)
    .unwrap();
}

#[test]
fn a_crawl_is_refused_naming_the_speed_and_the_steps_in_few_digits() {
    let e = Scenario {
        speed_kmh: 1e-6,
        ..Scenario::default()
    }
    .run(false)
    .unwrap_err()
    .to_string();
    assert!(e.contains("`speed_kmh` = 1e-06"), "{e}");
    assert!(e.contains("1.594e+12 steps"), "{e}");
    // Every number with at most four significant digits.
    assert!(!e.contains("0.0000"), "{e}");
    // A tiny step at a normal speed names the step.
    let e = Scenario {
        dt_s: Some(1e-9),
        ..Scenario::default()
    }
    .run(false)
    .unwrap_err()
    .to_string();
    assert!(e.contains("`dt` = 1e-09"), "{e}");
}

#[test]
fn a_user_step_that_jumps_a_span_is_refused_naming_dt() {
    // 5 ms at 600 km/h: 833 mm a step, more than 5 % of the 5.6 m resolved wavelength.
    let e = Scenario {
        speed_kmh: 600.0,
        dt_s: Some(5e-3),
        ..Scenario::default()
    }
    .run(false)
    .unwrap_err()
    .to_string();
    assert!(e.contains("`dt` = 0.005") && e.contains("per step"), "{e}");
}

/// A sweep that checks the step (`check_step`) makes the check `vbi run` makes: the
/// stiff-tyred B-double, whose default step fails it, has its step halved until two steps
/// agree, and its rows are then `vbi run`'s (the same step, the same DAFs, bit for bit, and the
/// change of the check); the paper's B-double keeps the default step. With a step of the
/// study's own the step is kept and a failure is flagged and counted. A sweep that does not
/// check leaves the column empty. Reproduces: the sweep wrote the stiff B-double's DAF at a
/// default step that the check of `vbi run` refuses (and halves), with no word.
#[test]
fn a_sweep_that_checks_the_step_halves_it_as_vbi_run_does() {
    use vbi_solver::study::Study;
    use vbi_solver::study::sweep::{SweepOptions, SweepTable, resolve_vehicle, sweep};
    let dir = tempfile::tempdir().unwrap();
    let stiff = stiff_b_double(dir.path(), 1e10).display().to_string();
    let st = Study {
        base: Scenario {
            spans: 3,
            ..Scenario::default()
        },
        vehicle: vec![stiff.clone(), "b-double".into()],
        check_step: true,
        ..Study::default()
    };
    let opts = |name: &str| SweepOptions {
        out: dir.path().join(name),
        threads: Some(2),
        ..SweepOptions::default()
    };
    let report = sweep(&st, &opts("s.csv"), &resolve_vehicle).unwrap();
    assert_eq!(report.step_failed_cases, 0);
    let t = SweepTable::read(&dir.path().join("s.csv")).unwrap();
    let col = |n: &str| t.col(n).unwrap();
    // The stiff B-double's default step, which the check halves.
    let mut default_dt = 0.0;
    for (vehicle, halved) in [(stiff.as_str(), true), ("b-double", false)] {
        let rows: Vec<&Vec<String>> = t
            .rows
            .iter()
            .filter(|r| r[col("vehicle")] == vehicle)
            .collect();
        assert_eq!(rows.len(), 3, "{vehicle}");
        let run = Scenario {
            vehicle: vehicle.into(),
            ..st.base.clone()
        }
        .run(false)
        .unwrap();
        let check = &run.step_check;
        assert_eq!(check.halvings > 0, halved, "{vehicle}: {check:?}");
        if halved {
            default_dt = check.dt_s * 2f64.powi(check.halvings as i32);
        }
        let num = |r: &Vec<String>, n: &str| r[col(n)].parse::<f64>().unwrap();
        for (r, s) in rows.iter().zip(&run.crossing.span_results) {
            assert_eq!(num(r, "dt_s"), check.dt_s, "{vehicle}");
            assert_eq!(num(r, "daf"), s.daf, "{vehicle} span {}", s.index);
            assert_eq!(num(r, "step_daf_change"), check.max_daf_change, "{vehicle}");
        }
    }
    // A step of the study's own, the stiff B-double's default one: kept, and that case
    // flagged.
    let own = Study {
        base: Scenario {
            dt_s: Some(default_dt),
            ..st.base.clone()
        },
        ..st.clone()
    };
    let r = sweep(&own, &opts("o.csv"), &resolve_vehicle).unwrap();
    assert_eq!(r.step_failed_cases, 1);
    let t = SweepTable::read(&dir.path().join("o.csv")).unwrap();
    assert!(
        t.rows
            .iter()
            .all(|r| r[col("dt_s")] == default_dt.to_string())
    );
    let stiff_change: f64 = (t.rows.iter())
        .find(|r| r[col("vehicle")] == stiff)
        .map(|r| r[col("step_daf_change")].parse().unwrap())
        .unwrap();
    assert!(stiff_change > STEP_CHECK_TOLERANCE, "{stiff_change}");
    // A step of its own whose double the integration refuses (the stiff tyres' quarter
    // period is 0.4156 ms): compared with half of it instead, as `vbi run` compares it.
    let near = Study {
        base: Scenario {
            dt_s: Some(4.0e-4),
            ..st.base.clone()
        },
        vehicle: vec![stiff.clone()],
        ..st.clone()
    };
    sweep(&near, &opts("n.csv"), &resolve_vehicle).unwrap();
    let t = SweepTable::read(&dir.path().join("n.csv")).unwrap();
    let run = near.cases().unwrap()[0].scenario.run(false).unwrap();
    assert_eq!(run.step_check.compared_dt_s, 2.0e-4, "{:?}", run.step_check);
    assert!(t.rows.iter().all(|r| {
        r[col("step_daf_change")].parse::<f64>().unwrap() == run.step_check.max_daf_change
    }));
    // Unchecked: the column is empty, and the file of a checked study is not resumed by it.
    let plain = Study {
        check_step: false,
        ..st.clone()
    };
    let r = sweep(&plain, &opts("p.csv"), &resolve_vehicle).unwrap();
    assert_eq!(r.step_failed_cases, 0);
    let t2 = SweepTable::read(&dir.path().join("p.csv")).unwrap();
    assert!(t2.rows.iter().all(|r| r[col("step_daf_change")].is_empty()));
    assert!(
        sweep(&plain, &opts("s.csv"), &resolve_vehicle).is_err(),
        "another study's file"
    );
}
