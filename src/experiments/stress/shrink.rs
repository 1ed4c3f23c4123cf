//! Failure capture: failing maps written as replayable RON, each with a shrunk copy (greedy
//! delta debugging over its obstacles).

use super::EpisodeRecord;
use crate::scenario::map::Map;
use crate::sim::certificate::Verdict;
use crate::sim::episode::{Outcome, RunSettings, run_map};
use std::path::{Path, PathBuf};

/// How a run failed: its outcome, and whether it collided.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FailureKind {
    /// The outcome.
    pub outcome: Outcome,
    /// Whether the certificate said collision.
    pub collided: bool,
}

impl FailureKind {
    /// The failure of a record.
    pub fn of(record: &EpisodeRecord) -> Self {
        Self { outcome: record.outcome, collided: record.verdict == Verdict::Collision }
    }

    /// Whether running `map` fails this same way.
    pub fn reproduces(&self, map: &Map, settings: &RunSettings) -> bool {
        let r = run_map(map, settings, |_| {});
        r.outcome == self.outcome && (r.verdict() == Verdict::Collision) == self.collided
    }
}

/// The smallest subset of `map`'s obstacles (greedy: drop one at a time while the failure
/// persists, until a pass drops none) that still fails as `kind`.
pub fn shrink(map: &Map, settings: &RunSettings, kind: FailureKind) -> Map {
    let mut current = map.clone();
    loop {
        let mut dropped = false;
        let mut i = 0;
        while i < current.obstacles.len() {
            let mut trial = current.clone();
            let _ = trial.obstacles.remove(i);
            if kind.reproduces(&trial, settings) {
                current = trial;
                dropped = true;
            } else {
                i += 1;
            }
        }
        if !dropped {
            return current;
        }
    }
}

/// The replay line written at the top of a failure file.
fn header(record: &EpisodeRecord, settings: &RunSettings, what: &str) -> String {
    let controller = settings.controller.label();
    format!(
        "// hybridnav stress failure ({what}): seed {}, outcome {}, verdict {}\n// replay: hybridnav run FILE --controller {controller} --selection {}\n",
        record.seed,
        record.outcome.label(),
        record.verdict.label(),
        settings.config.selection.rule.label()
    )
}

/// Writes `map` and its shrunk copy for a failing `record` into `dir`:
/// `seed-S-OUTCOME.ron` and `seed-S-OUTCOME-shrunk.ron`. Returns both paths.
pub fn write_failure(
    dir: &Path,
    record: &EpisodeRecord,
    map: &Map,
    settings: &RunSettings,
) -> std::io::Result<(PathBuf, PathBuf)> {
    let stem = format!("seed-{}-{}", record.seed, record.outcome.label());
    let full = dir.join(format!("{stem}.ron"));
    let small = dir.join(format!("{stem}-shrunk.ron"));
    let text = |m: &Map, what: &str| -> std::io::Result<String> {
        let body = m.to_ron_string().map_err(std::io::Error::other)?;
        Ok(format!("{}{body}\n", header(record, settings, what)))
    };
    std::fs::write(&full, text(map, "as generated")?)?;
    let mut shrunk = shrink(map, settings, FailureKind::of(record));
    shrunk.name = Some(format!("{}-shrunk", map.name.as_deref().unwrap_or("map")));
    std::fs::write(
        &small,
        text(&shrunk, &format!("shrunk from {} to {} obstacles", map.obstacles.len(), shrunk.obstacles.len()))?,
    )?;
    Ok((full, small))
}
