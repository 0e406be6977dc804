//! Where the time of `shieldpose solve` goes: the stages of the library pipeline timed one by
//! one on the same files (profiling aid for `make bench-month`).
//! `cargo run --release --example pipeline_stages -- project.json ts.csv incl.csv`

use shieldpose::pipeline::{ChunkedCsv, FileState, InclRows, Pipeline};
use std::time::Instant;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    assert_eq!(a.len(), 3, "usage: pipeline_stages project.json ts.csv incl.csv");
    let project = std::fs::read_to_string(&a[0]).unwrap();
    let ts = std::fs::read(&a[1]).unwrap();
    let incl = std::fs::read(&a[2]).unwrap();
    let mb = (ts.len() + incl.len()) as f64 / 1e6;
    let secs = |t: Instant| t.elapsed().as_secs_f64();
    let line = |what: &str, s: f64, bytes: usize| println!("{what:<48} {s:7.3} s  {:8.1} MB/s", bytes as f64 / 1e6 / s);

    // 1. Splitting the inclinometer log into rows (ChunkedCsv: line copy, csv crate, Vec<String> per row).
    let t = Instant::now();
    let mut c = ChunkedCsv::new();
    let mut n = 0usize;
    for chunk in incl.chunks(1 << 20) {
        c.push(chunk, &mut |_, _| n += 1);
    }
    c.finish(&mut |_, _| n += 1);
    line(&format!("incl: ChunkedCsv rows only ({n} rows)"), secs(t), incl.len());

    // 2. ... plus the row checks (InclRows::read: numbers, times, order).
    let t = Instant::now();
    let mut c = ChunkedCsv::new();
    let mut reader: Option<InclRows> = None;
    let mut st = FileState::default();
    let mut acc = 0usize;
    for chunk in incl.chunks(1 << 20) {
        let mut rows = Vec::new();
        c.push(chunk, &mut |_, r| rows.push(r));
        if reader.is_none() {
            reader = c.header().map(|h| InclRows::new("incl.csv", h).unwrap());
        }
        for r in &rows {
            acc += reader.as_ref().unwrap().read(&mut st, r).is_some() as usize;
        }
    }
    line(&format!("incl: rows + InclRows::read ({acc} accepted)"), secs(t), incl.len());

    // 3. The whole run, stage by stage.
    let t = Instant::now();
    let mut p = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").unwrap();
    p.push_total_station(&ts).unwrap();
    p.end_total_station().unwrap();
    line("ts: push + segment", secs(t), ts.len());
    let t = Instant::now();
    for chunk in incl.chunks(1 << 20) {
        p.push_inclinometer(chunk).unwrap();
    }
    let t_incl = secs(t);
    line("incl: push_inclinometer (rows, windows, solves)", t_incl, incl.len());
    let t = Instant::now();
    let out = p.finish().unwrap();
    line("finish", secs(t), 0);
    let t = Instant::now();
    let r = out.results_csv();
    line(&format!("results_csv ({:.1} MB)", r.len() as f64 / 1e6), secs(t), r.len());
    let t = Instant::now();
    let rr = out.residuals_csv();
    line(&format!("residuals_csv ({:.1} MB)", rr.len() as f64 / 1e6), secs(t), rr.len());
    let t = Instant::now();
    let e = out.stderr_text();
    line("stderr_text", secs(t), e.len());
    println!("input {mb:.1} MB, {} cycles", out.cycles.len());
}
