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

use super::error::PipelineError;
use super::export::{self, JsonHead};
use super::import::LogMapping;
use super::project::Project;
use super::reader::{ChunkedCsv, Fields, Header, HeaderError};
use super::report::{report, ReportCycle, ReportData};
use super::rows::{FileState, InclRows, Rejection, TsRows};
use super::segment::{CycleDef, Segmenter};
use super::solve::{solve_keeping, AxisColumns, CycleResult, Outcome};
use super::timefmt::TimeFormat;
use crate::design_axis::DesignAxis;
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// Accounting of one log (formats.md): `read = accepted + rejected`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileSummary {
    pub path: String,
    pub rows_read: usize,
    pub accepted: usize,
    pub rejected: usize,
    /// Accepted inclinometer rows in no cycle window (`None` for the total-station log).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outside_any_cycle: Option<usize>,
    pub time_kind: Option<&'static str>,
    pub rejections: Vec<Rejection>,
}

/// The design axis a run used (for the exports).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignAxisSummary {
    /// `"landxml"` or `"point-table"`.
    pub source: &'static str,
    pub start_chainage_m: f64,
    pub end_chainage_m: f64,
    pub tolerance_mm: f64,
}

impl DesignAxisSummary {
    fn new(axis: &DesignAxis, tolerance_mm: f64) -> DesignAxisSummary {
        let source = match axis {
            DesignAxis::Elements(_) => "landxml",
            DesignAxis::Table(_) => "point-table",
        };
        DesignAxisSummary {
            source,
            start_chainage_m: axis.start_chainage(),
            end_chainage_m: axis.end_chainage(),
            tolerance_mm,
        }
    }
}

/// Everything a run produced; the exports are methods (see `export.rs`).
#[derive(Debug, Clone)]
pub struct Output {
    pub project: Project,
    pub total_station: FileSummary,
    pub inclinometer: FileSummary,
    /// The design axis, when the run had one: the results then carry the design-axis columns.
    pub design_axis: Option<DesignAxisSummary>,
    /// In cycle order.
    pub cycles: Vec<CycleResult>,
}

/// Where a streaming run writes (see [`Pipeline::stream`]). The CSV headers are written at
/// `end_total_station`, the rows as the cycles are solved.
#[derive(Default)]
pub struct StreamOutputs {
    pub results: Option<Box<dyn Write + Send>>,
    pub residuals: Option<Box<dyn Write + Send>>,
    /// The JSON export's cycle objects, each with the separator before it; the whole document
    /// is [`RunSummary::write_json`] with these bytes.
    pub json_cycles: Option<Box<dyn Write + Send>>,
    /// Keep the compact per-cycle summary of the HTML report ([`RunSummary::report_html`]).
    pub report: bool,
}

/// What a streaming run keeps: everything of [`Output`] but the cycles themselves.
#[derive(Debug, Clone)]
pub struct RunSummary {
    pub project: Project,
    pub total_station: FileSummary,
    pub inclinometer: FileSummary,
    pub design_axis: Option<DesignAxisSummary>,
    pub cycles: usize,
    /// Cycles by status (`error` for error cycles).
    pub by_status: BTreeMap<String, usize>,
    /// The error cycles: (id, message).
    pub errors: Vec<(String, String)>,
    /// The report's per-cycle summary, when [`StreamOutputs::report`] was set.
    pub report_cycles: Option<Vec<ReportCycle>>,
}

impl RunSummary {
    /// As [`Output::stderr_text`].
    pub fn stderr_text(&self) -> String {
        export::stderr_text(
            &self.total_station,
            &self.inclinometer,
            self.errors.iter().map(|(a, b)| (a.as_str(), b.as_str())),
        )
    }

    /// As [`Output::json`], with the cycle objects the run wrote to `json_cycles`.
    pub fn write_json(
        &self,
        json_cycles: &mut dyn std::io::Read,
        w: &mut dyn Write,
    ) -> std::io::Result<()> {
        let h = JsonHead {
            project: &self.project,
            total_station: &self.total_station,
            inclinometer: &self.inclinometer,
            design_axis: self.design_axis.as_ref(),
            cycles: self.cycles,
            by_status: &self.by_status,
        };
        export::write_json(&h, json_cycles, w)
    }

    /// As [`Output::report_html`] (`None` unless the run kept the report summary).
    pub fn report_html(&self) -> Option<String> {
        let cycles = self.report_cycles.as_deref()?;
        Some(report(&ReportData {
            project: &self.project,
            total_station: &self.total_station,
            inclinometer: &self.inclinometer,
            cycles,
        }))
    }
}

/// Writes cycles as they come, keeps the summary.
struct Streamer {
    out: StreamOutputs,
    ncols: usize,
    json_first: bool,
    buf: String,
    by_status: BTreeMap<String, usize>,
    errors: Vec<(String, String)>,
    report: Option<Vec<ReportCycle>>,
    count: usize,
    error: Option<std::io::Error>,
}

impl Streamer {
    fn write(
        w: &mut Option<Box<dyn Write + Send>>,
        bytes: &[u8],
        error: &mut Option<std::io::Error>,
    ) {
        if let (Some(w), None) = (w.as_mut(), error.as_ref()) {
            if let Err(e) = w.write_all(bytes) {
                *error = Some(e);
            }
        }
    }

    fn begin(&mut self, columns: &[&str]) {
        self.ncols = columns.len();
        let mut h = columns.join(",");
        h.push('\n');
        Self::write(&mut self.out.results, h.as_bytes(), &mut self.error);
        let mut h = export::RESIDUALS_COLUMNS.join(",");
        h.push('\n');
        Self::write(&mut self.out.residuals, h.as_bytes(), &mut self.error);
    }

    fn cycle(&mut self, c: CycleResult) {
        self.count += 1;
        match self.by_status.get_mut(export::status_key(&c)) {
            Some(n) => *n += 1,
            None => {
                self.by_status.insert(export::status_key(&c).to_string(), 1);
            }
        }
        if let Outcome::Error(e) = &c.outcome {
            self.errors.push((c.cycle.clone(), e.clone()));
        }
        if self.out.results.is_some() {
            self.buf.clear();
            export::write_results_row(&c, self.ncols, &mut self.buf);
            Self::write(&mut self.out.results, self.buf.as_bytes(), &mut self.error);
        }
        if self.out.residuals.is_some() {
            self.buf.clear();
            export::write_residual_rows(&c, &mut self.buf);
            Self::write(
                &mut self.out.residuals,
                self.buf.as_bytes(),
                &mut self.error,
            );
        }
        if self.out.json_cycles.is_some() {
            self.buf.clear();
            export::json_cycle(&c, self.json_first, &mut self.buf);
            self.json_first = false;
            Self::write(
                &mut self.out.json_cycles,
                self.buf.as_bytes(),
                &mut self.error,
            );
        }
        if let Some(r) = &mut self.report {
            r.push(ReportCycle::new(&c));
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        for w in [
            &mut self.out.results,
            &mut self.out.residuals,
            &mut self.out.json_cycles,
        ]
        .into_iter()
        .flatten()
        {
            w.flush()?;
        }
        Ok(())
    }
}

enum Sink {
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
    outside: usize,
    error: Option<PipelineError>,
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

/// A closed window: the cycle, its definition and its samples.
type Job = (usize, CycleDef, Vec<[f64; 2]>);

#[derive(Debug)]
struct Worker {
    tx: std::sync::mpsc::SyncSender<Vec<Job>>,
    /// Jobs not yet sent (they go in batches: fewer wake-ups).
    batch: Vec<Job>,
    handle: std::thread::JoinHandle<Box<Solver>>,
}

/// Jobs per message to the solver thread.
const BATCH: usize = 16;

impl Worker {
    fn send(&mut self) {
        let jobs = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH));
        // An error means the thread is gone (it panicked): `end` reports it.
        let _ = self.tx.send(jobs);
    }
}

/// Solves closed windows and emits the results in cycle order.
#[derive(Debug)]
struct Solver {
    project: Arc<Project>,
    axis: Option<Arc<DesignAxis>>,
    /// Solved cycles not yet emitted (the reorder buffer) and the next cycle to emit.
    pending: BTreeMap<usize, CycleResult>,
    next_emit: usize,
    sink: Sink,
    /// `keep_samples`: (max total, kept so far, exhausted).
    keep: Option<(usize, usize, bool)>,
    solved: Arc<AtomicUsize>,
}

impl Solver {
    fn job(&mut self, (i, def, samples): Job) {
        let keep = self.keep.is_some_and(|k| !k.2);
        let mut r = solve_keeping(&self.project, &def, &samples, keep);
        if let (Some(axis), Outcome::Solved(s)) = (&self.axis, &mut r.outcome) {
            s.design_axis = Some(AxisColumns::compute(axis, self.project.tolerance_mm(), s));
        }
        self.pending.insert(i, r);
        while let Some(r) = self.pending.remove(&self.next_emit) {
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
        match &mut self.sink {
            Sink::Collect(v) => v.push(r),
            Sink::Stream(s) => s.cycle(r),
        }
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
                keep: None,
                solved: solved.clone(),
            })),
            worker: None,
            threaded: false,
            streaming: false,
            window_hint: 0,
            solved,
            outside: 0,
            error: None,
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
        let report = outputs.report.then(Vec::new);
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

    fn close(&mut self, i: usize, samples: Vec<[f64; 2]>) {
        // The cycle's definition goes to the solver; only its window stays.
        let c = &mut self.cycles[i];
        let empty = CycleDef {
            id: String::new(),
            rows: Vec::new(),
            lo_ns: c.lo_ns,
            hi_ns: c.hi_ns,
            time: super::time::Time {
                text: String::new(),
                ..c.time
            },
        };
        let def = std::mem::replace(c, empty);
        let job = (i, def, samples);
        if let Some(w) = &mut self.worker {
            w.batch.push(job);
            if w.batch.len() >= BATCH {
                w.send();
            }
            return;
        }
        let Some(mut solver) = self.solver.take() else {
            return;
        };
        if self.threaded {
            let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<Job>>(8);
            let handle = std::thread::spawn(move || {
                solver.job(job);
                while let Ok(jobs) = rx.recv() {
                    for job in jobs {
                        solver.job(job);
                    }
                }
                solver
            });
            self.worker = Some(Worker {
                tx,
                batch: Vec::with_capacity(BATCH),
                handle,
            });
        } else {
            solver.job(job);
            self.solver = Some(solver);
        }
    }

    fn sample(&mut self, t: i64, reading: [f64; 2]) {
        let mut k = 0;
        while k < self.open.len() {
            if self.cycles[self.open[k].0].hi_ns < t {
                let (i, s) = self.open.swap_remove(k);
                self.window_hint = s.len().next_power_of_two().min(1 << 16);
                self.close(i, s);
            } else {
                k += 1;
            }
        }
        while let Some(&i) = self.by_start.get(self.next_open) {
            if self.cycles[i].lo_ns > t {
                break;
            }
            self.next_open += 1;
            if self.cycles[i].hi_ns < t {
                self.close(i, Vec::new());
            } else {
                self.open.push((i, Vec::with_capacity(self.window_hint)));
            }
        }
        if self.open.is_empty() {
            self.outside += 1;
        }
        for (_, s) in &mut self.open {
            s.push(reading);
        }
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
        self.take_error()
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
        let design_axis = self
            .axis
            .as_ref()
            .map(|a| DesignAxisSummary::new(a, self.project.tolerance_mm()));
        self.solver = None;
        Ok(Output {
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
        let design_axis = self
            .axis
            .as_ref()
            .map(|a| DesignAxisSummary::new(a, self.project.tolerance_mm()));
        let Sink::Stream(mut s) = self.take_sink() else {
            return Err(PipelineError::Order("finish_streaming without stream"));
        };
        s.flush().map_err(|e| PipelineError::Write(e.to_string()))?;
        self.solver = None;
        Ok(RunSummary {
            project: Arc::try_unwrap(self.project).unwrap_or_else(|p| (*p).clone()),
            total_station,
            inclinometer,
            design_axis,
            cycles: s.count,
            by_status: std::mem::take(&mut s.by_status),
            errors: std::mem::take(&mut s.errors),
            report_cycles: s.report.take(),
        })
    }
}
