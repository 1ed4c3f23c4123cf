//! Simulation: the plants the controller drives, disturbances between them, the clearance
//! certificate, and the closed loop of one episode. It reads its own blocks through
//! [`SimParams`] (`&Config` converts into it) and drives any [`crate::interface::Controller`].

mod certificate;
pub mod closed_loop;
mod disturbance;
mod episode;
mod params;
pub mod plant;
pub mod world_batch;

pub use certificate::{Certificate, CertificateReport, Contact, Verdict};
pub use disturbance::{Disturbance, DisturbanceParams};
pub use episode::{
    EpisodeParams, EpisodeResult, Outcome, PlanStatus, PlantKind, SimSettings, StepRecord, run_on, run_with,
};
pub use params::SimParams;
