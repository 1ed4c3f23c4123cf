//! hybridnav's integration tests, one binary (STYLE: autotests = false).

mod common;

/// No heap allocation per control or certificate step (a counting global allocator).
mod allocation;
/// The certificate against a dense brute-force check.
mod certificate;
/// The CLI contract: exit codes, JSON, messages naming the place, nothing written.
mod cli;
/// The seeded clutter generator's guarantees.
mod clutter;
/// Config: RON round trip, unknown fields, invalid values.
mod config;
/// Tables 1–2, the sign check, the fast inference path against eq. (5)–(6).
mod fuzzy_tables;
/// Hostile input: the corpus, generated files, mutations.
mod hostile;
/// Invariants over random input.
mod invariants;
/// Figure 8 and the direction rule of eq. (8)–(9).
mod limit_cycle;
/// Figures 13–14: proposed against standard on the paper's scene.
mod paper_scenes;
/// The rapier plant: contacts stop the robot; paper scenes certified.
mod physics;
/// Disturbances, model mismatch, the PID baseline, the sweep.
mod robustness;
/// Figures 11–12 and the Lyapunov property of the sliding surface.
mod sliding_mode;
/// Stress batches: determinism, shards and merge, failure capture.
mod stress;
