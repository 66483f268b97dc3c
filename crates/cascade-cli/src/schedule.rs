//! `cascade schedule`: the position of every ball in flight over time.

use crate::model_flags::ModelFlags;
use crate::output::check_write;
use crate::rhythm_flags::RhythmFlags;
use crate::throw::LaunchFlags;
use crate::UserError;
use cascade::flight::FlightModel;
use cascade::rhythm::{Cascade, RhythmError, Schedule};
use clap::{Args, ValueEnum};
use serde::Serialize;
use std::io::Write;

/// Output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Comma-separated, one row per ball in flight per sample.
    Csv,
    /// One JSON object with the parameters and the rows.
    Json,
}

/// Positions of every ball in flight (paper eqs. 13, 35, 52-57).
///
/// Throw j = k·n + m is released at j·beat from hand j mod 2; hand 0 stands at x = 0 and
/// throws toward +x, hand 1 at the catch point x = R throws toward -x. Rows: t_s, throw,
/// cycle, slot, hand, ball, x_m, y_m.
///
/// Example: cascade schedule --balls 3 --period 0.6 --speed 6 --angle 50 --cycles 2 --step 0.01
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct ScheduleArgs {
    #[command(flatten)]
    pub rhythm: RhythmFlags,

    #[command(flatten)]
    pub launch: LaunchFlags,

    /// Number of rhythm cycles to sample (> 0; fractions allowed).
    #[arg(
        long,
        value_name = "K",
        default_value_t = 2.0,
        allow_negative_numbers = true
    )]
    pub cycles: f64,

    /// Time between samples, s (> 0).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0.01,
        allow_negative_numbers = true
    )]
    pub step: f64,

    #[command(flatten)]
    pub model: ModelFlags,

    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
}

pub fn run(a: ScheduleArgs) -> Result<(), UserError> {
    let rhythm = a.rhythm.rhythm()?;
    let launch = a.launch.launch()?;
    let model = a.model.model()?;
    let cascade = Cascade::new(rhythm, model, launch)?;
    // samples = cycles × period / step: name the flag that set the period too
    let period = match (a.rhythm.period, a.rhythm.beat) {
        (Some(p), _) => format!(" of --period {p:?} s"),
        (None, Some(b)) => format!(" of --beat {b:?} s × --balls {}", a.rhythm.balls),
        (None, None) => String::new(),
    };
    let flags = format!("--cycles {:?}{period} / --step {:?}", a.cycles, a.step);
    let schedule = cascade.schedule(a.cycles, a.step).map_err(|e| match e {
        e @ RhythmError::TooManySamples { .. } => {
            UserError::new(e.to_string().replacen("cycles / step", &flags, 1))
        }
        RhythmError::TooManyRows { samples, in_flight } => UserError::new(format!(
            "{flags} asks for {samples} samples of up to {in_flight} balls in flight (--balls {}): {:.3e} rows; at most 10 000 000 are allowed (samples × balls in flight)",
            a.rhythm.balls,
            samples * in_flight
        )),
        e => e.into(),
    })?;
    let mut w = crate::output::stdout_writer();
    check_write(match a.format {
        Format::Csv => schedule.write_csv(&mut w),
        Format::Json => write_json(&mut w, &schedule, a.launch.speed, a.launch.angle),
    })?;
    check_write(w.flush())
}

/// The schedule with the launch as given, keys in alphabetical order.
/// (Streamed: the rows are written as they are computed.)
fn write_json<M: FlightModel>(
    w: &mut impl Write,
    schedule: &Schedule<M>,
    speed: f64,
    angle: f64,
) -> std::io::Result<()> {
    #[derive(Serialize)]
    #[serde(bound = "")]
    struct Doc<'a, M: FlightModel> {
        angle_deg: f64,
        #[serde(flatten)]
        schedule: &'a Schedule<M>,
        speed_m_s: f64,
    }
    let doc = Doc {
        angle_deg: angle,
        schedule,
        speed_m_s: speed,
    };
    serde_json::to_writer_pretty(&mut *w, &doc).map_err(std::io::Error::other)?;
    writeln!(w)
}
