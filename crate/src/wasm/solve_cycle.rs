//! `solveCycle(input) -> result`: the single-cycle JSON interface with plain JS objects.

use crate::single_cycle::{self, CycleInputJson};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// Solves one cycle given as a plain JS object shaped like a fusion vector (formats.md
/// "Single cycle"); returns a plain object with the vectors' `expected` field names plus
/// `status` and `excluded`. Throws an `Error` with the message on invalid input.
#[wasm_bindgen(js_name = solveCycle)]
pub fn solve_cycle(input: JsValue) -> Result<JsValue, JsError> {
    let input: CycleInputJson = serde_wasm_bindgen::from_value(input)
        .map_err(|e| JsError::new(&format!("invalid input: {e}")))?;
    let out = single_cycle::solve(&input).map_err(|e| JsError::new(&e.to_string()))?;
    out.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}
