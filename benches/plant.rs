//! Plant benches: one rapier step with our wheel model, the certificate step beside it, and
//! the bare rapier step of the same scene (the floor), for N = 30, 300, 3 000 obstacles.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hybridnav::Config;
use hybridnav::experiments::bench::fixtures::{BareWorld, open_line_scene, recorded_poses, scene};
use hybridnav::paper::robot::WheelSpeeds;
use hybridnav::sim::certificate::Certificate;
use hybridnav::sim::plant::{Plant, RapierPlant};
use std::hint::black_box;

fn plant(c: &mut Criterion) {
    let config = Config::default();
    let mut group = c.benchmark_group("plant");
    for n in [30, 300, 3_000] {
        // NOTE: both worlds move the robot straight along a free diagonal: no contact, so the
        // difference is our wheel model alone.
        let map = open_line_scene(n, 1, 0.1);
        let mut ours = RapierPlant::new(&config, map.start, &map.obstacles);
        let straight = WheelSpeeds { right: 0.0707, left: 0.0707 };
        group.bench_with_input(BenchmarkId::new("wheel_model_and_rapier", n), &n, |b, _| {
            b.iter(|| ours.step(black_box(straight)))
        });
        let mut bare = BareWorld::new(&map, &config);
        group.bench_with_input(BenchmarkId::new("bare_rapier", n), &n, |b, _| b.iter(|| bare.step()));
        // NOTE: the certificate replays a real run through clutter, so that near passes, where
        // clearance is measured exactly, are in the mix.
        let cluttered = scene(n, 1);
        let path: Vec<_> = recorded_poses(&cluttered, &config).iter().map(|p| p.position()).collect();
        let (rr, delta) = (config.robot.body_radius, config.selection.safety_margin);
        let mut certificate = Certificate::new(&cluttered.obstacles, rr, delta, path[0]);
        let mut i = 0;
        group.bench_with_input(BenchmarkId::new("certificate", n), &n, |b, _| {
            b.iter(|| {
                i = (i + 1) % path.len();
                certificate.observe(black_box(i as f64 * 0.01), path[i])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, plant);
criterion_main!(benches);
