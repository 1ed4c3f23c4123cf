//! `gen`, `stress` and `merge`: random clutter at scale.

use super::{ConfigArg, Controller, DisturbanceArgs, Selection, emit, emit_json, emit_text, shown};
use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use hybridnav::controller::Tracker;
use hybridnav::experiments::stress::{
    BatchPlan, BatchSettings, EpisodeRecord, MapSource, Shard, StressReport, StressSpec, UnloadedMap, rerun_failures,
    run_stress, write_failures,
};
use hybridnav::experiments::sweep::{SweepParam, run_sweep};
use hybridnav::files::Outputs;
use hybridnav::harness::ControllerKind;
use hybridnav::harness::RunSettings;
use hybridnav::output::html::failure_replays;
use hybridnav::output::text::{ablation_markdown, ablation_table, stress_summary, sweep_table};
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::scenario::{ClutterSpec, Density, generate};
use hybridnav::scenario::{Map, MapSet};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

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
    /// Stop at the first map file that does not load, or at a `*.ron` entry of a directory
    /// or glob that is no regular file (default: report it by path, run the rest, exit 2 at
    /// the end).
    #[arg(long, requires = "map_files")]
    strict: bool,
    /// Base seed S of generated maps (map i gets a seed mixed from S and i, printed with
    /// failures).
    #[arg(long, default_value_t = 0, conflicts_with = "map_files")]
    seed: u64,
    /// Obstacles per generated map.
    #[arg(long, default_value_t = 20, conflicts_with = "map_files")]
    obstacles: usize,
    /// Obstacle spacing of generated maps.
    #[arg(long, value_enum, default_value = "sparse", conflicts_with = "map_files")]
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
    /// The named map set, if any files were named. What a directory or glob skipped is
    /// reported on stderr, or, with `--strict`, ends the command.
    fn map_set(&self) -> Result<Option<MapSet>> {
        if self.map_files.is_empty() {
            return Ok(None);
        }
        let set = MapSet::expand(&self.map_files)?;
        if let Some(first) = set.skipped.first() {
            if self.strict {
                bail!("{first} (--strict)");
            }
            for skipped in &set.skipped {
                eprintln!("hybridnav: warning: {skipped}");
            }
        }
        Ok(Some(set))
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
                eprintln!("hybridnav: error: {}", hybridnav::escape::printable(&e.to_string()));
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
        worker_pool(self.jobs)
    }
}

/// The worker pool of `--jobs J` threads (default: all cores).
pub(crate) fn worker_pool(jobs: Option<usize>) -> Result<rayon::ThreadPool> {
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        bail!("--jobs must be at least 1");
    }
    rayon::ThreadPoolBuilder::new().num_threads(jobs).build().context("cannot start the worker threads")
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
    #[arg(long, value_enum, default_value = "hybrid", conflicts_with = "controllers")]
    controller: Controller,
    /// Print one JSON object (summary and episodes) on stdout.
    #[arg(long, conflicts_with = "slurm")]
    json: bool,
    /// Write every failing map, and a shrunk copy, into this directory (never over an
    /// existing file: a name already taken gets `-2`, `-3`, …).
    #[arg(long, value_name = "DIR")]
    failures: Option<PathBuf>,
    /// Write a self-contained HTML report page: the summary, a sortable table of episodes,
    /// histograms, and a replay of each failure (the first 100).
    #[arg(long, value_name = "FILE.html", conflicts_with = "slurm")]
    html: Option<PathBuf>,
    /// Run both selection rules on the same maps and compare path lengths.
    #[arg(long, conflicts_with = "selection")]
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
    #[arg(long, value_name = "N", conflicts_with = "shard")]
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
        Some(path) => {
            let mut outputs = Outputs::new();
            outputs.inputs(args.config.inputs());
            outputs.put(path, text.as_bytes())?;
            outputs.commit()?;
        }
        None => emit(&text)?,
    }
    Ok(ExitCode::SUCCESS)
}

fn resolve_shard(args: &StressArgs) -> Result<Shard> {
    if let Some(text) = &args.shard {
        return Ok(Shard::parse(text)?);
    }
    match Shard::from_env(|k| std::env::var(k).ok(), args.shard_count)? {
        Some(shard) => Ok(shard),
        None if args.shard_count.is_some() => bail!(
            "--shard-count is the count for an index from the environment, and neither JOB_COMPLETION_INDEX nor SLURM_ARRAY_TASK_ID is set: pass --shard I/N"
        ),
        None => Ok(Shard::ALL),
    }
}

/// Options of `stress` whose values are paths, made absolute in a Slurm script (with the map
/// files, the positional arguments).
const PATH_OPTIONS: [&str; 2] = ["config", "failures"];

/// The `stress` arguments of this process for a Slurm task: without `--slurm N`, `--results
/// DIR` and `--json`, every path (map files, `--config`, `--failures`) absolute. Which words
/// take a value is read from the command's own definition, so every option passes through.
fn task_arguments() -> Result<Vec<String>> {
    let command = StressArgs::augment_args(clap::Command::new("stress"));
    let takes_value = |long: &str| -> Option<(bool, bool)> {
        command.get_arguments().find(|a| a.get_long() == Some(long)).map(|a| {
            let id = a.get_id().as_str();
            (a.get_action().takes_values(), PATH_OPTIONS.contains(&id))
        })
    };
    let absolute = |word: &str| -> Result<String> {
        let path = std::path::absolute(word).with_context(|| format!("{word}: cannot make the path absolute"))?;
        path.into_os_string().into_string().map_err(|p| anyhow::anyhow!("{}: not UTF-8", p.to_string_lossy()))
    };
    let mut out = Vec::new();
    // `hybridnav stress …`: the command has no options of its own, so the words of `stress`
    // start at the third.
    let words: Vec<String> = std::env::args_os()
        .skip(2)
        .map(|w| {
            w.into_string()
                .map_err(|w| anyhow::anyhow!("{}: a Slurm script takes UTF-8 arguments only", w.to_string_lossy()))
        })
        .collect::<Result<_>>()?;
    let mut words = words.into_iter();
    let mut positional_only = false;
    while let Some(word) = words.next() {
        if positional_only || !word.starts_with("--") {
            out.push(absolute(&word)?);
            continue;
        }
        if word == "--" {
            positional_only = true;
            out.push(word);
            continue;
        }
        let (name, inline) = match word[2..].split_once('=') {
            Some((name, value)) => (name.to_owned(), Some(value.to_owned())),
            None => (word[2..].to_owned(), None),
        };
        let (value_taken, is_path) = takes_value(&name).unwrap_or((false, false));
        let value = match (&inline, value_taken) {
            (Some(v), _) => Some(v.clone()),
            (None, true) => words.next(),
            (None, false) => None,
        };
        if matches!(name.as_str(), "slurm" | "results" | "json") {
            continue;
        }
        out.push(format!("--{name}"));
        if let Some(v) = value {
            out.push(if is_path { absolute(&v)? } else { v });
        }
    }
    Ok(out)
}

/// `--slurm N --results DIR`: the inputs checked as a run would check them (config, options,
/// each shard's size, every map generating or loading), then the submission script printed.
fn slurm_command(args: &StressArgs, shards: usize, results: &Path) -> Result<ExitCode> {
    if shards == 0 {
        bail!("--slurm must be at least 1");
    }
    if args.shard.is_some() || args.shard_count.is_some() {
        bail!("--slurm sets the shards itself: drop --shard and --shard-count");
    }
    let results = std::path::absolute(results).context("cannot resolve --results")?;
    let results = results.to_str().context("--results: the path is not UTF-8")?.to_owned();
    if results.contains(['%', '\\']) {
        bail!(
            "--results {}: Slurm reads % and \\ in a log path as patterns; choose a directory without them",
            shown(Path::new(&results))
        );
    }
    let job = StressJob::prepare(args, Shard::new(0, shards).unwrap_or(Shard::ALL))?;
    // Every map of the whole batch, checked and dropped (not held: the batch may be larger
    // than one process holds).
    let whole = StressSpec { shard: Shard::ALL, ..job.spec.clone() };
    match &job.set {
        None => job.pool.install(|| whole.check_all())?,
        Some(set) => {
            let body_radius = whole.settings.config.robot.body_radius;
            let errors = job.pool.install(|| set.check_all(body_radius));
            if let Some(first) = errors.first() {
                bail!("{first}: every map of a Slurm batch must load ({} do not)", errors.len());
            }
        }
    }
    let exe = std::env::current_exe().context("cannot find this executable")?;
    let exe = exe.to_str().context("the executable's path is not UTF-8")?.to_owned();
    emit(&hybridnav::experiments::stress::slurm::script(&exe, &task_arguments()?, shards, &results))?;
    Ok(ExitCode::SUCCESS)
}

/// A `stress` batch with every input checked and every output staged: what runs, or what a
/// Slurm script submits.
struct StressJob {
    spec: StressSpec,
    set: Option<MapSet>,
    rule: SelectionRule,
    pool: rayon::ThreadPool,
    outputs: Outputs,
    html: Option<hybridnav::files::Slot>,
}

impl StressJob {
    /// Loads the config, checks the options and the size of `shard`, and stages the outputs
    /// (`--html`, the `--failures` directory) before anything runs.
    fn prepare(args: &StressArgs, shard: Shard) -> Result<Self> {
        let config = args.disturbance.apply(args.set.config.load()?)?;
        let set = args.set.map_set()?;
        let count = args.set.count(&set, args.maps, 1000)?;
        check_batch_size(count, shard.owned_of(count))?;
        check_controllers(&args.controllers)?;
        let mut outputs = Outputs::new();
        outputs.inputs(args.set.config.inputs());
        if let Some(set) = &set {
            outputs.inputs(set.files.iter().map(PathBuf::as_path));
        }
        let html = args.html.as_deref().map(|p| outputs.create(p)).transpose()?;
        if let (Some(dir), None) = (&args.failures, args.slurm) {
            outputs.dir(dir)?;
            Outputs::check_writable(dir)?;
        }
        let pool = args.set.pool()?;
        let clutter = config.clutter_spec(args.set.obstacles, args.set.density.into());
        let rule = if args.compare {
            SelectionRule::Proposed
        } else {
            args.selection.map_or(config.selection.rule, Into::into)
        };
        let main = args.controllers.first().copied().unwrap_or(args.controller);
        let settings = RunSettings::new(config, Some(rule), main.into());
        let spec = args.set.spec(count, clutter, settings, shard);
        Ok(Self { spec, set, rule, pool, outputs, html })
    }
}

/// Refuses a controller named twice in `--controllers`.
fn check_controllers(controllers: &[Controller]) -> Result<()> {
    for (k, c) in controllers.iter().enumerate() {
        if controllers[..k].iter().any(|earlier| ControllerKind::from(*earlier) == ControllerKind::from(*c)) {
            bail!("--controllers names {} twice", ControllerKind::from(*c).label());
        }
    }
    Ok(())
}

pub(crate) fn stress_command(args: StressArgs) -> Result<ExitCode> {
    if let (Some(shards), Some(results)) = (args.slurm, &args.results) {
        return slurm_command(&args, shards, results);
    }
    let shard = resolve_shard(&args)?;
    let StressJob { spec, set, rule, pool, mut outputs, html } = StressJob::prepare(&args, shard)?;
    let fingerprint = set.as_ref().map(MapSet::fingerprint);
    let batch_maps = args.set.batch_maps(&spec, set, &pool)?;
    let maps = &batch_maps.maps;

    let runs = maps.len() * if args.compare { 2 } else { 1 };
    let bar = ProgressBar::new(runs as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} episodes, {per_sec}, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let tick = || bar.inc(1);
    let others: Vec<ControllerKind> = args.controllers.iter().skip(1).map(|&c| c.into()).collect();
    let batch = BatchSettings {
        batch_maps: spec.maps,
        seed: spec.seed,
        obstacles: if fingerprint.is_some() { 0 } else { spec.clutter.obstacles },
        density: if fingerprint.is_some() { MapSource::MapSet } else { MapSource::generated(spec.clutter.density) },
        selection: rule,
        controller: spec.settings.controller,
        preset: args.set.config.preset(),
        compare: args.compare,
        map_set: fingerprint,
        other_controllers: others.clone(),
        config: spec.settings.config.clone(),
    };
    let plan = BatchPlan { spec: &spec, maps, rule, compare: args.compare, others: &others };
    let label = |records: &mut [EpisodeRecord]| batch_maps.label(records);
    let outcome = pool.install(|| run_stress(&plan, batch, batch_maps.unloaded.clone(), &label, &tick));
    bar.finish_and_clear();
    let report = &outcome.report;

    let written = match &args.failures {
        Some(dir) => {
            let preset = args.set.config.preset_label();
            Some(pool.install(|| {
                write_failures(dir, &outcome, maps, &spec.settings, preset, batch_maps.set.as_ref(), &mut outputs)
            })?)
        }
        None => None,
    };
    if let Some(slot) = html {
        let runs = pool.install(|| rerun_failures(maps, report, &spec.settings, MAX_REPLAYS));
        let replays = failure_replays(&runs);
        let page = hybridnav::output::html::report_page(report, &stress_summary(report), &replays);
        outputs.write(slot, page.as_bytes())?;
    }
    outputs.commit()?;
    if let (Some(written), Some(dir)) = (written, &args.failures) {
        eprintln!("wrote {} failing maps (and shrunk copies) to {}", written.failing, shown(dir));
        if written.split > 0 {
            eprintln!(
                "wrote {} maps where another controller succeeded, under {}/<controller>/",
                written.split,
                shown(dir)
            );
        }
    }
    if args.json {
        emit_json(&serde_json::to_string(report)?)?;
    } else {
        emit_text(&format!("{}\n", stress_summary(report)))?;
    }
    Ok(batch_maps.status(if report.summary.collisions > 0 { ExitCode::from(1) } else { ExitCode::SUCCESS }))
}

/// Failures a report page carries a replay of.
const MAX_REPLAYS: usize = 100;

/// The largest shard report `merge` reads \[bytes\]: a shard of a million maps with a second
/// controller is about 1 GB.
const MAX_SHARD_BYTES: u64 = 4 << 30;

pub(crate) fn merge_command(args: MergeArgs) -> Result<ExitCode> {
    let mut reports = Vec::with_capacity(args.files.len());
    for path in &args.files {
        let meta = hybridnav::error::regular_file(path)?;
        if meta.len() > MAX_SHARD_BYTES {
            bail!("{}: {} bytes: shard reports over {MAX_SHARD_BYTES} bytes are not read", shown(path), meta.len());
        }
        let file = std::fs::File::open(path).with_context(|| format!("{}: cannot read", shown(path)))?;
        let reader = std::io::BufReader::new(std::io::Read::take(file, MAX_SHARD_BYTES + 1));
        let report: StressReport = serde_json::from_reader(reader)
            .with_context(|| format!("{}: not a `stress --json` report of this version", shown(path)))?;
        reports.push((shown(path), report));
    }
    let merged = StressReport::merge_named(reports)?;
    if args.json {
        emit_json(&serde_json::to_string(&merged)?)?;
    } else {
        emit_text(&format!("{}\n", stress_summary(&merged)))?;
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
    let mut outputs = Outputs::new();
    outputs.inputs(args.set.config.inputs());
    if let Some(set) = &set {
        outputs.inputs(set.files.iter().map(PathBuf::as_path));
    }
    let plot = args.plot.as_deref().map(|p| outputs.create(p)).transpose()?;
    let batch_maps = args.set.batch_maps(&spec, set, &pool)?;
    let bar = ProgressBar::new((batch_maps.maps.len() * args.levels.len() * trackers.len()) as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} episodes, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let tick = || bar.inc(1);
    let report = pool.install(|| run_sweep(&spec, &batch_maps.maps, param, &args.levels, &trackers, &tick))?;
    bar.finish_and_clear();
    if let Some(slot) = plot {
        outputs.write(slot, hybridnav::output::plot::plot_sweep(&report)?.as_bytes())?;
    }
    outputs.commit()?;
    if args.json {
        emit_json(&serde_json::to_string(&report)?)?;
    } else {
        emit_text(&sweep_table(&report))?;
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
    /// Print the table as Markdown (what docs/extensions.md shows).
    #[arg(long, conflicts_with = "json")]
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
    use hybridnav::experiments::ablation::{ladder, run_ablation};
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
        emit_json(&serde_json::to_string(&output)?)?;
    } else if args.markdown {
        emit_text(&ablation_markdown(&rows))?;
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
        text.push_str(&ablation_table(&rows));
        emit_text(&text)?;
    }
    Ok(batch_maps.status(ExitCode::SUCCESS))
}
