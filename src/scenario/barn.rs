//! The BARN benchmark's static worlds (Perille, Truong, Xiao, Stone, "Benchmarking Metric
//! Ground Navigation", SSRR 2020): Gazebo SDF worlds of unit cylinders, imported as maps at our
//! robot's scale, and BARN's score.
//!
//! BARN is at Jackal scale. The importer scales the world by k = Rr / `robot_radius`, so that our
//! robot (body radius Rr) stands to the cylinders as a disc of `robot_radius` (default the
//! Jackal's half width, 0.215 m) stands to them at full size.

use crate::error::MapError;
use crate::math::{Pose, Real};
use crate::scenario::{Map, Obstacle, Point};
use serde::{Deserialize, Serialize};

/// BARN's start at full size: (−2.25, 3) facing +y.
pub const START: Pose = Pose::new(-2.25, 3.0, std::f64::consts::FRAC_PI_2);
/// BARN's goal at full size: (−2.25, 13).
pub const GOAL: (Real, Real) = (-2.25, 13.0);
/// The Jackal's half width \[m\]: the default robot radius of the import.
pub const JACKAL_HALF_WIDTH: Real = 0.215;

/// BARN's worlds are numbered 0 to 299.
pub const LAST_WORLD: usize = 299;

/// The longest optimal path accepted at full size \[m\]: BARN's arena is 4.5 m × 15 m (its
/// paths run 10 to 30 m); 10 km leaves room for any world of its kind.
pub const MAX_OPTIMAL_FULL_M: Real = 1e4;

/// What an imported map keeps of its BARN world (the map file's optional `barn` field). Its
/// bounds ([`BarnInfo::validate`]): `world` 0 to 299, `scale` 1e-6 to 1e4, `optimal_path_m`
/// from 10 m (BARN's straight start–goal line) to 10 km at full size, times `scale`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarnInfo {
    /// The world's number N (`world_N.world`).
    pub world: usize,
    /// The scale k applied to the world (map metres per BARN metre).
    #[serde(deserialize_with = "crate::math::positive_number")]
    pub scale: Real,
    /// BARN's optimal path length, scaled \[m\] (start → `path_N.npy` cells → goal).
    #[serde(deserialize_with = "crate::math::positive_number")]
    pub optimal_path_m: Real,
}

impl BarnInfo {
    /// `world` one of BARN's ([`LAST_WORLD`]), `scale` in [1e-6, 1e4], and `optimal_path_m`
    /// at full size (÷ `scale`) from BARN's straight start–goal distance, 10 m (less 1e-9 of
    /// it, for rounding), to [`MAX_OPTIMAL_FULL_M`]: BARN's metric divides by it and by the
    /// robot's top speed, and stays finite.
    ///
    /// # Errors
    /// [`MapError::BarnOutOfRange`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), MapError> {
        let check = |field, value: Real, min: Real, max: Real, why| {
            if value.is_finite() && (min..=max).contains(&value) {
                Ok(())
            } else {
                Err(MapError::BarnOutOfRange { field, value, min, max, why })
            }
        };
        check("barn.world", self.world as Real, 0.0, LAST_WORLD as Real, "BARN's 300 worlds")?;
        // NOTE: a robot a million times smaller to ten thousand times larger than the disc
        // that plays it in BARN; the scaled world stays within the maps' extent.
        check("barn.scale", self.scale, 1e-6, 1e4, "map metres per BARN metre")?;
        let straight = (GOAL.0 - START.x).hypot(GOAL.1 - START.y);
        let (min, max) = (straight * (1.0 - 1e-9) * self.scale, MAX_OPTIMAL_FULL_M * self.scale);
        check("barn.optimal_path_m", self.optimal_path_m, min, max, "10 m to 10 km at full size, times barn.scale")
    }
}

/// A BARN file the importer cannot use; names the file, the element and the problem.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {element}: {problem}")]
pub struct BarnError {
    /// The file.
    pub file: String,
    /// The element (or `line L, column C` for malformed XML).
    pub element: String,
    /// What is wrong.
    pub problem: String,
}

#[cfg(feature = "barn-import")]
fn error(file: &str, element: impl Into<String>, problem: impl Into<String>) -> BarnError {
    BarnError { file: file.to_owned(), element: element.into(), problem: problem.into() }
}

/// The cylinders of a BARN world at full size, as (x, y, radius): the `<pose>` of each
/// `unit_cylinder_*` model inside the world's `<state>`, the radius from the model's
/// definition (`<collision>` … `<cylinder><radius>`).
#[cfg(feature = "barn-import")]
pub fn cylinders(sdf: &str, file: &str) -> Result<Vec<(Real, Real, Real)>, BarnError> {
    let doc = roxmltree::Document::parse(sdf).map_err(|e| {
        let pos = e.pos();
        error(file, format!("line {}, column {}", pos.row, pos.col), format!("not XML: {e}"))
    })?;
    let world = doc.descendants().find(|n| n.has_tag_name("world")).ok_or_else(|| error(file, "<world>", "missing"))?;
    let is_cylinder = |n: &roxmltree::Node| {
        n.has_tag_name("model") && n.attribute("name").is_some_and(|m| m.starts_with("unit_cylinder"))
    };
    let mut radius_of = std::collections::HashMap::new();
    for model in world.children().filter(is_cylinder) {
        let name = model.attribute("name").unwrap_or_default();
        let radius = model
            .descendants()
            .find(|n| n.has_tag_name("collision"))
            .and_then(|c| c.descendants().find(|n| n.has_tag_name("radius")))
            .ok_or_else(|| error(file, format!("<model name='{name}'>"), "no <collision> cylinder <radius>"))?;
        let text = radius.text().unwrap_or_default().trim();
        let r: Real = text.parse().ok().filter(|r: &Real| r.is_finite() && *r > 0.0).ok_or_else(|| {
            error(file, format!("<model name='{name}'> <radius>"), format!("not a radius > 0: {text:?}"))
        })?;
        radius_of.insert(name, r);
    }
    let state = world.children().find(|n| n.has_tag_name("state")).ok_or_else(|| error(file, "<state>", "missing"))?;
    let mut out = Vec::new();
    for model in state.children().filter(is_cylinder) {
        let name = model.attribute("name").unwrap_or_default();
        let element = format!("<state> <model name='{name}'> <pose>");
        let pose = model.children().find(|n| n.has_tag_name("pose")).ok_or_else(|| error(file, &element, "missing"))?;
        let text = pose.text().unwrap_or_default();
        let values: Vec<Real> = text.split_whitespace().map_while(|v| v.parse().ok()).collect();
        let (Some(&x), Some(&y)) = (values.first(), values.get(1)) else {
            return Err(error(file, element, format!("expected `x y z roll pitch yaw`, found {:?}", text.trim())));
        };
        if !(x.is_finite() && y.is_finite()) {
            return Err(error(file, element, "not finite"));
        }
        let radius = *radius_of
            .get(name)
            .ok_or_else(|| error(file, format!("<model name='{name}'>"), "in <state> but not defined"))?;
        out.push((x, y, radius));
    }
    if out.is_empty() {
        return Err(error(file, "<state>", "no unit_cylinder models"));
    }
    Ok(out)
}

/// The cells of a BARN path file (`path_N.npy`: int64, shape (K, 2)).
#[cfg(feature = "barn-import")]
pub fn path_cells(npy: &[u8], file: &str) -> Result<Vec<(i64, i64)>, BarnError> {
    let bad = |problem: String| error(file, "npy", problem);
    let reader = npyz::NpyFile::new(npy).map_err(|e| bad(format!("not a .npy file: {e}")))?;
    let shape = reader.shape().to_vec();
    if shape.len() != 2 || shape[1] != 2 {
        return Err(bad(format!("expected shape (K, 2), found {shape:?}")));
    }
    let values: Vec<i64> = reader.into_vec().map_err(|e| bad(format!("expected int64 cells: {e}")))?;
    Ok(values.chunks_exact(2).map(|c| (c[0], c[1])).collect())
}

/// BARN's optimal path length at full size \[m\]: start → the cells (x = 0.15·i − 4.575,
/// y = 0.15·j + 5.075) → goal, segment by segment.
pub fn optimal_path_length(cells: &[(i64, i64)]) -> Real {
    let mut points = vec![(START.x, START.y)];
    points.extend(cells.iter().map(|&(i, j)| (0.15 * i as Real - 4.575, 0.15 * j as Real + 5.075)));
    points.push(GOAL);
    points.windows(2).map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1)).sum()
}

/// The map of BARN world `world` scaled by `scale`.
pub fn map(world: usize, cylinders: &[(Real, Real, Real)], scale: Real, optimal_full_m: Real) -> Map {
    Map {
        name: Some(format!("barn-{world}")),
        start: Pose::new(START.x * scale, START.y * scale, START.heading),
        target: Point { x: GOAL.0 * scale, y: GOAL.1 * scale },
        obstacles: cylinders.iter().map(|&(x, y, r)| Obstacle::new(x * scale, y * scale, r * scale)).collect(),
        barn: Some(BarnInfo { world, scale, optimal_path_m: optimal_full_m * scale }),
    }
}

/// BARN's metric of one run: success × OT / clip(AT, 2·OT, 8·OT), OT = optimal path /
/// `top_speed`, AT the time taken \[s\].
///
/// # Example
/// ```
/// // A 1.6 m optimal path at 0.3 m/s (OT ≈ 5.33 s) reached in 20 s: 5.33 / 20 ≈ 0.267.
/// let m = hybridnav::scenario::barn::metric(true, 20.0, 1.6, 0.3);
/// assert!((m - 1.6 / 0.3 / 20.0).abs() < 1e-12);
/// assert_eq!(hybridnav::scenario::barn::metric(false, 20.0, 1.6, 0.3), 0.0);
/// ```
pub fn metric(success: bool, time: Real, optimal_m: Real, top_speed: Real) -> Real {
    if !success {
        return 0.0;
    }
    let ot = optimal_m / top_speed;
    ot / time.clamp(2.0 * ot, 8.0 * ot)
}
