use hybridnav::config::Config;
use hybridnav::config::Preset;
use hybridnav::experiments::stress::{
    EpisodeRecord, MAX_WORLD_BATCH, MIN_WORLD_BATCH, Shard, StressSpec, default_world_batch, run_batch,
    run_batch_counted,
};
use hybridnav::harness::ControllerKind;
use hybridnav::harness::run_shared;
use hybridnav::harness::{RunSettings, run_map};
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::scenario::{Density, Map};
use hybridnav::sim::Outcome;
use hybridnav::sim::plant::{FRAME_MIN, Regions};

/// A record without its wall-clock fields: what must not depend on K.
fn deterministic(mut r: EpisodeRecord) -> EpisodeRecord {
    r.controller_step_ns = 0.0;
    r.planning_ms = 0.0;
    r.wall_ms = 0.0;
    r
}

fn spec(config: &Config, density: Density, obstacles: usize, maps: usize, world_batch: usize) -> StressSpec {
    let clutter = config.clutter_spec(obstacles, density);
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    StressSpec { maps, seed: 5, clutter, settings, shard: Shard::ALL, world_batch: Some(world_batch) }
}

/// Runs `maps` with K = `world_batch` on `jobs` threads; the records and how many episodes
/// ran again alone.
fn counted(spec: &StressSpec, maps: &[(usize, Map)], world_batch: usize, jobs: usize) -> (Vec<EpisodeRecord>, usize) {
    let mut spec = spec.clone();
    spec.world_batch = Some(world_batch);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build().unwrap();
    let (records, alone) = pool.install(|| run_batch_counted(&spec, maps, spec.settings.config.selection.rule, &|| {}));
    (records.into_iter().map(deterministic).collect(), alone)
}

fn records(spec: &StressSpec, maps: &[(usize, Map)], world_batch: usize, jobs: usize) -> Vec<EpisodeRecord> {
    counted(spec, maps, world_batch, jobs).0
}

fn shipped_barn() -> Vec<(usize, Map)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/barn");
    let set = hybridnav::scenario::MapSet::expand(&[dir]).unwrap();
    let indices: Vec<usize> = (0..set.len()).collect();
    set.load(&indices, Config::default().robot.body_radius).maps
}

/// Every map's episode in a shared world equals its run in a world of its own, bit for bit:
/// 150 sparse, 120 dense and the shipped BARN worlds, for the default K on two threads (64
/// robots to a world for the sparse maps, 60 for the dense, 6 for the BARN ones: a world holds
/// at most a thread's share) and K = 7 on one, against
/// K = 1 (a world per episode, [`run_map`]).
#[test]
fn shared_worlds_give_every_map_its_lone_result_bit_for_bit() {
    let config = Config::default();
    let sparse = spec(&config, Density::Sparse, 20, 150, 1);
    let dense = spec(&config, Density::Dense, 30, 120, 1);
    let cases = [
        ("sparse", sparse.clone(), sparse.generate_all().unwrap()),
        ("dense", dense.clone(), dense.generate_all().unwrap()),
        ("barn", sparse, shipped_barn()),
    ];
    let mut outcomes = std::collections::BTreeSet::new();
    for (name, spec, maps) in &cases {
        let lone = records(spec, maps, 1, 2);
        assert_eq!(lone.len(), maps.len());
        outcomes.extend(lone.iter().map(|r| r.outcome.label()));
        let k = default_world_batch(maps.iter().map(|(_, m)| m));
        let (batched, alone) = counted(spec, maps, k, 2);
        assert_eq!(batched, lone, "{name}: K = {k} differs from a world per episode");
        // Shared for real: the default preset keeps robots off obstacles, so no episode was
        // handed back to run alone (which would give the lone result whatever the batch did).
        assert_eq!(alone, 0, "{name}: episodes ran alone");
        assert_eq!(records(spec, maps, 7, 1), lone, "{name}: K = 7 differs from a world per episode");
    }
    // The maps cover more than easy runs: the dense and BARN ones include stuck robots.
    assert!(outcomes.contains("reached") && outcomes.contains("stuck"), "{outcomes:?}");
}

/// The default K keeps about 4096 obstacles in a world: 64 robots among generated sparse or
/// dense maps, 16 among the BARN worlds (264 obstacles on average), never fewer than 16 nor
/// more than 64.
#[test]
fn the_default_world_batch_follows_the_maps_size() {
    let config = Config::default();
    let sparse = spec(&config, Density::Sparse, 20, 40, 1).generate_all().unwrap();
    let dense = spec(&config, Density::Dense, 30, 40, 1).generate_all().unwrap();
    let k = |maps: &[(usize, Map)]| default_world_batch(maps.iter().map(|(_, m)| m));
    assert_eq!((k(&sparse), k(&dense)), (64, 64));
    assert_eq!(k(&shipped_barn()), 16);
    let with = |n: usize| -> Vec<Map> {
        sparse.iter().map(|(_, m)| Map { obstacles: vec![m.obstacles[0]; n], ..m.clone() }).collect()
    };
    assert_eq!(default_world_batch(&with(100)), 40, "4096 / 100 obstacles");
    let empty = with(0);
    assert_eq!(default_world_batch(&empty), MAX_WORLD_BATCH);
    assert_eq!(default_world_batch(&[]), MAX_WORLD_BATCH);
    let huge: Vec<Map> =
        shipped_barn().into_iter().map(|(_, m)| Map { obstacles: [&m.obstacles[..]; 4].concat(), ..m }).collect();
    assert_eq!(default_world_batch(&huge), MIN_WORLD_BATCH);
}

/// The same with noisy, lagging, slower-than-the-step actuation (each episode its own noise
/// stream), under the paper's preset (collisions) and under guidance (plans, replans).
#[test]
fn disturbed_paper_and_guided_batches_match_lone_runs() {
    let mut noisy = Config::default();
    noisy.disturbance.wheel_noise = 0.05;
    noisy.disturbance.actuator_lag = 0.05;
    noisy.disturbance.control_period = Some(0.03);
    let paper = Config::preset(Preset::Paper);
    let mut guided = Config::default();
    guided.guidance.mode = hybridnav::guidance::GuidanceMode::Roadmap;
    for (name, config) in [("noisy", noisy), ("paper", paper), ("guided", guided)] {
        let spec = spec(&config, Density::Dense, 30, 48, 1);
        let maps = spec.generate_all().unwrap();
        let lone = records(&spec, &maps, 1, 2);
        if name == "paper" {
            assert!(lone.iter().any(|r| r.outcome == Outcome::Collision), "the paper preset collides in dense clutter");
        }
        let batched = records(&spec, &maps, 12, 2);
        for (a, b) in batched.iter().zip(&lone) {
            if a != b {
                eprintln!(
                    "{name} map {}: batched {:?} {:?} {} {} lone {:?} {:?} {} {}",
                    a.index,
                    a.outcome,
                    a.verdict,
                    a.steps,
                    a.path_length_m,
                    b.outcome,
                    b.verdict,
                    b.steps,
                    b.path_length_m
                );
            }
        }
        assert_eq!(batched, lone, "{name}");
    }
}

/// Sixteen copies of one map, started together in one world, give sixteen times the lone
/// result: had two regions overlapped, their robots would have met each other's obstacles.
/// The regions tile the frame [2¹², 2¹³)² at whole-metre offsets, each holding the map's reach.
#[test]
fn copies_of_one_map_in_one_world_never_meet() {
    let config = Config::default();
    let spec = spec(&config, Density::Dense, 30, 1, 1);
    let map = spec.map(0).unwrap();
    let lone = run_map(&map, &RunSettings::new(config.clone(), None, ControllerKind::Hybrid), |_| {});
    let regions = Regions::for_maps([(map.start.position(), &map.obstacles[..])], &config);
    assert!(regions.capacity() >= 16);
    let offsets: Vec<_> =
        (0..regions.capacity()).map(|s| regions.offset(s, map.start.position(), &map.obstacles, &config)).collect();
    let reach = 2.0 * config.robot.wheel_speed_max * config.episode.time_limit;
    for (i, a) in offsets.iter().enumerate() {
        assert!(a.iter().all(|v| v.fract() == 0.0), "offset {a:?} is not whole metres");
        let start = map.start.position() + a;
        assert!(
            start.iter().all(|v| *v - reach >= FRAME_MIN && *v + reach < 2.0 * FRAME_MIN),
            "region {i} leaves the frame"
        );
        for b in &offsets[i + 1..] {
            assert!((a - b).amax() >= 2.0 * reach, "regions {a:?} and {b:?} are within reach of each other");
        }
    }
    let mut queue = (0..16).map(|i| (i, &map, 0));
    let mut results = Vec::new();
    let alone = run_shared(&config, ControllerKind::Hybrid, regions, 16, || queue.next(), |i, r| results.push((i, r)));
    assert_eq!(alone, 0, "every copy ran in the shared world");
    assert_eq!(results.len(), 16);
    for (i, mut r) in results {
        r.wall_ms = lone.wall_ms;
        r.controller_step_ns = lone.controller_step_ns;
        assert_eq!(r, lone, "copy {i}");
    }
}

/// A map whose reach does not fit a region of the frame (a 10⁴ s time limit) runs one to a
/// world, with the lone result, whatever K asks.
#[test]
fn a_map_too_big_for_a_region_runs_alone() {
    let mut config = Config::default();
    config.episode.time_limit = 1e4;
    let spec = spec(&config, Density::Sparse, 20, 6, 1);
    let maps = spec.generate_all().unwrap();
    let regions = Regions::for_maps(maps.iter().map(|(_, m)| (m.start.position(), &m.obstacles[..])), &config);
    assert_eq!(regions.capacity(), 1);
    let lone = records(&spec, &maps, 1, 1);
    assert!(lone.iter().all(|r| r.outcome == Outcome::Reached));
    assert_eq!(records(&spec, &maps, 16, 1), lone);
}

/// The selection rule of the batch reaches the shared worlds too (the `standard` rule
/// changes runs, and K does not).
#[test]
fn the_standard_rule_runs_the_same_in_shared_worlds() {
    let config = Config::default();
    let spec = spec(&config, Density::Sparse, 20, 40, 16);
    let maps = spec.generate_all().unwrap();
    let run = |k: usize, rule: SelectionRule| {
        let mut spec = spec.clone();
        spec.world_batch = Some(k);
        run_batch(&spec, &maps, rule, &|| {}).into_iter().map(deterministic).collect::<Vec<_>>()
    };
    let standard = run(16, SelectionRule::Standard);
    assert_eq!(standard, run(1, SelectionRule::Standard));
    assert_ne!(standard, run(16, SelectionRule::Proposed));
}

/// Skipping rapier's contact computation for robots the certificate puts beyond reach
/// (`plant.skip_far_contacts`, on by default) changes no result: 48 dense maps under the
/// default preset and under the paper's (collisions, pushes, episodes handed back to run
/// alone), in shared worlds and alone, against the same runs computing every pair.
#[test]
fn skipping_far_contacts_changes_no_episode() {
    for (name, config) in [("default", Config::default()), ("paper", Config::preset(Preset::Paper))] {
        let skipping = spec(&config, Density::Dense, 30, 48, 1);
        let mut full = skipping.clone();
        full.settings.config.plant.skip_far_contacts = false;
        let maps = skipping.generate_all().unwrap();
        for k in [1, 16] {
            let (ours, alone) = counted(&skipping, &maps, k, 2);
            let (theirs, theirs_alone) = counted(&full, &maps, k, 2);
            assert_eq!(ours, theirs, "{name}, K = {k}");
            assert_eq!(alone, theirs_alone, "{name}, K = {k}: episodes ran alone");
            if name == "paper" {
                assert!(ours.iter().any(|r| r.outcome == Outcome::Collision), "the paper preset collides here");
            }
        }
    }
}

/// The lone loop hands the plant, before every step, the robot's clearance at the pose the
/// step starts from (what the plant may skip contact work on): once a step, equal to a fresh
/// measurement at the plant's pose.
#[test]
fn the_loop_hands_the_plant_its_clearance_before_every_step() {
    use hybridnav::harness::run_loop;
    use hybridnav::math::{Pose, Real};
    use hybridnav::paper::robot::WheelSpeeds;
    use hybridnav::sim::Certificate;
    use hybridnav::sim::plant::{Plant, RapierPlant};

    struct Recording<'a> {
        plant: RapierPlant,
        certificate: Certificate,
        handed: &'a mut Vec<(Real, Real)>,
        pending: bool,
    }
    impl Plant for Recording<'_> {
        fn pose(&self) -> Pose {
            self.plant.pose()
        }
        fn heading_trig(&self) -> (Real, Real) {
            self.plant.heading_trig()
        }
        fn step(&mut self, wheels: WheelSpeeds) {
            self.step_facing(wheels, self.plant.heading_trig());
        }
        fn step_facing(&mut self, wheels: WheelSpeeds, heading_trig: (Real, Real)) {
            assert!(std::mem::take(&mut self.pending), "a step without a clearance");
            self.plant.step_facing(wheels, heading_trig);
        }
        fn time_step(&self) -> Real {
            self.plant.time_step()
        }
        fn set_clearance(&mut self, clearance: Real) {
            assert!(!self.pending, "two clearances for one step");
            self.pending = true;
            let measured = self.certificate.clearance_at(self.plant.pose().position()).0;
            self.handed.push((clearance, measured));
            self.plant.set_clearance(clearance);
        }
    }

    let config = Config::default();
    let spec = spec(&config, Density::Dense, 30, 4, 1);
    for (_, map) in spec.generate_all().unwrap() {
        let mut handed = Vec::new();
        let (rr, delta) = (config.robot.body_radius, config.selection.safety_margin);
        let mut plant = Recording {
            plant: RapierPlant::new(&config, map.start, &map.obstacles),
            certificate: Certificate::new(&map.obstacles, rr, delta, map.start.position()),
            handed: &mut handed,
            pending: false,
        };
        let result = run_loop(&mut plant, &map, &spec.settings, |_| {});
        assert_eq!(handed.len(), result.steps);
        for (step, (clearance, measured)) in handed.iter().enumerate() {
            assert!((clearance - measured).abs() <= 1e-9, "step {step}: handed {clearance}, measured {measured}");
        }
    }
}
