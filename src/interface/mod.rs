//! The small types through which a controller talks to the rest: the [`Controller`] trait,
//! what a step returns ([`ControlOutput`]), and the obstacle index it reads
//! ([`ObstacleSet`]). A user's own robot loop needs these and no `Config` or `Map`.

mod clusters;
mod control_output;
mod controller;
mod obstacle_set;
mod sensing;
mod spatial_grid;

pub use clusters::overlap_components;
pub use control_output::{ControlOutput, Diagnostics};
pub use controller::Controller;
pub use obstacle_set::{IndexParams, IndexSetup, ObstacleSet, SCAN_LIMIT};
pub use sensing::SensingParams;
pub use spatial_grid::{CellBlock, SpatialGrid};
