//! A PID path follower on the same tracking errors as the sliding-mode law: the baseline the
//! paper compares against (§1, §5), so the comparison can be rerun.

use crate::config::PidConfig;
use crate::limit_cycle::Reference;
use crate::math::Real;
use crate::sliding_mode::TrackingError;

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
pub fn pid_law(e: TrackingError, r: &Reference, gains: &PidConfig, state: &mut PidState, dt: Real) -> (Real, Real) {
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
