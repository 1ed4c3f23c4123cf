//! What the plant, the certificate and the episode loop read of the configuration: a
//! borrowed view of their blocks, so that the simulation takes no `Config`.

use super::plant::PlantParams;
use super::{DisturbanceParams, EpisodeParams};
use crate::extensions::RcShrink;
use crate::guidance::GuideSetup;
use crate::interface::{IndexParams, IndexSetup};
use crate::math::{Real, Vec2};
use crate::paper::robot::RobotParams;
use crate::scenario::Obstacle;

/// The blocks one run reads; `&Config` converts into it.
#[derive(Debug, Clone, Copy)]
pub struct SimParams<'a> {
    /// Robot geometry and wheel limits (SPEC §1).
    pub robot: &'a RobotParams,
    /// Physics plant (SPEC §6).
    pub plant: &'a PlantParams,
    /// Episode limits and outcome thresholds (SPEC §7).
    pub episode: &'a EpisodeParams,
    /// Disturbances and model mismatch.
    pub disturbance: &'a DisturbanceParams,
    /// The certificate's safety margin δ \[m\] (SPEC §6).
    pub safety_margin: Real,
    /// The obstacle index the controller is handed.
    pub index: IndexParams,
    /// Rc shrunk round a target inside it (an extension; off in the paper preset).
    pub rc_shrink: &'a RcShrink,
    /// Global guidance.
    pub guide: GuideSetup<'a>,
}

impl SimParams<'_> {
    /// The plant's wheel base: the controller's L × (1 + `disturbance.wheelbase_mismatch`).
    pub fn plant_wheel_base(&self) -> Real {
        self.robot.wheel_base * (1.0 + self.disturbance.wheelbase_mismatch)
    }
}

impl<'a> From<&SimParams<'a>> for SimParams<'a> {
    fn from(params: &SimParams<'a>) -> Self {
        *params
    }
}

impl IndexSetup for SimParams<'_> {
    fn index_params(&self) -> IndexParams {
        self.index
    }

    fn convergence_radius(&self, disc: &Obstacle, target: Option<Vec2>) -> Real {
        self.rc_shrink.convergence_radius(disc, self.index.body_radius, self.index.safety_margin, target)
    }
}
