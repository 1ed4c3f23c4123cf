//! A control-barrier-function speed limit on the hybrid controller's output (our addition:
//! the paper has no such layer).
//!
//! NOTE: reactive avoidance alone lets the robot touch where circles overlap or the turn onto
//! the circle is late; the filter is what makes dense clutter collision-free. Measured effect:
//! see the ablation table in docs/extensions.md. Off: `extensions.safety_filter.enabled: false`.
//!
//! For a disc robot the clearance cᵢ to obstacle i changes only with the forward speed:
//! ċᵢ = −v·cos θᵢ, θᵢ the angle between the heading and the obstacle's centre. Keeping
//! ċᵢ ≥ −α·(cᵢ − ε) for every obstacle means v·cos θᵢ ≤ α·(cᵢ − ε): clearance decays at most
//! exponentially towards the floor ε and never crosses it. The turn rate is left alone, so a
//! blocked robot still turns in place.
//!
//! With actuators that follow the command through a first-order lag τ (v̇ₐ = (v − vₐ)/τ) the
//! commanded speed is not the speed the robot has, and the barrier above is one order short.
//! The filter then keeps the second-order barrier ψ = ċ + α·(c − ε) ≥ 0 with ψ̇ ≥ −ψ/τ.
//! With ċ = −vₐ·cos θ and d(cos θ)/dt = wₐ·sin θ − vₐ·sin²θ/d (sin θ signed, the obstacle to
//! the left positive; d the centre distance) this reads, for the command v,
//!
//! v·cos θ ≤ α·(c − ε) − τ·α·vₐ·cos θ − τ·vₐ·wₐ·sin θ + τ·vₐ²·sin²θ / d,
//!
//! vₐ and wₐ the speed and turn rate the actuators have (predicted by [`LagModel`] from the
//! commands sent). For τ → 0 it is the first-order barrier.

use crate::interface::SpatialGrid;
use crate::math::{
    ParamError, Real, Vec2, check_optional_range, check_range, distinct_of, first_copies, l1_norm, rounding_allowance,
};
use crate::paper::robot::WheelSpeeds;
use crate::scenario::Obstacle;
use crate::scenario::clearance_scale;
use serde::{Deserialize, Serialize};

/// Switch, floor ε and rate α.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SafetyFilterParams {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
    /// Clearance floor ε \[m\] (default 0.0005, accepted 0 to 10): the clearance never crosses it.
    pub floor: Real,
    /// Rate α \[1/s\] (default 5, accepted 1e-6 to 1e6): clearance may shrink at most at
    /// α·(c − ε); larger brakes later.
    pub rate: Real,
    /// Actuator time constant τ the filter accounts for \[s\] (accepted 0 to 10, as
    /// `disturbance.actuator_lag`): `None` (default) takes the
    /// configured `disturbance.actuator_lag` as known; `Some(0.0)` ignores any lag.
    pub actuator_lag: Option<Real>,
}

impl Default for SafetyFilterParams {
    fn default() -> Self {
        Self { enabled: true, floor: 0.0005, rate: 5.0, actuator_lag: None }
    }
}

impl SafetyFilterParams {
    /// ε in [0, 10] m, α in [1e-6, 1e6] 1/s, τ (when given) in [0, 10] s.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("extensions.safety_filter.floor", self.floor, 0.0, 10.0)?;
        check_range("extensions.safety_filter.rate", self.rate, 1e-6, 1e6)?;
        check_optional_range("extensions.safety_filter.actuator_lag", self.actuator_lag, 0.0, 10.0)
    }

    /// τ the filter accounts for, given the plant's configured lag.
    pub fn lag(&self, configured: Real) -> Real {
        self.actuator_lag.unwrap_or(configured)
    }
}

/// The forward speed and turn rate the actuators have, predicted from the commands sent
/// through the lag, x ← x + (1 − e^(−dt/τ))·(command − x) (exact for a command held over dt;
/// both wheels lag alike, so v and w do).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LagModel {
    tau: Real,
    speed: Real,
    turn_rate: Real,
}

impl LagModel {
    /// At rest, with time constant τ > 0.
    pub fn new(tau: Real) -> Self {
        Self { tau, speed: 0.0, turn_rate: 0.0 }
    }

    /// The predicted actuator speed vₐ \[m/s\] and turn rate wₐ \[rad/s\].
    pub fn actual(&self) -> (Real, Real) {
        (self.speed, self.turn_rate)
    }

    /// Advances the prediction by a command (v, w) held for `dt`.
    pub fn advance(&mut self, (v, w): (Real, Real), dt: Real) {
        let a = 1.0 - (-dt / self.tau).exp();
        self.speed += a * (v - self.speed);
        self.turn_rate += a * (w - self.turn_rate);
    }

    /// Back at rest (a new episode).
    pub fn reset(&mut self) {
        (self.speed, self.turn_rate) = (0.0, 0.0);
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
    lag: Real,
    top_speed: Real,
    wheel_base: Real,
    /// ε plus the look-ahead: a lower bound of the clearance of every obstacle the grid does
    /// not visit (each is farther than its reach).
    unvisited_clearance: Real,
    /// The largest |x| + |y| + r of an obstacle, plus Rr: the scale of [`rounding_allowance`].
    extent: Real,
}

impl SafetyFilter {
    /// A filter over `bodies` keeping the clearance above `floor` ε \[m\] with rate α \[1/s\],
    /// for actuators of lag τ = `lag` \[s\] (0: none); `top_speed` bounds how far ahead it must
    /// look.
    pub fn new(
        bodies: &[Obstacle],
        body_radius: Real,
        (floor, rate, lag): (Real, Real, Real),
        wheel_base: Real,
        top_speed: Real,
    ) -> Self {
        // Beyond Rr + Ro + ε + v_max·(1 + τα)/α an obstacle cannot bind the limit.
        let look = top_speed * (1.0 + lag * rate) / rate;
        let reaches: Vec<Real> = bodies.iter().map(|o| body_radius + o.radius + floor + look).collect();
        let centres: Vec<Vec2> = bodies.iter().map(Obstacle::centre).collect();
        // NOTE: first copies only (as in `ObstacleSet`'s grid): an exact copy of a body gives
        // the same bound and clearance, so it cannot move the minima, and a pile of n copies
        // would cost every step n of them.
        let first = first_copies(bodies.iter().map(|o| [o.x, o.y, o.radius]));
        Self {
            grid: SpatialGrid::over(&centres, &reaches, &distinct_of(&first)),
            bodies: bodies.to_vec(),
            body_radius,
            floor,
            rate,
            lag,
            top_speed,
            wheel_base,
            unvisited_clearance: floor + look,
            extent: clearance_scale(bodies, body_radius),
        }
    }

    /// The lag τ the filter accounts for \[s\] (0: none).
    pub fn lag(&self) -> Real {
        self.lag
    }

    /// Whether the filter leaves `wheels` unchanged for the robot at `position` when every
    /// obstacle's clearance is at least `clearance` (a lower bound): without a lag, each
    /// obstacle's bound on the forward speed is α·(cᵢ − ε)·dᵢ/(dᵢ·cos θᵢ) ≥ α·(cᵢ − ε), so
    /// none binds while α·(c − ε) ≥ |v|.
    #[inline]
    pub fn leaves_unchanged(&self, clearance: Real, position: Vec2, wheels: WheelSpeeds) -> bool {
        let v = wheels.to_unicycle(self.wheel_base).0;
        // Less a margin above the rounding of the clearances and of the bound.
        let clearance = clearance - rounding_allowance(l1_norm(position) + self.extent);
        self.lag == 0.0 && self.rate * (clearance - self.floor) >= v.abs() * (1.0 + 1e-9) + 1e-12
    }

    /// The wheel command for the robot at `position` facing `heading` (unit vector), its
    /// forward speed limited so that no obstacle's clearance approaches faster than α·(c − ε)
    /// (with a lag, the second-order barrier of the module doc, given the actuators' speed and
    /// turn rate `actual`; the command may then brake below zero, down to −v_max); the turn
    /// rate is unchanged.
    #[inline]
    pub fn apply(&self, position: Vec2, heading: Vec2, wheels: WheelSpeeds, actual: (Real, Real)) -> WheelSpeeds {
        self.apply_measured(position, heading, wheels, actual).0
    }

    /// [`SafetyFilter::apply`], with a lower bound of every obstacle's clearance at
    /// `position` when it measured them (it did not when the robot neither moves nor is
    /// moving): the obstacles it looked at, or the reach of its grid for the others.
    #[inline]
    pub fn apply_measured(
        &self,
        position: Vec2,
        heading: Vec2,
        wheels: WheelSpeeds,
        actual: (Real, Real),
    ) -> (WheelSpeeds, Option<Real>) {
        let (v, w) = wheels.to_unicycle(self.wheel_base);
        let (v_a, w_a) = actual;
        let lagged = self.lag > 0.0;
        let sign = if v != 0.0 {
            v.signum()
        } else if lagged && v_a != 0.0 {
            v_a.signum()
        } else {
            0.0
        };
        if sign == 0.0 {
            return (wheels, None);
        }
        let direction = heading * sign;
        let (ahead, turn) = (v_a * sign, w_a * sign);
        let mut limited = v * sign;
        let mut nearest = self.unvisited_clearance;
        self.grid.for_each_near(position, |i| {
            let o = &self.bodies[i];
            let rel = o.centre() - position;
            let distance = rel.norm();
            let clearance = distance - self.body_radius - o.radius;
            nearest = nearest.min(clearance);
            let towards = rel.dot(&direction);
            if towards <= 0.0 {
                return;
            }
            let cos = towards / distance;
            let bound = if lagged {
                let sin = crate::math::cross(direction, rel) / distance;
                let tau = self.lag;
                let numerator = self.rate * (clearance - self.floor) - tau * ahead * turn * sin
                    + tau * ahead * ahead * sin * sin / distance;
                numerator / cos - tau * self.rate * ahead
            } else {
                // v·cos θ ≤ α·(c − ε), cos θ = towards / distance.
                (self.rate * (clearance - self.floor)).max(0.0) * distance / towards
            };
            limited = limited.min(bound);
        });
        let limited = limited.max(-self.top_speed);
        let command =
            if limited >= v * sign { wheels } else { WheelSpeeds::from_unicycle(sign * limited, w, self.wheel_base) };
        (command, Some(nearest))
    }
}
