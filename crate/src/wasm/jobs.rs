//! The run over two workers (`docs/performance.md` "two workers", web/src/jobs.ts): a reader
//! run's `emitJobs` / `takeJobs` / `finishJobs`, a solver run's `pushJobs`. The jobs are the
//! core's bytes (`pipeline/run/job_codec.rs`); nothing here reads them.

use super::error::{err, JsError};
use super::pipeline::{Pipeline, State};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Pipeline {
    /// A reader run (the first of two workers, `docs/performance.md`): the closed cycle
    /// windows are not solved here but encoded as jobs (`takeJobs()`, the last ones from
    /// `finishJobs()`) for a solver run's `pushJobs`. Call before `endTotalStation`.
    #[wasm_bindgen(js_name = emitJobs)]
    pub fn emit_jobs(&mut self) -> Result<(), JsError> {
        self.running()?.emit_jobs().map_err(err)
    }

    /// A reader run: the encoded jobs since the last take (bytes to transfer to the solver).
    #[wasm_bindgen(js_name = takeJobs)]
    pub fn take_jobs(&mut self) -> Result<Vec<u8>, JsError> {
        Ok(self.running()?.take_jobs())
    }

    /// A reader run: ends both logs; the last jobs and the reader's accounting of the logs
    /// (rows read, rejected rows) for the solver run. The run is over afterwards.
    #[wasm_bindgen(js_name = finishJobs)]
    pub fn finish_jobs(&mut self) -> Result<Vec<u8>, JsError> {
        match std::mem::replace(&mut self.state, State::Failed) {
            State::Running(c) => c.finish_jobs().map_err(err),
            other => {
                self.state = other;
                Err(JsError::new("pipeline already finished"))
            }
        }
    }

    /// A solver run: a reader run's job bytes, instead of the logs (set the run up as usual
    /// first); `finish()` after the reader's last bytes.
    #[wasm_bindgen(js_name = pushJobs)]
    pub fn push_jobs(&mut self, bytes: &[u8]) -> Result<(), JsError> {
        let c = self.running()?;
        let r = c.push_jobs(bytes).map_err(err);
        self.solved = c.cycles_solved();
        r
    }
}
