//! The log pipeline on small logs: every rejection reason, the CSV dialects (`;` with decimal
//! comma, tab, CRLF, BOM, comments), numeric vs ISO times and zones, cycle segmentation edge
//! cases, the accounting, and the run-stopping errors. The data are the first three cycles of
//! the shared `paper_example` drive.

mod common;

use shieldpose::pipeline::{Output, Pipeline, PipelineError};

fn paper(file: &str) -> String {
    let p = common::shared().join("drives/paper_example").join(file);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn project() -> String {
    paper("project.json")
}

/// Header plus the first three cycles (9 rows).
fn ts_iso() -> String {
    paper("ts.csv")
        .lines()
        .skip(1)
        .take(10)
        .map(|l| format!("{l}\n"))
        .collect()
}

/// Header plus the samples up to 07:46:17 (covers the three cycles).
fn incl_iso() -> String {
    paper("incl.csv")
        .lines()
        .skip(1)
        .take(740)
        .map(|l| format!("{l}\n"))
        .collect()
}

fn run_with(project: &str, ts: &[u8], incl: &[u8], chunk: usize) -> Result<Output, PipelineError> {
    let mut p = Pipeline::from_project_json(project, "ts.csv", "incl.csv")?;
    for c in ts.chunks(chunk.max(1)) {
        p.push_total_station(c)?;
    }
    p.end_total_station()?;
    for c in incl.chunks(chunk.max(1)) {
        p.push_inclinometer(c)?;
    }
    p.finish()
}

fn run(ts: &str, incl: &str) -> Output {
    run_with(&project(), ts.as_bytes(), incl.as_bytes(), usize::MAX).expect("run")
}

/// ISO `...T07:MM:SS.ffZ` to numeric seconds of the day, with `sep` as decimal separator.
fn to_numeric(text: &str, delim: char, decimal: char) -> String {
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        let fields: Vec<String> = line
            .split(',')
            .map(|f| {
                let f = if let Some(rest) = f.strip_prefix("2025-09-16T") {
                    let (h, m, s) = (&rest[0..2], &rest[3..5], rest[6..].trim_end_matches('Z'));
                    let secs: f64 =
                        h.parse::<f64>().unwrap() * 3600.0 + m.parse::<f64>().unwrap() * 60.0;
                    format!("{}{}", secs + s[..2].parse::<f64>().unwrap(), &s[2..])
                } else {
                    f.to_string()
                };
                if i > 0 {
                    f.replace('.', &decimal.to_string())
                } else {
                    f
                }
            })
            .collect();
        out.push_str(&fields.join(&delim.to_string()));
        out.push('\n');
    }
    out
}

fn lines(o: &Output) -> Vec<String> {
    o.stderr_text().lines().map(String::from).collect()
}

fn column(csv: &str, name: &str) -> Vec<String> {
    let mut r = csv::Reader::from_reader(csv.as_bytes());
    let i = r.headers().unwrap().iter().position(|h| h == name).unwrap();
    r.records().map(|x| x.unwrap()[i].to_string()).collect()
}

fn numbers_only(csv: &str) -> Vec<Vec<String>> {
    // Results without the time column (which is written as read).
    csv.lines()
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(i, _)| *i != 1)
                .map(|(_, f)| f.to_string())
                .collect()
        })
        .collect()
}

#[test]
fn baseline_three_cycles() {
    let o = run(&ts_iso(), &incl_iso());
    assert_eq!(column(&o.results_csv(), "status"), ["ok", "ok", "ok"]);
    assert_eq!(
        column(&o.results_csv(), "time"),
        [
            "2025-09-16T07:45:18.85Z",
            "2025-09-16T07:45:49.75Z",
            "2025-09-16T07:46:16.45Z"
        ]
    );
    let want = paper("expected.csv");
    assert_eq!(
        o.results_csv()
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .take(7)
            .collect::<Vec<_>>(),
        want.lines()
            .nth(1)
            .unwrap()
            .split(',')
            .take(7)
            .collect::<Vec<_>>()
    );
    assert_eq!(o.total_station.rows_read, 9);
    assert_eq!(o.inclinometer.rows_read, 739);
}

#[test]
fn every_rejection_reason_names_its_column() {
    let ts = "time,point,X,y,z,extra\n\
              2025-09-16T07:45:10.05Z,P1,28176.0077,23360.7382,-6.1241\n\
              2025-09-16T07:45:11.00Z,P2,28177.0070\n\
              2025-09-16T07:45:11.00Z,P2,,23356.8423,-6.0836\n\
              2025-09-16T07:45:11.00Z,P2,28177.0O70,23356.8423,-6.0836\n\
              2025-09-16T07:45:11.00Z,P2,28177.0070,inf,-6.0836\n\
              2025-09-16T07:45:11.00Z,P2,28177.0070,23356.8423,NaN\n\
              2025-09-16T07:45:11.00Z,P7,28177.0070,23356.8423,-6.0836\n\
              2025-09-16T07:45:09.00Z,P2,28177.0070,23356.8423,-6.0836\n\
              2025-09-16T07:45:11.00Z,P2,28177.0070,23356.8423,-6.0836,a,b\n\
              yesterday,P2,28177.0070,23356.8423,-6.0836\n\
              2025-09-16T07:45:14.45Z,P2,28177.0070,23356.8423,-6.0836\n\
              2025-09-16T07:45:18.85Z,P3,28177.6521,23360.7425,-6.1449\n";
    let o = run(ts, &incl_iso());
    let l = lines(&o);
    let prefixes: Vec<String> = l
        .iter()
        .map(|s| s.splitn(4, ':').take(3).collect::<Vec<_>>().join(":"))
        .collect();
    assert_eq!(
        prefixes[..10],
        [
            "ts.csv:3:y",
            "ts.csv:4:X",
            "ts.csv:5:X",
            "ts.csv:6:y",
            "ts.csv:7:z",
            "ts.csv:8:point",
            "ts.csv:9:time",
            "ts.csv:10:-",
            "ts.csv:11:time",
            "ts.csv: 12 rows read, 3 accepted, 9 rejected"
        ]
    );
    assert!(l[0].ends_with("missing field y"), "{}", l[0]);
    assert!(l[1].ends_with("missing field x (empty)"), "{}", l[1]);
    assert!(l[2].contains("unparsable number '28177.0O70'"));
    assert!(l[3].contains("non-finite value 'inf'"));
    assert!(l[4].contains("non-finite value 'NaN'"));
    assert!(l[5].contains("unknown prism 'P7'"));
    assert!(l[6].contains("earlier than the previous accepted row"));
    assert!(l[8].contains("unparsable time"));
    // The rejected rows do not cut the cycle: P1, P2, P3 form cycle 1.
    assert_eq!(column(&o.results_csv(), "prisms"), ["3"]);
}

#[test]
fn order_check_uses_the_previous_accepted_row() {
    // A rejected row dated later must not make the next good row "earlier".
    let ts = "time,point,x,y,z\n\
              2025-09-16T07:45:10.05Z,P1,28176.0077,23360.7382,-6.1241\n\
              2025-09-16T07:45:30.00Z,P9,28177.0070,23356.8423,-6.0836\n\
              2025-09-16T07:45:14.45Z,P2,28177.0070,23356.8423,-6.0836\n\
              2025-09-16T07:45:14.45Z,P3,28177.6521,23360.7425,-6.1449\n";
    let o = run(ts, &incl_iso());
    assert_eq!(o.total_station.rejected, 1);
    assert_eq!(o.total_station.rejections[0].column, "point");
    assert_eq!(
        column(&o.results_csv(), "prisms"),
        ["3"],
        "equal times are fine"
    );
}

#[test]
fn inclinometer_rejections_and_accounting() {
    let mut incl = incl_iso();
    incl.push_str("2025-09-16T07:46:30.1Z,0.5\n2025-09-16T07:46:30.2Z,0.5,NaN\n2025-09-16T07:40:00Z,0.5,0.5\n2025-09-16T07:46:30.3Z,0.5,0.5\n");
    let o = run(&ts_iso(), &incl);
    let l = lines(&o);
    assert!(
        l[0].starts_with("incl.csv:741:roll: missing field roll"),
        "{}",
        l[0]
    );
    assert!(
        l[1].starts_with("incl.csv:742:roll: non-finite"),
        "{}",
        l[1]
    );
    assert!(l[2].starts_with("incl.csv:743:time: "), "{}", l[2]);
    let i = &o.inclinometer;
    assert_eq!((i.rows_read, i.accepted, i.rejected), (743, 740, 3));
    assert_eq!(i.rows_read, i.accepted + i.rejected);
    let in_windows: usize = column(&o.results_csv(), "incl_samples")
        .iter()
        .map(|s| s.parse::<usize>().unwrap())
        .sum();
    assert_eq!(
        in_windows + i.outside_any_cycle.unwrap(),
        i.accepted,
        "margin 0: windows do not overlap"
    );
    assert_eq!(
        l.last().unwrap(),
        &format!(
            "incl.csv: 743 rows read, 740 accepted, 3 rejected, {} outside any cycle",
            i.outside_any_cycle.unwrap()
        )
    );
}

#[test]
fn dialects_give_the_same_results() {
    let base = run(
        &to_numeric(&ts_iso(), ',', '.'),
        &to_numeric(&incl_iso(), ',', '.'),
    );
    let iso = run(&ts_iso(), &incl_iso());
    assert_eq!(
        numbers_only(&base.results_csv()),
        numbers_only(&iso.results_csv()),
        "numeric vs ISO time"
    );
    assert_eq!(
        column(&base.results_csv(), "time"),
        ["27918.85", "27949.75", "27976.45"]
    );
    let semi = (
        to_numeric(&ts_iso(), ';', ','),
        to_numeric(&incl_iso(), ';', ','),
    );
    let tab = (
        to_numeric(&ts_iso(), '\t', ','),
        to_numeric(&incl_iso(), '\t', ','),
    );
    let crlf = |s: &str| {
        format!(
            "\u{feff}# a comment\r\n\r\n{}",
            s.replace('\n', "\r\n")
                .replacen("\r\n", "\r\n# inner comment\r\n\r\n", 3)
        )
    };
    for (what, ts, incl) in [
        ("semicolon", semi.0.clone(), semi.1.clone()),
        ("tab", tab.0, tab.1),
        ("bom crlf comments", crlf(&semi.0), crlf(&semi.1)),
    ] {
        for chunk in [usize::MAX, 1000, 3] {
            let o = run_with(&project(), ts.as_bytes(), incl.as_bytes(), chunk).expect(what);
            assert_eq!(o.results_csv(), base.results_csv(), "{what}, chunk {chunk}");
            assert_eq!(o.residuals_csv(), base.residuals_csv(), "{what}");
            assert_eq!(
                o.total_station.rejected + o.inclinometer.rejected,
                0,
                "{what}"
            );
        }
    }
    // Title-case, padded headers, unknown columns, any column order.
    let ts = ts_iso().replacen("time,point,x,y,z", " Z ,Note,X,POINT,Time ,y", 1);
    let ts: String = ts
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return format!("{l}\n");
            }
            let f: Vec<&str> = l.split(',').collect();
            format!("{},n, {} ,{},{},{}\n", f[4], f[2], f[1], f[0], f[3])
        })
        .collect();
    assert_eq!(run(&ts, &incl_iso()).results_csv(), iso.results_csv());
}

#[test]
fn decimal_comma_only_with_semicolon_or_tab() {
    let ts = ts_iso().replacen("28176.0077", "\"28176,0077\"", 1);
    let o = run(&ts, &incl_iso());
    assert_eq!(o.total_station.rejections[0].column, "x");
    assert!(o.total_station.rejections[0]
        .reason
        .to_string()
        .contains("unparsable number"));
}

#[test]
fn zones_are_honoured() {
    let shift = |s: &str| {
        s.lines()
            .map(|l| match l.strip_prefix("2025-09-16T07:") {
                Some(rest) => format!("2025-09-16 09:{}\n", rest.replacen('Z', "+02:00", 1)),
                None => format!("{l}\n"),
            })
            .collect::<String>()
    };
    let z = run(&ts_iso(), &incl_iso());
    let off = run(&shift(&ts_iso()), &incl_iso());
    assert_eq!(
        numbers_only(&z.results_csv()),
        numbers_only(&off.results_csv())
    );
    assert_eq!(
        column(&off.results_csv(), "time")[0],
        "2025-09-16 09:45:18.85+02:00"
    );
    // Zone-less is UTC.
    let plain = run(&ts_iso().replace('Z', ""), &incl_iso());
    assert_eq!(
        numbers_only(&z.results_csv()),
        numbers_only(&plain.results_csv())
    );
}

#[test]
fn mixed_time_kinds_stop_the_run() {
    let e = run_with(
        &project(),
        ts_iso().as_bytes(),
        to_numeric(&incl_iso(), ',', '.').as_bytes(),
        usize::MAX,
    )
    .unwrap_err();
    assert!(matches!(e, PipelineError::MixedTimeKinds { .. }), "{e}");
    assert!(e.to_string().contains("same kind"));
    // Within one file, a row of the other kind is rejected.
    let mut ts = ts_iso();
    ts.push_str("30000.5,P1,28176.0077,23360.7382,-6.1241\n");
    let o = run(&ts, &incl_iso());
    assert_eq!(o.total_station.rejections[0].column, "time");
}

#[test]
fn run_stopping_errors() {
    let e = Pipeline::from_project_json(
        &project().replacen("\"model\"", "\"modle\"", 1),
        "ts.csv",
        "incl.csv",
    )
    .unwrap_err();
    assert!(e.to_string().contains("unknown field"), "{e}");
    let e = run_with(
        &project(),
        b"time,point,x,y\n",
        incl_iso().as_bytes(),
        usize::MAX,
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "ts.csv:1: header has no 'z' column (its columns: time, point, x, y)"
    );
    let e = run_with(
        &project(),
        b"# only a comment\n\n",
        incl_iso().as_bytes(),
        usize::MAX,
    )
    .unwrap_err();
    assert!(matches!(e, PipelineError::NoHeader { .. }));
    let mut p = Pipeline::from_project_json(&project(), "ts.csv", "incl.csv").unwrap();
    assert!(p.push_inclinometer(b"time,pitch,roll\n").is_err(), "order");
}

#[test]
fn repeated_prism_and_gap_segmentation() {
    // P1 P2 | P1 P2 P3 (repeated P1) | P1 after a 2-minute-plus gap.
    let ts = "time,point,x,y,z\n\
              2025-09-16T07:45:10.05Z,P1,28176.0077,23360.7382,-6.1241\n\
              2025-09-16T07:45:14.45Z,P2,28177.0070,23356.8423,-6.0836\n\
              2025-09-16T07:45:38.25Z,P1,28176.0115,23360.8117,-6.1208\n\
              2025-09-16T07:45:43.75Z,P2,28177.0120,23356.9156,-6.0819\n\
              2025-09-16T07:45:49.75Z,P3,28177.6559,23360.8165,-6.1455\n\
              2025-09-16T07:47:50.00Z,P2,28177.0120,23356.9156,-6.0819\n";
    let o = run(ts, &incl_iso());
    let r = o.results_csv();
    assert_eq!(column(&r, "cycle"), ["1", "2", "3"]);
    assert_eq!(column(&r, "prisms"), ["2", "3", "1"]);
    assert_eq!(column(&r, "status")[..2], ["ok", "ok"]);
    assert!(column(&r, "status")[2].starts_with("error: "));
    assert!(lines(&o).iter().any(|l| l.starts_with("cycle 3: ")));
    // Gap exactly max_gap_s is no gap; one above is.
    let ts = "time,point,x,y,z\n0,P1,28176.0077,23360.7382,-6.1241\n120,P2,28177.0070,23356.8423,-6.0836\n240.001,P3,28177.6521,23360.7425,-6.1449\n";
    let o = run(ts, "time,pitch,roll\n");
    assert_eq!(column(&o.results_csv(), "prisms"), ["2", "1"]);
}

#[test]
fn explicit_cycle_ids_and_empty_windows() {
    let ts = "time,cycle,point,x,y,z\n\
              2025-09-16T07:45:10.05Z,A-1,P1,28176.0077,23360.7382,-6.1241\n\
              2025-09-16T07:45:14.45Z,A-1,P2,28177.0070,23356.8423,-6.0836\n\
              2025-09-16T07:45:18.85Z,A-1,P3,28177.6521,23360.7425,-6.1449\n\
              2025-09-16T08:45:10.05Z,=B,P1,28176.0077,23360.7382,-6.1241\n\
              2025-09-16T08:45:14.45Z,=B,P2,28177.0070,23356.8423,-6.0836\n\
              2025-09-16T08:45:18.85Z,=B,P3,28177.6521,23360.7425,-6.1449\n";
    let o = run(ts, &incl_iso());
    let r = o.results_csv();
    // Ids as written, with the formula guard for `=B`; `A-1` is not a number but starts with a letter.
    assert_eq!(column(&r, "cycle"), ["A-1", "'=B"]);
    assert_eq!(
        column(&r, "status"),
        ["ok", "prisms-only"],
        "no samples in B's window"
    );
    assert_eq!(column(&r, "incl_samples"), ["88", "0"]);
    assert_eq!(column(&r, "incl_rejected")[1], "");
    assert!(!o
        .residuals_csv()
        .lines()
        .any(|l| l.starts_with("'=B,incl.")));
    assert_eq!(
        o.residuals_csv()
            .lines()
            .filter(|l| l.starts_with("'=B,P"))
            .count(),
        9
    );
    // A repeated point inside an explicit cycle is the user's word: it stays one cycle (error).
    let ts = "time,cycle,point,x,y,z\n0,7,P1,28176.0077,23360.7382,-6.1241\n1,7,P1,28176.0077,23360.7382,-6.1241\n";
    let o = run(ts, "time,pitch,roll\n");
    assert_eq!(column(&o.results_csv(), "prisms"), ["2"]);
}

#[test]
fn overlapping_margins_share_samples() {
    let with_margin = project().replacen("\"margin_s\": 0", "\"margin_s\": 15", 1);
    assert_ne!(with_margin, project());
    let o = run_with(
        &with_margin,
        ts_iso().as_bytes(),
        incl_iso().as_bytes(),
        2000,
    )
    .unwrap();
    let n: Vec<usize> = column(&o.results_csv(), "incl_samples")
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    let base: Vec<usize> = column(&run(&ts_iso(), &incl_iso()).results_csv(), "incl_samples")
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    assert!(n.iter().zip(&base).all(|(a, b)| a > b), "{n:?} vs {base:?}");
    // Cycle 1 ends 07:45:18.85 + 15 s, cycle 2 starts 07:45:38.25 - 15 s: they overlap.
    let i = &o.inclinometer;
    assert!(
        n.iter().sum::<usize>() + i.outside_any_cycle.unwrap() > i.accepted,
        "a sample in two windows counts twice"
    );
    assert_eq!(i.rows_read, i.accepted + i.rejected);
}
