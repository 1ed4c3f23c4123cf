//! The attraction controller alone, blind to obstacles: the ablation's baseline (the paper's
//! §4.1 block without action selection or avoidance). On `paper-fig13.ron` it drives into the
//! obstacle, and the certificate says so.

use super::HybridParams;
use crate::extensions::FarFieldTurning;
use crate::interface::{ControlOutput, Controller, ObstacleSet};
use crate::math::{Pose, Real, Vec2};
use crate::paper::attraction::{AttractionController, TargetInputs};
use crate::paper::fuzzy::FuzzyParams;

/// Fuzzy attraction to the target (eq. (2)–(6)), with `far_field_turning` when it is on.
///
/// # Example
/// ```
/// use hybridnav::prelude::*;
/// let config = Config::default();
/// let mut fuzzy = FuzzyOnly::new(&config);
/// let ahead = fuzzy.step(Pose::new(0.0, 0.0, 0.0), Vec2::new(0.5, 0.0), &ObstacleSet::new(&[], &config), 0.01);
/// // Facing the target: both wheels forward at the same speed.
/// assert!(ahead.wheels.right > 0.0 && (ahead.wheels.right - ahead.wheels.left).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct FuzzyOnly {
    attraction: AttractionController,
    fuzzy: FuzzyParams,
    far_field_turning: FarFieldTurning,
}

impl FuzzyOnly {
    /// The attraction block of a validated configuration.
    pub fn new<'a>(params: impl Into<HybridParams<'a>>) -> Self {
        let p = params.into();
        Self {
            attraction: AttractionController::new(p.fuzzy, p.robot),
            fuzzy: p.fuzzy.clone(),
            far_field_turning: p.extensions.far_field_turning.clone(),
        }
    }
}

impl Controller for FuzzyOnly {
    fn step(&mut self, pose: Pose, target: Vec2, obstacles: &ObstacleSet, dt: Real) -> ControlOutput {
        self.step_facing(pose, pose.heading.sin_cos(), target, obstacles, dt)
    }

    fn step_facing(&mut self, pose: Pose, trig: (Real, Real), target: Vec2, _: &ObstacleSet, _: Real) -> ControlOutput {
        let inputs = self.far_field_turning.apply(TargetInputs::facing(pose.position(), trig, target), &self.fuzzy);
        ControlOutput::new(self.attraction.command_for(inputs))
    }

    fn reset(&mut self) {}
}
