//! What the controller avoids (SPEC §3's open cases): convergence radii with the
//! target-inside shrink, and clusters of overlapping convergence circles.

use crate::math::{Real, Vec2};
use crate::obstacle::Obstacle;
use crate::spatial_grid::SpatialGrid;

/// Union-find over discs whose circles of radius `radii` overlap (|Ci − Cj| < Ri + Rj); each
/// component is named by its smallest index, so the labelling is deterministic.
pub fn overlap_components(centres: &[Vec2], radii: &[Real]) -> Vec<u32> {
    let reach = radii.iter().fold(0.0, |m: Real, &r| m.max(r));
    let grid = SpatialGrid::new(centres, 2.0 * reach);
    let mut parent: Vec<u32> = (0..centres.len() as u32).collect();
    fn root(parent: &mut [u32], mut i: u32) -> u32 {
        while parent[i as usize] != i {
            parent[i as usize] = parent[parent[i as usize] as usize];
            i = parent[i as usize];
        }
        i
    }
    for i in 0..centres.len() {
        grid.for_each_near(centres[i], |j| {
            if j > i && (centres[i] - centres[j]).norm() < radii[i] + radii[j] {
                let (a, b) = (root(&mut parent, i as u32), root(&mut parent, j as u32));
                let (lo, hi) = if a < b { (a, b) } else { (b, a) };
                parent[hi as usize] = lo;
            }
        });
    }
    (0..centres.len() as u32).map(|i| root(&mut parent, i)).collect()
}

/// Rc for `disc`, shrunk when `target` lies inside it.
// NOTE: a target inside a convergence circle can never be reached by orbiting it (SPEC §3):
// Rc is shrunk to halfway between the body contact Rr + Ro and the target's distance, which
// keeps clearance while the orbit passes outside the target.
pub fn convergence_radius_for(disc: &Obstacle, body_radius: Real, safety_margin: Real, target: Vec2) -> Real {
    let rc = disc.convergence_radius(body_radius, safety_margin);
    let contact = body_radius + disc.radius;
    let to_target = (target - disc.centre()).norm();
    if to_target < rc { (0.5 * (to_target + contact)).max(contact + 5e-5) } else { rc }
}
