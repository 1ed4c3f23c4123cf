//! The shipped hybrid controller (Figure 2): the paper's blocks composed with our extensions,
//! each behind its switch. One allocation-free call a step. The fuzzy controller alone, the
//! ablation's blind baseline, is [`FuzzyOnly`].

mod fuzzy_only;
mod params;
mod pid_tracker;
mod selection;
mod watch;

pub use fuzzy_only::FuzzyOnly;
pub use params::HybridParams;
pub use pid_tracker::{PidParams, PidState, Tracker, TrackingParams, pid_law};
pub use selection::{URGENCY_SCAN_LIMIT, deepest_urgent, select};
pub(crate) use selection::{deepest_urgent_by_grid, deepest_urgent_by_scan};
pub use watch::{FilterWatch, SelectionWatch, WATCH_CAPACITY, WATCH_MAP_LIMIT, WATCH_REACH};

use crate::extensions::{ClusterLatch, Extensions, FollowStep, Following, GateState, LagModel, Progress, SafetyFilter};
use crate::interface::{ControlOutput, Controller, Diagnostics, ObstacleSet};
use crate::math::{Pose, Real, Vec2};
use crate::paper::action_selection::SelectionRule;
use crate::paper::attraction::{AttractionController, TargetInputs};
use crate::paper::fuzzy::FuzzyParams;
use crate::paper::hybrid::Mode;
use crate::paper::limit_cycle::{Direction, LimitCycle, LimitCycleParams, choose_direction};
use crate::paper::robot::WheelSpeeds;
use crate::paper::sliding_mode::{SlidingModeParams, TrackingError, sliding_mode_step};

impl Controller for HybridController {
    fn step(&mut self, pose: Pose, target: Vec2, obstacles: &ObstacleSet, dt: Real) -> ControlOutput {
        HybridController::step(self, pose, target, obstacles, dt)
    }

    fn step_facing(
        &mut self,
        pose: Pose,
        heading_trig: (Real, Real),
        target: Vec2,
        obstacles: &ObstacleSet,
        dt: Real,
    ) -> ControlOutput {
        self.step_with_heading_trig(pose, heading_trig, target, obstacles, dt)
    }

    fn reset(&mut self) {
        HybridController::reset(self);
    }

    fn prepare(&mut self, obstacles: &ObstacleSet) {
        self.ensure_safety_filter(obstacles);
    }

    fn boundary_walked(&self) -> Real {
        self.walked + self.following.map_or(0.0, |f| f.walked())
    }
}

/// The avoidance of one obstacle: its limit cycle with the latched direction and the virtual
/// target moving on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Avoidance {
    /// Obstacle index.
    pub obstacle: usize,
    /// The limit cycle being tracked.
    pub cycle: LimitCycle,
    /// Virtual target pr (§4.2.2).
    pub virtual_target: Vec2,
    /// The PID baseline's integrals (unused by the sliding-mode law).
    pub pid: PidState,
    /// The alignment gate's memory.
    pub gate: GateState,
}

/// The hybrid controller with its small state (active avoidance, latch, progress).
///
/// # Example
/// The controller in a robot loop of one's own: a unicycle driven by its wheel commands
/// round an obstacle to the target.
/// ```
/// use hybridnav::prelude::*;
/// let config = Config::default();
/// let obstacles = [Obstacle { x: 0.30, y: 0.005, radius: 0.02 }];
/// let set = ObstacleSet::new(&obstacles, &config);
/// let mut controller = HybridController::new(&config);
/// let (target, dt, wheel_base) = (Vec2::new(0.6, 0.0), 0.01, config.robot.wheel_base);
/// let mut pose = Pose::new(0.0, 0.0, 0.0);
/// let mut closest = Real::INFINITY;
/// for _ in 0..3000 {
///     let out = controller.step(pose, target, &set, dt);
///     let (v, w) = out.wheels.to_unicycle(wheel_base);
///     pose = Pose::new(pose.x + v * pose.heading.cos() * dt, pose.y + v * pose.heading.sin() * dt, pose.heading + w * dt);
///     closest = closest.min((pose.position() - obstacles[0].centre()).norm() - 0.02 - config.robot.body_radius);
///     if (pose.position() - target).norm() < 0.01 { break; }
/// }
/// assert!((pose.position() - target).norm() < 0.01, "reached");
/// assert!(closest > 0.0, "never touched the obstacle");
/// ```
#[derive(Debug, Clone)]
pub struct HybridController {
    attraction: AttractionController,
    fuzzy: FuzzyParams,
    rule: SelectionRule,
    gains: SlidingModeParams,
    limit_cycle: LimitCycleParams,
    tracking: TrackingParams,
    extensions: Extensions,
    wheel_base: Real,
    wheel_speed_max: Real,
    body_radius: Real,
    /// τ the safety filter accounts for \[s\].
    filter_lag: Real,
    /// The CBF speed limit over the obstacle set of this id, when `safety_filter` is on:
    /// built once a set, by [`Controller::prepare`] or the first step on it.
    safety: Option<(u64, SafetyFilter)>,
    avoidance: Option<Avoidance>,
    latch: ClusterLatch,
    progress: Progress,
    actuators: Option<LagModel>,
    /// Boundary escape: the spell under way, the stall count that starts one, the boundary
    /// walked in spells that ended, and the last leave distance.
    following: Option<Following>,
    escape_progress: Progress,
    walked: Real,
    left_at: Real,
    /// The obstacles selection tests while no other can be annoying ([`SelectionWatch`]),
    /// and where the safety filter changes nothing ([`FilterWatch`]), when `watching`.
    watch: Option<SelectionWatch>,
    filter_watch: Option<FilterWatch>,
    watching: bool,
}

impl HybridController {
    /// The controller of a validated configuration: `HybridController::new(&config)`, or a
    /// [`HybridParams`] assembled by hand.
    pub fn new<'a>(params: impl Into<HybridParams<'a>>) -> Self {
        let p = params.into();
        let f = &p.extensions.safety_filter;
        let lag = f.lag(p.actuator_lag);
        Self {
            attraction: AttractionController::new(p.fuzzy, p.robot),
            fuzzy: p.fuzzy.clone(),
            rule: p.selection.rule,
            gains: p.sliding_mode.clone(),
            limit_cycle: p.limit_cycle.clone(),
            tracking: p.tracking.clone(),
            extensions: p.extensions.clone(),
            wheel_base: p.robot.wheel_base,
            wheel_speed_max: p.robot.wheel_speed_max,
            body_radius: p.robot.body_radius,
            filter_lag: lag,
            safety: None,
            avoidance: None,
            latch: ClusterLatch::default(),
            progress: Progress::default(),
            actuators: (f.enabled && lag > 0.0).then(|| LagModel::new(lag)),
            following: None,
            escape_progress: Progress::default(),
            walked: 0.0,
            left_at: Real::INFINITY,
            watch: None,
            filter_watch: None,
            watching: true,
        }
    }

    /// The controller whose action selection tests every obstacle, and whose safety filter
    /// runs, every step, without the [`SelectionWatch`] and [`FilterWatch`]: the reference the
    /// watches are tested against ([`crate::reference`]).
    pub(crate) fn without_watches(mut self) -> Self {
        self.watching = false;
        self
    }

    /// The CBF filter over `obstacles` built, unless it is already (or the filter is off).
    #[inline]
    fn ensure_safety_filter(&mut self, obstacles: &ObstacleSet) {
        if self.safety.as_ref().is_none_or(|(id, _)| *id != obstacles.id()) {
            self.build_safety_filter(obstacles);
        }
    }

    /// Builds the CBF filter over `obstacles` (when `safety_filter` is on): once a set, at
    /// [`Controller::prepare`] or the first step on it.
    #[cold]
    #[inline(never)]
    fn build_safety_filter(&mut self, obstacles: &ObstacleSet) {
        let f = &self.extensions.safety_filter;
        if f.enabled {
            let limits = (f.floor, f.rate, self.filter_lag);
            let (rr, wheel_base, top_speed) = (self.body_radius, self.wheel_base, self.wheel_speed_max);
            let filter = SafetyFilter::new(obstacles.obstacles(), rr, limits, wheel_base, top_speed);
            self.safety = Some((obstacles.id(), filter));
            self.filter_watch = None;
        }
    }

    /// The attraction controller.
    pub fn attraction(&self) -> &AttractionController {
        &self.attraction
    }

    /// The active avoidance, if any.
    pub fn avoidance(&self) -> Option<&Avoidance> {
        self.avoidance.as_ref()
    }

    /// The boundary escape's spell under way, if any.
    pub fn following(&self) -> Option<&Following> {
        self.following.as_ref()
    }

    /// The selection watch in use, if any.
    pub fn selection_watch(&self) -> Option<&SelectionWatch> {
        self.watch.as_ref()
    }

    /// The cluster and direction latched by direction inheritance, if any.
    pub fn latched(&self) -> Option<(u32, Direction)> {
        self.latch.get()
    }

    /// Forgets the active avoidance (a new episode).
    pub fn reset(&mut self) {
        self.avoidance = None;
        self.latch.clear();
        self.progress = Progress::default();
        self.following = None;
        self.escape_progress = Progress::default();
        self.walked = 0.0;
        self.left_at = Real::INFINITY;
        self.watch = None;
        self.filter_watch = None;
        if let Some(model) = self.actuators.as_mut() {
            model.reset();
        }
    }

    /// The limit cycle around `obstacles[index]` with the direction of eq. (8)–(9).
    pub fn limit_cycle_for(&self, obstacles: &ObstacleSet, index: usize, robot: Vec2, target: Vec2) -> LimitCycle {
        let centre = obstacles.obstacles()[index].centre();
        let radius = obstacles.convergence_radius(index);
        LimitCycle::new(centre, radius, choose_direction(robot, centre, target), &self.limit_cycle)
    }

    /// Starts tracking `cycle` with the virtual target at `virtual_target`.
    pub fn start_avoidance(&mut self, obstacle: usize, cycle: LimitCycle, virtual_target: Vec2) {
        self.avoidance =
            Some(Avoidance { obstacle, cycle, virtual_target, pid: PidState::default(), gate: GateState::default() });
    }

    /// One control step: robot at `pose`, heading for `target` among `obstacles`; `dt` is
    /// the time until the next step (the virtual target advances by it). `obstacles` is the
    /// same set every step of an episode (the avoidance and the watches keep indices and
    /// clearances of it): [`HybridController::reset`] before another map. Allocates nothing,
    /// but at the first step on a set it was not [`Controller::prepare`]d for, where it builds
    /// the safety filter's index of the set.
    ///
    /// # Panics
    /// When `obstacles` changes within an episode to a set without the obstacle being avoided
    /// (an index past its end): reset first.
    pub fn step(&mut self, pose: Pose, target: Vec2, obstacles: &ObstacleSet, dt: Real) -> ControlOutput {
        self.step_with_heading_trig(pose, pose.heading.sin_cos(), target, obstacles, dt)
    }

    /// [`HybridController::step`] with the heading's (sin, cos) given (a plant's own, or
    /// `pose.heading.sin_cos()`).
    pub fn step_with_heading_trig(
        &mut self,
        pose: Pose,
        (sin, cos): (Real, Real),
        target: Vec2,
        obstacles: &ObstacleSet,
        dt: Real,
    ) -> ControlOutput {
        let heading = Vec2::new(cos, sin);
        self.update_selection(pose.position(), heading, target, obstacles, dt);
        let mut output = self.behave(pose, Some((sin, cos)), target, dt);
        if self.extensions.safety_filter.enabled {
            self.ensure_safety_filter(obstacles);
            if let Some((_, filter)) = self.safety.as_ref() {
                let actual = self.actuators.map_or((0.0, 0.0), |m| m.actual());
                output.wheels = if self.watching {
                    let at = (pose.position(), heading);
                    FilterWatch::apply(&mut self.filter_watch, filter, at, output.wheels, actual)
                } else {
                    filter.apply(pose.position(), heading, output.wheels, actual)
                };
            }
        }
        if let Some(model) = self.actuators.as_mut() {
            model.advance(output.wheels.to_unicycle(self.wheel_base), dt);
        }
        output
    }

    /// The active behaviour's command (attraction, or limit cycle + sliding mode), without
    /// action selection or the safety filter: what one avoidance step costs.
    pub fn behaviour_step(&mut self, pose: Pose, target: Vec2, dt: Real) -> ControlOutput {
        self.behave(pose, None, target, dt)
    }

    /// [`HybridController::behaviour_step`] with the heading's (sin, cos) when the caller has
    /// them (computed here otherwise).
    #[inline]
    fn behave(&mut self, pose: Pose, heading_trig: Option<(Real, Real)>, target: Vec2, dt: Real) -> ControlOutput {
        let x = &self.extensions;
        match self.avoidance.as_mut() {
            None => {
                let trig = heading_trig.unwrap_or_else(|| pose.heading.sin_cos());
                let inputs =
                    x.far_field_turning.apply(TargetInputs::facing(pose.position(), trig, target), &self.fuzzy);
                ControlOutput::new(self.attraction.command_for(inputs))
            }
            Some(active) => {
                let reference = active.cycle.reference(active.virtual_target);
                let field_here = reference.velocity;
                let trig = heading_trig.unwrap_or_else(|| pose.heading.sin_cos());
                let (error, alpha_trig) = TrackingError::tracking(pose, trig, active.virtual_target, &reference);
                let (gate, reference) = x.alignment_gate.apply(&mut active.gate, alpha_trig.1, reference, dt);
                let kappa = x.dimensionless_surface.kappa(&active.cycle);
                let (v, w, surfaces) = match self.tracking.tracker {
                    Tracker::Smc => sliding_mode_step(error, alpha_trig, &reference, &self.gains, kappa),
                    Tracker::Pid => {
                        let (v, w) = pid_law(error, &reference, &self.tracking.pid, &mut active.pid, dt);
                        (v, w, crate::paper::sliding_mode::surfaces(error, &reference, kappa))
                    }
                };
                let pace = if self.following.is_some() {
                    Following::pace(&x.boundary_escape, &active.cycle, pose.position(), active.virtual_target)
                } else {
                    1.0
                };
                active.virtual_target = active.cycle.advance_from(active.virtual_target, field_here, dt * gate * pace);
                ControlOutput {
                    wheels: WheelSpeeds::from_unicycle(v, w, self.wheel_base).saturate(self.wheel_speed_max),
                    diagnostics: Diagnostics {
                        mode: Mode::Avoidance,
                        obstacle: Some(active.obstacle),
                        direction: Some(active.cycle.direction),
                        tracking: Some(error),
                        surfaces: Some(surfaces),
                    },
                }
            }
        }
    }

    /// Action selection (§3.2): keep, switch or end the avoidance. A new avoidance takes the
    /// direction of eq. (8)–(9), or the cluster's latched one (direction inheritance); no
    /// progress for a while starts following the cluster's boundary (boundary escape, which
    /// then decides until it leaves), or with the escape off reverses the direction (reversal).
    fn update_selection(&mut self, robot: Vec2, heading: Vec2, target: Vec2, obstacles: &ObstacleSet, dt: Real) {
        if self.follow_boundary(robot, target, obstacles) {
            return;
        }
        let active = self.avoidance.map(|a| a.obstacle);
        if self.watching && !self.watch.is_some_and(|w| w.holds(obstacles, robot, target)) {
            self.watch = SelectionWatch::start(obstacles, self.rule, robot, target);
        }
        let among = self.watch.as_ref().map(SelectionWatch::watched);
        let chosen = select(obstacles, &self.extensions, self.rule, robot, heading, target, active, among);
        let escape = &self.extensions.boundary_escape;
        if let Some(chosen) = chosen
            && escape.enabled
            && let Some(current) = self.avoidance
            && self.escape_progress.stalled_for(escape.after, escape.min_progress, robot, target, dt)
        {
            let hit_distance = (target - robot).norm().min(self.left_at);
            let direction = if obstacles.cluster(chosen.index) == obstacles.cluster(current.obstacle) {
                current.cycle.direction
            } else {
                self.limit_cycle_for(obstacles, chosen.index, robot, target).direction
            };
            let following = Following::start(obstacles, chosen.index, direction, robot, hit_distance);
            self.following = Some(following);
            self.track_disc(obstacles, following.disc(), robot);
            return;
        }
        match chosen {
            None => {
                self.avoidance = None;
                self.latch.clear();
                self.progress.reset(robot, target);
                self.escape_progress.reset(robot, target);
            }
            Some(chosen) if active == Some(chosen.index) => {
                if self.progress.stalled(&self.extensions.reversal, robot, target, dt)
                    && let Some(current) = self.avoidance
                {
                    let mut cycle = current.cycle;
                    cycle.direction = cycle.direction.reversed();
                    self.latch.remember(obstacles.cluster(chosen.index), cycle.direction);
                    self.start_avoidance(chosen.index, cycle, robot);
                }
            }
            Some(chosen) => {
                let mut cycle = self.limit_cycle_for(obstacles, chosen.index, robot, target);
                let cluster = obstacles.cluster(chosen.index);
                cycle.direction = self.latch.direction(&self.extensions.inherit_direction, cluster, cycle.direction);
                self.latch.remember(cluster, cycle.direction);
                self.start_avoidance(chosen.index, cycle, robot);
            }
        }
    }

    /// Boundary escape's step while a spell is under way: track the disc it names (a new
    /// limit cycle at a hand-over), or end the spell. Returns whether it still follows.
    fn follow_boundary(&mut self, robot: Vec2, target: Vec2, obstacles: &ObstacleSet) -> bool {
        let Some(following) = self.following.as_mut() else { return false };
        let reference = self.avoidance.map_or(robot, |a| a.virtual_target);
        let escape = &self.extensions.boundary_escape;
        match following.step(escape, obstacles, self.rule, (robot, reference), target) {
            FollowStep::Track(disc) => {
                self.track_disc(obstacles, disc, reference);
                true
            }
            FollowStep::Leave => {
                self.walked += following.walked();
                self.left_at = (target - robot).norm();
                self.following = None;
                self.escape_progress.reset(robot, target);
                self.progress.reset(robot, target);
                false
            }
        }
    }

    /// The following spell tracks `disc`'s circle with the virtual target at `reference`: a
    /// new limit cycle at a hand-over, where the virtual target carries on (a corner of one
    /// path, not a new start).
    fn track_disc(&mut self, obstacles: &ObstacleSet, disc: usize, reference: Vec2) {
        let Some(following) = self.following else { return };
        match self.avoidance.as_mut() {
            Some(active) if active.obstacle == disc => active.virtual_target = reference,
            _ => {
                let centre = obstacles.obstacles()[disc].centre();
                let radius = obstacles.convergence_radius(disc);
                let cycle = LimitCycle::new(centre, radius, following.direction(), &self.limit_cycle);
                self.latch.remember(following.cluster(), following.direction());
                self.start_avoidance(disc, cycle, reference);
            }
        }
    }
}
