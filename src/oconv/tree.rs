//! Building the octree: inserting objects one by one and splitting full
//! leaves (octree-file.md §6.5), then combining identical children.

use std::cell::{OnceCell, RefCell};
use std::sync::Arc;

use super::overlap::{cone_overlap, face_kid_mask, face_overlap, sphere_overlap, Cone, Face, Overlap};
use super::volume::Volume;
use crate::error::{Error, Result};
use crate::io::octree::{child_cube, OctNode, MAXSET};
use crate::scene::ObjIndex;
use crate::Vec3;

/// What an object looks like to the tree builder.
#[derive(Clone, Debug)]
pub enum Geom {
    /// Not in the tree (materials, sources, degenerate surfaces).
    None,
    Sphere(Vec3, f64),
    Face(Face),
    Cone(Cone),
    /// An instance or mesh.
    Volume(Box<Volume>),
}

/// The builder's settings and the prepared geometry of every object.
pub struct TreeBuilder<'a> {
    /// Geometry by object; an unset entry (objects of an `-i` octree) is
    /// set up by `late_setup` when first tested, as oconv does.
    pub geoms: &'a [OnceCell<Geom>],
    pub late_setup: &'a dyn Fn(ObjIndex) -> Result<Geom>,
    /// Which objects are instances or meshes (known before set-up).
    pub volumes: &'a [bool],
    /// An object's name, for the set-overflow message.
    pub names: &'a dyn Fn(ObjIndex) -> String,
    /// `-n`: set size before a leaf splits.
    pub objlim: i64,
    /// `size/resolu − ε`.
    pub mincusize: f64,
    /// The leaf sets in use, so that equal sets share one copy (as
    /// oconv's do): finely split scenes repeat a few sets millions of times.
    pub sets: RefCell<SetTable>,
}

/// Recently made leaf sets by content (a direct-mapped cache): equal sets
/// arise together, as a split re-inserts the same members into sibling
/// cubes, so sharing those keeps finely split scenes small without a table
/// of every set ever made (every insertion into a leaf makes a new set).
pub struct SetTable {
    /// A set with its hash (compared first: looking at a set that differs
    /// costs a cache miss).
    slots: Vec<Option<(u64, Arc<[ObjIndex]>)>>,
}

/// Slots of a set table (a power of two): few enough that the table stays
/// in the processor's cache, and the set it drops is still there.
const SET_SLOTS: usize = 1 << 10;

impl Default for SetTable {
    fn default() -> SetTable {
        SetTable { slots: vec![None; SET_SLOTS] }
    }
}

/// A multiply-rotate hash of machine words (sets are lists of indices:
/// SipHash's protection against chosen keys buys nothing here).
#[derive(Default)]
pub struct WordHasher(u64);

impl std::hash::Hasher for WordHasher {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u64(&mut self, w: u64) {
        self.0 = (self.0.rotate_left(5) ^ w).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    fn write_usize(&mut self, w: usize) {
        self.write_u64(w as u64);
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

/// Why an insertion stopped: a set grew past `MAXSET` when adding this
/// object, or setting up an object's geometry failed.
enum Stop {
    Overflow(ObjIndex),
    Setup(Error),
}

/// Where the inserter finds an object's geometry.
trait Geoms {
    fn geom(&self, obj: ObjIndex) -> std::result::Result<&Geom, Stop>;
}

/// The builder's cells, an unset one set up when first asked for.
struct Lazy<'b, 'a>(&'b TreeBuilder<'a>);

impl Geoms for Lazy<'_, '_> {
    fn geom(&self, obj: ObjIndex) -> std::result::Result<&Geom, Stop> {
        let cell = &self.0.geoms[obj];
        match cell.get() {
            Some(g) => Ok(g),
            None => {
                let g = (self.0.late_setup)(obj).map_err(Stop::Setup)?;
                Ok(cell.get_or_init(|| g))
            }
        }
    }
}

/// Geometry all set up already, shareable between threads.
struct Ready<'g>(&'g [&'g Geom]);

impl Geoms for Ready<'_> {
    fn geom(&self, obj: ObjIndex) -> std::result::Result<&Geom, Stop> {
        Ok(self.0[obj])
    }
}

/// An object that is in no cube (an unset cell of a parallel build, which
/// no insertion of it reaches).
static NO_GEOM: Geom = Geom::None;

/// The depth whose cubes a parallel build fills on separate threads.
const DEFER_DEPTH: u32 = 3;

/// Fewest objects for which a parallel build pays.
const PARALLEL_MIN: usize = 4096;

/// The insertion algorithm (octree-file.md §6.5), over some geometry. With
/// `defer`, it does not descend into the cubes at `DEFER_DEPTH`: what would
/// be added to one is listed instead (by its path, the child indices from
/// the root as base-8 digits), for later insertion in that order.
struct Inserter<'c, G> {
    geoms: G,
    volumes: &'c [bool],
    objlim: i64,
    mincusize: f64,
    sets: &'c mut SetTable,
    defer: Option<&'c mut Vec<Vec<ObjIndex>>>,
    /// The last set grown by one member: (old set, member, new set). An
    /// object added to sibling cubes that share a set grows it once.
    grown: Option<Grown>,
}

/// A set, a member added to it, and the set with that member.
type Grown = (Arc<[ObjIndex]>, ObjIndex, Arc<[ObjIndex]>);

type Step = std::result::Result<(), Stop>;

impl<G: Geoms> Inserter<'_, G> {
    /// The shared copy of the set `members`.
    fn shared(&mut self, members: &[ObjIndex]) -> Arc<[ObjIndex]> {
        use std::hash::Hasher;
        let mut h = WordHasher::default();
        h.write_usize(members.len());
        for &m in members {
            h.write_usize(m);
        }
        let hash = h.finish();
        let slot = &mut self.sets.slots[(hash >> 20) as usize & (SET_SLOTS - 1)];
        match slot {
            Some((sh, s)) if *sh == hash && **s == *members => s.clone(),
            _ => {
                let s: Arc<[ObjIndex]> = Arc::from(members);
                *slot = Some((hash, s.clone()));
                s
            }
        }
    }

    fn test(&self, obj: ObjIndex, org: Vec3, size: f64) -> std::result::Result<Overlap, Stop> {
        Ok(match self.geoms.geom(obj)? {
            Geom::None => Overlap::Miss,
            Geom::Sphere(c, r) => sphere_overlap(*c, *r, org, size),
            Geom::Face(f) => face_overlap(f, org, size),
            Geom::Cone(c) => cone_overlap(c, org, size, self.mincusize),
            Geom::Volume(v) => v.overlap(org, size),
        })
    }

    /// Which children of the cube (`org`, `size`) `obj` may touch: a bit
    /// clear only where its test would surely miss.
    fn kid_mask(&self, obj: ObjIndex, org: Vec3, size: f64) -> std::result::Result<u8, Stop> {
        Ok(match self.geoms.geom(obj)? {
            Geom::Face(f) => face_kid_mask(f, org, size),
            _ => 0xff,
        })
    }

    /// Add `obj` to child `i` of the cube at depth `depth` and `path`.
    #[allow(clippy::too_many_arguments)]
    fn add_kid(&mut self, kid: &mut OctNode, org: Vec3, size: f64, i: usize, obj: ObjIndex, depth: u32, path: usize) -> Step {
        let path = path * 8 + i;
        if depth + 1 == DEFER_DEPTH
            && let Some(lists) = self.defer.as_deref_mut()
        {
            lists[path].push(obj);
            return Ok(());
        }
        let (ko, ks) = child_cube(org, size, i);
        self.add(kid, ko, ks, obj, depth + 1, path)
    }

    /// Add `obj` to the tree under the cube (`org`, `size`).
    fn add(&mut self, node: &mut OctNode, org: Vec3, size: f64, obj: ObjIndex, depth: u32, path: usize) -> Step {
        let inc = self.test(obj, org, size)?;
        if inc == Overlap::Miss {
            return Ok(());
        }
        match node {
            OctNode::Tree(kids) => {
                let mask = self.kid_mask(obj, org, size)?;
                for (i, kid) in kids.iter_mut().enumerate() {
                    if mask & (1 << i) != 0 {
                        self.add_kid(kid, org, size, i, obj, depth, path)?;
                    }
                }
                Ok(())
            }
            OctNode::Empty => {
                *node = OctNode::Full(self.shared(&[obj]));
                Ok(())
            }
            OctNode::Full(set) => {
                let set = set.clone();
                *node = self.add_to_full(set, org, size, obj, inc, depth, path)?;
                Ok(())
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn add_to_full(
        &mut self,
        set: Arc<[ObjIndex]>,
        org: Vec3,
        size: f64,
        obj: ObjIndex,
        inc: Overlap,
        depth: u32,
        path: usize,
    ) -> std::result::Result<OctNode, Stop> {
        let k = set.len();
        if self.stays_leaf(k, inc, size) {
            if k >= MAXSET {
                return Err(Stop::Overflow(obj));
            }
            if let Some((old, m, new)) = &self.grown
                && *m == obj
                && Arc::ptr_eq(old, &set)
            {
                return Ok(OctNode::Full(new.clone()));
            }
            // The new set, on the stack when small (most are: -n is 6).
            let pos = match set.binary_search(&obj) {
                Ok(_) => return Ok(OctNode::Full(set)),
                Err(pos) => pos,
            };
            let mut small = [0; 32];
            let mut big = Vec::new();
            let v: &mut [ObjIndex] = if k < small.len() {
                &mut small[..k + 1]
            } else {
                big.resize(k + 1, 0);
                &mut big
            };
            v[..pos].copy_from_slice(&set[..pos]);
            v[pos] = obj;
            v[pos + 1..].copy_from_slice(&set[pos..]);
            let new = self.shared(v);
            self.grown = Some((set, obj, new.clone()));
            return Ok(OctNode::Full(new));
        }
        // Split into eight children: surfaces first, then the new object,
        // then the volumes that only touch this cube, then those that
        // fill it.
        let mut surfaces = Vec::new();
        let mut partial = Vec::new();
        let mut filling = Vec::new();
        for &m in set.iter() {
            if !self.volumes.get(m).copied().unwrap_or(false) {
                surfaces.push(m);
            } else if self.test(m, org, size)? == Overlap::In {
                filling.push(m);
            } else {
                partial.push(m);
            }
        }
        let mut order: Vec<(ObjIndex, u8)> = Vec::with_capacity(k + 1);
        for m in surfaces.into_iter().chain([obj]).chain(partial).chain(filling) {
            order.push((m, self.kid_mask(m, org, size)?));
        }
        let mut kids: [OctNode; 8] = Default::default();
        let mut buf = Vec::with_capacity(order.len());
        let mut last = None;
        for (i, kid) in kids.iter_mut().enumerate() {
            let mut todo = order.iter().filter(|(_, mask)| mask & (1 << i) != 0).map(|&(m, _)| m);
            if depth + 1 != DEFER_DEPTH || self.defer.is_none() {
                self.fill_leaf(kid, org, size, i, &mut todo, &mut buf, &mut last, depth, path)?;
            }
            for m in todo {
                self.add_kid(kid, org, size, i, m, depth, path)?;
            }
        }
        Ok(OctNode::Tree(Box::new(kids)))
    }

    /// Does a leaf of `k` members in a cube of `size` take one more (which
    /// touches it as `inc`) rather than split?
    fn stays_leaf(&self, k: usize, inc: Overlap, size: f64) -> bool {
        let limit = if k < MAXSET { self.mincusize } else { self.mincusize / 256.0 };
        inc == Overlap::In || (k as i64) < self.objlim || size * 0.5 < limit
    }

    /// Add objects of `todo` to the new, empty child `i` while it stays a
    /// leaf: `add` of each, with the set kept in `buf` rather than made
    /// anew for every member (and `last`, the previous sibling's, used
    /// again when equal). Stops (leaving the rest in `todo`) after an
    /// object that splits it.
    #[allow(clippy::too_many_arguments)]
    fn fill_leaf(
        &mut self,
        kid: &mut OctNode,
        org: Vec3,
        size: f64,
        i: usize,
        todo: &mut dyn Iterator<Item = ObjIndex>,
        buf: &mut Vec<ObjIndex>,
        last: &mut Option<Arc<[ObjIndex]>>,
        depth: u32,
        path: usize,
    ) -> Step {
        let (ko, ks) = child_cube(org, size, i);
        buf.clear();
        for m in &mut *todo {
            let inc = self.test(m, ko, ks)?;
            if inc == Overlap::Miss {
                continue;
            }
            if buf.is_empty() || self.stays_leaf(buf.len(), inc, ks) {
                if buf.len() >= MAXSET {
                    return Err(Stop::Overflow(m));
                }
                if let Err(pos) = buf.binary_search(&m) {
                    buf.insert(pos, m);
                }
                continue;
            }
            let set = self.shared(buf);
            *kid = self.add_to_full(set, ko, ks, m, inc, depth + 1, path * 8 + i)?;
            return Ok(());
        }
        if !buf.is_empty() {
            let set = match last {
                Some(l) if **l == **buf => l.clone(),
                _ => self.shared(buf),
            };
            *last = Some(set.clone());
            *kid = OctNode::Full(set);
        }
        Ok(())
    }
}

/// The cube at `path` (child indices as base-8 digits, `depth` of them).
fn path_cube(mut org: Vec3, mut size: f64, path: usize, depth: u32) -> (Vec3, f64) {
    for d in (0..depth).rev() {
        (org, size) = child_cube(org, size, (path >> (3 * d)) & 7);
    }
    (org, size)
}

/// The node at `path` under `root`, which must be trees down to it.
fn node_at(root: &mut OctNode, path: usize, depth: u32) -> Option<&mut OctNode> {
    let mut node = root;
    for d in (0..depth).rev() {
        match node {
            OctNode::Tree(kids) => node = &mut kids[(path >> (3 * d)) & 7],
            _ => return None,
        }
    }
    Some(node)
}

impl TreeBuilder<'_> {
    fn inserter<'c, G: Geoms>(&'c self, geoms: G, sets: &'c mut SetTable) -> Inserter<'c, G> {
        Inserter { geoms, volumes: self.volumes, objlim: self.objlim, mincusize: self.mincusize, sets, defer: None, grown: None }
    }

    fn error(&self, stop: Stop) -> Error {
        match stop {
            Stop::Overflow(obj) => {
                let name = (self.names)(obj);
                Error::internal(format!("set overflow in addobject ({name})"))
            }
            Stop::Setup(e) => e,
        }
    }

    /// Add `obj` to the tree under the cube (`org`, `size`).
    pub fn add(&self, node: &mut OctNode, org: Vec3, size: f64, obj: ObjIndex) -> Result<()> {
        let mut sets = self.sets.borrow_mut();
        let mut ins = self.inserter(Lazy(self), &mut sets);
        ins.add(node, org, size, obj, 0, 0).map_err(|s| self.error(s))
    }

    /// Add the objects `objs`, in order, to the tree under the cube (`org`,
    /// `size`): the same tree as `add` of each, built on several threads
    /// when the tree starts empty and every object is set up.
    pub fn add_all(&self, root: &mut OctNode, org: Vec3, size: f64, objs: std::ops::Range<ObjIndex>) -> Result<()> {
        self.add_all_from(root, org, size, objs, PARALLEL_MIN)
    }

    fn add_all_from(
        &self,
        root: &mut OctNode,
        org: Vec3,
        size: f64,
        objs: std::ops::Range<ObjIndex>,
        parallel_min: usize,
    ) -> Result<()> {
        let ready = objs.len() >= parallel_min
            && *root == OctNode::Empty
            && self.geoms[objs.clone()].iter().all(|c| c.get().is_some());
        // On a failure, the serial build below finds the same one first.
        if ready && let Some(tree) = self.build_parallel(org, size, objs.clone()) {
            *root = tree;
            return Ok(());
        }
        for i in objs {
            self.add(root, org, size, i)?;
        }
        Ok(())
    }

    /// The tree of `objs` from empty: the top levels in order on this
    /// thread, listing what reaches each cube at `DEFER_DEPTH`, then those
    /// cubes in parallel. `None` when an insertion fails.
    fn build_parallel(&self, org: Vec3, size: f64, objs: std::ops::Range<ObjIndex>) -> Option<OctNode> {
        use rayon::prelude::*;
        let ready: Vec<&Geom> = self.geoms.iter().map(|c| c.get().unwrap_or(&NO_GEOM)).collect();
        let mut lists = vec![Vec::new(); 1 << (3 * DEFER_DEPTH)];
        let mut tree = OctNode::Empty;
        {
            let mut sets = SetTable::default();
            let mut ins = self.inserter(Ready(&ready), &mut sets);
            ins.defer = Some(&mut lists);
            for obj in objs {
                ins.add(&mut tree, org, size, obj, 0, 0).ok()?;
            }
        }
        let ready = Ready(&ready);
        let (volumes, objlim, mincusize) = (self.volumes, self.objlim, self.mincusize);
        let built: Vec<Option<(usize, OctNode)>> = lists
            .into_par_iter()
            .enumerate()
            .filter(|(_, list)| !list.is_empty())
            .map(|(path, list)| {
                let (ko, ks) = path_cube(org, size, path, DEFER_DEPTH);
                let mut sets = SetTable::default();
                let mut ins =
                    Inserter { geoms: Ready(ready.0), volumes, objlim, mincusize, sets: &mut sets, defer: None, grown: None };
                let mut node = OctNode::Empty;
                for obj in list {
                    ins.add(&mut node, ko, ks, obj, DEFER_DEPTH, path).ok()?;
                }
                Some((path, node))
            })
            .collect();
        for b in built {
            let (path, node) = b?;
            *node_at(&mut tree, path, DEFER_DEPTH)? = node;
        }
        Some(tree)
    }
}

/// Replace every tree whose eight (combined) children are the same leaf or
/// all empty by that child.
pub fn combine(mut node: OctNode) -> OctNode {
    combine_in_place(&mut node);
    node
}

fn combine_in_place(node: &mut OctNode) {
    if let OctNode::Tree(kids) = node {
        for k in kids.iter_mut() {
            combine_in_place(k);
        }
        if !matches!(kids[0], OctNode::Tree(_)) && kids.iter().all(|k| *k == kids[0]) {
            let first = std::mem::take(&mut kids[0]);
            *node = first;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_spheres() -> Vec<Geom> {
        vec![
            Geom::None,
            Geom::Sphere(Vec3::new(-1.0, 0.0, 0.0), 0.5),
            Geom::Sphere(Vec3::new(1.0, 0.0, 0.0), 0.5),
        ]
    }

    fn build(geoms: &[Geom], objlim: i64, org: Vec3, size: f64) -> OctNode {
        let names = |_| String::new();
        let cells: Vec<OnceCell<Geom>> = geoms.iter().cloned().map(OnceCell::from).collect();
        let b = TreeBuilder {
            geoms: &cells,
            late_setup: &|_| Ok(Geom::None),
            volumes: &vec![false; geoms.len()],
            names: &names,
            objlim,
            mincusize: size / 16384.0 - 1e-6,
            sets: Default::default(),
        };
        let mut root = OctNode::Empty;
        for i in 0..geoms.len() {
            b.add(&mut root, org, size, i).unwrap();
        }
        combine(root)
    }

    #[test]
    fn two_spheres_split_by_x_with_n1() {
        let g = two_spheres();
        let t = build(&g, 1, Vec3::splat(-1.50001), 3.00002);
        let OctNode::Tree(kids) = t else { panic!("expected a tree") };
        for (i, k) in kids.iter().enumerate() {
            let want: &[usize] = if i & 1 == 1 { &[2] } else { &[1] };
            assert_eq!(*k, OctNode::Full(want.into()), "child {i}");
        }
        let t6 = build(&g, 6, Vec3::splat(-1.50001), 3.00002);
        assert_eq!(t6, OctNode::Full([1usize, 2].as_slice().into()));
    }

    #[test]
    fn sets_grow_to_maxset_then_overflow() {
        // Volumes filling the cube are added without splitting, up to
        // MAXSET members.
        let xf = crate::scene::transform::FullTransform::default();
        let vol = Geom::Volume(Box::new(Volume::new(Vec3::ZERO, 1.0, xf)));
        let org = Vec3::splat(0.1);
        let n = MAXSET + 1;
        let cells: Vec<OnceCell<Geom>> = (0..n).map(|_| OnceCell::from(vol.clone())).collect();
        let names = |i| format!("v{i}");
        let b = TreeBuilder {
            geoms: &cells,
            late_setup: &|_| Ok(Geom::None),
            volumes: &vec![true; n],
            names: &names,
            objlim: 6,
            mincusize: 0.8 / 16384.0 - 1e-6,
            sets: Default::default(),
        };
        let mut root = OctNode::Empty;
        for i in 0..MAXSET {
            b.add(&mut root, org, 0.8, i).unwrap();
        }
        let OctNode::Full(set) = &root else { panic!("the root must stay a leaf") };
        assert_eq!(set.len(), MAXSET);
        let e = b.add(&mut root, org, 0.8, MAXSET).unwrap_err();
        assert_eq!((e.message.as_str(), e.exit_code()), ("set overflow in addobject (v8191)", 3));
    }

    /// A small deterministic generator (xorshift) for random scenes.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn point(&mut self) -> Vec3 {
            Vec3::new(self.next(), self.next(), self.next())
        }
    }

    fn polygon(verts: &[Vec3]) -> Geom {
        use crate::scene::{Location, ObjType, Object};
        let rargs = verts.iter().flat_map(|v| [v.x, v.y, v.z]).collect();
        let o = Object {
            otype: ObjType::Polygon,
            name: "p".into(),
            modifier: None,
            sargs: Box::default(),
            rargs,
            loc: Location::new("t", 1),
        };
        Geom::Face(super::super::overlap::face_setup(&o, false).unwrap())
    }

    /// A random scene in the unit cube: mostly small triangles, some big
    /// quads, spheres, a few cylinders and, with `volumes`, instance-like
    /// boxes.
    fn random_scene(seed: u64, n: usize, volumes: bool) -> (Vec<Geom>, Vec<bool>) {
        let mut r = Rng(seed * 2654435761 + 1);
        let mut geoms = vec![Geom::None];
        let mut vols = vec![false];
        for _ in 0..n {
            let kind = r.next();
            let p = r.point();
            let g = if kind < 0.6 || (kind >= 0.85 && !volumes) {
                let s = 0.002 + 0.03 * r.next();
                polygon(&[p, p + Vec3::new(s, 0.0, s * r.next()), p + Vec3::new(0.0, s, s * r.next())])
            } else if kind < 0.7 {
                let (a, b) = (r.point(), r.point());
                polygon(&[a, Vec3::new(b.x, a.y, a.z), b, Vec3::new(a.x, b.y, b.z)])
            } else if kind < 0.8 {
                Geom::Sphere(p, 0.001 + 0.05 * r.next())
            } else if kind < 0.85 {
                let c = crate::scene::ObjType::Cylinder;
                let q = p + (r.point() - Vec3::splat(0.5)) * 0.2;
                let o = crate::scene::Object {
                    otype: c,
                    name: "c".into(),
                    modifier: None,
                    sargs: Box::default(),
                    rargs: vec![p.x, p.y, p.z, q.x, q.y, q.z, 0.01 + 0.02 * r.next()],
                    loc: crate::scene::Location::new("t", 1),
                };
                super::super::overlap::cone_setup(&mut o.clone(), false).unwrap().map_or(Geom::None, Geom::Cone)
            } else {
                let s = 0.02 + 0.3 * r.next();
                let args: Vec<String> =
                    ["-s", &s.to_string(), "-t", &p.x.to_string(), &p.y.to_string(), &p.z.to_string()]
                        .iter()
                        .map(|a| a.to_string())
                        .collect();
                let (xf, _) = crate::scene::transform::parse_full(&args);
                Geom::Volume(Box::new(Volume::new(Vec3::ZERO, 1.0, xf)))
            };
            vols.push(matches!(g, Geom::Volume(_)));
            geoms.push(g);
        }
        (geoms, vols)
    }

    fn builder<'a>(cells: &'a [OnceCell<Geom>], vols: &'a [bool], names: &'a dyn Fn(ObjIndex) -> String, objlim: i64, resolu: f64) -> TreeBuilder<'a> {
        TreeBuilder {
            geoms: cells,
            late_setup: &|_| Ok(Geom::None),
            volumes: vols,
            names,
            objlim,
            mincusize: 1.2 / resolu - 1e-6,
            sets: Default::default(),
        }
    }

    #[test]
    fn parallel_build_equals_serial() {
        let (org, size) = (Vec3::splat(-0.1), 1.2);
        let names = |i: ObjIndex| format!("o{i}");
        for seed in 0..6 {
            let (geoms, vols) = random_scene(seed, 400, seed % 2 == 1);
            for (objlim, resolu) in [(6, 16384.0), (1, 64.0), (3, 1024.0)] {
                let cells: Vec<OnceCell<Geom>> = geoms.iter().cloned().map(OnceCell::from).collect();
                let b = builder(&cells, &vols, &names, objlim, resolu);
                let mut serial = OctNode::Empty;
                for i in 1..geoms.len() {
                    b.add(&mut serial, org, size, i).unwrap();
                }
                let parallel = b.build_parallel(org, size, 1..geoms.len()).expect("no failure");
                assert!(parallel == serial, "seed {seed} -n {objlim} -r {resolu}");
                let mut all = OctNode::Empty;
                b.add_all_from(&mut all, org, size, 1..geoms.len(), 0).unwrap();
                assert!(all == serial);
                let mut copy = serial.clone();
                let deep = (0..1 << (3 * (DEFER_DEPTH - 1)))
                    .filter(|&p| matches!(node_at(&mut copy, p, DEFER_DEPTH - 1), Some(OctNode::Tree(_))))
                    .count();
                assert!(deep > 0, "the scene reaches the parallel depth");
            }
        }
    }

    #[test]
    fn add_all_onto_a_tree_or_with_late_setup_stays_serial() {
        let (org, size) = (Vec3::splat(-0.1), 1.2);
        let names = |i: ObjIndex| format!("o{i}");
        let (geoms, vols) = random_scene(7, 400, true);
        let cells: Vec<OnceCell<Geom>> = geoms.iter().cloned().map(OnceCell::from).collect();
        let b = builder(&cells, &vols, &names, 6, 16384.0);
        let mut serial = OctNode::Empty;
        for i in 1..geoms.len() {
            b.add(&mut serial, org, size, i).unwrap();
        }
        // As with `-i`: the first 200 already in the tree.
        let mut tree = OctNode::Empty;
        for i in 1..201 {
            b.add(&mut tree, org, size, i).unwrap();
        }
        b.add_all_from(&mut tree, org, size, 201..geoms.len(), 0).unwrap();
        assert!(tree == serial);
        // Objects set up when first tested, in the order serial tests them.
        let late: Vec<OnceCell<Geom>> = (0..geoms.len()).map(|_| OnceCell::new()).collect();
        let order = RefCell::new(Vec::new());
        let setup = |i: ObjIndex| {
            order.borrow_mut().push(i);
            Ok(geoms[i].clone())
        };
        let mut lb = builder(&late, &vols, &names, 6, 16384.0);
        lb.late_setup = &setup;
        let mut t = OctNode::Empty;
        lb.add_all_from(&mut t, org, size, 1..geoms.len(), 0).unwrap();
        assert!(t == serial);
        assert_eq!(*order.borrow(), (1..geoms.len()).collect::<Vec<_>>());
    }

    #[test]
    fn parallel_failure_reports_the_serial_error() {
        let xf = crate::scene::transform::FullTransform::default();
        let vol = Geom::Volume(Box::new(Volume::new(Vec3::ZERO, 1.0, xf)));
        let n = MAXSET + 2;
        let cells: Vec<OnceCell<Geom>> = (0..n).map(|_| OnceCell::from(vol.clone())).collect();
        let vols = vec![true; n];
        let names = |i| format!("v{i}");
        let b = builder(&cells, &vols, &names, 6, 16384.0);
        let mut root = OctNode::Empty;
        let e = b.add_all_from(&mut root, Vec3::splat(0.1), 0.8, 0..n, 0).unwrap_err();
        assert_eq!(e.message, "set overflow in addobject (v8191)");
    }

    #[test]
    fn kid_mask_clears_only_missed_children() {
        let mut r = Rng(99);
        let mut cleared = 0;
        for _ in 0..3000 {
            let p = r.point();
            let s = 0.3 * r.next();
            let Geom::Face(f) = polygon(&[p, p + Vec3::new(s, 0.0, s * r.next()), p + Vec3::new(0.0, s, s * r.next())]) else {
                continue;
            };
            let size = 0.05 + 0.5 * r.next();
            let org = r.point() - Vec3::splat(size * 0.5);
            let mask = face_kid_mask(&f, org, size);
            for i in 0..8 {
                let (ko, ks) = child_cube(org, size, i);
                if mask & (1 << i) == 0 {
                    assert_eq!(face_overlap(&f, ko, ks), Overlap::Miss);
                    cleared += 1;
                }
            }
        }
        assert!(cleared > 3000, "the mask clears most children ({cleared})");
    }

    #[test]
    fn combine_merges_equal_leaves_only() {
        let leaf = OctNode::Full([3usize].as_slice().into());
        let t = OctNode::Tree(Box::new(std::array::from_fn(|_| leaf.clone())));
        assert_eq!(combine(t), leaf);
        let mut mixed: [OctNode; 8] = std::array::from_fn(|_| leaf.clone());
        mixed[7] = OctNode::Empty;
        let t = OctNode::Tree(Box::new(mixed.clone()));
        assert_eq!(combine(t), OctNode::Tree(Box::new(mixed)));
        let empty = OctNode::Tree(Box::new(Default::default()));
        assert_eq!(combine(OctNode::Tree(Box::new(std::array::from_fn(|_| empty.clone())))), OctNode::Empty);
    }
}
