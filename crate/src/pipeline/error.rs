//! Run-stopping errors of the pipeline. Bad rows and failed cycles are not errors: they are
//! reported in the output (formats.md) and the run goes on.

use super::project_check::ProjectProblem;
use super::project_invalid::ProjectInvalid;
use super::project_syntax::SyntaxError;
use thiserror::Error;

/// Why a run cannot go on.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PipelineError {
    /// The project file has a value that only building the run's project refuses.
    #[error("invalid project file: {0}")]
    Project(ProjectInvalid),
    /// The project file has values out of their range: every problem, with its key path.
    #[error("{}", lines(.0))]
    InvalidProject(Vec<ProjectProblem>),
    /// The project file is not valid JSON or has an unknown key, at a key path (empty: the
    /// document itself).
    #[error("{}", if key.is_empty() { format!("invalid project file: {message}") } else { format!("invalid project file: {key}: {message}") })]
    ProjectSyntax { key: String, message: SyntaxError },
    /// A log has no header line.
    #[error("{file}: no header line")]
    NoHeader { file: String },
    /// A log's header lacks a required or mapped column (`role`: the role it is mapped to).
    #[error("{file}:{line}: header has no '{column}' column{} (its columns: {})",
        role.map(|r| format!(", mapped to {r}")).unwrap_or_default(), list(header))]
    MissingColumn {
        file: String,
        line: u64,
        column: String,
        role: Option<&'static str>,
        header: Vec<String>,
    },
    /// The header line cannot be read (too long, not UTF-8).
    #[error("{file}:{line}: header: {reason}")]
    BadHeader {
        file: String,
        line: u64,
        reason: super::reader::LineError,
    },
    /// A polar log without a station: no `total_station.station_m`, no `station_x/y/z` columns.
    #[error("{file}:{line}: polar observations need the station: total_station.station_m, or station_x, station_y, station_z columns (its columns: {})", list(header))]
    NoStation {
        file: String,
        line: u64,
        header: Vec<String>,
    },
    /// The mapped time pattern matched no row's time.
    #[error("{file}: the time format '{format}' matches no row (first times: {})", samples.iter().map(|s| format!("'{s}'")).collect::<Vec<_>>().join(", "))]
    TimeFormatMatchesNothing {
        file: String,
        format: String,
        samples: Vec<String>,
    },
    /// One log uses ISO times, the other numeric seconds.
    #[error("{ts_file} uses {ts_kind} times but {incl_file} uses {incl_kind} times: both logs must use the same kind")]
    MixedTimeKinds {
        ts_file: String,
        ts_kind: &'static str,
        incl_file: String,
        incl_kind: &'static str,
    },
    /// The API was called out of order (e.g. an inclinometer chunk before `end_total_station`).
    #[error("pipeline used out of order: {0}")]
    Order(&'static str),
    /// A streaming run could not write an output.
    #[error("cannot write an output: {0}")]
    Write(String),
    /// A run split over two workers got a malformed job message (`Pipeline::push_jobs`).
    #[error("{0}")]
    Jobs(super::run::JobCodecError),
}

fn list(names: &[String]) -> String {
    if names.is_empty() {
        "none, no header line".to_string()
    } else {
        names.join(", ")
    }
}

fn lines(problems: &[ProjectProblem]) -> String {
    problems
        .iter()
        .map(|p| p.to_string())
        .collect::<Vec<_>>()
        .join("\n")
}

impl PipelineError {
    /// The message with the project file's path in front of each line (`PATH: key: REASON`),
    /// for errors of the project file; other errors as they are.
    pub fn located(&self, project_path: &str) -> String {
        match self {
            PipelineError::InvalidProject(ps) => ps
                .iter()
                .map(|p| format!("{project_path}: {p}"))
                .collect::<Vec<_>>()
                .join("\n"),
            PipelineError::ProjectSyntax { key, message } if !key.is_empty() => {
                format!("{project_path}: {key}: {message}")
            }
            PipelineError::ProjectSyntax { .. } | PipelineError::Project(_) => {
                format!("{project_path}: {self}")
            }
            other => other.to_string(),
        }
    }
}
