//! Branch-free elementary functions (sinh/cosh, ln, atan), written so that the compiler
//! vectorizes loops over them: the standard library's are scalar library calls, which
//! keep every loop that uses them scalar.

/// Values processed together. Four f64 fill one AVX2 register, or two SSE2 registers.
pub(crate) const LANES: usize = 4;

/// One group of lanes.
pub(crate) type Lanes = [f64; LANES];

/// 1.5·2^52: adding it rounds a double of magnitude < 2^51 to an integer, which then sits
/// in the low mantissa bits.
const SHIFTER: f64 = 6_755_399_441_055_744.0;
/// ln 2 split so that k·LN2_HI is exact for |k| < 2^21 (fdlibm's constants).
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000); // 6.93147180369123816490e-1
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76); // 1.90821492927058770002e-10

/// The Taylor coefficients 1/i! of e^r, i = 0..=13.
const EXP_C: [f64; 14] = [
    1.0,
    1.0,
    0.5,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5_040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

/// sinh s and cosh s to a few ulps, branch-free and without a division, so that loops
/// over it vectorize.
///
/// Cody-Waite reduction s = k ln2 + r, |r| ≤ ln2/2, and the Taylor polynomial of e^r of
/// degree 13 (truncation 0.347^14/14! ≈ 4e-18 relative) split into its even and odd parts
/// E(r²) + r·O(r²): then e^{±s} = 2^{±k}(E ± rO) share every product. For k = 0 (|s| <
/// ln2/2) sinh s = rO and cosh s = E, the Taylor series themselves (no cancellation);
/// otherwise sinh = (e^s - e^-s)/2 loses at most a factor coth(ln2/2) ≈ 3 in relative
/// terms. |s| ≤ 708 (clamped beyond).
#[inline(always)]
pub(crate) fn sinh_cosh_one(s: f64) -> (f64, f64) {
    let x = s.clamp(-708.0, 708.0);
    let t = x * std::f64::consts::LOG2_E + SHIFTER;
    let k = t - SHIFTER;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    let c = &EXP_C;
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    let even =
        ((c[0] + c[2] * z) + (c[4] + c[6] * z) * z2) + ((c[8] + c[10] * z) + c[12] * z2) * z4;
    let odd = ((c[1] + c[3] * z) + (c[5] + c[7] * z) * z2) + ((c[9] + c[11] * z) + c[13] * z2) * z4;
    let ro = r * odd;
    // The low 12 bits of t's mantissa hold k mod 2^12; k + 1023 and 1023 - k, both in
    // [1, 2045] for |k| ≤ 1022, are the biased exponents of 2^k and 2^-k.
    let tb = t.to_bits();
    let up = 0.5 * f64::from_bits(tb.wrapping_add(1023) << 52);
    let down = 0.5 * f64::from_bits(1023u64.wrapping_sub(tb) << 52);
    let (ep, em) = (up * (even + ro), down * (even - ro));
    let small = k == 0.0;
    (
        if small { ro } else { ep - em },
        if small { even } else { ep + em },
    )
}

/// sinh r for abs(r) ≤ 0.35 to about 1 ulp, the odd Taylor polynomial of
/// [`sinh_cosh_one`] (degree 13, truncation below 1e-17 relative), branch-free and
/// without cancellation for small r. Beyond that range the result is meaningless (not
/// a trap).
#[inline(always)]
pub(crate) fn sinh_small_one(r: f64) -> f64 {
    let c = &EXP_C;
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    // r + r³(1/3! + …): the leading term exact, the rest a small correction
    let rest = ((c[3] + c[5] * z) + (c[7] + c[9] * z) * z2) + (c[11] + c[13] * z) * z4;
    r + (r * z) * rest
}

/// atan x to about 1 ulp, branch-free (one division), so that loops over it vectorize.
///
/// fdlibm's `atan`: |x| is reduced to |t| ≤ 7/16 by atan x = atan c + atan((x - c)/(1 +
/// cx)) with c ∈ {0, 1/2, 1, 3/2, ∞} chosen by |x|, then its degree-22 odd minimax
/// polynomial; atan c in two parts.
#[inline(always)]
pub(crate) fn atan_one(x: f64) -> f64 {
    const HI: [f64; 5] = [
        0.0,
        4.636_476_090_008_061e-1,
        std::f64::consts::FRAC_PI_4,
        9.827_937_232_473_29e-1,
        std::f64::consts::FRAC_PI_2,
    ];
    const LO: [f64; 5] = [
        0.0,
        2.269_877_745_296_168_7e-17,
        3.061_616_997_868_383e-17,
        1.390_331_103_123_099_8e-17,
        6.123_233_995_736_766e-17,
    ];
    const AT: [f64; 11] = [
        3.333_333_333_333_293e-1,
        -1.999_999_999_987_648_3e-1,
        1.428_571_427_250_346_6e-1,
        -1.111_111_040_546_235_6e-1,
        9.090_887_133_436_507e-2,
        -7.691_876_205_044_83e-2,
        6.661_073_137_387_531e-2,
        -5.833_570_133_790_573_5e-2,
        4.976_877_994_615_932_4e-2,
        -3.653_157_274_421_691_6e-2,
        1.628_582_011_536_578_2e-2,
    ];
    let ax = x.abs();
    // t = (ax - c)/(1 + c·ax), written per interval as fdlibm does
    let (num, den, hi, lo) = if ax < 0.4375 {
        (ax, 1.0, HI[0], LO[0])
    } else if ax < 0.6875 {
        (2.0 * ax - 1.0, 2.0 + ax, HI[1], LO[1])
    } else if ax < 1.1875 {
        (ax - 1.0, ax + 1.0, HI[2], LO[2])
    } else if ax < 2.4375 {
        (ax - 1.5, 1.0 + 1.5 * ax, HI[3], LO[3])
    } else {
        (-1.0, ax, HI[4], LO[4])
    };
    let t = num / den;
    let z = t * t;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    let y = hi - ((t * (s1 + s2) - lo) - t);
    y.copysign(x)
}

/// ln x for positive normal x (finite or +∞ in, no traps on anything else: the result is
/// then meaningless but the code never branches), to about 1 ulp, branch-free so that
/// loops over it vectorize.
///
/// fdlibm's `__ieee754_log`: x = 2^e·m with m ∈ [√2/2, √2), f = m - 1, s = f/(2 + f),
/// ln m = f - f²/2 + s(f²/2 + R(s²)) with its degree-14 minimax R, and e·ln 2 in two
/// parts. The exponent is turned into a double through the bits (exact), not a
/// conversion instruction, which AVX2 lacks for 64-bit integers.
#[inline(always)]
pub(crate) fn ln_one(x: f64) -> f64 {
    const LG: [f64; 7] = [
        6.666_666_666_666_735e-1,
        3.999_999_999_940_942e-1,
        2.857_142_874_366_239e-1,
        2.222_219_843_214_978_4e-1,
        1.818_357_216_161_805e-1,
        1.531_383_769_920_937_3e-1,
        1.479_819_860_511_658_6e-1,
    ];
    /// Mantissa bits of √2: larger mantissas are halved (and the exponent raised).
    const SQRT2_MANT: u64 = 0x0006_A09E_667F_3BCD;
    const MANT: u64 = 0x000F_FFFF_FFFF_FFFF;
    let bits = x.to_bits();
    let mant = bits & MANT;
    let big = mant > SQRT2_MANT;
    let m = f64::from_bits(
        mant | if big {
            0x3FE0_0000_0000_0000
        } else {
            0x3FF0_0000_0000_0000
        },
    );
    // 2^52 + biased exponent, exactly; minus 2^52 + 1023.
    let e_field = f64::from_bits(((bits >> 52) & 0x7FF) | 0x4330_0000_0000_0000);
    let e = (e_field - (4_503_599_627_370_496.0 + 1023.0)) + if big { 1.0 } else { 0.0 };
    let f = m - 1.0;
    let hfsq = 0.5 * f * f;
    let s = f / (2.0 + f);
    let z = s * s;
    let w = z * z;
    let t1 = w * (LG[1] + w * (LG[3] + w * LG[5]));
    let t2 = z * (LG[0] + w * (LG[2] + w * (LG[4] + w * LG[6])));
    let r = t2 + t1;
    e * LN2_HI - ((hfsq - (s * (hfsq + r) + e * LN2_LO)) - f)
}

/// ln(1 + x) for x > -1, to a few ulps, branch-free (see [`ln_one`]): with u = 1 + x
/// rounded, ln(1 + x) = ln u + ln(1 + (1 + x - u)/u) ≈ ln u - ((u - 1) - x)/u, where
/// u - 1 is exact and (u - 1) - x is the rounding error of 1 + x. For x below half an
/// ulp of 1, u = 1 and the result is x itself.
#[inline(always)]
pub(crate) fn ln_1p_one(x: f64) -> f64 {
    let u = 1.0 + x;
    ln_one(u) - ((u - 1.0) - x) / u
}

/// asinh t = ln(t + sec) from t and sec = sqrt(1 + t²) (given: the caller has it), to a
/// few ulps for every t, branch-free: for |t| the argument t + sec is 1 + |t| + t²/(1 +
/// sec), so asinh|t| = ln_1p(|t| + |t|·(|t|/(1 + sec))) keeps the relative precision of
/// small t that ln(t + sec), the log of 1 + O(t), loses; odd in t. (|t|/(1 + sec) ≤ 1:
/// no overflow before t + sec itself overflows.)
#[inline(always)]
pub(crate) fn asinh_one(t: f64, sec: f64) -> f64 {
    let at = t.abs();
    ln_1p_one(at + at * (at / (1.0 + sec))).copysign(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_is_within_one_ulp_of_std() {
        let mut worst = 0.0f64;
        let mut x = 1e-6;
        while x < 1e8 {
            let (a, b) = (ln_one(x), x.ln());
            // absolute near x = 1 where ln x -> 0, relative elsewhere
            worst = worst.max((a - b).abs() / b.abs().max(1.0));
            x *= 1.000_123_7;
        }
        assert!(worst < 2.3e-16, "{worst:e}");
        assert_eq!(ln_one(1.0), 0.0);
        assert!((ln_one(2.0) - std::f64::consts::LN_2).abs() < 1e-16);
        let mut x = 0.5;
        while x < 2.0 {
            let (a, b) = (ln_one(x), x.ln());
            assert!(
                (a - b).abs() <= 1.1 * f64::EPSILON * b.abs(),
                "{x}: {a} vs {b}"
            );
            x += 0.000_013_7;
        }
    }

    #[test]
    fn atan_is_within_one_ulp_of_std() {
        let mut x = 1e-8;
        while x < 1e9 {
            for v in [x, -x] {
                let (a, b) = (atan_one(v), v.atan());
                assert!((a - b).abs() <= f64::EPSILON * b.abs(), "{v}: {a} vs {b}");
            }
            x *= 1.000_371;
        }
        assert_eq!(atan_one(0.0), 0.0);
    }

    #[test]
    fn sinh_small_is_within_one_ulp_of_std() {
        let mut r = 1e-300;
        while r < 0.35 {
            for v in [r, -r] {
                let (a, b) = (sinh_small_one(v), v.sinh());
                assert!((a - b).abs() <= f64::EPSILON * b.abs(), "{v}: {a} vs {b}");
            }
            r *= 1.000_123_4;
        }
        assert_eq!(sinh_small_one(0.0), 0.0);
    }

    #[test]
    fn sinh_cosh_match_std() {
        let mut x = -12.0;
        while x < 12.0 {
            let (sh, ch) = sinh_cosh_one(x);
            assert!(((sh - x.sinh()) / x.sinh()).abs() < 1e-15, "sinh {x}");
            assert!(((ch - x.cosh()) / x.cosh()).abs() < 1e-15, "cosh {x}");
            x += 0.000_987_654_3;
        }
        let (sh, ch) = sinh_cosh_one(1e-10);
        assert_eq!((sh, ch), (1e-10, 1.0));
        let (sh, ch) = sinh_cosh_one(800.0);
        assert!(sh.is_finite() && ch.is_finite() && sh > 1e307);
    }

    /// ln_1p against std's ln_1p over 1e-300..1e300 and (-1, 0): within 2 ulps.
    #[test]
    fn ln_1p_is_within_two_ulps_of_std() {
        let mut x = 1e-300;
        while x < 1e300 {
            for v in [x, -x] {
                if v <= -1.0 {
                    continue;
                }
                let (a, b) = (ln_1p_one(v), v.ln_1p());
                assert!(
                    (a - b).abs() <= 2.0 * f64::EPSILON * b.abs(),
                    "{v}: {a} vs {b}"
                );
            }
            x *= 1.001_234_5;
        }
        assert_eq!(ln_1p_one(0.0), 0.0);
        assert_eq!(ln_1p_one(1e-17), 1e-17);
    }

    /// asinh from (t, sqrt(1 + t²)) against std's asinh, within 2 ulps, odd.
    #[test]
    fn asinh_is_within_two_ulps_of_std() {
        let mut t = 1e-300f64;
        while t < 1e150 {
            let sec = t.hypot(1.0);
            for v in [t, -t] {
                let (a, b) = (asinh_one(v, sec), v.asinh());
                assert!(
                    (a - b).abs() <= 2.0 * f64::EPSILON * b.abs(),
                    "{v}: {a} vs {b}"
                );
            }
            t *= 1.000_987_6;
        }
        assert_eq!(asinh_one(0.0, 1.0), 0.0);
        assert_eq!(asinh_one(-0.0, 1.0).to_bits(), (-0.0f64).to_bits());
    }
}
