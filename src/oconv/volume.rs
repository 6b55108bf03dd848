//! Instances and meshes as oconv sees them (octree-file.md §6.3, §6.4.4,
//! §7): the cube of the referenced octree or mesh, read from its file's
//! first bytes only, and the transform of the object's string arguments.

use std::collections::HashMap;

use super::overlap::{clip, locate, Overlap};
use crate::cal::{getpath, raypath};
use crate::error::{Error, Result};
use crate::io::header::read_header;
use crate::io::octree::{atof, read_octree_bounds};
use crate::io::portable::ByteReader;
use crate::scene::transform::{parse_full, FullTransform};
use crate::scene::{ObjType, Object};
use crate::Vec3;

/// `MESHMAGIC`: a mesh's magic number is this plus its index width.
const MESHMAGIC: i64 = 319;

/// An instance or mesh placed in the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Volume {
    /// The referenced file's cube (its own coordinates).
    org: Vec3,
    size: f64,
    xf: FullTransform,
    /// The cube's 8 corners mapped to the scene (corner i: bit j set → the
    /// upper side on axis j).
    corners: [Vec3; 8],
}

/// Corner `i` of the cube (`org`, `size`).
fn corner(org: Vec3, size: f64, i: usize) -> Vec3 {
    let mut v = org;
    for j in 0..3 {
        if i & (1 << j) != 0 {
            v[j] += size;
        }
    }
    v
}

impl Volume {
    pub fn new(org: Vec3, size: f64, xf: FullTransform) -> Volume {
        let corners = std::array::from_fn(|i| xf.forward.point(corner(org, size, i)));
        Volume { org, size, xf, corners }
    }

    /// The referenced cube's corners in the scene, for the bounding box.
    pub fn corners(&self) -> &[Vec3; 8] {
        &self.corners
    }

    /// Does the volume miss, touch, or wholly contain the cube (`org`,
    /// `size`)? Radiance's `o_cube`, step for step.
    pub fn overlap(&self, org: Vec3, size: f64) -> Overlap {
        // The test cube's corners, mapped into the referenced cube.
        let (lo, hi) = (self.org, self.org + Vec3::splat(self.size));
        let (mut outside, mut all) = (0, !0u32);
        for i in 0..8 {
            let code = locate(self.xf.inverse.point(corner(org, size, i)), lo, hi);
            if code != 0 {
                outside += 1;
            }
            all &= code;
        }
        match outside {
            0 => return Overlap::In,
            1..=7 => return Overlap::Hit,
            _ if all != 0 => return Overlap::Miss,
            _ => {}
        }
        // The referenced cube's corners against the test cube.
        let (lo, hi) = (org, org + Vec3::splat(size));
        let mut all = !0u32;
        for c in &self.corners {
            match locate(*c, lo, hi) {
                0 => return Overlap::Hit,
                code => all &= code,
            }
        }
        if all != 0 {
            return Overlap::Miss;
        }
        // Its 12 edges, from corners 0, 3, 5 and 6 along each axis.
        for start in [0usize, 3, 5, 6] {
            for j in 0..3 {
                if clip(self.corners[start], self.corners[start ^ (1 << j)], lo, hi) {
                    return Overlap::Hit;
                }
            }
        }
        Overlap::Miss
    }
}

/// The cubes of the files read so far, by the name the objects give
/// (each file is read once, as Radiance's scene and mesh lists do).
#[derive(Default)]
pub struct VolumeFiles {
    octrees: HashMap<String, (Vec3, f64)>,
    meshes: HashMap<String, (Vec3, f64)>,
}

impl VolumeFiles {
    /// Set up an instance or mesh: its transform, then its file's cube.
    pub fn volume(&mut self, o: &Object) -> Result<Volume> {
        let Some(name) = o.sargs.first() else {
            return Err(o.error("bad # of arguments"));
        };
        let (xf, used) = parse_full(&o.sargs[1..]);
        if used != o.sargs.len() - 1 {
            return Err(o.error("bad transform"));
        }
        let mesh = o.otype == ObjType::Mesh;
        let list = if mesh { &mut self.meshes } else { &mut self.octrees };
        let (org, size) = match list.get(name) {
            Some(&c) => c,
            None => {
                let c = read_bounds(name, mesh)
                    .map_err(|e| e.context(format!("{}: {}", o.loc, o.describe())))?;
                list.insert(name.clone(), c);
                c
            }
        };
        Ok(Volume::new(org, size, xf))
    }
}

/// Find `name` on RAYPATH and read its cube.
fn read_bounds(name: &str, mesh: bool) -> Result<(Vec3, f64)> {
    let what = if mesh { "mesh" } else { "octree" };
    let Some(path) = getpath(name, &raypath()) else {
        return Err(Error::system(format!(
            "cannot find {what} file \"{name}\": No such file or directory"
        )));
    };
    if mesh {
        // The cube is at the front: read the whole file (a million-triangle
        // mesh is tens of megabytes) only if its header is that long.
        use std::io::Read;
        const PREFIX: u64 = 1 << 16;
        let open_err = |e: std::io::Error| Error::io(&format!("cannot open mesh file \"{path}\""), &e);
        let mut data = Vec::new();
        std::fs::File::open(&path).and_then(|f| f.take(PREFIX).read_to_end(&mut data)).map_err(open_err)?;
        match read_mesh_bounds(&data, &path) {
            Err(_) if data.len() as u64 == PREFIX => {
                let data = std::fs::read(&path).map_err(open_err)?;
                read_mesh_bounds(&data, &path)
            }
            result => result,
        }
    } else {
        let cube = read_octree_bounds(&path)?;
        Ok((cube.origin, cube.size))
    }
}

/// The cube of a Radiance_tmesh file (`readmesh` with `IO_BOUNDS`):
/// header, magic, the four cube strings and the four uv limits, which are
/// read (and must be there) but not needed here. As Radiance, the header's
/// FORMAT is not checked: only the magic number tells a mesh.
pub fn read_mesh_bounds(data: &[u8], name: &str) -> Result<(Vec3, f64)> {
    let err = |msg: &str| Error::user(format!("({name}): {msg}"));
    let mut rest = data;
    match data.first() {
        // A header must start with a printable character; Radiance's
        // reader has then swallowed that one byte.
        Some(b) if !(0x20..0x7f).contains(b) => rest = &data[1..],
        None => {}
        Some(_) => {
            if !matches!(read_header(&mut rest), Ok(Some(_))) {
                rest = &[];
            }
        }
    }
    let mut r = ByteReader::new(rest);
    let width = r.int(2).map_or(-1, |m| m - MESHMAGIC);
    if !(1..=8).contains(&width) {
        return Err(err("incompatible mesh format"));
    }
    let mut v = [0.0; 4];
    for x in &mut v {
        let s = r.string().ok_or_else(|| err("truncated mesh file"))?;
        *x = atof(&String::from_utf8_lossy(s));
    }
    for _ in 0..4 {
        // A real's mantissa must be there; a missing last exponent byte
        // goes unnoticed by Radiance.
        r.int(4).ok_or_else(|| err("truncated mesh file"))?;
        r.byte();
    }
    Ok((Vec3::new(v[0], v[1], v[2]), v[3]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::portable::{put_int, put_real, put_str};

    fn mesh_bytes(cube: [&str; 4]) -> Vec<u8> {
        let mut v = b"#?RADIANCE\nobj2mesh x.obj\nFORMAT=Radiance_tmesh\n\n".to_vec();
        put_int(&mut v, MESHMAGIC + 4, 2);
        for s in cube {
            put_str(&mut v, s);
        }
        for u in [0.0, 1.0, 0.0, 1.0] {
            put_real(&mut v, u);
        }
        v
    }

    #[test]
    fn mesh_cube_and_truncations() {
        let v = mesh_bytes(["-1", "-2", "-3", "4.5"]);
        assert_eq!(read_mesh_bounds(&v, "m.rtm").unwrap(), (Vec3::new(-1.0, -2.0, -3.0), 4.5));
        // The last exponent byte may go; a mantissa byte may not.
        assert!(read_mesh_bounds(&v[..v.len() - 1], "m.rtm").is_ok());
        let e = read_mesh_bounds(&v[..v.len() - 2], "m.rtm").unwrap_err();
        assert_eq!(e.message, "(m.rtm): truncated mesh file");
        let strings_end = v.len() - 20;
        let e = read_mesh_bounds(&v[..strings_end - 1], "m.rtm").unwrap_err();
        assert_eq!(e.message, "(m.rtm): truncated mesh file");
        let octree = b"#?RADIANCE\nFORMAT=Radiance_octree\n\n\x01\x1f-1\0";
        let e = read_mesh_bounds(octree, "o.oct").unwrap_err();
        assert_eq!(e.message, "(o.oct): incompatible mesh format");
        assert!(read_mesh_bounds(b"", "e").is_err());
        assert!(read_mesh_bounds(b"no header end\n", "e").is_err());
    }

    fn wave_rtm() -> Vec<u8> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        std::fs::read(dir.join("tests/data/octree/wave.rtm")).unwrap()
    }

    #[test]
    fn obj2mesh_output_reads_and_cuts_fail() {
        // wave.rtm: made by real obj2mesh; its cube as getinfo -d prints it.
        let v = wave_rtm();
        let (org, size) = read_mesh_bounds(&v, "wave.rtm").unwrap();
        assert_eq!((org.z, size), (-1.00066, 2.00002));
        // The cube strings and uv limits end 20 bytes after the last NUL of
        // the cube; every shorter cut but the last byte's is an error.
        let magic_at = v.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
        let mut strings_end = magic_at + 2;
        for _ in 0..4 {
            strings_end += v[strings_end..].iter().position(|&b| b == 0).unwrap() + 1;
        }
        for cut in 0..strings_end + 19 {
            assert!(read_mesh_bounds(&v[..cut], "wave.rtm").is_err(), "cut {cut}");
        }
        assert!(read_mesh_bounds(&v[..strings_end + 19], "wave.rtm").is_ok());
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]

        #[test]
        fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..120)) {
            if let Err(e) = read_mesh_bounds(&bytes, "any.rtm") {
                proptest::prop_assert!(e.message.starts_with("(any.rtm): "));
            }
            let mut headed = b"#?RADIANCE\nFORMAT=Radiance_tmesh\n\n\x01\x43".to_vec();
            headed.extend_from_slice(&bytes);
            if let Err(e) = read_mesh_bounds(&headed, "any.rtm") {
                proptest::prop_assert!(e.message.starts_with("(any.rtm): "));
            }
        }

        #[test]
        fn mutated_meshes_never_panic(edits in proptest::collection::vec((0usize..140, proptest::prelude::any::<u8>()), 1..6)) {
            let mut v = wave_rtm();
            for (at, b) in edits {
                v[at] = b;
            }
            if let Err(e) = read_mesh_bounds(&v, "bad.rtm") {
                proptest::prop_assert!(e.message.starts_with("(bad.rtm): "));
            }
        }
    }

    fn unit_volume(args: &[&str]) -> Volume {
        let (xf, used) = parse_full(args);
        assert_eq!(used, args.len());
        Volume::new(Vec3::ZERO, 1.0, xf)
    }

    #[test]
    fn overlap_is_in_hit_or_miss() {
        let v = unit_volume(&["-s", "4", "-t", "-2", "-2", "-2"]);
        assert_eq!(v.overlap(Vec3::splat(-1.0), 1.0), Overlap::In);
        assert_eq!(v.overlap(Vec3::splat(1.5), 1.0), Overlap::Hit);
        assert_eq!(v.overlap(Vec3::splat(3.0), 1.0), Overlap::Miss);
        // A cube around the whole volume: corners of the volume inside.
        assert_eq!(v.overlap(Vec3::splat(-5.0), 10.0), Overlap::Hit);
        // Rotated by 45° about z: the test cube near the corner's gap misses
        // although no single axis separates their boxes.
        let r = unit_volume(&["-rz", "45"]);
        assert_eq!(r.overlap(Vec3::new(0.6, 0.0, 0.0), 0.1), Overlap::Miss);
        assert_eq!(r.overlap(Vec3::new(-0.2, 0.3, 0.2), 0.1), Overlap::In);
        // No corner of either inside the other: the volume's edge along z
        // at the origin crosses the first test cube, and passes the second.
        assert_eq!(r.overlap(Vec3::new(-0.1, -0.15, 0.4), 0.2), Overlap::Hit);
        assert_eq!(r.overlap(Vec3::new(-0.1, -0.3, 0.4), 0.2), Overlap::Miss);
    }
}
