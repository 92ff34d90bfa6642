//! Streams and outputs of the `vbi` binary: a closed pipe ends quietly with exit 0, a full
//! device or an unwritable output exits 1 naming stdout or the file, and outputs that are
//! links, FIFOs or devices are written through or refused, never hung on or destroyed.

use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use super::support::tmpdir;

fn vbi() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vbi"))
}

/// Wait for `child`, killing it if it has not ended after `limit`: a hang guard (a FIFO
/// output blocks for ever), not a timing assertion. `None` when it had to be killed.
fn wait_or_kill(mut child: Child, limit: Duration) -> Option<Output> {
    let t0 = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return Some(child.wait_with_output().unwrap());
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Generous for a debug build on a loaded machine; every command here ends in well under it.
const HANG: Duration = Duration::from_secs(120);

/// Commands that write data to stdout, each quick.
const DATA_COMMANDS: &[&[&str]] = &[
    &["vehicle", "list"],
    &["vehicle", "matrices", "sa5"],
    &["vehicle", "matrices", "sa5", "--json"],
    &["vehicle", "frequencies", "sa5"],
    &["vehicle", "equations", "quarter-car"],
    &["vehicle", "check", "sa5"],
    &["completions", "bash"],
    &["completions", "fish"],
    &["man"],
    &[
        "run",
        "--vehicle",
        "quarter-car",
        "--spans",
        "1",
        "--modes",
        "3",
    ],
    &[
        "run",
        "--vehicle",
        "quarter-car",
        "--spans",
        "1",
        "--modes",
        "3",
        "--json",
    ],
];

#[test]
fn a_closed_pipe_on_stdout_ends_quietly_with_exit_0() {
    // Like `vbi ... | head -0`: the reader is gone before the first write. Rust ignores
    // SIGPIPE, so the write returns EPIPE; the command must stop quietly, as Unix tools do.
    let mut failures = Vec::new();
    for args in DATA_COMMANDS {
        let mut child = vbi()
            .args(*args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = wait_or_kill(child, HANG).expect("ends");
        let err = String::from_utf8_lossy(&out.stderr);
        if out.status.code() != Some(0) || !err.is_empty() {
            failures.push(format!(
                "vbi {}: exit {:?}, stderr {err:?}",
                args.join(" "),
                out.status.code()
            ));
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn a_full_stdout_exits_1_naming_stdout() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // not Linux: no /dev/full
    };
    let mut failures = Vec::new();
    for args in DATA_COMMANDS {
        let out = vbi()
            .args(*args)
            .stdout(full.try_clone().unwrap())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        if out.status.code() != Some(1) || !err.contains("stdout") || err.contains("panicked") {
            failures.push(format!(
                "vbi {}: exit {:?}, stderr {err:?}",
                args.join(" "),
                out.status.code()
            ));
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn help_to_a_full_stdout_exits_1_and_to_a_closed_pipe_0() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return;
    };
    for args in [&["--help"][..], &["run", "--help"], &["--version"]] {
        let out = vbi()
            .args(args)
            .stdout(full.try_clone().unwrap())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("cannot write to stdout"), "{args:?}: {err}");
        let mut child = vbi()
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = wait_or_kill(child, HANG).expect("ends");
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert!(
            out.stderr.is_empty(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn a_closed_pipe_on_stderr_does_not_panic() {
    // An error message to a stderr whose reader is gone: the exit code still tells.
    let mut child = vbi()
        .args(["vehicle", "check", "no-such-truck"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    let out = wait_or_kill(child, HANG).expect("ends");
    assert_eq!(out.status.code(), Some(2));
}

/// `vbi vehicle export sa5 --format json --out DIR`, guarded against hangs.
fn export_json(dir: &Path) -> Option<Output> {
    let child = vbi()
        .args(["vehicle", "export", "sa5", "--format", "json", "--out"])
        .arg(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_or_kill(child, HANG)
}

#[test]
fn export_writes_through_symlinks_and_keeps_them() {
    let tmp = tmpdir("export-links");
    // A symlinked output directory: files go into its target.
    let real = tmp.join("real");
    std::fs::create_dir(&real).unwrap();
    std::os::unix::fs::symlink(&real, tmp.join("link")).unwrap();
    let out = export_json(&tmp.join("link")).expect("ends");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(real.join("vehicle.json").is_file());
    // A symlinked output file: the target is replaced, the link kept.
    let d = tmp.join("d");
    std::fs::create_dir(&d).unwrap();
    std::fs::write(tmp.join("target.json"), "old").unwrap();
    std::os::unix::fs::symlink(tmp.join("target.json"), d.join("vehicle.json")).unwrap();
    let out = export_json(&d).expect("ends");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta = std::fs::symlink_metadata(d.join("vehicle.json")).unwrap();
    assert!(meta.file_type().is_symlink());
    let text = std::fs::read_to_string(tmp.join("target.json")).unwrap();
    assert!(text.contains("\"mass\""), "{text}");
    // No temporary file left beside either target.
    for dir in [&real, &d, &tmp] {
        for e in std::fs::read_dir(dir).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(
                !name.ends_with(".tmp"),
                "debris {name} in {}",
                dir.display()
            );
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn export_refuses_a_fifo_output_instead_of_hanging() {
    let tmp = tmpdir("export-fifo");
    let fifo = tmp.join("vehicle.json");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        return; // no mkfifo on this system
    }
    let out = export_json(&tmp);
    // Unblock a writer that hung on the FIFO, so that nothing is left behind.
    let _ = std::fs::remove_dir_all(&tmp);
    let out = out.expect("vbi vehicle export hung on a FIFO output");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("vehicle.json") && err.contains("FIFO"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn export_refuses_a_link_to_a_device_and_leaves_the_device_alone() {
    use std::os::unix::fs::FileTypeExt;
    let null = Path::new("/dev/null");
    if !std::fs::metadata(null).is_ok_and(|m| m.file_type().is_char_device()) {
        return;
    }
    let tmp = tmpdir("export-device");
    std::os::unix::fs::symlink(null, tmp.join("vehicle.json")).unwrap();
    let out = export_json(&tmp).expect("ends");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("vehicle.json") && err.contains("character device"),
        "{err}"
    );
    assert!(
        std::fs::metadata(null)
            .unwrap()
            .file_type()
            .is_char_device()
    );
    // The device itself as the output directory, and as the reproduction's directory.
    for args in [
        &[
            "vehicle",
            "export",
            "sa5",
            "--format",
            "npy",
            "--out",
            "/dev/null",
        ][..],
        &["reproduce", "table3", "--quiet", "--out", "/dev/null"],
    ] {
        let out = vbi().args(args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("/dev/null"), "{args:?}: {err}");
        assert!(
            std::fs::metadata(null)
                .unwrap()
                .file_type()
                .is_char_device()
        );
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn an_unwritable_output_exits_1_in_every_subcommand() {
    // The parent of each output is a regular file: not writable by anyone, root included.
    let tmp = tmpdir("unwritable");
    std::fs::write(tmp.join("file"), "").unwrap();
    let shard = tmp.join("shard.csv");
    let made = vbi()
        .args([
            "sweep",
            "--vehicle",
            "quarter-car",
            "--spans",
            "1",
            "--modes",
            "3",
            "--speed-kmh",
            "60",
            "--quiet",
            "--out",
        ])
        .arg(&shard)
        .output()
        .unwrap();
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
    let bad = |name: &str| tmp.join("file").join(name).to_str().unwrap().to_string();
    let shard = shard.to_str().unwrap().to_string();
    // (arguments, whether the message must name the output: sweep and merge report the
    // file through the sweep module's own errors)
    let quick = ["--vehicle", "quarter-car", "--spans", "1", "--modes", "3"];
    let cases: Vec<(Vec<String>, String, bool)> = vec![
        (
            ["vehicle", "export", "sa5", "--format", "npy", "--out"]
                .iter()
                .map(|s| s.to_string())
                .chain([bad("npy")])
                .collect(),
            bad("npy"),
            true,
        ),
        (
            ["vehicle", "export", "sa5", "--format", "matlab", "--out"]
                .iter()
                .map(|s| s.to_string())
                .chain([bad("m")])
                .collect(),
            bad("m"),
            true,
        ),
        (
            ["reproduce", "table3", "--quiet", "--out"]
                .iter()
                .map(|s| s.to_string())
                .chain([bad("r")])
                .collect(),
            bad("r"),
            true,
        ),
        (
            ["run"]
                .iter()
                .chain(&quick)
                .map(|s| s.to_string())
                .chain(["--history".into(), bad("h.csv")])
                .collect(),
            bad("h.csv"),
            true,
        ),
        (
            ["sweep", "--quiet", "--speed-kmh", "60"]
                .iter()
                .chain(&quick)
                .map(|s| s.to_string())
                .chain(["--out".into(), bad("s.csv")])
                .collect(),
            bad("s.csv"),
            false,
        ),
        (
            vec!["merge".into(), "--out".into(), bad("m.csv"), shard],
            bad("m.csv"),
            false,
        ),
    ];
    let mut failures = Vec::new();
    for (args, path, named) in &cases {
        let out = vbi().args(args).current_dir(&tmp).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        if out.status.code() != Some(1) || (*named && !err.contains(path.as_str())) {
            failures.push(format!(
                "vbi {}: exit {:?}, stderr {err:?}",
                args.join(" "),
                out.status.code()
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// Interrupted by a signal while it writes a history (Ctrl-C, `kill`), `vbi` removes the
/// temporary file of that output and exits 130, as a shell reports an interrupted command;
/// the output's old content is untouched, and a new file has the mode a shell's `>` would
/// give it. (Defects found by trying it: the temporary file, hundreds of MB, stayed behind for
/// good, and new outputs were 0600 whatever the umask.)
#[test]
fn an_interrupted_history_leaves_no_temporary_file() {
    let d = tmpdir("interrupted-history");
    let out = d.join("h.csv");
    std::fs::write(&out, "old\n").unwrap();
    let temporary = || {
        (std::fs::read_dir(&d).unwrap().flatten())
            .any(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
    };
    // A long history (100 spans): its file is still being written when the signal comes.
    let child = vbi()
        .args(["run", "--spans", "100", "--vehicle", "sa5", "--history"])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while !temporary() {
        assert!(t0.elapsed() < HANG, "no temporary file appeared");
        std::thread::sleep(Duration::from_millis(5));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = wait_or_kill(child, HANG).expect("the run ends on the signal");
    assert_eq!(o.status.code(), Some(130));
    assert!(!temporary(), "a temporary file was left");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old\n");

    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        let (new, shell) = (d.join("new.csv"), d.join("shell.csv"));
        std::fs::write(&shell, "x").unwrap();
        let o = vbi()
            .args(["run", "--spans", "1", "--vehicle", "sa5", "--history"])
            .arg(&new)
            .output()
            .unwrap();
        assert!(o.status.success());
        assert_eq!(mode(&new), mode(&shell));
    }
    let _ = std::fs::remove_dir_all(&d);
}
