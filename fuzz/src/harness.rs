//! Fuzz harnesses, one function per cargo-fuzz target. Shared by the fuzz targets
//! (`fuzz/fuzz_targets/*.rs`, nightly, libFuzzer) and by `crate/tests/fuzz_regressions.rs`
//! (stable, `cargo test`), which runs them over every file in `fuzz/regressions/<target>/`.
//!
//! Contract checked: no panic (incl. arithmetic overflow with debug assertions), no hang, and
//! for `inclinometer_log` the output does not depend on how the log is split into chunks.

use shieldpose::design_axis::DesignAxis;
use shieldpose::pipeline::{Output, Pipeline, PipelineError};

/// A valid project: `shared/drives/paper_example/project.json`.
pub const PROJECT_JSON: &str = include_str!("../data/project.json");
/// A valid total-station log: the first 50 lines of the paper_example drive's `ts.csv`.
pub const TS_LOG: &[u8] = include_bytes!("../data/ts.csv");
/// Its first three cycles (the inclinometer target runs twice per input: keep it fast).
pub const TS_LOG_SHORT: &[u8] = include_bytes!("../data/ts_short.csv");
/// A small valid inclinometer log: paper_example's `incl.csv` over the first cycle, at 5 Hz.
pub const INCL_LOG: &[u8] = include_bytes!("../data/incl.csv");

/// Every text export of a run, so that all of the formatting code runs.
fn render(out: &Output) -> String {
    let mut s = out.results_csv();
    s.push_str(&out.residuals_csv());
    s.push_str(&out.stderr_text());
    s.push_str(&out.json());
    s.push_str(&out.report_html());
    s.push_str(&out.report_html_with(&shieldpose::pipeline::ReportOptions {
        lang: shieldpose::pipeline::Lang::Zh,
        ..Default::default()
    }));
    s
}

/// A whole run: the total-station log in one push, the inclinometer log in `incl_chunks`.
fn run<'a>(
    project: &str,
    ts: &[u8],
    incl_chunks: impl IntoIterator<Item = &'a [u8]>,
) -> Result<String, PipelineError> {
    let mut p = Pipeline::from_project_json(project, "ts.csv", "incl.csv")?;
    p.push_total_station(ts)?;
    p.end_total_station()?;
    for c in incl_chunks {
        p.push_inclinometer(c)?;
    }
    let out = p.finish()?;
    Ok(render(&out))
}

/// Target `total_station_log`: the input is the total-station log.
pub fn total_station_log(data: &[u8]) {
    let _ = run(PROJECT_JSON, data, [INCL_LOG]);
}

/// Splits `body` into chunks whose lengths cycle through `lens` (each 1..=256).
fn chunks<'a>(body: &'a [u8], lens: &[u8]) -> Vec<&'a [u8]> {
    if lens.is_empty() {
        return vec![body];
    }
    let mut out = Vec::new();
    let mut rest = body;
    let mut i = 0;
    while !rest.is_empty() {
        let n = (lens[i % lens.len()] as usize + 1).min(rest.len());
        let (a, b) = rest.split_at(n);
        out.push(a);
        rest = b;
        i += 1;
    }
    out
}

/// Target `inclinometer_log`: `data[0] % 8` = k chunk-length bytes follow, then the log.
/// The log is run once whole and once split into chunks of those lengths (cycled); both runs
/// must give the same outputs (or the same error).
pub fn inclinometer_log(data: &[u8]) {
    let Some((&k, rest)) = data.split_first() else {
        return;
    };
    let k = (k as usize % 8).min(rest.len());
    let (lens, body) = rest.split_at(k);
    let whole = run(PROJECT_JSON, TS_LOG_SHORT, [body]).map_err(|e| e.to_string());
    let split = run(PROJECT_JSON, TS_LOG_SHORT, chunks(body, lens)).map_err(|e| e.to_string());
    assert_eq!(whole, split, "output depends on the chunking {lens:?}");
}

/// Target `project_json`: the input is the project file; a valid one is then run on the
/// fixed logs.
pub fn project_json(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let _ = run(&text, TS_LOG, [INCL_LOG]);
}

/// Exercises a parsed axis: its range, evaluation and projection in and outside the range.
fn use_axis(axis: &DesignAxis) {
    let (a, b) = (axis.start_chainage(), axis.end_chainage());
    for c in [a, b, 0.5 * (a + b), a - 10.0, b + 10.0, a + 0.25 * (b - a)] {
        let (x, y, z, _az, _grade) = axis.evaluate(c);
        let _ = axis.project([x, y, z]);
        let _ = axis.project([x + 1.5, y - 2.5, z + 0.5]);
    }
    let _ = axis.project([0.0, 0.0, 0.0]);
    let _ = axis.project([f64::NAN, 1.0, 1.0]);
}

fn check_axis(r: Result<DesignAxis, shieldpose::design_axis::DesignAxisError>) {
    match r {
        Ok(axis) => use_axis(&axis),
        Err(e) => {
            let _ = (e.to_string(), e.path(), e.line());
        }
    }
}

/// Target `design_axis`: the input as a LandXML file and as a point table, through
/// `DesignAxis::parse` (which picks by the first character) and through each reader.
pub fn design_axis(data: &[u8]) {
    check_axis(DesignAxis::parse(data, "axis.xml", None));
    check_axis(DesignAxis::from_point_table(data, "axis.csv"));
    if let Ok(text) = std::str::from_utf8(data) {
        check_axis(DesignAxis::from_landxml(text, "axis.xml", None));
        check_axis(DesignAxis::from_landxml(
            text,
            "axis.xml",
            Some("DEMO-TBM-AXIS"),
        ));
    }
}
