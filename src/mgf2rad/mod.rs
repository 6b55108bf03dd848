//! `mgf2rad [-s][-g dist][-e mult][-m matf] [file.mgf ..]`: MGF to Radiance
//! scene text, as Radiance's mgf2rad writes it.
//!
//! Spheres, cylinders, cones and rings become Radiance's own primitives
//! (negative radii: bubbles, tubes, cups), faces become polygons, or Phong
//! triangles when their vertices carry normals that bend, and materials
//! are written when first used after a change ([`material`]). Output
//! objects are named from the enclosing `o` names (the innermost four,
//! joined with dots) and a running count per primitive kind: `f1`, `s2`,
//! `cy3`, `c4`, `r5`, `t6`. `-s` writes spectra, `-g` turns emitters into
//! glows of that distance, `-e` multiplies emission, `-m` appends the
//! materials to another file.

pub mod material;

use std::io::Write;

use crate::io::cformat::format_gw;
use crate::mgf::parser::State;
use crate::mgf::words::{atof, is_flt};
use crate::mgf::{Handler, MgError, Reader};
use crate::wavefront::{flat_tri, Flatness};
use crate::Vec3;
use material::{MaterialWriter, FHUGE};

/// The command line's settings.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Options {
    pub spectra: bool,
    pub glow_dist: Option<f64>,
    pub emult: Option<f64>,
    pub material_file: Option<String>,
}

/// A failure to report: the text for standard error and the exit code.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Failure {
    pub message: String,
    pub code: i32,
}

/// The converter: the handler of the geometry entities.
#[derive(Default)]
struct Converter {
    out: Vec<u8>,
    /// Materials going to the `-m` file.
    mat_out: Option<Vec<u8>>,
    writer: MaterialWriter,
    counts: Counts,
}

#[derive(Default)]
struct Counts {
    cones: u64,
    cyls: u64,
    sphs: u64,
    rings: u64,
    faces: u64,
    tris: u64,
}

fn g(v: f64) -> String {
    format_gw(v, 18, 12)
}

fn putv(out: &mut Vec<u8>, v: Vec3) {
    out.extend_from_slice(format!("{} {} {}\n", g(v.x), g(v.y), g(v.z)).as_bytes());
}

/// The output name prefix: the innermost four object names, each followed
/// by a dot, as many as fit in 63 bytes.
fn object_prefix(st: &State) -> String {
    let names = &st.ctx.objects;
    let mut s = String::new();
    for n in &names[names.len().saturating_sub(4)..] {
        if s.len() + n.len() >= 63 {
            break;
        }
        s.push_str(n);
        s.push('.');
    }
    s
}

fn is_zero(v: Vec3) -> bool {
    v.dot(v) <= crate::FTINY * crate::FTINY
}

impl Converter {
    /// The current material's name, its definition written first if it
    /// changed since last used.
    fn material(&mut self, st: &mut State) -> Result<String, MgError> {
        let name = st.ctx.materials.current.clone().unwrap_or_else(|| "mat".into());
        let ctx = &mut st.ctx;
        let m = ctx.materials.current_mut();
        if m.clock == 0 {
            return Ok(name);
        }
        m.clock = 0;
        let out = self.mat_out.as_mut().unwrap_or(&mut self.out);
        if self.writer.write(out, &name, m, &mut ctx.rng) { Ok(name) } else { Err(MgError::BadMat) }
    }

    fn vertex(st: &State, name: &str) -> Result<crate::mgf::context::Vertex, MgError> {
        st.ctx.vertex_named(name).ok_or(MgError::Undef)
    }

    fn put(&mut self, s: String) {
        self.out.extend_from_slice(s.as_bytes());
    }

    fn cone(&mut self, st: &mut State, av: &[&str]) -> Result<(), MgError> {
        if av.len() != 5 {
            return Err(MgError::Argc);
        }
        if !is_flt(av[2]) || !is_flt(av[4]) {
            return Err(MgError::Type);
        }
        let (p1, p2) = Self::axis(st, av[1], av[3])?;
        let (mut r1, mut r2) = (st.xf.scale(atof(av[2])), st.xf.scale(atof(av[4])));
        let mut inv = r1 < 0.0;
        if r1 == 0.0 {
            if r2 == 0.0 {
                return Err(MgError::Ill);
            }
            inv = r2 < 0.0;
        } else if r2 != 0.0 && inv ^ (r2 < 0.0) {
            return Err(MgError::Ill);
        }
        if inv {
            r1 = -r1;
            r2 = -r2;
        }
        let mat = self.material(st)?;
        self.counts.cones += 1;
        let head = format!("{mat} {} {}c{}\n0\n0\n8", if inv { "cup" } else { "cone" }, object_prefix(st), self.counts.cones);
        self.put_axial(&head, p1, p2, format!("{} {}", g(r1), g(r2)));
        Ok(())
    }

    /// The transformed points of the two end vertices of a cone or cylinder.
    fn axis(st: &State, a: &str, b: &str) -> Result<(Vec3, Vec3), MgError> {
        let (v1, v2) = (Self::vertex(st, a)?, Self::vertex(st, b)?);
        Ok((st.xf.point(v1.p), st.xf.point(v2.p)))
    }

    /// A cone or cylinder: its head line and argument count, the two
    /// ends and the radii.
    fn put_axial(&mut self, head: &str, p1: Vec3, p2: Vec3, radii: String) {
        self.put(format!("\n{head}\n"));
        putv(&mut self.out, p1);
        putv(&mut self.out, p2);
        self.put(format!("{radii}\n"));
    }

    fn cylinder(&mut self, st: &mut State, av: &[&str]) -> Result<(), MgError> {
        if av.len() != 4 {
            return Err(MgError::Argc);
        }
        if !is_flt(av[2]) {
            return Err(MgError::Type);
        }
        let (p1, p2) = Self::axis(st, av[1], av[3])?;
        let mut r = st.xf.scale(atof(av[2]));
        let inv = r < 0.0;
        if inv {
            r = -r;
        }
        let mat = self.material(st)?;
        self.counts.cyls += 1;
        let head = format!("{mat} {} {}cy{}\n0\n0\n7", if inv { "tube" } else { "cylinder" }, object_prefix(st), self.counts.cyls);
        self.put_axial(&head, p1, p2, g(r));
        Ok(())
    }

    fn sphere(&mut self, st: &mut State, av: &[&str]) -> Result<(), MgError> {
        if av.len() != 3 {
            return Err(MgError::Argc);
        }
        if !is_flt(av[2]) {
            return Err(MgError::Type);
        }
        let c = st.xf.point(Self::vertex(st, av[1])?.p);
        let mut r = st.xf.scale(atof(av[2]));
        let inv = r < 0.0;
        if inv {
            r = -r;
        }
        let mat = self.material(st)?;
        self.counts.sphs += 1;
        let kind = if inv { "bubble" } else { "sphere" };
        let pre = object_prefix(st);
        self.put(format!("\n{mat} {kind} {pre}s{}\n0\n0\n4 {} {} {} {}\n", self.counts.sphs, g(c.x), g(c.y), g(c.z), g(r)));
        Ok(())
    }

    fn ring(&mut self, st: &mut State, av: &[&str]) -> Result<(), MgError> {
        if av.len() != 4 {
            return Err(MgError::Argc);
        }
        if !is_flt(av[2]) || !is_flt(av[3]) {
            return Err(MgError::Type);
        }
        let v = Self::vertex(st, av[1])?;
        if is_zero(v.n) {
            return Err(MgError::Ill);
        }
        let (c, n) = (st.xf.point(v.p), st.xf.rotate(v.n));
        let (r1, r2) = (st.xf.scale(atof(av[2])), st.xf.scale(atof(av[3])));
        if r1 < 0.0 || r2 <= r1 {
            return Err(MgError::Ill);
        }
        let mat = self.material(st)?;
        self.counts.rings += 1;
        self.put(format!("\n{mat} ring {}r{}\n0\n0\n8\n", object_prefix(st), self.counts.rings));
        putv(&mut self.out, c);
        putv(&mut self.out, n);
        self.put(format!("{} {}\n", g(r1), g(r2)));
        Ok(())
    }

    fn face(&mut self, st: &mut State, av: &[&str]) -> Result<(), MgError> {
        let ac = av.len();
        if ac < 4 {
            return Err(MgError::Argc);
        }
        let mat = self.material(st)?;
        let mut reverse = st.xf.reversed();
        if ac <= 5 {
            let mut verts = Vec::with_capacity(4);
            let mut all_normals = true;
            for name in &av[1..] {
                let v = Self::vertex(st, name)?;
                verts.push(v);
                if is_zero(v.n) {
                    all_normals = false;
                    break;
                }
            }
            let flatness = if all_normals {
                flat_tri([verts[0].p, verts[1].p, verts[2].p], [verts[0].n, verts[1].n, verts[2].n])
            } else {
                Flatness::Flat
            };
            let bent = match flatness {
                Flatness::Degenerate => return Ok(()),
                Flatness::ReversedBent => {
                    reverse = !reverse;
                    true
                }
                Flatness::ReversedFlat => {
                    reverse = !reverse;
                    false
                }
                Flatness::Bent => true,
                Flatness::Flat => false,
            };
            if bent {
                self.triangle(st, &mat, [verts[0], verts[1], verts[2]], reverse);
                if ac == 5 {
                    self.triangle(st, &mat, [verts[2], verts[3], verts[0]], reverse);
                }
                return Ok(());
            }
        }
        self.counts.faces += 1;
        self.put(format!("\n{mat} polygon {}f{}\n0\n0\n{}\n", object_prefix(st), self.counts.faces, 3 * (ac - 1)));
        for i in 1..ac {
            let v = Self::vertex(st, av[if reverse { ac - i } else { i }])?;
            putv(&mut self.out, st.xf.point(v.p));
        }
        Ok(())
    }

    /// A smoothed triangle: a Phong texture and its polygon.
    fn triangle(&mut self, st: &State, mat: &str, mut v: [crate::mgf::context::Vertex; 3], reverse: bool) {
        if reverse {
            v.swap(0, 2);
        }
        let p = v.map(|x| st.xf.point(x.p));
        let Some((ax, tm)) = crate::mesh::triangle::barycentric_map(p) else { return };
        let n = v.map(|x| st.xf.rotate(x.n));
        let mut text = format!("\n{mat} texfunc Phong\n4 dx dy dz tmesh.cal\n0\n10\t{ax}\n");
        for i in 0..3 {
            let (a, b) = (n[0][i] - n[2][i], n[1][i] - n[2][i]);
            text.push_str(&format!(
                "{:14.8} {:14.8} {:14.8}\n",
                tm[0][0] * a + tm[1][0] * b,
                tm[0][1] * a + tm[1][1] * b,
                tm[0][2] * a + tm[1][2] * b + n[2][i]
            ));
        }
        self.counts.tris += 1;
        text.push_str(&format!("\nT-nor polygon {}t{}\n0\n0\n9\n", object_prefix(st), self.counts.tris));
        self.put(text);
        for x in p {
            putv(&mut self.out, x);
        }
    }

    /// `ies file [-m mult] [xf args]`: an `!xform` of the `.rad` file
    /// ies2rad makes (running ies2rad when that file is missing).
    fn ies(&mut self, st: &mut State, av: &[&str]) -> Result<(), MgError> {
        let ac = av.len();
        if ac < 2 {
            return Err(MgError::Argc);
        }
        let base = av[1].rsplit('/').next().unwrap_or(av[1]);
        let stem = base.rfind('.').map_or(base, |k| &base[..k]);
        let radfile = format!("{stem}.rad");
        let mut first_xf = 2;
        if !std::path::Path::new(&radfile).exists() {
            let mut command = "ies2rad".to_string();
            if ac >= 4 && av[2] == "-m" {
                if !is_flt(av[3]) {
                    return Err(MgError::Type);
                }
                command.push_str(&format!(" -m {}", av[3]));
                first_xf = 4;
            }
            let dir = st.file.rfind('/').map_or("", |k| &st.file[..=k]);
            let iesfile = format!("{dir}{}", av[1]);
            if !std::path::Path::new(&iesfile).exists() {
                return Err(MgError::NoFile);
            }
            command.push_str(&format!(" {iesfile}"));
            // Like C's system(): the outcome is judged by the file made.
            let _ = std::process::Command::new("/bin/sh").arg("-c").arg(&command).status();
            if !std::path::Path::new(&radfile).exists() {
                return Err(MgError::Incl);
            }
        }
        let mut text = String::from("\n!xform");
        let pre = object_prefix(st);
        if !pre.is_empty() {
            text.push_str(&format!(" -n {}", &pre[..pre.len() - 1]));
        }
        for a in &av[first_xf..] {
            text.push_str(&format!(" {a}"));
        }
        let xf_args = st.xf.all_args();
        if ac > first_xf && !xf_args.is_empty() {
            text.push_str(" -i 1");
        }
        for a in &xf_args {
            text.push_str(&format!(" {a}"));
        }
        text.push_str(&format!(" {radfile}\n"));
        self.put(text);
        Ok(())
    }
}

impl Handler for Converter {
    fn entity(&mut self, st: &mut State, av: &[&str]) -> Result<(), MgError> {
        match av[0] {
            "#" => {
                let mut s = String::from("#");
                for w in &av[1..] {
                    s.push(' ');
                    s.push_str(w);
                }
                s.push('\n');
                self.put(s);
                Ok(())
            }
            "cspec" | "cct" => {
                let name = st.ctx.colors.current.clone();
                st.ctx.colors.current_mut().name = name;
                Ok(())
            }
            "cone" => self.cone(st, av),
            "cyl" => self.cylinder(st, av),
            "sph" => self.sphere(st, av),
            "ring" => self.ring(st, av),
            "f" => self.face(st, av),
            "ies" => self.ies(st, av),
            _ => Ok(()),
        }
    }
}

/// Parse the options as mgf2rad does; gives them, the words the header
/// echoes, and the index of the first file. A failure comes with the words
/// echoed up to the bad option, which mgf2rad has printed by then.
pub fn parse_options(argv: &[String]) -> Result<(Options, String, usize), (Failure, String)> {
    let usage = || Failure {
        message: format!("Usage: {} [-s][-g dist][-e mult][-m matf] [file.mgf] ..\n", argv[0]),
        code: 1,
    };
    let mut opts = Options::default();
    let mut echo = String::new();
    let result = parse_into(argv, &mut opts, &mut echo, &usage);
    match result {
        Ok(i) => Ok((opts, echo, i)),
        Err(f) => Err((f, echo)),
    }
}

fn parse_into(argv: &[String], opts: &mut Options, echo: &mut String, usage: &dyn Fn() -> Failure) -> Result<usize, Failure> {
    let mut i = 1;
    while i < argv.len() && argv[i].starts_with('-') {
        echo.push(' ');
        echo.push_str(&argv[i]);
        let a = argv[i].as_bytes();
        let value = |i: usize| argv.get(i + 1).filter(|w| is_flt(w)).map(|w| atof(w));
        match a.get(1) {
            Some(b'g') | Some(b'e') if a.len() == 2 => {
                let v = value(i).ok_or_else(&usage)?;
                if a[1] == b'g' {
                    opts.glow_dist = Some(v);
                } else {
                    opts.emult = Some(v);
                }
                i += 1;
                echo.push(' ');
                echo.push_str(&argv[i]);
            }
            Some(b'm') => {
                i += 1;
                let f = argv.get(i).ok_or_else(&usage)?;
                opts.material_file = Some(f.clone());
                echo.push(' ');
                echo.push_str(f);
            }
            Some(b's') => opts.spectra = !opts.spectra,
            _ => return Err(usage()),
        }
        i += 1;
    }
    Ok(i)
}

/// Convert the files `argv[first..]` (standard input's `stdin` when none)
/// to `out`. Messages for standard error are returned with the outcome;
/// what was converted before an error is still written.
pub fn run(argv: &[String], stdin: impl FnOnce() -> Vec<u8>, out: &mut impl Write) -> (String, i32) {
    let prog = &argv[0];
    let header = |echo: &str| format!("## Translated from MGF Version 2.0\n## {prog}{echo}");
    let (opts, echo, first) = match parse_options(argv) {
        Ok(x) => x,
        Err((f, echo)) => {
            let _ = out.write_all(header(&echo).as_bytes());
            return (f.message, f.code);
        }
    };
    let mut mat_file = None;
    if let Some(m) = &opts.material_file {
        match std::fs::OpenOptions::new().append(true).create(true).open(m) {
            Ok(f) => mat_file = Some(f),
            Err(_) => {
                let _ = out.write_all(header(echo.strip_suffix(m.as_str()).unwrap_or(&echo).trim_end()).as_bytes());
                return (format!("{m}: cannot append\n"), 1);
            }
        }
    }
    let mut conv = Converter { mat_out: mat_file.as_ref().map(|_| Vec::new()), ..Converter::default() };
    conv.writer.spectra = opts.spectra;
    conv.writer.glow_dist = opts.glow_dist.unwrap_or(FHUGE);
    conv.writer.emult = opts.emult.unwrap_or(1.0);
    conv.put(format!("{}\n", header(&echo)));
    let mut reader = Reader::new();
    let mut code = 0;
    if first == argv.len() {
        if reader.load(None, Some(stdin()), &mut conv).is_err() {
            code = 1;
        } else if reader.state.unknown > 0 {
            conv.put(format!("## {prog}: {} unknown entities\n", reader.state.unknown));
        }
    } else {
        for file in &argv[first..] {
            conv.put(format!("## {prog} {file} ##############################\n"));
            if reader.load(Some(file), None, &mut conv).is_err() {
                code = 1;
                break;
            }
            if reader.state.unknown > 0 {
                conv.put(format!("## {prog} {file}: {} unknown entities\n", reader.state.unknown));
                reader.state.unknown = 0;
            }
        }
    }
    let mut messages = std::mem::take(&mut reader.state.messages);
    if let (Some(mut f), Some(text)) = (mat_file, conv.mat_out.take())
        && let Err(e) = f.write_all(&text)
    {
        messages.push_str(&format!("{}: {e}\n", opts.material_file.unwrap_or_default()));
        code = 2;
    }
    if let Err(e) = out.write_all(&conv.out) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            messages.push_str(&format!("{prog}: write error: {e}\n"));
        }
        code = code.max(2);
    }
    (messages, code)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn convert(text: &str, args: &[&str]) -> (String, String, i32) {
        let mut argv = vec!["mgf2rad".to_string()];
        argv.extend(args.iter().map(|s| s.to_string()));
        let mut out = Vec::new();
        let (msg, code) = run(&argv, || text.as_bytes().to_vec(), &mut out);
        (String::from_utf8(out).unwrap(), msg, code)
    }

    #[test]
    fn a_sphere_in_an_object_gets_its_material_and_name() {
        let (out, msg, code) = convert("m red =\n\tc\n\t\tcxy .5 .3\n\trd .5\no ball\nv c =\n\tp 1 2 3\nsph c .5\no\n", &[]);
        assert_eq!((msg.as_str(), code), ("", 0));
        assert!(out.contains("\nred sphere ball.s1\n0\n0\n4                  1                  2                  3                0.5\n"), "{out}");
        assert!(out.contains("\nvoid plastic red\n"));
    }

    #[test]
    fn bad_input_names_file_and_line() {
        let (_, msg, code) = convert("v a =\nsph a x\n", &[]);
        assert_eq!(code, 1);
        assert_eq!(msg, "<stdin>: 2: Wrong argument type:\nsph a x\n");
        let (_, msg, code) = convert("f a b c\n", &["-x"]);
        assert_eq!(code, 1);
        assert!(msg.starts_with("Usage: mgf2rad"));
    }

    #[test]
    fn mirrored_faces_reverse_their_vertices() {
        let text = "v a =\np 0 0 0\nv b =\np 1 0 0\nv c =\np 0 1 0\nxf -mx\nf a b c\nxf\n";
        let (out, _, _) = convert(text, &[]);
        let first = out.find("0\n0\n9\n").unwrap();
        assert!(out[first + 6..].starts_with(&format!("{} {} {}\n", g(0.0), g(1.0), g(0.0))), "{out}");
    }
}
