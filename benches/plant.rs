//! Plant benches: one rapier step with our wheel model, the certificate step beside it, and
//! the bare rapier step of the same scene (the floor), for N = 30, 300, 3 000 obstacles.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hybridnav::Config;
use hybridnav::bench::{BareWorld, open_line_scene, probe_poses};
use hybridnav::certificate::Certificate;
use hybridnav::plant::{Plant, RapierPlant};
use hybridnav::robot::WheelSpeeds;
use std::hint::black_box;

fn plant(c: &mut Criterion) {
    let config = Config::default();
    let mut group = c.benchmark_group("plant");
    for n in [30, 300, 3_000] {
        let map = open_line_scene(n, 1, 0.1);
        let mut ours = RapierPlant::new(&config, map.start, &map.obstacles);
        let straight = WheelSpeeds { right: 0.0707, left: 0.0707 };
        group.bench_with_input(BenchmarkId::new("wheel_model_and_rapier", n), &n, |b, _| {
            b.iter(|| ours.step(black_box(straight)))
        });
        let mut bare = BareWorld::new(&map, &config);
        group.bench_with_input(BenchmarkId::new("bare_rapier", n), &n, |b, _| b.iter(|| bare.step()));
        let path: Vec<_> = probe_poses(&map, 4096, 7).iter().map(|p| p.position()).collect();
        let mut certificate =
            Certificate::new(&map.obstacles, config.robot.body_radius, config.selection.safety_margin, path[0]);
        let mut i = 0;
        group.bench_with_input(BenchmarkId::new("certificate", n), &n, |b, _| {
            b.iter(|| {
                i = (i + 1) & 4095;
                // NOTE: consecutive probes are far apart, the worst case (every step measured exactly).
                certificate.observe(black_box(i as f64 * 0.01), path[i])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, plant);
criterion_main!(benches);
