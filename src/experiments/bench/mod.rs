//! `hybridnav bench`: the quick self-timing of the controller, plant and certificate. The
//! criterion benches in `benches/` time the same subjects, built by [`fixtures`].

#[doc(hidden)]
pub mod fixtures;

use crate::config::Config;
use crate::controller::{ControllerKind, HybridController, ObstacleSet};
use crate::math::{Pose, Real, Vec2};
use crate::paper::action_selection::SelectionRule;
use crate::paper::attraction::AttractionController;
use crate::paper::robot::WheelSpeeds;
use crate::sim::certificate::Certificate;
use crate::sim::episode::{RunSettings, run_map};
use crate::sim::plant::{Plant, RapierPlant};
use fixtures::{AvoidanceBench, BareWorld, fuzzy_inputs, open_line_scene, probe_poses, recorded_poses, scene, time_ns};
use serde::Serialize;
use std::hint::black_box;
use std::time::Instant;

/// What `hybridnav bench --json` prints: medians on this machine.
#[derive(Debug, Clone, Serialize)]
pub struct QuickBench {
    /// Fuzzy inference, eq. (5)–(6), 35 rules \[ns\].
    pub fuzzy_step_ns: Real,
    /// Whole attraction step: eq. (2)–(4), inference, saturation \[ns\].
    pub attraction_step_ns: Real,
    /// Avoidance step: limit cycle + sliding mode \[ns\].
    pub avoidance_step_ns: Real,
    /// Full hybrid step with 30 obstacles, replaying a real run \[ns\].
    pub hybrid_step_ns: Real,
    /// Action selection among 100 obstacles \[ns\].
    pub selection_ns_100: Real,
    /// Action selection among 100 000 obstacles \[ns\].
    pub selection_ns_100000: Real,
    /// Our plant step (wheel model + rapier) with 30 obstacles \[µs\].
    pub physics_step_us: Real,
    /// Bare rapier step of the same scene \[µs\].
    pub bare_physics_step_us: Real,
    /// Certificate step with 30 obstacles \[ns\].
    pub certificate_step_ns: Real,
    /// Closed-loop steps per second of a whole episode on one core (cluttered-room-like scene).
    pub episode_steps_per_s: Real,
}

/// The quick self-timing (about 5 s).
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
    // A goal tolerance wider than the scene ends the run at once: time the start pose then.
    let mut poses = recorded_poses(&small, config);
    if poses.is_empty() {
        poses.push(small.start);
    }
    let set = ObstacleSet::for_map(&small, config);
    let mut controller = HybridController::new(config, ControllerKind::Hybrid);
    let hybrid_step_ns = time_ns(15, poses.len(), |i| {
        if i == 0 {
            controller.reset();
        }
        let _ = black_box(controller.step(black_box(poses[i]), target, &set, config.plant.time_step));
    });
    let selection = |n: usize| {
        let map = scene(n, 4);
        let set = ObstacleSet::for_map(&map, config);
        let probes = probe_poses(&map, 1024, 5);
        let target = map.target.to_vec();
        time_ns(15, 20_000, |i| {
            let p = probes[i & 1023];
            let h = Vec2::new(p.heading.cos(), p.heading.sin());
            let _ = black_box(set.select(SelectionRule::Proposed, black_box(p.position()), h, target, None));
        })
    };
    let selection_ns_100 = selection(100);
    let selection_ns_100000 = selection(100_000);
    let line = open_line_scene(30, 1, 0.1);
    let mut plant = RapierPlant::new(config, line.start, &line.obstacles);
    let straight = WheelSpeeds { right: 0.0707, left: 0.0707 };
    let physics_step_us = 1e-3 * time_ns(9, 2_000, |_| plant.step(straight));
    // NOTE: the robot cruises along the free diagonal (and on past the scene): no contact, so
    // both worlds step the same free ball.
    let mut bare = BareWorld::new(&line, config);
    let bare_physics_step_us = 1e-3 * time_ns(9, 2_000, |_| bare.step());
    let path: Vec<Vec2> = poses.iter().map(Pose::position).collect();
    let mut certificate =
        Certificate::new(&small.obstacles, config.robot.body_radius, config.selection.safety_margin, path[0]);
    let certificate_step_ns = time_ns(15, path.len(), |i| {
        let _ = black_box(certificate.observe(i as Real * config.plant.time_step, path[i]));
    });
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    let t = Instant::now();
    let mut steps = 0;
    for _ in 0..3 {
        steps += run_map(&small, &settings, |_| {}).steps;
    }
    let episode_steps_per_s = steps as Real / t.elapsed().as_secs_f64();
    QuickBench {
        fuzzy_step_ns,
        attraction_step_ns,
        avoidance_step_ns,
        hybrid_step_ns,
        selection_ns_100,
        selection_ns_100000,
        physics_step_us,
        bare_physics_step_us,
        certificate_step_ns,
        episode_steps_per_s,
    }
}
