//! Stress testing in random clutter: many seeded maps run in parallel, summarised
//! deterministically, failures captured and shrunk, shards merged.

mod batch;
mod merge;
mod shard;
mod shrink;
pub mod slurm;
mod summary;

pub use batch::{
    BatchOutcome, BatchPlan, FailureJob, FailureRun, FailuresWritten, SplitFailure, rerun_failures, run_stress,
    stage_failures, write_failures,
};
pub use merge::MergeError;
pub use shard::{Shard, ShardError};
pub use shrink::{
    FailureFiles, FailureKind, failure_files, failure_stem, failure_texts, replay_command, settings_of, shrink,
};
pub use summary::{
    BatchSettings, Comparison, ControllerComparison, Distribution, MapSource, PlanningCost, StressReport, Summary,
    UnloadedMap,
};

use crate::harness::run_shared;
use crate::harness::{RunSettings, run_map};
use crate::paper::action_selection::SelectionRule;
use crate::scenario::Map;
use crate::scenario::{ClutterSpec, CrowdedError, generate};
use crate::sim::Verdict;
use crate::sim::plant::Regions;
use crate::sim::{EpisodeResult, Outcome, PlantKind};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};

/// One episode of a stress run: what the summary is computed from (and what `merge` reads).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// Map index in the batch (0-based).
    pub index: usize,
    /// Map seed.
    pub seed: u64,
    /// How it ended.
    pub outcome: Outcome,
    /// Certificate verdict.
    pub verdict: Verdict,
    /// Path length \[m\].
    pub path_length_m: f64,
    /// Simulated time \[s\].
    pub sim_time_s: f64,
    /// Minimum clearance \[m\] (+∞, written `null`, for a map without obstacles).
    #[serde(with = "crate::math::infinity_as_null")]
    pub min_clearance_m: f64,
    /// Control steps.
    pub steps: usize,
    /// Distance from the robot to the target when the run ended \[m\].
    #[serde(default)]
    pub final_distance_m: f64,
    /// Largest tracking error during avoidance \[m\].
    pub max_tracking_error_m: f64,
    /// Mean tracking error during avoidance \[m\].
    pub mean_tracking_error_m: f64,
    /// Mean controller step \[ns\] (wall clock: not part of determinism).
    pub controller_step_ns: f64,
    /// Wall-clock planning time under guidance \[ms\] (0 without; not part of determinism).
    #[serde(default)]
    pub planning_ms: f64,
    /// Length of the planned path under guidance \[m\] (0 without).
    #[serde(default)]
    pub planned_length_m: f64,
    /// Replans under guidance.
    #[serde(default)]
    pub replans: u32,
    /// What guidance planned (`off` without).
    #[serde(default)]
    pub plan: crate::sim::PlanStatus,
    /// Wall-clock time of the whole episode, planning included \[ms\] (not part of
    /// determinism).
    #[serde(default)]
    pub wall_ms: f64,
    /// The map file, for a batch over a map set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<String>,
    /// BARN's metric, for a map imported from BARN ([`crate::scenario::barn::metric`], success
    /// being ours: reached without collision; OT from the robot's `wheel_speed_max`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub barn_metric: Option<f64>,
}

impl EpisodeRecord {
    fn new(index: usize, seed: u64, r: &EpisodeResult, map: &Map, top_speed: f64) -> Self {
        let success = r.outcome == Outcome::Reached && r.verdict() != Verdict::Collision;
        Self {
            index,
            seed,
            outcome: r.outcome,
            verdict: r.verdict(),
            path_length_m: r.path_length_m,
            sim_time_s: r.sim_time_s,
            min_clearance_m: r.certificate.min_clearance,
            steps: r.steps,
            final_distance_m: r.final_distance_m,
            max_tracking_error_m: r.max_tracking_error_m,
            mean_tracking_error_m: r.mean_tracking_error_m,
            controller_step_ns: r.controller_step_ns,
            planning_ms: r.planning_ms,
            planned_length_m: r.planned_length_m,
            replans: r.replans,
            plan: r.plan,
            wall_ms: r.wall_ms,
            map: None,
            barn_metric: map
                .barn
                .map(|b| crate::scenario::barn::metric(success, r.sim_time_s, b.optimal_path_m, top_speed)),
        }
    }

    /// Whether the run failed: target not reached, or any collision.
    pub fn failed(&self) -> bool {
        self.outcome != Outcome::Reached || self.verdict == Verdict::Collision
    }
}

/// A batch: M maps from a base seed (see [`StressSpec::map_seed`]), one clutter spec, one setting.
#[derive(Debug, Clone)]
pub struct StressSpec {
    /// Number of maps M in the whole (unsharded) batch.
    pub maps: usize,
    /// Base seed S.
    pub seed: u64,
    /// The clutter generator's spec.
    pub clutter: ClutterSpec,
    /// Run settings (config, controller).
    pub settings: RunSettings,
    /// Which share of the maps this process runs.
    pub shard: Shard,
    /// Episodes that share one rapier world ([`crate::sim::world_batch`]); 1 runs each map
    /// in its own world, `None` the [`default_world_batch`] of the maps run. The results are
    /// the same either way.
    pub world_batch: Option<usize>,
}

impl StressSpec {
    /// The seed of map `index`: SplitMix64 of (S, i), so that batches from neighbouring base
    /// seeds do not share maps. `hybridnav gen --seed` with it rebuilds the map.
    pub fn map_seed(&self, index: usize) -> u64 {
        splitmix64(splitmix64(self.seed) ^ index as u64)
    }

    /// The world batch asked for `maps`: [`StressSpec::world_batch`], or their default.
    pub fn world_batch_for(&self, maps: &[(usize, Map)]) -> usize {
        self.world_batch.unwrap_or_else(|| default_world_batch(maps.iter().map(|(_, map)| map)))
    }

    /// The map of `index`.
    pub fn map(&self, index: usize) -> Result<Map, CrowdedError> {
        generate(self.map_seed(index), &self.clutter)
    }

    /// The indices this shard runs, in order.
    pub fn indices(&self) -> Vec<usize> {
        (self.shard.index..self.maps).step_by(self.shard.count).collect()
    }

    /// Checks that every map of this shard can be generated (before anything runs).
    pub fn generate_all(&self) -> Result<Vec<(usize, Map)>, CrowdedError> {
        self.indices().into_par_iter().map(|i| self.map(i).map(|m| (i, m))).collect()
    }

    /// Checks that every map of this shard can be generated, keeping none of them (for a
    /// batch larger than one process holds: what a Slurm script submits).
    ///
    /// # Errors
    /// The first map that cannot be generated.
    pub fn check_all(&self) -> Result<(), CrowdedError> {
        (self.shard.index..self.maps).into_par_iter().step_by(self.shard.count).try_for_each(|i| self.map(i).map(drop))
    }
}

/// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The most episodes [`default_world_batch`] puts in one rapier world.
pub const MAX_WORLD_BATCH: usize = 64;

/// The fewest episodes [`default_world_batch`] puts in one rapier world.
pub const MIN_WORLD_BATCH: usize = 16;

/// About how many obstacles [`default_world_batch`] lets one world hold.
pub const WORLD_OBSTACLE_BUDGET: usize = 4096;

/// Episodes per rapier world when `--world-batch` is not given: as many as keep about
/// [`WORLD_OBSTACLE_BUDGET`] obstacles in the world at the maps' mean, within
/// [`MIN_WORLD_BATCH`]..=[`MAX_WORLD_BATCH`]. The results do not depend on it.
///
/// NOTE: rapier's step costs a fixed 16 000 instructions or so a world plus about 3400 a
/// robot, so larger worlds are cheaper a robot-step until the robots' obstacles, their
/// compounds' trees and their controllers' state no longer fit the core's caches. Measured on
/// one core, wall time against K = 16: 1000 sparse maps (20 obstacles) 0.92× at K = 32, 0.87×
/// at 64, 0.92× at 128; 1000 dense maps (30) 0.98×, 0.92×, 0.94×; the 300 BARN worlds (264 on
/// average) 0.93–1.08× at 32, 1.16× at 64, 1.38× at 128 (re-measure with `stress --jobs 1
/// --world-batch K` on the same maps; docs/performance.md). Sparse and dense maps get 64,
/// BARN's 16.
pub fn default_world_batch<'a>(maps: impl IntoIterator<Item = &'a Map>) -> usize {
    let (count, obstacles) = maps.into_iter().fold((0, 0), |(n, o), map| (n + 1, o + map.obstacles.len()));
    let mean = obstacles.div_ceil(count.max(1)).max(1);
    (WORLD_OBSTACLE_BUDGET / mean).clamp(MIN_WORLD_BATCH, MAX_WORLD_BATCH)
}

/// Runs `maps` with `rule`, in parallel on the current rayon pool, calling `tick` after each.
/// The records come back in index order whatever the thread count or world batch.
pub fn run_batch(
    spec: &StressSpec,
    maps: &[(usize, Map)],
    rule: SelectionRule,
    tick: &(dyn Fn() + Sync),
) -> Vec<EpisodeRecord> {
    run_batch_counted(spec, maps, rule, tick).0
}

/// [`run_batch`], with how many episodes the shared worlds handed back to run alone
/// ([`crate::sim::world_batch`]; 0 with a world per episode).
pub fn run_batch_counted(
    spec: &StressSpec,
    maps: &[(usize, Map)],
    rule: SelectionRule,
    tick: &(dyn Fn() + Sync),
) -> (Vec<EpisodeRecord>, usize) {
    let mut settings = spec.settings.clone();
    settings.config.selection.rule = rule;
    let top_speed = settings.config.robot.wheel_speed_max;
    let world_batch = spec.world_batch_for(maps);
    if world_batch <= 1 || settings.plant != PlantKind::Rapier {
        let records = maps
            .par_iter()
            .map(|(index, map)| {
                let mut settings = settings.clone();
                settings.noise_seed = spec.map_seed(*index);
                let result = run_map(map, &settings, |_| {});
                tick();
                EpisodeRecord::new(*index, spec.map_seed(*index), &result, map, top_speed)
            })
            .collect();
        return (records, 0);
    }
    // One shared world per worker; each pulls the next map from one queue, so that the
    // workers finish together. Which world runs a map does not change its result.
    let regions = Regions::for_maps(maps.iter().map(|(_, m)| (m.start.position(), &m.obstacles[..])), &settings.config);
    let queue = AtomicUsize::new(0);
    let workers = rayon::current_num_threads().clamp(1, maps.len().max(1));
    let capacity = world_batch.min(maps.len().div_ceil(workers)).max(1);
    let alone = AtomicUsize::new(0);
    let mut records: Vec<(usize, EpisodeRecord)> = (0..workers)
        .into_par_iter()
        .flat_map_iter(|_| {
            let mut records = Vec::new();
            let next = || {
                let position = queue.fetch_add(1, Ordering::Relaxed);
                maps.get(position).map(|(index, map)| (position, map, spec.map_seed(*index)))
            };
            let rerun =
                run_shared(&settings.config, settings.controller, regions, capacity, next, |position, result| {
                    let (index, map) = &maps[position];
                    tick();
                    records
                        .push((position, EpisodeRecord::new(*index, spec.map_seed(*index), &result, map, top_speed)));
                });
            alone.fetch_add(rerun, Ordering::Relaxed);
            records
        })
        .collect();
    records.sort_by_key(|(position, _)| *position);
    (records.into_iter().map(|(_, record)| record).collect(), alone.into_inner())
}
