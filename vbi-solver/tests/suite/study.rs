//! Studies: the superposition shortcut against direct crossings, and sweeps that resume after
//! interruption, do not depend on the thread count, and shard and merge back to the same file.

use std::path::{Path, PathBuf};

use kane_core::numeric::LinearVehicle;
use vbi_solver::bridge::profile::IsoClass;
use vbi_solver::crossing::scenario::Scenario;
use vbi_solver::study::Study;
use vbi_solver::study::batch::{Mode, direct, plan, run_group};
use vbi_solver::study::sweep::{Shard, SweepOptions, merge, summary_path, sweep};

fn vehicle(name: &str) -> LinearVehicle {
    vbi_solver::vehicle::linear(name, None).unwrap()
}

use vbi_solver::study::sweep::resolve_vehicle as resolve;

fn assert_same(
    batch: &[vbi_solver::crossing::response::SpanResult],
    direct: &[vbi_solver::crossing::response::SpanResult],
    what: &str,
) {
    assert_eq!(batch.len(), direct.len());
    for (b, d) in batch.iter().zip(direct) {
        for (x, y, q) in [
            (b.daf, d.daf, "daf"),
            (b.daf_deflection, d.daf_deflection, "daf_deflection"),
            (
                b.max_abs_acceleration,
                d.max_abs_acceleration,
                "acceleration",
            ),
            (
                b.max_static_moment_nm,
                d.max_static_moment_nm,
                "static moment",
            ),
        ] {
            assert!(
                (x - y).abs() <= 1e-9 * y.abs(),
                "{what} span {} {q}: superposed {x} vs direct {y}",
                b.index
            );
        }
    }
}

/// Superposition of the static-load, unit-hog and roughness crossings gives the DAFs of direct
/// runs: single span over hogs on smooth and rough roads, and a 3-span viaduct with hog L/400.
#[test]
fn superposition_equals_direct_runs() {
    let v = vehicle("sa5");
    for (rough, seeds) in [(None, vec![1u64]), (Some(IsoClass::B), vec![7u64, 8])] {
        let mut cases = Vec::new();
        for &seed in &seeds {
            for hog in [0.0, 35.0, 70.0] {
                cases.push(Scenario {
                    vehicle: "sa5".into(),
                    spans: 1,
                    speed_kmh: 110.0,
                    hog_mm: Some(hog),
                    roughness: rough,
                    seed,
                    ..Scenario::default()
                });
            }
        }
        assert_eq!(plan(&cases), Mode::Superpose);
        let b = run_group(&cases, &v, Mode::Superpose).unwrap();
        for (c, spans) in cases.iter().zip(&b.case_results) {
            let d = direct(c, &v).unwrap();
            assert_eq!(b.dt, d.dt);
            assert_same(
                spans,
                &d.span_results,
                &format!("{rough:?} seed {} hog {:?}", c.seed, c.hog_mm),
            );
        }
    }
    // Three spans, hog L/400 (as the default) and 0 and 40 mm.
    let cases: Vec<Scenario> = [None, Some(0.0), Some(40.0)]
        .into_iter()
        .map(|hog_mm| Scenario {
            vehicle: "sa5".into(),
            spans: 3,
            span_length_m: 20.0,
            speed_kmh: 120.0,
            hog_mm,
            ..Scenario::default()
        })
        .collect();
    let b = run_group(&cases, &v, Mode::Superpose).unwrap();
    for (c, spans) in cases.iter().zip(&b.case_results) {
        assert_same(
            spans,
            &direct(c, &v).unwrap().span_results,
            &format!("3 spans hog {:?}", c.hog_mm),
        );
    }
}

/// A batch runs the road its scenarios choose: with a step at every joint
/// (`roughness_joints: Independent`) the superposed roughness crossings equal direct runs of
/// that road, not of the continuous default.
#[test]
fn superposition_keeps_the_roughness_joints() {
    use vbi_solver::bridge::profile::RoughnessJoints;
    let v = vehicle("sa5");
    let mut cases = Vec::new();
    for seed in [3u64, 4] {
        for hog in [0.0, 30.0, 60.0] {
            cases.push(Scenario {
                vehicle: "sa5".into(),
                spans: 3,
                span_length_m: 16.0,
                speed_kmh: 100.0,
                hog_mm: Some(hog),
                roughness: Some(IsoClass::C),
                roughness_joints: RoughnessJoints::Independent,
                seed,
                ..Scenario::default()
            });
        }
    }
    assert_eq!(plan(&cases), Mode::Superpose);
    let b = run_group(&cases, &v, Mode::Superpose).unwrap();
    for (c, spans) in cases.iter().zip(&b.case_results) {
        let d = direct(c, &v).unwrap();
        assert_same(
            spans,
            &d.span_results,
            &format!("independent seed {} hog {:?}", c.seed, c.hog_mm),
        );
    }
    // And the two roads differ, so the comparison above could fail.
    let continuous = Scenario {
        roughness_joints: RoughnessJoints::Continuous,
        ..cases[0].clone()
    };
    let (a, c) = (
        direct(&cases[0], &v).unwrap().span_results[1].daf,
        direct(&continuous, &v).unwrap().span_results[1].daf,
    );
    assert!((a - c).abs() > 1e-6, "independent {a} vs continuous {c}");
}

/// The viaducts of 1..4 spans from one 4-span crossing with branches equal direct runs, on a
/// smooth and a Class B road.
#[test]
fn prefix_viaducts_equal_direct_runs() {
    let v = vehicle("sa5");
    for roughness in [None, Some(IsoClass::B)] {
        let s = Scenario {
            vehicle: "sa5".into(),
            span_length_m: 16.0,
            speed_kmh: 130.0,
            roughness,
            seed: 5,
            ..Scenario::default()
        };
        let g = vbi_solver::study::batch::prefix_viaducts(&s, &v, 4).unwrap();
        for n in 1..=4 {
            let d = direct(
                &Scenario {
                    spans: n,
                    ..s.clone()
                },
                &v,
            )
            .unwrap();
            assert_eq!(g.dt, d.dt);
            assert_same(
                &g.case_results[n - 1],
                &d.span_results,
                &format!("{roughness:?}, {n} spans"),
            );
        }
    }
}

fn tiny() -> Study {
    Study {
        name: "tiny".into(),
        base: Scenario {
            spans: 2,
            span_length_m: 16.0,
            ..Scenario::default()
        },
        vehicle: vec!["sa5".into()],
        roughness: vec![None, Some(IsoClass::B)],
        speed_kmh: vec![120.0, 140.0],
        hog_mm: vec![0.0, 20.0, 40.0],
        realizations: 2,
        seed: 3,
        ..Study::default()
    }
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vbi-study-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn opts(out: &Path, threads: usize) -> SweepOptions {
    SweepOptions {
        out: out.to_path_buf(),
        threads: Some(threads),
        ..SweepOptions::default()
    }
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

#[test]
fn sweeps_resume_are_deterministic_and_shard() {
    let st = tiny();
    let n = st.cases().unwrap().len();
    assert_eq!(n, 2 * 3 + 2 * 3 * 2);
    let d = dir("sweep");

    // Reference: one thread, one go.
    let a = d.join("a.csv");
    let r = sweep(&st, &opts(&a, 1), &resolve).unwrap();
    assert!(r.complete);
    assert_eq!(r.computed, n);
    let reference = read(&a);
    assert_eq!(
        reference.lines().count(),
        1 + n * 2,
        "one row per case and span"
    );
    assert!(summary_path(&a).exists(), "Monte Carlo summary");

    // Two threads: bit-identical file.
    let b = d.join("b.csv");
    sweep(&st, &opts(&b, 2), &resolve).unwrap();
    assert_eq!(read(&b), reference);

    // Interrupted after two groups, the file cut in the middle of a row, then resumed.
    let c = d.join("c.csv");
    let mut o = opts(&c, 2);
    o.max_groups = Some(2);
    let r = sweep(&st, &o, &resolve).unwrap();
    assert!(!r.complete);
    let text = read(&c);
    let cut = text.len() - 37;
    std::fs::write(&c, &text.as_bytes()[..cut]).unwrap();
    let r = sweep(&st, &opts(&c, 2), &resolve).unwrap();
    assert!(r.complete);
    assert!(r.resumed > 0 && r.resumed < n, "resumed {}", r.resumed);
    assert_eq!(r.resumed + r.computed, n);
    assert_eq!(read(&c), reference);
    // Running again computes nothing.
    let r = sweep(&st, &opts(&c, 2), &resolve).unwrap();
    assert_eq!((r.resumed, r.computed), (n, 0));
    assert_eq!(read(&c), reference);

    // Three shards merged give the same file, each case once.
    let mut parts = Vec::new();
    for k in 1..=3 {
        let p = d.join(format!("s{k}.csv"));
        let mut o = opts(&p, 1);
        o.shard = Some(Shard { k, n: 3 });
        sweep(&st, &o, &resolve).unwrap();
        parts.push(p);
    }
    let m = d.join("m.csv");
    assert_eq!(merge(&parts, &m).unwrap().cases, n);
    assert_eq!(read(&m), reference);
    assert_eq!(read(&summary_path(&m)), read(&summary_path(&a)));
    // Merging a file with itself is harmless; a file from another study is refused.
    assert_eq!(
        merge(&[m.clone(), a.clone()], &d.join("m2.csv"))
            .unwrap()
            .cases,
        n
    );
    let other = Study {
        speed_kmh: vec![130.0],
        ..tiny()
    };
    let x = d.join("x.csv");
    sweep(&other, &opts(&x, 1), &resolve).unwrap();
    assert!(merge(&[a.clone(), x], &d.join("m3.csv")).is_err());
    let _ = std::fs::remove_dir_all(&d);
}

/// A sweep over the number of spans goes through one long crossing per cell
/// (`prefix_viaducts`) and gives the numbers of direct runs, whatever the thread count.
#[test]
fn sweeps_over_the_number_of_spans() {
    let st = Study {
        base: Scenario {
            span_length_m: 16.0,
            ..Scenario::default()
        },
        vehicle: vec!["sa5".into()],
        spans: vec![1, 2, 3],
        speed_kmh: vec![125.0, 135.0],
        ..Study::default()
    };
    let d = dir("nspan");
    let (a, b) = (d.join("a.csv"), d.join("b.csv"));
    sweep(&st, &opts(&a, 1), &resolve).unwrap();
    sweep(&st, &opts(&b, 2), &resolve).unwrap();
    assert_eq!(read(&a), read(&b));
    let t = vbi_solver::study::sweep::SweepTable::read(&a).unwrap();
    let v = vehicle("sa5");
    let cases = st.cases().unwrap();
    let (cc, cs, cd) = (
        t.col("case").unwrap(),
        t.col("span").unwrap(),
        t.col("daf").unwrap(),
    );
    assert_eq!(t.rows.len(), 2 * (1 + 2 + 3));
    for c in &cases {
        let dr = direct(&c.scenario, &v).unwrap();
        for r in t.rows.iter().filter(|r| r[cc] == c.index.to_string()) {
            let k: usize = r[cs].parse().unwrap();
            let x: f64 = r[cd].parse().unwrap();
            let y = dr.span_results[k - 1].daf;
            assert!(
                (x - y).abs() <= 1e-9 * y,
                "case {} span {k}: {x} vs {y}",
                c.index
            );
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_file_from_another_tool_is_not_overwritten() {
    let d = dir("foreign");
    let p = d.join("f.csv");
    std::fs::write(&p, "a,b\n1,2\n").unwrap();
    assert!(sweep(&tiny(), &opts(&p, 1), &resolve).is_err());
    assert_eq!(read(&p), "a,b\n1,2\n");
    let _ = std::fs::remove_dir_all(&d);
}

/// With `keep_going`, a failing case is recorded (its reason in `error`, no results) and the
/// others run; the report counts it and the file is not complete. A resume retries it and
/// gives the file of a run in which nothing failed. Reproduces: one failing case aborted the
/// whole sweep.
#[test]
fn keep_going_records_failures_and_a_resume_retries_them() {
    use vbi_solver::study::sweep::SweepError;
    let st = Study {
        base: Scenario {
            spans: 1,
            span_length_m: 20.0,
            modes: 3,
            ..Scenario::default()
        },
        vehicle: vec!["quarter-car".into(), "poisoned".into()],
        speed_kmh: vec![60.0, 80.0],
        hog_mm: vec![0.0, 10.0],
        ..Study::default()
    };
    // `poisoned` is the quarter car with a mass that is not a number: its crossings fail.
    let sick = |name: &str, loads| {
        let (mut v, l) = resolve("quarter-car", loads)?;
        if name == "poisoned" {
            v.mass[(0, 0)] = f64::NAN;
        }
        Ok((v, l))
    };
    let healthy = |_: &str, loads| resolve("quarter-car", loads);
    let d = dir("keep-going");
    let p = d.join("k.csv");
    let e = sweep(&st, &opts(&p, 2), &sick).unwrap_err();
    assert!(matches!(e, SweepError::Case { .. }), "{e}");

    let mut o = opts(&p, 2);
    o.keep_going = true;
    let r = sweep(&st, &o, &sick).unwrap();
    assert_eq!((r.failed, r.complete), (4, false));
    let t = vbi_solver::study::sweep::SweepTable::read(&p).unwrap();
    let (ce, cd, cv) = (
        t.col("error").unwrap(),
        t.col("daf").unwrap(),
        t.col("vehicle").unwrap(),
    );
    assert_eq!(t.rows.len(), 8);
    for r in &t.rows {
        let failed = r[cv] == "poisoned";
        assert_eq!(!r[ce].is_empty(), failed, "{r:?}");
        assert_eq!(r[cd].is_empty(), failed, "{r:?}");
    }
    // The resume retries the failed cases only.
    let r = sweep(&st, &opts(&p, 2), &healthy).unwrap();
    assert_eq!((r.resumed, r.computed, r.failed), (4, 4, 0));
    assert!(r.complete);
    let fresh = d.join("fresh.csv");
    sweep(&st, &opts(&fresh, 1), &healthy).unwrap();
    assert_eq!(read(&p), read(&fresh));
    let _ = std::fs::remove_dir_all(&d);
}

/// A sweep over platoon sizes and gaps: each case's row records its platoon, its DAFs are
/// those of its scenario run alone (bit for bit), and a platoon of one is the vehicle alone.
#[test]
fn sweeps_over_platoons() {
    let st = Study {
        base: Scenario {
            vehicle: "sa5".into(),
            spans: 2,
            span_length_m: 20.0,
            ..Scenario::default()
        },
        platoon: vec![1, 2],
        gap_m: vec![4.0, 30.0],
        ..Study::default()
    };
    let d = dir("platoon");
    let a = d.join("a.csv");
    sweep(&st, &opts(&a, 2), &resolve).unwrap();
    let t = vbi_solver::study::sweep::SweepTable::read(&a).unwrap();
    let cases = st.cases().unwrap();
    assert_eq!(cases.len(), 4);
    let (cc, cs, cd, cp, cg) = (
        t.col("case").unwrap(),
        t.col("span").unwrap(),
        t.col("daf").unwrap(),
        t.col("platoon").unwrap(),
        t.col("gap_m").unwrap(),
    );
    let v = vehicle("sa5");
    let alone = direct(&st.base, &v).unwrap();
    for c in &cases {
        let p = c.scenario.platoon.unwrap();
        let dr = direct(&c.scenario, &v).unwrap();
        for r in t.rows.iter().filter(|r| r[cc] == c.index.to_string()) {
            assert_eq!(r[cp], p.vehicles.to_string());
            assert_eq!(r[cg], p.gap_m.to_string());
            let k: usize = r[cs].parse().unwrap();
            let x: f64 = r[cd].parse().unwrap();
            assert_eq!(x, dr.span_results[k - 1].daf, "case {} span {k}", c.index);
            if p.vehicles == 1 {
                assert_eq!(x, alone.span_results[k - 1].daf, "platoon of one, span {k}");
            }
        }
    }
    // Two vehicles 4 m apart load a 20 m span together: its static moment is larger.
    let two = direct(&cases[2].scenario, &v).unwrap();
    assert!(two.span_results[0].max_static_moment_nm > alone.span_results[0].max_static_moment_nm);
    let _ = std::fs::remove_dir_all(&d);
}
