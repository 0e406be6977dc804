//! End-to-end: the three shared drives (`../shared/drives/`) through the library pipeline (in
//! several chunk sizes) and through the `shieldpose solve` binary, compared with their
//! expected files by the rules of `drives/README.md`.

mod common;

use shieldpose::design_axis::DesignAxis;
use shieldpose::pipeline::Pipeline;
use std::path::{Path, PathBuf};
use std::process::Command;

const DRIVES: [&str; 3] = ["paper_example", "mixed_formats", "design_axis"];

fn drive(name: &str) -> PathBuf {
    let d = common::shared().join("drives").join(name);
    assert!(
        d.join("expected.csv").is_file(),
        "drive {} missing",
        d.display()
    );
    d
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    let head = r
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    let rows = r
        .records()
        .map(|x| x.expect("record").iter().map(String::from).collect())
        .collect();
    (head, rows)
}

fn num(what: &str, s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|_| panic!("{what}: not a number '{s}'"))
}

/// Compares a field: both empty, or both numbers within `tol` (absolute, or relative if `rel`).
fn close_field(what: &str, got: &str, want: &str, tol: f64, rel: bool) {
    if want.is_empty() || got.is_empty() {
        assert_eq!(got, want, "{what}: empty fields must stay empty");
        return;
    }
    let (g, w) = (num(what, got), num(what, want));
    let t = if rel { tol * w.abs() } else { tol };
    assert!(
        (g - w).abs() <= t,
        "{what}: got {g}, want {w}, diff {:e} > {t:e}",
        (g - w).abs()
    );
}

/// Compares the results CSV: the 24 formats.md columns, and the 11 design-axis columns when
/// `got` has them (then `want` must have them too).
fn compare_results(drive: &str, got: &str, want: &str) {
    compare_results_within(drive, got, want, [0.0; 3])
}

/// As `compare_results`, with `extra` = (chainage m, hdev mm, vdev mm) added to the README
/// tolerances of the design-axis columns (the chord error of a point-table axis).
fn compare_results_within(drive: &str, got: &str, want: &str, extra: [f64; 3]) {
    let (gh, g) = table(got);
    let (wh, w) = table(want);
    // Without a design axis only the 24 formats.md columns exist.
    assert!(
        gh.len() == 24 || gh.len() == 35,
        "{drive}: {} results columns",
        gh.len()
    );
    assert_eq!(gh[..], wh[..gh.len()], "{drive}: results columns");
    assert_eq!(g.len(), w.len(), "{drive}: results rows");
    for (i, (gr, wr)) in g.iter().zip(&w).enumerate() {
        for (c, name) in gh.iter().enumerate() {
            let what = format!("{drive} results row {} {name}", i + 1);
            let (gf, wf) = (gr[c].as_str(), wr[c].as_str());
            match name.as_str() {
                "status" if wf.starts_with("error: ") => {
                    assert!(gf.starts_with("error: "), "{what}: {gf} vs {wf}")
                }
                "cycle" | "time" | "status" | "prisms" | "excluded" | "incl_samples"
                | "incl_rejected" | "flagged" | "alarm" => {
                    assert_eq!(gf, wf, "{what}")
                }
                n if n.starts_with("chainage_") => {
                    close_field(&what, gf, wf, 1e-6 + extra[0], false)
                }
                n if n.starts_with("hdev_") => close_field(&what, gf, wf, 1e-3 + extra[1], false),
                n if n.starts_with("vdev_") => close_field(&what, gf, wf, 1e-3 + extra[2], false),
                n if n.starts_with("tail_") || n.starts_with("head_") => {
                    close_field(&what, gf, wf, 1e-6, false)
                }
                "pitch_deg" | "roll_deg" | "yaw_deg" => close_field(&what, gf, wf, 1e-7, false),
                n if n.starts_with("sd_") => close_field(&what, gf, wf, 0.01, true),
                "sigma0" => close_field(&what, gf, wf, 1e-4, true),
                other => panic!("unexpected column {other}"),
            }
        }
    }
}

/// Compares the residuals CSV with `expected_residuals.csv` on its (version-1) columns; the
/// columns that follow them (formats.md: "more may follow") are compared by
/// [`compare_reliability`].
fn compare_residuals(drive: &str, got: &str, want: &str) {
    let (gh, g) = table(got);
    let (wh, w) = table(want);
    assert_eq!(gh[..wh.len()], wh[..], "{drive}: residual columns");
    assert_eq!(g.len(), w.len(), "{drive}: residual rows");
    for (i, (gr, wr)) in g.iter().zip(&w).enumerate() {
        let what = format!("{drive} residuals row {} ({} {})", i + 1, wr[0], wr[1]);
        assert_eq!(gr[..3], wr[..3], "{what}: cycle, observation, unit");
        assert_eq!(gr[6], wr[6], "{what}: flagged");
        let tol = if wr[2] == "deg" { 1e-7 } else { 1e-4 };
        close_field(&format!("{what} residual"), &gr[3], &wr[3], tol, false);
        close_field(&format!("{what} w"), &gr[4], &wr[4], 1e-4, false);
        close_field(&format!("{what} redundancy"), &gr[5], &wr[5], 1e-6, false);
    }
}

/// Compares the 1.1 columns `mdb,ext_tail_mm,ext_head_mm` (after `flagged`) with
/// `expected_reliability.csv`, keyed by cycle and observation, 1e-4 relative (README), empty
/// where empty.
fn compare_reliability(drive: &str, got: &str, want: &str) {
    let (gh, g) = table(got);
    let (wh, w) = table(want);
    assert_eq!(
        gh[6..10],
        ["flagged", "mdb", "ext_tail_mm", "ext_head_mm"],
        "{drive}: residual columns"
    );
    assert_eq!(
        wh,
        ["cycle", "observation", "mdb", "ext_tail_mm", "ext_head_mm"]
    );
    assert_eq!(g.len(), w.len(), "{drive}: reliability rows");
    for (gr, wr) in g.iter().zip(&w) {
        assert_eq!(gr[..2], wr[..2], "{drive}: reliability keys");
        for k in 0..3 {
            let what = format!("{drive} {} {} {}", wr[0], wr[1], wh[2 + k]);
            close_field(&what, &gr[7 + k], &wr[2 + k], 1e-4, true);
            if let Some(dot) = gr[7 + k].find('.') {
                assert!(gr[7 + k].len() - dot > 4, "{what}: at least 4 decimals");
            }
        }
    }
}

/// The prefix that must match exactly: `PATH:LINE:COLUMN:` or `cycle ID:`; summaries whole.
fn stderr_key(line: &str) -> String {
    if line.starts_with("cycle ") {
        return line[..line.find(':').map_or(line.len(), |i| i + 1)].to_string();
    }
    if line.contains(" rows read, ") {
        return line.to_string();
    }
    line.splitn(4, ':').take(3).collect::<Vec<_>>().join(":") + ":"
}

fn compare_stderr(drive: &str, got: &str, want: &str) {
    let g: Vec<String> = got.lines().map(stderr_key).collect();
    let w: Vec<String> = want.lines().map(stderr_key).collect();
    assert_eq!(g, w, "{drive}: stderr");
}

fn run_library(name: &str, chunk: usize) -> shieldpose::pipeline::Output {
    run_library_with_axis(name, chunk, None)
}

fn run_library_with_axis(
    name: &str,
    chunk: usize,
    axis: Option<DesignAxis>,
) -> shieldpose::pipeline::Output {
    let d = drive(name);
    let mut p = Pipeline::from_project_json(&read(&d.join("project.json")), "ts.csv", "incl.csv")
        .expect("project");
    if let Some(a) = axis {
        p.set_design_axis(a).expect("set_design_axis");
    }
    let ts = std::fs::read(d.join("ts.csv")).expect("ts.csv");
    for c in ts.chunks(chunk) {
        p.push_total_station(c).expect("ts chunk");
    }
    p.end_total_station().expect("end ts");
    let incl = std::fs::read(d.join("incl.csv")).expect("incl.csv");
    for c in incl.chunks(chunk) {
        p.push_inclinometer(c).expect("incl chunk");
    }
    p.finish().expect("finish")
}

fn check(name: &str, results: &str, residuals: &str, stderr: &str) {
    let d = drive(name);
    compare_results(name, results, &read(&d.join("expected.csv")));
    compare_residuals(name, residuals, &read(&d.join("expected_residuals.csv")));
    compare_reliability(name, residuals, &read(&d.join("expected_reliability.csv")));
    compare_stderr(name, stderr, &read(&d.join("expected_stderr.txt")));
}

#[test]
fn drives_library_whole_files() {
    for name in DRIVES {
        let out = run_library(name, usize::MAX);
        check(
            name,
            &out.results_csv(),
            &out.residuals_csv(),
            &out.stderr_text(),
        );
    }
}

#[test]
fn drives_library_small_chunks_give_identical_output() {
    for (name, chunk) in [
        ("paper_example", 4096),
        ("mixed_formats", 777),
        ("design_axis", 1 << 16),
    ] {
        let whole = run_library(name, usize::MAX);
        let chunked = run_library(name, chunk);
        assert_eq!(whole.results_csv(), chunked.results_csv(), "{name}");
        assert_eq!(whole.residuals_csv(), chunked.residuals_csv(), "{name}");
        assert_eq!(whole.stderr_text(), chunked.stderr_text(), "{name}");
    }
}

#[test]
fn drives_exact_fields_written_byte_for_byte() {
    // The exact-match columns of expected.csv, as text (the written form must equal the file's).
    for name in DRIVES {
        let out = run_library(name, usize::MAX);
        let want = read(&drive(name).join("expected.csv"));
        let key = |t: &str| {
            t.lines()
                .map(|l| l.split(',').take(2).collect::<Vec<_>>().join(","))
                .collect::<Vec<_>>()
        };
        assert_eq!(key(&out.results_csv()), key(&want), "{name}");
        let v: serde_json::Value = serde_json::from_str(&out.json()).expect("json export");
        assert_eq!(
            v["cycles"].as_array().map(Vec::len),
            Some(out.cycles.len()),
            "{name}"
        );
        assert_eq!(
            v["summary"]["inclinometer"]["rows_read"], out.inclinometer.rows_read,
            "{name}"
        );
    }
}

#[test]
fn drives_cli() {
    let exe = env!("CARGO_BIN_EXE_shieldpose");
    for name in DRIVES {
        let d = drive(name);
        let tmp =
            std::env::temp_dir().join(format!("shieldpose-drives-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&tmp).expect("temp dir");
        let (out, res, json, html) = (
            tmp.join("results.csv"),
            tmp.join("residuals.csv"),
            tmp.join("out.json"),
            tmp.join("report.html"),
        );
        let mut cmd = solve_command(exe, &d, &out, &res, &json);
        let o = cmd
            .arg("--report")
            .arg(&html)
            .output()
            .expect("run shieldpose");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{name}: exit {:?}\n{stderr}", o.status);
        check(name, &read(&out), &read(&res), &stderr);
        assert!(
            serde_json::from_str::<serde_json::Value>(&read(&json)).is_ok(),
            "{name}: json"
        );
        assert!(read(&html).contains("<table>"), "{name}: report");
        let _ = std::fs::remove_dir_all(&tmp);
    }
}

#[test]
fn cli_errors_exit_non_zero() {
    let exe = env!("CARGO_BIN_EXE_shieldpose");
    let d = drive("paper_example");
    let run = |args: &[&str]| {
        Command::new(exe)
            .current_dir(&d)
            .args(args)
            .output()
            .expect("run")
    };
    let tmp = std::env::temp_dir().join(format!("shieldpose-cli-err-{}.csv", std::process::id()));
    let out = tmp.to_str().expect("utf-8 temp path");
    // Unreadable file.
    let o = run(&[
        "solve",
        "--project",
        "project.json",
        "--total-station",
        "nope.csv",
        "--inclinometer",
        "incl.csv",
        "--out",
        out,
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("nope.csv"));
    // Mixed time kinds: the numeric inclinometer log of mixed_formats with this ISO drive.
    let other = drive("mixed_formats").join("incl.csv");
    let o = run(&[
        "solve",
        "--project",
        "project.json",
        "--total-station",
        "ts.csv",
        "--inclinometer",
        other.to_str().expect("path"),
        "--out",
        out,
    ]);
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("same kind"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // Invalid project.
    let o = run(&[
        "solve",
        "--project",
        "ts.csv",
        "--total-station",
        "ts.csv",
        "--inclinometer",
        "incl.csv",
        "--out",
        out,
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("invalid project file"));
    let _ = std::fs::remove_file(&tmp);
}

// ---- The design axis (design_axis/ with axis.xml or axis.csv; formats.md "Design axis") ----

fn axis_file(name: &str, alignment: Option<&str>) -> DesignAxis {
    let path = drive("design_axis").join(name);
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    DesignAxis::parse(&bytes, name, alignment).unwrap_or_else(|e| panic!("{e}"))
}

/// A column of a results table by name.
fn col<'a>(head: &[String], row: &'a [String], name: &str) -> &'a str {
    &row[head
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))]
}

#[test]
fn design_axis_xml_reproduces_every_column() {
    let out = run_library_with_axis(
        "design_axis",
        usize::MAX,
        Some(axis_file("axis.xml", Some("DEMO-TBM-AXIS"))),
    );
    let results = out.results_csv();
    assert!(results.starts_with(
        &read(&drive("design_axis").join("expected.csv"))
            .lines()
            .next()
            .unwrap_or_default()
            .to_string()
    ));
    check(
        "design_axis",
        &results,
        &out.residuals_csv(),
        &out.stderr_text(),
    );
    // The chunked run gives the same, and the JSON export carries the fields per cycle.
    assert_eq!(
        run_library_with_axis("design_axis", 4096, Some(axis_file("axis.xml", None))).results_csv(),
        results
    );
    let v: serde_json::Value = serde_json::from_str(&out.json()).expect("json");
    assert_eq!(v["design_axis"]["tolerance_mm"], 50.0);
    assert_eq!(v["design_axis"]["source"], "landxml");
    let c0 = &v["cycles"][0]["solved"]["design_axis"];
    let (h, rows) = table(&results);
    assert_eq!(
        c0["tail"]["hdev_mm"]
            .as_f64()
            .map(|x| x.to_string())
            .as_deref(),
        Some(col(&h, &rows[0], "hdev_tail_mm"))
    );
    assert_eq!(
        c0["head"]["sd_vdev_mm"]
            .as_f64()
            .map(|x| x.to_string())
            .as_deref(),
        Some(col(&h, &rows[0], "sd_vdev_head_mm"))
    );
    assert_eq!(c0["alarm"], false);
    let html = out.report_html();
    assert!(
        html.contains("data-col=\"hdev_tail_mm\"") && html.contains("class=\"alarm\""),
        "report"
    );
    // The README's story: 7 alarms, cycles 19-23, 28 and 29.
    let alarms: Vec<&str> = rows
        .iter()
        .filter(|r| col(&h, r, "alarm") == "1")
        .map(|r| col(&h, r, "cycle"))
        .collect();
    assert_eq!(alarms, ["19", "20", "21", "22", "23", "28", "29"]);
}

#[test]
fn design_axis_point_table_within_the_chord_error() {
    let out = run_library_with_axis("design_axis", usize::MAX, Some(axis_file("axis.csv", None)));
    // README: on top of the tolerances, <= 0.05 mm chainage (5e-5 m), 0.21 mm hdev, 0.03 mm vdev.
    compare_results_within(
        "design_axis/axis.csv",
        &out.results_csv(),
        &read(&drive("design_axis").join("expected.csv")),
        [5e-5, 0.21, 0.03],
    );
    let v: serde_json::Value = serde_json::from_str(&out.json()).expect("json");
    assert_eq!(v["design_axis"]["source"], "point-table");
}

#[test]
fn design_axis_deviations_agree_with_the_truth_statistically() {
    let out = run_library_with_axis("design_axis", usize::MAX, Some(axis_file("axis.xml", None)));
    let (h, rows) = table(&out.results_csv());
    let (th, truth) = table(&read(&drive("design_axis").join("truth.csv")));
    let (mut sum, mut n, mut max) = (0.0, 0, 0.0f64);
    for r in &rows {
        if !col(&h, r, "excluded").is_empty() {
            continue;
        }
        let t = truth
            .iter()
            .find(|t| col(&th, t, "cycle") == col(&h, r, "cycle"))
            .expect("truth row");
        for q in ["hdev_tail", "vdev_tail", "hdev_head", "vdev_head"] {
            let (kind, end) = q.split_once('_').expect("name");
            let solved = num(q, col(&h, r, &format!("{q}_mm")));
            let truth = num(q, col(&th, t, &format!("true_{q}_mm")));
            let z = (solved - truth) / num(q, col(&h, r, &format!("sd_{kind}_{end}_mm")));
            sum += z * z;
            n += 1;
            max = max.max(z.abs());
        }
    }
    let rms = (sum / n as f64).sqrt();
    assert!(n >= 4 * 55, "{n} normalized errors");
    assert!(
        rms > 0.5 && rms < 2.0,
        "RMS of (solved - true)/sd = {rms} over {n}"
    );
    assert!(max < 5.0, "largest |(solved - true)/sd| = {max}");
    let true_alarms = truth
        .iter()
        .filter(|t| col(&th, t, "true_alarm") == "1")
        .count();
    let alarms = rows.iter().filter(|r| col(&h, r, "alarm") == "1").count();
    assert_eq!((alarms, true_alarms), (7, 7));
}

#[test]
fn design_axis_points_outside_the_axis_have_empty_fields() {
    // axis.csv cut to stations 2010..2150: the tail of cycle 1 (2006) lies before it, heads and
    // then tails beyond 2150 after it.
    let (lo, hi) = (2010.0, 2150.0);
    let full = read(&drive("design_axis").join("axis.csv"));
    let cut: String = full
        .lines()
        .enumerate()
        .filter(|(i, l)| {
            *i == 0
                || l.split(',')
                    .next()
                    .and_then(|c| c.parse::<f64>().ok())
                    .is_some_and(|c| (lo..=hi).contains(&c))
        })
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    let axis = DesignAxis::parse(cut.as_bytes(), "cut.csv", None).expect("cut axis");
    let out = run_library_with_axis("design_axis", usize::MAX, Some(axis));
    let (h, rows) = table(&out.results_csv());
    let (wh, want) = table(&read(&drive("design_axis").join("expected.csv")));
    let (mut seen_tail_only, mut seen_none, mut seen_head_only) = (false, false, false);
    for (r, w) in rows.iter().zip(&want) {
        let mut inside = [false; 2];
        for (k, end) in ["tail", "head"].into_iter().enumerate() {
            let chainage = num("chainage", col(&wh, w, &format!("chainage_{end}_m")));
            assert!(
                (chainage - lo).abs() > 0.1 && (chainage - hi).abs() > 0.1,
                "a point too close to a cut end"
            );
            inside[k] = (lo..=hi).contains(&chainage);
            for q in [
                "chainage_{}_m",
                "hdev_{}_mm",
                "vdev_{}_mm",
                "sd_hdev_{}_mm",
                "sd_vdev_{}_mm",
            ] {
                let name = q.replace("{}", end);
                let (g, wf) = (col(&h, r, &name), col(&wh, w, &name));
                if inside[k] {
                    let tol = if name.starts_with("chainage") {
                        5e-5
                    } else if name.starts_with("sd_") {
                        0.01 * num(&name, wf)
                    } else {
                        0.25
                    };
                    assert!(
                        (num(&name, g) - num(&name, wf)).abs() <= tol,
                        "cycle {} {name}: {g} vs {wf}",
                        col(&h, r, "cycle")
                    );
                } else {
                    assert_eq!(
                        g,
                        "",
                        "cycle {} {name}: outside the axis",
                        col(&h, r, "cycle")
                    );
                }
            }
        }
        // The alarm is over the deviations that exist; empty when neither point is on the axis.
        let alarm = col(&h, r, "alarm");
        let over = |end: &str| {
            ["hdev", "vdev"]
                .iter()
                .any(|q| num(q, col(&wh, w, &format!("{q}_{end}_mm"))).abs() > 50.0)
        };
        match inside {
            [false, false] => {
                seen_none = true;
                assert_eq!(alarm, "");
            }
            [t, hd] => {
                seen_tail_only |= t && !hd;
                seen_head_only |= hd && !t;
                let want_alarm = (t && over("tail")) || (hd && over("head"));
                assert_eq!(
                    alarm,
                    if want_alarm { "1" } else { "0" },
                    "cycle {}",
                    col(&h, r, "cycle")
                );
            }
        }
    }
    assert!(
        seen_tail_only && seen_none && seen_head_only,
        "the cut must exercise every case"
    );
}

#[test]
fn design_axis_error_cycles_have_empty_fields() {
    // mixed_formats has an error cycle (59). An axis through the expected tails (chainage = the
    // distance along them) puts every other tail on the axis.
    let (h, want) = table(&read(&drive("mixed_formats").join("expected.csv")));
    let mut axis = String::from("chainage,x,y,z\n");
    let (mut s, mut last) = (1000.0, None::<[f64; 3]>);
    for r in &want {
        if col(&h, r, "status").starts_with("error") {
            continue;
        }
        let p = ["tail_x", "tail_y", "tail_z"].map(|c| num(c, col(&h, r, c)));
        if let Some(q) = last {
            s += ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        }
        last = Some(p);
        axis.push_str(&format!("{s},{},{},{}\n", p[0], p[1], p[2]));
    }
    let axis = DesignAxis::parse(axis.as_bytes(), "tails.csv", None).expect("axis");
    let out = run_library_with_axis("mixed_formats", usize::MAX, Some(axis));
    let (gh, rows) = table(&out.results_csv());
    assert_eq!(gh.len(), 35);
    let mut errors = 0;
    for (i, r) in rows.iter().enumerate() {
        if col(&gh, r, "status").starts_with("error") {
            errors += 1;
            assert!(
                r[24..].iter().all(String::is_empty),
                "error cycle {}: {:?}",
                col(&gh, r, "cycle"),
                &r[24..]
            );
        } else if i > 0 && i + 1 < rows.len() {
            for q in ["hdev_tail_mm", "vdev_tail_mm"] {
                assert!(
                    num(q, col(&gh, r, q)).abs() < 1e-6,
                    "cycle {} {q}",
                    col(&gh, r, "cycle")
                );
            }
            assert_eq!(col(&gh, r, "alarm"), "0");
        }
    }
    assert_eq!(errors, 1);
}

#[test]
fn design_axis_cli() {
    let exe = env!("CARGO_BIN_EXE_shieldpose");
    let d = drive("design_axis");
    let tmp = std::env::temp_dir().join(format!("shieldpose-axis-cli-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).expect("temp dir");
    let (out, res, json) = (
        tmp.join("results.csv"),
        tmp.join("residuals.csv"),
        tmp.join("out.json"),
    );
    let mut cmd = solve_command(exe, &d, &out, &res, &json);
    let o = cmd
        .args(["--design-axis", "axis.xml", "--alignment", "DEMO-TBM-AXIS"])
        .output()
        .expect("run shieldpose");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "exit {:?}\n{stderr}", o.status);
    check("design_axis", &read(&out), &read(&res), &stderr);
    assert!(read(&json).contains("\"design_axis\""));
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn design_axis_cli_bad_axis_stops_the_run() {
    let exe = env!("CARGO_BIN_EXE_shieldpose");
    let d = drive("design_axis");
    let tmp = std::env::temp_dir().join(format!("shieldpose-axis-bad-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).expect("temp dir");
    std::fs::write(tmp.join("bad.csv"), "chainage,x,y,z\n0,0,0,0\n1,1,oops,0\n").expect("write");
    let bad_xml = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/axis/bad_number.xml");
    let xml_line = read(&bad_xml)
        .lines()
        .position(|l| l.contains("6O.0"))
        .expect("the bad number")
        + 1;
    let out = tmp.join("results.csv");
    let run = |axis: &str, alignment: Option<&str>| {
        let mut c = Command::new(exe);
        c.current_dir(&tmp).arg("solve");
        for (k, f) in [
            ("--project", "project.json"),
            ("--total-station", "ts.csv"),
            ("--inclinometer", "incl.csv"),
        ] {
            c.arg(k).arg(d.join(f));
        }
        c.arg("--out").arg(&out).args(["--design-axis", axis]);
        if let Some(a) = alignment {
            c.args(["--alignment", a]);
        }
        let o = c.output().expect("run");
        (o.status, String::from_utf8_lossy(&o.stderr).into_owned())
    };
    let xml = bad_xml.display().to_string();
    let axis_xml = d.join("axis.xml").display().to_string();
    for (axis, alignment, prefix) in [
        ("bad.csv", None, "bad.csv:3: ".to_string()),
        ("./bad.csv", None, "./bad.csv:3: ".to_string()),
        (xml.as_str(), Some("SPIRALS"), format!("{xml}:{xml_line}: ")),
        ("missing.xml", None, "missing.xml:1: ".to_string()),
        (
            axis_xml.as_str(),
            Some("NO-SUCH-AXIS"),
            format!("{axis_xml}:"),
        ),
    ] {
        let (status, stderr) = run(axis, alignment);
        assert!(
            !status.success() && status.code().is_some(),
            "{axis}: {status:?}"
        );
        assert!(
            stderr.starts_with(&prefix) && stderr.lines().count() == 1,
            "{axis}: {stderr}"
        );
        assert!(!out.exists(), "{axis}: no results written");
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

/// `shieldpose solve` from inside a drive folder, as drives/README.md runs it, writing the
/// results, residuals and JSON to the given paths.
fn solve_command(
    exe: &str,
    dir: &std::path::Path,
    out: &std::path::Path,
    res: &std::path::Path,
    json: &std::path::Path,
) -> Command {
    let mut c = Command::new(exe);
    c.current_dir(dir)
        .args([
            "solve",
            "--project",
            "project.json",
            "--total-station",
            "ts.csv",
            "--inclinometer",
            "incl.csv",
            "--out",
        ])
        .arg(out)
        .arg("--residuals")
        .arg(res)
        .arg("--json")
        .arg(json);
    c
}
