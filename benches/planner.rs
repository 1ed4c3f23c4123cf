//! The guidance planner: one tangent-graph plan per map, on dense clutter of 30, 300 and 3 000
//! obstacles (the dense-30 density over a larger square) and on BARN world 58, beside the
//! guided episode of that world (the share planning takes of an episode).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hybridnav::config::Config;
use hybridnav::guidance::{Disc, GuidanceMode, TangentGraph};
use hybridnav::harness::ControllerKind;
use hybridnav::harness::{RunSettings, run_map};
use hybridnav::interface::ObstacleSet;
use hybridnav::scenario::Map;
use hybridnav::scenario::{Density, generate};
use std::hint::black_box;

fn discs(map: &Map, config: &Config) -> Vec<Disc> {
    let set = ObstacleSet::for_map(map, config);
    set.obstacles()
        .iter()
        .enumerate()
        .map(|(i, o)| Disc { centre: o.centre(), radius: set.convergence_radius(i) })
        .collect()
}

fn planner(c: &mut Criterion) {
    let mut config = Config::default();
    config.guidance.mode = GuidanceMode::Roadmap;
    let mut group = c.benchmark_group("plan");
    for n in [30usize, 300, 3000] {
        let mut spec = config.clutter_spec(n, Density::Dense);
        spec.side *= (n as f64 / 30.0).sqrt();
        let map = generate(0, &spec).expect("dense map");
        let discs = discs(&map, &config);
        let (start, target) = (map.start.position(), map.target.to_vec());
        group.sample_size(if n == 3000 { 10 } else { 30 });
        group.bench_with_input(BenchmarkId::new("dense", n), &discs, |b, d| {
            b.iter(|| TangentGraph::new(black_box(d.clone())).plan(start, target).map(|p| p.length))
        });
    }
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/barn/barn-58.ron");
    let barn = Map::load(&path, config.robot.body_radius).expect("shipped map");
    group.sample_size(30);
    group.bench_function("barn-58", |b| {
        b.iter(|| hybridnav::guidance::shortest_path(black_box(&barn), &config).map(|(p, _)| p.length))
    });
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    group.sample_size(10);
    group.bench_function("barn-58 guided episode", |b| b.iter(|| run_map(black_box(&barn), &settings, |_| {}).steps));
    group.finish();
}

criterion_group!(benches, planner);
criterion_main!(benches);
