//! `gen`, `stress` and `merge`: random clutter at scale.

use super::{ConfigArg, Controller, DisturbanceArgs, Selection, emit, write_file};
use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use hybridnav::controller::Tracker;
use hybridnav::experiments::stress::shrink::write_failure;
use hybridnav::experiments::stress::summary::{BatchSettings, UnloadedMap};
use hybridnav::experiments::stress::{Shard, StressReport, StressSpec, run_batch, run_batch_counted};
use hybridnav::experiments::sweep::{SweepParam, run_sweep};
use hybridnav::harness::RunSettings;
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::scenario::clutter::{ClutterSpec, Density, generate};
use hybridnav::scenario::{Map, MapSet};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Obstacle spacing on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum DensityArg {
    /// Convergence circles apart (the paper's assumption).
    Sparse,
    /// Only bodies apart.
    Dense,
}

impl From<DensityArg> for Density {
    fn from(d: DensityArg) -> Self {
        match d {
            DensityArg::Sparse => Density::Sparse,
            DensityArg::Dense => Density::Dense,
        }
    }
}

#[derive(Args)]
pub(crate) struct GenArgs {
    /// Seed: the same seed gives the same map everywhere.
    #[arg(long)]
    seed: u64,
    /// Number of obstacles.
    #[arg(long, default_value_t = 20)]
    obstacles: usize,
    /// Obstacle spacing.
    #[arg(long, value_enum, default_value = "sparse")]
    density: DensityArg,
    /// Output file (default: stdout).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: Option<PathBuf>,
    #[command(flatten)]
    config: ConfigArg,
}

/// The generated map set and the workers, shared by `stress` and `sweep`.
#[derive(Args)]
pub(crate) struct MapSetArgs {
    /// Map files to run instead of generated maps: directories (their *.ron, sorted), globs
    /// (quoted, matches sorted) or files, in the order given.
    #[arg(value_name = "MAPS")]
    map_files: Vec<PathBuf>,
    /// Stop at the first map file that does not load (default: report it by path, run the
    /// rest, exit 2 at the end).
    #[arg(long)]
    strict: bool,
    /// Base seed S (map i gets a seed mixed from S and i, printed with failures).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Obstacles per map.
    #[arg(long, default_value_t = 20)]
    obstacles: usize,
    /// Obstacle spacing.
    #[arg(long, value_enum, default_value = "sparse")]
    density: DensityArg,
    #[command(flatten)]
    config: ConfigArg,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "J")]
    jobs: Option<usize>,
    /// Episodes that share one rapier world, each in its own region (1: a world per
    /// episode; default: 64, fewer for maps of over 64 obstacles, down to 16). The results
    /// do not depend on it.
    #[arg(long, value_name = "K",
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=4096))]
    world_batch: Option<usize>,
}

/// The most maps one process runs: each is generated before the batch starts (about 1 KB
/// apiece), so a larger batch is run as shards (`--shard I/N`).
const MAX_MAPS_PER_PROCESS: usize = 1_000_000;

/// The most episodes one `sweep` or `ablate` runs (maps × rows).
const MAX_EPISODES: usize = 100_000_000;

/// Refuses a batch this process could not hold: `maps` in all, `owned` of them here.
fn check_batch_size(maps: usize, owned: usize) -> Result<()> {
    if maps == 0 {
        bail!("--maps must be at least 1");
    }
    if owned > MAX_MAPS_PER_PROCESS {
        bail!(
            "--maps {maps}: this process would run {owned} maps, at most {MAX_MAPS_PER_PROCESS} fit; split the batch with --shard I/N"
        );
    }
    Ok(())
}

/// Refuses `maps` × `rows` episodes beyond [`MAX_EPISODES`] (or beyond `usize`).
fn check_episode_count(maps: usize, rows: usize) -> Result<()> {
    check_batch_size(maps, maps)?;
    match maps.checked_mul(rows) {
        Some(n) if n <= MAX_EPISODES => Ok(()),
        _ => bail!("{maps} maps × {rows} rows is more than the {MAX_EPISODES} episodes one run holds"),
    }
}

/// The maps of a batch: generated from the seed, or loaded from the files the user named.
struct BatchMaps {
    maps: Vec<(usize, Map)>,
    set: Option<MapSet>,
    unloaded: Vec<UnloadedMap>,
}

impl BatchMaps {
    /// Names each record's map file (for a map set).
    fn label(&self, records: &mut [hybridnav::experiments::stress::EpisodeRecord]) {
        if let Some(set) = &self.set {
            for r in records {
                r.map = Some(set.file(r.index).display().to_string());
            }
        }
    }

    /// Exit status 2 when some map did not load, else `otherwise`.
    fn status(&self, otherwise: ExitCode) -> ExitCode {
        if self.unloaded.is_empty() { otherwise } else { ExitCode::from(2) }
    }
}

impl MapSetArgs {
    /// The named map set, if any files were named.
    fn map_set(&self) -> Result<Option<MapSet>> {
        if self.map_files.is_empty() {
            return Ok(None);
        }
        Ok(Some(MapSet::expand(&self.map_files)?))
    }

    /// The batch's map count: the set's, or `--maps` (default `default`) for generated maps.
    fn count(&self, set: &Option<MapSet>, maps: Option<usize>, default: usize) -> Result<usize> {
        match (set, maps) {
            (Some(_), Some(_)) => bail!("--maps counts generated maps; a map set runs every file it names"),
            (Some(set), None) => Ok(set.len()),
            (None, m) => Ok(m.unwrap_or(default)),
        }
    }

    /// Generates or loads the maps `spec` owns. A file that does not load is reported on
    /// stderr by path and skipped, or, with `--strict`, ends the command.
    fn batch_maps(&self, spec: &StressSpec, set: Option<MapSet>, pool: &rayon::ThreadPool) -> Result<BatchMaps> {
        let Some(set) = set else {
            return Ok(BatchMaps { maps: pool.install(|| spec.generate_all())?, set: None, unloaded: Vec::new() });
        };
        let loaded = set.load(&spec.indices(), spec.settings.config.robot.body_radius);
        let (maps, mut errors) = (loaded.maps, loaded.errors);
        if self.strict && !errors.is_empty() {
            return Err(errors.swap_remove(0).1.into());
        }
        let unloaded = errors
            .into_iter()
            .map(|(index, e)| {
                eprintln!("hybridnav: error: {e}");
                UnloadedMap { index, file: set.file(index).display().to_string(), error: e.to_string() }
            })
            .collect();
        Ok(BatchMaps { maps, set: Some(set), unloaded })
    }

    /// The batch of `maps` maps from `--seed`, `--world-batch` episodes to a rapier world (by
    /// default, the maps' own default).
    fn spec(&self, maps: usize, clutter: ClutterSpec, settings: RunSettings, shard: Shard) -> StressSpec {
        StressSpec { maps, seed: self.seed, clutter, settings, shard, world_batch: self.world_batch }
    }

    /// The worker pool of `--jobs` threads.
    fn pool(&self) -> Result<rayon::ThreadPool> {
        let jobs = self.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        if jobs == 0 {
            bail!("--jobs must be at least 1");
        }
        rayon::ThreadPoolBuilder::new().num_threads(jobs).build().context("cannot start the worker threads")
    }
}

#[derive(Args)]
pub(crate) struct StressArgs {
    /// Number of generated maps M (default 1000).
    #[arg(long)]
    maps: Option<usize>,
    #[command(flatten)]
    set: MapSetArgs,
    /// Action-selection rule (overrides the config).
    #[arg(long, value_enum)]
    selection: Option<Selection>,
    /// Which controller drives.
    #[arg(long, value_enum, default_value = "hybrid")]
    controller: Controller,
    /// Print one JSON object (summary and episodes) on stdout.
    #[arg(long)]
    json: bool,
    /// Write every failing map, and a shrunk copy, into this directory.
    #[arg(long, value_name = "DIR")]
    failures: Option<PathBuf>,
    /// Write a self-contained HTML report page: the summary, a sortable table of episodes,
    /// histograms, and a replay of each failure (the first 100).
    #[arg(long, value_name = "FILE.html")]
    html: Option<PathBuf>,
    /// Run both selection rules on the same maps and compare path lengths.
    #[arg(long)]
    compare: bool,
    /// Also run these controllers on the same maps and compare them (e.g. hybrid,dwa); the
    /// first is the report's main run. With --failures, maps where one succeeds and another
    /// fails are written for the failing one.
    #[arg(long, value_enum, value_delimiter = ',')]
    controllers: Vec<Controller>,
    /// Run only shard I of N (maps whose index ≡ I mod N). Without it, Slurm's
    /// SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT or Kubernetes' JOB_COMPLETION_INDEX
    /// (with --shard-count) are used when set.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Shard count N for an index taken from the environment.
    #[arg(long, value_name = "N")]
    shard_count: Option<usize>,
    /// Print (do not run) a bash script that submits this batch as a Slurm job array of N
    /// shards plus a dependent merge job; needs --results.
    #[arg(long, value_name = "N", requires = "results")]
    slurm: Option<usize>,
    /// Directory for the Slurm shards' reports, logs and `merged.json`.
    #[arg(long, value_name = "DIR", requires = "slurm")]
    results: Option<PathBuf>,
    #[command(flatten)]
    disturbance: DisturbanceArgs,
}

#[derive(Args)]
pub(crate) struct MergeArgs {
    /// Shard reports (`stress --json` outputs).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Print the merged report as JSON (default: the human summary).
    #[arg(long)]
    json: bool,
}

pub(crate) fn gen_command(args: GenArgs) -> Result<ExitCode> {
    let config = args.config.load()?;
    let spec = config.clutter_spec(args.obstacles, args.density.into());
    let map = generate(args.seed, &spec)?;
    let text = format!("{}\n", map.to_ron_string()?);
    match &args.output {
        Some(path) => write_file(path, text.as_bytes())?,
        None => emit(&text)?,
    }
    Ok(ExitCode::SUCCESS)
}

fn resolve_shard(args: &StressArgs) -> Result<Shard> {
    if let Some(text) = &args.shard {
        return Ok(Shard::parse(text)?);
    }
    Ok(Shard::from_env(|k| std::env::var(k).ok(), args.shard_count)?.unwrap_or(Shard::ALL))
}

/// The `stress` arguments of this process without `--slurm N` and `--results DIR`.
fn args_without_slurm() -> Vec<String> {
    let mut out = Vec::new();
    let mut words = std::env::args().skip_while(|a| a != "stress").skip(1);
    while let Some(word) = words.next() {
        match word.as_str() {
            "--json" => {}
            "--slurm" | "--results" => {
                words.next();
            }
            w if w.starts_with("--slurm=") || w.starts_with("--results=") => {}
            _ => out.push(word),
        }
    }
    out
}

pub(crate) fn stress_command(args: StressArgs) -> Result<ExitCode> {
    if let (Some(shards), Some(results)) = (args.slurm, &args.results) {
        if shards == 0 {
            bail!("--slurm must be at least 1");
        }
        if args.shard.is_some() || args.shard_count.is_some() {
            bail!("--slurm sets the shards itself: drop --shard and --shard-count");
        }
        // Check the inputs now, so that the jobs do not all fail later.
        let _ = args.disturbance.apply(args.set.config.load()?)?;
        let exe = std::env::current_exe().context("cannot find this executable")?;
        let results = std::path::absolute(results).context("cannot resolve --results")?;
        let script = super::slurm::script(
            &exe.display().to_string(),
            &args_without_slurm(),
            shards,
            &results.display().to_string(),
        );
        emit(&script)?;
        return Ok(ExitCode::SUCCESS);
    }
    let config = args.disturbance.apply(args.set.config.load()?)?;
    let shard = resolve_shard(&args)?;
    let set = args.set.map_set()?;
    let count = args.set.count(&set, args.maps, 1000)?;
    check_batch_size(count, shard.owned_of(count))?;
    let pool = args.set.pool()?;
    let clutter = config.clutter_spec(args.set.obstacles, args.set.density.into());
    let rule =
        if args.compare { SelectionRule::Proposed } else { args.selection.map_or(config.selection.rule, Into::into) };
    let main = args.controllers.first().copied().unwrap_or(args.controller);
    let settings = RunSettings::new(config, Some(rule), main.into());
    let spec = args.set.spec(count, clutter, settings, shard);
    let fingerprint = set.as_ref().map(MapSet::fingerprint);
    let batch_maps = args.set.batch_maps(&spec, set, &pool)?;
    let maps = &batch_maps.maps;
    if let Some(dir) = &args.failures {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create the failures directory", dir.display()))?;
    }

    let runs = maps.len() * if args.compare { 2 } else { 1 };
    let bar = ProgressBar::new(runs as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} episodes, {per_sec}, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let tick = || bar.inc(1);
    let started = Instant::now();
    let (mut episodes, mut compare_episodes, ran_alone) = pool.install(|| {
        let (main, alone) = run_batch_counted(&spec, maps, rule, &tick);
        let (other, other_alone) =
            if args.compare { run_batch_counted(&spec, maps, SelectionRule::Standard, &tick) } else { (Vec::new(), 0) };
        (main, other, alone + other_alone)
    });
    batch_maps.label(&mut episodes);
    batch_maps.label(&mut compare_episodes);
    let wall = started.elapsed().as_secs_f64();
    bar.finish_and_clear();

    let batch = BatchSettings {
        batch_maps: spec.maps,
        seed: spec.seed,
        obstacles: if fingerprint.is_some() { 0 } else { spec.clutter.obstacles },
        density: if fingerprint.is_some() { "map-set".to_owned() } else { spec.clutter.density.label().to_owned() },
        selection: rule.label().to_owned(),
        controller: spec.settings.controller.label().to_owned(),
        preset: args.set.config.preset_label().to_owned(),
        compare: args.compare,
        map_set: fingerprint,
    };
    let mut report = StressReport::new(batch, (shard != Shard::ALL).then_some(shard), episodes, compare_episodes, wall);
    (report.world_batch, report.ran_alone) = (spec.world_batch_for(maps), ran_alone);
    report.unloaded = batch_maps.unloaded.clone();
    let mut split_failures = Vec::new();
    if args.controllers.len() > 1 {
        let mut runs = vec![(spec.settings.controller.label().to_owned(), report.episodes.clone())];
        for &kind in &args.controllers[1..] {
            let mut other = spec.clone();
            other.settings.controller = kind.into();
            let mut records = pool.install(|| run_batch(&other, maps, rule, &|| {}));
            batch_maps.label(&mut records);
            runs.push((other.settings.controller.label().to_owned(), records));
        }
        let comparison = hybridnav::experiments::stress::summary::ControllerComparison::of(&runs);
        for (k, (name, records)) in runs.iter().enumerate().skip(1) {
            let mut settings = spec.settings.clone();
            settings.controller = args.controllers[k].into();
            // Records come back in index order, like the maps.
            for (r, (_, map)) in records.iter().zip(maps) {
                if comparison.split_maps.contains(&r.index) && r.failed() {
                    split_failures.push((name.clone(), r.clone(), map, settings.clone()));
                }
            }
        }
        report.controllers = Some(comparison);
    }

    if let Some(dir) = &args.failures {
        // Both are in index order: the maps as generated, the episodes as sorted by the report.
        let failing: Vec<_> = maps.iter().zip(&report.episodes).filter(|(_, e)| e.failed()).collect();
        let written: Result<Vec<_>, std::io::Error> = pool.install(|| {
            use rayon::prelude::*;
            let preset = args.set.config.preset_label();
            failing
                .par_iter()
                .map(|((_, map), record)| write_failure(dir, record, map, &spec.settings, preset))
                .collect()
        });
        let written = written.with_context(|| format!("{}: cannot write a failure", dir.display()))?;
        eprintln!("wrote {} failing maps (and shrunk copies) to {}", written.len(), dir.display());
        let preset = args.set.config.preset_label();
        for (name, record, map, settings) in &split_failures {
            let sub = dir.join(name);
            std::fs::create_dir_all(&sub).with_context(|| format!("{}: cannot create", sub.display()))?;
            write_failure(&sub, record, map, settings, preset)
                .with_context(|| format!("{}: cannot write a failure", sub.display()))?;
        }
        if !split_failures.is_empty() {
            eprintln!(
                "wrote {} maps where another controller succeeded, under {}/<controller>/",
                split_failures.len(),
                dir.display()
            );
        }
    }

    if let Some(path) = &args.html {
        let failing: Vec<_> = maps.iter().zip(&report.episodes).filter(|(_, e)| e.failed()).take(MAX_REPLAYS).collect();
        let replays: std::collections::BTreeMap<usize, hybridnav::output::html::ReplayData> = pool.install(|| {
            use rayon::prelude::*;
            failing
                .par_iter()
                .map(|((_, map), record)| (record.index, failure_replay(map, record, &spec.settings)))
                .collect()
        });
        let page = hybridnav::output::html::report_page(&report, &report.to_text(), &replays);
        write_file(path, page.as_bytes())?;
    }
    if args.json {
        emit(&format!("{}\n", serde_json::to_string(&report)?))?;
    } else {
        emit(&format!("{}\n", report.to_text()))?;
    }
    Ok(batch_maps.status(if report.summary.collisions > 0 { ExitCode::from(1) } else { ExitCode::SUCCESS }))
}

/// Failures a report page carries a replay of.
const MAX_REPLAYS: usize = 100;

/// A failing episode run again (the same map, settings and noise seed: the same run) with its
/// steps kept, as a replay.
fn failure_replay(
    map: &hybridnav::scenario::Map,
    record: &hybridnav::experiments::stress::EpisodeRecord,
    batch: &RunSettings,
) -> hybridnav::output::html::ReplayData {
    let settings = hybridnav::experiments::stress::shrink::settings_of(record, batch);
    let mut steps = Vec::new();
    let result = hybridnav::harness::run_map(map, &settings, |r| steps.push(*r));
    let name = record.map.clone().unwrap_or_else(|| format!("map {} (seed {})", record.index, record.seed));
    let title = format!("{name}: {}, {}", result.outcome.label(), result.certificate.verdict.label());
    let planned = hybridnav::guidance::planned_line(map, &settings.config);
    hybridnav::output::html::ReplayData::new(
        &title,
        map,
        &settings.config,
        &result,
        &steps,
        planned.as_ref().map(|l| l.points()),
    )
}

pub(crate) fn merge_command(args: MergeArgs) -> Result<ExitCode> {
    let mut reports = Vec::with_capacity(args.files.len());
    for path in &args.files {
        let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
        let report: StressReport =
            serde_json::from_str(&text).with_context(|| format!("{}: not a `stress --json` report", path.display()))?;
        reports.push(report);
    }
    let merged = StressReport::merge(reports)?;
    if args.json {
        emit(&format!("{}\n", serde_json::to_string(&merged)?))?;
    } else {
        emit(&format!("{}\n", merged.to_text()))?;
    }
    Ok(if merged.summary.collisions > 0 { ExitCode::from(1) } else { ExitCode::SUCCESS })
}

fn sweep_param(text: &str) -> Result<SweepParam, String> {
    SweepParam::ALL.into_iter().find(|p| p.label() == text).ok_or_else(|| {
        let names: Vec<&str> = SweepParam::ALL.iter().map(|p| p.label()).collect();
        format!("expected one of {}", names.join(", "))
    })
}

#[derive(Args)]
pub(crate) struct SweepArgs {
    /// The disturbance parameter to sweep: wheel-noise, wheel-bias, wheelbase-mismatch,
    /// actuator-lag, pose-noise or control-period (0 = every physics step).
    #[arg(long, value_parser = sweep_param)]
    param: SweepParam,
    /// Comma-separated levels, e.g. 0,0.05,0.1,0.2,0.4.
    #[arg(long, value_delimiter = ',', required = true, allow_negative_numbers = true)]
    levels: Vec<f64>,
    /// Comma-separated trackers.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "smc,pid")]
    trackers: Vec<super::TrackerArg>,
    /// Maps per level and tracker.
    /// Generated maps per level and tracker (default 200).
    #[arg(long)]
    maps: Option<usize>,
    #[command(flatten)]
    set: MapSetArgs,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Which controller drives (the trackers apply to the hybrid controller's avoidance).
    #[arg(long, value_enum, default_value = "hybrid")]
    controller: Controller,
    /// Draw success rate against level for each tracker to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
}

pub(crate) fn sweep_command(args: SweepArgs) -> Result<ExitCode> {
    let config = args.set.config.load()?;
    let set = args.set.map_set()?;
    let count = args.set.count(&set, args.maps, 200)?;
    check_episode_count(count, args.levels.len().saturating_mul(args.trackers.len()))?;
    let param = args.param;
    for &level in &args.levels {
        param
            .apply(config.clone(), level)
            .validate()
            .with_context(|| format!("--levels: {level} is not a valid {}", param.label()))?;
    }
    let trackers: Vec<Tracker> = args.trackers.iter().map(|&t| t.into()).collect();
    let pool = args.set.pool()?;
    let clutter = config.clutter_spec(args.set.obstacles, args.set.density.into());
    let settings = RunSettings::new(config, None, args.controller.into());
    let spec = args.set.spec(count, clutter, settings, Shard::ALL);
    let batch_maps = args.set.batch_maps(&spec, set, &pool)?;
    let bar = ProgressBar::new((batch_maps.maps.len() * args.levels.len() * trackers.len()) as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} episodes, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let tick = || bar.inc(1);
    let report = pool.install(|| run_sweep(&spec, &batch_maps.maps, param, &args.levels, &trackers, &tick))?;
    bar.finish_and_clear();
    if let Some(path) = &args.plot {
        write_file(path, hybridnav::output::plot::plot_sweep(&report)?.as_bytes())?;
    }
    if args.json {
        emit(&format!("{}\n", serde_json::to_string(&report)?))?;
    } else {
        emit(&report.to_text())?;
    }
    Ok(batch_maps.status(ExitCode::SUCCESS))
}

#[derive(Args)]
pub(crate) struct AblateArgs {
    /// Number of generated maps M (default 1000; every row runs the same maps).
    #[arg(long)]
    maps: Option<usize>,
    #[command(flatten)]
    set: MapSetArgs,
    /// Action-selection rule for every row (overrides the config).
    #[arg(long, value_enum)]
    selection: Option<Selection>,
    /// Print one JSON object (the rows with their summaries) on stdout.
    #[arg(long)]
    json: bool,
    /// Print the table as Markdown (what the README shows).
    #[arg(long)]
    markdown: bool,
    #[command(flatten)]
    disturbance: DisturbanceArgs,
}

/// The `ablate --json` object.
#[derive(serde::Serialize)]
struct AblationOutput<'a> {
    maps: usize,
    seed: u64,
    obstacles: usize,
    density: &'static str,
    selection: &'static str,
    guidance: &'static str,
    rows: &'a [hybridnav::experiments::ablation::AblationRow],
}

pub(crate) fn ablate_command(args: AblateArgs) -> Result<ExitCode> {
    use hybridnav::experiments::ablation::{ladder, run_ablation, to_markdown};
    let mut config = args.disturbance.apply(args.set.config.load()?)?;
    let set = args.set.map_set()?;
    let count = args.set.count(&set, args.maps, 1000)?;
    check_episode_count(count, hybridnav::experiments::ablation::ladder(&config).len())?;
    if let Some(rule) = args.selection {
        config.selection.rule = rule.into();
    }
    let pool = args.set.pool()?;
    let clutter = config.clutter_spec(args.set.obstacles, args.set.density.into());
    let rungs = ladder(&config);
    let settings = RunSettings::new(config.clone(), None, hybridnav::harness::ControllerKind::Hybrid);
    let spec = args.set.spec(count, clutter, settings, Shard::ALL);
    let batch_maps = args.set.batch_maps(&spec, set, &pool)?;
    let maps = &batch_maps.maps;
    let bar = ProgressBar::new((maps.len() * rungs.len()) as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} episodes, {per_sec}, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let tick = || bar.inc(1);
    let rows = pool.install(|| run_ablation(&spec, maps, &rungs, &tick));
    bar.finish_and_clear();
    let from_files = batch_maps.set.is_some();
    if args.json {
        let output = AblationOutput {
            maps: count,
            seed: args.set.seed,
            obstacles: if from_files { 0 } else { args.set.obstacles },
            density: if from_files { "map-set" } else { spec.clutter.density.label() },
            selection: config.selection.rule.label(),
            guidance: config.guidance.mode.label(),
            rows: &rows,
        };
        emit(&format!("{}\n", serde_json::to_string(&output)?))?;
    } else if args.markdown {
        emit(&to_markdown(&rows))?;
    } else {
        let maps = if from_files {
            format!("{count} maps from files")
        } else {
            format!(
                "{count} {} maps, {} obstacles, seed {}",
                spec.clutter.density.label(),
                args.set.obstacles,
                args.set.seed
            )
        };
        let mut text =
            format!("ablation: {maps}, {}, guidance {}\n", config.selection.rule.label(), config.guidance.mode.label());
        text.push_str(&hybridnav::experiments::ablation::to_text(&rows));
        emit(&text)?;
    }
    Ok(batch_maps.status(ExitCode::SUCCESS))
}
