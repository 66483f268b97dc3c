//! `cascade export` (a pattern to Juggling Lab's JML or Passist's JIF) and `cascade
//! import` (either read back): flags into `pattern::export`, the file out.

use crate::model_flags::ModelFlags;
use crate::outln;
use crate::output::{check_write, Sink};
use crate::siteswap::{planned, JuggleFlags};
use crate::UserError;
use cascade::pattern::export::{self, Imported};
use clap::{Args, ValueEnum};
use std::path::PathBuf;

/// The dwell ratio `export` uses when neither --dwell nor --dwell-ratio is given:
/// Juggling Lab needs a hand's events 1 ms apart, which the model's default dwell of 0
/// (a catch and a throw at the same instant) does not leave.
pub const EXPORT_DWELL_RATIO: f64 = 0.3;

/// Write PATTERN for the animators jugglers use: Juggling Lab's JML (version 3) or
/// Passist's JIF, one hand period with the ball of every throw and the permutation of
/// the balls after it, at this project's computed release and catch points and times.
///
/// JML: one delay symmetry (and a switchdelay "(1,1*)" with half the events where the
/// second half period mirrors the first), a <position> per juggler, and per hand an event at each
/// release (<throw ... type="toss">, or "bounce") and at each catch, in centimetres
/// with Juggling Lab's z up; Juggling Lab redraws drag-free arcs between the events
/// (the file's <info> says so). JIF: meta, jugglers (whole metres, as Passist's
/// schema types positions; the exact ones under "cascade"), limbs (right and left hand
/// of each juggler), props, throws (time and duration in beats, from and to as limbs,
/// label, prop), repetition and timeStretchFactor (Passist plays 2.8 × it beats per
/// second, so this beat). Without --dwell or --dwell-ratio the dwell ratio is 0.3.
/// The file is written whole or not at all; `cascade import` reads it back.
///
/// Examples: cascade export 531 --beat 0.25 --format jml --output 531.jml;
/// cascade export '<3p|3p>' --beat 0.3 --format jif --output passing.jif
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct ExportArgs {
    /// The pattern (siteswap), as `cascade pattern` reads it.
    #[arg(value_name = "PATTERN", allow_hyphen_values = true)]
    pub pattern: String,

    #[command(flatten)]
    pub juggle: JuggleFlags,

    /// The format.
    #[arg(long, value_enum)]
    pub format: Format,

    /// The title (JML) or name (JIF); default: the pattern.
    #[arg(long, value_name = "TEXT")]
    pub title: Option<String>,

    /// Write to this file instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    #[command(flatten)]
    pub model: ModelFlags,
}

/// An export format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Juggling Lab's JML, version 3.
    Jml,
    /// Passist's JIF (JSON).
    Jif,
}

/// The file's text (the one library call of `cascade export`).
pub fn export_text(a: &ExportArgs) -> Result<String, UserError> {
    let mut flags = a.juggle.clone();
    if flags.dwell.is_none() && flags.dwell_ratio.is_none() {
        flags.dwell_ratio = Some(EXPORT_DWELL_RATIO);
    }
    let juggle = planned(&a.pattern, &flags, &a.model)?;
    let title = a.title.clone().unwrap_or_else(|| a.pattern.clone());
    Ok(match a.format {
        Format::Jml => export::jml(&juggle, &title)?,
        Format::Jif => serde_json::to_string_pretty(&export::jif(&juggle, &title)?)? + "\n",
    })
}

pub fn run_export(a: ExportArgs) -> Result<(), UserError> {
    let text = export_text(&a)?;
    let mut sink = Sink::output(a.output.as_deref())?;
    check_write(sink.writer().write_all(text.as_bytes()))?;
    sink.finish()
}

/// Read a Juggling Lab JML or Passist JIF pattern (the format from its first character)
/// and print its throws: time, hands, flight time and ball, one period. The format's
/// rules are checked: for JML one delay symmetry, every prop used, every path thrown
/// and caught with throws and catches alternating, one hand's events at least 1 ms
/// apart; for JIF the schema's types and throws Passist keeps.
///
/// Examples: cascade import 531.jml; cascade import passing.jif --json
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct ImportArgs {
    /// The file (JML or JIF).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,

    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// The pattern the file holds (the one library call of `cascade import`).
pub fn imported(a: &ImportArgs) -> Result<Imported, UserError> {
    let text = std::fs::read_to_string(&a.file)
        .map_err(|e| UserError::io(format!("cannot read {}: {e}", a.file.display())))?;
    export::import(&text).map_err(|e| UserError::new(format!("{}: {e}", a.file.display())))
}

pub fn run_import(a: ImportArgs) -> Result<(), UserError> {
    let p = imported(&a)?;
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&p)?);
        return Ok(());
    }
    outln!(
        "{} \"{}\": {} juggler(s), {} balls, period {} s, {} throws",
        p.format,
        p.title,
        p.jugglers,
        p.balls,
        p.period_s,
        p.throws.len()
    );
    outln!("time_s,hand,catch_hand,flight_time_s,ball,label");
    for t in &p.throws {
        outln!(
            "{},{},{},{},{},{}",
            t.time_s,
            t.hand,
            t.catch_hand,
            t.flight_time_s,
            t.ball,
            t.label
        );
    }
    Ok(())
}
