//! The scene reader on small inline scenes: structure, modifiers, aliases,
//! commands, files, and the messages for malformed input
//! (scene-language.md §1, octree-file.md §4).

use radiance::error::Kind;
use radiance::scene::{read_scene, ObjType, Scene, SceneReader};

fn read(text: &str) -> Scene {
    let mut r = SceneReader::new();
    r.read_str(text, "t.rad").unwrap();
    r.finish()
}

fn fail(text: &str) -> String {
    let mut r = SceneReader::new();
    let e = r.read_str(text, "t.rad").unwrap_err();
    assert_eq!(e.kind, Kind::User);
    assert!(!e.message.contains('\n'), "one line: {}", e.message);
    e.message
}

const RED: &str = "void plastic red 0 0 5 .5 .1 .1 0 0\n";

#[test]
fn objects_arguments_and_locations() {
    let s = read(
        "# a comment\n\
         void plastic red\n0\n0 5 .5 .1 .1 0 0 # trailing comment\n\
         \n\
         red sphere s1 0 0 4\n  1 2 3\n  .5\n\
         red polygon \"a b\" 1 s\"x y\"z 0 9 0 0 0 1 0 0 1 1 0\n",
    );
    assert_eq!(s.len(), 3);
    let (m, sph, poly) = (&s.objects[0], &s.objects[1], &s.objects[2]);
    assert_eq!((m.otype, m.name.as_str(), m.modifier), (ObjType::Plastic, "red", None));
    assert_eq!(m.rargs, [0.5, 0.1, 0.1, 0.0, 0.0]);
    assert_eq!(m.loc.line, 2);
    assert_eq!(&*m.loc.file.name(), "t.rad");
    assert_eq!((sph.modifier, sph.loc.line), (Some(0), 6));
    assert_eq!(sph.rargs, [1.0, 2.0, 3.0, 0.5]);
    assert_eq!(poly.name, "a b");
    assert_eq!(*poly.sargs, ["sx yz"]);
    assert_eq!(poly.loc.line, 9);
    assert_eq!(poly.loc.to_string(), "t.rad:9");
}

#[test]
fn hash_and_bang_inside_an_object_are_words() {
    let s = read("void brightfunc p 2 #x !y 0 0\n");
    assert_eq!(*s.objects[0].sargs, ["#x", "!y"]);
    assert!(fail("void plastic red # c\n0 0 5 .5 .5 .5 0 0\n").contains("bad string argument count \"#\""));
}

#[test]
fn latest_modifier_definition_wins_and_identical_ones_do_not_count() {
    let s = read(
        "void plastic m 0 0 5 1 1 1 0 0\n\
         m sphere a 0 0 4 0 0 0 1\n\
         void plastic m 0 0 5 .5 .5 .5 0 0\n\
         m sphere b 0 0 4 0 0 0 1\n\
         void plastic m 0 0 5 .5 .5 .5 0 0\n\
         m sphere c 0 0 4 0 0 0 1\n",
    );
    let mods: Vec<_> = s.objects.iter().map(|o| o.modifier).collect();
    // c links to the first of the two identical definitions, as oconv does.
    assert_eq!(mods, [None, Some(0), None, Some(2), None, Some(2)]);
}

#[test]
fn surfaces_are_not_modifiers() {
    let msg = fail("void sphere red 0 0 4 0 0 0 1\nred sphere s 0 0 4 0 0 0 1\n");
    assert_eq!(msg, "t.rad:2: undefined modifier \"red\" (object \"s\")");
    // A surface named like a modifier does not hide it.
    let s = read(&format!("{RED}red sphere red 0 0 4 0 0 0 1\nred sphere s 0 0 4 0 0 0 1\n"));
    assert_eq!(s.objects[2].modifier, Some(0));
}

#[test]
fn alias_storage() {
    let s = read(
        "void brightfunc pat 2 x . 0 0\n\
         pat plastic gray 0 0 5 .5 .5 .5 0 0\n\
         void alias g1 gray\n\
         pat alias g2 gray\n\
         inherit alias g3 gray\n\
         void alias g4 g1\n\
         gray alias g5 g4\n\
         g5 sphere s 0 0 4 0 0 0 1\n",
    );
    let o = &s.objects;
    // void differs from gray's modifier (pat): a copy with a new modifier.
    assert_eq!((o[2].modifier, o[2].sargs.to_vec()), (None, vec!["gray".to_string()]));
    // Same modifier as the target, or inherit: pure synonyms.
    assert_eq!((o[3].modifier, o[3].sargs.len()), (Some(1), 0));
    assert_eq!((o[4].modifier, o[4].sargs.len()), (Some(1), 0));
    // g1 is not a pure synonym, so g4 aliases g1 itself: g1's modifier is void.
    assert_eq!((o[5].modifier, o[5].sargs.len()), (Some(2), 0));
    // g4 is a pure synonym of g1: skipped; g1 has modifier void != gray.
    assert_eq!((o[6].modifier, o[6].sargs.to_vec()), (Some(1), vec!["g4".to_string()]));
    assert!(o[2..7].iter().all(|a| a.otype == ObjType::Alias && a.rargs.is_empty()));
    assert_eq!(o[7].modifier, Some(6));
}

#[test]
fn alias_errors() {
    assert_eq!(fail("void alias foo nosuch\n"), "t.rad:1: bad reference \"nosuch\" (alias \"foo\")");
    assert_eq!(
        fail("inherit plastic a 0 0 5 1 1 1 0 0\n"),
        "t.rad:1: inappropriate use of 'inherit' modifier (plastic \"a\")"
    );
    assert!(fail("void alias foo").contains("missing reference"));
}

#[test]
fn messages_for_malformed_objects() {
    assert_eq!(
        fail("\n\nnosuch sphere s1 0 0 4 0 0 0 1\n"),
        "t.rad:3: undefined modifier \"nosuch\" (object \"s1\")"
    );
    assert_eq!(
        fail(&format!("{RED}red sphere s1 0 0 4 0 0 0 1x\n")),
        "t.rad:2: bad real argument \"1x\" (sphere \"s1\")"
    );
    assert_eq!(fail("void plastik red 0 0 5 1 1 1 0 0\n"), "t.rad:1: unknown type \"plastik\" (object \"red\")");
    assert_eq!(
        fail(&format!("{RED}red polygon p 0 0 8 0 0 0 1 0 0 1 1\n")),
        "t.rad:2: bad # arguments for polygon \"p\""
    );
    assert_eq!(fail(&format!("{RED}red sphere s1 0 0 3 0 0 0\n")), "t.rad:2: bad arguments for sphere \"s1\"");
    assert_eq!(fail(&format!("{RED}red instance i 0 0 0\n")), "t.rad:2: bad # of arguments for instance \"i\"");
    assert_eq!(
        fail("void plastic red 0 1 5 .5 .1 .1 0 0\n"),
        "t.rad:1: non-zero integer argument count \"1\" (plastic \"red\")"
    );
    assert_eq!(
        fail("void plastic red 0 0.0 5 .5 .1 .1 0 0\n"),
        "t.rad:1: bad integer argument count \"0.0\" (plastic \"red\")"
    );
    assert_eq!(
        fail("void plastic red 4.0 0 5 .5 .1 .1 0 0\n"),
        "t.rad:1: bad string argument count \"4.0\" (plastic \"red\")"
    );
    // A real count too small leaves a number to be read as a modifier.
    assert_eq!(
        fail("void plastic red 0 0 4 .5 .1 .1 0 0\n"),
        "t.rad:1: undefined modifier \"0\""
    );
    assert_eq!(fail("void 'pl\tastic'"), "t.rad:1: unknown type \"pl\tastic\"");
    assert_eq!(fail("'a\tb' plastic x"), "t.rad:1: illegal tab in modifier \"a\tb\"");
    assert_eq!(fail("void plastic 'x\ty' 0 0 0"), "t.rad:1: illegal tab in identifier \"x\ty\"");
    assert!(fail("void plastic red 0 0 5 .5 .1").starts_with("t.rad:1: missing real argument"));
    assert!(fail("void").starts_with("t.rad:1: missing type"));
    assert!(fail("void plastic").starts_with("t.rad:1: missing identifier"));
}

#[test]
fn plastic_with_too_few_reals_is_left_to_the_renderer() {
    // oconv accepts it; rtrace complains when it shades with it.
    let s = read("void plastic red 0 0 4 .5 .1 .1 0\n");
    assert!(radiance::scene::layout::check(&s.objects[0]).is_err());
}

#[test]
fn counts_are_integers_in_atoi_range() {
    assert!(fail("void plastic m 0 0 4000000000 1\n").contains("bad real argument count \"4000000000\""));
    assert!(fail("void plastic m 0 0 -1\n").contains("bad real argument count \"-1\""));
    // atoi("4294967296") is 0 on 64-bit Linux: no reals, so "1" is the next modifier.
    assert!(fail("void plastic m 0 0 4294967296 1 1 1\n").contains("undefined modifier \"1\""));
    // A huge count fails at the end of the text without allocating for it.
    assert!(fail("void brightfunc m 2147483647 a b c\n").contains("missing string argument"));
    let s = read("void plastic m +0 -0 00005 .5 .5 .5 0 0\n");
    assert_eq!(s.objects[0].rargs.len(), 5);
}

#[test]
fn line_numbers_through_comments_and_crlf() {
    let s = read("# one\r\n# two\r\nvoid plastic m 0 0 5 .5 .5 .5 0 0\r\n\r\nm sphere s 0 0 4\r\n 0 0 0 1\r\n");
    assert_eq!(s.objects[0].loc.line, 3);
    assert_eq!(s.objects[1].loc.line, 5);
    assert_eq!(fail("#\n#\n\nvoid plastic m 0 0 5 .5 .5 .5 0 0\n\n  q sphere"), "t.rad:6: undefined modifier \"q\"");
}

#[test]
fn commands_are_run_and_parsed_in_place() {
    let s = read(
        "void plastic m 0 0 5 .5 .5 .5 0 0\n\
         !echo m sphere a 0 0 4 0 0 0 1\r\n\
         m sphere b 0 0 4 0 0 0 2\n\
         !echo m sphere c 0 0 4 \\\n   0 0 0 3; echo '!echo m sphere d 0 0 4 0 0 0 4'\n",
    );
    let names: Vec<_> = s.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["m", "a", "b", "c", "d"]);
    assert_eq!(&*s.objects[1].loc.file.name(), "!echo m sphere a 0 0 4 0 0 0 1");
    assert_eq!(s.objects[1].loc.line, 1);
    assert_eq!(s.objects[2].loc.line, 3);
    assert_eq!(s.objects[3].rargs[3], 3.0);
    assert_eq!(&*s.objects[4].loc.file.name(), "!echo m sphere d 0 0 4 0 0 0 4");
    assert_eq!(s.objects[1].modifier, Some(0));
}

#[test]
fn failing_or_silent_commands_only_warn() {
    let s = read("!false\n!true\nvoid plastic m 0 0 5 .5 .5 .5 0 0\n");
    assert_eq!(s.len(), 1);
    let mut r = SceneReader::new();
    r.read_input("!echo void plastic m 0 0 5 1 1 1 0 0; exit 3").unwrap();
    assert_eq!(r.finish().len(), 1);
    // Errors inside command output name the command.
    let msg = fail("!echo; echo nosuch sphere s 0 0 4 0 0 0 1\n");
    assert_eq!(msg, "!echo; echo nosuch sphere s 0 0 4 0 0 0 1:2: undefined modifier \"nosuch\" (object \"s\")");
}

#[test]
fn files_and_scene_continuation() {
    let dir = std::env::temp_dir().join(format!("scene_reader_test_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let a = dir.join("a.rad");
    let b = dir.join("b.rad");
    let empty = dir.join("empty.rad");
    std::fs::write(&a, RED).unwrap();
    std::fs::write(&b, "red sphere s 0 0 4 0 0 0 1\n").unwrap();
    std::fs::write(&empty, "# nothing\n").unwrap();
    let inputs: Vec<String> = [&a, &empty, &b].iter().map(|p| p.display().to_string()).collect();
    let s = read_scene(&inputs).unwrap();
    assert_eq!(s.len(), 2);
    assert_eq!(s.objects[1].modifier, Some(0));
    assert_eq!(&*s.objects[1].loc.file.name(), inputs[2].as_str());

    // oconv -i: names defined before are still known.
    let mut r = SceneReader::with_scene(read_scene(&inputs[..1]).unwrap());
    r.read_input(&inputs[2]).unwrap();
    assert_eq!(r.finish(), s);

    let missing = dir.join("local.rad").display().to_string();
    let e = read_scene(std::slice::from_ref(&missing)).unwrap_err();
    assert_eq!(e.kind, Kind::System);
    assert_eq!(e.message, format!("cannot open scene file \"{missing}\": No such file or directory"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn with_scene_keeps_radiances_modifier_choice() {
    let first = read(
        "void plastic m 0 0 5 1 1 1 0 0\nvoid plastic m 0 0 5 2 2 2 0 0\nvoid plastic m 0 0 5 2 2 2 0 0\n",
    );
    let mut r = SceneReader::with_scene(first);
    r.read_str("m sphere s 0 0 4 0 0 0 1\n", "more.rad").unwrap();
    assert_eq!(r.finish().objects[3].modifier, Some(1));
}

#[test]
fn long_words_are_split_like_radiance() {
    // The 512th byte is lost and the rest becomes the string count.
    let name = "x".repeat(600);
    let msg = fail(&format!("void plastic {name} 0 0 5 .5 .5 .5 0 0\n"));
    assert!(msg.starts_with(&format!("t.rad:1: bad string argument count \"{}\"", "x".repeat(88))), "{msg}");
}
