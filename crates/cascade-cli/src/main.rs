//! `cascade`: the command-line shell over the cascade library.
//!
//! Argument parsing, validation of raw values into library types, and printing live
//! here; all physics lives in the `cascade` crate. Every failure prints one message on
//! stderr and exits with code 2 (clap's own usage errors also exit 2).

mod design;
mod flags;
mod flights;
mod lagrange;
mod model_flags;
mod montecarlo;
mod output;
mod reproduce;
mod rhythm_flags;
mod schedule;
mod siteswap;
mod stability;
mod throw;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// The physics of juggling and rhythmic throwing.
///
/// SI units throughout: metres, seconds, kilograms; angles in degrees on the command
/// line. Gravity defaults to standard gravity, 9.80665 m/s².
#[derive(Parser, Debug)]
#[command(name = "cascade", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Fly one throw and print its flight time, apex, range and landing.
    Throw(throw::ThrowArgs),
    /// Fly every throw of a CSV file (columns speed_m_s, angle_deg) and write the results.
    Flights(flights::FlightsArgs),
    /// Positions of every ball of an n-ball cascade over time.
    Schedule(schedule::ScheduleArgs),
    /// Synchronization, the paper's stability conditions and tolerance bounds.
    Stability(stability::StabilityArgs),
    /// The ideal and drag-corrected launch a rhythm needs.
    Design(design::DesignArgs),
    /// Equations of motion from a Lagrangian and a dissipation function, integrated.
    Lagrange(lagrange::LagrangeArgs),
    /// Siteswap notation: validity, balls, states, orbits (exit 0 valid, 1 invalid, 2 unreadable).
    Siteswap(siteswap::SiteswapArgs),
    /// A siteswap flown with real physics: launches, dwell timing, collisions.
    Pattern(siteswap::PatternArgs),
    /// Regenerate the paper's Table 1, Figures 1-11 and errata into a folder.
    Reproduce(reproduce::ReproduceArgs),
    /// Monte Carlo survival of a pattern under motor noise, beside the paper's bounds.
    Montecarlo(Box<montecarlo::MonteCarloArgs>),
    /// Combine the shard files of one montecarlo run into its result.
    Merge(montecarlo::MergeArgs),
}

/// An error for the user: the message is printed as it is, and the exit code is 2.
#[derive(Debug)]
pub struct UserError(pub String);

impl std::fmt::Display for UserError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl<E: std::error::Error + 'static> From<E> for UserError {
    /// A library error; a parameter out of range is reported under its flag's name
    /// ([`flags::FLAGS`]).
    fn from(e: E) -> Self {
        flags::user_error(&e, &[])
    }
}

fn run(cli: Cli) -> Result<u8, UserError> {
    match cli.command {
        Command::Siteswap(a) => return siteswap::run_siteswap(a),
        Command::Pattern(a) => siteswap::run_pattern(a),
        Command::Throw(a) => throw::run(a),
        Command::Flights(a) => flights::run(a),
        Command::Schedule(a) => schedule::run(a),
        Command::Stability(a) => stability::run(a),
        Command::Design(a) => design::run(a),
        Command::Lagrange(a) => lagrange::run(a),
        Command::Reproduce(a) => reproduce::run(a),
        Command::Montecarlo(a) => montecarlo::run(*a),
        Command::Merge(a) => montecarlo::merge(a),
    }?;
    Ok(0)
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
