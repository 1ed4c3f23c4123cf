//! The controllers a run can name, and how each is built from a configuration.

use crate::baselines::dwa::Dwa;
use crate::config::Config;
use crate::controller::{FuzzyOnly, HybridController};
use crate::interface::Controller;
use serde::{Deserialize, Serialize};

/// Which controller drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ControllerKind {
    /// Fuzzy attraction plus limit-cycle avoidance (the paper): [`HybridController`].
    #[default]
    Hybrid,
    /// The attraction controller alone, blind to obstacles (the ablation): [`FuzzyOnly`].
    Fuzzy,
    /// The Dynamic Window Approach baseline: [`Dwa`].
    Dwa,
}

impl ControllerKind {
    /// `"hybrid"`, `"fuzzy"` or `"dwa"`.
    pub fn label(self) -> &'static str {
        match self {
            ControllerKind::Hybrid => "hybrid",
            ControllerKind::Fuzzy => "fuzzy",
            ControllerKind::Dwa => "dwa",
        }
    }

    /// The controller of this kind for a validated `config`.
    ///
    /// # Example
    /// ```
    /// use hybridnav::prelude::*;
    /// let config = Config::default();
    /// let mut dwa = ControllerKind::Dwa.build(&config);
    /// let out = dwa.step(Pose::new(0.0, 0.0, 0.0), Vec2::new(1.0, 0.0), &ObstacleSet::new(&[], &config), 0.01);
    /// assert!(out.wheels.right > 0.0, "DWA drives off towards a free target");
    /// ```
    pub fn build(self, config: &Config) -> Box<dyn Controller + Send> {
        match self {
            ControllerKind::Hybrid => Box::new(HybridController::new(config)),
            ControllerKind::Fuzzy => Box::new(FuzzyOnly::new(config)),
            ControllerKind::Dwa => Box::new(Dwa::new(config)),
        }
    }
}
