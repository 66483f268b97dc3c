//! Adaptive explicit Runge-Kutta integration: Dormand-Prince 8(5,3) with dense output
//! and event location. Knows nothing of juggling.
//!
//! The system is y' = f(t, y) ([`OdeSystem`]) on a state y that is either a fixed-size
//! array `[f64; N]`, so a whole integration runs without allocating and the kernels
//! unroll over N, or a `Vec<f64>` whose length is chosen at run time ([`State`]). Each
//! step makes 12 evaluations of f (the 13th, at the new point, is reused by the next
//! step); the step size is chosen from Hairer's combined 5th/3rd-order error estimate
//!
//! ```text
//! err = |h| Σ(e5_i/sc_i)² / sqrt(N · Σ(e5_i/sc_i)² + 0.01 Σ(e3_i/sc_i)²),
//! sc_i = atol + rtol · max(|y_i|, |y_new,i|)
//! ```
//!
//! and a step is accepted when err ≤ 1. The next step comes from a PI controller,
//! h_new = 0.9 h err^(-1/8) err_old^(1/16). The dense output is the 7th-order continuous
//! extension (three more evaluations, made only when a step is interpolated).
//!
//! Stepping with events: [`Dop853::step`] takes one accepted step, after which
//! [`Dop853::interpolate`] gives the state anywhere inside it; [`Dop853::step_watching`]
//! does the same while watching an [`Event`] (a scalar function g(t, y) and a
//! [`Direction`]), and returns the event time when g changed sign over the step;
//! [`Dop853::event_state`] then gives the state there. [`Dop853::advance_to_event`] and
//! [`Dop853::advance_to_crossing`] are the loops "step until the event" over them.
//!
//! The one event finder works on the step's dense output. A general g: Brent's method
//! ([`crate::roots::Bracket`]) to a bracket of a few ulps, and the state re-computed by one
//! Runge-Kutta step from the start of the step straight to the crossing, so it carries
//! the integrator's step accuracy rather than the interpolant's. A component crossing
//! y_i = c ([`Crossing`]): each step is aimed to end just past the crossing predicted
//! from y_i, f_i and the last step's change in f_i, the root is found by Newton steps
//! with the dense output's exact derivative, kept inside the bracket (Anderson-Björck
//! false position otherwise) until it is one ulp wide, and a crossing within 1% of the
//! step from its end (the aim) is read off the dense output, which matches y and f there,
//! so no re-step is needed. A point where g is exactly zero is the root as it is.
//!
//! Files: `settings.rs` (settings, errors, work counts), `state.rs` (the state types),
//! `system.rs` (the system and the stage arithmetic), `stepper.rs` (the step and its
//! controller), `dense.rs` (dense output, re-step), `events.rs` (the event finder),
//! `coefficients.rs` (the tableau).
//!
//! Source: Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I* (2nd ed.
//! 1993), II.4 (step-size control), II.6 (dense output), II.10 (DOP853).
//!
//! ```
//! use cascade::integrate::{integrate, Direction, Dop853, Settings};
//! // y'' = -y as (y, y'), from (1, 0): y = cos t.
//! let f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
//! let y = integrate(&f, 0.0, [1.0, 0.0], 1.0, Settings::default())?;
//! assert!((y[0] - 1f64.cos()).abs() < 1e-11);
//!
//! // The same system with a run-time size, sampled inside each step until y = 0.
//! let g = |_t: f64, y: &Vec<f64>| vec![y[1], -y[0]];
//! let mut rk = Dop853::new(&g, 0.0, vec![1.0, 0.0], 10.0, Settings::default())?;
//! let mut watch = rk.watch(|_t: f64, y: &Vec<f64>| y[0], Direction::Falling)?;
//! let t_zero = loop {
//!     let event = rk.step_watching(&mut watch, 10.0 - rk.t())?;
//!     let mid = 0.5 * (rk.t_old() + rk.t());
//!     assert!((rk.interpolate(mid)[0] - mid.cos()).abs() < 1e-10);
//!     if let Some(te) = event {
//!         break te;
//!     }
//! };
//! assert!((t_zero - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
//! # Ok::<(), cascade::integrate::IntegrateError>(())
//! ```

pub(crate) mod coefficients;
mod dense;
mod events;
mod settings;
mod state;
mod stepper;
mod system;

pub use events::{Crossing, Event, Watch};
pub use settings::{Direction, IntegrateError, Settings, Stats};
pub use state::State;
pub use stepper::Dop853;
pub use system::OdeSystem;

/// Integrates y' = f(t, y) from (t0, y0) to t_end and returns the state there.
pub fn integrate<S: OdeSystem<Y>, Y: State>(
    sys: &S,
    t0: f64,
    y0: Y,
    t_end: f64,
    settings: Settings,
) -> Result<Y, IntegrateError> {
    let mut s = Dop853::new(sys, t0, y0, t_end, settings)?;
    s.advance_to(t_end)
}

#[cfg(test)]
mod tests;
