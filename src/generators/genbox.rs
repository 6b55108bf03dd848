//! `genbox material name xsize ysize zsize [-i] [-b bevel | -r round]`:
//! a box of six polygons with outward normals (`-i` inward), beveled edges
//! and corners (`-b`), or edges rounded by cylinders and corners by spheres
//! (`-r`), named `name.<vertex letters>` as real genbox names them.
//!
//! Vertices are numbered by bits: bit 0/1/2 set means the far side in
//! x/y/z, and bit 3/4/5 moves that coordinate in by the bevel.

use std::fmt::Write as _;

use crate::error::{Error, Result};
use crate::io::cformat::format_gw;

use super::{atof, atoi, base_name, printargs, raw_error};

/// The letters genbox names vertices with.
const LETTERS: &[u8] = b"0123456789._ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";

/// A box to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxSpec {
    pub material: String,
    pub name: String,
    pub size: [f64; 3],
    /// Inward normals.
    pub inverted: bool,
    pub bevel: f64,
    pub rounded: bool,
}

struct Writer<'a> {
    spec: &'a BoxSpec,
    out: &'a mut String,
}

impl Writer<'_> {
    fn coordinate(&self, v: u32, axis: usize) -> f64 {
        let far = ((v >> axis) & 1 == 1) ^ self.spec.inverted;
        let s = self.spec.size[axis];
        if (v >> axis) & 0o10 != 0 {
            if far { s - self.spec.bevel } else { self.spec.bevel }
        } else if far {
            s
        } else {
            0.0
        }
    }

    fn vertex(&mut self, v: u32) {
        for axis in 0..3 {
            let c = self.coordinate(v, axis);
            let _ = write!(self.out, "\t{}", format_gw(c, 18, 12));
        }
        self.out.push('\n');
    }

    fn name(&self, vs: &[u32]) -> String {
        let letters: String = vs.iter().map(|&v| LETTERS[v as usize] as char).collect();
        format!("{}.{letters}", self.spec.name)
    }

    fn side(&mut self, a: u32, b: u32, c: u32, d: u32) {
        let _ = write!(self.out, "\n{} polygon {}\n0\n0\n12\n", self.spec.material, self.name(&[a, b, c, d]));
        for v in [a, b, c, d] {
            self.vertex(v);
        }
    }

    fn corner(&mut self, a: u32, b: u32, c: u32) {
        let _ = write!(self.out, "\n{} polygon {}\n0\n0\n9\n", self.spec.material, self.name(&[a, b, c]));
        for v in [a, b, c] {
            self.vertex(v);
        }
    }

    fn cylinder(&mut self, v0: u32, v1: u32) {
        let _ = write!(self.out, "\n{} cylinder {}\n0\n0\n7\n", self.spec.material, self.name(&[v0, v1]));
        self.vertex(v0);
        self.vertex(v1);
        let _ = writeln!(self.out, "\t{}", format_gw(self.spec.bevel, 18, 12));
    }

    fn sphere(&mut self, v: u32) {
        let _ = write!(self.out, "\n{} sphere {}\n0\n0\n4\n", self.spec.material, self.name(&[v]));
        self.vertex(v);
        let _ = writeln!(self.out, "\t{}", format_gw(self.spec.bevel, 18, 12));
    }
}

/// The box's objects (without the header comment).
pub fn box_text(spec: &BoxSpec, out: &mut String) {
    let mut w = Writer { spec, out };
    let beveled = spec.bevel > 0.0;
    if beveled {
        for [a, b, c, d] in [
            [0o51, 0o55, 0o54, 0o50], [0o64, 0o66, 0o62, 0o60], [0o32, 0o33, 0o31, 0o30],
            [0o53, 0o52, 0o56, 0o57], [0o65, 0o61, 0o63, 0o67], [0o36, 0o34, 0o35, 0o37],
        ] {
            w.side(a, b, c, d);
        }
    }
    if beveled && !spec.rounded {
        for [a, b, c, d] in [
            [0o31, 0o51, 0o50, 0o30], [0o60, 0o62, 0o32, 0o30], [0o50, 0o54, 0o64, 0o60],
            [0o34, 0o36, 0o66, 0o64], [0o37, 0o57, 0o56, 0o36], [0o52, 0o62, 0o66, 0o56],
            [0o52, 0o53, 0o33, 0o32], [0o57, 0o67, 0o63, 0o53], [0o61, 0o31, 0o33, 0o63],
            [0o65, 0o67, 0o37, 0o35], [0o55, 0o51, 0o61, 0o65], [0o34, 0o54, 0o55, 0o35],
        ] {
            w.side(a, b, c, d);
        }
        for [a, b, c] in [
            [0o30, 0o50, 0o60], [0o51, 0o31, 0o61], [0o32, 0o62, 0o52], [0o64, 0o54, 0o34],
            [0o36, 0o56, 0o66], [0o65, 0o35, 0o55], [0o53, 0o63, 0o33], [0o37, 0o67, 0o57],
        ] {
            w.corner(a, b, c);
        }
    }
    if beveled && spec.rounded {
        for [a, b] in [
            [0o70, 0o71], [0o70, 0o74], [0o70, 0o72], [0o73, 0o71], [0o73, 0o72], [0o73, 0o77],
            [0o75, 0o71], [0o75, 0o74], [0o75, 0o77], [0o76, 0o72], [0o76, 0o74], [0o76, 0o77],
        ] {
            w.cylinder(a, b);
        }
        for v in 0o70..=0o77 {
            w.sphere(v);
        }
    }
    if !beveled {
        for [a, b, c, d] in [[1, 5, 4, 0], [4, 6, 2, 0], [2, 3, 1, 0], [3, 2, 6, 7], [5, 1, 3, 7], [6, 4, 5, 7]] {
            w.side(a, b, c, d);
        }
    }
}

fn usage(prog: &str) -> Error {
    raw_error(format!(
        "Usage: {prog} material name xsize ysize zsize [-i] [-b bevel | -r round [-n nsegs][-s]] [-o]\n"
    ))
}

/// Parse genbox's command line.
pub fn parse_args(argv: &[String]) -> Result<BoxSpec> {
    let prog = argv.first().map_or("genbox", String::as_str);
    if argv.len() < 6 {
        return Err(usage(prog));
    }
    let size = [atof(&argv[3]), atof(&argv[4]), atof(&argv[5])];
    if size.iter().any(|&s| s <= 0.0 || s.is_nan()) {
        return Err(usage(prog));
    }
    let mut spec = BoxSpec {
        material: argv[1].clone(),
        name: argv[2].clone(),
        size,
        inverted: false,
        bevel: 0.0,
        rounded: false,
    };
    let (mut segments, mut obj, mut smooth) = (1, false, false);
    let mut i = 6;
    while i < argv.len() {
        let a = argv[i].as_bytes();
        if a.first() != Some(&b'-') {
            return Err(usage(prog));
        }
        match a.get(1) {
            Some(b'o') => obj = true,
            Some(b'i') => spec.inverted = true,
            Some(b's') => smooth = true,
            Some(&c @ (b'r' | b'b')) => {
                spec.rounded |= c == b'r';
                i += 1;
                spec.bevel = argv.get(i).map_or(0.0, |s| atof(s));
                if spec.bevel <= 0.0 || spec.bevel.is_nan() {
                    return Err(usage(prog));
                }
            }
            Some(b'n') => {
                i += 1;
                segments = argv.get(i).map_or(0, |s| atoi(s));
                if segments <= 0 {
                    return Err(usage(prog));
                }
            }
            _ => return Err(usage(prog)),
        }
        i += 1;
    }
    if (obj || spec.inverted) && segments == 1 {
        segments = 32;
    }
    // Real genbox meshes rounded edges of more than one segment (and any
    // -o output) through its .OBJ writer; we make only the native form.
    let _ = smooth;
    if obj || (spec.rounded && segments > 1) {
        return Err(Error::unsupported(format!(
            "{}: segmented rounding (-r with -n above 1, or with -i) and .OBJ output (-o) are not supported\n",
            base_name(prog)
        )));
    }
    Ok(spec)
}

/// Run genbox into `out`.
pub fn run(argv: &[String], out: &mut String) -> Result<()> {
    let spec = parse_args(argv)?;
    let _ = writeln!(out, "# {}", printargs(argv));
    box_text(&spec, out);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generators::test_args as args;

    #[test]
    fn unit_box_faces() {
        let mut out = String::new();
        run(&args("genbox m b 1 2 3"), &mut out).unwrap();
        assert!(out.starts_with("# genbox m b 1 2 3\n\nm polygon b.1540\n0\n0\n12\n"));
        assert_eq!(out.matches(" polygon ").count(), 6);
        assert!(out.contains("\t                 1\t                 2\t                 3\n"));
        let mut inv = String::new();
        run(&args("genbox m b 1 2 3 -i"), &mut inv).unwrap();
        // Inverted: every coordinate flips to the other side.
        assert!(inv.contains("m polygon b.1540\n0\n0\n12\n\t                 0\t                 2\t                 3\n"));
    }

    #[test]
    fn bevels_and_rounds() {
        let mut out = String::new();
        run(&args("genbox m b 1 1 1 -b .1"), &mut out).unwrap();
        assert_eq!(out.matches(" polygon ").count(), 26);
        let mut out = String::new();
        run(&args("genbox m b 1 1 1 -r .1"), &mut out).unwrap();
        assert_eq!((out.matches(" cylinder ").count(), out.matches(" sphere ").count()), (12, 8));
        assert!(out.contains("m sphere b.w\n"));
    }

    #[test]
    fn refusals() {
        for bad in ["genbox m b 1 1", "genbox m b 1 0 1", "genbox m b 1 1 1 x", "genbox m b 1 1 1 -b 0", "genbox m b 1 1 1 -q"] {
            assert!(parse_args(&args(bad)).unwrap_err().message.starts_with("Usage: genbox "), "{bad}");
        }
        assert!(parse_args(&args("genbox m b 1 1 1 -r .1 -i")).is_err());
        assert!(parse_args(&args("genbox m b 1 1 1 -b .1 -i")).is_ok());
    }
}
