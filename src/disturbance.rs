//! Disturbances and model mismatch between the controller and the plant (all off by default,
//! all seeded): wheel noise and bias, actuator lag, pose measurement noise. The wheel-base
//! mismatch is applied by the plants, the control period by the episode loop.

use crate::config::DisturbanceConfig;
use crate::math::{Pose, Real};
use crate::robot::WheelSpeeds;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// The per-run state of the disturbances: their RNG and the lagged wheel speeds.
#[derive(Debug, Clone)]
pub struct Disturbance {
    config: DisturbanceConfig,
    rng: ChaCha8Rng,
    spare: Option<Real>,
    lagged: WheelSpeeds,
}

impl Disturbance {
    /// The disturbances of `config`, their noise drawn from `seed`.
    pub fn new(config: &DisturbanceConfig, seed: u64) -> Self {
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
