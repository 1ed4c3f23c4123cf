//! Simulation: the plants the controller drives, disturbances between them, the clearance
//! certificate, and the closed loop of one episode. It reads its own blocks through
//! [`SimParams`] (`&Config` converts into it) and drives any [`crate::interface::Controller`].

pub mod certificate;
pub mod closed_loop;
pub mod disturbance;
pub mod episode;
mod params;
pub mod plant;
pub mod world_batch;

pub use certificate::{Certificate, CertificateReport, Verdict};
pub use disturbance::{Disturbance, DisturbanceParams};
pub use episode::{EpisodeParams, EpisodeResult, Outcome, PlantKind, SimSettings, StepRecord, run_on, run_with};
pub use params::SimParams;
pub use plant::{KinematicPlant, Plant, PlantParams, RapierPlant};
