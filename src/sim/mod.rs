//! Simulation: the plants the controller drives, disturbances between them, the clearance
//! certificate, and the closed loop of one episode.

pub mod certificate;
pub mod closed_loop;
pub mod disturbance;
pub mod episode;
pub mod plant;
pub mod world_batch;

pub use certificate::{Certificate, CertificateReport, Verdict};
pub use disturbance::{Disturbance, DisturbanceParams};
pub use episode::{EpisodeParams, EpisodeResult, Outcome, PlantKind, RunSettings, StepRecord, run_loop, run_map};
pub use plant::{KinematicPlant, Plant, PlantParams, RapierPlant};
