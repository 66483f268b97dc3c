//! Monte Carlo throughput: simulated throws per second on all cores, quadratic drag
//! (hodograph) and the collision check. Run: `cargo bench -p cascade --bench noise`.
//!
//! A realistic 3-ball cascade (beat 0.25 s, dwell ratio 0.65, b = 0.0078 1/m, ball
//! radius 32.5 mm) with small noise (σ_t = 2 ms, σ_u = 5 mm/s, σ_θ = 0.2°) so that trials
//! run their full length: 64 trials × 2000 throws = 128 000 throws per iteration; the
//! reported item rate is throws per second. The same in space: hands at depths ∓0.05 m
//! and an azimuth σ of 0.2°.

use cascade::flight::{Model, QuadraticDrag};
use cascade::noise::{MonteCarlo, Noise};
use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
use cascade::pattern::siteswap::Siteswap;
use divan::Bencher;

fn main() {
    divan::main();
}

const TRIALS: u64 = 64;
const THROWS: u64 = 2000;

/// The bench run on `hands`, with azimuth σ `sigma_azimuth_deg`.
fn bench_run(bencher: Bencher, hands: Hands, sigma_azimuth_deg: f64) {
    let model = Model::Quadratic(QuadraticDrag::new(9.80665, 0.0078).unwrap());
    let timing = Timing::new(0.25, Dwell::Ratio(0.65)).unwrap();
    let juggle = Juggle::new(
        Siteswap::parse("3").unwrap().validate().unwrap(),
        timing,
        hands,
        model,
    )
    .unwrap();
    let noise = Noise::default()
        .with_sigma_time_s(0.002)
        .and_then(|n| n.with_sigma_speed_m_s(0.005))
        .and_then(|n| n.with_sigma_angle_deg(0.2))
        .and_then(|n| n.with_sigma_azimuth_deg(sigma_azimuth_deg))
        .unwrap();
    let mc = MonteCarlo::builder()
        .noise(noise)
        .throws(THROWS)
        .seed(1)
        .build(&juggle)
        .unwrap();
    let t = mc.run_trials(0..TRIALS, None);
    assert_eq!(t.failed(), 0, "the bench noise should not end trials early");
    bencher
        .counter(divan::counter::ItemsCount::new(TRIALS * THROWS))
        .bench(|| mc.run_trials(0..TRIALS, None).trials);
}

#[divan::bench(sample_count = 10)]
fn cascade_3_quadratic_drag(bencher: Bencher) {
    bench_run(bencher, Hands::default(), 0.0);
}

#[divan::bench(sample_count = 10)]
fn cascade_3_quadratic_drag_3d(bencher: Bencher) {
    let hands = Hands::builder()
        .depth_offset_m([-0.05, 0.05])
        .build()
        .unwrap();
    bench_run(bencher, hands, 0.2);
}
