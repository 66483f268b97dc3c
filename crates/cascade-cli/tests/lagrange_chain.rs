//! End-to-end: `cascade lagrange` on a system of 20 coordinates, a chain of twenty
//! planar pendulum links written in the expression language, keeps its energy over 10 s;
//! the bound on the number of coordinates and `--tolerance` are checked with the flag
//! named.

mod common;
use common::{cascade, stderr};

const N: usize = 20;
const M: f64 = 0.05;
const L: f64 = 1.0;
const G: f64 = 9.80665;

/// The coordinates q1..q20 (angles from the downward vertical) and the chain's
/// Lagrangian with point masses m at the ends of links of length l: the velocity of mass
/// k is l Σ_{j≤k} q̇_j (cos q_j, sin q_j), its height -l Σ_{j≤k} cos q_j, so
/// L = ½ m l² Σ_k [(Σ_{j≤k} cos q_j q̇_j)² + (Σ_{j≤k} sin q_j q̇_j)²] + m g l Σ_j (n-j+1) cos q_j.
fn chain() -> (String, String) {
    let q: Vec<String> = (1..=N).map(|i| format!("q{i}")).collect();
    let mut t = Vec::new();
    for k in 1..=N {
        let cx: Vec<String> = q[..k].iter().map(|c| format!("cos({c})*{c}_dot")).collect();
        let sy: Vec<String> = q[..k].iter().map(|c| format!("sin({c})*{c}_dot")).collect();
        t.push(format!("({})^2 + ({})^2", cx.join(" + "), sy.join(" + ")));
    }
    let v: Vec<String> = q
        .iter()
        .enumerate()
        .map(|(j, c)| format!("{}*cos({c})", N - j))
        .collect();
    let lagrangian = format!("0.5*m*l^2*({}) + m*g*l*({})", t.join(" + "), v.join(" + "));
    (q.join(","), lagrangian)
}

/// T + V of the chain in closed form, in plain floating point: independent of the
/// binary's automatic differentiation.
fn energy(q: &[f64], qd: &[f64]) -> f64 {
    let (mut vx, mut vy, mut e) = (0.0, 0.0, 0.0);
    for k in 0..N {
        vx += L * q[k].cos() * qd[k];
        vy += L * q[k].sin() * qd[k];
        e += 0.5 * M * (vx * vx + vy * vy) - M * G * L * (N - k) as f64 * q[k].cos();
    }
    e
}

/// Released at rest from q_k = 0.3 (1 - (k-1)/20), the chain swings for 10 s (default
/// tolerance): the energy of every sample and of the final state stays within 1e-9 of
/// the energy of the motion, E(0) - E_rest = 2.4 J (E_rest = -m g l n(n+1)/2, hanging at
/// rest). Energy is conserved because L has no t and there is no dissipation; the
/// integrator at 1e-12 keeps it near 1e-14 here, so 1e-9 is a margin, not a fit.
#[test]
fn twenty_link_chain_conserves_energy() {
    let (coords, lagrangian) = chain();
    let initial: Vec<String> = (0..N)
        .map(|k| format!("q{}={}", k + 1, 0.3 * (1.0 - k as f64 / N as f64)))
        .collect();
    let out = cascade(&[
        "lagrange",
        "--coords",
        &coords,
        "--lagrangian",
        &lagrangian,
        "--param",
        &format!("m={M},l={L},g={G}"),
        "--initial",
        &initial.join(","),
        "--t-end",
        "10",
        "--step",
        "0.25",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    let state = |s: &serde_json::Value| -> (f64, Vec<f64>, Vec<f64>) {
        let get = |k: String| s[&k].as_f64().unwrap_or_else(|| panic!("{k} in {s}"));
        (
            get("t".into()),
            (1..=N).map(|i| get(format!("q{i}"))).collect(),
            (1..=N).map(|i| get(format!("q{i}_dot"))).collect(),
        )
    };
    let samples = v["trajectory"].as_array().unwrap();
    assert_eq!(
        samples.len(),
        41,
        "samples at 0, 0.25, ..., 9.75 s and the final 10 s"
    );
    assert_eq!(samples[40], v["final"]);
    let (t0, q0, qd0) = state(&samples[0]);
    assert_eq!(t0, 0.0);
    assert!((q0[0] - 0.3).abs() < 1e-15 && qd0.iter().all(|&w| w == 0.0));
    let e0 = energy(&q0, &qd0);
    let motion = e0 + M * G * L * (N * (N + 1) / 2) as f64;
    assert!((motion - 2.42).abs() < 0.01, "{motion}");
    let (t_end, ..) = state(&v["final"]);
    assert_eq!(t_end, 10.0);
    assert_eq!(v["stopped_by_event"], false);
    let mut worst: f64 = 0.0;
    let mut swung = false;
    for s in samples.iter().chain([&v["final"]]) {
        let (_, q, qd) = state(s);
        worst = worst.max((energy(&q, &qd) - e0).abs() / motion);
        swung |= q[0] < -0.1;
    }
    eprintln!("cascade lagrange, 20-link chain, 10 s: energy drift {worst:e} of the motion's");
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
    // Not a trivial run: the top link swings through the vertical.
    assert!(swung);
}

/// Up to 256 coordinates are taken; 257 is refused with the flag, the range and the
/// count. A bad --tolerance names the flag, the value and the range.
#[test]
fn coordinate_bound_and_tolerance_flag() {
    let coords: Vec<String> = (0..257).map(|i| format!("c{i}")).collect();
    let out = cascade(&[
        "lagrange",
        "--coords",
        &coords.join(","),
        "--lagrangian",
        "0.5*c0_dot^2",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("--coords must name 1 to 256 coordinates, got 257"),
        "{}",
        stderr(&out)
    );
    for bad in ["0", "1e-16", "0.1", "nan"] {
        let out = cascade(&[
            "lagrange",
            "--coords",
            "x",
            "--lagrangian",
            "0.5*x_dot^2",
            "--tolerance",
            bad,
        ]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        // The library's range (relative tolerance), under this command's flag.
        let msg = format!(
            "--tolerance must be {}, got",
            cascade::param::Param::RelativeTolerance
                .range()
                .describe("")
        );
        assert!(stderr(&out).contains(&msg), "{bad}: {}", stderr(&out));
    }
    // A free particle x = v t is exact at any tolerance: x(1) = 2 at a loose 1e-6.
    let out = cascade(&[
        "lagrange",
        "--coords",
        "x",
        "--lagrangian",
        "0.5*x_dot^2",
        "--initial",
        "x_dot=2",
        "--t-end",
        "1",
        "--tolerance",
        "1e-6",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["final"]["x"].as_f64().unwrap() - 2.0).abs() < 1e-14);
}
