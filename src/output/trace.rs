//! Per-step trace of a run as CSV (`hybridnav run --trace FILE.csv`).

use crate::sim::episode::StepRecord;
use std::io::Write;

/// The CSV header.
pub const TRACE_HEADER: &str =
    "time_s,x_m,y_m,heading_rad,vr_mps,vl_mps,mode,obstacle,direction,x_e_m,y_e_m,alpha_e_rad,clearance_m";

/// Writes `records` as CSV with [`TRACE_HEADER`].
pub fn write_trace(out: &mut impl Write, records: &[StepRecord]) -> std::io::Result<()> {
    writeln!(out, "{TRACE_HEADER}")?;
    for r in records {
        let c = &r.control;
        let obstacle = c.obstacle.map_or(String::new(), |i| i.to_string());
        let direction = c.direction.map_or("", |d| d.label());
        let (xe, ye, ae) = c.tracking.map_or((String::new(), String::new(), String::new()), |e| {
            (format!("{:.6}", e.x_e), format!("{:.6}", e.y_e), format!("{:.6}", e.alpha_e))
        });
        writeln!(
            out,
            "{:.4},{:.6},{:.6},{:.6},{:.6},{:.6},{},{},{},{},{},{},{:.6}",
            r.time,
            r.pose.x,
            r.pose.y,
            r.pose.heading,
            c.wheels.right,
            c.wheels.left,
            c.mode.label(),
            obstacle,
            direction,
            xe,
            ye,
            ae,
            r.clearance
        )?;
    }
    Ok(())
}
