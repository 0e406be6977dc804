//! The HTML report (formats.md 1.1 "HTML report"), parsed as HTML: the paper example and the
//! design-axis drive checked against their results and residuals CSV (written by another code
//! path), the χ² table, the trace identity Σ rᵢ = r; the Chinese report without English fixed
//! text; self-contained; a long run summarised within bounds.

mod common;

use common::html::{parse, Element};
use shieldpose::design_axis::DesignAxis;
use shieldpose::pipeline::{Lang, Output, Pipeline, ReportOptions, ReportSummary, RunSummary};
use std::collections::BTreeMap;

fn drive_output(name: &str, axis: bool) -> Output {
    let dir = common::shared().join("drives").join(name);
    let read = |f: &str| std::fs::read(dir.join(f)).unwrap();
    let project = String::from_utf8(read("project.json")).unwrap();
    let mut p = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").unwrap();
    if axis {
        let a = DesignAxis::parse(&read("axis.xml"), "axis.xml", None).unwrap();
        p.set_design_axis(a).unwrap();
    }
    p.push_total_station(&read("ts.csv")).unwrap();
    p.end_total_station().unwrap();
    p.push_inclinometer(&read("incl.csv")).unwrap();
    p.finish().unwrap()
}

fn paper_project() -> String {
    std::fs::read_to_string(common::shared().join("drives/paper_example/project.json")).unwrap()
}

/// A CSV as header + rows of fields.
fn csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let h = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (h, rows)
}

fn col<'a>(h: &[String], row: &'a [String], name: &str) -> &'a str {
    &row[h.iter().position(|c| c == name).unwrap()]
}

/// A printed number against the CSV's: within half a unit of the last printed decimal.
fn printed_close(what: &str, printed: &str, want: f64) {
    let got: f64 = printed
        .trim()
        .parse()
        .unwrap_or_else(|_| panic!("{what}: '{printed}'"));
    let dec = printed.trim().split('.').nth(1).map_or(0, str::len);
    let tol = 0.5 * 10f64.powi(-(dec as i32)) + 1e-9;
    assert!(
        (got - want).abs() <= tol,
        "{what}: printed {printed}, CSV {want}"
    );
}

fn self_contained(html: &str) {
    for bad in [
        "<script", "<link", "src=", "href=", "@import", "url(", "http://", "https://", "<iframe",
        "<img",
    ] {
        assert!(!html.contains(bad), "external resource or script: {bad}");
    }
}

fn rows_of<'a>(doc: &'a Element, table_class: &str) -> Vec<&'a Element> {
    let tables = doc.all(&|e| e.name == "table" && e.has_class(table_class));
    assert_eq!(tables.len(), 1, "{table_class} table");
    tables[0].all(&|e| e.name == "tr" && e.attr("data-cycle").is_some())
}

fn cell<'a>(row: &'a Element, col: &str) -> &'a Element {
    row.all(&|e| e.name == "td" && e.attr("data-col") == Some(col))
        .first()
        .copied()
        .unwrap_or_else(|| panic!("no {col} cell"))
}

#[test]
fn paper_example_report() {
    let out = drive_output("paper_example", false);
    let html = out.report_html();
    assert!(html.starts_with("<!DOCTYPE html>"));
    self_contained(&html);
    let doc = parse(&html);
    let rows = rows_of(&doc, "cycles");
    assert_eq!(rows.len(), 60);
    let row = |id: &str| {
        *rows
            .iter()
            .find(|r| r.attr("data-cycle") == Some(id))
            .unwrap()
    };
    assert!(row("32").has_class("prism-excluded") && cell(row("32"), "excluded").text() == "P2");
    assert!(row("47").has_class("prisms-only"));
    let text = doc.text();
    // Calibration summary: L, beta, gamma0 of the paper (model.md §5).
    for s in ["6.88006 m", "0.058295°", "90.2249°", "P3"] {
        assert!(text.contains(s), "{s}");
    }
    // Six time plots (no axis), inline SVG polylines.
    assert_eq!(doc.all(&|e| e.name == "svg").len(), 6);
    assert!(doc.all(&|e| e.name == "polyline").len() >= 10);
    assert!(html.contains("@page{size:A4") && html.contains("counter(page)"));
    // Every rejected row (file:line:column: reason), under a heading per reason.
    for s in [
        "ts.csv:69:point: unknown prism 'P9'",
        "incl.csv:4325:roll: non-finite value 'NaN'",
        "incl.csv:12350:time: time",
    ] {
        assert!(text.contains(s), "{s}");
    }
    let groups = doc.all(&|e| e.has_class("group"));
    assert_eq!(groups.len(), 3, "three reasons");
    // The blunder's excluded prism among the flagged observations.
    assert!(text.contains("excluded prism") && text.contains("P2.x"));
    assert!(text.contains("Samples rejected (weight 0)") && text.contains("12647"));
    // Every cycle with an observation of redundancy < 0.01 in the residuals CSV carries a
    // warning in the quality table, and no other.
    let (h, res) = csv(&out.residuals_csv());
    let mut low: Vec<&str> = res
        .iter()
        .filter(|r| {
            col(&h, r, "redundancy")
                .parse::<f64>()
                .is_ok_and(|v| v < 0.01)
        })
        .map(|r| col(&h, r, "cycle"))
        .collect();
    low.dedup();
    let warned: Vec<&str> = rows_of(&doc, "quality")
        .iter()
        .filter(|r| {
            r.all(&|e| e.has_class("warn"))
                .iter()
                .any(|e| e.text().contains('⚠'))
        })
        .map(|r| r.attr("data-cycle").unwrap())
        .collect();
    assert!(!low.is_empty());
    assert_eq!(warned, low);
}

#[test]
fn project_name_is_escaped() {
    let project = paper_project().replacen(
        "\"name\": \"Paper example",
        "\"name\": \"<b>Drive</b> & \\\"A\\\" Paper example",
        1,
    );
    let dir = common::shared().join("drives/paper_example");
    let mut p2 = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").unwrap();
    p2.push_total_station(&std::fs::read(dir.join("ts.csv")).unwrap())
        .unwrap();
    p2.end_total_station().unwrap();
    p2.push_inclinometer(&std::fs::read(dir.join("incl.csv")).unwrap())
        .unwrap();
    let html = p2.finish().unwrap().report_html();
    assert!(!html.contains("<b>Drive</b>"));
    assert!(html.contains("&lt;b&gt;Drive&lt;/b&gt; &amp; &quot;A&quot;"));
    // The page header's CSS string cannot end the style element or the string.
    let style = &html[html.find("<style>").unwrap()..html.find("</style>").unwrap()];
    assert!(!style.contains("<b>") && style.contains("\\3c b\\3e "));
}

#[test]
fn design_axis_report_holds_the_results_csv_numbers() {
    let out = drive_output("design_axis", true);
    let html = out.report_html_with(&ReportOptions {
        axis_file: Some("axis.xml".into()),
        ..Default::default()
    });
    self_contained(&html);
    let doc = parse(&html);
    let (h, results) = csv(&out.results_csv());
    let rows = rows_of(&doc, "cycles");
    assert_eq!(rows.len(), results.len());
    let mut alarms = 0;
    for (r, want) in rows.iter().zip(&results) {
        let id = col(&h, want, "cycle");
        assert_eq!(r.attr("data-cycle"), Some(id));
        for c in [
            "chainage_tail_m",
            "hdev_tail_mm",
            "vdev_tail_mm",
            "chainage_head_m",
            "hdev_head_mm",
            "vdev_head_mm",
        ] {
            let w: f64 = col(&h, want, c).parse().unwrap();
            printed_close(&format!("cycle {id} {c}"), &cell(r, c).text(), w);
        }
        let alarm = col(&h, want, "alarm") == "1";
        alarms += usize::from(alarm);
        assert_eq!(r.has_class("alarm"), alarm, "cycle {id}");
        assert_eq!(cell(r, "alarm").text().contains('⚠'), alarm, "cycle {id}");
        assert_eq!(
            cell(r, "alarm").attr("data-alarm"),
            Some(col(&h, want, "alarm"))
        );
    }
    assert_eq!(alarms, 7);
    let text = doc.text();
    assert!(text.contains("± 50 mm") && text.contains("axis.xml") && text.contains("7 / 60"));
    // Two deviation-along-chainage plots with the tolerance band on top of the six time plots.
    assert_eq!(doc.all(&|e| e.name == "svg").len(), 8);
    assert_eq!(
        doc.all(&|e| e.name == "rect" && e.has_class("band")).len(),
        2
    );

    // Quality per cycle against the residuals CSV: r = Σ redundancy numbers (trace of Q_v P),
    // σ0² = sigma0², the global test against the χ² table (α = 0.001: χ²₀.₀₀₀₅(5) = 0.158,
    // χ²₀.₉₉₉₅(5) = 22.105; r = 2: −2 ln(1 − p)).
    let (rh, res) = csv(&out.residuals_csv());
    let mut sum_r: BTreeMap<&str, f64> = BTreeMap::new();
    for r in &res {
        if let Ok(v) = col(&rh, r, "redundancy").parse::<f64>() {
            *sum_r.entry(col(&rh, r, "cycle")).or_default() += v;
        }
    }
    let q = rows_of(&doc, "quality");
    assert_eq!(q.len(), 60);
    for (row, want) in q.iter().zip(&results) {
        let id = col(&h, want, "cycle");
        let td: Vec<&Element> = row.all(&|e| e.name == "td");
        let r: f64 = td[1].text().parse().unwrap();
        assert!(
            (r - sum_r[id]).abs() < 1e-9,
            "cycle {id}: r {r} vs Σ {}",
            sum_r[id]
        );
        let s0: f64 = col(&h, want, "sigma0").parse().unwrap();
        printed_close(&format!("cycle {id} σ0²"), &td[2].text(), s0 * s0);
        let (lo, hi) = if r == 5.0 {
            (0.158 / 5.0, 22.105 / 5.0)
        } else {
            (-(1.0f64 - 0.0005).ln(), -(0.0005f64).ln())
        };
        assert!((s0 * s0 - lo).abs() > 2e-3 && (s0 * s0 - hi).abs() > 2e-3);
        let passed = lo <= s0 * s0 && s0 * s0 <= hi;
        let chip = td[3].text();
        assert_eq!(chip == "passed", passed, "cycle {id}: {chip}");
    }
    // Every observation of every cycle as in the residuals CSV (excluded prisms have no row).
    let detail: Vec<&Element> = doc
        .all(&|e| e.name == "table" && e.has_class("detail"))
        .into_iter()
        .flat_map(|t| t.all(&|e| e.name == "tr" && e.attr("data-obs").is_some()))
        .collect();
    let with_r: Vec<&Vec<String>> = res
        .iter()
        .filter(|r| !col(&rh, r, "redundancy").is_empty())
        .collect();
    assert_eq!(detail.len(), with_r.len());
    for (row, want) in detail.iter().zip(&with_r) {
        let what = format!(
            "{} {}",
            col(&rh, want, "cycle"),
            col(&rh, want, "observation")
        );
        assert_eq!(
            row.attr("data-cycle"),
            Some(col(&rh, want, "cycle")),
            "{what}"
        );
        assert_eq!(
            row.attr("data-obs"),
            Some(col(&rh, want, "observation")),
            "{what}"
        );
        for c in ["mdb", "ext_tail_mm", "ext_head_mm"] {
            let printed = cell(row, c).text();
            let w = col(&rh, want, c);
            if w.is_empty() {
                assert_eq!(printed, "–", "{what} {c}");
            } else {
                printed_close(
                    &format!("{what} {c}"),
                    printed.trim_end_matches('°'),
                    w.parse().unwrap(),
                );
            }
        }
    }
    // Per observation: the largest MDB and external reliability of the residuals CSV.
    let obs_rows: Vec<&Element> = doc
        .all(&|e| e.name == "table")
        .into_iter()
        .filter(|t| t.text().contains("MDB max (cycle)"))
        .flat_map(|t| t.all(&|e| e.name == "tr"))
        .skip(1)
        .collect();
    for name in ["P1.x", "P2.y", "P3.z", "incl.pitch"] {
        let row = obs_rows
            .iter()
            .find(|r| r.all(&|e| e.name == "td")[0].text() == name)
            .unwrap_or_else(|| panic!("{name} row"));
        let td: Vec<&Element> = row.all(&|e| e.name == "td");
        for (k, c) in [(7, "mdb"), (8, "ext_tail_mm"), (9, "ext_head_mm")] {
            let (best, cycle) = res
                .iter()
                .filter(|r| col(&rh, r, "observation") == name)
                .filter_map(|r| Some((col(&rh, r, c).parse::<f64>().ok()?, col(&rh, r, "cycle"))))
                .fold(
                    (f64::NEG_INFINITY, ""),
                    |a, b| if b.0 > a.0 { b } else { a },
                );
            let printed = td[k].text();
            let (v, at) = printed.split_once(' ').unwrap();
            printed_close(&format!("{name} {c}"), v, best);
            assert_eq!(at, format!("({cycle})"), "{name} {c}");
        }
    }
}

/// The ASCII words (2+ letters) of the page's text nodes.
fn words(doc: &Element) -> Vec<String> {
    let mut texts = Vec::new();
    doc.texts(&mut texts);
    texts
        .iter()
        .flat_map(|t| t.split(|c: char| !c.is_ascii_alphabetic()))
        .filter(|w| w.len() >= 2)
        .map(String::from)
        .collect()
}

#[test]
fn chinese_report_has_no_english_fixed_text() {
    let out = drive_output("design_axis", true);
    let opts = |lang| ReportOptions {
        lang,
        axis_file: Some("axis.xml".into()),
        axis_unit: None,
    };
    let zh = out.report_html_with(&opts(Lang::Zh));
    let en = out.report_html_with(&opts(Lang::En));
    self_contained(&zh);
    assert!(zh.contains("<html lang=\"zh-CN\">"));
    // Data may be English: the project file (its name, keys and values, also the defaults the
    // settings table shows), the file names, the alignment's name, the prism names, the CSV
    // column names the text refers to, names (ShieldPose, LandXML, ISO 8601, Pan & Fan, Baarda,
    // MDB, CSV), units.
    let data = format!(
        "{} {} {} ts.csv incl.csv axis.xml mdb ext_tail_mm ext_head_mm ShieldPose LandXML ISO \
         Pan Fan Baarda MDB CSV mm",
        serde_json::to_string(&out.project.json).unwrap(),
        out.design_axis.as_ref().unwrap().name,
        std::fs::read_to_string(common::shared().join("drives/design_axis/project.json")).unwrap(),
    );
    let allowed: Vec<&str> = data
        .split(|c: char| !c.is_ascii_alphabetic())
        .filter(|w| w.len() >= 2)
        .collect();
    let zh_doc = parse(&zh);
    let english: Vec<String> = words(&zh_doc)
        .into_iter()
        .filter(|w| !allowed.contains(&w.as_str()))
        .collect();
    assert!(english.is_empty(), "English in the zh report: {english:?}");
    // The check can fail: the English report is full of such words.
    let en_words: Vec<String> = words(&parse(&en))
        .into_iter()
        .filter(|w| !allowed.contains(&w.as_str()))
        .collect();
    assert!(en_words.len() > 200, "{}", en_words.len());
    for s in ["整体检验", "超限循环", "设计轴线", "误差椭圆", "第 "] {
        assert!(zh.contains(s), "{s}");
    }
}

#[test]
fn long_run_is_summarised_within_bounds() {
    // 86 400 cycles (a day at 1 s): the design-axis drive's cycles repeated under new ids.
    let out = drive_output("design_axis", true);
    let mut summary = ReportSummary::default();
    for k in 0..1440 {
        for c in &out.cycles {
            let mut c = c.clone();
            c.cycle = format!("{}", k * 60 + c.cycle.parse::<usize>().unwrap());
            summary.push(&c);
        }
    }
    let run = RunSummary {
        project: out.project.clone(),
        total_station: out.total_station.clone(),
        inclinometer: out.inclinometer.clone(),
        design_axis: out.design_axis.clone(),
        cycles: summary.cycles.len(),
        by_status: BTreeMap::new(),
        errors: Vec::new(),
        report: Some(summary),
        rings: None,
    };
    let html = run.report_html().unwrap();
    assert!(html.len() < 40_000_000, "{} bytes", html.len());
    let doc = parse(&html);
    let text = doc.text();
    assert!(
        text.contains("This run has 86400 cycles"),
        "the report says it summarises"
    );
    let listed = rows_of(&doc, "cycles");
    assert_eq!(
        listed.len(),
        500,
        "the cycles that need attention, at most 500"
    );
    // The alarm cycles come in full: 19 is the first.
    assert_eq!(
        listed[0].attr("data-cycle"),
        Some("1"),
        "every cycle has unchecked pitch"
    );
    let alarm_rows = listed.iter().filter(|r| r.has_class("alarm")).count();
    assert!(alarm_rows >= 7 * 8, "{alarm_rows}");
}

#[test]
fn cli_writes_the_chinese_report() {
    let exe = env!("CARGO_BIN_EXE_shieldpose");
    let d = common::shared().join("drives/design_axis");
    let tmp = std::env::temp_dir().join(format!("shieldpose-report-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let run = |lang: &str, html: &std::path::Path| {
        std::process::Command::new(exe)
            .current_dir(&d)
            .args([
                "solve",
                "--project",
                "project.json",
                "--total-station",
                "ts.csv",
            ])
            .args([
                "--inclinometer",
                "incl.csv",
                "--design-axis",
                "axis.xml",
                "--out",
            ])
            .arg(tmp.join("results.csv"))
            .arg("--report")
            .arg(html)
            .args(["--lang", lang])
            .output()
            .unwrap()
    };
    let zh = tmp.join("zh.html");
    let o = run("zh", &zh);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(&zh).unwrap();
    let doc = parse(&html);
    assert!(html.contains("<html lang=\"zh-CN\">"));
    let text = doc.text();
    assert!(text.contains("axis.xml") && text.contains("超限循环") && text.contains("7 / 60"));
    // An unknown language is a usage error.
    let o = run("fr", &tmp.join("fr.html"));
    assert_eq!(o.status.code(), Some(2));
    assert!(!tmp.join("fr.html").exists());
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn mixed_formats_report_error_cycle_and_groups() {
    let out = drive_output("mixed_formats", false);
    let html = out.report_html();
    self_contained(&html);
    let doc = parse(&html);
    let rows = rows_of(&doc, "cycles");
    assert_eq!(rows.len(), 80);
    let e = rows
        .iter()
        .find(|r| r.attr("data-cycle") == Some("59"))
        .unwrap();
    assert!(e.has_class("error") && e.text().contains("no usable inclinometer"));
    // Four rejected rows, four reasons (the two "missing field" ones differ).
    assert_eq!(doc.all(&|g| g.has_class("group")).len(), 4);
    // The flagged inclinometer pitch of cycle 37 (README: w = −3.72) is listed with its MDB.
    let flagged: Vec<&Element> = doc
        .all(&|t| t.name == "tr")
        .into_iter()
        .filter(|r| {
            let td = r.all(&|c| c.name == "td");
            td.len() > 3 && td[0].text() == "37" && td[2].text() == "incl.pitch"
        })
        .collect();
    assert!(!flagged.is_empty(), "cycle 37 incl.pitch flagged");
    assert!(flagged[0].text().contains("-3.72"));
}

/// Issue 11/12: the core's own messages (rejected rows, failed cycles) in the zh report come from
/// the message catalogue: no English word is left but data (the project file, file names, the
/// rejected rows' values and field names) and the fixed names of the other zh test.
#[test]
fn chinese_report_translates_rejections_and_failed_cycles() {
    use shieldpose::messages::{Lang as MsgLang, Param};
    let out = drive_output("mixed_formats", false);
    let zh = out.report_html_with(&ReportOptions {
        lang: Lang::Zh,
        axis_file: None,
        axis_unit: None,
    });
    let rejections: Vec<_> = [&out.total_station, &out.inclinometer]
        .into_iter()
        .flat_map(|f| f.rejections.iter())
        .collect();
    assert_eq!(rejections.len(), 4);
    let mut data = format!(
        "{} {} ts.csv incl.csv mdb ext_tail_mm ext_head_mm ShieldPose LandXML ISO Pan Fan Baarda MDB CSV mm",
        serde_json::to_string(&out.project.json).unwrap(),
        std::fs::read_to_string(common::shared().join("drives/mixed_formats/project.json"))
            .unwrap(),
    );
    for r in &rejections {
        // the row as the zh report lists it, and its values as data
        let m = r.reason.message();
        assert!(
            zh.contains(&m.render(MsgLang::Zh)),
            "{}",
            m.render(MsgLang::Zh)
        );
        assert_ne!(m.render(MsgLang::Zh), r.reason.to_string());
        for p in m.params.values() {
            if let Param::Text(t) = p {
                data.push(' ');
                data.push_str(t);
            }
        }
        data.push(' ');
        data.push_str(&r.column);
    }
    // cycle 59 failed: "2 prism(s) and no usable inclinometer samples" in Chinese
    assert!(zh.contains("2 个棱镜且没有可用的倾斜仪样本"));
    assert!(!zh.contains("no usable inclinometer"));
    let allowed: Vec<&str> = data
        .split(|c: char| !c.is_ascii_alphabetic())
        .filter(|w| w.len() >= 2)
        .collect();
    let english: Vec<String> = words(&parse(&zh))
        .into_iter()
        .filter(|w| !allowed.contains(&w.as_str()))
        .collect();
    assert!(english.is_empty(), "English in the zh report: {english:?}");
}
