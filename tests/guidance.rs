use crate::common::load;
use hybridnav::config::Config;
use hybridnav::guidance::{Disc, GuidanceMode, Piece, PlannedPath, TangentGraph, shortest_path};
use hybridnav::harness::ControllerKind;
use hybridnav::harness::{RunSettings, run_map};
use hybridnav::math::{Pose, Real, Vec2};
use hybridnav::scenario::Point;
use hybridnav::scenario::{Density, generate};
use hybridnav::scenario::{Map, Obstacle};
use hybridnav::sim::Outcome;
use hybridnav::sim::Verdict;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use std::collections::BinaryHeap;

fn guided() -> Config {
    let mut config = Config::default();
    config.guidance.mode = GuidanceMode::Roadmap;
    config
}

/// Random discs in a 1 m square, start and goal in opposite corners, outside every disc.
fn random_discs(seed: u64, count: usize) -> (Vec<Disc>, Vec2, Vec2) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut unit = || (rng.next_u64() >> 11) as Real / (1u64 << 53) as Real;
    let (start, goal) = (Vec2::new(0.02, 0.03), Vec2::new(0.97, 0.95));
    let mut discs = Vec::new();
    while discs.len() < count {
        let d = Disc { centre: Vec2::new(unit(), unit()), radius: 0.03 + 0.07 * unit() };
        if (d.centre - start).norm() > d.radius + 1e-3 && (d.centre - goal).norm() > d.radius + 1e-3 {
            discs.push(d);
        }
    }
    (discs, start, goal)
}

/// Every 0.2 mm of the path, against every disc by brute force: the smallest signed distance
/// to a disc boundary (negative inside), and the largest gap between consecutive pieces.
fn brute_force(path: &PlannedPath, discs: &[Disc], start: Vec2, goal: Vec2) -> (Real, Real) {
    let mut worst = Real::INFINITY;
    let mut gap: Real = 0.0;
    let mut at = start;
    for piece in &path.pieces {
        gap = gap.max((piece.point_at(0.0) - at).norm());
        let samples = (piece.length() / 2e-4).ceil().max(1.0) as usize;
        for k in 0..=samples {
            let p = piece.point_at(k as Real / samples as Real);
            for d in discs {
                worst = worst.min((p - d.centre).norm() - d.radius);
            }
        }
        at = piece.point_at(1.0);
    }
    (worst, gap.max((goal - at).norm()))
}

/// 8-connected A* over the centres of a `cell` grid, a cell free only when its centre is
/// `cell`·√2/2 clear of every disc, so that every grid move is a truly free segment: its length
/// bounds the exact shortest path from above.
fn grid_astar(discs: &[Disc], start: Vec2, goal: Vec2, cell: Real) -> Option<Real> {
    let n = (1.0 / cell).ceil() as i64 + 1;
    let pad = cell * std::f64::consts::SQRT_2 / 2.0;
    let centre = |x: i64, y: i64| Vec2::new(x as Real * cell, y as Real * cell);
    let free: Vec<bool> = (0..n * n)
        .map(|i| {
            let p = centre(i % n, i / n);
            discs.iter().all(|d| (p - d.centre).norm() >= d.radius + pad)
        })
        .collect();
    let snap = |p: Vec2| ((p.x / cell).round() as i64, (p.y / cell).round() as i64);
    let ((sx, sy), (gx, gy)) = (snap(start), snap(goal));
    let leg = |a: Vec2, b: Vec2| (a - b).norm();
    // The legs from the real endpoints to their cells must be free too.
    let clear =
        |a: Vec2, b: Vec2| discs.iter().all(|d| hybridnav::math::distance_to_segment(d.centre, a, b) >= d.radius);
    if !free[(sy * n + sx) as usize] || !free[(gy * n + gx) as usize] {
        return None;
    }
    if !clear(start, centre(sx, sy)) || !clear(goal, centre(gx, gy)) {
        return None;
    }
    let mut cost = vec![Real::INFINITY; (n * n) as usize];
    let mut heap = BinaryHeap::new();
    let key = |c: Real| std::cmp::Reverse((c * 1e9) as u64);
    cost[(sy * n + sx) as usize] = 0.0;
    heap.push((key(leg(centre(sx, sy), centre(gx, gy))), sx, sy));
    while let Some((_, x, y)) = heap.pop() {
        if (x, y) == (gx, gy) {
            break;
        }
        let g = cost[(y * n + x) as usize];
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let (nx, ny) = (x + dx, y + dy);
            if nx < 0 || ny < 0 || nx >= n || ny >= n || !free[(ny * n + nx) as usize] {
                continue;
            }
            let c = g + cell * ((dx * dx + dy * dy) as Real).sqrt();
            if c < cost[(ny * n + nx) as usize] {
                cost[(ny * n + nx) as usize] = c;
                heap.push((key(c + leg(centre(nx, ny), centre(gx, gy))), nx, ny));
            }
        }
    }
    let inner = cost[(gy * n + gx) as usize];
    inner.is_finite().then(|| inner + leg(start, centre(sx, sy)) + leg(goal, centre(gx, gy)))
}

/// The planner's path is collision-free for the disc (checked by brute force, not by the
/// planner's own tests), continuous, and no longer than a conservative grid A* path; where
/// the grid finds a path, so does the planner.
#[test]
fn tangent_graph_paths_are_free_continuous_and_no_longer_than_grid_astar() {
    let mut planned = 0;
    for seed in 0..40 {
        let (discs, start, goal) = random_discs(seed, 6 + (seed as usize % 20));
        let graph = TangentGraph::new(discs.clone());
        let plan = graph.plan(start, goal);
        let grid = grid_astar(&discs, start, goal, 0.005);
        if let Some(grid_length) = grid {
            let plan = plan.as_ref().unwrap_or_else(|| panic!("seed {seed}: grid A* found a path, the planner none"));
            assert!(plan.length <= grid_length + 1e-9, "seed {seed}: {} > grid {grid_length}", plan.length);
        }
        if let Some(plan) = plan {
            let (clearance, gap) = brute_force(&plan, &discs, start, goal);
            assert!(clearance > -1e-7, "seed {seed}: path enters a disc by {}", -clearance);
            assert!(gap < 1e-9, "seed {seed}: pieces do not join ({gap})");
            let sum: Real = plan.pieces.iter().map(Piece::length).sum();
            assert!((sum - plan.length).abs() < 1e-9);
            assert!(plan.length >= (goal - start).norm() - 1e-12);
            planned += 1;
        }
    }
    assert!(planned >= 30, "most random maps have a path ({planned}/40)");
}

/// Between two discs, the shortest path is the straight line when it is free, and the taut
/// string round one disc (tangent, arc, tangent) when it is not.
#[test]
fn tangent_graph_matches_the_closed_form_round_one_disc() {
    let disc = Disc { centre: Vec2::new(0.5, 0.0), radius: 0.1 };
    let graph = TangentGraph::new(vec![disc]);
    let (a, b) = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0));
    let plan = graph.plan(a, b).expect("a path round the disc");
    // Each tangent: √(0.5² − 0.1²); the arc between the tangent points: 0.1·(π − 2·acos(0.1/0.5)).
    let tangent = (0.25 - 0.01 as Real).sqrt();
    let arc = 0.1 * (std::f64::consts::PI - 2.0 * (0.2 as Real).acos());
    assert!((plan.length - (2.0 * tangent + arc)).abs() < 1e-9, "{}", plan.length);
    assert_eq!(plan.pieces.len(), 3);
    assert!(matches!(plan.pieces[1], Piece::Arc { .. }));
    let free = graph.plan(Vec2::new(0.0, 0.5), Vec2::new(1.0, 0.5)).expect("the straight line");
    assert!((free.length - 1.0).abs() < 1e-12);
    assert_eq!(free.pieces.len(), 1);
}

/// A wall of overlapping discs across the way: the path goes round one end of the wall, never
/// through the overlaps (the arcs inside a neighbour are not free).
#[test]
fn tangent_graph_goes_round_a_wall_of_overlapping_discs() {
    let discs: Vec<Disc> =
        (0..9).map(|k| Disc { centre: Vec2::new(0.5, 0.1 + 0.1 * k as Real), radius: 0.07 }).collect();
    let (start, goal) = (Vec2::new(0.0, 0.5), Vec2::new(1.0, 0.5));
    let plan = TangentGraph::new(discs.clone()).plan(start, goal).expect("round an end");
    let (clearance, gap) = brute_force(&plan, &discs, start, goal);
    assert!(clearance > -1e-7, "the path enters the wall by {}", -clearance);
    assert!(gap < 1e-9);
    // Round the top or bottom disc: at least start → (0.5, 0.97) → goal.
    let round = 2.0 * (0.25 + 0.47 * 0.47 as Real).sqrt();
    assert!(plan.length >= round, "{} < {round}", plan.length);
    let grid = grid_astar(&discs, start, goal, 0.005).expect("the grid goes round too");
    assert!(plan.length <= grid);
}

/// A small disc sitting on a big one's top: the path over them follows the big disc, climbs
/// over the small one and comes down again, never along the big disc's arc under the small one.
#[test]
fn tangent_graph_arcs_do_not_pass_under_an_overlapping_disc() {
    let discs = vec![
        Disc { centre: Vec2::new(0.5, 0.0), radius: 0.2 },
        Disc { centre: Vec2::new(0.5, 0.22), radius: 0.06 },
        // A floor below: the way round the bottom is shut.
        Disc { centre: Vec2::new(0.5, -0.3), radius: 0.2 },
    ];
    let (start, goal) = (Vec2::new(0.0, 0.05), Vec2::new(1.0, 0.05));
    let plan = TangentGraph::new(discs.clone()).plan(start, goal).expect("over the top");
    let (clearance, gap) = brute_force(&plan, &discs, start, goal);
    assert!(clearance > -1e-7, "the path enters a disc by {}", -clearance);
    assert!(gap < 1e-9);
    let top = plan
        .pieces
        .iter()
        .flat_map(|p| [p.point_at(0.0), p.point_at(0.5), p.point_at(1.0)])
        .fold(0.0, |m: Real, p| m.max(p.y));
    assert!(top > 0.27, "the path climbs over the small disc ({top})");
}

fn ring_map() -> Map {
    // Twelve obstacles of radius 0.02 on a circle of radius 0.15 round the target: their
    // bodies leave gaps of ~3.8 cm, narrower than the robot (7 cm).
    let obstacles = (0..12)
        .map(|k| {
            let a = k as Real * std::f64::consts::TAU / 12.0;
            Obstacle::new(0.6 + 0.15 * a.cos(), 0.5 + 0.15 * a.sin(), 0.02)
        })
        .collect();
    Map {
        name: Some("ring".into()),
        start: Pose::new(0.0, 0.0, 0.0),
        target: Point { x: 0.6, y: 0.5 },
        obstacles,
        barn: None,
    }
}

/// A target enclosed by a ring of overlapping convergence circles is `unreachable` at once
/// under guidance (no 120 s timeout), and `check` says so with exit code 1.
#[test]
fn an_enclosed_target_is_reported_unreachable() {
    let map = ring_map();
    assert!(shortest_path(&map, &guided()).is_err());
    let settings = RunSettings::new(guided(), None, ControllerKind::Hybrid);
    let result = run_map(&map, &settings, |_| {});
    assert_eq!(result.outcome, Outcome::Unreachable);
    assert_eq!(result.steps, 0);
    // Without the ring's closing obstacle the same target is reachable.
    let mut open = map.clone();
    open.obstacles.remove(0);
    assert!(shortest_path(&open, &guided()).is_ok());

    let dir = std::env::temp_dir().join(format!("hybridnav-guidance-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("ring.ron");
    std::fs::write(&file, map.to_ron_string().unwrap()).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hybridnav"))
        .args(["check", file.to_str().unwrap()])
        .output()
        .expect("binary runs");
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("unreachable"), "{text}");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_hybridnav"))
        .args(["run", file.to_str().unwrap(), "--guidance", "roadmap"])
        .output()
        .expect("binary runs");
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stdout).contains("unreachable"));
}

/// BARN world 58 (shipped) traps the reactive controller without its boundary escape behind
/// a wall; guided, it reaches the target without collision, on a path close to the planned
/// one.
#[test]
fn guidance_finishes_a_barn_world_the_reactive_controller_does_not() {
    let map = load("barn/barn-58.ron");
    let mut no_escape = Config::default();
    no_escape.extensions.boundary_escape.enabled = false;
    let reactive = run_map(&map, &RunSettings::new(no_escape, None, ControllerKind::Hybrid), |_| {});
    assert_eq!(reactive.outcome, Outcome::Stuck);
    let result = run_map(&map, &RunSettings::new(guided(), None, ControllerKind::Hybrid), |_| {});
    assert_eq!(result.outcome, Outcome::Reached);
    assert_ne!(result.verdict(), Verdict::Collision);
    assert!(result.planned_length_m > 1.0);
    assert!(
        result.path_length_m < 1.1 * result.planned_length_m,
        "{} vs {}",
        result.path_length_m,
        result.planned_length_m
    );
}

/// Dense generated clutter, guided: every map reached without collision, the same way twice.
#[test]
fn guided_dense_clutter_is_reached_and_deterministic() {
    let config = guided();
    let spec = config.clutter_spec(30, Density::Dense);
    let settings = RunSettings::new(config, None, ControllerKind::Hybrid);
    for seed in 0..12 {
        let map = generate(seed, &spec).expect("the generator places 30 obstacles");
        let a = run_map(&map, &settings, |_| {});
        let b = run_map(&map, &settings, |_| {});
        assert_eq!(a.outcome, Outcome::Reached, "seed {seed}");
        assert_ne!(a.verdict(), Verdict::Collision, "seed {seed}");
        assert_eq!((a.steps, a.path_length_m.to_bits(), a.replans), (b.steps, b.path_length_m.to_bits(), b.replans));
    }
}

/// A plan that runs out of its budget is undecided, not `unreachable`: the run goes on
/// reactive (and reaches the target on a map the reactive controller finishes), and `check`
/// says undecided with exit 0.
#[test]
fn a_spent_planning_budget_leaves_the_run_reactive() {
    let map = load("barn/barn-0.ron");
    let mut config = guided();
    config.guidance.budget = 500;
    assert_eq!(shortest_path(&map, &config).err(), Some(hybridnav::guidance::NoPlan::Budget));
    let starved = run_map(&map, &RunSettings::new(config, None, ControllerKind::Hybrid), |_| {});
    let reactive = run_map(&map, &RunSettings::new(Config::default(), None, ControllerKind::Hybrid), |_| {});
    assert_eq!(starved.outcome, Outcome::Reached);
    assert_eq!((starved.steps, starved.planned_length_m), (reactive.steps, 0.0));
    assert!(starved.planning_ms > 0.0);

    let dir = std::env::temp_dir().join(format!("hybridnav-guidance-budget-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cfg = dir.join("starved.ron");
    std::fs::write(&cfg, "(guidance: (budget: 500))").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hybridnav"))
        .args([
            "check",
            crate::common::map_path("barn/barn-0.ron").to_str().unwrap(),
            "--config",
            cfg.to_str().unwrap(),
        ])
        .output()
        .expect("binary runs");
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("undecided"));
}

/// A replan that finds no path (the robot shut in a ring of overlapping discs, off the path)
/// is not retried on every step the robot stays off the path, only after `replan_after`.
#[test]
fn a_failed_replan_waits_for_replan_after() {
    let config = guided();
    let ring: Vec<Obstacle> = (0..16)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 16.0;
            Obstacle::new(0.5 + 0.15 * a.cos(), 0.7 + 0.15 * a.sin(), 0.03)
        })
        .collect();
    let map = Map {
        name: None,
        start: Pose::new(0.0, 0.0, 0.0),
        target: Point { x: 1.0, y: 0.0 },
        obstacles: ring,
        barn: None,
    };
    let set = hybridnav::interface::ObstacleSet::for_map(&map, &config);
    let mut guide = hybridnav::guidance::Guide::new(&map, &set, &config).expect("the straight line is free");
    let inside = Pose::new(0.5, 0.7, 0.0);
    let (dt, wait) = (0.01, config.guidance.replan_after);
    let steps = (0.9 * wait / dt) as usize;
    for _ in 0..steps {
        let _ = guide.aim(inside, dt);
    }
    assert_eq!(guide.replans(), 1, "retried before replan_after");
    for _ in 0..steps {
        let _ = guide.aim(inside, dt);
    }
    assert_eq!(guide.replans(), 2, "retried once replan_after passed");
}
