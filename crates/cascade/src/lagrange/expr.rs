//! A small expression language for Lagrangians, dissipation functions and stop
//! conditions, evaluated over any dual-number type so that it can be differentiated
//! exactly.
//!
//! Grammar (white space ignored):
//!
//! ```text
//! condition := expr ("<" | "<=" | ">" | ">=") expr
//! expr      := term (("+" | "-") term)*
//! term      := unary (("*" | "/") unary)*
//! unary     := ("-" | "+") unary | power
//! power     := atom ("^" unary)?            right-associative: a^b^c = a^(b^c)
//! atom      := number | name | name "(" expr ")" | "(" expr ")"
//! ```
//!
//! Functions: sqrt, sin, cos, tan, exp, ln, abs. Names are the coordinates, their
//! velocities `<name>_dot`, the time `t` and the named parameters. `-x^2` is `-(x^2)`.
//! A parse error names the column (1-based) where it happened; evaluation fails with a
//! message for division by zero, the square root or logarithm of a non-positive number,
//! a non-integer power of a negative base, and any operation whose value is not finite
//! (`exp(1000)`); a number literal must be finite (`1e999` is refused).
//!
//! Bounds: a source holds at most [`MAX_SOURCE_CHARS`] characters, opens at most
//! [`MAX_NESTING`] parentheses, function calls and powers inside one another, and
//! builds a tree at most [`MAX_DEPTH`] levels deep (each sign, operator and function is
//! a level, and each further term of a sum or product: a + b + c is (a + b) + c). The
//! parser and every pass over a tree recurse, so these bounds keep them all within the
//! default 8 MB main-thread stack, also in debug builds.
//!
//! ```
//! use cascade::lagrange::expr::parse;
//! let names = ["x".to_string(), "x_dot".to_string()];
//! let e = parse("0.5*x_dot^2 - cos(x)", &names)?;
//! assert_eq!(e.eval::<f64>(&[0.0, 2.0])?, 1.0);
//! assert_eq!(parse("1/x", &names)?.eval::<f64>(&[0.0, 0.0]).unwrap_err().to_string(),
//!            "division by zero at column 2");
//! # Ok::<(), cascade::lagrange::expr::ExprError>(())
//! ```

use num_dual::DualNum;
use std::fmt;
use thiserror::Error;

/// The longest source [`parse`] and [`parse_condition`] take, in characters: 64 Ki,
/// eight times the twenty-link pendulum chain's Lagrangian (7.8 k) written out in full.
pub const MAX_SOURCE_CHARS: usize = 65_536;

/// The deepest tree [`parse`] and [`parse_condition`] build, in levels: each sign,
/// operator and function adds one to the levels below it, and a chain such as a sum of k
/// terms is k - 1 levels over its terms (a + b + c is (a + b) + c). A real Lagrangian is
/// a few tens of levels deep, and a flat sum over every coordinate and velocity of the
/// largest system (256 coordinates) fits. Every pass over a tree (evaluation, printing,
/// sharing, comparing, dropping) recurses once per level: at this depth each stays
/// under 4 MB of stack in a debug build, within the default 8 MB main thread.
pub const MAX_DEPTH: usize = 1000;

/// The most parentheses, function calls and powers [`parse`] takes open inside one
/// another: the parser recurses through each (about 10 kB of stack apiece in a debug
/// build, 2.5 MB at the limit).
pub const MAX_NESTING: usize = 256;

/// Integer powers x^n with |n| up to this use num-dual's `powi` (whose third derivative
/// n(n-1)(n-2) must fit in an i32); larger whole exponents use `powf`, exact for a
/// negative base too since the exponent is an integer.
const POWI_MAX: f64 = 1024.0;

/// At most `max` characters of `s`, with "…" when cut (for messages that echo input).
pub fn window(s: &str, max: usize) -> String {
    if s.chars().count() <= max {
        s.to_string()
    } else {
        let mut w: String = s.chars().take(max).collect();
        w.push('…');
        w
    }
}

/// A parse or evaluation error, with the column (1-based) it concerns.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ExprError {
    /// The text is not a valid expression.
    #[error("{message} at column {column}")]
    Parse {
        /// What is wrong.
        message: String,
        /// Where, 1-based.
        column: usize,
    },
    /// A name that is neither a coordinate, a velocity, t nor a parameter.
    #[error("unknown name '{name}' at column {column} (known: {known})")]
    UnknownName {
        /// The name.
        name: String,
        /// Where.
        column: usize,
        /// The names that are defined.
        known: String,
    },
    /// Evaluation failed.
    #[error("{message} at column {column}")]
    Eval {
        /// What happened.
        message: String,
        /// Where.
        column: usize,
    },
}

/// A built-in function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    /// Square root.
    Sqrt,
    /// Sine.
    Sin,
    /// Cosine.
    Cos,
    /// Tangent.
    Tan,
    /// Exponential.
    Exp,
    /// Natural logarithm.
    Ln,
    /// Absolute value.
    Abs,
}

impl Func {
    const ALL: [(&'static str, Func); 7] = [
        ("sqrt", Func::Sqrt),
        ("sin", Func::Sin),
        ("cos", Func::Cos),
        ("tan", Func::Tan),
        ("exp", Func::Exp),
        ("ln", Func::Ln),
        ("abs", Func::Abs),
    ];

    fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(_, f)| *f == self)
            .map(|(n, _)| *n)
            .unwrap_or("?")
    }
}

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    /// +
    Add,
    /// -
    Sub,
    /// *
    Mul,
    /// /
    Div,
    /// ^
    Pow,
}

/// A parsed expression. Variables are slots into the value array given at evaluation.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A number.
    Num(f64),
    /// A variable: slot index and the name it was written as.
    Var(usize, String),
    /// Negation.
    Neg(Box<Expr>),
    /// A binary operation, with the operator's column.
    Bin(BinOp, Box<Expr>, Box<Expr>, usize),
    /// A function call, with the function's column.
    Call(Func, Box<Expr>, usize),
}

/// A comparison that stops a run when it becomes true.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// Left side.
    pub lhs: Expr,
    /// "<", "<=", ">" or ">=".
    pub op: &'static str,
    /// Right side.
    pub rhs: Expr,
}

impl Condition {
    /// The event function g = lhs - rhs, and whether the condition becomes true as g
    /// falls (for < and <=) or rises (> and >=).
    pub fn falling(&self) -> bool {
        self.op.starts_with('<')
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(char),
    Cmp(&'static str),
    LParen,
    RParen,
}

fn tokenize(src: &str) -> Result<Vec<(Tok, usize)>, ExprError> {
    let len = src.chars().count();
    if len > MAX_SOURCE_CHARS {
        return Err(ExprError::Parse {
            message: format!(
                "expression of {len} characters is longer than the limit of {MAX_SOURCE_CHARS}"
            ),
            column: MAX_SOURCE_CHARS + 1,
        });
    }
    let chars: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let col = i + 1;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    i = j;
                    while i < chars.len() && chars[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let text: String = chars[start..i].iter().collect();
            let v = text.parse::<f64>().map_err(|_| ExprError::Parse {
                message: format!("malformed number '{}'", window(&text, 24)),
                column: col,
            })?;
            if !v.is_finite() {
                return Err(ExprError::Parse {
                    message: format!(
                        "number '{}' is not finite in f64 (magnitudes up to {:e})",
                        window(&text, 24),
                        f64::MAX
                    ),
                    column: col,
                });
            }
            out.push((Tok::Num(v), col));
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push((Tok::Name(chars[start..i].iter().collect()), col));
        } else if "+-*/^".contains(c) {
            out.push((Tok::Op(c), col));
            i += 1;
        } else if c == '<' || c == '>' {
            let eq = chars.get(i + 1) == Some(&'=');
            let op = match (c, eq) {
                ('<', false) => "<",
                ('<', true) => "<=",
                ('>', false) => ">",
                _ => ">=",
            };
            out.push((Tok::Cmp(op), col));
            i += if eq { 2 } else { 1 };
        } else if c == '(' {
            out.push((Tok::LParen, col));
            i += 1;
        } else if c == ')' {
            out.push((Tok::RParen, col));
            i += 1;
        } else {
            return Err(ExprError::Parse {
                message: format!("unexpected character '{c}'"),
                column: col,
            });
        }
    }
    Ok(out)
}

struct Parser<'a> {
    toks: Vec<(Tok, usize)>,
    pos: usize,
    end_col: usize,
    names: &'a [String],
    /// Parentheses, calls and exponents open around the current token: bounded before
    /// each recursive descent, so that the parser's own recursion is.
    open: usize,
}

/// A parsed subtree and its depth in levels (a number or a name is one level).
type Sub = (Expr, usize);

fn too_deep<T>(column: usize) -> Result<T, ExprError> {
    Err(ExprError::Parse {
        message: format!(
            "expression is deeper than the limit of {MAX_DEPTH} levels (each sign, operator, \
             function and further term of a sum or product is one)"
        ),
        column,
    })
}

/// The depth of an operation over subtrees of depth `d`, checked against the limit.
fn level(d: usize, column: usize) -> Result<usize, ExprError> {
    if d + 1 > MAX_DEPTH {
        too_deep(column)
    } else {
        Ok(d + 1)
    }
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|(t, _)| t)
    }

    fn col(&self) -> usize {
        self.toks
            .get(self.pos)
            .map(|(_, c)| *c)
            .unwrap_or(self.end_col)
    }

    fn err<T>(&self, message: impl Into<String>) -> Result<T, ExprError> {
        Err(ExprError::Parse {
            message: message.into(),
            column: self.col(),
        })
    }

    /// Opens a parenthesis, call or exponent at `column`, before descending into it.
    fn enter(&mut self, column: usize) -> Result<(), ExprError> {
        if self.open >= MAX_NESTING {
            return Err(ExprError::Parse {
                message: format!(
                    "more than {MAX_NESTING} parentheses, function calls and powers open \
                     inside one another"
                ),
                column,
            });
        }
        self.open += 1;
        Ok(())
    }

    fn leave(&mut self) {
        self.open -= 1;
    }

    fn expr(&mut self) -> Result<Sub, ExprError> {
        let (mut lhs, mut d) = self.term()?;
        while let Some(Tok::Op(c @ ('+' | '-'))) = self.peek().cloned() {
            let col = self.col();
            self.pos += 1;
            let (rhs, dr) = self.term()?;
            d = level(d.max(dr), col)?;
            let op = if c == '+' { BinOp::Add } else { BinOp::Sub };
            lhs = Expr::Bin(op, Box::new(lhs), Box::new(rhs), col);
        }
        Ok((lhs, d))
    }

    fn term(&mut self) -> Result<Sub, ExprError> {
        let (mut lhs, mut d) = self.unary()?;
        while let Some(Tok::Op(c @ ('*' | '/'))) = self.peek().cloned() {
            let col = self.col();
            self.pos += 1;
            let (rhs, dr) = self.unary()?;
            d = level(d.max(dr), col)?;
            let op = if c == '*' { BinOp::Mul } else { BinOp::Div };
            lhs = Expr::Bin(op, Box::new(lhs), Box::new(rhs), col);
        }
        Ok((lhs, d))
    }

    /// Signs: a chain of them is read in a loop, then nested from the inside out.
    fn unary(&mut self) -> Result<Sub, ExprError> {
        let mut negs = Vec::new();
        while let Some(Tok::Op(c @ ('-' | '+'))) = self.peek() {
            if *c == '-' {
                negs.push(self.col());
            }
            self.pos += 1;
        }
        let (mut e, mut d) = self.power()?;
        while let Some(col) = negs.pop() {
            d = level(d, col)?;
            e = Expr::Neg(Box::new(e));
        }
        Ok((e, d))
    }

    fn power(&mut self) -> Result<Sub, ExprError> {
        let (base, db) = self.atom()?;
        if let Some(Tok::Op('^')) = self.peek() {
            let col = self.col();
            self.enter(col)?;
            self.pos += 1;
            let (exp, de) = self.unary()?;
            self.leave();
            let d = level(db.max(de), col)?;
            return Ok((Expr::Bin(BinOp::Pow, Box::new(base), Box::new(exp), col), d));
        }
        Ok((base, db))
    }

    /// A parenthesised expression after its '(' (at `open_col`): the inner expression
    /// and its depth.
    fn group(&mut self, open_col: usize) -> Result<Sub, ExprError> {
        self.enter(open_col)?;
        self.pos += 1;
        let inner = self.expr()?;
        self.leave();
        Ok(inner)
    }

    fn atom(&mut self) -> Result<Sub, ExprError> {
        let col = self.col();
        match self.peek().cloned() {
            Some(Tok::Num(v)) => {
                self.pos += 1;
                Ok((Expr::Num(v), 1))
            }
            Some(Tok::Name(n)) => {
                self.pos += 1;
                if let Some(Tok::LParen) = self.peek() {
                    let Some(f) = Func::ALL
                        .iter()
                        .find(|(name, _)| *name == n)
                        .map(|(_, f)| *f)
                    else {
                        return Err(ExprError::Parse {
                            message: format!(
                                "unknown function '{}' (functions: sqrt, sin, cos, tan, exp, ln, abs)",
                                window(&n, 24)
                            ),
                            column: col,
                        });
                    };
                    let (arg, d) = self.group(col)?;
                    if self.peek() != Some(&Tok::RParen) {
                        return self.err(format!("expected ')' to close {n}("));
                    }
                    self.pos += 1;
                    return Ok((Expr::Call(f, Box::new(arg), col), level(d, col)?));
                }
                match self.names.iter().position(|k| *k == n) {
                    Some(i) => Ok((Expr::Var(i, n), 1)),
                    None => Err(ExprError::UnknownName {
                        name: window(&n, 24),
                        column: col,
                        known: known_names(self.names),
                    }),
                }
            }
            Some(Tok::LParen) => {
                let (e, d) = self.group(col)?;
                if self.peek() != Some(&Tok::RParen) {
                    return self.err("expected ')': unbalanced parenthesis");
                }
                self.pos += 1;
                Ok((e, d))
            }
            Some(Tok::RParen) => self.err("unexpected ')': unbalanced parenthesis"),
            Some(Tok::Op(c)) => self.err(format!("unexpected operator '{c}'")),
            Some(Tok::Cmp(c)) => self.err(format!("unexpected comparison '{c}'")),
            None => self.err("unexpected end of expression"),
        }
    }

    fn finish(&self) -> Result<(), ExprError> {
        match self.peek() {
            None => Ok(()),
            Some(Tok::RParen) => self.err("unexpected ')': unbalanced parenthesis"),
            Some(t) => self.err(format!("unexpected {}", describe(t))),
        }
    }
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Num(v) => format!("number {v}"),
        Tok::Name(n) => format!("name '{}'", window(n, 24)),
        Tok::Op(c) => format!("operator '{c}'"),
        Tok::Cmp(c) => format!("comparison '{c}'"),
        Tok::LParen => "'('".into(),
        Tok::RParen => "')'".into(),
    }
}

/// The known names for a message: the first 16, then how many more.
fn known_names(names: &[String]) -> String {
    let shown: Vec<String> = names.iter().take(16).map(|n| window(n, 24)).collect();
    match names.len().saturating_sub(16) {
        0 => shown.join(", "),
        more => format!("{}, and {more} more", shown.join(", ")),
    }
}

fn parser<'a>(src: &str, names: &'a [String]) -> Result<Parser<'a>, ExprError> {
    Ok(Parser {
        toks: tokenize(src)?,
        pos: 0,
        end_col: src.chars().count() + 1,
        names,
        open: 0,
    })
}

/// Parses an expression whose variables are `names` (slot i is `names[i]`); at most
/// [`MAX_SOURCE_CHARS`] characters and [`MAX_DEPTH`] levels.
pub fn parse(src: &str, names: &[String]) -> Result<Expr, ExprError> {
    let mut p = parser(src, names)?;
    let (e, _) = p.expr()?;
    p.finish()?;
    Ok(e)
}

/// Parses a condition "expr < expr" (or <=, >, >=).
pub fn parse_condition(src: &str, names: &[String]) -> Result<Condition, ExprError> {
    let mut p = parser(src, names)?;
    let (lhs, _) = p.expr()?;
    let op = match p.peek() {
        Some(Tok::Cmp(c)) => *c,
        _ => return p.err("expected a comparison (<, <=, >, >=)"),
    };
    p.pos += 1;
    let (rhs, _) = p.expr()?;
    p.finish()?;
    Ok(Condition { lhs, op, rhs })
}

fn eval_err<T>(message: &str, column: usize) -> Result<T, ExprError> {
    Err(ExprError::Eval {
        message: message.into(),
        column,
    })
}

impl Expr {
    /// Evaluates with `vars[i]` for slot i, over any dual number type.
    pub fn eval<D: DualNum<Primitive = f64>>(&self, vars: &[D]) -> Result<D, ExprError> {
        Ok(match self {
            Expr::Num(v) => D::from(*v),
            Expr::Var(i, _) => vars[*i].clone(),
            Expr::Neg(e) => -e.eval(vars)?,
            Expr::Bin(op, a, b, col) => {
                let x = a.eval(vars)?;
                match (op, b.as_ref()) {
                    (BinOp::Pow, Expr::Num(n)) => power_of_number(x, *n, *col)?,
                    _ => binary(*op, x, b.eval(vars)?, *col)?,
                }
            }
            Expr::Call(f, a, col) => call(*f, a.eval(vars)?, *col)?,
        })
    }
}

/// The value of an operation, refused when it is not finite (`exp(1000)`, `1/1e-320`).
fn finite<D: DualNum<Primitive = f64>>(v: D, what: &str, col: usize) -> Result<D, ExprError> {
    let re = v.re();
    if re.is_finite() {
        Ok(v)
    } else {
        Err(ExprError::Eval {
            message: format!("{what} is not finite ({re})"),
            column: col,
        })
    }
}

/// x op y, for every operator but a power whose exponent is a number
/// ([`power_of_number`]); `col` is the operator's column, for the error.
pub(super) fn binary<D: DualNum<Primitive = f64>>(
    op: BinOp,
    x: D,
    y: D,
    col: usize,
) -> Result<D, ExprError> {
    let (v, what) = match op {
        BinOp::Add => (x + y, "the sum"),
        BinOp::Sub => (x - y, "the difference"),
        BinOp::Mul => (x * y, "the product"),
        BinOp::Div => {
            if y.re() == 0.0 {
                return eval_err("division by zero", col);
            }
            (x / y, "the quotient")
        }
        BinOp::Pow => {
            if x.re() <= 0.0 {
                return eval_err("a variable power needs a positive base", col);
            }
            (x.powd(y), "the power")
        }
    };
    finite(v, what, col)
}

/// x^n for a number n (an integer power where n is a whole number).
pub(super) fn power_of_number<D: DualNum<Primitive = f64>>(
    x: D,
    n: f64,
    col: usize,
) -> Result<D, ExprError> {
    let v = if n.fract() == 0.0 {
        if n < 0.0 && x.re() == 0.0 {
            return eval_err("zero to a negative power", col);
        }
        if n.abs() <= POWI_MAX {
            // |n| <= 1024: n(n-1)(n-2) fits in num-dual's i32 arithmetic
            x.powi(n as i32)
        } else {
            // derivative factors n, n(n-1), n(n-1)(n-2) in f64; x^(n-3) by the
            // IEEE pow, which is exact in sign for an integer n and a negative x
            x.powf(n)
        }
    } else {
        if x.re() < 0.0 {
            return eval_err("non-integer power of a negative number", col);
        }
        x.powf(n)
    };
    finite(v, "the power", col)
}

/// f(x); `col` is the function's column, for the error.
pub(super) fn call<D: DualNum<Primitive = f64>>(f: Func, x: D, col: usize) -> Result<D, ExprError> {
    let v = match f {
        Func::Sqrt => {
            if x.re() < 0.0 {
                return eval_err("square root of a negative number", col);
            }
            x.sqrt()
        }
        Func::Sin => x.sin(),
        Func::Cos => x.cos(),
        Func::Tan => x.tan(),
        Func::Exp => x.exp(),
        Func::Ln => {
            if x.re() <= 0.0 {
                return eval_err("logarithm of a non-positive number", col);
            }
            x.ln()
        }
        Func::Abs => x.abs(),
    };
    finite(v, f.name(), col)
}

/// Prints the expression fully parenthesised, so that it parses back to the same tree.
impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expr::Num(v) => write!(f, "{v:?}"),
            Expr::Var(_, n) => f.write_str(n),
            Expr::Neg(e) => write!(f, "(-{e})"),
            Expr::Bin(op, a, b, _) => {
                let o = match op {
                    BinOp::Add => "+",
                    BinOp::Sub => "-",
                    BinOp::Mul => "*",
                    BinOp::Div => "/",
                    BinOp::Pow => "^",
                };
                write!(f, "({a} {o} {b})")
            }
            Expr::Call(func, a, _) => write!(f, "{}({a})", func.name()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> Vec<String> {
        ["x", "y", "x_dot", "y_dot", "t", "m", "g"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    fn ev(src: &str, vals: &[f64]) -> Result<f64, ExprError> {
        parse(src, &names())?.eval::<f64>(vals)
    }

    const V: [f64; 7] = [1.5, -2.0, 3.0, 0.5, 0.0, 0.12, 9.8];

    #[test]
    fn precedence_and_associativity() {
        assert_eq!(ev("1 + 2 * 3", &V).unwrap(), 7.0);
        assert_eq!(ev("2 ^ 3 ^ 2", &V).unwrap(), 512.0);
        assert_eq!(ev("-x^2", &V).unwrap(), -2.25);
        assert_eq!(ev("(1 + 2) * 3", &V).unwrap(), 9.0);
        assert_eq!(ev("8 / 4 / 2", &V).unwrap(), 1.0);
        assert_eq!(ev("2^-1", &V).unwrap(), 0.5);
        assert_eq!(ev("1.5e2 + .5", &V).unwrap(), 150.5);
        let l = ev("0.5*m*(x_dot^2 + y_dot^2) - m*g*y", &V).unwrap();
        assert!((l - (0.5 * 0.12 * 9.25 + 0.12 * 9.8 * 2.0)).abs() < 1e-15);
        assert!(
            (ev("sqrt(abs(y)) + ln(exp(1)) + sin(0) + cos(0) + tan(0)", &V).unwrap()
                - (2f64.sqrt() + 2.0))
                .abs()
                < 1e-15
        );
    }

    #[test]
    fn errors_point_at_the_column() {
        let e = parse("x + (y * 2", &names()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "expected ')': unbalanced parenthesis at column 11"
        );
        let e = parse("x + y)", &names()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "unexpected ')': unbalanced parenthesis at column 6"
        );
        let e = parse("x + z", &names()).unwrap_err();
        assert!(
            e.to_string().starts_with("unknown name 'z' at column 5"),
            "{e}"
        );
        let e = parse("x $ y", &names()).unwrap_err();
        assert_eq!(e.to_string(), "unexpected character '$' at column 3");
        let e = parse("foo(x)", &names()).unwrap_err();
        assert!(e.to_string().starts_with("unknown function 'foo'"));
        let e = parse("x *", &names()).unwrap_err();
        assert_eq!(e.to_string(), "unexpected end of expression at column 4");
        let e = ev("x / (y + 2)", &V).unwrap_err();
        assert_eq!(e.to_string(), "division by zero at column 3");
        assert!(ev("sqrt(y)", &V).is_err() && ev("ln(y)", &V).is_err());
    }

    #[test]
    fn conditions() {
        let c = parse_condition("y < 0", &names()).unwrap();
        assert!(c.falling());
        let c = parse_condition("x_dot >= 2*x", &names()).unwrap();
        assert!(!c.falling() && c.op == ">=");
        assert!(parse_condition("y", &names()).is_err());
    }

    /// Printing then parsing gives the same tree.
    #[test]
    fn display_round_trips() {
        for src in [
            "0.5*m*(x_dot^2 + y_dot^2) - m*g*y",
            "-x^2^-y / sqrt(abs(x - 1e-3))",
            "--x",
            "2^x",
        ] {
            let e = parse(src, &names()).unwrap();
            let again = parse(&e.to_string(), &names()).unwrap();
            assert_eq!(strip(&e), strip(&again), "{src} -> {e}");
        }
    }

    // columns differ after printing; compare trees without them
    fn strip(e: &Expr) -> Expr {
        match e {
            Expr::Bin(op, a, b, _) => Expr::Bin(*op, Box::new(strip(a)), Box::new(strip(b)), 0),
            Expr::Call(f, a, _) => Expr::Call(*f, Box::new(strip(a)), 0),
            Expr::Neg(a) => Expr::Neg(Box::new(strip(a))),
            other => other.clone(),
        }
    }
}
