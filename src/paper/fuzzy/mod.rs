//! The fuzzy attraction-to-target controller's inference engine (§4.1): Gaussian sets
//! (Figures 5–6), Tables 1–2, zero-order Sugeno inference eq. (5)–(6).

mod inference;
pub mod membership;
mod params;
mod rules;

pub use inference::SugenoInference;
pub use params::{FuzzyParams, TNorm};
pub use rules::{ANGLE_SETS, DISTANCE_SETS, Level, RuleTable, TABLE_1_RIGHT, TABLE_2_LEFT};
