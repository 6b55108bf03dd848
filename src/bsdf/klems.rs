//! Klems matrices: one BSDF value per pair of incident and exiting
//! patches of two angle bases (bsdf_m.c's `SDMat`), with what the
//! evaluation and sampling interface asks of a component: the value of a
//! pair of directions, the projected solid angles of their patches, and
//! cumulative distributions over the exiting patches to sample from.

use crate::bsdf::klems_basis::{AngleBasis, Orient, Oriented};
use crate::Vec3;

/// The largest value of a cumulative distribution's table.
const CDIST_MAX: u32 = u32::MAX;

/// A cumulative distribution over one patch's partners: their values
/// times projected solid angles, summed and scaled to the table.
#[derive(Clone, Debug, PartialEq)]
pub struct CumDist {
    /// The sum (the directional-hemispherical value of the patch).
    pub total: f64,
    table: Vec<u32>,
    /// Sampling walks the incident basis (reciprocity) rather than the
    /// exiting one.
    reverse: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct KlemsMatrix {
    pub inc: AngleBasis,
    pub inc_orient: Orient,
    pub out: AngleBasis,
    pub out_orient: Orient,
    pub ninc: usize,
    pub nout: usize,
    /// Values in single precision, `o * ninc + i`, as Radiance holds them.
    pub values: Vec<f32>,
    /// Per incident patch, and per exiting patch for reciprocity; made by
    /// [`KlemsMatrix::finish`].
    forward: Vec<CumDist>,
    backward: Vec<CumDist>,
}

impl KlemsMatrix {
    pub fn new(inc: AngleBasis, inc_orient: Orient, out: AngleBasis, out_orient: Orient) -> KlemsMatrix {
        let (ninc, nout) = (inc.nangles, out.nangles);
        KlemsMatrix {
            inc,
            inc_orient,
            out,
            out_orient,
            ninc,
            nout,
            values: vec![0.0; ninc * nout],
            forward: Vec::new(),
            backward: Vec::new(),
        }
    }

    pub fn incoming(&self) -> Oriented<'_> {
        Oriented { basis: &self.inc, orient: self.inc_orient }
    }
    pub fn outgoing(&self) -> Oriented<'_> {
        Oriented { basis: &self.out, orient: self.out_orient }
    }

    pub fn value(&self, o: usize, i: usize) -> f32 {
        self.values[o * self.ninc + i]
    }

    /// The value with Radiance's position-dependent perturbation of ±0.03%
    /// (`mBSDF_color`, which breaks ties between equal patches).
    pub fn perturbed(&self, i: usize, o: usize) -> f32 {
        let mut d = 2.0 * self.ninc as f64 / (i as f64 + 0.22545) + 4.0 * self.nout as f64 / (o as f64 + 0.70281);
        d -= d.trunc();
        (self.value(o, i) as f64 * (1.0 + 6e-4 * (d - 0.5))) as f32
    }

    /// The least projected solid angle of the patches and the largest
    /// directional-hemispherical sum (`get_extrema`, on the values read).
    pub fn extrema(&self) -> (f64, f64) {
        let mut min_psa = std::f64::consts::PI;
        let ohm: Vec<f64> = (0..self.nout).map(|o| self.out.proj_solid_angle(Some(o))).collect();
        for &w in &ohm {
            min_psa = min_psa.min(w);
        }
        let mut max_hemi = 0.0f64;
        for i in 0..self.ninc {
            let hemi: f64 = (0..self.nout).rev().map(|o| ohm[o] * self.value(o, i) as f64).sum();
            max_hemi = max_hemi.max(hemi);
        }
        if self.inc != self.out || self.inc_orient != self.out_orient {
            for i in 0..self.ninc {
                min_psa = min_psa.min(self.inc.proj_solid_angle(Some(i)));
            }
        }
        (min_psa, max_hemi)
    }

    /// Take out the least (perturbed) value as a diffuse part (`subtract_min`),
    /// returning its hemispherical amount (π × the value), or 0 when it is
    /// too small to bother (below 0.01/π).
    pub fn subtract_min(&mut self) -> f64 {
        let mut min = f32::MAX;
        for i in 0..self.ninc {
            for o in 0..self.nout {
                min = min.min(self.perturbed(i, o));
            }
        }
        if (min as f64) <= 0.01 / std::f64::consts::PI {
            return 0.0;
        }
        for v in &mut self.values {
            *v -= min;
        }
        std::f64::consts::PI * min as f64
    }

    /// Make the cumulative distributions (after the values are final).
    pub fn finish(&mut self) {
        self.forward = (0..self.ninc).map(|i| self.make_cdist(i, false)).collect();
        self.backward = (0..self.nout).map(|o| self.make_cdist(o, true)).collect();
    }

    fn make_cdist(&self, index: usize, reverse: bool) -> CumDist {
        let n = if reverse { self.ninc } else { self.nout };
        let mut sums = Vec::with_capacity(n + 1);
        sums.push(0.0f64);
        for k in 0..n {
            let v = if reverse {
                self.value(index, k) as f64 * self.inc.proj_solid_angle(Some(k))
            } else {
                self.value(k, index) as f64 * self.out.proj_solid_angle(Some(k))
            };
            let last = sums[k];
            sums.push(last + v);
        }
        let total = sums[n];
        let scale = if total > 0.0 { CDIST_MAX as f64 / total } else { 0.0 };
        let mut table = Vec::with_capacity(n + 1);
        table.push(0);
        for s in &sums[1..n] {
            table.push((scale * s + 0.5) as u32);
        }
        table.push(CDIST_MAX);
        CumDist { total, table, reverse }
    }

    /// The value for an incident and an exiting direction, trying the
    /// reverse pair when neither falls in its basis (`SDgetMtxBSDF`); None
    /// when this component has nothing there.
    pub fn eval(&self, inv: Vec3, outv: Vec3) -> Option<f64> {
        let mut i = self.incoming().patch_of(inv);
        let mut o = self.outgoing().patch_of(outv);
        if i.is_none() && o.is_none() {
            i = self.incoming().patch_of(outv);
            o = self.outgoing().patch_of(inv);
        }
        Some(self.perturbed(i?, o?) as f64)
    }

    /// Widen `psa` by the patches of `v1` (exiting) and `v2` (incident;
    /// `v1` again when None), as `SDqueryMtxProjSA` does for `min`/`max`
    /// queries (`psa[0]` the least, `psa[1]` the largest).
    pub fn query_psa(&self, psa: &mut [f64; 2], v1: Vec3, v2: Option<Vec3>, query: super::Query) {
        let w2 = v2.unwrap_or(v1);
        let mut out_psa = self.outgoing().proj_solid_angle(self.outgoing().patch_of(v1));
        let mut inc_psa = self.incoming().proj_solid_angle(self.incoming().patch_of(w2));
        if v2.is_some() && out_psa <= 0.0 && inc_psa <= 0.0 {
            inc_psa = self.outgoing().proj_solid_angle(self.outgoing().patch_of(w2));
            out_psa = self.incoming().proj_solid_angle(self.incoming().patch_of(v1));
        }
        if query == super::Query::MinMax {
            psa[1] = psa[1].max(inc_psa).max(out_psa);
        }
        if inc_psa > 0.0 && inc_psa < psa[0] {
            psa[0] = inc_psa;
        }
        if out_psa > 0.0 && out_psa < psa[0] {
            psa[0] = out_psa;
        }
    }

    /// The cumulative distribution for an incident direction, by its own
    /// patch or (reciprocity) by its patch in the exiting basis
    /// (`SDgetMtxCDist`).
    pub fn cdist(&self, inv: Vec3) -> Option<&CumDist> {
        if let Some(i) = self.incoming().patch_of(inv) {
            return self.forward.get(i);
        }
        self.outgoing().patch_of(inv).and_then(|o| self.backward.get(o))
    }

    /// The direction `x` ∈ [0, 1) picks from a distribution (`SDsampMtxCDist`):
    /// the patch by a binary search of the table, the place in it by the
    /// rest of `x`.
    pub fn sample(&self, cd: &CumDist, x: f64) -> Option<Vec3> {
        let target = (x * CDIST_MAX as f64) as u32;
        let n = cd.table.len() - 1;
        let (mut lo, mut hi) = (0usize, n);
        loop {
            let mid = (lo + hi) >> 1;
            if mid == lo {
                break;
            }
            if target >= cd.table[mid] {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        // Unsigned, as Radiance subtracts (a table may dip where the least
        // value taken out was a perturbed one).
        let span = cd.table[hi].wrapping_sub(cd.table[lo]) as f64;
        let frac = (x * CDIST_MAX as f64 - cd.table[lo] as f64) / span;
        let basis = if cd.reverse { self.incoming() } else { self.outgoing() };
        basis.direction(lo, frac.clamp(0.0, 1.0 - 1e-16))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::klems_basis::builtin;

    /// A quarter-basis reflection matrix (front incident, front exiting)
    /// with value 0.1 + 0.01·i + 0.001·o.
    fn matrix() -> KlemsMatrix {
        let q = builtin()[2].clone();
        let mut m = KlemsMatrix::new(q.clone(), Orient::FrontIn, q, Orient::FrontOut);
        for o in 0..m.nout {
            for i in 0..m.ninc {
                m.values[o * m.ninc + i] = (0.1 + 0.01 * i as f64 + 0.001 * o as f64) as f32;
            }
        }
        m.finish();
        m
    }

    #[test]
    fn lookup_finds_the_patch_pair() {
        let m = matrix();
        // Incident along the normal from the front: patch 0. Exiting at
        // 36° toward +x: ring 2's first patch, 9.
        let inv = Vec3::new(0.0, 0.0, 1.0);
        let t = 36f64.to_radians();
        let outv = Vec3::new(t.sin(), 0.0, t.cos());
        let v = m.eval(inv, outv).unwrap();
        let want = 0.1 + 0.001 * 9.0;
        assert!((v - want).abs() < 4e-4 * want, "{v} {want}");
        // The front-incident basis mirrors x and y: incident from +x is the
        // patch at azimuth 180°.
        let inc_x = Vec3::new(t.sin(), 0.0, t.cos());
        let i = Oriented { basis: &m.inc, orient: Orient::FrontIn }.patch_of(inc_x);
        assert_eq!(i, Some(9 + 6));
        // Both below: reciprocity finds nothing either way.
        assert_eq!(m.eval(-inv, -outv), None);
    }

    #[test]
    fn perturbation_is_within_three_hundredths_of_a_percent() {
        let m = matrix();
        for i in 0..m.ninc {
            for o in 0..m.nout {
                let (p, v) = (m.perturbed(i, o) as f64, m.value(o, i) as f64);
                assert!((p / v - 1.0).abs() <= 3.0001e-4);
            }
        }
    }

    #[test]
    fn cumulative_distribution_totals_the_hemisphere() {
        let m = matrix();
        let cd = m.cdist(Vec3::Z).unwrap();
        let want: f64 = (0..m.nout).map(|o| m.value(o, 0) as f64 * m.out.proj_solid_angle(Some(o))).sum();
        assert!((cd.total - want).abs() < 1e-12);
        let (_, max_hemi) = m.extrema();
        assert!(max_hemi >= cd.total - 1e-12);
        // Sampled directions fall in the front hemisphere, and the
        // sampling follows the values' weights.
        let mut counts = vec![0usize; m.nout];
        let n = 4000;
        for k in 0..n {
            let d = m.sample(cd, (k as f64 + 0.5) / n as f64).unwrap();
            assert!(d.z > 0.0);
            counts[m.out.patch_of(d).unwrap()] += 1;
        }
        for o in 0..m.nout {
            let p = m.value(o, 0) as f64 * m.out.proj_solid_angle(Some(o)) / cd.total;
            assert!((counts[o] as f64 / n as f64 - p).abs() < 2.0 / n as f64 + 1e-9, "patch {o}");
        }
    }

    #[test]
    fn subtracting_the_minimum_leaves_a_zero() {
        let mut m = matrix();
        let d = m.subtract_min();
        assert!(d > 0.0);
        let least = (0..m.ninc).flat_map(|i| (0..m.nout).map(move |o| (i, o))).map(|(i, o)| m.perturbed(i, o)).fold(f32::MAX, f32::min);
        assert!(least.abs() < 1e-4, "{least}");
    }

    #[test]
    fn projected_solid_angle_queries() {
        let m = matrix();
        let mut psa = [10.0, 0.0];
        m.query_psa(&mut psa, Vec3::Z, None, crate::bsdf::Query::MinMax);
        let p0 = m.out.proj_solid_angle(Some(0));
        assert_eq!(psa, [p0, p0]);
        let mut psa = [10.0, 0.0];
        m.query_psa(&mut psa, -Vec3::Z, None, crate::bsdf::Query::Min);
        assert_eq!(psa[0], 10.0);
    }
}
