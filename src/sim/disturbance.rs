//! Disturbances and model mismatch between the controller and the plant (all off by default,
//! all seeded): wheel noise and bias, actuator lag, pose measurement noise. The wheel-base
//! mismatch is applied by the plants, the control period by the episode loop.

use crate::math::{ParamError, check_positive, check_range};
use crate::math::{Pose, Real};
use crate::paper::robot::WheelSpeeds;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

/// Disturbances and model mismatch; every field 0 (or `None`) is off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct DisturbanceParams {
    /// Gaussian wheel noise, σ as a fraction of the command, drawn each physics step (accepted
    /// 0 to 10).
    pub wheel_noise: Real,
    /// Constant bias of the right wheel, as a fraction of its command (accepted −1 to 1: from a
    /// dead wheel to one twice as fast).
    pub wheel_bias: Real,
    /// The plant's wheel base is (1 + this) × the controller's (accepted −0.9 to 10).
    pub wheelbase_mismatch: Real,
    /// First-order actuator lag τ \[s\] (accepted 0 to 10).
    pub actuator_lag: Real,
    /// Gaussian noise on the measured position, σ \[m\] (accepted 0 to 10).
    pub pose_noise: Real,
    /// Control period \[s\] (accepted up to 10, a whole multiple of `plant.time_step`; `None` =
    /// every step).
    pub control_period: Option<Real>,
}

impl DisturbanceParams {
    /// Noise in [0, 10] (σ, a fraction), lag in [0, 10] s, pose noise in [0, 10] m, bias in
    /// [−1, 1], mismatch in [−0.9, 10], period in (0, 10] s (a multiple of the physics step:
    /// checked with the whole config).
    pub fn validate(&self) -> Result<(), ParamError> {
        // NOTE: ten times the largest levels the sweeps measure (docs/experiments.md); a bias
        // below −1 turns the right wheel backwards, a mismatch of −0.9 leaves the plant a
        // tenth of the controller's wheel base (at −1 none).
        check_range("disturbance.wheel_noise", self.wheel_noise, 0.0, 10.0)?;
        check_range("disturbance.actuator_lag", self.actuator_lag, 0.0, 10.0)?;
        check_range("disturbance.pose_noise", self.pose_noise, 0.0, 10.0)?;
        check_range("disturbance.wheel_bias", self.wheel_bias, -1.0, 1.0)?;
        check_range("disturbance.wheelbase_mismatch", self.wheelbase_mismatch, -0.9, 10.0)?;
        if let Some(period) = self.control_period {
            check_positive("disturbance.control_period", period)?;
            check_range("disturbance.control_period", period, 0.0, 10.0)?;
        }
        Ok(())
    }
}

/// The per-run state of the disturbances: their RNG and the lagged wheel speeds.
#[derive(Debug, Clone)]
pub struct Disturbance {
    config: DisturbanceParams,
    rng: ChaCha8Rng,
    spare: Option<Real>,
    lagged: WheelSpeeds,
}

impl Disturbance {
    /// The disturbances of `config`, their noise drawn from `seed`.
    pub fn new(config: &DisturbanceParams, seed: u64) -> Self {
        Self { config: config.clone(), rng: ChaCha8Rng::seed_from_u64(seed), spare: None, lagged: WheelSpeeds::STOP }
    }

    /// A standard normal deviate (Box–Muller on our own uniform mapping, so that a seed gives
    /// the same noise whatever the version of the `rand` crates).
    fn gaussian(&mut self) -> Real {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let uniform = |rng: &mut ChaCha8Rng| ((rng.next_u64() >> 11) as Real + 0.5) * (1.0 / (1u64 << 53) as Real);
        let (u1, u2) = (uniform(&mut self.rng), uniform(&mut self.rng));
        let radius = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(radius * s);
        radius * c
    }

    /// The pose the controller sees: the true pose plus Gaussian noise of σ = `pose_noise` on
    /// x and y (the heading is measured exactly).
    pub fn measure(&mut self, pose: Pose) -> Pose {
        let sigma = self.config.pose_noise;
        if sigma == 0.0 {
            return pose;
        }
        let (nx, ny) = (self.gaussian(), self.gaussian());
        Pose::new(pose.x + sigma * nx, pose.y + sigma * ny, pose.heading)
    }

    /// The wheel speeds the plant receives for `command` over one physics step `dt`: relative
    /// Gaussian noise (σ = `wheel_noise`), right-wheel bias, then first-order lag (τ =
    /// `actuator_lag`, exact discretisation).
    pub fn actuate(&mut self, command: WheelSpeeds, dt: Real) -> WheelSpeeds {
        let c = &self.config;
        let (sigma, bias, lag) = (c.wheel_noise, c.wheel_bias, c.actuator_lag);
        let mut wheels = command;
        if sigma > 0.0 {
            wheels.right *= 1.0 + sigma * self.gaussian();
            wheels.left *= 1.0 + sigma * self.gaussian();
        }
        wheels.right *= 1.0 + bias;
        if lag > 0.0 {
            let alpha = 1.0 - (-dt / lag).exp();
            self.lagged.right += alpha * (wheels.right - self.lagged.right);
            self.lagged.left += alpha * (wheels.left - self.lagged.left);
            wheels = self.lagged;
        }
        wheels
    }
}
