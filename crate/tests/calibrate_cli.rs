//! `shieldpose calibrate` as a command (formats.md 1.1 "Calibration check"): a simulated drive
//! with a wrong installation, its JSON on stdout or in a file, `--write` (never over the
//! project) and `--report`.

use std::path::Path;
use std::process::Command;

fn exe() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shieldpose"))
}

fn simulate(dir: &Path, extra: &[&str]) {
    let out = exe()
        .args(["simulate", "--out"])
        .arg(dir)
        .args([
            "--cycles",
            "150",
            "--seed",
            "5",
            "--prisms",
            "5",
            "--rate-hz",
            "2",
        ])
        .args(["--attitude-wander", "12"])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn calibrate(dir: &Path, extra: &[&str]) -> std::process::Output {
    exe()
        .arg("calibrate")
        .arg("--project")
        .arg(dir.join("project.json"))
        .arg("--total-station")
        .arg(dir.join("ts.csv"))
        .arg("--inclinometer")
        .arg(dir.join("incl.csv"))
        .args(extra)
        .output()
        .unwrap()
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("shieldpose-calcli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn finds_the_wrong_offsets_and_writes_a_corrected_project() {
    let dir = tmp("wrong");
    simulate(
        &dir,
        &["--true-omega-p-deg", "0.15", "--true-omega-s-deg", "0.05"],
    );
    // JSON on stdout without --json.
    let out = calibrate(&dir, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "cycles_used",
        "cycles_rejected",
        "sigma0",
        "alpha",
        "parameters",
        "correlation",
        "consistent",
        "effect_mm",
        "warnings",
    ] {
        assert!(j.get(k).is_some(), "{k} missing");
    }
    assert_eq!(j["alpha"], 0.001);
    assert_eq!(j["consistent"], false);
    let p = &j["parameters"];
    for (k, truth) in [("omega_p_deg", 0.15), ("omega_s_deg", 0.05)] {
        let (e, sd) = (
            p[k]["estimate"].as_f64().unwrap(),
            p[k]["sd"].as_f64().unwrap(),
        );
        assert!((e - truth).abs() < 3.0 * sd, "{k}: {e} ± {sd}");
        assert_eq!(p[k]["consistent"], false);
        assert_eq!(p[k]["weak"], false);
    }
    // 150 cycles leave theta weak (sd > 0.05°): weak, a warning, and --write keeps 0.1.
    assert_eq!(p["theta_deg"]["weak"], true, "{}", p["theta_deg"]);
    assert!(j["warnings"][0]
        .as_str()
        .unwrap()
        .starts_with("theta_deg is weakly determined"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("warning: theta_deg is weakly determined"),
        "{stderr}"
    );

    // --write beside --json and --report.
    let (json, new, report) = (
        dir.join("check.json"),
        dir.join("new.json"),
        dir.join("r.html"),
    );
    let out = calibrate(
        &dir,
        &[
            "--json",
            json.to_str().unwrap(),
            "--write",
            new.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    let j: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let w: serde_json::Value = serde_json::from_slice(&std::fs::read(&new).unwrap()).unwrap();
    let cal = &w["calibration"];
    assert_eq!(cal["theta_deg"], 0.1);
    assert_eq!(cal["omega_p_deg"], j["written"]["omega_p_deg"]);
    assert_eq!(cal["omega_s_deg"], j["written"]["omega_s_deg"]);
    assert!((cal["omega_p_deg"].as_f64().unwrap() - 0.15).abs() < 0.01);
    // Every other key as in the project.
    let orig: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("project.json")).unwrap()).unwrap();
    assert_eq!(w["calibration"]["prisms"], orig["calibration"]["prisms"]);
    assert_eq!(w["outliers"], orig["outliers"]);
    let html = std::fs::read_to_string(&report).unwrap();
    assert!(html.contains("<svg") && html.contains("omega_p_deg"));

    // The written project passes the check (its offsets are the drive's).
    let again = exe()
        .arg("calibrate")
        .arg("--project")
        .arg(&new)
        .arg("--total-station")
        .arg(dir.join("ts.csv"))
        .arg("--inclinometer")
        .arg(dir.join("incl.csv"))
        .output()
        .unwrap();
    let j2: serde_json::Value = serde_json::from_slice(&again.stdout).unwrap();
    for k in ["omega_p_deg", "omega_s_deg"] {
        assert!(
            j2["parameters"][k]["w"].as_f64().unwrap().abs() < 1.0,
            "{}",
            j2["parameters"]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn never_writes_over_the_project() {
    let dir = tmp("same");
    simulate(&dir, &[]);
    let project = dir.join("project.json");
    let before = std::fs::read(&project).unwrap();
    // The same file by another spelling.
    let other = dir.join(".").join("project.json");
    let out = calibrate(&dir, &["--write", other.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert!(String::from_utf8_lossy(&out.stderr).contains("project.json"));
    assert_eq!(std::fs::read(&project).unwrap(), before);
    // A correct project: exit 0, consistent (at alpha 0.001 a rejection is a 0.3 % event).
    let out = calibrate(&dir, &[]);
    assert!(out.status.success());
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["parameters"]["omega_p_deg"]["consistent"], true);
    assert_eq!(j["parameters"]["omega_s_deg"]["consistent"], true);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_prisms_give_no_eligible_cycle() {
    let dir = tmp("two");
    let out = exe()
        .args(["simulate", "--out"])
        .arg(&dir)
        .args(["--cycles", "20", "--prisms", "2"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let out = calibrate(&dir, &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("0 eligible cycle(s)") && err.contains("ts.csv: 40 rows read"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Feeds the logs to the chunked check (the app's path) in `chunk`-byte pieces.
fn log_check(
    dir: &Path,
    chunk: usize,
    drift_window: Option<usize>,
) -> Result<shieldpose::calibrate::LogCheckResult, shieldpose::calibrate::LogCheckError> {
    let (ts_path, incl_path) = (dir.join("ts.csv"), dir.join("incl.csv"));
    let project = std::fs::read_to_string(dir.join("project.json")).unwrap();
    let mut c = shieldpose::calibrate::LogCheck::from_project_json(
        &project,
        ts_path.to_str().unwrap(),
        incl_path.to_str().unwrap(),
    )
    .unwrap();
    for part in std::fs::read(&ts_path).unwrap().chunks(chunk) {
        c.push_total_station(part).unwrap();
    }
    c.end_total_station().unwrap();
    for part in std::fs::read(&incl_path).unwrap().chunks(chunk) {
        c.push_inclinometer(part).unwrap();
    }
    c.finish(drift_window)
}

#[test]
fn the_chunked_check_of_the_app_equals_the_cli() {
    let dir = tmp("chunked");
    simulate(
        &dir,
        &[
            "--true-theta-deg",
            "0.35",
            "--true-omega-p-deg",
            "0.15",
            "--true-omega-s-deg",
            "0.05",
        ],
    );
    let out = calibrate(&dir, &["--drift-window", "50"]);
    assert!(out.status.success());
    let cli: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = log_check(&dir, 997, Some(50)).unwrap();
    // The same numbers (JSON prints each f64 so that it reads back exactly).
    assert_eq!(serde_json::to_value(&r.check).unwrap(), cli);
    assert_eq!(cli["consistent"], false);
    assert_eq!(cli["drift"]["window_cycles"], 50);
    // The same stderr text but for the warning lines the CLI adds.
    let stderr = String::from_utf8_lossy(&out.stderr);
    let kept: String = stderr
        .lines()
        .filter(|l| !l.contains(": warning: "))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(r.stderr, kept);
    assert!(r.stderr.contains("ts.csv: 750 rows read"), "{}", r.stderr);
    // The windows' times in seconds: the simulator's cycles are 30 s apart.
    for w in cli["drift"]["windows"].as_array().unwrap() {
        let id = |k: &str| w[k].as_str().unwrap().parse::<f64>().unwrap();
        let dt = w["last_t_s"].as_f64().unwrap() - w["first_t_s"].as_f64().unwrap();
        let want = 30.0 * (id("last_cycle") - id("first_cycle"));
        assert!((dt - want).abs() < 30.0, "{w}");
    }
    // The default drift window is the CLI's.
    let d = log_check(&dir, 1 << 20, None).unwrap();
    assert_eq!(d.check.drift.window_cycles, 100);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_chunked_check_says_why_it_did_not_run() {
    let dir = tmp("chunked-two");
    let out = exe()
        .args(["simulate", "--out"])
        .arg(&dir)
        .args(["--cycles", "20", "--prisms", "2"])
        .output()
        .unwrap();
    assert!(out.status.success());
    match log_check(&dir, 4096, None) {
        Err(shieldpose::calibrate::LogCheckError::Calibrate(
            shieldpose::calibrate::CalibrateError::TooFewCycles { found: 0, needed },
        )) => assert!(needed >= 3),
        other => panic!("{other:?}"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}
