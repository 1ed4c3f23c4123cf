//! What the robot senses: obstacles whose surface lies within a range of its body. Not in
//! the paper, whose robot knows every obstacle; a finite range models a real range sensor.

use crate::math::{ParamError, Real, check_optional_range};
use serde::{Deserialize, Serialize};

/// The config's `sensing` section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct SensingParams {
    /// Largest gap between the robot's body and an obstacle's that the robot senses \[m\]
    /// (accepted 1e-6 to 1e6, the maps' extent);
    /// `None` (default) senses every obstacle of the map, as the paper does. Action
    /// selection, urgency and boundary escape see only sensed obstacles; an obstacle already
    /// avoided under `keep_active` is kept while annoying, and the cluster labels come from
    /// the map (the safety filter and the global planner are unchanged).
    pub range: Option<Real>,
}

impl SensingParams {
    /// A given range in [1e-6, 1e6] m.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_optional_range("sensing.range", self.range, 1e-6, 1e6)
    }
}
