//! Instances and meshes: surfaces held in another octree or a mesh file and
//! placed by a transform (Radiance's `o_instance`, `o_mesh`). A ray is
//! carried into the volume's own coordinates, intersected with what it
//! holds, and the hit carried back: its point, normal, the perturbation a
//! mesh's vertex normals give, its (u, v), and the object that shades it,
//! with the transform patterns then use (Radiance's `ro` and `rox`).

use std::sync::Arc;

use crate::accel::bvh::{Bvh, HitRules};
use crate::accel::boxtree::{BoxTree, Visit};
use crate::mesh::{triangle, Mesh};
use crate::scene::transform::{parse_full, FullTransform, Transform};
use crate::scene::{ObjIndex, Object};
use crate::error::warning;
use crate::{Result, Vec3};

/// Where a volume sits: its transform (object to world) and inverse, both
/// with positive scale (a mirroring transform keeps its matrix).
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    pub xf: FullTransform,
}

impl Placement {
    /// The transform in an instance's or mesh's string arguments after the
    /// file name (`fullxf`).
    pub fn of(obj: &Object) -> Result<Placement> {
        if obj.sargs.is_empty() {
            return Err(obj.error("bad # of arguments"));
        }
        let args = &obj.sargs[1..];
        let (mut xf, used) = parse_full(args);
        if used != args.len() || xf.forward.scale == 0.0 || !xf.forward.scale.is_finite() {
            return Err(obj.error("bad transform"));
        }
        if xf.forward.scale < 0.0 {
            xf.forward.scale = -xf.forward.scale;
            xf.inverse.scale = -xf.inverse.scale;
        }
        Ok(Placement { xf })
    }

    /// A world ray in the volume's coordinates: origin and unit direction
    /// (the direction mapped and divided by the inverse scale) and a
    /// distance limit.
    fn to_local(&self, org: Vec3, dir: Vec3, tmax: f64) -> (Vec3, Vec3, f64) {
        let b = &self.xf.inverse;
        (b.point(org), b.vector(dir) / b.scale, tmax * b.scale)
    }

    /// Transform `then` applied after this one (a volume inside another).
    fn within(&self, outer: &Placement) -> Placement {
        Placement {
            xf: FullTransform { forward: self.xf.forward.then(&outer.xf.forward), inverse: outer.xf.inverse.then(&self.xf.inverse) },
        }
    }

    /// World bounds of a local box: its eight corners mapped.
    fn bounds(&self, (lo, hi): (Vec3, Vec3)) -> (Vec3, Vec3) {
        let mut out = (Vec3::INFINITY, Vec3::NEG_INFINITY);
        for i in 0..8 {
            let c = Vec3::new(
                if i & 1 != 0 { hi.x } else { lo.x },
                if i & 2 != 0 { hi.y } else { lo.y },
                if i & 4 != 0 { hi.z } else { lo.z },
            );
            let p = self.xf.forward.point(c);
            out = (out.0.min(p), out.1.max(p));
        }
        out
    }

    pub fn forward(&self) -> &Transform {
        &self.xf.forward
    }

    pub fn inverse(&self) -> &Transform {
        &self.xf.inverse
    }
}

/// The space a hit's patterns are evaluated in (Radiance's `rox`): world
/// coordinates, or those of the instance or mesh whose own materials shade
/// it.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Space {
    #[default]
    World,
    Of(Arc<Placement>),
}

impl Space {
    pub fn placement(&self) -> Option<&Placement> {
        match self {
            Space::World => None,
            Space::Of(p) => Some(p),
        }
    }

    /// This space (of a hit inside `outer`) as seen from outside `outer`.
    fn within(&self, outer: &Arc<Placement>) -> Space {
        match self {
            Space::World => Space::Of(outer.clone()),
            Space::Of(inner) => Space::Of(Arc::new(inner.within(outer))),
        }
    }
}

/// A hit inside an instance or mesh, in world coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeHit {
    pub t: f64,
    /// The object whose modifiers shade the hit (`ro`).
    pub shading: ObjIndex,
    pub point: Vec3,
    /// Geometric normal (`ron`), not flipped toward the ray, and −D·N.
    pub normal: Vec3,
    pub rod: f64,
    /// Normal perturbation (a mesh's interpolated vertex normals).
    pub pert: Vec3,
    pub uv: [f64; 2],
    pub space: Space,
}

/// An octree placed by `instance`, read once however often it is placed.
pub struct InstancedOctree {
    pub name: String,
    pub bvh: Bvh,
}

/// One `instance` primitive.
#[derive(Clone)]
pub struct InstanceShape {
    pub obj: ObjIndex,
    /// A non-void modifier shades every surface of the instance.
    pub own_modifier: bool,
    pub place: Arc<Placement>,
    pub octree: Arc<InstancedOctree>,
    bounds: (Vec3, Vec3),
}

impl InstanceShape {
    pub fn new(obj: ObjIndex, own_modifier: bool, place: Placement, octree: Arc<InstancedOctree>) -> InstanceShape {
        let bounds = place.bounds(octree.bvh.bounds());
        InstanceShape { obj, own_modifier, place: Arc::new(place), octree, bounds }
    }

    /// The nearest hit strictly closer than `limit` (`o_instance`).
    pub fn intersect(&self, org: Vec3, dir: Vec3, limit: f64, rules: &HitRules) -> Option<VolumeHit> {
        let (lorg, ldir, lmax) = self.place.to_local(org, dir, limit);
        let inner = self.octree.bvh.closest_hit(lorg, ldir, lmax * (1.0 + 1e-9), rules)?;
        let f = self.place.forward();
        let t = inner.t * f.scale;
        if t >= limit {
            return None;
        }
        let (point, normal, rod, pert, uv, shading, space) = match inner.volume {
            Some(v) => (v.point, v.normal, v.rod, v.pert, v.uv, v.shading, v.space),
            None => {
                let p = lorg + ldir * inner.t;
                let n = self.octree.bvh.shape(inner.obj).map_or(Vec3::ZERO, |s| s.normal_at(p));
                (p, n, -ldir.dot(n), Vec3::ZERO, [0.0; 2], inner.obj, Space::World)
            }
        };
        let (shading, space) = if self.own_modifier { (self.obj, Space::World) } else { (shading, space.within(&self.place)) };
        let d = 1.0 / f.scale;
        Some(VolumeHit {
            t,
            shading,
            point: f.point(point),
            normal: f.vector(normal) * d,
            rod,
            pert: f.vector(pert) * d,
            uv,
            space,
        })
    }

    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.bounds
    }
}

/// A mesh file as the renderer holds it: the mesh, its triangles in the
/// order of a box tree over them, and where its materials' stand-in objects
/// start in the scene (Radiance's mesh "pseudo" objects, one per material,
/// each modified by that material).
pub struct MeshGeometry {
    pub mesh: Mesh,
    tree: BoxTree,
    /// The triangles as the ray test reads them, in the same order.
    hits: Vec<HitTriangle>,
    pub pseudo0: ObjIndex,
}

/// A triangle's quantised corner positions and [`triangle::edge_flips`],
/// held beside each other in tree order: the ray test then reads one
/// record instead of a triangle and three scattered vertices (memory
/// latency was most of its time on big meshes).
#[derive(Clone, Copy, Debug)]
struct HitTriangle {
    q: [[u32; 3]; 3],
    flips: u8,
}

impl MeshGeometry {
    pub fn new(mut mesh: Mesh, pseudo0: ObjIndex) -> MeshGeometry {
        // A mesh triangle is a small record (40 bytes, not a 112-byte
        // shape and its object), so the builder's working memory is not
        // its peak: single-triangle leaves up to 500k, pairs above (each
        // leaf tested is a triangle the ray's box reached).
        let n = mesh.triangles.len();
        let (tree, order) = BoxTree::build_grouped(n, |k| {
            let v = mesh.triangles[k].v.map(|i| mesh.position(i));
            (v[0].min(v[1]).min(v[2]), v[0].max(v[1]).max(v[2]))
        }, if n > 500_000 { 2 } else { 1 });
        mesh.triangles = order.iter().map(|&i| mesh.triangles[i as usize]).collect();
        let hits = mesh
            .triangles
            .iter()
            .map(|t| HitTriangle { q: t.v.map(|i| mesh.xyz[i as usize]), flips: triangle::edge_flips(t.v) })
            .collect();
        MeshGeometry { mesh, tree, hits, pseudo0 }
    }

    /// The nearest triangle strictly closer than `tmax` (mesh coordinates):
    /// distance, triangle, unnormalised normal.
    fn intersect(&self, org: Vec3, dir: Vec3, tmax: f64) -> Option<(f64, usize, Vec3)> {
        let mut best: Option<(f64, usize, Vec3)> = None;
        let mut limit = tmax;
        self.tree.traverse(org, dir, tmax, |pos| {
            let h = &self.hits[pos];
            match triangle::intersect_vertices(h.q.map(|q| self.mesh.decode(q)), h.flips, org, dir, limit) {
                Some((d, n)) => {
                    best = Some((d, pos, n));
                    limit = d;
                    Visit::Limit(d)
                }
                None => Visit::Keep,
            }
        });
        best
    }

    /// World bounds of the mesh placed by `place`.
    fn bounds(&self, place: &Placement) -> (Vec3, Vec3) {
        place.bounds(self.tree.bounds())
    }

    pub fn memory_bytes(&self) -> usize {
        self.mesh.memory_bytes() + self.tree.memory_bytes() + self.hits.capacity() * size_of::<HitTriangle>()
    }
}

/// One `mesh` primitive.
#[derive(Clone)]
pub struct MeshShape {
    pub obj: ObjIndex,
    /// The mesh object's modifier is void: the mesh's own materials shade.
    pub void_modifier: bool,
    pub place: Arc<Placement>,
    pub geometry: Arc<MeshGeometry>,
    /// For warnings: `mesh "name"` and where it was defined.
    pub describe: Arc<str>,
    bounds: (Vec3, Vec3),
}

impl MeshShape {
    pub fn new(obj: &Object, index: ObjIndex, place: Placement, geometry: Arc<MeshGeometry>) -> MeshShape {
        let bounds = geometry.bounds(&place);
        MeshShape {
            obj: index,
            void_modifier: obj.modifier.is_none(),
            place: Arc::new(place),
            geometry,
            describe: Arc::from(format!("{}: {}", obj.loc, obj.describe())),
            bounds,
        }
    }

    /// The nearest hit strictly closer than `limit` (`o_mesh`).
    pub fn intersect(&self, org: Vec3, dir: Vec3, limit: f64) -> Option<VolumeHit> {
        let (lorg, ldir, lmax) = self.place.to_local(org, dir, limit);
        let (d, tri, nrm) = self.geometry.intersect(lorg, ldir, lmax * (1.0 + 1e-9))?;
        let f = self.place.forward();
        let t = d * f.scale;
        if t >= limit {
            return None;
        }
        let mesh = &self.geometry.mesh;
        let tri = &mesh.triangles[tri];
        let local = lorg + ldir * d;
        let mut normal = f.vector(nrm);
        super::normalize(&mut normal);
        let rod = -dir.dot(normal);
        let (shading, space) = if self.void_modifier && tri.material >= 0 {
            (self.geometry.pseudo0 + tri.material as usize, Space::Of(self.place.clone()))
        } else {
            (self.obj, Space::World)
        };
        let mut hit =
            VolumeHit { t, shading, point: f.point(local), normal, rod, pert: Vec3::ZERO, uv: [0.0; 2], space };
        let tv = mesh.vertices(tri);
        if tv.n.is_none() && tv.uv.is_none() {
            return Some(hit);
        }
        let Some(w) = triangle::barycentric(local, tv.v) else {
            warning(format!("{}: bad triangle in o_mesh", self.describe));
            return Some(hit);
        };
        if let Some(n) = tv.n {
            let mut p = f.vector(n[0] * w[0] + n[1] * w[1] + n[2] * w[2]);
            if super::normalize(&mut p) != 0.0 {
                p -= normal;
            }
            hit.pert = p;
        }
        if let Some(uv) = tv.uv {
            hit.uv = [0, 1].map(|i| w[0] * uv[0][i] + w[1] * uv[1][i] + w[2] * uv[2][i]);
        }
        Some(hit)
    }

    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.bounds
    }
}

impl std::fmt::Debug for InstanceShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "instance {} of \"{}\"", self.obj, self.octree.name)
    }
}

impl std::fmt::Debug for MeshShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "mesh {} of \"{}\"", self.obj, self.geometry.mesh.name)
    }
}
