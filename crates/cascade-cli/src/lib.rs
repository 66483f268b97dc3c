//! The `cascade` command line as a library: the flags of every command, the one library
//! call each makes, and its printing (text or JSON). The `cascade` binary (`main.rs`)
//! only runs [`main_with`]; the Python package runs the same commands through
//! [`embed`], so its dictionaries are the `--json` documents by construction.
//!
//! Argument parsing, validation of raw values into library types, and printing live
//! here; all physics lives in the `cascade` crate. Every failure is one message (the
//! binary prints it on stderr and exits with code 2; clap's own usage errors also exit 2).

mod aim;
pub mod animate;
mod design;
pub mod embed;
mod export;
pub mod fit;
mod flags;
mod flights;
mod generate;
mod gif;
mod lagrange;
pub mod model_flags;
mod montecarlo;
mod output;
mod reproduce;
mod rhythm_flags;
mod robot;
mod schedule;
mod siteswap;
pub mod space_flags;
mod stability;
pub mod throw;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::process::ExitCode;

/// The physics of juggling and rhythmic throwing.
///
/// SI units throughout: metres, seconds, kilograms; angles in degrees on the command
/// line. Gravity defaults to standard gravity, 9.80665 m/s².
#[derive(Parser, Debug)]
#[command(name = "cascade", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The commands. Each one's summary is its `about` (the `cascade --help` list); its
/// Args struct's doc comment, with the examples, is its long help (`cascade CMD --help`),
/// which a doc comment here would replace.
#[derive(Subcommand, Debug)]
pub(crate) enum Command {
    #[command(about = "Fly one throw and print its flight time, apex, range and landing")]
    Throw(throw::ThrowArgs),
    #[command(
        about = "Fly every throw of a CSV file (columns speed_m_s, angle_deg) and write the results"
    )]
    Flights(flights::FlightsArgs),
    #[command(
        about = "Aim a throw: the launch from one point to another in a given time (or at a given speed)"
    )]
    Aim(aim::AimArgs),
    #[command(about = "Positions of every ball of an n-ball cascade over time")]
    Schedule(schedule::ScheduleArgs),
    #[command(about = "Synchronization, the paper's stability conditions and tolerance bounds")]
    Stability(stability::StabilityArgs),
    #[command(about = "The ideal and drag-corrected launch a rhythm needs")]
    Design(design::DesignArgs),
    #[command(
        about = "Equations of motion from a Lagrangian and a dissipation function, integrated"
    )]
    Lagrange(lagrange::LagrangeArgs),
    #[command(
        about = "Siteswap notation: validity, balls, states, orbits (exit 0 valid, 1 invalid, 2 unreadable)"
    )]
    Siteswap(siteswap::SiteswapArgs),
    #[command(about = "A siteswap flown with real physics: launches, dwell timing, collisions")]
    Pattern(siteswap::PatternArgs),
    #[command(
        about = "Every siteswap with given balls, largest throw and period (ground, excited, prime, sync, multiplex, passing)"
    )]
    Generate(generate::GenerateArgs),
    #[command(about = "The shortest throws from one siteswap into another, and back")]
    Transition(generate::TransitionArgs),
    #[command(
        about = "A robot's throw table: release, launch, catch, their Jacobian and the error margins of every throw"
    )]
    Robot(robot::RobotArgs),
    #[command(about = "Write a pattern for Juggling Lab (JML) or Passist (JIF)")]
    Export(export::ExportArgs),
    #[command(
        about = "Read a Juggling Lab (JML) or Passist (JIF) pattern back: its throws and timing"
    )]
    Import(export::ImportArgs),
    #[command(
        about = "Watch a pattern fly: one self-contained HTML viewer (2D, 3D, ladder), or a GIF"
    )]
    Animate(animate::AnimateArgs),
    #[command(
        about = "Fit the model to measured throws: motion-capture tracks to throws and their variability"
    )]
    Fit(fit::FitArgs),
    #[command(about = "Write a synthetic motion-capture take with known truth (QTM TSV)")]
    Take(fit::TakeArgs),
    #[command(about = "Regenerate the paper's Table 1, Figures 1-11 and errata into a folder")]
    Reproduce(reproduce::ReproduceArgs),
    #[command(
        about = "Monte Carlo survival of a pattern under motor noise, beside the paper's bounds"
    )]
    Montecarlo(Box<montecarlo::MonteCarloArgs>),
    #[command(about = "Combine the shard files of one montecarlo run into its result")]
    Merge(montecarlo::MergeArgs),
}

/// What kind of failure a [`UserError`] is (the Python package raises one exception
/// class for each).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// A flag's value is out of its range, unreadable, or conflicts with another flag.
    Parameter,
    /// The pattern is not a siteswap, or not a valid one.
    Siteswap,
    /// No flight reaches the catch or the target the flags ask for.
    Unreachable,
    /// Shards that are not slices of one run.
    Merge,
    /// A file could not be read or written.
    Io,
    /// Any other failure of the library (an integration that did not converge, say).
    Other,
}

/// An error for the user: the message is printed as it is, and the exit code is 2.
#[derive(Debug)]
pub struct UserError {
    /// The message, naming the flag and the allowed values where one is at fault.
    pub message: String,
    /// What kind of failure it is.
    pub kind: ErrorKind,
}

impl UserError {
    /// A bad flag value (the kind of nearly every message the CLI writes itself).
    pub fn new(message: impl Into<String>) -> Self {
        Self::of(ErrorKind::Parameter, message)
    }

    /// A file that could not be read or written.
    pub fn io(message: impl Into<String>) -> Self {
        Self::of(ErrorKind::Io, message)
    }

    /// An error of the given kind.
    pub fn of(kind: ErrorKind, message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            kind,
        }
    }
}

impl std::fmt::Display for UserError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl<E: std::error::Error + 'static> From<E> for UserError {
    /// A library error; a parameter out of range is reported under its flag's name
    /// ([`flags::FLAGS`]).
    fn from(e: E) -> Self {
        flags::user_error(&e, &[])
    }
}

/// Runs one parsed command line; its exit code (0, or 1 for an invalid siteswap).
pub fn run(cli: Cli) -> Result<u8, UserError> {
    match cli.command {
        Command::Siteswap(a) => return siteswap::run_siteswap(a),
        Command::Pattern(a) => siteswap::run_pattern(a),
        Command::Generate(a) => generate::run_generate(a),
        Command::Transition(a) => generate::run_transition(a),
        Command::Robot(a) => robot::run(a),
        Command::Export(a) => export::run_export(a),
        Command::Import(a) => export::run_import(a),
        Command::Animate(a) => animate::run_animate(a),
        Command::Fit(a) => fit::run(a),
        Command::Take(a) => fit::run_take(a),
        Command::Throw(a) => throw::run(a),
        Command::Flights(a) => flights::run(a),
        Command::Aim(a) => aim::run(a),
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

/// The command line as clap reads it, with a negative-looking value glued to the flag
/// before it (`--speed -inf` → `--speed=-inf`, `--shard -1/2` → `--shard=-1/2`), so a
/// bad value reaches the library's range check ("--speed must be ..., got -inf") instead
/// of clap's "unexpected argument '-i'", while a missing value followed by another flag
/// (`--speed --angle 45`) is still "a value is required for '--speed'".
pub fn glue_negative_values(args: &[String]) -> Vec<String> {
    let negative = |v: &str| {
        v.strip_prefix('-').is_some_and(|rest| {
            rest.starts_with(|c: char| c.is_ascii_digit() || c == '.')
                || rest.parse::<f64>().is_ok()
        })
    };
    let mut out: Vec<String> = Vec::with_capacity(args.len());
    let mut i = 0;
    while i < args.len() {
        let a = &args[i];
        let long_flag = a.starts_with("--") && a.len() > 2 && !a.contains('=');
        match args.get(i + 1) {
            Some(v) if long_flag && negative(v) => {
                out.push(format!("{a}={v}"));
                i += 2;
            }
            _ => {
                out.push(a.clone());
                i += 1;
            }
        }
    }
    out
}

/// How many characters of a long value a message shows.
const EXCERPT_CHARS: usize = 48;

/// `message` with every long command-line value in it (and the value part of a
/// `--flag=value`) cut to its first [`EXCERPT_CHARS`] characters and its length: a
/// message never echoes a 100 KB argument back in full. A file path (a value of at most
/// 4096 characters that names an existing file, or has '/' and an existing folder before
/// its last one) is kept whole: the message must say which file.
pub fn shorten_values(message: &str, args: &[String]) -> String {
    let mut out = message.to_string();
    let mut values: Vec<&str> = Vec::new();
    for a in args {
        values.push(a);
        if let Some((_, v)) = a.split_once('=') {
            values.push(v);
        }
    }
    values.sort_by_key(|v| std::cmp::Reverse(v.len()));
    for v in values {
        let n = v.chars().count();
        if n > EXCERPT_CHARS && !is_path(v) && out.contains(v) {
            let head: String = v.chars().take(EXCERPT_CHARS).collect();
            out = out.replace(v, &format!("{head}… ({n} characters)"));
        }
    }
    out
}

/// A value that names a file (see [`shorten_values`]).
fn is_path(v: &str) -> bool {
    if v.len() > 4096 || v.contains('\n') {
        return false;
    }
    let p = std::path::Path::new(v);
    p.exists()
        || (v.contains('/')
            && p.parent()
                .is_some_and(|d| !d.as_os_str().is_empty() && d.is_dir()))
}

/// The `cascade` binary: parses `args` (the program name first), runs the command and
/// maps the outcome to an exit code (errors: one message on stderr, exit code 2).
pub fn main_with(args: Vec<String>) -> ExitCode {
    let parsed = Cli::command()
        .try_get_matches_from(glue_negative_values(&args))
        .and_then(|m| Cli::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(), // --help, --version
        Err(e) => {
            eprint!("{}", shorten_values(&e.render().to_string(), &args));
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {}", shorten_values(&e.to_string(), &args));
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A long value is cut to a short prefix with its length; short ones stay whole.
    #[test]
    fn long_values_are_shortened() {
        let long = "x".repeat(100_000);
        let args = vec![
            "cascade".to_string(),
            format!("--input={long}"),
            "ab".into(),
        ];
        let m = shorten_values(&format!("cannot open {long}: no such file; ab"), &args);
        assert_eq!(
            m,
            format!(
                "cannot open {}… (100000 characters): no such file; ab",
                "x".repeat(48)
            )
        );
    }

    /// A long path is kept whole (the message names the file), a long value that is no
    /// path is still cut.
    #[test]
    fn long_paths_stay_whole() {
        let dir = std::env::temp_dir().join("a-folder-with-a-rather-long-name-for-this-test");
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir
            .join("take-that-does-not-exist.tsv")
            .display()
            .to_string();
        assert!(path.len() > 48);
        let args = vec!["cascade".to_string(), path.clone(), "5".repeat(60)];
        let m = shorten_values(&format!("{path}:1: bad; {}", "5".repeat(60)), &args);
        assert_eq!(
            m,
            format!("{path}:1: bad; {}… (60 characters)", "5".repeat(48))
        );
    }

    /// The clap definition is consistent.
    #[test]
    fn command_is_valid() {
        Cli::command().debug_assert();
    }

    /// Negative numbers (also -inf and -1/2) are glued to the flag before them; other
    /// words that start with '-' stay flags.
    #[test]
    fn negative_values_are_glued_to_their_flag() {
        let args: Vec<String> = [
            "cascade",
            "throw",
            "--speed",
            "-inf",
            "--angle",
            "-1e3",
            "--gravity",
            "--json",
            "--shard",
            "-1/2",
            "-5",
            "--x=-1",
            "--y",
            "-.5",
            "--z",
            "-nan",
        ]
        .map(String::from)
        .into();
        assert_eq!(
            glue_negative_values(&args),
            [
                "cascade",
                "throw",
                "--speed=-inf",
                "--angle=-1e3",
                "--gravity",
                "--json",
                "--shard=-1/2",
                "-5",
                "--x=-1",
                "--y=-.5",
                "--z=-nan",
            ]
        );
    }
}
