//! The example binary builds, runs and prints one DAF per span.

#[test]
fn binary_prints_two_spans() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_embed"))
        .arg("90")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let dafs: Vec<f64> = text
        .lines()
        .filter(|l| l.starts_with("span "))
        .map(|l| l.rsplit(' ').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(dafs.len(), 2, "{text}");
    assert!(dafs.iter().all(|d| *d > 0.9 && *d < 2.0), "{text}");
    assert!(text.contains("tyre 2: max force"), "{text}");
}

#[test]
fn bad_speed_is_refused() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_embed"))
        .arg("fast")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
}
