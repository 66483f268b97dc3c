//! One trial: the pattern's throws in time order, each perturbed, flown and checked
//! (the rules are in the module doc of `noise`).

use super::rng::Rng;
use super::shape::{collide, fly, Aloft};
use super::{Cause, Distribution, MonteCarlo, Totals};
use crate::flight::{FlightModel, Launch};
use std::collections::VecDeque;
use std::f64::consts::{FRAC_PI_2, PI};

/// Rounding allowance on the hand window, s: far below any timing noise of interest,
/// far above the rounding of the schedule and the launches' design residual.
const TOLERANCE_S: f64 = 1e-9;

/// A flight is kept for collision checks until this many beats after its catch beat.
const ALOFT_GUARD_BEATS: i64 = 4;

/// How one trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TrialOutcome {
    /// Throws completed before the first failing throw (N if none failed).
    pub completed: u64,
    /// Why it failed, if it did.
    pub cause: Option<Cause>,
}

/// A ball on its way to a hand.
#[derive(Clone, Copy, Debug)]
struct Incoming {
    index: u64,
    throw_beat: i64,
    catch_s: f64,
    nominal_catch_s: f64,
    error_s: f64,
}

/// The planar launch of speed `u` at elevation `th` (rad, any value), and +1, or -1 for a
/// launch past the vertical, which flies backwards (mirrored: elevation π - θ); None when
/// it cannot be caught at `catch_height_m`: u ≤ 0, or a launch level or downward to a
/// catch not below the release (as a flight to it would say), or out of the model's range.
#[inline]
fn perturbed(u: f64, th: f64, catch_height_m: f64) -> Option<(Launch, f64)> {
    if !(u > 0.0 && th.is_finite()) {
        return None;
    }
    // θ in (-π, π] (exactly θ when it is already), then mirrored into [-π/2, π/2]
    let th = if th > -PI && th <= PI {
        th
    } else {
        th - 2.0 * PI * (th / (2.0 * PI)).round()
    };
    let (th, dir) = if th > FRAC_PI_2 {
        (PI - th, -1.0)
    } else if th < -FRAC_PI_2 {
        (-PI - th, -1.0)
    } else {
        (th, 1.0)
    };
    if th <= 0.0 && catch_height_m >= 0.0 {
        return None;
    }
    // the planar Monte Carlo's launch (bit for bit; at or above the release it refuses
    // what it always refused), and below it any elevation
    let l = Launch::new(u, th).or_else(|e| {
        if catch_height_m >= 0.0 {
            return Err(e);
        }
        let (s, c) = th.sin_cos();
        Launch::from_velocity(u * c, u * s)
    });
    l.ok().map(|l| (l, dir))
}

struct Failure {
    index: u64,
    cause: Cause,
}

impl<M: FlightModel + Clone> MonteCarlo<M> {
    /// Runs trial `index`; adds it to `totals` when given.
    pub(crate) fn trial_with(&self, index: u64, totals: Option<&mut Totals>) -> TrialOutcome {
        let n = self.throws;
        let noise = &self.noise;
        let b = self.beat_s;
        let m = self.criteria.min_phase_fraction;
        let late_margin = m * self.dwell_s;
        let contact = 2.0 * self.ball_radius_m;
        let reach = self.criteria.reach_radius_m;
        let carry = 1.0 - noise.timing_correction;
        let nu = match noise.distribution {
            Distribution::Gaussian => None,
            Distribution::StudentT { nu } => Some(nu),
        };
        let max_v = self.max_value as i64;
        let ring = (self.max_value + 2) as usize;
        let mut rng = Rng::for_trial(self.seed, index);
        // every hand of every juggler (2 per juggler: passing patterns have more)
        let nh = self
            .planned
            .iter()
            .map(|p| p.hand.max(p.catch_hand) as usize + 1)
            .max()
            .unwrap_or(2)
            .max(2);
        let mut pending: Vec<Vec<Incoming>> = vec![Vec::new(); nh * ring];
        let mut last_release: Vec<Option<(f64, f64)>> = vec![None; nh];
        let mut aloft: Vec<Aloft> = Vec::new();
        let mut fail: Option<Failure> = None;
        let mut stop_beat = i64::MAX;
        let mut next_index = 0u64;
        let mut stats: VecDeque<(u64, i64, f64, f64)> = VecDeque::new();
        let mut totals = totals;

        let on_fail = |fail: &mut Option<Failure>, stop: &mut i64, i: u64, c: Cause, beat: i64| {
            if fail.as_ref().is_none_or(|f| i < f.index) {
                *fail = Some(Failure { index: i, cause: c });
                *stop = (*stop).min(beat + max_v);
            }
        };

        'outer: for rep in 0u64.. {
            for ev in &self.events {
                let beat = (rep * self.hand_period + ev.beat) as i64;
                if beat > stop_beat {
                    break 'outer;
                }
                let slot = nh * (beat as usize % ring) + ev.hand as usize;
                let mut incoming = std::mem::take(&mut pending[slot]);
                let nominal = beat as f64 * b;
                let carried = incoming
                    .iter()
                    .map(|i| i.error_s)
                    .fold(None, |a: Option<f64>, e| Some(a.map_or(e, |a| a.max(e))))
                    .unwrap_or(0.0);
                let mut e = carry * carried;
                if noise.sigma_time_s > 0.0 {
                    let z = rng.normal() * nu.map_or(1.0, |nu| rng.t_scale(nu));
                    e += noise.sigma_time_s * z;
                }
                let release = nominal + e;
                for inc in incoming.iter().filter(|i| i.index < n) {
                    let late_ok = inc.catch_s <= release - late_margin + TOLERANCE_S;
                    let early_ok = last_release[ev.hand as usize].is_none_or(|(ra, rn)| {
                        inc.catch_s >= ra + m * (inc.nominal_catch_s - rn) - TOLERANCE_S
                    });
                    if !(late_ok && early_ok) {
                        on_fail(
                            &mut fail,
                            &mut stop_beat,
                            inc.index,
                            Cause::HandBusy,
                            inc.throw_beat,
                        );
                    }
                }
                incoming.clear();
                pending[slot] = incoming;
                last_release[ev.hand as usize] = Some((release, nominal));
                aloft.retain(|a| a.land_beat + ALOFT_GUARD_BEATS >= beat);

                for &ti in &ev.throws {
                    let j = next_index;
                    next_index += 1;
                    if j >= n || fail.as_ref().is_some_and(|f| j > f.index) {
                        continue;
                    }
                    if j + 1 == n {
                        stop_beat = stop_beat.min(beat + max_v);
                    }
                    let p = &self.planned[ti];
                    let (mut du, mut dth, mut dph) = (0.0, 0.0, 0.0);
                    if noise.sigma_speed_m_s > 0.0
                        || noise.sigma_angle_rad > 0.0
                        || noise.sigma_azimuth_rad > 0.0
                    {
                        let (z1, z2) = (rng.normal(), rng.normal());
                        // drawn only with azimuth noise, so that the planar runs keep
                        // their streams
                        let z3 = if noise.sigma_azimuth_rad > 0.0 {
                            rng.normal()
                        } else {
                            0.0
                        };
                        let s = nu.map_or(1.0, |nu| rng.t_scale(nu));
                        let rho = noise.speed_angle_correlation;
                        du = noise.sigma_speed_m_s * s * z1;
                        dth =
                            noise.sigma_angle_rad * s * (rho * z1 + (1.0 - rho * rho).sqrt() * z2);
                        dph = noise.sigma_azimuth_rad * s * z3;
                    }
                    let u = p.launch.speed_m_s() + du;
                    let Some((l, dir)) = perturbed(u, p.launch.angle_rad() + dth, p.catch_height_m)
                    else {
                        on_fail(&mut fail, &mut stop_beat, j, Cause::Reach, beat);
                        continue;
                    };
                    // the horizontal direction turned by the azimuth error, and reversed
                    // for a launch past the vertical
                    let mut dir = [dir * p.direction[0], dir * p.direction[1]];
                    if dph != 0.0 {
                        let (s, c) = dph.sin_cos();
                        dir = [dir[0] * c - dir[1] * s, dir[0] * s + dir[1] * c];
                    }
                    let Ok(f) = fly(&self.model, &l, p.catch_height_m) else {
                        on_fail(&mut fail, &mut stop_beat, j, Cause::Reach, beat);
                        continue;
                    };
                    let reach_m = [dir[0] * f.distance_m, dir[1] * f.distance_m];
                    // the landing point is at the catch height: its miss is horizontal
                    let x_err = p.from_m[0] + reach_m[0] - p.to_m[0];
                    let z_err = p.from_m[2] + reach_m[1] - p.to_m[2];
                    let catch_s = release + f.flight_time_s;
                    let nominal_catch_s = nominal + p.flight_time_s;
                    let t_err = catch_s - nominal_catch_s;
                    if totals.is_some() {
                        stats.push_back((j, beat, t_err, x_err));
                    }
                    let miss = x_err.hypot(z_err);
                    if miss > reach || miss.is_nan() {
                        on_fail(&mut fail, &mut stop_beat, j, Cause::Reach, beat);
                        continue;
                    }
                    let land_beat = beat + p.value as i64;
                    let a = Aloft {
                        index: j,
                        land_beat,
                        shape: p.shape,
                        start_s: release,
                        end_s: catch_s,
                        p0_m: p.from_m,
                        reach_m,
                        catch_height_m: p.catch_height_m,
                        scale_m: f.scale_m,
                        speed_m_s: u,
                    };
                    if aloft
                        .iter()
                        .any(|o| o.index != j && collide(&self.shapes, o, &a, contact))
                    {
                        on_fail(&mut fail, &mut stop_beat, j, Cause::Collision, beat);
                        continue;
                    }
                    aloft.push(a);
                    let land_slot = nh * (land_beat as usize % ring) + p.catch_hand as usize;
                    pending[land_slot].push(Incoming {
                        index: j,
                        throw_beat: beat,
                        catch_s,
                        nominal_catch_s,
                        error_s: t_err,
                    });
                }
                // statistics of throws no later failure can precede
                if let Some(t) = totals.as_deref_mut() {
                    while let Some(&(j, tb, te, xe)) = stats.front() {
                        if tb + max_v >= beat {
                            break;
                        }
                        stats.pop_front();
                        if fail.as_ref().is_none_or(|f| j <= f.index) {
                            t.timing.add(te);
                            t.landing.add(xe);
                        }
                    }
                }
            }
        }
        let outcome = match &fail {
            Some(f) => TrialOutcome {
                completed: f.index,
                cause: Some(f.cause),
            },
            None => TrialOutcome {
                completed: n,
                cause: None,
            },
        };
        if let Some(t) = totals {
            for (j, _, te, xe) in stats {
                if fail.as_ref().is_none_or(|f| j <= f.index) {
                    t.timing.add(te);
                    t.landing.add(xe);
                }
            }
            t.record(outcome.completed, outcome.cause);
        }
        outcome
    }
}
