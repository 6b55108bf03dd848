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

/// Radiance's `bigdiff`: does any channel differ by more than `md` relatively?
fn big_diff(a: &Col, b: &Col, md: f64) -> bool {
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
fn fill_interval(
    line: &mut [Sample],
    x: i32,
    y: i32,
    along_x: bool,
    b: i32,
    maxdiff: Threshold,
    fetch: &mut dyn FnMut(i32, i32) -> Sample,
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
    let (lo, hi) = line.split_at_mut(half as usize);
    let mut first: Vec<Sample> = lo.to_vec();
    first.push(hi[0]);
    let n1 = fill_interval(&mut first, x, y, along_x, (b - 1) / 2, maxdiff, fetch);
    lo.copy_from_slice(&first[..half as usize]);
    let (nx, ny) = if along_x { (x + half, y) } else { (x, y + half) };
    let n2 = fill_interval(hi, nx, ny, along_x, b / 2, maxdiff, fetch);
    ncut + n1 + n2
}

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
}

impl<'a> Sampler<'a> {
    /// `psample` already limited to 1…16.
    pub fn new(width: i32, height: i32, psample: i32, maxdiff: Threshold, source: &'a dyn PixelSource) -> Sampler<'a> {
        let hstep = (psample * 140 + 49) / 99;
        let ystep = (psample * 99 + 70) / 140;
        let density = (hstep > 2).then(|| vec![hstep; (width / hstep + 2) as usize]);
        Sampler { width, height, hstep, ystep, maxdiff, source, calls: 0, density }
    }

    /// Fill scanline `y` (Radiance's fillscanline).
    fn fill_line(&mut self, line: &mut [Sample], y: i32) {
        self.calls += 1;
        let odd = self.calls & 1 == 1;
        let xres = self.width;
        let mut xstep = self.hstep;
        // The grid: pixel 0, then every xstep from a staggered start, the
        // last one moved to the end of the line.
        let mut grid = vec![(0, 0, xstep)]; // (pixel, interval start, interval length)
        let mut i = if odd { xstep } else { xstep / 2 };
        while i < xres - 1 + xstep {
            if i >= xres {
                xstep += xres - 1 - i;
                i = xres - 1;
            }
            let start = if i <= xstep { 0 } else { i - xstep };
            grid.push((i, start, i - start));
            i += xstep;
        }
        let values: Vec<Sample> = grid.par_iter().map(|&(x, _, _)| self.source.sample(x, y)).collect();
        for (&(x, _, _), &v) in grid.iter().zip(&values) {
            line[x as usize] = v;
        }
        let intervals = &grid[1..];
        let maxdiff = self.maxdiff;
        let source = self.source;
        match self.density.as_mut() {
            Some(sd) => {
                // Every interval's forcing comes from the previous line.
                let forced: Vec<i32> = (0..intervals.len()).map(|k| sd[k].max(sd[k + 1])).collect();
                let results: Vec<(Vec<Sample>, i32)> = intervals
                    .par_iter()
                    .zip(forced.par_iter())
                    .map(|(&(_, start, len), &b)| {
                        let mut seg = line[start as usize..=(start + len) as usize].to_vec();
                        let mut fetch = |px: i32, py: i32| source.sample(px, py);
                        let n = fill_interval(&mut seg, start, y, true, b / 2, maxdiff, &mut fetch);
                        (seg, n)
                    })
                    .collect();
                let mut bl = self.hstep;
                for (k, (&(_, start, _), (seg, n))) in intervals.iter().zip(results).enumerate() {
                    line[start as usize..start as usize + seg.len()].copy_from_slice(&seg);
                    sd[k] = if odd { bl } else { n };
                    bl = n;
                }
                if odd {
                    sd[intervals.len()] = bl;
                }
            }
            None => {
                // Steps of one or two pixels: nothing to subdivide but
                // Radiance's chain of counts, kept for fidelity.
                let mut b = self.hstep;
                for &(_, start, len) in intervals {
                    let seg = &mut line[start as usize..=(start + len) as usize];
                    let mut fetch = |px: i32, py: i32| source.sample(px, py);
                    b = fill_interval(seg, start, y, true, b / 2, maxdiff, &mut fetch);
                }
            }
        }
    }

    /// Fill the rows between base lines `rows[0]` (at y) and `rows[ysize]`
    /// column by column (Radiance's fillscanbar).
    fn fill_bar(&self, rows: &mut [Vec<Sample>], y: i32, ysize: i32) {
        if ysize <= 1 {
            return;
        }
        let n = ysize as usize;
        let maxdiff = self.maxdiff;
        let source = self.source;
        let (bottom, top) = (rows[0].clone(), rows[n].clone());
        let column = |x: usize| -> Vec<Sample> {
            let mut v = vec![bottom[x]; n + 1];
            v[n] = top[x];
            v
        };
        // Unforced, in parallel; remember what each sampled.
        let speculative: Vec<(Vec<Sample>, i32, Vec<Option<Sample>>)> = (0..self.width as usize)
            .into_par_iter()
            .map(|x| {
                let mut v = column(x);
                let mut taken = vec![None; n + 1];
                let mut fetch = |px: i32, py: i32| {
                    let s = source.sample(px, py);
                    taken[(py - y) as usize] = Some(s);
                    s
                };
                let cut = fill_interval(&mut v, x as i32, y, false, 0, maxdiff, &mut fetch);
                (v, cut, taken)
            })
            .collect();
        let mut b = ysize;
        for (x, (spec, cut, taken)) in speculative.into_iter().enumerate() {
            let (v, ncut) = if b / 2 == 0 {
                (spec, cut)
            } else {
                let mut v = column(x);
                let mut fetch = |px: i32, py: i32| taken[(py - y) as usize].unwrap_or_else(|| source.sample(px, py));
                let c = fill_interval(&mut v, x as i32, y, false, b / 2, maxdiff, &mut fetch);
                (v, c)
            };
            b = ncut;
            for j in 1..n {
                rows[j][x] = v[j];
            }
        }
    }

    /// Render the picture band by band from the top; `emit` gets each
    /// finished run of rows, top row first, and the fraction done.
    pub fn render(&mut self, emit: &mut dyn FnMut(&[Vec<Sample>], f64) -> crate::Result<()>) -> crate::Result<()> {
        let (w, h) = (self.width as usize, self.height);
        if self.hstep == 1 && self.ystep == 1 {
            return self.render_every_pixel(emit);
        }
        let mut ystep = self.ystep;
        let mut rows: Vec<Vec<Sample>> = vec![vec![([0.0; 3], 0.0); w]; (ystep + 1) as usize];
        let mut ypos = h - 1;
        let mut base = std::mem::take(&mut rows[0]);
        self.fill_line(&mut base, ypos);
        rows[0] = base;
        ypos -= ystep;
        while ypos > -ystep {
            if ypos < 0 {
                ystep += ypos;
                ypos = 0;
            }
            rows.swap(0, ystep as usize);
            let mut base = std::mem::take(&mut rows[0]);
            self.fill_line(&mut base, ypos);
            rows[0] = base;
            self.fill_bar(&mut rows[..=ystep as usize], ypos, ystep);
            let band: Vec<Vec<Sample>> = (1..=ystep as usize).rev().map(|i| rows[i].clone()).collect();
            emit(&band, (h - 1 - ypos) as f64 / h as f64)?;
            ypos -= ystep;
        }
        emit(&rows[..1], 1.0)
    }

    /// `-ps 1`: every pixel is a grid sample; compute bands of rows at once.
    fn render_every_pixel(&mut self, emit: &mut dyn FnMut(&[Vec<Sample>], f64) -> crate::Result<()>) -> crate::Result<()> {
        let (w, h) = (self.width, self.height);
        let band = 8;
        let mut top = h - 1;
        while top >= 0 {
            let n = band.min(top + 1);
            let source = self.source;
            let rows: Vec<Vec<Sample>> = (0..n)
                .into_par_iter()
                .map(|k| (0..w).map(|x| source.sample(x, top - k)).collect())
                .collect();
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
