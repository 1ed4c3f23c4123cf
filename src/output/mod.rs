//! What runs produce for people: JSON and text reports, CSV traces, SVG plots.

pub mod plot;
pub mod report;
pub mod trace;
