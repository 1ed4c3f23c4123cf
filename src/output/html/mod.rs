//! Self-contained HTML pages: the replay of one run (`run --html`) and the report of a batch
//! (`stress --html`). The script, the style and the data are inside the file; the page makes
//! no network request.

use crate::config::Config;
use crate::experiments::stress::{FailureRun, StressReport};
use crate::interface::ObstacleSet;
use crate::math::{Real, Vec2};
use crate::scenario::Map;
use crate::sim::{EpisodeResult, StepRecord};
use serde::Serialize;
use std::collections::BTreeMap;

const REPLAY_JS: &str = include_str!("replay.js");
const REPORT_JS: &str = include_str!("report.js");
const STYLE: &str = include_str!("style.css");

/// Most frames a replay keeps (evenly spaced steps): a 120 s episode at 10 ms is 12 000.
pub const MAX_FRAMES: usize = 20_000;

/// One episode as the replay script reads it: the scene, then one column per quantity.
#[derive(Debug, Clone, Serialize)]
pub struct ReplayData {
    title: String,
    outcome: &'static str,
    verdict: &'static str,
    /// `null` without obstacles.
    min_clearance: Option<Real>,
    min_clearance_time: Real,
    delta: Real,
    rr: Real,
    /// Time between frames \[s\].
    dt: Real,
    /// (x, y, radius, convergence radius) per obstacle.
    obstacles: Vec<[Real; 4]>,
    start: [Real; 3],
    target: [Real; 2],
    plan: Option<Vec<[Real; 2]>>,
    x: Vec<Real>,
    y: Vec<Real>,
    h: Vec<Real>,
    /// 0 attraction, 1 avoidance.
    mode: Vec<u8>,
    /// Active obstacle, −1 for none.
    obs: Vec<i64>,
    /// +1 clockwise, −1 counter-clockwise, 0 none.
    dir: Vec<i8>,
    clr: Vec<Option<Real>>,
    xe: Vec<Option<Real>>,
    ye: Vec<Option<Real>>,
    vr: Vec<Real>,
    vl: Vec<Real>,
}

/// Rounds to `digits` decimals: millimetre paths need no more, and the file stays small.
fn round(v: Real, digits: i32) -> Real {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}

impl ReplayData {
    /// The replay of `records` (every step of a run, or every `stride`-th) on `map` under
    /// `config`, with the planned path when guided.
    pub fn new(
        title: &str,
        map: &Map,
        config: &Config,
        result: &EpisodeResult,
        records: &[StepRecord],
        plan: Option<&[Vec2]>,
    ) -> Self {
        let stride = records.len().div_ceil(MAX_FRAMES).max(1);
        let frames: Vec<&StepRecord> = records.iter().step_by(stride).collect();
        let set = ObstacleSet::for_map(map, config);
        let c = &result.certificate;
        let finite = |v: Real, d: i32| v.is_finite().then(|| round(v, d));
        let mut data = Self {
            title: title.to_string(),
            outcome: result.outcome.label(),
            verdict: c.verdict.label(),
            min_clearance: c.min_clearance.is_finite().then_some(c.min_clearance),
            min_clearance_time: c.min_clearance_time,
            delta: config.selection.safety_margin,
            rr: config.robot.body_radius,
            dt: match frames.as_slice() {
                [a, b, ..] => b.time - a.time,
                _ => config.plant.time_step,
            },
            obstacles: map
                .obstacles
                .iter()
                .enumerate()
                .map(|(i, o)| [o.x, o.y, o.radius, set.convergence_radius(i)])
                .collect(),
            start: [map.start.x, map.start.y, map.start.heading],
            target: [map.target.x, map.target.y],
            plan: plan.map(|p| p.iter().map(|q| [round(q.x, 5), round(q.y, 5)]).collect()),
            x: Vec::new(),
            y: Vec::new(),
            h: Vec::new(),
            mode: Vec::new(),
            obs: Vec::new(),
            dir: Vec::new(),
            clr: Vec::new(),
            xe: Vec::new(),
            ye: Vec::new(),
            vr: Vec::new(),
            vl: Vec::new(),
        };
        for r in &frames {
            let k = &r.control;
            data.x.push(round(r.pose.x, 5));
            data.y.push(round(r.pose.y, 5));
            data.h.push(round(r.pose.heading, 4));
            data.mode.push((k.diagnostics.mode == crate::paper::hybrid::Mode::Avoidance) as u8);
            data.obs.push(k.diagnostics.obstacle.map_or(-1, |i| i as i64));
            data.dir.push(match k.diagnostics.direction {
                Some(crate::paper::limit_cycle::Direction::Clockwise) => 1,
                Some(crate::paper::limit_cycle::Direction::CounterClockwise) => -1,
                None => 0,
            });
            data.clr.push(finite(r.clearance, 6));
            data.xe.push(k.diagnostics.tracking.and_then(|e| finite(e.x_e, 5)));
            data.ye.push(k.diagnostics.tracking.and_then(|e| finite(e.y_e, 5)));
            data.vr.push(round(k.wheels.right, 4));
            data.vl.push(round(k.wheels.left, 4));
        }
        if frames.is_empty() {
            // A run with no step (unreachable) still shows its scene at the start.
            data.x.push(map.start.x);
            data.y.push(map.start.y);
            data.h.push(map.start.heading);
            data.mode.push(0);
            data.obs.push(-1);
            data.dir.push(0);
            data.clr.push(None);
            data.xe.push(None);
            data.ye.push(None);
            data.vr.push(0.0);
            data.vl.push(0.0);
        }
        data
    }
}

/// JSON safe inside a `<script>` element: no `<` at all (`\u003c` is the same string).
fn embed<T: Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap_or_else(|_| "null".into()).replace('<', "\\u003c")
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

const ERRORS: &str = "window.addEventListener('error', (e) => { document.body.dataset.error = String(e.message); });";

/// The replay page of one run.
pub fn replay_page(data: &ReplayData) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title><style>{STYLE}</style></head>\n<body>\n<script>{ERRORS}</script>\n<div id=\"hn-replay\" class=\"hn-replay\"></div>\n<script type=\"application/json\" id=\"hn-data\">{data}</script>\n<script>{REPLAY_JS}\nhnStart();</script>\n</body></html>\n",
        title = escape(&data.title),
        data = embed(data),
    )
}

/// The report page of a batch, with a replay of each failure in `failures` (by episode index).
pub fn report_page(report: &StressReport, text: &str, failures: &BTreeMap<usize, ReplayData>) -> String {
    episodes_page("hybridnav stress report", text, "", report, failures)
}

/// The report page of a search: its summary, the search curve (`curve_svg`, drawn by
/// [`crate::output::plot::plot_search`]), and a table of the failing `episodes` it kept, each
/// with its replay in `failures`.
pub fn falsify_page(
    text: &str,
    curve_svg: &str,
    episodes: &[crate::experiments::stress::EpisodeRecord],
    failures: &BTreeMap<usize, ReplayData>,
) -> String {
    #[derive(serde::Serialize)]
    struct Rows<'a> {
        episodes: &'a [crate::experiments::stress::EpisodeRecord],
    }
    let figure = format!("<figure class=\"hn-curve\" id=\"hn-curve\">{curve_svg}</figure>\n");
    episodes_page("hybridnav falsify report", text, &figure, &Rows { episodes }, failures)
}

/// A page of `text`, an optional `figure` (trusted HTML), the histograms and sortable table of
/// `report.episodes`, and a replay of each failure in `failures`.
fn episodes_page(
    title: &str,
    text: &str,
    figure: &str,
    report: &impl serde::Serialize,
    failures: &BTreeMap<usize, ReplayData>,
) -> String {
    let failures: BTreeMap<String, &ReplayData> = failures.iter().map(|(k, v)| (k.to_string(), v)).collect();
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title><style>{STYLE}</style></head>\n<body>\n<script>{ERRORS}</script>\n<h1>{title}</h1>\n<pre class=\"hn-summary\" id=\"hn-summary\">{summary}</pre>\n{figure}<div class=\"hn-hists\"><canvas id=\"hn-hist-path\" width=\"420\" height=\"160\"></canvas><canvas id=\"hn-hist-clearance\" width=\"420\" height=\"160\"></canvas></div>\n<h2>Episodes</h2><p>Click a column to sort; failures are shaded, with a replay.</p>\n<table id=\"hn-table\" class=\"hn-table\"></table>\n<h2>Replay</h2>\n<div id=\"hn-replay\" class=\"hn-replay\"><p>Choose a failure's replay in the table.</p></div>\n<script type=\"application/json\" id=\"hn-report\">{report}</script>\n<script type=\"application/json\" id=\"hn-failures\">{failures}</script>\n<script>{REPLAY_JS}\n{REPORT_JS}\nhnReport();</script>\n</body></html>\n",
        summary = escape(text),
        report = embed(report),
        failures = embed(&failures),
    )
}

/// The replays of failing episodes run again with their steps kept
/// ([`crate::experiments::stress::rerun_failures`]), by batch index.
pub fn failure_replays(runs: &[FailureRun]) -> BTreeMap<usize, ReplayData> {
    runs.iter()
        .map(|run| {
            let r = &run.record;
            let name = r.map.clone().unwrap_or_else(|| format!("map {} (seed {})", r.index, r.seed));
            let title = format!("{name}: {}, {}", run.result.outcome.label(), run.result.certificate.verdict.label());
            let planned = run.planned.as_ref().map(|l| l.points());
            let config = &run.settings.config;
            (r.index, ReplayData::new(&title, run.map, config, &run.result, &run.steps, planned))
        })
        .collect()
}
