//! The wasm `Pipeline` class on the paper_example and mixed_formats drives (run under Node by
//! wasm-bindgen-test-runner: `cargo test --target wasm32-unknown-unknown --no-default-features
//! --test drives_wasm`): chunked input, the exact-match fields of the expected files, and
//! errors thrown as JS `Error`s.
#![cfg(target_arch = "wasm32")]

use shieldpose::wasm::Pipeline;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

macro_rules! drive {
    ($d:literal, $f:literal) => {
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/drives/", $d, "/", $f))
    };
}

fn message(e: wasm_bindgen::JsError) -> String {
    let v: JsValue = e.into();
    js_sys::Error::from(v).message().into()
}

fn run(project: &str, ts: &str, incl: &str, chunk: usize) -> Pipeline {
    let mut p = Pipeline::new(project, "ts.csv", "incl.csv").map_err(message).expect("project");
    for c in ts.as_bytes().chunks(chunk) {
        p.push_total_station(c).map_err(message).expect("ts");
    }
    p.end_total_station().map_err(message).expect("end ts");
    let mut last = 0;
    for c in incl.as_bytes().chunks(chunk) {
        p.push_inclinometer(c).map_err(message).expect("incl");
        assert!(p.cycles_solved() >= last);
        last = p.cycles_solved();
    }
    p.finish().map_err(message).expect("finish");
    p
}

fn key(csv: &str, n: usize) -> Vec<String> {
    csv.lines().map(|l| l.split(',').take(n).collect::<Vec<_>>().join(",")).collect()
}

#[wasm_bindgen_test]
fn paper_example_through_the_class() {
    let p = run(drive!("paper_example", "project.json"), drive!("paper_example", "ts.csv"), drive!("paper_example", "incl.csv"), 65536);
    assert_eq!(p.cycles_solved(), 60);
    assert_eq!(key(&p.results_csv().unwrap_or_default(), 7), key(drive!("paper_example", "expected.csv"), 7));
    assert_eq!(p.stderr_text().unwrap_or_default(), drive!("paper_example", "expected_stderr.txt"));
    assert_eq!(key(&p.residuals_csv().unwrap_or_default(), 3), key(drive!("paper_example", "expected_residuals.csv"), 3));
    assert!(p.json().unwrap_or_default().contains("\"cycles\""));
}

#[wasm_bindgen_test]
fn mixed_formats_through_the_class() {
    let p = run(drive!("mixed_formats", "project.json"), drive!("mixed_formats", "ts.csv"), drive!("mixed_formats", "incl.csv"), 1000);
    assert_eq!(key(&p.results_csv().unwrap_or_default(), 7), key(drive!("mixed_formats", "expected.csv"), 7));
    assert_eq!(p.stderr_text().unwrap_or_default(), drive!("mixed_formats", "expected_stderr.txt"));
}

#[wasm_bindgen_test]
fn errors_are_js_errors() {
    let e = Pipeline::new("{\"calibration\": 1}", "a", "b").err().map(message).unwrap_or_default();
    assert!(e.starts_with("invalid project file"), "{e}");
    let mut p = Pipeline::new(drive!("paper_example", "project.json"), "ts.csv", "incl.csv").map_err(message).expect("project");
    assert!(p.results_csv().is_err(), "not finished");
    p.push_total_station(drive!("paper_example", "ts.csv").as_bytes()).map_err(message).expect("ts");
    p.end_total_station().map_err(message).expect("end");
    let e = p.push_inclinometer(drive!("mixed_formats", "incl.csv").as_bytes()).err().map(message).unwrap_or_default();
    assert!(e.contains("same kind"), "{e}");
}
