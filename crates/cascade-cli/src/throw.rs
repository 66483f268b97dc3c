//! `cascade throw`: one flight in space, as text or JSON.

use crate::flags::named;
use crate::model_flags::ModelFlags;
use crate::outln;
use crate::output::sig;
use crate::space_flags::{ThrowPlace, WindFlag};
use crate::UserError;
use cascade::flight::space::{Space, SpaceThrowReport, ThrowSpec};
use cascade::flight::{FlightModel, Launch, Model, ModelSummary};
use cascade::param::Param;
use clap::Args;
use serde::Serialize;
use serde_json::json;

/// Fly one throw from its launch speed, elevation and azimuth.
///
/// Prints the flight time to the catch, apex time and height (none for a throw that starts
/// level or downward), range (the horizontal distance from release to catch), landing
/// speed and angle below the horizontal, and the launch velocity, catch point and catch
/// velocity in space (x horizontal, y up, z the depth). By default the throw is the
/// paper's: from the origin at azimuth 0, caught at release height, in still air.
///
/// Examples:
///   cascade throw --speed 6 --angle 50 --gravity 9.8 --quadratic-drag 0.01
///   cascade throw --speed 3 --angle -10 --from 0,1.2,0 --catch-height -0.4 --azimuth 30
///   cascade throw --speed 6 --angle 70 --quadratic-drag 0.01 --wind 2,0,-1
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct ThrowArgs {
    /// Launch speed u0, m/s, in [1e-6, 1e5].
    #[arg(long, value_name = "M_S", allow_negative_numbers = true)]
    pub speed: f64,

    /// Launch elevation θ above the horizontal, degrees, in (-90, 90] (negative: thrown
    /// downward, which needs a negative --catch-height).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub angle: f64,

    #[command(flatten)]
    pub place: ThrowPlace,

    #[command(flatten)]
    pub wind: WindFlag,

    #[command(flatten)]
    pub model: ModelFlags,

    /// Print one JSON object instead of text (full double precision).
    #[arg(long)]
    pub json: bool,
}

/// The launch flags shared by every command that takes one planar throw.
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

/// `[x, y, z]` with `digits` significant digits each.
fn triple(v: [f64; 3], digits: usize) -> String {
    format!(
        "({}, {}, {})",
        sig(v[0], digits),
        sig(v[1], digits),
        sig(v[2], digits)
    )
}

/// The `--json` document of one throw: the model's summary (with the ball's preset name
/// as given), then the library's report, in one flat object.
#[derive(Debug, Serialize)]
pub struct ThrowDocument<'a> {
    /// The model's parameters.
    #[serde(flatten)]
    pub model: ModelSummary,
    /// The ball's preset name, for a ball model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ball: Option<&'a str>,
    /// The flight.
    #[serde(flatten)]
    pub throw: SpaceThrowReport,
}

/// The document of one throw (the one library call of `cascade throw`).
pub fn document<'a>(
    flags: &'a ModelFlags,
    space: &Space<Model>,
    spec: &ThrowSpec,
) -> Result<ThrowDocument<'a>, UserError> {
    let throw = space
        .throw(spec)
        .map_err(|e| named(e, &[(Param::Elevation, "--angle")]))?;
    Ok(ThrowDocument {
        model: space.model().summary(throw.speed_m_s),
        ball: match space.model() {
            Model::Ball(_) => flags.ball.as_deref(),
            _ => None,
        },
        throw,
    })
}

pub fn run(a: ThrowArgs) -> Result<(), UserError> {
    let model = a.model.model()?;
    let space = a.wind.space(model)?;
    let spec = ThrowSpec {
        speed_m_s: a.speed,
        elevation_deg: a.angle,
        azimuth_deg: a.place.azimuth,
        from_m: a.place.from,
        catch_height_m: a.place.catch_height,
    };
    let doc = document(&a.model, &space, &spec)?;
    // a JSON object's keys are in alphabetical order
    let obj = json!(doc);
    let r = &doc.throw;
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&obj)?);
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
    if a.wind.wind.is_some() {
        outln!("wind            {} m/s", triple(r.wind_m_s, 10));
    }
    outln!(
        "launch          {} m/s at {}° above the horizontal, azimuth {}°",
        r.speed_m_s,
        r.angle_deg,
        r.azimuth_deg
    );
    outln!("from            {} m", triple(r.release_position_m, 10));
    outln!(
        "catch height    {} m (relative to the release)",
        r.catch_height_m
    );
    outln!("flight time     {} s", sig(r.flight_time_s, 10));
    match (r.apex_height_m, r.apex_time_s) {
        (Some(h), Some(t)) => outln!("apex            {} m at {} s", sig(h, 10), sig(t, 10)),
        _ => outln!("apex            none (the throw starts level or downward)"),
    }
    outln!("range           {} m (horizontal)", sig(r.range_m, 10));
    outln!(
        "landing         {} m/s at {}° below the horizontal",
        sig(r.landing_speed_m_s, 10),
        sig(r.landing_angle_deg, 10)
    );
    outln!("launch velocity {} m/s", triple(r.launch_velocity_m_s, 10));
    outln!("catch point     {} m", triple(r.landing_position_m, 10));
    outln!("catch velocity  {} m/s", triple(r.landing_velocity_m_s, 10));
    Ok(())
}
