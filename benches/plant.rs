//! Plant benches on real episodes: each scene's recorded run replayed from a fresh world each
//! pass. `wheel_model_and_rapier` replays the wheel commands through our plant;
//! `bare_rapier` steps the same world with the body's recorded velocity set on the same steps
//! (the same body state changes, no wheel model): the floor, like with like; `certificate`
//! replays the path through a fresh certificate. Throughput is in steps.

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use hybridnav::config::Config;
use hybridnav::experiments::bench::fixtures::{BareWorld, record_episode, replay_scenes};
use hybridnav::sim::Certificate;
use hybridnav::sim::plant::{Plant, RapierPlant};
use std::hint::black_box;

fn plant(c: &mut Criterion) {
    let config = Config::default();
    let (rr, delta, dt) = (config.robot.body_radius, config.selection.safety_margin, config.plant.time_step);
    for (name, map) in replay_scenes() {
        let episode = record_episode(&map, &config);
        let mut group = c.benchmark_group(format!("plant/{name}"));
        group.throughput(Throughput::Elements(episode.wheels.len() as u64));
        group.bench_function("wheel_model_and_rapier", |b| {
            b.iter_batched(
                || RapierPlant::new(&config, map.start, &map.obstacles),
                |mut plant| {
                    for &w in &episode.wheels {
                        plant.step(black_box(w));
                    }
                },
                BatchSize::LargeInput,
            )
        });
        group.bench_function("bare_rapier", |b| {
            b.iter_batched(
                || BareWorld::new(&map, &config),
                |mut world| {
                    for (&(v, w), &set) in episode.velocities.iter().zip(&episode.actuated) {
                        world.step_with(set, black_box(v), w);
                    }
                },
                BatchSize::LargeInput,
            )
        });
        let path: Vec<_> = episode.poses.iter().map(|p| p.position()).collect();
        group.throughput(Throughput::Elements(path.len() as u64));
        group.bench_function("certificate", |b| {
            b.iter_batched(
                || Certificate::new(&map.obstacles, rr, delta, path[0]),
                |mut certificate| {
                    for (i, &p) in path.iter().enumerate() {
                        black_box(certificate.observe((i + 1) as f64 * dt, black_box(p)));
                    }
                },
                BatchSize::LargeInput,
            )
        });
        group.finish();
    }
}

criterion_group!(benches, plant);
criterion_main!(benches);
