//! `new Pipeline(projectJson, tsName, inclName)`: the chunked log pipeline for JS. Optionally
//! `setDesignAxis(...)`, push the total-station log, end it, push the inclinometer log,
//! `finish()`, then read the outputs.
//! Every method throws an `Error` with the message on failure.

use crate::design_axis::DesignAxis;
use crate::pipeline::{Output, Pipeline as Core};
use wasm_bindgen::prelude::*;

enum State {
    Running(Box<Core>),
    Done(Box<Output>),
    Failed,
}

/// The chunked pipeline (formats.md), as in `shieldpose solve`.
#[wasm_bindgen]
pub struct Pipeline {
    state: State,
    solved: usize,
}

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

#[wasm_bindgen]
impl Pipeline {
    /// `projectJson`: the project file's text; the names are printed in the stderr text.
    #[wasm_bindgen(constructor)]
    pub fn new(project_json: &str, ts_name: &str, incl_name: &str) -> Result<Pipeline, JsError> {
        let core = Core::from_project_json(project_json, ts_name, incl_name).map_err(err)?;
        Ok(Pipeline { state: State::Running(Box::new(core)), solved: 0 })
    }

    fn running(&mut self) -> Result<&mut Core, JsError> {
        match &mut self.state {
            State::Running(c) => Ok(c),
            _ => Err(JsError::new("pipeline already finished")),
        }
    }

    fn output(&self) -> Result<&Output, JsError> {
        match &self.state {
            State::Done(o) => Ok(o),
            _ => Err(JsError::new("pipeline not finished: call finish() first")),
        }
    }

    /// The design axis (LandXML 1.2 or a `chainage,x,y,z` table; `fileName` is used in messages,
    /// `alignment` picks a LandXML alignment, default the first). Call before
    /// `pushTotalStation` (at the latest before `endTotalStation`); throws `PATH:LINE: REASON`
    /// for an invalid axis.
    #[wasm_bindgen(js_name = setDesignAxis)]
    pub fn set_design_axis(&mut self, file_name: &str, bytes: &[u8], alignment: Option<String>) -> Result<(), JsError> {
        let core = self.running()?;
        let axis = DesignAxis::parse(bytes, file_name, alignment.as_deref()).map_err(err)?;
        core.set_design_axis(axis).map_err(err)
    }

    /// A chunk of the total-station log.
    #[wasm_bindgen(js_name = pushTotalStation)]
    pub fn push_total_station(&mut self, chunk: &[u8]) -> Result<(), JsError> {
        self.running()?.push_total_station(chunk).map_err(err)
    }

    /// Ends the total-station log (fixes the cycles).
    #[wasm_bindgen(js_name = endTotalStation)]
    pub fn end_total_station(&mut self) -> Result<(), JsError> {
        self.running()?.end_total_station().map_err(err)
    }

    /// A chunk of the inclinometer log; cycles whose window closed are solved now.
    #[wasm_bindgen(js_name = pushInclinometer)]
    pub fn push_inclinometer(&mut self, chunk: &[u8]) -> Result<(), JsError> {
        let c = self.running()?;
        let r = c.push_inclinometer(chunk).map_err(err);
        self.solved = c.cycles_solved();
        r
    }

    /// Ends the inclinometer log and solves the remaining cycles.
    pub fn finish(&mut self) -> Result<(), JsError> {
        match std::mem::replace(&mut self.state, State::Failed) {
            State::Running(c) => {
                let out = c.finish().map_err(err)?;
                self.solved = out.cycles.len();
                self.state = State::Done(Box::new(out));
                Ok(())
            }
            other => {
                self.state = other;
                Err(JsError::new("pipeline already finished"))
            }
        }
    }

    /// Cycles solved so far (for progress).
    #[wasm_bindgen(js_name = cyclesSolved)]
    pub fn cycles_solved(&self) -> usize {
        self.solved
    }

    /// Cycles of the total-station log (known after `endTotalStation`).
    #[wasm_bindgen(js_name = cycleCount)]
    pub fn cycle_count(&self) -> usize {
        match &self.state {
            State::Running(c) => c.cycle_count(),
            State::Done(o) => o.cycles.len(),
            State::Failed => 0,
        }
    }

    #[wasm_bindgen(js_name = resultsCsv)]
    pub fn results_csv(&self) -> Result<String, JsError> {
        Ok(self.output()?.results_csv())
    }

    #[wasm_bindgen(js_name = residualsCsv)]
    pub fn residuals_csv(&self) -> Result<String, JsError> {
        Ok(self.output()?.residuals_csv())
    }

    #[wasm_bindgen(js_name = stderrText)]
    pub fn stderr_text(&self) -> Result<String, JsError> {
        Ok(self.output()?.stderr_text())
    }

    pub fn json(&self) -> Result<String, JsError> {
        Ok(self.output()?.json())
    }

    /// A minimal HTML report (summary and results table).
    #[wasm_bindgen(js_name = reportHtml)]
    pub fn report_html(&self) -> Result<String, JsError> {
        Ok(self.output()?.report_html())
    }
}
