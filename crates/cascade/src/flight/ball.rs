//! A physical ball in still air: its drag from its size, mass and Reynolds number.
//!
//! ```text
//! b = ρ C_d A / (2m)   (1/m),  A = π r²       (paper eqs. 16, 20-22: b = k/m)
//! Re = ρ abs(v) 2r / μ                          (dimensionless)
//! ```
//!
//! C_d is either constant or the sphere correlation of Morrison (2013), valid for
//! Re < 1e6:
//!
//! ```text
//! C_d = 24/Re + 2.6 (Re/5) / (1 + (Re/5)^1.52)
//!     + 0.411 (Re/2.63e5)^-7.94 / (1 + (Re/2.63e5)^-8)
//!     + 0.25 (Re/1e6) / (1 + Re/1e6)
//! ```
//!
//! Source: F. A. Morrison, *An Introduction to Fluid Mechanics*, Cambridge University
//! Press 2013, and "Data correlation for drag coefficient for sphere" (Michigan Tech,
//! 2016). Juggling balls fly at Re ≈ 1e4-5e4, on the subcritical plateau C_d ≈ 0.4-0.5.

use super::quadratic::{as_flight, integrate_flight_to, integrate_state, DragBounds};
use super::space::sane_flight_to;
use super::{
    check_gravity, check_tau, sane_flight, Catch, Flight, FlightError, FlightModel, Launch,
    PlanarFlight, QuadraticDrag, QuadraticMethod, State,
};
use crate::integrate::{OdeSystem, Settings};
use crate::param::Param;
use crate::units::{AIR_DENSITY_20C_KG_M3, AIR_VISCOSITY_20C_PA_S};

/// How the drag coefficient is found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DragCoefficient {
    /// A constant C_d (dimensionless): quadratic drag with a constant rate.
    Constant(f64),
    /// Morrison's (2013) sphere correlation C_d(Re).
    Morrison2013,
}

impl DragCoefficient {
    /// C_d at Reynolds number `re` ≥ 0.
    pub fn at(&self, re: f64) -> f64 {
        match *self {
            DragCoefficient::Constant(cd) => cd,
            DragCoefficient::Morrison2013 => morrison_2013(re),
        }
    }
}

/// Morrison's (2013) sphere drag correlation C_d(Re), Re > 0.
pub fn morrison_2013(re: f64) -> f64 {
    24.0 / re + morrison_beyond_stokes(re)
}

/// An upper bound of [`morrison_beyond_stokes`] over every Re ≥ 0: the sum of its three
/// terms' maxima, 2.6·y/(1 + y^1.52) = 1.36764 at y = Re/5 = (1/0.52)^(1/1.52),
/// 0.411 x^0.06/(1 + x⁸) = 0.39324 at x⁸ = 0.06/7.94, and 0.25 (its limit), rounded up.
const MORRISON_BEYOND_STOKES_MAX: f64 = 2.011;

/// Morrison's C_d(Re) without its Stokes term 24/Re: finite for every Re ≥ 0 (the
/// third term is written as x^0.06/(1 + x^8), x = Re/2.63e5, which is x^-7.94/(1 + x^-8)
/// without the infinities of x^-7.94 at small Re).
fn morrison_beyond_stokes(re: f64) -> f64 {
    let r5 = re / 5.0;
    let rc = re / 2.63e5;
    let r6 = re / 1e6;
    2.6 * r5 / (1.0 + r5.powf(1.52))
        + 0.411 * rc.powf(0.06) / (1.0 + rc.powf(8.0))
        + 0.25 * r6 / (1.0 + r6)
}

/// [`morrison_beyond_stokes`] β(Re) and Re·dβ/dRe, term by term: for each term
/// f(x) of x = Re/c, Re·df/dRe = x f'(x), which stays finite as Re → 0 (where the third
/// term's own slope, with x^-0.94, does not).
fn morrison_beyond_stokes_with_slope(re: f64) -> (f64, f64) {
    let (r5, rc, r6) = (re / 5.0, re / 2.63e5, re / 1e6);
    let p5 = r5.powf(1.52);
    let pc = rc.powf(0.06);
    let c8 = rc.powf(8.0);
    let beta = 2.6 * r5 / (1.0 + p5) + 0.411 * pc / (1.0 + c8) + 0.25 * r6 / (1.0 + r6);
    let slope = 2.6 * r5 * (1.0 - 0.52 * p5) / ((1.0 + p5) * (1.0 + p5))
        + 0.411 * pc * (0.06 * (1.0 + c8) - 8.0 * c8) / ((1.0 + c8) * (1.0 + c8))
        + 0.25 * r6 / ((1.0 + r6) * (1.0 + r6));
    (beta, slope)
}

/// A lower bound of Morrison's C_d(Re) over every Re > 0: its least value is 0.0902,
/// at Re = 4.44e5 (the drag crisis; a scan of Re over 1e-3 to 1e12 at 1.7e-5 decades,
/// where beyond it C_d rises to its limit 0.25), rounded down.
const MORRISON_CD_MIN: f64 = 0.09;

/// Still air.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Air {
    /// Density ρ, kg/m³.
    pub density_kg_m3: f64,
    /// Dynamic viscosity μ, Pa·s.
    pub viscosity_pa_s: f64,
}

impl Air {
    /// Dry air at 20 °C and sea-level pressure: ρ = 1.204 kg/m³, μ = 1.81e-5 Pa·s.
    pub const AT_20C: Air = Air {
        density_kg_m3: AIR_DENSITY_20C_KG_M3,
        viscosity_pa_s: AIR_VISCOSITY_20C_PA_S,
    };

    /// Air of density ρ > 0 (kg/m³) and viscosity μ > 0 (Pa·s).
    pub fn new(density_kg_m3: f64, viscosity_pa_s: f64) -> Result<Self, FlightError> {
        Ok(Self {
            density_kg_m3: Param::AirDensity.check(density_kg_m3)?,
            viscosity_pa_s: Param::AirViscosity.check(viscosity_pa_s)?,
        })
    }
}

/// A ball: mass, radius and drag coefficient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ball {
    /// Mass m, kg.
    pub mass_kg: f64,
    /// Radius r, m.
    pub radius_m: f64,
    /// Drag coefficient C_d.
    pub drag: DragCoefficient,
}

impl Ball {
    /// A juggling beanbag: 120 g, 65 mm diameter, C_d = 0.47 (sphere, subcritical
    /// plateau). In air at 20 °C, b = 7.82e-3 1/m.
    pub const BEANBAG: Ball = Ball {
        mass_kg: 0.120,
        radius_m: 0.0325,
        drag: DragCoefficient::Constant(0.47),
    };

    /// A stage ball: 190 g, 97 mm diameter, C_d = 0.47. In air at 20 °C, b = 1.100e-2 1/m.
    pub const STAGE_BALL: Ball = Ball {
        mass_kg: 0.190,
        radius_m: 0.0485,
        drag: DragCoefficient::Constant(0.47),
    };

    /// The named presets: "beanbag" and "stage".
    pub const PRESETS: [(&'static str, Ball); 2] =
        [("beanbag", Ball::BEANBAG), ("stage", Ball::STAGE_BALL)];

    /// A preset by name.
    pub fn preset(name: &str) -> Option<Ball> {
        Self::PRESETS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, b)| *b)
    }

    /// A ball of mass > 0 (kg), radius > 0 (m) and drag coefficient.
    pub fn new(mass_kg: f64, radius_m: f64, drag: DragCoefficient) -> Result<Self, FlightError> {
        Param::BallMass.check(mass_kg)?;
        Param::BallRadius.check(radius_m)?;
        if let DragCoefficient::Constant(cd) = drag {
            Param::DragCoefficient.check(cd)?;
        }
        Ok(Self {
            mass_kg,
            radius_m,
            drag,
        })
    }

    /// The same ball with another drag law.
    pub fn with_drag(self, drag: DragCoefficient) -> Self {
        Self { drag, ..self }
    }

    /// Cross-section A = π r², m².
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * self.radius_m * self.radius_m
    }

    /// Reynolds number ρ v 2r / μ at speed v (m/s).
    pub fn reynolds(&self, air: &Air, speed_m_s: f64) -> f64 {
        air.density_kg_m3 * speed_m_s * 2.0 * self.radius_m / air.viscosity_pa_s
    }

    /// The drag deceleration per unit velocity, b(v)·v (1/s), at speed v ≥ 0: with
    /// Morrison's law the Stokes part 24/Re·v = 12μ/(ρr) is taken exactly, so it stays
    /// finite as v → 0 (where 24/Re alone overflows).
    fn drag_per_s(&self, air: &Air, speed_m_s: f64) -> f64 {
        let k = air.density_kg_m3 * self.area_m2() / (2.0 * self.mass_kg);
        match self.drag {
            DragCoefficient::Constant(cd) => k * cd * speed_m_s,
            DragCoefficient::Morrison2013 => {
                let re = self.reynolds(air, speed_m_s);
                k * (12.0 * air.viscosity_pa_s / (air.density_kg_m3 * self.radius_m)
                    + morrison_beyond_stokes(re) * speed_m_s)
            }
        }
    }

    /// Bounds on [`Ball::drag_per_s`] over every speed, for the integrator's search
    /// time: with a constant C_d exactly quadratic; with Morrison's law the Stokes part
    /// exactly (linear) and the rest between 0 and [`MORRISON_BEYOND_STOKES_MAX`].
    fn drag_bounds(&self, air: &Air) -> DragBounds {
        let k = air.density_kg_m3 * self.area_m2() / (2.0 * self.mass_kg);
        match self.drag {
            DragCoefficient::Constant(cd) => DragBounds::quadratic(k * cd),
            DragCoefficient::Morrison2013 => {
                let stokes = k * 12.0 * air.viscosity_pa_s / (air.density_kg_m3 * self.radius_m);
                DragBounds {
                    lin_hi: stokes,
                    quad_hi: k * MORRISON_BEYOND_STOKES_MAX,
                    lin_lo: stokes,
                    quad_lo: 0.0,
                }
            }
        }
    }

    /// Two lower bounds of the drag deceleration per unit velocity D(v) = b(v)·v at
    /// every speed v: D(v) ≥ `.0` (1/s) and D(v) ≥ `.1`·v (`.1` in 1/m). With a constant
    /// C_d, (0, k C_d); with Morrison's law, its Stokes part 12kμ/(ρr) (the rest is ≥ 0)
    /// and k·[`MORRISON_CD_MIN`].
    pub(crate) fn least_drag(&self, air: &Air) -> (f64, f64) {
        let k = air.density_kg_m3 * self.area_m2() / (2.0 * self.mass_kg);
        match self.drag {
            DragCoefficient::Constant(cd) => (0.0, k * cd),
            DragCoefficient::Morrison2013 => (
                k * 12.0 * air.viscosity_pa_s / (air.density_kg_m3 * self.radius_m),
                k * MORRISON_CD_MIN,
            ),
        }
    }

    /// The drag deceleration per unit velocity D(v) = b(v)·v (1/s) at speed v ≥ 0, as
    /// [`Ball::drag_per_s`] gives it up to rounding, and its derivative dD/dv (1/m).
    /// With k = ρA/(2m) and Morrison's law D = k (12μ/(ρr) + β(Re) v), β = C_d - 24/Re,
    /// dD/dv = k (β + Re dβ/dRe) (the Stokes part of D is constant); with a constant C_d,
    /// D = k C_d v. Finite for every v ≥ 0 (the variational equations of an aim need it).
    pub(crate) fn drag_per_s_and_slope(&self, air: &Air, speed_m_s: f64) -> (f64, f64) {
        let k = air.density_kg_m3 * self.area_m2() / (2.0 * self.mass_kg);
        match self.drag {
            DragCoefficient::Constant(cd) => (k * cd * speed_m_s, k * cd),
            DragCoefficient::Morrison2013 => {
                let re = self.reynolds(air, speed_m_s);
                let (beta, re_slope) = morrison_beyond_stokes_with_slope(re);
                (
                    k * (12.0 * air.viscosity_pa_s / (air.density_kg_m3 * self.radius_m)
                        + beta * speed_m_s),
                    k * (beta + re_slope),
                )
            }
        }
    }

    /// Quadratic drag rate b = ρ C_d A / (2m) at speed v (m/s), 1/m.
    pub fn drag_rate_per_m(&self, air: &Air, speed_m_s: f64) -> f64 {
        let cd = self.drag.at(self.reynolds(air, speed_m_s));
        air.density_kg_m3 * cd * self.area_m2() / (2.0 * self.mass_kg)
    }
}

/// A physical ball flying in air under gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallDrag {
    gravity_m_s2: f64,
    ball: Ball,
    air: Air,
    settings: Settings,
    method: QuadraticMethod,
}

#[derive(Clone, Copy, Debug)]
struct ReynoldsRhs {
    g: f64,
    ball: Ball,
    air: Air,
}

impl OdeSystem<[f64; 4]> for ReynoldsRhs {
    fn rhs(&self, _t: f64, y: &[f64; 4]) -> [f64; 4] {
        let sp = y[2].hypot(y[3]);
        let d = self.ball.drag_per_s(&self.air, sp);
        [y[2], y[3], -d * y[2], -self.g - d * y[3]]
    }
}

impl BallDrag {
    /// Gravity g > 0 (m/s²), a ball and the air it flies in.
    pub fn new(gravity_m_s2: f64, ball: Ball, air: Air) -> Result<Self, FlightError> {
        let ball = Ball::new(ball.mass_kg, ball.radius_m, ball.drag)?;
        let air = Air::new(air.density_kg_m3, air.viscosity_pa_s)?;
        if let DragCoefficient::Constant(_) = ball.drag {
            // The ball and the air make a quadratic drag rate, which must lie in its range
            // (a microgram ball of 10 m radius would not fly).
            Param::QuadraticDrag.check(ball.drag_rate_per_m(&air, 1.0))?;
        }
        Ok(Self {
            gravity_m_s2: check_gravity(gravity_m_s2)?,
            ball,
            air,
            settings: Settings::default(),
            method: QuadraticMethod::default(),
        })
    }

    /// With a constant C_d, compute the flight by `method` (default: the hodograph).
    /// A Reynolds-dependent C_d is always integrated.
    pub fn with_method(mut self, method: QuadraticMethod) -> Self {
        if let QuadraticMethod::Integrator(s) = method {
            self.settings = s;
        }
        self.method = method;
        self
    }

    /// The ball.
    pub fn ball(&self) -> Ball {
        self.ball
    }

    /// The air.
    pub fn air(&self) -> Air {
        self.air
    }

    /// Drag rate b at speed v (m/s), 1/m.
    pub fn drag_rate_per_m(&self, speed_m_s: f64) -> f64 {
        self.ball.drag_rate_per_m(&self.air, speed_m_s)
    }

    /// Reynolds number at speed v (m/s).
    pub fn reynolds(&self, speed_m_s: f64) -> f64 {
        self.ball.reynolds(&self.air, speed_m_s)
    }

    /// With a constant C_d, the equivalent constant-rate quadratic model.
    pub fn as_quadratic(&self) -> Option<QuadraticDrag> {
        match self.ball.drag {
            DragCoefficient::Constant(_) => {
                QuadraticDrag::new(self.gravity_m_s2, self.ball.drag_rate_per_m(&self.air, 1.0))
                    .ok()
                    .map(|q| q.with_method(self.method))
            }
            DragCoefficient::Morrison2013 => None,
        }
    }

    fn rhs(&self) -> ReynoldsRhs {
        ReynoldsRhs {
            g: self.gravity_m_s2,
            ball: self.ball,
            air: self.air,
        }
    }

    /// The flight to `catch` by the integrator with C_d(Re), in units for the drag rate
    /// `b_per_m` at launch.
    fn integrated_to(
        &self,
        launch: &Launch,
        catch: Catch,
        b_per_m: f64,
    ) -> Result<PlanarFlight, FlightError> {
        integrate_flight_to(
            &self.rhs(),
            launch,
            catch,
            self.gravity_m_s2,
            b_per_m,
            self.ball.drag_bounds(&self.air),
            self.settings,
        )
    }
}

impl FlightModel for BallDrag {
    fn name(&self) -> &'static str {
        match self.ball.drag {
            DragCoefficient::Constant(_) => "quadratic",
            DragCoefficient::Morrison2013 => "reynolds",
        }
    }

    fn gravity_m_s2(&self) -> f64 {
        self.gravity_m_s2
    }

    fn ball_radius_m(&self) -> Option<f64> {
        Some(self.ball.radius_m)
    }

    fn drag_law(&self) -> Option<super::DragLaw> {
        Some(match self.as_quadratic() {
            Some(q) => super::DragLaw::Quadratic {
                rate_per_m: q.rate_per_m(),
            },
            None => super::DragLaw::Ball {
                ball: self.ball,
                air: self.air,
            },
        })
    }

    fn state(&self, launch: &Launch, tau_s: f64) -> Result<State, FlightError> {
        let tau = check_tau(tau_s)?;
        match self.as_quadratic() {
            Some(q) => q.state(launch, tau),
            None => integrate_state(&self.rhs(), launch, tau, self.settings),
        }
    }

    fn flights(&self, launches: &[Launch], out: &mut [Result<Flight, FlightError>]) {
        match self.as_quadratic() {
            Some(q) => q.flights(launches, out),
            None => {
                for (l, o) in launches.iter().zip(out.iter_mut()) {
                    *o = self.flight(l);
                }
            }
        }
    }

    fn flight(&self, launch: &Launch) -> Result<Flight, FlightError> {
        match self.as_quadratic() {
            Some(q) => q.flight(launch),
            None => {
                let b = self.drag_rate_per_m(launch.speed_m_s());
                let f = as_flight(self.integrated_to(launch, Catch::at(0.0), b))?;
                sane_flight(self, Some((Param::QuadraticDrag, b)), launch, f)
            }
        }
    }

    /// With a constant C_d, as [`QuadraticDrag::flight_to`]; with C_d(Re), by the
    /// integrator on the air-frame state (the drag from the air-relative speed) with the
    /// ground height's rate Y' = u_y + updraft.
    fn flight_to(&self, launch: &Launch, catch: Catch) -> Result<PlanarFlight, FlightError> {
        match self.as_quadratic() {
            Some(q) => q.flight_to(launch, catch),
            None => {
                let b = self.drag_rate_per_m(launch.speed_m_s());
                let f = self.integrated_to(launch, catch, b)?;
                sane_flight_to(self, Some((Param::QuadraticDrag, b)), launch, catch, f)
            }
        }
    }

    fn flights_to(
        &self,
        launches: &[Launch],
        catches: &[Catch],
        out: &mut [Result<PlanarFlight, FlightError>],
    ) {
        match self.as_quadratic() {
            Some(q) => q.flights_to(launches, catches, out),
            None => {
                for ((l, c), o) in launches.iter().zip(catches).zip(out.iter_mut()) {
                    *o = self.flight_to(l, *c);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The presets' drag rates from b = ρ C_d π r² / (2m), computed by hand:
    /// 1.204·0.47·π·0.0325²/(2·0.120) = 7.8240e-3 1/m; stage ball 1.204·0.47·π·0.0485²/(2·0.190) = 1.1005e-2 1/m.
    #[test]
    fn preset_drag_rates() {
        let b = Ball::BEANBAG.drag_rate_per_m(&Air::AT_20C, 5.0);
        assert!((b - 1.204 * 0.47 * std::f64::consts::PI * 0.0325f64.powi(2) / 0.24).abs() < 1e-15);
        assert!((b - 7.8240e-3).abs() < 1e-6);
        let b = Ball::STAGE_BALL.drag_rate_per_m(&Air::AT_20C, 5.0);
        assert!((b - 1.1005e-2).abs() < 1e-6);
    }

    /// The bound on Morrison's non-Stokes part holds over Re from 1e-6 to 1e9 (a fine
    /// logarithmic grid through both humps; python3 finds the grid's maximum 1.5874 at
    /// Re = 7.83, below the bound, which adds the three terms' maxima).
    #[test]
    fn morrison_beyond_stokes_bound() {
        let mut max = 0.0f64;
        for i in 0..=150_000 {
            let re = 10f64.powf(-6.0 + 15.0 * i as f64 / 150_000.0);
            max = max.max(morrison_beyond_stokes(re));
        }
        assert!(max <= MORRISON_BEYOND_STOKES_MAX, "{max}");
        assert!((max - 1.5874).abs() < 1e-4, "{max}");
    }

    /// Morrison's correlation: Stokes limit 24/Re, and the values the paper's plot shows
    /// (C_d ≈ 0.47 around Re = 1e4, drop past Re ≈ 3e5).
    #[test]
    fn morrison_shape() {
        assert!((morrison_2013(1e-3) * 1e-3 / 24.0 - 1.0).abs() < 1e-3);
        let cd = morrison_2013(2e4);
        assert!(cd > 0.38 && cd < 0.5, "{cd}");
        assert!(morrison_2013(6e5) < 0.25);
    }
}
