//! The cargo-fuzz harnesses (`fuzz/src/harness.rs`) on stable: every file in
//! `fuzz/regressions/<target>/` (crash inputs the fuzzers found, once fixed, plus a few seeds)
//! goes through the same harness function as in the fuzz target and must not panic.

#[allow(dead_code)]
#[path = "../../fuzz/src/harness.rs"]
mod harness;

use std::path::PathBuf;

fn run_all(target: &str, f: fn(&[u8])) {
    let dir =
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../fuzz/regressions")).join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(
        !files.is_empty(),
        "no regression inputs in {}",
        dir.display()
    );
    for p in files {
        let data = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let r = std::panic::catch_unwind(|| f(&data));
        assert!(r.is_ok(), "{target}: {} panicked", p.display());
    }
}

#[test]
fn total_station_log() {
    run_all("total_station_log", harness::total_station_log);
}

#[test]
fn inclinometer_log() {
    run_all("inclinometer_log", harness::inclinometer_log);
}

#[test]
fn project_json() {
    run_all("project_json", harness::project_json);
}

#[test]
fn design_axis() {
    run_all("design_axis", harness::design_axis);
}
