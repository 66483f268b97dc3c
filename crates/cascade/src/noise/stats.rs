//! The results of many trials as integers only, so that adding shards in any order gives
//! the same totals to the last bit, and every reported number is derived from them.
//!
//! Errors are quantized to 1 ns (timing) and 1 nm (landing) and clamped to ±1000 s/m
//! before their sums are taken (i128: no overflow below 10^14 samples); histograms have
//! fixed bin edges derived from the parameters (timing over ±2 beats, landing over ±4
//! reach radii, 80 bins each, plus an underflow and an overflow bin).
//!
//! The integers serialize as the shard document stores them (`shard.rs`): sums too wide
//! for a JSON number (i128, u128) as decimal strings, the causes as the array
//! \[reach, hand busy, collision\].

use super::codec;
use super::Cause;
use serde::{Deserialize, Serialize};

/// Bins of a histogram.
pub const BINS: usize = 80;

/// A histogram with fixed edges and exact integer moments.
///
/// (Fields in alphabetical order, as the shard document has always listed them.)
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Histogram {
    /// Counts: \[underflow, BINS bins, overflow\].
    pub counts: Vec<u64>,
    /// Lower edge, in quantization units (ns or nm).
    pub lo_q: i64,
    /// Σ value, quantization units (a decimal string in the shard document).
    #[serde(with = "codec::decimal")]
    pub sum_q: i128,
    /// Σ value², quantization units² (a decimal string in the shard document).
    #[serde(with = "codec::decimal")]
    pub sum_sq_q: i128,
    /// Bin width, quantization units (> 0).
    pub width_q: i64,
}

/// The distribution of one error over a run, as reported: moments from the exact
/// integer sums, and the histogram's inner bins with the counts below and above them.
///
/// (Fields in alphabetical order: the order of the JSON keys the CLI prints.)
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ErrorSummary {
    /// Values above the last edge (and NaN).
    pub above: u64,
    /// Values below the first edge.
    pub below: u64,
    /// The BINS + 1 bin edges, SI units.
    pub bin_edges: Vec<f64>,
    /// Number of values.
    pub count: u64,
    /// The BINS inner bins' counts.
    pub counts: Vec<u64>,
    /// Mean, SI units (None if empty).
    pub mean: Option<f64>,
    /// Root mean square, SI units (None if empty).
    pub rms: Option<f64>,
    /// Standard deviation (population), SI units (None if empty).
    pub sd: Option<f64>,
}

/// One unit of quantization: 1 ns or 1 nm.
pub const QUANTUM: f64 = 1e-9;
const CLAMP_Q: i64 = 1_000_000_000_000; // 1000 s or m

impl Histogram {
    /// Bins of width (hi - lo)/BINS from `lo` (SI units), quantized.
    pub fn new(lo: f64, hi: f64) -> Self {
        let lo_q = (lo / QUANTUM).round() as i64;
        let width_q = (((hi - lo) / QUANTUM / BINS as f64).round() as i64).max(1);
        Self {
            lo_q,
            width_q,
            counts: vec![0; BINS + 2],
            sum_q: 0,
            sum_sq_q: 0,
        }
    }

    /// Adds one value (SI units).
    pub fn add(&mut self, v: f64) {
        let q = if v.is_nan() {
            CLAMP_Q
        } else {
            ((v / QUANTUM).round() as i64).clamp(-CLAMP_Q, CLAMP_Q)
        };
        // i128: a lower edge saturated at i64::MIN (a beat of years) cannot overflow
        let k = q as i128 - self.lo_q as i128;
        let bin = if k < 0 {
            0
        } else {
            ((k / self.width_q.max(1) as i128).min(BINS as i128) as usize + 1).min(BINS + 1)
        };
        self.counts[bin] += 1;
        self.sum_q += q as i128;
        self.sum_sq_q += (q as i128) * (q as i128);
    }

    /// Adds another histogram with the same edges (saturating: counts of one run's
    /// trials cannot reach the integers' limits; [`checked_merge`](Self::checked_merge)
    /// says whether they would).
    pub fn merge(&mut self, o: &Histogram) {
        for (a, b) in self.counts.iter_mut().zip(&o.counts) {
            *a = a.saturating_add(*b);
        }
        self.sum_q = self.sum_q.saturating_add(o.sum_q);
        self.sum_sq_q = self.sum_sq_q.saturating_add(o.sum_sq_q);
    }

    /// The sum of this and `o` (same edges), or None if a count or sum would overflow.
    pub fn checked_merge(&self, o: &Histogram) -> Option<Histogram> {
        let counts = (self.counts.iter().zip(&o.counts))
            .map(|(a, b)| a.checked_add(*b))
            .collect::<Option<Vec<u64>>>()?;
        Some(Histogram {
            counts,
            sum_q: self.sum_q.checked_add(o.sum_q)?,
            sum_sq_q: self.sum_sq_q.checked_add(o.sum_sq_q)?,
            ..*self
        })
    }

    /// Number of values (saturating; [`check`](Self::check) says whether it fits).
    pub fn n(&self) -> u64 {
        self.counts.iter().fold(0u64, |a, &c| a.saturating_add(c))
    }

    /// Whether this can be a histogram of values added with [`add`](Self::add): BINS + 2
    /// counts whose sum fits, a positive width, edges that fit, and sums that the counts
    /// can make (each value is within ±1000 s or m: abs(Σq) ≤ n·1e12, 0 ≤ Σq² ≤ n·1e24).
    pub fn check(&self) -> Result<(), String> {
        if self.counts.len() != BINS + 2 {
            return Err(format!(
                "{} counts instead of {}",
                self.counts.len(),
                BINS + 2
            ));
        }
        let n = (self.counts.iter())
            .try_fold(0u64, |a, &c| a.checked_add(c))
            .ok_or("the counts add up beyond 2^64")?;
        if self.width_q < 1
            || (self.width_q as i128 * BINS as i128 + self.lo_q as i128) > i64::MAX as i128
        {
            return Err(format!("bin width {} from {}", self.width_q, self.lo_q));
        }
        let n = n as i128;
        let clamp = CLAMP_Q as i128;
        let sum_ok =
            n.checked_mul(clamp).is_none_or(|m| self.sum_q.abs() <= m) && self.sum_q != i128::MIN;
        let sq_ok = self.sum_sq_q >= 0
            && n.checked_mul(clamp * clamp)
                .is_none_or(|m| self.sum_sq_q <= m);
        if !(sum_ok && sq_ok) {
            return Err(format!(
                "sums {} and {} of {n} values",
                self.sum_q, self.sum_sq_q
            ));
        }
        Ok(())
    }

    /// Mean, SI units (None if empty).
    pub fn mean(&self) -> Option<f64> {
        let n = self.n();
        (n > 0).then(|| self.sum_q as f64 / n as f64 * QUANTUM)
    }

    /// Root mean square, SI units (None if empty).
    pub fn rms(&self) -> Option<f64> {
        let n = self.n();
        (n > 0).then(|| (self.sum_sq_q as f64 / n as f64).sqrt() * QUANTUM)
    }

    /// Standard deviation (population), SI units: from the exact integer sums.
    pub fn sd(&self) -> Option<f64> {
        let n = self.n() as i128;
        if n == 0 {
            return None;
        }
        // n²·var = n·Σx² - (Σx)², exact in integers where they fit, else in floats
        let exact = (n.checked_mul(self.sum_sq_q))
            .zip(self.sum_q.checked_mul(self.sum_q))
            .and_then(|(a, b)| a.checked_sub(b));
        Some(match exact {
            Some(num) => (num.max(0) as f64).sqrt() / n as f64 * QUANTUM,
            None => {
                let (nf, mean) = (n as f64, self.sum_q as f64 / n as f64);
                (self.sum_sq_q as f64 / nf - mean * mean).max(0.0).sqrt() * QUANTUM
            }
        })
    }

    /// The bin edges, SI units (BINS + 1 values).
    pub fn edges(&self) -> Vec<f64> {
        // in floats: exact where the integers are below 2^53, and no overflow beyond
        (0..=BINS)
            .map(|i| (self.lo_q as f64 + i as f64 * self.width_q as f64) * QUANTUM)
            .collect()
    }

    /// Whether `o` has the same bins (edges and number), so that the two can be added.
    pub fn same_bins(&self, o: &Histogram) -> bool {
        self.lo_q == o.lo_q && self.width_q == o.width_q && self.counts.len() == o.counts.len()
    }

    /// The report of this histogram (needs its BINS + 2 counts; fewer count as empty).
    pub fn summary(&self) -> ErrorSummary {
        let c = |i: usize| self.counts.get(i).copied().unwrap_or(0);
        ErrorSummary {
            above: c(BINS + 1),
            below: c(0),
            bin_edges: self.edges(),
            count: self.n(),
            counts: (1..=BINS).map(c).collect(),
            mean: self.mean(),
            rms: self.rms(),
            sd: self.sd(),
        }
    }
}

/// Failed trials by cause.
///
/// (Fields in alphabetical order: the order of the JSON keys the CLI prints. In the shard
/// document the three numbers are the array \[reach, hand busy, collision\].)
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Causes {
    /// Two balls in flight touched.
    pub collision: u64,
    /// A ball arrived while its hand was not free.
    pub hand_busy: u64,
    /// A ball landed out of reach (or its throw left the model's range).
    pub reach: u64,
}

impl Causes {
    /// All failures.
    pub fn total(&self) -> u64 {
        self.reach + self.hand_busy + self.collision
    }

    /// Counts one more failure of cause `c`.
    pub fn add(&mut self, c: Cause) {
        *self.count_mut(c) += 1;
    }

    fn count_mut(&mut self, c: Cause) -> &mut u64 {
        match c {
            Cause::Reach => &mut self.reach,
            Cause::HandBusy => &mut self.hand_busy,
            Cause::Collision => &mut self.collision,
        }
    }
}

impl std::ops::Index<Cause> for Causes {
    type Output = u64;
    fn index(&self, c: Cause) -> &u64 {
        match c {
            Cause::Reach => &self.reach,
            Cause::HandBusy => &self.hand_busy,
            Cause::Collision => &self.collision,
        }
    }
}

impl std::ops::AddAssign for Causes {
    fn add_assign(&mut self, o: Causes) {
        self.reach += o.reach;
        self.hand_busy += o.hand_busy;
        self.collision += o.collision;
    }
}

/// Integer totals of a set of trials.
///
/// (Fields in alphabetical order, as the shard document has always listed them.)
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Totals {
    /// Failed trials by cause.
    #[serde(with = "codec::causes")]
    pub by_cause: Causes,
    /// `failures_at[j]`: trials whose first failing throw was throw j (0-based), so that
    /// they completed exactly j throws; length N.
    pub failures_at: Vec<u64>,
    /// Landing error of every flown throw (landing x - planned catch x), m.
    pub landing: Histogram,
    /// Σ over trials of the throws completed (N for a trial that never failed; a decimal
    /// string in the shard document).
    #[serde(with = "codec::decimal")]
    pub throws_completed: u128,
    /// Catch timing error of every flown throw (actual - nominal catch time), s.
    pub timing: Histogram,
    /// Trials run.
    pub trials: u64,
}

impl Totals {
    /// Empty totals for N throws with these histogram ranges.
    pub fn new(throws: u64, timing: Histogram, landing: Histogram) -> Self {
        Self {
            trials: 0,
            failures_at: vec![0; throws as usize],
            by_cause: Causes::default(),
            throws_completed: 0,
            timing,
            landing,
        }
    }

    /// Records one trial's end: completed throws and the cause if it failed.
    pub(crate) fn record(&mut self, completed: u64, cause: Option<Cause>) {
        self.trials += 1;
        self.throws_completed += completed as u128;
        if let Some(c) = cause {
            self.failures_at[completed as usize] += 1;
            self.by_cause.add(c);
        }
    }

    /// Adds another set of totals for the same parameters (exact: integers only; the
    /// caller makes sure both have the same N and bins, as [`merge`](super::merge) does;
    /// saturating, see [`checked_merge`](Self::checked_merge)).
    pub fn merge(&mut self, o: &Totals) {
        self.trials = self.trials.saturating_add(o.trials);
        for (a, b) in self.failures_at.iter_mut().zip(&o.failures_at) {
            *a = a.saturating_add(*b);
        }
        let c = &mut self.by_cause;
        c.reach = c.reach.saturating_add(o.by_cause.reach);
        c.hand_busy = c.hand_busy.saturating_add(o.by_cause.hand_busy);
        c.collision = c.collision.saturating_add(o.by_cause.collision);
        self.throws_completed = self.throws_completed.saturating_add(o.throws_completed);
        self.timing.merge(&o.timing);
        self.landing.merge(&o.landing);
    }

    /// The sum of this and `o` (same N and bins), or None if any count would overflow.
    pub fn checked_merge(&self, o: &Totals) -> Option<Totals> {
        let c = (&self.by_cause, &o.by_cause);
        Some(Totals {
            by_cause: Causes {
                collision: c.0.collision.checked_add(c.1.collision)?,
                hand_busy: c.0.hand_busy.checked_add(c.1.hand_busy)?,
                reach: c.0.reach.checked_add(c.1.reach)?,
            },
            failures_at: (self.failures_at.iter().zip(&o.failures_at))
                .map(|(a, b)| a.checked_add(*b))
                .collect::<Option<Vec<u64>>>()?,
            landing: self.landing.checked_merge(&o.landing)?,
            throws_completed: self.throws_completed.checked_add(o.throws_completed)?,
            timing: self.timing.checked_merge(&o.timing)?,
            trials: self.trials.checked_add(o.trials)?,
        })
    }

    /// Whether the counts can be those of `trials` trials of N = `failures_at.len()`
    /// throws: every failure is counted once by its throw and once by its cause, no more
    /// trials fail than ran, and no more throws were completed or flown than N per trial
    /// (so that the survival curve and the sums derived from them cannot overflow).
    pub fn consistent(&self) -> bool {
        self.check().is_ok()
    }

    /// What [`consistent`](Self::consistent) checks, saying what does not add up: also
    /// that the throws completed are exactly those the failures and survivors make
    /// (Σ j·failures_at\[j\] + survivors·N), and that each histogram is one
    /// ([`Histogram::check`]).
    pub fn check(&self) -> Result<(), String> {
        let at = (self.failures_at.iter())
            .try_fold(0u64, |a, &f| a.checked_add(f))
            .ok_or("the failures by throw add up beyond 2^64")?;
        let c = &self.by_cause;
        let causes = [c.hand_busy, c.collision]
            .iter()
            .try_fold(c.reach, |a, &f| a.checked_add(f))
            .ok_or("the failures by cause add up beyond 2^64")?;
        if at != causes {
            return Err(format!("{causes} failures by cause but {at} by throw"));
        }
        if at > self.trials {
            return Err(format!("{at} failures in {} trials", self.trials));
        }
        let n = self.failures_at.len() as u128;
        // j < N ≤ u64, f ≤ u64: each product fits u128, and so does the sum of ≤ 2^64 of them
        // only while it stays below the survivors' bound, checked as it goes
        let completed = (self.failures_at.iter().enumerate())
            .try_fold((self.trials - at) as u128 * n, |a, (j, &f)| {
                a.checked_add(j as u128 * f as u128)
            })
            .ok_or("the throws completed overflow")?;
        if completed != self.throws_completed {
            return Err(format!(
                "{} throws completed, but the failures and survivors make {completed}",
                self.throws_completed
            ));
        }
        let most = self.trials as u128 * n;
        for (name, h) in [("timing", &self.timing), ("landing", &self.landing)] {
            h.check().map_err(|e| format!("{name}: {e}"))?;
            if h.n() as u128 > most {
                return Err(format!(
                    "{name}: {} values from {} trials of {n} throws",
                    h.n(),
                    self.trials
                ));
            }
        }
        Ok(())
    }

    /// Trials that failed.
    pub fn failed(&self) -> u64 {
        self.by_cause.total()
    }

    /// `survival()[j]`: the fraction of trials still running after j throws, j = 0..=N
    /// (starts at 1, never increases).
    pub fn survival(&self) -> Vec<f64> {
        let mut alive = self.trials;
        let mut out = Vec::with_capacity(self.failures_at.len() + 1);
        out.push(if self.trials > 0 { 1.0 } else { 0.0 });
        for f in &self.failures_at {
            alive = alive.saturating_sub(*f);
            out.push(alive as f64 / self.trials.max(1) as f64);
        }
        out
    }

    /// Mean throws to failure: the mean over all trials of the throws completed, a trial
    /// that never failed counting N (the mean survival time restricted to N).
    pub fn mean_throws_to_failure(&self) -> Option<f64> {
        (self.trials > 0).then(|| self.throws_completed as f64 / self.trials as f64)
    }

    /// Median throws to failure: the fewest throws j after which at most half of the
    /// trials are still running; None if more than half survive all N throws.
    pub fn median_throws_to_failure(&self) -> Option<u64> {
        let mut alive = self.trials;
        for (j, f) in self.failures_at.iter().enumerate() {
            alive = alive.saturating_sub(*f);
            if 2 * alive as u128 <= self.trials as u128 {
                return Some(j as u64);
            }
        }
        None
    }
}

/// The standard normal distribution function Φ(x), to about 1e-15 absolute (erf series
/// for abs(x) < 2.1, Lentz's continued fraction for erfc beyond).
pub fn normal_cdf(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let z = x / std::f64::consts::SQRT_2;
    if z.abs() < 1.5 {
        // erf(z) = 2/√π Σ (-1)^n z^(2n+1) / (n! (2n+1))
        let (mut term, mut sum, z2) = (z, z, z * z);
        let mut n = 0.0;
        loop {
            n += 1.0;
            term *= -z2 / n;
            let add = term / (2.0 * n + 1.0);
            sum += add;
            if add.abs() <= 1e-17 * sum.abs() || n > 200.0 {
                break;
            }
        }
        0.5 * (1.0 + std::f64::consts::FRAC_2_SQRT_PI * sum)
    } else {
        let a = z.abs();
        // erfc(a) = exp(-a²)/√π · 1/(a + 1/2/(a + 1/(a + 3/2/(a + ...))))
        let tiny = 1e-300;
        let mut f = a;
        let (mut c, mut d) = (a, 0.0);
        for k in 1..500 {
            let an = k as f64 * 0.5;
            d = a + an * d;
            d = if d.abs() < tiny { tiny } else { d };
            c = a + an / c;
            c = if c.abs() < tiny { tiny } else { c };
            d = 1.0 / d;
            let delta = c * d;
            f *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        let erfc = (-a * a).exp() / std::f64::consts::PI.sqrt() / f;
        if x > 0.0 {
            1.0 - 0.5 * erfc
        } else {
            0.5 * erfc
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Φ against Python's math.erfc (correctly rounded to about 1 ulp): 0.5·erfc(-x/√2).
    #[test]
    fn normal_cdf_reference() {
        for (x, p) in [
            (0.0, 0.5),
            (1.0, 0.841_344_746_068_542_9),
            (-1.0, 0.158_655_253_931_457_07),
            (-1.2, 0.115_069_670_221_708_3),
            (2.0, 0.977_249_868_051_820_8),
            (-2.5, 0.006_209_665_325_776_139),
            (-3.5, 0.000_232_629_079_035_525_04),
            (-8.0, 6.220_960_574_271_819e-16),
            (3.5, 0.999_767_370_920_964_5),
        ] {
            let got = normal_cdf(x);
            assert!(
                (got - p).abs() <= 1e-13 * p + 1e-15, // series cancellation ~1e-15 absolute
                "Φ({x}) = {got}, expected {p}"
            );
        }
    }

    /// Histogram moments are exact integers: the same values in another order give the
    /// same struct (what lets shards merge to the same bytes).
    #[test]
    fn histogram_is_order_independent() {
        let vals = [0.1, -0.25, 3.0, -7.0, 1e-9, 0.333, 2.0e6, f64::NAN];
        let mut a = Histogram::new(-1.0, 1.0);
        let mut b = Histogram::new(-1.0, 1.0);
        for v in vals {
            a.add(v);
        }
        for v in vals.iter().rev() {
            b.add(*v);
        }
        assert_eq!(a, b);
        assert_eq!(a.n(), 8);
        assert_eq!(a.counts[0] + a.counts[BINS + 1], 4);
    }
}
