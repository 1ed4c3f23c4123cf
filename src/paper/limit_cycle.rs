//! The limit-cycle trajectory around an obstacle, eq. (7)–(9) (§4.2.1), in the dimensionless
//! form of SPEC §4.

use crate::math::{ParamError, Real, Vec2, check_optional_range, check_range, cross, in_heading_frame};
use serde::{Deserialize, Serialize};

/// The limit cycle in dimensionless form (SPEC §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LimitCycleParams {
    /// Cruise speed v_ref on the circle, and the cap on the reference speed \[m/s\] (default
    /// 0.10, accepted 1e-6 to 10); faster orbits leave less time to converge onto the circle.
    pub cruise_speed: Real,
    /// Angular rate ω0 \[rad/s\] (accepted 1e-6 to 1e3); `None` (default) means ω0 = v_ref / Rc
    /// for each obstacle, so that every orbit runs at v_ref.
    pub omega0: Option<Real>,
}

impl Default for LimitCycleParams {
    fn default() -> Self {
        Self { cruise_speed: 0.10, omega0: None }
    }
}

impl LimitCycleParams {
    /// v_ref in [1e-6, 10] m/s (the range of `robot.wheel_speed_max`), ω0 (when given) in
    /// [1e-6, 1e3] rad/s.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("limit_cycle.cruise_speed", self.cruise_speed, 1e-6, 10.0)?;
        check_optional_range("limit_cycle.omega0", self.omega0, 1e-6, 1e3)
    }
}

/// Direction of travel on the limit cycle, the scalar a of eq. (8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// a = 1.
    Clockwise,
    /// a = −1.
    CounterClockwise,
}

impl Direction {
    /// The scalar a of eq. (7)–(8).
    #[inline]
    pub fn a(self) -> Real {
        match self {
            Direction::Clockwise => 1.0,
            Direction::CounterClockwise => -1.0,
        }
    }

    /// The other direction.
    pub fn reversed(self) -> Self {
        match self {
            Direction::Clockwise => Direction::CounterClockwise,
            Direction::CounterClockwise => Direction::Clockwise,
        }
    }

    /// `"cw"` or `"ccw"`.
    pub fn label(self) -> &'static str {
        match self {
            Direction::Clockwise => "cw",
            Direction::CounterClockwise => "ccw",
        }
    }
}

/// Robot position (xro, yro) in the obstacle frame S of eq. (9): origin Cᵢ, X axis from Cᵢ
/// towards the target (angle β), Y axis by the trigonometric convention.
#[inline]
pub fn obstacle_frame(robot: Vec2, centre: Vec2, target: Vec2) -> Vec2 {
    let axis = target - centre;
    let beta = axis.y.atan2(axis.x);
    in_heading_frame(beta.sin_cos(), robot - centre)
}

/// The direction rule of eq. (8)–(9): yro ≥ 0 → clockwise, otherwise counter-clockwise.
///
/// # Example
/// ```
/// use hybridnav::paper::limit_cycle::{choose_direction, Direction};
/// use hybridnav::math::Vec2;
/// // Target to the east of the obstacle, robot west of it and slightly north: clockwise.
/// let d = choose_direction(Vec2::new(-1.0, 0.1), Vec2::zeros(), Vec2::new(1.0, 0.0));
/// assert_eq!(d, Direction::Clockwise);
/// ```
pub fn choose_direction(robot: Vec2, centre: Vec2, target: Vec2) -> Direction {
    if obstacle_frame(robot, centre, target).y >= 0.0 { Direction::Clockwise } else { Direction::CounterClockwise }
}

/// Below this reference speed \[m/s\] the field has no direction: αr is taken as 0, and wr and
/// v̇r as 0.
pub const STILL_SPEED: Real = 1e-12;

/// The reference the field gives at one point: eq. (10)–(12) plus v̇r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Reference velocity (ẋr, ẏr) \[m/s\], capped in magnitude at the cruise speed.
    pub velocity: Vec2,
    /// vr = ‖(ẋr, ẏr)‖, eq. (10) \[m/s\].
    pub speed: Real,
    /// wr = α̇r along the motion, eq. (11) \[rad/s\].
    pub turn_rate: Real,
    /// v̇r along the motion \[m/s²\].
    pub accel: Real,
}

impl Reference {
    /// αr = atan2(ẏr, ẋr), eq. (12) \[rad\]; 0 where the field vanishes (vr < [`STILL_SPEED`]). The control step
    /// takes αe from the velocity itself ([`crate::paper::sliding_mode::TrackingError::tracking`]).
    pub fn heading(&self) -> Real {
        if self.speed < STILL_SPEED { 0.0 } else { crate::math::atan2(self.velocity.y, self.velocity.x) }
    }

    /// The same path run at `g` times the speed, g changing at `g_rate` \[1/s\]: velocity, vr
    /// and wr scale by g (the curvature is the path's), and the speed g·vr changes at
    /// d(g·vr)/dt = ġ·vr + g²·v̇r (v̇r is taken along the motion, which now runs g times as fast).
    #[inline]
    pub fn slowed(self, g: Real, g_rate: Real) -> Self {
        Self {
            velocity: self.velocity * g,
            speed: self.speed * g,
            turn_rate: self.turn_rate * g,
            accel: g_rate * self.speed + g * g * self.accel,
        }
    }
}

/// One limit cycle: centre, radius Rc, direction a, rate ω0 and speed cap v_ref.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitCycle {
    /// Obstacle centre Cᵢ.
    pub centre: Vec2,
    /// Convergence radius Rc \[m\].
    pub radius: Real,
    /// Direction of travel.
    pub direction: Direction,
    /// ω0 \[rad/s\].
    pub omega0: Real,
    /// Cap on the reference speed v_ref \[m/s\].
    pub speed_cap: Real,
}

impl LimitCycle {
    /// The cycle of radius Rc = `radius` around `centre` in `direction`, with ω0 and v_ref
    /// from `params`.
    pub fn new(centre: Vec2, radius: Real, direction: Direction, params: &LimitCycleParams) -> Self {
        let omega0 = params.omega0.unwrap_or(params.cruise_speed / radius);
        Self { centre, radius, direction, omega0, speed_cap: params.cruise_speed }
    }

    /// The raw field of eq. (7) in the dimensionless form of SPEC §4, in world units:
    /// with u = xr/Rc, v = yr/Rc, (ẋr, ẏr) = ω0·Rc·(a·v + u(1 − u² − v²), −a·u + v(1 − u² − v²)).
    #[inline]
    pub fn field(&self, p: Vec2) -> Vec2 {
        let (q, k) = self.scaled(p, 1.0 / self.radius);
        self.field_at(q, k)
    }

    /// q = (p − Cᵢ)/Rc and k = 1 − |q|², the field's dimensionless state at `p`, given
    /// `inv_radius` = 1/Rc (one division for the several points of a step).
    #[inline]
    fn scaled(&self, p: Vec2, inv_radius: Real) -> (Vec2, Real) {
        let q = (p - self.centre) * inv_radius;
        (q, 1.0 - q.norm_squared())
    }

    /// [`LimitCycle::field`] from [`LimitCycle::scaled`]'s (q, k).
    #[inline]
    fn field_at(&self, q: Vec2, k: Real) -> Vec2 {
        let a = self.direction.a();
        Vec2::new(a * q.y + q.x * k, -a * q.x + q.y * k) * (self.omega0 * self.radius)
    }

    /// The velocity the virtual target moves with: the field, its speed capped at v_ref.
    // NOTE: the cap is our engineering (SPEC §4): far outside the circle eq. (7) grows as r³.
    #[inline]
    pub fn capped_field(&self, p: Vec2) -> Vec2 {
        self.capped_field_with(p, 1.0 / self.radius)
    }

    /// [`LimitCycle::capped_field`] given 1/Rc.
    #[inline]
    fn capped_field_with(&self, p: Vec2, inv_radius: Real) -> Vec2 {
        let (q, k) = self.scaled(p, inv_radius);
        let f = self.field_at(q, k);
        let speed = f.norm();
        // The reference's bits: the same reciprocal (`advance_from` takes its velocity as k1).
        if speed > self.speed_cap { f * (self.speed_cap * (1.0 / speed)) } else { f }
    }

    /// The reference at `p`: eq. (10)–(12) on the capped field, with wr = α̇r and v̇r taken
    /// analytically along the motion (d/dt F = ω0·J(q)·ṗ, J the field's Jacobian).
    #[inline]
    pub fn reference(&self, p: Vec2) -> Reference {
        let a = self.direction.a();
        let (q, k) = self.scaled(p, 1.0 / self.radius);
        let f = self.field_at(q, k);
        let raw_speed = f.norm();
        let capped = raw_speed > self.speed_cap;
        let inv_speed = 1.0 / raw_speed;
        let velocity = if capped { f * (self.speed_cap * inv_speed) } else { f };
        let speed = if capped { velocity.norm() } else { raw_speed };
        if raw_speed < STILL_SPEED {
            return Reference { velocity, speed, turn_rate: 0.0, accel: 0.0 };
        }
        let j11 = k - 2.0 * q.x * q.x;
        let j12 = a - 2.0 * q.x * q.y;
        let j21 = -a - 2.0 * q.x * q.y;
        let j22 = k - 2.0 * q.y * q.y;
        let df = Vec2::new(j11 * velocity.x + j12 * velocity.y, j21 * velocity.x + j22 * velocity.y) * self.omega0;
        let turn_rate = cross(f, df) * (inv_speed * inv_speed);
        let accel = if capped { 0.0 } else { f.dot(&df) * inv_speed };
        Reference { velocity, speed, turn_rate, accel }
    }

    /// One RK4 step of the virtual target along the capped field.
    #[inline]
    pub fn advance(&self, p: Vec2, dt: Real) -> Vec2 {
        self.advance_from(p, self.capped_field(p), dt)
    }

    /// [`LimitCycle::advance`] with the capped field at `p` given: `k1` is
    /// [`LimitCycle::reference`]'s velocity there (the same bits), so a step that took the
    /// reference evaluates the field three times, not four.
    #[inline]
    pub fn advance_from(&self, p: Vec2, k1: Vec2, dt: Real) -> Vec2 {
        let inv_radius = 1.0 / self.radius;
        let k2 = self.capped_field_with(p + k1 * (0.5 * dt), inv_radius);
        let k3 = self.capped_field_with(p + k2 * (0.5 * dt), inv_radius);
        let k4 = self.capped_field_with(p + k3 * dt, inv_radius);
        p + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)
    }
}
