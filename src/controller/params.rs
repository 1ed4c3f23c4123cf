//! What the hybrid controller reads of the configuration: a borrowed view of its blocks.

use super::TrackingParams;
use crate::extensions::Extensions;
use crate::math::Real;
use crate::paper::action_selection::SelectionParams;
use crate::paper::fuzzy::FuzzyParams;
use crate::paper::limit_cycle::LimitCycleParams;
use crate::paper::robot::RobotParams;
use crate::paper::sliding_mode::SlidingModeParams;

/// The blocks the hybrid controller is built from; `&Config` converts into it.
#[derive(Debug, Clone, Copy)]
pub struct HybridParams<'a> {
    /// Robot geometry and wheel limits (SPEC §1).
    pub robot: &'a RobotParams,
    /// The fuzzy attraction controller (SPEC §2).
    pub fuzzy: &'a FuzzyParams,
    /// Action selection (SPEC §3).
    pub selection: &'a SelectionParams,
    /// The limit cycle (SPEC §4).
    pub limit_cycle: &'a LimitCycleParams,
    /// The sliding-mode path follower (SPEC §5).
    pub sliding_mode: &'a SlidingModeParams,
    /// Which path follower tracks the limit cycle.
    pub tracking: &'a TrackingParams,
    /// Our additions, each with its switch.
    pub extensions: &'a Extensions,
    /// The plant's actuator lag τ \[s\], which the safety filter accounts for unless its own
    /// `actuator_lag` says otherwise (0: none).
    pub actuator_lag: Real,
}
