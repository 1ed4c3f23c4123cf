//! Plants the controller drives: the exact kinematics of eq. (1), or the rapier2d body.

pub mod far_pairs;
mod kinematic;
mod rapier;
mod region;

pub use kinematic::KinematicPlant;
pub use rapier::{BodyReading, ContactState, RapierPlant, RobotBody, empty_world};
pub use region::{FRAME_MIN, Interior, Regions};

use crate::math::{ParamError, Pose, Real, check_positive, check_range};
use crate::paper::robot::WheelSpeeds;
use serde::{Deserialize, Serialize};

/// The rapier2d plant's wheel model (SPEC §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantParams {
    /// Physics time step \[s\] (default 0.01, accepted 1e-5 to 0.1); the controller runs every
    /// step.
    pub time_step: Real,
    /// Robot mass \[kg\] (Khepera II: about 80 g, the default; accepted 1e-4 to 1e4).
    pub mass: Real,
    /// Motor limit on forward acceleration \[m/s²\] (default 5, accepted 1e-3 to 1e4).
    pub max_linear_accel: Real,
    /// Motor limit on angular acceleration \[rad/s²\] (default 200, accepted 1e-3 to 1e6).
    pub max_angular_accel: Real,
    /// Tyre grip: bound on the lateral acceleration that cancels slip \[m/s²\] (default 5,
    /// accepted 1e-3 to 1e4).
    pub max_lateral_accel: Real,
    /// rapier's length unit \[m\] (default 0.01, accepted 1e-6 to 10): its contact tolerances
    /// (allowed linear error 0.005 and prediction distance 0.02 length units) and its speed cap
    /// (400 length units per second) scale with it. The allowed error must stay below
    /// `selection.safety_margin` and the cap at or above `robot.wheel_speed_max`.
    pub length_unit: Real,
    /// rapier's continuous collision detection for the robot. Off by default: at the 0.3 m/s
    /// wheel limit a step moves 3 mm against bodies ≥ 9 cm across, and rapier's speculative
    /// contacts already stop it (tested at the 1 m/s hardware limit); CCD costs ~0.6 µs a step.
    pub ccd: bool,
    /// rapier's soft-CCD prediction distance for the robot \[m\] (default 0.01, accepted 0 to
    /// 1): contacts are predicted this far ahead, so that a step at the 1 m/s hardware limit
    /// (1 cm) cannot sink into an obstacle before the solver sees it.
    pub soft_ccd_distance: Real,
    /// Motor command resolution \[m/s\] (default 1e-4, accepted 0 to 1): wheel-speed
    /// corrections smaller than this are not applied (Khepera II's own speed unit is 8 mm/s).
    pub velocity_resolution: Real,
    /// Skip rapier's contact computation for a robot the certificate proves beyond the reach
    /// of any contact point ([`far_pairs`]): the same results, a faster step.
    pub skip_far_contacts: bool,
}

impl Default for PlantParams {
    fn default() -> Self {
        // NOTE: length_unit 0.01 m (a centimetre scene): rapier's default of 1 m would allow
        // 5 mm of contact error around a 35 mm robot.
        // NOTE: 5 m/s² reaches the 0.3 m/s wheel limit in 60 ms: the motors are never the
        // bottleneck of this controller, contacts still bound the forces.
        Self {
            time_step: 0.01,
            mass: 0.08,
            max_linear_accel: 5.0,
            max_angular_accel: 200.0,
            max_lateral_accel: 5.0,
            length_unit: 0.01,
            ccd: false,
            soft_ccd_distance: 0.01,
            velocity_resolution: 1e-4,
            skip_far_contacts: true,
        }
    }
}

impl PlantParams {
    /// Step in [1e-5, 0.1] s, mass in [1e-4, 1e4] kg, accelerations from 1e-3 to 1e4 m/s²
    /// (1e6 rad/s²), length unit in [1e-6, 10] m, soft-CCD distance in [0, 1] m, resolution
    /// in [0, 1] m/s. (The length unit's bounds by δ and the wheel limit are checked with the
    /// whole config.)
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("plant.time_step", self.time_step)?;
        // NOTE: bounds that keep a run finite: a 10 µs–0.1 s step.
        check_range("plant.time_step", self.time_step, 1e-5, 0.1)?;
        // NOTE: 0.1 g to 10 t: rapier's inertia ½·m·Rr² stays far from f64's underflow even at
        // a micrometre body, and the impulses m·Δv finite.
        check_range("plant.mass", self.mass, 1e-4, 1e4)?;
        // NOTE: from motors that take minutes to reach the wheel limit to a thousand g.
        check_range("plant.max_linear_accel", self.max_linear_accel, 1e-3, 1e4)?;
        check_range("plant.max_angular_accel", self.max_angular_accel, 1e-3, 1e6)?;
        check_range("plant.max_lateral_accel", self.max_lateral_accel, 1e-3, 1e4)?;
        // NOTE: rapier's length unit is the scale of the scene's objects: a micrometre to 10 m
        // (rapier's own default is 1 m). At 1e9 m its allowed error counts a pushed contact
        // 5e6 m away as touching (a collision at +13.7 mm clearance).
        check_range("plant.length_unit", self.length_unit, 1e-6, 10.0)?;
        check_range("plant.soft_ccd_distance", self.soft_ccd_distance, 0.0, 1.0)?;
        check_range("plant.velocity_resolution", self.velocity_resolution, 0.0, 1.0)
    }

    /// rapier's integration parameters at this step and length unit (its defaults otherwise,
    /// as [`empty_world`] sets them).
    fn rapier_parameters(&self) -> rapier2d_f64::dynamics::IntegrationParameters {
        rapier2d_f64::dynamics::IntegrationParameters {
            dt: self.time_step,
            length_unit: self.length_unit,
            ..Default::default()
        }
    }

    /// rapier's allowed linear error at this length unit \[m\]: a contact the solver pushed on
    /// within this gap counts as touching (a collision).
    pub fn contact_tolerance(&self) -> Real {
        self.rapier_parameters().allowed_linear_error()
    }

    /// rapier's cap on a body's speed at this length unit \[m/s\].
    pub fn speed_cap(&self) -> Real {
        self.rapier_parameters().max_linear_velocity()
    }
}

/// A simulated robot: it takes wheel commands for one fixed step and reports its pose.
pub trait Plant {
    /// The pose now.
    fn pose(&self) -> Pose;
    /// (sin, cos) of [`Plant::pose`]'s heading: a plant that integrates a rotation gives its
    /// own, so that the controller and the wheel model use what the body turned by.
    fn heading_trig(&self) -> (Real, Real) {
        self.pose().heading.sin_cos()
    }
    /// Advances one step of [`Plant::time_step`] with the commanded wheel speeds.
    fn step(&mut self, wheels: WheelSpeeds);
    /// [`Plant::step`] with [`Plant::heading_trig`] at hand (exactly those bits: the rapier
    /// plant's are its rotation, not the `sin_cos` of the heading), for a plant whose wheel
    /// model needs them.
    fn step_facing(&mut self, wheels: WheelSpeeds, heading_trig: (Real, Real)) {
        let _ = heading_trig;
        self.step(wheels);
    }
    /// The fixed step \[s\].
    fn time_step(&self) -> Real;
    /// Whether the plant's own contact model reports the robot touching an obstacle.
    fn in_contact(&self) -> bool {
        false
    }

    /// [`Plant::in_contact`] for the step just made, given `floor`, a lower bound of the
    /// robot's clearance over the whole step (the certificate's): a plant whose contacts need
    /// the robot within some distance of an obstacle answers `false` beyond it without looking.
    fn in_contact_given_clearance(&self, floor: Real) -> bool {
        let _ = floor;
        self.in_contact()
    }

    /// Hands the plant the robot's clearance at [`Plant::pose`] (the certificate's) for the
    /// next step only: a plant may skip contact work that cannot find anything there.
    fn set_clearance(&mut self, clearance: Real) {
        let _ = clearance;
    }

    /// How far the centre's path over the last step, from `from` to `to`, may leave the
    /// straight segment between them \[m\]; 0 for a plant that moves straight within a step
    /// (rapier integrates each step at constant velocity).
    fn bend(&self, from: Pose, to: Pose) -> Real {
        let _ = (from, to);
        0.0
    }
}
