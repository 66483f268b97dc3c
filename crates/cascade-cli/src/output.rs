//! Output files written whole or not at all: into a temporary file beside the
//! destination, renamed over it only once everything was written.
//!
//! - A symlink is followed to its target (also a dangling one): the temporary file goes
//!   beside the target and replaces it, so the link stays a link.
//! - A destination that is not a regular file (a character or block device such as
//!   `/dev/null`, a FIFO, a socket) is written directly: renaming over it would replace
//!   the device node with a regular file.
//! - A directory is refused before anything is created.
//! - The temporary file is removed on every error path (including a failed final
//!   rename), when the program ends early (a closed pipe), and on SIGINT or SIGTERM: the
//!   first [`AtomicFile`] installs a handler that removes every temporary file still
//!   registered and exits with 128 + the signal (130, 143). Messages name the user's
//!   path, never the temporary one.

use crate::UserError;
use std::cell::RefCell;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, Once};

thread_local! {
    /// Where stdout goes while [`capture`] runs on this thread.
    static CAPTURED: RefCell<Option<Vec<u8>>> = const { RefCell::new(None) };
}

/// Set when the commands run inside another program (the Python package): no signal
/// handler is installed, since the host owns SIGINT and SIGTERM.
static EMBEDDED: AtomicBool = AtomicBool::new(false);

/// Runs `f` with everything it prints to stdout (lines, and "-" outputs) collected
/// instead, and returns that too; no signal handler is installed for the files it writes.
pub fn capture<T>(f: impl FnOnce() -> T) -> (T, Vec<u8>) {
    EMBEDDED.store(true, Ordering::Relaxed);
    let before = CAPTURED.with(|c| c.replace(Some(Vec::new())));
    let value = f();
    let out = CAPTURED.with(|c| c.replace(before)).unwrap_or_default();
    (value, out)
}

/// Appends `bytes` to the capture, if one runs on this thread; false if none does.
fn to_capture(bytes: &[u8]) -> bool {
    CAPTURED.with(|c| match c.borrow_mut().as_mut() {
        Some(buf) => {
            buf.extend_from_slice(bytes);
            true
        }
        None => false,
    })
}

/// Standard output, or the capture while [`capture`] runs.
pub fn stdout_writer() -> Box<dyn Write + Send> {
    if CAPTURED.with(|c| c.borrow().is_some()) {
        Box::new(CaptureWriter)
    } else {
        Box::new(BufWriter::with_capacity(1 << 20, std::io::stdout()))
    }
}

/// A writer into this thread's capture.
struct CaptureWriter;

impl Write for CaptureWriter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if to_capture(buf) {
            Ok(buf.len())
        } else {
            std::io::stdout().write(buf)
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The temporary files not yet renamed into place or removed.
static TEMPS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Distinguishes the temporary files of one process.
static SERIAL: AtomicU64 = AtomicU64::new(0);
static HANDLER: Once = Once::new();

fn temps() -> MutexGuard<'static, Vec<PathBuf>> {
    TEMPS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes every registered temporary file; the guard is returned so that a caller about
/// to exit can keep any other thread from registering a new one.
fn remove_temps() -> MutexGuard<'static, Vec<PathBuf>> {
    let mut t = temps();
    for p in t.drain(..) {
        let _ = std::fs::remove_file(p);
    }
    t
}

/// Ends the program with `code` after removing every temporary file (instead of
/// `std::process::exit`, which runs no destructors).
pub fn exit(code: i32) -> ! {
    let _guard = remove_temps();
    std::process::exit(code)
}

/// On SIGINT and SIGTERM: remove the temporary files, exit with 128 + the signal.
fn install_signal_handler() {
    if EMBEDDED.load(Ordering::Relaxed) {
        return;
    }
    HANDLER.call_once(|| {
        use signal_hook::consts::{SIGINT, SIGTERM};
        // Best effort: without the handler a signal ends the program as it always did.
        if let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) {
            std::thread::spawn(move || {
                if let Some(sig) = signals.forever().next() {
                    exit(128 + sig);
                }
            });
        }
    });
}

/// `path` with every symlink followed (relative targets against the link's folder), to a
/// file that may not exist yet.
fn follow_links(path: &Path) -> Result<PathBuf, UserError> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let t = std::fs::read_link(&p)
                    .map_err(|e| UserError::io(format!("cannot follow {}: {e}", path.display())))?;
                p = match p.parent() {
                    Some(d) if t.is_relative() => d.join(t),
                    _ => t,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(UserError::io(format!(
        "cannot follow {}: too many levels of symbolic links",
        path.display()
    )))
}

/// A file being written; becomes `path` on [`AtomicFile::commit`], vanishes if dropped.
/// Writes every `(path, bytes)` whole or none of them: each is made in full beside its
/// target before any is committed, so one that cannot be written leaves none behind.
pub fn write_all_or_none(outputs: &[(&Path, Vec<u8>)]) -> Result<(), UserError> {
    let mut files = Vec::with_capacity(outputs.len());
    for (path, bytes) in outputs {
        let mut f = AtomicFile::create(path)?;
        f.writer()
            .write_all(bytes)
            .map_err(|e| UserError::io(format!("cannot write {}: {e}", path.display())))?;
        files.push(f);
    }
    for f in files {
        f.commit()?;
    }
    Ok(())
}

pub struct AtomicFile {
    /// The temporary file; None when writing a device or FIFO directly.
    tmp: Option<PathBuf>,
    /// The file the temporary one replaces (`path` with its symlinks followed).
    target: PathBuf,
    /// The path as the user gave it: the one messages name.
    path: PathBuf,
    writer: Option<BufWriter<File>>,
    committed: bool,
}

impl AtomicFile {
    /// Starts writing `path`: through a hidden temporary file beside it (beside its
    /// target if it is a symlink), or directly if it is a device or FIFO.
    pub fn create(path: &Path) -> Result<Self, UserError> {
        let shown = path.display();
        let cannot = |e: std::io::Error| UserError::io(format!("cannot create {shown}: {e}"));
        let target = follow_links(path)?;
        let existing = match std::fs::metadata(&target) {
            Ok(m) => Some(m),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(cannot(e)),
        };
        if let Some(m) = &existing {
            if m.is_dir() {
                return Err(UserError::io(format!(
                    "cannot write {shown}: it is a directory"
                )));
            }
            if !m.is_file() {
                let file = OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(cannot)?;
                return Ok(Self {
                    tmp: None,
                    target,
                    path: path.to_path_buf(),
                    writer: Some(BufWriter::with_capacity(1 << 20, file)),
                    committed: false,
                });
            }
        }
        let name = target
            .file_name()
            .ok_or_else(|| UserError::io(format!("output path {shown} names no file")))?;
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let tmp = dir.join(format!(
            ".{}.{}.{}.tmp",
            name.to_string_lossy(),
            std::process::id(),
            SERIAL.fetch_add(1, Ordering::Relaxed)
        ));
        install_signal_handler();
        // registered before it exists, so that a signal can never leave it behind
        temps().push(tmp.clone());
        let file = match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => f,
            Err(e) => {
                unregister(&tmp);
                return Err(cannot(e));
            }
        };
        if let Some(m) = &existing {
            // the replacement keeps the permissions of the file it replaces
            let _ = file.set_permissions(m.permissions());
        }
        Ok(Self {
            tmp: Some(tmp),
            target,
            path: path.to_path_buf(),
            writer: Some(BufWriter::with_capacity(1 << 20, file)),
            committed: false,
        })
    }

    /// The writer.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer.as_mut().expect("writer present until commit")
    }

    /// Flushes, syncs and renames the file into place (a device or FIFO: flushes). On
    /// error the temporary file is removed and the destination is untouched.
    pub fn commit(mut self) -> Result<(), UserError> {
        let shown = self.path.display().to_string();
        let w = self.writer.take().expect("writer present until commit");
        let file = w
            .into_inner()
            .map_err(|e| UserError::io(format!("cannot write {shown}: {}", e.error())))?;
        let Some(tmp) = &self.tmp else {
            self.committed = true;
            return Ok(());
        };
        file.sync_all()
            .map_err(|e| UserError::io(format!("cannot write {shown}: {e}")))?;
        drop(file);
        // under the lock: a signal either removes the temporary file before the rename
        // or finds it renamed (the destination then is whole)
        let mut t = temps();
        std::fs::rename(tmp, &self.target)
            .map_err(|e| UserError::io(format!("cannot write {shown}: {e}")))?;
        t.retain(|p| p != tmp);
        self.committed = true;
        Ok(())
    }
}

fn unregister(tmp: &Path) {
    temps().retain(|p| p != tmp);
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        self.writer = None;
        if let (Some(tmp), false) = (&self.tmp, self.committed) {
            let _ = std::fs::remove_file(tmp);
            unregister(tmp);
        }
    }
}

/// Where output goes: stdout ("-") or a file written atomically.
pub enum Sink {
    /// Standard output (or the capture, see [`capture`]).
    Stdout(Box<dyn Write + Send>),
    /// A file.
    File(AtomicFile),
}

impl Sink {
    /// Opens "-" as stdout, anything else as an atomic file.
    pub fn open(path: &Path) -> Result<Self, UserError> {
        if path.as_os_str() == "-" {
            Ok(Sink::Stdout(stdout_writer()))
        } else {
            Ok(Sink::File(AtomicFile::create(path)?))
        }
    }

    /// A command's `--output`: the file when given (whole or not at all), else stdout.
    pub fn output(path: Option<&Path>) -> Result<Self, UserError> {
        match path {
            Some(p) => Self::open(p),
            None => Ok(Sink::Stdout(stdout_writer())),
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
                .map_err(|e| UserError::io(format!("cannot write to stdout: {e}"))),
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
    if to_capture(format!("{line}\n").as_bytes()) {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    match out.write_fmt(line).and_then(|_| out.write_all(b"\n")) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => exit(0),
        Err(e) => Err(UserError::io(format!("cannot write to stdout: {e}"))),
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
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => exit(0),
        Err(e) => Err(UserError::io(format!("cannot write the output: {e}"))),
    }
}
