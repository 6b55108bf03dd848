//! Fuzzing the renderer's `.rtm` reader (src/mesh/read.rs): random bytes
//! and mutated, truncated and spliced valid meshes must read or give an
//! error naming the file, never panic; a mesh that reads is consistent (every
//! vertex number of every triangle is a vertex, materials in range), so
//! that rendering it cannot index out of bounds, and its triangles can be
//! intersected.

use proptest::prelude::*;
use radiance::mesh::{read_mesh_bytes, triangle};
use radiance::Vec3;

fn valid(name: &str) -> Vec<u8> {
    std::fs::read(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/volumes").join(name)).unwrap()
}

fn check(bytes: &[u8]) {
    radiance::error::set_warnings(false);
    match read_mesh_bytes(bytes, "fuzz.rtm", "fuzz.rtm") {
        Err(e) => {
            assert!(e.message.contains("fuzz.rtm"), "error does not name the file: {}", e.message);
            assert!(!e.message.contains('\n'), "error of more than one line: {}", e.message);
        }
        Ok(m) => {
            let nv = m.xyz.len() as u32;
            let nmats = m.materials.len() as i16;
            assert!(m.normals.is_empty() || m.normals.len() == m.xyz.len());
            assert!(m.uv.is_empty() || m.uv.len() == m.xyz.len());
            for t in &m.triangles {
                assert!(t.v.iter().all(|&v| v < nv), "vertex out of range");
                assert!(t.material == -1 || (0..nmats).contains(&t.material), "material out of range");
                let tv = m.vertices(t);
                let centre = (tv.v[0] + tv.v[1] + tv.v[2]) / 3.0;
                let org = centre + Vec3::new(0.01, 0.02, 1.0);
                let _ = triangle::intersect(&m, t, org, (centre - org).normalize(), 1e30);
                let _ = triangle::barycentric(centre, tv.v);
            }
        }
    }
}

#[test]
fn the_valid_meshes_read() {
    for name in ["mesh/blob.rtm", "instance/cube.rtm"] {
        let m = read_mesh_bytes(&valid(name), name, name).unwrap();
        assert!(!m.triangles.is_empty(), "{name}: no triangles");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        check(&bytes);
    }

    #[test]
    fn random_bytes_after_a_mesh_header_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        let mut b = b"#?RADIANCE\nFORMAT=Radiance_tmesh\n\n".to_vec();
        b.extend_from_slice(&[0x01, 0x43]);
        b.extend_from_slice(&bytes);
        check(&b);
    }

    #[test]
    fn mutated_meshes_never_panic(
        which in 0..2usize,
        edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..12),
        cut in any::<prop::sample::Index>(),
    ) {
        let mut b = valid(["mesh/blob.rtm", "instance/cube.rtm"][which]);
        for (at, v) in &edits {
            let i = at.index(b.len());
            b[i] = *v;
        }
        check(&b);
        b.truncate(cut.index(b.len() + 1));
        check(&b);
    }
}
