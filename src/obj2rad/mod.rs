//! `obj2rad`: Wavefront `.OBJ` to Radiance scene text, as Radiance's
//! obj2rad writes it: planar faces become polygons, non-planar or smoothed
//! faces are cut into triangles, and triangles with bent normals get a
//! `Phong` texfunc of `tmesh.cal` with barycentric coefficients. Materials
//! come from `usemtl`, group names, `-m` mapping rules, or `white`.

pub mod mapping;

use std::io::Write;

use crate::io::cformat::push_g;
use crate::oconv::overlap::{cross, dot};
use crate::wavefront::{
    flat_tri, floats, normalize_as_built, Flatness, Statements, OBJ2RAD_LIMITS,
};
use crate::{Vec3, FTINY};
use mapping::{Rule, QUALIFIERS, Q_FAC, Q_GRP, Q_MAP, Q_MTL, Q_OBJ};

/// obj2rad's settings.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// `-o`: the object name before any `o` statement (`unnamed`).
    pub object: Option<String>,
    /// `-n`: list the qualifiers instead of converting.
    pub names: bool,
    /// `-m`: mapping rules (as read).
    pub mapping: Option<Vec<Rule>>,
    /// `-f`: ignore vertex normals.
    pub flatten: bool,
}

/// A message obj2rad prints as a whole line (no program name) before it
/// exits with status 1.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Failure(pub String);

type Res<T> = Result<T, Failure>;

fn io_fail(e: std::io::Error) -> Failure {
    Failure(format!("write error: {}", crate::error::strerror(&e)))
}

/// Vertex indices of a corner as obj2rad resolves them (a zero normal
/// counts as none).
#[derive(Clone, Copy, Debug)]
struct Ndx {
    v: usize,
    vn: Option<usize>,
}

struct Converter<'a, W: Write> {
    opts: &'a Options,
    out: &'a mut W,
    inpfile: &'a str,
    v: Vec<Vec3>,
    vn: Vec<Vec3>,
    nvt: usize,
    matname: Vec<u8>,
    mapname: Vec<u8>,
    groups: Vec<Vec<u8>>,
    objname: Vec<u8>,
    faceno: i32,
    ndegen: usize,
    n0norm: usize,
    /// Output not yet written.
    buf: Vec<u8>,
}

impl<W: Write> Converter<'_, W> {
    fn syntax(&self, st: &Statements, what: &str) -> Failure {
        Failure(format!("{}: Wavefront syntax error near line {}: {what}", self.inpfile, st.lineno))
    }

    fn cvtndx(&self, word: &[u8]) -> Option<Ndx> {
        let c = crate::wavefront::corner(word, self.v.len(), self.nvt, self.vn.len())?;
        let vn = c.vn.map(|i| i as usize).filter(|&i| dot(self.vn[i], self.vn[i]) > FTINY);
        Some(Ndx { v: c.v as usize, vn })
    }

    /// `getmtl`: `None` drops the face.
    fn material(&self) -> Option<&[u8]> {
        let Some(rules) = &self.opts.mapping else {
            if !self.matname.is_empty() {
                return Some(&self.matname);
            }
            if let Some(g) = self.groups.first() {
                return Some(g);
            }
            return Some(b"white");
        };
        let rule = rules.iter().rev().find(|r| self.matches(r))?;
        (rule.material != b"void").then_some(rule.material.as_slice())
    }

    fn matches(&self, r: &Rule) -> bool {
        let named = |q: usize, value: &[u8]| match &r.conds[q] {
            None => true,
            Some(m) => !value.is_empty() && m.matches_name(value),
        };
        named(Q_MTL, &self.matname)
            && named(Q_MAP, &self.mapname)
            && r.conds[Q_GRP].as_ref().is_none_or(|m| self.groups.iter().any(|g| m.matches_name(g)))
            && named(Q_OBJ, &self.objname)
            && r.conds[Q_FAC].as_ref().is_none_or(|m| m.matches_number(self.faceno))
    }

    /// `getonm` appended to `out`: the object name, else the groups
    /// joined by dots (cut as Radiance's 64-byte buffer cuts it), else the
    /// default.
    fn push_object_name(&self, out: &mut Vec<u8>) {
        if !self.objname.is_empty() {
            out.extend_from_slice(&self.objname);
            return;
        }
        if self.groups.is_empty() {
            out.extend_from_slice(self.opts.object.as_deref().unwrap_or("unnamed").as_bytes());
            return;
        }
        let start = out.len();
        for g in &self.groups {
            if out.len() > start {
                out.push(b'.');
            }
            for &c in g {
                out.push(c);
                if out.len() - start >= 62 {
                    return;
                }
            }
        }
    }

    /// `\n<mat> polygon <name>.<face>\n0\n0\n<n>\n`
    fn push_polygon_head(&self, out: &mut Vec<u8>, mat: &[u8], nreals: usize) {
        out.push(b'\n');
        out.extend_from_slice(mat);
        out.extend_from_slice(b" polygon ");
        self.push_object_name(out);
        out.extend_from_slice(format!(".{}\n0\n0\n{nreals}\n", self.faceno).as_bytes());
    }

    fn put(&mut self, bytes: &[u8]) -> Res<()> {
        self.buf.extend_from_slice(bytes);
        self.spill()
    }

    /// Write out the buffer once it is big.
    fn spill(&mut self) -> Res<()> {
        if self.buf.len() >= 1 << 16 {
            self.out.write_all(&self.buf).map_err(io_fail)?;
            self.buf.clear();
        }
        Ok(())
    }

    fn pvect(&mut self, p: Vec3) -> Res<()> {
        for c in [p.x, p.y, p.z] {
            self.buf.push(b' ');
            push_g(&mut self.buf, c, 18, 12);
        }
        self.buf.push(b'\n');
        self.spill()
    }

    fn statement(&mut self, st: &Statements, unknown: &mut usize) -> Res<()> {
        let n = st.len();
        match st.word(0) {
            b"v" => {
                let p = floats::<3>(st).ok_or_else(|| self.syntax(st, "Bad vertex"))?;
                self.v.push(Vec3::from_array(p));
            }
            b"vn" => {
                let n = floats::<3>(st).ok_or_else(|| self.syntax(st, "Bad normal"))?;
                let mut nv = Vec3::from_array(n);
                if normalize_as_built(&mut nv) == 0.0 {
                    self.n0norm += 1;
                }
                self.vn.push(nv);
            }
            b"vt" => {
                if floats::<2>(st).is_some() {
                    self.nvt += 1;
                } else {
                    *unknown += 1;
                }
            }
            b"f" => {
                self.faceno += 1;
                let words: Vec<&[u8]> = (1..n).map(|i| st.word(i)).collect();
                match words.len() {
                    0..=2 => return Err(self.syntax(st, "Too few vertices")),
                    3 => {
                        if self.triangle(words[0], words[1], words[2])? == 0 {
                            return Err(self.syntax(st, "Bad triangle"));
                        }
                    }
                    _ => {
                        if self.face(words)? == 0 {
                            return Err(self.syntax(st, "Bad face"));
                        }
                    }
                }
            }
            b"usemtl" => {
                if n >= 2 {
                    self.matname = st.word(1).to_vec();
                }
            }
            b"usemap" => {
                if n >= 2 {
                    self.mapname = if st.word(1) == b"off" { Vec::new() } else { [st.word(1), b".hdr"].concat() };
                }
            }
            b"o" => {
                if n >= 2 {
                    self.objname = st.word(1).to_vec();
                }
            }
            b"g" => {
                self.groups = (1..n).map(|i| st.word(i).to_vec()).take_while(|g| !g.is_empty()).collect();
            }
            w if w[0] == b'#' => {
                let mut line = Vec::new();
                for i in 0..n {
                    if i > 0 {
                        line.push(b' ');
                    }
                    line.extend_from_slice(st.word(i));
                }
                line.push(b'\n');
                self.put(&line)?;
            }
            _ => *unknown += 1,
        }
        Ok(())
    }

    /// `nonplanar`: are the face's corners off one plane (or smoothed)?
    fn nonplanar(&self, words: &[&[u8]]) -> bool {
        let Some(c0) = self.cvtndx(words[0]) else { return false };
        if !self.opts.flatten && c0.vn.is_some() {
            return true;
        }
        if words.len() < 4 {
            return false;
        }
        let p0 = self.v[c0.v];
        let Some(c1) = self.cvtndx(words[1]) else { return false };
        let mut nsum = Vec3::ZERO;
        let mut v2 = self.v[c1.v] - p0;
        for (i, w) in words.iter().enumerate().skip(2) {
            let v1 = v2;
            let Some(c) = self.cvtndx(w) else { return false };
            v2 = self.v[c.v] - p0;
            let mut newn = cross(v1, v2);
            let k = (i - 2) as f64;
            if normalize_as_built(&mut newn) == 0.0 {
                if i < 3 {
                    return true;
                }
                nsum += nsum * (1.0 / k);
                continue;
            }
            let d = dot(newn, nsum);
            if d >= 0.0 {
                if d < (1.0 - FTINY) * k {
                    return true;
                }
                nsum += newn;
            } else {
                if d > -(1.0 - FTINY) * k {
                    return true;
                }
                nsum += newn * -1.0;
            }
        }
        false
    }

    /// `putface`: 1 done, 0 a bad vertex, −1 dropped.
    fn face(&mut self, mut words: Vec<&[u8]>) -> Res<i32> {
        if self.nonplanar(&words) {
            while words.len() > 2 {
                if self.triangle(words[0], words[1], words[2])? == 0 {
                    return Ok(0);
                }
                let first = words[0];
                words.remove(0);
                words.remove(0);
                words.push(first);
            }
            return Ok(1);
        }
        let mut out = std::mem::take(&mut self.buf);
        let Some(mat) = self.material() else {
            self.buf = out;
            return Ok(-1);
        };
        self.push_polygon_head(&mut out, mat, 3 * words.len());
        self.buf = out;
        for w in words {
            let Some(c) = self.cvtndx(w) else { return Ok(0) };
            self.pvect(self.v[c.v])?;
        }
        Ok(1)
    }

    /// `puttri`: 1 done, 0 a bad vertex, −1 dropped (void or degenerate).
    fn triangle(&mut self, w1: &[u8], w2: &[u8], w3: &[u8]) -> Res<i32> {
        if self.material().is_none() {
            return Ok(-1);
        }
        let (Some(a), Some(b), Some(c)) = (self.cvtndx(w1), self.cvtndx(w2), self.cvtndx(w3)) else {
            return Ok(0);
        };
        let p = [self.v[a.v], self.v[b.v], self.v[c.v]];
        let normals = match (a.vn, b.vn, c.vn) {
            (Some(x), Some(y), Some(z)) => Some([self.vn[x], self.vn[y], self.vn[z]]),
            _ => None,
        };
        let flatness = normals.map_or(Flatness::Flat, |n| flat_tri(p, n));
        let mut smooth = match flatness {
            Flatness::Degenerate => {
                self.ndegen += 1;
                return Ok(-1);
            }
            Flatness::Flat | Flatness::ReversedFlat => false,
            Flatness::Bent | Flatness::ReversedBent => true,
        };
        if self.opts.flatten {
            smooth = false;
        }
        let bary = if smooth { barycentric(p) } else { None };
        let mut text = std::mem::take(&mut self.buf);
        let mut mat = self.material().unwrap_or_default();
        if let (Some((ax, tm)), Some(n)) = (bary, normals) {
            text.push(b'\n');
            text.extend_from_slice(mat);
            text.extend_from_slice(b" texfunc Phong\n4 dx dy dz tmesh.cal\n0\n");
            text.extend_from_slice(format!("10\t{ax}\n").as_bytes());
            for i in 0..3 {
                let (a, b) = (n[0][i] - n[2][i], n[1][i] - n[2][i]);
                text.extend_from_slice(
                    format!(
                        "{:14.8} {:14.8} {:14.8}\n",
                        tm[0][0] * a + tm[1][0] * b,
                        tm[0][1] * a + tm[1][1] * b,
                        tm[0][2] * a + tm[1][2] * b + n[2][i]
                    )
                    .as_bytes(),
                );
            }
            mat = b"Phong";
        }
        self.push_polygon_head(&mut text, mat, 9);
        self.buf = text;
        let order = if matches!(flatness, Flatness::ReversedFlat | Flatness::ReversedBent) { [2, 1, 0] } else { [0, 1, 2] };
        for k in order {
            self.pvect(p[k])?;
        }
        Ok(1)
    }
}

/// `comp_baryc`: the projection axis and the two rows of barycentric
/// coefficients, `None` for a degenerate triangle.
fn barycentric(v: [Vec3; 3]) -> Option<(usize, [[f64; 3]; 2])> {
    crate::mesh::triangle::barycentric_map(v)
}

/// A name list entry of `-n`, sorted as Radiance's `findid` keeps them.
fn insert_sorted(list: &mut Vec<Vec<u8>>, name: &[u8]) {
    if let Err(k) = list.binary_search_by(|x| x.as_slice().cmp(name)) {
        list.insert(k, name.to_vec());
    }
}

/// `-n`: the qualifier values the file uses.
fn write_names(text: &[u8], inpfile: &str, out: &mut impl Write) -> Res<()> {
    let mut st = Statements::new(text, OBJ2RAD_LIMITS);
    let mut quals: [Vec<Vec<u8>>; 4] = Default::default();
    let mut faces = 0;
    while st.next_statement() {
        warn_truncated(&st);
        let n = st.len();
        match st.word(0) {
            b"f" => faces += 1,
            b"usemtl" if n >= 2 => insert_sorted(&mut quals[Q_MTL], st.word(1)),
            b"usemap" if n >= 2 && st.word(1) != b"off" => insert_sorted(&mut quals[Q_MAP], st.word(1)),
            b"o" if n >= 2 => insert_sorted(&mut quals[Q_OBJ], st.word(1)),
            b"g" => {
                for i in 1..n {
                    insert_sorted(&mut quals[Q_GRP], st.word(i));
                }
            }
            _ => {}
        }
    }
    let mut text = format!("filename \"{inpfile}\"\nfiletype \"Wavefront\"\n").into_bytes();
    for (q, list) in quals.iter().enumerate() {
        if !list.is_empty() {
            text.extend_from_slice(format!("qualifier {} begin\n", QUALIFIERS[q]).as_bytes());
            for name in list {
                text.extend_from_slice(&[b"\"".as_slice(), name, b"\"\n"].concat());
            }
            text.extend_from_slice(b"end\n");
        }
    }
    text.extend_from_slice(format!("qualifier Face begin\n[1:{faces}]\nend\n").as_bytes());
    out.write_all(&text).map_err(io_fail)
}

fn warn_truncated(st: &Statements) {
    if st.truncated {
        eprintln!("warning: line {}: too many arguments (limit {})", st.lineno, OBJ2RAD_LIMITS.maxarg - 1);
    }
}

/// Convert (or with `-n` list) the OBJ `text`; `inpfile` names it,
/// `command` is the command line echoed as the first comment.
pub fn obj2rad(text: &[u8], inpfile: &str, command: &str, opts: &Options, out: &mut impl Write) -> Res<()> {
    if opts.names {
        write_names(text, inpfile, out)?;
        return out.flush().map_err(io_fail);
    }
    out.write_all(format!("# {command}\n").as_bytes()).map_err(io_fail)?;
    let mut c = Converter {
        opts,
        out,
        inpfile,
        v: Vec::new(),
        vn: Vec::new(),
        nvt: 0,
        matname: Vec::new(),
        mapname: Vec::new(),
        groups: Vec::new(),
        objname: Vec::new(),
        faceno: 0,
        ndegen: 0,
        n0norm: 0,
        buf: Vec::with_capacity(1 << 17),
    };
    let mut st = Statements::new(text, OBJ2RAD_LIMITS);
    let (mut nstats, mut unknown) = (0usize, 0usize);
    while st.next_statement() {
        warn_truncated(&st);
        if let Err(f) = c.statement(&st, &mut unknown) {
            // What was converted before the error is still written.
            c.out.write_all(&c.buf).map_err(io_fail)?;
            return Err(f);
        }
        nstats += 1;
    }
    let mut tail = format!(
        "\n# Done processing file: {inpfile}\n# {} lines, {nstats} statements, {unknown} unrecognized\n",
        st.lineno
    );
    if c.ndegen > 0 {
        tail.push_str(&format!("# {} degenerate faces\n", c.ndegen));
    }
    if c.n0norm > 0 {
        tail.push_str(&format!("# {} invalid (zero) normals\n", c.n0norm));
    }
    c.buf.extend_from_slice(tail.as_bytes());
    c.out.write_all(&c.buf).map_err(io_fail)?;
    c.out.flush().map_err(io_fail)
}

/// Parse `-m`'s file.
pub fn read_mapping(file: &str) -> Res<Vec<Rule>> {
    let text = std::fs::read(file).map_err(|_| Failure(format!("{file}: cannot open")))?;
    mapping::parse(&text, file).map_err(Failure)
}

/// The `printargs` line: argv[0]'s base name, then the words, quoted as
/// Radiance quotes them.
pub fn command_line(argv: &[String]) -> String {
    let mut words: Vec<String> = Vec::with_capacity(argv.len());
    for (i, a) in argv.iter().enumerate() {
        let w = if i == 0 { a.rsplit('/').next().unwrap_or(a) } else { a.as_str() };
        words.push(crate::io::header::quote_word(w));
    }
    words.join(" ")
}
