//! Action selection (§3.2): the rules that make an obstacle "annoying", and the paper's choice
//! among the annoying ones. The per-map index that applies them fast is
//! `crate::interface::ObstacleSet`.

use crate::math::{ParamError, Real, Vec2, check_range};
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

/// Action selection's parameters (SPEC §3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SelectionParams {
    /// Which obstacles are annoying: `proposed` (D ≤ Rc, default) or `standard` (Dro ≤ Rc).
    pub rule: SelectionRule,
    /// Safety margin δ of Rc = Rr + Ro + δ \[m\] (default 0.01, accepted 1e-6 to 10); larger
    /// orbits wider and certifies against a wider band.
    pub safety_margin: Real,
}

impl Default for SelectionParams {
    fn default() -> Self {
        Self { rule: SelectionRule::Proposed, safety_margin: 0.01 }
    }
}

impl SelectionParams {
    /// δ in [1e-6, 10] m (the robot's own scale, as `robot.body_radius`).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("selection.safety_margin", self.safety_margin, 1e-6, 10.0)
    }
}

/// The paper's detection margin of the `standard` rule: none (annoying when Dro ≤ Rc).
pub const PAPER_DETECTION_MARGIN: Real = 0.0;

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
/// it is annoying: `Proposed` D ≤ Rc, `Standard` Dro ≤ Rc + ξ, ξ = `detection_margin` (the
/// paper's is [`PAPER_DETECTION_MARGIN`]).
///
/// # Behavior
/// Both rules also require t* > 0: the obstacle's projection on (l) lies ahead of the robot.
/// A robot on its target (|l| = 0) finds nothing annoying.
///
/// # Example
/// ```
/// use hybridnav::paper::action_selection::{SelectionRule, annoyance};
/// use hybridnav::math::Vec2;
/// // Obstacle 2 cm off the middle of a 1 m segment, Rc = 6 cm: D = 0.02 ≤ Rc, t* = 0.5.
/// let hit = annoyance(SelectionRule::Proposed, Vec2::zeros(), Vec2::new(1.0, 0.0), Vec2::new(0.5, 0.02), 0.06, 0.0);
/// assert_eq!(hit, Some((0.5, 0.02)));
/// // The standard rule sees it only within Rc of the robot.
/// assert_eq!(annoyance(SelectionRule::Standard, Vec2::zeros(), Vec2::new(1.0, 0.0), Vec2::new(0.5, 0.02), 0.06, 0.0), None);
/// ```
// NOTE: t* > 0 is an interpretation the paper's figures need (it stays on in the paper
// preset): on the convergence circle D = Dro = Rc, so without it the robot is never released
// from the orbit; an obstacle behind the robot cannot be hit by driving to the target.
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

/// The paper's choice (§3.2 with SPEC §3's default): among the annoying obstacles, the one
/// whose projection on (l) is nearest the robot (ties: the lower index). `obstacles` yields
/// (centre, Rc) in index order. This is the literal scan; the controller's grid walk is
/// tested against it.
pub fn nearest_annoying(
    rule: SelectionRule,
    robot: Vec2,
    target: Vec2,
    obstacles: impl IntoIterator<Item = (Vec2, Real)>,
    detection_margin: Real,
) -> Option<Annoyance> {
    let mut best: Option<Annoyance> = None;
    let seg = target - robot;
    for (index, (centre, rc)) in obstacles.into_iter().enumerate() {
        // Only an obstacle ahead of the robot (t* > 0) can be annoying: skip the rest before
        // dividing. The same test as `annoyance`'s, sign first.
        if (centre - robot).dot(&seg) <= 0.0 {
            continue;
        }
        if let Some((along, distance)) = annoyance(rule, robot, target, centre, rc, detection_margin)
            && best.is_none_or(|b| along < b.along)
        {
            best = Some(Annoyance { index, along, distance });
        }
    }
    best
}
