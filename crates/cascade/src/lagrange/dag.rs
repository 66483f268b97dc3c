//! An [`Expr`] evaluated with common subexpressions shared: each distinct subexpression
//! is computed once per evaluation, and its value is dropped after its last use.
//!
//! A Lagrangian written out by hand repeats itself: in a chain of n pendulum links the
//! velocity of link k is the sum of the first k terms cos(q_j) q̇_j, and each prefix sum
//! appears in every later link's, so the tree holds O(n²) operations where only O(n)
//! are distinct. In dual numbers over (q, q̇, t) every operation costs O(n²) itself,
//! so sharing is what keeps a 20-coordinate system practical.
//!
//! The results, and the errors, are exactly those of [`Expr::eval`]: the distinct
//! operations run in the order of their first occurrence in the tree's own evaluation
//! order, on the same operands, and an error is reported at its first occurrence (the
//! one the tree would have reached first).

use super::expr::{binary, call, power_of_number, BinOp, Expr, ExprError, Func};
use num_dual::DualNum;
use std::collections::HashMap;

/// One distinct operation; operands are indices of earlier operations.
#[derive(Clone, Debug, PartialEq)]
enum Op {
    Num(f64),
    Var(usize),
    Neg(usize),
    /// Operator, operands, the operator's column.
    Bin(BinOp, usize, usize, usize),
    /// Base, the exponent (a number), the operator's column.
    PowNum(usize, f64, usize),
    /// Function, argument, the function's column.
    Call(Func, usize, usize),
}

/// What makes two operations the same (columns aside).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Num(u64),
    Var(usize),
    Neg(usize),
    Bin(BinOp, usize, usize),
    PowNum(usize, u64),
    Call(Func, usize),
}

/// An expression as a list of distinct operations in evaluation order.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Dag {
    ops: Vec<Op>,
    /// For each operation, the index of the last operation that reads it (the root:
    /// `usize::MAX`, never dropped).
    last_use: Vec<usize>,
}

impl Dag {
    /// The distinct operations of `e`.
    pub(crate) fn new(e: &Expr) -> Self {
        let mut dag = Dag {
            ops: Vec::new(),
            last_use: Vec::new(),
        };
        let mut seen = HashMap::new();
        dag.intern(e, &mut seen);
        if let Some(root) = dag.last_use.last_mut() {
            *root = usize::MAX;
        }
        dag
    }

    /// Adds `e` (its operands first, in the order [`Expr::eval`] evaluates them) and
    /// returns its index; an operation already present is reused.
    fn intern(&mut self, e: &Expr, seen: &mut HashMap<Key, usize>) -> usize {
        let (key, op) = match e {
            Expr::Num(v) => (Key::Num(v.to_bits()), Op::Num(*v)),
            Expr::Var(i, _) => (Key::Var(*i), Op::Var(*i)),
            Expr::Neg(a) => {
                let a = self.intern(a, seen);
                (Key::Neg(a), Op::Neg(a))
            }
            Expr::Bin(BinOp::Pow, a, b, col) if matches!(b.as_ref(), Expr::Num(_)) => {
                let a = self.intern(a, seen);
                let Expr::Num(n) = b.as_ref() else {
                    unreachable!("matched as a number above")
                };
                (Key::PowNum(a, n.to_bits()), Op::PowNum(a, *n, *col))
            }
            Expr::Bin(op, a, b, col) => {
                let a = self.intern(a, seen);
                let b = self.intern(b, seen);
                (Key::Bin(*op, a, b), Op::Bin(*op, a, b, *col))
            }
            Expr::Call(f, a, col) => {
                let a = self.intern(a, seen);
                (Key::Call(*f, a), Op::Call(*f, a, *col))
            }
        };
        if let Some(&i) = seen.get(&key) {
            return i;
        }
        let i = self.ops.len();
        let reads: &[usize] = match &op {
            Op::Num(_) | Op::Var(_) => &[],
            Op::Neg(a) | Op::PowNum(a, _, _) | Op::Call(_, a, _) => std::slice::from_ref(a),
            Op::Bin(_, a, b, _) => &[*a, *b],
        };
        for &r in reads {
            self.last_use[r] = i;
        }
        self.ops.push(op);
        self.last_use.push(i);
        seen.insert(key, i);
        i
    }

    /// Evaluates with `vars[i]` for slot i: the value and error of [`Expr::eval`].
    pub(crate) fn eval<D: DualNum<Primitive = f64>>(&self, vars: &[D]) -> Result<D, ExprError> {
        let mut vals: Vec<Option<D>> = Vec::with_capacity(self.ops.len());
        for (i, op) in self.ops.iter().enumerate() {
            // An operand read for the last time is moved out, else copied.
            let mut get = |j: usize| -> Result<D, ExprError> {
                let v = if self.last_use[j] == i {
                    vals[j].take()
                } else {
                    vals[j].clone()
                };
                v.ok_or_else(|| ExprError::Eval {
                    message: "internal error: operand used before it was computed".into(),
                    column: 0,
                })
            };
            let v = match op {
                Op::Num(v) => D::from(*v),
                Op::Var(s) => vars[*s].clone(),
                Op::Neg(a) => -get(*a)?,
                Op::PowNum(a, n, col) => power_of_number(get(*a)?, *n, *col)?,
                Op::Bin(op, a, b, col) => {
                    let (x, y) = if a == b {
                        let x = get(*a)?;
                        (x.clone(), x)
                    } else {
                        (get(*a)?, get(*b)?)
                    };
                    binary(*op, x, y, *col)?
                }
                Op::Call(f, a, col) => call(*f, get(*a)?, *col)?,
            };
            vals.push(Some(v));
        }
        vals.pop().flatten().ok_or_else(|| ExprError::Eval {
            message: "internal error: empty expression".into(),
            column: 0,
        })
    }

    /// Number of distinct operations.
    #[cfg(test)]
    fn len(&self) -> usize {
        self.ops.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lagrange::expr::parse;

    fn names() -> Vec<String> {
        ["x", "y", "x_dot", "y_dot", "t", "m", "g"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    const V: [f64; 7] = [1.5, -2.0, 3.0, 0.5, 0.0, 0.12, 9.8];

    /// Shared evaluation gives the tree's values bit for bit (plain numbers and
    /// first-order duals), with repeated subexpressions counted once.
    #[test]
    fn same_values_as_the_tree() {
        use num_dual::Dual64;
        for src in [
            "0.5*m*(x_dot^2 + y_dot^2) - m*g*y",
            "(cos(x)*x_dot)^2 + (cos(x)*x_dot + cos(y)*y_dot)^2 + x*x + 2^x - --y",
            "sqrt(abs(y)) + ln(exp(1)) + sin(x)/cos(x) - tan(x) + x^0.5 + x^x_dot",
        ] {
            let e = parse(src, &names()).unwrap();
            let d = Dag::new(&e);
            assert_eq!(
                d.eval::<f64>(&V).unwrap().to_bits(),
                e.eval::<f64>(&V).unwrap().to_bits()
            );
            let dv: Vec<Dual64> = V
                .iter()
                .enumerate()
                .map(|(i, &v)| Dual64::new(v, if i == 0 { 1.0 } else { 0.0 }))
                .collect();
            let (a, b) = (d.eval(&dv).unwrap(), e.eval(&dv).unwrap());
            assert_eq!(
                (a.re.to_bits(), a.eps.to_bits()),
                (b.re.to_bits(), b.eps.to_bits())
            );
        }
        // cos(x)·x_dot is computed once: x, cos x, x_dot, ·, ^2, y, cos y, y_dot, ·, +,
        // ^2, + = 12 operations (the exponent 2 is part of its power).
        let e = parse(
            "(cos(x)*x_dot)^2 + (cos(x)*x_dot + cos(y)*y_dot)^2",
            &names(),
        )
        .unwrap();
        assert_eq!(Dag::new(&e).len(), 12);
    }

    /// The first error is the tree's, with its column (a repeated failing subexpression
    /// reports its first occurrence).
    #[test]
    fn same_errors_as_the_tree() {
        for src in [
            "x / (y + 2) + x / (y + 2)",
            "ln(y) * sqrt(y)",
            "y^0.5",
            "x + (-x)^x",
            "0^-1",
        ] {
            let e = parse(src, &names()).unwrap();
            assert_eq!(Dag::new(&e).eval::<f64>(&V), e.eval::<f64>(&V), "{src}");
            assert!(e.eval::<f64>(&V).is_err(), "{src}");
        }
    }
}
