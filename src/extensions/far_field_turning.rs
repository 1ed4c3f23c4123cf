//! Far-field turning: the distance input is capped by the bearing, so that a robot far from
//! its target can turn towards it.
//!
//! NOTE: row VL of Tables 1–2 is uniform, so beyond the paper's 0.70 m domain its controller
//! cannot turn: a robot that starts facing away from a target 1 m off drives away on a circle
//! of metres. The cap d ≤ d_max − (d_max − d_L)·min(1, |φ|/φ_full) lets the target's bearing
//! reach the L row, which steers; below d_L (0.525 m) nothing changes, and with the target
//! ahead the VL row still cruises. Measured effect: see the ablation table in
//! docs/extensions.md (the `standard` rows). Off: `extensions.far_field_turning.enabled:
//! false` (the paper's clamp alone).

use crate::math::{ParamError, Real, check_range};
use crate::paper::attraction::TargetInputs;
use crate::paper::fuzzy::FuzzyParams;
use serde::{Deserialize, Serialize};

/// Switch and shape of the far-field cap.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FarFieldTurning {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
    /// Bearing φ_full \[rad\] (default π/3, accepted 1e-6 to π) at and beyond which the distance input is capped
    /// at the L centre; smaller turns harder at smaller bearings.
    pub full_turn_bearing: Real,
}

impl Default for FarFieldTurning {
    fn default() -> Self {
        Self { enabled: true, full_turn_bearing: std::f64::consts::FRAC_PI_3 }
    }
}

impl FarFieldTurning {
    /// φ_full in (0, π].
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range(
            "extensions.far_field_turning.full_turn_bearing",
            self.full_turn_bearing,
            1e-6,
            std::f64::consts::PI,
        )
    }

    /// The inputs with d capped as above (unchanged when off). d_max and d_L are the VL and
    /// L centres of `fuzzy`.
    #[inline]
    pub fn apply(&self, inputs: TargetInputs, fuzzy: &FuzzyParams) -> TargetInputs {
        if !self.enabled {
            return inputs;
        }
        let (d_max, d_large) = (fuzzy.distance_centres[4], fuzzy.distance_centres[3]);
        let off_axis = (inputs.bearing.abs() / self.full_turn_bearing).min(1.0);
        TargetInputs { distance: inputs.distance.min(d_max - (d_max - d_large) * off_axis), ..inputs }
    }
}
