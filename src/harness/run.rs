//! One run of a map under a whole configuration and a named controller.

use super::ControllerKind;
use crate::config::Config;
use crate::paper::action_selection::SelectionRule;
use crate::scenario::Map;
use crate::sim::plant::Plant;
use crate::sim::plant::Regions;
use crate::sim::{EpisodeResult, PlantKind, SimSettings, StepRecord, run_on, run_with, world_batch};

/// Everything one run needs besides the map: the config and the choices a CLI user makes.
#[derive(Debug, Clone)]
pub struct RunSettings {
    /// The validated configuration.
    pub config: Config,
    /// Which controller drives.
    pub controller: ControllerKind,
    /// Plant.
    pub plant: PlantKind,
    /// Seed of this run's disturbance noise.
    pub noise_seed: u64,
}

impl RunSettings {
    /// Settings from a config with the selection rule overridden when `rule` is given.
    pub fn new(mut config: Config, rule: Option<SelectionRule>, controller: ControllerKind) -> Self {
        if let Some(rule) = rule {
            config.selection.rule = rule;
        }
        Self { config, controller, plant: PlantKind::Rapier, noise_seed: 0 }
    }

    /// The simulation's part of these settings.
    pub fn sim(&self) -> SimSettings<'_> {
        SimSettings { params: (&self.config).into(), plant: self.plant, noise_seed: self.noise_seed }
    }
}

/// Runs `map` to its end with the controller of `settings.controller` and returns the
/// metrics; `observe` sees every step.
pub fn run_map(map: &Map, settings: &RunSettings, observe: impl FnMut(&StepRecord)) -> EpisodeResult {
    let mut controller = settings.controller.build(&settings.config);
    run_with(map, settings.sim(), controller.as_mut(), observe)
}

/// The closed loop on a plant of the caller's with the controller of `settings.controller`.
pub fn run_loop<P: Plant>(
    plant: &mut P,
    map: &Map,
    settings: &RunSettings,
    observe: impl FnMut(&StepRecord),
) -> EpisodeResult {
    let mut controller = settings.controller.build(&settings.config);
    run_on(plant, map, settings.sim(), controller.as_mut(), observe)
}

/// Runs maps in one shared rapier world of up to `capacity` robots, each with a controller of
/// kind `controller` ([`crate::sim::world_batch::run_shared`], whose contract this is).
#[must_use = "the count of episodes run again alone"]
pub fn run_shared<'a>(
    config: &'a Config,
    controller: ControllerKind,
    regions: Regions,
    capacity: usize,
    next: impl FnMut() -> Option<(usize, &'a Map, u64)>,
    done: impl FnMut(usize, EpisodeResult),
) -> usize {
    let build = || controller.build(config);
    world_batch::run_shared(config.into(), &build, regions, capacity, next, done)
}
