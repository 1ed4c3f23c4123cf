//! Scenarios: map files and their checks, circular obstacles, the seeded clutter generator.

pub mod clutter;
pub mod map;
mod obstacle;

pub use clutter::{ClutterSpec, Density, generate};
pub use map::{Map, Point};
pub use obstacle::Obstacle;
