//! A planned path as the controller follows it: a polyline (arcs sampled finely) with its
//! arc length, the robot's progress along it, and the carrot a look-ahead ahead.

use super::tangent_graph::PlannedPath;
use crate::math::{Real, Vec2, closest_on_segment};

/// Largest angle between samples of an arc \[rad\]: the chord strays at most R·(1 − cos 0.1),
/// 0.5 % of the radius, inside the arc (so towards its disc by at most that).
const ARC_STEP: Real = 0.2;

/// See the module doc. Lookups allocate nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct Polyline {
    points: Vec<Vec2>,
    /// Arc length at each point.
    along: Vec<Real>,
}

impl Polyline {
    /// The polyline of `path`.
    pub fn new(path: &PlannedPath, start: Vec2) -> Self {
        let mut points = vec![start];
        for piece in &path.pieces {
            let samples = match *piece {
                super::Piece::Segment { .. } => 1,
                super::Piece::Arc { sweep, .. } => (sweep.abs() / ARC_STEP).ceil().max(1.0) as usize,
            };
            for k in 1..=samples {
                points.push(piece.point_at(k as Real / samples as Real));
            }
        }
        let mut along = vec![0.0; points.len()];
        for k in 1..points.len() {
            along[k] = along[k - 1] + (points[k] - points[k - 1]).norm();
        }
        Self { points, along }
    }

    /// Total length \[m\].
    pub fn length(&self) -> Real {
        *self.along.last().expect("a polyline has its start")
    }

    /// The vertices.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// The point at arc length `s` (clamped to the ends).
    pub fn point_at(&self, s: Real) -> Vec2 {
        let k = self.along.partition_point(|&a| a <= s);
        if k == 0 {
            return self.points[0];
        }
        if k >= self.points.len() {
            return *self.points.last().expect("non-empty");
        }
        let (a, b) = (self.along[k - 1], self.along[k]);
        let t = if b > a { (s - a) / (b - a) } else { 0.0 };
        self.points[k - 1] + (self.points[k] - self.points[k - 1]) * t
    }

    /// The arc length of the point nearest `p` among those with arc length in `[from, to]`,
    /// and its distance from `p`.
    pub fn project(&self, p: Vec2, from: Real, to: Real) -> (Real, Real) {
        let first = self.along.partition_point(|&a| a <= from).saturating_sub(1);
        let mut best = (from, (self.point_at(from) - p).norm());
        for k in first..self.points.len().saturating_sub(1) {
            if self.along[k] > to {
                break;
            }
            let t = closest_on_segment(self.points[k], self.points[k + 1], p);
            let s = (self.along[k] + t * (self.along[k + 1] - self.along[k])).clamp(from, to);
            let distance = (self.point_at(s) - p).norm();
            if distance < best.1 {
                best = (s, distance);
            }
        }
        best
    }
}
