//! `benchmarkCycle(input, iterations)`: solves one single-cycle input `iterations` times inside
//! wasm, so the Node benchmark times the core without the JS <-> Rust marshalling.

use crate::single_cycle::{self, CycleInputJson};
use wasm_bindgen::prelude::*;

/// Returns the sum of the solved tail x over all iterations (so the work cannot be elided).
#[wasm_bindgen(js_name = benchmarkCycle)]
pub fn benchmark_cycle(input: JsValue, iterations: u32) -> Result<f64, JsError> {
    let input: CycleInputJson = serde_wasm_bindgen::from_value(input)
        .map_err(|e| JsError::new(&format!("invalid input: {e}")))?;
    let mut sum = 0.0;
    for _ in 0..iterations {
        sum += single_cycle::solve_core(&input)
            .map_err(|e| JsError::new(&e.to_string()))?
            .fusion
            .tail
            .x;
    }
    Ok(sum)
}
