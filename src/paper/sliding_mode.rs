//! Sliding-mode path following of the limit cycle, eq. (10)–(21) (§4.2.2).

use crate::math::{ParamError, Pose, Real, Vec2, angle_of, atan, check_range, in_heading_frame, wrap_angle};
use crate::paper::limit_cycle::{Reference, STILL_SPEED};
use serde::{Deserialize, Serialize};

/// The sliding-mode law's gains and boundary layers, eq. (18)–(21) (SPEC §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlidingModeParams {
    /// Reaching gain k1 of s1 = xe, eq. (19) \[m/s\] (default 0.1, accepted 1e-6 to 1e3);
    /// larger closes xe faster.
    pub k1: Real,
    /// Reaching gain k2 of s2 = αe + γ, eq. (19) \[rad/s\] (default 5, accepted 1e-6 to 1e4);
    /// larger turns onto the reference heading faster.
    pub k2: Real,
    /// Boundary-layer width Φ1 of sat(s1/Φ1), eq. (19) \[m\] (default 0.01, accepted 1e-6 to 10).
    pub phi1: Real,
    /// Boundary-layer width Φ2 of sat(s2/Φ2), eq. (19) \[rad\] (default 0.05, accepted 1e-6 to
    /// 10).
    pub phi2: Real,
    /// Solve eq. (20) exactly for w (divide by 1 + xe·∂γ/∂ye) instead of the paper's eq. (21)
    /// (default false: the paper's form).
    pub exact_angular_law: bool,
}

impl Default for SlidingModeParams {
    fn default() -> Self {
        // NOTE: SPEC §5's gains. k2 = 5 rad/s, not the 1 rad/s of public sliding-mode unicycle
        // code: at 1 rad/s the turn onto the circle costs more than δ (the ablation's `k2 = 1`
        // rows in docs/extensions.md: the paper preset reaches 37.5 % of 1000 sparse maps at
        // k2 = 1 against 69.9 % at k2 = 5).
        Self { k1: 0.1, k2: 5.0, phi1: 0.01, phi2: 0.05, exact_angular_law: false }
    }
}

impl SlidingModeParams {
    /// k1 in [1e-6, 1e3] m/s, k2 in [1e-6, 1e4] rad/s, Φ1 in [1e-6, 10] m, Φ2 in [1e-6, 10] rad.
    pub fn validate(&self) -> Result<(), ParamError> {
        // NOTE: gains a thousand times the defaults and more (the wheel limit saturates the
        // command anyway); layers from a micrometre (a micro-radian) to beyond any error the
        // circle leaves (|s2| ≤ 3π/2).
        check_range("sliding_mode.k1", self.k1, 1e-6, 1e3)?;
        check_range("sliding_mode.k2", self.k2, 1e-6, 1e4)?;
        check_range("sliding_mode.phi1", self.phi1, 1e-6, 10.0)?;
        check_range("sliding_mode.phi2", self.phi2, 1e-6, 10.0)
    }
}

/// The paper's scale of the sliding surface γ = arctan(κ·vr·ye): κ = 1 (SI units).
pub const PAPER_KAPPA: Real = 1.0;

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
        let e = in_heading_frame(pose.heading.sin_cos(), reference_position - pose.position());
        Self { x_e: e.x, y_e: e.y, alpha_e: wrap_angle(reference_heading - pose.heading) }
    }

    /// eq. (13) for the robot at `pose` with heading (sin α, cos α) = `heading_trig`, the
    /// reference at `reference_position` moving as `reference`; with (sin αe, cos αe).
    /// αe is the angle from the heading to the reference velocity ([`crate::math::angle_from`]) and its
    /// sine and cosine the velocity's components across and along the heading over vr: the
    /// same angle as wrap(αr − α), with neither angle formed. Where the field vanishes
    /// (vr < [`STILL_SPEED`]) αr is 0, as [`Reference::heading`] says. `reference` is the
    /// field's own, before any slowing ([`Reference::slowed`] with g = 0 has no direction).
    #[inline]
    pub fn tracking(
        pose: Pose,
        heading_trig: (Real, Real),
        reference_position: Vec2,
        reference: &Reference,
    ) -> (Self, (Real, Real)) {
        let e = in_heading_frame(heading_trig, reference_position - pose.position());
        let vr = reference.speed;
        if vr < STILL_SPEED {
            let alpha_e = wrap_angle(-pose.heading);
            return (Self { x_e: e.x, y_e: e.y, alpha_e }, alpha_e.sin_cos());
        }
        let v = in_heading_frame(heading_trig, reference.velocity);
        let inv_vr = 1.0 / vr;
        (Self { x_e: e.x, y_e: e.y, alpha_e: angle_of(v) }, (v.y * inv_vr, v.x * inv_vr))
    }

    /// Position error ‖(xe, ye)‖ \[m\].
    pub fn distance(&self) -> Real {
        (self.x_e * self.x_e + self.y_e * self.y_e).sqrt()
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
/// κ = `kappa` \[s/m²\]; the paper's surface is [`PAPER_KAPPA`].
///
/// w = wr + ∂γ/∂vr·v̇r + ∂γ/∂ye·vr·sin αe + k2·sat(s2), then v = ye·w + vr·cos αe + k1·sat(s1).
/// With `exact_angular_law` the w line is divided by 1 + xe·∂γ/∂ye, the exact solution of
/// eq. (20) with the −xe·w term of eq. (16) that eq. (21) drops.
#[inline]
pub fn sliding_mode_law(e: TrackingError, r: &Reference, gains: &SlidingModeParams, kappa: Real) -> (Real, Real) {
    let (v, w, _) = sliding_mode_step(e, e.alpha_e.sin_cos(), r, gains, kappa);
    (v, w)
}

/// [`sliding_mode_law`] given (sin αe, cos αe), with the surfaces (s1, s2) it drove, as
/// [`surfaces`] gives them.
#[inline]
pub fn sliding_mode_step(
    e: TrackingError,
    (sin_alpha_e, cos_alpha_e): (Real, Real),
    r: &Reference,
    gains: &SlidingModeParams,
    kappa: Real,
) -> (Real, Real, (Real, Real)) {
    let vr = r.speed;
    let vy = kappa * vr * e.y_e;
    let gamma = atan(vy);
    let inv_denom = 1.0 / (1.0 + vy * vy);
    let dgamma_dvr = kappa * e.y_e * inv_denom;
    let dgamma_dye = kappa * vr * inv_denom;
    let s1 = e.x_e;
    let s2 = e.alpha_e + gamma;
    let mut w = r.turn_rate + dgamma_dvr * r.accel + dgamma_dye * vr * sin_alpha_e + gains.k2 * sat(s2, gains.phi2);
    if gains.exact_angular_law {
        w /= 1.0 + e.x_e * dgamma_dye;
    }
    let v = e.y_e * w + vr * cos_alpha_e + gains.k1 * sat(s1, gains.phi1);
    (v, w, (s1, s2))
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

/// The sliding surfaces of eq. (18): s1 = xe, s2 = αe + arctan(κ·vr·ye).
#[inline]
pub fn surfaces(e: TrackingError, r: &Reference, kappa: Real) -> (Real, Real) {
    (e.x_e, e.alpha_e + atan(kappa * r.speed * e.y_e))
}
