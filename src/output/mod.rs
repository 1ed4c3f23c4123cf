//! What runs produce for people: JSON and text reports, CSV traces, SVG plots, GIF
//! animations and self-contained HTML replays.

pub mod gif;
pub mod html;
pub mod plot;
pub mod report;
pub mod text;
pub mod trace;
