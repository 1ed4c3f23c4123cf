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

/// ln μₖ(x) = −(x − cₖ)²/(2σ²) for `N` Gaussian sets with a common σ.
#[inline]
pub fn log_memberships<const N: usize>(x: Real, centres: &[Real; N], sigma: Real) -> [Real; N] {
    std::array::from_fn(|k| {
        let z = (x - centres[k]) / sigma;
        -0.5 * z * z
    })
}

/// `Some(h)` when `centres` are strictly increasing with a common spacing h (relative
/// tolerance 1e-9), else `None`.
pub fn even_spacing<const N: usize>(centres: &[Real; N]) -> Option<Real> {
    if N < 2 {
        return None;
    }
    let h = (centres[N - 1] - centres[0]) / (N - 1) as Real;
    if h.is_nan() || h <= 0.0 {
        return None;
    }
    let even = centres.windows(2).all(|w| ((w[1] - w[0]) - h).abs() <= 1e-9 * h);
    even.then_some(h)
}

/// Evenly spaced Gaussian sets cₖ = c₀ + k·h with a common σ, evaluated up to a common factor.
///
/// μₖ(x) = A(x)·ρ(x)ᵏ·Kₖ with A = exp(−(x − c₀)²/(2σ²)), ρ = exp(h·(x − c₀)/σ²) and
/// Kₖ = exp(−k²h²/(2σ²)). With the product t-norm A is common to every rule of the input and
/// cancels in the weighted average of eq. (5)–(6), so one `exp` per input is enough.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvenSets<const N: usize> {
    first: Real,
    last: Real,
    rate: Real,
    weights: [Real; N],
}

impl<const N: usize> EvenSets<N> {
    /// The sets of `centres` (which must be evenly spaced by `spacing`) with width `sigma`.
    pub fn new(centres: &[Real; N], spacing: Real, sigma: Real) -> Self {
        let s2 = sigma * sigma;
        let weights = std::array::from_fn(|k| {
            let kh = k as Real * spacing;
            (-0.5 * kh * kh / s2).exp()
        });
        Self { first: centres[0], last: centres[N - 1], rate: spacing / s2, weights }
    }

    /// ρᵏ·Kₖ for x clamped to [c₀, c_{N−1}] (the memberships up to the factor A(x)).
    #[inline]
    pub fn scaled(&self, x: Real) -> [Real; N] {
        let rho = (self.rate * (x.clamp(self.first, self.last) - self.first)).exp();
        let mut power = 1.0;
        std::array::from_fn(|k| {
            let value = power * self.weights[k];
            power *= rho;
            value
        })
    }
}
