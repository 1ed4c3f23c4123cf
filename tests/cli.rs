use crate::common::map_path;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn hybridnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hybridnav")).args(args).output().expect("binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hybridnav-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn run_json_prints_one_object_with_the_contract_keys() {
    let out = hybridnav(&["run", map_path("paper-fig13.ron").to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim().lines().count(), 1);
    let v: serde_json::Value = serde_json::from_str(text.trim()).expect("JSON");
    for key in [
        "map",
        "outcome",
        "verdict",
        "sim_time_s",
        "steps",
        "path_length_m",
        "min_clearance_m",
        "margin_violation_steps",
        "avoidance_activations",
        "mode_switches",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert_eq!(v["map"], "paper-fig13");
    assert_eq!(v["outcome"], "reached");
}

#[test]
fn fuzzy_alone_exits_1_with_a_collision_verdict() {
    let out = hybridnav(&["run", map_path("paper-fig13.ron").to_str().unwrap(), "--controller", "fuzzy", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["verdict"], "collision");
    assert_eq!(v["outcome"], "collision");
}

#[test]
fn trace_and_plot_are_written_for_a_good_run() {
    let (trace, plot) = (scratch("ok-trace.csv"), scratch("ok-plot.svg"));
    let out = hybridnav(&[
        "run",
        map_path("two-in-a-row.ron").to_str().unwrap(),
        "--trace",
        trace.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let csv = std::fs::read_to_string(&trace).expect("trace written");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(hybridnav::output::trace::TRACE_HEADER));
    let rows: Vec<&str> = lines.collect();
    assert!(rows.len() > 500);
    assert!(rows.iter().any(|r| r.contains(",avoidance,1,")), "second obstacle avoided");
    let svg = std::fs::read_to_string(&plot).expect("plot written");
    assert!(svg.starts_with("<svg") && svg.contains("polyline"), "an SVG with the path");
}

/// Each bad-input class: exit 2, one message naming the file and the place, nothing written.
#[test]
fn bad_maps_exit_2_naming_the_place_and_write_nothing() {
    let cases: &[(&str, &[u8], &[&str])] = &[
        ("syntax.ron", b"(\n  start: (x: 0.0, y: 0.0, heading: 0.0),\n  target: (x: 0.2 y: 0.2),\n  obstacles: [],\n)", &["syntax.ron:3:"]),
        ("missing.ron", b"(\n  start: (x: 0.0, y: 0.0, heading: 0.0),\n  obstacles: [],\n)", &["missing.ron:", "target"]),
        ("type.ron", b"(\n  start: (x: 0.0, y: 0.0, heading: 0.0),\n  target: (x: \"east\", y: 0.2),\n  obstacles: [],\n)", &["type.ron:3:"]),
        ("nan.ron", b"(\n  start: (x: 0.0, y: 0.0, heading: 0.0),\n  target: (x: 0.2, y: 0.2),\n  obstacles: [ (x: NaN, y: 0.1, radius: 0.02) ],\n)", &["nan.ron:4:", "finite"]),
        ("radius.ron", b"(\n  start: (x: 0.0, y: 0.0, heading: 0.0),\n  target: (x: 0.2, y: 0.2),\n  obstacles: [\n    (x: 0.1, y: 0.1, radius: -0.02),\n  ],\n)", &["radius.ron:5:", "radius"]),
        ("unknown.ron", b"(\n  start: (x: 0.0, y: 0.0, heading: 0.0),\n  target: (x: 0.2, y: 0.2),\n  obstacles: [],\n  walls: [],\n)", &["unknown.ron:5:", "walls"]),
        ("start-inside.ron", b"(start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 0.2, y: 0.2), obstacles: [ (x: 0.04, y: 0.0, radius: 0.02) ])", &["start-inside.ron", "start", "obstacle 0"]),
        ("target-inside.ron", b"(start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 0.2, y: 0.2), obstacles: [ (x: 0.1, y: 0.1, radius: 0.02), (x: 0.2, y: 0.21, radius: 0.02) ])", &["target-inside.ron", "target", "obstacle 1"]),
        ("empty.ron", b"", &["empty.ron:"]),
        ("binary.ron", &[0x00, 0xff, 0xfe, 0x12, 0x80], &["binary.ron:1:", "UTF-8"]),
    ];
    for (name, contents, needles) in cases {
        let map = scratch(name);
        std::fs::write(&map, contents).unwrap();
        let trace = scratch(&format!("{name}.csv"));
        let plot = scratch(&format!("{name}.svg"));
        let out = hybridnav(&[
            "run",
            map.to_str().unwrap(),
            "--trace",
            trace.to_str().unwrap(),
            "--plot",
            plot.to_str().unwrap(),
            "--json",
        ]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        for needle in *needles {
            assert!(err.contains(needle), "{name}: message lacks {needle:?}: {err}");
        }
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(out.stdout.is_empty(), "{name}: wrote to stdout");
        assert!(!trace.exists() && !plot.exists(), "{name}: wrote an output file");
        let check = hybridnav(&["check", map.to_str().unwrap()]);
        assert_eq!(check.status.code(), Some(2), "check {name}");
    }
}

#[test]
fn missing_file_and_bad_config_exit_2() {
    let out = hybridnav(&["run", "no/such/map.ron"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("no/such/map.ron"));
    let cfg = scratch("bad-config.ron");
    std::fs::write(&cfg, "(robot: (body_radius: -1.0))").unwrap();
    let out = hybridnav(&["run", map_path("paper-fig13.ron").to_str().unwrap(), "--config", cfg.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("robot.body_radius"), "{}", stderr(&out));
    let out = hybridnav(&["run", map_path("paper-fig13.ron").to_str().unwrap(), "--selection", "sideways"]);
    assert_eq!(out.status.code(), Some(2), "usage error");
}

/// `--control-period` between two multiples of the physics step is refused naming the field
/// and the step (the loop rounded it: 0.015 s ran at 0.02 s); a multiple runs.
#[test]
fn a_control_period_between_physics_steps_is_refused() {
    let map = map_path("paper-fig13.ron");
    let out = hybridnav(&["run", map.to_str().unwrap(), "--control-period", "0.015", "--json"]);
    let message = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{message}");
    assert!(message.contains("disturbance.control_period") && message.contains("plant.time_step"), "{message}");
    assert_eq!(message.trim().lines().count(), 1, "{message}");
    assert!(out.stdout.is_empty(), "wrote output");
    let out = hybridnav(&["run", map.to_str().unwrap(), "--control-period", "0.03", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn check_accepts_every_shipped_map() {
    for map in crate::common::shipped_maps() {
        let out = hybridnav(&["check", map.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0), "{}: {}", map.display(), stderr(&out));
        assert!(String::from_utf8_lossy(&out.stdout).contains("ok"));
    }
}

#[test]
fn surface_writes_the_grid_and_the_heat_maps() {
    let (csv, svg) = (scratch("surface.csv"), scratch("surface.svg"));
    let out =
        hybridnav(&["surface", "--csv", csv.to_str().unwrap(), "--plot", svg.to_str().unwrap(), "--resolution", "11"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("d,phi,vr,vl"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 121);
    // Far from the target and straight ahead both wheels run at v_nav; target on the left turns left.
    let ahead = rows.iter().find(|r| (r[0] - 0.7).abs() < 1e-9 && r[1].abs() < 1e-9).unwrap();
    assert!((ahead[2] - 0.2).abs() < 0.01 && (ahead[3] - 0.2).abs() < 0.01, "{ahead:?}");
    assert!(rows.iter().filter(|r| r[1] > 0.2 && r[0] < 0.6).all(|r| r[2] > r[3]));
    assert!(Path::new(&svg).exists());
}
