//! `shieldpose calibrate` (formats.md 1.1 "Calibration check"): reads the logs through the
//! pipeline, runs the library's check (`shieldpose::calibrate`) and writes its JSON (stdout
//! without `--json`), the project with the estimated calibration (`--write`) and the HTML
//! report (`--report`). The outputs go through [`OutputSet`] (formats.md 1.1 "Safe outputs"):
//! none may name an input (so `--write` never replaces the project) or another output, and each
//! is renamed over its target only when the whole run succeeded.

use crate::cli_outputs::OutputSet;
use crate::cli_stdio::{err_line, err_text, out_text};
use clap::Args;
use shieldpose::calibrate::{self, check, report::report_html, CheckOptions};
use shieldpose::pipeline::{summary_line, Pipeline, Project};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub struct CalibrateArgs {
    /// The project file (shieldpose-project/1) whose calibration is checked.
    #[arg(long)]
    project: PathBuf,
    /// The total-station log (CSV).
    #[arg(long)]
    total_station: PathBuf,
    /// The inclinometer log (CSV), streamed.
    #[arg(long)]
    inclinometer: PathBuf,
    /// Write the check's JSON here (default: stdout).
    #[arg(long)]
    json: Option<PathBuf>,
    /// Save the project with the estimated calibration here (never the project itself).
    #[arg(long)]
    write: Option<PathBuf>,
    /// An HTML report: the table and the drift plot.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Cycles per window of the drift check.
    #[arg(long, default_value_t = calibrate::check::DEFAULT_DRIFT_WINDOW)]
    drift_window: usize,
}

/// Bytes per read.
const CHUNK: usize = 1 << 20;

pub fn run(a: &CalibrateArgs) -> ExitCode {
    let inputs = [
        a.project.as_path(),
        a.total_station.as_path(),
        a.inclinometer.as_path(),
    ];
    let outputs: Vec<&Path> = [&a.json, &a.write, &a.report]
        .into_iter()
        .flatten()
        .map(PathBuf::as_path)
        .collect();
    // Before anything is read: no output may name an input or another output.
    let mut set = match OutputSet::plan(&inputs, &outputs) {
        Ok(s) => s,
        Err(e) => return err_line(&format!("shieldpose calibrate: {e}")),
    };
    match run_inner(a, &mut set) {
        Ok(stdout) => match set.commit() {
            Ok(()) => stdout.map_or(ExitCode::SUCCESS, |t| out_text(&t)),
            Err(e) => err_line(&e.to_string()),
        },
        Err(e) => {
            set.abort();
            err_line(&e)
        }
    }
}

/// Runs the check and writes the planned outputs (not yet committed); the JSON for stdout when
/// there is no `--json`.
fn run_inner(a: &CalibrateArgs, set: &mut OutputSet) -> Result<Option<String>, String> {
    let at = |p: &Path| {
        let p = p.display().to_string();
        move |e: std::io::Error| format!("{p}: {e}")
    };
    let project_text = std::fs::read_to_string(&a.project).map_err(at(&a.project))?;
    let project =
        Project::parse(&project_text).map_err(|e| format!("{}: {e}", a.project.display()))?;
    let mut ts = std::fs::File::open(&a.total_station).map_err(at(&a.total_station))?;
    let mut incl = std::fs::File::open(&a.inclinometer).map_err(at(&a.inclinometer))?;
    let mut p = Pipeline::new(
        project.clone(),
        &a.total_station.display().to_string(),
        &a.inclinometer.display().to_string(),
    );
    let collected = calibrate::collect(&mut p, &project).map_err(|e| e.to_string())?;
    let mut buf = vec![0u8; CHUNK];
    let read = |f: &mut std::fs::File, path: &Path, buf: &mut [u8]| loop {
        match f.read(buf) {
            Ok(n) => return Ok(n),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(at(path)(e)),
        }
    };
    loop {
        let n = read(&mut ts, &a.total_station, &mut buf)?;
        if n == 0 {
            break;
        }
        p.push_total_station(&buf[..n]).map_err(|e| e.to_string())?;
    }
    p.end_total_station().map_err(|e| e.to_string())?;
    loop {
        let n = read(&mut incl, &a.inclinometer, &mut buf)?;
        if n == 0 {
            break;
        }
        p.push_inclinometer(&buf[..n]).map_err(|e| e.to_string())?;
    }
    let summary = p.finish_streaming().map_err(|e| e.to_string())?;
    let cycles = collected.into_cycles();

    let cal = project.json.calibration.to_calibration();
    let opts = CheckOptions {
        drift_window: a.drift_window,
        ..CheckOptions::from_cycle_options(&project.options)
    };
    let text = summary.stderr_text();
    let result = match check(&cal, &project.setup, &cycles, &opts) {
        Ok(r) => r,
        Err(e) => {
            let _ = err_text(&text);
            return Err(format!("shieldpose calibrate: {e}"));
        }
    };
    // stderr: rejected rows, then the warning lines, then the summary lines (formats.md).
    let warnings: String = result
        .warnings
        .iter()
        .map(|w| format!("{}: warning: {w}\n", a.project.display()))
        .collect();
    let first_summary = summary_line(&summary.total_station);
    let (rows, summaries) = text
        .rfind(first_summary.trim_end())
        .map_or((text.as_str(), ""), |k| text.split_at(k));
    if err_text(&format!("{rows}{warnings}{summaries}")) != ExitCode::SUCCESS {
        return Err(String::new());
    }
    let mut json = serde_json::to_string_pretty(&result).map_err(|e| e.to_string())?;
    json.push('\n');

    // The planned outputs in the order of `run`: --json, --write, --report.
    let mut texts: Vec<String> = Vec::new();
    let stdout = match &a.json {
        Some(_) => {
            texts.push(json);
            None
        }
        None => Some(json),
    };
    if a.write.is_some() {
        texts.push(written_project(&project_text, &result.written)?);
    }
    if a.report.is_some() {
        let title = project
            .json
            .name
            .clone()
            .unwrap_or_else(|| a.project.display().to_string());
        texts.push(report_html(&result, &title));
    }
    for (i, text) in texts.iter().enumerate() {
        let mut w = set.open(i).map_err(|e| e.to_string())?;
        w.write_all(text.as_bytes())
            .and_then(|_| w.flush())
            .map_err(|e| format!("{}: {e}", outputs_name(a, i)))?;
    }
    Ok(stdout)
}

/// The command-line name of the `i`-th planned output.
fn outputs_name(a: &CalibrateArgs, i: usize) -> String {
    [&a.json, &a.write, &a.report]
        .into_iter()
        .flatten()
        .nth(i)
        .map_or_else(String::new, |p| p.display().to_string())
}

/// The project text with the calibration's three installation parameters replaced (every
/// other key kept as written).
fn written_project(text: &str, w: &calibrate::check::Written) -> Result<String, String> {
    let mut doc: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("the project file: {e}"))?;
    let cal = doc
        .get_mut("calibration")
        .and_then(|c| c.as_object_mut())
        .ok_or("the project file has no calibration object")?;
    for (k, v) in [
        ("omega_p_deg", w.omega_p_deg),
        ("omega_s_deg", w.omega_s_deg),
        ("theta_deg", w.theta_deg),
    ] {
        cal.insert(k.to_string(), serde_json::json!(v));
    }
    let mut s = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?;
    s.push('\n');
    Ok(s)
}
