//! Sliding-mode path following of the limit cycle, eq. (10)–(21) (§4.2.2).

use crate::config::SlidingModeConfig;
use crate::limit_cycle::Reference;
use crate::math::{Pose, Real, Vec2, wrap_angle};

/// Tracking error pe = (xe, ye, αe) in the robot frame, eq. (13).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackingError {
    /// Along-track error xe \[m\].
    pub x_e: Real,
    /// Cross-track error ye \[m\].
    pub y_e: Real,
    /// Heading error αe = wrap(αr − α) \[rad\].
    pub alpha_e: Real,
}

impl TrackingError {
    /// eq. (13): the reference (xr, yr, αr) seen from the robot pose.
    #[inline]
    pub fn new(pose: Pose, reference_position: Vec2, reference_heading: Real) -> Self {
        let (s, c) = pose.heading.sin_cos();
        let dx = reference_position.x - pose.x;
        let dy = reference_position.y - pose.y;
        Self { x_e: c * dx + s * dy, y_e: -s * dx + c * dy, alpha_e: wrap_angle(reference_heading - pose.heading) }
    }

    /// Position error ‖(xe, ye)‖ \[m\].
    pub fn distance(&self) -> Real {
        self.x_e.hypot(self.y_e)
    }
}

/// Boundary-layer saturation of eq. (19): sat(s) = clamp(s/Φ, −1, 1).
#[inline]
pub fn sat(s: Real, phi: Real) -> Real {
    (s / phi).clamp(-1.0, 1.0)
}

/// The sliding-mode law, eq. (18)–(21): unicycle speeds (v, w) that drive the error `e`
/// towards the surfaces s1 = xe, s2 = αe + γ, γ = arctan(κ·vr·ye), with ṡᵢ = −kᵢ·sat(sᵢ).
///
/// κ = `surface_scale` \[s/m²\]; the paper's surface is κ = 1.
// NOTE: arctan(vr·ye) is not scale-free: in metres, with vr = 0.1 m/s and ye ~ 1 cm, γ is
// 0.001 rad and the cross-track error decays with a time constant of 100 s. The controller
// passes κ = 1/(ω0·Rc²), i.e. ye in units of Rc and vr in units of ω0·Rc, the dimensionless
// form of SPEC §4; it equals the paper's surface for Rc = 1, ω0 = 1 (Figures 11–12).
///
/// w = wr + ∂γ/∂vr·v̇r + ∂γ/∂ye·vr·sin αe + k2·sat(s2), then v = ye·w + vr·cos αe + k1·sat(s1).
/// With `exact_angular_law` the w line is divided by 1 + xe·∂γ/∂ye, the exact solution of
/// eq. (20) with the −xe·w term of eq. (16) that eq. (21) drops.
#[inline]
pub fn sliding_mode_law(
    e: TrackingError,
    r: &Reference,
    gains: &SlidingModeConfig,
    surface_scale: Real,
) -> (Real, Real) {
    let vr = r.speed;
    let vy = surface_scale * vr * e.y_e;
    let gamma = vy.atan();
    let denom = 1.0 + vy * vy;
    let dgamma_dvr = surface_scale * e.y_e / denom;
    let dgamma_dye = surface_scale * vr / denom;
    let s1 = e.x_e;
    let s2 = e.alpha_e + gamma;
    let mut w = r.turn_rate + dgamma_dvr * r.accel + dgamma_dye * vr * e.alpha_e.sin() + gains.k2 * sat(s2, gains.phi2);
    if gains.exact_angular_law {
        w /= 1.0 + e.x_e * dgamma_dye;
    }
    let v = e.y_e * w + vr * e.alpha_e.cos() + gains.k1 * sat(s1, gains.phi1);
    (v, w)
}

/// The time derivative of the error under unicycle control (v, w), eq. (16):
/// ẋe = ye·w − v + vr·cos αe, ẏe = −xe·w + vr·sin αe, α̇e = wr − w.
pub fn error_rate(e: TrackingError, r: &Reference, v: Real, w: Real) -> TrackingError {
    TrackingError {
        x_e: e.y_e * w - v + r.speed * e.alpha_e.cos(),
        y_e: -e.x_e * w + r.speed * e.alpha_e.sin(),
        alpha_e: r.turn_rate - w,
    }
}
