//! Invariants over random input (proptest): wheel commands stay finite and within the limit,
//! non-finite input is refused before the controller, the plant never penetrates an obstacle
//! deeper than rapier's penetration tolerance (its prediction distance).

use hybridnav::config::Config;
use hybridnav::controller::HybridController;
use hybridnav::harness::ControllerKind;
use hybridnav::interface::ObstacleSet;
use hybridnav::math::Pose;
use hybridnav::paper::robot::WheelSpeeds;
use hybridnav::reference;
use hybridnav::scenario::Obstacle;
use hybridnav::scenario::{Map, Point};
use hybridnav::sim::plant::{Plant, RapierPlant};
use proptest::prelude::*;

fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![4 => -1.0f64..1.0, 1 => -1e3f64..1e3, 1 => Just(0.0)]
}

fn pose() -> impl Strategy<Value = Pose> {
    (coordinate(), coordinate(), -10.0f64..10.0).prop_map(|(x, y, h)| Pose::new(x, y, h))
}

fn obstacles() -> impl Strategy<Value = Vec<Obstacle>> {
    proptest::collection::vec(
        (coordinate(), coordinate(), 1e-6f64..0.2).prop_map(|(x, y, r)| Obstacle::new(x, y, r)),
        0..25,
    )
}

proptest! {
    #![proptest_config(crate::common::proptest_config(200))]

    /// For every finite input (robot inside obstacles, on the target, far away) the commands
    /// are finite and within ±wheel_speed_max, step after step.
    #[test]
    fn wheel_commands_are_finite_and_within_the_limit(
        poses in proptest::collection::vec(pose(), 1..30),
        target in (coordinate(), coordinate()),
        obstacles in obstacles(),
        rule in prop_oneof![Just(hybridnav::paper::action_selection::SelectionRule::Proposed), Just(hybridnav::paper::action_selection::SelectionRule::Standard)],
    ) {
        let mut config = Config::default();
        config.selection.rule = rule;
        let map = Map { name: None, start: poses[0], target: Point { x: target.0, y: target.1 }, obstacles, barn: None };
        let set = ObstacleSet::for_map(&map, &config);
        let mut controller = HybridController::new(&config);
        let limit = config.robot.wheel_speed_max;
        for p in poses {
            let out = controller.step(p, map.target.to_vec(), &set, 0.01);
            let w = out.wheels;
            prop_assert!(w.right.is_finite() && w.left.is_finite(), "{out:?}");
            prop_assert!(w.right.abs() <= limit + 1e-12 && w.left.abs() <= limit + 1e-12, "{out:?}");
        }
    }

    /// A map with any non-finite number is refused, as RON text and as a value built in code.
    #[test]
    fn non_finite_input_is_refused_before_the_controller(field in 0usize..8, bad in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)]) {
        let rr = Config::default().robot.body_radius;
        let mut map = Map { name: None, start: Pose::new(0.0, 0.0, 0.0), target: Point { x: 0.3, y: 0.3 }, obstacles: vec![Obstacle::new(0.15, 0.0, 0.02)], barn: None };
        match field {
            0 => map.start.x = bad,
            1 => map.start.y = bad,
            2 => map.start.heading = bad,
            3 => map.target.x = bad,
            4 => map.target.y = bad,
            5 => map.obstacles[0].x = bad,
            6 => map.obstacles[0].y = bad,
            _ => map.obstacles[0].radius = bad,
        }
        prop_assert!(map.validate(rr).is_err());
        let text = map.to_ron_string().unwrap();
        prop_assert!(Map::from_ron_str(&text, "bad.ron", rr).is_err(), "{text}");
    }
}

proptest! {
    #![proptest_config(crate::common::proptest_config(64))]

    /// Driven at random up to the 0.3 m/s wheel limit among random obstacles, the body never
    /// sinks into one deeper than rapier's penetration tolerance (its prediction distance).
    #[test]
    fn the_plant_never_penetrates_beyond_the_contact_tolerance(
        obstacles in proptest::collection::vec((-0.3f64..0.3, -0.3f64..0.3, 0.01f64..0.05), 1..12),
        commands in proptest::collection::vec((-0.3f64..0.3, -0.3f64..0.3), 10),
    ) {
        let config = Config::default();
        let rr = config.robot.body_radius;
        let obstacles: Vec<Obstacle> = obstacles
            .into_iter()
            .map(|(x, y, r)| Obstacle::new(x, y, r))
            .filter(|o| o.centre().norm() > rr + o.radius + 1e-3)
            .collect();
        let mut plant = RapierPlant::new(&config, Pose::new(0.0, 0.0, 0.0), &obstacles);
        let tolerance = plant.penetration_tolerance();
        for (right, left) in commands {
            for _ in 0..30 {
                plant.step(WheelSpeeds { right, left });
                let p = plant.pose().position();
                for o in &obstacles {
                    let depth = (p - o.centre()).norm() - rr - o.radius;
                    prop_assert!(depth >= -tolerance, "penetration {depth} > tolerance {tolerance}");
                }
                if let Some(d) = plant.deepest_contact() {
                    prop_assert!(d >= -tolerance, "rapier reports {d}");
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(crate::common::proptest_config(64))]

    /// The grid walk of action selection finds exactly what testing every obstacle finds.
    #[test]
    fn grid_selection_equals_the_full_scan(
        seed in 0u64..1000,
        n in prop_oneof![Just(10usize), Just(300), Just(3000)],
        rule in prop_oneof![Just(hybridnav::paper::action_selection::SelectionRule::Proposed), Just(hybridnav::paper::action_selection::SelectionRule::Standard)],
    ) {
        let config = Config::default();
        let map = hybridnav::experiments::bench::fixtures::scene(n, seed);
        let set = ObstacleSet::for_map(&map, &config);
        let target = map.target.to_vec();
        for p in hybridnav::experiments::bench::fixtures::probe_poses(&map, 50, seed) {
            let grid = reference::select_by_grid(&set, rule, p.position(), target).map(|a| a.index);
            let scan = reference::select_by_scan(&set, rule, p.position(), target).map(|a| a.index);
            prop_assert_eq!(grid, scan, "at {:?}", p);
        }
    }
}

proptest! {
    #![proptest_config(crate::common::proptest_config(48))]

    /// The urgency scan finds exactly the obstacle (and depth) the grid finds.
    #[test]
    fn urgency_scan_equals_the_grid(seed in 0u64..1000, n in prop_oneof![Just(10usize), Just(30), Just(100)]) {
        let config = Config::default();
        let map = hybridnav::experiments::bench::fixtures::scene(n, seed);
        let set = ObstacleSet::for_map(&map, &config);
        let mut urgent = 0;
        for p in hybridnav::experiments::bench::fixtures::probe_poses(&map, 200, seed) {
            let heading = hybridnav::math::Vec2::new(p.heading.cos(), p.heading.sin());
            let grid = reference::deepest_urgent_by_grid(&set, p.position(), heading);
            let scan = reference::deepest_urgent_by_scan(&set, p.position(), heading);
            prop_assert_eq!(grid, scan, "at {:?}", p);
            urgent += usize::from(scan.is_some());
        }
        prop_assert!(urgent > 0 || n == 10, "no probe was urgent: the test tests nothing");
    }

    /// The certificate's tracked nearest obstacle gives, at every step of a drive that grazes
    /// and enters obstacles, exactly the clearance a fresh query gives: on maps it scans (10,
    /// 30 obstacles) and on one it searches through its BVH (100).
    #[test]
    fn tracked_clearance_equals_a_fresh_query(seed in 0u64..1000, n in prop_oneof![Just(10usize), Just(30), Just(100)]) {
        use hybridnav::math::Vec2;
        use hybridnav::sim::Certificate;
        let rr = Config::default().robot.body_radius;
        let map = hybridnav::experiments::bench::fixtures::scene(n, seed);
        let mut p = map.start.position();
        let mut certificate = Certificate::new(&map.obstacles, rr, 0.01, p);
        let mut near = 0;
        for (leg, o) in map.obstacles.iter().cycle().skip(seed as usize % n).take(6).enumerate() {
            // Head for an obstacle's centre (into it), 1.5 mm a step, then on to the next.
            for k in 0..300 {
                let to = o.centre() - p;
                let wobble = Vec2::new(-to.y, to.x) * (0.3 * ((k + leg) as f64 * 0.1).sin());
                let step = (to + wobble).normalize() * 0.0015;
                p += step;
                let t = (leg * 300 + k + 1) as f64 * 0.01;
                let _ = certificate.observe(t, p);
                let fresh = certificate.clearance_at(p).0;
                prop_assert_eq!(certificate.last_clearance().to_bits(), fresh.to_bits(), "at {:?}", p);
                near += usize::from(fresh < 0.02);
                if to.norm() < 0.002 {
                    break;
                }
            }
        }
        prop_assert!(near > 0, "the drive never came near an obstacle");
    }
}

/// A result without its wall-clock fields.
fn deterministic(mut r: hybridnav::sim::EpisodeResult) -> hybridnav::sim::EpisodeResult {
    r.controller_step_ns = 0.0;
    r.planning_ms = 0.0;
    r.wall_ms = 0.0;
    r
}

/// The selection and filter watches change nothing: episodes under both presets, both selection rules,
/// guidance (a moving aim) and a sensing range end bit for bit as with every obstacle tested
/// every step, and the watch was in use.
#[test]
fn the_selection_watch_changes_no_result() {
    use hybridnav::guidance::GuidanceMode;
    use hybridnav::harness::RunSettings;
    use hybridnav::paper::action_selection::SelectionRule;
    use hybridnav::scenario::{Density, generate};
    use hybridnav::sim::run_with;
    let default = Config::default();
    let mut standard = default.clone();
    standard.selection.rule = SelectionRule::Standard;
    let mut guided = default.clone();
    guided.guidance.mode = GuidanceMode::Roadmap;
    let mut sensing = default.clone();
    sensing.sensing.range = Some(0.15);
    let paper = Config::preset(hybridnav::config::Preset::Paper);
    let mut watched = 0;
    for config in [default, standard, guided, sensing, paper] {
        let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
        for (density, obstacles) in [(Density::Sparse, 20), (Density::Dense, 30)] {
            let spec = config.clutter_spec(obstacles, density);
            for seed in 0..6 {
                let map = generate(seed, &spec).expect("a map");
                let mut with = HybridController::new(&config);
                let mut without = reference::without_watches(HybridController::new(&config));
                let a = run_with(&map, settings.sim(), &mut with, |_| {});
                let b = run_with(&map, settings.sim(), &mut without, |_| {});
                assert_eq!(deterministic(a), deterministic(b), "{density:?} seed {seed}");
                assert!(without.selection_watch().is_none());
                watched += usize::from(with.selection_watch().is_some());
            }
        }
    }
    assert!(watched > 40, "the watch was seldom in use at the end of a run ({watched} of 60): the test tests little");
    // The shipped BARN worlds (200–320 obstacles): selection walks its grid there, and the
    // watch measures every obstacle when it starts.
    let config = Config::default();
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    let mut big_watched = 0;
    let barn = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/barn");
    let mut worlds: Vec<_> = std::fs::read_dir(barn).expect("maps/barn").map(|e| e.expect("an entry").path()).collect();
    worlds.retain(|p| p.extension().is_some_and(|e| e == "ron"));
    for path in worlds {
        let map = Map::load(&path, config.robot.body_radius).expect("a shipped BARN world");
        assert!(map.obstacles.len() > hybridnav::interface::SCAN_LIMIT, "{}: a small BARN world", path.display());
        let mut with = HybridController::new(&config);
        let mut without = reference::without_watches(HybridController::new(&config));
        let a = run_with(&map, settings.sim(), &mut with, |_| {});
        let b = run_with(&map, settings.sim(), &mut without, |_| {});
        assert_eq!(deterministic(a), deterministic(b), "{}", path.display());
        big_watched += usize::from(with.selection_watch().is_some());
    }
    assert!(big_watched >= 6, "the watch was seldom in use on the BARN worlds ({big_watched} of 12)");
}
