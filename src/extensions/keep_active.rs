//! Keeping the active obstacle: once avoidance of an obstacle starts, it goes on while that
//! obstacle is annoying, instead of re-choosing the nearest annoying obstacle every step.
//!
//! NOTE: the paper re-applies §3.2 every step; with two annoying obstacles the nearest
//! projection on (l) can swap as the robot orbits, and every swap restarts the virtual target
//! (SPEC §3's flip-flop). Measured, it does more harm than good once `urgency` is on: the
//! default reaches 99.2 % of 1000 dense maps without it and 98.5 % with it, 99.3 % of the BARN
//! worlds against 97.7 %, sparse maps 100 % either way (the `+ keep_active` rows of the
//! ablation table in docs/extensions.md). So it is off in both presets; on:
//! `extensions.keep_active.enabled: true`.

use serde::{Deserialize, Serialize};

/// Switch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct KeepActive {
    /// Off in both presets (it measured worse, see above).
    pub enabled: bool,
}
