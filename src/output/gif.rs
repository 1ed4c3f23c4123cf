//! An animated GIF of a run (plotters' bitmap backend with its GIF encoder), for READMEs and
//! slides: the obstacles and their convergence circles, the planned path when guided, the
//! path so far coloured by mode, and the robot.

use crate::math::{Real, Vec2};
use crate::output::plot::PlotError;
use crate::paper::hybrid::Mode;
use crate::scenario::Map;
use crate::sim::StepRecord;
use plotters::prelude::*;
use std::path::Path;

/// Picture side \[px\].
const SIDE: u32 = 400;

/// How many frames, how far apart.
#[derive(Debug, Clone, Copy)]
pub struct Animation {
    /// Most frames (evenly spaced steps).
    pub frames: usize,
    /// Time between frames \[ms\].
    pub delay_ms: u32,
}

/// Writes the GIF of `records` on `map` to `path`: the convergence circles of
/// `convergence_radii` (the controller's, see [`crate::interface::ObstacleSet`]), the robot of
/// `body_radius`.
pub fn animate_run(
    map: &Map,
    records: &[StepRecord],
    planned: Option<&[Vec2]>,
    (body_radius, convergence_radii): (Real, &[Real]),
    path: &Path,
    Animation { frames, delay_ms }: Animation,
) -> Result<(), PlotError> {
    let err = |e: &dyn std::fmt::Display| PlotError(e.to_string());
    let mut lo = Vec2::new(map.start.x.min(map.target.x), map.start.y.min(map.target.y));
    let mut hi = Vec2::new(map.start.x.max(map.target.x), map.start.y.max(map.target.y));
    for (o, &rc) in map.obstacles.iter().zip(convergence_radii) {
        lo = lo.inf(&Vec2::new(o.x - rc, o.y - rc));
        hi = hi.sup(&Vec2::new(o.x + rc, o.y + rc));
    }
    for r in records {
        lo = lo.inf(&r.pose.position());
        hi = hi.sup(&r.pose.position());
    }
    let span = (hi - lo).max().max(1e-3) * 1.08;
    let mid = (lo + hi) / 2.0;
    let k = SIDE as Real / span;
    let px = |p: Vec2| -> (i32, i32) {
        (((p.x - mid.x) * k + SIDE as Real / 2.0) as i32, (SIDE as Real / 2.0 - (p.y - mid.y) * k) as i32)
    };
    let scale = |r: Real| ((r * k).round() as i32).max(1) as u32;
    let root = BitMapBackend::gif(path, (SIDE, SIDE), delay_ms).map_err(|e| err(&e))?.into_drawing_area();
    let count = frames.clamp(1, records.len().max(1));
    for f in 0..count {
        let upto = if records.is_empty() { 0 } else { (f * (records.len() - 1)) / (count - 1).max(1) };
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let active = records.get(upto).and_then(|r| r.control.diagnostics.obstacle);
        for (i, o) in map.obstacles.iter().enumerate() {
            let c = px(o.centre());
            let ring = if Some(i) == active {
                RGBColor(239, 108, 0).stroke_width(2)
            } else {
                RGBColor(200, 60, 60).stroke_width(1)
            };
            root.draw(&Circle::new(c, scale(convergence_radii[i]), ring)).map_err(|e| err(&e))?;
            root.draw(&Circle::new(c, scale(o.radius), RGBColor(90, 90, 90).filled())).map_err(|e| err(&e))?;
        }
        if let Some(points) = planned {
            let line: Vec<(i32, i32)> = points.iter().map(|&p| px(p)).collect();
            root.draw(&PathElement::new(line, RGBColor(20, 150, 60).stroke_width(1))).map_err(|e| err(&e))?;
        }
        let mut run: Vec<(i32, i32)> = Vec::new();
        let mut mode = records.first().map(|r| r.control.diagnostics.mode);
        let colour =
            |m: Option<Mode>| if m == Some(Mode::Avoidance) { RGBColor(240, 140, 0) } else { RGBColor(30, 90, 220) };
        for r in records.iter().take(upto + 1) {
            run.push(px(r.pose.position()));
            if Some(r.control.diagnostics.mode) != mode {
                root.draw(&PathElement::new(std::mem::take(&mut run), colour(mode).stroke_width(2)))
                    .map_err(|e| err(&e))?;
                run.push(px(r.pose.position()));
                mode = Some(r.control.diagnostics.mode);
            }
        }
        root.draw(&PathElement::new(run, colour(mode).stroke_width(2))).map_err(|e| err(&e))?;
        root.draw(&Circle::new(px(map.start.position()), 4, GREEN.filled())).map_err(|e| err(&e))?;
        root.draw(&Cross::new(px(map.target.to_vec()), 6, BLACK.stroke_width(2))).map_err(|e| err(&e))?;
        if let Some(r) = records.get(upto) {
            let c = px(r.pose.position());
            let radius = scale(body_radius).max(3);
            root.draw(&Circle::new(c, radius, RGBColor(255, 0, 255).filled())).map_err(|e| err(&e))?;
            let tip = (
                c.0 + (r.pose.heading.cos() * 1.4 * radius as Real) as i32,
                c.1 - (r.pose.heading.sin() * 1.4 * radius as Real) as i32,
            );
            root.draw(&PathElement::new(vec![c, tip], BLACK.stroke_width(2))).map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    Ok(())
}
