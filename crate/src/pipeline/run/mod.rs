//! The streaming run: the total-station log whole, then the inclinometer log chunk by chunk.
//! Each inclinometer sample goes to every open cycle window holding it; a cycle is solved as soon
//! as a sample beyond its window arrives (or at the end), and its samples are dropped, so memory
//! does not grow with the inclinometer log.
//!
//! Solved cycles go, in cycle order (a small reorder buffer puts the window order back), either
//! into [`Output::cycles`] (`finish`) or, after [`Pipeline::stream`], straight into writers as
//! results CSV rows, residuals CSV rows and JSON cycle objects; a streaming run then keeps only
//! a compact per-cycle summary for the HTML report (when asked) and the stderr text
//! (`finish_streaming` gives a [`RunSummary`]).

mod job_codec;
mod jobs;
mod logs;
mod rings;
mod solver;
mod streamer;
mod windows;

pub use job_codec::JobCodecError;
use job_codec::{ReadEnd, Tally};
pub use streamer::StreamOutputs;

use super::error::PipelineError;
use super::project::Project;
use super::reader::ChunkedCsv;
use super::results::{DesignAxisSummary, FileSummary, Output, ReportSummary, RunSummary};
use super::rows::{FileState, InclRows, TsRows};
use super::segment::{CycleDef, Segmenter};
use crate::design_axis::{DesignAxis, LinearUnit};
pub use solver::CycleTap;
use solver::{Sink, Solver, Tap, Worker};
use std::collections::{BTreeMap, VecDeque};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use streamer::Streamer;

/// The state of a run: each stage holds what exists in it.
#[derive(Debug)]
enum State {
    /// Reading the total-station log; the solver is still being set up.
    TotalStation(Box<TsStage>),
    /// The cycles are fixed; reading the inclinometer log, solving closed windows.
    Inclinometer(Box<InclStage>),
    /// Both logs have ended (`finish` is under way).
    Ended,
}

/// Before `end_total_station`.
#[derive(Debug)]
struct TsStage {
    csv: ChunkedCsv,
    /// Made from the header (the first record, or the header alone at the end).
    reader: Option<TsRows>,
    segmenter: Segmenter,
    solver: Box<Solver>,
    /// Solve on a thread of its own (natively): the thread starts at `end_total_station`.
    thread: bool,
    /// Hand the closed windows out as encoded jobs ([`Pipeline::emit_jobs`]) instead.
    emit: bool,
}

/// After `end_total_station`.
#[derive(Debug)]
struct InclStage {
    csv: ChunkedCsv,
    reader: Option<InclRows>,
    cycles: Vec<CycleDef>,
    /// The measuring order the cycles were split by (see [`Pipeline::measuring_order`]).
    measuring_order: Option<Vec<String>>,
    /// Cycle indices by window start; `cycles[by_start[next_open..]]` are not yet open.
    by_start: Vec<usize>,
    next_open: usize,
    /// Open windows with their samples so far.
    open: Vec<(usize, Vec<[f64; 2]>)>,
    /// Capacity for a new window's samples (the size of the last one).
    window_hint: usize,
    /// Accepted samples outside every cycle window.
    outside: usize,
    solving: Solving,
    /// A run fed encoded jobs ([`Pipeline::push_jobs`]): the cycle count announced, and the
    /// reader's end record once it came.
    fed: Option<(usize, Option<ReadEnd>)>,
}

/// Where closed windows are solved.
#[derive(Debug)]
enum Solving {
    /// Here, on the caller's thread.
    Here(Box<Solver>),
    /// On the solver thread (natively, when streaming; never in the wasm build).
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    Thread(Worker),
    /// Elsewhere: encoded as jobs for another run's [`Pipeline::push_jobs`] (a second worker).
    Encode(job_codec::JobWriter),
}

/// A chunked run. Call order: `push_total_station`*, `end_total_station`,
/// `push_inclinometer`*, `finish` (or, after `stream`, `finish_streaming`).
#[derive(Debug)]
pub struct Pipeline {
    project: Arc<Project>,
    axis: Option<Arc<DesignAxis>>,
    ts_name: String,
    incl_name: String,
    ts: FileState,
    incl: FileState,
    state: State,
    solved: Arc<AtomicUsize>,
    /// Solved cycles with a point outside the profile.
    outside_profile: Arc<AtomicUsize>,
    /// An error met while reading records (the reader's callback cannot return it).
    error: Option<PipelineError>,
    /// The ring table (`rings.rs`), when rings are known.
    ring_table: Option<crate::pipeline::steering::SharedRingTable>,
}

impl Pipeline {
    /// `ts_name`/`incl_name` are the paths printed in messages.
    pub fn new(project: Project, ts_name: &str, incl_name: &str) -> Pipeline {
        let segmenter = Segmenter::with_rule(
            project.max_gap_ns,
            project.margin_ns,
            project.split_rule.clone(),
        );
        let project = Arc::new(project);
        let solved = Arc::new(AtomicUsize::new(0));
        let outside_profile = Arc::new(AtomicUsize::new(0));
        let solver = Box::new(Solver {
            project: project.clone(),
            axis: None,
            pending: VecDeque::new(),
            next_emit: 0,
            sink: Sink::Collect(Vec::new()),
            observers: Default::default(),
            keep: None,
            samples_to_sink: true,
            solved: solved.clone(),
            outside_profile: outside_profile.clone(),
            tap: None,
        });
        Pipeline {
            project: project.clone(),
            axis: None,
            ts_name: ts_name.to_string(),
            incl_name: incl_name.to_string(),
            ts: FileState::default(),
            incl: FileState::default(),
            state: State::TotalStation(Box::new(TsStage {
                csv: ChunkedCsv::with_options(project.ts_map.read),
                reader: None,
                segmenter,
                solver,
                thread: false,
                emit: false,
            })),
            solved,
            outside_profile,
            error: None,
            ring_table: None,
        }
    }

    /// Parses the project file and starts a run.
    pub fn from_project_json(
        project_json: &str,
        ts_name: &str,
        incl_name: &str,
    ) -> Result<Pipeline, PipelineError> {
        Ok(Pipeline::new(
            Project::parse(project_json)?,
            ts_name,
            incl_name,
        ))
    }

    /// The project's `design_axis.linear_unit` (read axis files with it).
    pub fn linear_unit(&self) -> Option<LinearUnit> {
        self.project.linear_unit()
    }

    /// Gives the run a design axis: every solved cycle then gets its design-axis fields, with
    /// the project's alarm tolerance. Call before `end_total_station`.
    pub fn set_design_axis(&mut self, axis: DesignAxis) -> Result<(), PipelineError> {
        let State::TotalStation(t) = &mut self.state else {
            return Err(PipelineError::Order(
                "set_design_axis after end_total_station",
            ));
        };
        let axis = Arc::new(axis);
        self.axis = Some(axis.clone());
        t.solver.axis = Some(axis);
        Ok(())
    }

    /// Streams the outputs instead of collecting the cycles: each solved cycle is written (in
    /// cycle order) to `outputs` and dropped. Call before `end_total_station`; end the run with
    /// `finish_streaming`.
    pub fn stream(&mut self, outputs: StreamOutputs) -> Result<(), PipelineError> {
        let State::TotalStation(t) = &mut self.state else {
            return Err(PipelineError::Order("stream after end_total_station"));
        };
        // The web app's hot wasm module writes no CSV or JSON text and keeps no report
        // (streamer.rs `write_texts`).
        #[cfg(all(feature = "hot", not(feature = "cold")))]
        if outputs.results.is_some()
            || outputs.residuals.is_some()
            || outputs.json_cycles.is_some()
            || outputs.report
        {
            return Err(PipelineError::Write(
                "this module writes no CSV or JSON text and no report (the cold module makes them)"
                    .into(),
            ));
        }
        let report = outputs.report.then(ReportSummary::default);
        // Natively the cycles are then solved and written on a thread of their own.
        t.thread = cfg!(not(target_arch = "wasm32"));
        t.solver.sink = Sink::Stream(Box::new(Streamer {
            out: outputs,
            ncols: 0,
            json_first: true,
            buf: String::new(),
            by_status: BTreeMap::new(),
            errors: Vec::new(),
            report,
            count: 0,
            error: None,
        }));
        Ok(())
    }

    /// The solver while it can still be set up: before `end_total_station`, or after it
    /// before the first inclinometer row when the cycles are solved here.
    fn solver_to_set_up(&mut self) -> Option<&mut Solver> {
        match &mut self.state {
            State::TotalStation(t) => Some(&mut t.solver),
            State::Inclinometer(i) if self.incl.read == 0 => match &mut i.solving {
                Solving::Here(s) => Some(s),
                Solving::Thread(_) | Solving::Encode(_) => None,
            },
            _ => None,
        }
    }

    /// Adds an extra per-cycle output (e.g. the steering CSV): it sees every cycle result in
    /// cycle order; its `finish` runs when the run ends, its errors end the run. Call before
    /// `end_total_station` (or, unless streaming natively, before the inclinometer log).
    pub fn observe(
        &mut self,
        o: Box<dyn crate::pipeline::CycleObserver>,
    ) -> Result<(), PipelineError> {
        let s = self
            .solver_to_set_up()
            .ok_or(PipelineError::Order("observe after the solving started"))?;
        s.observers.add(o);
        Ok(())
    }

    /// The run's design axis (shared), when it has one.
    pub fn design_axis(&self) -> Option<Arc<DesignAxis>> {
        self.axis.clone()
    }

    /// The run's project.
    pub fn project(&self) -> &Project {
        &self.project
    }

    /// The JSON export then carries, per cycle, `solved.robust.samples_deg` and
    /// `solved.robust.weights` (the final robust weights), for cycles in order as long as the
    /// samples kept stay within `max_total` in all; later cycles omit both keys. Call before
    /// `end_total_station` (or, unless streaming natively, before the inclinometer log).
    pub fn keep_samples(&mut self, max_total: usize) -> Result<(), PipelineError> {
        if self.incl.read > 0 {
            return Err(PipelineError::Order("keep_samples after inclinometer rows"));
        }
        let s = self.solver_to_set_up().ok_or(PipelineError::Order(
            "keep_samples after the solving started",
        ))?;
        s.keep = Some((max_total, 0, false));
        Ok(())
    }

    /// With `false`, the samples kept by [`Pipeline::keep_samples`] go to the observers only
    /// (e.g. a [`crate::pipeline::TableObserver`]), not into the JSON export, which then is
    /// the CLI's. Call before the inclinometer log.
    pub fn samples_in_json(&mut self, on: bool) -> Result<(), PipelineError> {
        if self.incl.read > 0 {
            return Err(PipelineError::Order(
                "samples_in_json after inclinometer rows",
            ));
        }
        let s = self.solver_to_set_up().ok_or(PipelineError::Order(
            "samples_in_json after the solving started",
        ))?;
        s.samples_to_sink = on;
        Ok(())
    }

    /// Calls `tap` with every cycle (definition and window samples) before it is solved, on
    /// the thread that solves it (the calibration check collects its cycles this way);
    /// `tap_only`: the pipeline then does not solve the cycles itself (no cycle results, no
    /// failed-cycle lines). Call before `end_total_station` (or, unless streaming natively,
    /// before the inclinometer log).
    pub fn tap(&mut self, tap: CycleTap, tap_only: bool) -> Result<(), PipelineError> {
        let s = self
            .solver_to_set_up()
            .ok_or(PipelineError::Order("tap after the solving started"))?;
        s.tap = Some(Tap(tap, tap_only));
        Ok(())
    }

    /// Cycles known (after `end_total_station`) and cycles solved so far, for progress.
    pub fn cycle_count(&self) -> usize {
        match &self.state {
            State::Inclinometer(i) => i.fed.as_ref().map_or(i.cycles.len(), |f| f.0),
            _ => 0,
        }
    }

    /// After `end_total_station`: the measuring order (prism names) the total-station rows were
    /// split into cycles by — `cycles.order` completed by first appearance, or the order learned
    /// from the log (formats.md 1.1 "Observation cycles"); `None` when version 1's rule applied
    /// (`cycles.split: "repeat"`, or a log without a round) or the log has a `cycle` column.
    pub fn measuring_order(&self) -> Option<&[String]> {
        match &self.state {
            State::Inclinometer(i) => i.measuring_order.as_deref(),
            _ => None,
        }
    }

    pub fn cycles_solved(&self) -> usize {
        self.solved.load(Ordering::Relaxed)
    }

    /// Data rows read so far from both logs, accepted or rejected (for progress: what the
    /// messages count as "rows read").
    pub fn rows_read(&self) -> usize {
        self.ts.read + self.incl.read
    }

    /// Natively, whether a streaming run solves and writes the cycles on a thread of its own
    /// (the default after `stream`); call before `end_total_station`.
    pub fn solve_on_thread(&mut self, on: bool) {
        if let State::TotalStation(t) = &mut self.state {
            t.thread = on && cfg!(not(target_arch = "wasm32"));
        }
    }

    /// Whether the run streams its outputs (`stream` was called).
    fn streaming(&self) -> bool {
        let streams = |s: &Solver| matches!(s.sink, Sink::Stream(_));
        match &self.state {
            State::TotalStation(t) => streams(&t.solver),
            State::Inclinometer(i) => match &i.solving {
                Solving::Here(s) => streams(s),
                Solving::Thread(w) => w.streams,
                Solving::Encode(_) => false,
            },
            State::Ended => false,
        }
    }

    fn summaries(&mut self, outside: usize) -> (FileSummary, FileSummary) {
        let summary = |path: &str, st: FileState, outside: Option<usize>| FileSummary {
            path: path.to_string(),
            rows_read: st.read,
            accepted: st.accepted,
            rejected: st.rejections.len(),
            outside_any_cycle: outside,
            time_kind: st.kind.map(|k| k.as_str()),
            rejections: st.rejections,
        };
        (
            summary(&self.ts_name, std::mem::take(&mut self.ts), None),
            summary(
                &self.incl_name,
                std::mem::take(&mut self.incl),
                Some(outside),
            ),
        )
    }

    fn design_axis_summary(&self) -> Option<DesignAxisSummary> {
        self.axis.as_ref().map(|a| {
            let n = self.outside_profile.load(Ordering::Relaxed);
            DesignAxisSummary::new(a, self.project.tolerance_mm(), n)
        })
    }

    /// Ends the inclinometer log, solves the remaining cycles and returns the output (not
    /// after `stream`: use `finish_streaming`).
    pub fn finish(mut self) -> Result<Output, PipelineError> {
        if self.streaming() {
            return Err(PipelineError::Order(
                "finish on a streaming run (use finish_streaming)",
            ));
        }
        let (solver, outside) = self.end()?;
        let (total_station, inclinometer) = self.summaries(outside);
        let cycles = match solver.sink {
            Sink::Collect(v) => v,
            Sink::Stream(_) => Vec::new(),
        };
        let design_axis = self.design_axis_summary();
        Ok(Output {
            rings: self.ring_records(),
            total_station,
            inclinometer,
            design_axis,
            cycles,
            project: Arc::try_unwrap(self.project).unwrap_or_else(|p| (*p).clone()),
        })
    }

    /// Ends a streaming run: solves and writes the remaining cycles, flushes the writers and
    /// returns the summary.
    pub fn finish_streaming(mut self) -> Result<RunSummary, PipelineError> {
        if !self.streaming() {
            return Err(PipelineError::Order("finish_streaming without stream"));
        }
        let (solver, outside) = self.end()?;
        let (total_station, inclinometer) = self.summaries(outside);
        let design_axis = self.design_axis_summary();
        let Sink::Stream(mut s) = solver.sink else {
            return Err(PipelineError::Order("finish_streaming without stream"));
        };
        s.flush().map_err(|e| PipelineError::Write(e.to_string()))?;
        Ok(RunSummary {
            rings: self.ring_records(),
            project: Arc::try_unwrap(self.project).unwrap_or_else(|p| (*p).clone()),
            total_station,
            inclinometer,
            design_axis,
            cycles: s.count,
            by_status: std::mem::take(&mut s.by_status),
            errors: std::mem::take(&mut s.errors),
            report: s.report.take(),
        })
    }
}

#[cfg(test)]
mod tests;
