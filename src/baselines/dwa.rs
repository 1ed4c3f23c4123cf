//! The Dynamic Window Approach (Fox, Burgard, Thrun 1997) after PythonRobotics' cost structure:
//! sample (v, w) in the window the acceleration limits allow over one control step, roll each
//! sample out at constant (v, w) over a horizon, reject those that touch an obstacle, and take
//! the one with the least heading-to-goal + speed + 1/clearance cost. Forward only; a robot that
//! has no admissible sample, or stands still, rotates in place.
//!
//! NOTE: departures from PythonRobotics, all for our 5 mm goal tolerance and Khepera scale:
//! the speed is capped at the goal's distance per horizon (else the robot circles a target it
//! cannot stop on); the heading cost compares the rollout's final heading with the goal's
//! direction from the robot (from the rollout's end, within a horizon of the goal, it points
//! anywhere and the robot spins); a goal-distance cost on the rollout's end (Nav2 DWB's goal
//! critic) keeps the robot making progress; the obstacle gain is scaled to clearances of
//! centimetres. The defaults were tuned on generated sparse maps only (seed 0, 100 maps).

use crate::interface::{ControlOutput, Controller, ObstacleSet};
use crate::math::{ParamError, Pose, Real, Vec2, check_positive, check_range, wrap_angle};
use crate::paper::robot::{RobotParams, WheelSpeeds};
use serde::{Deserialize, Serialize};

/// DWA's parameters (the config's `dwa` section).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DwaParams {
    /// Speed samples across the window (default 11, accepted 2 to 64).
    pub speed_samples: usize,
    /// Turn-rate samples across the window (default 21, accepted 2 to 64).
    pub turn_samples: usize,
    /// Rollout horizon \[s\] (default 1.0, accepted 1e-3 to 100).
    pub horizon: Real,
    /// Rollout step \[s\] (default 0.05; the horizon must be 1 to 1000 of them).
    pub rollout_step: Real,
    /// Largest turn rate \[rad/s\] (default 3, accepted 1e-6 to 1e3).
    pub max_turn_rate: Real,
    /// Gain of the heading-to-goal cost \[1/rad\] (default 0.15, accepted 0 to 1e6).
    pub heading_gain: Real,
    /// Gain of the speed cost (v_cap − v) \[s/m\] (default 1, accepted 0 to 1e6).
    pub speed_gain: Real,
    /// Gain of the obstacle cost 1/clearance \[m\] (default 0.001, accepted 0 to 1e6).
    pub clearance_gain: Real,
    /// Gain of the goal-distance cost on the rollout's end \[1/m\] (default 2, accepted 0 to
    /// 1e6).
    pub goal_gain: Real,
    /// Below this speed, with the last command as slow, the robot rotates in place \[m/s\]
    /// (default 0.001, accepted 0 to 10).
    pub stuck_speed: Real,
}

impl Default for DwaParams {
    fn default() -> Self {
        Self {
            speed_samples: 11,
            turn_samples: 21,
            horizon: 1.0,
            rollout_step: 0.05,
            max_turn_rate: 3.0,
            heading_gain: 0.15,
            speed_gain: 1.0,
            clearance_gain: 0.001,
            goal_gain: 2.0,
            stuck_speed: 0.001,
        }
    }
}

/// The most samples on either axis.
pub const MAX_SAMPLES: usize = 64;

impl DwaParams {
    /// Sample counts in [2, 64], the horizon in [1e-3, 100] s and 1 to 1000 rollout steps, the
    /// turn rate in [1e-6, 1e3] rad/s, gains in [0, 1e6], the stuck speed in [0, 10] m/s.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("dwa.speed_samples", self.speed_samples as Real, 2.0, MAX_SAMPLES as Real)?;
        check_range("dwa.turn_samples", self.turn_samples as Real, 2.0, MAX_SAMPLES as Real)?;
        check_positive("dwa.horizon", self.horizon)?;
        check_positive("dwa.rollout_step", self.rollout_step)?;
        // NOTE: a rollout longer than 100 s leaves any Khepera-scale scene; the ratio alone
        // let a horizon of 1e300 s through with a step of 1e298 s.
        check_range("dwa.horizon", self.horizon, 1e-3, 100.0)?;
        check_range("dwa.horizon", self.horizon / self.rollout_step, 1.0, 1000.0)?;
        check_range("dwa.max_turn_rate", self.max_turn_rate, 1e-6, 1e3)?;
        check_range("dwa.heading_gain", self.heading_gain, 0.0, 1e6)?;
        check_range("dwa.speed_gain", self.speed_gain, 0.0, 1e6)?;
        check_range("dwa.clearance_gain", self.clearance_gain, 0.0, 1e6)?;
        check_range("dwa.goal_gain", self.goal_gain, 0.0, 1e6)?;
        check_range("dwa.stuck_speed", self.stuck_speed, 0.0, 10.0)
    }
}

/// The DWA controller: its parameters, the robot's limits, and the last command (the window's
/// centre).
#[derive(Debug, Clone)]
pub struct Dwa {
    params: DwaParams,
    max_speed: Real,
    linear_accel: Real,
    angular_accel: Real,
    body_radius: Real,
    wheel_base: Real,
    last: (Real, Real),
}

/// What DWA reads of the configuration: its own section, the robot, and the plant's
/// acceleration limits; `&Config` converts into it.
#[derive(Debug, Clone, Copy)]
pub struct DwaSetup<'a> {
    /// The `dwa` section.
    pub params: &'a DwaParams,
    /// Robot geometry and wheel limits.
    pub robot: &'a RobotParams,
    /// The plant's largest forward acceleration \[m/s²\].
    pub max_linear_accel: Real,
    /// The plant's largest angular acceleration \[rad/s²\].
    pub max_angular_accel: Real,
}

impl Dwa {
    /// DWA for `config`: the window from the plant's acceleration limits, the top speed from
    /// the wheel limit.
    pub fn new<'a>(setup: impl Into<DwaSetup<'a>>) -> Self {
        let s = setup.into();
        Self {
            params: s.params.clone(),
            max_speed: s.robot.wheel_speed_max,
            linear_accel: s.max_linear_accel,
            angular_accel: s.max_angular_accel,
            body_radius: s.robot.body_radius,
            wheel_base: s.robot.wheel_base,
            last: (0.0, 0.0),
        }
    }

    /// The dynamic window over one control step `dt` around the last command:
    /// ([v_lo, v_hi], [w_lo, w_hi]).
    pub fn window(&self, dt: Real) -> ((Real, Real), (Real, Real)) {
        let (v, w) = self.last;
        let (dv, dw) = (self.linear_accel * dt, self.angular_accel * dt);
        let wm = self.params.max_turn_rate;
        (((v - dv).max(0.0), (v + dv).min(self.max_speed).max(0.0)), ((w - dw).max(-wm), (w + dw).min(wm)))
    }

    /// The smallest clearance along the rollout of (v, w) from `pose` (capped at `far`) and the
    /// rollout's end, or `None` if it touches an obstacle.
    fn rollout(&self, pose: Pose, v: Real, w: Real, obstacles: &ObstacleSet, far: Real) -> Option<(Real, Vec2)> {
        let p = &self.params;
        let steps = (p.horizon / p.rollout_step).round() as usize;
        let (mut at, mut heading) = (pose.position(), pose.heading);
        let mut lowest = far;
        for _ in 0..steps {
            heading += w * p.rollout_step;
            at += Vec2::new(heading.cos(), heading.sin()) * (v * p.rollout_step);
            obstacles.for_each_near(at, |i| {
                let o = &obstacles.obstacles()[i];
                lowest = lowest.min((o.centre() - at).norm() - self.body_radius - o.radius);
            });
            if lowest <= 0.0 {
                return None;
            }
        }
        Some((lowest, at))
    }
}

impl Controller for Dwa {
    fn step(&mut self, pose: Pose, target: Vec2, obstacles: &ObstacleSet, dt: Real) -> ControlOutput {
        let p = &self.params;
        let ((v_lo, v_hi), (w_lo, w_hi)) = self.window(dt);
        let to_goal = target - pose.position();
        // NOTE: the goal cap (module doc): the rollout ends no farther than the goal.
        let cap = self.max_speed.min(to_goal.norm() / p.horizon);
        let v_hi = v_hi.min(cap).max(v_lo);
        let goal_bearing = to_goal.y.atan2(to_goal.x);
        let far = 0.1;
        let mut best: Option<(Real, Real, Real)> = None;
        for i in 0..p.speed_samples {
            let v = v_lo + (v_hi - v_lo) * i as Real / (p.speed_samples - 1) as Real;
            for j in 0..p.turn_samples {
                let w = w_lo + (w_hi - w_lo) * j as Real / (p.turn_samples - 1) as Real;
                // Admissible wheel speeds only: the command is sent unsaturated, so the
                // window holds for what the plant receives.
                if v + 0.5 * self.wheel_base * w.abs() > self.max_speed + 1e-12 {
                    continue;
                }
                let Some((clearance, end)) = self.rollout(pose, v, w, obstacles, far) else { continue };
                let heading_error = wrap_angle(goal_bearing - (pose.heading + w * p.horizon)).abs();
                let cost = p.heading_gain * heading_error
                    + p.speed_gain * (cap - v)
                    + p.clearance_gain / clearance
                    + p.goal_gain * (target - end).norm();
                if best.is_none_or(|b| cost < b.0) {
                    best = Some((cost, v, w));
                }
            }
        }
        let (mut v, mut w) = best.map_or((0.0, 0.0), |b| (b.1, b.2));
        if best.is_none() || (v < p.stuck_speed && self.last.0 < p.stuck_speed && cap > p.stuck_speed) {
            // No admissible sample, or standing still short of the goal: rotate in place
            // (PythonRobotics' stuck rule).
            v = 0.0;
            w = (self.last.1 - self.angular_accel * dt).max(-p.max_turn_rate);
        }
        let wheels = WheelSpeeds::from_unicycle(v, w, self.wheel_base).saturate(self.max_speed);
        self.last = wheels.to_unicycle(self.wheel_base);
        ControlOutput::new(wheels)
    }

    fn reset(&mut self) {
        self.last = (0.0, 0.0);
    }
}
