//! Command-line parsing (clap derive) and dispatch. Flags become validated library values
//! before any work starts; nothing is written unless the inputs were valid.

mod batch;
mod falsify;
mod import;
mod single;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use hybridnav::config::Config;
use hybridnav::config::Preset;
use hybridnav::harness::ControllerKind;
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::scenario::Map;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Hybrid fuzzy-sliding mode navigation (Boujelben et al. 2016) on rapier2d, certified by parry2d.
pub(crate) use batch::{AblateArgs, GenArgs, MergeArgs, StressArgs, SweepArgs};
pub(crate) use single::{CheckArgs, RunArgs, SurfaceArgs};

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
    /// Write a seeded random cluttered map.
    Gen(GenArgs),
    /// Run many generated maps in parallel and summarise them.
    Stress(StressArgs),
    /// Search a map's neighbourhood for a failure (cross-entropy method, or random sampling).
    Falsify(falsify::FalsifyArgs),
    /// Combine `stress --json` shard reports into the unsharded summary.
    Merge(MergeArgs),
    /// Time the controller, plant and certificate on this machine (a few seconds).
    Bench(BenchArgs),
    /// Sweep one disturbance over levels, per tracker, on the same maps.
    Sweep(SweepArgs),
    /// What each extension buys: the paper preset, extensions added one at a time, the
    /// default with each left out, and k2 = 1, all on the same maps.
    Ablate(AblateArgs),
    /// Print the effective configuration (the preset, overlaid with --config) as RON.
    Config(ConfigCommandArgs),
    /// Import a benchmark's worlds as maps.
    #[command(subcommand)]
    Import(import::ImportKind),
}

#[derive(Args)]
pub(crate) struct ConfigCommandArgs {
    #[command(flatten)]
    config: ConfigArg,
}

#[derive(Args)]
pub(crate) struct BenchArgs {
    #[command(flatten)]
    config: ConfigArg,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

/// Selection rule on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum Selection {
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
pub(crate) enum Controller {
    /// Fuzzy attraction plus limit-cycle avoidance.
    Hybrid,
    /// Fuzzy attraction alone (ignores obstacles).
    Fuzzy,
    /// The Dynamic Window Approach baseline.
    Dwa,
}

impl From<Controller> for ControllerKind {
    fn from(c: Controller) -> Self {
        match c {
            Controller::Hybrid => ControllerKind::Hybrid,
            Controller::Fuzzy => ControllerKind::Fuzzy,
            Controller::Dwa => ControllerKind::Dwa,
        }
    }
}

/// Preset on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum PresetArg {
    /// The paper as published: every extension off but those its scenes need.
    Paper,
    /// The paper plus all of hybridnav's extensions (the default).
    Hybridnav,
}

impl From<PresetArg> for Preset {
    fn from(p: PresetArg) -> Self {
        match p {
            PresetArg::Paper => Preset::Paper,
            PresetArg::Hybridnav => Preset::Hybridnav,
        }
    }
}

#[derive(Args)]
pub(crate) struct ConfigArg {
    /// Configuration file (RON), read over the preset: what it leaves out is the preset's.
    #[arg(long, value_name = "CFG")]
    pub(crate) config: Option<PathBuf>,
    /// Starting configuration: `paper` (as published) or `hybridnav` (the default).
    #[arg(long, value_enum, default_value = "hybridnav")]
    pub(crate) preset: PresetArg,
    /// Global guidance, over the config's `guidance.mode`: `none` (purely reactive) or
    /// `roadmap` (a tangent-graph path followed through a carrot).
    #[arg(long, value_enum)]
    pub(crate) guidance: Option<GuidanceArg>,
}

/// Guidance on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum GuidanceArg {
    /// Purely reactive (the paper).
    None,
    /// Shortest path over the known obstacles (tangent graph).
    Roadmap,
}

impl ConfigArg {
    pub(crate) fn load(&self) -> Result<Config> {
        let base = Config::preset(self.preset.into());
        let mut config = match &self.config {
            Some(path) => Config::load_over(path, &base)?,
            None => base,
        };
        if let Some(g) = self.guidance {
            config.guidance.mode = match g {
                GuidanceArg::None => hybridnav::guidance::GuidanceMode::None,
                GuidanceArg::Roadmap => hybridnav::guidance::GuidanceMode::Roadmap,
            };
        }
        Ok(config)
    }

    /// The files this reads: the `--config` file, if any.
    pub(crate) fn inputs(&self) -> impl Iterator<Item = &Path> {
        self.config.as_deref().into_iter()
    }

    /// The preset the config is read over.
    pub(crate) fn preset(&self) -> Preset {
        Preset::from(self.preset)
    }

    /// The preset's name, for reports and replay lines.
    pub(crate) fn preset_label(&self) -> &'static str {
        self.preset().label()
    }
}

/// Path follower on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum TrackerArg {
    /// The paper's sliding-mode law.
    Smc,
    /// The PID baseline.
    Pid,
}

impl From<TrackerArg> for hybridnav::controller::Tracker {
    fn from(t: TrackerArg) -> Self {
        match t {
            TrackerArg::Smc => Self::Smc,
            TrackerArg::Pid => Self::Pid,
        }
    }
}

/// Disturbance and tracker options shared by `run` and `stress`; each overrides the config.
#[derive(Args)]
pub(crate) struct DisturbanceArgs {
    /// Gaussian wheel noise, σ as a fraction of the command.
    #[arg(long, value_name = "SIGMA", allow_negative_numbers = true)]
    wheel_noise: Option<f64>,
    /// Constant right-wheel bias, as a fraction of its command.
    #[arg(long, value_name = "FRACTION", allow_negative_numbers = true)]
    wheel_bias: Option<f64>,
    /// Plant wheel base = (1 + FRACTION) × the controller's.
    #[arg(long, value_name = "FRACTION", allow_negative_numbers = true)]
    wheelbase_mismatch: Option<f64>,
    /// First-order actuator lag τ \[s\].
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    actuator_lag: Option<f64>,
    /// Gaussian noise on the measured position, σ \[m\].
    #[arg(long, value_name = "METRES", allow_negative_numbers = true)]
    pose_noise: Option<f64>,
    /// Control period \[s\], a multiple of the physics step.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    control_period: Option<f64>,
    /// Path follower during avoidance.
    #[arg(long, value_enum)]
    tracker: Option<TrackerArg>,
}

impl DisturbanceArgs {
    /// The config with these options applied, validated again.
    pub(crate) fn apply(&self, mut config: Config) -> Result<Config> {
        let d = &mut config.disturbance;
        let set = |slot: &mut f64, value: Option<f64>| {
            if let Some(v) = value {
                *slot = v;
            }
        };
        set(&mut d.wheel_noise, self.wheel_noise);
        set(&mut d.wheel_bias, self.wheel_bias);
        set(&mut d.wheelbase_mismatch, self.wheelbase_mismatch);
        set(&mut d.actuator_lag, self.actuator_lag);
        set(&mut d.pose_noise, self.pose_noise);
        if self.control_period.is_some() {
            d.control_period = self.control_period;
        }
        if let Some(t) = self.tracker {
            config.tracking.tracker = t.into();
        }
        config.validate().context("invalid option")?;
        Ok(config)
    }
}

/// Parses the command line and runs the command.
pub fn run() -> Result<ExitCode> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => single::run_command(args),
        Command::Check(args) => single::check_command(args),
        Command::Surface(args) => single::surface_command(args),
        Command::Gen(args) => batch::gen_command(args),
        Command::Stress(args) => batch::stress_command(args),
        Command::Merge(args) => batch::merge_command(args),
        Command::Falsify(args) => falsify::falsify_command(args),
        Command::Bench(args) => bench_command(args),
        Command::Sweep(args) => batch::sweep_command(args),
        Command::Ablate(args) => batch::ablate_command(args),
        Command::Import(kind) => import::import_command(kind),
        Command::Config(args) => {
            let text = args.config.load()?.to_ron_string().context("cannot write the config as RON")?;
            emit_text(&format!("{text}\n"))?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// Writes `text` to stdout; a closed pipe (`| head`) ends the output quietly.
pub(crate) fn emit(text: &str) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e).context("cannot write to stdout"),
        _ => Ok(()),
    }
}

/// Writes one JSON document and a newline to stdout, the control characters JSON leaves raw
/// escaped ([`hybridnav::escape::inert_json`]).
pub(crate) fn emit_json(json: &str) -> Result<()> {
    emit(&format!("{}\n", hybridnav::escape::inert_json(json)))
}

/// Writes text for a person to stdout, every control character but the newline escaped
/// ([`hybridnav::escape::printable_lines`]): nothing from a file acts on the terminal.
pub(crate) fn emit_text(text: &str) -> Result<()> {
    emit(&hybridnav::escape::printable_lines(text))
}

/// The map's name (or the file's stem), printable on one line.
pub(crate) fn map_label(map: &Map, path: &Path) -> String {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    hybridnav::escape::printable(map.display_name(&stem)).into_owned()
}

/// A path as shown in a message: printable on one line.
pub(crate) fn shown(path: &Path) -> String {
    hybridnav::escape::printable(&path.display().to_string()).into_owned()
}

fn bench_command(args: BenchArgs) -> Result<ExitCode> {
    let config = args.config.load()?;
    let b = hybridnav::experiments::bench::quick_bench(&config);
    if args.json {
        emit_json(&serde_json::to_string(&b)?)?;
    } else {
        emit_text(&hybridnav::output::text::bench_table(&b))?;
    }
    Ok(ExitCode::SUCCESS)
}
