//! The flights table: a CSV of launches in, the same rows with their flights out.
//!
//! The input needs a header row with the columns `speed_m_s` (m/s, > 0) and `angle_deg`
//! (degrees, in (0, 90]); other columns pass through unchanged. The output adds
//! [`OUTPUT_COLUMNS`] (`flight_time_s, apex_time_s, apex_height_m, range_m,
//! landing_speed_m_s, landing_angle_deg`), numbers in their shortest round-trip form,
//! rows in input order. A bad row stops the run with its line number.
//!
//! [`fly_csv`] streams: a reader thread parses chunks of records, the rayon pool flies
//! each chunk in parallel (every worker formats its own rows), and a writer thread writes
//! the chunks in their input order, so memory stays flat whatever the number of rows.
//!
//! ```
//! use cascade::flight::{table::fly_csv, Ideal};
//! let input = "id,speed_m_s,angle_deg\na,6,50\n";
//! let mut out = Vec::new();
//! let rows = fly_csv(input.as_bytes(), &mut out, &Ideal::new(9.8).unwrap(), 1024).unwrap();
//! assert_eq!(rows, 1);
//! let text = String::from_utf8(out).unwrap();
//! assert!(text.starts_with("id,speed_m_s,angle_deg,flight_time_s,"));
//! // T_f = 2 u0 sin θ / g = 0.9380136038191568 s (eq. 6)
//! assert!(text.contains("a,6,50,0.938013603819156"));
//! ```

use super::{Flight, FlightError, FlightModel, Launch};
use csv::ByteRecord;
use rayon::prelude::*;
use std::io::{Read, Write};
use std::sync::mpsc::sync_channel;
use thiserror::Error;

/// The columns every input needs.
pub const INPUT_COLUMNS: [&str; 2] = ["speed_m_s", "angle_deg"];

/// The columns the output adds, in order.
pub const OUTPUT_COLUMNS: [&str; 6] = [
    "flight_time_s",
    "apex_time_s",
    "apex_height_m",
    "range_m",
    "landing_speed_m_s",
    "landing_angle_deg",
];

/// What went wrong reading, flying or writing a table.
#[derive(Debug, Error)]
pub enum TableError {
    /// The header row cannot be read.
    #[error("cannot read the header: {0}")]
    Header(String),
    /// A needed column is not in the header.
    #[error("no column {name} (it needs speed_m_s and angle_deg; found: {})", found.join(", "))]
    MissingColumn {
        /// The column.
        name: &'static str,
        /// The columns the header has.
        found: Vec<String>,
    },
    /// A row is bad: its line (1-based, the header is line 1) and what is wrong.
    #[error("line {line}: {message}")]
    Row {
        /// Line number in the input.
        line: u64,
        /// What is wrong, naming the column.
        message: String,
    },
    /// Writing the output failed.
    #[error("cannot write the output: {0}")]
    Write(#[from] std::io::Error),
}

fn line_of(rec: &ByteRecord) -> u64 {
    rec.position().map(|p| p.line()).unwrap_or(0)
}

fn field(rec: &ByteRecord, idx: usize, name: &str) -> Result<f64, String> {
    let raw = rec.get(idx).ok_or_else(|| format!("{name} is missing"))?;
    let text = std::str::from_utf8(raw).map_err(|_| format!("{name} is not valid UTF-8"))?;
    let text = text.trim();
    if text.is_empty() {
        return Err(format!("{name} is empty; it must be a number"));
    }
    text.parse::<f64>()
        .map_err(|_| format!("{name} must be a number, got \"{text}\""))
}

/// The launch of one row; a value out of range is reported under its column's name.
fn launch_of(rec: &ByteRecord, speed_idx: usize, angle_idx: usize) -> Result<Launch, String> {
    use crate::param::Param;
    let speed = field(rec, speed_idx, INPUT_COLUMNS[0])?;
    Param::LaunchSpeed
        .check(speed)
        .map_err(|e| e.message_for(INPUT_COLUMNS[0]))?;
    let angle = field(rec, angle_idx, INPUT_COLUMNS[1])?;
    Param::LaunchAngle
        .check(angle)
        .map_err(|e| e.message_for(INPUT_COLUMNS[1]))?;
    Launch::from_degrees(speed, angle).map_err(|e| e.to_string())
}

fn row_error(rec: &ByteRecord, message: String) -> TableError {
    TableError::Row {
        line: line_of(rec),
        message,
    }
}

/// Flies one chunk of rows into CSV bytes.
fn fly_chunk<M: FlightModel + ?Sized>(
    model: &M,
    rows: &[ByteRecord],
    speed_idx: usize,
    angle_idx: usize,
) -> Result<Vec<u8>, TableError> {
    let launches = rows
        .iter()
        .map(|r| launch_of(r, speed_idx, angle_idx).map_err(|m| row_error(r, m)))
        .collect::<Result<Vec<_>, _>>()?;
    let mut flights: Vec<Result<Flight, FlightError>> =
        vec![Err(FlightError::NoLanding { searched_s: 0.0 }); launches.len()];
    model.flights(&launches, &mut flights);
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::with_capacity(rows.len() * 160));
    let mut num = ryu::Buffer::new();
    let mut out = ByteRecord::new();
    for (rec, f) in rows.iter().zip(flights) {
        let f = f.map_err(|e| row_error(rec, e.to_string()))?;
        out.clear();
        for field in rec.iter() {
            out.push_field(field);
        }
        for v in [
            f.flight_time_s,
            f.apex_time_s,
            f.apex_height_m,
            f.range_m,
            f.landing_speed_m_s,
            f.landing_angle_deg(),
        ] {
            out.push_field(num.format(v).as_bytes());
        }
        w.write_byte_record(&out).map_err(std::io::Error::other)?;
    }
    w.into_inner()
        .map_err(|e| TableError::Write(std::io::Error::other(e.to_string())))
}

fn csv_error(e: csv::Error) -> TableError {
    let message = match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("found {len} fields, but the header has {expected_len}"),
        _ => e.to_string(),
    };
    match e.position() {
        Some(p) => TableError::Row {
            line: p.line(),
            message,
        },
        None => TableError::Header(message),
    }
}

/// Reads the launches of `input`, flies each under `model` and writes the table to
/// `output`, in chunks of `chunk_rows` (≥ 1) rows; returns the rows written. On an error
/// the output holds a prefix of the table (write to a temporary file and keep it only
/// on success).
pub fn fly_csv<M: FlightModel + ?Sized, R: Read + Send, W: Write + Send + ?Sized>(
    input: R,
    output: &mut W,
    model: &M,
    chunk_rows: usize,
) -> Result<u64, TableError> {
    let chunk_rows = chunk_rows.max(1);
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .buffer_capacity(1 << 20)
        .from_reader(input);
    let headers = rdr
        .byte_headers()
        .map_err(|e| TableError::Header(e.to_string()))?
        .clone();
    let find = |name: &'static str| {
        headers
            .iter()
            .position(|h| h == name.as_bytes())
            .ok_or_else(|| TableError::MissingColumn {
                name,
                found: headers
                    .iter()
                    .map(|h| String::from_utf8_lossy(h).into_owned())
                    .collect(),
            })
    };
    let (speed_idx, angle_idx) = (find(INPUT_COLUMNS[0])?, find(INPUT_COLUMNS[1])?);
    {
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        let mut h = headers.clone();
        for c in OUTPUT_COLUMNS {
            h.push_field(c.as_bytes());
        }
        w.write_byte_record(&h).map_err(std::io::Error::other)?;
        let bytes = w
            .into_inner()
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        output.write_all(&bytes)?;
    }

    let (tx_in, rx_in) = sync_channel::<Result<Vec<ByteRecord>, TableError>>(2);
    let (tx_out, rx_out) = sync_channel::<Vec<Vec<u8>>>(2);
    std::thread::scope(|s| {
        s.spawn(move || loop {
            let mut chunk = Vec::with_capacity(chunk_rows);
            for _ in 0..chunk_rows {
                let mut rec = ByteRecord::new();
                match rdr.read_byte_record(&mut rec) {
                    Ok(true) => chunk.push(rec),
                    Ok(false) => break,
                    Err(e) => {
                        let _ = tx_in.send(Err(csv_error(e)));
                        return;
                    }
                }
            }
            let last = chunk.len() < chunk_rows;
            if !chunk.is_empty() && tx_in.send(Ok(chunk)).is_err() {
                return;
            }
            if last {
                return;
            }
        });
        let writer = s.spawn(move || -> std::io::Result<()> {
            for bufs in rx_out {
                for b in bufs {
                    output.write_all(&b)?;
                }
            }
            Ok(())
        });
        let mut rows = 0u64;
        let mut failure: Option<TableError> = None;
        for chunk in rx_in {
            let chunk = match chunk {
                Ok(r) => r,
                Err(e) => {
                    failure = Some(e);
                    break;
                }
            };
            let parts: Vec<Result<Vec<u8>, TableError>> = chunk
                .par_chunks(1024)
                .map(|sub| fly_chunk(model, sub, speed_idx, angle_idx))
                .collect();
            let mut bufs = Vec::with_capacity(parts.len());
            for p in parts {
                match p {
                    Ok(b) => bufs.push(b),
                    Err(e) => {
                        failure = Some(e);
                        break;
                    }
                }
            }
            if failure.is_some() {
                break;
            }
            rows += chunk.len() as u64;
            if tx_out.send(bufs).is_err() {
                break;
            }
        }
        drop(tx_out);
        let written = writer
            .join()
            .unwrap_or_else(|_| Err(std::io::Error::other("the writer thread panicked")));
        match (failure, written) {
            (Some(e), _) => Err(e),
            (None, Err(e)) => Err(TableError::Write(e)),
            (None, Ok(())) => Ok(rows),
        }
    })
}
