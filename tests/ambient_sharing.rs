//! The irradiance cache across runs and processes: a second run with the
//! same `-af` reuses the records, two processes share one file at once, and
//! files cross over with real Radiance both ways (when it is installed).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ambient-sharing-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The room scene as a frozen octree made by our oconv.
fn room_octree(dir: &Path) -> PathBuf {
    let scene = repo().join("radiance-scenes/room");
    let out = Command::new(env!("CARGO_BIN_EXE_oconv")).arg("-f").arg("scene.rad").current_dir(&scene).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let oct = dir.join("room.oct");
    std::fs::write(&oct, out.stdout).unwrap();
    oct
}

/// The room's irradiance points.
fn points() -> Vec<u8> {
    std::fs::read(repo().join("radiance-scenes/room/irradiance.rays")).unwrap()
}

/// Quick ambient settings: one bounce, few divisions.
const SETTINGS: &[&str] = &["-h", "-I", "-ab", "1", "-ad", "128", "-as", "32", "-aa", ".15"];

fn rtrace(program: &Path, env: &[(String, String)], oct: &Path, amb: &Path, input: &[u8]) -> Vec<u8> {
    let mut child = Command::new(program)
        .args(SETTINGS)
        .arg("-af")
        .arg(amb)
        .arg(oct)
        .envs(env.iter().cloned())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    out.stdout
}

/// Records in an ambient file, as our lookamb -d counts them (it stops at
/// the first invalid record, so a damaged file shows as a short count).
fn records(amb: &Path, lookamb: &Path, env: &[(String, String)]) -> usize {
    let out = Command::new(lookamb).args(["-h", "-d"]).arg(amb).envs(env.iter().cloned()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).lines().count()
}

fn record_bytes(amb: &Path) -> usize {
    let bytes = std::fs::read(amb).unwrap();
    let header_end = bytes.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    bytes.len() - header_end - 2
}

fn ours() -> (PathBuf, PathBuf) {
    (PathBuf::from(env!("CARGO_BIN_EXE_rtrace")), PathBuf::from(env!("CARGO_BIN_EXE_lookamb")))
}

#[test]
fn a_second_run_reuses_the_records() {
    let dir = scratch("reuse");
    let oct = room_octree(&dir);
    let amb = dir.join("room.amb");
    let (rt, la) = ours();
    let first = rtrace(&rt, &[], &oct, &amb, &points());
    let n1 = records(&amb, &la, &[]);
    assert!(n1 > 20, "only {n1} records");
    assert_eq!(record_bytes(&amb), n1 * 67, "the file holds whole, valid records only");
    let second = rtrace(&rt, &[], &oct, &amb, &points());
    let n2 = records(&amb, &la, &[]);
    assert!(n2 - n1 <= n1 / 20, "second run added {} records to {n1}", n2 - n1);
    // Reused records give (nearly) the irradiance the first run found.
    let values = |o: &[u8]| -> Vec<f64> {
        String::from_utf8_lossy(o).split_whitespace().map(|w| w.parse().unwrap()).collect()
    };
    let (v1, v2) = (values(&first), values(&second));
    assert_eq!(v1.len(), v2.len());
    let mut rel: Vec<f64> = v1.iter().zip(&v2).map(|(a, b)| (a - b).abs() / a.abs().max(1e-3)).collect();
    rel.sort_by(f64::total_cmp);
    assert!(rel[rel.len() / 2] < 0.01, "median change {}", rel[rel.len() / 2]);
}

#[test]
fn two_processes_share_one_file_at_once() {
    let dir = scratch("two");
    let oct = room_octree(&dir);
    let amb = dir.join("room.amb");
    let (rt, la) = ours();
    let input = points();
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| rtrace(&rt, &[], &oct, &amb, &input));
        let b = s.spawn(|| rtrace(&rt, &[], &oct, &amb, &input));
        (a.join().unwrap(), b.join().unwrap())
    });
    let lines = |o: &[u8]| String::from_utf8_lossy(o).lines().count();
    assert_eq!(lines(&a), lines(&input));
    assert_eq!(lines(&b), lines(&input));
    let n = records(&amb, &la, &[]);
    assert!(n > 20);
    assert_eq!(record_bytes(&amb), n * 67, "interleaved appends left a damaged file");
}

/// Real Radiance, when installed: its bin folder and RAYPATH.
fn oracle() -> Option<(PathBuf, Vec<(String, String)>)> {
    let bin = std::env::var_os("RADIANCE_ORACLE_BIN").map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(std::env::var("HOME").unwrap_or_default()).join(".cache/radiance-oracle/1.3.1/pyradiance/bin")
    });
    if !bin.join("rtrace").is_file() {
        println!("skipping: real Radiance not installed");
        return None;
    }
    let lib = bin.parent()?.join("lib");
    Some((bin, vec![("RAYPATH".into(), format!(".:{}", lib.display()))]))
}

#[test]
fn ambient_files_cross_over_with_real_rtrace() {
    let Some((bin, env)) = oracle() else { return };
    let dir = scratch("cross");
    let oct = room_octree(&dir);
    let (rt, la) = ours();
    // Ours writes, real reads (lookamb) and reuses (rtrace).
    let amb = dir.join("ours.amb");
    rtrace(&rt, &[], &oct, &amb, &points());
    let n = records(&amb, &la, &[]);
    assert_eq!(records(&amb, &bin.join("lookamb"), &env), n, "real lookamb reads every record of ours");
    rtrace(&bin.join("rtrace"), &env, &oct, &amb, &points());
    let m = records(&amb, &la, &[]);
    assert!(m - n <= n / 20, "real rtrace added {} records to our {n}", m - n);
    // Real writes, ours reuses.
    let amb = dir.join("real.amb");
    rtrace(&bin.join("rtrace"), &env, &oct, &amb, &points());
    let n = records(&amb, &bin.join("lookamb"), &env);
    rtrace(&rt, &[], &oct, &amb, &points());
    let m = records(&amb, &bin.join("lookamb"), &env);
    assert!(m - n <= n / 20, "our rtrace added {} records to real's {n}", m - n);
}
