//! End-to-end tests of the real `cascade` binary: outputs against the reference flights
//! and closed forms, and bad input (message naming the value and range, exit code 2,
//! no partial output file).

#![allow(clippy::excessive_precision)] // reference values are quoted to all their digits

mod common;
use common::{cascade, cascade_stdin, json, stderr, tmpdir};

/// Table 1 of the paper (g = 9.8, 6 m/s at 50°): t_f = 2 u0 sinθ / g = 0.93801360381915677780 s
/// (reference file, case 1), range u0² sin 2θ / g = 3.6176611335142336875 m.
#[test]
fn throw_json_ideal_table1() {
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
    assert_eq!(v["model"], "ideal");
    let rel = |k: &str, want: f64| ((v[k].as_f64().unwrap() - want) / want).abs();
    // closed form in double precision: a few ulps
    assert!(rel("flight_time_s", 0.938_013_603_819_156_8) < 1e-15);
    assert!(rel("range_m", 3.617_661_133_514_233_7) < 1e-15);
    assert!(rel("apex_height_m", 1.077_840_163_163_507_5) < 1e-15);
    for k in [
        "gravity_m_s2",
        "speed_m_s",
        "angle_deg",
        "apex_time_s",
        "landing_speed_m_s",
        "landing_angle_deg",
    ] {
        assert!(v[k].is_number(), "missing {k}");
    }
}

/// Reference case 1, quadratic (b = 0.01 1/m): the CLI gives the library's numbers, to
/// 1e-10 of the 40-digit reference.
#[test]
fn throw_json_quadratic_matches_reference() {
    for method in ["hodograph", "integrator"] {
        let v = json(&cascade(&[
            "throw",
            "--speed",
            "6",
            "--angle",
            "50",
            "--gravity",
            "9.8",
            "--quadratic-drag",
            "0.01",
            "--method",
            method,
            "--json",
        ]));
        assert_eq!(v["model"], "quadratic");
        let t = v["flight_time_s"].as_f64().unwrap();
        assert!(
            ((t - 0.930_488_469_520_949_44) / t).abs() < 1e-10,
            "{method}: {t}"
        );
        let a = v["landing_angle_deg"].as_f64().unwrap();
        assert!(((a - 50.744_251_233_933_128) / a).abs() < 1e-10);
    }
}

/// Reference case 1, linear (λ = 0.1 1/s): t_f = 0.92379241917565963018 s (Lambert W closed form).
#[test]
fn throw_json_linear_matches_reference() {
    let v = json(&cascade(&[
        "throw",
        "--speed",
        "6",
        "--angle",
        "50",
        "--gravity",
        "9.8",
        "--linear-drag",
        "0.1",
        "--json",
    ]));
    assert_eq!(v["model"], "linear");
    let t = v["flight_time_s"].as_f64().unwrap();
    assert!(((t - 0.923_792_419_175_659_63) / t).abs() < 1e-13);
}

/// A beanbag: b = ρ C_d π r² / (2m) = 1.204·0.47·π·0.0325²/0.24 = 7.824e-3 1/m, and
/// Re = ρ v 2r / μ = 1.204·6·0.065/1.81e-5 = 25 943 at 6 m/s.
#[test]
fn throw_json_ball_reports_drag_rate_and_reynolds() {
    let v = json(&cascade(&[
        "throw", "--speed", "6", "--angle", "50", "--ball", "beanbag", "--json",
    ]));
    let b = v["drag_rate_per_m"].as_f64().unwrap();
    assert!((b - 1.204 * 0.47 * std::f64::consts::PI * 0.0325f64.powi(2) / 0.24).abs() < 1e-15);
    let re = v["reynolds_at_launch"].as_f64().unwrap();
    assert!((re - 1.204 * 6.0 * 0.065 / 1.81e-5).abs() < 1e-9);
    assert_eq!(v["model"], "quadratic");
}

#[test]
fn throw_text_names_units() {
    let out = cascade(&["throw", "--speed", "6", "--angle", "50"]);
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    for needle in ["flight time", " s\n", "m/s", "° below the horizontal"] {
        assert!(s.contains(needle), "missing {needle:?} in\n{s}");
    }
}

/// Values the parser accepts as numbers are still validated, with the flag named.
#[test]
fn throw_rejects_bad_values_with_exit_2() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["--speed=-1", "--angle", "50"],
            "--speed must be in [0.000001, 100000] m/s, got -1",
        ),
        (
            &["--speed", "nan", "--angle", "50"],
            "--speed must be in [0.000001, 100000] m/s, got NaN",
        ),
        (
            &["--speed", "6", "--angle", "0"],
            "--angle and --catch-height: a throw at 0° starts level or downward and never rises",
        ),
        (
            &["--speed", "6", "--angle", "90.5"],
            "--angle must be in (-90, 90] degrees, got 90.5",
        ),
        (
            &["--speed", "6", "--angle", "50", "--gravity", "-9.8"],
            "--gravity must be in [0.000001, 10000] m/s², got -9.8",
        ),
        (
            &["--speed", "6", "--angle", "50", "--quadratic-drag=-0.1"],
            "--quadratic-drag must be in [0, 10000] 1/m, got -0.1",
        ),
        (
            &["--speed", "6", "--angle", "50", "--linear-drag", "inf"],
            "--linear-drag must be in [0, 1000000] 1/s, got inf",
        ),
        (
            &[
                "--speed",
                "6",
                "--angle",
                "50",
                "--ball",
                "stage",
                "--drag-coefficient",
                "-1",
            ],
            "--drag-coefficient must be in [0, 100], got -1",
        ),
    ];
    for (args, msg) in cases {
        let mut all = vec!["throw"];
        all.extend_from_slice(args);
        let out = cascade(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(stderr(&out).contains(msg), "{args:?}: {}", stderr(&out));
    }
    // clap's own usage errors (unknown flag, conflicting models) exit 2 as well
    let out = cascade(&[
        "throw",
        "--speed",
        "6",
        "--angle",
        "50",
        "--linear-drag",
        "0.1",
        "--quadratic-drag",
        "0.1",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

/// Batch mode: row order and pass-through columns kept, every row equal to `throw`.
#[test]
fn flights_csv_round_trip() {
    let d = tmpdir("roundtrip");
    let input = d.join("in.csv");
    let output = d.join("out.csv");
    let mut text = String::from("id,speed_m_s,angle_deg,note\n");
    for i in 0..5000 {
        text.push_str(&format!(
            "{i},{},{},\"x, {i}\"\n",
            2.0 + (i % 60) as f64 / 10.0,
            30.0 + (i % 55) as f64
        ));
    }
    std::fs::write(&input, &text).unwrap();
    let out = cascade(&[
        "flights",
        "--input",
        input.to_str().unwrap(),
        "--output",
        output.to_str().unwrap(),
        "--quadratic-drag",
        "0.01",
        "--chunk-rows",
        "700",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut rdr = csv::Reader::from_path(&output).unwrap();
    let h = rdr.headers().unwrap().clone();
    assert_eq!(
        h.iter().collect::<Vec<_>>(),
        [
            "id",
            "speed_m_s",
            "angle_deg",
            "note",
            "flight_time_s",
            "apex_time_s",
            "apex_height_m",
            "range_m",
            "landing_speed_m_s",
            "landing_angle_deg"
        ]
    );
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 5000);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0].parse::<usize>().unwrap(), i);
        assert_eq!(&r[3], format!("x, {i}"));
    }
    // spot-check one row against `cascade throw`
    let r = &rows[1234];
    let v = json(&cascade(&[
        "throw",
        "--speed",
        &r[1],
        "--angle",
        &r[2],
        "--quadratic-drag",
        "0.01",
        "--json",
    ]));
    assert_eq!(
        r[4].parse::<f64>().unwrap(),
        v["flight_time_s"].as_f64().unwrap()
    );
    assert_eq!(
        r[9].parse::<f64>().unwrap(),
        v["landing_angle_deg"].as_f64().unwrap()
    );
}

/// A bad row names its line, field, value and range; the output file is not created.
#[test]
fn flights_bad_rows_leave_no_output() {
    let d = tmpdir("bad");
    let output = d.join("out.csv");
    let cases = [
        (
            "speed_m_s,angle_deg\n3,50\n-1,40\n",
            "line 3, column 1: speed_m_s must be in [0.000001, 100000] m/s, got -1",
        ),
        (
            "speed_m_s,angle_deg\n3,50\n3,91\n",
            "line 3, column 2: angle_deg must be in [0.000001, 90] degrees, got 91",
        ),
        (
            "speed_m_s,angle_deg\n3,50\nabc,40\n",
            "line 3, column 1: speed_m_s must be a number in [0.000001, 100000] m/s, got \"abc\"",
        ),
        (
            "speed_m_s,angle_deg\n3,50\n3,\n",
            "line 3, column 2: angle_deg is empty",
        ),
        (
            "speed_m_s,angle_deg\n3,50\n4\n",
            "line 3: found 1 fields, but the header has 2",
        ),
        ("speed,angle_deg\n3,50\n", "has no column speed_m_s"),
    ];
    for (text, msg) in cases {
        let input = d.join("in.csv");
        std::fs::write(&input, text).unwrap();
        let out = cascade(&[
            "flights",
            "--input",
            input.to_str().unwrap(),
            "--output",
            output.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{text}");
        assert!(stderr(&out).contains(msg), "{text}: {}", stderr(&out));
        assert!(!output.exists(), "partial output left for {text:?}");
        let leftovers: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty(), "temporary file left behind");
    }
}

#[test]
fn flights_stdin_to_stdout() {
    let out = cascade_stdin(
        &[
            "flights",
            "--input",
            "-",
            "--output",
            "-",
            "--gravity",
            "9.8",
        ],
        "speed_m_s,angle_deg\n6,50\n",
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let s = String::from_utf8_lossy(&out.stdout);
    let line = s.lines().nth(1).unwrap();
    let t: f64 = line.split(',').nth(2).unwrap().parse().unwrap();
    assert!((t - 0.938_013_603_819_156_8).abs() < 1e-15);
}

/// `cascade stability` with the paper's Table 1 inputs: t_f = 0.938 s, timing bound 0.20 s,
/// speed bound 1.279 m/s, angle bound 0.254 rad (14.6°), exact angle bounds
/// -12.94°/+18.34° (closed form asin(g(t_f ± Δt)/(2u0)) - θ), not synchronized, 3.84 m/s
/// would synchronize (eq. 8).
#[test]
fn stability_table1_json() {
    let v = json(&cascade(&[
        "stability",
        "--balls",
        "3",
        "--period",
        "0.6",
        "--speed",
        "6",
        "--angle",
        "50",
        "--gravity",
        "9.8",
        "--json",
    ]));
    let f = |p: &str| {
        v.pointer(p)
            .and_then(|x| x.as_f64())
            .unwrap_or_else(|| panic!("no {p}"))
    };
    assert_eq!(format!("{:.3}", f("/flight_time_s")), "0.938");
    assert_eq!(format!("{:.2}", f("/first_order/timing_s")), "0.20");
    assert_eq!(format!("{:.3}", f("/first_order/speed_m_s")), "1.279");
    assert_eq!(format!("{:.3}", f("/first_order/angle_rad")), "0.254");
    assert_eq!(format!("{:.1}", f("/first_order/angle_deg")), "14.6");
    assert_eq!(format!("{:.2}", f("/exact/angle_deg/0")), "-12.94");
    assert_eq!(format!("{:.2}", f("/exact/angle_deg/1")), "18.34");
    assert_eq!(v["synchronized"], false);
    assert_eq!(format!("{:.2}", f("/synchronized_speed_m_s")), "3.84");
    assert!((f("/beat_s") - 0.2).abs() < 1e-15 && (f("/period_s") - 0.6).abs() < 1e-15);
    assert!((f("/required_flight_time_s") - 0.6).abs() < 1e-15);
    let conds = v["conditions"].as_array().unwrap();
    assert_eq!(conds.len(), 6);
    for c in conds {
        for k in ["id", "holds", "value", "limit", "explanation"] {
            assert!(c.get(k).is_some(), "condition without {k}");
        }
    }
    assert!(v["warnings"].as_array().unwrap().len() >= 2);
    let text = String::from_utf8_lossy(
        &cascade(&[
            "stability",
            "--balls",
            "3",
            "--period",
            "0.6",
            "--speed",
            "6",
            "--angle",
            "50",
            "--gravity",
            "9.8",
        ])
        .stdout,
    )
    .into_owned();
    for needle in [
        "0.9380 s",
        "0.200 s",
        "1.279 m/s",
        "0.254 rad = 14.6°",
        "not synchronized",
        "3.838 m/s",
        "-12.94°",
        "+18.34°",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
}

/// `--beat` instead of `--period` gives the same analysis (period = n · beat).
#[test]
fn stability_beat_equals_period_over_n() {
    let a = json(&cascade(&[
        "stability",
        "--balls",
        "3",
        "--period",
        "0.6",
        "--speed",
        "6",
        "--angle",
        "50",
        "--json",
    ]));
    let b = json(&cascade(&[
        "stability",
        "--balls",
        "3",
        "--beat",
        "0.2",
        "--speed",
        "6",
        "--angle",
        "50",
        "--json",
    ]));
    // 0.6/3 and 0.2 differ in the last bit: agreement to 1e-12
    for p in [
        "/exact/speed_m_s/0",
        "/exact/speed_m_s/1",
        "/exact/angle_deg/0",
        "/exact/angle_deg/1",
    ] {
        let (x, y) = (
            a.pointer(p).unwrap().as_f64().unwrap(),
            b.pointer(p).unwrap().as_f64().unwrap(),
        );
        assert!((x - y).abs() < 1e-12 * x.abs(), "{p}: {x} vs {y}");
    }
}

/// `cascade design` reproduces the reference file's drag-corrected launches (case 1,
/// quadratic b = 0.01: u0* = 6.0493173511081176524 m/s at 50°; pair 6.0838818063290878127 m/s
/// at 49.617794400958541583°) when given the ideal flight time and range as targets.
#[test]
fn design_matches_reference_case1() {
    let v = json(&cascade(&[
        "design",
        "--balls",
        "3",
        "--period",
        "0.6",
        "--angle",
        "50",
        "--gravity",
        "9.8",
        "--quadratic-drag",
        "0.01",
        "--flight-time",
        "0.9380136038191567778",
        "--json",
    ]));
    let u = v["corrected"]["speed_m_s"].as_f64().unwrap();
    assert!(((u - 6.049_317_351_108_117_6) / u).abs() < 1e-10);
    assert!(v["corrected"]["residual"].as_f64().unwrap() < 1e-12);
    let v = json(&cascade(&[
        "design",
        "--balls",
        "3",
        "--period",
        "0.6",
        "--gravity",
        "9.8",
        "--quadratic-drag",
        "0.01",
        "--flight-time",
        "0.9380136038191567778",
        "--catch-distance",
        "3.6176611335142336875",
        "--json",
    ]));
    let u = v["corrected"]["speed_m_s"].as_f64().unwrap();
    let a = v["corrected"]["angle_deg"].as_f64().unwrap();
    assert!(((u - 6.083_881_806_329_087_8) / u).abs() < 1e-10);
    assert!(((a - 49.617_794_400_958_541) / a).abs() < 1e-10);
    for k in ["target_flight_time_s", "ideal", "corrected"] {
        assert!(v.get(k).is_some());
    }
    assert!(v["corrected"]["iterations"].as_u64().unwrap() >= 1);
}

#[test]
fn design_and_stability_reject_bad_rhythms() {
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "stability",
                "--balls",
                "0",
                "--period",
                "0.6",
                "--speed",
                "6",
                "--angle",
                "50",
            ],
            "--balls must be a whole number >= 1, got 0",
        ),
        (
            &[
                "stability",
                "--balls",
                "3",
                "--period",
                "0",
                "--speed",
                "6",
                "--angle",
                "50",
            ],
            "--period must be > 0 s and finite, got 0",
        ),
        (
            &[
                "stability",
                "--balls",
                "3",
                "--period",
                "0.6",
                "--dwell",
                "0.7",
                "--speed",
                "6",
                "--angle",
                "50",
            ],
            "--dwell must be in [0, 0.6) s",
        ),
        (
            &[
                "design",
                "--balls",
                "3",
                "--period",
                "0.6",
                "--catch-distance",
                "50",
                "--quadratic-drag",
                "2",
            ],
            "no launch reaches",
        ),
        (
            &[
                "design",
                "--balls",
                "3",
                "--period",
                "0.6",
                "--angle",
                "50",
                "--flight-time",
                "-1",
            ],
            "--flight-time must be > 0 s and finite, got -1",
        ),
        (
            &[
                "schedule", "--balls", "3", "--period", "0.6", "--speed", "6", "--angle", "50",
                "--step", "0",
            ],
            "--step must be > 0 s and finite, got 0",
        ),
    ];
    for (args, msg) in cases {
        let out = cascade(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(stderr(&out).contains(msg), "{args:?}: {}", stderr(&out));
    }
}

/// Schedule: with u0 from eq. (8) (synchronized, no dwell) exactly n balls are aloft
/// between release instants, each throw from hand j mod 2, ball j mod n, and a hand-1
/// throw starts at x = R.
#[test]
fn schedule_rows_follow_eq13() {
    let u0 = (9.8 * 0.9 / (2.0 * 70f64.to_radians().sin())).to_string();
    let out = cascade(&[
        "schedule",
        "--balls",
        "3",
        "--period",
        "0.9",
        "--speed",
        &u0,
        "--angle",
        "70",
        "--gravity",
        "9.8",
        "--cycles",
        "2",
        "--step",
        "0.05",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut rdr = csv::Reader::from_reader(&out.stdout[..]);
    assert_eq!(
        rdr.headers().unwrap().iter().collect::<Vec<_>>(),
        ["t_s", "throw", "cycle", "slot", "hand", "ball", "x_m", "y_m"]
    );
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    let at = |t: f64| {
        rows.iter()
            .filter(|r| (r[0].parse::<f64>().unwrap() - t).abs() < 1e-9)
            .count()
    };
    assert_eq!(at(1.025), 0, "no sample there");
    assert_eq!(at(1.05), 3);
    for r in &rows {
        let j: u64 = r[1].parse().unwrap();
        assert_eq!(r[2].parse::<u64>().unwrap(), j / 3);
        assert_eq!(r[3].parse::<u64>().unwrap(), j % 3);
        assert_eq!(r[4].parse::<u64>().unwrap(), j % 2);
        assert_eq!(r[5].parse::<u64>().unwrap(), j % 3);
    }
    let v = json(&cascade(&[
        "schedule",
        "--balls",
        "3",
        "--period",
        "0.9",
        "--speed",
        &u0,
        "--angle",
        "70",
        "--gravity",
        "9.8",
        "--cycles",
        "1",
        "--step",
        "0.3",
        "--format",
        "json",
    ]));
    let range = v["range_m"].as_f64().unwrap();
    let first_hand1 = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["hand"] == 1)
        .unwrap();
    assert!((first_hand1["x_m"].as_f64().unwrap() - range).abs() < 1e-12);
}

/// The example: a 120 g ball with linear dissipation c = 0.01 kg/s, i.e. λ = c/m,
/// launched at (3.86, 4.6) m/s, stopped at y = 0: the final state equals the linear-drag
/// closed form (`cascade throw --linear-drag`), to 1e-9.
#[test]
fn lagrange_example_matches_linear_drag() {
    let v = json(&cascade(&[
        "lagrange",
        "--coords",
        "x,y",
        "--lagrangian",
        "0.5*m*(x_dot^2 + y_dot^2) - m*g*y",
        "--dissipation",
        "0.5*c*(x_dot^2 + y_dot^2)",
        "--param",
        "m=0.12,g=9.80665,c=0.01",
        "--initial",
        "x=0,y=0,x_dot=3.86,y_dot=4.6",
        "--until",
        "y < 0",
        "--json",
    ]));
    let fin = &v["final"];
    for k in ["t", "x", "y", "x_dot", "y_dot"] {
        assert!(fin[k].is_number(), "final.{k}");
    }
    assert!(v["trajectory"].as_array().unwrap().len() > 10);
    let speed = 3.86f64.hypot(4.6);
    let angle = 4.6f64.atan2(3.86).to_degrees();
    let t = json(&cascade(&[
        "throw",
        "--speed",
        &speed.to_string(),
        "--angle",
        &angle.to_string(),
        "--linear-drag",
        &(0.01 / 0.12).to_string(),
        "--json",
    ]));
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(
            fin["t"].as_f64().unwrap(),
            t["flight_time_s"].as_f64().unwrap()
        ) < 1e-9
    );
    assert!(rel(fin["x"].as_f64().unwrap(), t["range_m"].as_f64().unwrap()) < 1e-9);
    assert!(fin["y"].as_f64().unwrap().abs() < 1e-9);
}

#[test]
fn lagrange_check_and_bad_input() {
    let out = cascade(&["lagrange", "--check"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("all within 1e-12"));
    let base = ["lagrange", "--coords", "x,y"];
    let cases: &[(&[&str], &str)] = &[
        (
            &["--lagrangian", "0.5*(x_dot^2 + z)"],
            "unknown name 'z' at column 16",
        ),
        (
            &["--lagrangian", "0.5*(x_dot^2 + y_dot^2"],
            "unbalanced parenthesis at column 23",
        ),
        (&["--lagrangian", "0.5*x_dot^2 - y"], "mass matrix"),
        (
            &["--lagrangian", "0.5*(x_dot^2 + y_dot^2) - 1/x"],
            "division by zero at column 28",
        ),
        (
            &["--lagrangian", "0.5*(x_dot^2 + y_dot^2)", "--until", "y"],
            "expected a comparison",
        ),
        (
            &[
                "--lagrangian",
                "0.5*(x_dot^2 + y_dot^2)",
                "--param",
                "m=abc",
            ],
            "--param: m must be a number",
        ),
        (
            &[
                "--lagrangian",
                "0.5*(x_dot^2 + y_dot^2)",
                "--initial",
                "w=1",
            ],
            "--initial: w is neither",
        ),
    ];
    for (extra, msg) in cases {
        let mut args: Vec<&str> = base.to_vec();
        args.extend_from_slice(extra);
        let out = cascade(&args);
        assert_eq!(out.status.code(), Some(2), "{extra:?}");
        assert!(stderr(&out).contains(msg), "{extra:?}: {}", stderr(&out));
    }
}

/// `cascade siteswap`: exit 0 valid, 1 invalid (with the reason), 2 unreadable; JSON keys.
#[test]
fn siteswap_exit_codes_and_json() {
    for (p, balls, period) in [
        ("3", 3, 1),
        ("441", 3, 3),
        ("531", 3, 3),
        ("51", 3, 2),
        ("(4,4)", 4, 2),
        ("(4,2x)*", 3, 4),
        ("[43]23", 4, 3),
        ("24[54]", 5, 3),
        ("0", 0, 1),
    ] {
        let out = cascade(&["siteswap", p, "--json"]);
        assert_eq!(out.status.code(), Some(0), "{p}");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["valid"], true, "{p}");
        assert_eq!(v["balls"], balls, "{p}");
        assert_eq!(v["period"], period, "{p}");
        for k in ["ground_state", "prime", "states", "orbits"] {
            assert!(v.get(k).is_some(), "{p}: {k}");
        }
    }
    for (p, why) in [
        ("23", "not a whole number"),
        ("432", "collision"),
        ("(3,3)", "odd throw"),
    ] {
        let out = cascade(&["siteswap", p, "--json"]);
        assert_eq!(out.status.code(), Some(1), "{p}");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["valid"], false);
        assert!(
            v["reason"].as_str().unwrap().contains(why),
            "{p}: {}",
            v["reason"]
        );
    }
    // ("(4,4)3" reads since Juggling Lab's mixed notation: 11/3 is no number of balls)
    for p in ["3)", "[43", "5#", "(4,4", "3p"] {
        let out = cascade(&["siteswap", p]);
        assert_eq!(out.status.code(), Some(2), "{p}");
        assert!(stderr(&out).contains("cannot read the pattern"), "{p}");
    }
}

/// `cascade pattern`: Shannon holds for a uniform pattern, the per-throw table, the
/// collision check (none for 3, a collision for [33]), the trajectory file, bad input.
#[test]
fn pattern_command() {
    let v = json(&cascade(&[
        "pattern",
        "3",
        "--beat",
        "0.25",
        "--dwell-ratio",
        "0.65",
        "--ball",
        "beanbag",
        "--json",
    ]));
    assert_eq!(v["shannon"]["uniform"], true);
    assert_eq!(v["shannon"]["holds"], true);
    let f = v["timing"]["flight_time_uniform_s"].as_f64().unwrap();
    assert!((f - (3.0 * 0.25 - 2.0 * 0.65 * 0.25)).abs() < 1e-15);
    assert_eq!(v["collision"]["touching"], false);
    let throws = v["throws"].as_array().unwrap();
    assert!(throws
        .iter()
        .all(|t| t["residual"].as_f64().unwrap() < 1e-9));
    let v = json(&cascade(&["pattern", "[33]", "--beat", "0.25", "--json"]));
    assert_eq!(v["collision"]["touching"], true);

    let d = tmpdir("pattern");
    let path = d.join("traj.csv");
    let out = cascade(&[
        "pattern",
        "531",
        "--beat",
        "0.25",
        "--dwell",
        "0.1",
        "--trajectory",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("t_s,ball,x_m,y_m,z_m,state\n"));
    assert!(text.contains("in_flight") && text.contains("in_hand"));

    for (args, msg) in [
        (
            vec!["pattern", "441", "--beat", "0.25", "--dwell-ratio", "0.65"],
            "--dwell-ratio must be in [0, 0.498] (so that the lowest throw flies at least 1 ms)",
        ),
        (
            vec!["pattern", "432", "--beat", "0.25"],
            "not a valid pattern",
        ),
        (
            vec!["pattern", "3", "--beat", "0"],
            "--beat must be in [0.001, 10] s",
        ),
        (
            vec!["pattern", "3", "--beat", "0.25", "--dwell-ratio", "1.2"],
            "--dwell-ratio must be in [0, 1)",
        ),
        (
            vec!["pattern", "3(", "--beat", "0.25"],
            "cannot read the pattern",
        ),
    ] {
        let out = cascade(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(stderr(&out).contains(msg), "{args:?}: {}", stderr(&out));
    }
}

/// `--until` is an event located to the integrator's tolerance, and a condition already
/// true at t = 0 (here y < 1 at y = 0) counts only once it has become false and true
/// again: the run stops on the way down through y = 1, at the closed-form time
/// t = (vy + sqrt(vy² - 2g))/g of the ideal ball.
#[test]
fn lagrange_until_waits_for_false_then_true() {
    let v = json(&cascade(&[
        "lagrange",
        "--coords",
        "x,y",
        "--lagrangian",
        "0.5*(x_dot^2 + y_dot^2) - 9.80665*y",
        "--initial",
        "x_dot=1,y_dot=4.6",
        "--until",
        "y < 1",
        "--json",
    ]));
    assert_eq!(v["stopped_by_event"], true);
    let (g, vy) = (9.80665f64, 4.6f64);
    let t_down = (vy + (vy * vy - 2.0 * g).sqrt()) / g;
    let t = v["final"]["t"].as_f64().unwrap();
    assert!((t - t_down).abs() < 1e-10, "{t} vs {t_down}");
    assert!((v["final"]["y"].as_f64().unwrap() - 1.0).abs() < 1e-10);
}
