//! Dense output: the 7th-order continuous extension of the last accepted step, and the
//! re-step that gives step accuracy at a point inside it.

use super::coefficients as co;
use super::state::State;
use super::stepper::{trial, Dop853};
use super::system::{combo, eval, sum_terms, OdeSystem};

impl<S: OdeSystem<Y>, Y: State> Dop853<'_, S, Y> {
    /// Makes the dense output of the last step (three more evaluations), once per step.
    pub(super) fn build_dense(&mut self) {
        if self.dense_ok {
            return;
        }
        let h = self.t - self.t_old;
        let t0 = self.t_old;
        let (sys, n) = (self.sys, self.n);
        let y0 = &self.y_old;
        let k = &mut self.k;
        k[13] = eval(sys, t0 + co::C[13] * h, &combo(y0, h, &co::A13, k), n);
        k[14] = eval(sys, t0 + co::C[14] * h, &combo(y0, h, &co::A14, k), n);
        k[15] = eval(sys, t0 + co::C[15] * h, &combo(y0, h, &co::A15, k), n);
        self.stats.evaluations += 3;
        let [f0, f1, f2, rest @ ..] = &mut self.dense;
        let (y, y0, f_new, f_old) = (
            self.y.as_slice(),
            y0.as_slice(),
            self.f.as_slice(),
            k[0].as_slice(),
        );
        let (f0, f1, f2) = (f0.as_mut_slice(), f1.as_mut_slice(), f2.as_mut_slice());
        // (y.len() rather than n: for an array it is a constant, so the loop unrolls.)
        for i in 0..y.len() {
            let dy = y[i] - y0[i];
            f0[i] = dy;
            f1[i] = h * f_old[i] - dy;
            f2[i] = 2.0 * dy - h * (f_new[i] + f_old[i]);
        }
        for (r, row) in co::D.iter().enumerate() {
            let s = sum_terms(row, k);
            let (s, out) = (s.as_slice(), rest[r].as_mut_slice());
            for i in 0..s.len() {
                out[i] = h * s[i];
            }
        }
        self.dense_ok = true;
    }

    /// The state at time t inside the last accepted step, from the dense output (built
    /// on first use in each step: three more evaluations of f).
    pub fn interpolate(&mut self, t: f64) -> Y {
        let h = self.t - self.t_old;
        if h == 0.0 {
            return self.y.clone();
        }
        self.build_dense();
        let x = (t - self.t_old) / h;
        let mut y = self.y.zeros_like();
        let y_old = self.y_old.as_slice();
        for (i, yi) in y.as_mut_slice().iter_mut().enumerate() {
            let mut v = 0.0;
            for (r, row) in self.dense.iter().enumerate().rev() {
                v += row.as_slice()[i];
                v *= if r % 2 == 0 { x } else { 1.0 - x };
            }
            *yi = v + y_old[i];
        }
        y
    }

    /// Component i of the dense output at t (inside the last step, dense output built)
    /// and its time derivative there, in one pass over the coefficients.
    #[inline]
    pub(super) fn interpolate_component(&self, i: usize, t: f64) -> (f64, f64) {
        let h = self.t - self.t_old;
        let x = (t - self.t_old) / h;
        let (mut v, mut d) = (0.0, 0.0);
        for (r, row) in self.dense.iter().enumerate().rev() {
            v += row.as_slice()[i];
            // v ← v·w with w = x (even rows) or 1 - x (odd rows); dw/dx = ±1.
            if r % 2 == 0 {
                d = d * x + v;
                v *= x;
            } else {
                d = d * (1.0 - x) - v;
                v *= 1.0 - x;
            }
        }
        (v + self.y_old.as_slice()[i], d / h)
    }

    /// The state at time t (between t_old and t), recomputed by one Runge-Kutta step of
    /// size t - t_old from the start of the last step: step accuracy, not interpolant
    /// accuracy. Leaves the integration where it was (the trial's stages go to a scratch
    /// table, so nothing is saved and restored).
    pub fn restep_to(&mut self, t: f64) -> Y {
        if t == self.t {
            return self.y.clone();
        }
        let mut k: [Y; 16] = std::array::from_fn(|_| self.y.zeros_like());
        let (y, _) = trial(
            self.sys,
            &self.settings,
            self.t_old,
            &self.y_old,
            &self.k[0],
            t - self.t_old,
            &mut k,
        );
        self.stats.evaluations += 11;
        y
    }
}
