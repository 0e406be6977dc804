//! The `import` keys, the polar keys and `inclinometer.range_deg` are checked with every other
//! key of the project file (formats.md 1.1 "Project file"): all problems come together, typed,
//! each at its key path, with the calibration's.

mod common;

use shieldpose::pipeline::import::MappingProblem;
use shieldpose::pipeline::{PipelineError, Project, ProjectProblemKind};

#[test]
fn every_problem_comes_together_at_its_key_path() {
    let mut j = common::load("drives/paper_example/project.json");
    j["calibration"]["prisms"][1]["name"] = serde_json::json!("");
    j["inclinometer"]["range_deg"] = serde_json::json!(200);
    j["total_station"] = serde_json::json!({
        "station_m": [0, 0, 0], "sigma_hz_arcsec": 1, "sigma_v_arcsec": 1, "sigma_d_mm": 1,
        "sigma_d_ppm": 1, "refraction_k": 3, "scale_factor": 0.1
    });
    j["import"] = serde_json::json!({
        "total_station": {"columns": {"hz": "Hz", "v": "V", "sd": "SD", "bogus": 2},
                          "length_unit": "yd", "time": {"zone": "CET"}},
        "inclinometer": {"pitch_sign": 2, "node": "C1N1"}
    });
    let e = Project::parse(&j.to_string()).unwrap_err();
    let PipelineError::InvalidProject(ps) = &e else {
        panic!("not the typed list: {e}")
    };
    let lines: Vec<String> = ps.iter().map(|p| p.to_string()).collect();
    assert_eq!(
        lines,
        [
            "calibration.prisms[1].name: must not be empty",
            "inclinometer.range_deg: must be > 0 and <= 180 (got 200)",
            "import.total_station.columns.bogus: unknown role (one of time, point, x, y, z, cycle, ring, station_x, station_y, station_z, hz, v, sd)",
            "import.total_station.length_unit: unknown unit 'yd' (one of m, mm, ft, usft)",
            "import.total_station.time.zone: unknown zone 'CET' (Z, +HH:MM or -HH:MM)",
            "import.inclinometer.pitch_sign: must be 1 or -1 (got 2)",
            "import.inclinometer.node: only with format nivel",
            "total_station.refraction_k: must be in [-1, 1] or null (got 3)",
            "total_station.scale_factor: must be between 0.5 and 2 (got 0.1)",
            "total_station.orientation_deg: required with polar observations (hz, v, sd mapped)",
        ]
    );
    // typed: the app can translate by kind
    assert!(matches!(
        &ps[3].problem,
        ProjectProblemKind::Mapping(MappingProblem::Unknown { what: "unit", value, .. }) if value == "yd"
    ));
    assert_eq!(
        match &ps[5].problem {
            ProjectProblemKind::Mapping(m) => m.code(),
            _ => "",
        },
        "not-a-sign"
    );
    // the CLI's form: PATH: key.path: REASON, one per line
    let located = e.located("p.json");
    assert_eq!(located.lines().count(), 10);
    assert!(located
        .lines()
        .all(|l| l.starts_with("p.json: ") && l.matches(": ").count() >= 2));
}
