use crate::common::{load, presets, run, run_with};
use hybridnav::harness::ControllerKind;
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::sim::Verdict;
use hybridnav::sim::{EpisodeResult, Outcome, PlantKind, StepRecord};

/// ∫κ² ds of the driven path [1/m]: the bending energy, κ from the heading change over each
/// step's arc length. Smaller is smoother.
pub fn bending_energy(trace: &[StepRecord]) -> f64 {
    trace
        .windows(2)
        .map(|w| {
            let ds = (w[1].pose.position() - w[0].pose.position()).norm();
            let dtheta = hybridnav::math::wrap_angle(w[1].pose.heading - w[0].pose.heading);
            if ds > 1e-9 { dtheta * dtheta / ds } else { 0.0 }
        })
        .sum()
}

fn assert_reached_clear_of_contact(name: &str, r: &EpisodeResult) {
    assert_eq!(r.outcome, Outcome::Reached, "{name}: {r:?}");
    assert_ne!(r.verdict(), Verdict::Collision, "{name}: {r:?}");
    assert!(r.certificate.min_clearance > 0.0, "{name}");
    assert!(r.avoidance_activations >= 1, "{name} never avoided");
}

/// Figures 13–14 under the `hybridnav` preset: start (0, 0, π/4), target (0.20, 0.20), one
/// obstacle near the segment. Both selections reach the target without contact; `proposed`
/// gives the shorter path (the paper: about 3 %) and the smoother one, by bending energy
/// ∫κ² ds and by peak wheel acceleration.
#[test]
fn figures_13_14_hybridnav_both_rules_reach_and_proposed_is_shorter_and_smoother() {
    let map = load("paper-fig13.ron");
    for plant in [PlantKind::Kinematic, PlantKind::Rapier] {
        let (proposed, p_trace) = run(&map, SelectionRule::Proposed, ControllerKind::Hybrid, plant);
        let (standard, s_trace) = run(&map, SelectionRule::Standard, ControllerKind::Hybrid, plant);
        assert_reached_clear_of_contact(&format!("{plant:?} proposed"), &proposed);
        assert_reached_clear_of_contact(&format!("{plant:?} standard"), &standard);
        let gain = standard.path_length_m / proposed.path_length_m - 1.0;
        assert!(
            gain > 0.005,
            "{plant:?}: proposed {:.4} m vs standard {:.4} m ({:.2} %)",
            proposed.path_length_m,
            standard.path_length_m,
            100.0 * gain
        );
        let (bp, bs) = (bending_energy(&p_trace), bending_energy(&s_trace));
        assert!(bp < bs, "{plant:?}: bending energy proposed {bp:.2} ≥ standard {bs:.2} /m");
        assert!(
            proposed.max_wheel_accel < standard.max_wheel_accel,
            "{plant:?}: peak wheel acceleration proposed {:.2} ≥ standard {:.2} m/s²",
            proposed.max_wheel_accel,
            standard.max_wheel_accel
        );
    }
}

/// Figures 13–14 under the `paper` preset: `proposed` reaches the target without contact, as
/// the paper shows. The literal `standard` rule (Dro ≤ Rc, no detection margin, no alignment
/// gate) hands over to the limit cycle when the robot is δ = 1 cm from the obstacle, heading at
/// it at 0.2 m/s, and touches it: at Khepera scale the paper's comparison does not hold as
/// published (docs/paper.md).
#[test]
fn figures_13_14_paper_proposed_reaches_and_the_literal_standard_rule_touches() {
    let map = load("paper-fig13.ron");
    let paper = &presets()[0].1;
    for plant in [PlantKind::Kinematic, PlantKind::Rapier] {
        let (proposed, _) = run_with(&map, paper, SelectionRule::Proposed, ControllerKind::Hybrid, plant);
        assert_reached_clear_of_contact(&format!("paper {plant:?} proposed"), &proposed);
        let (standard, _) = run_with(&map, paper, SelectionRule::Standard, ControllerKind::Hybrid, plant);
        assert_eq!(standard.verdict(), Verdict::Collision, "paper {plant:?} standard: {standard:?}");
        assert!(standard.sim_time_s < 3.0, "the touch comes at the hand-over: {standard:?}");
    }
}

/// The pass maps, under both presets: the robot passes on the side eq. (9) chooses and reaches
/// the target.
#[test]
fn pass_maps_go_round_on_the_side_equation_9_chooses() {
    for (preset, config) in presets() {
        for (name, expect_above) in [("pass-clockwise.ron", true), ("pass-counter-clockwise.ron", false)] {
            let map = load(name);
            let (r, trace) =
                run_with(&map, &config, SelectionRule::Proposed, ControllerKind::Hybrid, PlantKind::Rapier);
            assert_eq!(r.outcome, Outcome::Reached, "{preset} {name}: {r:?}");
            let o = map.obstacles[0];
            let beside: Vec<f64> =
                trace.iter().filter(|s| (s.pose.x - o.x).abs() < 0.005).map(|s| s.pose.y - o.y).collect();
            assert!(!beside.is_empty());
            assert!(
                beside.iter().all(|&dy| (dy > 0.0) == expect_above),
                "{preset} {name}: passed on the wrong side: {beside:?}"
            );
            let direction = trace.iter().find_map(|s| s.control.diagnostics.direction).expect("avoided");
            assert_eq!(direction.label(), if expect_above { "cw" } else { "ccw" });
        }
    }
}

/// Two obstacles in a row, under both presets: two separate avoidances, target reached without
/// contact.
#[test]
fn two_obstacles_in_a_row_are_avoided_one_after_the_other() {
    for (preset, config) in presets() {
        let map = load("two-in-a-row.ron");
        let (r, trace) = run_with(&map, &config, SelectionRule::Proposed, ControllerKind::Hybrid, PlantKind::Rapier);
        assert_eq!(r.outcome, Outcome::Reached, "{preset}: {r:?}");
        assert_ne!(r.verdict(), Verdict::Collision, "{preset}");
        let mut avoided: Vec<usize> = trace.iter().filter_map(|s| s.control.diagnostics.obstacle).collect();
        avoided.dedup();
        assert_eq!(avoided, vec![0, 1], "{preset}");
    }
}

/// Figure 15's kind of scene (a cluttered room; the paper gives no coordinates, so the shipped
/// `cluttered-room.ron` is ours), under both presets: the robot reaches the target without
/// collision.
#[test]
fn figure_15_cluttered_room_is_crossed_without_collision_under_both_presets() {
    let map = load("cluttered-room.ron");
    for (preset, config) in presets() {
        let (r, _) = run_with(&map, &config, SelectionRule::Proposed, ControllerKind::Hybrid, PlantKind::Rapier);
        assert_eq!(r.outcome, Outcome::Reached, "{preset}: {r:?}");
        assert_ne!(r.verdict(), Verdict::Collision, "{preset}: {r:?}");
        assert!(r.avoidance_activations >= 3, "{preset}: the clutter was avoided: {r:?}");
    }
}
