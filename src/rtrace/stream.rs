//! Ordered, multi-threaded streaming of rays: a reader thread, rayon
//! workers, and a writer that emits answers strictly in input order
//! (`rtrace-rpict-cli.md` §3.1, §3.4).
//!
//! Each answer is written as soon as it and all before it are done; the
//! writer flushes whenever nothing further is ready, so a client may send
//! one ray and wait for its answer. Memory is bounded: at most `window`
//! rays are read but not yet written.

use std::collections::BTreeMap;
use std::io::{self, Write};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::sync::mpsc::{Receiver, RecvError, SyncSender, TryRecvError, channel, sync_channel};

use crate::render::{RayRecord, RayTracer, Request};
use crate::{Error, Result, Vec3};

use super::input::{Input, InputFormat, RayInput, RayReader};
use super::output::RecordWriter;

/// How a run streams: formats, request, limits.
#[derive(Clone, Debug)]
pub struct StreamPlan {
    pub input_format: InputFormat,
    pub writer: RecordWriter,
    pub request: Request,
    /// `-x`, `-y` (§3.4).
    pub x_resolution: i32,
    pub y_resolution: i32,
    /// Worker threads.
    pub threads: usize,
}

impl StreamPlan {
    /// Records to process before stopping (`None`: to end of input).
    fn record_limit(&self) -> Option<u64> {
        let (x, y) = (self.x_resolution as i64, self.y_resolution as i64);
        let n = if x > 1 { x.saturating_mul(y) } else { y };
        // Radiance converts to unsigned: a negative count never runs out.
        (n > 0).then_some(n as u64)
    }

    /// Radiance's flush interval: every `x` rays unless a picture is made.
    fn flush_interval(&self) -> i64 {
        if self.y_resolution == 0 || self.x_resolution <= 1 {
            self.x_resolution as i64
        } else {
            0
        }
    }

    fn is_picture(&self) -> bool {
        self.x_resolution > 0 && self.y_resolution > 0
    }
}

/// A batch's answers, in input order, with the formatted bytes of all its rays.
struct Batch {
    bytes: Vec<u8>,
    answers: Vec<Answer>,
}

/// One answer, in input order.
enum Answer {
    /// A traced ray: where its formatted bytes end in the batch's, and its
    /// record's origin/direction.
    Ray(usize, Vec3, Vec3),
    /// A zero-direction flush request.
    Flush,
    /// End of input; `early` when `-y` asked for more.
    End { early: bool },
    /// Input that could not be read (after all rays before it).
    Failed(Error),
}

/// Most rays handed to one worker job: enough to amortise the hand-off.
const BATCH: usize = 512;
/// Rays in a job until the first jobs tell what a ray costs.
const FIRST_BATCH: usize = 16;
/// Aim for jobs of about this many nanoseconds, so that expensive rays
/// (-ab) still keep all cores busy to the end.
const JOB_NANOS: u64 = 2_000_000;

/// How many rays the next job gets, from the running mean cost of a ray.
fn batch_size(cost: &AtomicU64) -> usize {
    match cost.load(Relaxed) {
        0 => FIRST_BATCH,
        ns => ((JOB_NANOS / ns) as usize).clamp(1, BATCH),
    }
}

/// Fold a job's cost per ray into the running mean.
fn record_cost(cost: &AtomicU64, rays: usize, elapsed: std::time::Duration) {
    if rays == 0 {
        return;
    }
    let per_ray = (elapsed.as_nanos() as u64 / rays as u64).max(1);
    let old = cost.load(Relaxed);
    cost.store(if old == 0 { per_ray } else { (old * 3 + per_ray) / 4 }, Relaxed);
}

/// Trace every input ray with `tracer`, writing answers to `out` in order.
/// A closed output (broken pipe) ends quietly with `Ok`.
pub fn stream_rays(
    plan: &StreamPlan,
    input: Box<dyn RayInput>,
    out: &mut dyn Write,
    tracer: &'static dyn RayTracer,
) -> Result<()> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.threads)
        .build()
        .map_err(|e| Error::system(format!("cannot start threads: {e}")))?;
    let window = plan.threads * 4;
    let (answers_tx, answers) = channel::<(u64, Batch)>();
    let (permits_tx, permits) = sync_channel::<()>(window);
    let reader_plan = plan.clone();
    std::thread::Builder::new()
        .name("rtrace-input".into())
        .spawn(move || read_rays(reader_plan, input, tracer, pool, answers_tx, permits_tx))
        .map_err(|e| Error::system(format!("cannot start input thread: {e}")))?;
    match write_answers(plan, out, tracer, &answers, &permits) {
        Err(WriteStop::Pipe) => Ok(()),
        Err(WriteStop::Io(e)) => Err(Error::system(format!(
            "write error: {}",
            crate::error::strerror(&e)
        ))),
        Err(WriteStop::Input(e)) => Err(e),
        Ok(()) => Ok(()),
    }
}

/// One input record of a batch.
enum Item {
    Ray {
        origin: Vec3,
        direction: Vec3,
        seed: u64,
    },
    Flush,
}

/// The reader: parse records into batches and hand each to the pool, never
/// more than the window ahead of the writer. A batch ends when it is full,
/// at a flush request, or when no more input is buffered (so a client
/// sending one ray at a time gets each answer at once).
fn read_rays(
    plan: StreamPlan,
    input: Box<dyn RayInput>,
    tracer: &'static dyn RayTracer,
    pool: rayon::ThreadPool,
    answers: std::sync::mpsc::Sender<(u64, Batch)>,
    permits: SyncSender<()>,
) {
    let writer = Arc::new(plan.writer.clone());
    let cost = Arc::new(AtomicU64::new(0));
    let mut reader = RayReader::new(input, plan.input_format);
    let limit = plan.record_limit();
    let mut index = 0u64;
    for batch in 0u64.. {
        if permits.send(()).is_err() {
            return; // the writer has stopped
        }
        let size = batch_size(&cost);
        let mut items = Vec::with_capacity(size);
        let mut last = None;
        loop {
            if limit.is_some_and(|n| index >= n) {
                last = Some(Answer::End { early: false });
                break;
            }
            match reader.next_input() {
                Ok(Input::Ray { origin, direction }) => {
                    items.push(Item::Ray {
                        origin,
                        direction,
                        seed: index,
                    });
                }
                Ok(Input::Flush) => items.push(Item::Flush),
                Ok(Input::End) => {
                    last = Some(Answer::End {
                        early: limit.is_some(),
                    })
                }
                Err(e) => last = Some(Answer::Failed(e)),
            }
            if last.is_some() {
                break;
            }
            index += 1;
            if items.len() >= size
                || matches!(items.last(), Some(Item::Flush))
                || reader.get_ref().buffered() == 0
            {
                break;
            }
        }
        let done = last.is_some();
        let (tx, writer, request, cost) = (answers.clone(), writer.clone(), plan.request, cost.clone());
        pool.spawn(move || {
            let started = std::time::Instant::now();
            let rays = items.len();
            let mut bytes = Vec::with_capacity(rays * 64);
            let mut out: Vec<Answer> = Vec::with_capacity(items.len() + 1);
            let mut failed = false;
            for item in items {
                match item {
                    Item::Ray { origin, direction, seed } => {
                        let traced = tracer.trace(origin, direction, &request, seed);
                        if let Some(e) = traced.error {
                            // Stop here: the rays before this one are answered.
                            out.push(Answer::Failed(e));
                            failed = true;
                            break;
                        }
                        writer.write_ray(&mut bytes, &traced.primary, &traced.trace, tracer.scene());
                        let p = &traced.primary;
                        out.push(Answer::Ray(bytes.len(), p.origin, p.direction));
                    }
                    Item::Flush => out.push(Answer::Flush),
                }
            }
            if !failed {
                out.extend(last);
            }
            record_cost(&cost, rays, started.elapsed());
            let _ = tx.send((batch, Batch { bytes, answers: out }));
        });
        if done {
            return;
        }
    }
}

enum WriteStop {
    Pipe,
    Io(io::Error),
    Input(Error),
}

fn io_stop(e: io::Error) -> WriteStop {
    if e.kind() == io::ErrorKind::BrokenPipe {
        WriteStop::Pipe
    } else {
        WriteStop::Io(e)
    }
}

/// The writer: reorder answers, apply Radiance's flush rules, and flush
/// whenever it would otherwise wait holding output.
fn write_answers(
    plan: &StreamPlan,
    out: &mut dyn Write,
    tracer: &'static dyn RayTracer,
    answers: &Receiver<(u64, Batch)>,
    permits: &Receiver<()>,
) -> std::result::Result<(), WriteStop> {
    let mut pending: BTreeMap<u64, Batch> = BTreeMap::new();
    let mut next = 0u64;
    let mut unflushed = false;
    let mut something_to_flush = false;
    let interval = plan.flush_interval();
    let mut until_flush = interval;
    let mut last = RayRecord::missed(Vec3::ZERO, Vec3::ZERO);
    loop {
        let batch = match pending.remove(&next) {
            Some(a) => a,
            None => {
                let got = match answers.try_recv() {
                    Ok(got) => got,
                    Err(TryRecvError::Empty) => {
                        if unflushed && !plan.is_picture() {
                            out.flush().map_err(io_stop)?;
                            unflushed = false;
                        }
                        match answers.recv() {
                            Ok(got) => got,
                            Err(RecvError) => return Ok(()),
                        }
                    }
                    Err(TryRecvError::Disconnected) => return Ok(()),
                };
                pending.insert(got.0, got.1);
                continue;
            }
        };
        next += 1;
        let _ = permits.try_recv();
        let Batch { bytes: batch_bytes, answers: batch } = batch;
        let mut done_bytes = 0;
        for answer in batch {
            match answer {
                Answer::Ray(end, origin, direction) => {
                    out.write_all(&batch_bytes[done_bytes..end]).map_err(io_stop)?;
                    done_bytes = end;
                    unflushed = true;
                    last.origin = origin;
                    last.direction = direction;
                    until_flush -= 1;
                    if until_flush == 0 {
                        out.flush().map_err(io_stop)?;
                        unflushed = false;
                        until_flush = plan.x_resolution as i64;
                    } else {
                        something_to_flush = true;
                    }
                }
                Answer::Flush => {
                    let bogus = RayRecord::missed(last.origin, last.direction);
                    let mut bytes = Vec::new();
                    plan.writer
                        .write_ray(&mut bytes, &bogus, &[], tracer.scene());
                    out.write_all(&bytes).map_err(io_stop)?;
                    unflushed = true;
                    if something_to_flush {
                        out.flush().map_err(io_stop)?;
                        unflushed = false;
                        until_flush = interval;
                        something_to_flush = false;
                    }
                }
                Answer::End { early } => {
                    out.flush().map_err(io_stop)?;
                    if early {
                        crate::error::warning("unexpected EOF on input");
                    }
                    return Ok(());
                }
                Answer::Failed(e) => {
                    out.flush().map_err(io_stop)?;
                    return Err(WriteStop::Input(e));
                }
            }
        }
    }
}
