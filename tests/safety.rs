//! Safe with users' files, shells and clusters (issue 30): no output over an input, nothing
//! left behind by a failed command, nothing a shell would run, no mixed merge, nothing that
//! acts on the terminal, inputs that are regular files, failure files that never collide,
//! conflicting options refused. Each test names the row of the issue's table it covers.

use crate::common::map_path;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the binary in `dir`; a run that has not ended after two minutes is killed and fails
/// the test (the old code blocked forever on some of these inputs, or ran a huge batch).
fn hybridnav_in(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    use std::process::Stdio;
    let mut command = Command::new(env!("CARGO_BIN_EXE_hybridnav"));
    command.current_dir(dir).args(args).env_remove("SLURM_ARRAY_TASK_ID").env_remove("JOB_COMPLETION_INDEX");
    for (k, v) in env {
        command.env(k, v);
    }
    let mut child = command.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("runs");
    let drain = |mut pipe: Box<dyn std::io::Read + Send>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            let _ = pipe.read_to_end(&mut bytes);
            bytes
        })
    };
    let stdout = drain(Box::new(child.stdout.take().unwrap()));
    let stderr = drain(Box::new(child.stderr.take().unwrap()));
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("hybridnav {args:?} did not end within two minutes");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    Output { status, stdout: stdout.join().unwrap(), stderr: stderr.join().unwrap() }
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hybridnav-safety-{}", std::process::id())).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Exit 2, one `hybridnav: error:` line containing `needle`, nothing on stdout.
fn refused(out: &Output, needle: &str) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "message lacks {needle:?}: {err}");
    assert!(out.stdout.is_empty(), "printed: {}", String::from_utf8_lossy(&out.stdout));
}

/// Names in `dir`, sorted (hidden ones included).
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

fn fig13(dir: &Path) -> PathBuf {
    let map = dir.join("r.ron");
    std::fs::copy(map_path("paper-fig13.ron"), &map).unwrap();
    map
}

/// Row 1: an output that is an input, by name, through a symlink or a hard link, is refused
/// and the input is untouched; `stress --html` onto a map of the set too.
#[test]
fn an_output_never_overwrites_an_input() {
    let dir = scratch("output-is-input");
    let map = fig13(&dir);
    let before = std::fs::read(&map).unwrap();
    std::os::unix::fs::symlink("r.ron", dir.join("link.svg")).unwrap();
    std::fs::hard_link(&map, dir.join("hard.html")).unwrap();
    for (flag, target) in [("--plot", "r.ron"), ("--plot", "link.svg"), ("--html", "hard.html"), ("--trace", "r.ron")] {
        let out = hybridnav_in(&dir, &["run", "r.ron", flag, target], &[]);
        refused(&out, "is the input r.ron");
        assert_eq!(std::fs::read(&map).unwrap(), before, "{flag} {target} changed the map");
    }
    let config = dir.join("c.ron");
    std::fs::write(&config, "(sliding_mode: (k2: 2.0))").unwrap();
    refused(&hybridnav_in(&dir, &["run", "r.ron", "--config", "c.ron", "--gif", "c.ron"], &[]), "is the input c.ron");
    refused(&hybridnav_in(&dir, &["gen", "--seed", "1", "--config", "c.ron", "-o", "c.ron"], &[]), "is the input");
    refused(&hybridnav_in(&dir, &["stress", "r.ron", "--html", "r.ron"], &[]), "is the input r.ron");
    refused(&hybridnav_in(&dir, &["run", "r.ron", "--plot", "x.svg", "--html", "x.svg"], &[]), "two outputs");
    assert_eq!(std::fs::read(&map).unwrap(), before);
    assert_eq!(listing(&dir), ["c.ron", "hard.html", "link.svg", "r.ron"], "nothing else was written");
}

/// Row 11: when a command fails, the outputs it staged before the failing one are gone too
/// (`--trace ok.csv --plot /nodir/x.svg` leaves no `ok.csv`), and a good run leaves exactly
/// its outputs, no staging file.
#[test]
fn a_failed_command_leaves_nothing_behind() {
    let dir = scratch("nothing-behind");
    fig13(&dir);
    let out = hybridnav_in(&dir, &["run", "r.ron", "--trace", "ok.csv", "--plot", "/nonexistent-dir/x.svg"], &[]);
    refused(&out, "/nonexistent-dir/x.svg: cannot write");
    let out = hybridnav_in(&dir, &["run", "r.ron", "--trace", "ok.csv", "--html", "sub/none/x.html"], &[]);
    refused(&out, "its directory does not exist");
    refused(
        &hybridnav_in(&dir, &["surface", "--csv", "s.csv", "--plot", "/nonexistent-dir/s.svg"], &[]),
        "cannot write",
    );
    assert_eq!(listing(&dir), ["r.ron"]);
    let out = hybridnav_in(&dir, &["run", "r.ron", "--trace", "ok.csv", "--plot", "p.svg", "--json"], &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(listing(&dir), ["ok.csv", "p.svg", "r.ron"]);
    // The outputs' mode is the umask's, as for any file the user writes (not the staging 0600).
    let exe = env!("CARGO_BIN_EXE_hybridnav");
    let mut umask = Command::new("bash");
    umask.arg("-c").arg("umask 022 && exec \"$0\" run r.ron --plot q.svg").arg(exe).current_dir(&dir);
    assert_eq!(umask.output().unwrap().status.code(), Some(0));
    let mode = std::os::unix::fs::PermissionsExt::mode(&std::fs::metadata(dir.join("q.svg")).unwrap().permissions());
    assert_eq!(mode & 0o777, 0o644, "mode {mode:o}");
    assert!(std::fs::read_to_string(dir.join("ok.csv")).unwrap().lines().count() > 100, "the trace is whole");
}

/// An output that is a device or a FIFO is written to, not renamed over: `--plot /dev/null`
/// leaves `/dev/null` a device (CI runs as root, where a rename would replace it), and a trace
/// into a FIFO reaches its reader.
#[test]
fn outputs_to_devices_and_fifos_are_streams() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch("devices");
    fig13(&dir);
    let out = hybridnav_in(&dir, &["run", "r.ron", "--plot", "/dev/null", "--json"], &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device(), "/dev/null was replaced");
    assert!(!listing(Path::new("/dev")).iter().any(|n| n.starts_with(".null.")), "a staging file left in /dev");
    let fifo = dir.join("trace.fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let reader = std::thread::spawn({
        let fifo = fifo.clone();
        move || std::fs::read_to_string(fifo).unwrap()
    });
    let out = hybridnav_in(&dir, &["run", "r.ron", "--trace", "trace.fifo", "--json"], &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(reader.join().unwrap().lines().count() > 100, "the trace went through the FIFO");
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo(), "the FIFO is still one");
}

/// Row 6: `stress --html` to an unwritable place fails before the batch (a batch of 200 000
/// maps would run for many minutes), naming the path, with nothing written.
#[test]
fn stress_checks_its_outputs_before_the_batch() {
    let dir = scratch("outputs-first");
    let out = hybridnav_in(&dir, &["stress", "--maps", "200000", "--html", "/nonexistent-dir/report.html"], &[]);
    refused(&out, "/nonexistent-dir/report.html");
    std::fs::write(dir.join("file"), "").unwrap();
    let out = hybridnav_in(&dir, &["stress", "--maps", "200000", "--failures", "file/sub"], &[]);
    refused(&out, "file/sub");
    assert_eq!(listing(&dir), ["file"]);
}

/// A stub `sbatch` on PATH that runs what it is given at once: the array's tasks all at the
/// same time (with SLURM_ARRAY_TASK_ID set), then the merge job; it prints a job id.
fn fake_sbatch(dir: &Path) -> PathBuf {
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let script = r#"#!/bin/bash
array=""
for a in "$@"; do case "$a" in --array=*) array="${a#--array=}";; esac; done
job=$(mktemp)
cat > "$job"
if [ -n "$array" ]; then
  for i in $(seq "${array%-*}" "${array#*-}"); do SLURM_ARRAY_TASK_ID=$i bash "$job" >/dev/null 2>&1 & done
  wait
else
  bash "$job" || true
fi
echo 4242
"#;
    let path = bin.join("sbatch");
    std::fs::write(&path, script).unwrap();
    std::fs::set_permissions(&path, std::os::unix::fs::PermissionsExt::from_mode(0o755)).unwrap();
    bin
}

/// Rows 2, 4, 5 and 9: a `--results` directory named with `$(…)` and a space runs nothing and
/// truncates no sibling; relative map and config paths work from another directory; the
/// merged report keeps the `--controllers` comparison and equals the unsharded run; shards run
/// at once into one `--failures` directory, two maps of one stem in different shards, and
/// every failure gets its own files.
#[test]
fn the_slurm_script_runs_nothing_it_was_not_asked_to() {
    let dir = scratch("slurm");
    let bin = fake_sbatch(&dir);
    let work = dir.join("work");
    std::fs::create_dir_all(work.join("maps")).unwrap();
    std::fs::create_dir_all(work.join("more")).unwrap();
    for (seed, file) in [(1, "maps/m1.ron"), (2, "maps/m2.ron"), (3, "maps/m3.ron"), (4, "more/m1.ron")] {
        let out = hybridnav_in(&work, &["gen", "--seed", &seed.to_string(), "-o", file], &[]);
        assert_eq!(out.status.code(), Some(0));
    }
    std::fs::write(work.join("c.ron"), "(sliding_mode: (k2: 2.0))").unwrap();
    let marker = dir.join("pwned");
    let sibling = dir.join("my");
    std::fs::write(&sibling, "keep me").unwrap();
    let results = format!("{} run$(touch {})", sibling.display(), marker.display());
    let args = ["stress", "maps", "more", "--config", "c.ron", "--controllers", "hybrid,fuzzy", "--failures", "fails"];
    let submit = hybridnav_in(&work, &[&args[..], &["--slurm", "2", "--results", &results]].concat(), &[]);
    assert_eq!(submit.status.code(), Some(0), "{}", stderr(&submit));
    let script = dir.join("submit.sh");
    std::fs::write(&script, &submit.stdout).unwrap();
    let text = String::from_utf8_lossy(&submit.stdout);
    assert!(text.contains(&work.join("maps").display().to_string()), "map paths made absolute:\n{text}");
    assert!(text.contains(&work.join("c.ron").display().to_string()), "config path made absolute:\n{text}");
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    let ran = Command::new("bash").arg(&script).current_dir(&dir).env("PATH", path).output().unwrap();
    assert!(ran.status.success(), "{}", String::from_utf8_lossy(&ran.stderr));
    assert!(!marker.exists(), "the script ran the $(…) in --results");
    assert_eq!(std::fs::read_to_string(&sibling).unwrap(), "keep me", "a sibling of --results was truncated");
    let merged = std::fs::read(Path::new(&results).join("merged.json")).expect("the merge job wrote merged.json");
    let merged: hybridnav::experiments::stress::StressReport = serde_json::from_slice(&merged).unwrap();
    // The script runs the maps and config by their absolute paths, which the reports record.
    let (maps, more, config) = (work.join("maps"), work.join("more"), work.join("c.ron"));
    let (maps, more, config) = (maps.to_str().unwrap(), more.to_str().unwrap(), config.to_str().unwrap());
    let absolute = ["stress", maps, more, "--config", config, "--controllers", "hybrid,fuzzy"];
    let whole = hybridnav_in(&dir, &[&absolute[..], &["--json"]].concat(), &[]);
    let whole: hybridnav::experiments::stress::StressReport = serde_json::from_slice(&whole.stdout).unwrap();
    assert!(merged.controllers.is_some(), "merge kept the controllers' comparison");
    assert_eq!(merged.deterministic_view(), whole.deterministic_view());
    // m1.ron of `maps` ran in shard 0, m1.ron of `more` in shard 1, at the same time.
    let fails = listing(&work.join("fails/fuzzy"));
    assert_eq!(
        fails.iter().filter(|n| n.ends_with("-collision.ron") || n.ends_with("-collision-2.ron")).count(),
        4,
        "{fails:?}"
    );
    assert!(fails.contains(&"m1-collision.ron".into()) && fails.contains(&"m1-collision-2.ron".into()), "{fails:?}");
}

/// Row 9: `--slurm` refuses what a run would refuse, and what every task would collide on.
#[test]
fn the_slurm_script_checks_its_inputs_like_a_run() {
    let dir = scratch("slurm-inputs");
    fig13(&dir);
    let slurm =
        |extra: &[&str]| hybridnav_in(&dir, &[&["stress"], extra, &["--slurm", "2", "--results", "r"]].concat(), &[]);
    refused(&slurm(&["r.ron", "--maps", "3"]), "--maps");
    refused(&slurm(&["r.ron", "missing.ron"]), "missing.ron");
    let html = slurm(&["r.ron", "--html", "x.html"]);
    assert_eq!(html.status.code(), Some(2));
    assert!(stderr(&html).contains("--html"), "{}", stderr(&html));
    refused(&slurm(&["--maps", "3", "--config", "nope.ron"]), "nope.ron");
    refused(&slurm(&["--maps", "3", "--controllers", "hybrid,dwa,hybrid"]), "--controllers names hybrid twice");
    assert_eq!(listing(&dir), ["r.ron"], "a refused script creates nothing");
    // More maps than one process holds, in shards that each hold fewer: a script, no maps kept.
    let big = slurm(&["--maps", "1200000"]);
    assert_eq!(big.status.code(), Some(0), "{}", stderr(&big));
    assert!(String::from_utf8_lossy(&big.stdout).contains("--array=0-1"));
}

fn shard(dir: &Path, name: &str, args: &[&str]) -> String {
    let out = hybridnav_in(dir, &[&["stress", "--maps", "6", "--seed", "2", "--json"], args].concat(), &[]);
    assert!(matches!(out.status.code(), Some(0 | 1)), "{}", stderr(&out));
    std::fs::write(dir.join(name), &out.stdout).unwrap();
    name.to_owned()
}

/// Row 3: shards of batches that differ in anything that changes a result do not merge, and the
/// message names the first setting that differs.
#[test]
fn merge_refuses_shards_of_different_batches_naming_the_field() {
    let dir = scratch("merge-fingerprint");
    std::fs::write(dir.join("c.ron"), "(sliding_mode: (k2: 2.0))").unwrap();
    let base = shard(&dir, "s0.json", &["--shard", "0/2"]);
    let cases: [(&[&str], &str); 6] = [
        (&["--config", "c.ron"], "config.sliding_mode.k2"),
        (&["--guidance", "roadmap"], "config.guidance.mode"),
        (&["--wheel-noise", "0.1"], "config.disturbance.wheel_noise"),
        (&["--tracker", "pid"], "config.tracking.tracker"),
        (&["--controllers", "hybrid,dwa"], "other_controllers"),
        (&["--actuator-lag", "0.02"], "config.disturbance.actuator_lag"),
    ];
    for (k, (args, field)) in cases.iter().enumerate() {
        let other = shard(&dir, &format!("s1-{k}.json"), &[&["--shard", "1/2"], *args].concat());
        let out = hybridnav_in(&dir, &["merge", &base, &other], &[]);
        refused(&out, &format!("{other} belongs to another batch than {base}: {field}"));
    }
    let good = shard(&dir, "s1.json", &["--shard", "1/2"]);
    assert_eq!(hybridnav_in(&dir, &["merge", &base, &good], &[]).status.code(), Some(0));
}

/// Row 4: `merge` of `--controllers hybrid,fuzzy` shards keeps the comparison, equal to the
/// unsharded run's.
#[test]
fn merge_keeps_the_controllers_comparison() {
    let dir = scratch("merge-controllers");
    let args = ["--controllers", "hybrid,fuzzy"];
    let files: Vec<String> = (0..3)
        .map(|i| shard(&dir, &format!("s{i}.json"), &[&args[..], &["--shard", &format!("{i}/3")]].concat()))
        .collect();
    let merged = hybridnav_in(
        &dir,
        &[&["merge", "--json"], &files.iter().map(String::as_str).collect::<Vec<_>>()[..]].concat(),
        &[],
    );
    let whole = hybridnav_in(&dir, &[&["stress", "--maps", "6", "--seed", "2", "--json"], &args[..]].concat(), &[]);
    let parse = |o: &Output| serde_json::from_slice::<hybridnav::experiments::stress::StressReport>(&o.stdout).unwrap();
    let (merged, whole) = (parse(&merged), parse(&whole));
    let comparison = merged.controllers.as_ref().expect("the comparison survives the merge");
    assert_eq!(comparison.summaries.len(), 2);
    assert_eq!(merged.deterministic_view(), whole.deterministic_view());
}

/// Row 7: shard headers are checked before anything is sized by them: an index past the count
/// is refused (it panicked), a count of 4·10⁹ does not allocate (it aborted), a count of 10⁷
/// gives a short message (it printed 89 MB).
#[test]
fn merge_checks_shard_headers_before_allocating() {
    let dir = scratch("merge-headers");
    let file = shard(&dir, "s.json", &["--shard", "0/2"]);
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join(&file)).unwrap()).unwrap();
    let with_shard = |name: &str, index: u64, count: u64| {
        let mut r = report.clone();
        r["shard"] = serde_json::json!({"index": index, "count": count});
        r["episodes"] = serde_json::json!([]);
        std::fs::write(dir.join(name), serde_json::to_vec(&r).unwrap()).unwrap();
        hybridnav_in(&dir, &["merge", name], &[])
    };
    refused(&with_shard("past.json", 5, 3), "shard 5/3 is not a shard");
    let huge = with_shard("huge.json", 0, 4_000_000_000);
    refused(&huge, "of 4000000000 are missing");
    let many = with_shard("many.json", 0, 10_000_000);
    refused(&many, "(9999999 in all) of 10000000 are missing");
    assert!(many.stderr.len() < 300, "{} bytes of message", many.stderr.len());
}

/// Row 5: two map files with one stem (`a/m.ron`, `b/m.ron`) get two sets of failure files, and
/// `--failures` pointed at the map directory adds files beside the maps without touching them.
#[test]
fn failure_files_never_collide_or_overwrite() {
    let dir = scratch("failure-names");
    for (sub, seed) in [("a", "11"), ("b", "12")] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        let out = hybridnav_in(&dir, &["gen", "--seed", seed, "-o", &format!("{sub}/m.ron")], &[]);
        assert_eq!(out.status.code(), Some(0));
    }
    let maps_before = (std::fs::read(dir.join("a/m.ron")).unwrap(), std::fs::read(dir.join("b/m.ron")).unwrap());
    let out = hybridnav_in(&dir, &["stress", "a/m.ron", "b/m.ron", "--controller", "fuzzy", "--failures", "a"], &[]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_eq!(
        listing(&dir.join("a")),
        [
            "m-collision-2-shrunk.ron",
            "m-collision-2.config.ron",
            "m-collision-2.ron",
            "m-collision-shrunk.ron",
            "m-collision.config.ron",
            "m-collision.ron",
            "m.ron"
        ]
    );
    let maps_after = (std::fs::read(dir.join("a/m.ron")).unwrap(), std::fs::read(dir.join("b/m.ron")).unwrap());
    assert_eq!(maps_before, maps_after, "a map was overwritten");
    // Again into the same directory: new names, nothing replaced.
    let out = hybridnav_in(&dir, &["stress", "a/m.ron", "--controller", "fuzzy", "--failures", "a"], &[]);
    assert_eq!(out.status.code(), Some(1));
    assert!(dir.join("a/m-collision-3.ron").exists());
    assert_eq!(listing(&dir.join("a")).len(), 10);
}

/// Rows 12 and 13: a map whose name carries terminal escapes and newlines prints inert, on its
/// lines; a map *file* with a newline and `$(…)` in its name gets failure files whose header is
/// one line, that load, and whose replay command, run by bash, replays the failure.
#[test]
fn names_from_files_reach_neither_the_terminal_nor_a_shell() {
    let dir = scratch("names");
    let hostile = "(name: \"x\\u{1b}]0;pwned\\u{7}\\nreached (forged)\", start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 0.2, y: 0.0), obstacles: [])";
    std::fs::write(dir.join("t.ron"), hostile).unwrap();
    let out = hybridnav_in(&dir, &["run", "t.ron"], &[]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(!text.contains('\u{1b}') && !text.contains('\u{7}'), "{text:?}");
    assert!(!text.lines().any(|l| l.starts_with("reached (forged)")), "a newline in the name forged a line: {text}");
    let check = hybridnav_in(&dir, &["check", "t.ron"], &[]);
    assert!(!String::from_utf8_lossy(&check.stdout).contains('\u{1b}'));

    std::fs::create_dir_all(dir.join("maps")).unwrap();
    let name = "m\n) replay: $(touch pwned)\u{1b}[2J.ron";
    let generated = hybridnav_in(&dir, &["gen", "--seed", "11", "-o", &format!("maps/{name}")], &[]);
    assert_eq!(generated.status.code(), Some(0), "{}", stderr(&generated));
    let out = hybridnav_in(&dir, &["stress", "maps", "--controller", "fuzzy", "--failures", "fail\nures"], &[]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("fail\\u{a}ures"), "the newline of the directory printed inert: {}", stderr(&out));
    let failures = dir.join("fail\nures");
    let written = listing(&failures);
    let map = written.iter().find(|n| n.ends_with("-collision.ron")).expect("a failure file");
    assert!(map.chars().all(|c| c.is_ascii_alphanumeric() || "._-".contains(c)), "{map:?}");
    let text = std::fs::read_to_string(failures.join(map)).unwrap();
    let replay = text.lines().find_map(|l| l.strip_prefix("// replay: ")).expect("a replay line");
    assert_eq!(text.lines().filter(|l| l.starts_with("//")).count(), 2, "the header is two lines:\n{text}");
    let loads = hybridnav_in(&failures, &["check", map], &[]);
    assert!(matches!(loads.status.code(), Some(0 | 1)), "the failure file loads: {}", stderr(&loads));
    let exe = Path::new(env!("CARGO_BIN_EXE_hybridnav"));
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    std::os::unix::fs::symlink(exe, bin.join("hybridnav")).unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    let run = Command::new("bash")
        .arg("-c")
        .arg(format!("{replay} --json"))
        .current_dir(&dir)
        .env("PATH", path)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(1), "the replay runs: {}", String::from_utf8_lossy(&run.stderr));
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(v["outcome"], "collision");
    assert!(!dir.join("pwned").exists());
}

/// Row 10: a FIFO as map, config or shard is refused by type at once (it blocked forever); a
/// directory scan names what it skipped (a FIFO, a broken symlink, a directory named `*.ron`)
/// and `--strict` refuses it.
#[test]
fn inputs_must_be_regular_files() {
    let dir = scratch("fifo");
    let map = fig13(&dir);
    let fifo = dir.join("f.ron");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    refused(&hybridnav_in(&dir, &["run", "f.ron"], &[]), "f.ron: not a regular file (a FIFO)");
    refused(&hybridnav_in(&dir, &["run", "r.ron", "--config", "f.ron"], &[]), "not a regular file (a FIFO)");
    refused(&hybridnav_in(&dir, &["merge", "f.ron"], &[]), "not a regular file (a FIFO)");
    std::os::unix::fs::symlink("gone.ron", dir.join("broken.ron")).unwrap();
    std::fs::create_dir_all(dir.join("sub.ron")).unwrap();
    let out = hybridnav_in(&dir, &["stress", ".", "--json"], &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let err = stderr(&out);
    for (name, kind) in [("broken.ron", "a broken symbolic link"), ("f.ron", "a FIFO"), ("sub.ron", "a directory")] {
        assert!(err.contains(&format!("{name}: skipped: {kind}")), "{name} not reported: {err}");
    }
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["maps"], 1, "the map file ran");
    refused(&hybridnav_in(&dir, &["stress", ".", "--strict"], &[]), "skipped");
    assert!(map.exists());
}

/// Row 16: options that contradict each other are refused naming both.
#[test]
fn conflicting_options_are_refused() {
    let dir = scratch("conflicts");
    fig13(&dir);
    let cases: [(&[&str], &str); 7] = [
        (&["stress", "--maps", "3", "--controllers", "fuzzy", "--controller", "dwa"], "--controller"),
        (&["stress", "--maps", "3", "--shard-count", "3"], "--shard-count"),
        (&["stress", "r.ron", "--seed", "4"], "--seed"),
        (&["stress", "r.ron", "--obstacles", "9"], "--obstacles"),
        (&["stress", "r.ron", "--density", "dense"], "--density"),
        (&["stress", "--maps", "3", "--compare", "--selection", "standard"], "--selection"),
        (&["stress", "--maps", "3", "--strict"], "--strict"),
    ];
    for (args, needle) in cases {
        let out = hybridnav_in(&dir, args, &[]);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
        assert!(out.stdout.is_empty());
    }
}
