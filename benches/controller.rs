//! Controller benches: the fuzzy inference, the attraction step, the avoidance step (the
//! controller's own code), action selection over N obstacles, and the full hybrid step
//! replaying real episodes of the two bench scenes.

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hybridnav::config::Config;
use hybridnav::controller::{HybridController, select};
use hybridnav::experiments::bench::fixtures::{
    AvoidanceBench, fuzzy_inputs, probe_poses, record_episode, replay_scenes, scene,
};
use hybridnav::interface::ObstacleSet;
use hybridnav::math::Vec2;
use hybridnav::paper::action_selection::SelectionRule;
use hybridnav::paper::attraction::AttractionController;
use std::hint::black_box;

fn fuzzy(c: &mut Criterion) {
    let config = Config::default();
    let attraction = AttractionController::new(&config.fuzzy, &config.robot);
    let inputs = fuzzy_inputs(1024, 6);
    let mut group = c.benchmark_group("fuzzy");
    let mut i = 0;
    group.bench_function("inference_35_rules", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let (d, phi) = inputs[i];
            attraction.inference().evaluate(black_box(d), black_box(phi))
        })
    });
    group.bench_function("inference_35_rules_literal", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let (d, phi) = inputs[i];
            hybridnav::reference::sugeno_literal(attraction.inference(), black_box(d), black_box(phi))
        })
    });
    let map = scene(30, 1);
    let poses = probe_poses(&map, 1024, 2);
    let target = map.target.to_vec();
    group.bench_function("attraction_step", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            attraction.command(black_box(poses[i]), target)
        })
    });
    group.finish();
}

fn avoidance(c: &mut Criterion) {
    let config = Config::default();
    let mut bench = AvoidanceBench::new(&config, 3);
    let mut i = 0;
    c.bench_function("avoidance_step", |b| {
        b.iter(|| {
            i += 1;
            bench.step(black_box(i))
        })
    });
}

fn selection(c: &mut Criterion) {
    let config = Config::default();
    let mut group = c.benchmark_group("selection");
    for n in [10, 100, 1_000, 10_000, 100_000] {
        let map = scene(n, 4);
        let set = ObstacleSet::for_map(&map, &config);
        let probes = probe_poses(&map, 1024, 5);
        let target = map.target.to_vec();
        let mut i = 0;
        group.bench_with_input(BenchmarkId::new("proposed", n), &n, |b, _| {
            b.iter(|| {
                i = (i + 1) & 1023;
                let p = probes[i];
                let heading = Vec2::new(p.heading.cos(), p.heading.sin());
                select(
                    &set,
                    &config.extensions,
                    SelectionRule::Proposed,
                    black_box(p.position()),
                    heading,
                    target,
                    None,
                    None,
                )
            })
        });
    }
    group.finish();
}

/// The hybrid step replaying the poses of a real episode of each scene, from a fresh
/// controller each pass; throughput in steps.
fn hybrid(c: &mut Criterion) {
    let config = Config::default();
    let mut group = c.benchmark_group("hybrid_step");
    for (name, map) in replay_scenes() {
        let episode = record_episode(&map, &config);
        let set = ObstacleSet::for_map(&map, &config);
        let target = map.target.to_vec();
        let dt = config.plant.time_step;
        group.throughput(Throughput::Elements(episode.poses.len() as u64));
        group.bench_function(name, |b| {
            b.iter_batched(
                || HybridController::new(&config),
                |mut controller| {
                    for (&p, &trig) in episode.poses.iter().zip(&episode.heading_trigs) {
                        black_box(controller.step_with_heading_trig(black_box(p), trig, target, &set, dt));
                    }
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

/// The DWA baseline's step (231 samples, 20 rollout steps each) at 30 and 300 obstacles.
fn dwa(c: &mut Criterion) {
    use hybridnav::interface::Controller;
    let config = Config::default();
    let mut group = c.benchmark_group("dwa_step");
    for n in [30, 300] {
        let map = scene(n, 4);
        let set = ObstacleSet::for_map(&map, &config);
        let probes = probe_poses(&map, 1024, 5);
        let target = map.target.to_vec();
        let mut dwa = hybridnav::baselines::dwa::Dwa::new(&config);
        let mut i = 0;
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                i = (i + 1) & 1023;
                dwa.step(black_box(probes[i]), target, &set, config.plant.time_step)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, fuzzy, avoidance, selection, hybrid, dwa);
criterion_main!(benches);
