//! hybridnav's integration tests, one binary (STYLE: autotests = false).

mod common;

/// No heap allocation per control or certificate step (a counting global allocator).
mod allocation;
/// BARN import and scoring; batches over map sets.
mod barn;
/// The HTML replay and report pages in headless Chromium; the GIF.
mod browser;
/// The certificate against a dense brute-force check.
mod certificate;
/// The CLI contract: exit codes, JSON, messages naming the place, nothing written.
mod cli;
/// The seeded clutter generator's guarantees.
mod clutter;
/// Config: RON round trip, unknown fields, invalid values.
mod config;
/// Boundary escape: a U-trap, an enclosed target, tracking on clusters, BARN worlds; the
/// sensing range.
mod escape;
/// Each extension's switch is live; the latch, urgency and gate contracts.
mod extensions;
/// `hybridnav falsify`: the search against random sampling, replayable, deterministic.
mod falsify;
/// Tables 1–2, the sign check, the fast inference path against eq. (5)–(6).
mod fuzzy_tables;
/// Global guidance: the tangent-graph planner against brute force and grid A*, unreachable
/// targets, guided runs.
mod guidance;
/// Hostile input: the corpus, generated files, mutations.
mod hostile;
/// Invariants over random input.
mod invariants;
/// One direction of dependency between the top-level modules.
mod layers;
/// Figure 8 and the direction rule of eq. (8)–(9).
mod limit_cycle;
/// Figures 13–15 under both presets: proposed against standard, smoothness, clutter.
mod paper_scenes;
/// The rapier plant: contacts stop the robot; paper scenes certified.
mod physics;
/// Presets, the shipped paper config, moved keys, the paper folder's imports.
mod presets;
/// Disturbances, model mismatch, the PID baseline, the sweep.
mod robustness;
/// Safe with users' files, shells and clusters: outputs, scripts, merges, names, inputs.
mod safety;
/// Figures 11–12 and the Lyapunov property of the sliding surface.
mod sliding_mode;
/// Stress batches: determinism, shards and merge, failure capture.
mod stress;
/// Many episodes in one rapier world: every map's lone result, bit for bit.
mod world_batch;
