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

/// Read a text file of at most `limit` bytes. `what` names it in errors (`scenario`,
/// `profile_csv`). The type is checked before opening, so a FIFO is refused without blocking.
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

/// A whole file being written: bytes go to a uniquely named temporary file beside the target,
/// which [`AtomicFile::commit`] renames over the target. Dropped without a commit (an error,
/// a panic), the temporary file is removed and the target is untouched.
pub struct AtomicFile {
    /// The output as the user gave it (for messages).
    path: PathBuf,
    /// The regular file that the commit replaces.
    target: PathBuf,
    out: BufWriter<tempfile::NamedTempFile>,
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
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".tmp")
            .tempfile_in(&dir)
            .map_err(|source| FileError::Write {
                path: path.to_path_buf(),
                source,
            })?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            target,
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
        let path = self.path.clone();
        let err = |source| FileError::Write {
            path: path.clone(),
            source,
        };
        let tmp = self.out.into_inner().map_err(|e| err(e.into_error()))?;
        if let Ok(meta) = std::fs::metadata(&self.target) {
            tmp.as_file()
                .set_permissions(meta.permissions())
                .map_err(err)?;
        }
        tmp.as_file().sync_all().map_err(err)?;
        let file = tmp.persist(&self.target).map_err(|e| err(e.error))?;
        sync_parent_dir(&self.target).map_err(err)?;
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

    #[test]
    fn bounded_read_refuses_a_large_file() {
        let d = dir();
        let p = d.path().join("big.ron");
        std::fs::write(&p, vec![b'a'; 2048]).unwrap();
        let e = read_text(&p, "scenario", 1024).unwrap_err();
        assert!(matches!(e, FileError::TooLarge { .. }), "{e}");
        assert_eq!(read_text(&p, "scenario", 4096).unwrap().len(), 2048);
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
