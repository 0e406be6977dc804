//! The eligible cycles of a log pipeline run, collected as the pipeline closes their windows
//! ([`Pipeline::tap`]): the pipeline reads the logs and forms the cycles exactly as `solve`
//! does.

use super::{observe_cycle, CalibrationCycle};
use crate::pipeline::{prism_observations, Pipeline, PipelineError, Project, StreamOutputs};
use std::sync::{Arc, Mutex};

/// The cycles collected so far, by cycle index.
#[derive(Debug, Clone, Default)]
pub struct Collected(Arc<Mutex<Vec<(usize, CalibrationCycle)>>>);

impl Collected {
    /// The eligible cycles in cycle order (call after the run finished).
    pub fn into_cycles(self) -> Vec<CalibrationCycle> {
        let mut v = match self.0.lock() {
            Ok(mut g) => std::mem::take(&mut *g),
            Err(e) => std::mem::take(&mut *e.into_inner()),
        };
        v.sort_by_key(|c| c.0);
        v.into_iter().map(|c| c.1).collect()
    }
}

/// Makes `pipeline` (of `project`) collect its eligible cycles ([`observe_cycle`]) instead of
/// solving them, and write no outputs (a streaming run without writers: end it with
/// `finish_streaming`; its stderr text has the logs' rejected rows and summaries). Call before
/// `end_total_station`.
pub fn collect(pipeline: &mut Pipeline, project: &Project) -> Result<Collected, PipelineError> {
    pipeline.stream(StreamOutputs::default())?;
    let out = Collected::default();
    let sink = out.0.clone();
    let project = project.clone();
    pipeline.tap(
        Box::new(move |i, def, samples| {
            let Ok(prisms) = prism_observations(&project, def) else {
                return;
            };
            let c = observe_cycle(
                &project.setup,
                &def.id,
                &def.time.text,
                &prisms,
                samples,
                &project.options,
            );
            if let Some(c) = c {
                match sink.lock() {
                    Ok(mut g) => g.push((i, c)),
                    Err(e) => e.into_inner().push((i, c)),
                }
            }
        }),
        true,
    )?;
    Ok(out)
}

/// The whole run from strings (tests, the app): the project, the eligible cycles and the
/// pipeline's stderr text.
pub fn collect_strings(
    project_json: &str,
    ts: &str,
    incl: &str,
) -> Result<(Project, Vec<CalibrationCycle>, String), PipelineError> {
    let project = Project::parse(project_json)?;
    let mut p = Pipeline::new(project.clone(), "ts.csv", "incl.csv");
    let c = collect(&mut p, &project)?;
    p.push_total_station(ts.as_bytes())?;
    p.end_total_station()?;
    p.push_inclinometer(incl.as_bytes())?;
    let summary = p.finish_streaming()?;
    Ok((project, c.into_cycles(), summary.stderr_text()))
}
