//! Meshes and instances against real rtrace (tests/data/volumes; inputs
//! written by make_inputs.py, meshes, octrees and goldens made by real
//! obj2mesh, oconv and rtrace in regenerate.sh there).
//!
//! * `mesh/`: one `.rtm` with vertex normals, (u, v), two materials (one
//!   patterned by Lu, Lv) placed four times: void modifier, scaled and
//!   turned, with a modifier of its own, mirrored.
//! * `instance/`: a frozen octree of every surface type placed plain,
//!   turned and scaled, mirrored with a replacing modifier; an octree of
//!   instances (and a mesh) placed twice.
//!
//! At the deterministic settings of each folder's `opts`, our rtrace on real
//! oconv's octree gives real rtrace's values (radiance, `-I`, and the ray
//! fields `-oLMmNnp`) to the printed digits. The live test also compares
//! `-ab 2` against real rtrace within real rtrace's own noise.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Values are printed to 7 digits; near zero the difference is taken
/// relative to 1e-3.
const RELATIVE: f64 = 1e-5;

fn case_dir(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/volumes").join(name)
}

fn rtrace(program: &Path, case: &Path, extra: &[&str], rays: &str, raypath: &str) -> (String, String, bool) {
    let opts = std::fs::read_to_string(case.join("opts")).unwrap();
    let out = Command::new(program)
        .arg("-h")
        .args(opts.split_ascii_whitespace())
        .args(extra)
        .arg("real.oct")
        .current_dir(case)
        .env("RAYPATH", raypath)
        .stdin(Stdio::from(std::fs::File::open(case.join(rays)).unwrap()))
        .output()
        .unwrap();
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        out.status.success(),
    )
}

/// Token by token: numbers within RELATIVE, words equal.
fn disagreements(what: &str, ours: &str, real: &str) -> Vec<String> {
    let (a, b): (Vec<&str>, Vec<&str>) = (ours.split_ascii_whitespace().collect(), real.split_ascii_whitespace().collect());
    if a.len() != b.len() {
        return vec![format!("{what}: {} words, real rtrace gave {}", a.len(), b.len())];
    }
    let mut bad = Vec::new();
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        let same = match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(p), Ok(q)) => (p - q).abs() <= RELATIVE * q.abs().max(1e-3),
            _ => x == y,
        };
        if !same {
            bad.push(format!("{what}: word {k}: ours {x}, real {y}"));
        }
    }
    bad
}

fn ours() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_rtrace"))
}

#[test]
fn meshes_and_instances_match_real_rtrace() {
    let mut failures = Vec::new();
    for case in ["mesh", "instance"] {
        let dir = case_dir(case);
        for (extra, golden) in
            [(&[][..], "golden.txt"), (&["-I"][..], "golden_irradiance.txt"), (&["-oLMmNnp"][..], "golden_fields.txt")]
        {
            let want = std::fs::read_to_string(dir.join(golden)).unwrap();
            assert!(want.lines().count() > 1000, "{case}/{golden}: too few rays");
            let (got, err, ok) = rtrace(&ours(), &dir, extra, "rays.txt", ".");
            assert!(ok, "{case}: our rtrace failed: {err}");
            failures.extend(disagreements(&format!("{case}/{golden}"), &got, &want).into_iter().take(10));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// What the goldens test: the rays see meshes (their materials, the mesh's
/// own modifier and the pseudo objects' patterns) and every instanced type.
#[test]
fn the_goldens_see_what_the_volumes_hold() {
    let fields = std::fs::read_to_string(case_dir("mesh").join("golden_fields.txt")).unwrap();
    for m in ["red", "blue", "floor", "grey"] {
        assert!(fields.split_ascii_whitespace().any(|w| w == m), "mesh rays never hit material {m}");
    }
    let fields = std::fs::read_to_string(case_dir("instance").join("golden_fields.txt")).unwrap();
    for m in ["red", "striped", "gold", "dim", "blue", "floor"] {
        assert!(fields.split_ascii_whitespace().any(|w| w == m), "instance rays never hit material {m}");
    }
}

fn oracle() -> Option<PathBuf> {
    let bin = std::env::var("RADIANCE_ORACLE_BIN").map(PathBuf::from).unwrap_or_else(|_| {
        Path::new(&std::env::var("HOME").unwrap_or_default()).join(".cache/radiance-oracle/1.3.1/pyradiance/bin")
    });
    bin.join("rtrace").exists().then_some(bin)
}

/// Per-ray relative differences (max over RGB, relative to the larger of
/// the reference and `floor`), sorted.
fn relative_errors(a: &str, b: &str, floor: f64) -> Vec<f64> {
    let rows = |s: &str| -> Vec<Vec<f64>> {
        s.lines().map(|l| l.split_ascii_whitespace().map(|w| w.parse().unwrap()).collect()).collect()
    };
    let (a, b) = (rows(a), rows(b));
    assert_eq!(a.len(), b.len());
    let mut e: Vec<f64> = a
        .iter()
        .zip(&b)
        .map(|(x, y)| {
            let m = y.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(floor);
            x.iter().zip(y).fold(0.0f64, |d, (p, q)| d.max((p - q).abs())) / m
        })
        .collect();
    e.sort_by(f64::total_cmp);
    e
}

fn quantile(e: &[f64], q: f64) -> f64 {
    e[((e.len() - 1) as f64 * q) as usize]
}

/// Live: the goldens are what real rtrace gives now, and at `-ab 2` ours
/// differs from real rtrace no more than real rtrace from itself with the
/// rays in reverse order (another random sequence), median and p95, with a
/// 25% allowance.
#[test]
fn meshes_and_instances_match_live_oracle() {
    let Some(bin) = oracle() else {
        eprintln!("notice: real Radiance not installed; live mesh and instance checks skipped");
        return;
    };
    let raypath = format!(".:{}", bin.join("../lib").display());
    let mut failures = Vec::new();
    for case in ["mesh", "instance"] {
        let dir = case_dir(case);
        let (real, err, ok) = rtrace(&bin.join("rtrace"), &dir, &[], "rays.txt", &raypath);
        assert!(ok, "{case}: real rtrace failed: {err}");
        if real != std::fs::read_to_string(dir.join("golden.txt")).unwrap() {
            failures.push(format!("{case}: golden is stale, rerun tests/data/volumes/regenerate.sh"));
        }
        let rays = std::fs::read_to_string(dir.join("rays.txt")).unwrap();
        let reversed: String = rays.lines().rev().map(|l| format!("{l}\n")).collect();
        let tmp = std::env::temp_dir().join(format!("volumes_rev_{case}_{}.txt", std::process::id()));
        std::fs::write(&tmp, reversed).unwrap();
        let ab2 = ["-ab", "2", "-aa", "0", "-ad", "256"];
        let unreverse = |s: String| -> String { s.lines().rev().map(|l| format!("{l}\n")).collect() };
        let real_a = rtrace(&bin.join("rtrace"), &dir, &ab2, "rays.txt", &raypath).0;
        let real_b = unreverse(rtrace(&bin.join("rtrace"), &dir, &ab2, tmp.to_str().unwrap(), &raypath).0);
        let (ours_a, err, ok) = rtrace(&ours(), &dir, &ab2, "rays.txt", &raypath);
        assert!(ok, "{case}: our rtrace failed: {err}");
        std::fs::remove_file(&tmp).ok();
        let floor = 0.05;
        let noise = relative_errors(&real_b, &real_a, floor);
        let ours_err = relative_errors(&ours_a, &real_a, floor);
        let (nm, n95) = (quantile(&noise, 0.5), quantile(&noise, 0.95));
        let (om, o95) = (quantile(&ours_err, 0.5), quantile(&ours_err, 0.95));
        println!("{case} -ab 2: real vs real reversed median {nm:.4} p95 {n95:.4}; ours vs real median {om:.4} p95 {o95:.4}");
        if om > 1.25 * nm + 1e-4 || o95 > 1.25 * n95 + 1e-3 {
            failures.push(format!(
                "{case} -ab 2: ours vs real median {om:.4} p95 {o95:.4} beyond real's own noise {nm:.4} / {n95:.4}"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Our oconv of a scene over `files` (not frozen: rtrace then re-reads
/// the scene file and knows its lines), then the files in `after`
/// replace (empty data: remove) theirs, then our rtrace on the octree: did
/// both succeed, and the first failure's standard error.
fn run_scene(files: &[(&str, &[u8])], scene: &str, after: &[(&str, &[u8])]) -> (bool, String) {
    static CASE: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = CASE.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("volumes_bad_{}_{k}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, data) in files {
        std::fs::write(dir.join(name), data).unwrap();
    }
    std::fs::write(dir.join("scene.rad"), scene).unwrap();
    let oct = Command::new(env!("CARGO_BIN_EXE_oconv")).arg("scene.rad").current_dir(&dir).env("RAYPATH", ".").output().unwrap();
    if !oct.status.success() {
        std::fs::remove_dir_all(&dir).ok();
        return (false, String::from_utf8_lossy(&oct.stderr).into_owned());
    }
    std::fs::write(dir.join("scene.oct"), &oct.stdout).unwrap();
    for (name, data) in after {
        if data.is_empty() {
            std::fs::remove_file(dir.join(name)).unwrap();
        } else {
            std::fs::write(dir.join(name), data).unwrap();
        }
    }
    let out = Command::new(ours())
        .args(["-h", "scene.oct"])
        .current_dir(&dir)
        .env("RAYPATH", ".")
        .stdin(Stdio::piped())
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).ok();
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn bad_meshes_and_instances_are_one_line_errors() {
    let blob = std::fs::read(case_dir("mesh").join("blob.rtm")).unwrap();
    let truncated = &blob[..blob.len() / 2];
    let mut flipped = blob.clone();
    let body = flipped.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    flipped[body] ^= 0x40; // the magic number
    let thing = std::fs::read(case_dir("instance").join("thing.oct")).unwrap();
    let good: Vec<(&str, &[u8])> = vec![("m.rtm", &blob), ("t.oct", &thing)];
    let mesh = "\n\nvoid mesh m 1 m.rtm 0 0\n";
    let inst = "\n\nvoid instance i 1 t.oct 0 0\n";
    let cases: Vec<(&str, Vec<(&str, &[u8])>, &[&str])> = vec![
        (mesh, vec![("m.rtm", b"")], &["scene.rad:3", "cannot find mesh file \"m.rtm\""]),
        (mesh, vec![("m.rtm", truncated)], &["scene.rad:3", "m.rtm", "truncated"]),
        (mesh, vec![("m.rtm", &flipped)], &["scene.rad:3", "m.rtm", "incompatible mesh format"]),
        (mesh, vec![("m.rtm", b"#?RADIANCE\nFORMAT=ascii\n\n")], &["scene.rad:3", "m.rtm"]),
        (inst, vec![("t.oct", b"")], &["scene.rad:3", "cannot find octree file \"t.oct\""]),
        (inst, vec![("t.oct", truncated)], &["scene.rad:3", "t.oct"]),
        ("void mesh m 3 m.rtm -t 1 0 0\n", vec![], &["scene.rad:1", "mesh \"m\""]),
        ("void mesh m 0 0 0\n", vec![], &["scene.rad:1", "mesh \"m\""]),
        ("void instance i 2 t.oct -q 0 0\n", vec![], &["scene.rad:1", "instance \"i\""]),
    ];
    for (k, (scene, after, want)) in cases.into_iter().enumerate() {
        let (ok, err) = run_scene(&good, scene, &after);
        assert!(!ok, "case {k}: succeeded");
        assert_eq!(err.lines().count(), 1, "case {k}: not one line: {err}");
        assert!(!err.contains("panicked"), "case {k}: {err}");
        for w in want {
            assert!(err.contains(w), "case {k}: {err:?} does not name {w:?}");
        }
    }
}

/// An octree holding an instance of itself is refused, not followed forever.
#[test]
fn an_instance_of_itself_is_refused() {
    let dir = std::env::temp_dir().join(format!("volumes_self_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("a.rad"), "void plastic p 0 0 5 .5 .5 .5 0 0\np sphere s 0 0 4 0 0 0 1\n").unwrap();
    let oconv = |args: &[&str], out: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_oconv")).args(args).current_dir(&dir).output().unwrap();
        assert!(o.status.success(), "oconv {args:?}: {}", String::from_utf8_lossy(&o.stderr));
        std::fs::write(dir.join(out), &o.stdout).unwrap();
    };
    oconv(&["-f", "a.rad"], "self.oct");
    // self.oct's scene names self.oct itself: made by hand, as oconv would
    // (its instance bounds are those of the first self.oct).
    let scene = "void plastic p 0 0 5 .5 .5 .5 0 0\np sphere s 0 0 4 0 0 0 1\nvoid instance me 1 self.oct 0 0\n";
    std::fs::write(dir.join("b.rad"), scene).unwrap();
    oconv(&["-f", "b.rad"], "b.oct");
    std::fs::copy(dir.join("b.oct"), dir.join("self.oct")).unwrap();
    let out = Command::new(ours()).args(["-h", "self.oct"]).current_dir(&dir).env("RAYPATH", ".").stdin(Stdio::piped()).output().unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("instances itself") && err.lines().count() == 1, "{err}");
}

/// Our obj2mesh makes the committed meshes byte for byte: those of
/// tests/data/volumes were made by real obj2mesh (regenerate.sh), those of
/// radiance-scenes/meshes by ours (make.sh; the live test below checks real
/// obj2mesh makes the same).
#[test]
fn our_obj2mesh_makes_the_committed_meshes() {
    for (dir, args) in mesh_files() {
        let out = Command::new(env!("CARGO_BIN_EXE_obj2mesh")).args(&args).current_dir(&dir).output().unwrap();
        assert!(out.status.success(), "obj2mesh {args:?}: {}", String::from_utf8_lossy(&out.stderr));
        let want = std::fs::read(dir.join(args.last().unwrap().replace(".obj", ".rtm"))).unwrap();
        assert!(out.stdout == want, "{}: our obj2mesh {args:?} differs from the committed mesh", dir.display());
    }
}

/// Live: real obj2mesh makes the same bytes from the same OBJ files.
#[test]
fn real_obj2mesh_makes_the_committed_meshes() {
    let Some(bin) = oracle() else {
        eprintln!("notice: real Radiance not installed; live obj2mesh check skipped");
        return;
    };
    for (dir, args) in mesh_files() {
        let out = Command::new(bin.join("obj2mesh")).args(&args).current_dir(&dir).output().unwrap();
        let want = std::fs::read(dir.join(args.last().unwrap().replace(".obj", ".rtm"))).unwrap();
        assert!(out.stdout == want, "{}: real obj2mesh {args:?} differs from the committed mesh", dir.display());
    }
}

/// The meshes committed with their OBJ files: folder and obj2mesh's
/// arguments (writing to standard output).
fn mesh_files() -> Vec<(PathBuf, Vec<String>)> {
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("radiance-scenes/meshes");
    let args = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    vec![
        (case_dir("mesh"), args(&["-a", "blob.mat", "blob.obj"])),
        (case_dir("instance"), args(&["cube.obj"])),
        (scenes.clone(), args(&["-a", "vase.mat", "vase.obj"])),
        (scenes, args(&["gem.obj"])),
    ]
}
