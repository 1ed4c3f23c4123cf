//! `merge`: shard reports back into the report of the unsharded batch.

use super::StressReport;

/// Shard reports that do not add up to one batch.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MergeError {
    /// Nothing to merge.
    #[error("no reports to merge")]
    Empty,
    /// Reports of different batches.
    #[error(
        "report {0} belongs to another batch (seed, maps, obstacles, density, selection, controller, preset or compare differ)"
    )]
    Mismatch(usize),
    /// A map index in two reports.
    #[error("map {0} appears in more than one report")]
    Duplicate(usize),
    /// Some maps missing.
    #[error("the reports hold {got} of the batch's {want} maps: a shard is missing")]
    Incomplete {
        /// Maps present.
        got: usize,
        /// Maps in the batch.
        want: usize,
    },
    /// Shards of one batch missing, by index.
    #[error("shards {} of {count} are missing", list(.missing))]
    MissingShards {
        /// The missing shard indices.
        missing: Vec<usize>,
        /// The shard count.
        count: usize,
    },
    /// One shard given twice.
    #[error("shard {index}/{count} is given twice (reports {first} and {second})")]
    DuplicateShard {
        /// Its index.
        index: usize,
        /// The shard count.
        count: usize,
        /// The first report's position (0-based).
        first: usize,
        /// The second report's position.
        second: usize,
    },
}

fn list(indices: &[usize]) -> String {
    indices.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")
}

impl StressReport {
    /// Combines shard reports into the report of the unsharded batch.
    ///
    /// # Errors
    /// [`MergeError`] when there is nothing to merge, when the reports belong to different
    /// batches or shard counts, or when a shard is missing or given twice.
    pub fn merge(reports: Vec<StressReport>) -> Result<Self, MergeError> {
        let first = reports.first().ok_or(MergeError::Empty)?.batch.clone();
        if let Some(count) = reports.iter().find_map(|r| r.shard.map(|s| s.count)) {
            let mut seen: Vec<Option<usize>> = vec![None; count];
            for (k, r) in reports.iter().enumerate() {
                let Some(shard) = r.shard.filter(|s| s.count == count) else { continue };
                if let Some(first) = seen[shard.index] {
                    return Err(MergeError::DuplicateShard { index: shard.index, count, first, second: k });
                }
                seen[shard.index] = Some(k);
            }
            let missing: Vec<usize> = (0..count).filter(|&i| seen[i].is_none()).collect();
            if !missing.is_empty() && reports.iter().all(|r| r.batch == first) {
                return Err(MergeError::MissingShards { missing, count });
            }
        }
        let mut episodes = Vec::new();
        let mut compare_episodes = Vec::new();
        let mut unloaded = Vec::new();
        let mut wall = 0.0;
        let (mut world_batch, mut ran_alone) = (1, 0);
        for (k, r) in reports.into_iter().enumerate() {
            if r.batch != first {
                return Err(MergeError::Mismatch(k));
            }
            wall += r.wall_time_s;
            world_batch = world_batch.max(r.world_batch);
            ran_alone += r.ran_alone;
            episodes.extend(r.episodes);
            compare_episodes.extend(r.compare_episodes);
            unloaded.extend(r.unloaded);
        }
        episodes.sort_by_key(|e| e.index);
        unloaded.sort_by_key(|u| u.index);
        let mut indices: Vec<usize> =
            episodes.iter().map(|e| e.index).chain(unloaded.iter().map(|u| u.index)).collect();
        indices.sort_unstable();
        if let Some(w) = indices.windows(2).find(|w| w[0] == w[1]) {
            return Err(MergeError::Duplicate(w[0]));
        }
        if indices.len() != first.batch_maps {
            return Err(MergeError::Incomplete { got: indices.len(), want: first.batch_maps });
        }
        let mut merged = Self::new(first, None, episodes, compare_episodes, wall);
        merged.unloaded = unloaded;
        (merged.world_batch, merged.ran_alone) = (world_batch, ran_alone);
        Ok(merged)
    }
}
