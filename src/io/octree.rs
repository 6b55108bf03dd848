//! The Radiance octree file (`.oct`, octree-file.md): header, magic, cube,
//! scene file list, object count, the pre-order tree and, for frozen
//! octrees, the scene itself. Reading and byte-exact writing.

use std::io::BufRead;
use std::sync::Arc;

use super::cformat::format_g;
use super::header::{read_header, write_header};
use super::portable::{put_int, put_real, put_str, ByteReader};
use crate::error::{warning, Error, Result};
use crate::scene::{Location, ObjIndex, ObjType, Object, Scene};
use crate::Vec3;

/// The FORMAT value of octree headers.
pub const OCTREE_FORMAT: &str = "Radiance_octree";

/// `OCTMAGIC`: the magic number is this plus the object-index width.
const OCTMAGIC: i64 = 283;

/// Object-index width oconv writes.
pub const WRITE_WIDTH: usize = 4;

/// Most members a leaf set may have (`MAXSET`): 8191 in Radiance 6.0a,
/// whose oconv writes and whose readers accept sets that large (older
/// releases had 511).
pub const MAXSET: usize = 8191;

/// Node codes of the tree stream.
const OT_EMPTY: u8 = 0;
const OT_FULL: u8 = 1;
const OT_TREE: u8 = 2;

/// The scene's bounding cube: minimum corner and edge length, with the
/// four strings the file stores (`%.12g` when oconv wrote them).
#[derive(Clone, Debug, PartialEq)]
pub struct Cube {
    pub origin: Vec3,
    pub size: f64,
    pub strings: [String; 4],
}

impl Cube {
    /// A cube with oconv's `%.12g` strings for its exact values.
    pub fn new(origin: Vec3, size: f64) -> Cube {
        let strings = [origin.x, origin.y, origin.z, size].map(|v| format_g(v, 12));
        Cube { origin, size, strings }
    }

    /// The cube as a reader sees it: the values parsed from `strings`.
    pub fn from_strings(strings: [String; 4]) -> Cube {
        let v = strings.clone().map(|s| atof(&s));
        Cube { origin: Vec3::new(v[0], v[1], v[2]), size: v[3], strings }
    }

    /// Child `i` (bit 0 = upper x, bit 1 = upper y, bit 2 = upper z).
    pub fn child(&self, i: usize) -> (Vec3, f64) {
        child_cube(self.origin, self.size, i)
    }
}

/// Origin and size of child `i` of the cube (origin `o`, size `s`).
pub fn child_cube(o: Vec3, s: f64, i: usize) -> (Vec3, f64) {
    let h = s * 0.5;
    let mut c = o;
    if i & 1 != 0 {
        c.x += h;
    }
    if i & 2 != 0 {
        c.y += h;
    }
    if i & 4 != 0 {
        c.z += h;
    }
    (c, h)
}

/// A node of the octree: empty, a leaf set of object indices (ascending),
/// or eight children in the order of [`child_cube`].
#[derive(Clone, Debug, PartialEq)]
pub enum OctNode {
    Empty,
    Full(Arc<[ObjIndex]>),
    Tree(Box<[OctNode; 8]>),
}

impl Default for OctNode {
    fn default() -> OctNode {
        OctNode::Empty
    }
}

/// A whole octree file.
#[derive(Clone, Debug, PartialEq)]
pub struct Octree {
    /// Header lines without the FORMAT line (and without newlines).
    pub header: Vec<String>,
    pub cube: Cube,
    /// The scene files of a non-frozen octree, as given to oconv.
    pub files: Vec<String>,
    pub scene: Scene,
    pub tree: OctNode,
    /// True when the file carried its scene (empty file list).
    pub frozen: bool,
}

/// C `atof`: the longest leading prefix that is a number, else 0.
pub fn atof(s: &str) -> f64 {
    let s = s.trim_start_matches(super::header::is_c_space);
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let digits_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut ndig = i - digits_start;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let f = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        ndig += i - f;
    }
    if ndig == 0 {
        // inf/nan and hex floats are not used by Radiance files.
        return 0.0;
    }
    let mut end = i;
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        let e = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        if j > e {
            end = j;
        }
    }
    s[..end].parse().unwrap_or(0.0)
}

/// Read an octree file; `-` is standard input and `!command` the output
/// of a shell command. A non-frozen octree's scene files are re-read.
pub fn read_octree(path: &str) -> Result<Octree> {
    read_octree_as(path, true)
}

/// As [`read_octree`], but the tree is checked and not kept (`tree` is
/// empty): renderers build their own hierarchy from the scene, and an
/// octree of a million surfaces would hold hundreds of megabytes.
pub fn read_octree_scene(path: &str) -> Result<Octree> {
    read_octree_as(path, false)
}

fn read_octree_as(path: &str, keep_tree: bool) -> Result<Octree> {
    let read_from = |r: &mut dyn BufRead, name: &str| read_octree_with(r, name, keep_tree);
    if path == "-" {
        let stdin = std::io::stdin();
        return read_from(&mut stdin.lock(), "standard input");
    }
    if let Some(cmd) = path.strip_prefix('!') {
        let out = std::process::Command::new("sh")
            .arg("-c")
            .arg(cmd)
            .stderr(std::process::Stdio::inherit())
            .output()
            .map_err(|e| Error::system(format!("cannot execute \"{path}\": {e}")))?;
        let oct = read_from(&mut &out.stdout[..], path)?;
        if !out.status.success() {
            warning(format!("bad status from \"{path}\""));
        }
        return Ok(oct);
    }
    let file = std::fs::File::open(path)
        .map_err(|e| Error::io(&format!("cannot open octree file \"{path}\""), &e))?;
    read_from(&mut std::io::BufReader::new(file), path)
}

/// Read an octree from any stream; `name` appears in error messages.
pub fn read_octree_from(mut reader: impl BufRead, name: &str) -> Result<Octree> {
    read_octree_with(&mut reader, name, true)
}

/// As [`read_octree_scene`], from any reader; `name` labels errors.
pub fn read_octree_scene_from(mut reader: impl BufRead, name: &str) -> Result<Octree> {
    read_octree_with(&mut reader, name, false)
}

fn read_octree_with(mut reader: &mut dyn BufRead, name: &str, keep_tree: bool) -> Result<Octree> {
    let err = |msg: &str| Error::user(format!("({name}): {msg}"));
    let ioerr = |e: std::io::Error| Error::system(format!("({name}): read error: {e}"));
    let header = match read_header(&mut reader).map_err(ioerr)? {
        Some(h) if h.format_is(OCTREE_FORMAT) => h,
        _ => return Err(err("not an octree")),
    };
    let mut data = Vec::new();
    reader.read_to_end(&mut data).map_err(ioerr)?;
    let body = OctreeBody::decode(&data, name, keep_tree)?;
    drop(data);
    if body.files.is_empty() {
        body.check_tree(name)?;
        return Ok(body.into_octree(header.lines, Scene::default(), true));
    }
    let scene = load_scene_files(&body.files)?;
    if scene.len() as i64 != body.nobjects {
        return Err(err("bad object count; octree stale?"));
    }
    let n = scene.len();
    let nonsurface = |i: ObjIndex| i >= n || !scene.objects[i].otype.is_geometry();
    if body.has_member(&nonsurface) {
        return Err(err("modifier in tree; octree stale?"));
    }
    Ok(body.into_octree(header.lines, scene, false))
}

/// The cube of the octree file at `path`, read as oconv reads an
/// instance's octree (Radiance's `IO_BOUNDS`): header, magic, cube, file
/// list and object count are checked, the tree and scene are not read, so
/// a non-frozen octree's scene files are not opened.
pub fn read_octree_bounds(path: &str) -> Result<Cube> {
    let data = std::fs::read(path)
        .map_err(|e| Error::io(&format!("cannot open octree file \"{path}\""), &e))?;
    read_octree_bounds_from(&data, path)
}

/// [`read_octree_bounds`] of bytes in memory; `name` appears in errors.
pub fn read_octree_bounds_from(data: &[u8], name: &str) -> Result<Cube> {
    let mut rest = data;
    match read_header(&mut rest) {
        Ok(Some(h)) if h.format_is(OCTREE_FORMAT) => {}
        _ => return Err(Error::user(format!("({name}): not an octree"))),
    }
    let mut d = Decoder { r: ByteReader::new(rest), name, width: 0 };
    let (cube, _, nobjects) = d.prefix()?;
    // Radiance keeps the count in a 32-bit OBJECT.
    if i32::try_from(nobjects).is_err() {
        return Err(d.err("too many objects"));
    }
    Ok(cube)
}

/// Re-read the scene files a non-frozen octree lists.
fn load_scene_files(files: &[String]) -> Result<Scene> {
    crate::scene::reader::read_scene(files)
}

/// Does some leaf hold a member for which `f` is true?
fn tree_has(node: &OctNode, f: &dyn Fn(ObjIndex) -> bool) -> bool {
    match node {
        OctNode::Empty => false,
        OctNode::Full(set) => set.iter().any(|&i| f(i)),
        OctNode::Tree(kids) => kids.iter().any(|k| tree_has(k, f)),
    }
}

/// Everything after the header, decoded.
struct OctreeBody {
    cube: Cube,
    files: Vec<String>,
    nobjects: i64,
    tree: OctNode,
    /// When the tree is not kept: which objects its leaves name (a bit
    /// per object, for the checks).
    members: Option<Vec<u64>>,
    scene: Scene,
}

impl OctreeBody {
    fn decode(data: &[u8], name: &str, keep_tree: bool) -> Result<OctreeBody> {
        let mut d = Decoder { r: ByteReader::new(data), name, width: 0 };
        let (cube, files, nobjects) = d.prefix()?;
        if nobjects < 0 {
            return Err(d.err("too many objects"));
        }
        let (tree, members) = if keep_tree {
            (d.tree(0)?, None)
        } else {
            let mut members = Vec::new();
            d.skip_tree(&mut members, nobjects as usize)?;
            (OctNode::Empty, Some(members))
        };
        let mut scene = Scene::default();
        if files.is_empty() {
            scene = d.scene()?;
        }
        Ok(OctreeBody { cube, files, nobjects, tree, members, scene })
    }

    /// Does some leaf name an object for which `f` is true?
    fn has_member(&self, f: &dyn Fn(ObjIndex) -> bool) -> bool {
        match &self.members {
            None => tree_has(&self.tree, f),
            Some(bits) => bits.iter().enumerate().any(|(w, &b)| {
                b != 0 && (0..64).any(|k| b & (1 << k) != 0 && f(w * 64 + k))
            }),
        }
    }

    /// Frozen octrees: every member must be a surface of the stored scene.
    fn check_tree(&self, name: &str) -> Result<()> {
        let n = self.scene.len();
        let bad = |i: ObjIndex| i >= n || !self.scene.objects[i].otype.is_geometry();
        if self.has_member(&bad) {
            return Err(Error::user(format!("({name}): bad object reference in octree")));
        }
        Ok(())
    }

    fn into_octree(self, header: Vec<String>, scene: Scene, frozen: bool) -> Octree {
        let scene = if frozen { self.scene } else { scene };
        Octree { header, cube: self.cube, files: self.files, scene, tree: self.tree, frozen }
    }
}

/// Reading state of one octree body (also the body of a mesh file, which
/// holds a tree and a scene section in the same encoding).
pub(crate) struct Decoder<'a> {
    pub(crate) r: ByteReader<'a>,
    name: &'a str,
    /// Object-index width of the writer.
    pub(crate) width: usize,
}

/// Tree nesting beyond this is certainly damage (cubes would be < 2^-200).
const MAX_DEPTH: usize = 200;

impl<'a> Decoder<'a> {
    pub(crate) fn new(data: &'a [u8], name: &'a str, width: usize) -> Decoder<'a> {
        Decoder { r: ByteReader::new(data), name, width }
    }

    pub(crate) fn err(&self, msg: &str) -> Error {
        Error::user(format!("({}): {msg}", self.name))
    }

    /// Magic, cube, file list and object count: what every reader of an
    /// octree reads before its tree.
    fn prefix(&mut self) -> Result<(Cube, Vec<String>, i64)> {
        let magic = self.int(2)?;
        let width = magic - OCTMAGIC;
        if !(1..=8).contains(&width) {
            return Err(self.err("incompatible octree format"));
        }
        self.width = width as usize;
        let strings = [self.string()?, self.string()?, self.string()?, self.string()?];
        let cube = Cube::from_strings(strings);
        let mut files = Vec::new();
        loop {
            let f = self.string()?;
            if f.is_empty() {
                break;
            }
            files.push(f);
        }
        let nobjects = self.int(self.width)?;
        Ok((cube, files, nobjects))
    }

    pub(crate) fn int(&mut self, n: usize) -> Result<i64> {
        self.r.int(n).ok_or_else(|| self.err("truncated octree"))
    }

    pub(crate) fn string(&mut self) -> Result<String> {
        match self.r.string() {
            Some(s) => Ok(String::from_utf8_lossy(s).into_owned()),
            None => Err(self.err("truncated octree")),
        }
    }

    fn index(&mut self) -> Result<ObjIndex> {
        let v = self.int(self.width)?;
        usize::try_from(v).map_err(|_| self.err("bad object index in octree"))
    }

    pub(crate) fn tree(&mut self, depth: usize) -> Result<OctNode> {
        if depth > MAX_DEPTH {
            return Err(self.err("damaged octree"));
        }
        match self.r.byte() {
            None => Err(self.err("truncated octree")),
            Some(OT_EMPTY) => Ok(OctNode::Empty),
            Some(OT_FULL) => {
                let k = self.int(self.width)?;
                if !(0..=MAXSET as i64).contains(&k) {
                    return Err(self.err("bad set in getfullnode"));
                }
                let mut set = Vec::with_capacity(k as usize);
                for _ in 0..k {
                    set.push(self.index()?);
                }
                Ok(OctNode::Full(set.into()))
            }
            Some(OT_TREE) => {
                let mut kids = Vec::with_capacity(8);
                for _ in 0..8 {
                    kids.push(self.tree(depth + 1)?);
                }
                let kids: [OctNode; 8] = kids.try_into().map_err(|_| self.err("damaged octree"))?;
                Ok(OctNode::Tree(Box::new(kids)))
            }
            Some(_) => Err(self.err("damaged octree")),
        }
    }

    /// Walk a tree as [`tree`](Self::tree) reads it, keeping only which
    /// objects its leaves name (bits of `members`). The tree is its nodes
    /// in preorder, so a count of the children still to come at each open
    /// level is all the walk keeps.
    pub(crate) fn skip_tree(&mut self, members: &mut Vec<u64>, nobjects: usize) -> Result<()> {
        let mut open: Vec<u8> = vec![1];
        while let Some(left) = open.last_mut() {
            if *left == 0 {
                open.pop();
                continue;
            }
            *left -= 1;
            // The node read next is at depth open.len() − 1.
            if open.len() > MAX_DEPTH + 1 {
                return Err(self.err("damaged octree"));
            }
            match self.r.byte() {
                None => return Err(self.err("truncated octree")),
                Some(OT_EMPTY) => {}
                Some(OT_FULL) => self.skip_set(members, nobjects)?,
                Some(OT_TREE) => open.push(8),
                Some(_) => return Err(self.err("damaged octree")),
            }
        }
        Ok(())
    }

    /// A leaf's object set, its members marked in `members`.
    fn skip_set(&mut self, members: &mut Vec<u64>, nobjects: usize) -> Result<()> {
        let k = self.int(self.width)?;
        if !(0..=MAXSET as i64).contains(&k) {
            return Err(self.err("bad set in getfullnode"));
        }
        let w = self.width;
        let Some(set) = self.r.bytes(k as usize * w) else { return Err(self.err("truncated octree")) };
        for bytes in set.chunks_exact(w) {
            let i = match *bytes {
                [a, b, c, d] => i64::from(i32::from_be_bytes([a, b, c, d])),
                _ => crate::io::portable::signed_int(bytes),
            };
            // Negative or beyond the file's object count: damage (and no
            // reason to allocate).
            let Some(i) = usize::try_from(i).ok().filter(|&i| i < nobjects) else {
                return Err(self.err("bad object index in octree"));
            };
            if members.len() <= i / 64 {
                members.resize(i / 64 + 1, 0);
            }
            members[i / 64] |= 1 << (i % 64);
        }
        Ok(())
    }

    /// The frozen scene section: type table, records, 0xFF.
    pub(crate) fn scene(&mut self) -> Result<Scene> {
        let mut table: Vec<Option<ObjType>> = Vec::new();
        loop {
            let t = self.string()?;
            if t.is_empty() {
                break;
            }
            let ot = ObjType::from_name(&t);
            if ot.is_none() {
                warning(format!("({}): unknown type \"{t}\"", self.name));
            }
            table.push(ot);
        }
        let loc = Location::new(self.name, 0);
        let mut scene = Scene::default();
        loop {
            let code = self.int(1)?;
            if code < 0 {
                break;
            }
            let otype = table
                .get(code as usize)
                .copied()
                .flatten()
                .ok_or_else(|| self.err("reference to unknown type"))?;
            let m = self.int(self.width)?;
            let modifier = match m {
                -1 => None,
                m if m >= 0 && (m as usize) < scene.len() => Some(m as usize),
                _ => return Err(self.err("bad modifier index")),
            };
            let name = self.string()?;
            let ns = self.int(2)?;
            let mut sargs = Vec::with_capacity(ns.max(0) as usize);
            for _ in 0..ns.max(0) {
                sargs.push(self.string()?);
            }
            let nr = self.int(2)?;
            let mut rargs = Vec::with_capacity(nr.max(0) as usize);
            for _ in 0..nr.max(0) {
                rargs.push(self.r.real().ok_or_else(|| self.err("truncated octree"))?);
            }
            scene.objects.push(Object { otype, name: name.into(), modifier, sargs: sargs.into(), rargs, loc });
        }
        Ok(scene)
    }
}

/// What [`encode_octree`] writes.
pub struct OctreeOut<'a> {
    /// Header lines before the FORMAT line (`#?RADIANCE`, command lines).
    pub header: &'a [String],
    /// The exact in-memory cube; its strings are written.
    pub cube: &'a Cube,
    /// Scene files, written unless `frozen` (which writes the scene
    /// instead). Like oconv, a non-frozen octree of no files has neither.
    pub files: &'a [String],
    pub scene: &'a Scene,
    pub tree: &'a OctNode,
    pub frozen: bool,
}

/// The bytes of an octree file, as oconv writes them.
pub fn encode_octree(o: &OctreeOut) -> Vec<u8> {
    let frozen = o.frozen.then_some(o.scene);
    encode_parts(o.header, o.cube, o.files, o.scene.len(), o.tree, frozen)
}

/// The bytes of a non-frozen octree of `nobjects` objects (whose scene
/// need not be at hand).
pub fn encode_octree_unfrozen(header: &[String], cube: &Cube, files: &[String], nobjects: usize, tree: &OctNode) -> Vec<u8> {
    encode_parts(header, cube, files, nobjects, tree, None)
}

fn encode_parts(
    header: &[String],
    cube: &Cube,
    files: &[String],
    nobjects: usize,
    tree: &OctNode,
    frozen: Option<&Scene>,
) -> Vec<u8> {
    let mut out = Vec::new();
    write_header(&mut out, header, OCTREE_FORMAT);
    put_int(&mut out, OCTMAGIC + WRITE_WIDTH as i64, 2);
    for s in &cube.strings {
        put_str(&mut out, s);
    }
    if frozen.is_none() {
        for f in files {
            put_str(&mut out, f);
        }
    }
    put_str(&mut out, "");
    put_int(&mut out, nobjects as i64, WRITE_WIDTH);
    put_tree_parallel(&mut out, tree);
    if let Some(scene) = frozen {
        put_scene(&mut out, scene);
    }
    out
}

/// The tree in pre-order (§3), members at the writing width.
pub fn put_tree(out: &mut Vec<u8>, node: &OctNode) {
    match node {
        OctNode::Empty => out.push(OT_EMPTY),
        OctNode::Full(set) => {
            out.reserve(1 + WRITE_WIDTH * (set.len() + 1));
            out.push(OT_FULL);
            put_word(out, set.len() as u64);
            for &i in set.iter() {
                put_word(out, i as u64);
            }
        }
        OctNode::Tree(kids) => {
            out.push(OT_TREE);
            for k in kids.iter() {
                put_tree(out, k);
            }
        }
    }
}

/// `put_tree`, the root's children written on separate threads when the
/// tree is big.
fn put_tree_parallel(out: &mut Vec<u8>, node: &OctNode) {
    use rayon::prelude::*;
    if let OctNode::Tree(kids) = node {
        // Each child's size once: the walk that sizes them is the tree's.
        let sizes: Vec<usize> = kids.iter().map(tree_bytes).collect();
        let bytes = 1 + sizes.iter().sum::<usize>();
        out.reserve_exact(bytes);
        if bytes > 1 << 20 {
            out.push(OT_TREE);
            let parts: Vec<Vec<u8>> = kids
                .par_iter()
                .zip(sizes)
                .map(|(k, size)| {
                    let mut part = Vec::with_capacity(size);
                    put_tree(&mut part, k);
                    part
                })
                .collect();
            for p in parts {
                out.extend_from_slice(&p);
            }
            return;
        }
    } else {
        out.reserve_exact(tree_bytes(node));
    }
    put_tree(out, node);
}

/// How many bytes `put_tree` writes for `node`.
fn tree_bytes(node: &OctNode) -> usize {
    match node {
        OctNode::Empty => 1,
        OctNode::Full(set) => 1 + WRITE_WIDTH * (set.len() + 1),
        OctNode::Tree(kids) => 1 + kids.iter().map(tree_bytes).sum::<usize>(),
    }
}

/// `put_int(out, v, WRITE_WIDTH)` as one slice: its low bytes, most
/// significant first.
fn put_word(out: &mut Vec<u8>, v: u64) {
    out.extend_from_slice(&v.to_be_bytes()[8 - WRITE_WIDTH..]);
}

/// The frozen scene section with the 6.0a type table.
fn put_scene(out: &mut Vec<u8>, scene: &Scene) {
    put_scene_objects(out, &scene.objects);
}

/// A scene section (§4) of these objects: the type table, the records,
/// the terminator (meshes store their materials so).
pub fn put_scene_objects(out: &mut Vec<u8>, objects: &[Object]) {
    for t in crate::scene::types::TYPE_TABLE {
        put_str(out, t.name());
    }
    put_str(out, "");
    for o in objects {
        put_int(out, o.otype.code() as i64, 1);
        put_int(out, o.modifier.map_or(-1, |m| m as i64), WRITE_WIDTH);
        put_str(out, &o.name);
        put_int(out, o.sargs.len() as i64, 2);
        for s in &o.sargs {
            put_str(out, s);
        }
        put_int(out, o.rargs.len() as i64, 2);
        for &r in &o.rargs {
            put_real(out, r);
        }
    }
    put_int(out, -1, 1);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atof_takes_the_numeric_prefix() {
        assert_eq!(atof("-1.00001"), -1.00001);
        assert_eq!(atof("2e-05"), 2e-5);
        assert_eq!(atof(" 3.5xyz"), 3.5);
        assert_eq!(atof("1e"), 1.0);
        assert_eq!(atof("abc"), 0.0);
        assert_eq!(atof(".5"), 0.5);
    }

    #[test]
    fn big_trees_are_written_as_in_order() {
        // Over 1 MB: the children are written on separate threads.
        let leaf = |n: usize| OctNode::Full((0..n).map(|i| i * 3 + n).collect::<Vec<_>>().into());
        let mut kids: [OctNode; 8] = std::array::from_fn(|i| leaf(20_000 + i));
        kids[3] = OctNode::Empty;
        kids[5] = OctNode::Tree(Box::new(std::array::from_fn(|i| leaf(9_000 * i))));
        let tree = OctNode::Tree(Box::new(kids));
        let mut serial = Vec::new();
        put_tree(&mut serial, &tree);
        assert!(serial.len() > 1 << 20 && serial.len() == tree_bytes(&tree));
        let mut parallel = Vec::new();
        put_tree_parallel(&mut parallel, &tree);
        assert!(parallel == serial);
    }

    #[test]
    fn children_split_on_bits() {
        let (o, s) = child_cube(Vec3::ZERO, 2.0, 5);
        assert_eq!((o, s), (Vec3::new(1.0, 0.0, 1.0), 1.0));
    }
}
