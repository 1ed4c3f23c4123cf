//! Our additions to the paper's controller, one file each: what it changes, why (a `NOTE`),
//! its measured effect (the ablation table in docs/extensions.md) and its switch. The paper's
//! blocks in `crate::paper` know nothing of these; `crate::controller` composes both.
//!
//! Every extension has `enabled`; the `paper` preset turns all of them off
//! ([`Extensions::paper`]), the `hybridnav` preset ([`Extensions::default`]) all but
//! `keep_active`, which measured worse.

mod alignment_gate;
mod boundary_escape;
mod detection_margin;
mod dimensionless_surface;
mod direction_inheritance;
mod far_field_turning;
mod keep_active;
mod rc_shrink;
mod reversal;
mod safety_filter;
mod urgency;

pub use alignment_gate::{AlignmentGate, GateState};
pub use boundary_escape::{BoundaryEscape, FollowStep, Following};
pub use detection_margin::DetectionMargin;
pub use dimensionless_surface::DimensionlessSurface;
pub use direction_inheritance::{ClusterLatch, InheritDirection};
pub use far_field_turning::FarFieldTurning;
pub use keep_active::KeepActive;
pub use rc_shrink::RcShrink;
pub use reversal::{Progress, Reversal};
pub use safety_filter::{LagModel, SafetyFilter, SafetyFilterParams};
pub use urgency::{Urgency, closing, depth, urgent_depth};

use crate::math::ParamError;
use serde::{Deserialize, Serialize};

/// Every extension's switch and parameters (the config's `extensions` section).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Extensions {
    /// γ = arctan(κ·vr·ye) with κ = 1/(ω0·Rc²).
    pub dimensionless_surface: DimensionlessSurface,
    /// The virtual target waits while the robot faces away from it.
    pub alignment_gate: AlignmentGate,
    /// The distance input capped by the bearing beyond the L set.
    pub far_field_turning: FarFieldTurning,
    /// ξ of the `standard` rule.
    pub detection_margin: DetectionMargin,
    /// The active obstacle kept while annoying.
    pub keep_active: KeepActive,
    /// Obstacles the robot is inside and closing on are avoided.
    pub urgency: Urgency,
    /// Rc shrunk when the target lies inside it.
    pub rc_shrink: RcShrink,
    /// A new avoidance in the same cluster keeps the direction.
    pub inherit_direction: InheritDirection,
    /// The direction reversed after no progress.
    pub reversal: Reversal,
    /// The CBF speed limit.
    pub safety_filter: SafetyFilterParams,
    /// A stalled avoidance follows its cluster's boundary (Bug-style).
    pub boundary_escape: BoundaryEscape,
}

/// One extension, by name (the ablation's rows and `--without`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Extension {
    /// [`DimensionlessSurface`].
    DimensionlessSurface,
    /// [`AlignmentGate`].
    AlignmentGate,
    /// [`FarFieldTurning`].
    FarFieldTurning,
    /// [`DetectionMargin`].
    DetectionMargin,
    /// [`KeepActive`].
    KeepActive,
    /// [`Urgency`].
    Urgency,
    /// [`RcShrink`].
    RcShrink,
    /// [`InheritDirection`].
    InheritDirection,
    /// [`Reversal`].
    Reversal,
    /// [`SafetyFilterParams`].
    SafetyFilter,
    /// [`BoundaryEscape`].
    BoundaryEscape,
}

impl Extension {
    /// Every extension, in the order the ablation ladder adds them: the tracking changes
    /// first, then the attraction, then selection's open cases, the safety layer last.
    pub const ALL: [Extension; 11] = [
        Extension::DimensionlessSurface,
        Extension::AlignmentGate,
        Extension::FarFieldTurning,
        Extension::DetectionMargin,
        Extension::KeepActive,
        Extension::Urgency,
        Extension::RcShrink,
        Extension::InheritDirection,
        Extension::Reversal,
        Extension::BoundaryEscape,
        Extension::SafetyFilter,
    ];

    /// The config key, e.g. `safety_filter`.
    pub fn label(self) -> &'static str {
        match self {
            Extension::DimensionlessSurface => "dimensionless_surface",
            Extension::AlignmentGate => "alignment_gate",
            Extension::FarFieldTurning => "far_field_turning",
            Extension::DetectionMargin => "detection_margin",
            Extension::KeepActive => "keep_active",
            Extension::Urgency => "urgency",
            Extension::RcShrink => "rc_shrink",
            Extension::InheritDirection => "inherit_direction",
            Extension::Reversal => "reversal",
            Extension::SafetyFilter => "safety_filter",
            Extension::BoundaryEscape => "boundary_escape",
        }
    }
}

impl Extensions {
    /// The `paper` preset: every extension off (their parameters kept).
    pub fn paper() -> Self {
        let mut e = Self::default();
        for x in Extension::ALL {
            e.set_enabled(x, false);
        }
        e
    }

    /// Whether `x` is on.
    pub fn is_enabled(&self, x: Extension) -> bool {
        match x {
            Extension::DimensionlessSurface => self.dimensionless_surface.enabled,
            Extension::AlignmentGate => self.alignment_gate.enabled,
            Extension::FarFieldTurning => self.far_field_turning.enabled,
            Extension::DetectionMargin => self.detection_margin.enabled,
            Extension::KeepActive => self.keep_active.enabled,
            Extension::Urgency => self.urgency.enabled,
            Extension::RcShrink => self.rc_shrink.enabled,
            Extension::InheritDirection => self.inherit_direction.enabled,
            Extension::Reversal => self.reversal.enabled,
            Extension::SafetyFilter => self.safety_filter.enabled,
            Extension::BoundaryEscape => self.boundary_escape.enabled,
        }
    }

    /// Turns `x` on or off, keeping its parameters.
    pub fn set_enabled(&mut self, x: Extension, on: bool) {
        let slot = match x {
            Extension::DimensionlessSurface => &mut self.dimensionless_surface.enabled,
            Extension::AlignmentGate => &mut self.alignment_gate.enabled,
            Extension::FarFieldTurning => &mut self.far_field_turning.enabled,
            Extension::DetectionMargin => &mut self.detection_margin.enabled,
            Extension::KeepActive => &mut self.keep_active.enabled,
            Extension::Urgency => &mut self.urgency.enabled,
            Extension::RcShrink => &mut self.rc_shrink.enabled,
            Extension::InheritDirection => &mut self.inherit_direction.enabled,
            Extension::Reversal => &mut self.reversal.enabled,
            Extension::SafetyFilter => &mut self.safety_filter.enabled,
            Extension::BoundaryEscape => &mut self.boundary_escape.enabled,
        };
        *slot = on;
    }

    /// Every extension's parameters usable (switched off or not).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.far_field_turning.validate()?;
        self.detection_margin.validate()?;
        self.urgency.validate()?;
        self.rc_shrink.validate()?;
        self.reversal.validate()?;
        self.boundary_escape.validate()?;
        self.safety_filter.validate()
    }
}
