//! `gendaylit month day hour [options] -W|-L|-G|-E|-P …` (or `-ang alt azi`):
//! the Perez all-weather sky as a `skyfunc` brightfunc for `perezlum.cal`,
//! with the sun, from measured irradiance (`-W` direct normal and diffuse
//! horizontal, `-G` direct horizontal and diffuse, `-E` global via Erbs),
//! illuminance (`-L`), or the Perez parameters themselves (`-P`).
//!
//! Real gendaylit keeps several tables and intermediates in single
//! precision; the same roundings are made here so the printed figures agree.

use std::f64::consts::PI;
use std::fmt::Write as _;

use crate::error::Result;
use crate::io::cformat::{format_e, format_f};

use super::gensky::normsc;
use super::sun::{direction, jdate, sdec, Site, When};
use super::{atof, atoi, next_arg, raw_error};

/// Perez luminance coefficients (8 clearness bins × 5 parameters × 4).
const COEFF_PEREZ: [f32; 160] = [
    1.3525, -0.2576, -0.2690, -1.4366, -0.7670, 0.0007, 1.2734, -0.1233, 2.8000, 0.6004, 1.2375,
    1.000, 1.8734, 0.6297, 0.9738, 0.2809, 0.0356, -0.1246, -0.5718, 0.9938, -1.2219, -0.7730,
    1.4148, 1.1016, -0.2054, 0.0367, -3.9128, 0.9156, 6.9750, 0.1774, 6.4477, -0.1239, -1.5798,
    -0.5081, -1.7812, 0.1080, 0.2624, 0.0672, -0.2190, -0.4285, -1.1000, -0.2515, 0.8952, 0.0156,
    0.2782, -0.1812, -4.5000, 1.1766, 24.7219, -13.0812, -37.7000, 34.8438, -5.0000, 1.5218,
    3.9229, -2.6204, -0.0156, 0.1597, 0.4199, -0.5562, -0.5484, -0.6654, -0.2672, 0.7117, 0.7234,
    -0.6219, -5.6812, 2.6297, 33.3389, -18.3000, -62.2500, 52.0781, -3.5000, 0.0016, 1.1477,
    0.1062, 0.4659, -0.3296, -0.0876, -0.0329, -0.6000, -0.3566, -2.5000, 2.3250, 0.2937, 0.0496,
    -5.6812, 1.8415, 21.0000, -4.7656, -21.5906, 7.2492, -3.5000, -0.1554, 1.4062, 0.3988, 0.0032,
    0.0766, -0.0656, -0.1294, -1.0156, -0.3670, 1.0078, 1.4051, 0.2875, -0.5328, -3.8500, 3.3750,
    14.0000, -0.9999, -7.1406, 7.5469, -3.4000, -0.1078, -1.0750, 1.5702, -0.0672, 0.4016,
    0.3017, -0.4844, -1.0000, 0.0211, 0.5025, -0.5119, -0.3000, 0.1922, 0.7023, -1.6317, 19.0000,
    -5.0000, 1.2438, -1.9094, -4.0000, 0.0250, 0.3844, 0.2656, 1.0468, -0.3788, -2.4517, 1.4656,
    -1.0500, 0.0289, 0.4260, 0.3590, -0.3250, 0.1156, 0.7781, 0.0025, 31.0625, -14.5000,
    -46.1148, 55.3750, -7.2312, 0.4050, 13.3500, 0.6234, 1.5000, -0.6426, 1.8564, 0.5636,
];

/// Sky clearness bin bounds shared by the efficacy models.
const BOUNDS: [f64; 8] = [1.0, 1.065, 1.230, 1.500, 1.950, 2.800, 4.500, 6.200];

const SOLAR_CONSTANT_E: f64 = 1367.0;
const SOLAR_CONSTANT_L: f64 = 127500.0;
const HALF_SUN_ANGLE: f64 = 0.2665;
const CLEAR_MIN: f64 = 1.0;
const CLEAR_MAX: f64 = 12.01;
const BRIGHT_MIN: f64 = 0.01;
const BRIGHT_MAX: f64 = 0.6;
const WHITE_EFFICACY: f64 = 179.0;
const DEFAULT_DEW_POINT: f64 = 10.97353115;

/// The 145 sky patches the diffuse part is normalised over (degrees).
fn patches() -> impl Iterator<Item = (f64, f64)> {
    const ROWS: [(f64, usize); 8] =
        [(84.0, 30), (72.0, 30), (60.0, 24), (48.0, 24), (36.0, 18), (24.0, 12), (12.0, 6), (0.0, 1)];
    ROWS.into_iter().flat_map(|(theta, n)| (0..n).map(move |k| (theta, k as f64 * 360.0 / n as f64)))
}

fn radians(d: f64) -> f64 {
    d * (PI / 180.0)
}

/// How a run stopped early.
enum Stop {
    /// The "error sky" was printed: exit 0.
    ErrorSky,
    /// A fatal error: text for stdout, text for stderr.
    Fatal(String, String),
}

type Step<T> = std::result::Result<T, Stop>;

/// Which values the command line gave.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Input {
    Perez,
    Irradiance,
    Illuminance,
    HorizontalIrradiance,
    Erbs,
}

struct Daylit {
    prog: String,
    site: Site,
    year: i32,
    month: i32,
    day: i32,
    hour: f64,
    solar_time: bool,
    altitude: f64,
    azimuth: f64,
    clearness: f64,
    brightness: f64,
    diffuse_ill: f64,
    direct_ill: f64,
    diffuse_irr: f64,
    direct_irr: f64,
    global_irr: f64,
    sunzenith: f64,
    daynumber: f64,
    water: f64,
    dew_point: f64,
    output: i32,
    input: Input,
    color: bool,
    quiet: bool,
    cloudy: i32,
    sun: bool,
    ground_reflectance: f64,
    intermediate: bool,
    locus: [f32; 11],
    interval: f32,
    st: f64,
    sundir: [f64; 3],
    c_perez: [f64; 5],
    out: String,
    err: String,
}

impl Daylit {
    fn warn(&mut self, text: &str) {
        if !self.quiet {
            self.err.push_str(text);
        }
    }

    fn check_parametrization(&mut self) {
        if self.clearness < CLEAR_MIN {
            self.clearness = CLEAR_MIN;
        }
        if self.clearness > CLEAR_MAX {
            self.clearness = CLEAR_MAX - 0.001;
        }
        if self.brightness < BRIGHT_MIN {
            self.brightness = BRIGHT_MIN;
        }
        if self.brightness > BRIGHT_MAX {
            self.brightness = BRIGHT_MAX;
        }
    }

    fn check_pair(&mut self, illuminance: bool) -> Step<()> {
        let (word, limit) = if illuminance { ("illuminance", SOLAR_CONSTANT_L) } else { ("irradiance", SOLAR_CONSTANT_E) };
        let (mut dir, mut dif) =
            if illuminance { (self.direct_ill, self.diffuse_ill) } else { (self.direct_irr, self.diffuse_irr) };
        if dir < 0.0 {
            self.warn(&format!("Warning: direct {word} < 0. Using 0.0\n"));
            dir = 0.0;
        }
        if dif < 0.0 {
            self.warn(&format!("Warning: diffuse {word} < 0. Using 0.0\n"));
            dif = 0.0;
        }
        if illuminance {
            (self.direct_ill, self.diffuse_ill) = (dir, dif);
        } else {
            (self.direct_irr, self.diffuse_irr) = (dir, dif);
        }
        if dir + dif == 0.0 && self.altitude > 0.0 {
            self.warn(&format!("Warning: zero {word} at sun altitude > 0, printing error sky\n"));
            return Err(Stop::ErrorSky);
        }
        if dir > limit {
            self.warn(&format!("Warning: direct {word} exceeds solar constant\n"));
            return Err(Stop::ErrorSky);
        }
        Ok(())
    }

    fn eccentricity(&self) -> f64 {
        let a = 2.0 * PI * (self.daynumber - 1.0) / 365.0;
        1.00011 + 0.034221 * a.cos() + 0.00128 * a.sin() + 0.000719 * (2.0 * a).cos() + 0.000077 * (2.0 * a).sin()
    }

    fn air_mass(&mut self) -> f64 {
        if self.sunzenith > 90.0 {
            self.warn("Warning: air mass has reached the maximal value\n");
            self.sunzenith = 90.0;
        }
        1.0 / ((self.sunzenith * PI / 180.0).cos() + 0.15 * ((93.885 - self.sunzenith).ln() * -1.253).exp())
    }

    fn zenith_cubed(&self) -> f64 {
        let z = self.sunzenith * PI / 180.0;
        1.041 * z * z * z
    }

    fn sky_brightness(&mut self) -> f64 {
        self.diffuse_irr * self.air_mass() / (SOLAR_CONSTANT_E * self.eccentricity())
    }

    fn sky_clearness(&self) -> f64 {
        let k = self.zenith_cubed();
        ((self.diffuse_irr + self.direct_irr) / self.diffuse_irr + k) / (1.0 + k)
    }

    fn diffuse_from_brightness(&mut self) -> f64 {
        self.brightness / self.air_mass() * (SOLAR_CONSTANT_E * self.eccentricity())
    }

    fn direct_from_clearness(&mut self) -> f64 {
        let v = self.diffuse_from_brightness();
        v * ((self.clearness - 1.0) * (1.0 + self.zenith_cubed()))
    }

    fn category(&self, top: f64) -> Option<usize> {
        let mut found = None;
        for i in 0..8 {
            let hi = if i == 7 { top } else { BOUNDS[i + 1] };
            if self.clearness >= BOUNDS[i] && self.clearness < hi {
                found = Some(i);
            }
        }
        found
    }

    fn diffuse_efficacy(&mut self) -> Step<f64> {
        const A: [f64; 8] = [97.24, 107.22, 104.97, 102.39, 100.71, 106.42, 141.88, 152.23];
        const B: [f64; 8] = [-0.46, 1.15, 2.96, 5.59, 5.94, 3.83, 1.90, 0.35];
        const C: [f64; 8] = [12.00, 0.59, -5.53, -13.95, -22.75, -36.15, -53.24, -45.27];
        const D: [f64; 8] = [-8.91, -3.95, -8.77, -13.90, -23.74, -28.83, -14.03, -7.98];
        self.check_parametrization();
        let Some(k) = self.category(12.01) else {
            let msg = format!("Warning: sky clearness (= {}) too high, printing error sky\n", format_f(self.clearness, 3));
            self.warn(&msg);
            return Err(Stop::ErrorSky);
        };
        Ok(A[k] + B[k] * self.water + C[k] * (self.sunzenith * PI / 180.0).cos() + D[k] * self.brightness.ln())
    }

    fn direct_efficacy(&self) -> f64 {
        const A: [f64; 8] = [57.20, 98.99, 109.83, 110.34, 106.36, 107.19, 105.75, 101.18];
        const B: [f64; 8] = [-4.55, -3.46, -4.90, -5.84, -3.97, -1.25, 0.77, 1.58];
        const C: [f64; 8] = [-2.98, -1.21, -1.71, -1.99, -1.75, -1.51, -1.26, -1.10];
        const D: [f64; 8] = [117.12, 12.38, -8.81, -4.56, -6.16, -26.73, -34.44, -8.29];
        // Real gendaylit reads an unset bin here when none fits; the first
        // bin stands in for that (clearness is clamped into range before).
        let k = self.category(12.1).unwrap_or(0);
        let v = A[k] + B[k] * self.water + C[k] * (5.73 * self.sunzenith * PI / 180.0 - 5.0).exp() + D[k] * self.brightness;
        v.max(0.0)
    }

    fn illuminances_from_irradiances(&mut self) -> Step<()> {
        if self.output == 0 || self.output == 2 {
            self.diffuse_ill = self.diffuse_irr * self.diffuse_efficacy()?;
            self.direct_ill = self.direct_irr * self.direct_efficacy();
            self.check_pair(true)?;
        }
        Ok(())
    }

    fn illuminance_to_irradiance(&mut self) -> Step<()> {
        let (mut test1, mut test2) = (0.1, 0.1);
        self.diffuse_irr = self.diffuse_ill * SOLAR_CONSTANT_E / SOLAR_CONSTANT_L;
        self.direct_irr = self.direct_ill * SOLAR_CONSTANT_E / SOLAR_CONSTANT_L;
        self.clearness = self.sky_clearness();
        self.brightness = self.sky_brightness();
        self.check_parametrization();
        let mut counter = 0;
        let out_of = |c: f64, lo: f64, hi: f64| c < lo || c > hi;
        while ((self.diffuse_irr - test1).abs() > 10.0
            || (self.direct_irr - test2).abs() > 10.0
            || !out_of(self.clearness, CLEAR_MIN, CLEAR_MAX)
            || !out_of(self.brightness, BRIGHT_MIN, BRIGHT_MAX))
            && counter != 9
        {
            test1 = self.diffuse_irr;
            test2 = self.direct_irr;
            counter += 1;
            self.diffuse_irr = self.diffuse_ill / self.diffuse_efficacy()?;
            let d_eff = self.direct_efficacy();
            self.direct_irr = if d_eff < 0.1 { 0.0 } else { self.direct_ill / d_eff };
            self.brightness = self.sky_brightness();
            self.clearness = self.sky_clearness();
            self.check_parametrization();
        }
        Ok(())
    }

    /// The Perez parameters a–e for zenith angle `z` (radians).
    fn perez_coefficients(&self, z: f64, epsilon: f64, delta: f64, what: &str) -> Step<[f64; 5]> {
        if !(CLEAR_MIN..CLEAR_MAX).contains(&epsilon) {
            return Err(Stop::Fatal(String::new(), format!("Error: epsilon out of range in function {what}!\n")));
        }
        let delta = if epsilon > 1.065 && epsilon < 2.8 && delta < 0.2 { 0.2 } else { delta };
        let bin = match epsilon {
            e if e < 1.065 => 0,
            e if e < 1.230 => 1,
            e if e < 1.500 => 2,
            e if e < 1.950 => 3,
            e if e < 2.800 => 4,
            e if e < 4.500 => 5,
            e if e < 6.200 => 6,
            _ => 7,
        };
        let x = |i: usize, j: usize| f64::from(COEFF_PEREZ[20 * bin + 4 * i + j]);
        let lin = |i: usize| x(i, 0) + x(i, 1) * z + delta * (x(i, 2) + x(i, 3) * z);
        let mut c = [lin(0), lin(1), lin(2), lin(3), lin(4)];
        if bin == 0 {
            c[2] = (delta * (x(2, 0) + x(2, 1) * z)).powf(x(2, 2)).exp() - x(2, 3);
            c[3] = -(delta * (x(3, 0) + x(3, 1) * z)).exp() + x(3, 2) + delta * x(3, 3);
        }
        Ok(c)
    }

    fn relative_luminance(&self, dzeta: f64, gamma: f64, z: f64) -> Step<f64> {
        let c = self.perez_coefficients(z, self.clearness, self.brightness, "calc_rel_lum_perez")?;
        Ok((1.0 + c[0] * (c[1] / dzeta.cos()).exp()) * (1.0 + c[2] * (c[3] * gamma).exp() + c[4] * gamma.cos() * gamma.cos()))
    }

    fn sunrise_offset(&self) -> f64 {
        let w = (-(self.site.latitude.tan() * sdec(jdate(self.month, self.day)).tan())) as f32;
        let root = f64::from(1.0f32 - w * w).sqrt();
        (PI / 2.0 - f64::from(w).atan2(root)) * 180.0 / (PI * 15.0)
    }

    fn sunrise(&self) -> f64 {
        12.0 - self.sunrise_offset()
    }

    fn sunset(&self) -> f64 {
        12.0 + self.sunrise_offset()
    }

    fn sun_direction(&mut self) {
        self.sundir = direction(self.altitude, self.azimuth);
    }

    fn position_lines(&mut self) {
        let _ = writeln!(self.out, "# Local solar time: {}", format_f(self.st, 2));
        let _ = writeln!(
            self.out,
            "# Solar altitude and azimuth: {} {}",
            format_f(self.altitude * 180.0 / PI, 1),
            format_f(self.azimuth * 180.0 / PI, 1)
        );
    }

    fn error_sky(&mut self) {
        self.sun_direction();
        self.position_lines();
        let [x, y, z] = self.sundir.map(|v| format_f(v, 6));
        let _ = write!(
            self.out,
            "\nvoid brightfunc skyfunc\n2 skybright perezlum.cal\n0\n10 0.00 0.00  0.000 0.000 0.000 0.000 0.000  {x} {y} {z} \n"
        );
    }

    /// The sun's position from the date, or an early stop.
    fn solar_position(&mut self) -> Step<()> {
        if self.month == 0 {
            return Ok(());
        }
        let w = When { year: self.year, month: self.month, day: self.day, hour: self.hour, solar_time: self.solar_time };
        let (sd, st) = self.site.declination_and_time(&w);
        self.st = st;
        let when = format!("{} {} {}", self.month, self.day, format_f(self.hour, 3));
        if self.interval != 0.0 {
            if self.interval < 0.0 {
                return Err(Stop::Fatal(String::new(), "time interval negative\n".into()));
            }
            // `timeinterval/120` is a float division in real gendaylit.
            let half = f64::from(self.interval / 120.0);
            if (self.sunrise() - self.st).abs() <= half {
                self.st = (self.st + half + self.sunrise()) / 2.0;
                self.warn(&format!("Solar position corrected at time step {when}\n"));
            }
            if (self.sunset() - self.st).abs() < half {
                self.st = (self.st - half + self.sunset()) / 2.0;
                self.warn(&format!("Solar position corrected at time step {when}\n"));
            }
            if self.st < self.sunrise() - half || self.st > self.sunset() + half {
                self.warn(&format!("Warning: sun position too low, printing error sky at {when}\n"));
                self.altitude = self.site.salt(sd, self.st);
                self.azimuth = self.site.sazi(sd, self.st);
                return Err(Stop::ErrorSky);
            }
        } else if self.st < self.sunrise() || self.st > self.sunset() {
            let msg = format!(
                "Warning: sun altitude below zero at time step {} {} {}, printing error sky\n",
                self.month,
                self.day,
                format_f(self.hour, 2)
            );
            self.warn(&msg);
            self.altitude = self.site.salt(sd, self.st);
            self.azimuth = self.site.sazi(sd, self.st);
            return Err(Stop::ErrorSky);
        }
        self.altitude = self.site.salt(sd, self.st);
        self.azimuth = self.site.sazi(sd, self.st);
        self.daynumber = f64::from(jdate(self.month, self.day));
        Ok(())
    }

    fn compute(&mut self) -> Step<(f64, f64, f64)> {
        self.solar_position()?;
        if self.cloudy == 0 && self.altitude > 87.0 * PI / 180.0 {
            let msg = format!("{}: warning - sun too close to zenith, reducing altitude to 87 degrees\n", self.prog);
            self.warn(&msg);
            self.altitude = 87.0 * PI / 180.0;
        }
        self.sun_direction();
        self.sunzenith = 90.0 - self.altitude * 180.0 / PI;
        match self.input {
            Input::Perez => {
                self.check_parametrization();
                self.diffuse_irr = self.diffuse_from_brightness();
                self.direct_irr = self.direct_from_clearness();
                self.check_pair(false)?;
                self.illuminances_from_irradiances()?;
            }
            Input::Irradiance => {
                self.check_pair(false)?;
                self.brightness = self.sky_brightness();
                self.clearness = self.sky_clearness();
                self.check_parametrization();
                self.illuminances_from_irradiances()?;
            }
            Input::Illuminance => {
                self.check_pair(true)?;
                self.illuminance_to_irradiance()?;
                self.check_parametrization();
            }
            Input::HorizontalIrradiance | Input::Erbs => {
                if self.altitude <= 0.0 {
                    if self.input == Input::HorizontalIrradiance {
                        self.warn("Warning: sun altitude < 0, proceed with irradiance values of zero\n");
                    } else if self.global_irr > 50.0 {
                        self.warn("Warning: global irradiance higher than 50 W/m^2 while the sun altitude is lower than zero\n");
                    }
                    self.global_irr = 0.0;
                    self.direct_irr = 0.0;
                    self.diffuse_irr = 0.0;
                } else if self.input == Input::HorizontalIrradiance {
                    self.direct_irr /= self.altitude.sin();
                } else {
                    self.erbs();
                }
                self.check_pair(false)?;
                self.brightness = self.sky_brightness();
                self.clearness = self.sky_clearness();
                self.check_parametrization();
                self.illuminances_from_irradiances()?;
            }
        }
        let z = radians(self.sunzenith);
        self.c_perez = self.perez_coefficients(z, self.clearness, self.brightness, "coeff_lum_perez")?;
        let mut integral = 0.0;
        for (theta, phi) in patches() {
            let (t, p) = (radians(theta), radians(phi));
            let cg = z.cos() * t.cos() + z.sin() * t.sin() * p.cos();
            let gamma = if cg > 1.0 && cg < 1.1 {
                0.0
            } else if cg > 1.1 {
                return Err(Stop::Fatal("error in calculation of gamma (angle between point and sun".into(), String::new()));
            } else {
                cg.acos()
            };
            let lv = self.relative_luminance(t, gamma, z)? as f32;
            integral += f64::from(lv) * t.cos();
        }
        integral *= 2.0 * PI / 145.0;
        let diffnorm = match self.output {
            0 => self.diffuse_ill / integral / WHITE_EFFICACY,
            1 => self.diffuse_irr / integral,
            2 => self.diffuse_ill / integral,
            _ => return Err(Stop::Fatal(String::new(), "Wrong output specification.\n".into())),
        };
        let disk = 2.0 * PI * (1.0 - (HALF_SUN_ANGLE * PI / 180.0).cos());
        let solar = match self.output {
            0 => self.direct_ill / disk / WHITE_EFFICACY,
            1 => self.direct_irr / disk,
            _ => self.direct_ill / disk,
        };
        let zenith = self.relative_luminance(0.0, z, z)? * diffnorm;
        let mut normfactor = 0.0;
        if self.clearness == 1.0 {
            normfactor = 0.777778;
        }
        if self.clearness >= 6.0 {
            let f2 = 0.274 * (0.91 + 10.0 * (-3.0 * (PI / 2.0 - self.altitude)).exp() + 0.45 * self.sundir[2] * self.sundir[2]);
            normfactor = normsc(self.altitude, self.intermediate) / f2 / PI;
        }
        if self.clearness > 1.0 && self.clearness < 6.0 {
            self.intermediate = true;
            let f2 = (2.739 + 0.9891 * (0.3119 + 2.6 * self.altitude).sin())
                * (-(PI / 2.0 - self.altitude) * (0.4441 + 1.48 * self.altitude)).exp();
            normfactor = normsc(self.altitude, true) / f2 / PI;
        }
        let mut ground = zenith * normfactor;
        if self.sun && self.clearness > 1.0 {
            ground += 6.8e-5 / PI * solar * self.sundir[2];
        }
        ground *= self.ground_reflectance;
        if self.c_perez[1] > 0.0 {
            let msg = format!("Warning: positive Perez parameter B (= {}), printing error sky\n", format_f(self.c_perez[1], 6));
            self.warn(&msg);
            return Err(Stop::ErrorSky);
        }
        Ok((diffnorm, ground, solar))
    }

    fn erbs(&mut self) {
        let s0 = SOLAR_CONSTANT_E * self.eccentricity() * self.altitude.sin();
        if self.global_irr > s0 {
            self.warn("Warning: global irradiance is higher than the time-dependent solar constant s0\n");
            self.global_irr = s0 * 0.999;
        }
        let kt = self.global_irr / s0;
        let g = self.global_irr;
        if kt <= 0.22 {
            self.diffuse_irr = g * (1.0 - 0.09 * kt);
        } else if kt <= 0.8 {
            self.diffuse_irr = g * (0.9511 - 0.1604 * kt + 4.388 * kt.powi(2) - 16.638 * kt.powi(3) + 12.336 * kt.powi(4));
        } else if kt < 1.0 {
            self.diffuse_irr = g * 0.165;
        }
        self.direct_irr = g - self.diffuse_irr;
        let _ = writeln!(
            self.out,
            "# erbs_s0, erbs_kt, irr_dir_h, irr_diff: {} {} {} {}",
            format_f(s0, 3),
            format_f(kt, 3),
            format_f(self.direct_irr, 3),
            format_f(self.diffuse_irr, 3)
        );
        let _ = writeln!(self.out, "# WARNING: the -E option is only recommended for a rough estimation!");
        self.direct_irr /= self.altitude.sin();
    }

    fn print_sky(&mut self, diffnorm: f64, ground: f64, solar: f64) {
        self.position_lines();
        let _ = writeln!(
            self.out,
            "# epsilon, delta, atmospheric precipitable water content : {} {} {} ",
            format_f(self.clearness, 4),
            format_f(self.brightness, 4),
            format_f(self.water, 4)
        );
        let [x, y, z] = self.sundir.map(|v| format_f(v, 6));
        let angle = format_f(2.0 * HALF_SUN_ANGLE, 6);
        if self.sun {
            let b = if self.clearness > 1.0 {
                let e = format_e(solar, 3);
                format!("{e} {e} {e}")
            } else {
                "0.0 0.0 0.0".to_string()
            };
            let _ = write!(self.out, "\nvoid light solar\n0\n0\n3 {b}\n\nsolar source sun\n0\n0\n4 {x} {y} {z} {angle}\n");
        }
        if self.color && self.clearness < 4.5 && self.clearness > 1.065 {
            let msg = format!(
                "\twarning: sky clearness(epsilon)= {} \n\twarning: intermediate sky!! \n\twarning: color model for intermediate sky pending  \n\twarning: no color output ! \n",
                format_f(self.clearness, 6)
            );
            self.err.push_str(&msg);
            self.color = false;
        }
        let c: Vec<String> = self.c_perez.iter().map(|&v| format_f(v, 6)).collect();
        let c = c.join(" ");
        let (dn, gb) = (format_e(diffnorm, 3), format_e(ground, 3));
        if self.color {
            let locus: Vec<String> = self.locus.iter().map(|&v| format_f(f64::from(v), 6)).collect();
            let _ = writeln!(
                self.out,
                "\nvoid colorfunc skyfunc\n4 skybright_r skybright_g skybright_b perezlum_c.cal\n0\n22 {dn} {gb} {c} {x} {y} {z} {} {}",
                format_f(self.clearness, 6),
                locus.join(" ")
            );
        } else {
            let _ = writeln!(self.out, "\nvoid brightfunc skyfunc\n2 skybright perezlum.cal\n0\n10 {dn} {gb} {c} {x} {y} {z} ");
        }
    }
}

fn usage(prog: &str, msg: &str) -> crate::Error {
    raw_error(format!(
        "{prog}: Use error - {msg}\n\n\
Usage: {prog}      month day hour [-y year]\t[...]\n\
   or: {prog} -ang altitude azimuth\t\t[...]\n\
\t\tfollowed by:\t  -P          epsilon delta [options]\n\
\t\t\t or:\t  [-W|-L|-G]  direct_value diffuse_value [options]\n\
\t\t\t or:\t  -E          global_irradiance [options]\n\n\
    Description:\n\
\t-P epsilon delta  (these are the Perez parameters) \n\
\t-W direct-normal-irradiance diffuse-horizontal-irradiance (W/m^2)\n\
\t-L direct-normal-illuminance diffuse-horizontal-illuminance (lux)\n\
\t-G direct-horizontal-irradiance diffuse-horizontal-irradiance (W/m^2)\n\
\t-E global-horizontal-irradiance (W/m^2)\n\n\
\tOutput specification with option:\n\
\t-O [0|1|2]  (0=output in W/m^2/sr visible, 1=output in W/m^2/sr solar, 2=output in candela/m^2), default is 0 \n\
\tgendaylit version 2.5 (2018/04/18)  \n\n"
    ))
}

fn new_daylit(prog: &str) -> Daylit {
    Daylit {
        prog: prog.to_string(),
        site: Site::default(),
        year: 0,
        month: 0,
        day: 0,
        hour: 0.0,
        solar_time: false,
        altitude: 0.0,
        azimuth: 0.0,
        clearness: 0.0,
        brightness: 0.0,
        diffuse_ill: 0.0,
        direct_ill: 0.0,
        diffuse_irr: 0.0,
        direct_irr: 0.0,
        global_irr: 0.0,
        sunzenith: 0.0,
        daynumber: 0.0,
        water: 0.0,
        dew_point: DEFAULT_DEW_POINT,
        output: 0,
        input: Input::Perez,
        color: false,
        quiet: false,
        cloudy: 0,
        sun: true,
        ground_reflectance: 0.2,
        intermediate: false,
        locus: [-4.843e9, 2.5568e6, 0.24282e3, 0.23258, -4.843e9, 2.5568e6, 0.24282e3, 0.23258, -1.2848, 1.7519, -0.093786],
        interval: 0.0,
        st: 0.0,
        sundir: [0.0; 3],
        c_perez: [0.0; 5],
        out: String::new(),
        err: String::new(),
    }
}

fn parse_args(argv: &[String], d: &mut Daylit) -> Result<()> {
    let prog = d.prog.clone();
    if argv.len() < 4 {
        return Err(usage(&prog, "arg count"));
    }
    if argv[1] == "-ang" {
        d.altitude = atof(&argv[2]) * (PI / 180.0);
        d.azimuth = atof(&argv[3]) * (PI / 180.0);
    } else {
        d.month = atoi(&argv[1]);
        if !(1..=12).contains(&d.month) {
            return Err(usage(&prog, "bad month"));
        }
        d.day = atoi(&argv[2]);
        if !(1..=31).contains(&d.day) {
            return Err(usage(&prog, "bad day"));
        }
        d.hour = atof(&argv[3]);
        if !(0.0..24.0).contains(&d.hour) {
            return Err(usage(&prog, "bad hour"));
        }
        d.solar_time = argv[3].starts_with('+');
    }
    let mut i = 4;
    while i < argv.len() {
        let a = argv[i].as_bytes();
        if a.first() != Some(&b'-') && a.first() != Some(&b'+') {
            return Err(usage(&prog, "bad option"));
        }
        let real = |i: &mut usize| -> Result<f64> { Ok(atof(next_arg(argv, i)?)) };
        match a.get(1) {
            Some(b'd') => {
                d.dew_point = real(&mut i)?;
                if !(-40.0..=40.0).contains(&d.dew_point) {
                    d.dew_point = DEFAULT_DEW_POINT;
                }
            }
            Some(b's') => {
                d.cloudy = 0;
                d.sun = a[0] == b'+';
            }
            Some(b'y') => d.year = atoi(next_arg(argv, &mut i)?),
            Some(b'R') => {
                real(&mut i)?;
            }
            Some(b'c') => {
                d.cloudy = if a[0] == b'+' { 2 } else { 1 };
                d.sun = false;
            }
            Some(b'C') => {
                if a.get(2) == Some(&b'I') && a.get(3) == Some(&b'E') {
                    d.locus = [-4.607e9, 2.9678e6, 0.09911e3, 0.244063, -2.0064e9, 1.9018e6, 0.24748e3, 0.23704, -3.0, 2.87, -0.275];
                } else {
                    d.color = true;
                }
            }
            Some(b'l') => {
                let mut v = [0.0f32; 7];
                for x in &mut v {
                    *x = real(&mut i)? as f32;
                }
                d.locus = [v[0], v[1], v[2], v[3], v[0], v[1], v[2], v[3], v[4], v[5], v[6]];
            }
            Some(b't' | b'b') => {
                real(&mut i)?;
            }
            Some(b'w') => d.quiet = true,
            Some(b'g') => d.ground_reflectance = real(&mut i)?,
            Some(b'a') => d.site.latitude = real(&mut i)? * (PI / 180.0),
            Some(b'o') => d.site.longitude = real(&mut i)? * (PI / 180.0),
            Some(b'm') => d.site.meridian = real(&mut i)? * (PI / 180.0),
            Some(b'O') => d.output = real(&mut i)? as i32,
            Some(b'P') => {
                d.input = Input::Perez;
                d.clearness = real(&mut i)?;
                d.brightness = real(&mut i)?;
            }
            Some(&c @ (b'W' | b'G')) => {
                d.input = if c == b'W' { Input::Irradiance } else { Input::HorizontalIrradiance };
                d.direct_irr = real(&mut i)?;
                d.diffuse_irr = real(&mut i)?;
            }
            Some(b'L') => {
                d.input = Input::Illuminance;
                d.direct_ill = real(&mut i)?;
                d.diffuse_ill = real(&mut i)?;
            }
            Some(b'E') => {
                d.input = Input::Erbs;
                d.global_irr = real(&mut i)?;
            }
            Some(b'i') => d.interval = real(&mut i)? as f32,
            _ => return Err(usage(&prog, &format!("unknown option: {}", argv[i]))),
        }
        i += 1;
    }
    Ok(())
}

/// Run gendaylit: text for standard output and standard error.
pub fn run(argv: &[String], out: &mut String, err: &mut String) -> Result<()> {
    let prog = argv.first().map_or("gendaylit", String::as_str);
    let mut d = new_daylit(prog);
    if argv.len() == 2 && argv[1] == "-defaults" {
        let deg = 180.0 / PI;
        let _ = write!(
            out,
            "-g {}\t\t\t# Ground plane reflectance\n-t {}\t\t\t# Atmospheric betaturbidity\n-a {}\t\t\t# Site latitude (degrees)\n-o {}\t\t\t# Site longitude (degrees)\n-m {}\t\t\t# Standard meridian (degrees)\n",
            format_f(0.2, 6),
            format_f(0.1, 6),
            format_f(d.site.latitude * deg, 6),
            format_f(d.site.longitude * deg, 6),
            format_f(d.site.meridian * deg, 6)
        );
        return Ok(());
    }
    parse_args(argv, &mut d)?;
    if d.month != 0 && !d.solar_time && (d.site.meridian - d.site.longitude).abs() > 45.0 * PI / 180.0 {
        let _ = writeln!(
            d.err,
            "{prog}: warning: {} hours btwn. standard meridian and longitude",
            format_f((d.site.longitude - d.site.meridian) * 12.0 / PI, 1)
        );
    }
    d.water = (0.07 * d.dew_point - 0.075).exp();
    let _ = writeln!(d.out, "# {}", argv.join(" "));
    let result = match d.compute() {
        Ok((diffnorm, ground, solar)) => {
            d.print_sky(diffnorm, ground, solar);
            Ok(())
        }
        Err(Stop::ErrorSky) => {
            d.error_sky();
            Ok(())
        }
        Err(Stop::Fatal(o, e)) => {
            d.out.push_str(&o);
            Err(raw_error(e))
        }
    };
    out.push_str(&d.out);
    err.push_str(&d.err);
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generators::test_args as args;

    #[test]
    fn patches_cover_the_sky() {
        let p: Vec<(f64, f64)> = patches().collect();
        assert_eq!(p.len(), 145);
        assert_eq!(p[31], (72.0, 12.0));
        assert_eq!(p[62], (60.0, 30.0));
        assert_eq!(p[144], (0.0, 0.0));
    }

    #[test]
    fn night_gives_the_error_sky() {
        let (mut out, mut err) = (String::new(), String::new());
        run(&args("gendaylit 6 21 2 -W 0 0"), &mut out, &mut err).unwrap();
        assert!(out.contains("\n10 0.00 0.00  0.000 0.000 0.000 0.000 0.000  "), "{out}");
        assert!(err.contains("sun altitude below zero"));
    }

    #[test]
    fn a_clear_day() {
        let (mut out, mut err) = (String::new(), String::new());
        run(&args("gendaylit 6 21 12 -W 800 100"), &mut out, &mut err).unwrap();
        assert!(out.starts_with("# gendaylit 6 21 12 -W 800 100\n# Local solar time: "), "{out}");
        assert!(out.contains("\nsolar source sun\n0\n0\n4 "), "{out}");
        assert!(out.contains("2 skybright perezlum.cal\n0\n10 "), "{out}");
        assert!(parse_args(&args("gendaylit 6 21 25 -W 1 1"), &mut new_daylit("g")).is_err());
    }
}
