//! Boundary escape (`extensions.boundary_escape`): a stalled avoidance follows its cluster's
//! boundary and leaves it by the Bug-style rule; a finite sensing range.

use crate::common::load;
use hybridnav::config::Config;
use hybridnav::controller::HybridController;
use hybridnav::harness::ControllerKind;
use hybridnav::harness::{RunSettings, run_map};
use hybridnav::interface::ObstacleSet;
use hybridnav::math::{Pose, Vec2};
use hybridnav::scenario::{Map, Obstacle, Point};
use hybridnav::sim::Outcome;
use hybridnav::sim::Verdict;
use hybridnav::sim::plant::{Plant, RapierPlant};

fn without_escape() -> Config {
    let mut config = Config::default();
    config.extensions.boundary_escape.enabled = false;
    config
}

fn run(map: &Map, config: &Config) -> hybridnav::sim::EpisodeResult {
    run_map(map, &RunSettings::new(config.clone(), None, ControllerKind::Hybrid), |_| {})
}

/// Discs of radius `r` every `spacing` along the segment from `a` to `b` (both ends on it).
fn wall(a: (f64, f64), b: (f64, f64), r: f64, spacing: f64) -> Vec<Obstacle> {
    let length = (b.0 - a.0).hypot(b.1 - a.1);
    let n = (length / spacing).round().max(1.0) as usize;
    (0..=n)
        .map(|k| {
            let t = k as f64 / n as f64;
            Obstacle::new(a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1), r)
        })
        .collect()
}

fn map(name: &str, target: (f64, f64), obstacles: Vec<Obstacle>) -> Map {
    Map {
        name: Some(name.into()),
        start: Pose::new(0.0, 0.0, 0.0),
        target: Point { x: target.0, y: target.1 },
        obstacles,
        barn: None,
    }
}

/// A U of overlapping discs opening towards the robot, the target behind its bottom.
fn u_trap() -> Map {
    let mut obstacles = wall((0.6, -0.24), (0.6, 0.24), 0.02, 0.06);
    obstacles.extend(wall((0.3, 0.24), (0.54, 0.24), 0.02, 0.06));
    obstacles.extend(wall((0.3, -0.24), (0.54, -0.24), 0.02, 0.06));
    map("u-trap", (0.9, 0.0), obstacles)
}

/// The robot drives into the U, follows its inside and round an arm, and reaches the target;
/// without the escape it stays in the U until the run ends `stuck`.
#[test]
fn a_u_shaped_trap_is_left_and_the_target_behind_it_reached() {
    let trap = u_trap();
    let with = run(&trap, &Config::default());
    assert_eq!(with.outcome, Outcome::Reached, "{with:?}");
    assert_ne!(with.verdict(), Verdict::Collision);
    let without = run(&trap, &without_escape());
    assert_ne!(without.outcome, Outcome::Reached, "the trap holds the controller without the escape");
}

/// A target inside a closed ring of overlapping discs: the robot walks round the ring, comes
/// back to where it started following (the loop rule), and the run ends `stuck` at a stuck
/// window, never in contact and long before the time limit.
#[test]
fn a_target_enclosed_by_a_ring_ends_stuck_without_contact() {
    let (cx, r, n) = (0.55, 0.18, 18);
    let ring: Vec<Obstacle> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            Obstacle::new(cx + r * a.cos(), r * a.sin(), 0.02)
        })
        .collect();
    let enclosed = map("ring", (cx, 0.0), ring);
    let config = Config::default();
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    let mut controller = HybridController::new(&config);
    let result = hybridnav::sim::run_with(&enclosed, settings.sim(), &mut controller, |_| {});
    assert_eq!(result.outcome, Outcome::Stuck, "{result:?}");
    assert_ne!(result.verdict(), Verdict::Collision);
    assert!(result.sim_time_s < 0.75 * config.episode.time_limit, "ended at {} s", result.sim_time_s);
    let following = controller.following().expect("still following the ring");
    assert!(following.looped(), "the loop rule ended the walk");
    // The outer boundary is a little shorter than the circle of radius r + Rc (its scallops).
    let perimeter = std::f64::consts::TAU * (r + config.robot.body_radius + 0.02 + 0.01);
    let walked = following.walked();
    assert!(walked > 0.9 * perimeter && walked < 1.5 * perimeter, "walked {walked} m, one lap is about {perimeter} m");
}

/// One controller runs the U-trap twice with the same result (its escape state is reset
/// between episodes), and with a 0.15 m sensing range it still leaves the trap.
#[test]
fn the_escape_state_is_reset_between_episodes_and_works_with_a_sensing_range() {
    let trap = u_trap();
    let config = Config::default();
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    let mut controller = HybridController::new(&config);
    let first = hybridnav::sim::run_with(&trap, settings.sim(), &mut controller, |_| {});
    let second = hybridnav::sim::run_with(&trap, settings.sim(), &mut controller, |_| {});
    assert_eq!(first.outcome, Outcome::Reached);
    assert_eq!((first.path_length_m, first.steps), (second.path_length_m, second.steps));
    let mut near_sighted = config;
    near_sighted.sensing.range = Some(0.15);
    let sensed = run(&trap, &near_sighted);
    assert_eq!(sensed.outcome, Outcome::Reached, "{sensed:?}");
    assert_ne!(sensed.verdict(), Verdict::Collision);
}

/// Signed distance from `p` to the boundary of the union of the convergence discs.
fn union_clearance(obstacles: &ObstacleSet, p: Vec2) -> f64 {
    (0..obstacles.len())
        .map(|i| (p - obstacles.obstacles()[i].centre()).norm() - obstacles.convergence_radius(i))
        .fold(f64::INFINITY, f64::min)
}

/// How far the robot kept from the union's boundary while following.
struct Tracking {
    /// The lowest signed distance after the spell's first second (< 0: inside the union,
    /// nearer the bodies than δ) \[m\].
    deepest: f64,
    /// The largest |distance| on arcs: 2.5 s or more after the last hand-over (which the
    /// virtual target, ahead, makes about 0.5 s before the robot reaches the crossing) \[m\].
    on_arcs: f64,
    /// Steps measured on arcs.
    arc_steps: usize,
    /// The boundary walked \[m\].
    walked: f64,
    reached: bool,
}

/// Drives the default controller on the rapier plant from the origin to `target` past
/// `discs`, the escape starting after 0.5 s of stall.
fn follow(discs: Vec<Obstacle>, target: Vec2) -> Tracking {
    let mut config = Config::default();
    config.extensions.boundary_escape.after = 0.5;
    let scene = map("cluster", (target.x, target.y), discs);
    let obstacles = ObstacleSet::for_map(&scene, &config);
    let mut plant = RapierPlant::new(&config, scene.start, &scene.obstacles);
    let mut controller = HybridController::new(&config);
    let dt = config.plant.time_step;
    let mut t = Tracking { deepest: f64::INFINITY, on_arcs: 0.0, arc_steps: 0, walked: 0.0, reached: false };
    let (mut following_for, mut on_disc_for, mut disc) = (0.0, 0.0, None);
    for _ in 0..(60.0 / dt) as usize {
        let pose = plant.pose();
        if (pose.position() - target).norm() <= config.episode.goal_tolerance {
            t.reached = true;
            break;
        }
        let out = controller.step(pose, target, &obstacles, dt);
        let now = controller.following().map(|f| f.disc());
        (following_for, on_disc_for) = match now {
            Some(_) if now == disc => (following_for + dt, on_disc_for + dt),
            Some(_) => (following_for + dt, 0.0),
            None => (0.0, 0.0),
        };
        disc = now;
        let c = union_clearance(&obstacles, pose.position());
        if following_for > 1.0 {
            t.deepest = t.deepest.min(c);
        }
        if on_disc_for > 2.5 {
            t.on_arcs = t.on_arcs.max(c.abs());
            t.arc_steps += 1;
        }
        plant.step(out.wheels);
        assert!(!plant.in_contact(), "no contact");
    }
    t.walked = hybridnav::interface::Controller::boundary_walked(&controller);
    t
}

/// `n` discs of radius `r` evenly on a circle about (0.5, 0) (one at its far left), spaced so
/// that their convergence circles (Rc = r + 0.045) overlap by 1 cm: the target at the middle
/// lies outside them all, enclosed.
fn ring(n: usize, r: f64) -> Vec<Obstacle> {
    let rc = r + 0.045;
    let radius = (2.0 * rc - 0.01) / (2.0 * (std::f64::consts::PI / n as f64).sin());
    assert!(radius > rc, "the middle lies outside every circle");
    (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64 + std::f64::consts::PI;
            Obstacle::new(0.5 + radius * a.cos(), radius * a.sin(), r)
        })
        .collect()
}

/// Following keeps the robot on the union's boundary (δ = 10 mm), walking round a triangle
/// of 3 discs and a ring of 8 that enclose the target. On an arc, within 1 mm of the
/// boundary once 2.5 s past the hand-over (measured: 0.5 mm); at a crossing (concave) the
/// robot cuts the corner by less than 7 mm, so keeps 3 mm from every body.
#[test]
fn boundary_following_keeps_the_union_clearance_on_three_and_eight_disc_clusters() {
    for (name, discs) in [("3 discs", ring(3, 0.055)), ("8 discs", ring(8, 0.08))] {
        let t = follow(discs, Vec2::new(0.5, 0.0));
        assert!(!t.reached, "{name}: the target is enclosed");
        assert!(t.walked > 0.4, "{name}: it followed the boundary ({} m)", t.walked);
        assert!(t.arc_steps > 100, "{name}: {} steps on arcs", t.arc_steps);
        assert!(t.on_arcs < 0.001, "{name}: {} m off the boundary on an arc", t.on_arcs);
        assert!(t.deepest > -0.007, "{name}: {} m inside the union", t.deepest);
    }
}

/// BARN world 21 (shipped): a compact block of cylinders standing head-on; reached.
#[test]
fn barn_world_21_is_reached() {
    let result = run(&load("barn/barn-21.ron"), &Config::default());
    assert_eq!(result.outcome, Outcome::Reached);
    assert_ne!(result.verdict(), Verdict::Collision);
}

/// BARN world 58 (shipped): a wall the reactive controller stalls at; the escape walks round
/// it and reaches the target, without the escape the run ends `stuck`.
#[test]
fn the_escape_finishes_barn_world_58() {
    let world = load("barn/barn-58.ron");
    let with = run(&world, &Config::default());
    assert_eq!(with.outcome, Outcome::Reached);
    assert_ne!(with.verdict(), Verdict::Collision);
    assert_eq!(run(&world, &without_escape()).outcome, Outcome::Stuck);
}

/// A finite sensing range: obstacles beyond it are not avoided until sensed, so the robot
/// drives straight at a disc it cannot see yet (the unlimited robot turns earlier), and still
/// reaches the target.
#[test]
fn a_sensing_range_hides_obstacles_until_they_are_near() {
    let scene = map("one", (0.8, 0.0), vec![Obstacle::new(0.5, 0.01, 0.03)]);
    let mut near_sighted = Config::default();
    near_sighted.sensing.range = Some(0.05);
    let mut first_turn = [f64::NAN; 2];
    for (k, config) in [Config::default(), near_sighted].iter().enumerate() {
        let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
        let result = run_map(&scene, &settings, |step| {
            if first_turn[k].is_nan() && step.control.diagnostics.obstacle.is_some() {
                first_turn[k] = step.pose.x;
            }
        });
        assert_eq!(result.outcome, Outcome::Reached);
        assert_ne!(result.verdict(), Verdict::Collision);
    }
    // Unlimited: avoidance starts at once (the disc is annoying from the start); with a 5 cm
    // range only within 5 cm of its surface: 0.5 − 0.03 − 0.035 − 0.05 = 0.385 m.
    assert!(first_turn[0] < 0.01, "{first_turn:?}");
    assert!((first_turn[1] - 0.385).abs() < 0.02, "{first_turn:?}");
}

/// A sensing range must be positive: the config names the field.
#[test]
fn a_non_positive_sensing_range_is_refused_with_its_field() {
    let err = Config::from_ron_str("(sensing: (range: Some(0.0)))", "range.ron").unwrap_err();
    assert!(err.to_string().contains("sensing.range"), "{err}");
}

/// Under a 0.4 s actuator lag (the safety filter's lag model on) a generated sparse map holds
/// the controller without the escape (`stuck`); with it, the robot follows the cluster out and
/// reaches the target, never in contact. An earlier version of the escape, which moved the
/// virtual target out from a robot held still, collided here.
#[test]
fn behind_an_actuator_lag_the_escape_frees_the_robot_without_contact() {
    let mut config = Config::default();
    config.disturbance.actuator_lag = 0.4;
    let spec = config.clutter_spec(20, hybridnav::scenario::Density::Sparse);
    let scene = hybridnav::scenario::generate(14338245340375353804, &spec).expect("generates");
    let with = run(&scene, &config);
    assert_eq!(with.outcome, Outcome::Reached, "{with:?}");
    assert_ne!(with.verdict(), Verdict::Collision);
    config.extensions.boundary_escape.enabled = false;
    assert_eq!(run(&scene, &config).outcome, Outcome::Stuck);
}

/// The virtual target waits for a robot held back (`max_lead`): on a generated dense map the
/// default follows a cluster to the target; with a virtual target that never waits, the robot
/// loses it round a corner and the run fails.
#[test]
fn the_virtual_target_waits_for_a_robot_held_back() {
    let mut config = Config::default();
    let spec = config.clutter_spec(30, hybridnav::scenario::Density::Dense);
    // One of the three dense maps (seed 0's 1000) that fail without the wait and reach with
    // it; chaotic runs move between builds, so such a map is found again by running both.
    let scene = hybridnav::scenario::generate(11268278098134814916, &spec).expect("generates");
    let waiting = run(&scene, &config);
    assert_eq!(waiting.outcome, Outcome::Reached, "{waiting:?}");
    config.extensions.boundary_escape.max_lead = 1e9;
    assert_ne!(run(&scene, &config).outcome, Outcome::Reached);
}
