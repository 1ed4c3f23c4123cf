//! The text a person reads of the experiments: the `stress` summary, the controllers'
//! comparison, the `sweep` table and the ablation ladder (plain and Markdown). The data
//! structures live in [`crate::experiments`]; this module only renders them.

use crate::config::Config;
use crate::experiments::ablation::AblationRow;
#[cfg(feature = "bench")]
use crate::experiments::bench::QuickBench;
use crate::experiments::check::{MapCheck, Reachability};
use crate::experiments::stress::{ControllerComparison, Distribution, StressReport};
use crate::experiments::sweep::SweepReport;

/// The `stress` summary as text.
pub fn stress_summary(report: &StressReport) -> String {
    let s = &report.summary;
    let b = &report.batch;
    let d = |x: &Distribution, unit: &str, k: f64, prec: usize| {
        format!("median {:.p$} {unit}, p95 {:.p$}, max {:.p$}", x.median * k, x.p95 * k, x.max * k, p = prec)
    };
    let mut text = format!(
        "{} {} maps{}, {} / {} / {}{}{}\n  reached {} ({:.1} %), collisions {}, margin runs {}, timeouts {}, stuck {}\n  path length: {}\n  sim time:    {}\n  min clearance: min {:.4} m, median {:.4}, p95 {:.4}\n  controller step: {}\n  {:.1} episodes/s ({:.2} s wall, {} per rapier world, {} ran alone)",
        s.maps,
        b.density.label(),
        if b.map_set.is_some() { String::new() } else { format!(", {} obstacles", b.obstacles) },
        b.preset.label(),
        b.controller.label(),
        b.selection.label(),
        report.shard.map_or(String::new(), |sh| format!(", shard {sh}")),
        b.map_set.as_ref().map_or(String::new(), |m| format!(", map set of {m}")),
        s.reached,
        100.0 * s.success_rate,
        s.collisions,
        s.margin_runs,
        s.timeouts,
        s.stuck,
        d(&s.path_length_m, "m", 1.0, 4),
        d(&s.sim_time_s, "s", 1.0, 2),
        s.min_clearance_m.min,
        s.min_clearance_m.median,
        s.min_clearance_m.p95,
        d(&s.controller_step_ns, "ns", 1.0, 0),
        report.episodes_per_s,
        report.wall_time_s,
        report.world_batch,
        report.ran_alone,
    );
    if let Some(c) = &report.controllers {
        text.push_str(&controller_comparison(c));
    }
    if !report.unloaded.is_empty() {
        text.push_str(&format!("\n  {} maps did not load (see stderr or `unloaded`)", report.unloaded.len()));
    }
    if s.unreachable > 0 {
        text.push_str(&format!("\n  unreachable {} (no path for the robot's disc)", s.unreachable));
    }
    if let Some(p) = &s.planning {
        text.push_str(&format!(
            "\n  planning: {}, {:.2} % of episode wall time, {} replans{}",
            d(&p.per_episode_ms, "ms", 1.0, 3),
            100.0 * p.share_of_wall_time,
            p.replans,
            if p.undecided > 0 {
                format!(", {} undecided (budget spent, run reactive)", p.undecided)
            } else {
                String::new()
            }
        ));
    }
    if let Some(m) = s.barn_metric_mean {
        let worlds = report.episodes.iter().filter(|e| e.barn_metric.is_some()).count();
        text.push_str(&format!("\n  BARN metric: mean {m:.4} over {worlds} worlds"));
    }
    if let Some(c) = &report.comparison {
        text.push_str(&format!(
            "\n  compare: standard/proposed path ratio median {:.4}, mean {:.4}, proposed shorter on {:.1} % of {} paired maps\n           success proposed {:.1} %, standard {:.1} % ({} collisions)",
            c.ratio_median,
            c.ratio_mean,
            100.0 * c.proposed_shorter_share,
            c.paired_maps,
            100.0 * c.proposed_success_rate,
            100.0 * c.standard_success_rate,
            c.standard_collisions
        ));
    }
    text
}

/// The controllers' comparison as lines of text (`stress --controllers`).
pub fn controller_comparison(c: &ControllerComparison) -> String {
    let mut text = String::from("\n  controllers on the same maps:");
    for (kind, s) in &c.summaries {
        let name = kind.label();
        text.push_str(&format!(
            "\n    {name:<8} reached {:>5.1} %, collisions {}, stuck {}, margin runs {}, path median {:.4} m, step median {:.0} ns",
            100.0 * s.success_rate,
            s.collisions,
            s.stuck,
            s.margin_runs,
            s.path_length_m.median,
            s.controller_step_ns.median
        ));
    }
    text.push_str(&format!("\n    maps where some succeeded and some did not: {}", c.split_maps.len()));
    text
}

/// The `sweep` table as text.
pub fn sweep_table(report: &SweepReport) -> String {
    let mut text = format!(
        "{:>10} {:>7} {:>6} {:>9} {:>10} {:>16} {:>12}\n",
        report.param.label(),
        "tracker",
        "maps",
        "success",
        "collisions",
        "track err (med)",
        "path (med)"
    );
    for r in &report.rows {
        text.push_str(&format!(
            "{:>10} {:>7} {:>6} {:>8.1}% {:>10} {:>14.2} mm {:>10.4} m\n",
            r.level,
            r.tracker.label(),
            r.maps,
            100.0 * r.success_rate,
            r.collisions,
            1000.0 * r.median_tracking_error_m,
            r.median_path_length_m
        ));
    }
    for (tracker, level) in &report.first_level_below_95 {
        match level {
            Some(l) => {
                text.push_str(&format!("{}: success below 95 % from {} = {l}\n", tracker.label(), report.param.label()))
            }
            None => text.push_str(&format!("{}: success stays at or above 95 % over these levels\n", tracker.label())),
        }
    }
    text
}

const HEADERS: [&str; 9] = [
    "row",
    "reached",
    "collisions",
    "stuck",
    "timeouts",
    "margin runs",
    "path median / p95 [m]",
    "min clearance [m]",
    "step median [ns]",
];

/// One row's cells, in the order of [`HEADERS`].
fn cells(r: &AblationRow) -> [String; 9] {
    let s = &r.summary;
    [
        r.label.clone(),
        format!("{} ({:.1} %)", s.reached, 100.0 * s.success_rate),
        s.collisions.to_string(),
        s.stuck.to_string(),
        s.timeouts.to_string(),
        s.margin_runs.to_string(),
        format!("{:.4} / {:.4}", s.path_length_m.median, s.path_length_m.p95),
        format!("{:.4}", s.min_clearance_m.min),
        format!("{:.0}", s.controller_step_ns.median),
    ]
}

/// The rows as a Markdown table (what docs/extensions.md shows).
pub fn ablation_markdown(rows: &[AblationRow]) -> String {
    let mut text = format!("| {} |\n|{}\n", HEADERS.join(" | "), "---|".repeat(HEADERS.len()));
    for r in rows {
        text.push_str(&format!("| {} |\n", cells(r).join(" | ")));
    }
    text
}

/// The rows as an aligned plain-text table.
pub fn ablation_table(rows: &[AblationRow]) -> String {
    let table: Vec<[String; 9]> = rows.iter().map(cells).collect();
    let width = |k: usize| table.iter().map(|c| c[k].chars().count()).chain([HEADERS[k].len()]).max().unwrap_or(0);
    let widths: Vec<usize> = (0..HEADERS.len()).map(width).collect();
    let line = |cells: &[String]| {
        let padded: Vec<String> = cells.iter().zip(&widths).map(|(c, &w)| format!("{c:<w$}")).collect();
        format!("{}\n", padded.join("  ").trim_end())
    };
    let mut text = line(&HEADERS.map(str::to_owned));
    for c in &table {
        text.push_str(&line(c));
    }
    text
}

/// `hybridnav bench`'s figures as text.
#[cfg(feature = "bench")]
pub fn bench_table(b: &QuickBench) -> String {
    let mut text = format!(
        "fuzzy inference     {:8.1} ns\nattraction step     {:8.1} ns\navoidance step      {:8.1} ns\nselection (100)     {:8.1} ns\nselection (100000)  {:8.1} ns\n",
        b.fuzzy_step_ns, b.attraction_step_ns, b.avoidance_step_ns, b.selection_ns_100, b.selection_ns_100000
    );
    for s in &b.scenes {
        text.push_str(&format!(
            "{} ({} steps replayed):\n  hybrid step         {:8.1} ns\n  plant step          {:8.2} µs\n  bare rapier         {:8.2} µs   (plant / bare {:.2})\n  certificate step    {:8.1} ns\n  episode             {:8.0} steps/s\n",
            s.scene, s.steps, s.hybrid_step_ns, s.plant_step_us, s.bare_step_us, s.plant_over_bare, s.certificate_step_ns, s.episode_steps_per_s
        ));
    }
    let w = &b.world_batch;
    text.push_str(&format!(
        "world batch ({} sparse maps, {} steps, one core):\n  K = 1               {:8.1} episodes/s   (physics floor share {:.2})\n  K = {:<4}            {:8.1} episodes/s   (physics floor share {:.2})\n  speed-up            {:8.2}×\n  every pair computed {:8.1} episodes/s   (skipping far pairs: {:.2}×)\n  bare rapier         {:8.0} steps/s alone, {:.0} robot-steps/s shared\n",
        w.maps, w.steps, w.alone_episodes_per_s, w.alone_over_floor, w.world_batch, w.batched_episodes_per_s,
        w.batched_over_floor, w.speedup, w.batched_every_pair_episodes_per_s, w.skip_far_speedup,
        w.floor_alone_steps_per_s, w.floor_batched_steps_per_s
    ));
    text
}

/// `check`'s two lines on map `label` under `config`.
pub fn map_check(label: &str, check: &MapCheck, config: &Config) -> String {
    let (rr, delta) = (config.robot.body_radius, config.selection.safety_margin);
    let mut text = format!(
        "{label}: ok, {} obstacles; {} in {} clusters of overlapping convergence circles; target inside {} convergence circles\n",
        check.obstacles, check.clustered, check.clusters, check.target_inside,
    );
    text.push_str(&match check.reachability {
        Reachability::Reachable(length) => {
            format!("{label}: reachable, shortest path {length:.4} m for the robot's disc with clearance δ\n")
        }
        Reachability::Unreachable => format!(
            "{label}: unreachable: no path from start to target for a disc of radius {rr} m with clearance {delta} m\n"
        ),
        Reachability::Undecided => format!(
            "{label}: reachability undecided: the planner spent its budget of {} work units (guidance.budget)\n",
            config.guidance.budget
        ),
    });
    text
}

/// The `falsify` summary as text.
pub fn falsify_summary(r: &crate::experiments::falsify::FalsifyReport) -> String {
    let best = r.best.as_ref().map_or("none".to_owned(), |b| {
        format!(
            "{:.6} ({} {}, clearance {:.4} m, episode #{})",
            b.value,
            b.episode.outcome.label(),
            b.episode.verdict.label(),
            b.episode.min_clearance_m,
            b.episode.index
        )
    });
    let first = r.first_failure.map_or("none".to_owned(), |f| format!("after {f} episodes"));
    format!(
        "falsify ({}, {}): {} episodes of {} dimensions, population {}, seed {}\n  falsified {}, first {first}; {} runs failed ({} collisions), {} maps impossible\n  base map {:.6}; lowest {best}\n  lowest clearance {:.4} m\n  {:.1} episodes/s ({:.2} s wall)",
        r.method.label(),
        r.objective.label(),
        r.episodes,
        r.dimensions,
        r.population,
        r.seed,
        r.failures,
        r.failed_runs,
        r.collisions,
        r.impossible,
        r.base_value,
        r.lowest_clearance_m,
        r.episodes_per_s,
        r.wall_time_s,
    )
}
