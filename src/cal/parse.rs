//! The statement and expression parser (scene-language.md §4.2–4.4), with
//! Radiance's compile-time constant folding.

use super::Calc;
use super::eval::{Evaluator, NoHost};
use super::expr::{Call, Callee, Def, Expr};
use super::lex::Scanner;
use crate::Result;

/// Most stack the parser may use on deeply nested input.
const STACK_BUDGET: usize = 512 << 10;

pub(crate) struct Parser<'c, 't> {
    pub calc: &'c mut Calc,
    pub sc: Scanner<'t>,
    /// Parameters of the function being defined (`ecurfunc`).
    params: Option<Vec<String>>,
    file: Option<u32>,
    stack_base: usize,
}

fn stack_address() -> usize {
    let marker = 0u8;
    std::hint::black_box(&marker) as *const u8 as usize
}

fn is_alpha(c: Option<u8>) -> bool {
    c.is_some_and(|c| c.is_ascii_alphabetic())
}

impl<'c, 't> Parser<'c, 't> {
    pub fn new(calc: &'c mut Calc, sc: Scanner<'t>, file: Option<u32>) -> Parser<'c, 't> {
        Parser { calc, sc, params: None, file, stack_base: stack_address() }
    }

    fn guard(&self) -> Result<()> {
        if self.stack_base.abs_diff(stack_address()) > STACK_BUDGET {
            return Err(self.sc.error("expression too deeply nested"));
        }
        Ok(())
    }

    /// All statements to the end of the text.
    pub fn statements(&mut self) -> Result<()> {
        while !self.sc.at_end() {
            self.statement()?;
        }
        Ok(())
    }

    fn statement(&mut self) -> Result<()> {
        if self.sc.peek() == Some(b';') {
            return self.sc.advance();
        }
        if self.calc.outputs_allowed && self.sc.peek() == Some(b'$') {
            self.sc.advance()?;
            let chan = self.sc.integer()?;
            if self.sc.peek() != Some(b'=') {
                return Err(self.sc.error("'=' expected"));
            }
            self.sc.advance()?;
            let mut e = self.expr()?;
            if self.calc.optimize {
                e.flatten();
            }
            self.calc.set_output(chan, e);
        } else {
            self.definition()?;
        }
        if !self.sc.at_end() {
            if self.sc.peek() != Some(b';') {
                return Err(self.sc.error("';' expected"));
            }
            self.sc.advance()?;
        }
        Ok(())
    }

    fn definition(&mut self) -> Result<()> {
        let c = self.sc.peek();
        if !is_alpha(c) && c != Some(b'`') {
            return Err(self.sc.error("illegal variable name"));
        }
        let name = self.sc.name()?;
        let mut params = None;
        if self.sc.peek() == Some(b'(') {
            let mut list = Vec::new();
            loop {
                self.sc.advance()?;
                if !is_alpha(self.sc.peek()) {
                    return Err(self.sc.error("illegal parameter name"));
                }
                let p = self.sc.name()?;
                if p.contains('`') {
                    return Err(self.sc.error("illegal parameter name"));
                }
                list.push(p);
                if self.sc.peek() != Some(b',') {
                    break;
                }
            }
            if self.sc.peek() != Some(b')') {
                return Err(self.sc.error("')' expected"));
            }
            self.sc.advance()?;
            params = Some(list);
        }
        let constant = match self.sc.peek() {
            Some(b'=') => false,
            Some(b':') => true,
            _ => return Err(self.sc.error("'=' or ':' expected")),
        };
        self.sc.advance()?;
        self.params = params.clone();
        let body = self.expr();
        self.params = None;
        let mut body = body?;
        if self.calc.optimize {
            body.flatten();
        }
        self.calc.define(&name, Def { constant, params, body, file: self.file });
        Ok(())
    }

    /// One expression (`getE1`).
    pub fn expr(&mut self) -> Result<Expr> {
        self.guard()?;
        let mut left = self.term()?;
        while let Some(op @ (b'+' | b'-')) = self.sc.peek() {
            self.sc.advance()?;
            let right = self.term()?;
            let both = left.is_num() && right.is_num();
            let node =
                if op == b'+' { Expr::Add(vec![left, right]) } else { Expr::Sub(Box::new((left, right))) };
            left = if self.calc.fold && both { self.fold(node)? } else { node };
        }
        Ok(left)
    }

    /// `getE2`: products and quotients.
    fn term(&mut self) -> Result<Expr> {
        let mut left = self.power()?;
        while let Some(op @ (b'*' | b'/')) = self.sc.peek() {
            self.sc.advance()?;
            let right = self.power()?;
            left = match (self.calc.fold, &left, &right) {
                (true, Expr::Num(_), Expr::Num(_)) => {
                    let node = if op == b'*' {
                        Expr::Mul(vec![left, right])
                    } else {
                        Expr::Div(Box::new((left, right)))
                    };
                    self.fold(node)?
                }
                (true, _, Expr::Num(r)) => {
                    if op == b'/' {
                        if *r == 0.0 {
                            return Err(self.sc.error("divide by zero constant"));
                        }
                        let inv = 1.0 / *r;
                        Expr::Mul(vec![left, Expr::Num(inv)])
                    } else if *r == 0.0 {
                        right
                    } else {
                        Expr::Mul(vec![left, right])
                    }
                }
                (true, Expr::Num(l), _) if *l == 0.0 => left,
                _ => {
                    if op == b'*' {
                        Expr::Mul(vec![left, right])
                    } else {
                        Expr::Div(Box::new((left, right)))
                    }
                }
            };
        }
        Ok(left)
    }

    /// `getE3`: `^`, right-associative.
    fn power(&mut self) -> Result<Expr> {
        self.guard()?;
        let left = self.unary()?;
        if self.sc.peek() != Some(b'^') {
            return Ok(left);
        }
        self.sc.advance()?;
        let right = self.power()?;
        if !self.calc.fold {
            return Ok(Expr::Pow(Box::new((left, right))));
        }
        Ok(match (&left, &right) {
            (Expr::Num(_), Expr::Num(_)) => self.fold(Expr::Pow(Box::new((left, right))))?,
            (Expr::Num(l), _) if *l == 0.0 => left,
            (_, Expr::Num(r)) if *r == 0.0 => Expr::Num(1.0),
            (Expr::Num(l), _) if *l == 1.0 => Expr::Num(1.0),
            (_, Expr::Num(r)) if *r == 1.0 => left,
            _ => Expr::Pow(Box::new((left, right))),
        })
    }

    /// `getE4`: unary minus binds tighter than `^`.
    fn unary(&mut self) -> Result<Expr> {
        match self.sc.peek() {
            Some(b'-') => {
                self.sc.advance()?;
                Ok(match self.primary()? {
                    Expr::Num(v) => Expr::Num(-v),
                    Expr::Neg(inner) => *inner,
                    other => Expr::Neg(Box::new(other)),
                })
            }
            Some(b'+') => {
                self.sc.advance()?;
                self.primary()
            }
            _ => self.primary(),
        }
    }

    /// `getE5`: parentheses, `$N`, names, calls, numbers.
    fn primary(&mut self) -> Result<Expr> {
        let c = self.sc.peek();
        match c {
            Some(b'(') => {
                self.sc.advance()?;
                let e = self.expr()?;
                if self.sc.peek() != Some(b')') {
                    return Err(self.sc.error("')' expected"));
                }
                self.sc.advance()?;
                Ok(e)
            }
            Some(b'$') => {
                self.sc.advance()?;
                Ok(Expr::Chan(self.sc.integer()?))
            }
            Some(ch) if ch.is_ascii_alphabetic() || ch == b'`' => {
                let name = self.sc.name()?;
                let param = self
                    .params
                    .as_ref()
                    .and_then(|ps| ps.iter().position(|p| *p == name))
                    .and_then(|k| u16::try_from(k + 1).ok());
                let node = if self.sc.peek() == Some(b'(') {
                    let callee = match param {
                        Some(k) => Callee::Param(k),
                        None => Callee::Slot(self.calc.reference(&name)),
                    };
                    let mut args = Vec::new();
                    loop {
                        self.sc.advance()?;
                        args.push(self.expr()?);
                        if self.sc.peek() != Some(b',') {
                            break;
                        }
                    }
                    if self.sc.peek() != Some(b')') {
                        return Err(self.sc.error("')' expected"));
                    }
                    self.sc.advance()?;
                    Expr::Call(Box::new(Call { callee, args }))
                } else {
                    match param {
                        Some(k) => Expr::Arg(k),
                        None => Expr::Var(self.calc.reference(&name)),
                    }
                };
                if self.calc.fold && self.calc.is_constant_expr(&node) {
                    return self.fold(node);
                }
                Ok(node)
            }
            Some(ch) if ch.is_ascii_digit() || ch == b'.' => Ok(Expr::Num(self.sc.number()?)),
            _ => Err(self.sc.error("unexpected character")),
        }
    }

    /// `rconst`: evaluate a constant sub-expression now.
    fn fold(&mut self, node: Expr) -> Result<Expr> {
        let mut ev = Evaluator::new(self.calc);
        let v = ev.eval(&node, &NoHost)?;
        if ev.errno().is_some() {
            return Err(self.sc.error("bad constant expression"));
        }
        Ok(Expr::Num(v))
    }
}
