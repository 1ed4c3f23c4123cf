//! A control-barrier-function speed limit on the hybrid controller's output (our addition:
//! the paper has no such layer).
//!
//! For a disc robot the clearance cᵢ to obstacle i changes only with the forward speed:
//! ċᵢ = −v·cos θᵢ, θᵢ the angle between the heading and the obstacle's centre. Keeping
//! ċᵢ ≥ −α·(cᵢ − ε) for every obstacle means v·cos θᵢ ≤ α·(cᵢ − ε): clearance decays at most
//! exponentially towards the floor ε and never crosses it. The turn rate is left alone, so a
//! blocked robot still turns in place.

use crate::math::{Real, Vec2};
use crate::obstacle::Obstacle;
use crate::robot::WheelSpeeds;
use crate::spatial_grid::SpatialGrid;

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
        let largest = bodies.iter().map(|o| o.radius).fold(0.0, Real::max);
        let reach = body_radius + largest + floor + top_speed / rate;
        let centres: Vec<Vec2> = bodies.iter().map(Obstacle::centre).collect();
        Self { grid: SpatialGrid::new(&centres, reach), bodies: bodies.to_vec(), body_radius, floor, rate, wheel_base }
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
