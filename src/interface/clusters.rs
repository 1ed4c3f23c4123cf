//! Clusters of overlapping convergence circles (SPEC §3's open case), for direction
//! inheritance and for `hybridnav check`.

use super::SpatialGrid;
use crate::math::{Real, Vec2, distinct_of, first_copies};

/// Union-find over discs whose circles of radius `radii` overlap (|Ci − Cj| < Ri + Rj); each
/// component is named by its smallest index, so the labelling is deterministic.
///
/// NOTE: near-linear on piles. A query from every disc visits every disc of its 3×3 cells, so
/// n discs in one cell cost n² tests (10⁶ coincident obstacles took minutes). So exact copies
/// (same centre and radius bits) are joined to their first copy, which alone is gridded and
/// queried (a copy overlaps what its first copy overlaps); and a cell known to lie in one
/// component is passed over by a query from that component, or scanned only up to its first
/// overlap with another. Neither skips a pair whose union would change the partition, and the
/// partition does not depend on the order of unions (a root is its component's smallest index):
/// the labels are the pairwise test's. Still quadratic: many distinct discs in one cell that
/// do not all overlap (say two jittered piles a cell side apart in one cell).
pub fn overlap_components(centres: &[Vec2], radii: &[Real]) -> Vec<u32> {
    let overlap = |i: usize, j: usize| (centres[i] - centres[j]).norm() < radii[i] + radii[j];
    let first = first_copies(centres.iter().zip(radii).map(|(c, &r)| [c.x, c.y, r]));
    let firsts = distinct_of(&first);
    let reaches: Vec<Real> = radii.iter().map(|r| 2.0 * r).collect();
    let grid = SpatialGrid::over(centres, &reaches, &firsts);
    let mut forest = Forest::new(centres.len());
    for (i, &f) in first.iter().enumerate() {
        if f as usize != i && overlap(i, f as usize) {
            forest.union(i as u32, f);
        }
    }
    // A disc whose component holds every member of the cell, once one is known.
    let mut joined: Vec<Option<u32>> = vec![None; grid.cell_count()];
    for &i in &firsts {
        grid.for_each_cell_around(centres[i as usize], |cell, members| {
            join_cell(&mut forest, &mut joined[cell], i, members, |j| overlap(i as usize, j as usize));
        });
        // Both orders: an outsized disc is visited from every query, not queried around.
        for j in grid.always() {
            if j != i as usize && overlap(i as usize, j) {
                forest.union(i, j as u32);
            }
        }
    }
    (0..centres.len() as u32).map(|i| forest.root(i)).collect()
}

/// Unions disc `i` with the `members` of one cell that it overlaps (`overlaps(j)`), skipping
/// what cannot change the partition. `joined` is the cell's disc whose component holds every
/// member, when one is known: then the cell is passed over when that is `i`'s component, and
/// scanned up to its first overlap otherwise. A scan that leaves every member in `i`'s
/// component records `i`.
fn join_cell(forest: &mut Forest, joined: &mut Option<u32>, i: u32, members: &[u32], overlaps: impl Fn(u32) -> bool) {
    if let Some(m) = *joined {
        if forest.root(m) != forest.root(i)
            && let Some(&j) = members.iter().find(|&&j| j != i && overlaps(j))
        {
            forest.union(i, j);
        }
        return;
    }
    let mut all = true;
    for &j in members {
        if j != i && overlaps(j) {
            forest.union(i, j);
        } else if all && j != i {
            all = forest.root(j) == forest.root(i);
        }
    }
    if all {
        *joined = Some(i);
    }
}

/// Union-find whose root is always its set's smallest index.
struct Forest {
    parent: Vec<u32>,
}

impl Forest {
    fn new(n: usize) -> Self {
        Self { parent: (0..n as u32).collect() }
    }

    /// The root of `i`'s set, halving the path on the way.
    fn root(&mut self, mut i: u32) -> u32 {
        let parent = &mut self.parent;
        while parent[i as usize] != i {
            parent[i as usize] = parent[parent[i as usize] as usize];
            i = parent[i as usize];
        }
        i
    }

    /// Joins the sets of `a` and `b` under the smaller root.
    fn union(&mut self, a: u32, b: u32) {
        let (a, b) = (self.root(a), self.root(b));
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        self.parent[hi as usize] = lo;
    }
}
