//! Patterns, textures and mixtures (scene-language.md §2.3–2.5, §3.14):
//! brightfunc, colorfunc, texfunc, mixfunc, their data-file forms
//! brightdata, colordata, texdata, mixdata, the picture forms colorpict
//! and mixpict, and the text types colortext, brighttext, mixtext (fonts
//! in font.rs, text layout in text.rs).
//!
//! [`Patterns`] is built once per scene: one [`Calc`] holding every
//! function file (each loaded once, in its own context) and every
//! primitive's compiled expressions, the data tables and pictures (each
//! file read once),
//! and per modifier object its decoded form. Shading evaluates them with a
//! per-thread [`Evaluator`] and the ray variables of [`func::RayHost`].

pub mod data;
pub mod font;
pub mod func;
pub mod pict;
pub mod text;

use std::collections::HashMap;

use crate::cal::{Calc, Evaluator, Expr, SlotId};
use crate::error::{warning, Result};
use crate::render::ray::Ray;
use crate::scene::{ObjIndex, ObjType, Object};
use crate::{Color, Vec3};

use data::DataTable;
use func::{FunctionSpace, RayHost};

/// How a modifier object patterns, perturbs or mixes.
#[derive(Clone, Debug)]
pub enum Kind {
    /// `brightfunc`: pcol ×= value.
    Bright(Expr),
    /// `colorfunc`: pcol ×= (r, g, b).
    Color([Expr; 3]),
    /// `texfunc`: pert += displacement.
    Texture([Expr; 3]),
    /// `mixfunc`: blend `fore` and `back` by the coefficient.
    Mix { fore: Option<ObjIndex>, back: Option<ObjIndex>, coef: Expr },
    /// `brightdata`: pcol ×= func(value).
    BrightData { func: SlotId, table: usize, coords: Vec<Expr> },
    /// `colordata`: pcol ×= (rf, gf, bf) of three tables' values; a green
    /// or blue function with fewer than 3 parameters gets its own channel.
    ColorData { funcs: [SlotId; 3], own_channel: [bool; 3], tables: [usize; 3], coords: Vec<Expr> },
    /// `texdata`: pert += (xf, yf, zf) of three tables' values.
    TextureData { funcs: [SlotId; 3], tables: [usize; 3], coords: Vec<Expr> },
    /// `mixdata`: blend by func(value).
    MixData { fore: Option<ObjIndex>, back: Option<ObjIndex>, func: SlotId, table: usize, coords: Vec<Expr> },
    /// `colorpict`: pcol ×= (rf, gf, bf) of the picture's pixel at (u, v),
    /// with colordata's rule for the functions' arguments; `picture` is
    /// the first of its three channel tables.
    ColorPict { funcs: [SlotId; 3], own_channel: [bool; 3], picture: usize, coords: [Expr; 2] },
    /// `mixpict`: blend by func(r, g, b) of the pixel at (u, v).
    MixPict { fore: Option<ObjIndex>, back: Option<ObjIndex>, func: SlotId, picture: usize, coords: [Expr; 2] },
    /// `colortext`, `brighttext`: pcol ×= `fore` on a glyph, else `back`
    /// (`text` indexes `Patterns::texts`).
    Text { text: usize, fore: Color, back: Color },
    /// `mixtext`: shade with `fore` on a glyph, else with `back`.
    MixText { text: usize, fore: Option<ObjIndex>, back: Option<ObjIndex> },
}

/// A decoded pattern, texture or mixture object.
#[derive(Clone, Debug)]
pub struct Modifier {
    pub obj: ObjIndex,
    pub kind: Kind,
    pub space: FunctionSpace,
}

impl Modifier {
    pub fn is_mixture(&self) -> bool {
        matches!(self.kind, Kind::Mix { .. } | Kind::MixData { .. } | Kind::MixPict { .. } | Kind::MixText { .. })
    }

    /// The two modifiers a mixture blends.
    pub fn branches(&self) -> Option<[Option<ObjIndex>; 2]> {
        match self.kind {
            Kind::Mix { fore, back, .. }
            | Kind::MixData { fore, back, .. }
            | Kind::MixPict { fore, back, .. }
            | Kind::MixText { fore, back, .. } => {
                Some([fore, back])
            }
            _ => None,
        }
    }
}

/// What applying a modifier asks of the tracer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// The pattern or texture was applied (or skipped after a compute error).
    Done,
    /// A mixture: shade `fore` and `back` and blend them by `coef`.
    Mix { fore: Option<ObjIndex>, back: Option<ObjIndex>, coef: f64 },
    /// mixtext: shade with this modifier alone (None is `void`), then go on
    /// with the mixture's own modifier if that found no material.
    Select(Option<ObjIndex>),
}

/// Every pattern, texture and mixture of a scene, ready to evaluate.
#[derive(Debug, Default)]
pub struct Patterns {
    pub calc: Option<Calc>,
    pub mods: Vec<Modifier>,
    pub tables: Vec<DataTable>,
    table_index: HashMap<String, usize>,
    /// Picture name → its first channel table in `tables`.
    picture_index: HashMap<String, usize>,
    /// Fonts, each file read once (Radiance keeps loaded fonts by name).
    pub fonts: Vec<font::Font>,
    font_index: HashMap<String, usize>,
    pub texts: Vec<text::Text>,
    embedded_loaded: std::collections::HashSet<String>,
}

/// Our own versions of the Radiance library files patterns name, used when
/// RAYPATH holds none.
pub const LIBRARY: [(&str, &str); 4] = [
    ("source.cal", include_str!("../cal/lib/source.cal")),
    ("skybright.cal", include_str!("../cal/lib/skybright.cal")),
    ("perezlum.cal", include_str!("../cal/lib/perezlum.cal")),
    ("tmesh.cal", include_str!("../cal/lib/tmesh.cal")),
];

/// Is this type one we build here?
pub fn is_built(t: ObjType) -> bool {
    matches!(
        t,
        ObjType::Brightfunc
            | ObjType::Colorfunc
            | ObjType::Texfunc
            | ObjType::Mixfunc
            | ObjType::Brightdata
            | ObjType::Colordata
            | ObjType::Texdata
            | ObjType::Mixdata
            | ObjType::Colorpict
            | ObjType::Mixpict
            | ObjType::Colortext
            | ObjType::Brighttext
            | ObjType::Mixtext
    )
}

impl Patterns {
    pub(crate) fn calc(&mut self) -> Result<&mut Calc> {
        let calc = match self.calc.take() {
            Some(c) => c,
            None => Calc::for_renderer()?,
        };
        Ok(self.calc.insert(calc))
    }

    pub(crate) fn table(&mut self, name: &str) -> Result<usize> {
        if let Some(&i) = self.table_index.get(name) {
            return Ok(i);
        }
        let t = DataTable::load(name)?;
        self.tables.push(t);
        self.table_index.insert(name.to_string(), self.tables.len() - 1);
        Ok(self.tables.len() - 1)
    }

    /// The picture file `name` as three channel tables (read once): the
    /// index of the red one, green and blue following.
    pub(crate) fn picture(&mut self, name: &str) -> Result<usize> {
        if let Some(&i) = self.picture_index.get(name) {
            return Ok(i);
        }
        let i = self.tables.len();
        self.tables.extend(pict::load(name)?);
        self.picture_index.insert(name.to_string(), i);
        Ok(i)
    }

    /// The red, green and blue functions of colordata and colorpict, and
    /// which of them take their own channel alone: green and blue when
    /// they have fewer than 3 parameters (`fundefined` < 3).
    fn color_functions(&mut self, names: &[String]) -> Result<([SlotId; 3], [bool; 3])> {
        let mut funcs = [0; 3];
        let mut own_channel = [false; 3];
        for k in 0..3 {
            funcs[k] = self.function(&names[k])?;
            own_channel[k] = k > 0 && self.calc()?.function_params(&names[k]).is_none_or(|n| n < 3);
        }
        Ok((funcs, own_channel))
    }

    /// The font file `name`, read the first time it is asked for.
    fn font(&mut self, name: &str) -> Result<usize> {
        if let Some(&i) = self.font_index.get(name) {
            return Ok(i);
        }
        self.fonts.push(font::Font::load(name)?);
        self.font_index.insert(name.to_string(), self.fonts.len() - 1);
        Ok(self.fonts.len() - 1)
    }

    /// Decode a text object (`gettext`): its arguments, text and font.
    fn add_text(&mut self, o: &Object, lastmod: &dyn Fn(&str) -> Result<Option<ObjIndex>>) -> Result<Kind> {
        let (fndx, tndx, sndx) = text::layout(o.otype);
        if o.sargs.len() < tndx + 1 || o.rargs.len() < sndx {
            return Err(o.error("bad # arguments"));
        }
        let lines = text::Text::lines_of(o)?;
        // Radiance reports the font's problem, then "font load error" for
        // the object (a user error); we say both in one line.
        let f = self.font(&o.sargs[fndx]).map_err(|e| o.error(e.message))?;
        let t = text::Text::new(o, lines, &self.fonts[f], f)?;
        self.texts.push(t);
        let text = self.texts.len() - 1;
        let a = &o.rargs;
        Ok(match o.otype {
            ObjType::Mixtext => Kind::MixText { text, fore: lastmod(&o.sargs[0])?, back: lastmod(&o.sargs[1])? },
            ObjType::Brighttext => Kind::Text { text, fore: Color::splat(a[9]), back: Color::splat(a[10]) },
            _ => Kind::Text { text, fore: Color::new(a[9], a[10], a[11]), back: Color::new(a[12], a[13], a[14]) },
        })
    }

    /// A text type's outcome for ray `r` (`do_text`), None for other
    /// types. The hit point chooses: brighttext and colortext multiply
    /// `pcol` by their foreground or background value, mixtext selects
    /// its foreground or background modifier.
    pub fn apply_text(&self, p: usize, r: &mut Ray) -> Option<Outcome> {
        match self.mods[p].kind {
            Kind::Text { text, fore, back } => {
                let t = &self.texts[text];
                r.pcol *= if t.contains(&self.fonts[t.font], text_point(r)) { fore } else { back };
                Some(Outcome::Done)
            }
            Kind::MixText { text, fore, back } => {
                let t = &self.texts[text];
                Some(Outcome::Select(if t.contains(&self.fonts[t.font], text_point(r)) { fore } else { back }))
            }
            _ => None,
        }
    }

    /// A function a primitive names, looked up from its file's context
    /// (Radiance's `funvalue` looks it up there at each call).
    pub(crate) fn function(&mut self, name: &str) -> Result<SlotId> {
        Ok(self.calc()?.reference(name))
    }

    /// Decode object `o` (index `obj`); `lastmod` resolves the modifier
    /// names of mixtures. Returns the index of the decoded modifier.
    pub fn add(
        &mut self,
        obj: ObjIndex,
        o: &Object,
        lastmod: &dyn Fn(&str) -> Result<Option<ObjIndex>>,
    ) -> Result<usize> {
        let ns = o.sargs.len();
        let need = |n: usize| if ns < n { Err(o.error("bad # arguments")) } else { Ok(()) };
        let (kind, ffile) = match o.otype {
            ObjType::Brightfunc => {
                need(2)?;
                let mut e = self.compile(o, 1, &[0])?;
                (Kind::Bright(e.remove(0)), 1)
            }
            ObjType::Colorfunc | ObjType::Texfunc => {
                need(4)?;
                let e = self.compile(o, 3, &[0, 1, 2])?;
                let e: [Expr; 3] = e.try_into().map_err(|_| o.error("too few string arguments"))?;
                (if o.otype == ObjType::Colorfunc { Kind::Color(e) } else { Kind::Texture(e) }, 3)
            }
            ObjType::Mixfunc => {
                need(4)?;
                let fore = lastmod(&o.sargs[0])?;
                let back = lastmod(&o.sargs[1])?;
                let mut e = self.compile(o, 3, &[2])?;
                (Kind::Mix { fore, back, coef: e.remove(0) }, 3)
            }
            ObjType::Brightdata => {
                need(4)?;
                let table = self.table(&o.sargs[1])?;
                let nd = self.tables[table].dimensions();
                let coords = self.compile(o, 2, &(3..3 + nd).collect::<Vec<_>>())?;
                let func = self.function(&o.sargs[0])?;
                (Kind::BrightData { func, table, coords }, 2)
            }
            ObjType::Colordata | ObjType::Texdata => {
                need(8)?;
                let t0 = self.table(&o.sargs[3])?;
                let nd = self.tables[t0].dimensions();
                let mut tables = [t0; 3];
                for k in 1..3 {
                    if o.otype == ObjType::Colordata && o.sargs[3 + k] == o.sargs[3] {
                        continue;
                    }
                    tables[k] = self.table(&o.sargs[3 + k])?;
                    if self.tables[tables[k]].dimensions() != nd {
                        return Err(o.error("dimension error"));
                    }
                }
                let coords = self.compile(o, 6, &(7..7 + nd).collect::<Vec<_>>())?;
                let (funcs, own_channel) = self.color_functions(&o.sargs)?;
                if o.otype == ObjType::Colordata {
                    (Kind::ColorData { funcs, own_channel, tables, coords }, 6)
                } else {
                    (Kind::TextureData { funcs, tables, coords }, 6)
                }
            }
            ObjType::Colorpict | ObjType::Mixpict => {
                // rf gf bf picture ffile u v xf / fore back func picture ffile u v xf
                need(7)?;
                let mix = o.otype == ObjType::Mixpict;
                let (fore, back) = if mix { (lastmod(&o.sargs[0])?, lastmod(&o.sargs[1])?) } else { (None, None) };
                let picture = self.picture(&o.sargs[3]).map_err(|e| e.context(&o.loc))?;
                let coords: [Expr; 2] =
                    self.compile(o, 4, &[5, 6])?.try_into().map_err(|_| o.error("too few string arguments"))?;
                let kind = if mix {
                    let func = self.function(&o.sargs[2])?;
                    Kind::MixPict { fore, back, func, picture, coords }
                } else {
                    let (funcs, own_channel) = self.color_functions(&o.sargs)?;
                    Kind::ColorPict { funcs, own_channel, picture, coords }
                };
                (kind, 4)
            }
            ObjType::Mixdata => {
                need(6)?;
                let fore = lastmod(&o.sargs[0])?;
                let back = lastmod(&o.sargs[1])?;
                let table = self.table(&o.sargs[3])?;
                let nd = self.tables[table].dimensions();
                let coords = self.compile(o, 4, &(5..5 + nd).collect::<Vec<_>>())?;
                let func = self.function(&o.sargs[2])?;
                (Kind::MixData { fore, back, func, table, coords }, 4)
            }
            ObjType::Colortext | ObjType::Brighttext | ObjType::Mixtext => {
                let kind = self.add_text(o, lastmod)?;
                // Text has no function file: its vectors are in object space.
                self.mods.push(Modifier { obj, kind, space: FunctionSpace::identity() });
                return Ok(self.mods.len() - 1);
            }
            t => return Err(o.error(format!("{} is not a pattern, texture or mixture we build", t.name()))),
        };
        if let Some(c) = self.calc.as_mut() {
            c.set_context("");
        }
        let space = FunctionSpace::of(o, ffile)?;
        self.mods.push(Modifier { obj, kind, space });
        Ok(self.mods.len() - 1)
    }

    pub(crate) fn compile(&mut self, o: &Object, ffile: usize, exprs: &[usize]) -> Result<Vec<Expr>> {
        // The context stays the file's until `add` has looked up the
        // functions the primitive names.
        let file = o.sargs.get(ffile).ok_or_else(|| o.error("too few string arguments"))?;
        self.use_function_file(file).map_err(|e| e.context(&o.loc))?;
        let calc = self.calc()?;
        func::compile_expressions(calc, o, exprs).map_err(|e| e.context(&o.loc))
    }

    /// Select a function file's context, loading the file the first time:
    /// from RAYPATH, else our own copy of a Radiance library file.
    fn use_function_file(&mut self, file: &str) -> Result<()> {
        let raypath = crate::cal::raypath();
        if file != "." && crate::cal::getpath(file, &raypath).is_none() {
            if let Some(&(_, text)) = LIBRARY.iter().find(|(n, _)| *n == file) {
                let first = self.embedded_loaded.insert(file.to_string());
                let calc = self.calc()?;
                calc.set_context(file.strip_suffix(".cal").unwrap_or(file));
                if first {
                    calc.compile_str(text, Some(file))?;
                }
                return Ok(());
            }
        }
        self.calc()?.use_function_file(file)
    }

    /// A per-thread evaluator (None when the scene has no patterns).
    /// An evaluator for this scene's functions, reusing a thread's state
    /// from an earlier ray (so the ray loop does not allocate).
    pub fn evaluator(&self, state: crate::cal::EvalState) -> Option<Evaluator<'_>> {
        self.calc.as_ref().map(|c| Evaluator::resume(c, state))
    }

    /// Apply modifier `p` to ray `r` (`p_bfunc`, `p_cfunc`, `t_func`,
    /// `mx_func`, `p_bdata`, `p_cdata`, `t_data`, `mx_data`): patterns
    /// multiply `pcol`, textures add to `pert`, mixtures return their
    /// branches and coefficient. A math error warns `compute error` and
    /// leaves the ray unchanged.
    pub fn apply(&self, p: usize, o: &Object, ev: &mut Evaluator, r: &mut Ray) -> Result<Outcome> {
        let m = &self.mods[p];
        let space = m.space.seen_by(r);
        let host = RayHost::new(r, &space, &o.rargs);
        ev.next_frame();
        let raised = std::cell::Cell::new(false);
        let eval = |ev: &mut Evaluator, e: &Expr| -> Result<f64> {
            let v = ev.eval(e, &host)?;
            if ev.errno().is_some() {
                raised.set(true);
            }
            Ok(v)
        };
        let compute_error = || warning(format!("compute error for {}", o.describe()));
        let mut pt = [0.0; data::MAX_DIMENSIONS];
        // A picture's pixel at (u, v), u evaluated first (`p_pdata`); None
        // after a math error in either.
        let pixel = |ev: &mut Evaluator, picture: usize, coords: &[Expr; 2]| -> Result<Option<[f64; 3]>> {
            let u = eval(ev, &coords[0])?;
            let v = eval(ev, &coords[1])?;
            if raised.get() {
                return Ok(None);
            }
            // Rows (v) are the first dimension.
            let pt = [v, u];
            Ok(Some(std::array::from_fn(|k| self.tables[picture + k].value(&pt))))
        };
        match &m.kind {
            Kind::Bright(e) => {
                let v = eval(ev, e)?;
                if raised.get() {
                    compute_error();
                } else {
                    r.pcol *= v;
                }
            }
            Kind::Color(e) => {
                let c = Color::new(eval(ev, &e[0])?, eval(ev, &e[1])?, eval(ev, &e[2])?);
                if raised.get() {
                    compute_error();
                } else {
                    r.pcol *= c;
                }
            }
            Kind::Texture(e) => {
                let mut d = [0.0; 3];
                for k in 0..3 {
                    d[k] = eval(ev, &e[k])?;
                    if raised.get() {
                        compute_error();
                        return Ok(Outcome::Done);
                    }
                }
                r.pert += space.displacement_to_world(Vec3::from_array(d));
            }
            Kind::Mix { fore, back, coef } => {
                let c = eval(ev, coef)?;
                if raised.get() {
                    compute_error();
                    return Ok(Outcome::Done);
                }
                return Ok(Outcome::Mix { fore: *fore, back: *back, coef: c });
            }
            Kind::BrightData { func, table, coords } => {
                // Radiance evaluates the coordinates last to first here.
                for k in (0..coords.len()).rev() {
                    pt[k] = eval(ev, &coords[k])?;
                    if raised.get() {
                        compute_error();
                        return Ok(Outcome::Done);
                    }
                }
                let v = self.tables[*table].value(&pt[..coords.len()]);
                let b = ev.call(*func, &[v], &host)?;
                if ev.errno().is_some() {
                    compute_error();
                } else {
                    r.pcol *= b;
                }
            }
            Kind::ColorData { funcs, own_channel, tables, coords } => {
                for k in 0..coords.len() {
                    pt[k] = eval(ev, &coords[k])?;
                    if raised.get() {
                        compute_error();
                        return Ok(Outcome::Done);
                    }
                }
                let pt = &pt[..coords.len()];
                let col = [self.tables[tables[0]].value(pt), self.tables[tables[1]].value(pt), self.tables[tables[2]].value(pt)];
                match color_of(ev, funcs, own_channel, &col, &host)? {
                    Some(c) => r.pcol *= c,
                    None => compute_error(),
                }
            }
            Kind::ColorPict { funcs, own_channel, picture, coords } => {
                let Some(col) = pixel(ev, *picture, coords)? else {
                    compute_error();
                    return Ok(Outcome::Done);
                };
                match color_of(ev, funcs, own_channel, &col, &host)? {
                    Some(c) => r.pcol *= c,
                    None => compute_error(),
                }
            }
            Kind::MixPict { fore, back, func, picture, coords } => {
                let Some(col) = pixel(ev, *picture, coords)? else {
                    compute_error();
                    return Ok(Outcome::Done);
                };
                let c = ev.call(*func, &col, &host)?;
                if ev.errno().is_some() {
                    compute_error();
                    return Ok(Outcome::Done);
                }
                return Ok(Outcome::Mix { fore: *fore, back: *back, coef: c });
            }
            Kind::TextureData { funcs, tables, coords } => {
                for k in 0..coords.len() {
                    pt[k] = eval(ev, &coords[k])?;
                }
                if raised.get() {
                    compute_error();
                    return Ok(Outcome::Done);
                }
                let pt = &pt[..coords.len()];
                let dval = [self.tables[tables[0]].value(pt), self.tables[tables[1]].value(pt), self.tables[tables[2]].value(pt)];
                let mut d = [0.0; 3];
                for k in 0..3 {
                    d[k] = ev.call(funcs[k], &dval, &host)?;
                    raised.set(raised.get() | ev.errno().is_some());
                }
                if raised.get() {
                    compute_error();
                } else {
                    r.pert += space.displacement_to_world(Vec3::from_array(d));
                }
            }
            Kind::Text { .. } | Kind::MixText { .. } => {
                if let Some(out) = self.apply_text(p, r) {
                    return Ok(out);
                }
            }
            Kind::MixData { fore, back, func, table, coords } => {
                for k in 0..coords.len() {
                    pt[k] = eval(ev, &coords[k])?;
                    if raised.get() {
                        compute_error();
                        return Ok(Outcome::Done);
                    }
                }
                let v = self.tables[*table].value(&pt[..coords.len()]);
                let c = ev.call(*func, &[v], &host)?;
                if ev.errno().is_some() {
                    compute_error();
                    return Ok(Outcome::Done);
                }
                return Ok(Outcome::Mix { fore: *fore, back: *back, coef: c });
            }
        }
        Ok(Outcome::Done)
    }
}

/// The colour of colordata and colorpict: the red function gets (r, g, b),
/// green and blue their own channel or all three (`own_channel`); None
/// after a math error in any.
fn color_of(
    ev: &mut Evaluator,
    funcs: &[SlotId; 3],
    own_channel: &[bool; 3],
    col: &[f64; 3],
    host: &RayHost,
) -> Result<Option<Color>> {
    let mut c = [0.0; 3];
    let mut raised = false;
    for k in 0..3 {
        c[k] = if own_channel[k] { ev.call(funcs[k], &col[k..k + 1], host)? } else { ev.call(funcs[k], col, host)? };
        raised |= ev.errno().is_some();
    }
    Ok((!raised).then(|| Color::from_array(c)))
}

/// Where text patterns look at a hit: in the coordinates of the instance or
/// mesh whose own materials shade it (`do_text`), else the world's.
fn text_point(r: &Ray) -> Vec3 {
    r.rox.placement().map_or(r.point, |p| p.inverse().point(r.point))
}
