//! What a run reports: the JSON object of `hybridnav run --json` and the human summary.

use crate::config::Preset;
use crate::harness::ControllerKind;
use crate::paper::action_selection::SelectionRule;
use crate::sim::{EpisodeResult, Outcome, Verdict};
use serde::Serialize;

/// The `--json` object of one run (keys are part of the CLI contract).
#[derive(Debug, Clone, Serialize)]
pub struct RunReport<'a> {
    /// Map name.
    pub map: &'a str,
    /// `reached|collision|timeout|stuck|unreachable`.
    pub outcome: Outcome,
    /// `clear|margin|collision`.
    pub verdict: Verdict,
    /// `proposed|standard`.
    pub selection: SelectionRule,
    /// `hybrid|fuzzy|dwa`.
    pub controller: ControllerKind,
    /// `paper|hybridnav`: the preset the config was read over.
    pub preset: Preset,
    /// Simulated time \[s\].
    pub sim_time_s: f64,
    /// Control steps.
    pub steps: usize,
    /// Path length \[m\].
    pub path_length_m: f64,
    /// Final distance to the target \[m\].
    pub final_distance_m: f64,
    /// Minimum clearance over continuous time \[m\] (`null`: no obstacles).
    #[serde(serialize_with = "crate::math::infinity_as_null::serialize")]
    pub min_clearance_m: f64,
    /// When \[s\].
    pub min_clearance_time_s: f64,
    /// Steps whose motion came closer than δ.
    pub margin_violation_steps: usize,
    /// Avoidance activations.
    pub avoidance_activations: usize,
    /// Mode switches.
    pub mode_switches: usize,
    /// Largest wheel acceleration \[m/s²\].
    pub max_wheel_accel: f64,
    /// Largest tracking error during avoidance \[m\].
    pub max_tracking_error_m: f64,
    /// Mean controller step \[ns\] (wall clock).
    pub controller_step_ns: f64,
    /// Wall-clock time of the whole run, planning included \[ms\] (not deterministic).
    pub wall_ms: f64,
    /// First contact, if any.
    pub contact: Option<crate::sim::Contact>,
    /// Under guidance: the first planned path's length \[m\], the planning time \[ms\] (wall
    /// clock) and the replans (`null` without guidance).
    pub guidance: Option<GuidanceReport>,
}

/// What guidance planned in one run.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct GuidanceReport {
    /// `planned`, `unreachable` or `undecided` (the budget ran out; the run went on reactive).
    pub plan: crate::sim::PlanStatus,
    /// Length of the first plan \[m\] (0 unless planned).
    pub planned_length_m: f64,
    /// Planning time, replans included \[ms\].
    pub planning_ms: f64,
    /// Replans.
    pub replans: u32,
}

impl<'a> RunReport<'a> {
    /// The report of `result` on map `map`.
    pub fn new(
        map: &'a str,
        preset: Preset,
        selection: SelectionRule,
        controller: ControllerKind,
        result: &EpisodeResult,
    ) -> Self {
        let c = &result.certificate;
        Self {
            map,
            outcome: result.outcome,
            verdict: c.verdict,
            selection,
            controller,
            preset,
            sim_time_s: result.sim_time_s,
            steps: result.steps,
            path_length_m: result.path_length_m,
            final_distance_m: result.final_distance_m,
            min_clearance_m: c.min_clearance,
            min_clearance_time_s: c.min_clearance_time,
            margin_violation_steps: c.margin_violation_steps,
            avoidance_activations: result.avoidance_activations,
            mode_switches: result.mode_switches,
            max_wheel_accel: result.max_wheel_accel,
            max_tracking_error_m: result.max_tracking_error_m,
            controller_step_ns: result.controller_step_ns,
            wall_ms: result.wall_ms,
            contact: c.contact,
            guidance: (result.plan != crate::sim::PlanStatus::Off).then_some(GuidanceReport {
                plan: result.plan,
                planned_length_m: result.planned_length_m,
                planning_ms: result.planning_ms,
                replans: result.replans,
            }),
        }
    }

    /// One JSON object on one line.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }

    /// A short human summary.
    pub fn to_text(&self) -> String {
        let mut text = format!(
            "{}: {} ({}), verdict {}\n  {} / {} / {}: {:.2} s, {} steps, path {:.4} m, final distance {:.4} m\n  min clearance {:.4} m at {:.2} s, {} margin steps, {} avoidance activations, {} mode switches\n  controller step {:.0} ns",
            self.map,
            self.outcome.label(),
            match self.outcome {
                Outcome::Reached => "target reached",
                Outcome::Unreachable => "no path for the robot's disc",
                _ => "target not reached",
            },
            self.verdict.label(),
            self.preset.label(),
            self.controller.label(),
            self.selection.label(),
            self.sim_time_s,
            self.steps,
            self.path_length_m,
            self.final_distance_m,
            self.min_clearance_m,
            self.min_clearance_time_s,
            self.margin_violation_steps,
            self.avoidance_activations,
            self.mode_switches,
            self.controller_step_ns,
        );
        if let Some(g) = self.guidance {
            text.push_str(&format!(
                "\n  guidance: {}, planned path {:.4} m, planning {:.3} ms, {} replans",
                g.plan.label(),
                g.planned_length_m,
                g.planning_ms,
                g.replans
            ));
        }
        if let Some(c) = self.contact {
            text.push_str(&format!(
                "\n  contact with obstacle {} at {:.3} s, robot at ({:.4}, {:.4})",
                c.obstacle, c.time, c.x, c.y
            ));
        }
        text
    }
}
