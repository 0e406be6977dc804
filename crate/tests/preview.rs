//! The import preview (`pipeline::preview`, the app's `previewLog`) on the real samples of
//! `tests/data/real/logs/` with the mapping presets: its clean count is the count `shieldpose
//! solve` accepts with the same project file, and its values are the file's own text.

mod common;

use shieldpose::messages::Param;
use shieldpose::pipeline::import::LogKind;
use shieldpose::pipeline::inspect::{guess_roles, AxisNames};
use shieldpose::pipeline::presets::presets;
use shieldpose::pipeline::preview::{preview, Preview, PREVIEW_ROWS};
use std::process::Command;

fn real(name: &str) -> Vec<u8> {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/real")
        .join(name);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn preset(id: &str) -> serde_json::Value {
    presets()
        .into_iter()
        .find(|p| p.id == id)
        .unwrap_or_else(|| panic!("no preset {id}"))
        .mapping
}

/// The shared paper_example project with its prisms renamed and `import.<log>` set.
fn project(names: &[&str], log: &str, mapping: serde_json::Value) -> serde_json::Value {
    let mut j = common::load("drives/paper_example/project.json");
    for (i, n) in names.iter().enumerate() {
        j["calibration"]["prisms"][i]["name"] = serde_json::json!(n);
    }
    j["import"] = serde_json::json!({ log: mapping });
    j
}

/// `shieldpose solve` on `ts` with `project` (and the paper example's inclinometer log):
/// the total-station log's summary line of stderr.
fn cli_ts_summary(project: &serde_json::Value, ts: &str) -> String {
    let tmp = std::env::temp_dir().join(format!("shieldpose-preview-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).expect("temp dir");
    let pj = tmp.join("project.json");
    std::fs::write(&pj, project.to_string()).expect("write project");
    let ts_path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/real")
        .join(ts);
    let incl = common::shared().join("drives/paper_example/incl.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_shieldpose"))
        .arg("solve")
        .arg("--project")
        .arg(&pj)
        .arg("--total-station")
        .arg(&ts_path)
        .arg("--inclinometer")
        .arg(&incl)
        .arg("--out")
        .arg(tmp.join("results.csv"))
        .output()
        .expect("run shieldpose");
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(o.status.success(), "exit {:?}\n{stderr}", o.status);
    stderr
        .lines()
        .find(|l| l.starts_with(&format!("{}: ", ts_path.display())) && l.contains("rows read"))
        .unwrap_or_else(|| panic!("no summary line in\n{stderr}"))
        .to_string()
}

/// The log's name in the preview's messages.
const LOG_NAME: &str = "export 07.csv";

fn run(bytes: &[u8], kind: LogKind, project: &serde_json::Value) -> Preview {
    preview(
        bytes,
        LOG_NAME,
        kind,
        &project.to_string(),
        AxisNames::NorthEast,
    )
}

#[test]
fn ulyxes_preset_counts_what_the_cli_accepts() {
    let bytes = real("logs/ulyxes_monitoring.csv");
    let text = String::from_utf8(bytes.clone()).expect("utf8");
    let lines: Vec<&str> = text.lines().collect();
    let prisms = ["0", "2", "4"];
    let mut p = project(&prisms, "total_station", preset("ulyxes"));
    p["cycles"]["max_gap_s"] = serde_json::json!(600);
    let r = run(&bytes, LogKind::TotalStation, &p);
    assert!(r.project_used, "{:?}", r.project_error);
    assert!(r.mapping_errors.is_empty() && r.failure.is_none(), "{r:?}");
    // counted from the file's text: every line is a row; clean = the rows of the 3 prisms
    let clean = lines
        .iter()
        .filter(|l| prisms.contains(&l.split(';').next().unwrap_or("")))
        .count();
    assert_eq!((r.rows_read, r.rows_clean), (lines.len(), clean));
    assert_eq!((lines.len(), clean), (690, 138));
    // the first rejected row: line 4, point 6 (not a prism of the calibration)
    let first_other = lines
        .iter()
        .position(|l| !prisms.contains(&l.split(';').next().unwrap_or("")))
        .expect("another point");
    let pr = &r.problems[0];
    assert_eq!(
        (pr.line, pr.column.as_str(), pr.code),
        (first_other as u64 + 1, "1", "unknown-prism")
    );
    assert_eq!(pr.params.get("text"), Some(&Param::Text("6".into())));
    assert_eq!(pr.reason, "unknown prism '6'");
    assert_eq!(r.problems.len(), 20);
    // 0;-19.9386;528.9096;15.4809;2013-06-04 08:35:13 — Y east, X north
    let a = r.rows[0].read.as_ref().expect("row 1 read");
    assert_eq!(a.xyz_m, Some([528.9096, -19.9386, 15.4809]));
    assert_eq!(
        (a.time.as_str(), a.point.as_deref()),
        ("2013-06-04 08:35:13", Some("0"))
    );
    assert_eq!(
        r.rows[3].problem.as_ref().map(|p| p.code),
        Some("unknown-prism")
    );
    // the columns as the mapping reads them
    let roles: Vec<_> = r.inspection.columns.iter().map(|c| c.role).collect();
    assert_eq!(
        roles,
        [Some("point"), Some("y"), Some("x"), Some("z"), Some("time")]
    );
    assert_eq!(
        (r.inspection.delimiter.as_str(), r.inspection.header),
        (";", false)
    );
    // the learned measuring order of the 15 points (one round per epoch): 0, 2, …, 200
    let order = r.inspection.measuring_order.as_ref().expect("an order");
    assert_eq!(order.len(), 15);
    assert_eq!((order[0].as_str(), order[14].as_str()), ("0", "200"));
    // the CLI with the same project file reads the same counts
    assert_eq!(
        cli_ts_summary(&p, "logs/ulyxes_monitoring.csv")
            .split_once(": ")
            .map(|x| x.1.to_string()),
        Some(format!(
            "{} rows read, {clean} accepted, {} rejected",
            lines.len(),
            lines.len() - clean
        ))
    );
}

#[test]
fn an_incomplete_mapping_still_splits_the_rows_as_it_says() {
    let bytes = real("logs/ulyxes_monitoring.csv");
    let p = serde_json::json!({"import": {"total_station": {"header": false, "columns": {"point": 1}}}});
    let r = run(&bytes, LogKind::TotalStation, &p);
    assert!(r
        .mapping_errors
        .iter()
        .any(|e| e.to_string() == "import.total_station.columns.time: without a header every required role is mapped by number"));
    assert_eq!((r.rows_read, r.rows_clean), (690, 0));
    assert!(!r.inspection.header);
    let first = r.inspection.first_rows[0].fields.as_ref().expect("fields");
    assert_eq!(
        (r.inspection.first_rows[0].line, first[0].as_str()),
        (1, "0")
    );
    assert_eq!(r.inspection.columns.len(), 5);
}

#[test]
fn without_a_valid_project_every_point_is_accepted() {
    let bytes = real("logs/ulyxes_monitoring.csv");
    let p = serde_json::json!({"import": {"total_station": preset("ulyxes")}});
    let r = run(&bytes, LogKind::TotalStation, &p);
    assert!(!r.project_used);
    assert!(r.project_error.is_some());
    assert_eq!((r.rows_read, r.rows_clean), (690, 690));
    // the epochs are ~5 minutes apart: beyond the default 120 s, so no round closes
    assert_eq!(r.inspection.measuring_order, None);
}

#[test]
fn nivel220_preset_reads_the_first_thousand_rows() {
    let bytes = real("logs/nivel220_170322_head1500.out");
    let p = project(
        &["P1", "P2", "P3"],
        "inclinometer",
        preset("nivel220-datalogger"),
    );
    let r = run(&bytes, LogKind::Inclinometer, &p);
    assert!(r.project_used && r.failure.is_none(), "{r:?}");
    assert_eq!((r.rows_read, r.rows_clean), (PREVIEW_ROWS, PREVIEW_ROWS));
    let mrad = |v: f64| (v * 1e-3).to_degrees();
    // 10,28,09,0.339,-1.575,10.5
    let a = r.rows[0].read.as_ref().expect("read");
    let d = a.reading_deg.expect("reading");
    assert!((d[0] - mrad(0.339)).abs() < 1e-15 && (d[1] - mrad(-1.575)).abs() < 1e-15);
    assert_eq!(a.time, "2017-03-22T10:28:09.000Z");
    assert_eq!(r.rows.len(), 20);
}

#[test]
fn leica_polar_preset_needs_the_station_from_the_project() {
    let bytes = real("logs/leica_tcr1205_head101.txt");
    let mut p = project(
        &["P1", "P2", "P3"],
        "total_station",
        preset("leica-1200-polar"),
    );
    // isotropic project: no station, and orientation_deg is required with hz, v, sd
    let r = run(&bytes, LogKind::TotalStation, &p);
    assert!(!r.project_used);
    assert!(
        r.project_error
            .as_deref()
            .is_some_and(|e| e.contains("orientation_deg")),
        "{:?}",
        r.project_error
    );
    // … read from a station at 0, 0, 0 then: the rows still read cleanly (every point name)
    assert_eq!((r.rows_read, r.rows_clean), (23, 23));
    p["total_station"] = serde_json::json!({
        "station_m": [205881.967, 450400.633, 57.057], "orientation_deg": 0,
        "instrument_height_m": 1.657,
        "sigma_hz_arcsec": 1, "sigma_v_arcsec": 1, "sigma_d_mm": 1, "sigma_d_ppm": 1.5
    });
    p["calibration"]["prisms"][0]["name"] = serde_json::json!("10001");
    p["calibration"]["prisms"][1]["name"] = serde_json::json!("10003");
    let r = run(&bytes, LogKind::TotalStation, &p);
    assert!(r.project_used, "{:?}", r.project_error);
    assert_eq!((r.rows_read, r.rows_clean), (23, 2));
    assert_eq!(
        r.problems[0].params.get("text"),
        Some(&Param::Text("10002".into()))
    );
    // 10001: E 450402.042, N 205885.618, H 61.309 in the same file (line 52)
    let a = r.rows[0].read.as_ref().expect("10001 read");
    let xyz = a.xyz_m.expect("xyz");
    assert!((xyz[0] - 205885.618).abs() < 3e-3 && (xyz[1] - 450402.042).abs() < 3e-3);
    assert!((xyz[2] - 61.309).abs() < 3e-3, "{xyz:?}");
}

#[test]
fn name_guesses_of_instrument_headers() {
    let names = |s: &str| s.split(';').map(String::from).collect::<Vec<_>>();
    let ts = |s: &str, a| guess_roles(&names(s), LogKind::TotalStation, a);
    assert_eq!(
        ts("Pt ID;Date;Time;E;N;H", AxisNames::NorthEast),
        [
            Some("point"),
            Some("time"),
            Some("time"),
            Some("y"),
            Some("x"),
            Some("z")
        ]
    );
    // Y east and X north (Central Europe, the project frame), or the other way round
    assert_eq!(
        ts("PtID;Y;X;Z", AxisNames::NorthEast),
        [Some("point"), Some("y"), Some("x"), Some("z")]
    );
    assert_eq!(
        ts("PtID;X;Y;Z", AxisNames::EastNorth),
        [Some("point"), Some("y"), Some("x"), Some("z")]
    );
    // Easting/Northing names do not depend on the X/Y reading
    assert_eq!(
        ts("Point;Easting;Northing;Elevation", AxisNames::EastNorth),
        [Some("point"), Some("y"), Some("x"), Some("z")]
    );
    assert_eq!(
        ts("点号;东坐标;北坐标;高程;时间", AxisNames::NorthEast),
        [Some("point"), Some("y"), Some("x"), Some("z"), Some("time")]
    );
    assert_eq!(
        ts(
            "Pt;Hz [gon];V [gon];SD [m];Datum;Uhrzeit",
            AxisNames::NorthEast
        ),
        [
            Some("point"),
            Some("hz"),
            Some("v"),
            Some("sd"),
            Some("time"),
            Some("time")
        ]
    );
    // a second point-like or time column is left to the user
    assert_eq!(
        ts("ID;Name;Time;Timestamp", AxisNames::NorthEast),
        [Some("point"), None, Some("time"), None]
    );
}

#[test]
fn a_guessed_mapping_reads_a_headered_export() {
    let log = "Pt ID;Date;Time;E;N;H\n\
               P1;16.09.2025;08:45:18,5;23358,760;28175,998;-6,178\n\
               P2;16.09.2025;08:45:20;23354,863;28176,991;x\n\
               P3;16.09.2025;08:45:22;23358,762;28177,642;-6,187\n";
    let base = project(&["P1", "P2", "P3"], "total_station", serde_json::json!({}));
    // the default mapping: the header has no 'time' column
    let r = run(log.as_bytes(), LogKind::TotalStation, &base);
    assert_eq!(r.failure.as_ref().map(|f| f.code), Some("missing-column"));
    // the typed error names the previewed file (as a run of that file would), at the header line
    let f = r.failure.as_ref().expect("failure");
    assert_eq!(
        f.detail.params.get("file"),
        Some(&Param::Text(LOG_NAME.into()))
    );
    assert_eq!(f.detail.params.get("line"), Some(&Param::Num(1.0)));
    assert!(
        f.message
            .starts_with("export 07.csv:1: header has no 'point' column"),
        "{}",
        f.message
    );
    assert_eq!(r.rows_clean, 0);
    assert_eq!(
        r.guess,
        [
            Some("point"),
            Some("time"),
            Some("time"),
            Some("y"),
            Some("x"),
            Some("z")
        ]
    );
    // the mapping the guesses make, with the time pattern and zone
    let p = project(
        &["P1", "P2", "P3"],
        "total_station",
        serde_json::json!({
            "columns": {"point": "Pt ID", "time": ["Date", "Time"], "y": "E", "x": "N", "z": "H"},
            "time": {"format": "%d.%m.%Y %H:%M:%S%.f", "zone": "+01:00"}
        }),
    );
    let r = run(log.as_bytes(), LogKind::TotalStation, &p);
    assert!(r.failure.is_none() && r.project_used, "{r:?}");
    assert_eq!((r.rows_read, r.rows_clean), (3, 2));
    assert_eq!(r.inspection.decimal, ",");
    let a = r.rows[0].read.as_ref().expect("read");
    assert_eq!(a.time, "2025-09-16T08:45:18.5+01:00");
    assert_eq!(a.xyz_m, Some([28175.998, 23358.760, -6.178]));
    let pr = &r.problems[0];
    assert_eq!(
        (pr.line, pr.column.as_str(), pr.code),
        (3, "H", "unparsable-number")
    );
    assert_eq!(pr.params.get("text"), Some(&Param::Text("x".into())));
    // a pattern that matches no row stops the reading, quoting the first times
    let mut bad = p.clone();
    bad["import"]["total_station"]["time"]["format"] = serde_json::json!("%Y-%m-%d %H:%M:%S");
    let r = run(log.as_bytes(), LogKind::TotalStation, &bad);
    let f = r.failure.expect("failure");
    assert_eq!(f.code, "time-format-matches-nothing");
    assert_eq!(
        f.detail.params.get("file"),
        Some(&Param::Text(LOG_NAME.into()))
    );
    assert!(
        f.message.contains("'16.09.2025 08:45:18,5'"),
        "{}",
        f.message
    );
    assert_eq!(r.rows_clean, 0);
    // an unknown unit is a problem of the mapping: nothing is read, the rows are still shown
    let mut bad = p.clone();
    bad["import"]["total_station"]["length_unit"] = serde_json::json!("yd");
    let r = run(log.as_bytes(), LogKind::TotalStation, &bad);
    assert_eq!(r.mapping_errors.len(), 1);
    assert!(
        r.mapping_errors[0].to_string()
            == "import.total_station.length_unit: unknown unit 'yd' (one of m, mm, ft, usft)",
        "{:?}",
        r.mapping_errors
    );
    assert_eq!(
        serde_json::to_value(&r.mapping_errors[0]).expect("json"),
        serde_json::json!({"key": "import.total_station.length_unit", "code": "unknown-value",
            "reason": "unknown unit 'yd' (one of m, mm, ft, usft)",
            "params": {"what": "unit", "value": "yd", "expected": "m, mm, ft, usft"},
            "message": {"code": "mapping.unknown-value",
                "params": {"what": "unit", "value": "yd", "expected": "m, mm, ft, usft"}}})
    );
    assert_eq!((r.rows_read, r.rows_clean), (3, 0));
    assert_eq!(r.inspection.first_rows.len(), 3);
}
