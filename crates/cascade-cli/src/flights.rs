//! `cascade flights`: batch mode over a CSV of throws; the table and its streaming
//! pipeline are the library's `flight::table`.

use crate::model_flags::ModelFlags;
use crate::output::Sink;
use crate::space_flags::WindFlag;
use crate::UserError;
use cascade::flight::table::{fly_space_csv, TableError};
use clap::Args;
use std::io::Read;
use std::path::PathBuf;

/// Fly every throw of a CSV file.
///
/// The input needs the columns speed_m_s (m/s, in [1e-6, 1e5]) and angle_deg (degrees, in
/// [1e-6, 90]), once each;
/// other columns are passed through unchanged. The output adds flight_time_s,
/// apex_time_s, apex_height_m, range_m, landing_speed_m_s and landing_angle_deg, in input
/// order. "-" means standard input or output. A bad row stops the run with its line
/// number; an output file is then not written at all.
///
/// In space: the optional columns azimuth_deg (degrees, in [-360, 360], from +x toward +z)
/// and catch_height_m (m, relative to the release), or a --wind, make every row a throw
/// in space; angle_deg is then the elevation, in (-90, 90]. The output then also adds
/// launch_vx_m_s, launch_vy_m_s, launch_vz_m_s, landing_x_m, landing_y_m, landing_z_m
/// (the catch point relative to the release), landing_vx_m_s, landing_vy_m_s and
/// landing_vz_m_s (y up, z the depth); range_m is the horizontal distance and the apex
/// columns are empty for a throw that starts level or downward.
///
/// Example: cascade flights --input throws.csv --output out.csv --ball beanbag
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct FlightsArgs {
    /// Input CSV with a header row ("-" for standard input).
    #[arg(long, value_name = "IN.csv")]
    pub input: PathBuf,

    /// Output CSV ("-" for standard output).
    #[arg(long, value_name = "OUT.csv")]
    pub output: PathBuf,

    #[command(flatten)]
    pub model: ModelFlags,

    #[command(flatten)]
    pub wind: WindFlag,

    /// Rows per parallel chunk.
    #[arg(long, default_value_t = 32768, hide = true)]
    pub chunk_rows: usize,
}

pub fn run(a: FlightsArgs) -> Result<(), UserError> {
    let space = a.wind.space(a.model.model()?)?;
    if a.chunk_rows == 0 {
        return Err(UserError::new("--chunk-rows must be >= 1, got 0"));
    }
    let input: Box<dyn Read + Send> = if a.input.as_os_str() == "-" {
        Box::new(std::io::stdin())
    } else {
        Box::new(std::fs::File::open(&a.input).map_err(|e| {
            UserError::io(format!("cannot open --input {}: {e}", a.input.display()))
        })?)
    };
    let mut sink = Sink::open(&a.output)?;
    match fly_space_csv(input, sink.writer(), &space, a.chunk_rows) {
        Ok(_) => sink.finish(),
        Err(e) => {
            // Dropping the sink removes the temporary file: nothing is left half-written.
            drop(sink);
            let path = a.input.display();
            Err(match e {
                TableError::Header(e) => {
                    UserError::io(format!("cannot read the header of --input {path}: {e}"))
                }
                e @ TableError::MissingColumn { .. } => {
                    UserError::new(format!("--input {path} has {e}"))
                }
                TableError::Write(e) => return crate::output::check_write(Err(e)),
                e => UserError::new(e.to_string()),
            })
        }
    }
}
