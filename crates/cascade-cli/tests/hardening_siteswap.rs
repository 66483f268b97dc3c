//! Issue 11, the siteswap and pattern items, end to end through the real binary: exit
//! codes, messages that name the flag (or position) and the range, finite results.

mod common;
use common::{cascade, json, stderr};

/// Every number in a JSON document is finite (serde_json writes NaN and inf as null, so
/// a null where a number belongs is caught by the callers' field checks too).
fn all_finite(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        serde_json::Value::Array(a) => a.iter().all(all_finite),
        serde_json::Value::Object(o) => o.values().all(all_finite),
        _ => true,
    }
}

/// Exit 2, and stderr has every one of `words`, is one line, and is short.
fn refused(args: &[&str], words: &[&str]) -> String {
    let out = cascade(args);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {e}");
    for w in words {
        assert!(e.contains(w), "{args:?}: '{w}' not in: {e}");
    }
    assert!(e.len() < 400, "{args:?}: {} bytes: {e}", e.len());
    e
}

/// Item 4: 36 or more balls in one slot are written {36}, exactly, never as garbage.
/// One beat of 169 threes (a u8 overflowed at 169) lands 169 balls on each of the next
/// three beats; 40 z's land 40 on each of the next 35.
#[test]
fn item04_state_counts_of_36_and_more() {
    let p = format!("[{}]", "3".repeat(169));
    let v = json(&cascade(&["siteswap", &p, "--json"]));
    assert_eq!(v["balls"], 169 * 3);
    assert_eq!(v["states"][0], "{169}{169}{169}");
    let p = format!("[{}]", "z".repeat(40));
    let out = cascade(&["siteswap", &p]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    let states = text.lines().find(|l| l.starts_with("states")).unwrap();
    assert_eq!(
        states.split_whitespace().nth(1),
        Some("{40}".repeat(35).as_str())
    );
    // 35 is still the one character z
    let v = json(&cascade(&[
        "siteswap",
        &format!("[{}]", "1".repeat(35)),
        "--json",
    ]));
    assert_eq!(v["states"][0], "z");
    // the notation is said in --help
    for cmd in ["siteswap", "pattern"] {
        let help = String::from_utf8(cascade(&[cmd, "--help"]).stdout).unwrap();
        assert!(
            help.contains("{36}") && help.contains("20000 characters"),
            "{help}"
        );
    }
}

/// Item 10: a long siteswap is analysed fast, a pattern over the limit is refused with
/// the limit and the position, and the message quotes a window, not 100 000 characters.
#[test]
fn item10_long_siteswaps_are_fast_or_refused() {
    let p = "9".repeat(20_000);
    let t = std::time::Instant::now();
    let v = json(&cascade(&["siteswap", &p, "--json"]));
    // the quadratic analysis took 3.4 s here; near-linear it takes a few hundredths
    assert!(t.elapsed().as_secs_f64() < 2.0, "{:?}", t.elapsed());
    assert_eq!(
        (v["balls"].as_u64(), v["period"].as_u64()),
        (Some(9), Some(20_000))
    );
    assert_eq!(v["minimal_period"], 1);
    let p = "9".repeat(100_000);
    let t = std::time::Instant::now();
    let e = refused(
        &["siteswap", &p],
        &[
            "longer than 20000 characters",
            "at position 20001",
            "(100000 characters)",
        ],
    );
    assert!(t.elapsed().as_secs_f64() < 2.0, "{:?}: {e}", t.elapsed());
    // pattern: the collision check is bounded, and --periods says its range
    refused(
        &["pattern", "3", "--beat", "0.25", "--periods", "1e5"],
        &[
            "--periods must be in (0, 8333.",
            "collision check",
            "got 100000",
        ],
    );
    let p = "b97531".repeat(3333);
    let t = std::time::Instant::now();
    refused(
        &["pattern", &p, "--beat", "0.25"],
        &["--periods must be in (0, 0.4"],
    );
    let out = cascade(&[
        "pattern",
        &p,
        "--beat",
        "0.25",
        "--periods",
        "0.4",
        "--json",
    ]);
    let v = json(&out);
    assert!(all_finite(&v));
    assert_eq!(v["analysis"]["balls"], 6);
    assert!(t.elapsed().as_secs_f64() < 5.0, "{:?}", t.elapsed());
}

/// Item 3 (pattern): extreme accepted values give finite results, or the flag is refused
/// with its range.
#[test]
fn item03_pattern_results_are_finite_or_refused() {
    refused(
        &["pattern", "3", "--beat", "0.25", "--gravity", "1e308"],
        &["--gravity must be in [0.000001, 10000] m/s², got 1e308"],
    );
    refused(
        &["pattern", "3", "--beat", "1e308"],
        &["--beat must be in [0.001, 10] s"],
    );
    refused(
        &[
            "pattern",
            "3",
            "--beat",
            "0.25",
            "--hand-separation",
            "1e308",
        ],
        &["--hand-separation must be in [0, 10] m"],
    );
    refused(
        &["pattern", "3", "--beat", "0.25", "--catch-offset", "1e300"],
        &["--catch-offset must be in [0, 10] m"],
    );
    // a dwell that leaves the 1 less than 1 ms of flight: 1·0.25 - 0.001 = 0.249 s
    refused(
        &["pattern", "1", "--beat", "0.25", "--dwell", "0.2499999"],
        &["--dwell must be in [0, 0.249] s", "at least 1 ms"],
    );
    // the extremes that are accepted fly finite launches
    for args in [
        &["pattern", "z", "--beat", "10", "--gravity", "500", "--json"][..],
        &[
            "pattern",
            "1",
            "--beat",
            "0.001",
            "--hand-separation",
            "10",
            "--catch-offset",
            "10",
            "--json",
        ],
        &[
            "pattern", "1", "--beat", "0.25", "--dwell", "0.249", "--json",
        ],
        &["pattern", "531", "--beat", "0.001", "--json"],
    ] {
        let v = json(&cascade(args));
        assert!(all_finite(&v), "{args:?}");
        let t = &v["throws"][0];
        for k in ["speed_m_s", "apex_height_m", "angle_deg", "ideal_speed_m_s"] {
            assert!(
                t[k].as_f64().is_some_and(f64::is_finite),
                "{args:?}: {k} = {}",
                t[k]
            );
        }
    }
    // z (35 beats of 10 s, 350 s of flight) under 500 m/s²: without drag the apex is
    // g·T²/8 = 500 · 350² / 8 = 7.65625e6 m (a vertical speed gT/2 = 87.5 km/s)
    let v = json(&cascade(&[
        "pattern",
        "z",
        "--beat",
        "10",
        "--gravity",
        "500",
        "--json",
    ]));
    let apex = v["throws"][0]["apex_height_m"].as_f64().unwrap();
    assert!((apex / 7.65625e6 - 1.0).abs() < 1e-9, "{apex}");
    // under 1e4 m/s² the same throw needs gT/2 = 1.75e6 m/s, beyond the launch speeds
    // the models take (1e5 m/s): refused, naming the flags that set the flight
    refused(
        &["pattern", "z", "--beat", "10", "--gravity", "1e4"],
        &[
            "launch speed must be in [0.000001, 100000] m/s, got 1750000",
            "--beat",
        ],
    );
}

/// Item 12 (pattern): errors name the flag and its range, not an internal quantity, and
/// never echo a huge siteswap.
#[test]
fn item12_pattern_errors_name_the_flag() {
    let e = refused(
        &["pattern", "3", "--beat", "1e-320"],
        &["--beat must be in [0.001, 10] s"],
    );
    assert!(!e.contains("horizontal launch velocity"), "{e}");
    // the 1 of 531 with dwell ratio 0.65 flies 0.25 - 0.325 < 0 s: the ratio, as given
    refused(
        &["pattern", "531", "--beat", "0.25", "--dwell-ratio", "0.65"],
        &["--dwell-ratio must be in [0, 0.498]", "got 0.65"],
    );
    // a launch the drag model cannot find names the flags its flight comes from
    refused(
        &["pattern", "z", "--beat", "10", "--ball", "beanbag"],
        &[
            "throw 35 from hand 0",
            "350 s",
            "--beat 10 s",
            "--hand-separation",
            "--catch-offset",
        ],
    );
    // a huge invalid or unreadable pattern is quoted as a window with its position
    let mut p = "5".repeat(19_000);
    p.replace_range(12_344..12_345, "#");
    refused(
        &["pattern", &p, "--beat", "0.25"],
        &[
            "unknown character '#'",
            "at position 12345",
            "(19000 characters)",
            "5#5",
        ],
    );
    let p = format!("5551{}", "3".repeat(10_000));
    refused(
        &["pattern", &p, "--beat", "0.25"],
        &["is not a valid pattern", "'5551333", "(10004 characters)"],
    );
    // siteswap: an invalid pattern exits 1 with the reason; a huge multiplex collision
    // lists 6 throws and how many more
    let p = format!("[{}]21", "u".repeat(5000));
    let out = cascade(&["siteswap", &p]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8(out.stdout).unwrap();
    let reason = text.lines().find(|l| l.starts_with("invalid")).unwrap();
    assert!(
        reason.contains("and 4996 more land together on beat 0"),
        "{reason}"
    );
    assert!(reason.len() < 300, "{reason}");
}
