//! Text patterns and mixtures (scene-language.md §2.3, §2.4, §3.14;
//! Radiance 6 text.c): colortext, brighttext and mixtext.
//!
//! String arguments: the font file, then either a text file (one line of
//! text per line) or `.` followed by words that make a single line (joined
//! by single spaces); mixtext has its foreground and background modifiers
//! first. Real arguments: the anchor O (top left of the text), R (one
//! character step right), D (one line down), the foreground and background
//! values (brighttext 1 + 1, colortext 3 + 3, mixtext none), then an
//! optional spacing s: absent or 0 spaces characters uniformly a cell
//! apart, s > 0 proportionally with s·255 units between glyphs, s < 0
//! squeezes them to their extents with |s|·255 units between.

use crate::pattern::font::Font;
use crate::scene::{ObjType, Object};
use crate::error::Kind as ErrorKind;
use crate::{Error, Result, Vec3, FTINY};

/// One line of text and where its characters start.
#[derive(Clone, Debug)]
struct Line {
    text: Vec<u8>,
    /// Entry k: start of character k relative to character k−1 (font.rs).
    offsets: Vec<i16>,
    width: i32,
}

/// A text object ready to answer "is this point on a glyph?".
#[derive(Clone, Debug)]
pub struct Text {
    anchor: Vec3,
    /// Dual vectors of R and D: p − O = (p·right) R + (p·down) D.
    right: Vec3,
    down: Vec3,
    /// Font units per unit of `right`.
    scale: f64,
    lines: Vec<Line>,
    /// Index of the font in `Patterns::fonts`.
    pub font: usize,
}

/// Index of the font file argument and the text (file or `.`) argument,
/// and how many real arguments come before the spacing.
pub fn layout(t: ObjType) -> (usize, usize, usize) {
    match t {
        ObjType::Mixtext => (2, 3, 9),
        ObjType::Brighttext => (0, 1, 11),
        _ => (0, 1, 15),
    }
}

/// The lines of a text file as Radiance reads them: `fgets` into a
/// 512-byte buffer (so a longer line becomes several), each cut at a NUL,
/// its newline dropped.
fn file_lines(bytes: &[u8]) -> Vec<Vec<u8>> {
    const CHUNK: usize = 511;
    let mut lines = Vec::new();
    let mut rest = bytes;
    while !rest.is_empty() {
        let mut n = rest.iter().take(CHUNK).position(|&b| b == b'\n').map_or(CHUNK.min(rest.len()), |k| k + 1);
        n = n.min(rest.len());
        let mut line = &rest[..n];
        if let Some(k) = line.iter().position(|&b| b == 0) {
            line = &line[..k];
        }
        let line = line.strip_suffix(b"\n").unwrap_or(line);
        lines.push(line.to_vec());
        rest = &rest[n..];
    }
    lines
}

impl Text {
    /// The text lines of object `o`: its words, or its text file found on
    /// RAYPATH.
    pub fn lines_of(o: &Object) -> Result<Vec<Vec<u8>>> {
        let (_, tndx, _) = layout(o.otype);
        if o.sargs.len() > tndx + 1 {
            return Ok(vec![o.sargs[tndx + 1..].join(" ").into_bytes()]);
        }
        let name = &o.sargs[tndx];
        // A system error in Radiance, as for other files not found.
        let system = |what: String| Error { kind: ErrorKind::System, ..o.error(what) };
        let path = crate::cal::getpath(name, &crate::cal::raypath())
            .ok_or_else(|| system(format!("cannot find text file \"{name}\"")))?;
        let bytes = std::fs::read(&path).map_err(|_| system(format!("cannot open text file \"{path}\"")))?;
        Ok(file_lines(&bytes))
    }

    /// Set up object `o`'s text in `font` (index `font_index`), spacing
    /// each line as its spacing argument says (`gettext`).
    pub fn new(o: &Object, lines: Vec<Vec<u8>>, font: &Font, font_index: usize) -> Result<Text> {
        let (_, _, sndx) = layout(o.otype);
        let a = &o.rargs;
        let r = Vec3::new(a[3], a[4], a[5]);
        let d = Vec3::new(a[6], a[7], a[8]);
        // right ⟂ D and down ⟂ R in the plane of R and D, scaled so that
        // right·R = 1 and down·D = 1.
        let dxr = d.cross(r);
        let right = dxr.cross(d);
        let rr = right.dot(right);
        if rr <= FTINY * FTINY * FTINY * FTINY {
            return Err(o.error("illegal motion vector"));
        }
        let right = right * (d.dot(d) / rr);
        let down = r.cross(dxr);
        let down = down * (r.dot(r) / down.dot(down));
        let spacing = a.get(sndx).copied();
        // The spacing in font units, truncated as C converts to int.
        let cis = (spacing.unwrap_or(0.0) * 255.0) as i32;
        let lines = lines
            .into_iter()
            .map(|text| {
                let (offsets, width) = if cis < 0 {
                    font.squeeze(&text, cis.saturating_neg())
                } else if cis > 0 {
                    font.proportional(&text, cis, 3)
                } else {
                    font.uniform(&text)
                };
                Line { text, offsets, width }
            })
            .collect();
        // With a spacing argument a step of R is the mean glyph width plus
        // the spacing, even when that argument is 0; without one, a cell.
        let scale = match spacing {
            Some(s) => f64::from(font.mean_width) + 255.0 * s.abs(),
            None => 255.0,
        };
        Ok(Text { anchor: Vec3::new(a[0], a[1], a[2]), right, down, scale, lines, font: font_index })
    }

    /// Is point `p` on a glyph (`intext`)? Its R coordinate, in font units,
    /// picks a character by the line's offsets, its D coordinate the line;
    /// inside a line, 0 is the bottom of the cell and 255 the top.
    pub fn contains(&self, font: &Font, p: Vec3) -> bool {
        let v = p - self.anchor;
        let x = v.dot(self.right) * self.scale;
        let yd = v.dot(self.down);
        // (Negative, and also not a number or beyond C's int.)
        if !(0.0..f64::from(i32::MAX)).contains(&x) || !(0.0..f64::from(i32::MAX)).contains(&yd) {
            return false;
        }
        let mut h = x as i32;
        let line = yd as i32;
        let fx = x - f64::from(h);
        let y = (f64::from(line + 1) - yd) * 255.0;
        let Some(l) = self.lines.get(line as usize) else { return false };
        if h >= l.width {
            return false;
        }
        for (k, &off) in l.offsets.iter().enumerate() {
            h -= i32::from(off);
            if h < 0 {
                break;
            }
            let g = l.text.get(k).and_then(|&c| font.glyph(c));
            if h < 255 && g.is_some_and(|g| g.contains(f64::from(h) + fx, y)) {
                return true;
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_files_read_as_fgets_reads_them() {
        assert_eq!(file_lines(b"ab\ncd"), vec![b"ab".to_vec(), b"cd".to_vec()]);
        assert_eq!(file_lines(b"ab\n\n"), vec![b"ab".to_vec(), vec![]]);
        assert_eq!(file_lines(b"a\0b\nc\n"), vec![b"a".to_vec(), b"c".to_vec()]);
        let long = vec![b'x'; 511];
        let mut text = long.clone();
        text.push(b'\n');
        // 511 characters fill the buffer: the newline is a line of its own.
        assert_eq!(file_lines(&text), vec![long, vec![]]);
    }
}
