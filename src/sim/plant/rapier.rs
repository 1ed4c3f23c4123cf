//! The rapier2d plant (SPEC §6): a dynamic ball driven by a wheel model among fixed balls.

use super::Plant;
use crate::config::Config;
use crate::math::glam_boundary::{from_glam, to_glam};
use crate::math::{Pose, Real, Vec2};
use crate::paper::robot::WheelSpeeds;
use crate::scenario::Obstacle;
use rapier2d_f64::prelude::*;

/// The robot as a rapier dynamic body: each step the wheel model applies bounded impulses
/// that drive the body-frame forward speed towards v = (VR + VL)/2 and the turn rate towards
/// w = (VR − VL)/L (motor limits), and a bounded lateral impulse that cancels slip (grip).
/// Contacts with the fixed obstacle balls are rapier's own.
pub struct RapierPlant {
    world: PhysicsWorld,
    robot: RigidBodyHandle,
    robot_collider: ColliderHandle,
    mass: Real,
    inertia: Real,
    wheel_base: Real,
    max_dv: Real,
    max_dw: Real,
    max_dlat: Real,
    contact_tolerance: Real,
    velocity_resolution: Real,
    actuated: bool,
}

impl RapierPlant {
    /// A world without gravity holding the robot at `start` and `obstacles` as fixed balls.
    pub fn new(config: &Config, start: Pose, obstacles: &[Obstacle]) -> Self {
        let p = &config.plant;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        world.integration_parameters.dt = p.time_step;
        world.integration_parameters.length_unit = p.length_unit;
        for o in obstacles {
            let collider =
                ColliderBuilder::ball(o.radius).translation(to_glam(o.centre())).friction(0.0).restitution(0.0);
            let _ = world.insert_collider(collider, None);
        }
        let rr = config.robot.body_radius;
        let body = RigidBodyBuilder::dynamic()
            .translation(to_glam(start.position()))
            .rotation(start.heading)
            .can_sleep(false)
            .ccd_enabled(p.ccd)
            .soft_ccd_prediction(p.soft_ccd_distance);
        let collider = ColliderBuilder::ball(rr).mass(p.mass).friction(0.0).restitution(0.0);
        let (robot, robot_collider) = world.insert(body, collider);
        let contact_tolerance = world.integration_parameters.allowed_linear_error();
        Self {
            contact_tolerance,
            velocity_resolution: p.velocity_resolution,
            actuated: false,
            world,
            robot,
            robot_collider,
            mass: p.mass,
            // NOTE: solid disc, I = ½·m·Rr².
            inertia: 0.5 * p.mass * rr * rr,
            wheel_base: config.plant_wheel_base(),
            max_dv: p.max_linear_accel * p.time_step,
            max_dw: p.max_angular_accel * p.time_step,
            max_dlat: p.max_lateral_accel * p.time_step,
        }
    }

    /// Whether the last step's wheel model changed the body's velocity (false when every
    /// correction was below the motor resolution).
    pub fn actuated_last_step(&self) -> bool {
        self.actuated
    }

    /// The body's linear velocity \[m/s\] and turn rate \[rad/s\].
    pub fn velocity(&self) -> (Vec2, Real) {
        let body = &self.world.bodies[self.robot];
        (from_glam(body.linvel()), body.angvel())
    }

    /// rapier's contact tolerance (its allowed linear error) \[m\]: a contact the solver pushed
    /// on within this gap counts as touching.
    pub fn contact_tolerance(&self) -> Real {
        self.contact_tolerance
    }

    /// The deepest penetration rapier's soft contacts let through \[m\]: its prediction distance
    /// (0.2 mm at the default length unit). Measured worst over 400 random drives at the wheel
    /// limit among random obstacles: 0.11 mm.
    pub fn penetration_tolerance(&self) -> Real {
        self.world.integration_parameters.prediction_distance()
    }

    /// The deepest contact distance of the robot's touching contacts in rapier's last step
    /// (negative = penetration); `None` when there are none. A contact touches when it is at
    /// or inside the surface, or when the solver pushed along it (impulse > 0) within rapier's
    /// contact tolerance (its allowed linear error); speculative contacts farther away are
    /// not collisions.
    pub fn deepest_contact(&self) -> Option<Real> {
        self.world
            .contact_pairs_with(self.robot_collider)
            .flat_map(|pair| pair.manifolds())
            .flat_map(|m| m.points.iter())
            .filter(|c| c.dist <= 0.0 || (c.data.impulse > 0.0 && c.dist <= self.contact_tolerance))
            .map(|c| c.dist)
            .reduce(Real::min)
    }
}

impl Plant for RapierPlant {
    fn pose(&self) -> Pose {
        let body = &self.world.bodies[self.robot];
        let t = from_glam(body.translation());
        Pose::new(t.x, t.y, body.rotation().angle())
    }

    fn step(&mut self, wheels: WheelSpeeds) {
        let (v_cmd, w_cmd) = wheels.to_unicycle(self.wheel_base);
        let body = &self.world.bodies[self.robot];
        let heading = body.rotation().angle();
        let forward = Vec2::new(heading.cos(), heading.sin());
        let lateral = Vec2::new(-forward.y, forward.x);
        let linvel = from_glam(body.linvel());
        let dv = (v_cmd - linvel.dot(&forward)).clamp(-self.max_dv, self.max_dv);
        let dlat = (-linvel.dot(&lateral)).clamp(-self.max_dlat, self.max_dlat);
        let dw = (w_cmd - body.angvel()).clamp(-self.max_dw, self.max_dw);
        // NOTE: changes below the motor resolution are not sent. Besides modelling the drive's
        // finite resolution, this skips rapier's user-modification path (islands update and
        // broad-phase refit, about 1 µs a step) while the robot cruises unchanged.
        let resolution = self.velocity_resolution;
        self.actuated = dv.abs() > resolution || dlat.abs() > resolution || (dw * self.wheel_base).abs() > resolution;
        if self.actuated {
            let body = &mut self.world.bodies[self.robot];
            body.apply_impulse(to_glam((forward * dv + lateral * dlat) * self.mass), true);
            body.apply_torque_impulse(self.inertia * dw, true);
        }
        self.world.step();
    }

    fn time_step(&self) -> Real {
        self.world.integration_parameters.dt
    }

    fn in_contact(&self) -> bool {
        self.deepest_contact().is_some()
    }
}
