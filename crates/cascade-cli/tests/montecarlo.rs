//! End-to-end tests of `cascade montecarlo` and `cascade merge`: the nominal pattern never
//! drops, huge noise drops at once, the survival curve starts at 1 and never rises, the
//! output is the same on 1 and 2 threads, merged shards are the whole run byte for byte,
//! the paper's bounds are printed, and bad input names the flag (exit 2).

use std::process::Output;

mod common;
use common::{cascade, json, tmpdir};

const BASE: &[&str] = &[
    "montecarlo",
    "--pattern",
    "3",
    "--beat",
    "0.25",
    "--dwell-ratio",
    "0.65",
    "--quadratic-drag",
    "0.0078",
    "--ball-radius",
    "0.02",
    "--quiet",
    "--json",
];

fn run(extra: &[&str]) -> Output {
    let mut a: Vec<&str> = BASE.to_vec();
    a.extend_from_slice(extra);
    cascade(&a)
}

/// No noise: every throw is caught on time at its catch point, so no trial fails.
#[test]
fn zero_noise_never_fails() {
    let v = json(&run(&["--trials", "50", "--throws", "400", "--seed", "1"]));
    assert_eq!(v["failed_trials"], 0);
    assert_eq!(v["mean_throws_to_failure"], 400.0);
    assert!(v["survival"].as_array().unwrap().iter().all(|s| s == 1.0));
}

/// Noise far beyond the paper's bounds (1 s, 5 m/s, 60°): the first throws miss.
#[test]
fn huge_noise_fails_fast() {
    let v = json(&run(&[
        "--sigma-time",
        "1",
        "--sigma-speed",
        "5",
        "--sigma-angle",
        "60",
        "--trials",
        "500",
        "--throws",
        "100",
    ]));
    assert_eq!(v["failed_trials"], 500);
    assert!(v["mean_throws_to_failure"].as_f64().unwrap() < 3.0);
    let c = &v["failures_by_cause"];
    let sum = c["reach"].as_u64().unwrap()
        + c["hand_busy"].as_u64().unwrap()
        + c["collision"].as_u64().unwrap();
    assert_eq!(sum, 500);
}

/// The survival curve: fraction of trials still running after j throws, so it starts at
/// 1 and never rises; the JSON has the fields the issue asks for and the paper's bounds.
#[test]
fn survival_is_monotone_and_bounds_appear() {
    let v = json(&run(&[
        "--sigma-time",
        "0.03",
        "--sigma-speed",
        "0.01",
        "--sigma-angle",
        "0.3",
        "--trials",
        "300",
        "--throws",
        "200",
        "--seed",
        "4",
    ]));
    let s: Vec<f64> = v["survival"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(s.len(), 201);
    assert_eq!(s[0], 1.0);
    assert!(s.windows(2).all(|w| w[1] <= w[0]));
    for k in [
        "trials",
        "throws",
        "seed",
        "failed_trials",
        "mean_throws_to_failure",
        "median_throws_to_failure",
    ] {
        assert!(v.get(k).is_some(), "{k}");
    }
    let fo = &v["first_order_bounds"][0]["first_order"];
    assert_eq!(fo["timing_s"], 0.25); // |δt| < Δt, the beat
    assert!(fo["speed_m_s"].as_f64().unwrap() > 0.0 && fo["angle_deg"].as_f64().unwrap() > 0.0);
}

/// Each trial has its own random stream, so the thread count cannot change a byte.
#[test]
fn same_output_on_one_and_two_threads() {
    let a = [
        "--sigma-time",
        "0.02",
        "--sigma-speed",
        "0.02",
        "--sigma-angle",
        "0.5",
        "--trials",
        "400",
        "--throws",
        "300",
        "--seed",
        "7",
    ];
    let one = run(&[&a[..], &["--threads", "1"]].concat());
    let two = run(&[&a[..], &["--threads", "2"]].concat());
    assert!(one.status.success() && two.status.success());
    assert_eq!(one.stdout, two.stdout);
}

/// Shards 0/3, 1/3, 2/3 merged print the whole run's JSON byte for byte (the totals are
/// integers), in any order; an incomplete or foreign set is refused with exit 2.
#[test]
fn merged_shards_equal_the_whole_run() {
    let d = tmpdir("shards");
    let a = [
        "--sigma-time",
        "0.02",
        "--sigma-speed",
        "0.02",
        "--sigma-angle",
        "0.5",
        "--trials",
        "301",
        "--throws",
        "150",
        "--seed",
        "3",
    ];
    let whole = run(&a);
    assert!(whole.status.success());
    let mut files = Vec::new();
    for i in 0..3 {
        let f = d.join(format!("s{i}.json"));
        let sh = format!("{i}/3");
        let out = run(&[&a[..], &["--shard", &sh, "--output", f.to_str().unwrap()]].concat());
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        files.push(f.to_str().unwrap().to_string());
    }
    let merged = cascade(&["merge", &files[2], &files[0], &files[1], "--json"]);
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    assert_eq!(merged.stdout, whole.stdout);
    let missing = cascade(&["merge", &files[0], &files[1], "--json"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("missing"));
    let other = d.join("other.json");
    let out = run(&[
        &[
            "--sigma-time",
            "0.03",
            "--sigma-speed",
            "0.02",
            "--sigma-angle",
            "0.5",
            "--trials",
            "301",
            "--throws",
            "150",
            "--seed",
            "3",
        ][..],
        &["--shard", "2/3", "--output", other.to_str().unwrap()],
    ]
    .concat());
    assert!(out.status.success());
    let mixed = cascade(&["merge", &files[0], &files[1], other.to_str().unwrap()]);
    assert_eq!(mixed.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&mixed.stderr).contains("different runs"));
}

/// A sweep prints one point per σ, and throws survived fall as σ grows; --plot writes an SVG.
#[test]
fn sweep_and_plot() {
    let d = tmpdir("sweep");
    let svg = d.join("sweep.svg");
    let v = json(&run(&[
        "--sweep",
        "sigma-time",
        "--values",
        "0,0.05,0.2",
        "--trials",
        "100",
        "--throws",
        "100",
        "--plot",
        svg.to_str().unwrap(),
    ]));
    let p = v["sweep"]["points"].as_array().unwrap();
    assert_eq!(p.len(), 3);
    let m: Vec<f64> = p
        .iter()
        .map(|q| q["mean_throws_to_failure"].as_f64().unwrap())
        .collect();
    assert_eq!(m[0], 100.0);
    assert!(m[2] < m[1] && m[1] <= m[0], "{m:?}");
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
}

/// Bad input names the flag, the value and the range, exit code 2.
#[test]
fn bad_flags_are_named() {
    for (args, msg) in [
        (
            vec!["--sigma-time", "-1"],
            "--sigma-time must be >= 0 s and finite, got -1",
        ),
        (
            vec!["--speed-angle-correlation", "1"],
            "--speed-angle-correlation must be in (-1, 1), got 1",
        ),
        (
            vec!["--shard", "3/3"],
            "--shard must be I/N with 0 <= I < N, got 3/3",
        ),
        (
            vec!["--distribution", "student-t", "--nu", "2"],
            "--nu must be > 2 (finite variance) and finite, got 2",
        ),
        (
            vec!["--threads", "0"],
            "--threads must be in [1, 4096], got 0",
        ),
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(e.contains(msg), "{e}");
    }
    let out = cascade(&[
        "montecarlo",
        "--pattern",
        "3",
        "--beat",
        "0.25",
        "--ball-radius",
        "0.2",
        "--quiet",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("fails without noise: collision"));
}
