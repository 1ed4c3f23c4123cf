//! The attraction-to-target controller (§4.1): eq. (2)–(4) feeding the Sugeno inference of
//! eq. (5)–(6), inputs clamped to the paper's domains, wheels saturated (SPEC §1–2).

use crate::math::{Pose, Real, Vec2, angle_from};
use crate::paper::fuzzy::{FuzzyParams, SugenoInference};
use crate::paper::robot::{RobotParams, WheelSpeeds};

/// Inputs of the fuzzy controller, eq. (2)–(4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetInputs {
    /// d = ‖(xt − x, yt − y)‖, eq. (2) \[m\].
    pub distance: Real,
    /// φ = wrap(θt − α), eq. (3), θt = atan2(yt − y, xt − x), eq. (4) \[rad\].
    pub bearing: Real,
}

impl TargetInputs {
    /// eq. (2)–(4) for the robot at `pose` and the target at `target`.
    #[inline]
    pub fn new(pose: Pose, target: Vec2) -> Self {
        Self::facing(pose.position(), pose.heading.sin_cos(), target)
    }

    /// eq. (2)–(4) for the robot at `position` with heading (sin α, cos α) = `heading_trig`:
    /// φ = wrap(θt − α) is taken as the angle from the heading to the target's direction
    /// ([`angle_from`]), the same angle without forming θt or α.
    #[inline]
    pub fn facing(position: Vec2, heading_trig: (Real, Real), target: Vec2) -> Self {
        let to = target - position;
        Self { distance: (to.x * to.x + to.y * to.y).sqrt(), bearing: angle_from(heading_trig, to) }
    }
}

/// The attraction controller: fuzzification domains, inference, wheel saturation.
#[derive(Debug, Clone)]
pub struct AttractionController {
    inference: SugenoInference,
    distance_domain: (Real, Real),
    bearing_domain: (Real, Real),
    wheel_speed_max: Real,
}

impl AttractionController {
    /// Builds the controller from validated parameters.
    pub fn new(fuzzy: &FuzzyParams, robot: &RobotParams) -> Self {
        Self {
            inference: SugenoInference::new(fuzzy, robot.nav_speed),
            distance_domain: fuzzy.distance_domain(),
            bearing_domain: fuzzy.bearing_domain(),
            wheel_speed_max: robot.wheel_speed_max,
        }
    }

    /// The inference engine.
    pub fn inference(&self) -> &SugenoInference {
        &self.inference
    }

    /// Wheel speeds for the inputs: d clamped to [0, 0.70] m and φ to [−π/2, π/2] (the
    /// paper's domains, SPEC §2), eq. (5)–(6), then saturation keeping the curvature.
    #[inline]
    pub fn command_for(&self, inputs: TargetInputs) -> WheelSpeeds {
        let d = inputs.distance.clamp(self.distance_domain.0, self.distance_domain.1);
        let phi = inputs.bearing.clamp(self.bearing_domain.0, self.bearing_domain.1);
        self.inference.evaluate(d, phi).saturate(self.wheel_speed_max)
    }

    /// Wheel speeds that steer the robot at `pose` to `target`.
    #[inline]
    pub fn command(&self, pose: Pose, target: Vec2) -> WheelSpeeds {
        self.command_for(TargetInputs::new(pose, target))
    }
}
