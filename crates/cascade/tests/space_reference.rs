//! Flights and aims in space against `tests/data/flights-3d.csv` and `aim-3d.csv`
//! (mpmath at 40 digits, two independent methods; conventions in the files' headers).
//!
//! Tolerances: closed forms and the hodograph 1e-12 relative (a few hundred ulps: the
//! flight time to a catch height is a root, and the rotation by the azimuth and the
//! shift by the wind add a few roundings); the integrator 1e-9 at its default tolerance
//! (1e-12 per step, accumulated over the flight and the event search); aimed launches
//! re-flown within 1e-9 m of the target.

use cascade::flight::{
    Flight3, FlightModel, Ideal, Launch3, LinearDrag, Model, QuadraticDrag, QuadraticMethod, Space,
};
use cascade::integrate::Settings;

mod common;
use common::{data_rows as rows, num, opt, Row};

fn vec3(r: &Row, prefix: &str, suffix: &str) -> [f64; 3] {
    ["x", "y", "z"].map(|c| opt(r, &format!("{prefix}{c}{suffix}")).unwrap_or(0.0))
}

/// The row's model; `integrator` picks the integrator for quadratic drag.
fn model(r: &Row, integrator: bool) -> Model {
    let g = num(r, "g_m_per_s2");
    match r["model"].as_str() {
        "ideal" => Model::Ideal(Ideal::new(g).unwrap()),
        "linear" => Model::Linear(LinearDrag::new(g, num(r, "lambda_per_s")).unwrap()),
        "quadratic" => {
            let q = QuadraticDrag::new(g, num(r, "b_per_m")).unwrap();
            Model::Quadratic(if integrator {
                q.with_method(QuadraticMethod::Integrator(Settings::default()))
            } else {
                q
            })
        }
        m => panic!("unknown model {m}"),
    }
}

fn space(r: &Row, integrator: bool) -> Space<Model> {
    let wind = vec3(r, "wind_", "_m_per_s");
    Space::new(model(r, integrator)).with_wind(wind).unwrap()
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

/// The largest relative error of a flight against a row, as the file's `rel_diff_check`
/// measures it, and the column where it is.
fn worst(r: &Row, f: &Flight3) -> (f64, String) {
    let p0 = [num(r, "x0_m"), num(r, "y0_m"), num(r, "z0_m")];
    let land = vec3(r, "land_", "_m");
    let vland = vec3(r, "v_land_", "_m_per_s");
    let d = [land[0] - p0[0], land[1] - p0[1], land[2] - p0[2]];
    let dn = d[0].hypot(d[1]).hypot(d[2]);
    let vn = vland[0].hypot(vland[1]).hypot(vland[2]);
    let t = num(r, "t_flight_s");
    let mut errs = vec![(rel(f.flight_time_s, t, t), "t_flight".to_string())];
    match (opt(r, "t_apex_s"), opt(r, "h_apex_m")) {
        (Some(ta), Some(ha)) => {
            let (Some(ft), Some(fh)) = (f.apex_time_s, f.apex_height_m) else {
                return (f64::INFINITY, "apex missing".into());
            };
            errs.push((rel(ft, ta, ta), "t_apex".into()));
            errs.push((rel(fh, ha, ha.abs()), "h_apex".into()));
        }
        _ => {
            if f.apex_time_s.is_some() || f.apex_height_m.is_some() {
                return (f64::INFINITY, "apex present for a downward throw".into());
            }
        }
    }
    for i in 0..3 {
        let got = p0[i] + f.landing_position_m[i];
        errs.push((rel(got, land[i], dn), format!("land_{i}")));
        errs.push((
            rel(f.landing_velocity_m_s[i], vland[i], vn),
            format!("v_land_{i}"),
        ));
    }
    errs.into_iter()
        .fold((0.0, String::new()), |a, b| if b.0 > a.0 { b } else { a })
}

fn check_flights(integrator: bool, tol_for: impl Fn(&Row) -> f64) {
    let mut max = 0.0f64;
    let mut n = 0;
    for r in rows("flights-3d.csv") {
        if integrator && r["model"] != "quadratic" {
            continue;
        }
        let s = space(&r, integrator);
        let launch = Launch3::from_degrees(
            num(&r, "u0_m_per_s"),
            num(&r, "elevation_deg"),
            num(&r, "azimuth_deg"),
        )
        .unwrap();
        let f = s
            .flight(&launch, num(&r, "catch_height_m"))
            .unwrap_or_else(|e| panic!("case {} {}: {e}", r["case_id"], r["model"]));
        let (e, col) = worst(&r, &f);
        let tol = tol_for(&r);
        assert!(
            e <= tol,
            "case {} {}: {col} relative error {e:e} > {tol:e}",
            r["case_id"],
            r["model"]
        );
        max = max.max(e);
        n += 1;
    }
    assert!(n >= 10, "only {n} rows");
    eprintln!("flights-3d (integrator: {integrator}): {n} rows, worst relative error {max:e}");
}

/// The integrator carries quadratic drag under a vertical wind; everything else is
/// closed form or the hodograph.
fn needs_integrator(r: &Row) -> bool {
    r["model"] == "quadratic" && opt(r, "wind_y_m_per_s").unwrap_or(0.0) != 0.0
}

#[test]
fn flights_3d_match_the_reference() {
    check_flights(false, |r| if needs_integrator(r) { 1e-9 } else { 1e-12 });
}

#[test]
fn flights_3d_by_the_integrator_match_the_reference() {
    check_flights(true, |_| 1e-9);
}

#[test]
fn aims_3d_hit_the_target_and_match_the_reference() {
    let mut max_miss = 0.0f64;
    let mut max_rel = 0.0f64;
    for r in rows("aim-3d.csv") {
        let s = space(&r, false);
        let from = [
            num(&r, "from_x_m"),
            num(&r, "from_y_m"),
            num(&r, "from_z_m"),
        ];
        let to = [num(&r, "to_x_m"), num(&r, "to_y_m"), num(&r, "to_z_m")];
        let t = num(&r, "flight_time_s");
        let a = s
            .aim(from, to, t)
            .unwrap_or_else(|e| panic!("case {} {}: {e}", r["case_id"], r["model"]));
        let want = [
            num(&r, "v0_x_m_per_s"),
            num(&r, "v0_y_m_per_s"),
            num(&r, "v0_z_m_per_s"),
        ];
        let u0 = num(&r, "u0_m_per_s");
        for (i, (&got, &want)) in a.launch_velocity_m_s.iter().zip(&want).enumerate() {
            let e = rel(got, want, u0);
            // closed forms within a few ulps; Newton to its own stopping rule
            assert!(
                e < 1e-12,
                "case {} {}: v0[{i}] {e:e}",
                r["case_id"],
                r["model"]
            );
            max_rel = max_rel.max(e);
        }
        // the re-flown launch, independently of the solver's own report
        let launch = Launch3::from_velocity(a.launch_velocity_m_s).unwrap();
        let miss = s.miss(&launch, from, to, t).unwrap();
        assert!(
            miss < 1e-9,
            "case {} {}: misses by {miss:e} m",
            r["case_id"],
            r["model"]
        );
        assert!((a.miss_m - miss).abs() < 1e-12);
        max_miss = max_miss.max(miss);
        let _ = (a.speed_m_s, a.elevation_deg, a.azimuth_deg);
        assert!(rel(a.speed_m_s, u0, u0) < 1e-12);
        assert!((a.elevation_deg - num(&r, "elevation_deg")).abs() < 1e-10);
        let daz = (a.azimuth_deg - num(&r, "azimuth_deg")).rem_euclid(360.0);
        assert!(
            daz.min(360.0 - daz) < 1e-10,
            "azimuth {} vs {}",
            a.azimuth_deg,
            r["azimuth_deg"]
        );
    }
    eprintln!("aim-3d: worst v0 relative error {max_rel:e}, worst miss {max_miss:e} m");
}

/// The planar results are the old ones: at azimuth 0, from the origin, caught at release
/// height without wind, a flight in space is the planar flight (to 2e-15 relative: the
/// components now come from the degrees).
#[test]
fn defaults_give_the_planar_flight() {
    for m in [
        Model::Ideal(Ideal::new(9.81).unwrap()),
        Model::Linear(LinearDrag::new(9.81, 0.1).unwrap()),
        Model::Quadratic(QuadraticDrag::new(9.81, 0.01).unwrap()),
    ] {
        for (u, th) in [(6.0, 50.0), (3.0, 80.0), (10.0, 10.0), (4.0, 89.0)] {
            let planar = m
                .flight(&cascade::flight::Launch::from_degrees(u, th).unwrap())
                .unwrap();
            let f = Space::new(m)
                .flight(&Launch3::from_degrees(u, th, 0.0).unwrap(), 0.0)
                .unwrap();
            let tol = 2e-15;
            assert!(rel(f.flight_time_s, planar.flight_time_s, planar.flight_time_s) <= tol);
            assert!(
                rel(f.range_m(), planar.range_m, planar.range_m) <= tol,
                "{} {u} {th}",
                m.name()
            );
            assert!(
                rel(
                    f.apex_height_m.unwrap(),
                    planar.apex_height_m,
                    planar.apex_height_m
                ) <= tol
            );
            assert!(
                rel(
                    f.landing_speed_m_s(),
                    planar.landing_speed_m_s,
                    planar.landing_speed_m_s
                ) <= tol
            );
            assert_eq!(f.landing_position_m[1], 0.0);
            assert_eq!(f.landing_position_m[2], 0.0);
        }
    }
}
