//! The shortest path of a disc among discs: the tangent graph (visibility graph of circles).
//!
//! Grow every obstacle by the robot's radius Rr and the clearance δ (its convergence circle,
//! Rc = Rr + Ro + δ); the robot's centre may then move anywhere outside the grown discs. A
//! shortest path among discs is made of straight segments tangent to the discs it touches and
//! of arcs along their boundaries (the "taut string"), so the exact shortest path lies in the
//! graph whose nodes are the tangent points — of the four bitangents of every pair of discs, of
//! the two tangents from the start and from the goal to each disc — and whose edges are the
//! tangent segments that no other disc crosses and the arcs between neighbouring tangent points
//! on one circle that no other disc covers. A* on that graph with the straight-line distance
//! (consistent: an arc is longer than its chord) returns the shortest path, or proves there is
//! none.
//!
//! The graph is built lazily: a disc's tangent points and arcs are computed the first time the
//! search reaches it, so the cost is the number of discs the search touches times the number of
//! discs, not the number of pairs. Tangent points strictly inside another disc are dropped;
//! a disc inside another is dropped whole. Touching is allowed (clearance exactly δ).
//!
//! NOTE: a dropped disc is not even gridded, so a pile costs what its outermost discs cost
//! (10⁶ coincident discs made every segment test, and the search for the discs inside others,
//! visit all 10⁶). Segment tests always passed over it; a point EPS inside it is EPS inside the
//! disc holding it, which the point tests see, unless that is the disc they skip, whose
//! boundary the point lies on (a tangent point), outside every disc it holds. An exact copy
//! changes no answer at all; a disc inside a larger one at most where a tangent point or an
//! arc's end lies within EPS of a boundary.

use super::disc_grid::{Disc, DiscGrid};
use crate::math::{Real, Vec2, distance_to_segment, distinct_of, first_copies};
use rustc_hash::FxHashMap;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::TAU;

/// One piece of a planned path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Piece {
    /// A straight segment.
    Segment {
        /// Where it starts.
        from: Vec2,
        /// Where it ends.
        to: Vec2,
    },
    /// An arc of a grown disc's boundary.
    Arc {
        /// The disc's centre.
        centre: Vec2,
        /// The disc's radius.
        radius: Real,
        /// Polar angle of the arc's start.
        start_angle: Real,
        /// Signed sweep (> 0 counter-clockwise) \[rad\].
        sweep: Real,
    },
}

impl Piece {
    /// Length \[m\].
    pub fn length(&self) -> Real {
        match *self {
            Piece::Segment { from, to } => (to - from).norm(),
            Piece::Arc { radius, sweep, .. } => radius * sweep.abs(),
        }
    }

    /// The point a fraction `t` ∈ [0, 1] of the way along.
    pub fn point_at(&self, t: Real) -> Vec2 {
        match *self {
            Piece::Segment { from, to } => from + (to - from) * t,
            Piece::Arc { centre, radius, start_angle, sweep } => {
                let a = start_angle + sweep * t;
                centre + Vec2::new(a.cos(), a.sin()) * radius
            }
        }
    }
}

/// A shortest path: pieces from start to goal.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedPath {
    /// Segments and arcs, in order.
    pub pieces: Vec<Piece>,
    /// Total length \[m\].
    pub length: Real,
}

/// Points closer than this inside a disc count as on its boundary \[m\].
const EPS: Real = 1e-9;
const START: u32 = 0;
const GOAL: u32 = 1;
const NO_DISC: u32 = u32::MAX;

/// A node's identity: the bitangent (lower disc, higher disc, kind 0..4, which end) or an
/// endpoint's tangent (START/GOAL marker in the high bits, disc, side).
type Key = (u32, u32, u8);

#[derive(Debug, Clone, Copy)]
struct Node {
    pos: Vec2,
    disc: u32,
    angle: Real,
    /// The other end of this node's tangent segment.
    partner: u32,
    /// Index in its disc's ring (set when the ring is built).
    slot: u32,
}

/// The tangent points of one disc, sorted by angle, and whether each arc to the next
/// (counter-clockwise) is free.
#[derive(Debug, Clone, Default)]
struct Ring {
    nodes: Vec<u32>,
    arc_free: Vec<bool>,
}

/// The planner over one map's grown discs. Build once, query many times.
#[derive(Debug, Clone)]
pub struct TangentGraph {
    discs: Vec<Disc>,
    /// The grid over the kept discs (those not inside another).
    grid: DiscGrid,
    /// Discs lying inside another one (never on a shortest path).
    inside: Vec<bool>,
    /// The kept discs, increasing.
    kept: Vec<u32>,
}

impl TangentGraph {
    /// The planner over `discs` (already grown by Rr + δ).
    pub fn new(discs: Vec<Disc>) -> Self {
        let inside = inside_another(&discs);
        let kept: Vec<u32> = (0..discs.len() as u32).filter(|&i| !inside[i as usize]).collect();
        Self { grid: DiscGrid::over(&discs, &kept), discs, inside, kept }
    }

    /// The grown discs.
    pub fn discs(&self) -> &[Disc] {
        &self.discs
    }

    /// Whether `p` lies outside every disc (touching allowed), ignoring `skip`.
    pub fn point_free(&self, p: Vec2, skip: [u32; 2]) -> bool {
        !self.grid.any_near_point(p, |k| {
            let d = self.discs[k];
            !skip.contains(&(k as u32)) && (p - d.centre).norm_squared() < (d.radius - EPS).max(0.0).powi(2)
        })
    }

    /// Whether the segment from `a` to `b` stays outside every disc that does not hold `a`
    /// (touching allowed): what a robot inside a disc sees ahead of it.
    pub fn segment_free_from(&self, a: Vec2, b: Vec2) -> bool {
        self.segment_free_counted(a, b, |k| (a - self.discs[k].centre).norm() < self.discs[k].radius).0
    }

    /// Whether `a`–`b` stays outside every disc but those `ignored` (and those inside
    /// another, which the grid does not hold), and the grid cells the test walked.
    fn segment_free_counted(&self, a: Vec2, b: Vec2, ignored: impl Fn(usize) -> bool) -> (bool, u64) {
        let (hit, walked) = self.grid.any_near_segment(a, b, |k| {
            let d = self.discs[k];
            !ignored(k) && distance_to_segment(d.centre, a, b) < d.radius - EPS
        });
        (!hit, walked)
    }

    /// The shortest path from `start` to `goal` outside the discs, doing at most `budget` work
    /// (disc pairs examined — a ring costs one per disc of the map — plus grid cells walked).
    pub fn plan_within(&self, start: Vec2, goal: Vec2, budget: u64) -> Result<PlannedPath, NoPlan> {
        if !self.point_free(start, [NO_DISC; 2]) || !self.point_free(goal, [NO_DISC; 2]) {
            return Err(NoPlan::Unreachable);
        }
        Search::new(self, start, goal, budget).run()
    }

    /// [`TangentGraph::plan_within`] with the default budget; `None` when no path was found.
    pub fn plan(&self, start: Vec2, goal: Vec2) -> Option<PlannedPath> {
        self.plan_within(start, goal, DEFAULT_BUDGET).ok()
    }
}

/// Which of `discs` lie inside another: an exact copy of a lower-indexed one (of two equal
/// discs, the lower index stays), or a disc inside a larger one (|Co − Cd| + Rd ≤ Ro). Of two
/// discs of one radius whose centres differ, neither lies inside the other, however close.
///
/// NOTE: only first copies are gridded and queried, and a query tests only the larger discs
/// of its cell (cells list theirs largest first): a pile of n copies, or of n discs of one
/// radius, costs n, not n².
fn inside_another(discs: &[Disc]) -> Vec<bool> {
    let first = first_copies(discs.iter().map(|d| [d.centre.x, d.centre.y, d.radius]));
    let grid = DiscGrid::over(discs, &distinct_of(&first));
    let held = |i: usize| {
        let d = discs[i];
        grid.any_larger_at(discs, d.centre, d.radius, |k| {
            (discs[k].centre - d.centre).norm() + d.radius <= discs[k].radius
        })
    };
    (0..discs.len()).map(|i| first[i] as usize != i || held(i)).collect()
}

/// Work one plan may do by default, in disc pairs examined plus grid cells walked by segment
/// tests: about 2 s on a 2-core test machine (`cargo bench --bench planner` times plans). A
/// BARN world takes ~10⁴, 3 000 dense obstacles 7·10⁶.
pub const DEFAULT_BUDGET: u64 = 50_000_000;

/// Why a plan has no path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoPlan {
    /// The search ran out of graph: no path exists (or an endpoint lies inside a disc).
    Unreachable,
    /// The search ran out of its budget first: undecided.
    Budget,
}

/// The tangent points (on `a`, on `b`) of bitangent `kind` of two discs: kinds 0–1 are the outer
/// ones, 2–3 the inner ones (crossing between the discs).
fn bitangent(a: Disc, b: Disc, kind: u8) -> Option<(Vec2, Vec2)> {
    let d = (b.centre - a.centre).norm();
    if d <= EPS {
        return None;
    }
    let s2 = if kind < 2 { 1.0 } else { -1.0 };
    let cos = (a.radius - s2 * b.radius) / d;
    if cos.abs() >= 1.0 {
        return None;
    }
    let sin = (1.0 - cos * cos).sqrt() * if kind.is_multiple_of(2) { 1.0 } else { -1.0 };
    let u = (b.centre - a.centre) / d;
    let n = u * cos + Vec2::new(-u.y, u.x) * sin;
    Some((a.centre + n * a.radius, b.centre + n * (s2 * b.radius)))
}

/// The tangent point `side` (0 or 1) on `disc` of a line through `p`, if `p` is outside.
fn point_tangent(p: Vec2, disc: Disc, side: u8) -> Option<Vec2> {
    let d = (p - disc.centre).norm();
    if d <= disc.radius {
        return None;
    }
    let w = (p - disc.centre) / d;
    let cos = disc.radius / d;
    let sin = (1.0 - cos * cos).sqrt() * if side == 0 { 1.0 } else { -1.0 };
    Some(disc.centre + (w * cos + Vec2::new(-w.y, w.x) * sin) * disc.radius)
}

#[derive(PartialEq)]
struct Open(Real, u32);
impl Eq for Open {}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// One A* query on the lazily built graph.
struct Search<'a> {
    graph: &'a TangentGraph,
    start: Vec2,
    goal: Vec2,
    nodes: Vec<Node>,
    keys: FxHashMap<Key, u32>,
    rings: Vec<Option<Ring>>,
    cost: Vec<Real>,
    /// (parent, how: 0 segment, +1 arc counter-clockwise, −1 arc clockwise).
    parent: Vec<(u32, i8)>,
    closed: Vec<bool>,
    open: BinaryHeap<Open>,
    /// Work left: disc pairs examined plus grid cells walked.
    budget: u64,
}

impl<'a> Search<'a> {
    fn new(graph: &'a TangentGraph, start: Vec2, goal: Vec2, budget: u64) -> Self {
        let endpoint = |pos| Node { pos, disc: NO_DISC, angle: 0.0, partner: NO_DISC, slot: 0 };
        Self {
            graph,
            start,
            goal,
            nodes: vec![endpoint(start), endpoint(goal)],
            keys: FxHashMap::default(),
            rings: vec![None; graph.discs.len()],
            cost: vec![0.0, Real::INFINITY],
            parent: vec![(START, 0), (START, 0)],
            closed: vec![false, false],
            open: BinaryHeap::new(),
            budget,
        }
    }

    fn node(&mut self, key: Key, pos: Vec2, disc: u32, partner: u32) -> u32 {
        if let Some(&id) = self.keys.get(&key) {
            return id;
        }
        let id = self.nodes.len() as u32;
        let c = self.graph.discs[disc as usize].centre;
        self.nodes.push(Node { pos, disc, angle: (pos.y - c.y).atan2(pos.x - c.x), partner, slot: 0 });
        self.cost.push(Real::INFINITY);
        self.parent.push((START, 0));
        self.closed.push(false);
        self.keys.insert(key, id);
        id
    }

    fn relax(&mut self, from: u32, to: u32, length: Real, how: i8) {
        let g = self.cost[from as usize] + length;
        if g < self.cost[to as usize] {
            self.cost[to as usize] = g;
            self.parent[to as usize] = (from, how);
            let h = (self.nodes[to as usize].pos - self.goal).norm();
            self.open.push(Open(g + h, to));
        }
    }

    fn run(mut self) -> Result<PlannedPath, NoPlan> {
        self.open.push(Open((self.start - self.goal).norm(), START));
        while let Some(Open(_, v)) = self.open.pop() {
            if self.closed[v as usize] {
                continue;
            }
            self.closed[v as usize] = true;
            match v {
                GOAL => return Ok(self.path()),
                START => self.expand_start(),
                _ => self.expand_node(v),
            }
            if self.budget == 0 {
                return Err(NoPlan::Budget);
            }
        }
        Err(NoPlan::Unreachable)
    }

    /// Whether the segment `a`–`b` stays outside every disc (touching allowed) that `skip`
    /// does not exclude, charged by the cells it walked.
    fn free(&mut self, a: Vec2, b: Vec2, skip: [u32; 2]) -> bool {
        let (free, walked) = self.graph.segment_free_counted(a, b, |k| skip.contains(&(k as u32)));
        self.charge(walked);
        free
    }

    /// Charges `pairs` to the budget; false once it is spent.
    fn charge(&mut self, pairs: u64) -> bool {
        self.budget = self.budget.saturating_sub(pairs);
        self.budget > 0
    }

    fn expand_start(&mut self) {
        let g = self.graph;
        self.charge(g.discs.len() as u64);
        if self.free(self.start, self.goal, [NO_DISC; 2]) {
            self.relax(START, GOAL, (self.goal - self.start).norm(), 0);
        }
        for &i in &g.kept {
            for side in 0..2 {
                if let Some(t) = self.endpoint_tangent(self.start, i, side) {
                    let id = self.node((START | 0x8000_0000, i, side), t, i, START);
                    self.relax(START, id, (t - self.start).norm(), 0);
                }
            }
        }
    }

    /// The tangent point from `p` on disc `i`, when the point is on the free boundary and the
    /// segment to it is free.
    fn endpoint_tangent(&mut self, p: Vec2, i: u32, side: u8) -> Option<Vec2> {
        let g = self.graph;
        if g.inside[i as usize] {
            return None;
        }
        let t = point_tangent(p, g.discs[i as usize], side)?;
        (g.point_free(t, [i, NO_DISC]) && self.free(p, t, [i, NO_DISC])).then_some(t)
    }

    fn expand_node(&mut self, v: u32) {
        let partner = self.nodes[v as usize].partner;
        let here = self.nodes[v as usize].pos;
        self.relax(v, partner, (self.nodes[partner as usize].pos - here).norm(), 0);
        let i = self.nodes[v as usize].disc as usize;
        if self.rings[i].is_none() {
            let ring = self.build_ring(i as u32);
            for (slot, &id) in ring.nodes.iter().enumerate() {
                self.nodes[id as usize].slot = slot as u32;
            }
            self.rings[i] = Some(ring);
        }
        let node = self.nodes[v as usize];
        let ring = self.rings[i].as_ref().expect("built above");
        let n = ring.nodes.len();
        let slot = node.slot as usize;
        // A node its own ring rejected (a rounding difference between the two tests) has no
        // arcs.
        if ring.nodes.get(slot) != Some(&v) {
            return;
        }
        let radius = self.graph.discs[i].radius;
        let mut arcs = [None; 2];
        if n > 1 {
            let next = (slot + 1) % n;
            let prev = (slot + n - 1) % n;
            if ring.arc_free[slot] {
                arcs[0] = Some((ring.nodes[next], 1i8));
            }
            if ring.arc_free[prev] {
                arcs[1] = Some((ring.nodes[prev], -1i8));
            }
        }
        for (to, how) in arcs.into_iter().flatten() {
            let other = self.nodes[to as usize].angle;
            let sweep = if how > 0 { ccw_sweep(node.angle, other) } else { ccw_sweep(other, node.angle) };
            self.relax(v, to, radius * sweep, how);
        }
    }

    /// Every valid tangent point on disc `i`, sorted by angle, and which arcs between
    /// neighbours are free of other discs.
    fn build_ring(&mut self, i: u32) -> Ring {
        if !self.charge(self.graph.discs.len() as u64) {
            return Ring::default();
        }
        let g = self.graph;
        let me = g.discs[i as usize];
        // The discs overlapping this one's boundary: the only ones a point on it can be inside.
        let mut near: Vec<u32> = Vec::new();
        let reach = Vec2::repeat(me.radius);
        g.grid.for_each_in_box(me.centre - reach, me.centre + reach, |k| {
            let o = g.discs[k];
            let d = (o.centre - me.centre).norm();
            if k as u32 != i && d < me.radius + o.radius - EPS && d + o.radius > me.radius + EPS {
                near.push(k as u32);
            }
        });
        near.sort_unstable();
        near.dedup();
        let on_free_boundary = |p: Vec2, other: u32| {
            near.iter().all(|&k| {
                let o = g.discs[k as usize];
                k == other || (p - o.centre).norm_squared() >= (o.radius - EPS).max(0.0).powi(2)
            })
        };
        let mut found: Vec<u32> = Vec::new();
        for &j in &g.kept {
            if j == i {
                continue;
            }
            let (lo, hi) = (i.min(j), i.max(j));
            for kind in 0..4u8 {
                let Some((p_lo, p_hi)) = bitangent(g.discs[lo as usize], g.discs[hi as usize], kind) else { continue };
                let (mine, theirs) = if i == lo { (p_lo, p_hi) } else { (p_hi, p_lo) };
                if !on_free_boundary(mine, j) || !g.point_free(theirs, [lo, hi]) || !self.free(p_lo, p_hi, [lo, hi]) {
                    continue;
                }
                let (key_lo, key_hi) = ((lo, hi, kind * 2), (lo, hi, kind * 2 + 1));
                let id_lo = self.node(key_lo, p_lo, lo, NO_DISC);
                let id_hi = self.node(key_hi, p_hi, hi, id_lo);
                self.nodes[id_lo as usize].partner = id_hi;
                found.push(if i == lo { id_lo } else { id_hi });
            }
        }
        for (p, endpoint, marker) in [(self.start, START, 0x8000_0000u32), (self.goal, GOAL, 0x4000_0000u32)] {
            for side in 0..2 {
                if let Some(t) = self.endpoint_tangent(p, i, side) {
                    found.push(self.node((endpoint | marker, i, side), t, i, endpoint));
                }
            }
        }
        found.sort_by(|&a, &b| self.nodes[a as usize].angle.total_cmp(&self.nodes[b as usize].angle).then(a.cmp(&b)));
        found.dedup();
        // Covered arcs: the parts of this circle inside a neighbour, by their middle angles.
        let covered: Vec<Real> = near
            .iter()
            .map(|&k| {
                let o = g.discs[k as usize].centre;
                (o.y - me.centre.y).atan2(o.x - me.centre.x)
            })
            .collect();
        let angles: Vec<Real> = found.iter().map(|&id| self.nodes[id as usize].angle).collect();
        let n = found.len();
        let arc_free = (0..n)
            .map(|s| {
                let (a, b) = (angles[s], angles[(s + 1) % n]);
                let span = if n == 1 { TAU } else { ccw_sweep(a, b) };
                !covered.iter().any(|&m| ccw_sweep(a, m) < span)
            })
            .collect();
        Ring { nodes: found, arc_free }
    }

    fn path(&self) -> PlannedPath {
        let mut chain = vec![GOAL];
        while *chain.last().expect("non-empty") != START {
            chain.push(self.parent[*chain.last().expect("non-empty") as usize].0);
        }
        chain.reverse();
        let mut pieces = Vec::new();
        for w in chain.windows(2) {
            let (a, b) = (self.nodes[w[0] as usize], self.nodes[w[1] as usize]);
            let how = self.parent[w[1] as usize].1;
            if how == 0 {
                if a.pos != b.pos {
                    pieces.push(Piece::Segment { from: a.pos, to: b.pos });
                }
            } else {
                let disc = self.graph.discs[a.disc as usize];
                let sweep = if how > 0 { ccw_sweep(a.angle, b.angle) } else { -ccw_sweep(b.angle, a.angle) };
                pieces.push(Piece::Arc { centre: disc.centre, radius: disc.radius, start_angle: a.angle, sweep });
            }
        }
        let length = pieces.iter().map(Piece::length).sum();
        PlannedPath { pieces, length }
    }
}

/// The counter-clockwise angle from `a` to `b`, in [0, 2π).
fn ccw_sweep(a: Real, b: Real) -> Real {
    let s = (b - a).rem_euclid(TAU);
    if s >= TAU { 0.0 } else { s }
}
