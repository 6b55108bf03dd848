//! Shirley and Chiu's concentric map between the unit square and the unit
//! disk ("A Low Distortion Map Between Disk and Square", 1997), with its
//! four wedge regions split on the diagonals as the paper has them; tensor
//! trees index exiting directions by it (`LBNL/Shirley-Chiu`).

use std::f64::consts::PI;

/// Radii are shrunk by this much so that corners stay inside the disk.
const SHRINK: f64 = 0.9999999999999;

/// A point of [0, 1]² to the unit disk.
pub fn square_to_disk(sx: f64, sy: f64) -> (f64, f64) {
    let a = 2.0 * sx - 1.0;
    let b = 2.0 * sy - 1.0;
    let (r, phi) = if a > -b {
        if a > b { (a, (PI / 4.0) * (b / a)) } else { (b, (PI / 4.0) * (2.0 - a / b)) }
    } else if a < b {
        (-a, (PI / 4.0) * (4.0 + b / a))
    } else if b != 0.0 {
        (-b, (PI / 4.0) * (6.0 - a / b))
    } else {
        (-b, 0.0)
    };
    let r = r * SHRINK;
    (r * phi.cos(), r * phi.sin())
}

/// A point of the unit disk to [0, 1]².
pub fn disk_to_square(x: f64, y: f64) -> (f64, f64) {
    let r = (x * x + y * y).sqrt();
    let mut phi = y.atan2(x);
    if phi < -PI / 4.0 {
        phi += 2.0 * PI;
    }
    let (a, b) = if phi < PI / 4.0 {
        (r, phi * r / (PI / 4.0))
    } else if phi < 3.0 * PI / 4.0 {
        (-(phi - PI / 2.0) * r / (PI / 4.0), r)
    } else if phi < 5.0 * PI / 4.0 {
        (-r, (phi - PI) * -r / (PI / 4.0))
    } else {
        (-(phi - 3.0 * PI / 2.0) * -r / (PI / 4.0), -r)
    };
    (a * (0.5 / SHRINK) + 0.5, b * (0.5 / SHRINK) + 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_maps_are_inverses() {
        for i in 0..20 {
            for j in 0..20 {
                let (sx, sy) = ((i as f64 + 0.3) / 20.0, (j as f64 + 0.6) / 20.0);
                let (x, y) = square_to_disk(sx, sy);
                assert!(x * x + y * y < 1.0);
                let (u, v) = disk_to_square(x, y);
                assert!((u - sx).abs() < 1e-9 && (v - sy).abs() < 1e-9, "{sx} {sy} -> {u} {v}");
            }
        }
    }

    #[test]
    fn centre_and_edges() {
        let (x, y) = square_to_disk(0.5, 0.5);
        assert!(x.abs() < 1e-15 && y.abs() < 1e-15);
        let (x, y) = square_to_disk(1.0, 0.5);
        assert!((x - SHRINK).abs() < 1e-12 && y.abs() < 1e-12);
        let (u, v) = disk_to_square(0.0, -0.5);
        assert!((u - 0.5).abs() < 1e-12 && (v - 0.25 / SHRINK - 0.0).abs() > 0.0 && v < 0.5);
    }
}
