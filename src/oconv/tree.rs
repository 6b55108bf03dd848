//! Building the octree: inserting objects one by one and splitting full
//! leaves (octree-file.md §6.5), then combining identical children.

use std::cell::{OnceCell, RefCell};
use std::sync::Arc;

use super::overlap::{cone_overlap, face_overlap, sphere_overlap, Cone, Face, Overlap};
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
    slots: Vec<Option<Arc<[ObjIndex]>>>,
}

impl Default for SetTable {
    fn default() -> SetTable {
        SetTable { slots: vec![None; 1 << 12] }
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

impl TreeBuilder<'_> {
    /// The shared copy of the set `members`.
    fn shared(&self, members: &[ObjIndex]) -> Arc<[ObjIndex]> {
        use std::hash::{Hash, Hasher};
        let mut h = WordHasher::default();
        members.hash(&mut h);
        let mut table = self.sets.borrow_mut();
        let n = table.slots.len();
        let slot = &mut table.slots[(h.finish() >> 20) as usize % n];
        match slot {
            Some(s) if **s == *members => s.clone(),
            _ => {
                let s: Arc<[ObjIndex]> = Arc::from(members);
                *slot = Some(s.clone());
                s
            }
        }
    }

    fn test(&self, obj: ObjIndex, org: Vec3, size: f64) -> Result<Overlap> {
        let cell = &self.geoms[obj];
        let geom = match cell.get() {
            Some(g) => g,
            None => {
                let g = (self.late_setup)(obj)?;
                cell.get_or_init(|| g)
            }
        };
        Ok(match geom {
            Geom::None => Overlap::Miss,
            Geom::Sphere(c, r) => sphere_overlap(*c, *r, org, size),
            Geom::Face(f) => face_overlap(f, org, size),
            Geom::Cone(c) => cone_overlap(c, org, size, self.mincusize),
            Geom::Volume(v) => v.overlap(org, size),
        })
    }

    /// Add `obj` to the tree under the cube (`org`, `size`).
    pub fn add(&self, node: &mut OctNode, org: Vec3, size: f64, obj: ObjIndex) -> Result<()> {
        let inc = self.test(obj, org, size)?;
        if inc == Overlap::Miss {
            return Ok(());
        }
        match node {
            OctNode::Tree(kids) => {
                for (i, kid) in kids.iter_mut().enumerate() {
                    let (ko, ks) = child_cube(org, size, i);
                    self.add(kid, ko, ks, obj)?;
                }
                Ok(())
            }
            OctNode::Empty => {
                *node = OctNode::Full(self.shared(&[obj]));
                Ok(())
            }
            OctNode::Full(set) => {
                let set = set.clone();
                *node = self.add_to_full(&set, org, size, obj, inc)?;
                Ok(())
            }
        }
    }

    fn add_to_full(
        &self,
        set: &[ObjIndex],
        org: Vec3,
        size: f64,
        obj: ObjIndex,
        inc: Overlap,
    ) -> Result<OctNode> {
        let k = set.len();
        let half = size * 0.5;
        let limit = if k < MAXSET { self.mincusize } else { self.mincusize / 256.0 };
        if inc == Overlap::In || (k as i64) < self.objlim || half < limit {
            if k >= MAXSET {
                let name = (self.names)(obj);
                return Err(Error::internal(format!("set overflow in addobject ({name})")));
            }
            // The new set, on the stack when small (most are: -n is 6).
            let pos = match set.binary_search(&obj) {
                Ok(_) => return Ok(OctNode::Full(self.shared(set))),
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
            return Ok(OctNode::Full(self.shared(v)));
        }
        // Split into eight children: surfaces first, then the new object,
        // then the volumes that only touch this cube, then those that
        // fill it.
        let mut surfaces = Vec::new();
        let mut partial = Vec::new();
        let mut filling = Vec::new();
        for &m in set {
            if !self.volumes.get(m).copied().unwrap_or(false) {
                surfaces.push(m);
            } else if self.test(m, org, size)? == Overlap::In {
                filling.push(m);
            } else {
                partial.push(m);
            }
        }
        let order: Vec<ObjIndex> =
            surfaces.into_iter().chain([obj]).chain(partial).chain(filling).collect();
        let mut kids: [OctNode; 8] = Default::default();
        for (i, kid) in kids.iter_mut().enumerate() {
            let (ko, ks) = child_cube(org, size, i);
            for &m in &order {
                self.add(kid, ko, ks, m)?;
            }
        }
        Ok(OctNode::Tree(Box::new(kids)))
    }
}

/// Replace every tree whose eight (combined) children are the same leaf or
/// all empty by that child.
pub fn combine(node: OctNode) -> OctNode {
    match node {
        OctNode::Tree(kids) => {
            let kids = (*kids).map(combine);
            if !matches!(kids[0], OctNode::Tree(_)) && kids.iter().all(|k| *k == kids[0]) {
                let [first, ..] = kids;
                return first;
            }
            OctNode::Tree(Box::new(kids))
        }
        leaf => leaf,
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
