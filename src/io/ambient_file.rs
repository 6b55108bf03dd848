//! The Radiance ambient file (`-af`; ambient-file.md §1–§5): an information
//! header, a 2-byte magic number and back-to-back portable records, shared
//! between processes by appending under an fcntl lock.
//!
//! Reading accepts the 6.x layout (magic 561) and the 5.x one (559);
//! writing uses the layout of the file (new files: 6.x with three
//! channels). Values pass through single precision as in Radiance's
//! `AMBVAL`, so a record read and written again keeps its bytes.

use std::fs::File;
use std::mem::ManuallyDrop;
use std::os::unix::fs::FileExt;
use std::os::unix::io::AsRawFd;
use std::sync::Mutex;

use crate::ambient::AmbientRecord;
use crate::error::warning;
use crate::io::ambient_color::{decode_color, encode_color};
use crate::io::cformat::format_g;
use crate::io::dircode::{decode_dir, encode_dir};
use crate::io::header::{self, RADIANCE_ID};
use crate::io::portable::{put_int, put_real, ByteReader};
use crate::render::RenderOptions;
use crate::{Color, Error, Result, Vec3, FTINY};

/// Magic number of the 6.x layout (colour bytes last, N channels).
pub const MAGIC: i64 = 561;
/// Magic number of the 5.x layout (RGBE after the direction codes).
pub const MAGIC_5X: i64 = 559;
/// The `FORMAT=` value of an ambient file.
pub const FORMAT: &str = "Radiance_ambval";
/// Largest channel count Radiance accepts (`MAXCSAMP`).
pub const MAX_CHANNELS: usize = 24;
/// Radiance's wavelength band limits when a file gives none (nm).
pub const DEFAULT_SPLITS: [f64; 4] = [780.0, 588.0, 480.0, 380.0];
/// Records are written in batches of `BUFSIZ / record size` (8192 / 67).
pub const FLUSH_RECORDS: usize = 8192 / 67;
/// `FHUGE`: the bound of valid coordinates and gradients.
const FHUGE: f64 = 1e10;

/// Which record layout a file uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Magic 559: colour right after the direction codes, always RGBE.
    V5,
    /// Magic 561: colour last, `ncomp` channels.
    V6,
}

/// What the header and magic of an ambient file say.
#[derive(Clone, Debug, PartialEq)]
pub struct AmbientHeader {
    /// Header lines other than FORMAT, NCOMP and WAVELENGTH_SPLITS, without
    /// their newlines, in file order (what lookamb copies).
    pub lines: Vec<String>,
    /// Colour channels per record (NCOMP; 3 when absent).
    pub ncomp: usize,
    /// The WAVELENGTH_SPLITS values, if given.
    pub wavelength_splits: Option<[f64; 4]>,
    pub layout: Layout,
    /// Byte offset of record 0 (header, empty line and magic consumed).
    pub data_start: usize,
}

impl AmbientHeader {
    /// Bytes per record: 64 + N (5.x: 67).
    pub fn record_size(&self) -> usize {
        match self.layout {
            Layout::V5 => 67,
            Layout::V6 => 64 + self.ncomp,
        }
    }
}

/// Why a header was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum HeaderError {
    /// Not an ambient file (no header, other FORMAT, bad NCOMP or splits,
    /// wrong magic, or the data ends inside the header).
    Bad,
    /// A valid header for colour sampling we cannot convert yet.
    Spectral(usize),
}


/// Parse the header and magic at the start of `data` (§1.1–1.2).
pub fn parse_header(data: &[u8]) -> std::result::Result<AmbientHeader, HeaderError> {
    let mut rest = data;
    let head = match header::read_header(&mut rest) {
        Ok(Some(h)) => h,
        _ => return Err(HeaderError::Bad),
    };
    if !head.format_is(FORMAT) {
        return Err(HeaderError::Bad);
    }
    let mut lines = Vec::new();
    let mut ncomp = 3usize;
    let mut splits = None;
    for line in head.lines {
        if let Some(v) = line.strip_prefix("NCOMP=") {
            let n = crate::io::cformat::c_atoi(v);
            if !(3..=MAX_CHANNELS as i64).contains(&n) {
                return Err(HeaderError::Bad);
            }
            ncomp = n as usize;
        } else if let Some(v) = line.strip_prefix("WAVELENGTH_SPLITS=") {
            let w: Vec<f64> = v.split_ascii_whitespace().take(4).map_while(|t| t.parse().ok()).collect();
            let w: [f64; 4] = w.try_into().map_err(|_| HeaderError::Bad)?;
            splits = Some(w);
        } else {
            lines.push(line);
        }
    }
    let mut r = ByteReader::new(rest);
    let layout = match r.int(2) {
        Some(MAGIC) => Layout::V6,
        Some(MAGIC_5X) => Layout::V5,
        _ => return Err(HeaderError::Bad),
    };
    let header = AmbientHeader {
        lines,
        ncomp,
        wavelength_splits: splits,
        layout,
        data_start: data.len() - rest.len() + 2,
    };
    if header.ncomp != 3 {
        return Err(HeaderError::Spectral(header.ncomp));
    }
    Ok(header)
}

/// A value as Radiance's float field holds it; non-finite values (which C
/// cannot convert) become 0 or the largest float.
fn as_float(v: f64) -> f64 {
    if v.is_nan() {
        0.0
    } else {
        v.clamp(f32::MIN as f64, f32::MAX as f64) as f32 as f64
    }
}

fn put_float(out: &mut Vec<u8>, v: f64) {
    put_real(out, as_float(v));
}

fn put_color(out: &mut Vec<u8>, c: Color) {
    let ch = c.to_array().map(|v| as_float(v) as f32);
    encode_color(&ch, out);
}

/// Append one record in `layout` (three colour channels).
pub fn encode_record(rec: &AmbientRecord, layout: Layout, out: &mut Vec<u8>) {
    put_int(out, rec.level as i64, 1);
    put_float(out, rec.weight);
    for v in rec.pos.to_array() {
        put_float(out, v);
    }
    put_int(out, encode_dir(rec.normal) as i64, 4);
    put_int(out, encode_dir(rec.u) as i64, 4);
    if layout == Layout::V5 {
        put_color(out, rec.value);
    }
    for v in rec.radius.iter().chain(&rec.pos_gradient).chain(&rec.dir_gradient) {
        put_float(out, *v);
    }
    put_int(out, rec.corral as i64, 4);
    if layout == Layout::V6 {
        put_color(out, rec.value);
    }
}

/// A record exactly as it would be stored: every value rounded through the
/// file's single-precision fields and the direction codes.
pub fn stored(rec: &AmbientRecord) -> AmbientRecord {
    let mut bytes = Vec::with_capacity(67);
    encode_record(rec, Layout::V6, &mut bytes);
    decode_fields(&bytes, Layout::V6).unwrap_or(*rec)
}

fn float(r: &mut ByteReader) -> Option<f64> {
    Some(r.real()? as f32 as f64)
}

fn pair(r: &mut ByteReader) -> Option<[f64; 2]> {
    Some([float(r)?, float(r)?])
}

fn color(r: &mut ByteReader) -> Option<Color> {
    let bytes = [r.byte()?, r.byte()?, r.byte()?, r.byte()?];
    let c = decode_color(&bytes);
    Some(Color::new(c[0] as f64, c[1] as f64, c[2] as f64))
}

/// Decode one record's fields without validating them.
fn decode_fields(bytes: &[u8], layout: Layout) -> Option<AmbientRecord> {
    let mut r = ByteReader::new(bytes);
    let level = r.byte()?;
    let weight = float(&mut r)?;
    let pos = Vec3::new(float(&mut r)?, float(&mut r)?, float(&mut r)?);
    let ndir = r.int(4)? as i32;
    let udir = r.int(4)? as i32;
    let v5_value = if layout == Layout::V5 { Some(color(&mut r)?) } else { None };
    let radius = pair(&mut r)?;
    let pos_gradient = pair(&mut r)?;
    let dir_gradient = pair(&mut r)?;
    let corral = r.int(4)? as u32;
    let value = match v5_value {
        Some(v) => v,
        None => color(&mut r)?,
    };
    if ndir == 0 || udir == 0 {
        return None; // no direction: invalid, and undecodable as a frame
    }
    Some(AmbientRecord {
        pos,
        normal: decode_dir(ndir),
        u: decode_dir(udir),
        level,
        weight,
        radius,
        pos_gradient,
        dir_gradient,
        corral,
        value,
    })
}

/// Radiance's record check (`ambvalOK`, §5.1). Direction codes of 0 are
/// refused while decoding.
pub fn record_ok(rec: &AmbientRecord) -> bool {
    let bad = |v: f64| !(-FHUGE..=FHUGE).contains(&v);
    let [r0, r1] = rec.radius;
    !(rec.pos.to_array().into_iter().any(bad)
        || rec.normal == Vec3::ZERO
        || rec.u == Vec3::ZERO
        || !(rec.weight > 0.0 && rec.weight <= 1.0)
        || !(r0 > 0.0 && r0 < FHUGE)
        || !(r1 > 0.0 && r1 < FHUGE)
        || r0 > r1 + FTINY
        || rec.pos_gradient.into_iter().chain(rec.dir_gradient).any(bad)
        || rec.value.to_array().into_iter().any(|c| !(c >= 0.0 && c < FHUGE)))
}

/// Decode and validate one record of `header.record_size()` bytes; `None`
/// if it is invalid.
pub fn decode_record(bytes: &[u8], layout: Layout) -> Option<AmbientRecord> {
    decode_fields(bytes, layout).filter(record_ok)
}

/// The records of `data` (the bytes from `header.data_start` on), up to
/// the first invalid one, and how the data ended.
pub fn decode_records(data: &[u8], header: &AmbientHeader) -> (Vec<AmbientRecord>, Tail) {
    let size = header.record_size();
    let mut records = Vec::with_capacity(data.len() / size);
    for (k, chunk) in data.chunks(size).enumerate() {
        if chunk.len() < size {
            return (records, Tail::Partial { record: k, bytes: chunk.len() });
        }
        match decode_record(chunk, header.layout) {
            Some(rec) => records.push(rec),
            None => {
                let left = data.len() / size - k;
                return (records, Tail::Bad { record: k, records_left: left });
            }
        }
    }
    (records, Tail::Clean)
}

/// How the record data of a file ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tail {
    /// After a whole number of valid records.
    Clean,
    /// With an incomplete record (a writer was killed): `bytes` of record
    /// number `record` (counting from 0).
    Partial { record: usize, bytes: usize },
    /// At invalid record number `record`; `records_left` complete records
    /// (that one included) were not loaded.
    Bad { record: usize, records_left: usize },
}

/// C `printf("%f")`.
fn f6(v: f64) -> String {
    format!("{v:.6}")
}

/// C `printf("%e")`: six decimals and an exponent of at least two digits.
fn e6(v: f64) -> String {
    if !v.is_finite() {
        return f6(v);
    }
    let s = format!("{v:.6e}");
    match s.split_once('e') {
        Some((m, x)) => {
            let (sign, digits) = x.strip_prefix('-').map_or(("+", x), |d| ("-", d));
            format!("{m}e{sign}{digits:0>2}")
        }
        None => s,
    }
}

/// One record as `lookamb` prints it (§4.1): 8 labelled lines and an empty
/// line, or with `data_only` one line of 21 tab-separated columns.
pub fn format_record(rec: &AmbientRecord, data_only: bool) -> String {
    let [x, y, z] = rec.pos.to_array().map(f6);
    let [nx, ny, nz] = rec.normal.to_array().map(f6);
    let [ux, uy, uz] = rec.u.to_array().map(f6);
    let (w, r0, r1) = (f6(rec.weight), f6(rec.radius[0]), f6(rec.radius[1]));
    let [cr, cg, cb] = rec.value.to_array().map(e6);
    let [gu, gv] = rec.pos_gradient.map(f6);
    let [hu, hv] = rec.dir_gradient.map(f6);
    let lvl = rec.level;
    if data_only {
        format!(
            "{x}\t{y}\t{z}\t{nx}\t{ny}\t{nz}\t{ux}\t{uy}\t{uz}\t{lvl}\t{w}\t{r0}\t{r1}\t\
             {cr}\t{cg}\t{cb}\t{gu}\t{gv}\t{hu}\t{hv}\t{}\n",
            rec.corral
        )
    } else {
        format!(
            "Position:\t{x}\t{y}\t{z}\nNormal:\t\t{nx}\t{ny}\t{nz}\nUvector:\t{ux}\t{uy}\t{uz}\n\
             Lvl,Wt,UVrad:\t{lvl}\t\t{w}\t{r0}\t{r1}\nValue:\t\t{cr}\t{cg}\t{cb}\n\
             Pos.Grad:\t{gu}\t{gv}\nDir.Grad:\t{hu}\t{hv}\nCorral:\t\t{:8X}\n\n",
            rec.corral
        )
    }
}

/// A cursor over text read the way C `fscanf` reads it.
struct Scanner<'a> {
    s: &'a [u8],
    pos: usize,
}

impl Scanner<'_> {
    fn skip_space(&mut self) {
        while self.s.get(self.pos).is_some_and(|b| b.is_ascii_whitespace()) {
            self.pos += 1;
        }
    }

    /// `%*s`: skip one word (nothing if the text ends).
    fn skip_word(&mut self) {
        self.skip_space();
        while self.s.get(self.pos).is_some_and(|b| !b.is_ascii_whitespace()) {
            self.pos += 1;
        }
    }

    /// The longest prefix matching `[sign] digits [. digits] [e [sign] digits]`.
    fn number_text(&mut self) -> Option<&str> {
        self.skip_space();
        let start = self.pos;
        let at = |p: usize| self.s.get(p).copied().unwrap_or(0);
        let mut p = start;
        if matches!(at(p), b'+' | b'-') {
            p += 1;
        }
        let digits = |mut p: usize| {
            while at(p).is_ascii_digit() {
                p += 1;
            }
            p
        };
        let int_end = digits(p);
        let mut end = int_end;
        if at(end) == b'.' {
            end = digits(end + 1);
        }
        if end - p == 0 || (end - p == 1 && at(p) == b'.') {
            return None;
        }
        if matches!(at(end), b'e' | b'E') {
            let mut q = end + 1;
            if matches!(at(q), b'+' | b'-') {
                q += 1;
            }
            let qe = digits(q);
            if qe > q {
                end = qe;
            }
        }
        self.pos = end;
        std::str::from_utf8(&self.s[start..end]).ok()
    }

    /// `%f` into a float.
    fn float(&mut self) -> Option<f64> {
        let t = self.number_text()?;
        Some(t.parse::<f32>().ok()? as f64)
    }

    /// `%lf` into a double.
    fn double(&mut self) -> Option<f64> {
        self.number_text()?.parse().ok()
    }

    /// `%d`/`%u`: a decimal integer, wrapping as C's conversion does.
    fn int(&mut self) -> Option<i64> {
        self.skip_space();
        let start = self.pos;
        let mut p = start;
        if matches!(self.s.get(p), Some(b'+' | b'-')) {
            p += 1;
        }
        let digits_start = p;
        while self.s.get(p).is_some_and(u8::is_ascii_digit) {
            p += 1;
        }
        if p == digits_start {
            return None;
        }
        self.pos = p;
        let t = std::str::from_utf8(&self.s[start..p]).ok()?;
        Some(crate::io::cformat::c_atoi(t))
    }

    /// `%X`: hexadecimal, with optional sign and `0x`.
    fn hex(&mut self) -> Option<u32> {
        self.skip_space();
        let mut p = self.pos;
        let neg = self.s.get(p) == Some(&b'-');
        if matches!(self.s.get(p), Some(b'+' | b'-')) {
            p += 1;
        }
        if self.s.get(p) == Some(&b'0') && matches!(self.s.get(p + 1), Some(b'x' | b'X'))
            && self.s.get(p + 2).is_some_and(u8::is_ascii_hexdigit)
        {
            p += 2;
        }
        let start = p;
        let mut v: u64 = 0;
        while let Some(d) = self.s.get(p).and_then(|b| (*b as char).to_digit(16)) {
            v = v.saturating_mul(16).saturating_add(d as u64);
            p += 1;
        }
        if p == start {
            return None;
        }
        self.pos = p;
        let v = v.min(u32::MAX as u64) as u32;
        Some(if neg { v.wrapping_neg() } else { v })
    }

    /// Three doubles forming a direction, normalised; `None` for the zero vector.
    fn direction(&mut self) -> Option<Vec3> {
        let mut v = Vec3::new(self.double()?, self.double()?, self.double()?);
        (crate::geometry::normalize(&mut v) != 0.0).then_some(v)
    }
}

/// Records in lookamb's text form (`lookamb -r`; the labelled form, or the
/// one-line form with `data_only`), read until the text no longer matches.
/// Values pass through C's conversions: floats for values, doubles for the
/// directions (normalised), a short for the level.
pub fn parse_text_records(text: &[u8], data_only: bool) -> Vec<AmbientRecord> {
    let mut sc = Scanner { s: text, pos: 0 };
    let mut out = Vec::new();
    let label = |sc: &mut Scanner| {
        if !data_only {
            sc.skip_word();
        }
    };
    let mut next = || -> Option<AmbientRecord> {
        label(&mut sc);
        let pos = Vec3::new(sc.float()?, sc.float()?, sc.float()?);
        label(&mut sc);
        let normal = sc.direction()?;
        label(&mut sc);
        let u = sc.direction()?;
        label(&mut sc);
        let level = sc.int()? as i16 as u8;
        let weight = sc.float()?;
        let radius = [sc.float()?, sc.float()?];
        label(&mut sc);
        let value = Color::new(sc.float()?, sc.float()?, sc.float()?);
        label(&mut sc);
        let pos_gradient = [sc.float()?, sc.float()?];
        label(&mut sc);
        let dir_gradient = [sc.float()?, sc.float()?];
        let corral = if data_only {
            sc.int()? as u32
        } else {
            sc.skip_word();
            sc.hex()?
        };
        Some(AmbientRecord { pos, normal, u, level, weight, radius, pos_gradient, dir_gradient, corral, value })
    };
    while let Some(rec) = next() {
        out.push(rec);
    }
    out
}

/// C `fputdate`: the local and GMT time lines of a header.
fn date_lines() -> [String; 2] {
    // SAFETY: time/localtime_r/gmtime_r only write the structs we pass.
    let now = unsafe { libc::time(std::ptr::null_mut()) };
    let fmt = |tag: &str, local: bool| {
        let mut tm: libc::tm = unsafe { std::mem::zeroed() };
        let ok = unsafe {
            if local {
                !libc::localtime_r(&now, &mut tm).is_null()
            } else {
                !libc::gmtime_r(&now, &mut tm).is_null()
            }
        };
        ok.then(|| {
            format!(
                "{tag} {:04}:{:02}:{:02} {:02}:{:02}:{:02}",
                tm.tm_year + 1900,
                tm.tm_mon + 1,
                tm.tm_mday,
                tm.tm_hour,
                tm.tm_min,
                tm.tm_sec
            )
        })
    };
    [fmt("CAPDATE=", true).unwrap_or_default(), fmt("GMT=", false).unwrap_or_default()]
}

/// The settings line rtrace 6.x writes into a new ambient file (§1.1).
pub fn settings_line(program: &str, o: &RenderOptions, octree: &str) -> String {
    let g = |v: f64| format_g(v, 6);
    let av = o.ambient_value.to_array().map(|c| g(as_float(c)));
    format!(
        "{program} -av {} {} {} -aw {} -ab {} -aa {} -ad {} -as {} -ar {} -dr {} -ds {} -dt {} -dc {} \
         -ss {} -st {} -lr {} -lw {} -cw {} {} -cs {} {octree}",
        av[0],
        av[1],
        av[2],
        o.ambient_value_weight,
        o.ambient_bounces,
        g(o.ambient_accuracy),
        o.ambient_divisions,
        o.ambient_super_samples,
        o.ambient_resolution,
        o.direct_relays,
        g(o.source_subdivision),
        g(o.direct_threshold),
        g(o.direct_certainty),
        g(o.specular_sampling),
        g(o.specular_threshold),
        o.limit_reflection,
        g(o.limit_weight),
        g(DEFAULT_SPLITS[3]),
        g(DEFAULT_SPLITS[0]),
        3
    )
}

/// The header and magic of a new ambient file as rtrace 6.x writes them.
pub fn new_file_header(options: &RenderOptions, octree: &str) -> Vec<u8> {
    let program = header::program_name(crate::error::progname());
    let [capdate, gmt] = date_lines();
    let splits = DEFAULT_SPLITS.map(|w| format_g(w, 6)).join(" ");
    let lines = [
        RADIANCE_ID.to_string(),
        settings_line(&program, options, octree),
        format!("SOFTWARE= {}", crate::VERSION),
        capdate,
        gmt,
        format!("WAVELENGTH_SPLITS= {splits}"),
        "NCOMP=3".to_string(),
    ];
    let mut out = Vec::new();
    header::write_header(&mut out, &lines, FORMAT);
    put_int(&mut out, MAGIC, 2);
    out
}

/// Serialises the syncs of one process: fcntl locks belong to the process,
/// so threads holding separate handles would not exclude each other.
static PROCESS_LOCK: Mutex<()> = Mutex::new(());

/// A whole-file fcntl record lock (`F_SETLKW`, as ambio.c's `aflock`), so
/// our processes and real rtrace exclude each other; released on drop.
struct FileLock<'a> {
    file: &'a File,
}

impl<'a> FileLock<'a> {
    fn set(file: &File, kind: libc::c_int) -> std::io::Result<()> {
        // SAFETY: flock is plain data; fcntl reads it and the fd is open.
        let mut fl: libc::flock = unsafe { std::mem::zeroed() };
        fl.l_type = kind as _;
        fl.l_whence = libc::SEEK_SET as _;
        loop {
            if unsafe { libc::fcntl(file.as_raw_fd(), libc::F_SETLKW, &fl) } != -1 {
                return Ok(());
            }
            let err = std::io::Error::last_os_error();
            if err.kind() != std::io::ErrorKind::Interrupted {
                return Err(err);
            }
        }
    }

    fn take(file: &'a File, exclusive: bool) -> Result<FileLock<'a>> {
        let kind = if exclusive { libc::F_WRLCK } else { libc::F_RDLCK };
        FileLock::set(file, kind).map_err(|_| Error::system("cannot (un)lock ambient file"))?;
        Ok(FileLock { file })
    }
}

impl Drop for FileLock<'_> {
    fn drop(&mut self) {
        if FileLock::set(self.file, libc::F_UNLCK).is_err() {
            warning("cannot (un)lock ambient file");
        }
    }
}

/// Read the whole file through `file` (never through a second descriptor,
/// whose closing would drop our fcntl locks).
fn read_from(file: &File, offset: u64, path: &str) -> Result<Vec<u8>> {
    let mut data = Vec::new();
    let mut buf = vec![0u8; 65536];
    let mut at = offset;
    loop {
        match file.read_at(&mut buf, at) {
            Ok(0) => return Ok(data),
            Ok(n) => {
                data.extend_from_slice(&buf[..n]);
                at += n as u64;
            }
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(Error::io(path, &e)),
        }
    }
}

fn file_len(file: &File, path: &str) -> Result<u64> {
    file.metadata().map(|m| m.len()).map_err(|e| Error::io(path, &e))
}

/// Warn about the end of a file's record data; `offset` is where the data
/// began in the file.
fn report_tail(path: &str, tail: Tail, first_record: usize, offset: u64, size: usize) {
    match tail {
        Tail::Clean => {}
        Tail::Partial { record, bytes } => warning(format!(
            "ambient file \"{path}\": record {} incomplete ({bytes} of {size} bytes) at character {}; ignored",
            first_record + record,
            offset + (record * size) as u64
        )),
        Tail::Bad { record, records_left } => warning(format!(
            "ambient file \"{path}\" corrupted at record {} (character {}); ignoring last {records_left} values",
            first_record + record,
            offset + (record * size) as u64
        )),
    }
}

/// An open `-af` file: records are queued by [`push`](AmbientFile::push)
/// and appended by [`sync`](AmbientFile::sync) under an exclusive lock.
///
/// Bytes already in the file are never changed, with one exception: an
/// incomplete record at the very end (left by a killed writer, seen under
/// the lock) is overwritten by the next records written, so that every
/// later record stays aligned for all readers. Records after an invalid
/// one stay where they are (no reader can reach them, but they are not
/// destroyed), and new records go after them.
pub struct AmbientFile {
    /// Closed under [`PROCESS_LOCK`] (see `Drop`).
    file: ManuallyDrop<File>,
    path: String,
    header: AmbientHeader,
    /// File offset up to which we have read or written whole records.
    known_end: u64,
    /// Encoded records not yet written.
    queue: Vec<u8>,
    queued: usize,
    /// Opened read-only: nothing is ever written.
    read_only: bool,
    /// Records other processes wrote, found by a sync inside `push`.
    pending: Vec<AmbientRecord>,
    /// The first error of a sync inside `push`, reported by the next `sync`.
    deferred_error: Option<Error>,
}

impl AmbientFile {
    /// Open or create (-af): load every valid record already there (warning
    /// on damage, never truncating or overwriting what is in the file);
    /// create with the header if new/empty.
    pub fn open(path: &str, options: &RenderOptions, octree: &str) -> Result<(AmbientFile, Vec<AmbientRecord>)> {
        // Held until `file` is wrapped (locals drop in reverse order), so
        // closing it on an error path cannot drop another thread's lock.
        let _threads = PROCESS_LOCK.lock().unwrap_or_else(|p| p.into_inner());
        let (file, read_only) = match File::options().read(true).write(true).create(true).open(path) {
            Ok(f) => (f, false),
            Err(_) => match File::open(path) {
                Ok(f) => (f, true),
                Err(_) => return Err(Error::system(format!("cannot open ambient file \"{path}\""))),
            },
        };
        let mut tries = 3;
        let (header, data) = loop {
            let lock = FileLock::take(&file, !read_only)?;
            let data = read_from(&file, 0, path)?;
            if data.is_empty() && !read_only {
                let bytes = new_file_header(options, octree);
                file.write_all_at(&bytes, 0).map_err(|e| Error::io(path, &e))?;
                drop(lock);
                let header = parse_header(&bytes).map_err(|_| Error::system("bad header written"))?;
                break (header, bytes);
            }
            match parse_header(&data) {
                Ok(h) => break (h, data),
                Err(HeaderError::Spectral(n)) => {
                    return Err(Error::unsupported(format!(
                        "ambient file \"{path}\" has {n} colour channels; only NCOMP=3 files are supported"
                    )));
                }
                Err(HeaderError::Bad) => {
                    // Radiance waits (twice, 2 s) for a writer that may be
                    // creating the file, when nothing of a header is there.
                    tries -= 1;
                    drop(lock);
                    let started = data.first().is_some_and(|b| (0x20..0x7f).contains(b));
                    if tries == 0 || started {
                        return Err(Error::user("bad/incompatible ambient file"));
                    }
                    std::thread::sleep(std::time::Duration::from_secs(2));
                }
            }
        };
        let size = header.record_size();
        let body = &data[header.data_start..];
        let (records, tail) = decode_records(body, &header);
        report_tail(path, tail, 0, header.data_start as u64, size);
        let aligned = header.data_start + body.len() / size * size;
        if read_only {
            warning(format!("loaded {} values from read-only ambient file", records.len()));
        }
        let file = AmbientFile {
            file: ManuallyDrop::new(file),
            path: path.to_string(),
            header,
            known_end: aligned as u64,
            queue: Vec::new(),
            queued: 0,
            read_only,
            pending: Vec::new(),
            deferred_error: None,
        };
        Ok((file, records))
    }

    /// The file's header as read (or written).
    pub fn header(&self) -> &AmbientHeader {
        &self.header
    }

    /// Records queued and not yet written.
    pub fn queued(&self) -> usize {
        self.queued
    }

    /// Queue a new record; written (appended) in batches of
    /// [`FLUSH_RECORDS`]. A record that fails Radiance's validation (or
    /// whose rad[0] ≤ 1e-6, which makes rtrace abort) is not written, with
    /// a warning; nothing is written to a read-only file.
    pub fn push(&mut self, rec: &AmbientRecord) {
        if self.read_only {
            return;
        }
        let s = stored(rec);
        if !record_ok(&s) || s.radius[0] <= FTINY {
            warning(format!("invalid ambient value not written to \"{}\"", self.path));
            return;
        }
        encode_record(rec, self.header.layout, &mut self.queue);
        self.queued += 1;
        if self.queued >= FLUSH_RECORDS {
            match self.flush() {
                Ok(mut fresh) => self.pending.append(&mut fresh),
                Err(e) => {
                    self.deferred_error.get_or_insert(e);
                }
            }
        }
    }

    /// Append queued records under an advisory lock, first reading any
    /// records other processes appended since our last look (returned, to
    /// be added to the in-memory cache), then writing ours at the end.
    pub fn sync(&mut self) -> Result<Vec<AmbientRecord>> {
        let flushed = self.flush();
        if let Some(e) = self.deferred_error.take() {
            return Err(e);
        }
        let mut fresh = std::mem::take(&mut self.pending);
        fresh.append(&mut flushed?);
        Ok(fresh)
    }

    fn flush(&mut self) -> Result<Vec<AmbientRecord>> {
        if self.read_only {
            return Ok(Vec::new());
        }
        let _threads = PROCESS_LOCK.lock().unwrap_or_else(|p| p.into_inner());
        let _lock = FileLock::take(&self.file, self.queued > 0)?;
        let size = self.header.record_size() as u64;
        let len = file_len(&self.file, &self.path)?;
        let mut fresh = Vec::new();
        if len > self.known_end {
            let data = read_from(&self.file, self.known_end, &self.path)?;
            let (records, tail) = decode_records(&data, &self.header);
            let first = ((self.known_end - self.header.data_start as u64) / size) as usize;
            report_tail(&self.path, tail, first, self.known_end, size as usize);
            fresh = records;
            self.known_end += data.len() as u64 / size * size;
        }
        if self.queued > 0 {
            self.file
                .write_all_at(&self.queue, self.known_end)
                .map_err(|_| Error::system("error writing to ambient file"))?;
            self.known_end += self.queue.len() as u64;
            self.queue.clear();
            self.queued = 0;
        }
        Ok(fresh)
    }
}

impl Drop for AmbientFile {
    /// Write what is still queued, as Radiance does at exit; then close the
    /// file while no other thread of this process holds its fcntl lock
    /// (closing any descriptor of a file drops all the process's locks on it).
    fn drop(&mut self) {
        if self.queued > 0
            && let Err(e) = self.flush()
        {
            warning(e);
        }
        let _threads = PROCESS_LOCK.lock().unwrap_or_else(|p| p.into_inner());
        // SAFETY: `file` is not used again; this is the only place it is dropped.
        unsafe { ManuallyDrop::drop(&mut self.file) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec_record() -> AmbientRecord {
        // ambient-file.md §8.2 (the spec lists y = 2 as 3fffffff01; real lookamb -r writes 3fffffff02).
        AmbientRecord {
            pos: Vec3::new(1.0, 2.0, 3.0),
            normal: Vec3::new(0.6, -0.8, 0.0),
            u: Vec3::new(0.8, 0.6, 0.0),
            level: 2,
            weight: 0.25,
            radius: [0.5, 0.75],
            pos_gradient: [0.01, -0.02],
            dir_gradient: [0.03, -0.04],
            corral: 3221225473,
            value: Color::new(0.1, 0.2, 0.3),
        }
    }

    fn hex(s: &str) -> Vec<u8> {
        let s: String = s.split_whitespace().collect();
        (0..s.len()).step_by(2).map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap_or(0)).collect()
    }

    #[test]
    fn writer_matches_spec_bytes() {
        let mut v = Vec::new();
        encode_record(&spec_record(), Layout::V6, &mut v);
        let want = hex(
            "02 3fffffffff 3fffffff01 3fffffff02 5fffffff02 000364fa 000364f0 3fffffff00 5fffffff00 \
             51eb84fffa ae147b01fb 7ae1477ffb ae147b01fc c0000001 3366997f",
        );
        assert_eq!(v, want);
        // 5.x: the four colour bytes move to offset 29.
        let mut v5 = Vec::new();
        encode_record(&spec_record(), Layout::V5, &mut v5);
        assert_eq!(&v5[29..33], &want[63..67]);
        assert_eq!(&v5[33..], &want[29..63]);
        let back = decode_record(&v5, Layout::V5);
        assert_eq!(back, decode_record(&want, Layout::V6));
        assert_eq!(back.map(|r| r.corral), Some(0xC0000001));
    }

    #[test]
    fn validation_rules() {
        let good = stored(&spec_record());
        assert!(record_ok(&good));
        let mut checks: Vec<Box<dyn Fn(&mut AmbientRecord)>> = vec![
            Box::new(|r| r.pos.y = 2e10),
            Box::new(|r| r.weight = 0.0),
            Box::new(|r| r.weight = 1.5),
            Box::new(|r| r.radius = [0.0, 1.0]),
            Box::new(|r| r.radius = [0.5, 1e10]),
            Box::new(|r| r.radius = [0.8, 0.75]),
            Box::new(|r| r.pos_gradient[1] = -2e10),
            Box::new(|r| r.dir_gradient[0] = 2e10),
            Box::new(|r| r.value.y = -0.1),
            Box::new(|r| r.normal = Vec3::ZERO),
        ];
        for (k, f) in checks.iter_mut().enumerate() {
            let mut r = good;
            f(&mut r);
            assert!(!record_ok(&r), "check {k}");
        }
        let mut r = good;
        r.level = 200;
        r.value = Color::ZERO;
        assert!(record_ok(&r));
    }

    #[test]
    fn headers() {
        let mut f = b"#?RADIANCE\nNCOMP=3\nFORMAT=Radiance_ambval\n\n\x02\x31".to_vec();
        let h = parse_header(&f);
        assert_eq!(h.as_ref().map(|h| (h.data_start, h.record_size())), Ok((f.len(), 67)));
        assert_eq!(h.map(|h| h.lines), Ok(vec!["#?RADIANCE".to_string()]));
        assert_eq!(parse_header(b"FORMAT=Radiance_ambval \r\n\n\x02\x2f").map(|h| h.layout), Ok(Layout::V5));
        assert_eq!(parse_header(b"#?RADIANCE\n\n\x02\x31").map(|h| h.ncomp), Ok(3));
        assert_eq!(parse_header(b"FORMAT=ascii\n\n\x02\x31"), Err(HeaderError::Bad));
        assert_eq!(parse_header(b"NCOMP=2\n\n\x02\x31"), Err(HeaderError::Bad));
        assert_eq!(parse_header(b"NCOMP=6\n\n\x02\x31"), Err(HeaderError::Spectral(6)));
        assert_eq!(parse_header(b"WAVELENGTH_SPLITS= 1 2 x\n\n\x02\x31"), Err(HeaderError::Bad));
        assert_eq!(parse_header(b"#?RADIANCE\n\n\x02\x2d"), Err(HeaderError::Bad));
        f.pop();
        assert_eq!(parse_header(&f), Err(HeaderError::Bad));
    }

    #[test]
    fn settings_line_of_rtrace_defaults() {
        let mut o = RenderOptions::rtrace_defaults();
        o.ambient_bounces = 1;
        o.ambient_accuracy = 0.2;
        o.ambient_divisions = 128;
        o.ambient_super_samples = 0;
        o.ambient_resolution = 32;
        // Real rtrace 6.0a, ambient-file.md §8.1.
        assert_eq!(
            settings_line("rtrace", &o, "room.oct"),
            "rtrace -av 0 0 0 -aw 0 -ab 1 -aa 0.2 -ad 128 -as 0 -ar 32 -dr 2 -ds 0.2 -dt 0.03 -dc 0.75 \
             -ss 1 -st 0.15 -lr -10 -lw 0.0001 -cw 380 780 -cs 3 room.oct"
        );
        o.ambient_value = Color::new(0.1, 1e-7, 2.0);
        assert!(settings_line("rtrace", &o, "").starts_with("rtrace -av 0.1 1e-07 2 -aw 0"));
        assert!(settings_line("rtrace", &o, "").ends_with("-cs 3 "));
    }

    #[test]
    fn c_number_formats() {
        assert_eq!(e6(0.2475586), "2.475586e-01");
        assert_eq!(e6(0.0), "0.000000e+00");
        assert_eq!(e6(1.5e100), "1.500000e+100");
        assert_eq!(f6(-0.0), "-0.000000");
        assert_eq!(f6(-1e-9), "-0.000000");
    }

    #[test]
    fn text_round_trip() {
        let rec = stored(&spec_record());
        for data_only in [false, true] {
            let text = format_record(&rec, data_only);
            let back = parse_text_records(text.as_bytes(), data_only);
            assert_eq!(back.len(), 1);
            let mut a = Vec::new();
            let mut b = Vec::new();
            encode_record(&rec, Layout::V6, &mut a);
            encode_record(&back[0], Layout::V6, &mut b);
            // Six decimals lose precision; the direction codes and corral survive.
            assert_eq!(a[21..29], b[21..29]);
            assert_eq!(a[59..63], b[59..63]);
            assert_eq!(back[0].level, 2);
        }
        let line = b"1 2 3 0.6 -0.8 0 0.8 0.6 0 2 0.25 0.5 0.75 0.1 0.2 0.3 0.01 -0.02 0.03 -0.04 3221225473\n";
        let recs = parse_text_records(line, true);
        let mut v = Vec::new();
        encode_record(&recs[0], Layout::V6, &mut v);
        let mut want = Vec::new();
        encode_record(&spec_record(), Layout::V6, &mut want);
        assert_eq!(v, want);
        // A zero normal ends the input, as lookamb's normalize() test does.
        assert!(parse_text_records(b"1 2 3 0 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0", true).is_empty());
    }
}
