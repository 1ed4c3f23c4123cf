//! BARN import, BARN maps in batches, and batches over map sets (directories, files).

use hybridnav::experiments::stress::StressReport;
use hybridnav::scenario::barn;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn hybridnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hybridnav"))
        .args(args)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("JOB_COMPLETION_INDEX")
        .output()
        .expect("binary runs")
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hybridnav-barn-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn report(out: &Output) -> StressReport {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)))
}

/// A real BARN world (`tests/barn/world_0.world`, MIT licence) imports to its 209 cylinders of
/// radius 0.075 m at the positions of its `<state>`, scaled by Rr / 0.215, with BARN's start,
/// goal and optimal path (43 cells of `path_0.npy`).
#[test]
fn a_real_barn_world_imports_with_its_cylinders_start_goal_and_optimal_path() {
    let world = root().join("tests/barn/world_0.world");
    let out_dir = scratch("import");
    let out = hybridnav(&["import", "barn", world.to_str().unwrap(), "-o", out_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let map = hybridnav::scenario::Map::load(&out_dir.join("barn-0.ron"), 0.035).expect("the imported map loads");
    let k = 0.035 / 0.215;
    assert_eq!(map.obstacles.len(), 209);
    let first = map.obstacles[0];
    let last = map.obstacles[208];
    assert!((first.x + 0.075 * k).abs() < 1e-12 && (first.y - 0.075 * k).abs() < 1e-12, "{first:?}");
    assert!((last.x + 0.075 * k).abs() < 1e-12 && (last.y - 9.525 * k).abs() < 1e-12, "{last:?}");
    assert!(map.obstacles.iter().all(|o| (o.radius - 0.075 * k).abs() < 1e-12));
    assert!((map.start.x + 2.25 * k).abs() < 1e-12 && (map.start.y - 3.0 * k).abs() < 1e-12);
    assert!((map.start.heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert!((map.target.x + 2.25 * k).abs() < 1e-12 && (map.target.y - 13.0 * k).abs() < 1e-12);
    let info = map.barn.expect("BARN info");
    assert_eq!(info.world, 0);
    let cells =
        barn::path_cells(&std::fs::read(root().join("tests/barn/path_files/path_0.npy")).unwrap(), "p").unwrap();
    assert_eq!(cells.len(), 43);
    let optimal = barn::optimal_path_length(&cells);
    assert!(optimal >= 10.0, "at least the straight 10 m: {optimal}");
    assert!((info.optimal_path_m - optimal * k).abs() < 1e-12);
    // `--robot-radius` sets the scale.
    let out = hybridnav(&[
        "import",
        "barn",
        world.to_str().unwrap(),
        "-o",
        out_dir.to_str().unwrap(),
        "--robot-radius",
        "0.35",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let wider = hybridnav::scenario::Map::load(&out_dir.join("barn-0.ron"), 0.035).unwrap();
    assert!((wider.obstacles[0].radius - 0.075 * 0.1).abs() < 1e-12);
}

/// Malformed SDF is refused with exit 2, naming the file and the element; nothing is written.
#[test]
fn malformed_sdf_names_the_file_and_the_element() {
    let dir = scratch("bad-sdf");
    std::fs::create_dir_all(dir.join("path_files")).unwrap();
    std::fs::copy(root().join("tests/barn/path_files/path_0.npy"), dir.join("path_files/path_7.npy")).unwrap();
    let good = std::fs::read_to_string(root().join("tests/barn/world_0.world")).unwrap();
    let out_dir = dir.join("out");
    for (name, text, needle) in [
        ("world_7.world", good.replacen("<state", "<stat", 1).replacen("</state>", "</stat>", 1), "<state>: missing"),
        (
            "world_7.world",
            good.replacen("<pose frame=''>-0.225000 0.075000", "<pose frame=''>left 0.075000", 2),
            "<pose>",
        ),
        ("world_7.world", good[..good.len() / 2].to_owned(), "line "),
    ] {
        let file = dir.join(name);
        std::fs::write(&file, text).unwrap();
        let out = hybridnav(&["import", "barn", file.to_str().unwrap(), "-o", out_dir.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("world_7.world") && stderr.contains(needle), "{needle}: {stderr}");
        assert!(!out_dir.exists(), "wrote output for bad input");
    }
}

/// The shipped BARN maps (`maps/barn/`) run as a map set: every episode names its file and
/// carries BARN's metric, and the batch equals the same maps run one by one with `run`.
#[test]
fn a_batch_over_a_directory_equals_the_maps_run_one_by_one() {
    let dir = root().join("maps/barn");
    let out = hybridnav(&["stress", dir.to_str().unwrap(), "--json", "--jobs", "2"]);
    let r = report(&out);
    assert_eq!(r.episodes.len(), 12);
    assert!(r.summary.barn_metric_mean.is_some());
    for e in &r.episodes {
        let file = e.map.as_deref().expect("the episode names its map file");
        assert!(file.ends_with(".ron") && Path::new(file).starts_with(&dir), "{file}");
        assert!(e.barn_metric.is_some_and(|m| (0.0..=0.5).contains(&m)), "{e:?}");
        let single = hybridnav(&["run", file, "--json"]);
        let v: serde_json::Value = serde_json::from_slice(&single.stdout).unwrap();
        assert_eq!(v["outcome"], e.outcome.label(), "{file}");
        assert_eq!(v["path_length_m"].as_f64(), Some(e.path_length_m), "{file}");
        assert_eq!(v["steps"].as_u64(), Some(e.steps as u64), "{file}");
    }
}

/// Map-set batches shard and merge to the unsharded report, and do not merge with another set.
#[test]
fn sharded_map_set_batches_merge_to_the_unsharded_summary() {
    let dir = root().join("maps/barn");
    let whole = report(&hybridnav(&["stress", dir.to_str().unwrap(), "--json"]));
    let tmp = scratch("shards");
    let mut files = Vec::new();
    for i in 0..3 {
        let shard = format!("{i}/3");
        let out = hybridnav(&["stress", dir.to_str().unwrap(), "--json", "--shard", &shard]);
        let file = tmp.join(format!("shard-{i}.json"));
        std::fs::write(&file, &out.stdout).unwrap();
        files.push(file.to_str().unwrap().to_owned());
    }
    let mut args = vec!["merge", "--json"];
    args.extend(files.iter().map(String::as_str));
    let merged = report(&hybridnav(&args));
    assert_eq!(merged.deterministic_view(), whole.deterministic_view());
    // A shard of another set is refused.
    let other = hybridnav(&["stress", root().join("maps").to_str().unwrap(), "--json", "--shard", "0/3"]);
    let other_file = tmp.join("other.json");
    std::fs::write(&other_file, &other.stdout).unwrap();
    let mixed = hybridnav(&["merge", &files[0], &files[1], other_file.to_str().unwrap()]);
    assert_eq!(mixed.status.code(), Some(2), "{}", String::from_utf8_lossy(&mixed.stderr));
}

/// A bad RON file in a directory is reported by path and the batch goes on (exit 2 at the
/// end); with `--strict` the batch stops at once and prints no report.
#[test]
fn a_bad_map_in_a_directory_is_reported_by_path() {
    let dir = scratch("mixed");
    for name in ["paper-fig13.ron", "two-in-a-row.ron"] {
        std::fs::copy(root().join("maps").join(name), dir.join(name)).unwrap();
    }
    std::fs::write(dir.join("broken.ron"), "(start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 1.0").unwrap();
    let out = hybridnav(&["stress", dir.to_str().unwrap(), "--json"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("broken.ron:1:"), "{stderr}");
    let r = report(&out);
    assert_eq!(r.episodes.len(), 2, "the good maps ran");
    assert_eq!(r.unloaded.len(), 1);
    assert!(r.unloaded[0].file.ends_with("broken.ron"));
    let strict = hybridnav(&["stress", dir.to_str().unwrap(), "--json", "--strict"]);
    assert_eq!(strict.status.code(), Some(2));
    assert!(strict.stdout.is_empty(), "no report after a strict stop");
    assert!(String::from_utf8_lossy(&strict.stderr).contains("broken.ron:1:"));
}

/// Every number of a map's `barn` block is bounded, and refused as a map error naming the
/// field: an optimal path of 1e308 m made BARN's metric NaN, one shorter than BARN's straight
/// start–goal line (10 m at full size) cannot be optimal.
#[test]
fn barn_blocks_out_of_range_are_refused_naming_the_field() {
    use hybridnav::error::MapError;
    let rr = 0.035;
    let map = hybridnav::scenario::Map::load(&root().join("maps/barn/barn-0.ron"), rr).expect("a shipped BARN map");
    let info = map.barn.expect("BARN info");
    assert!(map.validate(rr).is_ok());
    for (edit, field) in [
        (barn::BarnInfo { optimal_path_m: 1e308, ..info }, "barn.optimal_path_m"),
        (barn::BarnInfo { optimal_path_m: 9.99 * info.scale, ..info }, "barn.optimal_path_m"),
        (barn::BarnInfo { optimal_path_m: 5e-324, ..info }, "barn.optimal_path_m"),
        (barn::BarnInfo { scale: 1e300, ..info }, "barn.scale"),
        (barn::BarnInfo { scale: 1e-300, ..info }, "barn.scale"),
        (barn::BarnInfo { world: 300, ..info }, "barn.world"),
    ] {
        let bad = hybridnav::scenario::Map { barn: Some(edit), ..map.clone() };
        let err = bad.validate(rr).expect_err(field);
        assert!(matches!(err, MapError::BarnOutOfRange { .. }) && err.to_string().contains(field), "{err}");
    }
    let straight =
        hybridnav::scenario::Map { barn: Some(barn::BarnInfo { optimal_path_m: 10.0 * info.scale, ..info }), ..map };
    assert!(straight.validate(rr).is_ok(), "the straight line itself is accepted");
}
