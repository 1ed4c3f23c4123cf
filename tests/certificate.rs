use crate::common::{run, shipped_maps};
use hybridnav::config::Config;
use hybridnav::harness::ControllerKind;
use hybridnav::math::Vec2;
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::scenario::Map;
use hybridnav::scenario::Obstacle;
use hybridnav::sim::PlantKind;
use hybridnav::sim::{Certificate, Verdict};

/// Brute force: 64 samples per step of the recorded straight motion, every obstacle.
fn brute_force_min(map: &Map, path: &[Vec2], rr: f64) -> f64 {
    let mut min = f64::INFINITY;
    for pair in path.windows(2) {
        for k in 0..=64 {
            let p = pair[0] + (pair[1] - pair[0]) * (k as f64 / 64.0);
            for o in &map.obstacles {
                min = min.min((p - o.centre()).norm() - rr - o.radius);
            }
        }
    }
    min
}

#[test]
fn certificate_agrees_with_dense_sampling_on_every_shipped_map() {
    let rr = Config::default().robot.body_radius;
    let maps = shipped_maps();
    assert!(maps.len() >= 5);
    for path in maps {
        let map = Map::load(&path, rr).expect("loads");
        for controller in [ControllerKind::Hybrid, ControllerKind::Fuzzy] {
            let (r, trace) = run(&map, SelectionRule::Proposed, controller, PlantKind::Rapier);
            let mut points: Vec<Vec2> = trace.iter().map(|s| s.pose.position()).collect();
            points.push(r.final_pose.position());
            let brute = brute_force_min(&map, &points, rr);
            let certified = r.certificate.min_clearance;
            let name = path.display();
            assert!(certified <= brute + 1e-12, "{name} {controller:?}: certificate {certified} above sampled {brute}");
            assert!(brute - certified < 2e-5, "{name} {controller:?}: certificate {certified} vs sampled {brute}");
            assert!(brute > 0.0 || r.verdict() == Verdict::Collision, "{name}: sampled contact missed");
            if brute < 0.01 && brute > 0.0 {
                assert_ne!(r.verdict(), Verdict::Clear, "{name}: margin missed");
            }
        }
    }
}

/// A contact strictly between two samples is still caught (continuous time): a step that
/// jumps over the obstacle's edge.
#[test]
fn contact_between_samples_is_caught_by_the_swept_check() {
    let obstacles = [hybridnav::scenario::Obstacle::new(0.0, 0.05, 0.01)];
    let rr = 0.035;
    let start = Vec2::new(-0.1, 0.0);
    let mut c = Certificate::new(&obstacles, rr, 0.01, start);
    // Both ends are 2.6 cm clear; the middle of the segment is 0.4 cm inside.
    let end = Vec2::new(0.1, 0.0);
    assert!(c.clearance_at(start).0 > 0.0 && c.clearance_at(end).0 > 0.0);
    let lowest = c.observe(0.01, end);
    assert!((lowest - (0.05 - 0.045)).abs() < 1e-12, "{lowest}");
    let mut c = Certificate::new(&obstacles, rr, 0.01, Vec2::new(-0.1, 0.01));
    let lowest = c.observe(0.01, Vec2::new(0.1, 0.01));
    assert!(lowest < 0.0);
    assert_eq!(c.report().verdict, Verdict::Collision);
    let contact = c.report().contact.expect("timed");
    assert!(contact.time > 0.0 && contact.time < 0.005, "{contact:?}");
}

/// On the kinematic plant the robot moves on arcs between samples: an arc that bulges towards
/// an obstacle comes closer than its chord. The certificate subtracts the arc's sagitta, so
/// its minimum stays at or below the arc's true minimum (dense sampling of eq. (1)), and within
/// the sagitta of it.
#[test]
fn arcs_of_the_kinematic_plant_are_certified_with_their_sagitta() {
    use hybridnav::math::Pose;
    use hybridnav::paper::robot::{WheelSpeeds, integrate_kinematics};
    use hybridnav::sim::plant::{KinematicPlant, Plant};
    let (rr, wheel_base, dt) = (0.035, 0.053, 0.2);
    // A quarter-turn-ish arc of radius 0.1 m to the left; the obstacle sits on the arc's inner
    // side, nearer the arc's middle than its chord's.
    let wheels = WheelSpeeds::from_unicycle(0.3, 3.0, wheel_base);
    let start = Pose::new(0.0, 0.0, 0.0);
    let end = integrate_kinematics(start, wheels, wheel_base, dt);
    let mid = integrate_kinematics(start, wheels, wheel_base, dt / 2.0);
    let chord_mid = (start.position() + end.position()) * 0.5;
    let outward = (mid.position() - chord_mid).normalize();
    let obstacle = hybridnav::scenario::Obstacle::new(
        mid.position().x + outward.x * (rr + 0.01 + 0.002),
        mid.position().y + outward.y * (rr + 0.01 + 0.002),
        0.01,
    );
    let true_min = (0..=1000)
        .map(|k| integrate_kinematics(start, wheels, wheel_base, dt * k as f64 / 1000.0).position())
        .map(|p| (p - obstacle.centre()).norm() - rr - obstacle.radius)
        .fold(f64::INFINITY, f64::min);
    let plant = KinematicPlant::new(start, wheel_base, dt);
    let bend = plant.bend(start, end);
    assert!(bend > 0.004, "the arc bulges: sagitta {bend}");
    let mut straight = Certificate::new(&[obstacle], rr, 0.01, start.position());
    let chord_min = straight.observe(dt, end.position());
    assert!(chord_min > true_min + 0.003, "the chord alone overstates the clearance: {chord_min} vs {true_min}");
    let mut bent = Certificate::new(&[obstacle], rr, 0.01, start.position());
    let certified = bent.observe_bent(dt, end.position(), bend);
    assert!(certified <= true_min + 1e-12, "certified {certified} above the arc's {true_min}");
    assert!(true_min - certified <= bend + 1e-12, "certified {certified}, arc {true_min}, sagitta {bend}");
}

/// The step floor bounds the clearance over the whole step from below, the first step too
/// (the certificate measures the start when it is built): a robot that starts 5 mm from an
/// obstacle and backs away 3 mm is told at most 5 mm, not the 8 mm of where it ended. The
/// episode loop spares rapier's contact check on that bound.
#[test]
fn the_first_step_is_bounded_from_its_start_too() {
    let obstacle = Obstacle::new(0.0, 0.0, 0.02);
    let rr = 0.035;
    let start = Vec2::new(0.02 + rr + 0.005, 0.0);
    let mut certificate = Certificate::new(&[obstacle], rr, 0.001, start);
    let at_start = certificate.clearance_at(start).0;
    let reported = certificate.observe(0.01, start + Vec2::new(0.003, 0.0));
    assert!((at_start - 0.005).abs() < 1e-12, "{at_start}");
    assert!(reported <= at_start, "reported {reported} over a step that began at {at_start}");
    assert!(
        certificate.step_floor() <= at_start,
        "floor {} over a step that began at {at_start}",
        certificate.step_floor()
    );
}

/// Where the certificate measures only the obstacles near a step (the Lipschitz bound is
/// below max(δ, the running minimum)), an obstacle whose box misses the step's is farther
/// than that threshold, and the step floor claims no more. Here the robot first passes 5 mm
/// from one obstacle (running minimum 5 mm, threshold δ = 10 mm), then steps 3 mm past
/// another whose clearance is 10.11 mm at both ends and 10.10 mm halfway, which the swept
/// pass leaves out: `observe` reports 10.11 mm, the floor at most the true 10.10 mm.
#[test]
fn the_step_floor_stays_below_obstacles_the_swept_pass_leaves_out() {
    let rr = 0.035;
    let passed = Obstacle::new(-0.2, 0.0, 0.02);
    let beside = Obstacle::new(0.0, 0.0951, 0.05);
    let mut certificate = Certificate::new(&[passed, beside], rr, 0.01, Vec2::new(-0.2 + 0.02 + rr + 0.005, 0.0));
    certificate.observe(0.01, Vec2::new(-0.0015, 0.0));
    let reported = certificate.observe(0.02, Vec2::new(0.0015, 0.0));
    let truth = 0.0951 - 0.05 - rr;
    assert!(reported > truth + 1e-5, "the swept pass measured the obstacle beside the step: {reported}");
    assert!(certificate.step_floor() <= truth, "floor {} above the true minimum {truth}", certificate.step_floor());
}
