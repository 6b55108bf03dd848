//! Rays cast into the scene so far (Radiance's `nrays`, its calls of
//! localhit), for rpict's progress reports. Each thread adds to its own
//! slot, so counting shares no cache line between threads.

use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

#[repr(align(64))]
struct Slot(AtomicU64);

const SLOTS: usize = 64;

static COUNTS: [Slot; SLOTS] = [const { Slot(AtomicU64::new(0)) }; SLOTS];

/// Count `n` more rays for this thread.
pub fn add(n: u64) {
    let i = rayon::current_thread_index().map_or(0, |i| 1 + i % (SLOTS - 1));
    COUNTS[i].0.fetch_add(n, Relaxed);
}

/// All the rays counted so far, by every thread.
pub fn total() -> u64 {
    COUNTS.iter().map(|s| s.0.load(Relaxed)).sum()
}

#[cfg(test)]
mod tests {
    #[test]
    fn threads_add_up() {
        let before = super::total();
        rayon::scope(|s| {
            for _ in 0..8 {
                s.spawn(|_| (0..1000).for_each(|_| super::add(1)));
            }
        });
        super::add(5);
        // Other tests may cast rays meanwhile: at least ours are there.
        assert!(super::total() >= before + 8005);
    }
}
