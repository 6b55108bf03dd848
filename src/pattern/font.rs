//! Radiance's polygon fonts (`.fnt` files, Radiance 6 font.c) for the text
//! patterns: reading a font, the three ways of spacing a line of text, and
//! the inside test of one glyph.
//!
//! A font file is white-space separated integers (`#` starts a comment to
//! the end of the line): per glyph its character code (1–255), its number
//! of vertices, then the vertices as `x y` pairs on the 0–255 grid of a
//! character cell, y up. A glyph with no vertices (a space) still takes a
//! cell; a code with no glyph takes no room at all.

use crate::options::args::{atoi, is_int};
use crate::{Error, Result};

/// One glyph: a closed polygon (several outlines joined by seams) and its
/// extent.
#[derive(Clone, Debug, PartialEq)]
pub struct Glyph {
    pub verts: Vec<[u8; 2]>,
    /// Extent as Radiance keeps it: it starts at 128 on every side, so it
    /// always includes the middle of the cell.
    pub left: u8,
    pub right: u8,
    pub bottom: u8,
    pub top: u8,
}

/// A font: up to 255 glyphs and their mean size.
#[derive(Clone, Debug, PartialEq)]
pub struct Font {
    pub glyphs: Vec<Option<Glyph>>,
    /// Mean extent of the glyphs with a non-empty extent (integer division,
    /// as Radiance's `unsigned` sums).
    pub mean_width: i32,
    pub mean_height: i32,
}

/// Longest word `fgetval` reads (its buffer holds 64 bytes with the NUL).
const MAX_WORD: usize = 63;

/// The next word of a font file, `#` comments skipped: None at the end.
fn next_word<'a>(text: &'a [u8], pos: &mut usize) -> Option<&'a [u8]> {
    loop {
        while *pos < text.len() && text[*pos].is_ascii_whitespace() {
            *pos += 1;
        }
        if *pos < text.len() && text[*pos] == b'#' {
            while *pos < text.len() && text[*pos] != b'\n' {
                *pos += 1;
            }
            continue;
        }
        break;
    }
    if *pos >= text.len() {
        return None;
    }
    let start = *pos;
    while *pos < text.len() && !text[*pos].is_ascii_whitespace() && text[*pos] != b'#' {
        *pos += 1;
    }
    Some(&text[start..*pos])
}

/// What reading one integer found (`fgetval(fp, 'i', ...)`).
enum Word {
    End,
    NotInt,
    Int(i32),
}

fn next_int(text: &[u8], pos: &mut usize) -> Word {
    match next_word(text, pos) {
        None => Word::End,
        Some(w) if w.len() > MAX_WORD => Word::NotInt,
        Some(w) => match std::str::from_utf8(w) {
            Ok(s) if is_int(s) => Word::Int(atoi(s)),
            _ => Word::NotInt,
        },
    }
}

impl Font {
    /// Find `name` on RAYPATH and read it (`getfont`).
    pub fn load(name: &str) -> Result<Font> {
        let path = crate::cal::getpath(name, &crate::cal::raypath())
            .ok_or_else(|| Error::system(format!("cannot find font file \"{name}\"")))?;
        let bytes = std::fs::read(&path).map_err(|_| Error::system(format!("cannot open font file \"{path}\"")))?;
        Font::parse(&path, &bytes)
    }

    /// Read a font file's text; `path` names it in messages, which are
    /// Radiance's.
    pub fn parse(path: &str, text: &[u8]) -> Result<Font> {
        let mut glyphs: Vec<Option<Glyph>> = vec![None; 256];
        let (mut wsum, mut hsum, mut count) = (0i64, 0i64, 0i64);
        let mut pos = 0;
        let bad = |what: &str, code: i32| Error::user(format!("{what} character ({code}) in font file \"{path}\""));
        loop {
            let code = match next_int(text, &mut pos) {
                Word::End => break,
                Word::NotInt => return Err(Error::user(format!("non-integer in font file \"{path}\""))),
                Word::Int(c) => c,
            };
            if !(1..=255).contains(&code) {
                return Err(bad("illegal", code));
            }
            if glyphs[code as usize].is_some() {
                return Err(bad("duplicate", code));
            }
            let n = match next_int(text, &mut pos) {
                Word::Int(n) if (0..=32000).contains(&n) => n as usize,
                _ => return Err(bad("bad # vertices for", code)),
            };
            let mut g = Glyph { verts: Vec::with_capacity(n), left: 128, right: 128, bottom: 128, top: 128 };
            for _ in 0..n {
                let mut v = [0u8; 2];
                for c in &mut v {
                    *c = match next_int(text, &mut pos) {
                        Word::Int(x) if (0..=255).contains(&x) => x as u8,
                        _ => return Err(bad("bad vertex for", code)),
                    };
                }
                g.left = g.left.min(v[0]);
                g.right = g.right.max(v[0]);
                g.bottom = g.bottom.min(v[1]);
                g.top = g.top.max(v[1]);
                g.verts.push(v);
            }
            if g.right > g.left && g.top > g.bottom {
                count += 1;
                wsum += i64::from(g.right - g.left);
                hsum += i64::from(g.top - g.bottom);
            }
            glyphs[code as usize] = Some(g);
        }
        let (mean_width, mean_height) = if count > 0 { ((wsum / count) as i32, (hsum / count) as i32) } else { (0, 0) };
        Ok(Font { glyphs, mean_width, mean_height })
    }

    pub fn glyph(&self, c: u8) -> Option<&Glyph> {
        self.glyphs[c as usize].as_ref()
    }

    /// Character offsets of a line spaced uniformly (`uniftext`): one
    /// entry per character and one after; entry k is where character k
    /// starts relative to character k−1 (entry 0 relative to the line's
    /// start). Every character with a glyph takes a full cell, one without
    /// takes none. Returns the offsets and the line's width.
    pub fn uniform(&self, line: &[u8]) -> (Vec<i16>, i32) {
        let mut sp = Vec::with_capacity(line.len() + 1);
        sp.push(0);
        let mut width = 0;
        for &c in line {
            let w: i16 = if self.glyph(c).is_some() { 255 } else { 0 };
            sp.push(w);
            width += i32::from(w);
        }
        (sp, width)
    }

    /// Offsets of a line squeezed to its glyphs' extents with `cis` units
    /// between them (`squeeztext`): half of `cis` (integer division) on
    /// each side of a glyph; a space (no vertices) advances by the mean
    /// width; characters with no glyph add no room. Offsets are C shorts.
    pub fn squeeze(&self, line: &[u8], cis: i32) -> (Vec<i16>, i32) {
        let mut sp = vec![0i16; line.len() + 1];
        let half = cis / 2;
        let mut width = 0i32;
        let mut k = 0; // the offset being built
        let mut chars = line.iter().map(|&c| self.glyph(c));
        let mut g = None;
        for next in chars.by_ref() {
            if next.is_some() {
                g = next;
                break;
            }
            sp[k] = 0;
            k += 1;
        }
        sp[k] = half as i16;
        while let Some(gl) = g {
            if gl.verts.is_empty() {
                width += i32::from(sp[k]);
                k += 1;
                sp[k] = self.mean_width as i16;
            } else {
                sp[k] = (i32::from(sp[k]) + half - i32::from(gl.left)) as i16;
                width += i32::from(sp[k]);
                k += 1;
                sp[k] = (i32::from(gl.right) + half) as i16;
            }
            g = None;
            for next in chars.by_ref() {
                if next.is_some() {
                    g = next;
                    break;
                }
                width += i32::from(sp[k]);
                k += 1;
                sp[k] = 0;
            }
        }
        sp[k] = (i32::from(sp[k]) + half) as i16;
        width += i32::from(sp[k]);
        (sp, width)
    }

    /// Offsets of a line spaced proportionally (`proptext` with `nsi`):
    /// squeezed first, then each run of characters (a run ends after a
    /// character followed by more than `nsi` − 1 spaces) is stretched or
    /// shrunk to (mean width + `cis`) per character, the difference shared
    /// out over its offsets by integer division, so runs separated by wide
    /// gaps keep their columns.
    pub fn proportional(&self, line: &[u8], cis: i32, nsi: usize) -> (Vec<i16>, i32) {
        let (mut sp, _) = self.squeeze(line, cis);
        let has = |k: usize| line.get(k).is_some_and(|&c| self.glyph(c).is_some());
        let is_space = |k: usize| line.get(k).and_then(|&c| self.glyph(c)).is_some_and(|g| g.verts.is_empty());
        let mut width = i32::from(sp[0]);
        let mut s = 1; // next offset to adjust
        let mut t = 0; // start of the run in the line
        while t < line.len() {
            let (mut len, mut alen) = (0i32, 0i32);
            let mut ns = s;
            let mut end = t;
            let mut tab;
            loop {
                tab = end + 1;
                alen += i32::from(sp[ns]);
                ns += 1;
                if has(end) {
                    while is_space(tab) {
                        alen += i32::from(sp[ns]);
                        ns += 1;
                        tab += 1;
                    }
                    len += (tab - end) as i32;
                }
                if nsi > 0 && tab - end > nsi {
                    break;
                }
                end = tab;
                if end >= line.len() {
                    break;
                }
            }
            len *= self.mean_width + cis;
            width += len;
            let mut adjust = len - alen;
            while s < ns {
                let a = adjust / (ns - s) as i32;
                sp[s] = (i32::from(sp[s]) + a) as i16;
                s += 1;
                adjust -= a;
            }
            t = tab;
        }
        (sp, width)
    }
}

impl Glyph {
    /// Is (x, y), in [0, 255) cell units, inside the glyph (`inglyph`)?
    /// Even-odd crossings of a ray towards +x: an edge counts when its ends
    /// are on opposite sides of the row through the middle of the point's
    /// unit cell (so no vertex is ever level with it), and lies right of
    /// the point — both ends right of that cell's middle, or, with one
    /// end either side, the edge passing right of the point itself.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let (xi, yi) = (x as i32, y as i32);
        if i32::from(self.left) > xi
            || i32::from(self.right) <= xi
            || i32::from(self.bottom) > yi
            || i32::from(self.top) <= yi
        {
            return false;
        }
        // Twice the coordinates plus one: the middle of the unit cell.
        let (xm, ym) = (2 * xi + 1, 2 * yi + 1);
        let n = self.verts.len();
        let mut crossings = 0u32;
        for k in 0..n {
            let p0 = self.verts[(k + n - 1) % n].map(i32::from);
            let p1 = self.verts[k].map(i32::from);
            if (2 * p0[1] > ym) != (2 * p1[1] > ym) {
                let right0 = 2 * p0[0] > xm;
                let right1 = 2 * p1[0] > xm;
                if right0 && right1 {
                    crossings += 1;
                } else if right0 || right1 {
                    let (x0, y0, x1, y1) = (f64::from(p0[0]), f64::from(p0[1]), f64::from(p1[0]), f64::from(p1[1]));
                    let upward = p1[1] > p0[1];
                    let clockwise = (y0 - y) * (x1 - x) > (x0 - x) * (y1 - y);
                    crossings += u32::from(upward != clockwise);
                }
            }
        }
        crossings & 1 == 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn font(text: &str) -> Font {
        Font::parse("t.fnt", text.as_bytes()).unwrap()
    }

    #[test]
    fn reads_glyphs_and_extents_from_128() {
        let f = font("# c\n32 0\n65 4 10 20 60 20 60 200 10 200 # A box\n66 3 140 140 200 140 200 250\n");
        let a = f.glyph(b'A').unwrap();
        assert_eq!((a.left, a.right, a.bottom, a.top), (10, 128, 20, 200));
        let b = f.glyph(b'B').unwrap();
        assert_eq!((b.left, b.right, b.bottom, b.top), (128, 200, 128, 250));
        assert!(f.glyph(b' ').unwrap().verts.is_empty());
        assert!(f.glyph(b'C').is_none());
        // (118 + 72) / 2 and (180 + 122) / 2.
        assert_eq!((f.mean_width, f.mean_height), (95, 151));
    }

    #[test]
    fn font_errors_are_radiances() {
        let e = |t: &str| Font::parse("x.fnt", t.as_bytes()).unwrap_err().message;
        assert_eq!(e("65 1 1 x"), "bad vertex for character (65) in font file \"x.fnt\"");
        assert_eq!(e("65 1 1 256"), "bad vertex for character (65) in font file \"x.fnt\"");
        assert_eq!(e("0 0"), "illegal character (0) in font file \"x.fnt\"");
        assert_eq!(e("65 0 65 0"), "duplicate character (65) in font file \"x.fnt\"");
        assert_eq!(e("65 -1"), "bad # vertices for character (65) in font file \"x.fnt\"");
        assert_eq!(e("65"), "bad # vertices for character (65) in font file \"x.fnt\"");
        assert_eq!(e("6.5 0"), "non-integer in font file \"x.fnt\"");
    }

    #[test]
    fn inside_is_even_odd_with_seams() {
        // A square ring: outer 50..200, hole 100..150, joined by a seam.
        let f = font("79 11 50 50 200 50 200 200 50 200 50 50 100 100 100 150 150 150 150 100 100 100 50 50");
        let o = f.glyph(b'O').unwrap();
        assert!(o.contains(60.3, 120.7));
        assert!(!o.contains(120.5, 120.5));
        assert!(o.contains(175.0, 175.0));
        assert!(!o.contains(20.0, 120.0));
        assert!(!o.contains(120.0, 220.0));
        // On the seam's line but off the seam: inside the ring.
        assert!(o.contains(75.2, 75.1));
    }

    #[test]
    fn oblique_edges_use_the_exact_point() {
        // A right triangle with its hypotenuse from (50,50) to (200,200).
        let f = font("86 3 50 50 200 50 200 200");
        let v = f.glyph(b'V').unwrap();
        assert!(v.contains(120.6, 120.4));
        assert!(!v.contains(120.4, 120.6));
    }

    #[test]
    fn uniform_and_squeezed_offsets() {
        let f = font("32 0\n65 4 100 0 150 0 150 200 100 200\n");
        assert_eq!(f.uniform(b"A\x01 A"), (vec![0, 255, 0, 255, 255], 765));
        assert_eq!(f.mean_width, 50);
        // cis 20: 10 each side of a glyph's extent; a space advances by
        // the mean width (worked through squeeztext by hand).
        let (sp, w) = f.squeeze(b"A A", 20);
        assert_eq!((&sp[..], w), (&[-80, 160, -40, 170][..], 210));
        assert_eq!(sp.iter().map(|&s| i32::from(s)).sum::<i32>(), w);
        // Characters with no glyph take the pending offset and add nothing.
        assert_eq!(f.squeeze(b"\x01A\x01A", 20), (vec![0, -80, 160, -90, 170], 160));
    }

    #[test]
    fn proportional_offsets_share_out_the_difference() {
        let f = font("32 0\n65 4 100 0 150 0 150 200 100 200\n73 4 120 0 130 0 130 200 120 200\n");
        assert_eq!(f.mean_width, 30);
        // Squeezed [-80, 50, 50, 170]; the run's target is 3 * (30 + 20) =
        // 150 against 270, so each of the three offsets loses 40.
        assert_eq!(f.proportional(b"AIA", 20, 3), (vec![-80, 10, 10, 130], 70));
        // Four spaces end a run: the next one starts from its own target.
        let (sp, w) = f.proportional(b"A    A", 20, 3);
        assert_eq!(w, i32::from(sp[0]) + 6 * 50);
        assert_eq!(sp.iter().map(|&s| i32::from(s)).sum::<i32>(), w);
    }
}
