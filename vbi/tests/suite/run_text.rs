//! The text output of `vbi run` states what a bridge engineer reads it with, and the numbers
//! it states agree with independent sources: the first frequency with the closed form of a
//! simply-supported beam, the gross weight with the static loads `vbi vehicle matrices
//! --json` reports, the damping with the scenario's ratio.

use super::support::stdout_of as vbi;

/// The number written just after `before` in `text`.
fn number_after(text: &str, before: &str) -> f64 {
    let rest = &text[text
        .find(before)
        .unwrap_or_else(|| panic!("no `{before}` in\n{text}"))
        + before.len()..];
    let word = rest.split_whitespace().next().unwrap();
    word.parse()
        .unwrap_or_else(|_| panic!("`{word}` after `{before}`"))
}

/// Numbers in the header carry 4 significant digits (`Sig`): a relative error up to 5e-4.
fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= 5e-4 * want.abs()
}

#[test]
fn the_header_states_the_bridge_the_vehicle_and_the_factors_in_words() {
    let (l, ei, mu, zeta) = (20.0_f64, 4.0e10_f64, 15000.0_f64, 0.02_f64);
    let dir = std::env::temp_dir().join(format!("vbi-run-text-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.ron");
    std::fs::write(
        &file,
        format!(
            "(vehicle: \"sa5\", spans: 2, span_length_m: {l}, flexural_rigidity_nm2: {ei}, \
             mass_per_length_kg_m: {mu}, damping_ratio: {zeta}, speed_kmh: 90)"
        ),
    )
    .unwrap();
    let text = vbi(&["run", "--scenario", file.to_str().unwrap()]);
    let _ = std::fs::remove_dir_all(&dir);

    // Euler-Bernoulli, simply supported: f1 = pi / (2 L^2) sqrt(EI / mu).
    let f1 = std::f64::consts::PI / (2.0 * l * l) * (ei / mu).sqrt();
    let got = number_after(&text, "first frequency ");
    assert!(
        close(got, f1),
        "first frequency {got} Hz, closed form {f1} Hz"
    );
    let pct = number_after(&text, "damping ");
    assert!(close(pct, zeta * 100.0), "damping {pct} %");
    assert!(text.contains("% of critical in every mode"), "{text}");
    assert!(text.contains("over 2 spans of 20 m"), "{text}");
    assert!(text.contains("at 90 km/h"), "{text}");

    // The gross weight: the sum of the static loads of the same vehicle, with the same
    // static-load choice (the header names it), from the other front end.
    let v: serde_json::Value =
        serde_json::from_str(&vbi(&["vehicle", "matrices", "sa5", "--json"])).unwrap();
    let sum_n: f64 = v["tyres"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["static_load_n"].as_f64().unwrap())
        .sum();
    let kn = number_after(&text, "gross weight ");
    assert!(
        close(kn, sum_n / 1e3),
        "gross weight {kn} kN, tyres sum {sum_n} N"
    );

    // The factors and the moment are said in words, not enum names.
    for words in [
        "largest total / largest static midspan moment",
        "single-span DAF",
        "the first span alone",
        "the largest span DAF / the single-span DAF",
        "static wheel loads given",
    ] {
        assert!(text.contains(words), "no `{words}` in\n{text}");
    }
    for enum_name in ["Exact", "Given", "Continuous", "Ratio("] {
        assert!(!text.contains(enum_name), "`{enum_name}` in\n{text}");
    }
}

#[test]
fn the_header_of_a_continuous_girder_says_so_with_its_own_first_frequency() {
    // Found by the bridge's arrival: the header said "first frequency ... (span 1)" of a
    // continuous girder, whose mode 1 is the girder's, and one EI for spans that had their own.
    let dir = std::env::temp_dir().join(format!("vbi-run-text-cont-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("c.ron");
    std::fs::write(
        &file,
        "(spans: 3, span_length_m: 30.0, modes: 4, bridge: Continuous, span_properties: \
         Some([(19929.0, 6.6e10, 0.005), (19929.0, 7.0e10, 0.01), (19929.0, 6.6e10, 0.005)]))",
    )
    .unwrap();
    let scenario = file.to_str().unwrap();
    let text = vbi(&["run", "--scenario", scenario]);
    let modes: serde_json::Value =
        serde_json::from_str(&vbi(&["bridge", "modes", "--scenario", scenario, "--json"])).unwrap();
    let _ = std::fs::remove_dir_all(&dir);

    // The frequency the header states is mode 1 of the girder as `vbi bridge modes` computes
    // it (another command, the same model), to the header's 4 significant digits.
    let f1 = modes["modes"][0]["frequency_hz"].as_f64().unwrap();
    let got = number_after(&text, "first frequency ");
    assert!(close(got, f1), "header {got} Hz, bridge modes {f1} Hz");
    for words in [
        "one girder continuous over 4 supports",
        "(the girder's mode 1)",
        "(EI 7e+10 N m^2, 19929 kg/m)",
        "damping per span",
        "12 modes",
    ] {
        assert!(text.contains(words), "no `{words}` in\n{text}");
    }
    assert!(!text.contains("(span 1)"), "{text}");
}

#[test]
fn bridge_option_runs_what_the_scenario_field_runs() {
    // `--bridge continuous` is the scenario's `bridge: Continuous`: the same JSON to the
    // byte, and a girder's (not the simple spans') static moment, which continuity lowers.
    let dir = std::env::temp_dir().join(format!("vbi-run-bridge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("c.ron");
    std::fs::write(&file, "(spans: 3, modes: 4, bridge: Continuous)").unwrap();
    let by_file = vbi(&["run", "--scenario", file.to_str().unwrap(), "--json"]);
    let by_option = vbi(&[
        "run",
        "--bridge",
        "continuous",
        "--spans",
        "3",
        "--modes",
        "4",
        "--json",
    ]);
    let simple = vbi(&[
        "run", "--bridge", "Simple", "--spans", "3", "--modes", "4", "--json",
    ]);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(by_file, by_option);
    let moment = |json: &str| -> f64 {
        let v: serde_json::Value = serde_json::from_str(json).unwrap();
        v["spans"][0]["max_static_moment_nm"].as_f64().unwrap()
    };
    assert!(
        moment(&by_option) < moment(&simple),
        "{by_option}\n{simple}"
    );
}

#[test]
fn a_deck_that_twists_states_its_torsional_frequency_and_prints_the_torsion_table() {
    let (l, gj, ip) = (20.0_f64, 2.0e10_f64, 1.5e5_f64);
    let dir = std::env::temp_dir().join(format!("vbi-run-twist-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.ron");
    std::fs::write(
        &file,
        format!(
            "(vehicle: \"sa5-3d\", spans: 2, span_length_m: {l}, torsional_rigidity_nm2: \
             Some({gj}), polar_inertia_kg_m: Some({ip}), deck_girders: Some((count: 4, \
             spacing_m: 2.4)))"
        ),
    )
    .unwrap();
    let text = vbi(&[
        "run",
        "--scenario",
        file.to_str().unwrap(),
        "--lane-offset-m",
        "-1.2",
    ]);
    let _ = std::fs::remove_dir_all(&dir);
    // The fixed-fixed shaft: f1 = sqrt(GJ / I_p) / (2 L).
    let f1 = (gj / ip).sqrt() / (2.0 * l);
    let got = number_after(&text, "first torsional frequency ");
    assert!(
        close(got, f1),
        "first torsional frequency {got} Hz, closed form {f1} Hz"
    );
    assert!(
        text.contains("vehicle 1.2 m right of the centre line"),
        "{text}"
    );
    assert!(text.contains("4 girders at 2.4 m"), "{text}");
    let table = &text[text.find("span  twist_mrad").expect("the torsion table")..];
    // Two spans, each with a twist and both edges: no `-` left in a row.
    let rows: Vec<&str> = table.lines().skip(1).take(2).collect();
    for r in &rows {
        assert_eq!(r.split_whitespace().count(), 7, "{r}");
        assert!(!r.split_whitespace().any(|c| c == "-"), "{r}");
    }
}

#[test]
fn a_platoon_is_named_in_the_header_and_its_tyres_by_vehicle() {
    let text = vbi(&[
        "run",
        "--vehicle",
        "sa5",
        "--spans",
        "2",
        "--platoon",
        "3",
        "--gap-m",
        "12",
    ]);
    assert!(
        text.contains("# platoon of 3 x sa5 (12 m from rear axle to front axle)"),
        "{text}"
    );
    assert!(text.contains("v3.") && text.contains("v1."), "{text}");
}

#[test]
fn platoon_options_that_cannot_run_are_refused_naming_them() {
    use std::process::Command;
    for (args, want) in [
        (
            vec!["run", "--platoon", "2"],
            "`--platoon` 2 needs `--gap-m`",
        ),
        (vec!["run", "--gap-m", "5"], "`--gap-m` 5 has no effect"),
        (
            vec!["run", "--platoon", "2", "--gap-m", "5", "--load-sharing"],
            "`--load-sharing`",
        ),
        (
            vec!["run", "--platoon", "0", "--gap-m", "5"],
            "scenario field `platoon`",
        ),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn separating_tyres_print_their_time_in_the_air_as_the_json_gives_it() {
    // The rigid truck whose glued tyres go into tension on class H at 120 km/h, free to
    // leave the road: the tyre table's last column is each tyre's time in the air (s, four
    // decimals), the JSON's `time_in_air_s`, not the glued model's lift-off flag.
    let dir = super::support::tmpdir("text-contact");
    let file = dir.join("c.ron");
    std::fs::write(
        &file,
        "(vehicle: \"rigid-2\", spans: 2, speed_kmh: 120.0, roughness: Some(H), \
          contact: Separating)",
    )
    .unwrap();
    let f = file.to_str().unwrap();
    let text = vbi(&["run", "--scenario", f]);
    let json: serde_json::Value =
        serde_json::from_str(&vbi(&["run", "--scenario", f, "--json"])).expect("the run's JSON");
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(text.contains("F_min_kN  F_max_kN  in_air_s"), "{text}");
    let rows: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("tyre  axle"))
        .skip(1)
        .take_while(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit()))
        .collect();
    let tyres = json["tyres"].as_array().unwrap();
    assert_eq!(rows.len(), tyres.len(), "{text}");
    let mut flew = false;
    for (row, t) in rows.iter().zip(tyres) {
        let air: f64 = row.split_whitespace().last().unwrap().parse().unwrap();
        let want = t["time_in_air_s"].as_f64().unwrap();
        // Printed to 1e-4 s: half of that is the rounding.
        assert!((air - want).abs() <= 0.5e-4 + 1e-12, "{row} vs {want}");
        flew |= want > 0.0;
    }
    assert!(flew, "a tyre leaves the road: {text}");
}

/// With a traffic list the header states each vehicle's static loads, not those of the
/// scenario's own `vehicle`, which does not run. (A defect found by trying it: a B-double on
/// its given loads was headed "from the vehicle's static equilibrium", the choice of an
/// unused `vehicle` file.)
#[test]
fn a_traffic_run_is_headed_with_each_vehicle_s_loads() {
    let dir = super::support::tmpdir("traffic-loads");
    let file = dir.join("t.ron");
    std::fs::write(
        &file,
        "(spans: 1, span_length_m: 25.0, vehicle: \"sa6\", traffic: Some([\
         (vehicle: \"b-double\", start_m: 0.0, speed_kmh: 80.0), \
         (vehicle: \"quarter-car\", start_m: -30.0, speed_kmh: 80.0)]))",
    )
    .unwrap();
    let out = vbi(&["run", "--scenario", file.to_str().unwrap()]);
    let line = out
        .lines()
        .find(|l| l.contains("static wheel loads"))
        .unwrap();
    assert!(
        line.contains("each vehicle's own (v1 b-double given, v2 quarter-car equilibrium)"),
        "{line}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
