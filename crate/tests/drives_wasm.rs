//! The wasm `Pipeline` class on the paper_example, mixed_formats and design_axis drives (run under Node by
//! wasm-bindgen-test-runner: `cargo test --target wasm32-unknown-unknown --no-default-features
//! --test drives_wasm`): chunked input, the exact-match fields of the expected files, and
//! errors thrown as JS `Error`s.
// Both modules' exports (the reports and the axis of the cold one, `messageText` of the hot one):
// neither feature (or both).
#![cfg(all(
    target_arch = "wasm32",
    any(feature = "cold", not(feature = "hot")),
    any(feature = "hot", not(feature = "cold"))
))]

use shieldpose::wasm::Pipeline;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

macro_rules! drive {
    ($d:literal, $f:literal) => {
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../shared/drives/",
            $d,
            "/",
            $f
        ))
    };
}

fn message(e: impl Into<JsValue>) -> String {
    let v: JsValue = e.into();
    js_sys::Error::from(v).message().into()
}

fn run(project: &str, ts: &str, incl: &str, chunk: usize) -> Pipeline {
    run_with(
        Pipeline::new(project, "ts.csv", "incl.csv")
            .map_err(message)
            .expect("project"),
        ts,
        incl,
        chunk,
    )
}

fn run_with(mut p: Pipeline, ts: &str, incl: &str, chunk: usize) -> Pipeline {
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
    csv.lines()
        .map(|l| l.split(',').take(n).collect::<Vec<_>>().join(","))
        .collect()
}

#[wasm_bindgen_test]
fn paper_example_through_the_class() {
    let p = run(
        drive!("paper_example", "project.json"),
        drive!("paper_example", "ts.csv"),
        drive!("paper_example", "incl.csv"),
        65536,
    );
    assert_eq!(p.cycles_solved(), 60);
    assert_eq!(
        key(&p.results_csv().unwrap_or_default(), 7),
        key(drive!("paper_example", "expected.csv"), 7)
    );
    assert_eq!(
        p.stderr_text().unwrap_or_default(),
        drive!("paper_example", "expected_stderr.txt")
    );
    assert_eq!(
        key(&p.residuals_csv().unwrap_or_default(), 3),
        key(drive!("paper_example", "expected_residuals.csv"), 3)
    );
    assert!(p.json().unwrap_or_default().contains("\"cycles\""));
}

#[wasm_bindgen_test]
fn mixed_formats_through_the_class() {
    let p = run(
        drive!("mixed_formats", "project.json"),
        drive!("mixed_formats", "ts.csv"),
        drive!("mixed_formats", "incl.csv"),
        1000,
    );
    assert_eq!(
        key(&p.results_csv().unwrap_or_default(), 7),
        key(drive!("mixed_formats", "expected.csv"), 7)
    );
    assert_eq!(
        p.stderr_text().unwrap_or_default(),
        drive!("mixed_formats", "expected_stderr.txt")
    );
}

#[wasm_bindgen_test]
fn errors_are_js_errors() {
    let e = Pipeline::new("{\"calibration\": 1}", "a", "b")
        .err()
        .map(message)
        .unwrap_or_default();
    assert!(e.starts_with("invalid project file"), "{e}");
    let mut p = Pipeline::new(
        drive!("paper_example", "project.json"),
        "ts.csv",
        "incl.csv",
    )
    .map_err(message)
    .expect("project");
    assert!(p.results_csv().is_err(), "not finished");
    p.push_total_station(drive!("paper_example", "ts.csv").as_bytes())
        .map_err(message)
        .expect("ts");
    p.end_total_station().map_err(message).expect("end");
    let e = p
        .push_inclinometer(drive!("mixed_formats", "incl.csv").as_bytes())
        .err()
        .map(message)
        .unwrap_or_default();
    assert!(e.contains("same kind"), "{e}");
}

#[wasm_bindgen_test]
fn design_axis_through_the_class() {
    let mut p = Pipeline::new(drive!("design_axis", "project.json"), "ts.csv", "incl.csv")
        .map_err(message)
        .expect("project");
    p.set_design_axis(
        "axis.xml",
        drive!("design_axis", "axis.xml").as_bytes(),
        None,
    )
    .map_err(message)
    .expect("axis");
    let p = run_with(
        p,
        drive!("design_axis", "ts.csv"),
        drive!("design_axis", "incl.csv"),
        65536,
    );
    let got = p.results_csv().unwrap_or_default();
    let want = drive!("design_axis", "expected.csv");
    assert_eq!(
        got.lines().next(),
        want.lines().next(),
        "header with the design-axis columns"
    );
    assert_eq!(key(&got, 7), key(want, 7));
    let field = |l: &str, i: usize| l.split(',').nth(i).unwrap_or_default().to_string();
    for (g, w) in got.lines().zip(want.lines()).skip(1) {
        // 24 chainage_tail_m, 25 hdev_tail_mm, 26 vdev_tail_mm, 27 chainage_head_m, 28, 29, 30 alarm.
        assert_eq!(field(g, 30), field(w, 30), "alarm: {g}");
        for (i, tol) in [
            (24, 1e-6),
            (25, 1e-3),
            (26, 1e-3),
            (27, 1e-6),
            (28, 1e-3),
            (29, 1e-3),
        ] {
            let (a, b): (f64, f64) = (
                field(g, i).parse().unwrap_or(f64::NAN),
                field(w, i).parse().unwrap_or(f64::NAN),
            );
            assert!((a - b).abs() <= tol, "column {i}: {a} vs {b}");
        }
    }
    assert!(p.json().unwrap_or_default().contains("\"hdev_mm\""));
}

#[wasm_bindgen_test]
fn bad_design_axis_is_a_located_js_error() {
    let mut p = Pipeline::new(drive!("design_axis", "project.json"), "ts.csv", "incl.csv")
        .map_err(message)
        .expect("project");
    let bad = "chainage,x,y,z\n0,0,0,0\n1,1,x,0\n";
    let e = p
        .set_design_axis("axis.csv", bad.as_bytes(), None)
        .err()
        .map(message)
        .unwrap_or_default();
    assert!(e.starts_with("axis.csv:3: "), "{e}");
    let e = p
        .set_design_axis(
            "axis.xml",
            drive!("design_axis", "axis.xml").as_bytes(),
            Some("NOPE".into()),
        )
        .err()
        .map(message)
        .unwrap_or_default();
    assert!(e.starts_with("axis.xml:") && e.contains("NOPE"), "{e}");
}

fn prop(e: &JsValue, k: &str) -> JsValue {
    js_sys::Reflect::get(e, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED)
}

/// `messageText(code, params, lang)` of a thrown error's typed message.
fn text_of(e: &JsValue, lang: &str) -> String {
    let code = prop(e, "code").as_string().unwrap_or_default();
    shieldpose::wasm::message_text(&code, prop(e, "params"), lang).unwrap_or_default()
}

/// The paper example's pipeline with its total-station log read and ended.
fn paper_after_total_station() -> Pipeline {
    let mut p = Pipeline::new(
        drive!("paper_example", "project.json"),
        "ts.csv",
        "incl.csv",
    )
    .map_err(message)
    .expect("project");
    p.push_total_station(drive!("paper_example", "ts.csv").as_bytes())
        .map_err(message)
        .expect("ts");
    p.end_total_station().map_err(message).expect("end");
    p
}

#[wasm_bindgen_test]
fn run_errors_carry_their_code_and_params() {
    // Logs of two time kinds: the run stops with `run.mixed-time-kinds`.
    let mut p = paper_after_total_station();
    let e: JsValue = p
        .push_inclinometer(drive!("mixed_formats", "incl.csv").as_bytes())
        .err()
        .map(JsValue::from)
        .unwrap_or(JsValue::UNDEFINED);
    assert_eq!(
        prop(&e, "code").as_string().as_deref(),
        Some("run.mixed-time-kinds")
    );
    let params = prop(&e, "params");
    assert_eq!(
        prop(&params, "ts_file").as_string().as_deref(),
        Some("ts.csv")
    );
    assert_eq!(
        prop(&params, "incl_file").as_string().as_deref(),
        Some("incl.csv")
    );
    // the English message is the catalogue's English of the code and params
    assert_eq!(text_of(&e, "en"), message(e.clone()));
    let zh = text_of(&e, "zh");
    assert!(zh.ends_with("两个日志必须使用同一种时间"), "{zh}");

    // An empty inclinometer log: no header line, the file named.
    let mut p = paper_after_total_station();
    let e: JsValue = p
        .push_inclinometer(b"")
        .and_then(|_| p.finish())
        .err()
        .map(JsValue::from)
        .unwrap_or(JsValue::UNDEFINED);
    assert_eq!(
        prop(&e, "code").as_string().as_deref(),
        Some("run.no-header")
    );
    assert_eq!(prop(&e, "file").as_string().as_deref(), Some("incl.csv"));
    assert_eq!(text_of(&e, "zh"), "incl.csv：没有表头行");
}

#[wasm_bindgen_test]
fn design_axis_errors_carry_the_location_and_the_reason() {
    let mut p = Pipeline::new(drive!("design_axis", "project.json"), "ts.csv", "incl.csv")
        .map_err(message)
        .expect("project");
    let bad = "chainage,x,y,z\n0,0,0,0\n1,1,x,0\n";
    let e: JsValue = p
        .set_design_axis("axis.csv", bad.as_bytes(), None)
        .err()
        .map(JsValue::from)
        .unwrap_or(JsValue::UNDEFINED);
    assert_eq!(
        prop(&e, "code").as_string().as_deref(),
        Some("axis.error-at")
    );
    assert_eq!(prop(&e, "file").as_string().as_deref(), Some("axis.csv"));
    assert_eq!(prop(&e, "line").as_f64(), Some(3.0));
    let reason = prop(&prop(&e, "params"), "reason");
    assert_eq!(
        prop(&reason, "code").as_string().as_deref(),
        Some("axis-table.bad-number")
    );
    assert_eq!(text_of(&e, "zh"), "axis.csv:3：字段 'y'：无效的数值 'x'");
}

/// A run of `d` (with its axis when `axis`), set up by `setup`, drained after every chunk by
/// `take`; `chunk` bytes at a time.
fn run_taking(
    d: (&str, &str, &str, Option<&str>),
    chunk: usize,
    setup: impl Fn(&mut Pipeline),
    mut take: impl FnMut(&Pipeline),
) -> Pipeline {
    let (project, ts, incl, axis) = d;
    let mut p = Pipeline::new(project, "ts.csv", "incl.csv")
        .map_err(message)
        .expect("project");
    if let Some(a) = axis {
        p.set_design_axis("axis.xml", a.as_bytes(), None)
            .map_err(message)
            .expect("axis");
    }
    setup(&mut p);
    for c in ts.as_bytes().chunks(chunk) {
        p.push_total_station(c).map_err(message).expect("ts");
    }
    p.end_total_station().map_err(message).expect("end ts");
    take(&p);
    for c in incl.as_bytes().chunks(chunk) {
        p.push_inclinometer(c).map_err(message).expect("incl");
        take(&p);
    }
    p.finish().map_err(message).expect("finish");
    take(&p);
    p
}

/// The CSVs on request (`setCsvOnly`, drained with `takeResultsCsvBytes` /
/// `takeResidualsCsvBytes` after every chunk: what the app's Export tab does) are the files of a
/// run with every output on (`resultsCsv()`, the CLI's bytes: tests/wasm_native_pipeline.test.mjs),
/// byte for byte, whatever the chunking; the app's run (`setOutputs(false, false, false)`)
/// writes no CSV text but has the same typed results and messages.
#[wasm_bindgen_test]
fn the_csvs_on_request_are_the_full_runs_files() {
    for d in [
        (
            drive!("paper_example", "project.json"),
            drive!("paper_example", "ts.csv"),
            drive!("paper_example", "incl.csv"),
            None,
        ),
        (
            drive!("mixed_formats", "project.json"),
            drive!("mixed_formats", "ts.csv"),
            drive!("mixed_formats", "incl.csv"),
            None,
        ),
        (
            drive!("design_axis", "project.json"),
            drive!("design_axis", "ts.csv"),
            drive!("design_axis", "incl.csv"),
            Some(drive!("design_axis", "axis.xml")),
        ),
    ] {
        let full = run_taking(d, 65536, |_| {}, |_| {});
        let (want_r, want_s) = (
            full.results_csv().map_err(message).expect("output"),
            full.residuals_csv().map_err(message).expect("output"),
        );
        assert!(want_r.lines().count() > 50 && want_s.lines().count() > 50);
        for chunk in [997, 65536] {
            let (mut r, mut s) = (Vec::new(), Vec::new());
            let p = run_taking(
                d,
                chunk,
                |p| p.set_csv_only().map_err(message).expect("csv only"),
                |p| {
                    r.extend(p.take_results_csv_bytes());
                    s.extend(p.take_residuals_csv_bytes());
                },
            );
            assert_eq!(
                String::from_utf8(r).expect("utf-8"),
                want_r,
                "results, chunk {chunk}"
            );
            assert_eq!(
                String::from_utf8(s).expect("utf-8"),
                want_s,
                "residuals, chunk {chunk}"
            );
            assert_eq!(
                p.stderr_text().map_err(message).expect("output"),
                full.stderr_text().map_err(message).expect("output")
            );
            assert!(p.json().is_err(), "no JSON export in a CSV-only run");
        }
        let app = run_taking(
            d,
            4099,
            |p| {
                p.set_outputs(false, false, Some(false))
                    .map_err(message)
                    .expect("output")
            },
            |_| {},
        );
        assert!(app
            .results_csv_bytes()
            .map_err(message)
            .expect("output")
            .is_empty());
        assert!(app
            .residuals_csv_bytes()
            .map_err(message)
            .expect("output")
            .is_empty());
        assert_eq!(app.cycles_solved(), full.cycles_solved());
        assert_eq!(
            app.stderr_text().map_err(message).expect("output"),
            full.stderr_text().map_err(message).expect("output")
        );
    }
}
