//! Circular obstacles (§3.2: "the obstacle is considered as a circle").

use crate::math::{Real, Vec2, l1_norm};
use serde::{Deserialize, Serialize};

/// A circular obstacle: centre Cᵢ and radius Roᵢ \[m\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Centre x \[m\].
    #[serde(deserialize_with = "crate::math::finite_number")]
    pub x: Real,
    /// Centre y \[m\].
    #[serde(deserialize_with = "crate::math::finite_number")]
    pub y: Real,
    /// Radius Ro \[m\], > 0.
    #[serde(deserialize_with = "crate::math::positive_number")]
    pub radius: Real,
}

impl Obstacle {
    /// An obstacle at (x, y) with radius `radius`.
    pub const fn new(x: Real, y: Real, radius: Real) -> Self {
        Self { x, y, radius }
    }

    /// The centre Cᵢ.
    #[inline]
    pub fn centre(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    /// Convergence radius Rc = Rr + Ro + δ (§3.2).
    #[inline]
    pub fn convergence_radius(&self, body_radius: Real, safety_margin: Real) -> Real {
        body_radius + self.radius + safety_margin
    }
}

/// The largest |x| + |y| + Ro of `obstacles` plus `body_radius` (0 plus it for none): the
/// coordinate scale of a clearance between the robot and any of them, for
/// [`crate::math::rounding_allowance`].
pub fn clearance_scale(obstacles: &[Obstacle], body_radius: Real) -> Real {
    obstacles.iter().map(|o| l1_norm(o.centre()) + o.radius).fold(0.0, Real::max) + body_radius
}
