//! Command-line parsing (clap derive) and dispatch. Flags become validated library values
//! before any work starts; nothing is written unless the inputs were valid.

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use hybridnav::action_selection::SelectionRule;
use hybridnav::episode::{RunSettings, StepRecord, run_map};
use hybridnav::report::RunReport;
use hybridnav::{Config, ControllerKind, Map};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Hybrid fuzzy-sliding mode navigation (Boujelben et al. 2016) on rapier2d, certified by parry2d.
#[derive(Parser)]
#[command(name = "hybridnav", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one map on the rapier2d plant and certify its clearance.
    Run(RunArgs),
    /// Validate a map (and config) without running it.
    Check(CheckArgs),
    /// Tabulate or plot the fuzzy controller's control surface.
    Surface(SurfaceArgs),
}

/// Selection rule on the command line.
#[derive(Clone, Copy, ValueEnum)]
enum Selection {
    /// D ≤ Rc (the paper's rule).
    Proposed,
    /// Dro ≤ Rc (the baseline).
    Standard,
}

impl From<Selection> for SelectionRule {
    fn from(s: Selection) -> Self {
        match s {
            Selection::Proposed => SelectionRule::Proposed,
            Selection::Standard => SelectionRule::Standard,
        }
    }
}

/// Controller on the command line.
#[derive(Clone, Copy, ValueEnum)]
enum Controller {
    /// Fuzzy attraction plus limit-cycle avoidance.
    Hybrid,
    /// Fuzzy attraction alone (ignores obstacles).
    Fuzzy,
}

impl From<Controller> for ControllerKind {
    fn from(c: Controller) -> Self {
        match c {
            Controller::Hybrid => ControllerKind::Hybrid,
            Controller::Fuzzy => ControllerKind::Fuzzy,
        }
    }
}

#[derive(Args)]
struct ConfigArg {
    /// Configuration file (RON); defaults are SPEC's.
    #[arg(long, value_name = "CFG")]
    config: Option<PathBuf>,
}

impl ConfigArg {
    fn load(&self) -> Result<Config> {
        match &self.config {
            Some(path) => Ok(Config::load(path)?),
            None => Ok(Config::default()),
        }
    }
}

#[derive(Args)]
struct RunArgs {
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
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct CheckArgs {
    /// Map file (RON).
    map: PathBuf,
    #[command(flatten)]
    config: ConfigArg,
}

#[derive(Args)]
struct SurfaceArgs {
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

/// Parses the command line and runs the command.
pub fn run() -> Result<ExitCode> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => run_command(args),
        Command::Check(args) => check_command(args),
        Command::Surface(args) => surface_command(args),
    }
}

fn write_file(path: &Path, contents: &[u8]) -> Result<()> {
    std::fs::write(path, contents).with_context(|| format!("{}: cannot write", path.display()))
}

fn map_label(map: &Map, path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    map.display_name(&stem).to_owned()
}

fn run_command(args: RunArgs) -> Result<ExitCode> {
    let config = args.config.load()?;
    let map = Map::load(&args.map, config.robot.body_radius)?;
    let settings = RunSettings::new(
        config,
        args.selection.map(Into::into),
        args.controller.into(),
    );
    let keep = args.trace.is_some() || args.plot.is_some();
    let mut records: Vec<StepRecord> = Vec::new();
    let result = run_map(&map, &settings, |r| {
        if keep {
            records.push(*r);
        }
    });
    let label = map_label(&map, &args.map);
    let c = &settings.config;
    let report = RunReport::new(
        &label,
        c.selection.rule.label(),
        controller_label(settings.controller),
        &result,
    );
    if let Some(path) = &args.trace {
        let mut csv = Vec::new();
        hybridnav::trace::write_trace(&mut csv, &records)?;
        write_file(path, &csv)?;
    }
    if let Some(path) = &args.plot {
        let title = format!(
            "{label}: {} / {} — {}, {}",
            report.controller, report.selection, report.outcome, report.verdict
        );
        let svg = hybridnav::plot::plot_run(
            &map,
            &records,
            c.robot.body_radius,
            c.selection.safety_margin,
            &title,
        )?;
        write_file(path, svg.as_bytes())?;
    }
    if args.json {
        println!("{}", report.to_json());
    } else {
        println!("{}", report.to_text());
    }
    let success = result.outcome == hybridnav::episode::Outcome::Reached
        && result.verdict() != hybridnav::certificate::Verdict::Collision;
    Ok(if success {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn controller_label(kind: ControllerKind) -> &'static str {
    match kind {
        ControllerKind::Hybrid => "hybrid",
        ControllerKind::Fuzzy => "fuzzy",
    }
}

fn check_command(args: CheckArgs) -> Result<ExitCode> {
    let config = args.config.load()?;
    let map = Map::load(&args.map, config.robot.body_radius)?;
    let label = map_label(&map, &args.map);
    let s = &config.selection;
    let rr = config.robot.body_radius;
    let mut overlaps = 0;
    for (i, a) in map.obstacles.iter().enumerate() {
        for b in &map.obstacles[i + 1..] {
            let gap = (a.centre() - b.centre()).norm();
            if gap
                < a.convergence_radius(rr, s.safety_margin)
                    + b.convergence_radius(rr, s.safety_margin)
            {
                overlaps += 1;
            }
        }
    }
    let target = map.target.to_vec();
    let target_inside = map
        .obstacles
        .iter()
        .filter(|o| (target - o.centre()).norm() < o.convergence_radius(rr, s.safety_margin))
        .count();
    println!(
        "{label}: ok, {} obstacles; {} overlapping convergence-circle pairs; target inside {} convergence circles",
        map.obstacles.len(),
        overlaps,
        target_inside
    );
    Ok(ExitCode::SUCCESS)
}

fn surface_command(args: SurfaceArgs) -> Result<ExitCode> {
    let config = args.config.load()?;
    let n = usize::from(args.resolution);
    let attraction = hybridnav::attraction::AttractionController::new(&config);
    let f = &config.fuzzy;
    let points = hybridnav::surface::control_surface(
        &attraction,
        (f.distance_centres[0], f.distance_centres[4]),
        (f.angle_centres[0], f.angle_centres[6]),
        n,
    );
    let csv = hybridnav::surface::surface_csv(&points);
    if let Some(path) = &args.plot {
        let svg = hybridnav::plot::plot_surface(&points, n)?;
        write_file(path, svg.as_bytes())?;
    }
    match &args.csv {
        Some(path) => write_file(path, csv.as_bytes())?,
        None if args.plot.is_none() => print!("{csv}"),
        None => {}
    }
    Ok(ExitCode::SUCCESS)
}
