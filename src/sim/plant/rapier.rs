//! The rapier2d plant (SPEC §6): a dynamic ball driven by a wheel model among fixed balls.

use super::Plant;
use super::far_pairs;
use super::region::Regions;
use crate::math::glam_boundary::{from_glam, to_glam};
use crate::math::{Pose, Real, Vec2, distinct_of, first_copies};
use crate::paper::robot::WheelSpeeds;
use crate::scenario::Obstacle;
use crate::sim::SimParams;
use rapier2d_f64::prelude::*;

/// The robot as a rapier dynamic body in a world it may share with other robots, each in its
/// own [`Regions`] region: each step the wheel model applies bounded impulses that drive the
/// body-frame forward speed towards v = (VR + VL)/2 and the turn rate towards
/// w = (VR − VL)/L (motor limits), and a bounded lateral impulse that cancels slip (grip).
/// Contacts with the fixed obstacle balls are rapier's own. Poses are in map coordinates.
#[derive(Debug)]
pub struct RobotBody {
    robot: RigidBodyHandle,
    robot_collider: ColliderHandle,
    obstacles: Option<ColliderHandle>,
    offset: Vec2,
    mass: Real,
    inertia: Real,
    wheel_base: Real,
    max_dv: Real,
    max_dw: Real,
    max_dlat: Real,
    velocity_resolution: Real,
    skip_far_contacts: bool,
    /// Beyond this clearance over a step rapier made no contact point \[m\]: see
    /// [`RobotBody::contacts_given_clearance`].
    contact_reach: Real,
}

/// A world without gravity at the configured step and length unit, holding nothing.
pub fn empty_world<'c>(config: impl Into<SimParams<'c>>) -> PhysicsWorld {
    let config: SimParams = config.into();
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = config.plant.time_step;
    world.integration_parameters.length_unit = config.plant.length_unit;
    // NOTE: no incremental BVH optimisation in the broad phase. A world holds two leaves per
    // map (the robot, its obstacles' compound), so a robot moving every step makes rapier
    // treat each step as a bulk change and rebuild subtrees every step; a tree of a few
    // dozen leaves needs no optimising. It only finds pairs: the results are the same.
    world.broad_phase = BroadPhaseBvh::with_optimization_strategy(BvhOptimizationStrategy::None);
    // NOTE: each leaf's fattened box keeps 2.5 mm of slack (a quarter of the 1 cm length unit,
    // the most rapier's adaptive margin gives) instead of 0.4 mm (4 % of it), so a robot
    // travelling a few millimetres a step moves its leaf every few steps instead of every
    // step, and the broad phase refits less. A robot's pair with its map's compound may
    // appear a few millimetres earlier and vanish later, but it exists whenever a contact
    // point can (the compound's box holds every obstacle), so the results are the same, bit
    // for bit.
    world.broad_phase.adaptive_change_detection_margin = true;
    world
}

impl RobotBody {
    /// Inserts the robot at `start` and `obstacles` as fixed balls into `world`, shifted by
    /// `offset` (from [`Regions::offset`]).
    pub fn insert<'c>(
        world: &mut PhysicsWorld,
        config: impl Into<SimParams<'c>>,
        start: Pose,
        obstacles: &[Obstacle],
        offset: Vec2,
    ) -> Self {
        let config: SimParams = config.into();
        let p = &config.plant;
        // NOTE: one compound collider holds the map's obstacles: the broad phase then keeps
        // two leaves per map instead of one per obstacle, and its per-step refit, which walks
        // every leaf of a shared world, costs what the robots cost.
        // NOTE: first copies only: an exact copy of a ball is the same solid, and n copies in
        // one place gave the narrow phase n manifolds to make and the solver n constraints
        // for one contact. Without copies, the same compound.
        let obstacles = (!obstacles.is_empty()).then(|| {
            let balls = distinct_of(&first_copies(obstacles.iter().map(|o| [o.x, o.y, o.radius])))
                .into_iter()
                .map(|i| &obstacles[i as usize])
                .map(|o| (rapier2d_f64::math::Pose::from_translation(to_glam(o.centre())), SharedShape::ball(o.radius)))
                .collect();
            let collider = ColliderBuilder::compound(balls).translation(to_glam(offset)).friction(0.0).restitution(0.0);
            world.insert_collider(collider, None)
        });
        let rr = config.robot.body_radius;
        let body = RigidBodyBuilder::dynamic()
            .translation(to_glam(start.position() + offset))
            .rotation(start.heading)
            .can_sleep(false)
            .ccd_enabled(p.ccd)
            .soft_ccd_prediction(p.soft_ccd_distance);
        let collider = ColliderBuilder::ball(rr).mass(p.mass).friction(0.0).restitution(0.0);
        let (robot, robot_collider) = world.insert(body, collider);
        // NOTE: rapier's narrow phase runs once a step, before the solve (no CCD substeps:
        // `max_ccd_substeps` ≤ 1), and makes contact points only within its effective
        // prediction distance, max(prediction distance, dt·|v|) with v clamped to the soft-CCD
        // distance per step (colliders without contact skin, no soft bodies, fixed
        // obstacles); a recycled pair keeps its points while the pose drifts up to the
        // recycle distance. The allowance covers the rounding of world against map
        // coordinates many times over.
        let params = &world.integration_parameters;
        debug_assert!(params.max_ccd_substeps <= 1, "contacts found at CCD substeps leave the step's chord");
        let recycled = if params.contact_recycling { params.contact_recycle_distance() } else { 0.0 };
        let reach = params.prediction_distance().max(p.soft_ccd_distance) + recycled;
        let contact_reach = reach * (1.0 + 1e-6) + 1e-9;
        Self {
            robot,
            robot_collider,
            obstacles,
            offset,
            velocity_resolution: p.velocity_resolution,
            skip_far_contacts: p.skip_far_contacts,
            contact_reach,
            mass: p.mass,
            // NOTE: solid disc, I = ½·m·Rr².
            inertia: 0.5 * p.mass * rr * rr,
            wheel_base: config.plant_wheel_base(),
            max_dv: p.max_linear_accel * p.time_step,
            max_dw: p.max_angular_accel * p.time_step,
            max_dlat: p.max_lateral_accel * p.time_step,
        }
    }

    /// A world of its own holding the robot and `obstacles`, in region 0 of the frame's
    /// regions for this map alone.
    pub fn alone<'c>(config: impl Into<SimParams<'c>>, start: Pose, obstacles: &[Obstacle]) -> (PhysicsWorld, Self) {
        let config: SimParams = config.into();
        let mut world = empty_world(config);
        let regions = Regions::for_maps([(start.position(), obstacles)], config);
        let offset = regions.offset(0, start.position(), obstacles, config);
        let body = Self::insert(&mut world, config, start, obstacles, offset);
        (world, body)
    }

    /// Takes the robot and its obstacles out of `world`.
    pub fn remove(self, world: &mut PhysicsWorld) {
        if let Some(collider) = self.obstacles {
            let _ = world.remove_collider(collider);
        }
        let _ = world.remove_body(self.robot);
    }

    /// The pose in map coordinates.
    pub fn pose(&self, world: &PhysicsWorld) -> Pose {
        self.read(world).pose
    }

    /// The pose, the heading's (sin, cos) and the centre in world coordinates, from one
    /// look-up of the body.
    #[inline]
    pub fn read(&self, world: &PhysicsWorld) -> BodyReading {
        let body = &world.bodies[self.robot];
        let centre = from_glam(body.translation());
        let t = centre - self.offset;
        let rotation = body.rotation();
        let heading_trig = (rotation.sin(), rotation.cos());
        BodyReading {
            pose: Pose::new(t.x, t.y, crate::math::atan2(heading_trig.0, heading_trig.1)),
            heading_trig,
            centre,
        }
    }

    /// The body's linear velocity \[m/s\] and turn rate \[rad/s\].
    pub fn velocity(&self, world: &PhysicsWorld) -> (Vec2, Real) {
        let body = &world.bodies[self.robot];
        (from_glam(body.linvel()), body.angvel())
    }

    /// Sets the body's velocity (for replaying a recorded run without the wheel model).
    pub fn set_velocity(&self, world: &mut PhysicsWorld, linvel: Vec2, angvel: Real) {
        let body = &mut world.bodies[self.robot];
        body.set_linvel(to_glam(linvel), true);
        body.set_angvel(angvel, true);
    }

    /// The wheel model for the next step: applies the bounded impulses towards `wheels`;
    /// whether it changed the body's velocity (false when every correction was below the
    /// motor resolution). `(sin, cos)` are the body's rotation as [`RobotBody::read`] read it
    /// since the last step (read once, and shared with the controller). `clearance` is the
    /// robot's at the pose the step starts from (the certificate's, in map coordinates; `-∞`
    /// when not known): with `plant.skip_far_contacts`, a robot beyond the reach of rapier's
    /// contact points and of its CCD sweep computes no contact in the step ([`far_pairs`]).
    pub fn actuate(
        &self,
        world: &mut PhysicsWorld,
        (sin, cos): (Real, Real),
        wheels: WheelSpeeds,
        clearance: Real,
    ) -> bool {
        let (v_cmd, w_cmd) = wheels.to_unicycle(self.wheel_base);
        let body = &world.bodies[self.robot];
        debug_assert_eq!((sin, cos), (body.rotation().sin(), body.rotation().cos()), "a stale heading");
        let forward = Vec2::new(cos, sin);
        let lateral = Vec2::new(-forward.y, forward.x);
        let linvel = from_glam(body.linvel());
        let dv = (v_cmd - linvel.dot(&forward)).clamp(-self.max_dv, self.max_dv);
        let dlat = (-linvel.dot(&lateral)).clamp(-self.max_dlat, self.max_dlat);
        let dw = (w_cmd - body.angvel()).clamp(-self.max_dw, self.max_dw);
        // NOTE: changes below the motor resolution are not sent. Besides modelling the drive's
        // finite resolution, this skips rapier's user-modification path (islands update and
        // broad-phase refit, about 1 µs a step) while the robot cruises unchanged.
        let resolution = self.velocity_resolution;
        let actuated = dv.abs() > resolution || dlat.abs() > resolution || (dw * self.wheel_base).abs() > resolution;
        if actuated {
            let body = &mut world.bodies[self.robot];
            body.apply_impulse(to_glam((forward * dv + lateral * dlat) * self.mass), true);
            body.apply_torque_impulse(self.inertia * dw, true);
        }
        self.skip_if_far(world, clearance);
        actuated
    }

    /// Flags the robot's pairs for the step about to run as [`RobotBody::actuate`] says, at
    /// the velocity the wheel model left.
    #[inline]
    fn skip_if_far(&self, world: &mut PhysicsWorld, clearance: Real) {
        if self.skip_far_contacts {
            // NOTE: rapier's CCD obeys the same pair filter. It sweeps a body whose step moves
            // it more than half its CCD thickness (the ball's radius), after the solve, at the
            // velocity the solver kept: with no contact, the one set here. A sweep reaches
            // only obstacles within its travel, so twice the travel keeps every sweep clear of
            // them (at the defaults a step travels at most 3 mm, below the contact reach).
            let travel = world.integration_parameters.dt * world.bodies[self.robot].linvel().length();
            let reach = self.contact_reach.max(2.0 * travel);
            far_pairs::flag_if_far(world, self.robot_collider, clearance, reach);
        }
    }

    /// Whether the next step skips the robot's contact computation ([`RobotBody::actuate`]).
    pub fn skips_contacts(&self, world: &PhysicsWorld) -> bool {
        world
            .colliders
            .get(self.robot_collider)
            .is_some_and(|c| c.active_hooks().contains(ActiveHooks::FILTER_CONTACT_PAIRS))
    }

    /// How many contact manifolds rapier's last step kept for the robot (with or without
    /// points): none after a step that skipped its contacts.
    pub fn manifold_count(&self, world: &PhysicsWorld) -> usize {
        world.contact_pairs_with(self.robot_collider).map(|pair| pair.manifolds().len()).sum()
    }

    /// What rapier's last step did at the robot's contacts.
    pub fn contacts(&self, world: &PhysicsWorld) -> ContactState {
        let tolerance = world.integration_parameters.allowed_linear_error();
        let mut state = ContactState::NONE;
        for manifold in world.contact_pairs_with(self.robot_collider).flat_map(|pair| pair.manifolds()) {
            for c in &manifold.points {
                state.pushed |= c.data.impulse != 0.0;
                if c.dist <= 0.0 || (c.data.impulse > 0.0 && c.dist <= tolerance) {
                    state.deepest = Some(state.deepest.map_or(c.dist, |d: Real| d.min(c.dist)));
                }
            }
        }
        state
    }

    /// [`RobotBody::contacts`] after a step over which the robot's clearance stayed at least
    /// `floor` (the certificate's lower bound over the step, its start included, in map
    /// coordinates): no contact beyond the reach of rapier's contact points, without looking.
    ///
    /// rapier finds the step's contacts at its start, so a clearance kept beyond that reach
    /// leaves no point to push or touch. The answer is [`RobotBody::contacts`]' either way.
    #[inline]
    pub fn contacts_given_clearance(&self, world: &PhysicsWorld, floor: Real) -> ContactState {
        if floor > self.contact_reach { ContactState::NONE } else { self.contacts(world) }
    }

    /// See [`ContactState::deepest`].
    pub fn deepest_contact(&self, world: &PhysicsWorld) -> Option<Real> {
        self.contacts(world).deepest
    }
}

/// The robot's contacts after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactState {
    /// The deepest contact distance of the robot's touching contacts (negative =
    /// penetration); `None` when there are none. A contact touches when it is at or inside
    /// the surface, or when the solver pushed along it (impulse > 0) within rapier's contact
    /// tolerance (its allowed linear error); speculative contacts farther away are not
    /// collisions.
    pub deepest: Option<Real>,
    /// Whether rapier's solver pushed on the robot (a contact impulse ≠ 0). rapier lays out
    /// the whole world's contact constraints together (coloured, in SIMD lanes), and a push
    /// solved beside another robot's can differ from the lone solve by about 10⁻¹² m; without
    /// a push no constraint changes the robot's velocity, wherever it was solved.
    pub pushed: bool,
}

impl ContactState {
    /// No contact at all.
    pub const NONE: Self = Self { deepest: None, pushed: false };

    /// Touching, or pushed by the solver.
    pub fn any(&self) -> bool {
        self.pushed || self.deepest.is_some()
    }
}

/// What [`RobotBody::read`] reads of the body after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyReading {
    /// The pose in map coordinates; its heading is atan2 of `heading_trig`.
    pub pose: Pose,
    /// (sin α, cos α): rapier's rotation itself, the unit complex number it integrates.
    pub heading_trig: (Real, Real),
    /// The centre in world coordinates (the map's plus the region's offset).
    pub centre: Vec2,
}

/// One robot alone in its own world, in the shared frame of [`Regions`] (so that its run is a
/// batch's, bit for bit).
pub struct RapierPlant {
    world: PhysicsWorld,
    body: RobotBody,
    /// The body's pose and heading (sin, cos) after the last step, read once.
    pose: Pose,
    heading_trig: (Real, Real),
    actuated: bool,
    /// The clearance [`Plant::set_clearance`] gave for the next step (`-∞`: none).
    clearance: Real,
}

impl RapierPlant {
    /// A world without gravity holding the robot at `start` and `obstacles` as fixed balls.
    pub fn new<'c>(config: impl Into<SimParams<'c>>, start: Pose, obstacles: &[Obstacle]) -> Self {
        let config: SimParams = config.into();
        let (world, body) = RobotBody::alone(config, start, obstacles);
        let BodyReading { pose, heading_trig, .. } = body.read(&world);
        Self { world, body, pose, heading_trig, actuated: false, clearance: Real::NEG_INFINITY }
    }

    /// Whether the last step's wheel model changed the body's velocity (false when every
    /// correction was below the motor resolution).
    pub fn actuated_last_step(&self) -> bool {
        self.actuated
    }

    /// The body's linear velocity \[m/s\] and turn rate \[rad/s\].
    pub fn velocity(&self) -> (Vec2, Real) {
        self.body.velocity(&self.world)
    }

    /// rapier's contact tolerance (its allowed linear error) \[m\]: a contact the solver pushed
    /// on within this gap counts as touching.
    pub fn contact_tolerance(&self) -> Real {
        self.world.integration_parameters.allowed_linear_error()
    }

    /// The deepest penetration rapier's soft contacts let through \[m\]: its prediction distance
    /// (0.2 mm at the default length unit). Random drives at the wheel limit among random
    /// obstacles stay within it (the proptest
    /// `the_plant_never_penetrates_beyond_the_contact_tolerance`).
    pub fn penetration_tolerance(&self) -> Real {
        self.world.integration_parameters.prediction_distance()
    }

    /// See [`RobotBody::deepest_contact`].
    pub fn deepest_contact(&self) -> Option<Real> {
        self.body.deepest_contact(&self.world)
    }
}

impl Plant for RapierPlant {
    fn pose(&self) -> Pose {
        self.pose
    }

    fn heading_trig(&self) -> (Real, Real) {
        self.heading_trig
    }

    fn step(&mut self, wheels: WheelSpeeds) {
        self.step_facing(wheels, self.heading_trig);
    }

    fn step_facing(&mut self, wheels: WheelSpeeds, heading_trig: (Real, Real)) {
        // A clearance is good for one step: a plant stepped without one computes every pair.
        let clearance = std::mem::replace(&mut self.clearance, Real::NEG_INFINITY);
        self.actuated = self.body.actuate(&mut self.world, heading_trig, wheels, clearance);
        far_pairs::step(&mut self.world);
        let reading = self.body.read(&self.world);
        (self.pose, self.heading_trig) = (reading.pose, reading.heading_trig);
    }

    fn time_step(&self) -> Real {
        self.world.integration_parameters.dt
    }

    fn in_contact(&self) -> bool {
        self.deepest_contact().is_some()
    }

    fn in_contact_given_clearance(&self, floor: Real) -> bool {
        self.body.contacts_given_clearance(&self.world, floor).deepest.is_some()
    }

    fn set_clearance(&mut self, clearance: Real) {
        self.clearance = clearance;
    }
}
