//! A PID path follower on the same tracking errors as the sliding-mode law: the baseline the
//! paper compares against (§1, §5), so the comparison can be rerun.

use crate::math::{ParamError, Real, check_range};
use crate::paper::limit_cycle::Reference;
use crate::paper::sliding_mode::TrackingError;
use serde::{Deserialize, Serialize};

/// The path follower used during avoidance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Tracker {
    /// The paper's sliding-mode law, eq. (18)–(21).
    #[default]
    Smc,
    /// The PID baseline of this module.
    Pid,
}

impl Tracker {
    /// `"smc"` or `"pid"`.
    pub fn label(self) -> &'static str {
        match self {
            Tracker::Smc => "smc",
            Tracker::Pid => "pid",
        }
    }
}

/// Tracker choice and PID gains (the config's `tracking` section).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct TrackingParams {
    /// `smc` (default) or `pid`.
    pub tracker: Tracker,
    /// Gains of the PID baseline.
    pub pid: PidParams,
}

/// Gains of the PID path follower.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PidParams {
    /// Proportional gain on xe \[1/s\] (default 4, accepted 0 to 1e6).
    pub kp_x: Real,
    /// Integral gain on xe \[1/s²\] (default 0.5, accepted 0 to 1e6).
    pub ki_x: Real,
    /// Derivative gain on xe \[–\] (default 0.05, accepted 0 to 1e6).
    pub kd_x: Real,
    /// Gain on vr·ye \[rad/m²\] (default 5000, accepted 0 to 1e8).
    pub kp_y: Real,
    /// Proportional gain on αe \[1/s\] (default 6, accepted 0 to 1e6).
    pub kp_alpha: Real,
    /// Integral gain on αe \[1/s²\] (default 0.5, accepted 0 to 1e6).
    pub ki_alpha: Real,
    /// Derivative gain on αe \[–\] (default 0.02, accepted 0 to 1e6).
    pub kd_alpha: Real,
    /// Anti-windup bound on both integrals (default 0.2, accepted 0 to 1e3).
    pub integral_limit: Real,
}

impl Default for PidParams {
    fn default() -> Self {
        // NOTE: tuned on sparse stress maps to about the sliding-mode law's response: xe decays
        // with a 0.25 s time constant, ye is turned into heading at 1 rad per 2 mm at 0.1 m/s.
        Self {
            kp_x: 4.0,
            ki_x: 0.5,
            kd_x: 0.05,
            kp_y: 5000.0,
            kp_alpha: 6.0,
            ki_alpha: 0.5,
            kd_alpha: 0.02,
            integral_limit: 0.2,
        }
    }
}

impl TrackingParams {
    /// Every gain in [0, 1e6] (`kp_y`, whose default is 5000, in [0, 1e8]), the integral bound
    /// in [0, 1e3].
    pub fn validate(&self) -> Result<(), ParamError> {
        // NOTE: a negative gain drives the error up; the upper ends are a couple of hundred
        // times the defaults (the wheel limit saturates the command).
        let pid = &self.pid;
        for (field, value, max) in [
            ("tracking.pid.kp_x", pid.kp_x, 1e6),
            ("tracking.pid.ki_x", pid.ki_x, 1e6),
            ("tracking.pid.kd_x", pid.kd_x, 1e6),
            ("tracking.pid.kp_y", pid.kp_y, 1e8),
            ("tracking.pid.kp_alpha", pid.kp_alpha, 1e6),
            ("tracking.pid.ki_alpha", pid.ki_alpha, 1e6),
            ("tracking.pid.kd_alpha", pid.kd_alpha, 1e6),
            ("tracking.pid.integral_limit", pid.integral_limit, 1e3),
        ] {
            check_range(field, value, 0.0, max)?;
        }
        Ok(())
    }
}

/// Integrals and the previous error of one avoidance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PidState {
    integral_x: Real,
    integral_alpha: Real,
    previous: Option<TrackingError>,
}

/// The PID law on the errors of eq. (13):
///
/// v = vr·cos αe + kp_x·xe + ki_x·∫xe + kd_x·ẋe
/// w = wr + kp_y·vr·ye + kp_alpha·αe + ki_alpha·∫αe + kd_alpha·α̇e
///
/// derivatives by finite difference over `dt`, integrals clamped to ±`integral_limit` (anti
/// wind-up). The feed-forward terms are the same as the sliding-mode law's; only the feedback
/// differs.
pub fn pid_law(e: TrackingError, r: &Reference, gains: &PidParams, state: &mut PidState, dt: Real) -> (Real, Real) {
    let limit = gains.integral_limit;
    state.integral_x = (state.integral_x + e.x_e * dt).clamp(-limit, limit);
    state.integral_alpha = (state.integral_alpha + e.alpha_e * dt).clamp(-limit, limit);
    let (dx, da) = match state.previous {
        Some(p) if dt > 0.0 => ((e.x_e - p.x_e) / dt, (e.alpha_e - p.alpha_e) / dt),
        _ => (0.0, 0.0),
    };
    state.previous = Some(e);
    let v = r.speed * e.alpha_e.cos() + gains.kp_x * e.x_e + gains.ki_x * state.integral_x + gains.kd_x * dx;
    let w = r.turn_rate
        + gains.kp_y * r.speed * e.y_e
        + gains.kp_alpha * e.alpha_e
        + gains.ki_alpha * state.integral_alpha
        + gains.kd_alpha * da;
    (v, w)
}
