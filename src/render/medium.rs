//! The participating medium a ray travels in (Radiance's `rayparticipate`
//! in raytrace.c and `srcscatter` in source.c): extinction along the ray,
//! the ambient light scattered into it, and single scattering from the
//! light sources that mist volumes name.
//!
//! A ray carries its medium as Radiance's RAY does: extinction (`cext`),
//! albedo, Henyey–Greenstein eccentricity (`gecc`) and the list of sources
//! to scatter (`slights`). The list is an index into the tracer's
//! [`SourceLists`], so that rays stay small and cheap to clone.

use std::f64::consts::PI;

use crate::color::max_channel;
use crate::render::ray::{rtype, Ray};
use crate::render::record::FHUGE;
use crate::render::trace::Tracer;
use crate::render::RenderOptions;
use crate::{Color, FTINY};

/// Most sources a ray may scatter (Radiance's MAXSLIST).
pub const MAX_SOURCE_LIST: usize = 32;

/// Most scattering samples along one ray (Radiance's MAXSSAMP).
const MAX_SCATTER_SAMPLES: usize = 16;

/// The source lists the rays of one tracer carry: list 0 is the empty
/// list; the others are made as rays enter and leave mist volumes, each
/// distinct list once.
#[derive(Debug, Default)]
pub struct SourceLists {
    /// Lists 1, 2, ... (list k at `lists[k - 1]`).
    lists: Vec<Vec<u32>>,
}

impl SourceLists {
    /// The sources of list `id` (empty for 0 or an unknown id).
    pub fn get(&self, id: u32) -> &[u32] {
        match id.checked_sub(1) {
            Some(k) => self.lists.get(k as usize).map_or(&[], Vec::as_slice),
            None => &[],
        }
    }

    /// The id of `list`, made if new.
    fn intern(&mut self, list: &[u32]) -> u32 {
        if list.is_empty() {
            return 0;
        }
        if let Some(k) = self.lists.iter().position(|l| l == list) {
            return k as u32 + 1;
        }
        self.lists.push(list.to_vec());
        self.lists.len() as u32
    }

    /// List `id` with the sources of `add` not already in it appended
    /// (Radiance's `add2slist`, which takes `add` from its end). An error
    /// past [`MAX_SOURCE_LIST`] sources.
    pub fn union(&mut self, id: u32, add: &[u32]) -> crate::Result<u32> {
        let mut list = self.get(id).to_vec();
        for &s in add.iter().rev() {
            if !list.contains(&s) {
                if list.len() >= MAX_SOURCE_LIST {
                    return Err(crate::Error::internal("scattering source list overflow"));
                }
                list.push(s);
            }
        }
        Ok(self.intern(&list))
    }

    /// List `id` without the sources of `remove`, and how many of them it
    /// held.
    pub fn remove(&mut self, id: u32, remove: &[u32]) -> (u32, usize) {
        let list = self.get(id);
        let found = remove.iter().filter(|s| list.contains(s)).count();
        if found == 0 {
            return (id, 0);
        }
        let rest: Vec<u32> = list.iter().copied().filter(|s| !remove.contains(s)).collect();
        (self.intern(&rest), found)
    }
}

/// A colour as Radiance's `COLOR` holds it (single precision): the media
/// of rays are kept so, and so are the transmittances of `rayparticipate`.
pub fn single(c: Color) -> Color {
    Color::new(c.x as f32 as f64, c.y as f32 as f64, c.z as f32 as f64)
}

/// Give a ray that starts a path (a view ray, a ray to a source) the
/// global medium of `-me`, `-ma` and `-mg` (`rayorigin` for a primary ray).
pub fn set_global(r: &mut Ray, o: &RenderOptions) {
    r.extinction = single(o.mist_extinction);
    r.albedo = single(o.mist_albedo);
    r.eccentricity = o.mist_eccentricity as f32;
    r.lights = 0;
}

/// e^(−k) as Radiance takes it: 1 below FTINY, 0 above 92.
fn transmittance(k: f64) -> f64 {
    if k <= FTINY {
        1.0
    } else if k > 92.0 {
        0.0
    } else {
        (-k).exp()
    }
}

/// Attenuate a ray's value by the medium along its length (the first half
/// of `rayparticipate`), and give the transmittance, or None when there is
/// no medium. A shadow ray loses only the light absorbed: its extinction
/// is taken times (1 − albedo), as what is scattered away is scattered in
/// again (Radiance's "no scattering for sources").
pub fn attenuate(r: &mut Ray) -> Option<Color> {
    let ext = r.extinction;
    if max_channel(ext) <= 1.0 / FHUGE {
        return None;
    }
    let mut k = ext * r.t;
    if r.crtype & rtype::SHADOW != 0 {
        k *= Color::ONE - r.albedo;
    }
    let ce = single(Color::new(transmittance(k.x), transmittance(k.y), transmittance(k.z)));
    // In single precision, as Radiance's colours multiply.
    r.value = single(single(r.value) * ce);
    Some(ce)
}

/// The Henyey–Greenstein phase function, times 4π, for eccentricity `g`
/// and `cos` the cosine between the ray and the direction to the source
/// (1 for isotropic scattering).
pub fn henyey_greenstein(g: f64, cos: f64) -> f64 {
    if g <= FTINY {
        return 1.0;
    }
    let d = 1.0 + g * g - 2.0 * g * cos;
    (1.0 - g * g) / (d * d.sqrt())
}

/// How many points along a ray of length `t` scattering samples (`-ms`).
pub fn scatter_samples(t: f64, step: f64) -> usize {
    if step <= FTINY {
        return 1;
    }
    let n = t / step + 0.5;
    if n < 1.0 {
        1
    } else {
        (n as usize).min(MAX_SCATTER_SAMPLES)
    }
}

impl Tracer<'_> {
    /// The medium's part in a ray's value (`rayparticipate`): extinction
    /// over its length, then for rays other than shadow rays in a medium
    /// that scatters, the ambient value (`-av`) scattered in and single
    /// scattering from the sources on the ray's list.
    pub fn participate(&mut self, r: &mut Ray) {
        let Some(ce) = attenuate(r) else { return };
        if r.crtype & rtype::SHADOW != 0 || max_channel(r.albedo) <= FTINY {
            return;
        }
        r.value += r.albedo * self.rs.options.ambient_value * (Color::ONE - ce);
        self.scatter_sources(r);
    }

    /// Light from the ray's sources scattered into it once (`srcscatter`):
    /// at `-ms` steps along the ray (each jittered in its step), a sample of
    /// each source is traced as a shadow ray through the scene, weighted by
    /// the phase function, the solid angle and the extinction to the point.
    fn scatter_sources(&mut self, r: &mut Ray) {
        if r.t >= FHUGE * 0.99 || f64::from(r.eccentricity) >= 1.0 - FTINY || r.lights == 0 {
            return;
        }
        let nsamps = scatter_samples(r.t, self.rs.options.mist_sampling_distance);
        // The list, copied out of the tables the shadow rays may add to.
        let mut list = [0u32; MAX_SOURCE_LIST];
        let n = {
            let l = self.media.get(r.lights);
            let n = l.len().min(MAX_SOURCE_LIST);
            list[..n].copy_from_slice(&l[..n]);
            n
        };
        let rs = self.rs;
        let jitter = rs.options.direct_jitter;
        for &sn in list[..n].iter().rev() {
            let sn = sn as usize;
            for j in 0..nsamps {
                let t = r.t * (j as f64 + self.uniform()) / nsamps as f64;
                let k = r.extinction * t;
                let cvext = Color::new(
                    if k.x > 92.0 { 0.0 } else { (-k.x).exp() },
                    if k.y > 92.0 { 0.0 } else { (-k.y).exp() },
                    if k.z > 92.0 { 0.0 } else { (-k.z).exp() },
                );
                if max_channel(cvext) <= FTINY * FTINY {
                    break;
                }
                let point = r.org + r.dir * t;
                let sample = {
                    let mut rand = || self.uniform();
                    crate::light::whole_source_sample(&rs.sources, sn, point, jitter, &mut rand)
                };
                let Some(s) = sample else { continue };
                let mut sr = Ray::primary(point, s.dir, 0.0);
                (sr.rtype, sr.crtype) = (rtype::RSHADOW, rtype::RSHADOW);
                sr.source = Some(sn);
                sr.extinction = r.extinction;
                sr.albedo = r.albedo;
                sr.eccentricity = r.eccentricity;
                sr.lights = r.lights;
                self.rayvalue(&mut sr);
                if crate::color::bright(sr.value) <= FTINY {
                    continue;
                }
                let phase = henyey_greenstein(f64::from(r.eccentricity), r.dir.dot(sr.dir));
                let d = phase * s.omega * r.t / (4.0 * PI * nsamps as f64);
                r.value += sr.value * d * r.extinction * r.albedo * cvext;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_are_shared_and_kept_in_order() {
        let mut l = SourceLists::default();
        assert_eq!(l.get(0), &[] as &[u32]);
        let a = l.union(0, &[3, 1]).unwrap();
        // Added from the end, as add2slist adds them.
        assert_eq!(l.get(a), &[1, 3]);
        assert_eq!(l.union(0, &[3, 1]).unwrap(), a);
        let b = l.union(a, &[2, 3]).unwrap();
        assert_eq!(l.get(b), &[1, 3, 2]);
        let (c, found) = l.remove(b, &[3, 7]);
        assert_eq!((l.get(c), found), (&[1, 2][..], 1));
        let (d, found) = l.remove(c, &[1, 2]);
        assert_eq!((d, found), (0, 2));
        assert_eq!(l.remove(a, &[9]), (a, 0));
        assert_eq!(l.get(99), &[] as &[u32]);
    }

    #[test]
    fn a_list_holds_at_most_32_sources() {
        let mut l = SourceLists::default();
        let all: Vec<u32> = (0..32).collect();
        let id = l.union(0, &all).unwrap();
        assert_eq!(l.get(id).len(), 32);
        assert_eq!(l.union(id, &all).unwrap(), id);
        let e = l.union(id, &[40]).unwrap_err();
        assert_eq!(e.kind, crate::error::Kind::Internal);
    }

    #[test]
    fn phase_function_is_normalised_and_forward_peaked() {
        assert_eq!(henyey_greenstein(0.0, 0.3), 1.0);
        // ∫ p dΩ / 4π = 1: integrate over cos θ in [-1, 1] (dΩ = 2π dcos).
        for g in [0.3, 0.7, 0.9] {
            let n = 200_000;
            let sum: f64 = (0..n).map(|i| henyey_greenstein(g, -1.0 + 2.0 * (i as f64 + 0.5) / n as f64)).sum();
            let mean = sum / n as f64;
            assert!((mean - 1.0).abs() < 1e-3, "g {g}: {mean}");
            assert!(henyey_greenstein(g, 1.0) > henyey_greenstein(g, 0.0));
        }
    }

    #[test]
    fn sample_counts_follow_the_step_up_to_16() {
        assert_eq!(scatter_samples(10.0, 0.0), 1);
        assert_eq!(scatter_samples(0.2, 1.0), 1);
        assert_eq!(scatter_samples(2.4, 1.0), 2);
        assert_eq!(scatter_samples(2.6, 1.0), 3);
        assert_eq!(scatter_samples(100.0, 1.0), 16);
    }

    #[test]
    fn attenuation_of_view_and_shadow_rays() {
        let mut r = Ray::primary(crate::Vec3::ZERO, crate::Vec3::Z, 0.0);
        r.value = Color::ONE;
        assert_eq!(attenuate(&mut r.clone()), None);
        r.t = 2.0;
        r.extinction = Color::new(0.1, 0.0, 100.0);
        r.albedo = Color::splat(0.5);
        let mut v = r.clone();
        attenuate(&mut v);
        // Single precision, as Radiance's colours.
        assert!((v.value.x - (-0.2f64).exp()).abs() < 1e-7);
        assert_eq!((v.value.y, v.value.z), (1.0, 0.0));
        let mut s = r.clone();
        s.crtype = rtype::RSHADOW;
        attenuate(&mut s);
        assert!((s.value.x - (-0.1f64).exp()).abs() < 1e-7);
        assert_eq!(s.value.z, 0.0);
    }
}
