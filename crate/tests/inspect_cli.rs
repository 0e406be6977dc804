//! `shieldpose inspect` through the binary: what it detects in the shared drives' logs and in a
//! real export read through a project's mapping, as text and as JSON.

mod common;

use std::process::Command;

fn inspect(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shieldpose"))
        .arg("inspect")
        .args(args)
        .output()
        .expect("run shieldpose");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn detects_the_mixed_formats_total_station_log() {
    let f = common::shared().join("drives/mixed_formats/ts.csv");
    let text = std::fs::read_to_string(&f).unwrap();
    let (ok, out, err) = inspect(&[f.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(j["log"], "total_station");
    assert_eq!(j["delimiter"], ";");
    assert_eq!(j["decimal"], ",");
    assert_eq!(j["header_line"], 2);
    let data: Vec<&str> = text
        .lines()
        .skip(2)
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .collect();
    assert_eq!(j["rows"], data.len());
    let roles: Vec<(String, serde_json::Value)> = j["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["name"].as_str().unwrap().to_string(), c["role"].clone()))
        .collect();
    assert_eq!(roles[0], ("Time".into(), "time".into()));
    assert_eq!(roles[2], ("X".into(), "x".into()));
    assert_eq!(roles[5], ("Source".into(), serde_json::Value::Null));
    assert_eq!(roles[6], ("Station_X".into(), "station_x".into()));
    assert_eq!(j["time_kind"], "numeric");
    // 51244,05 and the last row's time, written as numbers.
    let first = data[0].split(';').next().unwrap().replace(',', ".");
    let last = data[data.len() - 1]
        .split(';')
        .next()
        .unwrap()
        .replace(',', ".");
    assert_eq!(j["first_time"], first);
    assert_eq!(j["last_time"], last);
    assert_eq!(j["first_rows"][0]["line"], 3);
    assert_eq!(j["first_rows"][0]["fields"][1], "P1");
    assert_eq!(j["first_rows"].as_array().unwrap().len(), 20);
    assert_eq!(
        j["measuring_order"],
        serde_json::json!(["P1", "P2", "P3", "P4"])
    );
    let (ok, out, _) = inspect(&[f.to_str().unwrap()]);
    assert!(ok);
    assert!(
        out.contains("delimiter: ';'") && out.contains("decimal: ','"),
        "{out}"
    );
    assert!(out.contains("measuring order: P1 P2 P3 P4"), "{out}");
}

#[test]
fn a_real_export_through_the_project_mapping() {
    let dir = std::env::temp_dir().join(format!("shieldpose-inspect-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut p: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(common::shared().join("drives/paper_example/project.json"))
            .unwrap(),
    )
    .unwrap();
    p["import"] = serde_json::json!({"total_station": {"header": false, "delimiter": ";",
        "columns": {"point": 1, "y": 2, "x": 3, "z": 4, "time": 5}}});
    // Epochs are ~5 minutes apart: the pause between them must be within max_gap_s for the
    // order to close into a round.
    p["cycles"]["max_gap_s"] = serde_json::json!(600);
    let pj = dir.join("project.json");
    std::fs::write(&pj, p.to_string()).unwrap();
    let log = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/real/logs/ulyxes_monitoring.csv"
    );
    let (ok, out, err) = inspect(&[log, "--project", pj.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        (j["header"].clone(), j["mapped"].clone()),
        (false.into(), true.into())
    );
    assert_eq!(j["rows"], 690);
    assert_eq!(j["first_time"], "2013-06-04 08:35:13");
    assert_eq!(j["last_time"], "2013-06-04 15:25:48");
    let roles: Vec<serde_json::Value> = j["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["role"].clone())
        .collect();
    assert_eq!(
        roles,
        ["point", "y", "x", "z", "time"].map(serde_json::Value::from)
    );
    // 15 points per epoch, measured in the order of the file.
    let order: Vec<&str> = j["measuring_order"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(order.len(), 15);
    assert_eq!((order[0], order[14]), ("0", "200"));
    // A project that cannot be read: exit 2 and the reason.
    std::fs::write(&pj, "{").unwrap();
    let (ok, _, err) = inspect(&[log, "--project", pj.to_str().unwrap()]);
    assert!(!ok && err.contains("project.json"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
