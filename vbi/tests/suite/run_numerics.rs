//! `vbi run` and the trust in its numbers: refusals that name the speed, the step check and
//! the tyre forces in its JSON, and a history file that is complete or absent.

use std::process::Command;

use super::support::{entries, tmpdir, vbi};

#[test]
fn a_speed_the_modes_cannot_resolve_is_refused_naming_the_speed() {
    let d = tmpdir("speed");
    let out = vbi(&["run", "--speed-kmh", "1e6"], &d);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("`speed_kmh`") && err.contains("km/h"), "{err}");
    assert!(out.stdout.is_empty());
    let out = vbi(&["run", "--speed-kmh", "1e-6"], &d);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("`speed_kmh`") && err.contains("steps"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_json_reports_the_step_check_and_every_tyre() {
    let d = tmpdir("json");
    let out = vbi(
        &[
            "run",
            "--vehicle",
            "rigid-2",
            "--spans",
            "2",
            "--speed-kmh",
            "120",
            "--roughness",
            "H",
            "--json",
        ],
        &d,
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let check = &v["step_check"];
    assert_eq!(check["dt_s"], v["dt_s"]);
    for k in ["compared_dt_s", "max_daf_change", "tolerance"] {
        assert!(check[k].is_number(), "{k}: {check}");
    }
    let tyres = v["tyres"].as_array().unwrap();
    assert_eq!(tyres.len(), 2);
    let lifted: Vec<_> = tyres.iter().filter(|t| t["lift_off"] == true).collect();
    assert!(!lifted.is_empty(), "{tyres:?}");
    for t in &lifted {
        assert!(t["min_force_n"].as_f64().unwrap() < 0.0);
        assert_eq!(t["vehicle"], "rigid-2");
        let axle = t["axle"].as_str().unwrap();
        assert!(
            err.contains(&format!("warning: tyre `{axle}`: lifts off")),
            "{err}"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_history_cut_short_by_the_file_size_limit_leaves_nothing() {
    // `ulimit -f 64`: 64 blocks of 512 bytes (32 KiB), far less than the history of 15 spans
    // (about 16000 rows of 60 columns); SIGXFSZ ignored, so the write fails with EFBIG.
    let d = tmpdir("fsize");
    let cmd = format!(
        "ulimit -f 64; trap '' XFSZ; exec '{}' run --history h.csv",
        env!("CARGO_BIN_EXE_vbi")
    );
    let out = Command::new("sh")
        .arg("-c")
        .arg(&cmd)
        .current_dir(&d)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("h.csv"), "{err}");
    assert!(
        out.stdout.is_empty(),
        "no result printed after a failed write"
    );
    assert_eq!(entries(&d), Vec::<String>::new(), "no file and no debris");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_history_file_holds_every_step_and_replaces_an_old_one_whole() {
    let d = tmpdir("history");
    std::fs::write(d.join("h.csv"), "old\n").unwrap();
    let out = vbi(
        &[
            "run",
            "--vehicle",
            "sa5",
            "--spans",
            "1",
            "--history",
            "h.csv",
            "--json",
        ],
        &d,
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = std::fs::read_to_string(d.join("h.csv")).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert!(
        rows[0].starts_with("t_s,M1_nm,y1_m,a1_ms2,F1_"),
        "{}",
        rows[0]
    );
    let cols = rows[0].split(',').count();
    assert!(rows.iter().all(|r| r.split(',').count() == cols));
    // A header and one row per step plus the initial state.
    assert_eq!(rows.len() as u64, 2 + v["steps"].as_u64().unwrap());
    assert_eq!(entries(&d), vec!["h.csv".to_string()]);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_header_names_a_hog_table_rather_than_the_default_hog() {
    // A hog from a table used to be reported as "hog L/400", the default it replaced.
    let d = tmpdir("hog-table");
    std::fs::write(d.join("hog.csv"), "x_m,elevation_m\n0,0\n14,0.01\n28,0\n").unwrap();
    std::fs::write(
        d.join("s.ron"),
        "(vehicle: \"sa5\", spans: 1, hog_csv: Some(\"hog.csv\"))",
    )
    .unwrap();
    let out = vbi(&["run", "--scenario", "s.ron"], &d);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let header = stdout.lines().next().unwrap();
    assert!(header.contains("hog table `hog.csv`"), "{header}");
    assert!(!header.contains("L/400"), "{header}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_failed_run_says_that_an_old_history_file_is_not_its_own() {
    // A run refused after an earlier run wrote h.csv used to leave h.csv in place without a
    // word, to be taken for this run's history. It is kept (nothing lost) and said to be old.
    let d = tmpdir("stale-history");
    std::fs::write(d.join("h.csv"), "earlier\n").unwrap();
    let out = vbi(&["run", "--speed-kmh", "-80", "--history", "h.csv"], &d);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("`h.csv` was not written; it still holds an earlier run"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(d.join("h.csv")).unwrap(),
        "earlier\n"
    );
    let _ = std::fs::remove_dir_all(&d);
}
