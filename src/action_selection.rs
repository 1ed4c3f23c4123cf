//! Action selection (§3.2): the rules that make an obstacle "annoying". The per-map index
//! that applies them is [`crate::obstacle_set::ObstacleSet`].

pub use crate::obstacle_set::ObstacleSet;

use crate::math::{Real, Vec2};
use serde::{Deserialize, Serialize};

/// The annoyance rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SelectionRule {
    /// The paper's rule: annoying when D ≤ Rc, D the distance from Cᵢ to the robot–target
    /// segment (l).
    #[default]
    Proposed,
    /// The literature's baseline: annoying when Dro ≤ Rc.
    Standard,
}

impl SelectionRule {
    /// `"proposed"` or `"standard"`.
    pub fn label(self) -> &'static str {
        match self {
            SelectionRule::Proposed => "proposed",
            SelectionRule::Standard => "standard",
        }
    }
}

/// An annoying obstacle and where it lies along (l).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Annoyance {
    /// Index of the obstacle.
    pub index: usize,
    /// Projection parameter t* of Cᵢ on (l): 0 at the robot, 1 at the target.
    pub along: Real,
    /// D (proposed) or Dro (standard) \[m\].
    pub distance: Real,
}

/// Tests obstacle `centre` with convergence radius `rc` against the rule; `Some((t*, D))` when
/// it is annoying.
///
/// The paper's tests: `Proposed` D ≤ Rc, `Standard` Dro ≤ Rc (+ ξ, `detection_margin`).
// NOTE: both rules also require t* > 0, i.e. the obstacle's projection on (l) lies ahead of
// the robot. An obstacle behind the robot cannot be hit by driving to the target, and without
// this test a robot on the circle (where D = Dro = Rc) is never released from the orbit.
#[inline]
pub fn annoyance(
    rule: SelectionRule,
    robot: Vec2,
    target: Vec2,
    centre: Vec2,
    rc: Real,
    detection_margin: Real,
) -> Option<(Real, Real)> {
    let seg = target - robot;
    let len2 = seg.norm_squared();
    let rel = centre - robot;
    let along = if len2 > 0.0 { rel.dot(&seg) / len2 } else { 0.0 };
    if along <= 0.0 {
        return None;
    }
    let (distance, reach) = match rule {
        SelectionRule::Proposed => ((rel - seg * along.min(1.0)).norm(), rc),
        SelectionRule::Standard => (rel.norm(), rc + detection_margin),
    };
    (distance <= reach).then_some((along, distance))
}
