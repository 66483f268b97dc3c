//! Stepping with events: the one event finder, used by [`Dop853::step_watching`] and the
//! `advance_to_*` methods built on it.

use super::settings::{Direction, IntegrateError};
use super::state::State;
use super::stepper::Dop853;
use super::system::OdeSystem;

/// An event within this fraction of the step from its end is read off the dense output.
const NEAR_END: f64 = 0.01;
/// A step aimed at a predicted crossing ends this fraction past it.
const AIM_PAST: f64 = 2e-3;

/// A scalar event function g(t, y): the event is a sign change of g. Closures
/// `Fn(f64, &Y) -> f64` implement it; [`Crossing`] is the special case g = y_i - c.
pub trait Event<Y: State> {
    /// g(t, y).
    fn value(&self, t: f64, y: &Y) -> f64;

    /// `Some((i, c))` when g(t, y) = y_i - c. Its time derivative is then f_i, so steps
    /// are aimed to end just past the predicted crossing and the root is found by Newton
    /// steps on the dense output with its exact derivative. Default: `None`.
    fn component(&self) -> Option<(usize, f64)> {
        None
    }
}

impl<Y: State, G: Fn(f64, &Y) -> f64> Event<Y> for G {
    #[inline(always)]
    fn value(&self, t: f64, y: &Y) -> f64 {
        self(t, y)
    }
}

/// The event "component `component` of the state crosses `value`".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// The component's index in the state.
    pub component: usize,
    /// The value crossed.
    pub value: f64,
}

impl<Y: State> Event<Y> for Crossing {
    #[inline(always)]
    fn value(&self, _t: f64, y: &Y) -> f64 {
        y.as_slice()[self.component] - self.value
    }

    #[inline(always)]
    fn component(&self) -> Option<(usize, f64)> {
        Some((self.component, self.value))
    }
}

/// An event being watched over the steps of one integration: the function, the sign
/// change that counts, and the last non-zero value of g seen. Made by [`Dop853::watch`].
///
/// A g that is exactly zero where watching starts (or at an event) counts only once it
/// has left zero and crossed back.
#[derive(Clone, Debug)]
pub struct Watch<E> {
    event: E,
    direction: Direction,
    g_old: f64,
}

impl<E> Watch<E> {
    /// The sign change that counts.
    pub fn direction(&self) -> Direction {
        self.direction
    }
}

/// The smallest positive root of a τ² + b τ + c, or infinity if there is none.
pub(super) fn first_positive_root(a: f64, b: f64, c: f64) -> f64 {
    let mut best = f64::INFINITY;
    let mut consider = |r: f64| {
        if r > 0.0 && r < best {
            best = r;
        }
    };
    if a == 0.0 || !a.is_finite() {
        consider(-c / b);
        return best;
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return best;
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    consider(q / a);
    consider(c / q);
    best
}

impl<S: OdeSystem<Y>, Y: State> Dop853<'_, S, Y> {
    /// Starts watching `event` for sign changes in `direction` from the current point.
    /// A [`Crossing`] of a component the state does not have is an error.
    pub fn watch<E: Event<Y>>(
        &self,
        event: E,
        direction: Direction,
    ) -> Result<Watch<E>, IntegrateError> {
        if let Some((i, _)) = event.component() {
            if i >= self.n {
                return Err(IntegrateError::ComponentOutOfRange {
                    component: i,
                    len: self.n,
                });
            }
        }
        let g_old = event.value(self.t, &self.y);
        Ok(Watch {
            event,
            direction,
            g_old,
        })
    }

    /// Takes one accepted step, at most `limit` long (signed distance from t, as
    /// [`Dop853::step`]), and looks for the watched event inside it. Returns the event
    /// time if g changed sign in the watched direction over the step (the step from
    /// [`Dop853::t_old`] to [`Dop853::t`] stays interpolable, and
    /// [`Dop853::event_state`] gives the state at the event), else `None`.
    ///
    /// For a [`Crossing`], the step is aimed to end just past the crossing predicted from
    /// y_i, f_i and the last step's change in f_i, so the crossing lies near the step's
    /// end, where the dense output is as accurate as the step.
    ///
    /// The root is found on the dense output of the step by the one event finder: for a
    /// general g, Brent's method ([`crate::roots::Bracket`]) to a bracket of a few ulps;
    /// for a crossing, whose derivative f_i is known, Newton steps kept inside the
    /// bracket (Anderson-Björck false position where a Newton step would leave it) until
    /// the bracket is one ulp wide. A point where g is exactly zero is the root as it is.
    #[inline]
    pub fn step_watching<E: Event<Y>>(
        &mut self,
        watch: &mut Watch<E>,
        limit: f64,
    ) -> Result<Option<f64>, IntegrateError> {
        let mut limit = limit;
        let aimed = watch.event.component();
        if let Some((i, value)) = aimed {
            let g_now = self.y.as_slice()[i] - value;
            if watch.direction.armed(g_now) {
                // Quadratic prediction from g, g' = f_i and g'' from the last step.
                let fi = self.f.as_slice()[i];
                let d1 = self.direction * fi;
                let hl = (self.t - self.t_old).abs();
                let d2 = if hl > 0.0 {
                    (fi - self.k[0].as_slice()[i]) / (self.t - self.t_old)
                } else {
                    0.0
                };
                let tau = first_positive_root(0.5 * d2, d1, g_now);
                let h_try = self.h.min(self.settings.max_step());
                if tau * (1.0 + AIM_PAST) <= h_try {
                    limit = limit.abs().min(tau * (1.0 + AIM_PAST)) * self.direction;
                } else if tau <= 2.0 * h_try {
                    limit = limit.abs().min(0.5 * tau) * self.direction;
                }
            }
        }
        self.step(limit)?;
        let g_old = watch.g_old;
        let g_new = watch.event.value(self.t, &self.y);
        if watch.direction.crossed(g_old, g_new) {
            // After an event, g must leave zero (or keep its new sign) before the next.
            watch.g_old = g_new;
            let te = match aimed {
                Some((i, value)) => {
                    // Newton on component i of the dense output, with its exact derivative.
                    if g_new != 0.0 {
                        self.build_dense();
                    }
                    let slope_b = self.f.as_slice()[i];
                    self.locate_with_slope(
                        |me: &mut Self, c| {
                            let (v, d) = me.interpolate_component(i, c);
                            (v - value, d)
                        },
                        g_old,
                        g_new,
                        slope_b,
                    )
                }
                None => {
                    let event = &watch.event;
                    self.locate(
                        |me: &mut Self, c| event.value(c, &me.interpolate(c)),
                        g_old,
                        g_new,
                    )
                }
            };
            return Ok(Some(te));
        }
        // A step that ends exactly on zero (g_new == 0 without a crossing) keeps the
        // last non-zero sign, so a later crossing is still seen.
        if g_new != 0.0 {
            watch.g_old = g_new;
        }
        Ok(None)
    }

    /// Integrates until the event function `g` crosses zero in `direction`, or until
    /// `t_end`. A g that is exactly zero at the start counts only once it has left zero
    /// and crossed back. Returns the event time and state, or `None` at `t_end`.
    pub fn advance_to_event<G: Fn(f64, &Y) -> f64>(
        &mut self,
        g: G,
        direction: Direction,
        t_end: f64,
    ) -> Result<Option<(f64, Y)>, IntegrateError> {
        let mut watch = self.watch(g, direction)?;
        self.advance_watching(&mut watch, t_end)
    }

    /// Integrates until component `i` of the state crosses `value` in `direction`, or
    /// until `t_end`: [`Dop853::advance_to_event`] for the [`Crossing`] event, whose
    /// steps are aimed at the predicted crossing so that no re-step is needed. An `i`
    /// outside the state is an error.
    pub fn advance_to_crossing(
        &mut self,
        i: usize,
        value: f64,
        direction: Direction,
        t_end: f64,
    ) -> Result<Option<(f64, Y)>, IntegrateError> {
        let mut watch = self.watch(
            Crossing {
                component: i,
                value,
            },
            direction,
        )?;
        self.advance_watching(&mut watch, t_end)
    }

    /// Steps with `watch` until its event (returned with its state) or `t_end` (`None`).
    #[inline]
    pub fn advance_watching<E: Event<Y>>(
        &mut self,
        watch: &mut Watch<E>,
        t_end: f64,
    ) -> Result<Option<(f64, Y)>, IntegrateError> {
        while (t_end - self.t) * self.direction > 0.0 {
            if let Some(te) = self.step_watching(watch, t_end - self.t)? {
                return Ok(Some((te, self.event_state(watch, te))));
            }
        }
        Ok(None)
    }

    /// The state at the time te of `watch`'s event inside the last step (as returned by
    /// [`Dop853::step_watching`]). For a general event it is re-computed by one
    /// Runge-Kutta step from the start of the step straight to te
    /// ([`Dop853::restep_to`]), so it carries the step's accuracy rather than the
    /// interpolant's. For a [`Crossing`], whose steps are aimed to end just past it, a
    /// crossing within 1% of the step from its end is read off the dense output, which
    /// agrees with the step's own solution there to O((t - te)²) (it matches y and f at
    /// the end): as accurate, and without the re-step's 11 evaluations.
    pub fn event_state<E: Event<Y>>(&mut self, watch: &Watch<E>, te: f64) -> Y {
        if te == self.t {
            return self.y.clone();
        }
        let near_end = (self.t - te).abs() <= NEAR_END * (self.t - self.t_old).abs();
        if near_end && watch.event.component().is_some() {
            self.interpolate(te)
        } else {
            self.restep_to(te)
        }
    }

    /// The event finder for a general g: the root of g on the dense output of the last
    /// step, given g at its two ends with opposite signs (or g_b == 0), by Brent's method
    /// to a bracket of a few ulps; where g is not finite inside the step, bisection on
    /// its sign. `eval(self, t)` gives g at t on the dense output.
    fn locate<F: FnMut(&mut Self, f64) -> f64>(&mut self, mut eval: F, g_a: f64, g_b: f64) -> f64 {
        let (mut a, mut b) = (self.t_old, self.t);
        if g_b == 0.0 {
            return b;
        }
        let bracket = crate::roots::Bracket::new(a, b).with_values(g_a, g_b);
        if let Some(root) = bracket.solve(|c| eval(self, c)) {
            return root.x;
        }
        for _ in 0..200 {
            let c = 0.5 * (a + b);
            if c <= a || c >= b {
                break;
            }
            if (eval(self, c) > 0.0) == (g_a > 0.0) {
                a = c;
            } else {
                b = c;
            }
        }
        b
    }

    /// The event finder for a g whose derivative is known (a [`Crossing`]): the root
    /// of g on the dense output of the last step, given g at its two ends with opposite
    /// signs (or g_b == 0). `eval(self, t)` gives g and dg/dt at t on the dense output;
    /// `slope_b` is dg/dt at the step's end. Each trial point is a Newton step from the
    /// last point evaluated, when that lies inside the bracket, nudged to at least a
    /// tolerance past it so the bracket closes from both sides, and Anderson-Björck false
    /// position otherwise, until the bracket is one ulp wide.
    fn locate_with_slope<F: FnMut(&mut Self, f64) -> (f64, f64)>(
        &mut self,
        mut eval: F,
        g_a: f64,
        g_b: f64,
        slope_b: f64,
    ) -> f64 {
        let (mut a, mut b) = (self.t_old, self.t);
        let (mut fa, mut fb) = (g_a, g_b);
        if fb == 0.0 {
            return b;
        }
        let (mut x_last, mut f_last, mut s_last) = (b, fb, slope_b);
        // side: which end was kept last time (-1 a, +1 b), for the Anderson-Björck scaling.
        let mut side = 0i32;
        for _ in 0..200 {
            let width = (b - a).abs();
            let tol = 2.0 * f64::EPSILON * a.abs().max(b.abs());
            if width <= tol {
                break;
            }
            let mut c = (a * fb - b * fa) / (fb - fa);
            if s_last != 0.0 && s_last.is_finite() {
                let step = -f_last / s_last;
                let step = if step.abs() < tol {
                    tol.copysign(step)
                } else {
                    step
                };
                let n = x_last + step;
                if n.is_finite() && (n - a) * (n - b) < 0.0 {
                    c = n;
                }
            }
            if !(c.is_finite()) || (c - a) * (c - b) >= 0.0 {
                c = 0.5 * (a + b);
            }
            let (fc, sc) = eval(self, c);
            if fc == 0.0 {
                return c;
            }
            (x_last, f_last, s_last) = (c, fc, sc);
            if (fc > 0.0) == (fb > 0.0) {
                // c replaces b; a is kept
                if side == -1 {
                    let m = 1.0 - fc / fb;
                    fa *= if m > 0.0 { m } else { 0.5 };
                }
                b = c;
                fb = fc;
                side = -1;
            } else {
                if side == 1 {
                    let m = 1.0 - fc / fa;
                    fb *= if m > 0.0 { m } else { 0.5 };
                }
                a = c;
                fa = fc;
                side = 1;
            }
        }
        // The end whose residual is smaller.
        if fa.abs() < fb.abs() {
            a
        } else {
            b
        }
    }
}
