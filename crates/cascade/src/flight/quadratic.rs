//! Quadratic drag: F = -m b·abs(v)·v (paper eqs. 20-25, with the abs(v) that eq. 15 drops).
//!
//! ```text
//! dvx/dt = -b vx sqrt(vx² + vy²),   dvy/dt = -g - b vy sqrt(vx² + vy²)
//! ```
//!
//! b = ρ C_d A / (2m) in 1/m (paper: b = k/m, k = ρ C_d A / 2). There is no closed form
//! for an oblique launch. Two independent methods, which the tests hold against each
//! other:
//! - [`QuadraticMethod::Hodograph`] (default, fast): quadrature in the velocity's
//!   inclination, see [`Hodograph`];
//! - [`QuadraticMethod::Integrator`]: the Dormand-Prince 8(5,3) integrator with events
//!   at the apex and at the catch height on the way down.
//!
//! A vertical launch (θ = 90°) has a closed form, used by both: with q = v0 sqrt(b/g),
//! t_apex = (v0/g) atan(q)/q, H = (v0²/2g) ln(1 + q²)/q², the fall takes
//! (v0/g) asinh(q)/q, and the landing speed is v0/sqrt(1 + q²). To another catch height,
//! and for a launch straight down, the fall from the apex (or from the launch) is
//! [`vertical_descent`]'s closed form, below or above the terminal speed.
//!
//! Which method flies a flight to a catch ([`FlightModel::flight_to`], the model chooses):
//!
//! | launch (air-relative) and catch | method |
//! |---|---|
//! | vx > 0, no updraft, inside [`Hodograph::applies`], hodograph method | the hodograph |
//! | vx = 0, no updraft | the vertical closed forms |
//! | everything else: an updraft, outside the hodograph's domain, the integrator method | the integrator |
//!
//! The integrator flies the air-frame state (x, Y, ux, uy) with Y' = uy + updraft (the
//! ground height), in the flight's own units ([`Units`]: the horizontal components in
//! the horizontal launch speed's scale, so a near-vertical throw's range keeps the
//! relative tolerance), with the fast stage kernel; it searches for the catch for a
//! proven bound on its time ([`search_time_s`]).
//!
//! Valid for a smooth ball at Reynolds numbers where C_d is nearly constant
//! (about 1e3 < Re < 2e5 for a sphere); see [`BallDrag`](super::BallDrag) for C_d(Re).

use super::space::sane_flight_to;
use super::{
    check_gravity, check_tau, sane_flight, Catch, Flight, FlightError, FlightModel, Hodograph,
    Launch, PlanarFlight, State,
};
use crate::integrate::coefficients as co;
use crate::integrate::{Crossing, Direction, Dop853, IntegrateError, OdeSystem, Settings};

/// How the quadratic-drag flight is computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum QuadraticMethod {
    /// Hodograph quadrature (fast path).
    Hodograph(Hodograph),
    /// The adaptive Runge-Kutta integrator with event location.
    Integrator(Settings),
}

impl Default for QuadraticMethod {
    fn default() -> Self {
        QuadraticMethod::Hodograph(Hodograph::default())
    }
}

/// Projectile with quadratic drag rate b (1/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadraticDrag {
    gravity_m_s2: f64,
    rate_per_m: f64,
    method: QuadraticMethod,
    /// Settings for `state` and for the integrator method.
    settings: Settings,
}

/// The right-hand side (x, y, vx, vy)' for gravity g and drag rate b.
#[derive(Clone, Copy, Debug)]
pub(crate) struct QuadraticRhs {
    pub g: f64,
    pub b: f64,
}

impl OdeSystem<[f64; 4]> for QuadraticRhs {
    #[inline(always)]
    fn rhs(&self, _t: f64, y: &[f64; 4]) -> [f64; 4] {
        let sp = (y[2] * y[2] + y[3] * y[3]).sqrt();
        // b·v formed while the sqrt is in flight, so only one multiply follows it on the
        // stage-to-stage dependency chain.
        let (bx, by) = (self.b * y[2], self.b * y[3]);
        [y[2], y[3], -(sp * bx), -self.g - sp * by]
    }

    #[inline(always)]
    fn dop853_stages(&self, _t: f64, y: &[f64; 4], h: f64, k: &mut [[f64; 4]; 16]) {
        quadratic_drag_stages(self.g, self.b, 1.0, y, h, k);
    }
}

/// `OdeSystem::dop853_stages` for the planar quadratic-drag projectile
/// (x, y, vx, vy)' = (vx, vy, -b |v| vx, -g - b |v| vy) with |v|² = kx2 vx² + vy²
/// (kx2 = 1, or the weight of a horizontal velocity in its own scale, see [`FlightRhs`]),
/// the same stages as the default (plain evaluations of f) up to rounding, on a shorter
/// dependency chain.
///
/// f depends on the velocity only, so only the velocity parts of the stage points are
/// formed, and the position parts of the stages are the stage velocities themselves.
/// Each stage point is V_i = W_i - m_i V_{i-1}, where
/// W_i = v + h Σ_{j<i-1} a_ij A_j + h a_{i,i-1} (0, -g) holds the older stages and
/// m_i = h a_{i,i-1} b s_{i-1} (s = |V|, A = f's acceleration part). Its squared speed
/// is then
///
/// ```text
/// q_i = |W_i|² + (h a_{i,i-1} b q_{i-1})² - 2 h a_{i,i-1} b (W_i · V_{i-1}) s_{i-1}
/// ```
///
/// (using s_{i-1}² = q_{i-1}), whose every term but the last factor is ready before
/// s_{i-1} = sqrt(q_{i-1}) is: one multiply and one subtraction separate consecutive
/// square roots, instead of the five operations of forming V_i, |V_i|² and A_{i-1} on
/// the way. The cancellation in q_i costs at most a few ulps of |W_i|² + (m_i |V_{i-1}|)²,
/// which in the acceleration is b times that, far below the integrator's tolerances.
/// The squares and dot products are in the metric diag(kx2, 1); with kx2 = 1 the
/// operations are exactly the plain ones.
#[inline(always)]
fn quadratic_drag_stages(g: f64, b: f64, kx2: f64, y: &[f64; 4], h: f64, k: &mut [[f64; 4]; 16]) {
    let (vx, vy) = (y[2], y[3]);
    let ha = h * co::A1[0].1;
    let (mut px, mut py) = (vx + ha * k[0][2], vy + ha * k[0][3]);
    let mut q = kx2 * (px * px) + py * py;
    let mut s = q.sqrt();
    k[1] = [px, py, -(s * (b * px)), -g - s * (b * py)];
    macro_rules! stage {
        ($i:expr, $row:expr) => {{
            let row = &$row;
            let (&(_, a_last), older) = row.split_last().unwrap();
            let (mut sx, mut sy) = (0.0, 0.0);
            for &(j, a) in older {
                sx += a * k[j][2];
                sy += a * k[j][3];
            }
            let ha = h * a_last;
            let hab = ha * b;
            let wx = vx + h * sx;
            let wy = (vy + h * sy) - ha * g;
            let kk = (kx2 * (wx * wx) + wy * wy) + (hab * q) * (hab * q);
            let ll = 2.0 * hab * (kx2 * (wx * px) + wy * py);
            let q_new = (kk - ll * s).max(0.0);
            let s_new = q_new.sqrt();
            let m = hab * s;
            px = wx - m * px;
            py = wy - m * py;
            q = q_new;
            s = s_new;
            k[$i] = [px, py, -(s * (b * px)), -g - s * (b * py)];
        }};
    }
    stage!(2, co::A2);
    stage!(3, co::A3);
    stage!(4, co::A4);
    stage!(5, co::A5);
    stage!(6, co::A6);
    stage!(7, co::A7);
    stage!(8, co::A8);
    stage!(9, co::A9);
    stage!(10, co::A10);
    stage!(11, co::A11);
    let _ = q;
}

/// The quadratic-drag flight in the air's frame, in the flight's own units (see
/// [`Units`]): state (x/Lx, Y, ux/Vx, uy) with the horizontal components in their own
/// scale, so that a near-vertical throw's millimetre range is integrated to the same
/// relative tolerance as everything else. In the windless air frame the horizontal
/// equation ux' = -b |u| ux is linear in ux, so the scaled component obeys the same law,
/// with |u| = sqrt((kx ξ)² + uy²), kx = Vx/V. The updraft is added by [`Updraft`].
#[derive(Clone, Copy, Debug)]
struct FlightRhs {
    g: f64,
    b: f64,
    /// (Vx/V)², the weight of the scaled horizontal velocity in the speed.
    kx2: f64,
}

impl OdeSystem<[f64; 4]> for FlightRhs {
    #[inline(always)]
    fn rhs(&self, _t: f64, y: &[f64; 4]) -> [f64; 4] {
        let sp = (self.kx2 * (y[2] * y[2]) + y[3] * y[3]).sqrt();
        let (bx, by) = (self.b * y[2], self.b * y[3]);
        [y[2], y[3], -(sp * bx), -self.g - sp * by]
    }

    #[inline(always)]
    fn dop853_stages(&self, _t: f64, y: &[f64; 4], h: f64, k: &mut [[f64; 4]; 16]) {
        quadratic_drag_stages(self.g, self.b, self.kx2, y, h, k);
    }
}

/// A position-independent system with the updraft w added to the height's rate,
/// Y' = uy + w: the ground height of a flight integrated in the air's frame. The stage
/// velocities and accelerations do not depend on the position, so the inner system's
/// stages (its fast kernel, where it has one) stay valid and only their height rates
/// move by w.
struct Updraft<'a, S> {
    inner: &'a S,
    w: f64,
}

impl<S: OdeSystem<[f64; 4]>> OdeSystem<[f64; 4]> for Updraft<'_, S> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        let mut f = self.inner.rhs(t, y);
        f[1] += self.w;
        f
    }

    #[inline(always)]
    fn dop853_stages(&self, t: f64, y: &[f64; 4], h: f64, k: &mut [[f64; 4]; 16]) {
        self.inner.dop853_stages(t, y, h, k);
        for ki in &mut k[1..12] {
            ki[1] += self.w;
        }
    }
}

/// The units a flight is integrated in: speeds in V, the horizontal velocity in Vx,
/// times in V/g, heights in V²/g and horizontal distances in Vx V/g. V is the launch
/// speed u0 or, under strong drag (q = u0 sqrt(b/g) > 1), the terminal speed
/// sqrt(g/b) = u0/q that the descent keeps; where SI units already suit the flight (time
/// and length scales within [1e-3, 1e3]) V = 1 and the time and height units are SI.
/// Vx is the horizontal launch speed (V for a vertical launch). Gravity is then about 1
/// and the state about 1, so the integrator's tolerances mean the same for a throw on an
/// asteroid and on the Sun, and for a near-vertical throw's range as for its height.
#[derive(Clone, Copy, Debug)]
struct Units {
    /// V, m/s.
    speed_m_s: f64,
    /// Vx, m/s.
    speed_x_m_s: f64,
    /// The time unit V/g, s.
    time_s: f64,
    /// The height unit V²/g, m.
    length_m: f64,
}

impl Units {
    /// The units for a launch (vx, vy) under gravity g and a drag rate near `b_per_m`
    /// (1/m) at launch.
    fn new(launch: &Launch, g: f64, b_per_m: f64) -> Self {
        let u0 = launch.speed_m_s();
        let v = u0 / (u0 * (b_per_m / g).sqrt()).max(1.0);
        let (t, l) = (v / g, v / g * v);
        let (v, t, l) = if (1e-3..=1e3).contains(&t) && (1e-3..=1e3).contains(&l) {
            (1.0, 1.0, 1.0)
        } else {
            (v, t, l)
        };
        let vx = launch.vx_m_s();
        Self {
            speed_m_s: v,
            speed_x_m_s: if vx > 0.0 { vx } else { v },
            time_s: t,
            length_m: l,
        }
    }

    /// The initial state (0, 0, vx/Vx, vy/V).
    fn start(&self, launch: &Launch) -> [f64; 4] {
        [
            0.0,
            0.0,
            launch.vx_m_s() / self.speed_x_m_s,
            launch.vy_m_s() / self.speed_m_s,
        ]
    }

    /// kx = Vx/V.
    fn kx(&self) -> f64 {
        self.speed_x_m_s / self.speed_m_s
    }

    /// The settings in these units: the largest step divided by the time unit.
    fn settings(&self, settings: Settings) -> Settings {
        settings
            .with_max_step(settings.max_step() / self.time_s)
            .unwrap_or(settings)
    }

    /// A flight integrated in these units, in SI.
    fn flight(&self, f: ScaledFlight) -> PlanarFlight {
        let (t, l) = (self.time_s, self.length_m);
        PlanarFlight {
            flight_time_s: f.time * t,
            apex_time_s: f.apex.map(|a| a.0 * t),
            apex_height_m: f.apex.map(|a| a.1 * l),
            distance_m: f.land[0] * (self.speed_x_m_s * t),
            landing_vx_m_s: f.land[2] * self.speed_x_m_s,
            landing_vy_m_s: f.land[3] * self.speed_m_s,
        }
    }

    /// An error whose times and heights are in these units, in SI.
    fn error(&self, e: FlightError) -> FlightError {
        match e {
            FlightError::NoCatch {
                catch_height_m,
                searched_s,
            } => FlightError::NoCatch {
                catch_height_m: catch_height_m * self.length_m,
                searched_s: searched_s * self.time_s,
            },
            FlightError::CatchUnreachable {
                catch_height_m,
                apex_height_m,
                elevation_deg,
            } => FlightError::CatchUnreachable {
                catch_height_m: catch_height_m * self.length_m,
                apex_height_m: apex_height_m.map(|a| a * self.length_m),
                elevation_deg,
            },
            e => e,
        }
    }
}

/// A system in SI in the flight's own [`Units`] (for a system without a kernel of its
/// own: the physical ball's).
struct Scaled<'a, S> {
    inner: &'a S,
    units: Units,
}

impl<S: OdeSystem<[f64; 4]>> OdeSystem<[f64; 4]> for Scaled<'_, S> {
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        let u = &self.units;
        let (v, vx, ts) = (u.speed_m_s, u.speed_x_m_s, u.time_s);
        let f = self.inner.rhs(
            t * ts,
            &[y[0] * vx * ts, y[1] * u.length_m, y[2] * vx, y[3] * v],
        );
        [y[2], y[3], f[2] * (ts / vx), f[3] * (ts / v)]
    }
}

/// A flight as integrated, in the flight's own units: catch time, apex (time, height)
/// and the state at the catch.
#[derive(Clone, Copy, Debug)]
struct ScaledFlight {
    time: f64,
    apex: Option<(f64, f64)>,
    land: [f64; 4],
}

/// How long to search for a catch ([`search_time_s`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Search {
    /// The catch, if any, comes within this time, s.
    pub time_s: f64,
    /// Once the ball stops descending (ground frame) it never descends again (an updraft
    /// beyond its terminal speed): the search may stop there.
    pub stops_for_good: bool,
}

/// Bounds on a drag law, for the search time ([`search_time_s`]): the drag deceleration
/// per unit air speed d(s) (1/s, the acceleration is -d(|u|) u) lies between
/// `lin_lo + quad_lo s` and `lin_hi + quad_hi s` at every air speed s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct DragBounds {
    /// Linear part of the upper bound, 1/s.
    pub lin_hi: f64,
    /// Quadratic part of the upper bound, 1/m.
    pub quad_hi: f64,
    /// Linear part of the lower bound, 1/s.
    pub lin_lo: f64,
    /// Quadratic part of the lower bound, 1/m.
    pub quad_lo: f64,
}

impl DragBounds {
    /// Quadratic drag b|u|u: exactly d(s) = b s.
    pub fn quadratic(b: f64) -> Self {
        Self {
            lin_hi: 0.0,
            quad_hi: b,
            lin_lo: 0.0,
            quad_lo: b,
        }
    }

    /// The vertical descent speed at which the upper bound's drag balances gravity while
    /// the horizontal air speed is at most `a`: the root σ* of
    /// (lin_hi + quad_hi sqrt(a² + σ²)) σ = g, from below (infinite without drag).
    fn balance_speed(&self, g: f64, a: f64) -> f64 {
        let (l, q) = (self.lin_hi, self.quad_hi);
        if q == 0.0 {
            return if l > 0.0 { g / l } else { f64::INFINITY };
        }
        // the quadratic part alone: σ*² (a² + σ*²) = (g/q)², then Newton from above on
        // the convex increasing left side (each iterate stays above the root)
        let vt2 = g / q;
        let a2 = a * a;
        let mut s = (2.0 * vt2 * vt2 / (a2 + (a2 * a2 + 4.0 * vt2 * vt2).sqrt())).sqrt();
        if l > 0.0 {
            s = s.min(g / l);
            for _ in 0..60 {
                let r = (a2 + s * s).sqrt();
                let f = (l + q * r) * s - g;
                let d = l + q * r + q * s * s / r;
                let next = s - f / d;
                if next >= s || !next.is_finite() {
                    break;
                }
                s = next;
            }
        }
        // from below: a few ulps under the root
        s * (1.0 - 1e-12)
    }
}

/// A generous upper bound on the time from release to the catch (s) of a launch (vx, vy)
/// (air-relative, m/s) under gravity g and a drag law within `drag`, with the catch's
/// updraft w; `None` where the ball provably never comes down to the catch (an updraft
/// at least its terminal speed). The integrator searches this long.
///
/// Drag can lengthen a flight to a catch below the release (the fall is capped at the
/// terminal speed), so the ideal flight time bounds nothing. Instead, with σ = -u_y the
/// air-relative descent speed (a ≥ |u_x| the horizontal air speed, which never grows):
///
/// 1. u_y falls at least at rate g while positive, so σ ≥ 0 from t₁ = max(vy, 0)/g on,
///    and by then the ground height is at most Y₁ = max(vy, 0)²/(2g) + w t₁.
/// 2. dσ/dt = g - d(|u|) σ ≥ g - F(σ), F(σ) = (lin_hi + quad_hi sqrt(a² + σ²)) σ, which is
///    convex with F(σ*) = g ([`DragBounds::balance_speed`]); so F(σ) ≤ g σ/σ* below σ*,
///    and σ ≥ σ*(1 - e^{-g t/σ*}) (comparison with the linear law of that terminal
///    speed). The ground height then falls at least Φ(τ) = (σ* - w) τ -
///    (σ*²/g)(1 - e^{-gτ/σ*}) in a time τ: the catch comes by the root of Φ(τ) = Y₁ - h,
///    which Newton from above brackets (Φ is convex).
/// 3. Where σ*(vx) ≤ w (a strong updraft against a fast horizontal throw), the horizontal
///    speed first has to decay: d ≥ lin_lo + quad_lo s gives
///    |u_x| ≤ min(vx e^{-lin_lo t}, vx/(1 + quad_lo vx t)), and the bound starts once
///    σ* (of that horizontal speed) is halfway between w and the terminal speed.
/// 4. An updraft at least the terminal speed: the descent stops where σ = w. With
///    dσ/dt ≤ g - (lin_lo + quad_lo σ) σ (|u| ≥ σ), σ never rises above the terminal speed
///    v_hi of that lower bound, and above w it falls at least at the rate
///    ψ(w) = (lin_lo + quad_lo w) w - g > 0: a ball at σ₀ ≤ w never descends, one at
///    σ₀ > w stops descending within (σ₀ - w)/ψ(w), and for good (σ cannot pass w
///    again), so the search also ends where it stops. Between the two terminal speeds
///    (only a band of rounding for quadratic drag, whose bounds coincide) nothing is
///    proven, and a thousand times the time scale of the fall is searched.
///
/// Every step rounds outward (the factor 1.01 and a few time units on the result).
pub(crate) fn search_time_s(
    g: f64,
    vx: f64,
    vy: f64,
    catch: Catch,
    drag: DragBounds,
) -> Option<Search> {
    let (h, w) = (catch.height_m, catch.updraft_m_s);
    let rise = vy.max(0.0);
    let t1 = rise / g;
    let y1 = rise * rise / (2.0 * g) + w * t1;
    let v_term = drag.balance_speed(g, 0.0);
    let pad = |t: f64| 1.01 * t + 4.0 * (vx.hypot(vy) / g).min(t);
    if w >= v_term {
        // 4. the updraft holds the ball up sooner or later
        let sigma0 = (-vy).max(0.0);
        let psi = (drag.lin_lo + drag.quad_lo * w) * w - g;
        if psi > 0.0 {
            if sigma0 <= w {
                return None;
            }
            return Some(Search {
                time_s: pad(t1 + (sigma0 - w) / psi),
                stops_for_good: true,
            });
        }
        return Some(Search {
            time_s: pad(t1 + 1e3 * (sigma0 + w + v_term.min(w)) / g),
            stops_for_good: false,
        });
    }
    // 2. the fall at the guaranteed descent speed σ*: the root of Φ(τ) = d
    let fall = |sigma: f64, d: f64| -> f64 {
        if sigma.is_infinite() {
            return (w + (w * w + 2.0 * g * d).sqrt()) / g;
        }
        // Φ(τ) = (σ²/g) e₂(gτ/σ) - wτ, e₂(x) = e^{-x} - 1 + x written without the
        // cancellation of (σ - w)τ against (σ²/g)(1 - e^{-gτ/σ}) (at a short fall, gτ ≪ σ,
        // that cancellation once turned the root negative)
        let k = sigma * sigma / g;
        let mut tau = (d + k) / (sigma - w);
        for _ in 0..100 {
            let x = g * tau / sigma;
            let phi = k * e2(x) - w * tau - d;
            let dphi = -sigma * (-x).exp_m1() - w;
            let next = tau - phi / dphi;
            // Newton from above on a convex Φ only descends, and stays above the root
            if !(next < tau && next > 0.0 && dphi > 0.0) {
                break;
            }
            let done = tau - next < 1e-3 * tau;
            tau = next;
            if done {
                break;
            }
        }
        tau
    };
    let sigma_vx = drag.balance_speed(g, vx);
    let direct = (sigma_vx > w).then(|| t1 + fall(sigma_vx, (y1 - h).max(0.0)));
    // 3. or wait for the horizontal speed to let the descent beat the updraft clearly
    let target = 0.5 * (w.max(0.0) + v_term);
    let delayed = (sigma_vx < target && drag.quad_hi > 0.0).then(|| {
        let r = (g / target - drag.lin_hi) / drag.quad_hi;
        let a_max = (r * r - target * target).max(0.0).sqrt();
        let by_lin = if drag.lin_lo > 0.0 {
            (vx / a_max).ln() / drag.lin_lo
        } else {
            f64::INFINITY
        };
        let by_quad = if drag.quad_lo > 0.0 {
            (vx / a_max - 1.0) / (drag.quad_lo * vx)
        } else {
            f64::INFINITY
        };
        let t2 = (by_lin.min(by_quad) - t1).max(0.0);
        let sigma = drag.balance_speed(g, a_max);
        t1 + t2 + fall(sigma, (y1 + w * t2 - h).max(0.0))
    });
    let t = match (direct, delayed) {
        (Some(a), Some(b)) => a.min(b),
        // (one of the two always exists below the terminal speed)
        (a, b) => a.or(b).unwrap_or(f64::INFINITY),
    };
    Some(Search {
        time_s: if t.is_finite() { pad(t) } else { f64::INFINITY },
        stops_for_good: false,
    })
}

/// e₂(x) = e^{-x} - 1 + x for x ≥ 0, to a few ulps: the series Σ_{n≥2} (-x)ⁿ/n! below
/// 0.1 (its tail after x⁹/9! is below 6e-15 relative), else expm1.
fn e2(x: f64) -> f64 {
    if x < 0.1 {
        let mut term = x * x / 2.0;
        let mut sum = term;
        for n in 3..10 {
            term *= -x / f64::from(n);
            sum += term;
        }
        sum
    } else {
        x + (-x).exp_m1()
    }
}

/// The ideal time to the catch in the ground frame (launch vy + w), or else 2u0/g: the
/// flight's time scale, for the first step and the largest step.
fn time_scale_s(launch: &Launch, g: f64, catch: Catch) -> f64 {
    let (v0, h) = (launch.vy_m_s() + catch.updraft_m_s, catch.height_m);
    let disc = v0 * v0 - 2.0 * g * h;
    let t = if disc <= 0.0 {
        f64::NAN
    } else if v0 >= 0.0 {
        (v0 + disc.sqrt()) / g
    } else {
        2.0 * h / (v0 - disc.sqrt())
    };
    if t > 0.0 && t.is_finite() {
        t
    } else {
        2.0 * launch.speed_m_s() / g
    }
}

/// The planar flight of `launch` to `catch` by integration of a position-independent
/// air-frame system `sys` already in the flight's `units` (with `g_scaled` its gravity
/// there): the apex is the event u_y = -w (falling; only for a throw that starts upward
/// in the ground frame), the catch the event Y = h (falling) with Y' = u_y + w. The
/// search lasts as long as `search` says ([`search_time_s`]); a catch not found by then,
/// or past the integrator's step limit, or (where the search allows) once the ball has
/// stopped descending, is [`FlightError::NoCatch`].
fn fly_scaled<S: OdeSystem<[f64; 4]>>(
    sys: &S,
    units: Units,
    launch: &Launch,
    catch: Catch,
    g: f64,
    search: Search,
    settings: Settings,
) -> Result<PlanarFlight, FlightError> {
    let (ts, v) = (units.time_s, units.speed_m_s);
    let (w, h) = (catch.updraft_m_s / v, catch.height_m / units.length_m);
    let t_scale = time_scale_s(launch, g, catch) / ts;
    let t_end = search.time_s / ts;
    let settings = units.settings(settings).capped_max_step(0.25 * t_scale);
    // First step from the flight's own time scale (a twentieth of the ideal flight at
    // 1e-11, scaled as tol^(1/8) like the steps themselves) instead of the generic
    // heuristic, whose tiny first step costs nearly a whole extra step.
    // (A launch so slow that this underflows takes the heuristic.)
    let h0 = Some(0.05 * t_scale * (settings.rtol() / 1e-11).powf(0.125))
        .filter(|h| h.is_finite() && *h > 0.0);
    let y0 = units.start(launch);
    let sys = Updraft { inner: sys, w };
    let no_catch = |t: f64| {
        units.error(FlightError::NoCatch {
            catch_height_m: h,
            searched_s: t,
        })
    };
    let searched = |e: IntegrateError| match e {
        IntegrateError::TooManySteps { t, .. } => no_catch(t),
        e => e.into(),
    };
    let mut rk = Dop853::with_first_step(&sys, 0.0, y0, t_end, settings, h0)?;
    let apex = if y0[3] + w > 0.0 {
        let (t, s) = rk
            .advance_to_crossing(3, -w, Direction::Falling, t_end)
            .map_err(searched)?
            .ok_or_else(|| no_catch(t_end))?;
        if s[1] <= h {
            return Err(units.error(FlightError::CatchUnreachable {
                catch_height_m: h,
                apex_height_m: Some(s[1]),
                elevation_deg: launch.angle_deg(),
            }));
        }
        Some((t, s[1]))
    } else {
        None
    };
    let (time, land) = if search.stops_for_good {
        // step by step, until the catch or the end of the descent
        let mut watch = rk
            .watch(
                Crossing {
                    component: 1,
                    value: h,
                },
                Direction::Falling,
            )
            .map_err(searched)?;
        loop {
            if rk.t() >= t_end || rk.y()[3] + w >= 0.0 {
                return Err(no_catch(rk.t()));
            }
            if let Some(te) = rk
                .step_watching(&mut watch, t_end - rk.t())
                .map_err(searched)?
            {
                break (te, rk.event_state(&watch, te));
            }
        }
    } else {
        rk.advance_to_crossing(1, h, Direction::Falling, t_end)
            .map_err(searched)?
            .ok_or_else(|| no_catch(t_end))?
    };
    Ok(units.flight(ScaledFlight { time, apex, land }))
}

/// The catch-height and direction checks every integrated flight starts with: a throw
/// that starts level or downward (ground frame) has no apex, so its catch must be below
/// the release.
fn check_downward(launch: &Launch, catch: Catch) -> Result<(), FlightError> {
    if launch.vy_m_s() + catch.updraft_m_s <= 0.0 && catch.height_m >= 0.0 {
        return Err(FlightError::CatchUnreachable {
            catch_height_m: catch.height_m,
            apex_height_m: None,
            elevation_deg: launch.angle_deg(),
        });
    }
    Ok(())
}

/// The planar flight to a catch by integration of any position-independent air-frame
/// (x, y, vx, vy) system in SI, `sys` (the physical ball's), whose drag lies within
/// `drag`; integrated in the flight's own units ([`Units`]) for a drag rate near
/// `b_per_m` at launch, so the tolerances are relative to those units.
pub(crate) fn integrate_flight_to<S: OdeSystem<[f64; 4]>>(
    sys: &S,
    launch: &Launch,
    catch: Catch,
    g: f64,
    b_per_m: f64,
    drag: DragBounds,
    settings: Settings,
) -> Result<PlanarFlight, FlightError> {
    check_downward(launch, catch)?;
    let search = search_time_s(g, launch.vx_m_s(), launch.vy_m_s(), catch, drag).ok_or(
        FlightError::NoCatch {
            catch_height_m: catch.height_m,
            searched_s: f64::INFINITY,
        },
    )?;
    let units = Units::new(launch, g, b_per_m);
    let scaled = Scaled { inner: sys, units };
    fly_scaled(&scaled, units, launch, catch, g, search, settings)
}

/// The quadratic-drag flight to a catch by the integrator, in the flight's own units
/// (see [`Units`]), where the drag rate becomes dimensionless, b V²/g, and the fast
/// stage kernel applies.
fn integrate_quadratic_to(
    g: f64,
    b: f64,
    launch: &Launch,
    catch: Catch,
    settings: Settings,
) -> Result<PlanarFlight, FlightError> {
    check_downward(launch, catch)?;
    let search = search_time_s(
        g,
        launch.vx_m_s(),
        launch.vy_m_s(),
        catch,
        DragBounds::quadratic(b),
    )
    .ok_or(FlightError::NoCatch {
        catch_height_m: catch.height_m,
        searched_s: f64::INFINITY,
    })?;
    let units = Units::new(launch, g, b);
    let kx = units.kx();
    let rhs = FlightRhs {
        g: g * units.time_s / units.speed_m_s,
        b: b * units.length_m,
        kx2: kx * kx,
    };
    fly_scaled(&rhs, units, launch, catch, g, search, settings)
}

/// A planar flight back to release height as the old summary ([`Flight`]); a catch not
/// found is the old [`FlightError::NoLanding`].
pub(crate) fn as_flight(f: Result<PlanarFlight, FlightError>) -> Result<Flight, FlightError> {
    let f = f.map_err(|e| match e {
        FlightError::NoCatch { searched_s, .. } => FlightError::NoLanding { searched_s },
        e => e,
    })?;
    Ok(Flight {
        flight_time_s: f.flight_time_s,
        apex_time_s: f.apex_time_s.unwrap_or(0.0),
        apex_height_m: f.apex_height_m.unwrap_or(0.0),
        range_m: f.distance_m,
        landing_speed_m_s: f.landing_vx_m_s.hypot(f.landing_vy_m_s),
        landing_angle_rad: (-f.landing_vy_m_s).atan2(f.landing_vx_m_s),
    })
}

fn hodograph_applies(g: f64, b: f64, vx: f64, vy: f64) -> bool {
    Hodograph::applies(g, b, vx, vy)
}

/// The fall of a ball moving straight down at `v0` ≥ 0 (m/s) through a height `drop` ≥ 0
/// (m) under gravity g and quadratic drag b: (time, speed at the end), in closed form.
///
/// From v dv/dx = g - b v²: v² = v_t²(1 - e^{-2bD}) + v0² e^{-2bD} = g X + v0² e^{-2bD}
/// with X = (1 - e^{-2bD})/b (→ 2D as b → 0): no cancellation, below or above the
/// terminal speed v_t = sqrt(g/b). The time t = atanh(z)/sqrt(gb) with
/// z = tanh(sqrt(gb) t) = sqrt(gb) X/(v + v0 e^{-2bD}) (the difference of the two
/// atanh (or acoth) of v/v_t and v0/v_t, with v² - v0² = X (g - b v0²) cancelled
/// analytically), taken as (X/(v + v0 e^{-2bD})) atanh(z)/z while z < 1/2; for longer falls
/// t = D/v_t + (v_t/g) ln((v_t + v)/(v_t + v0)) (the same, with the fall's length in its
/// first term, exact), whose terms have one sign below the terminal speed. From rest
/// this is the classical t = (v_t/g) acosh(e^{bD}), v = v_t tanh(g t/v_t).
pub(crate) fn vertical_descent(g: f64, b: f64, v0: f64, drop: f64) -> (f64, f64) {
    if b == 0.0 {
        let v = (v0 * v0 + 2.0 * g * drop).sqrt();
        return (2.0 * drop / (v + v0), v);
    }
    let x = 2.0 * b * drop;
    let e2 = (-x).exp();
    let big_x = -(-x).exp_m1() / b;
    let v = (g * big_x + v0 * v0 * e2).sqrt();
    let den = v + v0 * e2;
    let rgb = (g * b).sqrt();
    let z = rgb * big_x / den;
    let t = if z < 0.5 {
        let r = if z == 0.0 { 1.0 } else { z.atanh() / z };
        big_x / den * r
    } else {
        let vt = (g / b).sqrt();
        let dv = big_x * (g - b * v0 * v0) / (v + v0);
        drop / vt + vt / g * (dv / (vt + v0)).ln_1p()
    };
    (t, v)
}

/// State at τ by integration from the launch.
pub(crate) fn integrate_state<S: OdeSystem<[f64; 4]>>(
    sys: &S,
    launch: &Launch,
    tau_s: f64,
    settings: Settings,
) -> Result<State, FlightError> {
    let y0 = [0.0, 0.0, launch.vx_m_s(), launch.vy_m_s()];
    if tau_s == 0.0 {
        return Ok(State {
            x_m: 0.0,
            y_m: 0.0,
            vx_m_s: y0[2],
            vy_m_s: y0[3],
        });
    }
    let y = crate::integrate::integrate(sys, 0.0, y0, tau_s, settings)?;
    Ok(State {
        x_m: y[0],
        y_m: y[1],
        vx_m_s: y[2],
        vy_m_s: y[3],
    })
}

fn ratio(f: fn(f64) -> f64, q: f64) -> f64 {
    if q == 0.0 {
        1.0
    } else {
        f(q) / q
    }
}

impl QuadraticDrag {
    /// Gravity g > 0 (m/s²) and drag rate b ≥ 0 (1/m), computed by the hodograph method.
    pub fn new(gravity_m_s2: f64, rate_per_m: f64) -> Result<Self, FlightError> {
        Ok(Self {
            gravity_m_s2: check_gravity(gravity_m_s2)?,
            rate_per_m: crate::param::Param::QuadraticDrag.check(rate_per_m)?,
            method: QuadraticMethod::default(),
            settings: Settings::default(),
        })
    }

    /// The same model computed by `method`.
    pub fn with_method(mut self, method: QuadraticMethod) -> Self {
        if let QuadraticMethod::Integrator(s) = method {
            self.settings = s;
        }
        self.method = method;
        self
    }

    /// The drag rate b, 1/m.
    pub fn rate_per_m(&self) -> f64 {
        self.rate_per_m
    }

    /// The method in use.
    pub fn method(&self) -> QuadraticMethod {
        self.method
    }

    fn drag(&self) -> Option<(crate::param::Param, f64)> {
        Some((crate::param::Param::QuadraticDrag, self.rate_per_m))
    }

    pub(crate) fn rhs(&self) -> QuadraticRhs {
        QuadraticRhs {
            g: self.gravity_m_s2,
            b: self.rate_per_m,
        }
    }

    fn vertical(&self, v0: f64) -> Flight {
        let (g, b) = (self.gravity_m_s2, self.rate_per_m);
        let q = v0 * (b / g).sqrt();
        let t_up = v0 / g * ratio(f64::atan, q);
        let t_down = v0 / g * ratio(f64::asinh, q);
        let h = if q == 0.0 {
            0.5 * v0 * v0 / g
        } else {
            0.5 * v0 * v0 / g * (q * q).ln_1p() / (q * q)
        };
        Flight {
            flight_time_s: t_up + t_down,
            apex_time_s: t_up,
            apex_height_m: h,
            range_m: 0.0,
            landing_speed_m_s: v0 / q.hypot(1.0),
            landing_angle_rad: std::f64::consts::FRAC_PI_2,
        }
    }
}

impl QuadraticDrag {
    /// The vertical flight (vx = 0) of a launch at `vy` (any sign) to a catch height `h`
    /// without updraft, in closed form: up by the classical atan/ln forms
    /// ([`QuadraticDrag::vertical`]; at release height its asinh form), down from the
    /// apex or from the launch by [`vertical_descent`].
    fn vertical_to(&self, launch: &Launch, h: f64) -> Result<PlanarFlight, FlightError> {
        let (g, b, vy) = (self.gravity_m_s2, self.rate_per_m, launch.vy_m_s());
        let unreachable = |apex: Option<f64>| FlightError::CatchUnreachable {
            catch_height_m: h,
            apex_height_m: apex,
            elevation_deg: launch.angle_deg(),
        };
        let (t, v, apex) = if vy > 0.0 {
            let up = self.vertical(vy);
            if h >= up.apex_height_m {
                return Err(unreachable(Some(up.apex_height_m)));
            }
            let (t, v) = if h == 0.0 {
                (up.flight_time_s, up.landing_speed_m_s)
            } else {
                let (t_fall, v) = vertical_descent(g, b, 0.0, up.apex_height_m - h);
                (up.apex_time_s + t_fall, v)
            };
            (t, v, Some((up.apex_time_s, up.apex_height_m)))
        } else {
            if h >= 0.0 {
                return Err(unreachable(None));
            }
            let (t, v) = vertical_descent(g, b, -vy, -h);
            (t, v, None)
        };
        Ok(PlanarFlight {
            flight_time_s: t,
            apex_time_s: apex.map(|a| a.0),
            apex_height_m: apex.map(|a| a.1),
            distance_m: 0.0,
            landing_vx_m_s: 0.0,
            landing_vy_m_s: -v,
        })
    }

    /// How a flight to `catch` is computed: the hodograph (its method, a horizontal
    /// launch velocity, no updraft, inside [`Hodograph::applies`]), the vertical closed
    /// form (vx = 0, no updraft), or else the integrator.
    fn route(&self, launch: &Launch, catch: Catch) -> Route {
        let (g, b, vx, vy) = (
            self.gravity_m_s2,
            self.rate_per_m,
            launch.vx_m_s(),
            launch.vy_m_s(),
        );
        if catch.updraft_m_s != 0.0 {
            return Route::Integrator;
        }
        if vx == 0.0 {
            return Route::Vertical;
        }
        match self.method {
            QuadraticMethod::Hodograph(h) if hodograph_applies(g, b, vx, vy) => Route::Hodograph(h),
            _ => Route::Integrator,
        }
    }

    /// The flight to `catch` by the integrator at the model's settings.
    fn integrated_to(&self, launch: &Launch, catch: Catch) -> Result<PlanarFlight, FlightError> {
        integrate_quadratic_to(
            self.gravity_m_s2,
            self.rate_per_m,
            launch,
            catch,
            self.settings,
        )
    }
}

/// How one flight of the quadratic model is computed ([`QuadraticDrag::route`]).
#[derive(Clone, Copy, Debug)]
enum Route {
    Hodograph(Hodograph),
    Vertical,
    Integrator,
}

impl FlightModel for QuadraticDrag {
    fn name(&self) -> &'static str {
        "quadratic"
    }

    fn gravity_m_s2(&self) -> f64 {
        self.gravity_m_s2
    }

    fn state(&self, launch: &Launch, tau_s: f64) -> Result<State, FlightError> {
        integrate_state(&self.rhs(), launch, check_tau(tau_s)?, self.settings)
    }

    fn drag_law(&self) -> Option<super::DragLaw> {
        Some(super::DragLaw::Quadratic {
            rate_per_m: self.rate_per_m,
        })
    }

    /// Batched: oblique launches go through the hodograph's lockstep kernel (bit-identical
    /// to one at a time), vertical ones through the closed form.
    fn flights(&self, launches: &[Launch], out: &mut [Result<Flight, FlightError>]) {
        let QuadraticMethod::Hodograph(h) = self.method else {
            for (l, o) in launches.iter().zip(out.iter_mut()) {
                *o = self.flight(l);
            }
            return;
        };
        let mut idx = Vec::with_capacity(launches.len());
        let mut comps = Vec::with_capacity(launches.len());
        for (i, l) in launches.iter().enumerate() {
            let vx = l.vx_m_s();
            if !hodograph_applies(self.gravity_m_s2, self.rate_per_m, vx, l.vy_m_s()) {
                out[i] = self.flight(l);
            } else if vx == 0.0 {
                out[i] = sane_flight(self, self.drag(), l, self.vertical(l.speed_m_s()));
            } else {
                idx.push(i);
                comps.push((vx, l.vy_m_s()));
            }
        }
        let mut flights = vec![Flight::default(); comps.len()];
        h.flights(self.gravity_m_s2, self.rate_per_m, &comps, &mut flights);
        for (i, f) in idx.into_iter().zip(flights) {
            out[i] = sane_flight(self, self.drag(), &launches[i], f);
        }
    }

    fn flight(&self, launch: &Launch) -> Result<Flight, FlightError> {
        let vx = launch.vx_m_s();
        let (g, b, vy) = (self.gravity_m_s2, self.rate_per_m, launch.vy_m_s());
        let f = if vx == 0.0 {
            self.vertical(launch.speed_m_s())
        } else {
            match self.method {
                QuadraticMethod::Hodograph(h) if hodograph_applies(g, b, vx, vy) => {
                    h.flight(g, b, vx, vy)
                }
                _ => as_flight(self.integrated_to(launch, Catch::at(0.0)))?,
            }
        };
        sane_flight(self, self.drag(), launch, f)
    }

    /// The hodograph (no updraft, its domain), the vertical closed forms (vx = 0, no
    /// updraft), else the integrator on the air-frame state with the ground height's
    /// rate Y' = u_y + updraft.
    fn flight_to(&self, launch: &Launch, catch: Catch) -> Result<PlanarFlight, FlightError> {
        let (g, b, vx, vy) = (
            self.gravity_m_s2,
            self.rate_per_m,
            launch.vx_m_s(),
            launch.vy_m_s(),
        );
        check_downward(launch, catch)?;
        let f = match self.route(launch, catch) {
            Route::Hodograph(h) => h.flight_to(g, b, vx, vy, catch.height_m)?,
            Route::Vertical => self.vertical_to(launch, catch.height_m)?,
            Route::Integrator => self.integrated_to(launch, catch)?,
        };
        sane_flight_to(self, self.drag(), launch, catch, f)
    }

    /// Batched: the hodograph's launches through [`Hodograph::flights_to`], the others
    /// one at a time (each exactly as [`FlightModel::flight_to`]).
    fn flights_to(
        &self,
        launches: &[Launch],
        catches: &[Catch],
        out: &mut [Result<PlanarFlight, FlightError>],
    ) {
        let n = launches.len().min(catches.len()).min(out.len());
        let mut idx = Vec::with_capacity(n);
        let mut comps = Vec::with_capacity(n);
        let mut hodograph = None;
        for i in 0..n {
            let (l, c) = (&launches[i], catches[i]);
            match self.route(l, c) {
                Route::Hodograph(h) if check_downward(l, c).is_ok() => {
                    hodograph = Some(h);
                    idx.push(i);
                    comps.push((l.vx_m_s(), l.vy_m_s(), c.height_m));
                }
                _ => out[i] = self.flight_to(l, c),
            }
        }
        let Some(h) = hodograph else {
            return;
        };
        let mut flights = vec![Ok(PlanarFlight::default()); comps.len()];
        h.flights_to(self.gravity_m_s2, self.rate_per_m, &comps, &mut flights);
        for (i, f) in idx.into_iter().zip(flights) {
            out[i] = f.and_then(|f| sane_flight_to(self, self.drag(), &launches[i], catches[i], f));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::e2;

    /// e₂(x) = e^{-x} - 1 + x against its series written out (x²/2 - x³/6 + x⁴/24, the
    /// next term below 2e-14 relative at x ≤ 1e-4) at small x, where the direct form
    /// loses every digit; against the series summed to 60 terms at x from 0.1 to 3 (the
    /// terms alternate and shrink past n = 3: no cancellation beyond e₂'s own), and the
    /// direct form at 40 (nothing cancels); continuous across the switch at 0.1.
    #[test]
    fn e2_keeps_its_digits() {
        for x in [1e-150, 1e-20, 1e-9, 1e-6, 1e-4] {
            let s = x * x * (0.5 - x / 6.0 + x * x / 24.0);
            assert!((e2(x) / s - 1.0).abs() < 1e-13, "{x}: {} vs {s}", e2(x));
        }
        for x in [0.1f64, 0.5, 3.0] {
            let (mut term, mut sum) = (1.0f64, 0.0);
            for n in 1..60 {
                term *= -x / f64::from(n);
                if n >= 2 {
                    sum += term;
                }
            }
            assert!((e2(x) / sum - 1.0).abs() < 2e-14, "{x}: {} vs {sum}", e2(x));
        }
        assert!((e2(40.0) / ((-40f64).exp() + 39.0) - 1.0).abs() < 1e-15);
        let below = e2(0.1f64.next_down());
        assert!((below / e2(0.1) - 1.0).abs() < 1e-14);
    }
}
