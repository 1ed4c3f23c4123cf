//! The dimensionless sliding surface γ = arctan(κ·vr·ye), κ = 1/(ω0·Rc²).
//!
//! NOTE: arctan(vr·ye) is not scale-free: in metres, with vr = 0.1 m/s and ye ~ 1 cm, γ is
//! 0.001 rad and the cross-track error decays with a time constant of about 100 s. κ measures
//! ye in units of Rc and vr in units of ω0·Rc, the same scaling as SPEC §4's field; it equals the
//! paper's surface for Rc = 1, ω0 = 1 (Figures 11–12). Measured effect: see the ablation table
//! in docs/extensions.md. Off: `extensions.dimensionless_surface.enabled: false` (κ = 1, the
//! literal form).

use crate::math::Real;
use crate::paper::limit_cycle::LimitCycle;
use crate::paper::sliding_mode::PAPER_KAPPA;
use serde::{Deserialize, Serialize};

/// Switch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DimensionlessSurface {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
}

impl Default for DimensionlessSurface {
    fn default() -> Self {
        Self { enabled: true }
    }
}

impl DimensionlessSurface {
    /// κ for `cycle` \[s/m²\]: 1/(ω0·Rc²) when on, the paper's 1 when off.
    #[inline]
    pub fn kappa(&self, cycle: &LimitCycle) -> Real {
        if self.enabled { 1.0 / (cycle.omega0 * cycle.radius * cycle.radius) } else { PAPER_KAPPA }
    }
}
