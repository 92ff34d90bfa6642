//! The sweep file as the journal of a run: held by one sweep at a time (an advisory lock),
//! read back with every row validated to find what an interrupted run finished, appended to
//! group by group, and replaced atomically.
//!
//! The lock is `std::fs::File::try_lock` (an `flock` on Unix) on the file itself, so no lock
//! file is left behind. A replacement is a new inode: the sweep locks the temporary file before
//! it renames it over the target, and a sweep that opened the old inode finds, once it has the
//! lock, that the path no longer names it and opens the new one, which is locked.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fs::File;
use std::io::{Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use super::SweepError;
use super::table::{
    CASE, CASE_ID, COLUMNS, CONTACT, DECK, DT, ERROR, HEADER, LIFT_OFF, RESULTS, SHARING, SPAN,
    STEP, STUDY_CASES, STUDY_ID, StudyMark, TORSION, TRAFFIC, TYRE_RATIO, deck_inputs,
    has_deck_results, header_mismatch, inputs, traffic_inputs,
};
use crate::files::{self, AtomicFile, FileError};
use crate::study::Case;

/// The sweep file, locked for this sweep.
pub(super) struct Journal {
    /// The file as the user gave it.
    path: PathBuf,
    /// The regular file it designates.
    target: PathBuf,
    /// The open, locked file at `target`.
    file: File,
    /// Bytes of whole rows: a failed append is cut back to this.
    len: u64,
}

#[cfg(unix)]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    (a.dev(), a.ino()) == (b.dev(), b.ino())
}

#[cfg(not(unix))]
fn same_file(_: &std::fs::Metadata, _: &std::fs::Metadata) -> bool {
    true
}

/// Open `path`'s regular file (creating it empty if `create`) and lock it: `None` when it is
/// missing and not to be created. Refuses a file another program holds, and special files
/// (see [`files::output_target`]). A file replaced between the open and the lock (a rename
/// by the writer that held it) is opened again, so the lock is always on what the path names.
fn lock(path: &Path, create: bool) -> Result<Option<(File, PathBuf)>, SweepError> {
    let target = files::output_target(path)?;
    let write_err = |source| FileError::Write {
        path: path.to_path_buf(),
        source,
    };
    for _ in 0..100 {
        let file = match std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(create)
            .truncate(false)
            .open(&target)
        {
            Ok(f) => f,
            Err(e) if !create && e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(write_err(e).into()),
        };
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(SweepError::Busy {
                    path: path.display().to_string(),
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(write_err(e).into()),
        }
        // Replaced between our open and our lock: open what the path names now.
        let here = file.metadata().map_err(write_err)?;
        match std::fs::metadata(&target) {
            Ok(now) if same_file(&here, &now) => {}
            _ => continue,
        }
        if !here.is_file() {
            return Err(FileError::NotRegularOutput {
                path: path.to_path_buf(),
                kind: "not a regular file",
            }
            .into());
        }
        return Ok(Some((file, target)));
    }
    Err(write_err(std::io::Error::other(
        "the file keeps being replaced by another program",
    ))
    .into())
}

/// Write `text` to a new temporary file beside `path`, locked, and rename it over `path`:
/// the new file is held from the moment it has the name, so a sweep that waited for the old
/// one's lock finds the path replaced and the new file locked. Returns the new file, open and
/// locked.
fn replace_locked(path: &Path, text: &str) -> Result<File, SweepError> {
    let mut tmp = AtomicFile::create(path)?;
    let error = |source| -> SweepError {
        FileError::Write {
            path: path.to_path_buf(),
            source,
        }
        .into()
    };
    tmp.file().try_lock().map_err(|e| match e {
        std::fs::TryLockError::Error(e) => error(e),
        std::fs::TryLockError::WouldBlock => error(std::io::Error::other(
            "a new temporary file is locked by another program",
        )),
    })?;
    tmp.write_all(text.as_bytes()).map_err(|e| tmp.error(e))?;
    Ok(tmp.commit_keep()?)
}

/// A sweep file held by a writer that replaces it whole (a merge): its lock, taken as a sweep
/// takes it, so that a sweep writing the file is refused rather than written over, and none
/// starts until the new file is in place. A missing file is not created (there is no lock to
/// take); the new one is locked from the moment it has the name.
pub(super) struct Held {
    _lock: Option<File>,
}

impl Held {
    /// Hold `path` (see [`Held`]).
    pub(super) fn take(path: &Path) -> Result<Held, SweepError> {
        Ok(Held {
            _lock: lock(path, false)?.map(|(f, _)| f),
        })
    }

    /// Replace the file by `text` atomically; the old lock is released only once the new
    /// file, locked, has the name.
    pub(super) fn replace(self, path: &Path, text: &str) -> Result<(), SweepError> {
        let new = replace_locked(path, text)?;
        drop((self, new));
        Ok(())
    }
}

impl Journal {
    /// Open (creating it empty if missing) and lock `path`, and read what it holds. Refuses
    /// a file another sweep holds, and special files (see [`files::output_target`]).
    pub(super) fn open(path: &Path) -> Result<(Journal, String), SweepError> {
        let (file, target) = lock(path, true)?.expect("a created file is there");
        remove_debris(&target);
        let text = files::read_text(&target, "sweep file", super::MAX_SWEEP_FILE_BYTES)?;
        let mut j = Journal {
            path: path.to_path_buf(),
            target,
            file,
            len: 0,
        };
        // The file's own length (the text lacks a byte-order mark the file may start with).
        j.len = j.file.seek(SeekFrom::End(0)).map_err(|e| j.error(e))?;
        Ok((j, text))
    }

    fn error(&self, source: std::io::Error) -> SweepError {
        FileError::Write {
            path: self.path.clone(),
            source,
        }
        .into()
    }

    /// Replace the whole file by `text` atomically, keeping the lock (on the new file).
    pub(super) fn replace(&mut self, text: &str) -> Result<(), SweepError> {
        // The old file (and its lock) is released only once the new one is in place.
        self.file = replace_locked(&self.path, text)?;
        self.len = text.len() as u64;
        Ok(())
    }

    /// Append whole rows with one write. On failure (a full disk) the file is cut back to its
    /// last whole row, so no half row is left behind.
    pub(super) fn append(&mut self, text: &str) -> Result<(), SweepError> {
        match self.file.write_all(text.as_bytes()) {
            Ok(()) => {
                self.len += text.len() as u64;
                Ok(())
            }
            Err(e) => {
                let _ = self.file.set_len(self.len);
                let _ = self.file.seek(SeekFrom::Start(self.len));
                Err(self.error(e))
            }
        }
    }

    /// Flush what was appended to the disk.
    pub(super) fn sync(&mut self) -> Result<(), SweepError> {
        self.file.sync_data().map_err(|e| self.error(e))
    }

    /// The whole file as it is now.
    pub(super) fn text(&self) -> Result<String, SweepError> {
        Ok(files::read_text(
            &self.target,
            "sweep file",
            super::MAX_SWEEP_FILE_BYTES,
        )?)
    }
}

/// Remove the temporary files a killed sweep of `target` left behind (`kill -9` during an
/// atomic rewrite): `.NAME.XXXXXX.tmp` beside the file and its summary. Called with the lock
/// held, so no live sweep of this file is writing them.
fn remove_debris(target: &Path) {
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let names: Vec<String> = [target.to_path_buf(), super::summary_path(target)]
        .iter()
        .filter_map(|p| p.file_name().map(|n| format!(".{}.", n.to_string_lossy())))
        .collect();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let ours = names.iter().any(|p| {
            name.strip_prefix(p.as_str())
                .and_then(|rest| rest.strip_suffix(".tmp"))
                .is_some_and(|mid| !mid.is_empty() && mid.chars().all(char::is_alphanumeric))
        });
        if ours && e.file_type().is_ok_and(|t| t.is_file()) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// What an existing sweep file holds for this study.
#[derive(Debug, Default)]
pub(super) struct Resume {
    /// Identities of the cases whose every span row is there and valid.
    pub done: HashSet<String>,
    /// The header and the rows of `done`, renumbered to the study's grid.
    pub kept: String,
    /// Rows of cases the study does not define.
    pub foreign: usize,
    /// Their identities, each with its number of rows.
    pub foreign_ids: HashMap<String, usize>,
    /// Whole rows of the study's cases that are not valid (corrupted): their cases run again.
    pub rejected: usize,
    /// Cases recorded as failed: they run again.
    pub failed: usize,
}

/// Whether the load-sharing columns of a row hold what a sweep writes: nothing where it does
/// not measure (`asked` false, or a failed case), else nothing (a vehicle without groups) or
/// two finite numbers and the groups.
fn sharing_ok(f: &[&str], asked: bool) -> bool {
    let s = &f[SHARING];
    let finite = |x: &str| x.parse::<f64>().is_ok_and(f64::is_finite);
    s.iter().all(|x| x.is_empty())
        || (asked && f[ERROR].is_empty() && finite(s[0]) && finite(s[1]) && !s[2].is_empty())
}

/// Why a row of a case of the study cannot be trusted (a study that measures load sharing if
/// `sharing`, that checks the step if `step`).
pub(super) fn check(f: &[&str], case: &Case, sharing: bool, step: bool) -> Result<usize, String> {
    let nspans = case.scenario.lengths().len();
    let k: usize = f[SPAN]
        .parse()
        .ok()
        .filter(|k| (1..=nspans).contains(k))
        .ok_or("span")?;
    let want = inputs(case, k, None);
    for (i, (a, b)) in want.iter().zip(f).enumerate() {
        if i != CASE && i != DT && a != b {
            let name = HEADER.split(',').nth(i).unwrap_or("?");
            return Err(format!("column `{name}`"));
        }
    }
    if traffic_inputs(case)
        .iter()
        .zip(&f[TRAFFIC])
        .any(|(a, b)| a != b)
    {
        return Err("a traffic column".into());
    }
    if deck_inputs(case).iter().zip(&f[DECK]).any(|(a, b)| a != b) {
        return Err("a deck column".into());
    }
    if !sharing_ok(f, sharing) {
        return Err("a load-sharing column".into());
    }
    // Torsional results: only where the case has them, and then numbers (an edge girder's
    // column may be empty where the deck has no girders, a twist's where it does not twist).
    let deck = has_deck_results(&case.scenario) && f[ERROR].is_empty();
    let number = |x: &str| x.parse::<f64>().is_ok_and(|v| !v.is_nan());
    if !f[TORSION]
        .iter()
        .all(|x| x.is_empty() || (deck && number(x)))
    {
        return Err("a torsion column".into());
    }
    if f[ERROR].is_empty() {
        let finite = |s: &str| s.parse::<f64>().is_ok_and(f64::is_finite);
        let dt_ok = f[DT].parse::<f64>().is_ok_and(|d| d.is_finite() && d > 0.0);
        if !dt_ok || !f[RESULTS].iter().all(|s| finite(s)) {
            return Err("a result".into());
        }
        // The least tyre force ratio: a number (empty only for a vehicle without loaded
        // tyres), and a glued tyre that fell below zero is named.
        let ratio = f[TYRE_RATIO];
        let named = !f[LIFT_OFF].is_empty();
        if !(ratio.is_empty() || finite(ratio))
            || (ratio.parse::<f64>().is_ok_and(|r| r < 0.0) && !named)
        {
            return Err("a tyre-force column".into());
        }
        // A change where the study checks the step, nothing where it does not.
        let step_ok = if step {
            f[STEP]
                .parse::<f64>()
                .is_ok_and(|x| x.is_finite() && x >= 0.0)
        } else {
            f[STEP].is_empty()
        };
        if !step_ok {
            return Err("the step-check column".into());
        }
    } else if !(f[RESULTS].iter().chain(&f[CONTACT]))
        .chain([&f[STEP]])
        .all(|s| s.is_empty())
    {
        return Err("a failed case with results".into());
    }
    Ok(k)
}

/// Read what `text` (the file at `path`) holds for the cases `want` (identity -> case) of the
/// study `mark` (which measures load sharing if `sharing`, checks the step if `step`). A last line without its newline
/// is the tail of an interrupted write and is dropped; every whole row is validated against
/// its case before it is trusted.
pub(super) fn resume(
    path: &Path,
    text: &str,
    want: &HashMap<String, &Case>,
    mark: &StudyMark,
    sharing: bool,
    step: bool,
) -> Result<Resume, SweepError> {
    let mut out = Resume {
        kept: format!("{HEADER}\n"),
        ..Resume::default()
    };
    let mut lines = text.split_inclusive('\n');
    let head = lines.next().unwrap_or("");
    if head.trim_end() != HEADER {
        if !head.ends_with('\n') && HEADER.starts_with(head) {
            return Ok(out);
        }
        return Err(SweepError::Format {
            path: path.display().to_string(),
            reason: format!("exists and {}; choose another --out", header_mismatch(head)),
        });
    }
    // id -> span -> renumbered row; and the ids with a failed or invalid row.
    let mut by_case: BTreeMap<&str, BTreeMap<usize, String>> = BTreeMap::new();
    let mut order: Vec<&str> = Vec::new();
    let mut spoiled: HashSet<&str> = HashSet::new();
    for l in lines.filter(|l| l.ends_with('\n')) {
        let f: Vec<&str> = l.trim_end_matches(['\n', '\r']).split(',').collect();
        if f.len() != COLUMNS {
            out.rejected += 1;
            continue;
        }
        let id = f[CASE_ID];
        let Some(case) = want.get(id) else {
            out.foreign += 1;
            *out.foreign_ids.entry(id.to_string()).or_default() += 1;
            continue;
        };
        match check(&f, case, sharing, step) {
            Ok(_) if !f[ERROR].is_empty() => {
                if spoiled.insert(id) {
                    out.failed += 1;
                }
            }
            Ok(k) => {
                let (index, cases) = (case.index.to_string(), mark.cases.to_string());
                let mut row = f.clone();
                row[CASE] = &index;
                row[STUDY_ID] = &mark.id;
                row[STUDY_CASES] = &cases;
                let e = by_case.entry(id).or_default();
                if e.is_empty() {
                    order.push(id);
                }
                e.entry(k).or_insert_with(|| row.join(",") + "\n");
            }
            Err(_) => {
                out.rejected += 1;
                spoiled.insert(id);
            }
        }
    }
    for id in order {
        let rows = &by_case[id];
        if spoiled.contains(id) || rows.len() != want[id].scenario.lengths().len() {
            continue;
        }
        for r in rows.values() {
            out.kept.push_str(r);
        }
        out.done.insert(id.to_string());
    }
    Ok(out)
}
