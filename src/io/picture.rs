//! Radiance pictures (`rtrace-rpict-cli.md` §6): RGBE pixels, the
//! resolution line, run-length encoded scanlines, and a reader for every
//! variant real Radiance writes or reads (flat, old- and new-style runs,
//! all eight orientations, RGBE and XYZE, EXPOSURE and PIXASPECT).

use std::io::{BufRead, Read};

use crate::io::header::{read_header, Header};
use crate::{Error, Result};

/// `FORMAT=` of RGB pictures.
pub const RGBE_FORMAT: &str = "32-bit_rle_rgbe";
/// `FORMAT=` of CIE XYZ pictures.
pub const XYZE_FORMAT: &str = "32-bit_rle_xyze";

/// Scanlines this long or longer are run-length encoded by writers (6.0a).
const MIN_ENCODED: usize = 17;
/// ... and no longer than this.
const MAX_ENCODED: usize = 0x7fff;
/// Shortest run a writer codes as a run.
const MIN_RUN: usize = 4;
/// Longest run in one packet.
const MAX_RUN: usize = 127;

/// `frexp`: m = f·2^e with f in [½, 1), for finite m > 0.
fn frexp(m: f64) -> (f64, i32) {
    let mut e = 0;
    let mut f = m;
    if f < f64::MIN_POSITIVE {
        f *= 2f64.powi(64);
        e -= 64;
    }
    let bits = f.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32 - 1022;
    let f = f64::from_bits((bits & !(0x7ffu64 << 52)) | (1022u64 << 52));
    (f, e + exp)
}

/// Radiance's RGBE encoding of one colour (§6.3): shared exponent of the
/// largest channel, mantissas truncated, negatives and tiny values to 0.
pub fn rgbe(c: [f64; 3]) -> [u8; 4] {
    let m = c[0].max(c[1]).max(c[2]);
    if !m.is_finite() || m <= 1e-32 {
        return [0; 4];
    }
    let (_, e) = frexp(m);
    // Radiance scales by f·256/m with m = f·2^e: exactly 2^(8−e).
    let s = f64::from_bits(((1023 + 8 - e) as u64) << 52);
    let byte = |v: f64| if v > 0.0 { (v * s) as u8 } else { 0 };
    [byte(c[0]), byte(c[1]), byte(c[2]), (e + 128) as u8]
}

/// A colour as Radiance stores it in memory (single precision), encoded.
///
/// The same bytes as [`rgbe`] of the widened values, computed in single
/// precision: any m > 1e-32 is a normal float, so its exponent is in its
/// bits, and the scale 2^(8−e) (2^7 … 2^113) multiplies exactly.
pub fn rgbe_f32(c: [f32; 3]) -> [u8; 4] {
    let m = c[0].max(c[1]).max(c[2]);
    if !m.is_finite() || m as f64 <= 1e-32 {
        return [0; 4];
    }
    let e = ((m.to_bits() >> 23) & 0xff) as i32 - 126;
    let s = f32::from_bits(((127 + 8 - e) as u32) << 23);
    let byte = |v: f32| if v > 0.0 { (v * s) as u8 } else { 0 };
    [byte(c[0]), byte(c[1]), byte(c[2]), (e + 128) as u8]
}

/// Decode one RGBE (or XYZE) pixel: (byte + ½)·2^(E−136), or black.
pub fn rgbe_decode(p: [u8; 4]) -> [f32; 3] {
    if p[3] == 0 {
        return [0.0; 3];
    }
    let f = 2f64.powi(p[3] as i32 - 136);
    [
        ((p[0] as f64 + 0.5) * f) as f32,
        ((p[1] as f64 + 0.5) * f) as f32,
        ((p[2] as f64 + 0.5) * f) as f32,
    ]
}

/// Append one scanline of encoded pixels as 6.0a writers do (§6.4):
/// new-style run-length planes for 17…32767 pixels, flat otherwise.
pub fn write_scanline(out: &mut Vec<u8>, pixels: &[[u8; 4]]) {
    let w = pixels.len();
    if !(MIN_ENCODED..=MAX_ENCODED).contains(&w) {
        for p in pixels {
            out.extend_from_slice(p);
        }
        return;
    }
    let mut planes = vec![0u8; 4 * w];
    for (x, p) in pixels.iter().enumerate() {
        for (i, &b) in p.iter().enumerate() {
            planes[i * w + x] = b;
        }
    }
    write_planes(out, &planes);
}

/// Append a scanline of `f32` colours as RGBE ([`rgbe_f32`]), encoded as
/// [`write_scanline`] encodes it, without the intermediate pixels.
pub fn write_scanline_f32<'c>(out: &mut Vec<u8>, colours: impl ExactSizeIterator<Item = &'c [f32; 3]>) {
    let w = colours.len();
    if !(MIN_ENCODED..=MAX_ENCODED).contains(&w) {
        for c in colours {
            out.extend_from_slice(&rgbe_f32(*c));
        }
        return;
    }
    let mut planes = vec![0u8; 4 * w];
    let (r, rest) = planes.split_at_mut(w);
    let (g, rest) = rest.split_at_mut(w);
    let (b, e) = rest.split_at_mut(w);
    for (x, c) in colours.enumerate() {
        [r[x], g[x], b[x], e[x]] = rgbe_f32(*c);
    }
    write_planes(out, &planes);
}

/// The new-style scanline of `planes` (the four byte planes, one after
/// another, of a scanline of 17…32767 pixels).
fn write_planes(out: &mut Vec<u8>, planes: &[u8]) {
    let w = planes.len() / 4;
    out.extend_from_slice(&[2, 2, (w >> 8) as u8, (w & 255) as u8]);
    for plane in planes.chunks_exact(w) {
        encode_plane(out, plane);
    }
}

/// The length of the run of equal bytes at `k`, at most [`MAX_RUN`].
fn run_at(plane: &[u8], k: usize) -> usize {
    let end = plane.len().min(k + MAX_RUN);
    let mut n = k + 1;
    while n < end && plane[n] == plane[k] {
        n += 1;
    }
    n - k
}

/// The first position at or after `from` where [`MIN_RUN`] equal bytes
/// start, or the plane's length. From a packet boundary this is where
/// Radiance's writer, stepping over the shorter runs, finds its next run.
fn next_run(plane: &[u8], from: usize) -> usize {
    let mut p = from;
    // Sixteen positions at a time: bit k of `eq` is plane[p + k] = plane[p + k + 1].
    while let Some(a) = plane.get(p..).and_then(|s| s.first_chunk::<19>()) {
        let mut eq = 0u32;
        for k in 0..18 {
            eq |= u32::from(a[k] == a[k + 1]) << k;
        }
        let starts = eq & eq >> 1 & eq >> 2 & 0xffff;
        if starts != 0 {
            return p + starts.trailing_zeros() as usize;
        }
        p += 16;
    }
    while let Some(a) = plane.get(p..).and_then(|s| s.first_chunk::<4>()) {
        if a[0] == a[1] && a[1] == a[2] && a[2] == a[3] {
            return p;
        }
        p += 1;
    }
    plane.len()
}

/// One byte plane: literal packets (count ≤ 128) between runs
/// (128 + count, count ≥ 4), and 2- or 3-byte uniform gaps as short runs.
fn encode_plane(out: &mut Vec<u8>, plane: &[u8]) {
    let w = plane.len();
    let mut j = 0;
    while j < w {
        let start = next_run(plane, j);
        let len = if start < w { run_at(plane, start) } else { 0 };
        let gap = start - j;
        if (2..MIN_RUN).contains(&gap) && plane[j..start].iter().all(|&b| b == plane[j]) {
            out.push(128 + gap as u8);
            out.push(plane[j]);
            j = start;
        }
        while j < start {
            let n = (start - j).min(128);
            out.push(n as u8);
            out.extend_from_slice(&plane[j..j + n]);
            j += n;
        }
        if len >= MIN_RUN {
            out.push(128 + len as u8);
            out.push(plane[start]);
            j = start + len;
        }
    }
}

/// Read one scanline of `w` encoded pixels in any of the three encodings.
pub fn read_scanline(r: &mut impl Read, out: &mut [[u8; 4]]) -> Result<()> {
    let w = out.len();
    if w == 0 {
        return Ok(());
    }
    let mut first = [0u8; 4];
    read_exact(r, &mut first)?;
    if first[0] == 2 && first[1] == 2 && first[2] < 128 {
        if (first[2] as usize) << 8 | first[3] as usize != w {
            return Err(Error::user("scanline length mismatch"));
        }
        for i in 0..4 {
            let mut k = 0;
            while k < w {
                let mut code = [0u8; 1];
                read_exact(r, &mut code)?;
                let c = code[0] as usize;
                if c > 128 {
                    let n = c - 128;
                    if k + n > w {
                        return Err(Error::user("overrun in run-length encoded scanline"));
                    }
                    let mut b = [0u8; 1];
                    read_exact(r, &mut b)?;
                    for p in &mut out[k..k + n] {
                        p[i] = b[0];
                    }
                    k += n;
                } else {
                    if k + c > w {
                        return Err(Error::user("overrun in run-length encoded scanline"));
                    }
                    let mut buf = [0u8; 128];
                    read_exact(r, &mut buf[..c])?;
                    for (p, &b) in out[k..k + c].iter_mut().zip(&buf[..c]) {
                        p[i] = b;
                    }
                    k += c;
                }
            }
        }
        return Ok(());
    }
    // Flat, with old-style repeat markers `01 01 01 n` (the first pixel is
    // always a colour; a repeat running past the end is cut short).
    out[0] = first;
    let mut k = 1;
    let mut shift = 0u32;
    let mut pixel = [0u8; 4];
    while k < w {
        read_exact(r, &mut pixel)?;
        if pixel[0] == 1 && pixel[1] == 1 && pixel[2] == 1 {
            let n = (pixel[3] as usize).checked_shl(shift).unwrap_or(usize::MAX).min(w - k);
            let prev = out[k - 1];
            out[k..k + n].fill(prev);
            k += n;
            shift += 8;
        } else {
            out[k] = pixel;
            k += 1;
            shift = 0;
        }
    }
    Ok(())
}

fn read_exact(r: &mut impl Read, buf: &mut [u8]) -> Result<()> {
    r.read_exact(buf).map_err(|e| match e.kind() {
        std::io::ErrorKind::UnexpectedEof => Error::user("unexpected EOF in picture"),
        _ => Error::io("read error in picture", &e),
    })
}

/// The resolution line (§6.2): which axis is major and which way each runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Resolution {
    /// Pixels across and scanlines... in image terms: x (width) and y (height).
    pub xr: usize,
    pub yr: usize,
    /// y changes from scanline to scanline (the usual case).
    pub y_major: bool,
    /// x decreases through the file.
    pub x_decreasing: bool,
    /// y decreases through the file (`-Y`, top first: the usual case).
    pub y_decreasing: bool,
}

impl Resolution {
    /// The standard orientation, `-Y h +X w`.
    pub fn standard(width: usize, height: usize) -> Resolution {
        Resolution { xr: width, yr: height, y_major: true, x_decreasing: false, y_decreasing: true }
    }

    /// Pixels per scanline.
    pub fn scan_length(&self) -> usize {
        if self.y_major { self.xr } else { self.yr }
    }

    /// Scanlines in the file.
    pub fn scan_count(&self) -> usize {
        if self.y_major { self.yr } else { self.xr }
    }

    /// The line as 6.0a writes it (numbers in 8 columns), without LF.
    pub fn line(&self) -> String {
        let sign = |dec: bool| if dec { '-' } else { '+' };
        if self.y_major {
            format!("{}Y {:8} {}X {:8}", sign(self.y_decreasing), self.yr, sign(self.x_decreasing), self.xr)
        } else {
            format!("{}X {:8} {}Y {:8}", sign(self.x_decreasing), self.xr, sign(self.y_decreasing), self.yr)
        }
    }

    /// Parse `±A n ±B m` with any white space; numbers must be positive.
    pub fn parse(line: &str) -> Option<Resolution> {
        let w: Vec<&str> = line.split_ascii_whitespace().collect();
        if w.len() != 4 {
            return None;
        }
        let axis = |s: &str| -> Option<(bool, char)> {
            let b = s.as_bytes();
            if b.len() != 2 {
                return None;
            }
            let dec = match b[0] {
                b'-' => true,
                b'+' => false,
                _ => return None,
            };
            match b[1] {
                b'X' | b'Y' => Some((dec, b[1] as char)),
                _ => None,
            }
        };
        let (d1, a1) = axis(w[0])?;
        let (d2, a2) = axis(w[2])?;
        if a1 == a2 {
            return None;
        }
        let n1: usize = w[1].parse().ok().filter(|&n| n > 0)?;
        let n2: usize = w[3].parse().ok().filter(|&n| n > 0)?;
        Some(if a1 == 'Y' {
            Resolution { xr: n2, yr: n1, y_major: true, x_decreasing: d2, y_decreasing: d1 }
        } else {
            Resolution { xr: n1, yr: n2, y_major: false, x_decreasing: d1, y_decreasing: d2 }
        })
    }

    /// Image position (column from the left, row from the top) of the
    /// `k`-th pixel of scanline `s` in the file.
    pub fn image_position(&self, s: usize, k: usize) -> (usize, usize) {
        let (x, y) = if self.y_major { (k, s) } else { (s, k) };
        let x = if self.x_decreasing { self.xr - 1 - x } else { x };
        // Rows counted from the top: y decreasing means the first scanline is the top.
        let y = if self.y_decreasing { y } else { self.yr - 1 - y };
        (x, y)
    }
}

/// Read a resolution line (up to LF) from a stream.
pub fn read_resolution(r: &mut impl BufRead) -> Result<Option<(Resolution, String)>> {
    let mut line = Vec::new();
    r.read_until(b'\n', &mut line).map_err(|e| Error::io("read error in picture", &e))?;
    let text = String::from_utf8_lossy(&line).into_owned();
    Ok(Resolution::parse(&text).map(|res| (res, text)))
}

/// What a picture's header says beyond its lines.
#[derive(Clone, Debug, PartialEq)]
pub struct PictureInfo {
    /// Every header line except FORMAT, in order.
    pub lines: Vec<String>,
    pub format: Option<String>,
    /// Product of every `EXPOSURE=` (1 without).
    pub exposure: f64,
    /// Product of every `PIXASPECT=` (1 without).
    pub pixaspect: f64,
    /// The `VIEW=` lines' text after `VIEW=`, in order (apply cumulatively).
    pub views: Vec<String>,
    /// The last `PRIMARIES=` line's eight numbers.
    pub primaries: Option<[f64; 8]>,
}

/// The `FORMAT=` glob readers accept, `32-bit_rle_???e`.
pub fn is_picture_format(f: &str) -> bool {
    let b = f.as_bytes();
    b.len() == 15 && f.starts_with("32-bit_rle_") && b[14] == b'e'
}

impl PictureInfo {
    pub fn from_header(h: Header) -> PictureInfo {
        let number = |s: &str| s.split_ascii_whitespace().next().and_then(|w| w.parse::<f64>().ok());
        let mut info = PictureInfo {
            lines: Vec::new(),
            format: h.format,
            exposure: 1.0,
            pixaspect: 1.0,
            views: Vec::new(),
            primaries: None,
        };
        for line in h.lines {
            if let Some(v) = line.strip_prefix("EXPOSURE=").and_then(number) {
                info.exposure *= v;
            } else if let Some(v) = line.strip_prefix("PIXASPECT=").and_then(number) {
                info.pixaspect *= v;
            } else if let Some(v) = line.strip_prefix("VIEW=") {
                info.views.push(v.to_string());
            } else if let Some(v) = line.strip_prefix("PRIMARIES=") {
                let p: Vec<f64> = v.split_ascii_whitespace().filter_map(|w| w.parse().ok()).collect();
                if let Ok(p) = <[f64; 8]>::try_from(p) {
                    info.primaries = Some(p);
                }
            }
            info.lines.push(line);
        }
        info
    }

    pub fn is_xyz(&self) -> bool {
        self.format.as_deref() == Some(XYZE_FORMAT)
    }
}

/// A whole picture in memory, in image order: rows from the top, pixels
/// from the left, values as stored (multiply by 1/exposure for radiance).
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    pub info: PictureInfo,
    pub resolution: Resolution,
    pub width: usize,
    pub height: usize,
    /// The stored RGBE/XYZE bytes, `width × height`, row-major from the top.
    pub pixels: Vec<[u8; 4]>,
}

impl Picture {
    /// The stored colour of pixel (x from the left, y from the top).
    pub fn stored(&self, x: usize, y: usize) -> [f32; 3] {
        rgbe_decode(self.pixels[y * self.width + x])
    }

    /// The value the renderer computed: stored / exposure.
    pub fn value(&self, x: usize, y: usize) -> [f32; 3] {
        let c = self.stored(x, y);
        let e = self.info.exposure;
        if e > 0.0 && e != 1.0 {
            c.map(|v| (v as f64 / e) as f32)
        } else {
            c
        }
    }
}

/// Read a picture's header, checking its format.
pub fn read_picture_info(r: &mut impl BufRead) -> Result<PictureInfo> {
    let header = read_header(r)
        .map_err(|e| Error::io("read error in picture", &e))?
        .ok_or_else(|| Error::user("bad picture header"))?;
    let info = PictureInfo::from_header(header);
    if let Some(f) = &info.format {
        if !is_picture_format(f) {
            return Err(Error::user(format!("unsupported picture format \"{f}\"")));
        }
    }
    Ok(info)
}

/// Read a complete picture in any orientation and scanline encoding.
pub fn read_picture(r: &mut impl BufRead) -> Result<Picture> {
    let info = read_picture_info(r)?;
    let (resolution, _) = read_resolution(r)?.ok_or_else(|| Error::user("bad picture resolution"))?;
    let (width, height) = (resolution.xr, resolution.yr);
    let mut pixels = vec![[0u8; 4]; width * height];
    let mut scan = vec![[0u8; 4]; resolution.scan_length()];
    for s in 0..resolution.scan_count() {
        read_scanline(r, &mut scan)?;
        for (k, &p) in scan.iter().enumerate() {
            let (x, y) = resolution.image_position(s, k);
            pixels[y * width + x] = p;
        }
    }
    Ok(Picture { info, resolution, width, height, pixels })
}

/// Read a picture file by name.
pub fn read_picture_file(path: &str) -> Result<Picture> {
    let f = std::fs::File::open(path).map_err(|e| Error::io(&format!("cannot open picture \"{path}\""), &e))?;
    read_picture(&mut std::io::BufReader::new(f)).map_err(|e| e.context(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Radiance's writer's search for the next run, run by run.
    fn next_run_stepping(plane: &[u8], from: usize) -> usize {
        let mut start = from;
        while start < plane.len() {
            let len = run_at(plane, start);
            if len >= MIN_RUN {
                return start;
            }
            start += len;
        }
        plane.len()
    }

    #[test]
    fn the_run_search_finds_what_stepping_over_runs_finds() {
        let mut k = 7u64;
        for n in 0..3000 {
            let w = 1 + n % 300;
            // Few symbols, runs of every length, long uniform stretches.
            let alphabet = 1 + (n % 5) as u64;
            let mut plane = Vec::with_capacity(w);
            while plane.len() < w {
                k = k.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let run = 1 + (k >> 33) as usize % if n % 7 == 0 { 200 } else { 6 };
                let b = ((k >> 50) % alphabet) as u8;
                plane.extend(std::iter::repeat_n(b, run.min(w - plane.len())));
            }
            // From every packet boundary the encoder can reach: each start.
            let mut j = 0;
            while j < w {
                let want = next_run_stepping(&plane, j);
                assert_eq!(next_run(&plane, j), want, "plane {plane:?} from {j}");
                j = if want < w { want + run_at(&plane, want) } else { w };
            }
        }
    }

    #[test]
    fn scanlines_from_f32_colours_are_the_pixels_scanlines() {
        for w in [1, 16, 17, 100, 1024] {
            let colours: Vec<[f32; 3]> = (0..w).map(|x| [(x / 7) as f32 * 0.1, 0.5, if x % 50 < 20 { 2.0 } else { (x as f32).sin() }]).collect();
            let pixels: Vec<[u8; 4]> = colours.iter().map(|c| rgbe_f32(*c)).collect();
            let (mut a, mut b) = (Vec::new(), Vec::new());
            write_scanline(&mut a, &pixels);
            write_scanline_f32(&mut b, colours.iter());
            assert_eq!(a, b, "width {w}");
        }
    }

    #[test]
    fn rgbe_in_single_precision_is_the_double_encoding() {
        // Exponents from the 1e-32 cut to the largest float, mantissas
        // near powers of two, channels far below the largest, negatives.
        let mut x = 0x14u32 << 23;
        let mut k = 0u64;
        while let Some(m) = Some(f32::from_bits(x)).filter(|m| m.is_finite()) {
            for scale in [1.0f32, 0.999_999_9, 0.5, 1e-3, 1e-12, 1e-30, 0.0, -1.0] {
                k = k.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let r = ((k >> 40) as f32) / (1u64 << 24) as f32;
                let c = [m, m * scale, m * r * scale];
                for c in [c, [c[2], c[0], c[1]], [c[1], c[2], c[0]]] {
                    assert_eq!(rgbe_f32(c), rgbe(c.map(|v| v as f64)), "{c:?}");
                }
            }
            x += 0x1357;
        }
        for c in [[f32::NAN, 1.0, 1.0], [f32::INFINITY, 0.0, 0.0], [1e-32, 0.0, 0.0], [1.0000001e-32, 0.0, 0.0], [f32::MAX; 3]] {
            assert_eq!(rgbe_f32(c), rgbe(c.map(|v| v as f64)), "{c:?}");
        }
    }

    #[test]
    fn rgbe_examples_from_the_spec() {
        assert_eq!(rgbe([0.7f32 as f64, 0.2f32 as f64, 0.1f32 as f64]), [0xb3, 0x33, 0x19, 0x80]);
        assert_eq!(rgbe([100.0; 3]), [0xc8, 0xc8, 0xc8, 0x87]);
        assert_eq!(rgbe([1.0, 0.0, -1.0]), [0x80, 0, 0, 0x81]);
        assert_eq!(rgbe([1e-33; 3]), [0; 4]);
        let back = rgbe_decode([0x80, 0, 0, 0x81]);
        assert_eq!(back, [1.00390625, 0.00390625, 0.00390625]);
        assert_eq!(rgbe_decode([5, 5, 5, 0]), [0.0; 3]);
    }

    #[test]
    fn power_of_two_scale_equals_radiances_division() {
        let mut state = 0x9e3779b97f4a7c15u64;
        for _ in 0..100_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let v = f32::from_bits((state >> 32) as u32 & 0x7fff_ffff) as f64;
            let c = [v, v * 0.37, v * 0.999];
            if !(v.is_finite() && v > 1e-32) {
                continue;
            }
            let (f, e) = frexp(v);
            let s = f * 256.0 / v;
            let slow = [(c[0] * s) as u8, (c[1] * s) as u8, (c[2] * s) as u8, (e + 128) as u8];
            assert_eq!(rgbe(c), slow, "{v:e}");
        }
    }

    #[test]
    fn spec_worked_example_starts_with_a_literal_packet() {
        let px: Vec<[u8; 4]> = (0..17).map(|i| [0x8d + i as u8, 1, 1, 0x80]).collect();
        let mut out = Vec::new();
        write_scanline(&mut out, &px);
        assert_eq!(&out[..5], &[2, 2, 0, 17, 17]);
        assert_eq!(out[5], 0x8d);
        // G, B, E planes are uniform runs of 17.
        assert_eq!(&out[22..], &[128 + 17, 1, 128 + 17, 1, 128 + 17, 0x80]);
    }

    #[test]
    fn short_runs_and_long_literals() {
        // 3 equal bytes then a 5-run: short run 83, then run 85.
        let plane = [7, 7, 7, 9, 9, 9, 9, 9];
        let mut out = Vec::new();
        encode_plane(&mut out, &plane);
        assert_eq!(out, [0x83, 7, 0x85, 9]);
        // 200 distinct-ish bytes: literal packets of 128 and 72.
        let plane: Vec<u8> = (0..200).map(|i| (i % 2) as u8).collect();
        let mut out = Vec::new();
        encode_plane(&mut out, &plane);
        assert_eq!(out[0], 128);
        assert_eq!(out[129], 72);
        assert_eq!(out.len(), 202);
        // 300 equal bytes: runs of 127, 127, 46 — never a 129 count.
        let mut out = Vec::new();
        encode_plane(&mut out, &[4u8; 300]);
        assert_eq!(out, [255, 4, 255, 4, 128 + 46, 4]);
    }

    #[test]
    fn every_encoding_reads_back() {
        let mut state = 12345u32;
        let px: Vec<[u8; 4]> = (0..300)
            .map(|i| {
                state = state.wrapping_mul(1103515245).wrapping_add(12345);
                if i % 50 < 20 { [9, 9, 9, 130] } else { [(state >> 24) as u8, 3, (i / 7) as u8, 129] }
            })
            .collect();
        for w in [1usize, 13, 16, 17, 128, 300] {
            let mut out = Vec::new();
            write_scanline(&mut out, &px[..w]);
            let mut back = vec![[0u8; 4]; w];
            read_scanline(&mut &out[..], &mut back).unwrap();
            assert_eq!(back, &px[..w], "width {w}");
        }
        // Old-style repeats: 01 01 01 01 twice = 1 + 256 repeats.
        let mut data = vec![5, 6, 7, 130];
        data.extend_from_slice(&[1, 1, 1, 1, 1, 1, 1, 1]);
        let mut back = vec![[0u8; 4]; 258];
        read_scanline(&mut &data[..], &mut back).unwrap();
        assert!(back.iter().all(|&p| p == [5, 6, 7, 130]));
        // Truncated data and overrunning new-style packets are errors;
        // an old-style repeat past the end is cut short.
        assert!(read_scanline(&mut &data[..6], &mut back).is_err());
        let mut two = [[0u8; 4]; 2];
        read_scanline(&mut &data[..8], &mut two).unwrap();
        assert_eq!(two, [[5, 6, 7, 130]; 2]);
        assert!(read_scanline(&mut &[2u8, 2, 0, 3, 0x85, 1][..], &mut [[0u8; 4]; 3]).is_err());
    }

    #[test]
    fn resolution_lines() {
        let r = Resolution::standard(13, 8);
        assert_eq!(r.line(), "-Y        8 +X       13");
        assert_eq!(Resolution::parse("-Y 8 +X 13\n"), Some(r));
        let c = Resolution::parse("+X 13 +Y 8").unwrap();
        assert!(!c.y_major);
        assert_eq!((c.scan_length(), c.scan_count()), (8, 13));
        assert_eq!(c.image_position(0, 0), (0, 7));
        assert_eq!(Resolution::parse("-Y 8 -X 13").unwrap().image_position(0, 0), (12, 0));
        assert_eq!(Resolution::parse("-Y 0 +X 13"), None);
        assert_eq!(Resolution::parse("-Y 8 +Y 13"), None);
    }

    #[test]
    fn header_values_multiply() {
        let text = b"#?RADIANCE\nEXPOSURE=2\nEXPOSURE= 1.5\nPIXASPECT=0.5\nVIEW= -vtl\nFORMAT=32-bit_rle_xyze\n\n+Y 1 +X 2\n\x80\x00\x00\x81\x00\x00\x00\x00";
        let p = read_picture(&mut &text[..]).unwrap();
        assert_eq!(p.info.exposure, 3.0);
        assert_eq!(p.info.pixaspect, 0.5);
        assert_eq!(p.info.views, [" -vtl"]);
        assert!(p.info.is_xyz());
        assert_eq!(p.value(0, 0)[0], (1.00390625f64 / 3.0) as f32);
        let bad = b"#?RADIANCE\nFORMAT=ascii\n\n";
        assert!(read_picture(&mut &bad[..]).is_err());
    }
}
