//! `cascade throw`: one flight, as text or JSON.

use crate::model_flags::ModelFlags;
use crate::outln;
use crate::output::sig;
use crate::UserError;
use cascade::flight::{throw, FlightModel, Launch};
use clap::Args;
use serde_json::{json, Map, Value};

/// Fly one throw from its launch speed and angle.
///
/// Prints the flight time (back to release height), apex time and height, range,
/// landing speed and landing angle below the horizontal.
///
/// Example: cascade throw --speed 6 --angle 50 --gravity 9.8 --quadratic-drag 0.01
#[derive(Args, Debug)]
pub struct ThrowArgs {
    #[command(flatten)]
    pub launch: LaunchFlags,

    #[command(flatten)]
    pub model: ModelFlags,

    /// Print one JSON object instead of text (full double precision).
    #[arg(long)]
    pub json: bool,
}

/// The launch flags shared by every command that takes one throw.
#[derive(Args, Debug, Clone, Copy)]
pub struct LaunchFlags {
    /// Launch speed u0, m/s, in [1e-6, 1e5].
    #[arg(long, value_name = "M_S", allow_negative_numbers = true)]
    pub speed: f64,

    /// Launch angle θ above the horizontal, degrees, in [1e-6, 90].
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub angle: f64,
}

impl LaunchFlags {
    /// The launch (the library checks it; its errors name --speed and --angle).
    pub fn launch(&self) -> Result<Launch, UserError> {
        Ok(Launch::from_degrees(self.speed, self.angle)?)
    }
}

pub fn run(a: ThrowArgs) -> Result<(), UserError> {
    let model = a.model.model()?;
    let r = throw(&model, a.launch.speed, a.launch.angle)?;
    let mut obj = Map::new();
    a.model.describe(&model, r.speed_m_s, &mut obj);
    if let Value::Object(m) = json!(r) {
        obj.extend(m);
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&Value::Object(obj))?);
        return Ok(());
    }
    let drag = match (&a.model.linear_drag, &a.model.quadratic_drag, &a.model.ball) {
        (Some(l), _, _) => format!(" (λ = {l} 1/s)"),
        (_, Some(b), _) => format!(" (b = {b} 1/m)"),
        (_, _, Some(name)) => format!(
            " ({name}: b = {} 1/m, Re = {} at launch)",
            sig(obj["drag_rate_per_m"].as_f64().unwrap_or(f64::NAN), 4),
            sig(obj["reynolds_at_launch"].as_f64().unwrap_or(f64::NAN), 4)
        ),
        _ => String::new(),
    };
    outln!("model           {}{drag}", model.name());
    outln!("gravity         {} m/s²", model.gravity_m_s2());
    outln!(
        "launch          {} m/s at {}° above the horizontal",
        r.speed_m_s,
        r.angle_deg
    );
    outln!("flight time     {} s", sig(r.flight_time_s, 10));
    outln!(
        "apex            {} m at {} s",
        sig(r.apex_height_m, 10),
        sig(r.apex_time_s, 10)
    );
    outln!("range           {} m", sig(r.range_m, 10));
    outln!(
        "landing         {} m/s at {}° below the horizontal",
        sig(r.landing_speed_m_s, 10),
        sig(r.landing_angle_deg, 10)
    );
    Ok(())
}
