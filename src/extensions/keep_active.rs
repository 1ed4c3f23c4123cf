//! Keeping the active obstacle: once avoidance of an obstacle starts, it goes on while that
//! obstacle is annoying, instead of re-choosing the nearest annoying obstacle every step.
//!
//! NOTE: the paper re-applies §3.2 every step; with two annoying obstacles the nearest
//! projection on (l) can swap as the robot orbits, and every swap restarts the virtual target
//! (SPEC §3's flip-flop). Measured effect: see the ablation table in the README. Off:
//! `extensions.keep_active.enabled: false`.

use serde::{Deserialize, Serialize};

/// Switch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KeepActive {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
}

impl Default for KeepActive {
    fn default() -> Self {
        Self { enabled: true }
    }
}
