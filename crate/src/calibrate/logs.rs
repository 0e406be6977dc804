//! The calibration check of two logs fed in chunks (the app's binding; the CLI reads its files
//! the same way): the pipeline reads the logs and forms the cycles exactly as `solve` does, the
//! eligible ones are collected ([`super::collect`]), and [`LogCheck::finish`] runs
//! [`super::check`] with the project's calibration and options (formats.md 1.1 "Calibration
//! check": `alpha` and the exclusion from the project's `outliers`).

use super::check::{check, CalibrationCheck, CheckOptions};
use super::collect::{collect, Collected};
use super::CalibrateError;
use crate::pipeline::{Pipeline, PipelineError, Project};
use thiserror::Error;

/// Why a check of two logs did not give a result.
#[derive(Debug, Error)]
pub enum LogCheckError {
    /// The logs or the project could not be read.
    #[error(transparent)]
    Pipeline(#[from] PipelineError),
    /// The logs were read but the check could not run.
    #[error(transparent)]
    Calibrate(#[from] CalibrateError),
}

/// The check's result and the pipeline's stderr text (the logs' rejected rows and summaries).
#[derive(Debug, Clone, PartialEq)]
pub struct LogCheckResult {
    pub check: CalibrationCheck,
    pub stderr: String,
}

/// A chunked check. Call order: `push_total_station`*, `end_total_station`,
/// `push_inclinometer`*, `finish`.
#[derive(Debug)]
pub struct LogCheck {
    pipeline: Pipeline,
    collected: Collected,
}

impl LogCheck {
    /// `ts_name`/`incl_name` are the paths printed in messages.
    pub fn new(
        project: Project,
        ts_name: &str,
        incl_name: &str,
    ) -> Result<LogCheck, PipelineError> {
        let mut pipeline = Pipeline::new(project.clone(), ts_name, incl_name);
        let collected = collect(&mut pipeline, &project)?;
        Ok(LogCheck {
            pipeline,
            collected,
        })
    }

    /// Parses the project file and starts a check.
    pub fn from_project_json(
        project_json: &str,
        ts_name: &str,
        incl_name: &str,
    ) -> Result<LogCheck, PipelineError> {
        LogCheck::new(Project::parse(project_json)?, ts_name, incl_name)
    }

    pub fn push_total_station(&mut self, chunk: &[u8]) -> Result<(), PipelineError> {
        self.pipeline.push_total_station(chunk)
    }

    pub fn end_total_station(&mut self) -> Result<(), PipelineError> {
        self.pipeline.end_total_station()
    }

    pub fn push_inclinometer(&mut self, chunk: &[u8]) -> Result<(), PipelineError> {
        self.pipeline.push_inclinometer(chunk)
    }

    /// Cycles of the total-station log (after `end_total_station`).
    pub fn cycle_count(&self) -> usize {
        self.pipeline.cycle_count()
    }

    /// Cycles whose window has closed so far (each is collected when eligible).
    pub fn cycles_closed(&self) -> usize {
        self.pipeline.cycles_solved()
    }

    /// Ends the inclinometer log and runs the check; `drift_window`: cycles per window of the
    /// drift check (`None`: [`super::check::DEFAULT_DRIFT_WINDOW`], as the CLI).
    pub fn finish(self, drift_window: Option<usize>) -> Result<LogCheckResult, LogCheckError> {
        let project = self.pipeline.project().clone();
        let summary = self.pipeline.finish_streaming()?;
        let cycles = self.collected.into_cycles();
        let cal = project.json.calibration.to_calibration();
        let defaults = CheckOptions::from_cycle_options(&project.options);
        let opts = CheckOptions {
            drift_window: drift_window.unwrap_or(defaults.drift_window),
            ..defaults
        };
        let check = check(&cal, &project.setup, &cycles, &opts)?;
        Ok(LogCheckResult {
            check,
            stderr: summary.stderr_text(),
        })
    }
}
