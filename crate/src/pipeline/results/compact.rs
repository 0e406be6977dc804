//! The compact summary the HTML report is drawn from: a few hundred bytes per cycle, and the
//! per-observation reliability aggregated over the run (a streaming run keeps only this).

use super::cycle::{AxisColumns, CycleResult, Ellipses, Outcome, Residual};
use crate::reliability::{GlobalTest, WARN_REDUNDANCY};

/// What the report needs of one cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportCycle {
    pub cycle: Box<str>,
    pub time: Box<str>,
    pub prisms: u32,
    pub incl_samples: u32,
    pub outcome: ReportOutcome,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ReportOutcome {
    Solved(Box<ReportSolved>),
    Error(Box<super::CycleError>),
}

/// The numbers of a solved cycle the report shows.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportSolved {
    pub status: &'static str,
    /// The excluded prisms joined by `, ` (`None`: none).
    pub excluded: Option<Box<str>>,
    pub incl_rejected: Option<u32>,
    pub tail_m: [f64; 3],
    pub head_m: [f64; 3],
    pub pitch_deg: f64,
    pub roll_deg: f64,
    pub yaw_deg: f64,
    /// The largest a-priori σ of the tail and of the head coordinates, mm.
    pub sd_max_mm: [f64; 2],
    pub sigma0: f64,
    pub redundancy: u32,
    pub flagged: u32,
    /// `(n_rejected, n_downweighted, converged)` of the robust estimate.
    pub robust: Option<(u32, u32, bool)>,
    pub inclinometer_unusable: Option<Box<crate::messages::Message>>,
    /// The flagged residuals only.
    pub flagged_residuals: Box<[Residual]>,
    /// The design-axis fields, when the run has an axis.
    pub axis: Option<AxisColumns>,
    pub global_test: Option<GlobalTest>,
    pub ellipses: Ellipses,
    /// The observation of the largest |w| (an index into [`ReportSummary::observations`]) and
    /// its w.
    pub max_w: Option<(u16, f64)>,
    /// Observations with a redundancy number below 0.01: (index as for `max_w`, r).
    pub unchecked: Box<[(u16, f32)]>,
    /// Every observation of the solution as in the residuals CSV (empty in runs of more than
    /// [`DETAIL_CYCLES`] cycles).
    pub detail: Box<[ObsDetail]>,
}

/// Runs up to this many cycles keep every observation's figures per cycle for the report.
pub const DETAIL_CYCLES: usize = 2000;

/// One observation of one cycle (residuals CSV: w, redundancy, mdb, ext_tail_mm, ext_head_mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObsDetail {
    /// Index into [`ReportSummary::observations`].
    pub obs: u16,
    pub w: f64,
    pub redundancy: f64,
    pub mdb: Option<f64>,
    pub ext_tail_mm: Option<f64>,
    pub ext_head_mm: Option<f64>,
}

impl ReportCycle {
    /// `index`: the observation's index in [`ReportSummary::observations`].
    fn new(c: &CycleResult, index: &dyn Fn(&str) -> u16, detail: bool) -> ReportCycle {
        let outcome = match &c.outcome {
            Outcome::Error(e) => ReportOutcome::Error(Box::new(e.clone())),
            Outcome::Solved(s) => ReportOutcome::Solved(Box::new(ReportSolved {
                status: s.status,
                excluded: (!s.excluded.is_empty()).then(|| s.excluded.join(", ").into()),
                incl_rejected: s.incl_rejected.map(|n| n as u32),
                tail_m: s.tail_m,
                head_m: s.head_m,
                pitch_deg: s.pitch_deg,
                roll_deg: s.roll_deg,
                yaw_deg: s.yaw_deg,
                sd_max_mm: [
                    s.sd_mm[..3].iter().cloned().fold(0.0, f64::max),
                    s.sd_mm[3..].iter().cloned().fold(0.0, f64::max),
                ],
                sigma0: s.sigma0,
                redundancy: s.redundancy as u32,
                flagged: s.flagged as u32,
                robust: s
                    .robust
                    .as_ref()
                    .map(|r| (r.n_rejected as u32, r.n_downweighted as u32, r.converged)),
                inclinometer_unusable: s.inclinometer_unusable_message.clone().map(Box::new),
                flagged_residuals: s.residuals.iter().filter(|r| r.flagged).cloned().collect(),
                axis: s.design_axis,
                global_test: s.global_test,
                ellipses: s.ellipses,
                max_w: s
                    .residuals
                    .iter()
                    .filter_map(|r| r.w.map(|w| (r, w)))
                    .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                    .map(|(r, w)| (index(&r.observation), w)),
                unchecked: s
                    .residuals
                    .iter()
                    .filter_map(|r| r.redundancy.map(|v| (r, v)))
                    .filter(|(_, v)| *v < WARN_REDUNDANCY)
                    .map(|(r, v)| (index(&r.observation), v as f32))
                    .collect(),
                detail: if detail {
                    s.residuals
                        .iter()
                        .filter_map(|r| {
                            Some(ObsDetail {
                                obs: index(&r.observation),
                                w: r.w?,
                                redundancy: r.redundancy?,
                                mdb: r.mdb,
                                ext_tail_mm: r.ext_tail_mm,
                                ext_head_mm: r.ext_head_mm,
                            })
                        })
                        .collect()
                } else {
                    Box::default()
                },
            })),
        };
        ReportCycle {
            cycle: c.cycle.as_str().into(),
            time: c.time.as_str().into(),
            prisms: c.prisms as u32,
            incl_samples: c.incl_samples as u32,
            outcome,
        }
    }

    pub fn solved(&self) -> Option<&ReportSolved> {
        match &self.outcome {
            ReportOutcome::Solved(s) => Some(s),
            ReportOutcome::Error(_) => None,
        }
    }

    /// The `status` column.
    pub(crate) fn status(&self) -> String {
        match &self.outcome {
            ReportOutcome::Solved(s) => s.status.to_string(),
            ReportOutcome::Error(e) => format!("error: {e}"),
        }
    }
}

/// A maximum over the run and the cycle where it occurred.
#[derive(Debug, Clone, PartialEq)]
pub struct Worst {
    pub value: f64,
    pub cycle: Box<str>,
}

impl Worst {
    fn update(w: &mut Option<Worst>, value: f64, cycle: &str, larger: bool) {
        let better = match w {
            None => true,
            Some(w) => (larger && value > w.value) || (!larger && value < w.value),
        };
        if better && value.is_finite() {
            *w = Some(Worst {
                value,
                cycle: cycle.into(),
            });
        }
    }
}

/// One observation (`P1.x`, `incl.pitch`, ...) over the run's solved cycles: the residuals
/// CSV's redundancy, MDB and external reliability, summarised.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservationSummary {
    pub observation: String,
    pub unit: &'static str,
    /// Cycles where it was in the solution.
    pub cycles: usize,
    /// Of these, cycles where its redundancy number was below 0.01.
    pub unchecked: usize,
    pub r_sum: f64,
    pub r_min: Option<Worst>,
    pub mdb_sum: f64,
    pub mdb_count: usize,
    pub mdb_max: Option<Worst>,
    pub ext_tail_max: Option<Worst>,
    pub ext_head_max: Option<Worst>,
    pub w_max: Option<Worst>,
}

/// Everything the report is drawn from: the cycles and the per-observation summary.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReportSummary {
    pub cycles: Vec<ReportCycle>,
    pub observations: Vec<ObservationSummary>,
}

impl ReportSummary {
    pub fn push(&mut self, c: &CycleResult) {
        self.add_observations(c);
        let obs = &self.observations;
        let index = |name: &str| {
            obs.iter()
                .position(|o| o.observation == name)
                .map_or(u16::MAX, |k| k.min(u16::MAX as usize) as u16)
        };
        let detail = self.cycles.len() < DETAIL_CYCLES;
        let rc = ReportCycle::new(c, &index, detail);
        if self.cycles.len() == DETAIL_CYCLES {
            // A long run: the per-cycle figures are summarised; free what was kept.
            for c in &mut self.cycles {
                if let ReportOutcome::Solved(s) = &mut c.outcome {
                    s.detail = Box::default();
                }
            }
        }
        self.cycles.push(rc);
    }

    /// The name of an observation index of [`ReportSolved::max_w`] / `unchecked`.
    pub fn observation(&self, k: u16) -> &str {
        self.observations
            .get(usize::from(k))
            .map_or("?", |o| o.observation.as_str())
    }

    fn add_observations(&mut self, c: &CycleResult) {
        let Outcome::Solved(s) = &c.outcome else {
            return;
        };
        for r in &s.residuals {
            let Some(red) = r.redundancy else {
                continue;
            };
            let k = match self
                .observations
                .iter()
                .position(|o| o.observation == r.observation)
            {
                Some(k) => k,
                None => {
                    self.observations.push(ObservationSummary {
                        observation: r.observation.clone(),
                        unit: r.unit,
                        cycles: 0,
                        unchecked: 0,
                        r_sum: 0.0,
                        r_min: None,
                        mdb_sum: 0.0,
                        mdb_count: 0,
                        mdb_max: None,
                        ext_tail_max: None,
                        ext_head_max: None,
                        w_max: None,
                    });
                    self.observations.len() - 1
                }
            };
            let o = &mut self.observations[k];
            o.cycles += 1;
            o.unchecked += usize::from(red < WARN_REDUNDANCY);
            o.r_sum += red;
            Worst::update(&mut o.r_min, red, &c.cycle, false);
            if let Some(m) = r.mdb {
                o.mdb_sum += m;
                o.mdb_count += 1;
                Worst::update(&mut o.mdb_max, m, &c.cycle, true);
            }
            if let Some(e) = r.ext_tail_mm {
                Worst::update(&mut o.ext_tail_max, e, &c.cycle, true);
            }
            if let Some(e) = r.ext_head_mm {
                Worst::update(&mut o.ext_head_max, e, &c.cycle, true);
            }
            if let Some(w) = r.w {
                Worst::update(&mut o.w_max, w.abs(), &c.cycle, true);
            }
        }
    }
}
