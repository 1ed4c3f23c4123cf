//! Experiments over many episodes: stress batches with shards, disturbance sweeps, the
//! ablation ladder, timing, and the control surface.

pub mod ablation;
#[cfg(feature = "bench")]
pub mod bench;
pub mod check;
pub mod stress;
pub mod surface;
pub mod sweep;
