use hybridnav::math::{Pose, Vec2};
use hybridnav::paper::limit_cycle::{Direction, LimitCycle, Reference};
use hybridnav::paper::robot::{WheelSpeeds, integrate_kinematics};
use hybridnav::paper::sliding_mode::{PAPER_KAPPA, SlidingModeParams};
use hybridnav::paper::sliding_mode::{TrackingError, error_rate, sliding_mode_law};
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
    let first = TrackingError::new(pose, target, lc.reference(target).heading);
    assert!(
        (first.x_e + 0.35).abs() < 1e-9 && (first.y_e - 0.35).abs() < 1e-9 && (first.alpha_e + 0.02).abs() < 0.03,
        "{first:?}"
    );
    let mut settled_at = None;
    for step in 0..4000 {
        let r = lc.reference(target);
        let e = TrackingError::new(pose, target, r.heading);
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

proptest! {
    #![proptest_config(crate::common::proptest_config(512))]

    /// With xe = 0 on the sliding surface αe = −arctan(κ·vr·ye), the law gives
    /// V̇ = ye·ẏe = −vr·ye·sin(arctan(κ·vr·ye)) ≤ 0 for V = ½·ye², and keeps the state on the
    /// surface (ṡ1 = ṡ2 = 0), so V never increases along the closed loop (the paper's proof).
    #[test]
    fn lyapunov_v_is_non_increasing_on_the_surface((ye, vr, kappa) in on_surface_state()) {
        let gains = SlidingModeParams::default();
        let r = Reference { velocity: Vec2::new(vr, 0.0), speed: vr, heading: 0.0, turn_rate: 0.0, accel: 0.0 };
        let e = TrackingError { x_e: 0.0, y_e: ye, alpha_e: -(kappa * vr * ye).atan() };
        let (v, w) = sliding_mode_law(e, &r, &gains, kappa);
        let rate = error_rate(e, &r, v, w);
        prop_assert!(e.y_e * rate.y_e <= 1e-15, "V̇ = {} > 0 at {e:?}", e.y_e * rate.y_e);
        prop_assert!(rate.x_e.abs() < 1e-12, "ṡ1 = {}", rate.x_e);
        let dgamma_dye = kappa * vr / (1.0 + (kappa * vr * ye).powi(2));
        let s2_rate = rate.alpha_e + dgamma_dye * rate.y_e;
        prop_assert!(s2_rate.abs() < 1e-9, "ṡ2 = {s2_rate}");
    }

    /// Off the surface (xe = 0, any αe) the reaching law of eq. (19) holds: ṡ2 = −k2·sat(s2),
    /// so s2·ṡ2 ≤ 0 and the state is driven onto the surface.
    #[test]
    fn reaching_law_drives_s2_to_the_surface((ye, vr, kappa) in on_surface_state(), alpha_e in -1.5f64..1.5) {
        let gains = SlidingModeParams::default();
        let r = Reference { velocity: Vec2::new(vr, 0.0), speed: vr, heading: 0.0, turn_rate: 0.0, accel: 0.0 };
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
