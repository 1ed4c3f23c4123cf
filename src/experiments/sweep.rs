//! `hybridnav sweep`: one disturbance parameter over a list of levels, each tracker, the same
//! maps: where robustness holds and where it breaks.

use crate::config::Config;
use crate::controller::Tracker;
use crate::experiments::stress::{EpisodeRecord, StressSpec, Summary, run_batch};
use serde::{Deserialize, Serialize};

/// A disturbance parameter (the `run`/`stress` option of the same name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepParam {
    /// σ of the wheel noise (fraction).
    WheelNoise,
    /// Right-wheel bias (fraction).
    WheelBias,
    /// Wheel-base mismatch (fraction).
    WheelbaseMismatch,
    /// Actuator lag \[s\].
    ActuatorLag,
    /// Pose noise \[m\].
    PoseNoise,
    /// Control period \[s\].
    ControlPeriod,
}

impl SweepParam {
    /// Every parameter.
    pub const ALL: [SweepParam; 6] = [
        SweepParam::WheelNoise,
        SweepParam::WheelBias,
        SweepParam::WheelbaseMismatch,
        SweepParam::ActuatorLag,
        SweepParam::PoseNoise,
        SweepParam::ControlPeriod,
    ];

    /// The option's name, e.g. `wheel-noise`.
    pub fn label(self) -> &'static str {
        match self {
            SweepParam::WheelNoise => "wheel-noise",
            SweepParam::WheelBias => "wheel-bias",
            SweepParam::WheelbaseMismatch => "wheelbase-mismatch",
            SweepParam::ActuatorLag => "actuator-lag",
            SweepParam::PoseNoise => "pose-noise",
            SweepParam::ControlPeriod => "control-period",
        }
    }

    /// `config` with this parameter at `level` (a control period of 0 means every step).
    pub fn apply(self, mut config: Config, level: f64) -> Config {
        let d = &mut config.disturbance;
        match self {
            SweepParam::WheelNoise => d.wheel_noise = level,
            SweepParam::WheelBias => d.wheel_bias = level,
            SweepParam::WheelbaseMismatch => d.wheelbase_mismatch = level,
            SweepParam::ActuatorLag => d.actuator_lag = level,
            SweepParam::PoseNoise => d.pose_noise = level,
            SweepParam::ControlPeriod => d.control_period = (level > 0.0).then_some(level),
        }
        config
    }
}

/// One row of the sweep table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    /// The level.
    pub level: f64,
    /// `smc` or `pid`.
    pub tracker: Tracker,
    /// Maps run.
    pub maps: usize,
    /// Reached without collision / maps.
    pub success_rate: f64,
    /// Runs with a collision.
    pub collisions: usize,
    /// Median over runs of the mean tracking error during avoidance \[m\].
    pub median_tracking_error_m: f64,
    /// Median path length of the successful runs \[m\].
    pub median_path_length_m: f64,
}

impl SweepRow {
    fn new(level: f64, tracker: Tracker, episodes: &[EpisodeRecord]) -> Self {
        let s = Summary::of(episodes);
        Self {
            level,
            tracker,
            maps: s.maps,
            success_rate: s.success_rate,
            collisions: s.collisions,
            median_tracking_error_m: s.mean_tracking_error_m.median,
            median_path_length_m: s.path_length_m.median,
        }
    }
}

/// The whole sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepReport {
    /// The parameter swept.
    pub param: SweepParam,
    /// One row per level and tracker, levels in the order given.
    pub rows: Vec<SweepRow>,
    /// Per tracker, the first level whose success rate is below 95 % (`None`: never).
    pub first_level_below_95: Vec<(Tracker, Option<f64>)>,
}

/// Runs the sweep on `maps` (of `spec`'s batch), on the current rayon pool. Every level and
/// tracker sees the same maps and the same noise seeds.
///
/// # Errors
/// [`crate::error::ConfigError`] when a level makes the configuration invalid.
pub fn run_sweep(
    spec: &StressSpec,
    maps: &[(usize, crate::scenario::Map)],
    param: SweepParam,
    levels: &[f64],
    trackers: &[Tracker],
    tick: &(dyn Fn() + Sync),
) -> Result<SweepReport, crate::error::ConfigError> {
    let mut rows = Vec::with_capacity(levels.len() * trackers.len());
    for &level in levels {
        for &tracker in trackers {
            let mut config = param.apply(spec.settings.config.clone(), level);
            config.tracking.tracker = tracker;
            config.validate()?;
            let mut run = spec.clone();
            run.settings.config = config;
            let rule = run.settings.config.selection.rule;
            rows.push(SweepRow::new(level, tracker, &run_batch(&run, maps, rule, tick)));
        }
    }
    let first_level_below_95 = trackers
        .iter()
        .map(|t| (*t, rows.iter().find(|r| r.tracker == *t && r.success_rate < 0.95).map(|r| r.level)))
        .collect();
    Ok(SweepReport { param, rows, first_level_below_95 })
}
