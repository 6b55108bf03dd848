//! rpict's adaptive image sampling (`rtrace-rpict-cli.md` §5.5): a coarse
//! quincunx grid of samples, intervals subdivided where their ends differ
//! by more than `-pt` (in a channel or in depth) or where the previous
//! scanline needed subdivision, linear interpolation elsewhere.
//!
//! The decisions are Radiance's, made in its order; the pixel values are a
//! pure function of the pixel, so independent samples are computed in
//! parallel: the grid of each base scanline, each interval of it, and the
//! columns of each band (speculatively, recomputing the few columns that
//! the previous column's subdivision forces).

use rayon::prelude::*;

mod pipeline;

/// A pixel value in single precision, as Radiance's COLOR.
pub type Col = [f32; 3];

/// Largest sample spacing (`MAXDIV`).
pub const MAX_DIVISIONS: i32 = 16;

/// What a sample returns: colour and ray distance (0 when no ray).
pub type Sample = (Col, f32);

/// The value of pixel (x, y), y counted from the bottom.
pub trait PixelSource: Sync {
    fn sample(&self, x: i32, y: i32) -> Sample;
}

impl<F: Fn(i32, i32) -> Sample + Sync> PixelSource for F {
    fn sample(&self, x: i32, y: i32) -> Sample {
        self(x, y)
    }
}

/// Something drawn into each band of scanlines once it is sampled and
/// before it is written or used to interpolate the next band (rpict's
/// drawsources). `rows[j]` is scanline `y0 + j`.
pub trait BandOverlay: Sync {
    fn draw(&self, rows: &mut [Vec<Sample>], y0: i32) -> crate::Result<()>;
}

/// Radiance's `bigdiff`: does any channel differ by more than `md` relatively?
/// The difference is of the single-precision values (C's float − float),
/// compared in double with `md` times the other value.
pub(crate) fn big_diff(a: &Col, b: &Col, md: f64) -> bool {
    (0..3).any(|i| ((a[i] - b[i]) as f64 > md * b[i] as f64) | ((b[i] - a[i]) as f64 > md * a[i] as f64))
}

/// `-pt`, and whether depth differences count too (only when a depth file
/// is written: Radiance keeps depths only then).
#[derive(Clone, Copy, Debug)]
pub struct Threshold {
    pub value: f64,
    pub depth: bool,
}

/// Subdivide one interval of `line` (len = line.len() − 1) starting at
/// pixel (x, y) along x (`along_x`) or y. `fetch` gives sample values.
/// Returns the number of samples taken (Radiance's fillsample).
fn fill_interval<F: FnMut(i32, i32) -> Sample>(
    line: &mut [Sample],
    x: i32,
    y: i32,
    along_x: bool,
    b: i32,
    maxdiff: Threshold,
    fetch: &mut F,
) -> i32 {
    let len = line.len() as i32 - 1;
    if len <= 1 {
        return 0;
    }
    let half = len >> 1;
    let mut n = fill_midpoint(line, x, y, along_x, b, maxdiff, fetch);
    let (nx, ny) = if along_x { (x + half, y) } else { (x, y + half) };
    n += fill_part(&mut line[..=half as usize], x, y, along_x, (b - 1) / 2, maxdiff, fetch);
    n += fill_part(&mut line[half as usize..], nx, ny, along_x, b / 2, maxdiff, fetch);
    n
}

/// [`fill_interval`] of a half: nothing for one pixel, just the middle for
/// two (no recursion for either).
#[inline(always)]
fn fill_part<F: FnMut(i32, i32) -> Sample>(part: &mut [Sample], x: i32, y: i32, along_x: bool, b: i32, maxdiff: Threshold, fetch: &mut F) -> i32 {
    match part.len() {
        0..=2 => 0,
        3 => fill_midpoint(part, x, y, along_x, b, maxdiff, fetch),
        _ => fill_interval(part, x, y, along_x, b, maxdiff, fetch),
    }
}

/// The middle pixel of an interval of `line` (at least two long): sampled
/// when forced (`b` > 0) or when the ends differ by more than the
/// threshold, else interpolated. Returns the samples taken (0 or 1).
#[inline(always)]
fn fill_midpoint<F: FnMut(i32, i32) -> Sample>(line: &mut [Sample], x: i32, y: i32, along_x: bool, b: i32, maxdiff: Threshold, fetch: &mut F) -> i32 {
    let len = line.len() as i32 - 1;
    let half = len >> 1;
    let (z0, zl) = (line[0].1, line[len as usize].1);
    // As the C: the depths' difference and sum in single precision.
    let depth_differs = maxdiff.depth && 2.0 * ((z0 - zl) as f64).abs() > maxdiff.value * (z0 + zl) as f64;
    if b > 0 || depth_differs || big_diff(&line[0].0, &line[len as usize].0, maxdiff.value) {
        let (px, py) = if along_x { (x + half, y) } else { (x, y + half) };
        line[half as usize] = fetch(px, py);
        1
    } else {
        let ratio = half as f64 / len as f64;
        let (c0, cl) = (line[0].0, line[len as usize].0);
        let mut c = [0f32; 3];
        for i in 0..3 {
            // COLOR arithmetic is single precision: scale, then add.
            let a = (cl[i] as f64 * ratio) as f32;
            let b = (c0[i] as f64 * (1.0 - ratio)) as f32;
            c[i] = a + b;
        }
        // `z = zl·ratio` (stored as a float), then `z += z0·(1 − ratio)` in double.
        let z = ((zl as f64 * ratio) as f32 as f64 + z0 as f64 * (1.0 - ratio)) as f32;
        line[half as usize] = (c, z);
        0
    }
}

/// One scanline: its pixels, and which of them hold a sample rather than
/// an interpolation (a bit per pixel).
struct Row {
    px: Vec<Sample>,
    sampled: Vec<u64>,
    /// The pixels encoded for the output, valid when `fresh`.
    encoded: Vec<u8>,
    fresh: bool,
}

fn bit(bits: &[u64], x: usize) -> bool {
    bits[x / 64] >> (x % 64) & 1 == 1
}

fn set_bit(bits: &mut [u64], x: usize, on: bool) {
    if on {
        bits[x / 64] |= 1 << (x % 64);
    } else {
        bits[x / 64] &= !(1 << (x % 64));
    }
}

/// Rows handed back once written, for the speculation to fill again (a
/// fresh buffer per row costs its page faults).
struct RowPool {
    width: usize,
    free: std::sync::Mutex<Vec<Row>>,
}

impl RowPool {
    /// A row of the pool's width with no pixel marked sampled (its pixels
    /// are stale: every one is written before it is read).
    fn take(&self) -> Row {
        let reused = self.free.lock().ok().and_then(|mut f| f.pop());
        match reused {
            Some(mut r) => {
                r.sampled.fill(0);
                r.fresh = false;
                r
            }
            None => Row { px: vec![([0.0; 3], 0.0); self.width], sampled: vec![0; self.width.div_ceil(64)], encoded: Vec::new(), fresh: false },
        }
    }

    fn give(&self, rows: impl IntoIterator<Item = Row>) {
        if let Ok(mut f) = self.free.lock() {
            f.extend(rows);
        }
    }
}

/// The grid of one base scanline: (pixel, interval start, interval length)
/// for pixel 0 and every `hstep` from a start staggered by the call's
/// parity, the last one moved to the end of the line.
fn line_grid(width: i32, hstep: i32, odd: bool) -> Vec<(i32, i32, i32)> {
    let mut xstep = hstep;
    let mut grid = vec![(0, 0, xstep)];
    let mut i = if odd { xstep } else { xstep / 2 };
    while i < width - 1 + xstep {
        if i >= width {
            xstep += width - 1 - i;
            i = width - 1;
        }
        let start = if i <= xstep { 0 } else { i - xstep };
        grid.push((i, start, i - start));
        i += xstep;
    }
    grid
}

/// What speculative sampling needs of a sampler (shared with its replay).
#[derive(Clone, Copy)]
struct Params<'a> {
    width: i32,
    hstep: i32,
    maxdiff: Threshold,
    source: &'a dyn PixelSource,
    /// Told of each base line and each band's other rows as their
    /// speculation is done.
    rows_done: &'a (dyn Fn(u64) + Sync),
    /// Encodes each speculated row while it is in the processor's cache.
    encoder: Option<&'a Encoder>,
}

/// Encode `row` for the output, if there is an encoder.
fn encode(p: &Params, row: &mut Row) {
    if let Some(e) = p.encoder {
        row.encoded.clear();
        e(&row.px, &mut row.encoded);
        row.fresh = true;
    }
}

/// A base line as the speculation filled it, every interval with the
/// forcing `b_in` it was given (the replay keeps those it gives the same:
/// an interval's ends are grid samples, so its fill depends on nothing else).
struct LineSpec {
    y: i32,
    row: Row,
    b_in: Vec<i32>,
    counts: Vec<i32>,
}

/// A band's rows between its base lines as the speculation filled them
/// (`rows[j − 1]` is scanline y + j), column by column with the forcing
/// chain of Radiance's fillscanbar over the speculated base lines.
struct BandSpec {
    rows: Vec<Row>,
    b_in: Vec<i32>,
    counts: Vec<i32>,
}

/// More than the longest interval: a base line's are at most `hstep`
/// (23 pixels at -ps 16, the most [`Sampler::new`] allows), a band's
/// columns `ystep` (11).
const MAX_SPAN: usize = 64;

/// Subdivide an interval again, with forcing `b`, from its ends: of
/// scanline `y` from pixel `x` (`along_x`) or of column `x` from row `y`
/// up. `previous(i)` is the value at interior position `i` when the last
/// fill sampled it (kept; the rest are sampled anew). Returns the count,
/// the interval's values and a bit per position sampled this time.
fn refill(
    ends: (Sample, Sample),
    len: i32,
    (x, y, along_x): (i32, i32, bool),
    b: i32,
    maxdiff: Threshold,
    source: &dyn PixelSource,
    previous: impl Fn(usize) -> Option<Sample>,
) -> (i32, [Sample; MAX_SPAN], u64) {
    let n = len as usize;
    debug_assert!(n < MAX_SPAN, "sample interval of {n} pixels");
    let mut v = [([0f32; 3], 0f32); MAX_SPAN];
    (v[0], v[n]) = ends;
    let mut fetched = 0u64;
    let mut fetch = |px: i32, py: i32| {
        let i = if along_x { px - x } else { py - y } as usize;
        fetched |= 1 << i;
        previous(i).unwrap_or_else(|| source.sample(px, py))
    };
    let count = fill_interval(&mut v[..=n], x, y, along_x, b, maxdiff, &mut fetch);
    (count, v, fetched)
}

/// Fill base line `y` (call parity `odd`) with forcing `forced` in every
/// interval.
fn spec_line(p: &Params, pool: &RowPool, y: i32, odd: bool, forced: i32) -> LineSpec {
    let (w, source) = (p.width, p.source);
    let mut row = pool.take();
    let grid = line_grid(w, p.hstep, odd);
    for &(x, _, _) in &grid {
        row.px[x as usize] = source.sample(x, y);
        set_bit(&mut row.sampled, x as usize, true);
    }
    let mut counts = Vec::with_capacity(grid.len());
    let Row { px, sampled, .. } = &mut row;
    for &(_, start, len) in &grid[1..] {
        let mut fetch = |qx: i32, qy: i32| {
            set_bit(sampled, qx as usize, true);
            source.sample(qx, qy)
        };
        let seg = &mut px[start as usize..=(start + len) as usize];
        counts.push(fill_interval(seg, start, y, true, forced, p.maxdiff, &mut fetch));
    }
    (p.rows_done)(1);
    LineSpec { y, row, b_in: vec![forced; counts.len()], counts }
}

/// Fill the rows between base lines `lo` (scanline y) and `hi` (y + n)
/// column by column as fillscanbar does.
fn spec_band(p: &Params, pool: &RowPool, y: i32, n: usize, lo: &[Sample], hi: &[Sample]) -> BandSpec {
    let mut rows: Vec<Row> = (1..n).map(|_| pool.take()).collect();
    let mut b_in = Vec::with_capacity(p.width as usize);
    let mut counts = Vec::with_capacity(p.width as usize);
    let mut v = vec![([0f32; 3], 0f32); n + 1];
    let mut b = n as i32;
    for x in 0..p.width as usize {
        (v[0], v[n]) = (lo[x], hi[x]);
        let forced = b / 2;
        let mut fetch = |qx: i32, qy: i32| {
            set_bit(&mut rows[(qy - y - 1) as usize].sampled, x, true);
            p.source.sample(qx, qy)
        };
        b = fill_interval(&mut v, x as i32, y, false, forced, p.maxdiff, &mut fetch);
        for (r, s) in rows.iter_mut().zip(&v[1..n]) {
            r.px[x] = *s;
        }
        b_in.push(forced);
        counts.push(b);
    }
    for r in &mut rows {
        encode(p, r);
    }
    (p.rows_done)(n as u64 - 1);
    BandSpec { rows, b_in, counts }
}

/// Radiance's fillscanline decisions for a base line the speculation has
/// filled (call parity `odd`): each interval's forcing from the densities
/// `sd` the line above left (`sampdens`, updated here for the line below);
/// an interval filled with another forcing is filled again, keeping its
/// samples, and the pixels that changed are marked in `changed`.
fn settle_line(p: &Params, spec: &mut LineSpec, odd: bool, density: Option<&mut Vec<i32>>, mut changed: Option<&mut [u64]>) {
    let speculating = changed.is_none();
    let grid = line_grid(p.width, p.hstep, odd);
    let intervals = &grid[1..];
    let LineSpec { y, row, b_in, counts } = spec;
    let y = *y;
    debug_assert_eq!(intervals.len(), b_in.len(), "line {y} filled with the other parity");
    let mut fill = |k: usize, start: i32, len: i32, b: i32| -> i32 {
        if b_in[k] == b {
            return counts[k];
        }
        let s = start as usize;
        let ends = (row.px[s], row.px[s + len as usize]);
        let previous = |i: usize| bit(&row.sampled, s + i).then(|| row.px[s + i]);
        let (count, v, fetched) = refill(ends, len, (start, y, true), b, p.maxdiff, p.source, previous);
        for (i, &value) in v.iter().enumerate().take(len as usize).skip(1) {
            if row.px[s + i] != value {
                row.fresh = false;
                if let Some(c) = changed.as_deref_mut() {
                    set_bit(c, s + i, true);
                }
            }
            row.px[s + i] = value;
            set_bit(&mut row.sampled, s + i, fetched >> i & 1 == 1);
        }
        (b_in[k], counts[k]) = (b, count);
        count
    };
    match density {
        Some(sd) => {
            let mut bl = p.hstep;
            for (k, &(_, start, len)) in intervals.iter().enumerate() {
                // The half-step start can make one interval more than
                // sampdens holds (23 pixels at -ps 4: 5 intervals, 5
                // entries); rpict then reads the byte after its array,
                // which we take as 0, no forcing from that side.
                let b = sd[k].max(sd.get(k + 1).copied().unwrap_or(0));
                let n = fill(k, start, len, b / 2);
                sd[k] = if odd { bl } else { n };
                bl = n;
            }
            if odd {
                sd[intervals.len()] = bl;
            }
        }
        None => {
            let mut b = p.hstep;
            for (k, &(_, start, len)) in intervals.iter().enumerate() {
                b = fill(k, start, len, b / 2);
            }
        }
    }
    // The speculation encodes the settled line (what the replay normally
    // keeps); what the replay changes is left to the writer.
    if speculating && !spec.row.fresh {
        encode(p, &mut spec.row);
    }
}

/// A finished base line and, per pixel, whether it differs from the line
/// the speculation gave the bands beside it.
struct BaseLine {
    row: Row,
    changed: Vec<u64>,
}

/// A finished scanline: its pixels and, when the sampler has an encoder
/// and they are still what it encoded, their encoding.
pub struct Scanline<'r> {
    pub px: &'r [Sample],
    pub encoded: Option<&'r [u8]>,
}

/// Takes finished rows, top row first, and the fraction of the picture done.
pub type Emit<'e> = dyn FnMut(&[Scanline], f64) -> crate::Result<()> + Send + 'e;

/// Appends the output's encoding of a scanline's pixels to the buffer.
pub type Encoder = dyn Fn(&[Sample], &mut Vec<u8>) + Sync;

/// One picture's sampler state.
pub struct Sampler<'a> {
    pub width: i32,
    pub height: i32,
    pub hstep: i32,
    pub ystep: i32,
    pub maxdiff: Threshold,
    pub source: &'a dyn PixelSource,
    /// Calls of the scanline filler (its parity staggers the grid).
    calls: u32,
    /// Previous scanline's subdivision counts per interval (`sampdens`).
    density: Option<Vec<i32>>,
    /// Told how many scanlines were sampled, from whichever thread sampled
    /// them (progress; once per scanline or band, never per pixel).
    rows_done: &'a (dyn Fn(u64) + Sync),
    /// Drawn into every band but the first scanline.
    overlay: Option<&'a dyn BandOverlay>,
    /// Encodes rows for the output where they are made.
    encoder: Option<&'a Encoder>,
}

impl<'a> Sampler<'a> {
    /// `psample` is limited to 1…16 ([`MAX_DIVISIONS`]), as rpict limits it.
    pub fn new(width: i32, height: i32, psample: i32, maxdiff: Threshold, source: &'a dyn PixelSource) -> Sampler<'a> {
        let psample = psample.clamp(1, MAX_DIVISIONS);
        let hstep = (psample * 140 + 49) / 99;
        let ystep = (psample * 99 + 70) / 140;
        let density = (hstep > 2).then(|| vec![hstep; (width / hstep + 2) as usize]);
        Sampler { width, height, hstep, ystep, maxdiff, source, calls: 0, density, rows_done: &|_| {}, overlay: None, encoder: None }
    }

    /// Draw `overlay` into each band as rpict draws its small sources:
    /// every band of ystep scanlines from its base line up, so the first
    /// (top) scanline never, and each base line before the next band is
    /// interpolated from it.
    pub fn with_overlay(mut self, overlay: Option<&'a dyn BandOverlay>) -> Sampler<'a> {
        self.overlay = overlay;
        self
    }

    /// Encode each row for the output with `encoder` in the thread that
    /// made it (while it is in the processor's cache); [`Scanline::encoded`]
    /// has it where the row was not changed afterwards.
    pub fn with_encoder(mut self, encoder: Option<&'a Encoder>) -> Sampler<'a> {
        self.encoder = encoder;
        self
    }

    /// Report sampled scanlines to `rows_done` (which must be cheap: it is
    /// called from the rendering threads); they add up to the height.
    pub fn counting_rows(mut self, rows_done: &'a (dyn Fn(u64) + Sync)) -> Sampler<'a> {
        self.rows_done = rows_done;
        self
    }

    /// What its speculation needs of this sampler.
    fn params(&self) -> Params<'a> {
        Params { width: self.width, hstep: self.hstep, maxdiff: self.maxdiff, source: self.source, rows_done: self.rows_done, encoder: self.encoder }
    }

    /// Fill base line `y` exactly as Radiance's fillscanline decides, from
    /// its speculation (settled with the same densities, so normally kept).
    fn fill_line(&mut self, mut spec: LineSpec) -> BaseLine {
        self.calls += 1;
        let odd = self.calls & 1 == 1;
        let mut changed = vec![0u64; spec.row.sampled.len()];
        let p = self.params();
        settle_line(&p, &mut spec, odd, self.density.as_mut(), Some(&mut changed));
        BaseLine { row: spec.row, changed }
    }

    /// Fill the rows of a band between base lines `lo` (scanline y, just
    /// filled) and `hi` (y + n, finished) column by column as Radiance's
    /// fillscanbar does, from its speculation: a column with the same ends
    /// and forcing is kept, the others filled again.
    fn fill_bar(&self, spec: &mut BandSpec, lo: &BaseLine, hi: &BaseLine, y: i32, n: usize) {
        let mut b = n as i32;
        for x in 0..self.width as usize {
            let forced = b / 2;
            if forced == spec.b_in[x] && !bit(&lo.changed, x) && !bit(&hi.changed, x) {
                b = spec.counts[x];
                continue;
            }
            let rows = &spec.rows;
            let previous = |j: usize| bit(&rows[j - 1].sampled, x).then(|| rows[j - 1].px[x]);
            let ends = (lo.row.px[x], hi.row.px[x]);
            let (count, v, fetched) = refill(ends, n as i32, (x as i32, y, false), forced, self.maxdiff, self.source, previous);
            for (j, r) in spec.rows.iter_mut().enumerate() {
                if r.px[x] != v[j + 1] {
                    r.px[x] = v[j + 1];
                    r.fresh = false;
                }
                set_bit(&mut r.sampled, x, fetched >> (j + 1) & 1 == 1);
            }
            b = count;
        }
    }

    /// Render the picture band by band from the top; `emit` gets each
    /// finished run of rows, top row first, and the fraction done.
    ///
    /// The base lines and bands are sampled speculatively in parallel and
    /// replayed in Radiance's order ([`pipeline`]); each band is emitted
    /// as soon as it is replayed, from whichever thread replays it (so
    /// `emit` must be `Send`).
    pub fn render(&mut self, emit: &mut Emit) -> crate::Result<()> {
        if self.hstep == 1 && self.ystep == 1 {
            return self.render_every_pixel(emit);
        }
        pipeline::render(self, emit)
    }

    /// `-ps 1`: every pixel is a grid sample; compute bands of rows at once.
    fn render_every_pixel(&mut self, emit: &mut Emit) -> crate::Result<()> {
        let (w, h) = (self.width, self.height);
        // Enough rows per band that the threads finish it together (rows
        // differ in cost) and the serial writing between bands is short.
        let band = 64;
        let mut top = h - 1;
        while top >= 0 {
            let n = band.min(top + 1);
            let (source, rows_done, overlay, encoder) = (self.source, self.rows_done, self.overlay, self.encoder);
            let rows: Vec<(Vec<Sample>, Option<Vec<u8>>)> = (0..n)
                .into_par_iter()
                .map(|k| {
                    let y = top - k;
                    let mut row = (0..w).map(|x| source.sample(x, y)).collect();
                    // Each scanline is a band of its own, below the first.
                    if let Some(o) = overlay.filter(|_| y < h - 1) {
                        o.draw(std::slice::from_mut(&mut row), y)?;
                    }
                    let encoded = encoder.map(|e| {
                        let mut out = Vec::new();
                        e(&row, &mut out);
                        out
                    });
                    rows_done(1);
                    Ok((row, encoded))
                })
                .collect::<crate::Result<_>>()?;
            top -= n;
            let lines: Vec<Scanline> = rows.iter().map(|(px, e)| Scanline { px, encoded: e.as_deref() }).collect();
            emit(&lines, (h - 1 - top) as f64 / h as f64)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn run(w: i32, h: i32, ps: i32, f: &(dyn Fn(i32, i32) -> Sample + Sync)) -> Vec<Vec<Sample>> {
        let mut out = Vec::new();
        let mut s = Sampler::new(w, h, ps, Threshold { value: 0.05, depth: false }, &f);
        s.render(&mut |rows, _| {
            out.extend(rows.iter().map(|r| r.px.to_vec()));
            Ok(())
        })
        .unwrap();
        out
    }

    #[test]
    fn widths_with_one_interval_more_than_the_density_array() {
        // 23 pixels at -ps 4 (step 6): the half-step lines have 5
        // intervals; this used to index past the densities.
        for w in [11, 17, 23, 29, 47] {
            let f = |x: i32, y: i32| ([(x * y % 5) as f32, 1.0, 1.0], 1.0);
            assert_eq!(run(w, 9, 4, &f).len(), 9, "width {w}");
        }
    }

    #[test]
    fn every_scanline_is_counted_once() {
        let f = |x: i32, y: i32| ([(x * y % 7) as f32, 1.0, 1.0], 1.0);
        for (h, ps) in [(5, 1), (40, 1), (40, 4), (37, 4), (100, 6), (2, 4), (1, 4)] {
            let rows = AtomicUsize::new(0);
            let count = |n: u64| {
                rows.fetch_add(n as usize, Ordering::Relaxed);
            };
            let mut emitted = 0;
            let mut s = Sampler::new(23, h, ps, Threshold { value: 0.05, depth: false }, &f).counting_rows(&count);
            s.render(&mut |r, _| {
                emitted += r.len();
                Ok(())
            })
            .unwrap();
            assert_eq!(emitted, h as usize, "height {h} -ps {ps}");
            assert_eq!(rows.load(Ordering::Relaxed), h as usize, "height {h} -ps {ps}");
        }
    }

    /// Adds 1000 to the red of every pixel it is given, and notes the bands.
    struct Brighten(std::sync::Mutex<Vec<(i32, usize)>>);

    impl BandOverlay for Brighten {
        fn draw(&self, rows: &mut [Vec<Sample>], y0: i32) -> crate::Result<()> {
            self.0.lock().unwrap().push((y0, rows.len()));
            for p in rows.iter_mut().flatten() {
                p.0[0] += 1000.0;
            }
            Ok(())
        }
    }

    #[test]
    fn overlays_draw_every_scanline_but_the_first_once() {
        let samples = AtomicUsize::new(0);
        let flat = |_x: i32, _y: i32| {
            samples.fetch_add(1, Ordering::Relaxed);
            ([1.0, 1.0, 1.0], 1.0)
        };
        for (h, ps) in [(9, 1), (40, 1), (40, 4), (37, 4), (23, 6)] {
            let mut counts = Vec::new();
            for overlay in [None, Some(Brighten(Default::default()))] {
                samples.store(0, Ordering::Relaxed);
                let mut out = Vec::new();
                let t = Threshold { value: 0.05, depth: false };
                let mut s = Sampler::new(17, h, ps, t, &flat).with_overlay(overlay.as_ref().map(|o| o as &dyn BandOverlay));
                s.render(&mut |rows, _| {
                    out.extend(rows.iter().map(|r| r.px.to_vec()));
                    Ok(())
                })
                .unwrap();
                counts.push(samples.load(Ordering::Relaxed));
                let Some(overlay) = overlay else { continue };
                let mut drawn = vec![0; h as usize];
                for (y0, n) in overlay.0.lock().unwrap().iter() {
                    for y in *y0..*y0 + *n as i32 {
                        drawn[y as usize] += 1;
                    }
                }
                let mut want = vec![1; h as usize];
                want[h as usize - 1] = 0;
                assert_eq!(drawn, want, "height {h} -ps {ps}");
                for (r, row) in out.iter().enumerate() {
                    let red = if r == 0 { 1.0 } else { 1001.0 };
                    assert!(row.iter().all(|p| p.0[0] == red), "height {h} -ps {ps} row {r}: {:?}", row[0]);
                }
            }
            // Each base line is drawn before the band above is filled from
            // it, so that band's columns see different ends and are sampled.
            if ps > 1 {
                assert!(counts[1] > counts[0], "height {h} -ps {ps}: {counts:?} samples");
            }
        }
    }

    /// Radiance's walk (rpict.c's render loop, fillscanline and
    /// fillscanbar) with nothing speculated: what the sampler must give.
    fn serial(w: i32, h: i32, ps: i32, maxdiff: Threshold, f: &dyn Fn(i32, i32) -> Sample, overlay: Option<&dyn BandOverlay>) -> Vec<Vec<Sample>> {
        let hstep = (ps * 140 + 49) / 99;
        let mut ystep = (ps * 99 + 70) / 140;
        let mut density = (hstep > 2).then(|| vec![hstep; (w / hstep + 2) as usize]);
        let mut calls = 0u32;
        let mut fetch = |x: i32, y: i32| f(x, y);
        let mut fill_line = |line: &mut [Sample], y: i32| {
            calls += 1;
            let odd = calls & 1 == 1;
            let grid = line_grid(w, hstep, odd);
            for &(x, _, _) in &grid {
                line[x as usize] = f(x, y);
            }
            let intervals = &grid[1..];
            let mut bl = hstep;
            for (k, &(_, start, len)) in intervals.iter().enumerate() {
                let seg = &mut line[start as usize..=(start + len) as usize];
                match density.as_mut() {
                    Some(sd) => {
                        let b = sd[k].max(sd.get(k + 1).copied().unwrap_or(0));
                        let n = fill_interval(seg, start, y, true, b / 2, maxdiff, &mut fetch);
                        sd[k] = if odd { bl } else { n };
                        bl = n;
                    }
                    None => bl = fill_interval(seg, start, y, true, bl / 2, maxdiff, &mut fetch),
                }
            }
            if let (true, Some(sd)) = (odd, density.as_mut()) {
                sd[intervals.len()] = bl;
            }
        };
        let mut rows = vec![vec![([0f32; 3], 0f32); w as usize]; ystep as usize + 1];
        let mut out = Vec::new();
        fill_line(&mut rows[0], h - 1);
        let mut ypos = h - 1 - ystep;
        while ypos > -ystep {
            if ypos < 0 {
                ystep += ypos;
                ypos = 0;
            }
            let n = ystep as usize;
            rows.swap(0, n);
            fill_line(&mut rows[0], ypos);
            let mut b = ystep;
            let mut v = vec![([0f32; 3], 0f32); n + 1];
            for x in 0..w as usize {
                (v[0], v[n]) = (rows[0][x], rows[n][x]);
                b = fill_interval(&mut v, x as i32, ypos, false, b / 2, maxdiff, &mut |x, y| f(x, y));
                for j in 1..n {
                    rows[j][x] = v[j];
                }
            }
            if let Some(o) = overlay {
                o.draw(&mut rows[..n], ypos).unwrap();
            }
            out.extend(rows[1..=n].iter().rev().cloned());
            ypos -= ystep;
        }
        out.push(rows[0].clone());
        out
    }

    /// A picture with flat areas, ramps, sharp edges and noise.
    fn scene(x: i32, y: i32) -> Sample {
        let hash = |a: i32, b: i32| ((a.wrapping_mul(73_856_093) ^ b.wrapping_mul(19_349_663)) as u32 % 1000) as f32;
        let c = match (x / 9 + y / 7) % 4 {
            0 => [1.0, 1.0, 1.0],
            1 => [1.0 + 0.01 * x as f32, 2.0, 0.5 + 0.02 * y as f32],
            2 => [hash(x, y) + 1.0, 3.0, 3.0],
            _ => [if (x - 2 * y) % 13 < 6 { 5.0 } else { 0.2 }, 1.0, 1.0],
        };
        (c, 1.0 + (x / 11) as f32)
    }

    #[test]
    fn speculation_gives_radiances_pictures_exactly() {
        let t = Threshold { value: 0.05, depth: true };
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            for (w, h) in [(1, 1), (2, 3), (7, 5), (23, 17), (64, 40), (101, 77), (300, 150)] {
                for ps in [2, 3, 4, 6, 16] {
                    let want = serial(w, h, ps, t, &scene, None);
                    let mut got = Vec::new();
                    pool.install(|| {
                        let mut s = Sampler::new(w, h, ps, t, &scene);
                        s.render(&mut |rows, _| {
                            got.extend(rows.iter().map(|r| r.px.to_vec()));
                            Ok(())
                        })
                        .unwrap()
                    });
                    assert_eq!(got.len(), want.len(), "{w}x{h} -ps {ps}, {threads} threads");
                    for (r, (a, b)) in got.iter().zip(&want).enumerate() {
                        assert!(a == b, "{w}x{h} -ps {ps}, {threads} threads: row {r} differs");
                    }
                }
            }
        }
    }

    /// Brightens a diagonal stripe: its base-line changes must reach the
    /// band below, interpolated from them.
    struct Stripe;

    impl BandOverlay for Stripe {
        fn draw(&self, rows: &mut [Vec<Sample>], y0: i32) -> crate::Result<()> {
            for (j, row) in rows.iter_mut().enumerate() {
                for (x, p) in row.iter_mut().enumerate() {
                    if (x as i32 - (y0 + j as i32)).rem_euclid(17) < 3 {
                        p.0[1] += 40.0;
                    }
                }
            }
            Ok(())
        }
    }

    #[test]
    fn overlays_change_what_the_band_below_interpolates() {
        let t = Threshold { value: 0.05, depth: false };
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            for (w, h, ps) in [(64, 40, 4), (101, 77, 6), (50, 31, 2)] {
                let want = serial(w, h, ps, t, &scene, Some(&Stripe));
                let mut got = Vec::new();
                pool.install(|| {
                    let mut s = Sampler::new(w, h, ps, t, &scene).with_overlay(Some(&Stripe));
                    s.render(&mut |rows, _| {
                        got.extend(rows.iter().map(|r| r.px.to_vec()));
                        Ok(())
                    })
                    .unwrap()
                });
                assert!(got == want, "{w}x{h} -ps {ps}, {threads} threads");
            }
        }
    }

    #[test]
    fn every_pixel_at_ps_1() {
        let f = |x: i32, y: i32| ([x as f32, y as f32, 1.0], 1.0);
        let img = run(7, 5, 1, &f);
        assert_eq!(img.len(), 5);
        assert_eq!(img[0][3].0, [3.0, 4.0, 1.0]);
        assert_eq!(img[4][6].0, [6.0, 0.0, 1.0]);
    }

    #[test]
    fn smooth_images_are_interpolated_and_edges_sampled() {
        let calls = AtomicUsize::new(0);
        // A linear ramp: interpolation is exact, few samples needed.
        let ramp = |x: i32, y: i32| {
            calls.fetch_add(1, Ordering::Relaxed);
            ([100.0 + 0.1 * x as f32, 100.0 + 0.1 * y as f32, 1.0], 1.0)
        };
        let img = run(64, 40, 4, &ramp);
        assert_eq!(img.len(), 40);
        let n = calls.load(Ordering::Relaxed);
        assert!(n < 64 * 40 / 3, "{n} samples");
        for (r, row) in img.iter().enumerate() {
            for (x, p) in row.iter().enumerate() {
                let want = [100.0 + 0.1 * x as f32, 100.0 + 0.1 * (39 - r) as f32, 1.0];
                for i in 0..3 {
                    assert!((p.0[i] - want[i]).abs() < 1e-3, "pixel {x},{r}: {:?}", p.0);
                }
            }
        }
        // A sharp edge is found exactly: every pixel on each side is right.
        let edge = |x: i32, _y: i32| if x < 23 { ([1.0; 3], 1.0) } else { ([5.0; 3], 1.0) };
        for row in run(64, 40, 4, &edge) {
            for (x, p) in row.iter().enumerate() {
                assert_eq!(p.0[0], if x < 23 { 1.0 } else { 5.0 }, "x {x}");
            }
        }
    }
}
