//! Compiled expressions: names are resolved to slots when compiled, so
//! evaluation does no look-ups.

use super::builtin::Builtin;

/// Index of a name's slot in a [`super::Calc`].
pub type SlotId = u32;

/// A compiled expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Num(f64),
    /// A variable (or a function name passed as an argument).
    Var(SlotId),
    /// The n-th (1-based) parameter of the function being defined.
    Arg(u16),
    /// `$N`.
    Chan(u32),
    Neg(Box<Expr>),
    /// A sum, evaluated left to right starting from 0 (as Radiance does;
    /// optimised definitions flatten nested sums into one).
    Add(Vec<Expr>),
    Sub(Box<(Expr, Expr)>),
    /// A product, left to right from 1.
    Mul(Vec<Expr>),
    Div(Box<(Expr, Expr)>),
    Pow(Box<(Expr, Expr)>),
    Call(Box<Call>),
}

/// A function call.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    pub callee: Callee,
    pub args: Vec<Expr>,
}

/// What a call calls: a named function, or a function passed as the n-th
/// parameter of the function being defined.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Callee {
    Slot(SlotId),
    Param(u16),
}

/// A definition (`name = e`, `name : e`, `f(a,b) = e`).
#[derive(Clone, Debug)]
pub struct Def {
    /// Defined with `:`.
    pub constant: bool,
    /// Parameter names of a function; `None` for a variable.
    pub params: Option<Vec<String>>,
    pub body: Expr,
    /// The file it came from (index into the file-name table).
    pub file: Option<u32>,
}

/// One name: a definition and/or a library function.
#[derive(Clone, Debug)]
pub struct Slot {
    /// The qualified name (`x`ctx`, or the bare global name).
    pub name: String,
    pub def: Option<Def>,
    pub lib: Option<Builtin>,
}

impl Expr {
    pub fn is_num(&self) -> bool {
        matches!(self, Expr::Num(_))
    }

    /// Flatten nested sums and products (Radiance's `epoptimize`).
    pub fn flatten(&mut self) {
        match self {
            Expr::Add(_) | Expr::Mul(_) => {
                let is_add = matches!(self, Expr::Add(_));
                let kids = match self {
                    Expr::Add(k) | Expr::Mul(k) => k,
                    _ => return,
                };
                let old = std::mem::take(kids);
                for mut k in old {
                    k.flatten();
                    match (is_add, k) {
                        (true, Expr::Add(inner)) => kids.extend(inner),
                        (false, Expr::Mul(inner)) => kids.extend(inner),
                        (_, other) => kids.push(other),
                    }
                }
            }
            Expr::Neg(e) => e.flatten(),
            Expr::Sub(p) | Expr::Div(p) | Expr::Pow(p) => {
                p.0.flatten();
                p.1.flatten();
            }
            Expr::Call(c) => c.args.iter_mut().for_each(Expr::flatten),
            Expr::Num(_) | Expr::Var(_) | Expr::Arg(_) | Expr::Chan(_) => {}
        }
    }

    /// Radiance's `epcmp`: equivalent expressions (numbers within 1e-12
    /// relative), used to decide whether a redefinition is a change.
    pub fn equivalent(&self, other: &Expr) -> bool {
        use Expr::*;
        match (self, other) {
            (Num(a), Num(b)) => {
                if *b == 0.0 {
                    *a == 0.0
                } else {
                    let d = a / b;
                    (0.999999999999..=1.000000000001).contains(&d)
                }
            }
            (Var(a), Var(b)) => a == b,
            (Arg(a), Arg(b)) => a == b,
            (Chan(a), Chan(b)) => a == b,
            (Neg(a), Neg(b)) => a.equivalent(b),
            (Add(a), Add(b)) | (Mul(a), Mul(b)) => {
                a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.equivalent(y))
            }
            (Sub(a), Sub(b)) | (Div(a), Div(b)) | (Pow(a), Pow(b)) => {
                a.0.equivalent(&b.0) && a.1.equivalent(&b.1)
            }
            (Call(a), Call(b)) => {
                a.callee == b.callee
                    && a.args.len() == b.args.len()
                    && a.args.iter().zip(&b.args).all(|(x, y)| x.equivalent(y))
            }
            _ => false,
        }
    }
}
