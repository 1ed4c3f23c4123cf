//! Scalar, vector and pose types, angle wrapping, and the one place where the controller's
//! nalgebra types meet rapier/parry's glam types.

use serde::{Deserialize, Serialize};

/// The scalar type of the whole crate (rapier2d-f64 and parry2d-f64 use the same).
pub type Real = f64;

/// A 2-D vector or point in the world frame \[m\].
pub type Vec2 = nalgebra::Vector2<Real>;

/// Wraps an angle to (−π, π] (SPEC: all angles are wrapped to this interval).
///
/// # Example
/// ```
/// use hybridnav::math::wrap_angle;
/// use std::f64::consts::PI;
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// assert_eq!(wrap_angle(-PI), PI);
/// ```
#[inline]
pub fn wrap_angle(angle: Real) -> Real {
    use std::f64::consts::{PI, TAU};
    if angle > -PI && angle <= PI {
        return angle;
    }
    let wrapped = (angle + PI).rem_euclid(TAU) - PI;
    if wrapped <= -PI { wrapped + TAU } else { wrapped }
}

/// Robot pose p = (x, y, α) of eq. (1): position \[m\] and heading α \[rad\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// x \[m\].
    #[serde(deserialize_with = "crate::map::finite")]
    pub x: Real,
    /// y \[m\].
    #[serde(deserialize_with = "crate::map::finite")]
    pub y: Real,
    /// Heading α \[rad\], counter-clockwise from the world X axis.
    #[serde(deserialize_with = "crate::map::finite")]
    pub heading: Real,
}

impl Pose {
    /// A pose from its three coordinates.
    pub const fn new(x: Real, y: Real, heading: Real) -> Self {
        Self { x, y, heading }
    }

    /// The position (x, y).
    #[inline]
    pub fn position(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    /// Whether all three coordinates are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.heading.is_finite()
    }
}

/// Cross product z-component a × b.
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> Real {
    a.x * b.y - a.y * b.x
}

/// The glam boundary: every conversion between the controller's nalgebra vectors and
/// rapier/parry's glam vectors goes through these two functions.
pub mod glam_boundary {
    use super::Vec2;
    use rapier2d_f64::math::Vector as GlamVec2;

    /// nalgebra → glam.
    #[inline]
    pub fn to_glam(v: Vec2) -> GlamVec2 {
        GlamVec2::new(v.x, v.y)
    }

    /// glam → nalgebra.
    #[inline]
    pub fn from_glam(v: GlamVec2) -> Vec2 {
        Vec2::new(v.x, v.y)
    }
}
