//! rtrace's front end: command line, ray input, output formats, header and
//! ordered multi-threaded streaming (`rtrace-rpict-cli.md` §1–§4, §8).
//! Rendering itself is the [`RayTracer`] the caller supplies.

pub mod header;
pub mod input;
pub mod options;
pub mod output;
pub mod stream;

use std::io::{self, Write};
use std::time::SystemTime;

use crate::render::{RayTracer, Request};
use crate::{Error, Result};

pub use options::{Parsed, RtraceOptions, RtraceSetup, parse_command_line};
pub use output::{Format, OutputSpec, RecordWriter};

/// What opening the octree gives the front end.
pub struct Opened {
    pub tracer: Box<dyn RayTracer>,
    /// The octree file's header lines, without newlines.
    pub octree_header: Vec<String>,
}

/// Run rtrace on stdin and stdout.
pub fn run(args: Vec<String>, open: impl FnOnce(&RtraceSetup) -> Result<Opened>) -> Result<()> {
    let stdout = io::stdout();
    let mut out = io::BufWriter::with_capacity(1 << 16, stdout.lock());
    // SAFETY: lseek only queries descriptor 1's position.
    let position = unsafe { libc::lseek(1, 0, libc::SEEK_CUR) };
    let offset = u64::try_from(position).ok();
    run_with(args, Box::new(io::BufReader::with_capacity(1 << 16, io::stdin())), &mut out, offset, open)
}

/// Run rtrace with the given input and output; `output_offset` is the
/// output's position when it is a seekable file (binary data is then
/// aligned, as 6.0a does). The tracer lives for the rest of the process
/// (worker threads hold it).
pub fn run_with(
    args: Vec<String>,
    input: Box<dyn input::RayInput>,
    out: &mut dyn Write,
    output_offset: Option<u64>,
    open: impl FnOnce(&RtraceSetup) -> Result<Opened>,
) -> Result<()> {
    let setup = match parse_command_line(args)? {
        Parsed::Print(text) => return write_or_quiet(out, text.as_bytes()),
        Parsed::Run(setup) => setup,
    };
    let o = &setup.options;
    crate::error::set_warnings(o.warnings);
    if let Some(file) = &o.error_file {
        redirect_stderr(file, &setup)?;
    }
    let (spec, format) = output_setup(o)?;
    let opened = open(&setup)?;
    let tracer: &'static dyn RayTracer = Box::leak(opened.tracer);
    let request = Request {
        shade: !spec.cast_only || o.irradiance_at_point || o.render.irradiance,
        irradiance_at_point: o.irradiance_at_point,
        trace: !spec.trace.is_empty(),
        trace_shadow: spec.trace_shadow && !spec.trace.is_empty(),
        limit_distance: o.limit_distance,
    };
    let mut head = String::new();
    if o.header {
        head = header::header_text(&header::HeaderInfo {
            octree_lines: &opened.octree_header,
            command: &setup.command,
            ncomp: spec.ncomp(),
            binary: matches!(format, Format::Float | Format::Double),
            format_name: format.name(),
            now: SystemTime::now(),
            align: output_offset.and_then(|at| match format {
                Format::Float => Some((at, 4)),
                Format::Double => Some((at, 8)),
                _ => None,
            }),
        });
    }
    if o.x_resolution > 0 && o.y_resolution > 0 {
        head += &format!("-Y {:>8} +X {:>8}\n", o.y_resolution, o.x_resolution);
    }
    if write_or_quiet(out, head.as_bytes()).is_err() || out.flush().is_err() {
        return Ok(());
    }
    let input_format = match o.input_format {
        b'f' => input::InputFormat::Float,
        b'd' => input::InputFormat::Double,
        _ => input::InputFormat::Ascii,
    };
    let threads = o
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let plan = stream::StreamPlan {
        input_format,
        writer: RecordWriter { spec, format, trace_filter: o.trace_modifiers.clone() },
        request,
        x_resolution: o.x_resolution,
        y_resolution: o.y_resolution,
        threads,
    };
    let streamed = stream::stream_rays(&plan, input, out, tracer);
    // Whatever ended the stream, keep what was computed (ambient records).
    let finished = tracer.finish();
    streamed.and(finished)
}

fn write_or_quiet(out: &mut dyn Write, bytes: &[u8]) -> Result<()> {
    match out.write_all(bytes).and_then(|_| out.flush()) {
        Err(e) if e.kind() != io::ErrorKind::BrokenPipe => {
            Err(Error::system(format!("write error: {}", crate::options::expand::strerror(&e))))
        }
        _ => Ok(()),
    }
}

/// Check the output specification against the format and -I/-i, printing
/// Radiance's warnings (its setrtoutput).
pub fn output_setup(o: &RtraceOptions) -> Result<(OutputSpec, Format)> {
    let spec_text = &o.output_spec;
    if spec_text.is_empty() {
        return Err(Error::user("empty output specification"));
    }
    let format = Format::from_letter(o.output_format).unwrap_or(Format::Ascii);
    if format == Format::Rgbe && !matches!(spec_text.as_str(), "v" | "r" | "x") {
        return Err(Error::user("color format only with -ov, -or, -ox"));
    }
    let r = &o.render;
    let accuracy_matters = r.ambient_bounces > 0 && (r.ambient_accuracy > crate::FTINY || r.ambient_super_samples > 0);
    for letter in spec_text.chars().filter(|c| matches!(c, 'V' | 'W')) {
        if accuracy_matters && OutputSpec::parse(&letter.to_string()).is_ok() {
            crate::error::warning(format!("-ot{letter} accuracy depends on -aa 0 -as 0"));
        }
    }
    let spec = OutputSpec::parse(spec_text)?;
    let irradiance = o.irradiance_at_point || r.irradiance;
    if irradiance && spec.cast_only {
        return Err(Error::user("-I+ and -i+ options require some value output"));
    }
    use output::Field::*;
    for field in &spec.primary {
        if matches!(field, Contribution | Coefficient) {
            crate::error::warning("-oVW options require trace mode");
        }
        if irradiance && matches!(field, Mirrored | MirroredLength | Unmirrored | UnmirroredLength) {
            crate::error::warning("-orRxX options incompatible with -I+ and -i+");
        }
    }
    Ok((spec, format))
}

/// `-e file`: append diagnostics to the file, starting with Radiance's banner.
fn redirect_stderr(file: &str, setup: &RtraceSetup) -> Result<()> {
    let mut words = setup.command.clone();
    words.push(setup.octree.clone());
    redirect_stderr_to(file, &words)
}

/// `-e file` for any tool: append diagnostics to the file after Radiance's
/// banner naming the process and its full argument list `words`.
pub fn redirect_stderr_to(file: &str, words: &[String]) -> Result<()> {
    use std::os::fd::AsRawFd;
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(file)
        .map_err(|e| Error::system(format!("cannot open error file \"{file}\": {}", crate::options::expand::strerror(&e))))?;
    let banner = format!(
        "**************\n*** PID {:5}: {}\n\n",
        std::process::id(),
        header::command_line(words)
    );
    f.write_all(banner.as_bytes()).map_err(|e| Error::io(file, &e))?;
    // SAFETY: dup2 on two valid descriptors; stderr is unbuffered in Rust.
    if unsafe { libc::dup2(f.as_raw_fd(), 2) } < 0 {
        return Err(Error::system(format!("cannot redirect diagnostics to \"{file}\"")));
    }
    Ok(())
}
