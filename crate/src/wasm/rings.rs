//! `pipeline.setRings(fileName, bytes)`: the rings file of a run (`ring,chainage_m`,
//! docs/steering.md "Ring table"), as the CLI's `--rings`, in both modules (the hot one's run,
//! the cold one's report and JSON export of the same inputs). No logic here: the core's
//! `parse_rings` and `Pipeline::ring_table`.

use super::error::{err, JsError};
use super::pipeline::Pipeline;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Pipeline {
    /// The ring table's rings, read whole (a bad row throws `PATH:LINE:COLUMN: REASON`, typed
    /// `rings.*`). Needs the design axis (set it first); call before the inclinometer log or
    /// the jobs.
    #[wasm_bindgen(js_name = setRings)]
    pub fn set_rings(&mut self, file_name: &str, bytes: &[u8]) -> Result<(), JsError> {
        let rings = crate::pipeline::parse_rings(bytes, file_name)?;
        self.running()?.ring_table(rings).map_err(err)?;
        Ok(())
    }
}
