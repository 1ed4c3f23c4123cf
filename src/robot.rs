//! The differential-drive robot (Khepera II), eq. (1), and wheel saturation (SPEC §1).

use crate::math::{Pose, Real, wrap_angle};

/// Right and left wheel ground speeds (VR, VL) \[m/s\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelSpeeds {
    /// Right wheel speed VR \[m/s\].
    pub right: Real,
    /// Left wheel speed VL \[m/s\].
    pub left: Real,
}

impl WheelSpeeds {
    /// Both wheels stopped.
    pub const STOP: Self = Self { right: 0.0, left: 0.0 };

    /// Wheels from unicycle speeds, eq. (14)–(15): VR = v + L·w/2, VL = v − L·w/2.
    #[inline]
    pub fn from_unicycle(v: Real, w: Real, wheel_base: Real) -> Self {
        Self { right: v + 0.5 * wheel_base * w, left: v - 0.5 * wheel_base * w }
    }

    /// Unicycle speeds (v, w) of eq. (1): v = (VR + VL)/2, w = (VR − VL)/L.
    #[inline]
    pub fn to_unicycle(self, wheel_base: Real) -> (Real, Real) {
        (0.5 * (self.right + self.left), (self.right - self.left) / wheel_base)
    }

    /// Saturates both wheels to ±`max`; when one wheel exceeds the limit both are scaled by
    /// the same factor, so the commanded curvature (VR − VL)/(VR + VL) is kept (SPEC §1).
    /// A non-finite command becomes a stop.
    #[inline]
    pub fn saturate(self, max: Real) -> Self {
        if !(self.right.is_finite() && self.left.is_finite()) {
            return Self::STOP;
        }
        let peak = self.right.abs().max(self.left.abs());
        if peak <= max {
            return self;
        }
        let scale = max / peak;
        Self { right: self.right * scale, left: self.left * scale }
    }
}

/// Exact integration of eq. (1) over `dt` at constant wheel speeds (an arc, or a straight
/// line when VR = VL).
pub fn integrate_kinematics(pose: Pose, wheels: WheelSpeeds, wheel_base: Real, dt: Real) -> Pose {
    let (v, w) = wheels.to_unicycle(wheel_base);
    let dtheta = w * dt;
    let (dx, dy) = if dtheta.abs() < 1e-9 {
        let mid = pose.heading + 0.5 * dtheta;
        (v * dt * mid.cos(), v * dt * mid.sin())
    } else {
        let r = v / w;
        let h1 = pose.heading + dtheta;
        (r * (h1.sin() - pose.heading.sin()), -r * (h1.cos() - pose.heading.cos()))
    };
    Pose::new(pose.x + dx, pose.y + dy, wrap_angle(pose.heading + dtheta))
}
