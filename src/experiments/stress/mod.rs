//! Stress testing in random clutter: many seeded maps run in parallel, summarised
//! deterministically, failures captured and shrunk, shards merged.

pub mod shard;
pub mod shrink;
pub mod summary;

pub use shard::Shard;
pub use summary::{Comparison, Distribution, StressReport, Summary};

use crate::paper::action_selection::SelectionRule;
use crate::scenario::clutter::{ClutterSpec, CrowdedError, generate};
use crate::scenario::map::Map;
use crate::sim::certificate::Verdict;
use crate::sim::episode::{EpisodeResult, Outcome, RunSettings, run_map};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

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
    pub plan: crate::sim::episode::PlanStatus,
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
}

impl StressSpec {
    /// The seed of map `index`: SplitMix64 of (S, i), so that batches from neighbouring base
    /// seeds do not share maps. `hybridnav gen --seed` with it rebuilds the map.
    pub fn map_seed(&self, index: usize) -> u64 {
        splitmix64(splitmix64(self.seed) ^ index as u64)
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
}

/// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Runs `maps` with `rule`, in parallel on the current rayon pool, calling `tick` after each.
/// The records come back in index order whatever the thread count.
pub fn run_batch(
    spec: &StressSpec,
    maps: &[(usize, Map)],
    rule: SelectionRule,
    tick: &(dyn Fn() + Sync),
) -> Vec<EpisodeRecord> {
    let mut settings = spec.settings.clone();
    settings.config.selection.rule = rule;
    maps.par_iter()
        .map(|(index, map)| {
            let mut settings = settings.clone();
            settings.noise_seed = spec.map_seed(*index);
            let result = run_map(map, &settings, |_| {});
            tick();
            EpisodeRecord::new(*index, spec.map_seed(*index), &result, map, settings.config.robot.wheel_speed_max)
        })
        .collect()
}
