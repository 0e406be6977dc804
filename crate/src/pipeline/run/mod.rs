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

mod rings;
mod solver;
mod streamer;
mod windows;

pub use streamer::StreamOutputs;

use super::error::PipelineError;
use super::export;
use super::import::LogMapping;
use super::project::Project;
use super::reader::{ChunkedCsv, Fields, Header, HeaderError};
use super::results::{DesignAxisSummary, FileSummary, Output, ReportSummary, RunSummary};
use super::rows::{FileState, InclRows, TsRows};
use super::segment::{CycleDef, Segmenter};
use super::timefmt::TimeFormat;
use crate::design_axis::{DesignAxis, LinearUnit};
pub use solver::CycleTap;
use solver::{Sink, Solver, Tap, Worker};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use streamer::Streamer;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    TotalStation,
    Inclinometer,
}

/// A chunked run. Call order: `push_total_station`*, `end_total_station`,
/// `push_inclinometer`*, `finish` (or, after `stream`, `finish_streaming`).
#[derive(Debug)]
pub struct Pipeline {
    project: Arc<Project>,
    axis: Option<Arc<DesignAxis>>,
    ts_name: String,
    incl_name: String,
    stage: Stage,
    ts_csv: ChunkedCsv,
    ts_reader: Option<TsRows>,
    ts: FileState,
    segmenter: Option<Segmenter>,
    incl_csv: ChunkedCsv,
    incl_reader: Option<InclRows>,
    incl: FileState,
    cycles: Vec<CycleDef>,
    /// The measuring order the cycles were split by (see [`Pipeline::measuring_order`]).
    measuring_order: Option<Vec<String>>,
    /// Cycle indices by window start; `cycles[by_start[next_open..]]` are not yet open.
    by_start: Vec<usize>,
    next_open: usize,
    /// Open windows with their samples so far.
    open: Vec<(usize, Vec<[f64; 2]>)>,
    /// Solves and emits the cycles: here, or (natively, when streaming) on a thread of its own.
    solver: Option<Box<Solver>>,
    worker: Option<Worker>,
    threaded: bool,
    streaming: bool,
    /// Capacity for a new window's samples (the size of the last one).
    window_hint: usize,
    solved: Arc<AtomicUsize>,
    /// Solved cycles with a point outside the profile.
    outside_profile: Arc<AtomicUsize>,
    outside: usize,
    error: Option<PipelineError>,
    /// The ring table (`rings.rs`), when rings are known.
    ring_table: Option<crate::pipeline::steering::SharedRingTable>,
}

fn header_error(file: &str, e: HeaderError) -> PipelineError {
    PipelineError::BadHeader {
        file: file.to_string(),
        line: e.line,
        reason: e.reason,
    }
}

/// A time pattern that matched no row's time stops the run.
fn nothing_matched(file: &str, map: &LogMapping, st: &FileState) -> Result<(), PipelineError> {
    match &map.time.format {
        TimeFormat::Auto => Ok(()),
        f if !st.time_read && !st.time_failures.is_empty() => {
            Err(PipelineError::TimeFormatMatchesNothing {
                file: file.to_string(),
                format: format!("{f}"),
                samples: st.time_failures.clone(),
            })
        }
        _ => Ok(()),
    }
}

impl Pipeline {
    /// `ts_name`/`incl_name` are the paths printed in messages.
    pub fn new(project: Project, ts_name: &str, incl_name: &str) -> Pipeline {
        let segmenter = Some(Segmenter::with_rule(
            project.max_gap_ns,
            project.margin_ns,
            project.split_rule.clone(),
        ));
        let project = Arc::new(project);
        let solved = Arc::new(AtomicUsize::new(0));
        let outside_profile = Arc::new(AtomicUsize::new(0));
        Pipeline {
            project: project.clone(),
            axis: None,
            ts_name: ts_name.to_string(),
            incl_name: incl_name.to_string(),
            stage: Stage::TotalStation,
            ts_csv: ChunkedCsv::with_options(project.ts_map.read),
            ts_reader: None,
            ts: FileState::default(),
            segmenter,
            incl_csv: ChunkedCsv::with_options(project.incl_map.read),
            incl_reader: None,
            incl: FileState::default(),
            cycles: Vec::new(),
            measuring_order: None,
            by_start: Vec::new(),
            next_open: 0,
            open: Vec::new(),
            solver: Some(Box::new(Solver {
                project: project.clone(),
                axis: None,
                pending: BTreeMap::new(),
                next_emit: 0,
                sink: Sink::Collect(Vec::new()),
                observers: Default::default(),
                keep: None,
                solved: solved.clone(),
                outside_profile: outside_profile.clone(),
                tap: None,
            })),
            worker: None,
            threaded: false,
            streaming: false,
            window_hint: 0,
            solved,
            outside_profile,
            outside: 0,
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
        if self.stage != Stage::TotalStation {
            return Err(PipelineError::Order(
                "set_design_axis after end_total_station",
            ));
        }
        let axis = Arc::new(axis);
        self.axis = Some(axis.clone());
        if let Some(s) = &mut self.solver {
            s.axis = Some(axis);
        }
        Ok(())
    }

    /// Streams the outputs instead of collecting the cycles: each solved cycle is written (in
    /// cycle order) to `outputs` and dropped. Call before `end_total_station`; end the run with
    /// `finish_streaming`.
    pub fn stream(&mut self, outputs: StreamOutputs) -> Result<(), PipelineError> {
        if self.stage != Stage::TotalStation {
            return Err(PipelineError::Order("stream after end_total_station"));
        }
        let report = outputs.report.then(ReportSummary::default);
        let Some(solver) = &mut self.solver else {
            return Err(PipelineError::Order("stream after the solving started"));
        };
        // Natively the cycles are then solved and written on a thread of their own.
        self.threaded = cfg!(not(target_arch = "wasm32"));
        self.streaming = true;
        solver.sink = Sink::Stream(Box::new(Streamer {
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

    /// Adds an extra per-cycle output (e.g. the steering CSV): it sees every cycle result in
    /// cycle order; its `finish` runs when the run ends, its errors end the run. Call before
    /// the inclinometer log.
    pub fn observe(
        &mut self,
        o: Box<dyn crate::pipeline::CycleObserver>,
    ) -> Result<(), PipelineError> {
        match &mut self.solver {
            Some(s) if self.incl.read == 0 => {
                s.observers.add(o);
                Ok(())
            }
            _ => Err(PipelineError::Order("observe after the solving started")),
        }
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
    /// the inclinometer log.
    pub fn keep_samples(&mut self, max_total: usize) -> Result<(), PipelineError> {
        if self.incl.read > 0 {
            return Err(PipelineError::Order("keep_samples after inclinometer rows"));
        }
        match &mut self.solver {
            Some(s) => s.keep = Some((max_total, 0, false)),
            None => {
                return Err(PipelineError::Order(
                    "keep_samples after the solving started",
                ))
            }
        }
        Ok(())
    }

    /// Calls `tap` with every cycle (definition and window samples) before it is solved, on
    /// the thread that solves it (the calibration check collects its cycles this way);
    /// `tap_only`: the pipeline then does not solve the cycles itself (no cycle results, no
    /// failed-cycle lines). Call before the inclinometer log.
    pub fn tap(&mut self, tap: CycleTap, tap_only: bool) -> Result<(), PipelineError> {
        match &mut self.solver {
            Some(s) if self.incl.read == 0 => {
                s.tap = Some(Tap(tap, tap_only));
                Ok(())
            }
            _ => Err(PipelineError::Order("tap after the solving started")),
        }
    }

    /// Cycles known (after `end_total_station`) and cycles solved so far, for progress.
    pub fn cycle_count(&self) -> usize {
        self.cycles.len()
    }

    /// After `end_total_station`: the measuring order (prism names) the total-station rows were
    /// split into cycles by — `cycles.order` completed by first appearance, or the order learned
    /// from the log (formats.md 1.1 "Observation cycles"); `None` when version 1's rule applied
    /// (`cycles.split: "repeat"`, or a log without a round) or the log has a `cycle` column.
    pub fn measuring_order(&self) -> Option<&[String]> {
        self.measuring_order.as_deref()
    }

    pub fn cycles_solved(&self) -> usize {
        self.solved.load(Ordering::Relaxed)
    }

    /// Natively, whether a streaming run solves and writes the cycles on a thread of its own
    /// (the default after `stream`); call before the inclinometer log.
    pub fn solve_on_thread(&mut self, on: bool) {
        self.threaded = on && cfg!(not(target_arch = "wasm32"));
    }

    /// Total-station bytes.
    pub fn push_total_station(&mut self, chunk: &[u8]) -> Result<(), PipelineError> {
        if self.stage != Stage::TotalStation {
            return Err(PipelineError::Order(
                "total-station data after end_total_station",
            ));
        }
        let mut csv = std::mem::take(&mut self.ts_csv);
        let r = csv.push_records(chunk, &mut |h, line, f| self.ts_record(h, line, f));
        self.ts_csv = csv;
        r.map_err(|e| header_error(&self.ts_name, e))?;
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        if let (None, Some(h)) = (&self.ts_reader, self.ts_csv.header()) {
            if h.present {
                self.ts_reader = Some(self.ts_rows(h)?);
            }
        }
        Ok(())
    }

    fn ts_rows(&self, h: &Header) -> Result<TsRows, PipelineError> {
        let p = &self.project;
        TsRows::new(&self.ts_name, h, &p.ts_map, p.is_polar(), p.polar)
    }

    fn incl_rows(&self, h: &Header) -> Result<InclRows, PipelineError> {
        let p = &self.project;
        InclRows::new(
            &self.incl_name,
            h,
            &p.incl_map,
            p.json.inclinometer.range_deg,
        )
    }

    fn ts_record(&mut self, h: &Header, line: u64, fields: Fields<'_>) {
        if self.error.is_some() {
            return;
        }
        if self.ts_reader.is_none() {
            match self.ts_rows(h) {
                Ok(r) => self.ts_reader = Some(r),
                Err(e) => {
                    self.error = Some(e);
                    return;
                }
            }
        }
        let (Some(reader), frame) = (&self.ts_reader, &self.project.setup.frame) else {
            return;
        };
        let index = |name: &str| frame.prism_index(name);
        if let (Some(row), Some(s)) = (
            reader.read_fields(&mut self.ts, line, fields, &index),
            self.segmenter.as_mut(),
        ) {
            s.push(row);
        }
    }

    /// Ends the total-station log: its cycles and windows are now fixed.
    pub fn end_total_station(&mut self) -> Result<(), PipelineError> {
        if self.stage != Stage::TotalStation {
            return Err(PipelineError::Order("end_total_station called twice"));
        }
        let mut csv = std::mem::take(&mut self.ts_csv);
        let r = csv.finish_records(&mut |h, line, f| self.ts_record(h, line, f));
        let has_header = csv.header().is_some();
        self.ts_csv = csv;
        r.map_err(|e| header_error(&self.ts_name, e))?;
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        if !has_header {
            return Err(PipelineError::NoHeader {
                file: self.ts_name.clone(),
            });
        }
        // A header without data rows still needs its columns checked.
        if self.ts_reader.is_none() {
            if let Some(h) = self.ts_csv.header() {
                self.ts_reader = Some(self.ts_rows(h)?);
            }
        }
        nothing_matched(&self.ts_name, &self.project.ts_map, &self.ts)?;
        self.ts_csv = ChunkedCsv::new();
        if let Some(mut s) = self.segmenter.take() {
            self.cycles = s.cycles();
            let prisms = &self.project.setup.frame.prisms;
            self.measuring_order = s
                .measuring_order()
                .map(|o| o.iter().map(|&k| prisms[k].name.clone()).collect());
        }
        self.attach_rings();
        self.by_start = (0..self.cycles.len()).collect();
        self.by_start.sort_by_key(|&i| self.cycles[i].lo_ns);
        let axis: &[&str] = if self.axis.is_some() {
            &export::DESIGN_AXIS_COLUMNS
        } else {
            &[]
        };
        let columns: Vec<&str> = export::RESULTS_COLUMNS
            .iter()
            .chain(axis)
            .copied()
            .collect();
        if let Some(Solver {
            sink: Sink::Stream(s),
            ..
        }) = self.solver.as_deref_mut()
        {
            s.begin(&columns);
        }
        self.stage = Stage::Inclinometer;
        Ok(())
    }

    /// Inclinometer bytes.
    pub fn push_inclinometer(&mut self, chunk: &[u8]) -> Result<(), PipelineError> {
        if self.stage != Stage::Inclinometer {
            return Err(PipelineError::Order(
                "inclinometer data before end_total_station",
            ));
        }
        let mut csv = std::mem::take(&mut self.incl_csv);
        let r = csv.push_records(chunk, &mut |h, line, f| self.incl_record(h, line, f));
        self.incl_csv = csv;
        r.map_err(|e| header_error(&self.incl_name, e))?;
        self.take_error()?;
        if let (None, Some(h)) = (&self.incl_reader, self.incl_csv.header()) {
            if h.present {
                self.incl_reader = Some(self.incl_rows(h)?);
            }
        }
        Ok(())
    }

    fn take_error(&mut self) -> Result<(), PipelineError> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        if let Some(Solver {
            sink: Sink::Stream(s),
            ..
        }) = self.solver.as_deref_mut()
        {
            if let Some(e) = s.error.take() {
                return Err(PipelineError::Write(e.to_string()));
            }
        }
        Ok(())
    }

    fn incl_record(&mut self, h: &Header, line: u64, fields: Fields<'_>) {
        if self.error.is_some() {
            return;
        }
        if self.incl_reader.is_none() {
            match self.incl_rows(h) {
                Ok(r) => self.incl_reader = Some(r),
                Err(e) => {
                    self.error = Some(e);
                    return;
                }
            }
        }
        let Some(reader) = &self.incl_reader else {
            return;
        };
        let first = self.incl.accepted == 0;
        let Some(s) = reader.read_fields(&mut self.incl, line, fields) else {
            return;
        };
        if first {
            if let Some(k) = self.ts.kind.filter(|&k| k != s.kind) {
                self.error = Some(PipelineError::MixedTimeKinds {
                    ts_file: self.ts_name.clone(),
                    ts_kind: k.as_str(),
                    incl_file: self.incl_name.clone(),
                    incl_kind: s.kind.as_str(),
                });
                return;
            }
        }
        self.sample(s.ns, s.reading);
    }

    /// Ends the inclinometer log and solves the remaining cycles.
    fn end(&mut self) -> Result<(), PipelineError> {
        if self.stage != Stage::Inclinometer {
            return Err(PipelineError::Order("finish before end_total_station"));
        }
        let mut csv = std::mem::take(&mut self.incl_csv);
        let r = csv.finish_records(&mut |h, line, f| self.incl_record(h, line, f));
        let has_header = csv.header().is_some();
        let header = csv.header().cloned();
        self.incl_csv = csv;
        r.map_err(|e| header_error(&self.incl_name, e))?;
        self.take_error()?;
        if !has_header {
            return Err(PipelineError::NoHeader {
                file: self.incl_name.clone(),
            });
        }
        if self.incl_reader.is_none() {
            if let Some(h) = header {
                self.incl_reader = Some(self.incl_rows(&h)?);
            }
        }
        nothing_matched(&self.incl_name, &self.project.incl_map, &self.incl)?;
        for (i, s) in std::mem::take(&mut self.open) {
            self.close(i, s);
        }
        while let Some(&i) = self.by_start.get(self.next_open) {
            self.next_open += 1;
            self.close(i, Vec::new());
        }
        if let Some(mut w) = self.worker.take() {
            w.send();
            drop(w.tx);
            let solver = w
                .handle
                .join()
                .map_err(|_| PipelineError::Write("the solver thread panicked".into()))?;
            self.solver = Some(solver);
        }
        self.take_error()?;
        match &mut self.solver {
            Some(s) => s
                .observers
                .finish()
                .map_err(|e| PipelineError::Write(e.to_string())),
            None => Ok(()),
        }
    }

    fn take_sink(&mut self) -> Sink {
        self.solver.as_mut().map_or(Sink::Collect(Vec::new()), |s| {
            std::mem::replace(&mut s.sink, Sink::Collect(Vec::new()))
        })
    }

    fn summaries(&mut self) -> (FileSummary, FileSummary) {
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
                Some(self.outside),
            ),
        )
    }

    /// Ends the inclinometer log, solves the remaining cycles and returns the output (not
    /// after `stream`: use `finish_streaming`).
    pub fn finish(mut self) -> Result<Output, PipelineError> {
        if self.streaming {
            return Err(PipelineError::Order(
                "finish on a streaming run (use finish_streaming)",
            ));
        }
        self.end()?;
        let (total_station, inclinometer) = self.summaries();
        let cycles = match self.take_sink() {
            Sink::Collect(v) => v,
            Sink::Stream(_) => Vec::new(),
        };
        let design_axis = self.axis.as_ref().map(|a| {
            let n = self.outside_profile.load(Ordering::Relaxed);
            DesignAxisSummary::new(a, self.project.tolerance_mm(), n)
        });
        self.solver = None;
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
        if !self.streaming {
            return Err(PipelineError::Order("finish_streaming without stream"));
        }
        self.end()?;
        let (total_station, inclinometer) = self.summaries();
        let design_axis = self.axis.as_ref().map(|a| {
            let n = self.outside_profile.load(Ordering::Relaxed);
            DesignAxisSummary::new(a, self.project.tolerance_mm(), n)
        });
        let Sink::Stream(mut s) = self.take_sink() else {
            return Err(PipelineError::Order("finish_streaming without stream"));
        };
        s.flush().map_err(|e| PipelineError::Write(e.to_string()))?;
        self.solver = None;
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
