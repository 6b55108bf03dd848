//! A ray against one mesh triangle, as Radiance's `o_mesh` tests it (in the
//! mesh's own coordinates): the signs of the three signed volumes the ray
//! makes with the triangle's edges (Segura & Feito, WSCG 2001) decide
//! whether it passes inside, each edge's volume computed from its lower
//! vertex number so that neighbouring triangles agree on their shared edge
//! (no ray slips through a seam); then the plane distance. And the
//! barycentric weights Radiance interpolates normals and (u, v) with.

use super::{Mesh, Triangle};
use crate::{Vec3, FTINY};

/// Sign of the signed volume of the tetrahedron the ray's origin, its
/// direction and the edge from `a` to `b` (positions relative to the
/// origin) span, with the edge taken from `b` to `a` when `flip` (its
/// lower-numbered vertex first); never 0.
#[inline(always)]
fn edge_side(a: Vec3, b: Vec3, flip: bool, dir: Vec3) -> bool {
    let (p, q) = if flip { (b, a) } else { (a, b) };
    let vol = p.x * (q.y * dir.z - q.z * dir.y) + p.y * (q.z * dir.x - q.x * dir.z) + p.z * (q.x * dir.y - q.y * dir.x);
    (vol > 0.0) != flip
}

/// Which of a triangle's edges (v0 v1, v1 v2, v2 v0) run from a higher to
/// a lower vertex number: bit k for edge k.
#[inline]
pub fn edge_flips(v: [u32; 3]) -> u8 {
    (v[0] > v[1]) as u8 | ((v[1] > v[2]) as u8) << 1 | ((v[2] > v[0]) as u8) << 2
}

/// The distance to triangle `t` along the ray (mesh coordinates, unit
/// direction) when it lies in (FTINY, tmax), with the triangle's
/// unnormalised geometric normal (v0 − v2) × (v1 − v0).
#[inline]
pub fn intersect(mesh: &Mesh, t: &Triangle, org: Vec3, dir: Vec3, tmax: f64) -> Option<(f64, Vec3)> {
    intersect_vertices(t.v.map(|i| mesh.position(i)), edge_flips(t.v), org, dir, tmax)
}

/// [`intersect`] on the triangle's vertex positions and [`edge_flips`]:
/// each edge's volume is computed from its lower-numbered vertex, so that
/// neighbouring triangles agree on their shared edge.
#[inline]
pub fn intersect_vertices(v: [Vec3; 3], flips: u8, org: Vec3, dir: Vec3, tmax: f64) -> Option<(f64, Vec3)> {
    let [v0, v1, v2] = v;
    // The plane first: it turns away most triangles a ray is offered
    // (behind the ray's origin, or beyond its nearest hit so far). The
    // result is the same in either order: both tests must pass.
    let normal = (v0 - v2).cross(v1 - v0);
    let along = dir.dot(normal);
    if along == 0.0 {
        return None; // the ray runs in the triangle's plane
    }
    let p0 = v0 - org;
    let d = p0.dot(normal) / along;
    if d <= FTINY || d >= tmax {
        return None;
    }
    let (p1, p2) = (v1 - org, v2 - org);
    let s1 = edge_side(p0, p1, flips & 1 != 0, dir);
    if s1 != edge_side(p1, p2, flips & 2 != 0, dir) || s1 != edge_side(p2, p0, flips & 4 != 0, dir) {
        return None;
    }
    Some((d, normal))
}

/// The barycentric map of triangle (v1, v2, v3) (Radiance's `comp_baryc`):
/// the axis the normal is largest along, and two rows taking the other two
/// coordinates (u, w, in cyclic order after it) and 1 to the weights of v1
/// and v2 (v3's is the rest); None for a sliver too thin to invert.
pub fn barycentric_map(v: [Vec3; 3]) -> Option<(usize, [[f64; 3]; 2])> {
    let n = (v[0] - v[1]).cross(v[2] - v[1]);
    let mut ax = usize::from(n.y * n.y > n.x * n.x);
    if n.z * n.z > n[ax] * n[ax] {
        ax = 2;
    }
    let (a0, a1) = ((ax + 1) % 3, (ax + 2) % 3);
    // Row k: for vertex k, the gradient of the linear function that is 1
    // there and 0 on the opposite edge.
    let mut rows = [[0.0; 3]; 2];
    let mut tri = v;
    for row in &mut rows {
        let [p1, p2, p3] = tri;
        let e12 = [p1[a0] - p2[a0], p1[a1] - p2[a1]];
        let e32 = [p3[a0] - p2[a0], p3[a1] - p2[a1]];
        let len2 = e32[0] * e32[0] + e32[1] * e32[1];
        if len2 <= FTINY * FTINY {
            return None;
        }
        let along = (e32[0] * e12[0] + e32[1] * e12[1]) / len2;
        let mut h = [e12[0] - e32[0] * along, e12[1] - e32[1] * along];
        let h2 = h[0] * h[0] + h[1] * h[1];
        if h2 <= FTINY * FTINY {
            return None;
        }
        let inv = 1.0 / h2;
        h[0] *= inv;
        h[1] *= inv;
        *row = [h[0], h[1], -(p2[a0] * h[0] + p2[a1] * h[1])];
        tri = [p2, p3, p1];
    }
    Some((ax, rows))
}

/// Barycentric weights of point `p` in triangle (v1, v2, v3) by
/// [`barycentric_map`] (`eval_baryc`).
pub fn barycentric(p: Vec3, v: [Vec3; 3]) -> Option<[f64; 3]> {
    let (ax, rows) = barycentric_map(v)?;
    let (u, w) = (p[(ax + 1) % 3], p[(ax + 2) % 3]);
    let w0 = u * rows[0][0] + w * rows[0][1] + rows[0][2];
    let w1 = u * rows[1][0] + w * rows[1][1] + rows[1][2];
    Some([w0, w1, 1.0 - w1 - w0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    /// A mesh in the unit cube with the given vertices (quantised).
    fn mesh(verts: &[Vec3], tris: &[[u32; 3]]) -> Mesh {
        let q = |x: f64| ((x * 4294967296.0) as u64).min(u32::MAX as u64) as u32;
        Mesh {
            name: "t".into(),
            header: vec![],
            origin: Vec3::ZERO,
            size: 1.0,
            uvlim: [[0.0; 2]; 2],
            materials: Scene::default(),
            xyz: verts.iter().map(|v| [q(v.x), q(v.y), q(v.z)]).collect(),
            normals: vec![],
            uv: vec![],
            triangles: tris.iter().map(|&v| Triangle { v, material: -1 }).collect(),
        }
    }

    #[test]
    fn hits_inside_misses_outside_and_shared_edges_are_watertight() {
        let m = mesh(
            &[Vec3::new(0.1, 0.1, 0.5), Vec3::new(0.9, 0.1, 0.5), Vec3::new(0.9, 0.9, 0.5), Vec3::new(0.1, 0.9, 0.5)],
            &[[0, 1, 2], [0, 2, 3]],
        );
        let down = Vec3::new(0.0, 0.0, -1.0);
        let hit = |x: f64, y: f64| {
            let org = Vec3::new(x, y, 1.0);
            m.triangles.iter().filter(|t| intersect(&m, t, org, down, 10.0).is_some()).count()
        };
        assert_eq!(hit(0.7, 0.3), 1);
        assert_eq!(hit(0.3, 0.7), 1);
        assert_eq!(hit(0.95, 0.5), 0);
        // Points on the shared diagonal: exactly one of the two triangles.
        for k in 1..50 {
            let s = 0.1 + 0.8 * k as f64 / 50.0;
            let p = m.position(0) + (m.position(2) - m.position(0)) * ((s - 0.1) / 0.8);
            assert_eq!(hit(p.x, p.y), 1, "diagonal at {s}");
        }
        let (d, n) = intersect(&m, &m.triangles[0], Vec3::new(0.7, 0.3, 1.0), down, 10.0).unwrap();
        assert!((d - 0.5).abs() < 1e-6);
        assert!(n.z > 0.0);
        assert!(intersect(&m, &m.triangles[0], Vec3::new(0.7, 0.3, 1.0), down, 0.4).is_none());
    }

    /// The test as first written: each edge's volume from freshly decoded
    /// vertices, the edges before the plane.
    fn reference(mesh: &Mesh, t: &Triangle, org: Vec3, dir: Vec3, tmax: f64) -> Option<(f64, Vec3)> {
        let side = |a: u32, b: u32| {
            let (lo, hi, flip) = if a > b { (b, a, -1) } else { (a, b, 1) };
            let p = mesh.position(lo) - org;
            let q = mesh.position(hi) - org;
            let vol = p.x * (q.y * dir.z - q.z * dir.y) + p.y * (q.z * dir.x - q.x * dir.z) + p.z * (q.x * dir.y - q.y * dir.x);
            if vol > 0.0 { flip } else { -flip }
        };
        let [i0, i1, i2] = t.v;
        let s1 = side(i0, i1);
        if s1 != side(i1, i2) || s1 != side(i2, i0) {
            return None;
        }
        let (v0, v1, v2) = (mesh.position(i0), mesh.position(i1), mesh.position(i2));
        let normal = (v0 - v2).cross(v1 - v0);
        let along = dir.dot(normal);
        if along == 0.0 {
            return None;
        }
        let d = (v0 - org).dot(normal) / along;
        if d <= FTINY || d >= tmax {
            return None;
        }
        Some((d, normal))
    }

    #[test]
    fn plane_first_gives_the_edge_first_results_bit_for_bit() {
        let mut rnd = crate::geometry::testutil::uniform_sequence(7);
        // A bumpy 6 × 6 grid of vertices, two triangles a cell, with both
        // windings and vertex numbers out of order.
        let n = 6u32;
        let verts: Vec<Vec3> =
            (0..n * n).map(|k| Vec3::new(0.1 + 0.15 * (k % n) as f64, 0.1 + 0.15 * (k / n) as f64, 0.3 + 0.2 * rnd())).collect();
        let mut tris = Vec::new();
        for y in 0..n - 1 {
            for x in 0..n - 1 {
                let (a, b, c, d) = (y * n + x, y * n + x + 1, (y + 1) * n + x + 1, (y + 1) * n + x);
                tris.push(if (x + y) % 2 == 0 { [a, b, c] } else { [c, b, a] });
                tris.push([a, c, d]);
            }
        }
        let m = mesh(&verts, &tris);
        let mut hits = 0;
        for k in 0..20000 {
            let org = Vec3::new(rnd(), rnd(), 1.0 + rnd());
            // Aim at vertices and edge midpoints too, where ties are.
            let target = match k % 3 {
                0 => m.position((rnd() * (n * n) as f64) as u32 % (n * n)),
                1 => (m.position(tris[k % tris.len()][0]) + m.position(tris[k % tris.len()][1])) * 0.5,
                _ => Vec3::new(rnd(), rnd(), 0.4),
            };
            let dir = (target - org).normalize();
            let tmax = if k % 5 == 0 { 1.0 + rnd() } else { 1e30 };
            for t in &m.triangles {
                let got = intersect(&m, t, org, dir, tmax);
                let want = reference(&m, t, org, dir, tmax);
                assert_eq!(got.map(|(d, n)| (d.to_bits(), n.to_array().map(f64::to_bits))), want.map(|(d, n)| (d.to_bits(), n.to_array().map(f64::to_bits))));
                hits += got.is_some() as usize;
            }
        }
        assert!(hits > 5000, "{hits} hits");
    }

    #[test]
    fn barycentric_weights_reproduce_the_point() {
        let v = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.3), Vec3::new(0.0, 1.0, -0.2)];
        let p = v[0] * 0.2 + v[1] * 0.5 + v[2] * 0.3;
        let w = barycentric(p, v).unwrap();
        for (a, b) in w.iter().zip([0.2, 0.5, 0.3]) {
            assert!((a - b).abs() < 1e-12, "{w:?}");
        }
        assert!(barycentric(p, [v[0], v[0], v[1]]).is_none());
    }
}
