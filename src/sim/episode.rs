//! The closed loop (Figure 2) and its outcome (SPEC §7). Outcomes are values, not errors.

use crate::interface::{ControlOutput, Controller};
use crate::math::{ParamError, check_positive, check_range};
use crate::math::{Pose, Real};
use crate::scenario::Map;
use crate::sim::SimParams;
use crate::sim::closed_loop::ClosedLoop;
use crate::sim::plant::{KinematicPlant, Plant, RapierPlant};
use crate::sim::{CertificateReport, Verdict};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Episode limits and outcome thresholds (SPEC §7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EpisodeParams {
    /// The target is reached when d ≤ this \[m\] (default 0.005, accepted 1e-6 to 1e6).
    pub goal_tolerance: Real,
    /// Simulated time limit \[s\] (default 120, accepted up to 1e5, and at least
    /// `plant.time_step`).
    pub time_limit: Real,
    /// The run is stuck when the best distance improved by less than `stuck_progress` over
    /// this window \[s\] (default 20, accepted 1e-5 to 1e5).
    pub stuck_window: Real,
    /// Progress required over `stuck_window` \[m\] (default 0.01, accepted 0 to 1e6; 0 is
    /// never stuck).
    pub stuck_progress: Real,
    /// End the run at the first collision (otherwise carry on to see what the contact does).
    pub stop_on_collision: bool,
}

impl Default for EpisodeParams {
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

impl EpisodeParams {
    /// Goal tolerance in [1e-6, 1e6] m, time limit in (0, 1e5] s, stuck window in [1e-5, 1e5] s,
    /// stuck progress in [0, 1e6] m.
    pub fn validate(&self) -> Result<(), ParamError> {
        // NOTE: a micrometre to the maps' whole extent (a tolerance wider than the scene ends
        // the run at once, cleanly).
        check_range("episode.goal_tolerance", self.goal_tolerance, 1e-6, 1e6)?;
        check_positive("episode.time_limit", self.time_limit)?;
        check_range("episode.time_limit", self.time_limit, 0.0, 1e5)?;
        // NOTE: at most the longest run: the window in steps (≤ 1e10) and its checkpoints
        // stay far from usize's end.
        check_range("episode.stuck_window", self.stuck_window, 1e-5, 1e5)?;
        check_range("episode.stuck_progress", self.stuck_progress, 0.0, 1e6)
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// d ≤ goal tolerance.
    Reached,
    /// The certificate found a contact (and the run stopped there).
    Collision,
    /// The time limit passed.
    Timeout,
    /// The best distance improved by less than `stuck_progress` over `stuck_window`.
    Stuck,
    /// Guidance found no path for the robot's disc with clearance δ: ended before the first
    /// step.
    Unreachable,
}

impl Outcome {
    /// `"reached"`, `"collision"`, `"timeout"`, `"stuck"` or `"unreachable"`.
    pub fn label(self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Collision => "collision",
            Outcome::Timeout => "timeout",
            Outcome::Stuck => "stuck",
            Outcome::Unreachable => "unreachable",
        }
    }
}

/// What guidance planned for a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum PlanStatus {
    /// No guidance.
    #[default]
    Off,
    /// A path was planned and followed.
    Planned,
    /// No path exists: the run ended `unreachable`.
    Unreachable,
    /// The planning budget ran out: the run went on reactive.
    Undecided,
}

impl PlanStatus {
    /// `"off"`, `"planned"`, `"unreachable"` or `"undecided"`.
    pub fn label(self) -> &'static str {
        match self {
            PlanStatus::Off => "off",
            PlanStatus::Planned => "planned",
            PlanStatus::Unreachable => "unreachable",
            PlanStatus::Undecided => "undecided",
        }
    }
}

/// One step of a run, as handed to an observer (e.g. a trace writer).
#[derive(Debug, Clone, Copy)]
pub struct StepRecord {
    /// Time at the start of the step \[s\].
    pub time: Real,
    /// Pose the controller saw.
    pub pose: Pose,
    /// (sin, cos) of its heading as the plant gave them ([`crate::sim::plant::Plant::heading_trig`]),
    /// what the controller and the wheel model used.
    pub heading_trig: (Real, Real),
    /// What the controller did.
    pub control: ControlOutput,
    /// Minimum clearance over the step's motion (exact where it could matter) \[m\].
    pub clearance: Real,
}

/// Metrics of one episode (SPEC §7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EpisodeResult {
    /// How it ended.
    pub outcome: Outcome,
    /// Simulated time \[s\].
    pub sim_time_s: Real,
    /// Control steps.
    pub steps: usize,
    /// Path length of the robot centre \[m\].
    pub path_length_m: Real,
    /// Final distance to the target \[m\].
    pub final_distance_m: Real,
    /// Final pose.
    pub final_pose: Pose,
    /// Avoidance activations (attraction → avoidance, or a new obstacle).
    pub avoidance_activations: usize,
    /// Changes of mode.
    pub mode_switches: usize,
    /// Largest |wheel acceleration| of the commands \[m/s²\].
    pub max_wheel_accel: Real,
    /// Largest tracking error ‖(xe, ye)‖ during avoidance \[m\].
    pub max_tracking_error_m: Real,
    /// Mean tracking error ‖(xe, ye)‖ over the avoidance steps \[m\] (0 without avoidance).
    pub mean_tracking_error_m: Real,
    /// Mean wall-clock time of one controller step \[ns\], from every
    /// [`crate::sim::closed_loop::TIMING_SAMPLE`]-th call (not deterministic).
    pub controller_step_ns: Real,
    /// Wall-clock time spent planning, replans included \[ms\] (0 without guidance; not
    /// deterministic).
    pub planning_ms: Real,
    /// Length of the first planned path \[m\] (0 without guidance).
    pub planned_length_m: Real,
    /// Replans during the run.
    pub replans: u32,
    /// What guidance planned.
    pub plan: PlanStatus,
    /// Wall-clock time of the whole run, planning included \[ms\]; in a shared world, its
    /// share of the world's steps (not deterministic).
    pub wall_ms: Real,
    /// The clearance certificate.
    pub certificate: CertificateReport,
}

impl EpisodeResult {
    /// The certificate's verdict.
    pub fn verdict(&self) -> Verdict {
        self.certificate.verdict
    }
}

/// Which plant carries the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlantKind {
    /// rapier2d dynamic body (SPEC §6).
    #[default]
    Rapier,
    /// Exact kinematics of eq. (1), obstacles not physical.
    Kinematic,
}

/// One run's simulation settings: what the loop reads of the configuration, the plant, and
/// the seed of its disturbance noise; `&Config` converts into it (rapier plant, seed 0).
#[derive(Debug, Clone, Copy)]
pub struct SimSettings<'a> {
    /// What the plant, the certificate and the loop read of the configuration.
    pub params: SimParams<'a>,
    /// Plant.
    pub plant: PlantKind,
    /// Seed of this run's disturbance noise.
    pub noise_seed: u64,
}

impl<'a> SimSettings<'a> {
    /// The rapier plant, noise seed 0.
    pub fn new(params: SimParams<'a>) -> Self {
        Self { params, plant: PlantKind::Rapier, noise_seed: 0 }
    }
}

/// Runs `map` with a controller of the caller's (any [`Controller`]) on the plant of
/// `settings`, certified and measured like the built-in ones; `observe` sees every step.
/// The controller is reset first.
pub fn run_with<'a>(
    map: &Map,
    settings: impl Into<SimSettings<'a>>,
    controller: &mut dyn Controller,
    observe: impl FnMut(&StepRecord),
) -> EpisodeResult {
    let settings = settings.into();
    let c = &settings.params;
    controller.reset();
    match settings.plant {
        PlantKind::Rapier => {
            run_on(&mut RapierPlant::new(c, map.start, &map.obstacles), map, settings, controller, observe)
        }
        PlantKind::Kinematic => {
            let mut plant = KinematicPlant::new(map.start, c.plant_wheel_base(), c.plant.time_step);
            run_on(&mut plant, map, settings, controller, observe)
        }
    }
}

/// The closed loop on a plant of the caller's: control, step, certify, until an outcome
/// (`settings.plant` is not read).
pub fn run_on<'a, P: Plant>(
    plant: &mut P,
    map: &Map,
    settings: impl Into<SimSettings<'a>>,
    controller: &mut dyn Controller,
    mut observe: impl FnMut(&StepRecord),
) -> EpisodeResult {
    let settings = settings.into();
    let began = Instant::now();
    let start = (plant.pose(), plant.heading_trig());
    let mut run = ClosedLoop::new(map, settings.params, settings.noise_seed, controller, plant.time_step(), start);
    while let Some(wheels) = run.command() {
        plant.set_clearance(run.clearance());
        plant.step_facing(wheels, run.heading_trig());
        let next = plant.pose();
        let bend = plant.bend(run.pose(), next);
        let record = run.advance((next, plant.heading_trig()), bend, |floor| plant.in_contact_given_clearance(floor));
        observe(&record);
    }
    run.finish(began.elapsed().as_secs_f64() * 1e3)
}
