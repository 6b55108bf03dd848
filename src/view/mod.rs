//! Radiance views (`rtrace-rpict-cli.md` §5.1–§5.4): the `-v` options,
//! view lines and view files, validation, the ray through each image
//! position for every view type, and the resolution fit.

mod aperture;
mod locate;

pub use locate::Location;

use crate::io::cformat::format_g;
use crate::options::args::{atof, values_ok};
use crate::{Vec3, FTINY};

use std::f64::consts::PI;

/// A view as the options give it, plus the image vectors [`View::setup`]
/// computes from them.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    /// `-vt`: `v l c h a s` (anything else fails in `setup`).
    pub vtype: u8,
    pub vp: Vec3,
    /// Unit after `setup`; `vdist` then holds the given length.
    pub vdir: Vec3,
    pub vup: Vec3,
    pub vdist: f64,
    pub horiz: f64,
    pub vert: f64,
    pub hoff: f64,
    pub voff: f64,
    pub vfore: f64,
    pub vaft: f64,
    /// Computed image vectors and their squared lengths (`setup`).
    pub hvec: Vec3,
    pub vvec: Vec3,
    pub hn2: f64,
    pub vn2: f64,
}

impl Default for View {
    /// Radiance's standard view: perspective 45°×45° from the origin along +y.
    fn default() -> View {
        View {
            vtype: b'v',
            vp: Vec3::ZERO,
            vdir: Vec3::Y,
            vup: Vec3::Z,
            vdist: 1.0,
            horiz: 45.0,
            vert: 45.0,
            hoff: 0.0,
            voff: 0.0,
            vfore: 0.0,
            vaft: 0.0,
            hvec: Vec3::ZERO,
            vvec: Vec3::ZERO,
            hn2: 0.0,
            vn2: 0.0,
        }
    }
}

/// A primary ray for an image position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewRay {
    pub org: Vec3,
    /// Unit direction.
    pub dir: Vec3,
    /// Maximum length (0 = unlimited).
    pub rmax: f64,
}

/// Radiance's `normalize`: the length, and the vector made unit when it is
/// not zero.
fn normalize(v: &mut Vec3) -> f64 {
    let len2 = v.length_squared();
    if len2 <= 0.0 {
        return 0.0;
    }
    let len = len2.sqrt();
    if len2 != 1.0 {
        *v /= len;
    }
    len
}

impl View {
    /// One view option at `words[at]` (Radiance's getviewopt): the number of
    /// value words it used, or `None` if it is not a (valid) view option.
    pub fn parse_option(&mut self, words: &[String], at: usize) -> Option<usize> {
        let w = words.get(at)?.as_bytes();
        if w.len() < 3 || w[0] != b'-' || w[1] != b'v' {
            return None;
        }
        let check = |len: usize, types: &str| w.len() == len && values_ok(words, at, types);
        let f = |k: usize| atof(&words[at + k]);
        let triple = || Vec3::new(f(1), f(2), f(3));
        match w[2] {
            b't' => {
                if w.len() != 4 {
                    return None;
                }
                self.vtype = w[3];
                Some(0)
            }
            b'p' if check(3, "fff") => {
                self.vp = triple();
                Some(3)
            }
            b'd' if check(3, "fff") => {
                self.vdir = triple();
                self.vdist = 1.0;
                Some(3)
            }
            b'u' if check(3, "fff") => {
                self.vup = triple();
                Some(3)
            }
            b'h' if check(3, "f") => {
                self.horiz = f(1);
                Some(1)
            }
            b'v' if check(3, "f") => {
                self.vert = f(1);
                Some(1)
            }
            b'o' if check(3, "f") => {
                self.vfore = f(1);
                Some(1)
            }
            b'a' if check(3, "f") => {
                self.vaft = f(1);
                Some(1)
            }
            b's' if check(3, "f") => {
                self.hoff = f(1);
                Some(1)
            }
            b'l' if check(3, "f") => {
                self.voff = f(1);
                Some(1)
            }
            _ => None,
        }
    }

    /// Apply every view option in a line (Radiance's sscanview): words
    /// before the first option are skipped, an unparsable option skips
    /// one word. Returns how many options were applied.
    pub fn scan_line(&mut self, line: &str) -> usize {
        let words: Vec<String> = line.split_ascii_whitespace().map(str::to_string).collect();
        let mut n = 0;
        let mut k = 0;
        while k < words.len() {
            if !words[k].starts_with('-') {
                k += 1;
                continue;
            }
            let group: Vec<String> = words[k..words.len().min(k + 4)].to_vec();
            match self.parse_option(&group, 0) {
                Some(used) => {
                    n += 1;
                    k += 1 + used;
                }
                None => k += 1,
            }
        }
        n
    }

    /// Check the view and compute its image vectors (Radiance's setview);
    /// the error is the message rpict prints after `fatal - `.
    pub fn setup(&mut self) -> Result<(), &'static str> {
        const HORIZ: &str = "illegal horizontal view size";
        const VERT: &str = "illegal vertical view size";
        if self.vfore < -FTINY || self.vaft < -FTINY || (self.vaft > FTINY && self.vaft <= self.vfore) {
            return Err("illegal fore/aft clipping plane");
        }
        if self.vdist <= FTINY {
            return Err("illegal view distance");
        }
        self.vdist *= normalize(&mut self.vdir);
        if self.vdist == 0.0 {
            return Err("zero view direction");
        }
        if normalize(&mut self.vup) == 0.0 {
            return Err("zero view up vector");
        }
        self.hvec = self.vdir.cross(self.vup);
        if normalize(&mut self.hvec) == 0.0 {
            return Err("view up parallel to view direction");
        }
        self.vvec = self.hvec.cross(self.vdir);
        if self.horiz <= FTINY {
            return Err(HORIZ);
        }
        if self.vert <= FTINY {
            return Err(VERT);
        }
        let (h, v) = (self.horiz, self.vert);
        let (hn, vn) = match self.vtype {
            b'l' => (h, v),
            b'v' => {
                if h >= 180.0 - FTINY {
                    return Err(HORIZ);
                }
                if v >= 180.0 - FTINY {
                    return Err(VERT);
                }
                (2.0 * (h * (PI / 360.0)).tan(), 2.0 * (v * (PI / 360.0)).tan())
            }
            b'c' => {
                if h > 360.0 + FTINY {
                    return Err(HORIZ);
                }
                if v >= 180.0 - FTINY {
                    return Err(VERT);
                }
                (h * (PI / 180.0), 2.0 * (v * (PI / 360.0)).tan())
            }
            b'a' => {
                if h > 360.0 + FTINY {
                    return Err(HORIZ);
                }
                if v > 360.0 + FTINY {
                    return Err(VERT);
                }
                (h * (PI / 180.0), v * (PI / 180.0))
            }
            b'h' => {
                if h > 180.0 + FTINY {
                    return Err(HORIZ);
                }
                if v > 180.0 + FTINY {
                    return Err(VERT);
                }
                (2.0 * (h * (PI / 360.0)).sin(), 2.0 * (v * (PI / 360.0)).sin())
            }
            b's' => {
                if h >= 360.0 - FTINY {
                    return Err(HORIZ);
                }
                if v >= 360.0 - FTINY {
                    return Err(VERT);
                }
                let f = |a: f64| 2.0 * (a * (PI / 360.0)).sin() / (1.0 + (a * (PI / 360.0)).cos());
                (f(h), f(v))
            }
            _ => return Err("unknown view type"),
        };
        if self.vtype != b'a' && self.vtype != b's' {
            if self.vtype != b'c' {
                self.hvec *= hn;
            }
            self.vvec *= vn;
        }
        self.hn2 = hn * hn;
        self.vn2 = vn * vn;
        Ok(())
    }

    /// Height over width of the image (`viewaspect`), after `setup`.
    pub fn aspect(&self) -> f64 {
        (self.vn2 / self.hn2).sqrt()
    }

    /// The ray through image position (x, y) ∈ [0,1]², (0,0) lower left
    /// (Radiance's viewray); `None` outside a fisheye's circle.
    pub fn ray(&self, x: f64, y: f64) -> Option<ViewRay> {
        let x = x + self.hoff - 0.5;
        let y = y + self.voff - 0.5;
        let aft = |len: f64| if self.vaft > FTINY { (self.vaft - self.vfore) * len } else { 0.0 };
        let (d, h, v) = (self.vdir, self.hvec, self.vvec);
        match self.vtype {
            b'l' => {
                let org = self.vp + self.vfore * d + x * h + y * v;
                Some(ViewRay { org, dir: d, rmax: aft(1.0) })
            }
            b'v' => {
                let mut dir = d + x * h + y * v;
                let org = self.vp + dir * self.vfore;
                let len = normalize(&mut dir);
                Some(ViewRay { org, dir, rmax: aft(len) })
            }
            b'h' => {
                let z = 1.0 - x * x * self.hn2 - y * y * self.vn2;
                if z < 0.0 {
                    return None;
                }
                let dir = z.sqrt() * d + x * h + y * v;
                Some(ViewRay { org: self.vp + dir * self.vfore, dir, rmax: aft(1.0) })
            }
            b'c' => {
                let a = x * self.horiz * (PI / 180.0);
                let mut dir = a.cos() * d + a.sin() * h + y * v;
                let org = self.vp + dir * self.vfore;
                let len = normalize(&mut dir);
                Some(ViewRay { org, dir, rmax: aft(len) })
            }
            b'a' => {
                let x = x * (1.0 / 180.0) * self.horiz;
                let y = y * (1.0 / 180.0) * self.vert;
                let r2 = x * x + y * y;
                if r2 > 1.0 {
                    return None;
                }
                let r = r2.sqrt();
                let z = (PI * r).cos();
                let s = if r <= FTINY { PI } else { (1.0 - z * z).sqrt() / r };
                let dir = z * d + (x * s) * h + (y * s) * v;
                Some(ViewRay { org: self.vp + dir * self.vfore, dir, rmax: aft(1.0) })
            }
            b's' => {
                let x = x * self.hn2.sqrt();
                let y = y * self.vn2.sqrt();
                let q = x * x + y * y;
                let z = (1.0 - q) / (1.0 + q);
                let dir = z * d + (x * (1.0 + z)) * h + (y * (1.0 + z)) * v;
                Some(ViewRay { org: self.vp + dir * self.vfore, dir, rmax: aft(1.0) })
            }
            _ => None,
        }
    }

    /// The view as `VIEW=` lines and headers print it (fprintview, 6.0a),
    /// starting with a space.
    pub fn format(&self) -> String {
        let g7 = |x: f64| format_g(x, 7);
        let g5 = |x: f64| format_g(x, 5);
        let d = self.vdir * self.vdist;
        format!(
            " -vt{} -vp {} {} {} -vd {} {} {} -vu {} {} {} -vh {} -vv {} -vo {} -va {} -vs {} -vl {}",
            self.vtype as char,
            g7(self.vp.x),
            g7(self.vp.y),
            g7(self.vp.z),
            g7(d.x),
            g7(d.y),
            g7(d.z),
            g5(self.vup.x),
            g5(self.vup.y),
            g5(self.vup.z),
            g5(self.horiz),
            g5(self.vert),
            g5(self.vfore),
            g5(self.vaft),
            g5(self.hoff),
            g5(self.voff)
        )
    }

    /// The name `-defaults` gives the view type.
    pub fn type_name(&self) -> &'static str {
        match self.vtype {
            b'v' => "perspective",
            b'l' => "parallel",
            b'h' => "hemispherical",
            b'a' => "angular",
            b'c' => "cylindrical",
            b's' => "planisphere",
            _ => "unknown",
        }
    }
}

/// Is this header line a view line (Radiance's isview)? Its first word,
/// without any directory, starts with `VIEW=`, a rendering program's
/// name, or `progname`.
pub fn is_view_line(line: &str, progname: &str) -> bool {
    let first = line.split(|c: char| crate::io::header::is_c_space(c)).next().unwrap_or("");
    if line.starts_with(|c: char| crate::io::header::is_c_space(c)) {
        return false;
    }
    let base = first.rsplit('/').next().unwrap_or(first);
    let names = [progname, "VIEW=", "rpict", "rvu", "rpiece", "rxpiece", "pinterp", "rview"];
    names.iter().any(|n| !n.is_empty() && base.starts_with(n))
}

/// Apply the view lines of a file's header (or of all its lines when it
/// has no empty line), as Radiance's viewfile. `Ok(n)`: n lines held a
/// view; `Err` if the file cannot be opened.
pub fn apply_view_file(path: &str, view: &mut View, progname: &str) -> std::io::Result<usize> {
    let bytes = std::fs::read(path)?;
    let mut n = 0;
    for raw in bytes.split(|&b| b == b'\n') {
        if raw.is_empty() || raw == b"\r" {
            break;
        }
        let line = String::from_utf8_lossy(raw);
        if is_view_line(&line, progname) && view.scan_line(&line) > 0 {
            n += 1;
        }
    }
    Ok(n)
}

/// Fit the resolution to the view aspect (Radiance's normaspect): with
/// `pa` ≤ 1e-6 keep x, y and compute `pa`; else shrink x or y.
pub fn fit_resolution(view_aspect: f64, pa: &mut f64, x: &mut i32, y: &mut i32) {
    if *pa <= FTINY {
        *pa = view_aspect * *x as f64 / *y as f64;
    } else if view_aspect * *x as f64 > *pa * *y as f64 {
        *x = (*y as f64 / view_aspect * *pa + 0.5) as i32;
    } else {
        *y = (*x as f64 * view_aspect / *pa + 0.5) as i32;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A set-up view from a view line (also for the aperture tests).
    pub(super) fn view(line: &str) -> View {
        let mut v = View::default();
        v.scan_line(line);
        v.setup().unwrap();
        v
    }

    #[test]
    fn resolution_fit_examples_from_the_spec() {
        let fit = |line: &str, x: i32, y: i32, pa: f64| {
            let v = view(line);
            let (mut x, mut y, mut pa) = (x, y, pa);
            fit_resolution(v.aspect(), &mut pa, &mut x, &mut y);
            (x, y)
        };
        assert_eq!(fit("", 512, 512, 1.0), (512, 512));
        assert_eq!(fit("-vh 60 -vv 40", 512, 512, 1.0), (512, 323));
        assert_eq!(fit("-vh 60 -vv 40", 16, 8, 1.0), (13, 8));
        assert_eq!(fit("-vtc -vh 360 -vv 90", 1000, 1000, 1.0), (1000, 318));
        assert_eq!(fit("", 4, 4, 2.0), (4, 2));
    }

    #[test]
    fn view_lines_and_printing() {
        let v = view("rview -vtv -vp 2.0 0.25 1.55 -vd 0 2 -0.24 -vu 0 0 3 -vh 72 -vv 56 junk -vx 3");
        assert_eq!(
            v.format(),
            " -vtv -vp 2 0.25 1.55 -vd 0 2 -0.24 -vu 0 0 1 -vh 72 -vv 56 -vo 0 -va 0 -vs 0 -vl 0"
        );
        assert!(is_view_line("VIEW= -vtl", "rpict"));
        assert!(is_view_line("/usr/bin/rpict -vf x", "rpict"));
        assert!(is_view_line("myprog -vth", "myprog"));
        assert!(!is_view_line("oconv -f scene.rad", "rpict"));
        assert!(!is_view_line(" VIEW= -vtl", "rpict"));
        let mut w = View::default();
        assert_eq!(w.scan_line("-vp 1 2 -vh 10"), 1);
        assert_eq!(w.horiz, 10.0);
        assert_eq!(w.vp, Vec3::ZERO);
    }

    #[test]
    fn validation_messages() {
        let err = |line: &str| {
            let mut v = View::default();
            v.scan_line(line);
            v.setup().unwrap_err()
        };
        assert_eq!(err("-vtq"), "unknown view type");
        assert_eq!(err("-vh 180"), "illegal horizontal view size");
        assert_eq!(err("-vtc -vv 180"), "illegal vertical view size");
        assert_eq!(err("-vd 0 0 0"), "zero view direction");
        assert_eq!(err("-vu 0 0 0"), "zero view up vector");
        assert_eq!(err("-vd 0 0 1"), "view up parallel to view direction");
        assert_eq!(err("-vo 2 -va 1"), "illegal fore/aft clipping plane");
        assert!(View { horiz: 360.0, vtype: b'a', ..View::default() }.setup().is_ok());
    }

    #[test]
    fn rays_of_each_type_point_where_they_should() {
        let centre = |t: &str| view(&format!("-vt{t} -vd 0 1 0")).ray(0.5, 0.5).unwrap().dir;
        for t in ["v", "l", "c", "h", "a", "s"] {
            assert!((centre(t) - Vec3::Y).length() < 1e-12, "{t}");
        }
        // Angular fisheye 180°: the right edge looks along +x.
        let a = view("-vta -vh 180 -vv 180");
        assert!((a.ray(1.0, 0.5).unwrap().dir - Vec3::X).length() < 1e-12);
        assert!(a.ray(1.0, 1.0).is_some());
        assert!(view("-vta -vh 360 -vv 360").ray(1.0, 1.0).is_none());
        // Hemispherical: outside the circle there is no ray.
        assert!(view("-vth -vh 180 -vv 180").ray(0.99, 0.99).is_none());
        // Cylindrical 360°: the left edge looks backwards.
        let c = view("-vtc -vh 360 -vv 90");
        assert!((c.ray(0.0, 0.5).unwrap().dir + Vec3::Y).length() < 1e-12);
        // Perspective with an aft plane: the limit grows with the off-axis length.
        let p = view("-vh 90 -vv 90 -va 2");
        let r = p.ray(1.0, 0.5).unwrap();
        assert!((r.rmax - 2.0 * 2f64.sqrt()).abs() < 1e-12);
        // Parallel: origins move across the image, direction stays.
        let l = view("-vtl -vh 4 -vv 2");
        let r = l.ray(1.0, 1.0).unwrap();
        assert!((r.org - Vec3::new(2.0, 0.0, 1.0)).length() < 1e-12);
    }
}
