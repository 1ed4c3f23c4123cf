//! `hybridnav falsify`: the search finds what random sampling rarely does, writes it replayable,
//! and is deterministic for a seed whatever the job count.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn hybridnav(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hybridnav")).current_dir(dir).args(args).output().expect("binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hybridnav-falsify-{}", std::process::id())).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn report(out: &Output) -> serde_json::Value {
    assert!(matches!(out.status.code(), Some(0 | 1)), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

/// A sparse map on which the paper preset reaches its target without collision (generated
/// seed 10417302387917868542, map 9 of `stress --seed 0`).
fn base(dir: &Path) -> &'static str {
    let out = hybridnav(dir, &["gen", "--seed", "10417302387917868542", "-o", "base.ron"]);
    assert_eq!(out.status.code(), Some(0));
    let run = hybridnav(dir, &["run", "base.ron", "--preset", "paper", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(
        (v["outcome"].as_str(), v["verdict"].as_str()),
        (Some("reached"), Some("clear")),
        "the base map is safe"
    );
    "base.ron"
}

/// From a map where the paper preset does not collide, the search finds a collision within
/// 200 episodes; its failure file, replayed by its own header's command, collides again; and
/// at the same budget random sampling finds far fewer.
#[test]
fn the_search_finds_collisions_that_replay() {
    let dir = scratch("finds");
    let map = base(&dir);
    let cem = hybridnav(
        &dir,
        &["falsify", map, "--preset", "paper", "--budget", "200", "--json", "--failures", "found", "--keep", "3"],
    );
    assert_eq!(cem.status.code(), Some(1), "a falsified search exits 1");
    let cem = report(&cem);
    assert!(cem["first_failure"].as_u64().is_some_and(|f| f <= 200), "{cem}");
    let random = report(&hybridnav(
        &dir,
        &["falsify", map, "--preset", "paper", "--budget", "200", "--json", "--method", "random"],
    ));
    let (c, r) = (cem["failures"].as_u64().unwrap(), random["failures"].as_u64().unwrap());
    assert!(c >= 5 * r.max(1), "the search finds {c} collisions, random sampling {r}");
    assert_eq!(cem["generations"].as_array().unwrap().len(), 10, "one summary per 20 episodes");

    let files: Vec<String> = std::fs::read_dir(dir.join("found"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with("-collision.ron"))
        .collect();
    assert_eq!(files.len(), 3, "--keep 3 keeps three: {files:?}");
    let text = std::fs::read_to_string(dir.join("found").join(&files[0])).unwrap();
    let replay = text.lines().find_map(|l| l.strip_prefix("// replay: hybridnav ")).expect("a replay line");
    let mut args: Vec<&str> = replay.split_whitespace().collect();
    args.push("--json");
    let again: serde_json::Value = serde_json::from_slice(&hybridnav(&dir, &args).stdout).unwrap();
    assert_eq!(again["verdict"], "collision", "{replay}");
}

/// The same seed gives the same search, bit for bit (wall clock aside), on one job or two.
#[test]
fn the_search_is_deterministic_for_any_job_count() {
    let dir = scratch("determinism");
    let map = base(&dir);
    let run = |jobs: &str, method: &str| {
        let mut r = report(&hybridnav(
            &dir,
            &["falsify", map, "--budget", "60", "--seed", "3", "--jobs", jobs, "--method", method, "--json"],
        ));
        for key in ["episodes_per_s", "wall_time_s"] {
            r[key] = serde_json::Value::Null;
        }
        if let Some(best) = r.get_mut("best").and_then(|b| b.get_mut("episode")) {
            for key in ["controller_step_ns", "wall_ms", "planning_ms"] {
                best[key] = serde_json::Value::Null;
            }
        }
        r
    };
    for method in ["cem", "random"] {
        assert_eq!(run("1", method), run("2", method), "{method}");
    }
    let other = report(&hybridnav(&dir, &["falsify", map, "--budget", "60", "--seed", "4", "--json"]));
    assert_ne!(other["best"]["point"], run("2", "cem")["best"]["point"], "another seed searches elsewhere");
}

/// Impossible searches are refused with exit 2 and nothing written; `--html` writes the report
/// page with the search curve.
#[test]
fn bad_searches_are_refused_and_the_page_has_its_curve() {
    let dir = scratch("refused");
    let map = base(&dir);
    std::fs::write(
        dir.join("empty.ron"),
        "(start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 0.3, y: 0.0), obstacles: [])",
    )
    .unwrap();
    for (args, needle) in [
        (vec!["falsify", map, "--budget", "0"], "--budget"),
        (vec!["falsify", map, "--resize", "1.5"], "--resize"),
        (vec!["falsify", "empty.ron"], "nothing to search"),
        (vec!["falsify", map, "--map-seed", "3"], "--map-seed"),
        (vec!["falsify", map, "--html", map], "is the input"),
    ] {
        let out = hybridnav(&dir, &args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(needle),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = hybridnav(
        &dir,
        &["falsify", map, "--preset", "paper", "--budget", "40", "--html", "search.html", "--keep", "2"],
    );
    assert!(matches!(out.status.code(), Some(0 | 1)));
    let page = std::fs::read_to_string(dir.join("search.html")).unwrap();
    assert!(
        page.contains("<h1>hybridnav falsify report</h1>") && page.contains("id=\"hn-curve\"><svg"),
        "the page and its curve"
    );
}
