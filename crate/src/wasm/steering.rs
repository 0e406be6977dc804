//! Steering for the app (`docs/steering.md`): `pipeline.keepSteering()` (after
//! `setDesignAxis`, before the inclinometer log) returns a `SteeringLogJs` whose `rows(cycle)`
//! gives that cycle's steering when it is looked at, as plain objects
//! `[{ahead_m, hdev_head_mm, …, corr_hdev_head_mm, steer_h_mm_per_m, …}]` (the steering CSV's
//! columns, `null` where the CSV field is empty); after `finish()`,
//! `pipeline.rings()` gives the ring table (`null` when the run knew no rings), whose rings
//! come from the log's `ring` column and/or a rings file (`pipeline.setRings`, rings.rs). No logic here:
//! the rows are the core's `SteeringRow`s, the same numbers `solve --steering` writes.

use super::error::JsError;
use super::pipeline::Pipeline;
use crate::pipeline::{SharedSteeringLog, SteeringLog, SteeringLogger};
use serde::Serialize;
use wasm_bindgen::prelude::*;

fn js(v: &impl Serialize) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

/// The steering on request (`pipeline.keepSteering()`): the run keeps what each solved
/// cycle's steering is made from; `rows(cycle)` computes that cycle's rows (the steering CSV's
/// numbers, `crate::pipeline::SteeringRow`) when it is looked at, or `null` for no such solved cycle.
#[wasm_bindgen]
pub struct SteeringLogJs {
    log: SharedSteeringLog,
}

#[wasm_bindgen]
impl SteeringLogJs {
    pub fn rows(&self, cycle: &str) -> Result<JsValue, JsError> {
        let log = self.log.lock().unwrap_or_else(|e| e.into_inner());
        match log.of(cycle) {
            Some(c) => js(&c.rows),
            None => Ok(JsValue::NULL),
        }
    }
}

#[wasm_bindgen]
impl Pipeline {
    /// Keeps every solved cycle's steering inputs for `SteeringLogJs.rows` (needs the design
    /// axis; call before the inclinometer log or the jobs): no prognosis or correction curve
    /// is computed during the run, only for the cycles looked at.
    #[wasm_bindgen(js_name = keepSteering)]
    pub fn keep_steering(&mut self) -> Result<SteeringLogJs, JsError> {
        let core = self.running()?;
        let axis = core
            .design_axis()
            .ok_or_else(|| JsError::new("steering needs a design axis (setDesignAxis first)"))?;
        let log = SteeringLog::new(axis, core.project().steering);
        core.observe(Box::new(SteeringLogger(log.clone())))
            .map_err(|e| JsError::new(&e.to_string()))?;
        Ok(SteeringLogJs { log })
    }

    /// After `finish()`: the ring table rows (the `--ring-table` columns), or `null`.
    pub fn rings(&self) -> Result<JsValue, JsError> {
        js(&self.output()?.rings)
    }
}
