//! The irradiance gradients estimated from one sampled hemisphere (Radiance
//! 6's triangle-mesh translational gradient and eq. 3 rotational gradient,
//! and the 1992 paper's eq. 3/4 on its own stratification) against finite
//! differences of the exact irradiance in two analytic scenes:
//! a point under a bright rectangular patch, and a point near the edge of
//! a black occluding half-plane under a bright ceiling.

use radiance::ambient::gradient::{cell_scalars, direction_gradient, mesh_gradient_hessian, paper_gradients, PaperCell};
use radiance::ambient::sample::{sample_hemisphere, AmbientRays, Hemisphere, SampleSettings};
use radiance::render::random::Rng;
use radiance::{Color, Vec3};
use std::f64::consts::PI;

/// A scene made of horizontal planes: what a ray from `o` along `d` sees
/// (radiance and distance).
trait Planes {
    fn hit(&self, o: Vec3, d: Vec3) -> (f64, f64);
    /// Exact E/π at point `x` (z = 0) with unit normal `n`.
    fn exact(&self, x: Vec3, n: Vec3) -> f64;
}

/// A patch of radiance 1 over [x0,x1]×[y0,y1] at height h, black elsewhere
/// (a black ceiling at h around it).
struct Patch {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    h: f64,
}

impl Planes for Patch {
    fn hit(&self, o: Vec3, d: Vec3) -> (f64, f64) {
        if d.z <= 1e-9 {
            return (0.0, 1e4);
        }
        let t = (self.h - o.z) / d.z;
        let p = o + d * t;
        let lit = p.x > self.x0 && p.x < self.x1 && p.y > self.y0 && p.y < self.y1;
        (if lit { 1.0 } else { 0.0 }, t)
    }

    /// Lambert's polygon form factor: (1/2π) Σ γ_i n·(R_i × R_{i+1})/|R_i × R_{i+1}|.
    fn exact(&self, x: Vec3, n: Vec3) -> f64 {
        let v = [
            Vec3::new(self.x0, self.y0, self.h),
            Vec3::new(self.x1, self.y0, self.h),
            Vec3::new(self.x1, self.y1, self.h),
            Vec3::new(self.x0, self.y1, self.h),
        ];
        let mut f = 0.0;
        for i in 0..4 {
            let a = (v[i] - x).normalize();
            let b = (v[(i + 1) % 4] - x).normalize();
            let c = a.cross(b);
            f += a.dot(b).clamp(-1.0, 1.0).acos() * n.dot(c) / c.length();
        }
        (f / (2.0 * PI)).abs()
    }
}

/// A bright ceiling (radiance 1) at height hc and a black half-plane x > 0
/// at height ho < hc.
struct Ledge {
    ho: f64,
    hc: f64,
}

impl Planes for Ledge {
    fn hit(&self, o: Vec3, d: Vec3) -> (f64, f64) {
        if d.z <= 1e-9 {
            return (0.0, 1e4);
        }
        let t = (self.ho - o.z) / d.z;
        if o.x + d.x * t > 0.0 {
            return (0.0, t);
        }
        ((1.0), (self.hc - o.z) / d.z)
    }

    /// The visible ceiling is the half-plane x_c < x − x·hc/ho; the form
    /// factor of a parallel half-plane whose edge lies at horizontal offset
    /// dx is (1 + sin α)/2, sin α = dx/√(dx² + hc²) (its projection on the
    /// unit disk is a half disk plus a half ellipse). Only n = +z is needed.
    fn exact(&self, x: Vec3, n: Vec3) -> f64 {
        assert!((n - Vec3::Z).length() < 1e-12);
        // Ceiling points seen past the ledge edge: x_c < x + (0 − x)·hc/ho.
        let edge = x.x - x.x * self.hc / self.ho;
        let dx = edge - x.x; // horizontal offset of the shadow line
        let s = dx / (dx * dx + self.hc * self.hc).sqrt();
        0.5 * (1.0 + s)
    }
}

struct Rays<'a> {
    scene: &'a dyn Planes,
    origin: Vec3,
    rng: Rng,
}

impl AmbientRays for Rays<'_> {
    fn uniform(&mut self) -> f64 {
        self.rng.uniform()
    }
    fn trace(&mut self, dir: Vec3, _coef: Color) -> Option<(Color, f64)> {
        let (l, t) = self.scene.hit(self.origin, dir);
        Some((Color::splat(l), t))
    }
}

fn hemisphere(scene: &dyn Planes, x: Vec3, ad: i32, seed: u64) -> Hemisphere {
    let settings = SampleSettings { divisions: ad, super_samples: 0, accuracy: 0.1, min_weight: 1e-4, cube_size: 10.0 };
    let mut rays = Rays { scene, origin: x, rng: Rng::new(seed) };
    sample_hemisphere(Color::ONE, 1.0, 1.0, x, Vec3::Z, &settings, &mut rays).unwrap()
}

/// Radiance 6's relative gradients, as world vectors: translational
/// (∇E/E) and rotational (applied as (n_i × n)·g).
fn radiance_gradients(h: &Hemisphere) -> (f64, Vec3, Vec3) {
    let (v, lit) = cell_scalars(h);
    assert!(lit);
    let (g, _) = mesh_gradient_hessian(h, &v, false);
    // Only the tangent-plane part is a gradient of E (Radiance keeps g·u, g·v).
    let g = g - h.normal * g.dot(h.normal);
    let uv = [h.ux, h.uy];
    let dg = direction_gradient(h, &v, uv);
    // The scalars are 0.99·L/⟨L⟩ + 0.01: undo the 0.99.
    (h.acol.x, g / 0.99, (uv[0] * dg[0] + uv[1] * dg[1]) / 0.99)
}

/// Relative translational gradient by central differences of the exact E.
fn exact_translational(scene: &dyn Planes, x: Vec3) -> Vec3 {
    let e = scene.exact(x, Vec3::Z);
    let d = 1e-4;
    let fx = (scene.exact(x + Vec3::X * d, Vec3::Z) - scene.exact(x - Vec3::X * d, Vec3::Z)) / (2.0 * d);
    let fy = (scene.exact(x + Vec3::Y * d, Vec3::Z) - scene.exact(x - Vec3::Y * d, Vec3::Z)) / (2.0 * d);
    Vec3::new(fx, fy, 0.0) / e
}

/// Relative rotational gradient g such that E(n')/E ≈ 1 + (n × n')·g.
fn exact_rotational(scene: &dyn Planes, x: Vec3) -> Vec3 {
    let e = scene.exact(x, Vec3::Z);
    let a = 1e-4;
    let tilt = |tx: f64, ty: f64| Vec3::new(tx.sin(), ty.sin(), 0.0).extend_z();
    let dx = (scene.exact(x, tilt(a, 0.0)) - scene.exact(x, tilt(-a, 0.0))) / (2.0 * a) / e;
    let dy = (scene.exact(x, tilt(0.0, a)) - scene.exact(x, tilt(0.0, -a))) / (2.0 * a) / e;
    // Tilting toward +x: n × n' = (0, sin a, 0); toward +y: (−sin a, 0, 0).
    Vec3::new(-dy, dx, 0.0)
}

trait ExtendZ {
    fn extend_z(self) -> Vec3;
}
impl ExtendZ for Vec3 {
    fn extend_z(self) -> Vec3 {
        Vec3::new(self.x, self.y, (1.0 - self.x * self.x - self.y * self.y).sqrt())
    }
}

/// Mean of the estimates over several independent hemispheres.
fn mean_radiance_estimate(scene: &dyn Planes, x: Vec3, ad: i32, runs: u64) -> (f64, Vec3, Vec3) {
    let mut acc = (0.0, Vec3::ZERO, Vec3::ZERO);
    for seed in 0..runs {
        let (e, g, r) = radiance_gradients(&hemisphere(scene, x, ad, seed));
        acc = (acc.0 + e, acc.1 + g, acc.2 + r);
    }
    let k = runs as f64;
    (acc.0 / k, acc.1 / k, acc.2 / k)
}

/// The paper's estimators on an M×N stratification (N ≈ πM).
fn paper_estimate(scene: &dyn Planes, x: Vec3, m: usize, seed: u64) -> (f64, Vec3, Vec3) {
    let n = (PI * m as f64).round() as usize;
    let mut rng = Rng::new(seed);
    let mut cells = Vec::with_capacity(m * n);
    for j in 0..m {
        for k in 0..n {
            let theta = ((j as f64 + rng.uniform()) / m as f64).sqrt().asin();
            let phi = 2.0 * PI * (k as f64 + rng.uniform()) / n as f64;
            let d = Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
            let (l, t) = scene.hit(x, d);
            cells.push(PaperCell { theta, phi, radiance: l, distance: t });
        }
    }
    let (e, tr, rot) = paper_gradients(&cells, m, n);
    (e / PI, Vec3::new(tr[0], tr[1], 0.0) / e, Vec3::new(rot[0], rot[1], 0.0) / e)
}

fn assert_close(what: &str, got: Vec3, want: Vec3, tol: f64) {
    let err = (got - want).length();
    let scale = want.length();
    println!("{what}: got {got:.4}, exact {want:.4}, error {:.3}", err / scale);
    assert!(err <= tol * scale, "{what}: got {got}, exact {want}, relative error {} > {tol}", err / scale);
}

#[test]
fn bright_patch_overhead() {
    // A 1×1 patch at height 1, offset so both gradients are far from zero.
    let scene = Patch { x0: 0.2, x1: 1.2, y0: -0.3, y1: 0.7, h: 1.0 };
    let x = Vec3::ZERO;
    let e = scene.exact(x, Vec3::Z);
    let gt = exact_translational(&scene, x);
    let gr = exact_rotational(&scene, x);
    let (ev, g, r) = mean_radiance_estimate(&scene, x, 4096, 8);
    assert!((ev - e).abs() < 0.01 * e, "E/π {ev} vs {e}");
    // The mesh estimate is biased low by the farthest-vertex rule at the
    // patch's edge, O(1/n): 22 % at -ad 256, 6 % at 4096, 1.4 % at 65536.
    assert_close("patch: Radiance 6 translational", g, gt, 0.07);
    assert_close("patch: Radiance 6 rotational", r, gr, 0.01);
    // The paper's estimators on about the same number of samples.
    let mut acc = (0.0, Vec3::ZERO, Vec3::ZERO);
    for seed in 0..8 {
        let (e, g, r) = paper_estimate(&scene, x, 36, seed);
        acc = (acc.0 + e, acc.1 + g, acc.2 + r);
    }
    assert!((acc.0 / 8.0 - e).abs() < 0.01 * e);
    assert_close("patch: paper eq. 4 translational", acc.1 / 8.0, gt, 0.02);
    assert_close("patch: paper eq. 3 rotational", acc.2 / 8.0, gr, 0.01);
}

#[test]
fn occluder_edge() {
    // A black ledge at height 1 over x > 0 under a bright ceiling at 3:
    // at x = −0.4 the ledge's edge is overhead-ish and shadows half the sky.
    let scene = Ledge { ho: 1.0, hc: 3.0 };
    let x = Vec3::new(-0.4, 0.0, 0.0);
    let e = scene.exact(x, Vec3::Z);
    let gt = exact_translational(&scene, x);
    assert!(gt.x < -0.5 && gt.y.abs() < 1e-9, "{gt}");
    let (ev, g, _) = mean_radiance_estimate(&scene, x, 4096, 8);
    assert!((ev - e).abs() < 0.01 * e, "E/π {ev} vs {e}");
    assert_close("ledge: Radiance 6 translational", g, gt, 0.05);
    let mut acc = Vec3::ZERO;
    for seed in 0..8 {
        acc += paper_estimate(&scene, x, 36, seed).1;
    }
    // The min(r) rule: the wall between a ledge cell and a ceiling cell
    // moves with the nearer (ledge) distance.
    assert_close("ledge: paper eq. 4 translational", acc / 8.0, gt, 0.02);
}

#[test]
fn translational_gradient_vanishes_under_a_uniform_ceiling() {
    // No structure: any gradient the mesh reports is noise.
    let scene = Ledge { ho: 1.0, hc: 3.0 };
    let x = Vec3::new(-50.0, 0.0, 0.0); // ledge edge far away: nearly uniform
    let (_, g, r) = radiance_gradients(&hemisphere(&scene, x, 1024, 1));
    assert!(g.length() < 0.02 && r.length() < 0.1, "{g} {r}");
}
