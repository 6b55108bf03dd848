//! An MGF material as a Radiance material, chosen and written as
//! Radiance's mgf2rad does: `light` or `glow` for emitters, `glass` or
//! `dielectric` for clear refractive ones, `WGMDfunc` where specular and
//! diffuse parts differ in colour or roughness, `trans`, `plastic`, else
//! `metal`. With `-s`, colours given as spectra become `spectrum`
//! modifiers.

use std::collections::HashMap;
use std::f64::consts::PI;

use crate::io::cformat::{format_f, format_g};
use crate::mgf::color::{brightness_weights, to_rgb, Color, Rand48, DSPEC, NSAMP, SEFF};
use crate::mgf::context::Material;

/// Radiance's luminous efficacy of white light (lm/W).
const WHITE_EFFICACY: f64 = 179.0;
/// The thickness assumed for a one-sided (dielectric) surface.
const ONE_SIDED_THICKNESS: f64 = 0.005;
/// "No glow distance" (`FHUGE`).
pub const FHUGE: f64 = 1e10;

/// Settings and memory of the material writer.
#[derive(Debug)]
pub struct MaterialWriter {
    pub glow_dist: f64,
    pub emult: f64,
    pub spectra: bool,
    /// Spectra already written, by colour name.
    spectra_done: HashMap<String, Color>,
    /// The name of an unnamed spectrum.
    generic: &'static str,
}

impl Default for MaterialWriter {
    fn default() -> MaterialWriter {
        MaterialWriter { glow_dist: FHUGE, emult: 1.0, spectra: false, spectra_done: HashMap::new(), generic: "spec*" }
    }
}

fn f(v: f32) -> String {
    format_f(f64::from(v), 6)
}

fn rgb_f(c: [f32; 3]) -> String {
    format!("{} {} {}", f(c[0]), f(c[1]), f(c[2]))
}

fn add(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// Is an RGB colour close to grey?
fn is_grey_rgb(c: [f32; 3]) -> bool {
    let w = brightness_weights();
    let y = w[0] * f64::from(c[0]) + w[1] * f64::from(c[1]) + w[2] * f64::from(c[2]);
    let d2: f64 = c.iter().map(|&v| (y - f64::from(v)).powi(2)).sum();
    d2 <= y * y * 0.0025
}

fn color_pattern(out: &mut Vec<u8>, name: &str, c: [f32; 3]) {
    out.extend_from_slice(format!("\nvoid colorfunc {name}\n4 {} .\n0\n0\n", rgb_f(c)).as_bytes());
}

/// Do two material components (both above 1%) have different colours?
fn clash(a: (f32, &mut Color), b: (f32, &mut Color), rng: &mut Rand48) -> bool {
    if f64::from(a.0) <= 0.01 || f64::from(b.0) <= 0.01 {
        return false;
    }
    !a.1.equiv(b.1, rng)
}

impl MaterialWriter {
    /// A colour at `intensity`: its RGB and the modifier to use (`void`,
    /// or a `spectrum` written to `out`).
    fn spectral(&mut self, out: &mut Vec<u8>, c: &mut Color, intensity: f64, rng: &mut Rand48) -> (String, [f32; 3]) {
        if !self.spectra || c.flags & DSPEC == 0 || intensity <= crate::FTINY {
            return ("void".into(), to_rgb(c, intensity, rng));
        }
        let rgb = [intensity as f32; 3];
        let Some(cbeg) = c.ssamp.iter().position(|&s| s != 0) else { return ("void".into(), rgb) };
        let name = match c.name.clone() {
            Some(n) => {
                let name = format!("{n}*");
                let fresh = match self.spectra_done.get_mut(&n) {
                    None => true,
                    Some(old) => !c.equiv(old, rng),
                };
                if !fresh {
                    return (name, rgb);
                }
                self.spectra_done.insert(n, c.clone());
                name
            }
            None => self.generic.to_string(),
        };
        c.convert(SEFF, rng);
        let cend = c.ssamp.iter().rev().take_while(|&&s| s == 0).count();
        let mut text = format!(
            "\nvoid spectrum {name}\n0\n0\n{} {} {}",
            NSAMP + 2 - cbeg - cend,
            380 + 10 * cbeg,
            780 - 10 * cend
        );
        let mult = (NSAMP as f32 * 178.006f32) / (c.ssum as f32 * c.eff);
        for i in cbeg..NSAMP - cend {
            if (i - cbeg + 1) % 6 == 0 {
                text.push('\n');
            }
            text.push('\t');
            text.push_str(&format_f(f64::from(c.ssamp[i]) * f64::from(mult), 5));
        }
        text.push('\n');
        out.extend_from_slice(text.as_bytes());
        (name, rgb)
    }

    /// Write material `name` as Radiance material text; `false` for an
    /// impossible one (reflectances and transmittances over 1).
    pub fn write(&mut self, out: &mut Vec<u8>, name: &str, m: &mut Material, rng: &mut Rand48) -> bool {
        let put = |out: &mut Vec<u8>, s: String| out.extend_from_slice(s.as_bytes());
        if f64::from(m.ed) > 0.1 {
            let (p, rgb) = self.spectral(out, &mut m.ed_c, self.emult * f64::from(m.ed) / (PI * WHITE_EFFICACY), rng);
            if self.glow_dist < FHUGE {
                put(out, format!("\n{p} glow {name}\n0\n0\n4 {} {}\n", rgb_f(rgb), format_f(self.glow_dist, 6)));
            } else {
                put(out, format!("\n{p} light {name}\n0\n0\n3 {}\n", rgb_f(rgb)));
            }
            return true;
        }
        let d = f64::from(m.rd + m.td + m.rs + m.ts);
        if !(0.0..=1.0).contains(&d) {
            return false;
        }
        let (rd, td, rs, ts) = (m.rd, m.td, m.rs, m.ts);
        if f64::from(m.nr) > 1.1
            && f64::from(ts) > 0.25
            && f64::from(rs) <= 0.125
            && f64::from(td) <= 0.01
            && f64::from(rd) <= 0.01
            && f64::from(m.rs_a) <= 0.01
            && f64::from(m.ts_a) <= 0.01
        {
            let mut rgb = to_rgb(&mut m.ts_c, f64::from(ts + rs), rng);
            if m.sided {
                for v in &mut rgb {
                    *v = f64::from(*v).powf(1.0 / ONE_SIDED_THICKNESS) as f32;
                }
                let g = |v: f32| format_g(f64::from(v), 6);
                put(out, format!("\nvoid dielectric {name}\n0\n0\n5 {} {} {} {} 0\n", g(rgb[0]), g(rgb[1]), g(rgb[2]), f(m.nr)));
            } else {
                put(out, format!("\nvoid glass {name}\n0\n0\n4 {} {}\n", rgb_f(rgb), f(m.nr)));
            }
            return true;
        }
        let wgmd = (f64::from(rs) > 0.02 && f64::from(ts) > 0.02 && f64::from(m.rs_a - m.ts_a).abs() > 0.02)
            || (f64::from(rs) > 0.05 && f64::from(rd) > 0.05 && !m.rs_c.is_grey(rng) && !m.rd_c.equiv(&mut m.rs_c, rng))
            || clash((ts, &mut m.ts_c), (td, &mut m.td_c.clone()), rng)
            || clash((td, &mut m.td_c), (rd, &mut m.rd_c.clone()), rng)
            || clash((rd, &mut m.rd_c), (ts, &mut m.ts_c.clone()), rng);
        if wgmd {
            self.generic = "rs_spec*";
            let (mut rs_p, mut rs_rgb) = self.spectral(out, &mut m.rs_c, f64::from(rs), rng);
            self.generic = "ts_spec*";
            let (mut ts_p, mut ts_rgb) = self.spectral(out, &mut m.ts_c, f64::from(ts), rng);
            self.generic = "td_spec*";
            let (td_p, td_rgb) = self.spectral(out, &mut m.td_c, f64::from(td), rng);
            self.generic = "spec*";
            let (p, rgb) = self.spectral(out, &mut m.rd_c, f64::from(rd), rng);
            if rs_p == "void" && !is_grey_rgb(rs_rgb) {
                rs_p = "rs_rgb*".into();
                color_pattern(out, &rs_p, rs_rgb);
                rs_rgb[1] = 1.0;
            }
            if ts_p == "void" && !is_grey_rgb(ts_rgb) {
                ts_p = "ts_rgb*".into();
                color_pattern(out, &ts_p, ts_rgb);
                ts_rgb[1] = 1.0;
            }
            put(
                out,
                format!(
                    "\n{p} WGMDfunc {name}\n13\t{rs_p} {} {} {}\n\t{ts_p} {} {} {}\n\t{td_p}\n\t0 0 1 .\n0\n9\t{}\n\t{}\n\t{}\n",
                    f(rs_rgb[1]),
                    f(m.rs_a),
                    f(m.rs_a),
                    f(ts_rgb[1]),
                    f(m.ts_a),
                    f(m.ts_a),
                    rgb_f(rgb),
                    rgb_f(rgb),
                    rgb_f(td_rgb)
                ),
            );
            return true;
        }
        if f64::from(td + ts) > 0.01 {
            let d = f64::from(rd + td + ts);
            let mut rgb = to_rgb(&mut m.rd_c, f64::from(rd) / d, rng);
            rgb = add(rgb, to_rgb(&mut m.td_c, f64::from(td) / d, rng));
            rgb = add(rgb, to_rgb(&mut m.ts_c, f64::from(ts) / d, rng));
            // Without specular parts real mgf2rad leaves this unset; 0 here.
            let a5 = if f64::from(rs + ts) > 0.0001 { (rs * m.rs_a + ts * m.ts_a) / (rs + ts) } else { 0.0 };
            let a6 = (td + ts) / (rd + td + ts);
            let scale =
                if f64::from(a6) < 0.999 { f64::from(rd) / (1.0 - f64::from(rs)) / (1.0 - f64::from(a6)) } else { f64::from(td + ts) };
            for v in &mut rgb {
                *v = (f64::from(*v) * scale) as f32;
            }
            put(
                out,
                format!("\nvoid trans {name}\n0\n0\n7 {}\n\t{} {} {} {}\n", rgb_f(rgb), f(rs), f(a5), f(a6), f(ts / (ts + td))),
            );
            return true;
        }
        if f64::from(rs) < 0.1 && (f64::from(rs) < 0.1 * f64::from(rd) || m.rs_c.is_grey(rng)) {
            let (p, rgb) = self.spectral(out, &mut m.rd_c, f64::from(rd) / (1.0 - f64::from(rs)), rng);
            put(out, format!("\n{p} plastic {name}\n0\n0\n5 {} {} {}\n", rgb_f(rgb), f(rs), f(m.rs_a)));
            return true;
        }
        let (p, rgb) = if m.rd_c.equiv(&mut m.rs_c, rng) {
            self.spectral(out, &mut m.rs_c, f64::from(rs + rd), rng)
        } else if rd <= 0.05f32 {
            let (p, rgb) = self.spectral(out, &mut m.rs_c, f64::from(rs), rng);
            (p, add(rgb, to_rgb(&mut m.rd_c, f64::from(rd), rng)))
        } else {
            let a = to_rgb(&mut m.rd_c, f64::from(rd), rng);
            ("void".to_string(), add(a, to_rgb(&mut m.rs_c, f64::from(rs), rng)))
        };
        put(out, format!("\n{p} metal {name}\n0\n0\n5 {} {} {}\n", rgb_f(rgb), f(rs / (rd + rs)), f(m.rs_a)));
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grey_diffuse_is_plastic_and_bright_emitters_are_lights() {
        let mut w = MaterialWriter::default();
        let mut rng = Rand48::default();
        let mut m = Material { rd: 0.5, ..Material::default() };
        let mut out = Vec::new();
        assert!(w.write(&mut out, "grey", &mut m, &mut rng));
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("\nvoid plastic grey\n0\n0\n5 0.5"), "{text}");
        let mut e = Material { ed: 100.0, ..Material::default() };
        let mut out = Vec::new();
        assert!(w.write(&mut out, "lamp", &mut e, &mut rng));
        assert!(String::from_utf8(out).unwrap().starts_with("\nvoid light lamp\n0\n0\n3 0.17"));
        let mut bad = Material { rd: 0.7, rs: 0.7, ..Material::default() };
        assert!(!w.write(&mut Vec::new(), "bad", &mut bad, &mut rng));
    }
}
