//! Run-stopping errors of the pipeline. Bad rows and failed cycles are not errors: they are
//! reported in the output (formats.md) and the run goes on.

use thiserror::Error;

/// Why a run cannot go on.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PipelineError {
    /// The project file is not valid JSON, has an unknown key, or an invalid value.
    #[error("invalid project file: {0}")]
    Project(String),
    /// A log has no header line.
    #[error("{file}: no header line")]
    NoHeader { file: String },
    /// A log's header lacks a required column.
    #[error("{file}:{line}: header has no '{column}' column")]
    MissingColumn {
        file: String,
        line: u64,
        column: String,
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
}
