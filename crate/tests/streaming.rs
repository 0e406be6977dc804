//! Streaming runs (`Pipeline::stream` + `finish_streaming`) against collecting runs (`finish`):
//! the results CSV, residuals CSV, stderr text, JSON export and HTML report are byte-identical
//! on the shared drives, whatever the chunking and with or without the solver thread; and
//! `keep_samples` puts the samples and final robust weights into the JSON export within the
//! budget.

use shieldpose::design_axis::DesignAxis;
use shieldpose::pipeline::{Output, Pipeline, RunSummary, StreamOutputs};
mod common;

use common::{drive_file as drive, Buf};

fn pipeline(name: &str, axis: bool, keep: Option<usize>) -> Pipeline {
    let project = String::from_utf8(drive(name, "project.json")).unwrap();
    let mut p = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").unwrap();
    if axis {
        p.set_design_axis(DesignAxis::parse(&drive(name, "axis.xml"), "axis.xml", None).unwrap())
            .unwrap();
    }
    if let Some(k) = keep {
        p.keep_samples(k).unwrap();
    }
    p
}

fn feed(p: &mut Pipeline, name: &str, chunk: usize) {
    for c in drive(name, "ts.csv").chunks(chunk) {
        p.push_total_station(c).unwrap();
    }
    p.end_total_station().unwrap();
    for c in drive(name, "incl.csv").chunks(chunk) {
        p.push_inclinometer(c).unwrap();
    }
}

fn collect(name: &str, axis: bool, keep: Option<usize>) -> Output {
    let mut p = pipeline(name, axis, keep);
    feed(&mut p, name, 1 << 16);
    p.finish().unwrap()
}

struct Streamed {
    results: String,
    residuals: String,
    json: String,
    summary: RunSummary,
}

fn stream(name: &str, axis: bool, keep: Option<usize>, chunk: usize, thread: bool) -> Streamed {
    let mut p = pipeline(name, axis, keep);
    let (r, rr, j) = (Buf::default(), Buf::default(), Buf::default());
    p.stream(StreamOutputs {
        results: Some(Box::new(r.clone())),
        residuals: Some(Box::new(rr.clone())),
        json_cycles: Some(Box::new(j.clone())),
        report: true,
    })
    .unwrap();
    p.solve_on_thread(thread);
    feed(&mut p, name, chunk);
    let summary = p.finish_streaming().unwrap();
    let cycles = j.0.lock().unwrap().clone();
    let mut json = Vec::new();
    summary
        .write_json(&mut cycles.as_slice(), &mut json)
        .unwrap();
    Streamed {
        results: r.text(),
        residuals: rr.text(),
        json: String::from_utf8(json).unwrap(),
        summary,
    }
}

#[test]
fn streaming_equals_collecting() {
    for (name, axis) in [
        ("paper_example", false),
        ("mixed_formats", false),
        ("design_axis", true),
        ("design_axis", false),
    ] {
        let want = collect(name, axis, None);
        for (chunk, thread) in [
            (1 << 16, true),
            (1 << 16, false),
            (977, true),
            (1 << 20, false),
        ] {
            let got = stream(name, axis, None, chunk, thread);
            let at = format!("{name} axis={axis} chunk={chunk} thread={thread}");
            assert_eq!(got.results, want.results_csv(), "{at}");
            assert_eq!(got.residuals, want.residuals_csv(), "{at}");
            assert_eq!(got.summary.stderr_text(), want.stderr_text(), "{at}");
            assert_eq!(got.json, want.json(), "{at}");
            assert_eq!(
                got.summary.report_html().as_deref(),
                Some(want.report_html().as_str()),
                "{at}"
            );
            assert_eq!(got.summary.cycles, want.cycles.len(), "{at}");
        }
    }
}

#[test]
fn streaming_requires_its_own_finish() {
    let mut p = pipeline("paper_example", false, None);
    p.stream(StreamOutputs::default()).unwrap();
    feed(&mut p, "paper_example", 1 << 16);
    assert!(p.finish().is_err());
    let mut p = pipeline("paper_example", false, None);
    feed(&mut p, "paper_example", 1 << 16);
    assert!(p.finish_streaming().is_err());
}

/// Per cycle of the JSON export: `(incl_samples, samples_deg length, weights length)`.
fn kept(json: &str) -> Vec<(usize, Option<usize>, Option<usize>)> {
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    v["cycles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let r = &c["solved"]["robust"];
            let len = |k: &str| r.get(k).and_then(|x| x.as_array()).map(Vec::len);
            if let Some(s) = r.get("samples_deg").and_then(|x| x.as_array()) {
                assert!(s.iter().all(|p| p
                    .as_array()
                    .is_some_and(|p| p.len() == 2 && p.iter().all(|x| x.is_f64()))));
                let w = r["weights"].as_array().unwrap();
                assert!(
                    w.iter()
                        .all(|x| x.as_f64().is_some_and(|w| (0.0..=1.0 + 1e-12).contains(&w))),
                    "weights in [0, 1]"
                );
            }
            (
                c["incl_samples"].as_u64().unwrap() as usize,
                len("samples_deg"),
                len("weights"),
            )
        })
        .collect()
}

#[test]
fn keep_samples_within_the_budget() {
    // Off by default: no cycle has the keys.
    let plain = collect("paper_example", false, None);
    assert!(kept(&plain.json())
        .iter()
        .all(|k| k.1.is_none() && k.2.is_none()));
    for max in [0, 500, 3000, usize::MAX] {
        let out = collect("paper_example", false, Some(max));
        let k = kept(&out.json());
        let mut total = 0;
        let mut stopped = false;
        for (i, &(n, s, w)) in k.iter().enumerate() {
            assert_eq!(s, w, "cycle {i}: as many weights as samples");
            match s {
                Some(len) => {
                    assert!(
                        !stopped,
                        "max {max}: cycle {i} keeps samples after a cycle that did not"
                    );
                    assert_eq!(len, n, "cycle {i}: every sample of the window");
                    total += len;
                }
                None if out.cycles[i].outcome_has_robust() => stopped = true,
                None => {}
            }
        }
        assert!(total <= max, "max {max}: kept {total}");
        if max == usize::MAX {
            assert!(!stopped && total > 0);
        }
        if max == 0 {
            assert_eq!(total, 0);
        }
        // The rest of the export is unchanged, and the CSVs too.
        assert_eq!(out.results_csv(), plain.results_csv());
        assert_eq!(out.residuals_csv(), plain.residuals_csv());
        let strip = |j: &str| {
            let mut v: serde_json::Value = serde_json::from_str(j).unwrap();
            for c in v["cycles"].as_array_mut().unwrap() {
                if let Some(r) = c["solved"]["robust"].as_object_mut() {
                    r.remove("samples_deg");
                    r.remove("weights");
                }
            }
            v
        };
        assert_eq!(strip(&out.json()), strip(&plain.json()));
        // Streaming gives the same export.
        assert_eq!(
            stream("paper_example", false, Some(max), 4096, true).json,
            out.json(),
            "max {max}"
        );
    }
}

trait HasRobust {
    fn outcome_has_robust(&self) -> bool;
}

impl HasRobust for shieldpose::pipeline::CycleResult {
    fn outcome_has_robust(&self) -> bool {
        matches!(&self.outcome, shieldpose::pipeline::Outcome::Solved(s) if s.robust.is_some())
    }
}
