//! The compact per-cycle summary the HTML report is drawn from (a streaming run keeps only this
//! of each cycle).

use super::cycle::{CycleResult, Outcome, Residual};

/// What the report needs of one cycle (kept per cycle by a streaming run, about 250 bytes).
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
    Solved(ReportSolved),
    Error(Box<str>),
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
    pub flagged: u32,
    /// `(n_rejected, n_downweighted, converged)` of the robust estimate.
    pub robust: Option<(u32, u32, bool)>,
    pub inclinometer_unusable: Option<Box<str>>,
    /// The flagged residuals only.
    pub flagged_residuals: Box<[Residual]>,
}

impl ReportCycle {
    pub fn new(c: &CycleResult) -> ReportCycle {
        let outcome = match &c.outcome {
            Outcome::Error(e) => ReportOutcome::Error(e.as_str().into()),
            Outcome::Solved(s) => ReportOutcome::Solved(ReportSolved {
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
                flagged: s.flagged as u32,
                robust: s
                    .robust
                    .as_ref()
                    .map(|r| (r.n_rejected as u32, r.n_downweighted as u32, r.converged)),
                inclinometer_unusable: s.inclinometer_unusable.as_deref().map(Into::into),
                flagged_residuals: s.residuals.iter().filter(|r| r.flagged).cloned().collect(),
            }),
        };
        ReportCycle {
            cycle: c.cycle.as_str().into(),
            time: c.time.as_str().into(),
            prisms: c.prisms as u32,
            incl_samples: c.incl_samples as u32,
            outcome,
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
