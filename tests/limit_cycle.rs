use hybridnav::math::{Vec2, cross};
use hybridnav::paper::limit_cycle::{Direction, LimitCycle, choose_direction, obstacle_frame};

fn cycle(direction: Direction) -> LimitCycle {
    LimitCycle { centre: Vec2::new(0.3, -0.2), radius: 1.0, direction, omega0: 1.0, speed_cap: f64::INFINITY }
}

/// Figure 8: from starts inside and outside the circle, trajectories of eq. (7) converge to
/// radius Rc and turn clockwise for a = 1, counter-clockwise for a = −1.
#[test]
fn figure_8_trajectories_converge_to_rc_in_the_chosen_direction() {
    let starts = [
        (0.05, 0.0),
        (0.0, -0.3),
        (0.4, 0.4),
        (-0.6, 0.1),
        (1.6, 0.0),
        (0.0, 1.8),
        (-1.3, -1.3),
        (1.1, -0.9),
        (2.5, 2.0),
    ];
    for direction in [Direction::Clockwise, Direction::CounterClockwise] {
        let lc = cycle(direction);
        for &(x, y) in &starts {
            let mut p = lc.centre + Vec2::new(x, y);
            let dt = 0.002;
            for _ in 0..15_000 {
                p = lc.advance(p, dt);
            }
            let r = (p - lc.centre).norm();
            assert!((r - 1.0).abs() < 0.01, "{direction:?} from ({x}, {y}): r = {r}");
            let spin = cross(p - lc.centre, lc.field(p));
            match direction {
                Direction::Clockwise => {
                    assert!(spin < 0.0, "a = 1 must turn clockwise from ({x}, {y})")
                }
                Direction::CounterClockwise => {
                    assert!(spin > 0.0, "a = −1 must turn counter-clockwise from ({x}, {y})")
                }
            }
        }
    }
}

/// The dimensionless form keeps the field's speed on the circle at ω0·Rc for any Rc.
#[test]
fn speed_on_the_circle_is_omega0_times_rc() {
    for rc in [0.055, 0.1, 1.0, 3.0] {
        let lc = LimitCycle {
            centre: Vec2::zeros(),
            radius: rc,
            direction: Direction::Clockwise,
            omega0: 0.1 / rc,
            speed_cap: 0.1,
        };
        let p = Vec2::new(rc * 0.6, rc * 0.8);
        assert!((lc.field(p).norm() - 0.1).abs() < 1e-12);
        let far = Vec2::new(4.0 * rc, 0.0);
        assert!((lc.reference(far).speed - 0.1).abs() < 1e-12, "capped far away");
    }
}

/// Eq. (8)–(9) on hand-placed cases on both sides of the obstacle–target axis.
#[test]
fn direction_rule_of_equation_9_on_both_sides_of_the_axis() {
    let centre = Vec2::new(1.0, 1.0);
    // Axis pointing north-east (β = 45°).
    let target = Vec2::new(2.0, 2.0);
    let left_of_axis = Vec2::new(0.0, 0.5); // yro > 0
    let right_of_axis = Vec2::new(0.5, 0.0); // yro < 0
    assert!(obstacle_frame(left_of_axis, centre, target).y > 0.0);
    assert_eq!(choose_direction(left_of_axis, centre, target), Direction::Clockwise);
    assert_eq!(choose_direction(right_of_axis, centre, target), Direction::CounterClockwise);
    // On the axis, behind the obstacle: yro = 0 → clockwise (yro ≥ 0).
    assert_eq!(choose_direction(Vec2::new(0.0, 1.0), centre, Vec2::new(3.0, 1.0)), Direction::Clockwise);
    // Axis pointing west (β = 180°): north of it is yro < 0.
    let west = Vec2::new(-3.0, 1.0);
    assert_eq!(choose_direction(Vec2::new(2.0, 1.3), centre, west), Direction::CounterClockwise);
    assert_eq!(choose_direction(Vec2::new(2.0, 0.7), centre, west), Direction::Clockwise);
    let frame = obstacle_frame(Vec2::new(2.0, 1.3), centre, west);
    assert!((frame.x + 1.0).abs() < 1e-12 && (frame.y + 0.3).abs() < 1e-12, "{frame:?}");
}

/// The avoidance step hands the RK4 advance the reference's velocity as its first stage
/// (`advance_from`): that is the capped field at the point, bit for bit, so the virtual
/// target moves exactly as `advance` moves it, inside and outside the circle, capped or not.
#[test]
fn advance_from_the_reference_velocity_is_advance() {
    for direction in [Direction::Clockwise, Direction::CounterClockwise] {
        for speed_cap in [f64::INFINITY, 0.4, 0.05] {
            let lc = LimitCycle { speed_cap, ..cycle(direction) };
            for i in 0..400 {
                let angle = i as f64 * 0.37;
                let r = 0.02 + 0.01 * i as f64;
                let p = lc.centre + Vec2::new(r * angle.cos(), r * angle.sin());
                let k1 = lc.reference(p).velocity;
                for dt in [0.01, 0.05] {
                    let (a, b) = (lc.advance_from(p, k1, dt), lc.advance(p, dt));
                    assert_eq!(
                        (a.x.to_bits(), a.y.to_bits()),
                        (b.x.to_bits(), b.y.to_bits()),
                        "at {p:?}, cap {speed_cap}"
                    );
                }
            }
        }
    }
}
