//! Helpers shared by the integration tests: locating `../shared/` and comparing numbers.
#![allow(dead_code)]

pub mod html;

use serde_json::Value;
use std::io::Write;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// The shared folder (`../shared` beside the repository), or `SHIELDPOSE_SHARED`. Panics loudly
/// when it is missing: these tests must not pass vacuously.
pub fn shared() -> PathBuf {
    let p = std::env::var_os("SHIELDPOSE_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared")));
    assert!(
        p.join("vectors").is_dir(),
        "shared folder not found at {} (set SHIELDPOSE_SHARED)",
        p.display()
    );
    p
}

/// The bytes of a shared drive's file (`../shared/drives/NAME/FILE`).
pub fn drive_file(name: &str, file: &str) -> Vec<u8> {
    let p = shared().join("drives").join(name).join(file);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// An in-memory writer that can be shared with a pipeline's stream outputs and read afterwards.
#[derive(Clone, Default)]
pub struct Buf(pub Arc<Mutex<Vec<u8>>>);

impl Write for Buf {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.0.lock().unwrap().extend_from_slice(b);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Buf {
    pub fn text(&self) -> String {
        String::from_utf8(self.0.lock().unwrap().clone()).unwrap()
    }
}

/// A CSV file read whole: its header and its rows, as text.
pub fn table(p: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let head = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (head, rows)
}

/// The index of the column `name` in a header (panics when it is missing).
pub fn col(head: &[String], name: &str) -> usize {
    head.iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

pub fn load(rel: &str) -> Value {
    let path = shared().join(rel);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

pub fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

pub fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got:e}, want {want:e}, diff {:e} > {tol:e}",
        (got - want).abs()
    );
}

pub fn close_rel(what: &str, got: f64, want: f64, tol: f64) {
    let t = tol * want.abs().max(f64::MIN_POSITIVE);
    assert!(
        (got - want).abs() <= t,
        "{what}: got {got:e}, want {want:e}, rel diff {:e} > {tol:e}",
        ((got - want) / want).abs()
    );
}

/// Compares a JSON matrix/vector element-wise with an absolute tolerance.
pub fn close_json(what: &str, got: &Value, want: &Value, tol: f64) {
    match (got, want) {
        (Value::Array(a), Value::Array(b)) => {
            assert_eq!(a.len(), b.len(), "{what}: length");
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                close_json(&format!("{what}[{i}]"), x, y, tol);
            }
        }
        _ => close(what, f(got), f(want), tol),
    }
}

/// Covariance comparison of the vectors' README: |D_ij - ref_ij| <= tol sqrt(ref_ii ref_jj).
pub fn close_cov(what: &str, got: &Value, want: &Value, tol: f64) {
    let n = want.as_array().unwrap().len();
    for i in 0..n {
        for j in 0..n {
            let scale = (f(&want[i][i]) * f(&want[j][j])).sqrt();
            close(
                &format!("{what}[{i}][{j}]"),
                f(&got[i][j]),
                f(&want[i][j]),
                tol * scale,
            );
        }
    }
}
