//! Physical invariants and limits of the flight models, each checked against an
//! independent closed form or a numerical method that shares no code with the model:
//! energy is conserved in vacuum, drag shortens and lowers every flight, the linear model
//! tends to the ideal one as λ → 0, its Lambert-W flight time is a root of y(τ) found by
//! bisection, and its closed-form state matches the integrator.

use cascade::flight::{FlightModel, Ideal, Launch, LinearDrag};
use cascade::integrate::{integrate, Settings};
use proptest::prelude::*;

#[path = "common/csv_props.rs"]
mod csv_props;
#[path = "common/flight_props.rs"]
mod flight_props;
use flight_props::{check_case, check_space_case, log_in, Case, SpaceCase};

/// A case inside the ranges (log-uniform over each, so the corners are reached), or,
/// with `raw`, any f64 at all for one of its numbers.
fn case_strategy() -> impl Strategy<Value = Case> {
    (
        0u8..6,
        prop::array::uniform8(0.0f64..1.0),
        prop::array::uniform2(0.0f64..1.0),
        prop::option::weighted(0.1, (0usize..8, any::<f64>())),
    )
        .prop_map(|(kind, f, t, raw)| {
            let drag_hi = [1.0, 1e6, 1e4, 1e4, 100.0, 1.0][kind as usize];
            let mut c = Case {
                kind,
                gravity: log_in(f[0], 1e-6, 1e4),
                drag: if f[1] < 0.05 {
                    0.0
                } else {
                    log_in(f[1], 1e-9, drag_hi)
                },
                ball: [
                    log_in(f[2], 1e-3, 1.0),
                    log_in(f[3], 1e-3, 0.2),
                    log_in(f[4], 1e-3, 70.0),
                    log_in(f[5], 1e-6, 1e-4),
                ],
                speed: log_in(f[6], 1e-6, 1e5),
                angle_deg: if f[7] > 0.95 {
                    90.0
                } else {
                    log_in(f[7], 1e-6, 90.0)
                },
                flight_time: 0.0,
                distance: 0.0,
            };
            // design targets near what the juggler's range of launches can reach
            c.flight_time = log_in(t[0], 1e-3, 10.0);
            c.distance = if t[1] < 0.1 {
                0.0
            } else {
                log_in(t[1], 1e-3, 3.0)
            };
            if let Some((i, v)) = raw {
                match i {
                    0 => c.gravity = v,
                    1 => c.drag = v,
                    2 => c.speed = v,
                    3 => c.angle_deg = v,
                    4 => c.ball[0] = v,
                    5 => c.ball[1] = v,
                    6 => c.flight_time = v,
                    _ => c.distance = v,
                }
            }
            c
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Issue 11, item 3: any model and launch is refused with a parameter error or flies
    /// to finite numbers within the bounds every drag obeys (`flight_props::check_flight`).
    #[test]
    fn every_flight_is_refused_or_finite_and_sane(c in case_strategy()) {
        if let Err(e) = check_case(&c, false) {
            prop_assert!(false, "{}", e);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    /// Issue 12: any flight in space (elevation of any sign, azimuth, catch height, wind)
    /// is refused with a typed error or finite and consistent (`check_space_case`).
    #[test]
    fn every_flight_in_space_is_refused_or_consistent(
        c in case_strategy(),
        el in -95.0f64..95.0,
        az in -400.0f64..400.0,
        h_frac in -3.0f64..1.2,
        wind in proptest::array::uniform3(-5.0f64..5.0),
        calm in proptest::bool::ANY,
    ) {
        // the catch height as a fraction of the ideal apex (so most cases are reachable)
        let vy = c.speed * el.to_radians().sin();
        let apex = (vy.max(0.0).powi(2) / (2.0 * c.gravity)).max(c.speed * c.speed / c.gravity * 0.1);
        let s = SpaceCase {
            case: c,
            elevation_deg: el,
            azimuth_deg: az,
            catch_height_m: h_frac * apex,
            wind_m_s: if calm { [0.0; 3] } else { wind },
        };
        if let Err(e) = check_space_case(&s) {
            prop_assert!(false, "{}", e);
        }
    }

    /// The inverse problems: a designed launch re-flies to its flight time (and catch
    /// distance) within 1e-9, or the design is refused with a typed error.
    #[test]
    fn designed_launches_refly_to_their_targets(c in case_strategy()) {
        if let Err(e) = check_case(&c, true) {
            prop_assert!(false, "{}", e);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Vacuum: ½v² + g y is the same at every τ (to rounding: 1e-13 relative).
    #[test]
    fn energy_is_conserved_in_vacuum(u0 in 0.1f64..50.0, th in 0.1f64..90.0, frac in 0.0f64..1.0) {
        let m = Ideal::new(9.80665).unwrap();
        let l = Launch::from_degrees(u0, th).unwrap();
        let tf = m.flight(&l).unwrap().flight_time_s;
        let s = m.state(&l, frac * tf).unwrap();
        let e = 0.5 * s.speed_m_s().powi(2) + 9.80665 * s.y_m;
        prop_assert!((e / (0.5 * u0 * u0) - 1.0).abs() < 1e-13);
    }

    /// Linear drag: the returned flight time is where y(τ) returns to 0. Independent
    /// check: bisection on the closed-form y(τ) over (apex, ideal flight time], 200 halvings.
    #[test]
    fn linear_flight_time_is_the_root_of_y(u0 in 0.5f64..30.0, th in 1.0f64..89.0, log_l in -3.0f64..1.0) {
        let lam = 10f64.powf(log_l);
        let m = LinearDrag::new(9.80665, lam).unwrap();
        let l = Launch::from_degrees(u0, th).unwrap();
        let f = m.flight(&l).unwrap();
        let (mut a, mut b) = (f.apex_time_s, 2.0 * l.vy_m_s() / 9.80665);
        for _ in 0..200 {
            let c = 0.5 * (a + b);
            if m.state(&l, c).unwrap().y_m > 0.0 { a = c } else { b = c }
        }
        // bisection brackets the root of a function whose slope is vy ~ u0: the
        // rounding of y limits the root to ~1e-14 relative
        prop_assert!((f.flight_time_s / (0.5 * (a + b)) - 1.0).abs() < 1e-12);
        // and the landing state from the closed-form trajectory matches the summary
        let s = m.state(&l, f.flight_time_s).unwrap();
        prop_assert!((s.x_m / f.range_m - 1.0).abs() < 1e-12);
        prop_assert!((s.speed_m_s() / f.landing_speed_m_s - 1.0).abs() < 1e-12);
    }

    /// Linear drag: the closed-form state (eqs. 31-34) equals the DOP853 integration of
    /// dv/dt = -g ŷ - λ v (eqs. 29-30), to the integrator's tolerance.
    #[test]
    fn linear_state_matches_integration(u0 in 0.5f64..20.0, th in 1.0f64..89.0, lam in 0.0f64..3.0, tau in 0.0f64..2.0) {
        let m = LinearDrag::new(9.80665, lam).unwrap();
        let l = Launch::from_degrees(u0, th).unwrap();
        let s = m.state(&l, tau).unwrap();
        let rhs = |_t: f64, y: &[f64; 4]| [y[2], y[3], -lam * y[2], -9.80665 - lam * y[3]];
        let y = integrate(&rhs, 0.0, [0.0, 0.0, l.vx_m_s(), l.vy_m_s()], tau, Settings::default()).unwrap();
        let scale = u0 * (1.0 + tau);
        for (a, b) in [(s.x_m, y[0]), (s.y_m, y[1]), (s.vx_m_s, y[2]), (s.vy_m_s, y[3])] {
            prop_assert!((a - b).abs() < 1e-11 * scale, "{a} vs {b}");
        }
    }

    /// Drag shortens the flight, lowers the apex and shortens the range.
    #[test]
    fn linear_drag_shortens_and_lowers(u0 in 0.5f64..20.0, th in 1.0f64..89.0, log_l in -6.0f64..1.0) {
        let l = Launch::from_degrees(u0, th).unwrap();
        let i = Ideal::new(9.80665).unwrap().flight(&l).unwrap();
        let d = LinearDrag::new(9.80665, 10f64.powf(log_l)).unwrap().flight(&l).unwrap();
        prop_assert!(d.flight_time_s < i.flight_time_s);
        prop_assert!(d.apex_height_m < i.apex_height_m);
        prop_assert!(d.range_m < i.range_m);
        prop_assert!(d.landing_angle_rad > l.angle_rad());
    }
}

/// λ → 0: every quantity tends to the ideal one with a first-order correction linear in
/// λ. With ε = λ v0y/g, T_f/T0 = (1 + ω/ε)/2 and ω = ε - 2ε²/3 + O(ε³), so
/// T_f/T0 - 1 = -ε/3 + O(ε²). Resolving that at ε = 1e-12 needs full precision on the
/// small-ε branch; the textbook Lambert-W form cannot resolve it at all.
#[test]
fn linear_tends_to_ideal_with_the_right_first_order_term() {
    let l = Launch::from_degrees(6.0, 50.0).unwrap();
    let ideal = Ideal::new(9.8).unwrap().flight(&l).unwrap();
    for lam in [1e-12, 1e-9, 1e-6] {
        let d = LinearDrag::new(9.8, lam).unwrap().flight(&l).unwrap();
        let eps = lam * l.vy_m_s() / 9.8;
        // T_f/T0 = (1 + ω/ε)/2 = 1 - ε/3 + O(ε²)
        let got = d.flight_time_s / ideal.flight_time_s - 1.0;
        assert!(
            (got / (-eps / 3.0) - 1.0).abs() < 1e-3 + 1e-15 / eps,
            "λ={lam}: {got:e} vs {:e}",
            -eps / 3.0
        );
        assert!((d.range_m / ideal.range_m - 1.0).abs() < 10.0 * eps);
        assert!((d.apex_height_m / ideal.apex_height_m - 1.0).abs() < 10.0 * eps);
    }
    let zero = LinearDrag::new(9.8, 0.0).unwrap().flight(&l).unwrap();
    assert_eq!(zero.flight_time_s, ideal.flight_time_s);
}

/// Ideal model: apex symmetry (t_apex = T_f/2, landing speed = u0, landing angle = θ) and
/// the paper's eq. (14): with u0 = gT/(2 sinθ) (eq. 8) the apex is H = gT²/8.
#[test]
fn ideal_symmetry_and_eq14() {
    let g = 9.8;
    let period = 0.6;
    let th = 50f64.to_radians();
    let l = Launch::new(g * period / (2.0 * th.sin()), th).unwrap();
    let f = Ideal::new(g).unwrap().flight(&l).unwrap();
    assert!((f.flight_time_s - period).abs() < 1e-15);
    assert!((f.apex_height_m - g * period * period / 8.0).abs() < 1e-15);
    assert!((2.0 * f.apex_time_s - f.flight_time_s).abs() < 1e-15);
    assert!((f.landing_angle_rad - th).abs() < 1e-15);
}

/// A flights CSV of `rows` launches inside the ranges, with a pass-through column that
/// holds commas, quotes and line breaks, and the byte offsets of its rows.
fn csv_strategy() -> impl Strategy<Value = (Vec<u8>, u64)> {
    prop::collection::vec((0.0f64..1.0, 0.0f64..1.0, "[a-z,\"\n ]{0,6}"), 0..40).prop_map(|rows| {
        let mut text = b"note,speed_m_s,angle_deg\n".to_vec();
        for (u, a, note) in &rows {
            let note = format!("\"{}\"", note.replace('"', "\"\""));
            let (u, a) = (log_in(*u, 1e-6, 1e5), log_in(*a, 1e-6, 90.0));
            text.extend(format!("{note},{u},{a}\n").bytes());
        }
        (text, rows.len() as u64)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Issue 11, item 12: a well-formed table flies every row, one finite output record
    /// per input row (counted by an independent reader), in chunks of any size.
    #[test]
    fn csv_rows_all_fly_to_finite_records((text, n) in csv_strategy(), chunk in 1usize..8) {
        let m = cascade::flight::QuadraticDrag::new(9.80665, 0.05).unwrap();
        if let Err(e) = csv_props::check_csv(&text, &m, chunk, Some(n)) {
            prop_assert!(false, "{}", e);
        }
    }

    /// Any damage to a table (bytes cut, replaced or inserted, quotes among them) is an
    /// error naming its position, or a table that still flies to finite records.
    #[test]
    fn damaged_csv_is_an_error_with_a_position_or_finite(
        (text, _) in csv_strategy(),
        edits in prop::collection::vec((0.0f64..1.0, 0u8..4, prop::sample::select(b"\",\n\r9-e.x\xff".to_vec())), 1..4),
    ) {
        let mut t = text;
        for (at, op, byte) in edits {
            let i = ((at * t.len() as f64) as usize).min(t.len());
            match op {
                0 => t.truncate(i),
                1 if i < t.len() => t[i] = byte,
                _ => t.insert(i, byte),
            }
        }
        let m = cascade::flight::Ideal::new(9.80665).unwrap();
        if let Err(e) = csv_props::check_csv(&t, &m, 3, None) {
            prop_assert!(false, "{}", e);
        }
    }
}

/// The properties can fail: a table whose rows are not all written, or hold a
/// non-finite number, is caught by the independent reader.
#[test]
fn csv_properties_catch_a_wrong_table() {
    let out = b"speed_m_s,angle_deg,a,b,c,d,e,f\n5,45,1,1,1,1,1,inf\n";
    let recs = csv_props::records(out).unwrap();
    assert_eq!(recs.len(), 2);
    assert_eq!(recs[1][7], b"inf");
    assert!(csv_props::records(b"a,\"b\n").is_err());
    // an insane flight is caught: landing faster than the launch
    let l = Launch::from_degrees(5.0, 45.0).unwrap();
    let mut f = Ideal::new(9.8).unwrap().flight(&l).unwrap();
    assert!(flight_props::check_flight(true, 9.8, &l, &f).is_ok());
    f.landing_speed_m_s = 5.0 * (1.0 + 1e-12);
    assert!(flight_props::check_flight(false, 9.8, &l, &f).is_err());
}
