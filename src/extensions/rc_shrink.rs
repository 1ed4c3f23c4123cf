//! Shrinking the convergence circle of an obstacle whose circle holds the target.
//!
//! NOTE: a target inside a convergence circle can never be reached by orbiting it (SPEC §3):
//! Rc is shrunk to halfway between the body contact Rr + Ro and the target's distance, which
//! keeps clearance while the orbit passes outside the target. Generated sparse maps keep the
//! target outside every circle, so this acts on dense maps only. Measured effect: see the
//! ablation table in docs/extensions.md. Off: `extensions.rc_shrink.enabled: false`.

use crate::math::{ParamError, Real, Vec2, check_range};
use crate::scenario::Obstacle;
use serde::{Deserialize, Serialize};

/// Switch and the smallest gap kept to the body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RcShrink {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
    /// The shrunk Rc stays at least this far outside the body contact Rr + Ro \[m\] (default
    /// 5e-5, accepted 0 to 10 and at most `selection.safety_margin`, so that the shrunk Rc
    /// never exceeds Rc).
    pub min_gap: Real,
}

impl Default for RcShrink {
    fn default() -> Self {
        Self { enabled: true, min_gap: 5e-5 }
    }
}

impl RcShrink {
    /// The gap in [0, 10] m (its bound by δ is checked with the whole config).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("extensions.rc_shrink.min_gap", self.min_gap, 0.0, 10.0)
    }

    /// Rc = Rr + Ro + δ for `disc`, shrunk as above when on and `target` lies inside it
    /// (`None`: no target known, no shrink).
    pub fn convergence_radius(
        &self,
        disc: &Obstacle,
        body_radius: Real,
        safety_margin: Real,
        target: Option<Vec2>,
    ) -> Real {
        let rc = disc.convergence_radius(body_radius, safety_margin);
        let Some(target) = target else { return rc };
        let contact = body_radius + disc.radius;
        let to_target = (target - disc.centre()).norm();
        if self.enabled && to_target < rc { (0.5 * (to_target + contact)).max(contact + self.min_gap) } else { rc }
    }
}
