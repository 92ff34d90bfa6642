//! Every JSON document the command line prints against its committed JSON Schema
//! (docs/schemas/), and the schemas' refusal of documents that drift from them: a schema that
//! accepted anything would pass the first half alone.

use serde_json::{Value, json};
use std::path::Path;

use std::process::Command;

use super::support::stdout_of;

/// The JSON document a successful `vbi` run prints.
fn vbi(args: &[&str]) -> Value {
    serde_json::from_str(&stdout_of(args)).expect("stdout is one JSON document")
}

fn schema(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../docs/schemas")
        .join(name);
    let text = std::fs::read_to_string(&path).expect("the schema file exists");
    let schema: Value = serde_json::from_str(&text).expect("the schema is JSON");
    assert!(
        jsonschema::meta::is_valid(&schema),
        "{name} is not a valid JSON Schema"
    );
    schema
}

/// The errors of `doc` against `schema`, one line each, empty when it conforms.
fn errors(schema: &Value, doc: &Value) -> Vec<String> {
    let v = jsonschema::validator_for(schema).expect("the schema compiles");
    v.iter_errors(doc)
        .map(|e| format!("{}: {e}", e.instance_path()))
        .collect()
}

fn assert_conforms(schema: &Value, doc: &Value, what: &str) {
    let e = errors(schema, doc);
    assert!(e.is_empty(), "{what}:\n{}", e.join("\n"));
}

fn assert_refused(schema: &Value, doc: &Value, why: &str) {
    assert!(
        !errors(schema, doc).is_empty(),
        "a document with {why} passed the schema"
    );
}

#[test]
fn run_json_conforms_to_its_schema_and_drift_is_refused() {
    let s = schema("run.schema.json");
    // A rough road (warnings and tyre extremes that move) on two spans (a VAF) at a speed
    // the quarter car crosses in a fraction of a second.
    let doc = vbi(&[
        "run",
        "--vehicle",
        "quarter-car",
        "--spans",
        "2",
        "--span-length-m",
        "20",
        "--roughness",
        "C",
        "--json",
    ]);
    assert_conforms(&s, &doc, "vbi run --json");
    assert_eq!(doc["schema"], vbi_solver::crossing::scenario::RUN_SCHEMA);
    assert_eq!(doc["spans"].as_array().unwrap().len(), 2);

    let mut old_name = doc.clone();
    let span = old_name["spans"][0].as_object_mut().unwrap();
    let a = span.remove("max_abs_acceleration_ms2").unwrap();
    span.insert("max_abs_acceleration".into(), a);
    assert_refused(&s, &old_name, "the acceleration without its unit suffix");
    let mut unmarked = doc.clone();
    unmarked.as_object_mut().unwrap().remove("schema");
    assert_refused(&s, &unmarked, "no `schema`");
    let mut next = doc.clone();
    next["schema"] = json!("kane-vbi/run/2");
    assert_refused(&s, &next, "another schema's number");
    let mut text = doc.clone();
    text["vaf"] = json!("1.02");
    assert_refused(&s, &text, "a number written as a string");
    let mut field = doc.clone();
    field["scenario"]["speed"] = field["scenario"]["speed_kmh"].take();
    assert_refused(&s, &field, "a scenario field renamed");
    let mut extra = doc.clone();
    extra["step_check"]["halved"] = json!(true);
    assert_refused(&s, &extra, "an undocumented key");
}

/// A span no vehicle loads has no static response, and so no DAF: `null` in the JSON (and a
/// warning names it), which the schema admits. (A defect found by trying it: the schema said
/// number, so such a document failed its own schema.)
#[test]
fn run_json_of_a_span_without_load_conforms_to_its_schema() {
    let s = schema("run.schema.json");
    let dir = super::support::tmpdir("parked");
    let scenario = dir.join("park.ron");
    std::fs::write(
        &scenario,
        "(spans: 2, span_length_m: 25.0, hog_mm: Some(0.0), \
         traffic: Some([(vehicle: \"sa5\", start_m: 20.0, speed_kmh: 0.0)]))",
    )
    .unwrap();
    let doc = vbi(&["run", "--scenario", scenario.to_str().unwrap(), "--json"]);
    assert_conforms(&s, &doc, "a parked vehicle's run");
    assert!(doc["spans"][1]["daf"].is_null(), "{}", doc["spans"][1]);
    assert!(doc["spans"][0]["daf"].is_number());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_json_with_load_sharing_conforms_to_its_schema() {
    let s = schema("run.schema.json");
    let doc = vbi(&[
        "run",
        "--vehicle",
        "rigid-3-walking-beam",
        "--spans",
        "1",
        "--span-length-m",
        "20",
        "--load-sharing",
        "--json",
    ]);
    assert_conforms(&s, &doc, "vbi run --load-sharing --json");
    let groups = doc["load_sharing"].as_array().unwrap();
    assert_eq!(groups.len(), 1);
    assert_eq!(groups[0]["name"], "tandem");
    // A free beam pivoted midway on a smooth road: its axles share evenly (the mean of the
    // beam's moment balance, within 1e-3 over a run this short; see the solver's tests).
    for l in groups[0]["lsc"].as_array().unwrap() {
        assert!((l.as_f64().unwrap() - 1.0).abs() < 1e-3, "{doc}");
    }
    let mut bare = doc.clone();
    bare["load_sharing"][0]
        .as_object_mut()
        .unwrap()
        .remove("lsc");
    assert_refused(&s, &bare, "a group without its coefficients");
}

#[test]
fn run_json_of_a_deck_that_twists_conforms_to_its_schema() {
    use super::support::{tmpdir, vbi as vbi_in};
    let s = schema("run.schema.json");
    let dir = tmpdir("run-torsion");
    std::fs::write(
        dir.join("twist.ron"),
        "(vehicle: \"sa5-3d\", spans: 1, span_length_m: 20.0, lane_offset_m: -1.5, \
         torsional_rigidity_nm2: Some(2.0e10), polar_inertia_kg_m: Some(1.5e5), \
         deck_girders: Some((count: 4, spacing_m: 2.4)), roughness: Some(A), \
         roughness_tracks: Correlated(coherence: 0.6))",
    )
    .unwrap();
    let out = vbi_in(&["run", "--scenario", "twist.ron", "--json"], &dir);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    assert_conforms(&s, &doc, "vbi run --json of a deck that twists");
    let t = &doc["torsion"][0];
    // Right of the centre line, the right edge girder carries more than the left.
    assert!(t["max_abs_twist_rad"].as_f64().unwrap() > 0.0, "{t}");
    assert!(
        t["right_edge"]["max_static_moment_nm"].as_f64().unwrap()
            > t["left_edge"]["max_static_moment_nm"].as_f64().unwrap(),
        "{t}"
    );
    assert_eq!(
        doc["scenario"]["roughness_tracks"]["Correlated"]["coherence"],
        0.6
    );
    let mut bare = doc.clone();
    bare["torsion"][0]["left_edge"]
        .as_object_mut()
        .unwrap()
        .remove("daf");
    assert_refused(&s, &bare, "an edge girder without its DAF");
    let mut wrong = doc.clone();
    wrong["scenario"]["roughness_tracks"] = json!("Opposite");
    assert_refused(&s, &wrong, "an unknown wheel-track model");
    // The bridge's modes carry the torsional ones with their twist.
    let modes = vbi_in(
        &["bridge", "modes", "--scenario", "twist.ron", "--json"],
        &dir,
    );
    assert_eq!(modes.status.code(), Some(0));
    let modes: Value = serde_json::from_slice(&modes.stdout).unwrap();
    assert_conforms(
        &schema("bridge-modes.schema.json"),
        &modes,
        "modes of a deck that twists",
    );
    let all = modes["modes"].as_array().unwrap();
    assert_eq!(all.len(), 20, "10 bending and 10 torsional modes");
    assert!(
        all[10]["twist_rad"].as_array().unwrap()[10]
            .as_f64()
            .unwrap()
            > 0.0
    );
    assert!(
        all[10]["shape"]
            .as_array()
            .unwrap()
            .iter()
            .all(|v| v == 0.0)
    );
}

#[test]
fn a_span_written_before_the_unit_suffix_still_reads_back() {
    use vbi_solver::crossing::response::SpanResult;
    let span = json!({
        "index": 1, "daf": 1.1, "daf_deflection": 1.2, "max_total_moment_nm": 2.0e6,
        "max_static_moment_nm": 1.8e6, "max_total_deflection_m": 0.02,
        "max_static_deflection_m": 0.018, "max_abs_acceleration": 0.7
    });
    let old: SpanResult = serde_json::from_value(span).expect("the old name reads");
    assert_eq!(old.max_abs_acceleration, 0.7);
    // Written back, it carries the new name only.
    let new = serde_json::to_value(&old).unwrap();
    assert_eq!(new["max_abs_acceleration_ms2"], json!(0.7));
    assert!(new.get("max_abs_acceleration").is_none());
}

#[test]
fn vehicle_json_of_every_built_in_conforms_to_its_schema_and_drift_is_refused() {
    let s = schema("vehicle.schema.json");
    let names = vehicles::names();
    assert!(!names.is_empty());
    for name in &names {
        let doc = vbi(&["vehicle", "matrices", name, "--json"]);
        assert_conforms(&s, &doc, &format!("vbi vehicle matrices {name} --json"));
        let n = doc["dofs"].as_array().unwrap().len();
        assert_eq!(doc["mass"].as_array().unwrap().len(), n, "{name}");
    }
    // `vehicle export --format json` writes the same document.
    let dir = std::env::temp_dir().join(format!("vbi-schemas-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(["vehicle", "export", "sa5", "--format", "json", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = std::fs::read_to_string(dir.join("vehicle.json")).unwrap();
    let exported: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(exported, vbi(&["vehicle", "matrices", "sa5", "--json"]));
    let _ = std::fs::remove_dir_all(&dir);

    let mut unmarked = exported.clone();
    unmarked.as_object_mut().unwrap().remove("schema");
    assert_refused(&s, &unmarked, "no `schema`");
    let mut text_entry = exported.clone();
    text_entry["mass"][0][0] = json!("1000");
    assert_refused(&s, &text_entry, "a matrix entry written as a string");
    let mut no_load = exported.clone();
    no_load["tyres"][0]
        .as_object_mut()
        .unwrap()
        .remove("static_load_n");
    assert_refused(&s, &no_load, "a tyre without its static load");
}

#[test]
fn bridge_modes_json_of_every_model_conforms_to_its_schema_and_drift_is_refused() {
    use super::support::{tmpdir, vbi as vbi_in};
    let s = schema("bridge-modes.schema.json");
    let dir = tmpdir("bridge-modes");
    std::fs::write(dir.join("simple.ron"), "(spans: 2, modes: 3)").unwrap();
    std::fs::write(
        dir.join("cont.ron"),
        "(spans: 3, span_length_m: 20.0, modes: 2, bridge: Continuous)",
    )
    .unwrap();
    let json_of = |args: &[&str]| -> Value {
        let out = vbi_in(args, &dir);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).expect("one JSON document")
    };
    let simple = json_of(&["bridge", "modes", "--scenario", "simple.ron", "--json"]);
    assert_conforms(&s, &simple, "simple spans");
    assert_eq!(simple["blocks"].as_array().unwrap().len(), 2);
    assert_eq!(simple["modes"].as_array().unwrap().len(), 6);
    // The modal file that --csv writes is read back as a third model with the same modes.
    let csv = vbi_in(
        &["bridge", "modes", "--scenario", "cont.ron", "--csv"],
        &dir,
    );
    assert_eq!(csv.status.code(), Some(0));
    std::fs::write(dir.join("modes.csv"), &csv.stdout).unwrap();
    std::fs::write(
        dir.join("modal.ron"),
        "(spans: 3, span_length_m: 20.0, modes: 2, bridge: Modal(file: \"modes.csv\"))",
    )
    .unwrap();
    let cont = json_of(&["bridge", "modes", "--scenario", "cont.ron", "--json"]);
    let modal = json_of(&["bridge", "modes", "--scenario", "modal.ron", "--json"]);
    for doc in [&cont, &modal] {
        assert_conforms(&s, doc, "continuous and modal");
        assert_eq!(
            doc["schema"],
            vbi_solver::bridge::modes::BRIDGE_MODES_SCHEMA
        );
        assert_eq!(doc["modes"].as_array().unwrap().len(), 6);
        assert_eq!(doc["x_m"].as_array().unwrap().len(), 61);
    }
    assert_eq!(modal["bridge"], "Modal");
    for (a, b) in cont["modes"]
        .as_array()
        .unwrap()
        .iter()
        .zip(modal["modes"].as_array().unwrap())
    {
        let (fa, fb) = (
            a["frequency_hz"].as_f64().unwrap(),
            b["frequency_hz"].as_f64().unwrap(),
        );
        assert!((fa - fb).abs() <= 1e-15 * fa);
        assert_eq!(a["shape"], b["shape"]);
    }
    // `vbi run --json` of a continuous girder with per-span properties records both fields.
    std::fs::write(
        dir.join("props.ron"),
        "(vehicle: \"quarter-car\", spans: 2, span_length_m: 20.0, modes: 2, bridge: Continuous, \
         span_properties: Some([(2e4, 7e10, 0.01), (2.5e4, 9e10, 0.02)]))",
    )
    .unwrap();
    let run = json_of(&["run", "--scenario", "props.ron", "--json"]);
    assert_conforms(
        &schema("run.schema.json"),
        &run,
        "vbi run --json, continuous",
    );
    assert_eq!(run["scenario"]["bridge"], "Continuous");
    assert_eq!(run["scenario"]["span_properties"][1][2], json!(0.02));
    // Simple spans have no modal file; the error names the option and exits 2.
    let out = vbi_in(
        &["bridge", "modes", "--scenario", "simple.ron", "--csv"],
        &dir,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("option `--csv`"));

    let mut unmarked = cont.clone();
    unmarked.as_object_mut().unwrap().remove("schema");
    assert_refused(&s, &unmarked, "no `schema`");
    let mut text = cont.clone();
    text["modes"][0]["frequency_hz"] = json!("3.1");
    assert_refused(&s, &text, "a frequency written as a string");
    let mut extra = cont.clone();
    extra["modes"][0]["period_s"] = json!(0.3);
    assert_refused(&s, &extra, "an undocumented key");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn run_json_with_sections_conforms_to_its_schema_and_the_history_has_their_columns() {
    use super::support::{tmpdir, vbi as vbi_in};
    let s = schema("run.schema.json");
    let dir = tmpdir("run-sections");
    std::fs::write(
        dir.join("sections.ron"),
        "(vehicle: \"quarter-car\", spans: 2, span_length_m: 20.0, modes: 2, bridge: Continuous, \
         sections_m: Some([5.0, 20.0]))",
    )
    .unwrap();
    let out = vbi_in(
        &[
            "run",
            "--scenario",
            "sections.ron",
            "--json",
            "--history",
            "h.csv",
        ],
        &dir,
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    assert_conforms(&s, &doc, "vbi run --json with sections_m");
    assert_eq!(doc["scenario"]["sections_m"], json!([5.0, 20.0]));
    let sections = doc["sections"].as_array().unwrap();
    assert_eq!(sections.len(), 2);
    // The pier's static moment is hogging only, so its DAF is of the hogging moment.
    assert_eq!(sections[1]["daf_sign"], "hogging");
    assert_eq!(doc["reactions"].as_array().unwrap().len(), 3);
    let csv = std::fs::read_to_string(dir.join("h.csv")).unwrap();
    let head = csv.lines().next().unwrap();
    assert!(
        head.ends_with(
            ",M_x5_nm,V_x5_n,y_x5_m,a_x5_ms2,M_x20_nm,V_x20_n,y_x20_m,a_x20_ms2,R1_n,R2_n,R3_n"
        ),
        "{head}"
    );

    let mut no_shear = doc.clone();
    no_shear["sections"][0]
        .as_object_mut()
        .unwrap()
        .remove("max_shear_n");
    assert_refused(&s, &no_shear, "a section without its shear");
    let mut alone = doc.clone();
    alone.as_object_mut().unwrap().remove("sections");
    assert_refused(&s, &alone, "reactions without the sections");
    let mut sign = doc.clone();
    sign["sections"][0]["daf_sign"] = json!("positive");
    assert_refused(&s, &sign, "a DAF sign of another name");
    let mut extra = doc.clone();
    extra["reactions"][0]["daf"] = json!(1.0);
    assert_refused(&s, &extra, "an undocumented reaction key");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn run_json_of_traffic_conforms_to_its_schema() {
    // A platoon, and a traffic file with a vehicle driving backward and braking: the
    // scenario's `platoon` and `traffic` and each tyre's vehicle index.
    let s = schema("run.schema.json");
    let doc = vbi(&[
        "run",
        "--vehicle",
        "sa5",
        "--spans",
        "2",
        "--platoon",
        "2",
        "--gap-m",
        "8",
        "--json",
    ]);
    assert_conforms(&s, &doc, "vbi run --platoon --json");
    assert_eq!(doc["scenario"]["platoon"]["vehicles"], 2);
    let tyres = doc["tyres"].as_array().unwrap();
    assert_eq!(tyres.len(), 10);
    assert_eq!(tyres[0]["vehicle_index"], 1);
    assert_eq!(tyres[9]["vehicle_index"], 2);

    let dir = super::support::tmpdir("schema-traffic");
    let file = dir.join("t.ron");
    std::fs::write(
        &file,
        "(spans: 2, traffic: Some([\
           (vehicle: \"sa5\", start_m: -5.0, speed_kmh: 80.0),\
           (vehicle: \"quarter-car\", start_m: 70.0, speed_kmh: 60.0, accel_ms2: -1.0, \
            direction: Backward)]))",
    )
    .unwrap();
    let doc = vbi(&["run", "--scenario", file.to_str().unwrap(), "--json"]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_conforms(&s, &doc, "vbi run --scenario traffic --json");
    let t = &doc["scenario"]["traffic"];
    assert_eq!(t[1]["direction"], "Backward");
    // What ran: every vehicle's static loads resolved.
    assert!(t[0]["static_loads"].is_string() && t[1]["static_loads"].is_string());
    let mut bad = doc.clone();
    bad["scenario"]["traffic"][0]["speed"] = json!(80.0);
    assert_refused(&s, &bad, "a traffic field that does not exist");
}

#[test]
fn run_json_of_separating_tyres_conforms_to_its_schema() {
    // The rigid truck whose glued tyres go into tension on class H at 120 km/h, its tyres
    // free to leave the road: the scenario's `contact` and each tyre's time in the air.
    let s = schema("run.schema.json");
    let dir = super::support::tmpdir("schema-contact");
    let file = dir.join("c.ron");
    std::fs::write(
        &file,
        "(vehicle: \"rigid-2\", spans: 2, speed_kmh: 120.0, roughness: Some(H), \
          contact: Separating)",
    )
    .unwrap();
    let doc = vbi(&["run", "--scenario", file.to_str().unwrap(), "--json"]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_conforms(&s, &doc, "vbi run --scenario separating --json");
    assert_eq!(doc["scenario"]["contact"], "Separating");
    let tyres = doc["tyres"].as_array().unwrap();
    assert!(tyres.iter().all(|t| t["lift_off"] == false));
    assert!(
        tyres
            .iter()
            .any(|t| t["time_in_air_s"].as_f64().unwrap() > 0.0),
        "{tyres:?}"
    );
    let mut bad = doc.clone();
    bad["tyres"][0]["time_in_air_s"] = json!(-1.0);
    assert_refused(&s, &bad, "a negative time in the air");
    let mut bad = doc.clone();
    bad["scenario"]["contact"] = json!("Sticky");
    assert_refused(&s, &bad, "a contact that does not exist");
}
