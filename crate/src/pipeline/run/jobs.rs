//! A run split over two workers (the browser's counterpart of the native reader and solver
//! threads, `docs/performance.md`): the reader run ([`Pipeline::emit_jobs`]) reads both logs
//! and hands every closed window out as an encoded job ([`super::job_codec`]); the solver run
//! ([`Pipeline::push_jobs`]), set up like any run (design axis, outputs, observers), solves
//! them and ends with the reader's accounting, giving the same outputs as one run reading and
//! solving.

use super::job_codec::{JobReader, Record};
use super::{InclStage, Pipeline, Solving, State};
use super::{ReadEnd, Tally};
use crate::pipeline::error::PipelineError;
use crate::pipeline::reader::ChunkedCsv;

impl Pipeline {
    /// The closed windows are encoded as jobs (taken with [`Pipeline::take_jobs`]) instead of
    /// solved here; end the run with [`Pipeline::finish_jobs`]. Call before
    /// `end_total_station`.
    pub fn emit_jobs(&mut self) -> Result<(), PipelineError> {
        let State::TotalStation(t) = &mut self.state else {
            return Err(PipelineError::Order("emit_jobs after end_total_station"));
        };
        t.emit = true;
        Ok(())
    }

    /// The encoded jobs since the last take (the cycle count first, after
    /// `end_total_station`); empty when not emitting.
    pub fn take_jobs(&mut self) -> Vec<u8> {
        match &mut self.state {
            State::Inclinometer(i) => match &mut i.solving {
                Solving::Encode(w) => w.take(),
                _ => Vec::new(),
            },
            _ => Vec::new(),
        }
    }

    /// Ends an emitting run's logs: the last jobs and the reader's end record (both logs'
    /// accounting), to be pushed to the solver run.
    pub fn finish_jobs(mut self) -> Result<Vec<u8>, PipelineError> {
        let (solving, outside) = self.end_reading()?;
        let Solving::Encode(mut w) = solving else {
            return Err(PipelineError::Order("finish_jobs without emit_jobs"));
        };
        w.end(&ReadEnd {
            ts: Tally::of(&self.ts),
            incl: Tally::of(&self.incl),
            outside,
        });
        Ok(w.take())
    }

    /// Encoded jobs of a reader run (instead of the logs): solved as they come. End with
    /// `finish` / `finish_streaming` after the reader's end record.
    pub fn push_jobs(&mut self, bytes: &[u8]) -> Result<(), PipelineError> {
        let mut r = JobReader::new(bytes);
        while let Some(rec) = r.next_record().map_err(PipelineError::Jobs)? {
            match rec {
                Record::Begin { cycles, rings } => self.begin_jobs(cycles, rings)?,
                Record::Job(job) => {
                    let i = self.fed_stage()?;
                    match &mut i.solving {
                        Solving::Here(s) => s.job(job),
                        Solving::Thread(w) => w.push(job),
                        Solving::Encode(w) => w.job(&job),
                    }
                }
                Record::End(end) => self.fed_stage()?.fed.as_mut().map_or((), |f| {
                    f.1 = Some(*end);
                }),
            }
        }
        Ok(())
    }

    fn fed_stage(&mut self) -> Result<&mut InclStage, PipelineError> {
        match &mut self.state {
            State::Inclinometer(i) if i.fed.is_some() => Ok(i),
            _ => Err(PipelineError::Order(
                "a cycle job before the jobs' begin record",
            )),
        }
    }

    /// The reader has fixed the cycles: the solver starts as at `end_total_station`.
    fn begin_jobs(&mut self, cycles: usize, rings: bool) -> Result<(), PipelineError> {
        match &self.state {
            State::TotalStation(t) if !t.emit => {}
            State::TotalStation(_) => {
                return Err(PipelineError::Order("push_jobs on a run that emits jobs"))
            }
            _ => return Err(PipelineError::Order("jobs begin twice, or after the logs")),
        }
        let State::TotalStation(t) = std::mem::replace(&mut self.state, State::Ended) else {
            return Err(PipelineError::Order("the total-station stage ended"));
        };
        let solving = self.start_solving(t.solver, cycles, rings, t.thread);
        self.state = State::Inclinometer(Box::new(InclStage {
            csv: ChunkedCsv::default(),
            reader: None,
            cycles: Vec::new(),
            measuring_order: None,
            by_start: Vec::new(),
            next_open: 0,
            open: Vec::new(),
            window_hint: 0,
            outside: 0,
            solving,
            fed: Some((cycles, None)),
        }));
        Ok(())
    }
}
