//! Typed errors for input the library cannot use. Outcomes of runs are values, not errors.

use crate::math::Real;
use thiserror::Error;

/// A configuration value the controller cannot use (defined beside the numeric checks).
pub use crate::math::ParamError as ConfigError;

/// A map that is well-formed RON but impossible.
#[derive(Debug, Error, PartialEq)]
pub enum MapError {
    /// The robot's body at the start overlaps an obstacle.
    #[error(
        "the robot's body at the start ({x}, {y}) overlaps obstacle {index} (centre ({ox}, {oy}), radius {radius})"
    )]
    StartInsideObstacle {
        /// Start x.
        x: Real,
        /// Start y.
        y: Real,
        /// Obstacle index in `obstacles` (0-based).
        index: usize,
        /// Obstacle centre x.
        ox: Real,
        /// Obstacle centre y.
        oy: Real,
        /// Obstacle radius.
        radius: Real,
    },
    /// The target point lies inside an obstacle.
    #[error("the target ({x}, {y}) lies inside obstacle {index} (centre ({ox}, {oy}), radius {radius})")]
    TargetInsideObstacle {
        /// Target x.
        x: Real,
        /// Target y.
        y: Real,
        /// Obstacle index in `obstacles` (0-based).
        index: usize,
        /// Obstacle centre x.
        ox: Real,
        /// Obstacle centre y.
        oy: Real,
        /// Obstacle radius.
        radius: Real,
    },
    /// A number that is not finite, or beyond the extent the tool handles.
    #[error("{} = {value:?} is out of range (finite, |value| <= 1e6 m, radius > 0)", match index { Some(i) => format!("obstacle {i}: {field}"), None => field.to_string() })]
    OutOfRange {
        /// The field.
        field: &'static str,
        /// Obstacle index, for an obstacle's field.
        index: Option<usize>,
        /// The value.
        value: Real,
    },
    /// A number of the map's `barn` block outside what BARN's worlds (and its metric) allow.
    #[error("{field} = {value:?} is out of range (must lie in [{min:?}, {max:?}]: {why})")]
    BarnOutOfRange {
        /// The field, e.g. `barn.optimal_path_m`.
        field: &'static str,
        /// The value.
        value: Real,
        /// Smallest accepted.
        min: Real,
        /// Largest accepted.
        max: Real,
        /// Where the bounds come from.
        why: &'static str,
    },
    /// More obstacles than the tool accepts.
    #[error("{count} obstacles: at most {max} are accepted")]
    TooManyObstacles {
        /// Obstacles in the file.
        count: usize,
        /// The limit.
        max: usize,
    },
}

/// Why a map or config file could not be loaded. Every variant names the file.
#[derive(Debug, Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("{path}: cannot read: {error}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        error: std::io::Error,
    },
    /// Not a regular file (a FIFO, a device, a directory, a socket): refused before it is
    /// opened, since reading one may block forever or never end.
    #[error("{path}: not a regular file ({kind})")]
    NotRegular {
        /// The file.
        path: String,
        /// What it is instead.
        kind: &'static str,
    },
    /// A file larger than the tool reads.
    #[error("{path}: {bytes} bytes: files over {max} bytes are not read")]
    TooLarge {
        /// The file.
        path: String,
        /// Its size.
        bytes: u64,
        /// The limit.
        max: u64,
    },
    /// RON syntax, a missing or unknown field, a wrong type or an out-of-range number.
    #[error("{origin}:{line}:{column}: {message}")]
    Syntax {
        /// The file.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong there.
        message: String,
    },
    /// A config that parsed but is invalid.
    #[error("{origin}: invalid config: {problem}")]
    Config {
        /// The file.
        origin: String,
        /// The invalid value.
        problem: ConfigError,
    },
    /// A map that parsed but is impossible.
    #[error("{origin}: invalid map: {problem}")]
    Map {
        /// The file.
        origin: String,
        /// The impossible arrangement.
        problem: MapError,
    },
}

/// The largest map or config file read \[bytes\]: 64 MiB holds the most obstacles a map may
/// have ([`crate::scenario::MAX_OBSTACLES`]) at about 60 bytes each.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// Reads a file as UTF-8 text; binary content is a [`LoadError::Syntax`] at the first bad byte.
/// A file over [`MAX_FILE_BYTES`] is refused before any of it is read.
pub fn read_text(path: &std::path::Path) -> Result<String, LoadError> {
    use std::io::Read;
    let origin = path.display().to_string();
    let io = |error| LoadError::Io { path: origin.clone(), error };
    regular_file(path)?;
    let file = std::fs::File::open(path).map_err(io)?;
    let size = file.metadata().map_err(io)?.len();
    if size > MAX_FILE_BYTES {
        return Err(LoadError::TooLarge { path: origin, bytes: size, max: MAX_FILE_BYTES });
    }
    let mut bytes = Vec::with_capacity(size as usize);
    // `take` bounds the read even if the file grows after the size check.
    file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(LoadError::TooLarge { path: origin, bytes: bytes.len() as u64, max: MAX_FILE_BYTES });
    }
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = valid.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = valid.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        LoadError::Syntax { origin, line, column, message: "not UTF-8 text (is this a binary file?)".into() }
    })
}

/// Checks that `path` (its symlinks followed) is a regular file, without opening it.
///
/// # Errors
/// [`LoadError::Io`] when it cannot be looked up (missing, a broken symlink, no permission),
/// [`LoadError::NotRegular`] naming what it is instead.
pub fn regular_file(path: &std::path::Path) -> Result<std::fs::Metadata, LoadError> {
    let meta = std::fs::metadata(path).map_err(|error| LoadError::Io { path: path.display().to_string(), error })?;
    if meta.is_file() {
        return Ok(meta);
    }
    Err(LoadError::NotRegular { path: path.display().to_string(), kind: file_kind(&meta.file_type()) })
}

/// What a file that is not a regular file is, in words.
pub fn file_kind(kind: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a FIFO";
        }
        if kind.is_socket() {
            return "a socket";
        }
        if kind.is_block_device() || kind.is_char_device() {
            return "a device";
        }
    }
    if kind.is_dir() {
        "a directory"
    } else if kind.is_symlink() {
        "a symbolic link"
    } else if kind.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

/// Deserialises RON, turning ron's spanned error into a [`LoadError::Syntax`] whose message
/// starts with the path of the field, e.g. `obstacles[0].radius: invalid type: …`.
pub fn parse_ron<T: serde::de::DeserializeOwned>(text: &str, origin: &str) -> Result<T, LoadError> {
    let options = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .with_recursion_limit(64);
    let syntax = |e: ron::error::SpannedError, path: String| LoadError::Syntax {
        origin: origin.to_owned(),
        line: e.span.start.line,
        column: e.span.start.col,
        message: if path.is_empty() || path == "." { e.code.to_string() } else { format!("{path}: {}", e.code) },
    };
    let mut deserializer =
        ron::Deserializer::from_str_with_options(text, &options).map_err(|e| syntax(e, String::new()))?;
    let value = serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
        let path = e.path().to_string();
        let spanned = deserializer.span_error(e.into_inner());
        syntax(spanned, path)
    })?;
    deserializer.end().map_err(|e| syntax(deserializer.span_error(e), String::new()))?;
    Ok(value)
}
