//! Criterion benchmarks of the log pipeline on a simulated drive (`shieldpose::simulate`, 500
//! cycles, 3 prisms, 10 Hz, ≈ 2.4 MB of logs): the whole run, the exports, the HTML report, and
//! the baseline of merely parsing the same bytes with the csv crate. Throughput in input bytes.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use shieldpose::pipeline::{Output, Pipeline};
use shieldpose::simulate::{simulate_to_strings, Drive, SimConfig};
use std::hint::black_box;

fn drive() -> Drive {
    simulate_to_strings(&SimConfig {
        cycles: 500,
        seed: 5,
        blunders: 5,
        bad_rows: 6,
        dropouts: 0.02,
        ..SimConfig::default()
    })
    .unwrap()
}

fn run(d: &Drive) -> Output {
    let mut p = Pipeline::from_project_json(&d.project, "ts.csv", "incl.csv").unwrap();
    p.push_total_station(d.ts.as_bytes()).unwrap();
    p.end_total_station().unwrap();
    for c in d.incl.as_bytes().chunks(1 << 20) {
        p.push_inclinometer(c).unwrap();
    }
    p.finish().unwrap()
}

fn csv_parse(bytes: &[u8]) -> f64 {
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(bytes);
    let mut rec = csv::ByteRecord::new();
    let mut sum = 0.0;
    while rdr.read_byte_record(&mut rec).unwrap_or(false) {
        for f in rec.iter().skip(1) {
            if let Ok(v) = std::str::from_utf8(f).unwrap_or("").parse::<f64>() {
                sum += v;
            }
        }
    }
    sum
}

fn benches(c: &mut Criterion) {
    let d = drive();
    let bytes = (d.ts.len() + d.incl.len()) as u64;
    let mut g = c.benchmark_group("pipeline_500_cycles");
    g.sample_size(10);
    g.throughput(Throughput::Bytes(bytes));
    g.bench_function("solve", |b| b.iter(|| black_box(run(&d))));
    g.bench_function("csv_parse_baseline", |b| {
        b.iter(|| black_box(csv_parse(d.ts.as_bytes()) + csv_parse(d.incl.as_bytes())))
    });
    let out = run(&d);
    g.bench_function("results_and_residuals_csv", |b| {
        b.iter(|| black_box((out.results_csv(), out.residuals_csv())))
    });
    g.bench_function("report_html", |b| b.iter(|| black_box(out.report_html())));
    g.finish();
    let mut g = c.benchmark_group("simulate");
    g.sample_size(10);
    g.throughput(Throughput::Bytes(bytes));
    g.bench_function("simulate_500_cycles", |b| b.iter(|| black_box(drive())));
    g.finish();
}

criterion_group!(pipeline, benches);
criterion_main!(pipeline);
