//! The import mapping's options one by one (formats.md "Import mapping"), each against a value
//! computed here: polar observations (closed form, face II, curvature and refraction, heights,
//! scale, precision from the observations), the `nivel` format, accelerations, radian units,
//! time-of-day logs, the inclinometer range; and the errors before reading.

mod common;

use nalgebra::Vector3;
use shieldpose::pipeline::{
    ChunkedCsv, Fields, FileState, Header, InclRow, InclRows, Pipeline, PipelineError, Project,
    TsRow, TsRows,
};
use shieldpose::polar::PolarSetup;
use shieldpose::prism_covariance::PrismPrecision;

fn base() -> serde_json::Value {
    let p = common::shared().join("drives/paper_example/project.json");
    serde_json::from_str(&std::fs::read_to_string(p).expect("project")).expect("json")
}

fn with(import: serde_json::Value, ts: Option<serde_json::Value>) -> String {
    let mut j = base();
    j["import"] = import;
    if let Some(ts) = ts {
        j["total_station"] = ts;
    }
    j.to_string()
}

fn read_ts(p: &Project, text: &str) -> Result<(FileState, Vec<TsRow>), PipelineError> {
    let mut csv = ChunkedCsv::with_options(p.ts_map.read);
    let mut reader: Option<Result<TsRows, PipelineError>> = None;
    let mut st = FileState::default();
    let mut rows = Vec::new();
    let mut on = |h: &Header, line: u64, f: Fields<'_>| {
        let r =
            reader.get_or_insert_with(|| TsRows::new("ts", h, &p.ts_map, p.is_polar(), p.polar));
        if let Ok(r) = r {
            rows.extend(r.read_fields(&mut st, line, f, &|n| {
                n.strip_prefix('P')?.parse::<usize>().ok()?.checked_sub(1)
            }));
        }
    };
    csv.push_records(text.as_bytes(), &mut on).expect("push");
    csv.finish_records(&mut on).expect("finish");
    match reader {
        Some(Err(e)) => Err(e),
        _ => Ok((st, rows)),
    }
}

fn read_incl(p: &Project, text: &str) -> (FileState, Vec<InclRow>) {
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
    csv.push_records(text.as_bytes(), &mut on).expect("push");
    csv.finish_records(&mut on).expect("finish");
    (st, rows)
}

/// The formats.md reduction written out here: face II, azimuth, heights, curvature.
#[allow(clippy::too_many_arguments)]
fn closed_form(
    s: [f64; 3],
    hz: f64,
    v: f64,
    sd: f64,
    orient: f64,
    hi: f64,
    ht: f64,
    k: Option<f64>,
    scale: f64,
) -> [f64; 3] {
    let (hz, v) = if v > 180.0 {
        (hz + 180.0, 360.0 - v)
    } else {
        (hz, v)
    };
    let az = (hz + orient).to_radians();
    let v = v.to_radians();
    let dh = sd * v.sin() * scale;
    let c = k.map_or(0.0, |k| (1.0 - k) * dh * dh / (2.0 * 6_371_000.0));
    [
        s[0] + dh * az.cos(),
        s[1] + dh * az.sin(),
        s[2] + hi + sd * v.cos() + c - ht,
    ]
}

fn near(a: [f64; 3], b: [f64; 3], tol: f64) {
    for k in 0..3 {
        assert!((a[k] - b[k]).abs() < tol, "{a:?} vs {b:?}");
    }
}

#[test]
fn polar_observations_against_the_closed_form() {
    let ts = serde_json::json!({
        "station_m": [1000.0, 2000.0, 50.0], "orientation_deg": 12.5,
        "instrument_height_m": 1.5, "target_height_m": 0.2, "scale_factor": 0.9996,
        "sigma_hz_arcsec": 1, "sigma_v_arcsec": 1, "sigma_d_mm": 1, "sigma_d_ppm": 1.5
    });
    // gon and mm; one face-II row (V > 200 gon); a row with its own station (in mm).
    let log = "t;pt;HZ;ZEN;DIST;sx;sy;sz\n\
               1;P1;50,0000;95,5000;1200000,0;;;\n\
               2;P2;250,0000;304,5000;1200000,0;;;\n\
               3;P3;399,1234;100,0010;85432,1;1001000;1999000;50500\n";
    let cols = serde_json::json!({"time": "t", "point": "pt", "hz": "HZ", "v": "ZEN", "sd": "DIST",
        "station_x": "sx", "station_y": "sy", "station_z": "sz"});
    for (k, kj) in [
        (Some(0.13), None),
        (None, Some(serde_json::Value::Null)),
        (Some(0.2), Some(serde_json::json!(0.2))),
    ] {
        let mut ts = ts.clone();
        if let Some(kj) = kj {
            ts["refraction_k"] = kj;
        }
        let p = Project::parse(&with(
            serde_json::json!({"total_station": {"columns": cols, "angle_unit": "gon", "length_unit": "mm"}}),
            Some(ts),
        ))
        .expect("project");
        let (st, rows) = read_ts(&p, log).expect("read");
        assert_eq!(st.accepted, 3, "{:?}", st.rejections);
        let s = [1000.0, 2000.0, 50.0];
        let want = [
            closed_form(s, 45.0, 85.95, 1200.0, 12.5, 1.5, 0.2, k, 0.9996),
            // Face II of the same direction: 250 gon = 225°, 304.5 gon = 274.05°.
            closed_form(s, 225.0, 274.05, 1200.0, 12.5, 1.5, 0.2, k, 0.9996),
            closed_form(
                [1001.0, 1999.0, 50.5],
                399.1234 * 0.9,
                90.0009,
                85.4321,
                12.5,
                1.5,
                0.2,
                k,
                0.9996,
            ),
        ];
        for (r, w) in rows.iter().zip(want) {
            near([r.xyz.x, r.xyz.y, r.xyz.z], w, 1e-9);
        }
        // Face I and face II of one direction give one point.
        near(
            [rows[0].xyz.x, rows[0].xyz.y, rows[0].xyz.z],
            [rows[1].xyz.x, rows[1].xyz.y, rows[1].xyz.z],
            1e-9,
        );
    }
}

#[test]
fn polar_precision_is_propagated_from_the_observations() {
    let setup = PolarSetup {
        orientation_deg: 30.0,
        instrument_height_m: 1.2,
        target_height_m: 0.0,
        refraction_k: Some(0.13),
        scale_factor: 1.0002,
    };
    let prec = PrismPrecision::Polar {
        sigma_hz_arcsec: 1.0,
        sigma_v_arcsec: 2.0,
        sigma_d_mm: 1.0,
        sigma_d_ppm: 1.5,
    };
    let station = Vector3::new(100.0, 200.0, 10.0);
    let (hz, v, sd) = (40.0, 80.0, 350.0);
    let o = setup.observation(hz, v, sd);
    // The Jacobian against central differences of the reduction.
    let f = |dhz: f64, dv: f64, dsd: f64| {
        let o = setup.observation(hz + dhz.to_degrees(), v + dv.to_degrees(), sd + dsd);
        setup.coordinates(&station, &o)
    };
    let j = o.jacobian();
    let h = 1e-6;
    for (col, d) in [(0, [h, 0.0, 0.0]), (1, [0.0, h, 0.0]), (2, [0.0, 0.0, h])] {
        let num = (f(d[0], d[1], d[2]) - f(-d[0], -d[1], -d[2])) / (2.0 * h);
        for row in 0..3 {
            assert!(
                (j[(row, col)] - num[row]).abs() < 1e-5 * (1.0 + num[row].abs()),
                "J[{row},{col}]"
            );
        }
    }
    // Covariance J diag(σ²) Jᵀ, with σd = 1 mm + 1.5 ppm of the slope distance.
    let arc = std::f64::consts::PI / 648_000.0;
    let var = [
        (1.0 * arc).powi(2),
        (2.0 * arc).powi(2),
        (1e-3 + 1.5e-6 * sd).powi(2),
    ];
    let cov = prec.covariance_of(&o).expect("cov");
    for a in 0..3 {
        for b in 0..3 {
            let w: f64 = (0..3).map(|k| j[(a, k)] * var[k] * j[(b, k)]).sum();
            assert!((cov[(a, b)] - w).abs() < 1e-18, "cov[{a},{b}]");
        }
    }
    // Without heights, curvature and scale, the observations and the coordinates agree.
    let plain = PolarSetup {
        orientation_deg: 0.0,
        instrument_height_m: 0.0,
        target_height_m: 0.0,
        refraction_k: None,
        scale_factor: 1.0,
    };
    let o = plain.observation(hz, v, sd);
    let xyz = plain.coordinates(&station, &o);
    let from_xyz = prec.covariance(&xyz, Some(&station)).expect("cov");
    let from_obs = prec.covariance_of(&o).expect("cov");
    assert!((from_xyz - from_obs).norm() < 1e-15);
}

#[test]
fn polar_log_against_the_coordinate_drive() {
    // The paper drive's first cycle as polar observations from a station (no curvature term,
    // isotropic precision): the results equal the coordinate run's to well below a micrometre.
    let paper = common::shared().join("drives/paper_example");
    let ts = std::fs::read_to_string(paper.join("ts.csv")).expect("ts");
    let incl = std::fs::read_to_string(paper.join("incl.csv")).expect("incl");
    let incl: String = incl.lines().take(742).map(|l| format!("{l}\n")).collect();
    let rows: Vec<Vec<&str>> = ts
        .lines()
        .skip(2)
        .take(9)
        .map(|l| l.split(',').collect())
        .collect();
    let s = [28150.0, 23340.0, -5.0];
    let (orient, hi) = (-20.0, 0.3);
    let mut polar = String::from("time,point,hz,v,sd\n");
    let mut cart = String::from("time,point,x,y,z\n");
    for r in &rows {
        let x: Vec<f64> = r[2..5].iter().map(|v| v.parse().unwrap()).collect();
        let (dx, dy, dz) = (x[0] - s[0], x[1] - s[1], x[2] - s[2] - hi);
        let dh = dx.hypot(dy);
        let hz = dy.atan2(dx).to_degrees() - orient;
        let v = dh.atan2(dz).to_degrees();
        let sd = dh.hypot(dz);
        polar.push_str(&format!("{},{},{hz},{v},{sd}\n", r[0], r[1]));
        cart.push_str(&format!("{}\n", r.join(",")));
    }
    let run = |project: &str, ts: &str| {
        let mut p = Pipeline::from_project_json(project, "ts.csv", "incl.csv").expect("project");
        p.push_total_station(ts.as_bytes()).unwrap();
        p.end_total_station().unwrap();
        p.push_inclinometer(incl.as_bytes()).unwrap();
        p.finish().unwrap()
    };
    let mut pj = base();
    pj["total_station"] = serde_json::json!({"sigma_mm": 1.0, "orientation_deg": orient,
        "instrument_height_m": hi, "refraction_k": null});
    pj["import"] =
        serde_json::json!({"total_station": {"columns": {"hz": "hz", "v": "v", "sd": "sd"}}});
    // A polar log without station_m and without station columns stops before reading.
    let e = Pipeline::from_project_json(&pj.to_string(), "ts.csv", "incl.csv")
        .and_then(|mut p| p.push_total_station(polar.as_bytes()))
        .unwrap_err();
    assert!(matches!(e, PipelineError::NoStation { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("its columns: time, point, hz, v, sd"),
        "{e}"
    );
    let with_station: String = polar
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                format!("{l},station_x,station_y,station_z\n")
            } else {
                format!("{l},{},{},{}\n", s[0], s[1], s[2])
            }
        })
        .collect();
    let a = run(&pj.to_string(), &with_station);
    let b = run(&base().to_string(), &cart);
    assert_eq!(a.total_station.accepted, 9);
    let num = |csv: &str| -> Vec<f64> {
        csv.lines()
            .skip(1)
            .flat_map(|l| {
                l.split(',')
                    .skip(7)
                    .take(9)
                    .map(|v| v.parse::<f64>().unwrap())
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    let (x, y) = (num(&a.results_csv()), num(&b.results_csv()));
    assert_eq!(x.len(), y.len());
    for (p, q) in x.iter().zip(&y) {
        assert!((p - q).abs() < 1e-7, "{p} vs {q}");
    }
}

#[test]
fn nivel_format_nodes_units_flags_and_skipped_lines() {
    let log = "# datalogger, two sensors on one RS485 line\n\
               2024-03-01 10:00:00.0; C1N1 X:+0.339 Y:-1.575 T:+10.5\n\
               2024-03-01 10:00:00.0; C1N2 X:+1.000 Y:+2.000 T:+10.6\n\
               2024-03-01 10:00:01.0\ttimeout\n\
               2024-03-01 10:00:01.0, C1N1 X: -0.100 Y: +0.200 T: +10.5\n\
               2024-03-01 10:00:02.0 C1N1 X:+OVER Y:+0.200 T:+10.5\n\
               2024-03-01 10:00:03.0 C1N2 X:-3.000 Y:+0.500 T:+10.6\n";
    let mrad = |v: f64| (v * 1e-3).to_degrees();
    let p = Project::parse(&with(
        serde_json::json!({"inclinometer": {"format": "nivel"}}),
        None,
    ))
    .unwrap();
    let (st, rows) = read_incl(&p, log);
    // C1N1 (the first node): 3 responses read, one flagged; other nodes and the line without
    // a response are skipped like comments.
    assert_eq!((st.read, st.accepted), (3, 2));
    assert_eq!(st.rejections[0].line, 6);
    assert_eq!(st.rejections[0].reason.code(), "sensor-range");
    assert_eq!(
        st.rejections[0].reason.to_string(),
        "the sensor flags the reading '+OVER' out of range"
    );
    assert_eq!(rows[0].reading, [mrad(0.339), mrad(-1.575)]);
    assert_eq!(rows[1].reading, [mrad(-0.1), mrad(0.2)]);
    // node C1N2, swapped and signed, in urad... no: in mrad with swap_axes and roll_sign -1.
    let p = Project::parse(&with(
        serde_json::json!({"inclinometer": {"format": "nivel", "node": "C1N2", "swap_axes": true, "roll_sign": -1}}),
        None,
    ))
    .unwrap();
    let (st, rows) = read_incl(&p, log);
    assert_eq!((st.read, st.accepted), (2, 2));
    assert_eq!(rows[0].reading, [mrad(2.0), -mrad(1.0)]);
    assert_eq!(rows[1].reading, [mrad(0.5), -mrad(-3.0)]);
    assert_eq!(rows[1].ns - rows[0].ns, 3_000_000_000);
}

#[test]
fn accelerations_radian_units_and_the_range() {
    let p = Project::parse(&with(
        serde_json::json!({"inclinometer": {"columns": {"ax": "gx", "ay": "gy", "az": "gz"}}}),
        None,
    ))
    .unwrap();
    let (st, rows) = read_incl(&p, "time,gx,gy,gz\n1,0.1,-0.2,9.7\n2,0,0,0\n");
    let n = (0.01f64 + 0.04 + 9.7 * 9.7).sqrt();
    assert_eq!(
        rows[0].reading,
        [
            (0.1 / n).asin().to_degrees(),
            (-0.2 / n).asin().to_degrees()
        ]
    );
    assert_eq!(
        st.rejections[0].reason.to_string(),
        "zero acceleration vector"
    );
    assert_eq!(st.rejections[0].column, "gx");
    for (unit, f) in [("rad", 1.0f64), ("mrad", 1e-3), ("urad", 1e-6)] {
        let p = Project::parse(&with(
            serde_json::json!({"inclinometer": {"angle_unit": unit}}),
            None,
        ))
        .unwrap();
        let (_, rows) = read_incl(&p, "time,pitch,roll\n1,0.0123,-0.0456\n");
        let want = [(0.0123 * f).to_degrees(), (-0.0456 * f).to_degrees()];
        for (got, want) in rows[0].reading.iter().zip(want) {
            assert!((got - want).abs() <= 1e-15 * want.abs(), "{unit}");
        }
    }
    // The range: default ±90°, or inclinometer.range_deg.
    let p = Project::parse(&base().to_string()).unwrap();
    let (st, _) = read_incl(
        &p,
        "time,pitch,roll\n1,99999,0\n2,0.5,-90\n3,0.5,-90.0001\n",
    );
    assert_eq!(st.accepted, 1);
    let r: Vec<(u64, &str, String)> = st
        .rejections
        .iter()
        .map(|r| (r.line, r.column.as_str(), r.reason.to_string()))
        .collect();
    assert_eq!(
        r,
        [
            (2, "pitch", "outside ±90°".into()),
            (4, "roll", "outside ±90°".into())
        ]
    );
    // Several bad fields: the first in header order is named.
    let (st, _) = read_incl(&p, "time,pitch,roll\n2,0,0\n1,99,0\n");
    assert_eq!(st.rejections[0].column, "time");
    let (st, _) = read_incl(&p, "pitch,time,roll\n0,2,0\n99,1,0\n");
    assert_eq!(
        (
            st.rejections[0].column.as_str(),
            st.rejections[0].reason.code()
        ),
        ("pitch", "outside-range")
    );
    let (st, _) = read_incl(&p, "time,roll,pitch\n1,0,0\n2,-91,95\n");
    assert_eq!(st.rejections[0].column, "roll");
    let (st, _) = read_incl(&p, "time,pitch,roll\n1,0,0\n2,-91,95\n");
    assert_eq!(st.rejections[0].column, "pitch");
    let mut j = base();
    j["inclinometer"]["range_deg"] = serde_json::json!(5);
    let p = Project::parse(&j.to_string()).unwrap();
    let (st, _) = read_incl(&p, "time,pitch,roll\n1,5,-5\n2,5.01,0\n");
    assert_eq!(
        (st.accepted, st.rejections[0].reason.to_string()),
        (1, "outside ±5°".to_string())
    );
    j["inclinometer"]["range_deg"] = serde_json::json!(-1);
    assert!(Project::parse(&j.to_string())
        .unwrap_err()
        .to_string()
        .contains("inclinometer.range_deg"));
}

#[test]
fn time_of_day_without_a_date_is_numeric_and_rolls_over() {
    let p = Project::parse(&with(
        serde_json::json!({"inclinometer": {"time": {"format": "%H:%M:%S%.f"}}}),
        None,
    ))
    .unwrap();
    // Back by more than 12 h: the next day; back by less (12:00 -> 00:00:01): an earlier
    // time, rejected.
    let (st, rows) = read_incl(
        &p,
        "time,pitch,roll\n23:59:59.5,0,0\n0:00:00,0,0\n12:00:00,0,0\n00:00:01,0,0\n23:00:00,0,0\n00:00:02,0,0\n",
    );
    assert_eq!((st.accepted, st.rejections[0].line), (5, 5));
    let t: Vec<i64> = rows.iter().map(|r| r.ns).collect();
    let s = 1_000_000_000i64;
    let d = 86_400 * s;
    assert_eq!(
        t,
        [
            86_399 * s + s / 2,
            d,
            d + 43_200 * s,
            d + 82_800 * s,
            2 * d + 2 * s
        ]
    );
    assert_eq!(st.kind.map(|k| k.as_str()), Some("numeric"));
}

#[test]
fn errors_before_reading_name_the_option() {
    let bad = |import: serde_json::Value, ts: Option<serde_json::Value>| {
        Project::parse(&with(import, ts)).unwrap_err().to_string()
    };
    let e = bad(
        serde_json::json!({"total_station": {"length_unit": "yd"}}),
        None,
    );
    assert!(
        e.contains("import.total_station.length_unit: unknown unit 'yd' (one of m, mm, ft, usft)"),
        "{e}"
    );
    let e = bad(
        serde_json::json!({"inclinometer": {"angle_unit": "grad"}}),
        None,
    );
    assert!(
        e.contains("import.inclinometer.angle_unit")
            && e.contains("deg, gon, rad, mrad, urad, dms"),
        "{e}"
    );
    let e = bad(
        serde_json::json!({"total_station": {"time": {"format": "%d/%m/%Y %H:%M:%Q"}}}),
        None,
    );
    assert!(
        e.contains("import.total_station.time.format") && e.contains("%Q"),
        "{e}"
    );
    let e = bad(
        serde_json::json!({"total_station": {"time": {"zone": "CET"}}}),
        None,
    );
    assert!(e.contains("import.total_station.time.zone"), "{e}");
    let e = bad(
        serde_json::json!({"total_station": {"columns": {"hz": "Hz", "v": "V", "sd": "SD"}}}),
        None,
    );
    assert!(e.contains("total_station.orientation_deg: required"), "{e}");
    let e = bad(
        serde_json::json!({"total_station": {"columns": {"hz": "Hz"}}}),
        None,
    );
    assert!(e.contains("map all of hz, v, sd"), "{e}");
    let e = bad(
        serde_json::json!({"total_station": {"header": false, "columns": {"x": "Northing"}}}),
        None,
    );
    assert!(
        e.contains("import.total_station.columns.time: without a header"),
        "{e}"
    );
    let e = bad(serde_json::json!({"total_station": {"colums": {}}}), None);
    assert!(e.contains("unknown field"), "{e}");
    // A mapped column the header lacks: named, with the header's columns.
    let p = with(
        serde_json::json!({"total_station": {"columns": {"x": "Northing", "y": "Easting"}}}),
        None,
    );
    let mut pl = Pipeline::from_project_json(&p, "ts.csv", "incl.csv").unwrap();
    let e = pl
        .push_total_station(b"Time;Point;North;Easting;z\n")
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "ts.csv:1: header has no 'Northing' column, mapped to x (its columns: Time, Point, North, Easting, z)"
    );
    // A pattern that matches no row: the first rows' texts.
    let p = with(
        serde_json::json!({"total_station": {"time": {"format": "%d.%m.%Y %H:%M:%S"}}}),
        None,
    );
    let mut pl = Pipeline::from_project_json(&p, "ts.csv", "incl.csv").unwrap();
    pl.push_total_station(
        b"time,point,x,y,z\n2025-09-16T07:45:10Z,P1,1,2,3\n2025-09-16T07:45:11Z,P2,1,2,3\n",
    )
    .unwrap();
    let e = pl.end_total_station().unwrap_err().to_string();
    assert_eq!(
        e,
        "ts.csv: the time format '%d.%m.%Y %H:%M:%S' matches no row (first times: '2025-09-16T07:45:10Z', '2025-09-16T07:45:11Z')"
    );
}

#[test]
fn joined_date_and_time_columns_name_the_first_in_rejections() {
    let p = Project::parse(&with(
        serde_json::json!({"total_station": {"columns": {"time": ["Datum", "Zeit"]},
            "time": {"format": "%d.%m.%Y %H:%M:%S", "zone": "+01:00"}}}),
        None,
    ))
    .unwrap();
    let (st, rows) = read_ts(
        &p,
        "Datum;Zeit;point;x;y;z\n16.09.2025;08:45:10;P1;1;2;3\n16.09.2025;25:00:00;P2;1;2;3\n;08:45:12;P3;1;2;3\n",
    )
    .unwrap();
    assert_eq!(rows[0].time.text, "2025-09-16T08:45:10+01:00");
    let r: Vec<(u64, &str, String)> = st
        .rejections
        .iter()
        .map(|r| (r.line, r.column.as_str(), r.reason.to_string()))
        .collect();
    assert_eq!(
        r,
        [
            (3, "Datum", "unparsable time '16.09.2025 25:00:00'".into()),
            (4, "Datum", "missing field time (empty)".into())
        ]
    );
}
