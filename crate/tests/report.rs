//! The HTML report (`Output::report_html`) for the shared paper example drive and a simulated
//! drive: self-contained, escaped, with the table rows, the SVG plots, the flagged observations
//! and the rejected input rows.

mod common;

use shieldpose::pipeline::{Output, Pipeline};

fn paper_output(project: &str) -> Output {
    let dir = common::shared().join("drives/paper_example");
    let read = |f: &str| std::fs::read(dir.join(f)).unwrap();
    let mut p = Pipeline::from_project_json(project, "ts.csv", "incl.csv").unwrap();
    p.push_total_station(&read("ts.csv")).unwrap();
    p.end_total_station().unwrap();
    p.push_inclinometer(&read("incl.csv")).unwrap();
    p.finish().unwrap()
}

fn paper_project() -> String {
    std::fs::read_to_string(common::shared().join("drives/paper_example/project.json")).unwrap()
}

#[test]
fn paper_example_report() {
    let html = paper_output(&paper_project()).report_html();
    assert!(html.starts_with("<!DOCTYPE html>"));
    // One row per cycle in the cycles table (plus the header rows of the other tables).
    let cycles_table = &html[html
        .find("<section class=\"cycles\">")
        .expect("cycles section")..];
    assert_eq!(cycles_table.matches("<tr class=").count(), 60);
    assert!(
        cycles_table.contains("<td>32</td>")
            && cycles_table.contains("<tr class=\"prism-excluded\">")
    );
    assert!(
        cycles_table.contains("<tr class=\"prisms-only\">"),
        "cycle 47"
    );
    assert!(html.contains("<span class=\"chip ok\""));
    // Calibration summary: L, beta, gamma0 of the paper (model.md §5).
    for s in ["6.88006 m", "0.058295°", "90.2249°", "P3"] {
        assert!(html.contains(s), "{s}");
    }
    // Six inline SVG plots with polylines, no external resources.
    assert_eq!(html.matches("<svg ").count(), 6);
    assert!(html.matches("<polyline ").count() >= 10);
    for bad in [
        "<script",
        "<link",
        "src=\"http",
        "href=\"http",
        "@import",
        "url(",
    ] {
        assert!(!html.contains(bad), "external resource or script: {bad}");
    }
    assert!(html.contains("@page{size:A4"));
    // The rejected rows as file:line:column: reason.
    for s in [
        "ts.csv:69:point: unknown prism &#39;P9&#39;",
        "incl.csv:4325:roll: non-finite value &#39;NaN&#39;",
        "incl.csv:12350:time: time",
    ] {
        assert!(
            html.contains(s) || html.contains(&s.replace("&#39;", "'")),
            "{s}"
        );
    }
    // The blunder's excluded prism is listed among the flagged observations.
    assert!(html.contains("excluded prism"));
    assert!(html.contains("<td class=\"l\">P2.x</td>"));
    // Inclinometer statistics.
    assert!(html.contains("Samples rejected (weight 0)") && html.contains("12647"));
}

#[test]
fn project_name_is_escaped() {
    let project = paper_project().replacen(
        "\"name\": \"Paper example",
        "\"name\": \"<b>Drive</b> & \\\"A\\\" Paper example",
        1,
    );
    let html = paper_output(&project).report_html();
    assert!(!html.contains("<b>Drive</b>"));
    assert!(
        html.contains("&lt;b&gt;Drive&lt;/b&gt; &amp; &quot;A&quot;")
            || html.contains("&lt;b&gt;Drive&lt;/b&gt; &amp; \"A\"")
    );
}

#[test]
fn month_scale_plots_are_reduced() {
    let cfg = shieldpose::simulate::SimConfig {
        cycles: 4000,
        blunders: 3,
        bad_rows: 3,
        dropouts: 0.01,
        ..Default::default()
    };
    let d = shieldpose::simulate::simulate_to_strings(&cfg).unwrap();
    let mut p = Pipeline::from_project_json(&d.project, "ts.csv", "incl.csv").unwrap();
    p.push_total_station(d.ts.as_bytes()).unwrap();
    p.end_total_station().unwrap();
    p.push_inclinometer(d.incl.as_bytes()).unwrap();
    let html = p.finish().unwrap().report_html();
    for poly in html.split("<polyline points=\"").skip(1) {
        let pts = poly[..poly.find('"').unwrap()].split(' ').count();
        assert!(pts <= 1600, "{pts} points in one polyline");
    }
    assert!(
        html.contains("days since the first cycle") || html.contains("hours since the first cycle")
    );
}
