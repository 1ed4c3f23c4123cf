//! Many episodes in one rapier world (`--world-batch K`): with one robot per world most of a
//! rapier step is the pipeline's fixed cost, so K robots, each among its own map's obstacles
//! in its own [`Regions`] region, share one step. An episode that ends leaves the world and
//! the next map takes its region, so long and short episodes mix without waiting.
//!
//! Each robot has its own controller, certificate and disturbance stream, and every
//! episode's result equals the lone run of its map ([`super::episode::run_with`]) bit for
//! bit, whatever K, the thread count, or which maps share the world (tested on hundreds of
//! maps, contacts included):
//! - positions: a region's offset does not change the bits ([`Regions`]);
//! - contacts: rapier lays out the whole world's contact constraints together (coloured, in
//!   SIMD lanes), so a step in which the solver pushes on a robot can come out differently
//!   beside other robots than alone (by about 10⁻¹² m of path, where robots hit obstacles, as
//!   under the paper's preset). Such an episode (pushed, or touching: [`ContactState`])
//!   leaves the world at that step and runs again alone; under the default preset robots keep
//!   off obstacles and that is rare (the `stress` summary counts the re-runs, `ran_alone` in
//!   its JSON; docs/performance.md). So does a robot that leaves its region.
//!
//! Wall-clock fields share each world step (less the time spent setting up new maps, which
//! goes to each new map) equally among the episodes stepped.

use crate::interface::Controller;
use crate::math::Real;
use crate::scenario::Map;
use crate::sim::SimParams;
use crate::sim::closed_loop::ClosedLoop;
use crate::sim::episode::{EpisodeResult, SimSettings, run_with};
#[cfg(doc)]
use crate::sim::plant::ContactState;
use crate::sim::plant::Interior;
use crate::sim::plant::{Regions, RobotBody, empty_world, far_pairs};
use rapier2d_f64::prelude::PhysicsWorld;
use std::time::Instant;

// NOTE: a robot at least this far inside its region cannot touch another region's obstacles,
// which keep half a metre from their region's edge.
const REGION_MARGIN: Real = 0.25;

/// One episode in the world: its body, its loop, its share of the wall clock.
struct Slot<'a> {
    index: usize,
    noise_seed: u64,
    body: RobotBody,
    /// Its region less [`REGION_MARGIN`]: a robot outside leaves the world.
    interior: Interior,
    run: ClosedLoop<'a, Box<dyn Controller + Send>>,
    wall_ns: f64,
    /// Joined during the current world step: not charged for it.
    fresh: bool,
}

/// Runs maps in one world of up to `capacity` robots until `next` has none left. `next`
/// hands out (index, map, noise seed); `done` receives each result with its index, in the
/// order the episodes end. `regions` must hold every map `next` hands out. Returns how many
/// episodes were run again alone (see the module doc).
#[must_use = "the count of episodes run again alone"]
pub fn run_shared<'a>(
    config: SimParams<'a>,
    controller: &dyn Fn() -> Box<dyn Controller + Send>,
    regions: Regions,
    capacity: usize,
    mut next: impl FnMut() -> Option<(usize, &'a Map, u64)>,
    mut done: impl FnMut(usize, EpisodeResult),
) -> usize {
    let capacity = capacity.clamp(1, regions.capacity());
    let mut world = empty_world(config);
    let dt = config.plant.time_step;
    let mut slots: Vec<Option<Slot<'a>>> = (0..capacity).map(|_| None).collect();
    let mut fill = |world: &mut PhysicsWorld,
                    region: usize,
                    slot: &mut Option<Slot<'a>>,
                    done: &mut dyn FnMut(usize, EpisodeResult)| {
        // Maps that end before their first step (unreachable, already there) end here.
        while let Some((index, map, noise_seed)) = next() {
            let began = Instant::now();
            let offset = regions.offset(region, map.start.position(), &map.obstacles, config);
            let body = RobotBody::insert(world, config, map.start, &map.obstacles, offset);
            let start = body.read(world);
            let start = (start.pose, start.heading_trig);
            let mut run = ClosedLoop::new(map, config, noise_seed, controller(), dt, start);
            if let Some(wheels) = run.command() {
                let _ = body.actuate(world, run.heading_trig(), wheels, run.clearance());
                *slot = Some(Slot {
                    index,
                    noise_seed,
                    body,
                    interior: regions.interior(region, REGION_MARGIN),
                    run,
                    wall_ns: began.elapsed().as_nanos() as f64,
                    fresh: true,
                });
                return;
            }
            body.remove(world);
            done(index, run.finish(began.elapsed().as_secs_f64() * 1e3));
        }
        *slot = None;
    };
    for (region, slot) in slots.iter_mut().enumerate() {
        fill(&mut world, region, slot, &mut done);
    }
    let mut alone = Vec::new();
    loop {
        let active = slots.iter().filter(|s| s.is_some()).count();
        if active == 0 {
            break;
        }
        let began = Instant::now();
        let mut refill_ns = 0.0;
        far_pairs::step(&mut world);
        for (region, entry) in slots.iter_mut().enumerate() {
            let Some(slot) = entry.as_mut() else { continue };
            let next = slot.body.read(&world);
            let inside = slot.interior.holds(next.centre);
            // The certificate first: its clearance over the step spares the contact graph's
            // walk when no contact point can exist. A tainted run is discarded, so advancing
            // it first changes nothing, and a shared run reports no contact of its own.
            let touched = inside && {
                // rapier moves a body straight within a step: no bend.
                let _ = slot.run.advance((next.pose, next.heading_trig), 0.0, |_| false);
                slot.body.contacts_given_clearance(&world, slot.run.step_floor()).any()
            };
            let ended = if touched || !inside {
                // A contact solved beside other robots' may differ from the lone solve, and a
                // robot out of its region is out of the frame's promise: run it alone.
                if let Some(tainted) = entry.take() {
                    tainted.body.remove(&mut world);
                    alone.push((tainted.index, tainted.run.map(), tainted.noise_seed));
                }
                true
            } else {
                match slot.run.command() {
                    Some(wheels) => {
                        let _ = slot.body.actuate(&mut world, slot.run.heading_trig(), wheels, slot.run.clearance());
                        false
                    }
                    None => {
                        if let Some(ended) = entry.take() {
                            ended.body.remove(&mut world);
                            let spent = began.elapsed().as_nanos() as f64 - refill_ns;
                            let wall_ms = (ended.wall_ns + spent / active as f64) * 1e-6;
                            done(ended.index, ended.run.finish(wall_ms));
                        }
                        true
                    }
                }
            };
            if ended {
                let refill = Instant::now();
                fill(&mut world, region, entry, &mut done);
                refill_ns += refill.elapsed().as_nanos() as f64;
            }
        }
        let share = (began.elapsed().as_nanos() as f64 - refill_ns) / active as f64;
        for slot in slots.iter_mut().flatten() {
            if slot.fresh {
                slot.fresh = false;
            } else {
                slot.wall_ns += share;
            }
        }
    }
    let rerun = alone.len();
    for (index, map, noise_seed) in alone {
        let settings = SimSettings { noise_seed, ..SimSettings::new(config) };
        done(index, run_with(map, settings, controller().as_mut(), |_| {}));
    }
    rerun
}
