//! `genprism material name { - | vfile | N x1 y1 … xN yN } [-l lx ly lz]
//! [-r radius] [-c] [-e]`: a polygon in the xy plane extruded along a
//! vector into a prism, as real genprism prints it.
//!
//! The polygon's vertices come from the command line (N, then N x y
//! pairs), a file, or standard input (`-`). The output is the bottom face
//! `name.b` (vertices as given), the top face `name.t` (reversed, moved by
//! the extrusion vector, default 0 0 1), then one side `name.K` from vertex
//! K to K+1 and a closing one from the last vertex back to the first,
//! unless `-c` says the list already repeats its first vertex. `-e` leaves
//! out both faces. Vertex order and the vector's direction decide which
//! way the surfaces face; there is no option that turns them inward.
//!
//! `-r radius` rounds every edge: each corner is cut back along both of its
//! sides by `radius·a`, where `a = tan(θ/2) = √((1−cos θ)/(1+cos θ))` for
//! the turn angle θ between the sides (negative at a corner that turns the
//! other way), the faces are inset by the radius and lifted by it
//! (`name.b`, `name.t`), the side walls are pulled in by it, cylinders run
//! along the face edges (`name.beK`, `name.teK`) and the vertical edges
//! (`name.eK`), and spheres sit at the convex corners (`name.bcK`,
//! `name.tcK`). A side wall slanted by a sheared extrusion vector is tilted
//! to stay tangent to its edge cylinders: its offset is
//! `((c−1)·u_y, (1−c)·u_x, s)` for the side's unit vector `u`, with `s` the
//! sine of the slant (`(l × u)_z / |l|`, signed by the vector's direction)
//! and `c = √(1−s²)`.

use std::fmt::Write as _;

use crate::error::{Error, Result};
use crate::io::cformat::{c_atoi, c_strtod, format_gw};

use super::{atof, next_arg, next_args, printargs, raw_error};

/// The most vertices genprism takes.
pub const MAX_VERTICES: usize = 1024;

/// Below this, lengths and heights count as zero (Radiance's FTINY).
const FTINY: f64 = 1e-6;

/// A prism to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct PrismSpec {
    pub material: String,
    pub name: String,
    /// The polygon in the xy plane.
    pub vertices: Vec<[f64; 2]>,
    /// The extrusion vector (`-l`); its z is never near zero.
    pub extrusion: [f64; 3],
    /// Corner rounding radius (`-r`); at or below 1e-6 there is none.
    pub radius: f64,
    /// `-c`: the list already ends where it starts, so no closing side.
    pub complete: bool,
    /// Top and bottom faces (cleared by `-e`; `-e` and `-c` each toggle).
    pub ends: bool,
}

fn usage(prog: &str) -> Error {
    raw_error(format!(
        "Usage: {prog} material name {{ - | vfile | N v1 v2 .. vN }} [-l lvect][-r radius][-c][-e]\n"
    ))
}

/// Parse genprism's command line. The vertices are read first, from a
/// file or standard input (`stdin` gives its text) if so asked, and
/// counted, before the options are looked at, as genprism does; a warning
/// about the file goes to `err`. Messages name the program as it was
/// called (`argv[0]`, not its base name), as genprism's do.
pub fn parse_args(
    argv: &[String],
    err: &mut String,
    stdin: impl FnOnce() -> std::io::Result<Vec<u8>>,
) -> Result<PrismSpec> {
    let prog = argv.first().map_or("genprism", String::as_str);
    if argv.len() < 4 {
        return Err(usage(prog));
    }
    let (vertices, mut i) = if argv[3].starts_with(|c: char| c.is_ascii_digit()) {
        // C `atoi`: strtol's long, truncated to an int; the count check
        // doubles it in int arithmetic, so a huge count can wrap and pass.
        let n = c_atoi(&argv[3]) as i32;
        let words = (argv.len() - 3) as i32;
        if words < n.wrapping_mul(2) {
            return Err(usage(prog));
        }
        if n > MAX_VERTICES as i32 {
            return Err(raw_error(format!("{prog}: too many vertices\n")));
        }
        let n = n.max(0) as usize;
        // The check above lets one number be missing, which genprism then
        // reads from past the end of argv (and crashes).
        if argv.len() < 4 + 2 * n {
            return Err(raw_error(format!("{prog}: missing y coordinate of vertex {n}\n")));
        }
        (argv[4..4 + 2 * n].chunks(2).map(|p| [atof(&p[0]), atof(&p[1])]).collect(), 4 + 2 * n)
    } else {
        let (name, text) = if argv[3] == "-" { ("<stdin>", stdin().map(|t| (t, true))) } else { (argv[3].as_str(), read_file(&argv[3])) };
        let (text, whole) = text.map_err(|_| raw_error(format!("{name}: cannot open\n")))?;
        let (v, warning) = read_vertices(&text, whole, name)?;
        err.push_str(warning.as_deref().unwrap_or(""));
        (v, 4)
    };
    if vertices.len() < 3 {
        return Err(raw_error(format!("{prog}: not enough vertices\n")));
    }
    let mut spec = PrismSpec {
        material: argv[1].clone(),
        name: argv[2].clone(),
        vertices,
        extrusion: [0.0, 0.0, 1.0],
        radius: 0.0,
        complete: false,
        ends: true,
    };
    while i < argv.len() {
        let a = argv[i].as_bytes();
        if a.first() != Some(&b'-') {
            return Err(usage(prog));
        }
        match a.get(1) {
            Some(b'l') => {
                let w = next_args(argv, &mut i, 3)?;
                let l = [atof(&w[0]), atof(&w[1]), atof(&w[2])];
                if l[2].abs() <= FTINY || l[2].is_nan() {
                    return Err(raw_error(format!("{prog}: illegal extrusion vector\n")));
                }
                spec.extrusion = l;
            }
            Some(b'r') => spec.radius = atof(next_arg(argv, &mut i)?),
            Some(b'e') => spec.ends = !spec.ends,
            Some(b'c') => spec.complete = !spec.complete,
            _ => return Err(usage(prog)),
        }
        i += 1;
    }
    if spec.radius > FTINY && spec.radius > spec.extrusion[2].abs() {
        return Err(raw_error(format!("{prog}: rounding greater than height\n")));
    }
    Ok(spec)
}

/// A vertex file's bytes, and whether they were all read: a file that
/// opens but cannot be read (a directory) reads as nothing, not as an end.
fn read_file(path: &str) -> std::io::Result<(Vec<u8>, bool)> {
    let mut file = std::fs::File::open(path)?;
    let mut text = Vec::new();
    let whole = std::io::Read::read_to_end(&mut file, &mut text).is_ok();
    Ok((text, whole))
}

/// The x y pairs of a vertex file's text, read as C's `fscanf("%lf %lf")`
/// reads them: up to [`MAX_VERTICES`], stopping at the first word that is
/// not a number. `name` is the file's name in messages. Stopping before
/// the end of the text gives a warning (the first value), or with the
/// list full, the "too many vertices" error; a list of exactly
/// [`MAX_VERTICES`] is full unless its last number ends the text. `whole`
/// is false when reading stopped at an error, which is not an end.
pub fn read_vertices(text: &[u8], whole: bool, name: &str) -> Result<(Vec<[f64; 2]>, Option<String>)> {
    let mut scan = Scanner { text, pos: 0, hit_end: false };
    let mut vertices = Vec::new();
    while let Some(x) = scan.double() {
        let Some(y) = scan.double() else { break };
        vertices.push([x, y]);
        if vertices.len() >= MAX_VERTICES {
            break;
        }
    }
    if scan.hit_end && whole {
        return Ok((vertices, None));
    }
    if vertices.len() >= MAX_VERTICES {
        return Err(raw_error(format!("{name}: too many vertices\n")));
    }
    Ok((vertices, Some(format!("{name}: warning - non-numerical data\n"))))
}

/// Text read as a C stream is by `fscanf`'s `%lf`, remembering whether a
/// read met the end (the stream's end-of-file flag).
struct Scanner<'a> {
    text: &'a [u8],
    pos: usize,
    hit_end: bool,
}

impl Scanner<'_> {
    fn peek(&mut self, at: usize) -> u8 {
        match self.text.get(at) {
            Some(&c) => c,
            None => {
                self.hit_end = true;
                0
            }
        }
    }

    /// One `%lf`: blanks, then the characters glibc's scanf takes as part
    /// of a number (a sign, digits, one point, an exponent after a digit;
    /// hexadecimal after `0x`; `inf`, `infinity`, `nan`),
    /// which must all be a number (`1e+` is not); `None` if none is there.
    fn double(&mut self) -> Option<f64> {
        while crate::io::header::is_c_space(self.peek(self.pos) as char) && self.pos < self.text.len() {
            self.pos += 1;
        }
        let start = self.pos;
        let mut p = start;
        if matches!(self.peek(p), b'+' | b'-') {
            p += 1;
        }
        let lower = |s: &mut Self, q: usize| s.peek(q).to_ascii_lowercase();
        match lower(self, p) {
            b'i' | b'n' => {
                let word: &[u8] = if lower(self, p) == b'i' { b"infinity" } else { b"nan" };
                let mut k = 0;
                while k < word.len() && lower(self, p + k) == word[k] {
                    k += 1;
                }
                // "inf" may stop there; a longer start of "infinity" may not.
                if !(k == word.len() || (word.len() == 8 && k == 3)) {
                    self.pos = p + k;
                    return None;
                }
                // scanf stops after "nan": a "(chars)" strtod takes is
                // left for the next conversion.
                p += k;
            }
            _ => {
                let hex = self.peek(p) == b'0' && lower(self, p + 1) == b'x';
                if hex {
                    p += 2;
                }
                let is_digit = |c: u8| if hex { c.is_ascii_hexdigit() } else { c.is_ascii_digit() };
                let exp_letter = if hex { b'p' } else { b'e' };
                let (mut digit, mut point) = (hex, false);
                loop {
                    let c = self.peek(p);
                    if is_digit(c) {
                        digit = true;
                    } else if c == b'.' && !point {
                        point = true;
                    } else if digit && c.to_ascii_lowercase() == exp_letter {
                        p += 1;
                        if matches!(self.peek(p), b'+' | b'-') {
                            p += 1;
                        }
                        while self.peek(p).is_ascii_digit() {
                            p += 1;
                        }
                        break;
                    } else {
                        break;
                    }
                    p += 1;
                }
            }
        }
        self.pos = p;
        let (v, used) = c_strtod(&self.text[start..p]);
        (used == p - start && used > 0).then_some(v)
    }
}

/// The prism's objects (without the header comment).
pub fn prism_text(spec: &PrismSpec, out: &mut String) -> Result<()> {
    if spec.radius > FTINY {
        let r = Rounding::new(spec)?;
        if spec.ends {
            r.ends(out);
        }
        for (k0, k1) in sides(spec) {
            r.side(k0, k1, out);
        }
    } else {
        if spec.ends {
            plain_ends(spec, out);
        }
        for (k0, k1) in sides(spec) {
            plain_side(spec, k0, k1, out);
        }
    }
    Ok(())
}

/// The sides' vertex pairs: each to the next, then last to first unless
/// the list is complete.
fn sides(spec: &PrismSpec) -> impl Iterator<Item = (usize, usize)> {
    let n = spec.vertices.len();
    let closing = (!spec.complete).then_some((n - 1, 0));
    (0..n - 1).map(|k| (k, k + 1)).chain(closing)
}

/// A row of three coordinates, each `%18.12g` after a tab.
fn point(out: &mut String, p: [f64; 3]) {
    let _ = writeln!(out, "\t{}\t{}\t{}", format_gw(p[0], 18, 12), format_gw(p[1], 18, 12), format_gw(p[2], 18, 12));
}

fn head(out: &mut String, spec: &PrismSpec, kind: &str, suffix: &str, nargs: usize) {
    let _ = write!(out, "\n{} {kind} {}.{suffix}\n0\n0\n{nargs}\n", spec.material, spec.name);
}

fn plain_ends(spec: &PrismSpec, out: &mut String) {
    let n = spec.vertices.len();
    let l = spec.extrusion;
    head(out, spec, "polygon", "b", 3 * n);
    for v in &spec.vertices {
        point(out, [v[0], v[1], 0.0]);
    }
    head(out, spec, "polygon", "t", 3 * n);
    for v in spec.vertices.iter().rev() {
        point(out, [v[0] + l[0], v[1] + l[1], l[2]]);
    }
}

fn plain_side(spec: &PrismSpec, k0: usize, k1: usize, out: &mut String) {
    let (v0, v1, l) = (spec.vertices[k0], spec.vertices[k1], spec.extrusion);
    head(out, spec, "polygon", &(k0 + 1).to_string(), 12);
    point(out, [v0[0], v0[1], 0.0]);
    point(out, [v0[0] + l[0], v0[1] + l[1], l[2]]);
    point(out, [v1[0] + l[0], v1[1] + l[1], l[2]]);
    point(out, [v1[0], v1[1], 0.0]);
}

/// What rounding needs: per vertex k, the unit vector `u[k]` of the side
/// arriving at it (from vertex k−1 to k, pointing back), and the signed
/// trim `a[k]` of its corner.
struct Rounding<'a> {
    spec: &'a PrismSpec,
    u: Vec<[f64; 2]>,
    a: Vec<f64>,
    /// +1 or −1: the sign of the extrusion vector's z.
    dir: f64,
    /// The radius signed by `dir`, which keeps the offsets on the inside
    /// whichever way the prism is extruded.
    r: f64,
    length: f64,
}

impl<'a> Rounding<'a> {
    fn new(spec: &'a PrismSpec) -> Result<Self> {
        let v = &spec.vertices;
        let n = v.len();
        let mut u = Vec::with_capacity(n);
        for k in 0..n {
            let prev = v[(k + n - 1) % n];
            let d = [prev[0] - v[k][0], prev[1] - v[k][1]];
            let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if len <= FTINY {
                return Err(raw_error("Degenerate side in prism\n"));
            }
            u.push([d[0] / len, d[1] / len]);
        }
        // The corner at k lies between side u[k] and side u[k+1]; genprism
        // walks the corners from the last down, and the first one that
        // folds back on itself stops it.
        let mut a = vec![0.0; n];
        for k in (0..n).rev() {
            let (here, next) = (u[k], u[(k + 1) % n]);
            let cos = here[0] * next[0] + here[1] * next[1];
            if 1.0 + cos <= FTINY {
                return Err(raw_error("Overlapping sides in prism\n"));
            }
            // Written so that a NaN (from NaN vertices) goes on, as there.
            if !(1.0 - cos <= 0.0) {
                let trim = ((1.0 - cos) / (1.0 + cos)).sqrt();
                let turn = next[0] * here[1] - next[1] * here[0];
                a[k] = if turn < 0.0 { -trim } else { trim };
            }
        }
        let l = spec.extrusion;
        let dir = if l[2] < 0.0 { -1.0 } else { 1.0 };
        let length = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
        Ok(Rounding { spec, u, a, dir, r: spec.radius * dir, length })
    }

    /// Vertex k moved in by the radius to the corner's centre line, on the
    /// bottom or (moved by the extrusion vector) the top.
    fn inset(&self, k: usize, top: bool) -> [f64; 2] {
        let (v, l, u, a) = (self.spec.vertices[k], self.spec.extrusion, self.u[k], self.a[k]);
        let base = if top { [v[0] + l[0], v[1] + l[1]] } else { v };
        [base[0] + self.r * (a * u[0] - u[1]), base[1] + self.r * (a * u[1] + u[0])]
    }

    /// The faces, then each face's corner spheres and edge cylinders.
    fn ends(&self, out: &mut String) {
        let spec = self.spec;
        let n = spec.vertices.len();
        let lz = spec.extrusion[2];
        head(out, spec, "polygon", "b", 3 * n);
        for k in 0..n {
            let p = self.inset(k, false);
            point(out, [p[0], p[1], 0.0]);
        }
        head(out, spec, "polygon", "t", 3 * n);
        for k in (0..n).rev() {
            let p = self.inset(k, true);
            point(out, [p[0], p[1], lz]);
        }
        for (top, z, tag) in [(false, self.r, 'b'), (true, lz - self.r, 't')] {
            let at = |k: usize| {
                let p = self.inset(k, top);
                [p[0], p[1], z]
            };
            let mut from = at(n - 1);
            for k in 0..n {
                let to = at(k);
                if self.dir * self.a[k] > 0.0 {
                    let _ = writeln!(
                        out,
                        "\n{} sphere {}.{tag}c{}\n0\n0\n4 {} {} {} {}",
                        spec.material,
                        spec.name,
                        k + 1,
                        format_gw(to[0], 18, 12),
                        format_gw(to[1], 18, 12),
                        format_gw(to[2], 18, 12),
                        format_gw(self.dir * self.r, 18, 12)
                    );
                }
                self.cylinder(out, &format!("{tag}e{}", k + 1), from, to);
                from = to;
            }
        }
    }

    fn cylinder(&self, out: &mut String, suffix: &str, p0: [f64; 3], p1: [f64; 3]) {
        head(out, self.spec, "cylinder", suffix, 7);
        point(out, p0);
        point(out, p1);
        let _ = writeln!(out, "\t{}", format_gw(self.dir * self.r, 18, 12));
    }

    /// The side from vertex k0 to k1 (along `u[k1]`), pulled in by the
    /// radius and trimmed at both corners, then the vertical edge cylinder
    /// at k1 if that corner is convex.
    fn side(&self, k0: usize, k1: usize, out: &mut String) {
        let spec = self.spec;
        let (v0, v1, l) = (spec.vertices[k0], spec.vertices[k1], spec.extrusion);
        let u = self.u[k1];
        let r = self.r;
        let s = self.dir * (l[1] * u[0] - l[0] * u[1]) / self.length;
        let t = if s < -FTINY || s > FTINY {
            let c = (1.0 - s * s).sqrt();
            [(c - 1.0) * u[1], (1.0 - c) * u[0], s]
        } else {
            [0.0; 3]
        };
        let (a0, a1) = (self.a[k0], self.a[k1]);
        head(out, spec, "polygon", &(k0 + 1).to_string(), 12);
        let (lo, hi) = (r * (t[2] + 1.0), l[2] + r * (t[2] - 1.0));
        point(out, [v0[0] + r * (t[0] - a0 * u[0]), v0[1] + r * (t[1] - a0 * u[1]), lo]);
        point(out, [v0[0] + l[0] + r * (t[0] - a0 * u[0]), v0[1] + l[1] + r * (t[1] - a0 * u[1]), hi]);
        point(out, [v1[0] + l[0] + r * (t[0] + a1 * u[0]), v1[1] + l[1] + r * (t[1] + a1 * u[1]), hi]);
        point(out, [v1[0] + r * (t[0] + a1 * u[0]), v1[1] + r * (t[1] + a1 * u[1]), lo]);
        if self.dir * a1 < 0.0 {
            return;
        }
        let (b, tp) = (self.inset(k1, false), self.inset(k1, true));
        self.cylinder(out, &format!("e{}", k0 + 1), [b[0], b[1], r], [tp[0], tp[1], l[2] - r]);
    }
}

/// Run genprism into `out`; warnings go to `err`. `stdin` gives the text
/// of standard input when the vertices are read from `-`.
pub fn run_with(
    argv: &[String],
    out: &mut String,
    err: &mut String,
    stdin: impl FnOnce() -> std::io::Result<Vec<u8>>,
) -> Result<()> {
    let spec = parse_args(argv, err, stdin)?;
    let mut text = String::new();
    prism_text(&spec, &mut text)?;
    let _ = writeln!(out, "# {}", printargs(argv));
    out.push_str(&text);
    Ok(())
}

/// Run genprism into `out`, reading standard input for `-`.
pub fn run(argv: &[String], out: &mut String, err: &mut String) -> Result<()> {
    run_with(argv, out, err, || {
        let mut text = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut text).map(|_| text)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generators::test_args as args;

    fn prism(line: &str) -> Result<String> {
        let (mut out, mut err) = (String::new(), String::new());
        run_with(&args(line), &mut out, &mut err, || Ok(Vec::new()))?;
        assert!(err.is_empty(), "{err}");
        Ok(out)
    }

    #[test]
    fn unit_triangle() {
        let out = prism("genprism m p 3 0 0 1 0 0 1").unwrap();
        let want = "# genprism m p 3 0 0 1 0 0 1\n\nm polygon p.b\n0\n0\n9\n\
\t                 0\t                 0\t                 0\n\
\t                 1\t                 0\t                 0\n\
\t                 0\t                 1\t                 0\n";
        assert!(out.starts_with(want), "{out}");
        assert!(out.contains("\nm polygon p.t\n0\n0\n9\n\t                 0\t                 1\t                 1\n"));
        assert_eq!(out.matches(" polygon ").count(), 5);
        assert!(out.ends_with("m polygon p.3\n0\n0\n12\n\t                 0\t                 1\t                 0\n\
\t                 0\t                 1\t                 1\n\t                 0\t                 0\t                 1\n\
\t                 0\t                 0\t                 0\n"));
        // -c drops the closing side, -e the faces.
        let out = prism("genprism m p 3 0 0 1 0 0 1 -c -e").unwrap();
        assert_eq!(out.matches(" polygon ").count(), 2);
        assert!(!out.contains("p.b") && !out.contains("p.3"));
        // Both toggle.
        assert_eq!(prism("genprism m p 3 0 0 1 0 0 1 -e -e").unwrap().matches(" polygon ").count(), 5);
    }

    #[test]
    fn rounded_square() {
        // Clockwise seen from above, extruded up: the sides face out and
        // all four corners are convex.
        let out = prism("genprism m s 4 0 0 0 2 2 2 2 0 -r .5 -l 0 0 3").unwrap();
        assert_eq!(out.matches(" sphere ").count(), 8);
        assert_eq!(out.matches(" cylinder ").count(), 12);
        assert_eq!(out.matches(" polygon ").count(), 6);
        // The first corner (0,0) is inset to (.5,.5): u[0] points back
        // along the closing side, (1,0), and a = tan(45°) = 1.
        assert!(out.contains("\nm sphere s.bc1\n0\n0\n4                0.5                0.5                0.5                0.5\n"), "{out}");
        assert!(out.contains("\nm cylinder s.e1\n0\n0\n7\n\t               0.5\t               1.5\t               0.5\n\
\t               0.5\t               1.5\t               2.5\n\t               0.5\n"));
        // The other way round the corners are concave: no spheres, and
        // no vertical edges.
        let inside = prism("genprism m s 4 0 0 2 0 2 2 0 2 -r .5 -l 0 0 3").unwrap();
        assert_eq!((inside.matches(" sphere ").count(), inside.matches(" cylinder ").count()), (0, 8));
        // Extruded downwards, that order faces out again, and the radius is
        // printed positive.
        let down = prism("genprism m s 4 0 0 2 0 2 2 0 2 -r .5 -l 0 0 -3").unwrap();
        assert_eq!((down.matches(" sphere ").count(), down.matches(" cylinder ").count()), (8, 12));
        assert!(down.contains("\nm cylinder s.e1\n0\n0\n7\n\t               1.5\t               0.5\t              -0.5\n\
\t               1.5\t               0.5\t              -2.5\n\t               0.5\n"));
    }

    #[test]
    fn concave_corner_has_no_sphere() {
        // An L, clockwise: five convex corners and one concave.
        let out = prism("genprism m l 6 0 0 0 2 1 2 1 1 2 1 2 0 -r .1").unwrap();
        assert_eq!(out.matches(" sphere ").count(), 10);
        assert_eq!(out.matches(" cylinder ").count(), 6 + 6 + 5);
    }

    #[test]
    fn command_line_errors() {
        let msg = |l: &str| prism(l).unwrap_err().message;
        for bad in [
            "genprism m p",
            "genprism m p 3 0 0 1 0",
            "genprism m p 3000000000",
            "genprism m p 3 0 0 1 0 0 1 x",
            "genprism m p 3 0 0 1 0 0 1 -q",
            "genprism m p 3 0 0 1 0 0 1 -",
        ] {
            assert!(msg(bad).starts_with("Usage: genprism material name { - | vfile"), "{bad}");
        }
        assert_eq!(msg("genprism m p 2000000000"), "genprism: too many vertices\n");
        assert_eq!(msg("genprism m p 2 0 0 1 1"), "genprism: not enough vertices\n");
        assert_eq!(msg("genprism m p 0"), "genprism: not enough vertices\n");
        assert_eq!(msg("genprism m p 3 0 0 1 0 0 1 -l 1 1 0"), "genprism: illegal extrusion vector\n");
        assert_eq!(msg("genprism m p 3 0 0 1 0 0 1 -l 1 1 0 -q"), "genprism: illegal extrusion vector\n");
        assert_eq!(msg("genprism m p 3 0 0 1 0 0 1 -r 2"), "genprism: rounding greater than height\n");
        assert!(prism("genprism m p 3 0 0 1 0 0 1 -r 1").is_ok());
        assert!(prism("genprism m p 3 0 0 1 0 0 1 -r -5").is_ok());
        assert_eq!(msg("genprism m p 3 0 0 1 0 1 0 -r .1"), "Degenerate side in prism\n");
        assert_eq!(msg("genprism m p 3 0 0 1 0 2 0 -r .1"), "Overlapping sides in prism\n");
        // Where real genprism reads past the end of its arguments (and crashes).
        assert_eq!(msg("genprism m p 3 0 0 1 0 0"), "genprism: missing y coordinate of vertex 3\n");
        assert!(msg("genprism m p 3 0 0 1 0 0 1 -l 1 2").contains("missing argument for '-l'"));
        assert!(msg("genprism m p 3 0 0 1 0 0 1 -r").contains("missing argument for '-r'"));
    }

    #[test]
    fn vertex_files_read_as_fscanf_reads() {
        let read = |t: &str| read_vertices(t.as_bytes(), true, "f").unwrap();
        assert_eq!(read("0 0\n1 0\n0 1\n"), (vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], None));
        // An odd number out at the end is dropped silently.
        assert_eq!(read("0 0 1 0 0 1 5").0.len(), 3);
        assert_eq!(read("0 0 1 0 0 1 1e").1, None);
        let warned = |t: &str| read(t).1 == Some("f: warning - non-numerical data\n".into());
        assert!(warned("0 0 1 0 0 1 x"));
        assert!(warned("0 0 1 0 0 1 1ex"));
        assert!(warned("0 0 1 0 0 1 1e+ 2"));
        assert!(warned("0 0 1 0 0 1 infin 2"));
        assert_eq!(read("0x1p3 -.5e1 inf nan .5 INFINITY").0.len(), 3);
        assert!(warned("0 0 1 0 nan(q) 1"));
        assert_eq!(read("0x1p3 -.5e1 inf").0[0], [8.0, -5.0]);
        // A full list: too many unless its last number ends the file.
        let full: String = (0..MAX_VERTICES).map(|k| format!("{k} 0\n")).collect();
        let e = read_vertices(full.as_bytes(), true, "f").unwrap_err();
        assert_eq!(e.message, "f: too many vertices\n");
        assert_eq!(read(full.trim_end()).0.len(), MAX_VERTICES);
        assert!(read_vertices(format!("{full}1 1").as_bytes(), true, "f").is_err());
        // Reading stopped by an error is no end of file.
        assert!(read_vertices(b"0 0 1 0 0 1", false, "f").unwrap().1.is_some());
    }

    #[test]
    fn stdin_and_files() {
        let (mut out, mut err) = (String::new(), String::new());
        run_with(&args("genprism m p - -l 0 0 2"), &mut out, &mut err, || Ok(b"0 0 1 0 0 1 z".to_vec())).unwrap();
        assert_eq!(err, "<stdin>: warning - non-numerical data\n");
        assert!(out.starts_with("# genprism m p - -l 0 0 2\n"));
        let e = run_with(&args("genprism m p - "), &mut out, &mut err, || Ok(b"0 0 1 0".to_vec())).unwrap_err();
        assert_eq!(e.message, "genprism: not enough vertices\n");
        // The file is read, and its vertices counted, before any option.
        let e = prism("genprism m p /nonexistent/v.txt -q").unwrap_err();
        assert_eq!(e.message, "/nonexistent/v.txt: cannot open\n");
        let e = run_with(&args("genprism m p - -q"), &mut out, &mut err, || Ok(b"0 0 1 0".to_vec())).unwrap_err();
        assert_eq!(e.message, "genprism: not enough vertices\n");
    }
}
