//! Reversal on no progress: after `after` seconds of avoidance without `min_progress` of
//! progress towards the target, the direction on the limit cycle is reversed.
//!
//! NOTE: SPEC §3's endless orbiting. A dead end between circles (a notch of a cluster) would
//! otherwise hold the robot on the same arc until the run ends `stuck`. The reversed direction
//! is latched for the cluster (see `direction_inheritance`). With `boundary_escape` on, whose
//! stall (8 s by default) comes first, it never acts; it matters with the escape off. Measured
//! effect: see the ablation table in docs/extensions.md. Off: `extensions.reversal.enabled:
//! false`.

use crate::math::{ParamError, Real, Vec2, check_range};
use serde::{Deserialize, Serialize};

/// Switch, window and progress threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Reversal {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
    /// Avoidance time without progress before reversing \[s\] (default 12, accepted 1e-5 to
    /// 1e5); shorter gives up on an arc sooner.
    pub after: Real,
    /// Progress towards the target that counts \[m\] (default 0.01, accepted 0 to 1e6).
    pub min_progress: Real,
}

impl Default for Reversal {
    fn default() -> Self {
        Self { enabled: true, after: 12.0, min_progress: 0.01 }
    }
}

impl Reversal {
    /// `after` in [1e-5, 1e5] s, `min_progress` in [0, 1e6] m.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("extensions.reversal.after", self.after, 1e-5, 1e5)?;
        check_range("extensions.reversal.min_progress", self.min_progress, 0.0, 1e6)
    }
}

/// Progress towards the target during avoidance: the best distance and the time since it last
/// improved by `min_progress`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    best: Real,
    since: Real,
}

impl Default for Progress {
    fn default() -> Self {
        Self { best: Real::INFINITY, since: 0.0 }
    }
}

impl Progress {
    /// Restarts the count from the robot's distance now.
    pub fn reset(&mut self, robot: Vec2, target: Vec2) {
        self.best = (target - robot).norm();
        self.since = 0.0;
    }

    /// Whether the robot has gained less than `min_progress` for `after` seconds (then the
    /// count restarts). Always `false` when the extension is off.
    pub fn stalled(&mut self, params: &Reversal, robot: Vec2, target: Vec2, dt: Real) -> bool {
        params.enabled && self.stalled_for(params.after, params.min_progress, robot, target, dt)
    }

    /// Whether the robot has gained less than `min_progress` for `after` seconds (then the
    /// count restarts).
    pub fn stalled_for(&mut self, after: Real, min_progress: Real, robot: Vec2, target: Vec2, dt: Real) -> bool {
        let d = (target - robot).norm();
        if d < self.best - min_progress {
            self.best = d;
            self.since = 0.0;
            return false;
        }
        self.since += dt;
        if self.since >= after {
            self.best = self.best.min(d);
            self.since = 0.0;
            return true;
        }
        false
    }
}
