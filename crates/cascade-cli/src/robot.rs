//! `cascade robot`: flags into `Juggle::robot_table`, the table out as CSV or JSON.

use crate::flags::named;
use crate::model_flags::ModelFlags;
use crate::output::{check_write, Sink};
use crate::siteswap::{planned, JuggleFlags};
use crate::UserError;
use cascade::param::Param;
use cascade::pattern::robot::{RobotTable, DEFAULT_REACH_M};
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;

/// A robot's throw table: for every throw of PATTERN over --cycles hand periods, where
/// and when to release (release_time_s, release_x/y/z_m), the launch velocity
/// (launch_vx/vy/vz_m_s), the flight (flight_time_s, apex_height_m) and where and when
/// the ball arrives (catch_time_s, catch_x/y/z_m, catch_vx/vy/vz_m_s), one row per throw
/// with the ball it carries and its hand (2·juggler + 0 right, 1 left).
///
/// Each row also has the Jacobian of the catch (x, z and time; the catch height is the
/// hand's) with respect to the launch velocity, the release time and the release point
/// (dcatch_x_dvx_s, ..., exact: the model's variational equations), the catching hand's
/// free window (window_open_s: its previous release; window_close_s: its rethrow of
/// this ball), and the margins a controller needs: the largest release-time error
/// (timing_margin_s), launch-speed error (speed_margin_m_s) and launch-direction error
/// toward any side (direction_margin_deg) that keep the catch within --reach of the
/// planned point and inside the window (a release also after the ball's arrival and
/// before the hand's next catch), each exact (the model re-flown at the edge) and to
/// first order from the Jacobian (*_first_order_*), with the rule that limits it
/// (timing_limit, ...: reach, window_open, window_close, holding, next_catch, none).
/// A release-time error is the Monte Carlo's: the same launch, earlier or later.
///
/// Examples: cascade robot 3 --beat 0.25 --dwell-ratio 0.3 --cycles 4;
/// cascade robot 531 --beat 0.25 --dwell-ratio 0.3 --quadratic-drag 0.0078 --reach 0.02 --format json --output 531.json;
/// cascade robot '<3p|3p>' --beat 0.3 --dwell-ratio 0.4 --passing-distance 2 --cycles 2
///
/// Without --dwell or --dwell-ratio the dwell is 0: a hand then catches as it throws,
/// its windows close, and every margin is 0.
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct RobotArgs {
    /// The pattern (siteswap), as `cascade pattern` reads it.
    #[arg(value_name = "PATTERN", allow_hyphen_values = true)]
    pub pattern: String,

    #[command(flatten)]
    pub juggle: JuggleFlags,

    /// Hand periods in the table (a whole number, 1 to 1000000; a hand period is the
    /// pattern's period, doubled when odd).
    #[arg(
        long,
        value_name = "K",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub cycles: f64,

    /// How far from the planned catch point a catch still counts, m (> 0).
    #[arg(long, value_name = "M", default_value_t = DEFAULT_REACH_M, allow_negative_numbers = true)]
    pub reach: f64,

    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,

    /// Write the table to this file (whole or not at all) instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    #[command(flatten)]
    pub model: ModelFlags,
}

/// A table format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// A header of column names, then one line per throw.
    Csv,
    /// One object: the settings, the units of every column, and "rows".
    Json,
}

/// The table the flags ask for (the one library call of `cascade robot`).
pub fn table(a: &RobotArgs) -> Result<RobotTable, UserError> {
    let juggle = planned(&a.pattern, &a.juggle, &a.model)?;
    juggle.robot_table(a.reach, a.cycles).map_err(|e| {
        named(
            e,
            &[
                (Param::TableCycles, "--cycles"),
                (Param::ReachRadius, "--reach"),
            ],
        )
    })
}

/// Writes `t` in `format` to `w`.
pub fn write(t: &RobotTable, format: Format, mut w: impl Write) -> std::io::Result<()> {
    match format {
        Format::Csv => t.write_csv(&mut w),
        Format::Json => {
            serde_json::to_writer_pretty(&mut w, t)?;
            writeln!(w)
        }
    }
}

pub fn run(a: RobotArgs) -> Result<(), UserError> {
    let t = table(&a)?;
    let mut sink = Sink::output(a.output.as_deref())?;
    check_write(write(&t, a.format, sink.writer()))?;
    sink.finish()
}
