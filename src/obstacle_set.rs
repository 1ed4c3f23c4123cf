//! The obstacles of one map, ready for action selection: convergence radii, clusters of
//! overlapping convergence circles, a uniform grid, and the optional CBF speed limit.

use crate::action_selection::{Annoyance, SelectionRule, annoyance};
use crate::clusters::{convergence_radius_for, overlap_components};
use crate::config::{Config, SelectionConfig};
use crate::map::Map;
use crate::math::{Real, Vec2};
use crate::obstacle::Obstacle;
use crate::safety_filter::SafetyFilter;
use crate::spatial_grid::SpatialGrid;

/// How much deeper another urgent obstacle must be before the active one is dropped \[m\].
const URGENT_HYSTERESIS: Real = 0.002;

/// See the module doc. Queries allocate nothing and cost what the robot's neighbourhood
/// holds, not what the map holds.
#[derive(Debug, Clone)]
pub struct ObstacleSet {
    obstacles: Vec<Obstacle>,
    convergence_radii: Vec<Real>,
    clusters: Vec<u32>,
    detection_margin: Real,
    grid: SpatialGrid,
    safety: Option<SafetyFilter>,
}

impl ObstacleSet {
    /// The obstacles with Rc = Rr + Ro + δ (shrunk where `target` lies inside, see
    /// [`convergence_radius_for`]), their clusters and the grid.
    pub fn new(obstacles: &[Obstacle], body_radius: Real, selection: &SelectionConfig, target: Vec2) -> Self {
        let convergence_radii: Vec<Real> =
            obstacles.iter().map(|o| convergence_radius_for(o, body_radius, selection.safety_margin, target)).collect();
        let reach = convergence_radii.iter().fold(0.0, |m: Real, &r| m.max(r)) + selection.detection_margin.max(0.0);
        let centres: Vec<Vec2> = obstacles.iter().map(Obstacle::centre).collect();
        let grid = SpatialGrid::new(&centres, 2.0 * reach);
        let clusters = overlap_components(&centres, &convergence_radii);
        Self {
            obstacles: obstacles.to_vec(),
            convergence_radii,
            clusters,
            detection_margin: selection.detection_margin,
            grid,
            safety: None,
        }
    }

    /// The set the controller uses for `map` under `config`: [`ObstacleSet::new`] plus the
    /// CBF speed limit over the map's obstacles when `selection.safety_floor` is set.
    pub fn for_map(map: &Map, config: &Config) -> Self {
        let (rr, s) = (config.robot.body_radius, &config.selection);
        let mut set = Self::new(&map.obstacles, rr, s, map.target.to_vec());
        set.safety = s.safety_floor.map(|floor| {
            let (wheel_base, top_speed) = (config.robot.wheel_base, config.robot.wheel_speed_max);
            SafetyFilter::new(&map.obstacles, rr, floor, s.safety_rate, wheel_base, top_speed)
        });
        set
    }

    /// The CBF speed limit, when enabled.
    pub fn safety_filter(&self) -> Option<&SafetyFilter> {
        self.safety.as_ref()
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Rc of obstacle `index` (after the target-inside shrink).
    pub fn convergence_radius(&self, index: usize) -> Real {
        self.convergence_radii[index]
    }

    /// The cluster of obstacle `index`: obstacles whose convergence circles overlap, directly or
    /// through others, share one.
    pub fn cluster(&self, index: usize) -> u32 {
        self.clusters[index]
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.obstacles.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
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
    /// 1. The active obstacle is kept while it is annoying by `rule`, or while the robot is inside
    ///    its convergence circle and moving towards it, unless another obstacle is urgent (the
    ///    robot inside its circle and moving towards it) and 2 mm deeper.
    /// 2. Otherwise the deepest urgent obstacle, else the annoying obstacle (by `rule`) whose
    ///    projection on (l) is nearest the robot (the paper's default), else `None`: the
    ///    attraction controller drives.
    // NOTE: urgency and keeping the active obstacle are ours. The paper's rules look along (l),
    // but the robot does not always move along (l) (it may start facing away, or orbit into
    // a neighbour's circle); and re-choosing every step lets two annoying obstacles take
    // turns, each restart resetting the virtual target.
    pub fn select(
        &self,
        rule: SelectionRule,
        robot: Vec2,
        heading: Vec2,
        target: Vec2,
        active: Option<usize>,
    ) -> Option<Annoyance> {
        let urgent = self.deepest_urgent(robot, heading);
        if let Some(a) = active {
            let depth = self.depth(robot, a);
            let keep = self.is_annoying(rule, robot, target, a) || (depth < 0.0 && self.closing(robot, heading, a));
            if keep {
                return Some(match urgent {
                    Some((u, d)) if u != a && d < depth.min(0.0) - URGENT_HYSTERESIS => self.annoyance_of(u, robot),
                    _ => self.annoyance_of(a, robot),
                });
            }
        }
        urgent.map(|(u, _)| self.annoyance_of(u, robot)).or_else(|| match rule {
            SelectionRule::Proposed => self.nearest_on_segment(robot, target),
            SelectionRule::Standard => self.nearest_around_robot(robot, target),
        })
    }

    fn annoyance_of(&self, index: usize, robot: Vec2) -> Annoyance {
        Annoyance { index, along: 0.0, distance: (self.obstacles[index].centre() - robot).norm() }
    }

    /// |p − Ci| − Rci: negative inside the convergence circle.
    fn depth(&self, robot: Vec2, i: usize) -> Real {
        (self.obstacles[i].centre() - robot).norm() - self.convergence_radii[i]
    }

    fn closing(&self, robot: Vec2, heading: Vec2, i: usize) -> bool {
        (self.obstacles[i].centre() - robot).dot(&heading) > 0.0
    }

    /// The obstacle whose convergence circle the robot is deepest inside while moving towards its
    /// centre, with that depth.
    fn deepest_urgent(&self, robot: Vec2, heading: Vec2) -> Option<(usize, Real)> {
        let mut best: Option<(usize, Real)> = None;
        self.grid.for_each_near(robot, |i| {
            let depth = self.depth(robot, i);
            if depth < 0.0 && self.closing(robot, heading, i) && best.is_none_or(|(_, d)| depth < d) {
                best = Some((i, depth));
            }
        });
        best
    }

    fn consider(&self, rule: SelectionRule, robot: Vec2, target: Vec2, i: usize, best: &mut Option<Annoyance>) {
        let centre = self.obstacles[i].centre();
        if let Some((along, distance)) =
            annoyance(rule, robot, target, centre, self.convergence_radii[i], self.detection_margin)
            && best.is_none_or(|b| along < b.along || (along == b.along && i < b.index))
        {
            *best = Some(Annoyance { index: i, along, distance });
        }
    }

    /// `Proposed`: walk (l) from the robot in steps of one grid cell, testing the obstacles around
    /// each sample, and stop three cells past the best projection found.
    fn nearest_on_segment(&self, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        let seg = target - robot;
        let length = seg.norm();
        let h = self.grid.cell();
        let samples = (length / h).ceil() as usize + 1;
        let mut best: Option<Annoyance> = None;
        for k in 0..=samples {
            let s = (k as Real * h).min(length);
            if best.is_some_and(|b| s > b.along * length + 3.0 * h) {
                break;
            }
            let p = if length > 0.0 { robot + seg * (s / length) } else { robot };
            self.grid.for_each_near(p, |i| self.consider(SelectionRule::Proposed, robot, target, i, &mut best));
        }
        best
    }

    /// `Standard`: only obstacles within Rc + ξ of the robot can be annoying.
    fn nearest_around_robot(&self, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        let mut best = None;
        self.grid.for_each_near(robot, |i| self.consider(SelectionRule::Standard, robot, target, i, &mut best));
        best
    }

    /// The rule-based choice by testing every obstacle: the reference for the grid walk.
    pub fn select_by_scan(&self, rule: SelectionRule, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        let mut best = None;
        for i in 0..self.obstacles.len() {
            self.consider(rule, robot, target, i, &mut best);
        }
        best
    }

    /// The rule-based choice through the grid (what [`ObstacleSet::select`] falls back to).
    pub fn select_by_rule(&self, rule: SelectionRule, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        match rule {
            SelectionRule::Proposed => self.nearest_on_segment(robot, target),
            SelectionRule::Standard => self.nearest_around_robot(robot, target),
        }
    }
}
