//! The rule base of §4.1: linguistic output levels and Tables 1–2.

use serde::{Deserialize, Serialize};

/// Linguistic value of a rule consequent (Figure 7): zero, small, medium, large, very large.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Level {
    /// Zero.
    Z,
    /// Small.
    S,
    /// Medium.
    M,
    /// Large.
    L,
    /// Very large.
    VL,
}

impl Level {
    /// Index into the consequent value array (Z = 0 … VL = 4).
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// Number of distance sets (VS, S, M, L, VL).
pub const DISTANCE_SETS: usize = 5;
/// Number of angle sets (NL, NM, NS, Z, PS, PM, PL).
pub const ANGLE_SETS: usize = 7;

/// A 5×7 rule table: row = distance set, column = angle set.
pub type RuleTable = [[Level; ANGLE_SETS]; DISTANCE_SETS];

use Level::{L, M, S, VL, Z};

/// Table 1: consequents of the right wheel speed VR.
pub const TABLE_1_RIGHT: RuleTable = [
    [S, S, Z, Z, S, M, L],
    [M, S, S, S, M, L, VL],
    [L, M, S, M, L, VL, VL],
    [L, L, M, L, VL, VL, VL],
    [VL, VL, VL, VL, VL, VL, VL],
];

/// Table 2: consequents of the left wheel speed VL.
pub const TABLE_2_LEFT: RuleTable = [
    [L, M, S, Z, Z, S, S],
    [VL, L, M, S, S, S, M],
    [VL, VL, L, M, S, M, L],
    [VL, VL, VL, L, M, L, L],
    [VL, VL, VL, VL, VL, VL, VL],
];
