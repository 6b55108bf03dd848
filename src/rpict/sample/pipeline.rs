//! rpict's adaptive sampling, in parallel: a picture's base lines and
//! bands as a graph of tasks (speculated fills, then Radiance's decisions
//! replayed in its order), see [`Pipeline`].

use super::{settle_line, spec_band, spec_line, set_bit, Emit, LineSpec, BandSpec, BaseLine, Params, Row, RowPool, Sampler, Scanline};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, RwLock};

/// Bands whose base lines are filled at a time, and how many such chunks
/// may be filled ahead of the one being written.
const BANDS_PER_CHUNK: usize = 12;
const CHUNKS_AHEAD: usize = 2;

/// The replay's state: the sampler (its call count and densities, which
/// decide in Radiance's order), where rows go, the last base line.
struct Replay<'s, 'a, 'e> {
    sampler: &'s mut Sampler<'a>,
    emit: &'s mut Emit<'e>,
    prev: Option<BaseLine>,
    error: Option<crate::Error>,
}

/// One picture's adaptive sampling as a graph of tasks over its base lines
/// (`lines`: y, call parity, forcing; the first scanline, then each band's
/// base line) and bands (`bands`: base y, size; band b lies between lines
/// b + 1 and b):
///
/// * fill line j: its grid and intervals with the forcing guessed (a chunk
///   of bands' lines at a time, a few chunks ahead of the writing);
/// * settle line j, once filled and line j − 1 settled: Radiance's forcing
///   from the densities line j − 1 left (cheap where the guess was right);
/// * fill band b's columns once line b + 1 is settled;
/// * replay band b, once bands b and b + 1 are filled and band b − 1
///   replayed: Radiance's decisions again, in its order, keeping what the
///   speculation got right (normally everything), then the overlay, then
///   the rows are emitted.
///
/// Each step is run by whichever thread completes its last prerequisite,
/// and goes on down the chain while the next is ready, so no thread waits
/// while there is work within the window.
struct Pipeline<'s, 'a, 'e> {
    p: Params<'a>,
    pool: RowPool,
    lines: Vec<(i32, bool, i32)>,
    bands: Vec<(i32, i32)>,
    filled: Vec<Mutex<Option<LineSpec>>>,
    settled: Vec<RwLock<Option<LineSpec>>>,
    spec_bands: Vec<Mutex<Option<BandSpec>>>,
    /// Prerequisites still missing for settling each line and replaying
    /// each band.
    settle_wait: Vec<AtomicUsize>,
    replay_wait: Vec<AtomicUsize>,
    /// The densities the last settled line left (`sampdens`).
    density: Mutex<Option<Vec<i32>>>,
    replay: Mutex<Replay<'s, 'a, 'e>>,
    /// Set when the replay fails: the remaining tasks do nothing.
    stop: AtomicBool,
}

fn scanlines(rows: &[Row]) -> Vec<Scanline<'_>> {
    rows.iter().map(|r| Scanline { px: &r.px, encoded: r.fresh.then_some(&r.encoded[..]) }).collect()
}

/// The error for a step whose prerequisite is missing: a bug in the
/// scheduling, reported rather than a panic (the program name is added
/// when it is printed).
fn lost(what: &str) -> crate::Error {
    crate::Error::user(format!("adaptive sampling lost a {what} (a bug)"))
}

fn locked<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl<'s, 'a, 'e> Pipeline<'s, 'a, 'e> {
    /// Lines of chunk k (the first chunk also has the first scanline).
    fn chunk_lines(&self, k: usize) -> std::ops::Range<usize> {
        let start = if k == 0 { 0 } else { k * BANDS_PER_CHUNK + 1 };
        start.min(self.lines.len())..((k + 1) * BANDS_PER_CHUNK + 1).min(self.lines.len())
    }

    fn spawn_fills<'x>(&'x self, k: usize, s: &rayon::ScopeFifo<'x>) {
        for j in self.chunk_lines(k) {
            s.spawn_fifo(move |s| self.fill(j, s));
        }
    }

    fn fill<'x>(&'x self, j: usize, s: &rayon::ScopeFifo<'x>) {
        if self.stop.load(Ordering::Relaxed) {
            return;
        }
        let (y, odd, forced) = self.lines[j];
        *locked(&self.filled[j]) = Some(spec_line(&self.p, &self.pool, y, odd, forced));
        if self.settle_wait[j].fetch_sub(1, Ordering::AcqRel) == 1 {
            self.settle_from(j, s);
        }
    }

    /// Settle line j and the lines after it that are filled, in order,
    /// spawning the band above each; the line after the last it settles is
    /// not yet filled, and whichever thread fills it goes on from there.
    fn settle_from<'x>(&'x self, mut j: usize, s: &rayon::ScopeFifo<'x>) {
        loop {
            if let Some(mut spec) = locked(&self.filled[j]).take() {
                let mut sd = locked(&self.density);
                settle_line(&self.p, &mut spec, self.lines[j].1, sd.as_mut(), None);
                *self.settled[j].write().unwrap_or_else(|e| e.into_inner()) = Some(spec);
            }
            if j >= 1 {
                s.spawn_fifo(move |s| self.band(j - 1, s));
            }
            j += 1;
            if j >= self.lines.len() || self.settle_wait[j].fetch_sub(1, Ordering::AcqRel) != 1 {
                break;
            }
        }
    }

    fn band<'x>(&'x self, b: usize, s: &rayon::ScopeFifo<'x>) {
        if self.stop.load(Ordering::Relaxed) {
            return;
        }
        let (y, n) = self.bands[b];
        let lo = self.settled[b + 1].read().unwrap_or_else(|e| e.into_inner());
        let hi = self.settled[b].read().unwrap_or_else(|e| e.into_inner());
        if let (Some(lo), Some(hi)) = (lo.as_ref(), hi.as_ref()) {
            let spec = spec_band(&self.p, &self.pool, y, n.max(1) as usize, &lo.row.px, &hi.row.px);
            *locked(&self.spec_bands[b]) = Some(spec);
        }
        drop((lo, hi));
        // Band b is needed by the replays of b and of b − 1 (b's replay
        // also waits for b − 1's, so it cannot be the one made ready here
        // unless b is the first).
        let own = self.replay_wait[b].fetch_sub(1, Ordering::AcqRel) == 1;
        let above = b > 0 && self.replay_wait[b - 1].fetch_sub(1, Ordering::AcqRel) == 1;
        if above {
            self.replay_from(b - 1, s);
        } else if own {
            self.replay_from(b, s);
        }
    }

    /// Replay band b and those after it whose prerequisites are done.
    fn replay_from<'x>(&'x self, mut b: usize, s: &rayon::ScopeFifo<'x>) {
        let mut guard = locked(&self.replay);
        let r = &mut *guard;
        loop {
            if self.stop.load(Ordering::Relaxed) {
                return;
            }
            if let Err(e) = self.replay_band(r, b) {
                r.error = Some(e);
                self.stop.store(true, Ordering::Relaxed);
                return;
            }
            if (b + 1).is_multiple_of(BANDS_PER_CHUNK) {
                self.spawn_fills((b + 1) / BANDS_PER_CHUNK + CHUNKS_AHEAD, s);
            }
            b += 1;
            if b >= self.bands.len() || self.replay_wait[b].fetch_sub(1, Ordering::AcqRel) != 1 {
                return;
            }
        }
    }

    fn take_settled(&self, j: usize) -> crate::Result<LineSpec> {
        let line = self.settled[j].write().unwrap_or_else(|e| e.into_inner()).take();
        line.ok_or_else(|| lost("scanline"))
    }

    /// Band b in Radiance's order: its base line, its columns, the overlay,
    /// then the rows from the base line above down are emitted.
    fn replay_band(&self, r: &mut Replay, b: usize) -> crate::Result<()> {
        if r.prev.is_none() {
            r.prev = Some(r.sampler.fill_line(self.take_settled(0)?));
        }
        let (y, n) = self.bands[b];
        let mut lo = r.sampler.fill_line(self.take_settled(b + 1)?);
        let hi = r.prev.take().ok_or_else(|| lost("scanline"))?;
        let mut band = locked(&self.spec_bands[b]).take().ok_or_else(|| lost("band"))?;
        let n = n as usize;
        if n > 1 {
            r.sampler.fill_bar(&mut band, &lo, &hi, y, n);
        }
        if let Some(o) = r.sampler.overlay {
            // Scanlines y … y + n − 1; the base line's changes count for
            // the band below, interpolated from it.
            let before = lo.row.px.clone();
            let mut rows = vec![std::mem::take(&mut lo.row.px)];
            rows.extend(band.rows.iter_mut().map(|r| std::mem::take(&mut r.px)));
            let drawn = o.draw(&mut rows, y);
            let mut rows = rows.into_iter();
            lo.row.px = rows.next().unwrap_or_default();
            for (r, px) in band.rows.iter_mut().zip(rows) {
                r.px = px;
            }
            drawn?;
            lo.row.fresh = false;
            for r in &mut band.rows {
                r.fresh = false;
            }
            for (x, (a, b)) in before.iter().zip(&lo.row.px).enumerate() {
                if a != b {
                    set_bit(&mut lo.changed, x, true);
                }
            }
        }
        let h = r.sampler.height;
        let mut rows = vec![hi.row];
        rows.extend(band.rows.into_iter().rev());
        let emitted = (r.emit)(&scanlines(&rows), (h - 1 - y) as f64 / h as f64);
        self.pool.give(rows);
        emitted?;
        r.prev = Some(lo);
        Ok(())
    }
}


/// Sample the picture of `sampler` (at -ps 2 and above) with its pipeline.
pub(super) fn render(sampler: &mut Sampler, emit: &mut Emit) -> crate::Result<()> {
    let h = sampler.height;
    if h <= 0 {
        return Ok(());
    }
    // The bands, as rpict walks them: (base line y, band height).
    let mut bands = Vec::new();
    let mut ystep = sampler.ystep;
    let mut ypos = h - 1 - ystep;
    while ypos > -ystep {
        if ypos < 0 {
            ystep += ypos;
            ypos = 0;
        }
        bands.push((ypos, ystep));
        ypos -= ystep;
    }
    // The first line is call 1 and forced everywhere by the initial
    // densities; each band's base line is speculated unforced.
    let mut lines = vec![(h - 1, true, sampler.hstep / 2)];
    lines.extend(bands.iter().zip(2u32..).map(|(&(y, _), call)| (y, call & 1 == 1, 0)));
    let nb = bands.len();
    let p = sampler.params();
    let density = sampler.density.clone();
    let pipe = Pipeline {
        p,
        pool: RowPool { width: sampler.width.max(0) as usize, free: Mutex::new(Vec::new()) },
        filled: lines.iter().map(|_| Mutex::new(None)).collect(),
        settled: lines.iter().map(|_| RwLock::new(None)).collect(),
        spec_bands: bands.iter().map(|_| Mutex::new(None)).collect(),
        settle_wait: (0..lines.len()).map(|j| AtomicUsize::new(if j == 0 { 1 } else { 2 })).collect(),
        // Band b's replay waits for bands b and b + 1 and replay b − 1.
        replay_wait: (0..nb).map(|b| AtomicUsize::new(1 + usize::from(b + 1 < nb) + usize::from(b > 0))).collect(),
        density: Mutex::new(density),
        replay: Mutex::new(Replay { sampler, emit, prev: None, error: None }),
        stop: AtomicBool::new(false),
        lines,
        bands,
    };
    rayon::scope_fifo(|s| {
        for k in 0..=CHUNKS_AHEAD {
            pipe.spawn_fills(k, s);
        }
    });
    let Pipeline { replay, settled, .. } = pipe;
    let Replay { sampler, emit, prev, error } = replay.into_inner().unwrap_or_else(|e| e.into_inner());
    if let Some(e) = error {
        return Err(e);
    }
    // The last base line (or the only one, with no bands).
    let last = match prev {
        Some(l) => l,
        None => match settled.into_iter().next().and_then(|l| l.into_inner().ok().flatten()) {
            Some(first) => sampler.fill_line(first),
            None => return Err(lost("scanline")),
        },
    };
    emit(&scanlines(std::slice::from_ref(&last.row)), 1.0)
}
