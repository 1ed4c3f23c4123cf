//! Urgency: an obstacle whose convergence circle the robot is inside and closing on is
//! avoided even when the selection rule does not see it.
//!
//! NOTE: the paper's rules look along (l), but the robot does not always move along (l): it
//! may start facing away, or orbit into a neighbour's circle. With `keep_active` on (off by
//! default), the active obstacle is also kept while it is urgent, and another urgent obstacle
//! takes over only when the robot is `hysteresis` deeper inside its circle. Measured effect:
//! see the ablation table in docs/extensions.md. Off: `extensions.urgency.enabled: false`.

use crate::math::{ParamError, Real, Vec2, check_range};
use serde::{Deserialize, Serialize};

/// Switch and hand-over hysteresis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Urgency {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
    /// How much deeper another urgent obstacle must be before the active one is dropped \[m\]
    /// (default 0.002, accepted 0 to 10); 0 hands over at once.
    pub hysteresis: Real,
}

impl Default for Urgency {
    fn default() -> Self {
        Self { enabled: true, hysteresis: 0.002 }
    }
}

impl Urgency {
    /// The hysteresis in [0, 10] m.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("extensions.urgency.hysteresis", self.hysteresis, 0.0, 10.0)
    }
}

/// |p − C| − Rc: negative inside the convergence circle \[m\].
#[inline]
pub fn depth(robot: Vec2, centre: Vec2, rc: Real) -> Real {
    (centre - robot).norm() - rc
}

/// Whether the robot at `robot` facing `heading` (unit vector) moves towards `centre`.
#[inline]
pub fn closing(robot: Vec2, heading: Vec2, centre: Vec2) -> bool {
    (centre - robot).dot(&heading) > 0.0
}

/// The depth when the obstacle is urgent (inside its circle and closing), else `None`.
#[inline]
pub fn urgent_depth(robot: Vec2, heading: Vec2, centre: Vec2, rc: Real) -> Option<Real> {
    let d = depth(robot, centre, rc);
    (d < 0.0 && closing(robot, heading, centre)).then_some(d)
}
