//! The properties of the flights CSV reader for any input bytes (issue 11, item 12),
//! shared by the proptest tests (`tests/invariants.rs`) and the fuzz target
//! `fuzz/fuzz_targets/csv.rs`: `fly_csv` never panics; an error names its line (and
//! column where it has one); a success writes one output record per data row, each with
//! six finite numbers appended.
#![allow(dead_code)]

use cascade::flight::table::{fly_csv, TableError, OUTPUT_COLUMNS};
use cascade::flight::FlightModel;

/// The records of CSV text as the `csv` crate writes it (fields quoted where they hold
/// a quote, comma or line break; quotes doubled; records end in a line feed), each a list
/// of fields: an independent reader for the output.
pub fn records(text: &[u8]) -> Result<Vec<Vec<Vec<u8>>>, String> {
    let (mut out, mut rec, mut field) = (Vec::new(), Vec::new(), Vec::new());
    let (mut quoted, mut i) = (false, 0);
    while i < text.len() {
        let c = text[i];
        if quoted {
            if c == b'"' {
                if text.get(i + 1) == Some(&b'"') {
                    field.push(b'"');
                    i += 1;
                } else {
                    quoted = false;
                }
            } else {
                field.push(c);
            }
        } else if c == b'"' && field.is_empty() {
            quoted = true;
        } else if c == b',' {
            rec.push(std::mem::take(&mut field));
        } else if c == b'\n' {
            rec.push(std::mem::take(&mut field));
            out.push(std::mem::take(&mut rec));
        } else {
            field.push(c);
        }
        i += 1;
    }
    if quoted || !field.is_empty() || !rec.is_empty() {
        return Err("the output does not end with a whole record".into());
    }
    Ok(out)
}

/// Every property of one run of `fly_csv` on `input`; `data_rows` is the number of
/// data rows when the caller knows it.
pub fn check_csv<M: FlightModel + Clone>(
    input: &[u8],
    model: &M,
    chunk_rows: usize,
    data_rows: Option<u64>,
) -> Result<(), String> {
    let mut out = Vec::new();
    match fly_csv(input, &mut out, model, chunk_rows) {
        Err(TableError::Row { line, column, .. }) => {
            if line == 0 || column == Some(0) {
                return Err(format!(
                    "a row error without its position: line {line}, column {column:?}"
                ));
            }
            Ok(())
        }
        Err(TableError::UnterminatedQuote { line, column }) => {
            if line == 0 || column == 0 {
                return Err(format!(
                    "an unterminated quote at line {line}, column {column}"
                ));
            }
            Ok(())
        }
        Err(TableError::Write(e)) => Err(format!("writing to memory failed: {e}")),
        Err(e) => {
            let m = e.to_string();
            if m.len() > 2000 {
                return Err(format!("a {} byte message", m.len()));
            }
            Ok(())
        }
        Ok(rows) => {
            let recs = records(&out)?;
            let (header, body) = recs.split_first().ok_or("no header written")?;
            if body.len() as u64 != rows {
                return Err(format!("{rows} rows reported, {} written", body.len()));
            }
            if let Some(n) = data_rows {
                if n != rows {
                    return Err(format!("{n} data rows in, {rows} out"));
                }
            }
            let width = header.len();
            if width < OUTPUT_COLUMNS.len() + 2 {
                return Err(format!("a header of {width} columns"));
            }
            for r in body {
                if r.len() != width {
                    return Err(format!(
                        "a record of {} fields under a header of {width}",
                        r.len()
                    ));
                }
                for v in &r[width - OUTPUT_COLUMNS.len()..] {
                    let x: f64 = std::str::from_utf8(v)
                        .ok()
                        .and_then(|s| s.parse().ok())
                        .ok_or_else(|| {
                            format!(
                                "output field {:?} is not a number",
                                String::from_utf8_lossy(v)
                            )
                        })?;
                    if !x.is_finite() {
                        return Err(format!("output field {x} is not finite"));
                    }
                }
            }
            Ok(())
        }
    }
}
