//! The bridge, lane and torsion axes of `vbi sweep`, its `--load-sharing` columns, and
//! `vbi run --sections-m`, through the binary: every sweep row equals the `vbi run --json` of
//! its case, bit for bit (the sweep file prints shortest round-trip numbers and the JSON
//! parser reads them back exactly), and bad values are refused naming the option or field.

use std::path::Path;

use serde_json::Value;

use crate::support::{tmpdir, vbi};

/// The stdout of a `vbi` run in `dir` that must succeed.
fn ok(args: &[&str], dir: &Path) -> String {
    let o = vbi(args, dir);
    assert_eq!(
        o.status.code(),
        Some(0),
        "vbi {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// The stderr of a `vbi` run in `dir` that must exit 2.
fn refused(args: &[&str], dir: &Path) -> String {
    let o = vbi(args, dir);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "vbi {args:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

/// The rows of a sweep file as maps from column to value.
fn rows(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            head.iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

/// Each row's span results equal `run`'s span of the same index, bit for bit.
fn assert_row_is_run(row: &std::collections::HashMap<String, String>, run: &Value) {
    let k: usize = row["span"].parse().unwrap();
    let span = &run["spans"][k - 1];
    for (col, key) in [
        ("daf", "daf"),
        ("daf_deflection", "daf_deflection"),
        ("max_total_moment_nm", "max_total_moment_nm"),
        ("max_static_moment_nm", "max_static_moment_nm"),
        ("max_abs_acceleration_ms2", "max_abs_acceleration_ms2"),
    ] {
        let a: f64 = row[col].parse().unwrap();
        assert_eq!(
            a,
            span[key].as_f64().unwrap(),
            "case {} span {k} {col}",
            row["case"]
        );
    }
}

/// `--bridge simple,continuous`: each case is the run of a scenario with its `bridge`.
#[test]
fn a_sweep_over_the_bridge_model_is_its_runs() {
    let d = tmpdir("bridge-axis");
    let base = "(vehicle: \"sa5\", spans: 2, span_length_m: 16.0, modes: 4, dt_s: Some(0.001))";
    std::fs::write(d.join("simple.ron"), base).unwrap();
    std::fs::write(
        d.join("continuous.ron"),
        base.replace("modes: 4", "modes: 4, bridge: Continuous"),
    )
    .unwrap();
    ok(
        &[
            "sweep",
            "--scenario",
            "simple.ron",
            "--bridge",
            "simple,continuous",
            "--quiet",
            "--out",
            "s.csv",
        ],
        &d,
    );
    let runs: Vec<Value> = ["simple.ron", "continuous.ron"]
        .iter()
        .map(|f| serde_json::from_str(&ok(&["run", "--scenario", f, "--json"], &d)).unwrap())
        .collect();
    let rows = rows(&d.join("s.csv"));
    assert_eq!(rows.len(), 4);
    for r in &rows {
        let c: usize = r["case"].parse().unwrap();
        assert_eq!(r["bridge"], ["Simple", "Continuous"][c]);
        assert_row_is_run(r, &runs[c]);
    }
    assert_ne!(rows[0]["daf"], rows[2]["daf"]);
    let _ = std::fs::remove_dir_all(&d);
}

/// Lane offsets over a twisting deck: each case is `vbi run --lane-offset-m Y` of the same
/// scenario; the torsion columns carry the deck's data.
#[test]
fn a_sweep_over_the_lane_of_a_twisting_deck_is_its_runs() {
    let d = tmpdir("lane-axis");
    let base = "(vehicle: \"sa5-3d\", spans: 2, span_length_m: 16.0, modes: 4, \
                dt_s: Some(0.001), polar_inertia_kg_m: Some(150000.0))";
    std::fs::write(d.join("base.ron"), base).unwrap();
    std::fs::write(
        d.join("deck.ron"),
        base.replace("dt_s", "torsional_rigidity_nm2: Some(2e9), dt_s"),
    )
    .unwrap();
    ok(
        &[
            "sweep",
            "--scenario",
            "base.ron",
            "--torsional-rigidity-nm2",
            "2e9",
            "--lane-offset-m",
            "0,1.75",
            "--quiet",
            "--out",
            "l.csv",
        ],
        &d,
    );
    let rows = rows(&d.join("l.csv"));
    assert_eq!(rows.len(), 4);
    for (lane, c) in [("0", 0), ("1.75", 1)] {
        let run: Value = serde_json::from_str(&ok(
            &[
                "run",
                "--scenario",
                "deck.ron",
                "--lane-offset-m",
                lane,
                "--json",
            ],
            &d,
        ))
        .unwrap();
        for r in rows.iter().filter(|r| r["case"] == c.to_string()) {
            assert_eq!(
                (
                    &*r["lane_offset_m"],
                    &*r["torsional_rigidity_nm2"],
                    &*r["polar_inertia_kg_m"]
                ),
                (lane, "2000000000", "150000")
            );
            assert_row_is_run(r, &run);
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// `--load-sharing`: the columns hold the load sharing of `vbi run --load-sharing --json`.
#[test]
fn sweep_load_sharing_columns_are_the_runs() {
    let d = tmpdir("sharing-axis");
    let common = [
        "--vehicle",
        "rigid-3",
        "--spans",
        "1",
        "--span-length-m",
        "16",
        "--modes",
        "4",
        "--dt",
        "0.001",
        "--roughness",
        "B",
    ];
    let mut args = vec!["sweep", "--speed-kmh", "60", "--load-sharing", "--quiet"];
    args.extend(common);
    args.extend(["--out", "ls.csv"]);
    ok(&args, &d);
    let rows = rows(&d.join("ls.csv"));
    assert_eq!(rows.len(), 1);
    let r = &rows[0];
    // The sweep derives the road's seed from the study's; the row says which.
    let mut run = vec![
        "run",
        "--speed-kmh",
        "60",
        "--load-sharing",
        "--json",
        "--seed",
        &r["seed"],
    ];
    run.extend(common);
    let run: Value = serde_json::from_str(&ok(&run, &d)).unwrap();
    assert_row_is_run(r, &run);
    let groups = run["load_sharing"].as_array().unwrap();
    let max = |key: &str| {
        groups
            .iter()
            .flat_map(|g| {
                g[key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
            })
            .fold(f64::NEG_INFINITY, f64::max)
    };
    assert_eq!(r["lsc_max"].parse::<f64>().unwrap(), max("lsc"));
    assert_eq!(r["peak_dlsc_max"].parse::<f64>().unwrap(), max("peak_dlsc"));
    let names: Vec<&str> = r["load_sharing"]
        .split(';')
        .map(|g| g.split(' ').next().unwrap())
        .collect();
    let want: Vec<&str> = groups.iter().map(|g| g["name"].as_str().unwrap()).collect();
    assert_eq!(names, want);
    let _ = std::fs::remove_dir_all(&d);
}

/// Bad values of the new axes are refused (exit 2) naming the option or the field.
#[test]
fn bad_bridge_lane_and_torsion_axes_are_refused_by_name() {
    let d = tmpdir("deck-axes-bad");
    let sweep = |extra: &[&str]| {
        let mut a = vec!["sweep", "--spans", "1", "--out", "x.csv"];
        a.extend(extra);
        refused(&a, &d)
    };
    let e = sweep(&["--bridge", "simple,cantilever"]);
    assert!(e.contains("option `--bridge`: `cantilever`"), "{e}");
    let e = sweep(&["--lane-offset-m", "0,x"]);
    assert!(
        e.contains("option `--lane-offset-m`") && e.contains("`x` is not a number"),
        "{e}"
    );
    let e = sweep(&["--lane-offset-m", "0,60"]);
    assert!(
        e.contains("study case 1") && e.contains("scenario field `lane_offset_m`"),
        "{e}"
    );
    let e = sweep(&["--torsional-rigidity-nm2", "1e10"]);
    assert!(e.contains("study field `polar_inertia_kg_m`"), "{e}");
    let e = sweep(&[
        "--polar-inertia-kg-m",
        "1e5",
        "--torsional-rigidity-nm2",
        "1e20",
    ]);
    assert!(e.contains("scenario field `torsional_rigidity_nm2`"), "{e}");
    let e = sweep(&["--bridge", "continuous,continuous"]);
    assert!(
        e.contains("study field `bridge`: the value Continuous appears more than once"),
        "{e}"
    );
    assert!(!d.join("x.csv").exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&d);
}

/// `vbi run --sections-m`: the sections of the scenario's `sections_m`, refused with the field
/// named when off the bridge or not finite, and with the option named when not a number.
#[test]
fn run_sections_option_is_the_scenario_field() {
    let d = tmpdir("sections-option");
    std::fs::write(
        d.join("s.ron"),
        "(vehicle: \"sa5\", spans: 2, span_length_m: 16.0, modes: 4, sections_m: Some([8.0, 16.0]))",
    )
    .unwrap();
    let file: Value =
        serde_json::from_str(&ok(&["run", "--scenario", "s.ron", "--json"], &d)).unwrap();
    let option: Value = serde_json::from_str(&ok(
        &[
            "run",
            "--vehicle",
            "sa5",
            "--spans",
            "2",
            "--span-length-m",
            "16",
            "--modes",
            "4",
            "--sections-m",
            "8,16",
            "--json",
        ],
        &d,
    ))
    .unwrap();
    assert_eq!(option["sections"], file["sections"]);
    assert_eq!(option["reactions"], file["reactions"]);
    assert_eq!(option["sections"].as_array().unwrap().len(), 2);
    let run = |list: &str| {
        refused(
            &[
                "run",
                "--spans",
                "2",
                "--span-length-m",
                "16",
                &format!("--sections-m={list}"),
            ],
            &d,
        )
    };
    let e = run("8,40");
    assert!(
        e.contains("scenario field `sections_m`: section 40 m is not on the bridge"),
        "{e}"
    );
    let e = run("inf");
    assert!(e.contains("scenario field `sections_m`"), "{e}");
    let e = run("-1");
    assert!(e.contains("scenario field `sections_m`"), "{e}");
    let e = run("8,x");
    assert!(
        e.contains("option `--sections-m`: `x` is not a number"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}
