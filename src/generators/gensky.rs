//! `gensky month day hour [options]` / `gensky -ang alt azi [options]` /
//! `gensky -defaults`: the CIE clear, intermediate, overcast and uniform
//! skies as a `skyfunc` brightfunc for `skybright.cal`, with the sun as a
//! `source` (`scene-language.md` §5.1).

use std::f64::consts::PI;
use std::fmt::Write as _;

use crate::error::Result;
use crate::io::cformat::{format_e, format_f};

use super::sun::{direction, Site, When};
use super::{atof, atoi, base_name, next_arg, printargs, raw_error};

/// Luminous efficacies (lm/W) of skylight and of direct sunlight.
const SKY_EFFICACY: f64 = 203.0;
const SUN_EFFICACY: f64 = 208.0;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum SkyType {
    Clear = 1,
    Overcast = 2,
    Uniform = 3,
    Intermediate = 4,
}

/// Time-zone names and their standard meridians (degrees west), in
/// Radiance's order (the first match wins: `AST`, `ADT`, `NDT` repeat).
pub const TIME_ZONES: [(&str, f64); 30] = [
    ("YST", 135.0), ("YDT", 120.0), ("PST", 120.0), ("PDT", 105.0), ("MST", 105.0),
    ("MDT", 90.0), ("CST", 90.0), ("CDT", 75.0), ("EST", 75.0), ("EDT", 60.0),
    ("AST", 60.0), ("ADT", 45.0), ("NST", 52.5), ("NDT", 37.5), ("GMT", 0.0),
    ("BST", -15.0), ("CET", -15.0), ("CEST", -30.0), ("EET", -30.0), ("EEST", -45.0),
    ("AST", -45.0), ("ADT", -60.0), ("GST", -60.0), ("GDT", -75.0), ("IST", -82.5),
    ("IDT", -97.5), ("JST", -135.0), ("NDT", -150.0), ("NZST", -180.0), ("NZDT", -195.0),
];

/// An hour argument: `H`, `H.h`, `H:MM`, optionally `+` first (solar
/// time) or a time-zone name after (standard time of that zone).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hour {
    pub hour: f64,
    pub solar: bool,
    /// Standard meridian (radians west) from a time-zone suffix.
    pub meridian: Option<f64>,
}

/// Parse an hour argument as Radiance's `cvthour` does; the error is the
/// text `prog` prints.
pub fn parse_hour(prog: &str, hs: &str) -> Result<Hour> {
    let b = hs.as_bytes();
    let solar = b.first() == Some(&b'+');
    let mut k = usize::from(solar);
    let skip_digits = |k: &mut usize| {
        while b.get(*k).is_some_and(u8::is_ascii_digit) {
            *k += 1;
        }
    };
    skip_digits(&mut k);
    let hour = if b.get(k) == Some(&b':') {
        k += 1;
        f64::from(atoi(hs)) + f64::from(atoi(&hs[k..])) / 60.0
    } else {
        if b.get(k) == Some(&b'.') {
            k += 1;
        }
        atof(hs)
    };
    skip_digits(&mut k);
    if k >= b.len() {
        return Ok(Hour { hour, solar, meridian: None });
    }
    if solar || !b[k].is_ascii_alphabetic() {
        return Err(raw_error(format!("{prog}: bad time format: {hs}\n")));
    }
    let zone = &b[k..];
    for (name, mer) in TIME_ZONES {
        let upper: Vec<u8> = zone.iter().map(|c| c & !0x20).collect();
        if upper == name.as_bytes() {
            return Ok(Hour { hour, solar, meridian: Some(mer * (PI / 180.0)) });
        }
    }
    let names: Vec<&str> = TIME_ZONES.iter().map(|z| z.0).collect();
    Err(raw_error(format!(
        "{prog}: unknown time zone: {}\nKnown time zones:\n\t{}\n",
        String::from_utf8_lossy(zone),
        names.join(" ")
    )))
}

/// Everything the command line sets.
#[derive(Clone, Debug)]
pub struct Sky {
    pub site: Site,
    /// 0 for `-ang`.
    pub month: i32,
    pub day: i32,
    pub year: i32,
    pub hour: f64,
    pub solar_time: bool,
    /// Given as `-ang` (radians), or computed.
    pub altitude: f64,
    pub azimuth: f64,
    pub sky: SkyType,
    pub sun: bool,
    /// Zenith value and its unit: 1 radiance (`-b`), −1 irradiance (`-B`).
    pub zenith: f64,
    pub zenith_unit: i32,
    pub solar: f64,
    pub solar_unit: i32,
    pub turbidity: f64,
    pub ground_reflectance: f64,
}

impl Default for Sky {
    fn default() -> Sky {
        Sky {
            site: Site::default(),
            month: 0,
            day: 0,
            year: 0,
            hour: 0.0,
            solar_time: false,
            altitude: 0.0,
            azimuth: 0.0,
            sky: SkyType::Clear,
            sun: true,
            zenith: 0.0,
            zenith_unit: 0,
            solar: 0.0,
            solar_unit: 0,
            turbidity: 2.45,
            ground_reflectance: 0.2,
        }
    }
}

fn usage(prog: &str, msg: &str) -> crate::Error {
    raw_error(format!(
        "{prog}: Use error - {msg}\nUsage: {prog} month day hour [options]\n   Or: {prog} -ang altitude azimuth [options]\n   Or: {prog} -defaults\n"
    ))
}

/// The CIE normalisation polynomial (E0·F2/L0) for clear or intermediate skies.
pub fn normsc(altitude: f64, intermediate: bool) -> f64 {
    const NFC: [[f64; 5]; 2] = [
        [2.766521, 0.547665, -0.369832, 0.009237, 0.059229],
        [3.5556, -2.7152, -1.3081, 1.0660, 0.60227],
    ];
    let nf = &NFC[usize::from(intermediate)];
    let x = (altitude - PI / 4.0) / (PI / 4.0);
    nf.iter().rev().skip(1).fold(nf[4], |nsc, c| nsc * x + c)
}

/// The default-values text of `-defaults`.
fn defaults_text(s: &Sky) -> String {
    let d = 180.0 / PI;
    format!(
        "+s\t\t\t\t# Sunny sky with sun\n-g {}\t\t\t# Ground plane reflectance\n-t {}\t\t\t# Atmospheric turbidity\n-a {}\t\t\t# Site latitude (degrees)\n-o {}\t\t\t# Site longitude (degrees)\n-m {}\t\t\t# Standard meridian (degrees)\n",
        format_f(s.ground_reflectance, 6),
        format_f(s.turbidity, 6),
        format_f(s.site.latitude * d, 6),
        format_f(s.site.longitude * d, 6),
        format_f(s.site.meridian * d, 6),
    )
}

/// Parse gensky's command line. `Ok(None)` means `-defaults`.
pub fn parse_args(argv: &[String]) -> Result<Option<Sky>> {
    let prog = argv.first().map_or("gensky", |a| base_name(a));
    let mut s = Sky::default();
    if argv.len() == 2 && argv[1] == "-defaults" {
        return Ok(None);
    }
    if argv.len() < 4 {
        return Err(usage(prog, "arg count"));
    }
    let mut got_meridian = false;
    if argv[1] == "-ang" {
        s.altitude = atof(&argv[2]) * (PI / 180.0);
        s.azimuth = atof(&argv[3]) * (PI / 180.0);
    } else {
        s.month = atoi(&argv[1]);
        if !(1..=12).contains(&s.month) {
            return Err(usage(prog, "bad month"));
        }
        s.day = atoi(&argv[2]);
        if !(1..=31).contains(&s.day) {
            return Err(usage(prog, "bad day"));
        }
        let h = parse_hour(prog, &argv[3])?;
        s.hour = h.hour;
        s.solar_time = h.solar;
        if let Some(m) = h.meridian {
            s.site.meridian = m;
            got_meridian = true;
        }
    }
    let mut i = 4;
    while i < argv.len() {
        let a = argv[i].as_bytes();
        if a.first() != Some(&b'-') && a.first() != Some(&b'+') {
            return Err(usage(prog, "bad option"));
        }
        let plus = a[0] == b'+';
        match a.get(1) {
            Some(b's') => {
                s.sky = SkyType::Clear;
                s.sun = plus;
            }
            Some(b'y') => s.year = atoi(next_arg(argv, &mut i)?),
            Some(&c @ (b'r' | b'R')) => {
                s.solar_unit = if c == b'R' { -1 } else { 1 };
                s.solar = atof(next_arg(argv, &mut i)?);
            }
            Some(b'c') => s.sky = SkyType::Overcast,
            Some(b'u') => s.sky = SkyType::Uniform,
            Some(b'i') => {
                s.sky = SkyType::Intermediate;
                s.sun = plus;
            }
            Some(b't') => s.turbidity = atof(next_arg(argv, &mut i)?),
            Some(&c @ (b'b' | b'B')) => {
                s.zenith_unit = if c == b'B' { -1 } else { 1 };
                s.zenith = atof(next_arg(argv, &mut i)?);
            }
            Some(b'g') => s.ground_reflectance = atof(next_arg(argv, &mut i)?),
            Some(b'a') => s.site.latitude = atof(next_arg(argv, &mut i)?) * (PI / 180.0),
            Some(b'o') => s.site.longitude = atof(next_arg(argv, &mut i)?) * (PI / 180.0),
            Some(b'm') => {
                let v = next_arg(argv, &mut i)?;
                if !got_meridian {
                    s.site.meridian = atof(v) * (PI / 180.0);
                }
            }
            _ => return Err(usage(prog, &format!("unknown option: {}", argv[i]))),
        }
        i += 1;
    }
    Ok(Some(s))
}

/// What gensky computed, for printing.
#[derive(Clone, Debug, PartialEq)]
pub struct SkyResult {
    pub sundir: [f64; 3],
    pub zenith: f64,
    pub ground: f64,
    pub f2: f64,
    pub solar: f64,
    pub sun: bool,
}

/// Compute the sky; comment lines go to `text`, warnings to `warn`.
pub fn compute(s: &Sky, prog: &str, text: &mut String, warn: &mut String) -> SkyResult {
    let overcast = matches!(s.sky, SkyType::Overcast | SkyType::Uniform);
    let mut altitude = s.altitude;
    let mut azimuth = s.azimuth;
    if s.month != 0 {
        let when = When { year: s.year, month: s.month, day: s.day, hour: s.hour, solar_time: s.solar_time };
        let (sd, st) = s.site.declination_and_time(&when);
        altitude = s.site.salt(sd, st);
        azimuth = s.site.sazi(sd, st);
        let _ = writeln!(text, "# Local solar time: {}", format_f(st, 2));
        let _ = writeln!(
            text,
            "# Solar altitude and azimuth: {} {}",
            format_f(180.0 / PI * altitude, 1),
            format_f(180.0 / PI * azimuth, 1)
        );
    }
    if !overcast && altitude > 87.0 * PI / 180.0 {
        let msg = "warning - sun too close to zenith, reducing altitude to 87 degrees";
        let _ = writeln!(warn, "{prog}: {msg}");
        let _ = writeln!(text, "# {msg}");
        altitude = 87.0 * PI / 180.0;
    }
    let sundir = direction(altitude, azimuth);
    let mut f2 = 0.0;
    let normfactor = match s.sky {
        SkyType::Uniform => 1.0,
        SkyType::Overcast => 0.777778,
        SkyType::Clear => {
            f2 = 0.274 * (0.91 + 10.0 * (-3.0 * (PI / 2.0 - altitude)).exp() + 0.45 * sundir[2] * sundir[2]);
            normsc(altitude, false) / f2 / PI
        }
        SkyType::Intermediate => {
            f2 = (2.739 + 0.9891 * (0.3119 + 2.6 * altitude).sin())
                * (-(PI / 2.0 - altitude) * (0.4441 + 1.48 * altitude)).exp();
            normsc(altitude, true) / f2 / PI
        }
    };
    let mut zenith = s.zenith;
    if s.zenith_unit == -1 {
        zenith /= normfactor * PI;
    } else if s.zenith_unit == 0 {
        zenith = if overcast {
            8.6 * sundir[2] + 0.123
        } else {
            (1.376 * s.turbidity - 1.81) * altitude.tan() + 0.38
        };
        if s.sky == SkyType::Intermediate {
            zenith = (zenith + 8.6 * sundir[2] + 0.123) / 2.0;
        }
        if zenith < 0.0 {
            zenith = 0.0;
        } else {
            zenith *= 1000.0 / SKY_EFFICACY;
        }
    }
    let mut ground = zenith * normfactor;
    let _ = writeln!(text, "# Ground ambient level: {}", format_f(ground, 1));
    let mut solar = s.solar;
    let mut sun = s.sun;
    if !overcast && sundir[2] > 0.0 && (s.solar_unit == 0 || solar > 0.0) {
        if s.solar_unit == -1 {
            solar /= 5.98e-5 * sundir[2];
        } else if s.solar_unit == 0 {
            solar = 1.5e9 / SUN_EFFICACY * (1.147 - 0.147 / sundir[2].max(0.16));
            if s.sky == SkyType::Intermediate {
                solar *= 0.15;
            }
        }
        ground += 6e-5 / PI * solar * sundir[2];
    } else {
        sun = false;
    }
    ground *= s.ground_reflectance;
    SkyResult { sundir, zenith, ground, f2, solar, sun }
}

/// The scene text for a computed sky.
pub fn sky_text(s: &Sky, r: &SkyResult, text: &mut String) {
    let [x, y, z] = r.sundir.map(|v| format_f(v, 6));
    if r.sun {
        let b = format_e(r.solar, 3);
        let _ = write!(
            text,
            "\nvoid light solar\n0\n0\n3 {b} {b} {b}\n\nsolar source sun\n0\n0\n4 {x} {y} {z} 0.5\n"
        );
    }
    let _ = write!(text, "\nvoid brightfunc skyfunc\n2 skybr skybright.cal\n0\n");
    let (zen, gnd) = (format_e(r.zenith, 3), format_e(r.ground, 3));
    if matches!(s.sky, SkyType::Overcast | SkyType::Uniform) {
        let _ = writeln!(text, "3 {} {zen} {gnd}", s.sky as i32);
    } else {
        let _ = writeln!(text, "7 {} {zen} {gnd} {} {x} {y} {z}", s.sky as i32, format_e(r.f2, 3));
    }
}

/// Run gensky: the text for standard output and for standard error.
pub fn run(argv: &[String], out: &mut String, err: &mut String) -> Result<()> {
    let prog = argv.first().map_or("gensky", |a| base_name(a));
    let Some(s) = parse_args(argv)? else {
        out.push_str(&defaults_text(&Sky::default()));
        return Ok(());
    };
    if s.year != 0 && !(1950..=2050).contains(&s.year) {
        let _ = writeln!(err, "{prog}: warning - year should be in range 1950-2050");
    }
    if s.month != 0 && !s.solar_time && (s.site.meridian - s.site.longitude).abs() > 45.0 * PI / 180.0 {
        let _ = writeln!(
            err,
            "{prog}: warning - {} hours btwn. standard meridian and longitude",
            format_f((s.site.longitude - s.site.meridian) * 12.0 / PI, 1)
        );
    }
    let _ = writeln!(out, "# {}", printargs(argv));
    let r = compute(&s, prog, out, err);
    sky_text(&s, &r, out);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generators::test_args as args;

    #[test]
    fn the_spec_example() {
        let (mut out, mut err) = (String::new(), String::new());
        run(&args("gensky 3 21 12 +s -a 37.8 -o 122 -m 120"), &mut out, &mut err).unwrap();
        let want = "# gensky 3 21 12 +s -a 37.8 -o 122 -m 120\n# Local solar time: 11.74\n\
# Solar altitude and azimuth: 51.6 -6.2\n# Ground ambient level: 15.1\n\n\
void light solar\n0\n0\n3 6.920e+06 6.920e+06 6.920e+06\n\n\
solar source sun\n0\n0\n4 0.067153 -0.617075 0.784034 0.5\n\n\
void brightfunc skyfunc\n2 skybr skybright.cal\n0\n\
7 1 1.159e+01 2.375e+01 6.926e-01 0.067153 -0.617075 0.784034\n";
        assert_eq!(out, want);
        assert!(err.is_empty());
    }

    #[test]
    fn hours_and_zones() {
        let h = parse_hour("g", "10:30EST").unwrap();
        assert_eq!(h.hour, 10.5);
        assert_eq!(h.meridian, Some(75.0 * PI / 180.0));
        assert!(parse_hour("g", "+10.5").unwrap().solar);
        assert_eq!(parse_hour("g", "9.5cest").unwrap().meridian, Some(-30.0 * PI / 180.0));
        assert!(parse_hour("g", "+10PST").is_err());
        assert!(parse_hour("g", "10-3").is_err());
        assert!(parse_hour("g", "10XYZ").unwrap_err().message.contains("unknown time zone: XYZ"));
    }

    #[test]
    fn bad_command_lines() {
        assert!(parse_args(&args("gensky 13 1 12")).is_err());
        assert!(parse_args(&args("gensky 3 0 12")).is_err());
        assert!(parse_args(&args("gensky 3 1")).is_err());
        assert!(parse_args(&args("gensky 3 1 12 -q")).unwrap_err().message.contains("unknown option: -q"));
        assert!(parse_args(&args("gensky 3 1 12 -a")).is_err());
    }
}
