//! rpict's progress on stderr: Radiance's `-t` report lines, or, with no
//! `-t` and stderr a terminal, a bar of the scanlines done; silent in pipes
//! and files (`rtrace-rpict-cli.md` §5.5).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::{Duration, SystemTime};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// What stderr shows while a picture renders.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// `-t N`: a report line every N seconds and at the start and end of
    /// each frame, as rpict's `report()`; never the bar as well.
    Reports { interval: i32 },
    /// No `-t`, stderr a terminal: a bar.
    Bar,
    /// No `-t`, stderr a pipe or file: nothing (as rpict).
    Silent,
}

impl Mode {
    /// The choice from `-t` and whether stderr is a terminal.
    pub fn choose(report_interval: i32, stderr_is_terminal: bool) -> Mode {
        if report_interval > 0 {
            Mode::Reports { interval: report_interval }
        } else if stderr_is_terminal {
            Mode::Bar
        } else {
            Mode::Silent
        }
    }
}

/// Whether file descriptor 2 is a terminal (after any `-e` redirection).
pub fn stderr_is_terminal() -> bool {
    // SAFETY: isatty only inspects the descriptor.
    unsafe { libc::isatty(2) == 1 }
}

/// Seconds since the epoch, as C `time()` gives them: rpict's report
/// times are whole-second differences of these.
fn time_now() -> i64 {
    SystemTime::now().duration_since(SystemTime::UNIX_EPOCH).map_or(0, |d| d.as_secs() as i64)
}

/// The `-t` report state over the whole run, as rpict keeps it: the start
/// time is the program's, the ray count goes on across frames.
pub struct Progress {
    pub mode: Mode,
    last: i64,
}

/// The percentage done that the last report had, or would have had.
static PCT_DONE: AtomicU64 = AtomicU64::new(0);

/// The program's start, as rpict's `tstart` (set by the first [`Progress`]).
static START: std::sync::OnceLock<i64> = std::sync::OnceLock::new();

/// Print a report line: `N rays, P% after Uu Ss Rr hours on HOST (PID n)`,
/// N the rays cast so far, R whole seconds since the start.
fn print_report(pct: f64, now: i64) {
    let start = *START.get_or_init(|| now);
    let (u, s) = cpu_times();
    eprintln!(
        "{}: {} rays, {:4.2}% after {:.3}u {:.3}s {:.3}r hours on {} (PID {})",
        crate::error::progname(),
        crate::render::ray_count::total(),
        pct,
        u / 3600.0,
        s / 3600.0,
        (now - start) as f64 / 3600.0,
        hostname(),
        std::process::id()
    );
}

/// rpict's report after a fatal error (its `quit`): the rays so far and
/// the percentage of the frame done, whether or not `-t` was given.
pub fn report_after_error() {
    print_report(f64::from_bits(PCT_DONE.load(Ordering::Relaxed)), time_now());
}

impl Progress {
    pub fn new(report_interval: i32) -> Progress {
        let now = time_now();
        START.get_or_init(|| now);
        Progress { mode: Mode::choose(report_interval, stderr_is_terminal()), last: now }
    }

    /// Print a report line.
    fn report(&mut self, pct: f64) {
        self.last = time_now();
        print_report(pct, self.last);
    }

    /// A frame starts with `pct` already done (after a recovery).
    pub fn begin(&mut self, pct: f64) {
        PCT_DONE.store(pct.to_bits(), Ordering::Relaxed);
        if let Mode::Reports { .. } = self.mode {
            self.report(pct);
        }
    }

    /// Rows were written: report if `-t` seconds have passed since the last.
    pub fn update(&mut self, pct: f64) {
        PCT_DONE.store(pct.to_bits(), Ordering::Relaxed);
        if let Mode::Reports { interval } = self.mode
            && time_now() >= self.last + interval as i64
        {
            self.report(pct);
        }
    }

    /// The frame is done.
    pub fn end(&mut self) {
        PCT_DONE.store(100f64.to_bits(), Ordering::Relaxed);
        if let Mode::Reports { .. } = self.mode {
            self.report(100.0);
        }
    }
}

/// Scanlines finished, counted by the rendering threads: one relaxed add
/// per scanline or band, never per pixel and never a lock.
#[derive(Default)]
pub struct Rows(AtomicU64);

impl Rows {
    pub fn add(&self, n: u64) {
        self.0.fetch_add(n, Ordering::Relaxed);
    }

    pub fn get(&self) -> u64 {
        self.0.load(Ordering::Relaxed)
    }
}

/// How often the bar is redrawn.
const BAR_PERIOD: Duration = Duration::from_millis(250);

/// Run `render` while, in [`Mode::Bar`], a bar of `done + rows` out of
/// `total` scanlines is redrawn from its own thread every [`BAR_PERIOD`];
/// the bar is cleared when `render` returns. Other modes just run it.
pub fn with_bar<R>(mode: Mode, label: &str, total: u64, done: u64, rows: &Rows, render: impl FnOnce() -> R) -> R {
    if mode != Mode::Bar {
        return render();
    }
    let style = ProgressStyle::with_template("{prefix}[{bar:40}] {pos}/{len} scanlines, {elapsed} (eta {eta})")
        .map(|s| s.progress_chars("=> "))
        .unwrap_or_else(|_| ProgressStyle::default_bar());
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr_with_hz(4))
        .with_style(style)
        .with_prefix(format!("{}: {label}", crate::error::progname()))
        .with_position(done);
    let (stop, stopped) = mpsc::channel::<()>();
    let result = std::thread::scope(|s| {
        let bar = &bar;
        s.spawn(move || {
            while let Err(mpsc::RecvTimeoutError::Timeout) = stopped.recv_timeout(BAR_PERIOD) {
                bar.set_position(done + rows.get());
            }
        });
        let r = render();
        drop(stop);
        r
    });
    bar.finish_and_clear();
    result
}

fn cpu_times() -> (f64, f64) {
    let mut total = (0.0, 0.0);
    // rpict adds its children's times (RUSAGE_CHILDREN) to its own.
    for who in [libc::RUSAGE_SELF, libc::RUSAGE_CHILDREN] {
        // SAFETY: getrusage writes only into the struct we pass.
        unsafe {
            let mut ru: libc::rusage = std::mem::zeroed();
            if libc::getrusage(who, &mut ru) == 0 {
                let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
                total.0 += t(ru.ru_utime);
                total.1 += t(ru.ru_stime);
            }
        }
    }
    total
}

fn hostname() -> String {
    let mut buf = [0u8; 256];
    // SAFETY: gethostname writes at most buf.len() bytes.
    if unsafe { libc::gethostname(buf.as_mut_ptr() as *mut libc::c_char, buf.len()) } != 0 {
        return "localhost".to_string();
    }
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    String::from_utf8_lossy(&buf[..end]).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_with_t_a_bar_only_on_a_terminal() {
        // -t always gives Radiance's report lines, terminal or not, never the bar.
        assert_eq!(Mode::choose(5, true), Mode::Reports { interval: 5 });
        assert_eq!(Mode::choose(1, false), Mode::Reports { interval: 1 });
        // No -t: the bar on a terminal, silence in pipes and files.
        assert_eq!(Mode::choose(0, true), Mode::Bar);
        assert_eq!(Mode::choose(0, false), Mode::Silent);
        // rpict takes -t 0 and negative values as "no reports".
        assert_eq!(Mode::choose(-3, true), Mode::Bar);
        assert_eq!(Mode::choose(-3, false), Mode::Silent);
    }

    #[test]
    fn rows_count_across_threads() {
        let rows = Rows::default();
        std::thread::scope(|s| {
            for _ in 0..4 {
                s.spawn(|| (0..250).for_each(|_| rows.add(1)));
            }
        });
        assert_eq!(rows.get(), 1000);
    }

    #[test]
    fn with_bar_runs_the_render_in_every_mode() {
        let rows = Rows::default();
        for mode in [Mode::Silent, Mode::Reports { interval: 1 }, Mode::Bar] {
            let got = with_bar(mode, "", 10, 2, &rows, || {
                rows.add(8);
                42
            });
            assert_eq!(got, 42, "{mode:?}");
        }
        assert_eq!(rows.get(), 24);
    }
}
