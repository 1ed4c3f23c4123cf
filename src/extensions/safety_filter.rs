//! A control-barrier-function speed limit on the hybrid controller's output (our addition:
//! the paper has no such layer).
//!
//! NOTE: reactive avoidance alone lets the robot touch where circles overlap or the turn onto
//! the circle is late; the filter is what makes dense clutter collision-free. Measured effect:
//! see the ablation table in the README. Off: `extensions.safety_filter.enabled: false`.
//!
//! For a disc robot the clearance cᵢ to obstacle i changes only with the forward speed:
//! ċᵢ = −v·cos θᵢ, θᵢ the angle between the heading and the obstacle's centre. Keeping
//! ċᵢ ≥ −α·(cᵢ − ε) for every obstacle means v·cos θᵢ ≤ α·(cᵢ − ε): clearance decays at most
//! exponentially towards the floor ε and never crosses it. The turn rate is left alone, so a
//! blocked robot still turns in place.

use crate::controller::SpatialGrid;
use crate::math::{ParamError, Real, Vec2, check_non_negative, check_positive};
use crate::paper::robot::WheelSpeeds;
use crate::scenario::Obstacle;
use serde::{Deserialize, Serialize};

/// Switch, floor ε and rate α.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SafetyFilterParams {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
    /// Clearance floor ε \[m\] (default 0.0005): the clearance never crosses it.
    pub floor: Real,
    /// Rate α \[1/s\] (default 5): clearance may shrink at most at α·(c − ε); larger brakes later.
    pub rate: Real,
}

impl Default for SafetyFilterParams {
    fn default() -> Self {
        Self { enabled: true, floor: 0.0005, rate: 5.0 }
    }
}

impl SafetyFilterParams {
    /// ε finite and ≥ 0, α finite and > 0.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_non_negative("extensions.safety_filter.floor", self.floor)?;
        check_positive("extensions.safety_filter.rate", self.rate)
    }
}

/// The filter's parameters and the map's obstacle bodies.
#[derive(Debug, Clone)]
pub struct SafetyFilter {
    bodies: Vec<Obstacle>,
    grid: SpatialGrid,
    body_radius: Real,
    floor: Real,
    rate: Real,
    wheel_base: Real,
}

impl SafetyFilter {
    /// A filter over `bodies` keeping the clearance above `floor` ε \[m\] with rate α \[1/s\];
    /// `top_speed` bounds how far ahead it must look.
    pub fn new(
        bodies: &[Obstacle],
        body_radius: Real,
        floor: Real,
        rate: Real,
        wheel_base: Real,
        top_speed: Real,
    ) -> Self {
        // Beyond Rr + Ro + ε + v_max/α an obstacle cannot bind the limit (α·(c − ε) ≥ v_max).
        let reaches: Vec<Real> = bodies.iter().map(|o| body_radius + o.radius + floor + top_speed / rate).collect();
        let centres: Vec<Vec2> = bodies.iter().map(Obstacle::centre).collect();
        Self {
            grid: SpatialGrid::new(&centres, &reaches),
            bodies: bodies.to_vec(),
            body_radius,
            floor,
            rate,
            wheel_base,
        }
    }

    /// The wheel command for the robot at `position` facing `heading` (unit vector), its
    /// forward speed limited so that no obstacle's clearance approaches faster than α·(c − ε);
    /// the turn rate is unchanged.
    #[inline]
    pub fn apply(&self, position: Vec2, heading: Vec2, wheels: WheelSpeeds) -> WheelSpeeds {
        let (v, w) = wheels.to_unicycle(self.wheel_base);
        if v == 0.0 {
            return wheels;
        }
        let direction = heading * v.signum();
        let mut limited = v.abs();
        self.grid.for_each_near(position, |i| {
            let o = &self.bodies[i];
            let rel = o.centre() - position;
            let towards = rel.dot(&direction);
            if towards <= 0.0 {
                return;
            }
            let distance = rel.norm();
            let clearance = distance - self.body_radius - o.radius;
            // v·cos θ ≤ α·(c − ε), cos θ = towards / distance.
            limited = limited.min((self.rate * (clearance - self.floor)).max(0.0) * distance / towards);
        });
        if limited >= v.abs() { wheels } else { WheelSpeeds::from_unicycle(v.signum() * limited, w, self.wheel_base) }
    }
}
