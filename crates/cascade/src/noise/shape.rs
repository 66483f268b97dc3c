//! Where a perturbed ball is during its flight, cheaply, and the closest approach of two,
//! in space.
//!
//! Shape. Each planned throw's nominal flight is sampled once in its vertical plane (64
//! intervals, positions and velocities from the model) and normalized: X(s) = x(sF)/R,
//! Y(s) = (y(sF) - h s)/S for s ∈ \[0, 1\] (R the horizontal distance, h the catch height
//! relative to the release, F the flight time, S the height scale: the apex height H for a
//! catch at release height, g F²/8 otherwise). A perturbed throw with flight time F',
//! horizontal distance R', horizontal direction d' and scale S' (from the model's flight
//! summary) is placed at p = p0 + R'·X(s)·d' horizontally and y = h s + S'·Y(s), s = τ/F'.
//! Without air this is exact (X = s, Y = 4s(1 - s) for every launch and catch height:
//! y - h s = (g F²/2) s (1 - s)); with drag it keeps the true landing point and landing
//! time (and the apex height for a catch at release height) and errs only in the small
//! change of the path's shape, which is second order (drag × perturbation).
//!
//! Closest approach. Without air the relative motion of two balls is uniform (the same g
//! acts on both), so the distance of their centres in space has a single minimum over
//! the common flight time. The distance is sampled at 5 points of the common interval,
//! and the bracket around the smallest sample is narrowed by golden section until either
//! a point closer than the contact distance is found (a collision), or the bracket is so
//! short that even at the largest relative speed (the sum of the launch speeds, which
//! bound the speeds in flight) the distance cannot fall below contact inside it (no
//! collision), or it is 1 µs wide. Exact for the ideal model's single minimum; with drag
//! it assumes the distance still has one minimum per common interval.

use crate::flight::{Catch, FlightError, FlightModel, Launch};

const INTERVALS: usize = 64;

/// A planar flight to a catch height, as the Monte Carlo needs it: flight time,
/// horizontal distance and the height scale S of the path's shape.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fly {
    pub flight_time_s: f64,
    pub distance_m: f64,
    pub scale_m: f64,
}

/// Flies `launch` (in its vertical plane, still air) to `catch_height_m`: the paper's
/// flight ([`FlightModel::flight`], exactly as the planar Monte Carlo always flew it) for
/// a catch at release height, [`FlightModel::flight_to`] otherwise.
#[inline]
pub(crate) fn fly<M: FlightModel>(
    model: &M,
    launch: &Launch,
    catch_height_m: f64,
) -> Result<Fly, FlightError> {
    if catch_height_m == 0.0 && launch.vy_m_s() > 0.0 {
        let f = model.flight(launch)?;
        return Ok(Fly {
            flight_time_s: f.flight_time_s,
            distance_m: f.range_m,
            scale_m: f.apex_height_m,
        });
    }
    let f = model.flight_to(launch, Catch::at(catch_height_m))?;
    let t = f.flight_time_s;
    Ok(Fly {
        flight_time_s: t,
        distance_m: f.distance_m,
        scale_m: 0.125 * model.gravity_m_s2() * t * t,
    })
}

/// A normalized nominal flight path, for cubic Hermite interpolation in s.
#[derive(Clone, Debug)]
pub(crate) struct Shape {
    // (X, dX/ds, Y, dY/ds) at s = i / INTERVALS
    nodes: Vec<[f64; 4]>,
}

impl Shape {
    pub(crate) fn new<M: FlightModel>(
        model: &M,
        launch: &Launch,
        catch_height_m: f64,
        f: &Fly,
    ) -> Result<Self, FlightError> {
        let (t, r, sc, h) = (f.flight_time_s, f.distance_m, f.scale_m, catch_height_m);
        let mut nodes = Vec::with_capacity(INTERVALS + 1);
        let vertical = r.abs() < 1e-9;
        for i in 0..=INTERVALS {
            let s = i as f64 / INTERVALS as f64;
            let st = model.state(launch, s * t)?;
            let (x, dx) = if vertical {
                (s, 1.0)
            } else {
                (st.x_m / r, st.vx_m_s * t / r)
            };
            nodes.push([x, dx, (st.y_m - h * s) / sc, (st.vy_m_s * t - h) / sc]);
        }
        Ok(Self { nodes })
    }

    #[inline]
    fn at(&self, s: f64) -> (f64, f64) {
        let u = s.clamp(0.0, 1.0) * INTERVALS as f64;
        let i = (u as usize).min(INTERVALS - 1);
        let t = u - i as f64;
        let (a, b) = (&self.nodes[i], &self.nodes[i + 1]);
        let h = 1.0 / INTERVALS as f64;
        let (t2, t3) = (t * t, t * t * t);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = (t3 - 2.0 * t2 + t) * h;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = (t3 - t2) * h;
        (
            h00 * a[0] + h10 * a[1] + h01 * b[0] + h11 * b[1],
            h00 * a[2] + h10 * a[3] + h01 * b[2] + h11 * b[3],
        )
    }
}

/// One ball in flight.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Aloft {
    /// Index of the throw.
    pub index: u64,
    /// Beat of its catch (for pruning).
    pub land_beat: i64,
    pub shape: usize,
    pub start_s: f64,
    pub end_s: f64,
    /// The release point, m.
    pub p0_m: [f64; 3],
    /// The horizontal displacement from release to catch, (x, z), m.
    pub reach_m: [f64; 2],
    /// The catch height relative to the release, m.
    pub catch_height_m: f64,
    /// The height scale S of the path, m.
    pub scale_m: f64,
    pub speed_m_s: f64,
}

impl Aloft {
    #[inline]
    fn position(&self, shapes: &[Shape], t: f64) -> [f64; 3] {
        let s = (t - self.start_s) / (self.end_s - self.start_s);
        let (x, y) = shapes[self.shape].at(s);
        [
            self.p0_m[0] + self.reach_m[0] * x,
            self.catch_height_m * s + self.scale_m * y,
            self.p0_m[2] + self.reach_m[1] * x,
        ]
    }

    /// The span of coordinate `k` (0: x, 2: z) between release and catch.
    #[inline]
    fn span(&self, k: usize) -> (f64, f64) {
        let (p, q) = (self.p0_m[k], self.p0_m[k] + self.reach_m[k / 2]);
        (p.min(q), p.max(q))
    }
}

/// Whether two balls in flight come closer than `contact_m` (centre to centre, in space).
///
/// (`#[inline]`: the trial loop is generic over the flight model, so it is compiled in the
/// caller's crate, where this search had become a call with the path lookups outlined:
/// 14 % more instructions per Monte Carlo run.)
#[inline]
pub(crate) fn collide(shapes: &[Shape], a: &Aloft, b: &Aloft, contact_m: f64) -> bool {
    let (lo, hi) = (a.start_s.max(b.start_s), a.end_s.min(b.end_s));
    if hi <= lo {
        return false;
    }
    // boxes first: the x and z spans (the paths stay between their ends horizontally)
    for k in [0, 2] {
        let ((a0, a1), (b0, b1)) = (a.span(k), b.span(k));
        if a0 > b1 + contact_m || b0 > a1 + contact_m {
            return false;
        }
    }
    let d2 = |t: f64| {
        let (p, q) = (a.position(shapes, t), b.position(shapes, t));
        (p[0] - q[0]) * (p[0] - q[0])
            + (p[1] - q[1]) * (p[1] - q[1])
            + (p[2] - q[2]) * (p[2] - q[2])
    };
    let c2 = contact_m * contact_m;
    let vmax = a.speed_m_s + b.speed_m_s;
    let h = 0.25 * (hi - lo);
    let mut best = (lo, d2(lo));
    for k in 1..=4 {
        let t = if k == 4 { hi } else { lo + k as f64 * h };
        let d = d2(t);
        if d < best.1 {
            best = (t, d);
        }
    }
    if best.1 < c2 {
        return true;
    }
    let (mut x0, mut x1) = ((best.0 - h).max(lo), (best.0 + h).min(hi));
    const PHI: f64 = 0.618_033_988_749_894_9;
    let mut c = x1 - PHI * (x1 - x0);
    let mut d = x0 + PHI * (x1 - x0);
    let (mut fc, mut fd) = (d2(c), d2(d));
    loop {
        let dmin = best.1.min(fc).min(fd);
        if dmin < c2 {
            return true;
        }
        let w = x1 - x0;
        // every point of the bracket is within w of c and of d
        let margin = fc.min(fd).sqrt() - contact_m;
        if margin > vmax * w || w < 1e-6 {
            return false;
        }
        if fc < fd {
            x1 = d;
            d = c;
            fd = fc;
            c = x1 - PHI * (x1 - x0);
            fc = d2(c);
        } else {
            x0 = c;
            c = d;
            fc = fd;
            d = x0 + PHI * (x1 - x0);
            fd = d2(d);
        }
    }
}
