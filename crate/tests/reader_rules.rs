//! formats.md 1.1 "Reading rules" through the pipeline: LF, CRLF and lone CR end lines for
//! records and line numbers (CR CR LF is a line and an empty line), the 1 MiB line limit
//! (without buffering; a header that long stops the run), invalid UTF-8, quoting, the 60-
//! character quote in a REASON, the delimiter ties; for every chunk size.

mod common;

use shieldpose::pipeline::inspect::inspect;
use shieldpose::pipeline::{LineError, Output, Pipeline, PipelineError, Reason};

fn paper(file: &str) -> String {
    let p = common::shared().join("drives/paper_example").join(file);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn ts() -> Vec<String> {
    paper("ts.csv")
        .lines()
        .skip(1)
        .take(10)
        .map(String::from)
        .collect()
}

fn incl() -> Vec<String> {
    paper("incl.csv")
        .lines()
        .skip(1)
        .take(740)
        .map(String::from)
        .collect()
}

/// The row with its x replaced by an unparsable number.
fn bad_x(row: &str) -> String {
    let mut f: Vec<&str> = row.split(',').collect();
    f[2] = "28l76";
    f.join(",")
}

fn run(ts: &[u8], incl: &[u8], chunk: usize) -> Result<Output, PipelineError> {
    let mut p = Pipeline::from_project_json(&paper("project.json"), "ts.csv", "incl.csv")?;
    for c in ts.chunks(chunk) {
        p.push_total_station(c)?;
    }
    p.end_total_station()?;
    // The inclinometer log in larger pieces (the small ones go through the same splitter on
    // the total-station log; a tiny chunk costs a little time per push).
    for c in incl.chunks(chunk.max(4096)) {
        p.push_inclinometer(c)?;
    }
    p.finish()
}

/// Physical line numbers as an editor counts them: `\r\n`, `\r` and `\n` each end a line.
fn editor_lines(text: &[u8]) -> Vec<&[u8]> {
    let mut out = Vec::new();
    let mut start = 0;
    let mut i = 0;
    while i < text.len() {
        match text[i] {
            b'\r' if text.get(i + 1) == Some(&b'\n') => {
                out.push(&text[start..i]);
                i += 2;
                start = i;
            }
            b'\r' | b'\n' => {
                out.push(&text[start..i]);
                i += 1;
                start = i;
            }
            _ => i += 1,
        }
    }
    if start < text.len() {
        out.push(&text[start..]);
    }
    out
}

#[test]
fn line_ends_cr_crlf_and_cr_cr_lf() {
    let t = ts();
    // A bad x on the 6th data row: its line number must be the editor's.
    let mut rows = t.clone();
    rows[6] = bad_x(&rows[6]);
    for (name, sep) in [
        ("LF", "\n"),
        ("CRLF", "\r\n"),
        ("CR", "\r"),
        ("CR CR LF", "\r\r\n"),
    ] {
        let text = rows.join(sep) + sep;
        let bad_line = editor_lines(text.as_bytes())
            .iter()
            .position(|l| l.windows(5).any(|w| w == b"28l76"))
            .unwrap() as u64
            + 1;
        let incl_text = incl().join(sep) + sep;
        for chunk in [1, 2, 3, 7, 64, 1 << 20] {
            let o = run(text.as_bytes(), incl_text.as_bytes(), chunk).expect("run");
            let ts = &o.total_station;
            assert_eq!((ts.rows_read, ts.accepted), (9, 8), "{name} chunk {chunk}");
            assert_eq!(ts.rejections[0].line, bad_line, "{name} chunk {chunk}");
            assert_eq!(ts.rejections[0].column, "x");
            assert_eq!(o.inclinometer.rows_read, 739, "{name} chunk {chunk}");
        }
        if name == "CR CR LF" {
            // Every row is followed by an empty line.
            assert_eq!(bad_line, 2 * 6 + 1);
        }
    }
    // A bare CR inside a row ends its line: the fragment after it is a row of its own (too
    // short: rejected), and the later line numbers stay the editor's.
    let mut rows = t.clone();
    rows[3] = rows[3].replacen(",P", ",\rP", 1);
    rows[7] = bad_x(&rows[7]);
    let text = rows.join("\n") + "\n";
    let o = run(text.as_bytes(), (incl().join("\n") + "\n").as_bytes(), 5).expect("run");
    let r: Vec<(u64, String)> = o
        .total_station
        .rejections
        .iter()
        .map(|r| (r.line, r.column.clone()))
        .collect();
    assert_eq!(r[0].0, 4);
    assert_eq!(r.last().unwrap(), &(9, "x".to_string()));
    assert_eq!(o.total_station.rows_read, 10);
}

#[test]
fn lines_over_one_mib_are_rejected_and_a_header_that_long_stops_the_run() {
    let t = ts().join("\n") + "\n";
    let i = incl();
    // Exactly 1 MiB (a row padded with spaces, which trimming removes) is read; one byte more
    // is rejected with column `-`, and the lines after it keep their numbers.
    let pad = |row: &str, len: usize| format!("{row}{}", " ".repeat(len - row.len()));
    let mut rows = i.clone();
    rows[10] = pad(&i[10], 1 << 20);
    rows[20] = pad(&i[20], (1 << 20) + 1);
    rows[30] = format!("{}{}", i[30], "\0".repeat(3 << 20));
    rows[40] = rows[40].replacen(',', ",x", 1);
    let text = rows.join("\n") + "\n";
    for chunk in [4096, 1 << 20, 3 << 20, usize::MAX] {
        let o = run(t.as_bytes(), text.as_bytes(), chunk.min(text.len())).expect("run");
        let r: Vec<(u64, &str, String)> = o
            .inclinometer
            .rejections
            .iter()
            .map(|r| (r.line, r.column.as_str(), r.reason.to_string()))
            .collect();
        assert_eq!(
            r,
            [
                (21, "-", "line longer than 1 MiB".to_string()),
                (31, "-", "line longer than 1 MiB".to_string()),
                (
                    41,
                    "pitch",
                    format!("unparsable number 'x{}'", i[40].split(',').nth(1).unwrap())
                ),
            ],
            "chunk {chunk}"
        );
        assert_eq!(
            o.inclinometer.rejections[0].reason,
            Reason::Line(LineError::TooLong)
        );
        assert_eq!(o.inclinometer.rows_read, 739);
    }
    // The header line: the run stops.
    let long_header = format!("time,pitch,roll{}\n{}\n", "x".repeat(1 << 20), i[1]);
    let e = run(t.as_bytes(), long_header.as_bytes(), 65_536).unwrap_err();
    assert_eq!(e.to_string(), "incl.csv:1: header: line longer than 1 MiB");
    let bad_header = b"time,pitch,r\xffll\n2025-09-16T07:45:10Z,0.5,0.5\n";
    let e = run(t.as_bytes(), bad_header, 7).unwrap_err();
    assert_eq!(e.to_string(), "incl.csv:1: header: row is not valid UTF-8");
}

#[test]
fn utf8_quotes_and_the_sixty_character_cut() {
    let t = ts();
    let mut rows = t.clone();
    let long: String = "Ω".repeat(70);
    rows[2] = rows[2].replacen("P2", &format!("\"{long}\""), 1);
    rows[4] = rows[4].replacen(",P", ",\"P", 1); // an unclosed quote
    rows[6] = rows[6].replacen("P3", "\"P\"\"3\"", 1); // "" inside quotes
    let mut text = (rows.join("\n") + "\n").into_bytes();
    let bad = text.iter().rposition(|&b| b == b'P').unwrap();
    text[bad + 1] = 0xff; // the last row's point: not UTF-8
    let o = run(&text, (incl().join("\n") + "\n").as_bytes(), 3).expect("run");
    let r: Vec<(u64, &str, String)> = o
        .total_station
        .rejections
        .iter()
        .map(|r| (r.line, r.column.as_str(), r.reason.to_string()))
        .collect();
    assert_eq!(
        r,
        [
            (3, "point", format!("unknown prism '{}…'", "Ω".repeat(60))),
            (5, "-", "line ends inside a quoted field".to_string()),
            (7, "point", "unknown prism 'P\"3'".to_string()),
            (10, "-", "row is not valid UTF-8".to_string()),
        ]
    );
}

#[test]
fn delimiter_is_the_most_frequent_outside_quotes_ties_tab_then_semicolon() {
    let d = |text: &str| inspect(text.as_bytes(), None, None).unwrap().delimiter;
    assert_eq!(d("time;pitch,roll\tx\n1;2,3\t4\n"), "\t");
    assert_eq!(d("time;pitch,roll\n1;2,3\n"), ";");
    assert_eq!(d("\"a;b;c\",d,e\n"), ",");
    assert_eq!(d("time,pitch;roll;x\n"), ";");
    assert_eq!(d("time\n1\n"), ",");
}
