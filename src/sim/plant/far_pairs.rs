//! Far pairs (`plant.skip_far_contacts`): a robot the certificate proves out of reach of
//! every contact point rapier could make takes no part in rapier's next narrow phase.
//!
//! NOTE: why. rapier's narrow phase updates the robot's pair with its map's obstacle compound
//! every step, wherever the robot is: a walk of the compound's tree and a ball–ball manifold
//! per obstacle near the robot's box, about a quarter of rapier's step, although a robot
//! farther from every obstacle than its contact reach gets no contact point from it. The
//! certificate measures that clearance exactly each step anyway, so the loop hands it to the
//! body, and a robot beyond reach (of contact points, and of rapier's CCD sweep, which obeys
//! the same filter) is flagged for rapier's pair filter, which then clears the pair without
//! computing it: the solver sees no constraint either way. One difference remains inside
//! rapier: a cleared pair forgets its contact-recycling base, so after a robot comes back
//! within reach the two runs may recycle on different steps; that can matter only for a robot
//! creeping below 0.4 mm a step without turning until it touches; the runs of the results
//! tables in docs/ give the same records with and without skipping, bit for bit. Measured
//! effect: 1.12–1.18× the episodes per second against computing every pair, as
//! `hybridnav bench` or criterion's `world_batch/closed_loop_k64_every_pair` measures it
//! (docs/performance.md).

use crate::math::Real;
use rapier2d_f64::prelude::{ActiveHooks, ColliderHandle, PairFilterContext, PhysicsHooks, PhysicsWorld, SolverFlags};

/// rapier's hooks for a world whose robot colliders may be flagged far: rapier asks the
/// filter only about the pairs of a flagged collider, and each of those is filtered out.
pub struct FarPairs;

impl PhysicsHooks for FarPairs {
    fn filter_contact_pair(&self, _context: &PairFilterContext) -> Option<SolverFlags> {
        None
    }
}

/// Steps `world` with the flags of [`flag_if_far`] obeyed.
#[inline]
pub fn step(world: &mut PhysicsWorld) {
    world.step_with_events(&FarPairs, &());
}

/// Flags `collider` for the next step when `clearance` (the robot's, at the pose the step
/// starts from) exceeds `reach` (beyond which rapier makes no contact point over a step), and
/// unflags it otherwise. A flag is no change rapier reacts to (no pair is removed, no tree
/// refitted), and it is written only when it changes (a mutable look-up enrols the collider
/// in rapier's modified set).
#[inline]
pub fn flag_if_far(world: &mut PhysicsWorld, collider: ColliderHandle, clearance: Real, reach: Real) {
    let hooks = if clearance > reach { ActiveHooks::FILTER_CONTACT_PAIRS } else { ActiveHooks::empty() };
    if world.colliders.get(collider).is_some_and(|c| c.active_hooks() != hooks)
        && let Some(collider) = world.colliders.get_mut(collider)
    {
        collider.set_active_hooks(hooks);
    }
}
