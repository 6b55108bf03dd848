//! The ambient file and lookamb against files real Radiance 6.0a wrote
//! (tests/data/ambient, made by its regenerate.sh), and, when real Radiance
//! is installed, live round trips through real lookamb and rtrace.

use std::path::{Path, PathBuf};
use std::process::Command;

use proptest::prelude::*;
use radiance::ambient::AmbientRecord;
use radiance::io::ambient_file::{
    decode_records, encode_record, parse_header, stored, AmbientFile, Layout, Tail, FLUSH_RECORDS,
};
use radiance::render::RenderOptions;
use radiance::{Color, Vec3};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ambient").join(name)
}

fn read(name: &str) -> Vec<u8> {
    std::fs::read(data(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ambient-file-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    let _ = std::fs::remove_file(&p);
    p
}

fn lookamb(args: &[&str], stdin: Option<&[u8]>) -> (Vec<u8>, String, i32) {
    lookamb_at(Path::new(env!("CARGO_BIN_EXE_lookamb")), args, stdin)
}

fn lookamb_at(bin: &Path, args: &[&str], stdin: Option<&[u8]>) -> (Vec<u8>, String, i32) {
    use std::io::Write;
    let mut cmd = Command::new(bin);
    cmd.args(args).current_dir(data(""));
    cmd.stdin(std::process::Stdio::piped()).stdout(std::process::Stdio::piped());
    cmd.stderr(std::process::Stdio::piped());
    let mut child = cmd.spawn().unwrap();
    let mut input = child.stdin.take().unwrap();
    input.write_all(stdin.unwrap_or(b"")).unwrap();
    drop(input);
    let out = child.wait_with_output().unwrap();
    (out.stdout, String::from_utf8_lossy(&out.stderr).into_owned(), out.status.code().unwrap_or(-1))
}

/// Real Radiance's bin folder, or `None` (with a notice) when it or the
/// shared specs are absent.
fn oracle() -> Option<PathBuf> {
    let bin = std::env::var_os("RADIANCE_ORACLE_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/root/.cache/radiance-oracle/1.3.1/pyradiance/bin"));
    if bin.join("lookamb").is_file() && bin.join("rtrace").is_file() && Path::new("/work/shared").is_dir() {
        Some(bin)
    } else {
        println!("skipping: real Radiance (or /work/shared) not installed");
        None
    }
}

fn records_of(bytes: &[u8]) -> (radiance::io::ambient_file::AmbientHeader, Vec<AmbientRecord>, Tail) {
    let h = parse_header(bytes).expect("valid header");
    let (recs, tail) = decode_records(&bytes[h.data_start..], &h);
    (h, recs, tail)
}

#[test]
fn real_files_decode_and_reencode_byte_for_byte() {
    for name in ["tv.amb", "room.amb", "room.rev", "room.rev-hd", "writer.amb"] {
        let bytes = read(name);
        let (h, recs, tail) = records_of(&bytes);
        assert_eq!(tail, Tail::Clean, "{name}");
        assert_eq!((bytes.len() - h.data_start) % 67, 0);
        assert_eq!(recs.len(), (bytes.len() - h.data_start) / 67, "{name}");
        let mut again = Vec::new();
        for r in &recs {
            encode_record(r, Layout::V6, &mut again);
            assert_eq!(stored(r), *r, "{name}: decoding is a fixed point");
        }
        assert_eq!(again, bytes[h.data_start..], "{name}");
    }
    let (_, recs, _) = records_of(&read("room.amb"));
    assert!(recs.len() > 300);
    assert!(recs.iter().any(|r| r.level == 1) && recs.iter().any(|r| r.level == 0));
}

#[test]
fn spec_record_of_section_8_1() {
    let bytes = read("tv.amb");
    let (h, recs, _) = records_of(&bytes);
    assert_eq!(h.lines[0], "#?RADIANCE");
    assert!(h.lines[1].starts_with("rtrace -av 0 0 0 -aw 0 -ab 1 -aa 0.2 -ad 128"));
    let r = recs[0];
    assert_eq!(r.level, 0);
    assert_eq!(r.weight, 1.0);
    assert_eq!(r.pos, Vec3::new(0.03f32 as f64, 0.7f32 as f64, 0.0011f32 as f64));
    assert_eq!(r.normal, Vec3::Z);
    assert_eq!(r.corral, 0xFE00_00FF);
    assert_eq!(r.value, Color::new(253.5 / 1024.0, 194.5 / 1024.0, 182.5 / 1024.0));
    assert!((r.radius[0] - 0.506678).abs() < 1e-6 && (r.dir_gradient[1] + 0.423887).abs() < 1e-6);
}

#[test]
fn lookamb_prints_like_real_lookamb() {
    let cases: [(&[&str], &str); 6] = [
        (&["tv.amb"], "tv.look"),
        (&["-d", "tv.amb"], "tv.look-d"),
        (&["-h", "tv.amb"], "tv.look-h"),
        (&["-h", "-d", "tv.amb"], "tv.look-hd"),
        (&["-h", "room.amb"], "room.look-h"),
        (&["-h", "-d", "room.amb"], "room.look-hd"),
    ];
    for (args, want) in cases {
        let (out, err, code) = lookamb(args, None);
        assert_eq!((code, err.as_str()), (0, ""), "{args:?}");
        assert!(out == read(want), "lookamb {args:?} differs from {want}");
    }
    // From standard input too.
    let (out, _, _) = lookamb(&["-h", "-d"], Some(&read("room.amb")));
    assert_eq!(out, read("room.look-hd"));
}

#[test]
fn lookamb_reverse_like_real_lookamb() {
    let (out, _, _) = lookamb(&["-r", "-h", "-d", "writer.txt"], None);
    assert_eq!(out, read("writer.amb"));
    let (out, _, _) = lookamb(&["-r", "-h", "-d", "room.look-hd"], None);
    assert_eq!(out, read("room.rev-hd"));
    // Full text with header (ours), then back: real lookamb -r gave room.rev.
    let (text, _, _) = lookamb(&["room.amb"], None);
    let (out, _, _) = lookamb(&["-r"], Some(&text));
    assert_eq!(out, read("room.rev"));
    // Through six decimals the directions and corral bits survive exactly.
    let (_, a, _) = records_of(&read("room.amb"));
    let (_, b, _) = records_of(&out);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((x.normal, x.u, x.corral, x.level), (y.normal, y.u, y.corral, y.level));
    }
}

#[test]
fn lookamb_errors() {
    let (_, err, code) = lookamb(&["-x", "tv.amb"], None);
    assert_eq!(code, 1);
    assert!(err.ends_with("lookamb: unknown option '-x'\n"), "{err}");
    let (_, err, code) = lookamb(&["no-such.amb"], None);
    assert_eq!((code, err.as_str()), (1, "no-such.amb: file not found\n"));
    let (out, err, code) = lookamb(&["writer.txt"], None);
    assert_eq!((code, out.len()), (1, 0));
    assert!(err.ends_with("lookamb: format error on input\n"), "{err}");
    // Spectral files are refused rather than printed wrongly.
    let (out, _, code) = lookamb(&["room6.amb"], None);
    assert_eq!((code, out.len()), (1, 0));
}

fn options() -> RenderOptions {
    let mut o = RenderOptions::rtrace_defaults();
    o.ambient_bounces = 2;
    o.ambient_accuracy = 0.15;
    o
}

fn some_record(k: usize) -> AmbientRecord {
    let t = k as f64;
    AmbientRecord {
        pos: Vec3::new(0.1 * t, 1.0 + (t * 0.37).sin(), 0.001),
        normal: Vec3::Z,
        u: Vec3::new((t * 0.3).cos(), (t * 0.3).sin(), 0.0),
        level: (k % 3) as u8,
        weight: 0.5f64.powi((k % 3) as i32),
        radius: [0.1 + 0.001 * t, 0.2 + 0.001 * t],
        pos_gradient: [0.3, -0.1],
        dir_gradient: [-0.2, 0.05],
        corral: k as u32 * 7919,
        value: Color::new(0.2, 0.1 + 0.001 * t, 0.05),
    }
}

#[test]
fn new_file_has_rtrace_header_and_appends() {
    let path = scratch("new.amb");
    let p = path.to_str().unwrap();
    let (mut f, loaded) = AmbientFile::open(p, &options(), "scene.oct").unwrap();
    assert!(loaded.is_empty());
    for k in 0..5 {
        f.push(&some_record(k));
    }
    assert_eq!(f.sync().unwrap(), []);
    drop(f);
    let bytes = std::fs::read(&path).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    let lines: Vec<&str> = text.split('\n').collect();
    assert_eq!(lines[0], "#?RADIANCE");
    assert!(lines[1].ends_with(
        " -av 0 0 0 -aw 0 -ab 2 -aa 0.15 -ad 1024 -as 512 -ar 256 -dr 2 -ds 0.2 -dt 0.03 -dc 0.75 \
         -ss 1 -st 0.15 -lr -10 -lw 0.0001 -cw 380 780 -cs 3 scene.oct"
    ));
    assert_eq!(lines[2], "SOFTWARE= RADIANCE 6.0a");
    assert!(lines[3].starts_with("CAPDATE= ") && lines[3].len() == 28);
    assert!(lines[4].starts_with("GMT= ") && lines[4].len() == 24);
    assert_eq!(&lines[5..9], ["WAVELENGTH_SPLITS= 780 588 480 380", "NCOMP=3", "FORMAT=Radiance_ambval", ""]);
    let (h, recs, tail) = records_of(&bytes);
    assert_eq!((recs.len(), tail), (5, Tail::Clean));
    assert_eq!(recs[3], stored(&some_record(3)));
    // Reopening loads them and appends after them; the header stays.
    let (mut f, loaded) = AmbientFile::open(p, &RenderOptions::rtrace_defaults(), "other.oct").unwrap();
    assert_eq!(loaded, recs);
    f.push(&some_record(9));
    drop(f);
    let after = std::fs::read(&path).unwrap();
    assert_eq!(after[..bytes.len()], bytes[..]);
    assert_eq!(after.len(), bytes.len() + 67);
    assert_eq!(h.data_start, bytes.len() - 5 * 67);
}

#[test]
fn invalid_records_are_not_written() {
    let path = scratch("invalid.amb");
    let (mut f, _) = AmbientFile::open(path.to_str().unwrap(), &options(), "").unwrap();
    let mut bad = some_record(1);
    bad.radius = [1e-7, 1.0]; // real rtrace aborts on loading this
    f.push(&bad);
    bad.weight = f64::NAN;
    f.push(&bad);
    f.push(&some_record(2));
    assert_eq!(f.queued(), 1);
    f.sync().unwrap();
    let (_, recs, _) = records_of(&std::fs::read(&path).unwrap());
    assert_eq!(recs, [stored(&some_record(2))]);
}

#[test]
fn batches_are_written_without_sync() {
    let path = scratch("batch.amb");
    let (mut f, _) = AmbientFile::open(path.to_str().unwrap(), &options(), "").unwrap();
    for k in 0..FLUSH_RECORDS + 3 {
        f.push(&some_record(k));
    }
    assert_eq!(f.queued(), 3);
    let (_, recs, _) = records_of(&std::fs::read(&path).unwrap());
    assert_eq!(recs.len(), FLUSH_RECORDS);
}

fn copy_of(name: &str, to: &str) -> PathBuf {
    let p = scratch(to);
    std::fs::write(&p, read(name)).unwrap();
    p
}

#[test]
fn damaged_files_keep_their_valid_records() {
    let orig = read("room.amb");
    let (h, all, _) = records_of(&orig);
    let start = h.data_start;
    // A killed writer: an incomplete last record is ignored and our first
    // record takes its place, so the file stays aligned.
    let p = copy_of("room.amb", "partial.amb");
    let cut = start + 10 * 67 + 30;
    std::fs::write(&p, &orig[..cut]).unwrap();
    let (mut f, loaded) = AmbientFile::open(p.to_str().unwrap(), &options(), "").unwrap();
    assert_eq!(loaded, all[..10]);
    f.push(&some_record(1));
    drop(f);
    let bytes = std::fs::read(&p).unwrap();
    assert_eq!(bytes[..start + 10 * 67], orig[..start + 10 * 67]);
    let (_, recs, tail) = records_of(&bytes);
    assert_eq!((recs.len(), tail), (11, Tail::Clean));
    // A bad record in the middle: the records before it load; nothing in
    // the file is changed, ours go after the end.
    let mut damaged = orig.clone();
    let bad = start + 20 * 67 + 1; // weight of record 20
    damaged[bad] = 0xff;
    std::fs::write(&p, &damaged).unwrap();
    let (mut f, loaded) = AmbientFile::open(p.to_str().unwrap(), &options(), "").unwrap();
    assert_eq!(loaded, all[..20]);
    f.push(&some_record(2));
    assert_eq!(f.sync().unwrap(), []);
    drop(f);
    let bytes = std::fs::read(&p).unwrap();
    assert_eq!(bytes[..damaged.len()], damaged[..]);
    assert_eq!(bytes.len(), damaged.len() + 67);
    // A file that is not an ambient file is refused, untouched.
    std::fs::write(&p, b"#?RADIANCE\nFORMAT=ascii\n\nhello").unwrap();
    let err = AmbientFile::open(p.to_str().unwrap(), &options(), "").err().map(|e| e.message);
    assert_eq!(err.as_deref(), Some("bad/incompatible ambient file"));
    assert_eq!(std::fs::read(&p).unwrap(), b"#?RADIANCE\nFORMAT=ascii\n\nhello");
}

#[test]
fn five_x_files_are_read_and_appended_in_their_layout() {
    let orig = read("tv.amb");
    let (h, recs, _) = records_of(&orig);
    // Make the 559 form: move the colour bytes, change the magic, drop NCOMP.
    let text = String::from_utf8_lossy(&orig[..h.data_start - 2]).replace("NCOMP=3\n", "");
    let mut v5 = text.into_bytes();
    v5.extend_from_slice(&[0x02, 0x2f]);
    let r = &orig[h.data_start..];
    v5.extend_from_slice(&r[..29]);
    v5.extend_from_slice(&r[63..67]);
    v5.extend_from_slice(&r[29..63]);
    let p = scratch("v5.amb");
    std::fs::write(&p, &v5).unwrap();
    let (mut f, loaded) = AmbientFile::open(p.to_str().unwrap(), &options(), "").unwrap();
    assert_eq!(loaded, recs);
    assert_eq!(f.header().layout, Layout::V5);
    f.push(&recs[0]);
    drop(f);
    let bytes = std::fs::read(&p).unwrap();
    assert_eq!(bytes[v5.len()..], v5[v5.len() - 67..]);
}

#[test]
fn records_from_other_handles_are_picked_up_at_sync() {
    let p = scratch("shared.amb");
    let p = p.to_str().unwrap();
    let (mut a, _) = AmbientFile::open(p, &options(), "").unwrap();
    let (mut b, _) = AmbientFile::open(p, &options(), "").unwrap();
    a.push(&some_record(1));
    a.push(&some_record(2));
    assert_eq!(a.sync().unwrap(), []);
    b.push(&some_record(3));
    assert_eq!(b.sync().unwrap(), [stored(&some_record(1)), stored(&some_record(2))]);
    assert_eq!(a.sync().unwrap(), [stored(&some_record(3))]);
    assert_eq!(a.sync().unwrap(), []);
}

/// Helper run in child processes by `concurrent_processes_append_whole_records`.
#[test]
#[ignore]
fn child_appender() {
    let Ok(path) = std::env::var("AMBIENT_CHILD_FILE") else {
        return;
    };
    let id: usize = std::env::var("AMBIENT_CHILD_ID").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    let (mut f, _) = AmbientFile::open(&path, &options(), "").unwrap();
    let mut seen = 0;
    for k in 0..600 {
        f.push(&some_record(id * 1000 + k));
        if k % 37 == 0 {
            seen += f.sync().unwrap().len();
        }
    }
    seen += f.sync().unwrap().len();
    println!("seen {seen}");
}

#[test]
fn concurrent_processes_append_whole_records() {
    let p = scratch("concurrent.amb");
    let exe = std::env::current_exe().unwrap();
    let children: Vec<_> = (1..=3)
        .map(|id| {
            Command::new(&exe)
                .args(["--exact", "child_appender", "--ignored", "--nocapture", "--test-threads=1"])
                .env("AMBIENT_CHILD_FILE", &p)
                .env("AMBIENT_CHILD_ID", id.to_string())
                .stdout(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    // Threads in this process append at the same time.
    let threads: Vec<_> = (4..=5)
        .map(|id| {
            let p = p.clone();
            std::thread::spawn(move || {
                let (mut f, _) = AmbientFile::open(p.to_str().unwrap(), &options(), "").unwrap();
                for k in 0..400 {
                    f.push(&some_record(id * 1000 + k));
                    if k % 53 == 0 {
                        f.sync().unwrap();
                    }
                }
                f.sync().unwrap();
            })
        })
        .collect();
    for t in threads {
        t.join().unwrap();
    }
    for c in children {
        let out = c.wait_with_output().unwrap();
        assert!(out.status.success());
    }
    let bytes = std::fs::read(&p).unwrap();
    let (_, recs, tail) = records_of(&bytes);
    assert_eq!(tail, Tail::Clean);
    assert_eq!(recs.len(), 3 * 600 + 2 * 400);
    let mut want: Vec<usize> = (1..=3).flat_map(|id| (0..600).map(move |k| id * 1000 + k)).collect();
    want.extend((4..=5).flat_map(|id| (0..400).map(move |k| id * 1000 + k)));
    let mut got: Vec<u32> = recs.iter().map(|r| r.corral).collect();
    let mut want: Vec<u32> = want.iter().map(|&k| stored(&some_record(k)).corral).collect();
    got.sort_unstable();
    want.sort_unstable();
    assert_eq!(got, want);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Changing one byte and cutting the file never panics; every record
    /// before the damage loads unchanged; opening never alters the file.
    #[test]
    fn damage_keeps_the_valid_prefix(cut in 0usize..23_000, at in 0usize..23_000, byte: u8) {
        let orig = read("room.amb");
        let (h, all, _) = records_of(&orig);
        let mut bytes = orig.clone();
        let at = at % bytes.len();
        let changed = bytes[at] != byte;
        bytes[at] = byte;
        bytes.truncate(cut.min(bytes.len()));
        let Ok(h2) = parse_header(&bytes) else { return Ok(()) };
        let (recs, _) = decode_records(&bytes[h2.data_start..], &h2);
        if h2.data_start == h.data_start {
            let whole = (bytes.len() - h.data_start) / 67;
            let n = if changed && at >= h.data_start { whole.min((at - h.data_start) / 67) } else { whole };
            prop_assert!(recs.len() >= n);
            prop_assert_eq!(&recs[..n], &all[..n]);
        }
        let p = scratch("prop.amb");
        std::fs::write(&p, &bytes).unwrap();
        let (f, loaded) = AmbientFile::open(p.to_str().unwrap(), &options(), "").unwrap();
        drop(f);
        prop_assert_eq!(loaded, recs);
        prop_assert_eq!(std::fs::read(&p).unwrap(), bytes);
    }
}

#[test]
fn real_lookamb_reads_our_files() {
    let Some(bin) = oracle() else { return };
    let p = scratch("ours-for-real.amb");
    let (mut f, _) = AmbientFile::open(p.to_str().unwrap(), &options(), "x.oct").unwrap();
    let (_, recs, _) = records_of(&read("room.amb"));
    for r in &recs {
        f.push(r);
    }
    for k in 0..50 {
        f.push(&some_record(k));
    }
    drop(f);
    let ps = p.to_str().unwrap();
    for args in [vec![ps], vec!["-d", ps], vec!["-h", "-d", ps]] {
        let (real, err, code) = lookamb_at(&bin.join("lookamb"), &args, None);
        assert_eq!((code, err.as_str()), (0, ""));
        let (ours, _, _) = lookamb(&args, None);
        assert!(real == ours, "lookamb {args:?}: ours and real differ");
        if args.len() == 3 {
            assert_eq!(String::from_utf8_lossy(&real).lines().count(), recs.len() + 50);
        }
    }
    // Real lookamb -r on our text gives the bytes our -r gives.
    let (text, _, _) = lookamb(&["-h", "-d", ps], None);
    let (real, _, _) = lookamb_at(&bin.join("lookamb"), &["-r", "-d", "-h"], Some(&text));
    let (ours, _, _) = lookamb(&["-r", "-d", "-h"], Some(&text));
    assert!(real == ours);
}

#[test]
fn real_rtrace_shares_a_file_with_us() {
    let Some(bin) = oracle() else { return };
    let dir = scratch("rt").parent().unwrap().to_path_buf();
    let oct = dir.join("tvroom.oct");
    let out = Command::new(bin.join("oconv")).arg(data("tvroom.rad")).output().unwrap();
    std::fs::write(&oct, out.stdout).unwrap();
    let amb = scratch("rt.amb");
    let rt = |rays: &str| {
        use std::io::Write;
        let mut c = Command::new(bin.join("rtrace"))
            .args(["-u-", "-h", "-I", "-ab", "1", "-aa", "0.2", "-ad", "32", "-as", "0", "-ar", "16", "-af"])
            .arg(&amb)
            .arg(&oct)
            .env("RAYPATH", format!(".:{}", bin.parent().unwrap().join("lib").display()))
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        c.stdin.take().unwrap().write_all(rays.as_bytes()).unwrap();
        let o = c.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    // We create the file; real rtrace loads it and appends.
    let ps = amb.to_str().unwrap();
    let (mut f, _) = AmbientFile::open(ps, &options(), "tvroom.oct").unwrap();
    f.push(&some_record(1));
    assert_eq!(f.sync().unwrap(), []);
    let err = rt("1 1 0.001 0 0 1\n3 1 0.001 0 0 1\n");
    assert_eq!(err, "");
    let fresh = f.sync().unwrap();
    assert!(!fresh.is_empty(), "records real rtrace appended are picked up");
    f.push(&some_record(2));
    drop(f);
    let bytes = std::fs::read(&amb).unwrap();
    let (_, recs, tail) = records_of(&bytes);
    assert_eq!(tail, Tail::Clean);
    assert_eq!(recs.len(), 2 + fresh.len());
    assert_eq!(recs[0], stored(&some_record(1)));
    assert_eq!(recs[1..1 + fresh.len()], fresh[..]);
    // Real rtrace loads all of it again without complaint.
    assert_eq!(rt("1 2 0.001 0 0 1\n"), "");
}
