//! Disturbances, model mismatch, the PID baseline and the sweep: each disturbance acts, runs
//! stay deterministic, and the sweep reports what it ran.

use crate::common::{load, map_path};
use hybridnav::config::Config;
use hybridnav::controller::Tracker;
use hybridnav::harness::ControllerKind;
use hybridnav::harness::{RunSettings, run_map};
use hybridnav::math::Pose;
use hybridnav::paper::robot::WheelSpeeds;
use hybridnav::sim::Disturbance;
use hybridnav::sim::DisturbanceParams;
use hybridnav::sim::Outcome;
use hybridnav::sim::plant::{Plant, RapierPlant};
use std::process::Command;

fn settings(config: Config, seed: u64) -> RunSettings {
    let mut s = RunSettings::new(config, None, ControllerKind::Hybrid);
    s.noise_seed = seed;
    s
}

#[test]
fn noisy_runs_are_deterministic_per_seed_and_differ_across_seeds() {
    let map = load("cluttered-room.ron");
    let disturbance =
        DisturbanceParams { wheel_noise: 0.2, pose_noise: 0.002, actuator_lag: 0.02, ..Default::default() };
    let config = Config { disturbance, ..Default::default() };
    let a = run_map(&map, &settings(config.clone(), 1), |_| {});
    let b = run_map(&map, &settings(config.clone(), 1), |_| {});
    let c = run_map(&map, &settings(config, 2), |_| {});
    assert_eq!(a.final_pose, b.final_pose);
    assert_eq!(a.path_length_m, b.path_length_m);
    assert_ne!(a.path_length_m, c.path_length_m, "another seed, other noise");
}

#[test]
fn each_disturbance_acts_on_the_plant_or_the_measurement() {
    let straight = WheelSpeeds { right: 0.1, left: 0.1 };
    // Bias: the right wheel runs fast, a straight command turns left.
    let mut bias = Disturbance::new(&DisturbanceParams { wheel_bias: 0.1, ..Default::default() }, 0);
    let biased = bias.actuate(straight, 0.01);
    assert!((biased.right - 0.11).abs() < 1e-12 && biased.left == 0.1);
    // Lag: after one step of 0.01 s with τ = 0.1 s the wheel has reached 1 − e^(−0.1) of it.
    let mut lag = Disturbance::new(&DisturbanceParams { actuator_lag: 0.1, ..Default::default() }, 0);
    let lagged = lag.actuate(straight, 0.01);
    assert!((lagged.right - 0.1 * (1.0 - (-0.1f64).exp())).abs() < 1e-12);
    // Noise: zero mean, σ as a fraction of the command.
    let mut noise = Disturbance::new(&DisturbanceParams { wheel_noise: 0.1, ..Default::default() }, 3);
    let samples: Vec<f64> = (0..20_000).map(|_| noise.actuate(straight, 0.01).right / 0.1 - 1.0).collect();
    let mean = samples.iter().sum::<f64>() / samples.len() as f64;
    let sd = (samples.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / samples.len() as f64).sqrt();
    assert!(mean.abs() < 0.003 && (sd - 0.1).abs() < 0.003, "mean {mean}, sd {sd}");
    // Pose noise: the measurement moves, the heading does not.
    let mut seen = Disturbance::new(&DisturbanceParams { pose_noise: 0.01, ..Default::default() }, 4);
    let p = seen.measure(Pose::new(1.0, 2.0, 0.5));
    assert!(p.x != 1.0 && p.y != 2.0 && p.heading == 0.5);
    // Wheel-base mismatch: the plant turns slower than commanded when its base is longer.
    let mut config = Config::default();
    let turn = WheelSpeeds::from_unicycle(0.0, 1.0, config.robot.wheel_base);
    let mut nominal = RapierPlant::new(&config, Pose::new(0.0, 0.0, 0.0), &[]);
    config.disturbance.wheelbase_mismatch = 0.25;
    let mut longer = RapierPlant::new(&config, Pose::new(0.0, 0.0, 0.0), &[]);
    for _ in 0..100 {
        nominal.step(turn);
        longer.step(turn);
    }
    assert!((nominal.velocity().1 - 1.0).abs() < 1e-3 && (longer.velocity().1 - 0.8).abs() < 1e-3);
}

#[test]
fn a_longer_control_period_holds_the_command() {
    let map = load("paper-fig13.ron");
    let mut config = Config::default();
    config.disturbance.control_period = Some(0.05);
    let mut commands = Vec::new();
    let r = run_map(&map, &settings(config, 0), |s| commands.push(s.control.wheels));
    assert_eq!(r.outcome, Outcome::Reached);
    for chunk in commands.chunks(5) {
        assert!(chunk.iter().all(|w| *w == chunk[0]), "a command is held for 5 physics steps");
    }
}

#[test]
fn the_pid_baseline_tracks_the_limit_cycle_on_the_paper_scenes() {
    for name in ["paper-fig13.ron", "cluttered-room.ron", "two-in-a-row.ron"] {
        let map = load(name);
        let mut config = Config::default();
        config.tracking.tracker = Tracker::Pid;
        let pid = run_map(&map, &settings(config, 0), |_| {});
        assert_eq!(pid.outcome, Outcome::Reached, "{name}: {pid:?}");
        assert!(pid.max_tracking_error_m < 0.02, "{name}: PID tracks within 2 cm: {}", pid.max_tracking_error_m);
        assert!(pid.avoidance_activations > 0);
    }
}

#[test]
fn sweep_reports_every_level_and_tracker_and_plots() {
    let plot = std::env::temp_dir().join(format!("hybridnav-sweep-{}.svg", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_hybridnav"))
        .args([
            "sweep",
            "--param",
            "actuator-lag",
            "--levels",
            "0,0.4",
            "--maps",
            "12",
            "--seed",
            "3",
            "--json",
            "--plot",
            plot.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4, "2 levels × 2 trackers");
    let rate = |level: f64, tracker: &str| {
        rows.iter().find(|r| r["level"] == level && r["tracker"] == tracker).unwrap()["success_rate"].as_f64().unwrap()
    };
    assert_eq!(rate(0.0, "smc"), 1.0);
    assert!(rate(0.4, "pid") < rate(0.0, "pid"), "0.4 s of lag breaks the PID baseline");
    assert!(std::fs::read_to_string(&plot).unwrap().contains("<svg"));
}

#[test]
fn bad_disturbance_options_exit_2() {
    let fig13 = map_path("paper-fig13.ron");
    for args in [["--wheel-noise", "-0.1"], ["--control-period", "0.001"], ["--wheelbase-mismatch", "-1.5"]] {
        let out = Command::new(env!("CARGO_BIN_EXE_hybridnav")).arg("run").arg(&fig13).args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("disturbance."), "{args:?}");
    }
}

/// The safety filter accounts for a known actuator lag: on sparse maps with τ = 0.4 s (seed 3,
/// the batch) no run collides, while the same filter blind to the lag
/// (`actuator_lag: Some(0.0)`) lets several collide.
#[test]
fn the_safety_filter_keeps_lagged_actuators_clear_of_obstacles() {
    use hybridnav::experiments::stress::{Shard, StressSpec, run_batch};
    use hybridnav::scenario::Density;
    let collisions = |blind: bool| {
        let mut config = Config::default();
        config.disturbance.actuator_lag = 0.4;
        if blind {
            config.extensions.safety_filter.actuator_lag = Some(0.0);
        }
        let clutter = config.clutter_spec(20, Density::Sparse);
        let settings = hybridnav::harness::RunSettings::new(config, None, hybridnav::harness::ControllerKind::Hybrid);
        let spec = StressSpec { maps: 60, seed: 3, clutter, settings, shard: Shard::ALL, world_batch: Some(16) };
        let maps = spec.generate_all().unwrap();
        run_batch(&spec, &maps, hybridnav::paper::action_selection::SelectionRule::Proposed, &|| {})
            .iter()
            .filter(|e| e.verdict == hybridnav::sim::Verdict::Collision)
            .count()
    };
    assert_eq!(collisions(false), 0, "the lag-aware filter let a run collide");
    assert!(collisions(true) >= 3, "the blind filter should show the problem");
}
