//! Faces of more than three corners, cut into triangles as Radiance's
//! obj2mesh does: projected onto the plane of the dominant axis of the
//! first non-degenerate corner triple (searched from the end), then ear
//! clipping (Ratcliff's snipping, with the donut and colinear fixes).

use crate::oconv::overlap::cross;
use crate::Vec3;

/// Area below which an ear counts as colinear.
const EPSILON: f64 = 1e-10;

/// The dominant axis of the triangle's normal, `None` when (nearly) zero.
pub fn dominant_axis(v: [Vec3; 3]) -> Option<usize> {
    let n = cross(v[1] - v[0], v[2] - v[1]);
    let mut imax = 2;
    for i in (0..2).rev() {
        if n[i] * n[i] > n[imax] * n[imax] {
            imax = i;
        }
    }
    let t = crate::FTINY * crate::FTINY;
    (n[imax] * n[imax] > t * t).then_some(imax)
}

/// Signed area of a 2-D polygon (positive counter-clockwise).
pub fn area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    let mut a = 0.0;
    let mut prev = n - 1;
    for q in 0..n {
        a += p[prev][0] * p[q][1] - p[q][0] * p[prev][1];
        prev = q;
    }
    a * 0.5
}

fn inside_triangle(a: [f64; 2], b: [f64; 2], c: [f64; 2], p: [f64; 2]) -> bool {
    let (ax, ay) = (c[0] - b[0], c[1] - b[1]);
    let (bx, by) = (a[0] - c[0], a[1] - c[1]);
    let (cx, cy) = (b[0] - a[0], b[1] - a[1]);
    let (apx, apy) = (p[0] - a[0], p[1] - a[1]);
    let (bpx, bpy) = (p[0] - b[0], p[1] - b[1]);
    let (cpx, cpy) = (p[0] - c[0], p[1] - c[1]);
    let a_bp = ax * bpy - ay * bpx;
    let c_ap = cx * apy - cy * apx;
    let b_cp = bx * cpy - by * cpx;
    a_bp >= 0.0 && b_cp >= 0.0 && c_ap >= 0.0
}

/// Can the corner `v` between `u` and `w` be cut off? `None` when the three
/// are colinear (the corner is dropped without a triangle).
fn snip(p: &[[f64; 2]], order: &[usize], u: usize, v: usize, w: usize) -> Option<bool> {
    let (a, b, c) = (p[order[u]], p[order[v]], p[order[w]]);
    let cr = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if cr < EPSILON {
        return if cr > -EPSILON { None } else { Some(false) };
    }
    for (k, &o) in order.iter().enumerate() {
        if k == u || k == v || k == w {
            continue;
        }
        let q = p[o];
        if q == a || q == b || q == c {
            continue;
        }
        if inside_triangle(a, b, c, q) {
            return Some(false);
        }
    }
    Some(true)
}

/// Cut the 2-D polygon into triangles of corner indices, calling `out` on
/// each (it may fail). False when the polygon is not simple (ears run out).
pub fn triangulate<E>(
    p: &[[f64; 2]],
    mut out: impl FnMut(usize, usize, usize) -> Result<(), E>,
) -> Result<bool, E> {
    let n0 = p.len();
    if n0 < 3 {
        return Ok(false);
    }
    let mut order: Vec<usize> = if area(p) > 0.0 { (0..n0).collect() } else { (0..n0).rev().collect() };
    let mut nv = n0;
    let mut count = 2 * nv;
    let mut v = nv - 1;
    while nv > 2 {
        if count == 0 {
            return Ok(false);
        }
        count -= 1;
        let u = if v < nv { v } else { 0 };
        v = if u + 1 < nv { u + 1 } else { 0 };
        let w = if v + 1 < nv { v + 1 } else { 0 };
        let r = snip(p, &order[..nv], u, v, w);
        if r == Some(true) {
            out(order[u], order[v], order[w])?;
        }
        if r != Some(false) {
            order.remove(v);
            nv -= 1;
            count = 2 * nv;
        }
    }
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tris(p: &[[f64; 2]]) -> (bool, Vec<[usize; 3]>) {
        let mut t = Vec::new();
        let ok = triangulate::<()>(p, |a, b, c| {
            t.push([a, b, c]);
            Ok(())
        })
        .unwrap();
        (ok, t)
    }

    #[test]
    fn square_and_concave() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let (ok, t) = tris(&sq);
        assert!(ok);
        assert_eq!(t.len(), 2);
        // An L shape: 6 corners, 4 triangles, none covering the notch.
        let l = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]];
        let (ok, t) = tris(&l);
        assert!(ok);
        assert_eq!(t.len(), 4);
        let total: f64 = t.iter().map(|tr| area(&[l[tr[0]], l[tr[1]], l[tr[2]]])).sum();
        assert!((total - 3.0).abs() < 1e-12);
        // Clockwise input comes out counter-clockwise.
        let cw: Vec<[f64; 2]> = sq.iter().rev().copied().collect();
        let (_, t) = tris(&cw);
        assert!(t.iter().all(|tr| area(&[cw[tr[0]], cw[tr[1]], cw[tr[2]]]) > 0.0));
    }

    #[test]
    fn colinear_corner_dropped_and_axis() {
        // The first triple tried (corners 3, 0, 1) is colinear: corner 0
        // goes without a triangle.
        let p = [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 0.0]];
        let (ok, t) = tris(&p);
        assert!(ok);
        assert_eq!(t, vec![[1, 2, 3]]);
        let v = [Vec3::ZERO, Vec3::X, Vec3::Y];
        assert_eq!(dominant_axis(v), Some(2));
        assert_eq!(dominant_axis([Vec3::ZERO, Vec3::X, Vec3::X * 2.0]), None);
    }
}
