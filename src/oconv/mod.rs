//! `oconv`: read scene inputs, find the bounding cube, insert every surface
//! into an octree exactly as Radiance's oconv does, and encode the file
//! (octree-file.md §6).

pub mod bounds;
pub mod overlap;
pub mod tree;
mod volume;

use crate::error::{warning, Error, Result};
use crate::io::header::{command_line, RADIANCE_ID};
use crate::io::octree::{encode_octree, encode_octree_unfrozen, read_octree, Cube, OctNode, OctreeOut};
use std::cell::{OnceCell, RefCell};

use crate::scene::{ObjIndex, ObjType, Object, Scene, SceneReader};
use crate::{Vec3, FTINY};

use bounds::{BBox, OMARGIN};
use overlap::{cone_setup, face_prepare, face_setup, sphere_args, sphere_setup};
use rayon::prelude::*;
use tree::{combine, Geom, TreeBuilder};
use volume::VolumeFiles;

/// Most scene files an octree may list.
const MAXOBJFIL: usize = 255;

/// oconv's options.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// `-n`: objects in a leaf before it splits.
    pub objlim: i64,
    /// `-r`: resolution; the smallest cube is `size/resolu`.
    pub resolu: i64,
    /// `-b x y z s`: the cube as given (the margin is added here).
    pub bounds: Option<[f64; 4]>,
    /// `-f`: store the scene in the octree.
    pub freeze: bool,
    /// `-i old.oct`: add to an existing octree.
    pub input: Option<String>,
}

impl Default for Options {
    fn default() -> Options {
        Options { objlim: 6, resolu: 16384, bounds: None, freeze: false, input: None }
    }
}

/// Convert `inputs` (file names, `!commands`, `-` for stdin) to the bytes
/// of an octree file; `argv` is the whole command line for the header.
pub fn oconv(argv: &[String], opts: &Options, inputs: &[String]) -> Result<Vec<u8>> {
    let (mut org, mut size) = match opts.bounds {
        Some([x, y, z, s]) => {
            (Vec3::new(x - OMARGIN, y - OMARGIN, z - OMARGIN), s + 2.0 * OMARGIN)
        }
        None => (Vec3::ZERO, 0.0),
    };
    let mut header = Vec::new();
    let mut files = Vec::new();
    let mut scene = Scene::default();
    let mut root = OctNode::Empty;
    let mut in_frozen = false;
    if let Some(old) = &opts.input {
        if size > FTINY {
            return Err(Error::user("only one of '-b' or '-i'"));
        }
        let oct = read_octree(old)?;
        header = oct.header;
        files = oct.files;
        scene = oct.scene;
        root = oct.tree;
        in_frozen = oct.frozen;
        (org, size) = (oct.cube.origin, oct.cube.size);
    } else {
        header.push(RADIANCE_ID.to_string());
    }
    header.push(command_line(argv));

    let start = scene.len();
    let mut freeze = opts.freeze;
    let mut reader = SceneReader::with_scene(scene);
    for input in inputs {
        if input == "-" {
            freeze = true;
        } else {
            if files.len() >= MAXOBJFIL {
                return Err(Error::user("too many scene files"));
            }
            files.push(input.clone());
        }
        reader.read_input(input)?;
    }
    let mut scene = reader.finish();
    if in_frozen && !freeze {
        warning("frozen octree");
        freeze = true;
    }

    // Polygons (most of a big scene) are set up in parallel, their
    // warnings given after in order; the rest in order.
    let (mut cells, mut notes) = (Vec::new(), Vec::new());
    scene.objects[start..].par_iter().map(prepare_polygon).unzip_into_vecs(&mut cells, &mut notes);
    if start > 0 {
        let new = std::mem::take(&mut cells);
        cells = (0..start).map(|_| OnceCell::new()).chain(new).collect();
    }
    let mut bbox = BBox::default();
    let mut files_read = VolumeFiles::default();
    for ((o, cell), note) in scene.objects[start..].iter_mut().zip(&mut cells[start..]).zip(notes) {
        match (cell.get(), note) {
            (Some(Geom::Face(f)), FaceNote::Ready(warning)) => {
                if let Some(w) = warning {
                    overlap::warn_obj(o, w, true);
                }
                bbox.add_face(f);
            }
            _ => *cell = OnceCell::from(bound_object(o, &mut bbox, &mut files_read)?),
        }
    }
    if size == 0.0 {
        (org, size) = bbox.cube();
    } else if !bbox.is_empty() && !bbox.inside_cube(org, size) {
        return Err(Error::user("boundary does not encompass scene"));
    }
    let mincusize = size / opts.resolu as f64 - FTINY;
    for (o, cell) in scene.objects[start..].iter_mut().zip(&mut cells[start..]) {
        if !matches!(cell.get(), Some(Geom::Face(_))) {
            let g = cell.take().unwrap_or(Geom::None);
            *cell = OnceCell::from(first_test_setup(o, g)?);
        }
    }

    let volumes: Vec<bool> =
        scene.objects.iter().map(|o| matches!(o.otype, ObjType::Instance | ObjType::Mesh)).collect();
    let nobjects = scene.len();
    // Unless the octree carries its scene or old objects may yet be set
    // up, the objects are needed after this only for the names in a set
    // overflow message: keep those, and free the rest beside the build.
    let mut kept_names = None;
    if !freeze && start == 0 {
        kept_names = Some(Names::of(&scene.objects));
        let objects = std::mem::take(&mut scene.objects);
        let _ = std::thread::Builder::new().spawn(move || drop(objects));
    }

    // Old objects set up late keep oconv's normalisations (type swaps) in
    // memory, which a frozen output shows; collect them and apply after.
    let old = &scene.objects;
    let changed: RefCell<Vec<(ObjIndex, Object)>> = RefCell::new(Vec::new());
    let files_read = RefCell::new(files_read);
    let late = |i: ObjIndex| {
        let mut o = old.get(i).ok_or_else(|| Error::internal("object set up twice"))?.clone();
        let g = old_object_setup(&mut o, &mut files_read.borrow_mut())?;
        if o != old[i] {
            changed.borrow_mut().push((i, o));
        }
        Ok(g)
    };
    let names = |i: ObjIndex| match &kept_names {
        Some(n) => n.get(i).to_string(),
        None => old.get(i).map_or_else(String::new, |o| o.name.to_string()),
    };
    let builder = TreeBuilder {
        geoms: &cells,
        late_setup: &late,
        volumes: &volumes,
        names: &names,
        objlim: opts.objlim,
        mincusize,
        sets: Default::default(),
    };
    builder.add_all(&mut root, org, size, start..nobjects)?;
    drop(builder);
    drop(cells);
    for (i, o) in changed.into_inner() {
        scene.objects[i] = o;
    }
    let tree = combine(root);
    let cube = Cube::new(org, size);
    let bytes = if freeze {
        encode_octree(&OctreeOut { header: &header, cube: &cube, files: &files, scene: &scene, tree: &tree, frozen: true })
    } else {
        encode_octree_unfrozen(&header, &cube, &files, nobjects, &tree)
    };
    // A big tree is millions of small allocations, which take a while to
    // free: free them beside the caller's writing (inline if no thread).
    let _ = std::thread::Builder::new().spawn(move || drop((tree, scene)));
    Ok(bytes)
}

/// Objects' names in one string: all that a set-overflow message needs.
struct Names {
    text: String,
    ends: Vec<usize>,
}

impl Names {
    fn of(objects: &[Object]) -> Names {
        let mut n = Names { text: String::new(), ends: Vec::with_capacity(objects.len()) };
        for o in objects {
            n.text.push_str(&o.name);
            n.ends.push(n.text.len());
        }
        n
    }

    fn get(&self, i: ObjIndex) -> &str {
        let start = if i == 0 { 0 } else { self.ends.get(i - 1).copied().unwrap_or(0) };
        let end = self.ends.get(i).copied().unwrap_or(start);
        self.text.get(start..end).unwrap_or("")
    }
}

/// What the parallel set-up of a polygon left to do in order.
enum FaceNote {
    /// Set up, with this warning to give.
    Ready(Option<&'static str>),
    /// Not a polygon, or one in error: set up in order.
    Later,
}

/// A polygon's face (without its warning, which is returned), or nothing
/// for other objects and polygons in error.
fn prepare_polygon(o: &Object) -> (OnceCell<Geom>, FaceNote) {
    if o.otype == ObjType::Polygon
        && let Ok((f, warning)) = face_prepare(o)
    {
        return (OnceCell::from(Geom::Face(f)), FaceNote::Ready(warning));
    }
    (OnceCell::new(), FaceNote::Later)
}

/// Geometry of an object of an `-i` octree, set up (with its warnings)
/// when a split first tests it. An instance or mesh reads its file then.
fn old_object_setup(o: &mut Object, files: &mut VolumeFiles) -> Result<Geom> {
    use ObjType::*;
    let g = match o.otype {
        Sphere | Bubble => sphere_setup(o, true).ok().flatten().map(|(c, r)| Geom::Sphere(c, r)),
        Polygon => face_setup(o, true).ok().map(Geom::Face),
        Cone | Cup | Cylinder | Tube | Ring => cone_setup(o, true).ok().flatten().map(Geom::Cone),
        Instance | Mesh => Some(Geom::Volume(Box::new(files.volume(o)?))),
        _ => None,
    };
    Ok(g.unwrap_or(Geom::None))
}

/// oconv's bounding-box pass over one new object: checks its arguments,
/// sets up polygons and cones (with their warnings), reads the cube of an
/// instance's octree or a mesh's file, and grows `bbox`.
fn bound_object(o: &mut Object, bbox: &mut BBox, files: &mut VolumeFiles) -> Result<Geom> {
    use ObjType::*;
    Ok(match o.otype {
        Sphere | Bubble => {
            let (c, r) = sphere_args(o)?;
            bbox.add_sphere(c, r);
            Geom::Sphere(c, r)
        }
        Polygon => {
            let f = face_setup(o, true)?;
            bbox.add_face(&f);
            Geom::Face(f)
        }
        Cone | Cup | Cylinder | Tube | Ring => match cone_setup(o, true)? {
            Some(c) => {
                bbox.add_cone(&c);
                Geom::Cone(c)
            }
            None => Geom::None,
        },
        Instance | Mesh => {
            let v = files.volume(o)?;
            for &c in v.corners() {
                bbox.add_point(c);
            }
            Geom::Volume(Box::new(v))
        }
        _ => Geom::None,
    })
}

/// What oconv's first overlap test of a new object does before testing:
/// spheres check their radius (and may turn into bubbles), a degenerate
/// cone is set up, and warned about, once more.
fn first_test_setup(o: &mut Object, g: Geom) -> Result<Geom> {
    use ObjType::*;
    Ok(match (o.otype, g) {
        (Sphere | Bubble, _) => match sphere_setup(o, true)? {
            Some((c, r)) => Geom::Sphere(c, r),
            None => Geom::None,
        },
        (Cone | Cup | Cylinder | Tube | Ring, Geom::None) => {
            cone_setup(o, true)?.map_or(Geom::None, Geom::Cone)
        }
        (_, g) => g,
    })
}


#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Location;

    #[test]
    fn names_are_kept_by_index() {
        let obj = |name: &str| Object {
            otype: ObjType::Polygon,
            name: name.into(),
            modifier: None,
            sargs: Box::default(),
            rargs: vec![],
            loc: Location::new("t", 1),
        };
        let n = Names::of(&[obj("grey"), obj(""), obj("t1")]);
        assert_eq!([n.get(0), n.get(1), n.get(2), n.get(3)], ["grey", "", "t1", ""]);
    }
}
