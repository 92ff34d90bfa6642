//! Studies: the superposition shortcut against direct crossings, and sweeps that resume after
//! interruption, do not depend on the thread count, and shard and merge back to the same file.

use std::path::{Path, PathBuf};

use kane_core::numeric::LinearVehicle;
use vbi_solver::bridge::profile::IsoClass;
use vbi_solver::crossing::scenario::{BridgeModel, Scenario};
use vbi_solver::study::Study;
use vbi_solver::study::batch::{Mode, direct, plan, run_group};
use vbi_solver::study::sweep::SweepTable;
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

/// A summary never outlives the rows it condenses: a sweep or a merge that rewrites a file as
/// a study of one realization (which has no summary) removes the summary of the study of two
/// that the file held before, and an interrupted sweep leaves none beside its partial file.
/// (A defect found by trying it: the old summary stayed, contradicting the new rows.)
#[test]
fn a_rewritten_sweep_file_keeps_no_stale_summary() {
    let d = dir("stale-summary");
    let two = tiny();
    let one = Study {
        realizations: 1,
        ..tiny()
    };
    let a = d.join("a.csv");
    sweep(&two, &opts(&a, 2), &resolve).unwrap();
    assert!(summary_path(&a).exists());
    let mut o = opts(&a, 2);
    o.discard_stale = true;
    sweep(&one, &o, &resolve).unwrap();
    assert!(!summary_path(&a).exists(), "the old summary was left");

    // The same through a merge of the one-realization shards over the two-realization file.
    sweep(&two, &o, &resolve).unwrap();
    assert!(summary_path(&a).exists());
    let p = d.join("p.csv");
    sweep(&one, &opts(&p, 1), &resolve).unwrap();
    merge(std::slice::from_ref(&p), &a).unwrap();
    assert_eq!(read(&a), read(&p));
    assert!(!summary_path(&a).exists(), "the merge left the old summary");

    // Interrupted: the partial file has no summary beside it.
    sweep(&two, &o, &resolve).unwrap();
    assert!(summary_path(&a).exists());
    let mut cut = opts(&a, 2);
    (cut.discard_stale, cut.max_groups) = (true, Some(1));
    let r = sweep(&one, &cut, &resolve).unwrap();
    assert!(!r.complete);
    assert!(
        !summary_path(&a).exists(),
        "a partial file kept the old summary"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// A merge takes the output's lock as a sweep does: while a sweep holds the file (here the
/// lock itself, as `Journal` takes it), the merge is refused and the file left as it is, where
/// it used to replace the file under the running sweep, whose later rows then went to the
/// unlinked old file. (A defect found by trying it.)
#[test]
fn a_merge_does_not_write_over_a_file_a_sweep_holds() {
    let d = dir("merge-lock");
    let st = Study {
        realizations: 1,
        ..tiny()
    };
    let (p, out) = (d.join("p.csv"), d.join("out.csv"));
    sweep(&st, &opts(&p, 1), &resolve).unwrap();
    std::fs::write(&out, "being written\n").unwrap();
    let held = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(&out)
        .unwrap();
    held.try_lock().unwrap();
    let e = merge(std::slice::from_ref(&p), &out).unwrap_err();
    assert!(
        e.to_string().contains("being written by another sweep"),
        "{e}"
    );
    assert_eq!(read(&out), "being written\n");
    drop(held);
    merge(std::slice::from_ref(&p), &out).unwrap();
    assert_eq!(read(&out), read(&p));
    let _ = std::fs::remove_dir_all(&d);
}

/// Rows the grid now computes another way are refused as rows of other cases are (they are
/// not bit for bit what a fresh run writes), but the message says so instead of naming edited
/// inputs that were not edited: a spans axis grown from 1, 2 to 1, 2, 3 branches off a longer
/// viaduct, a hog axis grown from two hogs to three superposes. (A defect found by trying it:
/// the refusal blamed other parameters, another vehicle, another shard or an older solver.)
#[test]
fn rows_computed_another_way_are_refused_by_that_name() {
    let d = dir("regrouped");
    let base = Study {
        base: Scenario {
            span_length_m: 16.0,
            ..Scenario::default()
        },
        vehicle: vec!["sa5".into()],
        speed_kmh: vec![125.0],
        ..Study::default()
    };
    let refusal = |first: &Study, then: &Study, name: &str| {
        let p = d.join(name);
        sweep(first, &opts(&p, 1), &resolve).unwrap();
        let text = read(&p);
        let e = sweep(then, &opts(&p, 1), &resolve).expect_err("refused");
        assert_eq!(read(&p), text, "the file is kept");
        e.to_string()
    };
    let spans = |v: Vec<usize>| Study {
        spans: v,
        ..base.clone()
    };
    let e = refusal(&spans(vec![1, 2]), &spans(vec![1, 2, 3]), "spans.csv");
    assert!(
        e.contains("3 rows") && e.contains("computed another way"),
        "{e}"
    );
    let hogs = |v: Vec<f64>| Study {
        spans: vec![1],
        hog_mm: v,
        ..base.clone()
    };
    let e = refusal(
        &hogs(vec![0.0, 35.0]),
        &hogs(vec![0.0, 35.0, 70.0]),
        "hogs.csv",
    );
    assert!(
        e.contains("2 rows") && e.contains("computed another way"),
        "{e}"
    );
    let other = Study {
        speed_kmh: vec![80.0],
        ..base.clone()
    };
    let e = refusal(&base, &other, "speed.csv");
    assert!(
        e.contains("other parameters") && !e.contains("another way"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// Given the study, a merge checks every row as a resumed sweep does: the shards of a study
/// merge to the single run's file, and a row edited by hand under its case's identity (the
/// speed changed) is refused with its line and column, as is a file of another study. (A
/// defect found by trying it: the merge took such a row, which a resume would not trust.)
#[test]
fn a_merge_given_the_study_refuses_an_edited_row() {
    use vbi_solver::study::sweep::merge_checked;
    let d = dir("merge-checked");
    let st = Study {
        realizations: 1,
        ..tiny()
    };
    let whole = d.join("whole.csv");
    sweep(&st, &opts(&whole, 1), &resolve).unwrap();
    let mut parts = Vec::new();
    for k in 1..=2 {
        let p = d.join(format!("p{k}.csv"));
        let mut o = opts(&p, 1);
        o.shard = Some(Shard { k, n: 2 });
        sweep(&st, &o, &resolve).unwrap();
        parts.push(p);
    }
    let given = Some((
        &st,
        &resolve as &vbi_solver::study::sweep::VehicleResolver<'_>,
    ));
    let out = d.join("out.csv");
    merge_checked(&parts, &out, false, given).unwrap();
    assert_eq!(read(&out), read(&whole));

    // The speed of the first row of part 1 edited (120 -> 125).
    let text = read(&parts[0]);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let col = lines[0].split(',').position(|c| c == "speed_kmh").unwrap();
    let mut f: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(f[col], "120");
    f[col] = "125";
    lines[1] = f.join(",");
    std::fs::write(&parts[0], lines.join("\n") + "\n").unwrap();
    let e = merge_checked(&parts, &d.join("bad.csv"), false, given)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 2") && e.contains("column `speed_kmh` is not what the study says"),
        "{e}"
    );
    assert!(!d.join("bad.csv").exists());

    // Files of another study, given this one.
    let other = Study {
        speed_kmh: vec![130.0],
        ..st.clone()
    };
    let x = d.join("x.csv");
    sweep(&other, &opts(&x, 1), &resolve).unwrap();
    let e = merge_checked(&[x], &d.join("bad.csv"), false, given)
        .unwrap_err()
        .to_string();
    assert!(e.contains("not to the study given"), "{e}");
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

/// The rows of case `index` of sweep table `t`: `(span, daf, moment, deflection DAF)` parsed.
fn case_rows(t: &vbi_solver::study::sweep::SweepTable, index: usize) -> Vec<Vec<String>> {
    let cc = t.col("case").unwrap();
    t.rows
        .iter()
        .filter(|r| r[cc] == index.to_string())
        .cloned()
        .collect()
}

/// Every result column of a case's rows equals its scenario run alone as `vbi run` runs it
/// (`Scenario::run`, at the study's fixed step so that no halving makes the two differ): the
/// sweep file's numbers print in round-trip form, so equality is bit for bit, except for the
/// cases `superposed` says a group's superposition computed, which agrees with direct runs to
/// about 1e-12 (`superposition_equals_direct_runs`; 1e-9 relative here).
fn assert_rows_are_runs(
    t: &vbi_solver::study::sweep::SweepTable,
    cases: &[vbi_solver::study::Case],
    superposed: impl Fn(&vbi_solver::study::Case) -> bool,
) {
    let col = |n: &str| t.col(n).unwrap();
    for c in cases {
        let tol = if superposed(c) { 1e-9 } else { 0.0 };
        let same = |a: f64, b: f64| (a - b).abs() <= tol * b.abs();
        let run = c.scenario.run(false).unwrap();
        let rows = case_rows(t, c.index);
        assert_eq!(
            rows.len(),
            run.crossing.span_results.len(),
            "case {}",
            c.index
        );
        for (r, s) in rows.iter().zip(&run.crossing.span_results) {
            let num = |n: &str| r[col(n)].parse::<f64>().unwrap();
            let what = format!("case {} span {}", c.index, s.index);
            assert_eq!(r[col("span")], s.index.to_string(), "{what}");
            assert!(
                same(num("daf"), s.daf),
                "{what} daf: {} vs {}",
                num("daf"),
                s.daf
            );
            assert!(
                same(num("daf_deflection"), s.daf_deflection),
                "{what} daf_deflection: {} vs {}",
                num("daf_deflection"),
                s.daf_deflection
            );
            assert!(
                same(num("max_total_moment_nm"), s.max_total_moment_nm),
                "{what} max_total_moment_nm: {} vs {}",
                num("max_total_moment_nm"),
                s.max_total_moment_nm
            );
            assert!(
                same(num("max_static_moment_nm"), s.max_static_moment_nm),
                "{what} max_static_moment_nm: {} vs {}",
                num("max_static_moment_nm"),
                s.max_static_moment_nm
            );
            let a = num("max_abs_acceleration_ms2");
            assert!(
                same(a, s.max_abs_acceleration),
                "{what} acceleration: {a} vs {}",
                s.max_abs_acceleration
            );
        }
    }
}

/// A sweep over the bridge model: each case's rows name its model and equal its scenario run
/// alone, and the two models give different numbers (a continuous girder's span is stiffer).
#[test]
fn sweeps_over_the_bridge_model() {
    let st = Study {
        base: Scenario {
            vehicle: "sa5".into(),
            spans: 2,
            span_length_m: 16.0,
            modes: 4,
            dt_s: Some(1.0e-3),
            ..Scenario::default()
        },
        bridge: vec![BridgeModel::Simple, BridgeModel::Continuous],
        speed_kmh: vec![80.0, 100.0],
        ..Study::default()
    };
    let d = dir("bridge-axis");
    let a = d.join("a.csv");
    sweep(&st, &opts(&a, 2), &resolve).unwrap();
    let t = SweepTable::read(&a).unwrap();
    let cases = st.cases().unwrap();
    assert_eq!(cases.len(), 4);
    let cb = t.col("bridge").unwrap();
    for (c, model) in cases
        .iter()
        .zip(["Simple", "Simple", "Continuous", "Continuous"])
    {
        assert!(
            case_rows(&t, c.index).iter().all(|r| r[cb] == model),
            "case {}",
            c.index
        );
    }
    assert_rows_are_runs(&t, &cases, |_| false);
    let daf = t.f64s("daf");
    assert_ne!(daf[0], daf[4], "simple and continuous spans differ");
    let _ = std::fs::remove_dir_all(&d);
}

/// A sweep over the deck's torsion and the lane: the 3-D SA5 off the centre line of twisting
/// spans with girders, over hogs too. Every case equals its scenario run alone, bit for bit,
/// twist and edge girders included (cases with torsional results run directly, whatever
/// their group), and the rows carry the deck's inputs.
#[test]
fn sweeps_over_the_lane_and_the_torsion() {
    use vbi_solver::bridge::deck::DeckGirders;
    let st = Study {
        base: Scenario {
            vehicle: "sa5-3d".into(),
            spans: 2,
            span_length_m: 16.0,
            modes: 4,
            dt_s: Some(1.0e-3),
            deck_girders: Some(DeckGirders {
                count: 4,
                spacing_m: 2.5,
            }),
            ..Scenario::default()
        },
        torsional_rigidity_nm2: vec![2.0e9, 2.0e10],
        polar_inertia_kg_m: vec![1.5e5],
        lane_offset_m: vec![0.0, 1.75],
        hog_mm: vec![0.0, 10.0, 20.0, 30.0],
        ..Study::default()
    };
    let d = dir("deck-axes");
    let a = d.join("a.csv");
    sweep(&st, &opts(&a, 2), &resolve).unwrap();
    let t = SweepTable::read(&a).unwrap();
    let cases = st.cases().unwrap();
    assert_eq!(cases.len(), 2 * 2 * 4);
    let col = |n: &str| t.col(n).unwrap();
    for c in &cases {
        let run = c.scenario.run(false).unwrap();
        for r in case_rows(&t, c.index) {
            let s = &c.scenario;
            assert_eq!(r[col("lane_offset_m")], s.lane_offset_m.to_string());
            assert_eq!(
                r[col("torsional_rigidity_nm2")],
                s.torsional_rigidity_nm2.unwrap().to_string()
            );
            assert_eq!(
                r[col("polar_inertia_kg_m")],
                s.polar_inertia_kg_m.unwrap().to_string()
            );
            let k: usize = r[col("span")].parse().unwrap();
            let tr = &run.crossing.torsion[k - 1];
            let num = |n: &str| r[col(n)].parse::<f64>().unwrap();
            let what = format!("case {} span {k}", c.index);
            assert_eq!(
                num("max_abs_twist_rad"),
                tr.max_abs_twist_rad.unwrap(),
                "{what}"
            );
            assert_eq!(
                num("max_static_abs_twist_rad"),
                tr.max_static_abs_twist_rad.unwrap(),
                "{what}"
            );
            let (l, rt) = (
                tr.left_edge.as_ref().unwrap(),
                tr.right_edge.as_ref().unwrap(),
            );
            assert_eq!(
                num("max_left_edge_moment_nm"),
                l.max_total_moment_nm,
                "{what}"
            );
            assert_eq!(num("left_edge_daf"), l.daf, "{what}");
            assert_eq!(
                num("max_right_edge_moment_nm"),
                rt.max_total_moment_nm,
                "{what}"
            );
            assert_eq!(num("right_edge_daf"), rt.daf, "{what}");
        }
    }
    assert_rows_are_runs(&t, &cases, |_| false);
    // The lane moves the moments of a twisting deck: case 0 (centred, soft) against case 4
    // (1.75 m off, soft), same hog.
    let m = t.f64s("max_total_moment_nm");
    assert_ne!(m[0], m[2 * 4]);
    // A resume finds every case done.
    let r = sweep(&st, &opts(&a, 1), &resolve).unwrap();
    assert_eq!((r.resumed, r.computed), (cases.len(), 0));
    let _ = std::fs::remove_dir_all(&d);
}

/// Wheel tracks with roughness of their own are superposed on their own roads: each
/// realization's component crossing rides the case's two tracks, so every case agrees with its
/// scenario run alone to 1e-9 (a 3-D vehicle rolls on independent tracks even over a deck that
/// does not twist). Before the components took the tracks' roads, they rode one road under
/// both, and the independent tracks' superposed DAF was 1.4655 against 1.2268 run alone.
#[test]
fn wheel_tracks_of_their_own_superpose_on_their_own_roads() {
    use vbi_solver::bridge::profile::RoughnessTracks;
    let study = |tracks: RoughnessTracks| Study {
        base: Scenario {
            vehicle: "sa5-3d".into(),
            spans: 1,
            span_length_m: 16.0,
            modes: 4,
            dt_s: Some(1.0e-3),
            roughness: Some(IsoClass::B),
            roughness_tracks: tracks,
            ..Scenario::default()
        },
        hog_mm: vec![0.0, 10.0, 20.0, 30.0],
        realizations: 2,
        ..Study::default()
    };
    let d = dir("tracks");
    for tracks in [RoughnessTracks::Independent, RoughnessTracks::Same] {
        let st = study(tracks);
        let a = d.join(format!("{tracks:?}.csv"));
        let report = sweep(&st, &opts(&a, 2), &resolve).unwrap();
        let t = SweepTable::read(&a).unwrap();
        let cases = st.cases().unwrap();
        assert_eq!(cases.len(), 8);
        // Superposed: the static loads, the unit hog and one crossing per realization.
        assert_eq!(report.crossings, 4, "{tracks:?}");
        assert_rows_are_runs(&t, &cases, |_| true);
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Bad values of the new axes are refused naming the axis (the field of the case's scenario,
/// or the study's field for an axis that needs its partner).
#[test]
fn bad_deck_axes_are_refused_by_name() {
    let base = Study {
        base: Scenario {
            spans: 1,
            ..Scenario::default()
        },
        ..Study::default()
    };
    let chain = |e: &dyn std::error::Error| {
        let mut s = e.to_string();
        let mut cur = e.source();
        while let Some(c) = cur {
            s += &format!(": {c}");
            cur = c.source();
        }
        s
    };
    let err = |st: Study| chain(&st.cases().unwrap_err());
    let e = err(Study {
        lane_offset_m: vec![0.0, 60.0],
        ..base.clone()
    });
    assert!(
        e.contains("study case 1") && e.contains("`lane_offset_m`"),
        "{e}"
    );
    let e = err(Study {
        torsional_rigidity_nm2: vec![1.0e10],
        ..base.clone()
    });
    assert!(
        e.starts_with("study field `polar_inertia_kg_m`")
            && e.contains("`torsional_rigidity_nm2` axis"),
        "{e}"
    );
    let e = err(Study {
        torsional_rigidity_nm2: vec![1.0e10],
        polar_inertia_kg_m: vec![-1.0],
        ..base.clone()
    });
    assert!(e.contains("`polar_inertia_kg_m`"), "{e}");
    let e = err(Study {
        bridge: vec![BridgeModel::Simple, BridgeModel::Simple],
        ..base.clone()
    });
    assert_eq!(
        e,
        "study field `bridge`: the value Simple appears more than once"
    );
    let e = err(Study {
        lane_offset_m: vec![1.0, 1.0],
        ..base.clone()
    });
    assert!(e.starts_with("study field `lane_offset_m`"), "{e}");
    // The load sharing is one vehicle's.
    let e = err(Study {
        platoon: vec![1, 2],
        gap_m: vec![10.0],
        load_sharing: true,
        ..base.clone()
    });
    assert!(e.starts_with("study field `load_sharing`"), "{e}");
    // Torsion is for simple spans: a continuous girder's case names the field.
    let e = err(Study {
        bridge: vec![BridgeModel::Simple, BridgeModel::Continuous],
        torsional_rigidity_nm2: vec![1.0e10],
        polar_inertia_kg_m: vec![1.0e5],
        ..base
    });
    assert!(
        e.contains("study case 1") && e.contains("`torsional_rigidity_nm2`"),
        "{e}"
    );
}

/// With `load_sharing`, every case's rows carry the load sharing of its vehicle's groups,
/// equal to the crossing `vbi run --load-sharing` observes (`Scenario::run_observed` with a
/// `LoadSharing` of the same groups), bit for bit; a vehicle without groups leaves them empty.
/// A file written without the measure is not resumed by a study that asks for it.
#[test]
fn sweeps_measure_the_load_sharing() {
    use vbi_solver::crossing::load_sharing::{LoadSharing, axle_sets};
    let st = Study {
        base: Scenario {
            spans: 1,
            span_length_m: 16.0,
            modes: 4,
            dt_s: Some(1.0e-3),
            roughness: Some(IsoClass::B),
            ..Scenario::default()
        },
        vehicle: vec![
            "rigid-3-walking-beam".into(),
            "rigid-3".into(),
            "quarter-car".into(),
        ],
        speed_kmh: vec![60.0, 90.0],
        load_sharing: true,
        ..Study::default()
    };
    let d = dir("sharing");
    let a = d.join("a.csv");
    sweep(&st, &opts(&a, 2), &resolve).unwrap();
    let t = SweepTable::read(&a).unwrap();
    let (cm, cp, cd) = (
        t.col("lsc_max").unwrap(),
        t.col("peak_dlsc_max").unwrap(),
        t.col("load_sharing").unwrap(),
    );
    for c in st.cases().unwrap() {
        let desc = vbi_solver::vehicle::description(&c.scenario.vehicle).unwrap();
        let mut obs = LoadSharing::new(axle_sets(&desc));
        let run = c.scenario.run_observed(&mut obs).unwrap();
        let groups = obs.result();
        let rows = case_rows(&t, c.index);
        assert_eq!(rows.len(), 1);
        let r = &rows[0];
        assert_eq!(
            r[t.col("daf").unwrap()].parse::<f64>().unwrap(),
            run.crossing.span_results[0].daf
        );
        if groups.is_empty() {
            assert_eq!(
                (&*r[cm], &*r[cp], &*r[cd]),
                ("", "", ""),
                "{}",
                c.scenario.vehicle
            );
            continue;
        }
        let lsc = groups
            .iter()
            .map(|g| g.max_lsc())
            .fold(f64::NEG_INFINITY, f64::max);
        let dlsc = groups
            .iter()
            .map(|g| g.max_peak_dlsc())
            .fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(r[cm].parse::<f64>().unwrap(), lsc, "{}", c.scenario.vehicle);
        assert_eq!(
            r[cp].parse::<f64>().unwrap(),
            dlsc,
            "{}",
            c.scenario.vehicle
        );
        let detail: Vec<String> = groups
            .iter()
            .map(|g| format!("{} {} {}", g.name, g.max_lsc(), g.max_peak_dlsc()))
            .collect();
        assert_eq!(r[cd], detail.join(";"));
        // The instantaneous share of one axle exceeds its mean share on a rough road.
        assert!(dlsc > lsc, "{}: {lsc} {dlsc}", c.scenario.vehicle);
    }
    // The same study without the measure: its cases are other cases, and the file is refused.
    let without = Study {
        load_sharing: false,
        ..st
    };
    let e = sweep(&without, &opts(&a, 1), &resolve).unwrap_err();
    assert!(
        matches!(e, vbi_solver::study::sweep::SweepError::Stale { .. }),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// The journal's strictness holds over the new axes: a file of another lane grid is refused
/// (its rows are of cases this study does not define) unless told to drop them, and then only
/// the missing lane runs; shards over the bridge and lane axes merge to the single sweep's
/// file byte for byte.
#[test]
fn deck_axes_resume_refuse_and_shard() {
    let base = Study {
        base: Scenario {
            vehicle: "sa5-3d".into(),
            spans: 1,
            span_length_m: 16.0,
            modes: 4,
            dt_s: Some(1.0e-3),
            torsional_rigidity_nm2: Some(2.0e9),
            polar_inertia_kg_m: Some(1.5e5),
            ..Scenario::default()
        },
        lane_offset_m: vec![0.0, 1.0],
        speed_kmh: vec![80.0, 100.0],
        ..Study::default()
    };
    let d = dir("deck-journal");
    let a = d.join("a.csv");
    sweep(&base, &opts(&a, 2), &resolve).unwrap();
    let other = Study {
        lane_offset_m: vec![0.0, 2.0],
        ..base.clone()
    };
    let e = sweep(&other, &opts(&a, 1), &resolve).unwrap_err();
    assert!(
        matches!(
            e,
            vbi_solver::study::sweep::SweepError::Stale { rows: 2, .. }
        ),
        "{e}"
    );
    let r = sweep(
        &other,
        &SweepOptions {
            discard_stale: true,
            ..opts(&a, 1)
        },
        &resolve,
    )
    .unwrap();
    assert_eq!((r.resumed, r.computed, r.discarded_rows), (2, 2, 2));
    // Shards of the other grid, merged, are its single sweep.
    let single = read(&a);
    let parts: Vec<PathBuf> = (1..=2)
        .map(|k| {
            let p = d.join(format!("part{k}.csv"));
            sweep(
                &other,
                &SweepOptions {
                    shard: Some(Shard { k, n: 2 }),
                    ..opts(&p, 1)
                },
                &resolve,
            )
            .unwrap();
            p
        })
        .collect();
    let m = d.join("merged.csv");
    merge(&parts, &m).unwrap();
    assert_eq!(read(&m), single);
    let _ = std::fs::remove_dir_all(&d);
}

/// The same with separating tyres that leave the road and land: a rigid truck on a Class H
/// road at 100 km/h, whose tyre leaves or lands in the step after the 1-span viaduct branches
/// off. The branch must carry each tyre's contact indicator (it took the tyre forces, which
/// put the event at the step's start: DAF 19.23296 against the direct run's 19.23175).
#[test]
fn prefix_viaducts_with_tyres_in_the_air_equal_direct_runs() {
    let v = vehicle("rigid-2");
    let s = Scenario {
        vehicle: "rigid-2".into(),
        span_length_m: 16.0,
        speed_kmh: 100.0,
        roughness: Some(IsoClass::H),
        seed: 1,
        contact: vbi_solver::crossing::coupling::Contact::Separating,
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
            &format!("{n} spans"),
        );
        // Each tyre's forces and time in the air, carried through the branch: equal to the
        // direct run's to round-off (1e-9 of the static load; the air time to 1e-9 s, whose
        // events are located inside their steps by the same arithmetic).
        assert_eq!(g.tyres[n - 1].len(), d.tyres.len());
        for (a, b) in g.tyres[n - 1].iter().zip(&d.tyres) {
            let what = format!("{n} spans, tyre {}", b.axle);
            assert!(
                !a.lift_off && !b.lift_off,
                "{what}: separating tyres do not lift off"
            );
            let f = 1e-9 * b.static_load_n;
            assert!(
                (a.min_force_n - b.min_force_n).abs() <= f,
                "{what}: {a:?} {b:?}"
            );
            assert!(
                (a.max_force_n - b.max_force_n).abs() <= f,
                "{what}: {a:?} {b:?}"
            );
            let (ta, tb) = (a.time_in_air_s.unwrap(), b.time_in_air_s.unwrap());
            assert!(
                (ta - tb).abs() <= 1e-9,
                "{what}: in the air {ta} s vs {tb} s"
            );
        }
        assert!(
            d.tyres.iter().any(|t| t.time_in_air_s > Some(0.0)),
            "a flight"
        );
    }
}

/// Every number of `a` is bit for bit that of `b`.
fn assert_bits(
    a: &vbi_solver::study::batch::GroupResult,
    b: &vbi_solver::study::batch::GroupResult,
    what: &str,
) {
    assert_eq!(a.dt.to_bits(), b.dt.to_bits(), "{what}: dt");
    assert_eq!(a.case_results.len(), b.case_results.len(), "{what}: cases");
    for (i, (x, y)) in a.case_results.iter().zip(&b.case_results).enumerate() {
        assert_eq!(x.len(), y.len(), "{what} case {i}: spans");
        for (p, q) in x.iter().zip(y) {
            let bits = |r: &vbi_solver::crossing::response::SpanResult| {
                [
                    r.daf,
                    r.daf_deflection,
                    r.max_total_moment_nm,
                    r.max_static_moment_nm,
                    r.max_total_deflection_m,
                    r.max_static_deflection_m,
                    r.max_abs_acceleration,
                ]
                .map(f64::to_bits)
            };
            assert_eq!(p.index, q.index);
            assert_eq!(bits(p), bits(q), "{what} case {i} span {}", p.index);
        }
    }
}

/// Superposed groups and prefix viaducts computed with their crossings in SIMD lanes are bit
/// for bit those computed one stepper at a time: several groups (more components than lanes,
/// of different lengths, so lanes are refilled) and several prefix items side by side, whose
/// branches take lanes as they leave. The crossings can take a lane, so the lanes are used.
#[test]
fn superposed_groups_and_prefix_viaducts_in_lanes_are_their_steppers_alone() {
    use vbi_solver::crossing::integrate::FastStepper;
    use vbi_solver::study::batch::{Stepping, prefix_viaducts_many, superpose_many, time_step};
    let v = vehicle("sa5");
    let group = |spans: usize, speed_kmh: f64, rough: Option<IsoClass>, seeds: &[u64]| {
        let mut cases = Vec::new();
        for &seed in seeds {
            for hog in [0.0, 25.0, 50.0] {
                cases.push(Scenario {
                    vehicle: "sa5".into(),
                    spans,
                    span_length_m: 18.0,
                    speed_kmh,
                    hog_mm: Some(hog),
                    roughness: rough,
                    seed,
                    ..Scenario::default()
                });
            }
        }
        assert_eq!(plan(&cases), Mode::Superpose);
        cases
    };
    let groups = [
        group(1, 110.0, Some(IsoClass::B), &[7, 8]),
        group(3, 90.0, None, &[1]),
        group(2, 130.0, Some(IsoClass::C), &[3, 4, 5]),
    ];
    for g in &groups {
        let sys = g[1].system().unwrap();
        let dt = time_step(&g[1], &v).unwrap();
        let f = FastStepper::new(&sys, g[1].options(false).newmark, dt).unwrap();
        assert!(f.lockstep_ready(), "a component takes a lane");
    }
    let refs: Vec<&[Scenario]> = groups.iter().map(Vec::as_slice).collect();
    let lanes = superpose_many(&refs, &v, Stepping::Lanes);
    let alone = superpose_many(&refs, &v, Stepping::Alone);
    for (k, (a, b)) in lanes.iter().zip(&alone).enumerate() {
        assert_bits(
            a.as_ref().unwrap(),
            b.as_ref().unwrap(),
            &format!("group {k}"),
        );
    }
    let cell = |speed_kmh: f64, roughness: Option<IsoClass>| Scenario {
        vehicle: "sa5".into(),
        span_length_m: 16.0,
        speed_kmh,
        roughness,
        seed: 5,
        ..Scenario::default()
    };
    // Four long crossings fill the lanes (fewer would go on alone until their branches join).
    let cells = [
        cell(130.0, None),
        cell(100.0, Some(IsoClass::B)),
        cell(80.0, None),
        cell(115.0, Some(IsoClass::C)),
    ];
    let items: Vec<(&Scenario, usize)> = cells.iter().zip([4, 5, 3, 4]).collect();
    let lanes = prefix_viaducts_many(&items, &v, Stepping::Lanes);
    let alone = prefix_viaducts_many(&items, &v, Stepping::Alone);
    for (k, (a, b)) in lanes.iter().zip(&alone).enumerate() {
        let (a, b) = (a.as_ref().unwrap(), b.as_ref().unwrap());
        assert!(
            a.case_results.iter().all(|r| !r.is_empty()),
            "every viaduct branched"
        );
        assert_bits(a, b, &format!("prefix item {k}"));
    }
}

/// A case on which a glued tyre pulls on the road (a rough road at speed) is flagged in its
/// rows, whichever way the sweep computes it (superposed, branched off a longer viaduct, or
/// its own crossing): `lift_off` names the tyres that lift off in the case's own crossing
/// (`batch::direct`, as `vbi run` crosses it) and `min_tyre_force_ratio` is that crossing's
/// least force over static load. The report counts the flagged cases. The studies also check
/// the step: each case's `step_daf_change` is that of its own crossings at the step its rows
/// kept and twice it, whichever way the sweep went. The tolerance: the
/// superposed and branched forces agree with the direct crossing to about 1e-12 of the
/// static load (the same round-off as their DAFs, `superposition_equals_direct_runs`); 1e-9
/// leaves room and is far below any force that matters (a ratio of 1e-9 is 0.05 N).
#[test]
fn sweep_rows_flag_the_tyres_that_lift_off() {
    let v = vehicle("sa5");
    let base = Scenario {
        vehicle: "sa5".into(),
        span_length_m: 16.0,
        ..Scenario::default()
    };
    let studies = [
        // Superposed: hogs on a smooth road and on two realizations of a Class D road.
        Study {
            name: "superposed".into(),
            check_step: true,
            base: base.clone(),
            vehicle: vec!["sa5".into()],
            roughness: vec![None, Some(IsoClass::D)],
            speed_kmh: vec![120.0],
            hog_mm: vec![0.0, 20.0, 40.0],
            realizations: 2,
            seed: 3,
            ..Study::default()
        },
        // Branched: 1, 2 and 3 spans from one long crossing per road.
        Study {
            name: "branched".into(),
            check_step: true,
            base: base.clone(),
            vehicle: vec!["sa5".into()],
            spans: vec![1, 2, 3],
            roughness: vec![None, Some(IsoClass::D)],
            speed_kmh: vec![120.0],
            seed: 4,
            ..Study::default()
        },
        // One crossing each.
        Study {
            name: "direct".into(),
            check_step: true,
            base,
            vehicle: vec!["sa5".into()],
            roughness: vec![None, Some(IsoClass::D)],
            speed_kmh: vec![100.0, 140.0],
            seed: 5,
            ..Study::default()
        },
    ];
    let d = dir("lift-off");
    for st in &studies {
        let (mut lifted, mut glued) = (0, 0);
        let out = d.join(format!("{}.csv", st.name));
        let report = sweep(st, &opts(&out, 2), &resolve).unwrap();
        let t = SweepTable::read(&out).unwrap();
        let (cr, cl) = (
            t.col("min_tyre_force_ratio").unwrap(),
            t.col("lift_off").unwrap(),
        );
        for c in st.cases().unwrap() {
            let rows = case_rows(&t, c.index);
            assert_eq!(rows.len(), c.scenario.spans, "{} case {}", st.name, c.index);
            // The case's own crossings at the step its rows kept (the check may have halved
            // the default) and twice it.
            let at = |dt: f64| {
                let s = Scenario {
                    dt_s: Some(dt),
                    ..c.scenario.clone()
                };
                direct(&s, &v).unwrap()
            };
            let dt: f64 = rows[0][t.col("dt_s").unwrap()].parse().unwrap();
            let (run, coarse) = (at(dt), at(2.0 * dt));
            let names: Vec<&str> = run.lifted_tyres().map(|t| t.axle.as_str()).collect();
            let ratio = (run.tyres.iter())
                .map(|t| t.min_force_n / t.static_load_n)
                .fold(f64::INFINITY, f64::min);
            if names.is_empty() {
                glued += 1;
            } else {
                lifted += 1;
            }
            let step = (run.span_results.iter().zip(&coarse.span_results))
                .map(|(a, b)| (a.daf - b.daf).abs())
                .fold(0.0, f64::max);
            for r in rows {
                let what = format!(
                    "{} case {} span {}",
                    st.name,
                    c.index,
                    r[t.col("span").unwrap()]
                );
                assert_eq!(r[cl], names.join(";"), "{what}");
                let x: f64 = r[cr].parse().unwrap();
                assert!((x - ratio).abs() <= 1e-9, "{what}: ratio {x} vs {ratio}");
                let x: f64 = r[t.col("step_daf_change").unwrap()].parse().unwrap();
                assert!((x - step).abs() <= 1e-9, "{what}: step check {x} vs {step}");
            }
        }
        assert_eq!(report.lifted_cases, lifted, "{}", st.name);
        // Each grid has both kinds of case, so a flag that is always (or never) set fails.
        assert!(
            lifted >= 2 && glued >= 2,
            "{}: lifted {lifted}, glued {glued}",
            st.name
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A sweep says what `vbi run` says about a vehicle itself: SA6's Table 1 axle loads, given as
/// its static loads, carry 1.7 % less than its mass (`vehicle::resolve_with_warnings`, the
/// warning `vbi run` prints), once for the study whatever the number of its cases; with
/// loads from static equilibrium, or for SA5, whose loads carry its mass, nothing. Reproduces:
/// `vbi sweep` and `vbi reproduce` ran SA6 without the warning.
#[test]
fn a_sweep_carries_the_vehicles_own_warnings() {
    use kane_core::StaticLoads;
    let st = Study {
        base: Scenario {
            spans: 1,
            ..Scenario::default()
        },
        vehicle: vec!["sa6".into(), "sa5".into()],
        speed_kmh: vec![60.0, 80.0],
        ..Study::default()
    };
    let d = dir("vehicle-warnings");
    let r = sweep(&st, &opts(&d.join("w.csv"), 2), &resolve).unwrap();
    let (_, _, want) =
        vbi_solver::vehicle::resolve_with_warnings("sa6", Some(StaticLoads::Given)).unwrap();
    assert_eq!(want.len(), 1, "{want:?}");
    assert_eq!(r.warnings, want);
    let equilibrium = Study {
        base: Scenario {
            static_loads: Some(StaticLoads::Equilibrium),
            ..st.base.clone()
        },
        ..st.clone()
    };
    let r = sweep(&equilibrium, &opts(&d.join("e.csv"), 2), &resolve).unwrap();
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    let _ = std::fs::remove_dir_all(&d);
}
