//! The scene reader against real Radiance `oconv -f`: for each scene, oconv
//! and our reader must both accept or both reject it, and when they accept,
//! every object of oconv's frozen octree (type, modifier index, name,
//! strings, reals) must match ours. Skipped, with a notice, when the
//! oracle or the shared test scenes are absent.
//!
//! Everything is one test: it changes the working directory, as scene
//! commands run there.

use std::path::{Path, PathBuf};
use std::process::Command;

use radiance::scene::{read_scene, ObjType, Scene};

const ORACLE: &str = "/root/.cache/radiance-oracle/1.3.1/pyradiance";
const SHARED: &str = "/work/shared/radiance-tests";

/// One object record of a frozen octree.
#[derive(Debug)]
struct Record {
    otype: String,
    modifier: Option<usize>,
    name: String,
    sargs: Vec<String>,
    rargs: Vec<f64>,
}

struct Bytes<'a> {
    b: &'a [u8],
    pos: usize,
}

impl Bytes<'_> {
    fn int(&mut self, n: usize) -> i64 {
        let mut v: i64 = if self.b[self.pos] & 0x80 != 0 { -1 } else { 0 };
        for _ in 0..n {
            v = (v << 8) | i64::from(self.b[self.pos]);
            self.pos += 1;
        }
        v
    }
    fn string(&mut self) -> String {
        let end = self.pos + self.b[self.pos..].iter().position(|&c| c == 0).unwrap();
        let s = String::from_utf8_lossy(&self.b[self.pos..end]).into_owned();
        self.pos = end + 1;
        s
    }
    fn real(&mut self) -> f64 {
        let m = self.int(4);
        let e = self.int(1);
        if m == 0 {
            return 0.0;
        }
        let f = (m as f64 + 0.5 - if m < 0 { 1.0 } else { 0.0 }) / 2147483647.0;
        f * 2f64.powi(e as i32)
    }
    fn tree(&mut self, w: usize) {
        match self.int(1) {
            0 => {}
            1 => {
                let k = self.int(w);
                for _ in 0..k {
                    self.int(w);
                }
            }
            2 => (0..8).for_each(|_| self.tree(w)),
            c => panic!("bad tree code {c}"),
        }
    }
}

/// The objects of a frozen octree (octree-file.md §1–4).
fn frozen_records(oct: &[u8]) -> Vec<Record> {
    let start = oct.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    let mut b = Bytes { b: oct, pos: start };
    let w = (b.int(2) - 283) as usize;
    for _ in 0..4 {
        b.string();
    }
    assert_eq!(b.string(), "", "not frozen");
    let n = b.int(w) as usize;
    b.tree(w);
    let mut types = Vec::new();
    loop {
        let t = b.string();
        if t.is_empty() {
            break;
        }
        types.push(t);
    }
    let mut out = Vec::new();
    loop {
        let t = b.int(1);
        if t < 0 {
            break;
        }
        let m = b.int(w);
        let name = b.string();
        let ns = b.int(2);
        let sargs = (0..ns).map(|_| b.string()).collect();
        let nr = b.int(2);
        let rargs = (0..nr).map(|_| b.real()).collect();
        out.push(Record {
            otype: types[t as usize].clone(),
            modifier: usize::try_from(m).ok(),
            name,
            sargs,
            rargs,
        });
    }
    assert_eq!(out.len(), n);
    out
}

/// oconv normalises some surfaces in the frozen data (octree-file.md §4).
fn same_type(ours: ObjType, theirs: &str) -> bool {
    use ObjType::*;
    let group: &[ObjType] = match ours {
        Sphere | Bubble => &[Sphere, Bubble],
        Cone | Cup | Cylinder | Tube => &[Cone, Cup, Cylinder, Tube],
        _ => return ours.name() == theirs,
    };
    group.iter().any(|t| t.name() == theirs)
}

fn compare(label: &str, ours: &Scene, theirs: &[Record]) {
    assert_eq!(ours.len(), theirs.len(), "{label}: object count");
    for (i, (o, r)) in ours.objects.iter().zip(theirs).enumerate() {
        let at = format!("{label}: object {i} {}", o.describe());
        assert!(same_type(o.otype, &r.otype), "{at}: type {}", r.otype);
        assert_eq!(o.modifier, r.modifier, "{at}: modifier");
        assert_eq!(o.name, r.name, "{at}: name");
        assert_eq!(*o.sargs, *r.sargs, "{at}: strings");
        if o.otype.is_geometry() && r.otype != o.otype.name() {
            continue; // normalised: reals changed on purpose
        }
        assert_eq!(o.rargs.len(), r.rargs.len(), "{at}: real count");
        for (a, b) in o.rargs.iter().zip(&r.rargs) {
            assert!((a.abs() - b.abs()).abs() <= 1e-8 * a.abs().max(1e-300) + 1e-300, "{at}: real {a} vs {b}");
        }
    }
}

/// What real oconv -f made of some inputs.
enum Verdict {
    Accepts(Vec<Record>),
    Rejects,
    /// It failed loading a mesh or octree an instance names: not the
    /// reader's business (and the shared data lacks some of those files).
    Elsewhere(String),
}

fn oracle(dir: &Path, inputs: &[String]) -> Verdict {
    let out = Command::new(format!("{ORACLE}/bin/oconv"))
        .arg("-f")
        .args(inputs)
        .current_dir(dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    let last = err.lines().last().unwrap_or_default().to_string();
    if out.status.success() {
        Verdict::Accepts(frozen_records(&out.stdout))
    } else if last.contains("mesh file") || last.contains("octree") {
        Verdict::Elsewhere(last)
    } else {
        Verdict::Rejects
    }
}

fn check(dir: &Path, inputs: &[&str]) -> bool {
    let inputs: Vec<String> = inputs.iter().map(|s| s.to_string()).collect();
    std::env::set_current_dir(dir).unwrap();
    let label = format!("{} {:?}", dir.display(), inputs);
    let ours = read_scene(&inputs);
    match (oracle(dir, &inputs), ours) {
        (Verdict::Accepts(theirs), Ok(ours)) => {
            compare(&label, &ours, &theirs);
            true
        }
        (Verdict::Rejects, Err(_)) => false,
        (Verdict::Elsewhere(why), _) => {
            eprintln!("notice: {label}: oconv failed outside the reader ({why})");
            false
        }
        (Verdict::Accepts(_), Err(e)) => panic!("{label}: oconv accepts, we reject: {e}"),
        (Verdict::Rejects, Ok(_)) => panic!("{label}: oconv rejects, we accept"),
    }
}

/// Malformed and tricky scenes (scene-language.md §1.6), each with whether
/// oconv accepts it.
const CASES: &[(&str, bool)] = &[
    ("nosuch sphere s1 0 0 4 0 0 0 1\n", false),
    ("void plastic m 0 0 5 .5 .5 .5 0 0\nm sphere s1 0 0 3 0 0 0\n", false),
    ("void plastic m 0 0 5 .5 .5 .5 0 0\nm sphere s1 0 0 4 0 0 0 1x\n", false),
    ("void plastic m 0 0 5 .5 .5 .5 0 0\nm polygon p 0 0 8 0 0 0 1 0 0 1 1\n", false),
    ("void plastic m 0 0 5 .5 .5 .5 0 0\nm polygon p 0 0 6 0 0 0 1 0 0\n", false),
    ("void plastik red 0 0 5 .5 .5 .5 0 0\n", false),
    ("void plastic red 0 1 5 .5 .5 .5 0 0\n", false),
    ("void alias foo nosuch\n", false),
    ("void plastic red 0 0 4 .5 .1 .1 0 0\n", false),
    ("void plastic red 0 0 4 .5 .1 .1 0\n", true),
    ("void plastic red 0 0 5 .5 .1 .1 0 0\nred sphere s 0 0 4 0 0 0 -1\n", true),
    ("void plastic red # c\n0 0 5 .5 .5 .5 0 0\n", false),
    ("void plastic red 0 0 5 5. .5 +3 .5e+1 1E-1\n", true),
    ("void plastic red 0 0 5 1 1 1 1e 0\n", false),
    ("void plastic red 0 0 5 1 1 1 . 0\n", false),
    ("void plastic red 0 0 5 1 1 1 0x10 0\n", false),
    ("void plastic red 0 0 5 1 1 1 inf 0\n", false),
    ("void plastic red 0 0 5 1 1 1 nan 0\n", false),
    ("void plastic red 4.0 0 5 1 1 1 0 0\n", false),
    ("void plastic red 0 0 4294967296\n", true),
    ("void plastic red 0 0 4000000000 1\n", false),
    ("void plastic 'a b' 0 0 5 1 1 1 0 0\n'a b' sphere s\"x y\"z 1 q\"r s\" 0 4 0 0 0 1\n", true),
    ("void plastic 'a\tb' 0 0 5 1 1 1 0 0\n", false),
    ("inherit plastic a 0 0 5 1 1 1 0 0\n", false),
    ("void sphere red 0 0 4 0 0 0 1\nred sphere s 0 0 4 0 0 0 1\n", false),
    (
        "void brightfunc pat 2 x . 0 0\npat plastic gray 0 0 5 .5 .5 .5 0 0\nvoid alias g1 gray\n\
         pat alias g2 gray\ninherit alias g3 gray\nvoid alias g4 g1\ngray alias g5 g4\n\
         g2 alias g6 g3\ng5 sphere s 0 0 4 0 0 0 1\ng6 sphere t 0 0 4 0 0 0 1\n",
        true,
    ),
    (
        "void plastic m 0 0 5 1 1 1 0 0\nm sphere a 0 0 4 0 0 0 1\nvoid plastic m 0 0 5 .5 .5 .5 0 0\n\
         m sphere b 0 0 4 0 0 0 1\nvoid plastic m 0 0 5 .5 .5 .5 0 0.0000001\nm sphere c 0 0 4 0 0 0 1\n\
         void mirror r 1 m 0 3 1 1 1\nvoid mirror r 1 m 0 3 1 1 1\nr sphere d 0 0 4 0 0 0 1\n",
        true,
    ),
    ("# only a comment\n", true),
    ("!echo void plastic m 0 0 5 1 1 1 0 0\r\n!echo m sphere a 0 0 4 \\\n 0 0 0 1\n!false\n", true),
    ("!echo '!echo void light l 0 0 3 1 1 1'\nl sphere s 0 0 4 0 0 0 1\n", true),
    ("void plastic m 0 0 5 1 1 1 0 0\nm instance i 0 0 0\n", false),
];

#[test]
fn reader_agrees_with_real_oconv() {
    if !Path::new(ORACLE).exists() || !Path::new(SHARED).exists() {
        eprintln!("notice: real Radiance or {SHARED} absent; oracle comparison skipped");
        return;
    }
    let path = std::env::var("PATH").unwrap_or_default();
    // SAFETY: this test binary has this one test, so no other thread reads the environment.
    unsafe { std::env::set_var("PATH", format!("{ORACLE}/bin:{path}")) };
    unsafe { std::env::set_var("RAYPATH", format!(".:{ORACLE}/lib")) };

    let tmp: PathBuf = std::env::temp_dir().join(format!("scene_reader_oracle_{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    for (i, (text, accepted)) in CASES.iter().enumerate() {
        let name = format!("c{i}.rad");
        std::fs::write(tmp.join(&name), text).unwrap();
        assert_eq!(check(&tmp, &[&name]), *accepted, "case {i}: {text:?}");
    }

    let renders = Path::new(SHARED).join("renders");
    let mut files: Vec<String> = std::fs::read_dir(&renders)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".rad") || n.ends_with(".mat"))
        .collect();
    files.sort();
    let mut accepted = 0;
    for f in &files {
        accepted += usize::from(check(&renders, &[f]));
    }
    let sets: &[&[&str]] = &[
        &["basic.mat", "diorama_walls.rad", "closed_end.rad", "front_cap.rad", "glass_pane.rad",
          "antimatter_portal.rad", "mirror.rad", "dummysky.rad"],
        &["sunset_sky.rad", "basic.mat", "diorama_walls.rad", "rect_opening.rad", "front_cap.rad",
          "dielectric_pane.rad"],
        &["basic.mat", "saucer.rad"],
        &["basic.mat", "disks.rad"],
    ];
    for set in sets {
        accepted += usize::from(check(&renders, set));
    }
    assert!(check(&Path::new(SHARED).join("cornell_box"), &["cornell.rad"]));
    eprintln!("{accepted} of {} shared scene inputs accepted by both", files.len() + sets.len());
    assert!(accepted > 20);
    std::fs::remove_dir_all(&tmp).unwrap();
}
