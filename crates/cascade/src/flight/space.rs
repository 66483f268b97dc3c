//! Flights in space: any release point, any catch height, azimuth, and a constant wind.
//!
//! Axes (`docs/model.md`): x horizontal, y up (gravity (0, -g, 0)), z horizontal depth.
//! A launch of speed u0 at elevation θ ∈ (-90°, 90°] above the horizontal and azimuth φ
//! (in the horizontal plane, from +x toward +z) has velocity
//! v0 = u0 (cos θ cos φ, sin θ, cos θ sin φ) ([`Launch3`]). The catch is the first time
//! after release at which the ball is at height y0 + h_c (h_c relative to the release,
//! any sign) while descending. Drag acts on the air-relative velocity v - w for a constant
//! wind w.
//!
//! Every flight in space comes down to one planar flight ([`FlightModel::flight_to`]):
//! gravity is uniform and the wind constant, so in the frame of the air (r = x - w t,
//! u = v - w) the ball flies without wind, and without wind its path stays in the
//! vertical plane of its (air-relative) launch velocity. [`Space`] forms that planar
//! launch, asks the model for its flight to the catch (the catch condition in the ground
//! frame is r_y + w_y t = h_c, which is all the vertical wind changes: the [`Catch`]'s
//! updraft), and rotates and shifts the result back: x = r + w t, v = u + w.
//! Without wind and at azimuth 0 this is exactly the planar flight of the paper.

use super::{FlightError, FlightModel, Launch};
use crate::param::Param;
use serde::Serialize;

/// A point or a vector in space, [x, y, z] (m, or m/s), y up.
pub type Vec3 = [f64; 3];

/// sin and cos of an angle in degrees, reduced by whole quarter turns exactly first, so
/// that cos 89.999° (and every value near a multiple of 90°) keeps its relative precision
/// and the multiples of 90° give exact 0 and ±1.
pub fn sin_cos_deg(deg: f64) -> (f64, f64) {
    let q = (deg / 90.0).round();
    // exact: |deg - 90q| ≤ 45 with deg within a factor 2 of 90q (Sterbenz), or q = 0
    let r = deg - 90.0 * q;
    let (s, c) = r.to_radians().sin_cos();
    // + 0.0 turns a -0 into +0
    match (q.rem_euclid(4.0)) as u8 {
        0 => (s, c),
        1 => (c, 0.0 - s),
        2 => (0.0 - s, 0.0 - c),
        _ => (0.0 - c, s),
    }
}

/// A vector's components checked against `param`'s range, else the error naming the
/// first bad one.
pub fn check_vec3(param: Param, v: Vec3) -> Result<Vec3, FlightError> {
    for c in v {
        param.check(c)?;
    }
    Ok(v)
}

/// Where a planar flight is caught ([`FlightModel::flight_to`]): the catch height relative
/// to the release (m, any sign), and the updraft (the wind's vertical component, m/s),
/// which the air-relative flight does not see but which moves the ground frame's height:
/// the catch is the first time t > 0 with r_y(t) + updraft·t = height while the ground
/// vertical velocity u_y + updraft is negative.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Catch {
    /// Catch height relative to the release, m.
    pub height_m: f64,
    /// Vertical wind component, m/s (0 without wind).
    pub updraft_m_s: f64,
}

impl Catch {
    /// A catch at `height_m` relative to the release, without updraft.
    pub fn at(height_m: f64) -> Self {
        Self {
            height_m,
            updraft_m_s: 0.0,
        }
    }
}

/// A planar flight to a [`Catch`], in the frame of the air (see the module docs):
/// horizontal distances and velocities are air-relative, heights are in the ground
/// frame (relative to the release).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PlanarFlight {
    /// Time from release to the catch, s.
    pub flight_time_s: f64,
    /// Time from release to the apex (ground vertical velocity 0), s; `None` for a throw
    /// that starts level or downward.
    pub apex_time_s: Option<f64>,
    /// Apex height above release, m; `None` for a throw that starts level or downward.
    pub apex_height_m: Option<f64>,
    /// Air-relative horizontal distance from release to catch, m (≥ 0, along the launch's
    /// horizontal direction).
    pub distance_m: f64,
    /// Air-relative horizontal velocity at the catch, m/s (≥ 0).
    pub landing_vx_m_s: f64,
    /// Air-relative vertical velocity at the catch, m/s.
    pub landing_vy_m_s: f64,
}

impl PlanarFlight {
    /// The planar flight of a [`super::Flight`] back to release height.
    pub fn from_flight(f: &super::Flight, _launch: &Launch) -> Self {
        let (s, c) = f.landing_angle_rad.sin_cos();
        let (vx, vy) = if f.landing_angle_rad == std::f64::consts::FRAC_PI_2 {
            (0.0, -f.landing_speed_m_s)
        } else {
            (f.landing_speed_m_s * c, -f.landing_speed_m_s * s)
        };
        Self {
            flight_time_s: f.flight_time_s,
            apex_time_s: Some(f.apex_time_s),
            apex_height_m: Some(f.apex_height_m),
            distance_m: f.range_m,
            landing_vx_m_s: vx,
            landing_vy_m_s: vy,
        }
    }
}

/// Relative slack on the physical bounds of a computed flight to a catch.
const SANE_SLACK: f64 = 1e-9;

/// A computed planar flight to a catch, checked: every quantity finite, flight time > 0,
/// the apex present exactly when the throw starts upward (ground frame) and then in
/// (0, T] and at or above the catch, the distance ≥ 0 and, without updraft, the landing
/// no faster and the apex no higher than without air (within [`SANE_SLACK`]).
/// Otherwise the typed [`FlightError::Unresolved`] naming the parameters.
pub(crate) fn sane_flight_to(
    model: &dyn FlightModel,
    drag: Option<(Param, f64)>,
    launch: &Launch,
    catch: Catch,
    f: PlanarFlight,
) -> Result<PlanarFlight, FlightError> {
    let g = model.gravity_m_s2();
    let fail = |what: &'static str| FlightError::Unresolved {
        model: model.name(),
        speed_m_s: launch.speed_m_s(),
        angle_deg: launch.angle_deg(),
        gravity_m_s2: g,
        drag,
        what,
    };
    let mut values = vec![
        f.flight_time_s,
        f.distance_m,
        f.landing_vx_m_s,
        f.landing_vy_m_s,
    ];
    values.extend(f.apex_time_s);
    values.extend(f.apex_height_m);
    if values.iter().any(|v| !v.is_finite()) {
        return Err(fail("a flight quantity is not finite"));
    }
    if f.flight_time_s <= 0.0 {
        return Err(fail("the flight time is not positive"));
    }
    let upward = launch.vy_m_s() + catch.updraft_m_s > 0.0;
    match (f.apex_time_s, f.apex_height_m) {
        (Some(t), Some(h)) if upward => {
            if t <= 0.0 || t > f.flight_time_s {
                return Err(fail("the apex time is not in (0, the flight time]"));
            }
            if h < catch.height_m - SANE_SLACK * catch.height_m.abs() {
                return Err(fail("the apex is below the catch"));
            }
            let vy = launch.vy_m_s();
            if catch.updraft_m_s == 0.0 && h > vy * vy / (2.0 * g) * (1.0 + SANE_SLACK) {
                return Err(fail("the apex is higher than without air"));
            }
        }
        (None, None) if !upward => {}
        _ => return Err(fail("the apex does not match the launch direction")),
    }
    // The horizontal velocity decays but never changes sign; an integrated one that
    // has decayed below the tolerance may come out a rounding below zero: that is 0.
    let mut f = f;
    let vx_floor = -SANE_SLACK * launch.vx_m_s();
    if (vx_floor..0.0).contains(&f.landing_vx_m_s) {
        f.landing_vx_m_s = 0.0;
    }
    if f.distance_m < 0.0 || f.landing_vx_m_s < 0.0 {
        return Err(fail("the horizontal distance or velocity is negative"));
    }
    if f.landing_vy_m_s + catch.updraft_m_s > 0.0 {
        return Err(fail("the ball is rising at the catch"));
    }
    if catch.updraft_m_s == 0.0 {
        let u2 = launch.speed_m_s() * launch.speed_m_s() - 2.0 * g * catch.height_m;
        let l2 = f.landing_vx_m_s * f.landing_vx_m_s + f.landing_vy_m_s * f.landing_vy_m_s;
        if l2 > u2 * (1.0 + SANE_SLACK) + f64::MIN_POSITIVE {
            return Err(fail("the landing is faster than without air"));
        }
    }
    Ok(f)
}

/// A launch in space: speed u0, elevation θ ∈ (-90°, 90°] above the horizontal, azimuth
/// φ in the horizontal plane from +x toward +z; v0 = u0 (cos θ cos φ, sin θ, cos θ sin φ).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Launch3 {
    /// The launch in its vertical plane (speed, elevation, horizontal and vertical
    /// components).
    planar: Launch,
    azimuth_rad: f64,
    /// (cos φ, sin φ).
    direction: [f64; 2],
}

impl Launch3 {
    /// A launch of `speed_m_s` ([`Param::LaunchSpeed`]) at `elevation_deg`
    /// ([`Param::Elevation`]) and `azimuth_deg` ([`Param::Azimuth`]).
    pub fn from_degrees(
        speed_m_s: f64,
        elevation_deg: f64,
        azimuth_deg: f64,
    ) -> Result<Self, FlightError> {
        let planar = Launch::elevated_degrees(speed_m_s, elevation_deg)?;
        Param::Azimuth.check(azimuth_deg)?;
        let (s, c) = sin_cos_deg(azimuth_deg);
        Ok(Self {
            planar,
            azimuth_rad: azimuth_deg.to_radians(),
            direction: [c, s],
        })
    }

    /// The launch in its vertical plane at azimuth 0 (the paper's planar throw).
    pub fn planar_throw(planar: Launch) -> Self {
        Self {
            planar,
            azimuth_rad: 0.0,
            direction: [1.0, 0.0],
        }
    }

    /// A launch from its velocity (m/s): speed in [`Param::LaunchSpeed`]'s range; a
    /// vertical launch gets azimuth 0.
    pub fn from_velocity(v: Vec3) -> Result<Self, FlightError> {
        let v = check_vec3(Param::Position, v).map_err(|_| {
            FlightError::Param(crate::param::ParamError {
                parameter: Param::LaunchSpeed,
                value: v[0].hypot(v[1]).hypot(v[2]),
                range: Param::LaunchSpeed.range(),
            })
        })?;
        let h = v[0].hypot(v[2]);
        let planar = Launch::from_velocity(h, v[1])?;
        let (azimuth_rad, direction) = if h == 0.0 {
            (0.0, [1.0, 0.0])
        } else {
            (v[2].atan2(v[0]), [v[0] / h, v[2] / h])
        };
        Ok(Self {
            planar,
            azimuth_rad,
            direction,
        })
    }

    /// The launch in its vertical plane.
    pub fn planar(&self) -> &Launch {
        &self.planar
    }

    /// Launch speed u0, m/s.
    pub fn speed_m_s(&self) -> f64 {
        self.planar.speed_m_s()
    }

    /// Elevation θ, degrees.
    pub fn elevation_deg(&self) -> f64 {
        self.planar.angle_deg()
    }

    /// Azimuth φ, degrees in [0, 360).
    pub fn azimuth_deg(&self) -> f64 {
        let d = self.azimuth_rad.to_degrees().rem_euclid(360.0);
        if d >= 360.0 {
            0.0
        } else {
            d
        }
    }

    /// The horizontal unit vector (cos φ, sin φ) in the (x, z) plane.
    pub fn direction(&self) -> [f64; 2] {
        self.direction
    }

    /// The launch velocity [vx, vy, vz], m/s.
    pub fn velocity_m_s(&self) -> Vec3 {
        let h = self.planar.vx_m_s();
        [
            h * self.direction[0],
            self.planar.vy_m_s(),
            h * self.direction[1],
        ]
    }
}

/// Position and velocity of a ball in space, relative to its release point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct State3 {
    /// Position relative to the release point, m.
    pub position_m: Vec3,
    /// Velocity, m/s.
    pub velocity_m_s: Vec3,
}

/// One flight in space, from release to catch.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Flight3 {
    /// Time from release to the catch, s.
    pub flight_time_s: f64,
    /// Time from release to the apex (vertical velocity 0), s; `None` (JSON `null`) for a
    /// throw that starts level or downward.
    pub apex_time_s: Option<f64>,
    /// Apex height above the release, m; `None` for a throw that starts level or downward.
    pub apex_height_m: Option<f64>,
    /// The catch position relative to the release point, m.
    pub landing_position_m: Vec3,
    /// The velocity at the catch, m/s.
    pub landing_velocity_m_s: Vec3,
}

impl Flight3 {
    /// The horizontal distance from release to catch, m.
    pub fn range_m(&self) -> f64 {
        self.landing_position_m[0].hypot(self.landing_position_m[2])
    }

    /// Speed at the catch, m/s.
    pub fn landing_speed_m_s(&self) -> f64 {
        let v = self.landing_velocity_m_s;
        v[0].hypot(v[1]).hypot(v[2])
    }

    /// Angle of the catch velocity below the horizontal, degrees.
    pub fn landing_angle_deg(&self) -> f64 {
        let v = self.landing_velocity_m_s;
        (-v[1]).atan2(v[0].hypot(v[2])).to_degrees()
    }
}

/// A flight model in air with a constant wind (none by default): flights, states and aims
/// in space. See the module docs for how they reduce to the model's planar flight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Space<M> {
    model: M,
    wind_m_s: Vec3,
}

impl<M: FlightModel> Space<M> {
    /// The model in still air.
    pub fn new(model: M) -> Self {
        Self {
            model,
            wind_m_s: [0.0; 3],
        }
    }

    /// The same with a constant wind (m/s, each component in [`Param::Wind`]'s range);
    /// a nonzero wind needs a model with air ([`FlightModel::feels_air`]).
    pub fn with_wind(mut self, wind_m_s: Vec3) -> Result<Self, FlightError> {
        check_vec3(Param::Wind, wind_m_s)?;
        if wind_m_s != [0.0; 3] && !self.model.feels_air() {
            return Err(FlightError::WindWithoutAir {
                model: self.model.name(),
            });
        }
        // -0 components become +0, so that "no wind" is one value
        self.wind_m_s = wind_m_s.map(|c| c + 0.0);
        Ok(self)
    }

    /// The flight model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The wind, m/s.
    pub fn wind_m_s(&self) -> Vec3 {
        self.wind_m_s
    }

    fn still(&self) -> bool {
        self.wind_m_s == [0.0; 3]
    }

    /// The air-relative planar launch, its horizontal direction, and the catch.
    pub(crate) fn in_air(
        &self,
        launch: &Launch3,
        catch_height_m: f64,
    ) -> Result<(Launch, [f64; 2], Catch), FlightError> {
        Param::CatchHeight.check(catch_height_m)?;
        if self.still() {
            return Ok((
                *launch.planar(),
                launch.direction(),
                Catch::at(catch_height_m),
            ));
        }
        let v = launch.velocity_m_s();
        let w = self.wind_m_s;
        let u = [v[0] - w[0], v[1] - w[1], v[2] - w[2]];
        let h = u[0].hypot(u[2]);
        let dir = if h == 0.0 {
            [1.0, 0.0]
        } else {
            [u[0] / h, u[2] / h]
        };
        let planar = Launch::from_velocity(h, u[1])?;
        Ok((
            planar,
            dir,
            Catch {
                height_m: catch_height_m,
                updraft_m_s: w[1],
            },
        ))
    }

    fn lift(&self, f: &PlanarFlight, dir: [f64; 2], catch: Catch) -> Flight3 {
        let w = self.wind_m_s;
        let t = f.flight_time_s;
        Flight3 {
            flight_time_s: t,
            apex_time_s: f.apex_time_s,
            apex_height_m: f.apex_height_m,
            landing_position_m: [
                dir[0] * f.distance_m + w[0] * t,
                catch.height_m,
                dir[1] * f.distance_m + w[2] * t,
            ],
            landing_velocity_m_s: [
                dir[0] * f.landing_vx_m_s + w[0],
                f.landing_vy_m_s + w[1],
                dir[1] * f.landing_vx_m_s + w[2],
            ],
        }
    }

    /// The flight of `launch` to `catch_height_m` ([`Param::CatchHeight`], relative to the
    /// release; the release point itself does not matter), positions relative to the
    /// release point.
    pub fn flight(&self, launch: &Launch3, catch_height_m: f64) -> Result<Flight3, FlightError> {
        let (planar, dir, catch) = self.in_air(launch, catch_height_m)?;
        let f = self.model.flight_to(&planar, catch)?;
        Ok(self.lift(&f, dir, catch))
    }

    /// The flights of many `(launch, catch height)` pairs into `out` (the shorter
    /// length), each exactly as [`Space::flight`] gives it, through the model's batched
    /// kernel where it has one.
    pub fn flights(&self, throws: &[(Launch3, f64)], out: &mut [Result<Flight3, FlightError>]) {
        let n = throws.len().min(out.len());
        let mut launches = Vec::with_capacity(n);
        let mut catches = Vec::with_capacity(n);
        let mut dirs = Vec::with_capacity(n);
        let mut idx = Vec::with_capacity(n);
        for (i, (l, h)) in throws[..n].iter().enumerate() {
            match self.in_air(l, *h) {
                Ok((p, d, c)) => {
                    launches.push(p);
                    catches.push(c);
                    dirs.push(d);
                    idx.push(i);
                }
                Err(e) => out[i] = Err(e),
            }
        }
        let mut planar = vec![Ok(PlanarFlight::default()); launches.len()];
        self.model.flights_to(&launches, &catches, &mut planar);
        for (k, i) in idx.into_iter().enumerate() {
            out[i] = planar[k]
                .as_ref()
                .map(|f| self.lift(f, dirs[k], catches[k]))
                .map_err(Clone::clone);
        }
    }

    /// The state at time τ ≥ 0 after release, relative to the release point (following the
    /// model past the catch).
    pub fn state(&self, launch: &Launch3, tau_s: f64) -> Result<State3, FlightError> {
        let (planar, dir, _) = self.in_air(launch, 0.0)?;
        let s = self.model.state(&planar, tau_s)?;
        let w = self.wind_m_s;
        Ok(State3 {
            position_m: [
                dir[0] * s.x_m + w[0] * tau_s,
                s.y_m + w[1] * tau_s,
                dir[1] * s.x_m + w[2] * tau_s,
            ],
            velocity_m_s: [
                dir[0] * s.vx_m_s + w[0],
                s.vy_m_s + w[1],
                dir[1] * s.vx_m_s + w[2],
            ],
        })
    }
}

/// One throw in space as a user gives it: speed, elevation and azimuth (degrees), release
/// point and catch height. [`ThrowSpec::default`] is the paper's planar throw: azimuth 0
/// from the origin, caught at release height.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ThrowSpec {
    /// Launch speed u0, m/s ([`Param::LaunchSpeed`]).
    pub speed_m_s: f64,
    /// Elevation θ above the horizontal, degrees ([`Param::Elevation`]).
    pub elevation_deg: f64,
    /// Azimuth φ from +x toward +z, degrees ([`Param::Azimuth`]).
    pub azimuth_deg: f64,
    /// Release point, m ([`Param::Position`] each).
    pub from_m: Vec3,
    /// Catch height relative to the release, m ([`Param::CatchHeight`]).
    pub catch_height_m: f64,
}

impl ThrowSpec {
    /// A throw of `speed_m_s` at `elevation_deg`, azimuth 0 from the origin, caught at
    /// release height.
    pub fn new(speed_m_s: f64, elevation_deg: f64) -> Self {
        Self {
            speed_m_s,
            elevation_deg,
            azimuth_deg: 0.0,
            from_m: [0.0; 3],
            catch_height_m: 0.0,
        }
    }
}

/// One throw in space, as given and as it flies: the launch, the flight summary and the
/// catch (positions absolute: the release point plus the flight). Fields are in the
/// order of the JSON keys: the planar report's first, then the space's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SpaceThrowReport {
    /// Launch speed u0, m/s, as given.
    pub speed_m_s: f64,
    /// Elevation θ, degrees, as given.
    pub angle_deg: f64,
    /// Time from release to the catch, s.
    pub flight_time_s: f64,
    /// Time from release to the apex, s (`null` for a throw that starts level or downward).
    pub apex_time_s: Option<f64>,
    /// Apex height above the release, m (`null` likewise).
    pub apex_height_m: Option<f64>,
    /// Horizontal distance from release to catch, m.
    pub range_m: f64,
    /// Speed at the catch, m/s.
    pub landing_speed_m_s: f64,
    /// Angle of the catch velocity below the horizontal, degrees.
    pub landing_angle_deg: f64,
    /// Azimuth φ, degrees, as given.
    pub azimuth_deg: f64,
    /// Catch height relative to the release, m.
    pub catch_height_m: f64,
    /// Release point, m.
    pub release_position_m: Vec3,
    /// The wind, m/s.
    pub wind_m_s: Vec3,
    /// Launch velocity, m/s.
    pub launch_velocity_m_s: Vec3,
    /// Catch position, m.
    pub landing_position_m: Vec3,
    /// Velocity at the catch, m/s.
    pub landing_velocity_m_s: Vec3,
}

impl<M: FlightModel> Space<M> {
    /// Flies one throw as a user gives it: every value checked (naming its parameter and
    /// range), the flight to the catch height, positions absolute.
    ///
    /// ```
    /// use cascade::flight::{Ideal, Space};
    /// use cascade::flight::space::ThrowSpec;
    /// let space = Space::new(Ideal::new(9.8).unwrap());
    /// let spec = ThrowSpec { catch_height_m: -0.5, from_m: [0.0, 1.0, 0.0], ..ThrowSpec::new(4.0, 60.0) };
    /// let r = space.throw(&spec).unwrap();
    /// // y(T) = -0.5: T = (v0y + sqrt(v0y² + 2 g 0.5))/g
    /// let vy = 4.0 * 60f64.to_radians().sin();
    /// assert!((r.flight_time_s - (vy + (vy * vy + 9.8).sqrt()) / 9.8).abs() < 1e-15);
    /// assert_eq!(r.landing_position_m[1], 0.5);
    /// ```
    pub fn throw(&self, spec: &ThrowSpec) -> Result<SpaceThrowReport, FlightError> {
        let from = check_vec3(Param::Position, spec.from_m)?;
        let launch = Launch3::from_degrees(spec.speed_m_s, spec.elevation_deg, spec.azimuth_deg)?;
        let f = self.flight(&launch, spec.catch_height_m)?;
        let p = f.landing_position_m;
        Ok(SpaceThrowReport {
            speed_m_s: spec.speed_m_s,
            angle_deg: spec.elevation_deg,
            flight_time_s: f.flight_time_s,
            apex_time_s: f.apex_time_s,
            apex_height_m: f.apex_height_m,
            range_m: f.range_m(),
            landing_speed_m_s: f.landing_speed_m_s(),
            landing_angle_deg: f.landing_angle_deg(),
            azimuth_deg: spec.azimuth_deg,
            catch_height_m: spec.catch_height_m,
            release_position_m: from,
            wind_m_s: self.wind_m_s,
            launch_velocity_m_s: launch.velocity_m_s(),
            landing_position_m: [from[0] + p[0], from[1] + p[1], from[2] + p[2]],
            landing_velocity_m_s: f.landing_velocity_m_s,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_deg_is_exact_at_quarter_turns_and_precise_near_them() {
        assert_eq!(sin_cos_deg(0.0), (0.0, 1.0));
        assert_eq!(sin_cos_deg(90.0), (1.0, 0.0));
        assert_eq!(sin_cos_deg(180.0), (0.0, -1.0));
        assert_eq!(sin_cos_deg(-90.0), (-1.0, 0.0));
        assert_eq!(sin_cos_deg(270.0), (-1.0, 0.0));
        // cos(90° - 1e-12°) = sin(1e-12°) = 1.7453292519943295e-14 (to 16 digits)
        let (_, c) = sin_cos_deg(90.0 - 1e-12);
        let want = (90.0f64 - (90.0 - 1e-12)).to_radians();
        assert!((c / want - 1.0).abs() < 1e-15, "{c} vs {want}");
        // away from the quarter turns, the plain formula (within an ulp or two)
        for d in [10.0, 33.3, 44.9, 123.4, -77.7, 300.0] {
            let (s, c) = sin_cos_deg(d);
            let (s0, c0) = f64::to_radians(d).sin_cos();
            assert!((s - s0).abs() < 4e-16 && (c - c0).abs() < 4e-16, "{d}");
        }
    }
}
