//! The one way the tool writes a file: [`Outputs`], a set of files written together.
//!
//! Each output is first a temporary file beside its target (so it is on the same file
//! system, and a missing or unwritable directory is found before any work starts); the
//! targets appear only when [`Outputs::commit`] renames them into place, after the command
//! succeeded. Dropped without a commit (an error, a panic), the temporary files are removed:
//! a failed command leaves nothing, a crash no half-written file. A target that is one of the
//! run's inputs ([`Outputs::input`]: the same file after symlinks and hard links, by device and
//! inode) is refused, and so is a target given twice. A target that is a symlink is written
//! through (the file it names is replaced); one that exists and is no regular file (`/dev/null`,
//! a FIFO, `/dev/stdout`) is written directly, never renamed over.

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
enum Staged {
    /// A temporary file beside `target`, renamed onto it on commit (replacing what is there,
    /// or not).
    Temp { temp: tempfile::NamedTempFile, target: PathBuf, replace: bool },
    /// A device, FIFO or terminal, written as it goes.
    Direct { file: std::fs::File, target: PathBuf },
}

impl Staged {
    fn target(&self) -> &Path {
        match self {
            Staged::Temp { target, .. } | Staged::Direct { target, .. } => target,
        }
    }

    fn file(&mut self) -> &mut std::fs::File {
        match self {
            Staged::Temp { temp, .. } => temp.as_file_mut(),
            Staged::Direct { file, .. } => file,
        }
    }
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
        let id = FileId::of(path);
        if let Some((_, input)) = self.inputs.iter().find(|(known, _)| Some(known) == id.as_ref()) {
            return Err(OutputError::IsInput { path: shown(path), input: input.clone() });
        }
        let target = resolve(path)?;
        if self.staged.iter().any(|s| s.target() == target || same_file(s.target(), &target)) {
            return Err(OutputError::Twice(shown(path)));
        }
        match std::fs::metadata(&target) {
            Ok(meta) if meta.is_dir() => return Err(OutputError::IsDirectory(shown(path))),
            Ok(meta) if !meta.is_file() => {
                // A device, FIFO or terminal: there is nothing to replace, only a stream.
                let file = std::fs::OpenOptions::new().write(true).open(&target).map_err(io(path))?;
                self.staged.push(Staged::Direct { file, target });
                return Ok(Slot(self.staged.len() - 1));
            }
            _ => {}
        }
        let dir = target.parent().unwrap_or(Path::new("/"));
        let name = target.file_name().unwrap_or_default().to_string_lossy().into_owned();
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".part");
        // A file the user's umask shapes, like any other they write (tempfile's own is 0600).
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let temp = builder.tempfile_in(dir).map_err(|e| io(path)(without_temp_path(e)))?;
        self.staged.push(Staged::Temp { temp, target, replace });
        Ok(Slot(self.staged.len() - 1))
    }

    /// The staged file of `slot`, to write or stream into.
    pub fn file(&mut self, slot: Slot) -> &mut std::fs::File {
        self.staged[slot.0].file()
    }

    /// Where the staged file of `slot` is until the commit: for a writer that opens a path
    /// itself (for a device or FIFO, the target itself).
    pub fn staged_path(&self, slot: Slot) -> &Path {
        match &self.staged[slot.0] {
            Staged::Temp { temp, .. } => temp.path(),
            Staged::Direct { target, .. } => target,
        }
    }

    /// Writes `bytes` as the whole content of `slot`.
    ///
    /// # Errors
    /// [`OutputError::Io`] naming the target.
    pub fn write(&mut self, slot: Slot, bytes: &[u8]) -> Result<(), OutputError> {
        let staged = &mut self.staged[slot.0];
        let target = staged.target().to_path_buf();
        staged.file().write_all(bytes).map_err(io(&target))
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

    /// Moves every staged file into place: first the ones that must not replace a file (if
    /// one cannot be placed, those already placed are removed again), then the others.
    ///
    /// # Errors
    /// The first that cannot be moved ([`OutputError::Exists`] for a
    /// [`Outputs::create_new`] target that appeared meanwhile); the ones not yet moved are
    /// removed.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let staged = std::mem::take(&mut self.staged);
        let (fresh, rest): (Vec<Staged>, Vec<Staged>) =
            staged.into_iter().partition(|s| matches!(s, Staged::Temp { replace: false, .. }));
        let mut placed: Vec<PathBuf> = Vec::new();
        for staged in fresh.into_iter().chain(rest) {
            if let Err(e) = place(staged, &mut placed) {
                for path in &placed {
                    let _ = std::fs::remove_file(path);
                }
                return Err(e);
            }
        }
        self.created.clear();
        Ok(())
    }
}

/// Moves one staged file into place; a new file's path goes to `placed`.
fn place(staged: Staged, placed: &mut Vec<PathBuf>) -> Result<(), OutputError> {
    match staged {
        Staged::Direct { mut file, target } => file.flush().map_err(io(&target)),
        Staged::Temp { temp, target, replace } => {
            temp.as_file().sync_all().map_err(io(&target))?;
            let moved = if replace { temp.persist(&target) } else { temp.persist_noclobber(&target) };
            match moved {
                Ok(_) if !replace => {
                    placed.push(target);
                    Ok(())
                }
                Ok(_) => Ok(()),
                Err(e) if e.error.kind() == std::io::ErrorKind::AlreadyExists => {
                    Err(OutputError::Exists(shown(&target)))
                }
                Err(e) => Err(io(&target)(e.error)),
            }
        }
    }
}

/// Where an output to `path` goes: the file its symlinks lead to, in a directory named by its
/// canonical path (so that `x.svg` and `d/../x.svg` are one target).
fn resolve(path: &Path) -> Result<PathBuf, OutputError> {
    let followed = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    let name = followed.file_name().ok_or_else(|| OutputError::IsDirectory(shown(path)))?;
    let parent = match followed.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let dir = std::fs::canonicalize(parent)
        .map_err(|_| io(path)(std::io::Error::new(std::io::ErrorKind::NotFound, "its directory does not exist")))?;
    if !dir.is_dir() {
        return Err(io(path)(std::io::Error::new(std::io::ErrorKind::NotFound, "its directory does not exist")));
    }
    Ok(dir.join(name))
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
    /// it creates are removed again (when empty) if the outputs are dropped without a
    /// successful commit. Another process creating one of them meanwhile is no error.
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
            match std::fs::create_dir(d) {
                Ok(()) => self.created.push(d.clone()),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && d.is_dir() => {}
                Err(e) => return Err(io(d)(e)),
            }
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
