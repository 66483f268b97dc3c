//! `cascade montecarlo` and `cascade merge`: motor-noise Monte Carlo of a pattern, its
//! shards, and their merge.
//!
//! Every run goes through the shard document: the parameters (as JSON), the paper's
//! first-order bounds, the trial slice and the integer totals. A whole run is the shard
//! 0/1; `merge` checks that its shards share the parameters and cover every trial once,
//! adds the integers and prints with the same function, so the merged output is the
//! whole run's, byte for byte.

use crate::model_flags::{check_flag, ModelFlags};
use crate::outln;
use crate::output::{sig, AtomicFile};
use crate::UserError;
use cascade::noise::{Criteria, Distribution, Histogram, MonteCarlo, Noise, Totals, BINS};
use cascade::pattern::juggle::Juggle;
use cascade_plot::{Annotation, Color, Figure, Series, Style};
use clap::{Args, ValueEnum};
use serde_json::{json, Map, Value};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

const FORMAT: &str = "cascade-montecarlo-shard";
const VERSION: u64 = 1;

/// The error distribution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum DistributionFlag {
    /// Gaussian.
    Gaussian,
    /// Student-t with --nu degrees of freedom, scaled to the same σ.
    StudentT,
}

/// The noise level a sweep varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
#[allow(clippy::enum_variant_names)] // the variants are the flags they sweep
pub enum SweepFlag {
    /// --sigma-time, s.
    SigmaTime,
    /// --sigma-speed, m/s.
    SigmaSpeed,
    /// --sigma-angle, degrees.
    SigmaAngle,
}

/// Monte Carlo survival of a pattern under motor noise: K trials of up to N throws with
/// random release-time, speed and angle errors; drops by reach, busy hand or collision;
/// the survival curve beside the paper's first-order bounds.
///
/// Example: cascade montecarlo --pattern 3 --beat 0.25 --dwell-ratio 0.65 --sigma-time 0.01
/// --sigma-speed 0.03 --sigma-angle 1 --trials 10000 --throws 1000 --seed 1 --json
#[derive(Args, Debug)]
pub struct MonteCarloArgs {
    /// The pattern (siteswap).
    #[arg(long, value_name = "SITESWAP", allow_hyphen_values = true)]
    pub pattern: String,

    #[command(flatten)]
    pub juggle: crate::siteswap::JuggleFlags,

    /// σ of the release time, s (≥ 0).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub sigma_time: f64,

    /// σ of the launch speed, m/s (≥ 0).
    #[arg(
        long,
        value_name = "M_S",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub sigma_speed: f64,

    /// σ of the launch angle, degrees (≥ 0).
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub sigma_angle: f64,

    /// Correlation of speed and angle errors, in (-1, 1).
    #[arg(
        long,
        value_name = "RHO",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub speed_angle_correlation: f64,

    /// Distribution of the errors.
    #[arg(long, value_enum, default_value_t = DistributionFlag::Gaussian)]
    pub distribution: DistributionFlag,

    /// Degrees of freedom of --distribution student-t (> 2).
    #[arg(
        long,
        value_name = "NU",
        default_value_t = 4.0,
        allow_negative_numbers = true
    )]
    pub nu: f64,

    /// Corrected fraction c of the last catch timing error, in [0, 2): 1 = independent
    /// release errors (default), 0 = a late catch delays the rethrow as much, > 1 over-corrects.
    #[arg(
        long,
        value_name = "C",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub timing_correction: f64,

    /// Reach radius around the planned catch point, m (> 0).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.1,
        allow_negative_numbers = true
    )]
    pub reach_radius: f64,

    /// Ball radius for collisions, m (> 0); default: the --ball's radius, else 0.0325.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub ball_radius: Option<f64>,

    /// Least fraction of its nominal vacant time and dwell a hand needs, in [0, 1).
    #[arg(
        long,
        value_name = "F",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub min_phase_fraction: f64,

    /// Trials K (≥ 1).
    #[arg(long, value_name = "K", default_value_t = 1000)]
    pub trials: u64,

    /// Throws per trial N, in [1, 1e8].
    #[arg(long, value_name = "N", default_value_t = 1000)]
    pub throws: u64,

    /// Seed of the random streams (one stream per trial).
    #[arg(long, value_name = "SEED", default_value_t = 1)]
    pub seed: u64,

    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,

    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,

    /// Run only slice I of N of the trials and print the shard document (for `cascade merge`).
    #[arg(long, value_name = "I/N", conflicts_with = "sweep")]
    pub shard: Option<String>,

    /// Write the output (result or shard) to this file, whole or not at all, instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Sweep one noise level over --values (the other levels stay as given).
    #[arg(long, value_enum, requires = "values")]
    pub sweep: Option<SweepFlag>,

    /// The values of the swept σ, comma separated, in the flag's unit.
    #[arg(
        long,
        value_name = "A,B,..",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub values: Vec<f64>,

    #[command(flatten)]
    pub model: ModelFlags,

    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,

    /// Plot the survival curve (or, with --sweep, throws survived against σ): SVG, or PNG
    /// if the name ends in .png.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

/// Combine shards of one `cascade montecarlo` run and print the whole run's result.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The shard files (from --shard I/N).
    #[arg(value_name = "SHARD.json", required = true)]
    pub shards: Vec<PathBuf>,

    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,

    /// Plot the survival curve: SVG, or PNG if the name ends in .png.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

struct Setup {
    juggle: Juggle,
    noise: Noise,
    criteria: Criteria,
    params: Value,
}

fn setup(a: &MonteCarloArgs) -> Result<Setup, UserError> {
    let ss = cascade::pattern::siteswap::ValidSiteswap::parse(&a.pattern)?;
    let (timing, hands) = a.juggle.timing_and_hands()?;
    let model = a.model.model()?;
    let ball_radius = match a.ball_radius {
        Some(r) => check_flag("--ball-radius", r, r > 0.0, "> 0 m and finite")?,
        None => match &model {
            cascade::flight::Model::Ball(b) => b.ball().radius_m,
            _ => 0.0325,
        },
    };
    let noise = Noise {
        sigma_time_s: check_flag(
            "--sigma-time",
            a.sigma_time,
            a.sigma_time >= 0.0,
            ">= 0 s and finite",
        )?,
        sigma_speed_m_s: check_flag(
            "--sigma-speed",
            a.sigma_speed,
            a.sigma_speed >= 0.0,
            ">= 0 m/s and finite",
        )?,
        sigma_angle_rad: check_flag(
            "--sigma-angle",
            a.sigma_angle,
            a.sigma_angle >= 0.0 && a.sigma_angle <= 360.0,
            "in [0, 360] degrees",
        )?
        .to_radians(),
        speed_angle_correlation: check_flag(
            "--speed-angle-correlation",
            a.speed_angle_correlation,
            a.speed_angle_correlation > -1.0 && a.speed_angle_correlation < 1.0,
            "in (-1, 1)",
        )?,
        distribution: match a.distribution {
            DistributionFlag::Gaussian => Distribution::Gaussian,
            DistributionFlag::StudentT => Distribution::StudentT {
                nu: check_flag("--nu", a.nu, a.nu > 2.0, "> 2 (finite variance) and finite")?,
            },
        },
        timing_correction: check_flag(
            "--timing-correction",
            a.timing_correction,
            (0.0..2.0).contains(&a.timing_correction),
            "in [0, 2)",
        )?,
    };
    let criteria = Criteria {
        reach_radius_m: check_flag(
            "--reach-radius",
            a.reach_radius,
            a.reach_radius > 0.0,
            "> 0 m and finite",
        )?,
        ball_radius_m: ball_radius,
        min_phase_fraction: check_flag(
            "--min-phase-fraction",
            a.min_phase_fraction,
            (0.0..1.0).contains(&a.min_phase_fraction),
            "in [0, 1)",
        )?,
    };
    if a.trials == 0 {
        return Err(UserError("--trials must be >= 1, got 0".into()));
    }
    if a.throws == 0 || a.throws > cascade::noise::MAX_THROWS {
        return Err(UserError(format!(
            "--throws must be in [1, 100000000], got {}",
            a.throws
        )));
    }
    let juggle = Juggle::new(ss, timing, hands, model)?;
    let mut m = Map::new();
    a.model.describe(
        &model,
        juggle
            .plans()
            .iter()
            .map(|p| p.speed_m_s)
            .fold(0.0, f64::max),
        &mut m,
    );
    let params = json!({
        "pattern": a.pattern,
        "trials": a.trials,
        "throws": a.throws,
        "seed": a.seed,
        "beat_s": timing.beat_s(),
        "dwell_s": timing.dwell_s(),
        "dwell_ratio": timing.dwell_ratio(),
        "vacant_s": timing.vacant_s(),
        "sigma_time_s": noise.sigma_time_s,
        "sigma_speed_m_s": noise.sigma_speed_m_s,
        "sigma_angle_deg": a.sigma_angle,
        "speed_angle_correlation": noise.speed_angle_correlation,
        "distribution": match noise.distribution { Distribution::Gaussian => json!("gaussian"), Distribution::StudentT { nu } => json!({"student_t_nu": nu}) },
        "timing_correction": noise.timing_correction,
        "reach_radius_m": criteria.reach_radius_m,
        "ball_radius_m": criteria.ball_radius_m,
        "min_phase_fraction": criteria.min_phase_fraction,
        "hand_separation_m": hands.separation_m(),
        "catch_offset_m": hands.catch_offset_m(),
        "model": Value::Object(m),
    });
    Ok(Setup {
        juggle,
        noise,
        criteria,
        params,
    })
}

fn parse_shard(s: &str) -> Result<(u64, u64), UserError> {
    let bad = || UserError(format!("--shard must be I/N with 0 <= I < N, got {s}"));
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (u64, u64) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The trials of slice i of n: [i·K/n, (i+1)·K/n).
fn slice(k: u64, i: u64, n: u64) -> (u64, u64) {
    let at = |j: u64| ((k as u128 * j as u128) / n as u128) as u64;
    (at(i), at(i + 1))
}

fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, UserError> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        if t == 0 || t > 4096 {
            return Err(UserError(format!(
                "--threads must be in [1, 4096], got {t}"
            )));
        }
        b = b.num_threads(t);
    }
    b.build()
        .map_err(|e| UserError(format!("cannot start the worker threads: {e}")))
}

/// Runs trials with a progress bar on stderr (only on a terminal and without --quiet).
fn run_with_progress(mc: &MonteCarlo, lo: u64, hi: u64, quiet: bool, label: &str) -> Totals {
    let done = AtomicU64::new(0);
    let stop = AtomicBool::new(false);
    let show = !quiet && std::io::stderr().is_terminal();
    let total = hi - lo;
    std::thread::scope(|s| {
        if show {
            s.spawn(|| {
                let t0 = std::time::Instant::now();
                while !stop.load(Ordering::Relaxed) {
                    std::thread::sleep(std::time::Duration::from_millis(200));
                    let d = done.load(Ordering::Relaxed);
                    let f = d as f64 / total.max(1) as f64;
                    let w = 30usize;
                    let bar: String = (0..w)
                        .map(|i| if (i as f64) < f * w as f64 { '#' } else { '.' })
                        .collect();
                    let el = t0.elapsed().as_secs_f64();
                    let eta = if d > 0 {
                        el * (total - d) as f64 / d as f64
                    } else {
                        f64::NAN
                    };
                    eprint!("\r{label}[{bar}] {d}/{total} trials, {el:.0} s, ~{eta:.0} s left ");
                    let _ = std::io::stderr().flush();
                }
                eprint!("\r{:width$}\r", "", width = 90);
            });
        }
        let t = mc.run(lo..hi, Some(&done));
        stop.store(true, Ordering::Relaxed);
        t
    })
}

fn hist_json(h: &Histogram) -> Value {
    json!({
        "lo_q": h.lo_q,
        "width_q": h.width_q,
        "counts": h.counts,
        "sum_q": h.sum_q.to_string(),
        "sum_sq_q": h.sum_sq_q.to_string(),
    })
}

fn totals_json(t: &Totals) -> Value {
    json!({
        "trials": t.trials,
        "failures_at": t.failures_at,
        "by_cause": t.by_cause,
        "throws_completed": t.throws_completed.to_string(),
        "timing": hist_json(&t.timing),
        "landing": hist_json(&t.landing),
    })
}

fn bad_shard(path: &Path, what: &str) -> UserError {
    UserError(format!(
        "{}: not a montecarlo shard ({what})",
        path.display()
    ))
}

fn hist_from(v: &Value, path: &Path) -> Result<Histogram, UserError> {
    let int = |k: &str| {
        v.get(k)
            .and_then(Value::as_i64)
            .ok_or_else(|| bad_shard(path, k))
    };
    let big = |k: &str| {
        v.get(k)
            .and_then(Value::as_str)
            .and_then(|s| s.parse::<i128>().ok())
            .ok_or_else(|| bad_shard(path, k))
    };
    let counts: Vec<u64> = v
        .get("counts")
        .and_then(Value::as_array)
        .map(|a| a.iter().filter_map(Value::as_u64).collect())
        .ok_or_else(|| bad_shard(path, "counts"))?;
    if counts.len() != BINS + 2 {
        return Err(bad_shard(path, "counts"));
    }
    Ok(Histogram {
        lo_q: int("lo_q")?,
        width_q: int("width_q")?,
        counts,
        sum_q: big("sum_q")?,
        sum_sq_q: big("sum_sq_q")?,
    })
}

fn totals_from(v: &Value, path: &Path) -> Result<Totals, UserError> {
    let u = |k: &str| {
        v.get(k)
            .and_then(Value::as_u64)
            .ok_or_else(|| bad_shard(path, k))
    };
    let arr = |k: &str| -> Result<Vec<u64>, UserError> {
        v.get(k)
            .and_then(Value::as_array)
            .map(|a| {
                a.iter()
                    .map(|x| x.as_u64().ok_or_else(|| bad_shard(path, k)))
                    .collect::<Result<Vec<_>, _>>()
            })
            .ok_or_else(|| bad_shard(path, k))?
    };
    let bc = arr("by_cause")?;
    if bc.len() != 3 {
        return Err(bad_shard(path, "by_cause"));
    }
    Ok(Totals {
        trials: u("trials")?,
        failures_at: arr("failures_at")?,
        by_cause: [bc[0], bc[1], bc[2]],
        throws_completed: v
            .get("throws_completed")
            .and_then(Value::as_str)
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| bad_shard(path, "throws_completed"))?,
        timing: hist_from(
            v.get("timing").ok_or_else(|| bad_shard(path, "timing"))?,
            path,
        )?,
        landing: hist_from(
            v.get("landing").ok_or_else(|| bad_shard(path, "landing"))?,
            path,
        )?,
    })
}

fn opt(x: Option<f64>) -> Value {
    x.map_or(Value::Null, |v| json!(v))
}

fn hist_summary(h: &Histogram) -> Value {
    json!({
        "count": h.n(),
        "mean": opt(h.mean()),
        "sd": opt(h.sd()),
        "rms": opt(h.rms()),
        "bin_edges": h.edges(),
        "counts": h.counts[1..=BINS].to_vec(),
        "below": h.counts[0],
        "above": h.counts[BINS + 1],
    })
}

/// The result object, from the parameters, the bounds and the totals only.
fn result_json(params: &Value, bounds: &Value, t: &Totals) -> Value {
    let failed = t.failed();
    json!({
        "pattern": params["pattern"],
        "trials": t.trials,
        "throws": params["throws"],
        "seed": params["seed"],
        "parameters": params,
        "first_order_bounds": bounds,
        "failed_trials": failed,
        "failures_by_cause": {"reach": t.by_cause[0], "hand_busy": t.by_cause[1], "collision": t.by_cause[2]},
        "mean_throws_to_failure": opt(t.mean_throws_to_failure()),
        "median_throws_to_failure": t.median_throws_to_failure(),
        "timing_error_s": hist_summary(&t.timing),
        "landing_error_m": hist_summary(&t.landing),
        "survival": t.survival(),
    })
}

fn bounds_json(mc: &MonteCarlo) -> Value {
    serde_json::to_value(mc.first_order_bounds()).unwrap_or(Value::Null)
}

fn print_result(
    params: &Value,
    bounds: &Value,
    t: &Totals,
    as_json: bool,
    plot: Option<&Path>,
) -> Result<(), UserError> {
    let r = result_json(params, bounds, t);
    if let Some(p) = plot {
        let surv = t.survival();
        let step = (surv.len() / 2000).max(1);
        let pts: Vec<(f64, f64)> = surv
            .iter()
            .enumerate()
            .filter(|(i, _)| i % step == 0 || *i == surv.len() - 1)
            .map(|(i, s)| (i as f64, *s))
            .collect();
        let fig = Figure::new(
            format!(
                "Survival of '{}' under motor noise",
                params["pattern"].as_str().unwrap_or("")
            ),
            "throws",
            "fraction of trials still running",
        )
        .with_y_range(0.0, 1.05)
        .with_series(Series::new(
            format!("{} trials", t.trials),
            pts,
            Style::line(Color::palette(0)),
        ))
        .with_note(format!(
            "σ_t = {} s, σ_u = {} m/s, σ_θ = {}°",
            params["sigma_time_s"], params["sigma_speed_m_s"], params["sigma_angle_deg"]
        ));
        write_plot(p, &fig)?;
    }
    if as_json {
        outln!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(());
    }
    outln!(
        "pattern         {} ({} trials of up to {} throws, seed {})",
        r["pattern"].as_str().unwrap_or(""),
        t.trials,
        r["throws"],
        r["seed"]
    );
    outln!(
        "noise           σ_t = {} s, σ_u = {} m/s, σ_θ = {}°, {}",
        params["sigma_time_s"],
        params["sigma_speed_m_s"],
        params["sigma_angle_deg"],
        params["distribution"]
    );
    outln!(
        "failed          {} of {} trials: reach {}, hand busy {}, collision {}",
        t.failed(),
        t.trials,
        t.by_cause[0],
        t.by_cause[1],
        t.by_cause[2]
    );
    outln!(
        "throws to drop  mean {} (survivors count as N), median {}",
        t.mean_throws_to_failure().map_or("-".into(), |m| sig(m, 6)),
        t.median_throws_to_failure()
            .map_or("more than N (over half survive)".into(), |m| m.to_string())
    );
    let surv = t.survival();
    let n = surv.len() - 1;
    let marks: Vec<String> = [1usize, 10, 100, 1000, 10000, 100000]
        .iter()
        .filter(|&&j| j <= n)
        .chain(std::iter::once(&n))
        .map(|&j| format!("{j}: {}", sig(surv[j], 4)))
        .collect();
    outln!("survival        {}", marks.join(", "));
    for (name, h, unit) in [
        ("catch timing", &t.timing, "s"),
        ("landing x", &t.landing, "m"),
    ] {
        outln!(
            "{name:<15} error mean {} {unit}, sd {} {unit} over {} throws",
            h.mean().map_or("-".into(), |m| sig(m, 4)),
            h.sd().map_or("-".into(), |m| sig(m, 4)),
            h.n()
        );
    }
    if let Some(bs) = bounds.as_array() {
        for b in bs {
            let fo = &b["first_order"];
            let ratio = |i: usize| {
                b["bound_over_sigma"][i]
                    .as_f64()
                    .map_or("-".into(), |z| format!("{} σ", sig(z, 3)))
            };
            outln!(
                "paper bounds    throw {}: |δt| < {} s ({}), |δu0| < {} m/s ({}), |δθ| < {}° ({})",
                b["throw"].as_str().unwrap_or(""),
                sig(fo["timing_s"].as_f64().unwrap_or(f64::NAN), 4),
                ratio(0),
                sig(fo["speed_m_s"].as_f64().unwrap_or(f64::NAN), 4),
                ratio(1),
                sig(fo["angle_deg"].as_f64().unwrap_or(f64::NAN), 4),
                ratio(2)
            );
        }
    }
    Ok(())
}

fn write_plot(path: &Path, fig: &Figure) -> Result<(), UserError> {
    let svg = fig.to_svg();
    let bytes = if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
    {
        cascade_plot::svg_to_png(&svg).map_err(|e| UserError(format!("--plot: {e}")))?
    } else {
        svg.into_bytes()
    };
    let mut f = AtomicFile::create(path)?;
    f.writer()
        .write_all(&bytes)
        .map_err(|e| UserError(format!("cannot write {}: {e}", path.display())))?;
    f.commit()
}

fn emit_text(text: &str, output: Option<&Path>) -> Result<(), UserError> {
    match output {
        Some(p) => {
            let mut f = AtomicFile::create(p)?;
            f.writer()
                .write_all(text.as_bytes())
                .map_err(|e| UserError(format!("cannot write {}: {e}", p.display())))?;
            f.commit()
        }
        None => {
            outln!("{}", text.trim_end_matches('\n'));
            Ok(())
        }
    }
}

fn shard_doc(
    params: &Value,
    bounds: &Value,
    index: u64,
    count: u64,
    lo: u64,
    hi: u64,
    t: &Totals,
) -> Value {
    json!({
        "format": FORMAT,
        "version": VERSION,
        "parameters": params,
        "first_order_bounds": bounds,
        "shard": {"index": index, "count": count, "trials_start": lo, "trials_end": hi},
        "totals": totals_json(t),
    })
}

/// Checks shard documents (already parsed) and adds them: (parameters, bounds, totals).
fn combine(docs: &[(PathBuf, Value)]) -> Result<(Value, Value, Totals), UserError> {
    let (p0, d0) = &docs[0];
    let mut covered: Vec<(u64, u64, &Path)> = Vec::new();
    let mut total: Option<Totals> = None;
    let mut indices = std::collections::BTreeSet::new();
    for (path, d) in docs {
        if d.get("format").and_then(Value::as_str) != Some(FORMAT)
            || d.get("version").and_then(Value::as_u64) != Some(VERSION)
        {
            return Err(bad_shard(path, "format"));
        }
        if d["parameters"] != d0["parameters"]
            || d["first_order_bounds"] != d0["first_order_bounds"]
        {
            return Err(UserError(format!(
                "{} and {} come from different runs (their parameters or seeds differ)",
                p0.display(),
                path.display()
            )));
        }
        let s = &d["shard"];
        let g = |k: &str| {
            s.get(k)
                .and_then(Value::as_u64)
                .ok_or_else(|| bad_shard(path, k))
        };
        let (i, n, lo, hi) = (
            g("index")?,
            g("count")?,
            g("trials_start")?,
            g("trials_end")?,
        );
        if n != d0["shard"]["count"].as_u64().unwrap_or(0) {
            return Err(UserError(format!(
                "{} is a shard of {} but {} of {}",
                path.display(),
                n,
                p0.display(),
                d0["shard"]["count"]
            )));
        }
        if !indices.insert(i) {
            return Err(UserError(format!(
                "shard {i}/{n} is given twice ({})",
                path.display()
            )));
        }
        let t = totals_from(&d["totals"], path)?;
        if t.trials != hi - lo
            || t.failures_at.len() as u64 != d["parameters"]["throws"].as_u64().unwrap_or(0)
        {
            return Err(bad_shard(path, "totals do not match the slice"));
        }
        covered.push((lo, hi, path));
        match &mut total {
            None => total = Some(t),
            Some(a) => a.merge(&t),
        }
    }
    covered.sort();
    let k = d0["parameters"]["trials"].as_u64().unwrap_or(0);
    let mut at = 0u64;
    for (lo, hi, path) in &covered {
        if *lo != at {
            return Err(UserError(if *lo > at {
                format!("trials {at}..{lo} are missing: give every shard of the run")
            } else {
                format!(
                    "{} overlaps another shard (trials {lo}..{hi})",
                    path.display()
                )
            }));
        }
        at = *hi;
    }
    if at != k {
        return Err(UserError(format!(
            "trials {at}..{k} are missing: give every shard of the run"
        )));
    }
    Ok((
        d0["parameters"].clone(),
        d0["first_order_bounds"].clone(),
        total.expect("at least one shard"),
    ))
}

fn reparse(v: &Value) -> Result<Value, UserError> {
    Ok(serde_json::from_str(&serde_json::to_string(v)?)?)
}

/// Runs `cascade montecarlo`.
pub fn run(a: MonteCarloArgs) -> Result<(), UserError> {
    let s = setup(&a)?;
    let pool = pool(a.threads)?;
    if let Some(sw) = a.sweep {
        return pool.install(|| sweep(&a, &s, sw));
    }
    let mc = MonteCarlo::new(&s.juggle, s.noise, s.criteria, a.throws, a.seed)?;
    let bounds = bounds_json(&mc);
    let (i, n) = match &a.shard {
        Some(sh) => parse_shard(sh)?,
        None => (0, 1),
    };
    let (lo, hi) = slice(a.trials, i, n);
    let t = pool.install(|| run_with_progress(&mc, lo, hi, a.quiet, ""));
    // through the shard document, exactly as `merge` reads it
    let doc = reparse(&shard_doc(&s.params, &bounds, i, n, lo, hi, &t))?;
    if a.shard.is_some() {
        return emit_text(&(serde_json::to_string(&doc)? + "\n"), a.output.as_deref());
    }
    let (params, bounds, t) = combine(&[(PathBuf::from("run"), doc)])?;
    if let Some(out) = &a.output {
        let text = serde_json::to_string_pretty(&result_json(&params, &bounds, &t))? + "\n";
        emit_text(&text, Some(out))?;
    }
    print_result(&params, &bounds, &t, a.json, a.plot.as_deref())
}

/// Runs `cascade merge`.
pub fn merge(a: MergeArgs) -> Result<(), UserError> {
    let mut docs = Vec::new();
    for p in &a.shards {
        let text = std::fs::read_to_string(p)
            .map_err(|e| UserError(format!("cannot read {}: {e}", p.display())))?;
        let v: Value = serde_json::from_str(&text)
            .map_err(|e| UserError(format!("{}: not JSON: {e}", p.display())))?;
        docs.push((p.clone(), v));
    }
    let (params, bounds, t) = combine(&docs)?;
    print_result(&params, &bounds, &t, a.json, a.plot.as_deref())
}

fn sweep(a: &MonteCarloArgs, s: &Setup, which: SweepFlag) -> Result<(), UserError> {
    let (name, unit) = match which {
        SweepFlag::SigmaTime => ("sigma_time_s", "s"),
        SweepFlag::SigmaSpeed => ("sigma_speed_m_s", "m/s"),
        SweepFlag::SigmaAngle => ("sigma_angle_deg", "°"),
    };
    let mut points = Vec::new();
    let mut bounds = Value::Null;
    for (k, &v) in a.values.iter().enumerate() {
        let v = check_flag(
            "--values",
            v,
            v >= 0.0 && (which != SweepFlag::SigmaAngle || v <= 360.0),
            ">= 0 (angles at most 360°) and finite",
        )?;
        let mut noise = s.noise;
        match which {
            SweepFlag::SigmaTime => noise.sigma_time_s = v,
            SweepFlag::SigmaSpeed => noise.sigma_speed_m_s = v,
            SweepFlag::SigmaAngle => noise.sigma_angle_rad = v.to_radians(),
        }
        let mc = MonteCarlo::new(&s.juggle, noise, s.criteria, a.throws, a.seed)?;
        if k == 0 {
            let mut quiet = noise;
            quiet.sigma_time_s = 0.0;
            bounds = bounds_json(&MonteCarlo::new(
                &s.juggle, quiet, s.criteria, a.throws, a.seed,
            )?);
        }
        let label = format!("{name} = {v} ({}/{}) ", k + 1, a.values.len());
        let t = run_with_progress(&mc, 0, a.trials, a.quiet, &label);
        points.push(json!({
            "value": v,
            "failed_trials": t.failed(),
            "failures_by_cause": {"reach": t.by_cause[0], "hand_busy": t.by_cause[1], "collision": t.by_cause[2]},
            "mean_throws_to_failure": opt(t.mean_throws_to_failure()),
            "median_throws_to_failure": t.median_throws_to_failure(),
            "survival_at_end": t.survival().last().copied().unwrap_or(0.0),
            "timing_error_sd_s": opt(t.timing.sd()),
            "landing_error_sd_m": opt(t.landing.sd()),
        }));
    }
    let mut params = s.params.clone();
    params[name] = json!("swept");
    let doc = json!({"parameters": params, "first_order_bounds": bounds, "sweep": {"parameter": name, "points": points}});
    if let Some(p) = &a.plot {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .map(|q| {
                (
                    q["value"].as_f64().unwrap_or(0.0),
                    q["mean_throws_to_failure"].as_f64().unwrap_or(0.0),
                )
            })
            .collect();
        let med: Vec<(f64, f64)> = points
            .iter()
            .map(|q| {
                (
                    q["value"].as_f64().unwrap_or(0.0),
                    q["median_throws_to_failure"]
                        .as_f64()
                        .unwrap_or(a.throws as f64),
                )
            })
            .collect();
        let mut fig = Figure::new(
            format!("Throws survived against {name}, '{}'", a.pattern),
            format!("{name} ({unit})"),
            "throws before the first drop",
        )
        .with_series(Series::new(
            "mean (survivors count N)",
            pts,
            Style::line(Color::palette(0)),
        ))
        .with_series(Series::new(
            "median",
            med,
            Style::line(Color::palette(1)).dashed(vec![6.0, 4.0]),
        ))
        .with_note(format!("{} trials of up to {} throws", a.trials, a.throws));
        let b0 = &bounds[0]["first_order"];
        let bound = match which {
            SweepFlag::SigmaTime => b0["timing_s"].as_f64(),
            SweepFlag::SigmaSpeed => b0["speed_m_s"].as_f64(),
            SweepFlag::SigmaAngle => b0["angle_deg"].as_f64(),
        };
        if let Some(x) = bound {
            if a.values.iter().any(|&v| v >= x) {
                fig = fig.with_annotation(Annotation::vline(x, "paper's first-order bound"));
            }
        }
        write_plot(p, &fig)?;
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    outln!(
        "{:>12}  {:>8}  {:>10}  {:>8}  {:>6}  {:>9}  {:>9}",
        name,
        "failed",
        "mean",
        "median",
        "reach",
        "hand_busy",
        "collision"
    );
    for q in &points {
        outln!(
            "{:>12}  {:>8}  {:>10}  {:>8}  {:>6}  {:>9}  {:>9}",
            q["value"],
            q["failed_trials"],
            sig(q["mean_throws_to_failure"].as_f64().unwrap_or(f64::NAN), 5),
            q["median_throws_to_failure"]
                .as_u64()
                .map_or("> N".into(), |m| m.to_string()),
            q["failures_by_cause"]["reach"],
            q["failures_by_cause"]["hand_busy"],
            q["failures_by_cause"]["collision"]
        );
    }
    if let Some(b) = bounds.get(0) {
        let fo = &b["first_order"];
        outln!(
            "paper bounds    |δt| < {} s, |δu0| < {} m/s, |δθ| < {}°",
            fo["timing_s"],
            fo["speed_m_s"],
            fo["angle_deg"]
        );
    }
    Ok(())
}
