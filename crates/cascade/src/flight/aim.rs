//! Aiming, the boundary-value problem: the launch velocity that carries a ball from a
//! release point to a target point in a given flight time ([`Space::aim`]).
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

use super::space::{check_vec3, Launch3, Space, Vec3};
use super::{FlightError, FlightModel, Launch};
use crate::param::Param;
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

impl<M: FlightModel> Space<M> {
    /// The launch that carries a ball from `from_m` to `to_m` (points in space, each
    /// coordinate in [`Param::Position`]'s range) in `flight_time_s` ([`Param::FlightTime`]).
    pub fn aim(&self, from_m: Vec3, to_m: Vec3, flight_time_s: f64) -> Result<Aim, FlightError> {
        check_vec3(Param::Position, from_m)?;
        check_vec3(Param::Position, to_m)?;
        let t = Param::FlightTime.check(flight_time_s)?;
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
        let m = self.model();
        let (uh, uy, iterations) = match (
            m.horizontal_speed_for_range(t, d),
            m.horizontal_speed_for_range(t, delta[1]),
            m.vertical_speed_for_flight_time(t),
        ) {
            (Some(uh), Some(rise), Some(up)) => (uh, rise + up, 0),
            _ => {
                return Err(FlightError::Unsupported {
                    model: m.name(),
                    what: "aiming (not yet)",
                })
            }
        };
        let v = [dir[0] * uh + w[0], uy + w[1], dir[1] * uh + w[2]];
        let launch = Launch3::from_velocity(v)?;
        let miss_m = self.miss(&launch, from_m, to_m, t)?;
        Ok(Aim {
            launch_velocity_m_s: v,
            speed_m_s: launch.speed_m_s(),
            elevation_deg: launch.elevation_deg(),
            azimuth_deg: launch.azimuth_deg(),
            miss_m,
            iterations,
        })
    }

    /// The (up to two) launches of `speed_m_s` that reach `to_m` from `from_m` (stub:
    /// being written).
    pub fn aim_at_speed(
        &self,
        from_m: Vec3,
        to_m: Vec3,
        speed_m_s: f64,
    ) -> Result<Vec<AimAtSpeed>, FlightError> {
        let _ = (from_m, to_m, speed_m_s);
        Err(FlightError::Unsupported {
            model: self.model().name(),
            what: "aiming at a speed (not yet)",
        })
    }

    /// The distance from `to_m` of the ball launched from `from_m` at time T.
    pub fn miss(
        &self,
        launch: &Launch3,
        from_m: Vec3,
        to_m: Vec3,
        t: f64,
    ) -> Result<f64, FlightError> {
        let s = self.state(launch, t)?;
        let p = s.position_m;
        let e = [
            from_m[0] + p[0] - to_m[0],
            from_m[1] + p[1] - to_m[1],
            from_m[2] + p[2] - to_m[2],
        ];
        Ok(e[0].hypot(e[1]).hypot(e[2]))
    }
}

#[allow(dead_code)]
fn _planar(_l: Launch) {}
