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

/// Piles: a few discs (one in ten outsized), each drawn many times, half the draws exact copies,
/// most others jittered by up to 1 mm, some by up to 3 cm (overlapping part of a pile), in
/// random order (past 64 distinct discs the certificate searches its BVH).
fn pile() -> impl Strategy<Value = Vec<Obstacle>> {
    let radius = prop_oneof![9 => 0.002f64..0.05, 1 => Just(1.5)];
    let base = proptest::collection::vec((-0.4f64..0.4, -0.4f64..0.4, radius), 1..7);
    base.prop_flat_map(|base| {
        let jitter = prop_oneof![
            4 => Just((0.0, 0.0)),
            3 => (-1e-3f64..1e-3, -1e-3f64..1e-3),
            1 => (-0.03f64..0.03, -0.03f64..0.03)
        ];
        proptest::collection::vec((0..base.len(), jitter), 1..240).prop_map(move |draws| {
            let place = |(k, (dx, dy)): (usize, (f64, f64))| Obstacle::new(base[k].0 + dx, base[k].1 + dy, base[k].2);
            draws.into_iter().map(place).collect()
        })
    })
}

/// The components of the overlap graph by testing every pair: each disc labelled with the
/// smallest index it is connected to (labels lowered along overlaps until none changes).
fn components_by_pairs(centres: &[hybridnav::math::Vec2], radii: &[f64]) -> Vec<u32> {
    let mut label: Vec<u32> = (0..centres.len() as u32).collect();
    let mut changed = true;
    while changed {
        changed = false;
        for i in 0..centres.len() {
            for j in 0..centres.len() {
                if i != j && (centres[i] - centres[j]).norm() < radii[i] + radii[j] && label[j] < label[i] {
                    label[i] = label[j];
                    changed = true;
                }
            }
        }
    }
    label
}

/// Points around and inside a pile: at its discs' centres, and on a ring round the middle.
fn probes(obstacles: &[Obstacle]) -> Vec<hybridnav::math::Vec2> {
    use hybridnav::math::Vec2;
    let mut points: Vec<Vec2> = obstacles.iter().step_by(7).map(|o| o.centre() + Vec2::new(0.013, -0.007)).collect();
    points.extend((0..24).map(|k| {
        let a = k as f64 * 0.7;
        Vec2::new(a.cos(), a.sin()) * (0.03 + 0.02 * k as f64)
    }));
    points
}

proptest! {
    #![proptest_config(crate::common::proptest_config(64))]

    /// On piles of exact copies and jittered discs, `overlap_components` labels every disc as
    /// the pairwise test does.
    #[test]
    fn overlap_components_on_piles_equals_the_pairwise_test(obstacles in pile(), grow in prop_oneof![Just(0.0), 0.0f64..0.05]) {
        let centres: Vec<_> = obstacles.iter().map(|o| o.centre()).collect();
        let radii: Vec<f64> = obstacles.iter().map(|o| o.radius + grow).collect();
        prop_assert_eq!(hybridnav::interface::overlap_components(&centres, &radii), components_by_pairs(&centres, &radii));
    }

    /// On piles, the grid (which lists first copies only) selects and finds urgent exactly what
    /// testing every obstacle does, ties to the lower index included.
    #[test]
    fn grid_queries_on_piles_equal_the_scans(obstacles in pile(), aim in 0.0f64..6.3) {
        use hybridnav::math::Vec2;
        use hybridnav::paper::action_selection::SelectionRule;
        let config = Config::default();
        let set = ObstacleSet::new(&obstacles, &config);
        for p in probes(&obstacles) {
            let target = p + Vec2::new(aim.cos(), aim.sin()) * 0.6;
            let heading = Vec2::new((aim + 0.4).cos(), (aim + 0.4).sin());
            for rule in [SelectionRule::Proposed, SelectionRule::Standard] {
                let grid = reference::select_by_grid(&set, rule, p, target).map(|a| a.index);
                let scan = reference::select_by_scan(&set, rule, p, target).map(|a| a.index);
                prop_assert_eq!(grid, scan, "{:?} at {:?}", rule, p);
            }
            let grid = reference::deepest_urgent_by_grid(&set, p, heading);
            let scan = reference::deepest_urgent_by_scan(&set, p, heading);
            prop_assert_eq!(grid, scan, "urgent at {:?}", p);
        }
    }

    /// On piles, the certificate (which searches first copies only) finds at every point the
    /// smallest clearance of all the obstacles, at an obstacle with no earlier copy; and over a
    /// drive through the pile, the smallest clearance of every obstacle at its closest point
    /// of every step.
    #[test]
    fn the_certificate_on_piles_equals_every_obstacle_tested(obstacles in pile(), aim in 0.0f64..6.3) {
        use hybridnav::math::Vec2;
        use hybridnav::sim::Certificate;
        let rr = Config::default().robot.body_radius;
        let start = Vec2::new(aim.cos(), aim.sin()) * 0.6;
        let mut certificate = Certificate::new(&obstacles, rr, 0.01, start);
        let all = |p: Vec2| (0..obstacles.len()).map(|i| certificate.clearance_to(p, i)).fold(f64::INFINITY, f64::min);
        for p in probes(&obstacles) {
            let (best, index) = certificate.clearance_at(p);
            let index = index.expect("obstacles");
            prop_assert_eq!(best.to_bits(), all(p).to_bits(), "at {:?}", p);
            prop_assert_eq!(certificate.clearance_to(p, index).to_bits(), best.to_bits());
            prop_assert!(!obstacles[..index].contains(&obstacles[index]), "obstacle {} has an earlier copy", index);
        }
        // Straight through the middle, 2 mm a step.
        let mut lowest = all(start);
        let (mut p, step) = (start, -start.normalize() * 0.002);
        for k in 1..=600 {
            let next = p + step;
            for (i, o) in obstacles.iter().enumerate() {
                let s = hybridnav::math::closest_on_segment(p, next, o.centre());
                lowest = lowest.min(certificate.clearance_to(p + (next - p) * s, i));
            }
            let _ = certificate.observe(k as f64 * 0.01, next);
            prop_assert_eq!(certificate.last_clearance().to_bits(), certificate.clearance_at(next).0.to_bits());
            p = next;
        }
        prop_assert_eq!(certificate.report().min_clearance.to_bits(), lowest.to_bits());
    }

    /// The planner's path does not change when copies of its discs, or discs inside them, are
    /// added after them.
    #[test]
    fn copies_and_discs_inside_others_leave_the_plan_unchanged(
        base in proptest::collection::vec((-0.5f64..0.5, -0.5f64..0.5, 0.03f64..0.15), 1..8),
        copies in proptest::collection::vec((0usize..8, 0.0f64..1.0, 0.0f64..6.3, prop::bool::ANY), 0..40),
    ) {
        use hybridnav::guidance::{Disc, TangentGraph};
        use hybridnav::math::Vec2;
        let discs: Vec<Disc> = base.iter().map(|&(x, y, r)| Disc { centre: Vec2::new(x, y), radius: r }).collect();
        let mut piled = discs.clone();
        for &(k, depth, angle, inside) in &copies {
            let d = discs[k % discs.len()];
            piled.push(if inside {
                let r = 0.5 * d.radius * depth.max(0.01);
                Disc { centre: d.centre + Vec2::new(angle.cos(), angle.sin()) * ((d.radius - r) * 0.9 * depth), radius: r }
            } else {
                d
            });
        }
        let (start, goal) = (Vec2::new(-1.0, 0.01), Vec2::new(1.0, -0.02));
        let plain = TangentGraph::new(discs).plan_within(start, goal, hybridnav::guidance::DEFAULT_BUDGET);
        let with = TangentGraph::new(piled).plan_within(start, goal, hybridnav::guidance::DEFAULT_BUDGET);
        prop_assert_eq!(plain, with);
    }
}
