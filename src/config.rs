//! Every tunable of SPEC, with the SPEC defaults, read from RON.
//!
//! Unknown fields are rejected; [`Config::validate`] refuses values the controller cannot use
//! and names the field.

use crate::action_selection::SelectionRule;
use crate::error::ConfigError;
use crate::fuzzy::membership::sigma_for_spacing;
use crate::fuzzy::{RuleTable, TABLE_1_RIGHT, TABLE_2_LEFT};
use crate::math::Real;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_6};

/// The whole configuration: robot, controllers, plant and episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// Robot geometry and wheel limits (SPEC §1).
    pub robot: RobotConfig,
    /// Fuzzy attraction controller (SPEC §2).
    pub fuzzy: FuzzyConfig,
    /// Action selection (SPEC §3).
    pub selection: SelectionConfig,
    /// Limit cycle (SPEC §4).
    pub limit_cycle: LimitCycleConfig,
    /// Sliding-mode path follower (SPEC §5).
    pub sliding_mode: SlidingModeConfig,
    /// Physics plant (SPEC §6).
    pub plant: PlantConfig,
    /// Episode limits and outcome thresholds (SPEC §7).
    pub episode: EpisodeConfig,
    /// Which path follower tracks the limit cycle, and the PID baseline's gains.
    pub tracking: TrackingConfig,
    /// Disturbances and model mismatch (all off by default).
    pub disturbance: DisturbanceConfig,
}

/// The path follower used during avoidance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Tracker {
    /// The paper's sliding-mode law, eq. (18)–(21).
    #[default]
    Smc,
    /// The PID baseline of [`crate::pid_tracker`].
    Pid,
}

impl Tracker {
    /// `"smc"` or `"pid"`.
    pub fn label(self) -> &'static str {
        match self {
            Tracker::Smc => "smc",
            Tracker::Pid => "pid",
        }
    }
}

/// Tracker choice and PID gains.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct TrackingConfig {
    /// `smc` (default) or `pid`.
    pub tracker: Tracker,
    /// Gains of the PID baseline.
    pub pid: PidConfig,
}

/// Gains of the PID path follower.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PidConfig {
    /// Proportional gain on xe \[1/s\].
    pub kp_x: Real,
    /// Integral gain on xe \[1/s²\].
    pub ki_x: Real,
    /// Derivative gain on xe \[–\].
    pub kd_x: Real,
    /// Gain on vr·ye \[rad/m²\].
    pub kp_y: Real,
    /// Proportional gain on αe \[1/s\].
    pub kp_alpha: Real,
    /// Integral gain on αe \[1/s²\].
    pub ki_alpha: Real,
    /// Derivative gain on αe \[–\].
    pub kd_alpha: Real,
    /// Anti-windup bound on both integrals.
    pub integral_limit: Real,
}

impl Default for PidConfig {
    fn default() -> Self {
        // NOTE: tuned on sparse stress maps to about the sliding-mode law's response: xe decays
        // with a 0.25 s time constant, ye is turned into heading at 1 rad per 2 mm at 0.1 m/s.
        Self {
            kp_x: 4.0,
            ki_x: 0.5,
            kd_x: 0.05,
            kp_y: 5000.0,
            kp_alpha: 6.0,
            ki_alpha: 0.5,
            kd_alpha: 0.02,
            integral_limit: 0.2,
        }
    }
}

/// Disturbances and model mismatch; every field 0 (or `None`) is off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct DisturbanceConfig {
    /// Gaussian wheel noise, σ as a fraction of the command, drawn each physics step.
    pub wheel_noise: Real,
    /// Constant bias of the right wheel, as a fraction of its command.
    pub wheel_bias: Real,
    /// The plant's wheel base is (1 + this) × the controller's.
    pub wheelbase_mismatch: Real,
    /// First-order actuator lag τ \[s\].
    pub actuator_lag: Real,
    /// Gaussian noise on the measured position, σ \[m\].
    pub pose_noise: Real,
    /// Control period \[s\] (a multiple of the physics step; `None` = every step).
    pub control_period: Option<Real>,
}

/// Khepera II geometry and wheel limits (SPEC §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotConfig {
    /// Body radius Rr \[m\].
    pub body_radius: Real,
    /// Wheel base L of eq. (1) \[m\].
    pub wheel_base: Real,
    /// Wheel radius \[m\] (informative; wheel speeds are ground speeds).
    pub wheel_radius: Real,
    /// Operating wheel speed limit \[m/s\]; both wheels scale together when one exceeds it.
    pub wheel_speed_max: Real,
    /// Navigation speed scale v_nav \[m/s\]: the value of the consequent VL.
    pub nav_speed: Real,
}

impl Default for RobotConfig {
    fn default() -> Self {
        // NOTE: Khepera II datasheet values; published figures differ by a few mm.
        Self { body_radius: 0.035, wheel_base: 0.053, wheel_radius: 0.008, wheel_speed_max: 0.30, nav_speed: 0.20 }
    }
}

/// Fuzzy t-norm combining the two antecedents of a rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TNorm {
    /// wᵢⱼ = μA·μB (default).
    Product,
    /// wᵢⱼ = min(μA, μB).
    Min,
}

/// The attraction controller's sets, consequents and rule tables (SPEC §2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FuzzyConfig {
    /// Centres of VS, S, M, L, VL for d \[m\]; d is clamped to [first, last].
    pub distance_centres: [Real; 5],
    /// Common σ of the distance sets \[m\].
    pub distance_sigma: Real,
    /// Centres of NL … PL for φ \[rad\]; φ is clamped to [first, last].
    pub angle_centres: [Real; 7],
    /// Common σ of the angle sets \[rad\].
    pub angle_sigma: Real,
    /// Values of Z, S, M, L, VL as fractions of `robot.nav_speed` (Figure 7).
    pub levels: [Real; 5],
    /// Table 1 (VR), rows d, columns φ.
    pub right_table: RuleTable,
    /// Table 2 (VL), rows d, columns φ.
    pub left_table: RuleTable,
    /// Antecedent t-norm.
    pub t_norm: TNorm,
    /// Cap the distance input by the bearing beyond the L set, so that a far robot facing
    /// away from the target turns (our engineering; `false` is the paper's clamp alone).
    pub far_field_turning: bool,
}

impl Default for FuzzyConfig {
    fn default() -> Self {
        // NOTE: Figures 5–7 are not readable in the text; SPEC §2 spaces the sets evenly so
        // that neighbours cross at 0.5.
        Self {
            distance_centres: [0.0, 0.175, 0.35, 0.525, 0.70],
            distance_sigma: sigma_for_spacing(0.175),
            angle_centres: [-FRAC_PI_2, -FRAC_PI_3, -FRAC_PI_6, 0.0, FRAC_PI_6, FRAC_PI_3, FRAC_PI_2],
            angle_sigma: sigma_for_spacing(FRAC_PI_6),
            levels: [0.0, 0.25, 0.5, 0.75, 1.0],
            right_table: TABLE_1_RIGHT,
            left_table: TABLE_2_LEFT,
            t_norm: TNorm::Product,
            far_field_turning: true,
        }
    }
}

/// Action selection (SPEC §3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SelectionConfig {
    /// Which obstacles are annoying: `Proposed` (D ≤ Rc) or `Standard` (Dro ≤ Rc).
    pub rule: SelectionRule,
    /// Safety margin δ of Rc = Rr + Ro + δ \[m\].
    pub safety_margin: Real,
    /// Detection margin ξ of the `standard` rule: annoying when Dro ≤ Rc + ξ \[m\]. 0 is the
    /// paper's literal rule.
    pub detection_margin: Real,
    /// A new avoidance around the cluster of the last one keeps its direction (SPEC §3's
    /// ping-pong remedy) instead of applying eq. (9) afresh.
    pub inherit_direction: bool,
    /// Reverse the avoidance direction after this long without `episode.stuck_progress` of
    /// progress towards the target \[s\] (SPEC §3's endless orbiting); `None` never reverses.
    pub reverse_after: Option<Real>,
    /// Clearance floor ε of the CBF speed limit \[m\]; `None` disables the filter.
    pub safety_floor: Option<Real>,
    /// Rate α of the CBF speed limit \[1/s\]: clearance may shrink at most at α·(c − ε).
    pub safety_rate: Real,
}

impl Default for SelectionConfig {
    fn default() -> Self {
        // NOTE: with ξ = 0 the standard rule hands over to the limit cycle when the robot is
        // already δ = 1 cm from the obstacle, heading at it at 0.2 m/s; the turn onto the
        // circle then costs more than δ and the robot touches (see README).
        Self {
            rule: SelectionRule::Proposed,
            safety_margin: 0.01,
            detection_margin: 0.03,
            inherit_direction: true,
            reverse_after: Some(12.0),
            safety_floor: Some(0.0005),
            safety_rate: 5.0,
        }
    }
}

/// The limit cycle in dimensionless form (SPEC §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LimitCycleConfig {
    /// Cruise speed v_ref on the circle, and the cap on the reference speed \[m/s\].
    pub cruise_speed: Real,
    /// Angular rate ω0 \[rad/s\]; `None` means ω0 = v_ref / Rc for each obstacle.
    pub omega0: Option<Real>,
}

impl Default for LimitCycleConfig {
    fn default() -> Self {
        Self { cruise_speed: 0.10, omega0: None }
    }
}

/// The sliding-mode law of eq. (18)–(21) (SPEC §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlidingModeConfig {
    /// Reaching gain k1 of s1 = xe \[m/s\].
    pub k1: Real,
    /// Reaching gain k2 of s2 = αe + γ \[rad/s\].
    pub k2: Real,
    /// Boundary-layer width Φ1 of eq. (19) \[m\].
    pub phi1: Real,
    /// Boundary-layer width Φ2 of eq. (19) \[rad\].
    pub phi2: Real,
    /// Solve eq. (20) exactly for w (divide by 1 + xe·∂γ/∂ye) instead of the paper's eq. (21).
    pub exact_angular_law: bool,
    /// Use γ = arctan(κ·vr·ye) with κ = 1/(ω0·Rc²) (dimensionless, default) instead of the
    /// paper's literal γ = arctan(vr·ye) in SI units.
    pub dimensionless_surface: bool,
    /// Run the virtual target at max(cos αe, 0) times its speed, so that it waits while the
    /// robot faces away from it (default on; off is the paper's constant profile).
    pub heading_gate: bool,
}

impl Default for SlidingModeConfig {
    fn default() -> Self {
        // NOTE: k2 = 5 rad/s, not SPEC's 1: with 1 rad/s the 90° turn onto the circle under the
        // `standard` rule (handed over at clearance δ + ξ) costs more than the margin.
        Self {
            k1: 0.1,
            k2: 5.0,
            phi1: 0.01,
            phi2: 0.05,
            exact_angular_law: false,
            dimensionless_surface: true,
            heading_gate: true,
        }
    }
}

/// The rapier2d plant's wheel model (SPEC §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantConfig {
    /// Physics time step \[s\]; the controller runs every step.
    pub time_step: Real,
    /// Robot mass \[kg\] (Khepera II: about 80 g).
    pub mass: Real,
    /// Motor limit on forward acceleration \[m/s²\].
    pub max_linear_accel: Real,
    /// Motor limit on angular acceleration \[rad/s²\].
    pub max_angular_accel: Real,
    /// Tyre grip: bound on the lateral acceleration that cancels slip \[m/s²\].
    pub max_lateral_accel: Real,
    /// rapier's length unit \[m\]: its contact tolerances (allowed linear error 0.005 and
    /// prediction distance 0.02 length units) scale with it.
    pub length_unit: Real,
    /// rapier's continuous collision detection for the robot. Off by default: at the 0.3 m/s
    /// wheel limit a step moves 3 mm against bodies ≥ 9 cm across, and rapier's speculative
    /// contacts already stop it (tested at the 1 m/s hardware limit); CCD costs ~0.6 µs a step.
    pub ccd: bool,
    /// rapier's soft-CCD prediction distance for the robot \[m\]: contacts are predicted this
    /// far ahead, so that a step at the 1 m/s hardware limit (1 cm) cannot sink into an
    /// obstacle before the solver sees it.
    pub soft_ccd_distance: Real,
    /// Motor command resolution \[m/s\]: wheel-speed corrections smaller than this are not
    /// applied (Khepera II's own speed unit is 8 mm/s).
    pub velocity_resolution: Real,
}

impl Default for PlantConfig {
    fn default() -> Self {
        // NOTE: length_unit 0.01 m (a centimetre scene): rapier's default of 1 m would allow
        // 5 mm of contact error around a 35 mm robot.
        // NOTE: 5 m/s² reaches the 0.3 m/s wheel limit in 60 ms: the motors are never the
        // bottleneck of this controller, contacts still bound the forces.
        Self {
            time_step: 0.01,
            mass: 0.08,
            max_linear_accel: 5.0,
            max_angular_accel: 200.0,
            max_lateral_accel: 5.0,
            length_unit: 0.01,
            ccd: false,
            soft_ccd_distance: 0.01,
            velocity_resolution: 1e-4,
        }
    }
}

/// Episode limits and outcome thresholds (SPEC §7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EpisodeConfig {
    /// The target is reached when d ≤ this \[m\].
    pub goal_tolerance: Real,
    /// Simulated time limit \[s\].
    pub time_limit: Real,
    /// The run is stuck when the best distance improved by less than `stuck_progress` over
    /// this window \[s\].
    pub stuck_window: Real,
    /// Progress required over `stuck_window` \[m\].
    pub stuck_progress: Real,
    /// End the run at the first collision (otherwise carry on to see what the contact does).
    pub stop_on_collision: bool,
}

impl Default for EpisodeConfig {
    fn default() -> Self {
        Self {
            goal_tolerance: 0.005,
            time_limit: 120.0,
            stuck_window: 20.0,
            stuck_progress: 0.01,
            stop_on_collision: true,
        }
    }
}

fn positive(field: &'static str, value: Real) -> Result<(), ConfigError> {
    if value.is_finite() && value > 0.0 { Ok(()) } else { Err(ConfigError::NotPositive { field, value }) }
}

fn finite(field: &'static str, value: Real) -> Result<(), ConfigError> {
    if value.is_finite() { Ok(()) } else { Err(ConfigError::NotFinite { field, value }) }
}

fn increasing<const N: usize>(field: &'static str, centres: &[Real; N]) -> Result<(), ConfigError> {
    for &c in centres {
        finite(field, c)?;
    }
    if centres.windows(2).all(|w| w[0] < w[1]) { Ok(()) } else { Err(ConfigError::EmptyDomain { field }) }
}

impl Config {
    /// Checks every value the controller relies on; the error names the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let r = &self.robot;
        positive("robot.body_radius", r.body_radius)?;
        positive("robot.wheel_base", r.wheel_base)?;
        positive("robot.wheel_radius", r.wheel_radius)?;
        positive("robot.wheel_speed_max", r.wheel_speed_max)?;
        positive("robot.nav_speed", r.nav_speed)?;
        let f = &self.fuzzy;
        increasing("fuzzy.distance_centres", &f.distance_centres)?;
        increasing("fuzzy.angle_centres", &f.angle_centres)?;
        positive("fuzzy.distance_sigma", f.distance_sigma)?;
        positive("fuzzy.angle_sigma", f.angle_sigma)?;
        for &level in &f.levels {
            finite("fuzzy.levels", level)?;
        }
        let s = &self.selection;
        positive("selection.safety_margin", s.safety_margin)?;
        finite("selection.detection_margin", s.detection_margin)?;
        if s.detection_margin < 0.0 {
            return Err(ConfigError::Inconsistent("selection.detection_margin must be >= 0"));
        }
        let lc = &self.limit_cycle;
        positive("limit_cycle.cruise_speed", lc.cruise_speed)?;
        if let Some(after) = s.reverse_after {
            positive("selection.reverse_after", after)?;
        }
        if let Some(omega0) = lc.omega0 {
            positive("limit_cycle.omega0", omega0)?;
        }
        let sm = &self.sliding_mode;
        positive("sliding_mode.k1", sm.k1)?;
        positive("sliding_mode.k2", sm.k2)?;
        positive("sliding_mode.phi1", sm.phi1)?;
        positive("sliding_mode.phi2", sm.phi2)?;
        let p = &self.plant;
        positive("plant.time_step", p.time_step)?;
        positive("plant.mass", p.mass)?;
        positive("plant.max_linear_accel", p.max_linear_accel)?;
        positive("plant.max_angular_accel", p.max_angular_accel)?;
        positive("plant.max_lateral_accel", p.max_lateral_accel)?;
        positive("plant.length_unit", p.length_unit)?;
        finite("plant.velocity_resolution", p.velocity_resolution)?;
        finite("plant.soft_ccd_distance", p.soft_ccd_distance)?;
        let e = &self.episode;
        positive("episode.goal_tolerance", e.goal_tolerance)?;
        positive("episode.time_limit", e.time_limit)?;
        positive("episode.stuck_window", e.stuck_window)?;
        finite("episode.stuck_progress", e.stuck_progress)?;
        let d = &self.disturbance;
        for (field, value) in [
            ("disturbance.wheel_noise", d.wheel_noise),
            ("disturbance.actuator_lag", d.actuator_lag),
            ("disturbance.pose_noise", d.pose_noise),
        ] {
            finite(field, value)?;
            if value < 0.0 {
                return Err(ConfigError::Negative { field, value });
            }
        }
        finite("disturbance.wheel_bias", d.wheel_bias)?;
        finite("disturbance.wheelbase_mismatch", d.wheelbase_mismatch)?;
        if d.wheelbase_mismatch <= -1.0 {
            return Err(ConfigError::Inconsistent("disturbance.wheelbase_mismatch must be > -1"));
        }
        if let Some(period) = d.control_period {
            positive("disturbance.control_period", period)?;
            if period < p.time_step {
                return Err(ConfigError::Inconsistent("disturbance.control_period is shorter than plant.time_step"));
            }
        }
        let pid = &self.tracking.pid;
        for (field, value) in [
            ("tracking.pid.kp_x", pid.kp_x),
            ("tracking.pid.ki_x", pid.ki_x),
            ("tracking.pid.kd_x", pid.kd_x),
            ("tracking.pid.kp_y", pid.kp_y),
            ("tracking.pid.kp_alpha", pid.kp_alpha),
            ("tracking.pid.ki_alpha", pid.ki_alpha),
            ("tracking.pid.kd_alpha", pid.kd_alpha),
            ("tracking.pid.integral_limit", pid.integral_limit),
        ] {
            finite(field, value)?;
        }
        // NOTE: bounds that keep a run finite: a 10 µs–0.1 s step, at most 10⁵ s of sim time.
        if !(1e-5..=0.1).contains(&p.time_step) {
            return Err(ConfigError::OutOfRange { field: "plant.time_step", value: p.time_step, min: 1e-5, max: 0.1 });
        }
        if e.time_limit > 1e5 {
            return Err(ConfigError::OutOfRange {
                field: "episode.time_limit",
                value: e.time_limit,
                min: 0.0,
                max: 1e5,
            });
        }
        if p.time_step > e.time_limit {
            return Err(ConfigError::Inconsistent("plant.time_step is longer than episode.time_limit"));
        }
        Ok(())
    }

    /// The plant's wheel base: the controller's L × (1 + `disturbance.wheelbase_mismatch`).
    pub fn plant_wheel_base(&self) -> Real {
        self.robot.wheel_base * (1.0 + self.disturbance.wheelbase_mismatch)
    }

    /// Parses RON text (`origin` names the file in messages) and validates it.
    pub fn from_ron_str(text: &str, origin: &str) -> Result<Self, crate::error::LoadError> {
        let config: Config = crate::error::parse_ron(text, origin)?;
        config.validate().map_err(|problem| crate::error::LoadError::Config { origin: origin.to_owned(), problem })?;
        Ok(config)
    }

    /// Reads and validates a RON config file.
    pub fn load(path: &std::path::Path) -> Result<Self, crate::error::LoadError> {
        let text = crate::error::read_text(path)?;
        Self::from_ron_str(&text, &path.display().to_string())
    }

    /// The configuration as pretty RON.
    pub fn to_ron_string(&self) -> Result<String, ron::Error> {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
    }
}
