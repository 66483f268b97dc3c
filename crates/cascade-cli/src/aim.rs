//! `cascade aim`: the launch that carries a ball from one point to another, as text or
//! JSON (`Space::aim`, `Space::aim_at_speed`).

use crate::flags::named;
use crate::model_flags::ModelFlags;
use crate::outln;
use crate::output::sig;
use crate::space_flags::{point, WindFlag};
use crate::UserError;
use cascade::flight::{FlightModel, Vec3};
use cascade::param::Param;
use clap::Args;
use serde_json::{json, Map, Value};

/// Aim a throw: the launch velocity from a release point to a target point.
///
/// With --flight-time: the one launch that reaches the target in that time (closed form
/// for the ideal model and linear drag, also with wind; Newton with an exact Jacobian for
/// quadratic drag and a ball). Prints the launch velocity, its speed, elevation and
/// azimuth, the miss (the distance from the target when the launch is flown again) and
/// the solver's iterations (0: closed form).
///
/// With --speed: the (up to two) elevations at that speed that reach the target, the low
/// and the high throw, with their flight times.
///
/// Points are X,Y,Z in metres, x horizontal, y up, z the depth.
///
/// Examples:
///   cascade aim --from -0.15,0,0 --to 0.15,0,0 --flight-time 0.7 --quadratic-drag 0.0078
///   cascade aim --from 0,1,0 --to 0.75,0.7,0.1 --flight-time 1.6 --linear-drag 0.5 --wind -2,0,1
///   cascade aim --from 0,0,0 --to 2,0.5,0 --speed 6
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct AimArgs {
    /// Release point X,Y,Z, m, each in [-1e6, 1e6].
    #[arg(long, value_name = "X,Y,Z", value_parser = point, allow_hyphen_values = true)]
    pub from: Vec3,

    /// Target point X,Y,Z, m, each in [-1e6, 1e6].
    #[arg(long, value_name = "X,Y,Z", value_parser = point, allow_hyphen_values = true)]
    pub to: Vec3,

    /// Flight time from release to the target, s (> 0).
    #[arg(
        long,
        value_name = "S",
        allow_negative_numbers = true,
        required_unless_present = "speed",
        conflicts_with = "speed"
    )]
    pub flight_time: Option<f64>,

    /// Launch speed, m/s, in [1e-6, 1e5]: print the elevations that reach the target.
    #[arg(long, value_name = "M_S", allow_negative_numbers = true)]
    pub speed: Option<f64>,

    #[command(flatten)]
    pub wind: WindFlag,

    #[command(flatten)]
    pub model: ModelFlags,

    /// Print one JSON object instead of text (full double precision).
    #[arg(long)]
    pub json: bool,
}

fn triple(v: [f64; 3]) -> String {
    format!("({}, {}, {})", sig(v[0], 10), sig(v[1], 10), sig(v[2], 10))
}

pub fn run(a: AimArgs) -> Result<(), UserError> {
    let model = a.model.model()?;
    let space = a.wind.space(model)?;
    let names = [
        (Param::Position, "--from/--to"),
        (Param::LaunchSpeed, "--speed"),
    ];
    let mut obj = Map::new();
    a.model.describe(&model, a.speed.unwrap_or(0.0), &mut obj);
    obj.insert("from_m".into(), json!(a.from));
    obj.insert("to_m".into(), json!(a.to));
    obj.insert("wind_m_s".into(), json!(space.wind_m_s()));
    if let Some(t) = a.flight_time {
        let aim = space
            .aim(a.from, a.to, t)
            .map_err(|e| named(e, &[(Param::FlightTime, "--flight-time")]))?;
        obj.insert("flight_time_s".into(), json!(t));
        if let Value::Object(m) = json!(aim) {
            obj.extend(m);
        }
        if a.json {
            outln!("{}", serde_json::to_string_pretty(&Value::Object(obj))?);
            return Ok(());
        }
        outln!("model           {}", model.name());
        outln!("from            {} m", triple(a.from));
        outln!("to              {} m in {} s", triple(a.to), t);
        outln!("launch velocity {} m/s", triple(aim.launch_velocity_m_s));
        outln!(
            "launch          {} m/s at {}° elevation, azimuth {}°",
            sig(aim.speed_m_s, 10),
            sig(aim.elevation_deg, 10),
            sig(aim.azimuth_deg, 10)
        );
        outln!("miss            {} m (re-flown)", sig(aim.miss_m, 3));
        outln!("iterations      {}", aim.iterations);
        return Ok(());
    }
    let speed = a.speed.unwrap_or(f64::NAN);
    let aims = space
        .aim_at_speed(a.from, a.to, speed)
        .map_err(|e| named(e, &names))?;
    obj.insert("speed_m_s".into(), json!(speed));
    obj.insert("aims".into(), json!(aims));
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&Value::Object(obj))?);
        return Ok(());
    }
    outln!("model           {}", model.name());
    outln!("from            {} m", triple(a.from));
    outln!("to              {} m at {} m/s", triple(a.to), speed);
    for (k, s) in aims.iter().enumerate() {
        let which = if aims.len() == 1 {
            "the one"
        } else if k == 0 {
            "low"
        } else {
            "high"
        };
        outln!(
            "{which:<15} {}° elevation, azimuth {}°, flight time {} s, miss {} m",
            sig(s.elevation_deg, 10),
            sig(s.azimuth_deg, 10),
            sig(s.flight_time_s, 10),
            sig(s.miss_m, 3)
        );
    }
    Ok(())
}
