//! A uniform grid over the planner's inflated discs: every disc is listed in each cell its
//! bounding box touches, so a point or a segment meets every disc it could hit by visiting
//! only the cells it lies in. A cell lists its discs largest first (ties: the lower index).
//!
//! NOTE: each cell also keeps a circle holding all its discs, and the point and segment tests
//! pass over a cell whose circle they miss: a pile of distinct discs fills one cell, and every
//! segment the guide tested near it (twice a step) visited the whole pile. The same answers
//! and the same cells walked.

use crate::math::{Real, Vec2, distance_to_segment};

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
    /// Per cell, a circle (centre, radius) holding every disc the cell lists (radius −∞ for
    /// none).
    covers: Vec<(Vec2, Real)>,
}

impl DiscGrid {
    /// The grid over the discs `members` (increasing indices into `discs`); the others are
    /// never visited. The cell side is the median diameter, grown until the box holds at most
    /// 4 cells per disc.
    pub(crate) fn over(discs: &[Disc], members: &[u32]) -> Self {
        let each = || members.iter().map(|&i| (i, discs[i as usize]));
        let (mut lo, mut hi) = (Vec2::repeat(Real::INFINITY), Vec2::repeat(Real::NEG_INFINITY));
        for (_, d) in each() {
            lo = lo.inf(&(d.centre - Vec2::repeat(d.radius)));
            hi = hi.sup(&(d.centre + Vec2::repeat(d.radius)));
        }
        if members.is_empty() {
            (lo, hi) = (Vec2::zeros(), Vec2::zeros());
        }
        let mut diameters: Vec<Real> = each().map(|(_, d)| 2.0 * d.radius).collect();
        diameters.sort_by(Real::total_cmp);
        let span = hi - lo;
        let mut cell = diameters.get(diameters.len() / 2).copied().unwrap_or(1.0).max(1e-9);
        let budget = (4 * members.len()).max(1) as Real;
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
            covers: Vec::with_capacity((nx * ny) as usize),
        };
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); (nx * ny) as usize];
        for (i, d) in each() {
            let (x0, y0) = grid.coords(d.centre - Vec2::repeat(d.radius));
            let (x1, y1) = grid.coords(d.centre + Vec2::repeat(d.radius));
            if ((x1 - x0 + 1) * (y1 - y0 + 1)) as usize > MAX_CELLS_PER_DISC {
                grid.big.push(i);
                continue;
            }
            for y in y0.max(0)..=y1.min(ny - 1) {
                for x in x0.max(0)..=x1.min(nx - 1) {
                    lists[(y * nx + x) as usize].push(i);
                }
            }
        }
        for (c, list) in lists.iter_mut().enumerate() {
            // Stable: equal radii stay in index order.
            list.sort_by(|&a, &b| discs[b as usize].radius.total_cmp(&discs[a as usize].radius));
            grid.starts[c + 1] = grid.starts[c] + list.len() as u32;
            grid.items.extend_from_slice(list);
            grid.covers.push(cover(discs, list));
        }
        grid
    }

    /// Whether a disc listed in cell (`x`, `y`) may reach a query (a point or a segment) whose
    /// distance from a point `distance` gives: false when the query lies at least the radius of
    /// the cell's circle from its centre, or the cell is off the grid. The discs' own tests keep
    /// EPS = 10⁻⁹ m, far more than the rounding here.
    #[inline]
    fn cover_reaches(&self, x: i64, y: i64, distance: impl FnOnce(Vec2) -> Real) -> bool {
        if x < 0 || y < 0 || x >= self.nx || y >= self.ny {
            return false;
        }
        let (centre, radius) = self.covers[(y * self.nx + x) as usize];
        distance(centre) < radius + 1e-12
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
        let in_cell = self.cover_reaches(x, y, |c| (p - c).norm());
        (in_cell && self.cell_items(x, y).iter().any(|&i| visit(i as usize)))
            || self.big.iter().any(|&i| visit(i as usize))
    }

    /// Whether `visit` holds for some disc listed at `p` (in its cell, or among the discs
    /// spanning many cells) whose radius exceeds `radius`; `discs` are the grid's. Only the
    /// cell's larger discs are visited, largest first, up to the first that holds.
    pub(crate) fn any_larger_at(
        &self,
        discs: &[Disc],
        p: Vec2,
        radius: Real,
        mut visit: impl FnMut(usize) -> bool,
    ) -> bool {
        let (x, y) = self.coords(p);
        let larger = |i: &&u32| discs[**i as usize].radius > radius;
        self.cell_items(x, y).iter().take_while(larger).any(|&i| visit(i as usize))
            || self.big.iter().filter(larger).any(|&i| visit(i as usize))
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
        let near = |c: Vec2| distance_to_segment(c, a, b);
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
            if self.cover_reaches(x, y, near) && self.cell_items(x, y).iter().any(|&i| visit(i as usize)) {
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

/// A circle holding every disc of `list` (indices into `discs`): centred in the box of their
/// centres, out to the farthest rim; radius −∞ for an empty list.
fn cover(discs: &[Disc], list: &[u32]) -> (Vec2, Real) {
    if list.is_empty() {
        return (Vec2::zeros(), Real::NEG_INFINITY);
    }
    let (mut lo, mut hi) = (Vec2::repeat(Real::INFINITY), Vec2::repeat(Real::NEG_INFINITY));
    for &i in list {
        lo = lo.inf(&discs[i as usize].centre);
        hi = hi.sup(&discs[i as usize].centre);
    }
    let centre = 0.5 * (lo + hi);
    let rim = |&i: &u32| (discs[i as usize].centre - centre).norm() + discs[i as usize].radius;
    (centre, list.iter().map(rim).fold(Real::NEG_INFINITY, Real::max))
}
