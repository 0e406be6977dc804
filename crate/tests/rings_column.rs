//! A `ring` column in the total-station log (read through the import mapping) names the rings
//! like a rings file does (`docs/steering.md` "Rings"): on the shared design-axis drive, a log
//! whose ring column carries the rings-file assignment (done here from the results' tail
//! chainages, by the rule (c_{k−1}, c_k]) gives the same ring table, in the CSV and in the
//! JSON export.

mod common;

use common::{col, table};

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn drive() -> PathBuf {
    common::shared().join("drives").join("design_axis")
}

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("rings_column_{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn solve(dir: &Path, project: &Path, ts: &Path, tag: &str, extra: &[&str]) -> Output {
    let d = drive();
    Command::new(env!("CARGO_BIN_EXE_shieldpose"))
        .arg("solve")
        .arg("--project")
        .arg(project)
        .arg("--total-station")
        .arg(ts)
        .arg("--inclinometer")
        .arg(d.join("incl.csv"))
        .arg("--design-axis")
        .arg(d.join("axis.xml"))
        .arg("--out")
        .arg(dir.join(format!("results_{tag}.csv")))
        .arg("--ring-table")
        .arg(dir.join(format!("rings_{tag}.csv")))
        .arg("--json")
        .arg(dir.join(format!("run_{tag}.json")))
        .args(extra)
        .output()
        .expect("run shieldpose")
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Seconds of an ISO time of the drive (all in one zone and day): compared, never printed.
fn secs(t: &str) -> f64 {
    let hms = &t[11..t.len() - 6];
    let p: Vec<f64> = hms.split(':').map(|x| x.parse().unwrap()).collect();
    p[0] * 3600.0 + p[1] * 60.0 + p[2]
}

const RING_LENGTH: f64 = 1.5;
const FIRST: f64 = 2004.0;
const RINGS: usize = 180;

fn ring_name(k: usize) -> String {
    format!("R{}", 500 + k)
}

#[test]
fn ring_column_gives_the_rings_file_table() {
    let dir = tmp("same");
    let d = drive();
    // Rings every 1.5 m from 2004 m cover the drive (tails 2006 … 2254.5 m).
    let mut rings = String::from("ring,chainage_m\n");
    for k in 0..RINGS {
        rings.push_str(&format!(
            "{},{}\n",
            ring_name(k),
            FIRST + RING_LENGTH * k as f64
        ));
    }
    let rings_path = dir.join("rings.csv");
    std::fs::write(&rings_path, &rings).unwrap();
    let pj = d.join("project.json");
    ok(&solve(
        &dir,
        &pj,
        &d.join("ts.csv"),
        "file",
        &["--rings", rings_path.to_str().unwrap()],
    ));
    let (rh, rrows) = table(&dir.join("results_file.csv"));
    let ch = col(&rh, "chainage_tail_m");
    // The rings-file assignment, done here: ring k holds tails in (c_{k-1}, c_k].
    let ring_of = |c: f64| {
        (0..RINGS).find(|&k| {
            let hi = FIRST + RING_LENGTH * k as f64;
            c > hi - RING_LENGTH && c <= hi
        })
    };
    let cycles: Vec<(f64, Option<usize>)> = rrows
        .iter()
        .map(|r| {
            let ring = (!r[ch].is_empty()).then(|| r[ch].parse().unwrap());
            (secs(&r[1]), ring.and_then(ring_of))
        })
        .collect();
    assert!(
        cycles.iter().all(|c| c.1.is_some()),
        "every cycle in a ring"
    );

    // The log with a `Ring No.` column, mapped to the `ring` role: a row's value is its
    // cycle's ring (the first cycle whose reference time, its last row's, is not before the
    // row), written only where it changes (an empty field carries the ring in progress on).
    let ts = std::fs::read_to_string(d.join("ts.csv")).unwrap();
    let mut out = String::new();
    let mut last: Option<usize> = None;
    let mut header_done = false;
    for line in ts.lines() {
        if line.starts_with('#') || line.trim().is_empty() {
            out.push_str(line);
            out.push('\n');
            continue;
        }
        if !header_done {
            header_done = true;
            out.push_str(line);
            out.push_str(",Ring No.\n");
            continue;
        }
        let t = secs(line.split(',').next().unwrap());
        let ring = cycles.iter().find(|c| c.0 >= t).and_then(|c| c.1);
        let field = if ring != last {
            ring.map(ring_name).unwrap_or_default()
        } else {
            String::new()
        };
        last = ring;
        out.push_str(&format!("{line},{field}\n"));
    }
    let ts_ring = dir.join("ts_ring.csv");
    std::fs::write(&ts_ring, out).unwrap();
    let mut project: Value = serde_json::from_str(&std::fs::read_to_string(&pj).unwrap()).unwrap();
    project["import"] = serde_json::json!({"total_station": {"columns": {"ring": "ring no."}}});
    let pj_ring = dir.join("project_ring.json");
    std::fs::write(&pj_ring, project.to_string()).unwrap();

    // Ring column only: the same rows as the rings file's rings that have cycles; the ring's
    // chainage is its last cycle's tail chainage.
    ok(&solve(&dir, &pj_ring, &ts_ring, "column", &[]));
    let (fh, frows) = table(&dir.join("rings_file.csv"));
    let (ch_, crows) = table(&dir.join("rings_column.csv"));
    assert_eq!(fh, ch_);
    assert_eq!(frows.len(), RINGS);
    let with_cycles: Vec<&Vec<String>> = frows.iter().filter(|r| r[2] != "0").collect();
    assert!(with_cycles.len() >= 50, "{} rings", with_cycles.len());
    assert_eq!(crows.len(), with_cycles.len());
    let c_ch = col(&fh, "chainage_m");
    for (a, b) in with_cycles.iter().zip(&crows) {
        for (i, name) in fh.iter().enumerate() {
            if i == c_ch {
                assert_eq!(b[i], b[col(&fh, "chainage_tail_m")], "ring {}", b[0]);
            } else {
                assert_eq!(a[i], b[i], "ring {} {name}", a[0]);
            }
        }
    }
    let total: usize = crows.iter().map(|r| r[2].parse::<usize>().unwrap()).sum();
    assert_eq!(total, rrows.len());

    // Both: the log's names, the file's chainages: the rings file's table exactly.
    ok(&solve(
        &dir,
        &pj_ring,
        &ts_ring,
        "both",
        &["--rings", rings_path.to_str().unwrap()],
    ));
    assert_eq!(
        std::fs::read_to_string(dir.join("rings_both.csv")).unwrap(),
        std::fs::read_to_string(dir.join("rings_file.csv")).unwrap()
    );

    // The JSON export's `rings` are the CSV's rows, key for key; its cycles carry `ring`.
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run_column.json")).unwrap())
            .unwrap();
    let jr = json["rings"].as_array().expect("rings array");
    assert_eq!(jr.len(), crows.len());
    for (j, r) in jr.iter().zip(&crows) {
        for (i, name) in ch_.iter().enumerate() {
            let v = &j[name.as_str()];
            let text = match v {
                Value::Null => String::new(),
                Value::String(s) => s.clone(),
                Value::Bool(b) => u8::from(*b).to_string(),
                Value::Number(n) => n.as_f64().unwrap().to_string(),
                _ => panic!("{name}: {v}"),
            };
            assert_eq!(text, r[i], "ring {} {name}", r[0]);
        }
    }
    let jc = json["cycles"].as_array().unwrap();
    for (c, want) in jc.iter().zip(&cycles) {
        assert_eq!(c["ring"].as_str(), want.1.map(ring_name).as_deref());
    }
    // Without a ring column, the cycles carry no `ring`.
    let plain: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run_file.json")).unwrap()).unwrap();
    assert!(plain["cycles"][0].get("ring").is_none());
}

#[test]
fn report_ring_table_en_and_zh() {
    use common::html::parse;
    let dir = tmp("report");
    let d = drive();
    let mut rings = String::from("ring,chainage_m\n");
    for k in 0..RINGS {
        rings.push_str(&format!(
            "{},{}\n",
            ring_name(k),
            FIRST + RING_LENGTH * k as f64
        ));
    }
    let rings_path = dir.join("rings.csv");
    std::fs::write(&rings_path, &rings).unwrap();
    for lang in ["en", "zh"] {
        let report = dir.join(format!("report_{lang}.html"));
        ok(&solve(
            &dir,
            &d.join("project.json"),
            &d.join("ts.csv"),
            lang,
            &[
                "--rings",
                rings_path.to_str().unwrap(),
                "--report",
                report.to_str().unwrap(),
                "--lang",
                lang,
            ],
        ));
        let (h, rows) = table(&dir.join(format!("rings_{lang}.csv")));
        let doc = parse(&std::fs::read_to_string(&report).unwrap());
        let tables = doc.all(&|e| e.name == "table" && e.has_class("rings"));
        assert_eq!(tables.len(), 1, "{lang}");
        let trs = tables[0].all(&|e| e.name == "tr");
        // Two header rows, then a row per ring of the CSV that has cycles, in its order; the
        // others are counted after the table.
        let rows: Vec<Vec<String>> = rows.into_iter().filter(|r| r[2] != "0").collect();
        assert_eq!(trs.len(), 2 + rows.len(), "{lang}");
        let empty = doc.all(&|e| e.name == "p" && e.has_class("empty-rings"));
        assert_eq!(empty.len(), 1, "{lang}");
        assert!(
            empty[0]
                .text()
                .contains(&format!("({}): R500", RINGS - rows.len())),
            "{}",
            empty[0].text()
        );
        let heading = doc.all(&|e| e.name == "h2" && (e.text() == "Rings" || e.text() == "管片环"));
        assert_eq!(heading.len(), 1, "{lang}");
        let tol: f64 = 50.0; // the drive's project: design_axis.tolerance_mm
        for (tr, r) in trs[2..].iter().zip(&rows) {
            let tds = tr.all(&|e| e.name == "td");
            assert_eq!(tds[0].text(), r[0]);
            assert!(tds[2].text().starts_with(&r[col(&h, "cycles")]));
            // Tail H/V and head H/V, rounded to 0.1 mm, bold beyond the tolerance.
            for (k, name) in [
                "hdev_tail_mm",
                "vdev_tail_mm",
                "hdev_head_mm",
                "vdev_head_mm",
            ]
            .iter()
            .enumerate()
            {
                let cell = tds[4 + k];
                let v = &r[col(&h, name)];
                if v.is_empty() {
                    assert_eq!(cell.text(), "–");
                } else {
                    let v: f64 = v.parse().unwrap();
                    assert_eq!(cell.text(), format!("{v:.1}"), "{name}");
                    assert_eq!(cell.has_class("over"), v.abs() > tol, "{name} {v}");
                }
            }
            assert_eq!(tds[8].text(), r[col(&h, "alarms")]);
        }
    }
}
