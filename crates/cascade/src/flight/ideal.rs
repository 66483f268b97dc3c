//! The ideal projectile: gravity only.
//!
//! Paper eqs. (1)-(9):  x = u0 cosθ τ,  y = u0 sinθ τ - g τ²/2,
//! T_f = 2 u0 sinθ / g (eq. 6),  t_apex = T_f / 2,  H = u0² sin²θ / (2g) (eq. 9),
//! R = u0² sin 2θ / g. The paper's eq. (9) prints the range as "u0 sin²θ / g", which is
//! wrong (see the errata); this is the correct form. The landing speed is u0 and the
//! landing angle θ (the flight is symmetric about its apex).
//!
//! To a catch height h (relative to the release, any launch elevation): y(T) = h on the way
//! down is the larger root of g T²/2 - v0y T + h = 0, T = (v0y + sqrt(v0y² - 2gh))/g,
//! taken as 2h/(v0y - sqrt(v0y² - 2gh)) for a downward launch (no cancellation); the
//! landing velocity is (v0x, -sqrt(v0y² - 2gh)).

use super::space::sane_flight_to;
use super::{
    check_gravity, check_tau, sane_flight, Catch, Flight, FlightError, FlightModel, Launch,
    PlanarFlight, State,
};

/// Projectile motion in a vacuum. Valid for any speed; the reference model of the paper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ideal {
    gravity_m_s2: f64,
}

impl Ideal {
    /// Gravity g > 0, m/s².
    pub fn new(gravity_m_s2: f64) -> Result<Self, FlightError> {
        Ok(Self {
            gravity_m_s2: check_gravity(gravity_m_s2)?,
        })
    }

    /// Flight time 2 u0 sinθ / g, s (eq. 6).
    pub fn flight_time_s(&self, launch: &Launch) -> f64 {
        2.0 * launch.vy_m_s() / self.gravity_m_s2
    }
}

impl FlightModel for Ideal {
    fn name(&self) -> &'static str {
        "ideal"
    }

    fn gravity_m_s2(&self) -> f64 {
        self.gravity_m_s2
    }

    fn state(&self, launch: &Launch, tau_s: f64) -> Result<State, FlightError> {
        let t = check_tau(tau_s)?;
        let (vx, vy, g) = (launch.vx_m_s(), launch.vy_m_s(), self.gravity_m_s2);
        Ok(State {
            x_m: vx * t,
            y_m: t * (vy - 0.5 * g * t),
            vx_m_s: vx,
            vy_m_s: vy - g * t,
        })
    }

    fn flight(&self, launch: &Launch) -> Result<Flight, FlightError> {
        let (vx, vy, g) = (launch.vx_m_s(), launch.vy_m_s(), self.gravity_m_s2);
        sane_flight(
            self,
            None,
            launch,
            Flight {
                flight_time_s: 2.0 * vy / g,
                apex_time_s: vy / g,
                apex_height_m: vy * vy / (2.0 * g),
                range_m: 2.0 * vx * vy / g,
                landing_speed_m_s: launch.speed_m_s(),
                landing_angle_rad: launch.angle_rad(),
            },
        )
    }

    fn feels_air(&self) -> bool {
        false
    }

    /// x = v0x τ, vx = v0x.
    fn separable_response(&self, tau_s: f64) -> Option<[f64; 2]> {
        Some([tau_s, 1.0])
    }

    fn flight_to(&self, launch: &Launch, catch: Catch) -> Result<PlanarFlight, FlightError> {
        if catch.updraft_m_s != 0.0 {
            return Err(FlightError::WindWithoutAir { model: self.name() });
        }
        let (vx, vy, g, h) = (
            launch.vx_m_s(),
            launch.vy_m_s(),
            self.gravity_m_s2,
            catch.height_m,
        );
        let apex_h = vy * vy / (2.0 * g);
        let unreachable = FlightError::CatchUnreachable {
            catch_height_m: h,
            apex_height_m: (vy > 0.0).then_some(apex_h),
            elevation_deg: launch.angle_deg(),
        };
        if (vy <= 0.0 && h >= 0.0) || (vy > 0.0 && h >= apex_h) {
            return Err(unreachable);
        }
        let disc = vy * vy - 2.0 * g * h;
        if disc <= 0.0 {
            // h below the apex by less than rounding: the catch is at the apex
            return Err(unreachable);
        }
        let root = disc.sqrt();
        let t = if vy >= 0.0 {
            (vy + root) / g
        } else {
            2.0 * h / (vy - root)
        };
        let f = PlanarFlight {
            flight_time_s: t,
            apex_time_s: (vy > 0.0).then(|| vy / g),
            apex_height_m: (vy > 0.0).then_some(apex_h),
            // at release height the summary's own form, so the planar results are kept
            distance_m: if h == 0.0 { 2.0 * vx * vy / g } else { vx * t },
            landing_vx_m_s: vx,
            landing_vy_m_s: -root,
        };
        sane_flight_to(self, None, launch, catch, f)
    }

    /// v0y = g T / 2 (eq. 6 solved for the launch).
    fn vertical_speed_for_flight_time(&self, flight_time_s: f64) -> Option<f64> {
        Some(0.5 * self.gravity_m_s2 * flight_time_s)
    }

    /// v0x = R / T.
    fn horizontal_speed_for_range(&self, flight_time_s: f64, range_m: f64) -> Option<f64> {
        Some(range_m / flight_time_s)
    }
}
