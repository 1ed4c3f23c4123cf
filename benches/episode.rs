//! Whole-episode benches: `maps/cluttered-room.ron`, and 100 sparse stress maps on one thread,
//! a world per episode (K = 1) and K episodes per rapier world, each beside its physics floor
//! (bare rapier replaying the same runs' velocity changes with the same bodies), and K per world
//! with every contact pair computed (`plant.skip_far_contacts` off). Throughput is in episodes.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use hybridnav::config::Config;
use hybridnav::experiments::bench::fixtures::{record_episode, replay_shared};
use hybridnav::experiments::bench::world_batch::{replay_alone, run_maps_alone, run_maps_shared};
use hybridnav::experiments::stress::default_world_batch;
use hybridnav::harness::ControllerKind;
use hybridnav::harness::{RunSettings, run_map};
use hybridnav::scenario::Map;
use hybridnav::scenario::{Density, generate};
use std::hint::black_box;

fn episodes(c: &mut Criterion) {
    let config = Config::default();
    let settings = RunSettings::new(config.clone(), None, ControllerKind::Hybrid);
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/cluttered-room.ron");
    let room = Map::load(&path, config.robot.body_radius).expect("shipped map");
    let mut group = c.benchmark_group("episode");
    group.sample_size(20);
    group.bench_function("cluttered_room", |b| b.iter(|| run_map(black_box(&room), &settings, |_| {})));
    let spec = config.clutter_spec(20, Density::Sparse);
    let maps: Vec<Map> = (0..100).map(|s| generate(s, &spec).expect("sparse map")).collect();
    group.sample_size(10);
    group.bench_function("sparse_stress_100_maps", |b| {
        b.iter(|| maps.iter().map(|m| run_map(black_box(m), &settings, |_| {}).steps).sum::<usize>())
    });
    group.finish();

    let mut group = c.benchmark_group("world_batch");
    group.sample_size(10);
    group.throughput(Throughput::Elements(maps.len() as u64));
    let k = default_world_batch(&maps);
    group.bench_function("closed_loop_k1", |b| b.iter(|| run_maps_alone(black_box(&maps), &config)));
    group.bench_function(format!("closed_loop_k{k}"), |b| b.iter(|| run_maps_shared(black_box(&maps), &config, k)));
    let mut every_pair = config.clone();
    every_pair.plant.skip_far_contacts = false;
    group.bench_function(format!("closed_loop_k{k}_every_pair"), |b| {
        b.iter(|| run_maps_shared(black_box(&maps), &every_pair, k))
    });
    let recorded: Vec<_> = maps.iter().map(|m| record_episode(m, &config)).collect();
    group.bench_function("bare_rapier_k1", |b| b.iter(|| replay_alone(black_box(&recorded), &config)));
    group.bench_function(format!("bare_rapier_k{k}"), |b| b.iter(|| replay_shared(black_box(&recorded), &config, k)));
    group.finish();
}

criterion_group!(benches, episodes);
criterion_main!(benches);
