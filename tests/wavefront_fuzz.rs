//! Fuzzing the Wavefront reader, obj2mesh and obj2rad: random bytes, word
//! soups of OBJ statements and mutated valid files must give output or an
//! error, never a panic (nor an endless subdivision).

use proptest::prelude::*;
use radiance::obj2mesh::{compile, Options};
use radiance::scene::{Scene, SceneReader};
use radiance::wavefront::{Statements, OBJ2MESH_LIMITS, OBJ2RAD_LIMITS};

const VALID: &str = "# test\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0.5\nvt 0 0\nvt 1 0\nvt 1 1\n\
vn 0 0 1\nvn 0 0.1 1\nvn 0 0 -1\ng part2\nusemtl red\nf 1/1/1 2/2/2 3/3/3\nf 1//2 3//1 4//3\n\
usemtl green\nf -4 -3 -2 -1\no thing\nf 1 2 4 3\ns 1\nf 1/1 2/2 3/3 4/1\nusemtl void\nf 2 3 4\n";

const MATERIALS: &str = "void plastic red 0 0 5 1 0 0 0 0\nvoid plastic green 0 0 5 0 1 0 0 0\n\
void plastic part2 0 0 5 0 0 1 0 0\n";

fn materials() -> Scene {
    let mut r = SceneReader::new();
    r.read_str(MATERIALS, "m.mat").unwrap();
    r.finish()
}

fn check(bytes: &[u8]) {
    radiance::error::set_warnings(false);
    for limits in [OBJ2MESH_LIMITS, OBJ2RAD_LIMITS] {
        let mut st = Statements::new(bytes, limits);
        let mut last = 0;
        while st.next_statement() {
            assert!(st.lineno > last);
            last = st.lineno;
            assert!(!st.is_empty());
            for i in 0..st.len() {
                let w = st.word(i);
                assert!(!w.is_empty() && !w.iter().any(|&c| c == b' ' || c == b'\n' || c == 0));
            }
        }
    }
    for scene in [Scene::default(), materials()] {
        for opts in [Options::default(), Options { objlim: 1, resolu: 64, ..Options::default() }] {
            match compile("obj2mesh fuzz.obj", &opts, &scene, bytes, "fuzz.obj") {
                Ok(rtm) => assert!(rtm.starts_with(b"#?RADIANCE\nobj2mesh fuzz.obj\nFORMAT=Radiance_tmesh\n\n\x01\x43")),
                Err(f) => assert!(!f.error.message.is_empty() && !f.error.message.contains('\n'), "{}", f.error.message),
            }
        }
    }
    for names in [false, true] {
        let opts = radiance::obj2rad::Options { names, ..Default::default() };
        let mut out = Vec::new();
        if let Err(f) = radiance::obj2rad::obj2rad(bytes, "fuzz.obj", "obj2rad fuzz.obj", &opts, &mut out) {
            assert!(!f.0.is_empty() && !f.0.contains('\n'));
        }
    }
}

const TOKENS: &[&str] = &[
    "v", "vn", "vt", "f", "g", "o", "usemtl", "usemap", "red", "green", "void", "part2", "nosuch", "1", "2", "3",
    "4", "-1", "-2", "0", "1/1", "1//1", "2/2/2", "-3/-2/-1", "0.5", "-7.25", "1e999", "1e-320", "nan", "inf",
    "99999999999", "\n", "\n", "\n", "\\\n", " ", "\r", "#", "\t", "v 0 0 0\n", "v 1 0 0\n", "v 0 1 0\n", "v 0 0 1\n",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check(&bytes);
    }

    #[test]
    fn statement_soup(tokens in prop::collection::vec(0..TOKENS.len(), 0..120)) {
        let text: Vec<&str> = tokens.iter().map(|&i| TOKENS[i]).collect();
        check(text.join(" ").as_bytes());
    }

    #[test]
    fn mutated_valid_file(edits in prop::collection::vec((0..VALID.len(), any::<u8>(), 0..3u8), 0..8)) {
        let mut b = VALID.as_bytes().to_vec();
        for (pos, byte, kind) in edits {
            let pos = pos.min(b.len());
            match kind {
                0 => b.insert(pos, byte),
                1 if pos < b.len() => { b.remove(pos); }
                _ if pos < b.len() => b[pos] = byte,
                _ => {}
            }
        }
        check(&b);
    }
}

#[test]
fn valid_file_converts() {
    radiance::error::set_warnings(false);
    let rtm = compile("obj2mesh t.obj", &Options::default(), &materials(), VALID.as_bytes(), "t.obj");
    // The void face after materials is refused as real obj2mesh refuses it.
    assert_eq!(rtm.unwrap_err().error.message, "bad local triangle material");
    let no_void = VALID.replace("usemtl void\n", "");
    assert!(compile("obj2mesh t.obj", &Options::default(), &materials(), no_void.as_bytes(), "t.obj").is_ok());
    let inf = compile("obj2mesh t.obj", &Options::default(), &Scene::default(), b"v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n", "t.obj");
    assert!(inf.unwrap_err().error.message.contains("not finite"));
}
