//! Siteswap analysis: validity, balls, states and orbits of a few patterns, and why the
//! invalid ones fail, told apart by matching the typed reason.
//! Run: `cargo run -p cascade --example siteswap_states`.

use cascade::pattern::siteswap::{InvalidSiteswap, Siteswap};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for p in ["3", "531", "51", "(4,2x)*", "[43]23", "432", "54", "(3,3)"] {
        match Siteswap::parse(p)?.validate() {
            Ok(v) => {
                let orbits: Vec<String> = v
                    .orbits()
                    .iter()
                    .map(|o| format!("{} ({})", o.throws.join(""), o.balls))
                    .collect();
                println!(
                    "{p:>8}: {} balls, states {}, orbits {}",
                    v.balls(),
                    v.states().join("→"),
                    orbits.join(", ")
                );
            }
            Err(e) => {
                let kind = match &e {
                    InvalidSiteswap::FractionalAverage { .. } => "no whole number of balls",
                    InvalidSiteswap::Collision { throws, .. } => {
                        if throws.len() > 2 {
                            "several balls collide"
                        } else {
                            "two balls collide"
                        }
                    }
                    InvalidSiteswap::OddSynchronousThrow { .. } => "odd synchronous throw",
                    _ => "unbalanced landings",
                };
                println!("{p:>8}: invalid ({kind}): {e}");
            }
        }
    }
    Ok(())
}
