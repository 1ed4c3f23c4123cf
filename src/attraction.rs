//! The attraction-to-target controller (§4.1): eq. (2)–(4) feeding the Sugeno inference.

use crate::config::Config;
use crate::fuzzy::SugenoInference;
use crate::math::{Pose, Real, Vec2, wrap_angle};
use crate::robot::WheelSpeeds;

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
        let dx = target.x - pose.x;
        let dy = target.y - pose.y;
        Self { distance: dx.hypot(dy), bearing: wrap_angle(dy.atan2(dx) - pose.heading) }
    }
}

/// The attraction controller: fuzzification domains, inference, wheel saturation.
#[derive(Debug, Clone)]
pub struct AttractionController {
    inference: SugenoInference,
    distance_domain: (Real, Real),
    bearing_domain: (Real, Real),
    wheel_speed_max: Real,
    far_field_turning: bool,
    large_centre: Real,
}

impl AttractionController {
    /// Builds the controller from a validated configuration.
    pub fn new(config: &Config) -> Self {
        let f = &config.fuzzy;
        Self {
            inference: SugenoInference::new(f, config.robot.nav_speed),
            distance_domain: (f.distance_centres[0], f.distance_centres[4]),
            bearing_domain: (f.angle_centres[0], f.angle_centres[6]),
            wheel_speed_max: config.robot.wheel_speed_max,
            far_field_turning: f.far_field_turning,
            large_centre: f.distance_centres[3],
        }
    }

    /// The inference engine.
    pub fn inference(&self) -> &SugenoInference {
        &self.inference
    }

    /// Wheel speeds for the inputs, clamped to the domains (SPEC §2), then saturated.
    ///
    /// With `far_field_turning` the distance fed to the rules is also capped at
    /// d_max − (d_max − d_L)·min(1, |φ|/(π/3)), d_L the centre of L.
    // NOTE: row VL of Tables 1–2 is uniform, so beyond the paper's 0.70 m domain its controller
    // cannot turn: a robot that starts facing away from a target 1 m off drives away on a
    // circle of metres. The cap lets the target's bearing reach the L row, which steers; below
    // d_L (0.525 m) nothing changes, and with the target ahead the VL row still cruises.
    #[inline]
    pub fn command_for(&self, inputs: TargetInputs) -> WheelSpeeds {
        let (d_min, d_max) = self.distance_domain;
        let mut d = inputs.distance.clamp(d_min, d_max);
        if self.far_field_turning {
            let off_axis = (inputs.bearing.abs() / std::f64::consts::FRAC_PI_3).min(1.0);
            d = d.min(d_max - (d_max - self.large_centre) * off_axis);
        }
        let phi = inputs.bearing.clamp(self.bearing_domain.0, self.bearing_domain.1);
        self.inference.evaluate(d, phi).saturate(self.wheel_speed_max)
    }

    /// Wheel speeds that steer the robot at `pose` to `target`.
    #[inline]
    pub fn command(&self, pose: Pose, target: Vec2) -> WheelSpeeds {
        self.command_for(TargetInputs::new(pose, target))
    }
}
