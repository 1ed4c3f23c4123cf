//! Scalar, vector and pose types, angle wrapping, numeric checks for parameters, and the one
//! place where the controller's nalgebra types meet rapier/parry's glam types.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize};

/// The scalar type of the whole crate (rapier2d-f64 and parry2d-f64 use the same).
pub type Real = f64;

/// A 2-D vector or point in the world frame \[m\].
pub type Vec2 = nalgebra::Vector2<Real>;

/// Wraps an angle to (−π, π] (SPEC: all angles are wrapped to this interval).
///
/// # Example
/// ```
/// use hybridnav::math::wrap_angle;
/// use std::f64::consts::PI;
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// assert_eq!(wrap_angle(-PI), PI);
/// ```
#[inline]
pub fn wrap_angle(angle: Real) -> Real {
    use std::f64::consts::{PI, TAU};
    if angle > -PI && angle <= PI {
        return angle;
    }
    let wrapped = (angle + PI).rem_euclid(TAU) - PI;
    if wrapped <= -PI { wrapped + TAU } else { wrapped }
}

/// atan2(y, x) \[rad\], from the `libm` crate (musl's, in Rust) rather than the platform's C
/// library: a quarter cheaper than glibc's, and the same bits on every platform.
#[inline]
pub fn atan2(y: Real, x: Real) -> Real {
    libm::atan2(y, x)
}

/// atan(x) \[rad\], from the `libm` crate (see [`atan2`]).
#[inline]
pub fn atan(x: Real) -> Real {
    libm::atan(x)
}

/// `v` in the frame of the heading h = (cos α, sin α): (h · v, h × v), its components along
/// and across the heading (the rotation by −α).
#[inline]
pub fn in_heading_frame((sin, cos): (Real, Real), v: Vec2) -> Vec2 {
    Vec2::new(cos * v.x + sin * v.y, cos * v.y - sin * v.x)
}

/// The direction of `v` \[rad\], in (−π, π] as [`wrap_angle`] gives angles.
#[inline]
pub fn angle_of(v: Vec2) -> Real {
    let angle = atan2(v.y, v.x);
    // atan2 gives −π for a −0 numerator; wrap_angle's interval ends at +π.
    if angle == -std::f64::consts::PI { std::f64::consts::PI } else { angle }
}

/// The angle from the heading (sin α, cos α) to the direction of `v`, in (−π, π]:
/// wrap(atan2(vy, vx) − α), as atan2(h × v, h · v) with neither angle formed.
///
/// # Example
/// ```
/// use hybridnav::math::{angle_from, Vec2};
/// let a: f64 = 0.3;
/// let phi = angle_from(a.sin_cos(), Vec2::new(0.0, 2.0));
/// assert!((phi - (std::f64::consts::FRAC_PI_2 - 0.3)).abs() < 1e-15);
/// ```
#[inline]
pub fn angle_from(heading_trig: (Real, Real), v: Vec2) -> Real {
    angle_of(in_heading_frame(heading_trig, v))
}

/// Robot pose p = (x, y, α) of eq. (1): position \[m\] and heading α \[rad\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// x \[m\].
    #[serde(deserialize_with = "finite_number")]
    pub x: Real,
    /// y \[m\].
    #[serde(deserialize_with = "finite_number")]
    pub y: Real,
    /// Heading α \[rad\], counter-clockwise from the world X axis.
    #[serde(deserialize_with = "finite_number")]
    pub heading: Real,
}

impl Pose {
    /// A pose from its three coordinates.
    pub const fn new(x: Real, y: Real, heading: Real) -> Self {
        Self { x, y, heading }
    }

    /// The position (x, y).
    #[inline]
    pub fn position(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    /// Whether all three coordinates are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.heading.is_finite()
    }
}

/// The closest point of segment [p0, p1] to `c`, as the parameter s ∈ [0, 1].
#[inline]
pub fn closest_on_segment(p0: Vec2, p1: Vec2, c: Vec2) -> Real {
    let d = p1 - p0;
    let len2 = d.norm_squared();
    if len2 == 0.0 { 0.0 } else { ((c - p0).dot(&d) / len2).clamp(0.0, 1.0) }
}

/// A margin \[m\] above the rounding error of a distance computed from coordinates and radii
/// of magnitude up to `scale` \[m\] (about 45 ulps of `scale`, and 1e-12 m): what a bound
/// that must hold bit for bit (the watches, the certificate's nearest obstacle) gives away.
#[inline]
pub fn rounding_allowance(scale: Real) -> Real {
    1e-12 + 1e-14 * scale
}

/// The sum |x| + |y| of the coordinates of `p` (an upper bound of its norm, without a square
/// root).
#[inline]
pub fn l1_norm(p: Vec2) -> Real {
    p.x.abs() + p.y.abs()
}

/// The distance from `c` to the segment [p0, p1].
#[inline]
pub fn distance_to_segment(c: Vec2, p0: Vec2, p1: Vec2) -> Real {
    (p0 + (p1 - p0) * closest_on_segment(p0, p1, c) - c).norm()
}

/// For each item, the index of its first exact copy: the lowest index whose key has the same
/// bits (its own index when it has no copy before it). Items with the same bits give the same
/// results to every computation, so a nearest-or-deepest query whose ties go to the lower index
/// needs only the first copies. −0.0 and 0.0 count as different.
pub fn first_copies<const N: usize>(keys: impl IntoIterator<Item = [Real; N]>) -> Vec<u32> {
    let mut seen = rustc_hash::FxHashMap::<[u64; N], u32>::default();
    keys.into_iter().enumerate().map(|(i, key)| *seen.entry(key.map(Real::to_bits)).or_insert(i as u32)).collect()
}

/// The indices whose item is its own first copy (see [`first_copies`]), increasing.
pub fn distinct_of(first: &[u32]) -> Vec<u32> {
    (0..first.len() as u32).filter(|&i| first[i as usize] == i).collect()
}

/// Cross product z-component a × b.
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> Real {
    a.x * b.y - a.y * b.x
}

/// The glam boundary: every conversion between the controller's nalgebra vectors and
/// rapier/parry's glam vectors goes through these two functions.
pub mod glam_boundary {
    use super::Vec2;
    use rapier2d_f64::math::Vector as GlamVec2;

    /// nalgebra → glam.
    #[inline]
    pub fn to_glam(v: Vec2) -> GlamVec2 {
        GlamVec2::new(v.x, v.y)
    }

    /// glam → nalgebra.
    #[inline]
    pub fn from_glam(v: GlamVec2) -> Vec2 {
        Vec2::new(v.x, v.y)
    }
}

/// A parameter value the controller cannot use; every variant names the field by its dotted
/// path in the config file.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ParamError {
    /// A value that must be a finite positive number.
    #[error("{field} must be finite and > 0 (got {value:?})")]
    NotPositive {
        /// Dotted field path.
        field: &'static str,
        /// The rejected value.
        value: Real,
    },
    /// A value that must be finite.
    #[error("{field} must be finite (got {value:?})")]
    NotFinite {
        /// Dotted field path.
        field: &'static str,
        /// The rejected value.
        value: Real,
    },
    /// A value that must not be negative.
    #[error("{field} must be >= 0 (got {value:?})")]
    Negative {
        /// Dotted field path.
        field: &'static str,
        /// The rejected value.
        value: Real,
    },
    /// A value outside the range the tool accepts.
    #[error("{field} must lie in [{min:?}, {max:?}] (got {value:?})")]
    OutOfRange {
        /// Dotted field path.
        field: &'static str,
        /// The rejected value.
        value: Real,
        /// Smallest accepted.
        min: Real,
        /// Largest accepted.
        max: Real,
    },
    /// Membership centres that do not span a domain.
    #[error("{field} must be strictly increasing (the domain is empty or inverted)")]
    EmptyDomain {
        /// Dotted field path.
        field: &'static str,
    },
    /// A period that must be a whole multiple (at least once) of a step.
    #[error("{field} must be a whole multiple of {step_field} (got {value:?} with a step of {step:?})")]
    NotMultiple {
        /// Dotted field path of the period.
        field: &'static str,
        /// The rejected period.
        value: Real,
        /// Dotted field path of the step.
        step_field: &'static str,
        /// The step.
        step: Real,
    },
    /// Values that are fine alone but not together.
    #[error("{0}")]
    Inconsistent(&'static str),
}

/// `Ok` when `value` is finite and > 0.
pub fn check_positive(field: &'static str, value: Real) -> Result<(), ParamError> {
    if value.is_finite() && value > 0.0 { Ok(()) } else { Err(ParamError::NotPositive { field, value }) }
}

/// `Ok` when `value` is finite.
pub fn check_finite(field: &'static str, value: Real) -> Result<(), ParamError> {
    if value.is_finite() { Ok(()) } else { Err(ParamError::NotFinite { field, value }) }
}

/// `Ok` when `value` is finite and ≥ 0.
pub fn check_non_negative(field: &'static str, value: Real) -> Result<(), ParamError> {
    check_finite(field, value)?;
    if value >= 0.0 { Ok(()) } else { Err(ParamError::Negative { field, value }) }
}

/// `Ok` when `value` is finite and in [min, max].
pub fn check_range(field: &'static str, value: Real, min: Real, max: Real) -> Result<(), ParamError> {
    if value.is_finite() && (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(ParamError::OutOfRange { field, value, min, max })
    }
}

/// `Ok` when `value` is absent, or finite and in [min, max].
pub fn check_optional_range(field: &'static str, value: Option<Real>, min: Real, max: Real) -> Result<(), ParamError> {
    value.map_or(Ok(()), |value| check_range(field, value, min, max))
}

/// `Ok` when the count `value` is in [min, max].
pub fn check_count(field: &'static str, value: u64, min: u64, max: u64) -> Result<(), ParamError> {
    if (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(ParamError::OutOfRange { field, value: value as Real, min: min as Real, max: max as Real })
    }
}

/// `Ok` when `value` is k·`step` for a whole k ≥ 1, within a relative 1e-9 (so that 0.03 is
/// three steps of 0.01 although 0.03 / 0.01 is 2.9999999999999996 in f64).
pub fn check_multiple(
    field: &'static str,
    value: Real,
    step_field: &'static str,
    step: Real,
) -> Result<(), ParamError> {
    let k = (value / step).round();
    if k >= 1.0 && (value - k * step).abs() <= 1e-9 * value {
        Ok(())
    } else {
        Err(ParamError::NotMultiple { field, value, step_field, step })
    }
}

/// `Ok` when the values are finite and strictly increasing.
pub fn check_increasing<const N: usize>(field: &'static str, values: &[Real; N]) -> Result<(), ParamError> {
    for &v in values {
        check_finite(field, v)?;
    }
    if values.windows(2).all(|w| w[0] < w[1]) { Ok(()) } else { Err(ParamError::EmptyDomain { field }) }
}

/// serde: a number that must be finite (NaN and ±inf are refused where they stand).
pub fn finite_number<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Real, D::Error> {
    let value = Real::deserialize(deserializer)?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(D::Error::custom(format!("expected a finite number, found {value}")))
    }
}

/// serde: a radius, finite and > 0.
pub fn positive_number<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Real, D::Error> {
    let value = Real::deserialize(deserializer)?;
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(D::Error::custom(format!("radius must be a finite number > 0, found {value}")))
    }
}

/// serde for a quantity that may be +∞ (the clearance of a map without obstacles): written as
/// JSON `null` (JSON has no infinity) and read back from `null` as +∞, so a report reads back
/// what it wrote.
pub mod infinity_as_null {
    use super::Real;
    use serde::{Deserialize, Deserializer, Serializer};

    /// Writes a finite value as itself and any other as `null`.
    pub fn serialize<S: Serializer>(value: &Real, serializer: S) -> Result<S::Ok, S::Error> {
        if value.is_finite() { serializer.serialize_f64(*value) } else { serializer.serialize_none() }
    }

    /// Reads a number, or `null` as +∞.
    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Real, D::Error> {
        Ok(Option::<Real>::deserialize(deserializer)?.unwrap_or(Real::INFINITY))
    }
}
