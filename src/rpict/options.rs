//! rpict's command line (`rtrace-rpict-cli.md` §5.1, §5.6): the common
//! rendering options, the view options, rpict's own, and our GNU-style
//! `--threads N`, `--format hdr|exr|png`, `--help`.

use crate::options::args::{atof, atoi, command_line_error, expect, toggle};
use crate::options::colour::parse_colour_option;
use crate::options::scan::{scan_options, OptionScanner, Scanned};
use crate::options::defaults::{bool_line, c_fixed, render_defaults};
use crate::options::render_options::parse_render_option;
use crate::render::RenderOptions;
use crate::view::{apply_view_file, View};
use crate::{Error, Result};

/// The picture file format to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PictureFormat {
    Hdr,
    Exr,
    Png,
}

impl PictureFormat {
    pub fn from_name(name: &str) -> Option<PictureFormat> {
        match name {
            "hdr" | "pic" | "rgbe" => Some(PictureFormat::Hdr),
            "exr" => Some(PictureFormat::Exr),
            "png" => Some(PictureFormat::Png),
            _ => None,
        }
    }

    /// From an output file name's extension (Radiance's own otherwise).
    pub fn from_file_name(path: &str) -> PictureFormat {
        let ext = path.rsplit_once('.').map(|(_, e)| e.to_ascii_lowercase()).unwrap_or_default();
        PictureFormat::from_name(&ext).unwrap_or(PictureFormat::Hdr)
    }
}

/// Every rpict option.
#[derive(Clone, Debug, PartialEq)]
pub struct RpictOptions {
    pub render: RenderOptions,
    pub view: View,
    /// `-x`, `-y`: maximum resolution.
    pub x_resolution: i32,
    pub y_resolution: i32,
    /// `-pa`: pixel aspect (0: keep -x, -y).
    pub pixel_aspect: f64,
    /// `-pj`, `-pm`, `-pd`: pixel jitter, motion blur, aperture.
    pub pixel_jitter: f64,
    pub motion_blur: f64,
    pub aperture: f64,
    /// `-ps`, `-pt`: sample spacing and threshold.
    pub sample_spacing: i32,
    pub threshold: f64,
    /// `-t`: seconds between progress reports.
    pub report_interval: i32,
    pub warnings: bool,
    /// `-e`: diagnostics file.
    pub error_file: Option<String>,
    /// `-S`: sequence start frame.
    pub sequence_start: i32,
    /// `-o`: output file (a printf pattern with `-S`).
    pub output: Option<String>,
    /// `-z`: depth file.
    pub depth_file: Option<String>,
    /// `-r` / `-ro`: recover file.
    pub recover: Option<String>,
    /// `--format`.
    pub format: Option<PictureFormat>,
    /// `--threads N`.
    pub threads: Option<usize>,
    /// `--exposure F`: PNG multiplier (automatic without).
    pub exposure: Option<f64>,
}

impl Default for RpictOptions {
    fn default() -> RpictOptions {
        RpictOptions {
            render: RenderOptions::rpict_defaults(),
            view: View::default(),
            x_resolution: 512,
            y_resolution: 512,
            pixel_aspect: 1.0,
            pixel_jitter: 0.67,
            motion_blur: 0.0,
            aperture: 0.0,
            sample_spacing: 4,
            threshold: 0.05,
            report_interval: 0,
            warnings: true,
            error_file: None,
            sequence_start: 0,
            output: None,
            depth_file: None,
            recover: None,
            format: None,
            threads: None,
            exposure: None,
        }
    }
}

/// A command line ready to run.
#[derive(Clone, Debug, PartialEq)]
pub struct RpictSetup {
    pub options: RpictOptions,
    /// The octree, or `None` for standard input.
    pub octree: Option<String>,
    /// argv[0]'s base name and the arguments before the octree.
    pub command: Vec<String>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Parsed {
    Run(RpictSetup),
    Print(String),
}

pub const USAGE: &str = "\
usage: rpict [options] [octree] > picture.hdr
Radiance rpict options (see rpict(1)); -defaults prints them with their values.
Options of this implementation:
  --threads N           render with N threads (default: all cores)
  --format hdr|exr|png  picture format (default: from the -o name, else hdr)
  --no-gradients        interpolate cached ambient values without their gradients
  --exposure F          PNG: multiply values by F before the sRGB curve
                        (default: the average luminance becomes 0.5)
  --help                print this text
";

impl RpictOptions {
    /// The `-defaults` table (§5.6), reflecting these options.
    pub fn defaults_text(&self) -> String {
        let v = &self.view;
        let f = |x: f64| c_fixed(x, 6);
        let mut s = format!("-vt{}\t\t\t\t# view type {}\n", v.vtype as char, v.type_name());
        s += &format!("-vp {} {} {}\t# view point\n", f(v.vp.x), f(v.vp.y), f(v.vp.z));
        s += &format!("-vd {} {} {}\t# view direction\n", f(v.vdir.x), f(v.vdir.y), f(v.vdir.z));
        s += &format!("-vu {} {} {}\t# view up\n", f(v.vup.x), f(v.vup.y), f(v.vup.z));
        s += &format!("-vh {}\t\t\t# view horizontal size\n", f(v.horiz));
        s += &format!("-vv {}\t\t\t# view vertical size\n", f(v.vert));
        s += &format!("-vo {}\t\t\t# view fore clipping plane\n", f(v.vfore));
        s += &format!("-va {}\t\t\t# view aft clipping plane\n", f(v.vaft));
        s += &format!("-vs {}\t\t\t# view shift\n", f(v.hoff));
        s += &format!("-vl {}\t\t\t# view lift\n", f(v.voff));
        s += &format!("-x  {:<9}\t\t\t# x resolution\n", self.x_resolution);
        s += &format!("-y  {:<9}\t\t\t# y resolution\n", self.y_resolution);
        s += "-pRGB\t\t\t\t# standard RGB color output\n";
        s += &format!("-pa {}\t\t\t# pixel aspect ratio\n", f(self.pixel_aspect));
        s += &format!("-pj {}\t\t\t# pixel jitter\n", f(self.pixel_jitter));
        s += &format!("-pm {}\t\t\t# pixel motion\n", f(self.motion_blur));
        s += &format!("-pd {}\t\t\t# pixel depth-of-field\n", f(self.aperture));
        s += &format!("-ps {:<9}\t\t\t# pixel sample\n", self.sample_spacing);
        s += &format!("-pt {}\t\t\t# pixel threshold\n", f(self.threshold));
        s += &format!("-t  {:<9}\t\t\t# time between reports\n", self.report_interval);
        s += &bool_line("-w", self.warnings, "warning messages on", "warning messages off");
        s += &render_defaults(&self.render);
        s
    }

    /// One rpict-specific option at `words[at]`; returns the value words used.
    fn parse_own(&mut self, words: &[String], at: usize, progname: &str) -> Result<usize> {
        let word = words[at].as_str();
        let b = word.as_bytes();
        let bad = || command_line_error(word);
        let int = |len: usize| -> Result<i32> {
            expect(words, at, len, "i")?;
            Ok(atoi(&words[at + 1]))
        };
        let float = |len: usize| -> Result<f64> {
            expect(words, at, len, "f")?;
            Ok(atof(&words[at + 1]))
        };
        let string = |len: usize| -> Result<String> {
            expect(words, at, len, "s")?;
            Ok(words[at + 1].clone())
        };
        match b.get(1).copied().unwrap_or(0) {
            b'v' if b.get(2) == Some(&b'f') => {
                let file = string(3)?;
                match apply_view_file(&file, &mut self.view, progname) {
                    Err(e) => Err(Error::io(&format!("cannot open view file \"{file}\""), &e)),
                    Ok(0) => Err(Error::user(format!("bad view file \"{file}\""))),
                    Ok(_) => Ok(1),
                }
            }
            b'p' => match b.get(2).copied().unwrap_or(0) {
                b's' => {
                    self.sample_spacing = int(3)?;
                    Ok(1)
                }
                b't' => {
                    self.threshold = float(3)?;
                    Ok(1)
                }
                b'j' => {
                    self.pixel_jitter = float(3)?;
                    Ok(1)
                }
                b'a' => {
                    self.pixel_aspect = float(3)?;
                    Ok(1)
                }
                b'm' => {
                    self.motion_blur = float(3)?;
                    Ok(1)
                }
                b'd' => {
                    self.aperture = float(3)?;
                    Ok(1)
                }
                _ => Err(bad()),
            },
            b'x' => {
                self.x_resolution = int(2)?;
                Ok(1)
            }
            b'y' => {
                self.y_resolution = int(2)?;
                Ok(1)
            }
            b'S' => {
                self.sequence_start = int(2)?;
                Ok(1)
            }
            b'o' => {
                self.output = Some(string(2)?);
                Ok(1)
            }
            b'z' => {
                self.depth_file = Some(string(2)?);
                Ok(1)
            }
            b'r' => {
                if b.get(2) == Some(&b'o') {
                    let f = string(3)?;
                    self.output = Some(f.clone());
                    self.recover = Some(f);
                } else {
                    self.recover = Some(string(2)?);
                }
                Ok(1)
            }
            b't' => {
                self.report_interval = int(2)?;
                Ok(1)
            }
            b'w' => {
                self.warnings = toggle(word, &word[2..], self.warnings)?;
                Ok(0)
            }
            b'e' => {
                self.error_file = Some(string(2)?);
                Ok(1)
            }
            b'P' => Err(Error::unsupported("persistent processes (-P) are not supported")),
            _ => Err(bad()),
        }
    }
}

/// rpict's options in the shared option loop (with argv[0] for view lines).
struct Scanner {
    opts: RpictOptions,
    progname: String,
}

impl OptionScanner for Scanner {
    fn defaults_text(&self) -> String {
        self.opts.defaults_text()
    }

    fn usage(&self) -> &'static str {
        USAGE
    }

    fn set_threads(&mut self, n: usize) {
        self.opts.threads = Some(n);
    }

    fn render(&mut self) -> &mut RenderOptions {
        &mut self.opts.render
    }

    fn option(&mut self, words: &[String], at: usize) -> Result<usize> {
        let opts = &mut self.opts;
        match words[at].as_str() {
            "--exposure" => {
                let e = words.get(at + 1).and_then(|v| v.parse::<f64>().ok()).filter(|e| e.is_finite() && *e > 0.0);
                opts.exposure = Some(e.ok_or_else(|| command_line_error("--exposure"))?);
                return Ok(1);
            }
            "--format" => {
                let f = words.get(at + 1).and_then(|v| PictureFormat::from_name(v));
                opts.format = Some(f.ok_or_else(|| command_line_error("--format"))?);
                return Ok(1);
            }
            _ => {}
        }
        if let Some(n) = parse_render_option(words, at, &mut opts.render)? {
            return Ok(n);
        }
        if let Some(n) = parse_colour_option(words, at)? {
            return Ok(n);
        }
        if let Some(n) = opts.view.parse_option(words, at) {
            return Ok(n);
        }
        opts.parse_own(words, at, &self.progname)
    }
}

/// Parse rpict's arguments (`args[0]` is the program name).
pub fn parse_command_line(mut args: Vec<String>) -> Result<Parsed> {
    let progname = args.first().map(|a| a.rsplit('/').next().unwrap_or(a).to_string()).unwrap_or_else(|| "rpict".into());
    let mut scanner = Scanner { opts: RpictOptions::default(), progname };
    let (at, octree) = match scan_options(&mut args, &mut scanner)? {
        Scanned::Print(text) => return Ok(Parsed::Print(text)),
        Scanned::Run { at, trailing } => (at, trailing),
    };
    let opts = scanner.opts;
    if opts.sequence_start > 0 && octree.is_none() {
        return Err(Error::user("missing octree argument"));
    }
    args.truncate(at);
    Ok(Parsed::Run(RpictSetup { options: opts, octree, command: args }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(line: &str) -> Result<Parsed> {
        parse_command_line(line.split_whitespace().map(str::to_string).collect())
    }

    #[test]
    fn options_and_octree() {
        let Parsed::Run(s) = parse("/bin/rpict -vth -vp 1 2 3 -x 64 -y 32 -ps 1 -pj 0 -ab 1 -i -o a.png a.oct").unwrap() else {
            panic!("expected a run");
        };
        assert_eq!(s.octree.as_deref(), Some("a.oct"));
        assert_eq!(s.command.len(), 19);
        assert_eq!(s.options.view.vtype, b'h');
        assert_eq!((s.options.x_resolution, s.options.y_resolution), (64, 32));
        assert_eq!(s.options.sample_spacing, 1);
        assert!(s.options.render.irradiance);
        assert_eq!(s.options.output.as_deref(), Some("a.png"));
        let Parsed::Run(s) = parse("rpict -x 8").unwrap() else { panic!() };
        assert_eq!(s.octree, None);
    }

    #[test]
    fn errors() {
        let msg = |l: &str| parse(l).unwrap_err().message;
        assert_eq!(msg("rpict -vt a.oct"), "command line error at '-vt'");
        assert_eq!(msg("rpict -vtvv a.oct"), "command line error at '-vtvv'");
        assert_eq!(msg("rpict -vp 1 2 a.oct"), "command line error at '-vp'");
        assert_eq!(msg("rpict -px 1 a.oct"), "command line error at '-px'");
        assert_eq!(msg("rpict a.oct b"), "command line error at 'a.oct'");
        assert_eq!(msg("rpict -S 1"), "missing octree argument");
        assert_eq!(msg("rpict -vf /nonexistent/v.vf a.oct"), "cannot open view file \"/nonexistent/v.vf\": No such file or directory");
    }

    #[test]
    fn defaults_table_reflects_options() {
        let Parsed::Print(t) = parse("rpict -vth -x 100 -ps 2 -defaults").unwrap() else { panic!() };
        assert!(t.starts_with("-vth\t\t\t\t# view type hemispherical\n"));
        assert!(t.contains("-x  100      \t\t\t# x resolution\n"));
        assert!(t.contains("-ps 2        \t\t\t# pixel sample\n"));
        assert!(t.contains("-w+\t\t\t\t# warning messages on\n-i-\t\t\t\t# irradiance calculation off\n"));
    }

    #[test]
    fn formats_from_names() {
        assert_eq!(PictureFormat::from_file_name("a/b.EXR"), PictureFormat::Exr);
        assert_eq!(PictureFormat::from_file_name("x.png"), PictureFormat::Png);
        assert_eq!(PictureFormat::from_file_name("x"), PictureFormat::Hdr);
        assert_eq!(PictureFormat::from_file_name("fr%03d.hdr"), PictureFormat::Hdr);
    }
}
