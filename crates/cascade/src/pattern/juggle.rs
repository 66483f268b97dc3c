//! A siteswap juggled for real: timing with dwell, hands in space, the launch of every
//! throw aimed in 3D (ideal and drag-corrected), every ball's path, and collisions.
//!
//! Timing (Shannon's juggling theorem). With beat b, dwell D (time a ball rests in a
//! hand) and vacant time V (a hand empty), two hands each throw every 2 beats, so
//! D + V = 2b, and a throw of value s flies F = s·b - D. For a uniform pattern of N balls
//! (every throw = N) with H = 2 hands the theorem (F + D)·H = (V + D)·N holds:
//! (N b)·2 = (2b)·N. The dwell ratio r = D/(D + V) gives D = 2 r b (Juggling Lab's
//! default dwell of 1.3 beats is r = 0.65; measured ratios lie between about 0.5 and 0.8).
//!
//! Space (axes of [`crate::flight::space`]: x horizontal, y up, z depth). A [`Hands`]
//! layout is a list of [`Hand`]s, each with a throw point and a catch point and the
//! juggler it belongs to; the siteswap's hand i is the layout's hand i. The builder makes
//! one juggler's two hands: hand 0 throws from x = -w/2 and hand 1 from x = +w/2 (w, the
//! hand separation, default 0.3 m), each catches `catch_offset` (default 0.1 m) further
//! out, as in a real cascade: throws are made inside, catches outside. The catch points
//! are `catch_height` above the throw points (any sign; default 0, the paper's catch at
//! release height), and each hand's two points sit at its own depth z (default 0: the
//! paper's planar pattern). Every throw is aimed from its hand's throw point to the
//! catching hand's catch point, to arrive after its flight time F
//! ([`Space::aim`](crate::flight::Space::aim), with the chosen flight model, and without
//! air for comparison). In the hand the ball moves from the catch point to the throw
//! point along a smooth scoop, `scoop_depth` below the straight line between them.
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
//! assert_eq!((plan.from_m, plan.to_m), ([-0.2, 0.0, 0.0], [0.2 + 0.1, 0.0, 0.0]));
//! assert!((plan.flight_time_s - 0.5).abs() < 1e-15);
//! assert!((plan.distance_m - 0.5).abs() < 1e-15);
//! let v = plan.launch_velocity_m_s;
//! assert!((v[0] - 1.0).abs() < 1e-12 && (v[1] - 9.81 / 4.0).abs() < 1e-12 && v[2] == 0.0);
//! // hands at different depths (z = ∓0.05 m) and catches 0.1 m below the throws: the
//! // 3 now also flies 0.1 m in depth and aims 0.1 m lower, v0y = g·T/2 - 0.1 m / T
//! let hands = Hands::builder()
//!     .separation_m(0.4)
//!     .depth_offset_m([-0.05, 0.05])
//!     .catch_height_m(-0.1)
//!     .build()
//!     .unwrap();
//! let juggle = Juggle::new(ValidSiteswap::parse("3").unwrap(), timing, hands, model).unwrap();
//! let v = juggle.plans()[0].launch_velocity_m_s;
//! assert!((v[1] - (9.81 / 4.0 - 0.2)).abs() < 1e-12 && (v[2] - 0.2).abs() < 1e-12);
//! // bad values are parameter errors
//! assert!(Timing::new(0.25, Dwell::Ratio(1.0)).is_err());
//! assert!(Hands::builder().catch_offset_m(-0.1).build().is_err());
//! ```

use super::bounce::{self, Bounced};
use super::siteswap::{BounceStyle, Modifier, ValidSiteswap};
use crate::design::{launch_for_time_and_distance, DesignError};
use crate::flight::{FlightError, FlightModel, Ideal, Launch3, Model, Space, Vec3};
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
    /// A pattern the physics does not fly (or the viewer draw) yet; its notation is read
    /// and analysed.
    #[error(
        "{pattern}: {what} are not supported yet (the notation is analysed by `cascade siteswap`)"
    )]
    Unsupported {
        /// The pattern.
        pattern: String,
        /// What it has ("throws bounced more than once", "bounced throws in the viewer").
        what: &'static str,
    },
    /// The places set for the jugglers do not match the pattern's jugglers.
    #[error("the pattern has {jugglers} jugglers but {given} places are given (one per juggler, in order)")]
    JugglerPlaces {
        /// Places given.
        given: usize,
        /// Jugglers in the pattern.
        jugglers: u32,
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
    /// Whether a 1 the dwell leaves too little flight is thrown early
    /// ([`Timing::with_early_ones`]).
    early_ones: bool,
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
            early_ones: false,
        })
    }

    /// The same timing with 1s thrown early, as Juggling Lab throws them: a 1 whose
    /// flight b - D would be shorter than half a beat leaves D - b/2 before its beat and
    /// flies b/2 (its catch, at the next beat's throw minus the dwell, stays where it
    /// was). Off (the default): every throw leaves on its beat.
    pub fn with_early_ones(mut self, on: bool) -> Self {
        self.early_ones = on;
        self
    }

    /// Whether 1s are thrown early.
    pub fn early_ones(&self) -> bool {
        self.early_ones
    }

    /// How long before its beat a throw of `value` leaves, s: 0, but for an early 1.
    pub fn release_lead_s(&self, value: u32) -> f64 {
        self.flight_time_s(value) - (value as f64 * self.beat_s - self.dwell_s)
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

    /// Flight time of a throw of `value` beats: value·b - D, s (for an early 1, at least
    /// b/2).
    pub fn flight_time_s(&self, value: u32) -> f64 {
        let f = value as f64 * self.beat_s - self.dwell_s;
        if self.early_ones && value == 1 {
            f.max(0.5 * self.beat_s)
        } else {
            f
        }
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

/// Where a juggler of a passing pattern stands (on the floor plane y = 0 of the throw
/// points) and the direction it faces, from +x toward +z (90°: facing +z, the viewer).
/// Fields are in alphabetical order, the order of the JSON keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct JugglerPlace {
    /// Facing, degrees from +x toward +z.
    pub facing_deg: f64,
    /// x of the point between its throw points, m.
    pub x_m: f64,
    /// z of that point, m.
    pub z_m: f64,
}

/// One hand in space: where it throws from, where it catches, and whose hand it is.
/// Fields are in alphabetical order, the order of the JSON keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Hand {
    /// Where the hand catches, m.
    pub catch_m: Vec3,
    /// The juggler the hand belongs to (0: the builder makes one juggler's hands).
    pub juggler: u32,
    /// Where the hand throws from, m.
    pub throw_m: Vec3,
}

/// Where the hands are: the list of [`Hand`]s (the siteswap's hand i is the list's
/// hand i) and the values it was built from. Made by [`Hands::builder`] (or
/// [`Hands::default`]), so every value is in its parameter's range. Fields are in
/// alphabetical order, the order of the JSON keys.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Hands {
    catch_height_m: f64,
    catch_offset_m: f64,
    depth_offset_m: [f64; 2],
    floor_height_m: f64,
    hands: Vec<Hand>,
    jugglers_at: Vec<JugglerPlace>,
    passing_distance_m: f64,
    restitution: f64,
    scoop_depth_m: f64,
    separation_m: f64,
}

impl Default for Hands {
    /// The paper's plane: throw points 0.3 m apart, catches 0.1 m further out at release
    /// height, both hands at depth 0, a 0.05 m scoop.
    fn default() -> Self {
        HandsBuilder::default().layout()
    }
}

impl Hands {
    /// Default distance between the two throw points, m.
    pub const DEFAULT_SEPARATION_M: f64 = 0.3;
    /// Default distance of each catch point outside its throw point, m.
    pub const DEFAULT_CATCH_OFFSET_M: f64 = 0.1;
    /// Default depth of the scoop, m.
    pub const DEFAULT_SCOOP_DEPTH_M: f64 = 0.05;
    /// Default distance between two passing jugglers, m.
    pub const DEFAULT_PASSING_DISTANCE_M: f64 = 2.5;

    /// A builder starting from the defaults ([`Hands::DEFAULT_SEPARATION_M`],
    /// [`Hands::DEFAULT_CATCH_OFFSET_M`], [`Hands::DEFAULT_SCOOP_DEPTH_M`], catch height
    /// and depth offsets 0).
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

    /// Height of the catch points above the throw points, m (negative: below).
    pub fn catch_height_m(&self) -> f64 {
        self.catch_height_m
    }

    /// Depth z of hand 0's and hand 1's points, m.
    pub fn depth_offset_m(&self) -> [f64; 2] {
        self.depth_offset_m
    }

    /// Depth of the scoop the hand carries a ball through, m.
    pub fn scoop_depth_m(&self) -> f64 {
        self.scoop_depth_m
    }

    /// Distance between two passing jugglers, m.
    pub fn passing_distance_m(&self) -> f64 {
        self.passing_distance_m
    }

    /// Height of the floor bounced throws meet, relative to the throw points, m.
    pub fn floor_height_m(&self) -> f64 {
        self.floor_height_m
    }

    /// Coefficient of restitution of a bounce (the vertical speed kept).
    pub fn restitution(&self) -> f64 {
        self.restitution
    }

    /// The same hands for `jugglers` jugglers (their hands 2j and 2j + 1: right, left):
    /// on a circle of diameter [`Hands::passing_distance_m`], facing its centre; juggler
    /// 0 where one juggler stands, facing +z (the viewer), so two face each other
    /// across the distance along z. One juggler: these hands.
    ///
    /// With places set ([`HandsBuilder::jugglers_at`]) juggler j stands where the j-th
    /// says, facing its direction; there must be one per juggler.
    pub fn for_jugglers(&self, jugglers: u32) -> Result<Hands, JuggleError> {
        let one = &self.hands;
        let given = self.jugglers_at.len();
        if given > 0 && given != jugglers as usize {
            return Err(JuggleError::JugglerPlaces { given, jugglers });
        }
        if (jugglers <= 1 && given == 0) || one.len() != 2 {
            return Ok(self.clone());
        }
        let r = 0.5 * self.passing_distance_m;
        let mut hands = Vec::with_capacity(2 * jugglers as usize);
        for j in 0..jugglers {
            // where juggler j stands and its forward direction (cos a, 0, sin a): by
            // default at angle θ on the circle around (0, 0, r), facing the centre
            let (at, (sa, ca)) = match self.jugglers_at.get(j as usize) {
                Some(p) => ([p.x_m, 0.0, p.z_m], p.facing_deg.to_radians().sin_cos()),
                None => {
                    let th = std::f64::consts::TAU * j as f64 / jugglers as f64;
                    let (s, c) = th.sin_cos();
                    ([-r * s, 0.0, r - r * c], (c, s))
                }
            };
            // a point of the one-juggler layout (its +x toward the left hand, +z
            // forward) placed for juggler j: at + x·left + z·forward, with forward
            // (cos a, 0, sin a) and left (sin a, 0, -cos a) (its right is forward × up)
            let place = |p: Vec3| -> Vec3 {
                let (x, y, z) = (p[0], p[1], p[2]);
                [at[0] + x * sa + z * ca, y, at[2] - x * ca + z * sa]
            };
            for h in one {
                hands.push(Hand {
                    catch_m: place(h.catch_m),
                    juggler: j,
                    throw_m: place(h.throw_m),
                });
            }
        }
        Ok(Hands {
            hands,
            ..self.clone()
        })
    }

    /// Where juggler `j` of `jugglers` stands (the point between its throw points, m)
    /// and the horizontal unit vector [x, z] it faces, as [`Hands::for_jugglers`] places
    /// it: juggler 0 of one at the origin facing +z.
    pub fn juggler_frame(&self, j: u32, jugglers: u32) -> (Vec3, [f64; 2]) {
        match self.jugglers_at.get(j as usize) {
            Some(p) => {
                let (s, c) = p.facing_deg.to_radians().sin_cos();
                ([p.x_m, 0.0, p.z_m], [c, s])
            }
            None if jugglers <= 1 => ([0.0; 3], [0.0, 1.0]),
            None => {
                let r = 0.5 * self.passing_distance_m;
                let th = std::f64::consts::TAU * j as f64 / jugglers as f64;
                let (s, c) = th.sin_cos();
                ([-r * s, 0.0, r - r * c], [s, c])
            }
        }
    }

    /// The places set for the jugglers of a passing pattern (empty: the circle).
    pub fn jugglers_at(&self) -> &[JugglerPlace] {
        &self.jugglers_at
    }

    /// Every hand, in the siteswap's order.
    pub fn hands(&self) -> &[Hand] {
        &self.hands
    }

    /// Whether every point lies in the plane z = 0 (the paper's planar pattern).
    pub fn is_planar(&self) -> bool {
        self.hands
            .iter()
            .all(|h| h.throw_m[2] == 0.0 && h.catch_m[2] == 0.0)
    }

    /// Throw point of hand `hand` of the siteswap, m.
    pub fn throw_point(&self, hand: u8) -> Vec3 {
        self.hands[hand as usize].throw_m
    }

    /// Catch point of hand `hand` of the siteswap, m.
    pub fn catch_point(&self, hand: u8) -> Vec3 {
        self.hands[hand as usize].catch_m
    }
}

/// Builds [`Hands`]; values are checked by [`HandsBuilder::build`].
#[derive(Clone, Debug, PartialEq)]
#[must_use]
pub struct HandsBuilder {
    separation_m: f64,
    catch_offset_m: f64,
    catch_height_m: f64,
    depth_offset_m: [f64; 2],
    scoop_depth_m: f64,
    passing_distance_m: f64,
    floor_height_m: f64,
    restitution: f64,
    jugglers_at: Vec<JugglerPlace>,
}

impl Default for HandsBuilder {
    fn default() -> Self {
        Self {
            separation_m: Hands::DEFAULT_SEPARATION_M,
            catch_offset_m: Hands::DEFAULT_CATCH_OFFSET_M,
            catch_height_m: 0.0,
            depth_offset_m: [0.0; 2],
            scoop_depth_m: Hands::DEFAULT_SCOOP_DEPTH_M,
            passing_distance_m: Hands::DEFAULT_PASSING_DISTANCE_M,
            floor_height_m: super::bounce::DEFAULT_FLOOR_HEIGHT_M,
            restitution: super::bounce::DEFAULT_RESTITUTION,
            jugglers_at: Vec::new(),
        }
    }
}

impl HandsBuilder {
    /// Distance between the two throw points, m (in [0, 10]; default 0.3).
    pub fn separation_m(mut self, m: f64) -> Self {
        self.separation_m = m;
        self
    }

    /// How far outside its throw point each hand catches, m (in [0, 10]; default 0.1).
    pub fn catch_offset_m(mut self, m: f64) -> Self {
        self.catch_offset_m = m;
        self
    }

    /// Height of each catch point above its hand's throw point, m (any sign,
    /// [`Param::CatchHeight`]; default 0).
    pub fn catch_height_m(mut self, m: f64) -> Self {
        self.catch_height_m = m;
        self
    }

    /// Depth z of hand 0's and of hand 1's throw and catch points, m (each in
    /// [`Param::DepthOffset`]'s range; default 0, 0).
    pub fn depth_offset_m(mut self, z: [f64; 2]) -> Self {
        self.depth_offset_m = z;
        self
    }

    /// Depth of the scoop the hand carries a ball through, m (in [0, 10]; default 0.05).
    pub fn scoop_depth_m(mut self, m: f64) -> Self {
        self.scoop_depth_m = m;
        self
    }

    /// Distance between two passing jugglers, m (in (0, 50]; default 2.5).
    pub fn passing_distance_m(mut self, m: f64) -> Self {
        self.passing_distance_m = m;
        self
    }

    /// Height of the floor for bounced throws, relative to the throw points, m (in
    /// [-1000, 0); default -1).
    pub fn floor_height_m(mut self, m: f64) -> Self {
        self.floor_height_m = m;
        self
    }

    /// Coefficient of restitution of a bounce (in (0, 1]; default √0.9, 90 % of the
    /// energy kept, as Juggling Lab).
    pub fn restitution(mut self, e: f64) -> Self {
        self.restitution = e;
        self
    }

    /// Where each juggler of a passing pattern stands and faces, in order (default,
    /// empty: a circle of the passing distance, facing its centre).
    pub fn jugglers_at(mut self, places: Vec<JugglerPlace>) -> Self {
        self.jugglers_at = places;
        self
    }

    /// The hands, or the first value out of range ([`Param::HandSeparation`],
    /// [`Param::CatchOffset`], [`Param::CatchHeight`], [`Param::DepthOffset`],
    /// [`Param::ScoopDepth`]).
    pub fn build(self) -> Result<Hands, ParamError> {
        Param::HandSeparation.check(self.separation_m)?;
        Param::CatchOffset.check(self.catch_offset_m)?;
        Param::CatchHeight.check(self.catch_height_m)?;
        for z in self.depth_offset_m {
            Param::DepthOffset.check(z)?;
        }
        Param::ScoopDepth.check(self.scoop_depth_m)?;
        Param::PassingDistance.check(self.passing_distance_m)?;
        Param::FloorHeight.check(self.floor_height_m)?;
        Param::Restitution.check(self.restitution)?;
        for p in &self.jugglers_at {
            Param::JugglerPosition.check(p.x_m)?;
            Param::JugglerPosition.check(p.z_m)?;
            Param::JugglerFacing.check(p.facing_deg)?;
        }
        Ok(self.layout())
    }

    /// One juggler's two hands from the values (unchecked).
    fn layout(self) -> Hands {
        let (w, c) = (0.5 * self.separation_m, self.catch_offset_m);
        // -0 depths become +0, so that the plane is one value
        let depth = self.depth_offset_m.map(|z| z + 0.0);
        let hand = |x: f64, catch_x: f64, z: f64| Hand {
            catch_m: [catch_x, self.catch_height_m, z],
            juggler: 0,
            throw_m: [x, 0.0, z],
        };
        Hands {
            catch_height_m: self.catch_height_m,
            catch_offset_m: self.catch_offset_m,
            depth_offset_m: depth,
            hands: vec![hand(-w, -w - c, depth[0]), hand(w, w + c, depth[1])],
            floor_height_m: self.floor_height_m,
            jugglers_at: self.jugglers_at.clone(),
            passing_distance_m: self.passing_distance_m,
            restitution: self.restitution,
            scoop_depth_m: self.scoop_depth_m,
            separation_m: self.separation_m,
        }
    }
}

/// The launch of one throw of the pattern. Fields are in alphabetical order, the order
/// of the JSON keys.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThrowPlan {
    /// Elevation correction for drag, degrees.
    pub angle_correction_deg: f64,
    /// Launch elevation above the horizontal, degrees (negative: thrown downward).
    pub angle_deg: f64,
    /// Apex height above release, m; `None` (JSON `null`) for a throw that starts level
    /// or downward.
    pub apex_height_m: Option<f64>,
    /// The apex in space, m; `None` where there is none (and for a 0).
    pub apex_m: Option<Vec3>,
    /// Launch azimuth in the horizontal plane, from +x toward +z, degrees in [0, 360).
    pub azimuth_deg: f64,
    /// Beat of the throw within the hand period.
    pub beat: u64,
    /// A bounced throw: where and when it meets the floor and how it leaves it (None
    /// for a throw caught from the air).
    pub bounce: Option<Bounced>,
    /// Catching hand.
    pub catch_hand: u8,
    /// Horizontal distance from throw point to catch point, m, negative when the catch
    /// is toward -x (in the paper's plane: the signed x distance).
    pub distance_m: f64,
    /// Flight time F = value·b - D, s.
    pub flight_time_s: f64,
    /// The throw point, m.
    pub from_m: Vec3,
    /// Throwing hand.
    pub hand: u8,
    /// Launch elevation without drag, degrees.
    pub ideal_angle_deg: f64,
    /// Launch speed without drag, m/s.
    pub ideal_speed_m_s: f64,
    /// The throw as written ("5", "4x", …).
    pub label: String,
    /// The launch velocity with the model [vx, vy, vz], m/s.
    pub launch_velocity_m_s: Vec3,
    /// Relative residual of the re-flown targets: the flight time relative to itself,
    /// the catch point relative to the horizontal distance (to the flight's height for a
    /// throw straight up).
    pub residual: f64,
    /// Speed correction for drag, percent.
    pub speed_correction_percent: f64,
    /// Launch speed with the model, m/s.
    pub speed_m_s: f64,
    /// The catch point, m.
    pub to_m: Vec3,
    /// Its value in beats.
    pub value: u32,
    #[serde(skip)]
    launch: Option<Launch3>,
    /// The drag-free launch to the same catch point in the same time.
    #[serde(skip)]
    ideal_launch: Option<Launch3>,
}

/// The index in [`Hands::hands`] of juggler `j`'s hand `h` (0 right, 1 left).
fn hand_index(j: u32, h: u8) -> u8 {
    u8::try_from(2 * j + h as u32).unwrap_or(u8::MAX)
}

/// A designed or aimed launch is only planned if it re-flies to its catch point within
/// this relative residual (as the planar design accepts its launches).
const MAX_RESIDUAL: f64 = 1e-9;

/// The launch that carries a ball from `from` to `to` in `t` under `space`'s model.
///
/// A throw in the paper's plane (caught at release height, no depth between the hands, no
/// wind) gets the planar design, [`launch_for_time_and_distance`], as it always has: the
/// same launches to the last digit as before patterns had hands in space, and for quadratic
/// drag converged on the hodograph's flight (1e-14) rather than on the integrated state
/// (1e-11). Every other throw is aimed by [`Space::aim`] (closed form for the ideal and
/// linear models, Newton with the exact Jacobian for quadratic drag and the ball). A model
/// of one's own that has neither closed forms nor a [`drag law`](FlightModel::drag_law)
/// cannot be aimed ([`FlightError::Unsupported`]) and juggles in the plane only.
fn aim<M: FlightModel>(
    space: &Space<M>,
    from: Vec3,
    to: Vec3,
    t: f64,
) -> Result<Launch3, AimError> {
    let planar = to[1] == from[1] && to[2] == from[2] && space.wind_m_s() == [0.0; 3];
    if planar {
        return in_plane(space, from, to, t);
    }
    Ok(Launch3::from_velocity(
        space.aim(from, to, t)?.launch_velocity_m_s,
    )?)
}

/// The planar design of a throw caught at release height, turned to its direction.
fn in_plane<M: FlightModel>(
    space: &Space<M>,
    from: Vec3,
    to: Vec3,
    t: f64,
) -> Result<Launch3, AimError> {
    let (dx, dz) = (to[0] - from[0], to[2] - from[2]);
    let d = dx.hypot(dz);
    let dir = if d == 0.0 {
        [1.0, 0.0]
    } else {
        [dx / d, dz / d]
    };
    let l = launch_for_time_and_distance(space.model(), t, d)?.launch;
    let (vx, vy) = (l.vx_m_s(), l.vy_m_s());
    Ok(Launch3::from_velocity([dir[0] * vx, vy, dir[1] * vx])?)
}

/// Why a throw could not be aimed: the aim or flight, or the planar design.
enum AimError {
    Flight(FlightError),
    Design(DesignError),
}

impl From<FlightError> for AimError {
    fn from(e: FlightError) -> Self {
        AimError::Flight(e)
    }
}

impl From<DesignError> for AimError {
    fn from(e: DesignError) -> Self {
        AimError::Design(e)
    }
}

impl AimError {
    /// As a design failure (the one error a throw's launch has always had).
    fn design(self) -> DesignError {
        match self {
            AimError::Flight(e) => e.into(),
            AimError::Design(e) => e,
        }
    }
}

/// An aimed throw, re-flown.
#[derive(Clone, Copy, Debug)]
struct Aimed {
    launch: Launch3,
    apex_height_m: Option<f64>,
    apex_m: Option<Vec3>,
    residual: f64,
    bounce: Option<Bounced>,
}

impl Aimed {
    /// A bounced throw aimed (no apex reported: its path has two arcs); its residual is
    /// the miss relative to `scale`, m.
    fn bounced(b: Bounced, scale: f64) -> Result<Self, JuggleError> {
        let launch =
            Launch3::from_velocity(b.launch_velocity_m_s).map_err(|e| JuggleError::Design {
                value: 0,
                hand: 0,
                source: e.into(),
            })?;
        Ok(Self {
            launch,
            apex_height_m: None,
            apex_m: None,
            residual: b.miss_m / scale.max(f64::MIN_POSITIVE),
            bounce: Some(b),
        })
    }
}

/// Aims the throw from `from` to `to` in `t` and re-flies it to the catch height.
fn aimed<M: FlightModel>(
    space: &Space<M>,
    from: Vec3,
    to: Vec3,
    t: f64,
) -> Result<Aimed, DesignError> {
    let n = crate::param::short_number;
    let what = || format!("a flight time of {} s from {from:?} to {to:?} m", n(t));
    let go = || -> Result<Aimed, AimError> {
        let launch = aim(space, from, to, t)?;
        if space.state(&launch, t)?.velocity_m_s[1] >= 0.0 {
            return Err(AimError::Design(DesignError::Unreachable {
                what: what(),
                why: "the ball that gets there in that time is still rising there, and a \
                      hand catches a falling ball"
                    .into(),
            }));
        }
        let f = space.flight(&launch, to[1] - from[1])?;
        let apex_m = match f.apex_time_s {
            Some(ta) => {
                let p = space.state(&launch, ta)?.position_m;
                Some([from[0] + p[0], from[1] + p[1], from[2] + p[2]])
            }
            None => None,
        };
        let want = [to[0] - from[0], to[2] - from[2]];
        let got = f.landing_position_m;
        let miss = (got[0] - want[0]).hypot(got[2] - want[1]);
        // judged against the flight's size, as the planar design judges its catches: a
        // near-vertical throw's horizontal distance is only good to 1e-16/cos θ of it
        // (its vx comes from an elevation rounded next to 90°)
        let scale = want[0]
            .hypot(want[1])
            .max(f.apex_height_m.unwrap_or(0.0))
            .max((to[1] - from[1]).abs())
            .max(f64::MIN_POSITIVE);
        Ok(Aimed {
            launch,
            bounce: None,
            apex_height_m: f.apex_height_m,
            apex_m,
            residual: ((f.flight_time_s - t).abs() / t).max(miss / scale),
        })
    };
    let a = go().map_err(AimError::design)?;
    if a.residual <= MAX_RESIDUAL {
        return Ok(a);
    }
    Err(DesignError::Unreachable {
        what: what(),
        why: format!("the launch found misses it by {} (relative)", n(a.residual)),
    })
}

/// A valid pattern ready to fly with the flight model `M`: its throws' launches.
#[derive(Clone, Debug)]
pub struct Juggle<M: FlightModel = Model> {
    siteswap: ValidSiteswap,
    timing: Timing,
    hands: Hands,
    space: Space<M>,
    plans: Vec<ThrowPlan>,
}

impl<M: FlightModel> Juggle<M> {
    /// Plans every throw: its flight time from the timing, and the launch (with `model`,
    /// and without drag for comparison) aimed from its hand's throw point to the catching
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
        let (space, ideal) = (Space::new(model), Space::new(ideal));
        let unsupported = |what| JuggleError::Unsupported {
            pattern: siteswap.text().to_string(),
            what,
        };
        // every juggler's two hands: the siteswap's hand h of juggler j is hand 2j + h
        let hands = hands.for_jugglers(siteswap.jugglers())?;
        let placed = siteswap.placed_throws();
        // the lowest throw bounds the dwell (every flight at least PATTERN_MIN_FLIGHT_S)
        if let Some(v) = placed.iter().map(|p| p.value).filter(|&v| v > 0).min() {
            timing.check_flies(v)?;
        }
        let mut plans = Vec::with_capacity(placed.len());
        let mut designed = std::collections::HashMap::new();
        for p in placed {
            let (hand, land_hand) = (
                hand_index(p.juggler, p.hand),
                hand_index(p.land_juggler, p.land_hand),
            );
            let from = hands.throw_point(hand);
            if p.value == 0 {
                plans.push(ThrowPlan {
                    angle_correction_deg: 0.0,
                    angle_deg: 0.0,
                    apex_height_m: Some(0.0),
                    apex_m: None,
                    azimuth_deg: 0.0,
                    beat: p.beat,
                    bounce: None,
                    catch_hand: hand,
                    distance_m: 0.0,
                    flight_time_s: 0.0,
                    from_m: from,
                    hand,
                    ideal_angle_deg: 0.0,
                    ideal_speed_m_s: 0.0,
                    label: "0".into(),
                    launch_velocity_m_s: [0.0; 3],
                    residual: 0.0,
                    speed_correction_percent: 0.0,
                    speed_m_s: 0.0,
                    to_m: from,
                    value: 0,
                    launch: None,
                    ideal_launch: None,
                });
                continue;
            }
            let f = timing.flight_time_s(p.value);
            let to = hands.catch_point(land_hand);
            let (dx, dz) = (to[0] - from[0], to[2] - from[2]);
            let distance = if dx < 0.0 {
                -dx.hypot(dz)
            } else {
                dx.hypot(dz)
            };
            let err = |source| JuggleError::Design {
                value: p.value,
                hand,
                source,
            };
            // a bounced throw: the style written, or a plain B's first that exists
            let throw = siteswap.siteswap().written_throw(p);
            let style = match throw.and_then(|t| t.modifier) {
                Some(Modifier::Bounce { bounces, style }) => {
                    if bounces > 1 {
                        return Err(unsupported("throws bounced more than once"));
                    }
                    Some(style.map(|s| match s {
                        BounceStyle::Lift => bounce::Style::Lift,
                        BounceStyle::Force => bounce::Style::Force,
                        BounceStyle::HyperLift => bounce::Style::HyperLift,
                        BounceStyle::HyperForce => bounce::Style::HyperForce,
                    }))
                }
                _ => None,
            };
            // a launch depends only on the value, the two hands and the bounce (at most
            // 36 · 4 · 3 of them), so each is aimed once however long the pattern
            let key = (p.value, hand, land_hand, style);
            let (d, di) = match designed.get(&key) {
                Some(&pair) => pair,
                None => {
                    let (d, di) = match style {
                        None => (
                            aimed(&space, from, to, f).map_err(err)?,
                            aimed(&ideal, from, to, f).map_err(err)?,
                        ),
                        Some(want) => {
                            let (yf, e) = (hands.floor_height_m, hands.restitution);
                            let b = bounce::aim(&space, from, to, f, yf, e, want).map_err(err)?;
                            // the drag-free launch of the same style, for the comparison
                            let bi = bounce::aim(&ideal, from, to, f, yf, e, Some(b.style))
                                .map_err(err)?;
                            let scale = (from[1] - yf).max(dx.hypot(dz));
                            (Aimed::bounced(b, scale)?, Aimed::bounced(bi, scale)?)
                        }
                    };
                    designed.insert(key, (d, di));
                    (d, di)
                }
            };
            let (l, li) = (d.launch, di.launch);
            plans.push(ThrowPlan {
                angle_correction_deg: l.elevation_deg() - li.elevation_deg(),
                angle_deg: l.elevation_deg(),
                apex_height_m: d.apex_height_m,
                apex_m: d.apex_m,
                azimuth_deg: l.azimuth_deg(),
                beat: p.beat,
                bounce: d.bounce,
                catch_hand: land_hand,
                distance_m: distance,
                flight_time_s: f,
                from_m: from,
                hand,
                ideal_angle_deg: li.elevation_deg(),
                ideal_speed_m_s: li.speed_m_s(),
                label: siteswap.label(p),
                launch_velocity_m_s: l.velocity_m_s(),
                residual: d.residual,
                speed_correction_percent: 100.0 * (l.speed_m_s() / li.speed_m_s() - 1.0),
                speed_m_s: l.speed_m_s(),
                to_m: to,
                value: p.value,
                launch: Some(l),
                ideal_launch: Some(li),
            });
            let plan = &plans[plans.len() - 1];
            let finite = [
                plan.angle_deg,
                plan.apex_height_m.unwrap_or(0.0),
                plan.ideal_angle_deg,
                plan.ideal_speed_m_s,
                plan.residual,
                plan.speed_correction_percent,
                plan.speed_m_s,
                plan.angle_correction_deg,
            ]
            .iter()
            .chain(plan.apex_m.iter().flatten())
            .chain(&plan.launch_velocity_m_s)
            .all(|x| x.is_finite());
            if !finite {
                return Err(JuggleError::NotFinite {
                    value: p.value,
                    hand,
                    model: space.model().name(),
                    flight_time_s: f,
                    distance_m: distance.abs(),
                });
            }
        }
        Ok(Self {
            siteswap,
            timing,
            hands,
            space,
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
        self.space.model()
    }

    /// One plan per throw of the hand period (an odd asynchronous period is listed twice,
    /// once from each hand).
    pub fn plans(&self) -> &[ThrowPlan] {
        &self.plans
    }

    /// The launch of a planned throw (None for a 0), from the plan's `from_m`.
    pub fn launch_of(&self, plan: &ThrowPlan) -> Option<Launch3> {
        plan.launch
    }

    /// The drag-free launch of a planned throw to the same catch point in the same time
    /// (None for a 0).
    pub fn ideal_launch_of(&self, plan: &ThrowPlan) -> Option<Launch3> {
        plan.ideal_launch
    }

    /// The flight model with the wind: where every flight of the pattern is flown.
    pub fn space(&self) -> &Space<M> {
        &self.space
    }

    /// The release lead of the throws from each (beat within the hand period, hand)
    /// slot, s: the most of its throws' ([`Timing::release_lead_s`]); a ball caught there
    /// is held until then.
    pub(crate) fn slot_leads(&self) -> std::collections::HashMap<(u64, u8), f64> {
        let mut leads = std::collections::HashMap::new();
        for p in self.siteswap.placed_throws().iter().filter(|p| p.value > 0) {
            let lead = self.timing.release_lead_s(p.value);
            let e = leads
                .entry((p.beat, hand_index(p.juggler, p.hand)))
                .or_insert(0.0);
            *e = f64::max(*e, lead);
        }
        leads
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
        // launch (plans of the same value and hands share it)
        // a bounced throw has two: to the floor, and from it to the catch
        type Tables = (
            std::sync::Arc<FlightTable>,
            Option<std::sync::Arc<FlightTable>>,
        );
        let mut made: std::collections::HashMap<(u32, u8, u8, bool), Tables> =
            std::collections::HashMap::new();
        let mut tables: Vec<Option<Tables>> = Vec::with_capacity(self.plans.len());
        for p in &self.plans {
            let Some(l) = p.launch else {
                tables.push(None);
                continue;
            };
            let key = (p.value, p.hand, p.catch_hand, p.bounce.is_some());
            let table = match made.get(&key) {
                Some(t) => t.clone(),
                None => {
                    let err = |e: FlightError| JuggleError::Design {
                        value: p.value,
                        hand: p.hand,
                        source: e.into(),
                    };
                    let t = match &p.bounce {
                        None => (
                            std::sync::Arc::new(
                                FlightTable::new(&self.space, &l, p.flight_time_s).map_err(err)?,
                            ),
                            None,
                        ),
                        Some(b) => {
                            let l2 = Launch3::from_velocity(b.rebound_velocity_m_s).map_err(err)?;
                            let first =
                                FlightTable::new(&self.space, &l, b.floor_time_s).map_err(err)?;
                            let second = FlightTable::new(
                                &self.space,
                                &l2,
                                p.flight_time_s - b.floor_time_s,
                            )
                            .map_err(err)?;
                            (
                                std::sync::Arc::new(first),
                                Some(std::sync::Arc::new(second)),
                            )
                        }
                    };
                    made.insert(key, t.clone());
                    t
                }
            };
            tables.push(Some(table));
        }
        let scoop = self.hands.scoop_depth_m;
        let leads = self.slot_leads();
        for rep in 0..(reps_before + reps_after) {
            let base = first_beat + (rep * hp) as i64;
            for (i, p) in placed.iter().enumerate() {
                let Some(table) = (p.value != 0).then(|| tables[i].clone()).flatten() else {
                    continue;
                };
                let beat = base + p.beat as i64;
                let t_throw = beat as f64 * b - self.timing.release_lead_s(p.value);
                if t_throw > duration_s {
                    continue;
                }
                let (hand, land_hand) = (
                    hand_index(p.juggler, p.hand),
                    hand_index(p.land_juggler, p.land_hand),
                );
                let q = queues.entry((beat, hand)).or_default();
                let ball = match q.pop_front() {
                    Some(x) => x,
                    None => {
                        next_ball += 1;
                        next_ball - 1
                    }
                };
                let plan = &self.plans[i];
                let t_catch = t_throw + plan.flight_time_s;
                match (&plan.bounce, table) {
                    (Some(b), (first, Some(second))) => {
                        let t_floor = t_throw + b.floor_time_s;
                        segs.push(Segment {
                            ball,
                            start_s: t_throw,
                            end_s: t_floor,
                            kind: SegmentKind::Flight {
                                from: plan.from_m,
                                table: first,
                            },
                        });
                        segs.push(Segment {
                            ball,
                            start_s: t_floor,
                            end_s: t_catch,
                            kind: SegmentKind::Flight {
                                from: b.floor_point_m,
                                table: second,
                            },
                        });
                    }
                    (_, (table, _)) => segs.push(Segment {
                        ball,
                        start_s: t_throw,
                        end_s: t_catch,
                        kind: SegmentKind::Flight {
                            from: plan.from_m,
                            table,
                        },
                    }),
                }
                // caught at t_catch, held until the throw from the landing slot (early
                // where that throw is an early 1)
                let land_beat = beat + p.value as i64;
                let lead = leads
                    .get(&(land_beat.rem_euclid(hp as i64) as u64, land_hand))
                    .copied()
                    .unwrap_or(0.0);
                let t_next = land_beat as f64 * b - lead;
                if t_next > t_catch {
                    segs.push(Segment {
                        ball,
                        start_s: t_catch,
                        end_s: t_next,
                        kind: SegmentKind::Hold {
                            from: self.hands.catch_point(land_hand),
                            to: self.hands.throw_point(land_hand),
                            depth: scoop,
                        },
                    });
                }
                queues
                    .entry((land_beat, land_hand))
                    .or_default()
                    .push_back(ball);
            }
        }
        segs.retain(|s| s.end_s >= 0.0 && s.start_s <= duration_s);
        Ok(segs)
    }
}

/// A flight sampled finely for cubic Hermite interpolation (positions relative to the
/// release and velocities from the model, accurate to the model's own accuracy over the
/// flight).
#[derive(Clone, Debug)]
struct FlightTable {
    dt: f64,
    /// (x, y, z, vx, vy, vz) at τ = i·dt.
    states: Vec<[f64; 6]>,
}

impl FlightTable {
    const N: usize = 256;

    fn new<M: FlightModel>(
        space: &Space<M>,
        launch: &Launch3,
        flight_time_s: f64,
    ) -> Result<Self, FlightError> {
        let dt = flight_time_s / Self::N as f64;
        let states = (0..=Self::N)
            .map(|i| {
                space.state(launch, i as f64 * dt).map(|s| {
                    let (p, v) = (s.position_m, s.velocity_m_s);
                    [p[0], p[1], p[2], v[0], v[1], v[2]]
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(Self { dt, states })
    }

    fn at(&self, tau: f64) -> Vec3 {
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
        std::array::from_fn(|k| herm(a[k], a[k + 3], b[k], b[k + 3]))
    }
}

#[derive(Clone, Debug)]
enum SegmentKind {
    Flight {
        /// The release point.
        from: Vec3,
        table: std::sync::Arc<FlightTable>,
    },
    Hold {
        /// The catch point.
        from: Vec3,
        /// The throw point.
        to: Vec3,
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
    fn position(&self, t: f64) -> Vec3 {
        match &self.kind {
            SegmentKind::Flight { from, table } => {
                let r = table.at(t - self.start_s);
                [from[0] + r[0], from[1] + r[1], from[2] + r[2]]
            }
            SegmentKind::Hold { from, to, depth } => carried(
                *from,
                *to,
                *depth,
                (t - self.start_s) / (self.end_s - self.start_s),
            ),
        }
    }
}

/// A held ball a fraction `u` (clamped to [0, 1]) of the way from the catch point `from`
/// to the throw point `to`: smoothstep along the line, dipping by a sine of `depth` (the
/// scoop).
pub(super) fn carried(from: Vec3, to: Vec3, depth: f64, u: f64) -> Vec3 {
    let u = u.clamp(0.0, 1.0);
    let smooth = u * u * (3.0 - 2.0 * u);
    let along = |k: usize| from[k] + (to[k] - from[k]) * smooth;
    [
        along(0),
        along(1) - depth * (std::f64::consts::PI * u).sin(),
        along(2),
    ]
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
    /// Height above the throw points, m.
    pub y_m: f64,
    /// Depth, m.
    pub z_m: f64,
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
    /// Midpoint depth, m.
    pub z_m: f64,
}

/// Every ball's path over a time window.
#[derive(Clone, Debug)]
pub struct Simulation {
    segments: Vec<Segment>,
    duration_s: f64,
    dt_s: f64,
    balls: u32,
}

/// The squared distance of two points.
fn dist2(p: Vec3, q: Vec3) -> f64 {
    let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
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
                let p = s.position(t);
                BallSample {
                    t_s: t,
                    ball: s.ball,
                    x_m: p[0],
                    y_m: p[1],
                    z_m: p[2],
                    in_flight: matches!(s.kind, SegmentKind::Flight { .. }),
                }
            }));
            here.sort_by_key(|s: &BallSample| s.ball);
            here.dedup_by_key(|s| s.ball);
            f(&here)?;
        }
        Ok(())
    }

    /// Writes the samples as CSV: a header `t_s,ball,x_m,y_m,z_m,state`, then one row per
    /// sample in time then ball order, numbers in their shortest round-trip form (ryu),
    /// state `in_flight` or `in_hand`. Streams: memory does not grow with the duration.
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        let mut b = [ryu::Buffer::new(), ryu::Buffer::new(), ryu::Buffer::new()];
        let mut bt = ryu::Buffer::new();
        writeln!(w, "t_s,ball,x_m,y_m,z_m,state")?;
        self.sweep(|here| {
            for s in here {
                let [bx, by, bz] = &mut b;
                writeln!(
                    w,
                    "{},{},{},{},{},{}",
                    bt.format(s.t_s),
                    s.ball,
                    bx.format(s.x_m),
                    by.format(s.y_m),
                    bz.format(s.z_m),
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

    /// The closest approach of the centres of two balls both in flight, in space: found
    /// on a grid of 1/200 of the shorter flight and refined by golden-section search;
    /// None when no two balls are ever aloft together.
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
                let d2 = |t: f64| dist2(a.position(t), b.position(t));
                let n = 200usize;
                let h = (hi - lo) / n as f64;
                let (mut tm, mut dm) = (lo, d2(lo));
                for k in 1..=n {
                    let t = lo + k as f64 * h;
                    let d = d2(t);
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
                    if d2(c) < d2(d) {
                        x1 = d;
                    } else {
                        x0 = c;
                    }
                }
                let t = 0.5 * (x0 + x1);
                let t = if d2(t) < dm { t } else { tm };
                let (p, q) = (a.position(t), b.position(t));
                let d = (p[0] - q[0]).hypot(p[1] - q[1]).hypot(p[2] - q[2]);
                if best.is_none_or(|bst| d < bst.distance_m) {
                    best = Some(Approach {
                        distance_m: d,
                        t_s: t,
                        balls: [a.ball.min(b.ball), a.ball.max(b.ball)],
                        x_m: 0.5 * (p[0] + q[0]),
                        y_m: 0.5 * (p[1] + q[1]),
                        z_m: 0.5 * (p[2] + q[2]),
                    });
                }
            }
        }
        best
    }
}
