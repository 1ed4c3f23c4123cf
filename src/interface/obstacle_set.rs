//! The obstacles of one map as the controllers see them: an index holding the convergence
//! radii Rc, the clusters of overlapping convergence circles and a uniform grid, with the
//! paper's action-selection query (§3.2) over it. It holds no controller's switches: what a
//! controller adds on top (urgency, keeping the active obstacle, the CBF filter) lives with
//! that controller.
//!
//! The grid leaves out exact copies of an earlier obstacle (the same centre, radius and Rc,
//! bit for bit): a copy gives every test the same numbers as its first copy, so it never wins
//! a nearest-or-deepest choice whose ties go to the lower index, nor moves a minimum.

use super::SpatialGrid;
use super::clusters::overlap_components;
use crate::math::{Real, Vec2, distinct_of, first_copies, l1_norm};
use crate::paper::action_selection::{Annoyance, SelectionRule, annoyance, nearest_annoying};
use crate::scenario::{Map, Obstacle};
use std::sync::atomic::{AtomicU64, Ordering};

/// What an obstacle index is built from: the robot's body, the safety margin δ, the
/// `standard` rule's ξ and the sensing range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndexParams {
    /// Robot body radius Rr \[m\].
    pub body_radius: Real,
    /// Safety margin δ of Rc = Rr + Ro + δ, eq. (7) \[m\].
    pub safety_margin: Real,
    /// ξ, the `standard` rule's detection margin \[m\] (0 when off).
    pub detection_margin: Real,
    /// Largest gap between the body and an obstacle that the robot senses \[m\]; `None`
    /// senses every obstacle.
    pub sensing_range: Option<Real>,
}

/// How an index is set up: its [`IndexParams`] and the convergence radius of each obstacle.
/// The configuration implements it (where Rc may shrink round a target inside it, an
/// extension); [`IndexParams`] itself gives the paper's Rc = Rr + Ro + δ.
pub trait IndexSetup {
    /// The index's parameters.
    fn index_params(&self) -> IndexParams;

    /// Rc of `disc` for a run bound for `target` (`None`: no target known).
    fn convergence_radius(&self, disc: &Obstacle, target: Option<Vec2>) -> Real {
        let p = self.index_params();
        let _ = target;
        disc.convergence_radius(p.body_radius, p.safety_margin)
    }
}

impl IndexSetup for IndexParams {
    fn index_params(&self) -> IndexParams {
        *self
    }
}

/// Source of [`ObstacleSet::id`]: every set built gets a new one.
static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// See the module doc. Queries allocate nothing; above `SCAN_LIMIT` obstacles they cost
/// what the robot's neighbourhood holds, not what the map holds.
///
/// # Example
/// ```
/// use hybridnav::prelude::*;
/// let obstacles = [Obstacle { x: 0.3, y: 0.0, radius: 0.02 }];
/// let set = ObstacleSet::new(&obstacles, &Config::default());
/// // Rc = Rr + Ro + δ = 0.035 + 0.02 + 0.01 (SPEC §3).
/// assert!((set.convergence_radius(0) - 0.065).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct ObstacleSet {
    id: u64,
    obstacles: Vec<Obstacle>,
    convergence_radii: Vec<Real>,
    clusters: Vec<u32>,
    detection_margin: Real,
    grid: SpatialGrid,
    /// Body radius plus the sensing range (∞ when unlimited).
    sensed_gap: Real,
    /// The largest |x| + |y| + Rc of an obstacle: the scale of its rounding allowances.
    extent: Real,
}

impl ObstacleSet {
    /// The index of `obstacles` with no target known: Rc = Rr + Ro + δ under [`IndexParams`];
    /// a configuration whose Rc depends on the target (`rc_shrink`) needs
    /// [`ObstacleSet::for_target`] for it.
    pub fn new(obstacles: &[Obstacle], setup: &impl IndexSetup) -> Self {
        Self::build(obstacles, setup, None)
    }

    /// The index of `obstacles` for a run bound for `target`.
    pub fn for_target(obstacles: &[Obstacle], target: Vec2, setup: &impl IndexSetup) -> Self {
        Self::build(obstacles, setup, Some(target))
    }

    /// The index of `map`'s obstacles, bound for its target.
    pub fn for_map(map: &Map, setup: &impl IndexSetup) -> Self {
        Self::for_target(&map.obstacles, map.target.to_vec(), setup)
    }

    fn build(obstacles: &[Obstacle], setup: &impl IndexSetup, target: Option<Vec2>) -> Self {
        let params = setup.index_params();
        let convergence_radii: Vec<Real> = obstacles.iter().map(|o| setup.convergence_radius(o, target)).collect();
        let detection_margin = params.detection_margin;
        // 2·(Rc + ξ): the walk along (l) samples every cell side, so an obstacle D ≤ Rc from
        // (l) lies within Rc + cell/2 ≤ cell of a sample.
        let reaches: Vec<Real> = convergence_radii.iter().map(|rc| 2.0 * (rc + detection_margin)).collect();
        let centres: Vec<Vec2> = obstacles.iter().map(Obstacle::centre).collect();
        let extent =
            obstacles.iter().zip(&convergence_radii).map(|(o, rc)| l1_norm(o.centre()) + rc).fold(0.0, Real::max);
        // NOTE: the grid lists first copies only: a pile of n exact copies would otherwise
        // cost every query n tests, and a copy never changes an answer (module doc).
        let first = first_copies(obstacles.iter().zip(&convergence_radii).map(|(o, &rc)| [o.x, o.y, o.radius, rc]));
        Self {
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            extent,
            grid: SpatialGrid::over(&centres, &reaches, &distinct_of(&first)),
            clusters: overlap_components(&centres, &convergence_radii),
            obstacles: obstacles.to_vec(),
            convergence_radii,
            detection_margin,
            sensed_gap: params.sensing_range.map_or(Real::INFINITY, |range| params.body_radius + range),
        }
    }

    /// A number no other set built in this process has (a clone keeps it): what a controller
    /// that prepares per-map state compares to know the set changed.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// The largest |x| + |y| + Rc of an obstacle (for rounding allowances).
    pub fn extent(&self) -> Real {
        self.extent
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Rc of obstacle `index` (after the target-inside shrink, when on).
    ///
    /// # Panics
    /// When `index` is not below [`ObstacleSet::len`].
    pub fn convergence_radius(&self, index: usize) -> Real {
        self.convergence_radii[index]
    }

    /// The cluster of obstacle `index`: obstacles whose convergence circles overlap, directly or
    /// through others, share one.
    ///
    /// # Panics
    /// When `index` is not below [`ObstacleSet::len`].
    pub fn cluster(&self, index: usize) -> u32 {
        self.clusters[index]
    }

    /// Whether the robot at `robot` senses obstacle `index` (always, without a range).
    #[inline]
    pub fn senses(&self, robot: Vec2, index: usize) -> bool {
        let o = &self.obstacles[index];
        self.sensed_gap.is_infinite() || (o.centre() - robot).norm() - o.radius <= self.sensed_gap
    }

    /// ξ, the `standard` rule's detection margin.
    pub fn detection_margin(&self) -> Real {
        self.detection_margin
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.obstacles.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }

    /// Calls `visit` with every obstacle within about one grid cell (at least 2·(Rc + ξ)) of
    /// `p`, and some farther ones: the neighbourhood a local planner needs. Exact copies of an
    /// earlier obstacle are left out (module doc): a caller must not count obstacles, and
    /// must break ties towards the lower index.
    #[inline]
    pub fn for_each_near(&self, p: Vec2, visit: impl FnMut(usize)) {
        self.grid.for_each_near(p, visit);
    }

    /// Whether obstacle `index` is annoying for the robot at `robot` heading for `target`.
    #[inline]
    pub fn is_annoying(&self, rule: SelectionRule, robot: Vec2, target: Vec2, index: usize) -> bool {
        let centre = self.obstacles[index].centre();
        annoyance(rule, robot, target, centre, self.convergence_radii[index], self.detection_margin).is_some()
    }

    /// The rule's choice among `candidates`, sensed ones only (ties: the lower index).
    pub fn nearest_annoying_among(
        &self,
        rule: SelectionRule,
        robot: Vec2,
        target: Vec2,
        candidates: impl Iterator<Item = usize>,
    ) -> Option<Annoyance> {
        let mut best = None;
        candidates.for_each(|i| self.consider(rule, robot, target, i, &mut best));
        best
    }

    fn consider(&self, rule: SelectionRule, robot: Vec2, target: Vec2, i: usize, best: &mut Option<Annoyance>) {
        if !self.senses(robot, i) {
            return;
        }
        let centre = self.obstacles[i].centre();
        if let Some((along, distance)) =
            annoyance(rule, robot, target, centre, self.convergence_radii[i], self.detection_margin)
            && best.is_none_or(|b| along < b.along || (along == b.along && i < b.index))
        {
            *best = Some(Annoyance { index: i, along, distance });
        }
    }

    /// `Proposed`: the outsized obstacles once, then walk the part of (l) inside the grid's
    /// box from the robot in steps of one cell, testing the obstacles around each sample, and
    /// stop three cells past the best projection found. The walk is bounded by the box's
    /// diagonal in cells, however far the target.
    fn nearest_on_segment(&self, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        let mut best: Option<Annoyance> = None;
        for i in self.grid.always() {
            self.consider(SelectionRule::Proposed, robot, target, i, &mut best);
        }
        let seg = target - robot;
        let length = seg.norm();
        let Some((enter, leave)) = clip_to_box(robot, seg, self.grid.bounds()) else { return best };
        let h = self.grid.cell();
        let (first, last) = (enter * length, leave * length);
        let samples = ((last - first) / h).ceil() as usize + 1;
        let mut seen = None;
        for k in 0..=samples {
            let s = (first + k as Real * h).min(last);
            if best.is_some_and(|b| s > b.along * length + 3.0 * h) {
                break;
            }
            let p = if length > 0.0 { robot + seg * (s / length) } else { robot };
            // Consecutive samples' blocks overlap: each cell once (a second visit of an
            // obstacle would change nothing).
            seen = self.grid.for_each_in_new_cells(p, seen, |i| {
                self.consider(SelectionRule::Proposed, robot, target, i, &mut best)
            });
        }
        best
    }

    /// `Standard`: only obstacles within Rc + ξ of the robot can be annoying.
    fn nearest_around_robot(&self, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        let mut best = None;
        self.grid.for_each_near(robot, |i| self.consider(SelectionRule::Standard, robot, target, i, &mut best));
        best
    }

    /// The paper's choice by its literal scan over every obstacle
    /// ([`nearest_annoying`]): the reference for the grid walk.
    pub(crate) fn select_by_scan(&self, rule: SelectionRule, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        let discs = self.obstacles.iter().zip(&self.convergence_radii).map(|(o, &rc)| (o.centre(), rc));
        nearest_annoying(rule, robot, target, discs, self.detection_margin)
    }

    /// The paper's choice (what a controller's selection falls back to): by the scan for up to
    /// `SCAN_LIMIT` (128) obstacles, through the grid for more. Both give the same obstacle.
    /// With a sensing range, among the sensed obstacles only (the grid's order of visits
    /// breaks no tie: equal projections go to the lower index).
    pub fn select_by_rule(&self, rule: SelectionRule, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        if self.obstacles.len() > SCAN_LIMIT {
            self.select_by_grid(rule, robot, target)
        } else if self.sensed_gap.is_finite() {
            self.nearest_annoying_among(rule, robot, target, 0..self.obstacles.len())
        } else {
            self.select_by_scan(rule, robot, target)
        }
    }

    /// The paper's choice through the grid.
    pub(crate) fn select_by_grid(&self, rule: SelectionRule, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        match rule {
            SelectionRule::Proposed => self.nearest_on_segment(robot, target),
            SelectionRule::Standard => self.nearest_around_robot(robot, target),
        }
    }
}

/// Up to this many obstacles, action selection tests them all: the grid walk's fixed cost
/// (about 250 ns) is more than a scan of 100 obstacles. The `selection` group of
/// `cargo bench --bench controller` times both sides of the limit (docs/performance.md).
pub const SCAN_LIMIT: usize = 128;

/// The parameter range [t0, t1] ⊂ [0, 1] of the segment `start + t·seg` inside the box
/// (lo, hi), or `None` when it misses the box (Liang–Barsky).
fn clip_to_box(start: Vec2, seg: Vec2, (lo, hi): (Vec2, Vec2)) -> Option<(Real, Real)> {
    let (mut t0, mut t1) = (0.0, 1.0);
    for (p, d, min, max) in [(start.x, seg.x, lo.x, hi.x), (start.y, seg.y, lo.y, hi.y)] {
        if d == 0.0 {
            if p < min || p > max {
                return None;
            }
            continue;
        }
        let (a, b) = ((min - p) / d, (max - p) / d);
        let (near, far) = if a < b { (a, b) } else { (b, a) };
        t0 = Real::max(t0, near);
        t1 = Real::min(t1, far);
        if t0 > t1 {
            return None;
        }
    }
    Some((t0, t1))
}
