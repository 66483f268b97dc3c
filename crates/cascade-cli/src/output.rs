//! Output files written whole or not at all: into a temporary file in the destination's
//! folder, renamed over the destination only once everything was written.

use crate::UserError;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written; becomes `path` on [`AtomicFile::commit`], vanishes if dropped.
pub struct AtomicFile {
    tmp: PathBuf,
    path: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Starts writing `path` (through a hidden temporary file beside it).
    pub fn create(path: &Path) -> Result<Self, UserError> {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = path
            .file_name()
            .ok_or_else(|| UserError(format!("output path {} names no file", path.display())))?;
        let tmp = dir.join(format!(
            ".{}.{}.tmp",
            name.to_string_lossy(),
            std::process::id()
        ));
        let file = File::create(&tmp)
            .map_err(|e| UserError(format!("cannot create {}: {e}", tmp.display())))?;
        Ok(Self {
            tmp,
            path: path.to_path_buf(),
            writer: Some(BufWriter::with_capacity(1 << 20, file)),
        })
    }

    /// The writer.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer.as_mut().expect("writer present until commit")
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(mut self) -> Result<(), UserError> {
        let w = self.writer.take().expect("writer present until commit");
        let file = w.into_inner().map_err(|e| {
            UserError(format!(
                "cannot write {}: {}",
                self.path.display(),
                e.error()
            ))
        })?;
        file.sync_all()
            .map_err(|e| UserError(format!("cannot write {}: {e}", self.path.display())))?;
        std::fs::rename(&self.tmp, &self.path)
            .map_err(|e| UserError(format!("cannot rename into {}: {e}", self.path.display())))?;
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.is_some() {
            self.writer = None;
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Where output goes: stdout ("-") or a file written atomically.
pub enum Sink {
    /// Standard output.
    Stdout(BufWriter<std::io::Stdout>),
    /// A file.
    File(AtomicFile),
}

impl Sink {
    /// Opens "-" as stdout, anything else as an atomic file.
    pub fn open(path: &Path) -> Result<Self, UserError> {
        if path.as_os_str() == "-" {
            Ok(Sink::Stdout(BufWriter::with_capacity(
                1 << 20,
                std::io::stdout(),
            )))
        } else {
            Ok(Sink::File(AtomicFile::create(path)?))
        }
    }

    /// The writer.
    pub fn writer(&mut self) -> &mut (dyn Write + Send) {
        match self {
            Sink::Stdout(w) => w,
            Sink::File(f) => f.writer(),
        }
    }

    /// Finishes: flushes stdout, or renames the file into place.
    pub fn finish(self) -> Result<(), UserError> {
        match self {
            Sink::Stdout(mut w) => w
                .flush()
                .map_err(|e| UserError(format!("cannot write to stdout: {e}"))),
            Sink::File(f) => f.commit(),
        }
    }
}

/// A number to `digits` significant digits, without trailing noise.
pub fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..9).contains(&mag) {
        return format!("{x:.prec$e}", prec = digits.saturating_sub(1));
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

/// Writes one line to stdout. When the reader has gone (a closed pipe, as with `| head`),
/// the program ends quietly with exit code 0, as Unix tools do, instead of panicking.
pub fn emit(line: std::fmt::Arguments<'_>) -> Result<(), UserError> {
    let mut out = std::io::stdout().lock();
    match out.write_fmt(line).and_then(|_| out.write_all(b"\n")) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(UserError(format!("cannot write to stdout: {e}"))),
    }
}

/// `println!` that ends quietly on a closed pipe and returns write errors.
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::output::emit(format_args!($($arg)*))?
    };
}

/// Maps a write error: a closed pipe ends the program quietly (exit 0), anything else
/// becomes a user error.
pub fn check_write(r: std::io::Result<()>) -> Result<(), UserError> {
    match r {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(UserError(format!("cannot write the output: {e}"))),
    }
}
