//! Clusters of overlapping convergence circles (SPEC §3's open case), for direction
//! inheritance and for `hybridnav check`.

use super::SpatialGrid;
use crate::math::{Real, Vec2};

/// Union-find over discs whose circles of radius `radii` overlap (|Ci − Cj| < Ri + Rj); each
/// component is named by its smallest index, so the labelling is deterministic.
pub fn overlap_components(centres: &[Vec2], radii: &[Real]) -> Vec<u32> {
    let reaches: Vec<Real> = radii.iter().map(|r| 2.0 * r).collect();
    let grid = SpatialGrid::new(centres, &reaches);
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
            // Both orders: an outsized disc is visited from every query, not queried around.
            if j != i && (centres[i] - centres[j]).norm() < radii[i] + radii[j] {
                let (a, b) = (root(&mut parent, i as u32), root(&mut parent, j as u32));
                let (lo, hi) = if a < b { (a, b) } else { (b, a) };
                parent[hi as usize] = lo;
            }
        });
    }
    (0..centres.len() as u32).map(|i| root(&mut parent, i)).collect()
}
