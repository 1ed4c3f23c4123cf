//! `merge`: shard reports back into the report of the unsharded batch.

use super::{ControllerComparison, EpisodeRecord, StressReport};
use crate::escape::printable;
use crate::harness::ControllerKind;

/// Shard reports that do not add up to one batch. Reports are named as the caller named them
/// ([`StressReport::merge_named`]: their files, for `hybridnav merge`).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MergeError {
    /// Nothing to merge.
    #[error("no reports to merge")]
    Empty,
    /// A shard header that cannot be: its index not below its count.
    #[error("{report}: shard {index}/{count} is not a shard (the index must be below the count)")]
    BadShard {
        /// The report.
        report: String,
        /// Its index.
        index: usize,
        /// Its count.
        count: usize,
    },
    /// Reports of different batches: the first setting that differs.
    #[error("{report} belongs to another batch than {first}: {field} is {theirs} there, {ours} in {first}")]
    Mismatch {
        /// The report that differs.
        report: String,
        /// The first report.
        first: String,
        /// The setting, as a path into the report (`config.disturbance.wheel_noise`).
        field: String,
        /// Its value in the first report.
        ours: String,
        /// Its value in `report`.
        theirs: String,
    },
    /// Shards of different counts.
    #[error("{report} is shard {index}/{count}, but {first} is of {first_count} shards")]
    ShardCount {
        /// The report.
        report: String,
        /// Its index.
        index: usize,
        /// Its count.
        count: usize,
        /// The first sharded report.
        first: String,
        /// Its count.
        first_count: usize,
    },
    /// An episode in a report whose shard does not own it, or beyond the batch.
    #[error("{report}: map {index} is not of its shard {shard} of a batch of {maps} maps")]
    Foreign {
        /// The report.
        report: String,
        /// The map index.
        index: usize,
        /// The report's shard (`I/N`).
        shard: String,
        /// Maps in the batch.
        maps: usize,
    },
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
    /// Shards of one batch missing, by index (the first few).
    #[error("shards {} of {count} are missing", list(.missing, *.total))]
    MissingShards {
        /// The first missing shard indices (at most ten).
        missing: Vec<usize>,
        /// How many are missing in all.
        total: usize,
        /// The shard count.
        count: usize,
    },
    /// One shard given twice.
    #[error("shard {index}/{count} is given twice ({first} and {second})")]
    DuplicateShard {
        /// Its index.
        index: usize,
        /// The shard count.
        count: usize,
        /// The first report that is it.
        first: String,
        /// The second.
        second: String,
    },
}

/// The most shard indices a [`MergeError::MissingShards`] lists.
const LISTED: usize = 10;

fn list(indices: &[usize], total: usize) -> String {
    let shown: Vec<String> = indices.iter().map(usize::to_string).collect();
    if total > indices.len() { format!("{}, … ({total} in all)", shown.join(", ")) } else { shown.join(", ") }
}

/// The first place where `a` and `b` differ: (path, a's value, b's value).
fn first_difference(a: &serde_json::Value, b: &serde_json::Value, path: &str) -> Option<(String, String, String)> {
    use serde_json::Value;
    let join = |key: &str| if path.is_empty() { key.to_owned() } else { format!("{path}.{key}") };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys = x.keys().chain(y.keys().filter(|k| !x.contains_key(*k)));
            for key in keys {
                let none = Value::Null;
                let found = first_difference(x.get(key).unwrap_or(&none), y.get(key).unwrap_or(&none), &join(key));
                if found.is_some() {
                    return found;
                }
            }
            None
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            x.iter().zip(y).enumerate().find_map(|(i, (p, q))| first_difference(p, q, &format!("{path}[{i}]")))
        }
        _ if a == b => None,
        _ => {
            let show = |v: &Value| {
                let text = v.to_string();
                let text = if text.chars().count() > 60 {
                    format!("{}…", text.chars().take(60).collect::<String>())
                } else {
                    text
                };
                printable(&text).into_owned()
            };
            Some((if path.is_empty() { "the batch".into() } else { path.to_owned() }, show(a), show(b)))
        }
    }
}

impl StressReport {
    /// [`StressReport::merge_named`], the reports named `report 0`, `report 1`, ….
    ///
    /// # Errors
    /// As [`StressReport::merge_named`].
    pub fn merge(reports: Vec<StressReport>) -> Result<Self, MergeError> {
        Self::merge_named(reports.into_iter().enumerate().map(|(k, r)| (format!("report {k}"), r)).collect())
    }

    /// Combines shard reports into the report of the unsharded batch, the controllers'
    /// comparison included. Each report is named by its first element in messages.
    ///
    /// # Errors
    /// [`MergeError`] when there is nothing to merge, a shard header cannot be, the reports
    /// belong to different batches (naming the first setting that differs) or shard counts, a
    /// report holds a map its shard does not own, or a shard is missing or given twice.
    pub fn merge_named(reports: Vec<(String, StressReport)>) -> Result<Self, MergeError> {
        let (first_name, first) =
            reports.first().map(|(n, r)| (n.clone(), r.batch.clone())).ok_or(MergeError::Empty)?;
        check_headers(&reports)?;
        let fingerprint = serde_json::to_value(&first).unwrap_or_default();
        for (name, r) in &reports[1..] {
            if r.batch != first {
                let theirs = serde_json::to_value(&r.batch).unwrap_or_default();
                let (field, ours, theirs) = first_difference(&fingerprint, &theirs, "")
                    .unwrap_or_else(|| ("the batch".into(), "one value".into(), "another".into()));
                return Err(MergeError::Mismatch { report: name.clone(), first: first_name, field, ours, theirs });
            }
        }
        let mut episodes = Vec::new();
        let mut compare_episodes = Vec::new();
        let mut others: Vec<(ControllerKind, Vec<EpisodeRecord>)> =
            first.other_controllers.iter().map(|&k| (k, Vec::new())).collect();
        let mut unloaded = Vec::new();
        let mut wall = 0.0;
        let (mut world_batch, mut ran_alone) = (1, 0);
        for (_, r) in reports {
            wall += r.wall_time_s;
            world_batch = world_batch.max(r.world_batch);
            ran_alone += r.ran_alone;
            episodes.extend(r.episodes);
            compare_episodes.extend(r.compare_episodes);
            for (kind, records) in r.other_episodes {
                if let Some((_, all)) = others.iter_mut().find(|(k, _)| *k == kind) {
                    all.extend(records);
                }
            }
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
        let main = first.controller;
        let mut merged = Self::new(first, None, episodes, compare_episodes, wall);
        merged.unloaded = unloaded;
        (merged.world_batch, merged.ran_alone) = (world_batch, ran_alone);
        if !others.is_empty() {
            for (_, records) in &mut others {
                records.sort_by_key(|e| e.index);
            }
            let runs: Vec<_> = std::iter::once((main, merged.episodes.clone())).chain(others.iter().cloned()).collect();
            merged.controllers = Some(ControllerComparison::of(&runs));
            merged.other_episodes = others;
        }
        Ok(merged)
    }
}

/// Checks every report's shard header and episodes against it, without allocating by any
/// number the reports hold: an index below its count, one count for all, no shard twice,
/// none missing, each episode owned by its report's shard.
fn check_headers(reports: &[(String, StressReport)]) -> Result<(), MergeError> {
    for (name, r) in reports {
        let Some(shard) = r.shard else { continue };
        if shard.count == 0 || shard.index >= shard.count {
            return Err(MergeError::BadShard { report: name.clone(), index: shard.index, count: shard.count });
        }
        let maps = r.batch.batch_maps;
        let others = r.other_episodes.iter().flat_map(|(_, e)| e);
        let indices = r.episodes.iter().chain(&r.compare_episodes).chain(others).map(|e| e.index);
        if let Some(index) = indices.chain(r.unloaded.iter().map(|u| u.index)).find(|&i| i >= maps || !shard.owns(i)) {
            return Err(MergeError::Foreign { report: name.clone(), index, shard: shard.to_string(), maps });
        }
    }
    let Some((first, count)) = reports.iter().find_map(|(n, r)| r.shard.map(|s| (n, s.count))) else {
        return Ok(());
    };
    let mut seen: Vec<(usize, &str)> = Vec::with_capacity(reports.len());
    for (name, r) in reports {
        let Some(shard) = r.shard else { continue };
        if shard.count != count {
            return Err(MergeError::ShardCount {
                report: name.clone(),
                index: shard.index,
                count: shard.count,
                first: first.clone(),
                first_count: count,
            });
        }
        if let Some((_, earlier)) = seen.iter().find(|(i, _)| *i == shard.index) {
            return Err(MergeError::DuplicateShard {
                index: shard.index,
                count,
                first: (*earlier).to_owned(),
                second: name.clone(),
            });
        }
        seen.push((shard.index, name));
    }
    if seen.len() < count && reports.iter().all(|(_, r)| r.batch == reports[0].1.batch) {
        seen.sort_unstable();
        let mut next = seen.iter().map(|(i, _)| *i).peekable();
        let missing: Vec<usize> = (0..count)
            .filter(|i| {
                while next.peek().is_some_and(|s| s < i) {
                    next.next();
                }
                next.peek() != Some(i)
            })
            .take(LISTED)
            .collect();
        return Err(MergeError::MissingShards { missing, total: count - seen.len(), count });
    }
    Ok(())
}
