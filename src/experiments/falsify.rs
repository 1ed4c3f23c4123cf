//! Falsification: search a map's neighbourhood for a failure instead of waiting for one.
//!
//! A map's obstacles (centres within ±`move_m`, radii within ×(1 ± `resize`)), and optionally
//! its start and target, become a point x ∈ [−1, 1]^d; an episode on the map of x gives a
//! robustness value (the certified minimum clearance, the progress made, or minus the time
//! taken) that the search minimises. The search is the cross-entropy method (Rubinstein 1999,
//! a diagonal Gaussian refitted to each generation's best quarter), against random sampling
//! of the same box at the same budget. Each generation runs as one batch of shared rapier
//! worlds ([`super::stress::run_batch`]); the result is the same for any job count.

use super::stress::{EpisodeRecord, Shard, StressSpec, run_batch};
use crate::harness::RunSettings;
use crate::math::Real;
use crate::scenario::{ClutterSpec, Density, Map};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

/// What a search may change about the base map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SearchSpace {
    /// Each obstacle's centre moves within ±this on x and y \[m\].
    pub move_m: Real,
    /// Each obstacle's radius scales within ×(1 ± this).
    pub resize: Real,
    /// The start moves within ±this on x and y \[m\], its heading within ±π/4 · (this > 0).
    pub start_move_m: Real,
    /// The target moves within ±this on x and y \[m\].
    pub target_move_m: Real,
}

/// What the search minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// The certified minimum clearance \[m\]; a failed run counts 1 m lower.
    Clearance,
    /// The share of the start–target distance covered (1 reached, 0 none); a failed run counts 1
    /// lower.
    Progress,
    /// Minus the simulated time \[s\] (the search looks for slow runs); a failed run counts
    /// the time limit lower.
    Time,
}

impl Objective {
    /// `"clearance"`, `"progress"` or `"time"`.
    pub fn label(self) -> &'static str {
        match self {
            Objective::Clearance => "clearance",
            Objective::Progress => "progress",
            Objective::Time => "time",
        }
    }
}

/// How the search picks its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The cross-entropy method.
    Cem,
    /// Uniform random points of the box: the baseline.
    Random,
}

impl Method {
    /// `"cem"` or `"random"`.
    pub fn label(self) -> &'static str {
        match self {
            Method::Cem => "cem",
            Method::Random => "random",
        }
    }
}

/// A search: the base map, the space around it, objective, method, budget, seed, settings.
#[derive(Debug, Clone)]
pub struct FalsifySpec {
    /// The map searched around.
    pub base: Map,
    /// What may change.
    pub space: SearchSpace,
    /// What is minimised.
    pub objective: Objective,
    /// How points are picked.
    pub method: Method,
    /// Episodes in all (maps that are impossible, e.g. an obstacle over the start, count too).
    pub budget: usize,
    /// Points per generation.
    pub population: usize,
    /// Seed of the search (the episodes' noise seeds follow from it too).
    pub seed: u64,
    /// The run settings every episode uses.
    pub settings: RunSettings,
    /// Episodes per shared rapier world (`None`: the default).
    pub world_batch: Option<usize>,
    /// How many of the episodes that falsified are kept with their maps (the lowest values).
    pub keep: usize,
}

/// The best episode the search found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Best {
    /// Its robustness value.
    pub value: Real,
    /// Its point in [−1, 1]^d.
    pub point: Vec<Real>,
    /// Its episode.
    pub episode: EpisodeRecord,
}

/// One generation of the search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerationSummary {
    /// Episodes run so far, this generation's included.
    pub episodes: usize,
    /// The lowest value of this generation (`null`: every map of it impossible).
    #[serde(with = "crate::math::infinity_as_null")]
    pub lowest: Real,
    /// The lowest value so far (`null`: none yet).
    #[serde(with = "crate::math::infinity_as_null")]
    pub best_so_far: Real,
    /// Episodes that falsified so far.
    pub failures_so_far: usize,
}

/// The `falsify --json` object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FalsifyReport {
    /// `cem` or `random`.
    pub method: Method,
    /// What was minimised.
    pub objective: Objective,
    /// What could change.
    pub space: SearchSpace,
    /// Dimensions of the search.
    pub dimensions: usize,
    /// The search's seed.
    pub seed: u64,
    /// Points per generation.
    pub population: usize,
    /// Episodes run (impossible maps included).
    pub episodes: usize,
    /// Maps the search built that were impossible: not run (an obstacle over the start or the
    /// target), or without a path under guidance (`unreachable`). Neither counts as falsified.
    pub impossible: usize,
    /// Episodes that falsified the objective's property ([`falsifies`]: a collision, the target
    /// not reached, a timeout).
    pub failures: usize,
    /// Episodes that failed in any way (not reached, or a collision).
    pub failed_runs: usize,
    /// Episodes that collided.
    pub collisions: usize,
    /// The first episode (counting from 1) that falsified, `None` when none did.
    pub first_failure: Option<usize>,
    /// The base map's own value.
    pub base_value: Real,
    /// The lowest value found and its episode.
    pub best: Option<Best>,
    /// The lowest certified clearance of any episode \[m\].
    #[serde(with = "crate::math::infinity_as_null")]
    pub lowest_clearance_m: Real,
    /// One entry per generation.
    pub generations: Vec<GenerationSummary>,
    /// Episodes per second of wall time (not deterministic).
    pub episodes_per_s: f64,
    /// Wall time \[s\] (not deterministic).
    pub wall_time_s: f64,
}

/// An episode that falsified, with the map it ran on.
#[derive(Debug, Clone)]
pub struct Found {
    /// Its episode (`index`: its number in the search, from 0).
    pub episode: EpisodeRecord,
    /// Its robustness value.
    pub value: Real,
    /// The map.
    pub map: Map,
}

impl SearchSpace {
    /// The dimensions of the space around `map`.
    pub fn dimensions(&self, map: &Map) -> usize {
        let per_obstacle = 2 * usize::from(self.move_m > 0.0) + usize::from(self.resize > 0.0);
        per_obstacle * map.obstacles.len()
            + 3 * usize::from(self.start_move_m > 0.0)
            + 2 * usize::from(self.target_move_m > 0.0)
    }

    /// The map at point `x` ∈ [−1, 1]^d around `base`.
    pub fn apply(&self, base: &Map, x: &[Real]) -> Map {
        let mut map = base.clone();
        let mut next = x.iter().copied();
        let mut take = || next.next().unwrap_or(0.0);
        for o in &mut map.obstacles {
            if self.move_m > 0.0 {
                o.x += self.move_m * take();
                o.y += self.move_m * take();
            }
            if self.resize > 0.0 {
                o.radius *= 1.0 + self.resize * take();
            }
        }
        if self.start_move_m > 0.0 {
            map.start.x += self.start_move_m * take();
            map.start.y += self.start_move_m * take();
            map.start.heading += std::f64::consts::FRAC_PI_4 * take();
        }
        if self.target_move_m > 0.0 {
            map.target.x += self.target_move_m * take();
            map.target.y += self.target_move_m * take();
        }
        map
    }
}

/// Whether `e` falsifies the property `objective` stands for: a collision (clearance), the
/// target not reached (progress), a timeout (time).
pub fn falsifies(objective: Objective, e: &EpisodeRecord) -> bool {
    match objective {
        Objective::Clearance => e.verdict == crate::sim::Verdict::Collision,
        Objective::Progress => e.outcome != crate::sim::Outcome::Reached,
        Objective::Time => e.outcome == crate::sim::Outcome::Timeout,
    }
}

/// The robustness of `e` under `objective`, lower being closer to [`falsifies`]: the certified
/// minimum clearance (0 at a collision); the share of the start–target distance covered, 1
/// lower when the target was not reached; minus the simulated time, the time limit lower at a
/// timeout.
pub fn robustness(objective: Objective, e: &EpisodeRecord, start_distance: Real, time_limit: Real) -> Real {
    let penalty = |weight: Real| if falsifies(objective, e) { weight } else { 0.0 };
    match objective {
        Objective::Clearance => e.min_clearance_m.min(1.0) - penalty(e.final_distance_m / start_distance.max(1e-9)),
        Objective::Progress => 1.0 - e.final_distance_m / start_distance.max(1e-9) - penalty(1.0),
        Objective::Time => -e.sim_time_s - penalty(time_limit),
    }
}

/// The `keep` lowest values of `found` (ties: the earlier episode), lowest first.
fn keep_lowest(found: &mut Vec<Found>, keep: usize) {
    found.sort_by(|a, b| a.value.total_cmp(&b.value).then(a.episode.index.cmp(&b.episode.index)));
    found.truncate(keep);
}

/// A standard normal deviate by Box–Muller on the top 53 bits (the same for a seed whatever
/// the `rand` version).
fn gaussian(rng: &mut ChaCha8Rng) -> Real {
    let unit = |rng: &mut ChaCha8Rng| ((rng.next_u64() >> 11) as Real + 0.5) * (1.0 / (1u64 << 53) as Real);
    let (u1, u2) = (unit(rng), unit(rng));
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The cross-entropy method's state: a diagonal Gaussian over the box.
struct Cem {
    mean: Vec<Real>,
    sigma: Vec<Real>,
}

/// CEM's share of a generation refitted to, smoothing, first and smallest σ.
const ELITE_SHARE: Real = 0.2;
const SMOOTHING: Real = 0.9;
const SIGMA_START: Real = 1.0;
const SIGMA_MIN: Real = 0.02;

/// Episodes random sampling runs per batch (a multiple of the population).
const RANDOM_ROUND: usize = 1024;

impl Cem {
    fn new(d: usize) -> Self {
        Self { mean: vec![0.0; d], sigma: vec![SIGMA_START; d] }
    }

    fn sample(&self, rng: &mut ChaCha8Rng) -> Vec<Real> {
        self.mean.iter().zip(&self.sigma).map(|(m, s)| (m + s * gaussian(rng)).clamp(-1.0, 1.0)).collect()
    }

    /// Refits to the lowest [`ELITE_SHARE`] of the points of `scored` (point, value) that ran
    /// (an impossible map's value is infinite), smoothed; a generation of none leaves it be.
    fn refit(&mut self, scored: &[(Vec<Real>, Real)]) {
        let scored: Vec<&(Vec<Real>, Real)> = scored.iter().filter(|(_, v)| v.is_finite()).collect();
        if scored.is_empty() {
            return;
        }
        let mut order: Vec<usize> = (0..scored.len()).collect();
        order.sort_by(|&a, &b| scored[a].1.total_cmp(&scored[b].1).then(a.cmp(&b)));
        let elite = ((scored.len() as Real * ELITE_SHARE).ceil() as usize).clamp(1, scored.len());
        let chosen = &order[..elite];
        for k in 0..self.mean.len() {
            let values: Vec<Real> = chosen.iter().map(|&i| scored[i].0[k]).collect();
            let mean = values.iter().sum::<Real>() / elite as Real;
            let var = values.iter().map(|v| (v - mean).powi(2)).sum::<Real>() / elite as Real;
            self.mean[k] = (1.0 - SMOOTHING) * self.mean[k] + SMOOTHING * mean;
            self.sigma[k] = ((1.0 - SMOOTHING) * self.sigma[k] + SMOOTHING * var.sqrt()).max(SIGMA_MIN);
        }
    }
}

/// Runs the search of `spec` on the current rayon pool, calling `tick(episodes, best)` after
/// each generation. Returns the report and the [`FalsifySpec::keep`] episodes that falsified
/// with the lowest values, with their maps, lowest first.
pub fn falsify(spec: &FalsifySpec, tick: &dyn Fn(usize, Real)) -> (FalsifyReport, Vec<Found>) {
    let started = std::time::Instant::now();
    let d = spec.space.dimensions(&spec.base);
    let body_radius = spec.settings.config.robot.body_radius;
    let time_limit = spec.settings.config.episode.time_limit;
    // Each map's own start–target distance: the start and target may have moved.
    let value = |e: &EpisodeRecord, map: &Map| {
        let start_distance = (map.target.to_vec() - map.start.position()).norm();
        robustness(spec.objective, e, start_distance, time_limit)
    };
    let batch = |maps: Vec<(usize, Map)>| {
        let stress = StressSpec {
            maps: spec.budget + 1,
            seed: spec.seed,
            clutter: ClutterSpec::new(0, Density::Sparse, body_radius, spec.settings.config.selection.safety_margin),
            settings: spec.settings.clone(),
            shard: Shard::ALL,
            world_batch: spec.world_batch,
        };
        run_batch(&stress, &maps, spec.settings.config.selection.rule, &|| {})
    };
    let base_episode = batch(vec![(spec.budget, spec.base.clone())]).remove(0);
    let mut report = FalsifyReport {
        method: spec.method,
        objective: spec.objective,
        space: spec.space,
        dimensions: d,
        seed: spec.seed,
        population: spec.population,
        episodes: 0,
        impossible: 0,
        failures: 0,
        failed_runs: 0,
        collisions: 0,
        first_failure: None,
        base_value: value(&base_episode, &spec.base),
        best: None,
        lowest_clearance_m: Real::INFINITY,
        generations: Vec::new(),
        episodes_per_s: 0.0,
        wall_time_s: 0.0,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let mut cem = Cem::new(d);
    let mut found = Vec::new();
    let mut best_so_far = Real::INFINITY;
    while report.episodes < spec.budget {
        // CEM needs each generation's values before the next; random sampling does not, so it
        // runs up to RANDOM_ROUND episodes a batch (the same points in the same order).
        let round = match spec.method {
            Method::Cem => spec.population,
            Method::Random => spec.population * RANDOM_ROUND.div_ceil(spec.population),
        };
        let size = round.min(spec.budget - report.episodes);
        let points: Vec<Vec<Real>> = (0..size)
            .map(|_| match spec.method {
                Method::Cem => cem.sample(&mut rng),
                Method::Random => {
                    (0..d).map(|_| 2.0 * ((rng.next_u64() >> 11) as Real / (1u64 << 53) as Real) - 1.0).collect()
                }
            })
            .collect();
        let first = report.episodes;
        let mut runnable = Vec::with_capacity(size);
        for (k, x) in points.iter().enumerate() {
            let map = spec.space.apply(&spec.base, x);
            if map.validate(body_radius).is_ok() {
                runnable.push((first + k, map));
            }
        }
        let maps: Vec<Map> = runnable.iter().map(|(_, m)| m.clone()).collect();
        let mut values = vec![Real::INFINITY; size];
        let mut falsified = vec![false; size];
        for (record, map) in batch(runnable).into_iter().zip(maps) {
            let k = record.index - first;
            if record.outcome == crate::sim::Outcome::Unreachable {
                continue; // no path for the robot's disc: as impossible as an obstacle on the start
            }
            values[k] = value(&record, &map);
            report.lowest_clearance_m = report.lowest_clearance_m.min(record.min_clearance_m);
            report.failed_runs += usize::from(record.failed());
            report.collisions += usize::from(record.verdict == crate::sim::Verdict::Collision);
            if falsifies(spec.objective, &record) {
                falsified[k] = true;
                report.failures += 1;
                report.first_failure = Some(report.first_failure.map_or(record.index + 1, |f| f.min(record.index + 1)));
                found.push(Found { episode: record.clone(), value: values[k], map });
                if found.len() > spec.keep.max(1).saturating_mul(2) {
                    keep_lowest(&mut found, spec.keep);
                }
            }
            if report.best.as_ref().is_none_or(|b| values[k] < b.value) {
                report.best = Some(Best { value: values[k], point: points[k].clone(), episode: record });
            }
        }
        report.impossible += values.iter().filter(|v| v.is_infinite()).count();
        // One summary per `population` episodes, in order, whatever the round's size.
        let mut failures_so_far = report.failures - falsified.iter().filter(|&&f| f).count();
        for (g, (chunk, flags)) in values.chunks(spec.population).zip(falsified.chunks(spec.population)).enumerate() {
            let lowest = chunk.iter().copied().fold(Real::INFINITY, Real::min);
            best_so_far = best_so_far.min(lowest);
            failures_so_far += flags.iter().filter(|&&f| f).count();
            let end = first + g * spec.population + chunk.len();
            report.generations.push(GenerationSummary { episodes: end, lowest, best_so_far, failures_so_far });
        }
        report.episodes += size;
        if spec.method == Method::Cem {
            let scored: Vec<(Vec<Real>, Real)> = points.into_iter().zip(values).collect();
            cem.refit(&scored);
        }
        tick(report.episodes, best_so_far);
    }
    keep_lowest(&mut found, spec.keep);
    report.wall_time_s = started.elapsed().as_secs_f64();
    report.episodes_per_s = if report.wall_time_s > 0.0 { report.episodes as f64 / report.wall_time_s } else { 0.0 };
    (report, found)
}
