//! The flights table: a CSV of launches in, the same rows with their flights out.
//!
//! The input needs a header row with the columns `speed_m_s` (m/s) and `angle_deg`
//! (degrees), once each, in the ranges of [`Param::LaunchSpeed`] and
//! [`Param::LaunchAngle`]; other columns pass through unchanged (none may be named like
//! an output column). The output adds
//! [`OUTPUT_COLUMNS`] (`flight_time_s, apex_time_s, apex_height_m, range_m,
//! landing_speed_m_s, landing_angle_deg`), numbers in their shortest round-trip form,
//! rows in input order. A bad row stops the run with its line and column, an
//! unterminated quote with the line and column where it opens.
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
use crate::param::Param;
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
    /// A column the table reads or writes appears twice in the header (which one would
    /// be meant?).
    #[error("column {name} appears twice in the header (columns {first} and {second}); {why}")]
    DuplicateColumn {
        /// The column.
        name: String,
        /// Its first and second position (1-based).
        first: usize,
        /// See `first`.
        second: usize,
        /// Why that is refused.
        why: &'static str,
    },
    /// A quoted field is never closed: it would swallow the rest of the input.
    #[error("line {line}, column {column}: a quote opens a field that is never closed")]
    UnterminatedQuote {
        /// Line of the opening quote (1-based).
        line: u64,
        /// Its column, in bytes from the start of the line (1-based).
        column: u64,
    },
    /// A row is bad: its line (1-based, the header is line 1), the column where it is
    /// known (1-based) and what is wrong.
    #[error("line {line}{}: {message}", column.map(|c| format!(", column {c}")).unwrap_or_default())]
    Row {
        /// Line number in the input.
        line: u64,
        /// The column's position in the row, 1-based.
        column: Option<usize>,
        /// What is wrong, naming the column and its valid range.
        message: String,
    },
    /// Writing the output failed.
    #[error("cannot write the output: {0}")]
    Write(#[from] std::io::Error),
}

fn line_of(rec: &ByteRecord) -> u64 {
    rec.position().map(|p| p.line()).unwrap_or(0)
}

/// At most [`EXCERPT_CHARS`] characters of `text`, with its length if it is longer: a
/// message never echoes a huge field in full.
fn excerpt(text: &str) -> String {
    let n = text.chars().count();
    if n <= EXCERPT_CHARS {
        text.to_string()
    } else {
        let head: String = text.chars().take(EXCERPT_CHARS).collect();
        format!("{head}… ({n} characters)")
    }
}

/// How many header names a message lists.
const MAX_LISTED: usize = 12;

/// How much of a field a message shows.
const EXCERPT_CHARS: usize = 40;

fn field(rec: &ByteRecord, idx: usize, p: Param, name: &str) -> Result<f64, String> {
    let range = p.range().describe(p.unit());
    let raw = rec.get(idx).ok_or_else(|| format!("{name} is missing"))?;
    let text = std::str::from_utf8(raw)
        .map_err(|_| format!("{name} is not valid UTF-8; it must be a number {range}"))?;
    let text = text.trim();
    if text.is_empty() {
        return Err(format!("{name} is empty; it must be a number {range}"));
    }
    text.parse::<f64>()
        .map_err(|_| format!("{name} must be a number {range}, got \"{}\"", excerpt(text)))
}

/// The launch of one row; a bad value is reported under its column's name and position.
fn launch_of(
    rec: &ByteRecord,
    speed_idx: usize,
    angle_idx: usize,
) -> Result<Launch, (usize, String)> {
    let name = INPUT_COLUMNS;
    let at = |idx: usize| move |m: String| (idx, m);
    let speed = field(rec, speed_idx, Param::LaunchSpeed, name[0]).map_err(at(speed_idx))?;
    Param::LaunchSpeed
        .check(speed)
        .map_err(|e| (speed_idx, e.message_for(name[0])))?;
    let angle = field(rec, angle_idx, Param::LaunchAngle, name[1]).map_err(at(angle_idx))?;
    Param::LaunchAngle
        .check(angle)
        .map_err(|e| (angle_idx, e.message_for(name[1])))?;
    Launch::from_degrees(speed, angle).map_err(|e| (speed_idx, e.to_string()))
}

fn row_error(rec: &ByteRecord, column: Option<usize>, message: String) -> TableError {
    TableError::Row {
        line: line_of(rec),
        column: column.map(|c| c + 1),
        message,
    }
}

/// Where a quoted field is open, tracked over the raw bytes as the CSV reader reads
/// them (RFC 4180 quoting, as the `csv` crate reads it), so an unterminated quote is
/// reported where it opens instead of as a short row at the end.
struct QuoteWatch<R> {
    inner: R,
    state: Lex,
    /// Line and column (1-based) of the current byte.
    line: u64,
    column: u64,
    /// Where the last quoted field opened.
    opened: (u64, u64),
    eof: bool,
}

#[derive(Clone, Copy, PartialEq)]
enum Lex {
    FieldStart,
    Unquoted,
    Quoted,
    QuotedSawQuote,
}

impl<R> QuoteWatch<R> {
    fn new(inner: R) -> Self {
        Self {
            inner,
            state: Lex::FieldStart,
            line: 1,
            column: 0,
            opened: (0, 0),
            eof: false,
        }
    }

    /// The opening quote of a field still open at the end of the input, if any.
    fn unterminated(&self) -> Option<(u64, u64)> {
        (self.eof && self.state == Lex::Quoted).then_some(self.opened)
    }
}

impl<R: Read> Read for QuoteWatch<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        if n == 0 && !buf.is_empty() {
            self.eof = true;
        }
        for &c in &buf[..n] {
            self.column += 1;
            let end = c == b',' || c == b'\n' || c == b'\r';
            self.state = match (self.state, c) {
                (Lex::FieldStart, b'"') => {
                    self.opened = (self.line, self.column);
                    Lex::Quoted
                }
                (Lex::Quoted, b'"') => Lex::QuotedSawQuote,
                (Lex::Quoted, _) => Lex::Quoted,
                (Lex::QuotedSawQuote, b'"') => Lex::Quoted,
                (_, _) if end => Lex::FieldStart,
                _ => Lex::Unquoted,
            };
            if c == b'\n' {
                self.line += 1;
                self.column = 0;
            }
        }
        Ok(n)
    }
}

fn unterminated((line, column): (u64, u64)) -> TableError {
    TableError::UnterminatedQuote { line, column }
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
        .map(|r| launch_of(r, speed_idx, angle_idx).map_err(|(c, m)| row_error(r, Some(c), m)))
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
        let f = f.map_err(|e| row_error(rec, None, e.to_string()))?;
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
    let message = e.to_string();
    match e.position() {
        Some(p) => TableError::Row {
            line: p.line(),
            column: None,
            message,
        },
        None => TableError::Header(message),
    }
}

/// The header's column `name`, refusing it twice (and an output column that the
/// table would write a second time).
fn check_header(headers: &ByteRecord) -> Result<(usize, usize), TableError> {
    let positions = |name: &str| -> Vec<usize> {
        headers
            .iter()
            .enumerate()
            .filter(|(_, h)| *h == name.as_bytes())
            .map(|(i, _)| i + 1)
            .collect()
    };
    for name in INPUT_COLUMNS.iter().chain(&OUTPUT_COLUMNS) {
        let at = positions(name);
        if at.len() > 1 {
            let why = if INPUT_COLUMNS.contains(name) {
                "which one holds the launch?"
            } else {
                "the table adds that column itself"
            };
            return Err(TableError::DuplicateColumn {
                name: name.to_string(),
                first: at[0],
                second: at[1],
                why,
            });
        }
        if at.len() == 1 && OUTPUT_COLUMNS.contains(name) {
            return Err(TableError::DuplicateColumn {
                name: name.to_string(),
                first: at[0],
                second: headers.len()
                    + 1
                    + OUTPUT_COLUMNS.iter().position(|c| c == name).unwrap_or(0),
                why: "the table adds that column itself",
            });
        }
    }
    let find = |name: &'static str| {
        positions(name)
            .first()
            .map(|i| i - 1)
            .ok_or_else(|| TableError::MissingColumn {
                name,
                found: {
                    let mut found: Vec<String> = headers
                        .iter()
                        .take(MAX_LISTED)
                        .map(|h| excerpt(&String::from_utf8_lossy(h)))
                        .collect();
                    if headers.len() > MAX_LISTED {
                        found.push(format!("… ({} columns)", headers.len()));
                    }
                    found
                },
            })
    };
    Ok((find(INPUT_COLUMNS[0])?, find(INPUT_COLUMNS[1])?))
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
    // flexible: the field count is checked here, so that a short row at the end that
    // is really an unterminated quote is reported as one
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .buffer_capacity(1 << 20)
        .from_reader(QuoteWatch::new(input));
    let headers = rdr
        .byte_headers()
        .map_err(|e| TableError::Header(e.to_string()))?
        .clone();
    if let Some(at) = rdr.get_ref().unterminated() {
        if at.0 == 1 {
            return Err(unterminated(at));
        }
    }
    let (speed_idx, angle_idx) = check_header(&headers)?;
    let width = headers.len();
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
            let fail = |e: TableError| {
                let _ = tx_in.send(Err(e));
            };
            for _ in 0..chunk_rows {
                let mut rec = ByteRecord::new();
                match rdr.read_byte_record(&mut rec) {
                    Ok(true) if rec.len() == width => chunk.push(rec),
                    Ok(true) => {
                        // A short row that runs to the end of the input inside a quote
                        // is the quote's fault.
                        let mut next = ByteRecord::new();
                        let last = matches!(rdr.read_byte_record(&mut next), Ok(false));
                        let e = match rdr.get_ref().unterminated() {
                            Some(at) if last => unterminated(at),
                            _ => row_error(
                                &rec,
                                None,
                                format!("found {} fields, but the header has {width}", rec.len()),
                            ),
                        };
                        return fail(e);
                    }
                    Ok(false) => {
                        if let Some(at) = rdr.get_ref().unterminated() {
                            return fail(unterminated(at));
                        }
                        break;
                    }
                    Err(e) => return fail(csv_error(e)),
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
