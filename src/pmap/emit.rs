//! Photon emission from light sources (pmapsrc.c): each source is split
//! into partitions of about `-ds` × the scene cube's size (flat sources by
//! halving their longer side, spheres into θ × φ zones, distant sources into
//! cells of the scene cube's six faces); a partition's flux is integrated
//! (in closed form for a plain emitter facing its aperture, else from a
//! sampled emission distribution), and photons leave it in proportion.
//! Distant sources may emit through photon ports instead (`-apo`): from
//! the port's partitions, toward the scene, with the directions the scene
//! hides from the source dropped. Patterned emitters are refused.

use super::perpendicular;
use super::random::Rand48;
use crate::color::mean;
use crate::light::source::{LightSource, SourceFlags};
use crate::render::ray::Ray;
use crate::render::trace::Tracer;
use crate::{Color, Result, Vec3, FTINY};
use std::f64::consts::PI;

/// A flat partition: centre and half size in units of the source's U and V.
#[derive(Clone, Copy, Debug)]
struct FlatCell {
    c: [f64; 2],
    s: [f64; 2],
}

#[derive(Clone, Debug)]
enum Shape {
    Flat(Vec<FlatCell>),
    /// Cells along the axis: centre and half length in units of U.
    Cylinder(Vec<FlatCell>),
    Sphere { num_theta: u32, num_phi: u32 },
    Distant { per_dim: u64 },
}

/// One source ready to emit.
#[derive(Clone, Debug)]
pub struct SourceEmitter {
    pub src_index: usize,
    center: Vec3,
    axes: [Vec3; 3],
    radius: f64,
    distant: bool,
    solid_angle: f64,
    spot: Option<(Vec3, f64)>,
    color: Color,
    /// A glow's reach limits its photons' travel.
    pub reach: f64,
    shape: Shape,
    num_partitions: u64,
    part_area: f64,
    cube: (Vec3, f64),
    /// The photon port a distant source emits through, if any.
    pub port: Option<Port>,
    /// The emitting material's modifier (a pattern on the emission).
    pub pattern: Option<usize>,
}

/// A photon port: its surface's geometry and which way photons leave it
/// into the scene (forward: against its normal, which points in as
/// mkillum's do; backward: along it; both: alternating partitions).
#[derive(Clone, Debug)]
pub struct Port {
    pub obj: usize,
    center: Vec3,
    axes: [Vec3; 3],
    cells: Vec<FlatCell>,
    forward: bool,
    backward: bool,
}

impl Port {
    /// `flags`: 1 forward, 2 backward, 3 both (pmapsrc.h `PMAP_PORT*`).
    pub fn new(obj: usize, src: &LightSource, flags: u8, srcsizerat: f64, cube_size: f64) -> Port {
        let pa = (srcsizerat * cube_size).powi(2);
        let mut cells = Vec::new();
        flat_cells(&mut cells, [0.0, 0.0], [1.0, 1.0], src.axes[0].length_squared() / pa, src.axes[1].length_squared() / pa);
        Port { obj, center: src.center, axes: src.axes, cells, forward: flags & 1 != 0, backward: flags & 2 != 0 }
    }

    fn both(&self) -> bool {
        self.forward && self.backward
    }
}

/// The frame a photon leaves from and the emission distribution there.
#[derive(Clone, Debug, Default)]
pub struct Emission {
    org: Vec3,
    ws: Vec3,
    uh: Vec3,
    vh: Vec3,
    wh: Vec3,
    cos_theta_max: f64,
    /// The partition's flux.
    pub flux: Color,
    samples: Vec<(Color, f64, u32, u32)>,
    cdf: f64,
    num_theta: u32,
    num_phi: u32,
}

/// A photon as it leaves its source: origin, direction, colour (mean 1),
/// travel limit (0: none).
pub struct Emitted {
    pub org: Vec3,
    pub dir: Vec3,
    pub color: Color,
    pub rmax: f64,
}

impl SourceEmitter {
    /// `color`: the emitting material's radiance; `pattern`: its modifier
    /// (patterns and textures vary the emission); `srcsizerat`: `-ds`.
    pub fn new(
        src_index: usize,
        src: &LightSource,
        color: Color,
        reach: f64,
        srcsizerat: f64,
        cube: (Vec3, f64),
        port: Option<(Port, f64)>,
    ) -> Result<SourceEmitter> {
        let cusize = cube.1;
        let distant = src.flags.contains(SourceFlags::DISTANT);
        let port = port.filter(|_| distant);
        let (shape, num_partitions, part_area) = if let Some((p, area)) = &port {
            let n = p.cells.len() as u64;
            (Shape::Flat(Vec::new()), n << p.both() as u32, area / n as f64)
        } else if distant {
            let per_dim = (1.0 / srcsizerat) as u64;
            let n = per_dim * per_dim;
            (Shape::Distant { per_dim }, n * 6, cusize * cusize / n as f64)
        } else if src.flags.contains(SourceFlags::CYLINDER) {
            // Halve along the axis while the cell is long (`cylPhotonPartition`).
            let s = srcsizerat * cusize;
            let mut d2 = PI * src.area / (2.0 * src.radius * s * s);
            d2 *= d2 * src.axes[0].length_squared();
            let mut cells = Vec::new();
            cylinder_cells(&mut cells, 0.0, 1.0, d2);
            let n = cells.len() as u64;
            (Shape::Cylinder(cells), n, PI * src.area / n as f64)
        } else if src.flags.contains(SourceFlags::FLAT) {
            let pa = (srcsizerat * cusize).powi(2);
            let du2 = src.axes[0].length_squared() / pa;
            let dv2 = src.axes[1].length_squared() / pa;
            let mut cells = Vec::new();
            flat_cells(&mut cells, [0.0, 0.0], [1.0, 1.0], du2, dv2);
            let n = cells.len() as u64;
            (Shape::Flat(cells), n, src.area / n as f64)
        } else {
            let area = 4.0 * PI * src.radius * src.radius;
            let n = area / (srcsizerat * cusize).powi(2);
            let num_theta = ((2.0 * n / PI).sqrt() + 0.5).max(1.0) as u32;
            let num_phi = (0.5 * PI * num_theta as f64 + 0.5) as u32;
            let n = num_theta as u64 * num_phi as u64;
            (Shape::Sphere { num_theta, num_phi }, n, area / n as f64)
        };
        Ok(SourceEmitter {
            src_index,
            center: src.center,
            axes: src.axes,
            radius: src.radius,
            distant,
            solid_angle: src.area,
            spot: src.spot.as_ref().map(|s| (s.aim, s.solid_angle)),
            color,
            reach,
            shape,
            num_partitions,
            part_area,
            cube,
            port: port.map(|(p, _)| p),
            pattern: None,
        })
    }

    pub fn partitions(&self) -> u64 {
        self.num_partitions
    }

    /// A random origin in partition `part` and its frame (`photonOrigin`).
    fn origin(&self, part: u64, rng: &mut Rand48, e: &mut Emission) {
        if let Some(p) = &self.port {
            // On the port (`sourcePhotonOrigin` through `flatPhotonOrigin`),
            // its normal turned to face the source side.
            let c = p.cells[(part >> p.both() as u32) as usize];
            let a = c.c[0] + (1.0 - 2.0 * rng.next()) * c.s[0];
            let b = c.c[1] + (1.0 - 2.0 * rng.next()) * c.s[1];
            e.org = p.center + p.axes[0] * a + p.axes[1] * b;
            let flip = if p.both() { part & 1 == 0 } else { p.forward };
            e.ws = if flip { -p.axes[2] } else { p.axes[2] };
            e.wh = self.center;
            (e.uh, e.vh) = perpendicular(e.wh);
            e.cos_theta_max = (1.0 - self.solid_angle / (2.0 * PI)).clamp(-1.0, 1.0);
            return;
        }
        let (us, ws);
        match &self.shape {
            Shape::Flat(cells) => {
                let c = cells[part as usize];
                let a = c.c[0] + (1.0 - 2.0 * rng.next()) * c.s[0];
                let b = c.c[1] + (1.0 - 2.0 * rng.next()) * c.s[1];
                e.org = self.center + self.axes[0] * a + self.axes[1] * b;
                us = self.axes[0].normalize_or_zero();
                ws = self.axes[2];
            }
            Shape::Cylinder(cells) => {
                // A radial direction from a square sample, and (as
                // Radiance's, which scales it by the whole length) a
                // position within ±U of the cell's centre.
                let c = cells[part as usize];
                let sv = 1.0 - 2.0 * rng.next();
                let sw = 1.0 - 2.0 * rng.next();
                let l = (sv * sv + sw * sw).sqrt();
                let (sv, sw) = if l > 0.0 { (sv / l, sw / l) } else { (0.0, 0.0) };
                let su = (1.0 - 2.0 * rng.next()) + c.c[0];
                let radial = (self.axes[1] * sv + self.axes[2] * sw) / 0.8559;
                ws = radial.normalize_or_zero();
                e.org = self.center + radial + self.axes[0] * su;
                us = self.axes[0].normalize_or_zero();
            }
            Shape::Sphere { num_theta, num_phi } => {
                let t = (part / *num_phi as u64) as f64;
                let p = (part % *num_phi as u64) as f64;
                let cos_t = 1.0 - 2.0 * (t + rng.next()) / *num_theta as f64;
                let sin_t = (1.0 - cos_t * cos_t).sqrt();
                let phi = 2.0 * PI * (p + rng.next()) / *num_phi as f64;
                ws = Vec3::new(phi.cos() * sin_t, phi.sin() * sin_t, cos_t);
                us = perpendicular(ws).0;
                e.org = self.center + ws * self.radius;
            }
            Shape::Distant { per_dim } => {
                let per_face = per_dim * per_dim;
                let face = (part / per_face) as usize;
                let mut w = Vec3::ZERO;
                w[face >> 1] = if face & 1 == 1 { 1.0 } else { -1.0 };
                let axis = face >> 1;
                let mut v = Vec3::ZERO;
                v[(axis + if w[axis] > 0.0 { 2 } else { 1 }) % 3] = 1.0;
                let u = v.cross(w);
                let i = part % per_face;
                let du = ((i / per_dim) as f64 + rng.next()) / *per_dim as f64 - 0.5;
                let dv = ((i % per_dim) as f64 + rng.next()) / *per_dim as f64 - 0.5;
                let (org, size) = self.cube;
                e.org = org + (Vec3::splat(0.5) + u * du + v * dv + w * 0.5) * size;
                e.ws = w;
                e.wh = self.center;
                let (uh, vh) = perpendicular(e.wh);
                (e.uh, e.vh) = (uh, vh);
                e.cos_theta_max = (1.0 - self.solid_angle / (2.0 * PI)).clamp(-1.0, 1.0);
                return;
            }
        }
        e.ws = ws;
        let vs = ws.cross(us);
        match self.spot {
            Some((aim, size)) => {
                e.wh = aim;
                (e.uh, e.vh) = perpendicular(aim);
                e.cos_theta_max = 1.0 - size / (2.0 * PI);
            }
            None => {
                (e.uh, e.vh, e.wh) = (us, vs, ws);
                e.cos_theta_max = 0.0;
            }
        }
    }

    /// The emission distribution of partition `part` (`initPhotonEmission`).
    /// The tracer finds what hides a port's samples from the source (they
    /// are dropped) and evaluates the emission's pattern.
    pub fn init(&self, part: u64, part_rng: &mut Rand48, emit_rng: &mut Rand48, pdf_samples: f64, e: &mut Emission, tracer: &mut Tracer) {
        self.origin(part, part_rng, e);
        e.flux = Color::ZERO;
        e.cdf = 0.0;
        e.samples.clear();
        let cos_t = e.ws.dot(e.wh);
        if cos_t <= 0.0 && (1.0 - cos_t * cos_t).sqrt() <= e.cos_theta_max + FTINY {
            return;
        }
        let closed_form = self.port.is_none()
            && self.pattern.is_none()
            && (cos_t >= 1.0 - FTINY || (self.distant && cos_t.acos() + e.cos_theta_max.acos() <= 0.5 * PI));
        if closed_form {
            let c = e.cos_theta_max.max(0.0);
            e.flux = self.color * (PI * cos_t * (1.0 - c * c) * self.part_area);
            return;
        }
        let theta_scale = 1.0 - e.cos_theta_max;
        let du = (pdf_samples * 2.0 * theta_scale).sqrt();
        e.num_theta = (du + 0.5).max(1.0) as u32;
        e.num_phi = (PI * du + 0.5).max(1.0) as u32;
        let d_omega = 2.0 * PI * theta_scale / (e.num_theta as f64 * e.num_phi as f64);
        let step = theta_scale / e.num_theta as f64;
        for t in 0..e.num_theta {
            for p in 0..e.num_phi {
                let cos_t = 1.0 - (t as f64 + emit_rng.next()) * step;
                let sin_t = (1.0 - cos_t * cos_t).sqrt();
                let phi = 2.0 * PI * (p as f64 + emit_rng.next()) / e.num_phi as f64;
                let dir = e.uh * (phi.cos() * sin_t) + e.vh * (phi.sin() * sin_t) + e.wh * cos_t;
                let rod = dir.dot(e.ws);
                if rod <= 0.0 {
                    continue;
                }
                // Toward the source for patterns: the ray runs from the
                // source to the origin unless the source is distant.
                let toward = if self.distant { dir } else { -dir };
                if self.port.is_some() && tracer.local_hit(&mut Ray::primary(e.org, toward, 0.0)) {
                    continue;
                }
                let mut c = self.color * rod;
                if self.pattern.is_some() {
                    let mut r = Ray::primary(e.org, toward, 0.0);
                    r.point = e.org;
                    r.normal = e.ws;
                    r.rod = rod;
                    tracer.raytexture(&mut r, self.pattern);
                    c *= r.pcol;
                }
                if mean(c) != 0.0 {
                    e.cdf += mean(c);
                    e.samples.push((c, e.cdf, t, p));
                    e.flux += c;
                }
            }
        }
        e.flux *= d_omega * self.part_area;
    }

    /// One photon from partition `part` with distribution `e` (`emitPhoton`).
    pub fn emit(&self, part: u64, e: &mut Emission, part_rng: &mut Rand48, emit_rng: &mut Rand48, max_dist: f64) -> Emitted {
        // A fresh origin in the partition breaks up clustering.
        self.origin(part, part_rng, e);
        let rmax = if self.reach > FTINY && !self.distant { self.reach } else { max_dist };
        let (cos_t, sin_t, phi, color);
        if e.samples.is_empty() {
            let c = e.cos_theta_max.max(0.0);
            let cos2 = 1.0 - emit_rng.next() * (1.0 - c * c);
            cos_t = cos2.sqrt();
            sin_t = (1.0 - cos2).sqrt();
            phi = 2.0 * PI * emit_rng.next();
            color = self.color;
        } else {
            let du = emit_rng.next() * e.cdf;
            let (mut lo, mut hi) = (1usize, e.samples.len());
            while hi > lo {
                let i = (lo + hi) >> 1;
                let s = &e.samples[i - 1];
                if s.1 >= du {
                    hi = i;
                }
                if s.1 < du {
                    lo = i + 1;
                }
            }
            let s = e.samples[((lo + hi) >> 1) - 1];
            cos_t = 1.0 - (s.2 as f64 + emit_rng.next()) * (1.0 - e.cos_theta_max) / e.num_theta as f64;
            sin_t = (1.0 - cos_t * cos_t).sqrt();
            phi = 2.0 * PI * (s.3 as f64 + emit_rng.next()) / e.num_phi as f64;
            color = s.0;
        }
        let m = mean(color);
        let color = if m != 0.0 { color / m } else { color };
        let mut dir = e.uh * (phi.cos() * sin_t) + e.vh * (phi.sin() * sin_t) + e.wh * cos_t;
        if self.distant {
            dir = -dir;
        }
        // From a port, start just outside so that the port itself is hit.
        let org = if self.port.is_some() { e.org - dir * (2.0 * FTINY) } else { e.org };
        Emitted { org, dir, color, rmax }
    }
}

/// Halve a cylinder's cells along its axis while `d2` is above 1.
fn cylinder_cells(out: &mut Vec<FlatCell>, c: f64, s: f64, d2: f64) {
    if d2 <= 1.0 {
        out.push(FlatCell { c: [c, 0.0], s: [s, 0.0] });
        return;
    }
    let h = 0.5 * s;
    cylinder_cells(out, c - h, h, d2 * 0.25);
    cylinder_cells(out, c + h, h, d2 * 0.25);
}

/// Halve the longer side while the cell's area is above the target.
fn flat_cells(out: &mut Vec<FlatCell>, c: [f64; 2], s: [f64; 2], du2: f64, dv2: f64) {
    if du2 * dv2 <= 1.0 {
        out.push(FlatCell { c, s });
        return;
    }
    let axis = if du2 > dv2 { 0 } else { 1 };
    let mut half = s;
    half[axis] *= 0.5;
    let (du2, dv2) = if axis == 0 { (du2 * 0.25, dv2) } else { (du2, dv2 * 0.25) };
    let mut lo = c;
    lo[axis] -= half[axis];
    let mut hi = c;
    hi[axis] += half[axis];
    flat_cells(out, lo, half, du2, dv2);
    flat_cells(out, hi, half, du2, dv2);
}
