//! Aiming throughput. Run: `cargo bench -p cascade --bench aim`.
//!
//! `batch_*` aim 100 000 juggling throws (release and catch points a hand's width
//! apart, at different depths and heights, flight times 0.3-1.5 s) on all cores with
//! rayon, so the reported time divided by 1e5 is the cost per aim with both cores busy;
//! `single_*` time one aim.

use cascade::flight::{Ideal, QuadraticDrag, Space, Vec3};
use divan::{black_box, Bencher};
use rayon::prelude::*;

fn main() {
    divan::main();
}

#[allow(dead_code)] // the launch set is the flight benches'
mod common;

use common::BATCH;

/// (from, to, flight time) spread over juggling throws (a deterministic sequence).
fn targets(n: usize) -> Vec<(Vec3, Vec3, f64)> {
    (0..n)
        .map(|i| {
            let f = i as f64 / n as f64;
            let g = ((i * 7919) % n) as f64 / n as f64;
            let h = ((i * 104_729) % n) as f64 / n as f64;
            let from = [-0.2 - 0.2 * g, 1.0 + 0.1 * h, 0.05 * (g - 0.5)];
            let to = [0.2 + 0.2 * h, 0.9 + 0.2 * g, -0.05 * (h - 0.5)];
            (from, to, 0.3 + 1.2 * f)
        })
        .collect()
}

fn batch<M: cascade::flight::FlightModel>(bencher: Bencher, space: Space<M>) {
    let ts = targets(BATCH);
    bencher
        .counter(divan::counter::ItemsCount::new(BATCH))
        .bench(|| {
            ts.par_iter()
                .map(|(a, b, t)| space.aim(*a, *b, black_box(*t)).unwrap().speed_m_s)
                .sum::<f64>()
        });
}

fn beanbag() -> QuadraticDrag {
    QuadraticDrag::new(9.80665, 0.0078).unwrap()
}

#[divan::bench]
fn single_quadratic(bencher: Bencher) {
    let space = Space::new(beanbag());
    let ts = targets(1024);
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        let (a, b, t) = ts[i];
        space.aim(a, b, black_box(t)).unwrap()
    });
}

#[divan::bench(sample_count = 20)]
fn batch_ideal(b: Bencher) {
    batch(b, Space::new(Ideal::new(9.80665).unwrap()));
}

#[divan::bench(sample_count = 20)]
fn batch_quadratic(b: Bencher) {
    batch(b, Space::new(beanbag()));
}

/// The same under a 3 m/s side wind with a 0.5 m/s updraft.
#[divan::bench(sample_count = 20)]
fn batch_quadratic_wind(b: Bencher) {
    batch(b, Space::new(beanbag()).with_wind([0.0, 0.5, 3.0]).unwrap());
}

/// Both launches of a given speed (the low throw and the lob) for one juggling target:
/// a root search over the flight time, each probe a fixed-time aim.
#[divan::bench(sample_count = 20)]
fn single_at_speed_quadratic(bencher: Bencher) {
    let space = Space::new(beanbag());
    let ts = targets(64);
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) & 63;
        let (a, b, _) = ts[i];
        space.aim_at_speed(a, b, black_box(6.0)).unwrap()
    });
}
