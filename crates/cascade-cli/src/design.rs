//! `cascade design`: the drag-corrected launch (u0*, θ*) for a rhythm.

use crate::model_flags::ModelFlags;
use crate::outln;
use crate::output::sig;
use crate::rhythm_flags::RhythmFlags;
use crate::UserError;
use cascade::design::design;
use cascade::flight::FlightModel;
use clap::Args;
use serde_json::json;

/// Design the launch a rhythm needs, ideal and drag-corrected (paper §2.4).
///
/// The target flight time is period - dwell unless --flight-time is given. With only
/// --angle the corrected speed u0* keeps the angle; with --catch-distance the corrected
/// pair (u0*, θ*) also lands the ball that far away (then --angle is not needed).
///
/// Example: cascade design --balls 3 --period 0.9 --angle 70 --ball beanbag
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct DesignArgs {
    #[command(flatten)]
    pub rhythm: RhythmFlags,

    /// Launch angle θ, degrees, in [1e-6, 90] (required without --catch-distance; with
    /// it the angle is solved for, so the two cannot be given together).
    #[arg(
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        required_unless_present = "catch_distance",
        conflicts_with = "catch_distance"
    )]
    pub angle: Option<f64>,

    /// Horizontal distance from the throw to the catch, m (≥ 0).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub catch_distance: Option<f64>,

    /// Target flight time, s (> 0); default: period - dwell.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub flight_time: Option<f64>,

    #[command(flatten)]
    pub model: ModelFlags,

    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: DesignArgs) -> Result<(), UserError> {
    let rhythm = a.rhythm.rhythm()?;
    let model = a.model.model()?;
    let target = a
        .flight_time
        .unwrap_or_else(|| rhythm.required_flight_time_s());
    let r = design(&model, target, a.angle, a.catch_distance)?;
    let (id, cor) = (&r.ideal, &r.corrected);
    if a.json {
        let mut obj = serde_json::Map::new();
        a.model.describe(&model, cor.speed_m_s, &mut obj);
        obj.insert("balls".into(), json!(rhythm.balls()));
        obj.insert("beat_s".into(), json!(rhythm.beat_s()));
        obj.insert("period_s".into(), json!(rhythm.period_s()));
        obj.insert("dwell_s".into(), json!(rhythm.dwell_s()));
        if let serde_json::Value::Object(m) = json!(r) {
            obj.extend(m);
        }
        outln!(
            "{}",
            serde_json::to_string_pretty(&serde_json::Value::Object(obj))?
        );
        return Ok(());
    }
    outln!(
        "target          flight time {} s ({} balls, period {} s, dwell {} s){}",
        sig(target, 6),
        rhythm.balls(),
        sig(rhythm.period_s(), 6),
        sig(rhythm.dwell_s(), 6),
        a.catch_distance
            .map(|d| format!(", catch {d} m away"))
            .unwrap_or_default()
    );
    outln!("model           {}", model.name());
    outln!(
        "ideal           {} m/s at {}°, apex {} m, range {} m",
        sig(id.speed_m_s, 8),
        sig(id.angle_deg, 8),
        sig(id.apex_height_m, 6),
        sig(id.range_m, 6)
    );
    outln!(
        "corrected       {} m/s at {}°, apex {} m, range {} m",
        sig(cor.speed_m_s, 8),
        sig(cor.angle_deg, 8),
        sig(cor.apex_height_m, 6),
        sig(cor.range_m, 6)
    );
    outln!(
        "correction      speed {:+.4}%, angle {:+.4}°   (residual {:.1e}, {} iterations)",
        r.speed_correction_percent,
        r.angle_correction_deg,
        cor.residual,
        cor.iterations
    );
    Ok(())
}
