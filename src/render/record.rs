//! What one traced ray reports: the fields rtrace's `-o` letters print
//! (`rtrace-rpict-cli.md` §3.3).

use crate::scene::ObjIndex;
use crate::{Color, Vec3};

/// Radiance's "no intersection" distance.
pub const FHUGE: f64 = 1e10;

/// The fields of one ray, filled as far as the request needs.
#[derive(Clone, Debug, PartialEq)]
pub struct RayRecord {
    /// `o`, `d`: origin and unit direction as traced.
    pub origin: Vec3,
    pub direction: Vec3,
    /// `v`: radiance (irradiance with `-i`/`-I`).
    pub value: Color,
    /// `V`: value × coefficient to the primary (trace mode).
    pub contribution: Color,
    /// `w`: ray weight.
    pub weight: f64,
    /// `W`: colour coefficient to the primary.
    pub coefficient: Color,
    /// `l`: effective length; `L`: distance to the first intersection.
    pub effective_length: f64,
    pub first_length: f64,
    /// `c`: local (u, v) coordinates.
    pub uv: [f64; 2],
    /// `p`: intersection point (the origin when nothing was hit).
    pub point: Vec3,
    /// `n`: perturbed normal facing the ray; `N`: unperturbed geometric normal.
    pub normal: Vec3,
    pub geometric_normal: Vec3,
    /// `s`, `m`, `M`: the surface hit, its modifier, and the material that shaded it.
    pub surface: Option<ObjIndex>,
    pub modifier: Option<ObjIndex>,
    pub material: Option<ObjIndex>,
    /// `r`, `R`: mirrored contribution and length; `x`, `X`: the rest.
    pub mirrored: Color,
    pub mirrored_length: f64,
    pub unmirrored: Color,
    pub unmirrored_length: f64,
    /// Depth in the ray tree (0 = primary); trace lines are indented by it.
    pub depth: u32,
    /// A shadow ray toward a source (printed only by `-oT`).
    pub shadow: bool,
    /// Whether anything was hit (a distant source counts as a hit).
    pub hit: bool,
}

impl RayRecord {
    /// The record of a ray that hits nothing, or of a flush request.
    pub fn missed(origin: Vec3, direction: Vec3) -> RayRecord {
        RayRecord {
            origin,
            direction,
            value: Color::ZERO,
            contribution: Color::ZERO,
            weight: 1.0,
            coefficient: Color::ONE,
            effective_length: FHUGE,
            first_length: FHUGE,
            uv: [0.0, 0.0],
            point: origin,
            normal: Vec3::ZERO,
            geometric_normal: Vec3::ZERO,
            surface: None,
            modifier: None,
            material: None,
            mirrored: Color::ZERO,
            mirrored_length: FHUGE,
            unmirrored: Color::ZERO,
            unmirrored_length: FHUGE,
            depth: 0,
            shadow: false,
            hit: false,
        }
    }
}

/// What an rtrace run asks of each ray.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Request {
    /// Shading is needed (`v V r x` letters, or `-I`/`-i`); otherwise the
    /// ray is only cast (`o d c L p N s w m M`).
    pub shade: bool,
    /// `-I`: irradiance at the given point with the given normal.
    pub irradiance_at_point: bool,
    /// `t`: report every ray traced; `T`: also shadow rays.
    pub trace: bool,
    pub trace_shadow: bool,
    /// `-ld`: limit the ray to its input direction's length.
    pub limit_distance: bool,
}

/// A ray tree's answer: the primary ray, and in trace mode every ray traced
/// in the order it finished (children before parents).
#[derive(Clone, Debug, PartialEq)]
pub struct TracedRay {
    pub primary: RayRecord,
    pub trace: Vec<RayRecord>,
    /// A fatal error met while tracing (an undefined name in a pattern, say):
    /// the run stops after writing every answer before this ray.
    pub error: Option<crate::Error>,
}

/// Anything that answers rtrace's rays.
pub trait RayTracer: Sync {
    /// Trace one input ray (`direction` as given, not yet normalised; never
    /// zero). `seed` identifies the ray for repeatable random numbers.
    fn trace(&self, origin: Vec3, direction: Vec3, request: &Request, seed: u64) -> TracedRay;

    /// The value and effective length of the same ray, all rpict keeps of
    /// a pixel (tracers may skip making the rest of the record), or the
    /// fatal error met tracing it.
    fn trace_value(&self, origin: Vec3, direction: Vec3, request: &Request, seed: u64) -> crate::Result<(Color, f64)> {
        let t = self.trace(origin, direction, request, seed);
        match t.error {
            Some(e) => Err(e),
            None => Ok((t.primary.value, t.primary.effective_length)),
        }
    }

    /// The scene whose object indices the records name.
    fn scene(&self) -> &crate::scene::Scene;

    /// The scene's light sources, in Radiance's order (rpict draws the
    /// small ones into its pictures).
    fn sources(&self) -> &[crate::light::LightSource];

    /// Trace a shadow ray with no parent from `origin` along the unit
    /// `direction`, at most `rmax` long (0: unlimited), aimed at source
    /// `source` (rpict's drawsources: `rayorigin(SHADOW)` with `rsrc` set).
    /// The record's value is what reaches the origin from that source (0
    /// when it is missed or blocked); its unmirrored length is `rxt`.
    fn trace_to_source(&self, origin: Vec3, direction: Vec3, rmax: f64, source: usize, seed: u64) -> TracedRay;

    /// Save what the run computed that outlives it (ambient records) once
    /// every ray is answered. Tracers that keep nothing have nothing to do.
    fn finish(&self) -> crate::Result<()> {
        Ok(())
    }
}

/// A tracer that lives for the rest of the process (so a signal handler may
/// reach it too) is a tracer.
impl<T: RayTracer + ?Sized> RayTracer for &'static T {
    fn trace(&self, origin: Vec3, direction: Vec3, request: &Request, seed: u64) -> TracedRay {
        (**self).trace(origin, direction, request, seed)
    }

    fn trace_value(&self, origin: Vec3, direction: Vec3, request: &Request, seed: u64) -> crate::Result<(Color, f64)> {
        (**self).trace_value(origin, direction, request, seed)
    }

    fn scene(&self) -> &crate::scene::Scene {
        (**self).scene()
    }

    fn sources(&self) -> &[crate::light::LightSource] {
        (**self).sources()
    }

    fn trace_to_source(&self, origin: Vec3, direction: Vec3, rmax: f64, source: usize, seed: u64) -> TracedRay {
        (**self).trace_to_source(origin, direction, rmax, source, seed)
    }

    fn finish(&self) -> crate::Result<()> {
        (**self).finish()
    }
}
