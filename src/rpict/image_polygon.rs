//! Polygons in image coordinates (x, y ∈ [0,1], (0,0) lower left), as
//! rpict's source drawing uses them (srcdraw.c): clipped to boxes by
//! Sutherland–Hodgman, their area, centre, smallest width and convex hull.

/// A vertex: image x and y.
pub type Point = [f64; 2];

/// One side of a box: which half-plane is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Keep {
    /// y ≥ c
    Above,
    /// y < c
    Below,
    /// x ≥ c
    RightOf,
    /// x < c
    LeftOf,
}

impl Keep {
    fn holds(self, p: Point, c: f64) -> bool {
        match self {
            Keep::Above => p[1] >= c,
            Keep::Below => p[1] < c,
            Keep::RightOf => p[0] >= c,
            Keep::LeftOf => p[0] < c,
        }
    }

    /// Where the edge a→b crosses the boundary line at c.
    fn crossing(self, a: Point, b: Point, c: f64) -> Point {
        match self {
            Keep::Above | Keep::Below => [a[0] + (c - a[1]) / (b[1] - a[1]) * (b[0] - a[0]), c],
            Keep::RightOf | Keep::LeftOf => [c, a[1] + (c - a[0]) / (b[0] - a[0]) * (b[1] - a[1])],
        }
    }
}

/// The part of `poly` in one half-plane (Sutherland–Hodgman: each edge
/// from the previous vertex adds its crossing when it enters or leaves,
/// and each kept vertex itself).
fn clip_half(poly: &[Point], c: f64, keep: Keep) -> Vec<Point> {
    let mut out = Vec::with_capacity(poly.len() + 2);
    let Some(&last) = poly.last() else { return out };
    let mut s = last;
    for &p in poly {
        let (p_in, s_in) = (keep.holds(p, c), keep.holds(s, c));
        if p_in != s_in {
            out.push(keep.crossing(s, p, c));
        }
        if p_in {
            out.push(p);
        }
        s = p;
    }
    out
}

/// The part of `poly` in the box [xl, xr) × [yb, ya): clipped by the
/// bottom, top, left and right sides in that order (rpict's box_clip_poly;
/// the order decides the last bits of the vertices). Fewer than three
/// vertices means no overlap.
pub fn clip_to_box(poly: &[Point], xl: f64, xr: f64, yb: f64, ya: f64) -> Vec<Point> {
    let p = clip_half(poly, yb, Keep::Above);
    let p = clip_half(&p, ya, Keep::Below);
    let p = clip_half(&p, xl, Keep::RightOf);
    clip_half(&p, xr, Keep::LeftOf)
}

/// Twice the signed area of the fan from the first vertex.
fn fan_area2(poly: &[Point]) -> f64 {
    let Some(&o) = poly.first() else { return 0.0 };
    let rel = |p: Point| [p[0] - o[0], p[1] - o[1]];
    poly.windows(2).skip(1).map(|w| {
        let (a, b) = (rel(w[0]), rel(w[1]));
        a[0] * b[1] - a[1] * b[0]
    }).sum()
}

/// The polygon's area (unsigned).
pub fn area(poly: &[Point]) -> f64 {
    0.5 * fan_area2(poly).abs()
}

/// The mean of the vertices (rpict's "centre" of a clipped outline, the
/// point its ray aims through).
pub fn centre(poly: &[Point]) -> Point {
    let n = poly.len() as f64;
    let (sx, sy) = poly.iter().fold((0.0, 0.0), |(x, y), p| (x + p[0], y + p[1]));
    [sx / n, sy / n]
}

/// The square of the polygon's smallest width with y distances scaled by
/// √`ar2` (so widths are in units of the image width): over the edges, the
/// least of the largest distance of another vertex from the edge's line.
pub fn min_width2(poly: &[Point], ar2: f64) -> f64 {
    let n = poly.len();
    let mut least = crate::render::record::FHUGE;
    for i in 0..n {
        let (p0, p1) = (poly[(i + n - 1) % n], poly[i]);
        let (ex, ey) = (p1[0] - p0[0], p1[1] - p0[1]);
        let len2 = ex * ex + ey * ey * ar2;
        let widest = (1..n.saturating_sub(1))
            .map(|j| {
                let p2 = poly[(i + j) % n];
                let cross = ex * (p2[1] - p0[1]) - ey * (p2[0] - p0[0]);
                cross * cross * ar2 / len2
            })
            .fold(0.0, f64::max);
        least = least.min(widest);
    }
    least
}

/// The convex outline of a simple polygon: in one pass over the vertices,
/// each vertex whose removal does not shrink the area is dropped (and the
/// vertex that takes its place is tried next), as rpict's convex_hull.
pub fn convex_hull(poly: &[Point]) -> Vec<Point> {
    let mut hull = poly.to_vec();
    let mut a = area(&hull);
    let mut i = 0;
    while i < hull.len() {
        let mut without = hull.clone();
        without.remove(i);
        let b = area(&without);
        if b >= a {
            a = b;
            hull = without;
        } else {
            i += 1;
        }
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [Point; 4] = [[0.2, 0.2], [0.6, 0.2], [0.6, 0.6], [0.2, 0.6]];

    #[test]
    fn box_clipping_keeps_the_overlap() {
        let c = clip_to_box(&SQUARE, 0.4, 1.0, 0.0, 0.5);
        assert!((area(&c) - 0.2 * 0.3).abs() < 1e-15, "{c:?}");
        assert_eq!(c.len(), 4);
        assert!(clip_to_box(&SQUARE, 0.7, 1.0, 0.0, 1.0).is_empty());
        // A box inside the polygon is the clipped polygon.
        let inner = clip_to_box(&SQUARE, 0.3, 0.4, 0.3, 0.4);
        assert!((area(&inner) - 0.01).abs() < 1e-15);
        assert!((centre(&inner)[0] - 0.35).abs() < 1e-15);
    }

    #[test]
    fn a_vertex_on_the_top_side_is_outside_and_comes_back_twice() {
        // The boxes are half open: [xl, xr) × [yb, ya). The apex on the
        // top side is cut off and both crossings land on it, so the
        // centre (a vertex mean) moves up from the triangle's.
        let tri = [[0.0, 0.0], [1.0, 0.0], [0.5, 0.5]];
        let below = clip_to_box(&tri, -1.0, 2.0, 0.0, 0.5);
        assert_eq!(below, vec![[0.5, 0.5], [0.0, 0.0], [1.0, 0.0], [0.5, 0.5]]);
        assert_eq!(centre(&below), [0.5, 0.25]);
        // Above it only the apex is left: a polygon of no area.
        let above = clip_to_box(&tri, -1.0, 2.0, 0.5, 1.0);
        assert_eq!(above.len(), 3);
        assert_eq!(area(&above), 0.0);
    }

    #[test]
    fn widths_and_hull() {
        // A 0.4 × 0.1 rectangle: its smallest width is 0.1, or 0.2 when y
        // counts double.
        let r = [[0.0, 0.0], [0.4, 0.0], [0.4, 0.1], [0.0, 0.1]];
        assert!((min_width2(&r, 1.0) - 0.01).abs() < 1e-15);
        assert!((min_width2(&r, 4.0) - 0.04).abs() < 1e-15);
        // A hexagon with one vertex pushed inside and one on an edge loses both.
        let h = [[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.0, 1.0], [0.5, 0.6], [0.0, 1.0]];
        let hull = convex_hull(&h);
        assert_eq!(hull, vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        assert!((area(&hull) - 1.0).abs() < 1e-15);
    }
}
