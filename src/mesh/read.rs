//! Reading `.rtm` files (readmesh.c's layout, octree-file.md §7), with the
//! consistency checks Radiance's `checkmesh` makes, as errors naming the file.

use std::io::Read;

use super::{Mesh, Triangle, MESHMAGIC, MESH_FORMAT, MT_N, MT_UV, MT_V};
use crate::error::{warning, Error, Result};
use crate::io::header::read_header;
use crate::io::octree::{atof, Decoder, OctNode};
use crate::{Vec3, FTINY};

/// Read the mesh file at `path` (already found on RAYPATH); `name` is the
/// name the scene gave, kept as the mesh's name.
pub fn read_mesh(path: &str, name: &str) -> Result<Mesh> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(&format!("cannot open mesh file \"{path}\""), &e))?;
    let mut reader = std::io::BufReader::new(file);
    let mut data = Vec::new();
    reader.read_to_end(&mut data).map_err(|e| Error::system(format!("({path}): read error: {e}")))?;
    read_mesh_bytes(&data, path, name)
}

/// Read a mesh from the bytes of a whole file; `path` names it in errors.
pub fn read_mesh_bytes(data: &[u8], path: &str, name: &str) -> Result<Mesh> {
    let err = |msg: &str| Error::user(format!("({path}): {msg}"));
    let mut cursor: &[u8] = data;
    let header = match read_header(&mut cursor).map_err(|e| err(&format!("read error: {e}")))? {
        Some(h) if h.format_is(MESH_FORMAT) => h,
        Some(h) if h.format.is_some() => return Err(err("wrong input format")),
        _ => return Err(err("bad header")),
    };
    let mut d = Decoder::new(cursor, path, 2);
    let magic = d.int(2)?;
    let width = magic - MESHMAGIC;
    if !(1..=8).contains(&width) {
        return Err(err("incompatible mesh format"));
    }
    d.width = width as usize;
    let cube: Vec<f64> = (0..4).map(|_| d.string().map(|s| atof(&s))).collect::<Result<_>>()?;
    let mut uvlim = [[0.0; 2]; 2];
    for i in 0..2 {
        for lim in &mut uvlim {
            lim[i] = d.r.real().ok_or_else(|| err("truncated mesh file"))?;
        }
    }
    let tree = d.tree(0)?;
    let materials = d.scene()?;
    let npatches = d.int(4)?;
    if npatches < 0 {
        return Err(err("bad number of patches"));
    }
    let mut mesh = Mesh {
        name: name.to_string(),
        header: header.lines,
        origin: Vec3::new(cube[0], cube[1], cube[2]),
        size: cube[3],
        uvlim,
        materials,
        xyz: Vec::new(),
        normals: Vec::new(),
        uv: Vec::new(),
        triangles: Vec::new(),
    };
    let mut patches = Vec::new();
    for _ in 0..npatches {
        patches.push(read_patch(&mut d, &mut mesh, &err)?);
    }
    finish(&mut mesh, &patches, &tree, &err)?;
    Ok(mesh)
}

/// Where a patch's vertices start in the flat arrays, how many it has, and
/// its joiner triangles (resolved once every patch is read, since a joiner
/// may name a vertex of a later patch).
struct Patch {
    base: u32,
    nverts: u32,
    has_uv: bool,
    j1: Vec<(i64, u8, u8, i16)>,
    j2: Vec<(i64, i64, u8, i16)>,
}

fn read_patch(d: &mut Decoder, mesh: &mut Mesh, err: &dyn Fn(&str) -> Error) -> Result<Patch> {
    let flags = d.int(1)? as u8;
    if flags & MT_V == 0 || flags & !(MT_V | MT_N | MT_UV) != 0 {
        return Err(err("bad patch flags"));
    }
    let nverts = d.int(2)?;
    if !(1..=256).contains(&nverts) {
        return Err(err("bad number of patch vertices"));
    }
    let base = mesh.xyz.len() as u32;
    for _ in 0..nverts {
        let q = [d.int(4)?, d.int(4)?, d.int(4)?];
        mesh.xyz.push(q.map(|x| x as u32));
    }
    // Normals and (u, v) are kept by vertex number for every vertex once
    // some patch has them (0: none).
    if flags & MT_N != 0 {
        mesh.normals.resize(base as usize, 0);
        for _ in 0..nverts {
            mesh.normals.push(d.int(4)? as i32);
        }
    }
    if flags & MT_UV != 0 {
        mesh.uv.resize(base as usize, [0; 2]);
        for _ in 0..nverts {
            let q = [d.int(4)? as u32, d.int(4)? as u32];
            mesh.uv.push(q);
        }
    }
    let ntris = d.int(2)?;
    if !(0..=512).contains(&ntris) {
        return Err(err("bad number of local triangles"));
    }
    let mut local = Vec::with_capacity(ntris as usize);
    for _ in 0..ntris {
        let v = [d.int(1)?, d.int(1)?, d.int(1)?].map(|x| (x & 0xff) as u32);
        if v.iter().any(|&x| x >= nverts as u32) {
            return Err(err("bad local triangle index"));
        }
        local.push(v);
    }
    let nmats = d.int(2)?;
    let mats: Vec<i16> = if nmats > 1 {
        (0..ntris).map(|_| d.int(2).map(|m| m as i16)).collect::<Result<_>>()?
    } else {
        vec![d.int(2)? as i16; ntris as usize]
    };
    for (v, m) in local.into_iter().zip(mats) {
        mesh.triangles.push(Triangle { v: v.map(|x| x + base), material: m });
    }
    let nj1 = d.int(2)?;
    if !(0..=256).contains(&nj1) {
        return Err(err("bad number of joiner triangles"));
    }
    let mut j1 = Vec::with_capacity(nj1 as usize);
    for _ in 0..nj1 {
        j1.push((d.int(4)?, d.int(1)? as u8, d.int(1)? as u8, d.int(2)? as i16));
    }
    let nj2 = d.int(2)?;
    if !(0..=256).contains(&nj2) {
        return Err(err("bad number of double joiner triangles"));
    }
    let mut j2 = Vec::with_capacity(nj2 as usize);
    for _ in 0..nj2 {
        j2.push((d.int(4)?, d.int(4)?, d.int(1)? as u8, d.int(2)? as i16));
    }
    Ok(Patch { base, nverts: nverts as u32, has_uv: flags & MT_UV != 0, j1, j2 })
}

/// Resolve the joiners and make checkmesh's checks.
fn finish(mesh: &mut Mesh, patches: &[Patch], tree: &OctNode, err: &dyn Fn(&str) -> Error) -> Result<()> {
    if mesh.size <= FTINY {
        return Err(err("illegal octree bounds in mesh"));
    }
    let nouvbounds =
        mesh.uvlim[1][0] - mesh.uvlim[0][0] <= FTINY || mesh.uvlim[1][1] - mesh.uvlim[0][1] <= FTINY;
    if *tree == OctNode::Empty {
        warning(format!("({}): empty mesh octree", mesh.name));
    }
    for o in &mesh.materials.objects {
        if !o.otype.is_modifier() {
            return Err(err(&format!("non-modifier in mesh ({})", o.describe())));
        }
    }
    let nmats = mesh.materials.len() as i64;
    if patches.is_empty() {
        warning(format!("({}): no patches in mesh", mesh.name));
    }
    let vertex = |id: i64| -> Option<u32> {
        let p = patches.get(usize::try_from(id >> 8).ok()?)?;
        let local = (id & 0xff) as u32;
        (local < p.nverts).then_some(p.base + local)
    };
    let bad_mat = |m: i16| nmats > 0 && (m < 0 || m as i64 >= nmats);
    if nmats > 0 && mesh.triangles.iter().any(|t| bad_mat(t.material)) {
        return Err(err("bad local triangle material"));
    }
    for p in patches {
        if nouvbounds && p.has_uv {
            return Err(err("unreferenced uv coordinates"));
        }
        for &(v1, v2, v3, m) in &p.j1 {
            if bad_mat(m) {
                return Err(err("bad j1 triangle material"));
            }
            let a = vertex(v1).ok_or_else(|| err("bad j1 triangle joiner"))?;
            if v2 as u32 >= p.nverts || v3 as u32 >= p.nverts {
                return Err(err("bad j1 triangle local index"));
            }
            mesh.triangles.push(Triangle { v: [a, p.base + v2 as u32, p.base + v3 as u32], material: m });
        }
        for &(v1, v2, v3, m) in &p.j2 {
            if bad_mat(m) {
                return Err(err("bad j2 triangle material"));
            }
            let (Some(a), Some(b)) = (vertex(v1), vertex(v2)) else {
                return Err(err("bad j2 triangle joiner"));
            };
            if v3 as u32 >= p.nverts {
                return Err(err("bad j2 triangle local index"));
            }
            mesh.triangles.push(Triangle { v: [a, b, p.base + v3 as u32], material: m });
        }
    }
    if !mesh.normals.is_empty() {
        mesh.normals.resize(mesh.xyz.len(), 0);
    }
    if !mesh.uv.is_empty() {
        mesh.uv.resize(mesh.xyz.len(), [0; 2]);
    }
    if nmats <= 0 {
        for t in &mut mesh.triangles {
            t.material = -1;
        }
    }
    mesh.xyz.shrink_to_fit();
    mesh.normals.shrink_to_fit();
    mesh.uv.shrink_to_fit();
    mesh.triangles.shrink_to_fit();
    Ok(())
}
