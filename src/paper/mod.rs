//! The paper's blocks, and nothing else: each file imports only `crate::math`, its sibling
//! paper files and its own parameters. Where one of our extensions changes a term inside an
//! equation, the function here takes that term as an argument and names the paper's value
//! (`PAPER_KAPPA`, `PAPER_DETECTION_MARGIN`).
//!
//! | module | paper |
//! |---|---|
//! | [`robot`] | differential drive, eq. (1); wheels, eq. (14)–(15); saturation (SPEC §1) |
//! | [`fuzzy`], [`attraction`] | attraction to the target, eq. (2)–(6), Tables 1–2 |
//! | [`action_selection`] | annoying obstacles, §3.2 |
//! | [`limit_cycle`] | limit cycle and direction, eq. (7)–(9), SPEC §4's dimensionless form |
//! | [`sliding_mode`] | path following, eq. (10)–(21) |
//! | [`hybrid`] | the switch of Figure 2 |

pub mod action_selection;
pub mod attraction;
pub mod fuzzy;
pub mod hybrid;
pub mod limit_cycle;
pub mod robot;
pub mod sliding_mode;
