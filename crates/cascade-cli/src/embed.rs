//! The commands for a host program (the Python package `cascade_juggling`): a command
//! line run in-process with its stdout captured, the flags of every command described as
//! data, and the few results a host wants as arrays rather than as a document (a
//! pattern's ball positions) or from documents it holds (shards to merge).
//!
//! Nothing here computes: every call goes through the same parsing and the same library
//! call as the binary, so a host's result equals the `--json` document for the same
//! flags, and its errors are the binary's messages with their [`ErrorKind`].

use crate::{glue_negative_values, run as run_cli, shorten_values, Cli, Command, ErrorKind};
use crate::{output, UserError};
use cascade::noise::Shard;
use clap::{ArgAction, CommandFactory, FromArgMatches};
use serde_json::{json, Value};
use std::any::TypeId;
use std::path::PathBuf;

/// What a command printed, and its exit code (0; 1 for an invalid siteswap).
#[derive(Debug)]
pub struct Outcome {
    /// The exit code.
    pub code: u8,
    /// Everything the command wrote to stdout.
    pub stdout: String,
}

/// A clap error as one message: its first paragraph, without the "error: " prefix and
/// the usage lines.
fn clap_message(e: &clap::Error, args: &[String]) -> UserError {
    let text = e.render().to_string();
    let first = text.split("\n\n").next().unwrap_or(&text);
    let first = first.strip_prefix("error: ").unwrap_or(first).trim_end();
    UserError::of(ErrorKind::Parameter, shorten_values(first, args))
}

/// Parses `args` (the command first, no program name) as the binary does.
fn parse(args: &[String]) -> Result<Result<Cli, String>, UserError> {
    let mut argv = vec!["cascade".to_string()];
    argv.extend_from_slice(args);
    match Cli::command()
        .try_get_matches_from(glue_negative_values(&argv))
        .and_then(|m| Cli::from_arg_matches(&m))
    {
        Ok(cli) => Ok(Ok(cli)),
        Err(e) if !e.use_stderr() => Ok(Err(e.render().to_string())), // --help
        Err(e) => Err(clap_message(&e, &argv)),
    }
}

/// Runs the command line `args` (the command first, no program name) as the binary
/// would, with its stdout captured; `--help` gives the help text. Files it writes are
/// written as the binary writes them (whole or not at all).
pub fn run(args: &[String]) -> Result<Outcome, UserError> {
    let cli = match parse(args)? {
        Ok(cli) => cli,
        Err(help) => {
            return Ok(Outcome {
                code: 0,
                stdout: help,
            })
        }
    };
    let (code, out) = output::capture(|| run_cli(cli));
    let code = code.map_err(|e| UserError::of(e.kind, shorten_values(&e.message, args)))?;
    Ok(Outcome {
        code,
        stdout: String::from_utf8_lossy(&out).into_owned(),
    })
}

/// The value type a flag's parser gives, as a host names it: "float", "int", "bool",
/// "str", "path" or "point" (three numbers).
fn value_type(a: &clap::Arg) -> &'static str {
    if matches!(a.get_action(), ArgAction::SetTrue) {
        return "bool";
    }
    let t = a.get_value_parser().type_id();
    let is = |id: TypeId| t == id;
    if is(TypeId::of::<f64>()) {
        "float"
    } else if is(TypeId::of::<u64>())
        || is(TypeId::of::<u32>())
        || is(TypeId::of::<i128>())
        || is(TypeId::of::<usize>())
        || is(TypeId::of::<i64>())
    {
        "int"
    } else if is(TypeId::of::<PathBuf>()) {
        "path"
    } else if is(TypeId::of::<[f64; 3]>()) {
        "point"
    } else {
        "str"
    }
}

/// Every command and its flags as data: for each command its name, one-line summary and
/// long help, and for each flag its id, long name, value type, default, allowed values,
/// whether it is positional, required, repeated (a list) and its help text.
pub fn commands() -> Value {
    let mut cmd = Cli::command();
    cmd.build();
    let list: Vec<Value> = cmd
        .get_subcommands_mut()
        .map(|sub| {
            let args: Vec<Value> = sub
                .get_arguments()
                .filter(|a| !matches!(a.get_action(), ArgAction::Help | ArgAction::Version))
                .map(|a| {
                    let many = matches!(a.get_action(), ArgAction::Append)
                        || a.get_num_args().is_some_and(|r| r.max_values() > 1);
                    json!({
                        "id": a.get_id().as_str(),
                        "long": a.get_long(),
                        "positional": a.is_positional(),
                        "required": a.is_required_set(),
                        "multiple": many,
                        "type": value_type(a),
                        "default": a.get_default_values().iter()
                            .map(|v| v.to_string_lossy().into_owned()).collect::<Vec<_>>(),
                        "choices": a.get_possible_values().iter()
                            .filter(|p| !p.is_hide_set())
                            .map(|p| p.get_name().to_string()).collect::<Vec<_>>(),
                        "value_name": a.get_value_names().and_then(|v| v.first())
                            .map(|v| v.to_string()),
                        "help": a.get_long_help().or(a.get_help())
                            .map(|h| h.to_string()).unwrap_or_default(),
                    })
                })
                .collect();
            json!({
                "name": sub.get_name(),
                "about": sub.get_about().map(|h| h.to_string()).unwrap_or_default(),
                "help": sub.render_long_help().to_string(),
                "args": args,
            })
        })
        .collect();
    Value::Array(list)
}

/// The ball positions of a pattern, as `cascade pattern --trajectory` writes them.
#[derive(Debug)]
pub struct Positions {
    /// Sample times t = 0, dt, 2dt, …, s.
    pub times_s: Vec<f64>,
    /// The number of balls.
    pub balls: usize,
    /// x, y, z of every ball at every time (time, then ball, then axis), m.
    pub xyz_m: Vec<f64>,
    /// Whether each ball is in flight at each time (time, then ball).
    pub in_flight: Vec<bool>,
}

/// The ball positions of `cascade pattern ARGS` (`args` without the command name).
pub fn pattern_positions(args: &[String]) -> Result<Positions, UserError> {
    let mut argv = vec!["pattern".to_string()];
    argv.extend_from_slice(args);
    let Ok(Cli {
        command: Command::Pattern(a),
    }) = parse(&argv)?
    else {
        return Err(UserError::new("pattern: not a pattern command line"));
    };
    let report = crate::siteswap::pattern_report(&a)?;
    let sim = report.simulation();
    let samples = sim.samples();
    let balls = report.analysis.balls.unwrap_or(0) as usize;
    let times = samples.len().checked_div(balls).unwrap_or(0);
    let mut p = Positions {
        times_s: Vec::with_capacity(times),
        balls,
        xyz_m: Vec::with_capacity(samples.len() * 3),
        in_flight: Vec::with_capacity(samples.len()),
    };
    for (k, s) in samples.iter().enumerate() {
        if balls > 0 && k % balls == 0 {
            p.times_s.push(s.t_s);
        }
        p.xyz_m.extend_from_slice(&[s.x_m, s.y_m, s.z_m]);
        p.in_flight.push(s.in_flight);
    }
    Ok(p)
}

/// `cascade merge --json` of shard documents held as text, each with a name for the
/// messages: the whole run's JSON document.
pub fn merge(documents: &[(String, String)]) -> Result<String, UserError> {
    let mut shards = Vec::with_capacity(documents.len());
    for (name, text) in documents {
        shards.push((name.clone(), Shard::from_reader(text.as_bytes(), name)?));
    }
    let (r, out) = output::capture(|| crate::montecarlo::merge_shards(&shards, true, None));
    r?;
    Ok(String::from_utf8_lossy(&out).into_owned())
}

/// Parses a host's flags (`args`, no command name) into the flag struct `T`, as the
/// binary parses its own (negative values glued to their flag, clap's messages).
pub fn parse_flags<T: clap::Parser>(name: &str, args: &[String]) -> Result<T, UserError> {
    let mut argv = vec![name.to_string()];
    argv.extend_from_slice(args);
    T::try_parse_from(glue_negative_values(&argv)).map_err(|e| clap_message(&e, &argv))
}

/// A library error as the binary reports it, with `overrides` naming parameters whose
/// flag differs from the table's (as each command does).
pub fn named_error(
    e: impl std::error::Error + 'static,
    overrides: &[(cascade::param::Param, &'static str)],
) -> UserError {
    crate::flags::named(e, overrides)
}
