//! `xform [-c|-e] [-I] [-n name] [-m mod] [-f argfile] [-a n] transforms…
//! [files…]`: transform Radiance scene text (`scene-language.md` §5.2).
//!
//! The tool works on the text, not on a resolved scene: comments are
//! copied, `!` commands are run and their output transformed (or, with
//! `-c`, kept and piped through another `xform -e`), and every object is
//! rewritten by its type's rule. `-a` and `-f` run the whole program once
//! per array element or argument line, as real xform does, each run
//! printing its own header.

use std::io::Write;
use std::path::PathBuf;

use crate::error::{Error, Result};
use crate::io::cformat::format_gw;
use crate::scene::transform::{self, Transform};
use crate::scene::types::ObjType::{self, *};
use crate::scene::words::{is_space, parse_int, parse_real, Cursor, MAX_LINE, MAX_WORD};
use crate::Vec3;

use super::{atoi, fputword_bytes, raw_error};

/// The object-type word is read into a 16-byte buffer.
const TYPE_WORD: usize = 15;

/// What stays the same across the runs of one command (`-a`, `-f`).
pub struct Session<'o> {
    out: &'o mut dyn Write,
    /// How many times the main input will be read (stdin is kept if > 1).
    nrept: i64,
    stdin_used: bool,
    stdin_copy: Option<Vec<u8>>,
    /// The file argument last opened: its name as given, the name used in
    /// messages, and its text.
    current: Option<(String, String, Vec<u8>)>,
    origdir: Option<PathBuf>,
    diffdir: bool,
}

/// One run's settings (the globals of real xform's `main`).
struct Run<'a> {
    /// The argument list of this run; `xav[..xac]` is printed as the header.
    xav: &'a [String],
    xfa: usize,
    xac: usize,
    tot: Transform,
    /// Polygons must be reversed (mirroring xor -I).
    reverse: bool,
    invert: bool,
    expand: bool,
    newmod: Option<&'a str>,
    idprefix: Option<String>,
}

/// The arguments an object has.
struct Args {
    strings: Vec<Vec<u8>>,
    reals: Vec<f64>,
}

/// How each type's arguments are rewritten.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Rule {
    Default,
    AddXform,
    Alias,
    Glow,
    Spot,
    Mist,
    Dielectric,
    Interface,
    Text,
    Source,
    Sphere,
    Face,
    Cone,
    Cylinder,
    Ring,
}

fn rule(t: ObjType) -> Rule {
    match t {
        Source => Rule::Source,
        Sphere | Bubble => Rule::Sphere,
        Polygon => Rule::Face,
        Cone | Cup => Rule::Cone,
        Cylinder | Tube => Rule::Cylinder,
        Ring => Rule::Ring,
        Instance | Mesh => Rule::AddXform,
        Glow => Rule::Glow,
        Spotlight => Rule::Spot,
        Dielectric => Rule::Dielectric,
        Interface => Rule::Interface,
        Mist => Rule::Mist,
        Colortext | Brighttext | Mixtext => Rule::Text,
        Alias => Rule::Alias,
        t if has_function(t) => Rule::AddXform,
        _ => Rule::Default,
    }
}

/// Types with a function file (Radiance's `T_F` flag).
pub fn has_function(t: ObjType) -> bool {
    matches!(
        t,
        Texfunc | Plastic2 | Metal2 | Trans2 | Plasfunc | Metfunc | Brightfunc | Brightdata
            | Colorpict | Transfunc | BRTDfunc | BSDF | ABSDF | WGMDfunc | Plasdata | Metdata
            | Transdata | Colorfunc | Colordata | Texdata | Mixfunc | Mixdata | Mixpict | Prism1
            | Prism2 | Ashik2 | Specfunc | Specdata | Specpict
    )
}

/// Surfaces and volumes, which take `-m`, `-n` and `-I`.
fn is_surface(t: ObjType) -> bool {
    !t.is_modifier()
}

/// The type `-I` turns a surface into.
pub fn inverse_type(t: ObjType) -> ObjType {
    match t {
        Cone => Cup,
        Cup => Cone,
        Sphere => Bubble,
        Bubble => Sphere,
        Cylinder => Tube,
        Tube => Cylinder,
        t => t,
    }
}

fn g18(out: &mut Vec<u8>, v: f64) {
    out.extend_from_slice(format_gw(v, 18, 12).as_bytes());
}

fn g12(out: &mut Vec<u8>, v: f64) {
    out.extend_from_slice(format_gw(v, 12, 6).as_bytes());
}

fn triple(out: &mut Vec<u8>, v: Vec3) {
    reals_line(out, &v.to_array());
}

/// ` %18.12g` for each value, then a newline.
fn reals_line(out: &mut Vec<u8>, values: &[f64]) {
    for &v in values {
        out.push(b' ');
        g18(out, v);
    }
    out.push(b'\n');
}

fn vec3(r: &[f64]) -> Vec3 {
    Vec3::new(r[0], r[1], r[2])
}

/// Read an object's argument lists as Radiance's `readfargs` does;
/// `None` if they are malformed (or any integer arguments are given).
fn read_args(cur: &mut Cursor) -> Option<Args> {
    let count = |cur: &mut Cursor| -> Option<usize> {
        let (w, _) = cur.word()?;
        usize::try_from(parse_int(&w)?).ok()
    };
    let ns = count(cur)?;
    let mut strings = Vec::with_capacity(ns.min(1024));
    for _ in 0..ns {
        strings.push(cur.word()?.0);
    }
    if count(cur)? != 0 {
        return None;
    }
    let nr = count(cur)?;
    let mut reals = Vec::with_capacity(nr.min(1024));
    for _ in 0..nr {
        reals.push(parse_real(&cur.word()?.0)?);
    }
    Some(Args { strings, reals })
}

impl Run<'_> {
    /// Rewrite one object's arguments; `None` if they do not fit the type.
    fn arguments(&self, t: ObjType, cur: &mut Cursor, out: &mut Vec<u8>) -> Option<()> {
        let r = rule(t);
        if r == Rule::Alias {
            let (w, _) = cur.word_limited(MAX_WORD)?;
            out.push(b'\t');
            out.extend_from_slice(&w);
            out.push(b'\n');
            return Some(());
        }
        let a = read_args(cur)?;
        let (ns, nr) = (a.strings.len(), a.reals.len());
        let f = &a.reals;
        let m = &self.tot;
        let sca = self.tot.scale;
        let strings = |out: &mut Vec<u8>| {
            let _ = write!(out, "{ns}");
            for s in &a.strings {
                out.push(b' ');
                fputword_bytes(s, out);
            }
        };
        let reals = |out: &mut Vec<u8>| {
            let _ = write!(out, "{nr}");
            reals_line(out, f);
        };
        match r {
            Rule::Default => {
                strings(out);
                out.extend_from_slice(b"\n0\n");
                reals(out);
            }
            Rule::AddXform => {
                let reset = self.xac > self.xfa && self.xav[self.xfa] != "-i";
                let added = if reset { 2 } else { 0 } + self.xac - self.xfa;
                let _ = write!(out, "{}", ns + added);
                for s in &a.strings {
                    out.push(b' ');
                    fputword_bytes(s, out);
                }
                if reset {
                    out.extend_from_slice(b" -i 1");
                }
                for w in &self.xav[self.xfa..self.xac] {
                    let _ = write!(out, " {w}");
                }
                out.extend_from_slice(b"\n0\n");
                reals(out);
            }
            Rule::Glow => {
                if ns != 0 || nr != 4 {
                    return None;
                }
                out.extend_from_slice(b"0\n0\n4");
                reals_line(out, &[f[0], f[1], f[2], f[3] * sca]);
            }
            Rule::Spot => {
                if ns != 0 || nr != 7 {
                    return None;
                }
                out.extend_from_slice(b"0\n0\n7");
                for &v in &f[..4] {
                    out.push(b' ');
                    g18(out, v);
                }
                out.extend_from_slice(b"\n\t");
                let v = m.vector(vec3(&f[4..]));
                g18(out, v.x);
                out.push(b' ');
                g18(out, v.y);
                out.push(b' ');
                g18(out, v.z);
                out.push(b'\n');
            }
            Rule::Mist => {
                if nr > 7 {
                    return None;
                }
                let _ = write!(out, "{ns}");
                for s in &a.strings {
                    out.push(b' ');
                    match &self.idprefix {
                        None => out.extend_from_slice(s),
                        Some(p) => {
                            // Each `>`-separated source name gets the prefix.
                            let mut rest = &s[..];
                            while !rest.is_empty() {
                                out.extend_from_slice(p.as_bytes());
                                out.push(b'.');
                                let end = rest.iter().position(|&c| c == b'>').map_or(rest.len(), |k| k + 1);
                                out.extend_from_slice(&rest[..end]);
                                rest = &rest[end..];
                            }
                        }
                    }
                }
                let _ = write!(out, "\n0\n{nr}");
                if nr > 2 {
                    for &v in &f[..3] {
                        out.push(b' ');
                        g12(out, v / sca);
                    }
                }
                for &v in f.iter().skip(3) {
                    out.push(b' ');
                    g12(out, v);
                }
                out.push(b'\n');
            }
            Rule::Dielectric => {
                if ns != 0 || nr != 5 {
                    return None;
                }
                out.extend_from_slice(b"0\n0\n5");
                for v in [f[0].powf(1.0 / sca), f[1].powf(1.0 / sca), f[2].powf(1.0 / sca), f[3], f[4]] {
                    out.push(b' ');
                    g12(out, v);
                }
                out.push(b'\n');
            }
            Rule::Interface => {
                if ns != 0 || nr != 8 {
                    return None;
                }
                out.extend_from_slice(b"0\n0\n8\n");
                for half in [&f[..4], &f[4..]] {
                    g12(out, half[0].powf(1.0 / sca));
                    for v in [half[1].powf(1.0 / sca), half[2].powf(1.0 / sca), half[3]] {
                        out.push(b' ');
                        g12(out, v);
                    }
                    out.push(b'\n');
                }
            }
            Rule::Text => {
                if nr < 9 {
                    return None;
                }
                strings(out);
                let _ = write!(out, "\n0\n{nr}\n");
                triple(out, m.point(vec3(f)));
                triple(out, m.vector(vec3(&f[3..])));
                for c in m.vector(vec3(&f[6..])).to_array() {
                    out.push(b' ');
                    g18(out, c);
                }
                for (i, &v) in f.iter().enumerate().skip(9) {
                    if i % 3 == 0 {
                        out.push(b'\n');
                    }
                    out.push(b' ');
                    g18(out, v);
                }
                out.push(b'\n');
            }
            Rule::Source => {
                if ns != 0 || nr != 4 {
                    return None;
                }
                let d = m.vector(vec3(f));
                out.extend_from_slice(b"0\n0\n4");
                reals_line(out, &[d.x, d.y, d.z, f[3]]);
            }
            Rule::Sphere => {
                if ns != 0 || nr != 4 {
                    return None;
                }
                let c = m.point(vec3(f));
                out.extend_from_slice(b"0\n0\n4");
                reals_line(out, &[c.x, c.y, c.z, f[3] * sca]);
            }
            Rule::Face => {
                if ns != 0 || nr % 3 != 0 {
                    return None;
                }
                let _ = write!(out, "0\n0\n{nr}\n");
                let n = nr / 3;
                for i in 0..n {
                    let k = if self.reverse { n - 1 - i } else { i };
                    triple(out, m.point(vec3(&f[3 * k..])));
                }
            }
            Rule::Cone | Rule::Cylinder | Rule::Ring => {
                let want = if r == Rule::Cylinder { 7 } else { 8 };
                if ns != 0 || nr != want {
                    return None;
                }
                let _ = write!(out, "0\n0\n{nr}\n");
                triple(out, m.point(vec3(f)));
                if r == Rule::Ring {
                    let d = m.vector(vec3(&f[3..]));
                    triple(out, if self.invert { -d } else { d });
                } else {
                    triple(out, m.point(vec3(&f[3..])));
                }
                let radii: Vec<f64> = f[6..].iter().map(|r| r * sca).collect();
                reals_line(out, &radii);
            }
            Rule::Alias => unreachable!("handled above"),
        }
        Some(())
    }
}

/// A read-only file is accessible (`access(R_OK)`).
fn readable(path: &str) -> bool {
    std::fs::File::open(path).is_ok()
}

/// Find a file as Radiance's `getpath` does with RAYPATH.
fn find_file(name: &str) -> Option<String> {
    if name.starts_with('/') || name.starts_with('.') {
        return readable(name).then(|| name.to_string());
    }
    if let Some(rest) = name.strip_prefix('~') {
        let (user, tail) = rest.split_at(rest.find('/').unwrap_or(rest.len()));
        let home = if user.is_empty() { std::env::var("HOME").ok()? } else { format!("/home/{user}") };
        let p = format!("{home}{tail}");
        return readable(&p).then_some(p);
    }
    let search = std::env::var("RAYPATH").unwrap_or_else(|_| ".:/usr/local/lib/ray".to_string());
    for dir in search.split(':') {
        let mut p = dir.to_string();
        if !p.is_empty() && !p.ends_with('/') {
            p.push('/');
        }
        p.push_str(name);
        if readable(&p) {
            return Some(p);
        }
    }
    None
}

impl<'o> Session<'o> {
    pub fn new(out: &'o mut dyn Write) -> Session<'o> {
        Session {
            out,
            nrept: 1,
            stdin_used: false,
            stdin_copy: None,
            current: None,
            origdir: None,
            diffdir: false,
        }
    }

    fn emit(&mut self, bytes: &[u8]) -> Result<()> {
        self.out.write_all(bytes).map_err(|e| Error::io("write error", &e))
    }

    /// Run xform on a whole argument list (`argv[0]` is the program).
    pub fn main(&mut self, argv: &[String]) -> Result<()> {
        if let Some(k) = argv.iter().skip(1).position(|a| a == "-f") {
            return self.argument_file(argv, k + 1);
        }
        if let Some(k) = argv.iter().skip(1).position(|a| a == "-a") {
            return self.array(argv, k + 1);
        }
        let prog = argv.first().map_or("xform", String::as_str);
        let (mut invert, mut expand) = (false, true);
        let mut newmod = None;
        let mut idprefix: Option<String> = None;
        let mut a = 1;
        while a < argv.len() {
            let w = argv[a].as_bytes();
            if w.first() != Some(&b'-') {
                break;
            }
            let bare = w.len() == 2;
            match w.get(1) {
                Some(b'm') if bare && a + 1 < argv.len() => {
                    a += 1;
                    newmod.get_or_insert(argv[a].as_str());
                }
                Some(b'n') if bare && a + 1 < argv.len() => {
                    a += 1;
                    idprefix = Some(match idprefix {
                        None => argv[a].clone(),
                        Some(p) => format!("{p}.{}", argv[a]),
                    });
                }
                Some(b'c') if bare => expand = false,
                Some(b'e') if bare => expand = true,
                Some(b'I') if bare => invert = !invert,
                _ => break,
            }
            a += 1;
        }
        let xfa = a;
        let (mut tot, used) = transform::parse(&argv[a..]);
        a += used;
        let mut reverse = tot.scale < 0.0;
        tot.scale = tot.scale.abs();
        if invert {
            reverse = !reverse;
        }
        if a < argv.len() && argv[a].starts_with('-') {
            return Err(raw_error(format!("{prog}: command line error at '{}'\n", argv[a])));
        }
        let run = Run { xav: argv, xfa, xac: a, tot, reverse, invert, expand, newmod, idprefix };
        let mut header = b"#".to_vec();
        for w in &argv[..a] {
            header.push(b' ');
            header.extend_from_slice(w.as_bytes());
        }
        header.push(b'\n');
        self.emit(&header)?;
        if a == argv.len() {
            if self.stdin_used {
                return Err(raw_error(format!("{prog}: cannot use stdin more than once\n")));
            }
            let text = self.read_stdin()?;
            self.transform_text(&run, "standard input", &text)
        } else {
            for name in &argv[a..] {
                let (shown, text) = self.open_main(prog, name, expand)?;
                self.transform_text(&run, &shown, &text)?;
            }
            Ok(())
        }
    }

    fn read_stdin(&mut self) -> Result<Vec<u8>> {
        if let Some(t) = &self.stdin_copy {
            return Ok(t.clone());
        }
        let mut text = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut text)
            .map_err(|e| Error::io("standard input", &e))?;
        self.stdin_copy = Some(text.clone());
        Ok(text)
    }

    /// Open a file argument (Radiance's `openmain`): found through RAYPATH,
    /// and with commands expanded, read from within its own directory.
    fn open_main(&mut self, prog: &str, name: &str, expand: bool) -> Result<(String, Vec<u8>)> {
        if let Some((cur, shown, text)) = &self.current {
            if cur == name {
                return Ok((shown.clone(), text.clone()));
            }
        }
        if self.origdir.is_none() {
            self.origdir = std::env::current_dir().ok();
        } else if self.diffdir {
            if let Some(d) = &self.origdir {
                let _ = std::env::set_current_dir(d);
            }
            self.diffdir = false;
        }
        self.current = None;
        let Some(found) = find_file(name) else {
            return Err(raw_error(format!("{prog}: cannot find file \"{name}\"\n")));
        };
        let shown = found.strip_prefix("./").unwrap_or(&found).to_string();
        let mut open = shown.clone();
        if expand {
            let dir = match shown.rfind('/') {
                Some(0) => "/",
                Some(k) => &shown[..k],
                None => "",
            };
            if !dir.is_empty() {
                if std::env::set_current_dir(dir).is_err() {
                    return Err(raw_error(format!("{prog}: cannot change directory to \"{dir}\"\n")));
                }
                self.diffdir = true;
            }
            open = name.rsplit('/').next().unwrap_or(name).to_string();
        }
        let text = std::fs::read(&open)
            .map_err(|_| raw_error(format!("{prog}: cannot open file \"{shown}\"\n")))?;
        self.current = Some((name.to_string(), shown.clone(), text.clone()));
        Ok((shown, text))
    }

    /// Transform scene text (Radiance's `xform()`), named `name` in messages.
    fn transform_text(&mut self, run: &Run, name: &str, text: &[u8]) -> Result<()> {
        let prog = run.xav.first().map_or("xform", String::as_str);
        let mut cur = Cursor::new(text);
        let mut nobjs = 0;
        while cur.skip_space() {
            match cur.peek() {
                Some(b'#') => {
                    let (line, complete) = cur.rest_of_line();
                    self.emit(line)?;
                    if !complete {
                        return Ok(());
                    }
                }
                Some(b'!') => {
                    let line = cur.command_line();
                    self.command(run, name, &line)?;
                    nobjs += 1;
                }
                _ => {
                    self.object(run, name, &mut cur)?;
                    nobjs += 1;
                }
            }
        }
        if nobjs == 0 {
            eprintln!("{prog}: ({name}): warning - empty file");
        }
        Ok(())
    }

    /// A `!command` line (given with its `!`, at most [`MAX_LINE`] bytes).
    fn command(&mut self, run: &Run, fname: &str, line: &[u8]) -> Result<()> {
        let prog = run.xav.first().map_or("xform", String::as_str);
        let shown = String::from_utf8_lossy(line).into_owned();
        debug_assert!(line.len() <= MAX_LINE);
        if !run.expand {
            let mut out = b"\n".to_vec();
            out.extend_from_slice(line);
            if run.xac > 1 {
                let _ = write!(out, " | {prog} -e");
                for (i, w) in run.xav.iter().enumerate().take(run.xac).skip(1) {
                    if i >= run.xfa || w != "-c" {
                        let _ = write!(out, " {w}");
                    }
                }
            }
            out.push(b'\n');
            return self.emit(&out);
        }
        self.out.flush().map_err(|e| Error::io("write error", &e))?;
        let super::inline::Ran { stdout, success } = super::inline::run_or_shell(line)
            .map_err(|_| raw_error(format!("{prog}: ({fname}): cannot execute \"{shown}\"\n")))?;
        self.transform_text(run, &shown, &stdout)?;
        if !success {
            eprintln!("{prog}: ({fname}): warning - bad status from \"{shown}\"");
        }
        Ok(())
    }

    /// One object: modifier, type, identifier, then the type's arguments.
    fn object(&mut self, run: &Run, fname: &str, cur: &mut Cursor) -> Result<()> {
        let prog = run.xav.first().map_or("xform", String::as_str);
        let modifier = cur.word().map(|w| w.0).unwrap_or_default();
        let typ = cur.word_limited(TYPE_WORD).map(|w| w.0).unwrap_or_default();
        let typ_text = String::from_utf8_lossy(&typ).into_owned();
        let Some(t) = ObjType::from_name(&typ_text) else {
            return Err(raw_error(format!("{prog}: ({fname}): unknown object type \"{typ_text}\"\n")));
        };
        let mut out = b"\n".to_vec();
        if is_surface(t) {
            match run.newmod {
                Some(m) => fputword_bytes(m.as_bytes(), &mut out),
                None => fputword_bytes(&modifier, &mut out),
            }
            let shown = if run.invert { inverse_type(t) } else { t };
            let _ = write!(out, " {} ", shown.name());
        } else {
            fputword_bytes(&modifier, &mut out);
            let _ = write!(out, " {typ_text} ");
        }
        let name = cur.word().map(|w| w.0).unwrap_or_default();
        match &run.idprefix {
            Some(p) if is_surface(t) => {
                let mut full = p.as_bytes().to_vec();
                full.push(b'.');
                full.extend_from_slice(&name);
                fputword_bytes(&full, &mut out);
            }
            _ => fputword_bytes(&name, &mut out),
        }
        out.push(b'\n');
        let ok = run.arguments(t, cur, &mut out);
        self.emit(&out)?;
        match ok {
            Some(()) => Ok(()),
            None => Err(raw_error(format!(
                "{prog}: ({fname}): bad {} \"{}\"\n",
                t.name(),
                String::from_utf8_lossy(&name)
            ))),
        }
    }

    /// `-f file`: run once per argument line (Radiance's `doargf`).
    fn argument_file(&mut self, av: &[String], fi: usize) -> Result<()> {
        let prog = av[0].as_str();
        let next = av.get(fi + 1);
        if next.is_none_or(|n| n.starts_with('-') && n.len() > 1) {
            return Err(raw_error(format!("{prog}: missing file for -f option\n")));
        }
        let file = next.map_or("", String::as_str);
        let text = if file == "-" {
            if self.stdin_used {
                return Err(raw_error(format!("{prog}: cannot use stdin more than once\n")));
            }
            self.stdin_used = true;
            self.nrept *= 100;
            let mut t = Vec::new();
            std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut t)
                .map_err(|e| Error::io("standard input", &e))?;
            t
        } else {
            let t = std::fs::read(file)
                .map_err(|_| raw_error(format!("{prog}: cannot open argument file \"{file}\"\n")))?;
            let n = arg_lines(&t).iter().filter(|l| !l.is_empty() && l[0] != b'#').count();
            if n == 0 {
                return Err(raw_error(format!("{prog}: empty argument file \"{file}\"\n")));
            }
            self.nrept *= n as i64;
            t
        };
        let mut k = 0;
        for line in arg_lines(&text) {
            if line.is_empty() || line[0] == b'#' {
                let mut o = line;
                o.push(b'\n');
                self.emit(&o)?;
                continue;
            }
            let mut args: Vec<String> = av[..fi].to_vec();
            args.extend(split_arg_line(&line));
            args.extend(av[fi + 2..].iter().cloned());
            match (2..args.len()).find(|&i| args[i - 1] == "-n") {
                Some(i) => args[i] = format!("{}.{k}", args[i]),
                None => {
                    args.insert(1, format!("i{k}"));
                    args.insert(1, "-n".to_string());
                }
            }
            self.main(&args)?;
            k += 1;
        }
        Ok(())
    }

    /// `-a n`: n runs with `-i 0` … `-i n-1` (Radiance's `doarray`).
    fn array(&mut self, av: &[String], ai: usize) -> Result<()> {
        let n = av.get(ai + 1).map_or(0, |s| atoi(s));
        if n <= 0 {
            return Err(raw_error(format!("{}: missing count for -a option\n", av[0])));
        }
        self.nrept *= i64::from(n);
        let mut oldid = None;
        let mut named = Vec::new();
        for i in 1..av.len() {
            if av[i - 1] == "-n" {
                oldid = Some(av[i].clone());
                named.push(i);
            }
        }
        for k in 0..n {
            let newid = match &oldid {
                None => format!("a{k}"),
                Some(o) => format!("{o}.{k}"),
            };
            let mut args = av.to_vec();
            for &i in &named {
                args[i] = newid.clone();
            }
            args[ai] = "-i".to_string();
            args[ai + 1] = k.to_string();
            if oldid.is_none() {
                args.insert(1, newid.clone());
                args.insert(1, "-n".to_string());
            }
            self.main(&args)?;
        }
        Ok(())
    }
}

/// The lines of an argument file as `fgetline` reads them: a backslash
/// before the newline continues the line, CR-LF and CR end lines, at most
/// 2047 bytes a line.
fn arg_lines(text: &[u8]) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    let mut cur = Cursor::new(text);
    while cur.peek().is_some() {
        out.push(cur.command_line());
    }
    out
}

/// Split an argument line into words as Radiance's `doargf` does: a
/// leading `!` and `xform ` are dropped; a word opening with a quote runs
/// to the next such quote, and once a quote has been seen every later
/// word does too (a quirk of real xform that this keeps).
fn split_arg_line(line: &[u8]) -> Vec<String> {
    let mut cp = 0;
    if line.first() == Some(&b'!') {
        cp += 1;
    }
    if line[cp..].starts_with(b"xform ") {
        cp += 6;
    }
    let at = |k: usize| line.get(k).copied().unwrap_or(0);
    let mut words = Vec::new();
    let mut inquote = 0u8;
    loop {
        while at(cp) != 0 && is_space(at(cp)) {
            cp += 1;
        }
        if at(cp) == b'"' || at(cp) == b'\'' {
            inquote = at(cp);
            cp += 1;
        }
        if at(cp) == 0 {
            break;
        }
        if at(cp) == b'\\' && at(cp + 1) != 0 {
            cp += 1;
            if at(cp) == b'\n' {
                continue;
            }
        }
        let start = cp;
        let end;
        if inquote != 0 {
            cp += 1;
            while at(cp) != 0 && at(cp) != inquote {
                cp += 1;
            }
            end = cp;
            if at(cp) != 0 {
                cp += 1;
            }
        } else {
            cp += 1;
            while at(cp) != 0 && !is_space(at(cp)) {
                cp += 1;
            }
            end = cp;
        }
        words.push(String::from_utf8_lossy(&line[start..end.min(line.len())]).into_owned());
    }
    words
}

/// Run xform with `argv`, writing the scene to `out`.
pub fn run(argv: &[String], out: &mut dyn Write) -> Result<()> {
    run_on(argv, out, None)
}

/// [`run`] with `stdin` as its standard input (None: the process's own).
pub fn run_on(argv: &[String], out: &mut dyn Write, stdin: Option<Vec<u8>>) -> Result<()> {
    let mut s = Session::new(out);
    s.stdin_copy = stdin;
    let r = s.main(argv);
    let flushed = s.out.flush().map_err(|e| Error::io("write error", &e));
    r.and(flushed)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn xform(args: &str, input: &str) -> String {
        let argv: Vec<String> = args.split_whitespace().map(String::from).collect();
        let mut out = Vec::new();
        let mut s = Session::new(&mut out);
        s.stdin_copy = Some(input.as_bytes().to_vec());
        s.main(&argv).unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn sphere_moves_and_scales() {
        let out = xform("xform -s 2 -t 1 0 0", "m sphere s 0 0 4 1 2 3 .5\n");
        assert_eq!(
            out,
            "# xform -s 2 -t 1 0 0\n\nm sphere s\n0\n0\n4                  3                  4                  6                  1\n"
        );
    }

    #[test]
    fn function_types_get_the_transform_appended() {
        let out = xform("xform -s 2 -rz 90", "void colorfunc c 6 r g b . -s 2 0 0\n");
        assert!(out.contains("12 r g b . -s 2 -i 1 -s 2 -rz 90\n0\n0\n"), "{out}");
        let out = xform("xform -i 2 -s 2", "void brightfunc c 2 f . 0 0\n");
        assert!(out.contains("6 f . -i 2 -s 2\n"), "{out}");
    }

    #[test]
    fn names_modifiers_inversion() {
        let out = xform("xform -n p -m q -I", "m sphere s 0 0 4 0 0 0 1\nm plastic m2 0 0 5 1 1 1 0 0\n");
        assert!(out.contains("\nq bubble p.s\n"), "{out}");
        assert!(out.contains("\nm plastic m2\n"), "{out}");
        let out = xform("xform -mx", "m polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n");
        // Mirrored: the vertices come out in reverse order.
        let verts: Vec<&str> = out.lines().skip(6).collect();
        assert_eq!(verts[0].split_whitespace().collect::<Vec<_>>(), ["0", "1", "0"]);
        assert_eq!(verts[1].split_whitespace().collect::<Vec<_>>(), ["-1", "0", "0"]);
    }

    #[test]
    fn arrays_repeat_with_names() {
        let out = xform("xform -a 2 -t 1 0 0 -a 2 -t 0 1 0", "m sphere s 0 0 4 0 0 0 1\n");
        assert!(out.contains("# xform -n a0.1 -i 0 -t 1 0 0 -i 1 -t 0 1 0\n"), "{out}");
        assert!(out.contains("\nm sphere a1.1.s\n"), "{out}");
        assert_eq!(out.matches("# xform").count(), 4);
    }

    #[test]
    fn argument_lines_split_like_real_xform() {
        assert_eq!(split_arg_line(b"!xform -t 1 2 3"), ["-t", "1", "2", "3"]);
        assert_eq!(split_arg_line(b"-n 'a b' -t 1 2 3"), ["-n", "a b", "-t 1 2 3"]);
    }

    #[test]
    fn errors() {
        let argv: Vec<String> = ["xform", "-t", "1"].map(String::from).to_vec();
        let mut out = Vec::new();
        let e = run(&argv, &mut out).unwrap_err();
        assert_eq!(e.message, "xform: command line error at '-t'\n");
        let argv: Vec<String> = ["xform"].map(String::from).to_vec();
        let mut s = Session::new(&mut out);
        s.stdin_copy = Some(b"m sphere s 0 0 3 1 2 3".to_vec());
        assert_eq!(s.main(&argv).unwrap_err().message, "xform: (standard input): bad sphere \"s\"\n");
        let mut s = Session::new(&mut out);
        s.stdin_copy = Some(b"m spere s 0 0 3 1 2 3".to_vec());
        assert!(s.main(&argv).unwrap_err().message.contains("unknown object type \"spere\""));
    }
}
