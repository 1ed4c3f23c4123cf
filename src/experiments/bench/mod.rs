//! `hybridnav bench`: the quick self-timing of the controller, plant and certificate. The
//! criterion benches in `benches/` time the same subjects, built by [`fixtures`]. The plant,
//! bare rapier, certificate and hybrid-step figures replay real episodes (see
//! [`fixtures::record_episode`]) of two scenes, from a fresh plant or certificate each pass.

pub mod fixtures;
pub mod world_batch;

use crate::config::Config;
use crate::controller::{HybridController, select};
use crate::harness::ControllerKind;
use crate::harness::{RunSettings, run_map};
use crate::interface::ObstacleSet;
use crate::math::{Real, Vec2};
use crate::paper::action_selection::SelectionRule;
use crate::paper::attraction::AttractionController;
use crate::sim::Certificate;
use crate::sim::plant::{Plant, RapierPlant};
use fixtures::{
    AvoidanceBench, BareWorld, RecordedEpisode, fuzzy_inputs, probe_poses, record_episode, replay_scenes, scene,
    time_ns,
};
use serde::Serialize;
use std::hint::black_box;
use std::time::Instant;

/// One replayed scene's figures (medians on this machine).
#[derive(Debug, Clone, Serialize)]
pub struct SceneBench {
    /// The scene.
    pub scene: &'static str,
    /// Steps of its recorded episode.
    pub steps: usize,
    /// Full hybrid controller step, replaying the episode's poses \[ns\].
    pub hybrid_step_ns: Real,
    /// Our plant step (wheel model + rapier), replaying the episode's wheel commands \[µs\].
    pub plant_step_us: Real,
    /// Bare rapier step on the same trajectory: the body's recorded velocity set on the steps
    /// where the wheel model changed it \[µs\].
    pub bare_step_us: Real,
    /// plant / bare.
    pub plant_over_bare: Real,
    /// Certificate step over the episode's path, from a fresh certificate \[ns\].
    pub certificate_step_ns: Real,
    /// Closed-loop steps per second of the whole episode on one core.
    pub episode_steps_per_s: Real,
}

/// What `hybridnav bench --json` prints: medians on this machine.
#[derive(Debug, Clone, Serialize)]
pub struct QuickBench {
    /// Fuzzy inference, eq. (5)–(6), 35 rules \[ns\].
    pub fuzzy_step_ns: Real,
    /// Whole attraction step: eq. (2)–(4), inference, saturation \[ns\].
    pub attraction_step_ns: Real,
    /// Avoidance step of the controller: limit cycle, gate, sliding mode \[ns\].
    pub avoidance_step_ns: Real,
    /// Action selection among 100 obstacles \[ns\].
    pub selection_ns_100: Real,
    /// Action selection among 100 000 obstacles \[ns\].
    pub selection_ns_100000: Real,
    /// The replayed scenes.
    pub scenes: Vec<SceneBench>,
    /// Episodes per second with a world per episode and with K per world.
    pub world_batch: world_batch::WorldBatchBench,
}

/// Median over `batches` passes of the time per step of `pass` over `steps` steps, each pass
/// from a fresh state made by `setup` (not timed) \[ns\].
pub fn time_passes<S>(
    batches: usize,
    steps: usize,
    mut setup: impl FnMut() -> S,
    mut pass: impl FnMut(&mut S),
) -> Real {
    let samples: Vec<Real> = (0..batches.max(1))
        .map(|_| {
            let mut state = setup();
            let t = Instant::now();
            pass(&mut state);
            t.elapsed().as_nanos() as Real / steps.max(1) as Real
        })
        .collect();
    fixtures::median(samples)
}

/// The replay figures of one recorded episode.
pub fn scene_bench(name: &'static str, episode: &RecordedEpisode, config: &Config) -> SceneBench {
    let map = &episode.map;
    let steps = episode.wheels.len();
    let dt = config.plant.time_step;
    let target = map.target.to_vec();
    let set = ObstacleSet::for_map(map, config);
    let hybrid_step_ns = time_passes(
        9,
        episode.poses.len(),
        || HybridController::new(config),
        |controller| {
            for (&p, &trig) in episode.poses.iter().zip(&episode.heading_trigs) {
                let _ = black_box(controller.step_with_heading_trig(black_box(p), trig, target, &set, dt));
            }
        },
    );
    let plant_step_us = 1e-3
        * time_passes(
            7,
            steps,
            || RapierPlant::new(config, map.start, &map.obstacles),
            |plant| {
                for &w in &episode.wheels {
                    plant.step(black_box(w));
                }
            },
        );
    let bare_step_us = 1e-3
        * time_passes(
            7,
            steps,
            || BareWorld::new(map, config),
            |world| {
                for (&(v, w), &set) in episode.velocities.iter().zip(&episode.actuated) {
                    world.step_with(set, v, w);
                }
            },
        );
    let path: Vec<Vec2> = episode.poses.iter().map(|p| p.position()).collect();
    let (rr, delta) = (config.robot.body_radius, config.selection.safety_margin);
    let certificate_step_ns = time_passes(
        9,
        path.len(),
        || Certificate::new(&map.obstacles, rr, delta, path.first().copied().unwrap_or_else(|| map.start.position())),
        |certificate| {
            for (i, &p) in path.iter().enumerate() {
                let _ = black_box(certificate.observe((i + 1) as Real * dt, p));
            }
        },
    );
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    let t = Instant::now();
    let mut run_steps = 0;
    for _ in 0..3 {
        run_steps += run_map(map, &settings, |_| {}).steps;
    }
    SceneBench {
        scene: name,
        steps,
        hybrid_step_ns,
        plant_step_us,
        bare_step_us,
        plant_over_bare: plant_step_us / bare_step_us,
        certificate_step_ns,
        episode_steps_per_s: run_steps as Real / t.elapsed().as_secs_f64(),
    }
}

/// The quick self-timing (a few seconds).
pub fn quick_bench(config: &Config) -> QuickBench {
    let small = scene(30, 1);
    let attraction = AttractionController::new(&config.fuzzy, &config.robot);
    let probes = probe_poses(&small, 1024, 2);
    let target = small.target.to_vec();
    let inputs = fuzzy_inputs(1024, 6);
    let inference = attraction.inference();
    let fuzzy_step_ns = time_ns(15, 200_000, |i| {
        let (d, phi) = inputs[i & 1023];
        let _ = black_box(inference.evaluate(black_box(d), black_box(phi)));
    });
    let attraction_step_ns = time_ns(15, 200_000, |i| {
        let _ = black_box(attraction.command(black_box(probes[i & 1023]), target));
    });
    let mut avoidance = AvoidanceBench::new(config, 3);
    let avoidance_step_ns = time_ns(15, 200_000, |i| {
        let _ = black_box(avoidance.step(black_box(i)));
    });
    let selection = |n: usize| {
        let map = scene(n, 4);
        let set = ObstacleSet::for_map(&map, config);
        let probes = probe_poses(&map, 1024, 5);
        let target = map.target.to_vec();
        time_ns(15, 20_000, |i| {
            let p = probes[i & 1023];
            let h = Vec2::new(p.heading.cos(), p.heading.sin());
            let x = &config.extensions;
            let _ = black_box(select(&set, x, SelectionRule::Proposed, black_box(p.position()), h, target, None, None));
        })
    };
    let selection_ns_100 = selection(100);
    let selection_ns_100000 = selection(100_000);
    let scenes = replay_scenes()
        .into_iter()
        .map(|(name, map)| scene_bench(name, &record_episode(&map, config), config))
        .collect();
    let world_batch = world_batch::world_batch_bench(config, 100, 3);
    QuickBench {
        fuzzy_step_ns,
        attraction_step_ns,
        avoidance_step_ns,
        selection_ns_100,
        selection_ns_100000,
        scenes,
        world_batch,
    }
}
