//! End-to-end tests of issue 11, the flight side: extreme parameters are refused under
//! their flag with the range, or give finite, physically sane results (item 3); values
//! that look negative reach the range check, long values are not echoed in full, and the
//! flights CSV reader names the line and column of what is wrong (item 12).

use std::process::Output;

mod common;
use common::{cascade, cascade_stdin, stderr};

/// Exit 2 and every needle on stderr.
fn refused(o: &Output, needles: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    let e = stderr(o);
    for n in needles {
        assert!(e.contains(n), "missing {n:?} in {e}");
    }
}

fn throw_json(extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["throw", "--json"];
    args.extend_from_slice(extra);
    let o = cascade(&args);
    assert!(o.status.success(), "{extra:?}: {}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Item 3: each extreme value of the audit is refused under its flag with the range;
/// the extreme values *inside* the ranges fly to finite, sane numbers.
#[test]
fn item3_extreme_parameters_are_refused_or_finite() {
    let throw = |extra: &[&str]| {
        let mut a = vec!["throw", "--speed", "5", "--angle", "45"];
        a.extend_from_slice(extra);
        cascade(&a)
    };
    refused(
        &cascade(&["throw", "--speed", "1e308", "--angle", "45"]),
        &["--speed must be in [0.000001, 100000] m/s, got 1e308"],
    );
    refused(
        &throw(&["--gravity", "1e-320"]),
        &["--gravity must be in [0.000001, 10000] m/s², got 1e-320"],
    );
    refused(
        &throw(&["--linear-drag", "1e308"]),
        &["--linear-drag must be in [0, 1000000] 1/s, got 1e308"],
    );
    refused(
        &throw(&["--quadratic-drag", "1e308"]),
        &["--quadratic-drag must be in [0, 10000] 1/m, got 1e308"],
    );
    refused(
        &throw(&["--ball", "beanbag", "--drag-coefficient", "1e308"]),
        &["--drag-coefficient must be in [0, 100], got 1e308"],
    );
    let o = cascade_stdin(
        &["flights", "--input", "-", "--output", "-"],
        b"speed_m_s,angle_deg\n5,45\n1e308,45\n",
    );
    refused(
        &o,
        &["line 3, column 1: speed_m_s must be in [0.000001, 100000] m/s, got 1e308"],
    );
    // schedule (h-files) and pattern (h-sw) take the same ranges from the library
    refused(
        &cascade(&[
            "schedule", "--balls", "3", "--speed", "1e308", "--angle", "45", "--period", "1",
        ]),
        &["--speed must be in [0.000001, 100000] m/s, got 1e308"],
    );
    refused(
        &cascade(&["pattern", "--gravity", "1e308", "--beat", "0.3", "3"]),
        &["--gravity must be in [0.000001, 10000] m/s², got 1e308"],
    );

    // The corners of the ranges, every model: finite, T > 0, apex and range ≥ 0, the
    // landing no faster than the launch (equal without air) and the flight no longer
    // than without air (T ≤ 2 u0 sin θ / g), the bounds any drag obeys.
    let models: &[&[&str]] = &[
        &[],
        &["--linear-drag", "1e6"],
        &["--linear-drag", "1e-9"],
        &["--quadratic-drag", "1e4"],
        &["--quadratic-drag", "1e4", "--method", "integrator"],
        &["--quadratic-drag", "1e-9"],
        &["--ball", "beanbag", "--drag-coefficient", "100"],
        &["--ball", "stage", "--drag-coefficient", "morrison"],
    ];
    for g in ["1e-6", "9.80665", "1e4"] {
        for (u, th) in [
            ("1e5", "45"),
            ("1e-6", "1e-6"),
            ("1e5", "90"),
            ("3", "89.99"),
        ] {
            for m in models {
                let mut a = vec!["--speed", u, "--angle", th, "--gravity", g];
                a.extend_from_slice(m);
                let v = throw_json(&a);
                let f = |k: &str| v[k].as_f64().unwrap_or(f64::NAN);
                let (u0, g0) = (u.parse::<f64>().unwrap(), g.parse::<f64>().unwrap());
                let ideal_t = 2.0 * u0 * th.parse::<f64>().unwrap().to_radians().sin() / g0;
                for k in [
                    "flight_time_s",
                    "apex_time_s",
                    "apex_height_m",
                    "range_m",
                    "landing_speed_m_s",
                    "landing_angle_deg",
                ] {
                    assert!(f(k).is_finite(), "{a:?}: {k} = {}", v[k]);
                }
                assert!(f("flight_time_s") > 0.0, "{a:?}");
                // 1e-9: the slack the library allows itself before clamping (rounding)
                assert!(f("flight_time_s") <= ideal_t * (1.0 + 1e-9), "{a:?}");
                assert!(f("apex_height_m") >= 0.0 && f("range_m") >= 0.0, "{a:?}");
                assert!(f("landing_speed_m_s") <= u0, "{a:?}");
                if m.is_empty() {
                    assert_eq!(f("landing_speed_m_s"), u0, "{a:?}");
                }
            }
        }
    }
}

/// Item 12: negative-looking values reach the range check; long values are cut; the
/// flights reader reports unterminated quotes, duplicate columns, and names line,
/// column and range in its other messages.
#[test]
fn item12_messages_name_flag_position_and_range() {
    // (a) "-inf" used to be read as the flag "-i"
    refused(
        &cascade(&["throw", "--speed", "-inf", "--angle", "45"]),
        &["--speed must be in [0.000001, 100000] m/s, got -inf"],
    );
    refused(
        &cascade(&["throw", "--speed", "5", "--angle", "-1e-3"]),
        &["--angle and --catch-height: a throw at -0.001° starts level or downward"],
    );
    refused(
        &cascade(&[
            "throw",
            "--speed",
            "5",
            "--angle",
            "45",
            "--gravity",
            "-inf",
        ]),
        &["--gravity must be in [0.000001, 10000] m/s², got -inf"],
    );
    for args in [
        &[
            "montecarlo",
            "--pattern",
            "3",
            "--beat",
            "0.3",
            "--trials",
            "-1",
        ][..],
        &[
            "montecarlo",
            "--pattern",
            "3",
            "--beat",
            "0.3",
            "--shard",
            "-1/2",
        ][..],
    ] {
        let o = cascade(args);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            !stderr(&o).contains("unexpected argument"),
            "{}",
            stderr(&o)
        );
        assert!(stderr(&o).contains(args[6]), "{}", stderr(&o));
    }

    // (b) a 100 KB value is shown as a short prefix and its length
    let long = format!("x{}", "9".repeat(100_000));
    for args in [
        vec!["throw", "--speed", &long, "--angle", "45"],
        vec!["throw", "--speed", "5", "--angle", "45", "--method", &long],
        vec!["flights", "--input", &long, "--output", "-"],
    ] {
        let o = cascade(&args);
        assert_eq!(o.status.code(), Some(2));
        let e = stderr(&o);
        assert!(e.len() < 1000, "{} bytes echoed", e.len());
        assert!(e.contains("… (100001 characters)"), "{e}");
    }
    let mut csv = b"speed_m_s,angle_deg\n".to_vec();
    csv.extend(std::iter::repeat_n(b'7', 100_000));
    csv.extend(b"x,45\n");
    let o = cascade_stdin(&["flights", "--input", "-", "--output", "-"], &csv);
    refused(
        &o,
        &[
            "line 2, column 1: speed_m_s must be a number in [0.000001, 100000] m/s",
            "… (100001 characters)",
        ],
    );
    assert!(stderr(&o).len() < 1000);

    // (c)-(e) the CSV reader
    let cases: &[(&[u8], &str)] = &[
        (
            b"speed_m_s,angle_deg\n5,45\n6,\"50\n7,60\n",
            "line 3, column 3: a quote opens a field that is never closed",
        ),
        (
            b"\"speed_m_s,angle_deg\n5,45\n",
            "line 1, column 1: a quote opens a field that is never closed",
        ),
        (
            b"speed_m_s,angle_deg,speed_m_s\n5,45,6\n",
            "column speed_m_s appears twice in the header (columns 1 and 3)",
        ),
        (
            b"id,angle_deg,speed_m_s,angle_deg\na,45,5,50\n",
            "column angle_deg appears twice in the header (columns 2 and 4)",
        ),
        (
            b"speed_m_s,angle_deg,range_m\n5,45,1\n",
            "column range_m appears twice in the header (columns 3 and 7)",
        ),
        (
            b"speed_m_s,angle_deg\n5,45\n5,45,1\n",
            "line 3: found 3 fields, but the header has 2",
        ),
        (
            b"speed_m_s,angle_deg\n5,45\n5, \n",
            "line 3, column 2: angle_deg is empty; it must be a number in [0.000001, 90] degrees",
        ),
        (
            b"speed_m_s,angle_deg\n5,45\n5,\xff\n",
            "line 3, column 2: angle_deg is not valid UTF-8; it must be a number in [0.000001, 90] degrees",
        ),
        (
            b"a,angle_deg,speed_m_s\nx,45,5\ny,90.5,5\n",
            "line 3, column 2: angle_deg must be in [0.000001, 90] degrees, got 90.5",
        ),
    ];
    for (text, msg) in cases {
        let o = cascade_stdin(&["flights", "--input", "-", "--output", "-"], text);
        refused(&o, &[msg]);
    }
    // a quote that is closed, with an escaped quote inside, is read as before
    let o = cascade_stdin(
        &["flights", "--input", "-", "--output", "-"],
        b"id,speed_m_s,angle_deg\n\"a \"\"q\"\", b\",5,\"45\"\n",
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(out.contains("\"a \"\"q\"\", b\",5,45,"), "{out}");
}

/// Item 5: `design --angle 200 --catch-distance 0.3` used to exit 0 with the angle never
/// looked at. With a catch distance the angle is solved for, so giving both is refused
/// naming the two flags; an angle alone is checked against its range (degrees in
/// [1e-6, 90]); and the library checks the angle even when a distance is given.
#[test]
fn item5_design_angle_is_checked_or_refused_with_catch_distance() {
    let rhythm = ["design", "--balls", "3", "--period", "0.9"];
    let with = |extra: &[&str]| {
        let mut v = rhythm.to_vec();
        v.extend_from_slice(extra);
        cascade(&v)
    };
    for angle in ["200", "45"] {
        refused(
            &with(&["--angle", angle, "--catch-distance", "0.3"]),
            &["--angle", "--catch-distance", "cannot be used with"],
        );
    }
    for angle in ["200", "-5", "0", "nan", "inf"] {
        refused(
            &with(&["--angle", angle]),
            &["--angle must be in [0.000001, 90] degrees"],
        );
    }
    // the catch distance alone solves for the angle: finite and inside (0, 90)
    let out = with(&["--catch-distance", "0.3", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let a = v["corrected"]["angle_deg"].as_f64().unwrap();
    assert!(a > 0.0 && a < 90.0, "{a}");
    // the library itself refuses the bad angle even next to a distance
    let model = cascade::flight::Ideal::new(9.80665).unwrap();
    let e = cascade::design::design(&model, 0.9, Some(200.0), Some(0.3)).unwrap_err();
    assert!(
        e.to_string()
            .contains("must be in [0.000001, 90] degrees, got 200"),
        "{e}"
    );
}
