//! What one control step returns: the wheel command, and what the hybrid controller was doing
//! (for reports, traces and the episode's mode counts).

use crate::math::Real;
use crate::paper::hybrid::Mode;
use crate::paper::limit_cycle::Direction;
use crate::paper::robot::WheelSpeeds;
use crate::paper::sliding_mode::TrackingError;

/// What one control step commanded, and why.
///
/// # Example
/// ```
/// use hybridnav::prelude::*;
/// let out = ControlOutput::new(WheelSpeeds { right: 0.1, left: 0.1 });
/// assert_eq!(out.diagnostics.mode, Mode::Attraction, "a plain command reads as attraction");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// Saturated wheel commands.
    pub wheels: WheelSpeeds,
    /// The hybrid controller's account of the step; [`Diagnostics::default`] for a
    /// controller without modes.
    pub diagnostics: Diagnostics,
}

impl ControlOutput {
    /// A command with no diagnostics (what a controller of one's own returns).
    pub fn new(wheels: WheelSpeeds) -> Self {
        Self { wheels, diagnostics: Diagnostics::default() }
    }
}

/// The hybrid controller's extras: the active behaviour and, during avoidance, the obstacle,
/// direction, tracking error and surfaces.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Diagnostics {
    /// The active behaviour (attraction for a controller without modes).
    pub mode: Mode,
    /// The obstacle being avoided.
    pub obstacle: Option<usize>,
    /// The latched direction on its limit cycle.
    pub direction: Option<Direction>,
    /// Tracking error to the virtual target, eq. (13), during avoidance.
    pub tracking: Option<TrackingError>,
    /// The sliding surfaces (s1, s2) of eq. (18) during avoidance, with the κ in use.
    pub surfaces: Option<(Real, Real)>,
}
