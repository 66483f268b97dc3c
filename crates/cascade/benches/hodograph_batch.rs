//! Batched hodograph throughput. Run: `cargo bench -p cascade --bench hodograph_batch`.
//!
//! The same 100 000 launches as `flights.rs` (2-8 m/s, 40°-85°, b = 0.0078 1/m), flown
//! through [`Hodograph::flights`] (back to release height) and [`Hodograph::flights_to`]
//! (each to its own catch height, 0.05-0.4 m below the release) in chunks of 1024 on all
//! cores with rayon; the timed work includes turning each `Launch` into (vx, vy), as
//! `flights.rs` does, so the numbers compare with `batch_quadratic_hodograph` there.

use cascade::flight::{Flight, FlightError, Hodograph, Launch, PlanarFlight};
use divan::{black_box, Bencher};
use rayon::prelude::*;

fn main() {
    divan::main();
}

mod common;

use common::{launches, BATCH};
const CHUNK: usize = 1024;
const G: f64 = 9.80665;
const B: f64 = 0.0078;

fn fly_chunk(h: &Hodograph, ls: &[Launch]) -> f64 {
    let v: Vec<(f64, f64)> = ls.iter().map(|l| (l.vx_m_s(), l.vy_m_s())).collect();
    let mut out = vec![Flight::default(); v.len()];
    h.flights(G, black_box(B), &v, &mut out);
    out.iter().map(|f| f.flight_time_s).sum()
}

/// The catch height of launch i: 0.05 to 0.4 m below the release, in a sequence that
/// does not repeat with the launches' own.
fn catch_height(i: usize) -> f64 {
    -0.05 - 0.35 * ((i * 104_729) % 1000) as f64 / 1000.0
}

fn fly_chunk_to(h: &Hodograph, ls: &[Launch], first: usize) -> f64 {
    let v: Vec<(f64, f64, f64)> = ls
        .iter()
        .enumerate()
        .map(|(i, l)| (l.vx_m_s(), l.vy_m_s(), catch_height(first + i)))
        .collect();
    let mut out: Vec<Result<PlanarFlight, FlightError>> =
        vec![Ok(PlanarFlight::default()); v.len()];
    h.flights_to(G, black_box(B), &v, &mut out);
    out.iter()
        .map(|f| f.as_ref().map_or(0.0, |f| f.flight_time_s))
        .sum()
}

#[divan::bench(sample_count = 20)]
fn batch_flights_api(bencher: Bencher) {
    let ls = launches(BATCH);
    let h = Hodograph::default();
    bencher
        .counter(divan::counter::ItemsCount::new(BATCH))
        .bench(|| ls.par_chunks(CHUNK).map(|c| fly_chunk(&h, c)).sum::<f64>());
}

#[divan::bench(sample_count = 20)]
fn batch_flights_to_catch_height(bencher: Bencher) {
    let ls = launches(BATCH);
    let h = Hodograph::default();
    bencher
        .counter(divan::counter::ItemsCount::new(BATCH))
        .bench(|| {
            ls.par_chunks(CHUNK)
                .enumerate()
                .map(|(k, c)| fly_chunk_to(&h, c, k * CHUNK))
                .sum::<f64>()
        });
}

#[divan::bench(sample_count = 20)]
fn one_core_flights_api(bencher: Bencher) {
    let ls = launches(CHUNK);
    let h = Hodograph::default();
    bencher
        .counter(divan::counter::ItemsCount::new(CHUNK))
        .bench_local(|| fly_chunk(&h, &ls));
}

#[divan::bench(sample_count = 20)]
fn one_core_flights_to_catch_height(bencher: Bencher) {
    let ls = launches(CHUNK);
    let h = Hodograph::default();
    bencher
        .counter(divan::counter::ItemsCount::new(CHUNK))
        .bench_local(|| fly_chunk_to(&h, &ls, 0));
}

#[divan::bench(sample_count = 20)]
fn one_core_single_calls(bencher: Bencher) {
    let ls = launches(CHUNK);
    let h = Hodograph::default();
    bencher
        .counter(divan::counter::ItemsCount::new(CHUNK))
        .bench_local(|| {
            ls.iter()
                .map(|l| {
                    h.flight(G, black_box(B), l.vx_m_s(), l.vy_m_s())
                        .flight_time_s
                })
                .sum::<f64>()
        });
}

#[divan::bench(sample_count = 20)]
fn one_core_single_flight_to(bencher: Bencher) {
    let ls = launches(CHUNK);
    let h = Hodograph::default();
    bencher
        .counter(divan::counter::ItemsCount::new(CHUNK))
        .bench_local(|| {
            ls.iter()
                .enumerate()
                .map(|(i, l)| {
                    h.flight_to(G, black_box(B), l.vx_m_s(), l.vy_m_s(), catch_height(i))
                        .map_or(0.0, |f| f.flight_time_s)
                })
                .sum::<f64>()
        });
}
