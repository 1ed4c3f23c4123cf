//! Zero heap allocations per control step and per certificate step after warm-up, counted by
//! a global allocator that tallies the current thread's allocations only.

use hybridnav::config::Config;
use hybridnav::controller::HybridController;
use hybridnav::experiments::bench::fixtures::{recorded_poses, scene};
use hybridnav::interface::ObstacleSet;
use hybridnav::sim::Certificate;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; the counter is a const-initialised thread local.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn control_and_certificate_steps_allocate_nothing() {
    let config = Config::default();
    for n in [30, 3_000] {
        let map = scene(n, 1);
        let poses = recorded_poses(&map, &config);
        assert!(poses.len() > 500);
        let set = ObstacleSet::for_map(&map, &config);
        let target = map.target.to_vec();
        let mut controller = HybridController::new(&config);
        let mut certificate = Certificate::new(
            &map.obstacles,
            config.robot.body_radius,
            config.selection.safety_margin,
            poses[0].0.position(),
        );
        for (i, (p, trig)) in poses.iter().take(50).enumerate() {
            let _ = controller.step_with_heading_trig(*p, *trig, target, &set, 0.01);
            let _ = certificate.observe(i as f64 * 0.01, p.position());
        }
        let before = allocations();
        let mut avoided = 0;
        for (i, (p, trig)) in poses.iter().enumerate().skip(50) {
            let out = controller.step_with_heading_trig(*p, *trig, target, &set, 0.01);
            avoided += usize::from(out.diagnostics.obstacle.is_some());
            let _ = certificate.observe(i as f64 * 0.01, p.position());
        }
        assert!(avoided > 0, "the replay exercises avoidance");
        assert_eq!(allocations() - before, 0, "{n} obstacles: heap allocations on the hot path");
    }
}

/// The DWA baseline's step allocates nothing either.
#[test]
fn the_dwa_step_allocates_nothing() {
    use hybridnav::interface::Controller;
    let config = Config::default();
    let map = scene(300, 2);
    let set = ObstacleSet::for_map(&map, &config);
    let poses = hybridnav::experiments::bench::fixtures::probe_poses(&map, 64, 3);
    let mut dwa = hybridnav::baselines::dwa::Dwa::new(&config);
    let _ = dwa.step(poses[0], map.target.to_vec(), &set, 0.01);
    let before = allocations();
    for p in &poses {
        let _ = dwa.step(*p, map.target.to_vec(), &set, 0.01);
    }
    assert_eq!(allocations() - before, 0, "heap allocations in the DWA step");
}

/// The count is real: an allocation on this thread is seen (else the test above proves nothing).
#[test]
fn the_counter_sees_allocations() {
    let before = allocations();
    let v: Vec<u8> = Vec::with_capacity(16);
    assert!(allocations() > before);
    drop(v);
}
