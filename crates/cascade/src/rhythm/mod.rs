//! The rhythm of an n-ball cascade: when each throw is released, from which hand, and
//! where every ball in flight is (paper §2.3, eqs. 13, 35, 52-57).
//!
//! Conventions (`docs/model.md`): the *beat* Δt is the time between two successive
//! throws (any hand); the *period* T = n·Δt is one rhythm cycle, in which every ball is
//! thrown once; the *dwell* D is the time a ball spends in a hand. Throw j = k·n + m
//! (cycle k, slot m = 0..n-1) is released at
//!
//! ```text
//! t_{k,m} = kT + mT/n = j·Δt                                  (eq. 13)
//! ```
//!
//! from hand j mod 2, and follows the model's reference flight in the shifted time
//! τ = t - t_{k,m} (eq. 35) for 0 ≤ τ ≤ T_f. Hand 0 stands at x = 0 and throws toward
//! +x; hand 1 stands at the catch point x = R (the flight's range) and throws toward -x,
//! so every ball lands in the other hand. The ball caught is rethrown n throws later,
//! so ball = j mod n. Synchronization means T_f + D = T (eq. 7 with dwell): the ball is
//! back in a hand and thrown again exactly one period later.
//!
//! With odd n the pattern is a cascade (each ball alternates hands); with even n a
//! fountain (two separate columns). In siteswap terms it is the constant pattern "n".

use crate::flight::{Flight, FlightError, FlightModel, Launch};
use crate::param::{Param, ParamError, Range};
use serde::Serialize;
use thiserror::Error;

/// What is wrong with a rhythm.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum RhythmError {
    /// A parameter is out of range.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// A schedule would hold too many sample times.
    #[error("cycles / step asks for {} samples; at most 10 000 000 are allowed", crate::param::count_text(*.samples))]
    TooManySamples {
        /// The samples asked for (may be infinite).
        samples: f64,
    },
    /// A schedule would hold too many rows: samples × balls in flight at once.
    #[error("cycles / step asks for {} samples of up to {} balls in flight, {} rows; at most 10 000 000 are allowed", crate::param::count_text(*.samples), crate::param::count_text(*.in_flight), crate::param::count_text(*.samples * *.in_flight))]
    TooManyRows {
        /// The samples asked for.
        samples: f64,
        /// The most balls in flight at one sample (the flight time over the beat, + 1).
        in_flight: f64,
    },
    /// The flight model failed.
    #[error(transparent)]
    Flight(#[from] FlightError),
}

/// The timing of an n-ball pattern: balls, beat and dwell (and the period as given, if
/// it was given: n·beat can differ from it in the last bit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rhythm {
    balls: u32,
    beat_s: f64,
    period_s: f64,
    dwell_s: f64,
}

impl Rhythm {
    /// n ≥ 1 balls thrown every `beat_s` > 0, each held `dwell_s` (0 ≤ D < n·beat) in a hand.
    pub fn from_beat(balls: u32, beat_s: f64, dwell_s: f64) -> Result<Self, RhythmError> {
        Param::Balls.check(balls as f64)?;
        Param::Beat.check(beat_s)?;
        let period = balls as f64 * beat_s;
        if !period.is_finite() {
            // the period n·beat must be finite too
            Param::Beat.check_in(
                beat_s,
                Range::new(0.0, false, f64::MAX / balls as f64, true),
            )?;
        }
        Self::with_period(balls, beat_s, period, dwell_s)
    }

    fn with_period(
        balls: u32,
        beat_s: f64,
        period_s: f64,
        dwell_s: f64,
    ) -> Result<Self, RhythmError> {
        Param::Dwell.check_in(
            dwell_s,
            Range::new(0.0, true, period_s, false)
                .because("shorter than the period, so that the ball flies"),
        )?;
        Ok(Self {
            balls,
            beat_s,
            period_s,
            dwell_s,
        })
    }

    /// n balls with one rhythm cycle of `period_s` = n·beat; the period is kept as given.
    pub fn from_period(balls: u32, period_s: f64, dwell_s: f64) -> Result<Self, RhythmError> {
        Param::Balls.check(balls as f64)?;
        Param::Period.check(period_s)?;
        let beat = period_s / balls as f64;
        if beat == 0.0 {
            // the beat T/n must not vanish
            Param::Period.check_in(period_s, Range::above(balls as f64 * f64::MIN_POSITIVE))?;
        }
        Param::Beat.check(beat)?;
        Self::with_period(balls, beat, period_s, dwell_s)
    }

    /// Number of balls n.
    pub fn balls(&self) -> u32 {
        self.balls
    }

    /// Beat Δt = T/n, s.
    pub fn beat_s(&self) -> f64 {
        self.beat_s
    }

    /// Period T = n·Δt, s (as given to [`from_period`](Self::from_period)).
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// Dwell D, s.
    pub fn dwell_s(&self) -> f64 {
        self.dwell_s
    }

    /// The flight time the rhythm requires: T_f = T - D, s.
    pub fn required_flight_time_s(&self) -> f64 {
        self.period_s() - self.dwell_s
    }

    /// Release time of throw j: t = j·Δt = kT + mT/n, s (eq. 13).
    pub fn release_time_s(&self, throw: u64) -> f64 {
        throw as f64 * self.beat_s
    }

    /// Cycle k, slot m, hand and ball of throw j.
    pub fn throw_id(&self, throw: u64) -> ThrowId {
        let n = self.balls as u64;
        ThrowId {
            throw,
            cycle: throw / n,
            slot: (throw % n) as u32,
            hand: (throw % 2) as u8,
            ball: (throw % n) as u32,
        }
    }
}

/// The indices of one throw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ThrowId {
    /// Throw number j = k·n + m.
    pub throw: u64,
    /// Cycle k.
    pub cycle: u64,
    /// Slot m in the cycle, 0..n-1.
    pub slot: u32,
    /// Throwing hand, j mod 2 (0 at x = 0 throwing toward +x, 1 at x = R toward -x).
    pub hand: u8,
    /// Ball, j mod n.
    pub ball: u32,
}

/// One ball in flight at some time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallInFlight {
    /// Which throw it is.
    pub id: ThrowId,
    /// Shifted time since its release τ, s.
    pub tau_s: f64,
    /// Horizontal position, m (hand 0 at 0, hand 1 at the range).
    pub x_m: f64,
    /// Height above the release height, m.
    pub y_m: f64,
}

/// Most sample times of one [`Cascade::schedule`].
pub const MAX_SAMPLES: u64 = 10_000_000;
/// Most rows (samples × balls in flight) of one [`Cascade::schedule`], and most balls in
/// flight at one time in [`Cascade::balls_in_flight`].
pub const MAX_ROWS: u64 = 10_000_000;

/// One ball in flight at one sample time of a schedule.
///
/// (Fields in alphabetical order: the order of the JSON keys.)
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ScheduleRow {
    /// Ball.
    pub ball: u32,
    /// Cycle k.
    pub cycle: u64,
    /// Throwing hand.
    pub hand: u8,
    /// Slot m.
    pub slot: u32,
    /// Sample time, s.
    pub t_s: f64,
    /// Throw number j.
    pub throw: u64,
    /// Horizontal position, m.
    pub x_m: f64,
    /// Height above release, m.
    pub y_m: f64,
}

/// Every ball's position over time: the schedule of a [`Cascade`], its rows computed as
/// they are read ([`rows`](Self::rows), [`write_csv`](Self::write_csv), or serialized:
/// the header members, then `rows`, keys in alphabetical order), so that memory does not
/// grow with them.
#[derive(Clone, Debug)]
pub struct Schedule<M: FlightModel> {
    cascade: Cascade<M>,
    samples: u64,
    step_s: f64,
    /// The header: the members before the rows.
    pub header: ScheduleHeader,
}

/// What a schedule holds besides its rows.
///
/// (Fields in alphabetical order: the order of the JSON keys.)
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScheduleHeader {
    /// Number of balls.
    pub balls: u32,
    /// Beat, s.
    pub beat_s: f64,
    /// Dwell, s.
    pub dwell_s: f64,
    /// The reference flight's time, s.
    pub flight_time_s: f64,
    /// The flight model's name.
    pub model: &'static str,
    /// Period, s (as given).
    pub period_s: f64,
    /// The reference flight's range, m.
    pub range_m: f64,
}

impl<M: FlightModel> Schedule<M> {
    /// Number of sample times.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The rows: every ball in flight at each sample time, in time order, each ball in
    /// throw order (computed as they are read).
    pub fn rows(&self) -> impl Iterator<Item = Result<ScheduleRow, RhythmError>> + '_ {
        (0..self.samples).flat_map(move |i| {
            let t = i as f64 * self.step_s;
            let balls = match self.cascade.balls_in_flight(t) {
                Ok(b) => b.into_iter().map(Ok).collect::<Vec<_>>(),
                Err(e) => vec![Err(e)],
            };
            balls.into_iter().map(move |b| {
                b.map(|b| ScheduleRow {
                    t_s: t,
                    throw: b.id.throw,
                    cycle: b.id.cycle,
                    slot: b.id.slot,
                    hand: b.id.hand,
                    ball: b.id.ball,
                    x_m: b.x_m,
                    y_m: b.y_m,
                })
            })
        })
    }

    /// The rows as CSV (`t_s,throw,cycle,slot,hand,ball,x_m,y_m`, shortest round-trip
    /// numbers), written as they are computed. A model failure ends it with an error of
    /// kind `Other` carrying the [`RhythmError`].
    pub fn write_csv(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        writeln!(w, "t_s,throw,cycle,slot,hand,ball,x_m,y_m")?;
        let (mut rt, mut rx, mut ry) = (ryu::Buffer::new(), ryu::Buffer::new(), ryu::Buffer::new());
        for r in self.rows() {
            let r = r.map_err(std::io::Error::other)?;
            writeln!(
                w,
                "{},{},{},{},{},{},{},{}",
                rt.format(r.t_s),
                r.throw,
                r.cycle,
                r.slot,
                r.hand,
                r.ball,
                rx.format(r.x_m),
                ry.format(r.y_m)
            )?;
        }
        Ok(())
    }
}

impl<M: FlightModel> Serialize for Schedule<M> {
    /// The header's members and `rows` (streamed), keys in alphabetical order.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let h = &self.header;
        let mut m = s.serialize_map(Some(8))?;
        m.serialize_entry("balls", &h.balls)?;
        m.serialize_entry("beat_s", &h.beat_s)?;
        m.serialize_entry("dwell_s", &h.dwell_s)?;
        m.serialize_entry("flight_time_s", &h.flight_time_s)?;
        m.serialize_entry("model", &h.model)?;
        m.serialize_entry("period_s", &h.period_s)?;
        m.serialize_entry("range_m", &h.range_m)?;
        m.serialize_entry("rows", &Rows(self))?;
        m.end()
    }
}

/// The rows of a schedule as a streamed sequence.
struct Rows<'a, M: FlightModel>(&'a Schedule<M>);

impl<M: FlightModel> Serialize for Rows<'_, M> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::{Error, SerializeSeq};
        let mut seq = s.serialize_seq(None)?;
        for r in self.0.rows() {
            seq.serialize_element(&r.map_err(S::Error::custom)?)?;
        }
        seq.end()
    }
}

/// A rhythm flown with one launch and one flight model: the paper's n-ball cascade.
#[derive(Clone, Copy, Debug)]
pub struct Cascade<M: FlightModel> {
    rhythm: Rhythm,
    model: M,
    launch: Launch,
    flight: Flight,
}

impl<M: FlightModel> Cascade<M> {
    /// Flies the reference trajectory once.
    pub fn new(rhythm: Rhythm, model: M, launch: Launch) -> Result<Self, RhythmError> {
        let flight = model.flight(&launch)?;
        Ok(Self {
            rhythm,
            model,
            launch,
            flight,
        })
    }

    /// The rhythm.
    pub fn rhythm(&self) -> &Rhythm {
        &self.rhythm
    }

    /// The reference flight.
    pub fn flight(&self) -> &Flight {
        &self.flight
    }

    /// The launch.
    pub fn launch(&self) -> &Launch {
        &self.launch
    }

    /// The flight model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Flight time minus the required one (T - D), s: zero when synchronized.
    pub fn timing_mismatch_s(&self) -> f64 {
        self.flight.flight_time_s - self.rhythm.required_flight_time_s()
    }

    /// The position of every ball in flight, sampled every `step_s` > 0 over `cycles`
    /// (in (0, 1e6]) rhythm cycles from t = 0: at most [`MAX_SAMPLES`] sample times and
    /// [`MAX_ROWS`] rows (samples × the most balls in flight at once, counted before
    /// anything is computed). The rows are computed as they are read.
    ///
    /// ```
    /// use cascade::flight::{Ideal, Launch};
    /// use cascade::rhythm::{Cascade, Rhythm};
    /// let r = Rhythm::from_period(3, 0.9, 0.0).unwrap();
    /// let th = 70f64.to_radians();
    /// // u0 = g T / (2 sin θ) (eq. 8) flies exactly one period
    /// let c = Cascade::new(r, Ideal::new(9.81).unwrap(), Launch::new(9.81 * 0.9 / (2.0 * th.sin()), th).unwrap()).unwrap();
    /// let s = c.schedule(2.0, 0.1).unwrap();
    /// // once all are thrown, 3 balls are aloft: at t = 1.0 s and 1.1 s, throws 1, 2, 3
    /// let rows = s.rows().collect::<Result<Vec<_>, _>>().unwrap();
    /// assert_eq!(rows.iter().filter(|r| r.t_s > 0.95 && r.t_s < 1.15).count(), 6);
    /// ```
    pub fn schedule(&self, cycles: f64, step_s: f64) -> Result<Schedule<M>, RhythmError>
    where
        M: Clone,
    {
        let cycles = Param::Cycles.check(cycles)?;
        let step = Param::SampleStep.check(step_s)?;
        let t_end = cycles * self.rhythm.period_s();
        // anything not below the limit (inf, NaN) is refused before the cast
        let samples = (t_end / step).floor() + 1.0;
        if samples.is_nan() || samples > MAX_SAMPLES as f64 {
            return Err(RhythmError::TooManySamples { samples });
        }
        let in_flight = self.most_in_flight(t_end);
        let rows = samples * in_flight;
        if rows.is_nan() || rows > MAX_ROWS as f64 {
            return Err(RhythmError::TooManyRows { samples, in_flight });
        }
        Ok(Schedule {
            cascade: self.clone(),
            samples: samples as u64,
            step_s: step,
            header: ScheduleHeader {
                model: self.model.name(),
                balls: self.rhythm.balls,
                beat_s: self.rhythm.beat_s,
                period_s: self.rhythm.period_s(),
                dwell_s: self.rhythm.dwell_s,
                flight_time_s: self.flight.flight_time_s,
                range_m: self.flight.range_m,
            },
        })
    }

    /// The most throws in flight at one time up to `t_end`: those released in the last
    /// flight time, floor(T_f/Δt) + 1, and no more than were released by then.
    fn most_in_flight(&self, t_end: f64) -> f64 {
        let beat = self.rhythm.beat_s;
        let aloft = (self.flight.flight_time_s / beat).floor() + 1.0;
        let released = (t_end / beat).floor() + 1.0;
        aloft.min(released)
    }

    /// Every ball in flight at time t ≥ 0 (s), in throw order.
    pub fn balls_in_flight(&self, t_s: f64) -> Result<Vec<BallInFlight>, RhythmError> {
        Param::ShiftedTime.check(t_s)?;
        let beat = self.rhythm.beat_s;
        let tf = self.flight.flight_time_s;
        let (last, first) = ((t_s / beat).floor(), ((t_s - tf) / beat).ceil().max(0.0));
        // checked before the casts: the count (inf or NaN too) and the indices
        let count = last - first + 1.0;
        if count.is_nan() || count > MAX_ROWS as f64 || last >= 2f64.powi(63) {
            return Err(RhythmError::TooManyRows {
                samples: 1.0,
                in_flight: count,
            });
        }
        let (last, first) = (last as u64, first as u64);
        let mut out = Vec::new();
        for j in first..=last {
            let tau = t_s - self.rhythm.release_time_s(j);
            if !(0.0..=tf).contains(&tau) {
                continue;
            }
            let id = self.rhythm.throw_id(j);
            let s = self.model.state(&self.launch, tau)?;
            let x = if id.hand == 0 {
                s.x_m
            } else {
                self.flight.range_m - s.x_m
            };
            out.push(BallInFlight {
                id,
                tau_s: tau,
                x_m: x,
                y_m: s.y_m,
            });
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::Ideal;

    #[test]
    fn indices_follow_eq_13() {
        let r = Rhythm::from_period(3, 0.6, 0.0).unwrap();
        assert!((r.beat_s() - 0.2).abs() < 1e-16);
        let id = r.throw_id(7); // k = 2, m = 1
        assert_eq!((id.cycle, id.slot, id.hand, id.ball), (2, 1, 1, 1));
        // t_{2,1} = 2T + T/3 = 1.4 s
        assert!((r.release_time_s(7) - 1.4).abs() < 1e-15);
    }

    #[test]
    fn rejects_bad_rhythms() {
        assert!(Rhythm::from_period(0, 0.6, 0.0).is_err());
        assert!(Rhythm::from_period(3, -0.6, 0.0).is_err());
        let e = Rhythm::from_period(3, 0.6, 0.6).unwrap_err();
        assert!(
            e.to_string().starts_with("dwell must be in [0, 0.6) s"),
            "{e}"
        );
    }

    /// A synchronized 3-ball cascade (u0 from eq. 8): three balls are in flight at every
    /// instant but the release instants, and each lands in the other hand.
    #[test]
    fn synchronized_cascade_has_n_balls_aloft() {
        let g = 9.80665;
        let r = Rhythm::from_period(3, 0.9, 0.0).unwrap();
        let th = 70f64.to_radians();
        let launch = Launch::new(g * 0.9 / (2.0 * th.sin()), th).unwrap();
        let c = Cascade::new(r, Ideal::new(g).unwrap(), launch).unwrap();
        let balls = c.balls_in_flight(1.05).unwrap();
        assert_eq!(balls.len(), 3);
        // throws 1, 2, 3 are aloft (τ = 0.75, 0.45, 0.15 s); throw 3 is ball 0 again
        let ids: Vec<u32> = balls.iter().map(|b| b.id.ball).collect();
        assert_eq!(ids, vec![1, 2, 0]);
        // hand-1 throws start at x = R and move toward 0
        let b = balls.iter().find(|b| b.id.hand == 1).unwrap();
        assert!(b.x_m < c.flight().range_m && b.x_m > 0.0);
    }
}
