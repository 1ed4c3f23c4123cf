//! One `stress` invocation's experiment: the batch under its rule (and the `standard` rule
//! with `compare`), further controllers on the same maps, the report, and the failures to
//! keep. The command line only parses, reports progress and writes what this returns.

use super::{
    BatchSettings, ControllerComparison, EpisodeRecord, FailureFiles, Shard, StressReport, StressSpec, UnloadedMap,
    failure_files, failure_texts, run_batch, run_batch_counted, settings_of,
};
use crate::files::{OutputError, Outputs};
use crate::guidance::{Polyline, planned_line};
use crate::harness::{ControllerKind, RunSettings, run_map};
use crate::paper::action_selection::SelectionRule;
use crate::scenario::{Map, MapSet};
use crate::sim::{EpisodeResult, StepRecord};
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;

/// What a `stress` batch runs.
#[derive(Debug, Clone, Copy)]
pub struct BatchPlan<'a> {
    /// The batch: maps, seeds, settings, shard.
    pub spec: &'a StressSpec,
    /// The maps this process runs, with their batch indices.
    pub maps: &'a [(usize, Map)],
    /// The rule of the main run (`proposed` when comparing rules).
    pub rule: SelectionRule,
    /// Also run the `standard` rule on the same maps (`--compare`).
    pub compare: bool,
    /// Further controllers to run on the same maps (`--controllers hybrid,dwa`: `[Dwa]`).
    pub others: &'a [ControllerKind],
}

/// A map where another controller succeeded and this one failed: kept under the
/// controller's name.
#[derive(Debug, Clone)]
pub struct SplitFailure {
    /// The controller that failed.
    pub controller: ControllerKind,
    /// Its episode.
    pub record: EpisodeRecord,
    /// The map's position in [`BatchPlan::maps`].
    pub position: usize,
    /// The settings it ran under.
    pub settings: RunSettings,
}

/// What a batch found.
#[derive(Debug, Clone)]
pub struct BatchOutcome {
    /// The `stress --json` report.
    pub report: StressReport,
    /// The maps of [`SplitFailure`].
    pub split_failures: Vec<SplitFailure>,
}

/// Runs `plan` on the current rayon pool. `label` names each record's map (a map set's file)
/// before it is summarised; `tick` is called once per episode of the main and compared runs.
pub fn run_stress(
    plan: &BatchPlan,
    batch: BatchSettings,
    unloaded: Vec<UnloadedMap>,
    label: &dyn Fn(&mut [EpisodeRecord]),
    tick: &(dyn Fn() + Sync),
) -> BatchOutcome {
    let BatchPlan { spec, maps, rule, .. } = *plan;
    let started = Instant::now();
    let (mut episodes, alone) = run_batch_counted(spec, maps, rule, tick);
    let (mut compare_episodes, compare_alone) =
        if plan.compare { run_batch_counted(spec, maps, SelectionRule::Standard, tick) } else { (Vec::new(), 0) };
    label(&mut episodes);
    label(&mut compare_episodes);
    let wall = started.elapsed().as_secs_f64();
    let shard = (spec.shard != Shard::ALL).then_some(spec.shard);
    let mut report = StressReport::new(batch, shard, episodes, compare_episodes, wall);
    (report.world_batch, report.ran_alone) = (spec.world_batch_for(maps), alone + compare_alone);
    report.unloaded = unloaded;
    let mut split_failures = Vec::new();
    if !plan.others.is_empty() {
        let mut runs = vec![(spec.settings.controller, report.episodes.clone())];
        for &kind in plan.others {
            let mut other = spec.clone();
            other.settings.controller = kind;
            let mut records = run_batch(&other, maps, rule, &|| {});
            label(&mut records);
            runs.push((kind, records));
        }
        let comparison = ControllerComparison::of(&runs);
        for (kind, records) in runs.iter().skip(1) {
            let settings = RunSettings { controller: *kind, ..spec.settings.clone() };
            // Records come back in index order, like the maps.
            for (position, r) in records.iter().enumerate() {
                if comparison.split_maps.contains(&r.index) && r.failed() {
                    split_failures.push(SplitFailure {
                        controller: *kind,
                        record: r.clone(),
                        position,
                        settings: settings.clone(),
                    });
                }
            }
        }
        report.controllers = Some(comparison);
        report.other_episodes = runs.into_iter().skip(1).collect();
    }
    BatchOutcome { report, split_failures }
}

/// How many failure files [`write_failures`] wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FailuresWritten {
    /// Failing maps of the main run (each with a shrunk copy).
    pub failing: usize,
    /// Maps where another controller succeeded, under `dir/<controller>/`.
    pub split: usize,
}

/// Stages every failing map of `outcome` in `dir` (the map, a shrunk copy, the config and a
/// replay command: [`failure_texts`]), and the split failures under `dir/<controller>/`,
/// shrinking on the current rayon pool. The files appear when `outputs` is committed; their
/// names ([`failure_files`], ranked among the map set `set` when the maps are files) collide
/// neither with each other, nor across shards, nor with a file already there, and the commit
/// refuses to replace one that appeared meanwhile. `preset` names the preset the config was
/// read over.
///
/// # Errors
/// The first file that cannot be staged.
pub fn write_failures(
    dir: &Path,
    outcome: &BatchOutcome,
    maps: &[(usize, Map)],
    settings: &RunSettings,
    preset: &str,
    set: Option<&MapSet>,
    outputs: &mut Outputs,
) -> Result<FailuresWritten, OutputError> {
    outputs.dir(dir)?;
    let ranks = set.map(MapSet::stem_ranks);
    let rank = |r: &EpisodeRecord| ranks.as_ref().and_then(|ranks| ranks.get(r.index).copied()).unwrap_or((0, 1));
    let failing: Vec<_> = failing(maps, &outcome.report).collect();
    let records: Vec<&EpisodeRecord> = failing.iter().map(|(_, r)| *r).collect();
    let mut jobs: Vec<FailureJob> = failure_files(dir, &records, &rank)
        .into_iter()
        .zip(&failing)
        .map(|(files, (map, record))| (files, *record, *map, settings))
        .collect();
    let mut subs: Vec<ControllerKind> = Vec::new();
    for split in &outcome.split_failures {
        if !subs.contains(&split.controller) {
            subs.push(split.controller);
        }
    }
    for kind in subs {
        let sub = dir.join(kind.label());
        outputs.dir(&sub)?;
        let splits: Vec<&SplitFailure> = outcome.split_failures.iter().filter(|s| s.controller == kind).collect();
        let records: Vec<&EpisodeRecord> = splits.iter().map(|s| &s.record).collect();
        for (files, split) in failure_files(&sub, &records, &rank).into_iter().zip(splits) {
            jobs.push((files, &split.record, &maps[split.position].1, &split.settings));
        }
    }
    stage_failures(&jobs, preset, outputs)?;
    Ok(FailuresWritten { failing: failing.len(), split: outcome.split_failures.len() })
}

/// One failure to write: its files, episode, map and the batch settings it ran under.
pub type FailureJob<'a> = (FailureFiles, &'a EpisodeRecord, &'a Map, &'a RunSettings);

/// Stages each failure of `jobs` ([`failure_texts`]: shrunk on the current rayon pool) into
/// `outputs` as new files, never replacing one. `preset` names the preset the config was read
/// over.
///
/// # Errors
/// The first file that cannot be staged, or a map or config that cannot be written as RON.
pub fn stage_failures(jobs: &[FailureJob], preset: &str, outputs: &mut Outputs) -> Result<(), OutputError> {
    let texts: Vec<_> = jobs
        .par_iter()
        .map(|(files, record, map, settings)| failure_texts(files, record, map, settings, preset))
        .collect();
    for (text, (files, ..)) in texts.into_iter().zip(jobs) {
        let written = text
            .map_err(|e| OutputError::Io { path: files.map.display().to_string(), error: std::io::Error::other(e) })?;
        for (path, contents) in written {
            let slot = outputs.create_new(&path)?;
            outputs.write(slot, contents.as_bytes())?;
        }
    }
    Ok(())
}

/// The failing episodes of `report` with their maps, in index order (both are: the maps as
/// given, the episodes as sorted by the report).
fn failing<'m, 'r>(
    maps: &'m [(usize, Map)],
    report: &'r StressReport,
) -> impl Iterator<Item = (&'m Map, &'r EpisodeRecord)> {
    maps.iter().map(|(_, map)| map).zip(&report.episodes).filter(|(_, e)| e.failed())
}

/// A failing episode run again (the same map, settings and noise seed: the same run) with its
/// steps kept, and the path guidance planned first, for a replay.
#[derive(Debug, Clone)]
pub struct FailureRun<'a> {
    /// The batch's record of it.
    pub record: EpisodeRecord,
    /// Its map.
    pub map: &'a Map,
    /// The settings it ran under (its noise seed applied).
    pub settings: RunSettings,
    /// The run again.
    pub result: EpisodeResult,
    /// Every step of it.
    pub steps: Vec<StepRecord>,
    /// The polyline guidance followed first (`None` without guidance or a plan).
    pub planned: Option<Polyline>,
}

/// The first `max` failing episodes of `report` (in index order) run again on the current
/// rayon pool, for replays.
pub fn rerun_failures<'a>(
    maps: &'a [(usize, Map)],
    report: &StressReport,
    settings: &RunSettings,
    max: usize,
) -> Vec<FailureRun<'a>> {
    let failing: Vec<_> = failing(maps, report).take(max).collect();
    failing.par_iter().map(|&(map, record)| FailureRun::of(map, record, settings)).collect()
}

impl<'a> FailureRun<'a> {
    /// The episode of `record` on `map` run again under `batch` with the record's noise seed
    /// ([`settings_of`]: the same run), its steps kept.
    pub fn of(map: &'a Map, record: &EpisodeRecord, batch: &RunSettings) -> Self {
        let settings = settings_of(record, batch);
        let mut steps = Vec::new();
        let result = run_map(map, &settings, |r| steps.push(*r));
        let planned = planned_line(map, &settings.config);
        FailureRun { record: record.clone(), map, settings, result, steps, planned }
    }
}
