//! Whole-episode benches: `maps/cluttered-room.ron`, and 100 sparse stress maps on one thread.

use criterion::{Criterion, criterion_group, criterion_main};
use hybridnav::scenario::clutter::{ClutterSpec, Density, generate};
use hybridnav::sim::episode::{RunSettings, run_map};
use hybridnav::{Config, ControllerKind, Map};
use std::hint::black_box;

fn episodes(c: &mut Criterion) {
    let config = Config::default();
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/cluttered-room.ron");
    let room = Map::load(&path, config.robot.body_radius).expect("shipped map");
    let mut group = c.benchmark_group("episode");
    group.sample_size(20);
    group.bench_function("cluttered_room", |b| b.iter(|| run_map(black_box(&room), &settings, |_| {})));
    let spec = ClutterSpec::new(20, Density::Sparse, &config);
    let maps: Vec<Map> = (0..100).map(|s| generate(s, &spec).expect("sparse map")).collect();
    group.sample_size(10);
    group.bench_function("sparse_stress_100_maps", |b| {
        b.iter(|| maps.iter().map(|m| run_map(black_box(m), &settings, |_| {}).steps).sum::<usize>())
    });
    group.finish();
}

criterion_group!(benches, episodes);
criterion_main!(benches);
