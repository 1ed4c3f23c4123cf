//! The stress summary: counts, distributions, the paired comparison, and `merge`.

use super::{EpisodeRecord, Shard};
use crate::config::{Config, Preset};
use crate::harness::ControllerKind;
use crate::paper::action_selection::SelectionRule;
use crate::scenario::Density;
use crate::sim::Outcome;
use crate::sim::Verdict;
use serde::{Deserialize, Serialize};

/// min, median, p95 and max of a sample (nearest rank; all 0 for an empty sample).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Distribution {
    /// Smallest value.
    #[serde(with = "crate::math::infinity_as_null")]
    pub min: f64,
    /// Median (nearest rank).
    #[serde(with = "crate::math::infinity_as_null")]
    pub median: f64,
    /// 95th percentile (nearest rank).
    #[serde(with = "crate::math::infinity_as_null")]
    pub p95: f64,
    /// Largest value.
    #[serde(with = "crate::math::infinity_as_null")]
    pub max: f64,
}

impl Distribution {
    /// The distribution of `values` (NaNs sort last).
    pub fn of(mut values: Vec<f64>) -> Self {
        if values.is_empty() {
            return Self::default();
        }
        values.sort_by(f64::total_cmp);
        let rank = |q: f64| values[((q * values.len() as f64).ceil() as usize).clamp(1, values.len()) - 1];
        Self { min: values[0], median: rank(0.5), p95: rank(0.95), max: values[values.len() - 1] }
    }
}

/// Counts and distributions over a set of episodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Episodes.
    pub maps: usize,
    /// Reached the target without collision.
    pub reached: usize,
    /// Verdict `collision`.
    pub collisions: usize,
    /// Verdict `margin`.
    pub margin_runs: usize,
    /// Outcome `timeout`.
    pub timeouts: usize,
    /// Outcome `stuck`.
    pub stuck: usize,
    /// Outcome `unreachable` (guidance found no path).
    #[serde(default)]
    pub unreachable: usize,
    /// reached / maps.
    pub success_rate: f64,
    /// Path length \[m\], reached runs.
    pub path_length_m: Distribution,
    /// Simulated time \[s\], reached runs.
    pub sim_time_s: Distribution,
    /// Minimum clearance \[m\], all runs.
    pub min_clearance_m: Distribution,
    /// Largest tracking error during avoidance \[m\], all runs.
    pub max_tracking_error_m: Distribution,
    /// Mean tracking error during avoidance \[m\], runs that avoided something.
    pub mean_tracking_error_m: Distribution,
    /// Mean controller step \[ns\] per episode (wall clock).
    pub controller_step_ns: Distribution,
    /// Planning time per episode \[ms\] and its share of the episodes' wall time, under
    /// guidance (`None`: no episode planned). Wall clock.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planning: Option<PlanningCost>,
    /// Mean of BARN's metric over the episodes on BARN maps (`None`: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub barn_metric_mean: Option<f64>,
}

impl Summary {
    /// The summary of `episodes`.
    pub fn of(episodes: &[EpisodeRecord]) -> Self {
        let count = |f: &dyn Fn(&EpisodeRecord) -> bool| episodes.iter().filter(|e| f(e)).count();
        let reached = count(&|e| !e.failed());
        let ok: Vec<&EpisodeRecord> = episodes.iter().filter(|e| !e.failed()).collect();
        Self {
            maps: episodes.len(),
            reached,
            collisions: count(&|e| e.verdict == Verdict::Collision),
            margin_runs: count(&|e| e.verdict == Verdict::Margin),
            timeouts: count(&|e| e.outcome == Outcome::Timeout),
            stuck: count(&|e| e.outcome == Outcome::Stuck),
            unreachable: count(&|e| e.outcome == Outcome::Unreachable),
            success_rate: if episodes.is_empty() { 0.0 } else { reached as f64 / episodes.len() as f64 },
            path_length_m: Distribution::of(ok.iter().map(|e| e.path_length_m).collect()),
            sim_time_s: Distribution::of(ok.iter().map(|e| e.sim_time_s).collect()),
            min_clearance_m: Distribution::of(episodes.iter().map(|e| e.min_clearance_m).collect()),
            max_tracking_error_m: Distribution::of(episodes.iter().map(|e| e.max_tracking_error_m).collect()),
            mean_tracking_error_m: Distribution::of(
                episodes.iter().filter(|e| e.mean_tracking_error_m > 0.0).map(|e| e.mean_tracking_error_m).collect(),
            ),
            controller_step_ns: Distribution::of(episodes.iter().map(|e| e.controller_step_ns).collect()),
            planning: PlanningCost::of(episodes),
            barn_metric_mean: {
                let metrics: Vec<f64> = episodes.iter().filter_map(|e| e.barn_metric).collect();
                (!metrics.is_empty()).then(|| metrics.iter().sum::<f64>() / metrics.len() as f64)
            },
        }
    }
}

/// What guidance's planning cost (wall clock).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanningCost {
    /// Planning time per episode, replans included \[ms\].
    pub per_episode_ms: Distribution,
    /// Σ planning time / Σ episode wall time.
    pub share_of_wall_time: f64,
    /// Replans over all episodes.
    pub replans: u64,
    /// Episodes whose plan ran out of its budget (run reactive).
    #[serde(default)]
    pub undecided: usize,
}

impl PlanningCost {
    fn of(episodes: &[EpisodeRecord]) -> Option<Self> {
        let planned: Vec<&EpisodeRecord> = episodes.iter().filter(|e| e.plan != crate::sim::PlanStatus::Off).collect();
        if planned.is_empty() {
            return None;
        }
        let wall: f64 = planned.iter().map(|e| e.wall_ms).sum();
        let planning: f64 = planned.iter().map(|e| e.planning_ms).sum();
        Some(Self {
            per_episode_ms: Distribution::of(planned.iter().map(|e| e.planning_ms).collect()),
            share_of_wall_time: if wall > 0.0 { planning / wall } else { 0.0 },
            replans: planned.iter().map(|e| e.replans as u64).sum(),
            undecided: planned.iter().filter(|e| e.plan == crate::sim::PlanStatus::Undecided).count(),
        })
    }
}

/// The paper's claim at scale: standard against proposed on the same maps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// Maps both rules reached.
    pub paired_maps: usize,
    /// Median of path(standard) / path(proposed) over the paired maps.
    pub ratio_median: f64,
    /// Mean of the same ratio.
    pub ratio_mean: f64,
    /// Share of the paired maps where proposed is shorter.
    pub proposed_shorter_share: f64,
    /// Success rate of proposed.
    pub proposed_success_rate: f64,
    /// Success rate of standard.
    pub standard_success_rate: f64,
    /// Collisions of standard (proposed's are in the main summary).
    pub standard_collisions: usize,
}

impl Comparison {
    /// Pairs the episodes by index.
    pub fn of(proposed: &[EpisodeRecord], standard: &[EpisodeRecord]) -> Self {
        let ratios: Vec<f64> = proposed
            .iter()
            .zip(standard)
            .filter(|(p, s)| p.index == s.index && !p.failed() && !s.failed())
            .map(|(p, s)| s.path_length_m / p.path_length_m)
            .collect();
        let n = ratios.len();
        let rate = |e: &[EpisodeRecord]| Summary::of(e).success_rate;
        Self {
            paired_maps: n,
            ratio_median: Distribution::of(ratios.clone()).median,
            ratio_mean: if n == 0 { 0.0 } else { ratios.iter().sum::<f64>() / n as f64 },
            proposed_shorter_share: if n == 0 {
                0.0
            } else {
                ratios.iter().filter(|&&r| r > 1.0).count() as f64 / n as f64
            },
            proposed_success_rate: rate(proposed),
            standard_success_rate: rate(standard),
            standard_collisions: standard.iter().filter(|e| e.verdict == Verdict::Collision).count(),
        }
    }
}

/// Several controllers on the same maps (`stress --controllers hybrid,dwa`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerComparison {
    /// (controller, its summary), in the order given.
    pub summaries: Vec<(ControllerKind, Summary)>,
    /// Map indices where at least one controller succeeded and at least one failed.
    pub split_maps: Vec<usize>,
}

impl ControllerComparison {
    /// Pairs the controllers' episodes by map index.
    pub fn of(runs: &[(ControllerKind, Vec<EpisodeRecord>)]) -> Self {
        let summaries = runs.iter().map(|(kind, e)| (*kind, Summary::of(e))).collect();
        let mut split_maps = Vec::new();
        if let Some((_, first)) = runs.first() {
            for (k, e) in first.iter().enumerate() {
                let outcomes: Vec<bool> = runs.iter().filter_map(|(_, r)| r.get(k).map(|x| x.failed())).collect();
                if outcomes.iter().any(|&f| f) && outcomes.iter().any(|&f| !f) {
                    split_maps.push(e.index);
                }
            }
        }
        Self { summaries, split_maps }
    }
}

/// What a batch was: everything that can change a result, so that two shard reports belong
/// together exactly when their settings are equal (the batch's fingerprint; `merge` names
/// the first field that differs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchSettings {
    /// Maps in the whole batch.
    pub batch_maps: usize,
    /// Base seed.
    pub seed: u64,
    /// Obstacles per map.
    pub obstacles: usize,
    /// Where the maps came from: `sparse|dense` clutter, or `map-set` files.
    pub density: MapSource,
    /// `proposed|standard` (proposed when comparing).
    pub selection: SelectionRule,
    /// `hybrid|fuzzy|dwa`: the controller of the main run.
    pub controller: ControllerKind,
    /// `paper|hybridnav`: the preset the config was read over.
    pub preset: Preset,
    /// Whether both rules ran.
    pub compare: bool,
    /// For a batch over map files: their count and fingerprint (`None`: generated maps).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map_set: Option<String>,
    /// The controllers run after the main one on the same maps (`--controllers`), in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub other_controllers: Vec<ControllerKind>,
    /// The effective configuration every episode ran with: the preset overlaid with
    /// `--config`, the guidance, disturbance and tracker options applied.
    pub config: Config,
}

/// Where a batch's maps came from (the report's `density` key).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MapSource {
    /// Generated clutter, convergence circles apart.
    Sparse,
    /// Generated clutter, only bodies apart.
    Dense,
    /// Map files.
    MapSet,
}

impl MapSource {
    /// The source of maps generated at `density`.
    pub fn generated(density: Density) -> Self {
        match density {
            Density::Sparse => MapSource::Sparse,
            Density::Dense => MapSource::Dense,
        }
    }

    /// `"sparse"`, `"dense"` or `"map-set"`.
    pub fn label(self) -> &'static str {
        match self {
            MapSource::Sparse => "sparse",
            MapSource::Dense => "dense",
            MapSource::MapSet => "map-set",
        }
    }
}

/// A map of a map set that did not load: the batch went on without it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct UnloadedMap {
    /// Map index in the batch.
    pub index: usize,
    /// The file.
    pub file: String,
    /// Why it did not load.
    pub error: String,
}

/// The `stress --json` object: settings, summary, optional comparison, wall clock, and the
/// episodes themselves (so that shard reports merge exactly).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StressReport {
    /// The batch.
    #[serde(flatten)]
    pub batch: BatchSettings,
    /// The shard this report covers (`None` once merged or unsharded).
    pub shard: Option<Shard>,
    /// The summary.
    #[serde(flatten)]
    pub summary: Summary,
    /// standard vs proposed, with `--compare`.
    pub comparison: Option<Comparison>,
    /// With `--controllers`, each controller's summary on the same maps and the maps where
    /// some succeeded and others did not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controllers: Option<ControllerComparison>,
    /// Episodes per second of wall time (not deterministic).
    pub episodes_per_s: f64,
    /// Wall time \[s\] (summed over shards when merged; not deterministic).
    pub wall_time_s: f64,
    /// Episodes per rapier world (`--world-batch`; how the batch ran, not what it found).
    #[serde(default)]
    pub world_batch: usize,
    /// Episodes the shared worlds handed back to run alone (summed over shards; depends on
    /// `--world-batch`, so not part of determinism).
    #[serde(default)]
    pub ran_alone: usize,
    /// Every episode, in index order.
    pub episodes: Vec<EpisodeRecord>,
    /// With `--compare`, the standard rule's episodes.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub compare_episodes: Vec<EpisodeRecord>,
    /// With `--controllers`, the episodes of each controller after the first (the first's
    /// are `episodes`), so that shard reports merge into the whole comparison.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub other_episodes: Vec<(ControllerKind, Vec<EpisodeRecord>)>,
    /// Maps of the set that did not load.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unloaded: Vec<UnloadedMap>,
}

impl StressReport {
    /// Builds the report from the episodes (sorted by index here).
    pub fn new(
        batch: BatchSettings,
        shard: Option<Shard>,
        mut episodes: Vec<EpisodeRecord>,
        mut compare_episodes: Vec<EpisodeRecord>,
        wall_time_s: f64,
    ) -> Self {
        episodes.sort_by_key(|e| e.index);
        compare_episodes.sort_by_key(|e| e.index);
        let comparison = batch.compare.then(|| Comparison::of(&episodes, &compare_episodes));
        let runs = episodes.len() + compare_episodes.len();
        Self {
            summary: Summary::of(&episodes),
            batch,
            shard,
            comparison,
            episodes_per_s: if wall_time_s > 0.0 { runs as f64 / wall_time_s } else { 0.0 },
            wall_time_s,
            world_batch: 1,
            ran_alone: 0,
            episodes,
            compare_episodes,
            unloaded: Vec::new(),
            controllers: None,
            other_episodes: Vec::new(),
        }
    }

    /// The report with every wall-clock figure zeroed: what must be identical run after run
    /// and for any thread count.
    pub fn deterministic_view(&self) -> Self {
        let mut r = self.clone();
        r.episodes_per_s = 0.0;
        r.wall_time_s = 0.0;
        (r.world_batch, r.ran_alone) = (0, 0);
        r.summary.controller_step_ns = Distribution::default();
        if let Some(p) = r.summary.planning.as_mut() {
            p.per_episode_ms = Distribution::default();
            p.share_of_wall_time = 0.0;
        }
        if let Some(c) = r.controllers.as_mut() {
            for (_, summary) in &mut c.summaries {
                summary.controller_step_ns = Distribution::default();
                if let Some(p) = summary.planning.as_mut() {
                    p.per_episode_ms = Distribution::default();
                    p.share_of_wall_time = 0.0;
                }
            }
        }
        let others = r.other_episodes.iter_mut().flat_map(|(_, e)| e.iter_mut());
        for e in r.episodes.iter_mut().chain(r.compare_episodes.iter_mut()).chain(others) {
            e.controller_step_ns = 0.0;
            e.planning_ms = 0.0;
            e.wall_ms = 0.0;
        }
        r
    }
}
