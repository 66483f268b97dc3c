//! Bounced throws (the siteswap modifier `B`): the ball leaves the hand, falls to the
//! floor, rebounds with its vertical velocity reversed and scaled by the coefficient of
//! restitution e (the horizontal one kept: a smooth floor), and rises to the catch.
//!
//! With the flight time T fixed, the launch that reaches the catch point is a root in
//! the launch velocity. Without drag the horizontal velocity is the distance over T and
//! the vertical one a root of one equation: released at vy from height h above the
//! floor, the ball meets it after t₁ = (vy + √(vy² + 2gh))/g at speed √(vy² + 2gh),
//! leaves it at e times that and must be at the catch height T − t₁ later. That equation
//! has up to three roots, each named as Juggling Lab names them (its `BouncePath`): by
//! the throw, up (vy ≥ 0) or down, and by the catch, while the ball still rises after
//! the bounce or once it falls:
//!
//! | modifier | style | thrown | caught |
//! |---|---|---|---|
//! | `B`, `BL` | lift | up | rising |
//! | `BF` | force | down | falling |
//! | `BHL` | hyperlift | up | falling |
//! | `BHF` | hyperforce | down | rising |
//!
//! A style written out (`BL`, `BF`, `BHL`, `BHF`) is that launch or an error naming
//! the ones that exist; a plain `B` takes the first that exists of lift, hyperlift,
//! force and hyperforce (Juggling Lab's order of fallbacks; Juggling Lab falls back
//! silently for every style and reads `BL` as `B`). With drag, the drag-free launch of
//! the chosen style starts Newton's method on the whole bounced flight (the model flown
//! to the floor, then from it; the Jacobian by central differences), which stops when the
//! re-flown catch is within 1e-12 of the flight's size, and must keep its style.
//!
//! Juggling Lab keeps 90 % of the energy at a bounce: e = √0.9 is the default.

use crate::design::DesignError;
use crate::flight::{FlightError, FlightModel, Launch3, Space, Vec3};
use crate::roots::Bracket;
use serde::Serialize;

/// The default coefficient of restitution: √0.9, 90 % of the energy kept.
pub const DEFAULT_RESTITUTION: f64 = 0.948_683_298_050_513_8;

/// The default floor height, m, relative to the throw points.
pub const DEFAULT_FLOOR_HEIGHT_M: f64 = -1.0;

/// Which of the bounced launches (see the module notes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Style {
    /// Thrown up, caught while rising after the bounce (`B`, `BL`).
    Lift,
    /// Thrown down, caught falling (`BF`).
    Force,
    /// Thrown up, caught falling (`BHL`).
    HyperLift,
    /// Thrown down, caught rising (`BHF`).
    HyperForce,
}

impl Style {
    /// A plain `B`'s styles, in Juggling Lab's order of fallbacks.
    const FALLBACKS: [Style; 4] = [
        Style::Lift,
        Style::HyperLift,
        Style::Force,
        Style::HyperForce,
    ];

    /// The style of a launch thrown up or not, caught rising or not.
    fn of(up: bool, rising: bool) -> Style {
        match (up, rising) {
            (true, true) => Style::Lift,
            (false, false) => Style::Force,
            (true, false) => Style::HyperLift,
            (false, true) => Style::HyperForce,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Style::Lift => "lift",
            Style::Force => "force",
            Style::HyperLift => "hyperlift",
            Style::HyperForce => "hyperforce",
        }
    }
}

/// A bounced throw aimed: its launch, where and when it meets the floor, how it leaves
/// it. Fields are in alphabetical order, the order of the JSON keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Bounced {
    /// The point where it meets the floor, m.
    pub floor_point_m: Vec3,
    /// Time from the release to the floor, s.
    pub floor_time_s: f64,
    /// The launch velocity, m/s.
    pub launch_velocity_m_s: Vec3,
    /// How far the re-flown bounce misses the catch point, m.
    pub miss_m: f64,
    /// The velocity leaving the floor, m/s.
    pub rebound_velocity_m_s: Vec3,
    /// Lift or force.
    pub style: Style,
}

/// The modifier that writes a style.
fn letters(s: Style) -> &'static str {
    match s {
        Style::Lift => "BL",
        Style::Force => "BF",
        Style::HyperLift => "BHL",
        Style::HyperForce => "BHF",
    }
}

/// Where a bounced throw from `from` at velocity `v` is after `t`: (position, time to
/// the floor, floor point, rebound velocity).
pub fn fly<M: FlightModel>(
    space: &Space<M>,
    from: Vec3,
    v: Vec3,
    t: f64,
    floor_y_m: f64,
    restitution: f64,
) -> Result<(Vec3, f64, Vec3, Vec3), FlightError> {
    let l1 = Launch3::from_velocity(v)?;
    let f1 = space.flight(&l1, floor_y_m - from[1])?;
    let t1 = f1.flight_time_s;
    let p = f1.landing_position_m;
    let floor = [from[0] + p[0], floor_y_m, from[2] + p[2]];
    let w = f1.landing_velocity_m_s;
    let v2 = [w[0], -restitution * w[1], w[2]];
    if t1 >= t {
        // not at the floor yet: where the first part is at t (far from any catch)
        let s = space.state(&l1, t)?;
        let at = [
            from[0] + s.position_m[0],
            from[1] + s.position_m[1],
            from[2] + s.position_m[2],
        ];
        return Ok((at, t1, floor, v2));
    }
    let l2 = Launch3::from_velocity(v2)?;
    let s = space.state(&l2, t - t1)?;
    let at = [
        floor[0] + s.position_m[0],
        floor[1] + s.position_m[1],
        floor[2] + s.position_m[2],
    ];
    Ok((at, t1, floor, v2))
}

/// The drag-free vertical launch velocities of a bounce from height `y0` to `yc` in `t`
/// over a floor at `yf`, in increasing order, each with its style.
fn ideal_vertical(y0: f64, yc: f64, yf: f64, t: f64, g: f64, e: f64) -> Vec<(f64, Style)> {
    let h = y0 - yf;
    roots_of_bounce(y0, yc, yf, t, g, e)
        .into_iter()
        .map(|vy| {
            let v1 = (vy * vy + 2.0 * g * h).sqrt();
            let tau = t - (vy + v1) / g;
            (vy, Style::of(vy >= 0.0, e * v1 - g * tau > 0.0))
        })
        .collect()
}

/// The roots of [`ideal_vertical`], in increasing order.
fn roots_of_bounce(y0: f64, yc: f64, yf: f64, t: f64, g: f64, e: f64) -> Vec<f64> {
    let h = y0 - yf;
    let f = |vy: f64| -> f64 {
        let v1 = (vy * vy + 2.0 * g * h).sqrt();
        let t1 = (vy + v1) / g;
        let tau = t - t1;
        if tau <= 0.0 {
            // still falling at t: far below the catch
            return yf - yc - 1.0 - (t1 - t);
        }
        yf + e * v1 * tau - 0.5 * g * tau * tau - yc
    };
    let vmax = g * t + 2.0 * (h + (yc - yf).abs()) / t + 10.0;
    const N: usize = 4000;
    let mut roots = Vec::new();
    let mut prev = (-vmax, f(-vmax));
    for i in 1..=N {
        let vy = -vmax + 2.0 * vmax * i as f64 / N as f64;
        let fv = f(vy);
        if prev.1 == 0.0 {
            roots.push(prev.0);
        } else if prev.1.signum() != fv.signum() {
            if let Some(r) = Bracket::new(prev.0, vy)
                .with_values(prev.1, fv)
                .with_tolerance(1e-15)
                .solve(f)
            {
                // a true crossing, not the jump where the floor comes after t
                if f(r.x).abs() < 1e-6 {
                    roots.push(r.x);
                }
            }
        }
        prev = (vy, fv);
    }
    roots
}

/// The launch of a bounced throw from `from` to `to` in `t` (see the module notes), of
/// the style asked for (`None`: a plain `B`, the first that exists of lift, hyperlift,
/// force and hyperforce); a style that does not exist is an error naming those that
/// do.
pub fn aim<M: FlightModel>(
    space: &Space<M>,
    from: Vec3,
    to: Vec3,
    t: f64,
    floor_y_m: f64,
    restitution: f64,
    want: Option<Style>,
) -> Result<Bounced, DesignError> {
    let unreachable = |why: String| DesignError::Unreachable {
        what: format!(
            "a bounce off the floor at {floor_y_m} m to ({:.4}, {:.4}, {:.4}) m in {t:.6} s",
            to[0], to[1], to[2]
        ),
        why,
    };
    if floor_y_m >= from[1].min(to[1]) {
        return Err(unreachable(format!(
            "the floor must be below the throw and catch points (y = {} m and {} m)",
            from[1], to[1]
        )));
    }
    let g = space.model().gravity_m_s2();
    let roots = ideal_vertical(from[1], to[1], floor_y_m, t, g, restitution);
    if roots.is_empty() {
        return Err(unreachable(
            "no launch of that flight time bounces to the catch height (the flight is too short to reach the floor and rise again)".into(),
        ));
    }
    // one launch per style: of two with the same style, the greatest vertical velocity
    // of a lift or hyperlift, the least of a force or hyperforce (the roots ascend)
    let pick = |w: Style| -> Option<f64> {
        let mut of = roots.iter().filter(|r| r.1 == w).map(|r| r.0);
        match w {
            Style::Lift | Style::HyperLift => of.next_back(),
            Style::Force | Style::HyperForce => of.next(),
        }
    };
    let order = match want {
        Some(w) => vec![w],
        None => Style::FALLBACKS.to_vec(),
    };
    let problem = Problem {
        space,
        from,
        to,
        t,
        floor_y_m,
        restitution,
    };
    // a plain B goes on to the next style where one fails under drag
    let mut failed = None;
    for w in order {
        if let Some(vy) = pick(w) {
            match problem.newton(vy, w) {
                Ok(b) => return Ok(b),
                Err(why) => {
                    failed.get_or_insert(why);
                }
            }
        }
    }
    if let Some(why) = failed {
        return Err(unreachable(why));
    }
    let exist: Vec<String> = Style::FALLBACKS
        .into_iter()
        .filter_map(|w| {
            pick(w).map(|vy| {
                format!(
                    "a {} bounce ({}), thrown {} at {:.3} m/s vertically",
                    w.name(),
                    letters(w),
                    if vy >= 0.0 { "up" } else { "down" },
                    vy.abs()
                )
            })
        })
        .collect();
    let asked = want.map_or("bounce", Style::name);
    Err(unreachable(format!(
        "no {asked} bounce has that flight time; the launches that bounce to the catch: {} (write that, or change the beat or the floor)",
        exist.join("; ")
    )))
}

/// A bounced throw to aim: from `from` to `to` in `t` over the floor at `floor_y_m`.
struct Problem<'a, M: FlightModel> {
    space: &'a Space<M>,
    from: Vec3,
    to: Vec3,
    t: f64,
    floor_y_m: f64,
    restitution: f64,
}

impl<M: FlightModel> Problem<'_, M> {
    /// Newton's method on the whole bounced flight from the drag-free launch `vy` of
    /// style `style`; the launch, or why not.
    fn newton(&self, vy: f64, style: Style) -> Result<Bounced, String> {
        let Problem {
            space,
            from,
            to,
            t,
            floor_y_m,
            restitution,
        } = *self;
        let fail = |e: FlightError| e.to_string();
        let mut v = [(to[0] - from[0]) / t, vy, (to[2] - from[2]) / t];
        let scale = (to[0] - from[0])
            .hypot(to[2] - from[2])
            .max(from[1] - floor_y_m)
            .max(to[1] - floor_y_m);
        let miss = |v: Vec3| -> Result<Vec3, String> {
            let (at, ..) = fly(space, from, v, t, floor_y_m, restitution).map_err(fail)?;
            Ok([at[0] - to[0], at[1] - to[1], at[2] - to[2]])
        };
        let norm = |r: Vec3| r[0].hypot(r[1]).hypot(r[2]);
        let mut r = miss(v)?;
        for _ in 0..50 {
            if norm(r) <= 1e-12 * scale {
                break;
            }
            // the Jacobian by central differences
            let mut jac = nalgebra::Matrix3::<f64>::zeros();
            for k in 0..3 {
                let h = 1e-6 * v[k].abs().max(1.0);
                let (mut a, mut b) = (v, v);
                a[k] += h;
                b[k] -= h;
                let (ra, rb) = (miss(a)?, miss(b)?);
                for i in 0..3 {
                    jac[(i, k)] = (ra[i] - rb[i]) / (2.0 * h);
                }
            }
            let Some(dv) = jac.lu().solve(&nalgebra::Vector3::new(r[0], r[1], r[2])) else {
                break;
            };
            let next = [v[0] - dv[0], v[1] - dv[1], v[2] - dv[2]];
            let rn = miss(next)?;
            if norm(rn) >= norm(r) {
                break;
            }
            (v, r) = (next, rn);
        }
        let (at, t1, floor, v2) = fly(space, from, v, t, floor_y_m, restitution).map_err(fail)?;
        let m = norm([at[0] - to[0], at[1] - to[1], at[2] - to[2]]);
        if m.is_nan() || m > 1e-9 * scale.max(1e-3) || t1 >= t {
            return Err(format!(
                "the best {} launch found misses the catch by {m:.3e} m",
                style.name()
            ));
        }
        // the launch keeps its style under drag: thrown up or down, caught rising or not
        // (a velocity within 1e-9 of g·T of zero counts as either)
        let vc = space
            .state(&Launch3::from_velocity(v2).map_err(fail)?, t - t1)
            .map_err(fail)?
            .velocity_m_s[1];
        let tol = 1e-9 * space.model().gravity_m_s2() * t;
        let up_ok =
            v[1].abs() <= tol || (v[1] > 0.0) == matches!(style, Style::Lift | Style::HyperLift);
        let rising_ok =
            vc.abs() <= tol || (vc > 0.0) == matches!(style, Style::Lift | Style::HyperForce);
        if !(up_ok && rising_ok) {
            return Err(format!(
                "with this model the {} bounce's launch turns into a {} bounce",
                style.name(),
                Style::of(v[1] >= 0.0, vc > 0.0).name()
            ));
        }
        Ok(Bounced {
            floor_point_m: floor,
            floor_time_s: t1,
            launch_velocity_m_s: v,
            miss_m: m,
            rebound_velocity_m_s: v2,
            style,
        })
    }
}
