use crate::common::{run, shipped_maps};
use hybridnav::math::Vec2;
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::sim::certificate::{Certificate, Verdict};
use hybridnav::sim::episode::PlantKind;
use hybridnav::{Config, ControllerKind, Map};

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
