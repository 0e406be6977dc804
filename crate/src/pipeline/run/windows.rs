//! The scheduler of a run: which cycle windows an inclinometer sample falls in, and when a
//! window is closed and goes to the solver (here, or on the solver thread).

use super::{InclStage, Solving};
use crate::pipeline::segment::CycleDef;

impl InclStage {
    pub(super) fn close(&mut self, i: usize, samples: Vec<[f64; 2]>) {
        // The cycle's definition goes to the solver; only its window stays.
        let c = &mut self.cycles[i];
        let empty = CycleDef {
            id: String::new(),
            rows: Vec::new(),
            lo_ns: c.lo_ns,
            hi_ns: c.hi_ns,
            time: crate::pipeline::time::Time {
                text: String::new(),
                ..c.time
            },
            ring: None,
        };
        let def = std::mem::replace(c, empty);
        let job = (i, def, samples);
        match &mut self.solving {
            Solving::Here(solver) => solver.job(job),
            Solving::Thread(w) => w.push(job),
            Solving::Encode(w) => w.job(&job),
        }
    }

    pub(super) fn sample(&mut self, t: i64, reading: [f64; 2]) {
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
}
