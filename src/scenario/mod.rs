//! Scenarios: map files and their checks, circular obstacles, the seeded clutter generator.

pub mod barn;
mod clutter;
mod map;
mod map_set;
mod obstacle;

pub use clutter::{ClutterSpec, CrowdedError, Density, generate};
pub use map::{MAX_EXTENT, MAX_OBSTACLES, Map, Point};
pub use map_set::{Loaded, MapSet, MapSetError, Skipped};
pub use obstacle::{Obstacle, clearance_scale};
