//! The fuzzy attraction-to-target controller's inference engine (§4.1).

pub mod inference;
pub mod membership;
pub mod rules;

pub use inference::SugenoInference;
pub use rules::{Level, RuleTable, TABLE_1_RIGHT, TABLE_2_LEFT};
