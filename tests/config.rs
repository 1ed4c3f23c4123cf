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
