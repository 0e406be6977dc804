//! serde's English text of a JSON error, typed (formats.md "Project file", "Import mapping"): the
//! unknown key and the keys the format has, the missing key, the type found and the type
//! expected, or serde_json's syntax problem — as data of a `serde.*` message, so that the app
//! words them in its language. serde_json's errors are text only; the text has a fixed grammar
//! (serde's `de::Error` defaults and serde_json's `ErrorCode`), read back here. A text this
//! module does not know stays as it is ([`SerdeText::Other`]); a text is only typed when the
//! typed form gives it back exactly, so `Display` is always serde's own text.

use crate::messages::{Lang, Message, Param};
use std::fmt;

/// A value serde found where another was expected (serde's `Unexpected`): its kind
/// (`boolean`, `integer`, `floating point`, `string`, `map`, `sequence`, `null`, ...) and
/// its text when serde quotes one (`` `5` ``, `"yes"`).
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    pub kind: String,
    /// As serde writes it: `` `5` `` or `"yes"` (quotes included).
    pub value: Option<String>,
}

impl Found {
    fn parse(s: &str) -> Found {
        if let Some(v) = s.strip_prefix("string \"") {
            return Found {
                kind: "string".into(),
                value: Some(format!("\"{v}")),
            };
        }
        match s.split_once(" `") {
            Some((kind, v)) if v.ends_with('`') => Found {
                kind: kind.into(),
                value: Some(format!("`{v}")),
            },
            _ => Found {
                kind: s.into(),
                value: None,
            },
        }
    }

    /// `serde.found` (a value serde quotes in backticks: `` integer `5` ``, shown without them
    /// in Chinese, JSON's `true`/`false` translated), `serde.found-quoted` (a string in its
    /// double quotes) or `serde.found-kind` (a kind alone: `map`).
    fn message(&self) -> Message {
        let m = match &self.value {
            Some(v) => match v.strip_prefix('`').and_then(|v| v.strip_suffix('`')) {
                Some(inner) => Message::new("serde.found").with("value", inner),
                None => Message::new("serde.found-quoted").with("value", v.as_str()),
            },
            None => Message::new("serde.found-kind"),
        };
        m.with("kind", self.kind.as_str())
    }
}

/// serde's text of a JSON error, without its position.
#[derive(Debug, Clone, PartialEq)]
pub enum SerdeText {
    /// serde_json's syntax problem (its `ErrorCode` text): the `serde.syntax.*` code whose
    /// English is that text.
    Syntax(&'static str),
    /// `` unknown field `f`, expected one of `a`, `b` `` (`known` empty: "there are no fields").
    UnknownField { field: String, known: Vec<String> },
    /// `` unknown variant `v`, expected ... ``.
    UnknownVariant { variant: String, known: Vec<String> },
    /// `` missing field `f` ``.
    MissingField(String),
    /// `` duplicate field `f` ``.
    DuplicateField(String),
    /// `invalid type: FOUND, expected EXPECTED`.
    InvalidType { found: Found, expected: String },
    /// `invalid value: FOUND, expected EXPECTED`.
    InvalidValue { found: Found, expected: String },
    /// `invalid length N, expected EXPECTED`.
    InvalidLength { length: String, expected: String },
    /// `data did not match any variant of untagged enum NAME`.
    NoVariant(String),
    /// Any other text (a value's own check words its problem itself).
    Other(String),
}

/// `` `a` ``, `` `a` or `b` ``, `` one of `a`, `b`, `c` `` (serde's `OneOf`).
fn one_of(s: &str) -> Option<Vec<String>> {
    let names = if let Some(list) = s.strip_prefix("one of `") {
        list.strip_suffix('`')?
            .split("`, `")
            .map(str::to_string)
            .collect()
    } else {
        let inner = s.strip_prefix('`')?.strip_suffix('`')?;
        match inner.split_once("` or `") {
            Some((a, b)) => vec![a.to_string(), b.to_string()],
            None => vec![inner.to_string()],
        }
    };
    Some(names)
}

/// `` NAME`, expected ALTERNATIVES `` or `` NAME`, there are no … `` (`known` empty).
fn name_and_known(rest: &str) -> Option<(String, Vec<String>)> {
    let (name, tail) = rest.split_once("`, ")?;
    let known = match tail.strip_prefix("expected ") {
        Some(alts) => one_of(alts)?,
        None => Vec::new(),
    };
    Some((name.to_string(), known))
}

fn keys(names: &[String]) -> Param {
    Param::List(
        names
            .iter()
            .map(|n| Message::new("serde.key").with("key", n.as_str()))
            .collect(),
    )
}

/// serde's `OneOf` as a message (`known`: two or more names).
fn alternatives(known: &[String], none: &'static str) -> Message {
    match known {
        [] => Message::new(none),
        [a] => Message::new("serde.expected-one").with("key", a.as_str()),
        [a, b] => Message::new("serde.expected-either")
            .with("a", a.as_str())
            .with("b", b.as_str()),
        _ => Message::new("serde.expected-one-of").with("keys", keys(known)),
    }
}

impl SerdeText {
    /// Reads serde's text (without its ` at line L column C`).
    pub fn parse(text: &str) -> SerdeText {
        let typed = Self::read(text);
        // typed only when it gives the text back exactly
        if typed.message().render(Lang::En) == text {
            typed
        } else {
            SerdeText::Other(text.to_string())
        }
    }

    fn read(text: &str) -> SerdeText {
        let other = || SerdeText::Other(text.to_string());
        if let Some(code) = crate::messages::code_of("serde.syntax.", text) {
            return SerdeText::Syntax(code);
        }
        if let Some(rest) = text.strip_prefix("unknown field `") {
            return name_and_known(rest).map_or_else(other, |(f, k)| SerdeText::UnknownField {
                field: f,
                known: k,
            });
        }
        if let Some(rest) = text.strip_prefix("unknown variant `") {
            return name_and_known(rest).map_or_else(other, |(v, k)| SerdeText::UnknownVariant {
                variant: v,
                known: k,
            });
        }
        let field = |p: &str| {
            text.strip_prefix(p)
                .and_then(|r| r.strip_suffix('`'))
                .map(str::to_string)
        };
        if let Some(f) = field("missing field `") {
            return SerdeText::MissingField(f);
        }
        if let Some(f) = field("duplicate field `") {
            return SerdeText::DuplicateField(f);
        }
        for (prefix, value) in [("invalid type: ", false), ("invalid value: ", true)] {
            if let Some((found, expected)) = text
                .strip_prefix(prefix)
                .and_then(|r| r.split_once(", expected "))
            {
                let (found, expected) = (Found::parse(found), expected.to_string());
                return if value {
                    SerdeText::InvalidValue { found, expected }
                } else {
                    SerdeText::InvalidType { found, expected }
                };
            }
        }
        if let Some((length, expected)) = text
            .strip_prefix("invalid length ")
            .and_then(|r| r.split_once(", expected "))
        {
            return SerdeText::InvalidLength {
                length: length.to_string(),
                expected: expected.to_string(),
            };
        }
        if let Some(name) = text.strip_prefix("data did not match any variant of untagged enum ") {
            return SerdeText::NoVariant(name.to_string());
        }
        other()
    }

    /// The typed message (`serde.*`); the English is [`SerdeText`]'s `Display`.
    pub fn message(&self) -> Message {
        let m = Message::new;
        match self {
            SerdeText::Syntax(code) => m(code),
            SerdeText::UnknownField { field, known } => m("serde.unknown-field")
                .with("key", field.as_str())
                .with("expected", alternatives(known, "serde.no-fields")),
            SerdeText::UnknownVariant { variant, known } => m("serde.unknown-variant")
                .with("value", variant.as_str())
                .with("expected", alternatives(known, "serde.no-variants")),
            SerdeText::MissingField(f) => m("serde.missing-field").with("key", f.as_str()),
            SerdeText::DuplicateField(f) => m("serde.duplicate-field").with("key", f.as_str()),
            SerdeText::InvalidType { found, expected } => m("serde.invalid-type")
                .with("found", found.message())
                .with("expected", expected.as_str()),
            SerdeText::InvalidValue { found, expected } => m("serde.invalid-value")
                .with("found", found.message())
                .with("expected", expected.as_str()),
            SerdeText::InvalidLength { length, expected } => m("serde.invalid-length")
                .with("length", length.as_str())
                .with("expected", expected.as_str()),
            SerdeText::NoVariant(name) => m("serde.no-variant").with("name", name.as_str()),
            SerdeText::Other(text) => m("serde.other").with("text", text.as_str()),
        }
    }
}

/// serde's text: the message's English (its templates are serde's wording).
impl fmt::Display for SerdeText {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message().render(Lang::En))
    }
}

/// The key path (`import.total_station.header`, `calibration.prisms[1].name`) of the value at
/// serde_json's position `line`, `column` (1-based; serde counts `\n` lines and bytes) in
/// `text`: the keys and indices whose values are being read there (a key from its name to the
/// end of its value, so an unknown key's path ends with that key and a missing key's is the
/// object's). Empty at the top level. The same path `serde_path_to_error` tracks, without its
/// per-field code in the wasm. `detail` is serde's error there: a missing key and a wrong
/// length are the container's (serde stops at its closing bracket); a syntax error has no key
/// path (it is the text's: its line and column say where).
pub fn key_path_at(text: &str, line: usize, column: usize, detail: &SerdeText) -> String {
    if matches!(detail, SerdeText::Syntax(_)) {
        return String::new();
    }
    let container = matches!(
        detail,
        SerdeText::MissingField(_) | SerdeText::InvalidLength { .. }
    );
    let b = text.as_bytes();
    let mut at = 0;
    for _ in 1..line {
        match b[at..].iter().position(|&c| c == b'\n') {
            Some(k) => at += k + 1,
            None => break,
        }
    }
    // up to the character at the position (serde points at the closing `}` of an object
    // that misses a key: still inside it, its last value read)
    let end = (at + column.saturating_sub(1)).min(b.len());
    /// A container: an object's current key or an array's index, and whether its value is
    /// being read (begun and not ended).
    struct Level {
        key: Option<String>,
        index: Option<usize>,
        reading: bool,
    }
    let mut stack: Vec<Level> = Vec::new();
    // inside a number or literal
    let mut scalar = false;
    let mut i = 0;
    while i < end {
        let c = b[i];
        if scalar && (c.is_ascii_whitespace() || b",]}".contains(&c)) {
            scalar = false;
            if let Some(l) = stack.last_mut() {
                l.reading = false;
            }
        }
        match c {
            b'"' => {
                let start = i + 1;
                let mut j = start;
                while j < b.len() && b[j] != b'"' {
                    j += if b[j] == b'\\' { 2 } else { 1 };
                }
                let j = j.min(b.len());
                if let Some(l) = stack.last_mut() {
                    let object = l.index.is_none();
                    let rest = b.get(j + 1..).unwrap_or_default();
                    let next = rest.iter().find(|c| !c.is_ascii_whitespace());
                    if object && !l.reading && next.is_none_or(|&c| c == b':') {
                        let raw = &text[start..j];
                        l.key = Some(
                            serde_json::from_str(&format!("\"{raw}\""))
                                .unwrap_or_else(|_| raw.to_string()),
                        );
                        l.reading = true;
                    } else {
                        // a string value: read once its closing quote is passed
                        l.reading = j + 1 > end;
                    }
                }
                i = j + 1;
                continue;
            }
            b'{' | b'[' => {
                if let Some(l) = stack.last_mut() {
                    l.reading = true;
                }
                stack.push(Level {
                    key: None,
                    index: (c == b'[').then_some(0),
                    reading: false,
                });
            }
            b'}' | b']' => {
                stack.pop();
                if let Some(l) = stack.last_mut() {
                    l.reading = false;
                }
            }
            b',' => {
                if let Some(l) = stack.last_mut() {
                    l.reading = false;
                    l.key = None;
                    if let Some(n) = &mut l.index {
                        *n += 1;
                    }
                }
            }
            b':' => {}
            c if c.is_ascii_whitespace() => {}
            _ => {
                scalar = true;
                if let Some(l) = stack.last_mut() {
                    l.reading = true;
                }
            }
        }
        i += 1;
    }
    // the container's error at its closing bracket: its last number or literal is read
    if container && scalar && b.get(end).is_some_and(|c| b"]}".contains(c)) {
        if let Some(l) = stack.last_mut() {
            l.reading = false;
        }
    }
    let mut path = String::new();
    for l in stack.iter().take_while(|l| l.reading) {
        match (&l.key, l.index) {
            (Some(k), _) => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
            }
            (None, Some(n)) => path.push_str(&format!("[{n}]")),
            (None, None) => {}
        }
    }
    path
}

#[cfg(test)]
#[path = "serde_text_tests.rs"]
mod tests;
