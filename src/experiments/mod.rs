//! Experiments over many episodes: stress batches with shards, the search for failures,
//! disturbance sweeps, the ablation ladder, timing, and the control surface.

pub mod ablation;
#[cfg(feature = "bench")]
pub mod bench;
pub mod check;
pub mod falsify;
pub mod stress;
pub mod surface;
pub mod sweep;
