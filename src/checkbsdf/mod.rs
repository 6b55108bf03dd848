//! checkBSDF: load BSDF XML files and report, per file, the header, the
//! kind of data, each component's Lambertian part, largest directional
//! total and finest resolution, and how far the data break Helmholtz
//! reciprocity (Radiance 6's checkBSDF.c, same output).
//!
//! Reciprocity of a Klems matrix is checked over its patch pairs, at the
//! patch centres. A tensor tree's is checked by sampling hemispheres with
//! a quadtree over the Shirley-Chiu square, refined until a cell is no
//! bigger than the BSDF resolves there, jittered by `drand48` unseeded as
//! Radiance's `frandom()` on Linux, in the same order, so the statistics
//! are the same numbers.

use std::f64::consts::PI;
use std::io::Write;

use crate::bsdf::disk::square_to_disk;
use crate::bsdf::{Bsdf, Component, Distribution, Query};
use crate::io::cformat::{format_f, format_g};
use crate::pkgbsdf::xml::{clip_name, load_header};
use crate::random::Rand48;
use crate::Vec3;

/// What kind of data a BSDF holds (`getBSDFtype`), from the first
/// component of its first distribution among tb, tf, rf, rb.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Matrix,
    Isotropic,
    Anisotropic,
    Lambertian,
}

/// The name of the type checkBSDF prints and the kind of data.
pub fn bsdf_type(sd: &Bsdf) -> (&'static str, Kind) {
    let first = [&sd.tb, &sd.tf, &sd.rf, &sd.rb].into_iter().flatten().next();
    match first.and_then(|d| d.comps.first()) {
        None => ("Pure_Lambertian", Kind::Lambertian),
        Some(Component::Klems(m)) => {
            let name = match m.ninc {
                145 => "Klems_Full",
                73 => "Klems_Half",
                41 => "Klems_Quarter",
                _ => "Unknown_Matrix",
            };
            (name, Kind::Matrix)
        }
        Some(Component::Tree(t)) if t.ndim == 3 => ("Isotropic_Tensor_Tree", Kind::Isotropic),
        Some(Component::Tree(_)) => ("Anisotropic_Tensor_Tree", Kind::Anisotropic),
    }
}

/// The chromaticity of grey (Radiance's default colour), single precision.
const GREY_XY: f32 = 1.0 / 3.0;

/// One line of the component table (`detailComponent`).
fn detail(out: &mut String, name: &str, lamb: f64, df: Option<&Distribution>) {
    let (cx, cy) = (f64::from(GREY_XY), f64::from(GREY_XY));
    let z = f64::from(1.0f32 - GREY_XY - GREY_XY);
    let pct = 100.0 * lamb;
    out.push_str(&format!(
        "{name}\t{:>4} {:>4} {:>4}\t\t",
        format_f(pct * cx / cy, 1),
        format_f(pct, 1),
        format_f(pct * z / cy, 1)
    ));
    match df {
        Some(d) => out.push_str(&format!(
            "{:>5}%\t\t{} deg\n",
            format_f(100.0 * (lamb + d.max_hemi), 1),
            format_f((d.min_proj_sa / PI).sqrt() * (360.0 / PI), 2)
        )),
        // Radiance prints the bare fraction here, not a percentage.
        None => out.push_str(&format!("{:>5}%\t\t180 deg\n", format_f(lamb, 1))),
    }
}

/// Least, largest, sum and count of relative differences.
struct Stats {
    min: f64,
    max: f64,
    sum: f64,
    n: u64,
}

impl Stats {
    fn new() -> Stats {
        Stats { min: 1e10, max: -1e10, sum: 0.0, n: 0 }
    }
    fn add(&mut self, v: f64) {
        self.min = self.min.min(v);
        self.max = self.max.max(v);
        self.sum += v;
        self.n += 1;
    }
}

/// The difference of two values relative to the larger.
fn rdiff(a: f64, b: f64) -> f64 {
    if a > b { (a - b) / (a + crate::FTINY) } else { (b - a) / (b + crate::FTINY) }
}

/// What to do with each direction a hemisphere sampling finds.
#[derive(Clone, Copy)]
enum Visit {
    /// Compare the pair (the direction found and the fixed one).
    Pair,
    /// Sample the reflected hemisphere about the direction found.
    Reflected,
    /// Sample the transmitted hemisphere about it.
    Transmitted,
}

struct Sampler<'a> {
    sd: &'a Bsdf,
    rng: Rand48,
    stats: Stats,
}

impl Sampler<'_> {
    /// Sample the hemisphere on `side` (+1 front, −1 back) over the cell of
    /// the unit square at (`x`, `y`) of size `size`, splitting in four
    /// until a cell is no bigger than the BSDF's resolution at its sample
    /// (`qtSampBSDF`); `v0` is the fixed direction of a pair.
    fn quadtree(&mut self, x: f64, y: f64, size: f64, side: f64, v0: Option<Vec3>, visit: Visit) {
        if size < 0.124 {
            // Radiance's call evaluates its arguments last to first: the
            // y jitter is drawn before the x one.
            let jy = self.rng.next_f64();
            let jx = self.rng.next_f64();
            let (dx, dy) = square_to_disk(x + jx * size, y + jy * size);
            let z2 = 1.0 - dx * dx - dy * dy;
            if z2 <= 0.0 {
                return;
            }
            let v = Vec3::new(dx, dy, side * z2.sqrt());
            let sa = self.sd.size(v, v0, Query::Min)[0];
            if sa >= PI * size * size - crate::FTINY {
                self.visit(v, v0, visit);
                return;
            }
        }
        let h = size * 0.5;
        self.quadtree(x, y, h, side, v0, visit);
        self.quadtree(x + h, y, h, side, v0, visit);
        self.quadtree(x, y + h, h, side, v0, visit);
        self.quadtree(x + h, y + h, h, side, v0, visit);
    }

    fn hemisphere(&mut self, side: f64, v0: Option<Vec3>, visit: Visit) {
        self.quadtree(0.0, 0.0, 1.0, side, v0, visit);
    }

    fn visit(&mut self, v1: Vec3, v0: Option<Vec3>, visit: Visit) {
        match (visit, v0) {
            (Visit::Pair, Some(v0)) => {
                let other = self.sd.eval(v0, v1);
                let this = self.sd.eval(v1, v0);
                self.stats.add(rdiff(this, other));
            }
            // A pair needs its fixed direction; hemisphere samplings
            // always give one, so there is nothing to compare without.
            (Visit::Pair, None) => {}
            (Visit::Reflected, _) => self.hemisphere(if v1.z < 0.0 { -1.0 } else { 1.0 }, Some(v1), Visit::Pair),
            (Visit::Transmitted, _) => self.hemisphere(if v1.z > 0.0 { -1.0 } else { 1.0 }, Some(v1), Visit::Pair),
        }
    }
}

/// Reciprocity over a Klems matrix's patch pairs, at the patch centres.
fn matrix_reciprocity(sd: &Bsdf, m: &crate::bsdf::klems::KlemsMatrix, diffuse: f64, stats: &mut Stats) {
    let diffuse = diffuse / PI;
    for i in (0..m.ninc).rev() {
        let Some(vin) = m.incoming().direction(i, 0.5) else { continue };
        for o in (0..m.nout).rev() {
            let Some(vout) = m.outgoing().direction(o, 0.5) else { continue };
            let fwd = f64::from(m.value(o, i)) + diffuse;
            if fwd <= 1e-4 {
                continue;
            }
            let rev = sd.eval(vout, vin);
            if rev > 1e-4 {
                stats.add(rdiff(fwd, rev));
            }
        }
    }
}

/// One line of the reciprocity table (`checkReciprocity`): `side1` the
/// incident side, `side2` the exiting one (+1 front, −1 back).
fn reciprocity(out: &mut String, name: &str, side1: i32, side2: i32, sd: &Bsdf, kind: Kind, rng: &mut Rand48) {
    let df = if side1 == side2 {
        if side1 > 0 { sd.rf.as_ref() } else { sd.rb.as_ref() }
    } else if sd.tf.is_some() && sd.tb.is_some() {
        sd.tf.as_ref()
    } else {
        None
    };
    let mut s = Sampler { sd, rng: std::mem::take(rng), stats: Stats::new() };
    if let Some(df) = df {
        match (kind, df.comps.first()) {
            (Kind::Matrix, Some(Component::Klems(m))) => {
                let diffuse = match (side1 == side2, side1 > 0) {
                    (true, true) => sd.r_lamb_front,
                    (true, false) => sd.r_lamb_back,
                    (false, true) => sd.t_lamb_front,
                    (false, false) => sd.t_lamb_back,
                };
                matrix_reciprocity(sd, m, diffuse, &mut s.stats);
            }
            (Kind::Isotropic, _) => {
                let step = (df.min_proj_sa / PI).sqrt();
                let mut x = 0.5 * step;
                while x < 1.0 {
                    let vin = Vec3::new(x, 0.0, f64::from(side1) * (1.0 - x * x).sqrt());
                    s.hemisphere(f64::from(side2), Some(vin), Visit::Pair);
                    x += step;
                }
            }
            _ => {
                let visit = if side1 == side2 { Visit::Reflected } else { Visit::Transmitted };
                s.hemisphere(f64::from(side1), None, visit);
            }
        }
    }
    *rng = s.rng;
    let st = s.stats;
    if st.n > 0 {
        let f = |v: f64| format!("{:>5}", format_f(100.0 * v, 1));
        out.push_str(&format!("{name}\t{}\t{}\t{}\n", f(st.min), f(st.sum / st.n as f64), f(st.max)));
    } else {
        out.push_str(&format!("{name}\t  0\t  0\t  0\n"));
    }
}

/// A distribution the library could not read, as `SDreportError` words
/// it (the class, then the detail naming the BSDF).
fn load_error(name: &str, message: &str) -> String {
    let lower = message.to_ascii_lowercase();
    let class = if lower.contains("unsupported") || lower.contains("not built") { "Unsupported feature" } else { "File format error" };
    format!("{class}: BSDF \"{name}\": {message}\n")
}

/// The report on one file, appended to `out`; Err with the message for
/// standard error when it cannot be found or read.
fn check_file(fname: &str, out: &mut String, rng: &mut Rand48) -> Result<(), String> {
    out.push_str("=====================================================\n");
    out.push_str(&format!("File: '{fname}'\n"));
    let name = clip_name(fname);
    let Some(path) = crate::cal::getpath(fname, &crate::cal::raypath()) else {
        return Err(format!("Cannot find file '{fname}'\n"));
    };
    let head = load_header(&path, &name).map_err(|e| e.report())?;
    let bytes = std::fs::read(&path).map_err(|_| format!("File input/output error: Cannot open BSDF \"{path}\"\n"))?;
    let text = String::from_utf8_lossy(&bytes);
    let sd = crate::bsdf::parse_bsdf(&name, &text).map_err(|e| load_error(&name, &e.message))?;
    out.push_str(&format!("Manufacturer: '{}'\n", head.maker));
    out.push_str(&format!("BSDF Name: '{}'\n", head.material));
    let cm = |v: f64| format_g(100.0 * v, 6);
    out.push_str(&format!("Dimensions (W x H x Thickness): {} x {} x {} cm\n", cm(head.dim[0]), cm(head.dim[1]), cm(head.dim[2])));
    let (type_name, kind) = bsdf_type(&sd);
    out.push_str(&format!("Type: {type_name}\n"));
    // Colour data are refused by the loader: what loads is grey.
    out.push_str("Color: 0\n");
    out.push_str(&format!("Has Geometry: {}\n", u8::from(head.mgf.is_some())));
    out.push_str("Component\tLambertian XYZ (%)\tMax. Tot. Dir\tMin. Angle\n");
    detail(out, "Interior Refl", sd.r_lamb_front, sd.rf.as_ref());
    detail(out, "Exterior Refl", sd.r_lamb_back, sd.rb.as_ref());
    detail(out, "Int->Ext Trans", sd.t_lamb_front, sd.tf.as_ref());
    detail(out, "Ext->Int Trans", sd.t_lamb_back, sd.tb.as_ref());
    out.push_str("Component\tReciprocity Error (min avg max %)\n");
    reciprocity(out, "Interior Refl", 1, 1, &sd, kind, rng);
    reciprocity(out, "Exterior Refl", -1, -1, &sd, kind, rng);
    reciprocity(out, "Transmission", -1, 1, &sd, kind, rng);
    Ok(())
}

/// Run checkBSDF with `argv`, writing the report to `stdout`; gives the
/// text for standard error and the exit status. The report of each file
/// is written before the next is read, and a file that fails ends the run.
pub fn run(argv: &[String], stdout: &mut dyn Write) -> (String, i32) {
    let prog = argv.first().map_or("checkBSDF", String::as_str);
    if argv.len() < 2 {
        return (format!("Usage: {prog} bsdf.xml ..\n"), 1);
    }
    let mut rng = Rand48::default();
    for f in &argv[1..] {
        let mut out = String::new();
        let res = check_file(f, &mut out, &mut rng);
        if let Err(e) = stdout.write_all(out.as_bytes()).and_then(|_| stdout.flush()) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                return (String::new(), 1);
            }
            return (format!("{prog}: write error: {e}\n"), 1);
        }
        if let Err(msg) = res {
            return (msg, 1);
        }
    }
    (String::new(), 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn argv(a: &[&str]) -> Vec<String> {
        a.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn usage_and_missing_files() {
        let mut out = Vec::new();
        assert_eq!(run(&argv(&["checkBSDF"]), &mut out), ("Usage: checkBSDF bsdf.xml ..\n".to_string(), 1));
        assert!(out.is_empty());
        let (msg, code) = run(&argv(&["checkBSDF", "/nonexistent/x.xml"]), &mut out);
        assert_eq!((msg.as_str(), code), ("Cannot find file '/nonexistent/x.xml'\n", 1));
        assert_eq!(String::from_utf8(out).unwrap(), "=====================================================\nFile: '/nonexistent/x.xml'\n");
    }

    #[test]
    fn relative_difference_is_symmetric_and_bounded() {
        assert_eq!(rdiff(1.0, 1.0), 0.0);
        assert_eq!(rdiff(2.0, 1.0), rdiff(1.0, 2.0));
        assert!(rdiff(1.0, 0.0) < 1.0 && rdiff(1.0, 0.0) > 0.999);
    }

    #[test]
    fn lambertian_only_is_pure_lambertian_with_no_errors() {
        let sd = Bsdf { r_lamb_front: 0.25, ..Bsdf::default() };
        assert_eq!(bsdf_type(&sd), ("Pure_Lambertian", Kind::Lambertian));
        let mut out = String::new();
        detail(&mut out, "Interior Refl", sd.r_lamb_front, None);
        assert_eq!(out, "Interior Refl\t25.0 25.0 25.0\t\t  0.2%\t\t180 deg\n");
        let mut out = String::new();
        reciprocity(&mut out, "Interior Refl", 1, 1, &sd, Kind::Lambertian, &mut Rand48::default());
        assert_eq!(out, "Interior Refl\t  0\t  0\t  0\n");
    }
}
