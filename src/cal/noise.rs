//! Radiance 6's noise functions (scene-language.md §4.5): Perlin's 2002
//! improved noise, its backward differences, and the fractal
//! midpoint-displacement noise `fnoise3`.

/// Step of the backward differences and of the fractal lattice.
const EPSILON: f64 = 0.0005;

/// Ken Perlin's reference permutation (Improving Noise, 2002).
const PERM: [u8; 256] = [
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69,
    142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219,
    203, 117, 35, 11, 32, 57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175,
    74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60, 211, 133, 230,
    220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216, 80, 73, 209, 76,
    132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173,
    186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206,
    59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163,
    70, 221, 153, 101, 155, 167, 43, 172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232,
    178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162,
    241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157, 184, 84, 204,
    176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141,
    128, 195, 78, 66, 215, 61, 156, 180,
];

fn perm(i: i32) -> i32 {
    i32::from(PERM[(i & 0xff) as usize])
}

/// The quintic fade curve 6t⁵ − 15t⁴ + 10t³.
fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

fn lerp(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

/// The dot product with one of the 12 gradient directions the hash picks.
fn grad(hash: i32, x: f64, y: f64, z: f64) -> f64 {
    let h = hash & 15;
    let u = if h < 8 { x } else { y };
    let v = if h < 4 {
        y
    } else if h == 12 || h == 14 {
        x
    } else {
        z
    };
    (if h & 1 == 0 { u } else { -u }) + (if h & 2 == 0 { v } else { -v })
}

/// The lattice cell of a coordinate as C computes it: `(int)x - (x < 0)`
/// (conversion saturates for huge values instead of being undefined).
fn cell(x: f64) -> i32 {
    (x as i32).wrapping_sub(i32::from(x < 0.0))
}

/// Perlin's improved noise at a point.
pub fn perlin(x: f64, y: f64, z: f64) -> f64 {
    let (cx, cy, cz) = (cell(x), cell(y), cell(z));
    let (x, y, z) = (x - f64::from(cx), y - f64::from(cy), z - f64::from(cz));
    let (cx, cy, cz) = (cx & 0xff, cy & 0xff, cz & 0xff);
    let (u, v, w) = (fade(x), fade(y), fade(z));
    let a = perm(cx) + cy;
    let aa = perm(a) + cz;
    let ab = perm(a + 1) + cz;
    let b = perm(cx + 1) + cy;
    let ba = perm(b) + cz;
    let bb = perm(b + 1) + cz;
    let near = lerp(
        v,
        lerp(u, grad(perm(aa), x, y, z), grad(perm(ba), x - 1.0, y, z)),
        lerp(u, grad(perm(ab), x, y - 1.0, z), grad(perm(bb), x - 1.0, y - 1.0, z)),
    );
    let far = lerp(
        v,
        lerp(u, grad(perm(aa + 1), x, y, z - 1.0), grad(perm(ba + 1), x - 1.0, y, z - 1.0)),
        lerp(
            u,
            grad(perm(ab + 1), x, y - 1.0, z - 1.0),
            grad(perm(bb + 1), x - 1.0, y - 1.0, z - 1.0),
        ),
    );
    lerp(w, near, far)
}

/// `noise3x/y/z`: backward difference along axis `axis` (0, 1, 2).
pub fn partial(x: f64, y: f64, z: f64, axis: usize) -> f64 {
    let f = perlin(x, y, z);
    let back = match axis {
        0 => perlin(x - EPSILON, y, z),
        1 => perlin(x, y - EPSILON, z),
        _ => perlin(x, y, z - EPSILON),
    };
    (f - back) / EPSILON
}

/// The lattice hash of `fnoise3`, in 64-bit wrapping integer arithmetic.
fn hash(s: i64) -> f64 {
    let s = s.wrapping_shl(13) ^ s;
    let m = s
        .wrapping_mul(s.wrapping_mul(s).wrapping_mul(15731).wrapping_add(789221))
        .wrapping_add(1376312589)
        & 0x7fff_ffff;
    1.0 - m as f64 / 1073741824.0
}

fn hash3(v: [i64; 3]) -> f64 {
    hash(
        17i64
            .wrapping_mul(v[0])
            .wrapping_add(23i64.wrapping_mul(v[1]))
            .wrapping_add(29i64.wrapping_mul(v[2])),
    )
}

/// Fractal noise: start from the hashed corners of the unit cell on the
/// 1/ε lattice and halve the step, displacing the centre, face and edge
/// points of the sub-cell holding the point, down to step 1.
pub fn fractal(p: [f64; 3]) -> f64 {
    let mut step: i64 = (1.0 / EPSILON) as i64;
    let sf = step as f64;
    let mut target = [0i64; 3];
    let mut beg = [0i64; 3];
    for i in 0..3 {
        target[i] = (sf * p[i]) as i64;
        beg[i] = (sf * p[i].floor()) as i64;
    }
    let mut fval = [0.0f64; 8];
    for (j, f) in fval.iter_mut().enumerate() {
        let mut v = beg;
        for i in 0..3 {
            if j & (1 << i) != 0 {
                v[i] = v[i].wrapping_add(step);
            }
        }
        *f = hash3(v);
    }
    loop {
        let mean = fval.iter().sum::<f64>() * 0.125;
        step >>= 1;
        if step == 0 {
            return mean;
        }
        let scale = step as f64 * EPSILON;
        let mut branch = 0usize;
        let mut v = [0i64; 3];
        for i in 0..3 {
            v[i] = beg[i].wrapping_add(step);
            if target[i] > v[i] {
                branch |= 1 << i;
            }
        }
        // centre of the cell
        fval[!branch & 7] = mean + scale * hash3(v);
        // the three faces the point's sub-cell touches
        for i in 0..3 {
            v[i] = if branch & (1 << i) != 0 { v[i].wrapping_add(step) } else { v[i].wrapping_sub(step) };
            let mut sum = 0.0;
            for (j, f) in fval.iter().enumerate() {
                if !(j ^ branch) & (1 << i) != 0 {
                    sum += f;
                }
            }
            fval[!(branch ^ (1 << i)) & 7] = 0.25 * sum + scale * hash3(v);
            v[i] = beg[i].wrapping_add(step);
        }
        // the three edges
        for i in 0..3 {
            let j1 = (i + 1) % 3;
            let j2 = (i + 2) % 3;
            for &j in &[j1, j2] {
                v[j] = if branch & (1 << j) != 0 { v[j].wrapping_add(step) } else { v[j].wrapping_sub(step) };
            }
            let sum = fval[branch & !(1 << i)] + fval[branch | (1 << i)];
            fval[branch ^ (1 << i)] = 0.5 * sum + scale * hash3(v);
            v[j1] = beg[j1].wrapping_add(step);
            v[j2] = beg[j2].wrapping_add(step);
        }
        for i in 0..3 {
            if branch & (1 << i) != 0 {
                beg[i] = beg[i].wrapping_add(step);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_values() {
        // scene-language.md §4.5 [measured]
        assert!((perlin(0.3, 0.4, 0.5) + 0.007353).abs() < 5e-7);
        assert!((partial(0.3, 0.4, 0.5, 0) + 1.171078).abs() < 5e-6);
        assert!((partial(0.3, 0.4, 0.5, 1) + 0.987183).abs() < 5e-6);
        assert!((partial(0.3, 0.4, 0.5, 2) + 0.688303).abs() < 5e-6);
        assert!((perlin(1.3, -2.4, 3.5) - 0.1150591).abs() < 5e-8);
        assert!((fractal([0.3, 0.4, 0.5]) + 0.414585).abs() < 5e-7);
    }
}
