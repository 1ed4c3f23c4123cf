//! The one way the tool writes a file: [`Outputs`], a set of files written together.
//!
//! Each output is first a temporary file beside its target (so it is on the same file
//! system, and a missing or unwritable directory is found before any work starts); the
//! targets appear only when [`Outputs::commit`] renames them into place, after the command
//! succeeded. Dropped without a commit (an error, a panic), the temporary files are removed:
//! a failed command leaves nothing, a crash no half-written file. A target that is one of the
//! run's inputs ([`Outputs::input`]: the same file after symlinks and hard links, by device and
//! inode) is refused, and so is a target given twice.

use crate::escape::printable;
use std::io::Write;
use std::path::{Path, PathBuf};

/// An output that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The target is one of the run's inputs.
    #[error("{path}: is the input {input}: refusing to overwrite it")]
    IsInput {
        /// The output asked for.
        path: String,
        /// The input it is (as the user named it).
        input: String,
    },
    /// Two outputs of one run name the same file.
    #[error("{0}: named as two outputs of one run")]
    Twice(String),
    /// The target exists and this output never replaces a file.
    #[error("{0}: exists: refusing to overwrite it")]
    Exists(String),
    /// The target is a directory.
    #[error("{0}: is a directory")]
    IsDirectory(String),
    /// A file-system error.
    #[error("{path}: cannot write: {error}")]
    Io {
        /// The target.
        path: String,
        /// The OS error.
        error: std::io::Error,
    },
}

/// One staged output: see [`Outputs::create`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Slot(usize);

/// A file's identity: device and inode (elsewhere, its canonical path).
#[derive(Debug, Clone, PartialEq, Eq)]
struct FileId {
    #[cfg(unix)]
    id: (u64, u64),
    #[cfg(not(unix))]
    id: PathBuf,
}

impl FileId {
    /// The identity of the file at `path` (symlinks followed), `None` when there is none.
    fn of(path: &Path) -> Option<Self> {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            std::fs::metadata(path).ok().map(|m| Self { id: (m.dev(), m.ino()) })
        }
        #[cfg(not(unix))]
        {
            std::fs::canonicalize(path).ok().map(|id| Self { id })
        }
    }
}

#[derive(Debug)]
struct Staged {
    temp: tempfile::NamedTempFile,
    target: PathBuf,
    replace: bool,
}

/// The outputs of one command: see the module doc.
#[derive(Debug, Default)]
pub struct Outputs {
    inputs: Vec<(FileId, String)>,
    staged: Vec<Staged>,
    /// Directories [`Outputs::dir`] created, removed again (when empty) without a commit.
    created: Vec<PathBuf>,
}

impl Drop for Outputs {
    fn drop(&mut self) {
        self.staged.clear();
        for dir in self.created.iter().rev() {
            let _ = std::fs::remove_dir(dir);
        }
    }
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> OutputError + '_ {
    move |error| OutputError::Io { path: printable(&path.display().to_string()).into_owned(), error }
}

fn shown(path: &Path) -> String {
    printable(&path.display().to_string()).into_owned()
}

impl Outputs {
    /// No outputs yet, no inputs known.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records `path` as an input of the run: no output may be it. A path that does not
    /// exist (yet) is no file to protect.
    pub fn input(&mut self, path: &Path) {
        if let Some(id) = FileId::of(path) {
            self.inputs.push((id, shown(path)));
        }
    }

    /// Records each of `paths` as an input.
    pub fn inputs<'a>(&mut self, paths: impl IntoIterator<Item = &'a Path>) {
        for path in paths {
            self.input(path);
        }
    }

    /// Stages an output that replaces whatever file is at `path` on commit.
    ///
    /// # Errors
    /// [`OutputError`] when `path` is an input, a directory, already staged, or its directory
    /// cannot hold a new file.
    pub fn create(&mut self, path: &Path) -> Result<Slot, OutputError> {
        self.stage(path, true)
    }

    /// Stages an output that must not replace anything: the commit fails rather than
    /// overwrite a file that appeared at `path` meanwhile.
    ///
    /// # Errors
    /// As [`Outputs::create`], and [`OutputError::Exists`] when `path` exists now.
    pub fn create_new(&mut self, path: &Path) -> Result<Slot, OutputError> {
        if std::fs::symlink_metadata(path).is_ok() {
            return Err(OutputError::Exists(shown(path)));
        }
        self.stage(path, false)
    }

    fn stage(&mut self, path: &Path, replace: bool) -> Result<Slot, OutputError> {
        if let Some(id) = FileId::of(path) {
            if let Some((_, input)) = self.inputs.iter().find(|(known, _)| *known == id) {
                return Err(OutputError::IsInput { path: shown(path), input: input.clone() });
            }
            if path.is_dir() {
                return Err(OutputError::IsDirectory(shown(path)));
            }
        }
        let absolute = std::path::absolute(path).map_err(io(path))?;
        if self.staged.iter().any(|s| s.target == absolute || same_file(&s.target, path)) {
            return Err(OutputError::Twice(shown(path)));
        }
        let name = path.file_name().ok_or_else(|| OutputError::IsDirectory(shown(path)))?;
        let dir = absolute.parent().unwrap_or(Path::new("/"));
        if !dir.is_dir() {
            let missing = std::io::Error::new(std::io::ErrorKind::NotFound, "its directory does not exist");
            return Err(io(path)(missing));
        }
        let prefix = format!(".{}.", name.to_string_lossy());
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".part");
        // A file the user's umask shapes, like any other they write (tempfile's own is 0600).
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let temp = builder.tempfile_in(dir).map_err(|e| io(path)(without_temp_path(e)))?;
        self.staged.push(Staged { temp, target: absolute, replace });
        Ok(Slot(self.staged.len() - 1))
    }

    /// The staged file of `slot`, to write or stream into.
    pub fn file(&mut self, slot: Slot) -> &mut std::fs::File {
        self.staged[slot.0].temp.as_file_mut()
    }

    /// Where the staged file of `slot` is until the commit: for a writer that opens a path
    /// itself.
    pub fn staged_path(&self, slot: Slot) -> &Path {
        self.staged[slot.0].temp.path()
    }

    /// Writes `bytes` as the whole content of `slot`.
    ///
    /// # Errors
    /// [`OutputError::Io`] naming the target.
    pub fn write(&mut self, slot: Slot, bytes: &[u8]) -> Result<(), OutputError> {
        let staged = &mut self.staged[slot.0];
        let target = staged.target.clone();
        staged.temp.as_file_mut().write_all(bytes).map_err(io(&target))
    }

    /// Stages `path` ([`Outputs::create`]) with `bytes` as its content.
    ///
    /// # Errors
    /// As [`Outputs::create`] and [`Outputs::write`].
    pub fn put(&mut self, path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
        let slot = self.create(path)?;
        self.write(slot, bytes)
    }

    /// Whether nothing is staged.
    pub fn is_empty(&self) -> bool {
        self.staged.is_empty()
    }

    /// Moves every staged file into place, in the order staged.
    ///
    /// # Errors
    /// The first that cannot be moved ([`OutputError::Exists`] for a
    /// [`Outputs::create_new`] target that appeared meanwhile); the ones after it are removed.
    pub fn commit(mut self) -> Result<(), OutputError> {
        self.created.clear();
        for staged in std::mem::take(&mut self.staged) {
            let Staged { temp, target, replace } = staged;
            temp.as_file().sync_all().map_err(io(&target))?;
            let moved = if replace { temp.persist(&target) } else { temp.persist_noclobber(&target) };
            if let Err(e) = moved {
                if e.error.kind() == std::io::ErrorKind::AlreadyExists {
                    return Err(OutputError::Exists(shown(&target)));
                }
                return Err(io(&target)(e.error));
            }
        }
        Ok(())
    }
}

impl Outputs {
    /// Checks that a file can be created in directory `dir` (by creating one and removing it).
    ///
    /// # Errors
    /// [`OutputError::Io`] naming `dir`.
    pub fn check_writable(dir: &Path) -> Result<(), OutputError> {
        let probe = tempfile::Builder::new().prefix(".hybridnav-probe.").tempfile_in(dir);
        probe.map(drop).map_err(|e| io(dir)(without_temp_path(e)))
    }

    /// Makes `dir` (and its missing parents) a directory outputs can be staged in; the ones
    /// it creates are removed again unless the outputs are committed.
    ///
    /// # Errors
    /// [`OutputError::Io`] naming `dir` when it cannot be created or is not a directory.
    pub fn dir(&mut self, dir: &Path) -> Result<(), OutputError> {
        let mut missing = Vec::new();
        let mut at = Some(dir);
        while let Some(d) = at.filter(|d| !d.as_os_str().is_empty() && std::fs::symlink_metadata(d).is_err()) {
            missing.push(d.to_path_buf());
            at = d.parent();
        }
        for d in missing.iter().rev() {
            std::fs::create_dir(d).map_err(io(d))?;
            self.created.push(d.clone());
        }
        if !dir.is_dir() {
            return Err(io(dir)(std::io::Error::other("not a directory")));
        }
        Ok(())
    }
}

/// `e` without the temporary file's path that `tempfile` adds to its message.
fn without_temp_path(e: std::io::Error) -> std::io::Error {
    let text = e.to_string();
    let text = text.split(" at path ").next().unwrap_or_default().to_owned();
    std::io::Error::new(e.kind(), text)
}

/// Whether `a` and `b` name one existing file.
fn same_file(a: &Path, b: &Path) -> bool {
    matches!((FileId::of(a), FileId::of(b)), (Some(x), Some(y)) if x == y)
}
