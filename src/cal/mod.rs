//! Radiance's function language (`.cal` files and expressions,
//! scene-language.md §4).
//!
//! A [`Calc`] holds every definition, organised by contexts as Radiance's
//! `calcomp` does (a file's names are local to the context named after it);
//! files and expression strings compile into it. Names are resolved to slots
//! when compiled, so an [`Evaluator`] (one per thread, borrowing the finished
//! `Calc`) evaluates without look-ups or allocation, caching variables per
//! frame (per ray). The host supplies `$N` channels and `arg(n)` through
//! [`Host`] ([`Slots`] is a ready-made table).
//!
//! ```
//! use radiance::cal::{Calc, Evaluator, Slots};
//! let mut calc = Calc::new();
//! calc.compile_str("f(x) = if(x, f(x-1) + 1, 0); sq(x) : x*x;", None).unwrap();
//! let e = calc.compile_expr("f(3) + sq($1)", "test").unwrap();
//! let mut ev = Evaluator::new(&calc);
//! let host = Slots { chan: vec![0.0, 2.0], args: vec![] };
//! assert_eq!(ev.eval(&e, &host).unwrap(), 7.0);
//! ```

mod builtin;
mod eval;
mod expr;
mod lex;
mod noise;
mod parse;
mod path;

use std::collections::{HashMap, HashSet};

pub use builtin::Builtin;
pub use eval::{Errno, EvalState, Evaluator, Host, NoHost, Slots};
pub use expr::{Call, Callee, Def, Expr, SlotId};
pub use lex::Origin;
pub use path::{DEFAULT_RAYPATH, getpath, raypath};

use crate::error::warning;
use crate::{Error, Result};

/// Our own `rayinit.cal` (written from scene-language.md §4.8), used when
/// RAYPATH holds none.
pub const RAYINIT_CAL: &str = include_str!("rayinit.cal");

/// The renderer's ray variables and their channels (Radiance's `initfunc`).
pub const RAY_CHANNELS: [(&str, u32); 27] = [
    ("Dx", 1), ("Dy", 2), ("Dz", 3), ("Nx", 4), ("Ny", 5), ("Nz", 6), ("Px", 7), ("Py", 8),
    ("Pz", 9), ("T", 10), ("Rdot", 11), ("S", 12), ("Tx", 13), ("Ty", 14), ("Tz", 15),
    ("Ix", 16), ("Iy", 17), ("Iz", 18), ("Jx", 19), ("Jy", 20), ("Jz", 21), ("Kx", 22),
    ("Ky", 23), ("Kz", 24), ("Ts", 25), ("Lu", 26), ("Lv", 27),
];

/// How a name is defined (`vardefined`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DefKind {
    /// `name = expr`
    Variable,
    /// `name : expr`
    Constant,
}

/// Definitions, contexts and compile options.
#[derive(Clone, Debug)]
pub struct Calc {
    pub(crate) slots: Vec<expr::Slot>,
    index: HashMap<String, SlotId>,
    /// The context path: empty (global) or `` `name ``.
    context: String,
    pub(crate) files: Vec<String>,
    /// Fold constant sub-expressions (`E_RCONST`).
    pub fold: bool,
    /// Flatten sums and products of definitions (`doptimize`).
    pub optimize: bool,
    /// Warn about redefinitions (`E_REDEFW`).
    pub redefine_warnings: bool,
    /// Accept `$N = expr` output definitions (rcalc only).
    pub outputs_allowed: bool,
    outputs: Vec<(u32, Expr)>,
    loaded: HashSet<String>,
}

impl Default for Calc {
    fn default() -> Self {
        Calc::new()
    }
}

impl Calc {
    /// An empty calculator with the whole library (core, `erf`, noise,
    /// `arg`), folding and optimisation on, in the global context.
    pub fn new() -> Calc {
        Calc {
            slots: Vec::new(),
            index: HashMap::new(),
            context: String::new(),
            files: Vec::new(),
            fold: true,
            optimize: true,
            redefine_warnings: false,
            outputs_allowed: false,
            outputs: Vec::new(),
            loaded: HashSet::new(),
        }
    }

    /// The renderer's calculator: ray variables `Dx = $1` … (§4.6),
    /// redefinition warnings, and `rayinit.cal` loaded globally (from
    /// RAYPATH, else our built-in copy).
    pub fn for_renderer() -> Result<Calc> {
        let mut calc = Calc::ray_variables()?;
        calc.load_rayinit()?;
        Ok(calc)
    }

    /// As [`Calc::for_renderer`] but always with the built-in `rayinit.cal`.
    pub fn for_renderer_builtin() -> Result<Calc> {
        let mut calc = Calc::ray_variables()?;
        calc.compile_str(RAYINIT_CAL, Some("rayinit.cal"))?;
        Ok(calc)
    }

    fn ray_variables() -> Result<Calc> {
        let mut calc = Calc::new();
        let vars: String = RAY_CHANNELS.iter().map(|(n, c)| format!("{n}=${c};")).collect();
        calc.compile_str(&vars, None)?;
        calc.redefine_warnings = true;
        Ok(calc)
    }

    /// A calculator like `rcalc`'s: output definitions accepted, `PI`
    /// predefined, no optimisation; `fold` as rcalc without `-n` before the
    /// expressions (`rcalc -n -e …` does not fold).
    pub fn rcalc(fold: bool) -> Calc {
        let mut calc = Calc::new();
        calc.outputs_allowed = true;
        calc.optimize = false;
        calc.define("PI", Def { constant: true, params: None, body: Expr::Num(std::f64::consts::PI), file: None });
        calc.fold = fold;
        calc
    }

    /// Load `rayinit.cal` in the global context: the one RAYPATH finds,
    /// else the built-in text.
    pub fn load_rayinit(&mut self) -> Result<()> {
        let saved = std::mem::take(&mut self.context);
        let r = match getpath("rayinit.cal", &path::raypath()) {
            Some(p) => self.load_file(&p),
            None => self.compile_str(RAYINIT_CAL, Some("rayinit.cal")),
        };
        self.context = saved;
        r
    }

    /// Set the current context (`calcontext`): `""` is global, otherwise
    /// the context named `ctx` (characters that cannot be in a name become
    /// `_`).
    pub fn set_context(&mut self, ctx: &str) {
        let ctx = ctx.trim_start_matches('`');
        if ctx.is_empty() {
            self.context.clear();
            return;
        }
        let mut c = String::from("`");
        for ch in ctx.chars() {
            if ch.is_ascii() && lex::is_id(ch as u8) {
                c.push(ch);
            } else {
                c.push('_');
            }
        }
        while c.ends_with('`') {
            c.pop();
        }
        self.context = c;
    }

    pub fn context(&self) -> &str {
        &self.context
    }

    /// A primitive's function file (`.` = none): select its context (the
    /// name without `.cal`) and load the file the first time.
    pub fn use_function_file(&mut self, name: &str) -> Result<()> {
        if name == "." {
            self.set_context("");
            return Ok(());
        }
        let ctx = if name.len() > 4 && name.ends_with(".cal") { &name[..name.len() - 4] } else { name };
        self.set_context(ctx);
        let key = self.context.clone();
        if self.loaded.contains(&key) {
            return Ok(());
        }
        let path = getpath(name, &path::raypath())
            .ok_or_else(|| Error::system(format!("cannot find function file \"{name}\"")))?;
        self.load_file(&path)?;
        self.loaded.insert(key);
        Ok(())
    }

    /// Compile the definitions of a file (found as given) into the current
    /// context.
    pub fn load_file(&mut self, path: &str) -> Result<()> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, &e))?;
        let text = String::from_utf8_lossy(&bytes);
        self.compile_str(&text, Some(path))
    }

    /// Compile statements from text; `file` names it in messages.
    pub fn compile_str(&mut self, text: &str, file: Option<&str>) -> Result<()> {
        let origin = match file {
            Some(f) => Origin::File(f.to_string()),
            None => Origin::Bare,
        };
        let file_id = file.map(|f| {
            self.files.push(f.to_string());
            (self.files.len() - 1) as u32
        });
        let sc = lex::Scanner::new(text, origin)?;
        parse::Parser::new(self, sc, file_id).statements()
    }

    /// Compile one whole expression in the current context; `what` names it
    /// in syntax errors (Radiance uses `type "name"` of the primitive).
    pub fn compile_expr(&mut self, text: &str, what: &str) -> Result<Expr> {
        let sc = lex::Scanner::new(text, Origin::Named(what.to_string()))?;
        let mut p = parse::Parser::new(self, sc, None);
        let e = p.expr()?;
        if !p.sc.at_end() {
            return Err(p.sc.error("unexpected character"));
        }
        Ok(e)
    }

    /// rcalc's output definitions `$N = expr`, by channel.
    pub fn outputs(&self) -> &[(u32, Expr)] {
        &self.outputs
    }

    fn set_output(&mut self, chan: u32, e: Expr) {
        match self.outputs.binary_search_by_key(&chan, |o| o.0) {
            Ok(k) => self.outputs[k].1 = e,
            Err(k) => self.outputs.insert(k, (chan, e)),
        }
    }

    /// The slot a name refers to from the current context, if any
    /// (`varlookup`: local first, then outer contexts, then global).
    pub fn lookup(&self, name: &str) -> Option<SlotId> {
        let mut lvl = 0;
        while let Some(q) = self.qualname(name, lvl) {
            if let Some(&s) = self.index.get(&q) {
                return Some(s);
            }
            lvl += 1;
        }
        None
    }

    /// Whether a name is a defined variable or constant (`vardefined`).
    pub fn is_defined(&self, name: &str) -> Option<DefKind> {
        let d = self.slots[self.lookup(name)? as usize].def.as_ref()?;
        if d.params.is_some() {
            return None;
        }
        Some(if d.constant { DefKind::Constant } else { DefKind::Variable })
    }

    /// The number of parameters of a function (defined or library), if it
    /// is one (`fundefined`).
    pub fn function_params(&self, name: &str) -> Option<usize> {
        let slot = self.lookup(name).map(|s| &self.slots[s as usize]);
        if let Some(Def { params: Some(p), .. }) = slot.and_then(|s| s.def.as_ref()) {
            return Some(p.len());
        }
        match slot {
            Some(s) => s.lib.map(Builtin::nargs),
            None => Builtin::lookup(name).map(Builtin::nargs),
        }
    }

    /// The qualified name of a slot.
    pub fn slot_name(&self, slot: SlotId) -> &str {
        self.slots.get(slot as usize).map_or("?", |s| s.name.as_str())
    }

    /// Radiance's `qualname`: the name with the context from level `lvl`
    /// on; `None` past the global level or for explicitly scoped names.
    fn qualname(&self, name: &str, lvl: usize) -> Option<String> {
        let mut nam = name;
        if let Some(rest) = nam.strip_prefix('`') {
            if lvl > 0 {
                return None;
            }
            nam = rest;
        }
        if let Some(global) = nam.strip_suffix('`') {
            if lvl > 0 {
                return None;
            }
            return Some(global.to_string());
        }
        let mut ctx = self.context.as_str();
        for _ in 0..lvl {
            if ctx.is_empty() {
                return None;
            }
            let next = ctx[1..].find('`').map_or(ctx.len(), |k| k + 1);
            ctx = &ctx[next..];
        }
        Some(format!("{nam}{ctx}"))
    }

    fn slot_exact(&mut self, qname: &str) -> SlotId {
        if let Some(&s) = self.index.get(qname) {
            return s;
        }
        let id = self.slots.len() as SlotId;
        self.slots.push(expr::Slot { name: qname.to_string(), def: None, lib: Builtin::lookup(qname) });
        self.index.insert(qname.to_string(), id);
        id
    }

    /// The slot a reference compiled now links to (`varinsert`): an existing
    /// name seen from this context, else a new global library name or a new
    /// local name.
    pub(crate) fn reference(&mut self, name: &str) -> SlotId {
        if let Some(s) = self.lookup(name) {
            return s;
        }
        if Builtin::lookup(name).is_some() {
            return self.slot_exact(name);
        }
        let q = self.qualname(name, 0).unwrap_or_else(|| name.to_string());
        self.slot_exact(&q)
    }

    /// Store a definition under its qualified name, replacing any previous.
    pub(crate) fn define(&mut self, name: &str, def: Def) {
        let qname = self.qualname(name, 0).unwrap_or_else(|| name.to_string());
        let slot = self.slot_exact(&qname);
        let s = &mut self.slots[slot as usize];
        if self.redefine_warnings {
            if let Some(old) = &s.def {
                if old.params != def.params || !old.body.equivalent(&def.body) {
                    if old.constant {
                        warning(format!("{qname}: redefined constant expression"));
                    } else {
                        warning(format!("{qname}: redefined"));
                    }
                }
            } else if def.params.is_some() && s.lib.is_some() {
                warning(format!("{qname}: definition hides library function"));
            }
        }
        s.def = Some(def);
    }

    fn constant_function(&self, slot: SlotId) -> bool {
        let s = &self.slots[slot as usize];
        match &s.def {
            Some(d) => d.params.is_some() && d.constant,
            None => s.lib.is_some_and(Builtin::is_constant),
        }
    }

    /// `isconstvar`: a constant variable, or a constant function called with
    /// numbers or constant functions.
    pub(crate) fn is_constant_expr(&self, e: &Expr) -> bool {
        match e {
            Expr::Call(c) => {
                let Callee::Slot(f) = c.callee else { return false };
                self.constant_function(f)
                    && c.args.iter().all(|a| match a {
                        Expr::Num(_) => true,
                        Expr::Var(s) => self.constant_function(*s),
                        _ => false,
                    })
            }
            Expr::Var(s) => matches!(
                &self.slots[*s as usize].def,
                Some(Def { constant: true, params: None, .. })
            ),
            _ => false,
        }
    }
}
