//! Steering for the app (`docs/steering.md`): `pipeline.enableSteering()` (after
//! `setDesignAxis`, before the inclinometer log) returns a `SteeringFeed` whose `take()` gives
//! the steering of the cycles solved since the last take, as plain objects
//! `{cycle, rows: [{ahead_m, hdev_head_mm, …, corr_hdev_head_mm, steer_h_mm_per_m, …}]}` (the
//! steering CSV's columns, `null` where the CSV field is empty); after `finish()`,
//! `pipeline.rings()` gives the ring table (`null` when the run knew no rings). No logic here:
//! the rows are the core's `SteeringRow`s, the same numbers `solve --steering` writes.

use super::error::JsError;
use super::pipeline::Pipeline;
use crate::pipeline::{CycleSteering, SteeringCollector};
use serde::Serialize;
use std::sync::{Arc, Mutex};
use wasm_bindgen::prelude::*;

fn js(v: &impl Serialize) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

/// The steering of the solved cycles, drained by `take()`.
#[wasm_bindgen]
pub struct SteeringFeed {
    buf: Arc<Mutex<Vec<CycleSteering>>>,
}

#[wasm_bindgen]
impl SteeringFeed {
    /// The cycles' steering since the last take, in cycle order.
    pub fn take(&self) -> Result<JsValue, JsError> {
        let v = std::mem::take(&mut *self.buf.lock().unwrap_or_else(|e| e.into_inner()));
        js(&v)
    }
}

#[wasm_bindgen]
impl Pipeline {
    /// Starts collecting the steering of every solved cycle (needs the design axis; call before
    /// `pushInclinometer`).
    #[wasm_bindgen(js_name = enableSteering)]
    pub fn enable_steering(&mut self) -> Result<SteeringFeed, JsError> {
        let core = self.running()?;
        let axis = core
            .design_axis()
            .ok_or_else(|| JsError::new("steering needs a design axis (setDesignAxis first)"))?;
        let buf = Arc::new(Mutex::new(Vec::new()));
        let o = SteeringCollector::new(axis, core.project().steering, buf.clone());
        core.observe(Box::new(o))
            .map_err(|e| JsError::new(&e.to_string()))?;
        Ok(SteeringFeed { buf })
    }

    /// After `finish()`: the ring table rows (the `--ring-table` columns), or `null`.
    pub fn rings(&self) -> Result<JsValue, JsError> {
        js(&self.output()?.rings)
    }
}
