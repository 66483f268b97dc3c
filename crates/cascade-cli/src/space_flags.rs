//! The flags of a throw in space shared by `throw`, `flights` and `aim`: points and the
//! wind as `X,Y,Z` (metres or m/s; y up, z the depth), the azimuth and the catch height.

use crate::UserError;
use cascade::flight::{FlightModel, Space, Vec3};
use cascade::param::Param;
use clap::Args;

/// `X,Y,Z`: three numbers separated by commas, each in `param`'s range.
fn vec3(text: &str, param: Param) -> Result<Vec3, String> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 3 {
        return Err(format!(
            "needs three numbers X,Y,Z separated by commas ({}), got {} part{}",
            param.unit(),
            parts.len(),
            if parts.len() == 1 { "" } else { "s" }
        ));
    }
    let mut v = [0.0; 3];
    for (i, (p, c)) in parts.iter().zip(["x", "y", "z"]).enumerate() {
        let x: f64 = p
            .trim()
            .parse()
            .map_err(|_| format!("its {c} component is not a number: {:?}", p.trim()))?;
        v[i] = param
            .check(x)
            .map_err(|e| e.message_for(&format!("its {c} component")))?;
    }
    Ok(v)
}

/// A point in space, m.
pub fn point(text: &str) -> Result<Vec3, String> {
    vec3(text, Param::Position)
}

/// A wind, m/s.
pub fn wind(text: &str) -> Result<Vec3, String> {
    vec3(text, Param::Wind)
}

/// Where a throw starts and where it is caught.
#[derive(Args, Debug, Clone, Copy)]
pub struct ThrowPlace {
    /// Azimuth φ of the launch in the horizontal plane, degrees in [-360, 360], from +x
    /// toward +z (the depth).
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub azimuth: f64,

    /// Release point X,Y,Z, m (y up, z the depth), each in [-1e6, 1e6]; positions in the
    /// output are absolute.
    #[arg(long, value_name = "X,Y,Z", value_parser = point, allow_hyphen_values = true,
          default_value = "0,0,0")]
    pub from: Vec3,

    /// Catch height relative to the release, m, in [-1e6, 1e6]: the ball is caught the
    /// first time it comes down to it (below the apex; below 0 for a level or downward
    /// throw).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub catch_height: f64,
}

/// A constant wind.
#[derive(Args, Debug, Clone, Copy)]
pub struct WindFlag {
    /// Constant wind X,Y,Z, m/s, each in [-1000, 1000]; drag acts on the air-relative
    /// velocity. Needs a drag model (--linear-drag, --quadratic-drag or --ball).
    #[arg(long, value_name = "X,Y,Z", value_parser = wind, allow_hyphen_values = true)]
    pub wind: Option<Vec3>,
}

impl WindFlag {
    /// The model in its air: an error naming --wind for a model without air.
    pub fn space<M: FlightModel>(&self, model: M) -> Result<Space<M>, UserError> {
        let Some(w) = self.wind else {
            return Ok(Space::new(model));
        };
        if !model.feels_air() {
            return Err(UserError::new(format!(
                "--wind needs a drag model (--linear-drag, --quadratic-drag or --ball): the {} \
                 model has no air for a wind to act on",
                model.name()
            )));
        }
        Ok(Space::new(model).with_wind(w)?)
    }
}
