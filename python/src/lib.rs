//! `cascade_juggling._native`: the native half of the Python package.
//!
//! A shell over the library exactly like the `cascade` binary, and through the same
//! code: [`run`] runs a command line in-process (`cascade_cli::embed`) and returns what it
//! prints, the array functions ([`flights`], [`aim`], [`pattern_positions`]) parse their
//! model flags with the binary's own flag structs and call the library's batch calls.
//! Every call releases the GIL while it computes; a Rust panic is caught and raised as
//! `NativeError("internal", ...)`, never unwound into the interpreter.
//!
//! Errors are raised as `NativeError(kind, message)`; the Python layer turns them into
//! its exception classes and the flag names in the messages into keyword names.

use cascade::flight::space::{Launch3, Space, ThrowSpec};
use cascade::flight::table::{space_row, OUTPUT_COLUMNS, SPACE_COLUMNS};
use cascade::flight::{FlightError, Model};
use cascade::param::Param;
use cascade_cli::embed;
use cascade_cli::model_flags::ModelFlags;
use cascade_cli::space_flags::WindFlag;
use cascade_cli::{ErrorKind, UserError};
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use rayon::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

mod to_py;

create_exception!(
    _native,
    NativeError,
    PyException,
    "A failure of the native module: args are (kind, message)."
);

/// The exception for a user error: its kind's name and its message.
fn raise(e: UserError) -> PyErr {
    let kind = match e.kind {
        ErrorKind::Parameter => "parameter",
        ErrorKind::Siteswap => "siteswap",
        ErrorKind::Unreachable => "unreachable",
        ErrorKind::Merge => "merge",
        ErrorKind::Io => "io",
        ErrorKind::Other => "other",
    };
    NativeError::new_err((kind, e.message))
}

/// The Python error of a call's outcome: a user error as its kind, a panic as an
/// "internal" error with the panic's message.
fn settle<T>(r: std::thread::Result<Result<T, UserError>>) -> PyResult<T> {
    match r {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(raise(e)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            Err(internal(what))
        }
    }
}

/// An "internal" error: a bug to report.
fn internal(what: impl std::fmt::Display) -> PyErr {
    NativeError::new_err((
        "internal",
        format!("internal error (please report it): {what}"),
    ))
}

/// Runs `f` with the GIL released, a panic turned into an "internal" error.
fn detached<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, UserError> + Send,
) -> PyResult<T> {
    settle(py.detach(|| catch_unwind(AssertUnwindSafe(f))))
}

/// Runs the `cascade` command line `args` (the command first) in-process; returns its
/// exit code and everything it printed to stdout.
#[pyfunction]
fn run(py: Python<'_>, args: Vec<String>) -> PyResult<(u8, String)> {
    detached(py, || embed::run(&args).map(|o| (o.code, o.stdout)))
}

/// Every command and its flags, as JSON text (`cascade_cli::embed::commands`).
#[pyfunction]
fn commands() -> String {
    embed::commands().to_string()
}

/// The model and wind flags of the array calls.
#[derive(clap::Parser, Debug)]
struct ModelCall {
    #[command(flatten)]
    model: ModelFlags,
    #[command(flatten)]
    wind: WindFlag,
}

/// The model and its air from the flags `args`.
fn space_of(name: &str, args: &[String]) -> Result<Space<Model>, UserError> {
    let call: ModelCall = embed::parse_flags(name, args)?;
    let model = call.model.model()?;
    call.wind.space(model)
}

/// Rows per parallel task.
const CHUNK: usize = 2048;

// a flight's row (`space_row`) is 15 numbers, one under each column
const _: () = assert!(OUTPUT_COLUMNS.len() + SPACE_COLUMNS.len() == 15);

/// A contiguous float64 view of a 1-D array (the Python layer passes contiguous ones).
fn slice<'a>(a: &'a PyReadonlyArray1<'_, f64>, name: &str) -> PyResult<&'a [f64]> {
    a.as_slice().map_err(|_| {
        NativeError::new_err((
            "internal",
            format!("{name}: not a contiguous float64 array"),
        ))
    })
}

/// The first error of a parallel pass, by element index (deterministic whatever the
/// thread count).
fn first_error(errors: Vec<Option<(usize, UserError)>>) -> Result<(), UserError> {
    match errors.into_iter().flatten().min_by_key(|(i, _)| *i) {
        Some((i, e)) => Err(UserError::of(e.kind, format!("element {i}: {}", e.message))),
        None => Ok(()),
    }
}

/// The flights of n throws in space: speed (m/s), elevation (degrees), azimuth (degrees)
/// and catch height (m, relative to the release), each of length n, under the model the
/// flags `args` give. Returns an (n, 15) float64 array, the columns of
/// `cascade::flight::table::space_row` (NaN for a missing apex). `nan_on_error`: a
/// throw with no flight gives a row of NaN instead of the error of the first such row.
#[pyfunction]
#[pyo3(signature = (speed, angle, azimuth, catch_height, args, nan_on_error=false))]
fn flights<'py>(
    py: Python<'py>,
    speed: PyReadonlyArray1<'py, f64>,
    angle: PyReadonlyArray1<'py, f64>,
    azimuth: PyReadonlyArray1<'py, f64>,
    catch_height: PyReadonlyArray1<'py, f64>,
    args: Vec<String>,
    nan_on_error: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (s, a, z, h) = (
        slice(&speed, "speed")?,
        slice(&angle, "angle")?,
        slice(&azimuth, "azimuth")?,
        slice(&catch_height, "catch_height")?,
    );
    let n = s.len();
    if a.len() != n || z.len() != n || h.len() != n {
        return Err(NativeError::new_err((
            "internal",
            "flights: the four arrays differ in length",
        )));
    }
    let out = detached(py, || {
        let space = space_of("flights", &args)?;
        let mut out = vec![f64::NAN; n * 15];
        let errors: Vec<Option<(usize, UserError)>> = out
            .par_chunks_mut(CHUNK * 15)
            .enumerate()
            .map(|(c, rows)| {
                let start = c * CHUNK;
                let m = rows.len() / 15;
                let mut throws = Vec::with_capacity(m);
                let mut at = Vec::with_capacity(m);
                let mut first: Option<(usize, UserError)> = None;
                for k in start..start + m {
                    match Launch3::from_degrees(s[k], a[k], z[k]).and_then(|l| {
                        Param::CatchHeight
                            .check(h[k])
                            .map(|h| (l, h))
                            .map_err(Into::into)
                    }) {
                        Ok(t) => {
                            throws.push(t);
                            at.push(k - start);
                        }
                        Err(e) if first.is_none() && !nan_on_error => {
                            first = Some((k, flight_error(e)));
                        }
                        Err(_) => {}
                    }
                }
                let mut flown = vec![Err(FlightError::NoLanding { searched_s: 0.0 }); throws.len()];
                space.flights(&throws, &mut flown);
                for ((f, (launch, _)), &r) in flown.into_iter().zip(&throws).zip(&at) {
                    match f {
                        Ok(f) => {
                            for (cell, v) in rows[r * 15..r * 15 + 15]
                                .iter_mut()
                                .zip(space_row(launch, &f))
                            {
                                *cell = v.unwrap_or(f64::NAN);
                            }
                        }
                        Err(e) if !nan_on_error => {
                            let k = start + r;
                            if first.as_ref().is_none_or(|(i, _)| k < *i) {
                                first = Some((k, flight_error(e)));
                            }
                        }
                        Err(_) => {}
                    }
                }
                first
            })
            .collect();
        first_error(errors)?;
        Ok(out)
    })?;
    Ok(Array2::from_shape_vec((n, 15), out)
        .expect("n × 15 values")
        .into_pyarray(py))
}

/// A flight error under the Python names of the array calls' inputs.
fn flight_error(e: FlightError) -> UserError {
    embed::named_error(
        e,
        &[
            (Param::Elevation, "--angle"),
            (Param::Position, "--from/--to"),
        ],
    )
}

/// Aims n throws in space from `from_m` to `to_m` ((n, 3) each, flattened), in the
/// flight times `flight_time` (s) or at the speeds `speed` (m/s; `high`: the lob where
/// there are two), under the model the flags `args` give. Returns an (n, 10) float64
/// array: speed_m_s, elevation_deg, azimuth_deg, launch_vx/vy/vz_m_s, flight_time_s,
/// miss_m, iterations (NaN for an aim at a speed) and solutions (1 for an aim in a
/// time; 1 or 2 at a speed).
#[pyfunction]
#[pyo3(signature = (from_m, to_m, flight_time, speed, args, high=false, nan_on_error=false))]
#[allow(clippy::too_many_arguments)]
fn aim<'py>(
    py: Python<'py>,
    from_m: PyReadonlyArray1<'py, f64>,
    to_m: PyReadonlyArray1<'py, f64>,
    flight_time: Option<PyReadonlyArray1<'py, f64>>,
    speed: Option<PyReadonlyArray1<'py, f64>>,
    args: Vec<String>,
    high: bool,
    nan_on_error: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    const COLS: usize = 10;
    let (f, t) = (slice(&from_m, "from_")?, slice(&to_m, "to")?);
    let n = f.len() / 3;
    let (by_time, given) = match (&flight_time, &speed) {
        (Some(t), None) => (true, slice(t, "flight_time")?),
        (None, Some(s)) => (false, slice(s, "speed")?),
        _ => {
            return Err(NativeError::new_err((
                "parameter",
                "give exactly one of flight_time and speed",
            )))
        }
    };
    if t.len() != 3 * n || given.len() != n || f.len() != 3 * n {
        return Err(NativeError::new_err((
            "internal",
            "aim: the arrays differ in length",
        )));
    }
    let out = detached(py, || {
        let space = space_of("aim", &args)?;
        let mut out = vec![f64::NAN; n * COLS];
        let errors: Vec<Option<(usize, UserError)>> = out
            .par_chunks_mut(COLS)
            .enumerate()
            .map(|(k, row)| {
                let p = [f[3 * k], f[3 * k + 1], f[3 * k + 2]];
                let q = [t[3 * k], t[3 * k + 1], t[3 * k + 2]];
                let r = if by_time {
                    space.aim(p, q, given[k]).map(|a| {
                        [
                            a.speed_m_s,
                            a.elevation_deg,
                            a.azimuth_deg,
                            a.launch_velocity_m_s[0],
                            a.launch_velocity_m_s[1],
                            a.launch_velocity_m_s[2],
                            given[k],
                            a.miss_m,
                            f64::from(a.iterations),
                            1.0,
                        ]
                    })
                } else {
                    space.aim_at_speed(p, q, given[k]).and_then(|all| {
                        let pick = if high { all.last() } else { all.first() };
                        let a = pick.ok_or(FlightError::NoLanding { searched_s: 0.0 })?;
                        Ok([
                            given[k],
                            a.elevation_deg,
                            a.azimuth_deg,
                            a.launch_velocity_m_s[0],
                            a.launch_velocity_m_s[1],
                            a.launch_velocity_m_s[2],
                            a.flight_time_s,
                            a.miss_m,
                            f64::NAN,
                            all.len() as f64,
                        ])
                    })
                };
                match r {
                    Ok(v) => {
                        row.copy_from_slice(&v);
                        None
                    }
                    Err(_) if nan_on_error => None,
                    Err(e) => Some((
                        k,
                        embed::named_error(
                            e,
                            &[
                                (Param::Position, "--from/--to"),
                                (Param::FlightTime, "--flight-time"),
                                (Param::LaunchSpeed, "--speed"),
                            ],
                        ),
                    )),
                }
            })
            .collect();
        first_error(errors)?;
        Ok(out)
    })?;
    Ok(Array2::from_shape_vec((n, COLS), out)
        .expect("n × 10 values")
        .into_pyarray(py))
}

/// The ball positions of `cascade pattern ARGS`: sample times (s), positions (samples,
/// balls, 3) in m, and whether each ball is in flight (samples, balls).
#[pyfunction]
#[allow(clippy::type_complexity)]
fn pattern_positions<'py>(
    py: Python<'py>,
    args: Vec<String>,
) -> PyResult<(
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray3<f64>>,
    Bound<'py, PyArray2<bool>>,
)> {
    let p = detached(py, || embed::pattern_positions(&args))?;
    let t = p.times_s.len();
    let xyz = Array3::from_shape_vec((t, p.balls, 3), p.xyz_m).expect("times × balls × 3");
    let fly = Array2::from_shape_vec((t, p.balls), p.in_flight).expect("times × balls");
    Ok((
        p.times_s.into_pyarray(py),
        xyz.into_pyarray(py),
        fly.into_pyarray(py),
    ))
}

/// `cascade merge --json` of shard documents given as (name, JSON text) pairs.
#[pyfunction]
fn merge(py: Python<'_>, documents: Vec<(String, String)>) -> PyResult<String> {
    detached(py, || embed::merge(&documents))
}

/// A model in its air, made once from its flags, for many single throws
/// (`cascade_juggling.throw` keeps one per distinct set of model keywords).
#[pyclass(frozen, module = "cascade_juggling._native")]
struct Thrower {
    flags: ModelFlags,
    space: Space<Model>,
    keys: to_py::Keys,
}

#[pymethods]
impl Thrower {
    /// The model the flags `args` give (`--gravity`, `--quadratic-drag`, `--wind`, ...).
    #[new]
    fn new(py: Python<'_>, args: Vec<String>) -> PyResult<Self> {
        detached(py, || {
            let call: ModelCall = embed::parse_flags("throw", &args)?;
            let model = call.model.model()?;
            let space = call.wind.space(model)?;
            Ok(Thrower {
                flags: call.model,
                space,
                keys: to_py::Keys::default(),
            })
        })
    }

    /// `cascade throw --json` of one throw under this model: a dict.
    fn throw<'py>(
        &self,
        py: Python<'py>,
        speed: f64,
        angle: f64,
        azimuth: f64,
        from_m: [f64; 3],
        catch_height: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let spec = ThrowSpec {
            speed_m_s: speed,
            elevation_deg: angle,
            azimuth_deg: azimuth,
            from_m,
            catch_height_m: catch_height,
        };
        let doc = settle(catch_unwind(AssertUnwindSafe(|| {
            cascade_cli::throw::document(&self.flags, &self.space, &spec)
        })))?;
        to_py::to_py(py, &self.keys, &doc).map_err(internal)
    }
}

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("NativeError", m.py().get_type::<NativeError>())?;
    m.add_class::<Thrower>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(commands, m)?)?;
    m.add_function(wrap_pyfunction!(flights, m)?)?;
    m.add_function(wrap_pyfunction!(aim, m)?)?;
    m.add_function(wrap_pyfunction!(pattern_positions, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // the columns of `flights` after its inputs: the flights table's, in space
    let columns: Vec<&str> = OUTPUT_COLUMNS
        .iter()
        .chain(&SPACE_COLUMNS)
        .copied()
        .collect();
    m.add("FLIGHT_COLUMNS", columns)?;
    Ok(())
}
