//! What a run and a sweep report: typed values that serialize to the JSON the command
//! line prints (keys in alphabetical order, the struct fields declared in that order).

use super::shard::{Parameters, ThrowBounds};
use super::stats::{Causes, ErrorSummary, Totals};
use crate::param::Param;
use serde::{Deserialize, Serialize, Serializer};

/// The result of a whole run (or of all its shards merged): every number is derived from
/// the integer totals, so a merged run equals the whole run exactly.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Run {
    /// Trials that failed.
    pub failed_trials: u64,
    /// Failed trials by cause.
    pub failures_by_cause: Causes,
    /// The paper's first-order bounds for each distinct planned throw.
    pub first_order_bounds: Vec<ThrowBounds>,
    /// Landing error of every flown throw along x (landing x - planned catch x), m.
    pub landing_error_m: ErrorSummary,
    /// Mean throws completed per trial, a survivor counting N.
    pub mean_throws_to_failure: Option<f64>,
    /// The fewest throws after which at most half of the trials are still running; None
    /// if more than half survive all N.
    pub median_throws_to_failure: Option<u64>,
    /// The run's parameters.
    pub parameters: Parameters,
    /// The pattern as written.
    pub pattern: String,
    /// Seed of the random streams.
    pub seed: u64,
    /// `survival[j]`: fraction of trials still running after j throws, j = 0..=N.
    pub survival: Vec<f64>,
    /// Throws per trial N.
    pub throws: u64,
    /// Catch timing error of every flown throw (actual - nominal catch time), s.
    pub timing_error_s: ErrorSummary,
    /// Trials run.
    pub trials: u64,
    #[serde(skip)]
    totals: Totals,
}

impl Run {
    pub(crate) fn new(parameters: Parameters, bounds: Vec<ThrowBounds>, t: Totals) -> Self {
        Self {
            failed_trials: t.failed(),
            failures_by_cause: t.by_cause,
            first_order_bounds: bounds,
            landing_error_m: t.landing.summary(),
            mean_throws_to_failure: t.mean_throws_to_failure(),
            median_throws_to_failure: t.median_throws_to_failure(),
            pattern: parameters.pattern.clone(),
            seed: parameters.seed,
            survival: t.survival(),
            throws: parameters.throws,
            timing_error_s: t.timing.summary(),
            trials: t.trials,
            parameters,
            totals: t,
        }
    }

    /// The exact integer totals everything above is derived from.
    pub fn totals(&self) -> &Totals {
        &self.totals
    }
}

/// The noise level a sweep varies, in the unit its parameter is given in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Level {
    /// σ of the release time, s.
    #[serde(rename = "sigma_time_s")]
    SigmaTime,
    /// σ of the launch speed, m/s.
    #[serde(rename = "sigma_speed_m_s")]
    SigmaSpeed,
    /// σ of the launch angle, degrees.
    #[serde(rename = "sigma_angle_deg")]
    SigmaAngle,
    /// σ of the launch azimuth, degrees.
    #[serde(rename = "sigma_azimuth_deg")]
    SigmaAzimuth,
}

impl Level {
    /// The parameter (name, unit and range).
    pub fn param(self) -> Param {
        match self {
            Level::SigmaTime => Param::SigmaTime,
            Level::SigmaSpeed => Param::SigmaSpeed,
            Level::SigmaAngle => Param::SigmaAngle,
            Level::SigmaAzimuth => Param::SigmaAzimuth,
        }
    }

    /// Its key in [`Parameters`] and the JSON ("sigma_time_s").
    pub fn key(self) -> &'static str {
        match self {
            Level::SigmaTime => "sigma_time_s",
            Level::SigmaSpeed => "sigma_speed_m_s",
            Level::SigmaAngle => "sigma_angle_deg",
            Level::SigmaAzimuth => "sigma_azimuth_deg",
        }
    }
}

/// One point of a sweep: the whole run at one value of the swept level.
///
/// (Fields in alphabetical order: the order of the JSON keys.)
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Trials that failed.
    pub failed_trials: u64,
    /// Failed trials by cause.
    pub failures_by_cause: Causes,
    /// Standard deviation of the landing error, m.
    pub landing_error_sd_m: Option<f64>,
    /// Mean throws completed per trial, a survivor counting N.
    pub mean_throws_to_failure: Option<f64>,
    /// Median throws to failure (None if more than half survive).
    pub median_throws_to_failure: Option<u64>,
    /// Fraction of trials that survived all N throws.
    pub survival_at_end: f64,
    /// Standard deviation of the catch timing error, s.
    pub timing_error_sd_s: Option<f64>,
    /// The level, in its parameter's unit.
    pub value: f64,
}

impl SweepPoint {
    pub(crate) fn new(value: f64, t: &Totals) -> Self {
        Self {
            failed_trials: t.failed(),
            failures_by_cause: t.by_cause,
            landing_error_sd_m: t.landing.sd(),
            mean_throws_to_failure: t.mean_throws_to_failure(),
            median_throws_to_failure: t.median_throws_to_failure(),
            survival_at_end: t.survival().last().copied().unwrap_or(0.0),
            timing_error_sd_s: t.timing.sd(),
            value,
        }
    }
}

/// The swept level and the points.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepSeries {
    /// Which level.
    pub parameter: Level,
    /// One point per value, in the order given.
    pub points: Vec<SweepPoint>,
}

/// A sweep: throws survived against one noise level, the others fixed.
///
/// Serializes as `{"first_order_bounds", "parameters", "sweep": {"parameter", "points"}}`
/// where the swept level's member of the parameters reads `"swept"`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The paper's bounds for each distinct planned throw, with the first point's noise
    /// and no release-time σ (the bound-over-σ ratios of the release time are None).
    pub first_order_bounds: Vec<ThrowBounds>,
    /// The run's parameters; the swept level's member holds the base value the sweep
    /// replaced (it serializes as `"swept"`).
    pub parameters: Parameters,
    /// The level and the points.
    pub sweep: SweepSeries,
}

impl Serialize for Sweep {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::{Error, SerializeStruct};
        let mut params = serde_json::to_value(&self.parameters).map_err(S::Error::custom)?;
        params[self.sweep.parameter.key()] = "swept".into();
        let mut st = s.serialize_struct("Sweep", 3)?;
        st.serialize_field("first_order_bounds", &self.first_order_bounds)?;
        st.serialize_field("parameters", &params)?;
        st.serialize_field("sweep", &self.sweep)?;
        st.end()
    }
}
