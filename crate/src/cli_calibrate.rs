//! `shieldpose calibrate` (formats.md 1.1 "Calibration check"): reads the logs through the
//! pipeline, runs the library's check (`shieldpose::calibrate`) and writes its JSON (stdout
//! without `--json`), the project with the estimated calibration (`--write`) and the HTML
//! report (`--report`). Outputs never name an input or each other; each is written to a
//! temporary file in its folder and renamed over the target once everything succeeded.

use clap::Args;
use shieldpose::calibrate::{self, check, report::report_html, CheckOptions};
use shieldpose::pipeline::{Pipeline, Project};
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
    match run_inner(a) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::from(2)
        }
    }
}

/// The path as the file system names it: canonical when it exists, else its canonical folder
/// joined with its name.
fn identity(p: &Path) -> PathBuf {
    if let Ok(c) = std::fs::canonicalize(p) {
        return c;
    }
    let parent = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    match (std::fs::canonicalize(parent), p.file_name()) {
        (Ok(d), Some(n)) => d.join(n),
        _ => p.to_path_buf(),
    }
}

fn check_paths(a: &CalibrateArgs) -> Result<(), String> {
    let inputs = [&a.project, &a.total_station, &a.inclinometer];
    let outputs: Vec<(&str, &PathBuf)> = [
        ("--json", &a.json),
        ("--write", &a.write),
        ("--report", &a.report),
    ]
    .into_iter()
    .filter_map(|(n, p)| p.as_ref().map(|p| (n, p)))
    .collect();
    for (k, (name, out)) in outputs.iter().enumerate() {
        let id = identity(out);
        for i in inputs {
            if identity(i) == id {
                return Err(format!(
                    "shieldpose calibrate: {name} {} names an input file ({}): refusing to overwrite it",
                    out.display(),
                    i.display()
                ));
            }
        }
        for (other, p) in &outputs[..k] {
            if identity(p) == id {
                return Err(format!(
                    "shieldpose calibrate: {name} and {other} name the same file {}",
                    out.display()
                ));
            }
        }
    }
    Ok(())
}

fn run_inner(a: &CalibrateArgs) -> Result<(), String> {
    check_paths(a)?;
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
    eprint!("{}", summary.stderr_text());
    let cycles = collected.into_cycles();

    let cal = project.json.calibration.to_calibration();
    let opts = CheckOptions {
        drift_window: a.drift_window,
        ..CheckOptions::from_cycle_options(&project.options)
    };
    let result = check(&cal, &project.setup, &cycles, &opts)
        .map_err(|e| format!("shieldpose calibrate: {e}"))?;
    for w in &result.warnings {
        eprintln!("{}: warning: {w}", a.project.display());
    }
    let mut json = serde_json::to_string_pretty(&result).map_err(|e| e.to_string())?;
    json.push('\n');

    let mut outputs: Vec<(&Path, String)> = Vec::new();
    match &a.json {
        Some(p) => outputs.push((p, json)),
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(json.as_bytes())
                .and_then(|_| out.flush())
                .map_err(|e| format!("stdout: {e}"))?;
        }
    }
    if let Some(p) = &a.write {
        outputs.push((p, written_project(&project_text, &result.written)?));
    }
    if let Some(p) = &a.report {
        let title = project
            .json
            .name
            .clone()
            .unwrap_or_else(|| a.project.display().to_string());
        outputs.push((p, report_html(&result, &title)));
    }
    write_all(&outputs)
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

/// Writes each output to a temporary file in its folder, then renames them all over their
/// targets; a target that is not a regular file (a device, a FIFO) is written directly. On
/// any failure the temporary files are removed and the targets keep their content.
fn write_all(outputs: &[(&Path, String)]) -> Result<(), String> {
    let mut temps: Vec<(PathBuf, PathBuf)> = Vec::new();
    let cleanup = |temps: &[(PathBuf, PathBuf)]| {
        for (t, _) in temps {
            let _ = std::fs::remove_file(t);
        }
    };
    for (target, text) in outputs {
        let meta = std::fs::metadata(target);
        if meta.as_ref().is_ok_and(|m| !m.is_file()) {
            if let Err(e) = std::fs::OpenOptions::new()
                .write(true)
                .open(target)
                .and_then(|mut f| f.write_all(text.as_bytes()))
            {
                cleanup(&temps);
                return Err(format!("{}: {e}", target.display()));
            }
            continue;
        }
        // A link to a regular file: the file it names is replaced.
        let real = std::fs::canonicalize(target).unwrap_or_else(|_| target.to_path_buf());
        let name = real.file_name().unwrap_or_default().to_string_lossy();
        let tmp = real.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
        let res = std::fs::File::create(&tmp).and_then(|mut f| {
            f.write_all(text.as_bytes())?;
            f.sync_all()
        });
        temps.push((tmp, real));
        if let Err(e) = res {
            cleanup(&temps);
            return Err(format!("{}: {e}", target.display()));
        }
    }
    for (k, (tmp, real)) in temps.iter().enumerate() {
        if let Err(e) = std::fs::rename(tmp, real) {
            cleanup(&temps[k..]);
            return Err(format!("{}: {e}", real.display()));
        }
    }
    Ok(())
}
