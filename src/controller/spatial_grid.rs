//! A uniform grid over static discs, built once per map, queried without allocation: the
//! index that keeps action selection's cost flat as the obstacle count grows.

use crate::math::{Real, Vec2};

/// Cells of side `cell` over the discs' bounding box, each listing the discs whose centre
/// falls in it (compressed rows: `starts[c]..starts[c + 1]` indexes `items`).
#[derive(Debug, Clone)]
pub struct SpatialGrid {
    origin: Vec2,
    cell: Real,
    nx: usize,
    ny: usize,
    starts: Vec<u32>,
    items: Vec<u32>,
}

/// Most cells per disc: bounds memory for sparse, spread-out maps.
const MAX_CELLS_PER_ITEM: usize = 4;

impl SpatialGrid {
    /// A grid over `centres` with cells of at least `min_cell` (grown if the box would need
    /// more than 4 cells per centre).
    pub fn new(centres: &[Vec2], min_cell: Real) -> Self {
        let (mut lo, mut hi) = (Vec2::repeat(Real::INFINITY), Vec2::repeat(Real::NEG_INFINITY));
        for c in centres {
            lo = lo.inf(c);
            hi = hi.sup(c);
        }
        if centres.is_empty() {
            (lo, hi) = (Vec2::zeros(), Vec2::zeros());
        }
        let span = hi - lo;
        let mut cell = min_cell.max(1e-9);
        let budget = (MAX_CELLS_PER_ITEM * centres.len()).max(1) as Real;
        let cells_for = |cell: Real| ((span.x / cell).floor() + 1.0) * ((span.y / cell).floor() + 1.0);
        if cells_for(cell) > budget {
            cell = cell.max((span.x * span.y / budget).sqrt());
            while cells_for(cell) > budget {
                cell *= 1.25;
            }
        }
        let nx = (span.x / cell).floor() as usize + 1;
        let ny = (span.y / cell).floor() as usize + 1;
        let mut grid = Self { origin: lo, cell, nx, ny, starts: vec![0; nx * ny + 1], items: vec![0; centres.len()] };
        let cell_of: Vec<usize> = centres.iter().map(|c| grid.cell_index(grid.coords(*c))).collect();
        for &c in &cell_of {
            grid.starts[c + 1] += 1;
        }
        for c in 0..nx * ny {
            grid.starts[c + 1] += grid.starts[c];
        }
        let mut fill = grid.starts.clone();
        for (i, &c) in cell_of.iter().enumerate() {
            grid.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid
    }

    /// The cell side \[m\].
    pub fn cell(&self) -> Real {
        self.cell
    }

    #[inline]
    fn coords(&self, p: Vec2) -> (i64, i64) {
        let q = (p - self.origin) / self.cell;
        (q.x.floor() as i64, q.y.floor() as i64)
    }

    #[inline]
    fn cell_index(&self, (ix, iy): (i64, i64)) -> usize {
        iy as usize * self.nx + ix as usize
    }

    /// Calls `visit` with every disc index whose centre lies in the 3×3 cells around `p`.
    /// Every disc within one cell side of `p` is visited (some farther ones too).
    #[inline]
    pub fn for_each_near(&self, p: Vec2, mut visit: impl FnMut(usize)) {
        let (cx, cy) = self.coords(p);
        for iy in (cy - 1).max(0)..=(cy + 1).min(self.ny as i64 - 1) {
            for ix in (cx - 1).max(0)..=(cx + 1).min(self.nx as i64 - 1) {
                let c = self.cell_index((ix, iy));
                for &item in &self.items[self.starts[c] as usize..self.starts[c + 1] as usize] {
                    visit(item as usize);
                }
            }
        }
    }
}
