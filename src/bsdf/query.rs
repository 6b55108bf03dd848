//! Evaluating and sampling a [`Bsdf`] (bsdf.c's `SDevalBSDF`,
//! `SDsizeBSDF`, `SDdirectHemi`, `SDsampComponent`, `SDsampBSDF`) and the
//! local frame a surface's normal and up vector give (`SDcompXform`,
//! `SDmapDir`). Values are CIE Y (these BSDFs are grey).

use std::f64::consts::PI;

use crate::bsdf::sample::multi_sample;
use crate::bsdf::{Bsdf, Component, Distribution, Query};
use crate::light::normalize;
use crate::Vec3;

/// What a hemispherical sum or a sample includes (bsdf.h's `SDsamp*`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SampleFlags(pub u32);

impl SampleFlags {
    pub const R: u32 = 0x1;
    pub const T: u32 = 0x2;
    pub const SPECULAR: u32 = 0x4;
    pub const DIFFUSE: u32 = 0x8;
    pub const SPECULAR_R: SampleFlags = SampleFlags(0x5);
    pub const SPECULAR_T: SampleFlags = SampleFlags(0x6);
    pub const ALL: SampleFlags = SampleFlags(0xF);
    fn has(self, bits: u32) -> bool {
        self.0 & bits == bits
    }
}

/// World ↔ BSDF frame: rows x, y, z of the world-to-local rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    to_local: [Vec3; 3],
    from_local: [Vec3; 3],
}

impl Frame {
    /// z along the normal, x = up × z, y = z × x; None when the normal is
    /// zero or the up vector is parallel to it.
    pub fn new(normal: Vec3, up: Vec3) -> Option<Frame> {
        let (z, lz) = normalize(normal);
        if lz == 0.0 {
            return None;
        }
        let (x, lx) = normalize(up.cross(z));
        if lx == 0.0 {
            return None;
        }
        let y = z.cross(x);
        let m = glam::DMat3::from_cols(x, y, z).transpose();
        let inv = m.inverse();
        let rows = |m: glam::DMat3| [m.row(0), m.row(1), m.row(2)];
        Some(Frame { to_local: [x, y, z], from_local: rows(inv) })
    }

    fn map(rows: &[Vec3; 3], v: Vec3) -> Option<Vec3> {
        let (w, len) = normalize(Vec3::new(rows[0].dot(v), rows[1].dot(v), rows[2].dot(v)));
        (len > 0.0).then_some(w)
    }

    pub fn to_local(&self, v: Vec3) -> Option<Vec3> {
        Frame::map(&self.to_local, v)
    }

    pub fn to_world(&self, v: Vec3) -> Option<Vec3> {
        Frame::map(&self.from_local, v)
    }
}

impl Component {
    fn eval(&self, inv: Vec3, outv: Vec3) -> Option<f64> {
        match self {
            Component::Klems(m) => m.eval(inv, outv),
            Component::Tree(t) => t.eval(inv, outv),
        }
    }

    fn query_psa(&self, psa: &mut [f64; 2], v1: Vec3, v2: Option<Vec3>, q: Query) {
        match self {
            Component::Klems(m) => m.query_psa(psa, v1, v2, q),
            Component::Tree(t) => t.query_psa(psa, v1, v2, q),
        }
    }

    /// The directional-hemispherical value for incident `inv`, None when
    /// the direction has no distribution here.
    pub fn hemispherical(&self, inv: Vec3) -> Option<f64> {
        match self {
            Component::Klems(m) => m.cdist(inv).map(|c| c.total),
            Component::Tree(t) => t.cdist(inv).map(|c| c.total),
        }
    }

    /// Sample an exiting direction for incident `inv` with `x` ∈ [0, 1)
    /// (`SDsampComponent`): the value carried is the component's
    /// hemispherical value for `inv`; zero (and no direction) when that is
    /// below 1e-6.
    pub fn sample(&self, inv: Vec3, x: f64) -> Option<(f64, Vec3)> {
        match self {
            Component::Klems(m) => {
                let Some(cd) = m.cdist(inv) else { return Some((0.0, Vec3::ZERO)) };
                if cd.total <= 1e-6 {
                    return Some((0.0, Vec3::ZERO));
                }
                let dir = m.sample(cd, x)?;
                Some((cd.total, dir))
            }
            Component::Tree(t) => {
                let Some(cd) = t.cdist(inv) else { return Some((0.0, Vec3::ZERO)) };
                if cd.total <= 1e-6 {
                    return Some((0.0, Vec3::ZERO));
                }
                let dir = t.sample(&cd, inv, x)?;
                Some((cd.total, dir))
            }
        }
    }
}

impl Bsdf {
    /// The distribution and Lambertian part for a pair of directions.
    fn for_pair(&self, in_front: bool, out_front: bool) -> (f64, Option<&Distribution>) {
        match (in_front, out_front) {
            (true, true) => (self.r_lamb_front, self.rf.as_ref()),
            (false, false) => (self.r_lamb_back, self.rb.as_ref()),
            (true, false) => (self.t_lamb_front, self.transmission(true)),
            (false, true) => (self.t_lamb_back, self.transmission(false)),
        }
    }

    /// The BSDF (per steradian) for incident `inv` and exiting `outv`
    /// (`SDevalBSDF`): the Lambertian part over π plus the components.
    pub fn eval(&self, inv: Vec3, outv: Vec3) -> f64 {
        let (lamb, df) = self.for_pair(inv.z > 0.0, outv.z > 0.0);
        let mut v = lamb / PI;
        if let Some(d) = df {
            for c in d.comps.iter().rev() {
                if let Some(x) = c.eval(inv, outv) {
                    v += x;
                }
            }
        }
        v
    }

    /// The projected solid angles the distributions resolve around `v1`
    /// (or the pair `v1`, `v2`), as `SDsizeBSDF`: `[min]`, `[max]` or
    /// `[min, max]` by `q`; π when nothing but diffuse is there.
    pub fn size(&self, v1: Vec3, v2: Option<Vec3>, q: Query) -> [f64; 2] {
        let mut psa = match q {
            Query::Max => [0.0, 0.0],
            Query::Min | Query::MinMax => [10.0, 0.0],
        };
        let front = v1.z > 0.0;
        let mut rdf = self.reflection(front);
        let mut tdf = self.transmission(front);
        if let Some(w) = v2 {
            if (v1.z > 0.0) != (w.z > 0.0) {
                rdf = None;
            } else {
                tdf = None;
            }
        }
        let mut any = false;
        for d in [rdf, tdf].into_iter().flatten() {
            for c in d.comps.iter().rev() {
                any = true;
                match q {
                    Query::Max => {
                        let mut p = [psa[0], psa[0]];
                        c.query_psa(&mut p, v1, v2, Query::MinMax);
                        psa[0] = p[1].max(psa[0]);
                    }
                    _ => c.query_psa(&mut psa, v1, v2, q),
                }
            }
        }
        if !any {
            psa = [PI, if q == Query::MinMax { PI } else { psa[1] }];
        } else if q == Query::MinMax && psa[0] > psa[1] {
            psa[0] = psa[1];
        }
        psa
    }

    /// The directional-hemispherical scattering for incident `inv` of the
    /// parts `flags` names (`SDdirectHemi`).
    pub fn direct_hemi(&self, inv: Vec3, flags: SampleFlags) -> f64 {
        let front = inv.z > 0.0;
        let mut sum = if flags.has(SampleFlags::DIFFUSE | SampleFlags::R) {
            if front { self.r_lamb_front } else { self.r_lamb_back }
        } else {
            0.0
        };
        if flags.has(SampleFlags::DIFFUSE | SampleFlags::T) {
            sum += if front { self.t_lamb_front } else { self.t_lamb_back };
        }
        let mut add = |d: Option<&Distribution>| {
            for c in d.map(|d| d.comps.as_slice()).unwrap_or(&[]).iter().rev() {
                sum += c.hemispherical(inv).unwrap_or(0.0);
            }
        };
        if flags.has(SampleFlags::SPECULAR | SampleFlags::R) {
            add(self.reflection(front));
        }
        if flags.has(SampleFlags::SPECULAR | SampleFlags::T) {
            add(self.transmission(front));
        }
        sum
    }

    /// Sample an exiting direction for incident `inv` among the parts
    /// `flags` names, by `x` ∈ [0, 1) (`SDsampBSDF`): the hemispherical
    /// value of all of them and the direction (None when there is nothing
    /// to sample).
    pub fn sample(&self, inv: Vec3, x: f64, flags: SampleFlags) -> Option<(f64, Vec3)> {
        if !(0.0..1.0).contains(&x) {
            return None;
        }
        let front = inv.z > 0.0;
        let rdiff = if flags.has(SampleFlags::DIFFUSE | SampleFlags::R) {
            if front { self.r_lamb_front } else { self.r_lamb_back }
        } else {
            0.0
        };
        let tdiff = if flags.has(SampleFlags::DIFFUSE | SampleFlags::T) {
            if front { self.t_lamb_front } else { self.t_lamb_back }
        } else {
            0.0
        };
        let mut comps: Vec<(&Component, f64)> = Vec::new();
        if flags.has(SampleFlags::SPECULAR | SampleFlags::R) {
            for c in self.reflection(front).map(|d| d.comps.as_slice()).unwrap_or(&[]) {
                comps.push((c, c.hemispherical(inv).unwrap_or(0.0)));
            }
        }
        if flags.has(SampleFlags::SPECULAR | SampleFlags::T) {
            for c in self.transmission(front).map(|d| d.comps.as_slice()).unwrap_or(&[]) {
                comps.push((c, c.hemispherical(inv).unwrap_or(0.0)));
            }
        }
        let total = rdiff + tdiff + comps.iter().map(|c| c.1).sum::<f64>();
        if total <= 1e-6 {
            return None;
        }
        let mut x = x * total;
        if x < rdiff {
            return Some((total, diffuse_direction(front, x / rdiff)));
        }
        x -= rdiff;
        if tdiff > 0.0 && x < tdiff {
            return Some((total, diffuse_direction(!front, x / tdiff)));
        }
        x -= tdiff;
        for (c, w) in comps {
            if x < w {
                let (_, dir) = c.sample(inv, x / w)?;
                return Some((total, dir));
            }
            x -= w;
        }
        None
    }
}

/// A cosine-distributed direction on one side (`SDdiffuseSamp`): the
/// unit square to the disk by Shirley and Chiu's concentric map.
fn diffuse_direction(front: bool, x: f64) -> Vec3 {
    let [a, b] = multi_sample(x);
    let (dx, dy) = crate::bsdf::disk::square_to_disk(a, b);
    let z2 = 1.0 - dx * dx - dy * dy;
    let z = (z2 * f64::from(u8::from(z2 > 0.0))).sqrt();
    Vec3::new(dx, dy, if front { z } else { -z })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_maps_normal_to_z_and_up_to_y() {
        let n = Vec3::new(0.0, -1.0, 0.0);
        let f = Frame::new(n, Vec3::Z).unwrap();
        assert!((f.to_local(n).unwrap() - Vec3::Z).length() < 1e-12);
        assert!((f.to_local(Vec3::Z).unwrap() - Vec3::Y).length() < 1e-12);
        let v = Vec3::new(0.3, -0.4, 0.5).normalize();
        let back = f.to_world(f.to_local(v).unwrap()).unwrap();
        assert!((back - v).length() < 1e-12);
        assert!(Frame::new(Vec3::Z, Vec3::Z).is_none());
        assert!(Frame::new(Vec3::ZERO, Vec3::Z).is_none());
    }

    #[test]
    fn diffuse_directions_are_unit_and_on_their_side() {
        for k in 0..100 {
            let x = (k as f64 + 0.5) / 100.0;
            let d = diffuse_direction(true, x);
            assert!((d.length() - 1.0).abs() < 1e-9 && d.z >= 0.0);
            assert!(diffuse_direction(false, x).z <= 0.0);
        }
    }

    #[test]
    fn lambertian_only_bsdf() {
        let sd = Bsdf { r_lamb_front: 0.5, t_lamb_front: 0.2, t_lamb_back: 0.2, ..Bsdf::default() };
        assert!((sd.eval(Vec3::Z, Vec3::Z) - 0.5 / PI).abs() < 1e-15);
        assert!((sd.eval(Vec3::Z, -Vec3::Z) - 0.2 / PI).abs() < 1e-15);
        assert_eq!(sd.size(Vec3::Z, None, Query::MinMax), [PI, PI]);
        assert!((sd.direct_hemi(Vec3::Z, SampleFlags::ALL) - 0.7).abs() < 1e-15);
        assert_eq!(sd.direct_hemi(Vec3::Z, SampleFlags::SPECULAR_T), 0.0);
        let (v, d) = sd.sample(Vec3::Z, 0.9, SampleFlags::ALL).unwrap();
        assert!((v - 0.7).abs() < 1e-15 && d.z < 0.0);
    }
}
