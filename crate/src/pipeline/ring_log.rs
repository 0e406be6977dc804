//! The run's ring table (`docs/steering.md` "Ring table") with its steering on request: a
//! ring's row shows the prognosis and the correction curve of the ring's last cycle only, so
//! instead of computing them for every solved cycle, each kept cycle carries its tail, head and
//! covariance (`RingCycle::steering_input`) and the rows' last cycles get their prognosis and
//! correction curve when the rows are read. The same functions on the same numbers as per
//! cycle: the rows are the same, bit for bit.

use super::steering::{ring_cycle, RingRecord};
use super::Solved;
use crate::design_axis::DesignAxis;
use crate::steering::rings::RingTable;
use crate::steering::{correction, prognosis, SteeringParams};
use std::sync::Arc;

/// The ring table and the steering it computes its rows' prognoses with.
#[derive(Debug)]
pub struct RingLog {
    table: RingTable,
    /// The design axis and the steering parameters (set with the first cycle).
    steering: Option<(Arc<DesignAxis>, SteeringParams)>,
}

impl RingLog {
    pub fn new(table: RingTable) -> RingLog {
        RingLog {
            table,
            steering: None,
        }
    }

    /// Adds a solved cycle (`ring`: the log's `ring` column).
    pub fn push(
        &mut self,
        cycle: &str,
        ring: Option<&str>,
        s: &Solved,
        axis: &Arc<DesignAxis>,
        params: &SteeringParams,
    ) {
        if self.steering.is_none() {
            self.steering = Some((axis.clone(), *params));
        }
        self.table.push(ring_cycle(cycle, ring, s));
    }

    /// The rows, each with its last cycle's prognosis at the horizon (`ahead_rings` rings)
    /// and correction curve.
    pub fn records(&self) -> Vec<RingRecord> {
        let mut rows = self.table.rows();
        if let Some((axis, p)) = &self.steering {
            let ahead = p.ahead_m(p.ahead_rings);
            for l in rows.iter_mut().filter_map(|r| r.last.as_mut()) {
                let Some(k) = l.steering_input else {
                    continue;
                };
                let axis = axis.as_ref();
                l.prognosis = prognosis(axis, k.tail_m, k.head_m, &k.d_tail_head_m2, ahead)
                    .head
                    .map(|h| (ahead, h));
                l.correction =
                    correction(axis, k.tail_m, k.head_m, p).map(|c| (c.rejoin_m, c.feasible));
            }
        }
        rows.iter().map(RingRecord::from).collect()
    }
}
