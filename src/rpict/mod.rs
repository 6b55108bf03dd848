//! rpict: render a picture of an octree from a view (`rtrace-rpict-cli.md`
//! §5, §6). Rendering is the [`RayTracer`] the caller opens; this module
//! makes each pixel's ray exactly as Radiance does, samples adaptively,
//! and writes Radiance pictures (or EXR, PNG), depth files and progress.

pub mod image_polygon;
pub mod options;
pub mod output;
pub mod progress;
pub mod sample;
pub mod source_draw;

use std::io::{self, Write};
use std::time::SystemTime;

use crate::error::warning;
use crate::io::picture::Resolution;
use crate::render::{RayTracer, Request};
use crate::rtrace::header::{capture_dates, command_line};
use crate::rtrace::Opened;
use crate::view::{fit_resolution, View};
use crate::{Error, Result, Vec3, FTINY};

pub use options::{parse_command_line, Parsed, PictureFormat, RpictOptions, RpictSetup};
use output::FrameWriter;
use progress::{Progress, Rows};
use sample::{BandOverlay, Sample, Sampler, Scanline, MAX_DIVISIONS};
use source_draw::SourceDrawing;

/// Radiance's standard primaries, as `PRIMARIES=` prints them.
pub const STANDARD_PRIMARIES: &str = "PRIMARIES= 0.6400 0.3300 0.2900 0.6000 0.1500 0.0600 0.3333 0.3333";

/// A frame to render: the view, the fitted size and pixel aspect.
#[derive(Clone, Debug)]
pub struct Frame {
    pub view: View,
    pub width: i32,
    pub height: i32,
    pub pixel_aspect: f64,
    /// `-S` frame number (0 outside sequences).
    pub number: i32,
}

impl Frame {
    /// Fit -x, -y, -pa to a set-up view (Radiance's normaspect).
    pub fn fit(view: View, o: &RpictOptions, number: i32) -> Frame {
        let (mut x, mut y, mut pa) = (o.x_resolution, o.y_resolution, o.pixel_aspect);
        fit_resolution(view.aspect(), &mut pa, &mut x, &mut y);
        Frame { view, width: x, height: y, pixel_aspect: pa, number }
    }

    /// Header lines from `FRAME=` (or `VIEW=`) to `FORMAT=`, each with LF,
    /// then the empty line.
    pub fn header_tail(&self, now: SystemTime) -> String {
        let mut s = String::new();
        if self.number > 0 {
            s += &format!("FRAME={}\n", self.number);
        }
        s += &format!("VIEW={}\n", self.view.format());
        let pa = self.pixel_aspect;
        if !(0.995..=1.005).contains(&pa) {
            s += &format!("PIXASPECT={}\n", crate::options::defaults::c_fixed(pa, 6));
        }
        for line in capture_dates(now) {
            s += &line;
            s.push('\n');
        }
        s += STANDARD_PRIMARIES;
        s += "\nFORMAT=32-bit_rle_rgbe\n\n";
        s
    }
}

/// The header's first lines: the octree's (minus FORMAT), the command
/// line, `SOFTWARE=`.
pub fn header_head(octree_lines: &[String], command: &[String]) -> String {
    let mut s = String::new();
    for line in octree_lines.iter().filter(|l| !l.starts_with("FORMAT=")) {
        s += line;
        s.push('\n');
    }
    s += &command_line(command);
    s.push('\n');
    s += &format!("SOFTWARE= {}\n", crate::VERSION);
    s
}

/// A uniform number in [0, 1) for a pixel, frame and purpose.
fn hash_uniform(x: i32, y: i32, frame: i32, salt: u64) -> f64 {
    let mut z = (x as u32 as u64) ^ ((y as u32 as u64) << 32);
    z = z.wrapping_add((frame as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)).wrapping_add(salt << 1);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The value of one pixel: its ray (jittered within the pixel by `-pj`,
/// its origin over the lens by `-pd`), traced; black with depth 0 where
/// the view has no ray.
pub struct PixelRays<'a> {
    pub tracer: &'a dyn RayTracer,
    pub frame: &'a Frame,
    pub jitter: f64,
    /// `-pd`: the aperture diameter (0: a pinhole).
    pub aperture: f64,
    pub request: Request,
    /// The fatal error a pixel's ray met (an undefined name in a pattern,
    /// say), of the highest scanline y that met one: the picture stops
    /// before the band with that scanline, as rpict stops there.
    pub fatal: std::sync::Mutex<Option<(i32, Error)>>,
}

impl PixelRays<'_> {
    /// The fatal error met at scanline `lowest` or above, if any (taken:
    /// reported once).
    pub fn fatal_at_or_above(&self, lowest: i32) -> Option<Error> {
        let mut fatal = self.fatal.lock().unwrap_or_else(|e| e.into_inner());
        if fatal.as_ref().is_some_and(|(y, _)| *y >= lowest) {
            return fatal.take().map(|(_, e)| e);
        }
        None
    }

    /// The primary ray through pixel (x, y), y from the bottom (rpict's
    /// pixvalue: viewray, then jitteraperture).
    pub fn ray(&self, x: i32, y: i32) -> Option<crate::view::ViewRay> {
        let f = self.frame;
        let u = |salt| hash_uniform(x, y, f.number, salt);
        let j = |salt| 0.5 + self.jitter * (0.5 - u(salt));
        let (jx, jy) = if self.jitter != 0.0 { (j(1), j(2)) } else { (0.5, 0.5) };
        let hpos = (x as f64 + jx) / f.width as f64;
        let vpos = (y as f64 + jy) / f.height as f64;
        let ray = f.view.ray(hpos, vpos).filter(|r| r.rmax >= -FTINY)?;
        if self.aperture <= FTINY {
            return Some(ray);
        }
        f.view.through_aperture(ray, self.aperture, [u(3), u(4), u(5)])
    }
}

impl sample::PixelSource for PixelRays<'_> {
    fn sample(&self, x: i32, y: i32) -> Sample {
        let Some(r) = self.ray(x, y) else { return ([0.0; 3], 0.0) };
        let limited = r.rmax > FTINY;
        let dir: Vec3 = if limited { r.dir * r.rmax } else { r.dir };
        let request = Request { limit_distance: limited, ..self.request };
        let seed = (self.frame.number as u64) << 42 | (y as u64) * self.frame.width as u64 + x as u64;
        match self.tracer.trace_value(r.org, dir, &request, seed) {
            Ok((c, length)) => ([c.x as f32, c.y as f32, c.z as f32], length as f32),
            Err(e) => {
                let mut fatal = self.fatal.lock().unwrap_or_else(|e| e.into_inner());
                if fatal.as_ref().is_none_or(|(fy, _)| y > *fy) {
                    *fatal = Some((y, e));
                }
                ([0.0; 3], 0.0)
            }
        }
    }
}

/// Expand a `-o`/`-z` pattern for frame `n` (`%d`, `%0Nd`, `%%`).
pub fn frame_name(pattern: &str, n: i32) -> String {
    let mut out = String::new();
    let mut chars = pattern.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '%' {
            out.push(c);
            continue;
        }
        let mut spec = String::new();
        while let Some(&d) = chars.peek() {
            if d.is_ascii_digit() {
                spec.push(d);
                chars.next();
            } else {
                break;
            }
        }
        match chars.next() {
            Some('d') => {
                let width: usize = spec.trim_start_matches('0').parse().unwrap_or(0);
                if spec.starts_with('0') {
                    out += &format!("{n:0width$}");
                } else {
                    out += &format!("{n:width$}");
                }
            }
            Some('%') => out.push('%'),
            Some(other) => {
                out.push('%');
                out += &spec;
                out.push(other);
            }
            None => out.push('%'),
        }
    }
    out
}

/// Run rpict with standard output as the default picture destination.
pub fn run(args: Vec<String>, open: impl FnOnce(&RpictSetup) -> Result<Opened>) -> Result<()> {
    let setup = match parse_command_line(args)? {
        Parsed::Print(text) => {
            let mut out = io::stdout().lock();
            return out.write_all(text.as_bytes()).map_err(|e| Error::io("write error", &e));
        }
        Parsed::Run(setup) => setup,
    };
    let o = &setup.options;
    crate::error::set_warnings(o.warnings);
    let mut view = o.view.clone();
    view.setup().map_err(Error::user)?;
    if o.recover.is_some() && o.sequence_start > 0 {
        return Err(Error::unsupported("recovering sequences (-S with -r) is not supported"));
    }
    if let Some(file) = &o.error_file {
        crate::rtrace::redirect_stderr_to(file, &setup.command)?;
    }
    let mut psample = o.sample_spacing;
    if psample < 1 {
        psample = 1;
    } else if psample > MAX_DIVISIONS {
        warning(format!("pixel sampling reduced from {psample} to {MAX_DIVISIONS}"));
        psample = MAX_DIVISIONS;
    }
    // rpict's clock starts before the octree is loaded; the mode is
    // chosen after -e has redirected stderr.
    let mut progress = Progress::new(o.report_interval);
    let opened = open(&setup)?;
    let pool = match o.threads {
        Some(n) => rayon::ThreadPoolBuilder::new().num_threads(n).build().ok(),
        None => None,
    };
    let go = || render_all(&setup, view, psample, &opened, &mut progress);
    match pool {
        Some(p) => p.install(go),
        None => go(),
    }
}

fn render_all(setup: &RpictSetup, view: View, psample: i32, opened: &Opened, progress: &mut Progress) -> Result<()> {
    let o = &setup.options;
    let head = header_head(&opened.octree_header, &setup.command);
    if o.sequence_start <= 0 {
        let name = o.output.clone();
        let Some(old) = o.recover.clone() else {
            let frame = Frame::fit(view, o, 0);
            return render_frame(setup, &frame, psample, opened, progress, name.as_deref(), o.depth_file.clone(), &head, None);
        };
        let (frame, old) = recovery_frame(view, o, &old)?;
        return render_frame(setup, &frame, psample, opened, progress, name.as_deref(), o.depth_file.clone(), &head, old.as_deref());
    }
    // A sequence: one frame per view line on standard input.
    let mut view = view;
    let stdin = io::stdin();
    let mut line = String::new();
    let mut number = o.sequence_start;
    let mut rendered = 0;
    let progname = crate::error::progname().to_string();
    loop {
        line.clear();
        if stdin.lock().read_line_compat(&mut line)? == 0 {
            break;
        }
        if !crate::view::is_view_line(&line, &progname) || view.scan_line(&line) == 0 {
            continue;
        }
        view.setup().map_err(Error::user)?;
        let frame = Frame::fit(view.clone(), o, number);
        let out = o.output.as_deref().map(|p| frame_name(p, number));
        if o.report_interval > 0 {
            eprintln!("FRAME {number}:{}", view.format());
        }
        if let Some(name) = &out {
            if std::path::Path::new(name).exists() {
                number += 1;
                continue; // existing frames are kept
            }
        }
        let zname = o.depth_file.as_deref().map(|p| frame_name(p, number));
        let first = if rendered == 0 || out.is_some() { head.as_str() } else { "" };
        render_frame(setup, &frame, psample, opened, progress, out.as_deref(), zname, first, None)?;
        rendered += 1;
        number += 1;
    }
    if rendered == 0 {
        warning("no output produced");
    }
    Ok(())
}

/// `-r`/`-ro`: the frame to finish and the file to salvage from. With the
/// output named like the recover file (`-ro`), that file is first renamed
/// aside (rpict's `rfXXXXXX` in its folder). The view and size come from
/// the old picture when it has them.
fn recovery_frame(mut view: View, o: &RpictOptions, old: &str) -> Result<(Frame, Option<String>)> {
    let mut old = old.to_string();
    if o.output.as_deref() == Some(old.as_str()) {
        let dir = std::path::Path::new(&old).parent().map(|p| p.to_path_buf()).unwrap_or_default();
        let aside = dir.join(format!("rf{:06}", std::process::id() % 1_000_000)).display().to_string();
        match std::fs::rename(&old, &aside) {
            Ok(()) => old = aside,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                warning(format!("new output file \"{old}\""));
                return Ok((Frame::fit(view, o, 0), None));
            }
            Err(_) => return Err(Error::system(format!("cannot rename \"{old}\" to \"{aside}\""))),
        }
    }
    let progname = crate::error::progname().to_string();
    let mut recovered = view.clone();
    let size = crate::view::apply_view_file(&old, &mut recovered, &progname).ok().filter(|&n| n > 0).and_then(|_| {
        let f = std::fs::File::open(&old).ok()?;
        let mut r = io::BufReader::new(f);
        crate::io::picture::read_picture_info(&mut r).ok()?;
        crate::io::picture::read_resolution(&mut r).ok().flatten()
    });
    match size {
        Some((res, _)) if recovered.setup().is_ok() => {
            view = recovered;
            let (w, h) = (res.scan_length() as i32, res.scan_count() as i32);
            let mut frame = Frame::fit(view, &RpictOptions { x_resolution: w, y_resolution: h, pixel_aspect: 0.0, ..o.clone() }, 0);
            frame.width = w;
            frame.height = h;
            Ok((frame, Some(old)))
        }
        _ => {
            warning(format!("cannot recover view parameters from \"{old}\""));
            Ok((Frame::fit(view, o, 0), Some(old)))
        }
    }
}

/// Copy the readable scanlines of a partial picture (rpict's salvage);
/// the old file is removed when they are copied. Returns how many.
fn salvage(old: &str, frame: &Frame, writer: &mut FrameWriter) -> Result<i32> {
    let Ok(f) = std::fs::File::open(old) else {
        warning(format!("cannot open recover file \"{old}\""));
        return Ok(0);
    };
    let mut r = io::BufReader::new(f);
    let res = crate::io::picture::read_picture_info(&mut r)
        .ok()
        .and_then(|_| crate::io::picture::read_resolution(&mut r).ok().flatten())
        .map(|(res, _)| res);
    let Some(res) = res.filter(|res| *res == Resolution::standard(res.xr, res.yr)) else {
        warning(format!("bad recover file \"{old}\" - not removed"));
        return Ok(0);
    };
    if (res.xr as i32, res.yr as i32) != (frame.width, frame.height) {
        return Err(Error::user(format!("resolution mismatch in recover file \"{old}\"")));
    }
    let mut scan = vec![[0u8; 4]; res.xr];
    let mut n = 0;
    while n < frame.height && crate::io::picture::read_scanline(&mut r, &mut scan).is_ok() {
        writer.encoded_row(&scan)?;
        n += 1;
    }
    writer.flush()?;
    drop(r);
    let _ = std::fs::remove_file(old);
    Ok(n)
}

/// `BufRead::read_line` with our error type.
trait ReadLineCompat {
    fn read_line_compat(&mut self, line: &mut String) -> Result<usize>;
}

impl<R: io::BufRead> ReadLineCompat for R {
    fn read_line_compat(&mut self, line: &mut String) -> Result<usize> {
        self.read_line(line).map_err(|e| Error::io("read error on view input", &e))
    }
}

/// Render one frame to `output` (standard output when `None`).
#[allow(clippy::too_many_arguments)]
fn render_frame(
    setup: &RpictSetup,
    frame: &Frame,
    psample: i32,
    opened: &Opened,
    progress: &mut Progress,
    output: Option<&str>,
    depth_file: Option<String>,
    head: &str,
    recover: Option<&str>,
) -> Result<()> {
    let o = &setup.options;
    let format = o.format.or(output.map(PictureFormat::from_file_name)).unwrap_or(PictureFormat::Hdr);
    if recover.is_some() && format != PictureFormat::Hdr {
        return Err(Error::unsupported("recovering (-r) is built for Radiance pictures only"));
    }
    let header = format!("{head}{}", frame.header_tail(SystemTime::now()));
    let mut writer = FrameWriter::open(format, output, header, frame, o.exposure)?;
    if frame.width <= 0 || frame.height <= 0 {
        warning("empty output picture");
        return writer.finish_empty();
    }
    let mut depth = match &depth_file {
        Some(name) => Some(
            std::fs::OpenOptions::new()
                .write(true)
                .create(true)
                .truncate(false)
                .open(name)
                .map(io::BufWriter::new)
                .map_err(|e| Error::io(&format!("cannot open z-file \"{name}\""), &e))?,
        ),
        None => None,
    };
    writer.begin(Resolution::standard(frame.width as usize, frame.height as usize))?;
    let salvaged = match recover {
        Some(old) => salvage(old, frame, &mut writer)?,
        None => 0,
    };
    if salvaged >= frame.height {
        writer.flush()?;
        return writer.finish();
    }
    if let Some(z) = depth.as_mut() {
        use std::io::Seek;
        let at = salvaged as u64 * frame.width as u64 * 4;
        z.seek(io::SeekFrom::Start(at)).map_err(|e| Error::io("z-file seek error in render", &e))?;
    }
    let rays = PixelRays {
        tracer: opened.tracer.as_ref(),
        frame,
        jitter: o.pixel_jitter,
        aperture: o.aperture,
        request: Request { shade: true, ..Request::default() },
        fatal: std::sync::Mutex::new(None),
    };
    let done_before = salvaged as f64 / frame.height as f64;
    progress.begin(100.0 * done_before);
    let mode = progress.mode;
    let threshold = sample::Threshold { value: o.threshold, depth: depth_file.is_some() };
    let encoder: Option<&sample::Encoder> = writer.writes_rgbe().then_some(&output::encode_row);
    // Scanlines written so far, from the top of what is sampled.
    let sampled_height = frame.height - salvaged;
    let mut written = 0;
    let mut emit = |rows: &[Scanline], done: f64| -> Result<()> {
        // A band with a pixel whose ray failed is not written; the run stops.
        if let Some(e) = rays.fatal_at_or_above(sampled_height - written - rows.len() as i32) {
            return Err(e);
        }
        written += rows.len() as i32;
        if let Some(z) = depth.as_mut() {
            let bytes: Vec<u8> = rows.iter().flat_map(|r| r.px).flat_map(|s| s.1.to_ne_bytes()).collect();
            z.write_all(&bytes).map_err(|e| Error::io("write error in render", &e))?;
        }
        writer.rows(rows)?;
        writer.flush()?;
        progress.update(100.0 * (done_before + (1.0 - done_before) * done));
        Ok(())
    };
    // Light sources too small for the sampling are drawn in afterwards.
    let drawing = SourceDrawing::new(opened.tracer.as_ref(), frame, o, psample, depth_file.is_some());
    let overlay = drawing.as_ref().map(|d| d as &dyn BandOverlay);
    let rows = Rows::default();
    let label = if frame.number > 0 { format!("frame {} ", frame.number) } else { String::new() };
    let (total, salvaged_rows) = (frame.height as u64, salvaged as u64);
    progress::with_bar(mode, &label, total, salvaged_rows, &rows, || {
        let count = |n| rows.add(n);
        // After a recovery, sampling starts below the salvaged scanlines.
        Sampler::new(frame.width, frame.height - salvaged, psample, threshold, &rays)
            .counting_rows(&count)
            .with_overlay(overlay)
            .with_encoder(encoder)
            .render(&mut emit)
    })?;
    if let Some(e) = rays.fatal_at_or_above(i32::MIN) {
        return Err(e);
    }
    if let Some(mut z) = depth {
        z.flush().map_err(|e| Error::io("write error in render", &e))?;
    }
    progress.end();
    writer.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_patterns() {
        assert_eq!(frame_name("fr%03d.hdr", 7), "fr007.hdr");
        assert_eq!(frame_name("a%d_%%.hdr", 12), "a12_%.hdr");
        assert_eq!(frame_name("plain.hdr", 3), "plain.hdr");
    }

    #[test]
    fn header_tail_layout() {
        let mut v = View::default();
        v.setup().unwrap();
        let f = Frame { view: v, width: 4, height: 2, pixel_aspect: 2.0, number: 3 };
        let t = f.header_tail(SystemTime::UNIX_EPOCH);
        let lines: Vec<&str> = t.split('\n').collect();
        assert_eq!(lines[0], "FRAME=3");
        assert_eq!(lines[1], "VIEW= -vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45 -vo 0 -va 0 -vs 0 -vl 0");
        assert_eq!(lines[2], "PIXASPECT=2.000000");
        assert!(lines[3].starts_with("CAPDATE= "));
        assert_eq!(lines[4], "GMT= 1970:01:01 00:00:00");
        assert_eq!(lines[5], STANDARD_PRIMARIES);
        assert_eq!(lines[6..], ["FORMAT=32-bit_rle_rgbe", "", ""]);
    }

    #[test]
    fn jitter_stays_in_the_pixel() {
        for x in 0..50 {
            let u = hash_uniform(x, 3, 0, 1);
            assert!((0.0..1.0).contains(&u));
        }
        assert_ne!(hash_uniform(1, 2, 0, 1), hash_uniform(2, 1, 0, 1));
    }
}
