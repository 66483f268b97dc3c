//! `cascade robot`, `cascade export` and `cascade import` through the real binary (issue
//! 17): the table's columns in CSV and JSON, the files written and read back, and bad
//! input with exit code 2, a message naming the flag and its range, and no file left.

mod common;
use common::{cascade, json, stderr, stdout, tmpdir};

const REQUIRED: [&str; 22] = [
    "throw",
    "ball",
    "hand",
    "release_time_s",
    "release_x_m",
    "release_y_m",
    "release_z_m",
    "launch_vx_m_s",
    "launch_vy_m_s",
    "launch_vz_m_s",
    "flight_time_s",
    "apex_height_m",
    "catch_time_s",
    "catch_x_m",
    "catch_y_m",
    "catch_z_m",
    "catch_vx_m_s",
    "catch_vy_m_s",
    "catch_vz_m_s",
    "timing_margin_s",
    "speed_margin_m_s",
    "direction_margin_deg",
];

/// The CSV has the columns and one row per throw over the cycles (531: 6
/// throws per hand period of 6 beats); the JSON has the same names as keys, the same
/// numbers, and the units of every column; --output writes the same bytes as stdout.
#[test]
fn the_table_has_the_columns_in_csv_and_json() {
    let args = [
        "robot",
        "531",
        "--beat",
        "0.25",
        "--dwell-ratio",
        "0.3",
        "--cycles",
        "3",
        "--quadratic-drag",
        "0.0078",
    ];
    let out = cascade(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let csv = stdout(&out);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for c in REQUIRED {
        assert!(header.contains(&c), "no column {c}");
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 18);
    let mut jargs = args.to_vec();
    jargs.extend(["--format", "json"]);
    let j = json(&cascade(&jargs));
    let jrows = j["rows"].as_array().unwrap();
    assert_eq!(jrows.len(), 18);
    for (row, jrow) in rows.iter().zip(jrows) {
        for (name, cell) in header.iter().zip(row) {
            let v = &jrow[*name];
            match cell.parse::<f64>() {
                // a label such as "5" is text in JSON
                _ if v.is_string() => assert_eq!(v.as_str(), Some(*cell), "{name}"),
                // (serde_json's reader, without float_roundtrip, may round the last bit)
                Ok(x) => assert!((v.as_f64().unwrap() - x).abs() <= 4e-16 * x.abs(), "{name}"),
                Err(_) if cell.is_empty() => assert!(v.is_null(), "{name}"),
                Err(_) => assert_eq!(v.as_str(), Some(*cell), "{name}"),
            }
        }
    }
    assert_eq!(j["units"]["timing_margin_s"], "s");
    assert_eq!(j["balls"], 3);
    let dir = tmpdir("robot-out");
    let file = dir.join("t.csv");
    let mut fargs = args.to_vec();
    let f = file.to_str().unwrap().to_string();
    fargs.extend(["--output", &f]);
    assert_eq!(cascade(&fargs).status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), csv);
}

/// Bad input exits 2 with a message that names the flag and what is allowed, and leaves
/// no output file behind.
#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tmpdir("robot-bad");
    let out_file = dir.join("out.txt");
    let o = out_file.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &["robot", "3", "--beat", "0.25", "--reach", "0"],
            "--reach must be > 0",
        ),
        (
            &["robot", "3", "--beat", "0.25", "--cycles", "2.5"],
            "--cycles must be",
        ),
        (
            &["robot", "3", "--beat", "0.25", "--cycles", "0"],
            "--cycles must be",
        ),
        (&["robot", "3B", "--beat", "0.25"], "bounced throws"),
        (&["robot", "54", "--beat", "0.25"], "54"),
        (&["robot", "3", "--beat", "-1"], "--beat"),
        (
            &[
                "export", "3", "--beat", "0.25", "--dwell", "0", "--format", "jml",
            ],
            "0.001 s",
        ),
        (&["export", "3", "--beat", "0.25", "--format", "xml"], "xml"),
        (
            &["export", "(4,3)", "--beat", "0.25", "--format", "jif"],
            "(4,3)",
        ),
    ];
    for (args, want) in cases {
        let mut a = args.to_vec();
        a.extend(["--output", o]);
        let out = cascade(&a);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(want), "{args:?}: {}", stderr(&out));
        assert!(!out_file.exists(), "{args:?} left a file");
    }
    // import: a missing file, and a broken one
    let out = cascade(&["import", dir.join("none.jml").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("cannot read"), "{}", stderr(&out));
    let bad = dir.join("bad.jif");
    std::fs::write(&bad, "{\"throws\": [1,]}").unwrap();
    let out = cascade(&["import", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("not a JIF file"), "{}", stderr(&out));
}

/// export writes the file whole, import reads it back: the JML of 531 has 6 throws in a
/// period of 1.5 s (6 beats of 0.25 s), the JIF of a passing pattern its 2 jugglers.
#[test]
fn export_and_import_round_trip_through_files() {
    let dir = tmpdir("export");
    for (pattern, format, throws, jugglers) in [
        ("531", "jml", 6, 1),
        ("531", "jif", 6, 1),
        ("<3p|3p>", "jml", 4, 2),
        ("<3p|3p>", "jif", 4, 2),
    ] {
        let file = dir.join(format!("p.{format}"));
        let f = file.to_str().unwrap();
        let out = cascade(&[
            "export", pattern, "--beat", "0.25", "--format", format, "--output", f,
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let text = std::fs::read_to_string(&file).unwrap();
        if format == "jml" {
            assert!(text
                .starts_with("<?xml version=\"1.0\"?>\n<!DOCTYPE jml SYSTEM \"file://jml.dtd\">"));
            assert!(text.contains("drag-free arcs"));
        } else {
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            assert!(v["timeStretchFactor"].as_f64().unwrap() > 0.0);
        }
        let back = json(&cascade(&["import", f, "--json"]));
        assert_eq!(back["format"], format);
        assert_eq!(
            back["throws"].as_array().unwrap().len(),
            throws,
            "{pattern} {format}"
        );
        assert_eq!(back["jugglers"], jugglers);
        assert!(
            (back["period_s"].as_f64().unwrap() - 0.25 * if pattern == "531" { 6.0 } else { 2.0 })
                .abs()
                < 1e-12
        );
    }
}
