//! The log pipeline (formats.md): a project file, a total-station log and an inclinometer log
//! in; results, residuals, the stderr text and a JSON export out. No file I/O here: logs arrive
//! as byte chunks of any size (the inclinometer log is streamed), outputs are strings.
//!
//! ```no_run
//! # fn main() -> Result<(), shieldpose::pipeline::PipelineError> {
//! use shieldpose::pipeline::Pipeline;
//! let mut p = Pipeline::from_project_json("{...}", "ts.csv", "incl.csv")?;
//! // Optional: a design axis adds the design-axis columns (formats.md "Results CSV").
//! # let axis_bytes: &[u8] = b"";
//! let axis = shieldpose::design_axis::DesignAxis::parse(axis_bytes, "axis.xml", None).expect("axis");
//! p.set_design_axis(axis)?;
//! p.push_total_station(b"time,point,x,y,z\n...")?;
//! p.end_total_station()?;
//! p.push_inclinometer(b"time,pitch,roll\n...")?;
//! let out = p.finish()?;
//! let (results, residuals, stderr) = (out.results_csv(), out.residuals_csv(), out.stderr_text());
//! # Ok(()) }
//! ```

mod columns;
pub mod cycles;
mod error;
mod export;
pub mod float_parse;
pub mod float_text;
pub mod import;
mod incl_rows;
pub mod inspect;
mod name_case;
mod nivel;
mod observer;
mod plain_line;
pub mod presets;
pub mod preview;
mod project;
mod project_check;
pub mod project_form;
mod project_invalid;
mod project_syntax;
mod reader;
mod reason;
mod report;
mod results;
mod ring_log;
mod rings;
mod rows;
mod run;
mod segment;
mod serde_text;
mod solve;
mod steering;
mod steering_log;
mod time;
pub mod timefmt;
pub mod units;

pub use error::PipelineError;
pub use export::{
    summary_line, text_field, DESIGN_AXIS_COLUMNS, RESIDUALS_COLUMNS, RESULTS_COLUMNS,
};
pub use observer::{CycleObserver, RunSize};
pub use project::SteeringJson;
pub use project::{
    linear_unit_of, CycleSplit, CyclesJson, DesignAxisJson, Project, ProjectJson, TotalStationJson,
    DEFAULT_TOLERANCE_MM, FORMAT,
};
pub use project_check::{Problem as ProjectProblemKind, ProjectProblem};
pub use project_invalid::ProjectInvalid;
pub use project_syntax::{SyntaxError, SyntaxKind};
pub use reader::{
    detect_delimiter, quote_field, ChunkedCsv, DecimalChoice, Delimiter, DelimiterChoice, Dialect,
    Fields, Header, HeaderError, LineError, RawRow, ReadOptions, MAX_LINE,
};
pub use reason::Reason;
pub use report::{Lang, ReportData, ReportOptions};
pub use results::{
    AxisColumns, AxisDeviation, CycleResult, DesignAxisSummary, Ellipses, FileSummary, ObsDetail,
    ObservationSummary, Outcome, Output, ReportCycle, ReportOutcome, ReportSolved, ReportSummary,
    Residual, RobustJson, RunSummary, Solved, Worst,
};
pub use results::{
    ResultTable, TableObserver, CYCLE_F64, RESIDUAL_F64, STATUS_ERROR, STATUS_OK,
    STATUS_PRISMS_ONLY, STATUS_PRISM_EXCLUDED,
};
pub use rings::{parse_rings, RingReason, RingsError};
pub use rows::{FileState, InclRow, InclRows, PolarReading, Rejection, TsRow, TsRows};
pub use run::{CycleTap, JobCodecError, Pipeline, StreamOutputs};
pub use segment::{segment, CycleDef, CycleObs, Segmenter, SplitRule};
pub use serde_text::{key_path_at, Found, SerdeText};
pub use solve::{prism_observations, solve, solve_keeping};
pub use steering::{
    ring_cycle, ring_rows, ring_table_csv, steering_csv, steering_of, steering_rows, CycleSteering,
    RingRecord, RingTableCsv, SharedRingTable, SteeringCollector, SteeringCsv, SteeringRow,
    RING_TABLE_COLUMNS, STEERING_COLUMNS,
};
pub use steering_log::{SharedSteeringLog, SteeringLog, SteeringLogger};
pub use time::{format_ns, parse_time, parse_time_ns, IsoCache, Time, TimeKind};
