//! `cascade lagrange`: equations of motion from a Lagrangian written on the command line.

use crate::flags::named;
use crate::outln;
use crate::UserError;
use cascade::integrate::{Direction, Settings};
use cascade::lagrange::expr::{parse_condition, window, ExprError};
use cascade::lagrange::{
    accelerations, simulate, ExprSystem, LagrangeError, PointBall, RunSettings, MAX_COORDINATES,
};
use cascade::param::Param;
use clap::{Args, ValueEnum};
use serde_json::{json, Map, Value};

/// Output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// A summary: the final state.
    Text,
    /// Every sample as CSV: t, the coordinates, the velocities.
    Csv,
}

/// Derive and integrate the Euler-Lagrange equations d/dt(∂L/∂q̇) - ∂L/∂q + ∂D/∂q̇ = 0
/// of a Lagrangian L and a Rayleigh dissipation function D written as expressions.
///
/// Expressions: numbers, the coordinates, their velocities <name>_dot, t, parameters;
/// + - * / ^ and parentheses; sqrt, sin, cos, tan, exp, ln, abs.
///
/// Example: cascade lagrange --coords x,y --lagrangian '0.5*m*(x_dot^2 + y_dot^2) - m*g*y'
///   --dissipation '0.5*c*(x_dot^2 + y_dot^2)' --param m=0.12,g=9.80665,c=0.01
///   --initial x=0,y=0,x_dot=3.86,y_dot=4.6 --until 'y < 0'
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct LagrangeArgs {
    /// Generalized coordinates, comma-separated names (1 to 256).
    #[arg(long, value_name = "NAMES", required_unless_present = "check")]
    pub coords: Option<String>,

    /// The Lagrangian L(q, q̇, t), J.
    #[arg(
        long,
        value_name = "EXPR",
        required_unless_present = "check",
        allow_hyphen_values = true
    )]
    pub lagrangian: Option<String>,

    /// The Rayleigh dissipation function D(q, q̇), W (default: none).
    #[arg(long, value_name = "EXPR", allow_hyphen_values = true)]
    pub dissipation: Option<String>,

    /// Parameters, comma-separated name=value.
    #[arg(long, value_name = "NAME=VALUE,...", allow_hyphen_values = true)]
    pub param: Option<String>,

    /// Initial coordinates and velocities, comma-separated name=value (missing ones are 0).
    #[arg(long, value_name = "NAME=VALUE,...", allow_hyphen_values = true)]
    pub initial: Option<String>,

    /// Stop when this condition becomes true (e.g. 'y < 0'); a condition already true at
    /// t = 0 counts only once it has become false and true again.
    #[arg(long, value_name = "CONDITION", allow_hyphen_values = true)]
    pub until: Option<String>,

    /// Longest time to integrate, s (> 0).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 10.0,
        allow_negative_numbers = true
    )]
    pub t_end: f64,

    /// Spacing of the trajectory samples, s (> 0).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0.01,
        allow_negative_numbers = true
    )]
    pub step: f64,

    /// Integrator tolerance, relative and absolute alike (rtol = atol), in [1e-15, 1e-2].
    /// Tighter values hold conserved quantities longer, looser ones run faster; at the
    /// default a chain of 20 pendulum links keeps its energy to about 1e-13 of the energy
    /// of its motion over 10 s.
    #[arg(
        long,
        value_name = "TOL",
        default_value_t = 1e-12,
        allow_negative_numbers = true
    )]
    pub tolerance: f64,

    /// Print one JSON object: the final state and the trajectory.
    #[arg(long, conflicts_with = "format")]
    pub json: bool,

    /// Output format without --json.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,

    /// Show that the derived accelerations of the planar ball equal the hand-derived
    /// equations of the flight models (ideal, linear and quadratic drag).
    #[arg(long)]
    pub check: bool,
}

/// Both tolerances are set by --tolerance.
const TOLERANCE_FLAG: &[(Param, &str)] = &[
    (Param::RelativeTolerance, "--tolerance"),
    (Param::AbsoluteTolerance, "--tolerance"),
];

/// How much of a source an error message shows around the column, in characters.
const SOURCE_WINDOW: usize = 60;

/// An expression error: the message, then at most [`SOURCE_WINDOW`] characters of the
/// source around the column ("…" where cut) with a caret under the column.
fn expr_error(flag: &str, src: &str, e: ExprError) -> UserError {
    let col = match &e {
        ExprError::Parse { column, .. }
        | ExprError::UnknownName { column, .. }
        | ExprError::Eval { column, .. } => *column,
    };
    let chars: Vec<char> = src.chars().collect();
    let at = col.saturating_sub(1).min(chars.len());
    let start = at.saturating_sub(SOURCE_WINDOW / 2);
    let end = (start + SOURCE_WINDOW).min(chars.len());
    let mut line = String::new();
    let mut caret = at - start;
    if start > 0 {
        line.push('…');
        caret += 1;
    }
    // control characters would break the caret's alignment
    line.extend(
        chars[start..end]
            .iter()
            .map(|&c| if c.is_control() { ' ' } else { c }),
    );
    if end < chars.len() {
        line.push('…');
    }
    UserError::new(format!("{flag}: {e}\n  {line}\n  {}^", " ".repeat(caret)))
}

/// A user's value in a message: at most 40 characters of it.
fn short(s: &str) -> String {
    window(s, 40)
}

fn is_name(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|f| f.is_alphabetic() || f == '_')
        && c.all(|x| x.is_alphanumeric() || x == '_')
}

fn pairs(flag: &str, s: &str) -> Result<Vec<(String, f64)>, UserError> {
    let mut out = Vec::new();
    for item in s.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (n, v) = item.split_once('=').ok_or_else(|| {
            UserError::new(format!(
                "{flag}: expected name=value, got '{}'",
                short(item)
            ))
        })?;
        let (n, v) = (n.trim(), v.trim());
        if !is_name(n) {
            return Err(UserError::new(format!(
                "{flag}: '{}' is not a valid name",
                short(n)
            )));
        }
        let x: f64 = v.parse().map_err(|_| {
            UserError::new(format!(
                "{flag}: {} must be a number, got '{}'",
                short(n),
                short(v)
            ))
        })?;
        if !x.is_finite() {
            return Err(UserError::new(format!(
                "{flag}: {} must be finite, got {x}",
                short(n)
            )));
        }
        if out.iter().any(|(m, _)| m == n) {
            return Err(UserError::new(format!(
                "{flag}: {} is given twice",
                short(n)
            )));
        }
        out.push((n.to_string(), x));
    }
    Ok(out)
}

fn run_check() -> Result<(), UserError> {
    outln!("Derived accelerations (automatic differentiation of L and D) against the hand-derived");
    outln!("equations of the flight models, planar ball m = 0.12 kg, g = 9.80665 m/s², 1000 states each:");
    let g = 9.80665;
    let m = 0.12;
    let mut worst_all: f64 = 0.0;
    for (name, c, k) in [
        ("ideal (eqs. 41-44)", 0.0, 0.0),
        ("linear drag (eqs. 29-30)", 0.012, 0.0),
        ("quadratic drag (eqs. 24-25)", 0.0, 0.0012),
    ] {
        let sys = PointBall::planar(m, g, c, k);
        let mut worst: f64 = 0.0;
        let mut seed = 0x9E37_79B9_7F4A_7C15u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..1000 {
            let (q, v) = ([5.0 * rnd(), 5.0 * rnd()], [20.0 * rnd(), 20.0 * rnd()]);
            let a = accelerations(&sys, 0.0, &q, &v)?;
            let sp = v[0].hypot(v[1]);
            let (lam, b) = (c / m, k / m);
            let hand = [-lam * v[0] - b * sp * v[0], -g - lam * v[1] - b * sp * v[1]];
            for i in 0..2 {
                worst = worst.max((a[i] - hand[i]).abs() / (1.0 + hand[i].abs()));
            }
        }
        worst_all = worst_all.max(worst);
        outln!("  {name:<28} largest relative difference {worst:.2e}");
    }
    if worst_all > 1e-12 {
        return Err(UserError::new(format!(
            "check failed: difference {worst_all:e} exceeds 1e-12"
        )));
    }
    outln!("all within 1e-12");
    Ok(())
}

pub fn run(a: LagrangeArgs) -> Result<(), UserError> {
    if a.check {
        return run_check();
    }
    let coords_src = a.coords.clone().unwrap_or_default();
    let coords: Vec<String> = coords_src
        .split(',')
        .map(|c| c.trim().to_string())
        .filter(|c| !c.is_empty())
        .collect();
    if coords.is_empty() || coords.len() > MAX_COORDINATES {
        return Err(UserError::new(format!(
            "--coords must name 1 to {MAX_COORDINATES} coordinates, got {}",
            coords.len()
        )));
    }
    for (i, c) in coords.iter().enumerate() {
        if !is_name(c) || c == "t" || c.ends_with("_dot") {
            return Err(UserError::new(format!(
                "--coords: '{}' is not a valid coordinate name",
                short(c)
            )));
        }
        if coords[..i].contains(c) {
            return Err(UserError::new(format!(
                "--coords: {} is given twice",
                short(c)
            )));
        }
    }
    let params = pairs("--param", a.param.as_deref().unwrap_or(""))?;
    let reserved = ExprSystem::names(&coords, &[]);
    for (p, _) in &params {
        if reserved.contains(p) {
            return Err(UserError::new(format!(
                "--param: {} is already a coordinate, velocity or t",
                short(p)
            )));
        }
    }
    let l_src = a.lagrangian.clone().unwrap_or_default();
    let sys =
        ExprSystem::new(&coords, &l_src, a.dissipation.as_deref(), &params).map_err(|e| {
            let (flag, src) =
                if cascade::lagrange::expr::parse(&l_src, &ExprSystem::names(&coords, &params))
                    .is_err()
                {
                    ("--lagrangian", l_src.as_str())
                } else {
                    ("--dissipation", a.dissipation.as_deref().unwrap_or(""))
                };
            expr_error(flag, src, e)
        })?;
    let n = coords.len();
    let mut q0 = vec![0.0; n];
    let mut qd0 = vec![0.0; n];
    for (name, v) in pairs("--initial", a.initial.as_deref().unwrap_or(""))? {
        if let Some(i) = coords.iter().position(|c| *c == name) {
            q0[i] = v;
        } else if let Some(i) = coords.iter().position(|c| format!("{c}_dot") == name) {
            qd0[i] = v;
        } else {
            let allowed = &reserved[..2 * n];
            let mut shown: Vec<String> = allowed.iter().take(8).map(|a| short(a)).collect();
            if allowed.len() > 8 {
                shown.push(format!("and {} more", allowed.len() - 8));
            }
            return Err(UserError::new(format!(
                "--initial: {} is neither a coordinate nor a velocity (allowed: {})",
                short(&name),
                shown.join(", ")
            )));
        }
    }
    // The library's ranges, reported under these flags (flags::FLAGS).
    let t_end = Param::EndTime.check(a.t_end)?;
    let step = Param::SampleStep.check(a.step)?;
    let names = ExprSystem::names(&coords, &params);
    let cond = a
        .until
        .as_deref()
        .map(|u| parse_condition(u, &names).map_err(|e| expr_error("--until", u, e)))
        .transpose()?;
    let pvals: Vec<f64> = params.iter().map(|(_, v)| *v).collect();
    let eval_error = std::cell::RefCell::new(None);
    let g = |t: f64, q: &[f64], qd: &[f64]| -> f64 {
        let c = cond.as_ref().expect("event only with a condition");
        let mut v: Vec<f64> = q.to_vec();
        v.extend_from_slice(qd);
        v.push(t);
        v.extend_from_slice(&pvals);
        match (c.lhs.eval::<f64>(&v), c.rhs.eval::<f64>(&v)) {
            (Ok(l), Ok(r)) => l - r,
            (Err(e), _) | (_, Err(e)) => {
                eval_error.borrow_mut().get_or_insert(e);
                f64::NAN
            }
        }
    };
    let event = cond.as_ref().map(|c| {
        (
            &g as &dyn Fn(f64, &[f64], &[f64]) -> f64,
            if c.falling() {
                Direction::Falling
            } else {
                Direction::Rising
            },
        )
    });
    let settings = RunSettings {
        t_end,
        sample_dt: step,
        integrator: Settings::default()
            .with_tolerance(a.tolerance, a.tolerance)
            .map_err(|e| named(e, TOLERANCE_FLAG))?,
    };
    let tr = simulate(&sys, &q0, &qd0, settings, event).map_err(|e| match e {
        e @ LagrangeError::TooManySamples { .. } => UserError::new(e.to_string().replacen(
            "t_end / sample_dt",
            &format!("--t-end {t_end:?} / --step {step:?}"),
            1,
        )),
        e => e.into(),
    })?;
    if let Some(e) = eval_error.borrow_mut().take() {
        return Err(expr_error("--until", a.until.as_deref().unwrap_or(""), e));
    }
    let state = |s: &cascade::lagrange::Sample| {
        let mut m = Map::new();
        m.insert("t".into(), json!(s.t));
        for (i, c) in coords.iter().enumerate() {
            m.insert(c.clone(), json!(s.q[i]));
        }
        for (i, c) in coords.iter().enumerate() {
            m.insert(format!("{c}_dot"), json!(s.qd[i]));
        }
        Value::Object(m)
    };
    if a.json {
        let v = json!({
            "coords": coords,
            "stopped_by_event": tr.stopped_by_event,
            "final": state(&tr.last),
            "trajectory": tr.samples.iter().map(state).collect::<Vec<_>>(),
        });
        outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    match a.format {
        Format::Csv => {
            let mut header = vec!["t".to_string()];
            header.extend(coords.iter().cloned());
            header.extend(coords.iter().map(|c| format!("{c}_dot")));
            outln!("{}", header.join(","));
            let mut buf = ryu::Buffer::new();
            for s in &tr.samples {
                let mut row = vec![buf.format(s.t).to_string()];
                row.extend(s.q.iter().chain(&s.qd).map(|v| buf.format(*v).to_string()));
                outln!("{}", row.join(","));
            }
        }
        Format::Text => {
            let mut b = ryu::Buffer::new();
            outln!(
                "{} at t = {} s after {} samples",
                if tr.stopped_by_event {
                    "stopped by --until"
                } else {
                    "reached --t-end"
                },
                b.format(tr.last.t),
                tr.samples.len()
            );
            for (i, c) in coords.iter().enumerate() {
                let q = b.format(tr.last.q[i]).to_string();
                outln!("  {c} = {q}    {c}_dot = {}", b.format(tr.last.qd[i]));
            }
        }
    }
    Ok(())
}
