//! Throughput of `Space::flights` (flights in space, the call behind `cascade flights`
//! with space columns and the Python package's `flights`), to set the Python figure
//! beside: `cargo run --release -p cascade --example space_batch [N]`.
//!
//! The launches of the benches (2-8 m/s, 40°-85°, b = 0.0078 1/m), caught at release
//! height, in chunks of 2048 on all cores, each launch made from its degrees as the
//! Python call makes it.

use cascade::flight::space::{Flight3, Launch3, Space};
use cascade::flight::{FlightError, Ideal, Model, QuadraticDrag};
use rayon::prelude::*;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse::<f64>().ok())
        .map_or(1_000_000, |x| x as usize);
    let speed: Vec<f64> = (0..n)
        .map(|i| 2.0 + 6.0 * ((i * 7919) % 1000) as f64 / 1000.0)
        .collect();
    let angle: Vec<f64> = (0..n)
        .map(|i| 40.0 + 45.0 * ((i * 104_729) % 997) as f64 / 997.0)
        .collect();
    for (name, model) in [
        ("ideal", Model::Ideal(Ideal::new(9.80665).unwrap())),
        (
            "quadratic drag (hodograph)",
            Model::Quadratic(QuadraticDrag::new(9.80665, 0.0078).unwrap()),
        ),
    ] {
        let space = Space::new(model);
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let t = Instant::now();
            let sum: f64 = (0..n)
                .into_par_iter()
                .step_by(2048)
                .map(|start| {
                    let end = (start + 2048).min(n);
                    let throws: Vec<(Launch3, f64)> = (start..end)
                        .map(|k| (Launch3::from_degrees(speed[k], angle[k], 0.0).unwrap(), 0.0))
                        .collect();
                    let mut out: Vec<Result<Flight3, FlightError>> =
                        vec![Ok(Flight3::default()); throws.len()];
                    space.flights(&throws, &mut out);
                    out.iter()
                        .map(|f| f.as_ref().map_or(0.0, |f| f.range_m()))
                        .sum::<f64>()
                })
                .sum();
            std::hint::black_box(sum);
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!(
            "Space::flights, {name}: {:.2} M flights/s (fastest of 5, {n} throws)",
            n as f64 / best / 1e6
        );
    }
}
