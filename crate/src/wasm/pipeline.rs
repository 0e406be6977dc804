//! `new Pipeline(projectJson, tsName, inclName)`: the chunked log pipeline for JS. Optionally
//! `setDesignAxis(...)`, `setOutputs(...)`, push the total-station log, end it, optionally
//! `keepSamples(n)`, push the inclinometer log, `finish()`, then read the outputs.
//!
//! The run streams: each cycle's results and residual rows (and JSON cycle object) are written
//! as it is solved, into buffers in wasm memory. `takeResultsCsv()` / `takeResidualsCsv()`
//! return what has accumulated since the last take (header first) and empty the buffer, at any
//! time, so a long log needs no more memory than the JS side keeps. `resultsCsv()`,
//! `residualsCsv()` (what was not taken), `json()`, `stderrText()` and `reportHtml()` are read
//! after `finish()` (those text outputs are the cold module's: `text_outputs.rs`; the typed
//! results `table()`, `tablePart()`, `messages()` the hot module's; the run over two workers'
//! exports in `jobs.rs`, the rings file in `rings.rs`, the steering in `steering.rs`).
//! Every method throws an `Error` with the message on failure.

use super::error::{err, JsError};
#[cfg(any(feature = "hot", not(feature = "cold")))]
use super::typed;
#[cfg(any(feature = "cold", not(feature = "hot")))]
use crate::design_axis::{AxisOptions, DesignAxis};
use crate::pipeline::{Pipeline as Core, RunSummary, StreamOutputs, TableObserver};
use std::sync::{Arc, Mutex};
use wasm_bindgen::prelude::*;

pub(super) enum State {
    Running(Box<Core>),
    Done(Box<RunSummary>),
    Failed,
}

/// An output buffer shared by the core's writer and the JS methods.
#[derive(Clone, Default)]
pub(super) struct Buf(Arc<Mutex<Vec<u8>>>);

impl std::io::Write for Buf {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.0
            .lock()
            .map_err(|_| std::io::Error::other("poisoned"))?
            .extend_from_slice(b);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Buf {
    #[cfg(any(feature = "cold", not(feature = "hot")))]
    pub(super) fn take(&self) -> String {
        let v = self
            .0
            .lock()
            .map(|mut v| std::mem::take(&mut *v))
            .unwrap_or_default();
        String::from_utf8(v).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
    }
    #[cfg(any(feature = "cold", not(feature = "hot")))]
    pub(super) fn text(&self) -> String {
        self.0
            .lock()
            .map(|v| String::from_utf8_lossy(&v).into_owned())
            .unwrap_or_default()
    }
    #[cfg(any(feature = "cold", not(feature = "hot")))]
    pub(super) fn bytes(&self) -> Vec<u8> {
        self.0.lock().map(|v| v.clone()).unwrap_or_default()
    }
    #[cfg(any(feature = "cold", not(feature = "hot")))]
    /// The bytes, leaving the buffer empty.
    pub(super) fn take_bytes(&self) -> Vec<u8> {
        self.0
            .lock()
            .map(|mut v| std::mem::take(&mut *v))
            .unwrap_or_default()
    }
}

/// The chunked pipeline (formats.md), as in `shieldpose solve`.
#[wasm_bindgen]
pub struct Pipeline {
    pub(super) state: State,
    pub(super) solved: usize,
    pub(super) results: Buf,
    pub(super) residuals: Buf,
    pub(super) json: Option<Buf>,
    report: bool,
    /// The design-axis file's name, for the report.
    pub(super) axis_file: Option<String>,
    /// The typed results, filled as the cycles are solved.
    table: TableObserver,
    /// The measuring order the cycles were split by (after `endTotalStation`).
    order: Option<Vec<String>>,
}

#[wasm_bindgen]
impl Pipeline {
    /// `projectJson`: the project file's text; the names are printed in the stderr text.
    #[wasm_bindgen(constructor)]
    pub fn new(project_json: &str, ts_name: &str, incl_name: &str) -> Result<Pipeline, JsError> {
        let core = Core::from_project_json(project_json, ts_name, incl_name).map_err(err)?;
        let mut p = Pipeline {
            state: State::Running(Box::new(core)),
            solved: 0,
            results: Buf::default(),
            residuals: Buf::default(),
            json: None,
            report: false,
            axis_file: None,
            table: TableObserver::default(),
            order: None,
        };
        // the hot module (web app) has neither the JSON export, the report nor the CSVs: off there
        let cold = cfg!(any(feature = "cold", not(feature = "hot")));
        p.set_outputs(cold, cold, Some(cold))?;
        let table = Box::new(p.table.clone());
        p.running()?.observe(table).map_err(err)?;
        Ok(p)
    }

    pub(super) fn running(&mut self) -> Result<&mut Core, JsError> {
        match &mut self.state {
            State::Running(c) => Ok(c),
            _ => Err(JsError::new("pipeline already finished")),
        }
    }

    pub(super) fn output(&self) -> Result<&RunSummary, JsError> {
        match &self.state {
            State::Done(o) => Ok(o),
            _ => Err(JsError::new("pipeline not finished: call finish() first")),
        }
    }

    /// Whether the run keeps the JSON export's cycles (`json()`) and the report's per-cycle
    /// summary (`reportHtml()`); both on by default. Turn them off for a long log whose results
    /// are drained with `takeResultsCsv()`. `csv` (default on): whether the run writes the
    /// results and residuals CSVs at all; the app's run does not (its results are `table()`,
    /// the CSVs are made for a download by another run, `setCsvOnly`). The hot module writes
    /// no text: there `csv` is off by default and `json` or `csv` on throws. Call before
    /// `endTotalStation`.
    #[wasm_bindgen(js_name = setOutputs)]
    pub fn set_outputs(
        &mut self,
        json: bool,
        report: bool,
        csv: Option<bool>,
    ) -> Result<(), JsError> {
        // the hot module writes no CSV (pipeline/run/streamer.rs `write_texts`): off there
        let csv = csv.unwrap_or(cfg!(any(feature = "cold", not(feature = "hot"))));
        let (results, residuals) = (self.results.clone(), self.residuals.clone());
        let json_buf = json.then(Buf::default);
        let outputs = StreamOutputs {
            results: csv.then(|| Box::new(results) as Box<dyn std::io::Write + Send>),
            residuals: csv.then(|| Box::new(residuals) as Box<dyn std::io::Write + Send>),
            json_cycles: json_buf
                .clone()
                .map(|b| Box::new(b) as Box<dyn std::io::Write + Send>),
            report,
        };
        self.running()?.stream(outputs).map_err(err)?;
        (self.json, self.report) = (json_buf, report);
        Ok(())
    }

    #[cfg(any(feature = "cold", not(feature = "hot")))]
    /// Only the JSON export (for a download made after the run, as another run of the same
    /// files): no results or residuals CSV, no report; drain the cycle objects with
    /// `takeJsonCycles()` and put them between `jsonHead()` and `jsonTail()`. Call before
    /// `endTotalStation`, instead of `setOutputs`.
    #[wasm_bindgen(js_name = setJsonOnly)]
    pub fn set_json_only(&mut self) -> Result<(), JsError> {
        let json_buf = Buf::default();
        let outputs = StreamOutputs {
            results: None,
            residuals: None,
            json_cycles: Some(Box::new(json_buf.clone())),
            report: false,
        };
        self.running()?.stream(outputs).map_err(err)?;
        (self.json, self.report) = (Some(json_buf), false);
        Ok(())
    }

    #[cfg(any(feature = "cold", not(feature = "hot")))]
    /// Only the results and residuals CSVs (for a download made after the run, as another run
    /// of the same files: the app's run writes neither, `setOutputs(.., .., false)`): no JSON
    /// export, no report. Drain them with `takeResultsCsvBytes()` / `takeResidualsCsvBytes()`
    /// after each chunk and after `finish()`; together the takes are the CLI's `--out` and
    /// `--residuals` files byte for byte. Call before `endTotalStation`, instead of `setOutputs`.
    #[wasm_bindgen(js_name = setCsvOnly)]
    pub fn set_csv_only(&mut self) -> Result<(), JsError> {
        let outputs = StreamOutputs {
            results: Some(Box::new(self.results.clone())),
            residuals: Some(Box::new(self.residuals.clone())),
            json_cycles: None,
            report: false,
        };
        self.running()?.stream(outputs).map_err(err)?;
        (self.json, self.report) = (None, false);
        Ok(())
    }

    #[cfg(any(feature = "cold", not(feature = "hot")))]
    /// The results CSV's bytes written since the last take (the header comes with the first),
    /// emptying the buffer; at any time (see `setCsvOnly`).
    #[wasm_bindgen(js_name = takeResultsCsvBytes)]
    pub fn take_results_csv_bytes(&self) -> Vec<u8> {
        self.results.take_bytes()
    }

    #[cfg(any(feature = "cold", not(feature = "hot")))]
    /// The residuals CSV's bytes written since the last take, emptying the buffer.
    #[wasm_bindgen(js_name = takeResidualsCsvBytes)]
    pub fn take_residuals_csv_bytes(&self) -> Vec<u8> {
        self.residuals.take_bytes()
    }

    #[cfg(any(feature = "cold", not(feature = "hot")))]
    /// The JSON cycle objects written since the last take (see `setJsonOnly`).
    #[wasm_bindgen(js_name = takeJsonCycles)]
    pub fn take_json_cycles(&self) -> Vec<u8> {
        self.json.as_ref().map(Buf::take_bytes).unwrap_or_default()
    }

    #[cfg(any(feature = "cold", not(feature = "hot")))]
    /// After `finish()`: the JSON export's text before its cycle objects.
    #[wasm_bindgen(js_name = jsonHead)]
    pub fn json_head(&self) -> Result<Vec<u8>, JsError> {
        Ok(self.output()?.json_envelope().0.into_bytes())
    }

    #[cfg(any(feature = "cold", not(feature = "hot")))]
    /// After `finish()`: the JSON export's text after its cycle objects.
    #[wasm_bindgen(js_name = jsonTail)]
    pub fn json_tail(&self) -> Result<Vec<u8>, JsError> {
        Ok(self.output()?.json_envelope().1.as_bytes().to_vec())
    }

    /// The JSON export then carries per cycle `solved.robust.samples_deg` (`[[pitch, roll],
    /// ...]`, degrees) and `solved.robust.weights` (the final robust weights) until `maxTotal`
    /// samples in all have been kept; later cycles omit both keys. Off by default. Call before
    /// the inclinometer log.
    #[wasm_bindgen(js_name = keepSamples)]
    pub fn keep_samples(&mut self, max_total: usize) -> Result<(), JsError> {
        self.running()?.keep_samples(max_total).map_err(err)
    }

    /// With `false`, the samples kept by `keepSamples` go to the typed results (`table()`)
    /// only, not into the JSON export (which then is the CLI's). Call before the inclinometer log.
    #[wasm_bindgen(js_name = samplesInJson)]
    pub fn samples_in_json(&mut self, on: bool) -> Result<(), JsError> {
        self.running()?.samples_in_json(on).map_err(err)
    }

    #[cfg(any(feature = "cold", not(feature = "hot")))]
    /// The design axis (LandXML 1.2 or a `chainage,x,y,z` table; `fileName` is used in messages,
    /// `alignment` picks a LandXML alignment, default the first). Call before
    /// `pushTotalStation` (at the latest before `endTotalStation`); throws `PATH:LINE: REASON`
    /// for an invalid axis.
    #[wasm_bindgen(js_name = setDesignAxis)]
    pub fn set_design_axis(
        &mut self,
        file_name: &str,
        bytes: &[u8],
        alignment: Option<String>,
    ) -> Result<(), JsError> {
        let core = self.running()?;
        let opts = AxisOptions {
            alignment,
            linear_unit: core.linear_unit(),
        };
        let axis = DesignAxis::parse_with(bytes, file_name, &opts).map_err(err)?;
        core.set_design_axis(axis).map_err(err)?;
        self.axis_file = Some(file_name.to_string());
        Ok(())
    }

    #[cfg(any(feature = "hot", not(feature = "cold")))]
    /// The design axis as the bytes of `designAxisGeometry` (the cold module's reader,
    /// `design_axis::encoding`); `fileName` is the axis file's, for the report. Call before
    /// `endTotalStation`; throws when the bytes are not an encoded axis.
    #[wasm_bindgen(js_name = setDesignAxisGeometry)]
    pub fn set_design_axis_geometry(
        &mut self,
        file_name: &str,
        bytes: &[u8],
    ) -> Result<(), JsError> {
        // bytes that are not an encoded axis: a programming error between the modules (untyped)
        let axis = crate::design_axis::encoding::decode(bytes)
            .map_err(|e| JsError::new(&e.to_string()))?;
        self.running()?.set_design_axis(axis).map_err(err)?;
        self.axis_file = Some(file_name.to_string());
        Ok(())
    }

    /// A chunk of the total-station log.
    #[wasm_bindgen(js_name = pushTotalStation)]
    pub fn push_total_station(&mut self, chunk: &[u8]) -> Result<(), JsError> {
        self.running()?.push_total_station(chunk).map_err(err)
    }

    /// Ends the total-station log (fixes the cycles).
    #[wasm_bindgen(js_name = endTotalStation)]
    pub fn end_total_station(&mut self) -> Result<(), JsError> {
        let core = self.running()?;
        core.end_total_station().map_err(err)?;
        self.order = core.measuring_order().map(<[String]>::to_vec);
        Ok(())
    }

    /// After `endTotalStation`: the measuring order the total-station rows were split into
    /// cycles by (formats.md "Observation cycles": `cycles.order` completed, or the learned
    /// order), or `undefined` when none applies (a `cycle` column, `cycles.split: "repeat"`,
    /// or no round in the log: version 1's rule).
    #[wasm_bindgen(js_name = measuringOrder)]
    pub fn measuring_order(&self) -> Option<Vec<String>> {
        self.order.clone()
    }

    /// A chunk of the inclinometer log; cycles whose window closed are solved (and their rows
    /// written to the output buffers) now.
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
                let out = c.finish_streaming().map_err(err)?;
                self.solved = out.cycles;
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

    /// Data rows read so far from both logs (for progress; the app counted line ends in JS,
    /// ≈ 0.1 s of the reader worker's time on the 104 MB log).
    #[wasm_bindgen(js_name = rowsRead)]
    pub fn rows_read(&self) -> usize {
        match &self.state {
            State::Running(c) => c.rows_read(),
            _ => 0,
        }
    }

    /// Cycles of the total-station log (known after `endTotalStation`).
    #[wasm_bindgen(js_name = cycleCount)]
    pub fn cycle_count(&self) -> usize {
        match &self.state {
            State::Running(c) => c.cycle_count(),
            State::Done(o) => o.cycles,
            State::Failed => 0,
        }
    }

    #[wasm_bindgen(js_name = stderrText)]
    pub fn stderr_text(&self) -> Result<String, JsError> {
        Ok(self.output()?.stderr_text())
    }

    #[cfg(any(feature = "hot", not(feature = "cold")))]
    /// After `finish()`: the typed results (`ResultTable` in web/src/results.ts: per-cycle
    /// columns as `Float64Array`s by name, residual rows and kept samples per cycle).
    pub fn table(&self) -> Result<typed::JsResultTable, JsError> {
        let run = self.output()?;
        let t = self
            .table
            .0
            .lock()
            .map_err(|_| JsError::new("result table poisoned"))?;
        typed::table(&t, run).map_err(|e| JsError::new(&format!("{e:?}")))
    }

    #[cfg(any(feature = "hot", not(feature = "cold")))]
    /// After `finish()`: `table()` without the per-cycle fields that `tablePart` gave (the
    /// residual rows, kept samples, names, design axis).
    #[wasm_bindgen(js_name = tableRest)]
    pub fn table_rest(&self) -> Result<typed::JsTableRest, JsError> {
        let run = self.output()?;
        let t = self
            .table
            .0
            .lock()
            .map_err(|_| JsError::new("result table poisoned"))?;
        typed::table_rest(&t, run).map_err(|e| JsError::new(&format!("{e:?}")))
    }

    #[cfg(any(feature = "hot", not(feature = "cold")))]
    /// The typed results of cycles `from..from + max` solved so far (fewer at the end), while
    /// the run goes or after `finish()`: the per-cycle fields of `table()` (`TablePart` in the
    /// .d.ts), for the app to show the cycles as they are solved.
    #[wasm_bindgen(js_name = tablePart)]
    pub fn table_part(&self, from: usize, max: usize) -> Result<typed::JsTablePart, JsError> {
        let has_axis = match &self.state {
            State::Running(c) => c.design_axis().is_some(),
            State::Done(o) => o.design_axis.is_some(),
            State::Failed => false,
        };
        let t = self
            .table
            .0
            .lock()
            .map_err(|_| JsError::new("result table poisoned"))?;
        typed::part(&t, from, max, has_axis).map_err(|e| JsError::new(&format!("{e:?}")))
    }

    #[cfg(any(feature = "hot", not(feature = "cold")))]
    /// After `finish()`: the run's messages as data (`RunMessages` in web/src/results.ts):
    /// per log its accounting and rejected rows `{code, params, file, line, column, text}`
    /// (`code`: the core's stable reason code), the failed cycles and the warnings.
    pub fn messages(&self) -> Result<typed::JsRunMessages, JsError> {
        typed::messages(self.output()?).map_err(|e| JsError::new(&e.to_string()))
    }
}
