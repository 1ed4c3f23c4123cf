//! The fuzzy controller's control surface: (VR, VL) over the (d, φ) grid of its domains.

use crate::math::Real;
use crate::paper::attraction::AttractionController;

/// One grid point of the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// Distance d \[m\].
    pub d: Real,
    /// Bearing φ \[rad\].
    pub phi: Real,
    /// Right wheel VR \[m/s\].
    pub vr: Real,
    /// Left wheel VL \[m/s\].
    pub vl: Real,
}

/// The surface on a `resolution` × `resolution` grid spanning the controller's domains
/// (row-major: d outer, φ inner). `resolution` must be ≥ 2.
pub fn control_surface(
    controller: &AttractionController,
    d_range: (Real, Real),
    phi_range: (Real, Real),
    resolution: usize,
) -> Vec<SurfacePoint> {
    let n = resolution.max(2);
    let step = |(lo, hi): (Real, Real), k: usize| lo + (hi - lo) * k as Real / (n - 1) as Real;
    let mut points = Vec::with_capacity(n * n);
    for i in 0..n {
        let d = step(d_range, i);
        for j in 0..n {
            let phi = step(phi_range, j);
            let w = controller.command_for(crate::paper::attraction::TargetInputs { distance: d, bearing: phi });
            points.push(SurfacePoint { d, phi, vr: w.right, vl: w.left });
        }
    }
    points
}

/// The surface as CSV with columns `d,phi,vr,vl`.
pub fn surface_csv(points: &[SurfacePoint]) -> String {
    let mut csv = String::from("d,phi,vr,vl\n");
    for p in points {
        csv.push_str(&format!("{:.6},{:.6},{:.6},{:.6}\n", p.d, p.phi, p.vr, p.vl));
    }
    csv
}
