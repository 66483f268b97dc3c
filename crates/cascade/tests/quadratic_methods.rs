//! The two independent quadratic-drag methods (hodograph quadrature and the DOP853
//! integrator with event location) agree over a wide range of launches, and the
//! quadratic model has the right limits and invariants.
//!
//! The integrator runs at 1e-14 here (its default, 1e-12, is checked against the
//! reference flights in `reference.rs`). Agreement tolerance: 1e-11 relative for times, heights, speeds and angles; the range
//! to 1e-11 of the flight's own length scale max(range, apex height), because for a
//! near-vertical launch the range is millimetres and the integrator's error on it is
//! absolute (its tolerance is per component).

use cascade::flight::{FlightModel, Ideal, Launch, QuadraticDrag, QuadraticMethod};
use cascade::integrate::Settings;
use proptest::prelude::*;

/// The integrator as the oracle: tolerance 1e-14, two orders of magnitude tighter than
/// the agreement asked for.
fn oracle() -> Settings {
    Settings::default().with_tolerance(1e-14, 1e-14).unwrap()
}

fn compare(u0: f64, theta_deg: f64, b: f64, g: f64) -> Result<(), String> {
    let launch = Launch::from_degrees(u0, theta_deg).unwrap();
    let h = QuadraticDrag::new(g, b).unwrap().flight(&launch).unwrap();
    let rk = QuadraticDrag::new(g, b)
        .unwrap()
        .with_method(QuadraticMethod::Integrator(oracle()))
        .flight(&launch)
        .unwrap();
    let scale = rk.range_m.max(rk.apex_height_m);
    let checks = [
        (
            "flight_time",
            h.flight_time_s,
            rk.flight_time_s,
            rk.flight_time_s,
        ),
        ("apex_time", h.apex_time_s, rk.apex_time_s, rk.apex_time_s),
        (
            "apex_height",
            h.apex_height_m,
            rk.apex_height_m,
            rk.apex_height_m,
        ),
        ("range", h.range_m, rk.range_m, scale),
        (
            "landing_speed",
            h.landing_speed_m_s,
            rk.landing_speed_m_s,
            rk.landing_speed_m_s,
        ),
        (
            "landing_angle",
            h.landing_angle_rad,
            rk.landing_angle_rad,
            rk.landing_angle_rad,
        ),
    ];
    for (name, a, b_, s) in checks {
        let e = (a - b_).abs() / s;
        if e.is_nan() || e > 1e-11 {
            return Err(format!(
                "u0={u0} θ={theta_deg}° b={b}: {name} hodograph {a} vs integrator {b_} (rel {e:e})"
            ));
        }
    }
    Ok(())
}

/// A deterministic grid over juggling and far beyond it: 0.3-30 m/s, 0.1°-89.99°,
/// b from 1e-6 to 3 1/m (drag up to ~270 g at launch).
#[test]
fn hodograph_and_integrator_agree_on_a_wide_grid() {
    let mut failures = Vec::new();
    for &u0 in &[0.3, 1.0, 3.0, 6.0, 12.0, 30.0] {
        for &th in &[0.1, 1.0, 10.0, 30.0, 50.0, 70.0, 85.0, 89.0, 89.99] {
            for &b in &[0.0, 1e-6, 1e-3, 0.0078, 0.05, 0.3, 1.0, 3.0] {
                if let Err(e) = compare(u0, th, b, 9.80665) {
                    failures.push(e);
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} disagreements:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Random launches anywhere in the same box, and gravity from the Moon's to Jupiter's.
    #[test]
    fn methods_agree_on_random_launches(
        u0 in 0.3f64..30.0,
        th in 0.1f64..89.99,
        log_b in -6.0f64..0.5,
        g in 1.6f64..25.0,
    ) {
        compare(u0, th, 10f64.powf(log_b), g).map_err(TestCaseError::fail)?;
    }

    /// Drag shortens the flight, lowers the apex and the range, and slows the landing;
    /// the descent is steeper than the ascent.
    #[test]
    fn drag_shortens_and_lowers(u0 in 0.5f64..20.0, th in 1.0f64..89.0, log_b in -4.0f64..0.0) {
        let launch = Launch::from_degrees(u0, th).unwrap();
        let ideal = Ideal::new(9.80665).unwrap().flight(&launch).unwrap();
        let q = QuadraticDrag::new(9.80665, 10f64.powf(log_b)).unwrap().flight(&launch).unwrap();
        prop_assert!(q.flight_time_s < ideal.flight_time_s);
        prop_assert!(q.apex_height_m < ideal.apex_height_m);
        prop_assert!(q.range_m < ideal.range_m);
        prop_assert!(q.landing_speed_m_s < u0);
        prop_assert!(q.landing_angle_rad > launch.angle_rad());
        prop_assert!(q.apex_time_s < q.flight_time_s - q.apex_time_s);
    }
}

/// b → 0: the quadratic model tends to the ideal one, with the first correction linear
/// in b (so b = 1e-9 moves the flight time by about 1e-9 relative, not more).
#[test]
fn vanishing_drag_gives_the_ideal_flight() {
    let launch = Launch::from_degrees(6.0, 50.0).unwrap();
    let ideal = Ideal::new(9.8).unwrap().flight(&launch).unwrap();
    let zero = QuadraticDrag::new(9.8, 0.0)
        .unwrap()
        .flight(&launch)
        .unwrap();
    // b = 0 exactly: quadrature of polynomials-in-exp, to rounding.
    assert!((zero.flight_time_s / ideal.flight_time_s - 1.0).abs() < 1e-14);
    assert!((zero.range_m / ideal.range_m - 1.0).abs() < 1e-14);
    let tiny = QuadraticDrag::new(9.8, 1e-9)
        .unwrap()
        .flight(&launch)
        .unwrap();
    let rel = 1.0 - tiny.flight_time_s / ideal.flight_time_s;
    assert!(rel > 0.0 && rel < 1e-8, "{rel}");
}

/// θ = 90°: the closed form of vertical flight, and continuity with a launch 1e-7° off.
#[test]
fn vertical_launch_closed_form_and_continuity() {
    let (g, b, v0) = (9.80665f64, 0.05f64, 7.0f64);
    let vertical = QuadraticDrag::new(g, b)
        .unwrap()
        .flight(&Launch::from_degrees(v0, 90.0).unwrap())
        .unwrap();
    let vt = (g / b).sqrt();
    // t_up = (vt/g) atan(v0/vt), t_down = (vt/g) asinh(v0/vt) (standard results).
    let t = vt / g * ((v0 / vt).atan() + (v0 / vt).asinh());
    assert!((vertical.flight_time_s - t).abs() < 1e-15 * t);
    let near = QuadraticDrag::new(g, b)
        .unwrap()
        .flight(&Launch::from_degrees(v0, 90.0 - 1e-7).unwrap())
        .unwrap();
    // O(cos²θ) ≈ 3e-18 difference: agreement to 1e-13 checks the hodograph's steep end.
    assert!((near.flight_time_s / vertical.flight_time_s - 1.0).abs() < 1e-13);
}

/// Issue 11, item 3: at the corners of the ranges the quadratic model stays right.
/// Independent sources: dimensional analysis (a flight depends on g, u0, b only through
/// q² = b u0²/g, in units of u0/g, u0²/g and u0), so an extreme-scale launch must equal
/// its juggling-scale twin (g = 9.80665, u0 = 5-50 m/s, flown in SI units, no rescaling
/// involved).
#[test]
fn extreme_scales_match_their_juggling_scale_twin() {
    let cases: [(f64, f64, f64, f64); 6] = [
        // (g, u0, θ, b): q² from 1e-12 to 1e6, time scales u0/g from 1e-10 to 1e11 s
        (1e-6, 1e5, 45.0, 1e-14),
        (1e-6, 1e2, 45.0, 1e-4),
        (1e4, 1e-6, 30.0, 1e4),
        (1e-6, 1e-3, 80.0, 1e-2),
        (1e4, 1e5, 60.0, 1e-6),
        (1e-3, 10.0, 0.005, 1e-5),
    ];
    let g1: f64 = 9.80665;
    for (g, u0, th, b) in cases {
        let q2 = b * u0 * u0 / g;
        // 5 m/s, or fast enough that the twin's b stays in its range
        let u1 = (q2 * g1 / 1e4).sqrt().max(5.0);
        let l = Launch::from_degrees(u0, th).unwrap();
        let twin_l = Launch::from_degrees(u1, th).unwrap();
        let twin_b = q2 * g1 / (u1 * u1);
        let twin = QuadraticDrag::new(g1, twin_b)
            .unwrap()
            .with_method(QuadraticMethod::Integrator(oracle()))
            .flight(&twin_l)
            .unwrap();
        let (t, len) = (u0 / g / (u1 / g1), u0 * u0 / g / (u1 * u1 / g1));
        for method in [
            QuadraticMethod::default(),
            QuadraticMethod::Integrator(Settings::default()),
        ] {
            let f = QuadraticDrag::new(g, b)
                .unwrap()
                .with_method(method)
                .flight(&l)
                .unwrap();
            // 1e-9: the default integrator's tolerance (1e-12) on a flight in units
            // that differ by up to 1e10 from SI, plus the twin's own 1e-14
            for (name, a, want) in [
                ("T", f.flight_time_s, twin.flight_time_s * t),
                ("t_apex", f.apex_time_s, twin.apex_time_s * t),
                ("H", f.apex_height_m, twin.apex_height_m * len),
                ("R", f.range_m, twin.range_m * len),
                (
                    "v_land",
                    f.landing_speed_m_s,
                    twin.landing_speed_m_s * u0 / u1,
                ),
            ] {
                assert!(
                    (a / want - 1.0).abs() < 1e-9,
                    "g={g} u0={u0} θ={th} b={b} {method:?}: {name} {a} vs twin {want}"
                );
            }
        }
    }
}

/// The strongest drag of the ranges (q² = b u0²/g = 1e20, where the hodograph
/// quadrature used to be 30 % off) and the flattest launch (0.000001°, where it was 1e-8
/// off even without air) are flown by the integrator: against a 1e-14 integration in SI
/// units, and against the exact ideal flight.
#[test]
fn hodograph_hands_its_failing_corners_to_the_integrator() {
    let (g, u0, b) = (1e-6, 1e5, 1e4);
    let l = Launch::from_degrees(u0, 45.0).unwrap();
    let f = QuadraticDrag::new(g, b).unwrap().flight(&l).unwrap();
    let tight = Settings::default()
        .with_tolerance(1e-14, 1e-15)
        .unwrap()
        .with_max_steps(10_000_000)
        .unwrap();
    let r = QuadraticDrag::new(g, b)
        .unwrap()
        .with_method(QuadraticMethod::Integrator(tight))
        .flight(&l)
        .unwrap();
    // 1e-10: both integrations, one at 1e-12 in its own units, one at 1e-14
    assert!(
        (f.flight_time_s / r.flight_time_s - 1.0).abs() < 1e-10,
        "{f:?} {r:?}"
    );
    assert!((f.apex_height_m / r.apex_height_m - 1.0).abs() < 1e-10);
    // the descent at the terminal speed sqrt(g/b) = 1e-5 m/s: T ≈ 181 s (was 133.6)
    assert!((f.flight_time_s - 180.953_724_75).abs() < 1e-6);
    assert!((f.landing_speed_m_s / 1e-5 - 1.0).abs() < 1e-9);

    let l = Launch::from_degrees(1.0, 1e-6).unwrap();
    let f = QuadraticDrag::new(9.8, 0.0).unwrap().flight(&l).unwrap();
    let i = Ideal::new(9.8).unwrap().flight(&l).unwrap();
    // 1e-12: the ideal closed form against the integration of a parabola
    assert!(
        (f.flight_time_s / i.flight_time_s - 1.0).abs() < 1e-12,
        "{f:?} {i:?}"
    );
    assert!((f.range_m / i.range_m - 1.0).abs() < 1e-12);
}

/// One row of `tests/data/juggling-40.csv`.
struct JugglingRow {
    case_id: u32,
    g: f64,
    b: f64,
    u0: f64,
    el: f64,
    want: [f64; 6],
}

fn juggling_rows() -> Vec<JugglingRow> {
    let path =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/juggling-40.csv");
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    rdr.records()
        .map(|r| {
            let r = r.unwrap();
            let n = |i: usize| -> f64 { r[i].parse().unwrap() };
            JugglingRow {
                case_id: r[0].parse().unwrap(),
                g: n(1),
                b: n(2),
                u0: n(3),
                el: n(4),
                want: [n(5), n(6), n(7), n(8), n(9), n(10)],
            }
        })
        .collect()
}

/// Issue 12, "Precision over the whole input domain": 40 juggling-like throws (u0 2-12
/// m/s, elevation 10°-89.999°, b 0.001-0.1 1/m, caught at release height) and the
/// issue's steep example (6 m/s at 89.999°, b = 5) against 40-digit references
/// (`tests/data/juggling-40.csv`: hodograph quadrature checked by a Taylor integrator),
/// every quantity relative to itself, the range too (a near-vertical throw's range is
/// millimetres: the integrator used to hold it to an absolute 1e-12 m only, 5.6e-8
/// relative on the example).
///
/// Measured worst relative errors: see the eprintln (and the README's table). Bounds:
/// the hodograph 1e-12 (its claim); the integrator at its default tolerance 1e-11 (the
/// per-step tolerance 1e-12 accumulated over a flight and its two events).
#[test]
fn juggling_throws_are_precise_in_every_quantity() {
    let rows = juggling_rows();
    assert_eq!(rows.len(), 41);
    for (name, method, tol) in [
        ("hodograph", QuadraticMethod::default(), 1e-12),
        (
            "integrator",
            QuadraticMethod::Integrator(Settings::default()),
            1e-11,
        ),
    ] {
        let mut worst = (0.0f64, String::new());
        for r in &rows {
            let m = QuadraticDrag::new(r.g, r.b).unwrap().with_method(method);
            let f = m
                .flight(&Launch::from_degrees(r.u0, r.el).unwrap())
                .unwrap();
            let got = [
                f.flight_time_s,
                f.apex_time_s,
                f.apex_height_m,
                f.range_m,
                f.landing_speed_m_s,
                f.landing_angle_deg(),
            ];
            for (k, (g, w)) in got.iter().zip(r.want).enumerate() {
                let e = ((g - w) / w).abs();
                let col = [
                    "t_flight",
                    "t_apex",
                    "h_apex",
                    "range",
                    "v_land",
                    "land_angle",
                ][k];
                assert!(
                    e <= tol,
                    "{name} case {} (u0 {} el {} b {}): {col} {g} vs {w}, relative {e:e}",
                    r.case_id,
                    r.u0,
                    r.el,
                    r.b
                );
                if e > worst.0 {
                    worst = (e, format!("case {} {col}", r.case_id));
                }
            }
        }
        eprintln!(
            "juggling-40 {name}: worst relative error {:e} ({})",
            worst.0, worst.1
        );
    }
}
