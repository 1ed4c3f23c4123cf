use crate::common::{load, run};
use hybridnav::ControllerKind;
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::sim::certificate::Verdict;
use hybridnav::sim::episode::{Outcome, PlantKind};

/// Figures 13–14: start (0, 0, π/4), target (0.20, 0.20), one obstacle near the segment. Both
/// selections reach the target without contact; `proposed` gives the shorter path.
#[test]
fn figures_13_14_both_rules_reach_and_proposed_is_shorter() {
    let map = load("paper-fig13.ron");
    for plant in [PlantKind::Kinematic, PlantKind::Rapier] {
        let (proposed, _) = run(&map, SelectionRule::Proposed, ControllerKind::Hybrid, plant);
        let (standard, _) = run(&map, SelectionRule::Standard, ControllerKind::Hybrid, plant);
        for (name, r) in [("proposed", &proposed), ("standard", &standard)] {
            assert_eq!(r.outcome, Outcome::Reached, "{plant:?} {name}: {r:?}");
            assert_ne!(r.verdict(), Verdict::Collision, "{plant:?} {name}: {r:?}");
            assert!(r.certificate.min_clearance > 0.0);
            assert!(r.avoidance_activations >= 1, "{plant:?} {name} never avoided");
        }
        let gain = standard.path_length_m / proposed.path_length_m - 1.0;
        assert!(
            gain > 0.005,
            "{plant:?}: proposed {:.4} m vs standard {:.4} m ({:.2} %)",
            proposed.path_length_m,
            standard.path_length_m,
            100.0 * gain
        );
    }
}

/// The pass maps: the robot passes on the side eq. (9) chooses and reaches the target.
#[test]
fn pass_maps_go_round_on_the_side_equation_9_chooses() {
    for (name, expect_above) in [("pass-clockwise.ron", true), ("pass-counter-clockwise.ron", false)] {
        let map = load(name);
        let (r, trace) = run(&map, SelectionRule::Proposed, ControllerKind::Hybrid, PlantKind::Rapier);
        assert_eq!(r.outcome, Outcome::Reached, "{name}: {r:?}");
        let o = map.obstacles[0];
        let beside: Vec<f64> =
            trace.iter().filter(|s| (s.pose.x - o.x).abs() < 0.005).map(|s| s.pose.y - o.y).collect();
        assert!(!beside.is_empty());
        assert!(beside.iter().all(|&dy| (dy > 0.0) == expect_above), "{name}: passed on the wrong side: {beside:?}");
        let direction = trace.iter().find_map(|s| s.control.direction).expect("avoided");
        assert_eq!(direction.label(), if expect_above { "cw" } else { "ccw" });
    }
}

/// Two obstacles in a row: two separate avoidances, target reached without contact.
#[test]
fn two_obstacles_in_a_row_are_avoided_one_after_the_other() {
    let map = load("two-in-a-row.ron");
    let (r, trace) = run(&map, SelectionRule::Proposed, ControllerKind::Hybrid, PlantKind::Rapier);
    assert_eq!(r.outcome, Outcome::Reached, "{r:?}");
    assert_ne!(r.verdict(), Verdict::Collision);
    let mut avoided: Vec<usize> = trace.iter().filter_map(|s| s.control.obstacle).collect();
    avoided.dedup();
    assert_eq!(avoided, vec![0, 1]);
}
