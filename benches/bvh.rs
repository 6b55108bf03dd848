//! BVH benchmark: 1M quads of a displaced 1000x1000 grid, plus random
//! camera-like rays. Reports build time, memory, and rays/second on one
//! thread and with rayon on 2 threads. Run: `cargo bench --bench bvh`.

use std::time::Instant;

use radiance::Vec3;
use radiance::accel::Bvh;
use radiance::geometry::Shape;
use radiance::scene::{Location, ObjType, Object};
use rayon::prelude::*;

const N: usize = 1000; // N x N quads
const RAYS: usize = 1_000_000;

fn height(x: f64, y: f64) -> f64 {
    0.05 * (x * 0.37).sin() * (y * 0.23).cos() + 0.02 * ((x + y) * 1.7).sin()
}

fn rss_kib() -> usize {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("VmRSS:")).map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap()))
        .unwrap_or(0)
}

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn main() {
    radiance::error::set_warnings(false);
    let loc = Location { file: "bench".into(), line: 0 };
    let rss0 = rss_kib();
    let t0 = Instant::now();
    let mut shapes = Vec::with_capacity(N * N);
    let s = 10.0 / N as f64;
    for j in 0..N {
        for i in 0..N {
            let (x0, y0) = (i as f64 * s, j as f64 * s);
            let mut rargs = Vec::with_capacity(12);
            // Planar quads: each tilted along x by the height difference
            // across it (a displaced grid without non-planar warnings).
            let (za, zb) = (height(x0 * 10.0, y0 * 10.0), height((x0 + s) * 10.0, y0 * 10.0));
            for (x, y, z) in [(x0, y0, za), (x0 + s, y0, zb), (x0 + s, y0 + s, zb), (x0, y0 + s, za)] {
                rargs.extend([x, y, z]);
            }
            let obj = Object { otype: ObjType::Polygon, name: "q".into(), modifier: None, sargs: vec![], rargs, loc: loc.clone() };
            shapes.push((j * N + i, Shape::from_object(&obj).unwrap().unwrap()));
        }
    }
    let t_shapes = t0.elapsed().as_secs_f64();
    let rss1 = rss_kib();
    let t1 = Instant::now();
    let bvh = Bvh::build(shapes);
    let t_build = t1.elapsed().as_secs_f64();
    let rss2 = rss_kib();
    println!("scene: {} quads (displaced grid), shapes made in {t_shapes:.2} s", bvh.len());
    println!("build: {t_build:.2} s");
    println!(
        "memory: Bvh::memory_bytes {:.1} MiB; RSS {:.1} MiB after shapes, {:.1} MiB after build (start {:.1})",
        bvh.memory_bytes() as f64 / 1048576.0,
        rss1 as f64 / 1024.0,
        rss2 as f64 / 1024.0,
        rss0 as f64 / 1024.0
    );

    // Rays: half from above aimed at random grid points, half from random
    // points just above the surface in random upward-ish directions
    // (secondary-ray-like, short and incoherent).
    let mut rng = Lcg(7);
    let rays: Vec<(Vec3, Vec3)> = (0..RAYS)
        .map(|k| {
            let target = Vec3::new(rng.next() * 10.0, rng.next() * 10.0, 0.0);
            if k % 2 == 0 {
                let org = Vec3::new(rng.next() * 20.0 - 5.0, rng.next() * 20.0 - 5.0, 3.0 + rng.next() * 5.0);
                (org, (target - org).normalize())
            } else {
                let org = target + Vec3::Z * (height(target.x * 10.0, target.y * 10.0) + 0.001);
                let d = Vec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() * 0.6 - 0.1).normalize();
                (org, d)
            }
        })
        .collect();
    let trace = |&(o, d): &(Vec3, Vec3)| bvh.closest_hit(o, d, f64::INFINITY, &radiance::accel::bvh::HitRules { skip: &|_| false, prefer: &|a, _, b, _| a > b }).is_some();

    let t2 = Instant::now();
    let hits1 = rays.iter().filter(|r| trace(r)).count();
    let single = RAYS as f64 / t2.elapsed().as_secs_f64();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let t3 = Instant::now();
    let hits2 = pool.install(|| rays.par_iter().filter(|r| trace(r)).count());
    let multi = RAYS as f64 / t3.elapsed().as_secs_f64();
    assert_eq!(hits1, hits2);
    println!("rays: {RAYS}, {hits1} hits");
    println!("1 thread:  {:.2} Mrays/s", single / 1e6);
    println!("2 threads: {:.2} Mrays/s (rayon)", multi / 1e6);
}
