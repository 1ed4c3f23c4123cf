//! Controllers users would pick instead of the paper's, in the same harness (the same plant,
//! certificate and metrics): baselines, not extensions of the paper.

pub mod dwa;
