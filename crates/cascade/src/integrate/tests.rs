//! Unit tests of the integrator: closed-form solutions, events, the dynamic-size state
//! against the fixed-size one, and bad input.

use super::events::first_positive_root;
use super::*;

/// The tolerance these expectations were written for.
fn tight() -> Settings {
    Settings::default().with_tolerance(1e-13, 1e-13).unwrap()
}

/// Exponential decay y' = -y: the exact solution e^{-t} at t = 3.
#[test]
fn exponential_decay_matches_closed_form() {
    let f = |_t: f64, y: &[f64; 1]| [-y[0]];
    let y = integrate(&f, 0.0, [1.0], 3.0, tight()).unwrap();
    // rtol 1e-13 per step over ~20 steps: global error well under 1e-12.
    assert!((y[0] - (-3.0f64).exp()).abs() < 1e-12 * (-3.0f64).exp());
}

/// Harmonic oscillator: after one full period the state returns to its start, and the
/// dense output matches cos t between steps.
#[test]
fn oscillator_period_and_dense_output() {
    let f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
    let tp = 2.0 * std::f64::consts::PI;
    let mut s = Dop853::new(&f, 0.0, [1.0, 0.0], tp, tight()).unwrap();
    while s.t() < tp {
        s.step(tp - s.t()).unwrap();
        let tm = 0.5 * (s.t_old() + s.t());
        let ym = s.interpolate(tm);
        // 7th-order interpolant at rtol 1e-13: 1e-11 absolute is a loose bound.
        assert!((ym[0] - tm.cos()).abs() < 1e-11, "t={tm}");
    }
    let y = s.y();
    assert!((y[0] - 1.0).abs() < 1e-11 && y[1].abs() < 1e-11);
}

/// The event x = 0.5 on x' = 1 lies exactly at t = 0.5.
#[test]
fn event_on_linear_motion() {
    let f = |_t: f64, _y: &[f64; 1]| [1.0];
    let mut s = Dop853::new(&f, 0.0, [0.0], 10.0, tight()).unwrap();
    let (te, ye) = s
        .advance_to_event(|_t, y| y[0] - 0.5, Direction::Rising, 10.0)
        .unwrap()
        .unwrap();
    // The solution is linear: the root is exact to a couple of ulps.
    assert!((te - 0.5).abs() < 4.0 * f64::EPSILON);
    assert!((ye[0] - 0.5).abs() < 4.0 * f64::EPSILON);
}

/// A start exactly on the event surface does not count as an event.
#[test]
fn event_starting_on_zero_waits_for_a_real_crossing() {
    // y = sin t: g = y is 0 at t = 0 and falls through zero at t = π.
    let f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
    let mut s = Dop853::new(&f, 0.0, [0.0, 1.0], 10.0, tight()).unwrap();
    let (te, _) = s
        .advance_to_event(|_t, y| y[0], Direction::Falling, 10.0)
        .unwrap()
        .unwrap();
    assert!((te - std::f64::consts::PI).abs() < 1e-12);
}

/// A caller's step size replaces the heuristic one; a bad value is ignored.
#[test]
fn set_step_size_overrides_the_first_step() {
    let f = |_t: f64, y: &[f64; 1]| [-y[0]];
    let mut s = Dop853::new(&f, 0.0, [1.0], 3.0, tight()).unwrap();
    let heuristic = s.step_size();
    s.set_step_size(f64::NAN);
    s.set_step_size(-1.0);
    assert_eq!(s.step_size(), heuristic);
    s.set_step_size(0.05);
    s.step(f64::INFINITY).unwrap();
    // err ≤ 1 at h = 0.05 for e^-t at 1e-13, so the first step is taken as given.
    assert_eq!(s.t(), 0.05);
    assert!((s.y()[0] - (-0.05f64).exp()).abs() < 1e-14);
}

/// Ideal projectile (x, y, vx, vy): the apex crossing vy = 0 lies at vy0/g and the
/// landing y = 0 at 2 vy0/g, to a couple of ulps, with the state read there exact too.
#[test]
fn crossing_events_on_the_ideal_projectile() {
    let g = 9.80665;
    let f = move |_t: f64, y: &[f64; 4]| [y[2], y[3], 0.0, -g];
    let (vx0, vy0) = (3.0, 4.0);
    let t_end = 4.0 * vy0 / g;
    let mut s =
        Dop853::with_first_step(&f, 0.0, [0.0, 0.0, vx0, vy0], t_end, tight(), Some(0.1)).unwrap();
    let (ta, apex) = s
        .advance_to_crossing(3, 0.0, Direction::Falling, t_end)
        .unwrap()
        .unwrap();
    assert!((ta / (vy0 / g) - 1.0).abs() < 1e-15, "apex {ta}");
    assert!((apex[1] / (0.5 * vy0 * vy0 / g) - 1.0).abs() < 1e-15);
    assert!(apex[3].abs() < 1e-15);
    let (tl, land) = s
        .advance_to_crossing(1, 0.0, Direction::Falling, t_end)
        .unwrap()
        .unwrap();
    assert!((tl / (2.0 * vy0 / g) - 1.0).abs() < 1e-15, "landing {tl}");
    assert!((land[0] / (vx0 * 2.0 * vy0 / g) - 1.0).abs() < 1e-15);
    // vy = vy0 - g t summed over the steps and the dense output: a few ulps.
    assert!((land[3] / -vy0 - 1.0).abs() < 1e-14);
    // Steps aimed at the crossings: nothing rejected, no re-step.
    assert_eq!(s.stats().rejected, 0);
}

/// A component crossing agrees with the same event given as a closure, on a curved
/// solution (y = sin t crossing 0.5 upward at π/6), and a start on the crossing
/// value waits for a real crossing.
#[test]
fn crossing_matches_general_event() {
    let f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
    let mut a = Dop853::new(&f, 0.0, [0.0, 1.0], 10.0, tight()).unwrap();
    let (ta, ya) = a
        .advance_to_crossing(0, 0.5, Direction::Rising, 10.0)
        .unwrap()
        .unwrap();
    assert!((ta - std::f64::consts::FRAC_PI_6).abs() < 1e-13, "{ta}");
    assert!((ya[0] - 0.5).abs() < 1e-15 && (ya[1] - 0.75f64.sqrt()).abs() < 1e-13);
    let mut b = Dop853::new(&f, 0.0, [0.0, 1.0], 10.0, tight()).unwrap();
    let (tb, _) = b
        .advance_to_crossing(0, 0.0, Direction::Falling, 10.0)
        .unwrap()
        .unwrap();
    assert!((tb - std::f64::consts::PI).abs() < 1e-12, "{tb}");
    // No crossing before t_end.
    let mut c = Dop853::new(&f, 0.0, [0.0, 1.0], 1.0, tight()).unwrap();
    assert_eq!(
        c.advance_to_crossing(0, 2.0, Direction::Either, 1.0)
            .unwrap(),
        None
    );
}

#[test]
fn first_positive_root_cases() {
    assert_eq!(first_positive_root(0.0, -2.0, 1.0), 0.5);
    assert_eq!(first_positive_root(1.0, 0.0, 1.0), f64::INFINITY);
    // (τ - 1)(τ - 3) = τ² - 4τ + 3
    assert!((first_positive_root(1.0, -4.0, 3.0) - 1.0).abs() < 1e-15);
    // (τ + 1)(τ - 2) = τ² - τ - 2
    assert!((first_positive_root(1.0, -1.0, -2.0) - 2.0).abs() < 1e-15);
}

#[test]
fn settings_reject_out_of_range_tolerance() {
    let e = Settings::default().with_tolerance(0.0, 1e-10).unwrap_err();
    let IntegrateError::Param(p) = e else {
        panic!("{e:?}")
    };
    assert_eq!(
        (p.parameter, p.value),
        (crate::param::Param::RelativeTolerance, 0.0)
    );
    assert!(
        e.to_string().starts_with("relative tolerance must be in ["),
        "{e}"
    );
    let e = Settings::default().with_tolerance(1e-10, 0.5).unwrap_err();
    assert!(
        e.to_string().starts_with("absolute tolerance must be in ["),
        "{e}"
    );
    assert!(e.to_string().ends_with("got 0.5"), "{e}");
    // An unbounded largest step is valid (the default); zero or NaN is not.
    assert_eq!(
        Settings::default().with_max_step(f64::INFINITY).unwrap(),
        Settings::default()
    );
    for bad in [0.0, -1.0, f64::NAN] {
        assert!(Settings::default().with_max_step(bad).is_err(), "{bad}");
    }
}

/// The dynamic-size state runs the same arithmetic as the fixed-size one: a damped
/// oscillator with an event gives bit-identical event times, states and work counts.
#[test]
fn vec_state_matches_array_state_bit_for_bit() {
    let fa = |_t: f64, y: &[f64; 2]| [y[1], -y[0] - 0.1 * y[1]];
    let fv = |_t: f64, y: &Vec<f64>| vec![y[1], -y[0] - 0.1 * y[1]];
    let mut a = Dop853::new(&fa, 0.0, [1.0, 0.0], 20.0, tight()).unwrap();
    let mut v = Dop853::new(&fv, 0.0, vec![1.0, 0.0], 20.0, tight()).unwrap();
    for _ in 0..3 {
        let (ta, ya) = a
            .advance_to_event(|_t, y: &[f64; 2]| y[0], Direction::Either, 20.0)
            .unwrap()
            .unwrap();
        let (tv, yv) = v
            .advance_to_event(|_t, y: &Vec<f64>| y[0], Direction::Either, 20.0)
            .unwrap()
            .unwrap();
        assert_eq!(ta.to_bits(), tv.to_bits());
        assert_eq!(
            ya.map(f64::to_bits).to_vec(),
            yv.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
        let tm = 0.5 * (a.t_old() + a.t());
        assert_eq!(
            a.interpolate(tm)[1].to_bits(),
            v.interpolate(tm)[1].to_bits()
        );
    }
    let (ya, yv) = (a.advance_to(20.0).unwrap(), v.advance_to(20.0).unwrap());
    assert_eq!(ya.to_vec(), yv);
    assert_eq!(a.stats(), v.stats());
}

/// Stepping with events: y = sin t (y'' = -y) crosses zero at every multiple of π; the
/// watch stays armed after each event, and samples taken inside each step from the dense
/// output lie on sin t.
#[test]
fn step_watching_finds_successive_events_and_samples_inside_steps() {
    let f = |_t: f64, y: &Vec<f64>| vec![y[1], -y[0]];
    let mut rk = Dop853::new(&f, 0.0, vec![0.0, 1.0], 10.0, tight()).unwrap();
    let mut watch = rk
        .watch(|_t: f64, y: &Vec<f64>| y[0], Direction::Either)
        .unwrap();
    let mut events = vec![];
    let mut next_sample = 0.05;
    while rk.t() < 10.0 {
        let te = rk.step_watching(&mut watch, 10.0 - rk.t()).unwrap();
        while next_sample < rk.t() {
            let y = rk.interpolate(next_sample);
            // 7th-order interpolant at 1e-13: 1e-11 is a loose bound over 10 s.
            assert!(
                (y[0] - next_sample.sin()).abs() < 1e-11,
                "t = {next_sample}"
            );
            next_sample += 0.05;
        }
        if let Some(te) = te {
            let ye = rk.event_state(&watch, te);
            events.push((te, ye[0]));
        }
    }
    assert_eq!(events.len(), 3, "{events:?}");
    for (k, (te, y0)) in events.iter().enumerate() {
        // Global error of a dozen periods at 1e-13 per step: 1e-11 on the time.
        assert!(
            (te - (k + 1) as f64 * std::f64::consts::PI).abs() < 1e-11,
            "{te}"
        );
        assert!(y0.abs() < 1e-11);
    }
}

/// Bad input is a typed error naming what is wrong, never a panic.
#[test]
fn bad_input_is_an_error() {
    let f = |_t: f64, y: &Vec<f64>| y.clone();
    assert_eq!(
        Dop853::new(&f, 0.0, vec![], 1.0, tight()).err(),
        Some(IntegrateError::Dimension {
            expected: 1,
            got: 0
        })
    );
    let short = |_t: f64, _y: &Vec<f64>| vec![1.0];
    let e = Dop853::new(&short, 0.0, vec![1.0, 2.0], 1.0, tight())
        .err()
        .unwrap();
    assert_eq!(
        e,
        IntegrateError::Dimension {
            expected: 2,
            got: 1
        }
    );
    // A system that changes length later: the step fails as non-finite, no panic.
    let later = |t: f64, y: &Vec<f64>| if t > 0.5 { vec![1.0] } else { y.clone() };
    let e = integrate(&later, 0.0, vec![1.0, 2.0], 1.0, tight()).unwrap_err();
    assert!(
        matches!(
            e,
            IntegrateError::NonFinite { .. } | IntegrateError::StepUnderflow { .. }
        ),
        "{e}"
    );
    let g = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
    for h0 in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = Dop853::with_first_step(&g, 0.0, [1.0, 0.0], 1.0, tight(), Some(h0))
            .err()
            .unwrap();
        assert!(
            e.to_string()
                .starts_with("first step must be > 0 s and finite, got"),
            "{e}"
        );
    }
    let mut rk = Dop853::new(&g, 0.0, [1.0, 0.0], 1.0, tight()).unwrap();
    assert_eq!(
        rk.advance_to_crossing(2, 0.0, Direction::Either, 1.0).err(),
        Some(IntegrateError::ComponentOutOfRange {
            component: 2,
            len: 2
        })
    );
    assert_eq!(
        Dop853::new(&g, f64::NAN, [1.0, 0.0], 1.0, tight()).err(),
        Some(IntegrateError::BadInitialState)
    );
    assert_eq!(
        Settings::default()
            .with_max_steps(0)
            .unwrap_err()
            .to_string(),
        "most integrator steps must be a whole number >= 1, got 0"
    );
    // max_steps is honoured: 3 steps cannot cover 100 periods.
    let few = Settings::default().with_max_steps(3).unwrap();
    assert!(matches!(
        integrate(&g, 0.0, [1.0, 0.0], 600.0, few),
        Err(IntegrateError::TooManySteps { steps: 3, .. })
    ));
}
