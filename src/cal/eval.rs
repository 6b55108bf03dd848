//! Evaluation of compiled expressions.
//!
//! An [`Evaluator`] borrows a finished [`Calc`] and keeps, per name slot, the
//! value of each variable and the frame it was computed in: a variable is
//! computed at most once per frame ([`Evaluator::next_frame`], one per ray
//! in the renderer), a constant once. Function calls keep their argument
//! values in a fixed array on the stack: arguments are evaluated lazily, at
//! most once per call (the first ten; later ones each time they are used,
//! as in Radiance). Evaluation allocates nothing.

use std::cell::Cell;

use super::Calc;
use super::builtin::{self, Builtin};
use super::expr::{Callee, Expr, SlotId};
use super::noise;
use crate::error::warning;
use crate::{Error, Result};

/// What the host (renderer, rcalc) provides: input channels `$N` and the
/// primitive's real arguments for `arg(n)`.
pub trait Host {
    /// The value of `$n`.
    fn channel(&self, n: u32) -> Result<f64>;
    /// The current primitive's real arguments; `None` where `arg()` is
    /// illegal (constant expressions).
    fn real_args(&self) -> Option<&[f64]> {
        None
    }
}

/// A host with nothing: channels and `arg()` are errors.
pub struct NoHost;

impl Host for NoHost {
    fn channel(&self, n: u32) -> Result<f64> {
        Err(Error::user(format!("illegal channel reference ${n} in a constant expression")))
    }
}

/// A slot table the host fills per ray: `chan[n]` is `$n` (the renderer's
/// ray variables are `$1`…`$27`, see [`super::RAY_CHANNELS`]), `args` the
/// real arguments.
#[derive(Clone, Debug, Default)]
pub struct Slots {
    pub chan: Vec<f64>,
    pub args: Vec<f64>,
}

impl Host for Slots {
    fn channel(&self, n: u32) -> Result<f64> {
        self.chan
            .get(n as usize)
            .copied()
            .ok_or_else(|| Error::user(format!("undefined channel ${n}")))
    }
    fn real_args(&self) -> Option<&[f64]> {
        Some(&self.args)
    }
}

/// The C `errno` values the evaluator raises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Errno {
    /// `EDOM`: `select` out of range.
    Domain,
    /// `ERANGE`: division by zero.
    Range,
}

/// Argument values cached per call.
const ARG_CACHE: usize = 10;
/// Tick of a computed constant.
const FOREVER: u64 = u64::MAX;
/// Most nested function calls and variable evaluations.
const MAX_DEPTH: u32 = 100_000;
/// Most stack an evaluation may use (recursion guard).
const STACK_BUDGET: usize = 1 << 20;

/// A function activation.
pub(crate) struct Act<'a> {
    slot: SlotId,
    args: Args<'a>,
    prev: Option<&'a Act<'a>>,
    vals: [Cell<f64>; ARG_CACHE],
    known: Cell<u16>,
}

#[derive(Clone, Copy)]
enum Args<'a> {
    Exprs(&'a [Expr]),
    Values(&'a [f64]),
}

impl<'a> Act<'a> {
    fn new(slot: SlotId, args: Args<'a>, prev: Option<&'a Act<'a>>) -> Act<'a> {
        Act { slot, args, prev, vals: Default::default(), known: Cell::new(0) }
    }

    fn count(&self) -> usize {
        match self.args {
            Args::Exprs(a) => a.len(),
            Args::Values(v) => v.len(),
        }
    }
}

/// Evaluates expressions of one [`Calc`].
pub struct Evaluator<'c> {
    calc: &'c Calc,
    cache: Vec<(u64, f64)>,
    clock: u64,
    errno: Option<Errno>,
    depth: u32,
    stack_base: usize,
    file: Option<u32>,
    calls: u64,
    call_limit: u64,
}

fn stack_address() -> usize {
    let marker = 0u8;
    std::hint::black_box(&marker) as *const u8 as usize
}

impl<'c> Evaluator<'c> {
    pub fn new(calc: &'c Calc) -> Evaluator<'c> {
        Evaluator {
            calc,
            cache: vec![(0, 0.0); calc.slots.len()],
            clock: 1,
            errno: None,
            depth: 0,
            stack_base: 0,
            file: None,
            calls: 0,
            call_limit: u64::MAX,
        }
    }

    pub fn calc(&self) -> &'c Calc {
        self.calc
    }

    /// Limit the function calls and variable evaluations of one
    /// evaluation (unlimited by default, as in Radiance): beyond it the
    /// evaluation is an error. For untrusted input that could recurse
    /// exponentially.
    pub fn set_call_limit(&mut self, limit: u64) {
        self.call_limit = limit;
    }

    /// Start a new evaluation frame (a new ray): variables are recomputed.
    pub fn next_frame(&mut self) {
        self.clock += 1;
        if self.clock == FOREVER {
            self.clock = 1;
            for c in &mut self.cache {
                if c.0 != FOREVER {
                    c.0 = 0;
                }
            }
        }
    }

    /// The error raised during the last evaluation, if any (the renderer's
    /// `compute error` test).
    pub fn errno(&self) -> Option<Errno> {
        self.errno
    }

    fn start(&mut self) {
        self.errno = None;
        self.depth = 0;
        self.stack_base = stack_address();
        self.file = None;
        self.calls = 0;
    }

    /// Evaluate an expression compiled by this evaluator's [`Calc`].
    pub fn eval<H: Host + ?Sized>(&mut self, e: &Expr, host: &H) -> Result<f64> {
        self.start();
        self.expr(e, None, host)
    }

    /// The value of the variable in a slot.
    pub fn variable<H: Host + ?Sized>(&mut self, slot: SlotId, host: &H) -> Result<f64> {
        self.start();
        self.var(slot, host)
    }

    /// Call the function in a slot with argument values (Radiance's
    /// `funvalue`, used for functions named by a primitive).
    pub fn call<H: Host + ?Sized>(&mut self, slot: SlotId, args: &[f64], host: &H) -> Result<f64> {
        self.start();
        let act = Act::new(slot, Args::Values(args), None);
        self.invoke(&act, host)
    }

    fn enter(&mut self, slot: SlotId) -> Result<()> {
        self.depth += 1;
        self.calls += 1;
        if self.calls > self.call_limit {
            return Err(Error::user(format!(
                "{}: evaluation exceeds {} calls",
                self.calc.slot_name(slot),
                self.call_limit
            )));
        }
        let used = self.stack_base.abs_diff(stack_address());
        if self.depth > MAX_DEPTH || used > STACK_BUDGET {
            return Err(Error::user(format!(
                "{}: recursion too deep (depth {})",
                self.calc.slot_name(slot),
                self.depth
            )));
        }
        Ok(())
    }

    fn file_note(&self) -> String {
        match self.file.and_then(|f| self.calc.files.get(f as usize)) {
            Some(f) => format!(" (in {f})"),
            None => String::new(),
        }
    }

    fn var<H: Host + ?Sized>(&mut self, slot: SlotId, host: &H) -> Result<f64> {
        let calc = self.calc;
        let s = &calc.slots[slot as usize];
        let def = match &s.def {
            Some(d) if d.params.is_none() => d,
            _ => return Err(Error::user(format!("{}: undefined variable{}", s.name, self.file_note()))),
        };
        if let Expr::Num(v) = def.body {
            return Ok(v);
        }
        let (tick, value) = self.cache[slot as usize];
        if def.constant {
            if tick == FOREVER {
                return Ok(value);
            }
            if calc.fold {
                warning(format!("{}: assigned non-constant value", s.name));
            }
        } else if tick == self.clock {
            return Ok(value);
        }
        // Marked before evaluating, as Radiance does: a variable that
        // refers to itself sees its previous value.
        self.cache[slot as usize].0 = if def.constant { FOREVER } else { self.clock };
        self.enter(slot)?;
        let saved = std::mem::replace(&mut self.file, def.file);
        let v = self.expr(&def.body, None, host);
        self.file = saved;
        self.depth -= 1;
        let v = v?;
        self.cache[slot as usize].1 = v;
        Ok(v)
    }

    fn expr<H: Host + ?Sized>(&mut self, e: &Expr, act: Option<&Act<'_>>, host: &H) -> Result<f64> {
        Ok(match e {
            Expr::Num(v) => *v,
            Expr::Var(s) => self.var(*s, host)?,
            Expr::Arg(n) => match act {
                Some(a) => self.argument(a, *n as usize, host)?,
                None => return Err(Error::user("parameter used outside its function")),
            },
            Expr::Chan(n) => host.channel(*n)?,
            Expr::Neg(x) => -self.expr(x, act, host)?,
            Expr::Add(kids) => {
                let mut sum = 0.0;
                for k in kids {
                    sum += self.expr(k, act, host)?;
                }
                sum
            }
            Expr::Sub(p) => self.expr(&p.0, act, host)? - self.expr(&p.1, act, host)?,
            Expr::Mul(kids) => {
                let mut prod = 1.0;
                for k in kids {
                    prod *= self.expr(k, act, host)?;
                }
                prod
            }
            Expr::Div(p) => {
                let den = self.expr(&p.1, act, host)?;
                if den == 0.0 {
                    warning("Division by zero");
                    self.errno = Some(Errno::Range);
                    return Ok(0.0);
                }
                self.expr(&p.0, act, host)? / den
            }
            Expr::Pow(p) => {
                let last = self.errno.take();
                let base = self.expr(&p.0, act, host)?;
                let exp = self.expr(&p.1, act, host)?;
                let d = base.powf(exp);
                // Radiance 6 (as installed) does not treat NaN or infinite
                // powers as errors; only an error raised by an operand is.
                if self.errno.is_some() {
                    warning("Illegal power");
                    return Ok(0.0);
                }
                self.errno = last;
                d
            }
            Expr::Call(c) => {
                let slot = match c.callee {
                    Callee::Slot(s) => s,
                    Callee::Param(n) => self.function_param(act, n as usize)?,
                };
                let new = Act::new(slot, Args::Exprs(&c.args), act);
                self.invoke(&new, host)?
            }
        })
    }

    /// The slot of the function passed as parameter `n` (`eargf`).
    fn function_param(&self, act: Option<&Act<'_>>, mut n: usize) -> Result<SlotId> {
        let mut a = act;
        loop {
            let Some(cur) = a else {
                return Err(Error::user("bad function parameter reference"));
            };
            let name = self.calc.slot_name(cur.slot);
            let args = match cur.args {
                Args::Exprs(args) => args,
                Args::Values(_) => return Err(Error::user(format!("{name}(): argument not a function"))),
            };
            match args.get(n.wrapping_sub(1)) {
                None => return Err(Error::user(format!("{name}(): too few arguments"))),
                Some(Expr::Var(s)) => return Ok(*s),
                Some(Expr::Arg(m)) => {
                    n = *m as usize;
                    a = cur.prev;
                }
                Some(_) => return Err(Error::user(format!("{name}(): argument not a function"))),
            }
        }
    }

    /// The value of argument `n` (1-based) of an activation.
    fn argument<H: Host + ?Sized>(&mut self, act: &Act<'_>, n: usize, host: &H) -> Result<f64> {
        let i = n.wrapping_sub(1);
        if i < ARG_CACHE && act.known.get() >> i & 1 != 0 {
            return Ok(act.vals[i].get());
        }
        let too_few = || Error::user(format!("{}(): too few arguments", self.calc.slot_name(act.slot)));
        let v = match act.args {
            Args::Values(v) => *v.get(i).ok_or_else(too_few)?,
            Args::Exprs(a) => {
                let e = a.get(i).ok_or_else(too_few)?;
                self.expr(e, act.prev, host)?
            }
        };
        if i < ARG_CACHE {
            act.vals[i].set(v);
            act.known.set(act.known.get() | 1 << i);
        }
        Ok(v)
    }

    fn invoke<H: Host + ?Sized>(&mut self, act: &Act<'_>, host: &H) -> Result<f64> {
        let calc = self.calc;
        let s = &calc.slots[act.slot as usize];
        self.enter(act.slot)?;
        let r = match &s.def {
            Some(d) if d.params.is_some() => {
                let saved = std::mem::replace(&mut self.file, d.file);
                let r = self.expr(&d.body, Some(act), host);
                self.file = saved;
                r
            }
            _ => match s.lib {
                Some(b) => self.library(b, act, host),
                None => Err(Error::user(format!("{}(): undefined function{}", s.name, self.file_note()))),
            },
        };
        self.depth -= 1;
        r
    }

    /// A library call with Radiance's errno discipline: an error raised
    /// inside (by an argument too) gives a warning and 0, and stays raised.
    fn library<H: Host + ?Sized>(&mut self, b: Builtin, act: &Act<'_>, host: &H) -> Result<f64> {
        let saved = self.errno.take();
        let d = self.library_value(b, act, host)?;
        if let Some(e) = self.errno {
            let what = match e {
                Errno::Domain => "domain error",
                Errno::Range => "range error",
            };
            warning(format!("{}(): {what}", self.calc.slot_name(act.slot)));
            return Ok(0.0);
        }
        self.errno = saved;
        Ok(d)
    }

    fn library_value<H: Host + ?Sized>(&mut self, b: Builtin, act: &Act<'_>, host: &H) -> Result<f64> {
        use Builtin::*;
        let arg = |ev: &mut Self, n: usize| ev.argument(act, n, host);
        Ok(match b {
            If => {
                if arg(self, 1)? > 0.0 {
                    arg(self, 2)?
                } else {
                    arg(self, 3)?
                }
            }
            Select => {
                let narg = act.count();
                let a1 = arg(self, 1)?;
                let n = (a1 + 0.5) as i64;
                if a1 < -0.5 || n >= narg as i64 {
                    self.errno = Some(Errno::Domain);
                    return Ok(0.0);
                }
                if n <= 0 {
                    (narg - 1) as f64
                } else {
                    arg(self, n as usize + 1)?
                }
            }
            Max | Min => {
                let mut n = act.count();
                let mut best = arg(self, 1)?;
                while n > 1 {
                    let v = arg(self, n)?;
                    n -= 1;
                    if (b == Max && best < v) || (b == Min && best > v) {
                        best = v;
                    }
                }
                best
            }
            Rand => builtin::rand(arg(self, 1)?),
            Floor => arg(self, 1)?.floor(),
            Ceil => arg(self, 1)?.ceil(),
            Sqrt => arg(self, 1)?.sqrt(),
            Exp => arg(self, 1)?.exp(),
            Log => arg(self, 1)?.ln(),
            Log10 => arg(self, 1)?.log10(),
            Sin => arg(self, 1)?.sin(),
            Cos => arg(self, 1)?.cos(),
            Tan => arg(self, 1)?.tan(),
            Asin => arg(self, 1)?.asin(),
            Acos => arg(self, 1)?.acos(),
            Atan => arg(self, 1)?.atan(),
            Atan2 => {
                let y = arg(self, 1)?;
                y.atan2(arg(self, 2)?)
            }
            Erf => builtin::erf(arg(self, 1)?),
            Erfc => builtin::erfc(arg(self, 1)?),
            Noise3 | Noise3x | Noise3y | Noise3z | Fnoise3 => {
                let x = arg(self, 1)?;
                let y = arg(self, 2)?;
                let z = arg(self, 3)?;
                match b {
                    Noise3 => noise::perlin(x, y, z),
                    Noise3x => noise::partial(x, y, z, 0),
                    Noise3y => noise::partial(x, y, z, 1),
                    Noise3z => noise::partial(x, y, z, 2),
                    _ => noise::fractal([x, y, z]),
                }
            }
            Arg => {
                let v = arg(self, 1)?;
                let Some(args) = host.real_args() else {
                    return Err(Error::user("bad call to arg(n) - illegal constant in .cal file?"));
                };
                let n = (v + 0.5) as i64;
                if n < 1 {
                    args.len() as f64
                } else {
                    match args.get(n as usize - 1) {
                        Some(a) => *a,
                        None => return Err(Error::user(format!("missing real argument {n}"))),
                    }
                }
            }
        })
    }
}
