//! Zero-order Sugeno inference, eq. (5)–(6), over the 5×7 rule base.

use super::membership::{EvenSets, even_spacing, log_memberships};
use super::params::{FuzzyParams, TNorm};
use super::rules::{ANGLE_SETS, DISTANCE_SETS, RuleTable};
use crate::math::Real;
use crate::paper::robot::WheelSpeeds;

/// The precomputed fuzzy controller: memberships, consequent values in m/s, t-norm.
#[derive(Debug, Clone)]
pub struct SugenoInference {
    d_centres: [Real; DISTANCE_SETS],
    d_sigma: Real,
    phi_centres: [Real; ANGLE_SETS],
    phi_sigma: Real,
    /// y_ij of Table 1 in m/s.
    right: [[Real; ANGLE_SETS]; DISTANCE_SETS],
    /// z_ij of Table 2 in m/s.
    left: [[Real; ANGLE_SETS]; DISTANCE_SETS],
    t_norm: TNorm,
    even: Option<(EvenSets<DISTANCE_SETS>, EvenSets<ANGLE_SETS>)>,
}

fn table_values(table: &RuleTable, levels: &[Real; 5], scale: Real) -> [[Real; ANGLE_SETS]; DISTANCE_SETS] {
    table.map(|row| row.map(|level| levels[level.index()] * scale))
}

/// Whether ρᵏ·Kₖ of [`EvenSets`] stays within f64 over the domain: its largest exponent is
/// (N − 1)²·h²/σ² (ρ^(N−1) at the far end), so narrow sets (σφ below about 0.12 rad for the
/// default centres) overflow to ∞ and give ∞·0 = NaN. Those take the log-domain path.
fn fits_in_f64<const N: usize>(spacing: Real, sigma: Real) -> bool {
    let span = (N - 1) as Real * spacing / sigma;
    span * span < 600.0
}

impl SugenoInference {
    /// Builds the inference from the configuration; `nav_speed` scales the consequents \[m/s\].
    pub fn new(config: &FuzzyParams, nav_speed: Real) -> Self {
        Self {
            d_centres: config.distance_centres,
            d_sigma: config.distance_sigma,
            phi_centres: config.angle_centres,
            phi_sigma: config.angle_sigma,
            right: table_values(&config.right_table, &config.levels, nav_speed),
            left: table_values(&config.left_table, &config.levels, nav_speed),
            t_norm: config.t_norm,
            even: match (even_spacing(&config.distance_centres), even_spacing(&config.angle_centres), config.t_norm) {
                (Some(hd), Some(hp), TNorm::Product)
                    if fits_in_f64::<DISTANCE_SETS>(hd, config.distance_sigma)
                        && fits_in_f64::<ANGLE_SETS>(hp, config.angle_sigma) =>
                {
                    Some((
                        EvenSets::new(&config.distance_centres, hd, config.distance_sigma),
                        EvenSets::new(&config.angle_centres, hp, config.angle_sigma),
                    ))
                }
                _ => None,
            },
        }
    }

    /// Whether the one-`exp`-per-input form and the bilinear sums are used (product t-norm,
    /// evenly spaced sets, and σ wide enough that ρᵏ stays finite); otherwise every strength is
    /// evaluated in the log domain.
    pub fn uses_fast_path(&self) -> bool {
        self.even.is_some()
    }

    /// (VR, VL) for inputs `d` \[m\] and `phi` \[rad\], each clamped to its sets' domain.
    ///
    /// eq. (5)–(6): VR = Σ wᵢⱼ yᵢⱼ / Σ wᵢⱼ, VL = Σ wᵢⱼ zᵢⱼ / Σ wᵢⱼ. With the product t-norm
    /// wᵢⱼ = μAᵢ(d)·μBⱼ(φ) is an outer product, so each sum is the bilinear form μd·Y·μφ.
    #[inline]
    pub fn evaluate(&self, d: Real, phi: Real) -> WheelSpeeds {
        if let Some((d_sets, phi_sets)) = &self.even {
            return self.bilinear(&d_sets.scaled(d), &phi_sets.scaled(phi));
        }
        let d = d.clamp(self.d_centres[0], self.d_centres[DISTANCE_SETS - 1]);
        let phi = phi.clamp(self.phi_centres[0], self.phi_centres[ANGLE_SETS - 1]);
        self.log_domain(
            &log_memberships(d, &self.d_centres, self.d_sigma),
            &log_memberships(phi, &self.phi_centres, self.phi_sigma),
        )
    }

    /// eq. (5)–(6) with the strengths taken in the log domain and scaled by the largest, so
    /// that sets of any accepted width give a finite weighted average (where every μ would
    /// underflow to 0 the literal quotient is 0/0).
    fn log_domain(&self, log_d: &[Real; DISTANCE_SETS], log_phi: &[Real; ANGLE_SETS]) -> WheelSpeeds {
        let strength = |a: Real, b: Real| match self.t_norm {
            TNorm::Product => a + b,
            TNorm::Min => a.min(b),
        };
        let mut top = Real::NEG_INFINITY;
        for &a in log_d {
            for &b in log_phi {
                top = top.max(strength(a, b));
            }
        }
        let (mut num_r, mut num_l, mut den) = (0.0, 0.0, 0.0);
        for ((y, z), &a) in self.right.iter().zip(&self.left).zip(log_d) {
            for ((&yj, &zj), &b) in y.iter().zip(z).zip(log_phi) {
                let w = (strength(a, b) - top).exp();
                num_r += w * yj;
                num_l += w * zj;
                den += w;
            }
        }
        WheelSpeeds { right: num_r / den, left: num_l / den }
    }

    #[inline]
    fn bilinear(&self, mu_d: &[Real; DISTANCE_SETS], mu_phi: &[Real; ANGLE_SETS]) -> WheelSpeeds {
        let (mut num_r, mut num_l, mut sum_d) = (0.0, 0.0, 0.0);
        for ((y, z), &m) in self.right.iter().zip(&self.left).zip(mu_d) {
            let (mut row_r, mut row_l) = (0.0, 0.0);
            for ((&yj, &zj), &mj) in y.iter().zip(z).zip(mu_phi) {
                row_r += yj * mj;
                row_l += zj * mj;
            }
            num_r += m * row_r;
            num_l += m * row_l;
            sum_d += m;
        }
        let sum_phi: Real = mu_phi.iter().sum();
        let inv = 1.0 / (sum_d * sum_phi);
        WheelSpeeds { right: num_r * inv, left: num_l * inv }
    }
}

impl SugenoInference {
    /// eq. (5)–(6) evaluated literally: 35 strengths, each membership with its own `exp`.
    /// The reference that [`SugenoInference::evaluate`] is checked against
    /// (`hybridnav::reference::sugeno_literal`).
    pub(crate) fn evaluate_reference(&self, d: Real, phi: Real) -> WheelSpeeds {
        use super::membership::gaussian;
        let (mut num_r, mut num_l, mut den) = (0.0, 0.0, 0.0);
        for i in 0..DISTANCE_SETS {
            for j in 0..ANGLE_SETS {
                let a = gaussian(d, self.d_centres[i], self.d_sigma);
                let b = gaussian(phi, self.phi_centres[j], self.phi_sigma);
                let w = match self.t_norm {
                    TNorm::Product => a * b,
                    TNorm::Min => a.min(b),
                };
                num_r += w * self.right[i][j];
                num_l += w * self.left[i][j];
                den += w;
            }
        }
        WheelSpeeds { right: num_r / den, left: num_l / den }
    }
}
