//! The attraction controller's sets, consequents and rule tables (SPEC §2).

use super::membership::sigma_for_spacing;
use super::rules::{RuleTable, TABLE_1_RIGHT, TABLE_2_LEFT};
use crate::math::{ParamError, Real, check_increasing, check_range};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_6, PI};

/// Fuzzy t-norm combining the two antecedents of a rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TNorm {
    /// wᵢⱼ = μA·μB (default, SPEC §2).
    Product,
    /// wᵢⱼ = min(μA, μB).
    Min,
}

/// Membership functions, consequent levels, Tables 1–2 and the t-norm (SPEC §2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FuzzyParams {
    /// Centres of VS, S, M, L, VL for d \[m\] (default 0, 0.175, …, 0.70; accepted strictly
    /// increasing within [0, 1e6]); d is clamped to [first, last].
    pub distance_centres: [Real; 5],
    /// Common σ of the distance sets \[m\] (default ≈ 0.0743, neighbours cross at 0.5;
    /// accepted 1e-6 to 1e6).
    pub distance_sigma: Real,
    /// Centres of NL … PL for φ \[rad\] (default −π/2 … π/2 by π/6; accepted strictly
    /// increasing within [−π, π]); φ is clamped to [first, last].
    pub angle_centres: [Real; 7],
    /// Common σ of the angle sets \[rad\] (default ≈ 0.2223; accepted 1e-6 to 1e6).
    pub angle_sigma: Real,
    /// Values of Z, S, M, L, VL as fractions of `robot.nav_speed` (Figure 7; default 0, 0.25,
    /// 0.5, 0.75, 1; accepted −10 to 10).
    pub levels: [Real; 5],
    /// Table 1 (VR), rows d, columns φ.
    pub right_table: RuleTable,
    /// Table 2 (VL), rows d, columns φ.
    pub left_table: RuleTable,
    /// Antecedent t-norm (default product).
    pub t_norm: TNorm,
}

impl Default for FuzzyParams {
    fn default() -> Self {
        // NOTE: Figures 5–7 are not readable in the text; SPEC §2 spaces the sets evenly so
        // that neighbours cross at 0.5.
        Self {
            distance_centres: [0.0, 0.175, 0.35, 0.525, 0.70],
            distance_sigma: sigma_for_spacing(0.175),
            angle_centres: [-FRAC_PI_2, -FRAC_PI_3, -FRAC_PI_6, 0.0, FRAC_PI_6, FRAC_PI_3, FRAC_PI_2],
            angle_sigma: sigma_for_spacing(FRAC_PI_6),
            levels: [0.0, 0.25, 0.5, 0.75, 1.0],
            right_table: TABLE_1_RIGHT,
            left_table: TABLE_2_LEFT,
            t_norm: TNorm::Product,
        }
    }
}

impl FuzzyParams {
    /// Centres strictly increasing, distances within [0, 1e6] m, bearings within [−π, π];
    /// σ in [1e-6, 1e6], levels in [−10, 10].
    pub fn validate(&self) -> Result<(), ParamError> {
        check_increasing("fuzzy.distance_centres", &self.distance_centres)?;
        check_increasing("fuzzy.angle_centres", &self.angle_centres)?;
        // NOTE: d ≥ 0 and φ ∈ (−π, π]: a centre outside them is a set the input never
        // reaches; bounded centres with σ ≥ 1e-6 keep (x − c)²/σ² finite over the domain.
        for &centre in &self.distance_centres {
            check_range("fuzzy.distance_centres", centre, 0.0, 1e6)?;
        }
        for &centre in &self.angle_centres {
            check_range("fuzzy.angle_centres", centre, -PI, PI)?;
        }
        // NOTE: σ from 1e-6 to 1e6 (in the input's unit): any set shape a user means.
        check_range("fuzzy.distance_sigma", self.distance_sigma, 1e-6, 1e6)?;
        check_range("fuzzy.angle_sigma", self.angle_sigma, 1e-6, 1e6)?;
        // NOTE: the levels are fractions of v_nav; ±10 lets a consequent reverse or outrun
        // v_nav tenfold (the wheel limit saturates it).
        for &level in &self.levels {
            check_range("fuzzy.levels", level, -10.0, 10.0)?;
        }
        Ok(())
    }

    /// The distance domain [d_min, d_max] \[m\]: the first and last centres.
    pub fn distance_domain(&self) -> (Real, Real) {
        (self.distance_centres[0], self.distance_centres[4])
    }

    /// The bearing domain [φ_min, φ_max] \[rad\]: the first and last centres.
    pub fn bearing_domain(&self) -> (Real, Real) {
        (self.angle_centres[0], self.angle_centres[6])
    }
}
