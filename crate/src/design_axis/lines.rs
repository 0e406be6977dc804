//! Line numbers as an editor counts them (formats.md 1.1 "Reading rules"): LF, CRLF and a lone
//! CR each end a line (CR CR LF is a line and an empty line).

/// Byte offsets of the line starts of a text.
#[derive(Debug, Clone)]
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    /// Indexes `bytes` in O(n).
    pub fn new(bytes: &[u8]) -> LineIndex {
        let mut starts = vec![0];
        let mut i = 0;
        while i < bytes.len() {
            match bytes[i] {
                b'\n' => starts.push(i + 1),
                b'\r' => {
                    if bytes.get(i + 1) == Some(&b'\n') {
                        i += 1;
                    }
                    starts.push(i + 1);
                }
                _ => {}
            }
            i += 1;
        }
        LineIndex { starts }
    }

    /// 1-based line of a byte offset.
    pub fn line(&self, byte: usize) -> usize {
        self.starts.partition_point(|&s| s <= byte).max(1)
    }

    /// 1-based line of roxmltree's `TextPos` (its rows count `\n` only, its columns are
    /// characters from 1).
    pub fn line_of_text_pos(&self, text: &str, row: u32, col: u32) -> usize {
        self.line(self.offset_of_text_pos(text, row, col))
    }

    /// The byte offset of roxmltree's `TextPos` in `text`.
    pub fn offset_of_text_pos(&self, text: &str, row: u32, col: u32) -> usize {
        let mut at = 0;
        for _ in 1..row {
            match text[at..].find('\n') {
                Some(k) => at += k + 1,
                None => break,
            }
        }
        let rest = &text[at..];
        let off = rest
            .char_indices()
            .nth(col.saturating_sub(1) as usize)
            .map_or(rest.len(), |(k, _)| k);
        at + off
    }

    /// 1-based column, in characters, of a byte offset of `text` in its (editor's) line.
    pub fn column(&self, text: &str, byte: usize) -> usize {
        let start = self.starts[self.line(byte) - 1];
        let end = byte.min(text.len());
        text.get(start..end).map_or(1, |s| s.chars().count() + 1)
    }
}

/// The lines of `text` with their line ends (LF, CRLF or a lone CR), as an editor counts them.
pub fn lines_inclusive(text: &str) -> Vec<&str> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let (mut start, mut i) = (0, 0);
    while i < b.len() {
        match b[i] {
            b'\n' => {
                out.push(&text[start..=i]);
                start = i + 1;
            }
            b'\r' => {
                if b.get(i + 1) == Some(&b'\n') {
                    i += 1;
                }
                out.push(&text[start..=i]);
                start = i + 1;
            }
            _ => {}
        }
        i += 1;
    }
    if start < b.len() {
        out.push(&text[start..]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn editor_line_ends() {
        let t = b"a\nb\r\nc\rd\r\r\ne";
        let ix = LineIndex::new(t);
        let line = |c: u8| ix.line(t.iter().position(|&b| b == c).unwrap());
        assert_eq!(
            [line(b'a'), line(b'b'), line(b'c'), line(b'd'), line(b'e')],
            [1, 2, 3, 4, 6]
        );
        let t = "a\nb\r\nc\rd\r\r\ne";
        assert_eq!(
            lines_inclusive(t),
            ["a\n", "b\r\n", "c\r", "d\r", "\r\n", "e"]
        );
    }
}
