//! The typed results (`ResultTable`, filled by a `TableObserver`) against the results and
//! residuals CSV of the same run (formats.md "Results CSV", "Residuals CSV"; the CSVs are checked
//! against the shared drives' expected files by drives.rs) and against those expected files:
//! every numeric field equal (an empty field is NaN), the text fields equal, the residual rows
//! per cycle in order; the kept samples go to the table but not into the JSON export with
//! `samples_in_json(false)`.

use shieldpose::design_axis::DesignAxis;
use shieldpose::pipeline::{
    Pipeline, ResultTable, StreamOutputs, TableObserver, RESIDUAL_F64, STATUS_ERROR, STATUS_OK,
};
mod common;

use common::{drive_file as drive, Buf};

struct Run {
    table: ResultTable,
    results: String,
    residuals: String,
    json: String,
}

fn run(name: &str, axis: bool, samples_in_json: bool) -> Run {
    let project = String::from_utf8(drive(name, "project.json")).unwrap();
    let mut p = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").unwrap();
    if axis {
        p.set_design_axis(DesignAxis::parse(&drive(name, "axis.xml"), "axis.xml", None).unwrap())
            .unwrap();
    }
    let (r, res, js) = (Buf::default(), Buf::default(), Buf::default());
    p.stream(StreamOutputs {
        results: Some(Box::new(r.clone())),
        residuals: Some(Box::new(res.clone())),
        json_cycles: Some(Box::new(js.clone())),
        report: false,
    })
    .unwrap();
    let table = TableObserver::default();
    p.observe(Box::new(table.clone())).unwrap();
    p.keep_samples(1_000_000).unwrap();
    p.samples_in_json(samples_in_json).unwrap();
    p.push_total_station(&drive(name, "ts.csv")).unwrap();
    p.end_total_station().unwrap();
    for c in drive(name, "incl.csv").chunks(7000) {
        p.push_inclinometer(c).unwrap();
    }
    p.finish_streaming().unwrap();
    let table = table.0.lock().unwrap().clone();
    Run {
        table,
        results: r.text(),
        residuals: res.text(),
        json: js.text(),
    }
}

fn read_csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut rd = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header = rd.headers().unwrap().iter().map(String::from).collect();
    let rows = rd
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

/// A CSV field as the table holds it: NaN for empty.
fn num(s: &str) -> f64 {
    if s.is_empty() {
        f64::NAN
    } else {
        s.parse().unwrap_or_else(|_| panic!("not a number: {s}"))
    }
}

fn same(what: &str, got: f64, want: f64) {
    assert!(
        got == want || (got.is_nan() && want.is_nan()),
        "{what}: {got} != {want}"
    );
}

fn check_against_csv(r: &Run) {
    let t = &r.table;
    let (header, rows) = read_csv(&r.results);
    assert_eq!(t.len(), rows.len());
    for (i, row) in rows.iter().enumerate() {
        for (h, f) in header.iter().zip(row) {
            match h.as_str() {
                "cycle" => assert_eq!(&t.cycle[i], f),
                "time" => assert_eq!(&t.time[i], f),
                "status" => assert_eq!(&t.status[i], f),
                "excluded" => assert_eq!(&t.excluded[i], f),
                name => same(
                    &format!("cycle {} {name}", t.cycle[i]),
                    t.column(name).unwrap_or_else(|| panic!("no column {name}"))[i],
                    num(f),
                ),
            }
        }
        let code = t.status_code[i];
        assert_eq!(code == STATUS_OK, row[2] == "ok");
        assert_eq!(code == STATUS_ERROR, row[2].starts_with("error"));
    }
    // residual rows: cycle i's slice equals the CSV's rows of that cycle, in order
    let (rh, rrows) = read_csv(&r.residuals);
    let col = |n: &str| rh.iter().position(|h| h == n).unwrap();
    let mut k = 0;
    for i in 0..t.len() {
        let (a, b) = (
            t.residual_start[i] as usize,
            t.residual_start[i + 1] as usize,
        );
        for j in a..b {
            let row = &rrows[k];
            k += 1;
            assert_eq!(row[0], t.cycle[i]);
            assert_eq!(
                row[col("observation")],
                t.names[t.residual_observation[j] as usize]
            );
            assert_eq!(row[col("unit")], t.names[t.residual_unit[j] as usize]);
            assert_eq!(row[col("flagged")], t.residual_flagged[j].to_string());
            for n in RESIDUAL_F64 {
                same(
                    &format!("residual {j} {n}"),
                    t.residual_column(n).unwrap()[j],
                    num(&row[col(n)]),
                );
            }
        }
    }
    assert_eq!(k, rrows.len(), "every residual row is in the table");
}

#[test]
fn table_equals_the_csvs_of_the_run() {
    for (name, axis) in [
        ("paper_example", false),
        ("mixed_formats", false),
        ("design_axis", true),
    ] {
        let r = run(name, axis, false);
        assert!(!r.table.is_empty(), "{name}");
        check_against_csv(&r);
    }
}

#[test]
fn table_against_the_expected_files() {
    let r = run("design_axis", true, false);
    let (header, rows) =
        read_csv(&String::from_utf8(drive("design_axis", "expected.csv")).unwrap());
    assert_eq!(r.table.len(), rows.len());
    let c = |n: &str| header.iter().position(|h| h == n).unwrap();
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(r.table.cycle[i], row[c("cycle")]);
        for (n, tol) in [
            ("pitch_deg", 1e-7),
            ("yaw_deg", 1e-7),
            ("hdev_tail_mm", 1e-3),
        ] {
            let (got, want) = (r.table.column(n).unwrap()[i], num(&row[c(n)]));
            assert!(
                (got - want).abs() <= tol,
                "{n} of cycle {i}: {got} vs {want}"
            );
        }
        let alarm = r.table.column("alarm").unwrap()[i];
        assert_eq!(alarm, num(&row[c("alarm")]), "alarm of cycle {i}");
    }
    // t_s: the ISO time with its offset as epoch seconds; cycle 1 is 2025-11-03T15:05:18.45+02:00
    // = 13:05:18.45 UTC; days from 1970-01-01 to 2025-11-03: 20395.
    let t0 = r.table.column("t_s").unwrap()[0];
    assert_eq!(r.table.time[0], "2025-11-03T15:05:18.45+02:00");
    let want = 20395.0 * 86400.0 + 13.0 * 3600.0 + 5.0 * 60.0 + 18.45;
    assert!((t0 - want).abs() < 1e-6, "{t0} vs {want}");
}

#[test]
fn kept_samples_go_to_the_table_and_only_optionally_to_the_json() {
    let typed_only = run("paper_example", false, false);
    assert!(!typed_only.json.contains("samples_deg"));
    let both = run("paper_example", false, true);
    assert!(both.json.contains("samples_deg"));
    // the same samples either way (NaN-free columns: compared exactly)
    assert_eq!(typed_only.table.sample_start, both.table.sample_start);
    assert_eq!(typed_only.table.samples_deg, both.table.samples_deg);
    assert_eq!(typed_only.table.sample_weights, both.table.sample_weights);
    let t = &typed_only.table;
    let kept = t.column("kept_samples").unwrap();
    let n = t.column("incl_samples").unwrap();
    for i in 0..t.len() {
        let k = (t.sample_start[i + 1] - t.sample_start[i]) as f64;
        assert_eq!(k, kept[i]);
        if t.status_code[i] != STATUS_ERROR && kept[i] > 0.0 {
            // every sample of the window was kept (the budget is large): as many as incl_samples
            assert_eq!(k, n[i], "cycle {}", t.cycle[i]);
        }
    }
    assert_eq!(t.samples_deg.len(), 2 * t.sample_weights.len());
    // the first cycle's samples and weights are the JSON export's samples_deg / weights
    let json: serde_json::Value = serde_json::from_str(&format!("[{}]", both.json)).unwrap();
    let s0 = &json[0]["solved"]["robust"];
    let samples = s0["samples_deg"].as_array().unwrap();
    let w = s0["weights"].as_array().unwrap();
    let (a, b) = (t.sample_start[0] as usize, t.sample_start[1] as usize);
    assert_eq!(samples.len(), b - a);
    for (j, s) in samples.iter().enumerate() {
        assert_eq!(t.samples_deg[2 * (a + j)], s[0].as_f64().unwrap());
        assert_eq!(t.samples_deg[2 * (a + j) + 1], s[1].as_f64().unwrap());
        assert_eq!(t.sample_weights[a + j], w[j].as_f64().unwrap());
    }
}

/// The JSON export's envelope around its cycle objects gives `write_json`'s document (the app
/// passes the cycle objects on as they come and puts them between head and tail), also for a
/// run without cycles.
#[test]
fn json_envelope_around_the_cycles_is_the_document() {
    for (name, ts) in [("paper_example", true), ("paper_example", false)] {
        let project = String::from_utf8(drive(name, "project.json")).unwrap();
        let mut p = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").unwrap();
        let js = Buf::default();
        p.stream(StreamOutputs {
            json_cycles: Some(Box::new(js.clone())),
            ..Default::default()
        })
        .unwrap();
        // without total-station rows there is no cycle
        let ts_bytes = if ts {
            drive(name, "ts.csv")
        } else {
            b"time,point,x,y,z\n".to_vec()
        };
        p.push_total_station(&ts_bytes).unwrap();
        p.end_total_station().unwrap();
        p.push_inclinometer(&drive(name, "incl.csv")).unwrap();
        let s = p.finish_streaming().unwrap();
        let cycles = js.text();
        let mut doc = Vec::new();
        s.write_json(&mut cycles.as_bytes(), &mut doc).unwrap();
        let (head, tail) = s.json_envelope();
        assert_eq!(format!("{head}{cycles}{tail}").as_bytes(), doc.as_slice());
        let v: serde_json::Value = serde_json::from_slice(&doc).unwrap();
        assert_eq!(v["cycles"].as_array().unwrap().len(), s.cycles);
        assert_eq!(s.cycles > 0, ts);
    }
}
