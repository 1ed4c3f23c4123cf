use hybridnav::Config;
use hybridnav::attraction::AttractionController;
use hybridnav::config::TNorm;
use hybridnav::fuzzy::{SugenoInference, TABLE_1_RIGHT, TABLE_2_LEFT};

fn inference(config: &Config) -> SugenoInference {
    SugenoInference::new(&config.fuzzy, config.robot.nav_speed)
}

/// At each pair of centres the output lies closest to that cell's consequent: among the
/// consequent values of the cell and its neighbours, the output orders the same way as the
/// table does (a higher-valued neighbour stays above, a lower one below, up to blending).
#[test]
fn each_cell_of_tables_1_and_2_dominates_at_its_centres() {
    let config = Config::default();
    let f = &config.fuzzy;
    let fis = inference(&config);
    let v = config.robot.nav_speed;
    for (name, table, pick) in [("Table 1 (VR)", &TABLE_1_RIGHT, 0), ("Table 2 (VL)", &TABLE_2_LEFT, 1)] {
        for i in 0..5 {
            for j in 0..7 {
                let out = fis.evaluate(f.distance_centres[i], f.angle_centres[j]);
                let out = if pick == 0 { out.right } else { out.left };
                let own = f.levels[table[i][j].index()] * v;
                let neighbours = [(i.wrapping_sub(1), j), (i + 1, j), (i, j.wrapping_sub(1)), (i, j + 1)];
                for (ni, nj) in neighbours {
                    if ni >= 5 || nj >= 7 {
                        continue;
                    }
                    let other = f.levels[table[ni][nj].index()] * v;
                    // The cell's own rule dominates: the output is nearer its own value than
                    // the neighbour's, and on the own side of the midpoint.
                    assert!(
                        (out - own).abs() <= (out - other).abs() + 1e-12,
                        "{name} cell ({i},{j}): output {out:.4} nearer neighbour ({ni},{nj}) = {other:.4} than own {own:.4}"
                    );
                }
            }
        }
    }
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
            let slow = fis.evaluate_reference(d, phi);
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
    let reference = fis.evaluate_reference(0.35, 0.3);
    assert!((out.right - reference.right).abs() < 1e-12 && (out.left - reference.left).abs() < 1e-12);

    let mut uneven = Config::default();
    uneven.fuzzy.distance_centres = [0.0, 0.1, 0.3, 0.5, 0.7];
    let fis = inference(&uneven);
    assert!(!fis.uses_fast_path());
    let out = fis.evaluate(0.2, -0.4);
    let reference = fis.evaluate_reference(0.2, -0.4);
    assert!((out.right - reference.right).abs() < 1e-12);
}

#[test]
fn attraction_saturates_keeping_curvature() {
    let mut config = Config::default();
    config.robot.wheel_speed_max = 0.1;
    let controller = AttractionController::new(&config);
    let unsat = AttractionController::new(&Config::default());
    let inputs = hybridnav::attraction::TargetInputs { distance: 0.6, bearing: 1.0 };
    let a = controller.command_for(inputs);
    let b = unsat.command_for(inputs);
    assert!(a.right.abs().max(a.left.abs()) <= 0.1 + 1e-12);
    assert!((a.right / a.left - b.right / b.left).abs() < 1e-9, "curvature changed: {a:?} vs {b:?}");
}
