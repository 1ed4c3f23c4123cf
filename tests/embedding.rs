//! The embedding program of the README, built against the library alone (the CI runs it with
//! `--no-default-features`): the default preset's controller in a robot loop of one's own,
//! its own kinematic robot driven round an obstacle to the target.

use hybridnav::prelude::*;

/// One step of exact unicycle kinematics, eq. (1), for wheel commands held over `dt`.
fn drive(pose: Pose, wheels: WheelSpeeds, wheel_base: Real, dt: Real) -> Pose {
    let (v, w) = wheels.to_unicycle(wheel_base);
    let heading = pose.heading + w * dt;
    let mid = pose.heading + 0.5 * w * dt;
    Pose::new(pose.x + v * mid.cos() * dt, pose.y + v * mid.sin() * dt, heading)
}

#[test]
fn the_controller_in_a_users_own_loop_goes_round_the_obstacle_to_the_target() {
    let config = Config::default();
    let obstacles = vec![Obstacle { x: 0.30, y: 0.005, radius: 0.02 }];
    let set = ObstacleSet::new(&obstacles, &config); // no Map needed
    let mut controller = HybridController::new(&config); // the default preset's controller
    let target = Vec2::new(0.6, 0.0);
    let (dt, rr, wheel_base) = (0.01, config.robot.body_radius, config.robot.wheel_base);
    let mut pose = Pose::new(0.0, 0.0, 0.0);
    let (mut closest, mut avoided, mut steps) = (Real::INFINITY, 0, 0);
    while (pose.position() - target).norm() > config.episode.goal_tolerance && steps < 12_000 {
        let out = controller.step(pose, target, &set, dt);
        let (right, left) = (out.wheels.right, out.wheels.left);
        assert!(right.abs() <= config.robot.wheel_speed_max && left.abs() <= config.robot.wheel_speed_max);
        avoided += usize::from(out.diagnostics.mode == Mode::Avoidance);
        pose = drive(pose, out.wheels, wheel_base, dt);
        closest = closest.min((pose.position() - obstacles[0].centre()).norm() - obstacles[0].radius - rr);
        steps += 1;
    }
    assert!((pose.position() - target).norm() <= config.episode.goal_tolerance, "target not reached: {pose:?}");
    assert!(avoided > 0, "the obstacle on the line was avoided on its limit cycle");
    assert!(closest > 0.0, "the body touched the obstacle: clearance {closest}");
}

/// A controller of one's own returns a plain command; the rapier plant runs it and the
/// certificate judges it like a built-in one.
#[test]
fn a_users_own_controller_runs_on_the_rapier_plant_and_is_certified() {
    struct Beeline;
    impl Controller for Beeline {
        fn step(&mut self, pose: Pose, target: Vec2, _: &ObstacleSet, _dt: Real) -> ControlOutput {
            let to = target - pose.position();
            let bearing = wrap_angle(to.y.atan2(to.x) - pose.heading);
            let v = (0.5 * to.norm()).min(0.2) * bearing.cos().max(0.0);
            ControlOutput::new(WheelSpeeds::from_unicycle(v, 4.0 * bearing, 0.053).saturate(0.3))
        }
        fn reset(&mut self) {}
    }
    let config = Config::default();
    let ron = "(start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 0.6, y: 0.0), \
               obstacles: [(x: 0.3, y: 0.0, radius: 0.02)])";
    let map = Map::from_ron_str(ron, "inline", config.robot.body_radius).unwrap();
    let blind = hybridnav::sim::run_with(&map, &config, &mut Beeline, |_| {});
    assert_eq!(blind.outcome, Outcome::Collision);
    assert!(blind.certificate.min_clearance < 0.0);
    let mut hybrid = HybridController::new(&config);
    let guided = hybridnav::sim::run_with(&map, &config, &mut hybrid, |_| {});
    assert_eq!(guided.outcome, Outcome::Reached);
    assert!(guided.certificate.min_clearance > 0.0);
}
