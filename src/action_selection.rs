//! Action selection (§3.2): which obstacle, if any, is "annoying".

use crate::math::{Real, Vec2};
use crate::obstacle::Obstacle;
use crate::spatial_grid::SpatialGrid;
use serde::{Deserialize, Serialize};

/// The annoyance rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SelectionRule {
    /// The paper's rule: annoying when D ≤ Rc, D the distance from Cᵢ to the robot–target
    /// segment (l).
    #[default]
    Proposed,
    /// The literature's baseline: annoying when Dro ≤ Rc.
    Standard,
}

impl SelectionRule {
    /// `"proposed"` or `"standard"`.
    pub fn label(self) -> &'static str {
        match self {
            SelectionRule::Proposed => "proposed",
            SelectionRule::Standard => "standard",
        }
    }
}

/// An annoying obstacle and where it lies along (l).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Annoyance {
    /// Index of the obstacle.
    pub index: usize,
    /// Projection parameter t* of Cᵢ on (l): 0 at the robot, 1 at the target.
    pub along: Real,
    /// D (proposed) or Dro (standard) [m].
    pub distance: Real,
}

/// Tests obstacle `centre` with convergence radius `rc` against the rule; `Some((t*, D))` when
/// it is annoying.
///
/// The paper's tests: `Proposed` D ≤ Rc, `Standard` Dro ≤ Rc (+ ξ, `detection_margin`).
// NOTE: both rules also require t* > 0, i.e. the obstacle's projection on (l) lies ahead of
// the robot. An obstacle behind the robot cannot be hit by driving to the target, and without
// this test a robot on the circle (where D = Dro = Rc) is never released from the orbit.
#[inline]
pub fn annoyance(
    rule: SelectionRule,
    robot: Vec2,
    target: Vec2,
    centre: Vec2,
    rc: Real,
    detection_margin: Real,
) -> Option<(Real, Real)> {
    let seg = target - robot;
    let len2 = seg.norm_squared();
    let rel = centre - robot;
    let along = if len2 > 0.0 {
        rel.dot(&seg) / len2
    } else {
        0.0
    };
    if along <= 0.0 {
        return None;
    }
    let (distance, reach) = match rule {
        SelectionRule::Proposed => ((rel - seg * along.min(1.0)).norm(), rc),
        SelectionRule::Standard => (rel.norm(), rc + detection_margin),
    };
    (distance <= reach).then_some((along, distance))
}

/// The obstacles of one map, ready for selection: convergence radii, clusters of overlapping
/// convergence circles, and a uniform grid so that a query's cost does not grow with the map.
#[derive(Debug, Clone)]
pub struct ObstacleSet {
    obstacles: Vec<Obstacle>,
    convergence_radii: Vec<Real>,
    clusters: Vec<u32>,
    detection_margin: Real,
    grid: SpatialGrid,
}

/// How much deeper another urgent obstacle must be before the active one is dropped [m].
const URGENT_HYSTERESIS: Real = 0.002;

impl ObstacleSet {
    /// Rc = Rr + Ro + δ for every obstacle, shrunk where the target lies inside it; clusters;
    /// the grid.
    // NOTE: a target inside a convergence circle can never be reached by orbiting it (SPEC §3
    // leaves this open): that Rc is shrunk to halfway between the body contact Rr + Ro and the
    // target's distance, keeping clearance while letting the orbit pass outside the target.
    pub fn new(
        obstacles: &[Obstacle],
        body_radius: Real,
        safety_margin: Real,
        detection_margin: Real,
        target: Vec2,
    ) -> Self {
        let convergence_radii: Vec<Real> = obstacles
            .iter()
            .map(|o| {
                let rc = o.convergence_radius(body_radius, safety_margin);
                let to_target = (target - o.centre()).norm();
                if to_target < rc {
                    0.5 * (to_target + body_radius + o.radius)
                        .max(2.0 * (body_radius + o.radius) + 1e-4)
                } else {
                    rc
                }
            })
            .collect();
        let reach =
            convergence_radii.iter().fold(0.0, |m: Real, &r| m.max(r)) + detection_margin.max(0.0);
        let centres: Vec<Vec2> = obstacles.iter().map(Obstacle::centre).collect();
        let grid = SpatialGrid::new(&centres, 2.0 * reach);
        let clusters = clusters_of(&centres, &convergence_radii, &grid);
        Self {
            obstacles: obstacles.to_vec(),
            convergence_radii,
            clusters,
            detection_margin,
            grid,
        }
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Rc of obstacle `index` (after the target-inside shrink).
    pub fn convergence_radius(&self, index: usize) -> Real {
        self.convergence_radii[index]
    }

    /// The cluster of obstacle `index`: obstacles whose convergence circles overlap, directly
    /// or through others, share one.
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
    pub fn is_annoying(
        &self,
        rule: SelectionRule,
        robot: Vec2,
        target: Vec2,
        index: usize,
    ) -> bool {
        annoyance(
            rule,
            robot,
            target,
            self.obstacles[index].centre(),
            self.convergence_radii[index],
            self.detection_margin,
        )
        .is_some()
    }

    /// Action selection (§3.2) for the robot at `robot`, facing `heading` (unit vector),
    /// bound for `target`, currently avoiding `active`.
    ///
    /// # Behavior
    /// 1. Urgent: an obstacle whose convergence circle the robot is inside and moving into
    ///    (the deepest one; the active one is kept unless another is 2 mm deeper).
    /// 2. Otherwise the annoying obstacle (by `rule`) whose projection on (l) is nearest
    ///    the robot (the paper's default), or `None`: the attraction controller drives.
    // NOTE: step 1 is ours. The paper's rules look along (l), but the robot does not always
    // move along (l) (it may start facing away, or orbit into a neighbour's circle).
    pub fn select(
        &self,
        rule: SelectionRule,
        robot: Vec2,
        heading: Vec2,
        target: Vec2,
        active: Option<usize>,
    ) -> Option<Annoyance> {
        self.urgent(robot, heading, active).or_else(|| match rule {
            SelectionRule::Proposed => self.nearest_on_segment(robot, target),
            SelectionRule::Standard => self.nearest_around_robot(robot, target),
        })
    }

    fn urgent(&self, robot: Vec2, heading: Vec2, active: Option<usize>) -> Option<Annoyance> {
        let mut best: Option<(Annoyance, Real)> = None;
        let mut active_depth = None;
        self.grid.for_each_near(robot, |i| {
            let rel = self.obstacles[i].centre() - robot;
            let depth = rel.norm() - self.convergence_radii[i];
            if depth < 0.0 && rel.dot(&heading) > 0.0 {
                if Some(i) == active {
                    active_depth = Some(depth);
                }
                if best.is_none_or(|(_, d)| depth < d) {
                    best = Some((
                        Annoyance {
                            index: i,
                            along: 0.0,
                            distance: rel.norm(),
                        },
                        depth,
                    ));
                }
            }
        });
        let (chosen, depth) = best?;
        match (active, active_depth) {
            (Some(i), Some(d)) if d - depth < URGENT_HYSTERESIS => Some(Annoyance {
                index: i,
                along: 0.0,
                distance: (self.obstacles[i].centre() - robot).norm(),
            }),
            _ => Some(chosen),
        }
    }

    fn consider(
        &self,
        rule: SelectionRule,
        robot: Vec2,
        target: Vec2,
        i: usize,
        best: &mut Option<Annoyance>,
    ) {
        if let Some((along, distance)) = annoyance(
            rule,
            robot,
            target,
            self.obstacles[i].centre(),
            self.convergence_radii[i],
            self.detection_margin,
        ) && best.is_none_or(|b| along < b.along || (along == b.along && i < b.index))
        {
            *best = Some(Annoyance {
                index: i,
                along,
                distance,
            });
        }
    }

    /// `Proposed`: walk (l) from the robot in steps of one grid cell, testing the obstacles
    /// around each sample, and stop three cells past the best projection found.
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
            let p = if length > 0.0 {
                robot + seg * (s / length)
            } else {
                robot
            };
            self.grid.for_each_near(p, |i| {
                self.consider(SelectionRule::Proposed, robot, target, i, &mut best)
            });
        }
        best
    }

    /// `Standard`: only obstacles within Rc + ξ of the robot can be annoying.
    fn nearest_around_robot(&self, robot: Vec2, target: Vec2) -> Option<Annoyance> {
        let mut best = None;
        self.grid.for_each_near(robot, |i| {
            self.consider(SelectionRule::Standard, robot, target, i, &mut best)
        });
        best
    }

    /// The reference implementation of [`ObstacleSet::select`]'s step 2: every obstacle tested.
    pub fn select_by_scan(
        &self,
        rule: SelectionRule,
        robot: Vec2,
        target: Vec2,
    ) -> Option<Annoyance> {
        let mut best = None;
        for i in 0..self.obstacles.len() {
            self.consider(rule, robot, target, i, &mut best);
        }
        best
    }
}

/// Union-find over overlapping convergence circles (|Ci − Cj| < Rci + Rcj); each cluster is
/// named by its smallest obstacle index, so the labelling is deterministic.
fn clusters_of(centres: &[Vec2], radii: &[Real], grid: &SpatialGrid) -> Vec<u32> {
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
    (0..centres.len() as u32)
        .map(|i| root(&mut parent, i))
        .collect()
}
