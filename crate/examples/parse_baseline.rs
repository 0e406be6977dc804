//! Baseline for the throughput benchmark: only parse the logs with the `csv` crate (comment
//! lines skipped, every numeric field parsed to f64, times left as bytes), no solving.
//! `cargo run --release --example parse_baseline -- ts.csv incl.csv` prints bytes, rows, seconds
//! and MB/s on one line per file and a `total` line.

use std::time::Instant;

fn parse(path: &str) -> (u64, u64, f64) {
    let bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    let t = Instant::now();
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut first = [0u8; 4096];
    let delim = {
        use std::io::Read;
        let n = std::fs::File::open(path)
            .and_then(|mut f| f.read(&mut first))
            .unwrap_or(0);
        let head = first[..n]
            .split(|&b| b == b'\n')
            .find(|l| !l.starts_with(b"#"))
            .unwrap_or(b"");
        [b';', b'\t']
            .into_iter()
            .find(|d| head.contains(d))
            .unwrap_or(b',')
    };
    let mut rdr = csv::ReaderBuilder::new()
        .delimiter(delim)
        .comment(Some(b'#'))
        .flexible(true)
        .buffer_capacity(1 << 20)
        .from_reader(file);
    let mut rec = csv::ByteRecord::new();
    let (mut rows, mut sum) = (0u64, 0.0f64);
    while rdr.read_byte_record(&mut rec).unwrap_or(false) {
        rows += 1;
        for f in rec.iter().skip(1) {
            let text = std::str::from_utf8(f).unwrap_or("");
            let v = text
                .parse::<f64>()
                .or_else(|_| text.replacen(',', ".", 1).parse::<f64>());
            if let Ok(v) = v {
                sum += v;
            }
        }
    }
    std::hint::black_box(sum);
    (bytes, rows, t.elapsed().as_secs_f64())
}

fn main() {
    let files: Vec<String> = std::env::args().skip(1).collect();
    assert!(!files.is_empty(), "usage: parse_baseline FILE...");
    let (mut tb, mut tt) = (0u64, 0.0);
    for f in &files {
        let (b, r, s) = parse(f);
        println!(
            "{f}: {b} bytes, {r} rows, {s:.3} s, {:.1} MB/s",
            b as f64 / 1e6 / s
        );
        tb += b;
        tt += s;
    }
    println!(
        "total: {tb} bytes, {tt:.3} s, {:.1} MB/s",
        tb as f64 / 1e6 / tt
    );
}
