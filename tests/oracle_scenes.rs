//! The oracle scenes (radiance-scenes/) read with our scene reader, and each
//! holds what it is there to cover (docs/oracle.md): a scene edited so that
//! it no longer tests, say, a trans panel or an illum window fails here
//! instead of silently weakening the oracle comparison.

use std::collections::BTreeSet;
use std::path::PathBuf;

use radiance::scene::read_scene;

fn types_of(scene: &str) -> BTreeSet<&'static str> {
    let path: PathBuf = [
        env!("CARGO_MANIFEST_DIR"),
        "radiance-scenes",
        scene,
        "scene.rad",
    ]
    .iter()
    .collect();
    let s = read_scene(&[path.display().to_string()])
        .unwrap_or_else(|e| panic!("{scene}: our reader rejects it: {e}"));
    assert!(!s.is_empty(), "{scene}: no objects");
    s.objects.iter().map(|o| o.otype.name()).collect()
}

fn check(scene: &str, wanted: &[&str]) {
    let have = types_of(scene);
    let missing: Vec<_> = wanted.iter().filter(|t| !have.contains(**t)).collect();
    assert!(
        missing.is_empty(),
        "{scene}: lacks {missing:?} (has {have:?})"
    );
}

#[test]
fn room_covers_plastic_metal_trans_and_area_lights() {
    check(
        "room",
        &[
            "polygon", "sphere", "cylinder", "cone", "ring", "plastic", "metal", "trans", "light",
        ],
    );
}

#[test]
fn outdoor_has_sun_and_sky_sources() {
    check(
        "outdoor",
        &[
            "source", "light", "glow", "plastic", "metal", "polygon", "sphere",
        ],
    );
}

#[test]
fn glow_illum_has_glows_and_an_illum_with_glass() {
    check(
        "glow_illum",
        &["glow", "illum", "glass", "source", "sphere", "cylinder"],
    );
}

#[test]
fn mirror_seam_has_a_mirror_and_polygons() {
    check("mirror_seam", &["mirror", "polygon", "light"]);
}

#[test]
fn curved_backfaces_has_the_inward_shapes() {
    check(
        "curved_backfaces",
        &[
            "bubble", "tube", "cup", "sphere", "cone", "cylinder", "ring",
        ],
    );
}

#[test]
fn ashik_has_ashik2_tiles_with_a_pattern_and_a_texture() {
    check("ashik", &["ashik2", "polygon", "colorfunc", "texfunc", "light", "source"]);
}

#[test]
fn meshes_has_meshes_with_their_own_materials_and_under_modifiers() {
    check("meshes", &["mesh", "polygon", "plastic", "glass", "light"]);
}

#[test]
fn every_scene_directory_is_checked() {
    let mut dirs: Vec<String> =
        std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/radiance-scenes"))
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.path().join("scene.rad").is_file())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
    dirs.sort();
    assert_eq!(
        dirs,
        [
            "ashik",
            "curved_backfaces",
            "glow_illum",
            "meshes",
            "mirror_seam",
            "outdoor",
            "room"
        ]
    );
    for d in &dirs {
        let _ = types_of(d);
    }
}
