//! One ballistic flight: a ball launched from the origin with speed u0 at angle θ above
//! the horizontal, flying under gravity g (along -y) until it returns to its launch
//! height ("landing", the catch at release height of the paper's eq. 5).
//!
//! Every model answers the same questions ([`FlightModel`]): the state (x, y, vx, vy) at
//! shifted time τ since release, and the flight summary ([`Flight`]): flight time, apex
//! time and height, range, landing speed and landing angle below the horizontal.
//!
//! | model | type | equations | method |
//! |---|---|---|---|
//! | no air | [`Ideal`] | paper eqs. (1)-(9), range corrected | closed form |
//! | linear drag F = -mλv | [`LinearDrag`] | eqs. (26)-(34) | closed form, Lambert W |
//! | quadratic drag F = -mb·abs(v)v | [`QuadraticDrag`] | eqs. (20)-(25) | hodograph quadrature, or the integrator |
//! | a physical ball | [`BallDrag`] | b = ρ C_d A / (2m), C_d(Re) | as quadratic, or the integrator |
//!
//! To any catch height, at any elevation and with an updraft ([`FlightModel::flight_to`],
//! which every flight in [`Space`] comes down to), each model chooses the method that
//! keeps its accuracy: ideal and linear drag stay closed form (linear: Lambert W at
//! release height, else Newton on the closed-form height, full precision for weak
//! drag); quadratic drag flies the hodograph without updraft inside
//! [`Hodograph::applies`], the vertical closed forms for vx = 0, and the integrator
//! otherwise; a physical ball with C_d(Re) is always integrated.
//!
//! A new model is one type implementing [`FlightModel`] (closed forms for the inverse
//! problems are optional methods) and one variant of [`Model`]; design, stability,
//! patterns and the Monte Carlo take any `FlightModel`.
//!
//! ```
//! use cascade::flight::{FlightModel, Ideal, Launch, LinearDrag, QuadraticDrag};
//! let launch = Launch::from_degrees(6.0, 50.0).unwrap();
//! let ideal = Ideal::new(9.8).unwrap().flight(&launch).unwrap();
//! let linear = LinearDrag::new(9.8, 0.1).unwrap().flight(&launch).unwrap();
//! let quad = QuadraticDrag::new(9.8, 0.01).unwrap().flight(&launch).unwrap();
//! // 40-digit reference (tests/data/flights.csv, case 1): drag shortens the flight
//! assert!((linear.flight_time_s - 0.923_792_419_175_659_6).abs() < 1e-15);
//! assert!((quad.flight_time_s - 0.930_488_469_520_949_4).abs() < 1e-14);
//! assert!(quad.flight_time_s < ideal.flight_time_s);
//! ```

mod aim;
mod ball;
mod hodograph;
mod ideal;
mod lanes;
mod linear;
mod quadratic;
mod sensitivity;
mod series;
pub mod space;
#[cfg(feature = "native")]
pub mod table;

pub use aim::{Aim, AimAtSpeed, AimFailure, DragLaw, Sensitivity};
pub use ball::{Air, Ball, BallDrag, DragCoefficient};
pub use hodograph::Hodograph;
pub use ideal::Ideal;
pub use linear::LinearDrag;
pub use quadratic::{QuadraticDrag, QuadraticMethod};
pub use sensitivity::{CatchSensitivity, Sensitivity3};
pub use space::{Catch, Flight3, Launch3, PlanarFlight, Space, State3, Vec3};

use crate::integrate::IntegrateError;
use crate::param::{Param, ParamError};
use serde::Serialize;
use thiserror::Error;

/// What went wrong building or flying a model. Every variant names the offending value.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum FlightError {
    /// A parameter is non-finite or outside its valid range.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// The numerical integration failed.
    #[error("integration failed: {0}")]
    Integration(#[from] IntegrateError),
    /// The flight never came back to launch height within the time searched.
    #[error("the ball did not return to launch height within {searched_s} s")]
    NoLanding {
        /// How long was searched, s.
        searched_s: f64,
    },
    /// The ball never reaches its catch height while descending: the height is at or
    /// above the apex, or the throw starts level or downward and the height is not below
    /// the release.
    #[error("{}", self.catch_message())]
    CatchUnreachable {
        /// The catch height relative to the release, m.
        catch_height_m: f64,
        /// The apex height above the release, m (`None`: the throw starts level or
        /// downward and has no apex).
        apex_height_m: Option<f64>,
        /// The launch elevation, degrees.
        elevation_deg: f64,
    },
    /// The ball did not come down to its catch height within the time searched (an
    /// updraft at least as fast as its fall, say); an infinite search time means it
    /// provably never does.
    #[error("{}", self.no_catch_message())]
    NoCatch {
        /// The catch height relative to the release, m.
        catch_height_m: f64,
        /// How long was searched, s (infinite: the ball provably never comes down to
        /// the catch height).
        searched_s: f64,
    },
    /// Wind was given for a model without air ([`Ideal`]): it would change nothing.
    #[error("wind needs a drag model: the {model} model has no air for it to act on")]
    WindWithoutAir {
        /// The model's name.
        model: &'static str,
    },
    /// This model cannot compute what was asked (a catch height, an updraft).
    #[error("the {model} model does not support {what}")]
    Unsupported {
        /// The model's name.
        model: &'static str,
        /// What it cannot do.
        what: &'static str,
    },
    /// No launch carries the ball from the release point to the target as asked (in the
    /// flight time asked, or at the speed asked): the reason says why, with its numbers.
    #[error("{}", self.aim_message())]
    AimUnreachable {
        /// The release point, m.
        from_m: Vec3,
        /// The target, m.
        to_m: Vec3,
        /// The flight time asked for, s (`None`: aiming at a given speed).
        flight_time_s: Option<f64>,
        /// The launch speed asked for, m/s (`None`: aiming in a given time).
        speed_m_s: Option<f64>,
        /// Why.
        reason: AimFailure,
    },
    /// Every parameter is inside its range, but this combination of them cannot be
    /// computed to finite, physically consistent numbers by this model (an extreme
    /// drag at an extreme speed, say): refused rather than reported wrong.
    #[error("{}", self.unresolved_message())]
    Unresolved {
        /// The model's name.
        model: &'static str,
        /// Launch speed u0, m/s.
        speed_m_s: f64,
        /// Launch angle θ, degrees.
        angle_deg: f64,
        /// Gravity g, m/s².
        gravity_m_s2: f64,
        /// The drag parameter and its value, where the model has one.
        drag: Option<(Param, f64)>,
        /// What came out wrong ("the flight time is not finite").
        what: &'static str,
    },
}

impl FlightError {
    fn catch_message(&self) -> String {
        let FlightError::CatchUnreachable {
            catch_height_m,
            apex_height_m,
            elevation_deg,
        } = self
        else {
            return String::new();
        };
        let n = crate::param::short_number;
        match apex_height_m {
            Some(apex) => format!(
                "the catch height {} m is not below the apex, {} m above the release: \
                 the ball never comes down to it",
                n(*catch_height_m),
                n(*apex)
            ),
            None => format!(
                "a throw at {}° starts level or downward and never rises: the catch height \
                 must be below the release (0 m), got {} m",
                n(*elevation_deg),
                n(*catch_height_m)
            ),
        }
    }

    fn no_catch_message(&self) -> String {
        let FlightError::NoCatch {
            catch_height_m,
            searched_s,
        } = self
        else {
            return String::new();
        };
        let n = crate::param::short_number;
        if searched_s.is_infinite() {
            format!(
                "the ball never comes down to the catch height {} m: the updraft is at least \
                 its terminal speed and holds it up",
                n(*catch_height_m)
            )
        } else {
            format!(
                "the ball did not come down to the catch height {} m within {} s",
                n(*catch_height_m),
                n(*searched_s)
            )
        }
    }

    fn unresolved_message(&self) -> String {
        let FlightError::Unresolved {
            model,
            speed_m_s,
            angle_deg,
            gravity_m_s2,
            drag,
            what,
        } = self
        else {
            return String::new();
        };
        let n = crate::param::short_number;
        let drag = drag
            .map(|(p, v)| format!(", {} {} {}", p.name(), n(v), p.unit()))
            .unwrap_or_default();
        format!(
            "the {model} model cannot fly this combination finitely ({what}): launch speed {} m/s \
             at {}°, gravity {} m/s²{drag}",
            n(*speed_m_s),
            n(*angle_deg),
            n(*gravity_m_s2),
        )
    }
}

/// Relative slack on the physical bounds of a computed flight (drag only slows and
/// shortens): the accuracy of the slowest method, far above rounding.
const SANE_SLACK: f64 = 1e-9;

/// A computed flight, checked: every quantity finite, flight time > 0, apex time in
/// [0, T], apex height and range ≥ 0, the landing no faster than the launch and the
/// flight no longer or higher than without air (within [`SANE_SLACK`], then clamped to
/// the bound). Otherwise the typed [`FlightError::Unresolved`] naming the parameters.
pub(crate) fn sane_flight(
    model: &dyn FlightModel,
    drag: Option<(Param, f64)>,
    launch: &Launch,
    f: Flight,
) -> Result<Flight, FlightError> {
    let g = model.gravity_m_s2();
    let (u0, vy) = (launch.speed_m_s(), launch.vy_m_s());
    let fail = |what: &'static str| FlightError::Unresolved {
        model: model.name(),
        speed_m_s: u0,
        angle_deg: launch.angle_deg(),
        gravity_m_s2: g,
        drag,
        what,
    };
    let values = [
        f.flight_time_s,
        f.apex_time_s,
        f.apex_height_m,
        f.range_m,
        f.landing_speed_m_s,
        f.landing_angle_rad,
    ];
    if values.iter().any(|v| !v.is_finite()) {
        return Err(fail("a flight quantity is not finite"));
    }
    let hi = 1.0 + SANE_SLACK;
    let ideal_t = 2.0 * vy / g;
    // (every value is finite here)
    if f.flight_time_s <= 0.0 || f.flight_time_s > ideal_t * hi {
        return Err(fail("the flight time is not in (0, the time without air]"));
    }
    if f.apex_time_s <= 0.0 || f.apex_time_s > f.flight_time_s {
        return Err(fail("the apex time is not in (0, the flight time]"));
    }
    let ideal_h = vy * vy / (2.0 * g);
    if f.apex_height_m < 0.0 || f.apex_height_m > ideal_h * hi {
        return Err(fail(
            "the apex height is not in [0, the height without air]",
        ));
    }
    let ideal_r = 2.0 * launch.vx_m_s() * vy / g;
    if f.range_m < 0.0 || f.range_m > ideal_r * hi {
        return Err(fail("the range is not in [0, the range without air]"));
    }
    if f.landing_speed_m_s < 0.0 || f.landing_speed_m_s > u0 * hi {
        return Err(fail("the landing speed is not in [0, the launch speed]"));
    }
    if !(0.0..=std::f64::consts::FRAC_PI_2 * hi).contains(&f.landing_angle_rad) {
        return Err(fail("the landing angle is not in [0°, 90°]"));
    }
    Ok(Flight {
        flight_time_s: f.flight_time_s.min(ideal_t),
        apex_time_s: f.apex_time_s,
        apex_height_m: f.apex_height_m.min(ideal_h),
        range_m: f.range_m.min(ideal_r),
        landing_speed_m_s: f.landing_speed_m_s.min(u0),
        landing_angle_rad: f.landing_angle_rad.min(std::f64::consts::FRAC_PI_2),
    })
}

pub(crate) fn check_gravity(g: f64) -> Result<f64, FlightError> {
    Ok(Param::Gravity.check(g)?)
}

/// A launch angle in radians, checked against [`Param::LaunchAngle`]'s range (which is in
/// degrees: [1e-6°, 90°]).
pub(crate) fn check_angle_rad(angle_rad: f64) -> Result<f64, ParamError> {
    if angle_rad.is_finite()
        && angle_rad > 0.0
        && angle_rad <= std::f64::consts::FRAC_PI_2
        && Param::LaunchAngle
            .range()
            .contains(angle_rad.to_degrees().min(90.0))
    {
        Ok(angle_rad)
    } else {
        Err(ParamError {
            parameter: Param::LaunchAngle,
            value: angle_rad.to_degrees(),
            range: Param::LaunchAngle.range(),
        })
    }
}

/// A launch angle in degrees, checked, in radians; 90° maps to exactly π/2 so the
/// vertical throw is recognised as such.
pub(crate) fn angle_rad_from_degrees(angle_deg: f64) -> Result<f64, ParamError> {
    Param::LaunchAngle.check(angle_deg)?;
    Ok(if angle_deg == 90.0 {
        std::f64::consts::FRAC_PI_2
    } else {
        angle_deg.to_radians()
    })
}

/// The launch: speed and angle above the horizontal.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Launch {
    speed_m_s: f64,
    angle_rad: f64,
    // u0 cos θ and u0 sin θ, computed once: every model needs them, some many times.
    vx_m_s: f64,
    vy_m_s: f64,
}

impl Launch {
    /// A launch of `speed_m_s` > 0 at `angle_rad` ∈ (0, π/2].
    pub fn new(speed_m_s: f64, angle_rad: f64) -> Result<Self, FlightError> {
        Param::LaunchSpeed.check(speed_m_s)?;
        check_angle_rad(angle_rad)?;
        let (sin, cos) = angle_rad.sin_cos();
        let vx_m_s = if angle_rad == std::f64::consts::FRAC_PI_2 {
            0.0
        } else {
            speed_m_s * cos
        };
        Ok(Self {
            speed_m_s,
            angle_rad,
            vx_m_s,
            vy_m_s: speed_m_s * sin,
        })
    }

    /// A launch with the angle in degrees, ∈ [1e-6°, 90°]. The components are formed
    /// from the degrees (see [`space::sin_cos_deg`]), so that u0 cos θ keeps its relative
    /// precision near 90°.
    pub fn from_degrees(speed_m_s: f64, angle_deg: f64) -> Result<Self, FlightError> {
        let angle_rad = angle_rad_from_degrees(angle_deg)?;
        Param::LaunchSpeed.check(speed_m_s)?;
        Ok(Self::from_parts(speed_m_s, angle_rad, angle_deg))
    }

    /// A launch at any elevation in (-90°, 90°] ([`Param::Elevation`]), degrees: negative
    /// is thrown downward. Components formed from the degrees, as in
    /// [`Launch::from_degrees`].
    pub fn elevated_degrees(speed_m_s: f64, elevation_deg: f64) -> Result<Self, FlightError> {
        Param::LaunchSpeed.check(speed_m_s)?;
        Param::Elevation.check(elevation_deg)?;
        let angle_rad = if elevation_deg == 90.0 {
            std::f64::consts::FRAC_PI_2
        } else {
            elevation_deg.to_radians()
        };
        Ok(Self::from_parts(speed_m_s, angle_rad, elevation_deg))
    }

    fn from_parts(speed_m_s: f64, angle_rad: f64, angle_deg: f64) -> Self {
        let (sin, cos) = space::sin_cos_deg(angle_deg);
        Self {
            speed_m_s,
            angle_rad,
            vx_m_s: speed_m_s * cos,
            vy_m_s: speed_m_s * sin,
        }
    }

    /// A launch from its velocity in its vertical plane: horizontal `vx_m_s` ≥ 0 and
    /// vertical `vy_m_s` of any sign (m/s), speed in [`Param::LaunchSpeed`]'s range. The
    /// elevation is atan2(vy, vx) ∈ [-90°, 90°] (straight down is allowed here: an
    /// air-relative launch under wind can be). The components are kept exactly.
    pub fn from_velocity(vx_m_s: f64, vy_m_s: f64) -> Result<Self, FlightError> {
        Param::HorizontalVelocity.check(vx_m_s)?;
        if !vy_m_s.is_finite() {
            return Err(Param::Elevation.check(f64::NAN).unwrap_err().into());
        }
        let speed_m_s = Param::LaunchSpeed.check(vx_m_s.hypot(vy_m_s))?;
        Ok(Self {
            speed_m_s,
            angle_rad: vy_m_s.atan2(vx_m_s),
            vx_m_s,
            vy_m_s,
        })
    }

    /// A launch from its velocity components (vx ≥ 0, vy > 0), m/s.
    pub fn from_components(vx_m_s: f64, vy_m_s: f64) -> Result<Self, FlightError> {
        Param::HorizontalVelocity.check(vx_m_s)?;
        Param::VerticalVelocity.check(vy_m_s)?;
        Self::new(vx_m_s.hypot(vy_m_s), vy_m_s.atan2(vx_m_s))
    }

    /// Launch speed u0, m/s.
    pub fn speed_m_s(&self) -> f64 {
        self.speed_m_s
    }

    /// Launch angle θ above the horizontal, rad.
    pub fn angle_rad(&self) -> f64 {
        self.angle_rad
    }

    /// Launch angle θ, degrees.
    pub fn angle_deg(&self) -> f64 {
        self.angle_rad.to_degrees()
    }

    /// Horizontal velocity u0 cos θ, m/s (paper eq. 1); exactly 0 for a vertical launch.
    pub fn vx_m_s(&self) -> f64 {
        self.vx_m_s
    }

    /// Vertical velocity u0 sin θ, m/s (paper eq. 1).
    pub fn vy_m_s(&self) -> f64 {
        self.vy_m_s
    }
}

/// Position and velocity of a ball, launch point at the origin, y up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct State {
    /// Horizontal position, m.
    pub x_m: f64,
    /// Height above the launch point, m.
    pub y_m: f64,
    /// Horizontal velocity, m/s.
    pub vx_m_s: f64,
    /// Vertical velocity, m/s.
    pub vy_m_s: f64,
}

impl State {
    /// Speed abs(v), m/s.
    pub fn speed_m_s(&self) -> f64 {
        self.vx_m_s.hypot(self.vy_m_s)
    }
}

/// The summary of one flight from launch back to launch height.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Flight {
    /// Time from release back to release height, s.
    pub flight_time_s: f64,
    /// Time from release to the apex (vy = 0), s.
    pub apex_time_s: f64,
    /// Apex height above release, m.
    pub apex_height_m: f64,
    /// Horizontal distance at landing, m.
    pub range_m: f64,
    /// Speed at landing, m/s.
    pub landing_speed_m_s: f64,
    /// Angle of the landing velocity below the horizontal, rad.
    pub landing_angle_rad: f64,
}

impl Flight {
    /// Landing angle below the horizontal, degrees.
    pub fn landing_angle_deg(&self) -> f64 {
        self.landing_angle_rad.to_degrees()
    }
}

/// A model of one flight. Implementations are cheap to copy and share between threads.
pub trait FlightModel: Send + Sync {
    /// The model's name: "ideal", "linear", "quadratic" or "reynolds".
    fn name(&self) -> &'static str;

    /// Gravitational acceleration g, m/s².
    fn gravity_m_s2(&self) -> f64;

    /// The state at shifted time τ ≥ 0 since release (paper eq. 35), following the model
    /// past landing if τ is beyond the flight time.
    fn state(&self, launch: &Launch, tau_s: f64) -> Result<State, FlightError>;

    /// The flight from release back to release height.
    fn flight(&self, launch: &Launch) -> Result<Flight, FlightError>;

    /// Speed at shifted time τ, m/s.
    fn speed(&self, launch: &Launch, tau_s: f64) -> Result<f64, FlightError> {
        Ok(self.state(launch, tau_s)?.speed_m_s())
    }

    /// The flights of many launches into `out` (same length), each exactly as
    /// [`FlightModel::flight`] gives it; models with a batched kernel override this.
    fn flights(&self, launches: &[Launch], out: &mut [Result<Flight, FlightError>]) {
        for (l, o) in launches.iter().zip(out.iter_mut()) {
            *o = self.flight(l);
        }
    }

    /// The vertical launch velocity v0y (m/s) whose flight lasts `flight_time_s`, in
    /// closed form, if the model has one (it does not depend on v0x when drag acts on
    /// each component separately: ideal and linear drag). `None` (the default) lets
    /// callers such as [`design`](crate::design) solve numerically instead.
    fn vertical_speed_for_flight_time(&self, flight_time_s: f64) -> Option<f64> {
        let _ = flight_time_s;
        None
    }

    /// The horizontal launch velocity v0x (m/s) that covers `range_m` in
    /// `flight_time_s`, in closed form, if the model has one; `None` by default.
    fn horizontal_speed_for_range(&self, flight_time_s: f64, range_m: f64) -> Option<f64> {
        let _ = (flight_time_s, range_m);
        None
    }

    /// The radius of the ball the model flies, m, where the model knows its ball (for
    /// collision checks); `None` by default.
    fn ball_radius_m(&self) -> Option<f64> {
        None
    }

    /// Whether the model has air for a wind to act on: `false` for [`Ideal`] only.
    fn feels_air(&self) -> bool {
        true
    }

    /// The flight of an air-relative launch at any elevation (see
    /// [`Launch::from_velocity`]) in its vertical plane, to a [`Catch`]: the first time
    /// after release at which the ball is at the catch height while descending. This is
    /// what every flight in space comes down to ([`Space`]).
    ///
    /// The default covers only what [`FlightModel::flight`] does (an upward launch
    /// caught at release height without updraft); every built-in model overrides it.
    fn flight_to(&self, launch: &Launch, catch: Catch) -> Result<PlanarFlight, FlightError> {
        if catch.height_m == 0.0 && catch.updraft_m_s == 0.0 && launch.vy_m_s() > 0.0 {
            return Ok(PlanarFlight::from_flight(&self.flight(launch)?, launch));
        }
        Err(FlightError::Unsupported {
            model: self.name(),
            what: "a catch height, a downward launch or an updraft",
        })
    }

    /// The model's drag law where its drag acts along the air-relative velocity u,
    /// a = -g ŷ - D(abs(u)) u ([`DragLaw`]); `None` (the default) where the model does not
    /// say. Aiming with drag ([`Space::aim`]) integrates the variational equations of it.
    fn drag_law(&self) -> Option<DragLaw> {
        None
    }

    /// Where drag acts on each velocity component separately (ideal, linear drag), the
    /// state at τ is linear in the launch velocity, the same for every component: the
    /// pair [∂x/∂v0x (s), ∂vx/∂v0x] at `tau_s` ≥ 0. `None` (the default) for any other
    /// model; [`Space::sensitivity`] then integrates the variational equations of its
    /// [`drag_law`](FlightModel::drag_law).
    fn separable_response(&self, tau_s: f64) -> Option<[f64; 2]> {
        let _ = tau_s;
        None
    }

    /// The flights of many launches to their catches into `out` (all three the same
    /// length), each exactly as [`FlightModel::flight_to`] gives it; models with a
    /// batched kernel override this.
    fn flights_to(
        &self,
        launches: &[Launch],
        catches: &[Catch],
        out: &mut [Result<PlanarFlight, FlightError>],
    ) {
        for ((l, c), o) in launches.iter().zip(catches).zip(out.iter_mut()) {
            *o = self.flight_to(l, *c);
        }
    }
}

/// One throw, as a user gives it and as it flies: the launch (speed and angle as given)
/// and the flight summary, with the landing angle in degrees.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ThrowReport {
    /// Launch speed u0, m/s.
    pub speed_m_s: f64,
    /// Launch angle θ, degrees, as given.
    pub angle_deg: f64,
    /// Time from release back to release height, s.
    pub flight_time_s: f64,
    /// Time from release to the apex, s.
    pub apex_time_s: f64,
    /// Apex height above release, m.
    pub apex_height_m: f64,
    /// Horizontal distance at landing, m.
    pub range_m: f64,
    /// Speed at landing, m/s.
    pub landing_speed_m_s: f64,
    /// Angle of the landing velocity below the horizontal, degrees.
    pub landing_angle_deg: f64,
}

/// Flies one throw of `speed_m_s` at `angle_deg` under any model: the launch is checked
/// (speed and angle in their ranges, [`Param::LaunchSpeed`], [`Param::LaunchAngle`]) and flown back to release height.
///
/// ```
/// use cascade::flight::{throw, Ideal};
/// let r = throw(&Ideal::new(9.8).unwrap(), 6.0, 50.0).unwrap();
/// // Paper eq. (6): T_f = 2 u0 sin θ / g.
/// assert!((r.flight_time_s - 2.0 * 6.0 * 50f64.to_radians().sin() / 9.8).abs() < 1e-15);
/// assert!(throw(&Ideal::new(9.8).unwrap(), 6.0, 97.0).is_err());
/// ```
pub fn throw<M: FlightModel + ?Sized>(
    model: &M,
    speed_m_s: f64,
    angle_deg: f64,
) -> Result<ThrowReport, FlightError> {
    let f = model.flight(&Launch::from_degrees(speed_m_s, angle_deg)?)?;
    Ok(ThrowReport {
        speed_m_s,
        angle_deg,
        flight_time_s: f.flight_time_s,
        apex_time_s: f.apex_time_s,
        apex_height_m: f.apex_height_m,
        range_m: f.range_m,
        landing_speed_m_s: f.landing_speed_m_s,
        landing_angle_deg: f.landing_angle_deg(),
    })
}

/// A model's parameters, for a report beside its results.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModelSummary {
    /// The model's name ([`FlightModel::name`]).
    pub model: &'static str,
    /// Gravity g, m/s².
    pub gravity_m_s2: f64,
    /// Linear drag rate λ, 1/s (linear drag only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linear_drag_per_s: Option<f64>,
    /// Quadratic drag rate b, 1/m (quadratic drag with a given rate only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quadratic_drag_per_m: Option<f64>,
    /// The ball and the air (a physical ball only).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub ball: Option<BallSummary>,
    /// How quadratic drag is computed: "hodograph" or "integrator" (quadratic drag only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub method: Option<&'static str>,
}

/// A physical ball's parameters and its drag at one speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BallSummary {
    /// Mass, kg.
    pub ball_mass_kg: f64,
    /// Radius, m.
    pub ball_radius_m: f64,
    /// Air density ρ, kg/m³.
    pub air_density_kg_m3: f64,
    /// Air viscosity μ, Pa·s.
    pub air_viscosity_pa_s: f64,
    /// Reynolds number at the given speed.
    pub reynolds_at_launch: f64,
    /// Drag coefficient at that Reynolds number.
    pub drag_coefficient_at_launch: f64,
    /// Drag rate b = ρ C_d A / (2m) at that speed, 1/m.
    pub drag_rate_per_m: f64,
}

pub(crate) fn check_tau(tau_s: f64) -> Result<f64, FlightError> {
    Ok(Param::ShiftedTime.check(tau_s)?)
}

/// Any of the flight models, chosen at run time (for example from command-line flags).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Model {
    /// No air.
    Ideal(Ideal),
    /// Linear drag.
    Linear(LinearDrag),
    /// Quadratic drag with a constant rate.
    Quadratic(QuadraticDrag),
    /// A physical ball in air.
    Ball(BallDrag),
}

impl Model {
    fn inner(&self) -> &dyn FlightModel {
        match self {
            Model::Ideal(m) => m,
            Model::Linear(m) => m,
            Model::Quadratic(m) => m,
            Model::Ball(m) => m,
        }
    }
}

impl Model {
    /// The model's parameters; a ball's drag is evaluated at `speed_m_s` (its launch
    /// speed, say).
    pub fn summary(&self, speed_m_s: f64) -> ModelSummary {
        let method = |m: QuadraticMethod| match m {
            QuadraticMethod::Hodograph(_) => "hodograph",
            QuadraticMethod::Integrator(_) => "integrator",
        };
        let mut s = ModelSummary {
            model: self.name(),
            gravity_m_s2: self.gravity_m_s2(),
            linear_drag_per_s: None,
            quadratic_drag_per_m: None,
            ball: None,
            method: None,
        };
        match self {
            Model::Ideal(_) => {}
            Model::Linear(m) => s.linear_drag_per_s = Some(m.rate_per_s()),
            Model::Quadratic(m) => {
                s.quadratic_drag_per_m = Some(m.rate_per_m());
                s.method = Some(method(m.method()));
            }
            Model::Ball(m) => {
                let (ball, air) = (m.ball(), m.air());
                let re = m.reynolds(speed_m_s);
                s.ball = Some(BallSummary {
                    ball_mass_kg: ball.mass_kg,
                    ball_radius_m: ball.radius_m,
                    air_density_kg_m3: air.density_kg_m3,
                    air_viscosity_pa_s: air.viscosity_pa_s,
                    reynolds_at_launch: re,
                    drag_coefficient_at_launch: ball.drag.at(re),
                    drag_rate_per_m: m.drag_rate_per_m(speed_m_s),
                });
                s.method = Some(match m.as_quadratic() {
                    Some(q) => method(q.method()),
                    None => "integrator",
                });
            }
        }
        s
    }
}

impl FlightModel for Model {
    fn name(&self) -> &'static str {
        self.inner().name()
    }
    fn gravity_m_s2(&self) -> f64 {
        self.inner().gravity_m_s2()
    }
    fn state(&self, launch: &Launch, tau_s: f64) -> Result<State, FlightError> {
        self.inner().state(launch, tau_s)
    }
    fn flight(&self, launch: &Launch) -> Result<Flight, FlightError> {
        self.inner().flight(launch)
    }
    fn flights(&self, launches: &[Launch], out: &mut [Result<Flight, FlightError>]) {
        self.inner().flights(launches, out)
    }
    fn vertical_speed_for_flight_time(&self, flight_time_s: f64) -> Option<f64> {
        self.inner().vertical_speed_for_flight_time(flight_time_s)
    }
    fn horizontal_speed_for_range(&self, flight_time_s: f64, range_m: f64) -> Option<f64> {
        self.inner()
            .horizontal_speed_for_range(flight_time_s, range_m)
    }
    fn ball_radius_m(&self) -> Option<f64> {
        self.inner().ball_radius_m()
    }
    fn feels_air(&self) -> bool {
        self.inner().feels_air()
    }
    fn drag_law(&self) -> Option<DragLaw> {
        self.inner().drag_law()
    }
    fn separable_response(&self, tau_s: f64) -> Option<[f64; 2]> {
        self.inner().separable_response(tau_s)
    }
    fn flight_to(&self, launch: &Launch, catch: Catch) -> Result<PlanarFlight, FlightError> {
        self.inner().flight_to(launch, catch)
    }
    fn flights_to(
        &self,
        launches: &[Launch],
        catches: &[Catch],
        out: &mut [Result<PlanarFlight, FlightError>],
    ) {
        self.inner().flights_to(launches, catches, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn launch_rejects_bad_values_with_names_and_ranges() {
        let e = Launch::from_degrees(6.0, 97.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "launch angle must be in [0.000001, 90] degrees, got 97"
        );
        let e = Launch::from_degrees(-1.0, 50.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "launch speed must be in [0.000001, 100000] m/s, got -1"
        );
        assert!(Launch::from_degrees(f64::NAN, 50.0).is_err());
        assert!(Launch::from_degrees(3.0, 0.0).is_err());
        assert!(Launch::from_degrees(3.0, 90.0).is_ok());
        // The bounds that keep every flight finite (param.rs): 1e5 m/s, a micro-degree.
        assert!(Launch::from_degrees(1e5, 1e-6).is_ok());
        assert!(Launch::from_degrees(1.0000001e5, 45.0).is_err());
        assert!(Launch::from_degrees(3.0, 9e-7).is_err());
    }
}
