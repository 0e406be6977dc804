//! The writers of a streaming run: results CSV rows, residuals CSV rows and JSON cycle objects
//! as the cycles are solved, and the summary it keeps instead of the cycles.

use crate::pipeline::export;
use crate::pipeline::results::{CycleResult, Outcome, ReportSummary};
use std::collections::BTreeMap;
use std::io::Write;

/// Where a streaming run writes (see [`Pipeline::stream`]). The CSV headers are written at
/// `end_total_station`, the rows as the cycles are solved.
#[derive(Default)]
pub struct StreamOutputs {
    pub results: Option<Box<dyn Write + Send>>,
    pub residuals: Option<Box<dyn Write + Send>>,
    /// The JSON export's cycle objects, each with the separator before it; the whole document
    /// is [`RunSummary::write_json`] with these bytes.
    pub json_cycles: Option<Box<dyn Write + Send>>,
    /// Keep the compact per-cycle summary of the HTML report ([`RunSummary::report_html`]).
    pub report: bool,
}

/// Writes cycles as they come, keeps the summary.
pub(super) struct Streamer {
    pub(super) out: StreamOutputs,
    pub(super) ncols: usize,
    #[cfg_attr(all(feature = "hot", not(feature = "cold")), allow(dead_code))]
    pub(super) json_first: bool,
    #[cfg_attr(all(feature = "hot", not(feature = "cold")), allow(dead_code))]
    pub(super) buf: String,
    pub(super) by_status: BTreeMap<String, usize>,
    pub(super) errors: Vec<(String, crate::pipeline::results::CycleError)>,
    pub(super) report: Option<ReportSummary>,
    pub(super) count: usize,
    pub(super) error: Option<std::io::Error>,
}

impl Streamer {
    fn write(
        w: &mut Option<Box<dyn Write + Send>>,
        bytes: &[u8],
        error: &mut Option<std::io::Error>,
    ) {
        if let (Some(w), None) = (w.as_mut(), error.as_ref()) {
            if let Err(e) = w.write_all(bytes) {
                *error = Some(e);
            }
        }
    }

    pub(super) fn begin(&mut self, columns: &[&str]) {
        self.ncols = columns.len();
        let mut h = columns.join(",");
        h.push('\n');
        Self::write(&mut self.out.results, h.as_bytes(), &mut self.error);
        let mut h = export::RESIDUALS_COLUMNS.join(",");
        h.push('\n');
        Self::write(&mut self.out.residuals, h.as_bytes(), &mut self.error);
    }

    pub(super) fn cycle(&mut self, c: CycleResult) {
        self.count += 1;
        match self.by_status.get_mut(export::status_key(&c)) {
            Some(n) => *n += 1,
            None => {
                self.by_status.insert(export::status_key(&c).to_string(), 1);
            }
        }
        if let Outcome::Error(e) = &c.outcome {
            self.errors.push((c.cycle.clone(), e.clone()));
        }
        self.write_texts(&c);
    }

    /// The cycle's results and residual rows and its JSON object, to the writers given, and
    /// its part of the report's summary (when kept).
    #[cfg(any(feature = "cold", not(feature = "hot")))]
    fn write_texts(&mut self, c: &CycleResult) {
        if let Some(r) = &mut self.report {
            r.push(c);
        }
        if self.out.results.is_some() {
            self.buf.clear();
            export::write_results_row(c, self.ncols, &mut self.buf);
            Self::write(&mut self.out.results, self.buf.as_bytes(), &mut self.error);
        }
        if self.out.residuals.is_some() {
            self.buf.clear();
            export::write_residual_rows(c, &mut self.buf);
            Self::write(
                &mut self.out.residuals,
                self.buf.as_bytes(),
                &mut self.error,
            );
        }
        if self.out.json_cycles.is_some() {
            self.buf.clear();
            export::json_cycle(c, self.json_first, &mut self.buf);
            self.json_first = false;
            Self::write(
                &mut self.out.json_cycles,
                self.buf.as_bytes(),
                &mut self.error,
            );
        }
    }

    /// The web app's hot module writes no text and keeps no report ([`Pipeline::stream`]
    /// refuses them): its results are the typed table, its downloads and the report are made
    /// by the cold module, so the CSV and JSON writers and the report's summary are not linked
    /// into it.
    #[cfg(all(feature = "hot", not(feature = "cold")))]
    fn write_texts(&mut self, _: &CycleResult) {}

    pub(super) fn flush(&mut self) -> std::io::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        for w in [
            &mut self.out.results,
            &mut self.out.residuals,
            &mut self.out.json_cycles,
        ]
        .into_iter()
        .flatten()
        {
            w.flush()?;
        }
        Ok(())
    }
}
