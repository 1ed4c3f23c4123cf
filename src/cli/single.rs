//! `run`, `check` and `surface`: one map, or the fuzzy controller alone.

use super::{ConfigArg, Controller, DisturbanceArgs, Selection, emit, emit_json, emit_text, map_label};
use anyhow::{Context, Result};

/// The most steps a plot draws (the run's steps evenly thinned to this).
const PLOT_STEPS: usize = 100_000;
/// Frames of a `--gif`, and the time between them.
const GIF_FRAMES: usize = 80;
const GIF_DELAY_MS: u32 = 100;
use clap::Args;
use hybridnav::files::Outputs;
use hybridnav::harness::{RunSettings, run_map};
use hybridnav::output::report::RunReport;
use hybridnav::scenario::Map;
use hybridnav::sim::StepRecord;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub(crate) struct RunArgs {
    /// Map file (RON).
    map: PathBuf,
    #[command(flatten)]
    config: ConfigArg,
    /// Action-selection rule (overrides the config).
    #[arg(long, value_enum)]
    selection: Option<Selection>,
    /// Which controller drives.
    #[arg(long, value_enum, default_value = "hybrid")]
    controller: Controller,
    /// Write one CSV row per step to this file.
    #[arg(long, value_name = "FILE.csv")]
    trace: Option<PathBuf>,
    /// Draw the map and the path to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Write a self-contained HTML replay of the run to this file (scene, controls, plots).
    #[arg(long, value_name = "FILE.html")]
    html: Option<PathBuf>,
    /// Write an animated GIF of the run to this file.
    #[arg(long, value_name = "FILE.gif")]
    gif: Option<PathBuf>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    disturbance: DisturbanceArgs,
    /// Seed of the disturbance noise.
    #[arg(long, default_value_t = 0)]
    noise_seed: u64,
}

#[derive(Args)]
pub(crate) struct CheckArgs {
    /// Map file (RON).
    map: PathBuf,
    #[command(flatten)]
    config: ConfigArg,
}

#[derive(Args)]
pub(crate) struct SurfaceArgs {
    #[command(flatten)]
    config: ConfigArg,
    /// Write the grid as CSV (d,phi,vr,vl); without --csv or --plot it goes to stdout.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Draw VR and VL as two heat maps to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Grid points along each axis (2–1000).
    #[arg(long, default_value_t = 41, value_parser = clap::value_parser!(u16).range(2..=1000))]
    resolution: u16,
}

pub(crate) fn run_command(args: RunArgs) -> Result<ExitCode> {
    let config = args.disturbance.apply(args.config.load()?)?;
    let map = Map::load(&args.map, config.robot.body_radius)?;
    // Every output is staged before the run (a bad path fails now, having written nothing)
    // and appears only when all of them are done.
    let mut outputs = Outputs::new();
    outputs.input(&args.map);
    outputs.inputs(args.config.inputs());
    let mut stage = |path: &Option<PathBuf>| path.as_deref().map(|p| outputs.create(p)).transpose();
    let (trace_slot, plot_slot, html_slot, gif_slot) =
        (stage(&args.trace)?, stage(&args.plot)?, stage(&args.html)?, stage(&args.gif)?);
    let mut settings = RunSettings::new(config, args.selection.map(Into::into), args.controller.into());
    settings.noise_seed = args.noise_seed;
    // The trace streams to its file; the plot keeps at most 100 000 evenly spaced steps.
    let mut trace = match trace_slot {
        Some(slot) => {
            let file = outputs.file(slot).try_clone().context("cannot write the trace")?;
            Some(hybridnav::output::trace::TraceWriter::new(std::io::BufWriter::new(file)))
        }
        None => None,
    };
    let c = &settings.config;
    let max_steps = (c.episode.time_limit / c.plant.time_step).ceil();
    let stride = ((max_steps / PLOT_STEPS as f64).ceil() as usize).max(1);
    let mut records: Vec<StepRecord> = Vec::new();
    let keep_records = args.plot.is_some() || args.html.is_some() || args.gif.is_some();
    let mut step = 0usize;
    let result = run_map(&map, &settings, |r| {
        if let Some(t) = trace.as_mut() {
            t.write(r);
        }
        if keep_records && step.is_multiple_of(stride) {
            records.push(*r);
        }
        step += 1;
    });
    if let (Some(t), Some(path)) = (trace, &args.trace) {
        t.finish().with_context(|| format!("{}: cannot write", super::shown(path)))?;
    }
    let label = map_label(&map, &args.map);
    let report = RunReport::new(&label, args.config.preset(), c.selection.rule, settings.controller, &result);
    let planned = keep_records.then(|| hybridnav::guidance::planned_line(&map, c)).flatten();
    let planned = planned.as_ref().map(|l| l.points());
    let title = format!(
        "{label}: {} / {} — {}, {}",
        report.controller.label(),
        report.selection.label(),
        report.outcome.label(),
        report.verdict.label()
    );
    let (rr, delta) = (c.robot.body_radius, c.selection.safety_margin);
    if let Some(slot) = plot_slot {
        let svg = hybridnav::output::plot::plot_run(&map, &records, planned, rr, delta, &title)?;
        outputs.write(slot, svg.as_bytes())?;
    }
    if let Some(slot) = html_slot {
        let data = hybridnav::output::html::ReplayData::new(&title, &map, c, &result, &records, planned);
        outputs.write(slot, hybridnav::output::html::replay_page(&data).as_bytes())?;
    }
    if let (Some(slot), Some(path)) = (gif_slot, &args.gif) {
        let animation = hybridnav::output::gif::Animation { frames: GIF_FRAMES, delay_ms: GIF_DELAY_MS };
        let set = hybridnav::interface::ObstacleSet::for_map(&map, c);
        let radii: Vec<f64> = (0..set.len()).map(|i| set.convergence_radius(i)).collect();
        let staged = outputs.staged_path(slot);
        hybridnav::output::gif::animate_run(&map, &records, planned, (rr, &radii), staged, animation)
            .with_context(|| format!("{}: cannot write the GIF", super::shown(path)))?;
    }
    outputs.commit()?;
    if args.json {
        emit_json(&report.to_json())?;
    } else {
        emit_text(&format!("{}\n", report.to_text()))?;
    }
    let success =
        result.outcome == hybridnav::sim::Outcome::Reached && result.verdict() != hybridnav::sim::Verdict::Collision;
    Ok(if success { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

pub(crate) fn check_command(args: CheckArgs) -> Result<ExitCode> {
    let config = args.config.load()?;
    let map = Map::load(&args.map, config.robot.body_radius)?;
    let label = map_label(&map, &args.map);
    let check = hybridnav::experiments::check::MapCheck::of(&map, &config);
    emit_text(&hybridnav::output::text::map_check(&label, &check, &config))?;
    Ok(match check.reachability {
        hybridnav::experiments::check::Reachability::Unreachable => ExitCode::from(1),
        _ => ExitCode::SUCCESS,
    })
}

pub(crate) fn surface_command(args: SurfaceArgs) -> Result<ExitCode> {
    let config = args.config.load()?;
    let n = usize::from(args.resolution);
    let attraction = hybridnav::paper::attraction::AttractionController::new(&config.fuzzy, &config.robot);
    let f = &config.fuzzy;
    let points = hybridnav::experiments::surface::control_surface(
        &attraction,
        (f.distance_centres[0], f.distance_centres[4]),
        (f.angle_centres[0], f.angle_centres[6]),
        n,
    );
    let csv = hybridnav::experiments::surface::surface_csv(&points);
    let mut outputs = Outputs::new();
    outputs.inputs(args.config.inputs());
    if let Some(path) = &args.plot {
        let slot = outputs.create(path)?;
        outputs.write(slot, hybridnav::output::plot::plot_surface(&points, n)?.as_bytes())?;
    }
    if let Some(path) = &args.csv {
        outputs.put(path, csv.as_bytes())?;
    }
    outputs.commit()?;
    if args.csv.is_none() && args.plot.is_none() {
        emit(&csv)?;
    }
    Ok(ExitCode::SUCCESS)
}
