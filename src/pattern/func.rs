//! The ray variables a pattern, texture or mixture function sees
//! (scene-language.md §4.6; Radiance's func.c `chanvalue`) and the
//! transform and function file a primitive binds them with (§4.7,
//! `getfunc`).

use crate::cal::{Calc, Host};
use crate::error::{Error, Result};
use crate::render::ray::Ray;
use crate::render::record::FHUGE;
use crate::scene::transform::{self, Transform};
use crate::scene::Object;

/// A primitive's function space: world → function (`bxp`) and, for
/// textures, function → world (`fxp`), both with positive scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FunctionSpace {
    pub inverse: Transform,
    pub forward: Transform,
}

impl FunctionSpace {
    /// No transform: function space is world space.
    pub fn identity() -> FunctionSpace {
        FunctionSpace { inverse: Transform::identity(), forward: Transform::identity() }
    }

    /// The transform in a primitive's string arguments: the first
    /// transform option after the function file (index `ffile`) starts it
    /// and it must parse to the end.
    pub fn of(o: &Object, ffile: usize) -> Result<FunctionSpace> {
        let na = o.sargs.len();
        let mut i = ffile + 1;
        while i < na && !transform::is_xf_option(&o.sargs[i]) {
            i += 1;
        }
        if i >= na {
            return Ok(FunctionSpace::identity());
        }
        let (full, used) = transform::parse_full(&o.sargs[i..]);
        if used != na - i || full.inverse.scale == 0.0 || !full.inverse.scale.is_finite() {
            return Err(o.error("bad transform"));
        }
        let mut inverse = full.inverse;
        let mut forward = full.forward;
        inverse.scale = inverse.scale.abs();
        forward.scale = forward.scale.abs();
        Ok(FunctionSpace { inverse, forward })
    }

    /// This space as a ray's hit sees it: when an instance's or mesh's own
    /// materials shade the hit, world coordinates are first taken into the
    /// volume's (Radiance's `funcxf`: the volume's inverse, then ours), and
    /// displacements back out through both forward transforms.
    pub fn seen_by(&self, r: &Ray) -> std::borrow::Cow<'_, FunctionSpace> {
        match r.rox.placement() {
            None => std::borrow::Cow::Borrowed(self),
            Some(p) => std::borrow::Cow::Owned(FunctionSpace {
                inverse: p.inverse().then(&self.inverse),
                forward: self.forward.then(p.forward()),
            }),
        }
    }

    /// A displacement computed in function space, as a world perturbation:
    /// forward-transformed and divided by the forward scale (`t_func`).
    pub fn displacement_to_world(&self, d: crate::Vec3) -> crate::Vec3 {
        self.forward.vector(d) / self.forward.scale
    }
}

/// The variables of BRDF materials (§3.13), channels after the ray's:
/// perturbed normal and dot product, pattern-modified colour.
pub const BRDF_CHANNELS: [(&str, u32); 7] =
    [("NxP", 28), ("NyP", 29), ("NzP", 30), ("RdotP", 31), ("CrP", 32), ("CgP", 33), ("CbP", 34)];

/// The direction a prism1 or prism2 relays a shadow ray toward (m_direct.c's
/// `DxA`, `DyA`, `DzA`), channels after the BRDF ones.
pub const RELAY_CHANNELS: [(&str, u32); 3] = [("DxA", 35), ("DyA", 36), ("DzA", 37)];

/// Define the BRDF variables in the global context once (Radiance sets
/// them with `varset` when such a material is first shaded).
pub fn define_brdf_variables(calc: &mut Calc) -> Result<()> {
    define_channel_variables(calc, &BRDF_CHANNELS)
}

/// Define the relay-direction variables of prisms, as the BRDF ones.
pub fn define_relay_variables(calc: &mut Calc) -> Result<()> {
    define_channel_variables(calc, &RELAY_CHANNELS)
}

/// Define each name as its channel in the global context, unless the
/// first already is.
fn define_channel_variables(calc: &mut Calc, vars: &[(&str, u32)]) -> Result<()> {
    if calc.is_defined(vars[0].0).is_some() {
        return Ok(());
    }
    let saved = calc.context().to_string();
    calc.set_context("");
    let vars: String = vars.iter().map(|(n, c)| format!("{n}=${c};")).collect();
    let r = calc.compile_str(&vars, None);
    calc.set_context(&saved);
    r
}

/// The ray variables `$1`…`$27` of one ray in one function space, and the
/// primitive's real arguments for `arg(n)`; for BRDF materials also
/// `$28`…`$34` (`BRDF_CHANNELS`), for prisms `$35`…`$37` (`RELAY_CHANNELS`).
#[derive(Clone, Copy)]
pub struct RayHost<'a> {
    pub chan: [f64; 38],
    pub args: &'a [f64],
    pub brdf: bool,
    pub relay: bool,
}

impl<'a> RayHost<'a> {
    pub fn new(r: &Ray, fs: &FunctionSpace, args: &'a [f64]) -> RayHost<'a> {
        let x = &fs.inverse;
        let m = &x.m;
        let sca = x.scale;
        let mut c = [0.0; 38];
        let d = x.vector(r.dir) / sca;
        let n = x.vector(r.normal) / sca;
        let p = if r.t >= FHUGE * 0.99 { crate::Vec3::ZERO } else { x.point(r.point) };
        c[1..4].copy_from_slice(&d.to_array());
        c[4..7].copy_from_slice(&n.to_array());
        c[7..10].copy_from_slice(&p.to_array());
        c[10] = (r.path_length + r.t) * sca;
        c[11] = r.rod.clamp(-1.0, 1.0);
        c[12] = sca;
        c[13..16].copy_from_slice(&m[3][..3]);
        for k in 0..3 {
            c[16 + k] = m[0][k] / sca;
            c[19 + k] = m[1][k] / sca;
            c[22 + k] = m[2][k] / sca;
        }
        c[25] = (r.t + r.shadow_length) * sca;
        c[26] = r.uv[0];
        c[27] = r.uv[1];
        RayHost { chan: c, args, brdf: false, relay: false }
    }

    /// Set the BRDF variables: the perturbed normal `pnorm` (world, mapped
    /// into function space `fs`), its dot product and the material colour.
    pub fn set_brdf(&mut self, fs: &FunctionSpace, pnorm: crate::Vec3, pdot: f64, color: crate::Color) {
        let n = fs.inverse.vector(pnorm) / fs.inverse.scale;
        self.chan[28..31].copy_from_slice(&n.to_array());
        self.chan[31] = pdot;
        self.chan[32..35].copy_from_slice(&color.to_array());
        self.brdf = true;
    }

    /// Set the relay direction (already in function space).
    pub fn set_relay(&mut self, d: crate::Vec3) {
        self.chan[35..38].copy_from_slice(&d.to_array());
        self.relay = true;
    }
}

impl Host for RayHost<'_> {
    fn channel(&self, n: u32) -> Result<f64> {
        match n {
            1..=27 => Ok(self.chan[n as usize]),
            28..=34 if self.brdf => Ok(self.chan[n as usize]),
            35..=37 if self.relay => Ok(self.chan[n as usize]),
            _ => Err(Error::user("illegal channel number")),
        }
    }
    fn real_args(&self) -> Option<&[f64]> {
        Some(self.args)
    }
}

/// Compile the strings flagged as expressions in the current context
/// (the primitive's function file's).
pub fn compile_expressions(calc: &mut Calc, o: &Object, exprs: &[usize]) -> Result<Vec<crate::cal::Expr>> {
    let what = format!("{} \"{}\"", o.otype.name(), o.name);
    let mut out = Vec::with_capacity(exprs.len());
    for &k in exprs {
        let s = o.sargs.get(k).ok_or_else(|| o.error("too few string arguments"))?;
        out.push(calc.compile_expr(s, &what)?);
    }
    Ok(out)
}
