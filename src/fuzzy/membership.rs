//! Gaussian membership functions (Figures 5–6; parameters fixed by SPEC §2).

use crate::math::Real;

/// μ(x) = exp(−(x − c)² / (2σ²)).
#[inline]
pub fn gaussian(x: Real, centre: Real, sigma: Real) -> Real {
    let z = (x - centre) / sigma;
    (-0.5 * z * z).exp()
}

/// σ for evenly spaced sets whose neighbours cross at 0.5: σ = spacing / (2·√(2 ln 2)).
pub fn sigma_for_spacing(spacing: Real) -> Real {
    spacing / (2.0 * (2.0 * std::f64::consts::LN_2).sqrt())
}

/// Memberships of `x` in `N` Gaussian sets with a common σ, written into `out`.
///
/// When the centres are evenly spaced (`spacing` is `Some(h)`), only two `exp` calls are
/// made: μₖ₊₁ = μₖ·rₖ with rₖ₊₁ = rₖ·q, rₖ = exp(h(x − cₖ)/σ² − h²/(2σ²)), q = exp(−h²/σ²).
/// Otherwise each membership is evaluated directly.
#[inline]
pub fn memberships<const N: usize>(
    x: Real,
    centres: &[Real; N],
    sigma: Real,
    spacing: Option<Real>,
    out: &mut [Real; N],
) {
    match spacing {
        Some(h) => {
            let inv_var = 1.0 / (sigma * sigma);
            let e0 = x - centres[0];
            let mut mu = (-0.5 * e0 * e0 * inv_var).exp();
            let mut ratio = ((h * e0 - 0.5 * h * h) * inv_var).exp();
            let q = (-h * h * inv_var).exp();
            for slot in out.iter_mut() {
                *slot = mu;
                mu *= ratio;
                ratio *= q;
            }
        }
        None => {
            for (slot, &c) in out.iter_mut().zip(centres) {
                *slot = gaussian(x, c, sigma);
            }
        }
    }
}

/// `Some(h)` when `centres` are strictly increasing with a common spacing h (relative
/// tolerance 1e-9), else `None`.
pub fn even_spacing<const N: usize>(centres: &[Real; N]) -> Option<Real> {
    if N < 2 {
        return None;
    }
    let h = (centres[N - 1] - centres[0]) / (N - 1) as Real;
    if !(h > 0.0) {
        return None;
    }
    let even = centres.windows(2).all(|w| ((w[1] - w[0]) - h).abs() <= 1e-9 * h);
    even.then_some(h)
}
