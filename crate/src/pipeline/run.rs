//! The streaming run: the total-station log whole, then the inclinometer log chunk by chunk.
//! Each inclinometer sample goes to every open cycle window holding it; a cycle is solved as soon
//! as a sample beyond its window arrives (or at the end), and its samples are dropped, so memory
//! does not grow with the inclinometer log.

use super::error::PipelineError;
use super::project::Project;
use super::reader::{ChunkedCsv, RawRow};
use super::rows::{FileState, InclRows, Rejection, TsRow, TsRows};
use super::segment::{segment, CycleDef};
use super::solve::{solve, AxisColumns, CycleResult, Outcome};
use crate::design_axis::DesignAxis;
use serde::Serialize;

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
        DesignAxisSummary { source, start_chainage_m: axis.start_chainage(), end_chainage_m: axis.end_chainage(), tolerance_mm }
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

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    TotalStation,
    Inclinometer,
}

/// A chunked run. Call order: `push_total_station`*, `end_total_station`,
/// `push_inclinometer`*, `finish`.
#[derive(Debug)]
pub struct Pipeline {
    project: Project,
    axis: Option<DesignAxis>,
    ts_name: String,
    incl_name: String,
    stage: Stage,
    ts_csv: ChunkedCsv,
    ts_reader: Option<TsRows>,
    ts: FileState,
    ts_rows: Vec<TsRow>,
    incl_csv: ChunkedCsv,
    incl_reader: Option<InclRows>,
    incl: FileState,
    cycles: Vec<CycleDef>,
    /// Cycle indices by window start; `cycles[by_start[next_open..]]` are not yet open.
    by_start: Vec<usize>,
    next_open: usize,
    /// Open windows with their samples so far.
    open: Vec<(usize, Vec<[f64; 2]>)>,
    results: Vec<Option<CycleResult>>,
    solved: usize,
    outside: usize,
}

impl Pipeline {
    /// `ts_name`/`incl_name` are the paths printed in messages.
    pub fn new(project: Project, ts_name: &str, incl_name: &str) -> Pipeline {
        Pipeline {
            project,
            axis: None,
            ts_name: ts_name.to_string(),
            incl_name: incl_name.to_string(),
            stage: Stage::TotalStation,
            ts_csv: ChunkedCsv::new(),
            ts_reader: None,
            ts: FileState::default(),
            ts_rows: Vec::new(),
            incl_csv: ChunkedCsv::new(),
            incl_reader: None,
            incl: FileState::default(),
            cycles: Vec::new(),
            by_start: Vec::new(),
            next_open: 0,
            open: Vec::new(),
            results: Vec::new(),
            solved: 0,
            outside: 0,
        }
    }

    /// Parses the project file and starts a run.
    pub fn from_project_json(project_json: &str, ts_name: &str, incl_name: &str) -> Result<Pipeline, PipelineError> {
        Ok(Pipeline::new(Project::parse(project_json)?, ts_name, incl_name))
    }

    /// Gives the run a design axis: every solved cycle then gets its design-axis fields, with
    /// the project's alarm tolerance. Call before `end_total_station`.
    pub fn set_design_axis(&mut self, axis: DesignAxis) -> Result<(), PipelineError> {
        if self.stage != Stage::TotalStation {
            return Err(PipelineError::Order("set_design_axis after end_total_station"));
        }
        self.axis = Some(axis);
        Ok(())
    }

    /// Cycles known (after `end_total_station`) and cycles solved so far, for progress.
    pub fn cycle_count(&self) -> usize {
        self.cycles.len()
    }

    pub fn cycles_solved(&self) -> usize {
        self.solved
    }

    /// Total-station bytes.
    pub fn push_total_station(&mut self, chunk: &[u8]) -> Result<(), PipelineError> {
        if self.stage != Stage::TotalStation {
            return Err(PipelineError::Order("total-station data after end_total_station"));
        }
        let mut rows = Vec::new();
        self.ts_csv.push(chunk, &mut |_, r| rows.push(r));
        self.ts_take(rows)
    }

    fn ts_take(&mut self, rows: Vec<RawRow>) -> Result<(), PipelineError> {
        if self.ts_reader.is_none() {
            let Some(h) = self.ts_csv.header() else { return Ok(()) };
            self.ts_reader = Some(TsRows::new(&self.ts_name, h, self.project.is_polar())?);
        }
        let (Some(reader), frame) = (&self.ts_reader, &self.project.setup.frame) else { return Ok(()) };
        let index = |name: &str| frame.prism_index(name);
        for r in &rows {
            if let Some(row) = reader.read(&mut self.ts, r, &index) {
                self.ts_rows.push(row);
            }
        }
        Ok(())
    }

    /// Ends the total-station log: its cycles and windows are now fixed.
    pub fn end_total_station(&mut self) -> Result<(), PipelineError> {
        if self.stage != Stage::TotalStation {
            return Err(PipelineError::Order("end_total_station called twice"));
        }
        let mut rows = Vec::new();
        self.ts_csv.finish(&mut |_, r| rows.push(r));
        self.ts_take(rows)?;
        if self.ts_csv.header().is_none() {
            return Err(PipelineError::NoHeader { file: self.ts_name.clone() });
        }
        self.cycles = segment(std::mem::take(&mut self.ts_rows), self.project.max_gap_ns, self.project.margin_ns);
        self.by_start = (0..self.cycles.len()).collect();
        self.by_start.sort_by_key(|&i| self.cycles[i].lo_ns);
        self.results = vec![None; self.cycles.len()];
        self.stage = Stage::Inclinometer;
        Ok(())
    }

    /// Inclinometer bytes.
    pub fn push_inclinometer(&mut self, chunk: &[u8]) -> Result<(), PipelineError> {
        if self.stage != Stage::Inclinometer {
            return Err(PipelineError::Order("inclinometer data before end_total_station"));
        }
        let mut rows = Vec::new();
        self.incl_csv.push(chunk, &mut |_, r| rows.push(r));
        self.incl_take(rows)
    }

    fn incl_take(&mut self, rows: Vec<RawRow>) -> Result<(), PipelineError> {
        if self.incl_reader.is_none() {
            let Some(h) = self.incl_csv.header() else { return Ok(()) };
            self.incl_reader = Some(InclRows::new(&self.incl_name, h)?);
        }
        let Some(reader) = self.incl_reader.clone() else { return Ok(()) };
        for r in &rows {
            let first = self.incl.accepted == 0;
            let Some(s) = reader.read(&mut self.incl, r) else { continue };
            if first {
                if let Some(k) = self.ts.kind.filter(|&k| k != s.time.kind) {
                    return Err(PipelineError::MixedTimeKinds {
                        ts_file: self.ts_name.clone(),
                        ts_kind: k.as_str(),
                        incl_file: self.incl_name.clone(),
                        incl_kind: s.time.kind.as_str(),
                    });
                }
            }
            self.sample(s.time.ns, s.reading);
        }
        Ok(())
    }

    fn close(&mut self, i: usize, samples: &[[f64; 2]]) {
        let mut r = solve(&self.project, &self.cycles[i], samples);
        if let (Some(axis), Outcome::Solved(s)) = (&self.axis, &mut r.outcome) {
            s.design_axis = Some(AxisColumns::compute(axis, self.project.tolerance_mm(), s));
        }
        self.results[i] = Some(r);
        self.solved += 1;
    }

    fn sample(&mut self, t: i64, reading: [f64; 2]) {
        let mut k = 0;
        while k < self.open.len() {
            if self.cycles[self.open[k].0].hi_ns < t {
                let (i, s) = self.open.swap_remove(k);
                self.close(i, &s);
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
                self.close(i, &[]);
            } else {
                self.open.push((i, Vec::new()));
            }
        }
        if self.open.is_empty() {
            self.outside += 1;
        }
        for (_, s) in &mut self.open {
            s.push(reading);
        }
    }

    /// Ends the inclinometer log, solves the remaining cycles and returns the output.
    pub fn finish(mut self) -> Result<Output, PipelineError> {
        if self.stage != Stage::Inclinometer {
            return Err(PipelineError::Order("finish before end_total_station"));
        }
        let mut rows = Vec::new();
        self.incl_csv.finish(&mut |_, r| rows.push(r));
        self.incl_take(rows)?;
        if self.incl_csv.header().is_none() {
            return Err(PipelineError::NoHeader { file: self.incl_name.clone() });
        }
        for (i, s) in std::mem::take(&mut self.open) {
            self.close(i, &s);
        }
        while let Some(&i) = self.by_start.get(self.next_open) {
            self.next_open += 1;
            self.close(i, &[]);
        }
        let summary = |path: &str, st: FileState, outside: Option<usize>| FileSummary {
            path: path.to_string(),
            rows_read: st.read,
            accepted: st.accepted,
            rejected: st.rejections.len(),
            outside_any_cycle: outside,
            time_kind: st.kind.map(|k| k.as_str()),
            rejections: st.rejections,
        };
        Ok(Output {
            total_station: summary(&self.ts_name, self.ts, None),
            inclinometer: summary(&self.incl_name, self.incl, Some(self.outside)),
            design_axis: self.axis.as_ref().map(|a| DesignAxisSummary::new(a, self.project.tolerance_mm())),
            cycles: self.results.into_iter().flatten().collect(),
            project: self.project,
        })
    }
}
