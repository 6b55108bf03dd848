//! Light sources too small for the pixel rays to find, drawn into the
//! picture after each band is sampled (rpict's drawsources, srcdraw.c).
//!
//! Per frame (init_drawsources): every source but an `illum` gets its
//! outline in the image, the projection of its sampling box (flat and
//! distant sources: the four corners centre ± U ± V; the others: the six
//! silhouette corners of the box centre ± U ± V ± W, as a convex hull).
//! A source is dropped when a corner is not plainly in view (behind,
//! outside the frame or clipped), when it is a flat source seen from
//! behind, a distant one in a parallel view or one more than 0.05 radians
//! in radius, and when the outline (clipped to the frame) is wider than
//! `-ps` pixels everywhere: those the sampling finds by itself.
//!
//! Per band of scanlines, after sampling and before writing: each pixel
//! the outline overlaps gets a shadow ray from the view through the centre
//! of the overlap (the mean of its vertices) aimed at the source. If it
//! brings light (and a spotlight's cone holds the ray), the pixel becomes
//! w·source + (1 − w)·pixel, w the share of the pixel covered. With `-z`,
//! a source nearer than 0.99 of the pixel's depth always blends and gives
//! its distance to the depth; otherwise a pixel already within 7% of the
//! source's value (its ray found the source) is only scaled by w.

use crate::error::Result;
use crate::light::{LightSource, SourceFlags};
use crate::render::RayTracer;
use crate::rpict::image_polygon::{area, centre, clip_to_box, convex_hull, min_width2, Point};
use crate::rpict::sample::{big_diff, BandOverlay, Sample};
use crate::rpict::{Frame, RpictOptions};
use crate::scene::ObjType;
use crate::view::View;
use crate::{Vec3, FTINY};

/// A pixel's value is "already the source" within this (relative, per
/// channel).
const SAME_VALUE: f64 = 0.07;

/// Distant sources at least this large (radius, radians) are never drawn.
const LARGEST_DISTANT: f64 = 0.05;

/// The small sources of one frame and what drawing them needs.
pub struct SourceDrawing<'a> {
    tracer: &'a dyn RayTracer,
    frame: &'a Frame,
    /// `-z` is written: depths take part (rpict keeps them only then).
    depth: bool,
    /// Each drawn source and its outline, clipped to the frame.
    outlines: Vec<(usize, Vec<Point>)>,
}

impl<'a> SourceDrawing<'a> {
    /// The frame's small sources (init_drawsources with the sample
    /// spacing `psample`), or `None` when nothing is to be drawn: `-dv-`,
    /// `-pd` depth of field, `-pm` motion blur after a sequence's first
    /// frame (rpict blends that frame with the last), or no small source.
    pub fn new(tracer: &'a dyn RayTracer, frame: &'a Frame, o: &RpictOptions, psample: i32, depth: bool) -> Option<SourceDrawing<'a>> {
        let blurred = o.aperture > FTINY || (o.motion_blur > FTINY && frame.number > 1);
        if !o.render.direct_visibility || blurred {
            return None;
        }
        let view = &frame.view;
        let scene = tracer.scene();
        let width = frame.width as f64;
        let spacing2 = (psample as f64 * psample as f64) / width / width;
        let outlines: Vec<(usize, Vec<Point>)> = tracer
            .sources()
            .iter()
            .enumerate()
            .filter(|(_, s)| scene.objects.get(s.material).is_some_and(|m| m.otype != ObjType::Illum))
            .filter_map(|(i, s)| {
                let poly = clip_to_box(&outline(view, s)?, 0.0, 1.0, 0.0, 1.0);
                let small = !poly.is_empty() && min_width2(&poly, view.vn2 / view.hn2) <= spacing2;
                (small && poly.len() >= 3).then_some((i, poly))
            })
            .collect();
        (!outlines.is_empty()).then_some(SourceDrawing { tracer, frame, depth, outlines })
    }

    /// Draw `source` into one pixel, of which the part `px` of its outline
    /// covers the share w.
    fn draw_pixel(&self, source: usize, px: &[Point], pixel: &mut Sample, seed: u64) -> Result<()> {
        let (hres, vres) = (self.frame.width as f64, self.frame.height as f64);
        let c = centre(px);
        let Some(ray) = self.frame.view.ray(c[0], c[1]).filter(|r| r.rmax >= -FTINY) else { return Ok(()) };
        let src = &self.tracer.sources()[source];
        if src.flags.contains(SourceFlags::SPOT) && src.spot.as_ref().is_some_and(|s| s.outside(ray.org, ray.dir)) {
            return Ok(());
        }
        let traced = self.tracer.trace_to_source(ray.org, ray.dir, ray.rmax, source, seed);
        if let Some(e) = traced.error {
            return Err(e);
        }
        let rec = traced.primary;
        let value = [rec.value.x as f32, rec.value.y as f32, rec.value.z as f32];
        if value.iter().fold(f32::MIN, |m, &v| m.max(v)) as f64 <= FTINY {
            return Ok(()); // missed or blocked
        }
        let w = area(px) * hres * vres;
        let scale = |c: [f32; 3], k: f64| c.map(|v| (v as f64 * k) as f32);
        let nearer = self.depth && rec.unmirrored_length < 0.99 * pixel.1 as f64;
        if nearer {
            pixel.1 = rec.unmirrored_length as f32;
        } else if !big_diff(&value, &pixel.0, SAME_VALUE) {
            pixel.0 = scale(pixel.0, w);
            return Ok(());
        }
        let (a, b) = (scale(value, w), scale(pixel.0, 1.0 - w));
        pixel.0 = [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
        Ok(())
    }
}

impl BandOverlay for SourceDrawing<'_> {
    /// drawsources for scanlines y0 … y0 + rows.len() − 1 (`rows[j]` is
    /// scanline y0 + j): each outline is clipped to the band, then to each
    /// pixel of its bounding box, in the sources' order.
    fn draw(&self, rows: &mut [Vec<Sample>], y0: i32) -> Result<()> {
        let (w, h) = (self.frame.width, self.frame.height);
        let (hres, vres) = (w as f64, h as f64);
        let ysize = rows.len() as i32;
        for (source, poly) in &self.outlines {
            let band = clip_to_box(poly, 0.0, 1.0, y0 as f64 / vres, (y0 + ysize) as f64 / vres);
            if band.is_empty() {
                continue;
            }
            // The pixels of the band the outline's box touches. As real
            // rpict (6.0a as built for us) compiles it, each bound is
            // compared as k·(1/hres) and replaced whenever a vertex is
            // beyond it, so a vertex on the band's edge after one inside
            // can pull the bound back by a pixel (real rpict then leaves
            // that pixel undrawn; so do we).
            let (hinv, vinv) = (1.0 / hres, 1.0 / vres);
            let (mut xmin, mut xmax, mut ymin, mut ymax) = (w, 0, y0 + ysize, y0);
            for p in &band {
                if xmin as f64 * hinv > p[0] {
                    xmin = (hres * p[0] + FTINY) as i32;
                }
                if (xmax as f64 * hinv) < p[0] {
                    xmax = (hres * p[0] - FTINY) as i32;
                }
                if ymin as f64 * vinv > p[1] {
                    ymin = (vres * p[1] + FTINY) as i32;
                }
                if (ymax as f64 * vinv) < p[1] {
                    ymax = (vres * p[1] - FTINY) as i32;
                }
            }
            for y in ymin..=ymax {
                let Some(row) = rows.get_mut((y - y0) as usize) else { continue };
                for x in xmin..=xmax {
                    let px = clip_to_box(&band, x as f64 / hres, (x as f64 + 1.0) / hres, y as f64 / vres, (y as f64 + 1.0) / vres);
                    let Some(pixel) = row.get_mut(x as usize).filter(|_| !px.is_empty()) else { continue };
                    let seed = 1 << 63 | (self.frame.number as u64) << 42 | (y as u64 * w as u64 + x as u64);
                    self.draw_pixel(*source, &px, pixel, seed)?;
                }
            }
        }
        Ok(())
    }
}

/// A source's outline in the image (rpict's sourcepoly), or `None` when
/// it is not drawn in this view.
fn outline(view: &View, s: &LightSource) -> Option<Vec<Point>> {
    let distant = s.flags.contains(SourceFlags::DISTANT);
    let flat = s.flags.contains(SourceFlags::FLAT);
    let [u, v, w] = s.axes;
    let image = |p: Vec3| view.locate(p).filter(|l| l.good()).map(|l| [l.x, l.y]);
    if distant || flat {
        if distant && (view.vtype == b'l' || s.radius >= LARGEST_DISTANT) {
            return None;
        }
        if flat && (s.center - view.vp).dot(s.normal()) >= 0.0 {
            return None; // seen from behind
        }
        // The corners centre ± U ± V; a distant source's are directions,
        // placed just past the fore plane.
        return [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|&(a, b)| {
                let p = s.center + a * u + b * v;
                image(if distant { p * (1.0 + view.vfore) + view.vp } else { p })
            })
            .collect();
    }
    // The box's silhouette: all corners but the farthest and the nearest.
    let ap = s.center - view.vp;
    let far = usize::from(ap.dot(u) > 0.0) | usize::from(ap.dot(v) > 0.0) << 1 | usize::from(ap.dot(w) > 0.0) << 2;
    let hexagon: Option<Vec<Point>> = silhouette(far)
        .iter()
        .map(|&k| {
            let sign = |bit: usize| if k & bit != 0 { 1.0 } else { -1.0 };
            image(s.center + sign(1) * u + sign(2) * v + sign(4) * w)
        })
        .collect();
    Some(convex_hull(&hexagon?))
}

/// The six corners of a box (bit 1: +U, bit 2: +V, bit 4: +W) that outline
/// it seen from beyond corner `7 − far`: all but `far` and `7 − far`, in
/// order around the box (neighbours differ in one axis), counter-clockwise
/// as seen from the eye in the U, V, W frame, starting from the lowest
/// corner. That is the order rpict's sourcepoly walks them in; the order
/// matters to the last bits of the clipped outlines and to which bound a
/// vertex on a band's edge sets.
fn silhouette(far: usize) -> [usize; 6] {
    // A cycle through the six, flipping U, V, W in turn.
    let mut cycle = [1, 3, 2, 6, 4, 5].map(|flip| far ^ flip);
    let corner = |k: usize| Vec3::new(if k & 1 != 0 { 1.0 } else { -1.0 }, if k & 2 != 0 { 1.0 } else { -1.0 }, if k & 4 != 0 { 1.0 } else { -1.0 });
    let eye = corner(7 - far);
    if corner(cycle[0]).cross(corner(cycle[1])).dot(eye) < 0.0 {
        cycle.reverse();
    }
    let first = (0..6).min_by_key(|&i| cycle[i]).unwrap_or(0);
    cycle.rotate_left(first);
    cycle
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::test_object as obj;
    use crate::render::{RayRecord, Request, TracedRay};
    use crate::scene::{Object, Scene};

    /// A scene's sources, and rays that see nothing.
    struct Sources(Scene, Vec<LightSource>);

    impl Sources {
        fn new(objects: Vec<Object>) -> Sources {
            let scene = Scene { objects };
            let sources = crate::light::collect_sources(&scene, &|i| scene.objects[i].modifier).unwrap();
            Sources(scene, sources)
        }
    }

    impl RayTracer for Sources {
        fn trace(&self, origin: Vec3, direction: Vec3, _: &Request, _: u64) -> TracedRay {
            TracedRay { primary: RayRecord::missed(origin, direction), trace: Vec::new(), error: None }
        }
        fn scene(&self) -> &Scene {
            &self.0
        }
        fn sources(&self) -> &[LightSource] {
            &self.1
        }
        fn trace_to_source(&self, origin: Vec3, direction: Vec3, _: f64, _: usize, _: u64) -> TracedRay {
            self.trace(origin, direction, &Request::default(), 0)
        }
    }

    /// The default view (from the origin along +y, 45°) at 64 × 64.
    fn frame(view: View) -> Frame {
        let mut view = view;
        view.setup().unwrap();
        Frame::fit(view, &RpictOptions { x_resolution: 64, y_resolution: 64, ..RpictOptions::default() }, 0)
    }

    fn light(otype: ObjType, rgb: f64) -> Object {
        obj(otype, "m", None, &[rgb, rgb, rgb])
    }

    #[test]
    fn a_sphere_outline_is_the_hull_of_its_box() {
        let c = Vec3::new(0.3, 10.0, 0.2);
        let s = Sources::new(vec![light(ObjType::Light, 100.0), obj(ObjType::Sphere, "s", Some(0), &[c.x, c.y, c.z, 0.01])]);
        let f = frame(View::default());
        let poly = outline(&f.view, &s.1[0]).unwrap();
        // Seen obliquely: six corners, and all eight project inside them.
        assert_eq!(poly.len(), 6, "{poly:?}");
        let a = 0.7236 * 0.01;
        for k in 0..8 {
            let sign = |bit: usize| if k & bit != 0 { a } else { -a };
            let l = f.view.locate(c + Vec3::new(sign(1), sign(2), sign(4))).unwrap();
            let p = [l.x, l.y];
            let sides: Vec<f64> = (0..6)
                .map(|i| {
                    let (q, r) = (poly[i], poly[(i + 1) % 6]);
                    (r[0] - q[0]) * (p[1] - q[1]) - (r[1] - q[1]) * (p[0] - q[0])
                })
                .collect();
            assert!(sides.iter().all(|&d| d >= -1e-15) || sides.iter().all(|&d| d <= 1e-15), "corner {k} outside: {sides:?}");
        }
        // Seen straight along an axis, the corner taken for the nearest is
        // left out, so the outline is three corners of the near face and
        // one of the far face, as rpict's.
        let s = Sources::new(vec![light(ObjType::Light, 100.0), obj(ObjType::Sphere, "s", Some(0), &[0.0, 10.0, 0.0, 0.01])]);
        let poly = outline(&f.view, &s.1[0]).unwrap();
        assert_eq!(poly.len(), 4, "{poly:?}");
        let near = 2.0 * a / (10.0 - a) / (2.0 * 22.5f64.to_radians().tan());
        assert!(area(&poly) < near * near, "{} {}", area(&poly), near * near);
    }

    #[test]
    fn which_sources_are_drawn() {
        let mut o = RpictOptions { x_resolution: 64, y_resolution: 64, ..RpictOptions::default() };
        o.render.direct_visibility = true;
        let f = frame(View::default());
        let square = |y: f64, half: f64| vec![-half, y, -half, half, y, -half, half, y, half, -half, y, half];
        let drawn = |objects: Vec<Object>, o: &RpictOptions| {
            let s = Sources::new(objects);
            SourceDrawing::new(&s, &f, o, 1, false).map(|d| d.outlines.iter().map(|(i, _)| *i).collect::<Vec<_>>())
        };
        // A small polygon facing the view (its normal −y points back at the
        // origin) is drawn; seen from behind, or large, it is not; an illum
        // never is.
        let facing = square(10.0, 0.01);
        let small = vec![light(ObjType::Light, 100.0), obj(ObjType::Polygon, "p", Some(0), &facing)];
        assert_eq!(drawn(small.clone(), &o), Some(vec![0]));
        let behind: Vec<f64> = facing.chunks(3).rev().flatten().copied().collect();
        assert_eq!(drawn(vec![light(ObjType::Light, 100.0), obj(ObjType::Polygon, "p", Some(0), &behind)], &o), None);
        let big = square(10.0, 1.0);
        assert_eq!(drawn(vec![light(ObjType::Light, 100.0), obj(ObjType::Polygon, "p", Some(0), &big)], &o), None);
        assert_eq!(drawn(vec![light(ObjType::Illum, 100.0), obj(ObjType::Polygon, "p", Some(0), &facing)], &o), None);
        // A 0.5° sun ahead is drawn; not in a parallel view.
        let sun = vec![light(ObjType::Light, 1e6), obj(ObjType::Source, "sun", Some(0), &[0.1, 1.0, 0.05, 0.5])];
        assert_eq!(drawn(sun.clone(), &o), Some(vec![0]));
        let s = Sources::new(sun);
        let par = frame(View { vtype: b'l', horiz: 4.0, vert: 4.0, ..View::default() });
        assert!(SourceDrawing::new(&s, &par, &o, 1, false).is_none());
        // -dv-, -pd and -pm after a sequence's first frame draw nothing.
        assert_eq!(drawn(small.clone(), &RpictOptions { render: crate::render::RenderOptions { direct_visibility: false, ..o.render.clone() }, ..o.clone() }), None);
        assert_eq!(drawn(small.clone(), &RpictOptions { aperture: 0.1, ..o.clone() }), None);
        let blurred = RpictOptions { motion_blur: 0.5, ..o.clone() };
        assert_eq!(drawn(small.clone(), &blurred), Some(vec![0]), "the first frame is not blurred");
        let s = Sources::new(small);
        let second = Frame { number: 2, ..f.clone() };
        assert!(SourceDrawing::new(&s, &second, &blurred, 1, false).is_none());
    }

    #[test]
    fn silhouettes_go_round_the_box_anticlockwise_from_the_eye() {
        let sign = |k: usize, bit: usize| if k & bit != 0 { 1.0 } else { -1.0 };
        let corner = |k: usize| Vec3::new(sign(k, 1), sign(k, 2), sign(k, 4));
        for far in 0..8 {
            let s = silhouette(far);
            let mut all: Vec<usize> = s.to_vec();
            all.sort();
            let want: Vec<usize> = (0..8).filter(|&k| k != far && k != 7 - far).collect();
            assert_eq!(all, want, "far corner {far}");
            assert_eq!(s[0], want[0], "starts at the lowest corner");
            for i in 0..6 {
                let (a, b) = (s[i], s[(i + 1) % 6]);
                assert_eq!((a ^ b).count_ones(), 1, "{s:?}: neighbours differ in one axis");
                assert!(corner(a).cross(corner(b)).dot(corner(7 - far)) > 0.0, "{s:?}: anticlockwise");
            }
        }
        assert_eq!(silhouette(0), [1, 3, 2, 6, 4, 5]);
    }
}
