//! Benchmark scenes and instruments: seeded scenes, probe poses, recorded runs, the avoidance
//! subject and a bare rapier world. Used by `hybridnav bench`, the criterion benches and the
//! tests (feature `bench`): instruments for measuring, not something to build on.

use crate::config::Config;
use crate::controller::HybridController;
use crate::harness::ControllerKind;
use crate::harness::{RunSettings, run_map};
use crate::math::{Pose, Real, Vec2};
use crate::paper::limit_cycle::{Direction, LimitCycle};
use crate::paper::robot::WheelSpeeds;
use crate::scenario::{Map, Obstacle, Point};
use crate::sim::plant::{Regions, RobotBody, empty_world};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use std::time::Instant;

fn unit(rng: &mut ChaCha8Rng) -> Real {
    (rng.next_u64() >> 11) as Real * (1.0 / (1u64 << 53) as Real)
}

/// `n` obstacles (radius 0.01–0.04 m, bodies apart) at the density of the stress maps, 20
/// per m²: the square's side grows as √(n/20). Start and target at opposite corners.
pub fn scene(n: usize, seed: u64) -> Map {
    scene_with_corridor(n, seed, None)
}

fn scene_with_corridor(n: usize, seed: u64, corridor: Option<Real>) -> Map {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let side = (n as Real / 20.0).sqrt().max(0.5);
    let start = Pose::new(0.03 * side, 0.03 * side, 0.7);
    let target = Point { x: 0.97 * side, y: 0.97 * side };
    let mut obstacles: Vec<Obstacle> = Vec::with_capacity(n);
    let grid_side = side / (n as Real).sqrt().ceil().max(1.0);
    // NOTE: jittered grid placement keeps bodies apart without rejection sampling at 10⁵.
    let per_row = (side / grid_side).round() as usize;
    'rows: for i in 0..per_row + 1 {
        for j in 0..per_row + 1 {
            if obstacles.len() == n {
                break 'rows;
            }
            let radius = (0.01 + 0.03 * unit(&mut rng)).min(0.3 * grid_side);
            let slack = (grid_side - 2.0 * radius).max(0.0);
            let x = i as Real * grid_side + radius + slack * unit(&mut rng);
            let y = j as Real * grid_side + radius + slack * unit(&mut rng);
            let o = Obstacle::new(x, y, radius);
            let clear = |p: Vec2| (p - o.centre()).norm() > o.radius + 0.1;
            let off_line = corridor.is_none_or(|w| ((o.y - o.x).abs() / std::f64::consts::SQRT_2) > w + o.radius);
            if clear(start.position()) && clear(target.to_vec()) && off_line {
                obstacles.push(o);
            }
        }
    }
    Map { name: Some(format!("bench-{n}")), start, target, obstacles, barn: None }
}

/// `count` inputs (d, φ) uniform over the fuzzy domains [0, 0.7] × [−π/2, π/2].
pub fn fuzzy_inputs(count: usize, seed: u64) -> Vec<(Real, Real)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count).map(|_| (0.7 * unit(&mut rng), std::f64::consts::PI * (unit(&mut rng) - 0.5))).collect()
}

/// `count` robot positions spread over the scene, each with a heading.
pub fn probe_poses(map: &Map, count: usize, seed: u64) -> Vec<Pose> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let side = map.target.x / 0.97;
    (0..count)
        .map(|_| Pose::new(side * unit(&mut rng), side * unit(&mut rng), std::f64::consts::TAU * unit(&mut rng)))
        .collect()
}

/// The poses of a real run of `map` (every control step), for replaying the controller.
pub fn recorded_poses(map: &Map, config: &Config) -> Vec<(Pose, (Real, Real))> {
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    let mut poses = Vec::new();
    let _ = run_map(map, &settings, |r| poses.push((r.pose, r.heading_trig)));
    poses
}

/// Median over `batches` of the mean time of one call of `f` \[ns\], `iters` calls a batch.
pub fn time_ns(batches: usize, iters: usize, mut f: impl FnMut(usize)) -> Real {
    let iters = iters.max(1);
    let samples: Vec<Real> = (0..batches.max(1))
        .map(|_| {
            let t = Instant::now();
            for i in 0..iters {
                f(i);
            }
            t.elapsed().as_nanos() as Real / iters as Real
        })
        .collect();
    median(samples)
}

/// The median (the upper one of an even count) of non-empty `samples`.
pub fn median(mut samples: Vec<Real>) -> Real {
    samples.sort_by(Real::total_cmp);
    samples[samples.len() / 2]
}

/// One avoidance step (eq. (10)–(21)) of the real controller — limit cycle, alignment gate,
/// sliding mode, RK4 advance, as configured — on a limit cycle of Rc = 0.07 m, the robot near
/// the circle.
pub struct AvoidanceBench {
    controller: HybridController,
    cycle: LimitCycle,
    poses: Vec<Pose>,
    dt: Real,
}

impl AvoidanceBench {
    /// Poses around the circle, from a seed; the control step is the configured time step.
    pub fn new(config: &Config, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let radius = 0.07;
        let cycle = LimitCycle::new(Vec2::zeros(), radius, Direction::Clockwise, &config.limit_cycle);
        let poses = (0..1024)
            .map(|_| {
                let t = std::f64::consts::TAU * unit(&mut rng);
                let r = radius * (0.9 + 0.2 * unit(&mut rng));
                Pose::new(r * t.cos(), r * t.sin(), t - std::f64::consts::FRAC_PI_2 + 0.2 * (unit(&mut rng) - 0.5))
            })
            .collect();
        let mut controller = HybridController::new(config);
        controller.start_avoidance(0, cycle, Vec2::new(radius, 0.0));
        Self { controller, cycle, poses, dt: config.plant.time_step }
    }

    /// The controller's avoidance command for pose `i` (the virtual target advances a step).
    #[inline]
    pub fn step(&mut self, i: usize) -> WheelSpeeds {
        if i.is_multiple_of(4096) {
            self.controller.start_avoidance(0, self.cycle, Vec2::new(self.cycle.radius, 0.0));
        }
        let pose = self.poses[i % self.poses.len()];
        self.controller.behaviour_step(pose, Vec2::new(1.0, 1.0), self.dt).wheels
    }
}

/// A bare rapier world: the same obstacles as fixed balls and the same robot ball, stepped
/// with its velocity set from outside (no wheel model, controller or certificate): the floor.
pub struct BareWorld {
    world: rapier2d_f64::prelude::PhysicsWorld,
    robot: RobotBody,
}

impl BareWorld {
    /// The world of `map`, built as [`crate::sim::plant::RapierPlant`] builds it.
    pub fn new(map: &Map, config: &Config) -> Self {
        let (world, robot) = RobotBody::alone(config, map.start, &map.obstacles);
        Self { world, robot }
    }

    /// One physics step, the robot's velocity first set to (`linvel`, `angvel`) when `set`:
    /// replayed on the steps where the wheel model changed the body, this is the same change
    /// of body state per step as the wheel model makes.
    pub fn step_with(&mut self, set: bool, linvel: Vec2, angvel: Real) {
        if set {
            self.robot.set_velocity(&mut self.world, linvel, angvel);
        }
        self.world.step();
    }
}

/// Recorded episodes replayed in one shared world the way [`crate::sim::world_batch`] runs
/// them (up to K at once, each in its own region, the next taking a finished one's region),
/// with each body's recorded velocity set on its actuated steps: the batched physics floor.
pub fn replay_shared(episodes: &[RecordedEpisode], config: &Config, capacity: usize) -> usize {
    let regions = Regions::for_maps(episodes.iter().map(|e| (e.map.start.position(), &e.map.obstacles[..])), config);
    let capacity = capacity.clamp(1, regions.capacity());
    let mut world = empty_world(config);
    let mut queue = episodes.iter().filter(|e| !e.velocities.is_empty());
    let mut slots: Vec<Option<(RobotBody, &RecordedEpisode, usize)>> = Vec::with_capacity(capacity);
    let insert = |world: &mut rapier2d_f64::prelude::PhysicsWorld, region: usize, e: &RecordedEpisode| {
        let offset = regions.offset(region, e.map.start.position(), &e.map.obstacles, config);
        RobotBody::insert(world, config, e.map.start, &e.map.obstacles, offset)
    };
    for region in 0..capacity {
        slots.push(queue.next().map(|e| (insert(&mut world, region, e), e, 0)));
    }
    let mut world_steps = 0;
    while slots.iter().any(Option::is_some) {
        for (body, e, step) in slots.iter().flatten() {
            if e.actuated[*step] {
                let (v, w) = e.velocities[*step];
                body.set_velocity(&mut world, v, w);
            }
        }
        world.step();
        world_steps += 1;
        for (region, slot) in slots.iter_mut().enumerate() {
            let Some((_, e, step)) = slot.as_mut() else { continue };
            *step += 1;
            if *step == e.velocities.len() {
                if let Some((body, _, _)) = slot.take() {
                    body.remove(&mut world);
                }
                *slot = queue.next().map(|e| (insert(&mut world, region, e), e, 0));
            }
        }
    }
    world_steps
}

/// A real episode of the default controller on the rapier plant, recorded step by step: what
/// the controller saw, what the plant was sent, the body's velocity after each step.
#[derive(Debug, Clone)]
pub struct RecordedEpisode {
    /// The map.
    pub map: Map,
    /// The pose the controller saw at each step.
    pub poses: Vec<Pose>,
    /// The (sin, cos) of each pose's heading the controller was given (the plant's own).
    pub heading_trigs: Vec<(Real, Real)>,
    /// The wheel speeds the plant received at each step.
    pub wheels: Vec<WheelSpeeds>,
    /// The body's (linear, angular) velocity after each step.
    pub velocities: Vec<(Vec2, Real)>,
    /// Whether the wheel model changed the body's velocity at each step.
    pub actuated: Vec<bool>,
}

/// The plant of a recorded run: the rapier plant, logging.
struct Recorder {
    plant: crate::sim::plant::RapierPlant,
    wheels: Vec<WheelSpeeds>,
    velocities: Vec<(Vec2, Real)>,
    actuated: Vec<bool>,
}

impl crate::sim::plant::Plant for Recorder {
    fn pose(&self) -> Pose {
        self.plant.pose()
    }
    fn heading_trig(&self) -> (Real, Real) {
        self.plant.heading_trig()
    }
    fn step(&mut self, wheels: WheelSpeeds) {
        self.plant.step(wheels);
        self.wheels.push(wheels);
        self.velocities.push(self.plant.velocity());
        self.actuated.push(self.plant.actuated_last_step());
    }
    fn time_step(&self) -> Real {
        self.plant.time_step()
    }
    fn in_contact(&self) -> bool {
        self.plant.in_contact()
    }
    fn in_contact_given_clearance(&self, floor: Real) -> bool {
        self.plant.in_contact_given_clearance(floor)
    }
}

/// Runs `map` under `config` and records it.
pub fn record_episode(map: &Map, config: &Config) -> RecordedEpisode {
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    let plant = crate::sim::plant::RapierPlant::new(config, map.start, &map.obstacles);
    let mut recorder = Recorder { plant, wheels: Vec::new(), velocities: Vec::new(), actuated: Vec::new() };
    let (mut poses, mut heading_trigs) = (Vec::new(), Vec::new());
    let _ = crate::harness::run_loop(&mut recorder, map, &settings, |r| {
        poses.push(r.pose);
        heading_trigs.push(r.heading_trig);
    });
    let Recorder { wheels, velocities, actuated, .. } = recorder;
    RecordedEpisode { map: map.clone(), poses, heading_trigs, wheels, velocities, actuated }
}

/// The two scenes the benches replay: `cluttered-room` (the shipped map, ten obstacles, circles
/// apart) and a dense generated map (30 obstacles, overlapping circles, seed 7), named.
pub fn replay_scenes() -> Vec<(&'static str, Map)> {
    let room =
        crate::scenario::Map::from_ron_str(include_str!("../../../maps/cluttered-room.ron"), "cluttered-room", 0.035)
            .expect("the shipped map loads");
    let spec = Config::default().clutter_spec(30, crate::scenario::Density::Dense);
    let dense = crate::scenario::generate(7, &spec).expect("seed 7 generates");
    vec![("cluttered-room", room), ("dense-30", dense)]
}
