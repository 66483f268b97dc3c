//! End-to-end tests of `cascade pattern` and `cascade montecarlo` with hands in space
//! (issue 12, item 5): `--catch-height` and `--depth-offset` (one value mirrored or one
//! per hand) reach the plans and the Monte Carlo's parameters, `--trajectory` writes
//! x, y, z, `--sigma-azimuth` is a noise level (and a sweep), shards of a 3D run merge,
//! and bad input exits 2 naming the flag, the value and the range.

mod common;
use common::{cascade, json, stderr, stdout, tmpdir};

const G: f64 = 9.80665;

/// `--depth-offset 0.05` puts hand 0 at z = -0.05 and hand 1 at +0.05, `0.02,-0.04` each
/// hand's own; `--catch-height -0.1` lowers the catch points. Without air the 3 of hand 0
/// (flight 3·0.25 - 0.325 = 0.425 s) is aimed at v = Δ/T + (0, gT/2, 0), to 1e-12.
#[test]
fn pattern_hands_in_space() {
    let v = json(&cascade(&[
        "pattern",
        "3",
        "--beat",
        "0.25",
        "--dwell-ratio",
        "0.65",
        "--depth-offset",
        "0.05",
        "--catch-height",
        "-0.1",
        "--json",
    ]));
    let h = &v["hands"];
    assert_eq!(h["depth_offset_m"], serde_json::json!([-0.05, 0.05]));
    assert_eq!(h["catch_height_m"], -0.1);
    assert_eq!(
        h["hands"][0]["throw_m"],
        serde_json::json!([-0.15, 0.0, -0.05])
    );
    assert_eq!(
        h["hands"][1]["catch_m"],
        serde_json::json!([0.25, -0.1, 0.05])
    );
    let p = &v["throws"][0];
    assert_eq!(p["from_m"], serde_json::json!([-0.15, 0.0, -0.05]));
    assert_eq!(p["to_m"], serde_json::json!([0.25, -0.1, 0.05]));
    let t = 0.75 - 2.0 * 0.65 * 0.25;
    let want = [0.4 / t, -0.1 / t + 0.5 * G * t, 0.1 / t];
    let got: Vec<f64> = p["launch_velocity_m_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for k in 0..3 {
        assert!((got[k] - want[k]).abs() < 1e-12, "{got:?} vs {want:?}");
    }
    // azimuth atan2(0.1, 0.4), the distance horizontal
    let az = p["azimuth_deg"].as_f64().unwrap();
    assert!((az - 0.1f64.atan2(0.4).to_degrees()).abs() < 1e-12);
    assert!((p["distance_m"].as_f64().unwrap() - 0.4f64.hypot(0.1)).abs() < 1e-15);
    assert!(v["collision"]["closest"]["z_m"].is_f64());

    let v = json(&cascade(&[
        "pattern",
        "3",
        "--beat",
        "0.25",
        "--depth-offset",
        "0.02,-0.04",
        "--json",
    ]));
    assert_eq!(
        v["hands"]["depth_offset_m"],
        serde_json::json!([0.02, -0.04])
    );
    // the text names the 3D settings and adds the azimuth column
    let out = cascade(&[
        "pattern",
        "3",
        "--beat",
        "0.25",
        "--depth-offset",
        "0.02,-0.04",
        "--catch-height",
        "0.05",
    ]);
    let text = stdout(&out);
    assert!(
        text.contains(", 0.05 m above the throws, hands at depths 0.02 m and -0.04 m;"),
        "{text}"
    );
    assert!(
        text.contains("azimuth °") && text.contains(", z = "),
        "{text}"
    );
}

/// `--trajectory` writes t_s, ball, x_m, y_m, z_m, state; every ball in flight or in a
/// hand stays between the hands' depths (a path from one to the other is straight in
/// depth), and at t = 0 a ball leaves hand 0's throw point.
#[test]
fn trajectory_has_depth() {
    let d = tmpdir("space-trajectory");
    let path = d.join("t.csv");
    let out = cascade(&[
        "pattern",
        "531",
        "--beat",
        "0.25",
        "--dwell",
        "0.1",
        "--depth-offset",
        "0.05",
        "--trajectory",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,ball,x_m,y_m,z_m,state"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().all(|r| r.len() == 6));
    // within the hands' depths ±0.05 m, to the rounding of z = vz·t at the catch
    assert!(rows
        .iter()
        .all(|r| r[4].parse::<f64>().unwrap().abs() <= 0.05 + 1e-15));
    assert!(rows
        .iter()
        .any(|r| r[0] == "0.0" && r[2] == "-0.15" && r[3] == "0.0" && r[4] == "-0.05"));
}

/// `--sigma-azimuth` and the hand flags reach the run's parameters (and a planar run's
/// JSON has none of them); the text shows σ_φ; the shards of a 3D run merge into the
/// whole run's bytes; `--sweep sigma-azimuth` runs.
#[test]
fn montecarlo_in_space() {
    let base = [
        "montecarlo",
        "--pattern",
        "3",
        "--beat",
        "0.25",
        "--dwell-ratio",
        "0.65",
        "--ball-radius",
        "0.02",
        "--sigma-time",
        "0.02",
        "--sigma-speed",
        "0.02",
        "--trials",
        "60",
        "--throws",
        "100",
        "--quiet",
    ];
    let with = |extra: &[&str]| -> Vec<String> {
        base.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    let run = |args: Vec<String>| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        cascade(&a)
    };
    let space = [
        "--depth-offset",
        "0.05",
        "--catch-height",
        "-0.05",
        "--sigma-azimuth",
        "1",
    ];
    let v = json(&run(with(&[&space[..], &["--json"]].concat())));
    let p = &v["parameters"];
    assert_eq!(p["sigma_azimuth_deg"], 1.0);
    assert_eq!(p["depth_offset_m"], serde_json::json!([-0.05, 0.05]));
    assert_eq!(p["catch_height_m"], -0.05);
    let flat = json(&run(with(&["--json"])));
    for k in ["sigma_azimuth_deg", "depth_offset_m", "catch_height_m"] {
        assert!(flat["parameters"].get(k).is_none(), "{k}");
    }
    let text = stdout(&run(with(&space)));
    assert!(
        text.contains("σ_θ = 0.0°, σ_φ = 1.0°, \"gaussian\""),
        "{text}"
    );

    let d = tmpdir("space-shards");
    let mut files = Vec::new();
    for i in 0..2 {
        let f = d.join(format!("s{i}.json"));
        let spec = format!("{i}/2");
        let out = run(with(
            &[
                &space[..],
                &["--shard", &spec, "--output", f.to_str().unwrap()],
            ]
            .concat(),
        ));
        assert!(out.status.success(), "{}", stderr(&out));
        files.push(f);
    }
    let merged = cascade(&[
        "merge",
        files[0].to_str().unwrap(),
        files[1].to_str().unwrap(),
        "--json",
    ]);
    let whole = run(with(&[&space[..], &["--json"]].concat()));
    assert_eq!(stdout(&merged), stdout(&whole));

    let sweep = json(&run(with(
        &[
            &space[..],
            &["--sweep", "sigma-azimuth", "--values", "0,3", "--json"],
        ]
        .concat(),
    )));
    assert_eq!(sweep["sweep"]["parameter"], "sigma_azimuth_deg");
    assert_eq!(sweep["parameters"]["sigma_azimuth_deg"], "swept");
    assert_eq!(sweep["sweep"]["points"].as_array().unwrap().len(), 2);
}

/// Bad input exits 2 with the flag, the value and the range (or why).
#[test]
fn bad_space_flags_are_named() {
    let pattern = ["pattern", "3", "--beat", "0.25"];
    let mc = ["montecarlo", "--pattern", "3", "--beat", "0.25", "--quiet"];
    for (head, extra, msg) in [
        (
            &pattern[..],
            &["--depth-offset", "11"][..],
            "--depth-offset must be in [-10, 10] m, got 11",
        ),
        (
            &pattern[..],
            &["--depth-offset", "0.1,-10.5"][..],
            "--depth-offset must be in [-10, 10] m, got -10.5",
        ),
        (
            &pattern[..],
            &["--catch-height", "nan"][..],
            "--catch-height must be in [-1000000, 1000000] m, got NaN",
        ),
        (
            &pattern[..],
            &["--depth-offset", "1,2,3"][..],
            "--depth-offset",
        ),
        (
            &mc[..],
            &["--sigma-azimuth", "-1"][..],
            "--sigma-azimuth must be in [0, 360] degrees, got -1",
        ),
        (
            &mc[..],
            &["--depth-offset", "-inf"][..],
            "--depth-offset must be in [-10, 10] m, got -inf",
        ),
        (
            &mc[..],
            &["--sweep", "sigma-azimuth", "--values", "1,400"][..],
            "--values must be in [0, 360] degrees, got 400",
        ),
        // a catch 1000 km up in 0.75 s needs 1.3e6 m/s, beyond the launch speeds
        (
            &pattern[..],
            &["--catch-height", "1e6"][..],
            "throw 3 from hand 0: cannot aim from (-0.15, 0, 0) m to (0.25, 1000000, 0) m in 0.75 s: it needs a launch speed of 1333337 m/s, and a launch speed must be in [0.000001, 100000] m/s",
        ),
    ] {
        let args = [head, extra].concat();
        let out = cascade(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(msg), "{args:?}: {}", stderr(&out));
    }
}
