//! `inspectLog(bytes, projectJson?, log?)`: the core's log inspection (`shieldpose inspect`)
//! for the app's import preview, as a plain JS object. `log`: `"total_station"` or
//! `"inclinometer"` (guessed when absent).

use crate::pipeline::import::LogKind;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(js_name = inspectLog)]
pub fn inspect_log(
    bytes: &[u8],
    project_json: Option<String>,
    log: Option<String>,
) -> Result<JsValue, JsError> {
    let kind = match log.as_deref() {
        None => None,
        Some("total_station") => Some(LogKind::TotalStation),
        Some("inclinometer") => Some(LogKind::Inclinometer),
        Some(other) => return Err(JsError::new(&format!("unknown log '{other}'"))),
    };
    let r = crate::pipeline::inspect::inspect(bytes, project_json.as_deref(), kind)
        .map_err(|e| JsError::new(&e.to_string()))?;
    serde_wasm_bindgen::to_value(&r).map_err(|e| JsError::new(&e.to_string()))
}
