//! rtrace's command line (`rtrace-rpict-cli.md` §1–§2): Radiance-style
//! options, `-version`, `-defaults`, and our GNU `--threads N`, `--help`.

use crate::options::args::{atoi, command_line_error, expect, toggle};
use crate::options::colour::{only_rgb, parse_colour_option};
use crate::options::defaults::{bool_line, render_defaults};
use crate::options::scan::{scan_options, OptionScanner, Scanned};
use crate::options::render_options::{modifier_list_option, parse_render_option};
use crate::render::options::ModifierList;
use crate::render::RenderOptions;
use crate::{Error, Result};

use super::output::letter_word;

/// Every rtrace option.
#[derive(Clone, Debug, PartialEq)]
pub struct RtraceOptions {
    pub render: RenderOptions,
    /// `-f`: input `a f d`, output `a f d c`.
    pub input_format: u8,
    pub output_format: u8,
    /// `-o`: the letters as given.
    pub output_spec: String,
    /// `-x`, `-y`.
    pub x_resolution: i32,
    pub y_resolution: i32,
    /// `-h`: write the header.
    pub header: bool,
    /// `-I`: irradiance at the input point.
    pub irradiance_at_point: bool,
    /// `-ld`: limit ray length to the input direction's length.
    pub limit_distance: bool,
    /// `-n`: Radiance's process count (accepted; we use threads).
    pub processes: i32,
    /// `-w`: warnings.
    pub warnings: bool,
    /// `-e`: append diagnostics to this file.
    pub error_file: Option<String>,
    /// `-te/-ti/-tE/-tI`.
    pub trace_modifiers: ModifierList,
    /// `--threads N` (default: all cores).
    pub threads: Option<usize>,
}

impl Default for RtraceOptions {
    fn default() -> RtraceOptions {
        RtraceOptions {
            render: RenderOptions::rtrace_defaults(),
            input_format: b'a',
            output_format: b'a',
            output_spec: "v".to_string(),
            x_resolution: 0,
            y_resolution: 0,
            header: true,
            irradiance_at_point: false,
            limit_distance: false,
            processes: 1,
            warnings: true,
            error_file: None,
            trace_modifiers: ModifierList::None,
            threads: None,
        }
    }
}

/// A command line ready to run.
#[derive(Clone, Debug, PartialEq)]
pub struct RtraceSetup {
    pub options: RtraceOptions,
    pub octree: String,
    /// argv[0]'s base name and the (expanded) arguments before the octree,
    /// for the header and the `-e` banner.
    pub command: Vec<String>,
}

/// What a command line asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum Parsed {
    Run(RtraceSetup),
    /// `-version`, `-defaults`, `-help`, `--help`: print this and exit 0.
    Print(String),
}

/// Our usage text for `--help`.
pub const USAGE: &str = "\
usage: rtrace [options] octree < rays
Radiance rtrace options (see rtrace(1)); -defaults prints them with their values.
Options of this implementation:
  --threads N     trace with N threads (default: all cores); output order is kept
  --no-gradients  interpolate cached ambient values without their gradients
                  (same records, placement and radii; Ward & Heckbert's comparison)
  --help          print this text
";

fn format_name(letter: u8) -> &'static str {
    match letter {
        b'a' => "ascii",
        b'f' => "float",
        b'd' => "double",
        _ => "32-bit_rle_rgbe",
    }
}

impl RtraceOptions {
    /// The `-defaults` table (§2.4), reflecting these options.
    pub fn defaults_text(&self) -> String {
        let mut s = bool_line("-w", self.warnings, "warning messages on", "warning messages off");
        if self.irradiance_at_point {
            s += "-I+\t\t\t\t# immediate irradiance on\n";
        }
        s += &format!("-n {:<2}\t\t\t\t# number of rendering processes\n", self.processes);
        let xname = if self.x_resolution != 0 && self.y_resolution != 0 { "x resolution" } else { "flush interval" };
        s += &format!("-x {:<9}\t\t\t# {xname}\n", self.x_resolution);
        s += &format!("-y {:<9}\t\t\t# y resolution\n", self.y_resolution);
        s += &bool_line("-ld", self.limit_distance, "limit distance on", "limit distance off");
        s += if self.header { "-h+\t\t\t\t# output header\n" } else { "-h-\t\t\t\t# no header\n" };
        s += &format!(
            "-f{}{}\t\t\t\t# format input/output = {}/{}\n",
            self.input_format as char,
            self.output_format as char,
            format_name(self.input_format),
            format_name(self.output_format)
        );
        s += &format!("-o{:<9}\t\t\t# output", self.output_spec);
        for word in self.output_spec.chars().filter_map(letter_word) {
            s.push(' ');
            s += word;
        }
        s.push('\n');
        s += "-pRGB\t\t\t\t# standard RGB color output\n";
        s += &render_defaults(&self.render);
        s
    }

    /// One rtrace-specific option at `words[at]`; returns the value words used.
    fn parse_own(&mut self, words: &[String], at: usize) -> Result<usize> {
        let word = words[at].as_str();
        let b = word.as_bytes();
        let bad = || command_line_error(word);
        let int = |len: usize| -> Result<i32> {
            expect(words, at, len, "i")?;
            Ok(atoi(&words[at + 1]))
        };
        match b.get(1).copied().unwrap_or(0) {
            b'n' => {
                self.processes = int(2)?;
                if self.processes <= 0 {
                    return Err(Error::user("bad number of processes"));
                }
                Ok(1)
            }
            b'x' => {
                self.x_resolution = int(2)?;
                Ok(1)
            }
            b'y' => {
                self.y_resolution = int(2)?;
                Ok(1)
            }
            b'w' => {
                self.warnings = toggle(word, &word[2..], self.warnings)?;
                Ok(0)
            }
            b'h' => {
                self.header = toggle(word, &word[2..], self.header)?;
                Ok(0)
            }
            b'I' => {
                self.irradiance_at_point = toggle(word, &word[2..], self.irradiance_at_point)?;
                Ok(0)
            }
            b'l' if b.get(2) == Some(&b'd') => {
                self.limit_distance = toggle(word, &word[3..], self.limit_distance)?;
                Ok(0)
            }
            b'e' => {
                expect(words, at, 2, "s")?;
                self.error_file = Some(words[at + 1].clone());
                Ok(1)
            }
            b'f' => {
                let input = match b.get(2) {
                    Some(&c @ (b'a' | b'f' | b'd')) => c,
                    None => return Err(Error::unsupported("function files (-f) are not supported")),
                    Some(_) => return Err(bad()),
                };
                self.output_format = match b.get(3) {
                    None => input,
                    Some(&c @ (b'a' | b'f' | b'd' | b'c')) if b.len() == 4 => c,
                    Some(_) => return Err(bad()),
                };
                self.input_format = input;
                Ok(0)
            }
            b'o' => {
                self.output_spec = word[2..].to_string();
                Ok(0)
            }
            b't' => {
                let kind = b.get(2).copied().unwrap_or(0);
                if !matches!(kind, b'i' | b'I' | b'e' | b'E') {
                    return Err(bad());
                }
                modifier_list_option(words, at, "trace", &mut self.trace_modifiers)?;
                Ok(1)
            }
            b'p' if matches!(b.get(2), Some(b'Y' | b'S' | b'M')) => Err(only_rgb()),
            b'P' => Err(Error::unsupported("persistent processes (-P) are not supported")),
            _ => Err(bad()),
        }
    }
}

impl OptionScanner for RtraceOptions {
    fn defaults_text(&self) -> String {
        RtraceOptions::defaults_text(self)
    }

    fn usage(&self) -> &'static str {
        USAGE
    }

    fn set_threads(&mut self, n: usize) {
        self.threads = Some(n);
    }

    fn render(&mut self) -> &mut RenderOptions {
        &mut self.render
    }

    fn option(&mut self, words: &[String], at: usize) -> Result<usize> {
        if let Some(n) = parse_render_option(words, at, &mut self.render)? {
            return Ok(n);
        }
        if let Some(n) = parse_colour_option(words, at)? {
            return Ok(n);
        }
        self.parse_own(words, at)
    }
}

/// Parse rtrace's arguments (`args[0]` is the program name).
pub fn parse_command_line(mut args: Vec<String>) -> Result<Parsed> {
    let mut opts = RtraceOptions::default();
    let (at, octree) = match scan_options(&mut args, &mut opts)? {
        Scanned::Print(text) => return Ok(Parsed::Print(text)),
        Scanned::Run { at, trailing } => (at, trailing),
    };
    let Some(octree) = octree else {
        return Err(Error::user("missing octree argument"));
    };
    args.truncate(at);
    Ok(Parsed::Run(RtraceSetup { options: opts, octree, command: args }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(line: &str) -> Result<Parsed> {
        parse_command_line(line.split_whitespace().map(str::to_string).collect())
    }

    #[test]
    fn runs_with_octree_and_command() {
        let Parsed::Run(s) = parse("/usr/bin/rtrace -ab 2 -I+ -x 3 -faf -ovL --threads 2 scene.oct").unwrap() else {
            panic!("expected a run");
        };
        assert_eq!(s.octree, "scene.oct");
        assert_eq!(s.command[0], "rtrace");
        assert_eq!(s.command.len(), 10);
        assert_eq!(s.options.render.ambient_bounces, 2);
        assert!(s.options.irradiance_at_point);
        assert_eq!((s.options.input_format, s.options.output_format), (b'a', b'f'));
        assert_eq!(s.options.output_spec, "vL");
        assert_eq!(s.options.threads, Some(2));
    }

    #[test]
    fn errors() {
        let msg = |l: &str| parse(l).unwrap_err().message;
        assert_eq!(msg("rtrace"), "missing octree argument");
        assert_eq!(msg("rtrace a.oct b"), "command line error at 'a.oct'");
        assert_eq!(msg("rtrace -fab a.oct"), "command line error at '-fab'");
        assert_eq!(msg("rtrace -n 0 a.oct"), "bad number of processes");
        assert_eq!(msg("rtrace --threads 0 a.oct"), "command line error at '--threads'");
        assert_eq!(msg("rtrace -- a.oct"), "command line error at '--'");
        assert!(msg("rtrace -pXYZ a.oct").starts_with("only -pRGB"));
    }

    #[test]
    fn defaults_reflect_options_seen_so_far() {
        let Parsed::Print(text) = parse("rtrace -x 3 -y 4 -defaults -ab 9").unwrap() else {
            panic!("expected text");
        };
        assert!(text.contains("-x 3        \t\t\t# x resolution\n"));
        assert!(text.contains("-ab 0 "));
    }
}
