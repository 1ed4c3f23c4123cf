//! The hybrid architecture of Figure 2: action selection hands the wheels either to the
//! attraction controller (§4.1) or to limit-cycle avoidance tracked by sliding mode (§4.2).
//! The composition that runs, with our extensions switchable on top, is
//! `crate::controller::HybridController`.

use crate::paper::action_selection::Annoyance;

/// The behaviour active in one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mode {
    /// Attraction to the target (§4.1).
    #[default]
    Attraction,
    /// Obstacle avoidance on a limit cycle (§4.2).
    Avoidance,
}

impl Mode {
    /// Figure 2's switch: avoidance while some obstacle is annoying, attraction otherwise.
    pub fn of(selected: Option<Annoyance>) -> Self {
        if selected.is_some() { Mode::Avoidance } else { Mode::Attraction }
    }

    /// `"attraction"` or `"avoidance"`.
    pub fn label(self) -> &'static str {
        match self {
            Mode::Attraction => "attraction",
            Mode::Avoidance => "avoidance",
        }
    }
}
