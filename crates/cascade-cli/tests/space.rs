//! `cascade throw`, `cascade flights` and `cascade aim` in space, end to end: values
//! against the 40-digit references of `crates/cascade/tests/data/flights-3d.csv` and
//! `aim-3d.csv` (cases quoted below), and every kind of bad input exiting 2 with a message
//! that names the flag, the value and why.

#![allow(clippy::excessive_precision)] // reference values are quoted to all their digits
mod common;
use common::{cascade, cascade_stdin, json, stderr, stdout};

fn close(got: f64, want: f64, scale: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol * scale,
        "{what}: {got} vs {want} (relative {:e})",
        (got - want).abs() / scale
    );
}

fn arr(v: &serde_json::Value, key: &str) -> [f64; 3] {
    let a = v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is not an array: {v}"));
    assert_eq!(a.len(), 3, "{key}");
    [0, 1, 2].map(|i| a[i].as_f64().unwrap())
}

/// flights-3d.csv case 2, ideal: g 9.8, from (-0.1, 0.3, 0.05), 6 m/s at 70°, azimuth 90°,
/// caught 0.8 m above the release. Closed form: within 1e-14 relative.
#[test]
fn throw_in_space_matches_the_reference() {
    let v = json(&cascade(&[
        "throw",
        "--speed",
        "6",
        "--angle",
        "70",
        "--azimuth",
        "90",
        "--from",
        "-0.1,0.3,0.05",
        "--catch-height",
        "0.8",
        "--gravity",
        "9.8",
        "--json",
    ]));
    close(
        v["flight_time_s"].as_f64().unwrap(),
        0.98487068163456504606,
        1.0,
        1e-14,
        "t",
    );
    close(
        v["apex_time_s"].as_f64().unwrap(),
        0.57532201272606635758,
        1.0,
        1e-14,
        "t_apex",
    );
    close(
        v["apex_height_m"].as_f64().unwrap(),
        1.6218775498031430936,
        1.6,
        1e-14,
        "h_apex",
    );
    let p = arr(&v, "landing_position_m");
    for (g, w) in p.iter().zip([-0.1, 1.1, 2.0710736701394179874]) {
        close(*g, w, 2.0, 1e-14, "landing position");
    }
    let u = arr(&v, "landing_velocity_m_s");
    for (g, w) in u
        .iter()
        .zip([0.0, -4.0135769553032871471, 2.0521208599540123983])
    {
        close(*g, w, 4.5, 1e-14, "landing velocity");
    }
    // range = the horizontal distance from release to catch
    close(
        v["range_m"].as_f64().unwrap(),
        2.0710736701394179874 - 0.05,
        2.0,
        1e-14,
        "range",
    );
    let l = arr(&v, "launch_velocity_m_s");
    close(
        l[1],
        6.0 * 70f64.to_radians().sin(),
        6.0,
        1e-15,
        "launch vy",
    );
    assert!(
        l[0].abs() < 1e-15,
        "azimuth 90° has no x component: {}",
        l[0]
    );
}

/// A downward throw (flights-3d.csv case 4, ideal): apex absent, JSON null; linear drag
/// with wind (case 4 linear).
#[test]
fn downward_throw_has_no_apex_and_wind_moves_the_catch() {
    let args = [
        "throw",
        "--speed",
        "2.5",
        "--angle",
        "-10",
        "--azimuth",
        "200",
        "--from",
        "0.5,-0.2,0.1",
        "--catch-height",
        "-0.4",
        "--gravity",
        "9.8",
        "--json",
    ];
    let v = json(&cascade(&args));
    assert!(
        v["apex_time_s"].is_null() && v["apex_height_m"].is_null(),
        "{v}"
    );
    close(
        v["flight_time_s"].as_f64().unwrap(),
        0.24482993648900672161,
        1.0,
        1e-14,
        "t",
    );
    let mut with_wind = args.to_vec();
    with_wind.extend(["--linear-drag", "0.4", "--wind", "0.5,0,0"]);
    let v = json(&cascade(&with_wind));
    close(
        v["flight_time_s"].as_f64().unwrap(),
        0.25015709842763985317,
        1.0,
        1e-14,
        "t linear",
    );
    let p = arr(&v, "landing_position_m");
    for (g, w) in p
        .iter()
        .zip([-0.044681050176451195338, -0.6, -0.10045125612344614989])
    {
        close(*g, w, 0.4, 1e-13, "linear landing position");
    }
    // the text form says there is no apex
    let text = stdout(&cascade(
        &with_wind
            .iter()
            .copied()
            .filter(|a| *a != "--json")
            .collect::<Vec<_>>(),
    ));
    assert!(text.contains("apex            none"), "{text}");
}

/// The planar defaults print what the planar model gives (the paper's throw).
#[test]
fn defaults_are_the_planar_throw() {
    let v = json(&cascade(&[
        "throw",
        "--speed",
        "6",
        "--angle",
        "50",
        "--gravity",
        "9.8",
        "--json",
    ]));
    // eq. 6: T = 2 u0 sin θ / g; range u0² sin 2θ / g
    let th = 50f64.to_radians();
    close(
        v["flight_time_s"].as_f64().unwrap(),
        12.0 * th.sin() / 9.8,
        1.0,
        1e-15,
        "T",
    );
    close(
        v["range_m"].as_f64().unwrap(),
        36.0 * (2.0 * th).sin() / 9.8,
        4.0,
        1e-15,
        "R",
    );
    assert_eq!(arr(&v, "landing_position_m")[2], 0.0);
    assert_eq!(arr(&v, "release_position_m"), [0.0; 3]);
}

/// aim-3d.csv case 5, linear with wind: v0 within 1e-13 relative to the speed.
#[test]
fn aim_matches_the_reference() {
    let v = json(&cascade(&[
        "aim",
        "--from",
        "0,1,0",
        "--to",
        "0.75,0.7,0.1",
        "--flight-time",
        "1.6",
        "--linear-drag",
        "0.5",
        "--wind",
        "-2,0,1",
        "--gravity",
        "9.8",
        "--json",
    ]));
    let want = [
        1.5865332863092860027,
        8.6019554108269425935,
        -0.36197466568707063394,
    ];
    for (g, w) in arr(&v, "launch_velocity_m_s").iter().zip(want) {
        close(*g, w, 8.75, 1e-13, "v0");
    }
    close(
        v["speed_m_s"].as_f64().unwrap(),
        8.7545274239687846303,
        8.75,
        1e-13,
        "u0",
    );
    close(
        v["elevation_deg"].as_f64().unwrap(),
        79.287484277480579773,
        1.0,
        1e-12,
        "elevation",
    );
    close(
        v["azimuth_deg"].as_f64().unwrap(),
        347.14770414565447043,
        1.0,
        1e-12,
        "azimuth",
    );
    assert!(v["miss_m"].as_f64().unwrap() < 1e-9);
    assert_eq!(v["iterations"], 0);
}

/// `cascade flights` with the space columns (flights-3d.csv cases 3 and 5, ideal).
#[test]
fn flights_table_in_space() {
    let input = "id,speed_m_s,angle_deg,azimuth_deg,catch_height_m\n\
                 c3,4,60,30,-0.3\nc5,3,0,135,-0.6\n";
    let out = cascade_stdin(&["flights", "--input", "-", "--output", "-"], input);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let f = |r: usize, name: &str| rows[r][col(name)].parse::<f64>().unwrap();
    close(
        f(0, "flight_time_s"),
        0.78447260710876512839,
        1.0,
        1e-14,
        "c3 t",
    );
    close(
        f(0, "landing_x_m"),
        1.358746412658399231,
        1.6,
        1e-14,
        "c3 x",
    );
    close(
        f(0, "landing_z_m"),
        0.78447260710876512839,
        1.6,
        1e-14,
        "c3 z",
    );
    close(f(0, "landing_y_m"), -0.3, 1.0, 0.0, "c3 y");
    // case 5 from (-0.3, 0.5, -0.5): the catch relative to the release
    close(
        f(1, "landing_x_m"),
        -1.0420557627349047486 + 0.3,
        1.0,
        1e-14,
        "c5 x",
    );
    close(
        f(1, "landing_z_m"),
        0.24205576273490474861 + 0.5,
        1.0,
        1e-14,
        "c5 z",
    );
    // level throw: no apex, empty cells
    assert_eq!(rows[1][col("apex_time_s")], "");
    assert_eq!(rows[1][col("apex_height_m")], "");
    // a catch above the apex names the line and why
    let out = cascade_stdin(
        &["flights", "--input", "-", "--output", "-"],
        "speed_m_s,angle_deg,catch_height_m\n3,50,2\n",
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("line 2: the catch height 2 m is not below the apex"),
        "{}",
        stderr(&out)
    );
}

/// Bad input exits 2 with a message naming the flag, the value and why.
#[test]
fn bad_input_names_the_flag_value_and_why() {
    let cases: &[(&[&str], &str)] = &[
        (&["throw", "--speed", "3", "--angle", "50", "--from", "1,2"], "'--from <X,Y,Z>': needs three numbers X,Y,Z"),
        (&["throw", "--speed", "3", "--angle", "50", "--from", "1,inf,0"], "its y component must be in [-1000000, 1000000] m, got inf"),
        (&["throw", "--speed", "3", "--angle", "50", "--wind", "nan,0,0", "--quadratic-drag", "0.01"], "its x component must be in [-1000, 1000] m/s, got NaN"),
        (&["throw", "--speed", "3", "--angle", "50", "--catch-height", "2"], "the catch height 2 m is not below the apex, 0.269277316897268 m above the release"),
        (&["throw", "--speed", "3", "--angle", "-10"], "a throw at -10° starts level or downward and never rises: the catch height must be below the release (0 m), got 0 m"),
        (&["throw", "--speed", "3", "--angle", "-90", "--catch-height", "-1"], "--angle must be in (-90, 90] degrees, got -90"),
        (&["throw", "--speed", "3", "--angle", "50", "--azimuth", "inf"], "--azimuth must be in [-360, 360] degrees, got inf"),
        (&["throw", "--speed", "3", "--angle", "50", "--catch-height", "nan"], "--catch-height must be in [-1000000, 1000000] m, got NaN"),
        (&["throw", "--speed", "3", "--angle", "50", "--wind", "1,0,0"], "--wind needs a drag model"),
        (&["aim", "--from", "0,0,0", "--to", "1,0,0", "--flight-time", "0"], "--flight-time must be > 0 s and finite, got 0"),
        (&["aim", "--from", "0,0,0", "--to", "1,0"], "'--to <X,Y,Z>': needs three numbers"),
        // unreachable aims: the least speed to 10 m is sqrt(g d) = 9.902853 m/s (at 45°, in
        // sqrt(2) d/u = 1.428087 s); 1000 m in 1 ms needs 1e6 m/s, beyond the launch speeds
        (&["aim", "--from", "0,0,0", "--to", "10,0,0", "--speed", "3"], "--from, --to and --speed: cannot aim from (0, 0, 0) m to (10, 0, 0) m at 3 m/s: the least launch speed that reaches it is 9.902853 m/s (in 1.428087 s)"),
        (&["aim", "--from", "0,0,0", "--to", "1000,0,0", "--flight-time", "0.001"], "--from, --to and --flight-time: cannot aim from (0, 0, 0) m to (1000, 0, 0) m in 0.001 s: it needs a launch speed of 1000000 m/s, and a launch speed must be in [0.000001, 100000] m/s"),
        // a catch above the apex (6 m/s at 50°: v² sin²θ/2g = 1.0771 m)
        (&["throw", "--speed", "6", "--angle", "50", "--catch-height", "2"], "--catch-height: the catch height 2 m is not below the apex, 1.07710926"),
    ];
    for (args, want) in cases {
        let out = cascade(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(
            stderr(&out).contains(want),
            "{args:?}:\n{}\nwanted: {want}",
            stderr(&out)
        );
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}
