//! Literal twins of the fast paths: slow, obviously correct versions that the tests (and a
//! user who doubts a result) compare the fast paths against. Nothing in a run calls them.

use crate::controller::HybridController;
use crate::interface::ObstacleSet;
use crate::math::{Real, Vec2};
use crate::paper::action_selection::{Annoyance, SelectionRule};
use crate::paper::fuzzy::SugenoInference;
use crate::paper::robot::WheelSpeeds;

/// The fuzzy controller's (VR, VL) at (d, φ) by eq. (5)–(6) evaluated literally: 35
/// strengths, each membership with its own `exp`; what [`SugenoInference::evaluate`] gives by
/// its fast paths.
pub fn sugeno_literal(inference: &SugenoInference, d: Real, phi: Real) -> WheelSpeeds {
    inference.evaluate_reference(d, phi)
}

/// The paper's choice (§3.2) by its literal scan over every obstacle: what
/// [`ObstacleSet::select_by_rule`] gives through the grid.
pub fn select_by_scan(set: &ObstacleSet, rule: SelectionRule, robot: Vec2, target: Vec2) -> Option<Annoyance> {
    set.select_by_scan(rule, robot, target)
}

/// The paper's choice through the grid, whatever the obstacle count.
pub fn select_by_grid(set: &ObstacleSet, rule: SelectionRule, robot: Vec2, target: Vec2) -> Option<Annoyance> {
    set.select_by_grid(rule, robot, target)
}

/// [`crate::controller::deepest_urgent`] by testing every obstacle in index order.
pub fn deepest_urgent_by_scan(set: &ObstacleSet, robot: Vec2, heading: Vec2) -> Option<(usize, Real)> {
    crate::controller::deepest_urgent_by_scan(set, robot, heading)
}

/// [`crate::controller::deepest_urgent`] through the grid, whatever the obstacle count.
pub fn deepest_urgent_by_grid(set: &ObstacleSet, robot: Vec2, heading: Vec2) -> Option<(usize, Real)> {
    crate::controller::deepest_urgent_by_grid(set, robot, heading)
}

/// `controller` without its [`crate::controller::SelectionWatch`] and
/// [`crate::controller::FilterWatch`]: selection tests every obstacle and the safety filter
/// runs every step. Its runs equal the watched controller's bit for bit.
pub fn without_watches(controller: HybridController) -> HybridController {
    controller.without_watches()
}
