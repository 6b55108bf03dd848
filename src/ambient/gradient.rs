//! Irradiance gradients and validity radii from one sampled hemisphere, with
//! no extra rays (`ambient-file.md` §7.5–7.6; Radiance 6 ambcomp.c
//! `ambHessian`, `ambdirgrad`, `eigenvectors`, `ambcorral`, `doambient`).
//!
//! The hit points of the hemisphere samples form a mesh of triangles; each
//! triangle is treated as a polygon of constant radiance (that of its
//! farthest vertex), and the translational gradient and Hessian of its form
//! factor from the sampled point are summed analytically (after Schwarzhaupt,
//! Jensen & Jarosz 2012). The rotational gradient is Ward & Heckbert's
//! eq. (3) with per-sample directions. `docs/irradiance-gradients.md` relates
//! both to the 1992 paper; [`paper_gradients`] is the paper's own estimator
//! on its M×N stratification.

use crate::ambient::sample::{Hemisphere, MIN_DIVISIONS};
use crate::color::mean;
use crate::{Vec3, FTINY};
use std::f64::consts::PI;

/// Which results the caller wants (`doambient`'s optional outputs).
#[derive(Clone, Copy, Debug, Default)]
pub struct Wanted {
    pub radii: bool,
    pub pos_gradient: bool,
    pub dir_gradient: bool,
    pub corral: bool,
}

/// Radius limits and the accuracy (`minarad`, `maxarad`, `ambacc`).
#[derive(Clone, Copy, Debug)]
pub struct RadiusLimits {
    pub min_radius: f64,
    pub max_radius: f64,
    pub accuracy: f64,
}

/// The parts of a record a hemisphere yields besides its value.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Derived {
    /// The record's axes u (smaller radius) and v.
    pub uv: [Vec3; 2],
    /// Validity radii along u and v (0 when not asked for).
    pub radius: [f64; 2],
    /// Relative translational gradient along u and v.
    pub pos_gradient: [f64; 2],
    /// Relative rotational gradient about u and v.
    pub dir_gradient: [f64; 2],
    pub corral: u32,
}

/// A mesh vertex seen from the sampled point: its offset r, 1/|r|², 1/|r|,
/// and r's components (r·ux, r·uy) on the tangent axes.
#[derive(Clone, Copy)]
struct Vertex {
    r: Vec3,
    inv_r2: f64,
    inv_r: f64,
    q: [f64; 2],
}

impl Vertex {
    fn new(x: Vec3, p: Vec3, ux: Vec3, uy: Vec3) -> Vertex {
        let r = p - x;
        let inv_r2 = 1.0 / r.dot(r);
        Vertex { r, inv_r2, inv_r: inv_r2.sqrt(), q: [r.dot(ux), r.dot(uy)] }
    }
}

/// Per-edge terms of the form-factor derivatives (`FFTRI`). Only their
/// tangent-plane parts are kept: with (ux, uy, n) right-handed, n×e has
/// tangent components (−e_y, e_x) and n·(r0×r1) = r0_x r1_y − r0_y r1_x.
struct Edge {
    i1: f64,
    i2: f64,
    /// 1/|r0|², 1/|r1|², 1/|c|², |e|², e·r0, e·r1, |r0|².
    rdot_r0: f64,
    rdot_r1: f64,
    rdot_c: f64,
    dot_e: f64,
    dot_er: f64,
    dot_er1: f64,
    dot_r0: f64,
    /// Tangent components of r0, e, and w = I2·r0 + J2·e; n·c.
    r0: [f64; 2],
    e: [f64; 2],
    w: [f64; 2],
    nc: f64,
}

impl Edge {
    fn new(a: &Vertex, b: &Vertex) -> Edge {
        let (r0, r1) = (a.r, b.r);
        let e = r1 - r0;
        let c = r0.cross(r1);
        let rdot_c = 1.0 / c.dot(c);
        let dot_e = e.dot(e);
        let dot_er = e.dot(r0);
        let dot_er1 = e.dot(r1);
        let (rdot_r0, rdot_r1) = (a.inv_r2, b.inv_r2);
        let cosang = (r0.dot(r1) * (a.inv_r * b.inv_r)).clamp(-1.0, 1.0);
        let i1 = cosang.acos() * rdot_c.sqrt();
        let i2 = (dot_er1 * rdot_r1 - dot_er * rdot_r0 + dot_e * i1) * 0.5 * rdot_c;
        let j2 = (0.5 * (rdot_r0 - rdot_r1) - dot_er * i2) / dot_e;
        let (q0, q1) = (a.q, b.q);
        let qe = [q1[0] - q0[0], q1[1] - q0[1]];
        Edge {
            i1,
            i2,
            rdot_r0,
            rdot_r1,
            rdot_c,
            dot_e,
            dot_er,
            dot_er1,
            dot_r0: r0.dot(r0),
            r0: q0,
            e: qe,
            w: [q0[0] * i2 + qe[0] * j2, q0[1] * i2 + qe[1] * j2],
            nc: q0[0] * q1[1] - q0[1] * q1[0],
        }
    }

    /// The edge's term of the form factor's translational gradient, on the
    /// tangent axes: (1/2π)·(n×e·I1 + 2(n·c)·w).
    fn gradient(&self) -> [f64; 2] {
        let f1 = 2.0 * self.nc;
        let k = 0.5 / PI;
        [k * (-self.e[1] * self.i1 + self.w[0] * f1), k * (self.e[0] * self.i1 + self.w[1] * f1)]
    }

    /// The edge's term of the form factor's Hessian, projected on the
    /// tangent axes: (ux·H·ux, ux·H·uy, uy·H·uy). Only that part sets the
    /// radii, so the 3×3 matrix is never formed.
    fn tangent_hessian(&self) -> TangentHessian {
        let (d1, d2, d4) = (self.rdot_r0, self.rdot_r1, self.dot_er);
        let d3 = 1.0 / self.dot_e;
        let i3 = (self.dot_er1 * d2 * d2 - d4 * d1 * d1 + 3.0 * self.dot_e * self.i2) * (0.25 * self.rdot_c);
        let j3 = 0.25 * d3 * (d1 * d1 - d2 * d2) - d4 * d3 * i3;
        let k3 = d3 * (self.i2 - i3 * self.dot_r0 - 2.0 * d4 * j3);
        let nc = self.nc;
        // H = −(1/π)·[sym(n×e, w) + 2(n·c)(i3 sym(r0,r0) + k3 sym(e,e)
        //     + 2 j3 sym(r0,e)) − (n·c) i2 I], with sym(a,b) = abᵀ + baᵀ.
        let p = [-self.e[1], self.e[0]];
        let (q, r, e) = (self.w, self.r0, self.e);
        let sym = |a: [f64; 2], b: [f64; 2]| [2.0 * a[0] * b[0], a[0] * b[1] + a[1] * b[0], 2.0 * a[1] * b[1]];
        let (s_pq, s_rr, s_ee, s_re) = (sym(p, q), sym(r, r), sym(e, e), sym(r, e));
        let f = 2.0 * nc;
        let diag = nc * self.i2;
        let m = |k: usize, id: f64| {
            -(s_pq[k] + f * (i3 * s_rr[k] + k3 * s_ee[k] + 2.0 * j3 * s_re[k]) - id * diag) / PI
        };
        TangentHessian([m(0, 1.0), m(1, 0.0), m(2, 1.0)])
    }
}

/// A symmetric 2×2 matrix in the tangent frame (ux, uy): [h00, h01, h11].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TangentHessian(pub [f64; 3]);

impl TangentHessian {
    fn add_scaled(&mut self, o: TangentHessian, k: f64) {
        for (a, b) in self.0.iter_mut().zip(o.0) {
            *a += b * k;
        }
    }
}

/// Normalised scalar values of the cells, v = 0.99·L/⟨L⟩ + 0.01, or all 1
/// when the hemisphere is black (then only the geometric Hessian is
/// meaningful). Returns the scalars and whether the hemisphere had light.
pub fn cell_scalars(h: &Hemisphere) -> (Vec<f64>, bool) {
    let avg = mean(h.acol);
    if avg > FTINY {
        let d = 0.99 * (h.ns * h.ns) as f64 / avg;
        (h.samples.iter().map(|s| mean(s.v) * d + 0.01).collect(), true)
    } else {
        (h.samples.iter().map(|s| mean(s.v) + 1.0).collect(), false)
    }
}

/// Value of the farthest of three cells (smallest reciprocal distance).
fn farthest(h: &Hemisphere, v: &[f64], n1: usize, n2: usize, n3: usize) -> f64 {
    let d = |k: usize| h.samples[k].d;
    if d(n1) <= d(n2) {
        if d(n1) <= d(n3) { v[n1] } else { v[n3] }
    } else if d(n2) <= d(n3) {
        v[n2]
    } else {
        v[n3]
    }
}

/// Translational gradient (in the tangent plane) and tangent-plane Hessian of the
/// relative irradiance of the hemisphere's triangle mesh (`ambHessian`
/// before its eigen-analysis). Each triangle (value b) sums its three
/// directed edges; an edge shared by two triangles is traversed once each
/// way and its term is odd in the direction, so it is evaluated once and
/// weighted by (b of the triangle it runs forward in − b of the other).
pub fn mesh_gradient_hessian(h: &Hemisphere, v: &[f64], want_hessian: bool) -> (Vec3, TangentHessian) {
    let ns = h.ns;
    let x = h.origin;
    let at = |i: usize, j: usize| i * ns + j;
    // T1(i,j) = (i,j)→(i,j+1)→(i+1,j); T2(i,j) = (i+1,j+1)→(i+1,j)→(i,j+1).
    let t1 = |i: usize, j: usize| farthest(h, v, at(i, j), at(i, j + 1), at(i + 1, j));
    let t2 = |i: usize, j: usize| farthest(h, v, at(i + 1, j + 1), at(i + 1, j), at(i, j + 1));
    let mut grad = [0.0f64; 2];
    let mut hess = TangentHessian::default();
    let verts: Vec<Vertex> = h.samples.iter().map(|s| Vertex::new(x, s.p, h.ux, h.uy)).collect();
    let mut add = |a: usize, b: usize, k: f64| {
        let e = Edge::new(&verts[a], &verts[b]);
        let g = e.gradient();
        grad[0] += g[0] * k;
        grad[1] += g[1] * k;
        if want_hessian {
            hess.add_scaled(e.tangent_hessian(), k);
        }
    };
    let last = ns - 1;
    for i in 0..ns {
        for j in 0..ns {
            // (i,j)→(i,j+1): forward in T1(i,j), backward in T2(i−1,j).
            if j < last {
                let k = if i < last { t1(i, j) } else { 0.0 } - if i > 0 { t2(i - 1, j) } else { 0.0 };
                add(at(i, j), at(i, j + 1), k);
            }
            // (i,j)→(i+1,j): forward in T2(i,j−1), backward in T1(i,j).
            if i < last {
                let k = if j > 0 { t2(i, j - 1) } else { 0.0 } - if j < last { t1(i, j) } else { 0.0 };
                add(at(i, j), at(i + 1, j), k);
            }
            // (i,j+1)→(i+1,j): forward in T1(i,j), backward in T2(i,j).
            if i < last && j < last {
                add(at(i, j + 1), at(i + 1, j), t1(i, j) - t2(i, j));
            }
        }
    }
    (h.ux * grad[0] + h.uy * grad[1], hess)
}

/// Radii and axes from the Hessian projected on the tangent plane
/// (`eigenvectors`): returns (u, v) and (rad0 ≤ rad1), both maxarad when
/// the projection is degenerate.
pub fn radii_from_hessian(hess: &TangentHessian, ux: Vec3, uy: Vec3, max_radius: f64) -> ([Vec3; 2], [f64; 2]) {
    let [h00, h01, h11] = hess.0;
    let h10 = h01;
    let (mut ev, nroots) = crate::geometry::quadratic(1.0, -h00 - h11, h00 * h11 - h01 * h10);
    if nroots == 1 {
        ev[1] = ev[0];
    }
    if nroots == 0 {
        return ([ux, uy], [max_radius; 2]);
    }
    ev[0] = ev[0].abs();
    ev[1] = ev[1].abs();
    if ev[0] <= FTINY * FTINY || ev[1] <= FTINY * FTINY {
        return ([ux, uy], [max_radius; 2]);
    }
    let (big, small) = if ev[0] > ev[1] { (ev[0], ev[1]) } else { (ev[1], ev[0]) };
    let rad = [(4.0 / big).sqrt().sqrt(), (4.0 / small).sqrt().sqrt()];
    if h01.abs() <= FTINY {
        return ([ux, uy], rad);
    }
    let slope = (small - h00) / h01;
    let mag = (1.0 / (1.0 + slope * slope)).sqrt();
    let v = ux * mag + uy * (slope * mag);
    let u = ux * (slope * mag) - uy * mag;
    ([u, v], rad)
}

/// Relative rotational gradient about u and v (`ambdirgrad`): the paper's
/// eq. (3), (1/n²) Σ v_k tan θ_k (−sin φ_k, cos φ_k), φ measured from u.
pub fn direction_gradient(h: &Hemisphere, v: &[f64], uv: [Vec3; 2]) -> [f64; 2] {
    let mut sum = [0.0f64; 2];
    for (s, &val) in h.samples.iter().zip(v) {
        let d = s.p - h.origin;
        let g = val / h.normal.dot(d);
        sum[0] -= uv[1].dot(d) * g;
        sum[1] += uv[0].dot(d) * g;
    }
    let nn = (h.ns * h.ns) as f64;
    [sum[0] / nn, sum[1] / nn]
}

/// Azimuth sectors where a near occluder lies inside the record's ellipse
/// of semi-axes (r0, r1) = aa·rad (`ambcorral`).
pub fn corral_bits(h: &Hemisphere, uv: [Vec3; 2], r0: f64, r1: f64, limits: &RadiusLimits) -> u32 {
    let ns = h.ns;
    if ns < 8 {
        return 0;
    }
    let max_d = 1.0 / (limits.min_radius * limits.accuracy + 0.001);
    let ang_res = 0.5 * PI / ns as f64;
    let ang_step = ang_res / ((16.0 / PI * ang_res) as i64 as f64 + 1.01);
    let mut avg_d = 0.0;
    for i in ns / 4..ns * 3 / 4 {
        for j in ns / 4..ns * 3 / 4 {
            avg_d += h.samples[i * ns + j].d;
        }
    }
    avg_d *= 4.0 / (ns * ns) as f64;
    if avg_d * r0 >= 1.0 || avg_d >= max_d {
        return 0;
    }
    let mut flags = 0u32;
    for i in 0..ns {
        let step = if i == 0 || i == ns - 1 { 1 } else { ns - 1 };
        let mut j = 0;
        while j < ns {
            let s = &h.samples[i * ns + j];
            j += step;
            if s.d <= FTINY || s.d >= max_d {
                continue;
            }
            let vec = s.p - h.origin;
            let u = vec.dot(uv[0]);
            let v = vec.dot(uv[1]);
            if (r0 * r0 * u * u + r1 * r1 * v * v) * s.d * s.d <= u * u + v * v {
                continue; // occluder outside the ellipse
            }
            let ang = v.atan2(u);
            let mut a1 = ang - ang_res;
            while a1 <= ang + ang_res {
                let a = if a1 < 0.0 { a1 + 2.0 * PI } else { a1 };
                flags |= 1u32 << (((16.0 / PI) * a) as u32 & 31);
                a1 += ang_step;
            }
        }
    }
    flags
}

/// Everything but the value of an ambient record (the tail of `doambient`):
/// None when only the value can be used (incomplete sampling, fewer than
/// MINADIV divisions, or nothing wanted). `wt` is the value's weight.
pub fn derive(h: &Hemisphere, wt: f64, want: Wanted, limits: &RadiusLimits) -> Option<Derived> {
    if !(want.radii || want.pos_gradient || want.dir_gradient) || !h.complete() || h.ns < MIN_DIVISIONS {
        return None;
    }
    let (v, lit) = cell_scalars(h);
    let want_pos = want.pos_gradient && lit;
    let want_dir = want.dir_gradient && lit;
    let want_corral = want.corral && lit;
    let mut out = Derived { uv: [h.ux, h.uy], ..Default::default() };
    if want.radii || want_pos {
        let (g, hess) = mesh_gradient_hessian(h, &v, want.radii);
        if want.radii {
            let (uv, rad) = radii_from_hessian(&hess, h.ux, h.uy, limits.max_radius);
            out.uv = uv;
            out.radius = rad;
        }
        if want_pos {
            out.pos_gradient = [g.dot(out.uv[0]), g.dot(out.uv[1])];
        }
    }
    if want_dir {
        out.dir_gradient = direction_gradient(h, &v, out.uv);
    }
    if want.radii {
        let ra = &mut out.radius;
        let pg = out.pos_gradient;
        if want_pos {
            if ra[0] * pg[0].abs() > 1.0 {
                ra[0] = 1.0 / pg[0].abs();
            }
            if ra[1] * pg[1].abs() > 1.0 {
                ra[1] = 1.0 / pg[1].abs();
            }
            if ra[0] > ra[1] {
                ra[0] = ra[1];
            }
        }
        if ra[0] < limits.min_radius {
            ra[0] = limits.min_radius;
            if ra[1] < limits.min_radius {
                ra[1] = limits.min_radius;
            }
        }
        let d = 1.0 / wt.abs().sqrt();
        ra[0] *= d;
        ra[1] *= d;
        if ra[1] > 2.0 * ra[0] {
            ra[1] = 2.0 * ra[0];
        }
        if ra[1] > limits.max_radius {
            ra[1] = limits.max_radius;
            if ra[0] > limits.max_radius {
                ra[0] = limits.max_radius;
            }
        }
        if want_corral {
            out.corral = corral_bits(h, out.uv, ra[0] * limits.accuracy, ra[1] * limits.accuracy, limits);
        }
        if want_pos {
            let d = pg[0] * pg[0] * ra[0] * ra[0] + pg[1] * pg[1] * ra[1] * ra[1];
            if d > 1.0 {
                let s = 1.0 / d.sqrt();
                out.pos_gradient = [pg[0] * s, pg[1] * s];
            }
        }
    }
    Some(out)
}

/// One cell of the 1992 paper's stratification: polar index j (θ), azimuthal
/// index k (φ), its sample's radiance (one channel) and hit distance.
#[derive(Clone, Copy, Debug)]
pub struct PaperCell {
    pub theta: f64,
    pub phi: f64,
    pub radiance: f64,
    pub distance: f64,
}

/// Ward & Heckbert's (1992) estimators on an M×N stratified hemisphere
/// (cells indexed `[j·N + k]`, θ_j = asin√((j+ξ)/M), φ_k = 2π(k+ζ)/N), in
/// the tangent frame (x, y) of the sampled point: returns the irradiance E,
/// the translational gradient ∇_t E (eq. 4, with the min(r) rule at each
/// cell wall) and the rotational gradient ∇_r E (eq. 3), both as
/// tangent-plane 2-vectors. The rotational gradient is returned in
/// Radiance's convention, applied as (n_i × n)·∇_r E (the paper's −tan θ
/// goes with its opposite orientation of the rotation vector).
pub fn paper_gradients(cells: &[PaperCell], m: usize, n: usize) -> (f64, [f64; 2], [f64; 2]) {
    let at = |j: usize, k: usize| &cells[j * n + k];
    let mut e = 0.0;
    let mut rot = [0.0f64; 2];
    for k in 0..n {
        for j in 0..m {
            let c = at(j, k);
            e += c.radiance;
            // v_k: azimuth φ_k + π/2.
            let t = c.theta.tan() * c.radiance;
            rot[0] += -c.phi.sin() * t;
            rot[1] += c.phi.cos() * t;
        }
    }
    let scale = PI / (m * n) as f64;
    e *= scale;
    rot = [rot[0] * scale, rot[1] * scale];
    let mut tr = [0.0f64; 2];
    for k in 0..n {
        let km = (k + n - 1) % n;
        let phi_k = at(0, k).phi;
        let phi_wall = 2.0 * PI * k as f64 / n as f64;
        // Walls between polar neighbours (θ_{j−}), moving along u_k.
        for j in 1..m {
            let th = (j as f64 / m as f64).sqrt().asin();
            let (a, b) = (at(j, k), at(j - 1, k));
            let coef = th.sin() * th.cos() * th.cos() / a.distance.min(b.distance) * (2.0 * PI / n as f64);
            let dl = a.radiance - b.radiance;
            tr[0] += phi_k.cos() * coef * dl;
            tr[1] += phi_k.sin() * coef * dl;
        }
        // Walls between azimuthal neighbours (φ_{k−}), moving along v_{k−}.
        for j in 0..m {
            let th_lo = (j as f64 / m as f64).sqrt().asin();
            let th_hi = ((j + 1) as f64 / m as f64).sqrt().asin();
            let (a, b) = (at(j, k), at(j, km));
            let coef = (th_hi.sin() - th_lo.sin()) / a.distance.min(b.distance);
            let dl = a.radiance - b.radiance;
            tr[0] += -phi_wall.sin() * coef * dl;
            tr[1] += phi_wall.cos() * coef * dl;
        }
    }
    (e, tr, rot)
}
