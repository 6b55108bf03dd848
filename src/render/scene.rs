//! A scene made ready to render: shapes in a BVH, materials decoded, light
//! sources found, and the modifier chains resolved as Radiance resolves them.

use crate::accel::Bvh;
use crate::error::{Error, Result};
use crate::light::{collect_sources, LightSource};
use crate::material::{Alternate, Aniso, Antimatter, Ashikhmin, Brdf, BrtdFunc, Dielectric, Emitter, EmitterKind, Glass, Material, Mirror, Mist, Model, Normal};
use crate::render::RenderOptions;
use crate::scene::modifiers::ModifierTable;
use crate::scene::{Class, ObjIndex, ObjType, Object, Scene};

/// How a modifier object shades.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shader {
    /// A decoded material (index into `RenderScene::materials`).
    Material(usize),
    /// A pure alias: shade with the target and its modifiers.
    Synonym(ObjIndex),
    /// A pattern, texture or mixture (index into `RenderScene::patterns.mods`).
    Pattern(usize),
}

pub struct RenderScene {
    pub scene: Scene,
    pub bvh: Bvh,
    pub sources: Vec<LightSource>,
    pub materials: Vec<Material>,
    /// Per object: how it shades as a modifier (None if never used as one).
    pub shaders: Vec<Option<Shader>>,
    /// Per object: the material that shades it as a surface (`findmaterial`).
    /// (Read through [`RenderScene::surface_material`]; 32 bits an
    /// object, `u32::MAX` for none.)
    surface_materials: Vec<u32>,
    pub options: RenderOptions,
    /// Header lines of the octree the scene came from (without FORMAT=).
    pub header: Vec<String>,
    /// Per object: a surface whose material stops every shadow ray not
    /// aimed at it (plastic, metal, rough trans, mirror, emitters).
    pub blocks_shadows: Vec<bool>,
    /// Does any surface bend rays (dielectric, interface)? Then a blocker
    /// behind it may not be on the shadow ray's path.
    pub has_refractors: bool,
    /// The modifiers some antimatter lists, sorted: their surfaces may be
    /// clipped, so rays crossing them count crossings and they are never
    /// certain shadow blockers.
    pub clippable: Vec<ObjIndex>,
    /// Those listed by the antimatters that are the materials of the
    /// scene's own surfaces (Radiance's `antimodlist`, made as it marks the
    /// sources): their surfaces are never cached as shadow blockers.
    pub antimods: Vec<ObjIndex>,
    /// The irradiance cache shared by all threads (`-ab` > 0).
    pub ambient: crate::ambient::AmbientCache,
    /// Which surfaces get an ambient calculation (`-ae/-ai`).
    pub ambient_set: crate::ambient::compute::AmbientSet,
    /// Patterns, textures and mixtures with their function files and data.
    pub patterns: crate::pattern::Patterns,
    /// Per source: the radiance a shadow ray aimed at it brings from its
    /// front when its material is a light or glow with no modifiers (so
    /// that shading it is only that colour), else None.
    pub plain_emitters: Vec<Option<crate::Color>>,
    /// Per source, the plane (unit normal, offset) of its polygon: what a
    /// sample certainly inside it needs of the shape (kept beside the
    /// source list rather than fetched from the hierarchy per sample).
    pub source_planes: Vec<Option<(crate::Vec3, f64)>>,
    /// The octree's cube (origin, size).
    pub cube: (crate::Vec3, f64),
    /// The photon maps `-ap` loaded (none: the usual calculation).
    pub photon_maps: crate::pmap::maps::PhotonMaps,
    /// This scene among all made by the process (from 1), so that a
    /// thread's per-scene state is never used for another.
    pub id: u64,
    /// Objects before this are the scene's own; after it, what its
    /// instances and meshes placed (their objects, materials and stand-ins).
    pub top_len: usize,
    /// The shadow cache as cast at setup, made on first use.
    shadow_cache: std::sync::OnceLock<crate::render::shadow_cache::ShadowCache>,
}

/// The last `RenderScene::id` given out.
static LAST_SCENE_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

fn not_built(obj: &Object, what: &str) -> Error {
    Error::unsupported(format!(
        "{}: {what} is not built yet ({} \"{}\")",
        obj.loc,
        obj.otype.name(),
        obj.name
    ))
}

/// Modifier names, for `lastmod`: the latest definition before an object.
struct ModifierNames<'a> {
    table: ModifierTable,
    scene: &'a Scene,
}

impl<'a> ModifierNames<'a> {
    fn new(scene: &'a Scene) -> Self {
        ModifierNames { table: ModifierTable::from_objects(&scene.objects), scene }
    }

    /// The modifier named `name` defined last before object `before`; `void` is None.
    fn lastmod(&self, before: ObjIndex, name: &str) -> Result<Option<ObjIndex>> {
        if name == "void" {
            return Ok(None);
        }
        match self.table.last_before(&self.scene.objects, before, name) {
            Some(i) => Ok(Some(i)),
            None => Err(self.scene.objects[before].error(format!("undefined modifier \"{name}\""))),
        }
    }
}

/// Radiance's `findmaterial`: the first material up an object's modifier
/// chain; a mixture whose own modifier is void counts as the material (so
/// `-oM` names it and it is opaque to `rayreject` and ambient occlusion).
pub fn find_material(scene: &Scene, obj: ObjIndex) -> Option<ObjIndex> {
    let names = ModifierNames::new(scene);
    find_material_with(scene, &names, obj)
}

fn find_material_with(scene: &Scene, names: &ModifierNames, obj: ObjIndex) -> Option<ObjIndex> {
    let mut m = scene.objects[obj].modifier;
    let mut guard = 0;
    while let Some(i) = m {
        guard += 1;
        if guard > scene.len() {
            return None;
        }
        let o = &scene.objects[i];
        match o.otype.class() {
            Class::Material => return Some(i),
            Class::Alias if !o.sargs.is_empty() => {
                match names.lastmod(i, &o.sargs[0]).ok().flatten() {
                    Some(t) if scene.objects[t].otype.class() == Class::Material => return Some(t),
                    Some(t) => m = Some(t),
                    None => return None,
                }
            }
            Class::Mixture if o.modifier.is_none() => return Some(i),
            _ => m = o.modifier,
        }
    }
    None
}

impl RenderScene {
    /// `cube`: the octree's cube (origin, size), which sets the ambient
    /// radius limits and the cache's tree.
    pub fn new(scene: Scene, options: RenderOptions, header: Vec<String>, cube: (crate::Vec3, f64)) -> Result<RenderScene> {
        let mut scene = scene;
        let top_len = scene.len();
        // Only polygons whose material emits can be light sources: the
        // others' arguments go as their shapes are made.
        let may_emit: Vec<bool> = {
            let names = ModifierNames::new(&scene);
            (0..top_len)
                .map(|i| {
                    scene.objects[i].otype == ObjType::Polygon
                        && find_material_with(&scene, &names, i).is_some_and(|m| scene.objects[m].otype.is_emitter())
                })
                .collect()
        };
        let shapes = crate::render::volumes::scene_shapes(&mut scene, &|i| may_emit.get(i).copied().unwrap_or(false))?;
        drop(may_emit);
        release_freed_memory();
        // The hierarchy before the per-object tables: its builder's working
        // memory is the peak of a big scene.
        scene.objects.shrink_to_fit();
        let bvh = Bvh::from_list(shapes);
        let names = ModifierNames::new(&scene);
        let mut prep = Preparer {
            scene: &scene,
            names: &names,
            materials: Vec::new(),
            shaders: vec![None; scene.len()],
            patterns: crate::pattern::Patterns::default(),
        };
        let mut surface_materials = vec![u32::MAX; scene.len()];
        for (i, o) in scene.objects.iter().enumerate() {
            if matches!(o.otype.class(), Class::Surface | Class::Volume) {
                prep.prepare_chain(o.modifier)?;
                surface_materials[i] = find_material_with(&scene, &names, i).map_or(u32::MAX, |m| m as u32);
            }
        }
        let Preparer { materials, shaders, patterns, .. } = prep;
        // Sources are the scene's own surfaces: Radiance never sees those
        // inside instances and meshes when it looks for sources.
        let material_of = |obj: ObjIndex| if obj < top_len { stored_material(surface_materials[obj]) } else { None };
        let sources = collect_sources(&scene, &material_of)?;
        // A polygon's vertices live on in its shape; only sources keep
        // their arguments (a million triangles would hold them twice).
        let mut is_source = vec![false; scene.len()];
        for s in &sources {
            is_source[s.obj] = true;
        }
        for (o, src) in scene.objects.iter_mut().zip(is_source) {
            if o.otype == ObjType::Polygon && !src {
                o.rargs = Vec::new();
            }
        }
        let ambient = crate::ambient::compute::cache_for(cube.0, cube.1, &options);
        let ambient_set = crate::ambient::compute::AmbientSet::new(&scene, &options.ambient_modifiers);
        let mut rs = RenderScene {
            scene,
            bvh,
            sources,
            materials,
            shaders,
            surface_materials,
            options,
            header,
            blocks_shadows: Vec::new(),
            has_refractors: false,
            clippable: Vec::new(),
            antimods: Vec::new(),
            ambient,
            ambient_set,
            patterns,
            plain_emitters: Vec::new(),
            source_planes: Vec::new(),
            photon_maps: Default::default(),
            cube,
            id: LAST_SCENE_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
            shadow_cache: std::sync::OnceLock::new(),
            top_len,
        };
        (rs.clippable, rs.antimods) = rs.antimatter_lists();
        let bv = rs.options.backface_visible;
        rs.blocks_shadows = (0..rs.scene.len())
            .map(|o| rs.surface_shader(o).is_some_and(|m| m.blocks_shadows(bv)) && !rs.may_be_clipped(o))
            .collect();
        rs.plain_emitters = rs.sources.iter().map(|src| rs.plain_emitter(src.obj)).collect();
        rs.source_planes = (rs.sources.iter())
            .map(|src| match rs.bvh.shape(src.obj) {
                Some(crate::geometry::Shape::Polygon(p)) => Some((p.normal, p.offset)),
                _ => None,
            })
            .collect();
        rs.has_refractors = (0..rs.scene.len())
            .any(|o| rs.surface_shader(o).is_some_and(|m| matches!(m.model, Model::Dielectric(_))));
        // Photon maps hold the light mirrors and prisms redirect: no
        // virtual sources (source.c, `photonMapping`).
        if rs.options.photon_maps.is_empty() && !rs.options.photon_tracing {
            crate::render::virtual_sources::mark_virtuals(&mut rs);
        }
        // Mist volumes name the sources they scatter, virtual ones too.
        for m in rs.materials.iter_mut() {
            if let Model::Mist(mist) = &mut m.model {
                mist.find_sources(&rs.scene.objects[m.obj], &rs.scene, &rs.sources);
            }
        }
        Ok(rs)
    }

    /// The modifiers any antimatter lists, and those the scene's own
    /// surfaces' antimatters list (`markclip`), each sorted.
    fn antimatter_lists(&self) -> (Vec<ObjIndex>, Vec<ObjIndex>) {
        let lists = |m: &Material| match &m.model {
            Model::Antimatter(a) => Some(a.mods.clone()),
            _ => None,
        };
        let union = |sets: &mut dyn Iterator<Item = Vec<ObjIndex>>| {
            let mut all: Vec<ObjIndex> = sets.flatten().collect();
            all.sort_unstable();
            all.dedup();
            all
        };
        let clippable = union(&mut self.materials.iter().filter_map(lists));
        if clippable.is_empty() {
            return (clippable, Vec::new());
        }
        let antimods = union(&mut (0..self.top_len)
            .filter(|&o| self.scene.objects[o].otype.class() == Class::Surface)
            .filter_map(|o| self.surface_shader(o).and_then(lists)));
        (clippable, antimods)
    }

    /// The modifier of surface `obj` when some antimatter lists it.
    #[inline]
    pub fn clippable_modifier(&self, obj: ObjIndex) -> Option<ObjIndex> {
        if self.clippable.is_empty() {
            return None;
        }
        self.scene.objects[obj].modifier.filter(|m| self.clippable.binary_search(m).is_ok())
    }

    /// May an antimatter clip surface `obj`?
    pub fn may_be_clipped(&self, obj: ObjIndex) -> bool {
        self.clippable_modifier(obj).is_some()
    }

    /// The decoded material of a modifier object, following pure aliases
    /// and the modifiers of patterns and textures (not mixtures).
    pub fn material_of_modifier(&self, mut m: ObjIndex) -> Option<&Material> {
        for _ in 0..=self.scene.len() {
            match self.shaders[m]? {
                Shader::Material(i) => return Some(&self.materials[i]),
                Shader::Synonym(t) => m = t,
                Shader::Pattern(p) if !self.patterns.mods[p].is_mixture() => m = self.scene.objects[m].modifier?,
                Shader::Pattern(_) => return None,
            }
        }
        None
    }

    /// The shadow cache cast from the sources (Radiance casts it when it
    /// marks the sources; we do on the first direct calculation).
    pub fn shadow_cache(&self) -> &crate::render::shadow_cache::ShadowCache {
        self.shadow_cache.get_or_init(|| crate::render::shadow_cache::ShadowCache::new(self))
    }

    /// What shading gives a shadow ray that meets source `s` with `rod`
    /// (its side), when that is only the plain colour of `plain_emitters`:
    /// from the front; from the back the full shading decides.
    pub fn plain_emission(&self, s: usize, rod: f64) -> Option<crate::Color> {
        self.plain_emitters[s].filter(|_| rod >= 0.0)
    }

    /// The colour of a surface's emitting material when that is all there
    /// is to shading a shadow ray aimed at it (Emitter::shade for a light
    /// or glow named directly, without patterns; spotlights test their
    /// cone). An illum counts too: a shadow ray aimed at it, as these are,
    /// sees its light, never its alternate.
    fn plain_emitter(&self, obj: ObjIndex) -> Option<crate::Color> {
        let Some(Shader::Material(i)) = self.shaders[self.scene.objects[obj].modifier?] else { return None };
        let m = &self.materials[i];
        match &m.model {
            Model::Emitter(e)
                if m.omod.is_none()
                    && e.spot.is_none()
                    && matches!(e.kind, EmitterKind::Light | EmitterKind::Glow | EmitterKind::Illum) =>
            {
                Some(e.color)
            }
            _ => None,
        }
    }

    /// The material of a surface object (Radiance's `findmaterial`, found
    /// at setup).
    #[inline]
    pub fn surface_material(&self, obj: ObjIndex) -> Option<ObjIndex> {
        stored_material(self.surface_materials[obj])
    }

    /// The material shading a surface, decoded.
    pub fn surface_shader(&self, obj: ObjIndex) -> Option<&Material> {
        self.scene.objects[obj].modifier.and_then(|m| self.material_of_modifier(m))
    }
}

/// A material as `surface_materials` stores it (`u32::MAX`: none).
#[inline]
fn stored_material(m: u32) -> Option<ObjIndex> {
    (m != u32::MAX).then_some(m as ObjIndex)
}

/// Return to the system the heap pages freed since loading began (the
/// dropped argument lists of a million polygons lie between live objects,
/// where `free` alone keeps them): peak memory is what big scenes run out of.
pub(crate) fn release_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only releases free pages of glibc's own heap.
    unsafe {
        libc::malloc_trim(0);
    }
}

struct Preparer<'a> {
    scene: &'a Scene,
    names: &'a ModifierNames<'a>,
    materials: Vec<Material>,
    shaders: Vec<Option<Shader>>,
    patterns: crate::pattern::Patterns,
}

impl Preparer<'_> {
    /// Prepare every modifier a surface's chain can reach.
    fn prepare_chain(&mut self, m: Option<ObjIndex>) -> Result<()> {
        let Some(m) = m else { return Ok(()) };
        if self.shaders[m].is_some() {
            return Ok(());
        }
        let o = &self.scene.objects[m];
        match o.otype.class() {
            Class::Alias => {
                if o.sargs.is_empty() {
                    let target = o.modifier.ok_or_else(|| o.error("bad alias"))?;
                    self.shaders[m] = Some(Shader::Synonym(target));
                    self.prepare_chain(Some(target))
                } else {
                    let Some(target) = self.names.lastmod(m, &o.sargs[0])? else {
                        return Err(o.error("alias of void"));
                    };
                    // An alias of an alias copies what that one copied
                    // (Radiance resolves aliases as it reads them).
                    let mut target = target;
                    for _ in 0..=self.scene.len() {
                        let t = &self.scene.objects[target];
                        if t.otype.class() != Class::Alias {
                            break;
                        }
                        let next = if t.sargs.is_empty() { t.modifier } else { self.names.lastmod(target, &t.sargs[0])? };
                        target = next.ok_or_else(|| o.error("alias of void"))?;
                    }
                    let t = &self.scene.objects[target];
                    if t.otype.class() == Class::Alias {
                        return Err(not_built(o, "an alias of an alias with a new modifier"));
                    }
                    if t.otype.class() != Class::Material {
                        return Err(not_built(t, t.otype.name()));
                    }
                    let i = self.material(target, o.modifier)?;
                    self.shaders[m] = Some(Shader::Material(i));
                    self.prepare_chain(o.modifier)
                }
            }
            Class::Material => {
                let i = self.material(m, o.modifier)?;
                self.shaders[m] = Some(Shader::Material(i));
                self.prepare_chain(o.modifier)
            }
            Class::Pattern | Class::Texture | Class::Mixture if crate::pattern::is_built(o.otype) => {
                let names = self.names;
                let lastmod = |name: &str| names.lastmod(m, name);
                let i = self.patterns.add(m, o, &lastmod)?;
                self.shaders[m] = Some(Shader::Pattern(i));
                if let Some(branches) = self.patterns.mods[i].branches() {
                    for b in branches {
                        self.prepare_chain(b)?;
                    }
                    if o.modifier.is_some() && branches.iter().any(|&b| self.chain_has_material(b)) {
                        return Err(o.error("inappropriate modifier"));
                    }
                }
                self.prepare_chain(o.modifier)
            }
            Class::Pattern | Class::Texture | Class::Mixture => Err(not_built(o, o.otype.name())),
            Class::Surface | Class::Volume => Err(o.error("illegal modifier")),
        }
    }

    /// Does shading with modifier `m` reach a material (so that a mixture
    /// of it shades rather than patterns)?
    fn chain_has_material(&self, m: Option<ObjIndex>) -> bool {
        let mut stack = vec![m];
        let mut steps = 0;
        while let Some(m) = stack.pop() {
            steps += 1;
            if steps > 4 * self.scene.len() + 4 {
                return false;
            }
            let Some(m) = m else { continue };
            match self.shaders[m] {
                Some(Shader::Material(_)) => return true,
                Some(Shader::Synonym(t)) => stack.push(Some(t)),
                Some(Shader::Pattern(p)) => {
                    let md = &self.patterns.mods[p];
                    if let Some([f, b]) = md.branches() {
                        stack.push(f);
                        stack.push(b);
                    }
                    stack.push(self.scene.objects[m].modifier);
                }
                None => {}
            }
        }
        false
    }

    /// Decode material object `obj` (whose arguments are used) with modifiers `omod`.
    fn material(&mut self, obj: ObjIndex, omod: Option<ObjIndex>) -> Result<usize> {
        let o = &self.scene.objects[obj];
        crate::scene::layout::check(o).map_err(|e| e.context(&o.loc))?;
        let bad = || o.error("bad number of arguments");
        let alternate = |names: &ModifierNames| -> Result<Alternate> {
            match o.sargs.len() {
                0 => Ok(Alternate::None),
                1 if o.sargs[0] == "void" => Ok(Alternate::Void),
                1 => Ok(Alternate::Modifier(
                    names.lastmod(obj, &o.sargs[0])?.ok_or_else(bad)?,
                )),
                _ => Err(bad()),
            }
        };
        let model = match o.otype {
            ObjType::Plastic | ObjType::Metal | ObjType::Trans => {
                if !o.sargs.is_empty() {
                    return Err(bad());
                }
                Model::Normal(Normal::new(o.otype, &o.rargs).ok_or_else(bad)?)
            }
            ObjType::Glass => Model::Glass(Glass::new(&o.rargs).ok_or_else(bad)?),
            ObjType::Dielectric | ObjType::Interface => {
                Model::Dielectric(Dielectric::new(o.otype, &o.rargs).ok_or_else(bad)?)
            }
            ObjType::Mirror => {
                if o.rargs.len() != 3 {
                    return Err(bad());
                }
                let alt = alternate(self.names)?;
                Model::Mirror(Mirror { color: crate::Color::new(o.rargs[0], o.rargs[1], o.rargs[2]), alternate: alt })
            }
            ObjType::Light | ObjType::Glow | ObjType::Illum | ObjType::Spotlight => {
                let alt = if o.otype == ObjType::Illum { alternate(self.names)? } else { Alternate::None };
                Model::Emitter(Emitter::new(o, alt).map_err(|e| e.context(&o.loc))?)
            }
            ObjType::Plastic2 | ObjType::Metal2 | ObjType::Trans2 => {
                Model::Aniso(Aniso::decode(obj, o, &mut self.patterns)?)
            }
            ObjType::Ashik2 => Model::Ashikhmin(Ashikhmin::decode(obj, o, &mut self.patterns)?),
            ObjType::Plasfunc
            | ObjType::Metfunc
            | ObjType::Transfunc
            | ObjType::Plasdata
            | ObjType::Metdata
            | ObjType::Transdata => Model::Brdf(Brdf::decode(obj, o, &mut self.patterns)?),
            ObjType::BRTDfunc => Model::BrtdFunc(BrtdFunc::decode(obj, o, &mut self.patterns)?),
            ObjType::WGMDfunc => {
                let (names, scene) = (self.names, self.scene);
                let main = o.modifier.map_or("void", |m| scene.objects[m].name.as_str());
                let lastmod = |name: &str| names.table.last_before(&scene.objects, obj, name);
                let w = crate::material::Wgmd::decode(obj, o, &mut self.patterns, main, &lastmod)?;
                for m in w.part_modifiers() {
                    self.prepare_chain(Some(m))?;
                }
                Model::Wgmd(w)
            }
            ObjType::Prism1 | ObjType::Prism2 => Model::Prism(crate::material::Prism::decode(obj, o, &mut self.patterns)?),
            ObjType::BSDF | ObjType::ABSDF => Model::Bsdf(crate::material::BsdfMaterial::decode(obj, o, &mut self.patterns)?),
            ObjType::Antimatter => {
                let (names, scene) = (self.names, self.scene);
                let lastmod = |name: &str| names.table.last_before(&scene.objects, obj, name);
                let a = Antimatter::decode(o, &lastmod)?;
                self.prepare_chain(a.face)?;
                Model::Antimatter(a)
            }
            ObjType::Mist => Model::Mist(Mist::decode(o)?),
            t => return Err(not_built(o, t.name())),
        };
        if let Model::Emitter(Emitter { alternate: Alternate::Modifier(a), .. })
        | Model::Mirror(Mirror { alternate: Alternate::Modifier(a), .. }) = &model
        {
            self.prepare_chain(Some(*a))?;
        }
        self.materials.push(Material { obj, model, omod, transparent: o.otype.is_transparent() });
        Ok(self.materials.len() - 1)
    }
}
