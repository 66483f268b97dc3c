//! The Lagrangian engine: equations of motion derived from a Lagrangian L(q, q̇, t), a
//! Rayleigh dissipation function D(q, q̇) and generalized forces Q, by automatic
//! differentiation.
//!
//! The Euler-Lagrange equations with dissipation (paper eq. 40, with the Rayleigh term
//! its Table 2 lists but never uses):
//!
//! ```text
//! d/dt(∂L/∂q̇) - ∂L/∂q + ∂D/∂q̇ = Q
//! ```
//!
//! Expanding the total derivative, d/dt(∂L/∂q̇) = M q̈ + C q̇ + ∂²L/∂q̇∂t with the mass
//! matrix M = ∂²L/∂q̇² and the mixed block C = ∂²L/∂q̇∂q, so the accelerations solve
//!
//! ```text
//! M q̈ = ∂L/∂q - C q̇ - ∂²L/∂q̇∂t - ∂D/∂q̇ + Q.
//! ```
//!
//! All of ∂L/∂q, M, C and ∂²L/∂q̇∂t come from one Hessian of L over z = (q, q̇, t) in
//! second-order dual numbers (num-dual's `Dual2Vec`), and ∂D/∂q̇ from one gradient; the
//! user writes L and D once, as generic code ([`System`]) or in the expression language
//! ([`expr`], [`ExprSystem`]). M is factorised by LU with partial pivoting; a singular M
//! (no kinetic energy in some coordinate) is an error. The first-order system
//! (q, q̇)' = (q̇, q̈), of any size up to [`MAX_COORDINATES`] coordinates, is integrated
//! with the project's Dormand-Prince 8(5,3) integrator on a run-time-sized state, by its
//! stepping with events: samples come from each step's dense output, and the optional
//! stop event from the integrator's event finder.
//!
//! The paper's system (§2.5): the planar ball L = ½m(ẋ² + ẏ²) - mgy (eqs. 36-39) gives
//! ẍ = 0, ÿ = -g (eqs. 41-44; the paper's intermediate ∂L/∂y = mg has the wrong sign,
//! ∂L/∂y = -mg). With D = ½c(ẋ² + ẏ²) it gives the linear drag equations (29-30),
//! λ = c/m; with D = (k/3)(ẋ² + ẏ²)^{3/2} the quadratic drag equations (24-25), b = k/m.
//! The n balls of the cascade are the same reference solution in the shifted time
//! τ = t - t_{k,m} (eqs. 45-51, 58): see [`PointBall`] and the tests.
//!
//! ```
//! use cascade::lagrange::{accelerations, ExprSystem};
//! // A pendulum of length l in the expression language: θ̈ = -(g/l) sin θ.
//! let params = [("l".to_string(), 0.5), ("g".to_string(), 9.80665)];
//! let p = ExprSystem::new(&["th".to_string()], "0.5*l^2*th_dot^2 + g*l*cos(th)", None, &params)?;
//! let a = accelerations(&p, 0.0, &[0.3], &[0.0])?;
//! assert!((a[0] + 9.80665 / 0.5 * 0.3f64.sin()).abs() < 1e-13);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod dag;
pub mod expr;

use crate::integrate::{Direction, Dop853, IntegrateError, OdeSystem, Settings};
use crate::param::{Param, ParamError};
use nalgebra::{DMatrix, DVector};
use num_dual::{gradient, hessian, DualNum};
use thiserror::Error;

/// What can go wrong deriving or integrating the equations of motion.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum LagrangeError {
    /// The mass matrix ∂²L/∂q̇² is singular at this state.
    #[error("the mass matrix ∂²L/∂q̇² is singular at t = {t} (does every coordinate have kinetic energy?)")]
    SingularMassMatrix {
        /// Time of the state.
        t: f64,
    },
    /// Evaluating L, D or Q failed (the message names the state).
    #[error("evaluation failed: {0}")]
    Eval(String),
    /// A derived quantity (or the state itself) is not finite at this state: an
    /// overflow in L or D (`exp(1000)`), or a derivative that does not exist there.
    #[error("{quantity} is not finite ({value}) at t = {t} s ({state})")]
    NotFinite {
        /// Which quantity: L, a derivative such as ∂²L/∂x_dot∂x_dot, D, Q or q̈.
        quantity: String,
        /// Its value (inf or NaN).
        value: f64,
        /// Time of the state.
        t: f64,
        /// The state, its first coordinates and velocities.
        state: String,
    },
    /// The state has the wrong length.
    #[error("expected {expected} values, got {got}")]
    Dimension {
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// The integration failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// A parameter is out of range.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// The trajectory would hold more numbers than [`MAX_TRAJECTORY_VALUES`]: samples ×
    /// (2n + 1) values (t, q, q̇ at every sample).
    #[error("t_end / sample_dt asks for {} samples of {values_per_sample} values (t and {coordinates} coordinates with their velocities), {} numbers; at most {} are kept", crate::param::count_text(*.samples), crate::param::count_text(*.samples * *.values_per_sample as f64), MAX_TRAJECTORY_VALUES)]
    TooManySamples {
        /// Samples asked for, t_end / sample_dt + 2 (may be infinite).
        samples: f64,
        /// Coordinates n.
        coordinates: usize,
        /// Numbers per sample, 2n + 1.
        values_per_sample: usize,
    },
}

/// The most numbers a [`Trajectory`] holds, samples × (2n + 1): 2·10⁷ numbers, 160 MB
/// of f64 (under 1 GB with each sample's own allocations at n = 1); a longer run is
/// refused before it starts rather than grown until memory runs out.
pub const MAX_TRAJECTORY_VALUES: u64 = 20_000_000;

/// A mechanical system: L, D and Q, written once for any number type.
pub trait System {
    /// Number of generalized coordinates.
    fn dof(&self) -> usize;

    /// The Lagrangian L(q, q̇, t), J.
    fn lagrangian<D: DualNum<Primitive = f64>>(
        &self,
        t: D,
        q: &[D],
        qd: &[D],
    ) -> Result<D, LagrangeError>;

    /// The Rayleigh dissipation function D(q, q̇), W. Default: none.
    fn dissipation<D: DualNum<Primitive = f64>>(
        &self,
        _q: &[D],
        _qd: &[D],
    ) -> Result<D, LagrangeError> {
        Ok(D::from(0.0))
    }

    /// Generalized forces Q(t, q, q̇) not derived from a potential. Default: none.
    fn forces(&self, _t: f64, _q: &[f64], _qd: &[f64]) -> Result<Vec<f64>, LagrangeError> {
        Ok(vec![0.0; self.dof()])
    }

    /// The name of coordinate i (0-based) in messages. Default: q1, q2, …
    fn coordinate_name(&self, i: usize) -> String {
        format!("q{}", i + 1)
    }
}

/// How many coordinates a message shows of a state.
const STATE_SHOWN: usize = 4;

/// The state for a message: its first few coordinates and velocities by name.
fn state_text<S: System>(sys: &S, q: &[f64], qd: &[f64]) -> String {
    let mut parts: Vec<String> = Vec::new();
    for (i, (x, v)) in q.iter().zip(qd).enumerate().take(STATE_SHOWN) {
        let name = sys.coordinate_name(i);
        parts.push(format!("{name} = {x}, {name}_dot = {v}"));
    }
    if q.len() > STATE_SHOWN {
        parts.push(format!("… {} coordinates in all", q.len()));
    }
    parts.join(", ")
}

/// The first non-finite entry of `values`, named by `name(index)`.
fn first_non_finite(
    values: impl IntoIterator<Item = f64>,
    name: impl Fn(usize) -> String,
) -> Option<(String, f64)> {
    values
        .into_iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
        .map(|(i, v)| (name(i), v))
}

/// The pieces of the Euler-Lagrange equations at one state.
#[derive(Clone, Debug, PartialEq)]
pub struct Derived {
    /// L.
    pub lagrangian: f64,
    /// ∂L/∂q.
    pub dl_dq: DVector<f64>,
    /// ∂L/∂q̇ (the generalized momenta).
    pub momenta: DVector<f64>,
    /// M = ∂²L/∂q̇².
    pub mass_matrix: DMatrix<f64>,
    /// C = ∂²L/∂q̇∂q.
    pub mixed: DMatrix<f64>,
    /// ∂²L/∂q̇∂t.
    pub dl_dqdot_dt: DVector<f64>,
    /// ∂D/∂q̇.
    pub dd_dqdot: DVector<f64>,
    /// D.
    pub dissipation: f64,
    /// Q.
    pub forces: DVector<f64>,
    /// q̈.
    pub accelerations: DVector<f64>,
}

fn check_len(expected: usize, got: usize) -> Result<(), LagrangeError> {
    if expected == got {
        Ok(())
    } else {
        Err(LagrangeError::Dimension { expected, got })
    }
}

/// Derives the equations of motion at (t, q, q̇) and solves them for q̈. A state, or a
/// quantity the equations use (L, its first and second derivatives, D, ∂D/∂q̇, Q, q̈),
/// that is not finite is a [`LagrangeError::NotFinite`] naming it; an evaluation error
/// names the state.
pub fn derive<S: System>(sys: &S, t: f64, q: &[f64], qd: &[f64]) -> Result<Derived, LagrangeError> {
    let n = sys.dof();
    check_len(n, q.len())?;
    check_len(n, qd.len())?;
    let state = || state_text(sys, q, qd);
    let not_finite = |(quantity, value): (String, f64)| LagrangeError::NotFinite {
        quantity,
        value,
        t,
        state: state(),
    };
    let at_state = |e: LagrangeError| match e {
        LagrangeError::Eval(m) => LagrangeError::Eval(format!("{m}, at t = {t} s ({})", state())),
        other => other,
    };
    // names of the slots of z = (q, q̇, t)
    let z_name = |k: usize| -> String {
        if k < n {
            sys.coordinate_name(k)
        } else if k < 2 * n {
            format!("{}_dot", sys.coordinate_name(k - n))
        } else {
            "t".into()
        }
    };
    let z_values = q.iter().chain(qd).chain([&t]).copied();
    if let Some((name, v)) = first_non_finite(z_values, z_name) {
        return Err(not_finite((format!("the state's {name}"), v)));
    }
    let mut z = DVector::zeros(2 * n + 1);
    z.rows_mut(0, n).copy_from_slice(q);
    z.rows_mut(n, n).copy_from_slice(qd);
    z[2 * n] = t;
    let (l, grad, h) = hessian(
        |z: DVector<_>| {
            let v: Vec<_> = z.iter().cloned().collect();
            sys.lagrangian(v[2 * n].clone(), &v[..n], &v[n..2 * n])
        },
        &z,
    )
    .map_err(at_state)?;
    let (dval, dgrad) = gradient(
        |z: DVector<_>| {
            let v: Vec<_> = z.iter().cloned().collect();
            sys.dissipation(&v[..n], &v[n..2 * n])
        },
        &z,
    )
    .map_err(at_state)?;
    let forces = DVector::from_vec(sys.forces(t, q, qd).map_err(at_state)?);
    check_len(n, forces.len())?;
    let mass = h.view((n, n), (n, n)).into_owned();
    let mixed = h.view((n, 0), (n, n)).into_owned();
    let ldt = h.view((n, 2 * n), (n, 1)).column(0).into_owned();
    let dl_dq = grad.rows(0, n).into_owned();
    let momenta = grad.rows(n, n).into_owned();
    let dd = dgrad.rows(n, n).into_owned();
    // every quantity the equations use, in the order a reader derives them
    let checks = [
        first_non_finite([l], |_| "the Lagrangian L".into()),
        first_non_finite(dl_dq.iter().copied(), |i| format!("∂L/∂{}", z_name(i))),
        first_non_finite(momenta.iter().copied(), |i| {
            format!("∂L/∂{}", z_name(n + i))
        }),
        // column-major: entry k is row k % n, column k / n
        first_non_finite(mass.iter().copied(), |k| {
            format!("∂²L/∂{}∂{}", z_name(n + k % n), z_name(n + k / n))
        }),
        first_non_finite(mixed.iter().copied(), |k| {
            format!("∂²L/∂{}∂{}", z_name(n + k % n), z_name(k / n))
        }),
        first_non_finite(ldt.iter().copied(), |i| format!("∂²L/∂{}∂t", z_name(n + i))),
        first_non_finite([dval], |_| "the dissipation function D".into()),
        first_non_finite(dd.iter().copied(), |i| format!("∂D/∂{}", z_name(n + i))),
        first_non_finite(forces.iter().copied(), |i| {
            format!("the generalized force on {}", z_name(i))
        }),
    ];
    if let Some(bad) = checks.into_iter().flatten().next() {
        return Err(not_finite(bad));
    }
    let qdv = DVector::from_column_slice(qd);
    let rhs = &dl_dq - &mixed * &qdv - &ldt - &dd + &forces;
    let acc = solve(&mass, &rhs).ok_or(LagrangeError::SingularMassMatrix { t })?;
    if let Some(bad) = first_non_finite(acc.iter().copied(), |i| {
        format!("the acceleration of {}", z_name(i))
    }) {
        return Err(not_finite(bad));
    }
    Ok(Derived {
        lagrangian: l,
        dl_dq,
        momenta,
        mass_matrix: mass,
        mixed,
        dl_dqdot_dt: ldt,
        dd_dqdot: dd,
        dissipation: dval,
        forces,
        accelerations: acc,
    })
}

/// Solves M x = b by LU with partial pivoting; None when M is singular to working
/// precision (a pivot below 1e-13 of the largest).
fn solve(m: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    let scale = m.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    let lu = m.clone().lu();
    let u = lu.u();
    let pivot_min = (0..u.nrows())
        .map(|i| u[(i, i)].abs())
        .fold(f64::INFINITY, f64::min);
    if pivot_min <= 1e-13 * scale {
        return None;
    }
    lu.solve(b)
}

/// The accelerations q̈ at (t, q, q̇).
pub fn accelerations<S: System>(
    sys: &S,
    t: f64,
    q: &[f64],
    qd: &[f64],
) -> Result<Vec<f64>, LagrangeError> {
    Ok(derive(sys, t, q, qd)?
        .accelerations
        .iter()
        .copied()
        .collect())
}

/// The energy function h = q̇·∂L/∂q̇ - L (Jacobi's integral), J. Conserved when L does
/// not depend on t and there is no D or Q; with D, dh/dt = -q̇·∂D/∂q̇ (Rayleigh).
pub fn energy<S: System>(sys: &S, t: f64, q: &[f64], qd: &[f64]) -> Result<f64, LagrangeError> {
    let d = derive(sys, t, q, qd)?;
    Ok(d.momenta.iter().zip(qd).map(|(p, v)| p * v).sum::<f64>() - d.lagrangian)
}

/// One sample of a trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Coordinates q.
    pub q: Vec<f64>,
    /// Velocities q̇.
    pub qd: Vec<f64>,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Samples at the requested spacing before the run's end (t = 0, dt, 2dt, …), then
    /// the final state, at the end time or at the event: the last sample is always
    /// `last`, whether or not the end time is a multiple of dt. A grid time within
    /// 1e-9 dt of the end is the final sample itself, not a second one.
    pub samples: Vec<Sample>,
    /// The final state (also the last of `samples`).
    pub last: Sample,
    /// Whether the stop event fired (else the run reached its end time).
    pub stopped_by_event: bool,
}

/// The largest number of coordinates [`simulate`] takes. Each evaluation of the
/// equations of motion takes the Hessian of L over (q, q̇, t) in dual numbers that carry
/// (2n + 1)² second derivatives each (2 MB apiece at n = 256), so the cost of one
/// evaluation grows as n² per operation of L; beyond a few hundred coordinates the
/// engine is the wrong tool rather than merely slow.
/// (The range of [`Param::Coordinates`].)
pub const MAX_COORDINATES: usize = 256;

/// An event: g(t, q, q̇) crossing zero in a direction.
pub type EventFn<'a> = &'a dyn Fn(f64, &[f64], &[f64]) -> f64;

/// The first-order system y = (q, q̇), y' = (q̇, q̈), of any size. An error of the
/// equations of motion is kept (the first one) and the derivative comes back as NaN,
/// which stops the step; the run then reports the kept error.
struct FirstOrder<'a, S: System> {
    sys: &'a S,
    n: usize,
    error: std::cell::RefCell<Option<LagrangeError>>,
}

impl<S: System> OdeSystem<Vec<f64>> for FirstOrder<'_, S> {
    fn rhs(&self, t: f64, y: &Vec<f64>) -> Vec<f64> {
        let n = self.n;
        let mut out = vec![f64::NAN; 2 * n];
        match accelerations(self.sys, t, &y[..n], &y[n..]) {
            Ok(a) => {
                out[..n].copy_from_slice(&y[n..]);
                out[n..].copy_from_slice(&a);
            }
            Err(e) => {
                let mut slot = self.error.borrow_mut();
                if slot.is_none() {
                    *slot = Some(e);
                }
            }
        }
        out
    }
}

/// Settings of a run.
#[derive(Clone, Copy, Debug)]
pub struct RunSettings {
    /// Largest end time, s (> 0).
    pub t_end: f64,
    /// Spacing of the output samples, s (> 0).
    pub sample_dt: f64,
    /// Integrator settings.
    pub integrator: Settings,
}

/// The run itself, once the input is checked: the integrator's stepping with events,
/// sampled inside each accepted step from its dense output.
fn run<S: System>(
    sys: &S,
    q0: &[f64],
    qd0: &[f64],
    settings: RunSettings,
    event: Option<(EventFn<'_>, Direction)>,
) -> Result<Trajectory, LagrangeError> {
    let n = q0.len();
    let fo = FirstOrder {
        sys,
        n,
        error: std::cell::RefCell::new(None),
    };
    let y0: Vec<f64> = q0.iter().chain(qd0).copied().collect();
    // fail early, with the real reason, if the start is already singular
    accelerations(sys, 0.0, q0, qd0)?;
    let integ = settings.integrator.capped_max_step(settings.sample_dt);
    let failed = |e: IntegrateError| fo.error.borrow_mut().take().unwrap_or(e.into());
    let mut rk = Dop853::new(&fo, 0.0, y0.clone(), settings.t_end, integ).map_err(failed)?;
    let sample = |t: f64, y: &[f64]| Sample {
        t,
        q: y[..n].to_vec(),
        qd: y[n..].to_vec(),
    };
    let mut watch = event
        .map(|(g, dir)| rk.watch(move |t: f64, y: &Vec<f64>| g(t, &y[..n], &y[n..]), dir))
        .transpose()?;
    let mut samples = vec![sample(0.0, &y0)];
    let mut next = 1u64;
    loop {
        if rk.t() >= settings.t_end {
            let last = sample(rk.t(), rk.y());
            samples.push(last.clone());
            return Ok(Trajectory {
                last,
                samples,
                stopped_by_event: false,
            });
        }
        let limit = settings.t_end - rk.t();
        let stepped = match watch.as_mut() {
            Some(w) => rk.step_watching(w, limit),
            None => rk.step(limit).map(|_| None),
        };
        let event_time = stepped.map_err(failed)?;
        if let Some(e) = fo.error.borrow_mut().take() {
            return Err(e);
        }
        // stop time for sampling: the event inside this step, or the step's end
        let (t_stop, stop_state) = match event_time {
            Some(te) => (te, watch.as_ref().map(|w| rk.event_state(w, te))),
            None => (rk.t(), None),
        };
        // grid times before the stop; the run's end (the event or t_end) is itself the
        // final sample, so a grid time within rounding of it is left to that
        let ends = event_time.is_some() || rk.t() >= settings.t_end;
        let cut = if ends {
            t_stop - 1e-9 * settings.sample_dt
        } else {
            t_stop
        };
        while (next as f64) * settings.sample_dt < cut {
            let ts = next as f64 * settings.sample_dt;
            let ys = rk.interpolate(ts);
            samples.push(sample(ts, &ys));
            next += 1;
        }
        if let Some(ye) = stop_state {
            let last = sample(t_stop, &ye);
            samples.push(last.clone());
            return Ok(Trajectory {
                samples,
                last,
                stopped_by_event: true,
            });
        }
    }
}

/// Integrates the system from (q0, q̇0) at t = 0 until `settings.t_end` or until the
/// event fires, with samples every `settings.sample_dt` (the integrator's steps are
/// capped at that spacing). Any number of coordinates from 1 to [`MAX_COORDINATES`];
/// an out-of-range count, end time or spacing is a [`LagrangeError::Param`].
///
/// ```
/// use cascade::integrate::{Direction, Settings};
/// use cascade::lagrange::{simulate, Pendulum, RunSettings};
/// // A 1 m pendulum released at rest from 0.1 rad: the first swing through θ = 0 comes
/// // after a quarter period, (π/2) sqrt(l/g) (1 + θ0²/16 + ...).
/// let p = Pendulum { mass_kg: 1.0, length_m: 1.0, gravity_m_s2: 9.80665 };
/// let settings = RunSettings { t_end: 2.0, sample_dt: 0.1, integrator: Settings::default() };
/// let down = |_t: f64, q: &[f64], _qd: &[f64]| q[0];
/// let tr = simulate(&p, &[0.1], &[0.0], settings, Some((&down, Direction::Falling)))?;
/// let quarter = std::f64::consts::FRAC_PI_2 / 9.80665f64.sqrt() * (1.0 + 0.01 / 16.0);
/// assert!(tr.stopped_by_event && (tr.last.t - quarter).abs() < 1e-5);
/// # Ok::<(), cascade::lagrange::LagrangeError>(())
/// ```
pub fn simulate<S: System>(
    sys: &S,
    q0: &[f64],
    qd0: &[f64],
    settings: RunSettings,
    event: Option<(EventFn<'_>, Direction)>,
) -> Result<Trajectory, LagrangeError> {
    let n = sys.dof();
    Param::Coordinates.check(n as f64)?;
    check_len(n, q0.len())?;
    check_len(n, qd0.len())?;
    Param::EndTime.check(settings.t_end)?;
    Param::SampleStep.check(settings.sample_dt)?;
    // the grid, the start and the final state; checked in f64 before any count is cast
    let samples = (settings.t_end / settings.sample_dt).floor() + 2.0;
    let values_per_sample = 2 * n + 1;
    if samples * values_per_sample as f64 > MAX_TRAJECTORY_VALUES as f64 {
        return Err(LagrangeError::TooManySamples {
            samples,
            coordinates: n,
            values_per_sample,
        });
    }
    run(sys, q0, qd0, settings, event)
}

/// A point ball in Cartesian coordinates, y up: (x, y) in the vertical plane (paper
/// eqs. 36-39) or (x, y, z) in space:
/// L = ½m·abs(q̇)² - mgy, with an optional Rayleigh function D = ½c·abs(q̇)² (linear
/// drag, λ = c/m) + (k/3)·abs(q̇)³ (quadratic drag, b = k/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointBall {
    /// Number of coordinates: 2 (planar) or 3 (spatial).
    pub dims: usize,
    /// Mass m, kg.
    pub mass_kg: f64,
    /// Gravity g, m/s².
    pub gravity_m_s2: f64,
    /// Linear dissipation coefficient c, kg/s.
    pub linear_c_kg_s: f64,
    /// Quadratic dissipation coefficient k, kg/m.
    pub quadratic_k_kg_m: f64,
}

impl PointBall {
    /// The paper's planar ball (x, y).
    pub fn planar(
        mass_kg: f64,
        gravity_m_s2: f64,
        linear_c_kg_s: f64,
        quadratic_k_kg_m: f64,
    ) -> Self {
        Self {
            dims: 2,
            mass_kg,
            gravity_m_s2,
            linear_c_kg_s,
            quadratic_k_kg_m,
        }
    }

    /// A ball in space (x, y, z), y up.
    pub fn spatial(
        mass_kg: f64,
        gravity_m_s2: f64,
        linear_c_kg_s: f64,
        quadratic_k_kg_m: f64,
    ) -> Self {
        Self {
            dims: 3,
            ..Self::planar(mass_kg, gravity_m_s2, linear_c_kg_s, quadratic_k_kg_m)
        }
    }
}

impl System for PointBall {
    fn dof(&self) -> usize {
        self.dims
    }
    fn lagrangian<D: DualNum<Primitive = f64>>(
        &self,
        _t: D,
        q: &[D],
        qd: &[D],
    ) -> Result<D, LagrangeError> {
        let v2: D = qd.iter().map(|v| v.clone() * v.clone()).sum();
        Ok(v2 * (0.5 * self.mass_kg) - q[1].clone() * (self.mass_kg * self.gravity_m_s2))
    }
    fn dissipation<D: DualNum<Primitive = f64>>(
        &self,
        _q: &[D],
        qd: &[D],
    ) -> Result<D, LagrangeError> {
        let v2: D = qd.iter().map(|v| v.clone() * v.clone()).sum();
        let mut d = v2.clone() * (0.5 * self.linear_c_kg_s);
        if self.quadratic_k_kg_m != 0.0 {
            d += v2.powf(1.5) * (self.quadratic_k_kg_m / 3.0);
        }
        Ok(d)
    }
}

/// A ball in polar coordinates (r, φ) about the launch point, φ from the horizontal:
/// L = ½m(ṙ² + r²φ̇²) - m g r sinφ. Its mass matrix diag(m, m r²) depends on q.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolarBall {
    /// Mass m, kg.
    pub mass_kg: f64,
    /// Gravity g, m/s².
    pub gravity_m_s2: f64,
}

impl System for PolarBall {
    fn dof(&self) -> usize {
        2
    }
    fn lagrangian<D: DualNum<Primitive = f64>>(
        &self,
        _t: D,
        q: &[D],
        qd: &[D],
    ) -> Result<D, LagrangeError> {
        let (r, phi) = (q[0].clone(), q[1].clone());
        let m = self.mass_kg;
        Ok(
            (qd[0].clone() * qd[0].clone() + r.clone() * r.clone() * qd[1].clone() * qd[1].clone())
                * (0.5 * m)
                - r * phi.sin() * (m * self.gravity_m_s2),
        )
    }
}

/// A plane pendulum of length l: L = ½ m l² θ̇² + m g l cos θ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pendulum {
    /// Mass m, kg.
    pub mass_kg: f64,
    /// Length l, m.
    pub length_m: f64,
    /// Gravity g, m/s².
    pub gravity_m_s2: f64,
}

impl System for Pendulum {
    fn dof(&self) -> usize {
        1
    }
    fn lagrangian<D: DualNum<Primitive = f64>>(
        &self,
        _t: D,
        q: &[D],
        qd: &[D],
    ) -> Result<D, LagrangeError> {
        let (m, l, g) = (self.mass_kg, self.length_m, self.gravity_m_s2);
        Ok(qd[0].clone() * qd[0].clone() * (0.5 * m * l * l) + q[0].cos() * (m * g * l))
    }
}

/// A system written in the expression language: coordinates, L, optional D, parameters.
/// L and D are evaluated with their common subexpressions shared (same values as
/// evaluating the parsed trees, fewer operations).
#[derive(Clone, Debug, PartialEq)]
pub struct ExprSystem {
    coords: Vec<String>,
    lagrangian: dag::Dag,
    dissipation: Option<dag::Dag>,
    params: Vec<f64>,
}

impl ExprSystem {
    /// The variable names, in slot order: the coordinates, their velocities
    /// `<name>_dot`, `t`, then the parameters.
    pub fn names(coords: &[String], params: &[(String, f64)]) -> Vec<String> {
        let mut names: Vec<String> = coords.to_vec();
        names.extend(coords.iter().map(|c| format!("{c}_dot")));
        names.push("t".into());
        names.extend(params.iter().map(|(n, _)| n.clone()));
        names
    }

    /// Parses L and D over `coords` and `params`.
    pub fn new(
        coords: &[String],
        lagrangian: &str,
        dissipation: Option<&str>,
        params: &[(String, f64)],
    ) -> Result<Self, expr::ExprError> {
        let names = Self::names(coords, params);
        Ok(Self {
            coords: coords.to_vec(),
            lagrangian: dag::Dag::new(&expr::parse(lagrangian, &names)?),
            dissipation: dissipation
                .map(|d| expr::parse(d, &names).map(|e| dag::Dag::new(&e)))
                .transpose()?,
            params: params.iter().map(|(_, v)| *v).collect(),
        })
    }

    /// The coordinate names.
    pub fn coords(&self) -> &[String] {
        &self.coords
    }

    fn slots<D: DualNum<Primitive = f64>>(&self, t: D, q: &[D], qd: &[D]) -> Vec<D> {
        let mut v: Vec<D> = q.to_vec();
        v.extend(qd.iter().cloned());
        v.push(t);
        v.extend(self.params.iter().map(|p| D::from(*p)));
        v
    }
}

impl System for ExprSystem {
    fn dof(&self) -> usize {
        self.coords.len()
    }
    fn coordinate_name(&self, i: usize) -> String {
        expr::window(&self.coords[i], 24)
    }
    fn lagrangian<D: DualNum<Primitive = f64>>(
        &self,
        t: D,
        q: &[D],
        qd: &[D],
    ) -> Result<D, LagrangeError> {
        self.lagrangian
            .eval(&self.slots(t, q, qd))
            .map_err(|e| LagrangeError::Eval(format!("in the Lagrangian: {e}")))
    }
    fn dissipation<D: DualNum<Primitive = f64>>(
        &self,
        q: &[D],
        qd: &[D],
    ) -> Result<D, LagrangeError> {
        match &self.dissipation {
            None => Ok(D::from(0.0)),
            // D has no time argument; t is 0 in its slot
            Some(d) => d
                .eval(&self.slots(D::from(0.0), q, qd))
                .map_err(|e| LagrangeError::Eval(format!("in the dissipation function: {e}"))),
        }
    }
}
