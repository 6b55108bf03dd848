//! Reading the OBJ text into triangles (wfconv's `wfreadobj`), in parallel
//! chunks and with the result, messages included, exactly the serial
//! reading's.
//!
//! The text is cut after newlines into chunks, each read in two passes:
//! 1. statements: vertices, normals and texture coordinates are converted,
//!    faces kept as their corners' numbers with the list sizes the chunk had
//!    read before them, material and group names kept in order;
//! 2. faces: once the earlier chunks' list sizes and last material and group
//!    are known, the faces are resolved against the whole lists and cut
//!    into triangles; warnings are kept as events, in order.
//!
//! Then the chunks are joined in order: messages printed until the first
//! error, triangle numbers (in zero-area warnings) counted on from the
//! earlier chunks' triangles, line numbers from their lines. A chunk is
//! read as if its first line began a line of the serial reading; if the
//! chunk before it ends its last statement elsewhere (a line longer than
//! the reading buffer, or a continued line, across the cut), the whole text
//! is read again as one chunk.


use rayon::prelude::*;

use super::faces;
use super::{Mesh, Tri};
use crate::error::{Error, Result};
use crate::oconv::overlap::{face_setup, Face};
use crate::scene::modifiers::ModifierTable;
use crate::scene::object::Location;
use crate::scene::{ObjType, Object, Scene};
use crate::wavefront::{
    corner_numbers, flat_tri, floats, normalize_as_built, resolve_corner, Corner, Flatness, Statements, Vertices,
    OBJ2MESH_LIMITS,
};
use crate::Vec3;

/// Chunks are about this long (and the text is read as one below it).
const CHUNK: usize = 1 << 20;

/// A statement the face pass needs.
enum Rec {
    /// A face: its corners' numbers at `corners[first..first + n]`, the
    /// vertex, texture and normal counts the chunk had read before it, and
    /// its line in the chunk.
    Face { first: usize, n: usize, counts: [usize; 3], line: usize },
    Material(Vec<u8>),
    Group(Vec<u8>),
}

/// The first pass over one chunk.
struct Parsed {
    verts: Vertices,
    corners: Vec<[i32; 3]>,
    recs: Vec<Rec>,
    /// A syntax error (line in the chunk, what) that ends the chunk.
    error: Option<(usize, &'static str)>,
    /// Where the chunk's last statement ended.
    end: usize,
    lines: usize,
    nstats: usize,
    unknown: usize,
}

fn parse_chunk(text: &[u8], start: usize, limit: usize) -> Parsed {
    let mut p = Parsed {
        verts: Vertices::default(),
        corners: Vec::new(),
        recs: Vec::new(),
        error: None,
        end: start,
        lines: 0,
        nstats: 0,
        unknown: 0,
    };
    let mut st = Statements::span(text, start, limit, OBJ2MESH_LIMITS);
    while st.next_statement() {
        if let Err(what) = parse_statement(&st, &mut p) {
            p.error = Some((st.lineno, what));
            break;
        }
        p.nstats += 1;
    }
    p.end = st.pos();
    p.lines = st.lineno;
    p
}

fn parse_statement(st: &Statements, p: &mut Parsed) -> std::result::Result<(), &'static str> {
    let w0 = st.word(0);
    match w0 {
        b"v" => p.verts.v.push(floats::<3>(st).ok_or("bad vertex")?),
        b"vn" => {
            let mut nv = Vec3::from_array(floats::<3>(st).ok_or("bad normal")?);
            if normalize_as_built(&mut nv) == 0.0 {
                return Err("zero normal");
            }
            p.verts.vn.push(nv.to_array());
        }
        b"vt" => match floats::<2>(st) {
            Some(uv) => p.verts.vt.push(uv),
            None => p.unknown += 1,
        },
        b"f" => {
            let n = st.len() - 1;
            if n <= 2 {
                return Err("too few vertices");
            }
            let first = p.corners.len();
            p.corners.extend((1..=n).map(|i| corner_numbers(st.word(i))));
            let counts = [p.verts.v.len(), p.verts.vt.len(), p.verts.vn.len()];
            p.recs.push(Rec::Face { first, n, counts, line: st.lineno });
        }
        b"usemtl" => p.recs.push(Rec::Material(st.word(1).to_vec())),
        b"g" => p.recs.push(Rec::Group(st.word(1).to_vec())),
        b"usemap" | b"o" => {}
        _ if w0[0] == b'#' => {}
        _ => p.unknown += 1,
    }
    Ok(())
}

/// What the face pass tells, in order.
enum Event {
    Warning(String),
    /// A triangle of zero area, numbered by the triangles kept before it
    /// in the chunk.
    ZeroArea(usize),
}

/// The face pass's result for one chunk.
struct Made {
    tris: Vec<Tri>,
    faces: Vec<Face>,
    lo: Vec3,
    hi: Vec3,
    uvlim: [[f64; 2]; 2],
    /// Whether the chunk's last triangle set up was of zero area (`None`:
    /// it set up none).
    leftover: Option<bool>,
    events: Vec<Event>,
    error: Option<Error>,
}

/// Where a chunk starts in the whole: list sizes, lines, material and
/// group before it.
#[derive(Clone, Default)]
struct Before {
    counts: [usize; 3],
    lines: usize,
    material: Vec<u8>,
    group: Vec<u8>,
}

/// The face pass's state in one chunk.
struct FacePass<'a> {
    name: &'a str,
    verts: &'a Vertices,
    mods: &'a ModifierTable,
    havemats: bool,
    /// List sizes at the current face.
    counts: [usize; 3],
    material: Vec<u8>,
    group: Vec<u8>,
    made: Made,
    scratch: Object,
}

impl FacePass<'_> {
    fn syntax(&self, line: usize, what: &str) -> Error {
        Error::user(format!("{}: Wavefront syntax error near line {line}: {what}", self.name))
    }

    fn warn(&mut self, w: impl Into<String>) {
        self.made.events.push(Event::Warning(w.into()));
    }

    fn corner(&self, n: [i32; 3]) -> Option<Corner> {
        resolve_corner(n, self.counts[0], self.counts[1], self.counts[2])
    }

    fn pos(&self, c: Corner) -> Vec3 {
        self.verts.pos(c)
    }

    /// `getmod`: the material of the next triangle.
    fn material(&self) -> Result<i32> {
        if !self.havemats || self.material == b"void" {
            return Ok(-1);
        }
        let name = if !self.material.is_empty() {
            &self.material
        } else if !self.group.is_empty() {
            &self.group
        } else {
            return Ok(-1);
        };
        let name = String::from_utf8_lossy(name);
        match self.mods.lookup(&name) {
            Some(m) => Ok(m as i32),
            None => Err(Error::user(format!("{}: undefined modifier \"{name}\"", self.name))),
        }
    }

    /// One face statement (corners `c`).
    fn face_statement(&mut self, c: &[[i32; 3]], line: usize) -> Result<()> {
        if c.len() == 3 {
            match [0, 1, 2].map(|i| self.corner(c[i])) {
                [Some(a), Some(b), Some(cc)] => self.triangle([a, b, cc]),
                _ => {
                    self.warn("bad vertex reference");
                    Err(self.syntax(line, "bad triangle"))
                }
            }
        } else if !self.face(c)? {
            Err(self.syntax(line, "bad face"))
        } else {
            Ok(())
        }
    }

    /// `putface`: a face of more than three corners. False for a bad
    /// vertex reference (the "bad face" error).
    fn face(&mut self, c: &[[i32; 3]]) -> Result<bool> {
        let k = c.len();
        let mut ax = None;
        for i in (0..=k - 3).rev() {
            if let [Some(a), Some(b), Some(cc)] = [i, i + 1, i + 2].map(|j| self.corner(c[j])) {
                ax = faces::dominant_axis([a, b, cc].map(|x| self.pos(x)));
                if ax.is_some() {
                    break;
                }
            }
        }
        let Some(ax) = ax else {
            return Ok(true); // a degenerate face is ignored
        };
        let ax = (ax + 1) % 3;
        let ay = (ax + 1) % 3;
        let mut corners = Vec::with_capacity(k);
        let mut flat = Vec::with_capacity(k);
        for &n in c {
            let Some(c) = self.corner(n) else {
                self.warn("bad vertex reference");
                return Ok(false);
            };
            let p = self.pos(c);
            corners.push(c);
            flat.push([p[ax], p[ay]]);
        }
        let reverse = faces::area(&flat) < 0.0;
        let simple = faces::triangulate(&flat, |a, b, c| {
            if reverse {
                self.triangle([corners[c], corners[b], corners[a]])
            } else {
                self.triangle([corners[a], corners[b], corners[c]])
            }
        })?;
        if !simple {
            self.warn(format!("self-intersecting face with {k} vertices"));
        }
        Ok(true)
    }

    /// `puttri` and `cvtri`: one triangle, kept unless degenerate.
    fn triangle(&mut self, mut c: [Corner; 3]) -> Result<()> {
        let mat = self.material()?;
        let verts = self.verts;
        let mut vn = None;
        if let [Some(a), Some(b), Some(cc)] = c.map(|x| x.vn) {
            let n = [a, b, cc].map(|i| Vec3::from_array(verts.vn[i as usize]));
            let p = c.map(|x| verts.pos(x));
            let fl = flat_tri(p, n);
            match fl {
                Flatness::Degenerate => {
                    self.warn("degenerate triangle");
                    return Ok(());
                }
                Flatness::Flat | Flatness::Bent => {}
                Flatness::ReversedFlat | Flatness::ReversedBent => c.swap(0, 2),
            }
            if matches!(fl, Flatness::Bent | Flatness::ReversedBent) {
                vn = Some([c[0].vn, c[1].vn, c[2].vn].map(|x| x.unwrap_or(0)));
            }
        }
        let vt = match c.map(|x| x.vt) {
            [Some(a), Some(b), Some(cc)] => Some([a, b, cc]),
            _ => None,
        };
        let p = c.map(|x| verts.pos(x));
        self.scratch.rargs.clear();
        for q in &p {
            self.scratch.rargs.extend_from_slice(&q.to_array());
        }
        // Set up without its warning, which names the triangle by its
        // number in the whole file: the join prints it.
        let f = face_setup(&self.scratch, false)?;
        let m = &mut self.made;
        m.leftover = Some(f.area == 0.0);
        if f.area == 0.0 {
            m.events.push(Event::ZeroArea(m.tris.len()));
            return Ok(());
        }
        for q in &p {
            m.lo = m.lo.min(*q);
            m.hi = m.hi.max(*q);
        }
        if let Some(t) = vt {
            for uv in t.map(|i| verts.vt[i as usize]) {
                for j in 0..2 {
                    m.uvlim[0][j] = m.uvlim[0][j].min(uv[j]);
                    m.uvlim[1][j] = m.uvlim[1][j].max(uv[j]);
                }
            }
        }
        m.tris.push(Tri { v: c.map(|x| x.v), vn, vt, mat });
        m.faces.push(f);
        Ok(())
    }
}

fn no_triangles() -> Made {
    Made {
        tris: Vec::new(),
        faces: Vec::new(),
        lo: Vec3::splat(f64::MAX),
        hi: Vec3::splat(-f64::MAX),
        uvlim: [[f64::MAX; 2], [-f64::MAX; 2]],
        leftover: None,
        events: Vec::new(),
        error: None,
    }
}

/// The face pass over one chunk.
fn make_chunk(p: &Parsed, before: &Before, verts: &Vertices, mods: &ModifierTable, name: &str, havemats: bool) -> Made {
    let mut fp = FacePass {
        name,
        verts,
        mods,
        havemats,
        counts: before.counts,
        material: before.material.clone(),
        group: before.group.clone(),
        made: no_triangles(),
        scratch: Object {
            otype: ObjType::Polygon,
            name: Default::default(),
            modifier: None,
            sargs: Box::default(),
            rargs: Vec::with_capacity(9),
            loc: Location::new(name, 0),
        },
    };
    for r in &p.recs {
        match r {
            Rec::Face { first, n, counts, line } => {
                for (k, c) in fp.counts.iter_mut().enumerate() {
                    *c = before.counts[k] + counts[k];
                }
                if let Err(e) = fp.face_statement(&p.corners[*first..first + n], before.lines + line) {
                    fp.made.error = Some(e);
                    return fp.made;
                }
            }
            Rec::Material(m) => fp.material.clone_from(m),
            Rec::Group(g) => fp.group.clone_from(g),
        }
    }
    if let Some((line, what)) = p.error {
        fp.made.error = Some(fp.syntax(before.lines + line, what));
    }
    fp.made
}

/// Chunk starts: about every `chunk` bytes, just after a newline that
/// does not follow a backslash.
fn chunk_starts(text: &[u8], chunk: usize) -> Vec<usize> {
    let mut starts = vec![0];
    let mut at = chunk;
    while at < text.len() {
        let Some(k) = (at..text.len()).find(|&k| text[k] == b'\n' && text[k - 1] != b'\\') else {
            break;
        };
        if k + 1 < text.len() {
            starts.push(k + 1);
        }
        at = k + 1 + chunk;
    }
    starts
}

/// Read the OBJ text into triangles (`wfreadobj`) in chunks of about
/// `chunk` bytes; gives the mesh or the first error, and the warnings
/// before it in order (for the caller to print).
pub(super) fn read_obj_chunked(text: &[u8], name: &str, scene: &Scene, chunk: usize) -> (Result<Mesh>, Vec<String>) {
    let mut starts = chunk_starts(text, chunk.max(1));
    let mut parsed = parse_all(text, &starts);
    // A chunk must begin where the one before it ended (unless that one
    // stopped at an error): otherwise read the text as one chunk.
    if starts.windows(2).zip(&parsed).any(|(s, p)| p.error.is_none() && p.end != s[1]) {
        starts = vec![0];
        parsed = parse_all(text, &starts);
    }
    // Keep the chunks up to the first with an error.
    if let Some(k) = parsed.iter().position(|p| p.error.is_some()) {
        parsed.truncate(k + 1);
    }
    let mut befores = Vec::with_capacity(parsed.len());
    let mut b = Before::default();
    for p in &parsed {
        befores.push(b.clone());
        b.counts[0] += p.verts.v.len();
        b.counts[1] += p.verts.vt.len();
        b.counts[2] += p.verts.vn.len();
        b.lines += p.lines;
        for r in &p.recs {
            match r {
                Rec::Material(m) => b.material.clone_from(m),
                Rec::Group(g) => b.group.clone_from(g),
                Rec::Face { .. } => {}
            }
        }
    }
    let mut verts = Vertices::default();
    for p in &mut parsed {
        verts.v.append(&mut p.verts.v);
        verts.vt.append(&mut p.verts.vt);
        verts.vn.append(&mut p.verts.vn);
    }
    let mods = ModifierTable::from_objects(&scene.objects);
    let havemats = !scene.is_empty();
    let made: Vec<Made> = parsed
        .par_iter()
        .zip(&befores)
        .map(|(p, b)| make_chunk(p, b, &verts, &mods, name, havemats))
        .collect();
    let (nstats, unknown) = parsed.iter().fold((0, 0), |(n, u), p| (n + p.nstats, u + p.unknown));
    drop(parsed);
    join(made, verts, scene.len(), nstats, unknown)
}

fn parse_all(text: &[u8], starts: &[usize]) -> Vec<Parsed> {
    (0..starts.len())
        .into_par_iter()
        .map(|i| parse_chunk(text, starts[i], starts.get(i + 1).copied().unwrap_or(text.len())))
        .collect()
}

/// Join the chunks' triangles and messages in order.
fn join(made: Vec<Made>, verts: Vertices, first: usize, nstats: usize, unknown: usize) -> (Result<Mesh>, Vec<String>) {
    let mut messages = Vec::new();
    let ntri = made.iter().map(|m| m.tris.len()).sum();
    let mut mesh = Mesh {
        verts,
        tris: Vec::with_capacity(ntri),
        faces: Vec::with_capacity(ntri),
        lo: Vec3::splat(f64::MAX),
        hi: Vec3::splat(-f64::MAX),
        uvlim: [[f64::MAX; 2], [-f64::MAX; 2]],
        leftover: false,
    };
    for mut m in made {
        for e in m.events.drain(..) {
            messages.push(match e {
                Event::Warning(w) => w,
                Event::ZeroArea(k) => format!("zero area for polygon \"t{}\"", first + mesh.tris.len() + k),
            });
        }
        if let Some(e) = m.error {
            return (Err(e), messages);
        }
        mesh.tris.append(&mut m.tris);
        mesh.faces.append(&mut m.faces);
        mesh.lo = mesh.lo.min(m.lo);
        mesh.hi = mesh.hi.max(m.hi);
        for j in 0..2 {
            mesh.uvlim[0][j] = mesh.uvlim[0][j].min(m.uvlim[0][j]);
            mesh.uvlim[1][j] = mesh.uvlim[1][j].max(m.uvlim[1][j]);
        }
        if let Some(l) = m.leftover {
            mesh.leftover = l;
        }
    }
    if unknown > 0 {
        messages.push(format!("{unknown} of {nstats} statements unrecognized"));
    }
    (Ok(mesh), messages)
}

/// Read the OBJ text into triangles, printing the warnings.
pub(super) fn read_obj(text: &[u8], name: &str, scene: &Scene) -> Result<Mesh> {
    let (mesh, messages) = read_obj_chunked(text, name, scene, CHUNK);
    for m in messages {
        crate::error::warning(m);
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::SceneReader;
    use proptest::prelude::*;

    /// Everything a reading gives, as text: the mesh (or the error) and the
    /// messages.
    fn outcome(text: &[u8], scene: &Scene, chunk: usize) -> String {
        let (mesh, messages) = read_obj_chunked(text, "in.obj", scene, chunk);
        let mesh = match mesh {
            Ok(m) => format!(
                "{:?} {:?} {:?} {:?} {:?} {:?} {:?} {}",
                m.verts, m.tris, m.faces, m.lo, m.hi, m.uvlim, m.leftover, m.faces.len()
            ),
            Err(e) => format!("error {e:?}"),
        };
        format!("{mesh}\n{}", messages.join("\n"))
    }

    fn materials() -> Scene {
        let mut r = SceneReader::new();
        // Reading a string cannot fail for this well-formed text.
        r.read_str("void plastic red 0 0 5 1 0 0 0 0\nvoid plastic blue 0 0 5 0 0 1 0 0\n", "m.rad").unwrap();
        r.finish()
    }

    /// Read serially and in chunks of every size up to `max`: the same.
    fn same_in_chunks(text: &str, scene: &Scene, max: usize) {
        let serial = outcome(text.as_bytes(), scene, usize::MAX);
        for chunk in 1..=max {
            assert_eq!(outcome(text.as_bytes(), scene, chunk), serial, "chunks of {chunk} bytes");
        }
    }

    const GOOD: &str = "# a mesh\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\nvn 0 0.1 1\n\
        usemtl red\nf 1/1/1 2/2/2 3/3/1\ng blue\nusemtl\nf -4 -3 -1\nv 2 0 0.5\nv 2 1 0\nf 2 5 6 3\nxyz 1\nvt bad\n\
        f 1 1 2\nf 1 2 3 4 2 3\nusemtl void\nf 4 3 2 1\nf 1 2 3\\\n\n";

    #[test]
    fn chunks_read_as_the_whole() {
        let serial = outcome(GOOD.as_bytes(), &materials(), usize::MAX);
        assert!(serial.contains("zero area for polygon \"t6\""), "{serial}");
        assert!(serial.contains("statements unrecognized"), "{serial}");
        assert!(serial.contains("self-intersecting face with 6 vertices"), "{serial}");
        same_in_chunks(GOOD, &materials(), GOOD.len() + 1);
        same_in_chunks(GOOD, &Scene::default(), 40);
    }

    #[test]
    fn errors_and_warnings_keep_their_order_and_lines() {
        let cases = [
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\nv 1 1 1\nf 1 2 3\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 9\nf 1 2 3\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 1 x 2\nf 1 2 3\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 1 2\nf 1 2\n",
            "v 0 0 0\nvn 0 0 0\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl green\nf 1 2 3\n",
            "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\nf 1 2 -4\r\n",
            "v 0 0 \\\n0\nv 1 0 0\nv 0 1 0\nf 1 \\\n 2 3\nf 1 2 4\n",
        ];
        for text in cases {
            let serial = outcome(text.as_bytes(), &materials(), usize::MAX);
            assert!(serial.contains("error"), "{text:?}: {serial}");
            same_in_chunks(text, &materials(), text.len() + 1);
        }
        let (err, messages) = read_obj_chunked(cases[0].as_bytes(), "in.obj", &Scene::default(), 8);
        assert_eq!(messages, vec!["bad vertex reference".to_string()]);
        let err = err.err().map(|e| e.message).unwrap_or_default();
        assert_eq!(err, "in.obj: Wavefront syntax error near line 5: bad triangle");
    }

    #[test]
    fn long_lines_across_chunks_fall_back_to_one() {
        // A line longer than the reading buffer is read as several
        // statements; cut into chunks it must still be.
        let long = format!("v 0 0 0\nv 1 0 0\nv 0 1 0\n# {}\nf 1 2 3\n# {}\nf 1 2 3\n", "x ".repeat(6000), "y".repeat(9000));
        // A continued line ending in a carriage return and newline runs on
        // past the newline a chunk is cut after.
        let crlf = "v 0 0 \\\r\n0\r\nv 1 0 0\r\nv 0 1 \\\r\n0\r\nf 1 \\\r\n2 3\r\nf 1 2 4\r\n";
        same_in_chunks(crlf, &Scene::default(), crlf.len() + 1);
        let runs_on = (1..crlf.len()).any(|chunk| {
            let starts = chunk_starts(crlf.as_bytes(), chunk);
            let parsed = parse_all(crlf.as_bytes(), &starts);
            starts.windows(2).zip(&parsed).any(|(s, p)| p.end != s[1])
        });
        assert!(runs_on, "no cut was read across");
        for chunk in [1, 100, 5000, 8190, 8191, 8192, 12000, 20000] {
            assert_eq!(outcome(long.as_bytes(), &Scene::default(), chunk), outcome(long.as_bytes(), &Scene::default(), usize::MAX));
        }
    }

    /// Statements made of OBJ words, numbers and separators.
    fn obj_text() -> impl Strategy<Value = String> {
        let word = prop::sample::select(vec![
            "v", "vn", "vt", "f", "g", "usemtl", "red", "blue", "void", "#", "o", "1", "2", "3", "-1", "-2", "4",
            "1/1", "2//1", "3/1/1", "-1/-1/-1", "0", "0.5", "1e3", "x", "\\", "\n", "\n", "\n", "\r\n", "\r", " ",
        ]);
        prop::collection::vec(word, 0..120).prop_map(|w| w.join(" "))
    }

    proptest! {
        #[test]
        fn random_text_reads_the_same_in_chunks(text in obj_text(), chunk in 1usize..64) {
            let scene = materials();
            prop_assert_eq!(outcome(text.as_bytes(), &scene, chunk), outcome(text.as_bytes(), &scene, usize::MAX));
        }

        #[test]
        fn arbitrary_bytes_read_the_same_in_chunks(bytes in prop::collection::vec(any::<u8>(), 0..400), chunk in 1usize..64) {
            let scene = Scene::default();
            prop_assert_eq!(outcome(&bytes, &scene, chunk), outcome(&bytes, &scene, usize::MAX));
        }
    }
}
