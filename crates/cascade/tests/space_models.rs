//! Every model's planar flight to a catch height with an updraft
//! ([`FlightModel::flight_to`]) against independent 40-digit values: weak drag, downward
//! and vertical throws, updrafts and downdrafts, catches far below the release (which drag
//! lengthens), the errors for unreachable catches, and the old planar results.
//!
//! The values come from `tests/data/make_space_models.py` (mpmath: closed forms at 100
//! digits, mp.odefun for the vertical quadratic flights, the AD Taylor integrator of
//! `make_reference_3d.py` with an updraft), printed there to 20 digits and pasted here.
//! Tolerances: closed forms a few ulps (2e-15 relative: a root and a dozen roundings);
//! the integrator 1e-9 at its default tolerance, as in `space_reference.rs`.
#![allow(clippy::excessive_precision)] // the 20 digits mpmath printed, kept verbatim

use cascade::flight::{
    Air, Ball, BallDrag, Catch, DragCoefficient, FlightError, FlightModel, Ideal, Launch, Launch3,
    LinearDrag, PlanarFlight, QuadraticDrag, QuadraticMethod, Space,
};
use cascade::integrate::Settings;

const G: f64 = 9.81;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn close(what: &str, got: f64, want: f64, tol: f64) {
    let e = rel(got, want);
    assert!(
        e <= tol,
        "{what}: {got} vs {want} (relative {e:e} > {tol:e})"
    );
}

fn integrator() -> QuadraticMethod {
    QuadraticMethod::Integrator(Settings::default())
}

fn updraft(height_m: f64, updraft_m_s: f64) -> Catch {
    Catch {
        height_m,
        updraft_m_s,
    }
}

/// Issue 12's weak-drag case (reference case 3, linear, λ = 1e-6, caught 0.3 m below):
/// full precision, in the launch plane, against the closed form at 100 digits.
#[test]
fn weak_linear_drag_keeps_full_precision() {
    let m = LinearDrag::new(9.80665, 1e-6).unwrap();
    let f = m
        .flight_to(&Launch::from_degrees(4.0, 60.0).unwrap(), Catch::at(-0.3))
        .unwrap();
    // 2e-15: a Newton root of the closed-form height, from the ideal one
    close("T", f.flight_time_s, 0.78447254164271475351, 2e-15);
    close(
        "t_apex",
        f.apex_time_s.unwrap(),
        0.35323999564664496868,
        2e-15,
    );
    close("H", f.apex_height_m.unwrap(), 0.61182958370494941615, 2e-15);
    close("distance", f.distance_m, 1.5689444678884218363, 2e-15);
    close("vx", f.landing_vx_m_s, 1.9999984310555321116, 2e-15);
    close("vy", f.landing_vy_m_s, -4.2289457353627740505, 2e-15);
}

/// Linear drag with an updraft and with a downdraft (the ground height obeys the same
/// law with g' = g - λw), through [`Space`] (the air-relative launch is the ground one
/// less the wind), against the 3D closed form at 100 digits.
#[test]
fn linear_drag_with_an_updraft_or_a_downdraft() {
    let l = Launch3::from_degrees(4.0, 50.0, 0.0).unwrap();
    for (w, h, t, ta, ha, d, vy) in [
        (
            2.0,
            -0.4,
            0.78441357756600654221,
            0.32066885734911460094,
            0.47817027846042501309,
            1.6683454686396917741,
            -5.6465058458806054961,
        ),
        (
            -3.0,
            0.3,
            0.37499475912376308592,
            0.25408136149191349873,
            0.38103514800474094034,
            0.87917254435721090377,
            1.6729870467861516391,
        ),
    ] {
        let s = Space::new(LinearDrag::new(G, 0.5).unwrap())
            .with_wind([0.0, w, 0.0])
            .unwrap();
        let f = s.flight(&l, h).unwrap();
        // 4e-15: as above, plus the updraft's roundings in V0 and g'
        close("T", f.flight_time_s, t, 4e-15);
        close("t_apex", f.apex_time_s.unwrap(), ta, 4e-15);
        close("H", f.apex_height_m.unwrap(), ha, 4e-15);
        close("distance", f.landing_position_m[0], d, 4e-15);
        close("vy (air)", f.landing_velocity_m_s[1] - w, vy, 4e-15);
    }
}

/// An updraft faster than the terminal speed g/λ: a ball thrown down fast still reaches
/// a catch above its lowest point (-9.6 m), not one below it; a ball thrown up never
/// comes down. The message says so.
#[test]
fn linear_drag_under_an_updraft_beyond_the_terminal_speed() {
    // the launch is air-relative here (30 m/s at -60° through the air)
    let m = LinearDrag::new(G, 1.0).unwrap();
    let down = Launch::elevated_degrees(30.0, -60.0).unwrap();
    let f = m.flight_to(&down, updraft(-0.5, 12.0)).unwrap();
    // 4e-15: the Newton root inside the bracket up to the lowest point
    close("T", f.flight_time_s, 0.036525674460535749645, 4e-15);
    close("distance", f.distance_m, 0.53799990037252239122, 4e-15);
    assert_eq!(f.apex_time_s, None);
    let e = m.flight_to(&down, updraft(-9.7, 12.0)).unwrap_err();
    assert!(matches!(e, FlightError::NoCatch { catch_height_m, .. } if catch_height_m == -9.7));
    let s = Space::new(m).with_wind([0.0, 12.0, 0.0]).unwrap();
    let up = Launch3::from_degrees(5.0, 45.0, 0.0).unwrap();
    let e = s.flight(&up, -0.5).unwrap_err();
    assert_eq!(
        e.to_string(),
        "the ball never comes down to the catch height -0.5 m: the updraft is at least its \
         terminal speed and holds it up"
    );
}

/// Issue 12: cos θ from the degrees keeps the range's relative precision next to 90°
/// (it was 1e-3 off at 90° - 1e-12° for linear drag, 3.9e-12 at 89.999° ideal).
#[test]
fn near_vertical_ranges_keep_their_relative_precision() {
    let l = Launch::from_degrees(5.0, 90.0 - 1e-12).unwrap();
    let m = LinearDrag::new(G, 0.3).unwrap();
    let f = m.flight(&l).unwrap();
    // 2e-15: the closed form at the exact binary angle, a few roundings
    close("linear T", f.flight_time_s, 0.9721783177716536739, 2e-15);
    close("linear range", f.range_m, 7.3201156878631107452e-14, 2e-15);
    // with an updraft, through Space: the air-relative launch keeps vx exactly
    let s = Space::new(m).with_wind([0.0, 0.5, 0.0]).unwrap();
    let f = s
        .flight(
            &Launch3::from_degrees(5.0, 90.0 - 1e-12, 0.0).unwrap(),
            -0.2,
        )
        .unwrap();
    close(
        "linear T to -0.2",
        f.flight_time_s,
        1.0290960717567112684,
        2e-15,
    );
    close(
        "linear distance",
        f.landing_position_m[0],
        7.6860871979391076455e-14,
        2e-15,
    );
    close(
        "linear vx",
        f.landing_velocity_m_s[0],
        6.3750909912175293228e-14,
        2e-15,
    );

    let l = Launch::from_degrees(6.0, 89.999).unwrap();
    let m = Ideal::new(G).unwrap();
    close(
        "ideal range",
        m.flight(&l).unwrap().range_m,
        1.280975597539981501e-4,
        2e-15,
    );
    let f = m.flight_to(&l, Catch::at(-0.4)).unwrap();
    close(
        "ideal distance",
        f.distance_m,
        1.3473495869873434123e-4,
        2e-15,
    );
}

/// Straight up and straight down under quadratic drag, in closed form, against
/// mp.odefun: a catch 100 m below a 10 m/s throw (the fall at the terminal speed makes it
/// 2.3 times the flight back to the release), one 1.2 m above the release, throws down
/// below and above the terminal speed, and nearly without drag.
#[test]
fn vertical_quadratic_flights_in_closed_form() {
    let q = QuadraticDrag::new(G, 0.05).unwrap();
    let up = Launch::from_degrees(10.0, 90.0).unwrap();
    for (h, t, v) in [
        (-100.0, 9.308249469642627263, 14.006930419652443938),
        (1.2, 1.6756017471925465797, 7.0476530054701580953),
    ] {
        let f = q.flight_to(&up, Catch::at(h)).unwrap();
        // 4e-15: two closed forms in sequence (apex, then the fall from it)
        close("T", f.flight_time_s, t, 4e-15);
        close("v", -f.landing_vy_m_s, v, 4e-15);
        close(
            "t_apex",
            f.apex_time_s.unwrap(),
            0.88527461048611548873,
            4e-15,
        );
        close("H", f.apex_height_m.unwrap(), 4.1190035470243569933, 4e-15);
        assert_eq!((f.distance_m, f.landing_vx_m_s), (0.0, 0.0));
    }
    for (v0, b, drop, t, v) in [
        (
            3.0,
            0.02,
            1.5,
            0.32905854670054301662,
            6.0860806007794742611,
        ),
        (
            40.0,
            0.02,
            2.0,
            0.050694061795396774797,
            38.919115949825638365,
        ),
        (
            40.0,
            0.02,
            200.0,
            8.2663664670338047866,
            22.155635756747262361,
        ),
        (
            0.5,
            1e-6,
            0.8,
            0.35609019695421182089,
            3.9932426727168757127,
        ),
    ] {
        let q = QuadraticDrag::new(G, b).unwrap();
        let down = Launch::from_velocity(0.0, -v0).unwrap();
        let f = q.flight_to(&down, Catch::at(-drop)).unwrap();
        // 1e-14: above the terminal speed the long fall's two terms cancel by up to a
        // factor ln(v0/(2 vt))/(g t/vt), a few ulps more
        close("T down", f.flight_time_s, t, 1e-14);
        close("v down", -f.landing_vy_m_s, v, 1e-14);
        assert_eq!(f.apex_time_s, None);
    }
}

/// The vertical closed forms against the integrator 1e-7° off vertical (the horizontal
/// motion changes the flight at O(cos²θ) = 3e-18): catches below and above the release.
#[test]
fn vertical_closed_forms_match_the_integrator() {
    let closed = QuadraticDrag::new(G, 0.05).unwrap();
    let rk = closed.with_method(integrator());
    for (u0, h) in [(10.0, -100.0), (10.0, 1.2), (10.0, 0.0), (3.0, -0.5)] {
        let a = closed
            .flight_to(&Launch::from_degrees(u0, 90.0).unwrap(), Catch::at(h))
            .unwrap();
        let b = rk
            .flight_to(
                &Launch::from_degrees(u0, 90.0 - 1e-7).unwrap(),
                Catch::at(h),
            )
            .unwrap();
        // 1e-9: the integrator at its default tolerance
        close("T", b.flight_time_s, a.flight_time_s, 1e-9);
        close("vy", b.landing_vy_m_s, a.landing_vy_m_s, 1e-9);
        close(
            "H",
            b.apex_height_m.unwrap(),
            a.apex_height_m.unwrap(),
            1e-9,
        );
    }
}

/// Quadratic drag with a vertical wind, by the integrator through [`Space`], against the
/// 45-digit Taylor integrator: an updraft of 12 m/s against a terminal speed of 14 m/s
/// (the catch 0.5 m below takes 2.5 s), a downdraft on a downward throw, and a catch
/// 100 m below under an updraft (10.6 s, five times the ideal flight time).
#[test]
fn quadratic_drag_with_an_updraft_by_the_integrator() {
    type Row = (f64, f64, f64, f64, f64, [f64; 6]);
    let rows: [Row; 3] = [
        (
            5.0,
            45.0,
            0.05,
            12.0,
            -0.5,
            [
                2.4571519992569161804,
                0.87059403666811054934,
                1.320346631721267761,
                4.6635172276906916852,
                0.77092974935499861032,
                -1.7512382269676771144,
            ],
        ),
        (
            6.0,
            -20.0,
            0.02,
            -2.0,
            -1.5,
            [
                0.38398873132505162776,
                f64::NAN,
                f64::NAN,
                2.1177389029854557435,
                5.3873567803415897149,
                -5.7301038121150923938,
            ],
        ),
        (
            5.0,
            70.0,
            0.05,
            3.0,
            -100.0,
            [
                10.583982585963258359,
                0.48378568185829752973,
                1.1242480250676390049,
                3.9956924031490371564,
                0.0022462253870400782926,
                -11.007126754029282473,
            ],
        ),
    ];
    for (u0, el, b, w, h, want) in rows {
        let s = Space::new(QuadraticDrag::new(G, b).unwrap())
            .with_wind([0.0, w, 0.0])
            .unwrap();
        let f = s
            .flight(&Launch3::from_degrees(u0, el, 0.0).unwrap(), h)
            .unwrap();
        // 1e-9: the integrator's default tolerance (space_reference.rs)
        close("T", f.flight_time_s, want[0], 1e-9);
        match f.apex_time_s {
            Some(t) => {
                close("t_apex", t, want[1], 1e-9);
                close("H", f.apex_height_m.unwrap(), want[2], 1e-9);
            }
            None => assert!(want[1].is_nan() && f.apex_height_m.is_none()),
        }
        close("x", f.landing_position_m[0], want[3], 1e-9);
        close("vx", f.landing_velocity_m_s[0], want[4], 1e-9);
        close("vy", f.landing_velocity_m_s[1], want[5], 1e-9);
        assert_eq!(f.landing_position_m[1], h);
    }
}

/// An updraft beyond the terminal speed sqrt(g/b) = 14.0 m/s holds a quadratic-drag ball
/// up: no catch, found without integrating (the bound of the search proves it), and a
/// ball thrown down faster than the updraft under an updraft beyond its terminal speed
/// slows to it within a proven time, after which there is no catch either.
#[test]
fn quadratic_drag_under_an_updraft_beyond_the_terminal_speed() {
    let s = Space::new(QuadraticDrag::new(G, 0.05).unwrap())
        .with_wind([0.0, 15.0, 0.0])
        .unwrap();
    let e = s
        .flight(&Launch3::from_degrees(5.0, 45.0, 0.0).unwrap(), -0.5)
        .unwrap_err();
    assert!(
        matches!(e, FlightError::NoCatch { searched_s, .. } if searched_s.is_infinite()),
        "{e}"
    );
    // thrown down at 40 m/s: the air-relative descent slows from 40 toward 14.007 m/s
    // and stops descending (ground frame) at 15 m/s, at t = 1.885 s after falling
    // (1/2b) ln((b 40² - g)/(b 15² - g)) - 15 t = 10.6 m (1D closed forms); 5 m below
    // is reached, 20 m is not
    let q = QuadraticDrag::new(G, 0.05).unwrap();
    let down = Launch::from_velocity(0.0, -40.0).unwrap();
    let f = q.flight_to(&down, updraft(-5.0, 15.0)).unwrap();
    assert!(
        f.flight_time_s > 5.0 / 40.0 && f.flight_time_s < 1.885,
        "{f:?}"
    );
    let e = q.flight_to(&down, updraft(-20.0, 15.0)).unwrap_err();
    assert!(
        matches!(e, FlightError::NoCatch { searched_s, .. } if searched_s.is_finite()),
        "{e}"
    );
}

/// A catch at or above the apex, and a level or downward throw caught at or above the
/// release, are errors that name the catch height, the apex (or the elevation) and why;
/// every model and method agrees on the apex it names.
#[test]
fn unreachable_catches_say_why() {
    // linear, with an updraft: the apex 0.47817 m (closed form at 100 digits)
    let lin = LinearDrag::new(G, 0.5).unwrap();
    let windy = Space::new(lin).with_wind([0.0, 2.0, 0.0]).unwrap();
    let l = Launch3::from_degrees(4.0, 50.0, 0.0).unwrap();
    match windy.flight(&l, 0.5).unwrap_err() {
        FlightError::CatchUnreachable {
            catch_height_m,
            apex_height_m: Some(apex),
            ..
        } => {
            assert_eq!(catch_height_m, 0.5);
            close("linear apex", apex, 0.47817027846042501309, 4e-15);
        }
        e => panic!("{e}"),
    }
    let msg = windy.flight(&l, 0.5).unwrap_err().to_string();
    assert!(
        msg.starts_with("the catch height 0.5 m is not below the apex, 0.478170278")
            && msg.ends_with("m above the release: the ball never comes down to it"),
        "{msg}"
    );
    // quadratic: vertical closed form (apex 4.1190035 m, mp.odefun) and the integrator
    // with an updraft (apex 1.3203466 m, Taylor integrator)
    let q = QuadraticDrag::new(G, 0.05).unwrap();
    let apex = |e: FlightError| match e {
        FlightError::CatchUnreachable {
            apex_height_m: Some(a),
            ..
        } => a,
        e => panic!("{e}"),
    };
    let e = q
        .flight_to(&Launch::from_degrees(10.0, 90.0).unwrap(), Catch::at(5.0))
        .unwrap_err();
    close("vertical apex", apex(e), 4.1190035470243569933, 4e-15);
    let e = Space::new(q)
        .with_wind([0.0, 12.0, 0.0])
        .unwrap()
        .flight(&Launch3::from_degrees(5.0, 45.0, 0.0).unwrap(), 1.5)
        .unwrap_err();
    close("integrated apex", apex(e), 1.320346631721267761, 1e-9);
    // level and downward throws, every model
    let down = Launch::elevated_degrees(3.0, -10.0).unwrap();
    let want = "a throw at -10° starts level or downward and never rises: the catch height \
                must be below the release (0 m), got 0.1 m";
    let models: [Box<dyn FlightModel>; 5] = [
        Box::new(Ideal::new(G).unwrap()),
        Box::new(lin),
        Box::new(q.with_method(integrator())),
        Box::new(q),
        Box::new(
            BallDrag::new(
                G,
                Ball::BEANBAG.with_drag(DragCoefficient::Morrison2013),
                Air::AT_20C,
            )
            .unwrap(),
        ),
    ];
    for m in &models {
        let e = m.flight_to(&down, Catch::at(0.1)).unwrap_err();
        assert_eq!(e.to_string(), want, "{}", m.name());
        let level = Launch::from_velocity(3.0, 0.0).unwrap();
        assert!(matches!(
            m.flight_to(&level, Catch::at(0.0)),
            Err(FlightError::CatchUnreachable {
                apex_height_m: None,
                ..
            })
        ));
    }
    let straight_down = Launch::from_velocity(0.0, -3.0).unwrap();
    let e = q.flight_to(&straight_down, Catch::at(0.0)).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("a throw at -90° starts level or downward"),
        "{e}"
    );
}

/// The old planar API is unchanged: `flight` and `flight_to` at release height without
/// updraft give the same flight (the same code: times, apex and range to the bit; the
/// landing speed from the components within an ulp or two).
#[test]
fn release_height_flights_are_the_planar_ones() {
    let models: [Box<dyn FlightModel>; 5] = [
        Box::new(Ideal::new(G).unwrap()),
        Box::new(LinearDrag::new(G, 0.2).unwrap()),
        Box::new(QuadraticDrag::new(G, 0.02).unwrap()),
        Box::new(
            QuadraticDrag::new(G, 0.02)
                .unwrap()
                .with_method(integrator()),
        ),
        Box::new(
            BallDrag::new(
                G,
                Ball::BEANBAG.with_drag(DragCoefficient::Morrison2013),
                Air::AT_20C,
            )
            .unwrap(),
        ),
    ];
    for m in &models {
        for (u, th) in [
            (6.0, 50.0),
            (3.0, 80.0),
            (10.0, 10.0),
            (4.0, 89.999),
            (5.0, 90.0),
        ] {
            let l = Launch::from_degrees(u, th).unwrap();
            let f = m.flight(&l).unwrap();
            let p: PlanarFlight = m.flight_to(&l, Catch::at(0.0)).unwrap();
            let what = format!("{} {u} {th}", m.name());
            // 4e-16: the same numbers (a flight summary rebuilt from components, or
            // components from the summary, within two roundings)
            close(&what, p.flight_time_s, f.flight_time_s, 4e-16);
            close(&what, p.apex_time_s.unwrap(), f.apex_time_s, 4e-16);
            close(&what, p.apex_height_m.unwrap(), f.apex_height_m, 4e-16);
            assert!(
                (p.distance_m - f.range_m).abs() <= 4e-16 * f.range_m,
                "{what}: {} vs {}",
                p.distance_m,
                f.range_m
            );
            close(
                &what,
                p.landing_vx_m_s.hypot(p.landing_vy_m_s),
                f.landing_speed_m_s,
                4e-16,
            );
        }
    }
}

/// The physical ball (Morrison's C_d(Re)) to a catch height under an updraft, against a
/// classical fixed-step RK4 written here (independent code: a step of 1e-4 s and of half
/// that agree to 1e-13), with the catch found by bisecting one RK4 step.
#[test]
fn morrison_ball_with_an_updraft_matches_an_independent_rk4() {
    let ball = Ball::BEANBAG.with_drag(DragCoefficient::Morrison2013);
    let air = Air::AT_20C;
    let (w, h) = (1.5, -0.4);
    let v0 = [
        6.0 * 60f64.to_radians().cos(),
        6.0 * 60f64.to_radians().sin(),
    ];
    let accel = |v: [f64; 2]| {
        let u = [v[0], v[1] - w];
        let s = u[0].hypot(u[1]);
        let d = ball.drag_rate_per_m(&air, s) * s;
        [-d * u[0], -G - d * u[1]]
    };
    let rk4 = |y: [f64; 4], dt: f64| {
        let f = |y: [f64; 4]| {
            let a = accel([y[2], y[3]]);
            [y[2], y[3], a[0], a[1]]
        };
        let add = |y: [f64; 4], k: [f64; 4], c: f64| std::array::from_fn(|i| y[i] + c * k[i]);
        let k1 = f(y);
        let k2 = f(add(y, k1, dt / 2.0));
        let k3 = f(add(y, k2, dt / 2.0));
        let k4 = f(add(y, k3, dt));
        std::array::from_fn(|i| y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    };
    let reference = |dt: f64| {
        let (mut k, mut y) = (0u32, [0.0, 0.0, v0[0], v0[1]]);
        loop {
            // the time as k dt, not summed (which drifts by 1e-12 over 2e4 steps)
            let t = k as f64 * dt;
            let next = rk4(y, dt);
            if next[3] < 0.0 && next[1] <= h {
                // bisect the step length that ends on the catch height
                let (mut lo, mut hi) = (0.0, dt);
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if rk4(y, mid)[1] > h {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                return (t + hi, rk4(y, hi));
            }
            k += 1;
            y = next;
        }
    };
    let (t1, y1) = reference(1e-4);
    let (t2, y2) = reference(5e-5);
    assert!(
        rel(t1, t2) < 1e-13 && rel(y1[0], y2[0]) < 1e-13,
        "RK4 not converged: {t1} {t2} {y1:?} {y2:?}"
    );
    let m = BallDrag::new(G, ball, air).unwrap();
    let f = Space::new(m)
        .with_wind([0.0, w, 0.0])
        .unwrap()
        .flight(&Launch3::from_degrees(6.0, 60.0, 0.0).unwrap(), h)
        .unwrap();
    // 1e-9: the integrator's default tolerance
    close("T", f.flight_time_s, t2, 1e-9);
    close("x", f.landing_position_m[0], y2[0], 1e-9);
    close("vx", f.landing_velocity_m_s[0], y2[2], 1e-9);
    close("vy", f.landing_velocity_m_s[1], y2[3], 1e-9);
}
