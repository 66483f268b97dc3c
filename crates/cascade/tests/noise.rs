//! Motor-noise Monte Carlo: the nominal pattern never drops; noise far beyond the paper's
//! bounds drops at once; survival starts at 1 and never rises; results depend on the seed
//! only (not on the thread count, and slices of trials add up to the whole run exactly);
//! and with release-time noise alone the simulated drop rate of one throw matches the
//! probability computed from the hand-window rule.

use cascade::flight::{Ideal, Launch, Model, QuadraticDrag};
use cascade::noise::{normal_cdf, Cause, Criteria, MonteCarlo, Noise, NoiseError};
use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
use cascade::pattern::siteswap::Siteswap;
use cascade::stability::FirstOrder;

const G: f64 = 9.80665;

fn juggle(pattern: &str, beat: f64, ratio: f64, model: Model) -> Juggle {
    let timing = Timing::new(beat, Dwell::Ratio(ratio)).unwrap();
    Juggle::new(
        Siteswap::parse(pattern).unwrap().validate().unwrap(),
        timing,
        Hands::default(),
        model,
    )
    .unwrap()
}

fn ideal() -> Model {
    Model::Ideal(Ideal::new(G).unwrap())
}

fn quad() -> Model {
    Model::Quadratic(QuadraticDrag::new(G, 0.0078).unwrap())
}

/// Without noise every throw lands on its catch point, at its nominal time, on its
/// nominal path: no trial of any pattern may fail (vanilla, excited and with drag).
#[test]
fn zero_noise_never_fails() {
    for (p, r, model) in [
        ("3", 0.65, ideal()),
        ("3", 0.5, quad()),
        ("531", 0.3, quad()),
        ("51", 0.3, ideal()),
    ] {
        let j = juggle(p, 0.25, r, model);
        let criteria = Criteria {
            ball_radius_m: 0.02,
            ..Criteria::default()
        };
        let mc = MonteCarlo::new(&j, Noise::default(), criteria, 500, 9).unwrap();
        let t = mc.run(0..20, None);
        assert_eq!(t.failed(), 0, "pattern {p}");
        assert!(t.survival().iter().all(|&s| s == 1.0));
        assert_eq!(t.mean_throws_to_failure(), Some(500.0));
        assert_eq!(t.median_throws_to_failure(), None);
    }
}

/// Errors of 1 s, 5 m/s and 60° (5-10 times the paper's first-order bounds) make almost
/// every first throw miss: the mean run is far below 3 throws, and balls thrown out of
/// the model's range (negative speed, downward angle) count as reach failures instead of
/// stopping the run.
#[test]
fn huge_noise_fails_fast() {
    let j = juggle("3", 0.25, 0.65, quad());
    let noise = Noise {
        sigma_time_s: 1.0,
        sigma_speed_m_s: 5.0,
        sigma_angle_rad: 60f64.to_radians(),
        ..Noise::default()
    };
    let mc = MonteCarlo::new(&j, noise, Criteria::default(), 1000, 3).unwrap();
    let t = mc.run(0..2000, None);
    assert_eq!(t.failed(), 2000);
    assert!(t.mean_throws_to_failure().unwrap() < 3.0);
    assert!(t.by_cause[Cause::Reach as usize] > 1500, "{:?}", t.by_cause);
}

/// The survival curve is a fraction of trials still running: it starts at 1, never
/// rises, ends at 1 - failed/trials, and the failures by cause add up to the failures.
#[test]
fn survival_is_monotone_and_consistent() {
    let j = juggle("3", 0.25, 0.65, ideal());
    let noise = Noise {
        sigma_time_s: 0.03,
        sigma_speed_m_s: 0.01,
        sigma_angle_rad: 0.3f64.to_radians(),
        ..Noise::default()
    };
    let criteria = Criteria {
        ball_radius_m: 0.02,
        ..Criteria::default()
    };
    let mc = MonteCarlo::new(&j, noise, criteria, 300, 5).unwrap();
    let t = mc.run(0..500, None);
    let s = t.survival();
    assert_eq!(s.len(), 301);
    assert_eq!(s[0], 1.0);
    assert!(s.windows(2).all(|w| w[1] <= w[0]));
    assert_eq!(s[300], 1.0 - t.failed() as f64 / 500.0);
    assert_eq!(t.failures_at.iter().sum::<u64>(), t.failed());
    assert!(t.failed() > 0 && t.failed() < 500, "{}", t.failed());
}

/// Same seed, same result on 1 and 2 threads, and the trials 0..100 equal 0..37 plus
/// 37..100 exactly (each trial has its own random stream; the totals are integers).
#[test]
fn results_depend_on_the_seed_only() {
    let j = juggle("531", 0.25, 0.3, quad());
    let noise = Noise {
        sigma_time_s: 0.02,
        sigma_speed_m_s: 0.05,
        sigma_angle_rad: 1f64.to_radians(),
        ..Noise::default()
    };
    let criteria = Criteria {
        ball_radius_m: 0.02,
        ..Criteria::default()
    };
    let mc = MonteCarlo::new(&j, noise, criteria, 200, 11).unwrap();
    let on = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| mc.run(0..100, None))
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one, two);
    let mut parts = mc.run(0..37, None);
    parts.merge(&mc.run(37..100, None));
    assert_eq!(parts, one);
    let other = MonteCarlo::new(&j, noise, criteria, 200, 12).unwrap();
    assert_ne!(other.run(0..100, None), one, "another seed, other trials");
}

/// Release-time noise alone (σ = 0.1 s, ideal flight, "3" at beat 0.25 s, dwell ratio
/// 0.65): throw 0 (hand 0, beat 0) is caught by hand 1, whose previous release is at
/// beat 1 and whose rethrow is at beat 3. With independent release errors e₀, e₁, e₃ the
/// hand rule holds when e₀ - e₃ ≤ D and e₀ - e₁ ≥ -V, so
/// P(drop) = 1 - ∫ φ(z) Φ(D/σ - z) Φ(z + V/σ) dz. The simulated fraction of 40 000
/// one-throw trials must agree within 4 binomial standard errors (a false alarm once in
/// about 16 000 runs).
#[test]
fn release_noise_matches_the_hand_window_probability() {
    let (beat, ratio, sigma) = (0.25, 0.65, 0.1);
    let j = juggle("3", beat, ratio, ideal());
    let (d, v) = (2.0 * ratio * beat, 2.0 * (1.0 - ratio) * beat);
    let noise = Noise {
        sigma_time_s: sigma,
        ..Noise::default()
    };
    let criteria = Criteria {
        ball_radius_m: 1e-6, // points: no collisions
        ..Criteria::default()
    };
    let mc = MonteCarlo::new(&j, noise, criteria, 1, 2024).unwrap();
    let k = 40_000u64;
    let t = mc.run(0..k, None);
    // trapezoid rule on [-12, 12]: spectrally accurate for this smooth, Gaussian-damped integrand
    let n = 4000;
    let h = 24.0 / n as f64;
    let ok: f64 = (0..=n)
        .map(|i| {
            let z = -12.0 + i as f64 * h;
            let phi = (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt();
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            w * phi * normal_cdf(d / sigma - z) * normal_cdf(z + v / sigma)
        })
        .sum::<f64>()
        * h;
    let p = 1.0 - ok;
    let got = t.failed() as f64 / k as f64;
    let se = (p * (1.0 - p) / k as f64).sqrt();
    assert_eq!(t.by_cause[Cause::HandBusy as usize], t.failed());
    assert!(
        (got - p).abs() < 4.0 * se,
        "simulated {got}, expected {p} ± {se}"
    );
    // and the timing histogram saw every throw, with the release σ as its spread
    assert_eq!(t.timing.n(), k);
    let sd = t.timing.sd().unwrap();
    assert!((sd / sigma - 1.0).abs() < 0.03, "sd {sd}"); // 40 000 samples: 0.35 % relative error on σ, but tails beyond ±2 beats are clamped to the overflow bins
}

/// The bounds printed beside the simulation are the paper's formulas for each planned
/// throw: Table 1's g = 9.8, u0 = 6 m/s, θ = 50°, Δt = 0.2 s gives 1.279 m/s and 14.6°.
#[test]
fn first_order_bounds_are_the_papers() {
    let fo = FirstOrder::of(9.8, 0.2, &Launch::from_degrees(6.0, 50.0).unwrap());
    assert!((fo.speed_m_s - 1.279).abs() < 5e-4); // the paper prints 4 digits
    assert!((fo.angle_deg - 14.6).abs() < 0.05); // the paper prints 3 digits
    assert_eq!(fo.timing_s, 0.2);
    let j = juggle("3", 0.2, 0.5, Model::Ideal(Ideal::new(9.8).unwrap()));
    let noise = Noise {
        sigma_time_s: 0.2,
        ..Noise::default()
    };
    let mc = MonteCarlo::new(&j, noise, Criteria::default(), 10, 1).unwrap();
    let b = mc.first_order_bounds();
    assert_eq!(b.len(), 1);
    let l = j.launch_of(&j.plans()[0]).unwrap();
    assert_eq!(b[0].first_order, FirstOrder::of(9.8, 0.2, &l));
    assert_eq!(b[0].bound_over_sigma[0], Some(1.0));
    assert!((b[0].single_error_exceeds[0] - 2.0 * normal_cdf(-1.0)).abs() < 1e-15);
}

/// A pattern whose nominal paths touch is refused with the reason, and bad parameters
/// name themselves and their range.
#[test]
fn refusals_name_the_problem() {
    let j = juggle("3", 0.25, 0.65, ideal());
    let big = Criteria {
        ball_radius_m: 0.2,
        ..Criteria::default()
    };
    let e = MonteCarlo::new(&j, Noise::default(), big, 10, 1).unwrap_err();
    assert!(
        matches!(
            e,
            NoiseError::NominalFailure {
                cause: Cause::Collision,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("lower the ball radius"), "{e}");
    let bad = Noise {
        speed_angle_correlation: 1.0,
        ..Noise::default()
    };
    let e = MonteCarlo::new(&j, bad, Criteria::default(), 10, 1).unwrap_err();
    assert_eq!(
        e.to_string(),
        "speed-angle correlation must be in (-1, 1), got 1"
    );
}
