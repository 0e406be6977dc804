//! `simulate(options)` (feature `dev-tools`, not in the app's wasm): a simulated drive as the
//! CLI's `shieldpose simulate` writes it, for the Node tests and benchmarks.

use crate::simulate::{simulate_to_strings, SimConfig};
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

/// The options the CLI has of the same name (others are not read); the rest keep the CLI's
/// defaults.
#[derive(Deserialize)]
#[serde(default)]
struct SimOptions {
    cycles: usize,
    seed: u64,
    dropouts: f64,
    blunders: usize,
    bad_rows: usize,
}

impl Default for SimOptions {
    fn default() -> Self {
        let d = SimConfig::default();
        SimOptions {
            cycles: d.cycles,
            seed: d.seed,
            dropouts: d.dropouts,
            blunders: d.blunders,
            bad_rows: d.bad_rows,
        }
    }
}

/// The files of the drive (`axis` absent without a design axis).
#[derive(Serialize)]
struct SimFiles {
    project: String,
    axis: Option<String>,
    ts: String,
    incl: String,
    truth: String,
}

#[wasm_bindgen]
pub fn simulate(options: JsValue) -> Result<JsValue, JsError> {
    let o: SimOptions = if options.is_undefined() {
        SimOptions::default()
    } else {
        serde_wasm_bindgen::from_value(options).map_err(|e| JsError::new(&e.to_string()))?
    };
    let cfg = SimConfig {
        cycles: o.cycles,
        seed: o.seed,
        dropouts: o.dropouts,
        blunders: o.blunders,
        bad_rows: o.bad_rows,
        ..SimConfig::default()
    };
    cfg.check().map_err(|e| JsError::new(&e.to_string()))?;
    let d = simulate_to_strings(&cfg).map_err(|e| JsError::new(&e.to_string()))?;
    let files = SimFiles {
        project: d.project,
        axis: d.axis,
        ts: d.ts,
        incl: d.incl,
        truth: d.truth,
    };
    serde_wasm_bindgen::to_value(&files).map_err(|e| JsError::new(&e.to_string()))
}
