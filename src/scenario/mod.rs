//! Scenarios: map files and their checks, circular obstacles, the seeded clutter generator.

pub mod barn;
pub mod clutter;
pub mod map;
pub mod map_set;
mod obstacle;

pub use clutter::{ClutterSpec, Density, generate};
pub use map::{Map, Point};
pub use map_set::MapSet;
pub use obstacle::{Obstacle, clearance_scale};
