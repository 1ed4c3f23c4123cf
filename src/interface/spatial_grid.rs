//! A uniform grid over static discs, built once per map, queried without allocation: the
//! index that keeps action selection's cost flat as the obstacle count grows, whatever the
//! spread of the discs' sizes.

use crate::math::{Real, Vec2};

/// Cells of side `cell` over the gridded items' bounding box, each listing the items whose
/// centre falls in it (compressed rows: `starts[c]..starts[c + 1]` indexes `items`), plus the
/// few items whose reach is far larger than the rest, which every query visits.
#[derive(Debug, Clone)]
pub struct SpatialGrid {
    origin: Vec2,
    cell: Real,
    nx: usize,
    ny: usize,
    starts: Vec<u32>,
    items: Vec<u32>,
    always: Vec<u32>,
}

/// Most cells per item: bounds memory for sparse, spread-out maps.
const MAX_CELLS_PER_ITEM: usize = 4;

/// Most items kept out of the grid because their reach dwarfs the others'.
const MAX_ALWAYS: usize = 64;

/// An item's reach counts as outsized beyond this many times the median reach.
const OUTSIZED: Real = 4.0;

impl SpatialGrid {
    /// A grid over items at `centres` that must be found within `reaches[i]` of a query point.
    ///
    /// # Behavior
    /// Up to 64 items whose reach exceeds 4× the median go to a list every query visits; the
    /// cell side is the largest remaining reach (at least 1e-9 m), grown until the box needs at
    /// most 4 cells per item. So one obstacle of radius 10⁵ m among small ones neither makes
    /// the cells huge nor puts every item in one cell.
    pub fn new(centres: &[Vec2], reaches: &[Real]) -> Self {
        let all: Vec<u32> = (0..centres.len() as u32).collect();
        Self::over(centres, reaches, &all)
    }

    /// [`SpatialGrid::new`] over the items `items` (increasing indices into `centres` and
    /// `reaches`) alone: the others are never visited. With every item, the same grid.
    pub fn over(centres: &[Vec2], reaches: &[Real], items: &[u32]) -> Self {
        debug_assert_eq!(centres.len(), reaches.len());
        let always = outsized(reaches, items);
        let gridded: Vec<usize> =
            items.iter().map(|&i| i as usize).filter(|i| !always.contains(&(*i as u32))).collect();
        let (mut lo, mut hi) = (Vec2::repeat(Real::INFINITY), Vec2::repeat(Real::NEG_INFINITY));
        for &i in &gridded {
            lo = lo.inf(&centres[i]);
            hi = hi.sup(&centres[i]);
        }
        if gridded.is_empty() {
            (lo, hi) = (Vec2::zeros(), Vec2::zeros());
        }
        let span = hi - lo;
        let reach = gridded.iter().map(|&i| reaches[i]).fold(0.0, Real::max);
        let mut cell = reach.max(1e-9);
        let budget = (MAX_CELLS_PER_ITEM * gridded.len()).max(1) as Real;
        let cells_for = |cell: Real| ((span.x / cell).floor() + 1.0) * ((span.y / cell).floor() + 1.0);
        if cells_for(cell) > budget {
            cell = cell.max((span.x * span.y / budget).sqrt());
            while cells_for(cell) > budget {
                cell *= 1.25;
            }
        }
        let nx = (span.x / cell).floor() as usize + 1;
        let ny = (span.y / cell).floor() as usize + 1;
        let mut grid =
            Self { origin: lo, cell, nx, ny, starts: vec![0; nx * ny + 1], items: vec![0; gridded.len()], always };
        let cell_of: Vec<usize> = gridded.iter().map(|&i| grid.cell_index(grid.coords(centres[i]))).collect();
        for &c in &cell_of {
            grid.starts[c + 1] += 1;
        }
        for c in 0..nx * ny {
            grid.starts[c + 1] += grid.starts[c];
        }
        let mut fill = grid.starts.clone();
        for (&i, &c) in gridded.iter().zip(&cell_of) {
            grid.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid
    }

    /// The cell side \[m\].
    pub fn cell(&self) -> Real {
        self.cell
    }

    /// The outsized items every query visits.
    pub fn always(&self) -> impl Iterator<Item = usize> + '_ {
        self.always.iter().map(|&i| i as usize)
    }

    /// The gridded items' box, grown by one cell on every side: no gridded item lies within one
    /// cell side of a point outside it.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        let far = self.origin + Vec2::new(self.nx as Real, self.ny as Real) * self.cell;
        (self.origin - Vec2::repeat(self.cell), far + Vec2::repeat(self.cell))
    }

    #[inline]
    fn coords(&self, p: Vec2) -> (i64, i64) {
        let q = (p - self.origin) / self.cell;
        // Saturating casts: a point 10¹² cells away is simply outside.
        (q.x.floor() as i64, q.y.floor() as i64)
    }

    #[inline]
    fn cell_index(&self, (ix, iy): (i64, i64)) -> usize {
        iy as usize * self.nx + ix as usize
    }

    /// Calls `visit` with every gridded item whose centre lies in the 3×3 cells around `p`:
    /// every gridded item within one cell side of `p` (some farther ones too). Not the outsized
    /// ones: see [`SpatialGrid::always`].
    #[inline]
    pub fn for_each_in_cells(&self, p: Vec2, visit: impl FnMut(usize)) {
        let _ = self.for_each_in_new_cells(p, None, visit);
    }

    /// [`SpatialGrid::for_each_in_cells`] skipping the cells of `seen`, the block an earlier
    /// call returned; returns this call's block (`None` when `p` is off the grid). A walk
    /// along a line thus visits each cell once instead of up to three times.
    #[inline]
    pub fn for_each_in_new_cells(
        &self,
        p: Vec2,
        seen: Option<CellBlock>,
        mut visit: impl FnMut(usize),
    ) -> Option<CellBlock> {
        let (cx, cy) = self.coords(p);
        if cx < -1 || cy < -1 || cx > self.nx as i64 || cy > self.ny as i64 {
            return None;
        }
        let block = CellBlock {
            x: ((cx - 1).max(0), (cx + 1).min(self.nx as i64 - 1)),
            y: ((cy - 1).max(0), (cy + 1).min(self.ny as i64 - 1)),
        };
        for iy in block.y.0..=block.y.1 {
            for ix in block.x.0..=block.x.1 {
                if seen.is_some_and(|s| s.contains(ix, iy)) {
                    continue;
                }
                let c = self.cell_index((ix, iy));
                for &item in &self.items[self.starts[c] as usize..self.starts[c + 1] as usize] {
                    visit(item as usize);
                }
            }
        }
        Some(block)
    }

    /// How many cells the grid has: [`SpatialGrid::for_each_cell_around`]'s cell numbers are
    /// below it.
    pub fn cell_count(&self) -> usize {
        self.nx * self.ny
    }

    /// Calls `visit` with each of the 3×3 cells around `p` that lie on the grid, by its number
    /// and its items (the items [`SpatialGrid::for_each_in_cells`] visits, cell by cell): for
    /// a caller that keeps state per cell.
    #[inline]
    pub fn for_each_cell_around(&self, p: Vec2, mut visit: impl FnMut(usize, &[u32])) {
        let (cx, cy) = self.coords(p);
        if cx < -1 || cy < -1 || cx > self.nx as i64 || cy > self.ny as i64 {
            return;
        }
        for iy in (cy - 1).max(0)..=(cy + 1).min(self.ny as i64 - 1) {
            for ix in (cx - 1).max(0)..=(cx + 1).min(self.nx as i64 - 1) {
                let c = self.cell_index((ix, iy));
                visit(c, &self.items[self.starts[c] as usize..self.starts[c + 1] as usize]);
            }
        }
    }

    /// Calls `visit` with every item within its reach of `p` (and some others): the gridded
    /// items of the 3×3 cells around `p`, then the outsized ones.
    #[inline]
    pub fn for_each_near(&self, p: Vec2, mut visit: impl FnMut(usize)) {
        self.for_each_in_cells(p, &mut visit);
        for &i in &self.always {
            visit(i as usize);
        }
    }
}

/// The indices of up to [`MAX_ALWAYS`] of `items` whose reach exceeds [`OUTSIZED`] × their
/// median, largest first (ties by index, so the choice is deterministic).
fn outsized(reaches: &[Real], items: &[u32]) -> Vec<u32> {
    if items.len() < 8 {
        return Vec::new();
    }
    let mut sorted: Vec<Real> = items.iter().map(|&i| reaches[i as usize]).collect();
    sorted.sort_by(Real::total_cmp);
    let median = sorted[sorted.len() / 2];
    let mut big: Vec<u32> = items.iter().copied().filter(|&i| reaches[i as usize] > OUTSIZED * median).collect();
    big.sort_by(|&a, &b| reaches[b as usize].total_cmp(&reaches[a as usize]).then(a.cmp(&b)));
    big.truncate(MAX_ALWAYS);
    big.sort_unstable();
    big
}

/// A rectangle of grid cells, inclusive column and row ranges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellBlock {
    x: (i64, i64),
    y: (i64, i64),
}

impl CellBlock {
    #[inline]
    fn contains(&self, ix: i64, iy: i64) -> bool {
        (self.x.0..=self.x.1).contains(&ix) && (self.y.0..=self.y.1).contains(&iy)
    }
}
