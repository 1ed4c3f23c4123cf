//! What the robot senses: obstacles whose surface lies within a range of its body. Not in
//! the paper, whose robot knows every obstacle; a finite range models a real range sensor.

use crate::math::{ParamError, Real, check_positive};
use serde::{Deserialize, Serialize};

/// The config's `sensing` section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct SensingParams {
    /// Largest gap between the robot's body and an obstacle's that the robot senses \[m\];
    /// `None` (default) senses every obstacle of the map, as the paper does. Action
    /// selection, urgency and boundary escape see only sensed obstacles; an obstacle already
    /// avoided under `keep_active` is kept while annoying, and the cluster labels come from
    /// the map (the safety filter and the global planner are unchanged).
    pub range: Option<Real>,
}

impl SensingParams {
    /// A given range finite and > 0.
    pub fn validate(&self) -> Result<(), ParamError> {
        match self.range {
            Some(range) => check_positive("sensing.range", range),
            None => Ok(()),
        }
    }
}
