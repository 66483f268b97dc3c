//! `cascade montecarlo` and `cascade merge`: the flags, one library call
//! ([`MonteCarlo::run`], [`MonteCarlo::run_shard`], [`MonteCarlo::sweep`],
//! [`noise::merge_named`]) and the printing: text or JSON, the plot, the progress bar and
//! the output file. The shard document, its checks and every number printed are the
//! library's (`cascade::noise`); a whole run goes through its shard document there, so
//! merged shards print the whole run's bytes.

use crate::flags;
use crate::model_flags::ModelFlags;
use crate::outln;
use crate::output::{sig, AtomicFile};
use crate::UserError;
use cascade::noise::{
    self, Criteria, Distribution, Level, MonteCarlo, Noise, NoiseError, Run, Shard, Sweep,
};
use cascade::param::Param;
use cascade::pattern::juggle::Juggle;
use cascade_plot::{Annotation, Color, Figure, Series, Style};
use clap::{Args, ValueEnum};
use serde::Serialize;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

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
    /// --sigma-azimuth, degrees.
    SigmaAzimuth,
}

/// Monte Carlo survival of a pattern under motor noise: K trials of up to N throws with
/// random release-time, speed, angle (elevation) and azimuth errors; drops by reach (the
/// distance in space from the planned catch point), busy hand or collision (ball centres
/// closer than a diameter in 3D); the survival curve beside the paper's first-order
/// bounds. The hands are laid out in space as for `cascade pattern`.
///
/// Example: cascade montecarlo --pattern 3 --beat 0.25 --dwell-ratio 0.65 --sigma-time 0.01
/// --sigma-speed 0.03 --sigma-angle 1 --trials 10000 --throws 1000 --seed 1 --json
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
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

    /// σ of the launch angle (elevation), degrees (≥ 0).
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub sigma_angle: f64,

    /// σ of the launch azimuth (the throw's horizontal direction), degrees, in [0, 360].
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub sigma_azimuth: f64,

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

    /// Degrees of freedom of --distribution student-t (> 2; default 4).
    #[arg(long, value_name = "NU", allow_negative_numbers = true)]
    pub nu: Option<f64>,

    /// Corrected fraction c of the last catch timing error, in [0, 2): 1 = independent
    /// release errors (default), 0 = a late catch delays the rethrow as much, > 1 over-corrects.
    #[arg(
        long,
        value_name = "C",
        default_value_t = noise::DEFAULT_TIMING_CORRECTION,
        allow_negative_numbers = true
    )]
    pub timing_correction: f64,

    /// Reach radius around the planned catch point, m (> 0).
    #[arg(
        long,
        value_name = "M",
        default_value_t = noise::DEFAULT_REACH_RADIUS_M,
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
    #[arg(long, value_name = "K", default_value_t = noise::DEFAULT_TRIALS as i128, allow_negative_numbers = true)]
    pub trials: i128,

    /// Throws per trial N, in [1, 1e6].
    #[arg(long, value_name = "N", default_value_t = noise::DEFAULT_THROWS as i128, allow_negative_numbers = true)]
    pub throws: i128,

    /// Run even if trials × throws (× the sweep's values) is more than 1e10 throws in
    /// all (about an hour on two cores).
    #[arg(long)]
    pub no_work_limit: bool,

    /// Seed of the random streams (one stream per trial).
    #[arg(long, value_name = "SEED", default_value_t = noise::DEFAULT_SEED)]
    pub seed: u64,

    /// Worker threads, in [1, 4096] (default: all cores). The result does not depend on it.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub threads: Option<i128>,

    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,

    /// Run only slice I of N of the trials and print the shard document (for `cascade
    /// merge`; it is JSON with or without --json).
    #[arg(long, value_name = "I/N", conflicts_with_all = ["sweep", "plot"])]
    pub shard: Option<String>,

    /// Write the result (a run's or a sweep's JSON) to this file as well, or the shard
    /// document instead of stdout; whole or not at all ("-" is stdout).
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
        allow_negative_numbers = true,
        requires = "sweep"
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
#[command(verbatim_doc_comment)]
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

/// The run the flags describe, every value checked by the library.
fn build(a: &MonteCarloArgs) -> Result<MonteCarlo, UserError> {
    let ss = cascade::pattern::siteswap::ValidSiteswap::parse(&a.pattern)?;
    let (timing, hands) = a.juggle.timing_and_hands()?;
    let model = a.model.model()?;
    let mut criteria = Criteria::default();
    if let Some(r) = a.ball_radius {
        criteria = criteria.with_ball_radius_m(r)?;
    }
    let distribution = match (a.distribution, a.nu) {
        (DistributionFlag::Gaussian, None) => Distribution::Gaussian,
        (DistributionFlag::Gaussian, Some(_)) => {
            return Err(UserError::new(
                "--nu is the degrees of freedom of --distribution student-t; it has no meaning for gaussian errors",
            ))
        }
        (DistributionFlag::StudentT, nu) => Distribution::StudentT {
            nu: nu.unwrap_or(4.0),
        },
    };
    let noise = Noise::default()
        .with_sigma_time_s(a.sigma_time)?
        .with_sigma_speed_m_s(a.sigma_speed)?
        .with_sigma_angle_deg(a.sigma_angle)?
        .with_sigma_azimuth_deg(a.sigma_azimuth)?
        .with_speed_angle_correlation(a.speed_angle_correlation)?
        .with_distribution(distribution)?
        .with_timing_correction(a.timing_correction)?;
    let criteria = criteria
        .with_reach_radius_m(a.reach_radius)?
        .with_min_phase_fraction(a.min_phase_fraction)?;
    let juggle = Juggle::new(ss, timing, hands, model)
        .map_err(|e| crate::siteswap::juggle_error(e, &timing))?;
    let mut description = serde_json::Map::new();
    let top_speed = juggle
        .plans()
        .iter()
        .map(|p| p.speed_m_s)
        .fold(0.0, f64::max);
    a.model.describe(&model, top_speed, &mut description);
    let threads = match a.threads {
        Some(t) => Some(Param::Threads.check_whole(t)? as usize),
        None => None,
    };
    MonteCarlo::builder()
        .noise(noise)
        .criteria(criteria)
        .trials(Param::Trials.check_whole(a.trials)?)
        .throws(Param::Throws.check_whole(a.throws)?)
        .seed(a.seed)
        .threads(threads)
        .work_limit((!a.no_work_limit).then_some(noise::DEFAULT_WORK_LIMIT))
        .model_description(description)
        .build(&juggle)
        .map_err(|e| noise_error(e, a.values.len()))
}

/// A library error under the flags that set what it names.
fn noise_error(e: NoiseError, values: usize) -> UserError {
    match e {
        NoiseError::TooMuchWork {
            trials,
            throws,
            points,
            limit,
        } => {
            let sweep = if points > 1 {
                format!(" × {values} --values")
            } else {
                String::new()
            };
            UserError::new(format!(
                "--trials {trials} × --throws {throws}{sweep} is {} throws in all, more than the limit of {limit}: lower them, or pass --no-work-limit to run it anyway",
                trials as u128 * throws as u128 * points as u128
            ))
        }
        NoiseError::ShardSpec { spec } => {
            UserError::new(format!("--shard must be I/N with 0 <= I < N, got {spec:?}"))
        }
        NoiseError::NoSuchShard { index, count } => UserError::new(format!(
            "--shard must be I/N with 0 <= I < N, got {index}/{count}"
        )),
        e => flags::named(e, VALUES),
    }
}

/// Runs `work` with a progress bar on stderr (only on a terminal and without --quiet):
/// the counter it is given goes through `labels.len()` bars of `per_bar` trials each.
fn with_progress<T>(
    quiet: bool,
    per_bar: u64,
    labels: &[String],
    work: impl FnOnce(&AtomicU64) -> T,
) -> T {
    let done = AtomicU64::new(0);
    let stop = AtomicBool::new(false);
    let show = !quiet && std::io::stderr().is_terminal() && !labels.is_empty();
    let total = per_bar.max(1);
    std::thread::scope(|s| {
        if show {
            s.spawn(|| {
                let (mut bar, mut t0) = (0usize, std::time::Instant::now());
                while !stop.load(Ordering::Relaxed) {
                    std::thread::sleep(std::time::Duration::from_millis(200));
                    let all = done.load(Ordering::Relaxed);
                    let k = ((all / total) as usize).min(labels.len() - 1);
                    if k != bar {
                        (bar, t0) = (k, std::time::Instant::now());
                    }
                    let d = (all - k as u64 * total).min(total);
                    let f = d as f64 / total as f64;
                    let w = 30usize;
                    let line: String = (0..w)
                        .map(|i| if (i as f64) < f * w as f64 { '#' } else { '.' })
                        .collect();
                    let el = t0.elapsed().as_secs_f64();
                    let eta = if d > 0 {
                        el * (total - d) as f64 / d as f64
                    } else {
                        f64::NAN
                    };
                    let label = &labels[k];
                    eprint!("\r{label}[{line}] {d}/{total} trials, {el:.0} s, ~{eta:.0} s left ");
                    let _ = std::io::stderr().flush();
                }
                eprint!("\r{:width$}\r", "", width = 90);
            });
        }
        let r = work(&done);
        stop.store(true, Ordering::Relaxed);
        r
    })
}

/// A value as one line of JSON (how the text output has always shown parameters).
fn js(v: &impl Serialize) -> String {
    serde_json::to_string(v).unwrap_or_default()
}

fn write_plot(path: &Path, fig: &Figure) -> Result<(), UserError> {
    let svg = fig.to_svg();
    let bytes = if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
    {
        cascade_plot::svg_to_png(&svg).map_err(|e| UserError::new(format!("--plot: {e}")))?
    } else {
        svg.into_bytes()
    };
    let mut f = AtomicFile::create(path)?;
    f.writer()
        .write_all(&bytes)
        .map_err(|e| UserError::io(format!("cannot write {}: {e}", path.display())))?;
    f.commit()
}

fn emit_text(text: &str, output: Option<&Path>) -> Result<(), UserError> {
    match output {
        Some(p) if p.as_os_str() != "-" => {
            let mut f = AtomicFile::create(p)?;
            f.writer()
                .write_all(text.as_bytes())
                .map_err(|e| UserError::io(format!("cannot write {}: {e}", p.display())))?;
            f.commit()
        }
        _ => {
            outln!("{}", text.trim_end_matches('\n'));
            Ok(())
        }
    }
}

fn print_run(r: &Run, as_json: bool, plot: Option<&Path>) -> Result<(), UserError> {
    let p = &r.parameters;
    if let Some(path) = plot {
        let surv = &r.survival;
        let step = (surv.len() / 2000).max(1);
        let pts: Vec<(f64, f64)> = surv
            .iter()
            .enumerate()
            .filter(|(i, _)| i % step == 0 || *i == surv.len() - 1)
            .map(|(i, s)| (i as f64, *s))
            .collect();
        let fig = Figure::new(
            format!("Survival of '{}' under motor noise", r.pattern),
            "throws",
            "fraction of trials still running",
        )
        .with_y_range(0.0, 1.05)
        .with_series(Series::new(
            format!("{} trials", r.trials),
            pts,
            Style::line(Color::palette(0)),
        ))
        .with_note(format!(
            "σ_t = {} s, σ_u = {} m/s, σ_θ = {}°{}",
            js(&p.sigma_time_s),
            js(&p.sigma_speed_m_s),
            js(&p.sigma_angle_deg),
            azimuth_text(p)
        ));
        write_plot(path, &fig)?;
    }
    if as_json {
        outln!("{}", serde_json::to_string_pretty(r)?);
        return Ok(());
    }
    outln!(
        "pattern         {} ({} trials of up to {} throws, seed {})",
        r.pattern,
        r.trials,
        r.throws,
        r.seed
    );
    outln!(
        "noise           σ_t = {} s, σ_u = {} m/s, σ_θ = {}°{}, {}",
        js(&p.sigma_time_s),
        js(&p.sigma_speed_m_s),
        js(&p.sigma_angle_deg),
        azimuth_text(p),
        js(&p.distribution)
    );
    let c = &r.failures_by_cause;
    outln!(
        "failed          {} of {} trials: reach {}, hand busy {}, collision {}",
        r.failed_trials,
        r.trials,
        c.reach,
        c.hand_busy,
        c.collision
    );
    outln!(
        "throws to drop  mean {} (survivors count as N), median {}",
        r.mean_throws_to_failure.map_or("-".into(), |m| sig(m, 6)),
        r.median_throws_to_failure
            .map_or("more than N (over half survive)".into(), |m| m.to_string())
    );
    let surv = &r.survival;
    let n = surv.len() - 1;
    let marks: Vec<String> = [1usize, 10, 100, 1000, 10000, 100000]
        .iter()
        .filter(|&&j| j < n)
        .chain(std::iter::once(&n))
        .map(|&j| format!("{j}: {}", sig(surv[j], 4)))
        .collect();
    outln!("survival        {}", marks.join(", "));
    for (name, h, unit) in [
        ("catch timing", &r.timing_error_s, "s"),
        ("landing x", &r.landing_error_m, "m"),
    ] {
        outln!(
            "{name:<15} error mean {} {unit}, sd {} {unit} over {} throws",
            h.mean.map_or("-".into(), |m| sig(m, 4)),
            h.sd.map_or("-".into(), |m| sig(m, 4)),
            h.count
        );
    }
    for b in &r.first_order_bounds {
        let fo = &b.first_order;
        let ratio =
            |i: usize| b.bound_over_sigma[i].map_or("-".into(), |z| format!("{} σ", sig(z, 3)));
        outln!(
            "paper bounds    throw {}: |δt| < {} s ({}), |δu0| < {} m/s ({}), |δθ| < {}° ({})",
            b.throw,
            sig(fo.timing_s, 4),
            ratio(0),
            sig(fo.speed_m_s, 4),
            ratio(1),
            sig(fo.angle_deg, 4),
            ratio(2)
        );
    }
    Ok(())
}

/// ", σ_φ = X°" for a run with azimuth noise (a planar run's text is as it was).
fn azimuth_text(p: &noise::Parameters) -> String {
    if p.sigma_azimuth_deg == 0.0 {
        String::new()
    } else {
        format!(", σ_φ = {}°", js(&p.sigma_azimuth_deg))
    }
}

/// The flag a sweep's values are given with stands for the swept parameter.
const VALUES: &[(Param, &str)] = &[
    (Param::SigmaTime, "--values"),
    (Param::SigmaSpeed, "--values"),
    (Param::SigmaAngle, "--values"),
    (Param::SigmaAzimuth, "--values"),
];

/// Runs `cascade montecarlo`.
pub fn run(a: MonteCarloArgs) -> Result<(), UserError> {
    let mc = build(&a)?;
    if let Some(sw) = a.sweep {
        let level = match sw {
            SweepFlag::SigmaTime => Level::SigmaTime,
            SweepFlag::SigmaSpeed => Level::SigmaSpeed,
            SweepFlag::SigmaAngle => Level::SigmaAngle,
            SweepFlag::SigmaAzimuth => Level::SigmaAzimuth,
        };
        let labels: Vec<String> = (a.values.iter().enumerate())
            .map(|(k, v)| format!("{} = {v} ({}/{}) ", level.key(), k + 1, a.values.len()))
            .collect();
        let sweep = with_progress(a.quiet, mc.trials(), &labels, |done| {
            mc.sweep(level, &a.values, Some(done))
        })
        .map_err(|e| noise_error(e, a.values.len()))?;
        if let Some(out) = &a.output {
            emit_text(&(serde_json::to_string_pretty(&sweep)? + "\n"), Some(out))?;
        }
        return print_sweep(&sweep, a.json, a.plot.as_deref());
    }
    let Some(spec) = &a.shard else {
        let run = with_progress(a.quiet, mc.trials(), &[String::new()], |done| {
            mc.run(Some(done))
        })?;
        if let Some(out) = &a.output {
            emit_text(&(serde_json::to_string_pretty(&run)? + "\n"), Some(out))?;
        }
        return print_run(&run, a.json, a.plot.as_deref());
    };
    let (i, n) = noise::parse_shard(spec).map_err(|e| noise_error(e, 0))?;
    let slice = mc.slice(i, n).map_err(|e| noise_error(e, 0))?;
    let size = slice.trials_end - slice.trials_start;
    let shard = with_progress(a.quiet, size, &[String::new()], |done| {
        mc.run_shard(i, n, Some(done))
    })?;
    emit_text(&(shard.to_json() + "\n"), a.output.as_deref())
}

/// Runs `cascade merge`.
pub fn merge(a: MergeArgs) -> Result<(), UserError> {
    let mut shards = Vec::new();
    for p in &a.shards {
        let name = p.display().to_string();
        let file = std::fs::File::open(p)
            .map_err(|e| UserError::io(format!("cannot read {name}: {e}")))?;
        // a file known to be too long is refused unread; at most the library's limit is
        // read of any other (a pipe, a device)
        if file
            .metadata()
            .is_ok_and(|m| m.len() > noise::MAX_SHARD_BYTES)
        {
            return Err(noise::MergeError::TooLarge {
                file: name,
                limit: noise::MAX_SHARD_BYTES,
            }
            .into());
        }
        let shard = Shard::from_reader(file, &name)?;
        shards.push((name, shard));
    }
    merge_shards(&shards, a.json, a.plot.as_deref())
}

/// Merges named shards and prints the whole run (text or JSON), plotting it if asked.
pub fn merge_shards(
    shards: &[(String, Shard)],
    as_json: bool,
    plot: Option<&Path>,
) -> Result<(), UserError> {
    let run = noise::merge_named(shards)?;
    print_run(&run, as_json, plot)
}

fn print_sweep(s: &Sweep, as_json: bool, plot: Option<&Path>) -> Result<(), UserError> {
    let p = &s.parameters;
    let level = s.sweep.parameter;
    let name = level.key();
    let points = &s.sweep.points;
    let first = s.first_order_bounds.first().map(|b| b.first_order);
    if let Some(path) = plot {
        let unit = match level {
            Level::SigmaTime => "s",
            Level::SigmaSpeed => "m/s",
            Level::SigmaAngle | Level::SigmaAzimuth => "°",
        };
        let mean: Vec<(f64, f64)> = points
            .iter()
            .map(|q| (q.value, q.mean_throws_to_failure.unwrap_or(0.0)))
            .collect();
        let median: Vec<(f64, f64)> = points
            .iter()
            .map(|q| {
                let m = q.median_throws_to_failure;
                (q.value, m.map_or(p.throws as f64, |m| m as f64))
            })
            .collect();
        let mut fig = Figure::new(
            format!("Throws survived against {name}, '{}'", p.pattern),
            format!("{name} ({unit})"),
            "throws before the first drop",
        )
        .with_series(Series::new(
            "mean (survivors count N)",
            mean,
            Style::line(Color::palette(0)),
        ))
        .with_series(Series::new(
            "median",
            median,
            Style::line(Color::palette(1)).dashed(vec![6.0, 4.0]),
        ))
        .with_note(format!("{} trials of up to {} throws", p.trials, p.throws));
        let bound = first.and_then(|fo| match level {
            Level::SigmaTime => Some(fo.timing_s),
            Level::SigmaSpeed => Some(fo.speed_m_s),
            Level::SigmaAngle => Some(fo.angle_deg),
            // the paper bounds no azimuth error
            Level::SigmaAzimuth => None,
        });
        if let Some(x) = bound {
            if points.iter().any(|q| q.value >= x) {
                fig = fig.with_annotation(Annotation::vline(x, "paper's first-order bound"));
            }
        }
        write_plot(path, &fig)?;
    }
    if as_json {
        outln!("{}", serde_json::to_string_pretty(s)?);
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
    // The numbers of the first, second and last three columns have always been printed
    // as JSON values, unpadded.
    for q in points {
        let c = &q.failures_by_cause;
        outln!(
            "{}  {}  {:>10}  {:>8}  {}  {}  {}",
            js(&q.value),
            q.failed_trials,
            sig(q.mean_throws_to_failure.unwrap_or(f64::NAN), 5),
            q.median_throws_to_failure
                .map_or("> N".into(), |m| m.to_string()),
            c.reach,
            c.hand_busy,
            c.collision
        );
    }
    if let Some(fo) = first {
        outln!(
            "paper bounds    |δt| < {} s, |δu0| < {} m/s, |δθ| < {}°",
            js(&fo.timing_s),
            js(&fo.speed_m_s),
            js(&fo.angle_deg)
        );
    }
    Ok(())
}
