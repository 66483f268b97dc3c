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
//! As λ → 0, ω/ε → 1 and every quantity tends to the ideal one.
//!
//! To a catch height h with an updraft w ([`FlightModel::flight_to`]): the ground height
//! Y = r_y + w t obeys the same law with the ground vertical launch velocity V0 = v0y + w
//! and the effective gravity g' = g - λw (the terminal fall speed g/λ less the updraft):
//!
//! ```text
//! Y(t) = t (V0 φ₁(λt) - g' t φ₂(λt)),   Y'(t) = V0 e^{-λt} - g' t φ₁(λt),
//! φ₁(s) = (1 - e^{-s})/s,  φ₂(s) = (e^{-s} - 1 + s)/s²
//! ```
//!
//! (both evaluated without cancellation, so λ → 0 keeps full precision). At release
//! height (h = 0) the Lambert-W form above holds with (V0, g') for (v0y, g). Otherwise
//! the flight time is the root of Y(t) = h on the descending branch, by Newton from the
//! ideal root with (V0, g'): Y'' = -(g + λv0y)e^{-λt} has one sign, so the iteration
//! converges monotonically (after at most one overshoot) inside a bracket it keeps.
//! The apex (V0 > 0 only) is at t = (V0/g') ln(1 + ε)/ε, ε = λV0/g'. An updraft at least
//! the terminal speed (g' ≤ 0) keeps a rising ball up for ever: no catch.
//!
//! Valid where drag is
//! proportional to speed (creeping flow, Re ≲ 1); for a real ball in air it is the
//! paper's "first-order representation", kept as a reference model.

use super::series::{
    e_offset, exp_ratios, lambert_w0_from_branch, log_ratios, omega_over_eps_small,
    OMEGA_SERIES_MAX,
};
use super::space::sane_flight_to;
use super::{
    check_gravity, check_tau, sane_flight, Catch, Flight, FlightError, FlightModel, Launch,
    PlanarFlight, State,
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

    /// ε = λ v0y / g, ω and ω/ε (→ 1 as ε → 0), the numbers every closed form uses, for
    /// a vertical launch velocity `vy` > 0 under gravity `g` > 0.
    fn eps_and_ratio(&self, vy: f64, g: f64) -> (f64, f64, f64) {
        let eps = self.rate_per_s * vy / g;
        if eps < OMEGA_SERIES_MAX {
            // ω/ε = 1 - 2ε/3 + …: a fixed polynomial, exact to an ulp here.
            let ratio = omega_over_eps_small(eps);
            return (eps, eps * ratio, ratio);
        }
        let omega = lambert_w0_from_branch(e_offset(-eps));
        (eps, omega, omega / eps)
    }

    /// The ground height Y(t) and vertical velocity Y'(t) of a ball launched upward at
    /// `v0` (ground frame) under the effective gravity `ge` (see the module docs).
    #[inline]
    fn height_rate(&self, v0: f64, ge: f64, t: f64) -> (f64, f64) {
        let s = self.rate_per_s * t;
        let (p1, p2) = exp_ratios(s);
        (t * (v0 * p1 - ge * t * p2), v0 * (-s).exp() - ge * t * p1)
    }

    /// The descending root of Y(t) = h (see the module docs): Newton from `t0`, kept
    /// inside the bracket (lo, hi) where Y - h > 0 at lo and < 0 at hi (`hi` may be
    /// infinite), bisecting where a step would leave it, until the step is an ulp or two.
    fn catch_time(&self, v0: f64, ge: f64, h: f64, t0: f64, lo: f64, hi: f64) -> f64 {
        let (mut lo, mut hi, mut t) = (lo, hi, t0);
        for _ in 0..200 {
            let (y, rate) = self.height_rate(v0, ge, t);
            let f = y - h;
            if f == 0.0 {
                return t;
            }
            if f > 0.0 {
                lo = lo.max(t);
            } else {
                hi = hi.min(t);
            }
            let mut next = t - f / rate;
            if !(next > lo && next < hi) {
                // outside the bracket (or not finite): bisect, or double toward an
                // unknown upper end
                next = if hi.is_finite() {
                    0.5 * (lo + hi)
                } else {
                    2.0 * lo.max(t)
                };
            }
            if (next - t).abs() <= 2.0 * f64::EPSILON * t || next == lo || next == hi {
                return next;
            }
            t = next;
        }
        t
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
        // (1 - e^{-s})/λ = τ φ₁(s) and (e^{-s} - 1 + s)/λ² = τ² φ₂(s): written with the
        // ratios, so that a λ whose square (or λ·(1 - e^{-s})) underflows stays exact
        let (phi1, phi2) = exp_ratios(s);
        let e = (-s).exp();
        Ok(State {
            x_m: vx0 * t * phi1,
            // (v0y + g/λ)(1 - e^{-s})/λ - gτ/λ = v0y(1 - e^{-s})/λ - (g/λ²)(e^{-s} - 1 + s)
            y_m: vy0 * t * phi1 - g * t * t * phi2,
            vx_m_s: vx0 * e,
            vy_m_s: vy0 * e - g * t * phi1,
        })
    }

    fn flight(&self, launch: &Launch) -> Result<Flight, FlightError> {
        let (vx0, vy0, g) = (launch.vx_m_s(), launch.vy_m_s(), self.gravity_m_s2);
        let (eps, omega, ratio) = self.eps_and_ratio(vy0, g);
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

    /// See the module docs: the Lambert-W closed form at release height (bit-identical
    /// to [`FlightModel::flight`] without updraft), else Newton on the closed-form height.
    fn flight_to(&self, launch: &Launch, catch: Catch) -> Result<PlanarFlight, FlightError> {
        let (vx0, vy0, g, lam) = (
            launch.vx_m_s(),
            launch.vy_m_s(),
            self.gravity_m_s2,
            self.rate_per_s,
        );
        let (h, w) = (catch.height_m, catch.updraft_m_s);
        // the ground frame: launch V0, effective gravity g' = g - λw
        let (v0, ge) = (vy0 + w, g - lam * w);
        let no_catch = FlightError::NoCatch {
            catch_height_m: h,
            searched_s: f64::INFINITY,
        };
        let unreachable = |apex: Option<f64>| FlightError::CatchUnreachable {
            catch_height_m: h,
            apex_height_m: apex,
            elevation_deg: launch.angle_deg(),
        };
        let drag = Some((Param::LinearDrag, lam));
        let (t, apex) = if v0 > 0.0 {
            if ge <= 0.0 {
                // the updraft is at least the terminal speed: it rises for ever
                return Err(no_catch);
            }
            let (eps, omega, ratio) = self.eps_and_ratio(v0, ge);
            let t_up = v0 / ge;
            let (h_ratio, t_ratio) = log_ratios(eps);
            let (t_apex, apex_h) = (t_up * t_ratio, v0 * t_up * h_ratio);
            if h >= apex_h {
                return Err(unreachable(Some(apex_h)));
            }
            if h == 0.0 {
                // the Lambert-W closed form of `flight`, in the ground frame
                let t = t_up * (1.0 + ratio);
                let f = PlanarFlight {
                    flight_time_s: t,
                    apex_time_s: Some(t_apex),
                    apex_height_m: Some(apex_h),
                    distance_m: vx0 * t / (1.0 + eps),
                    landing_vx_m_s: vx0 * (1.0 - omega) / (1.0 + eps),
                    landing_vy_m_s: -(v0 * ratio) - w,
                };
                return sane_flight_to(self, drag, launch, catch, f);
            }
            // concave: Newton from the ideal root (past the apex) converges from above
            // after at most one step
            let disc = v0 * v0 - 2.0 * ge * h;
            let t_id = (v0 + disc.max(0.0).sqrt()) / ge;
            (
                self.catch_time(v0, ge, h, t_id.max(t_apex), t_apex, f64::INFINITY),
                Some((t_apex, apex_h)),
            )
        } else {
            if h >= 0.0 {
                return Err(unreachable(None));
            }
            if ge > 0.0 {
                // descending for ever: the ideal root (with g') starts Newton
                let root = (v0 * v0 - 2.0 * ge * h).sqrt();
                let t_id = 2.0 * h / (v0 - root);
                (self.catch_time(v0, ge, h, t_id, 0.0, f64::INFINITY), None)
            } else if v0 < 0.0 {
                // an updraft at least the terminal speed stops the descent where
                // (g + λv0y) e^{-s} = g': below its lowest point there is no catch
                let kappa = g + lam * vy0;
                let (t_min, y_min) = if ge == 0.0 {
                    (f64::INFINITY, v0 / lam)
                } else {
                    let t_min = (kappa / ge).ln() / lam;
                    (t_min, self.height_rate(v0, ge, t_min).0)
                };
                if h <= y_min {
                    return Err(no_catch);
                }
                (self.catch_time(v0, ge, h, 0.0, 0.0, t_min), None)
            } else {
                return Err(no_catch);
            }
        };
        let s = lam * t;
        let (p1, _) = exp_ratios(s);
        let e = (-s).exp();
        let f = PlanarFlight {
            flight_time_s: t,
            apex_time_s: apex.map(|a| a.0),
            apex_height_m: apex.map(|a| a.1),
            distance_m: vx0 * t * p1,
            landing_vx_m_s: vx0 * e,
            // air-relative: v0y e^{-s} - g t φ₁(s)
            landing_vy_m_s: vy0 * e - g * t * p1,
        };
        sane_flight_to(self, drag, launch, catch, f)
    }

    /// From (1 + ε)(1 - e^{-s}) = s with s = λT: v0y = g(c - 1)/λ with
    /// c - 1 = (e^{-s} - 1 + s)/(1 - e^{-s}), evaluated without cancellation, so λ → 0
    /// gives the ideal gT/2.
    fn vertical_speed_for_flight_time(&self, flight_time_s: f64) -> Option<f64> {
        let (g, lam) = (self.gravity_m_s2, self.rate_per_s);
        if lam == 0.0 {
            return Some(0.5 * g * flight_time_s);
        }
        // g (e^{-s} - 1 + s) / (λ (1 - e^{-s})) = g T φ₂(s)/φ₁(s), s = λT (no underflow)
        let (phi1, phi2) = exp_ratios(lam * flight_time_s);
        Some(g * flight_time_s * phi2 / phi1)
    }

    /// x = v0x τ φ₁(λτ) = v0x (1 - e^{-λτ})/λ, vx = v0x e^{-λτ} (eqs. 31, 33).
    fn separable_response(&self, tau_s: f64) -> Option<[f64; 2]> {
        let s = self.rate_per_s * tau_s;
        Some([tau_s * exp_ratios(s).0, (-s).exp()])
    }

    /// v0x = λR / (1 - e^{-λT}) (eq. 31 at landing), R/T as λ → 0.
    fn horizontal_speed_for_range(&self, flight_time_s: f64, range_m: f64) -> Option<f64> {
        let lam = self.rate_per_s;
        if lam == 0.0 {
            return Some(range_m / flight_time_s);
        }
        Some(range_m / (flight_time_s * exp_ratios(lam * flight_time_s).0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rate so small that λ² underflows: the state and the inverse closed forms are the
    /// drag-free ones (eqs. 1-4), to rounding (1e-15 relative: λτ = 1e-300 changes
    /// nothing representable).
    #[test]
    fn a_vanishing_rate_is_the_ideal_flight() {
        let m = LinearDrag::new(9.81, 1e-300).unwrap();
        let l = Launch::from_velocity(1.5, 4.0).unwrap();
        let t = 0.6;
        let s = m.state(&l, t).unwrap();
        let want = [1.5 * t, 4.0 * t - 0.5 * 9.81 * t * t, 1.5, 4.0 - 9.81 * t];
        for (got, want) in [s.x_m, s.y_m, s.vx_m_s, s.vy_m_s].into_iter().zip(want) {
            assert!((got - want).abs() <= 1e-15 * want.abs(), "{got} vs {want}");
        }
        let vy = m.vertical_speed_for_flight_time(t).unwrap();
        assert!((vy - 0.5 * 9.81 * t).abs() <= 1e-15 * vy);
        let vx = m.horizontal_speed_for_range(t, 0.9).unwrap();
        assert!((vx - 0.9 / t).abs() <= 1e-15 * vx);
    }
}
