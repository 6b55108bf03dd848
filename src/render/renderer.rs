//! The renderer rtrace drives: a prepared scene answering rays on any
//! number of threads.

use std::cell::RefCell;

use crate::error::Result;
use crate::render::direct::DirectBuffers;
use crate::render::ray::Ray;
use crate::render::record::{RayTracer, Request, TracedRay};
use crate::render::scene::RenderScene;
use crate::render::trace::Tracer;
use crate::render::RenderOptions;
use crate::scene::Scene;
use crate::Vec3;

thread_local! {
    /// Each worker thread keeps its direct-lighting buffers between rays.
    static BUFFERS: RefCell<DirectBuffers> = RefCell::new(DirectBuffers::default());
}

pub struct Renderer {
    pub scene: RenderScene,
}

impl Renderer {
    pub fn new(scene: RenderScene) -> Renderer {
        Renderer { scene }
    }
}

/// Open an octree (ours or real oconv's, frozen or not) and prepare it.
pub fn open_tracer(octree_path: &str, options: &RenderOptions) -> Result<Renderer> {
    let oct = crate::io::octree::read_octree(octree_path)?;
    let cube = (oct.cube.origin, oct.cube.size);
    let rs = RenderScene::new(oct.scene, options.clone(), oct.header, cube)?;
    Ok(Renderer::new(rs))
}

/// rtrace's `-I` starts the ray this far out along the normal (rtrace.c).
const IRRADIANCE_OFFSET: f64 = 1.1e-4;
/// ... and pretends to hit a Lambertian surface at this distance.
const IRRADIANCE_HIT: f64 = 1e-5;

impl RayTracer for Renderer {
    fn trace(&self, origin: Vec3, direction: Vec3, request: &Request, seed: u64) -> TracedRay {
        let dir = direction.normalize();
        let mut tracer = Tracer::new(&self.scene, seed);
        tracer.cast_only = !request.shade;
        if request.trace {
            tracer.trace_log = Some(Vec::new());
            tracer.follow_sources = request.trace_shadow;
        }
        BUFFERS.with(|b| std::mem::swap(&mut tracer.buffers, &mut b.borrow_mut()));
        let mut r;
        if request.irradiance_at_point {
            r = Ray::primary(origin + dir * IRRADIANCE_OFFSET, -dir, 0.0);
            r.t = IRRADIANCE_HIT;
            r.unmirrored_length = IRRADIANCE_HIT;
            r.point = r.org + r.dir * IRRADIANCE_HIT;
            r.normal = -r.dir;
            r.rod = 1.0;
            tracer.shade_lambertian(&mut r);
        } else {
            let rmax = if request.limit_distance { direction.length() } else { 0.0 };
            r = Ray::primary(origin, dir, rmax);
            tracer.rayvalue(&mut r);
        }
        let primary = tracer.record_of(&r);
        let trace = tracer.trace_log.take().unwrap_or_default();
        BUFFERS.with(|b| std::mem::swap(&mut tracer.buffers, &mut b.borrow_mut()));
        TracedRay { primary, trace }
    }

    fn scene(&self) -> &Scene {
        &self.scene.scene
    }
}
