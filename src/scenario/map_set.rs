//! Map sets: the RON maps a user names for a batch (directories, globs, files), in a fixed
//! order, loaded by index so that shards load only their own.

use crate::error::LoadError;
use crate::scenario::Map;
use std::path::{Path, PathBuf};

/// The files of a batch, in order: each directory's `*.ron` files sorted by name, each glob's
/// matches sorted, plain files as given.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapSet {
    /// The map files; map `i` of the batch is `files[i]`.
    pub files: Vec<PathBuf>,
    /// What a directory or glob named `*.ron` but is no regular file (a FIFO, a directory, a
    /// broken symbolic link): not part of the set, reported so that nothing is left out
    /// silently.
    pub skipped: Vec<Skipped>,
}

/// An entry of a directory or glob that is not a map file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Skipped {
    /// The entry.
    pub path: PathBuf,
    /// What it is.
    pub kind: &'static str,
}

impl std::fmt::Display for Skipped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: skipped: {}, not a regular file",
            crate::escape::printable(&self.path.display().to_string()),
            self.kind
        )
    }
}

/// What `path` is when it is not a regular file (its symlinks followed), `None` when it is one.
fn not_regular(path: &Path) -> Option<&'static str> {
    match std::fs::metadata(path) {
        Ok(meta) if meta.is_file() => None,
        Ok(meta) => Some(crate::error::file_kind(&meta.file_type())),
        Err(_) if std::fs::symlink_metadata(path).is_ok() => Some("a broken symbolic link"),
        Err(_) => Some("unreadable"),
    }
}

/// The maps of a set that loaded, and the errors of those that did not, by index.
#[derive(Debug)]
pub struct Loaded {
    /// (index, map) in index order.
    pub maps: Vec<(usize, Map)>,
    /// (index, error) in index order; each error names its file.
    pub errors: Vec<(usize, LoadError)>,
}

/// A name that cannot become a set of map files.
#[derive(Debug, thiserror::Error)]
pub enum MapSetError {
    /// A directory or glob that cannot be read.
    #[error("{path}: cannot list: {problem}")]
    List {
        /// The argument.
        path: String,
        /// Why.
        problem: String,
    },
    /// Nothing to run.
    #[error("{0}: no map files (*.ron) there")]
    Empty(String),
}

fn is_glob(text: &str) -> bool {
    text.contains(['*', '?', '['])
}

impl MapSet {
    /// Expands `args` (directories, globs, files) into the set.
    ///
    /// # Behavior
    /// A directory contributes its `*.ron` files (not recursing), sorted by name; an argument
    /// with `*`, `?` or `[` is a glob, its matches sorted; anything else is taken as a file
    /// (a missing one is reported when it is loaded, with the rest of the batch). Entries of a
    /// directory or glob that are named `*.ron` but are no regular file go to
    /// [`MapSet::skipped`]. A directory or glob that yields no map file is an error.
    ///
    /// # Errors
    /// [`MapSetError`] naming the argument: a directory or glob that cannot be listed, or that
    /// holds no map file.
    pub fn expand(args: &[PathBuf]) -> Result<Self, MapSetError> {
        let mut files = Vec::new();
        let mut skipped = Vec::new();
        for arg in args {
            let text = arg.to_string_lossy();
            let list = |problem: String| MapSetError::List { path: text.to_string(), problem };
            let mut found: Vec<PathBuf> = if arg.is_dir() {
                let mut entries = Vec::new();
                for entry in std::fs::read_dir(arg).map_err(|e| list(e.to_string()))? {
                    entries.push(entry.map_err(|e| list(e.to_string()))?.path());
                }
                entries.retain(|p| p.extension().is_some_and(|x| x == "ron"));
                entries
            } else if is_glob(&text) {
                let mut entries = Vec::new();
                for entry in glob::glob(&text).map_err(|e| list(e.to_string()))? {
                    entries.push(entry.map_err(|e| list(e.to_string()))?);
                }
                entries
            } else {
                files.push(arg.clone());
                continue;
            };
            found.sort();
            let before = skipped.len();
            found.retain(|p| match not_regular(p) {
                None => true,
                Some(kind) => {
                    skipped.push(Skipped { path: p.clone(), kind });
                    false
                }
            });
            if found.is_empty() && skipped.len() == before {
                return Err(MapSetError::Empty(text.to_string()));
            }
            files.extend(found);
        }
        if files.is_empty() {
            return Err(MapSetError::Empty(args.iter().map(|a| a.display().to_string()).collect::<Vec<_>>().join(" ")));
        }
        Ok(Self { files, skipped })
    }

    /// Number of maps.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// A fingerprint of the set: FNV-1a over each file's canonical path and its bytes, in
    /// order. Shard reports of different sets, or of a set whose files changed between
    /// shards, do not merge; `maps` and `./maps/` are one set. (A file that cannot be read
    /// counts by its path alone: it is reported as unloaded anyway.)
    pub fn fingerprint(&self) -> String {
        use std::io::Read;
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut mix = |bytes: &[u8]| {
            for &b in bytes {
                h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
            }
        };
        let mut buffer = Vec::new();
        for f in &self.files {
            let canonical = std::fs::canonicalize(f).unwrap_or_else(|_| f.clone());
            mix(canonical.to_string_lossy().as_bytes());
            mix(&[0]);
            buffer.clear();
            // Checked before it is opened: opening a FIFO would block.
            if crate::error::regular_file(f).is_ok()
                && let Ok(file) = std::fs::File::open(f)
            {
                let _ = file.take(crate::error::MAX_FILE_BYTES).read_to_end(&mut buffer);
            }
            mix(&(buffer.len() as u64).to_le_bytes());
            mix(&buffer);
        }
        format!("{} files, {h:016x}", self.files.len())
    }

    /// For each map, `(rank, count)`: how many earlier files of the set share its file stem,
    /// and how many share it in all. What names its failure files the same way in every shard.
    pub fn stem_ranks(&self) -> Vec<(usize, usize)> {
        let stem = |p: &Path| p.file_stem().map(|s| s.to_os_string()).unwrap_or_default();
        let mut counts: std::collections::HashMap<std::ffi::OsString, usize> = std::collections::HashMap::new();
        let ranks: Vec<usize> = self
            .files
            .iter()
            .map(|f| {
                let n = counts.entry(stem(f)).or_insert(0);
                *n += 1;
                *n - 1
            })
            .collect();
        self.files.iter().zip(ranks).map(|(f, rank)| (rank, counts[&stem(f)])).collect()
    }

    /// The file of map `index`.
    pub fn file(&self, index: usize) -> &Path {
        &self.files[index]
    }

    /// The errors of the maps that do not load for a robot of `body_radius`, in index order,
    /// keeping no map.
    pub fn check_all(&self, body_radius: f64) -> Vec<LoadError> {
        self.files.iter().filter_map(|f| Map::load(f, body_radius).err()).collect()
    }

    /// Loads the maps of `indices` for a robot of `body_radius`: the loaded ones, and the
    /// errors of those that did not load (each names its file).
    pub fn load(&self, indices: &[usize], body_radius: f64) -> Loaded {
        let mut loaded = Loaded { maps: Vec::with_capacity(indices.len()), errors: Vec::new() };
        for &i in indices {
            match Map::load(&self.files[i], body_radius) {
                Ok(map) => loaded.maps.push((i, map)),
                Err(e) => loaded.errors.push((i, e)),
            }
        }
        loaded
    }
}
