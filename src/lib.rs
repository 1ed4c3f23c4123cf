//! # hybridnav
//!
//! The navigation system of M. Boujelben, C. Rekik, N. Derbel, "A hybrid fuzzy-sliding mode
//! controller for a mobile robot", *Int. J. Modelling, Identification and Control* 25(3),
//! 2016, pp. 155–164: a zero-order Sugeno fuzzy controller steers a Khepera II to its target;
//! when an obstacle is annoying the robot follows a limit cycle around it, tracked by a
//! sliding-mode controller; an action-selection block switches between the two.
//!
//! | module | paper |
//! |---|---|
//! | [`robot`] | differential drive, eq. (1); wheels, eq. (14)–(15) |
//! | [`fuzzy`], [`attraction`] | attraction to the target, eq. (2)–(6), Tables 1–2 |
//! | [`action_selection`] | annoying obstacles, §3.2 |
//! | [`limit_cycle`] | limit cycle and direction, eq. (7)–(9) |
//! | [`sliding_mode`] | path following, eq. (10)–(21) |
//! | [`controller`] | the hybrid controller, Figure 2 |
//! | [`obstacle_set`], [`clusters`], [`spatial_grid`] | per-map index for selection, SPEC §3's open cases |
//! | [`safety_filter`] | CBF speed limit (ours) |
//! | [`plant`], [`certificate`], [`episode`] | rapier2d plant, parry2d clearance certificate, closed loop |
//! | [`clutter`], [`stress`], [`sweep`] | random maps, parallel batches, disturbance sweeps |
//! | [`disturbance`], [`pid_tracker`] | noise, bias, lag, mismatch; the PID baseline |
//! | [`bench`](mod@bench), [`plot`], [`report`], [`trace`], [`surface`] | timing, SVG, JSON, CSV, control surface |
//!
//! Equation numbers are the paper's; `../shared/SPEC.md` fixes what the paper leaves open.
//! Departures from the paper are marked `NOTE:` in the source.
#![warn(missing_docs)]

pub mod action_selection;
pub mod attraction;
pub mod certificate;
pub mod config;
pub mod controller;
pub mod episode;
pub mod error;
pub mod fuzzy;
pub mod limit_cycle;
pub mod map;
pub mod math;
pub mod obstacle;
pub mod plant;
pub mod robot;
pub mod sliding_mode;

pub use config::Config;
pub use controller::{ControllerKind, HybridController};
pub use map::Map;
pub mod bench;
pub mod clusters;
pub mod clutter;
pub mod disturbance;
pub mod obstacle_set;
pub mod pid_tracker;
pub mod plot;
pub mod report;
pub mod safety_filter;
pub mod spatial_grid;
pub mod stress;
pub mod surface;
pub mod sweep;
pub mod trace;
