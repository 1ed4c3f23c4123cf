use hybridnav::config::Config;
use hybridnav::scenario::{ClutterSpec, Density, generate};
use proptest::prelude::*;

fn spec(n: usize, density: Density) -> ClutterSpec {
    Config::default().clutter_spec(n, density)
}

proptest! {
    #![proptest_config(crate::common::proptest_config(48))]

    /// `sparse`: no two convergence circles overlap; start and target lie outside all of them.
    #[test]
    fn sparse_maps_keep_the_papers_assumptions(seed in any::<u64>(), n in 1usize..25) {
        let s = spec(n, Density::Sparse);
        let map = generate(seed, &s).expect("sparse map fits");
        prop_assert_eq!(map.obstacles.len(), n);
        let rc = |o: &hybridnav::scenario::Obstacle| o.convergence_radius(s.body_radius, s.safety_margin);
        for (i, a) in map.obstacles.iter().enumerate() {
            prop_assert!(a.radius >= s.min_radius && a.radius <= s.max_radius);
            prop_assert!((0.0..=1.0).contains(&a.x) && (0.0..=1.0).contains(&a.y));
            prop_assert!((map.start.position() - a.centre()).norm() > rc(a));
            prop_assert!((map.target.to_vec() - a.centre()).norm() > rc(a));
            for b in &map.obstacles[i + 1..] {
                prop_assert!((a.centre() - b.centre()).norm() > rc(a) + rc(b), "circles overlap");
            }
        }
        prop_assert!(map.validate(s.body_radius).is_ok());
    }

    /// `dense`: only the bodies are apart, the robot starts clear and the target is reachable.
    #[test]
    fn dense_maps_keep_bodies_apart(seed in any::<u64>(), n in 1usize..35) {
        let s = spec(n, Density::Dense);
        let map = generate(seed, &s).expect("dense map fits");
        prop_assert_eq!(map.obstacles.len(), n);
        for (i, a) in map.obstacles.iter().enumerate() {
            prop_assert!((map.start.position() - a.centre()).norm() > s.body_radius + a.radius);
            prop_assert!((map.target.to_vec() - a.centre()).norm() > a.radius + s.body_radius);
            for b in &map.obstacles[i + 1..] {
                prop_assert!((a.centre() - b.centre()).norm() > a.radius + b.radius, "bodies overlap");
            }
        }
        prop_assert!(map.validate(s.body_radius).is_ok());
    }
}

/// A seed means the same map on every machine and every version: these numbers are pinned.
#[test]
fn seed_7_is_the_same_map_everywhere() {
    let map = generate(7, &spec(2, Density::Sparse)).unwrap();
    assert_eq!(map.name.as_deref(), Some("clutter-sparse-7"));
    assert_eq!(map.start.x, 0.06577960970206194);
    assert_eq!(map.start.heading, 1.2835047662861991);
    assert_eq!(map.target.y, 0.9101259015284284);
    assert_eq!(map.obstacles[1].x, 0.9899724639238063);
    assert_eq!(map.obstacles[1].radius, 0.02093392364466293);
}

#[test]
fn an_impossible_request_is_an_error_not_a_hang() {
    let err = generate(1, &spec(400, Density::Sparse)).expect_err("400 sparse obstacles cannot fit in 1 m²");
    assert!(err.to_string().contains("of 400"), "{err}");
}
