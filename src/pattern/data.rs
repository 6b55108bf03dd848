//! N-dimensional data tables (`.dat` files) for brightdata, colordata,
//! texdata and mixdata, with Radiance's interpolation (scene-language.md
//! §3.14).
//!
//! A file holds the number of dimensions, then per dimension `beg end n`
//! (evenly spaced) or `0 0 n p1 … pn` (explicit monotonic coordinates),
//! then the n1·n2·… values with the last dimension varying fastest. `#`
//! starts a comment to the end of the line. Numbers are kept in single
//! precision, as Radiance keeps them, so interpolated values agree with it
//! to the last digit.

use crate::{Error, Result};

/// Most dimensions a table may have.
pub const MAX_DIMENSIONS: usize = 6;

/// One axis of a table.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// First coordinate.
    pub origin: f32,
    /// Last minus first coordinate.
    pub span: f32,
    /// Number of samples (at least 2).
    pub count: usize,
    /// Explicit coordinates, if not evenly spaced.
    pub points: Option<Vec<f32>>,
}

/// A table read from a data file.
#[derive(Clone, Debug, PartialEq)]
pub struct DataTable {
    pub name: String,
    pub axes: Vec<Axis>,
    pub values: Vec<f32>,
}

/// Words of a data file, without `#` comments.
fn words(text: &str) -> impl Iterator<Item = &str> {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .flat_map(|l| l.split_ascii_whitespace())
}

fn is_int(w: &str) -> bool {
    let d = w.strip_prefix(['+', '-']).unwrap_or(w);
    !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit())
}

/// A word Radiance's `isflt` accepts: [sign] digits [. digits] [e [sign] digits],
/// with at least one digit before the exponent.
fn is_float(w: &str) -> bool {
    let b = w.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut digits = i - start;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let f = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        digits += i - f;
    }
    if digits == 0 {
        return false;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
            i += 1;
        }
        let e = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == e {
            return false;
        }
    }
    i == b.len()
}

impl DataTable {
    /// Parse the text of a data file; `name` and `path` name it in messages.
    pub fn parse(name: &str, path: &str, text: &str) -> Result<DataTable> {
        let mut w = words(text);
        let mut eof = false;
        let scan_error = |eof: bool| {
            Error::user(format!(
                "{} in data file \"{path}\"",
                if eof { "unexpected EOF" } else { "bad format" }
            ))
        };
        let next_int = |w: &mut dyn Iterator<Item = &str>, eof: &mut bool| -> Option<i64> {
            match w.next() {
                None => {
                    *eof = true;
                    None
                }
                Some(s) if is_int(s) => s.parse::<i64>().ok(),
                Some(_) => None,
            }
        };
        let next_float = |w: &mut dyn Iterator<Item = &str>, eof: &mut bool| -> Option<f32> {
            match w.next() {
                None => {
                    *eof = true;
                    None
                }
                Some(s) if is_float(s) => Some(crate::io::octree::atof(s) as f32),
                Some(_) => None,
            }
        };
        let Some(nd) = next_int(&mut w, &mut eof) else { return Err(scan_error(eof)) };
        if nd <= 0 || nd as usize > MAX_DIMENSIONS {
            return Err(Error::user(format!("bad number of dimensions for \"{name}\"")));
        }
        let mut axes = Vec::with_capacity(nd as usize);
        let mut size = 1usize;
        for _ in 0..nd {
            let beg = next_float(&mut w, &mut eof).ok_or_else(|| scan_error(eof))?;
            let end = next_float(&mut w, &mut eof).ok_or_else(|| scan_error(eof))?;
            let n = next_int(&mut w, &mut eof).ok_or_else(|| scan_error(eof))?;
            if n < 2 {
                return Err(scan_error(eof));
            }
            let n = n as usize;
            size = size.checked_mul(n).ok_or_else(|| scan_error(false))?;
            let span = end - beg;
            if span == 0.0 {
                let mut p = Vec::with_capacity(n);
                for _ in 0..n {
                    p.push(next_float(&mut w, &mut eof).ok_or_else(|| scan_error(eof))?);
                }
                for j in 1..n - 1 {
                    if (p[j - 1] < p[j]) != (p[j] < p[j + 1]) {
                        return Err(scan_error(false));
                    }
                }
                axes.push(Axis { origin: p[0], span: p[n - 1] - p[0], count: n, points: Some(p) });
            } else {
                axes.push(Axis { origin: beg, span, count: n, points: None });
            }
        }
        let mut values = Vec::with_capacity(size.min(1 << 24));
        for _ in 0..size {
            values.push(next_float(&mut w, &mut eof).ok_or_else(|| scan_error(eof))?);
        }
        Ok(DataTable { name: name.to_string(), axes, values })
    }

    /// Read a data file found through RAYPATH (`getdata`).
    pub fn load(name: &str) -> Result<DataTable> {
        let path = crate::cal::getpath(name, &crate::cal::raypath())
            .ok_or_else(|| Error::system(format!("cannot find data file \"{name}\"")))?;
        let bytes = std::fs::read(&path).map_err(|_| Error::system(format!("cannot open data file \"{path}\"")))?;
        DataTable::parse(name, &path, &String::from_utf8_lossy(&bytes))
    }

    pub fn dimensions(&self) -> usize {
        self.axes.len()
    }

    /// The interpolated value at `pt` (one coordinate per dimension;
    /// `datavalue`).
    pub fn value(&self, pt: &[f64]) -> f64 {
        self.interp(0, 0, pt, 1.0)
    }

    /// Interpolate dimensions `d..` of the sub-table starting at `base`,
    /// scaled by `coef`.
    fn interp(&self, d: usize, base: usize, pt: &[f64], coef: f64) -> f64 {
        if (-crate::FTINY..=crate::FTINY).contains(&coef) {
            return 0.0;
        }
        let axis = &self.axes[d];
        let p = pt.get(d).copied().unwrap_or(0.0);
        let n = axis.count;
        let (i, x) = match &axis.points {
            None => {
                let x = (p - axis.origin as f64) / axis.span as f64 * (n - 1) as f64;
                // Truncation toward zero, as C's (int) cast.
                let i = if x.is_nan() { 0 } else { x.clamp(i32::MIN as f64, i32::MAX as f64) as i64 };
                (i.clamp(0, n as i64 - 2), x)
            }
            Some(pts) => {
                let (mut lower, mut upper) = if axis.span > 0.0 { (0usize, n) } else { (n, 0usize) };
                let mut i;
                loop {
                    i = (lower + upper) >> 1;
                    if p >= pts[i.min(n - 1)] as f64 {
                        lower = i;
                    } else {
                        upper = i;
                    }
                    if i == (lower + upper) >> 1 {
                        break;
                    }
                }
                let i = i.min(n - 2);
                let x = i as f64 + (p - pts[i] as f64) / (pts[i + 1] as f64 - pts[i] as f64);
                (i as i64, x)
            }
        };
        let fi = i as f64;
        let (mut c0, mut c1);
        if x > fi + 2.0 {
            c0 = 1.0 / (fi - 1.0 - x);
            c1 = -2.0 * c0;
        } else if x < fi - 1.0 {
            c1 = 1.0 / (x - fi);
            c0 = -2.0 * c1;
        } else {
            c0 = fi + 1.0 - x;
            c1 = x - fi;
        }
        c0 *= coef;
        c1 *= coef;
        let i = i as usize;
        if d + 1 < self.axes.len() {
            let stride: usize = self.axes[d + 1..].iter().map(|a| a.count).product();
            let y0 = self.interp(d + 1, base + i * stride, pt, c0);
            let y1 = self.interp(d + 1, base + (i + 1) * stride, pt, c1);
            y0 + y1
        } else {
            self.values[base + i] as f64 * c0 + self.values[base + i + 1] as f64 * c1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> DataTable {
        DataTable::parse("t", "t.dat", text).unwrap()
    }

    #[test]
    fn one_dimension_interpolation_and_tapering() {
        // The measured figures of scene-language.md §3.14.
        let t = table("1\n0 1 3\n1 2 4\n");
        let v = |p: f64| t.value(&[p]);
        assert_eq!(v(0.25), 1.5);
        assert_eq!(v(0.75), 3.0);
        assert_eq!(v(1.25), 5.0);
        assert_eq!(v(1.5), 6.0);
        assert_eq!(v(2.0), 1.5);
        assert_eq!(v(3.0), 1.0);
        assert_eq!(v(-0.5), 0.0);
    }

    #[test]
    fn irregular_axis_and_comments() {
        let t = table("# comment\n2\n0 0 3 0 1 3 # x\n0 1 2\n0 10\n20 30\n40 50\n");
        assert_eq!(t.axes[0].points.as_deref(), Some(&[0.0f32, 1.0, 3.0][..]));
        // Between x = 1 and 3 (values 20..30 and 40..50), y halfway.
        assert_eq!(t.value(&[2.0, 0.5]), 35.0);
        assert_eq!(t.value(&[0.5, 0.25]), 12.5);
    }

    #[test]
    fn malformed_files() {
        let e = DataTable::parse("t", "t.dat", "1\n0 1 3\n1 2\n").unwrap_err();
        assert!(e.to_string().contains("unexpected EOF in data file \"t.dat\""), "{e}");
        let e = DataTable::parse("t", "t.dat", "1\n0 1 x\n").unwrap_err();
        assert!(e.to_string().contains("bad format"), "{e}");
        let e = DataTable::parse("t", "t.dat", "7\n").unwrap_err();
        assert!(e.to_string().contains("bad number of dimensions"), "{e}");
        let e = DataTable::parse("t", "t.dat", "1\n0 0 3 0 2 1\n1 2 3\n").unwrap_err();
        assert!(e.to_string().contains("bad format"), "{e}");
    }
}
