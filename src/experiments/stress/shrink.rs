//! Failure capture: failing maps written as replayable RON, each with a shrunk copy (greedy
//! delta debugging over its obstacles).

use super::EpisodeRecord;
use crate::harness::{RunSettings, run_map};
use crate::scenario::Map;
use crate::sim::Outcome;
use crate::sim::Verdict;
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

/// The settings a failure ran with: the batch's, with the map's own noise seed (what
/// [`super::run_batch`] gives each map).
pub fn settings_of(record: &EpisodeRecord, batch: &RunSettings) -> RunSettings {
    RunSettings { noise_seed: record.seed, ..batch.clone() }
}

/// The command that replays `map_file` exactly: its config file (every parameter, the
/// disturbances, tracker and selection rule included), the controller and the noise seed.
pub fn replay_command(map_file: &str, config_file: &str, settings: &RunSettings) -> String {
    format!(
        "hybridnav run {map_file} --config {config_file} --controller {} --noise-seed {}",
        settings.controller.label(),
        settings.noise_seed
    )
}

/// The header written at the top of a failure file.
fn header(record: &EpisodeRecord, what: &str, replay: &str, preset: &str) -> String {
    format!(
        "// hybridnav stress failure ({what}): seed {}, outcome {}, verdict {}, preset {preset}\n// replay: {replay}\n",
        record.seed,
        record.outcome.label(),
        record.verdict.label(),
    )
}

/// Writes the failure of `record` on `map` into `dir`: `seed-S-OUTCOME.ron` (for a map file,
/// `STEM-OUTCOME.ron`), its shrunk copy `…-shrunk.ron`, and `….config.ron`, the complete configuration
/// both ran with. Each map's header holds the exact replay command. `batch` is the batch's
/// settings (the map's noise seed is applied here, and shrinking uses the same settings);
/// `preset` names the preset the config was read over. Returns the two map paths.
///
/// # Errors
/// The first file that cannot be written.
pub fn write_failure(
    dir: &Path,
    record: &EpisodeRecord,
    map: &Map,
    batch: &RunSettings,
    preset: &str,
) -> std::io::Result<(PathBuf, PathBuf)> {
    let settings = settings_of(record, batch);
    // A generated map is named by its seed (`gen --seed S` rebuilds it), a map file by its stem.
    let name = record.map.as_deref().and_then(|m| Path::new(m).file_stem()).map(|s| s.to_string_lossy().into_owned());
    let stem = format!("{}-{}", name.unwrap_or_else(|| format!("seed-{}", record.seed)), record.outcome.label());
    let full = dir.join(format!("{stem}.ron"));
    let small = dir.join(format!("{stem}-shrunk.ron"));
    let config = dir.join(format!("{stem}.config.ron"));
    let config_text = settings.config.to_ron_string().map_err(std::io::Error::other)?;
    std::fs::write(&config, format!("// the configuration of {stem}.ron and {stem}-shrunk.ron\n{config_text}\n"))?;
    let text = |m: &Map, file: &Path, what: &str| -> std::io::Result<String> {
        let body = m.to_ron_string().map_err(std::io::Error::other)?;
        let replay = replay_command(&file.display().to_string(), &config.display().to_string(), &settings);
        Ok(format!("{}{body}\n", header(record, what, &replay, preset)))
    };
    std::fs::write(&full, text(map, &full, "as generated")?)?;
    let mut shrunk = shrink(map, &settings, FailureKind::of(record));
    shrunk.name = Some(format!("{}-shrunk", map.name.as_deref().unwrap_or("map")));
    let what = format!("shrunk from {} to {} obstacles", map.obstacles.len(), shrunk.obstacles.len());
    std::fs::write(&small, text(&shrunk, &small, &what)?)?;
    Ok((full, small))
}
