//! Virtual light sources for a scene (`-dr`, `-dp`; Radiance's
//! `markvirtuals`, `addvirtuals`, `vproject` and the pretest `vstestvis`):
//! every mirror or prism polygon or ring images every source it can relay
//! (a prism2 by each of its two redirections), and
//! each image again in the other mirrors, to `-dr` relays. An image that
//! no pretest ray from its mirror can see the source through is dropped;
//! one that every pretest ray sees unobstructed needs no shadow ray
//! followed through the mirror.

use crate::color::mean;
use crate::geometry::Shape;
use crate::light::virtual_source::{make_virtual, mirror_projection, Candidate, Projection, Relay};
use crate::light::{samples_of, SourceFlags};
use crate::material::{Alternate, Material, Model};
use crate::render::ray::{rtype, Ray};
use crate::render::record::FHUGE;
use crate::render::scene::RenderScene;
use crate::render::trace::Tracer;
use crate::scene::{Class, ObjIndex, ObjType};
use crate::{Vec3, FTINY};

/// The fewest pretest rays (`MINSAMPLES`).
const MIN_PRETEST_RAYS: i64 = 16;
/// Tries per pretest ray to find a point on the relay (`STESTMAX`).
const SEEKS_PER_RAY: i64 = 32;

/// Add the virtual sources of `rs`'s mirrors to its source list.
pub(crate) fn mark_virtuals(rs: &mut RenderScene) {
    let relays_left = rs.options.direct_relays;
    if relays_left <= 0 {
        return;
    }
    let relays = relays(rs);
    if relays.is_empty() {
        return;
    }
    for sn in (0..rs.sources.len()).rev() {
        add_virtuals(rs, &relays, sn, relays_left);
    }
}

/// A surface that relays sources and the material object that does it
/// (a mirror, prism1 or prism2).
struct Relaying {
    relay: Relay,
    by: ObjIndex,
    otype: ObjType,
}

impl Relaying {
    /// How many projections the material makes (`nproj`).
    fn projections(&self) -> usize {
        if self.otype == ObjType::Prism2 { 2 } else { 1 }
    }
}

/// The scene's own surfaces whose material relays sources (a mirror or a
/// prism, or an illum whose alternate is one: `vsmaterial`), in object
/// order. Only polygons and rings can: others are warned about.
fn relays(rs: &RenderScene) -> Vec<Relaying> {
    let mut out = Vec::new();
    for (i, o) in rs.scene.objects[..rs.top_len].iter().enumerate() {
        if o.otype.class() != Class::Surface || o.modifier.is_none() {
            continue;
        }
        let Some(m) = rs.surface_material(i) else { continue };
        let by = match rs.surface_shader(i).map(|s| &s.model) {
            Some(Model::Emitter(e)) if rs.scene.objects[m].otype == ObjType::Illum => match e.alternate {
                Alternate::Modifier(a) => a,
                _ => m,
            },
            _ => m,
        };
        let otype = rs.scene.objects[by].otype;
        if !matches!(otype, ObjType::Mirror | ObjType::Prism1 | ObjType::Prism2) {
            continue;
        }
        let relay = match rs.bvh.shape(i) {
            Some(Shape::Polygon(p)) => Relay::of_polygon(i, m, &p.vertices, p.normal, p.offset),
            Some(Shape::Triangle(t)) => Relay::of_polygon(i, m, &t.vertices, t.normal, t.offset),
            Some(Shape::Ring(r)) => Relay::of_ring(i, m, r.center, r.normal, r.r1),
            Some(_) => {
                crate::error::warning(format!("secondary sources not supported for {}", o.describe()));
                continue;
            }
            // A degenerate polygon or ring: no disk to relay through.
            None => continue,
        };
        out.push(Relaying { relay, by, otype });
    }
    out
}

/// The images of source `sn` in every relay, and theirs in turn, while
/// relays are left (`addvirtuals`).
fn add_virtuals(rs: &mut RenderScene, relays: &[Relaying], sn: usize, relays_left: i32) {
    if relays_left <= 0 || rs.sources[sn].flags.contains(SourceFlags::SKIP) {
        return;
    }
    for r in relays {
        let relay = &r.relay;
        // A surface does not image itself (`vproject`).
        if relay.obj == rs.sources[sn].obj {
            continue;
        }
        for n in 0..r.projections() {
            let Some(proj) = projection(rs, r, sn, n) else { continue };
            if proj.is_identity() {
                // Radiance's makevsrc answers source 0 for a projection
                // that changes nothing, and vproject then images source 0
                // again with the relays left: its images are made twice
                // and light twice. Real rtrace's numbers are kept.
                add_virtuals(rs, relays, 0, relays_left - 1);
                continue;
            }
            let Some(mut candidate) = make_virtual(relay, &rs.sources, sn, &proj, n) else { continue };
            let flags = pretest(rs, relay, &candidate, sn);
            if flags.contains(SourceFlags::SKIP) {
                continue;
            }
            candidate.source.flags = flags;
            rs.sources.push(candidate.source);
            rs.plain_emitters.push(None);
            rs.source_planes.push(None);
            add_virtuals(rs, relays, rs.sources.len() - 1, relays_left - 1);
        }
    }
}

/// Projection `n` of source `sn` by a relay (`vproj`).
fn projection(rs: &RenderScene, r: &Relaying, sn: usize, n: usize) -> Option<Projection> {
    let src = &rs.sources[sn];
    if r.otype == ObjType::Mirror {
        return mirror_projection(&r.relay, src);
    }
    let Some(Material { model: Model::Prism(prism), .. }) = rs.material_of_modifier(r.by) else { return None };
    prism.projection(&mut Tracer::new(rs, 0), &r.relay, src, n)
}

/// Radiance's pretest of an image (`vstestvis`, `-dp` rays per steradian
/// of the relay disk as seen from the source): shadow rays from random
/// points of the relay toward source `sn`. None reaching it: the image is
/// skipped; all reaching it unobstructed: its shadow rays need not be
/// followed past the relay; else (or when the relay is too hard to hit)
/// the flags stay.
fn pretest(rs: &RenderScene, relay: &Relay, candidate: &Candidate, sn: usize) -> SourceFlags {
    let flags = candidate.source.flags;
    let density = f64::from(rs.options.virtual_pretest_density);
    if density <= 0.0 {
        return flags;
    }
    let Some(shape) = rs.bvh.shape(relay.obj) else { return flags };
    let (oc, or2) = (candidate.disk_center, candidate.disk_radius2);
    let parent = &rs.sources[sn];
    let rays = if parent.flags.contains(SourceFlags::DISTANT) {
        let cube = rs.cube.1;
        (32.0 * or2 / (cube * cube) * density + 0.5) as i64
    } else {
        let d = (parent.center - oc).length_squared();
        let steradians = if d <= FTINY { 2.0 * std::f64::consts::PI } else { 2.0 * std::f64::consts::PI * (1.0 - (1.0 / (1.0 + or2 / d)).sqrt()) };
        (steradians * density + 0.5) as i64
    }
    .max(MIN_PRETEST_RAYS);
    let radius = or2.sqrt();
    let mut tracer = Tracer::new(rs, 931 * sn as u64 + 5827);
    let (mut seeks, mut ok, mut hits) = (0, 0, 0);
    let (mut samples, mut cells) = (Vec::new(), Vec::new());
    for k in 0..rays {
        // A random point of the relay: one unit in front of its plane
        // within the disk's bounding cube, straight back onto the surface.
        let point = loop {
            if seeks >= rays * SEEKS_PER_RAY {
                return flags; // too small a target
            }
            seeks += 1;
            let offset = Vec3::new(tracer.uniform(), tracer.uniform(), tracer.uniform()).map(|x| radius * (1.0 - 2.0 * x));
            let org = oc + offset + relay.normal * (1.0 - offset.dot(relay.normal));
            if let Some(t) = shape.intersect(org, -relay.normal, FHUGE) {
                break org - relay.normal * t;
            }
        };
        samples.clear();
        let mut rand = || tracer.uniform();
        samples_of(&rs.sources, sn, point, 1.0, &rs.options, &mut rand, &mut cells, &mut samples);
        let Some(s) = samples.get(k as usize % samples.len().max(1)) else { continue };
        let mut sr = Ray::primary(point, s.dir, 0.0);
        (sr.rtype, sr.crtype, sr.source) = (rtype::SHADOW, rtype::SHADOW, Some(sn));
        let mut potential = sr.clone();
        tracer.source_value(&mut potential);
        let d = mean(potential.value);
        if d <= FTINY {
            continue;
        }
        ok += 1;
        tracer.rayvalue(&mut sr);
        let d1 = mean(sr.value);
        if d1 > FTINY {
            if d - d1 > FTINY {
                return flags; // a transmitter in the way
            }
            hits += 1;
        }
        if hits > 0 && hits < ok {
            return flags; // partly occluded: shadow rays must be followed
        }
    }
    if hits == 0 {
        return flags | SourceFlags::SKIP;
    }
    SourceFlags(flags.0 & !SourceFlags::FOLLOW.0)
}
