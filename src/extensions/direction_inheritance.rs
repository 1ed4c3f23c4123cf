//! Direction inheritance inside a cluster of overlapping convergence circles.
//!
//! NOTE: eq. (9) picks a direction per obstacle; in a cluster the robot then swings between
//! two circles (SPEC §3's ping-pong). A new avoidance around the cluster of the last one keeps
//! that direction, so the robot follows the cluster's outer boundary. The latch lasts while
//! avoidance goes on, and is cleared when the robot returns to attraction: a later encounter
//! with the same cluster applies eq. (9) afresh. Measured effect: see the ablation table in
//! docs/extensions.md. Off: `extensions.inherit_direction.enabled: false`.

use crate::paper::limit_cycle::Direction;
use serde::{Deserialize, Serialize};

/// Switch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InheritDirection {
    /// On in the `hybridnav` preset, off in `paper`.
    pub enabled: bool,
}

impl Default for InheritDirection {
    fn default() -> Self {
        Self { enabled: true }
    }
}

/// The direction latched for a cluster during one spell of avoidance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ClusterLatch {
    latched: Option<(u32, Direction)>,
}

impl ClusterLatch {
    /// The direction for a new avoidance in `cluster`: the latched one when the latch holds
    /// that cluster and inheritance is on, else `eq9` (the paper's choice).
    pub fn direction(&self, inherit: &InheritDirection, cluster: u32, eq9: Direction) -> Direction {
        match self.latched {
            Some((c, d)) if inherit.enabled && c == cluster => d,
            _ => eq9,
        }
    }

    /// Remembers `direction` for `cluster`.
    pub fn remember(&mut self, cluster: u32, direction: Direction) {
        self.latched = Some((cluster, direction));
    }

    /// Forgets the latch (avoidance ended, or a new episode).
    pub fn clear(&mut self) {
        self.latched = None;
    }

    /// The latched cluster and direction.
    pub fn get(&self) -> Option<(u32, Direction)> {
        self.latched
    }
}
