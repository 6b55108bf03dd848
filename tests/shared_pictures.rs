//! Radiance's own mesh.rif (a circle of women: woman.rtm placed by `!xform
//! -a` arrays, with its own materials and under chrome), inst.rif (two
//! instances of porsche.octf, one under an ashik2 material), prism1.rif and
//! prism2.rif (prism windows with their virtual sources), mirror.rif (an
//! antimatter portal and a mirror), mist.rif (a room in bluish mist, two
//! spotlights whose cones of mist scatter their light, -ab 1) and
//! dielectric.rif rendered by our
//! oconv and rpict, against real rpict's pictures in tests/data/pictures
//! (regenerate.sh there records them; the scenes are read in
//! ../shared/radiance-tests/renders, never copied; skipped with a notice
//! when absent).
//!
//! * Our `oconv -f` of each rif's inputs (as real rad gives them, scenes.txt;
//!   our xform first on PATH for the `!xform` lines) is byte-identical to
//!   real oconv's (hash recorded), and for inst.rif to the suite's own
//!   ref/inst.oct (a non-frozen octree: compared without -f).
//! * Each view of views.txt (rad's options for it, the overture and the
//!   picture sharing one ambient file per rif, as rad runs them) at 96
//!   pixels: per 8×8-pixel block, the relative difference of mean
//!   luminance between our picture and real run a. Real rpict's own noise
//!   is the same statistic between its runs a and b (-u+ seeds it from the
//!   clock). Ours must have its median and 90th percentile within 1.5× of
//!   real's (plus 0.5%): pictures of a wrong scene, a missing mesh or
//!   material, or a wrong transform are many times off.
//!
//! Runtime: twelve small pictures at the rifs' settings, about two minutes
//! of one core in release, and some three minutes more for mist (real
//! rpict takes longer); skipped in debug builds (.ci/run runs this file in
//! release).

use std::path::{Path, PathBuf};
use std::process::Command;

use radiance::io::picture::{read_picture, Picture};

const SIZE: usize = 96;
const BLOCK: usize = 8;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn data() -> PathBuf {
    repo().join("tests/data/pictures")
}

fn renders() -> Option<PathBuf> {
    let d = repo().join("../shared/radiance-tests/renders");
    if d.is_dir() {
        Some(d)
    } else {
        eprintln!("notice: {} is absent; its rifs are not rendered", d.display());
        None
    }
}

/// Non-comment lines of a data file, split at the first word.
fn lines(file: &str) -> Vec<(String, String)> {
    std::fs::read_to_string(data().join(file))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let (a, b) = l.split_once(' ').unwrap();
            (a.to_string(), b.to_string())
        })
        .collect()
}

/// Our binaries' folder first on PATH, so that scenes' `!xform` run ours.
fn path_with_ours() -> String {
    let ours = Path::new(env!("CARGO_BIN_EXE_oconv")).parent().unwrap();
    format!("{}:{}", ours.display(), std::env::var("PATH").unwrap_or_default())
}

/// Our oconv of a rif's inputs (a shell line: some are quoted `!` commands).
fn oconv(renders: &Path, inputs: &str, freeze: bool) -> Vec<u8> {
    let flag = if freeze { "-f " } else { "" };
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("\"{}\" {flag}{inputs}", env!("CARGO_BIN_EXE_oconv")))
        .current_dir(renders)
        .env("PATH", path_with_ours())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "our oconv {flag}{inputs}: {err}");
    out.stdout
}

fn sha256(file: &Path) -> String {
    let out = Command::new("sha256sum").arg(file).output().expect("sha256sum is needed");
    String::from_utf8_lossy(&out.stdout).split_whitespace().next().unwrap_or_default().to_string()
}

/// Mean luminance of each BLOCK×BLOCK block.
fn blocks(p: &Picture) -> Vec<f64> {
    let mut out = Vec::new();
    for by in (0..p.height).step_by(BLOCK) {
        for bx in (0..p.width).step_by(BLOCK) {
            let (mut sum, mut n) = (0.0, 0);
            for y in by..(by + BLOCK).min(p.height) {
                for x in bx..(bx + BLOCK).min(p.width) {
                    let c = p.value(x, y);
                    sum += 0.265 * c[0] as f64 + 0.670 * c[1] as f64 + 0.065 * c[2] as f64;
                    n += 1;
                }
            }
            out.push(sum / n as f64);
        }
    }
    out
}

/// Median and 90th percentile of the blocks' relative differences
/// (relative to the larger of the reference block and 1% of the mean).
fn difference(a: &Picture, reference: &Picture) -> (f64, f64) {
    assert_eq!((a.width, a.height), (reference.width, reference.height), "picture sizes differ");
    let (x, r) = (blocks(a), blocks(reference));
    let floor = 0.01 * r.iter().sum::<f64>() / r.len() as f64;
    let mut d: Vec<f64> = x.iter().zip(&r).map(|(p, q)| (p - q).abs() / q.abs().max(floor)).collect();
    d.sort_by(f64::total_cmp);
    (d[d.len() / 2], d[(d.len() - 1) * 9 / 10])
}

fn picture(file: &Path) -> Picture {
    let f = std::fs::File::open(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    read_picture(&mut std::io::BufReader::new(f)).unwrap()
}

fn check_rif(rif: &str) {
    if cfg!(debug_assertions) {
        eprintln!("notice: {rif}.rif pictures are rendered in release builds only");
        return;
    }
    let Some(renders) = renders() else { return };
    let scratch = std::env::temp_dir().join(format!("radiance-rs-pictures-{rif}-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let inputs = lines("scenes.txt").into_iter().find(|(r, _)| r == rif).unwrap().1;
    let oct = scratch.join(format!("{rif}.oct"));
    std::fs::write(&oct, oconv(&renders, &inputs, true)).unwrap();
    let want = std::fs::read_to_string(data().join(format!("{rif}.oct.sha256"))).unwrap();
    assert_eq!(sha256(&oct), want.trim(), "{rif}: our oconv -f differs from real oconv's");
    if rif == "inst" {
        let plain = oconv(&renders, &inputs, false);
        let reference = std::fs::read(renders.join("ref/inst.oct")).unwrap();
        // The header's command line names the program as run; the rest
        // must be the same bytes.
        let body = |b: &[u8]| b[b.windows(2).position(|w| w == b"\n\n").unwrap()..].to_vec();
        assert!(body(&plain) == body(&reference), "our oconv of inst.rif differs from ref/inst.oct");
    }
    let amb = scratch.join(format!("{rif}.amb"));
    let mut failures = Vec::new();
    for (r, rest) in lines("views.txt") {
        if r != rif {
            continue;
        }
        let (view, opts) = rest.split_once(' ').unwrap();
        let opts: Vec<&str> = opts.split_ascii_whitespace().collect();
        let out = scratch.join(format!("{view}.hdr"));
        for (size, file) in [(64, None), (SIZE, Some(&out))] {
            let mut cmd = Command::new(env!("CARGO_BIN_EXE_rpict"));
            cmd.args(&opts).arg("-af").arg(&amb).args(["-x", &size.to_string(), "-y", &size.to_string()]);
            if file.is_none() {
                cmd.args(["-ps", "1"]);
            }
            let o = cmd.arg(&oct).current_dir(&renders).env("RAYPATH", format!("{}:.", renders.display())).output().unwrap();
            assert!(o.status.success(), "{rif} {view}: our rpict: {}", String::from_utf8_lossy(&o.stderr));
            if let Some(f) = file {
                std::fs::write(f, &o.stdout).unwrap();
            }
        }
        let ours = picture(&out);
        let real_a = picture(&data().join(format!("{rif}_{view}_a.hdr")));
        let real_b = picture(&data().join(format!("{rif}_{view}_b.hdr")));
        let (nm, n90) = difference(&real_b, &real_a);
        let (om, o90) = difference(&ours, &real_a);
        println!("{rif} {view}: real b vs a: median {nm:.4} p90 {n90:.4}; ours vs real a: median {om:.4} p90 {o90:.4}");
        if om > 1.5 * nm + 0.005 || o90 > 1.5 * n90 + 0.005 {
            failures.push(format!("{rif} {view}: ours median {om:.4} p90 {o90:.4}, real's own noise {nm:.4} / {n90:.4}"));
        }
    }
    std::fs::remove_dir_all(&scratch).ok();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn mesh_rif_matches_real_rpict() {
    check_rif("mesh");
}

#[test]
fn inst_rif_matches_real_rpict() {
    check_rif("inst");
}

/// prism1.rif: the sunset sky through a prism1 window (prism.cal), its
/// virtual sources at `-dr 1`, the gold vase.
#[test]
fn prism1_rif_matches_real_rpict() {
    check_rif("prism1");
}

/// prism2.rif: as prism1.rif with both of prism.cal's redirections.
#[test]
fn prism2_rif_matches_real_rpict() {
    check_rif("prism2");
}

/// mirror.rif: an antimatter portal, a mirror with its virtual sources at
/// `-dr 1`, glass, a bubble in a cube, the sunset sky.
#[test]
fn mirror_rif_matches_real_rpict() {
    check_rif("mirror");
}

/// dielectric.rif: a dielectric pane, the vase mesh under its own
/// materials, the rectangular fixture.
#[test]
fn dielectric_rif_matches_real_rpict() {
    check_rif("dielectric");
}

/// mist.rif: mist volumes and spotlights scattering in them.
#[test]
fn mist_rif_matches_real_rpict() {
    check_rif("mist");
}

/// The block comparison tells a picture from a darker one.
#[test]
fn the_picture_comparison_can_fail() {
    let Some(_) = renders() else { return };
    let a = picture(&data().join("mesh_def_a.hdr"));
    let mut dark = a.clone();
    for p in &mut dark.pixels {
        p[3] = p[3].saturating_sub(1); // half the value
    }
    let (m, _) = difference(&dark, &a);
    assert!(m > 0.3, "halving every pixel gave a median difference of {m}");
}
