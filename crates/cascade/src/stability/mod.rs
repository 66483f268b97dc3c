//! Stability of an n-ball cascade: the paper's conditions (i)-(vi) (§4), its first-order
//! tolerance bounds (§4.2, Table 1), the exact bounds from the full model, and the
//! combined speed-angle region.
//!
//! First order (paper §4.2), from T_f = 2 u0 sinθ / g:
//!
//! ```text
//! δT_f = (2 sinθ/g) δu0 + (2 u0 cosθ/g) δθ,     abs(δT_f) < Δt = T/n
//! ⇒ abs(δu0) < g Δt / (2 sinθ),  abs(δθ) < g Δt / (2 u0 cosθ),  abs(δt) < Δt
//! ```
//!
//! Exact: the smallest speed change, and the smallest angle change, on each side, that
//! moves the model's flight time by exactly one beat (found by Brent's method on the
//! model itself, ideal or with drag). They are asymmetric: for Table 1 the angle bounds
//! are -12.94° and +18.34° against the first-order ±14.6°. A side that no change can
//! reach (the flight time cannot fall by a beat when T_f < Δt; no angle up to 90° adds a
//! beat) is `None`.
//!
//! Combined: for a speed error δu0, the angle errors that keep abs(δT_f) < Δt form an
//! interval (T_f grows with θ); the region is sampled over the exact speed interval.

use crate::design::speed_for_flight_time;
use crate::flight::{FlightModel, Launch};
use crate::rhythm::{Rhythm, RhythmError};
use crate::roots::Bracket;
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;

/// The paper's first-order bounds (Table 1).
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct FirstOrder {
    /// Timing bound abs(δt) < Δt, s.
    pub timing_s: f64,
    /// Speed bound g Δt / (2 sinθ), m/s.
    pub speed_m_s: f64,
    /// The speed bound as a percentage of u0.
    pub speed_percent: f64,
    /// Angle bound g Δt / (2 u0 cosθ), rad.
    pub angle_rad: f64,
    /// The angle bound in degrees.
    pub angle_deg: f64,
}

impl FirstOrder {
    /// The first-order bounds of a throw `launch` at beat `beat_s` under gravity `g_m_s2`
    /// (paper §4.2).
    pub fn of(g_m_s2: f64, beat_s: f64, launch: &Launch) -> Self {
        let (g, beat, u0) = (g_m_s2, beat_s, launch.speed_m_s());
        let (sin, cos) = launch.angle_rad().sin_cos();
        FirstOrder {
            timing_s: beat,
            speed_m_s: g * beat / (2.0 * sin),
            speed_percent: 100.0 * g * beat / (2.0 * sin) / u0,
            angle_rad: g * beat / (2.0 * u0 * cos),
            angle_deg: (g * beat / (2.0 * u0 * cos)).to_degrees(),
        }
    }
}

/// Exact bounds: signed changes [minus, plus] that move T_f by exactly one beat.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Exact {
    /// Speed changes, m/s.
    pub speed_m_s: [Option<f64>; 2],
    /// Angle changes, degrees.
    pub angle_deg: [Option<f64>; 2],
}

/// One row of the combined region.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct CombinedRow {
    /// The speed error δu0, m/s.
    pub speed_error_m_s: f64,
    /// The admissible angle errors [min, max], degrees (None: no angle works).
    pub angle_error_deg: Option<[f64; 2]>,
}

/// One of the paper's stability conditions, evaluated.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Condition {
    /// "i" to "vi".
    pub id: &'static str,
    /// The condition as the paper states it.
    pub statement: &'static str,
    /// Whether it holds.
    pub holds: bool,
    /// The number behind it; None where there is none (condition (v) when no speed
    /// synchronizes the throw at its angle).
    pub value: Option<f64>,
    /// The limit it is compared with.
    pub limit: f64,
    /// The unit of value and limit.
    pub unit: &'static str,
    /// One line: what it means and whether it can fail at all.
    pub explanation: String,
}

/// The whole analysis.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Stability {
    /// The flight model's name.
    pub model: &'static str,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
    /// Number of balls.
    pub balls: u32,
    /// Launch speed, m/s.
    pub speed_m_s: f64,
    /// Launch angle, degrees.
    pub angle_deg: f64,
    /// Flight time of the nominal throw, s.
    pub flight_time_s: f64,
    /// Its apex height, m.
    pub apex_height_m: f64,
    /// Its range (the hand separation it implies), m.
    pub range_m: f64,
    /// Beat Δt, s.
    pub beat_s: f64,
    /// Period T = n Δt, s.
    pub period_s: f64,
    /// Dwell D, s.
    pub dwell_s: f64,
    /// T - D, s.
    pub required_flight_time_s: f64,
    /// T_f - (T - D), s.
    pub timing_mismatch_s: f64,
    /// abs(T_f - (T - D)) ≤ 1e-9 (T - D).
    pub synchronized: bool,
    /// The speed that synchronizes at this angle (eq. 8, or drag-corrected), m/s.
    pub synchronized_speed_m_s: Option<f64>,
    /// The apex height of that throw (with the model's drag), m.
    pub synchronized_apex_height_m: Option<f64>,
    /// The synchronizing speed without drag, eq. (8) with T_f = T - D: g T_f / (2 sinθ), m/s.
    pub synchronized_speed_ideal_m_s: f64,
    /// Its apex height, eq. (14): g T_f² / 8, m.
    pub synchronized_apex_height_ideal_m: f64,
    /// ∂T_f/∂u0 of the paper's formula, s per m/s.
    pub sensitivity_speed_s_per_m_s: f64,
    /// ∂T_f/∂θ of the paper's formula, s per rad.
    pub sensitivity_angle_s_per_rad: f64,
    /// First-order bounds.
    pub first_order: FirstOrder,
    /// Exact bounds from the model.
    pub exact: Exact,
    /// The combined speed-angle region.
    pub combined: Vec<CombinedRow>,
    /// Conditions (i)-(vi).
    pub conditions: Vec<Condition>,
    /// Plausibility warnings for juggling.
    pub warnings: Vec<String>,
}

/// A juggler's hands are about 0.2-0.6 m apart: a range beyond this is implausible.
pub const PLAUSIBLE_RANGE_M: f64 = 1.0;

fn flight_time<M: FlightModel + ?Sized>(model: &M, u: f64, th: f64) -> f64 {
    match Launch::new(u, th).and_then(|l| model.flight(&l)) {
        Ok(f) => f.flight_time_s,
        Err(_) => f64::NAN,
    }
}

/// The speed change (signed) that brings T_f to `target`, or None.
fn speed_change<M: FlightModel + ?Sized>(
    model: &M,
    u0: f64,
    th: f64,
    tf0: f64,
    target: f64,
) -> Option<f64> {
    let f = |u: f64| flight_time(model, u, th) - target;
    if target <= 0.0 {
        return None;
    }
    if target < tf0 {
        // T_f → 0 as u → 0: bracket [tiny, u0]
        let lo = (u0 * 1e-9).max(crate::param::Param::LaunchSpeed.range().min);
        let flo = f(lo);
        Bracket::new(lo, u0)
            .with_values(flo, tf0 - target)
            .solve(f)
            .map(|r| r.x - u0)
    } else {
        let mut hi = 2.0 * u0;
        while f(hi) < 0.0 {
            hi *= 2.0;
            if hi > 1e4 * u0 {
                return None;
            }
        }
        let fhi = f(hi);
        Bracket::new(u0, hi)
            .with_values(tf0 - target, fhi)
            .solve(f)
            .map(|r| r.x - u0)
    }
}

/// The angle (rad, in (0, π/2]) at speed u where T_f = target, or None.
fn angle_for<M: FlightModel + ?Sized>(model: &M, u: f64, target: f64) -> Option<f64> {
    let f = |th: f64| flight_time(model, u, th) - target;
    // just above the smallest launch angle, a micro-degree (1.745e-8 rad)
    let lo = 1.75e-8;
    let (flo, fhi) = (f(lo), f(FRAC_PI_2));
    if flo > 0.0 || fhi < 0.0 || !flo.is_finite() || !fhi.is_finite() {
        return None;
    }
    Bracket::new(lo, FRAC_PI_2)
        .with_values(flo, fhi)
        .solve(f)
        .map(|r| r.x)
}

/// Analyzes the cascade of `rhythm` thrown with `launch` under `model`.
pub fn analyze<M: FlightModel + ?Sized>(
    model: &M,
    rhythm: &Rhythm,
    launch: &Launch,
) -> Result<Stability, RhythmError> {
    let g = model.gravity_m_s2();
    let (u0, th) = (launch.speed_m_s(), launch.angle_rad());
    let f = model.flight(launch)?;
    let tf0 = f.flight_time_s;
    let beat = rhythm.beat_s();
    let required = rhythm.required_flight_time_s();
    let mismatch = tf0 - required;
    let synchronized = mismatch.abs() <= 1e-9 * required;
    let sync = speed_for_flight_time(model, th, required).ok();
    let sync_speed = sync.map(|d| d.launch.speed_m_s());

    let (sin, cos) = th.sin_cos();
    let first_order = FirstOrder::of(g, beat, launch);

    let exact = Exact {
        speed_m_s: [
            speed_change(model, u0, th, tf0, tf0 - beat),
            speed_change(model, u0, th, tf0, tf0 + beat),
        ],
        angle_deg: [
            if tf0 - beat > 0.0 {
                angle_for(model, u0, tf0 - beat).map(|a| (a - th).to_degrees())
            } else {
                None
            },
            angle_for(model, u0, tf0 + beat).map(|a| (a - th).to_degrees()),
        ],
    };

    // Combined region over the exact speed interval (or 1.5× the first-order one where a
    // side is unbounded), 21 samples.
    let du_lo = exact.speed_m_s[0].unwrap_or(-(u0.min(1.5 * first_order.speed_m_s)));
    let du_hi = exact.speed_m_s[1].unwrap_or(1.5 * first_order.speed_m_s);
    let combined = (0..21)
        .map(|i| {
            let du = du_lo + (du_hi - du_lo) * i as f64 / 20.0;
            let u = u0 + du;
            let angle_error_deg = if u <= 0.0 {
                None
            } else {
                let lo = if tf0 - beat > 0.0 {
                    angle_for(model, u, tf0 - beat)
                } else {
                    Some(0.0)
                };
                let hi = angle_for(model, u, tf0 + beat).or_else(|| {
                    // no angle reaches T_f + beat: every angle up to 90° stays inside
                    (flight_time(model, u, FRAC_PI_2) < tf0 + beat).then_some(FRAC_PI_2)
                });
                match (lo, hi) {
                    (Some(a), Some(b)) if a <= b => {
                        Some([(a - th).to_degrees(), (b - th).to_degrees()])
                    }
                    _ => None,
                }
            };
            CombinedRow {
                speed_error_m_s: du,
                angle_error_deg,
            }
        })
        .collect();

    let h = f.apex_height_m;
    let n = rhythm.balls();
    let speed_err = sync_speed.map(|s| (u0 - s).abs());
    let conditions = vec![
        Condition {
            id: "i",
            statement: "throw periodicity matches rhythm: t_f = nT",
            holds: synchronized,
            value: Some(tf0),
            limit: required,
            unit: "s",
            explanation: "The paper's \"nT\" reads T as the beat; with T the period it is eq. (7), T_f = T, and with a dwell D the flight must last T - D.".into(),
        },
        Condition {
            id: "ii",
            statement: "u0 > sqrt(2gH / sin²θ)",
            holds: u0 >= (2.0 * g * h).sqrt() / sin * (1.0 - 1e-12),
            value: Some(u0),
            limit: (2.0 * g * h).sqrt() / sin,
            unit: "m/s",
            explanation: "A tautology: H = u0² sin²θ/(2g) is computed from u0, so without drag both sides are equal (with drag H is lower and it holds trivially); it constrains nothing.".into(),
        },
        Condition {
            id: "iii",
            statement: "Δt ≥ T/n",
            holds: true,
            value: Some(beat),
            limit: rhythm.period_s() / n as f64,
            unit: "s",
            explanation: "A tautology: Δt is defined as T/n. Whether balls keep apart is a question for a collision check, not this inequality.".into(),
        },
        Condition {
            id: "iv",
            statement: "abs(δt_f) < T/n",
            holds: mismatch.abs() < beat,
            value: Some(mismatch.abs()),
            limit: beat,
            unit: "s",
            explanation: "A flight-time error of a whole beat puts a ball into another throw's slot; here δt_f is the nominal throw's own mismatch with the rhythm, T_f - (T - D).".into(),
        },
        Condition {
            id: "v",
            statement: "abs(δu0) < g/(2 sinθ) · T/n",
            holds: speed_err.is_some_and(|e| e < first_order.speed_m_s),
            value: speed_err,
            limit: first_order.speed_m_s,
            unit: "m/s",
            explanation: "The speed error that moves T_f by one beat to first order; here δu0 is the distance from the speed that synchronizes at this angle.".into(),
        },
        Condition {
            id: "vi",
            statement: "abs(δu0), abs(δθ), abs(δt) ≪ T/n",
            holds: mismatch.abs() / beat < 0.1,
            value: Some(mismatch.abs() / beat),
            limit: 0.1,
            unit: "beats",
            explanation: "Mixes units: it compares a speed (m/s), an angle (rad) and a time (s) with a time. Read here in its one consistent sense: the flight-time error in beats, with \"≪\" taken as below 0.1.".into(),
        },
    ];

    let mut warnings = Vec::new();
    if !synchronized {
        let fix = match sync_speed {
            Some(s) => format!("; {s:.4} m/s at {:.4}° would synchronize", th.to_degrees()),
            None => String::new(),
        };
        warnings.push(format!(
            "not synchronized: the flight time is {tf0:.4} s but {n} balls at a period of {:.4} s with a dwell of {:.4} s need {required:.4} s{fix}",
            rhythm.period_s(),
            rhythm.dwell_s()
        ));
    }
    if f.range_m > PLAUSIBLE_RANGE_M {
        warnings.push(format!(
            "the throw lands {:.3} m away, far beyond a juggler's hand separation of about 0.2-0.6 m",
            f.range_m
        ));
    }
    if mismatch.abs() >= beat {
        warnings.push(format!(
            "the flight-time mismatch ({:.4} s) is more than a whole beat ({beat:.4} s): this parameter set cannot be juggled as a {n}-ball pattern",
            mismatch.abs()
        ));
    }

    Ok(Stability {
        model: model.name(),
        gravity_m_s2: g,
        balls: n,
        speed_m_s: u0,
        angle_deg: launch.angle_deg(),
        flight_time_s: tf0,
        apex_height_m: h,
        range_m: f.range_m,
        beat_s: beat,
        period_s: rhythm.period_s(),
        dwell_s: rhythm.dwell_s(),
        required_flight_time_s: required,
        timing_mismatch_s: mismatch,
        synchronized,
        synchronized_speed_m_s: sync_speed,
        synchronized_apex_height_m: sync.map(|d| d.flight.apex_height_m),
        synchronized_speed_ideal_m_s: g * required / (2.0 * sin),
        synchronized_apex_height_ideal_m: g * required * required / 8.0,
        sensitivity_speed_s_per_m_s: 2.0 * sin / g,
        sensitivity_angle_s_per_rad: 2.0 * u0 * cos / g,
        first_order,
        exact,
        combined,
        conditions,
        warnings,
    })
}
