//! A uniform grid over the planner's inflated discs: every disc is listed in each cell its
//! bounding box touches, so a point or a segment meets every disc it could hit by visiting
//! only the cells it lies in.

use crate::math::{Real, Vec2};

/// A disc the planner avoids: an obstacle grown by the robot's radius and clearance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    /// Centre \[m\].
    pub centre: Vec2,
    /// Radius \[m\].
    pub radius: Real,
}

/// Discs spanning more cells than this go to a list every query visits.
const MAX_CELLS_PER_DISC: usize = 64;

/// See the module doc. Queries allocate nothing.
#[derive(Debug, Clone)]
pub(crate) struct DiscGrid {
    origin: Vec2,
    cell: Real,
    nx: i64,
    ny: i64,
    starts: Vec<u32>,
    items: Vec<u32>,
    big: Vec<u32>,
}

impl DiscGrid {
    /// The grid over `discs`; the cell side is the median diameter, grown until the box holds at
    /// most 4 cells per disc.
    pub(crate) fn new(discs: &[Disc]) -> Self {
        let (mut lo, mut hi) = (Vec2::repeat(Real::INFINITY), Vec2::repeat(Real::NEG_INFINITY));
        for d in discs {
            lo = lo.inf(&(d.centre - Vec2::repeat(d.radius)));
            hi = hi.sup(&(d.centre + Vec2::repeat(d.radius)));
        }
        if discs.is_empty() {
            (lo, hi) = (Vec2::zeros(), Vec2::zeros());
        }
        let mut diameters: Vec<Real> = discs.iter().map(|d| 2.0 * d.radius).collect();
        diameters.sort_by(Real::total_cmp);
        let span = hi - lo;
        let mut cell = diameters.get(diameters.len() / 2).copied().unwrap_or(1.0).max(1e-9);
        let budget = (4 * discs.len()).max(1) as Real;
        while ((span.x / cell).floor() + 1.0) * ((span.y / cell).floor() + 1.0) > budget {
            cell *= 1.25;
        }
        let nx = (span.x / cell).floor() as i64 + 1;
        let ny = (span.y / cell).floor() as i64 + 1;
        let mut grid = Self {
            origin: lo,
            cell,
            nx,
            ny,
            starts: vec![0; (nx * ny) as usize + 1],
            items: Vec::new(),
            big: Vec::new(),
        };
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); (nx * ny) as usize];
        for (i, d) in discs.iter().enumerate() {
            let (x0, y0) = grid.coords(d.centre - Vec2::repeat(d.radius));
            let (x1, y1) = grid.coords(d.centre + Vec2::repeat(d.radius));
            if ((x1 - x0 + 1) * (y1 - y0 + 1)) as usize > MAX_CELLS_PER_DISC {
                grid.big.push(i as u32);
                continue;
            }
            for y in y0.max(0)..=y1.min(ny - 1) {
                for x in x0.max(0)..=x1.min(nx - 1) {
                    lists[(y * nx + x) as usize].push(i as u32);
                }
            }
        }
        for (c, list) in lists.iter().enumerate() {
            grid.starts[c + 1] = grid.starts[c] + list.len() as u32;
            grid.items.extend_from_slice(list);
        }
        grid
    }

    /// The cell of `p`. Truncation, not floor: the same for points in the box, and a point
    /// within one cell left of or below it maps to the edge cell, which holds no disc that
    /// could contain it (every disc lies in the box) — a harmless superset.
    #[inline]
    fn coords(&self, p: Vec2) -> (i64, i64) {
        let q = (p - self.origin) / self.cell;
        (q.x as i64, q.y as i64)
    }

    /// The part of `a`–`b` inside the grid's box (Liang–Barsky), if any.
    fn clip(&self, a: Vec2, b: Vec2) -> Option<(Vec2, Vec2)> {
        let hi = self.origin + Vec2::new(self.nx as Real, self.ny as Real) * self.cell;
        let d = b - a;
        let (mut t0, mut t1): (Real, Real) = (0.0, 1.0);
        for axis in 0..2 {
            if d[axis] == 0.0 {
                if a[axis] < self.origin[axis] || a[axis] > hi[axis] {
                    return None;
                }
                continue;
            }
            let (mut lo_t, mut hi_t) = ((self.origin[axis] - a[axis]) / d[axis], (hi[axis] - a[axis]) / d[axis]);
            if lo_t > hi_t {
                std::mem::swap(&mut lo_t, &mut hi_t);
            }
            t0 = t0.max(lo_t);
            t1 = t1.min(hi_t);
        }
        (t0 <= t1).then(|| (a + d * t0, a + d * t1))
    }

    #[inline]
    fn cell_items(&self, x: i64, y: i64) -> &[u32] {
        if x < 0 || y < 0 || x >= self.nx || y >= self.ny {
            return &[];
        }
        let c = (y * self.nx + x) as usize;
        &self.items[self.starts[c] as usize..self.starts[c + 1] as usize]
    }

    /// Calls `visit` with every disc that could contain `p` (and some that do not); stops and
    /// returns true as soon as `visit` does.
    #[inline]
    pub(crate) fn any_near_point(&self, p: Vec2, mut visit: impl FnMut(usize) -> bool) -> bool {
        let (x, y) = self.coords(p);
        self.cell_items(x, y).iter().any(|&i| visit(i as usize)) || self.big.iter().any(|&i| visit(i as usize))
    }

    /// Calls `visit` with every disc listed in the cells of the box `lo`–`hi` (a disc may come
    /// more than once).
    pub(crate) fn for_each_in_box(&self, lo: Vec2, hi: Vec2, mut visit: impl FnMut(usize)) {
        let (x0, y0) = self.coords(lo);
        let (x1, y1) = self.coords(hi);
        for y in y0.max(0)..=y1.min(self.ny - 1) {
            for x in x0.max(0)..=x1.min(self.nx - 1) {
                self.cell_items(x, y).iter().for_each(|&i| visit(i as usize));
            }
        }
        self.big.iter().for_each(|&i| visit(i as usize));
    }

    /// Calls `visit` with every disc that could meet the segment `a`–`b`, cell by cell along it
    /// (a disc may come more than once); stops and returns true as soon as `visit` does. Also
    /// returns the cells walked (a deterministic measure of the cost).
    pub(crate) fn any_near_segment(&self, a: Vec2, b: Vec2, mut visit: impl FnMut(usize) -> bool) -> (bool, u64) {
        if self.big.iter().any(|&i| visit(i as usize)) {
            return (true, 1);
        }
        let Some((a, b)) = self.clip(a, b) else { return (false, 1) };
        // Amanatides–Woo traversal of the cells the segment crosses.
        let (mut x, mut y) = self.coords(a);
        let (x_end, y_end) = self.coords(b);
        let d = b - a;
        let step_x: i64 = if d.x > 0.0 { 1 } else { -1 };
        let step_y: i64 = if d.y > 0.0 { 1 } else { -1 };
        let next_boundary = |i: i64, step: i64, o: Real| self.cell * (i + (step > 0) as i64) as Real + o;
        let mut t_max_x =
            if d.x != 0.0 { (next_boundary(x, step_x, self.origin.x) - a.x) / d.x } else { Real::INFINITY };
        let mut t_max_y =
            if d.y != 0.0 { (next_boundary(y, step_y, self.origin.y) - a.y) / d.y } else { Real::INFINITY };
        let t_dx = if d.x != 0.0 { self.cell / d.x.abs() } else { Real::INFINITY };
        let t_dy = if d.y != 0.0 { self.cell / d.y.abs() } else { Real::INFINITY };
        let budget = (x_end - x).abs() + (y_end - y).abs() + 2;
        let mut walked = 0;
        for _ in 0..=budget {
            walked += 1;
            if self.cell_items(x, y).iter().any(|&i| visit(i as usize)) {
                return (true, walked);
            }
            if (x, y) == (x_end, y_end) {
                break;
            }
            if t_max_x < t_max_y {
                t_max_x += t_dx;
                x += step_x;
            } else {
                t_max_y += t_dy;
                y += step_y;
            }
        }
        (false, walked)
    }
}
