//! Radiance's shadow cache (srcobstr.c, `SHADCACHE` = 20): per light source
//! and direction from it, the opaque surface that last blocked a shadow
//! ray. `direct()` drops a sample whose cached blocker stands between the
//! point and the source before it computes the sample's value, and counts
//! it as a shadow test that found no source.
//!
//! * Sources that are skipped, glows (`PROX`), spotlights and virtual
//!   sources have no cache.
//! * The directions are cells of one of three layouts: for a distant source,
//!   a 2·20 × 2·20 grid over the octree cube's face that looks at the source
//!   (a point's cell is where the ray toward the source crosses it); for a
//!   flat source, 20 × 20 cells of the hemisphere's top (by the tangents of
//!   the angles in U and V) and 4 sides of 20 × 10; for others, 6 cube faces
//!   of 20 × 20.
//! * At setup, shadow rays are cast outward from the first 200 sources
//!   (`MAX2SHADE`) through the centre of every cell, each recording the first
//!   opaque surface it meets (`initobscache`, `castshadow`).
//!
//! Radiance keeps one cache per process: rtrace -n N's children inherit the
//! cache cast at setup and then each updates its own. [`ShadowCache`] is that
//! setup, shared read-only by all threads; each thread renders with its own
//! copy ([`crate::render::direct`]), so a thread is one of Radiance's
//! processes.

use crate::light::{normalize, LightSource, SourceFlags};
use crate::render::record::FHUGE;
use crate::render::scene::RenderScene;
use crate::scene::{ObjIndex, ObjType, Object};
use crate::{Vec3, FTINY};

/// Cells per side (`SHADCACHE`).
const SHADCACHE: usize = 20;
/// Sources at or beyond this index get an empty cache, not cast at setup.
const MAX2SHADE: usize = 200;
/// An empty cell (`OVOID`).
pub const NO_BLOCKER: u32 = u32::MAX;

/// `SHADCACHE·(½ − FTINY)`: the scale that maps [−1, 1] into a cell row.
const ROW: f64 = SHADCACHE as f64 * (0.5 - FTINY);

/// How a source's directions map to cells (`OBSCACHE.p`).
#[derive(Clone, Debug)]
enum Layout {
    /// The grid over the cube face toward the source (in direction `s`):
    /// the axis `ax` it is most along, the grid's corner `origin`, and cells
    /// per unit length (÷ 2·SHADCACHE) along the other two axes.
    Distant { s: Vec3, ax: usize, origin: Vec3, e1: f64, e2: f64 },
    /// The source's unit U, V = N × U and its normal N.
    Flat { u: Vec3, v: Vec3, n: Vec3 },
    Sphere,
}

impl Layout {
    fn cells(&self) -> usize {
        match self {
            Layout::Distant { .. } => 4 * SHADCACHE * SHADCACHE,
            Layout::Flat { .. } => SHADCACHE * SHADCACHE * 3 + (SHADCACHE & 1) * SHADCACHE * 4,
            Layout::Sphere => SHADCACHE * SHADCACHE * 6,
        }
    }

    /// The cell of a ray from `org` in unit direction `dir` toward the
    /// source (`srcobstructp`), or `None` when it has none (a distant
    /// source's ray that does not cross the grid, a flat source's from
    /// behind).
    fn cell(&self, org: Vec3, dir: Vec3) -> Option<usize> {
        // C's (int) conversion: toward zero.
        let trunc = |x: f64| x as i64;
        let index = match self {
            Layout::Distant { s, ax, origin, e1, e2 } => {
                let (ax, ax1, ax2) = (*ax, (ax + 1) % 3, (ax + 2) % 3);
                let t = (origin[ax] - org[ax]) / s[ax];
                if t <= FTINY {
                    return None;
                }
                let n = (2 * SHADCACHE) as f64;
                let row = trunc(n * e1 * (org[ax1] + t * s[ax1] - origin[ax1]));
                let col = trunc(n * e2 * (org[ax2] + t * s[ax2] - origin[ax2]));
                // Only the sum is checked, as Radiance checks it. A point
                // far outside the cube has no cell (C's int would overflow).
                row.checked_mul(2 * SHADCACHE as i64).and_then(|r| r.checked_add(col))?
            }
            Layout::Flat { u, v, n } => {
                let sd = [-dir.dot(*u), -dir.dot(*v), -dir.dot(*n)];
                if sd[2] < 0.0 {
                    return None;
                }
                let (sd0m, sd1m) = (sd[0].abs(), sd[1].abs());
                let sc = SHADCACHE as i64;
                let half = ((SHADCACHE + 1) >> 1) as i64 * sc;
                if sd[2] >= sd0m && sd[2] >= sd1m {
                    sc * trunc(ROW * (1.0 + sd[0] / sd[2])) + trunc(ROW * (1.0 + sd[1] / sd[2]))
                } else if sd0m >= sd1m {
                    sc * sc
                        + if sd[0] < 0.0 { half } else { 0 }
                        + sc * trunc(ROW * (1.0 - sd[2] / sd0m))
                        + trunc(ROW * (1.0 + sd[1] / sd0m))
                } else {
                    sc * sc
                        + 2 * half
                        + if sd[1] < 0.0 { half } else { 0 }
                        + sc * trunc(ROW * (1.0 - sd[2] / sd1m))
                        + trunc(ROW * (1.0 + sd[0] / sd1m))
                }
            }
            Layout::Sphere => {
                let ax = major_axis(dir);
                let (ax1, ax2) = ((ax + 1) % 3, (ax + 2) % 3);
                let amax = dir[ax].abs();
                let sc = SHADCACHE as i64;
                2 * sc * sc * ax as i64
                    + if dir[ax] < 0.0 { sc * sc } else { 0 }
                    + sc * trunc(ROW * (1.0 + dir[ax1] / amax))
                    + trunc(ROW * (1.0 + dir[ax2] / amax))
            }
        };
        usize::try_from(index).ok().filter(|&i| i < self.cells())
    }
}

/// The axis of `v`'s largest component, ties going to the later axis (as
/// Radiance's search from z down to x with `>`).
fn major_axis(v: Vec3) -> usize {
    let mut amax = 0.0;
    let mut ax = 0;
    for i in (0..3).rev() {
        if v[i].abs() > amax {
            amax = v[i].abs();
            ax = i;
        }
    }
    ax
}

/// What one source's setup rays found: its cells, and how many rays.
struct Cast {
    cells: Vec<u32>,
    rays: u64,
}

/// One cached source: its layout and where its cells start in the table.
#[derive(Clone, Debug)]
struct Cached {
    layout: Layout,
    offset: usize,
}

/// The shadow cache as cast at setup: layouts for every source and the
/// blockers found, all sources' cells end to end.
#[derive(Debug)]
pub struct ShadowCache {
    sources: Vec<Option<Cached>>,
    initial: Vec<u32>,
}

impl ShadowCache {
    /// Lay out every source's cells and cast the setup shadow rays
    /// (`initobscache` for each source, as `marksources` does).
    pub fn new(rs: &RenderScene) -> ShadowCache {
        let (cube_origin, cube_size) = rs.cube;
        let mut offset = 0;
        let sources: Vec<Option<Cached>> = rs
            .sources
            .iter()
            .map(|src| {
                let layout = layout(src, cube_origin, cube_size)?;
                let cached = Cached { offset, layout };
                offset += cached.layout.cells();
                Some(cached)
            })
            .collect();
        let mut cache = ShadowCache { sources, initial: vec![NO_BLOCKER; offset] };
        // Each source's rays fill only its own cells, so the sources are
        // cast on threads of their own (not the render pool's: a waiting
        // worker could otherwise take up a render task that asks for this
        // very cache) and the table comes out as one thread would make it.
        let cast = rs.sources.len().min(MAX2SHADE);
        let next = std::sync::atomic::AtomicUsize::new(0);
        let threads = rayon::current_num_threads().clamp(1, cast.max(1));
        let found: Vec<(usize, Cast)> = std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads)
                .map(|_| {
                    scope.spawn(|| {
                        let mut mine = Vec::new();
                        loop {
                            let sn = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                            if sn >= cast {
                                return mine;
                            }
                            if let Some(cast) = cache.cast_from(rs, sn) {
                                mine.push((sn, cast));
                            }
                        }
                    })
                })
                .collect();
            workers.into_iter().flat_map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).collect()
        });
        let mut rays = 0;
        for (sn, cast) in found {
            if let Some(c) = &cache.sources[sn] {
                cache.initial[c.offset..c.offset + cast.cells.len()].copy_from_slice(&cast.cells);
            }
            rays += cast.rays;
        }
        crate::render::ray_count::add(rays);
        cache
    }

    /// The table a thread starts from.
    pub fn initial(&self) -> &[u32] {
        &self.initial
    }

    /// The table slot of a shadow ray from `org` in direction `dir` toward
    /// source `sn`, or `None` if that source or direction has no cell.
    pub fn slot(&self, sn: usize, org: Vec3, dir: Vec3) -> Option<usize> {
        let c = self.sources.get(sn)?.as_ref()?;
        Some(c.offset + c.layout.cell(org, dir)?)
    }

    /// Cast source `sn`'s setup rays, one through every cell, in Radiance's
    /// order (a later ray's blocker replaces an earlier one's in a shared
    /// cell): the source's cells and the rays cast, or `None` when it has
    /// no cache.
    fn cast_from(&self, rs: &RenderScene, sn: usize) -> Option<Cast> {
        let c = self.sources[sn].as_ref()?;
        let mut out = Cast { cells: vec![NO_BLOCKER; c.layout.cells()], rays: 0 };
        let src = &rs.sources[sn];
        let at = |k: usize| 2.0 / SHADCACHE as f64 * (k as f64 + 0.5) - 1.0;
        match c.layout {
            Layout::Distant { ax, origin, e1, e2, .. } => {
                let (ax1, ax2) = ((ax + 1) % 3, (ax + 2) % 3);
                let n = (2 * SHADCACHE) as f64;
                for i in (0..2 * SHADCACHE).rev() {
                    for j in (0..2 * SHADCACHE).rev() {
                        let mut org = origin;
                        org[ax1] += (i as f64 + 0.5) / (n * e1);
                        org[ax2] += (j as f64 + 0.5) / (n * e2);
                        self.cast(rs, sn, org, -src.center, &mut out);
                    }
                }
            }
            Layout::Flat { u, v, n } => {
                let org = src.center + n * (0.01 * src.radius);
                for i in (0..SHADCACHE).rev() {
                    for j in (0..SHADCACHE).rev() {
                        let dir = n + u * at(i) + v * at(j);
                        self.cast(rs, sn, org, normalize(dir).0, &mut out);
                    }
                }
                for k in (0..2).rev() {
                    for i in (0..SHADCACHE).rev() {
                        for j in (0..SHADCACHE >> 1).rev() {
                            let side = if k == 1 { u + v * at(i) } else { v + u * at(i) };
                            let up = 1.0 - 2.0 / SHADCACHE as f64 * (j as f64 + 0.5);
                            let dir = normalize(side + n * up).0;
                            self.cast(rs, sn, org, dir, &mut out);
                            // The same direction mirrored through the normal.
                            let d = 2.0 * dir.dot(n);
                            self.cast(rs, sn, org, n * d - dir, &mut out);
                        }
                    }
                }
            }
            Layout::Sphere => {
                for k in (0..6).rev() {
                    let (ax, ax1, ax2) = (k % 3, (k + 1) % 3, (k + 2) % 3);
                    for i in (0..SHADCACHE).rev() {
                        for j in (0..SHADCACHE).rev() {
                            let mut dir = Vec3::ZERO;
                            dir[ax] = if k < 3 { 1.0 } else { -1.0 };
                            dir[ax1] = at(i);
                            dir[ax2] = at(j);
                            let dir = normalize(dir).0;
                            self.cast(rs, sn, src.center + dir * (1.05 * src.radius), dir, &mut out);
                        }
                    }
                }
            }
        }
        Some(out)
    }

    /// One setup ray away from source `sn` (`castshadow`): past every
    /// surface that is no reliable blocker, up to the first that is, which
    /// is recorded in the cell of the ray that would come back along it.
    fn cast(&self, rs: &RenderScene, sn: usize, org: Vec3, dir: Vec3, out: &mut Cast) {
        let src = &rs.sources[sn];
        let mut org = org;
        let mut cast = 1;
        while let Some(h) = crate::render::trace::nearest_hit(rs, org, dir, FHUGE) {
            let point = org + dir * h.t;
            if reliable_blocker(rs, src, h.obj) {
                // Aimed at the source from a unit length back along the ray.
                if let Some(c) = self.sources[sn].as_ref().and_then(|c| c.layout.cell(point - dir, -dir)) {
                    out.cells[c] = h.obj as u32;
                }
                break;
            }
            org = point + dir * (10.0 * FTINY);
            cast += 1;
        }
        out.rays += cast;
    }
}

/// A source's layout, or `None` for the sources Radiance does not cache.
fn layout(src: &LightSource, cube_origin: Vec3, cube_size: f64) -> Option<Layout> {
    let f = src.flags;
    if f.intersects(SourceFlags::SKIP | SourceFlags::PROX | SourceFlags::SPOT | SourceFlags::VIRTUAL) {
        return None;
    }
    if f.contains(SourceFlags::DISTANT) {
        let s = src.center;
        let ax = major_axis(s);
        let amax = s[ax].abs();
        let (ax1, ax2) = ((ax + 1) % 3, (ax + 2) % 3);
        let mut origin = cube_origin;
        if s[ax] > 0.0 {
            origin[ax] += cube_size;
        }
        for a in [ax1, ax2] {
            if s[a] < 0.0 {
                origin[a] += cube_size * s[a] / amax;
            }
        }
        let e = |a: usize| 1.0 / (cube_size * (1.0 + s[a].abs() / amax));
        return Some(Layout::Distant { s, ax, origin, e1: e(ax1), e2: e(ax2) });
    }
    if f.contains(SourceFlags::FLAT) {
        let (u, n) = (normalize(src.axes[0]).0, src.normal());
        return Some(Layout::Flat { u, v: n.cross(u), n });
    }
    Some(Layout::Sphere)
}

/// May surface `obj`, found blocking a shadow ray toward `src`, be
/// cached (`srcblocker`)? Not the source itself, and only with an opaque
/// material; never what an instance or mesh holds nor the volume itself
/// (Radiance records no such "complex blockers"), nor a surface whose
/// modifier an antimatter of the scene's own surfaces lists (it could be
/// clipped: `antimodlist`).
pub fn reliable_blocker(rs: &RenderScene, src: &LightSource, obj: ObjIndex) -> bool {
    obj != src.obj
        && obj < rs.top_len
        && rs.scene.objects[obj].otype.class() != crate::scene::Class::Volume
        && (rs.antimods.is_empty()
            || rs.scene.objects[obj].modifier.is_none_or(|m| rs.antimods.binary_search(&m).is_err()))
        && rs.surface_material(obj).is_some_and(|m| is_opaque(&rs.scene.objects[m]))
}

/// Radiance's `isopaque`: materials that stop every shadow ray. Illum is
/// not one (it may be transparent), nor is any transmitting or mixing type;
/// BRTDfunc and WGMDfunc are when their transmission expressions are "0".
fn is_opaque(m: &Object) -> bool {
    use ObjType::*;
    let zero = |i: usize| m.sargs.get(i).is_some_and(|s| s == "0");
    match m.otype {
        Light | Spotlight | Glow | Plastic | Metal | Plastic2 | Metal2 | Ashik2 | Plasfunc | Metfunc | Plasdata
        | Metdata => true,
        BRTDfunc => m.sargs.len() > 5 && zero(3) && zero(4) && zero(5),
        WGMDfunc => m.sargs.len() > 5 && zero(5),
        _ => false,
    }
}

/// Does cached blocker `blocker` stop the ray from `org` in `dir` before it
/// reaches source `sn` (`srcblocked`)? Any hit blocks a distant source; a
/// local source must not be hit nearer than the blocker. `inside`: the ray
/// aims certainly inside the source polygon, so it hits the source where
/// it meets the polygon's plane.
pub fn blocked_by(rs: &RenderScene, sn: usize, blocker: u32, org: Vec3, dir: Vec3, inside: bool) -> bool {
    let Some(shape) = rs.bvh.shape(blocker as usize) else { return false };
    let Some(t) = shape.intersect(org, dir, FHUGE) else { return false };
    let src = &rs.sources[sn];
    if src.flags.contains(SourceFlags::DISTANT) {
        return true;
    }
    if let (true, Some((normal, offset))) = (inside, rs.source_planes[sn]) {
        return crate::geometry::polygon::plane_distance(normal, offset, org, dir, t).is_none();
    }
    rs.bvh.shape(src.obj).is_none_or(|s| s.intersect(org, dir, t).is_none())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::{test_object, test_sources};

    fn light() -> Object {
        test_object(ObjType::Light, "l", None, &[1., 1., 1.])
    }

    #[test]
    fn flat_cells_cover_the_hemisphere_in_range() {
        let s = test_sources(vec![
            light(),
            test_object(ObjType::Polygon, "p", Some(0), &[-0.5, -0.5, 2., 0.5, -0.5, 2., 0.5, 0.5, 2., -0.5, 0.5, 2.]),
        ]);
        let l = layout(&s[0], Vec3::ZERO, 10.0).unwrap();
        assert_eq!(l.cells(), 1200);
        let n = s[0].normal();
        let mut seen = vec![false; l.cells()];
        // Points below a downward-facing lamp (or above an upward one) see it.
        for i in 0..200 {
            for j in 0..100 {
                let th = std::f64::consts::FRAC_PI_2 * (j as f64 + 0.5) / 100.0;
                let ph = std::f64::consts::TAU * i as f64 / 200.0;
                let (a, b) = (th.sin() * ph.cos(), th.sin() * ph.sin());
                let out = n * th.cos() + Vec3::X * a + Vec3::Y * b;
                let cell = l.cell(s[0].center + out * 3.0, -out.normalize()).unwrap();
                seen[cell] = true;
            }
        }
        assert!(seen.iter().all(|&x| x), "some cells never used");
        // From behind the lamp: no cell.
        assert_eq!(l.cell(s[0].center - n, n), None);
    }

    #[test]
    fn sphere_cells_by_cube_face_and_ties_go_to_the_later_axis() {
        let l = Layout::Sphere;
        // Cells by the direction toward the source: along -z, face 5 (z, negative).
        let c = l.cell(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z).unwrap();
        assert_eq!(c / 400, 5);
        let c = l.cell(Vec3::new(0.0, 0.0, -5.0), Vec3::Z).unwrap();
        assert_eq!(c / 400, 4);
        assert_eq!(major_axis(Vec3::new(1.0, 1.0, 1.0)), 2);
        assert_eq!(major_axis(Vec3::new(1.0, 1.0, 0.0)), 1);
    }

    #[test]
    fn distant_grid_covers_the_cube() {
        let s = test_sources(vec![light(), test_object(ObjType::Source, "sun", Some(0), &[0.3, -0.2, 1.0, 0.5])]);
        let l = layout(&s[0], Vec3::ZERO, 4.0).unwrap();
        assert_eq!(l.cells(), 1600);
        let dir = s[0].center;
        for p in [Vec3::new(0.1, 0.1, 0.1), Vec3::new(3.9, 3.9, 0.1), Vec3::new(0.1, 3.9, 3.9), Vec3::splat(2.0)] {
            assert!(l.cell(p, dir).is_some(), "{p}");
        }
        // Above the cube face toward the source: t <= FTINY.
        assert_eq!(l.cell(Vec3::new(2.0, 2.0, 4.5), dir), None);
        // Far outside: no cell (and no overflow).
        assert_eq!(l.cell(Vec3::new(1e308, 2.0, -1e300), dir), None);
        assert_eq!(l.cell(Vec3::new(-50.0, 2.0, 1.0), dir), None);
    }

    #[test]
    fn opaque_materials_are_radiance_s() {
        let m = |t, sargs: &[&str]| Object { sargs: sargs.iter().map(|s| s.to_string()).collect(), ..test_object(t, "m", None, &[]) };
        assert!(is_opaque(&m(ObjType::Plastic, &[])));
        assert!(is_opaque(&m(ObjType::Light, &[])));
        assert!(!is_opaque(&m(ObjType::Illum, &[])));
        assert!(!is_opaque(&m(ObjType::Trans, &[])));
        assert!(!is_opaque(&m(ObjType::Mixfunc, &[])));
        assert!(is_opaque(&m(ObjType::BRTDfunc, &["r", "g", "b", "0", "0", "0", "0", "0", "0", "0"])));
        assert!(!is_opaque(&m(ObjType::BRTDfunc, &["r", "g", "b", ".1", "0", "0", "0", "0", "0", "0"])));
    }

    /// The sources cast on threads of their own give the table one thread
    /// gives: each source's rays fill only its own cells.
    #[test]
    fn setup_cast_on_many_threads_is_the_one_thread_table() {
        let mut text = String::from("void light lamp 0 0 3 10 10 10\nvoid plastic grey 0 0 5 .5 .5 .5 0 0\n");
        text += "void light sun 0 0 3 1e5 1e5 1e5\nsun source sky 0 0 4 .3 .4 1 0.5\n";
        for k in 0..12 {
            let (x, y) = ((k % 4) as f64 * 3.0, (k / 4) as f64 * 3.0);
            text += &format!("lamp polygon p{k} 0 0 12 {x} {y} 3  {x} {y1} 3  {x1} {y1} 3  {x1} {y} 3\n", x1 = x + 0.5, y1 = y + 0.5);
            text += &format!("lamp sphere s{k} 0 0 4 {x} {y} 2 0.1\n");
            text += &format!("grey polygon b{k} 0 0 12 {x} {y} 1.5  {x1} {y} 1.5  {x1} {y1} 1.5  {x} {y1} 1.5\n", x1 = x + 1.0, y1 = y + 1.0);
        }
        text += "grey polygon floor 0 0 12 -2 -2 0  12 -2 0  12 12 0  -2 12 0\n";
        let mut reader = crate::scene::reader::SceneReader::new();
        reader.read_str(&text, "test.rad").unwrap();
        let options = crate::render::RenderOptions::rtrace_defaults();
        let rs = RenderScene::new(reader.finish(), options, vec![], (Vec3::new(-3.0, -3.0, -3.0), 18.0)).unwrap();
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| ShadowCache::new(&rs)).initial
        };
        let one = on(1);
        assert!(one.iter().filter(|&&b| b != NO_BLOCKER).count() > 1000, "too few blockers cast to tell");
        assert_eq!(one, on(3));
        assert_eq!(one, on(8));
    }
}
