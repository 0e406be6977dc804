//! The text outputs of a run for the downloads (cold module only, web/pkg-cold: the hot one's
//! run gives the typed results): the results and residuals CSVs taken as they are written or
//! at the end, the JSON export and the HTML report, as text or as UTF-8 bytes for a Blob.

use super::error::{err, JsError};
use super::pipeline::Pipeline;
use crate::pipeline::{Lang, ReportOptions};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Pipeline {
    /// The results CSV written since the last take (the header comes with the first), and
    /// empties the buffer. Works while running and after `finish()`.
    #[wasm_bindgen(js_name = takeResultsCsv)]
    pub fn take_results_csv(&self) -> String {
        self.results.take()
    }

    /// The residuals CSV written since the last take, and empties the buffer.
    #[wasm_bindgen(js_name = takeResidualsCsv)]
    pub fn take_residuals_csv(&self) -> String {
        self.residuals.take()
    }

    /// After `finish()`: the results CSV not yet taken (the whole file without takes).
    #[wasm_bindgen(js_name = resultsCsv)]
    pub fn results_csv(&self) -> Result<String, JsError> {
        self.output()?;
        Ok(self.results.text())
    }

    /// After `finish()`: the residuals CSV not yet taken (the whole file without takes).
    #[wasm_bindgen(js_name = residualsCsv)]
    pub fn residuals_csv(&self) -> Result<String, JsError> {
        self.output()?;
        Ok(self.residuals.text())
    }

    /// The JSON export (throws when `setOutputs` turned it off).
    pub fn json(&self) -> Result<String, JsError> {
        let out = self.output()?;
        let cycles = self
            .json
            .as_ref()
            .ok_or_else(|| JsError::new("the JSON export was turned off (setOutputs)"))?
            .bytes();
        let mut doc = Vec::new();
        out.write_json(&mut cycles.as_slice(), &mut doc)
            .map_err(err)?;
        String::from_utf8(doc).map_err(err)
    }

    /// The HTML report (throws when `setOutputs` turned it off); `lang`: `"en"` (default) or
    /// `"zh"` (a browser language such as `"zh-CN"` works too).
    #[wasm_bindgen(js_name = reportHtml)]
    pub fn report_html(&self, lang: Option<String>) -> Result<String, JsError> {
        let lang = match lang.as_deref() {
            None | Some("") => Lang::En,
            Some(l) => l.parse().map_err(err)?,
        };
        let opts = ReportOptions {
            lang,
            axis_file: self.axis_file.clone(),
            axis_unit: None,
        };
        self.output()?
            .report_html_with(&opts)
            .ok_or_else(|| JsError::new("the report was turned off (setOutputs)"))
    }

    /// After `finish()`: the results CSV not yet taken, as bytes (UTF-8, for a download Blob),
    /// and empties the buffer.
    #[wasm_bindgen(js_name = resultsCsvBytes)]
    pub fn results_csv_bytes(&self) -> Result<Vec<u8>, JsError> {
        self.output()?;
        Ok(self.results.take_bytes())
    }

    /// After `finish()`: the residuals CSV not yet taken, as bytes; empties the buffer.
    #[wasm_bindgen(js_name = residualsCsvBytes)]
    pub fn residuals_csv_bytes(&self) -> Result<Vec<u8>, JsError> {
        self.output()?;
        Ok(self.residuals.take_bytes())
    }

    /// `json()` as bytes.
    #[wasm_bindgen(js_name = jsonBytes)]
    pub fn json_bytes(&self) -> Result<Vec<u8>, JsError> {
        let out = self.output()?;
        let json = self
            .json
            .as_ref()
            .ok_or_else(|| JsError::new("the JSON export was turned off (setOutputs)"))?;
        let cycles = json.take_bytes();
        let mut doc = Vec::new();
        out.write_json(&mut cycles.as_slice(), &mut doc)
            .map_err(err)?;
        Ok(doc)
    }

    /// `reportHtml(lang)` as bytes.
    #[wasm_bindgen(js_name = reportHtmlBytes)]
    pub fn report_html_bytes(&self, lang: Option<String>) -> Result<Vec<u8>, JsError> {
        Ok(self.report_html(lang)?.into_bytes())
    }
}
