//! The clearance certificate (SPEC §6): parry2d distance queries (by a scan on small maps,
//! through a BVH on big ones), extended over the continuous motion between steps.

use crate::math::glam_boundary::to_glam;
use crate::math::{Real, Vec2, closest_on_segment, distinct_of, first_copies, l1_norm, rounding_allowance};
use crate::scenario::Obstacle;
use crate::scenario::clearance_scale;
use parry2d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry2d_f64::math::{Pose as GlamPose, Vector as GlamVec2};
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy, BvhNode};
use parry2d_f64::query::{self, PointQuery, ShapeCastOptions};
use parry2d_f64::shape::Ball;
use serde::Serialize;

/// The certificate's verdict on a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Every clearance stayed ≥ δ.
    Clear,
    /// No contact, but some clearance fell below δ.
    Margin,
    /// Some clearance was ≤ 0 at some instant, or rapier reported a touching contact.
    Collision,
}

impl Verdict {
    /// `"clear"`, `"margin"` or `"collision"`.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Clear => "clear",
            Verdict::Margin => "margin",
            Verdict::Collision => "collision",
        }
    }
}

/// The first contact of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Contact {
    /// Time of first contact \[s\] (parry's time of impact within the step).
    pub time: Real,
    /// The obstacle touched.
    pub obstacle: usize,
    /// Robot centre at the contact \[m\].
    pub x: Real,
    /// Robot centre at the contact \[m\].
    pub y: Real,
}

/// What the certificate found over a whole run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CertificateReport {
    /// The verdict.
    pub verdict: Verdict,
    /// Minimum clearance over all obstacles and continuous time \[m\] (negative = overlap).
    pub min_clearance: Real,
    /// When it occurred \[s\].
    pub min_clearance_time: Real,
    /// Which obstacle (`None` for a map without obstacles).
    pub min_clearance_obstacle: Option<usize>,
    /// Steps whose interval came closer than δ to an obstacle.
    pub margin_violation_steps: usize,
    /// The first contact, if any.
    pub contact: Option<Contact>,
}

/// Up to this many obstacles (first copies, see [`Certificate`]) the certificate scans them
/// (the nearest clearance, and the swept step's exact pass) instead of searching its BVH: on
/// maps this small a scan costs less than the search. `hybridnav bench` times the certificate
/// step (docs/performance.md).
pub const SCAN_LIMIT: usize = 64;

/// On a map searched through the BVH, obstacles farther than this beyond the nearest one \[m\]
/// are not measured for the second nearest: the nearest is then tracked for at most half of it.
const NEAREST_WINDOW: Real = 0.05;

/// The per-step certificate for one map: the obstacles, their boxes and a parry BVH over them,
/// the nearest obstacle tracked from step to step, and the running minimum. Allocation-free
/// after [`Certificate::new`].
///
/// NOTE: the boxes, the BVH and the scans hold first copies only, the obstacles no earlier
/// one equals bit for bit. A copy has its first copy's clearance everywhere, so it never is
/// the nearest (ties go to the lower index) nor lowers a minimum; but a pile of n copies made
/// every step's search visit all n, and, the second nearest being as near as the nearest, kept
/// the nearest-obstacle cache from ever holding. Without copies, the same leaves as before.
pub struct Certificate {
    obstacles: Vec<Obstacle>,
    /// The first copies (increasing indices): the obstacles searched.
    distinct: Vec<u32>,
    bvh: Bvh,
    /// The boxes of the first copies, the BVH's leaves (leaf k is obstacle `distinct[k]`).
    aabbs: Vec<Aabb>,
    body_radius: Real,
    safety_margin: Real,
    max_obstacle_radius: Real,
    /// The smallest obstacle radius (∞ without obstacles).
    min_obstacle_radius: Real,
    /// The largest |x| + |y| + r of an obstacle, plus Rr: the scale of [`rounding_allowance`].
    extent: Real,
    prev: (Real, Vec2, Real),
    /// A lower bound of the clearance over the last step observed ([`Certificate::step_floor`]).
    step_floor: Real,
    nearest: Nearest,
    report: CertificateReport,
}

/// The obstacle nearest the robot at the last scan, with the gap to the second nearest and
/// the robot's travel since: while twice the travel stays below the gap, clearance being
/// 1-Lipschitz in the robot's centre, no other obstacle can have come nearer.
#[derive(Debug, Clone, Copy)]
struct Nearest {
    index: usize,
    gap: Real,
    travel: Real,
}

impl Nearest {
    /// No scan to rely on.
    const NONE: Self = Self { index: 0, gap: Real::NEG_INFINITY, travel: 0.0 };

    /// Whether `index` is still the nearest after moving `step` more (the gap is already
    /// less the rounding allowance of the separations it came from).
    #[inline]
    fn holds_after(&mut self, step: Real) -> bool {
        self.travel += step;
        2.0 * self.travel < self.gap
    }
}

impl Certificate {
    /// Builds the BVH over `obstacles` and starts the run at `start` (time 0).
    pub fn new(obstacles: &[Obstacle], body_radius: Real, safety_margin: Real, start: Vec2) -> Self {
        let distinct = distinct_of(&first_copies(obstacles.iter().map(|o| [o.x, o.y, o.radius])));
        let aabbs: Vec<Aabb> = distinct
            .iter()
            .map(|&i| {
                let o = &obstacles[i as usize];
                let r = GlamVec2::splat(o.radius);
                Aabb::new(to_glam(o.centre()) - r, to_glam(o.centre()) + r)
            })
            .collect();
        let mut certificate = Self {
            obstacles: obstacles.to_vec(),
            distinct,
            bvh: Bvh::from_leaves(BvhBuildStrategy::default(), &aabbs),
            aabbs,
            body_radius,
            safety_margin,
            max_obstacle_radius: obstacles.iter().map(|o| o.radius).fold(0.0, Real::max),
            min_obstacle_radius: obstacles.iter().map(|o| o.radius).fold(Real::INFINITY, Real::min),
            extent: clearance_scale(obstacles, body_radius),
            prev: (0.0, start, Real::INFINITY),
            step_floor: Real::INFINITY,
            nearest: Nearest::NONE,
            report: CertificateReport {
                verdict: Verdict::Clear,
                min_clearance: Real::INFINITY,
                min_clearance_time: 0.0,
                min_clearance_obstacle: None,
                margin_violation_steps: 0,
                contact: None,
            },
        };
        let (c0, i0) = certificate.clearance_tracked(start, Real::INFINITY);
        certificate.prev.2 = c0;
        certificate.record_min(c0, 0.0, i0);
        certificate
    }

    /// Signed clearance of obstacle `index` for the robot centred at `p`: parry's distance,
    /// or, when that is 0 (touching or overlapping), minus the penetration depth from
    /// parry's contact query.
    pub fn clearance_to(&self, p: Vec2, index: usize) -> Real {
        let o = &self.obstacles[index];
        if let Some(separation) = separation(p, self.body_radius, o) {
            return separation;
        }
        let robot = Ball::new(self.body_radius);
        let obstacle = Ball::new(o.radius);
        let pos1 = GlamPose::from_translation(to_glam(p));
        let pos2 = GlamPose::from_translation(to_glam(o.centre()));
        match query::contact(&pos1, &robot, &pos2, &obstacle, 0.0) {
            Ok(Some(contact)) => contact.dist.min(0.0),
            _ => 0.0,
        }
    }

    /// The smallest clearance at `p` and its obstacle (ties: the lower index): by a scan of
    /// parry's ball–ball distance up to `SCAN_LIMIT` (64) obstacles, by best-first search of the
    /// BVH above, or where the robot overlaps an obstacle (the penetration depth is parry's
    /// contact query).
    pub fn clearance_at(&self, p: Vec2) -> (Real, Option<usize>) {
        let (best, index, _) = self.nearest_two(p);
        (best, index)
    }

    /// [`Certificate::clearance_at`], with the second smallest separation when a scan found it.
    fn nearest_two(&self, p: Vec2) -> (Real, Option<usize>, Option<Real>) {
        if self.distinct.len() <= SCAN_LIMIT
            && let Some((best, index, second)) = self.separation_scan(p)
        {
            return (best, index, Some(second));
        }
        let (best, index) = self.clearance_by_bvh(p);
        (best, index, None)
    }

    /// [`Certificate::clearance_at`] for the robot moved `step` from where it was last
    /// measured: the same answer, from one distance while the last scan's nearest obstacle
    /// provably stays nearest, else a scan or a BVH search (which renew [`Nearest`]).
    fn clearance_tracked(&mut self, p: Vec2, step: Real) -> (Real, Option<usize>) {
        if self.nearest.holds_after(step) {
            let index = self.nearest.index;
            return (self.clearance_to(p, index), Some(index));
        }
        let (best, index, second) = self.nearest_two(p);
        self.nearest = match index {
            Some(index) => {
                let second = second.unwrap_or_else(|| self.second_by_bvh(p, best, index));
                let gap = second - best - 2.0 * self.allowance_at(p);
                Nearest { index, gap, travel: 0.0 }
            }
            None => Nearest::NONE,
        };
        (best, index)
    }

    /// The rounding allowance of a clearance measured with the robot at `p`.
    #[inline]
    fn allowance_at(&self, p: Vec2) -> Real {
        rounding_allowance(l1_norm(p) + self.extent)
    }

    /// A lower bound of the second smallest clearance at `p`, from the BVH, where obstacle
    /// `index` has the smallest, `best`: exact when it is within [`NEAREST_WINDOW`] of that
    /// clearance, the window otherwise.
    ///
    /// NOTE: a best-first search rather than every obstacle in the window's box: in a pile of
    /// distinct discs the second nearest is always about as near as the nearest, so this runs
    /// nearly every step, and the box held the whole pile. The same value.
    fn second_by_bvh(&self, p: Vec2, best: Real, index: usize) -> Real {
        let (point, allowance) = (to_glam(p), self.allowance_at(p));
        let window = best + NEAREST_WINDOW;
        let other = |leaf: u32, _| {
            let i = self.distinct[leaf as usize] as usize;
            (i != index).then(|| self.clearance_to(p, i))
        };
        let second = self.bvh.find_best(window, |node, _| self.node_bound(&node.aabb(), point, allowance), other);
        second.map_or(window, |(_, c)| c.min(window))
    }

    /// A lower bound of the clearance at `point` of every obstacle whose box lies in `aabb` (a
    /// BVH node's): the larger of the box's distance less Rr (or −(Rr + the largest radius)
    /// inside it), and the distance to the box the centres lie in (`aabb` shrunk by the
    /// smallest radius) less Rr, the largest radius and `allowance`.
    ///
    /// NOTE: the second bound is the one that prunes in a pile: seen from a corner, a pile's
    /// box is up to 0.41 radii nearer than its discs, more than the spread of their centres, so
    /// a search by the box alone visited every disc of the pile.
    #[inline]
    fn node_bound(&self, aabb: &Aabb, point: GlamVec2, allowance: Real) -> Real {
        let (rr, r_max) = (self.body_radius, self.max_obstacle_radius);
        let d = aabb.distance_to_local_point(point, true);
        let by_box = if d > 0.0 { d - rr } else { -(rr + r_max) };
        let shrink = GlamVec2::splat(self.min_obstacle_radius);
        let gap = (aabb.mins + shrink - point).max(point - (aabb.maxs - shrink)).max(GlamVec2::ZERO);
        by_box.max(gap.length() - rr - r_max - allowance)
    }

    /// The smallest separation at `p` and its obstacle, and the second smallest, when the
    /// robot overlaps no obstacle (parry's ball–ball distance); `None` when it overlaps one.
    /// parry is asked only about an obstacle whose centre could beat the second best so far.
    #[inline]
    fn separation_scan(&self, p: Vec2) -> Option<(Real, Option<usize>, Real)> {
        let rr = self.body_radius;
        let allowance = self.allowance_at(p);
        let (mut best, mut best_index, mut second) = (Real::INFINITY, None, Real::INFINITY);
        for &i in &self.distinct {
            let (i, o) = (i as usize, &self.obstacles[i as usize]);
            // A slack far above rounding: a skipped obstacle is apart and farther.
            let reach = (second + rr + o.radius) * (1.0 + 1e-9) + allowance;
            if (o.centre() - p).norm_squared() >= reach * reach {
                continue;
            }
            let separation = separation(p, rr, o)?;
            if separation < best {
                (second, best, best_index) = (best, separation, Some(i));
            } else if separation < second {
                second = separation;
            }
        }
        Some((best, best_index, second))
    }

    /// [`Certificate::clearance_at`] by best-first search of the BVH.
    fn clearance_by_bvh(&self, p: Vec2) -> (Real, Option<usize>) {
        let (point, allowance) = (to_glam(p), self.allowance_at(p));
        let best = self.bvh.find_best(
            Real::INFINITY,
            |node, _| self.node_bound(&node.aabb(), point, allowance),
            |leaf, _| Some(self.clearance_to(p, self.distinct[leaf as usize] as usize)),
        );
        match best {
            Some((leaf, c)) => (c, Some(self.distinct[leaf as usize] as usize)),
            None => (Real::INFINITY, None),
        }
    }

    fn record_min(&mut self, clearance: Real, time: Real, obstacle: Option<usize>) {
        if clearance < self.report.min_clearance {
            self.report.min_clearance = clearance;
            self.report.min_clearance_time = time;
            self.report.min_clearance_obstacle = obstacle;
        }
    }

    /// Certifies the straight motion of the robot centre from the previous position to `p1`
    /// reached at `t1` (rapier integrates a step at constant velocity, and the clearance of
    /// a ball does not depend on its rotation). Returns the exact minimum clearance over the
    /// interval when it is below max(δ, the run's minimum); otherwise a lower bound, or the
    /// minimum over the obstacles near the step ([`Certificate::step_floor`] bounds it).
    ///
    /// # Behavior
    /// Clearance is 1-Lipschitz in the centre, so over a path of length s it stays above
    /// (c0 + c1 − s)/2. Only when that bound falls below max(δ, running minimum) are the
    /// obstacles near the swept segment (by their boxes) measured exactly; a minimum ≤ 0 is
    /// confirmed and timed by parry's shape cast.
    pub fn observe(&mut self, t1: Real, p1: Vec2) -> Real {
        self.observe_bent(t1, p1, 0.0)
    }

    /// [`Certificate::observe`] for a motion that may leave the straight segment by up to
    /// `bend` \[m\] (an arc's sagitta, see [`crate::sim::plant::Plant::bend`]): the path is then within
    /// `bend` of the chord and `bend` longer at most, so the interval's clearance is the chord's
    /// less `bend` — a lower bound, exact again as `bend` → 0.
    pub fn observe_bent(&mut self, t1: Real, p1: Vec2, bend: Real) -> Real {
        let (t0, p0, c0) = self.prev;
        let chord = (p1 - p0).norm();
        let (c1, i1) = self.clearance_tracked(p1, chord);
        self.prev = (t1, p1, c1);
        let travel = chord + 2.0 * bend;
        let bound = 0.5 * (c0 + c1 - travel);
        let threshold = self.safety_margin.max(self.report.min_clearance);
        if bound >= threshold {
            self.record_min(c1, t1, i1);
            self.step_floor = bound.min(c1);
            return self.step_floor;
        }
        let (lowest, lowest_s, lowest_i) = self.lowest_near_step((p0, p1), bend, threshold, (c1, i1));
        let time = t0 + (t1 - t0) * lowest_s;
        self.record_min(lowest, time, lowest_i);
        // An obstacle whose box misses the swept box stays farther than the threshold.
        self.step_floor = lowest.min(threshold);
        if lowest < self.safety_margin {
            self.report.margin_violation_steps += 1;
            if self.report.verdict == Verdict::Clear {
                self.report.verdict = Verdict::Margin;
            }
        }
        if lowest <= 0.0
            && let Some(index) = lowest_i
        {
            let contact_time = self.time_of_impact(p0, p1, t0, t1, index).unwrap_or(time);
            let at = p0 + (p1 - p0) * ((contact_time - t0) / (t1 - t0).max(Real::MIN_POSITIVE));
            self.mark_collision(contact_time, index, at);
        }
        lowest
    }

    /// The lowest clearance over the motion from `p0` to `p1` (bent by up to `bend`) of the
    /// obstacles whose box meets the step's box grown by Rr + `threshold` + `bend`, where along
    /// the chord (s ∈ [0, 1]) and which obstacle; `end` (the clearance at `p1` and its
    /// obstacle, at s = 1) when none is lower. By a scan of the boxes for a small map (in index
    /// order), by best-first search of the BVH for a big one.
    ///
    /// NOTE: the search rather than every obstacle whose box meets the step's: a robot nearing a
    /// pile of distinct discs sets a new minimum nearly every step, and the step's box then held
    /// the whole pile. Clearance is 1-Lipschitz, so a node's bound at the chord's middle less
    /// half the chord and `bend` bounds it along the whole step. The same minimum.
    fn lowest_near_step(
        &self,
        (p0, p1): (Vec2, Vec2),
        bend: Real,
        threshold: Real,
        end: (Real, Option<usize>),
    ) -> (Real, Real, Option<usize>) {
        let reach = GlamVec2::splat(self.body_radius + threshold.max(0.0) + bend);
        let lo = to_glam(p0).min(to_glam(p1)) - reach;
        let hi = to_glam(p0).max(to_glam(p1)) + reach;
        let swept = Aabb::new(lo, hi);
        let along = |i: usize| {
            let s = closest_on_segment(p0, p1, self.obstacles[i].centre());
            let interior = if s > 0.0 && s < 1.0 { bend } else { 0.0 };
            (self.clearance_to(p0 + (p1 - p0) * s, i) - interior, s)
        };
        let distinct = &self.distinct;
        if distinct.len() <= SCAN_LIMIT {
            let (mut lowest, mut lowest_s, mut lowest_i) = (end.0, 1.0, end.1);
            for (_, &i) in self.aabbs.iter().zip(distinct).filter(|(b, _)| b.intersects(&swept)) {
                let (c, s) = along(i as usize);
                if c < lowest {
                    (lowest, lowest_s, lowest_i) = (c, s, Some(i as usize));
                }
            }
            return (lowest, lowest_s, lowest_i);
        }
        let middle = to_glam(0.5 * (p0 + p1));
        let slack = 0.5 * (p1 - p0).norm() + bend;
        let allowance = self.allowance_at(p0).max(self.allowance_at(p1));
        let bound = |node: &BvhNode, _| {
            let aabb = node.aabb();
            if aabb.intersects(&swept) { self.node_bound(&aabb, middle, allowance) - slack } else { Real::INFINITY }
        };
        let leaf = |leaf: u32, _| {
            self.aabbs[leaf as usize].intersects(&swept).then(|| along(distinct[leaf as usize] as usize).0)
        };
        match self.bvh.find_best(end.0, bound, leaf) {
            Some((leaf, c)) => {
                let i = distinct[leaf as usize] as usize;
                (c, along(i).1, Some(i))
            }
            None => (end.0, 1.0, end.1),
        }
    }

    /// parry's time of impact of the robot ball moving from p0 (t0) to p1 (t1) against
    /// obstacle `index`.
    fn time_of_impact(&self, p0: Vec2, p1: Vec2, t0: Real, t1: Real, index: usize) -> Option<Real> {
        let o = &self.obstacles[index];
        let dt = t1 - t0;
        if dt <= 0.0 {
            return None;
        }
        let hit = query::cast_shapes(
            &GlamPose::from_translation(to_glam(p0)),
            to_glam((p1 - p0) / dt),
            &Ball::new(self.body_radius),
            &GlamPose::from_translation(to_glam(o.centre())),
            GlamVec2::ZERO,
            &Ball::new(o.radius),
            ShapeCastOptions::with_max_time_of_impact(dt),
        )
        .ok()??;
        Some(t0 + hit.time_of_impact)
    }

    /// Records a contact that the plant itself reported (rapier's touching contact).
    pub fn note_plant_contact(&mut self, time: Real, at: Vec2) {
        let index = self.clearance_at(at).1.unwrap_or(0);
        self.mark_collision(time, index, at);
    }

    fn mark_collision(&mut self, time: Real, obstacle: usize, at: Vec2) {
        self.report.verdict = Verdict::Collision;
        if self.report.contact.is_none() {
            self.report.contact = Some(Contact { time, obstacle, x: at.x, y: at.y });
        }
    }

    /// A lower bound of the clearance over the whole of the last step observed (its start
    /// included): what [`Certificate::observe_bent`] returned, or less where it measured only
    /// the obstacles near the step (the others stay beyond max(δ, the running minimum)).
    /// ∞ before the first step.
    pub fn step_floor(&self) -> Real {
        self.step_floor
    }

    /// The clearance at the last point observed (exact, as [`Certificate::clearance_at`]
    /// gives it there).
    pub fn last_clearance(&self) -> Real {
        self.prev.2
    }

    /// The report so far.
    pub fn report(&self) -> &CertificateReport {
        &self.report
    }

    /// The safety margin δ \[m\].
    pub fn safety_margin(&self) -> Real {
        self.safety_margin
    }
}

/// parry's distance between the robot ball at `p` and obstacle `o` (its ball–ball query,
/// called directly rather than through the shape dispatcher) when they are apart; `None`
/// when they touch or overlap.
#[inline]
fn separation(p: Vec2, body_radius: Real, o: &Obstacle) -> Option<Real> {
    let apart =
        query::details::distance_ball_ball(&Ball::new(body_radius), to_glam(o.centre() - p), &Ball::new(o.radius));
    (apart > 0.0).then_some(apart)
}
