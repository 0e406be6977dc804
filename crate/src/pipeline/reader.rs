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
        Dialect { delimiter, decimal_comma: delimiter != b',' }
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
#[derive(Debug, Default)]
pub struct ChunkedCsv {
    buf: Vec<u8>,
    /// Physical lines before `buf`.
    lines_before: u64,
    bom_checked: bool,
    header: Option<Header>,
}

const BOM: &[u8] = b"\xEF\xBB\xBF";

impl ChunkedCsv {
    pub fn new() -> Self {
        Self::default()
    }

    /// The header, once its line has arrived.
    pub fn header(&self) -> Option<&Header> {
        self.header.as_ref()
    }

    /// Adds bytes; calls `row` for every complete data row (after `on_header` once).
    pub fn push(&mut self, chunk: &[u8], on_row: &mut dyn FnMut(&Header, RawRow)) {
        self.buf.extend_from_slice(chunk);
        if !self.bom_checked {
            if self.buf.len() < BOM.len() && BOM.starts_with(&self.buf) {
                return;
            }
            self.strip_bom();
        }
        if let Some(end) = self.buf.iter().rposition(|&b| b == b'\n') {
            let rest = self.buf.split_off(end + 1);
            let done = std::mem::replace(&mut self.buf, rest);
            self.process(&done, on_row);
        }
    }

    /// Processes the last, unterminated line.
    pub fn finish(&mut self, on_row: &mut dyn FnMut(&Header, RawRow)) {
        if !self.bom_checked {
            self.strip_bom();
        }
        let done = std::mem::take(&mut self.buf);
        if !done.is_empty() {
            self.process(&done, on_row);
        }
    }

    fn strip_bom(&mut self) {
        if self.buf.starts_with(BOM) {
            self.buf.drain(..BOM.len());
        }
        self.bom_checked = true;
    }

    /// `bytes` holds whole lines (the last one possibly unterminated at the end of the file).
    fn process(&mut self, bytes: &[u8], on_row: &mut dyn FnMut(&Header, RawRow)) {
        let mut rest = bytes;
        while self.header.is_none() && !rest.is_empty() {
            let end = rest.iter().position(|&b| b == b'\n').map_or(rest.len(), |i| i + 1);
            let (line, tail) = rest.split_at(end);
            rest = tail;
            self.lines_before += 1;
            let text = line.strip_suffix(b"\n").unwrap_or(line);
            let text = text.strip_suffix(b"\r").unwrap_or(text);
            if text.trim_ascii().is_empty() || text.starts_with(b"#") {
                continue;
            }
            let dialect = Dialect::detect(text);
            let mut rows = self.rows_of(text, dialect);
            let mut rec = ByteRecord::new();
            let names = match rows.read_byte_record(&mut rec) {
                Ok(true) => rec.iter().map(|f| String::from_utf8_lossy(f).trim().to_string()).collect(),
                _ => Vec::new(),
            };
            self.header = Some(Header { names, line: self.lines_before, dialect });
        }
        let Some(header) = &self.header else { return };
        if rest.is_empty() {
            return;
        }
        // Blank and comment lines are dropped here, each kept line remembering its physical
        // number (CRLF becomes LF), so numbering never depends on how the csv crate counts.
        let mut kept = Vec::with_capacity(rest.len());
        let mut numbers = Vec::new();
        for line in rest.split_inclusive(|&b| b == b'\n') {
            self.lines_before += 1;
            let text = line.strip_suffix(b"\n").unwrap_or(line);
            let text = text.strip_suffix(b"\r").unwrap_or(text);
            if text.trim_ascii().is_empty() || text.starts_with(b"#") {
                continue;
            }
            kept.extend_from_slice(text);
            kept.push(b'\n');
            numbers.push(self.lines_before);
        }
        let mut rdr = self.rows_of(&kept, header.dialect);
        let mut rec = ByteRecord::new();
        while let Ok(true) = rdr.read_byte_record(&mut rec) {
            let k = rec.position().map_or(1, |p| p.line()).max(1) as usize;
            let line = numbers.get(k - 1).or(numbers.last()).copied().unwrap_or(self.lines_before);
            let fields = rec
                .iter()
                .map(|f| std::str::from_utf8(f).ok().map(|s| s.trim().to_string()))
                .collect::<Option<Vec<_>>>();
            on_row(header, RawRow { line, fields });
        }
    }

    fn rows_of<'a>(&self, bytes: &'a [u8], d: Dialect) -> csv::Reader<&'a [u8]> {
        ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .delimiter(d.delimiter)
            .trim(Trim::All)
            .from_reader(bytes)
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
            assert_eq!(h.dialect, Dialect { delimiter: b';', decimal_comma: true });
            let lines: Vec<u64> = r.iter().map(|r| r.line).collect();
            assert_eq!(lines, [4, 7, 8], "chunk {chunk}");
            assert_eq!(r[0].fields.as_deref().unwrap(), ["1,5", "P1", "2,5"]);
        }
    }

    #[test]
    fn delimiters() {
        assert_eq!(Dialect::detect(b"time\tpitch\troll").delimiter, b'\t');
        assert_eq!(Dialect::detect(b"time,pitch,roll"), Dialect { delimiter: b',', decimal_comma: false });
        let (h, r) = rows(b"time\tpitch\troll\n1\t0,5\t0,25\n", 4);
        assert_eq!(h.dialect.delimiter, b'\t');
        assert_eq!(r[0].fields.as_deref().unwrap(), ["1", "0,5", "0,25"]);
    }
}
