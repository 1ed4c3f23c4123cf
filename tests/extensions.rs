use hybridnav::config::{Config, Preset};
use hybridnav::controller::{HybridController, select};
use hybridnav::experiments::stress::Shard;
use hybridnav::experiments::stress::{StressSpec, run_batch};
use hybridnav::extensions::Extension;
use hybridnav::harness::ControllerKind;
use hybridnav::harness::RunSettings;
use hybridnav::interface::ObstacleSet;
use hybridnav::math::{Pose, Vec2};
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::paper::limit_cycle::{Direction, LimitCycle};
use hybridnav::scenario::{Density, Map, Obstacle, Point};

fn records(config: &Config, density: Density, obstacles: usize, maps: usize) -> Vec<(f64, String)> {
    let clutter = config.clutter_spec(obstacles, density);
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    let spec = StressSpec { maps, seed: 11, clutter, settings, shard: Shard::ALL, world_batch: Some(16) };
    let generated = spec.generate_all().expect("generates");
    run_batch(&spec, &generated, config.selection.rule, &|| {})
        .iter()
        .map(|e| (e.path_length_m, e.outcome.label().to_owned()))
        .collect()
}

/// Every extension's switch is live: flipping it in the default changes at least one episode
/// of a small batch where it can act (dense or sparse clutter; the `standard` rule for ξ;
/// reversal with the boundary escape off, whose stall comes first).
#[test]
fn every_extension_switch_changes_some_episode() {
    let full = Config::preset(Preset::Hybridnav);
    let mut standard = full.clone();
    standard.selection.rule = SelectionRule::Standard;
    let dense = records(&full, Density::Dense, 30, 24);
    let sparse = records(&full, Density::Sparse, 20, 24);
    let std_sparse = records(&standard, Density::Sparse, 20, 24);
    let mut no_escape = full.clone();
    no_escape.extensions.boundary_escape.enabled = false;
    let no_escape_dense = records(&no_escape, Density::Dense, 30, 24);
    for x in Extension::ALL {
        let mut without = full.clone();
        without.extensions.set_enabled(x, !full.extensions.is_enabled(x));
        let changed = if x == Extension::Reversal {
            // The escape's stall (8 s) comes before the reversal's (12 s): it acts without it.
            without.extensions.boundary_escape.enabled = false;
            records(&without, Density::Dense, 30, 24) != no_escape_dense
        } else if x == Extension::DetectionMargin {
            without.selection.rule = SelectionRule::Standard;
            records(&without, Density::Sparse, 20, 24) != std_sparse
        } else {
            records(&without, Density::Dense, 30, 24) != dense || records(&without, Density::Sparse, 20, 24) != sparse
        };
        assert!(changed, "switching {} off changed no episode", x.label());
    }
}

fn one_obstacle_map() -> Map {
    Map {
        name: None,
        start: Pose::new(0.0, 0.0, 0.0),
        target: Point { x: 0.4, y: 0.0 },
        obstacles: vec![Obstacle::new(0.2, 0.005, 0.02)],
        barn: None,
    }
}

/// Direction inheritance latches the cluster's direction during avoidance only: when the robot
/// returns to attraction the latch is cleared, so a later encounter applies eq. (9) afresh.
#[test]
fn the_direction_latch_is_cleared_when_avoidance_ends() {
    let config = Config::default();
    let map = one_obstacle_map();
    let set = ObstacleSet::for_map(&map, &config);
    let target = map.target.to_vec();
    let mut c = HybridController::new(&config);
    assert!(config.extensions.inherit_direction.enabled);
    let approaching = c.step(Pose::new(0.1, 0.0, 0.0), target, &set, 0.01);
    assert_eq!(approaching.diagnostics.obstacle, Some(0));
    assert!(c.latched().is_some(), "avoidance latches its cluster's direction");
    let past = c.step(Pose::new(0.33, 0.0, 0.0), target, &set, 0.01);
    assert_eq!(past.diagnostics.obstacle, None, "the obstacle is behind: attraction");
    assert_eq!(c.latched(), None, "the latch outlived the avoidance");
}

/// Urgency is its own extension: an obstacle the robot is inside the circle of and closing on,
/// but which the rule does not see (its projection on (l) is behind the robot), is avoided only
/// with `urgency` on.
#[test]
fn urgency_alone_decides_whether_an_unseen_close_obstacle_is_avoided() {
    // The target lies behind the robot; the obstacle ahead is not annoying (t* < 0), but the
    // robot is inside its convergence circle and moving towards it.
    let map = Map {
        name: None,
        start: Pose::new(0.0, 0.0, 0.0),
        target: Point { x: -0.5, y: 0.0 },
        obstacles: vec![Obstacle::new(0.06, 0.0, 0.02)],
        barn: None,
    };
    for urgency in [false, true] {
        let mut config = Config::default();
        config.extensions.urgency.enabled = urgency;
        let set = ObstacleSet::for_map(&map, &config);
        let (x, rule) = (&config.extensions, SelectionRule::Proposed);
        let pick = select(&set, x, rule, Vec2::zeros(), Vec2::new(1.0, 0.0), map.target.to_vec(), None, None);
        assert_eq!(pick.map(|a| a.index), urgency.then_some(0), "urgency {urgency}");
    }
}

/// The alignment gate's reference: with the virtual target run at g(t) times the field's speed,
/// the reference speed g·vr changes at ġ·vr + g²·v̇r. Checked against a finite difference along
/// a gated trajectory inside the circle, where vr varies.
#[test]
fn the_gated_reference_accel_is_the_derivative_of_the_gated_speed() {
    let cycle = LimitCycle {
        centre: Vec2::zeros(),
        radius: 0.06,
        direction: Direction::Clockwise,
        omega0: 0.1 / 0.06,
        speed_cap: 0.1,
    };
    let g = |t: f64| 0.6 + 0.3 * (3.0 * t).sin();
    let g_rate = |t: f64| 0.9 * (3.0 * t).cos();
    let dt = 1e-5;
    let mut p = Vec2::new(0.02, 0.0);
    let mut t = 0.0;
    for _ in 0..20_000 {
        let before = cycle.reference(p).slowed(g(t), g_rate(t));
        let next = cycle.advance(p, dt * g(t));
        let after = cycle.reference(next).slowed(g(t + dt), g_rate(t + dt));
        let numeric = (after.speed - before.speed) / dt;
        let analytic = 0.5 * (before.accel + after.accel);
        assert!(
            (numeric - analytic).abs() < 1e-3 * (1.0 + numeric.abs()),
            "t = {t:.3}: d(g·vr)/dt = {numeric:.6}, reference says {analytic:.6}"
        );
        p = next;
        t += dt;
    }
}
