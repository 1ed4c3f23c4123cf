//! `hybridnav check`: what a map holds for the controller (clusters of overlapping convergence
//! circles, a target inside one) and whether its target is reachable for the robot's disc.

use crate::config::Config;
use crate::guidance::{NoPlan, shortest_path};
use crate::interface::overlap_components;
use crate::scenario::Map;
use std::collections::BTreeMap;

/// Whether the robot's disc can reach the target, by the tangent graph (whatever the guidance
/// mode).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reachability {
    /// A path exists; its length \[m\] for the disc with clearance δ.
    Reachable(f64),
    /// No path from start to target.
    Unreachable,
    /// The planner spent its budget (`guidance.budget`) first.
    Undecided,
}

/// The findings of `check` on one map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapCheck {
    /// Obstacles on the map.
    pub obstacles: usize,
    /// Obstacles whose convergence circle overlaps another's.
    pub clustered: usize,
    /// Clusters of two or more overlapping convergence circles.
    pub clusters: usize,
    /// Convergence circles the target lies inside.
    pub target_inside: usize,
    /// Whether the target can be reached.
    pub reachability: Reachability,
}

impl MapCheck {
    /// Checks `map` under `config` (Rc = Rr + Ro + δ, not shrunk).
    pub fn of(map: &Map, config: &Config) -> Self {
        let (rr, delta) = (config.robot.body_radius, config.selection.safety_margin);
        let centres: Vec<_> = map.obstacles.iter().map(|o| o.centre()).collect();
        let radii: Vec<f64> = map.obstacles.iter().map(|o| o.convergence_radius(rr, delta)).collect();
        let mut sizes = BTreeMap::<u32, usize>::new();
        for c in overlap_components(&centres, &radii) {
            *sizes.entry(c).or_default() += 1;
        }
        let target = map.target.to_vec();
        let reachability = match shortest_path(map, config) {
            Ok((plan, _)) => Reachability::Reachable(plan.length),
            Err(NoPlan::Unreachable) => Reachability::Unreachable,
            Err(NoPlan::Budget) => Reachability::Undecided,
        };
        Self {
            obstacles: map.obstacles.len(),
            clustered: sizes.values().filter(|&&n| n > 1).sum(),
            clusters: sizes.values().filter(|&&n| n > 1).count(),
            target_inside: map
                .obstacles
                .iter()
                .zip(&radii)
                .filter(|(o, rc)| (target - o.centre()).norm() < **rc)
                .count(),
            reachability,
        }
    }
}
