//! Flight-model throughput. Run: `cargo bench -p cascade --bench flights`.
//!
//! `single_*` time one flight summary; `batch_*` fly 100 000 launches spread over juggling
//! speeds (2-8 m/s) and angles (40°-85°) on all cores with rayon, so the reported time
//! divided by 1e5 is the cost per flight with both cores busy. `batch_wind_*` fly the
//! same launches in space ([`Space::flights`], chunks of 1024) under quadratic drag with a
//! wind: a horizontal one (each flight is the hodograph's in the air's frame) and a
//! vertical one (the integrator, whose catch condition the updraft moves).

use cascade::flight::{
    Flight3, FlightModel, Ideal, Launch3, LinearDrag, QuadraticDrag, QuadraticMethod, Space,
};
use cascade::integrate::Settings;
use divan::{black_box, Bencher};
use rayon::prelude::*;

fn main() {
    divan::main();
}

mod common;

use common::{launches, BATCH};

fn batch<M: FlightModel>(bencher: Bencher, model: M) {
    let ls = launches(BATCH);
    bencher
        .counter(divan::counter::ItemsCount::new(BATCH))
        .bench(|| {
            ls.par_iter()
                .map(|l| model.flight(black_box(l)).unwrap().flight_time_s)
                .sum::<f64>()
        });
}

fn single<M: FlightModel>(bencher: Bencher, model: M) {
    let ls = launches(1024);
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) & 1023;
        model.flight(black_box(&ls[i])).unwrap()
    });
}

fn quadratic() -> QuadraticDrag {
    QuadraticDrag::new(9.80665, 0.0078).unwrap()
}

fn integrator() -> QuadraticDrag {
    quadratic().with_method(QuadraticMethod::Integrator(Settings::default()))
}

#[divan::bench]
fn single_ideal(b: Bencher) {
    single(b, Ideal::new(9.80665).unwrap());
}

#[divan::bench]
fn single_linear(b: Bencher) {
    single(b, LinearDrag::new(9.80665, 0.05).unwrap());
}

#[divan::bench]
fn single_quadratic_hodograph(b: Bencher) {
    single(b, quadratic());
}

#[divan::bench]
fn single_quadratic_integrator(b: Bencher) {
    single(b, integrator());
}

#[divan::bench(sample_count = 20)]
fn batch_linear(b: Bencher) {
    batch(b, LinearDrag::new(9.80665, 0.05).unwrap());
}

#[divan::bench(sample_count = 20)]
fn batch_quadratic_hodograph(b: Bencher) {
    batch(b, quadratic());
}

/// The same 100 000 flights through `FlightModel::flights` (the hodograph's lockstep
/// kernel) in chunks of 1024 on all cores, as `cascade flights` runs them.
#[divan::bench(sample_count = 20)]
fn batch_quadratic_hodograph_batched(bencher: Bencher) {
    let model = quadratic();
    let ls = launches(BATCH);
    bencher
        .counter(divan::counter::ItemsCount::new(BATCH))
        .bench(|| {
            ls.par_chunks(1024)
                .map(|c| {
                    let mut out = vec![Ok(cascade::flight::Flight::default()); c.len()];
                    model.flights(black_box(c), &mut out);
                    out.iter()
                        .map(|f| f.as_ref().unwrap().flight_time_s)
                        .sum::<f64>()
                })
                .sum::<f64>()
        });
}

#[divan::bench(sample_count = 10)]
fn batch_quadratic_integrator(b: Bencher) {
    batch(b, integrator());
}

/// At rtol = atol = 1e-11, which still meets 1e-10 on the reference flights
/// (tests/reference.rs).
#[divan::bench(sample_count = 10)]
fn batch_quadratic_integrator_1e11(b: Bencher) {
    batch(
        b,
        quadratic().with_method(QuadraticMethod::Integrator(
            Settings::default().with_tolerance(1e-11, 1e-11).unwrap(),
        )),
    );
}

/// 100 000 flights in space under a wind, through [`Space::flights`] in chunks of 1024 on
/// all cores, caught at `catch_height_m`.
fn batch_wind(bencher: Bencher, wind: [f64; 3], catch_height_m: f64) {
    let space = Space::new(quadratic()).with_wind(wind).unwrap();
    let throws: Vec<(Launch3, f64)> = launches(BATCH)
        .into_iter()
        .map(|l| (Launch3::planar_throw(l), catch_height_m))
        .collect();
    bencher
        .counter(divan::counter::ItemsCount::new(BATCH))
        .bench(|| {
            throws
                .par_chunks(1024)
                .map(|c| {
                    let mut out = vec![Ok(Flight3::default()); c.len()];
                    space.flights(black_box(c), &mut out);
                    out.iter()
                        .map(|f| f.as_ref().unwrap().flight_time_s)
                        .sum::<f64>()
                })
                .sum::<f64>()
        });
}

/// A cross-wind of (2, 0, 1) m/s: the hodograph in the air's frame. Caught at release
/// height: the hodograph's catch heights are its own benchmark's (hodograph_batch.rs).
#[divan::bench(sample_count = 20)]
fn batch_wind_horizontal(b: Bencher) {
    batch_wind(b, [2.0, 0.0, 1.0], 0.0);
}

/// An updraft of 1 m/s with a cross-wind, caught 0.2 m below the release: the integrator.
#[divan::bench(sample_count = 20)]
fn batch_wind_vertical(b: Bencher) {
    batch_wind(b, [1.0, 1.0, 0.5], -0.2);
}
