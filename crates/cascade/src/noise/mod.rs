//! Motor noise: Monte Carlo survival of a juggling pattern.
//!
//! The paper (§4.2) bounds single perturbations to first order and recommends explicit
//! stochastic perturbations to assess long-term stability; this module does it. K
//! independent trials each juggle up to N throws of a [`Juggle`] with random errors on
//! every throw, and stop at the first failure.
//!
//! # Noise model ([`Noise`])
//! Throw j of the pattern (nominal release at its beat B: t = B·b, nominal launch u0,
//! elevation θ and azimuth φ from the pattern's plan) is released at t + e and launched
//! with u0 + δu at θ + δθ and φ + δφ:
//! - δu = σ_u z₁, δθ = σ_θ (ρ z₁ + √(1 - ρ²) z₂): speed and elevation ("angle") errors
//!   with correlation ρ, and δφ = σ_φ z₃, an independent azimuth error that turns the
//!   throw's horizontal direction; all balls thrown by one hand at one beat (a multiplex)
//!   share one release time;
//! - the release error e = (1 - c)·e_catch + σ_t z₀, where e_catch is the catch timing
//!   error of the ball being thrown (the latest one for a multiplex; 0 for a ball that
//!   starts in the hand) and c is the corrected fraction. c = 1 (the default) is a
//!   juggler with a perfect metronome: every release error is independent and errors never
//!   accumulate. c = 0 keeps the dwell: a ball caught late is thrown late by as much, and
//!   errors random-walk along each ball's orbit. 1 < c < 2 over-corrects, which gives the
//!   negative lag-one correlation of catch timing measured in jugglers;
//! - z₀, z₁, z₂, z₃ are independent standard normals ([`Distribution::Gaussian`]), or
//!   Student-t with ν > 2 degrees of freedom scaled to unit variance, so σ keeps its
//!   meaning ([`Distribution::StudentT`]; z₁, z₂ and z₃ share the χ² draw, so the launch
//!   errors are one multivariate t with the same correlation). z₃ is drawn only when
//!   σ_φ > 0, so a run without azimuth noise draws exactly what the planar Monte Carlo
//!   drew.
//!
//! # Failure rules ([`Criteria`]), each counted separately ([`Cause`])
//! - **reach**: the ball comes down to the catch height (the catching hand's catch point
//!   relative to the throwing hand's throw point, [`Hands`](crate::pattern::juggle::Hands))
//!   farther than the reach radius from the planned catch point, measured in space (the
//!   miss is horizontal: x and z). A throw the noise pushes out of the model's range
//!   counts here too: u ≤ 0, a launch level or downward to a catch not below the release
//!   (θ ≤ 0 or θ ≥ 180° for a catch at release height), or a flight the model cannot fly
//!   (the catch height above its apex, say). An elevation past 90° is flown mirrored
//!   (backwards: the azimuth turned by 180°), which is where such a ball goes.
//! - **hand busy**: the catching hand is free from its previous release to its next one
//!   (the rethrow of this ball). With the actual (noisy) release times r_prev and r_next,
//!   a catch at time c must satisfy c ≥ r_prev + m·V_nom and c ≤ r_next - m·D, where D is
//!   the dwell, V_nom the nominal time from the hand's previous release to this catch
//!   (the vacant time V = 2b - D in a vanilla pattern) and m the minimal fraction of
//!   each phase the hand needs (default 0: the hand need only be empty). With m = 0 and
//!   dwell ratio 0.5 (D = V = b) a single late or early ball may be off by just under one
//!   beat either way: the paper's timing bound abs(δt) < Δt. A tolerance of 1 ns absorbs
//!   rounding, so the nominal pattern never fails.
//! - **collision**: the centres of two balls in flight at the same time come closer in
//!   space than twice the ball radius (see `shape.rs` for the path model and the
//!   closest-approach search: exact without air). Pairs are checked for throws whose catches are at most 4 beats
//!   apart in the schedule; a pair further apart can be aloft together only after release
//!   errors of several beats, which fail the hand rule first.
//!
//! A trial's result is the number of throws T it completed before its first failing
//! throw (N if none): a failure is charged to the throw that failed (the later of two
//! colliding throws; the throw that arrived at a busy hand), the earliest such throw
//! ends the trial, and for one throw the order reach, collision, hand busy decides.
//!
//! # Determinism
//! Trial i draws from its own stream seeded from (seed, i) (`rng.rs`), and the totals
//! ([`Totals`]) are integers, so a run's result depends on the seed and the trial range
//! alone: not on the thread count, and shards add up to the whole run exactly.
//!
//! # Using it
//! [`MonteCarlo::builder`] takes the noise, the criteria, K trials, N throws per trial,
//! the seed and the threads (every one with a documented default) and
//! [`build`](Builder::build)s the run for a [`Juggle`]; [`Noise`] and [`Criteria`] check
//! each value as it is set (a [`ParamError`] naming the [`Param`]). Then:
//! - [`MonteCarlo::run`]: the whole run, a [`Run`] (survival curve, causes, error
//!   distributions, the paper's bounds beside them) that serializes to the JSON the
//!   command line prints;
//! - [`MonteCarlo::run_shard`]: slice I of N of the trials, a [`Shard`] to write
//!   ([`Shard::to_json`]), send elsewhere, read back ([`Shard::from_json`]) and
//!   [`merge`] with the others into the same [`Run`], to the last bit; [`MergeError`]
//!   says which shards are missing, overlap, repeat or come from another run;
//! - [`MonteCarlo::sweep`]: the run at each value of one noise [`Level`], a [`Sweep`].
//!
//! Progress: each of them takes an optional counter that is incremented once per
//! finished trial; the library never prints.
//!
//! ```
//! use cascade::flight::{Ideal, Model};
//! use cascade::noise::{self, Criteria, Level, MonteCarlo, Noise};
//! use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
//! use cascade::pattern::siteswap::ValidSiteswap;
//! let model = Model::Ideal(Ideal::new(9.81).unwrap());
//! let timing = Timing::new(0.25, Dwell::Ratio(0.5)).unwrap();
//! let juggle = Juggle::new(ValidSiteswap::parse("3").unwrap(), timing, Hands::default(), model).unwrap();
//! let noise = Noise::default().with_sigma_time_s(0.05).unwrap();
//! let mc = MonteCarlo::builder()
//!     .noise(noise)
//!     .criteria(Criteria::default().with_ball_radius_m(0.02).unwrap())
//!     .trials(200)
//!     .throws(100)
//!     .seed(1)
//!     .build(&juggle)
//!     .unwrap();
//! let run = mc.run(None).unwrap();
//! assert_eq!(run.trials, 200);
//! assert_eq!(run.survival[0], 1.0);
//! // Three shards, through their documents, merge into the same run.
//! let shards: Vec<_> = (0..3)
//!     .map(|i| mc.run_shard(i, 3, None).unwrap().to_json())
//!     .map(|text| noise::Shard::from_json(&text, "a shard").unwrap())
//!     .collect();
//! assert_eq!(noise::merge(&shards).unwrap(), run);
//! // Two of them do not make a run.
//! let e = noise::merge(&shards[..2]).unwrap_err();
//! assert_eq!(e.to_string(), "trials 133..200 are missing: give every shard of the run");
//! // A value out of range names its parameter.
//! let e = Noise::default().with_sigma_angle_deg(400.0).unwrap_err();
//! assert_eq!(e.to_string(), "σ of the launch angle must be in [0, 360] degrees, got 400");
//! // Throws survived against the release-time σ.
//! let sweep = mc.sweep(Level::SigmaTime, &[0.0, 0.1], None).unwrap();
//! assert_eq!(sweep.sweep.points[0].failed_trials, 0);
//! ```

mod codec;
mod report;
pub(crate) mod rng;
mod shape;
mod shard;
mod stats;
mod trial;

pub use report::{Level, Run, Sweep, SweepPoint, SweepSeries};
pub use shard::{
    merge, merge_named, MergeError, Parameters, Shard, Slice, ThrowBounds, FORMAT, MAX_SHARD_BYTES,
    VERSION,
};
pub use stats::{normal_cdf, Causes, ErrorSummary, Histogram, Totals, BINS, QUANTUM};
pub use trial::TrialOutcome;

use crate::flight::{FlightModel, Launch, Model};
use crate::param::{Param, ParamError};
use crate::pattern::juggle::Juggle;
use crate::stability::FirstOrder;
use serde::{Deserialize, Serialize};
use shape::{fly, Shape};
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};
use thiserror::Error;

/// Why a Monte Carlo run cannot be set up or run.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum NoiseError {
    /// A parameter is out of range.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// The pattern has no throws.
    #[error("the pattern has no throws to perturb")]
    NoThrows,
    /// A pattern with throws the noise model does not perturb yet (bounces, 1s thrown
    /// early).
    #[error("{0} are not perturbed yet: the Monte Carlo flies throws caught from the air, each on its beat")]
    NotModelled(&'static str),
    /// The pattern fails without any noise.
    #[error("the pattern fails without noise: {cause} at throw {throw} ({hint})")]
    NominalFailure {
        /// The cause.
        cause: Cause,
        /// The throw (0-based).
        throw: u64,
        /// What to change.
        hint: &'static str,
    },
    /// Sampling the nominal flight failed.
    #[error("the nominal flight of a {value} throw cannot be flown: {source}")]
    Flight {
        /// Throw value.
        value: u32,
        /// The model's error (boxed: it is large and rare, and keeps this error small).
        source: Box<crate::flight::FlightError>,
    },
    /// A shard index at or beyond the number of shards (or no shards).
    #[error("there is no shard {index}/{count}: the index must be below the count")]
    NoSuchShard {
        /// The index asked for.
        index: u64,
        /// The number of shards.
        count: u64,
    },
    /// `I/N` is not two whole numbers separated by a slash.
    #[error("a shard must be I/N with 0 <= I < N, got {spec:?}")]
    ShardSpec {
        /// What was given (at most 40 characters of it).
        spec: String,
    },
    /// K trials × N throws (× the points of a sweep) is more than the work limit.
    #[error("{}", work_text(*.trials, *.throws, *.points, *.limit))]
    TooMuchWork {
        /// Trials K.
        trials: u64,
        /// Throws per trial N.
        throws: u64,
        /// Runs of K trials (the values of a sweep; 1 otherwise).
        points: u64,
        /// The limit ([`Builder::work_limit`]).
        limit: u128,
    },
    /// The worker threads could not be started.
    #[error("cannot start the worker threads: {0}")]
    Threads(String),
    /// The run's own shard document did not read back (not expected to happen: the
    /// library writes every document it reads).
    #[error(transparent)]
    Merge(#[from] MergeError),
}

/// The distribution of the unit random errors.
///
/// Serializes as `"gaussian"` or `{"student_t_nu": ν}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "DistributionDoc", into = "DistributionDoc")]
pub enum Distribution {
    /// Standard normal.
    Gaussian,
    /// Student-t with `nu` > 2 degrees of freedom ([`Param::StudentTNu`], checked when a
    /// [`Noise`] takes it), scaled to unit variance.
    StudentT {
        /// Degrees of freedom ν.
        nu: f64,
    },
}

#[derive(Serialize, Deserialize)]
enum DistributionDoc {
    #[serde(rename = "gaussian")]
    Gaussian,
    #[serde(rename = "student_t_nu")]
    StudentTNu(f64),
}

impl From<DistributionDoc> for Distribution {
    fn from(d: DistributionDoc) -> Self {
        match d {
            DistributionDoc::Gaussian => Distribution::Gaussian,
            DistributionDoc::StudentTNu(nu) => Distribution::StudentT { nu },
        }
    }
}

impl From<Distribution> for DistributionDoc {
    fn from(d: Distribution) -> Self {
        match d {
            Distribution::Gaussian => DistributionDoc::Gaussian,
            Distribution::StudentT { nu } => DistributionDoc::StudentTNu(nu),
        }
    }
}

/// The corrected fraction c of the last catch timing error by default: 1, independent
/// release errors.
pub const DEFAULT_TIMING_CORRECTION: f64 = 1.0;

/// Whether a value is 0 (or -0): the 3D settings that the planar run did not have are
/// left out of its documents then, which keeps them byte for byte what they were.
pub(crate) fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// Per-throw motor noise, each value checked as it is set. The default is no noise
/// (every σ 0, ρ = 0), Gaussian, c = [`DEFAULT_TIMING_CORRECTION`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Noise {
    sigma_time_s: f64,
    sigma_speed_m_s: f64,
    sigma_angle_deg: f64,
    #[serde(skip)]
    sigma_angle_rad: f64,
    #[serde(skip_serializing_if = "is_zero")]
    sigma_azimuth_deg: f64,
    #[serde(skip)]
    sigma_azimuth_rad: f64,
    speed_angle_correlation: f64,
    distribution: Distribution,
    timing_correction: f64,
}

impl Default for Noise {
    fn default() -> Self {
        Self {
            sigma_time_s: 0.0,
            sigma_speed_m_s: 0.0,
            sigma_angle_deg: 0.0,
            sigma_angle_rad: 0.0,
            sigma_azimuth_deg: 0.0,
            sigma_azimuth_rad: 0.0,
            speed_angle_correlation: 0.0,
            distribution: Distribution::Gaussian,
            timing_correction: DEFAULT_TIMING_CORRECTION,
        }
    }
}

impl Noise {
    /// With release time σ_t, s ([`Param::SigmaTime`]).
    pub fn with_sigma_time_s(mut self, v: f64) -> Result<Self, ParamError> {
        self.sigma_time_s = Param::SigmaTime.check(v)?;
        Ok(self)
    }

    /// With launch speed σ_u, m/s ([`Param::SigmaSpeed`]).
    pub fn with_sigma_speed_m_s(mut self, v: f64) -> Result<Self, ParamError> {
        self.sigma_speed_m_s = Param::SigmaSpeed.check(v)?;
        Ok(self)
    }

    /// With launch angle σ_θ, degrees ([`Param::SigmaAngle`]).
    pub fn with_sigma_angle_deg(mut self, v: f64) -> Result<Self, ParamError> {
        self.sigma_angle_deg = Param::SigmaAngle.check(v)?;
        self.sigma_angle_rad = v.to_radians();
        Ok(self)
    }

    /// With launch azimuth σ_φ, degrees ([`Param::SigmaAzimuth`]).
    pub fn with_sigma_azimuth_deg(mut self, v: f64) -> Result<Self, ParamError> {
        self.sigma_azimuth_deg = Param::SigmaAzimuth.check(v)?;
        self.sigma_azimuth_rad = v.to_radians();
        Ok(self)
    }

    /// With correlation ρ of the speed and angle errors ([`Param::SpeedAngleCorrelation`]).
    pub fn with_speed_angle_correlation(mut self, v: f64) -> Result<Self, ParamError> {
        self.speed_angle_correlation = Param::SpeedAngleCorrelation.check(v)?;
        Ok(self)
    }

    /// With this distribution (Student-t's ν: [`Param::StudentTNu`]).
    pub fn with_distribution(mut self, d: Distribution) -> Result<Self, ParamError> {
        if let Distribution::StudentT { nu } = d {
            Param::StudentTNu.check(nu)?;
        }
        self.distribution = d;
        Ok(self)
    }

    /// With corrected fraction c of the last catch timing error
    /// ([`Param::TimingCorrection`]): 1 = independent release errors, 0 = a late catch
    /// delays the rethrow as much, above 1 over-corrects.
    pub fn with_timing_correction(mut self, v: f64) -> Result<Self, ParamError> {
        self.timing_correction = Param::TimingCorrection.check(v)?;
        Ok(self)
    }

    /// With one level set, in its parameter's unit.
    pub fn with_level(self, level: Level, v: f64) -> Result<Self, ParamError> {
        match level {
            Level::SigmaTime => self.with_sigma_time_s(v),
            Level::SigmaSpeed => self.with_sigma_speed_m_s(v),
            Level::SigmaAngle => self.with_sigma_angle_deg(v),
            Level::SigmaAzimuth => self.with_sigma_azimuth_deg(v),
        }
    }

    /// Release time σ_t, s.
    pub fn sigma_time_s(&self) -> f64 {
        self.sigma_time_s
    }

    /// Launch speed σ_u, m/s.
    pub fn sigma_speed_m_s(&self) -> f64 {
        self.sigma_speed_m_s
    }

    /// Launch angle σ_θ, degrees.
    pub fn sigma_angle_deg(&self) -> f64 {
        self.sigma_angle_deg
    }

    /// Launch angle σ_θ, radians.
    pub fn sigma_angle_rad(&self) -> f64 {
        self.sigma_angle_rad
    }

    /// Launch azimuth σ_φ, degrees.
    pub fn sigma_azimuth_deg(&self) -> f64 {
        self.sigma_azimuth_deg
    }

    /// Launch azimuth σ_φ, radians.
    pub fn sigma_azimuth_rad(&self) -> f64 {
        self.sigma_azimuth_rad
    }

    /// Correlation ρ of the speed and angle errors.
    pub fn speed_angle_correlation(&self) -> f64 {
        self.speed_angle_correlation
    }

    /// The distribution.
    pub fn distribution(&self) -> Distribution {
        self.distribution
    }

    /// Corrected fraction c of the last catch timing error.
    pub fn timing_correction(&self) -> f64 {
        self.timing_correction
    }
}

/// The reach radius by default, m.
pub const DEFAULT_REACH_RADIUS_M: f64 = 0.1;
/// The ball radius for collisions where neither the criteria nor the model give one, m
/// (a 65 mm beanbag).
pub const DEFAULT_BALL_RADIUS_M: f64 = 0.0325;

/// What counts as a drop, each value checked as it is set. Defaults: reach radius
/// [`DEFAULT_REACH_RADIUS_M`], the model's ball radius
/// ([`FlightModel::ball_radius_m`]) else [`DEFAULT_BALL_RADIUS_M`], minimal phase
/// fraction 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Criteria {
    reach_radius_m: f64,
    ball_radius_m: Option<f64>,
    min_phase_fraction: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Self {
            reach_radius_m: DEFAULT_REACH_RADIUS_M,
            ball_radius_m: None,
            min_phase_fraction: 0.0,
        }
    }
}

impl Criteria {
    /// With the largest distance from the planned catch point a hand can reach, m
    /// ([`Param::ReachRadius`]).
    pub fn with_reach_radius_m(mut self, v: f64) -> Result<Self, ParamError> {
        self.reach_radius_m = Param::ReachRadius.check(v)?;
        Ok(self)
    }

    /// With the ball radius for collisions, m ([`Param::BallRadius`]), instead of the
    /// model's.
    pub fn with_ball_radius_m(mut self, v: f64) -> Result<Self, ParamError> {
        self.ball_radius_m = Some(Param::BallRadius.check(v)?);
        Ok(self)
    }

    /// With the minimal fraction m of the nominal vacant time and dwell a hand needs
    /// ([`Param::MinPhaseFraction`]).
    pub fn with_min_phase_fraction(mut self, v: f64) -> Result<Self, ParamError> {
        self.min_phase_fraction = Param::MinPhaseFraction.check(v)?;
        Ok(self)
    }

    /// Reach radius, m.
    pub fn reach_radius_m(&self) -> f64 {
        self.reach_radius_m
    }

    /// Ball radius, m, if set (else the model's, else [`DEFAULT_BALL_RADIUS_M`]).
    pub fn ball_radius_m(&self) -> Option<f64> {
        self.ball_radius_m
    }

    /// Minimal phase fraction.
    pub fn min_phase_fraction(&self) -> f64 {
        self.min_phase_fraction
    }
}

/// Why a trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Hash)]
#[serde(rename_all = "snake_case")]
pub enum Cause {
    /// The ball landed out of reach (or the throw left the model's range).
    Reach = 0,
    /// The ball arrived while the catching hand was not free.
    HandBusy = 1,
    /// Two balls in flight touched.
    Collision = 2,
}

impl std::fmt::Display for Cause {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Cause::Reach => "reach",
            Cause::HandBusy => "hand busy",
            Cause::Collision => "collision",
        })
    }
}

/// "K trials × N throws (× P points) is T throws in all, more than the limit of L".
fn work_text(trials: u64, throws: u64, points: u64, limit: u128) -> String {
    let all = trials as u128 * throws as u128 * points as u128;
    let points = if points > 1 {
        format!(" × {points} points")
    } else {
        String::new()
    };
    format!(
        "{trials} trials × {throws} throws{points} is {all} throws in all, more than the limit of {limit}"
    )
}

/// K × N × points against the limit.
fn check_work(
    limit: Option<u128>,
    trials: u64,
    throws: u64,
    points: u64,
) -> Result<(), NoiseError> {
    match limit {
        Some(limit) if trials as u128 * throws as u128 * points as u128 > limit => {
            Err(NoiseError::TooMuchWork {
                trials,
                throws,
                points,
                limit,
            })
        }
        _ => Ok(()),
    }
}

/// One planned throw, ready to perturb.
#[derive(Clone, Debug)]
pub(crate) struct Planned {
    pub label: String,
    pub value: u32,
    pub beat: u64,
    pub hand: u8,
    pub catch_hand: u8,
    pub flight_time_s: f64,
    /// The nominal launch in its vertical plane.
    pub launch: Launch,
    /// Its horizontal direction (cos φ, sin φ) in the (x, z) plane.
    pub direction: [f64; 2],
    /// The throw point and the planned catch point, m.
    pub from_m: [f64; 3],
    pub to_m: [f64; 3],
    /// The catch height relative to the release, m.
    pub catch_height_m: f64,
    pub shape: usize,
}

/// One release event: a hand at a beat of the hand period, and the planned throws it
/// makes (indices into `planned`).
#[derive(Clone, Debug)]
pub(crate) struct Event {
    pub beat: u64,
    pub hand: u8,
    pub throws: Vec<usize>,
}

/// Trials K by default.
pub const DEFAULT_TRIALS: u64 = 1000;
/// Throws per trial N by default.
pub const DEFAULT_THROWS: u64 = 1000;
/// The seed by default.
pub const DEFAULT_SEED: u64 = 1;
/// Most throws a run (K × N, times the points of a sweep) may fly by default: 10^10,
/// about an hour on two cores. [`Builder::work_limit`] raises or lifts it.
pub const DEFAULT_WORK_LIMIT: u128 = 10_000_000_000;

/// The slice `I/N` (text such as `"2/8"`): two whole numbers; whether slice I of N
/// exists is [`MonteCarlo::slice`]'s to say ([`NoiseError::NoSuchShard`]).
///
/// ```
/// use cascade::noise::{parse_shard, NoiseError};
/// assert_eq!(parse_shard(" 2/8").unwrap(), (2, 8));
/// assert!(matches!(parse_shard("-1/2"), Err(NoiseError::ShardSpec { .. })));
/// ```
pub fn parse_shard(spec: &str) -> Result<(u64, u64), NoiseError> {
    let bad = || NoiseError::ShardSpec {
        spec: spec.chars().take(40).collect(),
    };
    let (i, n) = spec.split_once('/').ok_or_else(bad)?;
    match (i.trim().parse(), n.trim().parse()) {
        (Ok(i), Ok(n)) => Ok((i, n)),
        _ => Err(bad()),
    }
}

/// The settings of a [`MonteCarlo`] run; [`build`](Builder::build) checks them against
/// a pattern. Defaults: no noise ([`Noise::default`]), [`Criteria::default`],
/// [`DEFAULT_TRIALS`] trials of [`DEFAULT_THROWS`] throws, seed [`DEFAULT_SEED`], the
/// current rayon pool's threads, and the model described by its name and gravity.
#[derive(Clone, Debug)]
pub struct Builder {
    noise: Noise,
    criteria: Criteria,
    trials: u64,
    throws: u64,
    seed: u64,
    threads: Option<usize>,
    model_description: Option<serde_json::Map<String, serde_json::Value>>,
    work_limit: Option<u128>,
}

impl Default for Builder {
    fn default() -> Self {
        Self {
            noise: Noise::default(),
            criteria: Criteria::default(),
            trials: DEFAULT_TRIALS,
            throws: DEFAULT_THROWS,
            seed: DEFAULT_SEED,
            threads: None,
            model_description: None,
            work_limit: Some(DEFAULT_WORK_LIMIT),
        }
    }
}

impl Builder {
    /// The noise.
    pub fn noise(mut self, noise: Noise) -> Self {
        self.noise = noise;
        self
    }

    /// What counts as a drop.
    pub fn criteria(mut self, criteria: Criteria) -> Self {
        self.criteria = criteria;
        self
    }

    /// Trials K of the whole run ([`Param::Trials`], checked by `build`).
    pub fn trials(mut self, k: u64) -> Self {
        self.trials = k;
        self
    }

    /// Throws per trial N ([`Param::Throws`], checked by `build`).
    pub fn throws(mut self, n: u64) -> Self {
        self.throws = n;
        self
    }

    /// The seed of the random streams.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Worker threads ([`Param::Threads`], checked by `build`); None (the default) runs
    /// on the current rayon pool. The results do not depend on it.
    pub fn threads(mut self, threads: Option<usize>) -> Self {
        self.threads = threads;
        self
    }

    /// The most throws a run may fly in all (K × N, times the points of a sweep):
    /// [`DEFAULT_WORK_LIMIT`] by default, None for no limit. Beyond it `build` (or
    /// `sweep`) refuses with [`NoiseError::TooMuchWork`].
    pub fn work_limit(mut self, limit: Option<u128>) -> Self {
        self.work_limit = limit;
        self
    }

    /// How the run's [`Parameters`] describe the flight model (a JSON object, compared
    /// when shards are merged); by default `{"gravity_m_s2": g, "model": name}`.
    pub fn model_description(mut self, d: serde_json::Map<String, serde_json::Value>) -> Self {
        self.model_description = Some(d);
        self
    }

    /// Checks K, N and the threads, prepares every planned throw of `juggle`, and checks
    /// that the pattern survives 2 hand periods plus its largest throw without noise
    /// (else [`NoiseError::NominalFailure`]: the pattern itself collides or cannot be
    /// caught).
    pub fn build<M: FlightModel + Clone>(
        &self,
        juggle: &Juggle<M>,
    ) -> Result<MonteCarlo<M>, NoiseError> {
        if juggle.plans().iter().any(|p| p.bounce.is_some()) {
            return Err(NoiseError::NotModelled("bounced throws"));
        }
        let timing = juggle.timing();
        if juggle
            .plans()
            .iter()
            .any(|p| timing.release_lead_s(p.value) > 0.0)
        {
            return Err(NoiseError::NotModelled("1s thrown early"));
        }
        MonteCarlo::prepare(self, juggle, juggle.model().clone())
    }
}

/// A Monte Carlo run: the pattern, the noise, the criteria, K, N and the seed. Generic
/// over the flight model, which it uses through [`FlightModel`] only.
#[derive(Clone, Debug)]
pub struct MonteCarlo<M: FlightModel + Clone = Model> {
    pub(crate) model: M,
    pub(crate) beat_s: f64,
    pub(crate) dwell_s: f64,
    pub(crate) hand_period: u64,
    pub(crate) max_value: u64,
    pub(crate) planned: Vec<Planned>,
    pub(crate) events: Vec<Event>,
    pub(crate) shapes: Vec<Shape>,
    pub(crate) noise: Noise,
    pub(crate) criteria: Criteria,
    /// The ball radius in force (the criteria's, the model's or the default).
    pub(crate) ball_radius_m: f64,
    pub(crate) trials: u64,
    pub(crate) throws: u64,
    pub(crate) seed: u64,
    pub(crate) threads: Option<usize>,
    pub(crate) work_limit: Option<u128>,
    pub(crate) parameters: Parameters,
}

impl MonteCarlo {
    /// The settings, with their defaults ([`Builder`]).
    pub fn builder() -> Builder {
        Builder::default()
    }
}

impl<M: FlightModel + Clone> MonteCarlo<M> {
    fn prepare(b: &Builder, juggle: &Juggle<M>, model: M) -> Result<Self, NoiseError> {
        Param::Trials.check(b.trials as f64)?;
        Param::Throws.check(b.throws as f64)?;
        if let Some(t) = b.threads {
            Param::Threads.check(t as f64)?;
        }
        check_work(b.work_limit, b.trials, b.throws, 1)?;
        let ball_radius_m = b
            .criteria
            .ball_radius_m
            .or(model.ball_radius_m())
            .unwrap_or(DEFAULT_BALL_RADIUS_M);
        let hands = juggle.hands();
        let mut planned = Vec::new();
        let mut shapes = Vec::new();
        for p in juggle.plans() {
            let Some(launch) = juggle.launch_of(p) else {
                continue;
            };
            let err = |source| NoiseError::Flight {
                value: p.value,
                source: Box::new(source),
            };
            let planar = *launch.planar();
            let h = p.to_m[1] - p.from_m[1];
            let f = fly(&model, &planar, h).map_err(err)?;
            shapes.push(Shape::new(&model, &planar, h, &f).map_err(err)?);
            planned.push(Planned {
                label: p.label.clone(),
                value: p.value,
                beat: p.beat,
                hand: p.hand,
                catch_hand: p.catch_hand,
                flight_time_s: p.flight_time_s,
                launch: planar,
                direction: launch.direction(),
                from_m: p.from_m,
                to_m: p.to_m,
                catch_height_m: h,
                shape: shapes.len() - 1,
            });
        }
        if planned.is_empty() {
            return Err(NoiseError::NoThrows);
        }
        let mut events: Vec<Event> = Vec::new();
        for (i, p) in planned.iter().enumerate() {
            match events
                .iter_mut()
                .find(|e| e.beat == p.beat && e.hand == p.hand)
            {
                Some(e) => e.throws.push(i),
                None => events.push(Event {
                    beat: p.beat,
                    hand: p.hand,
                    throws: vec![i],
                }),
            }
        }
        events.sort_by_key(|e| (e.beat, e.hand));
        let timing = juggle.timing();
        let (noise, criteria) = (b.noise, b.criteria);
        let model_description = b.model_description.clone().unwrap_or_else(|| {
            let mut m = serde_json::Map::new();
            m.insert("gravity_m_s2".into(), model.gravity_m_s2().into());
            m.insert("model".into(), model.name().into());
            m
        });
        let parameters = Parameters {
            ball_radius_m,
            beat_s: timing.beat_s(),
            catch_height_m: hands.catch_height_m(),
            catch_offset_m: hands.catch_offset_m(),
            depth_offset_m: hands.depth_offset_m(),
            distribution: noise.distribution,
            dwell_ratio: timing.dwell_ratio(),
            dwell_s: timing.dwell_s(),
            hand_separation_m: hands.separation_m(),
            min_phase_fraction: criteria.min_phase_fraction,
            model: model_description,
            pattern: juggle.siteswap().text().to_string(),
            reach_radius_m: criteria.reach_radius_m,
            seed: b.seed,
            sigma_angle_deg: noise.sigma_angle_deg,
            sigma_azimuth_deg: noise.sigma_azimuth_deg,
            sigma_speed_m_s: noise.sigma_speed_m_s,
            sigma_time_s: noise.sigma_time_s,
            speed_angle_correlation: noise.speed_angle_correlation,
            throws: b.throws,
            timing_correction: noise.timing_correction,
            trials: b.trials,
            vacant_s: timing.vacant_s(),
        };
        let mc = Self {
            model,
            beat_s: timing.beat_s(),
            dwell_s: timing.dwell_s(),
            hand_period: juggle.siteswap().hand_period(),
            max_value: planned.iter().map(|p| p.value as u64).max().unwrap_or(1),
            planned,
            events,
            shapes,
            noise,
            criteria: Criteria {
                ball_radius_m: Some(ball_radius_m),
                ..criteria
            },
            ball_radius_m,
            trials: b.trials,
            throws: b.throws,
            seed: b.seed,
            threads: b.threads,
            work_limit: b.work_limit,
            parameters,
        };
        // the nominal pattern: no noise, long enough to reach its steady state
        let per_period = mc.planned.len() as u64;
        let horizon = per_period * (2 + (mc.max_value + 2).div_ceil(mc.hand_period));
        let quiet = Self {
            noise: Noise::default(),
            throws: horizon,
            ..mc.clone()
        };
        let out = quiet.trial_with(0, None);
        if let Some(cause) = out.cause {
            return Err(NoiseError::NominalFailure {
                cause,
                throw: out.completed,
                hint: match cause {
                    Cause::Collision => "the balls touch on their nominal paths: lower the ball radius or widen the hands",
                    Cause::Reach => "the planned landing is outside the reach radius",
                    Cause::HandBusy => "the planned catch is outside the hand's window",
                },
            });
        }
        Ok(mc)
    }

    /// Trials K of the whole run.
    pub fn trials(&self) -> u64 {
        self.trials
    }

    /// Throws per trial N.
    pub fn throws(&self) -> u64 {
        self.throws
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The noise.
    pub fn noise(&self) -> &Noise {
        &self.noise
    }

    /// The criteria (with the ball radius in force).
    pub fn criteria(&self) -> &Criteria {
        &self.criteria
    }

    /// The run's parameters, as its shards and result record them.
    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// The same run with other noise (the nominal pattern does not depend on it).
    fn with_noise(&self, noise: Noise) -> Self {
        let mut mc = self.clone();
        mc.noise = noise;
        let p = &mut mc.parameters;
        p.sigma_time_s = noise.sigma_time_s;
        p.sigma_speed_m_s = noise.sigma_speed_m_s;
        p.sigma_angle_deg = noise.sigma_angle_deg;
        p.sigma_azimuth_deg = noise.sigma_azimuth_deg;
        p.speed_angle_correlation = noise.speed_angle_correlation;
        p.distribution = noise.distribution;
        p.timing_correction = noise.timing_correction;
        mc
    }

    /// Empty totals with this run's histogram edges (timing over ±2 beats, landing over
    /// ±4 reach radii).
    pub fn empty_totals(&self) -> Totals {
        let b = self.beat_s;
        let r = self.criteria.reach_radius_m;
        Totals::new(
            self.throws,
            Histogram::new(-2.0 * b, 2.0 * b),
            Histogram::new(-4.0 * r, 4.0 * r),
        )
    }

    /// One trial, by index.
    pub fn trial(&self, index: u64) -> TrialOutcome {
        self.trial_with(index, None)
    }

    /// Runs trials `range` on the current rayon pool and adds them up; `progress` (if
    /// given) is incremented once per finished trial. The result depends on the seed and
    /// the range only.
    pub fn run_trials(&self, range: Range<u64>, progress: Option<&AtomicU64>) -> Totals {
        #[cfg(feature = "native")]
        use rayon::prelude::*;
        #[cfg(feature = "native")]
        let trials = range.into_par_iter();
        // without threads: the same fold and reduce, on this thread, in one piece
        #[cfg(not(feature = "native"))]
        let trials = Some(range).into_iter().map(|r| {
            r.fold(self.empty_totals(), |mut acc, i| {
                self.trial_with(i, Some(&mut acc));
                if let Some(p) = progress {
                    p.fetch_add(1, Ordering::Relaxed);
                }
                acc
            })
        });
        #[cfg(not(feature = "native"))]
        return trials.fold(self.empty_totals(), |mut a, b| {
            a.merge(&b);
            a
        });
        #[cfg(feature = "native")]
        trials
            .fold(
                || self.empty_totals(),
                |mut acc, i| {
                    self.trial_with(i, Some(&mut acc));
                    if let Some(p) = progress {
                        p.fetch_add(1, Ordering::Relaxed);
                    }
                    acc
                },
            )
            .reduce(
                || self.empty_totals(),
                |mut a, b| {
                    a.merge(&b);
                    a
                },
            )
    }

    /// Runs `f` on the builder's threads (or the current pool).
    fn in_pool<T: Send>(&self, f: impl FnOnce() -> T + Send) -> Result<T, NoiseError> {
        match self.threads {
            None => Ok(f()),
            #[cfg(not(feature = "native"))]
            Some(_) => Ok(f()),
            #[cfg(feature = "native")]
            Some(n) => Ok(rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| NoiseError::Threads(e.to_string()))?
                .install(f)),
        }
    }

    /// Slice `index` of `count` of the K trials: \[I·K/N, (I+1)·K/N).
    pub fn slice(&self, index: u64, count: u64) -> Result<Slice, NoiseError> {
        if index >= count {
            return Err(NoiseError::NoSuchShard { index, count });
        }
        Ok(Slice::of(self.trials, index, count))
    }

    /// Runs slice `index` of `count` of the trials ([`slice`](Self::slice)) into a
    /// [`Shard`]; `progress` counts its finished trials.
    ///
    /// The shard is returned as its document reads back: the JSON reader (serde_json's
    /// default float parsing, which can differ from the written value in the last bit)
    /// has been applied to its floats once, as it always was. So the shard is what a
    /// shard file holds, the whole run ([`run`](Self::run)) is the merge of its one
    /// shard, and merged shards equal the whole run whether they were read from files or
    /// not. (Integers are exact either way.)
    pub fn run_shard(
        &self,
        index: u64,
        count: u64,
        progress: Option<&AtomicU64>,
    ) -> Result<Shard, NoiseError> {
        let slice = self.slice(index, count)?;
        let totals = self.in_pool(|| self.run_trials(slice.trials(), progress))?;
        let shard = Shard::new(
            self.parameters.clone(),
            self.first_order_bounds(),
            slice,
            totals,
        );
        Ok(Shard::from_json(&shard.to_json(), "the run's shard")?)
    }

    /// Runs all K trials: the merge of the one shard 0/1 ([`run_shard`](Self::run_shard)).
    pub fn run(&self, progress: Option<&AtomicU64>) -> Result<Run, NoiseError> {
        Ok(merge(&[self.run_shard(0, 1, progress)?])?)
    }

    /// Runs all K trials at each of `values` of `level` (the other levels as built),
    /// after checking every value; `progress` counts the finished trials of all points
    /// (K per point). The bounds are those of the first value's noise without release
    /// time σ.
    pub fn sweep(
        &self,
        level: Level,
        values: &[f64],
        progress: Option<&AtomicU64>,
    ) -> Result<Sweep, NoiseError> {
        check_work(
            self.work_limit,
            self.trials,
            self.throws,
            values.len() as u64,
        )?;
        let noises = values
            .iter()
            .map(|&v| self.noise.with_level(level, v))
            .collect::<Result<Vec<_>, _>>()?;
        let first = noises.first().copied().unwrap_or(self.noise);
        let first_order_bounds = self.bounds_with(&Noise {
            sigma_time_s: 0.0,
            ..first
        });
        let points = self.in_pool(|| {
            noises
                .iter()
                .zip(values)
                .map(|(&noise, &v)| {
                    let t = self.with_noise(noise).run_trials(0..self.trials, progress);
                    SweepPoint::new(v, &t)
                })
                .collect()
        })?;
        Ok(Sweep {
            first_order_bounds,
            parameters: self.parameters.clone(),
            sweep: SweepSeries {
                parameter: level,
                points,
            },
        })
    }

    /// The paper's first-order bounds for each distinct planned throw, beside the noise.
    pub fn first_order_bounds(&self) -> Vec<ThrowBounds> {
        self.bounds_with(&self.noise)
    }

    fn bounds_with(&self, noise: &Noise) -> Vec<ThrowBounds> {
        let g = self.model.gravity_m_s2();
        let mut out: Vec<ThrowBounds> = Vec::new();
        for p in &self.planned {
            if out.iter().any(|b| b.throw == p.label) {
                continue;
            }
            let fo = FirstOrder::of(g, self.beat_s, &p.launch);
            let sig = [
                noise.sigma_time_s,
                noise.sigma_speed_m_s,
                noise.sigma_angle_rad,
            ];
            let bound = [fo.timing_s, fo.speed_m_s, fo.angle_rad];
            let ratio: [Option<f64>; 3] =
                std::array::from_fn(|i| (sig[i] > 0.0).then(|| bound[i] / sig[i]));
            out.push(ThrowBounds {
                throw: p.label.clone(),
                speed_m_s: p.launch.speed_m_s(),
                angle_deg: p.launch.angle_deg(),
                first_order: fo,
                bound_over_sigma: ratio,
                single_error_exceeds: ratio.map(|r| r.map_or(0.0, |z| 2.0 * normal_cdf(-z))),
            });
        }
        out
    }
}
