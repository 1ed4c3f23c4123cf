//! `import barn`: BARN's SDF worlds as RON maps at our robot's scale.

use super::{ConfigArg, emit_text, shown};
use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use hybridnav::files::Outputs;
use hybridnav::scenario::barn;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Subcommand)]
pub(crate) enum ImportKind {
    /// BARN's static worlds (`world_N.world`, Gazebo SDF) and their `path_files/path_N.npy`.
    Barn(BarnArgs),
}

#[derive(Args)]
pub(crate) struct BarnArgs {
    /// World files (`world_N.world`).
    #[arg(required = true)]
    worlds: Vec<PathBuf>,
    /// Output directory: one `barn-N.ron` per world.
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    output: PathBuf,
    /// The radius of the disc our robot plays at full size [m]: the world is scaled by
    /// Rr / this (default the Jackal's half width).
    #[arg(long, default_value_t = barn::JACKAL_HALF_WIDTH)]
    robot_radius: f64,
    /// Directory of `path_N.npy` (default `path_files/` beside each world).
    #[arg(long, value_name = "DIR")]
    paths: Option<PathBuf>,
    #[command(flatten)]
    config: ConfigArg,
}

/// N of `world_N.world`.
fn world_number(path: &Path) -> Result<usize> {
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
    stem.strip_prefix("world_")
        .and_then(|n| n.parse().ok())
        .with_context(|| format!("{}: not a BARN world file name (world_N.world)", shown(path)))
}

pub(crate) fn import_command(kind: ImportKind) -> Result<ExitCode> {
    let ImportKind::Barn(args) = kind;
    if !(args.robot_radius.is_finite() && args.robot_radius > 0.0) {
        bail!("--robot-radius must be finite and > 0 (got {})", args.robot_radius);
    }
    let config = args.config.load()?;
    let scale = config.robot.body_radius / args.robot_radius;
    // Everything is read and checked before anything is written.
    let mut maps = Vec::with_capacity(args.worlds.len());
    let mut inputs = args.worlds.clone();
    inputs.extend(args.config.inputs().map(Path::to_path_buf));
    for world in &args.worlds {
        let n = world_number(world)?;
        let text = hybridnav::error::read_text(world)?;
        let cylinders = barn::cylinders(&text, &world.display().to_string())?;
        let dir = match &args.paths {
            Some(dir) => dir.clone(),
            None => world.parent().unwrap_or(Path::new(".")).join("path_files"),
        };
        let path_file = dir.join(format!("path_{n}.npy"));
        hybridnav::error::regular_file(&path_file)?;
        let bytes = std::fs::read(&path_file).with_context(|| format!("{}: cannot read", shown(&path_file)))?;
        inputs.push(path_file.clone());
        let cells = barn::path_cells(&bytes, &path_file.display().to_string())?;
        let map = barn::map(n, &cylinders, scale, barn::optimal_path_length(&cells));
        map.validate(config.robot.body_radius)
            .with_context(|| format!("{}: the imported map is impossible at this scale", shown(world)))?;
        maps.push((n, map));
    }
    let mut outputs = Outputs::new();
    outputs.inputs(inputs.iter().map(PathBuf::as_path));
    outputs.dir(&args.output)?;
    for (n, map) in &maps {
        let file = args.output.join(format!("barn-{n}.ron"));
        let header = format!(
            "// BARN world {n} (MIT licence, the BARN benchmark), scaled by {scale} = Rr {} / robot radius {}\n",
            config.robot.body_radius, args.robot_radius
        );
        outputs.put(&file, format!("{header}{}\n", map.to_ron_string()?).as_bytes())?;
    }
    outputs.commit()?;
    emit_text(&format!("imported {} BARN worlds into {} (scale {scale:.6})\n", maps.len(), shown(&args.output)))?;
    Ok(ExitCode::SUCCESS)
}
