//! The plain kinematic plant: eq. (1) integrated exactly, obstacles ignored.

use super::Plant;
use crate::math::{Pose, Real};
use crate::paper::robot::{WheelSpeeds, integrate_kinematics};

/// A point robot that follows eq. (1) exactly; it passes through obstacles (the
/// certificate, not the plant, tells whether it touched one).
#[derive(Debug, Clone)]
pub struct KinematicPlant {
    pose: Pose,
    wheel_base: Real,
    time_step: Real,
}

impl KinematicPlant {
    /// A robot at `pose` with wheel base L and a fixed step.
    pub fn new(pose: Pose, wheel_base: Real, time_step: Real) -> Self {
        Self { pose, wheel_base, time_step }
    }
}

impl Plant for KinematicPlant {
    fn pose(&self) -> Pose {
        self.pose
    }

    fn step(&mut self, wheels: WheelSpeeds) {
        self.pose = integrate_kinematics(self.pose, wheels, self.wheel_base, self.time_step);
    }

    fn time_step(&self) -> Real {
        self.time_step
    }

    /// The sagitta of the arc eq. (1) drives at constant wheel speeds: (chord/2)·|tan(Δα/4)|.
    fn bend(&self, from: Pose, to: Pose) -> Real {
        let chord = (to.position() - from.position()).norm();
        let turn = crate::math::wrap_angle(to.heading - from.heading);
        0.5 * chord * (0.25 * turn).tan().abs()
    }
}
