//! `new CalibrationCheck(projectJson, tsName, inclName)`: the calibration check of formats.md
//! 1.1 (`shieldpose calibrate`) for JS, fed in chunks like [`super::Pipeline`]: push the
//! total-station log, end it, push the inclinometer log, then `finish(driftWindow?)` gives
//! `{ check, stderrText }`, `check` being the object of `calibrate --json`. No logic here: the
//! core's [`crate::calibrate::LogCheck`] does it all. Every method throws an `Error` with the
//! core's message on failure.

use super::error::{err, JsError};
use crate::calibrate::LogCheck;
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// What `finish` returns.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Finished<'a> {
    check: &'a crate::calibrate::CalibrationCheck,
    stderr_text: &'a str,
}

/// The chunked calibration check.
#[wasm_bindgen]
pub struct CalibrationCheck {
    run: Option<LogCheck>,
}

#[wasm_bindgen]
impl CalibrationCheck {
    /// `projectJson`: the project file's text; the names are printed in messages.
    #[wasm_bindgen(constructor)]
    pub fn new(
        project_json: &str,
        ts_name: &str,
        incl_name: &str,
    ) -> Result<CalibrationCheck, JsError> {
        let run = LogCheck::from_project_json(project_json, ts_name, incl_name).map_err(err)?;
        Ok(CalibrationCheck { run: Some(run) })
    }

    fn run(&mut self) -> Result<&mut LogCheck, JsError> {
        self.run
            .as_mut()
            .ok_or_else(|| JsError::new("calibration check already finished"))
    }

    #[wasm_bindgen(js_name = pushTotalStation)]
    pub fn push_total_station(&mut self, chunk: &[u8]) -> Result<(), JsError> {
        self.run()?.push_total_station(chunk).map_err(err)
    }

    #[wasm_bindgen(js_name = endTotalStation)]
    pub fn end_total_station(&mut self) -> Result<(), JsError> {
        self.run()?.end_total_station().map_err(err)
    }

    #[wasm_bindgen(js_name = pushInclinometer)]
    pub fn push_inclinometer(&mut self, chunk: &[u8]) -> Result<(), JsError> {
        self.run()?.push_inclinometer(chunk).map_err(err)
    }

    /// Cycles of the total-station log (after `endTotalStation`).
    #[wasm_bindgen(js_name = cycleCount)]
    pub fn cycle_count(&self) -> usize {
        self.run.as_ref().map_or(0, LogCheck::cycle_count)
    }

    /// Cycles read so far (for progress).
    #[wasm_bindgen(js_name = cyclesClosed)]
    pub fn cycles_closed(&self) -> usize {
        self.run.as_ref().map_or(0, LogCheck::cycles_closed)
    }

    /// Ends the inclinometer log and runs the check: `{ check, stderrText }` (plain objects).
    /// `driftWindow`: cycles per window of the drift check (default 100, as the CLI).
    pub fn finish(&mut self, drift_window: Option<usize>) -> Result<JsValue, JsError> {
        let run = self
            .run
            .take()
            .ok_or_else(|| JsError::new("calibration check already finished"))?;
        let r = run.finish(drift_window).map_err(err)?;
        Finished {
            check: &r.check,
            stderr_text: &r.stderr,
        }
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(err)
    }
}
