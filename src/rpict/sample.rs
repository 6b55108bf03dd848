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
pub(crate) fn big_diff(a: &Col, b: &Col, md: f64) -> bool {
    (0..3).any(|i| {
        let (x, y) = (a[i] as f64, b[i] as f64);
        x - y > md * y || y - x > md * x
    })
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
    let (z0, zl) = (line[0].1 as f64, line[len as usize].1 as f64);
    let depth_differs = maxdiff.depth && 2.0 * (z0 - zl).abs() > maxdiff.value * (z0 + zl);
    let ncut = if b > 0 || depth_differs || big_diff(&line[0].0, &line[len as usize].0, maxdiff.value) {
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
        let z = (zl * ratio) as f32 + (z0 * (1.0 - ratio)) as f32;
        line[half as usize] = (c, z);
        0
    };
    // Halves of one pixel have nothing to fill (no call for them).
    let mut n = ncut;
    if half > 1 {
        n += fill_interval(&mut line[..=half as usize], x, y, along_x, (b - 1) / 2, maxdiff, fetch);
    }
    if len - half > 1 {
        let (nx, ny) = if along_x { (x + half, y) } else { (x, y + half) };
        n += fill_interval(&mut line[half as usize..], nx, ny, along_x, b / 2, maxdiff, fetch);
    }
    n
}

/// Samples already taken for a run of rows (`ylo` … `ylo + rows − 1`).
struct Cache {
    ylo: i32,
    rows: i32,
    width: i32,
    /// The samples, valid where `taken` has their bit.
    data: Vec<Sample>,
    taken: Vec<u64>,
    /// The speculation's base lines: y, the line, each interval's count.
    lines: Vec<(i32, Vec<Sample>, Vec<i32>)>,
    /// The speculation's bands: base y, the two base lines it used, its
    /// columns (column-major, size + 1 per column) and their counts.
    bars: Vec<SpecBar>,
}

/// One band as the speculation filled it.
struct SpecBar {
    y: i32,
    lo: Vec<Sample>,
    hi: Vec<Sample>,
    columns: Vec<Sample>,
    counts: Vec<i32>,
}

impl Cache {
    fn new(ylo: i32, yhi: i32, width: i32) -> Cache {
        Cache { ylo, rows: 0, width, data: Vec::new(), taken: Vec::new(), lines: Vec::new(), bars: Vec::new() }.reset(ylo, yhi, width)
    }

    /// Empty, for rows `ylo` … `yhi`, in the storage this one had: only
    /// the bits are cleared (a fresh megabyte-sized buffer per chunk costs
    /// its page faults, clearing it a pass over it).
    fn reset(mut self, ylo: i32, yhi: i32, width: i32) -> Cache {
        let rows = (yhi - ylo + 1).max(0);
        (self.ylo, self.rows, self.width) = (ylo, rows, width);
        let n = (rows * width) as usize;
        self.data.resize(n, ([0.0; 3], 0.0));
        self.taken.clear();
        self.taken.resize(n.div_ceil(64), 0);
        self.lines.clear();
        self.bars.clear();
        self
    }

    fn index(&self, x: i32, y: i32) -> Option<usize> {
        let r = y - self.ylo;
        (r >= 0 && r < self.rows && x >= 0 && x < self.width).then(|| (r * self.width + x) as usize)
    }

    fn get(&self, x: i32, y: i32) -> Option<Sample> {
        self.index(x, y).filter(|&i| self.taken[i / 64] >> (i % 64) & 1 == 1).map(|i| self.data[i])
    }

    fn put(&mut self, x: i32, y: i32, s: Sample) {
        if let Some(i) = self.index(x, y) {
            self.data[i] = s;
            self.taken[i / 64] |= 1 << (i % 64);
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
}

/// One base line as the speculation filled it: y, the line, the samples
/// taken, each interval's count.
type SpecLine = (i32, Vec<Sample>, Vec<(i32, i32, Sample)>, Vec<i32>);

/// One band's speculation: the samples taken, and its columns.
type SpecBand = (Vec<(i32, i32, Sample)>, Option<SpecBar>);

/// Take, in parallel, the samples the chunk will most likely need: each
/// base line's grid and unforced subdivisions (`lines`: y and call
/// parity), then each band's unforced columns (`bands`: base y, size),
/// the band above the first using the exact line `top`.
///
/// A band's columns are sampled as soon as its two base lines are (by
/// whichever thread finishes the second), so no thread waits for all the
/// lines of the chunk; on one thread, all lines then all bands, in order.
fn prefetch(p: Params, cache: &mut Cache, lines: &[(i32, bool)], bands: &[(i32, i32)], top: Option<(i32, &[Sample])>) -> Option<(i32, Vec<Sample>)> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::OnceLock;
    let (w, source, maxdiff, hstep) = (p.width, p.source, p.maxdiff, p.hstep);
    let line_of = |(y, odd): (i32, bool)| -> SpecLine {
        let mut taken = Vec::new();
        let mut line = vec![([0f32; 3], 0f32); w as usize];
        let grid = line_grid(w, hstep, odd);
        for &(x, _, _) in &grid {
            let s = source.sample(x, y);
            taken.push((x, y, s));
            line[x as usize] = s;
        }
        let mut fetch = |px: i32, py: i32| {
            let s = source.sample(px, py);
            taken.push((px, py, s));
            s
        };
        let mut counts = Vec::with_capacity(grid.len());
        for &(_, start, len) in &grid[1..] {
            let seg = &mut line[start as usize..=(start + len) as usize];
            counts.push(fill_interval(seg, start, y, true, 0, maxdiff, &mut fetch));
        }
        (p.rows_done)(1);
        (y, line, taken, counts)
    };
    let spec_lines: Vec<OnceLock<SpecLine>> = lines.iter().map(|_| OnceLock::new()).collect();
    let spec_bands: Vec<OnceLock<SpecBand>> = bands.iter().map(|_| OnceLock::new()).collect();
    // The line each band needs at y: `top`, or the speculated one.
    let source_line = |y: i32| -> Option<usize> {
        match top {
            Some((ty, _)) if ty == y => None,
            _ => lines.iter().position(|l| l.0 == y),
        }
    };
    let line_at = |y: i32| -> Option<&[Sample]> {
        match top {
            Some((ty, l)) if ty == y => Some(l),
            _ => source_line(y).and_then(|j| spec_lines[j].get()).map(|l| l.1.as_slice()),
        }
    };
    // One band's unforced columns, and the samples they took.
    let bar_of = |y: i32, ysize: i32| -> SpecBand {
        let mut taken = Vec::new();
        let (Some(lo), Some(hi)) = (line_at(y), line_at(y + ysize)) else { return (taken, None) };
        if ysize <= 1 {
            return (taken, None);
        }
        let n = ysize as usize;
        let mut columns = vec![([0f32; 3], 0f32); (n + 1) * w as usize];
        let mut counts = Vec::with_capacity(w as usize);
        let mut fetch = |px: i32, py: i32| {
            let s = source.sample(px, py);
            taken.push((px, py, s));
            s
        };
        for (x, v) in columns.chunks_mut(n + 1).enumerate() {
            v[0] = lo[x];
            v[n] = hi[x];
            counts.push(fill_interval(v, x as i32, y, false, 0, maxdiff, &mut fetch));
        }
        let bar = SpecBar { y, lo: lo.to_vec(), hi: hi.to_vec(), columns, counts };
        (taken, Some(bar))
    };
    let band = |i: usize| {
        let (y, ysize) = bands[i];
        // Each slot is set once, by the one job that fills it.
        let _ = spec_bands[i].set(bar_of(y, ysize));
        // Its base line was counted with the lines.
        (p.rows_done)(ysize as u64 - 1);
    };
    let line = |j: usize| {
        let _ = spec_lines[j].set(line_of(lines[j]));
    };
    if rayon::current_num_threads() <= 1 {
        (0..lines.len()).for_each(line);
        (0..bands.len()).for_each(band);
    } else {
        // Each band's base lines, and what of them is still to be done.
        let needs: Vec<Vec<usize>> = bands
            .iter()
            .map(|&(y, ysize)| {
                let mut d: Vec<usize> = [y, y + ysize].into_iter().filter_map(source_line).collect();
                d.dedup();
                d
            })
            .collect();
        let waiting: Vec<AtomicUsize> = needs.iter().map(|d| AtomicUsize::new(d.len())).collect();
        let (band, line, needs, waiting) = (&band, &line, &needs, &waiting);
        rayon::scope(|s| {
            for i in (0..bands.len()).filter(|&i| needs[i].is_empty()) {
                s.spawn(move |_| band(i));
            }
            for j in 0..lines.len() {
                s.spawn(move |_| {
                    line(j);
                    for i in (0..needs.len()).filter(|&i| needs[i].contains(&j)) {
                        if waiting[i].fetch_sub(1, Ordering::AcqRel) == 1 {
                            band(i);
                        }
                    }
                });
            }
        });
    }
    let spec_lines: Vec<SpecLine> = spec_lines.into_iter().filter_map(OnceLock::into_inner).collect();
    for (_, _, taken, _) in &spec_lines {
        for &(x, y, s) in taken {
            cache.put(x, y, s);
        }
    }
    for (taken, bar) in spec_bands.into_iter().filter_map(OnceLock::into_inner) {
        for &(x, y, s) in &taken {
            cache.put(x, y, s);
        }
        cache.bars.extend(bar);
    }
    let last = spec_lines.iter().min_by_key(|l| l.0).map(|l| (l.0, l.1.clone()));
    cache.lines = spec_lines.into_iter().map(|(y, l, _, c)| (y, l, c)).collect();
    last
}

/// Takes finished rows, top row first, and the fraction of the picture done.
pub type Emit<'e> = dyn FnMut(&[Vec<Sample>], f64) -> crate::Result<()> + Send + 'e;

/// Scanlines of a chunk of bands this many at a time.
const BANDS_PER_CHUNK: usize = 24;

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
}

impl<'a> Sampler<'a> {
    /// `psample` already limited to 1…16.
    pub fn new(width: i32, height: i32, psample: i32, maxdiff: Threshold, source: &'a dyn PixelSource) -> Sampler<'a> {
        let hstep = (psample * 140 + 49) / 99;
        let ystep = (psample * 99 + 70) / 140;
        let density = (hstep > 2).then(|| vec![hstep; (width / hstep + 2) as usize]);
        Sampler { width, height, hstep, ystep, maxdiff, source, calls: 0, density, rows_done: &|_| {}, overlay: None }
    }

    /// Draw `overlay` into each band as rpict draws its small sources:
    /// every band of ystep scanlines from its base line up, so the first
    /// (top) scanline never, and each base line before the next band is
    /// interpolated from it.
    pub fn with_overlay(mut self, overlay: Option<&'a dyn BandOverlay>) -> Sampler<'a> {
        self.overlay = overlay;
        self
    }

    /// Report sampled scanlines to `rows_done` (which must be cheap: it is
    /// called from the rendering threads); they add up to the height.
    pub fn counting_rows(mut self, rows_done: &'a (dyn Fn(u64) + Sync)) -> Sampler<'a> {
        self.rows_done = rows_done;
        self
    }

    /// Fill scanline `y` exactly as Radiance's fillscanline decides,
    /// taking samples from `cache` where it has them.
    fn fill_line(&mut self, cache: &mut Cache, line: &mut [Sample], y: i32) {
        self.calls += 1;
        let odd = self.calls & 1 == 1;
        let source = self.source;
        let spec = cache.lines.iter().position(|l| l.0 == y).map(|k| cache.lines.swap_remove(k));
        let mut fetch = |px: i32, py: i32| {
            cache.get(px, py).unwrap_or_else(|| {
                let s = source.sample(px, py);
                cache.put(px, py, s);
                s
            })
        };
        let grid = line_grid(self.width, self.hstep, odd);
        for &(x, _, _) in &grid {
            line[x as usize] = fetch(x, y);
        }
        let intervals = &grid[1..];
        match self.density.as_mut() {
            Some(sd) => {
                // Each interval's forcing comes from the previous line.
                let mut bl = self.hstep;
                for (k, &(_, start, len)) in intervals.iter().enumerate() {
                    // The half-step start can make one interval more than
                    // sampdens holds (23 pixels at -ps 4: 5 intervals, 5
                    // entries); rpict then reads the byte after its array,
                    // which we take as 0, no forcing from that side.
                    let b = sd[k].max(sd.get(k + 1).copied().unwrap_or(0));
                    let range = start as usize..=(start + len) as usize;
                    let seg = &mut line[range.clone()];
                    // Unforced, with the same ends: the speculation's answer.
                    let same = b / 2 == 0
                        && spec.as_ref().is_some_and(|(_, l, c)| {
                            k < c.len() && l[*range.start()] == seg[0] && l[*range.end()] == seg[len as usize]
                        });
                    let n = match (&spec, same) {
                        (Some((_, l, c)), true) => {
                            seg.copy_from_slice(&l[range]);
                            c[k]
                        }
                        _ => fill_interval(seg, start, y, true, b / 2, self.maxdiff, &mut fetch),
                    };
                    sd[k] = if odd { bl } else { n };
                    bl = n;
                }
                if odd {
                    sd[intervals.len()] = bl;
                }
            }
            None => {
                let mut b = self.hstep;
                for &(_, start, len) in intervals {
                    let seg = &mut line[start as usize..=(start + len) as usize];
                    b = fill_interval(seg, start, y, true, b / 2, self.maxdiff, &mut fetch);
                }
            }
        }
    }

    /// Fill the rows between base lines `rows[0]` (at y) and `rows[ysize]`
    /// column by column (Radiance's fillscanbar).
    fn fill_bar(&self, cache: &mut Cache, rows: &mut [Vec<Sample>], y: i32, ysize: i32) {
        if ysize <= 1 {
            return;
        }
        let n = ysize as usize;
        let source = self.source;
        let spec = cache.bars.iter().position(|b| b.y == y).map(|k| cache.bars.swap_remove(k));
        let mut fetch = |px: i32, py: i32| {
            cache.get(px, py).unwrap_or_else(|| {
                let s = source.sample(px, py);
                cache.put(px, py, s);
                s
            })
        };
        let mut b = ysize;
        let mut v = vec![([0f32; 3], 0f32); n + 1];
        for x in 0..self.width as usize {
            v[0] = rows[0][x];
            v[n] = rows[n][x];
            // Unforced, with the same ends: the speculation's column.
            let reuse = spec.as_ref().filter(|s| b / 2 == 0 && s.lo[x] == v[0] && s.hi[x] == v[n]);
            let column = match reuse {
                Some(s) => {
                    b = s.counts[x];
                    &s.columns[x * (n + 1)..(x + 1) * (n + 1)]
                }
                None => {
                    b = fill_interval(&mut v, x as i32, y, false, b / 2, self.maxdiff, &mut fetch);
                    &v[..]
                }
            };
            for j in 1..n {
                rows[j][x] = column[j];
            }
        }
    }

    /// Render the picture band by band from the top; `emit` gets each
    /// finished run of rows, top row first, and the fraction done.
    ///
    /// Chunks of bands are sampled speculatively in parallel, then replayed
    /// in Radiance's order (which takes the few samples the speculation
    /// missed); the replay of one chunk runs beside the speculation for
    /// the next.
    ///
    /// Each band's rows are emitted as it is replayed, beside the
    /// speculation of the next chunk, so `emit` must be `Send`.
    pub fn render(&mut self, emit: &mut Emit) -> crate::Result<()> {
        let h = self.height;
        if self.hstep == 1 && self.ystep == 1 {
            return self.render_every_pixel(emit);
        }
        // The bands, as rpict walks them: (base line y, band height).
        let mut bands = Vec::new();
        let mut ystep = self.ystep;
        let mut ypos = h - 1 - ystep;
        while ypos > -ystep {
            if ypos < 0 {
                ystep += ypos;
                ypos = 0;
            }
            bands.push((ypos, ystep));
            ypos -= ystep;
        }
        let chunks: Vec<&[(i32, i32)]> = bands.chunks(BANDS_PER_CHUNK).collect();
        let params = Params { width: self.width, hstep: self.hstep, maxdiff: self.maxdiff, source: self.source, rows_done: self.rows_done };
        // Speculation for chunk k: its lines with their call parity.
        let plan = |k: usize| -> (Vec<(i32, bool)>, i32, i32) {
            let mut call = 0u32;
            let mut lines = Vec::new();
            let top = if k == 0 { h - 1 } else { chunks[k - 1].last().map_or(h - 1, |b| b.0) };
            // The first line was call 1; each band's base line one more.
            call += 1 + chunks[..k].iter().map(|c| c.len() as u32).sum::<u32>();
            for &(y, _) in chunks[k] {
                call += 1;
                lines.push((y, call & 1 == 1));
            }
            let ylo = chunks[k].last().map_or(top, |b| b.0);
            (lines, ylo, top)
        };
        let speculate = |k: usize, top_line: Option<(i32, Vec<Sample>)>, spare: Cache| -> (Cache, Option<(i32, Vec<Sample>)>) {
            if k >= chunks.len() {
                return (spare, None);
            }
            let (lines, ylo, top) = plan(k);
            let mut cache = spare.reset(ylo, top, params.width);
            let top_ref = top_line.as_ref().map(|(y, l)| (*y, l.as_slice()));
            let last = prefetch(params, &mut cache, &lines, chunks[k], top_ref);
            (cache, last)
        };
        let w = self.width as usize;
        let mut rows: Vec<Vec<Sample>> = vec![vec![([0.0; 3], 0.0); w]; (self.ystep + 1) as usize];
        // The first line, then each chunk.
        let mut first_cache = Cache::new(h - 1, h - 1, self.width);
        let mut base = std::mem::take(&mut rows[0]);
        // Progress counts each line and band as its speculative sampling
        // (the parallel bulk of the work) finishes, this line first.
        let mut first_line = |cache: &mut Cache, base: &mut [Sample]| {
            prefetch(params, cache, &[(h - 1, true)], &[], None);
            self.fill_line(cache, base, h - 1);
        };
        let mut next = if rayon::current_num_threads() > 1 {
            // Only the first band's columns need the first line: the first
            // chunk's lines are sampled beside it, those columns in the replay.
            let ((), next) = rayon::join(|| first_line(&mut first_cache, &mut base), || speculate(0, None, Cache::new(0, -1, 0)));
            next
        } else {
            // One thread samples in the order of the whole (which -dt's
            // per-thread statistics depend on): this line, then the chunk.
            first_line(&mut first_cache, &mut base);
            speculate(0, Some((h - 1, base.clone())), first_cache)
        };
        rows[0] = base;
        let mut spare = Cache::new(0, -1, 0);
        // Buffers for the rows: each band's are written as soon as it is
        // done (while they are in the processor's cache), then reused, as
        // every row but the base line is overwritten before it is read.
        let mut free: Vec<Vec<Sample>> = Vec::new();
        for k in 0..chunks.len() {
            let (mut cache, last) = std::mem::replace(&mut next, (Cache::new(0, -1, 0), None));
            let chunk = chunks[k];
            let overlay = self.overlay;
            let (emit, free) = (&mut *emit, &mut free);
            let (used, spec) = rayon::join(
                || -> crate::Result<Cache> {
                    let mut band = Vec::new();
                    for &(ypos, ystep) in chunk {
                        rows.swap(0, ystep as usize);
                        let mut base = std::mem::take(&mut rows[0]);
                        self.fill_line(&mut cache, &mut base, ypos);
                        rows[0] = base;
                        self.fill_bar(&mut cache, &mut rows[..=ystep as usize], ypos, ystep);
                        if let Some(o) = overlay {
                            o.draw(&mut rows[..ystep as usize], ypos)?;
                        }
                        for i in (1..=ystep as usize).rev() {
                            let fresh = free.pop().unwrap_or_else(|| vec![([0.0; 3], 0.0); w]);
                            band.push(std::mem::replace(&mut rows[i], fresh));
                        }
                        emit(&band, (h - 1 - ypos) as f64 / h as f64)?;
                        free.append(&mut band);
                    }
                    Ok(cache)
                },
                || speculate(k + 1, last, std::mem::replace(&mut spare, Cache::new(0, -1, 0))),
            );
            (next, spare) = (spec, used?);
        }
        emit(&rows[..1], 1.0)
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
            let (source, rows_done, overlay) = (self.source, self.rows_done, self.overlay);
            let rows: Vec<Vec<Sample>> = (0..n)
                .into_par_iter()
                .map(|k| {
                    let y = top - k;
                    let mut row = (0..w).map(|x| source.sample(x, y)).collect();
                    // Each scanline is a band of its own, below the first.
                    if let Some(o) = overlay.filter(|_| y < h - 1) {
                        o.draw(std::slice::from_mut(&mut row), y)?;
                    }
                    rows_done(1);
                    Ok(row)
                })
                .collect::<crate::Result<_>>()?;
            top -= n;
            emit(&rows, (h - 1 - top) as f64 / h as f64)?;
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
            out.extend_from_slice(rows);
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
                    out.extend_from_slice(rows);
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
