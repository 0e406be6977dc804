//! The wasm bindings on mapped logs (run under Node by wasm-bindgen-test-runner): `inspectLog`
//! gives the core's inspection as a plain JS object, and the JS `Pipeline` reads a log through
//! the project's `import` mapping exactly as the native pipeline does.
// The cold module's exports (`--features cold`, or neither feature).
#![cfg(all(target_arch = "wasm32", any(feature = "cold", not(feature = "hot"))))]

use serde_json::Value;
use shieldpose::wasm::{import_presets, inspect_log, preview_log, Pipeline};
use wasm_bindgen_test::*;

const PROJECT: &str = include_str!("../../../shared/drives/paper_example/project.json");
const TS: &str = include_str!("../../../shared/drives/paper_example/ts.csv");
const INCL: &str = include_str!("../../../shared/drives/paper_example/incl.csv");

fn ok<T, E>(r: Result<T, E>) -> T {
    match r {
        Ok(v) => v,
        Err(_) => panic!("the binding threw"),
    }
}

fn from_js(v: &wasm_bindgen::JsValue) -> Value {
    serde_json::from_str(&String::from(js_sys::JSON::stringify(v).unwrap())).unwrap()
}

#[wasm_bindgen_test]
fn inspect_log_reports_the_dialect_and_roles() {
    let log = "Date;Time;Pt ID;Northing;Easting;Elevation\n16.09.2025;08:45:10,05;P1;28176,0077;23360,7382;-6,1241\n";
    let v = from_js(&ok(inspect_log(log.as_bytes(), None, None)));
    assert_eq!(v["delimiter"], ";");
    assert_eq!(v["decimal"], ",");
    assert_eq!(v["rows"], 1);
    let roles: Vec<Value> = v["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["role"].clone())
        .collect();
    // A date column beside a time-of-day column: both are the time (joined, as a mapping would).
    let want: Vec<Value> = vec![
        "time".into(),
        "time".into(),
        "point".into(),
        "x".into(),
        "y".into(),
        "z".into(),
    ];
    assert_eq!(roles, want);
    assert!(inspect_log(b"a,b\n", None, Some("ts".into())).is_err());
}

/// Header plus the first three cycles, rewritten with `;`, decimal comma, northing/easting
/// names and a date column beside a time-of-day column in +01:00.
fn mapped_ts() -> String {
    let mut s = String::from("Date;Time;Pt ID;Easting;Northing;Elevation\n");
    for l in TS.lines().filter(|l| !l.starts_with('#')).skip(1).take(9) {
        let f: Vec<&str> = l.split(',').collect();
        let (h, rest) = (&f[0][11..13], &f[0][13..f[0].len() - 1]);
        let hour: u32 = h.parse().unwrap();
        s.push_str(&format!(
            "16.09.2025;{:02}{};{};{};{};{}\n",
            hour + 1,
            rest.replace('.', ","),
            f[1],
            f[3].replace('.', ","),
            f[2].replace('.', ","),
            f[4].replace('.', ",")
        ));
    }
    s
}

fn run(project: &str, ts: &str) -> String {
    let mut p = ok(Pipeline::new(project, "ts.csv", "incl.csv"));
    ok(p.push_total_station(ts.as_bytes()));
    ok(p.end_total_station());
    let incl: String = INCL.lines().take(742).map(|l| format!("{l}\n")).collect();
    ok(p.push_inclinometer(incl.as_bytes()));
    ok(p.finish());
    ok(p.results_csv())
}

#[wasm_bindgen_test]
fn the_js_pipeline_reads_through_the_mapping() {
    let mut j: Value = serde_json::from_str(PROJECT).unwrap();
    j["import"] = serde_json::json!({"total_station": {
        "columns": {"time": ["Date", "Time"], "point": "Pt ID", "x": "Northing", "y": "Easting", "z": "Elevation"},
        "time": {"format": "%d.%m.%Y %H:%M:%S%.f", "zone": "+01:00"}}});
    let plain: String = TS
        .lines()
        .filter(|l| !l.starts_with('#'))
        .take(10)
        .map(|l| format!("{l}\n"))
        .collect();
    let a = run(&j.to_string(), &mapped_ts());
    let b = run(PROJECT, &plain);
    let strip = |csv: &str| -> Vec<String> {
        csv.lines()
            .map(|l| {
                let mut f: Vec<&str> = l.split(',').collect();
                f.remove(1);
                f.join(",")
            })
            .collect()
    };
    assert_eq!(strip(&a), strip(&b));
    assert!(
        a.lines()
            .nth(1)
            .unwrap()
            .contains(",2025-09-16T08:45:18.85+01:00,"),
        "{a}"
    );
}

#[wasm_bindgen_test]
fn preview_log_counts_clean_rows_with_typed_problems() {
    let mut j: Value = serde_json::from_str(PROJECT).unwrap();
    j["import"] = serde_json::json!({"total_station": {
        "columns": {"time": ["Date", "Time"], "point": "Pt ID", "x": "Northing", "y": "Easting", "z": "Elevation"},
        "time": {"format": "%d.%m.%Y %H:%M:%S%.f", "zone": "+01:00"}}});
    let mut log = mapped_ts();
    log.push_str("16.09.2025;08:46:40,85;P1;x;28176,0197;-6,1205\n");
    let v = from_js(&ok(preview_log(
        log.as_bytes(),
        "ts.csv",
        "total_station",
        &j.to_string(),
        None,
    )));
    assert_eq!(
        (v["rows_read"].clone(), v["rows_clean"].clone()),
        (10.into(), 9.into())
    );
    assert_eq!(v["project_used"], true);
    let p = &v["problems"][0];
    assert_eq!(
        (p["line"].clone(), p["column"].clone()),
        (11.into(), "Easting".into())
    );
    assert_eq!(p["code"], "unparsable-number");
    // params come as a plain object (not a JS Map)
    assert_eq!(p["params"]["text"], "x");
    assert_eq!(v["rows"][0]["read"]["time"], "2025-09-16T08:45:10.05+01:00");
    assert_eq!(
        v["inspection"]["measuring_order"],
        serde_json::json!(["P1", "P2", "P3"])
    );
    assert!(preview_log(b"a\n", "a.csv", "ts", "{}", None).is_err());
    let presets = from_js(&ok(import_presets()));
    assert!(presets
        .as_array()
        .unwrap()
        .iter()
        .any(|p| p["id"] == "ulyxes" && p["mapping"]["columns"]["x"] == 3));
}

#[wasm_bindgen_test]
fn the_pipeline_gives_its_measuring_order() {
    let plain: String = TS
        .lines()
        .filter(|l| !l.starts_with('#'))
        .take(10)
        .map(|l| format!("{l}\n"))
        .collect();
    let mut p = ok(Pipeline::new(PROJECT, "ts.csv", "incl.csv"));
    assert_eq!(p.measuring_order(), None);
    ok(p.push_total_station(plain.as_bytes()));
    ok(p.end_total_station());
    assert_eq!(
        p.measuring_order(),
        Some(vec!["P1".to_string(), "P2".to_string(), "P3".to_string()])
    );
    // with cycles.split "repeat": version 1's rule, no order
    let mut j: Value = serde_json::from_str(PROJECT).unwrap();
    j["cycles"]["split"] = "repeat".into();
    let mut p = ok(Pipeline::new(&j.to_string(), "ts.csv", "incl.csv"));
    ok(p.push_total_station(plain.as_bytes()));
    ok(p.end_total_station());
    assert_eq!(p.measuring_order(), None);
}
