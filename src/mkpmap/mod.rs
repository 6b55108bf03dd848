//! mkpmap: make photon maps for an octree (Radiance 6's mkpmap.c command
//! line): `-apg`, `-apc`, `-app`, `-apd` maps, with `-apD`, `-apM`, `-apm`/
//! `-lr`, `-apr`, `-apP`, `-ae/-ai/-aE/-aI`, `-bv`, `-dp`, `-ds`, `-fo`,
//! `-ld`, `-n`, `-t`, `-v`, photon ports `-apo`/`-apO`, regions of
//! interest `-api`/`-apI`, antimatter sensors `-aps`/`-apS`; the rest fails
//! loudly naming itself (volume and contribution maps, participating media,
//! a diagnostics file).

use crate::options::args::{atof, atoi, command_line_error, values_ok};
use crate::options::expand::expand_at;
use crate::pmap::distribute::{distribute, MapRequest, PortSpec, Settings};
use crate::pmap::file::encode_photon_map;
use crate::pmap::PmapType;
use crate::render::options::ModifierList;
use crate::render::RenderOptions;
use crate::{Error, Result};

/// Radiance's process limit for `-n` (`PMAP_MAXPROC`, kd-tree build).
const MAX_PROC: usize = 32;

/// A parsed command line.
#[derive(Clone, Debug)]
pub struct Command {
    pub maps: Vec<MapRequest>,
    pub settings: Settings,
    pub clobber: bool,
    pub octree: String,
    pub ambient: ModifierList,
    /// `-apo`/`-apO`: port modifier names and their orientation flags.
    pub ports: Vec<(String, u8)>,
    /// `-aps`/`-apS`: antimatter sensor modifier names.
    pub sensors: Vec<String>,
}

/// `parseMultiplier`: a count with an optional k/M/G suffix (one-character
/// words are refused, as Radiance's are).
fn multiplier(word: &str) -> Result<u64> {
    if word.len() <= 1 {
        return Ok(0);
    }
    let last = word.chars().last().unwrap_or('0');
    let (num, mult) = if last.is_ascii_digit() {
        (word, 1.0)
    } else {
        let m = match last.to_ascii_uppercase() {
            'G' => 1e9,
            'M' => 1e6,
            'K' => 1e3,
            _ => return Err(Error::user("unknown multiplier")),
        };
        (&word[..word.len() - 1], m)
    };
    let (v, _) = crate::io::cformat::c_strtod(num.as_bytes());
    Ok((mult * v).max(0.0) as u64)
}

/// The `-defaults` text (mkpmap's printdefaults).
pub fn defaults() -> String {
    let s = Settings::default();
    let mut t = String::new();
    t += "-ae  mod\t\t\t\t# exclude modifier\n-aE  file\t\t\t\t# exclude modifiers from file\n";
    t += "-ai  mod\t\t\t\t# include modifier\n-aI  file\t\t\t\t# include modifiers from file\n";
    t += "-api xmin ymin zmin xmax ymax zmax\t# rectangular region of interest\n";
    t += "-apI xpos ypos zpos radius\t\t# spherical region of interest\n";
    t += "-apg file nPhotons\t\t\t# global photon map\n-apc file nPhotons\t\t\t# caustic photon map\n";
    t += "-apd file nPhotons\t\t\t# direct photon map\n-app file nPhotons bwidth\t\t# precomputed global photon map\n";
    t += "-apv file nPhotons\t\t\t# volume photon map\n-apC file nPhotons\t\t\t# contribution photon map\n";
    t += &format!("-apD {:.6}\t\t\t\t# predistribution factor\n", s.pre_distrib);
    t += &format!("-apM {}\t\t\t\t\t# max predistrib passes\n", s.max_pre_passes);
    t += &format!("-apm {}\t\t\t\t# limit photon bounces\n", s.max_bounce);
    t += "-apo+ mod\t\t\t\t# photon port modifier\n-apO+ file\t\t\t\t# photon ports from file\n";
    t += &format!("-apP {:.6}\t\t\t\t# precomputation factor\n", s.final_gather);
    t += &format!("-apr {}\t\t\t\t\t# random seed\n", s.seed);
    t += "-aps mod\t\t\t\t# antimatter sensor modifier\n-apS file\t\t\t\t# antimatter sensors from file\n";
    t += "-bv+\t\t\t\t\t# back face visibility on\n";
    t += &format!("-dp  {:.1}\t\t\t\t# PDF samples / sr\n", s.pdf_samples);
    t += &format!("-ds  {:.6}\t\t\t\t# source partition size ratio\n", s.srcsizerat);
    t += "-e   (null)\t\t\t\t# diagnostics output file\n";
    t += "-fo-\t\t\t\t\t# do not overwrite\n";
    t += &format!("-ld {:.1}\t\t\t\t\t# limit photon distance\n", s.max_dist);
    t += &format!("-lr {}\t\t\t\t# limit photon bounces\n", s.max_bounce);
    t += "-ma  0.00 0.00 0.00\t\t\t# scattering albedo\n";
    t += "-me  0.00e+00 0.00e+00 0.00e+00\t\t# extinction coefficient\n";
    t += "-mg  0.00\t\t\t\t# scattering eccentricity\n";
    t += "-n   1\t\t\t\t\t# number of parallel processes\n";
    t += "-t   0        \t\t\t\t# time between reports\n";
    t += "-v-\t\t\t\t\t# terse console output\n";
    t
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            seed: 0,
            threads: 1,
            pre_distrib: 0.25,
            max_pre_passes: 4,
            max_bounce: 5000,
            max_dist: 0.0,
            pdf_samples: 1000.0,
            srcsizerat: 0.01,
            final_gather: 0.25,
            backface_visible: true,
            regions: Vec::new(),
            sensors: Vec::new(),
        }
    }
}

/// What the command line asks for: a run, or text to print and stop.
pub enum Parsed {
    Run(Command),
    Print(String),
}

/// Parse mkpmap's command line (`args[0]` is the program).
pub fn parse(args: &[String]) -> Result<Parsed> {
    let mut words: Vec<String> = args.to_vec();
    let mut s = Settings::default();
    let mut maps: Vec<MapRequest> = Vec::new();
    let mut clobber = false;
    let mut ambient = ModifierList::None;
    let mut ports = Vec::new();
    let mut sensors: Vec<String> = Vec::new();
    let mut i = 1;
    while i < words.len() {
        expand_at(&mut words, i)?;
        if i >= words.len() {
            break;
        }
        let w = words[i].clone();
        if w == "-version" {
            return Ok(Parsed::Print(format!("{}\n", crate::VERSION)));
        }
        if w == "-defaults" || w == "-help" {
            return Ok(Parsed::Print(defaults()));
        }
        if i == words.len() - 1 {
            return finish(maps, s, clobber, w, ambient, ports, sensors);
        }
        let b = w.as_bytes();
        let bad = || command_line_error(&w);
        let check = |len: usize, types: &str| -> Result<()> {
            if w.len() != len || !values_ok(&words, i, types) { Err(command_line_error(&w)) } else { Ok(()) }
        };
        let unsupported = |what: &str| Err(Error::unsupported(format!("mkpmap {w}: {what} are not built yet")));
        let flag = |cur: bool, at: usize| -> Result<bool> {
            match b.get(at) {
                None => Ok(!cur),
                Some(b'+' | b'1') if b.len() == at + 1 => Ok(true),
                Some(b'-' | b'0') if b.len() == at + 1 => Ok(false),
                _ => Err(command_line_error(&w)),
            }
        };
        if b.len() < 2 || b[0] != b'-' {
            return Err(bad());
        }
        match (b[1], b.get(2).copied(), b.get(3).copied()) {
            (b'a', Some(c @ (b'i' | b'I' | b'e' | b'E')), _) => {
                crate::options::render_options::modifier_list_option(&words, i, "ambient", &mut ambient)?;
                let _ = c;
                i += 1;
            }
            (b'a', Some(b'p'), Some(t @ (b'g' | b'c' | b'd' | b'p' | b'v' | b'C'))) => {
                let kind = match t {
                    b'g' => PmapType::Global,
                    b'c' => PmapType::Caustic,
                    b'd' => PmapType::Direct,
                    b'p' => PmapType::PreComp,
                    b'v' => PmapType::Volume,
                    _ => PmapType::Contrib,
                };
                check(4, if kind == PmapType::PreComp { "ssi" } else { "ss" })?;
                // Radiance names the word it stopped at.
                let target = multiplier(&words[i + 2])?;
                if target == 0 {
                    return Err(command_line_error(&words[i + 2]));
                }
                let mut gather = 0;
                if kind == PmapType::PreComp {
                    gather = atoi(&words[i + 3]);
                    if gather == 0 {
                        return Err(command_line_error(&words[i + 3]));
                    }
                }
                match kind {
                    PmapType::Volume => return unsupported("volume photon maps (participating media)"),
                    PmapType::Contrib => return unsupported("contribution photon maps (mkpmap's -apC)"),
                    _ => {}
                }
                let req = MapRequest { kind, file: words[i + 1].clone(), target, gather: gather.max(0) as usize };
                maps.retain(|m| m.kind != kind);
                maps.push(req);
                i += if kind == PmapType::PreComp { 3 } else { 2 };
            }
            (b'a', Some(b'p'), Some(b'D')) => {
                check(4, "f")?;
                s.pre_distrib = atof(&words[i + 1]);
                if s.pre_distrib <= 0.0 {
                    return Err(Error::user("predistrib factor must be > 0"));
                }
                i += 1;
            }
            (b'a', Some(b'p'), Some(b'M')) => {
                check(4, "i")?;
                let v = atoi(&words[i + 1]);
                if v <= 0 {
                    return Err(Error::user("max predistrib passes must be > 0"));
                }
                s.max_pre_passes = v as u32;
                i += 1;
            }
            (b'a', Some(b'p'), Some(b'm')) | (b'l', Some(b'r'), None) => {
                check(if b[1] == b'a' { 4 } else { 3 }, "i")?;
                let v = atoi(&words[i + 1]);
                if v <= 0 {
                    return Err(Error::user("max photon bounces must be > 0"));
                }
                s.max_bounce = v;
                i += 1;
            }
            (b'a', Some(b'p'), Some(b'P')) => {
                check(4, "f")?;
                s.final_gather = atof(&words[i + 1]);
                if s.final_gather <= 0.0 || s.final_gather > 1.0 {
                    return Err(Error::user("global photon precomputation ratio must be in range ]0, 1]"));
                }
                i += 1;
            }
            (b'a', Some(b'p'), Some(b'r')) => {
                check(4, "i")?;
                s.seed = atoi(&words[i + 1]) as u16;
                i += 1;
            }
            (b'a', Some(b'p'), Some(o @ (b'o' | b'O'))) => {
                // -apo[+|-|0] mod: forward (the default), backward or both.
                check(if b.len() > 4 { 5 } else { 4 }, "s")?;
                let flags = match b.get(4) {
                    None | Some(b'+') => 1,
                    Some(b'-') => 2,
                    Some(b'0') => 3,
                    _ => return Err(bad()),
                };
                if o == b'O' {
                    let file = &words[i + 1];
                    let names = crate::options::expand::word_file(file)
                        .ok_or_else(|| Error::system(format!("cannot open photon port file {file}")))?;
                    ports.extend(names.into_iter().map(|n| (n, flags)));
                } else {
                    ports.push((words[i + 1].clone(), flags));
                }
                i += 1;
            }
            (b'a', Some(b'p'), Some(c @ (b's' | b'S'))) => {
                check(4, "s")?;
                if c == b'S' {
                    let file = &words[i + 1];
                    let names = crate::options::expand::word_file(file)
                        .ok_or_else(|| Error::system(format!("cannot open antimatter sensor file {file}")))?;
                    sensors.extend(names);
                } else {
                    sensors.push(words[i + 1].clone());
                }
                i += 1;
            }
            (b'a', Some(b'p'), Some(r @ (b'i' | b'I'))) => {
                // -api xmin ymin zmin xmax ymax zmax, -apI x y z radius.
                let sphere = r == b'I';
                check(4, if sphere { "ffff" } else { "ffffff" })?;
                let v: Vec<f64> = (1..=if sphere { 4 } else { 6 }).map(|k| atof(&words[i + k])).collect();
                let pos = crate::Vec3::new(v[0], v[1], v[2]);
                if sphere {
                    let radius2 = v[3] * v[3];
                    if radius2 <= crate::FTINY {
                        return Err(Error::user("region of interest has invalid radius"));
                    }
                    s.regions.push(crate::pmap::scatter::Region::Sphere { center: pos, radius2 });
                } else {
                    let max = crate::Vec3::new(v[3], v[4], v[5]);
                    let center = (pos + max) * 0.5;
                    let half = (max - center).abs();
                    if half.min_element() <= crate::FTINY {
                        return Err(Error::user("region of interest has invalid size"));
                    }
                    s.regions.push(crate::pmap::scatter::Region::Box { center, half });
                }
                i += v.len();
            }
            (b'b', Some(b'v'), _) => {
                s.backface_visible = flag(s.backface_visible, 3)?;
            }
            (b'd', Some(b'p'), None) => {
                check(3, "f")?;
                s.pdf_samples = atof(&words[i + 1]);
                i += 1;
            }
            (b'd', Some(b's'), None) => {
                check(3, "f")?;
                s.srcsizerat = atof(&words[i + 1]);
                if s.srcsizerat <= 0.0 {
                    return unsupported("source partition ratios of 0 or less");
                }
                i += 1;
            }
            (b'e', None, _) => return unsupported("diagnostics files"),
            (b'f', Some(b'o'), _) => clobber = flag(clobber, 3)?,
            (b'l', Some(b'd'), None) => {
                check(3, "f")?;
                s.max_dist = atof(&words[i + 1]);
                if s.max_dist <= 0.0 {
                    return Err(Error::user("max photon distance must be > 0"));
                }
                i += 1;
            }
            (b'm', Some(b'e' | b'a'), None) => {
                check(3, "fff")?;
                if (1..=3).any(|k| atof(&words[i + k]) != 0.0) {
                    return unsupported("participating media (-me/-ma)");
                }
                i += 3;
            }
            (b'm', Some(b'g'), None) => {
                check(3, "f")?;
                i += 1;
            }
            (b'n', None, _) => {
                check(2, "i")?;
                let n = atoi(&words[i + 1]).max(1) as usize;
                s.threads = if n > MAX_PROC {
                    crate::error::warning(format!("too many parallel processes, clamping to {MAX_PROC}\n"));
                    MAX_PROC
                } else {
                    n
                };
                i += 1;
            }
            (b't', None, _) => {
                check(2, "i")?;
                i += 1;
            }
            (b'v', _, _) => {
                flag(false, 2)?;
            }
            _ => return Err(bad()),
        }
        i += 1;
    }
    Err(Error::user("missing octree argument"))
}

fn finish(
    maps: Vec<MapRequest>,
    settings: Settings,
    clobber: bool,
    octree: String,
    ambient: ModifierList,
    ports: Vec<(String, u8)>,
    sensors: Vec<String>,
) -> Result<Parsed> {
    // Radiance keeps one map of each type, in type order.
    let mut maps = maps;
    maps.sort_by_key(|m| m.kind);
    Ok(Parsed::Run(Command { maps, settings, clobber, octree, ambient, ports, sensors }))
}

/// The antimatter modifiers `-aps` names (`getPhotonSensors`).
fn find_sensors(rs: &crate::render::scene::RenderScene, names: &[String]) -> Result<Vec<usize>> {
    if names.is_empty() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for (i, o) in rs.scene.objects.iter().enumerate() {
        if names.iter().any(|n| *n == *o.name) {
            if o.otype != crate::scene::ObjType::Antimatter {
                return Err(Error::user(format!("photon sensor modifier {} is not antimatter", o.name)));
            }
            out.push(i);
        }
    }
    if out.is_empty() {
        return Err(Error::user("no photon sensors found"));
    }
    Ok(out)
}

/// The surfaces whose material is a port modifier (`getPhotonPorts`):
/// surfaces with a material that does not emit.
fn find_ports(rs: &crate::render::scene::RenderScene, names: &[(String, u8)]) -> Result<Vec<PortSpec>> {
    if names.is_empty() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for (i, o) in rs.scene.objects.iter().enumerate() {
        if o.otype.class() != crate::scene::Class::Surface {
            continue;
        }
        let Some(m) = rs.surface_material(i) else { continue };
        let mat = &rs.scene.objects[m];
        if mat.otype.is_emitter() {
            continue;
        }
        if let Some((_, flags)) = names.iter().find(|(n, _)| **n == *mat.name) {
            out.push(PortSpec { obj: i, flags: *flags });
        }
    }
    if out.is_empty() {
        return Err(Error::user("no valid photon ports found"));
    }
    Ok(out)
}

/// Run mkpmap with `args` (argv, program first).
pub fn run(args: &[String]) -> Result<Option<String>> {
    let cmd = match parse(args)? {
        Parsed::Print(t) => return Ok(Some(t)),
        Parsed::Run(c) => c,
    };
    if cmd.maps.is_empty() {
        return Err(Error::user("no photon maps specified"));
    }
    for m in &cmd.maps {
        if !cmd.clobber && std::path::Path::new(&m.file).exists() {
            return Err(Error::user(format!("photon map file {} exists, not overwritten", m.file)));
        }
    }
    let oct = crate::io::octree::read_octree_scene(&cmd.octree)?;
    let cube = (oct.cube.origin, oct.cube.size);
    let options = RenderOptions {
        backface_visible: cmd.settings.backface_visible,
        ambient_modifiers: cmd.ambient.clone(),
        photon_tracing: true,
        ..RenderOptions::rtrace_defaults()
    };
    let rs = crate::render::scene::RenderScene::new(oct.scene, options, oct.header, cube)?;
    let command = crate::io::header::command_line(args);
    let ports = find_ports(&rs, &cmd.ports)?;
    let mut settings = cmd.settings.clone();
    settings.sensors = find_sensors(&rs, &cmd.sensors)?;
    let maps = distribute(&rs, &cmd.maps, &settings, &ports, &command)?;
    for (req, map) in cmd.maps.iter().zip(&maps) {
        std::fs::write(&req.file, encode_photon_map(map))
            .map_err(|e| Error::io(&format!("can't open photon map file {}", req.file), &e))?;
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &str) -> Vec<String> {
        s.split(' ').map(String::from).collect()
    }

    proptest::proptest! {
        #[test]
        fn arbitrary_command_lines_never_panic(words in proptest::collection::vec(
            proptest::prop_oneof![
                proptest::string::string_regex("-ap[gcdpvCDMmProOsSiI]?[+0-]?").unwrap(),
                proptest::string::string_regex("-(bv|dp|ds|fo|ld|lr|me|ma|mg|n|t|v|e)[+-]?").unwrap(),
                proptest::string::string_regex("[0-9.kKMGx-]{0,6}").unwrap(),
                proptest::string::string_regex("[a-z.]{0,5}").unwrap(),
            ],
            0..12,
        )) {
            let mut argv = vec!["mkpmap".to_string()];
            argv.extend(words);
            let _ = parse(&argv);
        }
    }

    #[test]
    fn counts_take_radiances_multipliers() {
        assert_eq!(multiplier("20k").unwrap(), 20000);
        assert_eq!(multiplier("1.5M").unwrap(), 1500000);
        assert_eq!(multiplier("100").unwrap(), 100);
        assert_eq!(multiplier("5").unwrap(), 0); // one character: refused
        assert!(multiplier("10x").is_err());
    }

    #[test]
    fn the_command_line_is_read_as_mkpmaps() {
        let Parsed::Run(c) = parse(&words("mkpmap -apg g.pm 10k -app p.pm 2k 50 -apc c.pm 1000 -apr 7 -n 2 x.oct")).unwrap() else {
            panic!()
        };
        assert_eq!(c.octree, "x.oct");
        let kinds: Vec<PmapType> = c.maps.iter().map(|m| m.kind).collect();
        assert_eq!(kinds, [PmapType::Global, PmapType::PreComp, PmapType::Caustic]);
        assert_eq!(c.maps[1].gather, 50);
        assert_eq!((c.settings.seed, c.settings.threads), (7, 2));
        for (line, want) in [
            ("mkpmap -apg g.pm 5 x.oct", "command line error at '5'"),
            ("mkpmap -apv v.pm 100 x.oct", "mkpmap -apv: volume photon maps (participating media) are not built yet"),
            ("mkpmap -apo- port -apOx f x.oct", "command line error at '-apOx'"),
            ("mkpmap -apg g.pm 100", "missing octree argument"),
            ("mkpmap -apD 0 x.oct", "predistrib factor must be > 0"),
            ("mkpmap -api 0 0 0 1 1 0 x.oct", "region of interest has invalid size"),
            ("mkpmap -apI 0 0 0 0 x.oct", "region of interest has invalid radius"),
        ] {
            let e = parse(&words(line)).err().unwrap();
            assert_eq!(e.message, want, "{line}");
        }
    }
}
