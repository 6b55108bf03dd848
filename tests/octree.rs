//! Octree files against real Radiance: golden octrees written by the real
//! oconv (tests/data/octree, see regenerate.sh) must come out of our oconv
//! byte for byte, and our reader must read them back.

use std::path::{Path, PathBuf};
use std::process::Command;

use proptest::prelude::*;
use radiance::io::octree::{
    encode_octree, read_octree, read_octree_bounds, read_octree_bounds_from, read_octree_from, read_octree_scene_from, Cube, OctNode,
    OctreeOut,
};
use radiance::scene::ObjType;

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/octree")
}

fn golden_cases() -> Vec<(String, Vec<String>)> {
    let text = std::fs::read_to_string(data_dir().join("cases.txt")).unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let mut w = l.split_whitespace().map(String::from);
            let out = w.next().unwrap();
            (out, w.collect())
        })
        .collect()
}

fn warnings(text: &str) -> Vec<&str> {
    text.lines().filter(|l| l.contains("warning - ")).collect()
}

#[test]
fn our_oconv_writes_real_oconvs_bytes() {
    let cases = golden_cases();
    assert!(cases.len() >= 39);
    for (out, args) in cases {
        let run = Command::new(env!("CARGO_BIN_EXE_oconv"))
            .args(&args)
            .current_dir(data_dir())
            .output()
            .unwrap();
        let want = std::fs::read(data_dir().join(&out)).unwrap();
        let want_err = std::fs::read_to_string(data_dir().join(format!("{out}.err"))).unwrap();
        let got_err = String::from_utf8_lossy(&run.stderr);
        assert_eq!(warnings(&got_err), warnings(&want_err), "warnings of oconv {args:?}");
        // Real oconv's message, without its program name, is the tail of
        // ours (which adds the scene file, line and object before it).
        for (kind, code) in [("fatal - ", 1), ("system - ", 2)] {
            if let Some((_, msg)) = want_err.lines().find_map(|l| l.split_once(kind)) {
                assert_eq!(run.status.code(), Some(code), "oconv {args:?}: {got_err}");
                assert!(got_err.contains(kind) && got_err.contains(msg), "oconv {args:?}: {got_err}");
            }
        }
        if want_err.contains("fatal - ") || want_err.contains("system - ") {
            continue;
        }
        assert!(run.status.success(), "oconv {args:?}: {got_err}");
        assert!(run.stdout == want, "oconv {args:?} differs from {out}");
    }
}

#[test]
fn spec_test_vectors_are_the_golden_files() {
    // octree-file.md §9: 112, 646 and 177 bytes.
    let s = std::fs::read(data_dir().join("s.oct")).unwrap();
    assert_eq!(s.len(), 112);
    assert_eq!(&s[0x58..0x62], b"scene.rad\0");
    assert_eq!(&s[0x62..], [0, 0, 0, 0, 2, 1, 0, 0, 0, 1, 0, 0, 0, 1]);
    assert_eq!(std::fs::read(data_dir().join("f.oct")).unwrap().len(), 646);
    assert_eq!(std::fs::read(data_dir().join("t.oct")).unwrap().len(), 177);
}

#[test]
fn frozen_octrees_read_and_rewrite_identically() {
    for name in ["f.oct", "spheres_f.oct", "polys_f.oct", "cones_f.oct", "mixed_f.oct", "added_f.oct"] {
        let path = data_dir().join(name);
        let bytes = std::fs::read(&path).unwrap();
        let oct = read_octree(path.to_str().unwrap()).unwrap();
        assert!(oct.frozen);
        let again = encode_octree(&OctreeOut {
            header: &oct.header,
            cube: &oct.cube,
            files: &oct.files,
            scene: &oct.scene,
            tree: &oct.tree,
            frozen: true,
        });
        assert!(again == bytes, "{name} does not round-trip");
    }
    let f = read_octree(data_dir().join("f.oct").to_str().unwrap()).unwrap();
    assert_eq!(f.header, ["#?RADIANCE", "oconv -f scene.rad"]);
    assert_eq!(f.cube.strings, ["-1.00001", "-1.00001", "-1.00001", "2.00002"]);
    assert_eq!(f.cube.size, 2.00002);
    assert_eq!(f.scene.len(), 2);
    assert_eq!(f.scene.objects[1].otype, ObjType::Sphere);
    assert_eq!(f.scene.objects[1].modifier, Some(0));
    assert_eq!(f.scene.objects[0].name, "red");
    assert!((f.scene.objects[0].rargs[0] - 0.8).abs() < 1e-9);
    assert_eq!(f.tree, OctNode::Full([1usize].as_slice().into()));
}

#[test]
fn negative_spheres_are_stored_as_bubbles() {
    let oct = read_octree(data_dir().join("spheres_f.oct").to_str().unwrap()).unwrap();
    let s0 = &oct.scene.objects[1];
    assert_eq!((s0.name.as_str(), s0.otype), ("s0", ObjType::Bubble));
    assert!(s0.rargs[3] > 0.0);
}

/// A non-frozen octree naming `files` (relative to the crate root).
fn unfrozen(files: &[String], nobjects: usize, tree: OctNode) -> Vec<u8> {
    let f = read_octree(data_dir().join("f.oct").to_str().unwrap()).unwrap();
    let mut scene = f.scene.clone();
    scene.objects.truncate(nobjects.min(2));
    while scene.len() < nobjects {
        scene.objects.push(f.scene.objects[0].clone());
    }
    encode_octree(&OctreeOut {
        header: &f.header,
        cube: &Cube::new(f.cube.origin, f.cube.size),
        files,
        scene: &scene,
        tree: &tree,
        frozen: false,
    })
}

#[test]
fn unfrozen_octrees_reread_their_scene() {
    let files = vec!["tests/data/octree/scene.rad".to_string()];
    let ball = OctNode::Full([1usize].as_slice().into());
    let good = unfrozen(&files, 2, ball.clone());
    let oct = read_octree_from(&good[..], "mem.oct").unwrap();
    assert!(!oct.frozen);
    assert_eq!(oct.files, files);
    assert_eq!(oct.scene.objects[1].name, "ball");
    let stale = unfrozen(&files, 3, ball);
    let e = read_octree_from(&stale[..], "mem.oct").unwrap_err();
    assert_eq!(e.message, "(mem.oct): bad object count; octree stale?");
    let modifier = unfrozen(&files, 2, OctNode::Full([0usize].as_slice().into()));
    let e = read_octree_from(&modifier[..], "mem.oct").unwrap_err();
    assert_eq!(e.message, "(mem.oct): modifier in tree; octree stale?");
}

#[test]
fn commands_and_errors_name_the_octree() {
    let f = data_dir().join("f.oct");
    let oct = read_octree(&format!("!cat '{}'", f.display())).unwrap();
    assert_eq!(oct.scene.len(), 2);
    let e = read_octree("/nonexistent/x.oct").unwrap_err();
    assert!(e.message.starts_with("cannot open octree file \"/nonexistent/x.oct\""));
    assert_eq!(e.exit_code(), 2);
    let e = read_octree_from(&b"#?RADIANCE\nFORMAT=Radiance_pic\n\n"[..], "p.oct").unwrap_err();
    assert_eq!(e.message, "(p.oct): not an octree");
    let e = read_octree_from(&b"FORMAT=Radiance_octree\n\n\x01\x30"[..], "w.oct").unwrap_err();
    assert_eq!(e.message, "(w.oct): incompatible octree format");
}

#[test]
fn octrees_without_format_line_or_with_other_widths_read() {
    // W = 2: magic 285, count and set members two bytes wide; the minimal
    // type table of the spec's hand-built example.
    let mut v = b"no format here\n\n\x01\x1d0\x000\x000\x001\x00\x00\x00\x02\x01\x00\x01\x00\x01".to_vec();
    v.extend_from_slice(b"plastic\0sphere\0\0");
    v.extend_from_slice(b"\x00\xff\xffred\0\x00\x00\x00\x00");
    v.extend_from_slice(b"\x01\x00\x00ball\0\x00\x00\x00\x04");
    for _ in 0..3 {
        v.extend_from_slice(&[0, 0, 0, 0, 0]);
    }
    v.extend_from_slice(&[0x3f, 0xff, 0xff, 0xff, 0x01, 0xff]);
    let oct = read_octree_from(&v[..], "w2.oct").unwrap();
    assert_eq!(oct.scene.objects[1].otype, ObjType::Sphere);
    assert!((oct.scene.objects[1].rargs[3] - 1.0).abs() < 1e-9);
    assert_eq!(oct.cube.size, 1.0);
}

#[test]
fn bounds_reads_stop_after_the_object_count() {
    for name in ["f.oct", "s.oct", "vol_inst.oct", "vol_mesh_f.oct", "polys_r64.oct"] {
        let path = data_dir().join(name);
        let whole = read_octree_bounds(path.to_str().unwrap()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let full = read_octree_from(&bytes[..], name);
        if let Ok(full) = full {
            assert_eq!(whole, full.cube, "{name}");
        }
        // The header, magic, cube, file list and count: all that is read.
        let end = (0..=bytes.len()).find(|&cut| read_octree_bounds_from(&bytes[..cut], name).is_ok()).unwrap();
        assert!(end > 0 && end < bytes.len(), "{name}");
        assert_eq!(read_octree_bounds_from(&bytes[..end], name).unwrap(), whole);
        let e = read_octree_bounds_from(&bytes[..end - 1], name).unwrap_err();
        assert_eq!(e.message, format!("({name}): truncated octree"));
    }
    let e = read_octree_bounds("/nonexistent/x.oct").unwrap_err();
    assert_eq!(e.exit_code(), 2);
    let mesh = std::fs::read(data_dir().join("wave.rtm")).unwrap();
    let e = read_octree_bounds_from(&mesh, "wave.rtm").unwrap_err();
    assert_eq!(e.message, "(wave.rtm): not an octree");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn bounds_of_arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        if let Err(e) = read_octree_bounds_from(&bytes, "any.oct") {
            prop_assert!(e.message.starts_with("(any.oct): "), "{}", e.message);
        }
        let mut headed = b"#?RADIANCE\nFORMAT=Radiance_octree\n\n\x01\x1f".to_vec();
        headed.extend_from_slice(&bytes);
        if let Err(e) = read_octree_bounds_from(&headed, "any.oct") {
            prop_assert!(e.message.starts_with("(any.oct): "), "{}", e.message);
        }
    }

    #[test]
    fn bounds_of_mutated_octrees_never_panic(
        edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..6),
    ) {
        let mut bytes = std::fs::read(data_dir().join("vol_inst.oct")).unwrap();
        for (at, b) in edits {
            let i = at % 120;
            bytes[i] = b;
        }
        if let Err(e) = read_octree_bounds_from(&bytes, "bad.oct") {
            prop_assert!(e.message.starts_with("(bad.oct): "), "{}", e.message);
        }
    }

    #[test]
    fn truncated_octrees_are_errors(cut in 0usize..646) {
        let bytes = std::fs::read(data_dir().join("f.oct")).unwrap();
        let e = read_octree_from(&bytes[..cut], "cut.oct").unwrap_err();
        prop_assert!(e.message.starts_with("(cut.oct): "), "{}", e.message);
        // The renderers' reader, which skips the tree, too.
        let e = read_octree_scene_from(&bytes[..cut], "cut.oct").unwrap_err();
        prop_assert!(e.message.starts_with("(cut.oct): "), "{}", e.message);
    }

    /// Damaged octrees never make either reader panic, and their errors name
    /// the file. The renderers' reader walks the tree without keeping it:
    /// where the tree-keeping reader accepts a file it reads the same scene
    /// (or refuses an object index beyond the scene, which only it checks),
    /// and it accepts nothing the other refuses.
    #[test]
    fn mutated_octrees_never_panic(
        which in 0usize..3,
        edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..6),
    ) {
        let name = ["f.oct", "t.oct", "mixed_f.oct"][which];
        let mut bytes = std::fs::read(data_dir().join(name)).unwrap();
        for (at, b) in edits {
            let i = at % bytes.len();
            bytes[i] = b;
        }
        let names_file = |e: &radiance::Error| e.message.contains("bad.oct") || e.message.contains("scene");
        let kept = read_octree_from(&bytes[..], "bad.oct");
        if let Err(e) = &kept {
            prop_assert!(names_file(e), "{}", e.message);
        }
        match read_octree_scene_from(&bytes[..], "bad.oct") {
            Ok(skipped) => {
                let kept = kept.expect("the tree-keeping reader accepts what the skipping one does");
                prop_assert_eq!(skipped.scene.objects.len(), kept.scene.objects.len());
            }
            Err(e) => {
                prop_assert!(names_file(&e), "{}", e.message);
                if kept.is_ok() {
                    prop_assert!(e.message.contains("bad object index"), "{}", e.message);
                }
            }
        }
    }
}

/// Radiance's inst.rif and mesh.rif scenes (../shared/radiance-tests/renders,
/// read in place): our oconv, with our generators first on PATH for the
/// scenes' `!genbox` and `!xform` lines, must write real oconv's octree
/// (by its hash in shared_hashes.txt; inst.rif's is also its ref/inst.oct).
#[test]
fn radiance_instance_and_mesh_scenes_match_real_oconv() {
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/radiance-tests/renders");
    if !shared.is_dir() {
        eprintln!("notice: {} is absent; inst.rif and mesh.rif not checked", shared.display());
        return;
    }
    let hashes = std::fs::read_to_string(data_dir().join("shared_hashes.txt")).unwrap();
    let cases = std::fs::read_to_string(data_dir().join("shared_cases.txt")).unwrap();
    let ours = Path::new(env!("CARGO_BIN_EXE_oconv")).parent().unwrap();
    let path = format!("{}:{}", ours.display(), std::env::var("PATH").unwrap_or_default());
    let mut checked = 0;
    for line in cases.lines().filter(|l| !l.starts_with('#')) {
        let mut words = line.split('\t');
        let name = words.next().unwrap();
        let args: Vec<&str> = words.collect();
        let want = hashes.lines().find_map(|l| l.strip_suffix(&format!(" {name}"))).unwrap();
        let run = Command::new(env!("CARGO_BIN_EXE_oconv"))
            .args(&args)
            .current_dir(&shared)
            .env("PATH", &path)
            .output()
            .unwrap();
        assert!(run.status.success(), "{name}: {}", String::from_utf8_lossy(&run.stderr));
        assert_eq!(sha256(&run.stdout), want, "{name}: our octree ({} bytes) differs from real oconv's", run.stdout.len());
        if name == "inst" {
            assert!(run.stdout == std::fs::read(shared.join("ref/inst.oct")).unwrap(), "inst.rif: not ref/inst.oct");
        }
        checked += 1;
    }
    assert_eq!(checked, 4);
}

/// SHA-256 in hexadecimal by coreutils' sha256sum (as regenerate.sh).
fn sha256(bytes: &[u8]) -> String {
    let mut child = Command::new("sha256sum")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::io::Write::write_all(&mut child.stdin.take().unwrap(), bytes).unwrap();
    let out = child.wait_with_output().unwrap();
    String::from_utf8_lossy(&out.stdout).split_whitespace().next().unwrap_or("").to_string()
}
