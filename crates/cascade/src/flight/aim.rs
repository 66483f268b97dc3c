//! Aiming, the boundary-value problem: the launch velocity that carries a ball from a
//! release point to a target point in a given flight time ([`Space::aim`]), and the (up
//! to two) launches of a given speed that reach it ([`Space::aim_at_speed`]).
//!
//! In the frame of the air the target moves: a ball at `to` at time T in the ground frame
//! is at Δ = to - from - w T relative to the release in the air's frame, where it flies
//! without wind in the vertical plane of Δ's horizontal part. So every aim is a planar
//! one: horizontal distance d = |Δ_h| and rise Δ_y in time T.
//!
//! Where drag acts on each component separately (ideal, linear drag), the position at T
//! is linear in the launch velocity and the aim is closed form: v0x = the horizontal
//! speed that covers d in T ([`FlightModel::horizontal_speed_for_range`]) and v0y = the
//! one that covers Δ_y plus the one whose flight back to release height lasts T
//! ([`FlightModel::vertical_speed_for_flight_time`]).
//!
//! Where it acts along the velocity, a = -g ŷ - D(|u|) u ([`DragLaw`]: quadratic drag,
//! a ball with a Reynolds-dependent C_d), the aim is Newton's method on the planar launch
//! p = (u_h, u_y). Its Jacobian ∂(x, y)(T)/∂p is exact: the variational equations
//!
//! ```text
//! d/dt ∂r/∂p = ∂u/∂p,   d/dt ∂u/∂p = J ∂u/∂p,   J = -(D I + D' u uᵀ/|u|)
//! ```
//!
//! (D' = dD/d|u|; quadratic drag D = b|u|, D' = b) integrated alongside the flight
//! ([`DragLaw::sensitivity`]). The residual of each iterate is the model's own re-flown
//! miss ([`Space::miss`], through [`FlightModel::state`]), so the launch returned hits by
//! the very flight that checks it, and its `miss_m` is that flight's. The Jacobian only
//! sets how fast Newton converges, so it is integrated at a looser tolerance (1e-8
//! relative, in the flight's own units): its error multiplies the error at each step.
//! The start is the linear-drag closed form with the rate D that the ideal launch meets
//! on average ([`start`]): with juggling drag it is 1e-4 to 1e-3 off, the first step
//! (from the first variational flight's own end point, at 1e-6) brings that to ~1e-8 and
//! the second to the integrator's own precision, so a juggling aim costs two variational
//! flights and two flights of the model. Steps that do not shrink the miss are halved.
//!
//! At a given speed u0, the fixed-time aim gives the speed U(T) that a flight time T
//! needs; the launches of speed u0 are the roots of U(T) = u0, one on each side of the
//! flight time T* that needs the least speed (the low, flat throw and the high lob). For
//! the ideal model they are closed form (a quadratic in T²); with air Brent's method
//! finds them, which holds for every model and wind.

use super::space::{check_vec3, Launch3, Space, Vec3};
use super::{Air, Ball, FlightError, FlightModel, Launch, LinearDrag, State};
use crate::integrate::{integrate, Settings};
use crate::param::{rounded_number, short_number, Param};
use crate::roots::Bracket;
use serde::Serialize;

/// An aimed launch and how well it hits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Aim {
    /// The launch velocity [vx, vy, vz], m/s.
    pub launch_velocity_m_s: Vec3,
    /// Its speed, m/s.
    pub speed_m_s: f64,
    /// Its elevation above the horizontal, degrees.
    pub elevation_deg: f64,
    /// Its azimuth from +x toward +z, degrees in [0, 360).
    pub azimuth_deg: f64,
    /// Distance from the target when the launch is flown again, m.
    pub miss_m: f64,
    /// Iterations of the solver (0: closed form).
    pub iterations: u32,
}

/// One of the (up to two) launches of a given speed that reach a point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AimAtSpeed {
    /// The launch velocity [vx, vy, vz], m/s.
    pub launch_velocity_m_s: Vec3,
    /// Elevation, degrees.
    pub elevation_deg: f64,
    /// Azimuth, degrees in [0, 360).
    pub azimuth_deg: f64,
    /// Flight time to the point, s.
    pub flight_time_s: f64,
    /// Distance from the target when the launch is flown again, m.
    pub miss_m: f64,
}

/// Why no launch reaches a target ([`FlightError::AimUnreachable`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum AimFailure {
    /// The launch would need a speed outside [`Param::LaunchSpeed`]'s range.
    NeedsSpeed {
        /// The speed it needs (relative to the air under wind), m/s, or a lower bound of
        /// it (`at_least`): with quadratic drag of rate b, covering a distance s
        /// (horizontally, or upward) in time T needs at least (e^{bs} - 1)/(bT).
        speed_m_s: f64,
        /// Whether `speed_m_s` is a lower bound only.
        at_least: bool,
    },
    /// The speed given is below the least speed that reaches the target at any flight
    /// time.
    TooSlow {
        /// The least speed that reaches it, m/s.
        least_speed_m_s: f64,
        /// The flight time at that speed, s.
        flight_time_s: f64,
    },
    /// Newton's method stopped without hitting the target.
    NotConverged {
        /// Newton steps taken.
        iterations: u32,
        /// The smallest re-flown miss reached, m.
        miss_m: f64,
        /// The fastest launch (relative to the air) a Newton step asked for, m/s, where
        /// that is beyond the launch speed's range: then the target most likely needs it
        /// (a long flight against strong drag must climb high, and the height grows only
        /// like ln(speed)).
        asked_speed_m_s: Option<f64>,
    },
}

impl FlightError {
    pub(super) fn aim_message(&self) -> String {
        let FlightError::AimUnreachable {
            from_m,
            to_m,
            flight_time_s,
            speed_m_s,
            reason,
        } = self
        else {
            return String::new();
        };
        let n = short_number;
        // computed speeds and misses to 7 digits (the inputs are echoed exactly)
        let r7 = |v: f64| rounded_number(v, 7);
        let p = |v: &Vec3| format!("({}, {}, {})", n(v[0]), n(v[1]), n(v[2]));
        let how = match (flight_time_s, speed_m_s) {
            (Some(t), _) => format!(" in {} s", n(*t)),
            (None, Some(u)) => format!(" at {} m/s", n(*u)),
            (None, None) => String::new(),
        };
        let range = Param::LaunchSpeed
            .range()
            .describe(Param::LaunchSpeed.unit());
        let why = match *reason {
            AimFailure::NeedsSpeed {
                speed_m_s,
                at_least,
            } if speed_m_s.is_finite() => format!(
                "it needs a launch speed of {}{} m/s, and a launch speed must be {range}",
                if at_least { "at least " } else { "" },
                r7(speed_m_s),
            ),
            AimFailure::NeedsSpeed { .. } => format!(
                "it needs a launch speed beyond every number, and a launch speed must be {range}"
            ),
            AimFailure::TooSlow {
                least_speed_m_s,
                flight_time_s,
            } => format!(
                "the least launch speed that reaches it is {} m/s (in {} s)",
                r7(least_speed_m_s),
                r7(flight_time_s)
            ),
            AimFailure::NotConverged {
                iterations,
                miss_m,
                asked_speed_m_s,
            } => format!(
                "Newton's method did not converge in {iterations} steps (it still misses by {} m){}",
                r7(miss_m),
                asked_speed_m_s
                    .map(|u| format!(
                        ": its steps ask for launch speeds up to {} m/s, and a launch speed must be {range}",
                        r7(u)
                    ))
                    .unwrap_or_default()
            ),
        };
        format!(
            "cannot aim from {} m to {} m{how}: {why}",
            p(from_m),
            p(to_m)
        )
    }
}

/// A drag acting along the air-relative velocity u: a = -g ŷ - D(|u|) u, D in 1/s
/// ([`FlightModel::drag_law`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DragLaw {
    /// Quadratic drag of a constant rate b (1/m): D(v) = b v.
    Quadratic {
        /// The rate b, 1/m.
        rate_per_m: f64,
    },
    /// A physical ball in air: D(v) = ρ C_d(Re(v)) A v / (2m) ([`super::BallDrag`]).
    Ball {
        /// The ball.
        ball: Ball,
        /// The air.
        air: Air,
    },
}

/// A planar state and its sensitivities to the launch velocity
/// ([`DragLaw::sensitivity`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The state (x, y, vx, vy) at τ.
    pub state: State,
    /// ∂(x, y, vx, vy)/∂(vx0, vy0): row i is component i of the state, column j the
    /// launch component (0: horizontal, 1: vertical); lengths per velocity are seconds.
    pub jacobian: [[f64; 2]; 4],
}

/// Relative and absolute tolerance of the variational flights that give Newton's
/// Jacobian (in the flight's own units: times in T, speeds in the launch speed). Its
/// relative error multiplies the error at each step, so the convergence stays quadratic
/// down to the integrator's precision (on juggling aims the second step lands within
/// 2e-15 of the length u0 T, where 1e-6 here leaves a fifth of them at 1e-13 and a
/// third step).
const JACOBIAN_TOL: f64 = 1e-8;

/// The tolerance of the first variational flight, whose end point also gives the first
/// residual: the start is ~1e-3 off, so the step it gives is ~C·1e-6 off either way.
const FIRST_STEP_TOL: f64 = 1e-6;

pub(crate) fn tolerance(tol: f64) -> Settings {
    Settings::default()
        .with_tolerance(tol, tol)
        .expect("the aim's tolerances are in range")
}

/// Newton converged when the re-flown miss is below this times a bound of the flight's
/// path length ([`DragLaw::path_length_bound`]; u0 T + g T²/2 where drag is light): the
/// level of the integrator's own error at its default tolerance.
const MISS_TOL: f64 = 1e-13;

/// A miss still accepted (relative, as [`MISS_TOL`]) when Newton's steps fall to the
/// integrator's rounding level without reaching [`MISS_TOL`].
const MISS_FLOOR: f64 = 1e-10;

/// Most Newton steps.
const MAX_ITERATIONS: u32 = 30;

impl DragLaw {
    /// D(v) (1/s) and dD/dv (1/m) at speed v ≥ 0, m/s.
    pub fn rate_and_slope(&self, speed_m_s: f64) -> (f64, f64) {
        match self {
            DragLaw::Quadratic { rate_per_m } => (rate_per_m * speed_m_s, *rate_per_m),
            DragLaw::Ball { ball, air } => ball.drag_per_s_and_slope(air, speed_m_s),
        }
    }

    /// An upper bound of the path length (m) of any flight under gravity g (m/s²) and
    /// this drag that starts at air speed `speed_m_s` and lasts `t_s`: the scale of the
    /// positions whose rounding bounds how closely an aim can hit. Without drag the speed
    /// is at most u0 + g t, so L ≤ u0 t + ½ g t². The speed obeys d|u|/dt = -g û_y - D|u|
    /// ≤ g - D|u|, so with D(v) ≥ b v it stays below u0/(1 + b u0 t) + v_t (v_t = √(g/b),
    /// which solves that bound with equality or more) and L ≤ ln(1 + b u0 t)/b + v_t t;
    /// with D(v) ≥ λ it stays below the solution of u' = g - λ u, and L ≤ (u0 - g/λ)(1 -
    /// e^{-λt})/λ + g t/λ. The least of the three: with heavy drag the drag-free ½ g t²
    /// can exceed the flight by orders of magnitude.
    pub fn path_length_bound(&self, gravity_m_s2: f64, speed_m_s: f64, t_s: f64) -> f64 {
        let (g, u0, t) = (gravity_m_s2, speed_m_s, t_s);
        let (lin, quad) = match self {
            DragLaw::Quadratic { rate_per_m } => (0.0, *rate_per_m),
            DragLaw::Ball { ball, air } => ball.least_drag(air),
        };
        let mut bound = u0 * t + 0.5 * g * t * t;
        if quad > 0.0 {
            bound = bound.min((quad * u0 * t).ln_1p() / quad + (g / quad).sqrt() * t);
        }
        if lin > 0.0 {
            let decayed = -(-lin * t).exp_m1();
            bound = bound.min((u0 - g / lin) * decayed / lin + g * t / lin);
        }
        bound
    }

    /// The state at τ ≥ 0 ([`Param::ShiftedTime`]) of the planar air-relative `launch`
    /// under gravity g (m/s², [`Param::Gravity`]) and this drag, and its exact
    /// sensitivities to the launch velocity, by the variational equations integrated
    /// alongside the flight with `settings` (tolerances relative to the flight's own
    /// units: times in τ, speeds in the launch speed).
    pub fn sensitivity(
        &self,
        gravity_m_s2: f64,
        launch: &Launch,
        tau_s: f64,
        settings: Settings,
    ) -> Result<Sensitivity, FlightError> {
        let g = Param::Gravity.check(gravity_m_s2)?;
        let tau = Param::ShiftedTime.check(tau_s)?;
        self.sensitivity_of(g, [launch.vx_m_s(), launch.vy_m_s()], tau, settings)
    }

    /// [`DragLaw::sensitivity`] of a launch velocity of any sign, unchecked.
    fn sensitivity_of(
        &self,
        g: f64,
        u0: [f64; 2],
        tau: f64,
        settings: Settings,
    ) -> Result<Sensitivity, FlightError> {
        let mut jacobian = [[0.0; 2]; 4];
        jacobian[2] = [1.0, 0.0];
        jacobian[3] = [0.0, 1.0];
        if tau == 0.0 {
            return Ok(Sensitivity {
                state: State {
                    x_m: 0.0,
                    y_m: 0.0,
                    vx_m_s: u0[0],
                    vy_m_s: u0[1],
                },
                jacobian,
            });
        }
        // the flight's own units: time τ, speed V, length V τ
        let v = u0[0].hypot(u0[1]).max(g * tau);
        let gs = g * tau / v;
        let w0 = [u0[0] / v, u0[1] / v];
        let y = match *self {
            DragLaw::Quadratic { rate_per_m } => {
                let beta = rate_per_m * v * tau;
                variational(|s| (beta * s, beta), gs, w0, settings)?
            }
            DragLaw::Ball { ball, air } => variational(
                |s| {
                    let (d, slope) = ball.drag_per_s_and_slope(&air, v * s);
                    (d * tau, slope * v * tau)
                },
                gs,
                w0,
                settings,
            )?,
        };
        let state = State {
            x_m: y[0] * v * tau,
            y_m: y[1] * v * tau,
            vx_m_s: y[2] * v,
            vy_m_s: y[3] * v,
        };
        // ∂X/∂W0 = ∂x/∂u0 / τ, ∂U/∂W0 = ∂u/∂u0
        for (j, base) in [4, 8].into_iter().enumerate() {
            jacobian[0][j] = y[base] * tau;
            jacobian[1][j] = y[base + 1] * tau;
            jacobian[2][j] = y[base + 2];
            jacobian[3][j] = y[base + 3];
        }
        Ok(Sensitivity { state, jacobian })
    }
}

/// The dimensionless flight X' = U, U' = -G ŷ - k(|U|) U from (0, W0) over unit time with
/// its sensitivities to W0: the state is [X, Y, Ux, Uy, then ∂(X, Y, Ux, Uy)/∂W0x, then
/// ∂/∂W0y], `drag(s)` gives (k(s), k'(s)).
fn variational<F: Fn(f64) -> (f64, f64)>(
    drag: F,
    gs: f64,
    w0: [f64; 2],
    settings: Settings,
) -> Result<[f64; 12], FlightError> {
    let sys = |_t: f64, y: &[f64; 12]| {
        let (ux, uy) = (y[2], y[3]);
        let s = (ux * ux + uy * uy).sqrt();
        let (k, kp) = drag(s);
        // J = -(k I + k' u uᵀ/s), whose second term is O(s): none at u = 0
        let c = if s > 0.0 { kp / s } else { 0.0 };
        let (cx, cy) = (c * ux, c * uy);
        let (jxx, jxy, jyy) = (-(k + cx * ux), -(cx * uy), -(k + cy * uy));
        [
            ux,
            uy,
            -k * ux,
            -gs - k * uy,
            y[6],
            y[7],
            jxx * y[6] + jxy * y[7],
            jxy * y[6] + jyy * y[7],
            y[10],
            y[11],
            jxx * y[10] + jxy * y[11],
            jxy * y[10] + jyy * y[11],
        ]
    };
    let y0 = [
        0.0, 0.0, w0[0], w0[1], 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ];
    Ok(integrate(&sys, 0.0, y0, 1.0, settings)?)
}

/// The start of Newton's method for a planar aim (distance d, rise, time T): the
/// linear-drag closed form with the rate D(s̄) at the mean speed s̄ of the ideal launch's
/// flight, whose error is second order in the drag's variation along the flight.
///
/// s̄ = (1/T) ∫ |u| dt along the ideal flight u(t) = (a, c - g t) is the mean of
/// sqrt(a² + v²) over v from c - gT to c, in closed form:
/// F(v) = (v sqrt(a² + v²) + a² asinh(v/a))/2, s̄ = (F(c) - F(c - gT))/(gT).
pub(crate) fn start(law: &DragLaw, g: f64, t: f64, d: f64, rise: f64) -> [f64; 2] {
    let (a, c) = (d / t, rise / t + 0.5 * g * t);
    let f = |v: f64| {
        let r = a.hypot(v);
        // a² asinh(v/a) = a² ln((v + r)/a), → 0 as a → 0
        let ash = if a == 0.0 {
            0.0
        } else {
            a * a * (v / a).asinh()
        };
        0.5 * (v * r + ash)
    };
    let gt = g * t;
    let mean = (f(c) - f(c - gt)) / gt;
    // (only a start: a mean lost to rounding falls back to the launch speed)
    let mean = if mean.is_finite() && mean > 0.0 {
        mean
    } else {
        a.hypot(c)
    };
    let (lam, _) = law.rate_and_slope(mean);
    match LinearDrag::new(g, lam.clamp(0.0, Param::LinearDrag.range().max)) {
        Ok(lin) => match (
            lin.horizontal_speed_for_range(t, d),
            lin.horizontal_speed_for_range(t, rise),
            lin.vertical_speed_for_flight_time(t),
        ) {
            (Some(h), Some(r), Some(up)) if (h + r + up).is_finite() => [h, r + up],
            _ => [a, c],
        },
        Err(_) => [a, c],
    }
}

/// The least air-relative launch speed that covers `d` horizontally and `rise` (if
/// upward) in time T against quadratic drag of rate b: along each of these the drag
/// decelerates at least by b u², so in time T the ball covers at most ln(1 + b u T)/b,
/// and u ≥ (e^{bs} - 1)/(bT) for a distance s.
fn quadratic_lower_bound(b: f64, t: f64, d: f64, rise: f64) -> f64 {
    let need = |s: f64| {
        if s <= 0.0 {
            0.0
        } else if b * s < 1e-300 {
            s / t
        } else {
            (b * s).exp_m1() / (b * t)
        }
    };
    need(d).hypot(need(rise))
}

/// The planar problem of an aim: the air-frame target Δ (m), its horizontal distance d
/// and direction, in time T.
struct Planar {
    delta: Vec3,
    d: f64,
    dir: [f64; 2],
}

fn norm(v: Vec3) -> f64 {
    v[0].hypot(v[1]).hypot(v[2])
}

impl<M: FlightModel> Space<M> {
    /// The launch that carries a ball from `from_m` to `to_m` (points in space, each
    /// coordinate in [`Param::Position`]'s range) in `flight_time_s` ([`Param::FlightTime`]):
    /// in closed form for ideal and linear drag, by Newton's method with the exact
    /// Jacobian for a drag along the velocity ([`FlightModel::drag_law`]; see the module
    /// docs). A target that no launch in the launch speed's range reaches in that time,
    /// or one Newton does not converge to, is a [`FlightError::AimUnreachable`].
    pub fn aim(&self, from_m: Vec3, to_m: Vec3, flight_time_s: f64) -> Result<Aim, FlightError> {
        check_vec3(Param::Position, from_m)?;
        check_vec3(Param::Position, to_m)?;
        let t = Param::FlightTime.check(flight_time_s)?;
        let pl = self.planar(from_m, to_m, t);
        let m = self.model();
        let unreachable = |reason| FlightError::AimUnreachable {
            from_m,
            to_m,
            flight_time_s: Some(t),
            speed_m_s: None,
            reason,
        };
        let closed = match (
            m.horizontal_speed_for_range(t, pl.d),
            m.horizontal_speed_for_range(t, pl.delta[1]),
            m.vertical_speed_for_flight_time(t),
        ) {
            (Some(uh), Some(rise), Some(up)) => Some([uh, rise + up]),
            _ => None,
        };
        let (v, miss_m, iterations) = match (closed, m.drag_law()) {
            (Some(p), _) => {
                let v = self.ground(&pl, p);
                let launch = self.launch(v).map_err(unreachable)?;
                let miss_m = self.miss(&launch, from_m, to_m, t)?;
                // the closed form is exact up to rounding: a miss beyond it (a NaN, say)
                // is an answer the model cannot represent, not an aim
                let scale = norm([p[0], p[1], 0.0]) * t + 0.5 * m.gravity_m_s2() * t * t;
                if miss_m.is_nan() || miss_m > MISS_FLOOR * scale {
                    return Err(unreachable(AimFailure::NotConverged {
                        iterations: 0,
                        miss_m,
                        asked_speed_m_s: None,
                    }));
                }
                (v, miss_m, 0)
            }
            (None, Some(law)) => self.newton(&law, &pl, from_m, to_m, t, unreachable)?,
            (None, None) => {
                return Err(FlightError::Unsupported {
                    model: m.name(),
                    what: "aiming",
                })
            }
        };
        let launch = self.launch(v).map_err(unreachable)?;
        Ok(Aim {
            launch_velocity_m_s: v,
            speed_m_s: launch.speed_m_s(),
            elevation_deg: launch.elevation_deg(),
            azimuth_deg: launch.azimuth_deg(),
            miss_m,
            iterations,
        })
    }

    /// The planar problem of an aim from `from_m` to `to_m` in `t`.
    fn planar(&self, from_m: Vec3, to_m: Vec3, t: f64) -> Planar {
        let w = self.wind_m_s();
        let delta = [
            to_m[0] - from_m[0] - w[0] * t,
            to_m[1] - from_m[1] - w[1] * t,
            to_m[2] - from_m[2] - w[2] * t,
        ];
        let d = delta[0].hypot(delta[2]);
        let dir = if d == 0.0 {
            [1.0, 0.0]
        } else {
            [delta[0] / d, delta[2] / d]
        };
        Planar { delta, d, dir }
    }

    /// The ground launch velocity of the planar air-relative launch p = (u_h, u_y).
    fn ground(&self, pl: &Planar, p: [f64; 2]) -> Vec3 {
        let w = self.wind_m_s();
        [
            pl.dir[0] * p[0] + w[0],
            p[1] + w[1],
            pl.dir[1] * p[0] + w[2],
        ]
    }

    /// The launch of velocity `v`, or why there is none: a speed (here or relative to
    /// the air) outside the launch speed's range.
    fn launch(&self, v: Vec3) -> Result<Launch3, AimFailure> {
        let w = self.wind_m_s();
        let air = norm([v[0] - w[0], v[1] - w[1], v[2] - w[2]]);
        let range = Param::LaunchSpeed.range();
        for s in [norm(v), air] {
            if !range.contains(s) {
                return Err(AimFailure::NeedsSpeed {
                    speed_m_s: s,
                    at_least: false,
                });
            }
        }
        Launch3::from_velocity(v).map_err(|_| AimFailure::NeedsSpeed {
            speed_m_s: norm(v),
            at_least: false,
        })
    }

    /// Newton's method on the planar launch (module docs): the ground launch velocity,
    /// its re-flown miss and the Newton steps taken.
    fn newton(
        &self,
        law: &DragLaw,
        pl: &Planar,
        from_m: Vec3,
        to_m: Vec3,
        t: f64,
        unreachable: impl Fn(AimFailure) -> FlightError,
    ) -> Result<(Vec3, f64, u32), FlightError> {
        let g = self.model().gravity_m_s2();
        if let DragLaw::Quadratic { rate_per_m } = *law {
            let least = quadratic_lower_bound(rate_per_m, t, pl.d, pl.delta[1]);
            if least > Param::LaunchSpeed.range().max {
                return Err(unreachable(AimFailure::NeedsSpeed {
                    speed_m_s: least,
                    at_least: true,
                }));
            }
        }
        // the re-flown error vector and its length
        let flown = |p: [f64; 2]| -> Result<(Vec3, f64), FlightError> {
            let launch = self.launch(self.ground(pl, p)).map_err(&unreachable)?;
            let e = self.miss_vector(&launch, from_m, to_m, t)?;
            Ok((e, norm(e)))
        };
        // the rounding of the flown positions is relative to the flight's path length
        let scale = |p: [f64; 2]| law.path_length_bound(g, p[0].hypot(p[1]), t);
        let jac_settings = tolerance(JACOBIAN_TOL);
        let max_speed = Param::LaunchSpeed.range().max;
        let mut asked: Option<f64> = None;
        let not_converged = |iterations, miss_m, asked_speed_m_s| {
            unreachable(AimFailure::NotConverged {
                iterations,
                miss_m,
                asked_speed_m_s,
            })
        };
        // The first step from the variational flight's own end point: its error
        // (~FIRST_STEP_TOL) is far below the start's, so the step is as good as from the
        // model's flight, and one flight is saved. Kept if it shrinks the miss.
        let mut p = start(law, g, t, pl.d, pl.delta[1]);
        let first = law.sensitivity_of(g, p, t, tolerance(FIRST_STEP_TOL))?;
        let r0 = [first.state.x_m - pl.d, first.state.y_m - pl.delta[1]];
        let mut iterations = 1;
        let mut stepped = None;
        if let Some(step) = newton_step(&first.jacobian, r0) {
            let q = [p[0] + step[0], p[1] + step[1]];
            if let Ok((e, m)) = flown(q) {
                if m < r0[0].hypot(r0[1]) {
                    (p, stepped) = (q, Some((e, m)));
                }
            }
        }
        let (mut e, mut miss) = match stepped {
            Some(em) => em,
            None => flown(p)?,
        };
        while miss > MISS_TOL * scale(p) {
            if iterations == MAX_ITERATIONS || !miss.is_finite() {
                return Err(not_converged(iterations, miss, asked));
            }
            iterations += 1;
            let j = law.sensitivity_of(g, p, t, jac_settings)?.jacobian;
            let r = [e[0] * pl.dir[0] + e[2] * pl.dir[1], e[1]];
            let Some(step) = newton_step(&j, r) else {
                return Err(not_converged(iterations, miss, asked));
            };
            let full = [p[0] + step[0], p[1] + step[1]];
            let speed = norm(self.ground(pl, full)).max(full[0].hypot(full[1]));
            if speed > max_speed {
                asked = Some(asked.map_or(speed, |a| a.max(speed)));
            }
            // halve a step that does not shrink the miss
            let mut alpha = 1.0;
            loop {
                let q = [p[0] + alpha * step[0], p[1] + alpha * step[1]];
                if let Ok((e2, m2)) = flown(q) {
                    if m2 < miss {
                        (p, e, miss) = (q, e2, m2);
                        break;
                    }
                }
                if alpha * step[0].hypot(step[1]) <= 1e-14 * p[0].hypot(p[1]) {
                    // at the integrator's rounding: no step improves on p
                    if miss <= MISS_FLOOR * scale(p) {
                        return Ok((self.ground(pl, p), miss, iterations));
                    }
                    return Err(not_converged(iterations, miss, asked));
                }
                alpha *= 0.5;
            }
        }
        Ok((self.ground(pl, p), miss, iterations))
    }

    /// The (up to two) launches of `speed_m_s` ([`Param::LaunchSpeed`]) that carry a ball
    /// from `from_m` to `to_m` ([`Param::Position`]), ordered by elevation: the low, flat
    /// throw first, then the high lob. For the ideal model in closed form; with air, the
    /// roots of U(T) = u0 by Brent's method, where U(T) is the speed of the fixed-time aim
    /// (see the module docs), for every drag and wind. A target straight above or below
    /// the release is thrown straight up (or down); the release point itself only by the
    /// lob, up and back. A speed below the least that reaches the target is a
    /// [`FlightError::AimUnreachable`] that names that least speed.
    pub fn aim_at_speed(
        &self,
        from_m: Vec3,
        to_m: Vec3,
        speed_m_s: f64,
    ) -> Result<Vec<AimAtSpeed>, FlightError> {
        check_vec3(Param::Position, from_m)?;
        check_vec3(Param::Position, to_m)?;
        let u0 = Param::LaunchSpeed.check(speed_m_s)?;
        let too_slow = |least_speed_m_s, flight_time_s| FlightError::AimUnreachable {
            from_m,
            to_m,
            flight_time_s: None,
            speed_m_s: Some(u0),
            reason: AimFailure::TooSlow {
                least_speed_m_s,
                flight_time_s,
            },
        };
        let times = if self.model().feels_air() {
            self.times_at_speed(from_m, to_m, u0, too_slow)?
        } else {
            ideal_times_at_speed(self.model().gravity_m_s2(), from_m, to_m, u0)
                .map_err(|(least, t)| too_slow(least, t))?
        };
        let mut out = Vec::with_capacity(2);
        for t in times {
            let a = self.aim(from_m, to_m, t)?;
            out.push(AimAtSpeed {
                launch_velocity_m_s: a.launch_velocity_m_s,
                elevation_deg: a.elevation_deg,
                azimuth_deg: a.azimuth_deg,
                flight_time_s: t,
                miss_m: a.miss_m,
            });
        }
        // (straight up, the shorter flight first: it meets the target on the way up)
        out.sort_by(|a, b| {
            (a.elevation_deg.total_cmp(&b.elevation_deg))
                .then(a.flight_time_s.total_cmp(&b.flight_time_s))
        });
        Ok(out)
    }

    /// The flight times T with U(T) = u0 for a model with air (see
    /// [`Space::aim_at_speed`]), searched on ln T.
    fn times_at_speed(
        &self,
        from_m: Vec3,
        to_m: Vec3,
        u0: f64,
        too_slow: impl Fn(f64, f64) -> FlightError,
    ) -> Result<Vec<f64>, FlightError> {
        let g = self.model().gravity_m_s2();
        // ln(U(T)/u0), a needed speed outside the range counted as that speed (and so the
        // speed a Newton that did not converge asked for beyond the range)
        let reach = norm([
            to_m[0] - from_m[0],
            to_m[1] - from_m[1],
            to_m[2] - from_m[2],
        ]);
        let f = |ln_t: f64| -> Result<f64, FlightError> {
            let t = ln_t.exp();
            // beyond the times a double holds: U → ∞ both ways (the release point
            // itself, U → 0 as T → 0, is not searched there)
            if t == 0.0 || !t.is_finite() {
                return Ok(700.0);
            }
            let u = match self.aim(from_m, to_m, t) {
                Ok(a) => a.speed_m_s,
                Err(FlightError::AimUnreachable {
                    reason:
                        AimFailure::NeedsSpeed { speed_m_s, .. }
                        | AimFailure::NotConverged {
                            asked_speed_m_s: Some(speed_m_s),
                            ..
                        },
                    ..
                }) => speed_m_s,
                Err(e) => return Err(e),
            };
            Ok((u / u0).ln().clamp(-700.0, 700.0))
        };
        // a flight time whose aim is slow enough: the ideal's least-speed time
        // sqrt(2R/g), or the lob's 2u0/g for the release point itself; else the least
        // speed by a golden-section search
        let mut mid = if reach > 0.0 {
            (2.0 * reach / g).sqrt().ln()
        } else {
            (u0 / g).ln()
        };
        let mut f_mid = f(mid)?;
        if f_mid >= 0.0 {
            let (x, fx) = least_speed(&f, mid, f_mid)?;
            if fx >= 0.0 {
                return Err(too_slow(u0 * fx.exp(), x.exp()));
            }
            (mid, f_mid) = (x, fx);
        }
        let mut times = Vec::with_capacity(2);
        // the release point itself has no short flight: U(T) → 0 as T → 0
        let sides: &[f64] = if reach > 0.0 { &[-1.0, 1.0] } else { &[1.0] };
        for &side in sides {
            // step out from the middle until U(T) > u0
            let mut step = std::f64::consts::LN_2;
            let (mut near, mut f_near) = (mid, f_mid);
            let mut far = None;
            for _ in 0..200 {
                let x = near + side * step;
                let fx = f(x)?;
                if fx > 0.0 {
                    far = Some((x, fx));
                    break;
                }
                (near, f_near) = (x, fx);
                step *= 2.0;
            }
            let Some((x, fx)) = far else { continue };
            let mut failed = None;
            let root = Bracket::new(near, x).with_values(f_near, fx).solve(|x| {
                f(x).unwrap_or_else(|e| {
                    failed.get_or_insert(e);
                    f64::NAN
                })
            });
            match (root, failed) {
                (_, Some(e)) => return Err(e),
                (Some(root), None) => times.push(root.x.exp()),
                // (a bracket of finite values of opposite signs always has a root)
                (None, None) => {
                    return Err(FlightError::AimUnreachable {
                        from_m,
                        to_m,
                        flight_time_s: None,
                        speed_m_s: Some(u0),
                        reason: AimFailure::NotConverged {
                            iterations: 0,
                            miss_m: f64::INFINITY,
                            asked_speed_m_s: None,
                        },
                    })
                }
            }
        }
        Ok(times)
    }

    /// The distance from `to_m` of the ball launched from `from_m` at time T.
    pub fn miss(
        &self,
        launch: &Launch3,
        from_m: Vec3,
        to_m: Vec3,
        t: f64,
    ) -> Result<f64, FlightError> {
        Ok(norm(self.miss_vector(launch, from_m, to_m, t)?))
    }

    /// Where the ball launched from `from_m` is at time T, relative to `to_m`.
    fn miss_vector(
        &self,
        launch: &Launch3,
        from_m: Vec3,
        to_m: Vec3,
        t: f64,
    ) -> Result<Vec3, FlightError> {
        let p = self.state(launch, t)?.position_m;
        Ok([
            from_m[0] + p[0] - to_m[0],
            from_m[1] + p[1] - to_m[1],
            from_m[2] + p[2] - to_m[2],
        ])
    }
}

/// The Newton step -J⁻¹ r of the planar residual r = (x, y)(T) - target with J the
/// position rows of a [`Sensitivity`] jacobian; `None` where J is singular.
fn newton_step(j: &[[f64; 2]; 4], r: [f64; 2]) -> Option<[f64; 2]> {
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let step = [
        -(j[1][1] * r[0] - j[0][1] * r[1]) / det,
        -(j[0][0] * r[1] - j[1][0] * r[0]) / det,
    ];
    (step[0].is_finite() && step[1].is_finite()).then_some(step)
}

/// The least of a function f of ln T near `x0` (f(x0) = `f0` given) by a golden-section
/// search after bracketing its minimum by doubling steps: stops at the first value
/// below 0 (a speed that reaches the target) or when the bracket is 1e-7 wide (the least
/// speed then to ~1e-14 relative). Returns the point and its value.
fn least_speed(
    f: &impl Fn(f64) -> Result<f64, FlightError>,
    x0: f64,
    f0: f64,
) -> Result<(f64, f64), FlightError> {
    let (mut b, mut fb) = (x0, f0);
    let step0 = 0.5;
    let (mut a, mut fa) = (b - step0, f(b - step0)?);
    if fa < 0.0 {
        return Ok((a, fa));
    }
    let (mut c, mut fc) = (b + step0, f(b + step0)?);
    if fc < 0.0 {
        return Ok((c, fc));
    }
    // walk downhill, doubling, until the middle is lowest
    for _ in 0..200 {
        if fb <= fa && fb <= fc {
            break;
        }
        if fa < fc {
            (c, fc, b, fb) = (b, fb, a, fa);
            a = b - 2.0 * (c - b);
            fa = f(a)?;
            if fa < 0.0 {
                return Ok((a, fa));
            }
        } else {
            (a, fa, b, fb) = (b, fb, c, fc);
            c = b + 2.0 * (b - a);
            fc = f(c)?;
            if fc < 0.0 {
                return Ok((c, fc));
            }
        }
    }
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    while c - a > 1e-7 {
        // probe the larger part of the bracket
        let x = if b - a > c - b {
            b - (1.0 - INV_PHI) * (b - a)
        } else {
            b + (1.0 - INV_PHI) * (c - b)
        };
        let fx = f(x)?;
        if fx < 0.0 {
            return Ok((x, fx));
        }
        if fx < fb {
            if x < b {
                (c, b, fb) = (b, x, fx);
            } else {
                (a, b, fb) = (b, x, fx);
            }
        } else if x < b {
            a = x;
        } else {
            c = x;
        }
    }
    Ok((b, fb))
}

/// The flight times of the ideal launches of speed u0 from `from` to `to` under gravity
/// g: |Δ/T + (0, gT/2, 0)| = u0 is a quadratic in s = T²,
/// g² s²/4 - (u0² - g Δy) s + R² = 0 (R = |Δ|), with the discriminant
/// u0⁴ - g(g d² + 2 Δy u0²) of tan θ = (u0² ± sqrt(…))/(g d). The smaller root is taken
/// as 4R²/(g² s₊) (no cancellation); the release point itself has only the lob,
/// T = 2u0/g. Too slow: the least speed sqrt(g(R + Δy)) (R + Δy = d²/(R - Δy) for a
/// target below) at T = sqrt(2R/g).
fn ideal_times_at_speed(g: f64, from: Vec3, to: Vec3, u0: f64) -> Result<Vec<f64>, (f64, f64)> {
    let delta = [to[0] - from[0], to[1] - from[1], to[2] - from[2]];
    let d = delta[0].hypot(delta[2]);
    let dy = delta[1];
    let r = norm(delta);
    let p = u0 * u0 - g * dy;
    let disc = (u0 * u0 + g * d) * (u0 * u0 - g * d) - 2.0 * g * dy * u0 * u0;
    if disc < 0.0 {
        let rise = if dy >= 0.0 { r + dy } else { d * d / (r - dy) };
        return Err(((g * rise).sqrt(), (2.0 * r / g).sqrt()));
    }
    let s_hi = 2.0 * (p + disc.sqrt()) / (g * g);
    let s_lo = 4.0 * r * r / (g * g * s_hi);
    let mut times = vec![s_hi.sqrt()];
    if s_lo > 0.0 && s_lo < s_hi {
        times.push(s_lo.sqrt());
    }
    Ok(times)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Morrison's slope Re·dβ/dRe against a central difference (relative 1e-7: the
    /// difference's own error at a step of 1e-5 relative).
    #[test]
    fn ball_drag_slope_matches_a_difference() {
        let ball = Ball::BEANBAG.with_drag(super::super::DragCoefficient::Morrison2013);
        let air = Air::AT_20C;
        for v in [0.01, 0.5, 3.0, 8.0, 40.0, 150.0] {
            let (d, slope) = ball.drag_per_s_and_slope(&air, v);
            let h = 1e-5 * v;
            let (dp, _) = ball.drag_per_s_and_slope(&air, v + h);
            let (dm, _) = ball.drag_per_s_and_slope(&air, v - h);
            let fd = (dp - dm) / (2.0 * h);
            assert!(
                (slope - fd).abs() <= 1e-7 * fd.abs(),
                "{v}: {slope} vs {fd}"
            );
            assert!(d > 0.0);
        }
    }
}
