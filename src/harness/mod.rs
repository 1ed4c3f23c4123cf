//! The harness: the controllers a run can name ([`ControllerKind`], the registry), and one
//! run of a map under a whole configuration ([`RunSettings`], [`run_map`]). Everything here
//! sits above `config`; the simulation below it takes only its own blocks.

mod registry;
mod run;

pub use registry::ControllerKind;
pub use run::{RunSettings, run_loop, run_map, run_shared};
