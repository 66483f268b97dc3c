//! The system y' = f(t, y) and the stage arithmetic of one Runge-Kutta step.

use super::coefficients as co;
use super::state::State;

/// A first-order system y' = f(t, y) on the state type `Y` (`[f64; N]` or `Vec<f64>`,
/// see [`State`]). Closures `Fn(f64, &Y) -> Y` implement it.
pub trait OdeSystem<Y: State> {
    /// The derivative f(t, y), of the same length as y.
    fn rhs(&self, t: f64, y: &Y) -> Y;

    /// The stages k[1..=11] of one Dormand-Prince 8(5,3) step of size h from (t, y),
    /// given k[0] = f(t, y): k[i] = f(t + c_i h, y + h Σ_j a_ij k[j]). The default
    /// evaluates [`OdeSystem::rhs`] at each stage point; a system of this crate may
    /// override it with an equivalent kernel specialized to its structure (the tableau
    /// is crate-internal, so outside implementations keep the default).
    #[doc(hidden)]
    #[inline(always)]
    fn dop853_stages(&self, t: f64, y: &Y, h: f64, k: &mut [Y; 16]) {
        generic_stages(self, t, y, h, k);
    }
}

impl<Y: State, F: Fn(f64, &Y) -> Y> OdeSystem<Y> for F {
    fn rhs(&self, t: f64, y: &Y) -> Y {
        self(t, y)
    }
}

/// f(t, y) brought to the length `n` of the state (see [`State::conform`]).
#[inline(always)]
pub(crate) fn eval<S: OdeSystem<Y> + ?Sized, Y: State>(sys: &S, t: f64, y: &Y, n: usize) -> Y {
    let mut f = sys.rhs(t, y);
    f.conform(n);
    f
}

/// [`OdeSystem::dop853_stages`] by plain evaluations of f.
#[inline(always)]
fn generic_stages<S: OdeSystem<Y> + ?Sized, Y: State>(
    sys: &S,
    t: f64,
    y: &Y,
    h: f64,
    k: &mut [Y; 16],
) {
    let n = y.as_slice().len();
    k[1] = eval(sys, t + co::C[1] * h, &combo(y, h, &co::A1, k), n);
    k[2] = eval(sys, t + co::C[2] * h, &combo(y, h, &co::A2, k), n);
    k[3] = eval(sys, t + co::C[3] * h, &combo(y, h, &co::A3, k), n);
    k[4] = eval(sys, t + co::C[4] * h, &combo(y, h, &co::A4, k), n);
    k[5] = eval(sys, t + co::C[5] * h, &combo(y, h, &co::A5, k), n);
    k[6] = eval(sys, t + co::C[6] * h, &combo(y, h, &co::A6, k), n);
    k[7] = eval(sys, t + co::C[7] * h, &combo(y, h, &co::A7, k), n);
    k[8] = eval(sys, t + co::C[8] * h, &combo(y, h, &co::A8, k), n);
    k[9] = eval(sys, t + co::C[9] * h, &combo(y, h, &co::A9, k), n);
    k[10] = eval(sys, t + co::C[10] * h, &combo(y, h, &co::A10, k), n);
    k[11] = eval(sys, t + h, &combo(y, h, &co::A11, k), n);
}

/// y + h Σ a_j k[j] over `terms` = [(j, a_j)].
#[inline(always)]
pub(crate) fn combo<Y: State, const M: usize>(
    y: &Y,
    h: f64,
    terms: &[(usize, f64); M],
    k: &[Y; 16],
) -> Y {
    // The newest stage (last term) is what the next evaluation waits for: sum the older
    // terms first and add the newest one with a single multiply-add, so only two flops
    // sit between one evaluation of f and the next on the dependency chain.
    let Some((&(j_last, a_last), older)) = terms.split_last() else {
        return y.clone();
    };
    let ha = h * a_last;
    let mut out = y.zeros_like();
    let ys = y.as_slice();
    let kl = k[j_last].as_slice();
    for (i, o) in out.as_mut_slice().iter_mut().enumerate() {
        let mut s = 0.0;
        for &(j, a) in older {
            s += a * k[j].as_slice()[i];
        }
        *o = (ys[i] + h * s) + ha * kl[i];
    }
    out
}

/// Σ a_j k[j] over `terms` = [(j, a_j)].
#[inline(always)]
pub(crate) fn sum_terms<Y: State, const M: usize>(terms: &[(usize, f64); M], k: &[Y; 16]) -> Y {
    let mut out = k[0].zeros_like();
    for (i, o) in out.as_mut_slice().iter_mut().enumerate() {
        for &(j, a) in terms {
            *o += a * k[j].as_slice()[i];
        }
    }
    out
}
