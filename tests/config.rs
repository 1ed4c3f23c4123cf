use hybridnav::config::Config;
use hybridnav::error::LoadError;

#[test]
fn default_config_round_trips_through_ron() {
    let mut config = Config::default();
    config.sliding_mode.k1 = 0.123;
    config.limit_cycle.omega0 = Some(2.5);
    let text = config.to_ron_string().expect("serialises");
    let back = Config::from_ron_str(&text, "round-trip.ron").expect("parses back");
    assert_eq!(back, config);
}

#[test]
fn partial_config_keeps_defaults_for_the_rest() {
    let c = Config::from_ron_str("(robot: (wheel_speed_max: 0.2), selection: (rule: standard))", "partial.ron")
        .expect("valid");
    assert_eq!(c.robot.wheel_speed_max, 0.2);
    assert_eq!(c.robot.body_radius, Config::default().robot.body_radius);
    assert_eq!(c.selection.rule, hybridnav::paper::action_selection::SelectionRule::Standard);
}

#[test]
fn unknown_field_is_refused_with_its_name_and_place() {
    let err = Config::from_ron_str("(\n  robot: (\n    wheel_sped_max: 0.2,\n  ),\n)", "typo.ron")
        .expect_err("unknown field");
    let msg = err.to_string();
    assert!(msg.starts_with("typo.ron:3:"), "{msg}");
    assert!(msg.contains("wheel_sped_max"), "{msg}");
}

#[test]
fn negative_radius_is_refused_naming_the_field() {
    let err = Config::from_ron_str("(robot: (body_radius: -0.035))", "neg.ron").expect_err("negative radius");
    assert!(matches!(err, LoadError::Config { .. }));
    let msg = err.to_string();
    assert!(msg.contains("neg.ron") && msg.contains("robot.body_radius") && msg.contains("-0.035"), "{msg}");
}

#[test]
fn non_finite_and_empty_domains_are_refused() {
    for (text, field) in [
        ("(plant: (time_step: 0.0))", "plant.time_step"),
        ("(sliding_mode: (k1: inf))", "sliding_mode.k1"),
        ("(robot: (wheel_base: NaN))", "robot.wheel_base"),
        ("(fuzzy: (distance_centres: (0.7, 0.5, 0.35, 0.1, 0.0)))", "fuzzy.distance_centres"),
    ] {
        let msg = Config::from_ron_str(text, "bad.ron").expect_err(text).to_string();
        assert!(msg.contains(field), "{text}: {msg}");
    }
}

/// Every value a run depends on has a bound in the block that owns it: a value past it is
/// refused naming the field (each of these was accepted before).
#[test]
fn values_beyond_their_bounds_are_refused_naming_the_field() {
    for (text, field) in [
        ("(robot: (body_radius: 1e6))", "robot.body_radius"),
        ("(robot: (wheel_base: 1e-300))", "robot.wheel_base"),
        ("(robot: (wheel_radius: 1e9))", "robot.wheel_radius"),
        ("(robot: (wheel_speed_max: 1e9))", "robot.wheel_speed_max"),
        ("(robot: (nav_speed: 1e300))", "robot.nav_speed"),
        ("(fuzzy: (distance_centres: (0.0, 0.1, 0.2, 0.3, 1e300)))", "fuzzy.distance_centres"),
        ("(fuzzy: (angle_centres: (-4.0, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5)))", "fuzzy.angle_centres"),
        ("(fuzzy: (levels: (0.0, 0.25, 0.5, 0.75, 1e300)))", "fuzzy.levels"),
        ("(selection: (safety_margin: 1e300))", "selection.safety_margin"),
        ("(limit_cycle: (cruise_speed: 1e9))", "limit_cycle.cruise_speed"),
        ("(limit_cycle: (omega0: Some(1e300)))", "limit_cycle.omega0"),
        ("(sliding_mode: (k1: 1e300))", "sliding_mode.k1"),
        ("(sliding_mode: (k2: 1e300))", "sliding_mode.k2"),
        ("(sliding_mode: (phi1: 1e-300))", "sliding_mode.phi1"),
        ("(sliding_mode: (phi2: 1e300))", "sliding_mode.phi2"),
        ("(extensions: (detection_margin: (margin: 1e300)))", "extensions.detection_margin.margin"),
        ("(extensions: (urgency: (hysteresis: 1e300)))", "extensions.urgency.hysteresis"),
        ("(extensions: (rc_shrink: (min_gap: 1e300)))", "extensions.rc_shrink.min_gap"),
        ("(extensions: (reversal: (after: 1e300)))", "extensions.reversal.after"),
        ("(extensions: (reversal: (min_progress: 1e300)))", "extensions.reversal.min_progress"),
        ("(extensions: (boundary_escape: (after: 1e300)))", "extensions.boundary_escape.after"),
        ("(extensions: (boundary_escape: (max_lead: 1e300)))", "extensions.boundary_escape.max_lead"),
        ("(extensions: (boundary_escape: (min_progress: 1e300)))", "extensions.boundary_escape.min_progress"),
        ("(extensions: (safety_filter: (floor: 1e300)))", "extensions.safety_filter.floor"),
        ("(extensions: (safety_filter: (rate: 1e300)))", "extensions.safety_filter.rate"),
        ("(extensions: (safety_filter: (actuator_lag: Some(1e300))))", "extensions.safety_filter.actuator_lag"),
        ("(plant: (mass: 1e-300))", "plant.mass"),
        ("(plant: (max_linear_accel: 1e300))", "plant.max_linear_accel"),
        ("(plant: (max_angular_accel: 1e300))", "plant.max_angular_accel"),
        ("(plant: (max_lateral_accel: 1e300))", "plant.max_lateral_accel"),
        ("(plant: (length_unit: 1e9))", "plant.length_unit"),
        ("(plant: (soft_ccd_distance: -1.0))", "plant.soft_ccd_distance"),
        ("(plant: (velocity_resolution: 1e300))", "plant.velocity_resolution"),
        ("(episode: (goal_tolerance: 1e300))", "episode.goal_tolerance"),
        ("(episode: (stuck_window: 1e300))", "episode.stuck_window"),
        ("(episode: (stuck_progress: -1e300))", "episode.stuck_progress"),
        ("(tracking: (pid: (kp_x: -1.0)))", "tracking.pid.kp_x"),
        ("(tracking: (pid: (kp_y: 1e300)))", "tracking.pid.kp_y"),
        ("(tracking: (pid: (integral_limit: 1e300)))", "tracking.pid.integral_limit"),
        ("(disturbance: (wheel_noise: 1e300))", "disturbance.wheel_noise"),
        ("(disturbance: (wheel_bias: 1e300))", "disturbance.wheel_bias"),
        ("(disturbance: (wheelbase_mismatch: -0.9999999))", "disturbance.wheelbase_mismatch"),
        ("(disturbance: (actuator_lag: 1e300))", "disturbance.actuator_lag"),
        ("(disturbance: (pose_noise: 1e300))", "disturbance.pose_noise"),
        ("(disturbance: (control_period: Some(1e300)))", "disturbance.control_period"),
        ("(dwa: (horizon: 1e300, rollout_step: 1e298))", "dwa.horizon"),
        ("(dwa: (max_turn_rate: 1e300))", "dwa.max_turn_rate"),
        ("(dwa: (clearance_gain: 1e300))", "dwa.clearance_gain"),
        ("(dwa: (stuck_speed: 1e300))", "dwa.stuck_speed"),
        ("(guidance: (min_look_ahead: 1e-300))", "guidance.min_look_ahead"),
        ("(guidance: (margin: 1e300))", "guidance.margin"),
        ("(guidance: (replan_distance: 1e300))", "guidance.replan_distance"),
        ("(guidance: (replan_after: 1e300))", "guidance.replan_after"),
        ("(guidance: (max_replans: 4000000000))", "guidance.max_replans"),
        ("(guidance: (budget: 18446744073709551615))", "guidance.budget"),
        ("(sensing: (range: Some(1e300)))", "sensing.range"),
    ] {
        let msg = Config::from_ron_str(text, "bound.ron").expect_err(text).to_string();
        assert!(msg.starts_with("bound.ron: invalid config: ") && msg.contains(field), "{text}: {msg}");
    }
}

/// Values that are fine alone but contradict each other are refused naming both.
#[test]
fn values_that_contradict_each_other_are_refused_naming_both() {
    for (text, fields) in [
        ("(disturbance: (control_period: Some(0.015)))", ["disturbance.control_period", "plant.time_step"]),
        (
            "(plant: (time_step: 0.004), disturbance: (control_period: Some(0.01)))",
            ["disturbance.control_period", "plant.time_step"],
        ),
        ("(plant: (length_unit: 5.0))", ["plant.length_unit", "selection.safety_margin"]),
        ("(plant: (length_unit: 1e-4))", ["robot.wheel_speed_max", "plant.length_unit"]),
        ("(robot: (wheel_base: 1e-3))", ["robot.wheel_base", "plant.time_step"]),
        (
            "(disturbance: (wheelbase_mismatch: -0.9), robot: (wheel_base: 0.009))",
            ["robot.wheel_base", "disturbance.wheelbase_mismatch"],
        ),
        ("(extensions: (rc_shrink: (min_gap: 0.02)))", ["extensions.rc_shrink.min_gap", "selection.safety_margin"]),
    ] {
        let msg = Config::from_ron_str(text, "both.ron").expect_err(text).to_string();
        assert!(fields.iter().all(|f| msg.contains(f)), "{text}: {msg}");
    }
}

/// The bounds are generous: the ends themselves, multiples of the step that f64 does not
/// divide exactly, and the values the tests and sweeps use are accepted.
#[test]
fn the_ends_of_the_bounds_and_the_measured_levels_are_accepted() {
    for text in [
        "(robot: (body_radius: 10.0, wheel_base: 10.0, wheel_radius: 10.0, wheel_speed_max: 3.9, nav_speed: 10.0))",
        "(robot: (body_radius: 1e-6, wheel_speed_max: 1e-6, nav_speed: 1e-6), limit_cycle: (cruise_speed: 1e-6))",
        "(disturbance: (control_period: Some(0.03)))",
        "(disturbance: (control_period: Some(0.07)))",
        "(plant: (time_step: 0.003), disturbance: (control_period: Some(0.009)))",
        "(disturbance: (wheel_noise: 2.0, wheel_bias: -0.3, wheelbase_mismatch: -0.8, actuator_lag: 1.0, pose_noise: 0.02))",
        "(plant: (length_unit: 1.0), episode: (goal_tolerance: 10.0, stuck_progress: 0.0))",
        "(plant: (time_step: 0.00001), episode: (time_limit: 100000.0, stuck_window: 100000.0))",
        "(extensions: (boundary_escape: (max_lead: 1e9)), guidance: (budget: 1000000000000))",
    ] {
        Config::from_ron_str(text, "ends.ron").unwrap_or_else(|e| panic!("{text}: {e}"));
    }
}
