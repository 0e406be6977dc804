//! Real instrument and monitoring logs (`tests/data/real/logs/`, see `SOURCES.md`) read through
//! an import mapping: row counts, and the first and last values against the file's own text.

mod common;

use shieldpose::pipeline::{
    ChunkedCsv, Fields, FileState, Header, InclRow, InclRows, Project, TsRow, TsRows,
};

fn real(name: &str) -> Vec<u8> {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/real/logs")
        .join(name);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The shared paper_example project with `import` (and `total_station`) replaced.
fn project(import: serde_json::Value, ts: Option<serde_json::Value>) -> Project {
    let p = common::shared().join("drives/paper_example/project.json");
    let mut j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p).expect("project")).expect("json");
    j["import"] = import;
    if let Some(ts) = ts {
        j["total_station"] = ts;
    }
    Project::parse(&j.to_string()).expect("project")
}

/// Reads a total-station log through the project's mapping (every point name accepted).
fn read_ts(p: &Project, bytes: &[u8], chunk: usize) -> (FileState, Vec<TsRow>) {
    let mut csv = ChunkedCsv::with_options(p.ts_map.read);
    let mut reader: Option<TsRows> = None;
    let mut st = FileState::default();
    let mut rows = Vec::new();
    let mut on = |h: &Header, line: u64, f: Fields<'_>| {
        let r = reader.get_or_insert_with(|| {
            TsRows::new("ts", h, &p.ts_map, p.is_polar(), p.polar).expect("columns")
        });
        rows.extend(r.read_fields(&mut st, line, f, &|_| Some(0)));
    };
    for c in bytes.chunks(chunk) {
        csv.push_records(c, &mut on).expect("push");
    }
    csv.finish_records(&mut on).expect("finish");
    (st, rows)
}

fn read_incl(p: &Project, bytes: &[u8], chunk: usize) -> (FileState, Vec<InclRow>) {
    let mut csv = ChunkedCsv::with_options(p.incl_map.read);
    let mut reader: Option<InclRows> = None;
    let mut st = FileState::default();
    let mut rows = Vec::new();
    let mut on = |h: &Header, line: u64, f: Fields<'_>| {
        let r = reader.get_or_insert_with(|| {
            InclRows::new("incl", h, &p.incl_map, p.json.inclinometer.range_deg).expect("columns")
        });
        rows.extend(r.read_fields(&mut st, line, f));
    };
    for c in bytes.chunks(chunk) {
        csv.push_records(c, &mut on).expect("push");
    }
    csv.finish_records(&mut on).expect("finish");
    (st, rows)
}

/// Seconds from 1970-01-01T00:00:00Z of a UTC civil time (counted day by day here).
fn unix(y: i64, mo: i64, d: i64, h: i64, mi: i64, s: i64) -> i64 {
    let leap = |y: i64| (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let mut days: i64 = (1970..y).map(|y| if leap(y) { 366 } else { 365 }).sum();
    let ml = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    days += ml[..(mo - 1) as usize].iter().sum::<i64>() + i64::from(mo > 2 && leap(y));
    ((days + d - 1) * 24 + h) * 3600 + mi * 60 + s
}

#[test]
fn ulyxes_monitoring_export_semicolon_no_header_y_east() {
    let text = real("ulyxes_monitoring.csv");
    let p = project(
        serde_json::json!({"total_station": {
            "header": false, "delimiter": ";",
            "columns": {"point": 1, "y": 2, "x": 3, "z": 4, "time": 5},
            "time": {"zone": "+02:00"}
        }}),
        None,
    );
    for chunk in [7, 4096, usize::MAX] {
        let (st, rows) = read_ts(&p, &text, chunk.min(text.len()));
        let lines = text.iter().filter(|&&b| b == b'\n').count();
        assert_eq!((st.read, st.accepted, rows.len()), (lines, lines, lines));
        let (a, z) = (&rows[0], &rows[rows.len() - 1]);
        // 0;-19.9386;528.9096;15.4809;2013-06-04 08:35:13
        assert_eq!((a.line, a.point.as_str()), (1, "0"));
        assert_eq!([a.xyz.x, a.xyz.y, a.xyz.z], [528.9096, -19.9386, 15.4809]);
        assert_eq!(a.time.ns, unix(2013, 6, 4, 6, 35, 13) * 1_000_000_000);
        assert_eq!(a.time.text, "2013-06-04 08:35:13");
        // 200;11.4323;-41.6107;-0.0744;2013-06-04 15:25:48
        assert_eq!((z.line as usize, z.point.as_str()), (lines, "200"));
        assert_eq!([z.xyz.x, z.xyz.y, z.xyz.z], [-41.6107, 11.4323, -0.0744]);
        assert_eq!(z.time.ns, unix(2013, 6, 4, 13, 25, 48) * 1_000_000_000);
    }
}

#[test]
fn nivel220_datalogger_csv_hour_minute_second_columns_in_mrad() {
    let text = real("nivel220_170322_head1500.out");
    let p = project(
        serde_json::json!({"inclinometer": {
            "header": false,
            "columns": {"time": [1, 2, 3], "pitch": 4, "roll": 5},
            "time": {"format": "%H %M %S", "date": "2017-03-22"},
            "angle_unit": "mrad"
        }}),
        None,
    );
    let (st, rows) = read_incl(&p, &text, 1000);
    assert_eq!((st.read, st.accepted, st.rejections.len()), (1500, 1500, 0));
    let mrad = |v: f64| (v * 1e-3).to_degrees();
    // 10,28,09,0.339,-1.575,10.5
    assert_eq!(rows[0].ns, unix(2017, 3, 22, 10, 28, 9) * 1_000_000_000);
    assert!((rows[0].reading[0] - mrad(0.339)).abs() < 1e-15);
    assert!((rows[0].reading[1] - mrad(-1.575)).abs() < 1e-15);
    // 10,38,18,0.449,-1.182,11.5
    let z = rows[1499];
    assert_eq!(z.ns, unix(2017, 3, 22, 10, 38, 18) * 1_000_000_000);
    assert!((z.reading[0] - mrad(0.449)).abs() < 1e-15);
    assert!((z.reading[1] - mrad(-1.182)).abs() < 1e-15);
}

#[test]
fn leica_tcr1205_polar_measurements_reduce_to_its_own_coordinates() {
    let bytes = real("leica_tcr1205_head101.txt");
    let text = String::from_utf8(bytes.clone()).expect("utf8");
    let lines: Vec<&str> = text.lines().collect();
    // The export has no time column: the constant `hr` column (0.000) is mapped as a numeric
    // time, which only orders the rows (equal times are fine).
    let p = project(
        serde_json::json!({"total_station": {
            "header": false, "skip_lines": 78, "delimiter": "whitespace",
            "columns": {"point": 1, "hz": 2, "v": 3, "sd": 4, "time": 7},
            "angle_unit": "dms"
        }}),
        // Station OA15 (line 25): E 450400.633, N 205881.967, H 57.057, hi 1.657; the
        // directions are grid azimuths (orientation 0).
        Some(serde_json::json!({
            "station_m": [205881.967, 450400.633, 57.057], "orientation_deg": 0,
            "instrument_height_m": 1.657,
            "sigma_hz_arcsec": 1, "sigma_v_arcsec": 1, "sigma_d_mm": 1, "sigma_d_ppm": 1.5
        })),
    );
    let (st, rows) = read_ts(&p, &bytes, 64);
    assert_eq!((st.read, st.accepted), (23, 23), "{:?}", st.rejections);
    // Lines 52..=74: the same points' coordinates `ID E N H`.
    for (k, r) in rows.iter().enumerate() {
        let f: Vec<&str> = lines[51 + k].split_whitespace().collect();
        assert_eq!(r.point, f[0]);
        let (e, n, h): (f64, f64, f64) = (
            f[1].parse().unwrap(),
            f[2].parse().unwrap(),
            f[3].parse().unwrap(),
        );
        // Coordinates in mm, angles in 1", distances in mm over ~4 m: a few mm.
        assert!(
            (r.xyz.x - n).abs() < 3e-3,
            "{}: N {} vs {n}",
            r.point,
            r.xyz.x
        );
        assert!(
            (r.xyz.y - e).abs() < 3e-3,
            "{}: E {} vs {e}",
            r.point,
            r.xyz.y
        );
        assert!(
            (r.xyz.z - h).abs() < 3e-3,
            "{}: H {} vs {h}",
            r.point,
            r.xyz.z
        );
        assert!(r.polar.is_some());
    }
}
