//! A siteswap juggled for real: timing with dwell, two hands in space, the launch of
//! every throw (ideal and drag-corrected), every ball's path, and collisions.
//!
//! Timing (Shannon's juggling theorem). With beat b, dwell D (time a ball rests in a
//! hand) and vacant time V (a hand empty), two hands each throw every 2 beats, so
//! D + V = 2b, and a throw of value s flies F = s·b - D. For a uniform pattern of N balls
//! (every throw = N) with H = 2 hands the theorem (F + D)·H = (V + D)·N holds:
//! (N b)·2 = (2b)·N. The dwell ratio r = D/(D + V) gives D = 2 r b (Juggling Lab's
//! default dwell of 1.3 beats is r = 0.65; measured ratios lie between about 0.5 and 0.8).
//!
//! Space. Hand 0 throws from x = -w/2 and hand 1 from x = +w/2 (w, the hand separation,
//! default 0.3 m); each catches `catch_offset` (default 0.1 m) further out, as in a real
//! cascade: throws are made inside, catches outside. Every throw is launched from its
//! hand's throw point at release height (y = 0) and must arrive at the catching hand's
//! catch point, at the same height, after its flight time F: the launch is designed for
//! that (time and distance), with the chosen flight model (`crate::design`). In the hand
//! the ball moves from the catch point to the throw point along a smooth scoop below
//! release height.
//!
//! Every input is validated once, where it is made: [`Timing::new`] and
//! [`Hands::builder`] return [`ParamError`]s naming the parameter, and [`Juggle::new`]
//! takes a [`ValidSiteswap`], so an invalid pattern cannot reach the physics. The flight
//! model is any [`FlightModel`] (the run-time [`Model`] by default).
//!
//! ```
//! use cascade::flight::Ideal;
//! use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
//! use cascade::pattern::siteswap::ValidSiteswap;
//! // dwell D = 2·r·b = 2·0.5·0.25 s = 0.25 s
//! let timing = Timing::new(0.25, Dwell::Ratio(0.5)).unwrap();
//! assert_eq!(timing.dwell_s(), 0.25);
//! // throw points at x = ∓0.2 m, catches 0.1 m further out (the default offset)
//! let hands = Hands::builder().separation_m(0.4).build().unwrap();
//! let model = Ideal::new(9.81).unwrap();
//! let juggle = Juggle::new(ValidSiteswap::parse("3").unwrap(), timing, hands, model).unwrap();
//! // a 3 flies 3·0.25 - 0.25 = 0.5 s, from hand 0's throw point (-0.2 m) to hand 1's
//! // catch point (+0.3 m); without drag v0x = 0.5 m / 0.5 s and v0y = g·T/2
//! let plan = &juggle.plans()[0];
//! assert_eq!((plan.hand, plan.catch_hand), (0, 1));
//! assert!((plan.flight_time_s - 0.5).abs() < 1e-15);
//! assert!((plan.distance_m - 0.5).abs() < 1e-15);
//! let launch = juggle.launch_of(plan).unwrap();
//! assert!((launch.vx_m_s() - 1.0).abs() < 1e-12 && (launch.vy_m_s() - 9.81 / 4.0).abs() < 1e-12);
//! // bad values are parameter errors
//! assert!(Timing::new(0.25, Dwell::Ratio(1.0)).is_err());
//! assert!(Hands::builder().catch_offset_m(-0.1).build().is_err());
//! ```

use super::siteswap::ValidSiteswap;
use crate::design::{launch_for_time_and_distance, DesignError};
use crate::flight::{FlightModel, Ideal, Launch, Model};
use crate::param::{Param, ParamError, Range, PATTERN_BEAT, PATTERN_MIN_FLIGHT_S};
use serde::Serialize;
use std::io::Write;
use thiserror::Error;

/// Why a pattern cannot be juggled with these parameters.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum JuggleError {
    /// A parameter is out of range.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// No launch reaches a throw's catch point (or the model cannot fly it).
    #[error("throw {value} from hand {hand}: {source}")]
    Design {
        /// Throw value.
        value: u32,
        /// Throwing hand.
        hand: u8,
        /// The design failure.
        source: DesignError,
    },
    /// A flight model gave a launch or flight that is not finite.
    #[error("throw {value} from hand {hand}: the {model} model gives no finite launch for a flight of {flight_time_s} s over {distance_m} m")]
    NotFinite {
        /// Throw value.
        value: u32,
        /// Throwing hand.
        hand: u8,
        /// The model's name.
        model: &'static str,
        /// Flight time, s.
        flight_time_s: f64,
        /// Distance, m.
        distance_m: f64,
    },
    /// A report's periods and sample step ask for more than
    /// [`MAX_SAMPLES`](super::report::MAX_SAMPLES) samples (times × balls).
    #[error("{periods} periods sampled every {sample_step_s} s make more than 10 000 000 ball positions")]
    TooManySamples {
        /// Hand periods asked for.
        periods: f64,
        /// Sample step, s.
        sample_step_s: f64,
    },
}

/// Dwell given as a time or as a ratio of the hand's cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dwell {
    /// Seconds, in [0, 2·beat).
    Seconds(f64),
    /// r = D/(D + V), in [0, 1).
    Ratio(f64),
}

/// Beat and dwell, validated: b in [`PATTERN_BEAT`], 0 ≤ D < 2b.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Timing {
    beat_s: f64,
    dwell_s: f64,
    vacant_s: f64,
    dwell_ratio: f64,
    /// Whether the dwell was given as a ratio (errors name what was given).
    #[serde(skip)]
    ratio_given: bool,
}

impl Timing {
    /// Beat b in [`PATTERN_BEAT`] ([`Param::Beat`]) and a dwell: seconds in [0, 2b)
    /// ([`Param::Dwell`]) or a ratio in [0, 1) ([`Param::DwellRatio`]).
    pub fn new(beat_s: f64, dwell: Dwell) -> Result<Self, ParamError> {
        let beat_s = Param::Beat.check_in(beat_s, PATTERN_BEAT)?;
        let cycle = 2.0 * beat_s;
        let dwell_s = match dwell {
            Dwell::Seconds(d) => {
                Param::Dwell.check_in(d, Range::new(0.0, true, cycle, false).because("2 beats"))?
            }
            Dwell::Ratio(r) => 2.0 * Param::DwellRatio.check(r)? * beat_s,
        };
        Ok(Self {
            beat_s,
            dwell_s,
            vacant_s: cycle - dwell_s,
            dwell_ratio: dwell_s / cycle,
            ratio_given: matches!(dwell, Dwell::Ratio(_)),
        })
    }

    /// Whether a throw of `value` ≥ 1 beats flies at least [`PATTERN_MIN_FLIGHT_S`];
    /// if not, the dwell (or dwell ratio, as it was given) is out of the range that lets
    /// it: D ≤ value·b - F_min.
    pub fn check_flies(&self, value: u32) -> Result<(), ParamError> {
        if self.flight_time_s(value) >= PATTERN_MIN_FLIGHT_S {
            return Ok(());
        }
        let max_s = (value as f64 * self.beat_s - PATTERN_MIN_FLIGHT_S).max(0.0);
        let because = "so that the lowest throw flies at least 1 ms";
        Err(if self.ratio_given {
            ParamError {
                parameter: Param::DwellRatio,
                value: self.dwell_ratio,
                range: Range::new(0.0, true, max_s / (2.0 * self.beat_s), true).because(because),
            }
        } else {
            ParamError {
                parameter: Param::Dwell,
                value: self.dwell_s,
                range: Range::new(0.0, true, max_s, true).because(because),
            }
        })
    }

    /// Beat b, s: the time between successive throws.
    pub fn beat_s(&self) -> f64 {
        self.beat_s
    }

    /// Dwell D, s: the time a ball rests in a hand.
    pub fn dwell_s(&self) -> f64 {
        self.dwell_s
    }

    /// Vacant time V = 2b - D, s: the time a hand is empty.
    pub fn vacant_s(&self) -> f64 {
        self.vacant_s
    }

    /// Dwell ratio r = D/(D + V).
    pub fn dwell_ratio(&self) -> f64 {
        self.dwell_ratio
    }

    /// Flight time of a throw of `value` beats: value·b - D, s.
    pub fn flight_time_s(&self, value: u32) -> f64 {
        value as f64 * self.beat_s - self.dwell_s
    }

    /// Both sides of Shannon's theorem (F + D)·H and (V + D)·N for a uniform pattern of
    /// `balls` balls and two hands.
    pub fn shannon(&self, balls: u32) -> (f64, f64) {
        let f = self.flight_time_s(balls);
        (
            (f + self.dwell_s) * 2.0,
            (self.vacant_s + self.dwell_s) * balls as f64,
        )
    }
}

/// Where the hands are; made by [`Hands::builder`] (or [`Hands::default`]), so every
/// length is finite and ≥ 0. Fields are in alphabetical order, the order of the JSON keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Hands {
    catch_offset_m: f64,
    scoop_depth_m: f64,
    separation_m: f64,
}

impl Default for Hands {
    /// Throw points 0.3 m apart, catches 0.1 m further out, a 0.05 m scoop.
    fn default() -> Self {
        Self {
            separation_m: Self::DEFAULT_SEPARATION_M,
            catch_offset_m: Self::DEFAULT_CATCH_OFFSET_M,
            scoop_depth_m: Self::DEFAULT_SCOOP_DEPTH_M,
        }
    }
}

impl Hands {
    /// Default distance between the two throw points, m.
    pub const DEFAULT_SEPARATION_M: f64 = 0.3;
    /// Default distance of each catch point outside its throw point, m.
    pub const DEFAULT_CATCH_OFFSET_M: f64 = 0.1;
    /// Default depth of the scoop, m.
    pub const DEFAULT_SCOOP_DEPTH_M: f64 = 0.05;

    /// A builder starting from the defaults ([`Hands::DEFAULT_SEPARATION_M`],
    /// [`Hands::DEFAULT_CATCH_OFFSET_M`], [`Hands::DEFAULT_SCOOP_DEPTH_M`]).
    pub fn builder() -> HandsBuilder {
        HandsBuilder::default()
    }

    /// Distance between the two throw points, m.
    pub fn separation_m(&self) -> f64 {
        self.separation_m
    }

    /// How far outside its throw point each hand catches, m.
    pub fn catch_offset_m(&self) -> f64 {
        self.catch_offset_m
    }

    /// Depth of the scoop the hand carries a ball through, m.
    pub fn scoop_depth_m(&self) -> f64 {
        self.scoop_depth_m
    }

    /// Throw point of a hand, m.
    pub fn throw_x(&self, hand: u8) -> f64 {
        if hand == 0 {
            -0.5 * self.separation_m
        } else {
            0.5 * self.separation_m
        }
    }

    /// Catch point of a hand, m.
    pub fn catch_x(&self, hand: u8) -> f64 {
        if hand == 0 {
            -0.5 * self.separation_m - self.catch_offset_m
        } else {
            0.5 * self.separation_m + self.catch_offset_m
        }
    }
}

/// Builds [`Hands`]; values are checked by [`HandsBuilder::build`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[must_use]
pub struct HandsBuilder {
    separation_m: f64,
    catch_offset_m: f64,
    scoop_depth_m: f64,
}

impl Default for HandsBuilder {
    fn default() -> Self {
        let h = Hands::default();
        Self {
            separation_m: h.separation_m,
            catch_offset_m: h.catch_offset_m,
            scoop_depth_m: h.scoop_depth_m,
        }
    }
}

impl HandsBuilder {
    /// Distance between the two throw points, m (≥ 0; default 0.3).
    pub fn separation_m(mut self, m: f64) -> Self {
        self.separation_m = m;
        self
    }

    /// How far outside its throw point each hand catches, m (≥ 0; default 0.1).
    pub fn catch_offset_m(mut self, m: f64) -> Self {
        self.catch_offset_m = m;
        self
    }

    /// Depth of the scoop the hand carries a ball through, m (≥ 0; default 0.05).
    pub fn scoop_depth_m(mut self, m: f64) -> Self {
        self.scoop_depth_m = m;
        self
    }

    /// The hands, or the first value out of range ([`Param::HandSeparation`],
    /// [`Param::CatchOffset`], [`Param::ScoopDepth`]).
    pub fn build(self) -> Result<Hands, ParamError> {
        Ok(Hands {
            separation_m: Param::HandSeparation.check(self.separation_m)?,
            catch_offset_m: Param::CatchOffset.check(self.catch_offset_m)?,
            scoop_depth_m: Param::ScoopDepth.check(self.scoop_depth_m)?,
        })
    }
}

/// The launch of one throw of the pattern. Fields are in alphabetical order, the order
/// of the JSON keys.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThrowPlan {
    /// Angle correction for drag, degrees.
    pub angle_correction_deg: f64,
    /// Launch angle above the horizontal, degrees.
    pub angle_deg: f64,
    /// Apex height above release, m.
    pub apex_height_m: f64,
    /// Beat of the throw within the hand period.
    pub beat: u64,
    /// Catching hand.
    pub catch_hand: u8,
    /// Horizontal distance from throw point to catch point (signed: + toward +x), m.
    pub distance_m: f64,
    /// Flight time F = value·b - D, s.
    pub flight_time_s: f64,
    /// Throwing hand.
    pub hand: u8,
    /// Launch angle without drag, degrees.
    pub ideal_angle_deg: f64,
    /// Launch speed without drag, m/s.
    pub ideal_speed_m_s: f64,
    /// The throw as written ("5", "4x", …).
    pub label: String,
    /// Relative residual of the re-flown targets.
    pub residual: f64,
    /// Speed correction for drag, percent.
    pub speed_correction_percent: f64,
    /// Launch speed with the model, m/s.
    pub speed_m_s: f64,
    /// Its value in beats.
    pub value: u32,
    #[serde(skip)]
    launch: Option<Launch>,
}

/// A valid pattern ready to fly with the flight model `M`: its throws' launches.
#[derive(Clone, Debug)]
pub struct Juggle<M: FlightModel = Model> {
    siteswap: ValidSiteswap,
    timing: Timing,
    hands: Hands,
    model: M,
    plans: Vec<ThrowPlan>,
}

impl<M: FlightModel> Juggle<M> {
    /// Plans every throw: its flight time from the timing, and the launch (with `model`,
    /// and without drag for comparison) from its hand's throw point to the catching
    /// hand's catch point. Fails when a throw is not longer than the dwell, or no launch
    /// reaches a catch point.
    pub fn new(
        siteswap: ValidSiteswap,
        timing: Timing,
        hands: Hands,
        model: M,
    ) -> Result<Self, JuggleError> {
        let g = Param::Gravity.check(model.gravity_m_s2())?;
        let ideal = Ideal::new(g).map_err(|e| JuggleError::Design {
            value: 0,
            hand: 0,
            source: e.into(),
        })?;
        let placed = siteswap.placed_throws();
        // the lowest throw bounds the dwell (every flight at least PATTERN_MIN_FLIGHT_S)
        if let Some(v) = placed.iter().map(|p| p.value).filter(|&v| v > 0).min() {
            timing.check_flies(v)?;
        }
        let mut plans = Vec::with_capacity(placed.len());
        let mut designed = std::collections::HashMap::new();
        for p in placed {
            if p.value == 0 {
                plans.push(ThrowPlan {
                    angle_correction_deg: 0.0,
                    angle_deg: 0.0,
                    apex_height_m: 0.0,
                    beat: p.beat,
                    catch_hand: p.hand,
                    distance_m: 0.0,
                    flight_time_s: 0.0,
                    hand: p.hand,
                    ideal_angle_deg: 0.0,
                    ideal_speed_m_s: 0.0,
                    label: "0".into(),
                    residual: 0.0,
                    speed_correction_percent: 0.0,
                    speed_m_s: 0.0,
                    value: 0,
                    launch: None,
                });
                continue;
            }
            let f = timing.flight_time_s(p.value);
            let dx = hands.catch_x(p.land_hand) - hands.throw_x(p.hand);
            let err = |e| JuggleError::Design {
                value: p.value,
                hand: p.hand,
                source: e,
            };
            // a launch depends only on the value and the distance (at most 36 · 2 of
            // them), so each is designed once however long the pattern
            let key = (p.value, dx.abs().to_bits());
            let (d, di) = match designed.get(&key) {
                Some(&pair) => pair,
                None => {
                    let d = launch_for_time_and_distance(&model, f, dx.abs()).map_err(err)?;
                    let di = launch_for_time_and_distance(&ideal, f, dx.abs()).map_err(err)?;
                    designed.insert(key, (d, di));
                    (d, di)
                }
            };
            plans.push(ThrowPlan {
                angle_correction_deg: d.launch.angle_deg() - di.launch.angle_deg(),
                angle_deg: d.launch.angle_deg(),
                apex_height_m: d.flight.apex_height_m,
                beat: p.beat,
                catch_hand: p.land_hand,
                distance_m: dx,
                flight_time_s: f,
                hand: p.hand,
                ideal_angle_deg: di.launch.angle_deg(),
                ideal_speed_m_s: di.launch.speed_m_s(),
                label: siteswap.label(p),
                residual: d.residual,
                speed_correction_percent: 100.0
                    * (d.launch.speed_m_s() / di.launch.speed_m_s() - 1.0),
                speed_m_s: d.launch.speed_m_s(),
                value: p.value,
                launch: Some(d.launch),
            });
            let plan = &plans[plans.len() - 1];
            let finite = [
                plan.angle_deg,
                plan.apex_height_m,
                plan.ideal_angle_deg,
                plan.ideal_speed_m_s,
                plan.residual,
                plan.speed_correction_percent,
                plan.speed_m_s,
                plan.angle_correction_deg,
            ]
            .iter()
            .all(|x| x.is_finite());
            if !finite {
                return Err(JuggleError::NotFinite {
                    value: p.value,
                    hand: p.hand,
                    model: model.name(),
                    flight_time_s: f,
                    distance_m: dx.abs(),
                });
            }
        }
        Ok(Self {
            siteswap,
            timing,
            hands,
            model,
            plans,
        })
    }

    /// The pattern.
    pub fn siteswap(&self) -> &ValidSiteswap {
        &self.siteswap
    }

    /// The timing.
    pub fn timing(&self) -> &Timing {
        &self.timing
    }

    /// The hands.
    pub fn hands(&self) -> &Hands {
        &self.hands
    }

    /// Number of balls.
    pub fn balls(&self) -> u32 {
        self.siteswap.balls()
    }

    /// The flight model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// One plan per throw of the hand period (an odd asynchronous period is listed twice,
    /// once from each hand).
    pub fn plans(&self) -> &[ThrowPlan] {
        &self.plans
    }

    /// The launch of a planned throw (None for a 0).
    pub fn launch_of(&self, plan: &ThrowPlan) -> Option<Launch> {
        plan.launch
    }

    /// Flies every ball from t = 0 for `duration_s` (> 0, [`Param::Duration`]), sampling
    /// every `dt_s` (> 0, [`Param::SampleStep`]).
    pub fn simulate(&self, duration_s: f64, dt_s: f64) -> Result<Simulation, JuggleError> {
        let duration_s = Param::Duration.check(duration_s)?;
        let dt_s = Param::SampleStep.check(dt_s)?;
        let segments = self.segments(duration_s)?;
        Ok(Simulation {
            segments,
            duration_s,
            dt_s,
            balls: self.balls(),
        })
    }

    /// Every ball's flights and holds overlapping [0, duration].
    fn segments(&self, duration_s: f64) -> Result<Vec<Segment>, JuggleError> {
        let b = self.timing.beat_s;
        let hp = self.siteswap.hand_period();
        let placed = self.siteswap.placed_throws();
        let max_v = placed.iter().map(|p| p.value as u64).max().unwrap_or(0);
        // start early enough that every ball aloft or in hand at t = 0 exists
        let reps_before = max_v.div_ceil(hp) + 1;
        let reps_after = ((duration_s / b).ceil() as u64).div_ceil(hp) + 1;
        let first_beat = -((reps_before * hp) as i64);
        let mut queues: std::collections::HashMap<(i64, u8), std::collections::VecDeque<u32>> =
            std::collections::HashMap::new();
        let mut next_ball = 0u32;
        let mut segs = Vec::new();
        // flight table per plan: samples for Hermite interpolation, one per distinct
        // launch (plans of the same value and distance share it)
        let mut made: std::collections::HashMap<(u32, u64), std::sync::Arc<FlightTable>> =
            std::collections::HashMap::new();
        let mut tables: Vec<Option<std::sync::Arc<FlightTable>>> =
            Vec::with_capacity(self.plans.len());
        for p in &self.plans {
            let Some(l) = p.launch else {
                tables.push(None);
                continue;
            };
            let key = (p.value, p.distance_m.abs().to_bits());
            let table = match made.get(&key) {
                Some(t) => t.clone(),
                None => {
                    let t = FlightTable::new(&self.model, &l, p.flight_time_s).map_err(|e| {
                        JuggleError::Design {
                            value: p.value,
                            hand: p.hand,
                            source: e.into(),
                        }
                    })?;
                    let t = std::sync::Arc::new(t);
                    made.insert(key, t.clone());
                    t
                }
            };
            tables.push(Some(table));
        }
        for rep in 0..(reps_before + reps_after) {
            let base = first_beat + (rep * hp) as i64;
            for (i, p) in placed.iter().enumerate() {
                let Some(table) = (p.value != 0).then(|| tables[i].clone()).flatten() else {
                    continue;
                };
                let beat = base + p.beat as i64;
                let t_throw = beat as f64 * b;
                if t_throw > duration_s {
                    continue;
                }
                let q = queues.entry((beat, p.hand)).or_default();
                let ball = match q.pop_front() {
                    Some(x) => x,
                    None => {
                        next_ball += 1;
                        next_ball - 1
                    }
                };
                let plan = &self.plans[i];
                let t_catch = t_throw + plan.flight_time_s;
                segs.push(Segment {
                    ball,
                    start_s: t_throw,
                    end_s: t_catch,
                    kind: SegmentKind::Flight {
                        x0: self.hands.throw_x(p.hand),
                        dir: plan.distance_m.signum(),
                        table,
                    },
                });
                // caught at t_catch, held until the throw from the landing slot
                let land_beat = beat + p.value as i64;
                let t_next = land_beat as f64 * b;
                if t_next > t_catch {
                    segs.push(Segment {
                        ball,
                        start_s: t_catch,
                        end_s: t_next,
                        kind: SegmentKind::Hold {
                            from_x: self.hands.catch_x(p.land_hand),
                            to_x: self.hands.throw_x(p.land_hand),
                            depth: self.hands.scoop_depth_m,
                        },
                    });
                }
                queues
                    .entry((land_beat, p.land_hand))
                    .or_default()
                    .push_back(ball);
            }
        }
        segs.retain(|s| s.end_s >= 0.0 && s.start_s <= duration_s);
        Ok(segs)
    }
}

/// A flight sampled finely for cubic Hermite interpolation (positions and velocities
/// from the model, accurate to the model's own accuracy over the flight).
#[derive(Clone, Debug)]
struct FlightTable {
    dt: f64,
    states: Vec<[f64; 4]>,
}

impl FlightTable {
    const N: usize = 256;

    fn new<M: FlightModel + ?Sized>(
        model: &M,
        launch: &Launch,
        flight_time_s: f64,
    ) -> Result<Self, crate::flight::FlightError> {
        let dt = flight_time_s / Self::N as f64;
        let states = (0..=Self::N)
            .map(|i| {
                model
                    .state(launch, i as f64 * dt)
                    .map(|s| [s.x_m, s.y_m, s.vx_m_s, s.vy_m_s])
            })
            .collect::<Result<_, _>>()?;
        Ok(Self { dt, states })
    }

    fn at(&self, tau: f64) -> (f64, f64) {
        let u = (tau / self.dt).clamp(0.0, Self::N as f64);
        let i = (u.floor() as usize).min(Self::N - 1);
        let s = u - i as f64;
        let (a, b) = (&self.states[i], &self.states[i + 1]);
        let h = self.dt;
        let herm = |p0: f64, v0: f64, p1: f64, v1: f64| {
            let (s2, s3) = (s * s, s * s * s);
            (2.0 * s3 - 3.0 * s2 + 1.0) * p0
                + (s3 - 2.0 * s2 + s) * h * v0
                + (-2.0 * s3 + 3.0 * s2) * p1
                + (s3 - s2) * h * v1
        };
        (herm(a[0], a[2], b[0], b[2]), herm(a[1], a[3], b[1], b[3]))
    }
}

#[derive(Clone, Debug)]
enum SegmentKind {
    Flight {
        x0: f64,
        dir: f64,
        table: std::sync::Arc<FlightTable>,
    },
    Hold {
        from_x: f64,
        to_x: f64,
        depth: f64,
    },
}

#[derive(Clone, Debug)]
struct Segment {
    ball: u32,
    start_s: f64,
    end_s: f64,
    kind: SegmentKind,
}

impl Segment {
    fn position(&self, t: f64) -> (f64, f64) {
        match &self.kind {
            SegmentKind::Flight { x0, dir, table, .. } => {
                let (x, y) = table.at(t - self.start_s);
                (x0 + dir * x, y)
            }
            SegmentKind::Hold {
                from_x,
                to_x,
                depth,
            } => {
                let u = ((t - self.start_s) / (self.end_s - self.start_s)).clamp(0.0, 1.0);
                let smooth = u * u * (3.0 - 2.0 * u);
                (
                    from_x + (to_x - from_x) * smooth,
                    -depth * (std::f64::consts::PI * u).sin(),
                )
            }
        }
    }
}

/// One sample of one ball.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BallSample {
    /// Time, s.
    pub t_s: f64,
    /// Ball number.
    pub ball: u32,
    /// Horizontal position, m.
    pub x_m: f64,
    /// Height above release, m.
    pub y_m: f64,
    /// In flight (else in a hand).
    pub in_flight: bool,
}

/// The closest approach of two balls in flight. Fields are in alphabetical order, the
/// order of the JSON keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Approach {
    /// The two balls.
    pub balls: [u32; 2],
    /// Centre-to-centre distance, m.
    pub distance_m: f64,
    /// When, s.
    pub t_s: f64,
    /// Midpoint between them, m.
    pub x_m: f64,
    /// Midpoint height, m.
    pub y_m: f64,
}

/// Every ball's path over a time window.
#[derive(Clone, Debug)]
pub struct Simulation {
    segments: Vec<Segment>,
    duration_s: f64,
    dt_s: f64,
    balls: u32,
}

impl Simulation {
    /// Samples of every ball at t = 0, dt, 2dt, … ≤ duration, in time then ball order.
    pub fn samples(&self) -> Vec<BallSample> {
        let mut out = Vec::new();
        let _ = self.sweep(|here| {
            out.extend_from_slice(here);
            Ok::<(), std::convert::Infallible>(())
        });
        out
    }

    /// t = 0, dt, 2dt, … ≤ duration.
    fn sample_times(&self) -> impl Iterator<Item = f64> + '_ {
        let n = (self.duration_s / self.dt_s).floor() as u64;
        (0..=n).map(|i| i as f64 * self.dt_s)
    }

    /// Calls `f` with every ball's sample at each sample time in turn, in ball order
    /// (where two segments of a ball hold t, the one made first). One sweep over the
    /// segments sorted by start: a time costs the segments alive then, not all of them.
    fn sweep<E>(&self, mut f: impl FnMut(&[BallSample]) -> Result<(), E>) -> Result<(), E> {
        let segs = &self.segments;
        let mut order: Vec<usize> = (0..segs.len()).collect();
        order.sort_by(|&a, &b| segs[a].start_s.total_cmp(&segs[b].start_s));
        let (mut next, mut alive, mut here) = (0, Vec::new(), Vec::new());
        for t in self.sample_times() {
            while next < order.len() && segs[order[next]].start_s <= t {
                alive.push(order[next]);
                next += 1;
            }
            alive.retain(|&i| t < segs[i].end_s);
            alive.sort_unstable();
            here.clear();
            here.extend(alive.iter().map(|&i| {
                let s = &segs[i];
                let (x, y) = s.position(t);
                BallSample {
                    t_s: t,
                    ball: s.ball,
                    x_m: x,
                    y_m: y,
                    in_flight: matches!(s.kind, SegmentKind::Flight { .. }),
                }
            }));
            here.sort_by_key(|s: &BallSample| s.ball);
            here.dedup_by_key(|s| s.ball);
            f(&here)?;
        }
        Ok(())
    }

    /// Writes the samples as CSV: a header `t_s,ball,x_m,y_m,state`, then one row per
    /// sample in time then ball order, numbers in their shortest round-trip form (ryu),
    /// state `in_flight` or `in_hand`. Streams: memory does not grow with the duration.
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        let (mut bt, mut bx, mut by) = (ryu::Buffer::new(), ryu::Buffer::new(), ryu::Buffer::new());
        writeln!(w, "t_s,ball,x_m,y_m,state")?;
        self.sweep(|here| {
            for s in here {
                writeln!(
                    w,
                    "{},{},{},{},{}",
                    bt.format(s.t_s),
                    s.ball,
                    bx.format(s.x_m),
                    by.format(s.y_m),
                    if s.in_flight { "in_flight" } else { "in_hand" }
                )?;
            }
            Ok(())
        })
    }

    /// Number of balls.
    pub fn balls(&self) -> u32 {
        self.balls
    }

    /// The closest approach between two balls both in flight, found on a grid of
    /// 1/200 of the shorter flight and refined by golden-section search; None when no two
    /// balls are ever aloft together.
    pub fn closest_approach(&self) -> Option<Approach> {
        let flights: Vec<&Segment> = self
            .segments
            .iter()
            .filter(|s| matches!(s.kind, SegmentKind::Flight { .. }))
            .collect();
        // flights are made in time order; sorted by start (stably, so ties keep that
        // order), a flight meets only the ones that start before it ends: the scan
        // costs the flights times the balls aloft together, not the flights squared
        let mut flights = flights;
        flights.sort_by(|a, b| a.start_s.total_cmp(&b.start_s));
        let mut best: Option<Approach> = None;
        for (i, a) in flights.iter().enumerate() {
            for b in &flights[i + 1..] {
                if b.start_s >= a.end_s.min(self.duration_s) {
                    break;
                }
                if a.ball == b.ball {
                    continue;
                }
                let (lo, hi) = (
                    a.start_s.max(b.start_s).max(0.0),
                    a.end_s.min(b.end_s).min(self.duration_s),
                );
                if hi <= lo {
                    continue;
                }
                // the search compares squared distances (no square root); the distance
                // itself is taken once, at the end
                let dist2 = |t: f64| {
                    let (p, q) = (a.position(t), b.position(t));
                    let (dx, dy) = (p.0 - q.0, p.1 - q.1);
                    dx * dx + dy * dy
                };
                let n = 200usize;
                let h = (hi - lo) / n as f64;
                let (mut tm, mut dm) = (lo, dist2(lo));
                for k in 1..=n {
                    let t = lo + k as f64 * h;
                    let d = dist2(t);
                    if d < dm {
                        dm = d;
                        tm = t;
                    }
                }
                // golden-section refinement on [tm - h, tm + h]
                let (mut x0, mut x1) = ((tm - h).max(lo), (tm + h).min(hi));
                let phi = 0.5 * (5f64.sqrt() - 1.0);
                for _ in 0..60 {
                    let c = x1 - phi * (x1 - x0);
                    let d = x0 + phi * (x1 - x0);
                    if dist2(c) < dist2(d) {
                        x1 = d;
                    } else {
                        x0 = c;
                    }
                }
                let t = 0.5 * (x0 + x1);
                let t = if dist2(t) < dm { t } else { tm };
                let (p, q) = (a.position(t), b.position(t));
                let d = (p.0 - q.0).hypot(p.1 - q.1);
                if best.is_none_or(|bst| d < bst.distance_m) {
                    best = Some(Approach {
                        distance_m: d,
                        t_s: t,
                        balls: [a.ball.min(b.ball), a.ball.max(b.ball)],
                        x_m: 0.5 * (p.0 + q.0),
                        y_m: 0.5 * (p.1 + q.1),
                    });
                }
            }
        }
        best
    }
}
