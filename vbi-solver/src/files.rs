//! The user's files: bounded reads, and writes that never leave debris or half a file.
//!
//! Every file the library reads on the user's behalf (scenario, study, vehicle, profile and
//! sweep CSVs) goes through [`read_text`], and every file it writes whole goes through
//! [`write_atomic`] or [`AtomicFile`], so the rules hold in one place:
//!
//! - Only regular files are read, and only up to a size limit: a FIFO would block for ever and
//!   `/dev/zero` would be read until memory runs out.
//! - An output path that is a symbolic link is written through: the link's target is replaced
//!   and the link kept, as `>` in a shell does.
//! - An output path that exists and is not a regular file (a device, FIFO, socket or directory)
//!   is refused: as root, replacing `/dev/null` by a regular file breaks the machine.
//! - A write goes to a temporary file with a unique name beside the target, is synced, renamed
//!   over the target, and the directory is synced so that the rename survives a crash. On any
//!   failure (a full disk, say) the temporary file is removed: neither debris nor half a file
//!   is left under any name.

use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Size limit of a description the user writes by hand (scenario, study, vehicle RON).
pub const MAX_DESCRIPTION_BYTES: u64 = 16 << 20;
/// Size limit of a data table (profile or hog CSV): a profile sampled every 10 mm over 100 km,
/// beyond any real survey, is about 250 MB of CSV.
pub const MAX_TABLE_BYTES: u64 = 256 << 20;

/// A file that could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// Reading failed (missing, unreadable).
    #[error("cannot read {what} `{path}`")]
    Read {
        /// What the file should hold (`scenario`, `profile_csv`...).
        what: &'static str,
        /// The file as given.
        path: PathBuf,
        /// The cause.
        #[source]
        source: io::Error,
    },
    /// An input that is a device, FIFO, socket or directory.
    #[error("{what} `{path}` is {kind}, not a regular file")]
    NotRegularInput {
        /// What the file should hold.
        what: &'static str,
        /// The file as given.
        path: PathBuf,
        /// `a directory`, `a FIFO`...
        kind: &'static str,
    },
    /// An input larger than its limit.
    #[error(
        "{what} `{path}` is larger than the limit of {limit_mib} MiB for such files; \
         is it the file you meant?"
    )]
    TooLarge {
        /// What the file should hold.
        what: &'static str,
        /// The file as given.
        path: PathBuf,
        /// The limit, MiB.
        limit_mib: u64,
    },
    /// An input that is not UTF-8 text.
    #[error("{what} `{path}` is not UTF-8 text (invalid byte at offset {offset})")]
    NotUtf8 {
        /// What the file should hold.
        what: &'static str,
        /// The file as given.
        path: PathBuf,
        /// Offset of the first invalid byte.
        offset: usize,
    },
    /// An output path that exists and is not a regular file.
    #[error("cannot write `{path}`: it is {kind}, not a regular file")]
    NotRegularOutput {
        /// The output as given.
        path: PathBuf,
        /// `a directory`, `a character device`...
        kind: &'static str,
    },
    /// Writing failed (no space, no permission, a missing directory).
    #[error("cannot write `{path}`")]
    Write {
        /// The output as given.
        path: PathBuf,
        /// The cause.
        #[source]
        source: io::Error,
    },
}

impl FileError {
    /// True for problems with an input file (bad input, exit code 2); false for outputs that
    /// could not be written (exit code 1).
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            FileError::Read { .. }
                | FileError::NotRegularInput { .. }
                | FileError::TooLarge { .. }
                | FileError::NotUtf8 { .. }
        )
    }
}

/// What a file that is not regular is, for messages.
fn kind_of(ft: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return "a FIFO";
        }
        if ft.is_char_device() {
            return "a character device";
        }
        if ft.is_block_device() {
            return "a block device";
        }
        if ft.is_socket() {
            return "a socket";
        }
    }
    if ft.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

/// The UTF-8 byte-order mark, U+FEFF.
const BOM: &[u8] = b"\xEF\xBB\xBF";

/// Read a text file of at most `limit` bytes, less a leading byte-order mark. `what` names it
/// in errors (`scenario`, `profile_csv`). The type is checked before opening, so a FIFO is
/// refused without blocking.
pub fn read_text(path: &Path, what: &'static str, limit: u64) -> Result<String, FileError> {
    use std::io::Read;
    let read_err = |source| FileError::Read {
        what,
        path: path.to_path_buf(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(read_err)?;
    if !meta.is_file() {
        return Err(FileError::NotRegularInput {
            what,
            path: path.to_path_buf(),
            kind: kind_of(meta.file_type()),
        });
    }
    let too_large = || FileError::TooLarge {
        what,
        path: path.to_path_buf(),
        limit_mib: limit >> 20,
    };
    if meta.len() > limit {
        return Err(too_large());
    }
    let file = std::fs::File::open(path).map_err(read_err)?;
    // The file may grow between the check and the read: read at most one byte past the limit.
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(read_err)?;
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    // A byte-order mark (spreadsheets write one before UTF-8 CSV) is not text: without this the
    // first field's name or a RON file's opening `(` would not be recognized behind it.
    if bytes.starts_with(BOM) {
        bytes.drain(..BOM.len());
    }
    String::from_utf8(bytes).map_err(|e| FileError::NotUtf8 {
        what,
        path: path.to_path_buf(),
        offset: e.utf8_error().valid_up_to(),
    })
}

/// The regular file an output path designates: the path itself, or the final target of a
/// symbolic link (which need not exist yet). Refuses an existing target that is not a regular
/// file.
pub fn output_target(path: &Path) -> Result<PathBuf, FileError> {
    let write_err = |source| FileError::Write {
        path: path.to_path_buf(),
        source,
    };
    let mut target = path.to_path_buf();
    // Follow links by hand, so that a dangling link (a target yet to be written) works too.
    for _ in 0..40 {
        match std::fs::symlink_metadata(&target) {
            Ok(m) if m.file_type().is_symlink() => {
                let next = std::fs::read_link(&target).map_err(write_err)?;
                target = match target.parent() {
                    Some(dir) if next.is_relative() => dir.join(next),
                    _ => next,
                };
            }
            Ok(m) if m.is_file() => return Ok(target),
            Ok(m) => {
                return Err(FileError::NotRegularOutput {
                    path: path.to_path_buf(),
                    kind: kind_of(m.file_type()),
                });
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(target),
            Err(e) => return Err(write_err(e)),
        }
    }
    Err(write_err(io::Error::other(
        "too many levels of symbolic links",
    )))
}

/// Sync the directory that holds `file`, so that a rename into it survives a crash.
pub fn sync_parent_dir(file: &Path) -> io::Result<()> {
    #[cfg(unix)]
    {
        let dir = match file.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        std::fs::File::open(dir)?.sync_all()
    }
    #[cfg(not(unix))]
    {
        let _ = file;
        Ok(())
    }
}

/// The temporary files of the [`AtomicFile`]s of this process not yet committed or dropped.
static UNFINISHED: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// Remove the temporary files of every [`AtomicFile`] of this process still being written.
/// For a program about to end on a signal (Ctrl-C, `kill`), which runs no destructor: without
/// it such a file (a history of hundreds of MB, say) stays behind its target for good. The
/// targets are untouched.
pub fn remove_unfinished() {
    remove_listed(|_| true);
}

/// Remove the listed temporary files that `which` selects.
fn remove_listed(which: impl Fn(&Path) -> bool) {
    let list = UNFINISHED.lock().unwrap_or_else(|e| e.into_inner());
    for p in list.iter().filter(|p| which(p)) {
        let _ = std::fs::remove_file(p);
    }
}

/// An entry of [`UNFINISHED`], taken out when dropped.
struct Unfinished(PathBuf);

impl Unfinished {
    fn new(p: &Path) -> Unfinished {
        let mut list = UNFINISHED.lock().unwrap_or_else(|e| e.into_inner());
        list.push(p.to_path_buf());
        Unfinished(p.to_path_buf())
    }
}

impl Drop for Unfinished {
    fn drop(&mut self) {
        let mut list = UNFINISHED.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(k) = list.iter().position(|p| *p == self.0) {
            list.swap_remove(k);
        }
    }
}

/// The error of creating a temporary file in `dir`, told without the temporary file's name
/// (tempfile appends `at path "…/.NAME.XXXXXX.tmp"`, a name the user never gave): a missing
/// directory says so, anything else keeps the system's reason.
fn without_temporary_path(e: io::Error, dir: &Path) -> io::Error {
    if e.kind() == io::ErrorKind::NotFound && !dir.is_dir() {
        return io::Error::new(
            e.kind(),
            format!("the directory `{}` does not exist", dir.display()),
        );
    }
    let text = e.to_string();
    match text.split_once(" at path ") {
        Some((reason, _)) => io::Error::new(e.kind(), reason.to_string()),
        None => e,
    }
}

/// A whole file being written: bytes go to a uniquely named temporary file beside the target,
/// which [`AtomicFile::commit`] renames over the target. Dropped without a commit (an error,
/// a panic), the temporary file is removed and the target is untouched; on a signal, the
/// program's handler removes it ([`remove_unfinished`]).
pub struct AtomicFile {
    /// The output as the user gave it (for messages).
    path: PathBuf,
    /// The regular file that the commit replaces.
    target: PathBuf,
    out: BufWriter<tempfile::NamedTempFile>,
    /// Its temporary file listed for [`remove_unfinished`] until the commit or the drop.
    listed: Unfinished,
}

impl AtomicFile {
    /// Start writing `path` (see [`output_target`] for links and special files).
    pub fn create(path: &Path) -> Result<AtomicFile, FileError> {
        let target = output_target(path)?;
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // A new file gets the mode `>` in a shell gives it, 0666 less the umask, as
        // `std::fs::write` does; a temporary file's own 0600 would carry over the rename.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let tmp = builder.tempfile_in(&dir).map_err(|e| FileError::Write {
            path: path.to_path_buf(),
            source: without_temporary_path(e, &dir),
        })?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            target,
            listed: Unfinished::new(tmp.path()),
            out: BufWriter::new(tmp),
        })
    }

    /// The output as the user gave it.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A write error on this file, naming it.
    pub fn error(&self, source: io::Error) -> FileError {
        FileError::Write {
            path: self.path.clone(),
            source,
        }
    }

    /// The temporary file (to lock it before it replaces the target, say).
    pub fn file(&self) -> &std::fs::File {
        self.out.get_ref().as_file()
    }

    /// Flush, sync, rename over the target and sync the directory. The permissions of a file
    /// that is replaced are kept.
    pub fn commit(self) -> Result<(), FileError> {
        self.commit_keep().map(drop)
    }

    /// [`AtomicFile::commit`], handing back the open file now at the target (and any lock
    /// taken on it), positioned at its end.
    pub fn commit_keep(self) -> Result<std::fs::File, FileError> {
        let AtomicFile {
            path,
            target,
            out,
            listed,
        } = self;
        let err = |source| FileError::Write {
            path: path.clone(),
            source,
        };
        let tmp = out.into_inner().map_err(|e| err(e.into_error()))?;
        if let Ok(meta) = std::fs::metadata(&target) {
            tmp.as_file()
                .set_permissions(meta.permissions())
                .map_err(err)?;
        }
        tmp.as_file().sync_all().map_err(err)?;
        let file = tmp.persist(&target).map_err(|e| err(e.error))?;
        drop(listed);
        sync_parent_dir(&target).map_err(err)?;
        Ok(file)
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.out.write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.out.write_all(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// Replace `path` by `bytes` atomically (see [`AtomicFile`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes).map_err(|e| f.error(e))?;
    f.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir() -> tempfile::TempDir {
        tempfile::tempdir().unwrap()
    }

    #[test]
    fn writes_through_a_symlink_and_keeps_it() {
        let d = dir();
        let target = d.path().join("real.csv");
        let link = d.path().join("link.csv");
        std::fs::write(&target, "old").unwrap();
        std::os::unix::fs::symlink("real.csv", &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
    }

    #[test]
    fn writes_a_dangling_symlink_target() {
        let d = dir();
        let link = d.path().join("link.csv");
        std::os::unix::fs::symlink(d.path().join("later.csv"), &link).unwrap();
        write_atomic(&link, b"x").unwrap();
        assert_eq!(
            std::fs::read_to_string(d.path().join("later.csv")).unwrap(),
            "x"
        );
    }

    #[test]
    fn refuses_special_outputs_and_inputs() {
        let e = write_atomic(Path::new("/dev/null"), b"x").unwrap_err();
        assert!(matches!(e, FileError::NotRegularOutput { .. }), "{e}");
        assert!(!e.is_input());
        let e = read_text(Path::new("/dev/zero"), "scenario", 1 << 20).unwrap_err();
        assert!(matches!(e, FileError::NotRegularInput { .. }), "{e}");
        assert!(e.is_input());
        let d = dir();
        let e = write_atomic(d.path(), b"x").unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
    }

    /// A leading byte-order mark is dropped (a RON file or stock CSV saved by a spreadsheet
    /// was refused at its first character, which looked right); one inside the text stays.
    #[test]
    fn a_byte_order_mark_is_not_part_of_the_text() {
        let d = dir();
        let p = d.path().join("s.ron");
        std::fs::write(&p, "\u{feff}(spans: 1)\u{feff}").unwrap();
        assert_eq!(
            read_text(&p, "scenario", 1024).unwrap(),
            "(spans: 1)\u{feff}"
        );
    }

    /// An output in a missing directory says so, and names no temporary file.
    #[test]
    fn an_output_in_a_missing_directory_names_it() {
        let d = dir();
        let out = d.path().join("no").join("h.csv");
        let e = write_atomic(&out, b"x").unwrap_err();
        let text = format!("{e}: {}", std::error::Error::source(&e).unwrap());
        assert!(
            text.contains("does not exist") && !text.contains(".h.csv."),
            "{text}"
        );
    }

    #[test]
    fn bounded_read_refuses_a_large_file() {
        let d = dir();
        let p = d.path().join("big.ron");
        std::fs::write(&p, vec![b'a'; 2048]).unwrap();
        let e = read_text(&p, "scenario", 1024).unwrap_err();
        assert!(matches!(e, FileError::TooLarge { .. }), "{e}");
        assert_eq!(read_text(&p, "scenario", 4096).unwrap().len(), 2048);
    }

    /// A new output has the mode a shell's `>` gives (0666 less the umask, as `std::fs::write`
    /// creates a file), not the temporary file's 0600, and a replaced one keeps its own. (A
    /// defect found by trying it: merged files, histories and exports were 0600 whatever the
    /// umask, unreadable to the group on a shared cluster.)
    #[cfg(unix)]
    #[test]
    fn a_new_output_has_the_mode_of_a_shell_redirect() {
        use std::os::unix::fs::PermissionsExt;
        let d = dir();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        let (shell, ours) = (d.path().join("shell.csv"), d.path().join("ours.csv"));
        std::fs::write(&shell, "x").unwrap();
        write_atomic(&ours, b"x").unwrap();
        assert_eq!(mode(&ours), mode(&shell));
        std::fs::set_permissions(&ours, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_atomic(&ours, b"y").unwrap();
        assert_eq!(mode(&ours), 0o640);
    }

    /// What a signal handler removes: the temporary files being written, and none of those
    /// committed or dropped (which are gone from the list), nor any target.
    #[test]
    fn unfinished_files_are_removed_and_targets_kept() {
        let d = dir();
        let (a, b) = (d.path().join("a.csv"), d.path().join("b.csv"));
        std::fs::write(&a, "kept").unwrap();
        let mut open = AtomicFile::create(&a).unwrap();
        open.write_all(b"half").unwrap();
        open.flush().unwrap();
        write_atomic(&b, b"done").unwrap();
        let names = || {
            let mut n: Vec<String> = (std::fs::read_dir(d.path()).unwrap())
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            n.sort();
            n
        };
        assert_eq!(names().len(), 3, "{:?}", names());
        // Only this test's files: the other tests of this binary write theirs meanwhile.
        remove_listed(|p| p.starts_with(d.path()));
        assert_eq!(names(), ["a.csv", "b.csv"]);
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "kept");
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "done");
        drop(open);
        assert!(
            !UNFINISHED
                .lock()
                .unwrap()
                .iter()
                .any(|p| p.starts_with(d.path()))
        );
    }

    #[test]
    fn a_dropped_file_leaves_no_debris_and_the_target_untouched() {
        let d = dir();
        let p = d.path().join("out.csv");
        std::fs::write(&p, "kept").unwrap();
        {
            let mut f = AtomicFile::create(&p).unwrap();
            f.write_all(b"half").unwrap();
        }
        let names: Vec<_> = std::fs::read_dir(d.path()).unwrap().collect();
        assert_eq!(names.len(), 1);
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "kept");
    }
}
