//! Detection margin ξ of the `standard` rule: annoying when Dro ≤ Rc + ξ.
//!
//! NOTE: with the literal Dro ≤ Rc the robot is handed to the limit cycle when it is already
//! δ = 1 cm from the obstacle, heading at it at 0.2 m/s; the turn onto the circle then costs
//! more than δ. It changes nothing under `proposed`. Measured effect: see the ablation table
//! in docs/extensions.md (the `standard` rows). Off: `extensions.detection_margin.enabled: false`.

use crate::math::{ParamError, Real, check_range};
use crate::paper::action_selection::PAPER_DETECTION_MARGIN;
use serde::{Deserialize, Serialize};

/// Switch and size of ξ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DetectionMargin {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
    /// ξ \[m\] (default 0.03, accepted 0 to 10); larger hands over earlier.
    pub margin: Real,
}

impl Default for DetectionMargin {
    fn default() -> Self {
        Self { enabled: true, margin: 0.03 }
    }
}

impl DetectionMargin {
    /// ξ in [0, 10] m.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("extensions.detection_margin.margin", self.margin, 0.0, 10.0)
    }

    /// ξ when on, the paper's 0 when off.
    pub fn value(&self) -> Real {
        if self.enabled { self.margin } else { PAPER_DETECTION_MARGIN }
    }
}
