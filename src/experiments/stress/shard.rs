//! `--shard I/N`: which share of the maps one process runs, from the flag or from a cluster
//! scheduler's environment (Slurm job arrays, Kubernetes Indexed Jobs).

use serde::{Deserialize, Serialize};

/// Shard `index` of `count`: it owns the maps whose index ≡ `index` (mod `count`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 0-based shard index I.
    pub index: usize,
    /// Shard count N ≥ 1.
    pub count: usize,
}

/// A shard that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// Not of the form I/N with 0 ≤ I < N.
    #[error("shard {0:?} is not of the form I/N with 0 <= I < N")]
    Malformed(String),
    /// An environment variable that is not a number.
    #[error("environment variable {name}={value:?} is not a whole number")]
    BadVariable {
        /// The variable.
        name: &'static str,
        /// Its value.
        value: String,
    },
    /// An index from the environment without a count.
    #[error("{0} is set but the shard count is not: pass --shard-count N (or set SLURM_ARRAY_TASK_COUNT)")]
    MissingCount(&'static str),
}

impl Shard {
    /// The whole batch.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// How many of `maps` maps this shard runs.
    pub fn owned_of(&self, maps: usize) -> usize {
        if self.index >= maps { 0 } else { (maps - self.index).div_ceil(self.count) }
    }

    /// Whether this shard runs map `index`.
    pub fn owns(&self, index: usize) -> bool {
        index % self.count == self.index
    }

    /// Parses `I/N`.
    ///
    /// # Errors
    /// [`ShardError`] when the text is not `I/N` with I < N.
    pub fn parse(text: &str) -> Result<Self, ShardError> {
        let bad = || ShardError::Malformed(text.to_owned());
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        Self::new(index, count).ok_or_else(bad)
    }

    /// `Some` when 0 ≤ index < count.
    pub fn new(index: usize, count: usize) -> Option<Self> {
        (count >= 1 && index < count).then_some(Self { index, count })
    }

    /// The shard from a scheduler's environment, when it sets one: Slurm's
    /// `SLURM_ARRAY_TASK_ID` (less `SLURM_ARRAY_TASK_MIN`) of `SLURM_ARRAY_TASK_COUNT`, or
    /// Kubernetes' `JOB_COMPLETION_INDEX` of `count` (`--shard-count`). `env` looks a variable up.
    pub fn from_env(env: impl Fn(&str) -> Option<String>, count: Option<usize>) -> Result<Option<Self>, ShardError> {
        let number = |name: &'static str| -> Result<Option<usize>, ShardError> {
            match env(name) {
                None => Ok(None),
                Some(value) => value.trim().parse().map(Some).map_err(|_| ShardError::BadVariable { name, value }),
            }
        };
        let (index, var) = if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            (id.saturating_sub(min), "SLURM_ARRAY_TASK_ID")
        } else if let Some(id) = number("JOB_COMPLETION_INDEX")? {
            (id, "JOB_COMPLETION_INDEX")
        } else {
            return Ok(None);
        };
        let count = match count {
            Some(n) => n,
            None => number("SLURM_ARRAY_TASK_COUNT")?.ok_or(ShardError::MissingCount(var))?,
        };
        Self::new(index, count).map(Some).ok_or_else(|| ShardError::Malformed(format!("{index}/{count}")))
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}
