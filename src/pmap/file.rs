//! The photon map file (pmapio.c `savePhotonMap`/`loadPhotonMap`,
//! pmapkdt.c `kdT_SavePhotons`/`kdT_LoadPhotons`), for Radiance 6's
//! in-core kd-tree build, file version `3.1k`:
//!
//! - an information header: `#?RADIANCE`, the command line, five statistics
//!   lines (NumPhotons, AvgFlux, Bbox, CoG, MaxDist^2), `N primary rays`
//!   when there are primaries, `FORMAT=Radiance_<Type>_kdT_Photon_Map`,
//!   `VERSION=3.1k`, an empty line;
//! - the version again as a NUL-ended string, the photon count as an
//!   8-byte integer, the mean flux (3 portable reals), min and max of each
//!   coordinate (x min, x max, y min, …), the centre of gravity (3 reals),
//!   the mean squared distance to it (1 real), the primary count (4 bytes)
//!   and each primary's source index (2 bytes);
//! - the photons in kd-tree (heap) order, 27 bytes each: position (3
//!   reals), normal (3 signed bytes), flux (RGBE, 4 bytes), primary index
//!   (4 bytes), flags (1 byte: axis, caustic, subprocess).

use super::{Photon, PmapType};
use crate::io::cformat::{format_e, format_f};
use crate::io::header::RADIANCE_ID;
use crate::io::portable::{put_int, put_real, put_str, ByteReader};
use crate::{Error, Result};

/// The file version this build reads and writes (`PMAP_FILEVER`).
pub const FILE_VERSION: &str = "3.1k";

/// Bytes of one stored photon.
pub const PHOTON_BYTES: usize = 27;

/// A photon map as its file holds it.
#[derive(Clone, Debug, PartialEq)]
pub struct PhotonMapFile {
    pub kind: PmapType,
    /// The header's command line (the line after `#?RADIANCE`), as written.
    pub command: String,
    /// Mean photon flux.
    pub avg_flux: [f32; 3],
    pub min_pos: [f32; 3],
    pub max_pos: [f32; 3],
    /// Centre of gravity (double in Radiance's map).
    pub cog: [f64; 3],
    /// Mean squared distance to the centre of gravity.
    pub cog_dist: f32,
    /// The emitting source index of each primary ray (contribution maps).
    pub primaries: Vec<i16>,
    /// The photons in kd-tree order (node i's children are 2i+1 and 2i+2).
    pub photons: Vec<Photon>,
}

/// Read a photon map file (`loadPhotonMap`); every failure names the file.
pub fn read_photon_map(path: &str) -> Result<PhotonMapFile> {
    let data = std::fs::read(path).map_err(|e| Error::io(&format!("can't open photon map file {path}"), &e))?;
    parse_photon_map(&data, path)
}

/// Split off the text header: its lines up to the empty line, and the rest.
fn split_header(data: &[u8]) -> Option<(Vec<&[u8]>, &[u8])> {
    let mut lines = Vec::new();
    let mut at = 0;
    loop {
        let end = at + data.get(at..)?.iter().position(|&b| b == b'\n')?;
        let line = &data[at..end];
        at = end + 1;
        if line.is_empty() {
            return Some((lines, &data[at..]));
        }
        lines.push(line);
    }
}

/// Does `format` match Radiance's glob `Radiance_*_Photon_Map`?
fn is_pmap_format(format: &str) -> bool {
    format.len() >= "Radiance__Photon_Map".len()
        && format.starts_with("Radiance_")
        && format.ends_with("_Photon_Map")
}

/// Parse a photon map from its bytes; `name` is the file named in errors.
pub fn parse_photon_map(data: &[u8], name: &str) -> Result<PhotonMapFile> {
    let not_pmap = || Error::user(format!("photon map file {name} has no header (not a photon map)"));
    let (lines, body) = split_header(data).ok_or_else(not_pmap)?;
    let mut format = None;
    let mut command = None;
    for (i, l) in lines.iter().enumerate() {
        let l = String::from_utf8_lossy(l);
        if let Some(f) = crate::io::header::format_value(&l) {
            format = Some(f.to_string());
        } else if i == 1 {
            command = Some(l.into_owned());
        }
    }
    let format = format.unwrap_or_default();
    if !is_pmap_format(&format) {
        return Err(Error::user(format!("photon map file {name} has unknown format {format}")));
    }
    let kind = PmapType::from_format(&format)
        .ok_or_else(|| Error::user(format!("file {name} contains an unknown photon map type")))?;
    let truncated = || Error::system(format!("error reading photon map file {name}: truncated"));
    let mut r = ByteReader::new(body);
    let version = r.string().ok_or_else(truncated)?;
    if version != FILE_VERSION.as_bytes() {
        return Err(Error::user(format!(
            "incompatible photon map file format in {name}: version {} (this build reads {FILE_VERSION})",
            String::from_utf8_lossy(version)
        )));
    }
    let count = r.int(8).ok_or_else(truncated)?;
    let mut real = || r.real().map(|v| v).ok_or_else(truncated);
    let avg_flux = [real()? as f32, real()? as f32, real()? as f32];
    let mut min_pos = [0f32; 3];
    let mut max_pos = [0f32; 3];
    for j in 0..3 {
        min_pos[j] = real()? as f32;
        max_pos[j] = real()? as f32;
    }
    let cog = [real()?, real()?, real()?];
    let cog_dist = real()? as f32;
    let nprim = r.int(4).ok_or_else(truncated)? as u32 as usize;
    if nprim.saturating_mul(2) > body.len() - r.position() {
        return Err(truncated());
    }
    let mut primaries = Vec::with_capacity(nprim);
    for _ in 0..nprim {
        primaries.push(r.int(2).ok_or_else(truncated)? as i16);
    }
    let rest = body.len() - r.position();
    if count < 1 || count as u64 > (rest / PHOTON_BYTES) as u64 {
        return Err(if count < 1 {
            Error::user(format!("photon map file {name} holds no photons"))
        } else {
            truncated()
        });
    }
    let mut photons = Vec::with_capacity(count as usize);
    for i in 0..count as usize {
        let mut pos = [0f32; 3];
        for p in &mut pos {
            *p = r.real().ok_or_else(truncated)? as f32;
        }
        let b = r.bytes(3 + 4 + 4 + 1).ok_or_else(truncated)?;
        let photon = Photon {
            pos,
            norm: [b[0] as i8, b[1] as i8, b[2] as i8],
            flux: [b[3], b[4], b[5], b[6]],
            primary: u32::from_be_bytes([b[7], b[8], b[9], b[10]]),
            flags: b[11],
        };
        if photon.axis() > 2 {
            return Err(Error::user(format!("error reading photon map file {name}: photon {i} has no kd-tree axis")));
        }
        photons.push(photon);
    }
    Ok(PhotonMapFile {
        kind,
        command: command.unwrap_or_default(),
        avg_flux,
        min_pos,
        max_pos,
        cog,
        cog_dist,
        primaries,
        photons,
    })
}

/// The file's bytes as `savePhotonMap` writes them.
pub fn encode_photon_map(m: &PhotonMapFile) -> Vec<u8> {
    let mut out = Vec::with_capacity(400 + m.photons.len() * PHOTON_BYTES);
    let f3 = |v: [f64; 3]| format!("{}, {}, {}", format_f(v[0], 3), format_f(v[1], 3), format_f(v[2], 3));
    let wide = |v: [f32; 3]| v.map(|x| x as f64);
    let mut text = format!("{RADIANCE_ID}\n{}\n", m.command);
    text += &format!("NumPhotons\t= {}\n", m.photons.len());
    let fl = wide(m.avg_flux);
    text += &format!("AvgFlux\t\t= [{}, {}, {}]\n", format_e(fl[0], 2), format_e(fl[1], 2), format_e(fl[2], 2));
    text += &format!("Bbox\t\t= [{}] [{}]\n", f3(wide(m.min_pos)), f3(wide(m.max_pos)));
    text += &format!("CoG\t\t= [{}]\n", f3(m.cog));
    text += &format!("MaxDist^2\t= {}\n", format_f(m.cog_dist as f64, 3));
    if !m.primaries.is_empty() {
        text += &format!("{} primary rays\n", m.primaries.len());
    }
    text += &format!("FORMAT={}\nVERSION={FILE_VERSION}\n\n", m.kind.format());
    out.extend_from_slice(text.as_bytes());
    put_str(&mut out, FILE_VERSION);
    put_int(&mut out, m.photons.len() as i64, 8);
    for v in m.avg_flux {
        put_real(&mut out, v as f64);
    }
    for j in 0..3 {
        put_real(&mut out, m.min_pos[j] as f64);
        put_real(&mut out, m.max_pos[j] as f64);
    }
    for v in m.cog {
        put_real(&mut out, v);
    }
    put_real(&mut out, m.cog_dist as f64);
    put_int(&mut out, m.primaries.len() as i64, 4);
    for &s in &m.primaries {
        put_int(&mut out, s as i64, 2);
    }
    for p in &m.photons {
        for v in p.pos {
            put_real(&mut out, v as f64);
        }
        for n in p.norm {
            out.push(n as u8);
        }
        out.extend_from_slice(&p.flux);
        put_int(&mut out, p.primary as i64, 4);
        out.push(p.flags);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sample() -> PhotonMapFile {
        let photon = |x: f32, axis: u8| Photon {
            pos: [x, 0.5, -0.25],
            norm: [0, 0, 127],
            flags: axis | 4,
            flux: [128, 64, 32, 129],
            primary: 0,
        };
        PhotonMapFile {
            kind: PmapType::Caustic,
            command: "mkpmap -apc c.pm 3 x.oct".into(),
            avg_flux: [0.25, 0.125, 0.5],
            min_pos: [0.0, 0.5, -0.25],
            max_pos: [2.0, 0.5, -0.25],
            cog: [1.0, 0.5, -0.25],
            cog_dist: 0.6666667,
            primaries: vec![],
            photons: vec![photon(1.0, 0), photon(0.0, 1), photon(2.0, 2)],
        }
    }

    #[test]
    fn a_map_reads_back_as_written() {
        let m = sample();
        let bytes = encode_photon_map(&m);
        let back = parse_photon_map(&bytes, "x.pm").unwrap();
        assert_eq!(back, m);
        let text = String::from_utf8_lossy(&bytes[..300]);
        assert!(text.starts_with("#?RADIANCE\nmkpmap -apc c.pm 3 x.oct\nNumPhotons\t= 3\nAvgFlux\t\t= [2.50e-01, 1.25e-01, 5.00e-01]\n"));
        assert!(text.contains("FORMAT=Radiance_Caustic_kdT_Photon_Map\nVERSION=3.1k\n\n3.1k\0"));
    }

    #[test]
    fn every_truncation_is_an_error_naming_the_file() {
        let bytes = encode_photon_map(&sample());
        for n in 0..bytes.len() {
            let e = parse_photon_map(&bytes[..n], "cut.pm").unwrap_err();
            assert!(e.message.contains("cut.pm"), "{n}: {}", e.message);
        }
    }

    #[test]
    fn wrong_formats_and_versions_are_named() {
        let bytes = encode_photon_map(&sample());
        let text = String::from_utf8_lossy(&bytes).replace("Caustic_kdT", "Caustic_OOC");
        let e = parse_photon_map(text.as_bytes(), "o.pm").unwrap_err();
        assert_eq!(e.message, "file o.pm contains an unknown photon map type");
        let e = parse_photon_map(b"#?RADIANCE\nFORMAT=ascii\n\n", "a.pm").unwrap_err();
        assert_eq!(e.message, "photon map file a.pm has unknown format ascii");
        let mut v = bytes.clone();
        let at = v.windows(5).position(|w| w == b"3.1k\0").unwrap();
        v[at + 3] = b'o';
        let e = parse_photon_map(&v, "v.pm").unwrap_err();
        assert!(e.message.contains("v.pm") && e.message.contains("3.1o"), "{}", e.message);
    }

    proptest! {
        #[test]
        fn arbitrary_bytes_never_panic(data in proptest::collection::vec(any::<u8>(), 0..600)) {
            let _ = parse_photon_map(&data, "fuzz.pm");
        }

        #[test]
        fn damaged_maps_never_panic(at in 0usize..400, byte in any::<u8>(), cut in 0usize..500) {
            let mut v = encode_photon_map(&sample());
            let at = at % v.len();
            v[at] = byte;
            v.truncate(cut.max(1));
            let _ = parse_photon_map(&v, "fuzz.pm");
        }
    }
}
