//! A project file that is no project JSON (formats.md "Project file"): serde_json's error as a
//! typed frame — its kind, line and column — around serde's text read back as typed data
//! ([`SerdeText`]: the unknown key and the known ones, the type found and expected), so that
//! the app words all of it in its language (`project.serde.*` and `serde.*` codes of
//! `crate::messages`). `Display` is serde_json's text, as the CLI has always printed it.

use super::serde_text::SerdeText;
use crate::messages::Message;
use std::fmt;

/// What kind of problem serde found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SyntaxKind {
    /// Not JSON.
    Syntax,
    /// The text ends inside a value.
    Eof,
    /// A key the format does not have.
    UnknownField,
    /// A value of the wrong type, or a missing key.
    Data,
    /// Reading failed (not seen for a text in memory).
    Io,
}

/// serde_json's error, typed: `detail` is serde's text without its position.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntaxError {
    pub kind: SyntaxKind,
    /// Boxed: the error stays small in the `Result`s that carry it.
    pub detail: Box<SerdeText>,
    /// 1-based; 0: serde gave no position.
    pub line: usize,
    pub column: usize,
}

impl SyntaxError {
    /// The error of `serde_json`, its text without the `key: ` a value's own check put in front.
    pub fn from_serde(e: &serde_json::Error, key: &str) -> SyntaxError {
        use serde_json::error::Category;
        let text = e.to_string();
        let (line, column) = (e.line(), e.column());
        let suffix = format!(" at line {line} column {column}");
        let (detail, line) = match text.strip_suffix(&suffix) {
            Some(d) if line > 0 => (d, line),
            _ => (text.as_str(), 0),
        };
        let detail = match detail.strip_prefix(&format!("{key}: ")) {
            Some(rest) if !key.is_empty() => rest,
            _ => detail,
        };
        let kind = match e.classify() {
            Category::Syntax => SyntaxKind::Syntax,
            Category::Eof => SyntaxKind::Eof,
            Category::Io => SyntaxKind::Io,
            Category::Data if detail.starts_with("unknown field") => SyntaxKind::UnknownField,
            Category::Data => SyntaxKind::Data,
        };
        SyntaxError {
            kind,
            detail: Box::new(SerdeText::parse(detail)),
            line,
            column,
        }
    }

    /// The typed message: `project.serde.<kind>` (`project.serde.text` without a position).
    pub fn message(&self) -> Message {
        if self.line == 0 {
            return Message::new("project.serde.text").with("detail", self.detail.message());
        }
        Message::new(match self.kind {
            SyntaxKind::Syntax => "project.serde.syntax",
            SyntaxKind::Eof => "project.serde.eof",
            SyntaxKind::UnknownField => "project.serde.unknown-field",
            SyntaxKind::Data => "project.serde.data",
            SyntaxKind::Io => "project.serde.io",
        })
        .with("detail", self.detail.message())
        .with("line", self.line)
        .with("column", self.column)
    }
}

/// serde_json's text: `DETAIL at line L column C`.
impl fmt::Display for SyntaxError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}", self.detail)
        } else {
            write!(
                f,
                "{} at line {} column {}",
                self.detail, self.line, self.column
            )
        }
    }
}
