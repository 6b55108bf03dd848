//! MGF colours: CIE (x, y) chromaticities or 41-sample spectra from 380 to
//! 780 nm, as the MGF library keeps them (`c`, `cxy`, `cspec`, `cct`,
//! `cmix`), and their conversion to Radiance RGB.
//!
//! The library dithers spectral samples with `drand48`, unseeded, so the
//! samples (and the RGB made from them) depend on how many random numbers
//! were drawn before: [`Rand48`] is that generator, started where an
//! unseeded C program starts it.

/// Number of spectral samples, and their range and spacing in nm.
pub const NSAMP: usize = 41;
pub const MIN_WL: i32 = 380;
pub const MAX_WL: i32 = 780;
pub const WL_STEP: i32 = 10;
/// The nominal maximum sample value.
pub const MAX_V: f64 = 10000.0;

/// Spectrum set / defined with a spectrum / (x, y) set / defined with
/// (x, y) / efficacy set.
pub const SSPEC: u16 = 1;
pub const DSPEC: u16 = 2;
pub const SXY: u16 = 4;
pub const DXY: u16 = 8;
pub const SEFF: u16 = 16;

pub use crate::random::Rand48;

/// One colour. `name` is the colour's name when a client asked the library
/// to remember it (mgf2rad does for `cspec` and `cct`).
#[derive(Clone, Debug, PartialEq)]
pub struct Color {
    pub name: Option<String>,
    pub flags: u16,
    pub ssamp: [i16; NSAMP],
    pub ssum: i64,
    pub cx: f32,
    pub cy: f32,
    pub eff: f32,
}

impl Default for Color {
    /// The default colour: equal-energy white.
    fn default() -> Color {
        Color {
            name: None,
            flags: DXY | SXY | SSPEC | SEFF,
            ssamp: [10000; NSAMP],
            ssum: NSAMP as i64 * 10000,
            cx: (1.0f64 / 3.0) as f32,
            cy: (1.0f64 / 3.0) as f32,
            eff: 178.006,
        }
    }
}

/// CIE 1931 standard observer, sampled as the library samples it, with each
/// curve's sum and efficacy.
const X31: [i16; NSAMP] = [
    14, 42, 143, 435, 1344, 2839, 3483, 3362, 2908, 1954, 956, 320, 49, 93, 633, 1655, 2904, 4334, 5945, 7621, 9163,
    10263, 10622, 10026, 8544, 6424, 4479, 2835, 1649, 874, 468, 227, 114, 58, 29, 14, 7, 3, 2, 1, 0,
];
const Y31: [i16; NSAMP] = [
    0, 1, 4, 12, 40, 116, 230, 380, 600, 910, 1390, 2080, 3230, 5030, 7100, 8620, 9540, 9950, 9950, 9520, 8700,
    7570, 6310, 5030, 3810, 2650, 1750, 1070, 610, 320, 170, 82, 41, 21, 10, 5, 2, 1, 1, 0, 0,
];
const Z31: [i16; NSAMP] = [
    65, 201, 679, 2074, 6456, 13856, 17471, 17721, 16692, 12876, 8130, 4652, 2720, 1582, 782, 422, 203, 87, 39, 21,
    17, 11, 8, 3, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
];
const X31_SUM: f64 = 106836.0;
const Y31_SUM: f64 = 106856.0;
const Z31_SUM: f64 = 106770.0;
const X31_EFF: f32 = 362.230;
const Y31_EFF: f32 = 493.525;
const Z31_EFF: f32 = 54.363;
/// The derived (imaginary) CIE primaries, for (x, y) to spectrum.
const XP: [i16; NSAMP] = [
    -174, -198, -195, -197, -202, -213, -235, -272, -333, -444, -688, -1232, -2393, -4497, -6876, -6758, -5256,
    -3100, -815, 1320, 3200, 4782, 5998, 6861, 7408, 7754, 7980, 8120, 8199, 8240, 8271, 8292, 8309, 8283, 8469,
    8336, 8336, 8336, 8336, 8336, 8336,
];
const YP: [i16; NSAMP] = [
    -451, -431, -431, -430, -427, -417, -399, -366, -312, -204, 57, 691, 2142, 4990, 8810, 9871, 9122, 7321, 5145,
    3023, 1123, -473, -1704, -2572, -3127, -3474, -3704, -3846, -3927, -3968, -3999, -4021, -4038, -4012, -4201,
    -4066, -4066, -4066, -4066, -4066, -4066,
];
const ZP: [i16; NSAMP] = [
    4051, 4054, 4052, 4053, 4054, 4056, 4059, 4064, 4071, 4074, 4056, 3967, 3677, 2933, 1492, 313, -440, -795, -904,
    -918, -898, -884, -869, -863, -855, -855, -851, -848, -847, -846, -846, -846, -845, -846, -843, -845, -845, -845,
    -845, -845, -845,
];

/// C's conversion of a double to `short` (truncation; saturating where C
/// would be undefined).
fn to_short(v: f64) -> i16 {
    v as i16
}

impl Color {
    /// Set (x, y) (`cxy`).
    pub fn set_xy(&mut self, x: f32, y: f32) {
        self.cx = x;
        self.cy = y;
        self.flags = DXY | SXY;
    }

    /// Make the representations in `fl` available (`c_ccvt`).
    pub fn convert(&mut self, fl: u16, rng: &mut Rand48) {
        let fl = fl & !self.flags;
        if fl == 0 {
            return;
        }
        if self.flags & (SXY | SSPEC) == 0 {
            *self = Color::default();
            return;
        }
        if fl & SXY != 0 {
            let (mut x, mut y, mut z) = (0.0f64, 0.0f64, 0.0f64);
            for i in 0..NSAMP {
                let s = f64::from(self.ssamp[i]);
                x += f64::from(X31[i]) * s;
                y += f64::from(Y31[i]) * s;
                z += f64::from(Z31[i]) * s;
            }
            x /= X31_SUM;
            y /= Y31_SUM;
            z /= Z31_SUM;
            z += x + y;
            if z > 1e-6 {
                self.cx = (x / z) as f32;
                self.cy = (y / z) as f32;
            } else {
                self.cx = (1.0f64 / 3.0) as f32;
                self.cy = self.cx;
            }
            self.flags |= SXY;
        }
        if fl & SSPEC != 0 {
            let x = f64::from(self.cx);
            let y = f64::from(self.cy);
            let z = 1.0 - x - y;
            self.ssum = 0;
            for i in 0..NSAMP {
                let v = to_short(
                    x * f64::from(XP[i]) + y * f64::from(YP[i]) + z * f64::from(ZP[i]) + rng.next_f64(),
                );
                if v < 0 {
                    self.ssamp[i] = 0;
                } else {
                    self.ssamp[i] = v;
                    self.ssum += i64::from(v);
                }
            }
            self.flags |= SSPEC;
        }
        if fl & SEFF != 0 {
            if self.flags & SSPEC != 0 {
                let y: f64 = (0..NSAMP).map(|i| f64::from(Y31[i]) * f64::from(self.ssamp[i])).sum();
                self.eff = ((683.0 / MAX_V) * y / (self.ssum as f64 + 0.0001)) as f32;
            } else {
                let (cx, cy) = (self.cx, self.cy);
                self.eff = cx * X31_EFF + cy * Y31_EFF + (1.0 - cx - cy) * Z31_EFF;
            }
            self.flags |= SEFF;
        }
    }

    /// Assign a spectrum sampled evenly from `wlmin` to `wlmax` (`c_sset`);
    /// gives its Y, 0 when the spectrum is unusable.
    pub fn set_spectrum(&mut self, mut wlmin: f64, mut wlmax: f64, spec: &[f32], rng: &mut Rand48) -> f64 {
        let mut nwl = spec.len() as i64;
        let mut spec = spec;
        if nwl <= 1 || wlmin >= f64::from(MAX_WL) || wlmax <= f64::from(MIN_WL) || wlmin >= wlmax {
            return 0.0;
        }
        let mut wlstep = (wlmax - wlmin) / (nwl as f64 - 1.0);
        while wlmin < f64::from(MIN_WL) {
            wlmin += wlstep;
            nwl -= 1;
            spec = spec.get(1..).unwrap_or(&[]);
        }
        while wlmax > f64::from(MAX_WL) {
            wlmax -= wlstep;
            nwl -= 1;
        }
        if nwl <= 1 || wlmin >= wlmax {
            return 0.0;
        }
        let nwl = nwl as usize;
        let mut imax = nwl;
        let mut boxpos = 0.0f64;
        let mut boxstep = 1.0f64;
        let step = f64::from(WL_STEP);
        if wlstep < step {
            imax = ((wlmax - wlmin) / step + 1e-7) as usize;
            boxpos = (wlmin - f64::from(MIN_WL)) / step;
            boxstep = wlstep / step;
            wlstep = step;
        }
        let mut va = [0.0f32; NSAMP + 1];
        let mut scale = 0.0f64;
        let mut yval = 0.0f64;
        let mut pos = 0usize;
        for i in 0..imax.min(NSAMP) {
            va[i] = 0.0;
            let mut n = 0;
            while boxpos < i as f64 + 0.5 && pos < nwl {
                va[i] += spec.get(pos).copied().unwrap_or(0.0);
                pos += 1;
                n += 1;
                boxpos += boxstep;
            }
            if n > 1 {
                va[i] = (f64::from(va[i]) / f64::from(n)) as f32;
            }
            let v = f64::from(va[i]);
            if v > scale {
                scale = v;
            } else if v < -scale {
                scale = -v;
            }
            yval += v * f64::from(Y31[i]);
        }
        if scale <= 1e-7 {
            return 0.0;
        }
        yval /= Y31_SUM;
        scale = MAX_V / scale;
        self.ssum = 0;
        let mut wl0 = wlmin;
        pos = 0;
        for i in 0..NSAMP {
            let wl = f64::from(MIN_WL + i as i32 * WL_STEP);
            if wl < wlmin || wl > wlmax {
                self.ssamp[i] = 0;
                continue;
            }
            while wl0 + wlstep < wl + 0.01 {
                wl0 += wlstep;
                pos += 1;
            }
            let at = |k: usize| f64::from(va.get(k).copied().unwrap_or(0.0));
            let v = if wl + 0.01 >= wl0 && wl - 0.01 <= wl0 {
                scale * at(pos) + rng.next_f64()
            } else {
                rng.next_f64() + scale / wlstep * (at(pos) * (wl0 + wlstep - wl) + at(pos + 1) * (wl - wl0))
            };
            self.ssamp[i] = to_short(v);
            self.ssum += i64::from(self.ssamp[i]);
        }
        self.flags = DSPEC | SSPEC;
        yval
    }

    /// A black body at `tk` kelvin (`c_bbtemp`); false below 1000 K.
    pub fn set_blackbody(&mut self, tk: f64, rng: &mut Rand48) -> bool {
        const C1: f64 = 3.741832e-16;
        const C2: f64 = 1.4388e-2;
        let bbsp = |l: f64, t: f64| C1 / (l * l * l * l * l * ((C2 / (t * l)).exp() - 1.0));
        if tk < 1000.0 {
            return false;
        }
        let wl = (C2 * 0.2 / tk).clamp(f64::from(MIN_WL) * 1e-9, f64::from(MAX_WL) * 1e-9);
        let sf = MAX_V / bbsp(wl, tk);
        self.ssum = 0;
        for i in 0..NSAMP {
            let wl = f64::from(MIN_WL + i as i32 * WL_STEP) * 1e-9;
            self.ssamp[i] = to_short(sf * bbsp(wl, tk) + rng.next_f64());
            self.ssum += i64::from(self.ssamp[i]);
        }
        self.flags = DSPEC | SSPEC;
        true
    }

    /// Are the two colours the same to the library's tolerance (`c_equiv`)?
    pub fn equiv(&mut self, other: &mut Color, rng: &mut Rand48) -> bool {
        if (self.flags ^ other.flags) & (DXY | DSPEC) != 0 {
            return false;
        }
        self.convert(SXY, rng);
        other.convert(SXY, rng);
        if (f64::from(self.cx) - f64::from(other.cx)).abs() + (f64::from(self.cy) - f64::from(other.cy)).abs() > 0.015 {
            return false;
        }
        if self.flags & DXY != 0 {
            return true;
        }
        let thresh = 10000 / 200 * (self.ssum + other.ssum);
        (0..NSAMP).all(|i| {
            (i64::from(self.ssamp[i]) * other.ssum - i64::from(other.ssamp[i]) * self.ssum).abs() <= thresh
        })
    }

    /// Is the colour (near) grey (`c_isgrey`)?
    pub fn is_grey(&mut self, rng: &mut Rand48) -> bool {
        if self.flags & (SXY | SSPEC) == 0 {
            return true;
        }
        self.convert(SXY, rng);
        let (x, y) = (f64::from(self.cx), f64::from(self.cy));
        (0.323..=0.343).contains(&x) && (0.323..=0.343).contains(&y)
    }
}

/// Mix `c1` and `c2` with weights `w1` and `w2` (`c_cmix`).
pub fn mix(w1: f64, c1: &mut Color, w2: f64, c2: &mut Color, rng: &mut Rand48) -> Color {
    if w1 == 0.0 {
        return c2.clone();
    }
    if w2 == 0.0 {
        return c1.clone();
    }
    let mut res = c1.clone();
    if (c1.flags | c2.flags) & DSPEC != 0 {
        c1.convert(SSPEC | SEFF, rng);
        c2.convert(SSPEC | SEFF, rng);
        if c1.ssum * c2.ssum == 0 {
            return Color::default();
        }
        let w1 = w1 / (f64::from(c1.eff) * c1.ssum as f64);
        let w2 = w2 / (f64::from(c2.eff) * c2.ssum as f64);
        let mut cmix = [0.0f32; NSAMP];
        let mut scale = 0.0f64;
        for i in 0..NSAMP {
            cmix[i] = (w1 * f64::from(c1.ssamp[i]) + w2 * f64::from(c2.ssamp[i])) as f32;
            let v = f64::from(cmix[i]);
            if v > scale {
                scale = v;
            } else if v < -scale {
                scale = -v;
            }
        }
        let scale = MAX_V / scale;
        res.ssum = 0;
        for i in 0..NSAMP {
            res.ssamp[i] = to_short(scale * f64::from(cmix[i]) + rng.next_f64());
            res.ssum += i64::from(res.ssamp[i]);
        }
        res.flags = DSPEC | SSPEC;
    } else {
        c1.convert(SXY, rng);
        c2.convert(SXY, rng);
        let w1 = w1 * f64::from(c2.cy);
        let w2 = w2 * f64::from(c1.cy);
        let scale = w1 + w2;
        if scale == 0.0 {
            return Color::default();
        }
        let scale = 1.0 / scale;
        res.cx = ((w1 * f64::from(c1.cx) + w2 * f64::from(c2.cx)) * scale) as f32;
        res.cy = ((w1 * f64::from(c1.cy) + w2 * f64::from(c2.cy)) * scale) as f32;
        res.flags = DXY | SXY;
    }
    res
}

/// Radiance's standard primaries (nominal CRT, equal-energy white).
const PRIMS: [(f64, f64); 4] = [(0.640, 0.330), (0.290, 0.600), (0.150, 0.060), (1.0 / 3.0, 1.0 / 3.0)];

/// Radiance's `xyz2rgbmat`, computed in double and kept in float as C does.
fn xyz2rgb() -> [[f32; 3]; 3] {
    let [(xr, yr), (xg, yg), (xb, yb), (xw, yw)] = PRIMS;
    let crd = (1.0 / yw) * (xw * (yg - yb) - yw * (xg - xb) + xg * yb - xb * yg);
    let cgd = (1.0 / yw) * (xw * (yb - yr) - yw * (xb - xr) - xr * yb + xb * yr);
    let cbd = (1.0 / yw) * (xw * (yr - yg) - yw * (xr - xg) + xr * yg - xg * yr);
    [
        [
            ((yg - yb - xb * yg + yb * xg) / crd) as f32,
            ((xb - xg - xb * yg + xg * yb) / crd) as f32,
            ((xg * yb - xb * yg) / crd) as f32,
        ],
        [
            ((yb - yr - yb * xr + yr * xb) / cgd) as f32,
            ((xr - xb - xr * yb + xb * yr) / cgd) as f32,
            ((xb * yr - xr * yb) / cgd) as f32,
        ],
        [
            ((yr - yg - yr * xg + yg * xr) / cbd) as f32,
            ((xg - xr - xg * yr + xr * yg) / cbd) as f32,
            ((xr * yg - xg * yr) / cbd) as f32,
        ],
    ]
}

/// The brightness weights of the primaries (`CIE_rf`, `CIE_gf`, `CIE_bf`).
pub fn brightness_weights() -> [f64; 3] {
    let [(xr, yr), (xg, yg), (xb, yb), (xw, yw)] = PRIMS;
    let d = xr * (yg - yb) + xg * (yb - yr) + xb * (yr - yg);
    let crd = (1.0 / yw) * (xw * (yg - yb) - yw * (xg - xb) + xg * yb - xb * yg);
    let cgd = (1.0 / yw) * (xw * (yb - yr) - yw * (xb - xr) - xr * yb + xb * yr);
    let cbd = (1.0 / yw) * (xw * (yr - yg) - yw * (xr - xg) + xr * yg - xg * yr);
    [yr * crd / d, yg * cgd / d, yb * cbd / d]
}

/// CIE XYZ to RGB, clipped below at black keeping the brightness
/// (`cie_rgb`), in float as Radiance's COLOR is.
pub fn cie_rgb(xyz: [f32; 3]) -> [f32; 3] {
    let m = xyz2rgb();
    let mut rgb = [0.0f32; 3];
    for (k, row) in m.iter().enumerate() {
        rgb[k] = row[0] * xyz[0] + row[1] * xyz[1] + row[2] * xyz[2];
    }
    let brt = f64::from(xyz[1]);
    if brt < 0.0 {
        return [0.0; 3];
    }
    let grey = brt as f32;
    let mut vv = 1.0f64;
    let mut clipped = false;
    for &c in &rgb {
        if c < 0.0 {
            let v = (0.0 - f64::from(grey)) / (f64::from(c) - f64::from(grey));
            vv = vv.min(v);
            clipped = true;
        }
    }
    if clipped {
        for c in &mut rgb {
            *c = (vv * f64::from(*c) + (1.0 - vv) * f64::from(grey)) as f32;
        }
    }
    rgb
}

/// A colour at luminance `intensity` in RGB (mgf2rad's `cvtcolor`).
pub fn to_rgb(c: &mut Color, intensity: f64, rng: &mut Rand48) -> [f32; 3] {
    if intensity <= 0.0 {
        return [0.0; 3];
    }
    c.convert(SXY, rng);
    let y = intensity as f32;
    let x = c.cx / c.cy * y;
    let z = (f64::from(y) * (1.0 / f64::from(c.cy) - 1.0) - f64::from(x)) as f32;
    cie_rgb([x, y, z])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn white_is_grey_and_converts_to_equal_rgb() {
        let mut rng = Rand48::default();
        let mut c = Color::default();
        assert!(c.is_grey(&mut rng));
        let rgb = to_rgb(&mut c, 0.5, &mut rng);
        for v in rgb {
            assert!((v - 0.5).abs() < 1e-5, "{rgb:?}");
        }
    }

    #[test]
    fn xy_mix_of_equal_weights_is_between() {
        let mut rng = Rand48::default();
        let mut a = Color::default();
        a.set_xy(0.4, 0.4);
        let mut b = Color::default();
        b.set_xy(0.3, 0.3);
        let m = mix(1.0, &mut a, 1.0, &mut b, &mut rng);
        assert!(m.cx > 0.3 && m.cx < 0.4);
    }
}
