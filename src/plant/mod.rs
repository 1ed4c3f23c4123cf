//! Plants the controller drives: the exact kinematics of eq. (1), or the rapier2d body.

pub mod kinematic;
pub mod rapier;

pub use kinematic::KinematicPlant;
pub use rapier::RapierPlant;

use crate::math::{Pose, Real};
use crate::robot::WheelSpeeds;

/// A simulated robot: it takes wheel commands for one fixed step and reports its pose.
pub trait Plant {
    /// The pose now.
    fn pose(&self) -> Pose;
    /// Advances one step of [`Plant::time_step`] with the commanded wheel speeds.
    fn step(&mut self, wheels: WheelSpeeds);
    /// The fixed step \[s\].
    fn time_step(&self) -> Real;
    /// Whether the plant's own contact model reports the robot touching an obstacle.
    fn in_contact(&self) -> bool {
        false
    }
}
