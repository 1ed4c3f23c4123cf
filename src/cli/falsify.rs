//! `falsify`: search a map's neighbourhood for a failure.

use super::{ConfigArg, Controller, DisturbanceArgs, Selection, emit_json, emit_text, map_label, shown};
use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use hybridnav::experiments::falsify::{FalsifySpec, Method, Objective, SearchSpace, falsify};
use hybridnav::experiments::stress::{FailureRun, failure_files, stage_failures};
use hybridnav::files::Outputs;
use hybridnav::harness::RunSettings;
use hybridnav::scenario::{Map, generate};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use std::process::ExitCode;

/// What the search minimises, on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum ObjectiveArg {
    /// The certified minimum clearance.
    Clearance,
    /// The share of the way to the target covered (finds stuck runs).
    Progress,
    /// Minus the time taken (finds slow runs and timeouts).
    Time,
}

/// How the search picks points, on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum MethodArg {
    /// The cross-entropy method.
    Cem,
    /// Uniform random sampling of the same box (the baseline).
    Random,
}

#[derive(Args)]
pub(crate) struct FalsifyArgs {
    /// The map to search around (default: a generated map, `--map-seed`, `--density`,
    /// `--obstacles`).
    map: Option<PathBuf>,
    /// Seed of the generated base map.
    #[arg(long, default_value_t = 0, conflicts_with = "map")]
    map_seed: u64,
    /// Obstacles of the generated base map.
    #[arg(long, default_value_t = 20, conflicts_with = "map")]
    obstacles: usize,
    /// Obstacle spacing of the generated base map.
    #[arg(long, value_enum, default_value = "sparse", conflicts_with = "map")]
    density: super::batch::DensityArg,
    /// Each obstacle's centre moves within ±this on x and y [m].
    #[arg(long = "move", value_name = "METRES", default_value_t = 0.02)]
    move_m: f64,
    /// Each obstacle's radius scales within ×(1 ± this).
    #[arg(long, value_name = "FRACTION", default_value_t = 0.3)]
    resize: f64,
    /// The start moves within ±this [m] (and its heading within ±45°).
    #[arg(long, value_name = "METRES", default_value_t = 0.0)]
    move_start: f64,
    /// The target moves within ±this [m].
    #[arg(long, value_name = "METRES", default_value_t = 0.0)]
    move_target: f64,
    /// What the search minimises.
    #[arg(long, value_enum, default_value = "clearance")]
    objective: ObjectiveArg,
    /// How it picks points.
    #[arg(long, value_enum, default_value = "cem")]
    method: MethodArg,
    /// Episodes in all.
    #[arg(long, default_value_t = 1000)]
    budget: usize,
    /// Points per generation.
    #[arg(long, default_value_t = 20)]
    population: usize,
    /// Seed of the search.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    #[command(flatten)]
    config: ConfigArg,
    /// Action-selection rule (overrides the config).
    #[arg(long, value_enum)]
    selection: Option<Selection>,
    /// Which controller drives.
    #[arg(long, value_enum, default_value = "hybrid")]
    controller: Controller,
    #[command(flatten)]
    disturbance: DisturbanceArgs,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "J")]
    jobs: Option<usize>,
    /// Episodes per shared rapier world (default as `stress`); the results do not depend on it.
    #[arg(long, value_name = "K",
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=4096))]
    world_batch: Option<usize>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Write the failures found (the `--keep` lowest), each shrunk, with its config and replay
    /// command, into this directory.
    #[arg(long, value_name = "DIR")]
    failures: Option<PathBuf>,
    /// How many failures `--failures` and `--html` keep, lowest value first.
    #[arg(long, value_name = "N", default_value_t = 20)]
    keep: usize,
    /// Write an HTML report: the summary, the search curve, the kept failures with replays.
    #[arg(long, value_name = "FILE.html")]
    html: Option<PathBuf>,
}

/// The most episodes one search runs.
const MAX_BUDGET: usize = 10_000_000;

pub(crate) fn falsify_command(args: FalsifyArgs) -> Result<ExitCode> {
    let config = args.disturbance.apply(args.config.load()?)?;
    if !(1..=MAX_BUDGET).contains(&args.budget) {
        bail!("--budget must be 1 to {MAX_BUDGET}");
    }
    if !(2..=10_000).contains(&args.population) {
        bail!("--population must be 2 to 10000");
    }
    let bounded = |name: &str, v: f64, max: f64| {
        if v.is_finite() && (0.0..=max).contains(&v) { Ok(()) } else { bail!("{name} must be 0 to {max} (got {v})") }
    };
    bounded("--move", args.move_m, 1e3)?;
    bounded("--resize", args.resize, 0.99)?;
    bounded("--move-start", args.move_start, 1e3)?;
    bounded("--move-target", args.move_target, 1e3)?;
    let base = match &args.map {
        Some(path) => Map::load(path, config.robot.body_radius)?,
        None => generate(args.map_seed, &config.clutter_spec(args.obstacles, args.density.into()))?,
    };
    let space = SearchSpace {
        move_m: args.move_m,
        resize: args.resize,
        start_move_m: args.move_start,
        target_move_m: args.move_target,
    };
    if space.dimensions(&base) == 0 {
        bail!("nothing to search: the map has no obstacles to move and --move-start/--move-target are 0");
    }
    let mut outputs = Outputs::new();
    outputs.inputs(args.map.as_deref());
    outputs.inputs(args.config.inputs());
    let html = args.html.as_deref().map(|p| outputs.create(p)).transpose()?;
    if let Some(dir) = &args.failures {
        outputs.dir(dir)?;
        Outputs::check_writable(dir)?;
    }
    let pool = super::batch::worker_pool(args.jobs)?;
    let settings = RunSettings::new(config, args.selection.map(Into::into), args.controller.into());
    let spec = FalsifySpec {
        base,
        space,
        objective: match args.objective {
            ObjectiveArg::Clearance => Objective::Clearance,
            ObjectiveArg::Progress => Objective::Progress,
            ObjectiveArg::Time => Objective::Time,
        },
        method: match args.method {
            MethodArg::Cem => Method::Cem,
            MethodArg::Random => Method::Random,
        },
        budget: args.budget,
        population: args.population,
        seed: args.seed,
        settings,
        world_batch: args.world_batch,
        keep: args.keep,
    };
    let bar = ProgressBar::new(args.budget as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} episodes, lowest {msg}, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let tick = |episodes: usize, best: f64| {
        bar.set_position(episodes as u64);
        bar.set_message(format!("{best:.5}"));
    };
    let (report, mut found) = pool.install(|| falsify(&spec, &tick));
    bar.finish_and_clear();
    let label = args.map.as_deref().map_or_else(|| format!("seed-{}", args.map_seed), |p| map_label(&spec.base, p));
    for f in &mut found {
        // Episode numbers as in the JSON and the page (`index`, from 0); no dot, which a file
        // stem would cut at.
        let stem = label.chars().map(|c| if c.is_ascii_alphanumeric() || "_-".contains(c) { c } else { '_' });
        f.map.name = Some(format!("{}-falsify-{}", stem.collect::<String>(), f.episode.index));
        f.episode.map = f.map.name.clone();
    }
    if let Some(dir) = &args.failures {
        let records: Vec<_> = found.iter().map(|f| &f.episode).collect();
        let files = failure_files(dir, &records, &|_| (0, 1));
        let jobs: Vec<_> =
            files.into_iter().zip(&found).map(|(files, f)| (files, &f.episode, &f.map, &spec.settings)).collect();
        pool.install(|| stage_failures(&jobs, args.config.preset_label(), &mut outputs))?;
    }
    let text = hybridnav::output::text::falsify_summary(&report);
    if let Some(slot) = html {
        let runs: Vec<FailureRun> = pool.install(|| {
            use rayon::prelude::*;
            found.par_iter().map(|f| FailureRun::of(&f.map, &f.episode, &spec.settings)).collect()
        });
        let replays = hybridnav::output::html::failure_replays(&runs);
        let curve = hybridnav::output::plot::plot_search(&report)?;
        let episodes: Vec<_> = found.iter().map(|f| f.episode.clone()).collect();
        let page = hybridnav::output::html::falsify_page(&text, &curve, &episodes, &replays);
        outputs.write(slot, page.as_bytes())?;
    }
    outputs.commit()?;
    if let (Some(dir), false) = (&args.failures, found.is_empty()) {
        eprintln!("wrote {} failing maps (and shrunk copies) to {}", found.len(), shown(dir));
    }
    if args.json {
        emit_json(&serde_json::to_string(&report)?)?;
    } else {
        emit_text(&format!("{text}\n"))?;
    }
    Ok(if report.failures > 0 { ExitCode::from(1) } else { ExitCode::SUCCESS })
}
