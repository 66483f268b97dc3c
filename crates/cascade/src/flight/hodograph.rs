//! Quadratic drag by the hodograph (Euler-Lamb) quadrature: the fast path.
//!
//! With φ the inclination of the velocity and u = v cosφ its horizontal component, the
//! equations dv/dt = -g ŷ - b·abs(v)·v (paper eqs. 24-25) become
//!
//! ```text
//! dφ/dt = -g cos²φ / u,    1/u² = 1/u0x² + (b/g)[F(θ) - F(φ)],
//! F(p) = sec p tan p + ln(sec p + tan p),
//! t = ∫ u/(g cos²φ) dφ,  x = ∫ u²/(g cos²φ) dφ,  y = ∫ u² tanφ/(g cos²φ) dφ,
//! ```
//!
//! each integral taken from the current φ up to the launch angle θ. The apex is φ = 0.
//!
//! The substitution s = asinh(tan φ) (so tan φ = sinh s, sec φ = cosh s,
//! dφ = ds / cosh s and F = sinh s cosh s + s) makes every integrand smooth:
//!
//! ```text
//! t = ∫ u cosh s / g ds,   x = ∫ u² cosh s / g ds,   y = ∫ u² sinh s cosh s / g ds,
//! 1/u² = w(s) = 1/u0x² + (b/g)[F(s_θ) - F(s)].
//! ```
//!
//! **The catch.** s falls monotonically during the flight, from s_θ (any sign: vx > 0,
//! vy of any sign) to -∞ (the vertical fall at terminal speed). The catch at height h
//! relative to the release (any sign) is the first time the ball is there while
//! descending: the s_L below the top min(0, s_θ) at which g·y(s_L) = g·h. An upward
//! launch (s_θ > 0) integrates the ascent [0, s_θ] (the apex, φ = 0) and the descent
//! [s_L, 0]; a level or downward one (s_θ ≤ 0) only the descent [s_L, s_θ]: it never
//! visits (s_θ, 0], where the real zero s* of w lies when it is thrown down faster than
//! the terminal speed. The catch is unreachable when h is at or above the apex (or not
//! below the release of a level or downward launch): [`FlightError::CatchUnreachable`].
//!
//! The integrals are Gauss-Legendre sums on panels of s. The integrands grow like e^{2|s|}
//! (steep launches reach s_θ ≈ 3 at 85°) and have complex singularities where w = 0: on
//! the real axis just beyond s_θ when drag is strong, and near Im s = ±π/2 below the apex
//! (or, thrown down faster than the terminal speed, right of the launch). The panel width
//! and node count are chosen per interval from these distances (`Integrand::integrate`),
//! so steep and strong-drag launches keep full accuracy.
//! The catch comes from Halley steps on y(s_L) = h, from the ideal catch at h with its
//! first-order drag correction, that integrate only the correction between successive
//! iterates, on a handful of nodes (two steps for juggling throws, to any catch height).
//!
//! **Precision.** Three things would cost digits and are avoided:
//! - s_θ = asinh(tan θ) is taken as log1p(t + t²/(1 + sec θ)) (`lanes::asinh_one`), not
//!   as ln(tan θ + sec θ), the log of 1 + O(θ), which lost ε/θ (7.9e-9 relative at 1e-6°).
//! - Under strong drag (k·|F(s_θ)| > a/8, a = 1/u0x², k = b/g) F(s_θ) - F(s) cancels near
//!   the launch, costing w up to ε·q² (q² = b u0²/g): there it is sinh(d)·cosh(s_θ + s)
//!   + d, d = s_θ - s, every term without cancellation (`w_of`).
//! - There, too, the integrands of x and y reach u0² cosh s_θ at the launch, only
//!   s* - s_θ ≈ 1/(2q²) from their singularity, and a node (or a panel's end) misplaced
//!   by an ulp of s_θ would move x by u0² cosh s_θ·ulp(s_θ)/g (2.5e-12 relative at b = 5,
//!   300 m/s): the nodes are placed by their distance d from the launch (`node_values`).
//!
//! Lanes choose these forms for themselves, so a batch stays bit-identical to single
//! flights; batches without a strong-drag lane run the plain forms only.
//!
//! **Accuracy.** Against `tests/data/hodograph-grid.csv` (mpmath; b 1e-6 to 1 1/m, u0
//! 0.1 to 1e4 m/s, elevations 0.01° to 89.999° up and down, catch heights above and
//! below) wherever [`Hodograph::applies`], every quantity relative to itself: at most
//! 2.5e-14 (at 89.999°, where the integrands grow like e^{2s} up to s_θ = 11.6), 3.4e-15
//! below 0.1°, 1.3e-14 at q² ≥ 1e3 (`tests/hodograph_catch.rs`).
//!
//! [`Hodograph::flights`] and [`Hodograph::flights_to`] fly eight launches in lockstep,
//! structure-of-arrays (one AVX-512 register or two AVX2 registers per quantity, chosen
//! at run time): each lane keeps its own panels, node counts and Halley iterates, so the
//! results are bit-identical to [`Hodograph::flight`] and [`Hodograph::flight_to`]; the
//! logarithms are a branch-free fdlibm `log` (`lanes::ln_one`) for the same reason.
//!
//! Source: L. Euler (1753); H. Lamb, *Dynamics* (1923), §88; the hodograph form as in
//! P. S. Chudinov, "Analytical investigation of point mass motion in midair", Eur. J.
//! Phys. 25 (2004) 73. The reference values of `tests/data/flights.csv` were made by
//! the same quadrature in 40-digit arithmetic and checked against a Taylor ODE solver.

use super::lanes::{self, Lanes, LANES};
use super::{Flight, FlightError, PlanarFlight};
use crate::param::Param;
use std::sync::OnceLock;

/// Node counts in use: LANES, 2·LANES, …, MAX_NODES, so every panel fills whole lane
/// groups (index j ↔ n = LANES·(j + 1)).
const RULES: usize = 5;
/// Most Gauss-Legendre nodes per panel.
const MAX_NODES: usize = LANES * RULES;
/// The default target relative error per integral. The flight quantities then agree with
/// 40-digit references to about 1e-13 (see the tests); tighter settings only buy digits
/// that rounding takes back.
const DEFAULT_TOLERANCE: f64 = 1e-14;

/// Launches flown side by side by [`Hodograph::flights`].
const BATCH: usize = 8;

/// A Halley step at most this fraction of the scale on which the integrands vary (0.5,
/// their growth like e^{2|s|}, or the distance to s*) is integrated by three Gauss nodes:
/// error about 3.6e-4·(h/L)⁶ of the step's own integral (Cauchy's estimate), below 1e-18
/// of the flight's.
const SHORT_STEP: f64 = 0.01;

/// Extra factor on the tolerance for the singularity criteria.
const SING_MARGIN: f64 = 1e-2;

/// Gauss-Legendre nodes and weights on [-1, 1] for n = LANES·(j + 1) (unused tail zero).
#[derive(Debug)]
struct Rule {
    x: [f64; MAX_NODES],
    w: [f64; MAX_NODES],
}

fn rules() -> &'static [Rule; RULES] {
    static TABLE: OnceLock<[Rule; RULES]> = OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|j| {
            let n = LANES * (j + 1);
            let mut rule = Rule {
                x: [0.0; MAX_NODES],
                w: [0.0; MAX_NODES],
            };
            for i in 0..n {
                // Newton on P_n from Tricomi's initial guess.
                let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                let mut dp = 1.0;
                for _ in 0..100 {
                    let (mut p0, mut p1) = (1.0, x);
                    for k in 2..=n {
                        let kf = k as f64;
                        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                        p0 = p1;
                        p1 = p2;
                    }
                    dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                    let dx = p1 / dp;
                    x -= dx;
                    if dx.abs() < 1e-17 {
                        break;
                    }
                }
                rule.x[i] = x;
                rule.w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
            }
            rule
        })
    })
}

/// The node-count thresholds for one tolerance, so that choosing a panel's rule is a few
/// comparisons (no logarithms per flight).
#[derive(Clone, Copy, Debug)]
struct Plan {
    /// Largest half-width h for which the growth of the integrands like e^{2|s|} keeps rule
    /// j within the tolerance: c_n (2h)^{2n+1} 4^n ≤ tol, c_n = (n!)^4/((2n+1)((2n)!)^3).
    grow_h: [f64; RULES],
    /// Smallest d/h for a real singularity d beyond a panel's end: the Bernstein ellipse
    /// ρ = x + sqrt(x² - 1), x = 1 + d/h, reaches tol^{-1/(2n)} at d/h = cosh(L/2n) - 1,
    /// L = -ln tol.
    real_ratio: [f64; RULES],
    /// Smallest d/h for a singularity d off the axis: ρ = r + sqrt(r² + 1), r = d/h,
    /// reaches tol^{-1/(2n)} at r = sinh(L/2n).
    off_ratio: [f64; RULES],
}

impl Plan {
    /// The plan for a tolerance in the range of `Param::HodographTolerance` (checked by
    /// [`Hodograph::with_tolerance`]).
    fn new(tolerance: f64) -> Self {
        let ln_tol = tolerance.ln();
        let ln_fact = |m: usize| (1..=m).map(|i| (i as f64).ln()).sum::<f64>();
        let mut plan = Plan {
            grow_h: [0.0; RULES],
            real_ratio: [0.0; RULES],
            off_ratio: [0.0; RULES],
        };
        for j in 0..RULES {
            let n = LANES * (j + 1);
            let nf = n as f64;
            let ln_c = 4.0 * ln_fact(n) - (2.0 * nf + 1.0).ln() - 3.0 * ln_fact(2 * n);
            let ln_2h = (ln_tol - ln_c - 2.0 * nf * std::f64::consts::LN_2) / (2.0 * nf + 1.0);
            plan.grow_h[j] = 0.5 * ln_2h.exp();
            // The ellipse estimate omits the singularity's strength, which near s* (where
            // the integrands blow up) costs up to two digits: aim 100× lower there.
            let q = -(ln_tol + SING_MARGIN.ln()) / (2.0 * nf);
            plan.real_ratio[j] = q.cosh() - 1.0;
            plan.off_ratio[j] = q.sinh();
        }
        plan
    }

    fn default_plan() -> &'static Plan {
        static PLAN: OnceLock<Plan> = OnceLock::new();
        PLAN.get_or_init(|| Plan::new(DEFAULT_TOLERANCE))
    }

    /// The smallest rule that brings a panel of half-width h to the tolerance, given the
    /// distance `real` of the real singularity beyond its right end and `off` of the pair
    /// off the axis; None if even MAX_NODES do not.
    #[inline(always)]
    fn rule_for(&self, h: f64, real: f64, off: f64) -> Option<usize> {
        (0..RULES).find(|&j| {
            h <= self.grow_h[j] && h * self.real_ratio[j] <= real && h * self.off_ratio[j] <= off
        })
    }

    /// The largest half-width that MAX_NODES nodes bring to the tolerance.
    #[inline(always)]
    fn max_half_width(&self, real: f64, off: f64) -> f64 {
        let j = RULES - 1;
        (real / self.real_ratio[j])
            .min(off / self.off_ratio[j])
            .min(self.grow_h[j])
    }
}

/// The integrals of (u cosh s, u² cosh s, u² sinh s cosh s) over an interval: g·t, g·x
/// and g·y.
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    t: f64,
    x: f64,
    y: f64,
}

impl Sums {
    #[inline(always)]
    fn add(&mut self, o: Sums) {
        self.t += o.t;
        self.x += o.x;
        self.y += o.y;
    }
}

/// What the integrands of one launch need: w(s) = a + k (F(s_θ) - F(s)).
#[derive(Clone, Copy, Debug)]
struct Consts {
    /// b/g, s²/m².
    k: f64,
    /// 1/u0x², s²/m².
    a: f64,
    /// F(s_θ).
    f_theta: f64,
    /// s_θ = asinh(tan θ).
    s_theta: f64,
    /// tan θ = sinh s_θ.
    tan_t: f64,
    /// sec θ = cosh s_θ.
    sec_t: f64,
    /// Whether F(s_θ) - F(s) is taken in the form without cancellation near the launch
    /// (see [`w_of`]): when k·abs(F(s_θ)) exceeds [`PRECISE_RATIO`]·a.
    precise: bool,
}

/// The drag share k·abs(F(s_θ))/a above which F(s_θ) - F(s) is computed without its
/// cancellation near the launch. Below it, the plain difference costs w at most
/// PRECISE_RATIO·ε relative, and the cheaper form is kept.
const PRECISE_RATIO: f64 = 0.125;

/// |s_θ - s| below which the form without cancellation is used (with `precise`): the
/// range of [`lanes::sinh_small_one`]. Beyond it F(s_θ) - F(s) ≥ about F(s_θ)/2, and
/// the plain difference loses at most a factor 2.
const NEAR_LAUNCH: f64 = 0.34;

/// w(s) = a + k (F(s_θ) - F(s)) = 1/u², from sinh s, cosh s and d = s_θ - s.
///
/// With strong drag k·F(s_θ) ≫ a, and near the launch F(s_θ) - F(s) cancels: the plain
/// difference then costs w a relative error ε k F(s_θ)/w, up to ε q² (q² = b u0²/g).
/// There (`PRECISE` and the lane's `precise`, abs(d) < [`NEAR_LAUNCH`]) the difference is
/// sinh(d)·cosh(s_θ + s) + d, every term without cancellation (cosh(s_θ + s) = sec θ
/// cosh s + tan θ sinh s, s and s_θ of one sign or both small). `PRECISE = false`
/// computes the plain difference only: the same bits for lanes without `precise`.
#[inline(always)]
fn w_of<const PRECISE: bool>(c: &Consts, s: f64, d: f64, sh: f64, ch: f64) -> f64 {
    let direct = c.f_theta - (sh * ch + s);
    let diff = if PRECISE {
        let near = lanes::sinh_small_one(d) * (c.sec_t * ch + c.tan_t * sh) + d;
        if c.precise && d.abs() < NEAR_LAUNCH {
            near
        } else {
            direct
        }
    } else {
        direct
    };
    c.a + c.k * diff
}

/// One launch under quadratic drag, prepared for quadrature in s.
#[derive(Clone, Copy, Debug)]
struct Integrand {
    /// The integrands' constants.
    c: Consts,
    /// s* (or a lower bound of it): the real zero of w beyond s_θ.
    s_star: f64,
    /// Re s of the zeros of w near Im s = ±π/2.
    sigma: f64,
}

/// Values at one s: the three integrands, the y-integrand's derivative, and what the
/// landing state needs.
#[derive(Clone, Copy, Debug)]
struct Point {
    ft: f64,
    fx: f64,
    fy: f64,
    dfy: f64,
    sh: f64,
    ch: f64,
    inv_w: f64,
}

/// The three integrands (u cosh s, u² cosh s, u² sinh s cosh s) at the node of abscissa
/// x of a panel with midpoint `mid` and half-width `half`, `dmid` = s_θ - mid.
///
/// A lane with `precise` (and `PRECISE`) places the node by its distance from the launch,
/// d = dmid - half·x, s = s_θ - d: under strong drag the integrands of x and y reach
/// u0² cosh θ at the launch, and a node (or a panel's end) misplaced by an ulp of s_θ
/// would move x by u0² cosh θ·ulp(s_θ)/g, relative q²·ε/(s* - s_θ). Otherwise
/// s = mid + half·x.
#[inline(always)]
fn node_values<const PRECISE: bool>(
    c: &Consts,
    mid: f64,
    half: f64,
    x: f64,
    dmid: f64,
) -> (f64, f64, f64) {
    let plain = mid + half * x;
    let (s, d) = if PRECISE && c.precise {
        let d = dmid - half * x;
        (c.s_theta - d, d)
    } else {
        (plain, c.s_theta - plain)
    };
    let (sh, ch) = lanes::sinh_cosh_one(s);
    let w = w_of::<PRECISE>(c, s, d, sh, ch);
    // u = 1/√w as (1/w)·√w: the division and the square root both start from w (in
    // parallel, not one after the other), and u cosh s = fx·√w costs no extra product.
    let inv_w = 1.0 / w;
    let fx = inv_w * ch;
    (fx * w.sqrt(), fx, fx * sh)
}

/// The values at one s, with what the landing search needs.
#[inline(always)]
fn point_of<const PRECISE: bool>(c: &Consts, s: f64) -> Point {
    let (sh, ch) = lanes::sinh_cosh_one(s);
    let w = w_of::<PRECISE>(c, s, c.s_theta - s, sh, ch);
    let inv_w = 1.0 / w;
    let fx = inv_w * ch;
    let fy = fx * sh;
    let dfy = (ch * ch + sh * sh) * inv_w + 2.0 * c.k * sh * ch * ch * ch * inv_w * inv_w;
    Point {
        ft: fx * w.sqrt(),
        fx,
        fy,
        dfy,
        sh,
        ch,
        inv_w,
    }
}

impl Integrand {
    /// Σ weight·integrand over one panel, LANES nodes at a time (vectorized).
    /// `dmid` = s_θ - mid, computed from the distances of the panel's ends to s_θ.
    #[inline(always)]
    fn panel(&self, rule: &Rule, n: usize, mid: f64, half: f64, dmid: f64) -> Sums {
        if self.c.precise {
            self.panel_with::<true>(rule, n, mid, half, dmid)
        } else {
            self.panel_with::<false>(rule, n, mid, half, dmid)
        }
    }

    #[inline(always)]
    fn panel_with<const PRECISE: bool>(
        &self,
        rule: &Rule,
        n: usize,
        mid: f64,
        half: f64,
        dmid: f64,
    ) -> Sums {
        // Values first, in a plain loop the loop vectorizer widens to the full register
        // (four lanes with AVX2); then the weighted sums in LANES fixed partial sums
        // (a strict-IEEE reduction the compiler may not reorder itself).
        let mut vt = [0.0; MAX_NODES];
        let mut vx = [0.0; MAX_NODES];
        let mut vy = [0.0; MAX_NODES];
        let n = n.min(MAX_NODES);
        for i in 0..n {
            (vt[i], vx[i], vy[i]) = node_values::<PRECISE>(&self.c, mid, half, rule.x[i], dmid);
        }
        let mut at: Lanes = [0.0; LANES];
        let mut ax: Lanes = [0.0; LANES];
        let mut ay: Lanes = [0.0; LANES];
        for c in 0..n / LANES {
            for l in 0..LANES {
                let i = c * LANES + l;
                at[l] += rule.w[i] * vt[i];
                ax[l] += rule.w[i] * vx[i];
                ay[l] += rule.w[i] * vy[i];
            }
        }
        let sum = |v: Lanes| (v[0] + v[1]) + (v[2] + v[3]);
        Sums {
            t: half * sum(at),
            x: half * sum(ax),
            y: half * sum(ay),
        }
    }

    /// The distance from [lo, ..] to the singularities near Im s = ±π/2.
    #[inline(always)]
    fn off_distance(&self, lo: f64) -> f64 {
        let re = (lo - self.sigma).max(0.0);
        (re * re + std::f64::consts::FRAC_PI_2 * std::f64::consts::FRAC_PI_2).sqrt()
    }

    /// The cheapest (panels m ≤ 3, rule j) that brings ∫_lo^hi to the tolerance in equal
    /// panels, if any.
    #[inline(always)]
    fn choose(&self, plan: &Plan, lo: f64, hi: f64) -> Option<(usize, usize)> {
        let len = hi - lo;
        let off = self.off_distance(lo);
        let real = (self.s_star - hi).max(1e-300);
        let mut best: Option<(usize, usize)> = None; // (panels, rule)
        for m in 1..=3usize {
            let h = 0.5 * len / m as f64;
            // The rightmost panel is nearest s*; the leftmost nearest the off-axis pair.
            if let Some(j) = plan.rule_for(h, real, off) {
                if best.is_none_or(|(bm, bj)| m * (j + 1) < bm * (bj + 1)) {
                    best = Some((m, j));
                }
            }
        }
        best
    }

    /// ∫_lo^hi: in m ≤ 3 equal panels when that meets the tolerance (the cheapest such m),
    /// otherwise in panels shrinking geometrically toward s*.
    #[inline(always)]
    fn integrate(&self, plan: &Plan, lo: f64, hi: f64) -> Sums {
        let rules = rules();
        let len = hi - lo;
        let off = self.off_distance(lo);
        let mut out = Sums::default();
        if let Some((m, j)) = self.choose(plan, lo, hi) {
            let n = LANES * (j + 1);
            let width = len / m as f64;
            let d_hi = self.c.s_theta - hi;
            for p in 0..m {
                let mid = lo + (p as f64 + 0.5) * width;
                let dmid = d_hi + ((m - p) as f64 - 0.5) * width;
                out.add(self.panel(&rules[j], n, mid, 0.5 * width, dmid));
            }
            return out;
        }
        let mut right = hi;
        let mut guard = 0;
        while right > lo {
            let real = (self.s_star - right).max(1e-300);
            let h_cap = plan.max_half_width(real, off);
            let width = (2.0 * h_cap).min(right - lo);
            let left = if guard >= 400 { lo } else { right - width };
            let half = 0.5 * (right - left);
            let j = plan.rule_for(half, real, off).unwrap_or(RULES - 1);
            let dmid = (self.c.s_theta - right) + half;
            out.add(self.panel(&rules[j], LANES * (j + 1), 0.5 * (left + right), half, dmid));
            right = left;
            guard += 1;
        }
        out
    }
}

/// The hodograph quadrature's accuracy settings: [`Hodograph::default`] (tolerance
/// 1e-14) or [`Hodograph::with_tolerance`], which rejects a tolerance outside
/// [1e-16, 1e-6] with an error naming it.
///
/// ```
/// use cascade::flight::Hodograph;
/// let h = Hodograph::default();
/// assert_eq!(h.tolerance(), 1e-14);
/// let loose = Hodograph::default().with_tolerance(1e-8)?;
/// // A 6 m/s throw at 50° with b = 0.0078 1/m: the two tolerances agree to ~1e-8.
/// let (vx, vy) = (6.0 * 50f64.to_radians().cos(), 6.0 * 50f64.to_radians().sin());
/// let (a, b) = (h.flight(9.80665, 0.0078, vx, vy), loose.flight(9.80665, 0.0078, vx, vy));
/// assert!((a.flight_time_s / b.flight_time_s - 1.0).abs() < 1e-7);
/// assert!(Hodograph::default().with_tolerance(1e-3).is_err());
/// # Ok::<(), cascade::flight::FlightError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hodograph {
    tolerance: f64,
}

impl Default for Hodograph {
    fn default() -> Self {
        Self {
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

impl Hodograph {
    /// The same quadrature with target relative error `tolerance` for each integral
    /// (dimensionless). Valid range: [1e-16, 1e-6]; outside it (or NaN) an error names the
    /// value. Default 1e-14: the flight quantities then agree with high-precision
    /// references to about 1e-13 relative.
    /// Tighter than 1e-16 is below the rounding of the sums, looser than 1e-6 beyond
    /// what the panel rules are made for ([`Param::HodographTolerance`]).
    pub fn with_tolerance(self, tolerance: f64) -> Result<Self, FlightError> {
        Ok(Self {
            tolerance: Param::HodographTolerance.check(tolerance)?,
        })
    }

    /// The target relative error of each integral.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The flight of a launch with horizontal velocity `vx` > 0 and vertical `vy` > 0
    /// (m/s), gravity g (m/s²) and quadratic drag rate b ≥ 0 (1/m).
    pub fn flight(&self, g: f64, b: f64, vx: f64, vy: f64) -> Flight {
        let mut local = None;
        let plan = self.plan(&mut local);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `flight_avx2` only enables AVX2, which the CPU was just found to
            // support; it runs the same IEEE operations (no FMA contraction), so its
            // results are bit-identical to the portable path.
            #[allow(unsafe_code)]
            return unsafe { flight_avx2(plan, g, b, vx, vy) };
        }
        flight_with(plan, g, b, vx, vy)
    }

    /// The panel plan of this tolerance: the shared default one, or one made into
    /// `local`.
    #[inline(always)]
    fn plan<'a>(&self, local: &'a mut Option<Plan>) -> &'a Plan {
        if self.tolerance == DEFAULT_TOLERANCE {
            Plan::default_plan()
        } else {
            local.insert(Plan::new(self.tolerance))
        }
    }

    /// Whether the quadrature keeps its accuracy for a launch (vx, vy) under gravity g and
    /// drag rate b: q² = b u0²/g up to 1e6, launch angles from 0.01° (|vy|/u0 ≥ 1.7e-4),
    /// and a downward launch no faster than √10 times the terminal speed (q² ≤ 10).
    /// Beyond, the terms of the quadrature cancel (the landing sits ever closer to the
    /// real singularity, or the whole flight to s = 0; a fast downward launch starts a
    /// hair from the singularity s* > s_θ and decelerates across it: 1.5e-4 relative in
    /// the distance at 1e4 m/s and b = 0.0078, `tests/hodograph_catch.rs`), and the model
    /// integrates instead.
    pub fn applies(g: f64, b: f64, vx: f64, vy: f64) -> bool {
        let u2 = vx * vx + vy * vy;
        b * u2 <= 1e6 * g && vy * vy >= 3e-8 * u2 && (vy >= 0.0 || b * u2 <= 10.0 * g)
    }

    /// The flight of a launch with horizontal velocity `vx` > 0 and vertical `vy` of any
    /// sign (m/s) to the catch height `catch_height_m` relative to the release (m, any
    /// sign): the first time the ball is at that height while descending (see
    /// [`crate::flight::Catch`]; no updraft here). Gravity g (m/s²), drag rate b ≥ 0 (1/m).
    ///
    /// The apex fields are `Some` only for an upward launch (vy > 0); the landing velocity
    /// is (u, u tan φ_L), u the horizontal speed at the catch. A catch at release height
    /// of an upward launch gives exactly the numbers of [`Hodograph::flight`] (flight
    /// time, apex, distance = range; the landing velocity to rounding).
    ///
    /// Errors: [`FlightError::CatchUnreachable`] for a catch height at or above the apex,
    /// or not below the release for a level or downward launch; a parameter error naming
    /// a non-finite velocity or a catch height outside [`Param::CatchHeight`]'s range;
    /// [`FlightError::Unsupported`] for vx = 0 (the vertical closed form is the model's).
    ///
    /// ```
    /// use cascade::flight::{FlightError, Hodograph};
    /// let h = Hodograph::default();
    /// // a 6 m/s throw at 60° with b = 0.0078 1/m, caught 0.3 m below the release
    /// let (vx, vy) = (3.0, 27f64.sqrt());
    /// let f = h.flight_to(9.80665, 0.0078, vx, vy, -0.3)?;
    /// let top = h.flight(9.80665, 0.0078, vx, vy);
    /// assert!(f.flight_time_s > top.flight_time_s && f.landing_vy_m_s < 0.0);
    /// // above the apex: an error that says so
    /// let e = h.flight_to(9.80665, 0.0078, vx, vy, 2.0).unwrap_err();
    /// assert!(matches!(e, FlightError::CatchUnreachable { apex_height_m: Some(_), .. }));
    /// # Ok::<(), FlightError>(())
    /// ```
    pub fn flight_to(
        &self,
        g: f64,
        b: f64,
        vx: f64,
        vy: f64,
        catch_height_m: f64,
    ) -> Result<PlanarFlight, FlightError> {
        let mut local = None;
        let plan = self.plan(&mut local);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `flight_to_avx2` only enables AVX2, which the CPU was just found to
            // support; same IEEE operations as the portable path (see `flight`).
            #[allow(unsafe_code)]
            return unsafe { flight_to_avx2(plan, g, b, vx, vy, catch_height_m) };
        }
        flight_to_with(plan, g, b, vx, vy, catch_height_m)
    }

    /// The flights of many launches `(vx, vy, catch height)` (as [`Hodograph::flight_to`],
    /// each launch with its own catch height) into `out`, eight in lockstep; results are
    /// bit-identical to [`Hodograph::flight_to`]. Fills the first min(launches.len(),
    /// out.len()) entries; any length works.
    pub fn flights_to(
        &self,
        g: f64,
        b: f64,
        launches: &[(f64, f64, f64)],
        out: &mut [Result<PlanarFlight, FlightError>],
    ) {
        let mut local = None;
        let plan = self.plan(&mut local);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: as in `flights`: AVX-512F was just found, same IEEE operations.
            #[allow(unsafe_code)]
            unsafe {
                flights_to_avx512(plan, g, b, launches, out)
            };
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: as in `flights`: AVX2 was just found, same IEEE operations.
            #[allow(unsafe_code)]
            unsafe {
                flights_to_avx2(plan, g, b, launches, out)
            };
            return;
        }
        flights_to_slice(plan, g, b, launches, out);
    }

    /// The flights of many launches `(vx, vy)` (as [`Hodograph::flight`]) into `out`,
    /// eight in lockstep, which is faster per flight; results are bit-identical to
    /// [`Hodograph::flight`]. Fills the first min(launches.len(), out.len()) entries; any
    /// length works. Every launch needs vx > 0 and vy > 0 (a vertical throw, vx = 0, is
    /// the caller's: see `QuadraticDrag::flight`).
    pub fn flights(&self, g: f64, b: f64, launches: &[(f64, f64)], out: &mut [Flight]) {
        let mut local = None;
        let plan = self.plan(&mut local);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: `flights_avx512` only enables AVX-512F (and the AVX2 it implies),
            // which the CPU was just found to support; Rust never contracts a·b + c into
            // FMA, so it runs the same IEEE operations as the portable path.
            #[allow(unsafe_code)]
            unsafe {
                flights_avx512(plan, g, b, launches, out)
            };
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `flights_avx2` only enables AVX2, which the CPU was just found to
            // support (same IEEE operations as the portable path).
            #[allow(unsafe_code)]
            unsafe {
                flights_avx2(plan, g, b, launches, out)
            };
            return;
        }
        flights_slice(plan, g, b, launches, out);
    }
}

/// [`flights_slice`] compiled for AVX-512: the lockstep loops then run eight lanes per
/// instruction.
///
/// # Safety
/// The CPU must support AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[allow(unsafe_code)]
unsafe fn flights_avx512(plan: &Plan, g: f64, b: f64, v: &[(f64, f64)], out: &mut [Flight]) {
    flights_slice(plan, g, b, v, out)
}

/// [`flights_slice`] compiled for AVX2.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(unsafe_code)]
unsafe fn flights_avx2(plan: &Plan, g: f64, b: f64, v: &[(f64, f64)], out: &mut [Flight]) {
    flights_slice(plan, g, b, v, out)
}

/// [`flights_to_slice`] compiled for AVX-512.
///
/// # Safety
/// The CPU must support AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[allow(unsafe_code)]
unsafe fn flights_to_avx512(
    plan: &Plan,
    g: f64,
    b: f64,
    v: &[(f64, f64, f64)],
    out: &mut [Result<PlanarFlight, FlightError>],
) {
    flights_to_slice(plan, g, b, v, out)
}

/// [`flights_to_slice`] compiled for AVX2.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(unsafe_code)]
unsafe fn flights_to_avx2(
    plan: &Plan,
    g: f64,
    b: f64,
    v: &[(f64, f64, f64)],
    out: &mut [Result<PlanarFlight, FlightError>],
) {
    flights_to_slice(plan, g, b, v, out)
}

/// [`flight_to_with`] compiled for AVX2.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(unsafe_code)]
unsafe fn flight_to_avx2(
    plan: &Plan,
    g: f64,
    b: f64,
    vx: f64,
    vy: f64,
    h: f64,
) -> Result<PlanarFlight, FlightError> {
    flight_to_with(plan, g, b, vx, vy, h)
}

/// [`flight_with`] compiled for AVX2: the lane loops then run four nodes per instruction.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(unsafe_code)]
unsafe fn flight_avx2(plan: &Plan, g: f64, b: f64, vx: f64, vy: f64) -> Flight {
    flight_with(plan, g, b, vx, vy)
}

/// Launches flown in lockstep, structure-of-arrays: every phase runs over the lanes in
/// plain loops the compiler vectorizes (8 lanes: one AVX-512 or two AVX2 registers).
///
/// Each lane performs exactly the operations of a lone flight (the panels and node counts
/// are chosen per lane; lanes that need fewer nodes or panels than their neighbours add
/// zero weights or have the extra panels discarded), so the results are bit-identical to
/// [`Hodograph::flight`].
struct Batch<const N: usize> {
    k: [f64; N],
    a: [f64; N],
    f_theta: [f64; N],
    s_star: [f64; N],
    sigma: [f64; N],
    s_theta: [f64; N],
    /// The top of the descent, min(0, s_θ): the apex, or the launch when it is level
    /// or downward.
    top: [f64; N],
    tan_t: [f64; N],
    sec_t: [f64; N],
    precise: [bool; N],
}

/// The three integrals of N lanes.
#[derive(Clone, Copy)]
struct SumsN<const N: usize> {
    t: [f64; N],
    x: [f64; N],
    y: [f64; N],
}

impl<const N: usize> SumsN<N> {
    fn zero() -> Self {
        Self {
            t: [0.0; N],
            x: [0.0; N],
            y: [0.0; N],
        }
    }

    #[inline(always)]
    fn set(&mut self, l: usize, s: Sums) {
        self.t[l] = s.t;
        self.x[l] = s.x;
        self.y[l] = s.y;
    }
}

/// Per-lane Gauss nodes and weights, chunk-major (`xs[c][q][l]` is node c·LANES + q of
/// lane l's rule; zero weight past a lane's own count). Kept across the integrals of a
/// batch: rows are refilled only when the lanes' rules change, and never zeroed (rows past
/// those filled are not read).
struct Nodes<const N: usize> {
    xs: [[[f64; N]; LANES]; RULES],
    ws: [[[f64; N]; LANES]; RULES],
    /// The rule of each lane in the rows filled.
    j: [usize; N],
    /// Chunks (of LANES rows) filled for `j`.
    chunks: usize,
}

impl<const N: usize> Nodes<N> {
    fn new() -> Self {
        Self {
            xs: [[[0.0; N]; LANES]; RULES],
            ws: [[[0.0; N]; LANES]; RULES],
            j: [0; N],
            chunks: 0,
        }
    }

    /// Makes the first `chunks` chunks hold rule j[l] on lane l.
    #[inline(always)]
    fn fill(&mut self, j: &[usize; N], chunks: usize) {
        if *j == self.j && chunks <= self.chunks {
            return;
        }
        let rules = rules();
        for l in 0..N {
            let r = &rules[j[l]];
            for c in 0..chunks {
                for q in 0..LANES {
                    self.xs[c][q][l] = r.x[c * LANES + q];
                    self.ws[c][q][l] = r.w[c * LANES + q];
                }
            }
        }
        self.j = *j;
        self.chunks = chunks;
    }
}

/// The point values of N lanes (see [`Point`]).
#[derive(Clone, Copy)]
struct PointN<const N: usize> {
    ft: [f64; N],
    fx: [f64; N],
    fy: [f64; N],
    dfy: [f64; N],
    sh: [f64; N],
    ch: [f64; N],
    inv_w: [f64; N],
}

// Lane loops index several arrays by the same lane, the form the vectorizer wants.
#[allow(clippy::needless_range_loop)]
impl<const N: usize> Batch<N> {
    #[inline(always)]
    fn lane(&self, l: usize) -> Integrand {
        Integrand {
            c: self.consts(l),
            s_star: self.s_star[l],
            sigma: self.sigma[l],
        }
    }

    #[inline(always)]
    fn consts(&self, l: usize) -> Consts {
        Consts {
            k: self.k[l],
            a: self.a[l],
            f_theta: self.f_theta[l],
            s_theta: self.s_theta[l],
            tan_t: self.tan_t[l],
            sec_t: self.sec_t[l],
            precise: self.precise[l],
        }
    }

    /// The integrands, s_θ, the top of the descent and the first guess of the catch of
    /// every lane, for launches (vx, vy) caught at heights h.
    #[inline(always)]
    fn prepare(g: f64, b: f64, vx: &[f64; N], vy: &[f64; N], h: &[f64; N]) -> (Self, [f64; N]) {
        let k = b / g;
        let mut bt = Batch {
            k: [k; N],
            a: [0.0; N],
            f_theta: [0.0; N],
            s_star: [f64::INFINITY; N],
            sigma: [f64::NEG_INFINITY; N],
            s_theta: [0.0; N],
            top: [0.0; N],
            tan_t: [0.0; N],
            sec_t: [0.0; N],
            precise: [false; N],
        };
        let mut s_l = [0.0; N];
        let mut c_all = [0.0; N];
        let mut sec_all = [0.0; N];
        let mut s_up_all = [0.0; N];
        let mut newton = [false; N];
        for l in 0..N {
            let (vx, vy, h) = (vx[l], vy[l], h[l]);
            let tan_t = vy / vx;
            let sec_t = (vy * vy + vx * vx).sqrt() / vx;
            // asinh(tan θ) without the loss of ln(tan θ + sec θ) at low angles
            let s_theta = lanes::asinh_one(tan_t, sec_t);
            let f_theta = tan_t * sec_t + s_theta;
            let a = 1.0 / (vx * vx);
            // The zeros of w: F(s) = C, C = F(s_θ) + a/k, F(s) = sinh(2s)/2 + s (odd).
            // For C ≥ 0 a pair sits near Im s = ±π/2 at Re s ≈ -asinh(2C)/2 ≈ -ln(4C +
            // 1)/2; the real one s* > s_θ obeys (e^{2s} - 1)/4 ≤ F(s) ≤ e^{2s}/4 + s for
            // s ≥ 0, so s_lo = ln(4(C - s_up))/2 ≤ s* ≤ s_up = ln(4C + 1)/2, a bracket of
            // width ≈ (4 s_up + 1)/(8C): the lower end is all the panel choice needs.
            // C < 0 (a downward launch faster than the terminal speed): the mirror image,
            // s* ∈ (s_θ, 0) and the pair at Re s > 0, right of every panel (distance
            // ≥ π/2). (k = 0: C = ∞, both infinite.)
            let c = f_theta + a / k;
            let ac = c.abs();
            let s_up = 0.5 * lanes::ln_one(4.0 * ac + 1.0);
            let fast = ac > 2.0 * s_up + 1.0;
            let s_lo = 0.5 * lanes::ln_one(4.0 * (ac - s_up));
            let drag = k > 0.0;
            let below = c < 0.0;
            bt.sigma[l] = if !drag {
                f64::NEG_INFINITY
            } else if below {
                f64::INFINITY
            } else {
                -s_up
            };
            bt.s_star[l] = if drag {
                s_lo.max(s_theta + 1e-12)
            } else {
                f64::INFINITY
            };
            newton[l] = drag && (below || !fast);
            c_all[l] = c;
            sec_all[l] = sec_t;
            s_up_all[l] = s_up;
            bt.a[l] = a;
            bt.f_theta[l] = f_theta;
            bt.s_theta[l] = s_theta;
            let top = s_theta.min(0.0);
            bt.top[l] = top;
            bt.tan_t[l] = tan_t;
            bt.sec_t[l] = sec_t;
            bt.precise[l] = k * f_theta.abs() > PRECISE_RATIO * a;

            // The catch: G(s) = g·y(s) = ∫_s^{s_θ} fy ds' = g h, G increasing in s below
            // top = min(0, s_θ). First guess: first order in drag. Without drag
            // sinh² s0 = tan²θ - 2gh/vx² (the ideal catch, s0 < 0); with it
            // G(s0 - δ) = g h for δ = (k/a) J/(sinh s0 cosh s0) with J = ∫_{s0}^S
            // sinh cosh (F(S) - F) ds = F(S)·a g h - P(S) + P(s0), S = s_θ,
            // P(s) = ∫_0^s sinh cosh F ds' = sinh 4s/32 - s/8 + s cosh 2s/4 - sinh 2s/8
            // (odd; series 2s³/3 + 2s⁵/5 for small s). For h = 0: s0 = -S and J = -2P(S).
            let e = vy * vy - 2.0 * g * h;
            let e = e.max(0.0);
            let tan0 = e.sqrt() / vx;
            let sec0 = (e + vx * vx).sqrt() / vx;
            let s0 = lanes::asinh_one(tan0, sec0);
            let p_of = |s: f64, tan: f64, sec: f64| {
                let s_abs = s.abs();
                let s2 = s * s;
                let p_small = s * s2 * (2.0 / 3.0 + 0.4 * s2);
                let sinh2 = 2.0 * tan * sec;
                let cosh2 = tan * tan + sec * sec;
                let p_big = sinh2 * cosh2 / 16.0 - s / 8.0 + s * cosh2 / 4.0 - sinh2 / 8.0;
                if s_abs < 0.1 {
                    p_small
                } else {
                    p_big
                }
            };
            let p_theta = p_of(s_theta, tan_t, sec_t);
            let p0 = p_of(s0, tan0, sec0);
            // (the h term only where h ≠ 0: F(S)·a could overflow to ∞, and ∞·0 is NaN)
            let fagh = if h == 0.0 { 0.0 } else { f_theta * a * g * h };
            let j = 0.5 * (p_theta + p0) - 0.5 * fagh;
            let delta = (2.0 * (k / a) * j / (tan0 * sec0)).min(1.0 + s0);
            let guess = -s0 - if delta.is_finite() { delta } else { 0.0 };
            // strictly below the top (G' = -fy vanishes at the apex)
            s_l[l] = if guess < top {
                guess
            } else {
                top - 1e-3 * (1.0 + top.abs())
            };
        }
        for l in 0..N {
            if newton[l] {
                bt.s_star[l] = s_star_bound(
                    bt.k[l],
                    bt.a[l],
                    bt.s_theta[l],
                    sec_all[l],
                    c_all[l],
                    s_up_all[l],
                );
            }
        }
        (bt, s_l)
    }

    /// The integrand values at s on every lane.
    #[inline(always)]
    fn point(&self, s: &[f64; N]) -> PointN<N> {
        // as in `integrate`: the form without cancellation only when a lane needs it
        if self.precise.iter().any(|&p| p) {
            self.point_with::<true>(s)
        } else {
            self.point_with::<false>(s)
        }
    }

    #[inline(always)]
    fn point_with<const PRECISE: bool>(&self, s: &[f64; N]) -> PointN<N> {
        let mut p = PointN {
            ft: [0.0; N],
            fx: [0.0; N],
            fy: [0.0; N],
            dfy: [0.0; N],
            sh: [0.0; N],
            ch: [0.0; N],
            inv_w: [0.0; N],
        };
        for l in 0..N {
            let q = point_of::<PRECISE>(&self.consts(l), s[l]);
            p.ft[l] = q.ft;
            p.fx[l] = q.fx;
            p.fy[l] = q.fy;
            p.dfy[l] = q.dfy;
            p.sh[l] = q.sh;
            p.ch[l] = q.ch;
            p.inv_w[l] = q.inv_w;
        }
        p
    }

    /// ∫_lo^hi on every lane by the three-node Gauss rule (error h⁷ f⁽⁶⁾/2016000): for
    /// the short Halley steps, within [`SHORT_STEP`] of the scale on which the
    /// integrands vary, where it is exact to rounding.
    #[inline(always)]
    fn three_nodes(&self, lo: &[f64; N], hi: &[f64; N]) -> SumsN<N> {
        if self.precise.iter().any(|&p| p) {
            self.three_nodes_with::<true>(lo, hi)
        } else {
            self.three_nodes_with::<false>(lo, hi)
        }
    }

    #[inline(always)]
    fn three_nodes_with<const PRECISE: bool>(&self, lo: &[f64; N], hi: &[f64; N]) -> SumsN<N> {
        // sqrt(3/5), and the weights 5/9 and 8/9
        const X: f64 = 0.774_596_669_241_483_4;
        let mut mid = [0.0; N];
        let mut half = [0.0; N];
        let mut dmid = [0.0; N];
        for l in 0..N {
            mid[l] = 0.5 * (lo[l] + hi[l]);
            half[l] = 0.5 * (hi[l] - lo[l]);
            dmid[l] = (self.s_theta[l] - hi[l]) + half[l];
        }
        let mut out = SumsN::zero();
        let (mut t, mut x, mut y) = ([0.0; N], [0.0; N], [0.0; N]);
        for (xi, wi) in [(-X, 5.0 / 9.0), (X, 5.0 / 9.0), (0.0, 8.0 / 9.0)] {
            self.add_node::<PRECISE>(
                &mid, &half, &dmid, &[xi; N], &[wi; N], &mut t, &mut x, &mut y,
            );
        }
        for l in 0..N {
            out.t[l] = half[l] * t[l];
            out.x[l] = half[l] * x[l];
            out.y[l] = half[l] * y[l];
        }
        out
    }

    /// Adds w·(the three integrands) at the nodes mid + half·x of every lane.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add_node<const PRECISE: bool>(
        &self,
        mid: &[f64; N],
        half: &[f64; N],
        dmid: &[f64; N],
        x: &[f64; N],
        w: &[f64; N],
        t: &mut [f64; N],
        xs: &mut [f64; N],
        ys: &mut [f64; N],
    ) {
        for l in 0..N {
            let v = node_values::<PRECISE>(&self.consts(l), mid[l], half[l], x[l], dmid[l]);
            t[l] += w[l] * v.0;
            xs[l] += w[l] * v.1;
            ys[l] += w[l] * v.2;
        }
    }

    /// ∫_lo^hi on every lane with `active` set (others: zero), as
    /// [`Integrand::integrate`] would do lane by lane.
    #[inline(always)]
    fn integrate(
        &self,
        plan: &Plan,
        nodes: &mut Nodes<N>,
        lo: &[f64; N],
        hi: &[f64; N],
        active: &[bool; N],
    ) -> SumsN<N> {
        // The form without cancellation only when some lane needs it: each lane selects
        // its own form, so its bits do not depend on its neighbours.
        if self.precise.iter().any(|&p| p) {
            self.integrate_with::<true>(plan, nodes, lo, hi, active)
        } else {
            self.integrate_with::<false>(plan, nodes, lo, hi, active)
        }
    }

    #[inline(always)]
    fn integrate_with<const PRECISE: bool>(
        &self,
        plan: &Plan,
        nodes: &mut Nodes<N>,
        lo: &[f64; N],
        hi: &[f64; N],
        active: &[bool; N],
    ) -> SumsN<N> {
        let mut out = SumsN::zero();
        let mut m = [0usize; N];
        let mut j = [0usize; N];
        for l in 0..N {
            if !active[l] {
                continue;
            }
            let f = self.lane(l);
            match f.choose(plan, lo[l], hi[l]) {
                Some((ml, jl)) if N > 1 => {
                    m[l] = ml;
                    j[l] = jl;
                }
                _ => out.set(l, f.integrate(plan, lo[l], hi[l])),
            }
        }
        let m_max = m.iter().copied().max().unwrap_or(0);
        if m_max == 0 {
            return out;
        }
        let j_max = j.iter().copied().max().unwrap_or(0);
        let chunks = j_max + 1;
        nodes.fill(&j, chunks);
        let mut width = [0.0; N];
        for l in 0..N {
            width[l] = (hi[l] - lo[l]) / m[l].max(1) as f64;
        }
        for p in 0..m_max {
            let mut mid = [0.0; N];
            let mut half = [0.0; N];
            let mut dmid = [0.0; N];
            for l in 0..N {
                mid[l] = lo[l] + (p as f64 + 0.5) * width[l];
                half[l] = 0.5 * width[l];
                // s_θ - mid from the top end (as `Integrand::integrate`); only the form
                // without cancellation reads it
                if PRECISE {
                    dmid[l] =
                        (self.s_theta[l] - hi[l]) + ((m[l] as f64 - p as f64) - 0.5) * width[l];
                }
            }
            // The LANES partial sums of each integral as separate locals (the loop over
            // them unrolled by hand), so that they stay in registers.
            let (mut t0, mut t1, mut t2, mut t3) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
            let (mut x0, mut x1, mut x2, mut x3) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
            let (mut y0, mut y1, mut y2, mut y3) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
            for (xc, wc) in nodes.xs[..chunks].iter().zip(&nodes.ws[..chunks]) {
                self.add_node::<PRECISE>(
                    &mid, &half, &dmid, &xc[0], &wc[0], &mut t0, &mut x0, &mut y0,
                );
                self.add_node::<PRECISE>(
                    &mid, &half, &dmid, &xc[1], &wc[1], &mut t1, &mut x1, &mut y1,
                );
                self.add_node::<PRECISE>(
                    &mid, &half, &dmid, &xc[2], &wc[2], &mut t2, &mut x2, &mut y2,
                );
                self.add_node::<PRECISE>(
                    &mid, &half, &dmid, &xc[3], &wc[3], &mut t3, &mut x3, &mut y3,
                );
            }
            let at = [t0, t1, t2, t3];
            let ax = [x0, x1, x2, x3];
            let ay = [y0, y1, y2, y3];
            for l in 0..N {
                let sum = |v: &[[f64; N]; LANES]| (v[0][l] + v[1][l]) + (v[2][l] + v[3][l]);
                let on = p < m[l];
                let (t, x, y) = (half[l] * sum(&at), half[l] * sum(&ax), half[l] * sum(&ay));
                out.t[l] = if on { out.t[l] + t } else { out.t[l] };
                out.x[l] = if on { out.x[l] + x } else { out.x[l] };
                out.y[l] = if on { out.y[l] + y } else { out.y[l] };
            }
        }
        out
    }
}

/// A lower bound of s* (the real zero of w beyond s_θ, F(s*) = C) when the bracket of
/// [`Batch::prepare`] is too wide: strong drag (C small), or C < 0.
///
/// C ≥ 0: s* ≥ 0, where F is increasing and convex: Newton is monotone from above, from
/// the smaller of two upper bounds (s_up, and the tangent at s_θ when s_θ ≥ 0, F convex
/// there too); 10% margin for the iterate still being above s*.
/// C < 0: s* ∈ (s_θ, 0), and r = -s* solves F(r) = -C (F odd) in the convex region: the
/// same Newton from above on r, from s_up(|C|) or the tangent at -s_θ, so that -r is a
/// lower bound of s* at every iterate; as is the tangent at s_θ (F concave below 0).
fn s_star_bound(k: f64, a: f64, s_theta: f64, sec_t: f64, c: f64, s_up: f64) -> f64 {
    let tangent = s_theta + (a / k) / (2.0 * sec_t * sec_t);
    let target = c.abs();
    let mut s = if c < 0.0 {
        s_up.min(-tangent)
    } else if s_theta >= 0.0 {
        tangent.min(s_up)
    } else {
        s_up
    };
    // the distance from s to the launch end of its problem
    let end = if c < 0.0 { -s_theta } else { s_theta };
    for _ in 0..6 {
        let (sh, ch) = lanes::sinh_cosh_one(s);
        let step = (sh * ch + s - target) / (2.0 * ch * ch);
        s -= step;
        if step.abs() < 1e-3 * (s - end).abs() {
            break;
        }
    }
    let bound = if c < 0.0 {
        (-s).max(tangent)
    } else {
        s_theta + 0.9 * (s - s_theta)
    };
    bound.max(s_theta + 1e-12)
}

/// What the lockstep flight leaves per lane: the integrals from the apex up to the launch
/// (`up`, zero for a level or downward launch) and from the catch up to the top
/// (`down`), the integrand values at the catch, and whether the catch is out of reach.
struct Raw<const N: usize> {
    up: SumsN<N>,
    down: SumsN<N>,
    p: PointN<N>,
    unreachable: [bool; N],
}

/// Flies N launches (vx > 0, vy any sign) to their catch heights h in lockstep (see
/// [`Batch`]): the first s_L < min(0, s_θ) with g·y(s_L) = g h, by Halley steps.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn flights_raw<const N: usize>(
    plan: &Plan,
    nodes: &mut Nodes<N>,
    g: f64,
    b: f64,
    vx: &[f64; N],
    vy: &[f64; N],
    h: &[f64; N],
) -> Raw<N> {
    let (bt, mut s_l) = Batch::<N>::prepare(g, b, vx, vy, h);
    let mut rising = [false; N];
    for l in 0..N {
        rising[l] = bt.s_theta[l] > 0.0;
    }
    // Launch to apex, only where the ball rises (it never visits [s_θ, 0] otherwise,
    // where s* may lie for a downward launch faster than the terminal speed).
    let up = bt.integrate(plan, nodes, &[0.0; N], &bt.s_theta, &rising);
    // G(s) = g·y(s) = up.y + ∫_s^top fy ds', increasing in s below the top; the target
    // g h must lie below G(top) = g·H (or 0 for a level or downward launch).
    let mut gh = [0.0; N];
    let mut unreachable = [false; N];
    let mut live = [false; N];
    for l in 0..N {
        gh[l] = g * h[l];
        let apex_m = up.y[l] / g;
        // NaN-safe: a NaN height or apex counts as unreachable.
        let reachable = h[l] < apex_m;
        unreachable[l] = !reachable;
        live[l] = !unreachable[l];
    }
    let mut down = bt.integrate(plan, nodes, &s_l, &bt.top, &live);
    let mut p = bt.point(&s_l);
    let mut gval = [0.0; N];
    for l in 0..N {
        gval[l] = up.y[l] + down.y[l] - gh[l];
    }
    let mut done = unreachable;
    for _ in 0..60 {
        // One safeguarded Halley step per unfinished lane, the integrals carried along.
        let mut s_new = [0.0; N];
        let mut last = [false; N];
        for l in 0..N {
            let d1 = -p.fy[l]; // dG/ds > 0
            let d2 = -p.dfy[l];
            let newton = -gval[l] / d1;
            let halley = d1 - 0.5 * gval[l] * d2 / d1;
            let hs = -gval[l] / halley;
            // keep Halley only when it agrees in sign and size with Newton
            let use_h = halley.is_finite()
                && halley != 0.0
                && hs * newton > 0.0
                && hs.abs() < 2.0 * newton.abs();
            let step = if use_h { hs } else { newton };
            if !step.is_finite() {
                done[l] = true;
            }
            // never step past the top (the apex, or a downward launch)
            let top = bt.top[l];
            let step = if s_l[l] + step >= top {
                0.5 * (top - s_l[l])
            } else {
                step
            };
            s_new[l] = s_l[l] + step;
            // Halley is cubic: after a step of 1e-6·|s_L| the relative error left is
            // ~1e-18 (relative to s_L, the scale on which G varies when the launch is flat).
            last[l] = step.abs() <= 1e-6 * s_new[l].abs();
        }
        let p_new = bt.point(&s_new);
        // ∫_{s_l}^{s_new}, subtracted: on so short a last step the trapezoid rule (error
        // step³ f''/12, below 1e-18 relative) from the two end values; on a short step
        // three Gauss nodes; else the panels of `integrate`.
        let mut lo = [0.0; N];
        let mut hi = [0.0; N];
        let mut gauss = [false; N];
        let mut short = [false; N];
        for l in 0..N {
            lo[l] = s_new[l].min(s_l[l]);
            hi[l] = s_new[l].max(s_l[l]);
            let busy = !done[l] && !last[l];
            let scale = SHORT_STEP * (bt.s_star[l] - hi[l]).min(0.5);
            short[l] = busy && hi[l] - lo[l] <= scale;
            gauss[l] = busy && !short[l];
        }
        let gs = if gauss.iter().any(|&x| x) {
            bt.integrate(plan, nodes, &lo, &hi, &gauss)
        } else {
            SumsN::zero()
        };
        let g3 = if short.iter().any(|&x| x) {
            bt.three_nodes(&lo, &hi)
        } else {
            SumsN::zero()
        };
        let mut all_done = true;
        for l in 0..N {
            let back = s_new[l] < s_l[l];
            let hw = 0.5 * (s_new[l] - s_l[l]);
            let (ct, cx, cy) = if last[l] {
                (
                    hw * (p.ft[l] + p_new.ft[l]),
                    hw * (p.fx[l] + p_new.fx[l]),
                    hw * (p.fy[l] + p_new.fy[l]),
                )
            } else {
                let gs = if short[l] { &g3 } else { &gs };
                if back {
                    (-gs.t[l], -gs.x[l], -gs.y[l])
                } else {
                    (gs.t[l], gs.x[l], gs.y[l])
                }
            };
            if !done[l] {
                down.t[l] -= ct;
                down.x[l] -= cx;
                down.y[l] -= cy;
                gval[l] = up.y[l] + down.y[l] - gh[l];
                s_l[l] = s_new[l];
                p.ft[l] = p_new.ft[l];
                p.fx[l] = p_new.fx[l];
                p.fy[l] = p_new.fy[l];
                p.dfy[l] = p_new.dfy[l];
                p.sh[l] = p_new.sh[l];
                p.ch[l] = p_new.ch[l];
                p.inv_w[l] = p_new.inv_w[l];
                done[l] = last[l];
            }
            all_done &= done[l];
        }
        if all_done {
            break;
        }
    }
    Raw {
        up,
        down,
        p,
        unreachable,
    }
}

/// Flies N launches back to release height, as [`Hodograph::flight`] reports them.
#[inline(always)]
fn flights_with<const N: usize>(
    plan: &Plan,
    nodes: &mut Nodes<N>,
    g: f64,
    b: f64,
    vx: &[f64; N],
    vy: &[f64; N],
) -> [Flight; N] {
    let r = flights_raw(plan, nodes, g, b, vx, vy, &[0.0; N]);
    // landing velocity: u = sqrt(1/w), speed = u cosh s, angle = atan(-sinh s); in plain
    // lane loops (vectorized) before the lanes become Flights
    let mut speed = [0.0; N];
    let mut angle = [0.0; N];
    let mut out = [[0.0; N]; 4];
    for l in 0..N {
        speed[l] = r.p.inv_w[l].sqrt() * r.p.ch[l];
        angle[l] = lanes::atan_one(-r.p.sh[l]);
        out[0][l] = (r.up.t[l] + r.down.t[l]) / g;
        out[1][l] = r.up.t[l] / g;
        out[2][l] = r.up.y[l] / g;
        out[3][l] = (r.up.x[l] + r.down.x[l]) / g;
    }
    std::array::from_fn(|l| Flight {
        flight_time_s: out[0][l],
        apex_time_s: out[1][l],
        apex_height_m: out[2][l],
        range_m: out[3][l],
        landing_speed_m_s: speed[l],
        landing_angle_rad: angle[l],
    })
}

/// Flies N launches to their catch heights into `out` (its first min(N, out.len())
/// lanes), as [`Hodograph::flight_to`] reports them; lanes marked `bad` failed their
/// checks (their inputs are a filler) and get the error of [`launch_error`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn flights_to_into<const N: usize>(
    plan: &Plan,
    nodes: &mut Nodes<N>,
    g: f64,
    b: f64,
    v: (&[f64; N], &[f64; N], &[f64; N]),
    bad: &[bool; N],
    given: &[(f64, f64, f64)],
    out: &mut [Result<PlanarFlight, FlightError>],
) {
    let (vx, vy, h) = v;
    let r = flights_raw(plan, nodes, g, b, vx, vy, h);
    let mut q = [[0.0; N]; 6];
    #[allow(clippy::needless_range_loop)] // lane l of six outputs from four inputs
    for l in 0..N {
        let u = r.p.inv_w[l].sqrt();
        q[0][l] = (r.up.t[l] + r.down.t[l]) / g;
        q[1][l] = r.up.t[l] / g;
        q[2][l] = r.up.y[l] / g;
        q[3][l] = (r.up.x[l] + r.down.x[l]) / g;
        q[4][l] = u;
        // u tan φ_L, tan φ = sinh s
        q[5][l] = u * r.p.sh[l];
    }
    for (l, o) in out.iter_mut().enumerate().take(N) {
        *o = if bad[l] {
            let (x, y, z) = given[l];
            Err(launch_error(x, y, z))
        } else if r.unreachable[l] {
            Err(FlightError::CatchUnreachable {
                catch_height_m: h[l],
                apex_height_m: (vy[l] > 0.0).then_some(q[2][l]),
                elevation_deg: vy[l].atan2(vx[l]).to_degrees(),
            })
        } else {
            let rising = vy[l] > 0.0;
            Ok(PlanarFlight {
                flight_time_s: q[0][l],
                apex_time_s: rising.then_some(q[1][l]),
                apex_height_m: rising.then_some(q[2][l]),
                distance_m: q[3][l],
                landing_vx_m_s: q[4][l],
                landing_vy_m_s: q[5][l],
            })
        };
    }
}

#[inline(always)]
fn flight_with(plan: &Plan, g: f64, b: f64, vx: f64, vy: f64) -> Flight {
    flights_with::<1>(plan, &mut Nodes::new(), g, b, &[vx], &[vy])[0]
}

/// Flies every launch of `v` into `out` (the shorter of the two), BATCH at a time; the
/// remainder is padded with copies of its last launch.
#[inline(always)]
fn flights_slice(plan: &Plan, g: f64, b: f64, v: &[(f64, f64)], out: &mut [Flight]) {
    let n = v.len().min(out.len());
    let (v, out) = (&v[..n], &mut out[..n]);
    let mut nodes = Nodes::new();
    for (vi, oi) in v.chunks(BATCH).zip(out.chunks_mut(BATCH)) {
        let pad = vi[vi.len() - 1];
        let vx: [f64; BATCH] = std::array::from_fn(|l| vi.get(l).unwrap_or(&pad).0);
        let vy: [f64; BATCH] = std::array::from_fn(|l| vi.get(l).unwrap_or(&pad).1);
        let f = flights_with::<BATCH>(plan, &mut nodes, g, b, &vx, &vy);
        oi.copy_from_slice(&f[..oi.len()]);
    }
}

/// The checks of one launch to a catch height: vx > 0 and finite, vy finite, h in
/// [`Param::CatchHeight`]'s range; a level or downward launch needs h < 0.
#[inline(always)]
fn check_launch_to(vx: f64, vy: f64, h: f64) -> Result<(), FlightError> {
    // the common case in a few comparisons, the errors below
    const CATCH: crate::param::Range = Param::CatchHeight.range();
    if vx > 0.0
        && vx < f64::INFINITY
        && vy.is_finite()
        && CATCH.contains(h)
        && (vy > 0.0 || h < 0.0)
    {
        return Ok(());
    }
    Err(launch_error(vx, vy, h))
}

/// Why a launch fails [`check_launch_to`] (only called when it does).
#[cold]
fn launch_error(vx: f64, vy: f64, h: f64) -> FlightError {
    if let Err(e) = Param::HorizontalVelocity.check(vx) {
        return e.into();
    }
    if vx == 0.0 {
        return FlightError::Unsupported {
            model: "quadratic",
            what: "a vertical launch (vx = 0) by the hodograph (its closed form is the model's)",
        };
    }
    if let Err(e) = Param::Elevation.check(if vy.is_finite() { 0.0 } else { f64::NAN }) {
        return e.into();
    }
    if let Err(e) = Param::CatchHeight.check(h) {
        return e.into();
    }
    // what is left: a level or downward launch with h ≥ 0
    FlightError::CatchUnreachable {
        catch_height_m: h,
        apex_height_m: None,
        elevation_deg: vy.atan2(vx).to_degrees(),
    }
}

/// A stand-in for a launch that failed its checks, so that its lane flies something
/// harmless in lockstep (its result is discarded).
const FILLER: (f64, f64, f64) = (1.0, 1.0, 0.0);

/// The lanes of up to N launches: their components, with a filler where a launch fails
/// its checks (marked bad) or is missing.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn lanes_of<const N: usize>(v: &[(f64, f64, f64)]) -> ([f64; N], [f64; N], [f64; N], [bool; N]) {
    let mut vx = [FILLER.0; N];
    let mut vy = [FILLER.1; N];
    let mut h = [FILLER.2; N];
    let mut bad = [false; N];
    for (l, &(x, y, z)) in v.iter().enumerate().take(N) {
        if check_launch_to(x, y, z).is_ok() {
            (vx[l], vy[l], h[l]) = (x, y, z);
        } else {
            bad[l] = true;
        }
    }
    (vx, vy, h, bad)
}

/// Flies every launch `(vx, vy, h)` of `v` to its catch into `out` (the shorter of the
/// two), BATCH at a time; launches that fail their checks get the error, and lanes
/// without a launch (the remainder) fly a filler.
#[inline(always)]
fn flights_to_slice(
    plan: &Plan,
    g: f64,
    b: f64,
    v: &[(f64, f64, f64)],
    out: &mut [Result<PlanarFlight, FlightError>],
) {
    let n = v.len().min(out.len());
    let (v, out) = (&v[..n], &mut out[..n]);
    let mut nodes = Nodes::new();
    for (vi, oi) in v.chunks(BATCH).zip(out.chunks_mut(BATCH)) {
        let (vx, vy, h, bad) = lanes_of::<BATCH>(vi);
        flights_to_into::<BATCH>(plan, &mut nodes, g, b, (&vx, &vy, &h), &bad, vi, oi);
    }
}

/// One launch to a catch height (checked).
#[inline(always)]
fn flight_to_with(
    plan: &Plan,
    g: f64,
    b: f64,
    vx: f64,
    vy: f64,
    h: f64,
) -> Result<PlanarFlight, FlightError> {
    check_launch_to(vx, vy, h)?;
    let mut out = [Ok(PlanarFlight::default())];
    let one = [(vx, vy, h)];
    let ([x], [y], [z], bad) = lanes_of::<1>(&one);
    flights_to_into::<1>(
        plan,
        &mut Nodes::new(),
        g,
        b,
        (&[x], &[y], &[z]),
        &bad,
        &one,
        &mut out,
    );
    let [r] = out;
    r
}

#[cfg(test)]
mod tests {
    use super::Hodograph;

    /// The default tolerance against the tightest one over launches far beyond juggling:
    /// 0.3-30 m/s, 0.1°-89.99°, b up to 3 1/m. Each quantity relative to itself (the range
    /// to max(range, apex height), as in tests/quadratic_methods.rs).
    #[test]
    fn default_tolerance_matches_the_tightest_setting() {
        let fast = Hodograph::default();
        let tight = Hodograph::default().with_tolerance(1e-16).unwrap();
        let mut worst = 0.0f64;
        for &u0 in &[0.3, 1.0, 2.0, 4.5, 8.0, 12.0, 30.0] {
            for &th in &[0.1f64, 1.0, 10.0, 30.0, 50.0, 70.0, 85.0, 89.0, 89.9, 89.99] {
                for &b in &[0.0, 1e-6, 1e-3, 0.0078, 0.05, 0.3, 1.0, 3.0] {
                    let t = th.to_radians();
                    let (vx, vy) = (u0 * t.cos(), u0 * t.sin());
                    let (f, r) = (
                        fast.flight(9.80665, b, vx, vy),
                        tight.flight(9.80665, b, vx, vy),
                    );
                    let scale = r.range_m.max(r.apex_height_m);
                    for (a, e, s) in [
                        (f.flight_time_s, r.flight_time_s, r.flight_time_s),
                        (f.apex_time_s, r.apex_time_s, r.apex_time_s),
                        (f.apex_height_m, r.apex_height_m, r.apex_height_m),
                        (f.range_m, r.range_m, scale),
                        (
                            f.landing_speed_m_s,
                            r.landing_speed_m_s,
                            r.landing_speed_m_s,
                        ),
                        (
                            f.landing_angle_rad,
                            r.landing_angle_rad,
                            r.landing_angle_rad,
                        ),
                    ] {
                        let err = (a - e).abs() / s;
                        assert!(err < 3e-13, "u0={u0} θ={th} b={b}: {a} vs {e} ({err:e})");
                        worst = worst.max(err);
                    }
                }
            }
        }
        eprintln!("default vs 1e-16: worst relative difference {worst:e}");
    }

    /// A tolerance outside [1e-16, 1e-6] is rejected with its name, value and range
    /// (it used to be clamped silently); the ends of the range are accepted.
    #[test]
    fn tolerance_out_of_range_is_an_error() {
        use crate::flight::FlightError;
        use crate::param::Param;
        for bad in [0.0, 1e-17, 2e-6, 1.0, f64::NAN, f64::INFINITY, -1e-10] {
            let e = Hodograph::default().with_tolerance(bad).unwrap_err();
            let FlightError::Param(p) = e else {
                panic!("{e:?}")
            };
            assert_eq!(p.parameter, Param::HodographTolerance);
            assert!(p.value == bad || bad.is_nan());
            assert_eq!(
                e.to_string(),
                format!(
                    "hodograph tolerance must be {}, got {}",
                    Param::HodographTolerance.range().describe(""),
                    crate::param::short_number(bad)
                )
            );
        }
        for ok in [1e-16, 1e-14, 1e-6] {
            assert_eq!(
                Hodograph::default().with_tolerance(ok).unwrap().tolerance(),
                ok
            );
        }
    }

    /// The batched API gives bit-identical results to one flight at a time, for batch
    /// lengths with and without a remainder.
    #[test]
    fn batch_matches_single_flights() {
        let h = Hodograph::default();
        let v: Vec<(f64, f64)> = (0..11)
            .map(|i| {
                let t = (5.0 + 8.0 * i as f64).to_radians();
                let u = 0.5 + 2.7 * i as f64;
                (u * t.cos(), u * t.sin())
            })
            .collect();
        for b in [0.0, 0.0078, 2.0] {
            let mut out = vec![crate::flight::Flight::default(); v.len()];
            h.flights(9.81, b, &v, &mut out);
            for (&(vx, vy), f) in v.iter().zip(&out) {
                assert_eq!(*f, h.flight(9.81, b, vx, vy));
            }
        }
    }
}
