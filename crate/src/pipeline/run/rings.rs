//! The run's ring table (`docs/steering.md` "Ring table"): the rings file's rings and/or the
//! rings the total-station log's `ring` column names, filled as the cycles are solved and
//! handed out with the run's results ([`crate::pipeline::Output::rings`]).

use super::solver::Solver;
use super::Pipeline;
use crate::pipeline::error::PipelineError;
use crate::pipeline::ring_log::RingLog;
use crate::pipeline::steering::{ring_rows, RingCollector, RingRecord, SharedRingTable};
use crate::steering::rings::{Ring, RingTable};
use std::sync::{Arc, Mutex};

impl Pipeline {
    /// The run's ring table with the rings file's `rings` (empty: only the rings the log's
    /// `ring` column names). Needs the design axis (set it first); call before the
    /// inclinometer log. Without this call a ring table is still made when the log has a
    /// `ring` column and the run has a design axis.
    pub fn ring_table(&mut self, rings: Vec<Ring>) -> Result<SharedRingTable, PipelineError> {
        if self.axis.is_none() {
            return Err(PipelineError::Order("the ring table needs a design axis"));
        }
        if self.incl.read > 0 {
            return Err(PipelineError::Order("ring_table after the solving started"));
        }
        let ring_length = self.project.steering.ring_length_m;
        let t = self.ring_table.get_or_insert_with(|| {
            Arc::new(Mutex::new(RingLog::new(RingTable::from_log(ring_length))))
        });
        *t.lock().unwrap_or_else(|e| e.into_inner()) =
            RingLog::new(RingTable::new(rings, ring_length));
        Ok(t.clone())
    }

    /// At the end of the total-station log: a ring table when the log named rings (`named`:
    /// a cycle has a ring), and the observer (on `solver`) that fills it.
    pub(super) fn attach_rings(&mut self, named: bool, solver: &mut Solver) {
        let Some(axis) = self.axis.clone() else {
            return;
        };
        if self.ring_table.is_none() && named {
            let t = RingTable::from_log(self.project.steering.ring_length_m);
            self.ring_table = Some(Arc::new(Mutex::new(RingLog::new(t))));
        }
        if let Some(t) = &self.ring_table {
            solver.observers.add(Box::new(RingCollector {
                axis,
                params: self.project.steering,
                table: t.clone(),
            }));
        }
    }

    /// The ring table's rows at the end of the run (`None`: no rings known).
    pub(super) fn ring_records(&mut self) -> Option<Vec<RingRecord>> {
        self.ring_table.take().map(|t| ring_rows(&t))
    }
}
