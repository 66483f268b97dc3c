//! Every flight model against the high-precision reference flights of
//! `tests/data/flights.csv` (mpmath at 40 digits, two independent methods).
//!
//! Tolerances (relative, every row, every column): ideal and linear 1e-13 (closed
//! forms: a few ulps per operation over ~20 operations); quadratic 1e-10 at the default
//! settings, for both the hodograph quadrature and the Runge-Kutta integrator.

mod common;

use cascade::flight::{
    Flight, FlightModel, Ideal, Launch, LinearDrag, QuadraticDrag, QuadraticMethod,
};
use cascade::integrate::Settings;
use common::{reference_rows, rel_err, RefRow};

fn worst(row: &RefRow, f: &Flight) -> (f64, &'static str) {
    let pairs = [
        (f.flight_time_s, row.t_flight, "t_flight"),
        (f.apex_time_s, row.t_apex, "t_apex"),
        (f.apex_height_m, row.h_apex, "h_apex"),
        (f.range_m, row.range, "range"),
        (f.landing_speed_m_s, row.v_land, "v_land"),
        (f.landing_angle_deg(), row.land_angle_deg, "land_angle"),
    ];
    pairs
        .iter()
        .map(|&(g, w, n)| (rel_err(g, w), n))
        .fold((0.0, ""), |a, b| if b.0 > a.0 { b } else { a })
}

fn check_model(model_name: &str, tol: f64, make: impl Fn(&RefRow) -> Box<dyn FlightModel>) {
    let mut max = 0.0f64;
    for row in reference_rows().iter().filter(|r| r.model == model_name) {
        let m = make(row);
        let launch = Launch::from_degrees(row.u0, row.theta_deg).unwrap();
        let f = m.flight(&launch).unwrap();
        let (e, col) = worst(row, &f);
        max = max.max(e);
        assert!(
            e <= tol,
            "{model_name} case {}: {col} relative error {e:e} > {tol:e}",
            row.case_id
        );
    }
    eprintln!("{model_name}: worst relative error {max:e}");
}

#[test]
fn ideal_matches_reference() {
    check_model("ideal", 1e-13, |r| Box::new(Ideal::new(r.g).unwrap()));
}

#[test]
fn linear_matches_reference() {
    check_model("linear", 1e-13, |r| {
        Box::new(LinearDrag::new(r.g, r.lambda.unwrap()).unwrap())
    });
}

#[test]
fn quadratic_hodograph_matches_reference() {
    check_model("quadratic", 1e-10, |r| {
        Box::new(QuadraticDrag::new(r.g, r.b.unwrap()).unwrap())
    });
}

#[test]
fn quadratic_integrator_matches_reference() {
    check_model("quadratic", 1e-10, |r| {
        Box::new(
            QuadraticDrag::new(r.g, r.b.unwrap())
                .unwrap()
                .with_method(QuadraticMethod::Integrator(Settings::default())),
        )
    });
}

/// The looser tolerance the integrator benchmark also runs at (rtol = atol = 1e-11)
/// still meets the 1e-10 accuracy the speed target is stated for.
#[test]
fn quadratic_integrator_at_benchmark_tolerance_matches_reference() {
    check_model("quadratic", 1e-10, |r| {
        Box::new(QuadraticDrag::new(r.g, r.b.unwrap()).unwrap().with_method(
            QuadraticMethod::Integrator(Settings::default().with_tolerance(1e-11, 1e-11).unwrap()),
        ))
    });
}
