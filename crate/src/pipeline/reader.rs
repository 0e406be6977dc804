//! Chunked CSV reading (formats.md "Reading rules for every CSV"): BOM, comment and blank lines,
//! header detection, the delimiter taken from the header line, trimmed fields and physical
//! 1-based line numbers. Bytes come in chunks of any size; complete lines are handed to the `csv`
//! crate as they arrive, so memory holds at most one chunk plus one partial line. Comment and
//! blank lines are dropped here (not by the csv crate), each kept line carrying its physical
//! number, so numbering holds with CRLF, comments and blank lines anywhere.
//!
//! Limitation: a quoted field spanning a line break is not supported (log files have none).

use csv::{ByteRecord, ReaderBuilder, Trim};

/// Delimiter and decimal-separator rules of one file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dialect {
    pub delimiter: u8,
    /// `0,6028` is a number: only with `;` or tab delimiters.
    pub decimal_comma: bool,
}

impl Dialect {
    /// The delimiter is the most frequent of `,` `;` tab in the header line (`,` when none).
    pub fn detect(header_line: &[u8]) -> Dialect {
        let count = |c: u8| header_line.iter().filter(|&&b| b == c).count();
        let delimiter = [b',', b';', b'\t']
            .into_iter()
            .max_by_key(|&c| (count(c), c == b','))
            .filter(|&c| count(c) > 0)
            .unwrap_or(b',');
        Dialect {
            delimiter,
            decimal_comma: delimiter != b',',
        }
    }
}

/// The header line: column names as spelled (trimmed), where it is, and the file's dialect.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    pub names: Vec<String>,
    pub line: u64,
    pub dialect: Dialect,
}

impl Header {
    /// Index of a column by case-insensitive trimmed name (the first one when repeated).
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n.eq_ignore_ascii_case(name))
    }
}

/// One data row: its physical line and its trimmed fields (`None` when not valid UTF-8).
#[derive(Debug, Clone, PartialEq)]
pub struct RawRow {
    pub line: u64,
    pub fields: Option<Vec<String>>,
}

/// A push parser: feed chunks, get the header once and then the data rows.
///
/// Lines are cut at `\n` here (their physical number counted exactly); a line that is neither
/// blank nor a comment goes through the `csv` crate's tokenizer (`csv_core`, reused for every
/// line) straight from the caller's chunk. Only a line split across two chunks is copied (into
/// a small carry buffer). The fields are lent to the callback as trimmed `&str`s, without
/// allocating.
#[derive(Debug)]
pub struct ChunkedCsv {
    /// The partial line at the end of the last chunk.
    carry: Vec<u8>,
    /// Physical lines seen so far.
    lines_before: u64,
    bom_checked: bool,
    header: Option<Header>,
    core: csv_core::Reader,
    out: Vec<u8>,
    ends: Vec<usize>,
}

impl Default for ChunkedCsv {
    fn default() -> Self {
        ChunkedCsv {
            carry: Vec::new(),
            lines_before: 0,
            bom_checked: false,
            header: None,
            core: csv_core::Reader::new(),
            out: vec![0; 256],
            ends: vec![0; 32],
        }
    }
}

const BOM: &[u8] = b"\xEF\xBB\xBF";

/// Fields lent to a callback: `None` when the row is not valid UTF-8.
pub type Fields<'a> = Option<&'a [&'a str]>;

impl ChunkedCsv {
    pub fn new() -> Self {
        Self::default()
    }

    /// The header, once its line has arrived.
    pub fn header(&self) -> Option<&Header> {
        self.header.as_ref()
    }

    /// Adds bytes; calls `row` for every complete data row.
    pub fn push(&mut self, chunk: &[u8], on_row: &mut dyn FnMut(&Header, RawRow)) {
        self.push_records(chunk, &mut |h, line, f| on_row(h, raw_row(line, f)));
    }

    /// Processes the last, unterminated line.
    pub fn finish(&mut self, on_row: &mut dyn FnMut(&Header, RawRow)) {
        self.finish_records(&mut |h, line, f| on_row(h, raw_row(line, f)));
    }

    /// Adds bytes; lends every complete data row (its physical line and trimmed fields).
    pub fn push_records(&mut self, chunk: &[u8], on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>)) {
        if !self.bom_checked {
            self.carry.extend_from_slice(chunk);
            if self.carry.len() < BOM.len() && BOM.starts_with(&self.carry) {
                return;
            }
            let mut start = std::mem::take(&mut self.carry);
            if start.starts_with(BOM) {
                start.drain(..BOM.len());
            }
            self.bom_checked = true;
            self.feed(&start, on_rec);
            return;
        }
        self.feed(chunk, on_rec);
    }

    /// `finish` for `push_records`.
    pub fn finish_records(&mut self, on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>)) {
        if !self.bom_checked {
            if self.carry.starts_with(BOM) {
                self.carry.drain(..BOM.len());
            }
            self.bom_checked = true;
        }
        let last = std::mem::take(&mut self.carry);
        if !last.is_empty() {
            self.line(&last, on_rec);
        }
    }

    fn feed(&mut self, mut data: &[u8], on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>)) {
        if !self.carry.is_empty() {
            let Some(i) = memchr::memchr(b'\n', data) else {
                self.carry.extend_from_slice(data);
                return;
            };
            let mut line = std::mem::take(&mut self.carry);
            line.extend_from_slice(&data[..i]);
            self.line(&line, on_rec);
            line.clear();
            self.carry = line;
            data = &data[i + 1..];
        }
        while let Some(i) = memchr::memchr(b'\n', data) {
            if i > 0 && data[i - 1] != b'\r' && self.header.is_some() {
                self.line_nl(&data[..=i], on_rec);
            } else {
                self.line(&data[..i], on_rec);
            }
            data = &data[i + 1..];
        }
        self.carry.extend_from_slice(data);
    }

    /// One physical data line ending in `\n` (not `\r\n`): tokenized with its terminator.
    fn line_nl(&mut self, line: &[u8], on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>)) {
        self.lines_before += 1;
        if skip(&line[..line.len() - 1]) {
            return;
        }
        self.tokenize(line, 1, on_rec);
    }

    /// One physical line without its `\n`.
    fn line(&mut self, line: &[u8], on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>)) {
        self.lines_before += 1;
        let text = line.strip_suffix(b"\r").unwrap_or(line);
        if skip(text) {
            return;
        }
        if self.header.is_none() {
            let dialect = Dialect::detect(text);
            let mut rows = ReaderBuilder::new()
                .has_headers(false)
                .flexible(true)
                .delimiter(dialect.delimiter)
                .trim(Trim::All)
                .from_reader(text);
            let mut rec = ByteRecord::new();
            let names = match rows.read_byte_record(&mut rec) {
                Ok(true) => rec
                    .iter()
                    .map(|f| String::from_utf8_lossy(f).trim().to_string())
                    .collect(),
                _ => Vec::new(),
            };
            self.core = csv_core::ReaderBuilder::new()
                .delimiter(dialect.delimiter)
                .build();
            self.header = Some(Header {
                names,
                line: self.lines_before,
                dialect,
            });
            return;
        }
        self.tokenize(text, 0, on_rec);
    }

    /// Tokenizes one line's text (`stage` 0) or text and `\n` (`stage` 1). After the text, a
    /// `\n` ends the record; a record still open then (in quotes) is ended by the end of input,
    /// and the tokenizer is reset.
    fn tokenize(
        &mut self,
        text: &[u8],
        mut stage: u8,
        on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>),
    ) {
        let Some(header) = &self.header else { return };
        let line_no = self.lines_before;
        let mut input = text;
        let (mut nout, mut nend) = (0usize, 0usize);
        loop {
            let (res, i, o, e) =
                self.core
                    .read_record(input, &mut self.out[nout..], &mut self.ends[nend..]);
            input = &input[i..];
            nout += o;
            nend += e;
            use csv_core::ReadRecordResult as R;
            match res {
                R::OutputFull => {
                    let n = self.out.len() * 2;
                    self.out.resize(n, 0);
                }
                R::OutputEndsFull => {
                    let n = self.ends.len() * 2;
                    self.ends.resize(n, 0);
                }
                R::Record => {
                    emit(
                        header,
                        line_no,
                        &self.out[..nout],
                        &self.ends[..nend],
                        on_rec,
                    );
                    (nout, nend) = (0, 0);
                    if input.is_empty() {
                        if stage == 2 {
                            self.core.reset();
                        }
                        return;
                    }
                }
                R::InputEmpty if stage == 0 => {
                    stage = 1;
                    input = b"\n";
                }
                R::InputEmpty if stage == 1 => {
                    stage = 2;
                    input = b"";
                }
                R::InputEmpty | R::End => {
                    self.core.reset();
                    return;
                }
            }
        }
    }
}

/// A blank or comment line.
fn skip(text: &[u8]) -> bool {
    match text.first() {
        None | Some(b'#') => true,
        Some(b) => b.is_ascii_whitespace() && text.trim_ascii().is_empty(),
    }
}

/// `str::trim`, quicker when there is nothing to trim.
fn trim(s: &str) -> &str {
    let b = s.as_bytes();
    match (b.first(), b.last()) {
        (Some(&f), Some(&l)) if f.is_ascii_graphic() && l.is_ascii_graphic() => s,
        _ => s.trim(),
    }
}

/// Lends one tokenized record as trimmed `&str`s (no allocation up to 32 fields).
fn emit(
    header: &Header,
    line: u64,
    bytes: &[u8],
    ends: &[usize],
    on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>),
) {
    let text = match std::str::from_utf8(bytes) {
        Ok(t) if ends.iter().all(|&e| t.is_char_boundary(e)) => t,
        _ => return on_rec(header, line, None),
    };
    let field = |k: usize| trim(&text[if k == 0 { 0 } else { ends[k - 1] }..ends[k]]);
    if ends.len() <= 32 {
        let mut buf = [""; 32];
        for (k, b) in buf.iter_mut().enumerate().take(ends.len()) {
            *b = field(k);
        }
        on_rec(header, line, Some(&buf[..ends.len()]));
    } else {
        let v: Vec<&str> = (0..ends.len()).map(field).collect();
        on_rec(header, line, Some(&v));
    }
}

fn raw_row(line: u64, f: Fields<'_>) -> RawRow {
    RawRow {
        line,
        fields: f.map(|f| f.iter().map(|s| s.to_string()).collect()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(text: &[u8], chunk: usize) -> (Header, Vec<RawRow>) {
        let mut c = ChunkedCsv::new();
        let mut out = Vec::new();
        for part in text.chunks(chunk) {
            c.push(part, &mut |_, r| out.push(r));
        }
        c.finish(&mut |_, r| out.push(r));
        (c.header().cloned().expect("header"), out)
    }

    #[test]
    fn physical_lines_with_bom_crlf_comments_and_blanks() {
        let text = b"\xEF\xBB\xBF# title\r\n\r\nTime; Point ;X\r\n1,5;P1;2,5\r\n# again\r\n\r\n2;P2;3\r\n3;P3;4";
        for chunk in [1, 2, 3, 5, 7, 1000] {
            let (h, r) = rows(text, chunk);
            assert_eq!(h.names, ["Time", "Point", "X"]);
            assert_eq!(h.line, 3);
            assert_eq!(
                h.dialect,
                Dialect {
                    delimiter: b';',
                    decimal_comma: true
                }
            );
            let lines: Vec<u64> = r.iter().map(|r| r.line).collect();
            assert_eq!(lines, [4, 7, 8], "chunk {chunk}");
            assert_eq!(r[0].fields.as_deref().unwrap(), ["1,5", "P1", "2,5"]);
        }
    }

    #[test]
    fn delimiters() {
        assert_eq!(Dialect::detect(b"time\tpitch\troll").delimiter, b'\t');
        assert_eq!(
            Dialect::detect(b"time,pitch,roll"),
            Dialect {
                delimiter: b',',
                decimal_comma: false
            }
        );
        let (h, r) = rows(b"time\tpitch\troll\n1\t0,5\t0,25\n", 4);
        assert_eq!(h.dialect.delimiter, b'\t');
        assert_eq!(r[0].fields.as_deref().unwrap(), ["1", "0,5", "0,25"]);
    }
}
