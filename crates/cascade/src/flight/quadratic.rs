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
//!   at vy = 0 (apex) and y = 0 on the way down (landing).
//!
//! A vertical launch (θ = 90°) has a closed form, used by both: with q = v0 sqrt(b/g),
//! t_apex = (v0/g) atan(q)/q, H = (v0²/2g) ln(1 + q²)/q², the fall takes
//! (v0/g) asinh(q)/q, and the landing speed is v0/sqrt(1 + q²).
//!
//! Valid for a smooth ball at Reynolds numbers where C_d is nearly constant
//! (about 1e3 < Re < 2e5 for a sphere); see [`BallDrag`](super::BallDrag) for C_d(Re).

use super::{
    check_gravity, check_tau, sane_flight, Flight, FlightError, FlightModel, Hodograph, Launch,
    State,
};
use crate::integrate::coefficients as co;
use crate::integrate::{Direction, Dop853, OdeSystem, Settings};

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
        quadratic_drag_stages(self.g, self.b, y, h, k);
    }
}

/// `OdeSystem::dop853_stages` for the planar quadratic-drag projectile
/// (x, y, vx, vy)' = (vx, vy, -b |v| vx, -g - b |v| vy), the same stages as
/// the default (plain evaluations of f) up to rounding, on a shorter dependency chain.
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
#[inline(always)]
fn quadratic_drag_stages(g: f64, b: f64, y: &[f64; 4], h: f64, k: &mut [[f64; 4]; 16]) {
    let (vx, vy) = (y[2], y[3]);
    let ha = h * co::A1[0].1;
    let (mut px, mut py) = (vx + ha * k[0][2], vy + ha * k[0][3]);
    let mut q = px * px + py * py;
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
            let kk = (wx * wx + wy * wy) + (hab * q) * (hab * q);
            let ll = 2.0 * hab * (wx * px + wy * py);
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

/// A position-independent (x, y, vx, vy) system in the flight's own units: speeds in
/// V, times in V/g, lengths in V²/g, where V is the launch speed u0 or, under strong
/// drag (q = u0 sqrt(b/g) > 1), the terminal speed sqrt(g/b) = u0/q that the descent
/// keeps (see [`scales`]). Gravity is then 1, so the integrator's tolerances mean the same for a throw
/// on an asteroid and on the Sun.
struct Scaled<'a, S> {
    inner: &'a S,
    /// u0/g, s.
    time_s: f64,
    /// u0, m/s.
    speed_m_s: f64,
    /// u0²/g, m.
    length_m: f64,
}

impl<S: OdeSystem<[f64; 4]>> OdeSystem<[f64; 4]> for Scaled<'_, S> {
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        let (l, v) = (self.length_m, self.speed_m_s);
        let f = self
            .inner
            .rhs(t * self.time_s, &[y[0] * l, y[1] * l, y[2] * v, y[3] * v]);
        let a = self.time_s / v;
        [y[2], y[3], f[2] * a, f[3] * a]
    }
}

/// The flight in the flight's own units (see [`Scaled`]) back in SI.
fn unscaled(f: Flight, time_s: f64, length_m: f64, speed_m_s: f64) -> Flight {
    Flight {
        flight_time_s: f.flight_time_s * time_s,
        apex_time_s: f.apex_time_s * time_s,
        apex_height_m: f.apex_height_m * length_m,
        range_m: f.range_m * length_m,
        landing_speed_m_s: f.landing_speed_m_s * speed_m_s,
        landing_angle_rad: f.landing_angle_rad,
    }
}

/// The settings in the flight's own units: the largest step divided by the time scale.
fn scaled_settings(settings: Settings, time_s: f64) -> Settings {
    settings
        .with_max_step(settings.max_step() / time_s)
        .unwrap_or(settings)
}

/// The scales (V, V/g, V²/g) of [`Scaled`] for a launch at u0 under drag rate b (1/m):
/// V = u0, or u0/q when q = u0 sqrt(b/g) > 1. Where SI units already suit the flight
/// (time and length scales within [1e-3, 1e3]) they are kept, (1, 1, 1): the
/// integration is then exactly the unscaled one.
fn scales(u0: f64, g: f64, b: f64) -> (f64, f64, f64) {
    let v = u0 / (u0 * (b / g).sqrt()).max(1.0);
    let (t, l) = (v / g, v / g * v);
    if (1e-3..=1e3).contains(&t) && (1e-3..=1e3).contains(&l) {
        (1.0, 1.0, 1.0)
    } else {
        (v, t, l)
    }
}

/// Flight by integration of any position-independent (x, y, vx, vy) system that starts
/// upward: the apex is the event vy = 0 (falling), the landing the event y = 0
/// (falling). Integrated in the flight's own units (see [`Scaled`]) for a drag rate
/// near `b_per_m` at launch; the tolerances are relative to those units.
pub(crate) fn integrate_flight<S: OdeSystem<[f64; 4]>>(
    sys: &S,
    launch: &Launch,
    g: f64,
    b_per_m: f64,
    settings: Settings,
) -> Result<Flight, FlightError> {
    let (v, time_s, length_m) = scales(launch.speed_m_s(), g, b_per_m);
    let scaled = Scaled {
        inner: sys,
        time_s,
        speed_m_s: v,
        length_m,
    };
    let (vx, vy) = (launch.vx_m_s() / v, launch.vy_m_s() / v);
    let g_scaled = g * time_s / v;
    let f = flight_from(&scaled, vx, vy, g_scaled, scaled_settings(settings, time_s))
        .map_err(|e| scale_error(e, time_s))?;
    Ok(unscaled(f, time_s, length_m, v))
}

/// A search time in the flight's own units back in seconds.
fn scale_error(e: FlightError, time_s: f64) -> FlightError {
    match e {
        FlightError::NoLanding { searched_s } => FlightError::NoLanding {
            searched_s: searched_s * time_s,
        },
        e => e,
    }
}

/// The quadratic-drag flight by the integrator in the flight's own units (see
/// [`Scaled`]), where the drag rate becomes dimensionless, b V²/g (and the fast stage
/// kernel applies).
fn integrate_quadratic(
    g: f64,
    b: f64,
    launch: &Launch,
    settings: Settings,
) -> Result<Flight, FlightError> {
    let (v, time_s, length_m) = scales(launch.speed_m_s(), g, b);
    let g_scaled = g * time_s / v;
    let rhs = QuadraticRhs {
        g: g_scaled,
        b: b * length_m,
    };
    let (vx, vy) = (launch.vx_m_s() / v, launch.vy_m_s() / v);
    let f = flight_from(&rhs, vx, vy, g_scaled, scaled_settings(settings, time_s))
        .map_err(|e| scale_error(e, time_s))?;
    Ok(unscaled(f, time_s, length_m, v))
}

fn hodograph_applies(g: f64, b: f64, vx: f64, vy: f64) -> bool {
    Hodograph::applies(g, b, vx, vy)
}

fn flight_from<S: OdeSystem<[f64; 4]>>(
    sys: &S,
    vx0: f64,
    vy0: f64,
    g: f64,
    settings: Settings,
) -> Result<Flight, FlightError> {
    // Drag only shortens the flight: the ideal flight time bounds the search.
    let t_ideal = 2.0 * vy0 / g;
    let t_end = 2.0 * t_ideal;
    let settings = settings.capped_max_step(0.25 * t_ideal);
    // First step from the flight's own time scale (a twentieth of the ideal flight at
    // 1e-11, scaled as tol^(1/8) like the steps themselves) instead of the generic
    // heuristic, whose tiny first step costs nearly a whole extra step.
    // (A launch so slow that this underflows takes the heuristic.)
    let h0 = Some(0.05 * t_ideal * (settings.rtol() / 1e-11).powf(0.125))
        .filter(|h| h.is_finite() && *h > 0.0);
    let mut rk = Dop853::with_first_step(sys, 0.0, [0.0, 0.0, vx0, vy0], t_end, settings, h0)?;
    let (t_apex, apex) = rk
        .advance_to_crossing(3, 0.0, Direction::Falling, t_end)?
        .ok_or(FlightError::NoLanding { searched_s: t_end })?;
    let (t_land, land) = rk
        .advance_to_crossing(1, 0.0, Direction::Falling, t_end)?
        .ok_or(FlightError::NoLanding { searched_s: t_end })?;
    Ok(Flight {
        flight_time_s: t_land,
        apex_time_s: t_apex,
        apex_height_m: apex[1],
        range_m: land[0],
        landing_speed_m_s: land[2].hypot(land[3]),
        landing_angle_rad: (-land[3]).atan2(land[2]),
    })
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
                QuadraticMethod::Hodograph(_) => integrate_quadratic(g, b, launch, self.settings)?,
                QuadraticMethod::Integrator(s) => integrate_quadratic(g, b, launch, s)?,
            }
        };
        sane_flight(self, self.drag(), launch, f)
    }
}
