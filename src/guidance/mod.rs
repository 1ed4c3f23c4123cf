//! Global guidance (`guidance: roadmap`): a shortest path over the known obstacles, followed by
//! handing the paper's controller a carrot that moves along it.
//!
//! NOTE: why. The hybrid controller is purely reactive: where overlapping convergence circles
//! form a wall or a notch it orbits or stops (dense clutter and BARN end `stuck` in a few per
//! cent of maps). Navigation stacks pair a local controller with a global planner; this is that
//! pairing, off by default so that the paper's reactive behaviour stays the subject of the
//! default runs. Measured effect: the guidance table in docs/escape-and-guidance.md.
//!
//! # How the paper's controller is fed
//! The controller is unchanged and sees only a moving target, the carrot: the point
//! `look_ahead` metres further along the path than the robot's projection on it (the target
//! itself near the end). So the fuzzy attraction steers to the carrot, action selection tests
//! the line (l) from the robot to the carrot, and eq. (9) picks the limit-cycle direction in
//! the frame whose X axis points at the carrot. The rule this gives: where the path is locally
//! straight past an obstacle, the carrot lies on the side of the obstacle's centre that the
//! path passes, so eq. (9) turns the robot round the obstacle on the path's side. The safety
//! filter and the certificate are unchanged. One more rule (`turn_behind`): a carrot behind the
//! robot is moved out along its ray to the fuzzy L set's centre, so that a robot starting with
//! its back to the path turns round as it would for a distant target, instead of looping at
//! the carrot's short range (without it the sparse median path is 3.7 % longer than the
//! reactive one, with it 1.9 %: docs/escape-and-guidance.md).
//!
//! # Planning and replanning
//! Once per map, [`TangentGraph`] plans the exact shortest path of the robot's centre outside
//! every convergence circle grown by `margin` (clearance ≥ δ + margin), or proves there is
//! none: the run then ends at once as `unreachable`. A plan does at most `budget` work (disc
//! pairs examined plus grid cells walked); past it, it is undecided and the run goes on without guidance. An endpoint inside a grown disc shrinks
//! that disc to pass just inside it, never below contact. The guide replans from the robot
//! when it strays more than `replan_distance` from the path or makes no progress along it for
//! `replan_after` seconds, at most `max_replans` times; the path that cannot be replanned is
//! kept.

mod disc_grid;
mod path;
mod tangent_graph;

pub use disc_grid::Disc;
pub use path::Polyline;
pub use tangent_graph::{DEFAULT_BUDGET, NoPlan, Piece, PlannedPath, TangentGraph};

use crate::interface::{IndexSetup, ObstacleSet};
use crate::math::{ParamError, Pose, Real, Vec2, check_count, check_range, wrap_angle};
use crate::scenario::Map;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;
use std::time::{Duration, Instant};

/// Whether a global path guides the controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum GuidanceMode {
    /// Purely reactive: the controller heads for the target (the paper).
    #[default]
    None,
    /// A tangent-graph path over the known obstacles, followed through a carrot.
    Roadmap,
}

impl GuidanceMode {
    /// `"none"` or `"roadmap"`.
    pub fn label(self) -> &'static str {
        match self {
            GuidanceMode::None => "none",
            GuidanceMode::Roadmap => "roadmap",
        }
    }
}

/// The config's `guidance` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GuidanceParams {
    /// `none` (default) or `roadmap`.
    pub mode: GuidanceMode,
    /// How far along the path ahead of the robot the carrot sits at most \[m\] (default 0.4,
    /// accepted `min_look_ahead` to 1e6): halved while a grown disc hides it from the robot.
    pub look_ahead: Real,
    /// The carrot's least look-ahead, kept even when hidden \[m\] (default 0.1, accepted 1e-6
    /// to 1e6).
    pub min_look_ahead: Real,
    /// Clearance the plan keeps beyond δ \[m\] (default 0, accepted 0 to 10).
    pub margin: Real,
    /// Replan when the robot is farther than this from the path \[m\] (default 0.05, accepted
    /// 1e-6 to 1e6).
    pub replan_distance: Real,
    /// Replan after this long without progress along the path \[s\] (default 5, accepted 1e-5
    /// to 1e5).
    pub replan_after: Real,
    /// Most replans in one episode (default 20, accepted 0 to 1e6).
    pub max_replans: u32,
    /// A carrot behind the robot (bearing beyond ±90°) is moved out along its ray to the
    /// centre of the fuzzy L distance set, so that the attraction turns round towards it as it
    /// does for a distant target instead of looping at the carrot's short range.
    pub turn_behind: bool,
    /// Most work one plan does: disc pairs examined (a ring costs one per disc of the map) plus
    /// grid cells walked by segment tests. Past it the plan is undecided and the run goes on
    /// reactive. Default 5·10⁷, accepted 1 to 10¹².
    pub budget: u64,
}

impl Default for GuidanceParams {
    fn default() -> Self {
        Self {
            mode: GuidanceMode::None,
            look_ahead: 0.4,
            min_look_ahead: 0.1,
            margin: 0.0,
            replan_distance: 0.05,
            replan_after: 5.0,
            max_replans: 20,
            turn_behind: true,
            budget: DEFAULT_BUDGET,
        }
    }
}

impl GuidanceParams {
    /// Look-aheads and the replan distance in [1e-6, 1e6] m (the maps' extent), the margin
    /// in [0, 10] m (δ's range), the replan time in [1e-5, 1e5] s, at most 10⁶ replans, a
    /// budget of 1 to 10¹².
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("guidance.min_look_ahead", self.min_look_ahead, 1e-6, 1e6)?;
        check_range("guidance.look_ahead", self.look_ahead, self.min_look_ahead, 1e6)?;
        check_range("guidance.margin", self.margin, 0.0, 10.0)?;
        check_range("guidance.replan_distance", self.replan_distance, 1e-6, 1e6)?;
        check_range("guidance.replan_after", self.replan_after, 1e-5, 1e5)?;
        // NOTE: a plan's work is bounded by the budget: 10¹² is hours of planning, where the
        // default 5·10⁷ is well under a second on the densest shipped maps.
        check_count("guidance.max_replans", self.max_replans.into(), 0, 1_000_000)?;
        check_count("guidance.budget", self.budget, 1, 1_000_000_000_000)
    }
}

/// What a guide reads of the configuration: its own section and three values of other
/// blocks; `&Config` converts into it.
#[derive(Debug, Clone, Copy)]
pub struct GuideSetup<'a> {
    /// The `guidance` section.
    pub params: &'a GuidanceParams,
    /// Robot body radius Rr \[m\].
    pub body_radius: Real,
    /// The episode's goal tolerance \[m\]: the target needs only to be reached within it.
    pub goal_tolerance: Real,
    /// Where a carrot behind the robot is put \[m\]: the fuzzy L set's centre.
    pub turn_reach: Real,
}

/// Progress along the path this much counts as progress \[m\].
const PROGRESS: Real = 0.005;

/// The path a run follows and the robot's place on it.
#[derive(Debug, Clone)]
pub struct Guide {
    params: GuidanceParams,
    /// Where a carrot behind the robot is put: the fuzzy L set's centre \[m\].
    turn_reach: Real,
    /// The contact radii (Rr + Ro) a disc may shrink to.
    contact: Vec<Real>,
    graph: TangentGraph,
    target: Vec2,
    plan: PlannedPath,
    line: Polyline,
    along: Real,
    best_along: Real,
    stalled_for: Real,
    /// The last replan found no path: wait for `replan_after`, not the next step off it.
    failed_here: bool,
    replans: u32,
    planning: Duration,
}

impl Guide {
    /// Plans `map` from its start to its target among `obstacles` (whose convergence radii it
    /// grows by `margin`); the error says whether no path exists or the budget ran out, and
    /// how long it took.
    pub fn new<'a>(
        map: &Map,
        obstacles: &ObstacleSet,
        setup: impl Into<GuideSetup<'a>>,
    ) -> Result<Self, (NoPlan, Duration)> {
        let started = Instant::now();
        let setup = setup.into();
        let params = setup.params.clone();
        let rr = setup.body_radius;
        let discs: Vec<Disc> = obstacles
            .obstacles()
            .iter()
            .enumerate()
            .map(|(i, o)| Disc { centre: o.centre(), radius: obstacles.convergence_radius(i) + params.margin })
            .collect();
        let contact: Vec<Real> = obstacles.obstacles().iter().map(|o| o.radius + rr).collect();
        let target = map.target.to_vec();
        let start = map.start.position();
        // The target needs only to be reached within the goal tolerance.
        let near_goal: Vec<Real> =
            obstacles.obstacles().iter().zip(&contact).map(|(o, c)| (c - setup.goal_tolerance).max(o.radius)).collect();
        let discs = fitted(&discs, &near_goal, target).unwrap_or(discs);
        let graph = TangentGraph::new(discs);
        let plan = match plan_from(&graph, &contact, start, target, params.budget) {
            Ok(plan) => plan,
            Err(why) => return Err((why, started.elapsed())),
        };
        let line = Polyline::new(&plan, start);
        Ok(Self {
            params,
            turn_reach: setup.turn_reach,
            contact,
            graph,
            target,
            plan,
            line,
            along: 0.0,
            best_along: 0.0,
            stalled_for: 0.0,
            failed_here: false,
            replans: 0,
            planning: started.elapsed(),
        })
    }

    /// The path being followed.
    pub fn plan(&self) -> &PlannedPath {
        &self.plan
    }

    /// Wall-clock time spent planning so far (not deterministic).
    pub fn planning_time(&self) -> Duration {
        self.planning
    }

    /// Replans so far.
    pub fn replans(&self) -> u32 {
        self.replans
    }

    /// The path length left after the robot's projection \[m\].
    pub fn remaining(&self) -> Real {
        self.line.length() - self.along
    }

    /// The carrot for a robot at `pose`, `dt` after the last call: advances the projection,
    /// replans when due. Allocates only when it replans.
    pub fn aim(&mut self, pose: Pose, dt: Real) -> Vec2 {
        let position = pose.position();
        let carrot = self.carrot_for(position, dt);
        // A carrot behind the robot moves out along its ray to the L set's centre.
        let to = carrot - position;
        let bearing = wrap_angle(to.y.atan2(to.x) - pose.heading);
        if self.params.turn_behind && bearing.abs() > FRAC_PI_2 && to.norm() > 0.0 && to.norm() < self.turn_reach {
            position + to.normalize() * self.turn_reach
        } else {
            carrot
        }
    }

    /// The carrot on the path: advances the projection, replans when due.
    fn carrot_for(&mut self, position: Vec2, dt: Real) -> Vec2 {
        let window = self.along + 2.0 * self.params.min_look_ahead + self.params.replan_distance;
        let (along, off) = self.line.project(position, self.along, window);
        self.along = along;
        if along > self.best_along + PROGRESS {
            self.best_along = along;
            self.stalled_for = 0.0;
        } else {
            self.stalled_for += dt;
        }
        let due =
            (off > self.params.replan_distance && !self.failed_here) || self.stalled_for > self.params.replan_after;
        if due && self.replans < self.params.max_replans {
            self.replan(position);
        }
        // The target itself once the robot sees it (the shortest path from here is then the
        // straight line); else the farthest of look_ahead, ½, ¼ … of it, down to
        // min_look_ahead, that the robot sees past every grown disc not holding it: no corner
        // of the path cut.
        if self.graph.segment_free_from(position, self.target) {
            return self.target;
        }
        let mut reach = self.params.look_ahead;
        loop {
            let carrot = self.carrot(self.along + reach);
            if reach <= self.params.min_look_ahead || self.graph.segment_free_from(position, carrot) {
                return carrot;
            }
            reach = (reach * 0.5).max(self.params.min_look_ahead);
        }
    }

    fn carrot(&self, along: Real) -> Vec2 {
        if along >= self.line.length() { self.target } else { self.line.point_at(along) }
    }

    fn replan(&mut self, position: Vec2) {
        let started = Instant::now();
        self.replans += 1;
        self.stalled_for = 0.0;
        if let Ok(plan) = plan_from(&self.graph, &self.contact, position, self.target, self.params.budget) {
            self.line = Polyline::new(&plan, position);
            self.plan = plan;
            self.along = 0.0;
            self.best_along = 0.0;
            self.failed_here = false;
        } else {
            // No path from here: retry when `replan_after` has passed, not on every step
            // the robot stays off the path.
            self.failed_here = true;
        }
        self.planning += started.elapsed();
    }
}

/// The shortest path of `map` under `config` (the one guidance follows first) and its
/// polyline, or why there is none.
pub fn shortest_path<'a, C>(map: &Map, config: &'a C) -> Result<(PlannedPath, Polyline), NoPlan>
where
    C: IndexSetup,
    &'a C: Into<GuideSetup<'a>>,
{
    let guide = Guide::new(map, &ObstacleSet::for_map(map, config), config).map_err(|(u, _)| u)?;
    Ok((guide.plan, guide.line))
}

/// The polyline a guided run of `map` follows first, for pictures: `None` without guidance
/// or without a plan.
pub fn planned_line<'a, C>(map: &Map, config: &'a C) -> Option<Polyline>
where
    C: IndexSetup,
    &'a C: Into<GuideSetup<'a>>,
{
    let guided = config.into().params.mode == GuidanceMode::Roadmap;
    guided.then(|| shortest_path(map, config).ok()).flatten().map(|(_, l)| l)
}

/// The shortest path from `from` to `to` on `graph`, with the discs that hold `from` first
/// shrunk to let it out (a replan from a robot inside a convergence circle).
fn plan_from(graph: &TangentGraph, contact: &[Real], from: Vec2, to: Vec2, budget: u64) -> Result<PlannedPath, NoPlan> {
    match fitted(graph.discs(), contact, from) {
        Some(discs) => TangentGraph::new(discs).plan_within(from, to, budget),
        None => graph.plan_within(from, to, budget),
    }
}

/// `discs` with each one that holds `point` shrunk to pass just inside it (never below its
/// `contact` radius); `None` when no disc holds it.
fn fitted(discs: &[Disc], contact: &[Real], point: Vec2) -> Option<Vec<Disc>> {
    let holds = |d: &Disc| (point - d.centre).norm() < d.radius;
    if !discs.iter().any(holds) {
        return None;
    }
    let shrink = |(d, &floor): (&Disc, &Real)| {
        let gap = (point - d.centre).norm();
        let radius = if gap < d.radius { (gap * (1.0 - 1e-9)).max(floor) } else { d.radius };
        Disc { centre: d.centre, radius }
    };
    Some(discs.iter().zip(contact).map(shrink).collect())
}
