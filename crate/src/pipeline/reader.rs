//! Chunked CSV reading (formats.md "Reading rules for every CSV" and, for `skip_lines`,
//! `header`, `delimiter` and `decimal`, "Import mapping"): BOM, comment and blank lines, header
//! detection, the delimiter taken from the header line, RFC 4180 quoting, trimmed fields and
//! physical 1-based line numbers.
//!
//! Bytes come in chunks of any size. LF, CRLF and a lone CR each end a line (CR CR LF is a line
//! and an empty line), also when the CR and the LF arrive in different chunks. Complete lines are
//! handed to `csv-core`'s tokenizer straight from the chunk; only a line split across two chunks
//! is copied, into a carry buffer that never holds more than [`MAX_LINE`] bytes: a longer line is
//! dropped as it streams past and reported once its end arrives ([`LineError::TooLong`]), so a
//! 300 MB line (or endless NULs) takes no more memory than a short one.

use super::plain_line::split_plain;

/// The longest line read (bytes, without its line end): 1 MiB.
pub const MAX_LINE: usize = 1 << 20;

/// Why a whole physical line cannot be read (a rejection with column `-`; on the header line
/// the run stops).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LineError {
    /// Longer than [`MAX_LINE`] bytes.
    TooLong,
    /// Not valid UTF-8.
    InvalidUtf8,
    /// The line ends inside a quoted field.
    OpenQuote,
}

impl std::fmt::Display for LineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LineError::TooLong => "line longer than 1 MiB",
            LineError::InvalidUtf8 => "row is not valid UTF-8",
            LineError::OpenQuote => "line ends inside a quoted field",
        })
    }
}

/// The field separator of a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Delimiter {
    /// One byte: `,`, `;` or tab (RFC 4180 quoting).
    Byte(u8),
    /// Runs of spaces and tabs; leading and trailing spaces make no field; no quoting.
    Whitespace,
    /// The whole trimmed line is one field (the `nivel` inclinometer format).
    Line,
}

/// `delimiter` of the import mapping: detected from the header line, or given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DelimiterChoice {
    #[default]
    Auto,
    Fixed(Delimiter),
}

/// `decimal` of the import mapping.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DecimalChoice {
    /// `0,6028` only with a `;`, tab or whitespace delimiter.
    #[default]
    Auto,
    Dot,
    Comma,
}

/// How a file is cut into lines, header and fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReadOptions {
    /// Physical lines skipped at the start (still counted in line numbers).
    pub skip_lines: u64,
    /// Whether the first kept line is a header.
    pub header: bool,
    pub delimiter: DelimiterChoice,
    pub decimal: DecimalChoice,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            skip_lines: 0,
            header: true,
            delimiter: DelimiterChoice::Auto,
            decimal: DecimalChoice::Auto,
        }
    }
}

/// Delimiter and decimal-separator rules of one file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Dialect {
    pub delimiter: Delimiter,
    /// `0,6028` is a number.
    pub decimal_comma: bool,
}

/// The most frequent of tab, `;`, `,` outside quotes (ties in that order; `,` when none).
pub fn detect_delimiter(line: &[u8]) -> u8 {
    let (mut counts, mut quoted) = ([0usize; 3], false);
    for &b in line {
        match b {
            b'"' => quoted = !quoted,
            b'\t' if !quoted => counts[0] += 1,
            b';' if !quoted => counts[1] += 1,
            b',' if !quoted => counts[2] += 1,
            _ => {}
        }
    }
    let mut best = 2;
    for k in [1, 0] {
        if counts[k] >= counts[best] && counts[k] > 0 {
            best = k;
        }
    }
    [b'\t', b';', b','][best]
}

impl Dialect {
    /// The dialect of a file whose first kept line (header or, without one, first data line) is
    /// `line`.
    pub fn detect(line: &[u8]) -> Dialect {
        Dialect::with(line, &ReadOptions::default())
    }

    fn with(line: &[u8], o: &ReadOptions) -> Dialect {
        let delimiter = match o.delimiter {
            DelimiterChoice::Auto => Delimiter::Byte(detect_delimiter(line)),
            DelimiterChoice::Fixed(d) => d,
        };
        let decimal_comma = match o.decimal {
            DecimalChoice::Dot => false,
            DecimalChoice::Comma => true,
            DecimalChoice::Auto => matches!(
                delimiter,
                Delimiter::Byte(b';' | b'\t') | Delimiter::Whitespace
            ),
        };
        Dialect {
            delimiter,
            decimal_comma,
        }
    }
}

/// The header line: column names as spelled (trimmed), where it is, and the file's dialect.
/// Without a header line (`header: false`), `names` is empty and `present` false.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    pub names: Vec<String>,
    pub line: u64,
    pub dialect: Dialect,
    pub present: bool,
}

impl Header {
    /// Index of a column by case-insensitive trimmed name (the first one when repeated): the
    /// case of ASCII, Latin-1, Greek and basic Cyrillic letters is ignored (`name_case.rs`, as
    /// `char::to_lowercase` folds them, without Unicode's tables in the app's first load).
    pub fn find(&self, name: &str) -> Option<usize> {
        let name = name.trim();
        self.names
            .iter()
            .position(|n| super::name_case::same_name(n, name))
    }

    /// The column's name as the file spells it: its header name, or without a header its
    /// 1-based number.
    pub fn column_name(&self, idx: usize) -> String {
        match self.names.get(idx) {
            Some(n) if self.present => n.clone(),
            _ => (idx + 1).to_string(),
        }
    }
}

/// One data row: its physical line and its trimmed fields.
#[derive(Debug, Clone, PartialEq)]
pub struct RawRow {
    pub line: u64,
    pub fields: Result<Vec<String>, LineError>,
}

/// Fields lent to a callback, or why the line could not be split into fields.
pub type Fields<'a> = Result<&'a [&'a str], LineError>;

/// The header line could not be read: the run stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HeaderError {
    pub line: u64,
    pub reason: LineError,
}

/// A push parser: feed chunks, get the header once and then the data rows.
#[derive(Debug)]
pub struct ChunkedCsv {
    options: ReadOptions,
    /// The partial line at the end of the last chunk (at most [`MAX_LINE`] bytes).
    carry: Vec<u8>,
    /// The current line is longer than [`MAX_LINE`]: its bytes are being dropped.
    overlong: bool,
    /// The last line ended with a CR at the end of a chunk: a leading LF is its CRLF's.
    after_cr: bool,
    /// The first bytes, until they are known to be a BOM or not.
    bom: Vec<u8>,
    bom_checked: bool,
    /// Physical lines seen so far.
    lines_before: u64,
    header: Option<Header>,
    header_error: Option<HeaderError>,
    core: csv_core::Reader,
    out: Vec<u8>,
    ends: Vec<usize>,
}

impl Default for ChunkedCsv {
    fn default() -> Self {
        ChunkedCsv::with_options(ReadOptions::default())
    }
}

const BOM: &[u8] = b"\xEF\xBB\xBF";

impl ChunkedCsv {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn with_options(options: ReadOptions) -> Self {
        ChunkedCsv {
            options,
            carry: Vec::new(),
            overlong: false,
            after_cr: false,
            bom: Vec::new(),
            bom_checked: false,
            lines_before: 0,
            header: None,
            header_error: None,
            core: csv_core::Reader::new(),
            out: vec![0; 256],
            ends: vec![0; 32],
        }
    }

    /// The header, once its line has arrived.
    pub fn header(&self) -> Option<&Header> {
        self.header.as_ref()
    }

    /// Physical lines seen so far (complete ones).
    pub fn lines(&self) -> u64 {
        self.lines_before
    }

    /// Adds bytes; calls `row` for every complete data row.
    pub fn push(
        &mut self,
        chunk: &[u8],
        on_row: &mut dyn FnMut(&Header, RawRow),
    ) -> Result<(), HeaderError> {
        self.push_records(chunk, &mut |h, line, f| on_row(h, raw_row(line, f)))
    }

    /// Processes the last, unterminated line.
    pub fn finish(&mut self, on_row: &mut dyn FnMut(&Header, RawRow)) -> Result<(), HeaderError> {
        self.finish_records(&mut |h, line, f| on_row(h, raw_row(line, f)))
    }

    /// Adds bytes; lends every complete data row (its physical line and trimmed fields).
    pub fn push_records(
        &mut self,
        chunk: &[u8],
        on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>),
    ) -> Result<(), HeaderError> {
        if let Some(e) = self.header_error {
            return Err(e);
        }
        let mut chunk = chunk;
        if !self.bom_checked {
            let need = (BOM.len() - self.bom.len()).min(chunk.len());
            self.bom.extend_from_slice(&chunk[..need]);
            chunk = &chunk[need..];
            if self.bom.len() < BOM.len() && BOM.starts_with(&self.bom) {
                return Ok(());
            }
            self.bom_checked = true;
            let head = std::mem::take(&mut self.bom);
            if head != BOM {
                self.feed(&head, on_rec);
            }
        }
        self.feed(chunk, on_rec);
        self.header_error.map_or(Ok(()), Err)
    }

    /// `finish` for `push_records`.
    pub fn finish_records(
        &mut self,
        on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>),
    ) -> Result<(), HeaderError> {
        if let Some(e) = self.header_error {
            return Err(e);
        }
        if !self.bom_checked {
            self.bom_checked = true;
            let head = std::mem::take(&mut self.bom);
            self.feed(&head, on_rec);
        }
        if self.overlong || !self.carry.is_empty() {
            self.end_line(b"", on_rec);
        }
        self.header_error.map_or(Ok(()), Err)
    }

    fn feed(&mut self, mut data: &[u8], on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>)) {
        if self.after_cr && !data.is_empty() {
            self.after_cr = false;
            if data[0] == b'\n' {
                data = &data[1..];
            }
        }
        while let Some(i) = memchr::memchr2(b'\n', b'\r', data) {
            if self.header_error.is_some() {
                return;
            }
            self.end_line(&data[..i], on_rec);
            let mut next = i + 1;
            if data[i] == b'\r' {
                match data.get(next) {
                    Some(b'\n') => next += 1,
                    Some(_) => {}
                    None => self.after_cr = true,
                }
            }
            data = &data[next..];
        }
        if self.overlong || data.is_empty() {
            return;
        }
        if self.carry.len() + data.len() > MAX_LINE {
            self.overlong = true;
            self.carry = Vec::new();
            if self.header.is_none() && self.options.header && self.past_skip() {
                self.header_error = Some(HeaderError {
                    line: self.lines_before + 1,
                    reason: LineError::TooLong,
                });
            }
            return;
        }
        self.carry.extend_from_slice(data);
    }

    /// Whether the next line is past the `skip_lines`.
    fn past_skip(&self) -> bool {
        self.lines_before >= self.options.skip_lines
    }

    /// A line end after `tail` (the line's bytes in this chunk).
    fn end_line(&mut self, tail: &[u8], on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>)) {
        if self.overlong || self.carry.len() + tail.len() > MAX_LINE {
            self.overlong = false;
            self.carry.clear();
            self.lines_before += 1;
            self.too_long(on_rec);
            return;
        }
        if self.carry.is_empty() {
            self.line(tail, on_rec);
        } else {
            let mut line = std::mem::take(&mut self.carry);
            line.extend_from_slice(tail);
            self.line(&line, on_rec);
            line.clear();
            self.carry = line;
        }
    }

    fn too_long(&mut self, on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>)) {
        if self.lines_before <= self.options.skip_lines {
            return;
        }
        match &self.header {
            Some(h) => on_rec(h, self.lines_before, Err(LineError::TooLong)),
            None if self.options.header => {
                self.header_error = Some(HeaderError {
                    line: self.lines_before,
                    reason: LineError::TooLong,
                })
            }
            // Without a header line the dialect comes from the first data line: an overlong
            // one is rejected against a provisional dialect that the next line replaces.
            None => {
                let h = Header {
                    names: Vec::new(),
                    line: self.lines_before,
                    dialect: Dialect::with(b"", &self.options),
                    present: false,
                };
                on_rec(&h, self.lines_before, Err(LineError::TooLong));
            }
        }
    }

    /// One physical line without its line end.
    fn line(&mut self, text: &[u8], on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>)) {
        self.lines_before += 1;
        if self.lines_before <= self.options.skip_lines || skip(text) {
            return;
        }
        if self.header.is_none() {
            let dialect = Dialect::with(text, &self.options);
            self.core = csv_core::ReaderBuilder::new()
                .delimiter(match dialect.delimiter {
                    Delimiter::Byte(b) => b,
                    _ => b',',
                })
                .build();
            let mut header = Header {
                names: Vec::new(),
                line: self.lines_before,
                dialect,
                present: self.options.header,
            };
            if self.options.header {
                let mut names = Vec::new();
                self.tokenize(&header, text, &mut |_, _, f| match f {
                    Ok(f) => names = f.iter().map(|s| s.to_string()).collect(),
                    Err(e) => names.push(e.to_string()),
                });
                if std::str::from_utf8(text).is_err() {
                    self.header_error = Some(HeaderError {
                        line: self.lines_before,
                        reason: LineError::InvalidUtf8,
                    });
                    return;
                }
                header.names = names;
                self.header = Some(header);
                return;
            }
            self.header = Some(header);
        }
        let Some(header) = self.header.take() else {
            return;
        };
        self.tokenize(&header, text, on_rec);
        self.header = Some(header);
    }

    /// Splits one line's text into fields and lends them.
    fn tokenize(
        &mut self,
        header: &Header,
        text: &[u8],
        on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>),
    ) {
        let line_no = self.lines_before;
        match header.dialect.delimiter {
            // Without a quote, csv-core's record is the line cut at every delimiter.
            Delimiter::Byte(d) if d.is_ascii() && split_plain(header, line_no, text, d, on_rec) => {
                return;
            }
            Delimiter::Byte(_) => {}
            Delimiter::Whitespace | Delimiter::Line => {
                let Ok(t) = std::str::from_utf8(text) else {
                    return on_rec(header, line_no, Err(LineError::InvalidUtf8));
                };
                if header.dialect.delimiter == Delimiter::Line {
                    return on_rec(header, line_no, Ok(&[t.trim()]));
                }
                let mut buf = [""; 32];
                let mut n = 0;
                let mut more = Vec::new();
                for f in t.split([' ', '\t']).filter(|f| !f.is_empty()) {
                    if n < buf.len() {
                        buf[n] = trim(f);
                        n += 1;
                    } else {
                        if more.is_empty() {
                            more.extend_from_slice(&buf);
                        }
                        more.push(f);
                    }
                }
                let fields = if more.is_empty() { &buf[..n] } else { &more };
                return on_rec(header, line_no, Ok(fields));
            }
        }
        let mut input = text;
        let mut stage = 0u8;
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
                    if stage == 2 {
                        // The line ended inside quotes: the record was closed by the end of
                        // the input.
                        self.core.reset();
                        return on_rec(header, line_no, Err(LineError::OpenQuote));
                    }
                    emit(
                        header,
                        line_no,
                        &self.out[..nout],
                        &self.ends[..nend],
                        on_rec,
                    );
                    if input.is_empty() {
                        return;
                    }
                    (nout, nend) = (0, 0);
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
pub(super) fn trim(s: &str) -> &str {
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
        _ => return on_rec(header, line, Err(LineError::InvalidUtf8)),
    };
    let field = |k: usize| trim(&text[if k == 0 { 0 } else { ends[k - 1] }..ends[k]]);
    if ends.len() <= 32 {
        let mut buf = [""; 32];
        for (k, b) in buf.iter_mut().enumerate().take(ends.len()) {
            *b = field(k);
        }
        on_rec(header, line, Ok(&buf[..ends.len()]));
    } else {
        let v: Vec<&str> = (0..ends.len()).map(field).collect();
        on_rec(header, line, Ok(&v));
    }
}

fn raw_row(line: u64, f: Fields<'_>) -> RawRow {
    RawRow {
        line,
        fields: f.map(|f| f.iter().map(|s| s.to_string()).collect()),
    }
}

/// At most 60 characters (Unicode scalar values) of a field for a message, then `…`.
pub fn quote_field(s: &str) -> String {
    match s.char_indices().nth(60) {
        None => s.to_string(),
        Some((i, _)) => format!("{}…", &s[..i]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows_with(text: &[u8], chunk: usize, o: ReadOptions) -> (Header, Vec<RawRow>) {
        let mut c = ChunkedCsv::with_options(o);
        let mut out = Vec::new();
        for part in text.chunks(chunk) {
            c.push(part, &mut |_, r| out.push(r)).expect("push");
        }
        c.finish(&mut |_, r| out.push(r)).expect("finish");
        (c.header().cloned().expect("header"), out)
    }

    fn rows(text: &[u8], chunk: usize) -> (Header, Vec<RawRow>) {
        rows_with(text, chunk, ReadOptions::default())
    }

    #[test]
    fn columns_are_found_ignoring_case() {
        let h = Header {
            names: ["Cycle", "TIME", "Höhe", "ΣΤΑΘΜΟΣ", "time"]
                .map(String::from)
                .to_vec(),
            line: 1,
            dialect: Dialect {
                delimiter: Delimiter::Byte(b','),
                decimal_comma: false,
            },
            present: true,
        };
        assert_eq!(h.find("cycle"), Some(0));
        assert_eq!(h.find(" CYCLE "), Some(0));
        // the first of two names that differ in case only
        assert_eq!(h.find("Time"), Some(1));
        assert_eq!(h.find("Höhe"), Some(2));
        assert_eq!(h.find("HöHE"), Some(2));
        assert_eq!(h.find("HÖHE"), Some(2));
        assert_eq!(h.find("ΣΤΑΘΜΟΣ"), Some(3));
        assert_eq!(h.find("σταθμος"), Some(3));
        assert_eq!(h.find("Hohe"), None);
        assert_eq!(h.find("station"), None);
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
                    delimiter: Delimiter::Byte(b';'),
                    decimal_comma: true
                }
            );
            let lines: Vec<u64> = r.iter().map(|r| r.line).collect();
            assert_eq!(lines, [4, 7, 8], "chunk {chunk}");
            assert_eq!(r[0].fields.as_deref().unwrap(), ["1,5", "P1", "2,5"]);
        }
    }

    #[test]
    fn lone_cr_and_cr_cr_lf() {
        let text = b"a,b\r1,2\r\r\n3,4\n5,6\r";
        for chunk in [1, 2, 3, 100] {
            let (_, r) = rows(text, chunk);
            let lines: Vec<u64> = r.iter().map(|r| r.line).collect();
            assert_eq!(lines, [2, 4, 5], "chunk {chunk}");
        }
    }

    #[test]
    fn delimiters() {
        assert_eq!(detect_delimiter(b"time\tpitch\troll"), b'\t');
        assert_eq!(detect_delimiter(b"a;b,c"), b';');
        assert_eq!(detect_delimiter(b"a\tb,c"), b'\t');
        assert_eq!(detect_delimiter(b"\"a,b,c\";d"), b';');
        assert_eq!(detect_delimiter(b"abc"), b',');
        assert_eq!(
            Dialect::detect(b"time,pitch,roll"),
            Dialect {
                delimiter: Delimiter::Byte(b','),
                decimal_comma: false
            }
        );
        let (h, r) = rows(b"time\tpitch\troll\n1\t0,5\t0,25\n", 4);
        assert_eq!(h.dialect.delimiter, Delimiter::Byte(b'\t'));
        assert_eq!(r[0].fields.as_deref().unwrap(), ["1", "0,5", "0,25"]);
    }

    #[test]
    fn whitespace_skip_and_no_header() {
        let o = ReadOptions {
            skip_lines: 2,
            header: false,
            delimiter: DelimiterChoice::Fixed(Delimiter::Whitespace),
            decimal: DecimalChoice::Auto,
        };
        let (h, r) = rows_with(b"junk\nmore junk\n  1  2\t 3 \n4 5 6\n", 3, o);
        assert!(!h.present);
        assert_eq!(h.line, 3);
        assert_eq!(r[0].fields.as_deref().unwrap(), ["1", "2", "3"]);
        assert_eq!(r[1].line, 4);
        assert_eq!(h.column_name(1), "2");
    }

    #[test]
    fn quote_cut() {
        let s: String = "é".repeat(61);
        assert_eq!(quote_field(&s), format!("{}…", "é".repeat(60)));
        assert_eq!(quote_field(&s[..120]), "é".repeat(60));
    }
}
