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
//! In space ([`fly_space_csv`]): the optional columns `azimuth_deg` ([`Param::Azimuth`],
//! default 0) and `catch_height_m` ([`Param::CatchHeight`], relative to the release,
//! default 0) and a wind make every row a throw in space ([`super::Space`]); `angle_deg`
//! is then the elevation, (-90°, 90°]. The output then also adds [`SPACE_COLUMNS`]: the
//! launch velocity, the catch position relative to the release and the velocity at the
//! catch, [x, y, z] each (y up, z the depth); `range_m` is the horizontal distance, and
//! the apex columns are empty for a throw that starts level or downward.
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

use super::space::{Flight3, Launch3, Space};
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

/// The optional input columns that make a row a throw in space.
pub const SPACE_INPUT_COLUMNS: [&str; 2] = ["azimuth_deg", "catch_height_m"];

/// The columns a table in space adds after [`OUTPUT_COLUMNS`], in order.
pub const SPACE_COLUMNS: [&str; 9] = [
    "launch_vx_m_s",
    "launch_vy_m_s",
    "launch_vz_m_s",
    "landing_x_m",
    "landing_y_m",
    "landing_z_m",
    "landing_vx_m_s",
    "landing_vy_m_s",
    "landing_vz_m_s",
];

/// The values of a flight in space under [`OUTPUT_COLUMNS`] then [`SPACE_COLUMNS`], in
/// that order; `None` for the apex of a throw that starts level or downward.
pub fn space_row(launch: &Launch3, f: &Flight3) -> [Option<f64>; 15] {
    let (v0, p, v) = (
        launch.velocity_m_s(),
        f.landing_position_m,
        f.landing_velocity_m_s,
    );
    [
        Some(f.flight_time_s),
        f.apex_time_s,
        f.apex_height_m,
        Some(f.range_m()),
        Some(f.landing_speed_m_s()),
        Some(f.landing_angle_deg()),
        Some(v0[0]),
        Some(v0[1]),
        Some(v0[2]),
        Some(p[0]),
        Some(p[1]),
        Some(p[2]),
        Some(v[0]),
        Some(v[1]),
        Some(v[2]),
    ]
}

/// Where the launch columns are in the header.
#[derive(Clone, Copy, Debug)]
struct Columns {
    speed: usize,
    angle: usize,
    azimuth: Option<usize>,
    catch_height: Option<usize>,
    /// Whether rows are throws in space (a space column or a wind).
    space: bool,
}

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

/// The throw in space of one row: the launch and the catch height.
fn throw_of(rec: &ByteRecord, c: &Columns) -> Result<(Launch3, f64), (usize, String)> {
    let at = |idx: usize| move |m: String| (idx, m);
    let value = |idx: usize, p: Param, name: &str| -> Result<f64, (usize, String)> {
        let v = field(rec, idx, p, name).map_err(at(idx))?;
        p.check(v).map_err(|e| (idx, e.message_for(name)))
    };
    let speed = value(c.speed, Param::LaunchSpeed, INPUT_COLUMNS[0])?;
    let angle = value(c.angle, Param::Elevation, INPUT_COLUMNS[1])?;
    let azimuth = match c.azimuth {
        Some(i) => value(i, Param::Azimuth, SPACE_INPUT_COLUMNS[0])?,
        None => 0.0,
    };
    let height = match c.catch_height {
        Some(i) => value(i, Param::CatchHeight, SPACE_INPUT_COLUMNS[1])?,
        None => 0.0,
    };
    let launch =
        Launch3::from_degrees(speed, angle, azimuth).map_err(|e| (c.speed, e.to_string()))?;
    Ok((launch, height))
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

/// Flies one chunk of rows in space into CSV bytes.
fn fly_space_chunk<M: FlightModel>(
    space: &Space<M>,
    rows: &[ByteRecord],
    c: &Columns,
) -> Result<Vec<u8>, TableError> {
    let throws = rows
        .iter()
        .map(|r| throw_of(r, c).map_err(|(col, m)| row_error(r, Some(col), m)))
        .collect::<Result<Vec<_>, _>>()?;
    let mut flights = vec![Err(FlightError::NoLanding { searched_s: 0.0 }); throws.len()];
    space.flights(&throws, &mut flights);
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::with_capacity(rows.len() * 320));
    let mut num = ryu::Buffer::new();
    let mut out = ByteRecord::new();
    for ((rec, f), (launch, _)) in rows.iter().zip(flights).zip(&throws) {
        let f = f.map_err(|e| row_error(rec, None, e.to_string()))?;
        out.clear();
        for field in rec.iter() {
            out.push_field(field);
        }
        for v in space_row(launch, &f) {
            match v {
                Some(v) => out.push_field(num.format(v).as_bytes()),
                None => out.push_field(b""),
            }
        }
        w.write_byte_record(&out).map_err(std::io::Error::other)?;
    }
    w.into_inner()
        .map_err(|e| TableError::Write(std::io::Error::other(e.to_string())))
}

/// Flies one chunk of rows into CSV bytes.
fn fly_chunk<M: FlightModel>(
    space: &Space<M>,
    rows: &[ByteRecord],
    c: &Columns,
) -> Result<Vec<u8>, TableError> {
    if c.space {
        return fly_space_chunk(space, rows, c);
    }
    let model = space.model();
    let launches = rows
        .iter()
        .map(|r| launch_of(r, c.speed, c.angle).map_err(|(c, m)| row_error(r, Some(c), m)))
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
fn check_header(headers: &ByteRecord) -> Result<Columns, TableError> {
    let positions = |name: &str| -> Vec<usize> {
        headers
            .iter()
            .enumerate()
            .filter(|(_, h)| *h == name.as_bytes())
            .map(|(i, _)| i + 1)
            .collect()
    };
    for name in INPUT_COLUMNS
        .iter()
        .chain(&SPACE_INPUT_COLUMNS)
        .chain(&OUTPUT_COLUMNS)
        .chain(&SPACE_COLUMNS)
    {
        let at = positions(name);
        if at.len() > 1 {
            let why = if INPUT_COLUMNS.contains(name) || SPACE_INPUT_COLUMNS.contains(name) {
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
        let added = OUTPUT_COLUMNS
            .iter()
            .chain(&SPACE_COLUMNS)
            .position(|c| c == name);
        if let (1, Some(k)) = (at.len(), added) {
            return Err(TableError::DuplicateColumn {
                name: name.to_string(),
                first: at[0],
                second: headers.len() + 1 + k,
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
    let optional = |name: &str| positions(name).first().map(|i| i - 1);
    let azimuth = optional(SPACE_INPUT_COLUMNS[0]);
    let catch_height = optional(SPACE_INPUT_COLUMNS[1]);
    Ok(Columns {
        speed: find(INPUT_COLUMNS[0])?,
        angle: find(INPUT_COLUMNS[1])?,
        azimuth,
        catch_height,
        space: azimuth.is_some() || catch_height.is_some(),
    })
}

/// Reads the launches of `input`, flies each under `model` and writes the table to
/// `output`, in chunks of `chunk_rows` (≥ 1) rows; returns the rows written. On an error
/// the output holds a prefix of the table (write to a temporary file and keep it only
/// on success). The space columns are read where present ([`fly_space_csv`], still air).
pub fn fly_csv<M: FlightModel + Clone, R: Read + Send, W: Write + Send + ?Sized>(
    input: R,
    output: &mut W,
    model: &M,
    chunk_rows: usize,
) -> Result<u64, TableError> {
    fly_space_csv(input, output, &Space::new(model.clone()), chunk_rows)
}

/// [`fly_csv`] in a [`Space`]: with a wind, every row is a throw in space (see the
/// module docs).
pub fn fly_space_csv<M: FlightModel, R: Read + Send, W: Write + Send + ?Sized>(
    input: R,
    output: &mut W,
    space: &Space<M>,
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
    let mut columns = check_header(&headers)?;
    columns.space |= space.wind_m_s() != [0.0; 3];
    let width = headers.len();
    {
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        let mut h = headers.clone();
        for c in OUTPUT_COLUMNS {
            h.push_field(c.as_bytes());
        }
        if columns.space {
            for c in SPACE_COLUMNS {
                h.push_field(c.as_bytes());
            }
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
                .map(|sub| fly_chunk(space, sub, &columns))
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
