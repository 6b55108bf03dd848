//! radiance-scenes/project (the project-scale benchmark scene of
//! benches/project.sh): its files read with our scene reader and our
//! generators, and each holds what the benchmark relies on, so an edit that
//! drops the glass, the patterns or the generated furniture fails here
//! instead of silently making the benchmark easier. The whole scene is not
//! expanded here (about 7,000 generator processes, many seconds): the
//! benchmark does that, and compares our octree with real oconv's.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use radiance::scene::read_scene;

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("radiance-scenes/project")
}

/// Our binaries' folder first on PATH, so `!genbox …` runs ours.
fn search_path() -> String {
    let bins = Path::new(env!("CARGO_BIN_EXE_xform")).parent().unwrap().to_path_buf();
    format!("{}:{}", bins.display(), std::env::var("PATH").unwrap_or_default())
}

/// Object type -> count of `text` read by our scene reader.
fn types_of_text(name: &str, text: &[u8]) -> BTreeMap<&'static str, usize> {
    let tmp = std::env::temp_dir().join(format!("project-scene-{}-{name}.rad", std::process::id()));
    std::fs::write(&tmp, text).unwrap();
    let scene = read_scene(&[tmp.display().to_string()]).unwrap_or_else(|e| panic!("{name}: {e}"));
    std::fs::remove_file(&tmp).ok();
    let mut n = BTreeMap::new();
    for o in &scene.objects {
        *n.entry(o.otype.name()).or_insert(0) += 1;
    }
    n
}

/// project.rad's own objects (its materials and shell): the file without
/// its `!` lines, which are the generated parts.
fn own_objects() -> String {
    let text = std::fs::read_to_string(dir().join("project.rad")).unwrap();
    text.lines().filter(|l| !l.starts_with('!')).map(|l| format!("{l}\n")).collect()
}

/// The objects of a file of the scene expanded by our xform (its `!` lines
/// run with our generators, in the scene's folder), read after
/// project.rad's materials (which they use), those not counted.
fn expanded(file: &str) -> BTreeMap<&'static str, usize> {
    let out = Command::new(env!("CARGO_BIN_EXE_xform"))
        .arg(file)
        .current_dir(dir())
        .env("PATH", search_path())
        .output()
        .unwrap();
    assert!(out.status.success(), "xform {file}: {}", String::from_utf8_lossy(&out.stderr));
    let own = own_objects();
    let base = types_of_text("own", own.as_bytes());
    let mut n = types_of_text(file, &[own.as_bytes(), &out.stdout].concat());
    for (t, k) in base {
        let left = n[t] - k;
        if left == 0 {
            n.remove(t);
        } else {
            n.insert(t, left);
        }
    }
    n
}

#[test]
fn is_left_alone_by_the_oracle_suites() {
    // They take every folder with a scene.rad (tests/oracle, goldens) or a
    // view.vf (tests/rpict_oracle.rs); this scene is a benchmark only.
    assert!(!dir().join("scene.rad").exists());
    assert!(!dir().join("view.vf").exists());
    for f in ["project.rad", "office.vf", "library.vf", "README.md"] {
        assert!(dir().join(f).is_file(), "{f} is missing");
    }
}

#[test]
fn project_rad_has_glass_dielectric_sources_and_patterns() {
    let text = std::fs::read_to_string(dir().join("project.rad")).unwrap();
    let arrays = text.lines().filter(|l| l.starts_with('!') && l.contains("xform -a")).count();
    assert!(arrays >= 8, "only {arrays} xform arrays in project.rad");
    let n = types_of_text("project", own_objects().as_bytes());
    for t in [
        "glass", "dielectric", "illum", "light", "spotlight", "glow", "colorfunc", "brightfunc",
        "texfunc", "plastic", "metal", "polygon", "sphere",
    ] {
        assert!(n.contains_key(t), "project.rad lacks {t} (has {n:?})");
    }
}

#[test]
fn generated_parts_hold_their_objects() {
    let ws = expanded("workstation.rad");
    assert_eq!(ws.get("polygon"), Some(&(11 * 6 + 1 + 12)), "workstation polygons: {ws:?}");
    assert_eq!(ws.get("sphere"), Some(&5));
    assert_eq!(ws.get("cylinder"), Some(&1));
    let books = expanded("bookcase.rad");
    assert_eq!(books.get("polygon"), Some(&((8 + 130) * 6 + 1)), "bookcase: {books:?}");
    let lum = expanded("luminaire.rad");
    assert_eq!(lum.get("polygon"), Some(&(1 + 4 * 6)));
    let plant = expanded("plant.rad");
    assert_eq!(plant.get("sphere"), Some(&(3 * 22)), "plant: {plant:?}");
    let sky = expanded("sky.rad");
    assert_eq!(sky.get("source"), Some(&3), "sky: {sky:?}");
    assert_eq!(sky.get("brightfunc"), Some(&1), "sky: {sky:?}");
}
