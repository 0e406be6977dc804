//! The typed, columnar results of a run for the app (issue 12 "One typed contract"): per cycle
//! the results CSV's fields (formats.md "Results CSV") as numbers, the quality figures and the
//! robust estimate of the JSON export (`solved.global_test`, `.ellipses`, `.robust`), and per
//! cycle its residual rows (formats.md "Residuals CSV") and kept samples. One `Vec` per field;
//! `NaN` where the CSV field is empty (or the JSON key absent). Filled as the cycles are
//! emitted ([`CycleObserver`]), so a streaming run need not keep its cycles.
//!
//! The transport (wasm) hands each column over as a typed array, by name: a new per-cycle
//! number is one more name in [`CYCLE_F64`] and one more value in [`cycle_numbers`].

use super::{CycleResult, Outcome};
use crate::pipeline::time::parse_time_ns;
use crate::pipeline::{CycleObserver, RunSize};
use std::sync::{Arc, Mutex};

/// The per-cycle number columns, in the order of [`cycle_numbers`]. The results CSV's columns
/// keep their CSV names; `alarm`, `global_passed`: 1/0 (`NaN`: empty).
pub const CYCLE_F64: [&str; 60] = [
    "t_s",
    "prisms",
    "incl_samples",
    "incl_rejected",
    "tail_x",
    "tail_y",
    "tail_z",
    "head_x",
    "head_y",
    "head_z",
    "pitch_deg",
    "roll_deg",
    "yaw_deg",
    "sd_tail_x_mm",
    "sd_tail_y_mm",
    "sd_tail_z_mm",
    "sd_head_x_mm",
    "sd_head_y_mm",
    "sd_head_z_mm",
    "sigma0",
    "flagged",
    "chainage_tail_m",
    "hdev_tail_mm",
    "vdev_tail_mm",
    "chainage_head_m",
    "hdev_head_mm",
    "vdev_head_mm",
    "alarm",
    "sd_hdev_tail_mm",
    "sd_vdev_tail_mm",
    "sd_hdev_head_mm",
    "sd_vdev_head_mm",
    "redundancy",
    "global_redundancy",
    "global_sigma0_sq",
    "global_lower",
    "global_upper",
    "global_passed",
    "critical_value",
    "delta0",
    "ellipse_tail_a_mm",
    "ellipse_tail_b_mm",
    "ellipse_tail_azimuth_deg",
    "ellipse_head_a_mm",
    "ellipse_head_b_mm",
    "ellipse_head_azimuth_deg",
    "robust_pitch_deg",
    "robust_roll_deg",
    "robust_sigma_d_deg",
    "robust_d0_00",
    "robust_d0_01",
    "robust_d0_10",
    "robust_d0_11",
    "robust_n_rejected",
    "robust_n_downweighted",
    "robust_iterations",
    "robust_converged",
    "residual_rows",
    "kept_samples",
    "alpha",
];

/// The residual row columns (formats.md "Residuals CSV"), `NaN` where the CSV field is empty.
pub const RESIDUAL_F64: [&str; 6] = [
    "residual",
    "w",
    "redundancy",
    "mdb",
    "ext_tail_mm",
    "ext_head_mm",
];

/// Status codes of [`ResultTable::status_code`].
pub const STATUS_OK: u8 = 0;
pub const STATUS_PRISMS_ONLY: u8 = 1;
pub const STATUS_PRISM_EXCLUDED: u8 = 2;
pub const STATUS_ERROR: u8 = 3;

/// The status code of a cycle (`ok`, `prisms-only`, `prism-excluded`, error).
pub fn status_code(c: &CycleResult) -> u8 {
    match &c.outcome {
        Outcome::Error(_) => STATUS_ERROR,
        Outcome::Solved(s) => match s.status {
            "ok" => STATUS_OK,
            "prisms-only" => STATUS_PRISMS_ONLY,
            "prism-excluded" => STATUS_PRISM_EXCLUDED,
            _ => STATUS_ERROR,
        },
    }
}

const NAN: f64 = f64::NAN;

fn o(v: Option<f64>) -> f64 {
    v.unwrap_or(NAN)
}

fn b(v: bool) -> f64 {
    f64::from(u8::from(v))
}

/// A cycle's numbers, in the order of [`CYCLE_F64`].
pub fn cycle_numbers(c: &CycleResult) -> [f64; CYCLE_F64.len()] {
    let mut v = [NAN; CYCLE_F64.len()];
    v[0] = parse_time_ns(c.time.trim(), false).map_or(NAN, |(ns, _)| ns as f64 / 1e9);
    v[1] = c.prisms as f64;
    v[2] = c.incl_samples as f64;
    let Outcome::Solved(s) = &c.outcome else {
        return v;
    };
    v[3] = o(s.incl_rejected.map(|n| n as f64));
    v[4..7].copy_from_slice(&s.tail_m);
    v[7..10].copy_from_slice(&s.head_m);
    v[10..13].copy_from_slice(&[s.pitch_deg, s.roll_deg, s.yaw_deg]);
    v[13..19].copy_from_slice(&s.sd_mm);
    v[19] = s.sigma0;
    v[20] = s.flagged as f64;
    if let Some(a) = &s.design_axis {
        if let Some(t) = &a.tail {
            v[21..24].copy_from_slice(&[t.chainage_m, t.hdev_mm, o(t.vdev_mm)]);
            v[28..30].copy_from_slice(&[t.sd_hdev_mm, o(t.sd_vdev_mm)]);
        }
        if let Some(h) = &a.head {
            v[24..27].copy_from_slice(&[h.chainage_m, h.hdev_mm, o(h.vdev_mm)]);
            v[30..32].copy_from_slice(&[h.sd_hdev_mm, o(h.sd_vdev_mm)]);
        }
        v[27] = o(a.alarm.map(b));
    }
    v[32] = s.redundancy as f64;
    if let Some(g) = &s.global_test {
        v[33..38].copy_from_slice(&[
            g.redundancy as f64,
            g.sigma0_sq,
            g.lower,
            g.upper,
            b(g.passed),
        ]);
    }
    v[38] = s.critical_value;
    v[39] = s.delta0;
    let (t, h) = (&s.ellipses.tail, &s.ellipses.head);
    v[40..46].copy_from_slice(&[t.a_mm, t.b_mm, t.azimuth_deg, h.a_mm, h.b_mm, h.azimuth_deg]);
    if let Some(r) = &s.robust {
        let d = &r.d0_deg2;
        v[46..57].copy_from_slice(&[
            r.estimate_deg[0],
            r.estimate_deg[1],
            r.sigma_d_deg,
            d[0][0],
            d[0][1],
            d[1][0],
            d[1][1],
            r.n_rejected as f64,
            r.n_downweighted as f64,
            r.iterations as f64,
            b(r.converged),
        ]);
    }
    v[57] = s.residuals.len() as f64;
    v[58] = s
        .robust
        .as_ref()
        .and_then(|r| r.samples_deg.as_ref())
        .map_or(0.0, |x| x.len() as f64);
    v[59] = s.alpha;
    v
}

/// The typed results of a run, filled cycle by cycle in cycle order.
#[derive(Debug, Clone, Default)]
pub struct ResultTable {
    /// Per cycle: the results CSV's `cycle`, `time`, `status` and `excluded` (`;`-joined) text.
    pub cycle: Vec<String>,
    pub time: Vec<String>,
    pub status: Vec<String>,
    pub excluded: Vec<String>,
    /// Per cycle: [`STATUS_OK`], [`STATUS_PRISMS_ONLY`], [`STATUS_PRISM_EXCLUDED`], [`STATUS_ERROR`].
    pub status_code: Vec<u8>,
    /// Per cycle: why it failed, typed (`cycle.*` of `crate::messages`; the status is
    /// `error: ` and its English text), `None` for a solved cycle.
    pub status_message: Vec<Option<crate::messages::Message>>,
    /// Per cycle, one column per name of [`CYCLE_F64`].
    pub numbers: Vec<Vec<f64>>,
    /// Cycle `i`'s residual rows are `residual_start[i]..residual_start[i + 1]` (length cycles + 1).
    pub residual_start: Vec<u32>,
    /// Per residual row: index into `names` of its observation and of its unit, `flagged` 0/1.
    pub residual_observation: Vec<u32>,
    pub residual_unit: Vec<u32>,
    pub residual_flagged: Vec<u8>,
    /// Per residual row, one column per name of [`RESIDUAL_F64`].
    pub residual_numbers: Vec<Vec<f64>>,
    /// The observation and unit names the residual rows refer to.
    pub names: Vec<String>,
    /// Cycle `i`'s kept samples are `sample_start[i]..sample_start[i + 1]` (length cycles + 1).
    pub sample_start: Vec<u32>,
    /// Per kept sample: pitch, roll (degrees), interleaved; and its final robust weight.
    pub samples_deg: Vec<f64>,
    pub sample_weights: Vec<f64>,
    /// The cycles and kept samples announced by [`Self::reserve`] (0: none).
    expected: (usize, usize),
}

impl ResultTable {
    pub fn new() -> ResultTable {
        ResultTable {
            numbers: vec![Vec::new(); CYCLE_F64.len()],
            residual_numbers: vec![Vec::new(); RESIDUAL_F64.len()],
            residual_start: vec![0],
            sample_start: vec![0],
            ..Default::default()
        }
    }

    /// Cycles so far.
    pub fn len(&self) -> usize {
        self.cycle.len()
    }

    pub fn is_empty(&self) -> bool {
        self.cycle.is_empty()
    }

    /// A per-cycle number column by its [`CYCLE_F64`] name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = CYCLE_F64.iter().position(|&n| n == name)?;
        Some(&self.numbers[i])
    }

    /// A residual column by its [`RESIDUAL_F64`] name.
    pub fn residual_column(&self, name: &str) -> Option<&[f64]> {
        let i = RESIDUAL_F64.iter().position(|&n| n == name)?;
        Some(&self.residual_numbers[i])
    }

    fn name(&mut self, s: &str) -> u32 {
        match self.names.iter().position(|n| n == s) {
            Some(i) => i as u32,
            None => {
                self.names.push(s.to_string());
                (self.names.len() - 1) as u32
            }
        }
    }

    /// Reserves room for `size.cycles` more cycles; the residual rows and kept samples are
    /// reserved at the first cycle that has some, for as many in each cycle still to come
    /// (the samples within `size.kept_samples`), see [`Self::push`].
    pub fn reserve(&mut self, size: RunSize) {
        if self.numbers.len() != CYCLE_F64.len() {
            *self = ResultTable::new();
        }
        let n = size.cycles;
        self.cycle.reserve(n);
        self.time.reserve(n);
        self.status.reserve(n);
        self.excluded.reserve(n);
        self.status_code.reserve(n);
        self.status_message.reserve(n);
        for col in &mut self.numbers {
            col.reserve(n);
        }
        self.residual_start.reserve(n);
        self.sample_start.reserve(n);
        self.expected = (self.len() + n, size.kept_samples);
    }

    /// At the first cycle with residual rows (kept samples): room for as many in each cycle
    /// still to come.
    fn reserve_rows(&mut self, s: &super::Solved) {
        let left = self.expected.0.saturating_sub(self.len());
        if self.residual_observation.capacity() == 0 {
            let n = s.residuals.len() * left;
            self.residual_observation.reserve(n);
            self.residual_unit.reserve(n);
            self.residual_flagged.reserve(n);
            for col in &mut self.residual_numbers {
                col.reserve(n);
            }
        }
        let kept = s.robust.as_ref().and_then(|r| r.samples_deg.as_ref());
        if let (Some(x), 0) = (kept, self.sample_weights.capacity()) {
            let n = (x.len() * left).min(self.expected.1);
            self.samples_deg.reserve(2 * n);
            self.sample_weights.reserve(n);
        }
    }

    /// Appends a cycle.
    pub fn push(&mut self, c: &CycleResult) {
        if self.numbers.len() != CYCLE_F64.len() {
            *self = ResultTable::new();
        }
        if let Outcome::Solved(s) = &c.outcome {
            self.reserve_rows(s);
        }
        self.cycle.push(c.cycle.clone());
        self.time.push(c.time.clone());
        self.status.push(c.status.clone());
        self.status_code.push(status_code(c));
        self.status_message.push(match &c.outcome {
            Outcome::Error(e) => Some(e.message.clone()),
            Outcome::Solved(_) => None,
        });
        for (col, v) in self.numbers.iter_mut().zip(cycle_numbers(c)) {
            col.push(v);
        }
        if let Outcome::Solved(s) = &c.outcome {
            self.excluded.push(s.excluded.join(";"));
            for r in &s.residuals {
                let (ob, un) = (self.name(&r.observation), self.name(r.unit));
                self.residual_observation.push(ob);
                self.residual_unit.push(un);
                self.residual_flagged.push(u8::from(r.flagged));
                let vals = [
                    r.residual,
                    o(r.w),
                    o(r.redundancy),
                    o(r.mdb),
                    o(r.ext_tail_mm),
                    o(r.ext_head_mm),
                ];
                for (col, v) in self.residual_numbers.iter_mut().zip(vals) {
                    col.push(v);
                }
            }
            if let Some(rb) = &s.robust {
                if let Some(x) = &rb.samples_deg {
                    self.samples_deg.extend(x.iter().flatten());
                    let w = rb.weights.as_deref().unwrap_or(&[]);
                    self.sample_weights
                        .extend((0..x.len()).map(|i| w.get(i).copied().unwrap_or(1.0)));
                }
            }
        } else {
            self.excluded.push(String::new());
        }
        self.residual_start
            .push(self.residual_observation.len() as u32);
        self.sample_start.push(self.sample_weights.len() as u32);
    }
}

/// A [`ResultTable`] filled by a run ([`crate::pipeline::Pipeline::observe`]) and read by its
/// owner (shared: the run may solve on a thread of its own).
#[derive(Debug, Clone, Default)]
pub struct TableObserver(pub Arc<Mutex<ResultTable>>);

impl CycleObserver for TableObserver {
    fn begin(&mut self, size: RunSize) {
        if let Ok(mut t) = self.0.lock() {
            t.reserve(size);
        }
    }

    fn cycle(&mut self, c: &CycleResult) -> std::io::Result<()> {
        self.0
            .lock()
            .map_err(|_| std::io::Error::other("result table poisoned"))?
            .push(c);
        Ok(())
    }
}
