//! The integrator's settings, errors and work counts.

use crate::param::{Param, ParamError};
use thiserror::Error;

/// Settings of the integrator: [`Settings::default`] and the validating setters, which
/// reject a bad value with an error naming it, the value and the valid range.
///
/// | setting | default | valid range |
/// |---|---|---|
/// | [`rtol`](Settings::rtol), [`atol`](Settings::atol) | 1e-12 | [1e-15, 1e-2] |
/// | [`max_step`](Settings::max_step) | ∞ | (0, ∞] |
/// | [`max_steps`](Settings::max_steps) | 100 000 | ≥ 1 |
///
/// ```
/// use cascade::integrate::Settings;
/// let s = Settings::default().with_tolerance(1e-10, 1e-12)?.with_max_step(0.1)?;
/// assert_eq!((s.rtol(), s.atol(), s.max_step(), s.max_steps()), (1e-10, 1e-12, 0.1, 100_000));
/// assert!(Settings::default().with_max_steps(0).is_err());
/// # Ok::<(), cascade::integrate::IntegrateError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    rtol: f64,
    atol: f64,
    max_step: f64,
    max_steps: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            rtol: 1e-12,
            atol: 1e-12,
            max_step: f64::INFINITY,
            max_steps: 100_000,
        }
    }
}

impl Settings {
    /// Sets both tolerances. Valid range: 1e-15 ≤ tol ≤ 1e-2 (tighter than 1e-15 cannot be
    /// met in double precision; [`Param::RelativeTolerance`], [`Param::AbsoluteTolerance`]).
    pub fn with_tolerance(mut self, rtol: f64, atol: f64) -> Result<Self, IntegrateError> {
        self.rtol = Param::RelativeTolerance.check(rtol)?;
        self.atol = Param::AbsoluteTolerance.check(atol)?;
        Ok(self)
    }

    /// Sets the largest step, in the unit of t. Valid range: > 0, and may be infinite
    /// ([`Param::MaxStep`]).
    pub fn with_max_step(mut self, max_step: f64) -> Result<Self, IntegrateError> {
        self.max_step = if max_step == f64::INFINITY {
            max_step
        } else {
            Param::MaxStep.check(max_step)?
        };
        Ok(self)
    }

    /// Sets the most accepted plus rejected steps before giving up. Valid range: ≥ 1
    /// ([`Param::MaxSteps`]).
    pub fn with_max_steps(mut self, max_steps: usize) -> Result<Self, IntegrateError> {
        Param::MaxSteps.check(max_steps as f64)?;
        self.max_steps = max_steps;
        Ok(self)
    }

    /// The largest step capped at `cap` (a caller that knows its problem's time scale);
    /// a cap that is not > 0 leaves it as it is.
    pub(crate) fn capped_max_step(mut self, cap: f64) -> Self {
        if cap > 0.0 {
            self.max_step = self.max_step.min(cap);
        }
        self
    }

    /// Relative tolerance per component (dimensionless). Default 1e-12.
    pub fn rtol(&self) -> f64 {
        self.rtol
    }

    /// Absolute tolerance per component, in the component's own unit. Default 1e-12.
    pub fn atol(&self) -> f64 {
        self.atol
    }

    /// Largest step, in the unit of t. Default: unbounded.
    pub fn max_step(&self) -> f64 {
        self.max_step
    }

    /// Most accepted plus rejected steps before giving up. Default 100 000.
    pub fn max_steps(&self) -> usize {
        self.max_steps
    }
}

/// What can go wrong while integrating.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum IntegrateError {
    /// A setting is out of its range.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// The step count reached `max_steps`.
    #[error("integration stopped after {steps} steps at t = {t} without reaching its end")]
    TooManySteps {
        /// Steps taken.
        steps: usize,
        /// Where it stopped.
        t: f64,
    },
    /// The step size fell below what double precision can resolve.
    #[error("step size underflow at t = {t} (the system is stiff or singular there)")]
    StepUnderflow {
        /// Where it happened.
        t: f64,
    },
    /// The state or its derivative became NaN or infinite.
    #[error("the solution became non-finite at t = {t}")]
    NonFinite {
        /// Where it happened.
        t: f64,
    },
    /// The initial state is not finite.
    #[error("initial state must be finite")]
    BadInitialState,
    /// The state has no components, or f(t, y) has another length than y.
    #[error("the state must have at least one component and f(t, y) its length: expected {expected}, got {got}")]
    Dimension {
        /// The length expected (that of the initial state, at least 1).
        expected: usize,
        /// The length found.
        got: usize,
    },
    /// A component crossing names a component the state does not have.
    #[error("crossing component {component} must be in 0..{len} (the state's length)")]
    ComponentOutOfRange {
        /// The component asked for.
        component: usize,
        /// The state's length.
        len: usize,
    },
}

/// Which sign changes of an event function count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From negative to positive.
    Rising,
    /// From positive to negative.
    Falling,
    /// Either way.
    Either,
}

impl Direction {
    /// Whether g going from `g_old` (the last non-zero value) to `g_new` is a sign
    /// change in this direction (reaching exactly zero counts).
    #[inline(always)]
    pub(crate) fn crossed(self, g_old: f64, g_new: f64) -> bool {
        match self {
            Direction::Rising => g_old < 0.0 && g_new >= 0.0,
            Direction::Falling => g_old > 0.0 && g_new <= 0.0,
            Direction::Either => (g_old < 0.0 && g_new >= 0.0) || (g_old > 0.0 && g_new <= 0.0),
        }
    }

    /// Whether a crossing in this direction can still come from a point where g = `g`.
    #[inline(always)]
    pub(crate) fn armed(self, g: f64) -> bool {
        match self {
            Direction::Rising => g < 0.0,
            Direction::Falling => g > 0.0,
            Direction::Either => g != 0.0,
        }
    }
}

/// Counts of the work done, for benchmarks and regression snapshots.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Evaluations of f.
    pub evaluations: usize,
}
