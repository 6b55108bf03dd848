//! `obj2mesh`: compile a Wavefront `.OBJ` file into a Radiance triangle
//! mesh (`.rtm`, octree-file.md §7) byte for byte as Radiance's obj2mesh:
//! faces become triangles (objects `t<N>` after the materials), the
//! triangles go into an octree with oconv's builder, and the tree's leaves
//! are turned into mesh triangle IDs while the vertices are dealt out to
//! patches.

pub mod faces;
pub mod patches;
pub mod write;

use std::cell::OnceCell;

use crate::error::{warning, Error, Result};
use crate::io::octree::{Cube, OctNode};
use crate::oconv::overlap::{face_setup, Face};
use crate::oconv::tree::{combine, Geom, TreeBuilder};
use crate::scene::modifiers::ModifierTable;
use crate::scene::object::Location;
use crate::scene::{ObjIndex, ObjType, Object, Scene, SceneReader};
use crate::wavefront::{flat_tri, floats, normalize_as_built, Corner, Flatness, Statements, Vertices, OBJ2MESH_LIMITS};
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

/// The reading state of wfconv.
struct Reader<'a> {
    name: &'a str,
    scene: &'a Scene,
    mods: ModifierTable,
    havemats: bool,
    material: Vec<u8>,
    group: Vec<u8>,
    mesh: Mesh,
    /// A polygon object reused for each triangle's face setup.
    scratch: Object,
}

impl Reader<'_> {
    fn syntax(&self, st: &Statements, what: &str) -> Error {
        Error::user(format!("{}: Wavefront syntax error near line {}: {what}", self.name, st.lineno))
    }

    /// `getmod`: the material of the next triangle.
    fn material(&self) -> Result<i32> {
        if !self.havemats || self.material == b"void" {
            return Ok(-1);
        }
        let name = if !self.material.is_empty() {
            &self.material
        } else if !self.group.is_empty() {
            &self.group
        } else {
            return Ok(-1);
        };
        let name = String::from_utf8_lossy(name);
        match self.mods.lookup(&name) {
            Some(m) => Ok(m as i32),
            None => Err(Error::user(format!("{}: undefined modifier \"{name}\"", self.name))),
        }
    }

    fn statement(&mut self, st: &Statements, unknown: &mut usize) -> Result<()> {
        let w0 = st.word(0);
        let n = st.len();
        match w0 {
            b"v" => {
                let p = floats::<3>(st).ok_or_else(|| self.syntax(st, "bad vertex"))?;
                self.mesh.verts.v.push(p);
            }
            b"vn" => {
                let n = floats::<3>(st).ok_or_else(|| self.syntax(st, "bad normal"))?;
                let mut nv = Vec3::from_array(n);
                if normalize_as_built(&mut nv) == 0.0 {
                    return Err(self.syntax(st, "zero normal"));
                }
                self.mesh.verts.vn.push(nv.to_array());
            }
            b"vt" => {
                if let Some(uv) = floats::<2>(st) {
                    self.mesh.verts.vt.push(uv);
                } else {
                    *unknown += 1;
                }
            }
            b"f" => match n - 1 {
                0..=2 => return Err(self.syntax(st, "too few vertices")),
                3 => {
                    let c = [1, 2, 3].map(|i| self.mesh.verts.corner(st.word(i)));
                    match c {
                        [Some(a), Some(b), Some(c)] => self.triangle([a, b, c])?,
                        _ => {
                            warning("bad vertex reference");
                            return Err(self.syntax(st, "bad triangle"));
                        }
                    }
                }
                k => {
                    if !self.face(st, k)? {
                        return Err(self.syntax(st, "bad face"));
                    }
                }
            },
            b"usemap" => {}
            b"usemtl" => {
                self.material.clear();
                self.material.extend_from_slice(st.word(1));
            }
            b"o" => {}
            b"g" => {
                self.group.clear();
                self.group.extend_from_slice(st.word(1));
            }
            _ if w0[0] == b'#' => {}
            _ => *unknown += 1,
        }
        Ok(())
    }

    /// `putface`: a face of `k` corners (words 1..=k). False for a bad
    /// vertex reference (the "bad face" error).
    fn face(&mut self, st: &Statements, k: usize) -> Result<bool> {
        let verts = &self.mesh.verts;
        let mut ax = None;
        for i in (0..=k - 3).rev() {
            let c = [i, i + 1, i + 2].map(|j| verts.corner(st.word(j + 1)));
            if let [Some(a), Some(b), Some(c)] = c {
                ax = faces::dominant_axis([a, b, c].map(|x| verts.pos(x)));
                if ax.is_some() {
                    break;
                }
            }
        }
        let Some(ax) = ax else {
            return Ok(true); // a degenerate face is ignored
        };
        let ax = (ax + 1) % 3;
        let ay = (ax + 1) % 3;
        let mut corners = Vec::with_capacity(k);
        let mut flat = Vec::with_capacity(k);
        for i in 0..k {
            let Some(c) = verts.corner(st.word(i + 1)) else {
                warning("bad vertex reference");
                return Ok(false);
            };
            let p = verts.pos(c);
            corners.push(c);
            flat.push([p[ax], p[ay]]);
        }
        let reverse = faces::area(&flat) < 0.0;
        let simple = faces::triangulate(&flat, |a, b, c| {
            if reverse {
                self.triangle([corners[c], corners[b], corners[a]])
            } else {
                self.triangle([corners[a], corners[b], corners[c]])
            }
        })?;
        if !simple {
            warning(format!("self-intersecting face with {k} vertices"));
        }
        Ok(true)
    }

    /// `puttri` and `cvtri`: one triangle, kept unless degenerate.
    fn triangle(&mut self, mut c: [Corner; 3]) -> Result<()> {
        let mat = self.material()?;
        let verts = &self.mesh.verts;
        let mut vn = None;
        if let [Some(a), Some(b), Some(cc)] = c.map(|x| x.vn) {
            let n = [a, b, cc].map(|i| Vec3::from_array(verts.vn[i as usize]));
            let p = c.map(|x| verts.pos(x));
            let fl = flat_tri(p, n);
            match fl {
                Flatness::Degenerate => {
                    warning("degenerate triangle");
                    return Ok(());
                }
                Flatness::Flat | Flatness::Bent => {}
                Flatness::ReversedFlat | Flatness::ReversedBent => c.swap(0, 2),
            }
            if matches!(fl, Flatness::Bent | Flatness::ReversedBent) {
                vn = Some([c[0].vn, c[1].vn, c[2].vn].map(|x| x.unwrap_or(0)));
            }
        }
        let vt = match c.map(|x| x.vt) {
            [Some(a), Some(b), Some(cc)] => Some([a, b, cc]),
            _ => None,
        };
        let p = c.map(|x| verts.pos(x));
        let uvs = vt.map(|t| t.map(|i| verts.vt[i as usize]));
        let obj = self.scene.len() + self.mesh.tris.len();
        self.scratch.name = format!("t{obj}").into();
        self.scratch.rargs.clear();
        for q in &p {
            self.scratch.rargs.extend_from_slice(&q.to_array());
        }
        let f = face_setup(&self.scratch, true)?;
        let m = &mut self.mesh;
        m.leftover = f.area == 0.0;
        if m.leftover {
            return Ok(());
        }
        for q in &p {
            m.lo = m.lo.min(*q);
            m.hi = m.hi.max(*q);
        }
        for uv in uvs.iter().flatten() {
            for j in 0..2 {
                m.uvlim[0][j] = m.uvlim[0][j].min(uv[j]);
                m.uvlim[1][j] = m.uvlim[1][j].max(uv[j]);
            }
        }
        m.tris.push(Tri { v: c.map(|x| x.v), vn, vt, mat });
        m.faces.push(f);
        Ok(())
    }
}

/// Read the OBJ text into triangles (`wfreadobj`).
fn read_obj(text: &[u8], name: &str, scene: &Scene) -> Result<Mesh> {
    let mut r = Reader {
        name,
        scene,
        mods: ModifierTable::from_objects(&scene.objects),
        havemats: !scene.is_empty(),
        material: Vec::new(),
        group: Vec::new(),
        mesh: Mesh {
            verts: Vertices::default(),
            tris: Vec::new(),
            faces: Vec::new(),
            lo: Vec3::splat(f64::MAX),
            hi: Vec3::splat(-f64::MAX),
            uvlim: [[f64::MAX; 2], [-f64::MAX; 2]],
            leftover: false,
        },
        scratch: Object {
            otype: ObjType::Polygon,
            name: Default::default(),
            modifier: None,
            sargs: Box::default(),
            rargs: Vec::with_capacity(9),
            loc: Location::new(name, 0),
        },
    };
    let mut st = Statements::new(text, OBJ2MESH_LIMITS);
    let (mut nstats, mut unknown) = (0usize, 0usize);
    while st.next_statement() {
        r.statement(&st, &mut unknown)?;
        nstats += 1;
    }
    if unknown > 0 {
        warning(format!("{unknown} of {nstats} statements unrecognized"));
    }
    Ok(r.mesh)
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

/// Turn the leaves' object numbers into triangle IDs (`cvmeshoct`): the
/// tree is walked from child 7 down, each leaf's triangles from the
/// highest number, so triangles meet the patches in Radiance's order.
fn convert_leaves(
    node: &mut OctNode,
    first: ObjIndex,
    mesh: &Mesh,
    patches: &mut Patches,
    ids: &mut [u32],
) -> Result<()> {
    match node {
        OctNode::Empty => Ok(()),
        OctNode::Tree(kids) => {
            for k in kids.iter_mut().rev() {
                convert_leaves(k, first, mesh, patches, ids)?;
            }
            Ok(())
        }
        OctNode::Full(set) => {
            let mut out: Vec<ObjIndex> = Vec::with_capacity(set.len());
            for &o in set.iter().rev() {
                let t = o.checked_sub(first).ok_or_else(|| Error::user("non-face in mesh"))?;
                if ids[t] == u32::MAX {
                    ids[t] = patches.add_triangle(&mesh_verts(mesh, &mesh.tris[t]), mesh.tris[t].mat)?;
                }
                out.push(ids[t] as ObjIndex);
            }
            out.sort_unstable();
            out.dedup();
            *node = OctNode::Full(out.into());
            Ok(())
        }
    }
}

fn mesh_verts(mesh: &Mesh, t: &Tri) -> [MeshVert; 3] {
    let vs = &mesh.verts;
    std::array::from_fn(|i| {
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
    })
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
    let mesh = read_obj(text, name, scene)?;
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
    for i in first..first + ntri {
        builder.add(&mut root, org, size, i).map_err(fail)?;
    }
    if mesh.leftover {
        warning(format!("zero area for polygon \"t{}\"", first + ntri));
    }
    drop(builder);
    drop(cells);
    let mut tree = combine(root);
    if tree == OctNode::Empty {
        warning("mesh is empty");
    }
    let mut patches = Patches::new(org, size, uvlim);
    let mut ids = vec![u32::MAX; ntri];
    convert_leaves(&mut tree, first, &mesh, &mut patches, &mut ids).map_err(fail)?;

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
