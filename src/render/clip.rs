//! What antimatter leaves on a ray (Radiance's `clipset` and `newcset`,
//! and the walk up the ray's parents in m_clip.c), carried in the ray
//! itself since our rays have no parent pointer.
//!
//! A ray carries at most two shared [`ClipState`]s (`Ray::clip`, the set it
//! travels with, and `Ray::next_clip`, the set its transmitted children
//! take), both `None` in a scene without antimatter, so cloning a ray costs
//! nothing more there.
//!
//! The state holds the modifiers clipped now (surfaces they modify are
//! passed through) and, for the modifiers some antimatter lists, the net
//! number of times the ray's ancestry crossed a surface they modify without
//! reflecting: +1 for each ray continuing from such a surface hit on its
//! front, −1 from its back. That sum is what m_clip counts walking up the
//! parents (`inside`), kept per modifier so any antimatter's count is the
//! sum over its own list.

use std::sync::Arc;

use crate::scene::ObjIndex;

/// A ray's clip set and crossing counts (both sorted by modifier).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ClipState {
    clipped: Vec<ObjIndex>,
    crossings: Vec<(ObjIndex, i32)>,
}

/// The shared state a ray holds, `None` for the empty one.
pub type Clip = Option<Arc<ClipState>>;

impl ClipState {
    fn is_empty(&self) -> bool {
        self.clipped.is_empty() && self.crossings.is_empty()
    }

    fn shared(self) -> Clip {
        (!self.is_empty()).then(|| Arc::new(self))
    }
}

/// Is modifier `m` in the clip set of `c` (are its surfaces invisible)?
pub fn is_clipped(c: &Clip, m: ObjIndex) -> bool {
    c.as_ref().is_some_and(|s| s.clipped.binary_search(&m).is_ok())
}

/// The clip set after an antimatter listing `mods` (sorted) is entered
/// (`entering`, its front hit: they are added) or left (removed).
pub fn after_antimatter(c: &Clip, mods: &[ObjIndex], entering: bool) -> Clip {
    let mut s = c.as_deref().cloned().unwrap_or_default();
    let before = s.clipped.len();
    for &m in mods {
        match (s.clipped.binary_search(&m), entering) {
            (Err(k), true) => s.clipped.insert(k, m),
            (Ok(k), false) => {
                s.clipped.remove(k);
            }
            _ => {}
        }
    }
    if s.clipped.len() == before {
        // Nothing changed (every member present already, or none to
        // remove): share the state as it is.
        return c.clone();
    }
    s.shared()
}

/// The state of a ray continuing without reflection from a hit on a
/// surface modified by `m`, one of the modifiers some antimatter lists:
/// one more crossing of `m` from the front (`front`) or the back.
pub fn crossed(c: &Clip, m: ObjIndex, front: bool) -> Clip {
    let mut s = c.as_deref().cloned().unwrap_or_default();
    let step = if front { 1 } else { -1 };
    match s.crossings.binary_search_by_key(&m, |&(k, _)| k) {
        Ok(k) => {
            s.crossings[k].1 += step;
            if s.crossings[k].1 == 0 {
                s.crossings.remove(k);
            }
        }
        Err(k) => s.crossings.insert(k, (m, step)),
    }
    s.shared()
}

/// The net front-side crossings of surfaces modified by any of `mods`
/// (sorted) in the ray's ancestry (m_clip's `inside`).
pub fn crossings_of(c: &Clip, mods: &[ObjIndex]) -> i64 {
    let Some(s) = c else { return 0 };
    s.crossings
        .iter()
        .filter(|(m, _)| mods.binary_search(m).is_ok())
        .map(|&(_, n)| i64::from(n))
        .sum()
}

/// How many modifiers are clipped (for the set overflow check).
pub fn clipped_len(c: &Clip) -> usize {
    c.as_ref().map_or(0, |s| s.clipped.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entering_adds_and_leaving_removes() {
        let none: Clip = None;
        let a = after_antimatter(&none, &[3, 7], true);
        assert!(is_clipped(&a, 3) && is_clipped(&a, 7) && !is_clipped(&a, 5));
        let b = after_antimatter(&a, &[5, 7], true);
        assert!(is_clipped(&b, 3) && is_clipped(&b, 5) && is_clipped(&b, 7));
        assert_eq!(clipped_len(&b), 3);
        // Entering what is already clipped shares the same state.
        let same = after_antimatter(&b, &[3], true);
        assert!(Arc::ptr_eq(same.as_ref().unwrap(), b.as_ref().unwrap()));
        let c = after_antimatter(&b, &[7, 9], false);
        assert!(is_clipped(&c, 3) && is_clipped(&c, 5) && !is_clipped(&c, 7));
        // Leaving everything gives the empty (None) state back.
        assert_eq!(after_antimatter(&c, &[3, 5], false), None);
        // Leaving from no set stays none.
        assert_eq!(after_antimatter(&none, &[3], false), None);
    }

    #[test]
    fn crossings_sum_over_an_antimatter_s_list() {
        let mut c: Clip = None;
        c = crossed(&c, 4, true);
        c = crossed(&c, 4, true);
        c = crossed(&c, 9, false);
        assert_eq!(crossings_of(&c, &[4]), 2);
        assert_eq!(crossings_of(&c, &[9]), -1);
        assert_eq!(crossings_of(&c, &[4, 9]), 1);
        assert_eq!(crossings_of(&c, &[5]), 0);
        c = crossed(&c, 4, false);
        c = crossed(&c, 4, false);
        c = crossed(&c, 9, true);
        // Back to no crossings and no clip set: nothing held.
        assert_eq!(c, None);
    }

    #[test]
    fn the_clip_set_and_crossings_are_kept_apart() {
        let c = crossed(&after_antimatter(&None, &[2], true), 2, true);
        assert!(is_clipped(&c, 2));
        assert_eq!(crossings_of(&c, &[2]), 1);
        let left = after_antimatter(&c, &[2], false);
        assert!(!is_clipped(&left, 2));
        assert_eq!(crossings_of(&left, &[2]), 1);
    }
}
