//! The alignment gate: the virtual target runs at g = max(cos αe, 0) times its speed, so that
//! it waits while the robot faces away from it.
//!
//! NOTE: when avoidance starts behind the robot (the robot passes an obstacle and turns round),
//! the virtual target would run off along the circle and leave a tracking error larger than δ.
//! On the sliding surface αe ≈ −γ is small and g ≈ 1, so nothing changes there. The reference
//! the law sees is the slowed one: speed g·vr, turn rate g·wr and d(g·vr)/dt = ġ·vr + g²·v̇r,
//! with ġ by finite difference over the control step. Measured effect: see the ablation table
//! in docs/extensions.md. Off: `extensions.alignment_gate.enabled: false` (the paper's
//! constant profile).

use crate::math::Real;
use crate::paper::limit_cycle::Reference;
use serde::{Deserialize, Serialize};

/// Switch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AlignmentGate {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
}

impl Default for AlignmentGate {
    fn default() -> Self {
        Self { enabled: true }
    }
}

/// The gate's memory within one avoidance: the previous g.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GateState {
    previous: Option<Real>,
}

impl AlignmentGate {
    /// g for the heading error αe given as `cos_alpha_e`, and the reference slowed by it;
    /// `dt` is the control step \[s\]. Off: g = 1 and the reference unchanged.
    #[inline]
    pub fn apply(&self, state: &mut GateState, cos_alpha_e: Real, reference: Reference, dt: Real) -> (Real, Reference) {
        if !self.enabled {
            return (1.0, reference);
        }
        let g = cos_alpha_e.max(0.0);
        let g_rate = match state.previous {
            Some(previous) if dt > 0.0 => (g - previous) / dt,
            _ => 0.0,
        };
        state.previous = Some(g);
        (g, reference.slowed(g, g_rate))
    }
}
