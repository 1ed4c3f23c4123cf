//! Boundary escape: when avoidance stalls, follow the outer boundary of the stalled
//! obstacle's cluster (the union of its overlapping convergence discs) and leave it by a
//! Bug-style rule, without a map.
//!
//! NOTE: where convergence circles overlap, one obstacle's limit cycle runs into its
//! neighbour's disc; the safety filter then holds the robot a hair from a cylinder and it
//! jiggles there until the run ends `stuck` (BARN, dense clutter). A Bug algorithm cannot be
//! trapped that way. Measured effect: see the ablation table in docs/extensions.md (the
//! escape's own page: docs/escape-and-guidance.md); with it on, `reversal` (12 s) never acts,
//! since the escape's stall (8 s) comes first. Off: `extensions.boundary_escape.enabled: false`.
//!
//! # The rule
//! - **Hit.** Avoidance has made less than `min_progress` towards the target for `after`
//!   seconds (counted over every avoidance step, obstacle switches included, and restarted
//!   when attraction resumes). The robot starts following the cluster C of the obstacle action
//!   selection chose, in the sense the robot already turns when that obstacle is in the active
//!   one's cluster (eq. (9) at the cluster's first obstacle, the latched or a reversed one),
//!   else in the sense eq. (9) gives for it. The hit distance is the robot's distance to the
//!   target, or the run's last leave distance if that is smaller.
//! - **Follow.** The paper's sliding-mode law tracks a virtual target on the circle of one disc
//!   of C: the disc the virtual target lies deepest in (least ‖p − Cᵢ‖ − Rcᵢ), re-chosen every
//!   step at the virtual target, which runs ahead of the robot. On the boundary of the union
//!   the virtual target runs along its disc's arc until it enters the next disc at their
//!   crossing, which then takes over: in one sense of rotation, the outer boundary is the
//!   chain of those arcs. The virtual target waits while it leads the robot by `max_lead` (a
//!   fifth) of the radius, so a robot held back does not lose it.
//! - **Leave.** The robot is `min_progress` closer to the target than the hit distance, and the
//!   first annoying obstacle on the line to the target (the paper's proposed rule), if any, is
//!   not of C. It returns to action selection; the leave distance is kept for the next hit.
//! - **Loop.** Once it has walked Rc (of the disc at the hit) the walk sets an anchor; back
//!   within Rc/2 of it after 4·Rc more, the target cannot be reached round C from here. The
//!   robot goes on following, but the walk no longer counts as progress, so the run ends
//!   `stuck` at the first stuck window without progress towards the target.
//!
//! # Completeness, and what breaks it
//! Each leave is `min_progress` closer to the target than the last, so a run has finitely
//! many leaves, and a spell either leaves or walks a closed boundary until it loops (the
//! boundary of a finite union of discs is finite). So the robot reaches a target that the
//! union leaves reachable, or ends `stuck`, as Bug1/Bug2 do (Lumelsky & Stepanov 1987). The
//! episode counts the boundary walked as progress (see
//! [`crate::interface::Controller::boundary_walked`]), so a long walk is not cut short by the
//! stuck window. What breaks it:
//! - a gap between discs narrower than the robot is a wall here even where the bodies leave
//!   a way (the union is of convergence discs, Rc = Rr + Ro + δ), and a cluster's boundary
//!   can pass where the robot does not fit (a circle shrunk by `rc_shrink` nearly to its body);
//! - the stall before a hit and the reactive spells between hits can lose distance, and a robot
//!   that keeps switching between attraction and avoidance never stalls, so never hits;
//! - the loop test can fire early where the union's waist is thinner than Rc/2 (the far side
//!   passes the anchor), and the time limit ends a walk round a very long cluster;
//! - with a finite sensing range the robot follows only the discs it senses (a hand-over
//!   needs the next disc sensed by the time the virtual target reaches it), while the cluster
//!   labels come from the map's overlaps.
//!
//! The hit could also come at once, when the virtual target enters a neighbour's disc (the
//! limit cycle blocked): that measured worse on dense maps than waiting for the stall, so the
//! hit waits for it.

use crate::interface::ObstacleSet;
use crate::math::{ParamError, Real, Vec2, check_range};
use crate::paper::action_selection::SelectionRule;
use crate::paper::limit_cycle::{Direction, LimitCycle};
use serde::{Deserialize, Serialize};

/// Switch, stall window and progress threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BoundaryEscape {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
    /// Avoidance time without progress before following \[s\] (default 8, accepted 1e-5 to 1e5).
    pub after: Real,
    /// Progress that counts, towards the target and for the leave rule \[m\] (default 0.01,
    /// accepted 1e-6 to 1e6).
    pub min_progress: Real,
    /// How far the virtual target may lead the robot, in radii of its circle (default 0.2,
    /// accepted 1e-6 to 1e9, where 1e9 is no limit):
    /// it slows from half of this and stops at it, so that a robot held back does not lose it.
    pub max_lead: Real,
}

impl Default for BoundaryEscape {
    fn default() -> Self {
        Self { enabled: true, after: 8.0, min_progress: 0.01, max_lead: 0.2 }
    }
}

impl BoundaryEscape {
    /// `after` in [1e-5, 1e5] s, `min_progress` in [1e-6, 1e6] m (a zero progress would allow
    /// endless leaves), `max_lead` in [1e-6, 1e9].
    pub fn validate(&self) -> Result<(), ParamError> {
        // NOTE: times within the episode's limit (1e5 s) and no shorter than the least step;
        // distances within the maps' extent.
        check_range("extensions.boundary_escape.after", self.after, 1e-5, 1e5)?;
        check_range("extensions.boundary_escape.max_lead", self.max_lead, 1e-6, 1e9)?;
        check_range("extensions.boundary_escape.min_progress", self.min_progress, 1e-6, 1e6)
    }
}

/// What the follower asks of the controller this step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FollowStep {
    /// Track the circle of this disc (the same one, or a hand-over).
    Track(usize),
    /// The leave rule holds: back to action selection.
    Leave,
}

/// One spell of boundary following.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Following {
    cluster: u32,
    direction: Direction,
    disc: usize,
    hit_distance: Real,
    loop_radius: Real,
    /// Where the walk was once it had walked one loop radius (on the boundary by then), and
    /// how far it had walked.
    anchor: Option<(Vec2, Real)>,
    last: Vec2,
    /// Signed progress along the boundary, and its running maximum.
    along: Real,
    walked: Real,
    looped: bool,
}

impl Following {
    /// Starts following the cluster of `disc` in `direction` from `robot` (where the virtual
    /// target starts); `hit_distance` is the distance the leave rule must beat.
    pub fn start(obstacles: &ObstacleSet, disc: usize, direction: Direction, robot: Vec2, hit_distance: Real) -> Self {
        let mut following = Self {
            cluster: obstacles.cluster(disc),
            direction,
            disc,
            hit_distance,
            loop_radius: 0.0,
            anchor: None,
            last: robot,
            along: 0.0,
            walked: 0.0,
            looped: false,
        };
        following.disc = following.deepest(obstacles, robot, robot);
        following.loop_radius = obstacles.convergence_radius(following.disc);
        following
    }

    /// The disc whose circle is tracked.
    pub fn disc(&self) -> usize {
        self.disc
    }

    /// The sense of rotation on every arc.
    pub fn direction(&self) -> Direction {
        self.direction
    }

    /// The cluster followed.
    pub fn cluster(&self) -> u32 {
        self.cluster
    }

    /// Boundary walked in this spell \[m\]: the furthest the robot got along it in the sense
    /// of rotation, frozen once it has looped.
    pub fn walked(&self) -> Real {
        self.walked
    }

    /// Whether the walk came back to its hit point.
    pub fn looped(&self) -> bool {
        self.looped
    }

    /// How fast the virtual target may advance on `cycle` (0 to 1): it slows while it leads
    /// the robot, along its direction of motion, by more than `max_lead`/2 radii of the circle,
    /// and stops at `max_lead`. A virtual target behind the robot runs at full pace. Only the
    /// virtual target waits: the law's feed-forward keeps the reference speed, so the robot
    /// catches up.
    pub fn pace(params: &BoundaryEscape, cycle: &LimitCycle, robot: Vec2, reference: Vec2) -> Real {
        let along = cycle.field(reference);
        let speed = along.norm();
        if speed == 0.0 {
            return 1.0;
        }
        let lead = (reference - robot).dot(&along) / speed;
        (2.0 - lead / (0.5 * params.max_lead * cycle.radius)).clamp(0.0, 1.0)
    }

    /// One step at `robot`, bound for `target`, with the virtual target at `reference`: the
    /// disc to track, or leave (module doc).
    pub fn step(
        &mut self,
        params: &BoundaryEscape,
        obstacles: &ObstacleSet,
        rule: SelectionRule,
        (robot, reference): (Vec2, Vec2),
        target: Vec2,
    ) -> FollowStep {
        let step = robot - self.last;
        if !self.looped {
            // The step's part in the sense of rotation round the tracked disc, summed, so
            // that a robot jiggling in place gains nothing.
            self.along += step.dot(&tangent(self.direction, obstacles.obstacles()[self.disc].centre(), robot));
            self.walked = self.walked.max(self.along);
            let r = self.loop_radius;
            match self.anchor {
                None if self.walked >= r => self.anchor = Some((robot, self.walked)),
                Some((at, walked)) => {
                    self.looped = self.walked > walked + 4.0 * r && (robot - at).norm() < 0.5 * r;
                }
                None => {}
            }
        }
        self.last = robot;
        let closer = (target - robot).norm() < self.hit_distance - params.min_progress;
        if closer
            && obstacles.select_by_rule(rule, robot, target).is_none_or(|a| obstacles.cluster(a.index) != self.cluster)
        {
            return FollowStep::Leave;
        }
        self.disc = self.deepest(obstacles, robot, reference);
        FollowStep::Track(self.disc)
    }

    /// The disc of the cluster, sensed from `robot`, that `p` lies deepest in (the current one
    /// on a tie).
    fn deepest(&self, obstacles: &ObstacleSet, robot: Vec2, p: Vec2) -> usize {
        let depth = |i: usize| (p - obstacles.obstacles()[i].centre()).norm() - obstacles.convergence_radius(i);
        let mut best = (self.disc, depth(self.disc));
        obstacles.for_each_near(p, |i| {
            if obstacles.cluster(i) == self.cluster && obstacles.senses(robot, i) {
                let d = depth(i);
                if d < best.1 {
                    best = (i, d);
                }
            }
        });
        best.0
    }
}

/// The unit direction of motion round `centre` at `p` in `direction` (zero at the centre).
fn tangent(direction: Direction, centre: Vec2, p: Vec2) -> Vec2 {
    let rel = p - centre;
    let t = Vec2::new(rel.y, -rel.x) * direction.a();
    let norm = t.norm();
    if norm > 0.0 { t / norm } else { t }
}
