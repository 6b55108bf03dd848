//! Radiance pictures against real Radiance's: our reader gives real
//! pvalue's values for real rpict/pflip/protate/ra_xyze output, our writer
//! reproduces real rpict's scanline bytes, and (when the oracle is
//! installed) real pvalue and getinfo read what we write.

use std::path::{Path, PathBuf};
use std::process::Command;

use radiance::io::picture::{read_picture_file, rgbe_decode, write_scanline, Picture, Resolution};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/picture").join(name)
}

fn picture(name: &str) -> Picture {
    read_picture_file(data(name).to_str().unwrap()).unwrap()
}

/// pvalue's lines: optional `x y` (true coordinates, y up) then three values.
fn pvalue_lines(name: &str) -> Vec<Vec<f64>> {
    std::fs::read_to_string(data(name))
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    // pvalue prints four significant digits.
    (a - b).abs() <= 6e-4 * a.abs().max(b.abs()) + 1e-30
}

/// Every value of a picture equals pvalue's, in pvalue's order.
fn check_against_pvalue(pic: &Picture, lines: &[Vec<f64>], with_positions: bool) {
    assert_eq!(lines.len(), pic.width * pic.height);
    for (k, l) in lines.iter().enumerate() {
        let (x, y, vals) = if with_positions {
            (l[0] as usize, pic.height - 1 - l[1] as usize, &l[2..])
        } else {
            (k % pic.width, k / pic.width, &l[..])
        };
        let v = pic.value(x, y);
        for i in 0..3 {
            assert!(close(v[i] as f64, vals[i]), "pixel {x},{y}: ours {v:?}, pvalue {vals:?}");
        }
    }
}

#[test]
fn reads_real_rpict_pictures_as_pvalue_does() {
    for t in ["v", "l", "c", "h", "a", "s"] {
        let pic = picture(&format!("view_{t}.hdr"));
        assert_eq!(pic.resolution, Resolution::standard(pic.width, pic.height));
        check_against_pvalue(&pic, &pvalue_lines(&format!("view_{t}.pvalue")), false);
    }
    // 11 pixels wide: flat scanlines.
    check_against_pvalue(&picture("flat.hdr"), &pvalue_lines("flat.pvalue"), false);
}

#[test]
fn reads_every_orientation_and_xyze() {
    let v = picture("view_v.hdr");
    let h = picture("flip_h.hdr");
    assert!(h.resolution.x_decreasing && h.resolution.y_major);
    check_against_pvalue(&h, &pvalue_lines("flip_h.pvalue"), true);
    let r = picture("rot.hdr");
    assert!(!r.resolution.y_major);
    check_against_pvalue(&r, &pvalue_lines("rot.pvalue"), true);
    let fv = picture("flip_v.hdr");
    assert!(!fv.resolution.y_decreasing);
    check_against_pvalue(&fv, &pvalue_lines("flip_v.pvalue"), true);
    // pflip and protate re-store the scanlines (mirrored, bottom-up, as
    // columns) and label the order so: in true coordinates, as pvalue
    // reads them, every one is the original picture.
    assert_eq!((r.width, r.height), (v.width, v.height));
    for p in [&h, &fv, &r] {
        assert_eq!(p.pixels, v.pixels);
    }
    let xyz = picture("xyz.hdr");
    assert!(xyz.info.is_xyz());
    assert!((xyz.info.exposure - 5.5866e-3).abs() < 1e-9);
    check_against_pvalue(&xyz, &pvalue_lines("xyz.pvalue"), true);
}

/// The data after the resolution line of a picture file.
fn data_section(name: &str) -> Vec<u8> {
    let bytes = std::fs::read(data(name)).unwrap();
    let end = bytes.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    let res_end = end + bytes[end..].iter().position(|&b| b == b'\n').unwrap() + 1;
    bytes[res_end..].to_vec()
}

#[test]
fn writer_reproduces_real_scanline_bytes() {
    for name in ["view_v.hdr", "view_l.hdr", "view_c.hdr", "view_h.hdr", "view_a.hdr", "view_s.hdr", "adaptive_v.hdr", "flat.hdr", "flip_h.hdr"] {
        let pic = picture(name);
        let mut ours = Vec::new();
        let res = pic.resolution;
        let mut scan = vec![[0u8; 4]; res.scan_length()];
        for s in 0..res.scan_count() {
            for (k, p) in scan.iter_mut().enumerate() {
                let (x, y) = res.image_position(s, k);
                *p = pic.pixels[y * pic.width + x];
            }
            write_scanline(&mut ours, &scan);
        }
        assert_eq!(ours, data_section(name), "{name}");
    }
}

fn oracle_bin() -> Option<PathBuf> {
    let dir = std::env::var_os("RADIANCE_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/root/.cache/radiance-oracle/1.3.1/pyradiance/bin"));
    if dir.join("pvalue").exists() {
        Some(dir)
    } else {
        eprintln!("notice: real Radiance not installed; skipping the live picture round trip");
        None
    }
}

#[test]
fn real_pvalue_and_getinfo_read_our_pictures() {
    let Some(bin) = oracle_bin() else { return };
    let tmp = std::env::temp_dir().join(format!("radiance-picture-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    // Write a picture from values (odd widths and runs) with our writer.
    let (w, h) = (37usize, 5usize);
    let mut file = b"#?RADIANCE\nours\nFORMAT=32-bit_rle_rgbe\n\n".to_vec();
    file.extend_from_slice(Resolution::standard(w, h).line().as_bytes());
    file.push(b'\n');
    let mut expect = Vec::new();
    for y in 0..h {
        let row: Vec<[u8; 4]> = (0..w)
            .map(|x| {
                let c = if x < 10 { [0.5, 0.25, 0.125] } else { [x as f64 * 0.37, y as f64 + 0.01, 1e-3 * (x * y) as f64] };
                radiance::io::picture::rgbe(c)
            })
            .collect();
        expect.extend(row.iter().map(|&p| rgbe_decode(p)));
        write_scanline(&mut file, &row);
    }
    let path = tmp.join("ours.hdr");
    std::fs::write(&path, &file).unwrap();
    let out = Command::new(bin.join("pvalue")).args(["-h", "-H", "-d", "-o"]).arg(&path).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let got: Vec<Vec<f64>> = text.lines().map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(got.len(), w * h);
    for (g, e) in got.iter().zip(&expect) {
        for i in 0..3 {
            assert!(close(g[i], e[i] as f64), "{g:?} vs {e:?}");
        }
    }
    let out = Command::new(bin.join("getinfo")).arg("-d").arg(&path).output().unwrap();
    assert_eq!(String::from_utf8_lossy(&out.stdout), format!("{}: -Y        5 +X       37\n", path.display()));
    // And we read back what real pvalue writes from ascii values.
    let ascii: String = expect.iter().map(|c| format!("{} {} {}\n", c[0], c[1], c[2])).collect();
    let mut child = Command::new(bin.join("pvalue"))
        .args(["-r", "-h", "-H", "-d", "-y", "5", "+x", "37"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child.stdin.take().unwrap().write_all(ascii.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    let back = radiance::io::picture::read_picture(&mut &out.stdout[..]).unwrap();
    for (k, e) in expect.iter().enumerate() {
        assert_eq!(back.stored(k % w, k / w), *e);
    }
    std::fs::remove_dir_all(&tmp).ok();
}
