//! The run's ring table (`docs/steering.md` "Ring table") with its steering on request: a
//! ring's row shows the prognosis and the correction curve of the ring's last cycle only, so
//! instead of computing them for every solved cycle, the table keeps each ring's last cycle's
//! tail, head and covariance (a few hundred bytes a ring) and computes its prognosis and
//! correction curve when the rows are read. The same functions on the same numbers as per
//! cycle: the rows are the same, bit for bit.

use super::steering::{ring_cycle, RingRecord};
use super::Solved;
use crate::design_axis::DesignAxis;
use crate::steering::rings::RingTable;
use crate::steering::{correction, prognosis, SteeringParams};
use std::collections::HashMap;
use std::sync::Arc;

/// What a ring's steering is made from: its last cycle's tail, head and their covariance.
#[derive(Debug, Clone, Copy)]
struct Last {
    tail_m: [f64; 3],
    head_m: [f64; 3],
    d_tail_head_m2: [[f64; 6]; 6],
}

/// The ring table and the steering inputs of each ring's last cycle.
#[derive(Debug)]
pub struct RingLog {
    table: RingTable,
    /// The design axis and the steering parameters (set with the first cycle).
    steering: Option<(Arc<DesignAxis>, SteeringParams)>,
    /// By cycle id: the rings' last cycles only.
    last: HashMap<String, Last>,
}

impl RingLog {
    pub fn new(table: RingTable) -> RingLog {
        RingLog {
            table,
            steering: None,
            last: HashMap::new(),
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
        self.last.insert(
            cycle.to_string(),
            Last {
                tail_m: s.tail_m,
                head_m: s.head_m,
                d_tail_head_m2: s.d_tail_head_m2,
            },
        );
        // the cycle that is no ring's last any more (or that belongs to no ring)
        if let Some(gone) = self.table.push(ring_cycle(cycle, ring, s)) {
            self.last.remove(&gone);
        }
    }

    /// The rows, each with its last cycle's prognosis at the horizon (`ahead_rings` rings)
    /// and correction curve.
    pub fn records(&self) -> Vec<RingRecord> {
        let mut rows = self.table.rows();
        if let Some((axis, p)) = &self.steering {
            let ahead = p.ahead_m(p.ahead_rings);
            for l in rows.iter_mut().filter_map(|r| r.last.as_mut()) {
                let Some(k) = self.last.get(&l.cycle) else {
                    continue;
                };
                l.prognosis =
                    prognosis(axis.as_ref(), k.tail_m, k.head_m, &k.d_tail_head_m2, ahead)
                        .head
                        .map(|h| (ahead, h));
                l.correction = correction(axis.as_ref(), k.tail_m, k.head_m, p)
                    .map(|c| (c.rejoin_m, c.feasible));
            }
        }
        rows.iter().map(RingRecord::from).collect()
    }
}
