//! The differential-drive robot (Khepera II), eq. (1), and wheel saturation (SPEC §1).

use crate::math::{ParamError, Pose, Real, check_range, wrap_angle};
use serde::{Deserialize, Serialize};

/// Khepera II geometry and wheel limits (SPEC §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotParams {
    /// Body radius Rr \[m\] (default 0.035, accepted 1e-6 to 10); enters every Rc = Rr + Ro + δ.
    pub body_radius: Real,
    /// Wheel base L of eq. (1) \[m\] (default 0.053, accepted 1e-6 to 10); larger turns slower
    /// for the same wheels.
    pub wheel_base: Real,
    /// Wheel radius \[m\] (default 0.008, accepted 1e-6 to 10; informative, wheel speeds are
    /// ground speeds).
    pub wheel_radius: Real,
    /// Operating wheel speed limit \[m/s\] (default 0.30, accepted 1e-6 to 10); both wheels
    /// scale together when one exceeds it.
    pub wheel_speed_max: Real,
    /// Navigation speed scale v_nav \[m/s\] (default 0.20, accepted 1e-6 to 10): the value of
    /// the consequent VL.
    pub nav_speed: Real,
}

impl Default for RobotParams {
    fn default() -> Self {
        // NOTE: Khepera II datasheet values; published figures differ by a few mm.
        Self { body_radius: 0.035, wheel_base: 0.053, wheel_radius: 0.008, wheel_speed_max: 0.30, nav_speed: 0.20 }
    }
}

impl RobotParams {
    /// Every length in [1e-6, 10] m, every speed in [1e-6, 10] m/s.
    pub fn validate(&self) -> Result<(), ParamError> {
        // NOTE: a micrometre to 10 m (a robot 20 m across, BARN worlds scaled to it stay within
        // the maps' 1e6 m extent) and up to 10 m/s (ten times the Khepera II's hardware limit):
        // beyond them the body dwarfs any map, and a wheel base of 1e-300 m makes the turn rate
        // (VR − VL)/L overflow.
        for (field, value) in [
            ("robot.body_radius", self.body_radius),
            ("robot.wheel_base", self.wheel_base),
            ("robot.wheel_radius", self.wheel_radius),
            ("robot.wheel_speed_max", self.wheel_speed_max),
            ("robot.nav_speed", self.nav_speed),
        ] {
            check_range(field, value, 1e-6, 10.0)?;
        }
        Ok(())
    }
}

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
    ///
    /// # Example
    /// ```
    /// use hybridnav::paper::robot::WheelSpeeds;
    /// // Spinning at 2 rad/s with L = 0.053 m: wheels at ±0.053 m/s.
    /// let w = WheelSpeeds::from_unicycle(0.0, 2.0, 0.053);
    /// assert!((w.right - 0.053).abs() < 1e-12 && (w.left + 0.053).abs() < 1e-12);
    /// ```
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
