//! Fuzzing the scene reader: random bytes, random word soups, and
//! truncated or mutated valid scenes must give Ok or an Error, never a
//! panic, and never an absurd allocation. `!` is kept out of the generated
//! text so no shell commands run.

use proptest::prelude::*;
use radiance::scene::SceneReader;

const VALID: &str = "# scene\n\
void plastic red 0 0 5 .5 .1 .1 0 0\n\
void brightfunc pat 2 'x y' . 0 1 2.5\n\
pat plastic gray 0 0 5 .5 .5 .5 0 0\n\
void alias g1 gray\n\
inherit alias g2 gray\n\
red alias g3 g2\n\
red sphere s1 0 0 4 0 0 0 1\n\
gray polygon p 0 0 12 0 0 0 1 0 0 1 1 0 0 1 0\n\
g3 cone c 0 0 8 0 0 0 0 0 1 1 .5\n\
red ring r 0 0 8 0 0 0 0 0 1 0 1\n\
void mirror m 1 red 0 3 1 1 1\n\
m cylinder cy 0 0 7 0 0 0 0 0 1 .2\n";

/// Read text (as bytes, possibly not UTF-8) and check the result is sane.
fn read_any(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes).replace('!', "?");
    let mut r = SceneReader::new();
    match r.read_str(&text, "fuzz.rad") {
        Ok(()) => {
            let s = r.finish();
            for (i, o) in s.objects.iter().enumerate() {
                // Modifiers always point back to earlier objects.
                assert!(o.modifier.is_none_or(|m| m < i));
                assert!(o.loc.line >= 1);
            }
        }
        Err(e) => {
            assert!(e.message.starts_with("fuzz.rad:"), "{}", e.message);
        }
    }
}

fn word() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("void".to_string()),
        Just("inherit".to_string()),
        Just("red".to_string()),
        Just("gray".to_string()),
        Just("0".to_string()),
        Just("4000000000".to_string()),
        Just("2147483647".to_string()),
        Just("4294967296".to_string()),
        Just("#".to_string()),
        Just("\"".to_string()),
        Just("'a b'".to_string()),
        proptest::sample::select(radiance::scene::types::TYPE_TABLE.to_vec()).prop_map(|t| t.name().to_string()),
        "[-+]?[0-9]{0,3}(\\.[0-9]{0,2})?([eE][-+]?[0-9]{0,2})?",
        "[ -~]{0,6}",
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        read_any(&bytes);
    }

    #[test]
    fn word_soup(words in proptest::collection::vec(word(), 0..60), seps in proptest::collection::vec("[ \t\r\n]{1,2}", 60)) {
        let mut text = VALID.to_string();
        for (w, s) in words.iter().zip(&seps) {
            text.push_str(w);
            text.push_str(s);
        }
        read_any(text.as_bytes());
    }

    #[test]
    fn truncated_valid_scene(cut in 0..VALID.len()) {
        read_any(&VALID.as_bytes()[..cut]);
    }

    #[test]
    fn mutated_valid_scene(edits in proptest::collection::vec((0..VALID.len(), any::<u8>(), 0..3u8), 1..8)) {
        let mut b = VALID.as_bytes().to_vec();
        for (pos, byte, op) in edits {
            let pos = pos.min(b.len());
            match op {
                0 => b.insert(pos, byte),
                1 if pos < b.len() => { b.remove(pos); }
                _ if pos < b.len() => b[pos] = byte,
                _ => b.push(byte),
            }
        }
        read_any(&b);
    }
}

#[test]
fn the_valid_scene_is_valid() {
    let mut r = SceneReader::new();
    r.read_str(VALID, "fuzz.rad").unwrap();
    assert_eq!(r.finish().len(), 12);
}
