//! `hybridnav ablate`: what each of our extensions buys, on the same maps.
//!
//! The ladder starts from the `paper` preset and adds the `hybridnav` preset's extensions one
//! at a time in the order of [`Extension::ALL`] (cumulative), ending at the `hybridnav` preset;
//! then that default with each of its extensions left out, and with each extension it leaves
//! off added; then the gain sensitivity (k2 = 1 rad/s, SPEC §5's first guess) under both
//! presets. Only the switches and k2 change between rows: every other
//! parameter is the given config's.

use crate::config::Config;
use crate::experiments::stress::{EpisodeRecord, StressSpec, Summary, run_batch};
use crate::extensions::{Extension, Extensions};
use crate::scenario::Map;
use serde::{Deserialize, Serialize};

/// One configuration of the ladder.
#[derive(Debug, Clone, PartialEq)]
pub struct Rung {
    /// What the row is, e.g. `+ safety_filter` or `hybridnav − urgency`.
    pub label: String,
    /// Its configuration.
    pub config: Config,
}

/// One row of the table: the rung and its summary over the maps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AblationRow {
    /// See [`Rung::label`].
    pub label: String,
    /// The extensions on in this row, by config key.
    pub extensions_on: Vec<String>,
    /// The summary over the maps (counts, distributions).
    pub summary: Summary,
}

/// Every rung for the parameters of `config` (its own switches are ignored).
///
/// # Example
/// ```
/// use hybridnav::experiments::ablation::ladder;
/// let rungs = ladder(&hybridnav::config::Config::default());
/// assert_eq!(rungs[0].label, "paper");
/// assert_eq!(rungs.iter().filter(|r| r.label.starts_with("hybridnav −")).count(), 10);
/// assert_eq!(rungs.iter().filter(|r| r.label.starts_with("hybridnav +")).count(), 1);
/// ```
pub fn ladder(config: &Config) -> Vec<Rung> {
    let with = |extensions: Extensions| Config { extensions, ..config.clone() };
    let paper = Extensions::paper();
    let mut rungs = vec![Rung { label: "paper".into(), config: with(paper.clone()) }];
    let full = Extensions::default();
    let mut cumulative = paper.clone();
    for x in Extension::ALL.into_iter().filter(|&x| full.is_enabled(x)) {
        cumulative.set_enabled(x, true);
        rungs.push(Rung { label: format!("+ {}", x.label()), config: with(cumulative.clone()) });
    }
    for x in Extension::ALL {
        let mut flipped = full.clone();
        let on = full.is_enabled(x);
        flipped.set_enabled(x, !on);
        let sign = if on { '−' } else { '+' };
        rungs.push(Rung { label: format!("hybridnav {sign} {}", x.label()), config: with(flipped) });
    }
    for (name, extensions) in [("paper", paper), ("hybridnav", full)] {
        let mut c = with(extensions);
        c.sliding_mode.k2 = 1.0;
        rungs.push(Rung { label: format!("{name}, k2 = 1"), config: c });
    }
    rungs
}

/// Runs every rung on `maps` (the same maps and noise seeds for each), on the current rayon
/// pool, calling `tick` after each episode.
pub fn run_ablation(
    spec: &StressSpec,
    maps: &[(usize, Map)],
    rungs: &[Rung],
    tick: &(dyn Fn() + Sync),
) -> Vec<AblationRow> {
    rungs
        .iter()
        .map(|rung| {
            let mut run = spec.clone();
            run.settings.config = rung.config.clone();
            let rule = rung.config.selection.rule;
            let episodes: Vec<EpisodeRecord> = run_batch(&run, maps, rule, tick);
            let on = Extension::ALL.into_iter().filter(|&x| rung.config.extensions.is_enabled(x));
            AblationRow {
                label: rung.label.clone(),
                extensions_on: on.map(|x| x.label().to_owned()).collect(),
                summary: Summary::of(&episodes),
            }
        })
        .collect()
}
