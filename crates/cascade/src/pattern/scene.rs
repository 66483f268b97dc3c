//! A pattern ready to animate: the few numbers per throw from which a viewer draws every
//! ball at any time, with no integration per frame.
//!
//! Every flight is stored once per distinct throw (value and hands) as a
//! [`Path`]: the drag-free parabola in closed form, or, for a model with air, a Chebyshev
//! series of the model's own trajectory ([`Space::state`]) on the flight, in pieces (split
//! at the apex, then halved where needed) of the lowest degree whose largest error at
//! 2n + 1 check points is under [`FIT_TOLERANCE_M`] (per metre of flight) — Clenshaw's sum in the page, or in [`Scene::positions`]. A ball in a
//! hand moves from the catch point to the throw point as in
//! [`Juggle::simulate`](super::juggle::Juggle::simulate) (smoothstep along the line, a
//! sine dip of the scoop depth). The schedule is one hand period: throw `i` is made at
//! `throw_s + k·period_s` for every integer k.
//!
//! Each throw also carries its margins: the timing bound of the rhythm (a release early
//! or late by one beat takes another throw's slot) and the exact speed and elevation
//! changes that move its flight time by one beat, found by Brent's method on the model in
//! space, to the throw's own catch height.
//!
//! ```
//! use cascade::flight::{Ideal, Model};
//! use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
//! use cascade::pattern::siteswap::ValidSiteswap;
//! let ss = ValidSiteswap::parse("3").unwrap();
//! let timing = Timing::new(0.25, Dwell::Ratio(0.5)).unwrap();
//! let model = Model::Ideal(Ideal::new(9.81).unwrap());
//! let scene = Juggle::new(ss, timing, Hands::default(), model)?.scene()?;
//! // three balls at every instant, each in a hand or in flight
//! assert_eq!(scene.positions(0.1).len(), 3);
//! # Ok::<(), cascade::pattern::juggle::JuggleError>(())
//! ```

use super::juggle::{Hands, Juggle, JuggleError, ThrowPlan};
use super::report::TimingSummary;
use crate::flight::{FlightModel, Launch3, Space, Vec3};
use crate::roots::Bracket;
use serde::Serialize;
use std::f64::consts::PI;

/// The largest error of a Chebyshev path against the model's trajectory, per metre of the
/// flight's extent (at least 1 m): 1e-11, a hundred times below the 1e-9 m a viewer is
/// held to.
pub const FIT_TOLERANCE_M: f64 = 1e-11;

/// The Chebyshev degrees tried, lowest first.
const DEGREES: [usize; 5] = [8, 12, 16, 24, 32];

/// One flight from its release point, τ ∈ [0, duration_s] after release.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Path {
    /// The drag-free flight: r(τ) = v τ - ½ g τ² ŷ.
    Parabola {
        /// The flight time, s.
        duration_s: f64,
        /// Gravity, m/s².
        gravity_m_s2: f64,
        /// The launch velocity, m/s.
        velocity_m_s: Vec3,
    },
    /// Piecewise Chebyshev series of the model's trajectory: on each piece [a, b],
    /// r(τ) = Σ c_k T_k((2τ - a - b)/(b - a)) for each of x, y, z, m.
    Chebyshev {
        /// The flight time, s.
        duration_s: f64,
        /// The largest error found at the check points against the model, m.
        max_error_m: f64,
        /// The pieces, in time order, covering [0, duration_s].
        pieces: Vec<Piece>,
    },
}

/// One piece of a Chebyshev path.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Piece {
    /// Coefficients of x, y and z, m (as many for each).
    pub coefficients: [Vec<f64>; 3],
    /// Where the piece ends, s after release.
    pub end_s: f64,
    /// Where it starts, s after release.
    pub start_s: f64,
}

impl Piece {
    fn at(&self, tau_s: f64) -> Vec3 {
        let (a, b) = (self.start_s, self.end_s);
        let x = ((2.0 * tau_s - a - b) / (b - a)).clamp(-1.0, 1.0);
        std::array::from_fn(|k| clenshaw(&self.coefficients[k], x))
    }
}

impl Path {
    /// The position relative to the release point at τ (clamped to the flight), m.
    pub fn at(&self, tau_s: f64) -> Vec3 {
        match self {
            Path::Parabola {
                duration_s,
                gravity_m_s2,
                velocity_m_s: v,
            } => {
                let t = tau_s.clamp(0.0, *duration_s);
                [v[0] * t, v[1] * t - 0.5 * gravity_m_s2 * t * t, v[2] * t]
            }
            Path::Chebyshev { pieces, .. } => {
                // the first piece that ends after τ (the last for τ past the end)
                let i = pieces
                    .partition_point(|p| p.end_s < tau_s)
                    .min(pieces.len() - 1);
                pieces[i].at(tau_s)
            }
        }
    }

    /// The flight time, s.
    pub fn duration_s(&self) -> f64 {
        match self {
            Path::Parabola { duration_s, .. } | Path::Chebyshev { duration_s, .. } => *duration_s,
        }
    }
}

/// Σ c_k T_k(x) by Clenshaw's recurrence (the page evaluates it in the same order).
fn clenshaw(c: &[f64], x: f64) -> f64 {
    let (mut b1, mut b2) = (0.0, 0.0);
    for &ck in c.iter().skip(1).rev() {
        let b0 = 2.0 * x * b1 - b2 + ck;
        b2 = b1;
        b1 = b0;
    }
    x * b1 - b2 + c.first().copied().unwrap_or(0.0)
}

/// How far a throw may be off before the ball takes another throw's slot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Margins {
    /// The release-time bound abs(δt) < Δt, s (one beat).
    pub timing_s: f64,
    /// The exact speed changes [slower, faster] (along the launch direction) that move
    /// the flight time by one beat, m/s; None where none does.
    pub speed_m_s: [Option<f64>; 2],
    /// The same as percentages of the launch speed.
    pub speed_percent: [Option<f64>; 2],
    /// The exact elevation changes [lower, higher] (at the same speed and azimuth) that
    /// move the flight time by one beat, degrees; None where none does (no elevation up to
    /// 90° adds a beat, say).
    pub angle_deg: [Option<f64>; 2],
}

/// One throw of the hand period, as the viewer draws and explains it. Fields are in
/// alphabetical order, the order of the JSON keys.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneThrow {
    /// Elevation correction for drag, degrees.
    pub angle_correction_deg: f64,
    /// Launch elevation, degrees.
    pub angle_deg: f64,
    /// Apex height above the release, m (None: no apex).
    pub apex_height_m: Option<f64>,
    /// Launch azimuth, degrees.
    pub azimuth_deg: f64,
    /// Beat of the throw within the hand period.
    pub beat: u64,
    /// The time of the catch in the hand period (may pass its end), s.
    pub catch_s: f64,
    /// The catching hand.
    pub catch_hand: u8,
    /// Flight time, s.
    pub flight_time_s: f64,
    /// The throw point, m.
    pub from_m: Vec3,
    /// The throwing hand.
    pub hand: u8,
    /// The drag-free launch velocity to the same catch point in the same time, m/s.
    pub ideal_velocity_m_s: Vec3,
    /// Launch speed without drag, m/s.
    pub ideal_speed_m_s: f64,
    /// The throw as written.
    pub label: String,
    /// Beat at which the ball is thrown again (by the catching hand).
    pub land_beat: u64,
    /// Its margins.
    pub margins: Margins,
    /// The catching hand's throw point, where it carries the ball after the catch, m.
    pub next_from_m: Vec3,
    /// The time the catching hand throws this ball again, s (the hold is from `catch_s`
    /// to here).
    pub next_throw_s: f64,
    /// The orbit (index into the pattern's orbits).
    pub orbit: usize,
    /// Index into [`Scene::paths`].
    pub path: usize,
    /// Launch speed with the model, m/s.
    pub speed_m_s: f64,
    /// Speed correction for drag, percent.
    pub speed_correction_percent: f64,
    /// The time of the throw in the hand period, s.
    pub throw_s: f64,
    /// The drag-free launch thrown in the model's air, flown until it comes down to the
    /// catch height: where the throw would go without the drag correction (an index into
    /// [`Scene::paths`]; None without air, or where it never comes down to the catch).
    pub uncorrected_path: Option<usize>,
    /// The catch point, m.
    pub to_m: Vec3,
    /// Its value in beats.
    pub value: u32,
}

/// The box that holds every path and hand point, m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Bounds {
    /// Lowest x, y, z.
    pub min_m: Vec3,
    /// Highest x, y, z.
    pub max_m: Vec3,
}

/// One ball at one time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BallAt {
    /// The throw that carries it (in flight) or brought it to the hand that holds it: an
    /// index into [`Scene::throws`].
    pub throw: usize,
    /// In flight (else held, after the catch of `throw`).
    pub in_flight: bool,
    /// Position, m.
    pub position_m: Vec3,
}

/// Everything a viewer needs to animate a pattern. Fields are in alphabetical order, the
/// order of the JSON keys.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scene {
    /// The ball's radius for drawing, m (the model's ball, else 0.0325 m).
    pub ball_radius_m: f64,
    /// Number of balls.
    pub balls: u32,
    /// The box of all flights and hands.
    pub bounds: Bounds,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
    /// The hands.
    pub hands: Hands,
    /// The flight model's name.
    pub model: &'static str,
    /// Number of orbits.
    pub orbits: usize,
    /// The distinct flights.
    pub paths: Vec<Path>,
    /// The pattern as given.
    pub pattern: String,
    /// The hand period, beats.
    pub period_beats: u64,
    /// The hand period, s.
    pub period_s: f64,
    /// Synchronous notation.
    pub synchronous: bool,
    /// The throws of one hand period (no 0s), in time order.
    pub throws: Vec<SceneThrow>,
    /// The timing.
    pub timing: TimingSummary,
    /// The wind, m/s.
    pub wind_m_s: Vec3,
}

impl Scene {
    /// Every ball at time `t_s` (any real time: the schedule repeats every period), in
    /// throw order; a ball at a catch is counted once (in the hand).
    pub fn positions(&self, t_s: f64) -> Vec<BallAt> {
        let p = self.period_s;
        let hold = self.hands.scoop_depth_m();
        let mut out = Vec::with_capacity(self.balls as usize);
        for (i, th) in self.throws.iter().enumerate() {
            // the repetitions k of this throw whose flight or hold covers t
            let k_lo = ((t_s - th.next_throw_s) / p).floor() as i64;
            let k_hi = ((t_s - th.throw_s) / p).floor() as i64;
            for k in k_lo..=k_hi {
                let shift = k as f64 * p;
                let (s, c, e) = (
                    th.throw_s + shift,
                    th.catch_s + shift,
                    th.next_throw_s + shift,
                );
                if t_s >= s && t_s < c {
                    let r = self.paths[th.path].at(t_s - s);
                    out.push(BallAt {
                        throw: i,
                        in_flight: true,
                        position_m: std::array::from_fn(|d| th.from_m[d] + r[d]),
                    });
                } else if t_s >= c && t_s < e {
                    out.push(BallAt {
                        throw: i,
                        in_flight: false,
                        position_m: held(th, hold, (t_s - c) / (e - c)),
                    });
                }
            }
        }
        out
    }
}

/// A held ball, a fraction `u` of the way from the catch point to the next throw point,
/// as [`Juggle::simulate`](super::juggle::Juggle::simulate) moves it.
fn held(th: &SceneThrow, depth: f64, u: f64) -> Vec3 {
    super::juggle::carried(th.to_m, th.next_from_m, depth, u)
}

impl<M: FlightModel> Juggle<M> {
    /// The pattern ready to animate: one path per distinct flight, each throw of the hand
    /// period with its schedule and margins. Fails only where the model fails to fly a
    /// planned throw again.
    pub fn scene(&self) -> Result<Scene, JuggleError> {
        let unsupported = |what| JuggleError::Unsupported {
            pattern: self.siteswap().text().to_string(),
            what,
        };
        if self.plans().iter().any(|p| p.bounce.is_some()) {
            return Err(unsupported("bounced throws in the viewer"));
        }
        // the side view and the ladder draw one juggler's two hands
        if self.siteswap().jugglers() > 1 {
            return Err(unsupported("passing patterns in the viewer"));
        }
        if self
            .plans()
            .iter()
            .any(|p| self.timing().release_lead_s(p.value) > 0.0)
        {
            return Err(unsupported("1s thrown early in the viewer"));
        }
        let space = self.space();
        let timing = *self.timing();
        let b = timing.beat_s();
        let ss = self.siteswap();
        let hp = ss.hand_period();
        let orbits = ss.throw_orbits();
        let hands = self.hands();
        let mut paths: Vec<Path> = Vec::new();
        let mut margins: Vec<Margins> = Vec::new();
        let mut uncorrected: Vec<Option<usize>> = Vec::new();
        let mut path_of = std::collections::HashMap::new();
        let mut throws = Vec::new();
        for (i, (plan, placed)) in self.plans().iter().zip(ss.placed_throws()).enumerate() {
            let (Some(launch), Some(ideal)) = (self.launch_of(plan), self.ideal_launch_of(plan))
            else {
                continue;
            };
            let err = |source: crate::flight::FlightError| JuggleError::Design {
                value: plan.value,
                hand: plan.hand,
                source: source.into(),
            };
            let key = (plan.value, plan.hand, plan.catch_hand);
            let (path, m) = match path_of.get(&key) {
                Some(&k) => k,
                None => {
                    paths.push(fit(space, &launch, plan.flight_time_s).map_err(err)?);
                    let k = paths.len() - 1;
                    margins.push(margins_of(space, plan, &launch, b));
                    let unc = if space.model().feels_air() {
                        space
                            .flight(&ideal, plan.to_m[1] - plan.from_m[1])
                            .ok()
                            .and_then(|f| fit(space, &ideal, f.flight_time_s).ok())
                    } else {
                        None
                    };
                    uncorrected.push(unc.map(|p| {
                        paths.push(p);
                        paths.len() - 1
                    }));
                    path_of.insert(key, (k, margins.len() - 1));
                    (k, margins.len() - 1)
                }
            };
            let throw_s = plan.beat as f64 * b;
            throws.push(SceneThrow {
                angle_correction_deg: plan.angle_correction_deg,
                angle_deg: plan.angle_deg,
                apex_height_m: plan.apex_height_m,
                azimuth_deg: plan.azimuth_deg,
                beat: plan.beat,
                catch_s: throw_s + plan.flight_time_s,
                catch_hand: plan.catch_hand,
                flight_time_s: plan.flight_time_s,
                from_m: plan.from_m,
                hand: plan.hand,
                ideal_velocity_m_s: ideal.velocity_m_s(),
                ideal_speed_m_s: plan.ideal_speed_m_s,
                label: plan.label.clone(),
                land_beat: placed.land_beat,
                margins: margins[m],
                next_from_m: hands.throw_point(plan.catch_hand),
                next_throw_s: placed.land_beat as f64 * b,
                orbit: orbits[i].unwrap_or(0),
                path,
                speed_m_s: plan.speed_m_s,
                speed_correction_percent: plan.speed_correction_percent,
                throw_s,
                to_m: plan.to_m,
                uncorrected_path: uncorrected[m],
                value: plan.value,
            });
        }
        throws.sort_by_key(|t| (t.beat, t.hand));
        let bounds = bounds_of(&throws, &paths, hands);
        Ok(Scene {
            ball_radius_m: space
                .model()
                .ball_radius_m()
                .unwrap_or(super::report::DEFAULT_BALL_RADIUS_M),
            balls: self.balls(),
            bounds,
            gravity_m_s2: space.model().gravity_m_s2(),
            hands: hands.clone(),
            model: space.model().name(),
            orbits: ss.orbits().len(),
            paths,
            pattern: ss.text().to_string(),
            period_beats: hp,
            period_s: hp as f64 * b,
            synchronous: ss.is_synchronous(),
            throws,
            timing: TimingSummary::of(&timing, self.balls()),
            wind_m_s: space.wind_m_s(),
        })
    }
}

/// The path of one planned launch over its flight time `t`.
fn fit<M: FlightModel>(
    space: &Space<M>,
    launch: &Launch3,
    t: f64,
) -> Result<Path, crate::flight::FlightError> {
    if !space.model().feels_air() {
        return Ok(Path::Parabola {
            duration_s: t,
            gravity_m_s2: space.model().gravity_m_s2(),
            velocity_m_s: launch.velocity_m_s(),
        });
    }
    let at = |tau: f64| space.state(launch, tau).map(|s| s.position_m);
    // the extent of the flight sets the tolerance
    let extent = (0..=16)
        .map(|i| at(t * i as f64 / 16.0))
        .collect::<Result<Vec<Vec3>, _>>()?
        .iter()
        .map(|p| p[0].abs().max(p[1].abs()).max(p[2].abs()))
        .fold(1.0_f64, f64::max);
    let tol = FIT_TOLERANCE_M * extent;
    // the model's trajectory may be flown in two branches, rising and falling: the apex
    // is a natural seam
    let apex = space
        .flight(launch, 0.0)
        .ok()
        .and_then(|f| f.apex_time_s)
        .filter(|&ta| ta > 0.0 && ta < t);
    let mut pieces = Vec::new();
    let mut worst = 0.0_f64;
    let seams: Vec<f64> = match apex {
        Some(ta) => vec![0.0, ta, t],
        None => vec![0.0, t],
    };
    for w in seams.windows(2) {
        fit_pieces(&at, w[0], w[1], tol, 0, &mut pieces, &mut worst)?;
    }
    Ok(Path::Chebyshev {
        duration_s: t,
        max_error_m: worst,
        pieces,
    })
}

/// Fits [a, b] with the lowest degree that meets `tol`, else halves it (at most 8 times).
fn fit_pieces(
    at: &dyn Fn(f64) -> Result<Vec3, crate::flight::FlightError>,
    a: f64,
    b: f64,
    tol: f64,
    depth: u32,
    out: &mut Vec<Piece>,
    worst: &mut f64,
) -> Result<(), crate::flight::FlightError> {
    let mut best: Option<(Piece, f64)> = None;
    for &n in &DEGREES {
        let map = |x: f64| 0.5 * (a + b) + 0.5 * (b - a) * x;
        let nodes = (0..n)
            .map(|j| at(map((PI * (j as f64 + 0.5) / n as f64).cos())))
            .collect::<Result<Vec<Vec3>, _>>()?;
        let coefficients: [Vec<f64>; 3] = std::array::from_fn(|d| {
            (0..n)
                .map(|k| {
                    let s: f64 = nodes
                        .iter()
                        .enumerate()
                        .map(|(j, v)| v[d] * (PI * k as f64 * (j as f64 + 0.5) / n as f64).cos())
                        .sum();
                    s * if k == 0 { 1.0 } else { 2.0 } / n as f64
                })
                .collect()
        });
        let piece = Piece {
            coefficients,
            end_s: b,
            start_s: a,
        };
        let mut err = 0.0_f64;
        for i in 0..=2 * n {
            let tau = a + (b - a) * i as f64 / (2 * n) as f64;
            let (want, got) = (at(tau)?, piece.at(tau));
            err = (0..3).map(|d| (got[d] - want[d]).abs()).fold(err, f64::max);
        }
        let done = err <= tol;
        if best.as_ref().is_none_or(|(_, e)| err < *e) {
            best = Some((piece, err));
        }
        if done {
            break;
        }
    }
    let (mut piece, err) = best.expect("DEGREES is not empty");
    if err > tol && depth < 8 {
        let m = 0.5 * (a + b);
        fit_pieces(at, a, m, tol, depth + 1, out, worst)?;
        return fit_pieces(at, m, b, tol, depth + 1, out, worst);
    }
    // trailing coefficients far below the tolerance change nothing a viewer sees
    for c in &mut piece.coefficients {
        let mut dropped = 0.0;
        while c.len() > 2 {
            let last = c[c.len() - 1].abs();
            if dropped + last > 1e-3 * tol {
                break;
            }
            dropped += last;
            c.pop();
        }
    }
    *worst = worst.max(err);
    out.push(piece);
    Ok(())
}

/// The margins of a planned throw under `space`, for the beat `beat`.
fn margins_of<M: FlightModel>(
    space: &Space<M>,
    plan: &ThrowPlan,
    launch: &Launch3,
    beat: f64,
) -> Margins {
    let h = plan.to_m[1] - plan.from_m[1];
    let f0 = plan.flight_time_s;
    let v = launch.velocity_m_s();
    let u = launch.speed_m_s();
    let flight = |l: Result<Launch3, _>| -> Option<f64> {
        let l = l.ok()?;
        let f = space.flight(&l, h).ok()?.flight_time_s;
        f.is_finite().then_some(f)
    };
    let by_speed = |s: f64| flight(Launch3::from_velocity(v.map(|c| c * s / u)));
    let (el, az) = (launch.elevation_deg(), launch.azimuth_deg());
    let by_angle = |a: f64| flight(Launch3::from_degrees(u, a, az));
    // speeds from u toward 0 and toward 10⁴·u, elevations toward -90° and up to 90°
    let slower: Vec<f64> = (0..40)
        .map(|k| u * (1.0 - (0.01 * 2f64.powi(k)).min(1.0 - 1e-9)))
        .collect();
    let faster: Vec<f64> = (0..20).map(|k| u * (1.0 + 0.01 * 2f64.powi(k))).collect();
    let lower: Vec<f64> = (0..12)
        .map(|k| (el - 0.25 * 2f64.powi(k)).max(-89.999))
        .collect();
    let higher: Vec<f64> = (0..12)
        .map(|k| (el + 0.25 * 2f64.powi(k)).min(90.0))
        .collect();
    // the change from x0 along the candidates xs that makes the flight last `target`
    let side = |f: &dyn Fn(f64) -> Option<f64>, x0: f64, xs: &[f64], target: f64| {
        if target <= 0.0 {
            return None;
        }
        crossing(f, x0, f0 - target, xs, target).map(|x| x - x0)
    };
    // the slower (lower) side for the shorter flight, the faster (higher) for the longer
    let s_lo = side(&by_speed, u, &slower, f0 - beat);
    let s_hi = side(&by_speed, u, &faster, f0 + beat);
    let a_lo = side(&by_angle, el, &lower, f0 - beat);
    let a_hi = side(&by_angle, el, &higher, f0 + beat);
    let pct = |d: Option<f64>| d.map(|d| 100.0 * d / u);
    Margins {
        timing_s: beat,
        speed_m_s: [s_lo, s_hi],
        speed_percent: [pct(s_lo), pct(s_hi)],
        angle_deg: [a_lo, a_hi],
    }
}

/// The x where f(x) = target, walking from x0 (where f - target = `g0`) through the
/// candidates `xs` (monotone away from x0) to the first sign change, then Brent; where
/// the model stops flying between two candidates, bisection finds the last x it flies.
fn crossing(
    f: &dyn Fn(f64) -> Option<f64>,
    x0: f64,
    g0: f64,
    xs: &[f64],
    target: f64,
) -> Option<f64> {
    let (mut a, mut ga) = (x0, g0);
    let g = |y: f64| f(y).map_or(f64::NAN, |v| v - target);
    for &x in xs {
        if x == a {
            continue;
        }
        let (x, gx, last) = match f(x) {
            Some(v) => (x, v - target, false),
            None => {
                // the last x the model flies between a and x
                let (mut good, mut g_good, mut bad) = (a, ga, x);
                for _ in 0..60 {
                    let m = 0.5 * (good + bad);
                    match f(m) {
                        Some(v) => (good, g_good) = (m, v - target),
                        None => bad = m,
                    }
                }
                (good, g_good, true)
            }
        };
        if gx == 0.0 {
            return Some(x);
        }
        if gx.signum() != ga.signum() {
            return Bracket::new(a, x).with_values(ga, gx).solve(g).map(|r| r.x);
        }
        if last {
            return None;
        }
        (a, ga) = (x, gx);
    }
    None
}

/// The box of every throw's path (sampled), throw and catch point.
fn bounds_of(throws: &[SceneThrow], paths: &[Path], hands: &Hands) -> Bounds {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut add = |p: Vec3| {
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    };
    for h in 0..hands.hands().len() as u8 {
        add(hands.throw_point(h));
        add(hands.catch_point(h));
    }
    for th in throws {
        let path = &paths[th.path];
        for i in 0..=64 {
            let r = path.at(path.duration_s() * i as f64 / 64.0);
            add(std::array::from_fn(|d| th.from_m[d] + r[d]));
        }
    }
    Bounds {
        min_m: lo,
        max_m: hi,
    }
}

/// Everything that makes a scene, as data: what a viewer sends to recompute it (the
/// command line builds the same). Fields are in alphabetical order.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// The beat, s.
    pub beat_s: f64,
    /// Height of the catch points above the throw points, m.
    pub catch_height_m: f64,
    /// How far outside its throw point each hand catches, m.
    pub catch_offset_m: f64,
    /// Depth z of hand 0's and hand 1's points, m.
    pub depth_offset_m: [f64; 2],
    /// The dwell, s; used where `dwell_ratio` is None.
    pub dwell_s: Option<f64>,
    /// The dwell as a ratio of the hand's cycle D/(D + V).
    pub dwell_ratio: Option<f64>,
    /// Distance between the hands' throw points, m.
    pub hand_separation_m: f64,
    /// The flight model.
    pub model: ModelSpec,
    /// The pattern (siteswap).
    pub pattern: String,
}

/// A flight model as data.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum ModelSpec {
    /// No air.
    Ideal {
        /// Gravity, m/s².
        gravity_m_s2: f64,
    },
    /// Linear drag F = -m λ v.
    Linear {
        /// Gravity, m/s².
        gravity_m_s2: f64,
        /// λ, 1/s.
        rate_per_s: f64,
    },
    /// Quadratic drag F = -m b abs(v) v.
    Quadratic {
        /// b, 1/m.
        b_per_m: f64,
        /// Gravity, m/s².
        gravity_m_s2: f64,
        /// Integrate rather than use the hodograph.
        integrator: bool,
    },
    /// A physical ball in air at 20 °C.
    Ball {
        /// A constant drag coefficient (None: the preset's).
        drag_coefficient: Option<f64>,
        /// Gravity, m/s².
        gravity_m_s2: f64,
        /// Integrate rather than use the hodograph.
        integrator: bool,
        /// Morrison's C_d(Re) instead of a constant.
        morrison: bool,
        /// The preset's name ("beanbag", "stage").
        preset: String,
    },
}

/// Why a [`SceneSpec`] makes no scene: the library's own error, whichever part refused.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum SceneError {
    /// The pattern is unreadable or invalid.
    #[error(transparent)]
    Pattern(#[from] super::siteswap::PatternError),
    /// A timing or hand parameter is out of range.
    #[error(transparent)]
    Param(#[from] crate::param::ParamError),
    /// The model refused its parameters.
    #[error(transparent)]
    Flight(#[from] crate::flight::FlightError),
    /// The pattern cannot be juggled so.
    #[error(transparent)]
    Juggle(#[from] JuggleError),
    /// No such ball preset.
    #[error("no ball preset {0:?}: the presets are beanbag and stage")]
    Preset(String),
}

impl ModelSpec {
    /// The model.
    pub fn model(&self) -> Result<crate::flight::Model, SceneError> {
        use crate::flight::{
            Air, Ball, BallDrag, DragCoefficient, Hodograph, Ideal, LinearDrag, Model,
            QuadraticDrag, QuadraticMethod,
        };
        let method = |integrator: bool| {
            if integrator {
                QuadraticMethod::Integrator(crate::integrate::Settings::default())
            } else {
                QuadraticMethod::Hodograph(Hodograph::default())
            }
        };
        Ok(match self {
            ModelSpec::Ideal { gravity_m_s2 } => Model::Ideal(Ideal::new(*gravity_m_s2)?),
            ModelSpec::Linear {
                gravity_m_s2,
                rate_per_s,
            } => Model::Linear(LinearDrag::new(*gravity_m_s2, *rate_per_s)?),
            ModelSpec::Quadratic {
                b_per_m,
                gravity_m_s2,
                integrator,
            } => Model::Quadratic(
                QuadraticDrag::new(*gravity_m_s2, *b_per_m)?.with_method(method(*integrator)),
            ),
            ModelSpec::Ball {
                drag_coefficient,
                gravity_m_s2,
                integrator,
                morrison,
                preset,
            } => {
                let mut ball =
                    Ball::preset(preset).ok_or_else(|| SceneError::Preset(preset.clone()))?;
                if *morrison {
                    ball = ball.with_drag(DragCoefficient::Morrison2013);
                } else if let Some(cd) = drag_coefficient {
                    ball = ball.with_drag(DragCoefficient::Constant(*cd));
                }
                Model::Ball(
                    BallDrag::new(*gravity_m_s2, ball, Air::AT_20C)?
                        .with_method(method(*integrator)),
                )
            }
        })
    }
}

impl SceneSpec {
    /// The timing and hands.
    pub fn timing_and_hands(&self) -> Result<(super::juggle::Timing, Hands), SceneError> {
        use super::juggle::{Dwell, Timing};
        let dwell = match (self.dwell_ratio, self.dwell_s) {
            (Some(r), _) => Dwell::Ratio(r),
            (None, Some(d)) => Dwell::Seconds(d),
            (None, None) => Dwell::Seconds(0.0),
        };
        let timing = Timing::new(self.beat_s, dwell)?;
        let hands = Hands::builder()
            .separation_m(self.hand_separation_m)
            .catch_offset_m(self.catch_offset_m)
            .catch_height_m(self.catch_height_m)
            .depth_offset_m(self.depth_offset_m)
            .build()?;
        Ok((timing, hands))
    }

    /// The planned pattern.
    pub fn juggle(&self) -> Result<Juggle, SceneError> {
        let siteswap = super::siteswap::ValidSiteswap::parse(&self.pattern)?;
        let (timing, hands) = self.timing_and_hands()?;
        Ok(Juggle::new(siteswap, timing, hands, self.model.model()?)?)
    }

    /// The scene.
    pub fn scene(&self) -> Result<Scene, SceneError> {
        Ok(self.juggle()?.scene()?)
    }
}
