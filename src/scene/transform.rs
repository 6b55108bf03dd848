//! Radiance transform arguments (`-t x y z`, `-rx|-ry|-rz deg`, `-s f`,
//! `-mx|-my|-mz`, `-i n`) turned into a 4×4 matrix with its scale
//! (`scene-language.md` §5.2, §4.7).
//!
//! Matrices follow Radiance's row-vector convention: a point p maps to
//! p·M, the translation sits in the last row, and a transform given first
//! is applied first. `xform` uses the forward transform; patterns and
//! instances map world data back with the inverse.

use crate::io::octree::atof;
use crate::scene::words::{parse_int, parse_real};
use crate::Vec3;

/// A 4×4 matrix in Radiance's row-vector convention.
pub type Mat4 = [[f64; 4]; 4];

const IDENTITY: Mat4 = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// `a·b`, summed in Radiance's order.
pub fn mat_mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut r = [[0.0; 4]; 4];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] + a[i][3] * b[3][j];
        }
    }
    r
}

/// A transform: the matrix and its uniform scale (negative when the
/// transform mirrors).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub m: Mat4,
    pub scale: f64,
}

impl Default for Transform {
    fn default() -> Transform {
        Transform::identity()
    }
}

impl Transform {
    pub fn identity() -> Transform {
        Transform { m: IDENTITY, scale: 1.0 }
    }

    /// This transform followed by `then`.
    pub fn then(&self, then: &Transform) -> Transform {
        Transform { m: mat_mul(&self.m, &then.m), scale: self.scale * then.scale }
    }

    /// A point, translation included (Radiance's `multp3`).
    pub fn point(&self, p: Vec3) -> Vec3 {
        let m = &self.m;
        Vec3::new(
            p.x * m[0][0] + p.y * m[1][0] + p.z * m[2][0] + m[3][0],
            p.x * m[0][1] + p.y * m[1][1] + p.z * m[2][1] + m[3][1],
            p.x * m[0][2] + p.y * m[1][2] + p.z * m[2][2] + m[3][2],
        )
    }

    /// A direction: rotated and scaled, not translated nor renormalised
    /// (Radiance's `multv3`).
    pub fn vector(&self, v: Vec3) -> Vec3 {
        let m = &self.m;
        Vec3::new(
            v.x * m[0][0] + v.y * m[1][0] + v.z * m[2][0],
            v.x * m[0][1] + v.y * m[1][1] + v.z * m[2][1],
            v.x * m[0][2] + v.y * m[1][2] + v.z * m[2][2],
        )
    }

    /// Does the transform mirror space (negative scale)?
    pub fn mirrors(&self) -> bool {
        self.scale < 0.0
    }
}

/// A transform and its inverse, from the same argument list.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FullTransform {
    /// Object (function) space to world.
    pub forward: Transform,
    /// World to object space.
    pub inverse: Transform,
}

/// Does `word` start a transform (`-t`, `-s`, `-i`, `-rx…`, `-mx…`)?
pub fn is_xf_option(word: &str) -> bool {
    matches!(word, "-t" | "-s" | "-i" | "-rx" | "-ry" | "-rz" | "-mx" | "-my" | "-mz")
}

/// A real argument as Radiance's `badarg` "f" accepts it: float syntax,
/// trailing white space allowed.
fn is_real_arg(s: &str) -> bool {
    parse_real(s.trim_end_matches([' ', '\t', '\r', '\n']).as_bytes()).is_some()
}

fn is_int_arg(s: &str) -> bool {
    parse_int(s.trim_end_matches([' ', '\t', '\r', '\n']).as_bytes()).is_some()
}

/// C `atoi` of an argument that has integer syntax.
fn atoi(s: &str) -> i64 {
    i64::from(crate::options::args::atoi(s.trim_matches([' ', '\t', '\r', '\n'])))
}

fn rotation(axis: u8, degrees: f64) -> Mat4 {
    let a = (std::f64::consts::PI / 180.0) * degrees;
    let (s, c) = (a.sin(), a.cos());
    let mut m = IDENTITY;
    let (i, j) = match axis {
        b'x' => (1, 2),
        b'y' => (2, 0),
        _ => (0, 1),
    };
    m[i][i] = c;
    m[j][j] = c;
    m[i][j] = s;
    m[j][i] = -s;
    m
}

/// One parsed step of a transform list.
enum Step {
    Matrix(Mat4, f64),
    Repeat(i64),
}

/// Read the transform options at the start of `args` the way Radiance's
/// `xf` does: stop at the first word that is not a well-formed transform
/// option (or at `-s 0`). Gives the steps and how many words they took.
fn steps<S: AsRef<str>>(args: &[S], inverse: bool) -> (Vec<Step>, usize) {
    let mut out = Vec::new();
    let mut i = 0;
    let word = |k: usize| args.get(k).map(|s| s.as_ref());
    let reals_follow = |i: usize, n: usize| (1..=n).all(|k| word(i + k).is_some_and(is_real_arg));
    let sign = if inverse { -1.0 } else { 1.0 };
    while let Some(w) = word(i) {
        let b = w.as_bytes();
        if b.first() != Some(&b'-') {
            break;
        }
        let mut m = IDENTITY;
        let mut sca = 1.0;
        match (b.get(1), b.get(2), b.get(3)) {
            (Some(b't'), None, _) if reals_follow(i, 3) => {
                for k in 0..3 {
                    m[3][k] = sign * atof(args[i + 1 + k].as_ref());
                }
                i += 3;
            }
            (Some(b'r'), Some(&a @ (b'x' | b'y' | b'z')), None) if reals_follow(i, 1) => {
                m = rotation(a, sign * atof(args[i + 1].as_ref()));
                i += 1;
            }
            (Some(b's'), None, _) if reals_follow(i, 1) => {
                let f = atof(args[i + 1].as_ref());
                if f == 0.0 {
                    break;
                }
                let f = if inverse { 1.0 / f } else { f };
                for k in 0..3 {
                    m[k][k] = f;
                }
                sca = f;
                i += 1;
            }
            (Some(b'm'), Some(&a @ (b'x' | b'y' | b'z')), None) => {
                let k = (a - b'x') as usize;
                m[k][k] = -1.0;
                sca = -1.0;
            }
            (Some(b'i'), None, _) if word(i + 1).is_some_and(is_int_arg) => {
                out.push(Step::Repeat(atoi(args[i + 1].as_ref())));
                i += 2;
                continue;
            }
            _ => break,
        }
        out.push(Step::Matrix(m, sca));
        i += 1;
    }
    (out, i)
}

/// Combine parsed steps as Radiance's `xf` (forward: each matrix after
/// the ones before) or `invxf` (inverse: each inverted matrix before).
fn combine(steps: Vec<Step>, inverse: bool) -> Transform {
    let join = |a: &Transform, b: &Transform| if inverse { b.then(a) } else { a.then(b) };
    let mut total = Transform::identity();
    let mut group = Transform::identity();
    let mut count = 1;
    let flush = |total: &mut Transform, group: &Transform, count: i64| {
        for _ in 0..count.max(0) {
            *total = join(total, group);
        }
    };
    for s in steps {
        match s {
            Step::Matrix(m, scale) => group = join(&group, &Transform { m, scale }),
            Step::Repeat(n) => {
                flush(&mut total, &group, count);
                count = n;
                group = Transform::identity();
            }
        }
    }
    flush(&mut total, &group, count);
    total
}

/// The forward transform of the options at the start of `args`, and how
/// many words it used (the rest are not transform options).
pub fn parse<S: AsRef<str>>(args: &[S]) -> (Transform, usize) {
    let (steps, used) = steps(args, false);
    (combine(steps, false), used)
}

/// The inverse of what [`parse`] gives for the same arguments, built as
/// Radiance's `invxf` builds it (inverted steps in reverse order).
pub fn parse_inverse<S: AsRef<str>>(args: &[S]) -> (Transform, usize) {
    let (steps, used) = steps(args, true);
    (combine(steps, true), used)
}

/// Both directions, and how many words the transform used.
pub fn parse_full<S: AsRef<str>>(args: &[S]) -> (FullTransform, usize) {
    let (forward, used) = parse(args);
    let (inverse, _) = parse_inverse(args);
    (FullTransform { forward, inverse }, used)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-12
    }

    #[test]
    fn order_and_conventions() {
        let (t, n) = parse(&["-rz", "90", "-t", "1", "0", "0", "file"]);
        assert_eq!(n, 6);
        // (1,0,0) turns to (0,1,0) counter-clockwise, then moves by x.
        assert!(close(t.point(Vec3::X), Vec3::new(1.0, 1.0, 0.0)));
        assert!(close(t.vector(Vec3::X), Vec3::Y));
        let (t, _) = parse(&["-rx", "90"]);
        assert!(close(t.vector(Vec3::Y), Vec3::Z));
        let (t, _) = parse(&["-ry", "90"]);
        assert!(close(t.vector(Vec3::Z), Vec3::X));
    }

    #[test]
    fn scale_mirror_and_repeat() {
        let (t, _) = parse(&["-s", "2", "-mx"]);
        assert_eq!(t.scale, -2.0);
        assert!(t.mirrors());
        assert!(close(t.point(Vec3::new(1.0, 1.0, 1.0)), Vec3::new(-2.0, 2.0, 2.0)));
        let (t, n) = parse(&["-i", "3", "-t", "1", "0", "0", "-i", "0", "-s", "5"]);
        assert_eq!(n, 10);
        assert!(close(t.point(Vec3::ZERO), Vec3::new(3.0, 0.0, 0.0)));
        assert_eq!(t.scale, 1.0);
    }

    #[test]
    fn stops_where_radiance_stops() {
        assert_eq!(parse(&["-s", "0", "-t", "1", "1", "1"]).1, 0);
        assert_eq!(parse(&["-t", "1", "x", "1"]).1, 0);
        assert_eq!(parse(&["-tx", "1", "1", "1"]).1, 0);
        assert_eq!(parse(&["-t", "1", "1"]).1, 0);
        assert_eq!(parse(&["-mx", "-n", "a"]).1, 1);
        assert_eq!(parse(&["-i", "1.5"]).1, 0);
        assert!(is_xf_option("-rz") && !is_xf_option("-rw") && !is_xf_option("-n"));
    }

    #[test]
    fn inverse_undoes_forward() {
        let args = ["-rz", "30", "-t", "1", "2", "3", "-s", "2", "-my", "-i", "2", "-rx", "10"];
        let (f, _) = parse_full(&args);
        let p = Vec3::new(0.3, -0.7, 2.0);
        assert!(close(f.inverse.point(f.forward.point(p)), p));
        assert!((f.forward.scale * f.inverse.scale - 1.0).abs() < 1e-15);
    }
}
