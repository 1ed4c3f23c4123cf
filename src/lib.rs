//! # hybridnav
//!
//! The navigation system of M. Boujelben, C. Rekik, N. Derbel, "A hybrid fuzzy-sliding mode
//! controller for a mobile robot", *Int. J. Modelling, Identification and Control* 25(3),
//! 2016, pp. 155–164: a zero-order Sugeno fuzzy controller steers a Khepera II to its target;
//! when an obstacle is annoying the robot follows a limit cycle around it, tracked by a
//! sliding-mode controller; an action-selection block switches between the two.
//!
//! | module | what |
//! |---|---|
//! | [`paper`] | the paper's blocks only: eq. (1)–(21), Tables 1–2, §3.2, Figure 2 |
//! | [`extensions`] | our additions, one file each, each with its switch and NOTE |
//! | [`controller`] | the shipped controller composing both; the controller interface; per-map obstacle index |
//! | [`guidance`] | global guidance: the tangent-graph planner and the carrot the controller follows |
//! | [`baselines`] | controllers users would pick instead: DWA |
//! | [`sim`] | rapier2d plant, disturbances, parry2d clearance certificate, closed loop |
//! | [`scenario`] | maps, obstacles, the seeded clutter generator |
//! | [`experiments`] | stress batches, sweeps, the ablation ladder, timing, control surface |
//! | [`output`] | JSON and text reports, CSV traces, SVG plots |
//! | [`config`] | nests every block's parameters; presets `paper` and `hybridnav` |
//!
//! Equation numbers are the paper's; `../shared/SPEC.md` fixes what the paper leaves open.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod baselines;
pub mod config;
pub mod controller;
pub mod error;
pub mod experiments;
pub mod extensions;
pub mod guidance;
pub mod math;
pub mod output;
pub mod paper;
pub mod scenario;
pub mod sim;

pub use config::{Config, Preset};
pub use controller::{ControllerKind, HybridController};
pub use scenario::Map;
