//! Map files: schema, loading and validation (RON, SI units).
//!
//! ```text
//! (
//!     name: "paper-fig13",                               // optional
//!     start: (x: 0.0, y: 0.0, heading: 0.7853981633974483),
//!     target: (x: 0.20, y: 0.20),
//!     obstacles: [ (x: 0.10, y: 0.105, radius: 0.02) ],
//! )
//! ```

use crate::error::{LoadError, MapError, parse_ron, read_text};
use crate::math::{Pose, Real, Vec2};
use crate::scenario::Obstacle;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The most obstacles a map may hold.
pub const MAX_OBSTACLES: usize = 1_000_000;

/// The largest |coordinate| and radius a map may use \[m\]: far beyond any robot arena, and
/// small enough that distances stay exact in f64.
pub const MAX_EXTENT: Real = 1e6;

/// A target point \[m\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Point {
    /// x \[m\].
    #[serde(deserialize_with = "crate::math::finite_number")]
    pub x: Real,
    /// y \[m\].
    #[serde(deserialize_with = "crate::math::finite_number")]
    pub y: Real,
}

impl Point {
    /// As a vector.
    pub fn to_vec(self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }
}

/// One navigation scene: start pose, target, circular obstacles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Map")]
pub struct Map {
    /// Optional name shown in reports.
    #[serde(default, skip_serializing_if = "Option::is_none", serialize_with = "name_as_plain_string")]
    pub name: Option<String>,
    /// Start pose.
    pub start: Pose,
    /// Target position.
    pub target: Point,
    /// Obstacles.
    pub obstacles: Vec<Obstacle>,
    /// For a map imported from BARN: its world, scale and optimal path (`hybridnav import barn`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub barn: Option<crate::scenario::barn::BarnInfo>,
}

/// Writes `name: "…"` rather than RON's `name: Some("…")`, so written maps read as the schema.
fn name_as_plain_string<S: serde::Serializer>(name: &Option<String>, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_str(name.as_deref().unwrap_or_default())
}

/// A finite value with |value| ≤ [`MAX_EXTENT`].
fn check_extent(field: &'static str, index: Option<usize>, value: Real) -> Result<(), MapError> {
    if value.is_finite() && value.abs() <= MAX_EXTENT {
        Ok(())
    } else {
        Err(MapError::OutOfRange { field, index, value })
    }
}

impl Map {
    /// Checks what parsing cannot (and, for maps built in code, what it can): every number
    /// finite and within ±[`MAX_EXTENT`], radii > 0, the `barn` block within its bounds
    /// ([`crate::scenario::barn::BarnInfo::validate`]), the robot's body (radius `body_radius`)
    /// at the start and the target point outside every obstacle, the obstacle count bounded.
    pub fn validate(&self, body_radius: Real) -> Result<(), MapError> {
        if self.obstacles.len() > MAX_OBSTACLES {
            return Err(MapError::TooManyObstacles { count: self.obstacles.len(), max: MAX_OBSTACLES });
        }
        let start = self.start.position();
        let target = self.target.to_vec();
        let values = [
            ("start.x", self.start.x),
            ("start.y", self.start.y),
            ("start.heading", self.start.heading),
            ("target.x", target.x),
            ("target.y", target.y),
        ];
        for (field, value) in values {
            check_extent(field, None, value)?;
        }
        for (index, o) in self.obstacles.iter().enumerate() {
            for (field, value) in [("x", o.x), ("y", o.y), ("radius", o.radius)] {
                check_extent(field, Some(index), value)?;
            }
            if o.radius <= 0.0 {
                return Err(MapError::OutOfRange { field: "radius", index: Some(index), value: o.radius });
            }
        }
        if let Some(barn) = &self.barn {
            barn.validate()?;
        }
        for (index, o) in self.obstacles.iter().enumerate() {
            let (ox, oy, radius) = (o.x, o.y, o.radius);
            if (start - o.centre()).norm() <= body_radius + o.radius {
                return Err(MapError::StartInsideObstacle { x: start.x, y: start.y, index, ox, oy, radius });
            }
            if (target - o.centre()).norm() <= o.radius {
                return Err(MapError::TargetInsideObstacle { x: target.x, y: target.y, index, ox, oy, radius });
            }
        }
        Ok(())
    }

    /// Parses RON text (`origin` names the file in messages) and validates it. A text with
    /// more `radius` keys than [`MAX_OBSTACLES`] is refused before it is parsed.
    ///
    /// # Errors
    /// [`LoadError`] naming `origin`, the line and column where RON gives them, the field path
    /// (`obstacles[0].radius`) and the problem: malformed RON, an unknown field, a value out of
    /// range, or an impossible map (start or target inside an obstacle).
    pub fn from_ron_str(text: &str, origin: &str, body_radius: Real) -> Result<Self, LoadError> {
        let count = text.matches("radius").count();
        if count > MAX_OBSTACLES {
            let problem = MapError::TooManyObstacles { count, max: MAX_OBSTACLES };
            return Err(LoadError::Map { origin: origin.to_owned(), problem });
        }
        let map: Map = parse_ron(text, origin)?;
        map.validate(body_radius).map_err(|problem| LoadError::Map { origin: origin.to_owned(), problem })?;
        Ok(map)
    }

    /// Reads and validates a map file.
    ///
    /// # Errors
    /// As [`Map::from_ron_str`], and [`LoadError::Io`] when the file cannot be read.
    pub fn load(path: &Path, body_radius: Real) -> Result<Self, LoadError> {
        let text = read_text(path)?;
        Self::from_ron_str(&text, &path.display().to_string(), body_radius)
    }

    /// The map as pretty RON, in the schema above.
    pub fn to_ron_string(&self) -> Result<String, ron::Error> {
        let pretty = ron::ser::PrettyConfig::default().depth_limit(2).struct_names(false);
        ron::ser::to_string_pretty(self, pretty)
    }

    /// The name, or `fallback` when the map has none.
    pub fn display_name<'a>(&'a self, fallback: &'a str) -> &'a str {
        self.name.as_deref().unwrap_or(fallback)
    }
}
