//! Radiance triangle meshes (`.rtm`, FORMAT=Radiance_tmesh, written by
//! `obj2mesh`; octree-file.md §7): reading a mesh file into a compact
//! in-memory mesh, and the geometry of its triangles as Radiance's renderer
//! sees it (vertex positions decoded from the patch quantisation, per-vertex
//! normals and (u, v) coordinates, barycentric interpolation).
//!
//! A mesh is stored once however many `mesh` primitives place it: vertices
//! keep the file's 32-bit quantised coordinates (12 bytes each) and are
//! decoded when a triangle is intersected, exactly as Radiance decodes them.

pub mod read;
pub mod triangle;

pub use read::{read_mesh, read_mesh_bytes};

use crate::io::dircode::decode_dir;
use crate::scene::Scene;
use crate::Vec3;

/// FORMAT value of mesh files.
pub const MESH_FORMAT: &str = "Radiance_tmesh";

/// `MESHMAGIC`: the magic number is this plus the object-index width.
pub const MESHMAGIC: i64 = 319;

/// Vertex flags of a patch (`MT_V`, `MT_N`, `MT_UV`).
pub const MT_V: u8 = 1;
pub const MT_N: u8 = 2;
pub const MT_UV: u8 = 4;

/// One triangle: three vertex numbers (positions in the mesh's flat vertex
/// arrays, in the order of Radiance's vertex IDs) and its material (an index
/// into the mesh's materials, −1 for void).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Triangle {
    pub v: [u32; 3],
    pub material: i16,
}

/// A mesh as read from its file.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// The file's name as the scene gave it.
    pub name: String,
    /// Header lines (without FORMAT).
    pub header: Vec<String>,
    /// The mesh's cube: origin and size (vertex quantisation frame).
    pub origin: Vec3,
    pub size: f64,
    /// (u, v) limits: `uvlim[0]` minima, `uvlim[1]` maxima.
    pub uvlim: [[f64; 2]; 2],
    /// The materials the mesh carries (its scene section).
    pub materials: Scene,
    /// Quantised positions, by vertex number.
    pub xyz: Vec<[u32; 3]>,
    /// Normal direction codes by vertex number (0: none); empty when no
    /// patch has normals.
    pub normals: Vec<i32>,
    /// Quantised (u, v) by vertex number (u = 0: none); empty when no
    /// patch has texture coordinates.
    pub uv: Vec<[u32; 2]>,
    pub triangles: Vec<Triangle>,
}

/// One triangle's vertices as Radiance's `getmeshtri` gives them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleVertices {
    pub v: [Vec3; 3],
    /// Normals, when all three vertices have one.
    pub n: Option<[Vec3; 3]>,
    /// (u, v), when all three vertices have them.
    pub uv: Option<[[f64; 2]; 3]>,
}

impl Mesh {
    /// A vertex position (`getmeshvert`): the cube origin plus the
    /// quantised coordinate's centre scaled by size/2³².
    #[inline]
    pub fn position(&self, vertex: u32) -> Vec3 {
        self.decode(self.xyz[vertex as usize])
    }

    /// The position of quantised coordinates `q` (see [`position`](Self::position)).
    #[inline]
    pub fn decode(&self, q: [u32; 3]) -> Vec3 {
        let vres = (1.0 / 4294967296.0) * self.size;
        Vec3::new(
            self.origin.x + (q[0] as f64 + 0.5) * vres,
            self.origin.y + (q[1] as f64 + 0.5) * vres,
            self.origin.z + (q[2] as f64 + 0.5) * vres,
        )
    }

    /// A vertex normal, if it has one.
    pub fn normal(&self, vertex: u32) -> Option<Vec3> {
        match self.normals.get(vertex as usize) {
            Some(&c) if c != 0 => Some(decode_dir(c)),
            _ => None,
        }
    }

    /// A vertex (u, v), if it has one (a zero quantised u means none, as
    /// Radiance reads it).
    pub fn texture(&self, vertex: u32) -> Option<[f64; 2]> {
        let q = *self.uv.get(vertex as usize)?;
        if q[0] == 0 {
            return None;
        }
        let f = |i: usize| {
            self.uvlim[0][i] + (self.uvlim[1][i] - self.uvlim[0][i]) * (q[i] as f64 + 0.5) * (1.0 / 4294967296.0)
        };
        Some([f(0), f(1)])
    }

    /// The three vertices of a triangle with whatever normals and (u, v)
    /// all three have.
    pub fn vertices(&self, t: &Triangle) -> TriangleVertices {
        let v = t.v.map(|i| self.position(i));
        let n = match t.v.map(|i| self.normal(i)) {
            [Some(a), Some(b), Some(c)] => Some([a, b, c]),
            _ => None,
        };
        let uv = match t.v.map(|i| self.texture(i)) {
            [Some(a), Some(b), Some(c)] => Some([a, b, c]),
            _ => None,
        };
        TriangleVertices { v, n, uv }
    }

    /// Approximate heap bytes held.
    pub fn memory_bytes(&self) -> usize {
        self.xyz.capacity() * 12
            + self.normals.capacity() * 4
            + self.uv.capacity() * 8
            + self.triangles.capacity() * size_of::<Triangle>()
    }
}
