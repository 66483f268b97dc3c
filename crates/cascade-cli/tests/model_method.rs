//! End to end: `--ball beanbag --method integrator` and `--quadratic-drag B --method
//! integrator` with the beanbag's b fly the same code on the same numbers, so they print
//! the same digits (before the fix the ball flew the hodograph, ~1e-13 away).

use std::process::Command;

fn throw_json(extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["throw", "--speed", "6", "--angle", "50", "--json"];
    args.extend_from_slice(extra);
    let out = Command::new(env!("CARGO_BIN_EXE_cascade"))
        .args(&args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn ball_and_quadratic_drag_agree_digit_for_digit_under_the_integrator() {
    let bag = throw_json(&["--ball", "beanbag", "--method", "integrator"]);
    assert_eq!(bag["method"], "integrator");
    let b = bag["drag_rate_per_m"].as_f64().unwrap();
    let b_text = format!("{b:?}");
    let quad = throw_json(&["--quadratic-drag", &b_text, "--method", "integrator"]);
    for key in [
        "flight_time_s",
        "apex_time_s",
        "apex_height_m",
        "range_m",
        "landing_speed_m_s",
        "landing_angle_deg",
    ] {
        assert_eq!(bag[key], quad[key], "{key}");
    }
    // the hodograph differs in the last digits: the comparison above is not vacuous
    let hodo = throw_json(&["--ball", "beanbag"]);
    assert_eq!(hodo["method"], "hodograph");
    assert_ne!(hodo["flight_time_s"], bag["flight_time_s"]);
}
