//! Motor noise: Monte Carlo survival of a juggling pattern.
//!
//! The paper (§4.2) bounds single perturbations to first order and recommends explicit
//! stochastic perturbations to assess long-term stability; this module does it. K
//! independent trials each juggle up to N throws of a [`Juggle`] with random errors on
//! every throw, and stop at the first failure.
//!
//! # Noise model ([`Noise`])
//! Throw j of the pattern (nominal release at its beat B: t = B·b, nominal launch u0, θ
//! from the pattern's plan) is released at t + e and launched with u0 + δu at θ + δθ:
//! - δu = σ_u z₁, δθ = σ_θ (ρ z₁ + √(1 - ρ²) z₂): speed and angle errors with correlation
//!   ρ; all balls thrown by one hand at one beat (a multiplex) share one release time;
//! - the release error e = (1 - c)·e_catch + σ_t z₀, where e_catch is the catch timing
//!   error of the ball being thrown (the latest one for a multiplex; 0 for a ball that
//!   starts in the hand) and c is the corrected fraction. c = 1 (the default) is a
//!   juggler with a perfect metronome: every release error is independent and errors never
//!   accumulate. c = 0 keeps the dwell: a ball caught late is thrown late by as much, and
//!   errors random-walk along each ball's orbit. 1 < c < 2 over-corrects, which gives the
//!   negative lag-one correlation of catch timing measured in jugglers;
//! - z₀, z₁, z₂ are independent standard normals ([`Distribution::Gaussian`]), or
//!   Student-t with ν > 2 degrees of freedom scaled to unit variance, so σ keeps its
//!   meaning ([`Distribution::StudentT`]; z₁ and z₂ share the χ² draw, so the pair is a
//!   bivariate t with the same correlation).
//!
//! # Failure rules ([`Criteria`]), each counted separately ([`Cause`])
//! - **reach**: the ball lands (back at release height) farther than the reach radius
//!   from the planned catch point. A throw the noise pushes out of the model's range
//!   counts here too: u ≤ 0, θ ≤ 0 or θ ≥ 180° (thrown down), or a flight the model
//!   cannot fly. An angle above 90° is flown mirrored (backwards), which is where such a
//!   ball goes.
//! - **hand busy**: the catching hand is free from its previous release to its next one
//!   (the rethrow of this ball). With the actual (noisy) release times r_prev and r_next,
//!   a catch at time c must satisfy c ≥ r_prev + m·V_nom and c ≤ r_next - m·D, where D is
//!   the dwell, V_nom the nominal time from the hand's previous release to this catch
//!   (the vacant time V = 2b - D in a vanilla pattern) and m the minimal fraction of
//!   each phase the hand needs (default 0: the hand need only be empty). With m = 0 and
//!   dwell ratio 0.5 (D = V = b) a single late or early ball may be off by just under one
//!   beat either way: the paper's timing bound abs(δt) < Δt. A tolerance of 1 ns absorbs
//!   rounding, so the nominal pattern never fails.
//! - **collision**: two balls in flight at the same time come closer than twice the
//!   ball radius (see `shape.rs` for the path model and the closest-approach search:
//!   exact without air). Pairs are checked for throws whose catches are at most 4 beats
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
//! ```
//! use cascade::flight::{Ideal, Model};
//! use cascade::noise::{Criteria, MonteCarlo, Noise};
//! use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
//! use cascade::pattern::siteswap::Siteswap;
//! let model = Model::Ideal(Ideal::new(9.81).unwrap());
//! let timing = Timing::new(0.25, Dwell::Ratio(0.5)).unwrap();
//! let juggle = Juggle::new(Siteswap::parse("3").unwrap().validate().unwrap(), timing, Hands::default(), model).unwrap();
//! let noise = Noise { sigma_time_s: 0.02, ..Noise::default() };
//! let mc = MonteCarlo::new(&juggle, noise, Criteria::default(), 100, 1).unwrap();
//! let totals = mc.run(0..200, None);
//! assert_eq!(totals.trials, 200);
//! assert_eq!(totals.survival()[0], 1.0);
//! ```

mod rng;
mod shape;
mod stats;
mod trial;

pub use stats::{normal_cdf, Histogram, Totals, BINS, QUANTUM};
pub use trial::TrialOutcome;

use crate::flight::{FlightModel, Launch, Model};
use crate::pattern::juggle::Juggle;
use crate::stability::FirstOrder;
use serde::Serialize;
use shape::Shape;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};
use thiserror::Error;

/// Why a Monte Carlo run cannot be set up.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum NoiseError {
    /// A parameter is out of range.
    #[error("{name} must be {range}, got {value}")]
    InvalidParameter {
        /// The parameter, with its unit.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        range: &'static str,
    },
    /// The pattern has no throws.
    #[error("the pattern has no throws to perturb")]
    NoThrows,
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
        /// The model's error.
        source: crate::flight::FlightError,
    },
}

/// The distribution of the unit random errors.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Distribution {
    /// Standard normal.
    Gaussian,
    /// Student-t with `nu` > 2 degrees of freedom, scaled to unit variance.
    StudentT {
        /// Degrees of freedom ν.
        nu: f64,
    },
}

/// Per-throw motor noise. All standard deviations default to 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Noise {
    /// Release time σ_t, s (≥ 0).
    pub sigma_time_s: f64,
    /// Launch speed σ_u, m/s (≥ 0).
    pub sigma_speed_m_s: f64,
    /// Launch angle σ_θ, rad (≥ 0).
    pub sigma_angle_rad: f64,
    /// Correlation ρ of speed and angle errors, in (-1, 1); default 0.
    pub speed_angle_correlation: f64,
    /// The distribution; default Gaussian.
    pub distribution: Distribution,
    /// Corrected fraction c of the last catch timing error, in \[0, 2); default 1
    /// (independent release errors).
    pub timing_correction: f64,
}

impl Default for Noise {
    fn default() -> Self {
        Self {
            sigma_time_s: 0.0,
            sigma_speed_m_s: 0.0,
            sigma_angle_rad: 0.0,
            speed_angle_correlation: 0.0,
            distribution: Distribution::Gaussian,
            timing_correction: 1.0,
        }
    }
}

/// What counts as a drop.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Criteria {
    /// Largest distance from the planned catch point a hand can reach, m (> 0; default 0.1).
    pub reach_radius_m: f64,
    /// Ball radius for collisions, m (> 0; default 0.0325, a 65 mm beanbag).
    pub ball_radius_m: f64,
    /// Minimal fraction m of the nominal vacant time and dwell a hand needs, in \[0, 1);
    /// default 0.
    pub min_phase_fraction: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Self {
            reach_radius_m: 0.1,
            ball_radius_m: 0.0325,
            min_phase_fraction: 0.0,
        }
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

/// The paper's first-order bounds (§4.2) for one planned throw of the pattern, beside
/// the noise: the bound in standard deviations and the chance that one Gaussian error
/// alone exceeds it, 2Φ(-bound/σ).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThrowBounds {
    /// The throw as written.
    pub throw: String,
    /// Its nominal launch speed, m/s.
    pub speed_m_s: f64,
    /// Its nominal launch angle, degrees.
    pub angle_deg: f64,
    /// The bounds g Δt/(2 sinθ), g Δt/(2 u0 cosθ) and Δt.
    pub first_order: FirstOrder,
    /// Bound / σ for time, speed and angle (None where σ = 0).
    pub bound_over_sigma: [Option<f64>; 3],
    /// 2Φ(-bound/σ) for time, speed and angle (0 where σ = 0).
    pub single_error_exceeds: [f64; 3],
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
    pub launch: Launch,
    pub throw_x_m: f64,
    pub catch_x_m: f64,
    /// +1 toward +x, -1 toward -x.
    pub dir: f64,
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

/// A Monte Carlo run: the pattern, the noise, the criteria, N and the seed.
#[derive(Clone, Debug)]
pub struct MonteCarlo {
    pub(crate) model: Model,
    pub(crate) beat_s: f64,
    pub(crate) dwell_s: f64,
    pub(crate) hand_period: u64,
    pub(crate) max_value: u64,
    pub(crate) planned: Vec<Planned>,
    pub(crate) events: Vec<Event>,
    pub(crate) shapes: Vec<Shape>,
    pub(crate) noise: Noise,
    pub(crate) criteria: Criteria,
    pub(crate) throws: u64,
    pub(crate) seed: u64,
}

fn check(name: &'static str, v: f64, ok: bool, range: &'static str) -> Result<f64, NoiseError> {
    if v.is_finite() && ok {
        Ok(v)
    } else {
        Err(NoiseError::InvalidParameter {
            name,
            value: v,
            range,
        })
    }
}

/// Most throws per trial.
pub const MAX_THROWS: u64 = 100_000_000;

impl MonteCarlo {
    /// Validates the parameters, prepares every planned throw, and checks that the
    /// pattern survives 2 hand periods plus its largest throw without noise (else
    /// [`NoiseError::NominalFailure`]: the pattern itself collides or cannot be caught).
    pub fn new(
        juggle: &Juggle,
        noise: Noise,
        criteria: Criteria,
        throws: u64,
        seed: u64,
    ) -> Result<Self, NoiseError> {
        check(
            "σ of the release time (s)",
            noise.sigma_time_s,
            noise.sigma_time_s >= 0.0,
            ">= 0 and finite",
        )?;
        check(
            "σ of the launch speed (m/s)",
            noise.sigma_speed_m_s,
            noise.sigma_speed_m_s >= 0.0,
            ">= 0 and finite",
        )?;
        check(
            "σ of the launch angle (rad)",
            noise.sigma_angle_rad,
            noise.sigma_angle_rad >= 0.0,
            ">= 0 and finite",
        )?;
        let rho = noise.speed_angle_correlation;
        check(
            "speed-angle correlation",
            rho,
            rho > -1.0 && rho < 1.0,
            "in (-1, 1)",
        )?;
        let c = noise.timing_correction;
        check("timing correction", c, (0.0..2.0).contains(&c), "in [0, 2)")?;
        if let Distribution::StudentT { nu } = noise.distribution {
            check(
                "Student-t degrees of freedom ν",
                nu,
                nu > 2.0,
                "> 2 (finite variance) and finite",
            )?;
        }
        let r = criteria.reach_radius_m;
        check("reach radius (m)", r, r > 0.0, "> 0 and finite")?;
        let br = criteria.ball_radius_m;
        check("ball radius (m)", br, br > 0.0, "> 0 and finite")?;
        let m = criteria.min_phase_fraction;
        check(
            "minimal phase fraction",
            m,
            (0.0..1.0).contains(&m),
            "in [0, 1)",
        )?;
        if throws == 0 || throws > MAX_THROWS {
            return Err(NoiseError::InvalidParameter {
                name: "throws per trial",
                value: throws as f64,
                range: "in [1, 100000000]",
            });
        }
        let model = *juggle.model();
        let hands = juggle.hands();
        let mut planned = Vec::new();
        let mut shapes = Vec::new();
        for p in juggle.plans() {
            let Some(launch) = juggle.launch_of(p) else {
                continue;
            };
            let err = |source| NoiseError::Flight {
                value: p.value,
                source,
            };
            let f = model.flight(&launch).map_err(err)?;
            shapes.push(
                Shape::new(&model, &launch, f.flight_time_s, f.range_m, f.apex_height_m)
                    .map_err(err)?,
            );
            planned.push(Planned {
                label: p.label.clone(),
                value: p.value,
                beat: p.beat,
                hand: p.hand,
                catch_hand: p.catch_hand,
                flight_time_s: p.flight_time_s,
                launch,
                throw_x_m: hands.throw_x(p.hand),
                catch_x_m: hands.catch_x(p.catch_hand),
                dir: if p.distance_m < 0.0 { -1.0 } else { 1.0 },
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
        let mc = Self {
            model,
            beat_s: juggle.timing().beat_s(),
            dwell_s: juggle.timing().dwell_s(),
            hand_period: juggle.siteswap().hand_period(),
            max_value: planned.iter().map(|p| p.value as u64).max().unwrap_or(1),
            planned,
            events,
            shapes,
            noise,
            criteria,
            throws,
            seed,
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

    /// The criteria.
    pub fn criteria(&self) -> &Criteria {
        &self.criteria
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
    pub fn run(&self, range: Range<u64>, progress: Option<&AtomicU64>) -> Totals {
        use rayon::prelude::*;
        range
            .into_par_iter()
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

    /// The paper's first-order bounds for each distinct planned throw, beside the noise.
    pub fn first_order_bounds(&self) -> Vec<ThrowBounds> {
        let g = self.model.gravity_m_s2();
        let mut out: Vec<ThrowBounds> = Vec::new();
        for p in &self.planned {
            if out.iter().any(|b| b.throw == p.label) {
                continue;
            }
            let fo = FirstOrder::of(g, self.beat_s, &p.launch);
            let sig = [
                self.noise.sigma_time_s,
                self.noise.sigma_speed_m_s,
                self.noise.sigma_angle_rad,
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
