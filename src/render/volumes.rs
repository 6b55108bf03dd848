//! Loading what `instance` and `mesh` primitives place (Radiance's
//! `getinstance`, `getmesh`): each octree or mesh file, found on RAYPATH, is
//! read once however many primitives name it; its objects (an octree's
//! scene, a mesh's materials) are appended to the scene's object list with
//! their modifiers shifted, as Radiance appends them, so that every table
//! indexed by object (materials, shaders) covers them. The surfaces of an
//! instanced octree go into a hierarchy of their own, placed in the scene's
//! by the instance's transform; light sources inside instances and meshes
//! are not light sources (Radiance never sees them when it looks for
//! sources).

use std::collections::HashMap;
use std::sync::Arc;

use crate::accel::bvh::{Bvh, ShapeList};
use crate::error::{Error, Result};
use crate::geometry::volume::{InstanceShape, InstancedOctree, MeshGeometry, MeshShape, Placement};
use crate::geometry::Shape;
use crate::scene::{ObjIndex, ObjType, Object, Scene};

/// The files read so far, by the name the scene gave them.
#[derive(Default)]
struct Loaded {
    octrees: HashMap<String, Arc<InstancedOctree>>,
    meshes: HashMap<String, Arc<MeshGeometry>>,
    /// Octrees being read (an instance inside one of them naming it again
    /// would place itself inside itself).
    reading: Vec<String>,
}

/// An error reading what object `o` names, as one line naming the object
/// (of the error's own kind: a missing file is a system error).
fn about(o: &Object, e: Error) -> Error {
    Error { kind: e.kind, ..o.error(e.message) }
}

/// The shapes of objects `range` of `scene` (surfaces and volumes), loading
/// and appending what the volumes place. A polygon's arguments are dropped
/// once its shape holds its vertices, unless `keep_args` says it may be a
/// light source (a million triangles would otherwise hold them twice).
fn shapes_of(
    scene: &mut Scene,
    range: std::ops::Range<usize>,
    loaded: &mut Loaded,
    keep_args: &dyn Fn(ObjIndex) -> bool,
) -> Result<ShapeList> {
    let geometry = scene.objects[range.clone()].iter().filter(|o| o.otype.is_geometry()).count();
    let mut shapes = ShapeList::with_capacity(geometry);
    for i in range {
        let o = &scene.objects[i];
        match o.otype {
            ObjType::Instance => {
                let o = o.clone();
                let place = Placement::of(&o)?;
                let octree = instanced_octree(scene, &o, loaded)?;
                shapes.push(i, Shape::Instance(Box::new(InstanceShape::new(i, o.modifier.is_some(), place, octree))));
            }
            ObjType::Mesh => {
                let o = o.clone();
                let place = Placement::of(&o)?;
                let geometry = mesh_geometry(scene, &o, loaded)?;
                shapes.push(i, Shape::Mesh(Box::new(MeshShape::new(&o, i, place, geometry))));
            }
            t if t.is_geometry() => {
                if let Some(s) = Shape::from_object(o)? {
                    shapes.push(i, s);
                }
                if t == ObjType::Polygon && !keep_args(i) {
                    scene.objects[i].rargs = Vec::new();
                    // Return the freed lists as they go, not only at the
                    // end: they would add to the peak with the shapes.
                    if i % 65536 == 0 {
                        crate::render::scene::release_freed_memory();
                    }
                }
            }
            _ => {}
        }
    }
    Ok(shapes)
}

/// Append `objects` (their modifiers indices into `objects`) to the scene.
fn append(scene: &mut Scene, objects: Vec<Object>) -> std::ops::Range<usize> {
    let first = scene.len();
    for mut o in objects {
        o.modifier = o.modifier.map(|m| m + first);
        scene.objects.push(o);
    }
    first..scene.len()
}

fn instanced_octree(scene: &mut Scene, o: &Object, loaded: &mut Loaded) -> Result<Arc<InstancedOctree>> {
    let name = &o.sargs[0];
    if let Some(oct) = loaded.octrees.get(name) {
        return Ok(oct.clone());
    }
    if loaded.reading.contains(name) {
        return Err(o.error(format!("octree \"{name}\" instances itself")));
    }
    let path = crate::cal::getpath(name, &crate::cal::raypath())
        .ok_or_else(|| about(o, Error::system(format!("cannot find octree file \"{name}\""))))?;
    let oct = crate::io::octree::read_octree_scene(&path).map_err(|e| about(o, e))?;
    // A non-frozen octree's scene files were read again, from the current
    // directory, as real rtrace reads them (frozen ones are recommended).
    loaded.reading.push(name.clone());
    let range = append(scene, oct.scene.objects);
    let shapes = shapes_of(scene, range, loaded, &|_| false);
    loaded.reading.pop();
    let octree = Arc::new(InstancedOctree { name: name.clone(), bvh: Bvh::from_list(shapes?) });
    loaded.octrees.insert(name.clone(), octree.clone());
    Ok(octree)
}

fn mesh_geometry(scene: &mut Scene, o: &Object, loaded: &mut Loaded) -> Result<Arc<MeshGeometry>> {
    let name = &o.sargs[0];
    if let Some(m) = loaded.meshes.get(name) {
        return Ok(m.clone());
    }
    let path = crate::cal::getpath(name, &crate::cal::raypath())
        .ok_or_else(|| about(o, Error::system(format!("cannot find mesh file \"{name}\""))))?;
    let mut mesh = crate::mesh::read_mesh(&path, name).map_err(|e| about(o, e))?;
    let materials = append(scene, std::mem::take(&mut mesh.materials.objects));
    // One stand-in surface per material, modified by it: what shades a
    // triangle of that material when the mesh's own modifier is void.
    let pseudo0 = scene.len();
    for m in materials {
        let loc = scene.objects[m].loc;
        scene.objects.push(Object {
            otype: ObjType::Polygon,
            name: "M-Tri".into(),
            modifier: Some(m),
            sargs: Box::default(),
            rargs: vec![],
            loc,
        });
    }
    let geometry = Arc::new(MeshGeometry::new(mesh, pseudo0));
    loaded.meshes.insert(name.clone(), geometry.clone());
    Ok(geometry)
}

/// The shapes of the scene's own objects, after appending to the scene
/// everything its instances and meshes place. `keep_args(i)`: may the
/// scene's polygon `i` be a light source (its arguments are then kept)?
pub fn scene_shapes(scene: &mut Scene, keep_args: &dyn Fn(ObjIndex) -> bool) -> Result<ShapeList> {
    let mut loaded = Loaded::default();
    let n = scene.len();
    shapes_of(scene, 0..n, &mut loaded, keep_args)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::reader::SceneReader;

    /// A mesh and an octree placed twice each are read and stored once:
    /// the placements share one geometry, and the files' objects are
    /// appended once.
    #[test]
    fn files_placed_many_times_are_read_once() {
        let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/volumes");
        let mesh = data.join("mesh/blob.rtm");
        let oct = data.join("instance/thing.oct");
        let text = format!(
            "void mesh a 1 {m} 0 0\nvoid mesh b 3 {m} -s 2 0 0\nvoid instance c 1 {o} 0 0\nvoid instance d 3 {o} -s 2 0 0\n",
            m = mesh.display(),
            o = oct.display()
        );
        let mut reader = SceneReader::new();
        reader.read_str(&text, "test.rad").unwrap();
        let mut scene = reader.finish();
        let shapes = scene_shapes(&mut scene, &|_| true).unwrap();
        assert_eq!(shapes.len(), 4);
        let (Shape::Mesh(a), Shape::Mesh(b)) = (&shapes.shapes[0], &shapes.shapes[1]) else { panic!("meshes expected") };
        assert!(Arc::ptr_eq(&a.geometry, &b.geometry));
        let (Shape::Instance(c), Shape::Instance(d)) = (&shapes.shapes[2], &shapes.shapes[3]) else { panic!("instances expected") };
        assert!(Arc::ptr_eq(&c.octree, &d.octree));
        // blob.rtm: 3 materials (red, chk, blue) and their 3 stand-ins;
        // thing.oct: its 10 objects.
        assert_eq!(scene.len(), 4 + 3 + 3 + 10);
    }
}
