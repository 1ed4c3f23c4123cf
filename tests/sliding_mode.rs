use hybridnav::config::Config;
use hybridnav::config::Preset;
use hybridnav::controller::HybridController;
use hybridnav::math::{Pose, Vec2};
use hybridnav::paper::limit_cycle::{Direction, LimitCycle, Reference};
use hybridnav::paper::robot::{WheelSpeeds, integrate_kinematics};
use hybridnav::paper::sliding_mode::{PAPER_KAPPA, SlidingModeParams};
use hybridnav::paper::sliding_mode::{TrackingError, error_rate, sliding_mode_law};
use hybridnav::scenario::Obstacle;
use hybridnav::sim::plant::{Plant, RapierPlant};
use proptest::prelude::*;

/// Figures 11–12: Rc = 1, counter-clockwise, robot at (0.5, 0, π/4) with the initial error
/// about (−0.35, 0.35, −0.02): the errors fall below 1 % of Rc (and 0.02 rad) and stay there.
#[test]
fn figures_11_12_tracking_errors_converge_and_stay() {
    let lc = LimitCycle {
        centre: Vec2::zeros(),
        radius: 1.0,
        direction: Direction::CounterClockwise,
        omega0: 1.0,
        speed_cap: f64::INFINITY,
    };
    let mut pose = Pose::new(0.5, 0.0, std::f64::consts::FRAC_PI_4);
    let (s, c) = pose.heading.sin_cos();
    let (xe0, ye0) = (-0.35, 0.35);
    let mut target = pose.position() + Vec2::new(c * xe0 - s * ye0, s * xe0 + c * ye0);
    let gains = SlidingModeParams::default();
    let wheel_base = 0.053;
    let dt = 0.01;
    let first = TrackingError::new(pose, target, lc.reference(target).heading());
    assert!(
        (first.x_e + 0.35).abs() < 1e-9 && (first.y_e - 0.35).abs() < 1e-9 && (first.alpha_e + 0.02).abs() < 0.03,
        "{first:?}"
    );
    let mut settled_at = None;
    for step in 0..4000 {
        let r = lc.reference(target);
        let e = TrackingError::new(pose, target, r.heading());
        let small = e.x_e.abs() < 0.01 && e.y_e.abs() < 0.01 && e.alpha_e.abs() < 0.02;
        match (settled_at, small) {
            (None, true) => settled_at = Some(step),
            (Some(at), false) => panic!(
                "errors left the band at t = {:.2} s after settling at {:.2} s: {e:?}",
                step as f64 * dt,
                at as f64 * dt
            ),
            _ => {}
        }
        let (v, w) = sliding_mode_law(e, &r, &gains, PAPER_KAPPA);
        pose = integrate_kinematics(pose, WheelSpeeds::from_unicycle(v, w, wheel_base), wheel_base, dt);
        target = lc.advance(target, dt);
    }
    let at = settled_at.expect("errors never settled");
    assert!(at as f64 * dt < 30.0, "settled only after {} s", at as f64 * dt);
    assert!(((target - lc.centre).norm() - 1.0).abs() < 0.01, "virtual target on the circle");
}

fn on_surface_state() -> impl Strategy<Value = (f64, f64, f64)> {
    // (ye [m], vr [m/s], κ [s/m²])
    (-0.5f64..0.5, 0.01f64..2.0, prop_oneof![Just(1.0), 0.1f64..300.0])
}

/// V = ½(s1² + s2²) along a real avoidance: one obstacle of radius 0.015 m (Rc = 0.06 m), the
/// rapier plant, default gains, the robot entering on the circle at `entry` rad to the
/// tangent. Returns the largest relative increase of V over one step while the state is
/// outside the boundary layer (|s1| > Φ1 or |s2| > Φ2), after `settle` s of motor response,
/// the final V, and whether rapier reported a contact.
fn lyapunov_run(config: &Config, direction: Direction, entry: f64, settle: f64) -> (f64, f64, bool) {
    let obstacle = Obstacle::new(0.0, 0.0, 0.015);
    let rc = config.robot.body_radius + obstacle.radius + config.selection.safety_margin;
    assert!((rc - 0.06).abs() < 1e-12);
    let cycle = LimitCycle::new(obstacle.centre(), rc, direction, &config.limit_cycle);
    // On the circle at angle −π/2 from the centre; the tangent there points along ±x.
    let start = Vec2::new(0.0, -rc);
    let tangent = cycle.reference(start).heading();
    let pose = Pose::new(start.x, start.y, tangent + entry);
    let mut plant = RapierPlant::new(config, pose, &[obstacle]);
    let mut controller = HybridController::new(config);
    controller.start_avoidance(0, cycle, start);
    let dt = config.plant.time_step;
    let (phi1, phi2) = (config.sliding_mode.phi1, config.sliding_mode.phi2);
    let mut previous: Option<(f64, bool)> = None;
    let mut worst: f64 = 0.0;
    let mut v_last = 0.0;
    let mut touched = false;
    for step in 0..500 {
        let out = controller.behaviour_step(plant.pose(), Vec2::new(1.0, 1.0), dt);
        let (s1, s2) = out.diagnostics.surfaces.expect("avoiding");
        let v = 0.5 * (s1 * s1 + s2 * s2);
        let outside = s1.abs() > phi1 || s2.abs() > phi2;
        if let Some((v_prev, was_outside)) = previous
            && was_outside
            && step as f64 * dt > settle
        {
            worst = worst.max((v - v_prev) / v_prev.max(1e-12));
        }
        previous = Some((v, outside));
        v_last = v;
        plant.step(out.wheels);
        touched |= plant.in_contact();
    }
    (worst, v_last, touched)
}

/// The paper's Lyapunov argument (§4.2.2) in the regime the tool runs: outside the boundary
/// layer, V = ½(s1² + s2²) does not increase from one step to the next, for both directions and
/// entry angles from −60° to 60°, under both presets (κ = 1/(ω0·Rc²) and the paper's κ = 1); and
/// the state ends inside the layer. Measured: V never grows over a step (the largest relative
/// step increase is 0), and ends below 1e-8.
#[test]
fn lyapunov_v_does_not_increase_outside_the_boundary_layer_on_the_rapier_plant() {
    for preset in [Preset::Paper, Preset::Hybridnav] {
        let config = Config::preset(preset);
        for direction in [Direction::Clockwise, Direction::CounterClockwise] {
            for entry_deg in [-60.0f64, -30.0, 0.0, 30.0, 60.0] {
                let (worst, v_end, touched) = lyapunov_run(&config, direction, entry_deg.to_radians(), 0.05);
                // The paper's constant-speed virtual target runs off while the robot, entering
                // 60° inwards, is still turning: it grazes the body (the alignment gate is what
                // prevents that). V decreases all the same.
                let inward = (direction == Direction::Clockwise) == (entry_deg < 0.0);
                let may_touch = preset == Preset::Paper && entry_deg.abs() > 45.0 && inward;
                assert!(may_touch || !touched, "{preset:?} {direction:?} entry {entry_deg}°: touched the obstacle");
                assert!(
                    worst <= 1e-6,
                    "{preset:?} {direction:?} entry {entry_deg}°: V grew by {:.3} % in one step outside the layer",
                    100.0 * worst
                );
                let layer = 0.5 * (config.sliding_mode.phi1.powi(2) + config.sliding_mode.phi2.powi(2));
                assert!(v_end < layer, "{preset:?} {direction:?} entry {entry_deg}°: V ends at {v_end:e}");
            }
        }
    }
}

proptest! {
    #![proptest_config(crate::common::proptest_config(512))]

    /// Off the surface (xe = 0, any αe) the reaching law of eq. (19) holds: ṡ2 = −k2·sat(s2),
    /// so s2·ṡ2 ≤ 0 and the state is driven onto the surface.
    #[test]
    fn reaching_law_drives_s2_to_the_surface((ye, vr, kappa) in on_surface_state(), alpha_e in -1.5f64..1.5) {
        let gains = SlidingModeParams::default();
        let r = Reference { velocity: Vec2::new(vr, 0.0), speed: vr, turn_rate: 0.0, accel: 0.0 };
        let e = TrackingError { x_e: 0.0, y_e: ye, alpha_e };
        let (v, w) = sliding_mode_law(e, &r, &gains, kappa);
        let rate = error_rate(e, &r, v, w);
        let s2 = alpha_e + (kappa * vr * ye).atan();
        let dgamma_dye = kappa * vr / (1.0 + (kappa * vr * ye).powi(2));
        let s2_rate = rate.alpha_e + dgamma_dye * rate.y_e;
        let expected = -gains.k2 * (s2 / gains.phi2).clamp(-1.0, 1.0);
        prop_assert!((s2_rate - expected).abs() < 1e-9, "ṡ2 = {s2_rate}, expected {expected}");
        prop_assert!(s2 * s2_rate <= 0.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// The control step forms neither αr nor α: eq. (13)'s αe from the heading's (sin, cos)
    /// and the reference velocity is wrap(αr − α), and its (sin, cos) are αe's, on every
    /// side of the ±π seam.
    #[test]
    fn tracking_from_the_heading_trig_is_eq_13(
        heading in -3.2f64..3.2,
        along in -3.2f64..3.2,
        speed in 1e-6f64..1.0,
        (dx, dy) in (-0.2f64..0.2, -0.2f64..0.2),
    ) {
        let pose = Pose::new(0.1, -0.3, heading);
        let velocity = Vec2::new(along.cos(), along.sin()) * speed;
        let r = Reference { velocity, speed, turn_rate: 0.0, accel: 0.0 };
        let at = pose.position() + Vec2::new(dx, dy);
        let (e, (sin_e, cos_e)) = TrackingError::tracking(pose, heading.sin_cos(), at, &r);
        let expected = TrackingError::new(pose, at, r.heading());
        prop_assert!((e.x_e - expected.x_e).abs() < 1e-15 && (e.y_e - expected.y_e).abs() < 1e-15);
        // The same angle, wrapped to (−π, π]: across the seam compare the difference.
        let gap = hybridnav::math::wrap_angle(e.alpha_e - expected.alpha_e);
        prop_assert!(gap.abs() < 1e-12, "{} against {}", e.alpha_e, expected.alpha_e);
        prop_assert!(e.alpha_e > -std::f64::consts::PI && e.alpha_e <= std::f64::consts::PI);
        prop_assert!((sin_e - e.alpha_e.sin()).abs() < 1e-12 && (cos_e - e.alpha_e.cos()).abs() < 1e-12);
    }

    /// φ of eq. (3) from the heading's (sin, cos) is wrap(θt − α).
    #[test]
    fn bearing_from_the_heading_trig_is_eq_3(heading in -3.2f64..3.2, (tx, ty) in (-1.0f64..1.0, -1.0f64..1.0)) {
        use hybridnav::paper::attraction::TargetInputs;
        let pose = Pose::new(0.05, 0.02, heading);
        let target = Vec2::new(tx, ty);
        let inputs = TargetInputs::facing(pose.position(), heading.sin_cos(), target);
        let to = target - pose.position();
        let phi = hybridnav::math::wrap_angle(to.y.atan2(to.x) - heading);
        prop_assert!(hybridnav::math::wrap_angle(inputs.bearing - phi).abs() < 1e-12, "{} against {phi}", inputs.bearing);
        prop_assert!((inputs.distance - to.norm()).abs() < 1e-15);
    }
}

/// Where the field vanishes the reference heading is 0 (eq. (12) has no direction there),
/// as it was when αr was formed: αe = wrap(−α).
#[test]
fn tracking_a_still_reference_takes_its_heading_as_zero() {
    let pose = Pose::new(0.0, 0.0, 2.5);
    let r = Reference { velocity: Vec2::zeros(), speed: 0.0, turn_rate: 0.0, accel: 0.0 };
    let (e, (s, c)) = TrackingError::tracking(pose, pose.heading.sin_cos(), Vec2::new(0.01, 0.0), &r);
    assert_eq!(e.alpha_e, -2.5);
    assert_eq!((s, c), (-2.5f64).sin_cos());
    assert_eq!(e, TrackingError::new(pose, Vec2::new(0.01, 0.0), r.heading()));
    // A speed below the threshold but not zero is still: the same αr = 0 on both paths.
    let faint = Reference { velocity: Vec2::new(0.0, 1e-13), speed: 1e-13, turn_rate: 0.0, accel: 0.0 };
    let (e, _) = TrackingError::tracking(pose, pose.heading.sin_cos(), Vec2::new(0.01, 0.0), &faint);
    assert_eq!((faint.heading(), e.alpha_e), (0.0, -2.5));
}
