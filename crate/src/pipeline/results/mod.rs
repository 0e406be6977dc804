//! The typed results of a run (formats.md "Written files"): the per-log accounting, the design
//! axis used, the cycles, and what a streaming run keeps instead of them. The exports
//! (`export.rs`), the report (`report.rs`) and the run (`run/`) all read these; this module
//! depends on none of them.

mod compact;
mod cycle;
mod table;

pub use compact::{
    ObsDetail, ObservationSummary, ReportCycle, ReportOutcome, ReportSolved, ReportSummary, Worst,
    DETAIL_CYCLES,
};
pub(crate) use cycle::m2;
pub use cycle::{
    AxisColumns, AxisDeviation, CycleError, CycleResult, Ellipses, Outcome, Residual, RobustJson,
    Solved,
};
pub use table::{
    ResultTable, TableObserver, CYCLE_F64, RESIDUAL_F64, STATUS_ERROR, STATUS_OK,
    STATUS_PRISMS_ONLY, STATUS_PRISM_EXCLUDED,
};

use super::project::Project;
use super::rows::Rejection;
use crate::design_axis::{AxisWarning, DesignAxis, LinearUnit, Station};
use crate::messages::Message;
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
    /// The LandXML alignment's name (empty for a point table).
    pub name: String,
    /// The unit the file was read in (`"m"`, `"ft"`, `"US ft"`, ...).
    pub unit: &'static str,
    /// The profile's first and last design stations, m (`None`: a plan-only axis).
    pub profile_m: Option<(f64, f64)>,
    /// Solved cycles with a point on the axis but outside the profile (vdev empty).
    pub cycles_outside_profile: usize,
    /// The warning lines for stderr (formats.md "What the CLI prints on stderr"): the file's
    /// (kinks, ...) and the run's count of cycles outside the profile.
    pub warnings: Vec<String>,
    /// The same warnings typed (`axis.warning-at`, `axis.outside-profile*`), for the app.
    #[serde(skip)]
    pub messages: Vec<Message>,
}

impl DesignAxisSummary {
    pub(crate) fn new(
        axis: &DesignAxis,
        tolerance_mm: f64,
        outside_profile: usize,
    ) -> DesignAxisSummary {
        let (source, name, unit) = match axis {
            DesignAxis::Elements(a) => ("landxml", a.name.clone(), a.unit),
            DesignAxis::Table(_) => ("point-table", String::new(), LinearUnit::Meter),
        };
        let mut messages: Vec<Message> = axis
            .warnings()
            .iter()
            .map(AxisWarning::located_message)
            .collect();
        let profile_m = axis.profile_range();
        if let (DesignAxis::Elements(a), Some((p0, p1))) = (axis, profile_m) {
            if outside_profile > 0 {
                let st = |m| Station { m, unit }.to_string();
                let code = if outside_profile == 1 {
                    "axis.outside-profile-1"
                } else {
                    "axis.outside-profile"
                };
                messages.push(
                    Message::new(code)
                        .with("file", a.path.as_str())
                        .with("count", outside_profile)
                        .with("first", st(p0))
                        .with("last", st(p1)),
                );
            }
        }
        let warnings = messages.iter().map(Message::to_string).collect();
        DesignAxisSummary {
            source,
            start_chainage_m: axis.start_chainage(),
            end_chainage_m: axis.end_chainage(),
            tolerance_mm,
            name,
            unit: unit.symbol(),
            profile_m,
            cycles_outside_profile: outside_profile,
            warnings,
            messages,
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
    /// The per-ring table (`docs/steering.md` "Ring table"), when rings are known.
    pub rings: Option<Vec<crate::pipeline::steering::RingRecord>>,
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
    pub errors: Vec<(String, CycleError)>,
    /// What the report is drawn from, when `StreamOutputs::report` was set.
    pub report: Option<ReportSummary>,
    /// As [`Output::rings`].
    pub rings: Option<Vec<crate::pipeline::steering::RingRecord>>,
}
