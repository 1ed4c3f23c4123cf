//! One episode's closed loop (Figure 2) as a state machine, so that a driver owns the physics:
//! [`ClosedLoop::command`] gives the wheel command of the next step (or ends the run), the
//! driver steps its plant, and [`ClosedLoop::advance`] certifies and measures the step. A lone
//! plant ([`super::episode::run_on`]) and a shared world ([`super::world_batch`]) drive the
//! same code, so their runs are the same.

use crate::guidance::{GuidanceMode, Guide, GuideSetup, NoPlan};
use crate::interface::{ControlOutput, Controller, ObstacleSet};
use crate::math::{Pose, Real, Vec2};
use crate::paper::hybrid::Mode;
use crate::paper::robot::WheelSpeeds;
use crate::scenario::Map;
use crate::sim::SimParams;
use crate::sim::certificate::{Certificate, Verdict};
use crate::sim::disturbance::Disturbance;
use crate::sim::episode::{EpisodeResult, Outcome, PlanStatus, StepRecord};
#[cfg(doc)]
use crate::sim::plant::Plant;
use std::ops::DerefMut;
use std::time::Instant;

/// One controller call in this many is timed for [`EpisodeResult::controller_step_ns`].
pub const TIMING_SAMPLE: usize = 32;

/// The state of one run between steps.
pub struct ClosedLoop<'a, C> {
    map: &'a Map,
    params: SimParams<'a>,
    controller: C,
    target: Vec2,
    obstacles: ObstacleSet,
    certificate: Certificate,
    disturbance: Disturbance,
    dt: Real,
    period: usize,
    max_steps: usize,
    pose: Pose,
    /// (sin, cos) of `pose.heading` as the plant gave them with `pose` ([`Plant::heading_trig`]).
    heading_trig: (Real, Real),
    steps: usize,
    pending: Option<ControlOutput>,
    outcome: Option<Outcome>,
    guidance: Guidance,
    stuck: StuckWatch,
    metrics: Metrics,
    timing: Timing,
}

impl<'a, C> ClosedLoop<'a, C>
where
    C: DerefMut,
    C::Target: Controller,
{
    /// A run of `map` under `params` from the plant's first pose `pose` and heading (sin, cos)
    /// `heading_trig` ([`Plant::heading_trig`]), with a plant step of `dt` and disturbance
    /// noise from `noise_seed`; plans first under guidance.
    pub fn new(
        map: &'a Map,
        params: SimParams<'a>,
        noise_seed: u64,
        mut controller: C,
        dt: Real,
        (pose, heading_trig): (Pose, (Real, Real)),
    ) -> Self {
        let c = params;
        let target = map.target.to_vec();
        let obstacles = ObstacleSet::for_map(map, &c);
        // Per-map setup before the first, timed, step.
        controller.prepare(&obstacles);
        let certificate = Certificate::new(&map.obstacles, c.robot.body_radius, c.safety_margin, map.start.position());
        let guidance = Guidance::new(map, &obstacles, c.guide);
        let best = guidance.remaining((pose.position() - target).norm());
        let walked = controller.boundary_walked();
        let stuck_steps = ((c.episode.stuck_window / dt).round() as usize).max(1);
        // No path: the run ends before its first step.
        let outcome = (guidance.plan == PlanStatus::Unreachable).then_some(Outcome::Unreachable);
        Self {
            map,
            params,
            controller,
            target,
            obstacles,
            certificate,
            disturbance: Disturbance::new(c.disturbance, noise_seed),
            dt,
            period: c.disturbance.control_period.map_or(1, |p| ((p / dt).round() as usize).max(1)),
            max_steps: (c.episode.time_limit / dt).ceil() as usize,
            pose,
            heading_trig,
            steps: 0,
            pending: None,
            outcome,
            guidance,
            stuck: StuckWatch::new(stuck_steps, best, walked),
            metrics: Metrics::default(),
            timing: Timing::default(),
        }
    }

    /// The pose the last step ended at (the plant's, in map coordinates).
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// (sin, cos) of [`ClosedLoop::pose`]'s heading, as the plant gave them: what the
    /// controller is given when it runs (not on a held step), and what a wheel model needs.
    pub fn heading_trig(&self) -> (Real, Real) {
        self.heading_trig
    }

    /// The robot's clearance at [`ClosedLoop::pose`], the certificate's exact measure (before
    /// the first step, of the map's start, within 1e-12 m of the plant's first pose): what
    /// [`Plant::set_clearance`] is given before the next step.
    pub fn clearance(&self) -> Real {
        self.certificate.last_clearance()
    }

    /// The map being run.
    pub fn map(&self) -> &'a Map {
        self.map
    }

    /// The wheel command to send the plant for the next step, or `None` when the run has
    /// ended (its outcome is in [`ClosedLoop::finish`]'s result). Each command is followed by one
    /// [`ClosedLoop::advance`] once the plant has stepped.
    pub fn command(&mut self) -> Option<WheelSpeeds> {
        debug_assert!(self.pending.is_none(), "a command is followed by `advance` before the next");
        if self.outcome.is_some() {
            return None;
        }
        let c = self.params;
        let steps = self.steps;
        let distance = (self.pose.position() - self.target).norm();
        self.stuck.note(self.guidance.remaining(distance));
        // The certificate first: a step that touched an obstacle on its way to the goal ends
        // the run as a collision, never as `reached`.
        let ended = if self.certificate.report().verdict == Verdict::Collision && c.episode.stop_on_collision {
            Some(Outcome::Collision)
        } else if distance <= c.episode.goal_tolerance {
            Some(Outcome::Reached)
        } else if steps >= self.max_steps {
            Some(Outcome::Timeout)
        } else if self.stuck.due(steps) {
            // A boundary walked by an escape is progress too: the way round an obstacle.
            let stuck = self.stuck.checkpoint(self.controller.boundary_walked(), c.episode.stuck_progress);
            stuck.then_some(Outcome::Stuck)
        } else {
            None
        };
        if ended.is_some() {
            self.outcome = ended;
            return None;
        }
        let dt = self.dt;
        let period = self.period;
        // Measured poses keep the true heading: the controller and the wheel model share it.
        let control = match self.metrics.last {
            Some(held) if period > 1 && !steps.is_multiple_of(period) => held,
            _ => {
                let seen = self.disturbance.measure(self.pose);
                let horizon = dt * period as Real;
                let (aim, shift) = self.guidance.aim(self.target, seen, horizon);
                if let Some(shift) = shift {
                    self.stuck.shift(shift);
                }
                let (controller, obstacles, trig) = (&mut self.controller, &self.obstacles, self.heading_trig);
                self.timing.time(|| controller.step_facing(seen, trig, aim, obstacles, horizon))
            }
        };
        self.metrics.record(&control, dt);
        self.pending = Some(control);
        Some(self.disturbance.actuate(control.wheels, dt))
    }

    /// Certifies and measures the step the plant just made to `next` (its heading's (sin, cos)
    /// `next_trig`, as [`Plant::heading_trig`] gives them); `bend` bounds how far
    /// its path left the straight segment, `in_contact` is the plant's own contact report,
    /// asked with [`ClosedLoop::step_floor`] (see [`Plant::in_contact_given_clearance`]).
    /// Returns the step's record for an observer.
    #[inline]
    pub fn advance(
        &mut self,
        (next, next_trig): (Pose, (Real, Real)),
        bend: Real,
        in_contact: impl FnOnce(Real) -> bool,
    ) -> StepRecord {
        let control = self.pending.take().expect("advance follows a command");
        self.steps += 1;
        let time = self.steps as Real * self.dt;
        self.metrics.walk(self.pose.position(), next.position());
        let clearance = self.certificate.observe_bent(time, next.position(), bend);
        if in_contact(self.certificate.step_floor()) {
            self.certificate.note_plant_contact(time, next.position());
        }
        let record =
            StepRecord { time: time - self.dt, pose: self.pose, heading_trig: self.heading_trig, control, clearance };
        self.metrics.last = Some(control);
        self.pose = next;
        self.heading_trig = next_trig;
        record
    }

    /// A lower bound of the robot's clearance over the whole of the last step, its start
    /// included ([`Certificate::step_floor`]).
    pub fn step_floor(&self) -> Real {
        self.certificate.step_floor()
    }

    /// The run's metrics; `wall_ms` is the wall-clock time the driver spent on it.
    pub fn finish(self, wall_ms: Real) -> EpisodeResult {
        let steps = self.steps;
        let outcome = self.outcome.expect("finish follows the end of the run");
        let m = &self.metrics;
        EpisodeResult {
            outcome,
            sim_time_s: steps as Real * self.dt,
            steps,
            path_length_m: m.path_length,
            final_distance_m: (self.pose.position() - self.target).norm(),
            final_pose: self.pose,
            avoidance_activations: m.activations,
            mode_switches: m.switches,
            max_wheel_accel: m.max_accel,
            max_tracking_error_m: m.max_tracking,
            mean_tracking_error_m: m.mean_tracking(),
            controller_step_ns: self.timing.mean_ns(),
            planning_ms: self.guidance.planning_ms(),
            planned_length_m: self.guidance.planned_length,
            replans: self.guidance.replans(),
            plan: self.guidance.plan,
            wall_ms,
            certificate: *self.certificate.report(),
        }
    }
}

/// Guidance bookkeeping: the guide followed (none if off or planning failed), its plan's status, length and cost.
struct Guidance {
    guide: Option<Guide>,
    plan: PlanStatus,
    /// A plan that failed (no path, or the budget spent) leaves no guide; its time still counts.
    failed_plan_ms: Real,
    planned_length: Real,
}

impl Guidance {
    /// Plans `map` among `obstacles` when `setup` asks for guidance.
    fn new(map: &Map, obstacles: &ObstacleSet, setup: GuideSetup<'_>) -> Self {
        let mut failed_plan_ms = 0.0;
        let (guide, plan) = match setup.params.mode {
            GuidanceMode::None => (None, PlanStatus::Off),
            GuidanceMode::Roadmap => match Guide::new(map, obstacles, setup) {
                Ok(guide) => (Some(guide), PlanStatus::Planned),
                Err((why, spent)) => {
                    failed_plan_ms = spent.as_secs_f64() * 1e3;
                    (None, if why == NoPlan::Unreachable { PlanStatus::Unreachable } else { PlanStatus::Undecided })
                }
            },
        };
        let planned_length = guide.as_ref().map_or(0.0, |g| g.plan().length);
        Self { guide, plan, failed_plan_ms, planned_length }
    }

    /// The distance to go: along the path under guidance, else `straight`.
    #[inline]
    fn remaining(&self, straight: Real) -> Real {
        self.guide.as_ref().map_or(straight, Guide::remaining)
    }

    /// Where to steer from the measured pose `seen`, `horizon` after the last call (`target`
    /// without a guide), and by how much the distance to go jumped if the guide replanned.
    #[inline]
    fn aim(&mut self, target: Vec2, seen: Pose, horizon: Real) -> (Vec2, Option<Real>) {
        match self.guide.as_mut() {
            None => (target, None),
            Some(g) => {
                let (replans, before) = (g.replans(), g.remaining());
                let aim = g.aim(seen, horizon);
                // A new path measures what is left afresh.
                let shift = (g.replans() != replans).then(|| g.remaining() - before);
                (aim, shift)
            }
        }
    }

    /// Wall-clock time spent planning, replans included \[ms\].
    fn planning_ms(&self) -> Real {
        self.guide.as_ref().map_or(self.failed_plan_ms, |g| g.planning_time().as_secs_f64() * 1e3)
    }

    /// Replans so far.
    fn replans(&self) -> u32 {
        self.guide.as_ref().map_or(0, Guide::replans)
    }
}

/// Stuck detection: tracks the best distance to go and, every `window` steps, tests for too little progress.
struct StuckWatch {
    /// Steps between checkpoints.
    window: usize,
    /// The step of the next checkpoint (every `window`).
    next_checkpoint: usize,
    /// Progress is the distance to go: along the path under guidance, else straight.
    best: Real,
    best_at_checkpoint: Real,
    /// The controller's boundary walked at the last checkpoint (boundary escape).
    walked_at_checkpoint: Real,
}

impl StuckWatch {
    /// A watch checking every `window` steps, from a distance to go `best` and a boundary
    /// `walked` so far.
    fn new(window: usize, best: Real, walked: Real) -> Self {
        Self { window, next_checkpoint: window, best, best_at_checkpoint: best, walked_at_checkpoint: walked }
    }

    /// Notes the distance to go now.
    #[inline]
    fn note(&mut self, remaining: Real) {
        self.best = self.best.min(remaining);
    }

    /// Whether step `steps` is a checkpoint.
    #[inline]
    fn due(&self, steps: usize) -> bool {
        steps == self.next_checkpoint
    }

    /// Passes a checkpoint with the controller's boundary `walked` so far: whether the progress
    /// since the last one, the boundary walked included, fell short of `min_progress`.
    #[inline]
    fn checkpoint(&mut self, walked: Real, min_progress: Real) -> bool {
        self.next_checkpoint += self.window;
        let progress = self.best_at_checkpoint - self.best + (walked - self.walked_at_checkpoint);
        let stuck = progress < min_progress;
        self.best_at_checkpoint = self.best;
        self.walked_at_checkpoint = walked;
        stuck
    }

    /// Shifts the distance to go by a new path's jump `by`, keeping the progress made in this
    /// window.
    #[inline]
    fn shift(&mut self, by: Real) {
        self.best += by;
        self.best_at_checkpoint += by;
    }
}

/// Motion metrics, updated from each step's control and motion; `last` is the last step's (a held step repeats it).
#[derive(Default)]
struct Metrics {
    path_length: Real,
    activations: usize,
    switches: usize,
    last: Option<ControlOutput>,
    max_accel: Real,
    max_tracking: Real,
    tracking_sum: Real,
    tracking_steps: usize,
}

impl Metrics {
    /// Counts the next step's `control` against `last`, a plant step `dt` after it.
    #[inline]
    fn record(&mut self, control: &ControlOutput, dt: Real) {
        if let Some(prev) = self.last {
            if prev.diagnostics.mode != control.diagnostics.mode {
                self.switches += 1;
            }
            let accel =
                (control.wheels.right - prev.wheels.right).abs().max((control.wheels.left - prev.wheels.left).abs())
                    / dt;
            self.max_accel = self.max_accel.max(accel);
        }
        if control.diagnostics.mode == Mode::Avoidance
            && self.last.is_none_or(|p| p.diagnostics.obstacle != control.diagnostics.obstacle)
        {
            self.activations += 1;
        }
        if let Some(e) = control.diagnostics.tracking {
            let distance = e.distance();
            self.max_tracking = self.max_tracking.max(distance);
            self.tracking_sum += distance;
            self.tracking_steps += 1;
        }
    }

    /// Adds a step from `from` to `to` to the path length.
    #[inline]
    fn walk(&mut self, from: Vec2, to: Vec2) {
        self.path_length += (to - from).norm();
    }

    /// The mean tracking error over the steps that measured one (0 without any).
    fn mean_tracking(&self) -> Real {
        if self.tracking_steps > 0 { self.tracking_sum / self.tracking_steps as Real } else { 0.0 }
    }
}

/// Controller timing: every [`TIMING_SAMPLE`]-th call is timed, the others only counted.
#[derive(Default)]
struct Timing {
    controller_ns: u128,
    controller_calls: usize,
    timed_calls: usize,
}

impl Timing {
    /// Runs one controller call, timing it if it is a sampled one.
    #[inline]
    fn time<T>(&mut self, call: impl FnOnce() -> T) -> T {
        // Every TIMING_SAMPLE-th call is timed: reading the clock twice a step cost 3 % of a
        // batched stress run.
        let started = self.controller_calls.is_multiple_of(TIMING_SAMPLE).then(Instant::now);
        let out = call();
        if let Some(started) = started {
            self.controller_ns += started.elapsed().as_nanos();
            self.timed_calls += 1;
        }
        self.controller_calls += 1;
        out
    }

    /// The mean time of a timed call \[ns\] (0 without any).
    fn mean_ns(&self) -> Real {
        if self.timed_calls > 0 { self.controller_ns as Real / self.timed_calls as Real } else { 0.0 }
    }
}
