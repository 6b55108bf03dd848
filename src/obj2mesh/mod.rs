//! `obj2mesh`: compile a Wavefront `.OBJ` file into a Radiance triangle
//! mesh (`.rtm`, octree-file.md §7) byte for byte as Radiance's obj2mesh:
//! faces become triangles (objects `t<N>` after the materials), the
//! triangles go into an octree with oconv's builder, and the tree's leaves
//! are turned into mesh triangle IDs while the vertices are dealt out to
//! patches.

pub mod faces;
pub mod patches;
mod read;
pub mod write;

use std::cell::OnceCell;

use crate::error::{warning, Error, Result};
use crate::io::octree::{Cube, OctNode};
use crate::oconv::overlap::Face;
use crate::oconv::tree::{combine, Geom, TreeBuilder};
use crate::scene::{ObjIndex, Scene, SceneReader};
use crate::wavefront::Vertices;
use crate::{Vec3, FTINY};

use patches::{MeshVert, Patches, MT_N, MT_UV, MT_V};

/// Margin around the mesh's bounding box.
const OMARGIN: f64 = 10.0 * FTINY;

/// obj2mesh's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// `-n`: triangles in a leaf before it splits.
    pub objlim: i64,
    /// `-r`: the smallest cube is `size/resolu`.
    pub resolu: i64,
    /// `-a` files and found `-l` libraries, in order.
    pub materials: Vec<String>,
    /// The OBJ file, `None` for standard input.
    pub input: Option<String>,
    /// `-v`: print the mesh statistics on standard error.
    pub verbose: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options { objlim: 9, resolu: 16384, materials: Vec::new(), input: None, verbose: false }
    }
}

/// A triangle as read, with its corners in the order the mesh keeps.
#[derive(Clone, Copy, Debug)]
struct Tri {
    v: [u32; 3],
    /// Normal indices when the triangle is smoothed.
    vn: Option<[u32; 3]>,
    vt: Option<[u32; 3]>,
    /// Material index (−1 void).
    mat: i32,
}

/// What reading the OBJ file gives.
struct Mesh {
    verts: Vertices,
    tris: Vec<Tri>,
    faces: Vec<Face>,
    lo: Vec3,
    hi: Vec3,
    uvlim: [[f64; 2]; 2],
    /// The last triangle object was made and found of zero area, with no
    /// good one after: Radiance keeps it as a last object, whose cube test
    /// warns once more.
    leftover: bool,
}

/// The mesh cube (`cvmeshbounds`) and the widened uv limits.
fn mesh_bounds(m: &Mesh) -> Result<(Vec3, f64, [[f64; 2]; 2])> {
    let mut size = 0.0f64;
    let (mut lo, mut hi) = (m.lo, m.hi);
    for i in 0..3 {
        if lo[i] > hi[i] {
            return Err(Error::user("no polygons in mesh"));
        }
        lo[i] -= OMARGIN;
        hi[i] += OMARGIN;
        if hi[i] - lo[i] > size {
            size = hi[i] - lo[i];
        }
    }
    let org = Vec3::new((hi.x + lo.x - size) * 0.5, (hi.y + lo.y - size) * 0.5, (hi.z + lo.z - size) * 0.5);
    if !size.is_finite() || !org.is_finite() {
        // Radiance would subdivide without end; refuse instead.
        return Err(Error::user(format!("mesh bounds are not finite (cube size {size})")));
    }
    let mut uv = m.uvlim;
    if uv[0][0] > uv[1][0] {
        uv = [[0.0; 2]; 2];
    } else {
        for i in 0..2 {
            let marg = (2.0 / 65536.0) * (uv[1][i] - uv[0][i]) + FTINY;
            uv[0][i] -= marg;
            uv[1][i] += marg;
        }
    }
    Ok((org, size, uv))
}

/// Mesh vertex IDs already found, by OBJ vertex: the normal and texture
/// indices the corner had (`u32::MAX`: none) and the ID. A corner with the
/// same three indices makes the same vertex, so its ID is taken from here
/// rather than looked up by its encoding again (a miss just looks it up).
struct CornerIds(Vec<(u32, u32, u32)>);

const NO_ID: (u32, u32, u32) = (u32::MAX, u32::MAX, u32::MAX);

/// What [`convert_leaves`] works with.
struct Convert<'a> {
    first: ObjIndex,
    mesh: &'a Mesh,
    patches: Patches,
    /// Triangle IDs by triangle, `u32::MAX` until it is met.
    ids: Vec<u32>,
    corners: CornerIds,
    /// The set being converted, reused.
    out: Vec<ObjIndex>,
}

impl Convert<'_> {
    /// The mesh triangle ID of triangle `t` (added on first meeting).
    fn triangle(&mut self, t: usize) -> Result<u32> {
        if self.ids[t] != u32::MAX {
            return Ok(self.ids[t]);
        }
        let tri = &self.mesh.tris[t];
        let mut vid = [0u32; 3];
        for (i, id) in vid.iter_mut().enumerate() {
            let vn = tri.vn.map_or(u32::MAX, |n| n[i]);
            let vt = tri.vt.map_or(u32::MAX, |n| n[i]);
            let slot = &mut self.corners.0[tri.v[i] as usize];
            if slot.0 == vn && slot.1 == vt && slot.2 != u32::MAX {
                *id = slot.2;
                continue;
            }
            *id = self.patches.vertex_id(&mesh_vert(self.mesh, tri, i))?;
            self.corners.0[tri.v[i] as usize] = (vn, vt, *id);
        }
        let id = self.patches.add_triangle_ids(vid, tri.mat)?;
        self.ids[t] = id;
        Ok(id)
    }
}

/// Turn the leaves' object numbers into triangle IDs (`cvmeshoct`): the
/// tree is walked from child 7 down, each leaf's triangles from the
/// highest number, so triangles meet the patches in Radiance's order.
fn convert_leaves(node: &mut OctNode, cv: &mut Convert) -> Result<()> {
    match node {
        OctNode::Empty => Ok(()),
        OctNode::Tree(kids) => {
            for k in kids.iter_mut().rev() {
                convert_leaves(k, cv)?;
            }
            Ok(())
        }
        OctNode::Full(set) => {
            let mut out = std::mem::take(&mut cv.out);
            out.clear();
            for &o in set.iter().rev() {
                let t = o.checked_sub(cv.first).ok_or_else(|| Error::user("non-face in mesh"))?;
                out.push(cv.triangle(t)? as ObjIndex);
            }
            out.sort_unstable();
            out.dedup();
            *node = OctNode::Full(out[..].into());
            cv.out = out;
            Ok(())
        }
    }
}

/// Corner `i` of triangle `t` as a mesh vertex.
fn mesh_vert(mesh: &Mesh, t: &Tri, i: usize) -> MeshVert {
    let vs = &mesh.verts;
    let mut flags = MT_V;
    let mut mv = MeshVert { flags, pos: Vec3::from_array(vs.v[t.v[i] as usize]), norm: Vec3::ZERO, uv: [0.0; 2] };
    if let Some(n) = t.vn {
        flags |= MT_N;
        mv.norm = Vec3::from_array(vs.vn[n[i] as usize]);
    }
    if let Some(uv) = t.vt {
        flags |= MT_UV;
        mv.uv = vs.vt[uv[i] as usize];
    }
    mv.flags = flags;
    mv
}

/// A failure once the output was started: obj2mesh has written the header
/// by then, so the output gets `partial` before the error is reported.
#[derive(Debug)]
pub struct Failure {
    pub error: Error,
    pub partial: Vec<u8>,
}

impl From<Error> for Failure {
    fn from(error: Error) -> Failure {
        Failure { error, partial: Vec::new() }
    }
}

/// Read the materials, then the OBJ input, and give the `.rtm` bytes;
/// `command` is the header's command line.
pub fn obj2mesh(command: &str, opts: &Options) -> std::result::Result<Vec<u8>, Failure> {
    let scene = read_materials(opts)?;
    let (text, name) = match &opts.input {
        Some(f) => (std::fs::read(f).map_err(|_| Error::user(format!("cannot open \"{f}\"")))?, f.as_str()),
        None => {
            let mut buf = Vec::new();
            std::io::Read::read_to_end(&mut std::io::stdin(), &mut buf)
                .map_err(|e| Error::io("<stdin>", &e))?;
            (buf, "<stdin>")
        }
    };
    compile(command, opts, &scene, &text, name)
}

/// The `-a`/`-l` files as one scene of materials.
pub fn read_materials(opts: &Options) -> Result<Scene> {
    let mut reader = SceneReader::new();
    for f in &opts.materials {
        reader.read_input(f)?;
    }
    let scene = reader.finish();
    if let Some(o) = scene.objects.iter().find(|o| o.otype.is_geometry()) {
        return Err(Error::unsupported(format!("cannot put {} of a material file in a mesh", o.describe())));
    }
    Ok(scene)
}

/// Compile OBJ `text` (named `name` in messages) with the materials of
/// `scene`.
pub fn compile(
    command: &str,
    opts: &Options,
    scene: &Scene,
    text: &[u8],
    name: &str,
) -> std::result::Result<Vec<u8>, Failure> {
    if opts.resolu < 0 {
        // Radiance recurses without end here; refuse instead.
        return Err(Error::user(format!("bad resolution {} (must not be negative)", opts.resolu)).into());
    }
    let mesh = read::read_obj(text, name, scene)?;
    let (org, size, uvlim) = mesh_bounds(&mesh)?;
    let header = write::header(command);
    build(header, scene, mesh, org, size, uvlim, opts)
}

/// The tree, the patches and the file, after the header is out.
fn build(
    header: Vec<u8>,
    scene: &Scene,
    mut mesh: Mesh,
    org: Vec3,
    size: f64,
    uvlim: [[f64; 2]; 2],
    opts: &Options,
) -> std::result::Result<Vec<u8>, Failure> {
    let fail = |error: Error| Failure { error, partial: header.clone() };

    let first = scene.len();
    let ntri = mesh.tris.len();
    let mut cells: Vec<OnceCell<Geom>> = (0..first).map(|_| OnceCell::from(Geom::None)).collect();
    cells.extend(std::mem::take(&mut mesh.faces).into_iter().map(|f| OnceCell::from(Geom::Face(f))));
    let names = |i: ObjIndex| if i < first { scene.objects[i].name.to_string() } else { format!("t{i}") };
    // A mesh holds triangles only: no volumes.
    let volumes = vec![false; cells.len()];
    let builder = TreeBuilder {
        geoms: &cells,
        late_setup: &|_| Ok(Geom::None),
        volumes: &volumes,
        names: &names,
        objlim: opts.objlim,
        mincusize: size / opts.resolu as f64 - FTINY,
        sets: Default::default(),
    };
    let mut root = OctNode::Empty;
    builder.add_all(&mut root, org, size, first..first + ntri).map_err(fail)?;
    if mesh.leftover {
        warning(format!("zero area for polygon \"t{}\"", first + ntri));
    }
    drop(builder);
    drop(cells);
    let mut tree = combine(root);
    if tree == OctNode::Empty {
        warning("mesh is empty");
    }
    let mut cv = Convert {
        first,
        mesh: &mesh,
        patches: Patches::new(org, size, uvlim),
        ids: vec![u32::MAX; ntri],
        corners: CornerIds(vec![NO_ID; mesh.verts.v.len()]),
        out: Vec::new(),
    };
    convert_leaves(&mut tree, &mut cv).map_err(fail)?;
    let patches = cv.patches;

    let nmats = patches.nmats.max(0) as usize;
    if let Some(o) = scene.objects[..nmats].iter().rev().find(|o| !o.otype.is_modifier()) {
        return Err(fail(Error::user(format!("non-modifier in mesh ({})", o.describe()))));
    }
    if tree == OctNode::Empty {
        warning("empty mesh octree");
    }
    patches.check_materials().map_err(fail)?;
    if opts.verbose {
        eprint!("{}", write::statistics(&tree, &patches.patches, nmats));
    }
    Ok(write::encode_mesh(header, &write::MeshOut {
        cube: &Cube::new(org, size),
        uvlim,
        tree: &tree,
        materials: &scene.objects[..nmats],
        patches: &patches.patches,
    }))
}

/// `-l`: a material library found on RAYPATH.
pub fn find_library(name: &str) -> Result<String> {
    crate::cal::getpath(name, &crate::cal::raypath()).ok_or_else(|| {
        Error::system(format!("cannot find library material: '{name}': No such file or directory"))
    })
}
