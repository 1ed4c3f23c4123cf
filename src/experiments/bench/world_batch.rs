//! The world-batch figures of `hybridnav bench`: episodes per second on one core with a world
//! per episode (K = 1) and with K episodes per world, and each against its physics floor
//! (bare rapier replaying the same runs' velocity changes with the same bodies, alone or
//! shared the same way), and the shared loop with every contact pair computed
//! (`plant.skip_far_contacts` off), all on the same maps in one run, the subjects interleaved.

use super::fixtures::{BareWorld, RecordedEpisode, median, record_episode, replay_shared};
use crate::config::Config;
use crate::experiments::stress::default_world_batch;
use crate::harness::ControllerKind;
use crate::harness::run_shared;
use crate::harness::{RunSettings, run_map};
use crate::math::Real;
use crate::scenario::{Density, Map, generate};
use crate::sim::plant::Regions;
use serde::Serialize;
use std::time::Instant;

/// Episodes per second on one core, K = 1 against K = `world_batch` (medians of interleaved
/// rounds on this machine).
#[derive(Debug, Clone, Serialize)]
pub struct WorldBatchBench {
    /// Maps (generated sparse maps of 20 obstacles, seeds 0..maps).
    pub maps: usize,
    /// Control steps of all their episodes.
    pub steps: usize,
    /// K.
    pub world_batch: usize,
    /// Episodes the shared worlds handed back to run alone (the solver pushed on the robot).
    pub rerun_alone: usize,
    /// Episodes per second, a world per episode.
    pub alone_episodes_per_s: Real,
    /// Episodes per second, K per world.
    pub batched_episodes_per_s: Real,
    /// batched / alone.
    pub speedup: Real,
    /// Closed-loop steps per second over physics-only steps per second, a world per episode.
    pub alone_over_floor: Real,
    /// The same with K per world.
    pub batched_over_floor: Real,
    /// Episodes per second, K per world, with `plant.skip_far_contacts` off (rapier
    /// computes every pair every step).
    pub batched_every_pair_episodes_per_s: Real,
    /// K per world: the time with every pair computed over the time with far pairs skipped.
    pub skip_far_speedup: Real,
    /// Bare rapier steps per second, a world per episode.
    pub floor_alone_steps_per_s: Real,
    /// Bare rapier robot-steps per second, K per world.
    pub floor_batched_steps_per_s: Real,
}

/// The sparse maps the figures run: the stress generator's, seeds 0..n.
pub fn sparse_maps(n: usize, config: &Config) -> Vec<Map> {
    let spec = config.clutter_spec(20, Density::Sparse);
    (0..n as u64).filter_map(|seed| generate(seed, &spec).ok()).collect()
}

/// Runs every map in one shared world of `capacity` robots on this thread; the total steps
/// and how many episodes ran again alone.
pub fn run_maps_shared(maps: &[Map], config: &Config, capacity: usize) -> (usize, usize) {
    let regions = Regions::for_maps(maps.iter().map(|m| (m.start.position(), &m.obstacles[..])), config);
    let mut queue = maps.iter().enumerate();
    let mut steps = 0;
    let next = || queue.next().map(|(i, m)| (i, m, 0));
    let alone = run_shared(config, ControllerKind::Hybrid, regions, capacity, next, |_, r| steps += r.steps);
    (steps, alone)
}

/// Runs every map alone on this thread; the total steps.
pub fn run_maps_alone(maps: &[Map], config: &Config) -> usize {
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    maps.iter().map(|m| run_map(m, &settings, |_| {}).steps).sum()
}

/// Replays every recorded run alone through bare rapier; the total steps.
pub fn replay_alone(episodes: &[RecordedEpisode], config: &Config) -> usize {
    let mut steps = 0;
    for e in episodes {
        let mut world = BareWorld::new(&e.map, config);
        for (&(v, w), &set) in e.velocities.iter().zip(&e.actuated) {
            world.step_with(set, v, w);
        }
        steps += e.velocities.len();
    }
    steps
}

fn seconds(f: impl FnOnce() -> usize) -> Real {
    let t = Instant::now();
    std::hint::black_box(f());
    t.elapsed().as_secs_f64()
}

/// The figures on `n` maps with K = the maps' [`default_world_batch`] (what `stress` runs
/// them with), `rounds` interleaved rounds.
pub fn world_batch_bench(config: &Config, n: usize, rounds: usize) -> WorldBatchBench {
    let maps = sparse_maps(n, config);
    let world_batch = default_world_batch(&maps);
    let episodes: Vec<RecordedEpisode> = maps.iter().map(|m| record_episode(m, config)).collect();
    let steps: usize = episodes.iter().map(|e| e.velocities.len()).sum();
    let mut every_pair = config.clone();
    every_pair.plant.skip_far_contacts = false;
    let mut t = [Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new()];
    for _ in 0..rounds.max(1) {
        t[0].push(seconds(|| run_maps_alone(&maps, config)));
        t[1].push(seconds(|| run_maps_shared(&maps, config, world_batch).0));
        t[2].push(seconds(|| replay_alone(&episodes, config)));
        t[3].push(seconds(|| replay_shared(&episodes, config, world_batch)));
        t[4].push(seconds(|| run_maps_shared(&maps, &every_pair, world_batch).0));
    }
    let [alone, batched, floor_alone, floor_batched, batched_every_pair] = t.map(median);
    let rerun_alone = run_maps_shared(&maps, config, world_batch).1;
    let eps = |s: Real| maps.len() as Real / s;
    WorldBatchBench {
        maps: maps.len(),
        steps,
        world_batch,
        rerun_alone,
        alone_episodes_per_s: eps(alone),
        batched_episodes_per_s: eps(batched),
        speedup: alone / batched,
        alone_over_floor: floor_alone / alone,
        batched_over_floor: floor_batched / batched,
        batched_every_pair_episodes_per_s: eps(batched_every_pair),
        skip_far_speedup: batched_every_pair / batched,
        floor_alone_steps_per_s: steps as Real / floor_alone,
        floor_batched_steps_per_s: steps as Real / floor_batched,
    }
}
