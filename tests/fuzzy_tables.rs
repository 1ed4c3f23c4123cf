use hybridnav::config::Config;
use hybridnav::paper::attraction::AttractionController;
use hybridnav::paper::fuzzy::{Level, SugenoInference, TABLE_1_RIGHT, TABLE_2_LEFT, TNorm};

/// Tables 1 (VR) and 2 (VL) typed here from the paper (SPEC §2), independently of the crate:
/// rows d = VS S M L VL, columns φ = NL NM NS Z PS PM PL.
const PAPER_TABLE_1: [&str; 5] =
    ["S S Z Z S M L", "M S S S M L VL", "L M S M L VL VL", "L L M L VL VL VL", "VL VL VL VL VL VL VL"];
const PAPER_TABLE_2: [&str; 5] =
    ["L M S Z Z S S", "VL L M S S S M", "VL VL L M S M L", "VL VL VL L M L L", "VL VL VL VL VL VL VL"];

/// The paper's consequent values as fractions of v_nav (SPEC §2, Figure 7).
fn paper_level(name: &str) -> f64 {
    match name {
        "Z" => 0.0,
        "S" => 0.25,
        "M" => 0.5,
        "L" => 0.75,
        "VL" => 1.0,
        other => panic!("not a level: {other}"),
    }
}

fn level_name(level: Level) -> &'static str {
    match level {
        Level::Z => "Z",
        Level::S => "S",
        Level::M => "M",
        Level::L => "L",
        Level::VL => "VL",
    }
}

/// All 70 cells: the crate's tables equal the paper's, cell by cell, and at each pair of set
/// centres the inference output is the cell's consequent blended only with its neighbours:
/// it lies within the range of the cell and its 8 neighbours (up to the leak of rules two sets
/// away), and nearer the cell's value than any neighbour that differs from it by two levels
/// or more.
#[test]
fn tables_1_and_2_match_the_paper_cell_by_cell_in_tables_and_outputs() {
    let config = Config::default();
    let f = &config.fuzzy;
    let v = config.robot.nav_speed;
    let fis = inference(&config);
    for (name, paper, crate_table, right) in
        [("Table 1 (VR)", PAPER_TABLE_1, TABLE_1_RIGHT, true), ("Table 2 (VL)", PAPER_TABLE_2, TABLE_2_LEFT, false)]
    {
        let cells: Vec<Vec<&str>> = paper.iter().map(|row| row.split(' ').collect()).collect();
        for i in 0..5 {
            assert_eq!(cells[i].len(), 7);
            for j in 0..7 {
                assert_eq!(level_name(crate_table[i][j]), cells[i][j], "{name} cell ({i},{j}) differs from the paper");
                let out = fis.evaluate(f.distance_centres[i], f.angle_centres[j]);
                let out = if right { out.right } else { out.left };
                let own = paper_level(cells[i][j]) * v;
                let mut lo = own;
                let mut hi = own;
                for di in -1i32..=1 {
                    for dj in -1i32..=1 {
                        let (ni, nj) = (i as i32 + di, j as i32 + dj);
                        if (0..5).contains(&ni) && (0..7).contains(&nj) {
                            let other = paper_level(cells[ni as usize][nj as usize]) * v;
                            lo = lo.min(other);
                            hi = hi.max(other);
                            if (other - own).abs() >= 0.5 * v - 1e-12 {
                                assert!(
                                    (out - own).abs() < (out - other).abs(),
                                    "{name} ({i},{j}): output {out:.4} nearer neighbour {other:.4} than own {own:.4}"
                                );
                            }
                        }
                    }
                }
                // Rules two sets away weigh 1/16 at most: the output leaves the neighbourhood's
                // range by less than 2 % of v_nav.
                let leak = 0.02 * v;
                assert!(lo - leak <= out && out <= hi + leak, "{name} ({i},{j}): {out:.4} outside [{lo}, {hi}]");
            }
        }
    }
}

fn inference(config: &Config) -> SugenoInference {
    SugenoInference::new(&config.fuzzy, config.robot.nav_speed)
}

#[test]
fn target_to_the_left_turns_left_and_the_robot_stops_on_the_target() {
    let config = Config::default();
    let fis = inference(&config);
    for phi in [0.1, 0.4, 0.8, 1.2, 1.5] {
        for d in [0.05, 0.2, 0.4, 0.6] {
            let left = fis.evaluate(d, phi);
            assert!(left.right > left.left, "d={d}, φ={phi}: VR {} ≤ VL {}", left.right, left.left);
            let right = fis.evaluate(d, -phi);
            assert!(right.right < right.left, "d={d}, φ=−{phi}: VR {} ≥ VL {}", right.right, right.left);
        }
    }
    // At d = VS, φ = Z both wheels are Z: only the neighbouring S rules leak in (about 3 %
    // of v_nav), and the robot does not turn.
    let at_target = fis.evaluate(0.0, 0.0);
    assert!(at_target.right.abs() < 0.05 * config.robot.nav_speed, "{at_target:?}");
    assert!((at_target.right - at_target.left).abs() < 1e-12, "{at_target:?}");
    let far = fis.evaluate(0.7, 0.0);
    assert!(far.right > 10.0 * at_target.right, "{far:?}");
}

#[test]
fn fast_path_matches_equations_5_and_6_within_1e9() {
    let config = Config::default();
    let fis = inference(&config);
    assert!(fis.uses_fast_path());
    let mut worst: f64 = 0.0;
    for a in 0..=70 {
        for b in 0..=90 {
            let d = 0.7 * a as f64 / 70.0;
            let phi = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * b as f64 / 90.0;
            let fast = fis.evaluate(d, phi);
            let slow = hybridnav::reference::sugeno_literal(&fis, d, phi);
            worst = worst.max((fast.right - slow.right).abs()).max((fast.left - slow.left).abs());
        }
    }
    assert!(worst < 1e-9, "fast path differs by {worst:e}");
}

#[test]
fn min_t_norm_and_uneven_sets_take_the_general_path() {
    let mut config = Config::default();
    config.fuzzy.t_norm = TNorm::Min;
    let fis = inference(&config);
    assert!(!fis.uses_fast_path());
    let out = fis.evaluate(0.35, 0.3);
    let reference = hybridnav::reference::sugeno_literal(&fis, 0.35, 0.3);
    assert!((out.right - reference.right).abs() < 1e-12 && (out.left - reference.left).abs() < 1e-12);

    let mut uneven = Config::default();
    uneven.fuzzy.distance_centres = [0.0, 0.1, 0.3, 0.5, 0.7];
    let fis = inference(&uneven);
    assert!(!fis.uses_fast_path());
    let out = fis.evaluate(0.2, -0.4);
    let reference = hybridnav::reference::sugeno_literal(&fis, 0.2, -0.4);
    assert!((out.right - reference.right).abs() < 1e-12);
}

#[test]
fn attraction_saturates_keeping_curvature() {
    let mut config = Config::default();
    config.robot.wheel_speed_max = 0.1;
    let controller = AttractionController::new(&config.fuzzy, &config.robot);
    let defaults = Config::default();
    let unsat = AttractionController::new(&defaults.fuzzy, &defaults.robot);
    let inputs = hybridnav::paper::attraction::TargetInputs { distance: 0.6, bearing: 1.0 };
    let a = controller.command_for(inputs);
    let b = unsat.command_for(inputs);
    assert!(a.right.abs().max(a.left.abs()) <= 0.1 + 1e-12);
    assert!((a.right / a.left - b.right / b.left).abs() < 1e-9, "curvature changed: {a:?} vs {b:?}");
}

fn accepted_sigma() -> impl proptest::strategy::Strategy<Value = f64> {
    use proptest::prelude::*;
    (-6.0f64..6.0).prop_map(|e| 10f64.powf(e))
}

proptest::proptest! {
    #![proptest_config(crate::common::proptest_config(256))]

    /// Over the whole accepted range of set widths (σ from 1e-6 to 1e6, both t-norms), every
    /// input gives finite wheel speeds within the consequents' range: no NaN from ∞·0 in the
    /// one-exp form, no 0/0 where every membership underflows.
    #[test]
    fn inference_is_finite_over_every_accepted_set_width(
        sigma_d in accepted_sigma(),
        sigma_phi in accepted_sigma(),
        min in proptest::bool::ANY,
        d in -1.0f64..2.0,
        phi in -4.0f64..4.0,
    ) {
        let mut config = Config::default();
        config.fuzzy.distance_sigma = sigma_d;
        config.fuzzy.angle_sigma = sigma_phi;
        if min {
            config.fuzzy.t_norm = TNorm::Min;
        }
        config.validate().expect("accepted");
        let out = inference(&config).evaluate(d, phi);
        let top = config.robot.nav_speed;
        for v in [out.right, out.left] {
            proptest::prop_assert!(v.is_finite() && (-1e-12..=top + 1e-12).contains(&v), "σ = ({sigma_d}, {sigma_phi}): {out:?}");
        }
    }
}
