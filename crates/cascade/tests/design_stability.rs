//! Rhythm, stability and drag-corrected launches against closed forms, the paper's
//! Table 1 and the reference file's drag-corrected launches.

mod common;

use cascade::design::{launch_for_time_and_distance, speed_for_flight_time};
use cascade::flight::{FlightModel, Ideal, Launch, LinearDrag, Model, QuadraticDrag};
use cascade::rhythm::Rhythm;
use cascade::stability::analyze;
use common::{reference_rows, rel_err};
use proptest::prelude::*;

fn table1() -> (Model, Rhythm, Launch) {
    (
        Model::Ideal(Ideal::new(9.8).unwrap()),
        Rhythm::from_period(3, 0.6, 0.0).unwrap(),
        Launch::from_degrees(6.0, 50.0).unwrap(),
    )
}

/// Table 1 of the paper: t_f ≈ 0.94 s, abs(δt) < 0.20 s, abs(δu0) < 1.28 m/s,
/// abs(δθ) < 0.25 rad; the exact values from the closed forms of the ideal model.
#[test]
fn table1_first_order_and_exact_bounds() {
    let (m, r, l) = table1();
    let s = analyze(&m, &r, &l).unwrap();
    let (g, u0, th, beat) = (9.8f64, 6.0f64, 50f64.to_radians(), 0.2f64);
    let tf = 2.0 * u0 * th.sin() / g;
    // closed forms, evaluated in double precision: agreement to a few ulps
    assert!((s.flight_time_s - tf).abs() < 1e-15);
    assert!((s.first_order.speed_m_s - g * beat / (2.0 * th.sin())).abs() < 1e-14);
    assert!((s.first_order.angle_rad - g * beat / (2.0 * u0 * th.cos())).abs() < 1e-14);
    // the paper's printed values (rounded as printed)
    assert_eq!(format!("{:.3}", s.flight_time_s), "0.938");
    assert_eq!(format!("{:.2}", s.first_order.timing_s), "0.20");
    assert_eq!(format!("{:.3}", s.first_order.speed_m_s), "1.279");
    assert_eq!(format!("{:.3}", s.first_order.angle_rad), "0.254");
    assert_eq!(format!("{:.1}", s.first_order.angle_deg), "14.6");
    // exact angle bounds: sin θ' = g (t_f ± Δt) / (2 u0); Brent to ~1e-15 rad
    let minus = ((g * (tf - beat) / (2.0 * u0)).asin() - th).to_degrees();
    let plus = ((g * (tf + beat) / (2.0 * u0)).asin() - th).to_degrees();
    let [a, b] = s.exact.angle_deg;
    assert!((a.unwrap() - minus).abs() < 1e-10 && (b.unwrap() - plus).abs() < 1e-10);
    assert_eq!(
        format!("{:.2} {:.2}", a.unwrap(), b.unwrap()),
        "-12.94 18.34"
    );
    // ideal T_f is linear in u0: the exact speed bounds equal the first-order ones
    let [c, d] = s.exact.speed_m_s;
    assert!((c.unwrap() + s.first_order.speed_m_s).abs() < 1e-12);
    assert!((d.unwrap() - s.first_order.speed_m_s).abs() < 1e-12);
    // not synchronized; eq. (8) gives u0 = gT/(2 sinθ) = 3.838 m/s
    assert!(!s.synchronized);
    let us = s.synchronized_speed_m_s.unwrap();
    assert!((us - g * 0.6 / (2.0 * th.sin())).abs() < 1e-14);
    assert_eq!(format!("{us:.2}"), "3.84");
    assert!(s.warnings.iter().any(|w| w.contains("not synchronized")));
    assert!(s.warnings.iter().any(|w| w.contains("3.618 m away")));
    // conditions: (ii) and (iii) are tautologies and hold; (iv) fails (0.338 s > 0.2 s)
    let c = |id: &str| s.conditions.iter().find(|c| c.id == id).unwrap().clone();
    assert!(c("ii").holds && c("iii").holds);
    assert!(c("ii").explanation.contains("tautology"));
    assert!(!c("iv").holds && (c("iv").value.unwrap() - (tf - 0.6)).abs() < 1e-15);
    assert!(c("vi").explanation.contains("Mixes units"));
}

/// As the beat shrinks, the exact angle bounds approach the first-order bound
/// symmetrically: the asymmetry is second order, so the ratio minus 1 shrinks ∝ Δt.
#[test]
fn exact_bounds_tend_to_first_order_as_beat_shrinks() {
    let m = Model::Ideal(Ideal::new(9.8).unwrap());
    let l = Launch::from_degrees(6.0, 50.0).unwrap();
    let mut last = f64::INFINITY;
    for period in [0.6, 0.06, 0.006, 0.0006] {
        let r = Rhythm::from_period(3, period, 0.0).unwrap();
        let s = analyze(&m, &r, &l).unwrap();
        let [a, b] = s.exact.angle_deg;
        let dev = (b.unwrap() / s.first_order.angle_deg - 1.0)
            .abs()
            .max((-a.unwrap() / s.first_order.angle_deg - 1.0).abs());
        assert!(dev < last / 5.0, "period {period}: deviation {dev}");
        last = dev;
    }
    assert!(last < 1e-3);
}

/// The reference file's drag-corrected launches: u0* at fixed θ restoring the ideal
/// flight time, and (u0*, θ*) restoring the ideal flight time and range, to 1e-10.
#[test]
fn corrected_launches_match_reference() {
    for row in reference_rows().iter().filter(|r| r.model != "ideal") {
        let model = match row.model.as_str() {
            "linear" => Model::Linear(LinearDrag::new(row.g, row.lambda.unwrap()).unwrap()),
            _ => Model::Quadratic(QuadraticDrag::new(row.g, row.b.unwrap()).unwrap()),
        };
        let th = row.theta_deg.to_radians();
        let t = row.target_t_flight.unwrap();
        let d = speed_for_flight_time(&model, th, t).unwrap();
        let e = rel_err(d.launch.speed_m_s(), row.u0_star_time.unwrap());
        assert!(e < 1e-10, "case {} {}: u0* {e:e}", row.case_id, row.model);
        let p = launch_for_time_and_distance(&model, t, row.target_range.unwrap()).unwrap();
        let e1 = rel_err(p.launch.speed_m_s(), row.u0_star_pair.unwrap());
        let e2 = rel_err(p.launch.angle_deg(), row.theta_star_pair_deg.unwrap());
        assert!(
            e1 < 1e-10 && e2 < 1e-10,
            "case {} {}: pair {e1:e} {e2:e}",
            row.case_id,
            row.model
        );
        assert!(p.residual < 1e-12 && d.residual < 1e-12);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// Corrected launches re-fly to their targets (flight time and catch distance) to
    /// 1e-12, under quadratic drag from negligible to strong.
    #[test]
    fn corrected_launches_refly_to_their_targets(t in 0.3f64..1.5, dist in 0.05f64..1.0, log_b in -4.0f64..-0.5) {
        let model = Model::Quadratic(QuadraticDrag::new(9.80665, 10f64.powf(log_b)).unwrap());
        let p = launch_for_time_and_distance(&model, t, dist).unwrap();
        let f = model.flight(&p.launch).unwrap();
        prop_assert!(rel_err(f.flight_time_s, t) < 1e-12);
        prop_assert!(rel_err(f.range_m, dist) < 1e-12);
        let d = speed_for_flight_time(&model, 1.2, t).unwrap();
        prop_assert!(rel_err(model.flight(&d.launch).unwrap().flight_time_s, t) < 1e-12);
    }
}

/// An unreachable target says so instead of returning a wrong launch.
#[test]
fn unreachable_targets_are_errors() {
    let model = Model::Quadratic(QuadraticDrag::new(9.80665, 2.0).unwrap());
    let e = launch_for_time_and_distance(&model, 1.0, 50.0).unwrap_err();
    assert!(e.to_string().starts_with("no launch reaches"), "{e}");
    assert!(speed_for_flight_time(&model, 0.5, -1.0).is_err());
}
