//! One direction of dependency: each top-level module of `src/` imports only the modules below
//! it in [`LAYERS`]; modules of one layer import none of each other.

use std::path::{Path, PathBuf};

/// The layers, lowest first. `lib.rs` (with the prelude) and the binary (`main.rs`, `cli/`)
/// sit above them all.
const LAYERS: &[&[&str]] = &[
    &["math"],
    &["error"],
    &["escape"],
    &["files"],
    &["paper"],
    &["scenario"],
    &["interface"],
    &["extensions"],
    &["controller", "baselines", "guidance"],
    &["sim"],
    &["config"],
    &["harness"],
    &["experiments"],
    &["output"],
    &["reference"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|layer| layer.contains(&module))
}

/// The top-level modules that `code` names after `crate::`, with their line numbers:
/// `crate::a::…`, each first segment of a grouped `crate::{a::…, b}`, and `super::…::a` where
/// the `super`s climb from a module `depth` below the crate root to the root. Comments are
/// skipped.
fn crate_imports(code: &str, depth: usize) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    let climb = "super::".repeat(depth);
    for (number, line) in code.lines().enumerate() {
        let line = line.split("//").next().unwrap_or("");
        for (at, _) in line.match_indices(climb.as_str()) {
            let before = &line[..at];
            if before.ends_with(|c: char| c.is_alphanumeric() || c == '_' || c == ':') {
                continue; // part of a longer chain, or of another path
            }
            let rest = &line[at + climb.len()..];
            let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            // Only a top-level module's name: a `super::` inside an inline `mod x { … }` names
            // an item of the file's own module.
            if layer_of(&name).is_some() {
                found.push((number + 1, name));
            }
        }
        for (at, _) in line.match_indices("crate::") {
            let before = line[..at].chars().next_back();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue; // `hybridnav_crate::…`, not ours
            }
            let rest = &line[at + "crate::".len()..];
            if let Some(group) = rest.strip_prefix('{') {
                // Grouped: the first segment of each item at depth one. A group spanning
                // lines continues on the next ones.
                let tail: String = std::iter::once(group)
                    .chain(code.lines().skip(number + 1).map(|l| l.split("//").next().unwrap_or("")))
                    .collect::<Vec<_>>()
                    .join("\n");
                let mut depth = 1;
                let mut item_start = true;
                let mut word = String::new();
                for c in tail.chars() {
                    match c {
                        '{' => depth += 1,
                        '}' => depth -= 1,
                        ',' if depth == 1 => item_start = true,
                        _ => {}
                    }
                    if depth == 0 {
                        break;
                    }
                    if depth == 1 && item_start {
                        if c.is_alphanumeric() || c == '_' {
                            word.push(c);
                        } else if !word.is_empty() {
                            found.push((number + 1, std::mem::take(&mut word)));
                            item_start = false;
                        }
                    }
                }
            } else {
                let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                if !name.is_empty() {
                    found.push((number + 1, name));
                }
            }
        }
    }
    found
}

/// Every import in `src/` that goes against the layers, as `file:line: a imports b`.
fn upward_imports(src: &Path) -> Vec<String> {
    let mut files = Vec::new();
    collect(src, &mut files);
    let mut wrong = Vec::new();
    for file in files {
        let relative = file.strip_prefix(src).unwrap();
        let top =
            relative.components().next().unwrap().as_os_str().to_string_lossy().trim_end_matches(".rs").to_owned();
        if matches!(top.as_str(), "lib" | "main" | "cli") {
            continue;
        }
        let code = std::fs::read_to_string(&file).unwrap();
        // The module's depth below the crate root: `a.rs` and `a/mod.rs` 1, `a/b.rs` 2, …
        let parts = relative.components().count();
        let depth = if relative.ends_with("mod.rs") { parts - 1 } else { parts };
        let found = violations(&top, depth, &code);
        wrong.extend(found.into_iter().map(|(line, v)| format!("{}:{line}: {v}", relative.display())));
    }
    wrong
}

/// The imports of a file `code` of module `top`, `depth` below the crate root, that go
/// against the layers.
fn violations(top: &str, depth: usize, code: &str) -> Vec<(usize, String)> {
    let Some(own) = layer_of(top) else {
        return vec![(0, format!("`{top}` is in no layer: add it to LAYERS"))];
    };
    crate_imports(code, depth)
        .into_iter()
        .filter(|(_, used)| used != top && used != "prelude")
        .filter_map(|(line, used)| match layer_of(&used) {
            Some(layer) if layer < own => None,
            Some(layer) if layer == own => Some((line, format!("{top} imports its sibling {used}"))),
            Some(_) => Some((line, format!("{top} imports {used}, a layer above it"))),
            None => Some((line, format!("{top} imports {used}, which is in no layer"))),
        })
        .collect()
}

fn collect(dir: &Path, files: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            collect(&path, files);
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
}

#[test]
fn every_module_imports_only_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let wrong = upward_imports(&src);
    assert!(wrong.is_empty(), "imports against the layers:\n{}", wrong.join("\n"));
}

#[test]
fn every_top_level_module_has_a_layer() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    for entry in std::fs::read_dir(&src).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().trim_end_matches(".rs").to_owned();
        if !matches!(name.as_str(), "lib" | "main" | "cli") {
            assert!(layer_of(&name).is_some(), "src/{name} is in no layer");
        }
    }
}

/// The check sees an upward import in each form a file can write it, and passes a downward one.
#[test]
fn an_upward_import_is_caught_in_every_form() {
    let upward = [
        "use crate::config::Config;",
        "use crate::{math::Real, config::Config};",
        "use crate::{\n    math::Real,\n    sim::{Plant, SimParams},\n};",
        "fn f(c: &crate::harness::RunSettings) {}",
    ];
    for code in upward {
        assert_eq!(violations("controller", 2, code).len(), 1, "missed in: {code}");
    }
    assert_eq!(violations("controller", 2, "use crate::guidance::Guide;").len(), 1, "a sibling");
    assert_eq!(violations("controller", 2, "use super::super::config::Config;").len(), 1, "up to the root");
    assert_eq!(violations("controller", 1, "use super::config::Config;").len(), 1, "from controller/mod.rs");
    let fine = "use crate::{math::Real, paper::robot::WheelSpeeds};\n// use crate::config::Config;\n\
                use crate::interface::ObstacleSet;\nuse super::watch::SelectionWatch;";
    assert!(violations("controller", 2, fine).is_empty());
}
