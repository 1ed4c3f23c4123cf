//! Action selection (§3.2): which obstacle, if any, is "annoying".

use crate::math::{Real, Vec2};
use crate::obstacle::Obstacle;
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
    /// D (proposed) or Dro (standard) [m].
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
    let along = if len2 > 0.0 {
        rel.dot(&seg) / len2
    } else {
        0.0
    };
    if along <= 0.0 {
        return None;
    }
    let (distance, reach) = match rule {
        SelectionRule::Proposed => ((rel - seg * along.min(1.0)).norm(), rc),
        SelectionRule::Standard => (rel.norm(), rc + detection_margin),
    };
    (distance <= reach).then_some((along, distance))
}

/// The obstacles of one map with their convergence radii, ready for selection.
#[derive(Debug, Clone)]
pub struct ObstacleSet {
    obstacles: Vec<Obstacle>,
    convergence_radii: Vec<Real>,
    detection_margin: Real,
}

impl ObstacleSet {
    /// Precomputes Rc = Rr + Ro + δ for every obstacle.
    pub fn new(
        obstacles: &[Obstacle],
        body_radius: Real,
        safety_margin: Real,
        detection_margin: Real,
    ) -> Self {
        Self {
            detection_margin,
            obstacles: obstacles.to_vec(),
            convergence_radii: obstacles
                .iter()
                .map(|o| o.convergence_radius(body_radius, safety_margin))
                .collect(),
        }
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Rc of obstacle `index`.
    pub fn convergence_radius(&self, index: usize) -> Real {
        self.convergence_radii[index]
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.obstacles.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }

    /// Whether obstacle `index` is annoying for the robot at `robot` heading for `target`.
    #[inline]
    pub fn is_annoying(
        &self,
        rule: SelectionRule,
        robot: Vec2,
        target: Vec2,
        index: usize,
    ) -> bool {
        annoyance(
            rule,
            robot,
            target,
            self.obstacles[index].centre(),
            self.convergence_radii[index],
            self.detection_margin,
        )
        .is_some()
    }

    /// The annoying obstacle whose projection on (l) is nearest the robot (§3.2 default), or
    /// `None` when the path is free and the attraction controller drives.
    pub fn select(&self, rule: SelectionRule, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        let mut best: Option<Annoyance> = None;
        for (index, (o, &rc)) in self
            .obstacles
            .iter()
            .zip(&self.convergence_radii)
            .enumerate()
        {
            if let Some((along, distance)) =
                annoyance(rule, robot, target, o.centre(), rc, self.detection_margin)
                && best.is_none_or(|b| along < b.along)
            {
                best = Some(Annoyance {
                    index,
                    along,
                    distance,
                });
            }
        }
        best
    }
}
