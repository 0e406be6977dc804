//! The scheduler of a run: which cycle windows an inclinometer sample falls in, and when a
//! window is closed and goes to the solver (here, or on the solver thread).

use super::solver::{Job, Worker, BATCH};
use super::Pipeline;
use crate::pipeline::segment::CycleDef;

impl Pipeline {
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
