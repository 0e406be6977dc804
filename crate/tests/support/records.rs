//! The rows `ChunkedCsv` makes of a text without a header line, for the reader tests
//! (`reader_fast_path.rs`, `reader_lines.rs`; included with `#[path]`, so that the wasm test
//! builds have it too).

use shieldpose::pipeline::{ChunkedCsv, Delimiter, DelimiterChoice, LineError, ReadOptions};

/// A data row: its physical line and its fields (or the line's error).
pub type Record = (u64, Result<Vec<String>, LineError>);

/// Every data row of `text` (no header line), fed in chunks of `chunk` bytes.
pub fn records(text: &[u8], d: u8, chunk: usize) -> Vec<Record> {
    let mut c = ChunkedCsv::with_options(ReadOptions {
        header: false,
        delimiter: DelimiterChoice::Fixed(Delimiter::Byte(d)),
        ..ReadOptions::default()
    });
    let mut out = Vec::new();
    let mut on = |_: &_, line: u64, f: Result<&[&str], LineError>| {
        out.push((line, f.map(|f| f.iter().map(|s| s.to_string()).collect())));
    };
    for part in text.chunks(chunk) {
        c.push_records(part, &mut on).expect("no header to fail");
    }
    c.finish_records(&mut on).expect("no header to fail");
    out
}
