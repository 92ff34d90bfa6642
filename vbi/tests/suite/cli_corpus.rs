//! The bad-input corpus (`tests/corpus/`, table in `tests/corpus/expected.txt`) and command-line
//! misuse through the `vbi` binary: each must exit with its documented code (2 bad input,
//! 3 numerical failure), name the offending field or place on stderr, print nothing on stdout
//! and not panic. Also the exit-0 paths of `vbi vehicle export`.

use std::path::{Path, PathBuf};
use std::process::Output;

use super::support::{tmpdir, vbi};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/corpus")
}

/// Check one refusal; returns a description of what is wrong, if anything.
fn refused(what: &str, out: &Output, code: i32, expect: &str) -> Option<String> {
    let err = String::from_utf8_lossy(&out.stderr);
    let mut bad = Vec::new();
    if out.status.code() != Some(code) {
        bad.push(format!("exit {:?}, expected {code}", out.status.code()));
    }
    if !err.contains(expect) {
        bad.push(format!("`{expect}` not on stderr"));
    }
    if err.contains("panicked") {
        bad.push("panicked".into());
    }
    if !out.stdout.is_empty() {
        bad.push(format!("stdout: {}", String::from_utf8_lossy(&out.stdout)));
    }
    (!bad.is_empty()).then(|| format!("{what}: {}\n  stderr: {}", bad.join("; "), err.trim()))
}

#[test]
fn corpus_files_through_the_binary() {
    let dir = corpus();
    let table = std::fs::read_to_string(dir.join("expected.txt")).unwrap();
    let tmp = tmpdir("profiles");
    let mut failures = Vec::new();
    let mut n = 0;
    for line in table
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
    {
        let mut it = line.splitn(3, " | ");
        let rel = it.next().unwrap().trim();
        let code: i32 = it.next().unwrap().trim().parse().unwrap();
        let expect = it.next().unwrap_or("").trim();
        let path = dir.join(rel);
        let p = path.to_str().unwrap();
        // The library loaders take text; the binary reads files and refuses invalid UTF-8
        // itself, naming the file.
        let utf8 = std::str::from_utf8(&std::fs::read(&path).unwrap()).is_ok();
        let expect = if utf8 { expect } else { "is not UTF-8 text" };
        let out = match rel.split('/').next().unwrap() {
            "vehicles" => vbi(&["vehicle", "check", p], &dir),
            "scenarios" => vbi(&["run", "--scenario", rel], &dir),
            "profiles" => {
                let s = tmp.join(format!("{n}.ron"));
                std::fs::write(
                    &s,
                    format!(
                        "(vehicle: \"quarter-car\", static_loads: Equilibrium, spans: 1, \
                         span_length_m: 20.0, modes: 3, profile_csv: Some({p:?}))"
                    ),
                )
                .unwrap();
                vbi(&["run", "--scenario", s.to_str().unwrap()], &dir)
            }
            other => panic!("unknown corpus kind {other}"),
        };
        n += 1;
        failures.extend(refused(rel, &out, code, expect));
        // Vehicles are also refused by every other vehicle subcommand.
        if rel.starts_with("vehicles/") {
            let o = tmp.join("out");
            let o = o.to_str().unwrap();
            let out = vbi(
                &["vehicle", "export", p, "--format", "npy", "--out", o],
                &dir,
            );
            failures.extend(refused(&format!("{rel} (export)"), &out, code, expect));
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(n >= 40, "{n} cases");
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn command_line_misuse() {
    let dir = corpus();
    let missing_dir = "/dev/null/not-a-directory";
    let cases: &[(&[&str], i32, &str)] = &[
        (&[], 2, "Usage"),
        (&["fly"], 2, "unrecognized subcommand 'fly'"),
        (&["vehicle"], 2, "Usage"),
        (&["vehicle", "matrices"], 2, "<VEHICLE>"),
        (
            &["vehicle", "matrices", "no-such-truck"],
            2,
            "no-such-truck",
        ),
        (
            &["vehicle", "matrices", "b-double", "--static-loads", "x"],
            2,
            "--static-loads",
        ),
        (&["vehicle", "check", "missing.ron"], 2, "missing.ron"),
        (
            &["vehicle", "export", "sa5", "--format", "xls", "--out", "x"],
            2,
            "--format",
        ),
        (&["vehicle", "export", "sa5", "--format", "npy"], 2, "--out"),
        (
            &[
                "vehicle",
                "export",
                "sa5",
                "--format",
                "npy",
                "--out",
                missing_dir,
            ],
            // An output that cannot be written is exit 1 in every subcommand, naming it.
            1,
            missing_dir,
        ),
        (&["run", "--speed-kmh", "fast"], 2, "--speed-kmh"),
        (&["run", "--speed-kmh", "-80"], 2, "speed_kmh"),
        (&["run", "--spans", "0"], 2, "spans"),
        (&["run", "--spans", "-3"], 2, "'-3'"),
        (&["run", "--spans", "99999999999"], 2, "spans"),
        (&["run", "--roughness", "Q"], 2, "--roughness"),
        (&["run", "--static-loads", "sideways"], 2, "--static-loads"),
        (&["run", "--static", "wobbly"], 2, "--static"),
        (&["run", "--dt", "0"], 2, "dt"),
        (&["run", "--dt", "NaN"], 2, "dt"),
        (&["run", "--modes", "100000"], 2, "modes"),
        (&["run", "--damping-ratio", "inf"], 2, "damping_ratio"),
        (
            &["run", "--scenario", "/no/such/scenario.ron"],
            2,
            "/no/such/scenario.ron",
        ),
        (&["run", "--vehicle", "no-such-truck"], 2, "no-such-truck"),
        (&["run", "--no-such-flag"], 2, "--no-such-flag"),
        // Counts are whole numbers: refused with what is wrong, never rounded.
        (
            &["run", "--spans", "1.6"],
            2,
            "'--spans <N>': must be a whole number (a fraction",
        ),
        (
            &["run", "--spans", "2.0"],
            2,
            "'--spans <N>': must be written in digits",
        ),
        (
            &["run", "--modes", "2.5"],
            2,
            "'--modes <N>': must be a whole number",
        ),
        (
            &["run", "--modes", ""],
            2,
            "'--modes <N>': must be a whole number, not empty",
        ),
        (
            &["run", "--seed", "-1"],
            2,
            "'--seed <S>': must be a whole number, zero or more",
        ),
        (
            &["run", "--seed", "1e3"],
            2,
            "'--seed <S>': must be written in digits",
        ),
        // Options that a scenario field would override, or that would drop it, are refused
        // with both named (the files are in `tests/corpus/args/`).
        (
            &[
                "run",
                "--scenario",
                "args/span_list.ron",
                "--span-length-m",
                "40",
            ],
            2,
            "option `--span-length-m` 40 conflicts with the scenario's `span_lengths_m` [20, 30]",
        ),
        (
            &["run", "--scenario", "args/span_list.ron", "--spans", "3"],
            2,
            "option `--spans` 3 conflicts with the scenario's `span_lengths_m` [20, 30]",
        ),
        (
            &[
                "run",
                "--scenario",
                "args/damping_model.ron",
                "--damping-ratio",
                "0.02",
            ],
            2,
            "option `--damping-ratio` 0.02 conflicts with the scenario's `damping`",
        ),
        (
            &[
                "run",
                "--scenario",
                "args/span_properties.ron",
                "--damping-ratio",
                "0.02",
            ],
            2,
            "option `--damping-ratio` 0.02 conflicts with the scenario's `span_properties` of 2 spans",
        ),
        (
            &[
                "run",
                "--scenario",
                "args/span_properties.ron",
                "--spans",
                "3",
            ],
            2,
            "scenario field `span_properties`: has 2 entries for 3 spans",
        ),
        (
            &[
                "bridge",
                "modes",
                "--scenario",
                "args/span_properties.ron",
                "--csv",
            ],
            2,
            "option `--csv`: the scenario's bridge is simple spans",
        ),
        (
            &["run", "--scenario", "args/hog_table.ron", "--hog-mm", "5"],
            2,
            "option `--hog-mm` 5 conflicts with the scenario's `hog_csv` `args/hog.csv`",
        ),
        // A seed on a smooth road changes nothing: refused rather than ignored.
        (
            &["run", "--seed", "7"],
            2,
            "option `--seed` has no effect on a smooth road",
        ),
        (
            &["run", "--bridge", "arch"],
            2,
            "`arch` is not `simple` or `continuous`",
        ),
        (
            &["sweep", "--bridge", "simple,arch", "--out", "never.csv"],
            2,
            "option `--bridge`: `arch` is not `simple` or `continuous`",
        ),
        (
            &["run", "--roughness-joints", "independent"],
            2,
            "option `--roughness-joints` has no effect on a smooth road",
        ),
        (
            &["run", "--roughness", "B", "--roughness-joints", "stepped"],
            2,
            "`stepped` is not `continuous` or `independent`",
        ),
        // Benchmarks refuse what is absurd before running for hours.
        (
            &["bench", "derive", "--max-trailers", "100"],
            2,
            "'--max-trailers <N>': must be between 1 and 63 (a vehicle has at most 64 units",
        ),
        (
            &["bench", "derive", "--max-trailers", "0"],
            2,
            "--max-trailers",
        ),
        (
            &["bench", "derive", "--repeat", "0"],
            2,
            "'--repeat <N>': must be between 1 and 1000",
        ),
        (
            &["bench", "crossing", "--repeat", "1000000"],
            2,
            "'--repeat <N>': must be between",
        ),
        (
            &["bench", "crossing", "--repeat", "-1"],
            2,
            "'--repeat <N>'",
        ),
        (
            &["bench", "lanes", "--repeat", "0"],
            2,
            "'--repeat <N>': must be between 1 and 1000",
        ),
        (
            &["bench", "startup", "--repeat", "1001"],
            2,
            "'--repeat <N>': must be between 1 and 1000",
        ),
        (
            &["bench", "stock", "--bridges", "5465"],
            2,
            "'--bridges <N>': must be between 1 and 5464 (the study of a larger stock passes the million cases",
        ),
        (
            &["bench", "stock", "--sample", "0"],
            2,
            "'--sample <N>': must be between 1 and 10000",
        ),
        (
            &[
                "bench",
                "stock",
                "--write-stock",
                "a.csv",
                "--stock",
                "b.csv",
            ],
            2,
            "cannot be used with",
        ),
        (
            &["bench", "stock", "--stock", "missing.csv"],
            2,
            "missing.csv",
        ),
        (
            &["reproduce", "fig5", "--threads", "0"],
            2,
            "'--threads <N>': must be between 1",
        ),
        (
            &["reproduce", "fig5", "--threads", "1.5"],
            2,
            "'--threads <N>': must be a whole",
        ),
    ];
    let mut failures = Vec::new();
    for (args, code, expect) in cases {
        let out = vbi(args, &dir);
        failures.extend(refused(
            &format!("vbi {}", args.join(" ")),
            &out,
            *code,
            expect,
        ));
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn export_writes_files_and_lists_them_on_stdout() {
    let tmp = tmpdir("export");
    for (format, files) in [
        (
            "npy",
            &[
                "M.npy",
                "C.npy",
                "K.npy",
                "G.npy",
                "Kw.npy",
                "Cw.npy",
                "tyres.npy",
            ][..],
        ),
        ("matlab", &["vehicle.m"][..]),
        ("json", &["vehicle.json"][..]),
    ] {
        let d = tmp.join(format);
        let out = vbi(
            &[
                "vehicle",
                "export",
                "sa5",
                "--format",
                format,
                "--out",
                d.to_str().unwrap(),
            ],
            &tmp,
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(out.stderr.is_empty());
        let listed = String::from_utf8(out.stdout).unwrap();
        for f in files {
            assert!(d.join(f).is_file(), "{format}: {f}");
            assert!(listed.contains(f), "{listed}");
        }
    }
    let json = std::fs::read_to_string(tmp.join("json/vehicle.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(
        v["mass"].as_array().unwrap().len(),
        v["dofs"].as_array().unwrap().len()
    );
    let m = std::fs::read_to_string(tmp.join("matlab/vehicle.m")).unwrap();
    assert!(m.contains("M = [") && m.contains("tyres = ["));
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn bench_crossing_runs_both_targets_with_both_builds() {
    // One repetition: the two whole crossings of the targets (SA5 over one span,
    // 1,863 steps; B-double over 15 spans, 15,936 steps at dt 1 ms), each with both builds.
    let out = vbi(
        &["bench", "crossing", "--repeat", "1"],
        &std::env::temp_dir(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let rows: Vec<&str> = text.lines().filter(|l| l.contains(" km/h ")).collect();
    assert_eq!(rows.len(), 4, "{text}");
    for (row, steps) in rows.iter().zip(["1863", "1863", "15936", "15936"]) {
        assert!(row.split_whitespace().any(|w| w == steps), "{row}");
        assert!(row.ends_with(" met") || row.ends_with(" missed"), "{row}");
    }
}

#[test]
fn bench_startup_times_the_whole_processes_against_the_crossing() {
    // One round: the crossing and the run in this process, then `vbi run`, `vbi --version`
    // and `vbi vehicle list` as processes of the binary itself; every row and both verdicts.
    let out = vbi(
        &["bench", "startup", "--repeat", "1"],
        &std::env::temp_dir(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for row in [
        "crossing of the default case",
        "Scenario::run of it",
        "vbi run (whole process)",
        "vbi --version",
        "vbi vehicle list (whole process)",
    ] {
        assert!(text.contains(row), "{row}: {text}");
    }
    let verdicts: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("(target at most"))
        .collect();
    assert_eq!(verdicts.len(), 2, "{text}");
    for v in verdicts {
        assert!(v.ends_with(": met)") || v.ends_with(": missed)"), "{v}");
    }
}

#[test]
fn bench_stock_writes_its_generated_stock() {
    // The file `--write-stock` writes is the generated stock, read back bit for bit, and
    // nothing is timed.
    use vbi_solver::study::stock::{generate::generate, parse_stock};
    let tmp = tmpdir("bench-stock-write");
    let out = vbi(
        &[
            "bench",
            "stock",
            "--bridges",
            "40",
            "--seed",
            "3",
            "--write-stock",
            "g.csv",
        ],
        &tmp,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    let text = std::fs::read_to_string(tmp.join("g.csv")).unwrap();
    assert!(text.starts_with("# 40 generated bridges (vbi bench stock --bridges 40 --seed 3)"));
    assert_eq!(
        parse_stock(&text, Path::new("g.csv")).unwrap(),
        generate(40, 3)
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn bench_stock_samples_a_stock_study_and_projects_it() {
    // A stock of two short bridges (a simple span, a continuous girder of two) x 3 vehicles x
    // 61 speeds = 366 crossings; a sample of 6 of them, timed, and every part of the report.
    let tmp = tmpdir("bench-stock");
    std::fs::write(
        tmp.join("s.csv"),
        format!(
            "{}\nA,1,16,19929,6.6e10,0.02,simple\nB,2,16,19929,6.6e10,0.02,continuous\n",
            vbi_solver::study::stock::STOCK_HEADER
        ),
    )
    .unwrap();
    let out = vbi(
        &[
            "bench",
            "stock",
            "--stock",
            "s.csv",
            "--sample",
            "6",
            "--threads",
            "1",
        ],
        &tmp,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for line in [
        "bridge stock: stock `s.csv`: 2 bridges of 1 to 2 spans, 1 continuous",
        "study: 2 bridges x 3 vehicles (b-double, sa6, sa5) x 61 speeds (20 to 140 km/h) = 366 crossings",
        "sample: 6 crossings drawn at random, 1 thread,",
        "crossings per second per core",
        "steps per second per core",
    ] {
        assert!(text.contains(line), "{line}: {text}");
    }
    // The rows by number of spans hold the whole sample.
    let rows: Vec<Vec<&str>> = text
        .lines()
        .filter(|l| l.starts_with("    1 |") || l.starts_with("    2 |"))
        .map(|l| l.split('|').collect())
        .collect();
    let count = |cell: &str| {
        cell.split_whitespace()
            .next()
            .unwrap()
            .parse::<usize>()
            .unwrap()
    };
    let sampled: usize = rows.iter().map(|r| count(r[1]) + count(r[2])).sum();
    assert_eq!(sampled, 6, "{text}");
    // One span is never continuous; two spans are.
    assert!(
        rows.iter().all(|r| r[0].trim() != "1" || count(r[2]) == 0),
        "{text}"
    );
    assert!(
        rows.iter().all(|r| r[0].trim() != "2" || count(r[1]) == 0),
        "{text}"
    );
    let projected: Vec<&str> = text
        .lines()
        .filter(|l| {
            l.starts_with("this stock (2 bridges)")
                || l.starts_with("10000 bridges of the same mix")
        })
        .collect();
    // Each study projected twice: every crossing building its girder's model, and the models
    // kept for the 183 crossings of a bridge (and a girder's static peaks for the 61 of each
    // vehicle).
    assert_eq!(projected.len(), 4, "{text}");
    for (line, count, how) in [
        (0, "366", "each crossing builds its model"),
        (1, "366", "models and static peaks kept"),
        (2, "1830000", "each crossing builds its model"),
        (3, "1830000", "models and static peaks kept"),
    ] {
        let l = projected[line];
        assert!(l.split_whitespace().any(|w| w == count), "{l}");
        assert!(l.contains(how), "{l}");
    }
    assert!(
        text.contains(
            "with each girder's model kept for the 183 crossings of its bridge and its static \
             peaks for the 61 of each vehicle"
        ),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

/// A quick crossing of `vehicle` over one 20 m span with 3 modes, as `vbi run --json` prints it.
fn run_json(vehicle: &str, extra: &[&str], dir: &Path) -> Result<serde_json::Value, String> {
    let mut args = vec![
        "run",
        "--vehicle",
        vehicle,
        "--spans",
        "1",
        "--span-length-m",
        "20",
        "--modes",
        "3",
        "--json",
    ];
    args.extend_from_slice(extra);
    let out = vbi(&args, dir);
    if !out.status.success() {
        return Err(format!(
            "vbi {}: exit {:?}: {}",
            args.join(" "),
            out.status.code(),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    serde_json::from_slice(&out.stdout).map_err(|e| e.to_string())
}

#[test]
fn a_vehicle_file_that_declares_equilibrium_runs_with_its_own_loads() {
    // The quarter car declares `static_loads: Equilibrium` and has no axle loads: the scenario
    // must not impose `Given` on it, and what `vbi run` reports must be what ran.
    let tmp = tmpdir("own-loads");
    let file = tmp.join("quarter.ron");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../vehicles/ron/quarter-car.ron"),
        &file,
    )
    .unwrap();
    for spec in [file.to_str().unwrap(), "quarter-car"] {
        let j = run_json(spec, &[], &tmp).unwrap();
        assert_eq!(j["scenario"]["static_loads"], "Equilibrium", "{spec}: {j}");
    }
    // The B-double declares `Given`; the default run reports it.
    let j = run_json("b-double", &[], &tmp).unwrap();
    assert_eq!(j["scenario"]["static_loads"], "Given", "{j}");
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn static_loads_flag_takes_the_ron_spelling_and_overrides_the_vehicle() {
    let tmp = tmpdir("loads-flag");
    // `Equilibrium` (as RON spells it), `equilibrium` and `EQUILIBRIUM` are one choice.
    let own = run_json("b-double", &["--static-loads", "Equilibrium"], &tmp).unwrap();
    assert_eq!(own["scenario"]["static_loads"], "Equilibrium", "{own}");
    for spelling in ["equilibrium", "EQUILIBRIUM"] {
        let j = run_json("b-double", &["--static-loads", spelling], &tmp).unwrap();
        assert_eq!(j["vaf"], own["vaf"], "{spelling}");
        assert_eq!(j["spans"], own["spans"], "{spelling}");
    }
    // The override changes the numbers: the B-double's own (`Given`, Table 1) loads differ
    // from its equilibrium loads by some per cent, and so do the static moments.
    let given = run_json("b-double", &["--static-loads", "Given"], &tmp).unwrap();
    assert_eq!(given["scenario"]["static_loads"], "Given");
    assert_ne!(
        given["spans"][0]["max_static_moment_nm"],
        own["spans"][0]["max_static_moment_nm"]
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn a_scenario_written_back_runs_to_the_same_numbers_in_the_library() {
    // `vbi run --json` records the scenario that ran; the library, given that description
    // alone, must reproduce the crossing.
    let tmp = tmpdir("written-back");
    let j = run_json("quarter-car", &["--speed-kmh", "70"], &tmp).unwrap();
    let s: vbi_solver::crossing::scenario::Scenario =
        serde_json::from_value(j["scenario"].clone()).unwrap();
    assert_eq!(s.vehicle, "quarter-car");
    let lib = s.run(false).unwrap();
    // serde_json's default float parser may miss the correctly rounded value by an ulp, both
    // in the scenario's inputs and in the printed results, so "the same numbers" is checked to
    // 1e-12 relative: an ulp of input moves a DAF by a few ulps, while a different vehicle or
    // static-load choice moves it by more than 1e-3.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    assert!(close(j["vaf"].as_f64().unwrap(), lib.vaf), "{j}");
    let daf = j["spans"][0]["daf"].as_f64().unwrap();
    assert!(close(daf, lib.crossing.span_results[0].daf), "{daf}");
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn sweep_of_a_vehicle_with_equilibrium_loads_records_what_ran() {
    let tmp = tmpdir("sweep-loads");
    let csv = tmp.join("q.csv");
    let out = vbi(
        &[
            "sweep",
            "--vehicle",
            "quarter-car",
            "--spans",
            "1",
            "--span-length-m",
            "20",
            "--modes",
            "3",
            "--speed-kmh",
            "60,80",
            "--quiet",
            "--out",
            csv.to_str().unwrap(),
        ],
        &tmp,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let t = vbi_solver::study::sweep::SweepTable::read(&csv).unwrap();
    let c = t.col("static_loads").unwrap();
    assert_eq!(t.rows.len(), 2);
    assert!(t.rows.iter().all(|r| r[c] == "Equilibrium"), "{:?}", t.rows);
    let _ = std::fs::remove_dir_all(&tmp);
}
