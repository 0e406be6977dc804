//! The web app's two wasm modules (crate features `hot` / `cold`, docs/performance.md "the lazy
//! module"), run under Node by wasm-bindgen-test-runner for each build: `make test-wasm` runs this
//! file with `--features hot`, with `--features cold` and with neither (both modules' exports).
//! The hot `Pipeline` takes the design axis as the bytes the cold `designAxisGeometry` makes
//! (`design_axis::encoding`); the design_axis drive's deviations then match its expected.csv,
//! and through both modules the outputs are byte-identical to the one-module path.
#![cfg(target_arch = "wasm32")]

use shieldpose::wasm::Pipeline;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

macro_rules! drive {
    ($f:literal) => {
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../shared/drives/design_axis/",
            $f
        ))
    };
}

fn message(e: impl Into<JsValue>) -> String {
    let v: JsValue = e.into();
    js_sys::Error::from(v).message().into()
}

fn new_pipeline() -> Pipeline {
    Pipeline::new(drive!("project.json"), "ts.csv", "incl.csv")
        .map_err(message)
        .expect("project")
}

fn run(mut p: Pipeline) -> Pipeline {
    for c in drive!("ts.csv").as_bytes().chunks(1 << 16) {
        p.push_total_station(c).map_err(message).expect("ts");
    }
    p.end_total_station().map_err(message).expect("end ts");
    for c in drive!("incl.csv").as_bytes().chunks(1 << 16) {
        p.push_inclinometer(c).map_err(message).expect("incl");
    }
    p.finish().map_err(message).expect("finish");
    p
}

/// The design-axis columns compared with expected.csv (the drive author's computation).
const DEVIATIONS: [&str; 6] = [
    "chainage_tail_m",
    "hdev_tail_mm",
    "vdev_tail_mm",
    "hdev_head_mm",
    "vdev_head_mm",
    "alarm",
];

/// Each of [`DEVIATIONS`] as `values(name)` gives it (one value per cycle) against expected.csv's.
fn compare_deviations(values: impl Fn(&str) -> Vec<f64>) {
    let want = drive!("expected.csv");
    let head: Vec<&str> = want.lines().next().unwrap_or_default().split(',').collect();
    let mut n = 0;
    for name in DEVIATIONS {
        let k = head.iter().position(|h| *h == name).expect(name);
        let got = values(name);
        assert_eq!(got.len(), want.lines().count() - 1, "{name}");
        for (a, w) in got.iter().zip(want.lines().skip(1)) {
            let w = w.split(',').nth(k).unwrap_or_default();
            let b: f64 = w.parse().unwrap_or(f64::NAN);
            assert!(
                (a - b).abs() <= 1e-6 * b.abs().max(1.0),
                "{name}: {a} vs {w}"
            );
            n += 1;
        }
    }
    assert!(n > 100);
}

/// The deviations of a results CSV against expected.csv.
#[allow(dead_code)]
fn check_deviations(got: &str) {
    let want = drive!("expected.csv");
    assert_eq!(got.lines().next(), want.lines().next(), "header");
    assert_eq!(got.lines().count(), want.lines().count());
    let head: Vec<&str> = got.lines().next().unwrap_or_default().split(',').collect();
    compare_deviations(|name| {
        let k = head.iter().position(|h| *h == name).expect(name);
        got.lines()
            .skip(1)
            .map(|l| l.split(',').nth(k).unwrap_or_default())
            .map(|v| v.parse().unwrap_or(f64::NAN))
            .collect()
    });
}

/// The deviations of the typed results (`table()`: a `Float64Array` per number column in
/// `numbers`) against expected.csv, as [`check_deviations`] checks a results CSV's.
#[cfg(any(feature = "hot", not(feature = "cold")))]
fn check_table_deviations(table: &JsValue) {
    let get = |o: &JsValue, k: &str| js_sys::Reflect::get(o, &JsValue::from_str(k)).expect(k);
    let want = drive!("expected.csv");
    let cycles = js_sys::Array::from(&get(table, "cycle"));
    assert_eq!(cycles.length() as usize, want.lines().count() - 1, "cycles");
    for (i, w) in want.lines().skip(1).enumerate() {
        assert_eq!(
            cycles.get(i as u32).as_string().as_deref(),
            w.split(',').next()
        );
    }
    let numbers = get(table, "numbers");
    compare_deviations(|name| js_sys::Float64Array::from(get(&numbers, name)).to_vec());
}

/// The hot module alone: the axis bytes made by the core's reader and encoder (linked into
/// this test natively as Rust, as the cold module's `designAxisGeometry` makes them).
#[cfg(any(feature = "hot", not(feature = "cold")))]
#[wasm_bindgen_test]
fn the_hot_pipeline_takes_the_axis_as_bytes() {
    use shieldpose::design_axis::{encoding, DesignAxis};
    let axis = DesignAxis::parse(drive!("axis.xml").as_bytes(), "axis.xml", None).expect("axis");
    let mut p = new_pipeline();
    p.set_design_axis_geometry("axis.xml", &encoding::encode(&axis))
        .map_err(message)
        .expect("geometry");
    let p = run(p);
    // the typed results (the hot module writes no CSV text), with the axis columns
    check_table_deviations(&p.table().map_err(message).expect("table").into());
    // the hot module alone writes no CSV or JSON text and keeps no report: asking throws
    #[cfg(all(feature = "hot", not(feature = "cold")))]
    for (json, report, csv) in [
        (false, false, true),
        (true, false, false),
        (false, true, false),
    ] {
        let e = new_pipeline()
            .set_outputs(json, report, Some(csv))
            .map_err(message)
            .expect_err("text in the hot module");
        assert!(e.contains("writes no CSV or JSON text"), "{e}");
    }
    // bytes that are not an axis: a JS Error naming the encoding
    let e = new_pipeline()
        .set_design_axis_geometry("axis.xml", b"<LandXML/>")
        .map_err(message)
        .expect_err("not an axis");
    assert!(e.contains("encoded design axis"), "{e}");
}

/// The drive's axis file as the cold module's `designAxisGeometry` encodes it.
#[cfg(any(feature = "cold", not(feature = "hot")))]
fn drive_geometry() -> Vec<u8> {
    shieldpose::wasm::design_axis_geometry(
        drive!("project.json"),
        "axis.xml",
        drive!("axis.xml").as_bytes(),
        None,
    )
    .map_err(message)
    .expect("geometry")
}

/// The cold module alone: its reader's bytes decode to the file's axis; a broken file is a
/// located error; its `Pipeline` makes the report with the axis.
#[cfg(any(feature = "cold", not(feature = "hot")))]
#[wasm_bindgen_test]
fn the_cold_reader_and_report() {
    use shieldpose::design_axis::{encoding, DesignAxis};
    let g = drive_geometry();
    let axis = DesignAxis::parse(drive!("axis.xml").as_bytes(), "axis.xml", None).expect("axis");
    assert_eq!(encoding::decode(&g), Ok(axis));
    let e = shieldpose::wasm::design_axis_geometry(
        drive!("project.json"),
        "broken.xml",
        b"<?xml version=\"1.0\"?>\n<LandXML>\n</LandXML>\n",
        None,
    )
    .map_err(message)
    .expect_err("broken");
    assert!(e.starts_with("broken.xml:"), "{e}");
    let mut p = new_pipeline();
    p.set_design_axis("axis.xml", drive!("axis.xml").as_bytes(), None)
        .map_err(message)
        .expect("axis");
    let p = run(p);
    check_deviations(&p.results_csv().unwrap_or_default());
    let html = p.report_html(None).map_err(message).expect("report");
    assert!(html.starts_with("<!DOCTYPE html>") && html.contains("axis.xml"));
}

/// `designAxisRead`, the app's one read of a chosen axis file: its bytes are
/// `designAxisGeometry`'s and its info says what the file holds (the drive's LandXML alignment,
/// the stations of the file read independently here from its text).
#[cfg(any(feature = "cold", not(feature = "hot")))]
#[wasm_bindgen_test]
fn one_read_gives_the_info_and_the_geometry() {
    let r = shieldpose::wasm::design_axis_read(
        drive!("project.json"),
        "axis.xml",
        drive!("axis.xml").as_bytes(),
        None,
    )
    .map_err(message)
    .expect("read");
    let get = |k: &str| js_sys::Reflect::get(&r, &JsValue::from_str(k)).expect(k);
    let geometry = js_sys::Uint8Array::from(get("geometry")).to_vec();
    let g = drive_geometry();
    assert_eq!(geometry, g);
    let info = get("info");
    let field = |k: &str| js_sys::Reflect::get(&info, &JsValue::from_str(k)).expect(k);
    assert_eq!(field("source").as_string().as_deref(), Some("landxml"));
    // the file's own alignment name and its staStart / length, from its text
    let xml = drive!("axis.xml");
    let attr = |name: &str| {
        let at = xml.find("<Alignment ").expect("alignment");
        let tag = &xml[at..at + xml[at..].find('>').expect("tag end")];
        let v = tag.find(&format!(" {name}=\"")).expect(name) + name.len() + 3;
        tag[v..v + tag[v..].find('"').expect("quote")].to_string()
    };
    assert_eq!(field("name").as_string(), Some(attr("name")));
    let start: f64 = attr("staStart").parse().expect("staStart");
    let length: f64 = attr("length").parse().expect("length");
    assert_eq!(field("start_chainage_m").as_f64(), Some(start));
    assert!((field("end_chainage_m").as_f64().expect("end") - (start + length)).abs() < 1e-9);
    // a broken file: the same located error as the run's reader
    let e = shieldpose::wasm::design_axis_read(
        drive!("project.json"),
        "broken.xml",
        b"<LandXML>",
        None,
    )
    .map_err(message)
    .expect_err("broken");
    assert!(e.starts_with("broken.xml:"), "{e}");
}

/// Both modules' exports (the Node build): the cold reader's bytes in the hot `Pipeline` give
/// byte-identical outputs to the one-module path (`setDesignAxis` on the file).
#[cfg(not(any(feature = "hot", feature = "cold")))]
#[wasm_bindgen_test]
fn through_both_modules_the_outputs_are_byte_identical() {
    let g = drive_geometry();
    let mut a = new_pipeline();
    a.set_design_axis_geometry("axis.xml", &g)
        .map_err(message)
        .expect("geometry");
    let mut b = new_pipeline();
    b.set_design_axis("axis.xml", drive!("axis.xml").as_bytes(), None)
        .map_err(message)
        .expect("axis");
    let (a, b) = (run(a), run(b));
    let out = |p: &Pipeline| {
        (
            p.results_csv().unwrap_or_default(),
            p.residuals_csv().unwrap_or_default(),
            p.stderr_text().unwrap_or_default(),
            p.json().unwrap_or_default(),
            p.report_html(None).unwrap_or_default(),
        )
    };
    let (oa, ob) = (out(&a), out(&b));
    assert!(!oa.0.is_empty() && !oa.4.is_empty());
    assert_eq!(oa, ob);
}
