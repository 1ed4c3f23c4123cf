use crate::common::{load, run};
use hybridnav::config::Config;
use hybridnav::harness::ControllerKind;
use hybridnav::math::Pose;
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::paper::robot::WheelSpeeds;
use hybridnav::scenario::Obstacle;
use hybridnav::sim::plant::{Plant, RapierPlant, RobotBody};
use hybridnav::sim::{Certificate, Verdict};
use hybridnav::sim::{Outcome, PlantKind};

/// A robot commanded straight into an obstacle at the hardware wheel limit is stopped by
/// rapier's contact: it never passes through, and the contact is reported.
#[test]
fn robot_driven_into_an_obstacle_is_stopped_not_tunnelled() {
    let config = Config::default();
    let rr = config.robot.body_radius;
    let obstacle = Obstacle::new(0.20, 0.0, 0.02);
    for speed in [config.robot.wheel_speed_max, 1.0] {
        let mut plant = RapierPlant::new(&config, Pose::new(0.0, 0.0, 0.0), &[obstacle]);
        let mut touched = false;
        let mut deepest: f64 = 0.0;
        for _ in 0..300 {
            plant.step(WheelSpeeds { right: speed, left: speed });
            let p = plant.pose();
            let gap = (p.position() - obstacle.centre()).norm() - rr - obstacle.radius;
            deepest = deepest.min(gap);
            touched |= plant.in_contact();
            assert!(p.x < obstacle.x, "passed the obstacle's centre at {speed} m/s: {p:?}");
        }
        assert!(touched, "no contact reported at {speed} m/s");
        // At the operating limit the body stays within rapier's contact tolerance; at the
        // hardware limit soft CCD keeps the transient sink under 0.3 mm.
        let allowed = if speed <= config.robot.wheel_speed_max { plant.penetration_tolerance() } else { 3e-4 };
        assert!(deepest >= -allowed, "penetrated {deepest} m at {speed} m/s");
        let final_pose = plant.pose();
        assert!(final_pose.x > 0.20 - 0.02 - rr - 0.002, "stopped too early: {final_pose:?}");
    }
}

/// The contact check that the certificate's clearance spares
/// (`RobotBody::contacts_given_clearance`, used by every episode) answers what the full walk
/// of rapier's contact graph answers, at every step of drives that approach, graze, touch
/// and push into obstacles at speeds up to the hardware limit (where rapier's speculative
/// contacts reach farthest) and then back off slowly (while rapier may recycle a pair's
/// contacts), with the default δ and with a δ below the contact reach (where the certificate
/// measures only the obstacles near a step).
#[test]
fn contact_check_spared_by_the_clearance_equals_the_full_walk() {
    let (rr, dt) = (Config::default().robot.body_radius, Config::default().plant.time_step);
    let obstacles = [Obstacle::new(0.20, 0.0, 0.02), Obstacle::new(0.21, 0.085, 0.03), Obstacle::new(0.05, -0.1, 0.02)];
    let (mut pushed, mut free, mut touching) = (0, 0, 0);
    for delta in [Config::default().selection.safety_margin, 0.002] {
        let mut config = Config::default();
        config.selection.safety_margin = delta;
        for speed in [0.05, 0.15, config.robot.wheel_speed_max, 1.0] {
            for heading in [-0.3, 0.0, 0.2, 0.45] {
                let start = Pose::new(0.0, 0.0, heading);
                let (mut world, body) = RobotBody::alone(&config, start, &obstacles);
                let mut certificate = Certificate::new(&obstacles, rr, delta, start.position());
                for step in 1..=260 {
                    let wheel = if step <= 200 { speed } else { -0.02 };
                    let trig = body.read(&world).heading_trig;
                    let _ =
                        body.actuate(&mut world, trig, WheelSpeeds { right: wheel, left: wheel }, f64::NEG_INFINITY);
                    world.step();
                    certificate.observe(step as f64 * dt, body.pose(&world).position());
                    let full = body.contacts(&world);
                    let spared = body.contacts_given_clearance(&world, certificate.step_floor());
                    assert_eq!(spared, full, "δ {delta}, {speed} m/s, heading {heading}, step {step}");
                    pushed += usize::from(full.pushed);
                    if full.any() {
                        touching += 1;
                    } else {
                        free += 1;
                    }
                }
            }
        }
    }
    assert!(pushed > 200 && free > 2000 && touching > 200, "pushed {pushed}, free {free}, touching {touching}");
}

/// The plant follows eq. (1) when nothing is in the way: a straight command drives straight.
#[test]
fn free_plant_tracks_the_commanded_unicycle_speeds() {
    let config = Config::default();
    let mut plant = RapierPlant::new(&config, Pose::new(0.0, 0.0, 0.5), &[]);
    let wheels = WheelSpeeds::from_unicycle(0.1, 0.5, config.robot.wheel_base);
    for _ in 0..200 {
        plant.step(wheels);
    }
    let (v, w) = plant.velocity();
    assert!((v.norm() - 0.1).abs() < 1e-3 && (w - 0.5).abs() < 1e-3, "v {v:?}, w {w}");
    let p = plant.pose();
    assert!((p.heading - (0.5 + 0.5 * 2.0)).abs() < 0.05, "{p:?}");
}

#[test]
fn paper_scenes_reach_the_target_certified_without_collision() {
    for name in ["paper-fig13.ron", "cluttered-room.ron"] {
        let map = load(name);
        let (r, _) = run(&map, SelectionRule::Proposed, ControllerKind::Hybrid, PlantKind::Rapier);
        assert_eq!(r.outcome, Outcome::Reached, "{name}: {r:?}");
        assert!(matches!(r.verdict(), Verdict::Clear | Verdict::Margin), "{name}: {r:?}");
        assert!(r.certificate.min_clearance > 0.0);
    }
}

/// The attraction controller alone drives into the Figure 13 obstacle: the certificate fails.
#[test]
fn fuzzy_alone_collides_and_the_certificate_says_so() {
    let map = load("paper-fig13.ron");
    let (r, _) = run(&map, SelectionRule::Proposed, ControllerKind::Fuzzy, PlantKind::Rapier);
    assert_eq!(r.verdict(), Verdict::Collision, "{r:?}");
    assert_eq!(r.outcome, Outcome::Collision);
    let contact = r.certificate.contact.expect("contact recorded");
    assert_eq!(contact.obstacle, 0);
    assert!(contact.time > 0.5 && contact.time < 3.0, "{contact:?}");
}

/// The DWA baseline reaches the target on the shipped single-obstacle maps without collision,
/// and every command it sends lies in the dynamic window of the last one: |Δv| ≤ a·dt and
/// |Δw| ≤ α·dt with the plant's acceleration limits.
#[test]
fn dwa_reaches_the_single_obstacle_maps_within_its_dynamic_window() {
    let config = Config::default();
    let dt = config.plant.time_step;
    let (dv, dw) = (config.plant.max_linear_accel * dt, config.plant.max_angular_accel * dt);
    for name in ["pass-clockwise.ron", "pass-counter-clockwise.ron"] {
        let map = load(name);
        let (r, trace) =
            crate::common::run_with(&map, &config, SelectionRule::Proposed, ControllerKind::Dwa, PlantKind::Rapier);
        assert_eq!(r.outcome, Outcome::Reached, "{name}: {r:?}");
        assert_ne!(r.verdict(), Verdict::Collision, "{name}: {r:?}");
        let mut last = (0.0, 0.0);
        for s in &trace {
            let (v, w) = s.control.wheels.to_unicycle(config.robot.wheel_base);
            assert!((v - last.0).abs() <= dv + 1e-9, "{name} t = {}: Δv = {}", s.time, v - last.0);
            assert!((w - last.1).abs() <= dw + 1e-9, "{name} t = {}: Δw = {}", s.time, w - last.1);
            assert!(v >= 0.0, "forward only");
            last = (v, w);
        }
    }
}

/// Skipping the contact computation of a robot the certificate puts beyond reach
/// (`plant.skip_far_contacts`) changes nothing rapier does to it: in drives that approach,
/// graze, push into and back off obstacles at speeds up to the hardware limit, the body's
/// pose, velocity and contacts are the same bits at every step as in a world that computes
/// every pair, also with 80 ms steps (where rapier's CCD sweeps the body: it obeys the same
/// filter) and with full CCD on. And it skips for real: on skipped steps the pair holds no
/// manifold, where the full computation keeps some near the obstacles.
#[test]
fn skipping_far_contacts_changes_no_step() {
    use hybridnav::sim::plant::far_pairs;
    let obstacles = [Obstacle::new(0.20, 0.0, 0.02), Obstacle::new(0.21, 0.085, 0.03), Obstacle::new(0.05, -0.1, 0.02)];
    let (mut skipped, mut computed, mut spared_manifolds) = (0, 0, 0);
    let mut long_steps = Config::default();
    long_steps.plant.time_step = 0.08;
    let mut full_ccd = Config::default();
    full_ccd.plant.ccd = true;
    for (name, config) in [("default", Config::default()), ("80 ms steps", long_steps), ("full CCD", full_ccd)] {
        let (rr, dt) = (config.robot.body_radius, config.plant.time_step);
        let delta = config.selection.safety_margin;
        let steps = (2.6 / dt).round() as usize;
        for speed in [0.05, 0.15, config.robot.wheel_speed_max, 1.0] {
            for heading in [-0.3, 0.0, 0.2, 0.45] {
                let start = Pose::new(0.0, 0.0, heading);
                let (mut skipping, body) = RobotBody::alone(&config, start, &obstacles);
                let (mut full, full_body) = RobotBody::alone(&config, start, &obstacles);
                let mut certificate = Certificate::new(&obstacles, rr, delta, start.position());
                for step in 1..=steps {
                    let wheels = if step * 10 <= steps * 8 { speed } else { -0.02 };
                    let wheels = WheelSpeeds { right: wheels, left: wheels };
                    let (trig, full_trig) = (body.read(&skipping).heading_trig, full_body.read(&full).heading_trig);
                    let _ = body.actuate(&mut skipping, trig, wheels, certificate.last_clearance());
                    let _ = full_body.actuate(&mut full, full_trig, wheels, f64::NEG_INFINITY);
                    let skips = body.skips_contacts(&skipping);
                    far_pairs::step(&mut skipping);
                    full.step();
                    let at = format!("{name}, {speed} m/s, heading {heading}, step {step}");
                    assert_eq!(body.read(&skipping), full_body.read(&full), "{at}");
                    assert_eq!(body.velocity(&skipping), full_body.velocity(&full), "{at}");
                    assert_eq!(body.contacts(&skipping), full_body.contacts(&full), "{at}");
                    if skips {
                        skipped += 1;
                        assert_eq!(body.manifold_count(&skipping), 0, "{at}: a skipped pair was computed");
                        spared_manifolds += full_body.manifold_count(&full);
                    } else {
                        computed += 1;
                    }
                    certificate.observe(step as f64 * dt, body.pose(&skipping).position());
                }
            }
        }
    }
    assert!(skipped > 1000 && computed > 500, "skipped {skipped} steps, computed {computed}");
    assert!(spared_manifolds >= 20, "the full computation kept {spared_manifolds} manifolds on skipped steps");
}

/// The lone rapier plant skips a step's contacts only on the clearance handed to it for that
/// step: told (wrongly) that a robot pressed against an obstacle is far, it reports no contact
/// for that step; stepped again without a clearance, it computes every pair again.
#[test]
fn the_rapier_plant_takes_a_clearance_for_one_step() {
    let config = Config::default();
    let obstacle = Obstacle::new(0.20, 0.0, 0.02);
    let mut plant = RapierPlant::new(&config, Pose::new(0.0, 0.0, 0.0), &[obstacle]);
    let push = WheelSpeeds { right: config.robot.wheel_speed_max, left: config.robot.wheel_speed_max };
    while !plant.in_contact() {
        plant.step(push);
        assert!(plant.pose().x < 0.2, "never touched: {:?}", plant.pose());
    }
    plant.set_clearance(1.0);
    plant.step(push);
    assert!(!plant.in_contact(), "the step told the robot was far computed its contacts");
    plant.step(push);
    assert!(plant.in_contact(), "a clearance held for more than one step");
}

/// A pile of 1000 exact copies is its one obstacle to everything: a blind drive into it
/// (rapier's contacts, the certificate's collision), the hybrid controller round it (selection,
/// urgency, the safety filter, the clusters) and a guided run end bit for bit as with the
/// obstacle alone.
#[test]
fn a_pile_of_copies_runs_as_its_one_obstacle() {
    use hybridnav::guidance::GuidanceMode;
    use hybridnav::harness::{RunSettings, run_map};
    use hybridnav::scenario::{Map, Point};
    let mut guided = Config::default();
    guided.guidance.mode = GuidanceMode::Roadmap;
    let without_clocks = |mut r: hybridnav::sim::EpisodeResult| {
        (r.controller_step_ns, r.planning_ms, r.wall_ms) = (0.0, 0.0, 0.0);
        r
    };
    for (config, kind) in [
        (Config::default(), ControllerKind::Fuzzy),
        (Config::default(), ControllerKind::Hybrid),
        (guided, ControllerKind::Hybrid),
    ] {
        for y in [0.005, 0.03] {
            let obstacle = Obstacle::new(0.1, y, 0.02);
            let start = Pose::new(0.0, 0.0, 0.0);
            let one =
                Map { name: None, start, target: Point { x: 0.2, y: 0.0 }, obstacles: vec![obstacle], barn: None };
            let pile = Map { obstacles: vec![obstacle; 1000], ..one.clone() };
            let settings = RunSettings::new(config.clone(), None, kind);
            let (a, b) = (run_map(&one, &settings, |_| {}), run_map(&pile, &settings, |_| {}));
            assert_eq!(without_clocks(a), without_clocks(b), "{kind:?} at y = {y}");
        }
    }
}
