//! Hostile input: the corpus in `tests/hostile/` (each bad file says what its message must
//! name in a `// expect:` line; `extreme` files are valid and must end cleanly), generated
//! files (empty, binary garbage, 10⁵ obstacles), and random mutations of the shipped maps.

use crate::common::{map_path, shipped_maps};
use hybridnav::config::Config;
use hybridnav::scenario::Map;
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn hybridnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hybridnav")).args(args).output().expect("binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hybridnav-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn corpus() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/hostile");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    files
}

/// Runs the file as a map (`map-*`) or as the config of paper-fig13 (`config-*`), asking for
/// a trace and a plot, and checks the contract.
fn check_file(file: &Path, expect: Option<&str>) {
    let name = file.file_name().unwrap().to_string_lossy().into_owned();
    let (trace, plot) = (scratch(&format!("{name}.csv")), scratch(&format!("{name}.svg")));
    let fig13 = map_path("paper-fig13.ron");
    let file_arg = file.to_str().unwrap();
    let mut args = vec!["run"];
    if name.starts_with("config-") {
        args.extend([fig13.to_str().unwrap(), "--config", file_arg]);
    } else {
        args.push(file_arg);
    }
    args.extend(["--json", "--trace", trace.to_str().unwrap(), "--plot", plot.to_str().unwrap()]);
    let out = hybridnav(&args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{name}: {stderr}");
    match expect {
        Some(needle) => {
            assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
            assert!(stderr.contains(file_arg), "{name}: message does not name the file: {stderr}");
            assert!(stderr.contains(needle), "{name}: message lacks {needle:?}: {stderr}");
            assert_eq!(stderr.trim().lines().count(), 1, "{name}: one message: {stderr}");
            assert!(out.stdout.is_empty() && !trace.exists() && !plot.exists(), "{name}: wrote output");
        }
        None => {
            assert!(matches!(out.status.code(), Some(0 | 1)), "{name}: {stderr}");
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
            assert!(v["outcome"].is_string() && v["verdict"].is_string(), "{name}: {v}");
            assert!(trace.exists() && plot.exists(), "{name}: a valid run writes its outputs");
            let text_args: Vec<&str> = args.iter().copied().filter(|&a| a != "--json").collect();
            let text = hybridnav(&text_args);
            let shown = String::from_utf8_lossy(&text.stdout);
            assert!(
                !shown.chars().any(|c| c != '\n' && hybridnav::escape::is_control(c)),
                "{name}: a control character reached the terminal: {shown:?}"
            );
        }
    }
}

#[test]
fn every_corpus_file_is_refused_with_its_place_or_runs_cleanly() {
    let files = corpus();
    assert!(files.len() >= 30);
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let first = text.lines().next().unwrap_or_default();
        let expect = first.strip_prefix("// expect: ").map(str::trim);
        assert!(expect.is_some() || first.starts_with("// extreme:"), "{}: no expectation", file.display());
        check_file(&file, expect);
    }
}

#[test]
fn empty_and_binary_files_are_refused() {
    let empty = scratch("empty.ron");
    std::fs::write(&empty, b"").unwrap();
    check_file(&empty, Some("empty.ron:"));
    let binary = scratch("garbage.ron");
    std::fs::write(&binary, [0x7f, b'E', b'L', b'F', 0x02, 0x01, 0x00, 0xff, 0xfe, 0x00, 0x9c]).unwrap();
    check_file(&binary, Some("UTF-8"));
    let config = scratch("config-garbage.ron");
    std::fs::write(&config, [0xc3, 0x28, 0xa0, 0xa1]).unwrap();
    check_file(&config, Some("UTF-8"));
}

/// 10⁵ obstacles: valid, loaded, checked and run to a clean end.
#[test]
fn a_map_of_100_000_obstacles_runs_to_a_clean_end() {
    let map = hybridnav::experiments::bench::fixtures::scene(100_000, 9);
    assert_eq!(map.obstacles.len(), 100_000);
    let file = scratch("map-100k.ron");
    std::fs::write(&file, map.to_ron_string().unwrap()).unwrap();
    let check = hybridnav(&["check", file.to_str().unwrap()]);
    assert_eq!(check.status.code(), Some(0), "{}", String::from_utf8_lossy(&check.stderr));
    check_file(&file, None);
}

/// 10⁶ coincident obstacles (the loader's cap): checked and run to a clean end. Every spatial
/// query once visited the whole pile from every disc or every step, so this took hours.
#[test]
fn a_million_coincident_obstacles_are_checked_and_run() {
    let file = scratch("map-coincident.ron");
    let pile = vec!["(x: 0.1, y: 0.03, radius: 0.02)"; 1_000_000].join(",");
    let text = format!("(start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 0.2, y: 0.0), obstacles: [{pile}])");
    std::fs::write(&file, text).unwrap();
    let check = hybridnav(&["check", file.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&check.stdout);
    assert!(matches!(check.status.code(), Some(0 | 1)), "{}", String::from_utf8_lossy(&check.stderr));
    assert!(stdout.contains("1000000 obstacles") && stdout.contains("1000000 in 1 clusters"), "{stdout}");
    assert!(stdout.contains("reachable"), "{stdout}");
    let run = hybridnav(&["run", file.to_str().unwrap(), "--json"]);
    assert!(matches!(run.status.code(), Some(0 | 1)), "{}", String::from_utf8_lossy(&run.stderr));
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).expect("one JSON object");
    assert_eq!(v["outcome"], "reached", "{v}");
    assert!(v["verdict"].is_string() && v["min_clearance_m"].as_f64().is_some_and(|c| c > 0.0), "{v}");
    std::fs::remove_file(&file).unwrap();
}

/// Random edits of a shipped map's text: inserted RON punctuation, deleted or duplicated
/// spans, digits swapped for letters.
fn mutated(text: String) -> impl Strategy<Value = String> {
    let len = text.len();
    let edit = (
        0..len.max(1),
        0usize..8,
        prop_oneof![
            Just("("),
            Just(")"),
            Just(","),
            Just(":"),
            Just("["),
            Just("\""),
            Just("-"),
            Just("e9"),
            Just("NaN"),
            Just("Some("),
            Just("\u{0}"),
            Just("é")
        ],
    );
    proptest::collection::vec(edit, 1..6).prop_map(move |edits| {
        let mut bytes = text.clone().into_bytes();
        for (at, span, token) in edits {
            let at = at.min(bytes.len());
            match span % 4 {
                0 => bytes.splice(at..at, token.bytes()).for_each(drop),
                1 => bytes.drain(at..(at + span).min(bytes.len())).for_each(drop),
                2 => {
                    let piece: Vec<u8> = bytes[at..(at + 2 * span).min(bytes.len())].to_vec();
                    bytes.splice(at..at, piece).for_each(drop)
                }
                _ => {
                    if let Some(b) = bytes.get_mut(at) {
                        *b = if b.is_ascii_digit() { b'x' } else { b'7' };
                    }
                }
            }
        }
        String::from_utf8_lossy(&bytes).into_owned()
    })
}

proptest! {
    #![proptest_config(crate::common::proptest_config(400))]

    /// The loader never panics on a mutated map: it returns a map or an error with a place.
    #[test]
    fn the_loader_never_panics_on_mutated_maps(text in prop::sample::select(shipped_maps()).prop_flat_map(|p| mutated(std::fs::read_to_string(p).unwrap()))) {
        let rr = Config::default().robot.body_radius;
        match Map::from_ron_str(&text, "mutant.ron", rr) {
            Ok(map) => prop_assert!(map.validate(rr).is_ok()),
            Err(e) => prop_assert!(e.to_string().starts_with("mutant.ron")),
        }
    }
}

/// `bench` with a config whose goal tolerance ends every run at once still times something
/// and prints finite numbers (it indexed an empty replay before).
#[test]
fn bench_with_a_goal_tolerance_wider_than_the_scene_runs_cleanly() {
    let file = map_path("../tests/hostile/config-extreme-wide-goal-tolerance.ron");
    let out = hybridnav(&["bench", "--json", "--config", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    fn every_number_finite(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
            serde_json::Value::Array(a) => a.iter().all(every_number_finite),
            serde_json::Value::Object(o) => o.values().all(every_number_finite),
            serde_json::Value::String(_) => true,
            _ => false,
        }
    }
    assert!(every_number_finite(&v), "{v}");
    assert_eq!(v["scenes"].as_array().map(Vec::len), Some(2), "{v}");
}

/// Counts a user can type that no machine could hold are refused with exit 2, before any
/// allocation: obstacles beyond what the area can pack, maps beyond one process, sweep
/// products beyond usize.
#[test]
fn huge_counts_are_refused_before_anything_is_allocated() {
    for (args, needle) in [
        (vec!["gen", "--seed", "1", "--obstacles", "100000000000000"], "too crowded"),
        (vec!["stress", "--maps", "100000000000000"], "--shard"),
        (vec!["stress", "--maps", "10", "--obstacles", "18446744073709551615"], "too crowded"),
        (vec!["sweep", "--param", "wheel-noise", "--levels", "0,0.1", "--maps", "18446744073709551615"], "--maps"),
        (vec!["ablate", "--maps", "999999999999"], "--maps"),
    ] {
        let out = hybridnav(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle) && !stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// A map file of a gigabyte is refused without being read (a sparse file: no disk is used),
/// and a map with more `radius` keys than the obstacle cap is refused before it is parsed.
#[test]
fn oversized_map_files_are_refused_unread() {
    let huge = scratch("map-huge.ron");
    std::fs::File::create(&huge).unwrap().set_len(1 << 30).unwrap();
    let out = hybridnav(&["check", huge.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("map-huge.ron") && stderr.contains("bytes"), "{stderr}");
    std::fs::remove_file(&huge).unwrap();
    let many = format!(
        "(start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 1.0, y: 1.0), obstacles: [{}])",
        "radius ".repeat(1_000_001)
    );
    let err = Map::from_ron_str(&many, "many.ron", 0.035).expect_err("too many obstacles");
    assert!(err.to_string().contains("at most 1000000"), "{err}");
}

/// `run --trace` writes the trace while the run goes: on a config that allows 10¹⁰ steps its
/// staged file (`.long.csv.*.part` beside the target) grows while the process runs (it was
/// kept in memory until the end before), and a killed run leaves no `long.csv`, whole or half.
#[test]
fn the_trace_streams_to_its_file_during_a_long_run() {
    let config = scratch("config-long.ron");
    std::fs::write(&config, "(plant: (time_step: 0.00001), episode: (time_limit: 100000.0, stuck_window: 100000.0))")
        .unwrap();
    let map = scratch("map-far.ron");
    std::fs::write(&map, "(start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 1000.0, y: 0.0), obstacles: [])")
        .unwrap();
    let trace = scratch("long.csv");
    let staged = || {
        std::fs::read_dir(trace.parent().unwrap())
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.file_name().unwrap().to_string_lossy().starts_with(".long.csv."))
    };
    let mut child = Command::new(env!("CARGO_BIN_EXE_hybridnav"))
        .args(["run", map.to_str().unwrap(), "--config", config.to_str().unwrap(), "--trace", trace.to_str().unwrap()])
        .spawn()
        .expect("starts");
    let mut grown = 0;
    for _ in 0..600 {
        std::thread::sleep(std::time::Duration::from_millis(100));
        grown = staged().and_then(|p| std::fs::metadata(p).ok()).map_or(0, |m| m.len());
        if grown > 4 << 20 {
            break;
        }
    }
    let still_running = child.try_wait().expect("status").is_none();
    let _ = child.kill();
    let _ = child.wait();
    assert!(!trace.exists(), "a killed run left its trace as if it were whole");
    if let Some(part) = staged() {
        let _ = std::fs::remove_file(part);
    }
    assert!(still_running, "the run ended early");
    assert!(grown > 4 << 20, "the trace did not grow while the run went ({grown} bytes)");
}

/// One obstacle of radius 10⁵ m among 20 000 small ones: the map loads, its clusters are
/// right, and a run ends cleanly; the grid keeps the outsized disc out of its cells, so a query
/// among the small ones visits a handful of discs, not all of them.
#[test]
fn an_outsized_obstacle_among_small_ones_keeps_queries_local() {
    use hybridnav::interface::{SpatialGrid, overlap_components};
    let mut map = hybridnav::experiments::bench::fixtures::scene(20_000, 3);
    map.obstacles.push(hybridnav::scenario::Obstacle::new(-1.0e5 - 1.0, 0.5, 1.0e5));
    let centres: Vec<_> = map.obstacles.iter().map(|o| o.centre()).collect();
    let reaches: Vec<f64> = map.obstacles.iter().map(|o| 2.0 * (o.radius + 0.045)).collect();
    let grid = SpatialGrid::new(&centres, &reaches);
    assert_eq!(grid.always().collect::<Vec<_>>(), vec![20_000], "the outsized disc is listed apart");
    let mut visited = 0;
    grid.for_each_near(map.obstacles[100].centre(), |_| visited += 1);
    assert!(visited < 100, "a query among small discs visited {visited}");
    let radii: Vec<f64> = map.obstacles.iter().map(|o| o.radius + 0.045).collect();
    let clusters = overlap_components(&centres, &radii);
    for (i, o) in map.obstacles.iter().enumerate().take(20_000) {
        let touches_big = o.x - o.radius - 0.045 < -1.0 + 0.045;
        if touches_big {
            assert_eq!(clusters[i], clusters[20_000], "obstacle {i} overlaps the big one");
        }
    }
    let file = scratch("map-outsized.ron");
    std::fs::write(&file, map.to_ron_string().unwrap()).unwrap();
    check_file(&file, None);
}

/// A batch without obstacles has an infinite clearance: its report writes it as `null` and
/// `merge` reads its own output back.
#[test]
fn a_batch_without_obstacles_merges_its_own_report() {
    let out = hybridnav(&["stress", "--maps", "3", "--obstacles", "0", "--json", "--shard", "0/1"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let report = scratch("no-obstacles.json");
    std::fs::write(&report, &out.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["episodes"][0]["min_clearance_m"].is_null());
    let merged = hybridnav(&["merge", report.to_str().unwrap(), "--json"]);
    assert_eq!(merged.status.code(), Some(0), "{}", String::from_utf8_lossy(&merged.stderr));
    let m: serde_json::Value = serde_json::from_slice(&merged.stdout).unwrap();
    assert_eq!(m["reached"], 3);
}

/// A plant that jumps from the start to the target in one step, through an obstacle.
struct Teleport(hybridnav::math::Pose, hybridnav::math::Pose);

impl hybridnav::sim::plant::Plant for Teleport {
    fn pose(&self) -> hybridnav::math::Pose {
        self.0
    }
    fn step(&mut self, _: hybridnav::paper::robot::WheelSpeeds) {
        self.0 = self.1;
    }
    fn time_step(&self) -> f64 {
        0.01
    }
}

/// A step that passes through an obstacle and ends on the target ends the run as a collision,
/// never as `reached` with verdict `collision` (the goal was checked first before).
#[test]
fn a_step_through_an_obstacle_onto_the_target_is_a_collision() {
    use hybridnav::math::Pose;
    let map = Map {
        name: None,
        start: Pose::new(0.0, 0.0, 0.0),
        target: hybridnav::scenario::Point { x: 0.3, y: 0.0 },
        obstacles: vec![hybridnav::scenario::Obstacle::new(0.15, 0.0, 0.02)],
        barn: None,
    };
    let settings =
        hybridnav::harness::RunSettings::new(Config::default(), None, hybridnav::harness::ControllerKind::Fuzzy);
    let mut plant = Teleport(map.start, Pose::new(0.3, 0.0, 0.0));
    let r = hybridnav::harness::run_loop(&mut plant, &map, &settings, |_| {});
    assert_eq!(r.verdict(), hybridnav::sim::Verdict::Collision);
    assert_eq!(r.outcome, hybridnav::sim::Outcome::Collision, "{r:?}");
}
