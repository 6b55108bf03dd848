//! The renderer rtrace drives: a prepared scene answering rays on any
//! number of threads.

use std::cell::RefCell;
use std::sync::Mutex;

use crate::error::Result;
use crate::io::ambient_file::AmbientFile;
use crate::render::direct::DirectBuffers;
use crate::render::ray::{rtype, Ray};
use crate::render::record::{RayRecord, RayTracer, Request, TracedRay};
use crate::render::scene::RenderScene;
use crate::render::trace::Tracer;
use crate::render::RenderOptions;
use crate::scene::Scene;
use crate::{Color, Vec3};

thread_local! {
    /// Each worker thread keeps its direct-lighting buffers between rays.
    static BUFFERS: RefCell<Option<Box<DirectBuffers>>> = const { RefCell::new(None) };
}

pub struct Renderer {
    pub scene: RenderScene,
    /// `-af`: the ambient file the cache loads from and saves to.
    ambient_file: Option<Mutex<AmbientFile>>,
}

/// Save new ambient records once this many are waiting (as Radiance's
/// ambient file buffer does), picking up other processes' records then.
const AMBIENT_SYNC_RECORDS: usize = crate::io::ambient_file::FLUSH_RECORDS;

impl Renderer {
    pub fn new(scene: RenderScene) -> Renderer {
        Renderer { scene, ambient_file: None }
    }

    /// Write the cache's new records to the ambient file and add those
    /// other processes wrote meanwhile. With `wait` false, skip it if
    /// another thread is already doing so.
    fn sync_ambient(&self, wait: bool) -> Result<()> {
        let Some(file) = &self.ambient_file else { return Ok(()) };
        let mut file = if wait {
            file.lock().unwrap_or_else(|p| p.into_inner())
        } else {
            match file.try_lock() {
                Ok(f) => f,
                Err(_) => return Ok(()),
            }
        };
        for rec in self.scene.ambient.drain_new() {
            file.push(&rec);
        }
        for rec in file.sync()? {
            self.scene.ambient.add_loaded(rec);
        }
        Ok(())
    }
}

/// Open an octree (ours or real oconv's, frozen or not) and prepare it,
/// loading the ambient file's records into the cache when `-af` names one.
pub fn open_tracer(octree_path: &str, options: &RenderOptions) -> Result<Renderer> {
    let oct = crate::io::octree::read_octree_scene(octree_path)?;
    let cube = (oct.cube.origin, oct.cube.size);
    let mut rs = RenderScene::new(oct.scene, options.clone(), oct.header, cube)?;
    if !options.photon_maps.is_empty() {
        rs.photon_maps = crate::pmap::maps::PhotonMaps::load(
            &options.photon_maps,
            Some(octree_path),
            options.photon_max_radius,
            options.ambient_bounces,
        )?;
    }
    let mut renderer = Renderer::new(rs);
    if let Some(path) = &options.ambient_file {
        if renderer.scene.ambient.enabled() && options.ambient_bounces > 0 {
            let (file, records) = AmbientFile::open(path, options, octree_path)?;
            for rec in records {
                renderer.scene.ambient.add_loaded(rec);
            }
            renderer.ambient_file = Some(Mutex::new(file));
        }
    }
    Ok(renderer)
}

/// Save the ambient file when the process is interrupted or terminated,
/// then exit as Radiance does on a signal (`prog: signal - Name`, exit 3).
pub fn save_on_signal(renderer: &'static Renderer) -> Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    if renderer.ambient_file.is_none() {
        return Ok(());
    }
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
        .map_err(|e| crate::Error::io("cannot catch signals", &e))?;
    std::thread::Builder::new()
        .name("ambient-save".into())
        .spawn(move || {
            if let Some(sig) = signals.forever().next() {
                let _ = renderer.sync_ambient(true);
                let name = match sig {
                    SIGINT => "Interrupt",
                    SIGTERM => "Terminate",
                    _ => "Hangup",
                };
                eprintln!("{}: signal - {name}", crate::error::progname());
                std::process::exit(3);
            }
        })
        .map_err(|e| crate::Error::io("cannot start the signal thread", &e))?;
    Ok(())
}

/// rtrace's `-I` starts the ray this far out along the normal (rtrace.c).
const IRRADIANCE_OFFSET: f64 = 1.1e-4;
/// ... and pretends to hit a Lambertian surface at this distance.
const IRRADIANCE_HIT: f64 = 1e-5;

impl Renderer {
    /// Run `shoot` on a tracer that holds this thread's buffers and report
    /// the ray it returns (with the trace log and any fatal error).
    fn traced(&self, request: &Request, seed: u64, shoot: impl FnOnce(&mut Tracer) -> Ray) -> TracedRay {
        let (primary, trace, error) = self.traced_with(request, seed, shoot, |tracer, r| tracer.record_of(r));
        TracedRay { primary, trace, error }
    }

    /// As [`Renderer::traced`], reporting what `report` makes of the ray.
    fn traced_with<T>(
        &self,
        request: &Request,
        seed: u64,
        shoot: impl FnOnce(&mut Tracer) -> Ray,
        report: impl FnOnce(&Tracer, &Ray) -> T,
    ) -> (T, Vec<RayRecord>, Option<crate::Error>) {
        // The thread's buffers (fresh ones when a ray is traced inside another).
        let buffers = BUFFERS.with(|b| b.borrow_mut().take()).unwrap_or_default();
        let mut tracer = Tracer::with_buffers(&self.scene, seed, buffers);
        tracer.cast_only = !request.shade;
        if request.trace {
            tracer.trace_log = Some(Vec::new());
            tracer.follow_sources = request.trace_shadow;
        }
        let r = shoot(&mut tracer);
        let primary = report(&tracer, &r);
        let trace = tracer.trace_log.take().unwrap_or_default();
        let error = tracer.fatal.take();
        if let Some(ev) = tracer.eval.take() {
            tracer.buffers.eval_state = ev.suspend();
        }
        crate::render::ray_count::add(tracer.rays.get());
        let buffers = tracer.into_buffers();
        BUFFERS.with(|b| *b.borrow_mut() = Some(buffers));
        if self.ambient_file.is_some() && self.scene.ambient.new_count() >= AMBIENT_SYNC_RECORDS {
            if let Err(e) = self.sync_ambient(false) {
                crate::error::warning(e);
            }
        }
        (primary, trace, error)
    }
}

/// The primary ray of a request, traced (rtrace's input rays, rpict's
/// pixels): from `origin` along unit `dir`, `direction` as given.
fn shoot_primary(tracer: &mut Tracer, origin: Vec3, direction: Vec3, dir: Vec3, request: &Request) -> Ray {
    if request.irradiance_at_point {
        let mut r = Ray::primary(origin + dir * IRRADIANCE_OFFSET, -dir, 0.0);
        crate::render::medium::set_global(&mut r, tracer.options());
        r.t = IRRADIANCE_HIT;
        r.unmirrored_length = IRRADIANCE_HIT;
        r.point = r.org + r.dir * IRRADIANCE_HIT;
        r.normal = -r.dir;
        r.rod = 1.0;
        tracer.shade_lambertian(&mut r);
        r
    } else {
        let rmax = if request.limit_distance { direction.length() } else { 0.0 };
        let mut r = Ray::primary(origin, dir, rmax);
        crate::render::medium::set_global(&mut r, tracer.options());
        tracer.rayvalue(&mut r);
        r
    }
}

impl RayTracer for Renderer {
    fn trace(&self, origin: Vec3, direction: Vec3, request: &Request, seed: u64) -> TracedRay {
        let dir = direction.normalize();
        self.traced(request, seed, |tracer| shoot_primary(tracer, origin, direction, dir, request))
    }

    fn trace_value(&self, origin: Vec3, direction: Vec3, request: &Request, seed: u64) -> Result<(Color, f64)> {
        let dir = direction.normalize();
        let shoot = |tracer: &mut Tracer| shoot_primary(tracer, origin, direction, dir, request);
        match self.traced_with(request, seed, shoot, |_, r| (r.value, r.effective_length())) {
            (_, _, Some(e)) => Err(e),
            (value, _, None) => Ok(value),
        }
    }

    fn trace_to_source(&self, origin: Vec3, direction: Vec3, rmax: f64, source: usize, seed: u64) -> TracedRay {
        let request = Request { shade: true, ..Request::default() };
        self.traced(&request, seed, |tracer| {
            let mut r = Ray::primary(origin, direction, rmax);
            crate::render::medium::set_global(&mut r, tracer.options());
            (r.rtype, r.crtype) = (rtype::SHADOW, rtype::SHADOW);
            r.source = Some(source);
            tracer.rayvalue(&mut r);
            r
        })
    }

    fn sources(&self) -> &[crate::light::LightSource] {
        &self.scene.sources
    }

    fn scene(&self) -> &Scene {
        &self.scene.scene
    }

    fn finish(&self) -> Result<()> {
        self.sync_ambient(true)
    }
}
