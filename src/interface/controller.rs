//! The interface every controller of the harness implements: pose, target and the map's
//! obstacles in; wheel speeds and a small report out. `run`, `stress`, the certificate, failure
//! capture and reports then work for it unchanged.

use super::{ControlOutput, ObstacleSet};
use crate::math::{Pose, Real, Vec2};

/// A controller the episode loop drives, one call per control step.
///
/// # Example
/// A controller of its own, in a few lines: drive straight at the target, slowing near it.
/// ```
/// use hybridnav::prelude::*;
///
/// struct Beeline;
///
/// impl Controller for Beeline {
///     fn step(&mut self, pose: Pose, target: Vec2, _: &ObstacleSet, _dt: Real) -> ControlOutput {
///         let to = target - pose.position();
///         let bearing = wrap_angle(to.y.atan2(to.x) - pose.heading);
///         let v = (0.5 * to.norm()).min(0.2) * bearing.cos().max(0.0);
///         ControlOutput::new(WheelSpeeds::from_unicycle(v, 4.0 * bearing, 0.053).saturate(0.3))
///     }
///     fn reset(&mut self) {}
/// }
///
/// // Run it on the rapier plant and certify it, like the built-in controllers.
/// let map = Map::from_ron_str(
///     "(start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 0.3, y: 0.1), obstacles: [])", "inline", 0.035,
/// ).unwrap();
/// let result = hybridnav::sim::run_with(&map, &Config::default(), &mut Beeline, |_| {});
/// assert_eq!(result.outcome, Outcome::Reached);
/// ```
pub trait Controller {
    /// One control step: robot at `pose`, bound for `target`, among `obstacles`; `dt` is the
    /// time until the next step \[s\]. Must not allocate once [`Controller::prepare`]d for
    /// `obstacles`.
    fn step(&mut self, pose: Pose, target: Vec2, obstacles: &ObstacleSet, dt: Real) -> ControlOutput;

    /// [`Controller::step`] with the heading's (sin, cos) at hand: the plant's own, which the
    /// episode loop shares with the wheel model.
    fn step_facing(
        &mut self,
        pose: Pose,
        heading_trig: (Real, Real),
        target: Vec2,
        obstacles: &ObstacleSet,
        dt: Real,
    ) -> ControlOutput {
        let _ = heading_trig;
        self.step(pose, target, obstacles, dt)
    }

    /// Forgets every state of the last episode.
    fn reset(&mut self);

    /// Per-map setup for `obstacles`, the set every step of the coming episode is handed (the
    /// episode loop calls it once, after [`Controller::reset`] and before the first step);
    /// it may allocate. A controller that needs it also does it at its first step on a new
    /// set, so that a loop of one's own may skip it. Default: nothing.
    fn prepare(&mut self, obstacles: &ObstacleSet) {
        let _ = obstacles;
    }

    /// Obstacle boundary walked this episode by an escape that follows it \[m\], which the
    /// episode counts as progress towards the target (0 for controllers without one).
    fn boundary_walked(&self) -> Real {
        0.0
    }
}
