//! Watches: action selection tests only the obstacles near (l), and the safety filter is
//! not evaluated, for as long as no other obstacle can have come near, with the same answer.
//!
//! NOTE: testing every obstacle every step costs about a tenth of a batched stress step's
//! instructions, though on a sparse map at most a few obstacles are ever near (l). The
//! distance D from Cᵢ to the segment (l) is 1-Lipschitz in each end of (l): every point of
//! (l) moves by a convex mix of the ends' moves. An annoying obstacle has D ≤ Rc (`proposed`)
//! or Dro ≤ Rc + ξ (`standard`), and an urgent one Dro < Rc, where Dro ≥ D. So with slack
//! sᵢ = Dᵢ − Rcᵢ − ξ measured once, the obstacles with sᵢ ≤ [`WATCH_REACH`] are the only
//! ones that can be annoying or urgent while neither end of (l) has moved the smallest sᵢ of
//! the others. Selection tests them alone, in index order, so it picks what the full test
//! picks, ties included: results are bit for bit the same (tested against the watchless
//! reference, `crate::reference::without_watches`). Measured effect: docs/performance.md.
//!
//! The safety filter's watch is the same idea: where every clearance is large enough for the
//! speed commanded, no barrier binds ([`SafetyFilter::leaves_unchanged`]), and the filter,
//! which otherwise measures the obstacles around the robot every step (a quarter of a sparse
//! stress step's controller work), is skipped; its last measurement bounds the clearances
//! since.

use crate::extensions::SafetyFilter;
use crate::interface::ObstacleSet;
use crate::math::{Real, Vec2, distance_to_segment, l1_norm, rounding_allowance};
use crate::paper::action_selection::SelectionRule;
use crate::paper::robot::WheelSpeeds;

/// The most obstacles a watch keeps (more near (l) and selection tests them all).
pub const WATCH_CAPACITY: usize = 16;

/// Maps of up to this many obstacles are watched: a watch's start measures every obstacle,
/// which on the 300-obstacle BARN worlds still costs less than the selections it spares.
pub const WATCH_MAP_LIMIT: usize = 512;

/// Obstacles whose slack is at most this \[m\] are watched; the watch holds while (l) moves
/// less than the others' smallest slack.
pub const WATCH_REACH: Real = 0.01;

/// The obstacles near (l) where it was measured, and how far its ends may move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelectionWatch {
    robot: Vec2,
    aim: Vec2,
    radius_squared: Real,
    watched: [u32; WATCH_CAPACITY],
    len: usize,
    /// How many obstacles the watched set had (a watch belongs to one set).
    set_len: usize,
}

impl SelectionWatch {
    /// The watch for the robot at `robot` bound for `aim`; `None` when more than
    /// [`WATCH_CAPACITY`] obstacles are near (l), or the map has more than [`WATCH_MAP_LIMIT`].
    pub fn start(obstacles: &ObstacleSet, rule: SelectionRule, robot: Vec2, aim: Vec2) -> Option<Self> {
        if obstacles.len() > WATCH_MAP_LIMIT {
            return None;
        }
        let margin = match rule {
            SelectionRule::Proposed => 0.0,
            SelectionRule::Standard => obstacles.detection_margin().max(0.0),
        };
        let (mut watched, mut len, mut slack_min) = ([0; WATCH_CAPACITY], 0, Real::INFINITY);
        for (i, o) in obstacles.obstacles().iter().enumerate() {
            let slack = distance_to_segment(o.centre(), robot, aim) - obstacles.convergence_radius(i) - margin;
            if slack > WATCH_REACH {
                slack_min = slack_min.min(slack);
            } else if len < WATCH_CAPACITY {
                watched[len] = i as u32;
                len += 1;
            } else {
                return None;
            }
        }
        // Less a margin above the rounding of D here and in the rules' own formulas, at the
        // scale of the farthest obstacle (the allowance grows with the scale).
        let scale = l1_norm(robot) + l1_norm(aim) + margin + obstacles.extent();
        let radius = (slack_min - rounding_allowance(scale)).max(0.0);
        Some(Self { robot, aim, radius_squared: radius * radius, watched, len, set_len: obstacles.len() })
    }

    /// Whether the watched obstacles are still the only candidates in `obstacles` (the set
    /// the watch was started on) for the robot at `robot` bound for `aim`.
    #[inline]
    pub fn holds(&self, obstacles: &ObstacleSet, robot: Vec2, aim: Vec2) -> bool {
        obstacles.len() == self.set_len
            && (robot - self.robot).norm_squared() < self.radius_squared
            && (aim - self.aim).norm_squared() < self.radius_squared
    }

    /// The watched obstacles, in increasing index order.
    #[inline]
    pub fn watched(&self) -> &[u32] {
        &self.watched[..self.len]
    }
}

/// A lower bound of every obstacle's clearance where the safety filter last measured them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterWatch {
    at: Vec2,
    clearance: Real,
}

impl FilterWatch {
    /// `filter` applied to `wheels` for the robot at `position` (see
    /// [`SafetyFilter::apply`]), skipped while `watch` proves it would change nothing;
    /// renewed by every measuring application.
    #[inline]
    pub fn apply(
        watch: &mut Option<Self>,
        filter: &SafetyFilter,
        (position, heading): (Vec2, Vec2),
        wheels: WheelSpeeds,
        actual: (Real, Real),
    ) -> WheelSpeeds {
        if let Some(w) = watch
            && filter.leaves_unchanged(w.clearance - (position - w.at).norm(), position, wheels)
        {
            return wheels;
        }
        let (command, clearance) = filter.apply_measured(position, heading, wheels, actual);
        *watch = clearance.map(|clearance| Self { at: position, clearance });
        command
    }
}
