use hybridnav::config::{Config, Preset};
use hybridnav::extensions::Extension;
use std::path::Path;
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `configs/paper.ron` is the `paper` preset, field for field, read over either preset.
#[test]
fn shipped_paper_config_equals_the_paper_preset() {
    let path = root().join("configs/paper.ron");
    let paper = Config::preset(Preset::Paper);
    assert_eq!(Config::load(&path).expect("configs/paper.ron loads"), paper);
    assert_eq!(Config::load_over(&path, &paper).expect("loads over paper"), paper);
}

/// The `paper` preset switches every extension off and keeps SPEC's values and the tuned
/// gains; `hybridnav` switches every one on but `keep_active` (it measured worse).
#[test]
fn the_paper_preset_has_every_extension_off_and_the_tuned_gains() {
    let paper = Config::preset(Preset::Paper);
    let hybridnav = Config::preset(Preset::Hybridnav);
    for x in Extension::ALL {
        assert!(!paper.extensions.is_enabled(x), "{} is on in the paper preset", x.label());
        let expected = x != Extension::KeepActive;
        assert_eq!(hybridnav.extensions.is_enabled(x), expected, "{} in the hybridnav preset", x.label());
    }
    assert_eq!(paper.sliding_mode, hybridnav.sliding_mode, "gains are the paper's law's, not extensions");
    assert_eq!(paper.sliding_mode.k2, 5.0);
    assert_eq!(Config { extensions: hybridnav.extensions.clone(), ..paper }, hybridnav);
}

/// A config file read over the paper preset changes only what it names.
#[test]
fn a_config_over_the_paper_preset_changes_only_what_it_names() {
    let paper = Config::preset(Preset::Paper);
    let c = Config::from_ron_str_over(
        "(extensions: (safety_filter: (enabled: true, rate: 3.0)), selection: (rule: standard))",
        "over.ron",
        &paper,
    )
    .expect("valid");
    assert!(c.extensions.safety_filter.enabled);
    assert_eq!(c.extensions.safety_filter.rate, 3.0);
    assert_eq!(c.extensions.safety_filter.floor, paper.extensions.safety_filter.floor);
    for x in Extension::ALL.into_iter().filter(|&x| x != Extension::SafetyFilter) {
        assert!(!c.extensions.is_enabled(x), "{} was switched on by the overlay", x.label());
    }
    assert_eq!(c.selection.safety_margin, paper.selection.safety_margin);
    // Errors keep their place when read over a preset.
    let err = Config::from_ron_str_over("(\n  sliding_mode: (k2: -1.0),\n)", "neg.ron", &paper).expect_err("k2 < 0");
    assert!(err.to_string().contains("sliding_mode.k2"), "{err}");
}

/// Keys that moved into `extensions` are refused with a message naming the new place.
#[test]
fn a_moved_key_is_refused_naming_its_new_place() {
    for (text, new) in [
        ("(selection: (safety_floor: Some(0.001)))", "extensions.safety_filter.floor"),
        ("(selection: (detection_margin: 0.0))", "extensions.detection_margin.margin"),
        ("(sliding_mode: (heading_gate: false))", "extensions.alignment_gate.enabled"),
        ("(fuzzy: (far_field_turning: false))", "extensions.far_field_turning.enabled"),
    ] {
        let msg = Config::from_ron_str(text, "old.ron").expect_err(text).to_string();
        assert!(msg.starts_with("old.ron:1:"), "{msg}");
        assert!(msg.contains(new), "{text}: {msg}");
    }
}

/// No file under `src/paper/` imports from the rest of the crate, except `crate::math` and the
/// paper's own modules.
#[test]
fn the_papers_folder_imports_nothing_but_math_and_itself() {
    let mut stack = vec![root().join("src/paper")];
    let mut files = 0;
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("src/paper exists") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            files += 1;
            let text = std::fs::read_to_string(&path).expect("readable");
            for (n, line) in text.lines().enumerate() {
                let code = line.split("//").next().unwrap_or("");
                for (at, _) in code.match_indices("crate::") {
                    let rest = &code[at + "crate::".len()..];
                    assert!(
                        rest.starts_with("math") || rest.starts_with("paper"),
                        "{}:{}: imports crate::{rest}",
                        path.display(),
                        n + 1
                    );
                }
                assert!(!code.contains("super::super"), "{}:{}: reaches outside", path.display(), n + 1);
            }
        }
    }
    assert!(files >= 10, "found only {files} files under src/paper");
}

/// `hybridnav run maps/paper-fig13.ron` reaches the target under both presets, and the paper
/// preset runs the paper's controller (no safety filter: a different path).
#[test]
fn run_fig13_reaches_the_target_under_both_presets() {
    let map = root().join("maps/paper-fig13.ron");
    let mut paths = Vec::new();
    for preset in ["paper", "hybridnav"] {
        let out = Command::new(env!("CARGO_BIN_EXE_hybridnav"))
            .args(["run", map.to_str().unwrap(), "--preset", preset, "--json"])
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(0), "{preset}: {}", String::from_utf8_lossy(&out.stderr));
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
        assert_eq!(json["outcome"], "reached", "{preset}");
        assert_eq!(json["preset"], preset);
        paths.push(json["path_length_m"].as_f64().expect("path"));
    }
    assert_ne!(paths[0], paths[1], "the presets drive differently");
}

/// `hybridnav config --preset paper` prints the shipped file's configuration.
#[test]
fn config_command_prints_the_effective_configuration() {
    let out =
        Command::new(env!("CARGO_BIN_EXE_hybridnav")).args(["config", "--preset", "paper"]).output().expect("runs");
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).expect("utf-8");
    assert_eq!(Config::from_ron_str(&text, "stdout").expect("parses"), Config::preset(Preset::Paper));
}

/// `ablate`: the first row is the paper preset and the last cumulative row the default, each
/// equal to `stress` of the same maps under that preset (counts and path distribution).
#[test]
fn ablate_rows_equal_stress_runs_of_their_presets() {
    let run = |args: &[&str]| -> serde_json::Value {
        let out = Command::new(env!("CARGO_BIN_EXE_hybridnav")).args(args).output().expect("runs");
        assert!(out.status.code().is_some_and(|c| c <= 1), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).expect("one JSON object")
    };
    let common = ["--maps", "12", "--seed", "5", "--density", "dense", "--obstacles", "25", "--json"];
    let ablation = run(&[&["ablate"][..], &common].concat());
    let rows = ablation["rows"].as_array().expect("rows");
    assert_eq!(rows[0]["label"], "paper");
    let last_cumulative = rows.iter().rposition(|r| r["label"].as_str().is_some_and(|l| l.starts_with("+ "))).unwrap();
    for (row, preset) in [(&rows[0], "paper"), (&rows[last_cumulative], "hybridnav")] {
        let stress = run(&[&["stress", "--preset", preset][..], &common].concat());
        for key in ["reached", "collisions", "stuck", "timeouts", "margin_runs"] {
            assert_eq!(row["summary"][key], stress[key], "{preset}: {key}");
        }
        assert_eq!(row["summary"]["path_length_m"], stress["path_length_m"], "{preset}: path");
    }
}
