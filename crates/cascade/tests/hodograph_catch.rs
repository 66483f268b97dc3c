//! The hodograph quadrature to a catch height, at any elevation: against the 40-digit
//! reference flights of `tests/data/flights-3d.csv` (quadratic drag without wind, their
//! planar parts) and against `tests/data/hodograph-grid.csv` (mpmath, made by
//! `make_reference_hodograph.py`: the precision grid over the hodograph's domain, low
//! angles, downward launches, catch heights above and below, strong drag); the batch
//! against single flights; the errors.

use cascade::flight::{FlightError, Hodograph, Launch, PlanarFlight};
use cascade::param::Param;

mod common;
use common::{data_rows as rows, num, opt, Row};

/// The planar quantities of a flight, in the order of the grid's columns.
const NAMES: [&str; 6] = [
    "flight time",
    "apex time",
    "apex height",
    "distance",
    "landing vx",
    "landing vy",
];

fn quantities(f: &PlanarFlight) -> [Option<f64>; 6] {
    [
        Some(f.flight_time_s),
        f.apex_time_s,
        f.apex_height_m,
        Some(f.distance_m),
        Some(f.landing_vx_m_s),
        Some(f.landing_vy_m_s),
    ]
}

/// The largest relative error of `f` against `expected` (each quantity against its own
/// magnitude; an apex present on one side only is an infinite error), and its index.
fn worst_error(f: &PlanarFlight, expected: [Option<f64>; 6]) -> (f64, usize) {
    let mut worst = (0.0f64, 0);
    for (i, (a, e)) in quantities(f).into_iter().zip(expected).enumerate() {
        let err = match (a, e) {
            (Some(a), Some(0.0)) => a.abs(),
            (Some(a), Some(e)) => ((a - e) / e).abs(),
            (None, None) => 0.0,
            _ => f64::INFINITY,
        };
        if err > worst.0 || err.is_nan() {
            worst = (err, i);
        }
    }
    worst
}

/// One row of the grid: the inputs (exact doubles) and the reference quantities.
struct GridRow {
    g: f64,
    b: f64,
    vx: f64,
    vy: f64,
    h: f64,
    label: String,
    expected: [Option<f64>; 6],
}

fn grid_rows(rs: &[Row]) -> Vec<GridRow> {
    rs.iter()
        .map(|r| GridRow {
            g: num(r, "g_m_per_s2"),
            b: num(r, "b_per_m"),
            vx: num(r, "vx_m_per_s"),
            vy: num(r, "vy_m_per_s"),
            h: num(r, "catch_height_m"),
            label: format!(
                "b={} u0={} el={} h={}",
                r["b_per_m"], r["u0_m_per_s"], r["elevation_deg"], r["catch_height_m"]
            ),
            expected: [
                Some(num(r, "t_flight_s")),
                opt(r, "t_apex_s"),
                opt(r, "h_apex_m"),
                Some(num(r, "distance_m")),
                Some(num(r, "v_land_x_m_per_s")),
                Some(num(r, "v_land_y_m_per_s")),
            ],
        })
        .collect()
}

/// The worst error of the hodograph over the rows that `keep` selects among those where
/// [`Hodograph::applies`]: (error, quantity, row label), and how many rows were measured.
fn measure(rows: &[GridRow], keep: impl Fn(&GridRow) -> bool) -> ((f64, usize, String), usize) {
    let hodo = Hodograph::default();
    let mut worst = (0.0f64, 0, String::new());
    let mut n = 0;
    for r in rows
        .iter()
        .filter(|r| Hodograph::applies(r.g, r.b, r.vx, r.vy) && keep(r))
    {
        n += 1;
        let f = hodo
            .flight_to(r.g, r.b, r.vx, r.vy, r.h)
            .unwrap_or_else(|e| panic!("{}: {e}", r.label));
        let (err, i) = worst_error(&f, r.expected);
        if err > worst.0 || err.is_nan() {
            worst = (err, i, r.label.clone());
        }
    }
    (worst, n)
}

/// The grid's rows whose catch height is inside [`Param::CatchHeight`]'s range (the
/// others, -5H of the fastest launches, are refused: `catch_heights_beyond_the_range`).
fn grid() -> Vec<GridRow> {
    grid_rows(&rows("hodograph-grid.csv"))
        .into_iter()
        .filter(|r| Param::CatchHeight.check(r.h).is_ok())
        .collect()
}

/// The grid's catch heights beyond ±1e6 m are refused with the parameter and the value.
#[test]
fn catch_heights_beyond_the_range() {
    let hodo = Hodograph::default();
    let far: Vec<_> = grid_rows(&rows("hodograph-grid.csv"))
        .into_iter()
        .filter(|r| Param::CatchHeight.check(r.h).is_err())
        .collect();
    assert!(!far.is_empty());
    for r in far {
        match hodo.flight_to(r.g, r.b, r.vx, r.vy, r.h) {
            Err(FlightError::Param(p)) => {
                assert_eq!(
                    (p.parameter, p.value),
                    (Param::CatchHeight, r.h),
                    "{}",
                    r.label
                )
            }
            other => panic!("{}: {other:?}", r.label),
        }
    }
}

/// q² = b u0²/g: the drag's strength at the launch speed.
fn q2(r: &GridRow) -> f64 {
    r.b * (r.vx * r.vx + r.vy * r.vy) / r.g
}

/// The worst error over the rows `keep` selects, asserted below `bound`; prints it.
fn assert_grid(what: &str, bound: f64, keep: impl Fn(&GridRow) -> bool) {
    let rows = grid();
    let ((err, i, label), n) = measure(&rows, keep);
    eprintln!(
        "{what}: {n} rows, worst relative error {err:.2e} ({} at {label})",
        NAMES[i]
    );
    assert!(n > 0, "{what}: no rows");
    assert!(
        err <= bound,
        "{what}: {} off by {err:e} at {label}",
        NAMES[i]
    );
}

/// The 40-digit reference flights of the 3D set, quadratic drag without wind: their
/// planar parts (flight time, apex, horizontal distance, horizontal and vertical landing
/// velocity) within 1e-12 relative (the acceptance bound of the issue; the flights agree
/// to a few ulps, the rest is the rounding of the 20-digit positions).
#[test]
fn reference_3d_flights_without_wind() {
    let hodo = Hodograph::default();
    let mut n = 0;
    let mut worst = 0.0f64;
    for r in rows("flights-3d.csv") {
        let windless = ["wind_x_m_per_s", "wind_y_m_per_s", "wind_z_m_per_s"]
            .iter()
            .all(|k| opt(&r, k).unwrap_or(0.0) == 0.0);
        if r["model"] != "quadratic" || !windless {
            continue;
        }
        n += 1;
        let launch =
            Launch::elevated_degrees(num(&r, "u0_m_per_s"), num(&r, "elevation_deg")).unwrap();
        let f = hodo
            .flight_to(
                num(&r, "g_m_per_s2"),
                num(&r, "b_per_m"),
                launch.vx_m_s(),
                launch.vy_m_s(),
                num(&r, "catch_height_m"),
            )
            .unwrap();
        let distance =
            (num(&r, "land_x_m") - num(&r, "x0_m")).hypot(num(&r, "land_z_m") - num(&r, "z0_m"));
        let expected = [
            Some(num(&r, "t_flight_s")),
            opt(&r, "t_apex_s"),
            opt(&r, "h_apex_m"),
            Some(distance),
            Some(num(&r, "v_land_x_m_per_s").hypot(num(&r, "v_land_z_m_per_s"))),
            Some(num(&r, "v_land_y_m_per_s")),
        ];
        let (err, i) = worst_error(&f, expected);
        assert!(
            err < 1e-12,
            "case {}: {} off by {err:e}",
            r["case_id"],
            NAMES[i]
        );
        worst = worst.max(err);
    }
    eprintln!("flights-3d.csv, quadratic without wind: {n} rows, worst {worst:.2e}");
    assert!(n >= 4, "only {n} rows");
}

/// The whole precision grid (b 1e-6..50 1/m, a few launches at 1e3 and 1e4, u0 0.1..1e4 m/s, elevations -89.999°..
/// 89.999° with ±1e-6° and 0, catch heights 0, ±H/2, -5H or -l, -10l) wherever
/// `Hodograph::applies`, every quantity relative to itself: within 5e-14 (measured
/// 3.0e-14, the apex of a 0.1 m/s throw at 89.9° under b = 5; 2.5e-14 at 89.999°: the
/// integrands grow like e^{2s} up to s_θ = 11.6 there).
#[test]
fn precision_grid_within_its_documented_bound() {
    assert_grid("whole grid", 5e-14, |_| true);
}

/// The quadratic-drag model (hodograph where it applies, else the vertical closed forms
/// or the integrator at its default tolerance) over every row of the grid, the landing
/// velocity's components relative to the landing speed (a steep catch's horizontal part
/// has decayed to e^{s_L} of it). Up to q² = b u0²/g = 1e6 within 1e-9, the integrator's
/// bound (issue 12). Beyond (drag beyond 1e6 g at launch), a near-vertical throw's
/// millimetre distance is held only to the integrator's absolute floor in the horizontal
/// scale vx·V/g, which its distance undershoots by the launch's deceleration: within 1e-7
/// (measured 4.1e-8, b = 50 at 1e4 m/s and 89.999°).
#[test]
fn the_model_over_the_whole_grid() {
    use cascade::flight::{Catch, FlightModel, QuadraticDrag};
    let mut worst = [(0.0f64, String::new()), (0.0f64, String::new())];
    let mut integrated = 0;
    for r in &grid() {
        let m = QuadraticDrag::new(r.g, r.b).unwrap();
        let l = Launch::from_velocity(r.vx, r.vy).unwrap();
        let catch = Catch {
            height_m: r.h,
            updraft_m_s: 0.0,
        };
        let f = m
            .flight_to(&l, catch)
            .unwrap_or_else(|e| panic!("{}: {e}", r.label));
        integrated += usize::from(!Hodograph::applies(r.g, r.b, r.vx, r.vy));
        let (ex, ey) = (r.expected[4].unwrap(), r.expected[5].unwrap());
        let speed = ex.hypot(ey);
        let w = &mut worst[usize::from(q2(r) > 1e6)];
        for (i, (a, e)) in quantities(&f).into_iter().zip(r.expected).enumerate() {
            let err = match (a, e) {
                (Some(a), Some(e)) if i >= 4 => (a - e).abs() / speed,
                (Some(a), Some(e)) => ((a - e) / e).abs(),
                (None, None) => 0.0,
                _ => f64::INFINITY,
            };
            if err > w.0 || err.is_nan() {
                *w = (err, format!("{} at {}", NAMES[i], r.label));
            }
        }
    }
    eprintln!(
        "the model over the grid ({integrated} rows integrated): worst {:.2e} up to q² = 1e6 \
         ({}), {:.2e} beyond ({})",
        worst[0].0, worst[0].1, worst[1].0, worst[1].1
    );
    assert!(integrated > 0);
    assert!(worst[0].0 <= 1e-9, "{}: {:e}", worst[0].1, worst[0].0);
    assert!(worst[1].0 <= 1e-7, "{}: {:e}", worst[1].1, worst[1].0);
}

/// Low launch angles (0.01° to 0.1°, up and down; below 0.01° the model integrates, see
/// `the_model_over_the_whole_grid`): the relative error no longer grows like 1e-16/θ
/// (s_θ = ln(tan θ + sec θ) lost ε/θ, 7.9e-9 at 1e-6°); within 2e-14 (measured 1.1e-14,
/// at b = 50 and 300 m/s; 3.4e-15 for b ≤ 1).
#[test]
fn low_angles_keep_full_precision() {
    assert_grid("low angles", 2e-14, |r| {
        let t = (r.vy / r.vx).abs();
        t > 0.0 && t < 2e-3
    });
}

/// Strong drag (q² = b u0²/g from 1e3 to the hodograph's limit 1e6): the near-launch
/// cancellation of F(s_θ) - F(s) and the placement of the nodes by their distance from
/// the launch keep it at the precision of weak drag (it was 3e-12 to 6e-10).
#[test]
fn strong_drag_keeps_full_precision() {
    assert_grid("strong drag", 5e-14, |r| q2(r) >= 1e3);
}

/// Level and downward launches (no apex: both apex fields None, checked as part of the
/// error), caught below the release.
#[test]
fn level_and_downward_launches() {
    assert_grid("level and downward", 5e-14, |r| r.vy <= 0.0);
}

/// Upward launches caught above the release (half way up to the apex) and below it.
#[test]
fn catches_above_and_below_the_release() {
    assert_grid("caught above", 5e-14, |r| r.vy > 0.0 && r.h > 0.0);
    assert_grid("caught below", 5e-14, |r| r.vy > 0.0 && r.h < 0.0);
}

/// Without drag the hodograph is the ideal flight: closed forms at a catch height,
/// t = (vy + √(vy² - 2gh))/g, x = vx t, landing (vx, -√(vy² - 2gh)), apex vy/g and
/// vy²/2g, within 4e-16 relative (a few roundings of either side).
#[test]
fn without_drag_it_is_the_ideal_flight() {
    let hodo = Hodograph::default();
    let g = 9.80665;
    let mut worst = 0.0f64;
    for &(u0, el, h) in &[
        (6.0, 60.0, -0.3),
        (6.0, 60.0, 1.0),
        (3.0, 10.0, -1.0),
        (2.5, -10.0, -0.4),
        (3.0, 0.0, -0.6),
        (8.0, -75.0, -2.0),
        (4.0, 1e-4, -1e-3),
        (4.0, 89.0, 0.5),
    ] {
        let l = Launch::elevated_degrees(u0, el).unwrap();
        let (vx, vy) = (l.vx_m_s(), l.vy_m_s());
        let f = hodo.flight_to(g, 0.0, vx, vy, h).unwrap();
        let root = (vy * vy - 2.0 * g * h).sqrt();
        let t = (vy + root) / g;
        let up = vy > 0.0;
        let expected = [
            Some(t),
            up.then_some(vy / g),
            up.then_some(vy * vy / (2.0 * g)),
            Some(vx * t),
            Some(vx),
            Some(-root),
        ];
        let (err, i) = worst_error(&f, expected);
        assert!(
            err < 4e-16,
            "u0={u0} el={el} h={h}: {} off by {err:e}",
            NAMES[i]
        );
        worst = worst.max(err);
    }
    eprintln!("no drag against the closed forms: worst {worst:.2e}");
}

/// A catch at release height of an upward launch is `Hodograph::flight`: the same flight
/// time, apex and distance bit for bit, the landing velocity (u, u tan φ_L) against
/// (speed cos φ, -speed sin φ) of the old summary within 4e-16 (two roundings apart).
#[test]
fn release_height_is_the_planar_flight() {
    let hodo = Hodograph::default();
    for &(u0, el, b) in &[
        (3.5, 80.0, 0.0078),
        (6.0, 45.0, 0.1),
        (6.0, 1e-6, 0.1),
        (300.0, 45.0, 5.0),
        (12.0, 89.99, 0.3),
    ] {
        let l = Launch::elevated_degrees(u0, el).unwrap();
        let (vx, vy) = (l.vx_m_s(), l.vy_m_s());
        let f = hodo.flight_to(9.80665, b, vx, vy, 0.0).unwrap();
        let old = hodo.flight(9.80665, b, vx, vy);
        assert_eq!(f.flight_time_s.to_bits(), old.flight_time_s.to_bits());
        assert_eq!(
            f.apex_time_s.map(f64::to_bits),
            Some(old.apex_time_s.to_bits())
        );
        assert_eq!(
            f.apex_height_m.map(f64::to_bits),
            Some(old.apex_height_m.to_bits())
        );
        assert_eq!(f.distance_m.to_bits(), old.range_m.to_bits());
        let (s, c) = old.landing_angle_rad.sin_cos();
        let (ex, ey) = (old.landing_speed_m_s * c, -old.landing_speed_m_s * s);
        let speed = old.landing_speed_m_s;
        assert!(
            (f.landing_vx_m_s - ex).abs() <= 4e-16 * speed,
            "{u0} {el} {b}"
        );
        assert!(
            (f.landing_vy_m_s - ey).abs() <= 4e-16 * speed,
            "{u0} {el} {b}"
        );
    }
}

/// Launches that mix everything (weak and strong drag lanes side by side, negative
/// elevations, catch heights above and below, unreachable catches and bad input), flown
/// in batches of every length 1-19: each result is exactly (bit for bit, errors equal)
/// what the single flight gives.
#[test]
fn batch_is_bit_identical_to_single_flights() {
    let hodo = Hodograph::default();
    let g = 9.80665;
    let mut v: Vec<(f64, f64, f64)> = Vec::new();
    for i in 0..23usize {
        let el = -80.0 + 170.0 * ((i * 7) % 23) as f64 / 22.0;
        let u0 = 0.5 + 1.7 * i as f64;
        let l = Launch::elevated_degrees(u0, el).unwrap();
        let h = match i % 5 {
            0 => 0.0,
            1 => -0.3,
            2 => 0.2,
            3 => -3.0,
            _ => 50.0, // above every apex here: an error
        };
        v.push((l.vx_m_s(), l.vy_m_s(), h));
    }
    v.extend([
        (0.0, 1.0, -0.1),      // vertical: the model's
        (f64::NAN, 1.0, -0.1), // bad input
        (1.0, f64::INFINITY, 0.0),
        (1.0, 1.0, f64::NAN),
        (1.0, -1.0, 0.0),       // downward caught at the release: unreachable
        (3.0, 0.0, -0.5),       // level
        (212.13, 212.13, -0.3), // strong drag with b = 5 below
        (1e-3, 2.0, -1e-3),     // near vertical
    ]);
    for b in [0.0, 0.0078, 5.0] {
        let single: Vec<_> = v
            .iter()
            .map(|&(vx, vy, h)| hodo.flight_to(g, b, vx, vy, h))
            .collect();
        for len in 1..20 {
            for start in [0, 5, 11] {
                let part = &v[start..(start + len).min(v.len())];
                let mut out = vec![Ok(PlanarFlight::default()); part.len()];
                hodo.flights_to(g, b, part, &mut out);
                for (k, (o, s)) in out.iter().zip(&single[start..]).enumerate() {
                    match (o, s) {
                        (Ok(a), Ok(e)) => {
                            let bits =
                                |f: &PlanarFlight| quantities(f).map(|q| q.map(f64::to_bits));
                            assert_eq!(bits(a), bits(e), "b={b} launch {}", start + k);
                        }
                        // errors compared by their Debug text: a NaN they carry is not == itself
                        _ => assert_eq!(
                            format!("{o:?}"),
                            format!("{s:?}"),
                            "b={b} launch {}",
                            start + k
                        ),
                    }
                }
            }
        }
    }
}

/// A catch at or above the apex is an error naming the catch height, the apex (the one
/// the flight to the release reports) and the elevation; a level or downward launch
/// caught at or above the release has no apex to name.
#[test]
fn unreachable_catches_say_why() {
    let hodo = Hodograph::default();
    let (g, b) = (9.80665, 0.0078);
    let l = Launch::elevated_degrees(6.0, 60.0).unwrap();
    let (vx, vy) = (l.vx_m_s(), l.vy_m_s());
    let apex = hodo
        .flight_to(g, b, vx, vy, 0.0)
        .unwrap()
        .apex_height_m
        .unwrap();
    for h in [apex, 1.01 * apex, 1e3] {
        let e = hodo.flight_to(g, b, vx, vy, h).unwrap_err();
        let FlightError::CatchUnreachable {
            catch_height_m,
            apex_height_m,
            elevation_deg,
        } = e
        else {
            panic!("{e:?}")
        };
        assert_eq!(catch_height_m, h);
        assert_eq!(apex_height_m, Some(apex));
        // the launch's own elevation, atan2(vy, vx) in degrees
        assert!((elevation_deg - 60.0).abs() < 1e-12, "{elevation_deg}");
        assert!(e.to_string().contains("not below the apex"), "{e}");
    }
    // just below the apex: caught
    assert!(hodo.flight_to(g, b, vx, vy, apex * (1.0 - 1e-9)).is_ok());
    for (el, h) in [(0.0, 0.0), (-10.0, 0.0), (-10.0, 0.5), (-89.0, 1e-9)] {
        let l = Launch::elevated_degrees(2.5, el).unwrap();
        let e = hodo.flight_to(g, b, l.vx_m_s(), l.vy_m_s(), h).unwrap_err();
        assert!(
            matches!(e, FlightError::CatchUnreachable { apex_height_m: None, catch_height_m, .. } if catch_height_m == h),
            "{el} {h}: {e:?}"
        );
        assert!(e.to_string().contains("never rises"), "{e}");
    }
}

/// Bad input never panics: a non-finite component or catch height is a parameter error
/// naming the parameter and the value, a catch height beyond ±1e6 m names its range, a
/// vertical launch (vx = 0) is left to the model's closed form.
#[test]
fn bad_input_is_a_typed_error() {
    let hodo = Hodograph::default();
    let param = |vx: f64, vy: f64, h: f64| match hodo.flight_to(9.81, 0.01, vx, vy, h) {
        Err(FlightError::Param(p)) => (p.parameter, p.value),
        other => panic!("{vx} {vy} {h}: {other:?}"),
    };
    assert_eq!(param(f64::NAN, 1.0, 0.0).0, Param::HorizontalVelocity);
    assert_eq!(param(-1.0, 1.0, 0.0), (Param::HorizontalVelocity, -1.0));
    assert_eq!(param(f64::INFINITY, 1.0, 0.0).0, Param::HorizontalVelocity);
    assert_eq!(param(1.0, f64::NAN, 0.0).0, Param::Elevation);
    assert_eq!(param(1.0, f64::NEG_INFINITY, -1.0).0, Param::Elevation);
    assert_eq!(param(1.0, 1.0, f64::NAN).0, Param::CatchHeight);
    assert_eq!(param(1.0, 1.0, -2e6), (Param::CatchHeight, -2e6));
    let e = hodo.flight_to(9.81, 0.01, 1.0, 1.0, -2e6).unwrap_err();
    assert!(e.to_string().contains("catch height"), "{e}");
    assert!(matches!(
        hodo.flight_to(9.81, 0.01, 0.0, 3.0, -0.1),
        Err(FlightError::Unsupported { .. })
    ));
}
