//! The solver: solves closed windows (here, or on a thread of its own when a native run
//! streams) and emits the results in cycle order through a small reorder buffer.

use super::streamer::Streamer;
use crate::design_axis::DesignAxis;
use crate::pipeline::error::PipelineError;
use crate::pipeline::observer::Observers;
use crate::pipeline::project::Project;
use crate::pipeline::results::{AxisColumns, CycleResult, Outcome};
use crate::pipeline::segment::CycleDef;
use crate::pipeline::solve::solve_keeping;
use std::collections::VecDeque;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// Where solved cycles go: collected for [`crate::pipeline::Output`], or streamed.
pub(super) enum Sink {
    Collect(Vec<CycleResult>),
    Stream(Box<Streamer>),
}

impl std::fmt::Debug for Sink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Sink::Collect(c) => write!(f, "Collect({} cycles)", c.len()),
            Sink::Stream(s) => write!(f, "Stream({} cycles)", s.count),
        }
    }
}

/// A closed window: the cycle, its definition and its samples.
pub(super) type Job = (usize, CycleDef, Vec<[f64; 2]>);

/// The solver on a thread of its own, fed closed windows in batches.
#[cfg(not(target_arch = "wasm32"))]
#[derive(Debug)]
pub(super) struct Worker {
    tx: std::sync::mpsc::SyncSender<Vec<Job>>,
    /// Jobs not yet sent (they go in batches: fewer wake-ups).
    batch: Vec<Job>,
    handle: std::thread::JoinHandle<Box<Solver>>,
    /// Whether the solver streams its outputs.
    pub(super) streams: bool,
}

/// Jobs per message to the solver thread.
#[cfg(not(target_arch = "wasm32"))]
const BATCH: usize = 16;

#[cfg(not(target_arch = "wasm32"))]
impl Worker {
    /// Starts the thread; it solves what it is sent until [`Worker::join`].
    pub(super) fn spawn(mut solver: Box<Solver>) -> Worker {
        let streams = matches!(solver.sink, Sink::Stream(_));
        let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<Job>>(8);
        let handle = std::thread::spawn(move || {
            while let Ok(jobs) = rx.recv() {
                for job in jobs {
                    solver.job(job);
                }
            }
            solver
        });
        Worker {
            tx,
            batch: Vec::with_capacity(BATCH),
            handle,
            streams,
        }
    }

    pub(super) fn push(&mut self, job: Job) {
        self.batch.push(job);
        if self.batch.len() >= BATCH {
            self.send();
        }
    }

    fn send(&mut self) {
        let jobs = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH));
        // An error means the thread is gone (it panicked): `join` reports it.
        let _ = self.tx.send(jobs);
    }

    /// Sends the last jobs, waits for the thread and gives the solver back.
    pub(super) fn join(mut self) -> Result<Box<Solver>, PipelineError> {
        self.send();
        drop(self.tx);
        self.handle
            .join()
            .map_err(|_| PipelineError::Write("the solver thread panicked".into()))
    }
}

/// In the wasm build there is no solver thread (a run is never streamed on one there): the type
/// has no value, so the thread's code (std's channels, the thread start) is not compiled in
/// (docs/performance.md "Round 2 session 4: the first load").
#[cfg(target_arch = "wasm32")]
#[derive(Debug)]
pub(super) struct Worker {
    never: std::convert::Infallible,
    pub(super) streams: bool,
}

#[cfg(target_arch = "wasm32")]
impl Worker {
    pub(super) fn push(&mut self, _job: Job) {
        match self.never {}
    }

    pub(super) fn join(self) -> Result<Box<Solver>, PipelineError> {
        match self.never {}
    }
}

/// Solves closed windows and emits the results in cycle order.
#[derive(Debug)]
pub(super) struct Solver {
    pub(super) project: Arc<Project>,
    pub(super) axis: Option<Arc<DesignAxis>>,
    /// Solved cycles not yet emitted (the reorder buffer: slot `k` holds cycle `next_emit + k`)
    /// and the next cycle to emit. A deque, not a map: the cycles come nearly in order, and the
    /// wasm holds no B-tree for it (about 2 KB gzip of the app's first load).
    pub(super) pending: VecDeque<Option<CycleResult>>,
    pub(super) next_emit: usize,
    pub(super) sink: Sink,
    /// Extra per-cycle outputs ([`super::Pipeline::observe`]).
    pub(super) observers: Observers,
    /// `keep_samples`: (max total, kept so far, exhausted).
    pub(super) keep: Option<(usize, usize, bool)>,
    /// Whether the kept samples go to the sink (the JSON export) too, or only to the observers.
    pub(super) samples_to_sink: bool,
    pub(super) solved: Arc<AtomicUsize>,
    /// Solved cycles with a point on the axis but outside its profile.
    pub(super) outside_profile: Arc<AtomicUsize>,
    /// [`super::Pipeline::tap`].
    pub(super) tap: Option<Tap>,
}

/// Sees every closed cycle before it is solved: its 0-based index (cycle order; calls come in
/// window order), its definition and its window's samples (degrees). See
/// [`super::Pipeline::tap`].
pub type CycleTap = Box<dyn FnMut(usize, &CycleDef, &[[f64; 2]]) + Send>;

/// The tap, and whether the cycles are then left unsolved.
pub(super) struct Tap(pub(super) CycleTap, pub(super) bool);

impl std::fmt::Debug for Tap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Tap")
    }
}

impl Solver {
    /// Not inlined: it is called from the scheduler and from a run fed jobs, and inlining the
    /// whole solve into both would double its code in the wasm.
    #[inline(never)]
    pub(super) fn job(&mut self, (i, def, samples): Job) {
        if let Some(t) = &mut self.tap {
            (t.0)(i, &def, &samples);
            if t.1 {
                self.solved.fetch_add(1, Ordering::Relaxed);
                return;
            }
        }
        let keep = self.keep.is_some_and(|k| !k.2);
        let mut r = solve_keeping(&self.project, &def, &samples, keep);
        if let (Some(axis), Outcome::Solved(s)) = (&self.axis, &mut r.outcome) {
            let a = AxisColumns::compute(axis, self.project.tolerance_mm(), s);
            if axis.profile_range().is_some()
                && [a.tail, a.head]
                    .iter()
                    .flatten()
                    .any(|d| d.vdev_mm.is_none())
            {
                self.outside_profile.fetch_add(1, Ordering::Relaxed);
            }
            s.design_axis = Some(a);
        }
        // each cycle is solved once, so `i >= next_emit` and its slot is empty
        let Some(k) = i.checked_sub(self.next_emit) else {
            debug_assert!(false, "cycle {i} solved twice");
            return;
        };
        if self.pending.len() <= k {
            self.pending.resize_with(k + 1, || None);
        }
        self.pending[k] = Some(r);
        while let Some(r) = self.pending.front_mut().and_then(Option::take) {
            self.pending.pop_front();
            self.next_emit += 1;
            self.emit(r);
        }
        self.solved.fetch_add(1, Ordering::Relaxed);
    }

    fn emit(&mut self, mut r: CycleResult) {
        if let (Some(k), Outcome::Solved(s)) = (&mut self.keep, &mut r.outcome) {
            if let Some(rb) = &mut s.robust {
                let n = rb.samples_deg.as_ref().map_or(0, Vec::len);
                if !k.2 && rb.samples_deg.is_some() && k.1 + n <= k.0 {
                    k.1 += n;
                } else {
                    k.2 = true;
                    rb.samples_deg = None;
                    rb.weights = None;
                }
            }
        }
        self.observers.cycle(&r);
        if let (false, Outcome::Solved(s)) = (self.samples_to_sink, &mut r.outcome) {
            if let Some(rb) = &mut s.robust {
                rb.samples_deg = None;
                rb.weights = None;
            }
        }
        match &mut self.sink {
            Sink::Collect(v) => v.push(r),
            Sink::Stream(s) => s.cycle(r),
        }
    }
}
