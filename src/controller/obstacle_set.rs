//! The obstacles of one map, ready for action selection: convergence radii, clusters of
//! overlapping convergence circles, a uniform grid, and the optional CBF speed limit.

use super::SpatialGrid;
use super::clusters::overlap_components;
use crate::config::Config;
use crate::extensions::{SafetyFilter, Urgency, urgent_depth};
use crate::math::{Real, Vec2, l1_norm};
use crate::paper::action_selection::{Annoyance, SelectionRule, annoyance, nearest_annoying};
use crate::scenario::{Map, Obstacle};

/// See the module doc. Queries allocate nothing; above `SCAN_LIMIT` obstacles they cost
/// what the robot's neighbourhood holds, not what the map holds.
#[derive(Debug, Clone)]
pub struct ObstacleSet {
    obstacles: Vec<Obstacle>,
    convergence_radii: Vec<Real>,
    clusters: Vec<u32>,
    detection_margin: Real,
    keep_active: bool,
    urgency: Option<Urgency>,
    grid: SpatialGrid,
    safety: Option<SafetyFilter>,
    /// Body radius plus the sensing range (∞ when unlimited).
    sensed_gap: Real,
    /// The largest |x| + |y| + Rc of an obstacle: the scale of its rounding allowances.
    extent: Real,
}

impl ObstacleSet {
    /// The set the controller uses for `map` under `config`: Rc = Rr + Ro + δ (shrunk where the
    /// target lies inside when `rc_shrink` is on), the clusters, the grid, the selection
    /// extensions' switches, and the CBF speed limit when `safety_filter` is on.
    pub fn for_map(map: &Map, config: &Config) -> Self {
        let rr = config.robot.body_radius;
        let x = &config.extensions;
        let delta = config.selection.safety_margin;
        let target = map.target.to_vec();
        let convergence_radii: Vec<Real> =
            map.obstacles.iter().map(|o| x.rc_shrink.convergence_radius(o, rr, delta, target)).collect();
        let detection_margin = x.detection_margin.value();
        // 2·(Rc + ξ): the walk along (l) samples every cell side, so an obstacle D ≤ Rc from
        // (l) lies within Rc + cell/2 ≤ cell of a sample.
        let reaches: Vec<Real> = convergence_radii.iter().map(|rc| 2.0 * (rc + detection_margin)).collect();
        let centres: Vec<Vec2> = map.obstacles.iter().map(Obstacle::centre).collect();
        let safety = x.safety_filter.enabled.then(|| {
            let f = &x.safety_filter;
            let (wheel_base, top_speed) = (config.robot.wheel_base, config.robot.wheel_speed_max);
            let lag = f.lag(config.disturbance.actuator_lag);
            SafetyFilter::new(&map.obstacles, rr, (f.floor, f.rate, lag), wheel_base, top_speed)
        });
        let extent =
            map.obstacles.iter().zip(&convergence_radii).map(|(o, rc)| l1_norm(o.centre()) + rc).fold(0.0, Real::max);
        Self {
            extent,
            grid: SpatialGrid::new(&centres, &reaches),
            clusters: overlap_components(&centres, &convergence_radii),
            obstacles: map.obstacles.clone(),
            convergence_radii,
            detection_margin,
            keep_active: x.keep_active.enabled,
            urgency: x.urgency.enabled.then(|| x.urgency.clone()),
            safety,
            sensed_gap: config.sensing.range.map_or(Real::INFINITY, |range| rr + range),
        }
    }

    /// The CBF speed limit, when enabled.
    pub fn safety_filter(&self) -> Option<&SafetyFilter> {
        self.safety.as_ref()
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
    pub fn convergence_radius(&self, index: usize) -> Real {
        self.convergence_radii[index]
    }

    /// The cluster of obstacle `index`: obstacles whose convergence circles overlap, directly or
    /// through others, share one.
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
    /// `p`, and some farther ones: the neighbourhood a local planner needs.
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

    /// Action selection (§3.2) for the robot at `robot`, facing `heading` (unit vector),
    /// bound for `target`, currently avoiding `active`.
    ///
    /// # Behavior
    /// - Paper (both extensions below off): the annoying obstacle (by `rule`) whose projection
    ///   on (l) is nearest the robot, re-chosen every step; `None` when none is annoying.
    /// - `keep_active`: the active obstacle is kept while it is annoying (with `urgency`, also
    ///   while it is urgent), unless another obstacle is urgent and `hysteresis` deeper.
    /// - `urgency`: otherwise the deepest urgent obstacle (the robot inside its circle and
    ///   moving towards it) comes before the rule's choice.
    pub fn select(
        &self,
        rule: SelectionRule,
        robot: Vec2,
        heading: Vec2,
        target: Vec2,
        active: Option<usize>,
    ) -> Option<Annoyance> {
        self.select_within(rule, robot, heading, target, active, None)
    }

    /// [`ObstacleSet::select`] when no obstacle but `candidates` (increasing indices) can be
    /// annoying or urgent ([`super::SelectionWatch`]): the same answer, testing only them.
    pub fn select_among(
        &self,
        rule: SelectionRule,
        robot: Vec2,
        heading: Vec2,
        target: Vec2,
        active: Option<usize>,
        candidates: &[u32],
    ) -> Option<Annoyance> {
        self.select_within(rule, robot, heading, target, active, Some(candidates))
    }

    fn select_within(
        &self,
        rule: SelectionRule,
        robot: Vec2,
        heading: Vec2,
        target: Vec2,
        active: Option<usize>,
        among: Option<&[u32]>,
    ) -> Option<Annoyance> {
        let urgent = self.urgency.as_ref().and_then(|_| match among {
            None => self.deepest_urgent(robot, heading),
            Some(candidates) => self.deepest_urgent_among(robot, heading, candidates.iter().map(|&i| i as usize)),
        });
        if self.keep_active
            && let Some(a) = active
        {
            let centre = self.obstacles[a].centre();
            let rc = self.convergence_radii[a];
            let active_urgent = self.urgency.is_some() && urgent_depth(robot, heading, centre, rc).is_some();
            if self.is_annoying(rule, robot, target, a) || active_urgent {
                let depth = crate::extensions::depth(robot, centre, rc).min(0.0);
                let hysteresis = self.urgency.as_ref().map_or(0.0, |u| u.hysteresis);
                return Some(match urgent {
                    Some((u, d)) if u != a && d < depth - hysteresis => self.annoyance_of(u, robot),
                    _ => self.annoyance_of(a, robot),
                });
            }
        }
        urgent.map(|(u, _)| self.annoyance_of(u, robot)).or_else(|| match among {
            None => self.select_by_rule(rule, robot, target),
            Some(candidates) => {
                self.nearest_annoying_among(rule, robot, target, candidates.iter().map(|&i| i as usize))
            }
        })
    }

    fn annoyance_of(&self, index: usize, robot: Vec2) -> Annoyance {
        Annoyance { index, along: 0.0, distance: (self.obstacles[index].centre() - robot).norm() }
    }

    /// The obstacle whose convergence circle the robot is deepest inside while moving towards
    /// its centre, with that depth (ties: the lower index); by a scan for up to
    /// `URGENCY_SCAN_LIMIT` obstacles, through the grid for more. Both give the same obstacle.
    pub fn deepest_urgent(&self, robot: Vec2, heading: Vec2) -> Option<(usize, Real)> {
        if self.obstacles.len() > URGENCY_SCAN_LIMIT {
            self.deepest_urgent_by_grid(robot, heading)
        } else {
            self.deepest_urgent_by_scan(robot, heading)
        }
    }

    /// [`ObstacleSet::deepest_urgent`] through the grid.
    pub fn deepest_urgent_by_grid(&self, robot: Vec2, heading: Vec2) -> Option<(usize, Real)> {
        let mut best: Option<(usize, Real)> = None;
        self.grid.for_each_near(robot, |i| self.consider_urgent(robot, heading, i, &mut best));
        best
    }

    /// [`ObstacleSet::deepest_urgent`] by testing every obstacle, in index order; those
    /// behind the robot or clearly outside their circle cost no square root.
    pub fn deepest_urgent_by_scan(&self, robot: Vec2, heading: Vec2) -> Option<(usize, Real)> {
        let inside_ahead = |&i: &usize| {
            let rel = self.obstacles[i].centre() - robot;
            let rc = self.convergence_radii[i];
            // A relative slack far above rounding: a skipped obstacle is outside its circle.
            rel.dot(&heading) > 0.0 && rel.norm_squared() < rc * rc * (1.0 + 1e-9)
        };
        self.deepest_urgent_among(robot, heading, (0..self.obstacles.len()).filter(inside_ahead))
    }

    /// [`ObstacleSet::deepest_urgent`] among `candidates`.
    fn deepest_urgent_among(
        &self,
        robot: Vec2,
        heading: Vec2,
        candidates: impl Iterator<Item = usize>,
    ) -> Option<(usize, Real)> {
        let mut best = None;
        candidates.for_each(|i| self.consider_urgent(robot, heading, i, &mut best));
        best
    }

    /// The rule's choice among `candidates`, sensed ones only (ties: the lower index).
    fn nearest_annoying_among(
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

    #[inline]
    fn consider_urgent(&self, robot: Vec2, heading: Vec2, i: usize, best: &mut Option<(usize, Real)>) {
        if self.senses(robot, i)
            && let Some(depth) = urgent_depth(robot, heading, self.obstacles[i].centre(), self.convergence_radii[i])
            && best.is_none_or(|(b, d)| depth < d || (depth == d && i < b))
        {
            *best = Some((i, depth));
        }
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
    pub fn select_by_scan(&self, rule: SelectionRule, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        let discs = self.obstacles.iter().zip(&self.convergence_radii).map(|(o, &rc)| (o.centre(), rc));
        nearest_annoying(rule, robot, target, discs, self.detection_margin)
    }

    /// The paper's choice (what [`ObstacleSet::select`] falls back to): by the scan for up to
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
    pub fn select_by_grid(&self, rule: SelectionRule, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        match rule {
            SelectionRule::Proposed => self.nearest_on_segment(robot, target),
            SelectionRule::Standard => self.nearest_around_robot(robot, target),
        }
    }
}

/// Up to this many obstacles, action selection tests them all: the grid walk's fixed cost
/// (about 250 ns) is more than a scan of 100 obstacles (measured: 54 against 288 ns at 20
/// obstacles, 330 against 607 ns at 100; the two meet near 200).
pub const SCAN_LIMIT: usize = 128;

/// Up to this many obstacles, the urgency test scans them all: the grid's nine cells cost
/// about 40 ns (measured at random poses: 10 / 20 / 30 / 60 obstacles, scan 10 / 21 / 42 /
/// 94 ns against the grid's 32 / 38 / 41 / 41).
pub const URGENCY_SCAN_LIMIT: usize = 24;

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
