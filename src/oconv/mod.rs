//! `oconv`: read scene inputs, find the bounding cube, insert every surface
//! into an octree exactly as Radiance's oconv does, and encode the file
//! (octree-file.md §6).

pub mod bounds;
pub mod overlap;
pub mod tree;
mod volume;

use crate::error::{warning, Error, Result};
use crate::io::header::{command_line, RADIANCE_ID};
use crate::io::octree::{encode_octree, read_octree, Cube, OctNode, OctreeOut};
use std::cell::{OnceCell, RefCell};

use crate::scene::{ObjIndex, ObjType, Object, Scene, SceneReader};
use crate::{Vec3, FTINY};

use bounds::{BBox, OMARGIN};
use overlap::{cone_setup, face_setup, sphere_args, sphere_setup};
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

    let mut geoms: Vec<Geom> = Vec::with_capacity(scene.len());
    let mut bbox = BBox::default();
    let mut files_read = VolumeFiles::default();
    for o in &mut scene.objects[start..] {
        geoms.push(bound_object(o, &mut bbox, &mut files_read)?);
    }
    if size == 0.0 {
        (org, size) = bbox.cube();
    } else if !bbox.is_empty() && !bbox.inside_cube(org, size) {
        return Err(Error::user("boundary does not encompass scene"));
    }
    let mincusize = size / opts.resolu as f64 - FTINY;
    let mut cells: Vec<OnceCell<Geom>> = (0..start).map(|_| OnceCell::new()).collect();
    for (o, g) in scene.objects[start..].iter_mut().zip(geoms) {
        cells.push(OnceCell::from(first_test_setup(o, g)?));
    }

    // Old objects set up late keep oconv's normalisations (type swaps) in
    // memory, which a frozen output shows; collect them and apply after.
    let old = &scene.objects;
    let changed: RefCell<Vec<(ObjIndex, Object)>> = RefCell::new(Vec::new());
    let files_read = RefCell::new(files_read);
    let late = |i: ObjIndex| {
        let mut o = old[i].clone();
        let g = old_object_setup(&mut o, &mut files_read.borrow_mut())?;
        if o != old[i] {
            changed.borrow_mut().push((i, o));
        }
        Ok(g)
    };
    let volumes: Vec<bool> = old.iter().map(|o| matches!(o.otype, ObjType::Instance | ObjType::Mesh)).collect();
    let names = |i: ObjIndex| old[i].name.to_string();
    let builder = TreeBuilder {
        geoms: &cells,
        late_setup: &late,
        volumes: &volumes,
        names: &names,
        objlim: opts.objlim,
        mincusize,
        sets: Default::default(),
    };
    for i in start..scene.len() {
        builder.add(&mut root, org, size, i)?;
    }
    drop(builder);
    for (i, o) in changed.into_inner() {
        scene.objects[i] = o;
    }
    let tree = combine(root);
    let cube = Cube::new(org, size);
    Ok(encode_octree(&OctreeOut { header: &header, cube: &cube, files: &files, scene: &scene, tree: &tree, frozen: freeze }))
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
