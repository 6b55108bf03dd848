//! Splitting a source into cells for one shaded point
//! (`scene-language.md` §3.10 "Partitioning"; Radiance's `flatpart`,
//! `cylpart`, `nopart` and the cell walk of `skipparts`).
//!
//! Cells come out in Radiance's order: a depth-first walk, lower half
//! before upper half, so sample `k` of a source is the `k`-th leaf.

use super::source::{LightSource, SourceFlags};
use crate::{FTINY, Vec3};

/// The most cells a source is split into (Radiance's `MAXSPART`).
pub const MAXSPART: i32 = 64;

/// A cell in source coordinates: along each axis the cell spans
/// `(center ± size) / MAXSPART` in units of the source's half-extent
/// vectors, so the whole source is centre 0, size 64.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cell {
    pub center: [i32; 3],
    pub size: [i32; 3],
}

impl Cell {
    pub const WHOLE: Cell = Cell {
        center: [0; 3],
        size: [MAXSPART; 3],
    };

    /// The lower and upper halves along `axis`.
    fn halves(self, axis: usize) -> (Cell, Cell) {
        let mut lo = self;
        lo.size[axis] >>= 1;
        let mut hi = lo;
        lo.center[axis] -= lo.size[axis];
        hi.center[axis] += lo.size[axis];
        (lo, hi)
    }
}

/// The cells of `src` as seen from `point` by a ray of weight `weight`
/// with `-ds` = `ds`, pushed to `out` (cleared first). No cells means the
/// source gives this point nothing (behind a flat source, inside a
/// cylinder's safety radius).
pub fn partition(src: &LightSource, point: Vec3, weight: f64, ds: f64, out: &mut Vec<Cell>) {
    out.clear();
    if ds <= FTINY {
        out.push(Cell::WHOLE);
    } else if src.flags.contains(SourceFlags::FLAT) {
        flat_cells(src, point, weight, ds, out);
    } else if src.flags.contains(SourceFlags::CYLINDER) {
        cylinder_cells(src, point, weight, ds, out);
    } else {
        out.push(Cell::WHOLE);
    }
}

/// A polygon or disk: split along the longer of U and V while the point is
/// nearer the cell centre than (2·weight/ds) times that half-extent.
fn flat_cells(src: &LightSource, point: Vec3, weight: f64, ds: f64, out: &mut Vec<Cell>) {
    if (point - src.center).dot(src.normal()) <= 0.0 {
        return;
    }
    let k = 2.0 * weight / ds;
    let k = k * k;
    let [u, v, _] = src.axes;
    let split = FlatSplit { point, out };
    split.run(
        MAXSPART,
        Cell::WHOLE,
        src.center,
        u,
        v,
        k * u.dot(u),
        k * v.dot(v),
    );
}

struct FlatSplit<'a> {
    point: Vec3,
    out: &'a mut Vec<Cell>,
}

impl FlatSplit<'_> {
    #[allow(clippy::too_many_arguments)]
    fn run(
        self,
        budget: i32,
        cell: Cell,
        cent: Vec3,
        u: Vec3,
        v: Vec3,
        du2: f64,
        dv2: f64,
    ) -> Self {
        let d2 = self.point.distance_squared(cent);
        if budget < 2 || (d2 >= du2 && d2 >= dv2) {
            self.out.push(cell);
            return self;
        }
        let (axis, half, u, v, du2, dv2) = if du2 > dv2 {
            (0, 0.5 * u, 0.5 * u, v, 0.25 * du2, dv2)
        } else {
            (1, 0.5 * v, u, 0.5 * v, du2, 0.25 * dv2)
        };
        let (lo, hi) = cell.halves(axis);
        self.run(budget / 2, lo, cent - half, u, v, du2, dv2).run(
            budget / 2,
            hi,
            cent + half,
            u,
            v,
            du2,
            dv2,
        )
    }
}

/// A cylinder: nothing inside its extended radius; one cell when close to
/// the axis or far away; else split along the axis while the point is
/// nearer the cell centre than the (quartering) bound.
fn cylinder_cells(src: &LightSource, point: Vec3, weight: f64, ds: f64, out: &mut Vec<Cell>) {
    let [u, v, _] = src.axes;
    let rad2 = 1.365 * v.dot(v);
    let off = point - src.center;
    let along = off.dot(u);
    let mut safe2 = u.dot(u);
    let axis2 = along * (along / safe2);
    let cent2 = off.dot(off);
    let perp2 = cent2 - axis2;
    if perp2 <= rad2 {
        return;
    }
    safe2 *= 4.0 * weight * weight / (ds * ds);
    if perp2 <= 4.0 * rad2 || cent2 >= safe2 {
        out.push(Cell::WHOLE);
        return;
    }
    cylinder_split(point, out, MAXSPART, Cell::WHOLE, src.center, u, safe2);
}

fn cylinder_split(
    p: Vec3,
    out: &mut Vec<Cell>,
    budget: i32,
    cell: Cell,
    cent: Vec3,
    axis: Vec3,
    d2: f64,
) {
    if budget < 2 || p.distance_squared(cent) >= d2 {
        out.push(cell);
        return;
    }
    let half = 0.5 * axis;
    let (lo, hi) = cell.halves(0);
    cylinder_split(p, out, budget / 2, lo, cent - half, half, 0.25 * d2);
    cylinder_split(p, out, budget / 2, hi, cent + half, half, 0.25 * d2);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::{test_object, test_sources};
    use crate::scene::ObjType;

    fn source(otype: ObjType, rargs: &[f64]) -> LightSource {
        let light = test_object(ObjType::Light, "l", None, &[1., 1., 1.]);
        test_sources(vec![light, test_object(otype, "x", Some(0), rargs)]).remove(0)
    }

    /// The 1×1 light 2 m above the floor, facing down.
    fn lamp() -> LightSource {
        source(
            ObjType::Polygon,
            &[-0.5, -0.5, 2., -0.5, 0.5, 2., 0.5, 0.5, 2., 0.5, -0.5, 2.],
        )
    }

    #[test]
    fn halves_tile_the_parent() {
        let (lo, hi) = Cell::WHOLE.halves(1);
        assert_eq!(
            lo,
            Cell {
                center: [0, -32, 0],
                size: [64, 32, 64]
            }
        );
        assert_eq!(
            hi,
            Cell {
                center: [0, 32, 0],
                size: [64, 32, 64]
            }
        );
    }

    #[test]
    fn flat_source_splits_into_sixteen_cells_at_two_metres() {
        // k = (2/.2)² = 100; |U|² = |V|² = .25 → D = 25, then 6.25, 1.5625:
        // |P−X|² ≈ 4.25 ends the splitting after two halvings per axis.
        let mut cells = Vec::new();
        partition(&lamp(), Vec3::new(0.5, 0.0, 0.0), 1.0, 0.2, &mut cells);
        assert_eq!(cells.len(), 16);
        // Depth-first order. U = ½(v1−v0) runs along +y, V = ½(v3−v0)
        // along +x; V is split first (Du > Dv fails when equal), then U.
        assert_eq!(
            cells[0],
            Cell {
                center: [-48, -48, 0],
                size: [16, 16, 64]
            }
        );
        assert_eq!(
            cells[1],
            Cell {
                center: [-16, -48, 0],
                size: [16, 16, 64]
            }
        );
        assert_eq!(
            cells[15],
            Cell {
                center: [48, 48, 0],
                size: [16, 16, 64]
            }
        );
        let area: i32 = cells.iter().map(|c| c.size[0] * c.size[1]).sum();
        assert_eq!(area, 64 * 64);
    }

    #[test]
    fn flat_source_far_away_or_low_weight_is_one_cell() {
        let mut cells = Vec::new();
        partition(&lamp(), Vec3::new(0.0, 0.0, -10.0), 1.0, 0.2, &mut cells);
        assert_eq!(cells, [Cell::WHOLE]);
        partition(&lamp(), Vec3::ZERO, 0.1, 0.2, &mut cells);
        assert_eq!(cells, [Cell::WHOLE]);
    }

    #[test]
    fn point_behind_flat_source_gets_nothing() {
        let mut cells = vec![Cell::WHOLE];
        partition(&lamp(), Vec3::new(0.0, 0.0, 3.0), 1.0, 0.2, &mut cells);
        assert!(cells.is_empty());
        // With -ds 0 the whole source is kept; the sampler drops it later.
        partition(&lamp(), Vec3::new(0.0, 0.0, 3.0), 1.0, 0.0, &mut cells);
        assert_eq!(cells, [Cell::WHOLE]);
    }

    #[test]
    fn budget_limits_cells_to_maxspart() {
        let mut cells = Vec::new();
        partition(&lamp(), Vec3::new(0.0, 0.0, 1.999), 1.0, 0.01, &mut cells);
        assert_eq!(cells.len(), 64);
    }

    #[test]
    fn cylinder_cells_follow_distance_rules() {
        let c = source(ObjType::Cylinder, &[-0.5, 0., 2., 0.5, 0., 2., 0.05]);
        let mut cells = Vec::new();
        // Inside 1.365·|V|² of the axis: nothing.
        partition(&c, Vec3::new(0.3, 0.0, 2.04), 1.0, 0.2, &mut cells);
        assert!(cells.is_empty());
        // Within 4·rad2: one cell.
        partition(&c, Vec3::new(0.3, 0.0, 2.09), 1.0, 0.2, &mut cells);
        assert_eq!(cells, [Cell::WHOLE]);
        // 2 m below: |U|²·4/.04 = 25 > 4 → split: D = 25, 6.25, 1.5625 < 4.06.
        partition(&c, Vec3::ZERO, 1.0, 0.2, &mut cells);
        assert_eq!(cells.len(), 4);
        assert_eq!(
            cells[0],
            Cell {
                center: [-48, 0, 0],
                size: [16, 64, 64]
            }
        );
    }

    #[test]
    fn spheres_are_never_split() {
        let s = source(ObjType::Sphere, &[0., 0., 2., 0.2]);
        let mut cells = Vec::new();
        partition(&s, Vec3::new(0.0, 0.0, 1.5), 1.0, 0.01, &mut cells);
        assert_eq!(cells, [Cell::WHOLE]);
    }
}
