//! The walk of obvhs's compressed wide BVH (Ylitie, Karras and Laine 2017)
//! with a node test of eight children at once where the processor has AVX2.
//!
//! obvhs tests a node's children four at a time with SSE, widening each
//! 8-bit child plane to f32 by scalar conversions, which is most of the
//! cost of a shadow ray in scenes of many small surfaces. With AVX2 the
//! eight planes of an axis are widened by two instructions. The arithmetic
//! is obvhs's, operation for operation (a multiply then an add, the same
//! order of max and min, no fused multiply-add), so a node reports the
//! same children bit for bit and the walk visits what obvhs's would.

use glam::{UVec2, Vec3A};
use obvhs::cwbvh::CwBvh;
use obvhs::cwbvh::node::CwBvhNode;
use obvhs::ray::Ray;

/// obvhs's node-test epsilon (`cwbvh::node::EPSILON`): boxes left before
/// this distance are not reported.
const NODE_EPSILON: f32 = 0.0001;

/// Walk `bvh` along `ray` nearest child first, calling `test(ray, leaf
/// position)` for every primitive whose box the ray reaches; a returned
/// distance below the ray's limit becomes the new limit (as obvhs's
/// `ray_traverse`).
#[inline]
pub fn ray_traverse(bvh: &CwBvh, ray: Ray, test: impl FnMut(&Ray, usize) -> f32) {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: AVX2 was detected at run time.
        return unsafe { ray_traverse_avx2(bvh, ray, test) };
    }
    walk(bvh, ray, test, |node, ray, oct_inv4| node.intersect_ray(ray, oct_inv4));
}

/// The walk compiled for AVX2, so that the node test is inlined in it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn ray_traverse_avx2(bvh: &CwBvh, ray: Ray, test: impl FnMut(&Ray, usize) -> f32) {
    // SAFETY: this function is only called where AVX2 was detected.
    walk(bvh, ray, test, |node, ray, oct_inv4| unsafe { children_hit_avx2(node, ray, oct_inv4) });
}

#[inline(always)]
fn walk(bvh: &CwBvh, ray: Ray, mut test: impl FnMut(&Ray, usize) -> f32, children_hit: impl Fn(&CwBvhNode, &Ray, u32) -> u32) {
    let mut ray = ray;
    let mut state = bvh.new_traversal(ray.direction);
    let mut node: &CwBvhNode;
    obvhs::traverse!(bvh, node, state, children_hit(node, &ray, state.oct_inv4), {
        let t = test(&ray, state.primitive_id as usize);
        if t < ray.tmax {
            ray.tmax = t;
        }
    });
}

/// Is AVX2 there (checked once by the standard library, then cached)?
#[inline(always)]
fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The node's hit mask as obvhs's `intersect_ray` makes it, eight
/// children at once.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn children_hit_avx2(node: &CwBvhNode, ray: &Ray, oct_inv4: u32) -> u32 {
    use std::arch::x86_64::*;
    let adj_dir_inv = node.compute_extent() * ray.inv_direction;
    let adj_origin = (Vec3A::from(node.p) - ray.origin) * ray.inv_direction;
    // The eight 8-bit planes of one side of an axis, as f32 (exact).
    let planes = |q: &[u8; 8]| {
        // SAFETY: reads exactly the 8 bytes of `q`; AVX2 is enabled here.
        unsafe { _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(q.as_ptr().cast()))) }
    };
    // Entry and exit distances along one axis: the near side is the far
    // plane for a negative direction.
    let axis = |lo: &[u8; 8], hi: &[u8; 8], negative: bool, inv: f32, org: f32| {
        let (near, far) = if negative { (hi, lo) } else { (lo, hi) };
        let (inv, org) = (_mm256_set1_ps(inv), _mm256_set1_ps(org));
        (
            _mm256_add_ps(_mm256_mul_ps(planes(near), inv), org),
            _mm256_add_ps(_mm256_mul_ps(planes(far), inv), org),
        )
    };
    let (tmin_x, tmax_x) = axis(&node.child_min_x, &node.child_max_x, ray.direction.x < 0.0, adj_dir_inv.x, adj_origin.x);
    let (tmin_y, tmax_y) = axis(&node.child_min_y, &node.child_max_y, ray.direction.y < 0.0, adj_dir_inv.y, adj_origin.y);
    let (tmin_z, tmax_z) = axis(&node.child_min_z, &node.child_max_z, ray.direction.z < 0.0, adj_dir_inv.z, adj_origin.z);
    let tmin = _mm256_max_ps(tmin_x, _mm256_max_ps(tmin_y, tmin_z));
    let tmax = _mm256_min_ps(tmax_x, _mm256_min_ps(tmax_y, tmax_z));
    let tmin = _mm256_max_ps(tmin, _mm256_set1_ps(NODE_EPSILON));
    let tmax = _mm256_min_ps(tmax, _mm256_set1_ps(ray.tmax));
    let mut mask = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(tmin, tmax)) as u32;
    let (child_bits8, bit_index8) = node.get_child_and_index_bits(oct_inv4);
    let mut hit_mask = 0u32;
    while mask != 0 {
        let child = mask.trailing_zeros() as usize;
        mask &= mask - 1;
        let byte = |x: u64| ((x >> (child * 8)) as u32) & 0xff;
        hit_mask |= byte(child_bits8) << byte(bit_index8);
    }
    hit_mask
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The eight-wide node test reports, for every node of a tree, the
    /// children obvhs's own test reports, for rays from everywhere in every
    /// direction (axis-parallel ones included) and with every limit.
    #[test]
    fn avx2_node_test_is_obvhs_s() {
        if !avx2() {
            eprintln!("note: no AVX2 here; the eight-wide node test is not checked");
            return;
        }
        let mut rnd = crate::geometry::testutil::uniform_sequence(5);
        let boxes: Vec<(crate::Vec3, crate::Vec3)> = (0..5000)
            .map(|_| {
                let c = crate::Vec3::new(rnd(), rnd(), rnd()) * 20.0;
                let h = crate::Vec3::new(rnd(), rnd(), rnd()) * 0.5;
                (c - h, c + h)
            })
            .collect();
        let (tree, _) = super::super::boxtree::BoxTree::build(boxes.len(), |i| boxes[i]);
        let bvh = tree.wide().expect("a wide tree");
        let mut checked = 0;
        for k in 0..3000 {
            let org = glam::Vec3A::new(rnd() as f32, rnd() as f32, rnd() as f32) * 24.0 - 2.0;
            let mut dir = glam::Vec3A::new(rnd() as f32 - 0.5, rnd() as f32 - 0.5, rnd() as f32 - 0.5);
            if k % 7 == 0 {
                dir.x = 0.0;
            }
            if k % 11 == 0 {
                dir.y = 0.0;
                dir.z = -0.0;
            }
            let ray = Ray::new(org, dir.normalize_or(glam::Vec3A::X), 0.0, (rnd() * 40.0) as f32);
            let oct_inv4 = bvh.new_traversal(ray.direction).oct_inv4;
            for node in &bvh.nodes {
                // SAFETY: AVX2 was detected above.
                assert_eq!(unsafe { children_hit_avx2(node, &ray, oct_inv4) }, node.intersect_ray(&ray, oct_inv4));
                checked += 1;
            }
        }
        assert!(checked > 100_000);
    }
}
