//! Scalar root finding on a bracket: Brent's method (inverse quadratic interpolation,
//! secant and bisection, with Brent's safeguards), and outward bracket search for
//! monotone functions. Knows nothing of juggling.
//!
//! Source: R. P. Brent, *Algorithms for Minimization without Derivatives* (1973), ch. 4.
//!
//! ```
//! use cascade::roots::Bracket;
//! // The positive root of x² - 2 on [1, 2], to full precision (tolerance 0: a few ulps).
//! let root = Bracket::new(1.0, 2.0).solve(|x| x * x - 2.0).unwrap();
//! assert!((root.x - 2f64.sqrt()).abs() < 1e-15);
//! assert!(root.evaluations < 20);
//! // No sign change, no root.
//! assert!(Bracket::new(3.0, 4.0).solve(|x| x * x - 2.0).is_none());
//! ```

/// A bracket [a, b] to search for a root by Brent's method; the values of f at its
/// ends, if known, save two evaluations, and the tolerance defaults to 0 (the bracket
/// shrinks to 2 ulps of the root).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bracket {
    a: f64,
    b: f64,
    values: Option<(f64, f64)>,
    xtol: f64,
}

/// A root found, and what it cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Root {
    /// The root.
    pub x: f64,
    /// Evaluations of f made by the search (not counting the ends given).
    pub evaluations: usize,
}

impl Bracket {
    /// The bracket [a, b].
    pub fn new(a: f64, b: f64) -> Self {
        Self {
            a,
            b,
            values: None,
            xtol: 0.0,
        }
    }

    /// With f(a) and f(b) already known.
    pub fn with_values(mut self, fa: f64, fb: f64) -> Self {
        self.values = Some((fa, fb));
        self
    }

    /// Stop when the bracket is below `xtol` (absolute) plus 2 ulps of the root.
    pub fn with_tolerance(mut self, xtol: f64) -> Self {
        self.xtol = xtol;
        self
    }

    /// The root of f in the bracket, or None where f(a) and f(b) have the same sign or
    /// are not finite.
    pub fn solve<F: FnMut(f64) -> f64>(self, mut f: F) -> Option<Root> {
        let (fa, fb, extra) = match self.values {
            Some((fa, fb)) => (fa, fb, 0),
            None => (f(self.a), f(self.b), 2),
        };
        brent(f, self.a, self.b, fa, fb, self.xtol).map(|(x, n)| Root {
            x,
            evaluations: n + extra,
        })
    }
}

/// A root x of f in [a, b], given f(a) and f(b) of opposite signs (or one of them 0),
/// located until the bracket is below `xtol` (absolute) plus 2 ulps of x. Returns the
/// root and the number of evaluations of f. A point where f is exactly 0 is returned as
/// it is.
pub(crate) fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    xtol: f64,
) -> Option<(f64, usize)> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return Some((a, 0));
    }
    if fb == 0.0 {
        return Some((b, 0));
    }
    if !(fa.is_finite() && fb.is_finite()) || (fa > 0.0) == (fb > 0.0) {
        return None;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    let mut evals = 0;
    for _ in 0..300 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Some((b, evals));
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        evals += 1;
        if !fb.is_finite() {
            return None;
        }
    }
    Some((b, evals))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// cos x = x at the Dottie number 0.7390851332151607 (OEIS A003957).
    #[test]
    fn dottie_number() {
        let f = |x: f64| x.cos() - x;
        let (x, n) = brent(f, 0.0, 1.0, f(0.0), f(1.0), 0.0).unwrap();
        assert!((x - 0.739_085_133_215_160_7).abs() < 2e-16);
        assert!(n < 15, "{n} evaluations");
    }

    #[test]
    fn no_sign_change_is_none() {
        assert!(brent(|x| x * x + 1.0, -1.0, 1.0, 2.0, 2.0, 0.0).is_none());
    }
}
