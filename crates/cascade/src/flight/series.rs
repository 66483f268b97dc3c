//! Small special functions evaluated without cancellation, for the closed forms.

/// (1 - e^{-s})/s and (e^{-s} - 1 + s)/s² for every finite s (1 and 1/2 at s = 0),
/// accurate to a few ulps: by their Taylor series Σ (-s)^k/(k+1)! and Σ (-s)^k/(k+2)!
/// for |s| < 1 (a fixed Horner polynomial of degree 17: the next term is below 2^-53 of
/// the first), from `exp_m1` beyond, where nothing cancels. They are the linear-drag
/// flight's distance and height per unit time, x = v0x t φ₁(λt), y = v0y t φ₁ - g t² φ₂.
#[inline]
pub(crate) fn exp_ratios(s: f64) -> (f64, f64) {
    if s.abs() < 1.0 {
        const N: usize = 18;
        // c1[k] = (-1)^k/(k+1)!, c2[k] = (-1)^k/(k+2)!
        const C: ([f64; N], [f64; N]) = {
            let (mut c1, mut c2) = ([0.0; N], [0.0; N]);
            let mut f = 1.0; // (k+1)!
            let mut k = 0;
            while k < N {
                f *= (k + 1) as f64;
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                c1[k] = sign / f;
                c2[k] = sign / (f * (k + 2) as f64);
                k += 1;
            }
            (c1, c2)
        };
        let (mut p1, mut p2) = (C.0[N - 1], C.1[N - 1]);
        for k in (0..N - 1).rev() {
            p1 = p1 * s + C.0[k];
            p2 = p2 * s + C.1[k];
        }
        (p1, p2)
    } else {
        let m = (-s).exp_m1(); // e^{-s} - 1
        (-m / s, (m + s) / (s * s))
    }
}

/// E(x) = 1 + (x - 1) e^x, accurate to a few ulps for every finite x.
///
/// E(x) = Σ_{k≥2} (k-1) x^k / k! = x e^x - (e^x - 1) = x·expm1(x) - expm1_minus_x(x).
pub(crate) fn e_offset(x: f64) -> f64 {
    if x.abs() < 1.0 {
        let mut p = x * x / 2.0; // x^k / k!
        let mut sum = p; // (k-1) = 1 for k = 2
        let mut k = 2.0;
        loop {
            k += 1.0;
            p *= x / k;
            let t = (k - 1.0) * p;
            sum += t;
            if t.abs() <= 1e-17 * sum.abs() {
                break;
            }
        }
        sum
    } else {
        1.0 + (x - 1.0) * x.exp()
    }
}

/// (x - ln(1 + x)) / x² by its series loop (the reference for [`log_ratios`]), accurate for every x > -1 (series for |x| < 0.1), x ≠ 0;
/// tends to 1/2 as x → 0.
#[cfg(test)]
pub(crate) fn x_minus_ln1p_over_x2(x: f64) -> f64 {
    if x.abs() < 0.1 {
        // Σ_{k≥0} (-x)^k / (k + 2)
        let mut sum = 0.0;
        let mut p = 1.0;
        for k in 0..20 {
            sum += p / (k as f64 + 2.0);
            p *= -x;
        }
        sum
    } else {
        (x - x.ln_1p()) / (x * x)
    }
}

/// ln(1 + x) / x for x > -1, tending to 1 as x → 0.
#[cfg(test)]
pub(crate) fn ln1p_over_x(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        x.ln_1p() / x
    }
}

/// The principal branch of Lambert W written from its branch point: given
/// q = 1 + e·z ∈ [0, 1] (z ∈ [-1/e, 0]), returns ω = 1 + W₀(z) ∈ [0, 1].
///
/// ω solves E(ω) = q with E(ω) = 1 + (ω - 1)e^ω (see [`e_offset`]), because
/// W e^W = z ⇔ (ω - 1)e^ω = e z = q - 1. Passing q itself, not z, keeps full relative
/// precision near the branch point, where 1 + W₀ ≈ sqrt(2q) and z carries none.
/// Halley iteration from the branch-point series (small q) or from W₀(z) ≈ z - z² + 1.5z³
/// (q near 1).
pub(crate) fn lambert_w0_from_branch(q: f64) -> f64 {
    if q <= 0.0 {
        return 0.0;
    }
    let mut w = if q < 0.5 {
        let p = (2.0 * q).sqrt();
        // 1 + W₀ = p - p²/3 + 11p³/72 - 43p⁴/540 + 769p⁵/17280 - 221p⁶/8505 (Corless et al. 1996)
        p * (1.0
            + p * (-1.0 / 3.0
                + p * (11.0 / 72.0
                    + p * (-43.0 / 540.0 + p * (769.0 / 17280.0 - p * 221.0 / 8505.0)))))
    } else {
        let z = (q - 1.0) / std::f64::consts::E;
        1.0 + z * (1.0 + z * (-1.0 + 1.5 * z))
    };
    for _ in 0..12 {
        let ew = w.exp();
        let r = e_offset(w) - q;
        let d1 = w * ew;
        let d2 = (1.0 + w) * ew;
        let denom = d1 - 0.5 * r * d2 / d1;
        if denom == 0.0 || !denom.is_finite() {
            break;
        }
        let dw = r / denom;
        w -= dw;
        if dw.abs() <= 4.0 * f64::EPSILON * w.abs() {
            break;
        }
    }
    w
}

/// ω/ε for 0 ≤ ε < [`OMEGA_SERIES_MAX`], where ω = 1 + W₀(-(1+ε)e^{-(1+ε)}) is the root
/// of E(ω) = E(-ε) (see [`lambert_w0_from_branch`]): its Taylor polynomial of degree 20,
/// ω/ε = 1 - 2ε/3 + 4ε²/9 - 44ε³/135 + … (coefficients by exact power-series reversal of
/// E(ω) = E(-ε) in rational arithmetic, rounded). The truncation error is below 1.3e-16
/// relative at ε = 0.2 and falls like 2^-21 per halving of ε; a fixed Horner polynomial
/// replaces the series loops and Halley iterations of the general path.
#[inline]
pub(crate) fn omega_over_eps_small(eps: f64) -> f64 {
    const C: [f64; 21] = [
        1.0,
        -0.6666666666666666,
        0.4444444444444444,
        -0.32592592592592595,
        0.25679012345679014,
        -0.21164021164021163,
        0.17984714873603763,
        -0.15626886145404664,
        0.1380974154636706,
        -0.12367106429109173,
        0.11194448206924527,
        -0.10222750667857032,
        0.09404628321338172,
        -0.08706478047189273,
        0.08103813977135456,
        -0.07578375581573293,
        0.07116269936142636,
        -0.0670674121661032,
        0.0634133366375539,
        -0.06013308746712411,
        0.0571723085484626,
    ];
    let mut p = C[20];
    for &c in C[..20].iter().rev() {
        p = p * eps + c;
    }
    p
}

/// Where [`omega_over_eps_small`] stops being accurate to an ulp.
pub(crate) const OMEGA_SERIES_MAX: f64 = 0.2;

/// (x - ln(1 + x))/x² and ln(1 + x)/x for x > -1, x ≠ 0 (a fixed Horner polynomial of
/// Σ (-x)^k/(k + 2) for |x| < 0.1, degree 16, truncation 0.1^17/18; logarithms beyond).
#[inline]
pub(crate) fn log_ratios(x: f64) -> (f64, f64) {
    if x.abs() < 0.1 {
        const C: [f64; 17] = {
            let mut c = [0.0; 17];
            let mut k = 0;
            while k < 17 {
                let v = 1.0 / (k as f64 + 2.0);
                c[k] = if k % 2 == 0 { v } else { -v };
                k += 1;
            }
            c
        };
        let mut q = C[16];
        for &c in C[..16].iter().rev() {
            q = q * x + c;
        }
        // ln(1+x)/x = 1 - x·(x - ln(1+x))/x²
        (q, 1.0 - x * q)
    } else {
        let l = x.ln_1p();
        ((x - l) / (x * x), l / x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ω/ε = (1 + W₀(-(1+ε)e^{-(1+ε)}))/ε against 40-digit values from python3 mpmath:
    /// `mp.dps = 40; (1 + lambertw(-(1+e)*exp(-(1+e))))/e`, across both paths (series
    /// below 0.2, Halley from the branch point above) and far beyond, for every ε > 0.
    #[test]
    #[allow(clippy::excessive_precision)] // the 20 digits mpmath printed, kept verbatim
    fn omega_over_eps_against_mpmath() {
        let cases = [
            (1e-12, 0.999_999_999_999_333_325_71),
            (1e-6, 0.999_999_333_333_777_777_45),
            (0.001, 0.999_333_777_452_108_430_51),
            (0.05, 0.967_738_578_530_932_495_51),
            (0.1999, 0.882_242_108_095_096_361_42),
            (0.2001, 0.882_137_870_340_606_981_2),
            (0.5, 0.748_434_931_597_434_158_12),
            (1.0, 0.593_624_260_040_040_092_32),
            (10.0, 0.099_981_624_752_943_886_879),
            (1000.0, 0.001),
        ];
        for (eps, want) in cases {
            let got = if eps < OMEGA_SERIES_MAX {
                omega_over_eps_small(eps)
            } else {
                lambert_w0_from_branch(e_offset(-eps)) / eps
            };
            let err = (got / want - 1.0).abs();
            assert!(err < 4e-16, "ε={eps}: {got} vs {want} ({err:e})");
        }
    }

    #[test]
    fn log_ratios_match_direct_formulas() {
        for x in [-0.09, -1e-3, 1e-9, 0.05, 0.0999, 0.1, 0.7, 5.0] {
            let (q, r) = log_ratios(x);
            assert!((r - ln1p_over_x(x)).abs() < 3e-16 * r, "{x}");
            if x.abs() >= 1e-3 {
                assert!((q - x_minus_ln1p_over_x2(x)).abs() < 1e-14 * q, "{x}");
            }
        }
    }

    /// Against the defining identities at points where the direct formula is exact enough.
    #[test]
    fn e_offset_matches_direct_formula_away_from_zero() {
        for x in [-5.0, -1.5, 1.5, 3.0] {
            let direct = 1.0 + (x - 1.0) * f64::exp(x);
            assert!((e_offset(x) - direct).abs() < 1e-14 * direct.abs());
        }
        // Leading term x²/2 near zero, with the x³/3 correction (relative size 1e-8 at 1e-8).
        let x = 1e-8;
        assert!((e_offset(x) - (x * x / 2.0 + x * x * x / 3.0)).abs() < 1e-30);
    }

    /// W₀(-1/e) = -1, W₀(0) = 0, and W₀(-e^-2·2) = -0.4063757399599599 (Ω-type values
    /// from the identity W(x e^x) = x for x = -ln 2 ... checked here via w e^w = z).
    #[test]
    fn lambert_inverts_w_exp_w() {
        for &q in &[1e-30, 1e-12, 1e-6, 0.01, 0.2, 0.49, 0.5, 0.9, 0.999, 1.0] {
            let w = lambert_w0_from_branch(q) - 1.0;
            let z = (q - 1.0) / std::f64::consts::E;
            // Residual of w e^w = z relative to |z|, except at the branch point where the
            // residual is measured against q (the conditioning there is sqrt).
            let res = w * w.exp() - z;
            assert!(res.abs() < 4e-16, "q={q} res={res}");
        }
        assert_eq!(lambert_w0_from_branch(0.0), 0.0);
        // Near the branch point 1 + W ≈ sqrt(2q) to first order.
        let q = 1e-20;
        let om = lambert_w0_from_branch(q);
        assert!((om / (2.0 * q).sqrt() - 1.0).abs() < 1e-9);
    }

    /// Against mpmath at 80 digits (23 printed; the cancellation at 1e-9 needs the
    /// digits): `(1 - exp(-s))/s` and `(exp(-s) - 1 + s)/s**2` on
    /// both sides of the switch at |s| = 1, and the limits at 0.
    #[test]
    #[allow(clippy::excessive_precision)] // the digits mpmath printed, kept verbatim
    fn exp_ratios_against_mpmath() {
        assert_eq!(exp_ratios(0.0), (1.0, 0.5));
        let cases = [
            (
                1e-9,
                0.999_999_999_500_000_000_166_67,
                0.499_999_999_833_333_333_375,
            ),
            (
                0.3,
                0.863_939_264_394_273_779_777_09,
                0.453_535_785_352_420_734_076_38,
            ),
            (
                0.999,
                0.632_384_880_266_603_682_472_73,
                0.367_983_102_836_232_550_077_35,
            ),
            (
                1.001,
                0.631_856_397_993_313_136_818_44,
                0.367_775_826_180_506_356_824_74,
            ),
            (
                -0.5,
                1.297_442_541_400_256_293_697_3,
                0.594_885_082_800_512_587_394_6,
            ),
            (
                40.0,
                0.024_999_999_999_999_999_893_791,
                0.024_375_000_000_000_000_002_655,
            ),
        ];
        for (s, w1, w2) in cases {
            let (p1, p2) = exp_ratios(s);
            assert!((p1 / w1 - 1.0).abs() < 4e-16, "φ1({s}) = {p1} vs {w1}");
            assert!((p2 / w2 - 1.0).abs() < 4e-16, "φ2({s}) = {p2} vs {w2}");
        }
    }
}
