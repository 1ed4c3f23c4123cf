//! Per-step trace of a run as CSV (`hybridnav run --trace FILE.csv`).

use crate::sim::StepRecord;
use std::io::Write;

/// The CSV header.
pub const TRACE_HEADER: &str =
    "time_s,x_m,y_m,heading_rad,vr_mps,vl_mps,mode,obstacle,direction,x_e_m,y_e_m,alpha_e_rad,clearance_m";

/// Writes `records` as CSV with [`TRACE_HEADER`].
pub fn write_trace(out: &mut impl Write, records: &[StepRecord]) -> std::io::Result<()> {
    writeln!(out, "{TRACE_HEADER}")?;
    for r in records {
        write_row(out, r)?;
    }
    Ok(())
}

/// A trace written while the run goes: the header at once, a row per step, so that a run of
/// 10¹⁰ steps streams to disk instead of filling memory. The first I/O error is kept and
/// reported by [`TraceWriter::finish`]; rows after it are dropped.
pub struct TraceWriter<W: Write> {
    out: W,
    error: Option<std::io::Error>,
}

impl<W: Write> TraceWriter<W> {
    /// Writes the header to `out`.
    pub fn new(mut out: W) -> Self {
        let error = writeln!(out, "{TRACE_HEADER}").err();
        Self { out, error }
    }

    /// Appends one step.
    pub fn write(&mut self, record: &StepRecord) {
        if self.error.is_none() {
            self.error = write_row(&mut self.out, record).err();
        }
    }

    /// Flushes, and returns the first error met.
    pub fn finish(mut self) -> std::io::Result<()> {
        match self.error.take() {
            Some(e) => Err(e),
            None => self.out.flush(),
        }
    }
}

/// One CSV row.
fn write_row(out: &mut impl Write, r: &StepRecord) -> std::io::Result<()> {
    {
        let c = &r.control;
        let obstacle = c.diagnostics.obstacle.map_or(String::new(), |i| i.to_string());
        let direction = c.diagnostics.direction.map_or("", |d| d.label());
        let (xe, ye, ae) = c.diagnostics.tracking.map_or((String::new(), String::new(), String::new()), |e| {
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
            c.diagnostics.mode.label(),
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
