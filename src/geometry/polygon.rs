//! `polygon`: a planar face, convex or not, with holes cut through coincident
//! seam edges; normal by the right-hand rule (vertices counter-clockwise
//! seen from the front).

use crate::error::warning;
use crate::scene::Object;
use crate::{FTINY, Result, Vec3};

use super::{bad_args, normalize};

/// Allowed distance of a vertex from the plane before the `non-planar
/// vertex` warning (relative to the plane offset, or absolute near 0).
const VERTEPS: f64 = 1e-5;

#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    /// Boxed, not a `Vec`: a million triangles are a million of these.
    pub vertices: Box<[Vec3]>,
    /// Unit normal.
    pub normal: Vec3,
    /// Plane offset: mean of `normal · v` over the vertices.
    pub offset: f64,
    /// Dominant axis of the normal: the inside test projects along it.
    ax: u8,
    /// A quadrilateral whose corners certainly all turn one way in that
    /// projection: the edge functions then settle most inside tests.
    convex: bool,
}

/// Radiance's point-in-polygon test (`inface`; `octree-file.md` §6.4.2):
/// crossings of a ray along +u in the plane of the two coordinates other than
/// the dominant normal axis `ax`, with points on an edge inside. `p` is
/// assumed to lie in the polygon's plane. The renderer, light sources, oconv
/// and obj2mesh all use this one test, with Radiance 6.0 face.c's absolute
/// tolerance (`FABSEQ`, |a − b| ≤ ε) for the edge cases (a relative one
/// gave a neighbouring triangle the hits along a shared edge far from the
/// origin, and lost triangles from obj2mesh's leaves).
pub fn inside_polygon(vertices: &[Vec3], ax: usize, p: Vec3) -> bool {
    let (u, w) = plane_axes(ax);
    inside_projected(vertices.iter().map(|v| [v[u], v[w]]), [p[u], p[w]], |a, b| (a - b).abs() <= FTINY)
}

/// The two coordinates of the plane the inside test projects onto.
/// The axis a face's unit normal is most along, the one its inside test
/// projects out (Radiance's `ax`: y over x only when strictly larger, z over
/// that only when strictly larger).
#[inline]
pub(crate) fn dominant_axis(n: Vec3) -> usize {
    let ax = usize::from(n.y.abs() > n.x.abs());
    if n.z.abs() > n[ax].abs() { 2 } else { ax }
}

fn plane_axes(ax: usize) -> (usize, usize) {
    let u = (ax + 1) % 3;
    (u, (u + 1) % 3)
}

/// [`inside_polygon`] on vertices already projected to the plane's (u, w).
fn inside_projected(
    vertices: impl DoubleEndedIterator<Item = [f64; 2]> + Clone,
    [x, y]: [f64; 2],
    near: impl Fn(f64, f64) -> bool,
) -> bool {
    let mut crossings = 0u32;
    let Some(last) = vertices.clone().next_back() else { return false };
    let mut prev = last;
    for cur in vertices {
        let ([pu, pw], [qu, qw]) = (prev, cur);
        prev = cur;
        if near(pw, y) && near(qw, y) && ((pu > x) != (qu > x)) {
            return true; // on a horizontal edge
        }
        if (pw > y) != (qw > y) {
            let right = u8::from(pu > x) + u8::from(qu > x);
            if right == 2 {
                crossings += 1;
            } else if right == 1 {
                let a = (pw - y) * (qu - x);
                let b = (pu - x) * (qw - y);
                if near(a, b) {
                    return true; // on a slanted edge
                }
                crossings += u32::from((qw > pw) != (a > b));
            } else if near(pu, x) && near(qu, x) {
                return true; // on a vertical edge
            }
        }
    }
    crossings & 1 == 1
}

/// Where a ray meets a face's plane (unit `normal`, `offset`): the
/// distance `t` with `FTINY < t < tmax`, or None.
#[inline]
pub fn plane_distance(normal: Vec3, offset: f64, org: Vec3, dir: Vec3, tmax: f64) -> Option<f64> {
    let rdot = -dir.dot(normal);
    if rdot.abs() <= FTINY {
        return None; // parallel to the plane
    }
    let num = org.dot(normal) - offset;
    // t = num / rdot is at most 0 when the signs differ or num is 0 (the
    // ray's own surface, a plane behind it): no division needed.
    if num == 0.0 || (num < 0.0) != (rdot < 0.0) {
        return None;
    }
    let t = num / rdot;
    if t <= FTINY || t >= tmax {
        return None;
    }
    Some(t)
}

/// Are these four vertices, projected along `ax`, a convex quadrilateral
/// whose corners all turn one way by more than rounding could fake? (Four
/// turns of one sign, each less than π, can only add up to one full turn:
/// the quadrilateral is simple and convex.)
fn convex_quad(v: &[Vec3], ax: usize) -> bool {
    let [a, b, c, d] = v else { return false };
    let (u, w) = plane_axes(ax);
    let pts = [a, b, c, d].map(|p| (p[u], p[w]));
    let (mut lo, mut hi) = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
    for p in pts {
        lo = (lo.0.min(p.0), lo.1.min(p.1));
        hi = (hi.0.max(p.0), hi.1.max(p.1));
    }
    let l = (hi.0 - lo.0).max(hi.1 - lo.1);
    let sure = 64.0 * f64::EPSILON * l * l;
    let turns: [f64; 4] = std::array::from_fn(|i| {
        let (p, q, r) = (pts[i], pts[(i + 1) % 4], pts[(i + 2) % 4]);
        (q.0 - p.0) * (r.1 - q.1) - (q.1 - p.1) * (r.0 - q.0)
    });
    turns.iter().all(|&t| t > sure) || turns.iter().all(|&t| t < -sure)
}

impl Polygon {
    /// Normalisation of §2.1: a closing vertex equal to the first is dropped
    /// (n > 3); zero area drops the polygon with a warning; vertices off the
    /// plane only warn.
    pub fn from_object(obj: &Object) -> Result<Option<Polygon>> {
        let a = &obj.rargs;
        if a.len() < 9 || a.len() % 3 != 0 {
            return Err(bad_args(obj));
        }
        let mut vertices: Vec<Vec3> = a.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect();
        let n = vertices.len();
        if n > 3 && vertices[0].distance_squared(vertices[n - 1]) <= FTINY * FTINY {
            vertices.pop();
        }
        let v0 = vertices[0];
        let mut normal = Vec3::ZERO;
        for w in vertices[1..].windows(2) {
            normal += (w[0] - v0).cross(w[1] - v0);
        }
        let len = normalize(&mut normal);
        if len == 0.0 {
            warning(format!("zero area for {}", obj.describe()));
            return Ok(None);
        }
        let mut offset = normal.dot(v0);
        let small = offset.abs() <= VERTEPS;
        let mut bad = false;
        for (i, v) in vertices.iter().enumerate().skip(1) {
            let d = normal.dot(*v);
            let i = i as f64;
            bad |= if small { (d - offset / i).abs() > VERTEPS } else { (1.0 - d * i / offset).abs() > VERTEPS };
            offset += d;
        }
        offset /= vertices.len() as f64;
        if vertices.len() > 3 && bad {
            warning(format!("non-planar vertex for {}", obj.describe()));
        }
        let ax = dominant_axis(normal);
        let convex = convex_quad(&vertices, ax);
        Ok(Some(Polygon { vertices: vertices.into_boxed_slice(), normal, offset, ax: ax as u8, convex }))
    }

    /// Distance to the plane, then the inside test on the plane point.
    pub fn intersect(&self, org: Vec3, dir: Vec3, tmax: f64) -> Option<f64> {
        let t = plane_distance(self.normal, self.offset, org, dir, tmax)?;
        self.contains(org + dir * t).then_some(t)
    }

    /// The dominant axis of the normal, along which the inside test projects.
    pub fn axis(&self) -> usize {
        self.ax as usize
    }

    /// Radiance's inside test (`inface`), counting points on an edge as
    /// inside (so seam edges of a hole leave no crack).
    pub fn contains(&self, p: Vec3) -> bool {
        let ax = self.ax as usize;
        if self.convex {
            if let Some(inside) = super::triangle::edge_test(&self.vertices, ax, p) {
                return inside;
            }
        }
        inside_polygon(&self.vertices, ax, p)
    }

    /// The area (half the length of the summed edge cross products).
    pub fn area(&self) -> f64 {
        let v0 = self.vertices[0];
        let sum: Vec3 = self.vertices[1..].windows(2).map(|w| (w[0] - v0).cross(w[1] - v0)).sum();
        0.5 * sum.length()
    }

    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.vertices.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), v| (lo.min(*v), hi.max(*v)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::testutil::obj;
    use crate::scene::ObjType;

    fn poly(v: &[f64]) -> Polygon {
        Polygon::from_object(&obj(ObjType::Polygon, "p", v)).unwrap().unwrap()
    }

    #[test]
    fn normal_area_offset_and_closing_vertex() {
        let p = poly(&[0., 0., 1., 2., 0., 1., 2., 2., 1., 0., 2., 1., 0., 0., 1.]);
        assert_eq!(p.vertices.len(), 4);
        assert!(p.convex, "a square is convex");
        let dart = poly(&[0., 0., 0., 2., 0., 0., 1., 0.5, 0., 1., 2., 0.]);
        assert!(!dart.convex);
        let bowtie = poly(&[0., 0., 0., 2., 0., 0., 0., 2., 0., 3., 3., 0.]);
        assert!(!bowtie.convex);
        assert_eq!(p.normal, Vec3::Z);
        assert_eq!(p.area(), 4.0);
        assert_eq!(p.offset, 1.0);
        let cw = poly(&[0., 0., 0., 0., 1., 0., 1., 0., 0.]);
        assert_eq!(cw.normal, -Vec3::Z);
    }

    #[test]
    fn degenerate_and_bad_polygons() {
        assert_eq!(Polygon::from_object(&obj(ObjType::Polygon, "z", &[0., 0., 0., 1., 0., 0., 2., 0., 0.])).unwrap(), None);
        let e = Polygon::from_object(&obj(ObjType::Polygon, "p", &[0.; 8])).unwrap_err();
        assert_eq!(e.message, "test:1: bad # arguments for polygon \"p\"");
        assert!(Polygon::from_object(&obj(ObjType::Polygon, "p", &[0.; 6])).is_err());
    }

    #[test]
    fn concave_polygon_with_seam_hole() {
        // 4x4 square with a 2x2 hole cut through a seam edge from (0,0) to (1,1).
        let p = poly(&[
            0., 0., 0., 4., 0., 0., 4., 4., 0., 0., 4., 0., 0., 0., 0., // outer, closed back to start
            1., 1., 0., 1., 3., 0., 3., 3., 0., 3., 1., 0., 1., 1., 0., // hole, clockwise
        ]);
        assert_eq!(p.normal, Vec3::Z);
        assert!((p.area() - 12.0).abs() < 1e-12);
        assert!(p.contains(Vec3::new(0.5, 0.5, 0.)));
        assert!(p.contains(Vec3::new(3.5, 3.5, 0.)));
        assert!(!p.contains(Vec3::new(2.0, 2.0, 0.)));
        assert!(!p.contains(Vec3::new(5.0, 2.0, 0.)));
        let down = -Vec3::Z;
        assert_eq!(p.intersect(Vec3::new(0.5, 2., 1.), down, 1e10), Some(1.0));
        assert_eq!(p.intersect(Vec3::new(2.0, 2., 1.), down, 1e10), None);
        // Points on the seam itself are inside: no crack.
        assert!(p.contains(Vec3::new(0.25, 0.25, 0.)));
        // Leaving the plane: t = 0 is ignored.
        assert_eq!(p.intersect(Vec3::new(0.5, 0.5, 0.), Vec3::Z, 1e10), None);
        // Parallel rays never hit.
        assert_eq!(p.intersect(Vec3::new(-1., 0.5, 0.), Vec3::X, 1e10), None);
    }

    /// Quadrilaterals, convex or not (bow-ties, darts, slivers, far from
    /// the origin), at points near their edges and corners: the
    /// edge-function shortcut never disagrees with inface.
    mod convex_quads {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(20000))]
            #[test]
            fn shortcut_agrees_with_inface(
                v in proptest::collection::vec(prop_oneof![-2.0..2.0f64, -1e3..1e3f64, (-2.0..2.0f64).prop_map(|x| x + 5e4)], 12),
                flat in 0usize..4,
                along in -0.5..1.5f64,
                edge in 0usize..4,
                off in prop_oneof![Just(0.0), -1e-5..1e-5f64, -3e-6..3e-6f64, -1e-3..1e-3f64, -1.0..1.0f64],
            ) {
                // Mostly planar: one coordinate shared (the others are
                // non-planar and only warn, as in Radiance).
                let mut v = v;
                if flat < 3 {
                    for k in 0..4 {
                        v[3 * k + flat] = v[flat];
                    }
                }
                let Some(p) = Polygon::from_object(&obj(ObjType::Polygon, "q", &v)).ok().flatten() else { return Ok(()) };
                if p.vertices.len() != 4 {
                    return Ok(());
                }
                let n = p.vertices.len();
                let (p0, p1) = (p.vertices[edge % n], p.vertices[(edge + 1) % n]);
                let d = p1 - p0;
                let side = p.normal.cross(d).normalize_or_zero();
                let q = p0 + d * along + side * off;
                let exact = |q: Vec3| inside_polygon(&p.vertices, p.ax as usize, q);
                prop_assert_eq!(p.contains(q), exact(q), "{:?} {}", v, q);
                prop_assert_eq!(p.contains(p0), exact(p0));
            }
        }
    }
}
