//! The modifier table: which object a modifier name stands for while a
//! scene is read (Radiance's `modifier()`, `lastmod()`, `insertobject()`).
//!
//! A name means its latest definition, with one twist Radiance has: a
//! redefinition identical to the definition the name stands for (same type,
//! arguments within 1e-6 relative, same modifier chain) leaves the table
//! pointing at the earlier one, so later objects link to that.

use std::collections::HashMap;

use super::object::{ObjIndex, Object};
use super::types::ObjType;

#[derive(Clone, Debug, Default)]
pub struct ModifierTable {
    by_name: HashMap<String, ObjIndex>,
}

impl ModifierTable {
    pub fn new() -> ModifierTable {
        ModifierTable::default()
    }

    /// Build the table for the objects of an existing scene.
    pub fn from_objects(objects: &[Object]) -> ModifierTable {
        let mut t = ModifierTable::new();
        for i in 0..objects.len() {
            t.insert(objects, i);
        }
        t
    }

    /// The modifier a name stands for now.
    pub fn lookup(&self, name: &str) -> Option<ObjIndex> {
        self.by_name.get(name).copied()
    }

    /// Index `objects[obj]` under its name if it is a modifier, unless it
    /// equals the definition the name stands for now.
    pub fn insert(&mut self, objects: &[Object], obj: ObjIndex) {
        let Some(o) = objects.get(obj) else { return };
        if !o.otype.is_modifier() {
            return;
        }
        let current = self.lookup(&o.name);
        if self.equal(objects, Some(obj), current) {
            return;
        }
        self.by_name.insert(o.name.to_string(), obj);
    }

    /// The latest modifier named `name` defined before object `obj`
    /// (how string arguments naming modifiers are resolved).
    pub fn last_before(&self, objects: &[Object], obj: ObjIndex, name: &str) -> Option<ObjIndex> {
        let i = self.lookup(name)?;
        if i < obj {
            return Some(i);
        }
        (0..obj.min(objects.len()))
            .rev()
            .find(|&k| objects[k].otype.is_modifier() && objects[k].name == name)
    }

    /// Radiance's `eqobjects`: same type and arguments all the way down
    /// the modifier chains, string arguments naming modifiers compared by
    /// what they name.
    pub fn equal(&self, objects: &[Object], a: Option<ObjIndex>, b: Option<ObjIndex>) -> bool {
        let mut work = vec![(a, b)];
        while let Some((mut x, mut y)) = work.pop() {
            while x != y {
                let (Some(i), Some(j)) = (x, y) else { return false };
                let (Some(p), Some(q)) = (objects.get(i), objects.get(j)) else { return false };
                if p.otype != q.otype
                    || p.sargs.len() != q.sargs.len()
                    || p.rargs.len() != q.rargs.len()
                    || !p.rargs.iter().zip(&q.rargs).all(|(&u, &v)| eq_real(u, v))
                {
                    return false;
                }
                let nrefs = modifier_strings(p.otype, p.sargs.len());
                if p.sargs[nrefs..] != q.sargs[nrefs..] {
                    return false;
                }
                for k in 0..nrefs {
                    work.push((
                        self.last_before(objects, i, &p.sargs[k]),
                        self.last_before(objects, j, &q.sargs[k]),
                    ));
                }
                x = p.modifier;
                y = q.modifier;
            }
        }
        true
    }
}

/// How many leading string arguments of a type name modifiers.
fn modifier_strings(t: ObjType, nstrings: usize) -> usize {
    match t {
        ObjType::Alias | ObjType::Illum | ObjType::Mirror => nstrings.min(1),
        ObjType::Mixfunc | ObjType::Mixdata | ObjType::Mixtext | ObjType::Mixpict if nstrings >= 2 => 2,
        ObjType::Antimatter => nstrings,
        _ => 0,
    }
}

/// Radiance's `eqreal`: equal within 1e-6 relative to the second.
fn eq_real(a: f64, b: f64) -> bool {
    let d = if b != 0.0 { a / b - 1.0 } else { a };
    (-crate::FTINY..=crate::FTINY).contains(&d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::object::Location;

    fn o(otype: ObjType, name: &str, modifier: Option<ObjIndex>, sargs: &[&str], rargs: &[f64]) -> Object {
        Object {
            otype,
            name: name.into(),
            modifier,
            sargs: sargs.iter().map(|s| s.to_string()).collect(),
            rargs: rargs.to_vec(),
            loc: Location::new("t", 1),
        }
    }

    #[test]
    fn latest_different_definition_wins() {
        let objs = vec![
            o(ObjType::Plastic, "m", None, &[], &[0.5, 0.5, 0.5, 0.0, 0.0]),
            o(ObjType::Sphere, "m", Some(0), &[], &[0.0, 0.0, 0.0, 1.0]),
            o(ObjType::Plastic, "m", None, &[], &[0.5, 0.5, 0.5, 0.0, 0.0000001]),
            o(ObjType::Plastic, "m", None, &[], &[0.7, 0.5, 0.5, 0.0, 0.0]),
        ];
        let t = ModifierTable::from_objects(&objs[..3]);
        // Identical to within 1e-6: the first definition stays.
        assert_eq!(t.lookup("m"), Some(0));
        let t = ModifierTable::from_objects(&objs);
        assert_eq!(t.lookup("m"), Some(3));
        assert_eq!(t.last_before(&objs, 3, "m"), Some(2));
        assert_eq!(t.last_before(&objs, 1, "m"), Some(0));
        assert_eq!(t.last_before(&objs, 0, "m"), None);
        assert_eq!(t.lookup("void"), None);
    }

    #[test]
    fn equality_follows_chains_and_named_modifiers() {
        let objs = vec![
            o(ObjType::Brightfunc, "p", None, &["x", "."], &[]),
            o(ObjType::Plastic, "a", Some(0), &[], &[1.0; 5]),
            o(ObjType::Brightfunc, "p", None, &["y", "."], &[]),
            o(ObjType::Plastic, "a", Some(2), &[], &[1.0; 5]),
            o(ObjType::Mirror, "r", None, &["a"], &[1.0; 3]),
            o(ObjType::Mirror, "r", None, &["a"], &[1.0; 3]),
        ];
        let t = ModifierTable::from_objects(&objs[..4]);
        assert_eq!(t.lookup("a"), Some(3));
        assert!(!t.equal(&objs, Some(1), Some(3)));
        assert!(t.equal(&objs, Some(1), Some(1)));
        assert!(!t.equal(&objs, Some(1), None));
        // Both mirrors name "a", which is object 3 for both of them.
        assert!(t.equal(&objs, Some(4), Some(5)));
        assert!(eq_real(1.0, 1.0000005) && !eq_real(1.0, 1.00001) && eq_real(0.0, 0.0));
    }
}
