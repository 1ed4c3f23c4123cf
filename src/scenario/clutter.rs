//! Seeded random cluttered maps (`hybridnav gen`): the same seed gives the same map on every
//! machine and every version of the `rand` crate (ChaCha8 stream, our own float mapping).

use crate::math::{Pose, Real, Vec2};
use crate::scenario::Obstacle;
use crate::scenario::{Map, Point};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

/// How close obstacles may be.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Density {
    /// No two convergence circles overlap; start and target lie outside all of them (the
    /// paper's assumptions).
    #[default]
    Sparse,
    /// Only the obstacle bodies are kept apart: convergence circles may overlap and the target
    /// may lie inside one.
    Dense,
}

impl Density {
    /// `"sparse"` or `"dense"`.
    pub fn label(self) -> &'static str {
        match self {
            Density::Sparse => "sparse",
            Density::Dense => "dense",
        }
    }
}

/// What to generate. Defaults: 1 m × 1 m, 20 obstacles of radius 0.01–0.04 m.
#[derive(Debug, Clone, PartialEq)]
pub struct ClutterSpec {
    /// Obstacle count N.
    pub obstacles: usize,
    /// Sparse or dense.
    pub density: Density,
    /// Side of the square area \[m\].
    pub side: Real,
    /// Smallest obstacle radius \[m\].
    pub min_radius: Real,
    /// Largest obstacle radius \[m\].
    pub max_radius: Real,
    /// Robot body radius Rr \[m\].
    pub body_radius: Real,
    /// Safety margin δ \[m\] (Rc = Rr + Ro + δ).
    pub safety_margin: Real,
}

impl ClutterSpec {
    /// The default scene for `obstacles` and `density` for a robot of body radius Rr
    /// `body_radius` and safety margin δ `safety_margin` \[m\].
    pub fn new(obstacles: usize, density: Density, body_radius: Real, safety_margin: Real) -> Self {
        Self { obstacles, density, side: 1.0, min_radius: 0.01, max_radius: 0.04, body_radius, safety_margin }
    }
}

/// The area could not hold the obstacles under the density's rule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("could place only {placed} of {wanted} {density} obstacles (seed {seed}): the area is too crowded")]
pub struct CrowdedError {
    /// Obstacles placed.
    pub placed: usize,
    /// Obstacles asked for.
    pub wanted: usize,
    /// `sparse` or `dense`.
    pub density: &'static str,
    /// The seed.
    pub seed: u64,
}

/// Uniform in [0, 1) from the top 53 bits (independent of the `rand` crate's mapping).
fn unit(rng: &mut ChaCha8Rng) -> Real {
    (rng.next_u64() >> 11) as Real * (1.0 / (1u64 << 53) as Real)
}

fn uniform(rng: &mut ChaCha8Rng, lo: Real, hi: Real) -> Real {
    lo + (hi - lo) * unit(rng)
}

/// Attempts per obstacle before the area is declared crowded.
const ATTEMPTS_PER_OBSTACLE: usize = 2_000;

/// Consecutive rejected candidates after which the area is declared crowded.
const CONSECUTIVE_REJECTIONS: usize = 50_000;

/// Densest packing of equal discs in the plane, π/(2√3).
const PACKING_DENSITY: Real = 0.9069;

impl ClutterSpec {
    /// An upper bound on the obstacles the area can hold under the density's rule: discs of
    /// the smallest kept-apart radius packed at the densest possible packing.
    pub fn capacity(&self) -> usize {
        let apart = match self.density {
            Density::Sparse => self.min_radius + self.body_radius + self.safety_margin,
            Density::Dense => self.min_radius,
        };
        let side = self.side + 2.0 * apart;
        let bound = PACKING_DENSITY * side * side / (std::f64::consts::PI * apart * apart);
        if bound.is_finite() { bound.min(usize::MAX as Real / 2.0) as usize } else { usize::MAX / 2 }
    }
}

/// Generates the map of `seed`: start near (0.1, 0.1)·side with a random heading, target near
/// (0.9, 0.9)·side, obstacles placed by rejection sampling under the density's rule.
///
/// # Errors
/// [`CrowdedError`] when the area cannot hold the obstacles under the density's rule.
pub fn generate(seed: u64, spec: &ClutterSpec) -> Result<Map, CrowdedError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let s = spec.side;
    let start = Pose::new(
        uniform(&mut rng, 0.05, 0.15) * s,
        uniform(&mut rng, 0.05, 0.15) * s,
        uniform(&mut rng, -1.0, 1.0) * std::f64::consts::PI,
    );
    let target = Point { x: uniform(&mut rng, 0.85, 0.95) * s, y: uniform(&mut rng, 0.85, 0.95) * s };
    let (p_start, p_target) = (start.position(), target.to_vec());
    let (rr, delta) = (spec.body_radius, spec.safety_margin);
    let crowded = |placed: usize| CrowdedError { placed, wanted: spec.obstacles, density: spec.density.label(), seed };
    if spec.obstacles > spec.capacity() {
        return Err(crowded(0));
    }
    let mut obstacles: Vec<Obstacle> = Vec::with_capacity(spec.obstacles);
    let (mut attempts, mut rejected) = (0usize, 0usize);
    while obstacles.len() < spec.obstacles {
        attempts += 1;
        if attempts > ATTEMPTS_PER_OBSTACLE.saturating_mul(spec.obstacles.max(1)) || rejected > CONSECUTIVE_REJECTIONS {
            return Err(crowded(obstacles.len()));
        }
        let radius = uniform(&mut rng, spec.min_radius, spec.max_radius);
        let centre = Vec2::new(uniform(&mut rng, 0.0, s), uniform(&mut rng, 0.0, s));
        let candidate = Obstacle::new(centre.x, centre.y, radius);
        if fits(&candidate, &obstacles, p_start, p_target, rr, delta, spec.density) {
            obstacles.push(candidate);
            rejected = 0;
        } else {
            rejected += 1;
        }
    }
    Ok(Map { name: Some(format!("clutter-{}-{}", spec.density.label(), seed)), start, target, obstacles, barn: None })
}

fn fits(o: &Obstacle, placed: &[Obstacle], start: Vec2, target: Vec2, rr: Real, delta: Real, density: Density) -> bool {
    let rc = o.convergence_radius(rr, delta);
    let to_start = (start - o.centre()).norm();
    let to_target = (target - o.centre()).norm();
    match density {
        Density::Sparse => {
            to_start > rc + rr
                && to_target > rc
                && placed.iter().all(|p| (p.centre() - o.centre()).norm() > rc + p.convergence_radius(rr, delta))
        }
        Density::Dense => {
            // NOTE: the start keeps δ of clearance so that the first step is not a contact,
            // and the target stays outside the body so that it can be reached.
            to_start > rr + o.radius + delta
                && to_target > o.radius + rr
                && placed.iter().all(|p| (p.centre() - o.centre()).norm() > o.radius + p.radius)
        }
    }
}
