//! Motor-noise Monte Carlo: the nominal pattern never drops; noise far beyond the paper's
//! bounds drops at once; survival starts at 1 and never rises; results depend on the seed
//! only (not on the thread count, and slices of trials add up to the whole run exactly);
//! with release-time noise alone the simulated drop rate of one throw matches the
//! probability computed from the hand-window rule. Shards: merged shards are the whole
//! run (against a trial-by-trial recount), documents written before the library owned
//! the format still merge, every merge error is reached, and every setting is checked
//! against its parameter's range.

mod common;
#[path = "common/run_props.rs"]
mod run_props;
use cascade::flight::{
    Air, Ball, BallDrag, DragCoefficient, FlightModel, Ideal, Launch, Model, QuadraticDrag,
};
use cascade::noise::{
    self, normal_cdf, Cause, Criteria, Distribution, Level, MergeError, MonteCarlo, Noise,
    NoiseError, Shard,
};
use cascade::param::Param;
use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
use cascade::pattern::siteswap::Siteswap;
use cascade::stability::FirstOrder;
use common::OwnModel;
use run_props::assert_run_is_consistent;
use serde_json::Value;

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

fn mc(j: &Juggle, noise: Noise, criteria: Criteria, throws: u64, seed: u64) -> MonteCarlo {
    MonteCarlo::builder()
        .noise(noise)
        .criteria(criteria)
        .throws(throws)
        .seed(seed)
        .build(j)
        .unwrap()
}

/// σ_t, σ_u (m/s), σ_θ (degrees).
fn sigmas(t: f64, u: f64, deg: f64) -> Noise {
    Noise::default()
        .with_sigma_time_s(t)
        .unwrap()
        .with_sigma_speed_m_s(u)
        .unwrap()
        .with_sigma_angle_deg(deg)
        .unwrap()
}

fn ball(r: f64) -> Criteria {
    Criteria::default().with_ball_radius_m(r).unwrap()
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
        let mc = mc(&j, Noise::default(), ball(0.02), 500, 9);
        let t = mc.run_trials(0..20, None);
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
    let mc = mc(&j, sigmas(1.0, 5.0, 60.0), Criteria::default(), 1000, 3);
    let t = mc.run_trials(0..2000, None);
    assert_eq!(t.failed(), 2000);
    assert!(t.mean_throws_to_failure().unwrap() < 3.0);
    assert!(t.by_cause[Cause::Reach] > 1500, "{:?}", t.by_cause);
}

/// The survival curve is a fraction of trials still running: it starts at 1, never
/// rises, ends at 1 - failed/trials, and the failures by cause add up to the failures.
#[test]
fn survival_is_monotone_and_consistent() {
    let j = juggle("3", 0.25, 0.65, ideal());
    let mc = mc(&j, sigmas(0.03, 0.01, 0.3), ball(0.02), 300, 5);
    let t = mc.run_trials(0..500, None);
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
    let noise = sigmas(0.02, 0.05, 1.0);
    let mc = mc(&j, noise, ball(0.02), 200, 11);
    let on = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| mc.run_trials(0..100, None))
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one, two);
    let mut parts = mc.run_trials(0..37, None);
    parts.merge(&mc.run_trials(37..100, None));
    assert_eq!(parts, one);
    let other = self::mc(&j, noise, ball(0.02), 200, 12);
    assert_ne!(
        other.run_trials(0..100, None),
        one,
        "another seed, other trials"
    );
    // the builder's own threads: the whole run is the same on 1 and 2
    let threads = |n| {
        MonteCarlo::builder()
            .noise(noise)
            .criteria(ball(0.02))
            .trials(100)
            .throws(200)
            .seed(11)
            .threads(Some(n))
            .build(&j)
            .unwrap()
            .run(None)
            .unwrap()
    };
    let (r1, r2) = (threads(1), threads(2));
    assert_eq!(r1, r2);
    assert_eq!(r1.totals(), &one);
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
    let noise = sigmas(sigma, 0.0, 0.0);
    let criteria = ball(1e-6); // points: no collisions
    let mc = mc(&j, noise, criteria, 1, 2024);
    let k = 40_000u64;
    let t = mc.run_trials(0..k, None);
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
    assert_eq!(t.by_cause[Cause::HandBusy], t.failed());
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
    let mc = mc(&j, sigmas(0.2, 0.0, 0.0), Criteria::default(), 10, 1);
    let b = mc.first_order_bounds();
    assert_eq!(b.len(), 1);
    let l = *j.launch_of(&j.plans()[0]).unwrap().planar();
    assert_eq!(b[0].first_order, FirstOrder::of(9.8, 0.2, &l));
    assert_eq!(b[0].bound_over_sigma[0], Some(1.0));
    assert!((b[0].single_error_exceeds[0] - 2.0 * normal_cdf(-1.0)).abs() < 1e-15);
}

/// A pattern whose nominal paths touch is refused with the reason, and bad parameters
/// name themselves and their range.
#[test]
fn refusals_name_the_problem() {
    let j = juggle("3", 0.25, 0.65, ideal());
    let e = MonteCarlo::builder()
        .criteria(ball(0.2))
        .build(&j)
        .unwrap_err();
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
    let e = Noise::default()
        .with_speed_angle_correlation(1.0)
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "speed-angle correlation must be in (-1, 1), got 1"
    );
}

/// Every setting is checked against its parameter's range, and the error names that
/// parameter (so a shell can name its own flag) with the table's range: the boundary
/// values just outside each range are refused, those just inside accepted.
#[test]
fn every_setting_is_checked_against_its_parameter() {
    type Set = fn(f64) -> Result<(), cascade::param::ParamError>;
    let noise: [(Param, f64, f64, Set); 6] = [
        (Param::SigmaTime, -1e-9, 0.0, |v| {
            Noise::default().with_sigma_time_s(v).map(drop)
        }),
        (Param::SigmaSpeed, f64::NAN, 0.0, |v| {
            Noise::default().with_sigma_speed_m_s(v).map(drop)
        }),
        (Param::SigmaAngle, 360.5, 360.0, |v| {
            Noise::default().with_sigma_angle_deg(v).map(drop)
        }),
        (Param::SpeedAngleCorrelation, -1.0, -0.99, |v| {
            Noise::default().with_speed_angle_correlation(v).map(drop)
        }),
        (Param::StudentTNu, 2.0, 2.01, |nu| {
            Noise::default()
                .with_distribution(Distribution::StudentT { nu })
                .map(drop)
        }),
        (Param::TimingCorrection, 2.0, 1.99, |v| {
            Noise::default().with_timing_correction(v).map(drop)
        }),
    ];
    let criteria: [(Param, f64, f64, Set); 3] = [
        (Param::ReachRadius, 0.0, 1e-6, |v| {
            Criteria::default().with_reach_radius_m(v).map(drop)
        }),
        (Param::BallRadius, -1.0, 1e-6, |v| {
            Criteria::default().with_ball_radius_m(v).map(drop)
        }),
        (Param::MinPhaseFraction, 1.0, 0.99, |v| {
            Criteria::default().with_min_phase_fraction(v).map(drop)
        }),
    ];
    for (p, bad, good, set) in noise.into_iter().chain(criteria) {
        let e = set(bad).unwrap_err();
        assert_eq!(e.parameter, p);
        assert_eq!(e.range, p.range());
        assert!(set(good).is_ok(), "{p:?} {good}");
    }
    // the angle σ is given in degrees and used in radians
    let n = Noise::default().with_sigma_angle_deg(180.0).unwrap();
    assert_eq!(n.sigma_angle_rad(), std::f64::consts::PI);
    // K, N and the threads are checked when the run is built
    let j = juggle("3", 0.25, 0.65, ideal());
    let build = |b: noise::Builder| match b.build(&j) {
        Err(NoiseError::Param(e)) => Some(e.parameter),
        _ => None,
    };
    let b = MonteCarlo::builder;
    assert_eq!(build(b().trials(0)), Some(Param::Trials));
    assert_eq!(build(b().throws(0)), Some(Param::Throws));
    assert_eq!(build(b().throws(100_000_001)), Some(Param::Throws));
    assert_eq!(build(b().threads(Some(0))), Some(Param::Threads));
    assert_eq!(build(b().threads(Some(4097))), Some(Param::Threads));
    assert!(b().throws(1).trials(1).threads(Some(1)).build(&j).is_ok());
    // and a shard must exist: index below the count
    let mc = b().trials(10).throws(10).build(&j).unwrap();
    assert_eq!(
        mc.slice(3, 3).unwrap_err(),
        NoiseError::NoSuchShard { index: 3, count: 3 }
    );
    assert!(matches!(
        mc.slice(0, 0),
        Err(NoiseError::NoSuchShard { .. })
    ));
}

/// The ball radius for collisions, unless set: the model's ball's (a 25 mm ball of
/// 60 g here), else the 65 mm beanbag's 0.0325 m. It is recorded in the parameters.
#[test]
fn ball_radius_defaults_to_the_models() {
    let small = Ball::new(0.06, 0.025, DragCoefficient::Constant(0.47)).unwrap();
    let model = Model::Ball(BallDrag::new(G, small, Air::AT_20C).unwrap());
    assert_eq!(model.ball_radius_m(), Some(0.025));
    let j = juggle("3", 0.25, 0.65, model);
    let mc = MonteCarlo::builder().throws(10).build(&j).unwrap();
    assert_eq!(mc.parameters().ball_radius_m, 0.025);
    assert_eq!(mc.criteria().ball_radius_m(), Some(0.025));
    let j = juggle("3", 0.25, 0.65, ideal());
    let mc = MonteCarlo::builder().throws(10).build(&j).unwrap();
    assert_eq!(mc.parameters().ball_radius_m, noise::DEFAULT_BALL_RADIUS_M);
    assert_eq!(noise::DEFAULT_BALL_RADIUS_M, 0.0325);
}

fn shard_run() -> MonteCarlo {
    // 301 trials: no shard count used below divides it, so the slices differ in size
    let j = juggle("3", 0.25, 0.65, quad());
    MonteCarlo::builder()
        .noise(sigmas(0.04, 0.03, 1.0))
        .criteria(ball(0.02))
        .trials(301)
        .throws(150)
        .seed(3)
        .build(&j)
        .unwrap()
}

/// Shards merged in any order are the whole run, and its integers are those of a
/// trial-by-trial recount (each trial run alone by index): trials, failures by cause,
/// failures at each throw and throws completed.
#[test]
fn merged_shards_equal_the_whole_run() {
    let mc = shard_run();
    let whole = mc.run(None).unwrap();
    let mut shards: Vec<Shard> = (0..7).map(|i| mc.run_shard(i, 7, None).unwrap()).collect();
    shards.reverse();
    shards.swap(1, 4);
    let merged = noise::merge(&shards).unwrap();
    assert_eq!(merged, whole);
    assert_eq!(merged.totals(), whole.totals());
    // and through their documents
    let read: Vec<(String, Shard)> = shards
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let name = format!("s{i}.json");
            let s = Shard::from_json(&s.to_json(), &name).unwrap();
            (name, s)
        })
        .collect();
    let merged = noise::merge_named(&read).unwrap();
    assert_eq!(
        serde_json::to_string(&merged).unwrap(),
        serde_json::to_string(&whole).unwrap()
    );
    // the recount
    let (mut causes, mut at, mut done) = ([0u64; 3], vec![0u64; 150], 0u128);
    for i in 0..301 {
        let o = mc.trial(i);
        done += o.completed as u128;
        if let Some(c) = o.cause {
            causes[c as usize] += 1;
            at[o.completed as usize] += 1;
        }
    }
    let t = merged.totals();
    assert_eq!(t.trials, 301);
    assert_eq!(merged.trials, 301);
    let c = merged.failures_by_cause;
    assert_eq!([c.reach, c.hand_busy, c.collision], causes);
    assert_eq!(t.failures_at, at);
    assert_eq!(t.throws_completed, done);
    assert_eq!(merged.failed_trials, causes.iter().sum::<u64>());
    assert!(
        merged.failed_trials > 0,
        "the noise should drop some trials"
    );
}

/// Each shard is its slice \[I·K/N, (I+1)·K/N): the slices tile 0..K in order.
#[test]
fn shards_tile_the_trials() {
    let mc = shard_run();
    let mut at = 0;
    for i in 0..7 {
        let s = mc.slice(i, 7).unwrap();
        assert_eq!(s.trials_start, at);
        assert_eq!(s.trials_end, (301 * (i + 1)) / 7);
        at = s.trials_end;
    }
    assert_eq!(at, 301);
}

/// Two shard documents written by `cascade montecarlo --shard I/2` before the library
/// owned the format (ideal flight, "3" at beat 0.25 s, dwell ratio 0.65, σ = 0.05 s,
/// 0.05 m/s, 2°, ball radius 0.02 m, 5 trials of 4 throws, seed 9). The library writes
/// the same documents byte for byte and merges them into its own whole run; that old
/// run printed "failed 1 of 5 trials: reach 1" and "mean 3.40000".
const OLD_SHARD_0: &str = r#"{"first_order_bounds":[{"angle_deg":65.69420810776641,"bound_over_sigma":[5.0,26.901092866587664,37.31232091700575],"first_order":{"angle_deg":74.6246418340115,"angle_rad":1.3024457031250003,"speed_m_s":1.3450546433293833,"speed_percent":58.8235294117647,"timing_s":0.25},"single_error_exceeds":[5.733031437583892e-7,2.132501505041907e-159,1.0360239088441327e-304],"speed_m_s":2.286592893659952,"throw":"3"}],"format":"cascade-montecarlo-shard","parameters":{"ball_radius_m":0.02,"beat_s":0.25,"catch_offset_m":0.1,"distribution":"gaussian","dwell_ratio":0.65,"dwell_s":0.325,"hand_separation_m":0.3,"min_phase_fraction":0.0,"model":{"gravity_m_s2":9.80665,"model":"ideal"},"pattern":"3","reach_radius_m":0.1,"seed":9,"sigma_angle_deg":2.0,"sigma_speed_m_s":0.05,"sigma_time_s":0.05,"speed_angle_correlation":0.0,"throws":4,"timing_correction":1.0,"trials":5,"vacant_s":0.175},"shard":{"count":2,"index":0,"trials_end":2,"trials_start":0},"totals":{"by_cause":[0,0,0],"failures_at":[0,0,0,0],"landing":{"counts":[0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1,0,2,1,0,0,2,1,1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0],"lo_q":-400000000,"sum_q":"-106788587","sum_sq_q":"7388749077442755","width_q":10000000},"throws_completed":"8","timing":{"counts":[0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1,1,3,2,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0],"lo_q":-500000000,"sum_q":"-6713449","sum_sq_q":"4655680720641707","width_q":12500000},"trials":2},"version":1}"#;
const OLD_SHARD_1: &str = r#"{"first_order_bounds":[{"angle_deg":65.69420810776641,"bound_over_sigma":[5.0,26.901092866587664,37.31232091700575],"first_order":{"angle_deg":74.6246418340115,"angle_rad":1.3024457031250003,"speed_m_s":1.3450546433293833,"speed_percent":58.8235294117647,"timing_s":0.25},"single_error_exceeds":[5.733031437583892e-7,2.132501505041907e-159,1.0360239088441327e-304],"speed_m_s":2.286592893659952,"throw":"3"}],"format":"cascade-montecarlo-shard","parameters":{"ball_radius_m":0.02,"beat_s":0.25,"catch_offset_m":0.1,"distribution":"gaussian","dwell_ratio":0.65,"dwell_s":0.325,"hand_separation_m":0.3,"min_phase_fraction":0.0,"model":{"gravity_m_s2":9.80665,"model":"ideal"},"pattern":"3","reach_radius_m":0.1,"seed":9,"sigma_angle_deg":2.0,"sigma_speed_m_s":0.05,"sigma_time_s":0.05,"speed_angle_correlation":0.0,"throws":4,"timing_correction":1.0,"trials":5,"vacant_s":0.175},"shard":{"count":2,"index":1,"trials_end":5,"trials_start":2},"totals":{"by_cause":[1,0,0],"failures_at":[0,1,0,0],"landing":{"counts":[0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1,0,1,1,2,1,2,1,0,0,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0],"lo_q":-400000000,"sum_q":"52793285","sum_sq_q":"14267089124801861","width_q":10000000},"throws_completed":"9","timing":{"counts":[0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,2,0,1,0,1,2,1,0,1,0,2,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0],"lo_q":-500000000,"sum_q":"178814344","sum_sq_q":"21804450012012028","width_q":12500000},"trials":3},"version":1}"#;

#[test]
fn documents_of_the_old_layout_merge() {
    let j = juggle("3", 0.25, 0.65, ideal());
    let mc = MonteCarlo::builder()
        .noise(sigmas(0.05, 0.05, 2.0))
        .criteria(ball(0.02))
        .trials(5)
        .throws(4)
        .seed(9)
        .build(&j)
        .unwrap();
    assert_eq!(mc.run_shard(0, 2, None).unwrap().to_json(), OLD_SHARD_0);
    assert_eq!(mc.run_shard(1, 2, None).unwrap().to_json(), OLD_SHARD_1);
    let old = [
        (
            "old0.json",
            Shard::from_json(OLD_SHARD_0, "old0.json").unwrap(),
        ),
        (
            "old1.json",
            Shard::from_json(OLD_SHARD_1, "old1.json").unwrap(),
        ),
    ];
    let merged = noise::merge_named(&old).unwrap();
    assert_eq!(merged, mc.run(None).unwrap());
    assert_eq!(merged.failed_trials, 1);
    assert_eq!(merged.failures_by_cause.reach, 1);
    assert_eq!(merged.mean_throws_to_failure, Some(3.4));
}

/// The typed values serialize with their keys in alphabetical order (the fields are
/// declared so), which is how the JSON has always been printed: serializing directly
/// equals serializing through serde_json's sorted map.
#[test]
fn json_keys_are_in_alphabetical_order() {
    let mc = shard_run();
    let run = mc.run(None).unwrap();
    for (direct, via_map) in [
        (
            serde_json::to_string(&run).unwrap(),
            serde_json::to_value(&run).unwrap().to_string(),
        ),
        {
            let s = mc.run_shard(1, 3, None).unwrap();
            (s.to_json(), serde_json::to_value(&s).unwrap().to_string())
        },
        {
            let s = mc.sweep(Level::SigmaSpeed, &[0.0, 0.1], None).unwrap();
            (
                serde_json::to_string(&s).unwrap(),
                serde_json::to_value(&s).unwrap().to_string(),
            )
        },
    ] {
        assert_eq!(direct, via_map);
    }
}

/// A shard document edited as JSON, read back under `name`.
fn edited(s: &Shard, name: &str, edit: impl FnOnce(&mut Value)) -> Result<Shard, MergeError> {
    let mut v: Value = serde_json::from_str(&s.to_json()).unwrap();
    edit(&mut v);
    Shard::from_json(&v.to_string(), name)
}

/// Every way a set of shards can fail to be one run is refused with its own error, and
/// the message is the one `cascade merge` has always printed. Slices of 301 trials in 3:
/// 0..100, 100..200, 200..301.
#[test]
fn merge_refuses_what_is_not_one_run() {
    let mc = shard_run();
    let s: Vec<Shard> = (0..3).map(|i| mc.run_shard(i, 3, None).unwrap()).collect();
    let named = |v: &[(&str, &Shard)]| {
        let v: Vec<(&str, Shard)> = v.iter().map(|(n, s)| (*n, (*s).clone())).collect();
        noise::merge_named(&v).unwrap_err()
    };
    let (a, b, c) = (&s[0], &s[1], &s[2]);
    let check = |e: MergeError, want: MergeError, text: &str| {
        assert_eq!(e, want);
        assert_eq!(e.to_string(), text);
    };

    // nothing to add
    check(
        noise::merge(&[]).unwrap_err(),
        MergeError::NoShards,
        "no shards to merge",
    );

    // the last slice is absent: trials 200..301 are in no shard
    check(
        named(&[("a", a), ("b", b)]),
        MergeError::Missing {
            start: 200,
            end: 301,
        },
        "trials 200..301 are missing: give every shard of the run",
    );
    // the first slice is absent: the coverage starts at 100, not 0
    check(
        named(&[("c", c), ("b", b)]),
        MergeError::Missing { start: 0, end: 100 },
        "trials 0..100 are missing: give every shard of the run",
    );
    // unnamed shards are named by their slice
    assert_eq!(
        noise::merge(&[a.clone(), a.clone()])
            .unwrap_err()
            .to_string(),
        "shard 0/3 is given twice (shard 0/3)"
    );

    // the same slice twice
    check(
        named(&[("a", a), ("b", b), ("a2", a), ("c", c)]),
        MergeError::GivenTwice {
            file: "a2".into(),
            index: 0,
            count: 3,
        },
        "shard 0/3 is given twice (a2)",
    );

    // a shard that claims index 1 but holds trials 0..100 is not slice 1/3 (100..200)
    let overlap = edited(a, "o", |v| v["shard"]["index"] = 1.into()).unwrap();
    check(
        named(&[("a", a), ("o", &overlap), ("c", c)]),
        MergeError::WrongSlice {
            file: "o".into(),
            index: 1,
            count: 3,
            start: 0,
            end: 100,
            trials: 301,
        },
        "o: trials 0..100 are not shard 1/3 of 301 trials",
    );
    // an index at or beyond the count
    let beyond = edited(c, "i", |v| v["shard"]["index"] = 3.into()).unwrap();
    check(
        named(&[("a", a), ("b", b), ("i", &beyond)]),
        MergeError::NoSuchSlice {
            file: "i".into(),
            index: 3,
            count: 3,
        },
        "i: there is no shard 3/3: the index must be below the count",
    );

    // another seed is another run
    let j = juggle("3", 0.25, 0.65, quad());
    let other = MonteCarlo::builder()
        .noise(sigmas(0.04, 0.03, 1.0))
        .criteria(ball(0.02))
        .trials(301)
        .throws(150)
        .seed(4)
        .build(&j)
        .unwrap()
        .run_shard(2, 3, None)
        .unwrap();
    check(
        named(&[("a", a), ("b", b), ("x", &other)]),
        MergeError::DifferentRuns {
            first: "a".into(),
            other: "x".into(),
        },
        "a and x come from different runs (their parameters or seeds differ)",
    );
    // so is another noise level (the bounds over σ differ too)
    let louder = edited(c, "y", |v| v["parameters"]["sigma_time_s"] = 0.05.into()).unwrap();
    assert!(matches!(
        named(&[("a", a), ("b", b), ("y", &louder)]),
        MergeError::DifferentRuns { .. }
    ));

    // the same run cut in 2 cannot be mixed with it cut in 3
    let half = mc.run_shard(1, 2, None).unwrap();
    check(
        named(&[("a", a), ("h", &half)]),
        MergeError::DifferentCounts {
            first: "a".into(),
            first_count: 3,
            other: "h".into(),
            count: 2,
        },
        "h is a shard of 2 but a of 3",
    );

    // totals of 101 trials in a slice of 100
    let more = edited(b, "t", |v| v["totals"]["trials"] = 101.into()).unwrap();
    check(
        named(&[("a", a), ("t", &more), ("c", c)]),
        MergeError::TotalsMismatch { file: "t".into() },
        "t: not a montecarlo shard (totals do not match the slice)",
    );
    // failures counted at 149 throws in a run of 150
    let short = edited(b, "t", |v| {
        v["totals"]["failures_at"].as_array_mut().unwrap().pop();
    })
    .unwrap();
    assert!(matches!(
        named(&[("a", a), ("t", &short), ("c", c)]),
        MergeError::TotalsMismatch { .. }
    ));
    // 1000 more failures at throw 0 than the causes count (and than trials ran): the
    // survival curve would fall below 0
    let extra = edited(b, "t", |v| {
        let f = &mut v["totals"]["failures_at"][0];
        *f = (f.as_u64().unwrap() + 1000).into();
    })
    .unwrap();
    assert!(matches!(
        named(&[("a", a), ("t", &extra), ("c", c)]),
        MergeError::Inconsistent { .. }
    ));
    // a histogram of 5 bins instead of 82
    let bins = edited(b, "t", |v| {
        v["totals"]["timing"]["counts"] = vec![0; 5].into()
    })
    .unwrap();
    check(
        named(&[("a", a), ("t", &bins), ("c", c)]),
        MergeError::Malformed {
            file: "t".into(),
            what: "counts".into(),
        },
        "t: not a montecarlo shard (counts)",
    );
}

/// Documents that are not shards of this format are refused when read, naming the
/// document and what is wrong, as `cascade merge` has always said.
#[test]
fn shard_documents_are_checked_when_read() {
    let mc = shard_run();
    let a = mc.run_shard(0, 3, None).unwrap();
    // the document reads back as it was
    assert_eq!(Shard::from_json(&a.to_json(), "a").unwrap(), a);
    let e = Shard::from_json("this is not json", "n.json").unwrap_err();
    assert_eq!(
        e.to_string(),
        "n.json: not JSON: expected ident at line 1 column 2"
    );
    assert!(matches!(e, MergeError::NotJson { .. }));
    for (name, text) in [
        ("f.json", r#"{"hello": 1}"#.to_string()),
        ("v.json", {
            let mut v: Value = serde_json::from_str(&a.to_json()).unwrap();
            v["version"] = 2.into();
            v.to_string()
        }),
        (
            "g.json",
            a.to_json()
                .replace("cascade-montecarlo-shard", "another-format"),
        ),
    ] {
        let e = Shard::from_json(&text, name).unwrap_err();
        assert_eq!(e, MergeError::WrongFormat { file: name.into() });
        assert_eq!(
            e.to_string(),
            format!("{name}: not a montecarlo shard (format)")
        );
    }
    // a missing member is named
    let e = edited(&a, "m", |v| {
        v["totals"]["timing"]
            .as_object_mut()
            .unwrap()
            .remove("sum_q");
    })
    .unwrap_err();
    assert_eq!(e.to_string(), "m: not a montecarlo shard (sum_q)");
    // the causes are three numbers: reach, hand busy, collision
    let e = edited(&a, "m", |v| v["totals"]["by_cause"] = vec![1, 2].into()).unwrap_err();
    assert_eq!(
        e,
        MergeError::Malformed {
            file: "m".into(),
            what: "by_cause".into()
        }
    );
    // a 128-bit sum is a decimal string
    let e = edited(&a, "m", |v| v["totals"]["throws_completed"] = "12x".into()).unwrap_err();
    assert!(matches!(e, MergeError::Malformed { .. }), "{e}");
}

/// A sweep point is the whole run at that value: the same integers as a run built with
/// that noise. The bounds beside it are the first value's, without release-time σ.
#[test]
fn sweep_points_are_runs() {
    let j = juggle("3", 0.25, 0.65, quad());
    let base = sigmas(0.0, 0.03, 1.0);
    let build = |noise: Noise| {
        MonteCarlo::builder()
            .noise(noise)
            .criteria(ball(0.02))
            .trials(120)
            .throws(100)
            .seed(5)
            .build(&j)
            .unwrap()
    };
    let values = [0.0, 0.03, 0.08];
    let sweep = build(base).sweep(Level::SigmaTime, &values, None).unwrap();
    assert_eq!(sweep.sweep.points.len(), 3);
    for (p, &v) in sweep.sweep.points.iter().zip(&values) {
        let run = build(base.with_sigma_time_s(v).unwrap()).run(None).unwrap();
        assert_eq!(p.value, v);
        assert_eq!(p.failed_trials, run.failed_trials);
        assert_eq!(p.failures_by_cause, run.failures_by_cause);
        assert_eq!(p.mean_throws_to_failure, run.mean_throws_to_failure);
        assert_eq!(p.median_throws_to_failure, run.median_throws_to_failure);
        assert_eq!(p.survival_at_end, *run.survival.last().unwrap());
        assert_eq!(p.timing_error_sd_s, run.timing_error_s.sd);
    }
    let m: Vec<f64> = sweep
        .sweep
        .points
        .iter()
        .map(|p| p.mean_throws_to_failure.unwrap())
        .collect();
    assert!(m[2] < m[0], "more release noise, fewer throws: {m:?}");
    let b = &sweep.first_order_bounds[0];
    assert_eq!(b.bound_over_sigma[0], None);
    assert_eq!(b.bound_over_sigma[1], Some(b.first_order.speed_m_s / 0.03));
    // the swept member reads "swept"; the others keep their values
    let v = serde_json::to_value(&sweep).unwrap();
    assert_eq!(v["parameters"]["sigma_time_s"], "swept");
    assert_eq!(v["parameters"]["sigma_speed_m_s"], 0.03);
    assert_eq!(v["sweep"]["parameter"], "sigma_time_s");
    // every value is checked before any trial runs, as its level's parameter
    let e = build(base)
        .sweep(Level::SigmaAngle, &[1.0, 361.0], None)
        .unwrap_err();
    assert!(
        matches!(e, NoiseError::Param(p) if p.parameter == Param::SigmaAngle && p.value == 361.0)
    );
}

/// The progress counter is incremented once per finished trial: K for a run, its slice
/// for a shard, K per point for a sweep.
#[test]
fn progress_counts_trials() {
    use std::sync::atomic::{AtomicU64, Ordering};
    let mc = shard_run();
    let done = AtomicU64::new(0);
    mc.run_shard(2, 3, Some(&done)).unwrap();
    assert_eq!(done.load(Ordering::Relaxed), 101);
    mc.sweep(Level::SigmaSpeed, &[0.0, 0.01], Some(&done))
        .unwrap();
    assert_eq!(done.load(Ordering::Relaxed), 101 + 2 * 301);
}

/// `MonteCarlo<M>` with a model of one's own runs the same trials, to the last integer,
/// as `MonteCarlo<Model>` with the built-in model it wraps and the same ball radius (the
/// same trait calls give the same bits); its parameters name it and its ball.
#[test]
fn any_flight_model_runs_the_monte_carlo() {
    let ideal = Ideal::new(G).unwrap();
    let timing = Timing::new(0.25, Dwell::Ratio(0.3)).unwrap();
    let pattern = || Siteswap::parse("531").unwrap().validate().unwrap();
    let own = Juggle::new(pattern(), timing, Hands::default(), OwnModel(ideal, 0.015)).unwrap();
    let built_in = Juggle::new(pattern(), timing, Hands::default(), Model::Ideal(ideal)).unwrap();
    let b = MonteCarlo::builder()
        .noise(sigmas(0.02, 0.03, 1.0))
        .trials(200)
        .throws(300)
        .seed(8);
    let mine = b.build(&own).unwrap().run(None).unwrap();
    let theirs = b
        .clone()
        .criteria(ball(0.015))
        .build(&built_in)
        .unwrap()
        .run(None)
        .unwrap();
    assert_eq!(mine.totals(), theirs.totals());
    assert!(mine.failed_trials > 0, "the noise should drop some trials");
    assert_eq!(mine.parameters.ball_radius_m, 0.015);
    assert_eq!(mine.parameters.model["model"], "own");
    assert_eq!(theirs.parameters.model["model"], "ideal");
}

/// Three valid shards of a small run: 0/2, 1/2 and the whole run, 0/1.
fn two_shards() -> Vec<Shard> {
    let j = juggle("3", 0.25, 0.65, ideal());
    let mc = MonteCarlo::builder()
        .noise(sigmas(0.03, 0.0, 0.0))
        .criteria(ball(0.02))
        .trials(41)
        .throws(30)
        .seed(9)
        .build(&j)
        .unwrap();
    let mut s: Vec<Shard> = (0..2).map(|i| mc.run_shard(i, 2, None).unwrap()).collect();
    s.push(mc.run_shard(0, 1, None).unwrap());
    s
}

/// Every JSON pointer in `v` (objects' members and arrays' elements, at every depth).
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = format!("{at}/{}", k.replace('~', "~0").replace('/', "~1"));
                pointers(x, p.clone(), out);
                out.push(p);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                let p = format!("{at}/{i}");
                pointers(x, p.clone(), out);
                out.push(p);
            }
        }
        _ => {}
    }
}

/// One edit of a shard document: member `pick` (of all), set to a value of kind `kind`
/// made from `n`, or removed; kind 9 cuts the text at `n` instead.
fn mutate(text: &str, pick: usize, kind: u8, n: u64) -> String {
    let mut v: Value = serde_json::from_str(text).unwrap();
    let mut all = Vec::new();
    pointers(&v, String::new(), &mut all);
    let ptr = &all[pick % all.len()];
    let new: Option<Value> = match kind {
        0 => Some(n.into()),
        1 => Some(u64::MAX.into()),
        2 => Some((-(n as i64 % 1000)).into()),
        3 => Some(n.to_string().into()),
        4 => Some(Value::Null),
        5 => Some((n as f64 * 1e300).into()),
        6 => Some(format!("-{n}").into()),
        7 => Some(vec![n; (n % 90) as usize].into()),
        9 => {
            let cut = (n as usize) % (text.len() + 1);
            return text[..cut].to_string();
        }
        _ => None,
    };
    match new {
        Some(x) => *v.pointer_mut(ptr).unwrap() = x,
        None => {
            let (parent, key) = ptr.rsplit_once('/').unwrap();
            match v.pointer_mut(parent).unwrap() {
                Value::Object(m) => {
                    m.remove(&key.replace("~1", "/").replace("~0", "~"));
                }
                Value::Array(a) => {
                    a.remove(key.parse::<usize>().unwrap());
                }
                _ => unreachable!(),
            }
        }
    }
    v.to_string()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(400))]

    /// A valid shard document with one or two members changed (any number, a huge one,
    /// a negative one, a string, null, a float, an array, removed) or cut short: reading
    /// it never panics; any shard read, merged with the other valid one, gives either a
    /// typed error or a run whose numbers are consistent ([`assert_run_is_consistent`]).
    #[test]
    fn mutated_shards_merge_consistently_or_not_at_all(
        which in 0usize..3,
        edits in proptest::collection::vec((0usize..10_000, 0u8..10, proptest::prelude::any::<u64>()), 1..3),
    ) {
        let shards = two_shards();
        let mut text = shards[which].to_json();
        for (pick, kind, n) in edits {
            if serde_json::from_str::<Value>(&text).is_err() {
                break;
            }
            text = mutate(&text, pick, kind, n);
        }
        let Ok(s) = Shard::from_json(&text, "m") else {
            return Ok(());
        };
        // what was read is written and read back
        let back = Shard::from_json(&s.to_json(), "back").unwrap();
        proptest::prop_assert_eq!(back.slice(), s.slice());
        // with the other half (or alone: the whole run)
        let mut set = shards[..2].to_vec();
        set[which.min(1)] = s.clone();
        for set in [set, vec![s]] {
            match noise::merge(&set) {
                Ok(run) => assert_run_is_consistent(&run),
                Err(e) => {
                    proptest::prop_assert!(!e.to_string().is_empty());
                }
            }
        }
    }
}

/// The unedited shards pass the same checks (so the property above is not empty), and
/// counts that would wrap when added are refused with their own error.
#[test]
fn valid_shards_pass_and_wrapping_sums_are_refused() {
    let s = two_shards();
    let run = noise::merge(&s[..2]).unwrap();
    assert_run_is_consistent(&run);
    assert_eq!(run.trials, 41);
    assert_eq!(noise::merge(&s[2..]).unwrap(), run);
    let s = &s[..2];
    // a run of u64::MAX trials cut in 2, each half with 2^63 trials that all fail at
    // throw 0 is self-consistent, but the histogram counts of the halves overflow
    let wrap = |trials: u64, v: &mut Value| {
        let sl = &mut v["shard"];
        let half = u64::MAX / 2;
        let (start, end) = if sl["index"] == 0 {
            (0, half)
        } else {
            (half, u64::MAX)
        };
        sl["trials_start"] = start.into();
        sl["trials_end"] = end.into();
        v["parameters"]["trials"] = trials.into();
        let n = end - start;
        let t = &mut v["totals"];
        t["trials"] = n.into();
        t["by_cause"] = vec![n, 0, 0].into();
        let mut f = vec![0u64; 30];
        f[0] = n;
        t["failures_at"] = f.into();
        t["throws_completed"] = "0".into();
        let mut c = vec![0u64; noise::BINS + 2];
        c[1] = u64::MAX - 1;
        t["timing"]["counts"] = c.into();
        t["timing"]["sum_q"] = "0".into();
        t["timing"]["sum_sq_q"] = "0".into();
    };
    let edited: Vec<Shard> = s
        .iter()
        .map(|x| {
            let mut v: Value = serde_json::from_str(&x.to_json()).unwrap();
            wrap(u64::MAX, &mut v);
            Shard::from_json(&v.to_string(), "w").unwrap()
        })
        .collect();
    // (the first-order bounds and other parameters are unchanged: one run)
    let e = noise::merge(&edited).unwrap_err();
    assert_eq!(
        e,
        MergeError::Overflow {
            file: "shard 1/2".into()
        }
    );
    assert_eq!(
        e.to_string(),
        "shard 1/2: its counts added to the others' overflow"
    );
}
