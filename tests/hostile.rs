//! Hostile input: the corpus in `tests/hostile/` (each bad file says what its message must
//! name in a `// expect:` line; `extreme` files are valid and must end cleanly), generated
//! files (empty, binary garbage, 10⁵ obstacles), and random mutations of the shipped maps.

use crate::common::{map_path, shipped_maps};
use hybridnav::{Config, Map};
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
