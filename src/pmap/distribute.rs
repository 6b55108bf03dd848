//! Photon distribution (pmap.c `distribPhotons`, `preComputeGlobal`):
//! integrate the sources' flux, then in each of `-n` threads emit photons
//! in two passes — a prepass of a fraction (`-apD`) of the smallest target
//! that is repeated, doubled, while a map is still empty, then a main pass
//! sized from what the prepass stored, each map keeping photons with the
//! probability that meets its target — and finally scale the photons' flux
//! by the total flux per emitted photon and build each map. A precomputed
//! global map then replaces its photons by density estimates at a fraction
//! (`-apP`) of them.

use super::build::build_map;
use super::density::LoadedMap;
use super::emit::{Emission, Port, SourceEmitter};
use super::file::PhotonMapFile;
use super::random::Rand48;
use super::scatter::{Heap, PhotonTracer, Rngs};
use super::{Photon, PmapType};
use crate::ambient::compute::AmbientSet;
use crate::color::mean;
use crate::io::picture::rgbe_f32;
use crate::render::scene::RenderScene;
use crate::render::trace::Tracer;
use crate::{Color, Error, Result, FTINY};

/// Initial generator states (pmaprand.c, pmapdata.c).
const PART_STATE: [u16; 3] = [47717, 5519, 21521];
const EMIT_STATE: [u16; 3] = [33997, 59693, 11003];
const COUNT_STATE: [u16; 3] = [17077, 4111, 48907];
const MEDIUM_STATE: [u16; 3] = [25247, 7507, 33797];
const SCATTER_STATE: [u16; 3] = [21863, 45191, 5099];
const ROULETTE_STATE: [u16; 3] = [10243, 39829, 9433];
const MAP_STATE: [u16; 3] = [10243, 39829, 9433];

/// One map to make.
#[derive(Clone, Debug, PartialEq)]
pub struct MapRequest {
    pub kind: PmapType,
    pub file: String,
    pub target: u64,
    /// Precomputed maps: the bandwidth of their density estimates.
    pub gather: usize,
}

/// Distribution settings (mkpmap's options).
#[derive(Clone, Debug)]
pub struct Settings {
    pub seed: u16,
    pub threads: usize,
    pub pre_distrib: f64,
    pub max_pre_passes: u32,
    pub max_bounce: i32,
    pub max_dist: f64,
    pub pdf_samples: f64,
    pub srcsizerat: f64,
    pub final_gather: f64,
    pub backface_visible: bool,
    /// `-api`/`-apI` regions of interest.
    pub regions: Vec<super::scatter::Region>,
    /// `-aps`/`-apS`: antimatter sensor materials (found in the scene).
    pub sensors: Vec<usize>,
}

/// What one thread brings back.
struct ThreadResult {
    heaps: Vec<Heap>,
    emitted: u64,
}

/// A photon port as mkpmap's options name it: the surface and its
/// orientation flags (1 forward, 2 backward, 3 both).
#[derive(Clone, Debug)]
pub struct PortSpec {
    pub obj: usize,
    pub flags: u8,
}

/// A port's object with its vertices (a polygon's arguments go once its
/// shape is made; the shape keeps them).
fn port_object(rs: &RenderScene, obj: usize) -> crate::scene::Object {
    let mut o = rs.scene.objects[obj].clone();
    if o.otype == crate::scene::ObjType::Polygon && o.rargs.is_empty() {
        if let Some(crate::geometry::Shape::Polygon(p)) = rs.bvh.shape(obj) {
            o.rargs = p.vertices.iter().flat_map(|v| [v.x, v.y, v.z]).collect();
        }
    }
    o
}

/// The sources ready to emit: each distant source once per port when there
/// are ports (local sources then once per port as well, as Radiance's
/// loop does, each carrying its share of the flux).
fn emitters(rs: &RenderScene, srcsizerat: f64, ports: &[PortSpec]) -> Result<Vec<SourceEmitter>> {
    let mut out = Vec::new();
    let port_sources: Vec<(PortSpec, crate::light::source::LightSource)> = ports
        .iter()
        .map(|p| crate::light::source::port_source(&port_object(rs, p.obj)).map(|s| (p.clone(), s)))
        .collect::<Result<_>>()?;
    for (i, src) in rs.sources.iter().enumerate() {
        if src.virtual_of.is_some() {
            continue;
        }
        let m = &rs.scene.objects[src.material];
        let pattern = rs.materials.iter().find(|mat| mat.obj == src.material).and_then(|mat| mat.omod);
        let a = &m.rargs;
        if a.len() < 3 {
            return Err(Error::user(format!("{}: bad number of arguments", m.name)));
        }
        let color = Color::new(a[0], a[1], a[2]);
        let reach = if m.otype == crate::scene::ObjType::Glow { a.get(3).copied().unwrap_or(0.0) } else { 0.0 };
        let make = |port| {
            SourceEmitter::new(i, src, color, reach, srcsizerat, rs.cube, port).map(|mut e| {
                e.pattern = pattern;
                e
            })
        };
        if port_sources.is_empty() {
            out.push(make(None)?);
        }
        for (spec, ps) in &port_sources {
            let port = Port::new(spec.obj, ps, spec.flags, srcsizerat, rs.cube.1);
            out.push(make(Some((port, ps.area)))?);
        }
    }
    Ok(out)
}

/// Distribute photons for `requests` and build their maps; `command` is
/// the header's command line.
pub fn distribute(rs: &RenderScene, requests: &[MapRequest], s: &Settings, ports: &[PortSpec], command: &str) -> Result<Vec<PhotonMapFile>> {
    if requests.is_empty() {
        return Err(Error::user("no photon maps specified"));
    }
    let emitters = emitters(rs, s.srcsizerat, ports)?;
    if emitters.is_empty() {
        crate::error::warning("no light sources found");
        return Err(Error::user("no light sources in distribPhotons"));
    }
    let threads = s.threads.max(1);
    for r in requests {
        if r.target / threads as u64 == 0 {
            return Err(Error::internal("no photons to distribute in distribPhotons"));
        }
    }
    // Flux integration, with the parent's generators.
    let mut part = Rand48::seeded(PART_STATE, 0);
    let mut emit = Rand48::seeded(EMIT_STATE, 0);
    let mut e = Emission::default();
    let mut total_flux = 0.0;
    let mut tracer = Tracer::new(rs, 0);
    for em in &emitters {
        for p in 0..em.partitions() {
            em.init(p, &mut part, &mut emit, s.pdf_samples, &mut e, &mut tracer);
            total_flux += mean(e.flux);
        }
    }
    if total_flux < FTINY {
        return Err(Error::user("zero flux from light sources"));
    }
    let ambient_set = AmbientSet::new(&rs.scene, &rs.options.ambient_modifiers);
    let results: Vec<Result<ThreadResult>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|proc| {
                let (emitters, ambient_set) = (&emitters, &ambient_set);
                scope.spawn(move || run_thread(rs, requests, s, emitters, ambient_set, proc, threads, total_flux))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap_or_else(|_| Err(Error::internal("photon distribution thread failed")))).collect()
    });
    let mut emitted = 0u64;
    let mut photons: Vec<Vec<Photon>> = vec![Vec::new(); requests.len()];
    for r in results {
        let r = r?;
        emitted += r.emitted;
        for (i, h) in r.heaps.into_iter().enumerate() {
            photons[i].extend(h.photons);
        }
    }
    let flux_per_photon = total_flux / emitted.max(1) as f64;
    let mut maps = Vec::new();
    for (req, ph) in requests.iter().zip(photons) {
        if ph.is_empty() {
            return Err(Error::internal(format!("empty {} photon map", req.kind.name())));
        }
        let mut map = build_map(req.kind, command.to_string(), ph, Some(flux_per_photon));
        if req.kind == PmapType::PreComp {
            map = precompute(map, req.gather, s, command)?;
        }
        maps.push(map);
    }
    Ok(maps)
}

#[allow(clippy::too_many_arguments)]
fn run_thread(
    rs: &RenderScene,
    requests: &[MapRequest],
    s: &Settings,
    emitters: &[SourceEmitter],
    ambient_set: &AmbientSet,
    proc: usize,
    threads: usize,
    total_flux: f64,
) -> Result<ThreadResult> {
    let seed = |k: usize| s.seed.wrapping_add(((proc + k) % threads) as u16);
    let rngs = Rngs {
        medium: Rand48::seeded(MEDIUM_STATE, seed(3)),
        part: Rand48::seeded(PART_STATE, s.seed.wrapping_add(proc as u16)),
        emit: Rand48::seeded(EMIT_STATE, seed(1)),
        count: Rand48::seeded(COUNT_STATE, seed(2)),
        scatter: Rand48::seeded(SCATTER_STATE, seed(4)),
        roulette: Rand48::seeded(ROULETTE_STATE, seed(5)),
    };
    let heaps = requests
        .iter()
        .map(|r| Heap { kind: r.kind, target: r.target / threads as u64, ratio: 1.0, rng: Rand48::seeded(MAP_STATE, s.seed), photons: Vec::new() })
        .collect();
    let mut pt = PhotonTracer {
        tracer: Tracer::new(rs, 1 + proc as u64),
        rngs,
        heaps,
        max_bounce: s.max_bounce,
        ambient_set,
        backface_visible: s.backface_visible,
        regions: &s.regions,
        sensors: &s.sensors,
    };
    let mut pre_distrib = s.pre_distrib;
    let (mut pass, mut pre_passes) = (0, 0u32);
    let mut emitted = 0u64;
    let mut e = Emission::default();
    loop {
        let num_emit;
        if pass == 0 {
            pre_passes += 1;
            if pre_passes > s.max_pre_passes {
                let mut msg = format!("proc {proc}: too many prepasses");
                for h in &pt.heaps {
                    if h.photons.is_empty() {
                        msg += &format!(", no {} photons stored", h.kind.name());
                    }
                }
                return Err(Error::user(msg));
            }
            num_emit = pt.heaps.iter().map(|h| h.target as f64).fold(f64::INFINITY, f64::min) * pre_distrib;
        } else {
            let mut max_ratio = 0f64;
            for h in &mut pt.heaps {
                h.ratio = h.target as f64 / h.photons.len() as f64 - 1.0;
                if h.ratio <= FTINY {
                    return Err(Error::internal(format!("{} photon map overflow in prepass, reduce -apD", h.kind.name())));
                }
                max_ratio = max_ratio.max(h.ratio);
            }
            for h in &mut pt.heaps {
                h.ratio /= max_ratio;
            }
            num_emit = emitted as f64 * max_ratio;
            if num_emit < FTINY {
                break;
            }
        }
        for em in emitters {
            for p in 0..em.partitions() {
                em.init(p, &mut pt.rngs.part, &mut pt.rngs.emit, s.pdf_samples, &mut e, &mut pt.tracer);
                let part_num = num_emit * mean(e.flux) / total_flux;
                let mut count = part_num as u64;
                if pt.rngs.count.next() < part_num - count as f64 {
                    count += 1;
                }
                emitted += count;
                for _ in 0..count {
                    let ph = em.emit(p, &mut e, &mut pt.rngs.part, &mut pt.rngs.emit, s.max_dist);
                    pt.trace(ph.org, ph.dir, ph.color, ph.rmax, em.src_index, em.port.as_ref().map(|p| p.obj))?;
                }
            }
        }
        if pt.heaps.iter().any(|h| h.photons.is_empty()) {
            pre_distrib *= 2.0;
        } else {
            pass += 1;
        }
        if pass >= 2 {
            break;
        }
    }
    Ok(ThreadResult { heaps: pt.heaps, emitted })
}

/// Replace a built global map's photons by the irradiance at a stratified
/// random fraction of them (`preComputeGlobal`). Radiance stores these
/// through the map's keeping probability again (1 when it is the only map);
/// here every one is kept.
fn precompute(map: PhotonMapFile, gather: usize, s: &Settings, command: &str) -> Result<PhotonMapFile> {
    let n = map.photons.len();
    let num = (s.final_gather * n as f64) as usize;
    let mut rng = Rand48::seeded(MAP_STATE, s.seed);
    let mut normal_rng = Rand48::seeded(SCATTER_STATE, s.seed);
    // The photons as a global map: density estimates, not nearest photons.
    let source = LoadedMap::new(PhotonMapFile { kind: PmapType::Global, ..map }, String::new(), gather.min(n.saturating_sub(1)).max(1), 0.0);
    let mut out = Vec::with_capacity(num);
    for i in 0..num {
        let idx = ((i as f64 + rng.next()) / s.final_gather) as usize;
        let p = source.file.photons[idx.min(n - 1)];
        let normal = p.norm.map(|c| c as f64 / 127.0);
        let pos = p.pos.map(|c| c as f64);
        let mut random = || normal_rng.next();
        let irr = source.irradiance(pos, normal, false, &mut random);
        out.push(Photon {
            pos: p.pos,
            norm: normal.map(|c| (127.0 * c) as i8),
            flags: 0,
            flux: rgbe_f32(irr),
            primary: 0,
        });
    }
    if out.is_empty() {
        return Err(Error::internal("empty precomp photon map"));
    }
    Ok(build_map(PmapType::PreComp, command.to_string(), out, None))
}
