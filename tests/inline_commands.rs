//! `!command` lines of our own generators run inside oconv when PATH would
//! run this build's tools: the octree must be byte-identical to the one
//! made when the shell runs them (the same tools copied elsewhere on PATH,
//! so that they are not "ours" and go through `sh -c`), messages included.

use std::path::Path;
use std::process::Command;

fn oconv(dir: &Path, path: &str) -> (Vec<u8>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_oconv"))
        .arg("-f")
        .arg("scene.rad")
        .current_dir(dir)
        .env("PATH", path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    (out.stdout, String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn generators_in_process_give_what_the_shell_gives() {
    let tmp = std::env::temp_dir().join(format!("inline-commands-{}", std::process::id()));
    let scene = tmp.join("scene");
    let copies = tmp.join("copies");
    std::fs::create_dir_all(scene.join("parts")).unwrap();
    std::fs::create_dir_all(&copies).unwrap();
    let bins = Path::new(env!("CARGO_BIN_EXE_oconv")).parent().unwrap().to_path_buf();
    for t in ["genbox", "genprism", "xform", "gensky"] {
        std::fs::copy(bins.join(t), copies.join(t)).unwrap();
    }
    std::fs::write(
        scene.join("parts/desk.rad"),
        "!genbox wood top 1.6 .8 .03 | xform -t 0 0 .72\n!genprism wood foot 4 0 0 .1 0 .1 .1 0 .1 -l 0 0 .7\n",
    )
    .unwrap();
    std::fs::write(
        scene.join("scene.rad"),
        "void plastic wood 0 0 5 .4 .3 .2 0 0\n\
         !gensky 3 21 12 -a 40 -o 98 -m 105\n\
         !xform -a 4 -t 2 0 0 -a 3 -t 0 2 0 parts/desk.rad\n\
         !echo wood sphere ball 0 0 4 0 0 1 .2 | xform -a 5 -rz 20 -t .3 0 0\n\
         !genbox wood bad 1\n\
         !xform -n x -m wood parts/desk.rad\n",
    )
    .unwrap();
    let sys = std::env::var("PATH").unwrap_or_default();
    let inline = oconv(&scene, &format!("{}:{sys}", bins.display()));
    let shell = oconv(&scene, &format!("{}:{sys}", copies.display()));
    assert!(inline.0.len() > 1000);
    assert_eq!(inline.0, shell.0);
    assert_eq!(inline.1, shell.1);
    assert!(inline.1.contains("bad status"), "{}", inline.1);
    std::fs::remove_dir_all(&tmp).unwrap();
}
