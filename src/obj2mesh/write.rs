//! The `Radiance_tmesh` file (octree-file.md §7): header, magic, cube, uv
//! limits, the tree of triangle IDs, the materials' scene section, the
//! patches.

use super::patches::{Patch, MT_N, MT_UV, MT_V};
use crate::io::header::{write_header, RADIANCE_ID};
use crate::io::octree::{put_scene_objects, put_tree, Cube, OctNode, WRITE_WIDTH};
use crate::io::portable::{put_int, put_real, put_str};
use crate::scene::Object;

/// The mesh file format name.
pub const MESH_FORMAT: &str = "Radiance_tmesh";
/// 1·8 + 311: the magic number before the integer width is added.
pub const MESH_MAGIC: i64 = 1 * 8 + 311;

/// What [`encode_mesh`] writes.
pub struct MeshOut<'a> {
    pub cube: &'a Cube,
    /// `[[umin, vmin], [umax, vmax]]`.
    pub uvlim: [[f64; 2]; 2],
    pub tree: &'a OctNode,
    pub materials: &'a [Object],
    pub patches: &'a [Patch],
}

/// The header of a mesh file with this command line.
pub fn header(command: &str) -> Vec<u8> {
    let mut out = Vec::new();
    write_header(&mut out, &[RADIANCE_ID.to_string(), command.to_string()], MESH_FORMAT);
    out
}

/// The bytes of a mesh file as obj2mesh writes them, after `header`.
pub fn encode_mesh(header: Vec<u8>, m: &MeshOut) -> Vec<u8> {
    let mut out = header;
    put_int(&mut out, MESH_MAGIC + WRITE_WIDTH as i64, 2);
    for s in &m.cube.strings {
        put_str(&mut out, s);
    }
    for i in 0..2 {
        put_real(&mut out, m.uvlim[0][i]);
        put_real(&mut out, m.uvlim[1][i]);
    }
    put_tree(&mut out, m.tree);
    put_scene_objects(&mut out, m.materials);
    put_int(&mut out, m.patches.len() as i64, 4);
    for p in m.patches {
        put_patch(&mut out, p);
    }
    out
}

fn put_patch(out: &mut Vec<u8>, p: &Patch) {
    let mut flags = MT_V;
    if p.norm.is_some() {
        flags |= MT_N;
    }
    if p.uv.is_some() {
        flags |= MT_UV;
    }
    put_int(out, flags as i64, 1);
    put_int(out, p.xyz.len() as i64, 2);
    for v in &p.xyz {
        for &q in v {
            put_int(out, q as i64, 4);
        }
    }
    if let Some(n) = &p.norm {
        for &c in n {
            put_int(out, c as i64, 4);
        }
    }
    if let Some(uv) = &p.uv {
        for v in uv {
            for &q in v {
                put_int(out, q as i64, 4);
            }
        }
    }
    put_int(out, p.tris.len() as i64, 2);
    for t in &p.tris {
        out.extend_from_slice(t);
    }
    match &p.trimat {
        None => {
            put_int(out, 1, 2);
            put_int(out, p.solemat as i64, 2);
        }
        Some(tm) => {
            put_int(out, tm.len() as i64, 2);
            for &m in tm {
                put_int(out, m as i64, 2);
            }
        }
    }
    put_int(out, p.j1.len() as i64, 2);
    for j in &p.j1 {
        put_int(out, j.v1j as i64, 4);
        out.push(j.v2);
        out.push(j.v3);
        put_int(out, j.mat as i64, 2);
    }
    put_int(out, p.j2.len() as i64, 2);
    for j in &p.j2 {
        put_int(out, j.v1j as i64, 4);
        put_int(out, j.v2j as i64, 4);
        out.push(j.v3);
        put_int(out, j.mat as i64, 2);
    }
}

/// Leaves, empty leaves and set members of a tree.
fn tally(node: &OctNode, t: &mut [usize; 3]) {
    match node {
        OctNode::Empty => t[1] += 1,
        OctNode::Full(set) => {
            t[0] += 1;
            t[2] += set.len();
        }
        OctNode::Tree(kids) => kids.iter().for_each(|k| tally(k, t)),
    }
}

/// Sizes of Radiance's patch structures, for `-v`'s memory figure.
const PATCH_STRUCT: usize = 72;
const PTRI: usize = 3;
const PJOIN1: usize = 8;
const PJOIN2: usize = 12;

/// obj2mesh `-v`'s statistics (`printmeshstats`).
pub fn statistics(tree: &OctNode, patches: &[Patch], nmats: usize) -> String {
    let mut t = [0usize; 3];
    tally(tree, &mut t);
    let [full, empty, members] = t;
    let (mut v, mut n, mut uv, mut ns, mut uvs, mut tris, mut j1, mut j2) = (0, 0, 0, 0, 0, 0, 0, 0);
    for p in patches {
        v += p.xyz.len();
        if let Some(codes) = &p.norm {
            n += codes.iter().filter(|&&c| c != 0).count();
            ns += codes.len();
        }
        if let Some(q) = &p.uv {
            uv += q.iter().filter(|q| q[0] != 0).count();
            uvs += q.len();
        }
        tris += p.tris.len();
        j1 += p.j1.len();
        j2 += p.j2.len();
    }
    let bytes = patches.len() * PATCH_STRUCT + v * 12 + ns * 4 + uvs * 8 + tris * PTRI + j1 * PJOIN1 + j2 * PJOIN2;
    let pct = |a: usize, b: usize| crate::io::cformat::format_f(100.0 * a as f64 / b as f64, 1);
    let all = tris + j1 + j2;
    format!(
        "Mesh statistics:\n\t{nmats} materials\n\t{} patches ({} MBytes)\n\t{v} vertices ({}% w/ normals, {}% w/ uv)\n\t{all} triangles ({}% local, {}% joiner)\n\t{} leaves in octree ({}% empty, {} avg. set size)\n",
        patches.len(),
        crate::io::cformat::format_f(bytes as f64 / (1024.0 * 1024.0), 2),
        pct(n, v),
        pct(uv, v),
        pct(tris, all),
        pct(j1, all),
        full + empty,
        pct(empty, full + empty),
        crate::io::cformat::format_f(members as f64 / full as f64, 2),
    )
}
