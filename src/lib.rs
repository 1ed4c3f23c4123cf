//! # hybridnav
//!
//! The navigation system of M. Boujelben, C. Rekik, N. Derbel, "A hybrid fuzzy-sliding mode
//! controller for a mobile robot", *Int. J. Modelling, Identification and Control* 25(3),
//! 2016, pp. 155–164: a zero-order Sugeno fuzzy controller steers a Khepera II to its target;
//! when an obstacle is annoying the robot follows a limit cycle around it, tracked by a
//! sliding-mode controller; an action-selection block switches between the two.
//!
//! ## Quick start
//!
//! The controller in a loop of your own: an obstacle index, the controller of the default
//! preset, one call a control step; here a unicycle of one's own, driven round the obstacle to
//! the target.
//! ```
//! use hybridnav::prelude::*;
//! let config = Config::default();
//! let obstacles = vec![Obstacle { x: 0.30, y: 0.005, radius: 0.02 }];
//! let set = ObstacleSet::new(&obstacles, &config); // no Map needed
//! let mut controller = HybridController::new(&config); // the default preset's controller
//! let (target, dt) = (Vec2::new(0.6, 0.0), 0.01);
//! let mut pose = Pose::new(0.0, 0.0, 0.0);
//! for _ in 0..5000 {
//!     let out = controller.step(pose, target, &set, dt);
//!     let (right, left) = (out.wheels.right, out.wheels.left);
//!     let (v, w) = (0.5 * (right + left), (right - left) / config.robot.wheel_base);
//!     let (sin, cos) = pose.heading.sin_cos();
//!     pose = Pose::new(pose.x + v * cos * dt, pose.y + v * sin * dt, pose.heading + w * dt);
//!     if (pose.position() - target).norm() < config.episode.goal_tolerance {
//!         break;
//!     }
//! }
//! assert!((pose.position() - target).norm() < config.episode.goal_tolerance, "reached");
//! ```
//!
//! Your own controller on the rapier plant, its clearance certified over continuous time:
//! ```
//! use hybridnav::prelude::*;
//!
//! /// Straight at the target, whatever is in the way.
//! struct Beeline;
//!
//! impl Controller for Beeline {
//!     fn step(&mut self, pose: Pose, target: Vec2, _: &ObstacleSet, _dt: Real) -> ControlOutput {
//!         let to = target - pose.position();
//!         let bearing = wrap_angle(to.y.atan2(to.x) - pose.heading);
//!         let v = (0.5 * to.norm()).min(0.2) * bearing.cos().max(0.0);
//!         ControlOutput::new(WheelSpeeds::from_unicycle(v, 4.0 * bearing, 0.053).saturate(0.3))
//!     }
//!     fn reset(&mut self) {}
//! }
//!
//! let config = Config::default();
//! let ron = "(start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 0.6, y: 0.0),
//!             obstacles: [(x: 0.3, y: 0.0, radius: 0.02)])";
//! let map = Map::from_ron_str(ron, "inline", config.robot.body_radius).unwrap();
//! let result = hybridnav::sim::run_with(&map, &config, &mut Beeline, |_| {});
//! assert_eq!(result.outcome, Outcome::Collision, "the certificate sees the beeline hit");
//!
//! let mut hybrid = HybridController::new(&config);
//! let result = hybridnav::sim::run_with(&map, &config, &mut hybrid, |_| {});
//! assert_eq!(result.outcome, Outcome::Reached, "the hybrid controller goes round");
//! ```
//!
//! ## Layers
//!
//! Each module imports only the modules before it in this table (a test enforces it):
//!
//! | module | what |
//! |---|---|
//! | [`math`] | `Real`, `Vec2`, `Pose`, numeric checks; the glam ↔ nalgebra boundary |
//! | [`error`] | typed input errors naming file, line, column and field; inputs must be regular files |
//! | [`escape`], [`files`] | names made safe for a terminal or a shell; the one way to write a file |
//! | [`paper`] | the paper's blocks only: eq. (1)–(21), Tables 1–2, §3.2, Figure 2 |
//! | [`scenario`] | maps, obstacles, the seeded clutter generator |
//! | [`interface`] | `Controller`, `ControlOutput`, the obstacle index `ObstacleSet` |
//! | [`extensions`] | our additions, one file each, each with its switch and NOTE |
//! | [`controller`], [`baselines`], [`guidance`] | the shipped controller; DWA; the tangent-graph planner |
//! | [`sim`] | rapier2d plant, disturbances, parry2d clearance certificate, closed loop |
//! | [`config`] | nests every block's parameters; presets `paper` and `hybridnav` |
//! | [`harness`] | the controller registry and one run under a whole configuration |
//! | `experiments` | stress batches, sweeps, the ablation ladder, timing (feature `experiments`) |
//! | `output` | JSON and text reports, CSV traces, SVG plots, HTML, GIF (feature `experiments`) |
//! | [`reference`](mod@reference) | literal twins of the fast paths, for tests |
//!
//! ## Features
//!
//! - `cli` (default): the `hybridnav` binary, with `experiments` and `bench`.
//! - `experiments`: batches, reports, plots, HTML pages, GIFs (rayon, plotters).
//! - `barn-import`: reading BARN's Gazebo worlds and path files (roxmltree, npyz).
//! - `bench`: `experiments::bench` and its scenes, for `hybridnav bench` and `benches/`.
//!
//! With `default-features = false` the crate is the simulation, the controllers and the
//! certificate only.
//!
//! Equation numbers are the paper's; `docs/SPEC.md` (SPEC §n) fixes what the paper leaves open.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod baselines;
pub mod config;
pub mod controller;
pub mod error;
pub mod escape;
#[cfg(feature = "experiments")]
pub mod experiments;
pub mod extensions;
pub mod files;
pub mod guidance;
pub mod harness;
pub mod interface;
pub mod math;
#[cfg(feature = "experiments")]
pub mod output;
pub mod paper;
pub mod reference;
pub mod scenario;
pub mod sim;

/// What a first program needs: `use hybridnav::prelude::*;`.
pub mod prelude {
    pub use crate::config::{Config, Preset};
    pub use crate::controller::{FuzzyOnly, HybridController};
    pub use crate::harness::{ControllerKind, RunSettings, run_map};
    pub use crate::interface::{ControlOutput, Controller, Diagnostics, ObstacleSet};
    pub use crate::math::{Pose, Real, Vec2, wrap_angle};
    pub use crate::paper::hybrid::Mode;
    pub use crate::paper::robot::WheelSpeeds;
    pub use crate::scenario::{Map, Obstacle};
    pub use crate::sim::{EpisodeResult, Outcome, Verdict};
}
