//! The shard document: one slice of a run's trials, with everything needed to check and
//! add it to the others, and [`merge`].
//!
//! A shard holds the run's [`Parameters`], the paper's first-order bounds, its slice
//! (index I of N, trials \[I·K/N, (I+1)·K/N)) and the integer [`Totals`] of those trials.
//! As JSON ([`Shard::to_json`]) it is one object:
//!
//! ```text
//! {"first_order_bounds": [...], "format": "cascade-montecarlo-shard",
//!  "parameters": {...}, "shard": {"count": N, "index": I, "trials_end": .., "trials_start": ..},
//!  "totals": {...}, "version": 1}
//! ```
//!
//! Keys are in alphabetical order at every level (the struct fields are declared in that
//! order), which is the layout of the documents written before the library owned them,
//! so old shard files still merge. The parameters of the 3D pattern and noise (catch
//! height, depth offsets, azimuth σ) are left out where they are 0, and read as 0 where
//! they are absent: a planar run's document is the one it has always been, byte for byte,
//! and a 3D run's differs from it.
//!
//! [`merge`] accepts a set of shards only if they come from one run (the same parameters
//! and bounds, the same N), no slice is given twice or overlaps another, together they
//! cover every trial, and each one's totals fit its slice; then it adds the integers,
//! which is exact, so the result is the whole run's to the last bit.

use super::codec;
use super::report::Run;
use super::stats::{Totals, BINS};
use super::Distribution;
use crate::stability::FirstOrder;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use thiserror::Error;

/// The `format` member of a shard document.
pub const FORMAT: &str = "cascade-montecarlo-shard";
/// The `version` member of a shard document.
pub const VERSION: u64 = 1;
/// The largest shard document read, bytes: 64 MiB. A shard holds one count per throw
/// (N ≤ 10^6, at most 21 bytes each) besides a few kilobytes, so a real one is below
/// 22 MB.
pub const MAX_SHARD_BYTES: u64 = 64 << 20;

/// Everything that defines a run: two shards belong to the same run exactly when these
/// (and the bounds derived from them) are equal.
///
/// (Fields in alphabetical order: the order of the JSON keys.)
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Ball radius for collisions, m.
    pub ball_radius_m: f64,
    /// The beat b, s.
    pub beat_s: f64,
    /// Height of the catch points above the throw points, m (left out of the document
    /// when 0, as in every planar run).
    #[serde(default, skip_serializing_if = "super::is_zero")]
    pub catch_height_m: f64,
    /// How far outside its throw point a hand catches, m.
    pub catch_offset_m: f64,
    /// Depth z of hand 0's and hand 1's points, m (left out when both are 0).
    #[serde(default, skip_serializing_if = "in_plane")]
    pub depth_offset_m: [f64; 2],
    /// The distribution of the unit errors.
    pub distribution: Distribution,
    /// Dwell ratio D/(D + V).
    pub dwell_ratio: f64,
    /// Dwell D, s.
    pub dwell_s: f64,
    /// Distance between the hands' throw points, m.
    pub hand_separation_m: f64,
    /// Minimal fraction of each phase a hand needs.
    pub min_phase_fraction: f64,
    /// The flight model, as its caller describes it (a JSON object; by default its
    /// name and gravity). Only compared, never interpreted.
    pub model: serde_json::Map<String, serde_json::Value>,
    /// The pattern as written.
    pub pattern: String,
    /// Reach radius around the planned catch point, m.
    pub reach_radius_m: f64,
    /// Seed of the random streams.
    pub seed: u64,
    /// σ of the launch angle, degrees.
    pub sigma_angle_deg: f64,
    /// σ of the launch azimuth, degrees (left out when 0).
    #[serde(default, skip_serializing_if = "super::is_zero")]
    pub sigma_azimuth_deg: f64,
    /// σ of the launch speed, m/s.
    pub sigma_speed_m_s: f64,
    /// σ of the release time, s.
    pub sigma_time_s: f64,
    /// Correlation of speed and angle errors.
    pub speed_angle_correlation: f64,
    /// Throws per trial N.
    pub throws: u64,
    /// Corrected fraction of the last catch timing error.
    pub timing_correction: f64,
    /// Trials K of the whole run.
    pub trials: u64,
    /// Vacant time V, s.
    pub vacant_s: f64,
}

/// Whether both depths are 0: the paper's plane.
fn in_plane(z: &[f64; 2]) -> bool {
    z.iter().all(super::is_zero)
}

/// The paper's first-order bounds (§4.2) for one planned throw of the pattern, beside
/// the noise: the bound in standard deviations and the chance that one Gaussian error
/// alone exceeds it, 2Φ(-bound/σ).
///
/// (Fields in alphabetical order: the order of the JSON keys. Non-finite values are
/// written as `null` and read back as NaN.)
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ThrowBounds {
    /// Its nominal launch angle, degrees.
    #[serde(deserialize_with = "codec::f64_or_nan")]
    pub angle_deg: f64,
    /// Bound / σ for time, speed and angle (None where σ = 0).
    pub bound_over_sigma: [Option<f64>; 3],
    /// The bounds g Δt/(2 sinθ), g Δt/(2 u0 cosθ) and Δt.
    #[serde(with = "FirstOrderDoc")]
    pub first_order: FirstOrder,
    /// 2Φ(-bound/σ) for time, speed and angle (0 where σ = 0).
    #[serde(deserialize_with = "codec::f64x3_or_nan")]
    pub single_error_exceeds: [f64; 3],
    /// Its nominal launch speed, m/s.
    #[serde(deserialize_with = "codec::f64_or_nan")]
    pub speed_m_s: f64,
    /// The throw as written.
    pub throw: String,
}

/// [`FirstOrder`] as the shard document stores it (keys in alphabetical order).
#[derive(Serialize, Deserialize)]
#[serde(remote = "FirstOrder")]
struct FirstOrderDoc {
    #[serde(deserialize_with = "codec::f64_or_nan")]
    angle_deg: f64,
    #[serde(deserialize_with = "codec::f64_or_nan")]
    angle_rad: f64,
    #[serde(deserialize_with = "codec::f64_or_nan")]
    speed_m_s: f64,
    #[serde(deserialize_with = "codec::f64_or_nan")]
    speed_percent: f64,
    #[serde(deserialize_with = "codec::f64_or_nan")]
    timing_s: f64,
}

/// Which slice of the run's trials a shard holds.
///
/// (Fields in alphabetical order: the order of the JSON keys.)
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Slice {
    /// N: the run is cut into this many slices.
    pub count: u64,
    /// I: this slice, 0 ≤ I < N.
    pub index: u64,
    /// One past the last trial of the slice.
    pub trials_end: u64,
    /// The first trial of the slice.
    pub trials_start: u64,
}

impl Slice {
    /// Slice `index` of `count` of `trials` trials: \[I·K/N, (I+1)·K/N), so that the N
    /// slices cover 0..K once, in order, and differ in size by at most one.
    pub(crate) fn of(trials: u64, index: u64, count: u64) -> Self {
        let at = |j: u64| ((trials as u128 * j as u128) / count as u128) as u64;
        Self {
            count,
            index,
            trials_end: at(index + 1),
            trials_start: at(index),
        }
    }

    /// The trials, as a range.
    pub fn trials(&self) -> Range<u64> {
        self.trials_start..self.trials_end
    }
}

/// One slice of a run: its parameters, bounds, slice and integer totals. Made by
/// [`MonteCarlo::run_shard`](super::MonteCarlo::run_shard), written and read with
/// [`to_json`](Shard::to_json) and [`from_json`](Shard::from_json) (or any serde format),
/// added up by [`merge`].
///
/// (Fields in alphabetical order: the order of the JSON keys.)
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Shard {
    first_order_bounds: Vec<ThrowBounds>,
    format: String,
    parameters: Parameters,
    #[serde(rename = "shard")]
    slice: Slice,
    totals: Totals,
    version: u64,
}

impl Shard {
    pub(crate) fn new(
        parameters: Parameters,
        first_order_bounds: Vec<ThrowBounds>,
        slice: Slice,
        totals: Totals,
    ) -> Self {
        Self {
            first_order_bounds,
            format: FORMAT.into(),
            parameters,
            slice,
            totals,
            version: VERSION,
        }
    }

    /// The run's parameters.
    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// The paper's first-order bounds for each distinct planned throw.
    pub fn first_order_bounds(&self) -> &[ThrowBounds] {
        &self.first_order_bounds
    }

    /// Which slice of the trials this is.
    pub fn slice(&self) -> Slice {
        self.slice
    }

    /// The integer totals of the slice's trials.
    pub fn totals(&self) -> &Totals {
        &self.totals
    }

    /// The shard document: one line of JSON (no trailing newline), keys in alphabetical
    /// order, integers exact (128-bit sums as strings), non-finite floats as `null`.
    pub fn to_json(&self) -> String {
        // A Shard is plain data (strings, numbers, a string-keyed map): serde_json
        // cannot fail on it.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Reads a shard document; `name` (a file name, say) stands for it in the errors.
    /// Checks the format and version, then the members; whether the shard fits the
    /// others is [`merge`]'s to check.
    ///
    /// A document longer than [`MAX_SHARD_BYTES`] is refused unread
    /// ([`MergeError::TooLarge`]); the text is read straight into the shard's types (no
    /// intermediate tree), so memory stays near the document's size.
    pub fn from_json(text: &str, name: &str) -> Result<Shard, MergeError> {
        let file = || name.to_string();
        if text.len() as u64 > MAX_SHARD_BYTES {
            return Err(MergeError::TooLarge {
                file: file(),
                limit: MAX_SHARD_BYTES,
            });
        }
        serde_json::from_str::<serde::de::IgnoredAny>(text).map_err(|e| MergeError::NotJson {
            file: file(),
            message: e.to_string(),
        })?;
        match serde_json::from_str::<Head>(text) {
            Ok(Head {
                format: Probe::Text(f),
                version: Probe::Whole(VERSION),
            }) if f == FORMAT => {}
            _ => return Err(MergeError::WrongFormat { file: file() }),
        }
        serde_json::from_str(text).map_err(|e| {
            // serde_json appends " at line L column C"
            let m = e.to_string();
            let m = m.rsplit_once(" at line ").map_or(m.as_str(), |(a, _)| a);
            // never echo a huge member back in full
            let m: String = if m.chars().count() > 120 {
                m.chars().take(120).chain("…".chars()).collect()
            } else {
                m.to_string()
            };
            // "missing field `sum_q`" names the member as "sum_q"
            let what = m
                .strip_prefix("missing field `")
                .and_then(|r| r.strip_suffix('`'))
                .map_or_else(|| m.clone(), str::to_string);
            MergeError::Malformed { file: file(), what }
        })
    }

    /// Reads a shard document from `r` (a file, say), at most [`MAX_SHARD_BYTES`] of it:
    /// a longer one is refused with [`MergeError::TooLarge`] after reading one byte more
    /// than the limit, so memory stays bounded whatever `r` holds.
    pub fn from_reader(r: impl std::io::Read, name: &str) -> Result<Shard, MergeError> {
        use std::io::Read;
        let mut bytes = Vec::new();
        r.take(MAX_SHARD_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| MergeError::Read {
                file: name.to_string(),
                message: e.to_string(),
            })?;
        if bytes.len() as u64 > MAX_SHARD_BYTES {
            return Err(MergeError::TooLarge {
                file: name.to_string(),
                limit: MAX_SHARD_BYTES,
            });
        }
        let text = String::from_utf8(bytes).map_err(|e| MergeError::NotJson {
            file: name.to_string(),
            message: format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        })?;
        Self::from_json(&text, name)
    }

    /// Whether `o` comes from the same run: equal parameters and bounds, compared as the
    /// document writes them (so a NaN bound equals itself).
    fn same_run(&self, o: &Shard) -> bool {
        let doc = |s: &Shard| {
            (
                serde_json::to_value(&s.parameters).ok(),
                serde_json::to_value(&s.first_order_bounds).ok(),
            )
        };
        doc(self) == doc(o)
    }
}

/// The two members that say what a document is, read without the rest.
#[derive(Deserialize)]
struct Head {
    #[serde(default)]
    format: Probe,
    #[serde(default)]
    version: Probe,
}

/// A JSON value, kept only if it is a string or a whole number (anything else is skipped
/// unread, so that a huge member costs no memory).
#[derive(Default)]
enum Probe {
    Text(String),
    Whole(u64),
    #[default]
    Other,
}

impl<'de> Deserialize<'de> for Probe {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::{IgnoredAny, MapAccess, SeqAccess, Visitor};
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Probe;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("any JSON value")
            }
            fn visit_str<E>(self, v: &str) -> Result<Probe, E> {
                Ok(Probe::Text(v.to_string()))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Probe, E> {
                Ok(Probe::Whole(v))
            }
            fn visit_i64<E>(self, _: i64) -> Result<Probe, E> {
                Ok(Probe::Other)
            }
            fn visit_f64<E>(self, _: f64) -> Result<Probe, E> {
                Ok(Probe::Other)
            }
            fn visit_bool<E>(self, _: bool) -> Result<Probe, E> {
                Ok(Probe::Other)
            }
            fn visit_unit<E>(self) -> Result<Probe, E> {
                Ok(Probe::Other)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut a: A) -> Result<Probe, A::Error> {
                while a.next_element::<IgnoredAny>()?.is_some() {}
                Ok(Probe::Other)
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Probe, A::Error> {
                while a.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
                Ok(Probe::Other)
            }
        }
        d.deserialize_any(V)
    }
}

/// Why shards cannot be merged (or a shard document cannot be read). Each names the
/// shards involved by the names they were given ([`merge_named`], [`Shard::from_json`]).
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum MergeError {
    /// No shard was given.
    #[error("no shards to merge")]
    NoShards,
    /// The document is longer than [`MAX_SHARD_BYTES`].
    #[error("{file}: larger than a shard can be ({limit} bytes at most)")]
    TooLarge {
        /// The shard's name.
        file: String,
        /// The limit, bytes.
        limit: u64,
    },
    /// The document could not be read.
    #[error("cannot read {file}: {message}")]
    Read {
        /// The shard's name.
        file: String,
        /// The reader's message.
        message: String,
    },
    /// The document is not JSON.
    #[error("{file}: not JSON: {message}")]
    NotJson {
        /// The shard's name.
        file: String,
        /// The JSON reader's message.
        message: String,
    },
    /// The document is not a shard of this format and version.
    #[error("{file}: not a montecarlo shard (format)")]
    WrongFormat {
        /// The shard's name.
        file: String,
    },
    /// A member is missing or not of its type.
    #[error("{file}: not a montecarlo shard ({what})")]
    Malformed {
        /// The shard's name.
        file: String,
        /// The member, or what is wrong with it.
        what: String,
    },
    /// The totals count other trials than the slice holds, or another N than the run's.
    #[error("{file}: not a montecarlo shard (totals do not match the slice)")]
    TotalsMismatch {
        /// The shard's name.
        file: String,
    },
    /// The slice index is not below the count (or the count is 0).
    #[error("{file}: there is no shard {index}/{count}: the index must be below the count")]
    NoSuchSlice {
        /// The shard's name.
        file: String,
        /// Its index.
        index: u64,
        /// Its count.
        count: u64,
    },
    /// The slice's trials are not slice I of N of the run's K trials.
    #[error("{file}: trials {start}..{end} are not shard {index}/{count} of {trials} trials")]
    WrongSlice {
        /// The shard's name.
        file: String,
        /// Its index.
        index: u64,
        /// Its count.
        count: u64,
        /// Its first trial.
        start: u64,
        /// One past its last trial.
        end: u64,
        /// The run's trials K.
        trials: u64,
    },
    /// The totals do not add up: failures by cause and by throw, survivors, throws
    /// completed and histograms must all count the same trials.
    #[error("{file}: the totals do not add up ({what})")]
    Inconsistent {
        /// The shard's name.
        file: String,
        /// What does not add up.
        what: String,
    },
    /// Added to the others, a count would overflow its integer.
    #[error("{file}: its counts added to the others' overflow")]
    Overflow {
        /// The shard's name.
        file: String,
    },
    /// Two shards have different parameters, seeds or bounds.
    #[error("{first} and {other} come from different runs (their parameters or seeds differ)")]
    DifferentRuns {
        /// The first shard.
        first: String,
        /// The one that differs from it.
        other: String,
    },
    /// Two shards cut the run into different numbers of slices.
    #[error("{other} is a shard of {count} but {first} of {first_count}")]
    DifferentCounts {
        /// The first shard.
        first: String,
        /// Its number of slices.
        first_count: u64,
        /// The one that differs from it.
        other: String,
        /// Its number of slices.
        count: u64,
    },
    /// The same slice twice.
    #[error("shard {index}/{count} is given twice ({file})")]
    GivenTwice {
        /// The second shard with that index.
        file: String,
        /// The slice index.
        index: u64,
        /// The number of slices.
        count: u64,
    },
    /// A shard's trials overlap another's.
    #[error("{file} overlaps another shard (trials {start}..{end})")]
    Overlap {
        /// The shard.
        file: String,
        /// Its first trial.
        start: u64,
        /// One past its last trial.
        end: u64,
    },
    /// Some trials are in no shard.
    #[error("trials {start}..{end} are missing: give every shard of the run")]
    Missing {
        /// The first missing trial.
        start: u64,
        /// One past the last missing trial.
        end: u64,
    },
}

/// Merges the shards of one run into its result; they are named "shard I/N" in errors.
pub fn merge(shards: &[Shard]) -> Result<Run, MergeError> {
    let named: Vec<(String, &Shard)> = shards
        .iter()
        .map(|s| (format!("shard {}/{}", s.slice.index, s.slice.count), s))
        .collect();
    combine(&named)
}

/// Merges the shards of one run, each with the name (a file name, say) that stands for it
/// in the errors.
pub fn merge_named<S: AsRef<str>>(shards: &[(S, Shard)]) -> Result<Run, MergeError> {
    let named: Vec<(String, &Shard)> = shards
        .iter()
        .map(|(n, s)| (n.as_ref().to_string(), s))
        .collect();
    combine(&named)
}

fn combine(shards: &[(String, &Shard)]) -> Result<Run, MergeError> {
    let Some((name0, s0)) = shards.first() else {
        return Err(MergeError::NoShards);
    };
    let mut covered: Vec<(u64, u64, &str)> = Vec::new();
    let mut indices = std::collections::BTreeSet::new();
    let mut total: Option<Totals> = None;
    for (name, s) in shards {
        let file = || name.clone();
        if s.format != FORMAT || s.version != VERSION {
            return Err(MergeError::WrongFormat { file: file() });
        }
        if !s.same_run(s0) {
            return Err(MergeError::DifferentRuns {
                first: name0.clone(),
                other: file(),
            });
        }
        let sl = s.slice;
        if sl.count != s0.slice.count {
            return Err(MergeError::DifferentCounts {
                first: name0.clone(),
                first_count: s0.slice.count,
                other: file(),
                count: sl.count,
            });
        }
        if sl.index >= sl.count {
            return Err(MergeError::NoSuchSlice {
                file: file(),
                index: sl.index,
                count: sl.count,
            });
        }
        if !indices.insert(sl.index) {
            return Err(MergeError::GivenTwice {
                file: file(),
                index: sl.index,
                count: sl.count,
            });
        }
        let t = &s.totals;
        for h in [&t.timing, &t.landing] {
            if h.counts.len() != BINS + 2 {
                return Err(MergeError::Malformed {
                    file: file(),
                    what: "counts".into(),
                });
            }
        }
        if sl != Slice::of(s.parameters.trials, sl.index, sl.count) {
            return Err(MergeError::WrongSlice {
                file: file(),
                index: sl.index,
                count: sl.count,
                start: sl.trials_start,
                end: sl.trials_end,
                trials: s.parameters.trials,
            });
        }
        if sl.trials_end - sl.trials_start != t.trials
            || t.failures_at.len() as u64 != s.parameters.throws
        {
            return Err(MergeError::TotalsMismatch { file: file() });
        }
        t.check()
            .map_err(|what| MergeError::Inconsistent { file: file(), what })?;
        covered.push((sl.trials_start, sl.trials_end, name));
        match &mut total {
            None => total = Some(t.clone()),
            Some(a) => {
                for (what, x, y) in [
                    ("timing", &a.timing, &t.timing),
                    ("landing", &a.landing, &t.landing),
                ] {
                    if !x.same_bins(y) {
                        return Err(MergeError::Malformed {
                            file: file(),
                            what: what.into(),
                        });
                    }
                }
                *a = a
                    .checked_merge(t)
                    .ok_or_else(|| MergeError::Overflow { file: file() })?;
            }
        }
    }
    covered.sort();
    let k = s0.parameters.trials;
    let mut at = 0u64;
    for (start, end, name) in covered {
        if start != at {
            return Err(if start > at {
                MergeError::Missing {
                    start: at,
                    end: start,
                }
            } else {
                MergeError::Overlap {
                    file: name.to_string(),
                    start,
                    end,
                }
            });
        }
        at = end;
    }
    if at != k {
        return Err(MergeError::Missing { start: at, end: k });
    }
    let total = total.ok_or(MergeError::NoShards)?;
    Ok(Run::new(
        s0.parameters.clone(),
        s0.first_order_bounds.clone(),
        total,
    ))
}
