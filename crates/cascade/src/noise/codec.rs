//! How the shard document writes what JSON numbers cannot hold: 128-bit sums as decimal
//! strings, the causes as an array, and non-finite floats (written as `null` by
//! serde_json) read back as NaN, so that every document the library writes reads back.

use super::stats::Causes;
use serde::{de::Error as _, Deserialize, Deserializer, Serialize, Serializer};

/// An integer too wide for a JSON number, as its decimal string.
pub(crate) mod decimal {
    use super::*;
    use std::fmt::Display;
    use std::str::FromStr;

    pub(crate) fn serialize<T: Display, S: Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(v)
    }

    pub(crate) fn deserialize<'de, T: FromStr, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
        let text = String::deserialize(d)?;
        text.parse()
            .map_err(|_| D::Error::custom(format!("{text:?} is not a whole number")))
    }
}

/// [`Causes`] as \[reach, hand busy, collision\].
pub(crate) mod causes {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(c: &Causes, s: S) -> Result<S::Ok, S::Error> {
        [c.reach, c.hand_busy, c.collision].serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Causes, D::Error> {
        match Vec::<u64>::deserialize(d)?[..] {
            [reach, hand_busy, collision] => Ok(Causes {
                collision,
                hand_busy,
                reach,
            }),
            // the field's name is the message: "not a montecarlo shard (by_cause)"
            _ => Err(D::Error::custom("by_cause")),
        }
    }
}

/// A float that may have been written as `null` (not finite): read back as NaN.
pub(crate) fn f64_or_nan<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Three floats, each of which may have been written as `null`.
pub(crate) fn f64x3_or_nan<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    Ok(<[Option<f64>; 3]>::deserialize(d)?.map(|x| x.unwrap_or(f64::NAN)))
}
