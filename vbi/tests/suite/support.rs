//! What every module of the suite needs to drive the binary: run `vbi` in a directory, and a
//! scratch directory of its own per test.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Run the `vbi` binary with `args` in `dir` and collect its output.
pub fn vbi(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("vbi runs")
}

/// The stdout of a `vbi` run (in the test's working directory) that must succeed: a failure
/// stops the test with the command and its stderr.
pub fn stdout_of(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(args)
        .output()
        .expect("vbi runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "vbi {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// A fresh, empty directory for one test (`tag` names it; the process id and a counter keep
/// the suite's concurrent tests and runs apart, even with equal tags). Tests remove it when
/// they pass, so a failure leaves it to look at.
pub fn tmpdir(tag: &str) -> PathBuf {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!("vbi-suite-{tag}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The names of the entries of `dir`, sorted: what a command left behind.
pub fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}
