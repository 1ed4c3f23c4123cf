//! SVG plots (plotters): a run's path over its map, and the fuzzy control surface.

use crate::experiments::surface::SurfacePoint;
use crate::math::Real;
use crate::paper::hybrid::Mode;
use crate::scenario::Map;
use crate::sim::StepRecord;
use plotters::prelude::*;

/// A plotting failure (the message of plotters' backend error).
#[derive(Debug, thiserror::Error)]
#[error("cannot draw the plot: {0}")]
pub struct PlotError(pub(crate) String);

fn err(e: impl std::fmt::Display) -> PlotError {
    PlotError(e.to_string())
}

fn circle_points(cx: Real, cy: Real, r: Real) -> Vec<(Real, Real)> {
    (0..=72)
        .map(|k| {
            let t = k as Real / 72.0 * std::f64::consts::TAU;
            (cx + r * t.cos(), cy + r * t.sin())
        })
        .collect()
}

/// The map (obstacles filled, their convergence circles Rc = Rr + Ro + δ outlined), start,
/// target and the robot's path coloured by mode (blue attraction, orange avoidance), and the
/// planned path under guidance (dashed green) when given, as SVG.
pub fn plot_run(
    map: &Map,
    records: &[StepRecord],
    planned: Option<&[crate::math::Vec2]>,
    body_radius: Real,
    safety_margin: Real,
    title: &str,
) -> Result<String, PlotError> {
    let mut xs: Vec<Real> = vec![map.start.x, map.target.x];
    let mut ys: Vec<Real> = vec![map.start.y, map.target.y];
    for o in &map.obstacles {
        let rc = o.convergence_radius(body_radius, safety_margin);
        xs.extend([o.x - rc, o.x + rc]);
        ys.extend([o.y - rc, o.y + rc]);
    }
    for r in records {
        xs.push(r.pose.x);
        ys.push(r.pose.y);
    }
    let (x0, x1) = xs.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let (y0, y1) = ys.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
    let span = (x1 - x0).max(y1 - y0).max(1e-3) * 1.08;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (xr, yr) = ((cx - span / 2.0)..(cx + span / 2.0), (cy - span / 2.0)..(cy + span / 2.0));

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 720)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(xr, yr)
            .map_err(err)?;
        chart.configure_mesh().x_desc("x [m]").y_desc("y [m]").draw().map_err(err)?;
        for o in &map.obstacles {
            let rc = o.convergence_radius(body_radius, safety_margin);
            chart
                .draw_series(std::iter::once(Polygon::new(
                    circle_points(o.x, o.y, o.radius),
                    RGBColor(90, 90, 90).filled(),
                )))
                .map_err(err)?;
            chart
                .draw_series(LineSeries::new(circle_points(o.x, o.y, rc), RGBColor(200, 60, 60).stroke_width(1)))
                .map_err(err)?;
        }
        if let Some(points) = planned {
            let style = RGBColor(20, 150, 60).stroke_width(1);
            chart.draw_series(DashedLineSeries::new(points.iter().map(|p| (p.x, p.y)), 4, 3, style)).map_err(err)?;
        }
        let mut segment: Vec<(Real, Real)> = Vec::new();
        let mut mode = records.first().map(|r| r.control.diagnostics.mode);
        let colour = |m: Option<Mode>| match m {
            Some(Mode::Avoidance) => RGBColor(240, 140, 0),
            _ => RGBColor(30, 90, 220),
        };
        for r in records {
            if Some(r.control.diagnostics.mode) != mode {
                segment.push((r.pose.x, r.pose.y));
                chart.draw_series(LineSeries::new(segment.drain(..), colour(mode).stroke_width(2))).map_err(err)?;
                mode = Some(r.control.diagnostics.mode);
            }
            segment.push((r.pose.x, r.pose.y));
        }
        if let Some(last) = records.last() {
            segment.push((last.pose.x, last.pose.y));
        }
        chart.draw_series(LineSeries::new(segment, colour(mode).stroke_width(2))).map_err(err)?;
        chart.draw_series(std::iter::once(Circle::new((map.start.x, map.start.y), 5, GREEN.filled()))).map_err(err)?;
        chart
            .draw_series(std::iter::once(Cross::new((map.target.x, map.target.y), 7, BLACK.stroke_width(2))))
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

fn heat(v: Real, lo: Real, hi: Real) -> RGBColor {
    let t = if hi > lo { ((v - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.5 };
    RGBColor((255.0 * t) as u8, (80.0 + 100.0 * (1.0 - (2.0 * t - 1.0).abs())) as u8, (255.0 * (1.0 - t)) as u8)
}

/// Two heat maps, VR and VL over (d, φ), as SVG; `resolution` is the grid size of `points`.
pub fn plot_surface(points: &[SurfacePoint], resolution: usize) -> Result<String, PlotError> {
    let n = resolution.max(2);
    let (d0, d1) = (points.first().map_or(0.0, |p| p.d), points.last().map_or(1.0, |p| p.d));
    let (p0, p1) = (points.first().map_or(-1.0, |p| p.phi), points.last().map_or(1.0, |p| p.phi));
    let (lo, hi) = points
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), p| (a.min(p.vr.min(p.vl)), b.max(p.vr.max(p.vl))));
    let (hd, hp) = ((d1 - d0) / (n - 1) as Real, (p1 - p0) / (n - 1) as Real);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1200, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let panels = root.split_evenly((1, 2));
        for (panel, (name, pick)) in panels.iter().zip([("VR [m/s]", 0usize), ("VL [m/s]", 1)]) {
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("{name}  (range {lo:.3} .. {hi:.3}, blue → red)"), ("sans-serif", 16))
                .margin(12)
                .x_label_area_size(36)
                .y_label_area_size(48)
                .build_cartesian_2d((p0 - hp / 2.0)..(p1 + hp / 2.0), (d0 - hd / 2.0)..(d1 + hd / 2.0))
                .map_err(err)?;
            chart.configure_mesh().x_desc("phi [rad]").y_desc("d [m]").draw().map_err(err)?;
            chart
                .draw_series(points.iter().map(|p| {
                    let v = if pick == 0 { p.vr } else { p.vl };
                    Rectangle::new(
                        [(p.phi - hp / 2.0, p.d - hd / 2.0), (p.phi + hp / 2.0, p.d + hd / 2.0)],
                        heat(v, lo, hi).filled(),
                    )
                }))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// Success rate against level, one line per tracker, as SVG.
pub fn plot_sweep(report: &crate::experiments::sweep::SweepReport) -> Result<String, PlotError> {
    let levels: Vec<Real> = report.rows.iter().map(|r| r.level).collect();
    let (lo, hi) = levels.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), &l| (a.min(l), b.max(l)));
    let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 1.0, hi + 1.0) };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("success rate against {}", report.param.label()), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(lo..hi, 0.0..100.0)
            .map_err(err)?;
        chart.configure_mesh().x_desc(report.param.label()).y_desc("success [%]").draw().map_err(err)?;
        let colours = [RGBColor(30, 90, 220), RGBColor(220, 60, 40), RGBColor(40, 160, 60)];
        for (k, (tracker, _)) in report.first_level_below_95.iter().enumerate() {
            let colour = colours[k % colours.len()];
            let points: Vec<(Real, Real)> = report
                .rows
                .iter()
                .filter(|r| &r.tracker == tracker)
                .map(|r| (r.level, 100.0 * r.success_rate))
                .collect();
            chart
                .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))
                .map_err(err)?
                .label(tracker.label())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled()))).map_err(err)?;
        }
        chart.configure_series_labels().background_style(WHITE).border_style(BLACK).draw().map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// A search's curve as SVG: the lowest value so far (a line) and each generation's lowest
/// (points) against the episodes run, with the base map's value as a dashed line.
pub fn plot_search(report: &crate::experiments::falsify::FalsifyReport) -> Result<String, PlotError> {
    let line: Vec<(Real, Real)> = report
        .generations
        .iter()
        .step_by(report.generations.len().div_ceil(2000).max(1))
        .filter(|g| g.best_so_far.is_finite())
        .map(|g| (g.episodes as Real, g.best_so_far))
        .collect();
    // At most about 2000 generations' points, evenly thinned: the page stays small.
    let stride = report.generations.len().div_ceil(2000).max(1);
    let points: Vec<(Real, Real)> = report
        .generations
        .iter()
        .step_by(stride)
        .filter(|g| g.lowest.is_finite())
        .map(|g| (g.episodes as Real, g.lowest))
        .collect();
    let values = points.iter().map(|p| p.1).chain([report.base_value]);
    let (lo, hi) = values.fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let pad = ((hi - lo) * 0.05).max(1e-6);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 400)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{} search: lowest {} so far", report.method.label(), report.objective.label()),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..(report.episodes.max(1) as Real), (lo - pad)..(hi + pad))
            .map_err(err)?;
        chart.configure_mesh().x_desc("episodes").y_desc(report.objective.label()).draw().map_err(err)?;
        let blue = RGBColor(30, 90, 220);
        chart
            .draw_series(LineSeries::new(line, blue.stroke_width(2)))
            .map_err(err)?
            .label("lowest so far")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], blue.stroke_width(2)));
        let grey = RGBColor(120, 120, 120);
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, grey.filled()))).map_err(err)?;
        let red = RGBColor(220, 60, 40);
        let base = vec![(0.0, report.base_value), (report.episodes as Real, report.base_value)];
        chart
            .draw_series(LineSeries::new(base, red.stroke_width(1)))
            .map_err(err)?
            .label("base map")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], red.stroke_width(1)));
        chart.configure_series_labels().background_style(WHITE).border_style(BLACK).draw().map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}
