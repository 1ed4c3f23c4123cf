//! The hybrid controller (Figure 2): action selection switching between attraction to the
//! target and limit-cycle avoidance tracked by sliding mode. One allocation-free call a step.

use crate::action_selection::{ObstacleSet, SelectionRule};
use crate::attraction::AttractionController;
use crate::config::{Config, PidConfig, SlidingModeConfig, Tracker};
use crate::limit_cycle::{Direction, LimitCycle, choose_direction};
use crate::math::{Pose, Real, Vec2};
use crate::pid_tracker::{PidState, pid_law};
use crate::robot::WheelSpeeds;
use crate::sliding_mode::{TrackingError, sliding_mode_law};
use serde::{Deserialize, Serialize};

/// Which controller drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ControllerKind {
    /// Fuzzy attraction plus limit-cycle avoidance (the paper).
    #[default]
    Hybrid,
    /// The attraction controller alone, blind to obstacles (the ablation).
    Fuzzy,
}

impl ControllerKind {
    /// `"hybrid"` or `"fuzzy"`.
    pub fn label(self) -> &'static str {
        match self {
            ControllerKind::Hybrid => "hybrid",
            ControllerKind::Fuzzy => "fuzzy",
        }
    }
}

/// The behaviour active in one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Attraction to the target (§4.1).
    Attraction,
    /// Obstacle avoidance on a limit cycle (§4.2).
    Avoidance,
}

impl Mode {
    /// `"attraction"` or `"avoidance"`.
    pub fn label(self) -> &'static str {
        match self {
            Mode::Attraction => "attraction",
            Mode::Avoidance => "avoidance",
        }
    }
}

/// What one control step commanded and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// Saturated wheel commands.
    pub wheels: WheelSpeeds,
    /// The active behaviour.
    pub mode: Mode,
    /// The obstacle being avoided.
    pub obstacle: Option<usize>,
    /// The latched direction on its limit cycle.
    pub direction: Option<Direction>,
    /// Tracking error to the virtual target, eq. (13), during avoidance.
    pub tracking: Option<TrackingError>,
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
}

/// The hybrid controller with its small state (active avoidance).
#[derive(Debug, Clone)]
pub struct HybridController {
    attraction: AttractionController,
    kind: ControllerKind,
    rule: SelectionRule,
    gains: SlidingModeConfig,
    tracker: Tracker,
    pid_gains: PidConfig,
    cruise_speed: Real,
    omega0: Option<Real>,
    wheel_base: Real,
    wheel_speed_max: Real,
    avoidance: Option<Avoidance>,
    latched: Option<(u32, Direction)>,
    inherit_direction: bool,
    progress: Progress,
}

/// Progress towards the target during avoidance: the best distance and the time since it
/// last improved by `min_gain`.
#[derive(Debug, Clone, Copy)]
struct Progress {
    best: Real,
    since: Real,
    after: Option<Real>,
    min_gain: Real,
}

impl Progress {
    /// No distance known yet (a new episode).
    fn forget(&mut self) {
        self.best = Real::INFINITY;
        self.since = 0.0;
    }

    fn reset(&mut self, robot: Vec2, target: Vec2) {
        self.best = (target - robot).norm();
        self.since = 0.0;
    }

    /// Whether the robot has gained less than `min_gain` for `after` seconds (then restarts).
    fn stalled(&mut self, robot: Vec2, target: Vec2, dt: Real) -> bool {
        let d = (target - robot).norm();
        if d < self.best - self.min_gain {
            self.best = d;
            self.since = 0.0;
            return false;
        }
        self.since += dt;
        match self.after {
            Some(after) if self.since >= after => {
                self.best = self.best.min(d);
                self.since = 0.0;
                true
            }
            _ => false,
        }
    }
}

impl HybridController {
    /// Builds the controller from a validated configuration.
    pub fn new(config: &Config, kind: ControllerKind) -> Self {
        Self {
            attraction: AttractionController::new(config),
            kind,
            rule: config.selection.rule,
            gains: config.sliding_mode.clone(),
            tracker: config.tracking.tracker,
            pid_gains: config.tracking.pid.clone(),
            cruise_speed: config.limit_cycle.cruise_speed,
            omega0: config.limit_cycle.omega0,
            wheel_base: config.robot.wheel_base,
            wheel_speed_max: config.robot.wheel_speed_max,
            avoidance: None,
            latched: None,
            inherit_direction: config.selection.inherit_direction,
            progress: Progress {
                best: Real::INFINITY,
                since: 0.0,
                after: config.selection.reverse_after,
                min_gain: config.episode.stuck_progress,
            },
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

    /// Forgets the active avoidance (a new episode).
    pub fn reset(&mut self) {
        self.avoidance = None;
        self.latched = None;
        self.progress.forget();
    }

    /// The limit cycle around `obstacles[index]` with the direction of eq. (8)–(9).
    pub fn limit_cycle_for(&self, obstacles: &ObstacleSet, index: usize, robot: Vec2, target: Vec2) -> LimitCycle {
        let centre = obstacles.obstacles()[index].centre();
        let radius = obstacles.convergence_radius(index);
        LimitCycle {
            centre,
            radius,
            direction: choose_direction(robot, centre, target),
            omega0: self.omega0.unwrap_or(self.cruise_speed / radius),
            speed_cap: self.cruise_speed,
        }
    }

    /// Starts tracking `cycle` with the virtual target at `virtual_target`.
    pub fn start_avoidance(&mut self, obstacle: usize, cycle: LimitCycle, virtual_target: Vec2) {
        self.avoidance = Some(Avoidance { obstacle, cycle, virtual_target, pid: PidState::default() });
    }

    /// One control step: robot at `pose`, heading for `target` among `obstacles`; `dt` is
    /// the time until the next step (the virtual target advances by it).
    pub fn step(&mut self, pose: Pose, target: Vec2, obstacles: &ObstacleSet, dt: Real) -> ControlOutput {
        if self.kind == ControllerKind::Fuzzy {
            return self.behaviour_step(pose, target, dt);
        }
        let heading = Vec2::new(pose.heading.cos(), pose.heading.sin());
        self.update_selection(pose.position(), heading, target, obstacles, dt);
        let mut output = self.behaviour_step(pose, target, dt);
        if let Some(filter) = obstacles.safety_filter() {
            output.wheels = filter.apply(pose.position(), heading, output.wheels);
        }
        output
    }

    /// The active behaviour's command (attraction, or limit cycle + sliding mode).
    fn behaviour_step(&mut self, pose: Pose, target: Vec2, dt: Real) -> ControlOutput {
        match self.avoidance.as_mut() {
            None => ControlOutput {
                wheels: self.attraction.command(pose, target),
                mode: Mode::Attraction,
                obstacle: None,
                direction: None,
                tracking: None,
            },
            Some(active) => {
                let reference = active.cycle.reference(active.virtual_target);
                let error = TrackingError::new(pose, active.virtual_target, reference.heading);
                // NOTE: alignment gate (our engineering): the virtual target's speed profile is
                // scaled by g = max(cos αe, 0), so it waits while the robot faces away from it
                // (when avoidance starts behind the robot) instead of running off and leaving a
                // tracking error larger than δ. On the sliding surface αe ≈ −γ is small, g ≈ 1.
                let gate = if self.gains.heading_gate { error.alpha_e.cos().max(0.0) } else { 1.0 };
                let reference = reference.scaled(gate);
                let scale = if self.gains.dimensionless_surface { active.cycle.surface_scale() } else { 1.0 };
                let (v, w) = match self.tracker {
                    Tracker::Smc => sliding_mode_law(error, &reference, &self.gains, scale),
                    Tracker::Pid => pid_law(error, &reference, &self.pid_gains, &mut active.pid, dt),
                };
                active.virtual_target = active.cycle.advance(active.virtual_target, dt * gate);
                ControlOutput {
                    wheels: WheelSpeeds::from_unicycle(v, w, self.wheel_base).saturate(self.wheel_speed_max),
                    mode: Mode::Avoidance,
                    obstacle: Some(active.obstacle),
                    direction: Some(active.cycle.direction),
                    tracking: Some(error),
                }
            }
        }
    }

    /// Action selection (§3.2): keep, switch or end the avoidance. A new avoidance takes the
    /// direction of eq. (8)–(9), unless the last one was around the same cluster of
    /// overlapping circles: then it inherits that direction.
    // NOTE: inheriting is the "ping-pong" remedy of SPEC §3: passing from one circle of a
    // cluster to the next in the same direction follows the cluster's outer boundary, where
    // eq. (9) per obstacle can send the robot back and forth between two of them.
    fn update_selection(&mut self, robot: Vec2, heading: Vec2, target: Vec2, obstacles: &ObstacleSet, dt: Real) {
        let active = self.avoidance.map(|a| a.obstacle);
        match obstacles.select(self.rule, robot, heading, target, active) {
            None => {
                self.avoidance = None;
                self.progress.reset(robot, target);
            }
            Some(chosen) if active == Some(chosen.index) => {
                if self.progress.stalled(robot, target, dt)
                    && let Some(current) = self.avoidance
                {
                    // NOTE: SPEC §3's endless-orbiting case: no progress towards the target for
                    // `reverse_after` seconds of avoidance (a dead end between circles) turns
                    // the robot round the other way; the cluster keeps the new direction.
                    let mut cycle = current.cycle;
                    cycle.direction = cycle.direction.reversed();
                    self.latched = Some((obstacles.cluster(chosen.index), cycle.direction));
                    self.start_avoidance(chosen.index, cycle, robot);
                }
            }
            Some(chosen) => {
                let mut cycle = self.limit_cycle_for(obstacles, chosen.index, robot, target);
                let cluster = obstacles.cluster(chosen.index);
                if let Some((latched_cluster, direction)) = self.latched
                    && latched_cluster == cluster
                    && self.inherit_direction
                {
                    cycle.direction = direction;
                }
                self.latched = Some((cluster, cycle.direction));
                self.start_avoidance(chosen.index, cycle, robot);
            }
        }
    }
}
