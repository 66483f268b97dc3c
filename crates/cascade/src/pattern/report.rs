//! A pattern flown and checked in one call: [`Juggle::report`] simulates every ball over
//! a few hand periods and returns a [`PatternReport`] (the `cascade pattern --json`
//! document: the siteswap's analysis, timing, Shannon's theorem, hands, every throw's
//! launch in space, the closest approach of two balls in flight, in 3D) that also writes
//! the trajectory CSV (x, y, z of every ball) to any [`std::io::Write`].
//!
//! ```
//! use cascade::flight::{Ideal, Model};
//! use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
//! use cascade::pattern::siteswap::ValidSiteswap;
//! let juggle = Juggle::new(
//!     ValidSiteswap::parse("3").unwrap(),
//!     Timing::new(0.25, Dwell::Ratio(0.65)).unwrap(),
//!     Hands::default(),
//!     Model::Ideal(Ideal::new(9.81).unwrap()),
//! )
//! .unwrap();
//! let report = juggle.report().periods(2.0).sample_step_s(0.05).run().unwrap();
//! // Shannon for 3 balls and 2 hands: (F + D)·2 = (3b)·2 = 1.5 s = (V + D)·3 = (2b)·3
//! assert!(report.shannon.uniform && report.shannon.holds);
//! assert!((report.shannon.lhs_f_plus_d_times_h - 1.5).abs() < 1e-15);
//! // the ideal model has no ball: the default radius is used for the collision check
//! assert_eq!(report.collision.ball_radius_m, 0.0325);
//! let mut csv = Vec::new();
//! report.write_trajectory_csv(&mut csv).unwrap();
//! assert!(csv.starts_with(b"t_s,ball,x_m,y_m,z_m,state\n0.0,"));
//! // 2 hand periods of 2 beats, 1 s, sampled every 0.05 s: 21 times, 3 balls each
//! assert_eq!(csv.iter().filter(|&&c| c == b'\n').count(), 1 + 21 * 3);
//! ```

use super::juggle::{Approach, Hands, Juggle, JuggleError, Simulation, ThrowPlan, Timing};
use super::siteswap::{Analysis, ValidSiteswap};
use crate::flight::FlightModel;
use crate::param::{Param, ParamError, Range};
use serde::Serialize;

/// Hand periods simulated unless [`ReportBuilder::periods`] says otherwise.
pub const DEFAULT_PERIODS: f64 = 2.0;
/// Trajectory sample step unless [`ReportBuilder::sample_step_s`] says otherwise, s.
pub const DEFAULT_SAMPLE_STEP_S: f64 = 0.01;
/// Ball radius for the collision check when neither [`ReportBuilder::ball_radius_m`]
/// nor the model ([`FlightModel::ball_radius_m`]) gives one, m (a 65 mm beanbag).
pub const DEFAULT_BALL_RADIUS_M: f64 = 0.0325;
/// Most trajectory samples (sample times × balls) a report may ask for.
pub const MAX_SAMPLES: f64 = 1e7;
/// Most flights × balls the collision check of a report may look at (each flight is
/// compared with the balls aloft with it, a few hundred positions each: about a
/// second at the limit).
pub const MAX_FLIGHT_CHECKS: f64 = 5e4;

/// The timing of a pattern. Fields are in alphabetical order, the order of the JSON keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TimingSummary {
    /// Beat b, s.
    pub beat_s: f64,
    /// Dwell ratio r = D/(D + V).
    pub dwell_ratio: f64,
    /// Dwell D, s.
    pub dwell_s: f64,
    /// Flight time of a throw whose value is the number of balls, F = N·b - D, s.
    pub flight_time_uniform_s: f64,
    /// Vacant time V = 2b - D, s.
    pub vacant_s: f64,
}

impl TimingSummary {
    /// The timing with the uniform flight time of `balls` balls.
    pub fn of(timing: &Timing, balls: u32) -> Self {
        Self {
            beat_s: timing.beat_s(),
            dwell_ratio: timing.dwell_ratio(),
            dwell_s: timing.dwell_s(),
            flight_time_uniform_s: timing.flight_time_s(balls),
            vacant_s: timing.vacant_s(),
        }
    }
}

/// Shannon's juggling theorem (F + D)·H = (V + D)·N, for a uniform pattern. Fields are in
/// alphabetical order, the order of the JSON keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ShannonCheck {
    /// The theorem holds to 1e-12 relative (true for a pattern that is not uniform,
    /// where it does not apply).
    pub holds: bool,
    /// (F + D)·H with H = 2 hands, s.
    pub lhs_f_plus_d_times_h: f64,
    /// (V + D)·N, s.
    pub rhs_v_plus_d_times_n: f64,
    /// Whether the theorem applies ([`ValidSiteswap::is_uniform`]).
    pub uniform: bool,
}

impl ShannonCheck {
    /// Both sides for this pattern's number of balls and the verdict.
    pub fn of(siteswap: &ValidSiteswap, timing: &Timing) -> Self {
        let uniform = siteswap.is_uniform();
        let (lhs, rhs) = timing.shannon(siteswap.balls());
        Self {
            holds: !uniform || (lhs - rhs).abs() <= 1e-12 * rhs.abs().max(1.0),
            lhs_f_plus_d_times_h: lhs,
            rhs_v_plus_d_times_n: rhs,
            uniform,
        }
    }
}

/// The collision check of the balls in flight. Fields are in alphabetical order, the
/// order of the JSON keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CollisionCheck {
    /// The ball radius used, m.
    pub ball_radius_m: f64,
    /// The closest approach of the centres of two balls both in flight, in space (None
    /// when never two are).
    pub closest: Option<Approach>,
    /// The closest approach is less than one ball diameter.
    pub touching: bool,
}

/// A pattern flown: the `cascade pattern --json` document, and the simulation behind it
/// for the trajectory. Fields are in alphabetical order, the order of the JSON keys.
#[derive(Clone, Debug, Serialize)]
pub struct PatternReport {
    /// The siteswap's notation-level analysis.
    pub analysis: Analysis,
    /// The closest approach and whether balls touch.
    pub collision: CollisionCheck,
    /// Where the hands are.
    pub hands: Hands,
    /// The flight model's name.
    pub model: &'static str,
    /// Shannon's theorem.
    pub shannon: ShannonCheck,
    /// One plan per throw of the hand period.
    pub throws: Vec<ThrowPlan>,
    /// Beat, dwell and vacant time.
    pub timing: TimingSummary,
    #[serde(skip)]
    simulation: Simulation,
}

impl PatternReport {
    /// Every ball's path over the simulated window.
    pub fn simulation(&self) -> &Simulation {
        &self.simulation
    }

    /// Writes the trajectory CSV ([`Simulation::write_csv`]).
    pub fn write_trajectory_csv<W: std::io::Write>(&self, w: W) -> std::io::Result<()> {
        self.simulation.write_csv(w)
    }
}

/// Builds a [`PatternReport`]; from [`Juggle::report`]. Values are checked by
/// [`ReportBuilder::run`].
#[derive(Debug)]
#[must_use]
pub struct ReportBuilder<'a, M: FlightModel> {
    juggle: &'a Juggle<M>,
    periods: f64,
    sample_step_s: f64,
    ball_radius_m: Option<f64>,
}

impl<M: FlightModel> Juggle<M> {
    /// Starts a report of this pattern: [`DEFAULT_PERIODS`] hand periods sampled every
    /// [`DEFAULT_SAMPLE_STEP_S`], the model's ball radius (else
    /// [`DEFAULT_BALL_RADIUS_M`]) for the collision check.
    pub fn report(&self) -> ReportBuilder<'_, M> {
        ReportBuilder {
            juggle: self,
            periods: DEFAULT_PERIODS,
            sample_step_s: DEFAULT_SAMPLE_STEP_S,
            ball_radius_m: None,
        }
    }
}

impl<M: FlightModel> ReportBuilder<'_, M> {
    /// Hand periods to simulate, in (0, 1e5] ([`Param::Periods`]; default 2).
    pub fn periods(mut self, periods: f64) -> Self {
        self.periods = periods;
        self
    }

    /// Sample step of the trajectory, s, > 0 ([`Param::SampleStep`]; default 0.01).
    pub fn sample_step_s(mut self, step_s: f64) -> Self {
        self.sample_step_s = step_s;
        self
    }

    /// Ball radius for the collision check, m, > 0 ([`Param::BallRadius`]; default the
    /// model's ball, else [`DEFAULT_BALL_RADIUS_M`]).
    pub fn ball_radius_m(mut self, radius_m: f64) -> Self {
        self.ball_radius_m = Some(radius_m);
        self
    }

    /// Checks the values (periods, sample step, ball radius, then at most
    /// [`MAX_FLIGHT_CHECKS`] flights × balls, and at most [`MAX_SAMPLES`] sample times ×
    /// balls), flies every ball and checks for collisions.
    pub fn run(self) -> Result<PatternReport, JuggleError> {
        let j = self.juggle;
        let periods = Param::Periods.check(self.periods)?;
        let step = Param::SampleStep.check(self.sample_step_s)?;
        let radius = match self.ball_radius_m {
            Some(r) => Param::BallRadius.check(r)?,
            None => j.model().ball_radius_m().unwrap_or(DEFAULT_BALL_RADIUS_M),
        };
        let timing = j.timing();
        let ss = j.siteswap();
        // the collision check compares each flight with the balls aloft with it
        let flights = ss.placed_throws().iter().filter(|p| p.value > 0).count() as f64;
        let per_period = flights * (j.balls().max(1) as f64);
        if periods * per_period > MAX_FLIGHT_CHECKS {
            return Err(ParamError {
                parameter: Param::Periods,
                value: periods,
                range: Range::new(0.0, false, MAX_FLIGHT_CHECKS / per_period, true)
                    .because("at most 50 000 flights × balls in the collision check"),
            }
            .into());
        }
        let duration = periods * ss.hand_period() as f64 * timing.beat_s();
        if (duration / step + 1.0) * (j.balls().max(1) as f64) > MAX_SAMPLES {
            return Err(JuggleError::TooManySamples {
                periods,
                sample_step_s: step,
            });
        }
        let simulation = j.simulate(duration, step)?;
        let closest = simulation.closest_approach();
        Ok(PatternReport {
            analysis: j.siteswap().analysis(),
            collision: CollisionCheck {
                ball_radius_m: radius,
                closest,
                touching: closest.is_some_and(|c| c.distance_m < 2.0 * radius),
            },
            hands: j.hands().clone(),
            model: j.model().name(),
            shannon: ShannonCheck::of(j.siteswap(), timing),
            throws: j.plans().to_vec(),
            timing: TimingSummary::of(timing, j.balls()),
            simulation,
        })
    }
}
