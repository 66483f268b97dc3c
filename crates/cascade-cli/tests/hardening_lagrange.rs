//! End-to-end: issue 11's items for `cascade lagrange`, on the real binary. Deep or long
//! expressions exit 2 with the column and the limit (item 1); a huge integer power gives
//! the closed-form motion (item 2); non-finite constants and values are named, not called
//! a singular mass matrix, and messages show only a window of the source (item 12); the
//! last sample at --t-end is always written (item 13).

use std::process::Output;

mod common;
use common::{cascade, stderr, stdout};

fn lagrange(l: &str, extra: &[&str]) -> Output {
    let mut args = vec!["lagrange", "--coords", "x", "--lagrangian", l];
    args.extend_from_slice(extra);
    cascade(&args)
}

/// Exit 2, a message naming the flag, the limit and the column, and at most a short
/// window of the source echoed (every line of stderr under 300 bytes).
fn refused(out: &Output, column: usize, limit: &str) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{}", &err[..err.len().min(400)]);
    assert!(err.starts_with("error: --lagrangian: "), "{err}");
    assert!(err.contains(limit), "{err}");
    assert!(err.contains(&format!("at column {column}\n")), "{err}");
    assert!(err.lines().all(|l| l.len() < 300), "{err}");
    assert!(out.stdout.is_empty());
}

/// Item 1: the audit's inputs (8,000 parentheses, a flat sum of 12,000 terms, 100,000
/// signs, 60,000 `x^`, 20,000 `sqrt(`) and the same shapes just above the limits inside
/// the length limit (256 parentheses, calls and powers open at once; trees 1000 levels
/// deep) exit 2 with the column; at the limit a sum and a chain of signs run (exit 0,
/// the closed-form answer).
#[test]
fn item1_deep_and_long_expressions_are_refused_with_the_column() {
    let depth = "is deeper than the limit of 1000 levels";
    let nesting = "more than 256 parentheses, function calls and powers open";
    let length = "longer than the limit of 65536";
    let parens = format!("{}x_dot{}", "(".repeat(8000), ")".repeat(8000));
    refused(&lagrange(&parens, &[]), 257, nesting);
    let sum = vec!["x_dot^2"; 12_000].join("+");
    refused(&lagrange(&sum, &[]), 65537, length);
    refused(
        &lagrange(&format!("{}x_dot", "-".repeat(100_000)), &[]),
        65537,
        length,
    );
    refused(
        &lagrange(&format!("{}x_dot", "x^".repeat(60_000)), &[]),
        65537,
        length,
    );
    let sqrts = format!("{}x_dot{}", "sqrt(".repeat(20_000), ")".repeat(20_000));
    refused(&lagrange(&sqrts, &[]), 65537, length);
    // within the length limit, one level too deep: the column where it crossed
    let sum = vec!["x_dot^2"; 1000].join("+");
    refused(&lagrange(&sum, &[]), 8 * 999, depth);
    refused(
        &lagrange(&format!("{}x_dot^2", "-".repeat(1000)), &[]),
        2,
        depth,
    );
    refused(
        &lagrange(&format!("{}x_dot", "x^".repeat(1000)), &[]),
        514,
        nesting,
    );
    let sqrts = format!("{}x_dot{}", "sqrt(".repeat(1000), ")".repeat(1000));
    refused(&lagrange(&sqrts, &[]), 1281, nesting);
    // --until and --dissipation go through the same parser
    let out = lagrange(
        "0.5*x_dot^2",
        &["--until", &format!("{}x < 0", "(".repeat(5000))],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).starts_with("error: --until: ") && stderr(&out).contains(nesting));
    // at the limit: a flat sum of 998 terms of 3 levels (1000 levels) is
    // L = 998 x_dot^2/2, free motion: x = x_dot(0) t exactly
    let sum = vec!["0.5*x_dot^2"; 998].join("+");
    let out = lagrange(&sum, &["--initial", "x_dot=2", "--t-end", "0.5", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let x = v["final"]["x"].as_f64().unwrap();
    assert!((x - 1.0).abs() < 1e-12, "{x}");
    // at the limit with signs: an even number of minus signs is the identity
    let out = lagrange(
        &format!("{}x_dot^2", "-".repeat(998)),
        &["--initial", "x_dot=2", "--t-end", "0.5"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout(&out).contains("x = 1.0"), "{}", stdout(&out));
}

/// Item 2: L = x_dot^n/(n(n-1)) + F x with n = 46342 (n(n-1) beyond i32) has
/// M = x_dot^(n-2), so x_dot^(n-2) ẍ = F and, from x_dot(0) = 1,
/// x_dot(t) = (1 + F(n-1)t)^(1/(n-1)) and x(t) = ((1 + a t)^(1/m+1) - 1)/(a(1/m+1)) with
/// m = n - 1, a = F m. Before the fix the release binary accelerated the wrong way. The
/// motion is mildly stiff (∂ẍ/∂x_dot = -(n-2)F ≈ -4.6 /s), so 1e-9 relative is the
/// integrator's margin.
#[test]
fn item2_huge_integer_power_follows_the_closed_form() {
    for n in [46342.0f64, 46343.0, 1_000_000.0] {
        let f = 1e-4 * 46342.0 / n;
        let l = format!("x_dot^{n}/({n}*{}) + {f:e}*x", n - 1.0);
        let out = lagrange(&l, &["--initial", "x_dot=1", "--t-end", "1", "--json"]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
        let (x, xd) = (
            v["final"]["x"].as_f64().unwrap(),
            v["final"]["x_dot"].as_f64().unwrap(),
        );
        let m = n - 1.0;
        let a = f * m;
        let want_xd = (1.0 + a).powf(1.0 / m);
        let want_x = ((1.0 + a).powf(1.0 / m + 1.0) - 1.0) / (a * (1.0 / m + 1.0));
        assert!(xd > 1.0, "n = {n}: the velocity must grow, got {xd}");
        assert!(
            (xd - want_xd).abs() < 1e-9 * want_xd,
            "n = {n}: {xd} vs {want_xd}"
        );
        assert!(
            (x - want_x).abs() < 1e-9 * want_x,
            "n = {n}: {x} vs {want_x}"
        );
    }
}

/// Item 12: `1e999` is refused at parse with its column; `exp(1000)` at the state is
/// named as a non-finite value with its column, time and state; a derivative that does
/// not exist is named; none says "singular"; a long source is echoed as a window.
#[test]
fn item12_non_finite_values_are_named_not_singular() {
    let out = lagrange("0.5*x_dot^2 + 1e999", &[]);
    refused(
        &out,
        15,
        "number '1e999' is not finite in f64 (magnitudes up to 1.797",
    );
    assert!(
        stderr(&out).contains("\n  0.5*x_dot^2 + 1e999\n                ^"),
        "{}",
        stderr(&out)
    );
    let out = lagrange("0.5*x_dot^2 + exp(1000)", &[]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        stderr(&out),
        "error: evaluation failed: in the Lagrangian: exp is not finite (inf) at column 15, \
         at t = 0 s (x = 0, x_dot = 0)\n"
    );
    // finite at the start, overflowing later: the time and state where it happened
    // (the potential -1e-300 e^x pushes x past ln(f64::MAX) = 709.78 near t = 7 s)
    let out = lagrange(
        "0.5*x_dot^2 + 1e-300*exp(x)",
        &["--initial", "x_dot=100", "--t-end", "10"],
    );
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("exp is not finite (inf) at column 22, at t = 7.0"),
        "{err}"
    );
    assert!(err.contains("(x = 709.7"), "{err}");
    assert!(!err.contains("singular"), "{err}");
    // no derivative at rest: sqrt(x_dot^2) = |x_dot|
    let out = lagrange("x_dot^2 + sqrt(x_dot^2)", &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("is not finite") && err.contains("at t = 0 s (x = 0, x_dot = 0)"),
        "{err}"
    );
    assert!(!err.contains("singular"), "{err}");
    // a 60,000-character source with an error at its end: the window, not the source
    let long = format!("{}x_dot^2 + $", "x_dot^2 + ".repeat(6000));
    let out = lagrange(&long, &[]);
    refused(&out, 60_011, "unexpected character '$'");
    assert!(stderr(&out).len() < 400, "{}", stderr(&out));
    assert!(stderr(&out).contains("…x_dot^2 + "), "{}", stderr(&out));
    // a long name or number in the message is cut too
    let out = lagrange(&format!("x_dot^2 + {}", "z".repeat(50_000)), &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).len() < 600, "{}", &stderr(&out)[..600]);
    let out = lagrange(
        "x_dot^2",
        &["--param", &format!("k={}", "9".repeat(50_000))],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).len() < 300, "{}", &stderr(&out)[..300]);
}

/// Item 13: free motion x = 2t, --t-end 0.05: the last sample is at 0.05 in text, CSV and
/// JSON, for a step that divides it (0.01) and one that does not (0.02, 0.03).
#[test]
fn item13_the_last_sample_at_t_end_is_written() {
    for (step, count) in [("0.01", 6usize), ("0.02", 4), ("0.03", 3)] {
        let base = ["--initial", "x_dot=2", "--t-end", "0.05", "--step", step];
        let csv = lagrange("0.5*x_dot^2", &[&base[..], &["--format", "csv"]].concat());
        assert_eq!(csv.status.code(), Some(0), "{}", stderr(&csv));
        let text = stdout(&csv);
        let rows: Vec<&str> = text.lines().skip(1).collect();
        assert_eq!(rows.len(), count, "{step}: {text}");
        let last: Vec<f64> = rows[count - 1]
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(last[0], 0.05, "{step}: {text}");
        assert!((last[1] - 0.1).abs() < 1e-12 && last.iter().all(|v| v.is_finite()));
        // every row once, in order
        let ts: Vec<f64> = rows
            .iter()
            .map(|r| r.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert!(ts.windows(2).all(|w| w[0] < w[1]), "{ts:?}");

        let json = lagrange("0.5*x_dot^2", &[&base[..], &["--json"]].concat());
        assert_eq!(json.status.code(), Some(0));
        let v: serde_json::Value = serde_json::from_str(&stdout(&json)).unwrap();
        let tr = v["trajectory"].as_array().unwrap();
        assert_eq!(tr.len(), count);
        assert_eq!(tr[count - 1], v["final"]);
        assert_eq!(v["final"]["t"].as_f64(), Some(0.05));

        let txt = lagrange("0.5*x_dot^2", &base);
        assert_eq!(txt.status.code(), Some(0));
        assert!(
            stdout(&txt).starts_with(&format!(
                "reached --t-end at t = 0.05 s after {count} samples"
            )),
            "{}",
            stdout(&txt)
        );
    }
}

/// Bounded memory (the "every count bounded"): a run whose trajectory would keep
/// more than 2·10⁷ numbers is refused at once, naming both flags and the limit, whatever
/// the number of coordinates: 1e6 s at 0.01 s is 10⁸ + 2 samples of 3 numbers.
#[test]
fn a_trajectory_too_long_to_keep_is_refused() {
    let out = lagrange(
        "0.5*x_dot^2",
        &["--t-end", "1000000", "--step", "0.01", "--format", "csv"],
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--t-end 1000000.0 / --step 0.01 asks for 100000002 samples"),
        "{err}"
    );
    assert!(err.contains("at most 20000000 are kept"), "{err}");
    assert!(out.stdout.is_empty());
}
