//! Shared helpers: shipped maps, runs on either plant.

use hybridnav::config::Config;
use hybridnav::config::Preset;
use hybridnav::harness::ControllerKind;
use hybridnav::harness::{RunSettings, run_map};
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::scenario::Map;
use hybridnav::sim::{EpisodeResult, PlantKind, StepRecord};
use std::path::{Path, PathBuf};

/// Path of a shipped map.
pub fn map_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("maps").join(name)
}

/// Every shipped map.
pub fn shipped_maps() -> Vec<PathBuf> {
    let mut maps: Vec<PathBuf> = std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("maps"))
        .expect("maps/ exists")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    maps.sort();
    maps
}

/// Loads a shipped map with the default body radius.
pub fn load(name: &str) -> Map {
    Map::load(&map_path(name), Config::default().robot.body_radius).expect("shipped map loads")
}

/// Runs `map` with the default config, the given rule, controller and plant; keeps the trace.
pub fn run(
    map: &Map,
    rule: SelectionRule,
    controller: ControllerKind,
    plant: PlantKind,
) -> (EpisodeResult, Vec<StepRecord>) {
    run_with(map, &Config::default(), rule, controller, plant)
}

/// Both presets, named.
pub fn presets() -> [(&'static str, Config); 2] {
    [("paper", Config::preset(Preset::Paper)), ("hybridnav", Config::preset(Preset::Hybridnav))]
}

/// Runs `map` with `config`, the given rule, controller and plant; keeps the trace.
pub fn run_with(
    map: &Map,
    config: &Config,
    rule: SelectionRule,
    controller: ControllerKind,
    plant: PlantKind,
) -> (EpisodeResult, Vec<StepRecord>) {
    let mut settings = RunSettings::new(config.clone(), Some(rule), controller);
    settings.plant = plant;
    let mut records = Vec::new();
    let result = run_map(map, &settings, |r| records.push(*r));
    (result, records)
}

/// proptest settings for this suite: `cases` cases from a fixed seed, so that CI runs the same
/// cases every time (set `PROPTEST_RNG_SEED` to explore others).
pub fn proptest_config(cases: u32) -> proptest::test_runner::Config {
    let rng_seed = match std::env::var("PROPTEST_RNG_SEED").ok().and_then(|s| s.parse().ok()) {
        Some(seed) => proptest::test_runner::RngSeed::Fixed(seed),
        None => proptest::test_runner::RngSeed::Fixed(0x5eed_2016),
    };
    proptest::test_runner::Config { cases, rng_seed, ..proptest::test_runner::Config::default() }
}
