//! Drag-corrected launches (u0*, θ*): the inverse problem the paper names in §2.4 but
//! never solves.
//!
//! Two problems, for any flight model:
//! - **time at fixed angle**: the speed u0* whose flight time at angle θ is T*;
//! - **time and distance**: the launch (u0*, θ*) whose flight time is T* *and* whose
//!   landing point is R* away (the catch distance).
//!
//! Any [`FlightModel`] works: where the model has closed forms
//! ([`FlightModel::vertical_speed_for_flight_time`],
//! [`FlightModel::horizontal_speed_for_range`]; ideal: v0y = gT/2, v0x = R/T; linear
//! drag: see [`LinearDrag`](crate::flight::LinearDrag)) they are used. Otherwise (quadratic drag, a physical
//! ball, any new model): the time problem by Brent's method on T_f(u0) (increasing in u0), the pair by
//! Newton's method in the velocity components (v0x, v0y) with a central-difference
//! Jacobian, started from the ideal launch. Both stop at 1e-12 relative and report the
//! residual of the re-flown targets and the number of iterations.
//!
//! ```
//! use cascade::design::speed_for_flight_time;
//! use cascade::flight::QuadraticDrag;
//! // Reference case 1 (tests/data/flights.csv): b = 0.01 1/m, θ = 50°, the ideal
//! // flight time 0.938 s asks for u0* = 6.0493173511 m/s instead of 6.
//! let d = speed_for_flight_time(&QuadraticDrag::new(9.8, 0.01).unwrap(),
//!     50f64.to_radians(), 0.938_013_603_819_156_8).unwrap();
//! assert!((d.launch.speed_m_s() - 6.049_317_351_108_117_7).abs() < 1e-11);
//! ```

use crate::flight::{FlightError, FlightModel, Launch};
use crate::param::{Param, ParamError};
use crate::roots::Bracket;
use serde::Serialize;
use thiserror::Error;

/// Why a launch could not be designed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum DesignError {
    /// A target is out of range.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// No launch reaches the target.
    #[error("no launch reaches {what}: {why}")]
    Unreachable {
        /// The target.
        what: String,
        /// Why not.
        why: String,
    },
    /// Neither a launch angle nor a catch distance was given.
    #[error("give a launch angle or a catch distance")]
    NoTarget,
    /// The flight model failed.
    #[error(transparent)]
    Flight(#[from] FlightError),
}

/// A designed launch and how well it meets its targets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Design {
    /// The launch found.
    pub launch: Launch,
    /// Its flight, re-flown with the model.
    pub flight: crate::flight::Flight,
    /// Largest relative residual of the targets when re-flown.
    pub residual: f64,
    /// Iterations (model evaluations for Brent, Newton steps for the pair; 0 for a closed form).
    pub iterations: usize,
}

fn check_time(t: f64) -> Result<f64, DesignError> {
    Ok(Param::FlightTime.check(t)?)
}

fn check_angle(a: f64) -> Result<f64, DesignError> {
    Ok(crate::flight::check_angle_rad(a)?)
}

/// A launch the search or a closed form asks for, where a speed or angle outside its
/// range means that no allowed launch reaches the target (the error names the target,
/// not the internal launch).
fn inner_launch(
    l: Result<Launch, FlightError>,
    what: impl Fn() -> String,
) -> Result<Launch, DesignError> {
    l.map_err(|e| match e {
        FlightError::Param(p)
            if matches!(
                p.parameter,
                Param::LaunchSpeed
                    | Param::LaunchAngle
                    | Param::HorizontalVelocity
                    | Param::VerticalVelocity
            ) =>
        {
            DesignError::Unreachable {
                what: what(),
                why: format!("it needs a launch outside the allowed ones ({p})"),
            }
        }
        e => e.into(),
    })
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// A closed-form or bracketed design is only returned if it re-flies to its target
/// within this relative residual (a closed form at an extreme of the ranges can lose
/// digits; a wrong launch is refused, not returned).
const MAX_RESIDUAL: f64 = 1e-9;

fn accepted(d: Design, what: impl Fn() -> String) -> Result<Design, DesignError> {
    if d.residual <= MAX_RESIDUAL {
        Ok(d)
    } else {
        Err(DesignError::Unreachable {
            what: what(),
            why: format!(
                "the launch found misses it by {} (relative)",
                crate::param::short_number(d.residual)
            ),
        })
    }
}

/// The speed u0* that gives flight time `target_s` at launch angle `angle_rad`.
pub fn speed_for_flight_time<M: FlightModel + ?Sized>(
    model: &M,
    angle_rad: f64,
    target_s: f64,
) -> Result<Design, DesignError> {
    let t = check_time(target_s)?;
    let th = check_angle(angle_rad)?;
    let sin = th.sin();
    let n = crate::param::short_number;
    let what = || format!("a flight time of {} s at {}°", n(t), n(th.to_degrees()));
    if let Some(vy) = model.vertical_speed_for_flight_time(t) {
        let launch = inner_launch(Launch::new(vy / sin, th), what)?;
        let flight = model.flight(&launch)?;
        let d = Design {
            launch,
            flight,
            residual: rel(flight.flight_time_s, t),
            iterations: 0,
        };
        return accepted(d, what);
    }
    let g = model.gravity_m_s2();
    let tf = |u: f64| -> Result<f64, DesignError> {
        Ok(model
            .flight(&inner_launch(Launch::new(u, th), what)?)?
            .flight_time_s
            - t)
    };
    // Drag only shortens the flight: the ideal speed flies too short, so it brackets from below.
    let lo = g * t / (2.0 * sin);
    let f_lo = tf(lo)?;
    let mut hi = lo * 1.5;
    let mut f_hi = tf(hi)?;
    let mut evals = 2;
    while f_hi < 0.0 {
        hi *= 2.0;
        if hi > 1e5 {
            return Err(DesignError::Unreachable {
                what: what(),
                why: "even 100 km/s falls short: the drag is too strong".into(),
            });
        }
        f_hi = tf(hi)?;
        evals += 1;
    }
    let mut err = None;
    let root = Bracket::new(lo, hi)
        .with_values(f_lo, f_hi)
        .solve(|u| match tf(u) {
            Ok(v) => v,
            Err(e) => {
                err = Some(e);
                f64::NAN
            }
        })
        .map(|r| (r.x, r.evaluations));
    if let Some(e) = err {
        return Err(e);
    }
    let (u, n) = root.ok_or_else(|| DesignError::Unreachable {
        what: format!("a flight time of {t} s"),
        why: "the root search failed".into(),
    })?;
    let launch = inner_launch(Launch::new(u, th), what)?;
    let flight = model.flight(&launch)?;
    let d = Design {
        launch,
        flight,
        residual: rel(flight.flight_time_s, t),
        iterations: evals + n,
    };
    accepted(d, what)
}

/// The launch (u0*, θ*) whose flight takes `target_s` and lands `distance_m` ≥ 0 away.
pub fn launch_for_time_and_distance<M: FlightModel + ?Sized>(
    model: &M,
    target_s: f64,
    distance_m: f64,
) -> Result<Design, DesignError> {
    let t = check_time(target_s)?;
    Param::CatchDistance.check(distance_m)?;
    if distance_m == 0.0 {
        return speed_for_flight_time(model, std::f64::consts::FRAC_PI_2, t);
    }
    let n = crate::param::short_number;
    let what = || {
        format!(
            "a flight time of {} s with a catch {} m away",
            n(t),
            n(distance_m)
        )
    };
    if let (Some(vy), Some(vx)) = (
        model.vertical_speed_for_flight_time(t),
        model.horizontal_speed_for_range(t, distance_m),
    ) {
        let launch = inner_launch(Launch::from_components(vx, vy), what)?;
        let flight = model.flight(&launch)?;
        let d = Design {
            launch,
            flight,
            residual: rel(flight.flight_time_s, t).max(rel(flight.range_m, distance_m)),
            iterations: 0,
        };
        // A near-vertical launch stores its angle within ~1e-16 rad, so its range (u cos θ
        // T) is only good to ~1e-16 / cos θ of itself: the catch is judged against the
        // flight's own size, max(distance, apex), not the distance alone.
        let miss = rel(flight.flight_time_s, t)
            .max((flight.range_m - distance_m).abs() / distance_m.max(flight.apex_height_m));
        return accepted(
            Design {
                residual: miss,
                ..d
            },
            what,
        )
        .map(|_| d);
    }
    let g = model.gravity_m_s2();
    let fly = |vx: f64, vy: f64| -> Result<(f64, f64), DesignError> {
        let f = model.flight(&inner_launch(Launch::from_components(vx, vy), what)?)?;
        Ok((f.flight_time_s / t - 1.0, f.range_m / distance_m - 1.0))
    };
    let (mut vx, mut vy) = (distance_m / t, 0.5 * g * t);
    let mut res = fly(vx, vy)?;
    for it in 1..=60 {
        // central differences: truncation ~h², rounding ~1e-16/h; h = 1e-5 relative
        let (hx, hy) = (1e-5 * vx, 1e-5 * vy);
        let (a, b) = (fly(vx + hx, vy)?, fly(vx - hx, vy)?);
        let (c, d) = (fly(vx, vy + hy)?, fly(vx, vy - hy)?);
        let j = [
            [(a.0 - b.0) / (2.0 * hx), (c.0 - d.0) / (2.0 * hy)],
            [(a.1 - b.1) / (2.0 * hx), (c.1 - d.1) / (2.0 * hy)],
        ];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if !(det.is_finite() && det != 0.0) {
            return Err(DesignError::Unreachable {
                what: what(),
                why: "the Jacobian became singular".into(),
            });
        }
        let dx = (res.0 * j[1][1] - res.1 * j[0][1]) / det;
        let dy = (res.1 * j[0][0] - res.0 * j[1][0]) / det;
        // damped step: never more than halve a component or leave vx, vy > 0
        let mut lambda = 1.0;
        while vx - lambda * dx <= 0.5 * vx || vy - lambda * dy <= 0.5 * vy {
            lambda *= 0.5;
        }
        let (nx, ny) = (vx - lambda * dx, vy - lambda * dy);
        let step = (lambda * dx / vx).abs().max((lambda * dy / vy).abs());
        vx = nx;
        vy = ny;
        res = fly(vx, vy)?;
        if res.0.abs().max(res.1.abs()) < 1e-13 || step < 1e-15 {
            let launch = inner_launch(Launch::from_components(vx, vy), what)?;
            let flight = model.flight(&launch)?;
            let residual = rel(flight.flight_time_s, t).max(rel(flight.range_m, distance_m));
            if residual > 1e-12 {
                break;
            }
            return Ok(Design {
                launch,
                flight,
                residual,
                iterations: it,
            });
        }
        if vx > 1e5 || vy > 1e5 {
            break;
        }
    }
    Err(DesignError::Unreachable {
        what: what(),
        why: "Newton's method did not converge (the drag may be too strong for that range)".into(),
    })
}

/// The ideal (no-drag) launch for the same targets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct IdealLaunch {
    /// Launch speed, m/s.
    pub speed_m_s: f64,
    /// Launch angle, degrees.
    pub angle_deg: f64,
    /// Apex height, m.
    pub apex_height_m: f64,
    /// Range, m.
    pub range_m: f64,
}

/// The drag-corrected launch, re-flown with the model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CorrectedLaunch {
    /// Launch speed u0*, m/s.
    pub speed_m_s: f64,
    /// Launch angle θ*, degrees.
    pub angle_deg: f64,
    /// Apex height, m.
    pub apex_height_m: f64,
    /// Range, m.
    pub range_m: f64,
    /// Flight time, s.
    pub flight_time_s: f64,
    /// Largest relative residual of the targets when re-flown.
    pub residual: f64,
    /// Iterations (0 for a closed form).
    pub iterations: usize,
}

/// The ideal and the drag-corrected launch for one target, and the correction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DesignReport {
    /// The target flight time, s.
    pub target_flight_time_s: f64,
    /// The target catch distance, m (when one was given).
    pub catch_distance_m: Option<f64>,
    /// The launch without air.
    pub ideal: IdealLaunch,
    /// The launch under the model.
    pub corrected: CorrectedLaunch,
    /// 100 (u0*/u0 - 1), percent.
    pub speed_correction_percent: f64,
    /// θ* - θ, degrees.
    pub angle_correction_deg: f64,
}

/// Designs the launch for a flight of `flight_time_s`, at the launch angle `angle_deg`
/// (degrees, in [1e-6°, 90°]) or, with `catch_distance_m`, landing that far away (then the
/// angle is free, and checked only if given): the ideal launch, the one under `model`,
/// and the correction between them.
///
/// ```
/// use cascade::design::design;
/// use cascade::flight::QuadraticDrag;
/// let model = QuadraticDrag::new(9.81, 0.01).unwrap();
/// let r = design(&model, 0.9, Some(70.0), None).unwrap();
/// // Without air u0 = g T / (2 sin θ) (eq. 8); drag asks for a little more.
/// let ideal = 9.81 * 0.9 / (2.0 * 70f64.to_radians().sin());
/// assert!((r.ideal.speed_m_s - ideal).abs() < 1e-12);
/// assert!(r.speed_correction_percent > 0.0);
/// assert!((r.corrected.flight_time_s - 0.9).abs() < 1e-10);
/// ```
pub fn design<M: FlightModel + ?Sized>(
    model: &M,
    flight_time_s: f64,
    angle_deg: Option<f64>,
    catch_distance_m: Option<f64>,
) -> Result<DesignReport, DesignError> {
    let t = check_time(flight_time_s)?;
    let ideal_model = crate::flight::Ideal::new(model.gravity_m_s2())?;
    let angle_rad = match angle_deg {
        Some(a) => Some(crate::flight::angle_rad_from_degrees(a)?),
        None => None,
    };
    let (id, cor) = match (catch_distance_m, angle_rad) {
        (Some(d), _) => (
            launch_for_time_and_distance(&ideal_model, t, d)?,
            launch_for_time_and_distance(model, t, d)?,
        ),
        (None, Some(th)) => (
            speed_for_flight_time(&ideal_model, th, t)?,
            speed_for_flight_time(model, th, t)?,
        ),
        (None, None) => return Err(DesignError::NoTarget),
    };
    Ok(DesignReport {
        target_flight_time_s: t,
        catch_distance_m,
        ideal: IdealLaunch {
            speed_m_s: id.launch.speed_m_s(),
            angle_deg: id.launch.angle_deg(),
            apex_height_m: id.flight.apex_height_m,
            range_m: id.flight.range_m,
        },
        corrected: CorrectedLaunch {
            speed_m_s: cor.launch.speed_m_s(),
            angle_deg: cor.launch.angle_deg(),
            apex_height_m: cor.flight.apex_height_m,
            range_m: cor.flight.range_m,
            flight_time_s: cor.flight.flight_time_s,
            residual: cor.residual,
            iterations: cor.iterations,
        },
        speed_correction_percent: 100.0 * (cor.launch.speed_m_s() / id.launch.speed_m_s() - 1.0),
        angle_correction_deg: cor.launch.angle_deg() - id.launch.angle_deg(),
    })
}
