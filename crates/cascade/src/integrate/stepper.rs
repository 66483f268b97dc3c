//! The stepper: one Dormand-Prince 8(5,3) step at a time, its error norm and the PI
//! step-size controller.

use super::coefficients as co;
use super::settings::{IntegrateError, Settings, Stats};
use super::state::{all_finite, State};
use super::system::{combo, eval, sum_terms, OdeSystem};
use crate::param::Param;

const SAFETY: f64 = 0.9;
pub(super) const MIN_FACTOR: f64 = 0.2;
pub(super) const MAX_FACTOR: f64 = 10.0;

/// log2 of the smallest error norm the controller acts on (1e-4).
const LOG2_ERR_FLOOR: f64 = -13.287_712_379_549_449;
/// log2(SAFETY).
const LOG2_SAFETY: f64 = -0.152_003_093_445_049_3;

/// Step-size factor after an accepted step, from `log_err` = log2 of its error norm and
/// `log_err_old` = log2 of the previous accepted step's (both floored at log2 1e-4): the
/// PI controller h_new = h · 0.9 · err^(-1/8) · err_old^(1/16) (Gustafsson; Hairer &
/// Wanner II, IV.2). The memory term damps the plain controller's overshoot when the
/// error grows from step to step, which otherwise costs a rejected step of 12
/// evaluations every few steps.
///
/// The next step's first stage waits for this factor, so it is formed in the log domain
/// with short polynomials ([`fast_log2`], [`fast_exp2`], relative error ~1e-5 in the
/// factor) instead of the square roots and divisions of err^(-1/8): a step-size
/// proposal needs no more, and acceptance still uses the exact norm.
#[inline(always)]
fn pi_factor(log_err: f64, log_err_old: f64) -> f64 {
    let x = LOG2_SAFETY - 0.125 * log_err.max(LOG2_ERR_FLOOR) + 0.0625 * log_err_old;
    fast_exp2(x.clamp(-3.0, 4.0)).clamp(MIN_FACTOR, MAX_FACTOR)
}

/// log2 x for finite x > 0 to about 2e-5 absolute (subnormals come out below -1022):
/// the exponent field plus a degree-5 fit of log2 m on the mantissa m in [1, 2),
/// evaluated in Estrin form to keep the latency short.
#[inline(always)]
fn fast_log2(x: f64) -> f64 {
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let t = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000) - 1.0;
    let t2 = t * t;
    let p01 = 1.651_467_088_335_155_6e-5 + 1.441_492_411_761_553_7 * t;
    let p23 = -0.706_486_449_133_808_3 + 0.409_470_298_697_957_65 * t;
    let p45 = -0.187_488_604_589_738_62 + 0.043_004_957_791_890_897 * t;
    e as f64 + (p01 + t2 * (p23 + t2 * p45))
}

/// 2^x for |x| ≤ 1000 to about 4e-6 relative: x = n + f with n an integer and
/// |f| ≤ 1/2, 2^f by a degree-4 fit, 2^n by the exponent field.
#[inline(always)]
fn fast_exp2(x: f64) -> f64 {
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5 · 2^52
    let n = (x + ROUND) - ROUND;
    let f = x - n;
    let f2 = f * f;
    let p01 = 0.999_999_999_999_999_8 + 0.693_121_045_203_427 * f;
    let p23 = 0.240_223_490_380_203_35 + 0.055_921_975_842_256_264 * f;
    let p = p01 + f2 * (p23 + f2 * 0.009_666_368_515_387_469);
    p * f64::from_bits(((n as i64 + 1023) as u64) << 52)
}

/// x^(-1/8) by three square roots: cheaper than `powf` on the step-to-step path, and the
/// step-size controller needs no more than a few ulps.
#[inline(always)]
fn pow_m_eighth(x: f64) -> f64 {
    1.0 / x.sqrt().sqrt().sqrt()
}

/// One trial step of size h (signed) from (t, y) with f = f(t, y); fills k[0..=11], returns y_new,
/// the error norm and an approximation of its log2 (for the step-size controller).
#[inline(always)]
pub(super) fn trial<S: OdeSystem<Y>, Y: State>(
    sys: &S,
    settings: &Settings,
    t: f64,
    y: &Y,
    f: &Y,
    h: f64,
    k: &mut [Y; 16],
) -> (Y, ErrNorm) {
    let y = y.clone();
    k[0].clone_from(f);
    sys.dop853_stages(t, &y, h, k);
    let y_new = combo(&y, h, &co::B, k);
    let e5 = sum_terms(&co::E5, k);
    let e3 = sum_terms(&co::E3, k);
    let (ys, yn, e5, e3) = (y.as_slice(), y_new.as_slice(), e5.as_slice(), e3.as_slice());
    let n = ys.len();
    let (mut s5, mut s3) = (0.0, 0.0);
    for i in 0..n {
        let sc = settings.atol() + settings.rtol() * ys[i].abs().max(yn[i].abs());
        s5 += (e5[i] / sc).powi(2);
        s3 += (e3[i] / sc).powi(2);
    }
    let den = (s5 + 0.01 * s3) * n as f64;
    let norm = if s5 == 0.0 && s3 == 0.0 {
        ErrNorm {
            num: 0.0,
            den: 1.0,
            log: f64::NEG_INFINITY,
        }
    } else {
        ErrNorm {
            num: h.abs() * s5,
            den,
            // log2 err = log2 |h| + log2 s5 - log2(den) / 2, three independent logs.
            log: fast_log2(h.abs()) + fast_log2(s5) - 0.5 * fast_log2(den),
        }
    };
    (y_new, norm)
}

/// A step's error norm err = num / sqrt(den), kept as its parts: acceptance
/// (err ≤ 1 ⇔ num² ≤ den) and the step-size proposal (from `log` ≈ log2 err) then need no
/// square root or division; only a rejected step forms err itself.
#[derive(Clone, Copy, Debug)]
pub(super) struct ErrNorm {
    num: f64,
    den: f64,
    log: f64,
}

impl ErrNorm {
    #[inline(always)]
    fn accepted(&self) -> bool {
        self.num * self.num <= self.den
    }

    fn value(&self) -> f64 {
        self.num / self.den.sqrt()
    }
}

/// One Dormand-Prince 8(5,3) integration in progress: the current point, the last
/// accepted step and, on demand, its dense output ([`Dop853::interpolate`]); events are
/// found by [`Dop853::step_watching`] and the `advance_to_*` methods built on it.
///
/// `Y` is the state type: `[f64; N]` (fixed size, no allocation) or `Vec<f64>`.
pub struct Dop853<'s, S: OdeSystem<Y>, Y: State> {
    pub(super) sys: &'s S,
    pub(super) settings: Settings,
    /// Number of components.
    pub(super) n: usize,
    pub(super) t: f64,
    pub(super) y: Y,
    pub(super) f: Y,
    pub(super) h: f64,
    pub(super) t_old: f64,
    pub(super) y_old: Y,
    pub(super) k: [Y; 16],
    /// The dense output's coefficients for the last step, valid when `dense_ok`.
    pub(super) dense: [Y; 7],
    pub(super) dense_ok: bool,
    pub(super) stats: Stats,
    pub(super) direction: f64,
    /// log2 of the error norm of the last accepted step (at least log2 1e-4), for the PI
    /// controller.
    log_err_old: f64,
}

impl<'s, S: OdeSystem<Y>, Y: State> Dop853<'s, S, Y> {
    /// Starts at (t0, y0), heading toward `t_dir` (only its sign relative to t0 matters),
    /// with Hairer's starting step (one more evaluation of f).
    pub fn new(
        sys: &'s S,
        t0: f64,
        y0: Y,
        t_dir: f64,
        settings: Settings,
    ) -> Result<Self, IntegrateError> {
        Self::with_first_step(sys, t0, y0, t_dir, settings, None)
    }

    /// As [`Dop853::new`], but with `Some(h0)` the first trial step is h0 (magnitude,
    /// capped at the largest step) instead of the generic starting heuristic, which saves
    /// the heuristic's evaluation of f: for a caller that knows the problem's time scale.
    /// `None` is [`Dop853::new`]. An h0 that is not finite and > 0 is an error
    /// ([`Param::FirstStep`]).
    pub fn with_first_step(
        sys: &'s S,
        t0: f64,
        y0: Y,
        t_dir: f64,
        settings: Settings,
        h0: Option<f64>,
    ) -> Result<Self, IntegrateError> {
        if let Some(h0) = h0 {
            Param::FirstStep.check(h0)?;
        }
        let n = y0.as_slice().len();
        if n == 0 {
            return Err(IntegrateError::Dimension {
                expected: 1,
                got: 0,
            });
        }
        if !t0.is_finite() || !all_finite(&y0) {
            return Err(IntegrateError::BadInitialState);
        }
        let f0 = sys.rhs(t0, &y0);
        if f0.as_slice().len() != n {
            return Err(IntegrateError::Dimension {
                expected: n,
                got: f0.as_slice().len(),
            });
        }
        if !all_finite(&f0) {
            return Err(IntegrateError::NonFinite { t: t0 });
        }
        let direction = if t_dir >= t0 { 1.0 } else { -1.0 };
        let zeros = y0.zeros_like();
        let mut me = Self {
            sys,
            settings,
            n,
            t: t0,
            y_old: y0.clone(),
            y: y0,
            f: f0,
            h: 0.0,
            t_old: t0,
            k: std::array::from_fn(|_| zeros.clone()),
            dense: std::array::from_fn(|_| zeros.clone()),
            dense_ok: false,
            stats: Stats {
                evaluations: 1,
                ..Stats::default()
            },
            direction,
            log_err_old: 0.0,
        };
        me.h = match h0 {
            Some(h0) => h0.min(me.settings.max_step()),
            None => me.initial_step(),
        };
        Ok(me)
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn y(&self) -> &Y {
        &self.y
    }

    /// Time at the start of the last accepted step.
    pub fn t_old(&self) -> f64 {
        self.t_old
    }

    /// State at the start of the last accepted step.
    pub fn y_old(&self) -> &Y {
        &self.y_old
    }

    /// Work counts so far.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Size of the next trial step (magnitude; the step controller adapts it from there).
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Overrides the size of the next trial step, for a caller that knows the problem's
    /// time scale better than the generic starting heuristic. Ignored unless finite and
    /// positive.
    pub fn set_step_size(&mut self, h: f64) {
        if h.is_finite() && h > 0.0 {
            self.h = h;
        }
    }

    fn rms_scaled(&self, v: &Y, y: &Y) -> f64 {
        let mut s = 0.0;
        for (vi, yi) in v.as_slice().iter().zip(y.as_slice()) {
            let sc = self.settings.atol() + self.settings.rtol() * yi.abs();
            s += (vi / sc).powi(2);
        }
        (s / self.n as f64).sqrt()
    }

    /// Hairer's starting step (Solving ODEs I, II.4).
    fn initial_step(&mut self) -> f64 {
        let d0 = self.rms_scaled(&self.y, &self.y);
        let d1 = self.rms_scaled(&self.f, &self.y);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let h0 = h0.min(self.settings.max_step());
        let mut y1 = self.y.clone();
        for (y1i, fi) in y1.as_mut_slice().iter_mut().zip(self.f.as_slice()) {
            *y1i += self.direction * h0 * fi;
        }
        let f1 = eval(self.sys, self.t + self.direction * h0, &y1, self.n);
        self.stats.evaluations += 1;
        let mut df = self.y.zeros_like();
        for ((d, a), b) in df
            .as_mut_slice()
            .iter_mut()
            .zip(f1.as_slice())
            .zip(self.f.as_slice())
        {
            *d = a - b;
        }
        let d2 = self.rms_scaled(&df, &self.y) / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / 8.0)
        };
        (100.0 * h0).min(h1).min(self.settings.max_step())
    }

    #[inline(always)]
    fn trial(&mut self, h: f64) -> (Y, ErrNorm) {
        self.stats.evaluations += 11;
        trial(
            self.sys,
            &self.settings,
            self.t,
            &self.y,
            &self.f,
            h,
            &mut self.k,
        )
    }

    /// Takes one accepted step, at most `limit` long (signed distance from t; pass
    /// infinity for none), and returns the new time. The step from [`Dop853::t_old`] to
    /// [`Dop853::t`] can then be interpolated ([`Dop853::interpolate`]).
    pub fn step(&mut self, limit: f64) -> Result<f64, IntegrateError> {
        let mut rejected_before = false;
        loop {
            if self.stats.accepted + self.stats.rejected >= self.settings.max_steps() {
                return Err(IntegrateError::TooManySteps {
                    steps: self.stats.accepted + self.stats.rejected,
                    t: self.t,
                });
            }
            let min_step = 10.0 * (self.t.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
            let mut h_abs = self.h.min(self.settings.max_step());
            let mut last = false;
            if h_abs >= limit.abs() {
                h_abs = limit.abs();
                last = true;
            }
            if h_abs < min_step && !last {
                return Err(IntegrateError::StepUnderflow { t: self.t });
            }
            let h = self.direction * h_abs;
            let (y_new, norm) = self.trial(h);
            if !norm.num.is_finite() || !norm.den.is_finite() || !all_finite(&y_new) {
                self.stats.rejected += 1;
                self.h = h_abs * MIN_FACTOR;
                rejected_before = true;
                if self.h < min_step {
                    return Err(IntegrateError::NonFinite { t: self.t });
                }
                continue;
            }
            if norm.accepted() {
                let factor = if norm.num == 0.0 {
                    MAX_FACTOR
                } else {
                    pi_factor(norm.log, self.log_err_old)
                };
                let factor = if rejected_before {
                    factor.min(1.0)
                } else {
                    factor
                };
                let t_new = if last { self.t + limit } else { self.t + h };
                let f_new = eval(self.sys, t_new, &y_new, self.n);
                self.stats.evaluations += 1;
                if !all_finite(&f_new) {
                    return Err(IntegrateError::NonFinite { t: t_new });
                }
                self.k[12].clone_from(&f_new);
                self.t_old = self.t;
                self.y_old = std::mem::replace(&mut self.y, y_new);
                self.t = t_new;
                self.f = f_new;
                self.dense_ok = false;
                self.stats.accepted += 1;
                self.log_err_old = norm.log.max(LOG2_ERR_FLOOR);
                // Keep the proposed size for the next step even when this one was cut
                // short by `limit`.
                if !last || h_abs >= self.h {
                    self.h = h_abs * factor;
                }
                return Ok(self.t);
            }
            self.stats.rejected += 1;
            rejected_before = true;
            self.h = h_abs * (SAFETY * pow_m_eighth(norm.value())).max(MIN_FACTOR);
        }
    }

    /// Integrates to exactly `t_end` and returns the state there.
    pub fn advance_to(&mut self, t_end: f64) -> Result<Y, IntegrateError> {
        while (t_end - self.t) * self.direction > 0.0 {
            self.step(t_end - self.t)?;
        }
        Ok(self.y.clone())
    }
}
