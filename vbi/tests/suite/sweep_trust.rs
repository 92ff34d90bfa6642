//! `vbi sweep` and `vbi merge` never lose a result, never mix results and never print a wrong
//! number silently: through the real binary, killed at random moments, on a full disk, raced by
//! a second writer, on special files, resumed after the study or its files changed, merging
//! shards of several studies or too few of them, and with command lines that used to be
//! reinterpreted silently.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

use super::support::vbi;

/// A scratch directory, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!("vbi-sweep-trust-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }
    fn path(&self) -> &Path {
        &self.0
    }
    fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    /// File names in the directory, sorted.
    fn names(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A small, fast grid (about 0.15 s in the test profile): a quarter car over one 20 m span, 21
/// speeds, 5 hogs including sags, smooth and Class B with two realizations, so the sweep also
/// writes a Monte Carlo summary.
const GRID: &[&str] = &[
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
    "40:120:4",
    // `=`: a value that starts with `-` also parsed this way before `--hog-mm -20` did.
    "--hog-mm=-20:20:10",
    "--roughness",
    "none,B",
    "--realizations",
    "2",
    "--threads",
    "2",
    "--quiet",
];

fn grid(out: &str, extra: &[&str]) -> Vec<String> {
    GRID.iter()
        .chain(extra)
        .map(|s| s.to_string())
        .chain(["--out".to_string(), out.to_string()])
        .collect()
}

/// `args` with the value of `flag` replaced by `value`.
fn with(mut args: Vec<String>, flag: &str, value: &str) -> Vec<String> {
    let i = args.iter().position(|a| a == flag).expect("flag") + 1;
    args[i] = value.to_string();
    args
}

fn run(args: &[String], dir: &Path) -> Output {
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    vbi(&a, dir)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        stderr(o)
    );
}

fn refused(o: &Output, code: i32, expect: &str) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "stderr: {e}");
    assert!(e.contains(expect), "`{expect}` not in: {e}");
    assert!(!e.contains("panicked"), "{e}");
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

/// The reference: the grid in one uninterrupted run.
fn reference(d: &Scratch) -> (String, String) {
    ok(&run(&grid("ref.csv", &[]), d.path()));
    let r = (read(&d.join("ref.csv")), read(&d.join("ref.summary.csv")));
    std::fs::remove_file(d.join("ref.csv")).unwrap();
    std::fs::remove_file(d.join("ref.summary.csv")).unwrap();
    r
}

/// SplitMix64: seeded, so a failure can be replayed.
fn next(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Killed with SIGKILL at 20 random moments (start-up, mid-append, the final sorted rewrite,
/// the summary) and resumed each time: every run that gets to its end leaves the file and
/// summary of an uninterrupted run byte for byte, and no temporary file. Reproduces: a kill
/// during the rewrite left `X.csv.tmp` for ever.
#[test]
fn killed_at_random_moments_and_resumed_equals_an_uninterrupted_run() {
    let d = Scratch::new("kill");
    let t0 = std::time::Instant::now();
    let (want, want_summary) = reference(&d);
    // Kill delays are drawn over the length of a whole run (not a timing assertion: it only
    // scales the moments to the machine's speed).
    let whole = t0.elapsed().as_micros() as u64 + 1;
    let args = grid("k.csv", &[]);
    let mut seed = 0x5EED_u64;
    let (mut killed, mut finished) = (0, 0);
    for _ in 0..60 {
        if killed == 20 {
            break;
        }
        let delay = Duration::from_micros(next(&mut seed) % whole);
        let mut child = Command::new(env!("CARGO_BIN_EXE_vbi"))
            .args(&args)
            .current_dir(d.path())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(delay);
        let ran_out = child.try_wait().unwrap().is_some();
        if !ran_out {
            child.kill().unwrap();
        }
        let status = child.wait().unwrap();
        let mut e = String::new();
        child.stderr.take().unwrap().read_to_string(&mut e).unwrap();
        assert!(!e.contains("panicked") && !e.contains("error"), "{e}");
        if ran_out || status.success() {
            // It got to the end, after any number of kills: the fresh run's files. Start
            // again from nothing, so that the next kills land in a run with work to do.
            assert!(status.success(), "{e}");
            assert_eq!(
                read(&d.join("k.csv")),
                want,
                "resumed file differs from a fresh run"
            );
            assert_eq!(read(&d.join("k.summary.csv")), want_summary);
            assert_eq!(d.names(), ["k.csv", "k.summary.csv"], "debris left behind");
            std::fs::remove_file(d.join("k.csv")).unwrap();
            std::fs::remove_file(d.join("k.summary.csv")).unwrap();
            finished += 1;
            continue;
        }
        killed += 1;
        // Whatever the moment, the file is a sweep file or not yet there.
        if let Ok(t) = std::fs::read_to_string(d.join("k.csv")) {
            assert!(
                t.is_empty() || t.starts_with("case,case_id,"),
                "after a kill: {}",
                &t[..t.len().min(80)]
            );
        }
    }
    assert_eq!(killed, 20, "{finished} runs finished before their kill");
    let o = run(&args, d.path());
    ok(&o);
    assert_eq!(
        read(&d.join("k.csv")),
        want,
        "resumed file differs from a fresh run"
    );
    assert_eq!(read(&d.join("k.summary.csv")), want_summary);
    assert_eq!(d.names(), ["k.csv", "k.summary.csv"], "debris left behind");
}

/// A full disk (RLIMIT_FSIZE, with SIGXFSZ ignored so that the write fails with EFBIG as on
/// ENOSPC): exit 1, the file keeps its previous rows and only whole rows, no temporary file
/// is left; a rewrite that cannot be completed leaves the previous file as it was. Reproduces:
/// `X.csv.tmp` debris that kept the disk full, and a half row left under the final name.
#[test]
fn a_full_disk_leaves_no_debris_and_the_previous_file_intact() {
    let d = Scratch::new("full");
    let (want, _) = reference(&d);
    let header_and_some: String = want.split_inclusive('\n').take(40).collect();
    let p = d.join("f.csv");
    std::fs::write(&p, &header_and_some).unwrap();
    // 16 KiB: more than the 40 rows kept (about 11 KiB), far less than the whole file.
    assert!(header_and_some.len() < 16 * 1024 && want.len() > 64 * 1024);
    let limited = |args: &[String]| {
        let cmd = format!(
            "trap '' XFSZ; ulimit -f 16; exec \"$0\" {}",
            args.iter()
                .map(|a| format!("'{a}'"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        Command::new("bash")
            .arg("-c")
            .arg(cmd)
            .arg(env!("CARGO_BIN_EXE_vbi"))
            .current_dir(d.path())
            .output()
            .unwrap()
    };
    let args = grid("f.csv", &[]);
    let o = limited(&args);
    refused(&o, 1, "cannot write `f.csv`");
    let t = read(&p);
    assert!(t.starts_with(&header_and_some), "previous rows lost");
    assert!(t.ends_with('\n'), "half a row left");
    assert!(t.len() <= 16 * 1024);
    for row in t.lines().skip(40) {
        let id = row.split(',').nth(1).unwrap();
        assert!(
            want.lines().any(|w| w == row),
            "row of case {id} is not a row of the fresh run"
        );
    }
    assert_eq!(d.names(), ["f.csv"], "debris left behind");

    // A file that must be rewritten (a corrupted row) larger than the limit: the rewrite
    // fails and the previous file stays as it was.
    let mut bad = want.clone();
    bad.push_str(&want.lines().nth(1).unwrap().replacen(",0.", ",x.", 1));
    bad.push('\n');
    std::fs::write(&p, &bad).unwrap();
    refused(&limited(&args), 1, "cannot write `f.csv`");
    assert_eq!(read(&p), bad, "the previous file changed");
    assert_eq!(d.names(), ["f.csv"], "debris left behind");

    // With room again, the resume completes to the fresh run's file.
    ok(&run(&args, d.path()));
    assert_eq!(read(&p), want);
}

/// Two sweeps on one file: the second is refused (exit 1, the message says why) while the
/// first runs, also through a symbolic link, and the first's file is complete. Reproduces: the
/// second rewrote the file while the first appended to the deleted copy and reported success.
#[test]
fn a_second_sweep_on_the_same_file_is_refused() {
    let d = Scratch::new("race");
    let (want, _) = reference(&d);
    // Deterministic: this test holds the lock as a running sweep does.
    let p = d.join("c.csv");
    std::fs::write(&p, "").unwrap();
    let held = std::fs::File::open(&p).unwrap();
    held.try_lock().unwrap();
    refused(
        &run(&grid("c.csv", &[]), d.path()),
        1,
        "being written by another sweep",
    );
    std::os::unix::fs::symlink("c.csv", d.join("link.csv")).unwrap();
    refused(
        &run(&grid("link.csv", &[]), d.path()),
        1,
        "being written by another sweep",
    );
    drop(held);

    // Two real sweeps: the second starts once the first has written its header.
    let mut first = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(with(grid("c.csv", &[]), "--threads", "1"))
        .current_dir(d.path())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    while !read(&p).starts_with("case,") {
        if let Some(status) = first.try_wait().unwrap() {
            let mut e = String::new();
            first.stderr.take().unwrap().read_to_string(&mut e).unwrap();
            panic!("the first sweep ended ({status}) before writing its header: {e}");
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    let second = run(&grid("c.csv", &[]), d.path());
    let status = first.wait().unwrap();
    assert!(status.success());
    refused(&second, 1, "being written by another sweep");
    assert_eq!(read(&p), want, "the first sweep's file is not complete");
}

/// `--out` through a symbolic link writes the link's target and keeps the link; a device or a
/// FIFO is refused (exit 1) without blocking or replacing it; merge refuses a FIFO input
/// (exit 2) and `/dev/full` as output.
#[test]
fn output_through_links_and_special_files() {
    let d = Scratch::new("special");
    let with_out = |out: &str| with(grid(out, &[]), "--speed-kmh", "60");
    std::os::unix::fs::symlink("real.csv", d.join("link.csv")).unwrap();
    ok(&run(&with_out("link.csv"), d.path()));
    ok(&run(&with_out("plain.csv"), d.path()));
    assert!(
        std::fs::symlink_metadata(d.join("link.csv"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(read(&d.join("real.csv")), read(&d.join("plain.csv")));

    refused(
        &run(&with_out("/dev/full"), d.path()),
        1,
        "not a regular file",
    );
    let fifo = d.join("fifo.csv");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    refused(&run(&with_out("fifo.csv"), d.path()), 1, "a FIFO");
    refused(
        &vbi(&["merge", "--out", "m.csv", "fifo.csv"], d.path()),
        2,
        "a FIFO",
    );
    refused(
        &vbi(&["merge", "--out", "/dev/full", "plain.csv"], d.path()),
        1,
        "not a regular file",
    );
}

/// A changed study does not delete the rows already in the file: it is refused, the file kept,
/// and the message names `--discard-stale`; with it, the sweep drops them and gives the fresh
/// run's file. Adding speeds at the front of an axis renumbers the kept rows: the file equals
/// a fresh run. Reproduces: "0 resumed" and the rows silently deleted; duplicate case numbers.
#[test]
fn a_changed_study_is_refused_and_a_grown_one_renumbered() {
    let d = Scratch::new("stale");
    let (want, _) = reference(&d);
    let base =
        |speeds: &str, out: &str, extra: &[&str]| with(grid(out, extra), "--speed-kmh", speeds);
    // Speeds 48..120 first, then 40..120: the second resumes every case of the first (19
    // speeds of 15 cases) and computes the two new speeds.
    ok(&run(&base("48:120:4", "g.csv", &[]), d.path()));
    let o = run(&base("40:120:4", "g.csv", &[]), d.path());
    ok(&o);
    assert!(
        stderr(&o).contains("(285 resumed, 30 computed"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&d.join("g.csv")), want);

    // Another grid on the same file: refused, file untouched.
    let before = read(&d.join("g.csv"));
    let o = run(&base("130,140", "g.csv", &[]), d.path());
    refused(&o, 2, "--discard-stale");
    assert_eq!(read(&d.join("g.csv")), before);
    // Explicitly: the old rows go, and the file is what a fresh run of the new grid gives.
    ok(&run(
        &base("130,140", "g.csv", &["--discard-stale"]),
        d.path(),
    ));
    ok(&run(&base("130,140", "h.csv", &[]), d.path()));
    assert_eq!(read(&d.join("g.csv")), read(&d.join("h.csv")));
}

/// The identity of a case hashes the content of the vehicle file, not its path: editing the
/// vehicle and resuming refuses the old rows instead of keeping them as if computed with the
/// new vehicle. The same for a hog table, whose rows say `hog_csv` and leave `hog_mm` empty
/// instead of reporting L/400.
#[test]
fn an_edited_vehicle_or_hog_table_is_not_resumed() {
    let d = Scratch::new("content");
    let ron = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../vehicles/ron/quarter-car.ron"),
    )
    .unwrap();
    std::fs::write(d.join("car.ron"), &ron).unwrap();
    let args: Vec<String> = [
        "sweep",
        "--vehicle",
        "car.ron",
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
        "v.csv",
    ]
    .map(String::from)
    .to_vec();
    ok(&run(&args, d.path()));
    let old = read(&d.join("v.csv"));
    assert!(ron.contains("\"m_s\": 250.0"));
    std::fs::write(
        d.join("car.ron"),
        ron.replace("\"m_s\": 250.0", "\"m_s\": 400.0"),
    )
    .unwrap();
    refused(&run(&args, d.path()), 2, "--discard-stale");
    assert_eq!(read(&d.join("v.csv")), old);
    let mut fresh = args.clone();
    *fresh.last_mut().unwrap() = "w.csv".into();
    ok(&run(&fresh, d.path()));
    assert_ne!(
        read(&d.join("w.csv")),
        old,
        "a heavier body changes the numbers"
    );

    // A hog table in the base scenario.
    std::fs::write(d.join("hog.csv"), "x_m,elevation_m\n0,0\n10,0.01\n20,0\n").unwrap();
    std::fs::write(
        d.join("base.ron"),
        "(vehicle: \"quarter-car\", hog_csv: Some(\"hog.csv\"))",
    )
    .unwrap();
    let args: Vec<String> = [
        "sweep",
        "--scenario",
        "base.ron",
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
        "t.csv",
    ]
    .map(String::from)
    .to_vec();
    ok(&run(&args, d.path()));
    let t = vbi_solver::study::sweep::SweepTable::read(&d.join("t.csv")).unwrap();
    let (h, c) = (t.col("hog_mm").unwrap(), t.col("hog_csv").unwrap());
    assert!(
        t.rows.iter().all(|r| r[h].is_empty() && r[c] == "hog.csv"),
        "{:?}",
        t.rows
    );
    std::fs::write(d.join("hog.csv"), "x_m,elevation_m\n0,0\n10,0.02\n20,0\n").unwrap();
    refused(&run(&args, d.path()), 2, "--discard-stale");
    // And a hog axis with a table is refused: the table would win silently.
    let mut axis = args.clone();
    axis.extend(["--hog-mm".into(), "10".into()]);
    refused(&run(&axis, d.path()), 2, "hog_csv");
}

/// The same for a vehicle of a traffic given by its own file (the scenario names it in
/// `traffic`, not in `vehicle`): editing it and resuming refuses the old rows. (Before, the
/// rows of the lighter car were resumed as the heavier one's: DAF 1.0575 kept against 1.0030.)
#[test]
fn an_edited_traffic_vehicle_is_not_resumed() {
    let d = Scratch::new("traffic-content");
    let ron = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../vehicles/ron/quarter-car.ron"),
    )
    .unwrap();
    std::fs::write(d.join("car.ron"), &ron).unwrap();
    std::fs::write(
        d.join("base.ron"),
        "(spans: 1, span_length_m: 20.0, modes: 3, static_loads: Equilibrium, traffic: Some([\
         (vehicle: \"car.ron\", start_m: 0.0, speed_kmh: 60.0), \
         (vehicle: \"quarter-car\", start_m: -10.0, speed_kmh: 60.0)]))",
    )
    .unwrap();
    let args: Vec<String> = [
        "sweep",
        "--scenario",
        "base.ron",
        "--hog-mm",
        "0,10",
        "--quiet",
        "--out",
        "v.csv",
    ]
    .map(String::from)
    .to_vec();
    ok(&run(&args, d.path()));
    let old = read(&d.join("v.csv"));
    assert!(ron.contains("\"m_s\": 250.0"));
    std::fs::write(
        d.join("car.ron"),
        ron.replace("\"m_s\": 250.0", "\"m_s\": 400.0"),
    )
    .unwrap();
    refused(&run(&args, d.path()), 2, "--discard-stale");
    assert_eq!(read(&d.join("v.csv")), old);
    let mut fresh = args.clone();
    *fresh.last_mut().unwrap() = "w.csv".into();
    ok(&run(&fresh, d.path()));
    assert_ne!(
        read(&d.join("w.csv")),
        old,
        "a heavier body changes the numbers"
    );
}

/// A corrupted value in a resumed file (a result that is not a number, an input column that
/// no longer matches its case) is not kept as a finished case: the case is computed again, a
/// warning says so, and the file equals the fresh run.
#[test]
fn corrupted_rows_are_computed_again() {
    let d = Scratch::new("corrupt");
    let (want, _) = reference(&d);
    let mut lines: Vec<String> = want.lines().map(String::from).collect();
    // Row 3: a result cut to garbage; row 7: its speed edited (80 -> 81 km/h).
    let f: Vec<&str> = lines[3].split(',').collect();
    let daf = f[22].to_string();
    lines[3] = lines[3].replacen(&format!(",{daf},"), ",0.9x7,", 1);
    let mut g: Vec<String> = lines[7].split(',').map(String::from).collect();
    g[10] = "81".into();
    lines[7] = g.join(",");
    std::fs::write(d.join("r.csv"), lines.join("\n") + "\n").unwrap();
    let o = run(&grid("r.csv", &[]), d.path());
    ok(&o);
    assert!(
        stderr(&o).contains("2 rows were not valid"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&d.join("r.csv")), want);
}

/// `vbi merge` refuses shards of different studies and an incomplete set (exit 2, naming the
/// missing cases), writes an incomplete one only when asked, and joins a complete set to the
/// file of one run. Reproduces: both accepted with exit 0.
#[test]
fn merge_checks_the_study_and_names_missing_cases() {
    let d = Scratch::new("merge");
    let (want, want_summary) = reference(&d);
    for k in 1..=3 {
        let shard = format!("{k}/3");
        ok(&run(
            &grid(&format!("s{k}.csv"), &["--shard", &shard]),
            d.path(),
        ));
    }
    let m = |args: &[&str]| vbi(&[&["merge", "--out", "m.csv"], args].concat(), d.path());
    // Shard 3 holds groups 2, 5, 8...; group g of the smooth road is speed g, 5 hogs.
    refused(
        &m(&["s1.csv", "s2.csv"]),
        2,
        "missing or failed (cases 10, 11, 12, 13, 14, 25,",
    );
    assert!(!d.join("m.csv").exists());
    let o = m(&["--allow-incomplete", "s1.csv", "s2.csv"]);
    ok(&o);
    assert!(stderr(&o).contains("incomplete"), "{}", stderr(&o));
    ok(&m(&["s1.csv", "s2.csv", "s3.csv"]));
    assert_eq!(read(&d.join("m.csv")), want);
    assert_eq!(read(&d.join("m.summary.csv")), want_summary);
    // A shard of another study (one more speed) is refused.
    let other = with(
        grid("o.csv", &["--shard", "3/3"]),
        "--speed-kmh",
        "40:124:4",
    );
    ok(&run(&other, d.path()));
    refused(&m(&["s1.csv", "s2.csv", "o.csv"]), 2, "different studies");
}

/// Command lines that were reinterpreted silently are refused with exit 2 and a message that
/// names the option; a negative hog (a sag) parses.
#[test]
fn conflicting_repeated_and_non_integer_axes_are_refused() {
    let d = Scratch::new("flags");
    let dry = |extra: &[&str]| {
        vbi(
            &[&["sweep", "--dry-run", "--out", "x.csv"], extra].concat(),
            d.path(),
        )
    };
    refused(
        &dry(&["--hog-mm", "10", "--hog-l400", "1"]),
        2,
        "--hog-l400",
    );
    refused(&dry(&["--speed-kmh", "80,80"]), 2, "speed_kmh");
    refused(&dry(&["--spans", "1.6"]), 2, "--spans");
    refused(
        &dry(&["--roughness", "B", "--realizations", "1000000000000"]),
        2,
        "split it",
    );
    refused(
        &vbi(
            &["sweep", "--threads", "100000", "--out", "x.csv"],
            d.path(),
        ),
        2,
        "--threads 100000",
    );
    refused(&dry(&["--platoon", "1.5", "--gap-m", "5"]), 2, "--platoon");
    refused(&dry(&["--platoon", "2"]), 2, "gap_m");
    let o = dry(&["--platoon", "1,2,4", "--gap-m", "5,20"]);
    ok(&o);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("platoon: [") && text.contains("// 6 cases"),
        "{text}"
    );
    let o = dry(&["--hog-mm", "-10,0"]);
    ok(&o);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("-10.0") && text.contains("// 2 cases"),
        "{text}"
    );
    assert!(!d.join("x.csv").exists(), "a dry run writes nothing");
}

/// `vbi sweep --dry-run | head`: a closed pipe is not a panic.
#[test]
fn dry_run_into_a_closed_pipe_does_not_panic() {
    let d = Scratch::new("pipe");
    let mut child = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args([
            "sweep",
            "--dry-run",
            "--speed-kmh",
            "20:140:0.01",
            "--out",
            "x.csv",
        ])
        .current_dir(d.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let mut e = String::new();
    child.stderr.take().unwrap().read_to_string(&mut e).unwrap();
    let status = child.wait().unwrap();
    assert!(!e.contains("panicked"), "{e}");
    assert_ne!(status.code(), Some(101), "{e}");
}

#[test]
fn keep_going_records_a_failed_case_through_the_binary_and_a_resume_retries_it() {
    // 500 km/h is beyond what one retained mode resolves (367.5 km/h on 28 m: L f_1), so that
    // case fails while 80 km/h runs. Without `--keep-going` the first failure ends the sweep
    // (exit 3); with it, the failed case is a row with its reason, the sweep goes on, and exits
    // 3 at the end; a second run retries the failed case only.
    let d = Scratch::new("keep-going");
    let args = |keep: bool| {
        let mut a = vec![
            "sweep",
            "--vehicle",
            "sa5",
            "--spans",
            "1",
            "--modes",
            "1",
            "--speed-kmh",
            "80,500",
            "--out",
            "s.csv",
            "--quiet",
        ];
        if keep {
            a.push("--keep-going");
        }
        a
    };
    let out = vbi(&args(false), d.path());
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = vbi(&args(true), d.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(err.contains("1 failed"), "{err}");
    let text = std::fs::read_to_string(d.join("s.csv")).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{text}");
    let failed: Vec<&&str> = rows.iter().filter(|r| r.contains("too fast")).collect();
    assert_eq!(failed.len(), 1, "{text}");
    assert!(failed[0].contains(",500,"), "{text}");
    let out = vbi(&args(true), d.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(err.contains("1 resumed, 0 computed, 1 failed"), "{err}");
}

/// A case on which a glued tyre lifts off is not printed plainly: its rows name the tyres
/// (`lift_off`) and `vbi sweep` counts such cases on stderr. A row whose flag was cleared
/// while its force ratio says the tyre pulled on the road is not trusted on resume, and a
/// file of the version before these columns is refused naming them. Reproduces: the DAFs of
/// `sa5` on a Class D road at 140 km/h (tyres pulling with up to 1.7 times their static load)
/// were written like any other, with no column or message to tell.
#[test]
fn a_sweep_whose_tyres_lift_off_flags_those_cases() {
    let d = Scratch::new("lift-off");
    let args: Vec<String> = [
        "sweep",
        "--vehicle",
        "sa5",
        "--spans",
        "1",
        "--span-length-m",
        "16",
        "--speed-kmh",
        "60,140",
        "--roughness",
        "none,D",
        "--quiet",
        "--out",
        "l.csv",
    ]
    .map(String::from)
    .to_vec();
    let o = run(&args, d.path());
    ok(&o);
    assert!(
        stderr(&o).contains("on 2 cases a tyre lifted off the road"),
        "{}",
        stderr(&o)
    );
    let want = read(&d.join("l.csv"));
    let t: Vec<Vec<&str>> = want.lines().map(|l| l.split(',').collect()).collect();
    let col = |n: &str| t[0].iter().position(|h| *h == n).unwrap();
    let (rough, ratio, lift) = (
        col("roughness"),
        col("min_tyre_force_ratio"),
        col("lift_off"),
    );
    for r in &t[1..] {
        let pulled = r[ratio].parse::<f64>().unwrap() < 0.0;
        assert_eq!(pulled, r[rough] == "D", "{r:?}");
        assert_eq!(!r[lift].is_empty(), pulled, "{r:?}");
    }
    // The flag of a lifted case cleared: the row is not valid, its case runs again.
    let mut lines: Vec<String> = want.lines().map(String::from).collect();
    let i = (1..lines.len()).find(|&i| !t[i][lift].is_empty()).unwrap();
    let mut f: Vec<&str> = lines[i].split(',').collect();
    f[lift] = "";
    lines[i] = f.join(",");
    std::fs::write(d.join("l.csv"), lines.join("\n") + "\n").unwrap();
    let o = run(&args, d.path());
    ok(&o);
    assert!(
        stderr(&o).contains("1 rows were not valid"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&d.join("l.csv")), want);
    // The file of the version before the tyre-force and step-check columns: refused, naming
    // them.
    let old: Vec<String> = want
        .lines()
        .map(|l| l.rsplitn(4, ',').nth(3).unwrap().to_string())
        .collect();
    std::fs::write(d.join("l.csv"), old.join("\n") + "\n").unwrap();
    refused(
        &run(&args, d.path()),
        2,
        "without the tyre-force and step-check columns",
    );
    // `--check-step` checks every case's step as `vbi run` does: the smooth road's default
    // steps pass, the Class D road's fail and are halved until two steps agree, so that every
    // row passes, no warning is due, and the rough rows ran at a smaller step than without
    // the check (the smooth ones at the same).
    let checked = [
        &args[..args.len() - 1],
        &["c.csv".to_string(), "--check-step".into()],
    ]
    .concat();
    let o = run(&checked, d.path());
    ok(&o);
    assert!(
        !stderr(&o).contains("the step check moved"),
        "{}",
        stderr(&o)
    );
    let text = read(&d.join("c.csv"));
    let (step, dt) = (col("step_daf_change"), col("dt_s"));
    let mut halved = 0;
    for (l, plain) in text.lines().skip(1).zip(&t[1..]) {
        let f: Vec<&str> = l.split(',').collect();
        let x: f64 = f[step].parse().unwrap();
        assert!((0.0..=0.005).contains(&x), "{l}");
        let (ours, theirs): (f64, f64) = (f[dt].parse().unwrap(), plain[dt].parse().unwrap());
        if f[rough] == "none" {
            assert_eq!(ours, theirs, "{l}");
        } else {
            assert!(ours <= theirs, "{l}");
            halved += usize::from(ours < theirs);
        }
    }
    assert!(halved > 0, "no rough case needed a finer step");
}
