//! A three-vertex `polygon` held inline: the commonest surface of big
//! scenes (CAD exports are all triangles), so it avoids the boxed vertex
//! list of [`Polygon`] (an allocation and a pointer chase per test) and has
//! an inside test that settles most points with three edge functions.

use super::polygon::{dominant_axis, inside_polygon, plane_distance, Polygon};
use crate::{FTINY, Vec3};

#[derive(Clone, Debug, PartialEq)]
pub struct Triangle {
    pub vertices: [Vec3; 3],
    /// Unit normal (right-hand rule).
    pub normal: Vec3,
    /// Plane offset, as [`Polygon::offset`].
    pub offset: f64,
}

impl Triangle {
    /// The polygon's triangle, if it has three vertices.
    pub fn of(p: &Polygon) -> Option<Triangle> {
        let [a, b, c] = *p.vertices else { return None };
        Some(Triangle { vertices: [a, b, c], normal: p.normal, offset: p.offset })
    }

    /// The dominant axis of the normal, along which the inside test
    /// projects (as [`Polygon::axis`]; found again rather than stored, which
    /// would make every shape 8 bytes larger).
    #[inline]
    fn axis(&self) -> usize {
        dominant_axis(self.normal)
    }

    /// As [`Polygon::intersect`].
    #[inline]
    pub fn intersect(&self, org: Vec3, dir: Vec3, tmax: f64) -> Option<f64> {
        let t = plane_distance(self.normal, self.offset, org, dir, tmax)?;
        self.contains(org + dir * t).then_some(t)
    }

    /// Radiance's inside test (`inface`), exactly: [`edge_test`], and
    /// [`inside_polygon`] where that cannot tell.
    #[inline]
    pub fn contains(&self, p: Vec3) -> bool {
        let ax = self.axis();
        edge_test(&self.vertices, ax, p).unwrap_or_else(|| inside_polygon(&self.vertices, ax, p))
    }

    pub fn bounds(&self) -> (Vec3, Vec3) {
        let [a, b, c] = self.vertices;
        (a.min(b).min(c), a.max(b).max(c))
    }
}

/// inface's answer for a convex polygon (a triangle, or a quadrilateral
/// whose corners all turn one way) settled by its edge functions, or None
/// when only inface itself can tell.
///
/// Why this gives inface's answer: inface's "on an edge" acceptances
/// (|a − b| ≤ FTINY on a slanted edge, both ends within FTINY on a
/// horizontal or vertical one) all need the point within FTINY of that
/// edge's box, and there the edge function E = (p − x) × (q − x) is at
/// most FTINY·S (S: the polygon's extent), while inface's crossing
/// decisions are E's sign up to rounding (6εS²). Outside the box grown by
/// 2·FTINY the crossings along +u pair up (or there are none), so the
/// answer is outside. When every |E| is above both bounds, inface counts
/// the crossings exactly, and a point is inside a convex polygon iff its
/// E all have one sign.
#[inline]
pub(crate) fn edge_test(vertices: &[Vec3], ax: usize, p: Vec3) -> Option<bool> {
    // Projected along `ax`: u = ax + 1, w = ax + 2 (mod 3), as constants so
    // the coordinates are plain loads.
    match ax {
        0 => edge_test_in::<1, 2>(vertices, p),
        1 => edge_test_in::<2, 0>(vertices, p),
        _ => edge_test_in::<0, 1>(vertices, p),
    }
}

#[inline(always)]
fn edge_test_in<const U: usize, const W: usize>(vertices: &[Vec3], p: Vec3) -> Option<bool> {
    let (x, y) = (p.to_array()[U], p.to_array()[W]);
    let at = |v: &Vec3| {
        let a = v.to_array();
        (a[U] - x, a[W] - y)
    };
    let grow = 2.0 * FTINY;
    let (mut umin, mut umax, mut wmin, mut wmax) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    // `a < b` picks as f64::min does here (no bound is ever NaN; a NaN
    // coordinate is passed over by both), in one instruction.
    let lower = |a: f64, b: f64| if a < b { a } else { b };
    let upper = |a: f64, b: f64| if a > b { a } else { b };
    for v in vertices {
        let (du, dw) = at(v);
        (umin, umax, wmin, wmax) = (lower(du, umin), upper(du, umax), lower(dw, wmin), upper(dw, wmax));
    }
    if umin > grow || umax < -grow || wmin > grow || wmax < -grow {
        return Some(false);
    }
    let s = (umax - umin).max(wmax - wmin) + grow;
    let margin = 2.0 * FTINY * (s + 1.0) + 16.0 * f64::EPSILON * s * s;
    let (mut pos, mut neg) = (false, false);
    let mut prev = at(vertices.last()?);
    for v in vertices {
        let cur = at(v);
        let e = prev.0 * cur.1 - prev.1 * cur.0;
        if e.abs() <= margin {
            return None;
        }
        pos |= e > 0.0;
        neg |= e < 0.0;
        prev = cur;
    }
    Some(pos != neg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::testutil::obj;
    use crate::scene::ObjType;
    use proptest::prelude::*;

    fn tri(v: &[f64]) -> (Polygon, Triangle) {
        let p = Polygon::from_object(&obj(ObjType::Polygon, "t", v)).unwrap().unwrap();
        let t = Triangle::of(&p).unwrap();
        (p, t)
    }

    #[test]
    fn only_three_vertices_make_a_triangle() {
        let quad = Polygon::from_object(&obj(ObjType::Polygon, "q", &[0., 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0.]))
            .unwrap()
            .unwrap();
        assert!(Triangle::of(&quad).is_none());
        // A closing vertex equal to the first is dropped: a triangle.
        let (_, t) = tri(&[0., 0., 0., 1., 0., 0., 0., 1., 0., 0., 0., 0.]);
        assert_eq!(t.bounds(), (Vec3::ZERO, Vec3::new(1., 1., 0.)));
        assert_eq!(t.axis(), 2);
        let (p, t) = tri(&[0., 0., 0., 0., 1., 0., 0., 0., 1.]);
        assert_eq!((t.axis(), p.axis()), (0, 0));
        let (p, t) = tri(&[0., 0., 0., 1., 0., 0.2, 0., 0.3, 1.]);
        assert_eq!(t.axis(), p.axis());
    }

    #[test]
    fn edges_and_vertices_are_inside_as_inface_says() {
        let (p, t) = tri(&[0., 0., 0., 1., 0., 0., 0., 1., 0.]);
        for q in [
            Vec3::new(0.25, 0.25, 0.),
            Vec3::new(0.5, 0.5, 0.),
            Vec3::new(0.5, 0.5 + 1e-7, 0.),
            Vec3::new(0.5, 0.5 + 1e-5, 0.),
            Vec3::ZERO,
            Vec3::new(1., 0., 0.),
            Vec3::new(-1e-7, 0.5, 0.),
            Vec3::new(0.5, -3e-7, 0.),
            Vec3::new(2., 2., 0.),
        ] {
            assert_eq!(t.contains(q), p.contains(q), "{q}");
        }
        assert_eq!(t.intersect(Vec3::new(0.2, 0.2, 1.), -Vec3::Z, 1e10), Some(1.0));
        assert_eq!(t.intersect(Vec3::new(0.8, 0.8, 1.), -Vec3::Z, 1e10), None);
    }

    /// Points near the edges, vertices and lines of random triangles
    /// (slivers and far-from-origin ones too): the shortcut never disagrees
    /// with inface.
    fn near_point() -> impl Strategy<Value = (Vec<f64>, f64, f64, usize, f64)> {
        let coord = prop_oneof![-2.0..2.0f64, -1e3..1e3f64, (-2.0..2.0f64).prop_map(|x| x + 5e4)];
        (
            proptest::collection::vec(coord, 9),
            0.0..1.0f64,
            -0.5..1.5f64,
            0usize..3,
            prop_oneof![Just(0.0), -1e-5..1e-5f64, -3e-6..3e-6f64, -1e-3..1e-3f64, -1.0..1.0f64],
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20000))]
        #[test]
        fn shortcut_agrees_with_inface((v, _s, along, edge, off) in near_point()) {
            let Some(p) = Polygon::from_object(&obj(ObjType::Polygon, "t", &v)).ok().flatten() else { return Ok(()) };
            let t = Triangle::of(&p).unwrap();
            let [a, b, c] = t.vertices;
            let (p0, p1) = [(a, b), (b, c), (c, a)][edge];
            // A point on the edge's line (beyond its ends too), moved off
            // it in the plane by `off`, then put back in the plane.
            let d = p1 - p0;
            let side = t.normal.cross(d).normalize_or_zero();
            let q = p0 + d * along + side * off;
            let q = q - t.normal * (t.normal.dot(q) - t.offset);
            prop_assert_eq!(t.contains(q), p.contains(q), "{:?} {}", v, q);
            prop_assert_eq!(t.contains(p0), p.contains(p0));
        }
    }
}
