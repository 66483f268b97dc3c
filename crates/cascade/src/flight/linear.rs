//! Linear drag: F = -m λ v (paper eqs. 26-34).
//!
//! With v0x = u0 cosθ, v0y = u0 sinθ and λ in 1/s (eqs. 31-34):
//!
//! ```text
//! vx = v0x e^{-λτ},          x = v0x (1 - e^{-λτ}) / λ
//! vy = (v0y + g/λ) e^{-λτ} - g/λ,   y = (v0y + g/λ)(1 - e^{-λτ})/λ - g τ/λ
//! ```
//!
//! Flight time, exactly. Put ε = λ v0y / g and s = λ T_f; y = 0 means
//! (1 + ε)(1 - e^{-s}) = s, whose root s > 0 is s = 1 + ε + W₀(-(1+ε) e^{-(1+ε)}) (the
//! other root, s = 0, is the branch W₋₁). The textbook evaluation loses up to 7
//! significant digits for small ε, because the argument sits at the branch point -1/e.
//! Here the Lambert function is computed from its branch point instead: ω = 1 + W₀ solves
//! E(ω) = E(-ε) with E(x) = 1 + (x - 1)e^x, and both sides are evaluated by series near 0,
//! so ω keeps full precision for every ε > 0. Then
//!
//! ```text
//! T_f = (v0y/g)(1 + ω/ε),  e^{-s} = (1 - ω)/(1 + ε),
//! R = v0x T_f/(1 + ε),  vx_land = v0x (1 - ω)/(1 + ε),  vy_land = -v0y ω/ε,
//! t_apex = (v0y/g) ln(1 + ε)/ε,  H = (v0y²/g)(ε - ln(1 + ε))/ε².
//! ```
//!
//! As λ → 0, ω/ε → 1 and every quantity tends to the ideal one. Valid where drag is
//! proportional to speed (creeping flow, Re ≲ 1); for a real ball in air it is the
//! paper's "first-order representation", kept as a reference model.

use super::series::{
    e_offset, expm1_minus_x, lambert_w0_from_branch, log_ratios, omega_over_eps_small,
    OMEGA_SERIES_MAX,
};
use super::{
    check_gravity, check_tau, sane_flight, Flight, FlightError, FlightModel, Launch, State,
};
use crate::param::Param;

/// Projectile with linear drag rate λ (1/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearDrag {
    gravity_m_s2: f64,
    rate_per_s: f64,
}

impl LinearDrag {
    /// Gravity g > 0 (m/s²) and drag rate λ ≥ 0 (1/s).
    pub fn new(gravity_m_s2: f64, rate_per_s: f64) -> Result<Self, FlightError> {
        Ok(Self {
            gravity_m_s2: check_gravity(gravity_m_s2)?,
            rate_per_s: Param::LinearDrag.check(rate_per_s)?,
        })
    }

    /// The drag rate λ, 1/s.
    pub fn rate_per_s(&self) -> f64 {
        self.rate_per_s
    }

    /// ε = λ v0y / g and ω/ε (→ 1 as ε → 0), the two numbers every closed form uses.
    fn eps_and_ratio(&self, launch: &Launch) -> (f64, f64, f64) {
        let eps = self.rate_per_s * launch.vy_m_s() / self.gravity_m_s2;
        if eps < OMEGA_SERIES_MAX {
            // ω/ε = 1 - 2ε/3 + …: a fixed polynomial, exact to an ulp here.
            let ratio = omega_over_eps_small(eps);
            return (eps, eps * ratio, ratio);
        }
        let omega = lambert_w0_from_branch(e_offset(-eps));
        (eps, omega, omega / eps)
    }
}

impl FlightModel for LinearDrag {
    fn name(&self) -> &'static str {
        "linear"
    }

    fn gravity_m_s2(&self) -> f64 {
        self.gravity_m_s2
    }

    fn state(&self, launch: &Launch, tau_s: f64) -> Result<State, FlightError> {
        let t = check_tau(tau_s)?;
        let (vx0, vy0, g, lam) = (
            launch.vx_m_s(),
            launch.vy_m_s(),
            self.gravity_m_s2,
            self.rate_per_s,
        );
        if lam == 0.0 {
            return Ok(State {
                x_m: vx0 * t,
                y_m: t * (vy0 - 0.5 * g * t),
                vx_m_s: vx0,
                vy_m_s: vy0 - g * t,
            });
        }
        let s = lam * t;
        let one_minus_e = -(-s).exp_m1(); // 1 - e^{-s}
        let e = (-s).exp();
        Ok(State {
            x_m: vx0 * one_minus_e / lam,
            // (v0y + g/λ)(1 - e^{-s})/λ - gτ/λ = v0y(1 - e^{-s})/λ - (g/λ²)(e^{-s} - 1 + s)
            y_m: vy0 * one_minus_e / lam - g / (lam * lam) * expm1_minus_x(-s),
            vx_m_s: vx0 * e,
            vy_m_s: vy0 * e - g * one_minus_e / lam,
        })
    }

    fn flight(&self, launch: &Launch) -> Result<Flight, FlightError> {
        let (vx0, vy0, g) = (launch.vx_m_s(), launch.vy_m_s(), self.gravity_m_s2);
        let (eps, omega, ratio) = self.eps_and_ratio(launch);
        let t_up = vy0 / g;
        let flight_time_s = t_up * (1.0 + ratio);
        let vx_land = vx0 * (1.0 - omega) / (1.0 + eps);
        let vy_land = vy0 * ratio; // magnitude, downward
        let (h_ratio, t_ratio) = log_ratios(eps);
        let drag = Some((Param::LinearDrag, self.rate_per_s));
        sane_flight(
            self,
            drag,
            launch,
            Flight {
                flight_time_s,
                apex_time_s: t_up * t_ratio,
                apex_height_m: vy0 * t_up * h_ratio,
                range_m: vx0 * flight_time_s / (1.0 + eps),
                // both below the launch speed: no overflow, and sqrt rounds once
                landing_speed_m_s: (vx_land * vx_land + vy_land * vy_land).sqrt(),
                landing_angle_rad: vy_land.atan2(vx_land),
            },
        )
    }

    /// From (1 + ε)(1 - e^{-s}) = s with s = λT: v0y = g(c - 1)/λ with
    /// c - 1 = (e^{-s} - 1 + s)/(1 - e^{-s}), evaluated without cancellation, so λ → 0
    /// gives the ideal gT/2.
    fn vertical_speed_for_flight_time(&self, flight_time_s: f64) -> Option<f64> {
        let (g, lam) = (self.gravity_m_s2, self.rate_per_s);
        if lam == 0.0 {
            return Some(0.5 * g * flight_time_s);
        }
        let s = lam * flight_time_s;
        let one_m = -(-s).exp_m1();
        Some(g * expm1_minus_x(-s) / (lam * one_m))
    }

    /// v0x = λR / (1 - e^{-λT}) (eq. 31 at landing), R/T as λ → 0.
    fn horizontal_speed_for_range(&self, flight_time_s: f64, range_m: f64) -> Option<f64> {
        let lam = self.rate_per_s;
        if lam == 0.0 {
            return Some(range_m / flight_time_s);
        }
        Some(range_m * lam / (-(-lam * flight_time_s).exp_m1()))
    }
}
