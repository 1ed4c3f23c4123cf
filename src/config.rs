//! The configuration: each block's parameters, nested under the block's section name, and the
//! presets. Each block owns its struct and its `validate`; this file only assembles them.
//!
//! A config file is RON with any subset of the sections; what it leaves out comes from the
//! preset it is read over (`hybridnav` unless `--preset paper`). Unknown fields are refused,
//! and a key that moved names its new place.

use crate::baselines::dwa::{DwaParams, DwaSetup};
use crate::controller::{HybridParams, TrackingParams};
use crate::error::{ConfigError, LoadError, parse_ron, read_text};
use crate::extensions::Extensions;
use crate::guidance::{GuidanceParams, GuideSetup};
use crate::interface::{IndexParams, IndexSetup, SensingParams};
use crate::math::{Real, Vec2, check_multiple};
use crate::paper::action_selection::SelectionParams;
use crate::paper::fuzzy::FuzzyParams;
use crate::paper::limit_cycle::LimitCycleParams;
use crate::paper::robot::RobotParams;
use crate::paper::sliding_mode::SlidingModeParams;
use crate::scenario::{ClutterSpec, Density, Obstacle};
use crate::sim::plant::PlantParams;
use crate::sim::{DisturbanceParams, EpisodeParams, SimParams, SimSettings};
use serde::{Deserialize, Serialize};

/// The whole configuration: robot, the paper's blocks, our extensions, plant and episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// Robot geometry and wheel limits (SPEC §1).
    pub robot: RobotParams,
    /// Fuzzy attraction controller (SPEC §2).
    pub fuzzy: FuzzyParams,
    /// Action selection (SPEC §3).
    pub selection: SelectionParams,
    /// Limit cycle (SPEC §4).
    pub limit_cycle: LimitCycleParams,
    /// Sliding-mode path follower (SPEC §5).
    pub sliding_mode: SlidingModeParams,
    /// Our additions, each with its switch.
    pub extensions: Extensions,
    /// Physics plant (SPEC §6).
    pub plant: PlantParams,
    /// Episode limits and outcome thresholds (SPEC §7).
    pub episode: EpisodeParams,
    /// Which path follower tracks the limit cycle, and the PID baseline's gains.
    pub tracking: TrackingParams,
    /// Disturbances and model mismatch (all off by default).
    pub disturbance: DisturbanceParams,
    /// The DWA baseline (`--controller dwa`).
    pub dwa: DwaParams,
    /// Global guidance (off by default).
    pub guidance: GuidanceParams,
    /// What the robot senses (every obstacle by default).
    pub sensing: SensingParams,
}

/// A named starting configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// The paper as published: every extension off but those its own scenes need
    /// ([`Extensions::paper`]), SPEC's values where the paper is silent, the tuned gains.
    Paper,
    /// Today's default: the paper plus every extension.
    #[default]
    Hybridnav,
}

impl Preset {
    /// `"paper"` or `"hybridnav"`.
    pub fn label(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Hybridnav => "hybridnav",
        }
    }
}

/// Keys that moved to `extensions` when the extensions got their own section: (old section,
/// key, new path). A file that still uses one gets a message naming the new place.
const MOVED_KEYS: [(&str, &str, &str); 8] = [
    ("fuzzy", "far_field_turning", "extensions.far_field_turning.enabled"),
    ("selection", "detection_margin", "extensions.detection_margin.margin"),
    ("selection", "inherit_direction", "extensions.inherit_direction.enabled"),
    ("selection", "reverse_after", "extensions.reversal.after (and .enabled)"),
    ("selection", "safety_floor", "extensions.safety_filter.floor (and .enabled)"),
    ("selection", "safety_rate", "extensions.safety_filter.rate"),
    ("sliding_mode", "dimensionless_surface", "extensions.dimensionless_surface.enabled"),
    ("sliding_mode", "heading_gate", "extensions.alignment_gate.enabled"),
];

impl Config {
    /// The configuration of `preset`.
    pub fn preset(preset: Preset) -> Self {
        match preset {
            Preset::Hybridnav => Self::default(),
            Preset::Paper => Self { extensions: Extensions::paper(), ..Self::default() },
        }
    }

    /// Checks every value the controller relies on; the error names the field.
    ///
    /// # Errors
    /// [`ConfigError`] naming the first field out of range, or two fields that contradict
    /// each other.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.robot.validate()?;
        self.fuzzy.validate()?;
        self.selection.validate()?;
        self.limit_cycle.validate()?;
        self.sliding_mode.validate()?;
        self.extensions.validate()?;
        self.plant.validate()?;
        self.episode.validate()?;
        self.tracking.validate()?;
        self.disturbance.validate()?;
        self.dwa.validate()?;
        self.guidance.validate()?;
        self.sensing.validate()?;
        self.validate_together()
    }

    /// The values of different blocks that contradict each other.
    fn validate_together(&self) -> Result<(), ConfigError> {
        let (robot, plant) = (&self.robot, &self.plant);
        if plant.time_step > self.episode.time_limit {
            return Err(ConfigError::Inconsistent("plant.time_step is longer than episode.time_limit"));
        }
        // NOTE: the loop runs the controller every round(period / step) steps: a period between
        // two multiples was silently rounded (0.015 s ran at 0.02 s).
        if let Some(period) = self.disturbance.control_period {
            check_multiple("disturbance.control_period", period, "plant.time_step", plant.time_step)?;
        }
        // NOTE: a pushed contact within rapier's allowed error is a collision; beyond δ it
        // would be one at a clearance the certificate calls clear.
        if plant.contact_tolerance() >= self.selection.safety_margin {
            return Err(ConfigError::Inconsistent(
                "plant.length_unit is too large for selection.safety_margin: rapier's contact tolerance \
                 (0.005 length units) must stay below δ",
            ));
        }
        if robot.wheel_speed_max > plant.speed_cap() {
            return Err(ConfigError::Inconsistent(
                "robot.wheel_speed_max is above rapier's speed cap at plant.length_unit (400 length units per second)",
            ));
        }
        // NOTE: beyond half a turn a step, the sampled heading cannot tell which way the robot
        // turns (at the defaults a spin at the wheel limit turns 0.11 rad a step).
        let wheel_base = robot.wheel_base.min(self.plant_wheel_base());
        if 2.0 * robot.wheel_speed_max * plant.time_step / wheel_base > std::f64::consts::PI {
            return Err(ConfigError::Inconsistent(
                "robot.wheel_base (times 1 + disturbance.wheelbase_mismatch) is too small for robot.wheel_speed_max \
                 and plant.time_step: a spin at the wheel limit turns more than half a turn a step",
            ));
        }
        if self.extensions.rc_shrink.min_gap > self.selection.safety_margin {
            return Err(ConfigError::Inconsistent(
                "extensions.rc_shrink.min_gap exceeds selection.safety_margin: the shrunk Rc would exceed Rc",
            ));
        }
        Ok(())
    }

    /// The clutter generator's default scene of `obstacles` at `density` for this robot (its
    /// Rr and δ).
    pub fn clutter_spec(&self, obstacles: usize, density: Density) -> ClutterSpec {
        ClutterSpec::new(obstacles, density, self.robot.body_radius, self.selection.safety_margin)
    }

    /// The plant's wheel base: the controller's L × (1 + `disturbance.wheelbase_mismatch`).
    pub fn plant_wheel_base(&self) -> Real {
        self.robot.wheel_base * (1.0 + self.disturbance.wheelbase_mismatch)
    }

    /// Parses RON text over the `hybridnav` preset (`origin` names the file in messages) and
    /// validates it.
    ///
    /// # Errors
    /// [`LoadError::Syntax`] with line and column where the RON is malformed or names an
    /// unknown field (a moved key names its new place); [`LoadError::Config`] naming the field
    /// when a value is out of range.
    pub fn from_ron_str(text: &str, origin: &str) -> Result<Self, LoadError> {
        Self::from_ron_str_over(text, origin, &Self::default())
    }

    /// Parses RON text over `base`: every field the text sets replaces `base`'s, the rest is
    /// `base`'s. Validated before and after the overlay.
    ///
    /// # Example
    /// ```
    /// use hybridnav::config::{Config, Preset};
    /// let paper = Config::preset(Preset::Paper);
    /// let c = Config::from_ron_str_over("(sliding_mode: (k2: 3.0))", "inline", &paper).unwrap();
    /// assert_eq!(c.sliding_mode.k2, 3.0);
    /// assert!(!c.extensions.safety_filter.enabled, "the rest stays the paper's");
    /// ```
    ///
    /// # Errors
    /// As [`Config::from_ron_str`], for the text and for the overlaid result.
    pub fn from_ron_str_over(text: &str, origin: &str, base: &Config) -> Result<Self, LoadError> {
        let parsed: Config = parse_ron(text, origin).map_err(name_moved_key)?;
        let invalid = |problem| LoadError::Config { origin: origin.to_owned(), problem };
        parsed.validate().map_err(invalid)?;
        if *base == Self::default() {
            return Ok(parsed);
        }
        let merged = overlay(text, &parsed, base).map_err(|message| LoadError::Syntax {
            origin: origin.to_owned(),
            line: 1,
            column: 1,
            message,
        })?;
        merged.validate().map_err(invalid)?;
        Ok(merged)
    }

    /// Reads and validates a RON config file over the `hybridnav` preset.
    ///
    /// # Errors
    /// As [`Config::from_ron_str`], and [`LoadError::Io`] when the file cannot be read.
    pub fn load(path: &std::path::Path) -> Result<Self, LoadError> {
        Self::load_over(path, &Self::default())
    }

    /// Reads and validates a RON config file over `base` (see [`Config::from_ron_str_over`]).
    ///
    /// # Errors
    /// As [`Config::load`].
    pub fn load_over(path: &std::path::Path, base: &Config) -> Result<Self, LoadError> {
        let text = read_text(path)?;
        Self::from_ron_str_over(&text, &path.display().to_string(), base)
    }

    /// The configuration as pretty RON.
    pub fn to_ron_string(&self) -> Result<String, ron::Error> {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default().struct_names(false))
    }
}

// Each block reads its own part of the configuration through a view; these are the only
// places that take the whole `Config` apart.

impl<'a> From<&'a Config> for HybridParams<'a> {
    fn from(c: &'a Config) -> Self {
        HybridParams {
            robot: &c.robot,
            fuzzy: &c.fuzzy,
            selection: &c.selection,
            limit_cycle: &c.limit_cycle,
            sliding_mode: &c.sliding_mode,
            tracking: &c.tracking,
            extensions: &c.extensions,
            actuator_lag: c.disturbance.actuator_lag,
        }
    }
}

impl<'a> From<&'a Config> for DwaSetup<'a> {
    fn from(c: &'a Config) -> Self {
        DwaSetup {
            params: &c.dwa,
            robot: &c.robot,
            max_linear_accel: c.plant.max_linear_accel,
            max_angular_accel: c.plant.max_angular_accel,
        }
    }
}

impl<'a> From<&'a Config> for GuideSetup<'a> {
    fn from(c: &'a Config) -> Self {
        GuideSetup {
            params: &c.guidance,
            body_radius: c.robot.body_radius,
            goal_tolerance: c.episode.goal_tolerance,
            turn_reach: c.fuzzy.distance_centres[3],
        }
    }
}

impl From<&Config> for IndexParams {
    fn from(c: &Config) -> Self {
        IndexParams {
            body_radius: c.robot.body_radius,
            safety_margin: c.selection.safety_margin,
            detection_margin: c.extensions.detection_margin.value(),
            sensing_range: c.sensing.range,
        }
    }
}

impl<'a> From<&'a Config> for SimParams<'a> {
    fn from(c: &'a Config) -> Self {
        SimParams {
            robot: &c.robot,
            plant: &c.plant,
            episode: &c.episode,
            disturbance: &c.disturbance,
            safety_margin: c.selection.safety_margin,
            index: c.into(),
            rc_shrink: &c.extensions.rc_shrink,
            guide: c.into(),
        }
    }
}

impl<'a> From<&'a Config> for SimSettings<'a> {
    fn from(c: &'a Config) -> Self {
        SimSettings::new(c.into())
    }
}

/// The index the controllers are handed: Rc = Rr + Ro + δ, shrunk round the target when
/// `extensions.rc_shrink` is on.
impl IndexSetup for Config {
    fn index_params(&self) -> IndexParams {
        self.into()
    }

    fn convergence_radius(&self, disc: &Obstacle, target: Option<Vec2>) -> Real {
        let (rr, delta) = (self.robot.body_radius, self.selection.safety_margin);
        self.extensions.rc_shrink.convergence_radius(disc, rr, delta, target)
    }
}

/// Adds the new place of a moved key to an unknown-field message.
fn name_moved_key(error: LoadError) -> LoadError {
    match error {
        LoadError::Syntax { origin, line, column, message } => {
            let moved = MOVED_KEYS.iter().find(|(_, key, _)| message.contains(&format!("`{key}`")));
            let message = match moved {
                Some((section, key, new)) => format!("{message}; `{section}.{key}` moved to `{new}`"),
                None => message,
            };
            LoadError::Syntax { origin, line, column, message }
        }
        other => other,
    }
}

/// `base` with every field that `text` sets taken from `parsed` (the same text parsed over the
/// default). The keys come from RON's own value tree; the values travel as JSON, which keeps
/// every f64 exactly.
fn overlay(text: &str, parsed: &Config, base: &Config) -> Result<Config, String> {
    let options = ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    let keys: ron::Value = options.from_str(text).map_err(|e| e.to_string())?;
    let mut merged = serde_json::to_value(base).map_err(|e| e.to_string())?;
    let source = serde_json::to_value(parsed).map_err(|e| e.to_string())?;
    copy_present(&keys, &source, &mut merged);
    serde_json::from_value(merged).map_err(|e| e.to_string())
}

/// Copies into `into` the leaves of `from` that `keys` names, recursing through structs.
fn copy_present(keys: &ron::Value, from: &serde_json::Value, into: &mut serde_json::Value) {
    let ron::Value::Map(map) = keys else { return };
    for (key, sub) in map.iter() {
        let ron::Value::String(name) = key else { continue };
        let (Some(value), Some(slot)) = (from.get(name), into.get_mut(name)) else { continue };
        if matches!(sub, ron::Value::Map(_)) && value.is_object() {
            copy_present(sub, value, slot);
        } else {
            *slot = value.clone();
        }
    }
}
