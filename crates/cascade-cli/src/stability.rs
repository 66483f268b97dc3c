//! `cascade stability`: the paper's conditions, first-order and exact tolerance bounds.

use crate::model_flags::ModelFlags;
use crate::outln;
use crate::output::sig;
use crate::rhythm_flags::RhythmFlags;
use crate::throw::LaunchFlags;
use crate::UserError;
use cascade::stability::analyze;
use clap::Args;

/// Stability of an n-ball cascade: synchronization, the paper's conditions (i)-(vi),
/// the first-order tolerance bounds of its Table 1, and the exact bounds from the model.
///
/// Example (the paper's Table 1): cascade stability --balls 3 --period 0.6 --speed 6 --angle 50 --gravity 9.8
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct StabilityArgs {
    #[command(flatten)]
    pub rhythm: RhythmFlags,

    #[command(flatten)]
    pub launch: LaunchFlags,

    #[command(flatten)]
    pub model: ModelFlags,

    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

fn opt(v: Option<f64>, digits: usize, unit: &str) -> String {
    match v {
        Some(x) => format!(
            "{}{}{unit}",
            if x >= 0.0 { "+" } else { "" },
            sig(x, digits)
        ),
        None => "none (no change reaches a whole beat)".into(),
    }
}

pub fn run(a: StabilityArgs) -> Result<(), UserError> {
    let rhythm = a.rhythm.rhythm()?;
    let launch = a.launch.launch()?;
    let model = a.model.model()?;
    let s = analyze(&model, &rhythm, &launch)?;
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&s)?);
        return Ok(());
    }
    outln!(
        "cascade of {} balls, model {}, g = {} m/s²",
        s.balls,
        s.model,
        s.gravity_m_s2
    );
    outln!(
        "rhythm          period {} s, beat {} s, dwell {} s",
        sig(s.period_s, 6),
        sig(s.beat_s, 6),
        sig(s.dwell_s, 6)
    );
    outln!("launch          {} m/s at {}°", s.speed_m_s, s.angle_deg);
    outln!(
        "flight          t_f = {} s, apex {} m, range {} m",
        sig(s.flight_time_s, 4),
        sig(s.apex_height_m, 4),
        sig(s.range_m, 4)
    );
    outln!(
        "synchronization required {} s (period - dwell): {}",
        sig(s.required_flight_time_s, 4),
        if s.synchronized {
            "synchronized"
        } else {
            "not synchronized"
        }
    );
    outln!(
        "                {} m/s at this angle would synchronize without drag (eq. 8; apex gT_f²/8 = {} m, eq. 14)",
        sig(s.synchronized_speed_ideal_m_s, 4),
        sig(s.synchronized_apex_height_ideal_m, 4)
    );
    if let (Some(u), "linear" | "quadratic" | "reynolds") = (s.synchronized_speed_m_s, s.model) {
        outln!(
            "                {} m/s with {} drag (apex {} m)",
            sig(u, 4),
            s.model,
            sig(s.synchronized_apex_height_m.unwrap_or(f64::NAN), 4)
        );
    }
    let fo = &s.first_order;
    outln!("first-order bounds (paper §4.2, Table 1)");
    outln!("  timing        |δt|  < {} s", sig(fo.timing_s, 3));
    outln!(
        "  speed         |δu0| < {} m/s ({}% of u0)",
        sig(fo.speed_m_s, 4),
        sig(fo.speed_percent, 3)
    );
    outln!(
        "  angle         |δθ|  < {} rad = {}°",
        sig(fo.angle_rad, 3),
        sig(fo.angle_deg, 3)
    );
    outln!(
        "exact bounds (the change that moves t_f by one beat, from the {} model)",
        s.model
    );
    outln!(
        "  speed         {} / {}",
        opt(s.exact.speed_m_s[0], 4, " m/s"),
        opt(s.exact.speed_m_s[1], 4, " m/s")
    );
    outln!(
        "  angle         {} / {}",
        opt(s.exact.angle_deg[0], 4, "°"),
        opt(s.exact.angle_deg[1], 4, "°")
    );
    outln!("combined region: for a speed error, the angle errors that keep |δt_f| < one beat");
    for row in s.combined.iter().step_by(4) {
        match row.angle_error_deg {
            Some([lo, hi]) => outln!(
                "  δu0 = {:>9} m/s: δθ in [{}°, {}°]",
                sig(row.speed_error_m_s, 3),
                sig(lo, 4),
                sig(hi, 4)
            ),
            None => outln!("  δu0 = {:>9} m/s: no angle", sig(row.speed_error_m_s, 3)),
        }
    }
    outln!("conditions (paper §4)");
    for c in &s.conditions {
        outln!(
            "  ({:<3}) {:<5} {}: value {}, limit {} {}",
            c.id,
            if c.holds { "holds" } else { "FAILS" },
            c.statement,
            match c.value {
                Some(v) => format!("{} {}", sig(v, 4), c.unit),
                None => "none (no speed synchronizes at this angle)".into(),
            },
            sig(c.limit, 4),
            c.unit
        );
        outln!("        {}", c.explanation);
    }
    for w in &s.warnings {
        outln!("warning: {w}");
    }
    Ok(())
}
