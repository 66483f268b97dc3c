//! Properties of the expression language, shared by the proptest suite
//! (tests/lagrange_props.rs) and the fuzz target (fuzz/fuzz_targets/expr.rs), over the
//! names of a one-coordinate system with a parameter: x, x_dot, t, a.
//!
//! For any text: parsing never panics, and an error is a parse error whose column lies
//! in the text (or just past it) with a short message. For what parses:
//! - the printed form parses back to the same tree (same print, same values), unless it
//!   exceeds the nesting or length limit (printing parenthesises every operation);
//! - first- and second-order dual numbers agree (the value exactly, the first
//!   derivative to 1e-9 in small trees, whether evaluation fails), and so does the
//!   engine's shared-subexpression Hessian (its L is the tree's value bit for bit);
//! - plain f64 evaluation equals the duals' value exactly where they use the same
//!   floating-point operations (no /, ^ or tan, whose dual formulas round differently);
//! - derivatives agree with central differences where the function is smooth, finite and
//!   of moderate size, and the tree is small with moderate constants and intermediate
//!   values (so that rounding noise amplified by cancellation or absorbed by a large
//!   sum cannot pass for a derivative).
#![allow(dead_code)]

use cascade::lagrange::expr::{parse, BinOp, Expr, ExprError, Func, MAX_SOURCE_CHARS};
use cascade::lagrange::{derive, ExprSystem};
use num_dual::{Dual2_64, Dual64};

/// The parameter a and its value.
pub const PARAM: (&str, f64) = ("a", 0.7);

/// States (x, x_dot, t) at which every expression is checked.
pub const STATES: [[f64; 3]; 3] = [[0.3, -1.2, 0.5], [1.7, 0.4, 2.0], [-0.6, 2.5, 0.0]];

/// The names x, x_dot, t, a.
pub fn names() -> Vec<String> {
    ExprSystem::names(&["x".to_string()], &[(PARAM.0.to_string(), PARAM.1)])
}

fn vars(s: [f64; 3]) -> [f64; 4] {
    [s[0], s[1], s[2], PARAM.1]
}

fn column(e: &ExprError) -> usize {
    match e {
        ExprError::Parse { column, .. }
        | ExprError::UnknownName { column, .. }
        | ExprError::Eval { column, .. } => *column,
    }
}

/// Every property of `src`; a violation is described in the error.
pub fn check(src: &str) -> Result<(), String> {
    let names = names();
    let e = match parse(src, &names) {
        Ok(e) => e,
        Err(err) => return check_error(src, &err),
    };
    round_trip(&e, &names)?;
    let exact = same_ops(&e);
    let small = size(&e).is_some_and(|(nodes, digits)| nodes <= 64 && digits <= 6.0);
    for s in STATES {
        check_at(&e, vars(s), exact, small)?;
    }
    check_engine(src, &e)
}

fn check_error(src: &str, err: &ExprError) -> Result<(), String> {
    let col = column(err);
    let len = src.chars().count().min(MAX_SOURCE_CHARS);
    if col == 0 || col > len + 1 {
        return Err(format!("column {col} outside 1..={}: {err}", len + 1));
    }
    if matches!(err, ExprError::Eval { .. }) {
        return Err(format!("parsing gave an evaluation error: {err}"));
    }
    let msg = err.to_string();
    if msg.chars().count() > 400 {
        return Err(format!("message of {} characters", msg.chars().count()));
    }
    Ok(())
}

fn same(a: &Result<f64, ExprError>, b: &Result<f64, ExprError>) -> bool {
    match (a, b) {
        (Ok(x), Ok(y)) => x.to_bits() == y.to_bits(),
        (Err(_), Err(_)) => true,
        _ => false,
    }
}

fn round_trip(e: &Expr, names: &[String]) -> Result<(), String> {
    let shown = e.to_string();
    match parse(&shown, names) {
        Ok(again) => {
            if again.to_string() != shown {
                return Err(format!("printed {} reprints as {again}", cut(&shown)));
            }
            for s in STATES {
                let (a, b) = (e.eval::<f64>(&vars(s)), again.eval::<f64>(&vars(s)));
                if !same(&a, &b) {
                    return Err(format!(
                        "{} reparsed evaluates {b:?}, not {a:?}",
                        cut(&shown)
                    ));
                }
            }
            Ok(())
        }
        Err(ExprError::Parse { message, .. })
            if message.contains("open inside one another") || message.contains("longer than") =>
        {
            Ok(())
        }
        Err(err) => Err(format!(
            "printed form {} does not parse: {err}",
            cut(&shown)
        )),
    }
}

fn cut(s: &str) -> String {
    s.chars().take(200).collect()
}

/// Whether f64 and dual evaluation use the same floating-point operations for the value.
fn same_ops(e: &Expr) -> bool {
    match e {
        Expr::Num(_) | Expr::Var(..) => true,
        Expr::Neg(a) => same_ops(a),
        Expr::Bin(BinOp::Div | BinOp::Pow, ..) => false,
        Expr::Bin(_, a, b, _) => same_ops(a) && same_ops(b),
        Expr::Call(Func::Tan, ..) => false,
        Expr::Call(_, a, _) => same_ops(a),
    }
}

/// Node count and the sum of |log10| of the constants (how far they can amplify
/// rounding), or None past 64 nodes.
fn size(e: &Expr) -> Option<(usize, f64)> {
    fn walk(e: &Expr, acc: &mut (usize, f64)) -> bool {
        acc.0 += 1;
        if acc.0 > 64 {
            return false;
        }
        match e {
            Expr::Num(v) => {
                acc.1 += if *v == 0.0 {
                    0.0
                } else {
                    v.abs().log10().abs()
                };
                true
            }
            Expr::Var(..) => true,
            Expr::Neg(a) | Expr::Call(_, a, _) => walk(a, acc),
            Expr::Bin(_, a, b, _) => walk(a, acc) && walk(b, acc),
        }
    }
    let mut acc = (0, 0.0);
    walk(e, &mut acc).then_some(acc)
}

/// The largest magnitude of any subexpression's value at `v` (None if one fails): how
/// much precision intermediate values can lose before cancelling or being bounded.
fn largest_intermediate(e: &Expr, v: &[f64; 4]) -> Option<f64> {
    let here = e.eval::<f64>(v).ok()?.abs();
    let below = match e {
        Expr::Num(_) | Expr::Var(..) => 0.0,
        Expr::Neg(a) | Expr::Call(_, a, _) => largest_intermediate(a, v)?,
        Expr::Bin(_, a, b, _) => largest_intermediate(a, v)?.max(largest_intermediate(b, v)?),
    };
    Some(here.max(below))
}

fn check_at(e: &Expr, v: [f64; 4], exact: bool, small: bool) -> Result<(), String> {
    let f = e.eval::<f64>(&v);
    // differences only where no intermediate value is large enough to swamp the step
    let small = small && largest_intermediate(e, &v).is_some_and(|m| m < 1e6);
    for k in 0..4 {
        let d1: Vec<Dual64> = (0..4)
            .map(|i| Dual64::new(v[i], if i == k { 1.0 } else { 0.0 }))
            .collect();
        let d2: Vec<Dual2_64> = (0..4)
            .map(|i| Dual2_64::new(v[i], if i == k { 1.0 } else { 0.0 }, 0.0))
            .collect();
        let (a, b) = (e.eval(&d1), e.eval(&d2));
        let (a, b) = match (a, b) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(_), Err(_)) => continue,
            (a, b) => return Err(format!("dual orders disagree at {v:?}: {a:?} vs {b:?}")),
        };
        // the value by the same operations; the first derivative by chain rules that
        // round differently (to 1e-9 where rounding cannot be amplified much)
        let near = |p: f64, q: f64| eq(p, q) || (p - q).abs() <= 1e-9 * (1.0 + p.abs() + q.abs());
        if a.re.to_bits() != b.re.to_bits() || (small && !near(a.eps, b.v1)) {
            return Err(format!("dual orders disagree at {v:?}: {a:?} vs {b:?}"));
        }
        if exact {
            match &f {
                Ok(x) if eq(*x, a.re) => {}
                Err(_) => {
                    return Err(format!("f64 fails, duals give {} at {v:?}", a.re));
                }
                Ok(x) => return Err(format!("f64 gives {x}, duals {} at {v:?}", a.re)),
            }
        }
        if small {
            // differences of the duals' own value and slope: the same operations as
            // the derivative, so only the differencing is compared
            let dual = |w: [f64; 4]| {
                let d: Vec<Dual64> = (0..4)
                    .map(|i| Dual64::new(w[i], if i == k { 1.0 } else { 0.0 }))
                    .collect();
                e.eval(&d).ok()
            };
            fd_check(|w| dual(w).map(|r| r.re), v, k, a.eps, "first")?;
            fd_check(|w| dual(w).map(|r| r.eps), v, k, b.v2, "second")?;
        }
    }
    Ok(())
}

/// Equal, or both NaN (0 and -0 are equal).
fn eq(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

/// `d` against central differences of `g` along slot k, where g is smooth and moderate.
fn fd_check(
    g: impl Fn([f64; 4]) -> Option<f64>,
    v: [f64; 4],
    k: usize,
    d: f64,
    which: &str,
) -> Result<(), String> {
    let h = 1e-4 * (1.0 + v[k].abs());
    let at = |dx: f64| {
        let mut w = v;
        w[k] += dx;
        g(w).filter(|y| y.is_finite() && y.abs() < 1e6)
    };
    let pts = [at(0.0), at(h), at(-h), at(h / 2.0), at(-h / 2.0)];
    let [Some(f0), Some(fp), Some(fm), Some(fp2), Some(fm2)] = pts else {
        return Ok(());
    };
    if !d.is_finite() || d.abs() > 1e6 {
        return Ok(());
    }
    let big = [f0, fp, fm, fp2, fm2]
        .iter()
        .fold(0.0f64, |m, y| m.max(y.abs()));
    let noise = 1e-12 * (1.0 + big) / h;
    let (fwd, bwd) = ((fp - f0) / h, (f0 - fm) / h);
    let (c1, c2) = ((fp - fm) / (2.0 * h), (fp2 - fm2) / h);
    let tol = 1e-3 * (1.0 + c2.abs()) + 100.0 * noise;
    // smooth here: one-sided slopes agree, and halving the step changes little
    if (fwd - bwd).abs() > tol || (c1 - c2).abs() > tol {
        return Ok(());
    }
    // Richardson: c2 + (c2 - c1)/3 is fourth order
    let fd = c2 + (c2 - c1) / 3.0;
    if (d - fd).abs() > tol {
        return Err(format!(
            "{which} derivative along slot {k} at {v:?}: dual {d}, differences {fd}"
        ));
    }
    Ok(())
}

/// The engine (shared subexpressions, Hessian over x, x_dot, t) on the same text as L and
/// as D: its L is the tree's second-order dual value bit for bit, and a tree that fails
/// to evaluate fails in the engine too.
fn check_engine(src: &str, e: &Expr) -> Result<(), String> {
    let params = [(PARAM.0.to_string(), PARAM.1)];
    let sys = ExprSystem::new(&["x".to_string()], src, Some(src), &params)
        .map_err(|err| format!("the engine refuses what parses: {err}"))?;
    for s in STATES {
        let d2: Vec<Dual2_64> = vars(s).iter().map(|&x| Dual2_64::from(x)).collect();
        let tree = e.eval(&d2);
        match (derive(&sys, s[2], &s[..1], &s[1..2]), tree) {
            (Ok(d), Ok(t)) => {
                if d.lagrangian.to_bits() != t.re.to_bits() {
                    return Err(format!(
                        "engine L {} vs tree {} at {s:?}",
                        d.lagrangian, t.re
                    ));
                }
                if !d.accelerations.iter().all(|a| a.is_finite()) {
                    return Err(format!("non-finite acceleration accepted at {s:?}"));
                }
            }
            (Ok(d), Err(err)) => {
                return Err(format!(
                    "engine gives L = {} where the tree fails: {err}",
                    d.lagrangian
                ))
            }
            (Err(_), _) => {}
        }
    }
    Ok(())
}
