use hybridnav::experiments::stress::{Shard, StressReport};
use std::path::PathBuf;
use std::process::{Command, Output};

fn hybridnav(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_hybridnav"));
    cmd.args(args)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("JOB_COMPLETION_INDEX");
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().expect("binary runs")
}

fn report(out: &Output) -> StressReport {
    assert!(out.status.code().is_some_and(|c| c <= 1), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("stress --json is a report")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hybridnav-stress-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const BATCH: &[&str] = &["stress", "--maps", "24", "--seed", "11", "--density", "dense", "--obstacles", "25", "--json"];

#[test]
fn gen_writes_byte_identical_ron_for_one_seed() {
    let a = hybridnav(&["gen", "--seed", "42", "--density", "dense"], &[]);
    let b = hybridnav(&["gen", "--seed", "42", "--density", "dense"], &[]);
    assert_eq!(a.status.code(), Some(0));
    assert_eq!(a.stdout, b.stdout);
    let file = scratch("gen").join("m.ron");
    std::fs::write(&file, &a.stdout).unwrap();
    assert_eq!(hybridnav(&["check", file.to_str().unwrap()], &[]).status.code(), Some(0), "the written map loads");
}

/// The same arguments give the same summary for any thread count, run after run, reactive
/// and guided (where every episode is planned).
#[test]
fn summary_is_identical_for_one_and_two_jobs() {
    for guidance in ["none", "roadmap"] {
        let run = |jobs: &str| report(&hybridnav(&[BATCH, &["--jobs", jobs, "--guidance", guidance]].concat(), &[]));
        let (one, two, again) = (run("1"), run("2"), run("2"));
        assert_eq!(one.summary.maps, 24);
        assert_eq!(one.deterministic_view(), two.deterministic_view(), "{guidance}");
        assert_eq!(two.deterministic_view(), again.deterministic_view(), "{guidance}");
        if guidance == "roadmap" {
            assert!(one.episodes.iter().all(|e| e.planned_length_m > 0.0));
            assert!(one.summary.planning.is_some());
        }
    }
}

/// `--world-batch` changes how many episodes share a rapier world, never the summary; 0 is a
/// usage error naming the flag, with nothing on stdout.
#[test]
fn world_batch_does_not_change_the_summary() {
    let run = |k: &str| report(&hybridnav(&[BATCH, &["--jobs", "2", "--world-batch", k]].concat(), &[]));
    let (one, sixteen) = (run("1"), run("16"));
    assert_eq!(one.deterministic_view(), sixteen.deterministic_view());
    assert_eq!(one.deterministic_view(), run("5").deterministic_view());
    // The report says how the batch ran: robots that hit obstacles ran alone.
    assert_eq!((sixteen.world_batch, sixteen.ran_alone), (16, 0));
    // Without the flag, K follows the maps' size: 64 for these, 16 for the BARN worlds.
    let default = report(&hybridnav(&[BATCH, &["--jobs", "2"]].concat(), &[]));
    assert_eq!((default.world_batch, default.ran_alone), (64, 0));
    assert_eq!(one.deterministic_view(), default.deterministic_view());
    let barn = concat!(env!("CARGO_MANIFEST_DIR"), "/maps/barn");
    assert_eq!(report(&hybridnav(&["stress", barn, "--jobs", "1", "--json"], &[])).world_batch, 16);
    let paper = report(&hybridnav(&[BATCH, &["--jobs", "2", "--preset", "paper"]].concat(), &[]));
    assert!(paper.ran_alone > 0 && paper.summary.collisions > 0);
    let bad = hybridnav(&[BATCH, &["--world-batch", "0"]].concat(), &[]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(bad.stdout.is_empty());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--world-batch"), "{}", String::from_utf8_lossy(&bad.stderr));
}

/// `merge` of three shards (one from `--shard`, one from Slurm's variables, one from a
/// Kubernetes index) is the unsharded summary.
#[test]
fn merge_of_three_shards_equals_the_unsharded_run() {
    let dir = scratch("merge");
    let whole = report(&hybridnav(BATCH, &[]));
    let shard0 = hybridnav(&[BATCH, &["--shard", "0/3"]].concat(), &[]);
    let shard1 = hybridnav(BATCH, &[("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_ARRAY_TASK_COUNT", "3")]);
    let shard2 = hybridnav(&[BATCH, &["--shard-count", "3"]].concat(), &[("JOB_COMPLETION_INDEX", "2")]);
    let mut files = Vec::new();
    for (k, out) in [shard0, shard1, shard2].iter().enumerate() {
        let r = report(out);
        assert_eq!(r.shard, Some(Shard { index: k, count: 3 }));
        assert_eq!(r.summary.maps, 8);
        let f = dir.join(format!("shard{k}.json"));
        std::fs::write(&f, &out.stdout).unwrap();
        files.push(f);
    }
    let args: Vec<&str> = ["merge", "--json"].into_iter().chain(files.iter().map(|f| f.to_str().unwrap())).collect();
    let merged = report(&hybridnav(&args, &[]));
    assert_eq!(merged.deterministic_view(), whole.deterministic_view());

    let missing = hybridnav(&["merge", files[0].to_str().unwrap(), files[1].to_str().unwrap()], &[]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("shards 2 of 3 are missing"));
}

/// A failing map is written with its seed and outcome in the name, replays to the same
/// outcome, and its shrunk copy has fewer obstacles and still fails the same way.
#[test]
fn failures_are_written_replayable_and_shrunk() {
    let dir = scratch("failures");
    let out = hybridnav(
        &[
            "stress",
            "--maps",
            "3",
            "--seed",
            "5",
            "--controller",
            "fuzzy",
            "--json",
            "--failures",
            dir.to_str().unwrap(),
        ],
        &[],
    );
    let r = report(&out);
    assert_eq!(out.status.code(), Some(1), "fuzzy alone collides somewhere");
    let failed: Vec<_> = r.episodes.iter().filter(|e| e.failed()).collect();
    assert!(!failed.is_empty());
    for e in failed {
        let stem = format!("seed-{}-{}", e.seed, e.outcome.label());
        let full = dir.join(format!("{stem}.ron"));
        let shrunk = dir.join(format!("{stem}-shrunk.ron"));
        for (file, expect_fewer) in [(&full, false), (&shrunk, true)] {
            let replay = hybridnav(&["run", file.to_str().unwrap(), "--controller", "fuzzy", "--json"], &[]);
            assert_eq!(replay.status.code(), Some(1), "{}", file.display());
            let v: serde_json::Value = serde_json::from_slice(&replay.stdout).unwrap();
            assert_eq!(v["outcome"], e.outcome.label(), "{} replays to another outcome", file.display());
            if expect_fewer {
                let count = |f: &PathBuf| std::fs::read_to_string(f).unwrap().matches("radius").count();
                assert!(count(&shrunk) < count(&full), "shrunk copy is not smaller");
            }
        }
        let regenerated = hybridnav(&["gen", "--seed", &e.seed.to_string()], &[]);
        let written = std::fs::read_to_string(&full).unwrap();
        assert!(written.ends_with(&String::from_utf8(regenerated.stdout).unwrap()), "gen --seed rebuilds the map");
    }
}

#[test]
fn shard_environment_is_read_as_documented() {
    let env = |pairs: &'static [(&'static str, &'static str)]| {
        move |k: &str| pairs.iter().find(|(n, _)| *n == k).map(|(_, v)| v.to_string())
    };
    assert_eq!(Shard::from_env(env(&[]), None), Ok(None));
    let slurm = env(&[("SLURM_ARRAY_TASK_ID", "5"), ("SLURM_ARRAY_TASK_MIN", "4"), ("SLURM_ARRAY_TASK_COUNT", "3")]);
    assert_eq!(Shard::from_env(slurm, None), Ok(Some(Shard { index: 1, count: 3 })));
    assert_eq!(Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "2")]), Some(4)), Ok(Some(Shard { index: 2, count: 4 })));
    assert!(Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "2")]), None).is_err(), "an index needs a count");
    assert!(Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "7")]), Some(4)).is_err(), "index past the count");
    assert!(Shard::parse("3/3").is_err() && Shard::parse("x").is_err());
    assert_eq!(Shard::parse("2/5"), Ok(Shard { index: 2, count: 5 }));
}

/// Under disturbances a failure replays from its file alone: the header holds the exact
/// command (config file with the disturbances, controller, the map's noise seed), the replay
/// ends the same way, and the shrunk copy, shrunk under the same settings, fails the same way.
/// (Before, shrinking and replay used noise seed 0 while the run used the map's own.)
#[test]
fn disturbed_failures_replay_with_the_command_in_their_header() {
    let dir = scratch("disturbed-failures");
    let out = hybridnav(
        &[
            "stress",
            "--maps",
            "6",
            "--seed",
            "3",
            "--wheel-noise",
            "2.5",
            "--pose-noise",
            "0.02",
            "--json",
            "--failures",
            dir.to_str().unwrap(),
        ],
        &[],
    );
    let r = report(&out);
    let failed: Vec<_> = r.episodes.iter().filter(|e| e.failed()).collect();
    assert!(failed.len() >= 2, "the disturbances make some maps fail");
    for e in failed {
        let stem = format!("seed-{}-{}", e.seed, e.outcome.label());
        assert!(dir.join(format!("{stem}.config.ron")).exists());
        for file in [dir.join(format!("{stem}.ron")), dir.join(format!("{stem}-shrunk.ron"))] {
            let text = std::fs::read_to_string(&file).unwrap();
            let replay = text.lines().find_map(|l| l.strip_prefix("// replay: hybridnav ")).expect("replay line");
            let mut args: Vec<&str> = replay.split_whitespace().collect();
            assert!(args.contains(&"--noise-seed") && args.contains(&e.seed.to_string().as_str()), "{replay}");
            args.push("--json");
            let run = hybridnav(&args, &[]);
            let v: serde_json::Value = serde_json::from_slice(&run.stdout).expect("replay prints JSON");
            assert_eq!(v["outcome"], e.outcome.label(), "{} replays to another outcome", file.display());
            assert_eq!(v["verdict"], e.verdict.label(), "{} replays to another verdict", file.display());
        }
    }
}

/// `merge` names what is wrong with a set of shard reports: the missing shards by index, or the
/// shard given twice.
#[test]
fn merge_names_missing_and_duplicate_shards() {
    let dir = scratch("merge-shards");
    let mut files = Vec::new();
    for i in 0..4 {
        let out = hybridnav(&["stress", "--maps", "8", "--seed", "2", "--json", "--shard", &format!("{i}/4")], &[]);
        let file = dir.join(format!("shard-{i}.json"));
        std::fs::write(&file, &out.stdout).unwrap();
        files.push(file.to_str().unwrap().to_owned());
    }
    let merge = |names: &[&str]| {
        let mut args = vec!["merge"];
        args.extend(names);
        let out = hybridnav(&args, &[]);
        (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    let (code, stderr) = merge(&[&files[0], &files[2]]);
    assert_eq!(code, Some(2));
    assert!(stderr.contains("shards 1, 3 of 4 are missing"), "{stderr}");
    let (code, stderr) = merge(&[&files[0], &files[1], &files[1], &files[2], &files[3]]);
    assert_eq!(code, Some(2));
    assert!(stderr.contains("shard 1/4 is given twice"), "{stderr}");
    let (code, _) = merge(&[&files[3], &files[1], &files[0], &files[2]]);
    assert_eq!(code, Some(0));
}

/// `--controllers` runs each controller on the same maps: one summary per controller, the first
/// being the report's main run, and the maps where some succeeded and others failed.
#[test]
fn controllers_are_compared_on_the_same_maps() {
    let out = hybridnav(&["stress", "--maps", "6", "--seed", "4", "--controllers", "hybrid,fuzzy", "--json"], &[]);
    let r = report(&out);
    let c = r.controllers.as_ref().expect("a controller comparison");
    let names: Vec<&str> = c.summaries.iter().map(|(n, _)| n.label()).collect();
    assert_eq!(names, ["hybrid", "fuzzy"]);
    assert_eq!(c.summaries[0].1, r.summary, "the first controller is the main run");
    let fuzzy = &c.summaries[1].1;
    assert!(fuzzy.collisions > 0, "fuzzy alone collides: {fuzzy:?}");
    assert_eq!(c.split_maps.len(), r.summary.reached - fuzzy.reached, "hybrid reaches all, fuzzy only some");
}
