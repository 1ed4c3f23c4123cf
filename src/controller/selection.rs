//! Action selection as the shipped controller runs it: the paper's choice over the obstacle
//! index (§3.2), with the selection extensions `keep_active` and `urgency` on top.

use crate::extensions::{Extensions, depth, urgent_depth};
use crate::interface::ObstacleSet;
use crate::math::{Real, Vec2};
use crate::paper::action_selection::{Annoyance, SelectionRule};

/// Up to this many obstacles, the urgency test scans them all: the grid's nine cells cost
/// about 40 ns, more than a scan of 20 obstacles.
pub const URGENCY_SCAN_LIMIT: usize = 24;

/// Action selection (§3.2) for the robot at `robot`, facing `heading` (unit vector), bound
/// for `target`, currently avoiding `active`; with `among`, only those obstacles (increasing
/// indices) can be annoying or urgent ([`super::SelectionWatch`]), with the same answer.
///
/// # Behavior
/// - Paper (both extensions below off): the annoying obstacle (by `rule`) whose projection
///   on (l) is nearest the robot, re-chosen every step; `None` when none is annoying.
/// - `keep_active`: the active obstacle is kept while it is annoying (with `urgency`, also
///   while it is urgent), unless another obstacle is urgent and `hysteresis` deeper.
/// - `urgency`: otherwise the deepest urgent obstacle (the robot inside its circle and
///   moving towards it) comes before the rule's choice.
#[allow(clippy::too_many_arguments)] // reason: the selection's inputs, each a paper symbol
pub fn select(
    set: &ObstacleSet,
    x: &Extensions,
    rule: SelectionRule,
    robot: Vec2,
    heading: Vec2,
    target: Vec2,
    active: Option<usize>,
    among: Option<&[u32]>,
) -> Option<Annoyance> {
    let urgency = x.urgency.enabled.then_some(&x.urgency);
    let urgent = urgency.and_then(|_| match among {
        None => deepest_urgent(set, robot, heading),
        Some(candidates) => deepest_urgent_among(set, robot, heading, candidates.iter().map(|&i| i as usize)),
    });
    if x.keep_active.enabled
        && let Some(a) = active
    {
        let centre = set.obstacles()[a].centre();
        let rc = set.convergence_radius(a);
        let active_urgent = urgency.is_some() && urgent_depth(robot, heading, centre, rc).is_some();
        if set.is_annoying(rule, robot, target, a) || active_urgent {
            let depth = depth(robot, centre, rc).min(0.0);
            let hysteresis = urgency.map_or(0.0, |u| u.hysteresis);
            return Some(match urgent {
                Some((u, d)) if u != a && d < depth - hysteresis => annoyance_of(set, u, robot),
                _ => annoyance_of(set, a, robot),
            });
        }
    }
    urgent.map(|(u, _)| annoyance_of(set, u, robot)).or_else(|| match among {
        None => set.select_by_rule(rule, robot, target),
        Some(candidates) => set.nearest_annoying_among(rule, robot, target, candidates.iter().map(|&i| i as usize)),
    })
}

fn annoyance_of(set: &ObstacleSet, index: usize, robot: Vec2) -> Annoyance {
    Annoyance { index, along: 0.0, distance: (set.obstacles()[index].centre() - robot).norm() }
}

/// The obstacle whose convergence circle the robot is deepest inside while moving towards
/// its centre, with that depth (ties: the lower index); by a scan for up to
/// [`URGENCY_SCAN_LIMIT`] obstacles, through the grid for more. Both give the same obstacle.
pub fn deepest_urgent(set: &ObstacleSet, robot: Vec2, heading: Vec2) -> Option<(usize, Real)> {
    if set.len() > URGENCY_SCAN_LIMIT {
        deepest_urgent_by_grid(set, robot, heading)
    } else {
        deepest_urgent_by_scan(set, robot, heading)
    }
}

/// [`deepest_urgent`] through the grid.
pub(crate) fn deepest_urgent_by_grid(set: &ObstacleSet, robot: Vec2, heading: Vec2) -> Option<(usize, Real)> {
    let mut best: Option<(usize, Real)> = None;
    set.for_each_near(robot, |i| consider_urgent(set, robot, heading, i, &mut best));
    best
}

/// [`deepest_urgent`] by testing every obstacle, in index order; those behind the robot or
/// clearly outside their circle cost no square root.
pub(crate) fn deepest_urgent_by_scan(set: &ObstacleSet, robot: Vec2, heading: Vec2) -> Option<(usize, Real)> {
    let inside_ahead = |&i: &usize| {
        let rel = set.obstacles()[i].centre() - robot;
        let rc = set.convergence_radius(i);
        // A relative slack far above rounding: a skipped obstacle is outside its circle.
        rel.dot(&heading) > 0.0 && rel.norm_squared() < rc * rc * (1.0 + 1e-9)
    };
    deepest_urgent_among(set, robot, heading, (0..set.len()).filter(inside_ahead))
}

fn deepest_urgent_among(
    set: &ObstacleSet,
    robot: Vec2,
    heading: Vec2,
    candidates: impl Iterator<Item = usize>,
) -> Option<(usize, Real)> {
    let mut best = None;
    candidates.for_each(|i| consider_urgent(set, robot, heading, i, &mut best));
    best
}

#[inline]
fn consider_urgent(set: &ObstacleSet, robot: Vec2, heading: Vec2, i: usize, best: &mut Option<(usize, Real)>) {
    if set.senses(robot, i)
        && let Some(depth) = urgent_depth(robot, heading, set.obstacles()[i].centre(), set.convergence_radius(i))
        && best.is_none_or(|(b, d)| depth < d || (depth == d && i < b))
    {
        *best = Some((i, depth));
    }
}
