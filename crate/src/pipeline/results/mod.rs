//! The typed results of a run (formats.md "Written files"): the per-log accounting, the design
//! axis used, the cycles, and what a streaming run keeps instead of them. The exports
//! (`export.rs`), the report (`report.rs`) and the run (`run/`) all read these; this module
//! depends on none of them.

mod compact;
mod cycle;

pub use compact::{
    ObsDetail, ObservationSummary, ReportCycle, ReportOutcome, ReportSolved, ReportSummary, Worst,
    DETAIL_CYCLES,
};
pub(crate) use cycle::m2;
pub use cycle::{
    AxisColumns, AxisDeviation, CycleResult, Ellipses, Outcome, Residual, RobustJson, Solved,
};

use super::project::Project;
use super::rows::Rejection;
use crate::design_axis::DesignAxis;
use serde::Serialize;
use std::collections::BTreeMap;

/// Accounting of one log (formats.md): `read = accepted + rejected`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileSummary {
    pub path: String,
    pub rows_read: usize,
    pub accepted: usize,
    pub rejected: usize,
    /// Accepted inclinometer rows in no cycle window (`None` for the total-station log).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outside_any_cycle: Option<usize>,
    pub time_kind: Option<&'static str>,
    pub rejections: Vec<Rejection>,
}

/// The design axis a run used (for the exports).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignAxisSummary {
    /// `"landxml"` or `"point-table"`.
    pub source: &'static str,
    pub start_chainage_m: f64,
    pub end_chainage_m: f64,
    pub tolerance_mm: f64,
}

impl DesignAxisSummary {
    pub(crate) fn new(axis: &DesignAxis, tolerance_mm: f64) -> DesignAxisSummary {
        let source = match axis {
            DesignAxis::Elements(_) => "landxml",
            DesignAxis::Table(_) => "point-table",
        };
        DesignAxisSummary {
            source,
            start_chainage_m: axis.start_chainage(),
            end_chainage_m: axis.end_chainage(),
            tolerance_mm,
        }
    }
}

/// Everything a run produced; the exports are methods (see `export.rs`).
#[derive(Debug, Clone)]
pub struct Output {
    pub project: Project,
    pub total_station: FileSummary,
    pub inclinometer: FileSummary,
    /// The design axis, when the run had one: the results then carry the design-axis columns.
    pub design_axis: Option<DesignAxisSummary>,
    /// In cycle order.
    pub cycles: Vec<CycleResult>,
}

/// What a streaming run keeps: everything of [`Output`] but the cycles themselves.
#[derive(Debug, Clone)]
pub struct RunSummary {
    pub project: Project,
    pub total_station: FileSummary,
    pub inclinometer: FileSummary,
    pub design_axis: Option<DesignAxisSummary>,
    pub cycles: usize,
    /// Cycles by status (`error` for error cycles).
    pub by_status: BTreeMap<String, usize>,
    /// The error cycles: (id, message).
    pub errors: Vec<(String, String)>,
    /// What the report is drawn from, when `StreamOutputs::report` was set.
    pub report: Option<ReportSummary>,
}
