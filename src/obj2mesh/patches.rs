//! The mesh's vertex patches (octree-file.md §7): vertices are quantised in
//! the mesh cube and uv range, shared by equal encodings, and dealt out to
//! patches of 256; a triangle goes to its vertices' patch when they share
//! one (512 at most), else it joins patches as a single joiner (two
//! vertices in one patch) or double joiner (three patches), as Radiance's
//! `addmeshtri` assigns them.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::error::{Error, Result};
use crate::Vec3;

/// Vertex flags: position (always), normal, uv.
pub const MT_V: u8 = 1;
pub const MT_N: u8 = 2;
pub const MT_UV: u8 = 4;

/// A vertex to add: position, and a unit normal and uv when flagged.
#[derive(Clone, Copy, Debug)]
pub struct MeshVert {
    pub flags: u8,
    pub pos: Vec3,
    pub norm: Vec3,
    pub uv: [f64; 2],
}

/// A joiner with one foreign vertex (full vertex ID) and two local ones.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Join1 {
    pub v1j: u32,
    pub v2: u8,
    pub v3: u8,
    pub mat: i32,
}

/// A joiner with two foreign vertices and one local one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Join2 {
    pub v1j: u32,
    pub v2j: u32,
    pub v3: u8,
    pub mat: i32,
}

/// One patch of up to 256 vertices and its triangles.
#[derive(Clone, Debug, Default)]
pub struct Patch {
    pub xyz: Vec<[u32; 3]>,
    /// Normal codes, present once a vertex with a normal arrived (earlier
    /// vertices hold 0).
    pub norm: Option<Vec<i32>>,
    pub uv: Option<Vec<[u32; 2]>>,
    pub tris: Vec<[u8; 3]>,
    /// Material of every local triangle while they all agree.
    pub solemat: i32,
    /// Per-triangle materials once they differ.
    pub trimat: Option<Vec<i32>>,
    pub j1: Vec<Join1>,
    pub j2: Vec<Join2>,
}

const MAX_VERTS: usize = 256;
const MAX_TRIS: usize = 512;
const MAX_JOINERS: usize = 256;
const MAX_PATCHES: usize = 1 << 22;

/// A vertex's encoding, the key that makes vertices shared.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct Key {
    flags: u8,
    xyz: [u32; 3],
    norm: i32,
    uv: [u32; 2],
}

/// A multiply-rotate hasher: keys are already well-mixed integers.
#[derive(Default)]
struct FastHasher(u64);

impl Hasher for FastHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u8(&mut self, v: u8) {
        self.write_u64(v as u64);
    }
    fn write_u32(&mut self, v: u32) {
        self.write_u64(v as u64);
    }
    fn write_i32(&mut self, v: i32) {
        self.write_u64(v as u32 as u64);
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

/// C's `(uint32)` of a non-negative double on x86-64: through a 64-bit
/// integer, so 2^32 wraps to 0.
fn to_u32(x: f64) -> u32 {
    x as i64 as u32
}

/// The mesh being built: cube, uv limits, patches.
pub struct Patches {
    org: Vec3,
    size: f64,
    uvlim: [[f64; 2]; 2],
    lookup: HashMap<Key, u32, BuildHasherDefault<FastHasher>>,
    pub patches: Vec<Patch>,
    /// One more than the highest material index used.
    pub nmats: i32,
}

impl Patches {
    pub fn new(org: Vec3, size: f64, uvlim: [[f64; 2]; 2]) -> Patches {
        Patches { org, size, uvlim, lookup: HashMap::default(), patches: Vec::new(), nmats: 0 }
    }

    /// Find or add a vertex; its ID is patch·256 + index. `None` when it
    /// lies outside the cube or uv limits.
    fn vertex(&mut self, v: &MeshVert) -> Result<Option<u32>> {
        let mut key = Key { flags: v.flags, xyz: [0; 3], norm: 0, uv: [0; 2] };
        for i in 0..3 {
            let (p, o) = (v.pos[i], self.org[i]);
            if p < o || p >= o + self.size {
                return Ok(None);
            }
            key.xyz[i] = to_u32(4294967296.0 * (p - o) / self.size);
        }
        if v.flags & MT_N != 0 {
            key.norm = crate::io::dircode::encode_dir(v.norm);
        }
        if v.flags & MT_UV != 0 {
            for i in 0..2 {
                let (lo, hi) = (self.uvlim[0][i], self.uvlim[1][i]);
                if v.uv[i] <= lo || v.uv[i] >= hi {
                    return Ok(None);
                }
                key.uv[i] = to_u32(4294967296.0 * (v.uv[i] - lo) / (hi - lo));
            }
        }
        if let Some(&id) = self.lookup.get(&key) {
            return Ok(Some(id));
        }
        if self.patches.last().is_none_or(|p| p.xyz.len() >= MAX_VERTS) {
            if self.patches.len() >= MAX_PATCHES {
                return Err(Error::user("too many mesh patches"));
            }
            self.patches.push(Patch::default());
        }
        let pn = self.patches.len() - 1;
        let p = &mut self.patches[pn];
        let k = p.xyz.len();
        p.xyz.push(key.xyz);
        if key.flags & MT_N != 0 || p.norm.is_some() {
            p.norm.get_or_insert_with(|| vec![0; k]).push(key.norm);
        }
        if key.flags & MT_UV != 0 || p.uv.is_some() {
            p.uv.get_or_insert_with(|| vec![[0; 2]; k]).push(key.uv);
        }
        let id = (pn as u32) << 8 | k as u32;
        self.lookup.insert(key, id);
        Ok(Some(id))
    }

    /// Add a triangle with material `mat` (−1 void); gives its triangle ID
    /// (patch·1024 + local index, 0x200 + single joiner, 0x300 + double).
    pub fn add_triangle(&mut self, tv: &[MeshVert; 3], mat: i32) -> Result<u32> {
        if tv[0].flags & tv[1].flags & tv[2].flags & MT_V == 0 {
            return Err(Error::user("addmeshtri failed"));
        }
        let mut vid = [0u32; 3];
        for i in 0..3 {
            vid[i] = self.vertex_id(&tv[i])?;
        }
        self.add_triangle_ids(vid, mat)
    }

    /// Find or add a vertex (with a position) as [`add_triangle`] does.
    pub fn vertex_id(&mut self, v: &MeshVert) -> Result<u32> {
        self.vertex(v)?.ok_or_else(|| Error::user("addmeshtri failed"))
    }

    /// [`add_triangle`] with its vertices found already.
    pub fn add_triangle_ids(&mut self, mut vid: [u32; 3], mat: i32) -> Result<u32> {
        if mat >= 0 && mat >= self.nmats {
            self.nmats = mat + 1;
        }
        let mut pn = vid.map(|v| (v >> 8) as usize);
        if pn[0] == pn[1] && pn[1] == pn[2] {
            let p = &mut self.patches[pn[0]];
            if p.tris.len() < MAX_TRIS {
                let t = p.tris.len();
                p.tris.push(vid.map(|v| v as u8));
                if t == 0 {
                    p.solemat = mat;
                } else if p.trimat.is_none() && mat != p.solemat {
                    p.trimat = Some(vec![p.solemat; t]);
                }
                if let Some(tm) = &mut p.trimat {
                    tm.push(mat);
                }
                return Ok((pn[0] as u32) << 10 | t as u32);
            }
        } else if pn[0] == pn[1] {
            vid.rotate_right(1);
            pn.rotate_right(1);
        } else if pn[0] == pn[2] {
            vid.rotate_left(1);
            pn.rotate_left(1);
        }
        if pn[1] == pn[2] {
            let p = &mut self.patches[pn[1]];
            if p.j1.len() < MAX_JOINERS {
                let j = p.j1.len();
                p.j1.push(Join1 { v1j: vid[0], v2: vid[1] as u8, v3: vid[2] as u8, mat });
                return Ok((pn[1] as u32) << 10 | 0x200 | j as u32);
            }
        }
        // Double joiner: in the patch (first of the least loaded) that has
        // the fewest.
        let mut k = 0;
        for i in 1..3 {
            if self.patches[pn[i]].j2.len() < self.patches[pn[k]].j2.len() {
                k = i;
            }
        }
        let p = &mut self.patches[pn[k]];
        if p.j2.len() >= MAX_JOINERS {
            return Err(Error::user("too many patch triangles in addmeshtri"));
        }
        let j = p.j2.len();
        let local = vid[k] as u8;
        let (v1j, v2j) = match k {
            0 => (vid[1], vid[2]),
            1 => (vid[2], vid[0]),
            _ => (vid[0], vid[1]),
        };
        p.j2.push(Join2 { v1j, v2j, v3: local, mat });
        Ok((pn[k] as u32) << 10 | 0x300 | j as u32)
    }

    /// `checkmesh`'s material tests: with materials, every triangle must
    /// have one (void ones are refused).
    pub fn check_materials(&self) -> Result<()> {
        if self.nmats <= 0 {
            return Ok(());
        }
        let bad = |m: i32| m < 0 || m >= self.nmats;
        for p in &self.patches {
            if !p.tris.is_empty() {
                let any_bad = match &p.trimat {
                    None => bad(p.solemat),
                    Some(tm) => tm.iter().any(|&m| bad(m)),
                };
                if any_bad {
                    return Err(Error::user("bad local triangle material"));
                }
            }
            if p.j1.iter().any(|j| bad(j.mat)) {
                return Err(Error::user("bad j1 triangle material"));
            }
            if p.j2.iter().any(|j| bad(j.mat)) {
                return Err(Error::user("bad j2 triangle material"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vert(x: f64, y: f64) -> MeshVert {
        MeshVert { flags: MT_V, pos: Vec3::new(x, y, 0.0), norm: Vec3::ZERO, uv: [0.0; 2] }
    }

    #[test]
    fn shared_vertices_and_local_triangles() {
        let mut m = Patches::new(Vec3::splat(-1.0), 4.0, [[0.0; 2]; 2]);
        let a = [vert(0.0, 0.0), vert(1.0, 0.0), vert(1.0, 1.0)];
        let b = [vert(0.0, 0.0), vert(1.0, 1.0), vert(0.0, 1.0)];
        assert_eq!(m.add_triangle(&a, 0).unwrap(), 0);
        assert_eq!(m.add_triangle(&b, 1).unwrap(), 1);
        assert_eq!(m.patches.len(), 1);
        assert_eq!(m.patches[0].xyz.len(), 4);
        assert_eq!(m.patches[0].tris, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(m.patches[0].trimat, Some(vec![0, 1]));
        assert_eq!(m.nmats, 2);
        assert_eq!(m.patches[0].xyz[1], [1 << 31, 1 << 30, 1 << 30]);
    }

    #[test]
    fn joiners_across_patches() {
        let mut m = Patches::new(Vec3::splat(-1.0), 1024.0, [[0.0; 2]; 2]);
        // Fill patch 0 with 256 distinct vertices (86 triangles).
        for i in 0..85 {
            let x = 3.0 * i as f64;
            m.add_triangle(&[vert(x, 0.0), vert(x + 1.0, 0.0), vert(x + 2.0, 1.0)], -1).unwrap();
        }
        assert_eq!(m.add_triangle(&[vert(0.0, 0.0), vert(1.0, 0.0), vert(300.0, 1.0)], -1).unwrap(), 85);
        let id = m.add_triangle(&[vert(0.0, 0.0), vert(500.0, 0.0), vert(1.0, 0.0)], -1).unwrap();
        // Vertex 500 starts patch 1; two vertices in patch 0: a single
        // joiner of patch 0 whose foreign vertex is patch 1's first.
        assert_eq!(id, 0x200);
        assert_eq!(m.patches[0].j1[0], Join1 { v1j: 256, v2: 1, v3: 0, mat: -1 });
        let id = m.add_triangle(&[vert(501.0, 0.0), vert(0.0, 0.0), vert(502.0, 1.0)], -1).unwrap();
        assert_eq!(id, 1 << 10 | 0x200);
        assert_eq!(m.patches[1].j1[0], Join1 { v1j: 0, v2: 2, v3: 1, mat: -1 });
    }
}
