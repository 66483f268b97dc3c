//! The robot's throw table (issue 17, item 1): its rows re-flown from their own launch
//! columns, its Jacobian against finite differences of the model's flights, its margins
//! against the closed forms of the ideal flight and of the hand windows, first order
//! against exact (and where first order stops holding), the balls' orbits, and bad input.

use cascade::flight::{
    Air, Ball, BallDrag, DragCoefficient, FlightModel, Ideal, Launch3, Model, QuadraticDrag, Space,
};
use cascade::param::Param;
use cascade::pattern::juggle::{Dwell, Hands, Juggle, JuggleError, Timing};
use cascade::pattern::robot::{Limit, RobotTable, COLUMNS};
use cascade::pattern::siteswap::ValidSiteswap;
use std::collections::HashMap;

const G: f64 = 9.80665;

fn ideal() -> Model {
    Model::Ideal(Ideal::new(G).unwrap())
}

fn quadratic() -> Model {
    Model::Quadratic(QuadraticDrag::new(G, 7.82e-3).unwrap())
}

fn morrison() -> Model {
    Model::Ball(
        BallDrag::new(
            G,
            Ball::BEANBAG.with_drag(DragCoefficient::Morrison2013),
            Air::AT_20C,
        )
        .unwrap(),
    )
}

fn juggle(pattern: &str, ratio: f64, hands: Hands, model: Model) -> Juggle {
    Juggle::new(
        ValidSiteswap::parse(pattern).unwrap(),
        Timing::new(0.25, Dwell::Ratio(ratio)).unwrap(),
        hands,
        model,
    )
    .unwrap()
}

fn hands_3d() -> Hands {
    Hands::builder()
        .depth_offset_m([0.05, -0.1])
        .catch_height_m(-0.05)
        .build()
        .unwrap()
}

/// The CSV as rows of named numbers (labels and limits as NaN), read by the csv crate.
fn read_csv(t: &RobotTable) -> Vec<HashMap<String, f64>> {
    let mut out = Vec::new();
    t.write_csv(&mut out).unwrap();
    let mut r = csv::Reader::from_reader(&out[..]);
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        header,
        COLUMNS.iter().map(|c| c.0.to_string()).collect::<Vec<_>>()
    );
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            header
                .iter()
                .zip(rec.iter())
                .map(|(h, v)| (h.clone(), v.parse::<f64>().unwrap_or(f64::NAN)))
                .collect()
        })
        .collect()
}

/// Issue 17, "done when" 1: every row's catch, re-flown by the model from the row's own
/// release point and launch velocity to its catch height, lands within 1e-9 m of the
/// row's catch columns and at its catch time (1e-12 s: the numbers are printed in full,
/// so what remains is the flight's own rounding), for solo, 3D and passing patterns,
/// three models.
#[test]
fn rows_refly_to_their_own_catches() {
    let cases = [
        ("3", Hands::default(), ideal()),
        ("531", hands_3d(), quadratic()),
        ("(4,4)", hands_3d(), morrison()),
        ("[43]41", Hands::default(), quadratic()),
        ("<3p|3p>", Hands::default(), quadratic()),
    ];
    for (pattern, hands, model) in cases {
        let j = juggle(pattern, 0.3, hands, model);
        let space = Space::new(*j.model());
        let t = j.robot_table(0.05, 3.0).unwrap();
        let rows = read_csv(&t);
        assert_eq!(rows.len(), 3 * t.throws.len(), "{pattern}");
        for r in &rows {
            let v = [r["launch_vx_m_s"], r["launch_vy_m_s"], r["launch_vz_m_s"]];
            let from = [r["release_x_m"], r["release_y_m"], r["release_z_m"]];
            let at = [r["catch_x_m"], r["catch_y_m"], r["catch_z_m"]];
            let f = space
                .flight(&Launch3::from_velocity(v).unwrap(), at[1] - from[1])
                .unwrap();
            for k in 0..3 {
                let d = (from[k] + f.landing_position_m[k] - at[k]).abs();
                assert!(d <= 1e-9, "{pattern}: component {k} off by {d} m");
            }
            let dt = r["release_time_s"] + f.flight_time_s - r["catch_time_s"];
            assert!(dt.abs() <= 1e-12, "{pattern}: catch time off by {dt} s");
            assert!((r["flight_time_s"] - f.flight_time_s).abs() <= 1e-12);
        }
    }
}

/// The Jacobian columns against central differences of the model's own flights
/// (Richardson-extrapolated from h = 1e-3 u0 and h/2: truncation O(h⁴) ~ 1e-12, rounding
/// ~1e-13 m / h ~ 1e-11), to 1e-7 of each column's scale: far below any wrong term (the
/// catch-plane correction V_h δT alone is ~10% of ∂x/∂v here).
#[test]
fn jacobian_matches_finite_differences() {
    for model in [ideal(), quadratic(), morrison()] {
        let j = juggle("531", 0.3, hands_3d(), model);
        let space = Space::new(*j.model());
        let t = j.robot_table(0.05, 1.0).unwrap();
        for th in &t.throws {
            let h = th.catch_m[1] - th.release_m[1];
            let v0 = th.launch_velocity_m_s;
            let u0 = v0.iter().map(|c| c * c).sum::<f64>().sqrt();
            // catch (x, z, t) of a launch v from a release point p
            let catch = |v: [f64; 3], p: [f64; 3]| -> [f64; 3] {
                let f = space
                    .flight(
                        &Launch3::from_velocity(v).unwrap(),
                        h - (p[1] - th.release_m[1]),
                    )
                    .unwrap();
                [
                    p[0] + f.landing_position_m[0],
                    p[2] + f.landing_position_m[2],
                    f.flight_time_s,
                ]
            };
            let diff = |k: usize, of_point: bool| -> [f64; 3] {
                let d = |step: f64| {
                    let (mut vp, mut vm, mut pp, mut pm) = (v0, v0, th.release_m, th.release_m);
                    if of_point {
                        pp[k] += step;
                        pm[k] -= step;
                    } else {
                        vp[k] += step;
                        vm[k] -= step;
                    }
                    let (a, b) = (catch(vp, pp), catch(vm, pm));
                    [0, 1, 2].map(|i| (a[i] - b[i]) / (2.0 * step))
                };
                let step = if of_point { 1e-3 } else { 1e-3 * u0 };
                let (d1, d2) = (d(step), d(step / 2.0));
                [0, 1, 2].map(|i| (4.0 * d2[i] - d1[i]) / 3.0)
            };
            for k in 0..3 {
                let fd = diff(k, false);
                let got = [
                    th.catch_per_velocity_s[0][k],
                    th.catch_per_velocity_s[1][k],
                    th.catch_time_per_velocity_s2_m[k],
                ];
                let scale = th.flight_time_s;
                for i in 0..2 {
                    assert!(
                        (got[i] - fd[i]).abs() <= 1e-7 * scale,
                        "{} {}: d{}/dv{k} {} vs {}",
                        j.model().name(),
                        th.label,
                        ["x", "z"][i],
                        got[i],
                        fd[i]
                    );
                }
                assert!((got[2] - fd[2]).abs() <= 1e-7 * scale / u0);
                let fp = diff(k, true);
                let gp = [
                    th.catch_per_release[0][k],
                    th.catch_per_release[1][k],
                    th.catch_time_per_release_s_m[k],
                ];
                for i in 0..3 {
                    assert!((gp[i] - fp[i]).abs() <= 1e-7, "d/dp{k}: {gp:?} vs {fp:?}");
                }
            }
        }
    }
}

/// The exact speed margin of an ideal throw against its closed form: a launch scaled
/// by k = 1 + s/u0 reaches the catch height h at T(k) = (k v_y + √(k² v_y² - 2 g h))/g, a
/// horizontal distance k v_h T(k); the edge |k v_h T(k) - d| = reach by 200 bisections
/// on each side (1e-9 relative: the table bisects to 1e-10). The reach decides here (the
/// windows are wider), as the table says.
#[test]
fn ideal_speed_margins_match_the_closed_form() {
    let j = juggle("531", 0.3, Hands::default(), ideal());
    let reach = 0.01;
    let t = j.robot_table(reach, 1.0).unwrap();
    for th in &t.throws {
        let v = th.launch_velocity_m_s;
        let (vh, vy) = (v[0].hypot(v[2]), v[1]);
        let u0 = vh.hypot(vy);
        let h = th.catch_m[1] - th.release_m[1];
        let d = (th.catch_m[0] - th.release_m[0]).hypot(th.catch_m[2] - th.release_m[2]);
        let miss = |s: f64| {
            let k = 1.0 + s / u0;
            let tk = (k * vy + (k * k * vy * vy - 2.0 * G * h).sqrt()) / G;
            (k * vh * tk - d).abs() - reach
        };
        let edge = |sign: f64| {
            let (mut lo, mut hi) = (0.0, 0.5 * u0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if miss(sign * mid) > 0.0 {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            lo
        };
        let want = edge(1.0).min(edge(-1.0));
        let m = th.margins;
        assert_eq!(m.speed_limit, Limit::Reach, "{}", th.label);
        assert!(
            (m.speed_m_s / want - 1.0).abs() < 1e-9,
            "{}: {} vs {want}",
            th.label,
            m.speed_m_s
        );
    }
}

/// A vanilla pattern's timing margin is the hand window's closed form: a release early
/// by more than the dwell D comes before the ball arrived, one late by more than the
/// vacant time V after the hand's next catch (and the catch moves with it, against the
/// catching hand's window of the same size): min(D, V) = 2b·min(r, 1 - r).
#[test]
fn timing_margins_are_the_hand_windows() {
    for (pattern, r) in [("3", 0.3), ("3", 0.7), ("51", 0.2), ("(4,4)", 0.4)] {
        let j = juggle(pattern, r, Hands::default(), ideal());
        let t = j.robot_table(0.05, 1.0).unwrap();
        let want = 2.0 * 0.25 * f64::min(r, 1.0 - r);
        for th in &t.throws {
            let m = th.margins;
            assert!(
                (m.timing_s - want).abs() < 1e-12,
                "{pattern} r = {r}: {} vs {want}",
                m.timing_s
            );
            assert_eq!(m.timing_first_order_s, m.timing_s);
        }
    }
}

/// First order agrees with the exact margins for a small reach, and parts from them as
/// the reach grows: for 531 in 3D (b = 0.25 s, r = 0.3) with quadratic drag the largest
/// relative gap over its throws grows about linearly with the reach (the flight's
/// curvature in the error). Measured: speed 0.06%, 0.6%, 5.3% and direction 0.11%, 1.1%,
/// 9.0% at 1 mm, 1 cm and 10 cm. So first order holds to 0.2% at 1 mm and 2% at 1 cm,
/// and stops holding to a few percent at a reach of several centimetres (beyond 4% at
/// 10 cm: there the exact margin is the one to use).
#[test]
fn first_order_margins_hold_for_small_errors() {
    let j = juggle("531", 0.3, hands_3d(), quadratic());
    let gap = |reach: f64| -> (f64, f64) {
        let t = j.robot_table(reach, 1.0).unwrap();
        t.throws.iter().fold((0.0, 0.0), |(s, d), th| {
            let m = th.margins;
            (
                f64::max(s, (m.speed_m_s / m.speed_first_order_m_s - 1.0).abs()),
                f64::max(
                    d,
                    (m.direction_deg / m.direction_first_order_deg - 1.0).abs(),
                ),
            )
        })
    };
    let (s1, d1) = gap(0.001);
    let (s2, d2) = gap(0.01);
    let (s3, d3) = gap(0.1);
    assert!(s1 < 2e-3 && d1 < 2e-3, "1 mm: {s1} {d1}");
    assert!(s2 < 2e-2 && d2 < 2e-2, "1 cm: {s2} {d2}");
    assert!(
        s3 > 4e-2 && d3 > 4e-2,
        "10 cm: first order should have parted: {s3} {d3}"
    );
    // and the gap grows with the reach, about tenfold per decade
    assert!(s2 > 5.0 * s1 && s3 > 5.0 * s2, "{s1} {s2} {s3}");
    assert!(d2 > 5.0 * d1 && d3 > 5.0 * d2, "{d1} {d2} {d3}");
}

/// Each ball's rows chain: the next throw of a ball is by the hand that caught it, no
/// earlier than its catch, at the beat its value says; the table has exactly the
/// pattern's balls.
#[test]
fn balls_follow_their_orbits() {
    for pattern in ["531", "[43]41", "<3p|3p>", "(6x,4)*"] {
        let j = juggle(pattern, 0.3, Hands::default(), ideal());
        let t = j.robot_table(0.05, 4.0).unwrap();
        let rows = read_csv(&t);
        let mut last: HashMap<u64, &HashMap<String, f64>> = HashMap::new();
        for r in &rows {
            let b = r["ball"] as u64;
            if let Some(prev) = last.get(&b) {
                assert_eq!(prev["catch_hand"], r["hand"], "{pattern}: ball {b}");
                assert!(prev["catch_time_s"] <= r["release_time_s"] + 1e-12);
                let beats = (r["release_time_s"] - prev["release_time_s"]) / 0.25;
                assert!((beats - prev["value"]).abs() < 1e-9, "{pattern}: {beats}");
            }
            last.insert(b, r);
        }
        assert_eq!(last.len() as u32, j.balls(), "{pattern}");
    }
}

/// Bad input names its parameter and range; bounced throws are refused.
#[test]
fn bad_input_is_refused() {
    let j = juggle("3", 0.3, Hands::default(), ideal());
    for (reach, cycles, param) in [
        (0.0, 1.0, Param::ReachRadius),
        (f64::NAN, 1.0, Param::ReachRadius),
        (0.1, 0.0, Param::TableCycles),
        (0.1, 2.5, Param::TableCycles),
        (0.1, 1e7, Param::TableCycles),
        (0.1, f64::INFINITY, Param::TableCycles),
    ] {
        match j.robot_table(reach, cycles) {
            Err(JuggleError::Param(p)) => assert_eq!(p.parameter, param),
            other => panic!("{reach} {cycles}: {other:?}"),
        }
    }
    let b = juggle("3B", 0.3, Hands::default(), ideal());
    assert!(matches!(
        b.robot_table(0.1, 1.0),
        Err(JuggleError::Unsupported { .. })
    ));
    let _ = j.model().gravity_m_s2();
}
