//! Reading the two logs: the total-station log whole (its cycles and windows are fixed at
//! `end_total_station`, the state's first transition), then the inclinometer log chunk by chunk
//! until `end` (the second).

use super::solver::Solver;
#[cfg(not(target_arch = "wasm32"))]
use super::solver::Worker;
use super::{InclStage, Pipeline, Sink, Solving, State, TsStage};
use crate::pipeline::error::PipelineError;
use crate::pipeline::export;
use crate::pipeline::import::LogMapping;
use crate::pipeline::project::Project;
use crate::pipeline::reader::{ChunkedCsv, Fields, Header, HeaderError};
use crate::pipeline::rows::{FileState, InclRows, TsRows};
use crate::pipeline::timefmt::TimeFormat;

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

fn ts_rows(project: &Project, name: &str, h: &Header) -> Result<TsRows, PipelineError> {
    TsRows::new(name, h, &project.ts_map, project.is_polar(), project.polar)
}

fn incl_rows(project: &Project, name: &str, h: &Header) -> Result<InclRows, PipelineError> {
    InclRows::new(
        name,
        h,
        &project.incl_map,
        project.json.inclinometer.range_deg,
    )
}

/// A write error of the streamed outputs so far.
fn write_error(solver: &mut Solver) -> Result<(), PipelineError> {
    if let Sink::Stream(s) = &mut solver.sink {
        if let Some(e) = s.error.take() {
            return Err(PipelineError::Write(e.to_string()));
        }
    }
    Ok(())
}

impl Pipeline {
    /// Total-station bytes.
    pub fn push_total_station(&mut self, chunk: &[u8]) -> Result<(), PipelineError> {
        let State::TotalStation(t) = &mut self.state else {
            return Err(PipelineError::Order(
                "total-station data after end_total_station",
            ));
        };
        let mut csv = std::mem::take(&mut t.csv);
        let r = csv.push_records(chunk, &mut |h, line, f| self.ts_record(h, line, f));
        let State::TotalStation(t) = &mut self.state else {
            return Err(PipelineError::Order("the total-station stage ended"));
        };
        t.csv = csv;
        r.map_err(|e| header_error(&self.ts_name, e))?;
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        if let (None, Some(h)) = (&t.reader, t.csv.header().filter(|h| h.present)) {
            t.reader = Some(ts_rows(&self.project, &self.ts_name, h)?);
        }
        Ok(())
    }

    fn ts_record(&mut self, h: &Header, line: u64, fields: Fields<'_>) {
        let State::TotalStation(t) = &mut self.state else {
            return;
        };
        if self.error.is_some() {
            return;
        }
        if t.reader.is_none() {
            match ts_rows(&self.project, &self.ts_name, h) {
                Ok(r) => t.reader = Some(r),
                Err(e) => {
                    self.error = Some(e);
                    return;
                }
            }
        }
        let Some(reader) = &t.reader else {
            return;
        };
        let frame = &self.project.setup.frame;
        let index = |name: &str| frame.prism_index(name);
        if let Some(row) = reader.read_fields(&mut self.ts, line, fields, &index) {
            t.segmenter.push(row);
        }
    }

    /// Ends the total-station log: its cycles and windows are now fixed.
    pub fn end_total_station(&mut self) -> Result<(), PipelineError> {
        let State::TotalStation(t) = &mut self.state else {
            return Err(PipelineError::Order("end_total_station called twice"));
        };
        let mut csv = std::mem::take(&mut t.csv);
        let r = csv.finish_records(&mut |h, line, f| self.ts_record(h, line, f));
        r.map_err(|e| header_error(&self.ts_name, e))?;
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        let Some(header) = csv.header() else {
            return Err(PipelineError::NoHeader {
                file: self.ts_name.clone(),
            });
        };
        // A header without data rows still needs its columns checked.
        let State::TotalStation(t) = &mut self.state else {
            return Err(PipelineError::Order("the total-station stage ended"));
        };
        if t.reader.is_none() {
            t.reader = Some(ts_rows(&self.project, &self.ts_name, header)?);
        }
        nothing_matched(&self.ts_name, &self.project.ts_map, &self.ts)?;
        let State::TotalStation(t) = std::mem::replace(&mut self.state, State::Ended) else {
            return Err(PipelineError::Order("the total-station stage ended"));
        };
        let TsStage {
            mut segmenter,
            solver,
            thread,
            emit,
            ..
        } = *t;
        let cycles = segmenter.cycles();
        let prisms = &self.project.setup.frame.prisms;
        let measuring_order = segmenter
            .measuring_order()
            .map(|o| o.iter().map(|&k| prisms[k].name.clone()).collect());
        let rings = cycles.iter().any(|c| c.ring.is_some());
        let solving = if emit {
            let mut w = super::job_codec::JobWriter::default();
            w.begin(cycles.len(), rings);
            Solving::Encode(w)
        } else {
            self.start_solving(solver, cycles.len(), rings, thread)
        };
        let by_start =
            crate::order::order_by(cycles.len(), |i| crate::order::i64_key(cycles[i].lo_ns));
        self.state = State::Inclinometer(Box::new(InclStage {
            csv: ChunkedCsv::with_options(self.project.incl_map.read),
            reader: None,
            cycles,
            measuring_order,
            by_start,
            next_open: 0,
            open: Vec::new(),
            window_hint: 0,
            outside: 0,
            solving,
            fed: None,
        }));
        Ok(())
    }

    /// The cycles are fixed (`rings`: whether they name rings): the solver's ring table and
    /// the streamed outputs' header, and where the solving happens.
    pub(super) fn start_solving(
        &mut self,
        mut solver: Box<Solver>,
        cycles: usize,
        rings: bool,
        thread: bool,
    ) -> Solving {
        self.attach_rings(rings, &mut solver);
        solver.observers.begin(crate::pipeline::RunSize {
            cycles,
            kept_samples: solver.keep.map_or(0, |k| k.0),
        });
        if let Sink::Stream(s) = &mut solver.sink {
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
            s.begin(&columns);
        }
        #[cfg(not(target_arch = "wasm32"))]
        if thread {
            return Solving::Thread(Worker::spawn(solver));
        }
        let _ = thread;
        Solving::Here(solver)
    }

    /// Inclinometer bytes.
    pub fn push_inclinometer(&mut self, chunk: &[u8]) -> Result<(), PipelineError> {
        let State::Inclinometer(i) = &mut self.state else {
            return Err(PipelineError::Order(
                "inclinometer data before end_total_station",
            ));
        };
        let mut csv = std::mem::take(&mut i.csv);
        let r = csv.push_records(chunk, &mut |h, line, f| self.incl_record(h, line, f));
        let State::Inclinometer(i) = &mut self.state else {
            return Err(PipelineError::Order("the inclinometer stage ended"));
        };
        i.csv = csv;
        r.map_err(|e| header_error(&self.incl_name, e))?;
        self.take_error()?;
        let State::Inclinometer(i) = &mut self.state else {
            return Err(PipelineError::Order("the inclinometer stage ended"));
        };
        if let (None, Some(h)) = (&i.reader, i.csv.header().filter(|h| h.present)) {
            i.reader = Some(incl_rows(&self.project, &self.incl_name, h)?);
        }
        Ok(())
    }

    /// A record's error, or a write error of the streamed outputs so far.
    fn take_error(&mut self) -> Result<(), PipelineError> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        match &mut self.state {
            State::Inclinometer(i) => match &mut i.solving {
                Solving::Here(s) => write_error(s),
                Solving::Thread(_) | Solving::Encode(_) => Ok(()),
            },
            _ => Ok(()),
        }
    }

    fn incl_record(&mut self, h: &Header, line: u64, fields: Fields<'_>) {
        let State::Inclinometer(i) = &mut self.state else {
            return;
        };
        if self.error.is_some() {
            return;
        }
        if i.reader.is_none() {
            match incl_rows(&self.project, &self.incl_name, h) {
                Ok(r) => i.reader = Some(r),
                Err(e) => {
                    self.error = Some(e);
                    return;
                }
            }
        }
        let Some(reader) = &i.reader else {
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
        i.sample(s.ns, s.reading);
    }

    /// Ends the inclinometer log and solves the remaining cycles: the solver (back from its
    /// thread) and the count of samples outside every window.
    pub(super) fn end(&mut self) -> Result<(Box<Solver>, usize), PipelineError> {
        let (solving, outside) = self.end_reading()?;
        let mut solver = match solving {
            Solving::Here(s) => s,
            Solving::Thread(w) => w.join()?,
            Solving::Encode(_) => {
                return Err(PipelineError::Order(
                    "finish on a run that emits jobs (use finish_jobs)",
                ))
            }
        };
        write_error(&mut solver)?;
        solver
            .observers
            .finish()
            .map_err(|e| PipelineError::Write(e.to_string()))?;
        Ok((solver, outside))
    }

    /// Ends the inclinometer log (a run fed jobs: checks that the reader's end came) and closes
    /// the remaining windows: where they went, and the count of samples outside every window.
    pub(super) fn end_reading(&mut self) -> Result<(Solving, usize), PipelineError> {
        let State::Inclinometer(i) = &mut self.state else {
            return Err(PipelineError::Order("finish before end_total_station"));
        };
        if let Some((_, end)) = &mut i.fed {
            let end = end.take().ok_or(PipelineError::Order(
                "finish before the reader's end record (push_jobs)",
            ))?;
            self.ts = end.ts.into_state();
            self.incl = end.incl.into_state();
            let State::Inclinometer(i) = std::mem::replace(&mut self.state, State::Ended) else {
                return Err(PipelineError::Order("the inclinometer stage ended"));
            };
            return Ok((i.solving, end.outside));
        }
        let mut csv = std::mem::take(&mut i.csv);
        let r = csv.finish_records(&mut |h, line, f| self.incl_record(h, line, f));
        r.map_err(|e| header_error(&self.incl_name, e))?;
        self.take_error()?;
        let Some(header) = csv.header() else {
            return Err(PipelineError::NoHeader {
                file: self.incl_name.clone(),
            });
        };
        let State::Inclinometer(i) = &mut self.state else {
            return Err(PipelineError::Order("the inclinometer stage ended"));
        };
        if i.reader.is_none() {
            i.reader = Some(incl_rows(&self.project, &self.incl_name, header)?);
        }
        nothing_matched(&self.incl_name, &self.project.incl_map, &self.incl)?;
        let State::Inclinometer(mut i) = std::mem::replace(&mut self.state, State::Ended) else {
            return Err(PipelineError::Order("the inclinometer stage ended"));
        };
        for (c, s) in std::mem::take(&mut i.open) {
            i.close(c, s);
        }
        while let Some(&c) = i.by_start.get(i.next_open) {
            i.next_open += 1;
            i.close(c, Vec::new());
        }
        Ok((i.solving, i.outside))
    }
}
