//! Where a map sits in a rapier world: its *region*, so that many maps can share one world
//! (SPEC §6) and every map gives the same bits wherever it sits.
//!
//! Floats in one binade [2^k, 2^(k+1)) form a fixed grid, and rounding to it commutes with a
//! shift by a whole number of metres. Every region lies in the square
//! [[`FRAME_MIN`], 2·[`FRAME_MIN`]) on both axes, and every offset is a whole number of
//! metres, so rapier's positions, contacts and integration round identically in every region:
//! a map's run depends only on the map, never on its region, on the regions beside it or on
//! how many share the world (tested bit for bit). Positions carry 2⁻⁴⁰ m ≈ 10⁻¹² m there.
//!
//! A region holds the map's obstacles and everything the robot can reach from its start in
//! the time limit at twice the wheel limit, with a metre to spare, so no collider of one
//! region can meet one of another; a robot that still leaves its region (a disturbance beyond
//! that speed) is handed back to run alone ([`crate::sim::world_batch`]). A map bigger than
//! the frame allows gets the whole frame, alone.

use crate::math::{Real, Vec2};
use crate::scenario::Obstacle;
use crate::sim::SimParams;

/// The low corner of the shared frame on both axes \[m\]: 2¹².
pub const FRAME_MIN: Real = 4096.0;

/// A square grid of equal regions over the frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Regions {
    side: Real,
    per_row: usize,
}

/// The square a map needs: its obstacles' bounding box with the start's reach, as
/// (centre, side) in map coordinates.
fn footprint(start: Vec2, obstacles: &[Obstacle], config: &SimParams) -> (Vec2, Real) {
    let reach = 2.0 * config.robot.wheel_speed_max * config.episode.time_limit + 1.0;
    let (mut lo, mut hi) = (start - Vec2::repeat(reach), start + Vec2::repeat(reach));
    for o in obstacles {
        lo = lo.inf(&(o.centre() - Vec2::repeat(o.radius)));
        hi = hi.sup(&(o.centre() + Vec2::repeat(o.radius)));
    }
    (0.5 * (lo + hi), (hi - lo).max())
}

impl Regions {
    /// Regions big enough for every map of `maps` (start and obstacles), as many as fit the
    /// frame; one region (the whole frame) when a map is bigger than the frame allows.
    pub fn for_maps<'a, 'c>(
        maps: impl IntoIterator<Item = (Vec2, &'a [Obstacle])>,
        config: impl Into<SimParams<'c>>,
    ) -> Self {
        let config: SimParams = config.into();
        // NOTE: 2 m more than the footprint: offsets are rounded to whole metres, so a map
        // keeps at least half a metre from its region's edge.
        let need = maps.into_iter().map(|(s, o)| footprint(s, o, &config).1).fold(1.0, Real::max) + 2.0;
        let side = (need.ceil() as u64).checked_next_power_of_two().map_or(FRAME_MIN, |s| s as Real).min(FRAME_MIN);
        Self { side, per_row: (FRAME_MIN / side) as usize }
    }

    /// How many regions the frame holds.
    pub fn capacity(&self) -> usize {
        self.per_row * self.per_row
    }

    /// The offset (world = map + offset, whole metres) that centres a map in region `slot`
    /// (< [`Regions::capacity`]).
    pub fn offset<'c>(
        &self,
        slot: usize,
        start: Vec2,
        obstacles: &[Obstacle],
        config: impl Into<SimParams<'c>>,
    ) -> Vec2 {
        let config: SimParams = config.into();
        let (centre, _) = footprint(start, obstacles, &config);
        (self.corner(slot) + Vec2::repeat(0.5 * self.side) - centre).map(Real::round)
    }

    /// Region `slot` less `margin` at its edges: the box a point must lie in to be held.
    pub fn interior(&self, slot: usize, margin: Real) -> Interior {
        Interior {
            lo: self.corner(slot) + Vec2::repeat(margin),
            hi: self.corner(slot) + Vec2::repeat(self.side - margin),
        }
    }

    fn corner(&self, slot: usize) -> Vec2 {
        debug_assert!(slot < self.capacity(), "region {slot} of {}", self.capacity());
        let (i, j) = ((slot % self.per_row) as Real, (slot / self.per_row % self.per_row) as Real);
        Vec2::new(FRAME_MIN + self.side * i, FRAME_MIN + self.side * j)
    }
}

/// A region less a margin ([`Regions::interior`]), kept by a robot's slot so that the check
/// after each step is four comparisons (finding a region's corner divides twice).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interior {
    lo: Vec2,
    hi: Vec2,
}

impl Interior {
    /// Whether the world point `p` lies inside.
    #[inline]
    pub fn holds(&self, p: Vec2) -> bool {
        p.x >= self.lo.x && p.y >= self.lo.y && p.x <= self.hi.x && p.y <= self.hi.y
    }
}
