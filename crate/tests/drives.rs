//! End-to-end: the three shared drives (`../shared/drives/`) through the library pipeline (in
//! several chunk sizes) and through the `shieldpose solve` binary, compared with their
//! expected files by the rules of `drives/README.md`.

mod common;

use shieldpose::pipeline::Pipeline;
use std::path::{Path, PathBuf};
use std::process::Command;

const DRIVES: [&str; 3] = ["paper_example", "mixed_formats", "design_axis"];

fn drive(name: &str) -> PathBuf {
    let d = common::shared().join("drives").join(name);
    assert!(d.join("expected.csv").is_file(), "drive {} missing", d.display());
    d
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::ReaderBuilder::new().has_headers(true).from_reader(text.as_bytes());
    let head = r.headers().expect("header").iter().map(String::from).collect();
    let rows = r.records().map(|x| x.expect("record").iter().map(String::from).collect()).collect();
    (head, rows)
}

fn num(what: &str, s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("{what}: not a number '{s}'"))
}

/// Compares a field: both empty, or both numbers within `tol` (absolute, or relative if `rel`).
fn close_field(what: &str, got: &str, want: &str, tol: f64, rel: bool) {
    if want.is_empty() || got.is_empty() {
        assert_eq!(got, want, "{what}: empty fields must stay empty");
        return;
    }
    let (g, w) = (num(what, got), num(what, want));
    let t = if rel { tol * w.abs() } else { tol };
    assert!((g - w).abs() <= t, "{what}: got {g}, want {w}, diff {:e} > {t:e}", (g - w).abs());
}

fn compare_results(drive: &str, got: &str, want: &str) {
    let (gh, g) = table(got);
    let (wh, w) = table(want);
    // Without a design axis only the 24 formats.md columns exist.
    assert_eq!(gh[..24], wh[..24], "{drive}: results columns");
    assert_eq!(g.len(), w.len(), "{drive}: results rows");
    for (i, (gr, wr)) in g.iter().zip(&w).enumerate() {
        for (c, name) in gh.iter().enumerate().take(24) {
            let what = format!("{drive} results row {} {name}", i + 1);
            let (gf, wf) = (gr[c].as_str(), wr[c].as_str());
            match name.as_str() {
                "status" if wf.starts_with("error: ") => assert!(gf.starts_with("error: "), "{what}: {gf} vs {wf}"),
                "cycle" | "time" | "status" | "prisms" | "excluded" | "incl_samples" | "incl_rejected" | "flagged" => {
                    assert_eq!(gf, wf, "{what}")
                }
                n if n.starts_with("tail_") || n.starts_with("head_") => close_field(&what, gf, wf, 1e-6, false),
                "pitch_deg" | "roll_deg" | "yaw_deg" => close_field(&what, gf, wf, 1e-7, false),
                n if n.starts_with("sd_") => close_field(&what, gf, wf, 0.01, true),
                "sigma0" => close_field(&what, gf, wf, 1e-4, true),
                other => panic!("unexpected column {other}"),
            }
        }
    }
}

fn compare_residuals(drive: &str, got: &str, want: &str) {
    let (gh, g) = table(got);
    let (wh, w) = table(want);
    assert_eq!(gh, wh, "{drive}: residual columns");
    assert_eq!(g.len(), w.len(), "{drive}: residual rows");
    for (i, (gr, wr)) in g.iter().zip(&w).enumerate() {
        let what = format!("{drive} residuals row {} ({} {})", i + 1, wr[0], wr[1]);
        assert_eq!(gr[..3], wr[..3], "{what}: cycle, observation, unit");
        assert_eq!(gr[6], wr[6], "{what}: flagged");
        let tol = if wr[2] == "deg" { 1e-7 } else { 1e-4 };
        close_field(&format!("{what} residual"), &gr[3], &wr[3], tol, false);
        close_field(&format!("{what} w"), &gr[4], &wr[4], 1e-4, false);
        close_field(&format!("{what} redundancy"), &gr[5], &wr[5], 1e-6, false);
    }
}

/// The prefix that must match exactly: `PATH:LINE:COLUMN:` or `cycle ID:`; summaries whole.
fn stderr_key(line: &str) -> String {
    if line.starts_with("cycle ") {
        return line[..line.find(':').map_or(line.len(), |i| i + 1)].to_string();
    }
    if line.contains(" rows read, ") {
        return line.to_string();
    }
    line.splitn(4, ':').take(3).collect::<Vec<_>>().join(":") + ":"
}

fn compare_stderr(drive: &str, got: &str, want: &str) {
    let g: Vec<String> = got.lines().map(stderr_key).collect();
    let w: Vec<String> = want.lines().map(stderr_key).collect();
    assert_eq!(g, w, "{drive}: stderr");
}

fn run_library(name: &str, chunk: usize) -> shieldpose::pipeline::Output {
    let d = drive(name);
    let mut p = Pipeline::from_project_json(&read(&d.join("project.json")), "ts.csv", "incl.csv").expect("project");
    let ts = std::fs::read(d.join("ts.csv")).expect("ts.csv");
    for c in ts.chunks(chunk) {
        p.push_total_station(c).expect("ts chunk");
    }
    p.end_total_station().expect("end ts");
    let incl = std::fs::read(d.join("incl.csv")).expect("incl.csv");
    for c in incl.chunks(chunk) {
        p.push_inclinometer(c).expect("incl chunk");
    }
    p.finish().expect("finish")
}

fn check(name: &str, results: &str, residuals: &str, stderr: &str) {
    let d = drive(name);
    compare_results(name, results, &read(&d.join("expected.csv")));
    compare_residuals(name, residuals, &read(&d.join("expected_residuals.csv")));
    compare_stderr(name, stderr, &read(&d.join("expected_stderr.txt")));
}

#[test]
fn drives_library_whole_files() {
    for name in DRIVES {
        let out = run_library(name, usize::MAX);
        check(name, &out.results_csv(), &out.residuals_csv(), &out.stderr_text());
    }
}

#[test]
fn drives_library_small_chunks_give_identical_output() {
    for (name, chunk) in [("paper_example", 4096), ("mixed_formats", 777), ("design_axis", 1 << 16)] {
        let whole = run_library(name, usize::MAX);
        let chunked = run_library(name, chunk);
        assert_eq!(whole.results_csv(), chunked.results_csv(), "{name}");
        assert_eq!(whole.residuals_csv(), chunked.residuals_csv(), "{name}");
        assert_eq!(whole.stderr_text(), chunked.stderr_text(), "{name}");
    }
}

#[test]
fn drives_exact_fields_written_byte_for_byte() {
    // The exact-match columns of expected.csv, as text (the written form must equal the file's).
    for name in DRIVES {
        let out = run_library(name, usize::MAX);
        let want = read(&drive(name).join("expected.csv"));
        let key = |t: &str| t.lines().map(|l| l.split(',').take(2).collect::<Vec<_>>().join(",")).collect::<Vec<_>>();
        assert_eq!(key(&out.results_csv()), key(&want), "{name}");
        let v: serde_json::Value = serde_json::from_str(&out.json()).expect("json export");
        assert_eq!(v["cycles"].as_array().map(Vec::len), Some(out.cycles.len()), "{name}");
        assert_eq!(v["summary"]["inclinometer"]["rows_read"], out.inclinometer.rows_read, "{name}");
    }
}

#[test]
fn drives_cli() {
    let exe = env!("CARGO_BIN_EXE_shieldpose");
    for name in DRIVES {
        let d = drive(name);
        let tmp = std::env::temp_dir().join(format!("shieldpose-drives-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&tmp).expect("temp dir");
        let (out, res, json, html) = (tmp.join("results.csv"), tmp.join("residuals.csv"), tmp.join("out.json"), tmp.join("report.html"));
        let o = Command::new(exe)
            .current_dir(&d)
            .args(["solve", "--project", "project.json", "--total-station", "ts.csv", "--inclinometer", "incl.csv", "--out"])
            .arg(&out)
            .arg("--residuals")
            .arg(&res)
            .arg("--json")
            .arg(&json)
            .arg("--report")
            .arg(&html)
            .output()
            .expect("run shieldpose");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{name}: exit {:?}\n{stderr}", o.status);
        check(name, &read(&out), &read(&res), &stderr);
        assert!(serde_json::from_str::<serde_json::Value>(&read(&json)).is_ok(), "{name}: json");
        assert!(read(&html).contains("<table>"), "{name}: report");
        let _ = std::fs::remove_dir_all(&tmp);
    }
}

#[test]
fn cli_errors_exit_non_zero() {
    let exe = env!("CARGO_BIN_EXE_shieldpose");
    let d = drive("paper_example");
    let run = |args: &[&str]| Command::new(exe).current_dir(&d).args(args).output().expect("run");
    let tmp = std::env::temp_dir().join(format!("shieldpose-cli-err-{}.csv", std::process::id()));
    let out = tmp.to_str().expect("utf-8 temp path");
    // Unreadable file.
    let o = run(&["solve", "--project", "project.json", "--total-station", "nope.csv", "--inclinometer", "incl.csv", "--out", out]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("nope.csv"));
    // Mixed time kinds: the numeric inclinometer log of mixed_formats with this ISO drive.
    let other = drive("mixed_formats").join("incl.csv");
    let o = run(&["solve", "--project", "project.json", "--total-station", "ts.csv", "--inclinometer", other.to_str().expect("path"), "--out", out]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("same kind"), "{}", String::from_utf8_lossy(&o.stderr));
    // Invalid project.
    let o = run(&["solve", "--project", "ts.csv", "--total-station", "ts.csv", "--inclinometer", "incl.csv", "--out", out]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("invalid project file"));
    let _ = std::fs::remove_file(&tmp);
}
