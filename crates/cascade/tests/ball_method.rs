//! A ball with a constant drag coefficient is quadratic drag with b = ρ C_d A / (2m), and
//! it is flown by the method it was given: `--ball beanbag --method integrator` used to
//! fly the hodograph whatever the method said.

use cascade::flight::{
    Air, Ball, BallDrag, FlightModel, Launch, Model, QuadraticDrag, QuadraticMethod,
};
use cascade::integrate::Settings;

/// The same method on the same b gives the same digits: both run the identical
/// integrator code on identical numbers, so equality is exact, not to a tolerance.
#[test]
fn a_constant_cd_ball_keeps_its_method() {
    let g = 9.80665;
    let ball = Ball::preset("beanbag").unwrap();
    let b = ball.drag_rate_per_m(&Air::AT_20C, 1.0);
    let integ = QuadraticMethod::Integrator(Settings::default());
    let bag = BallDrag::new(g, ball, Air::AT_20C)
        .unwrap()
        .with_method(integ);
    let quad = QuadraticDrag::new(g, b).unwrap().with_method(integ);
    let hodo = QuadraticDrag::new(g, b).unwrap();
    for (u, th) in [(6.0, 50.0), (3.0, 30.0), (4.5, 85.0), (7.0, 89.0)] {
        let l = Launch::from_degrees(u, th).unwrap();
        assert_eq!(bag.flight(&l).unwrap(), quad.flight(&l).unwrap());
        // and the method really differs from the hodograph (not a vacuous equality):
        // the two agree to ~1e-12 relative but not to the last bit
        assert_ne!(bag.flight(&l).unwrap(), hodo.flight(&l).unwrap());
        let s = bag.state(&l, 0.3).unwrap();
        assert_eq!(s, quad.state(&l, 0.3).unwrap());
    }
    assert_eq!(Model::Ball(bag).summary(6.0).method, Some("integrator"));
    assert_eq!(
        Model::Ball(BallDrag::new(g, ball, Air::AT_20C).unwrap())
            .summary(6.0)
            .method,
        Some("hodograph")
    );
}
