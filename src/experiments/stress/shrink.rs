//! Failure capture: failing maps written as replayable RON, each with a shrunk copy (greedy
//! delta debugging over its obstacles).

use super::EpisodeRecord;
use crate::escape::shell_word;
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
/// disturbances, tracker and selection rule included), the controller and the noise seed. The
/// paths are quoted for the shell ([`shell_word`]), so the line can be pasted as it is.
pub fn replay_command(map_file: &Path, config_file: &Path, settings: &RunSettings) -> String {
    format!(
        "hybridnav run {} --config {} --controller {} --noise-seed {}",
        shell_word(&map_file.display().to_string()),
        shell_word(&config_file.display().to_string()),
        settings.controller.label(),
        settings.noise_seed
    )
}

/// The header written at the top of a failure file (one line each: the replay command is
/// quoted, so it holds no newline).
fn header(record: &EpisodeRecord, what: &str, replay: &str, preset: &str) -> String {
    format!(
        "// hybridnav stress failure ({what}): seed {}, outcome {}, verdict {}, preset {preset}\n// replay: {replay}\n",
        record.seed,
        record.outcome.label(),
        record.verdict.label(),
    )
}

/// The three files of one failure: the map as it ran, its shrunk copy, and the complete
/// configuration both ran with.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FailureFiles {
    /// `STEM.ron`.
    pub map: PathBuf,
    /// `STEM-shrunk.ron`.
    pub shrunk: PathBuf,
    /// `STEM.config.ron`.
    pub config: PathBuf,
}

impl FailureFiles {
    fn in_dir(dir: &Path, stem: &str) -> Self {
        Self {
            map: dir.join(format!("{stem}.ron")),
            shrunk: dir.join(format!("{stem}-shrunk.ron")),
            config: dir.join(format!("{stem}.config.ron")),
        }
    }

    fn all(&self) -> [&Path; 3] {
        [&self.map, &self.shrunk, &self.config]
    }
}

/// The stem of a failure's files: `seed-S-OUTCOME` for a generated map (`gen --seed S` rebuilds
/// it), `STEM-OUTCOME` for a map file, its stem kept to `[A-Za-z0-9._-]` (anything else
/// becomes `_`, so that a name can go into a header and a shell line as it is).
pub fn failure_stem(record: &EpisodeRecord) -> String {
    let name = record.map.as_deref().and_then(|m| Path::new(m).file_stem()).map(|s| {
        s.to_string_lossy()
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() || "._-".contains(c) { c } else { '_' })
            .collect::<String>()
    });
    format!("{}-{}", name.unwrap_or_else(|| format!("seed-{}", record.seed)), record.outcome.label())
}

/// The files of each failure of `records` in `dir`, named [`failure_stem`] with a suffix that
/// neither collides with another failure nor replaces a file already there. `rank(record)` is
/// `(rank, count)` of [`crate::scenario::MapSet::stem_ranks`] (`(0, 1)` for a generated map):
/// the map of rank r tries `-k` for k = r + 1, r + 1 + count, r + 1 + 2·count, … (k = 1
/// unwritten), so maps that share a stem never pick one name, even in shards run at once.
pub fn failure_files(
    dir: &Path,
    records: &[&EpisodeRecord],
    rank: &dyn Fn(&EpisodeRecord) -> (usize, usize),
) -> Vec<FailureFiles> {
    let mut taken = std::collections::HashSet::new();
    records
        .iter()
        .map(|record| {
            let stem = failure_stem(record);
            let (first, stride) = rank(record);
            (0..)
                .map(|j| first + 1 + j * stride.max(1))
                .map(|k| if k == 1 { stem.clone() } else { format!("{stem}-{k}") })
                .map(|stem| FailureFiles::in_dir(dir, &stem))
                .find(|files| {
                    files.all().iter().all(|f| std::fs::symlink_metadata(f).is_err()) && taken.insert(files.map.clone())
                })
                .expect("some suffix is free")
        })
        .collect()
}

/// The contents of the failure of `record` on `map`, for `files`: the map and its shrunk copy,
/// each with a header holding the exact replay command, and the complete configuration both
/// ran with. `batch` is the batch's settings (the map's noise seed is applied here, and
/// shrinking uses the same settings); `preset` names the preset the config was read over.
///
/// # Errors
/// When a map or the config cannot be written as RON.
pub fn failure_texts(
    files: &FailureFiles,
    record: &EpisodeRecord,
    map: &Map,
    batch: &RunSettings,
    preset: &str,
) -> Result<[(PathBuf, String); 3], ron::Error> {
    let settings = settings_of(record, batch);
    let name = |p: &Path| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let config = format!(
        "// the configuration of {} and {}\n{}\n",
        name(&files.map),
        name(&files.shrunk),
        settings.config.to_ron_string()?
    );
    let text = |m: &Map, file: &Path, what: &str| -> Result<String, ron::Error> {
        let replay = replay_command(file, &files.config, &settings);
        Ok(format!("{}{}\n", header(record, what, &replay, preset), m.to_ron_string()?))
    };
    let full = text(map, &files.map, "as generated")?;
    let mut shrunk = shrink(map, &settings, FailureKind::of(record));
    shrunk.name = Some(format!("{}-shrunk", map.name.as_deref().unwrap_or("map")));
    let what = format!("shrunk from {} to {} obstacles", map.obstacles.len(), shrunk.obstacles.len());
    let small = text(&shrunk, &files.shrunk, &what)?;
    Ok([(files.map.clone(), full), (files.shrunk.clone(), small), (files.config.clone(), config)])
}
