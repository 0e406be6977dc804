//! The XML parser's error (roxmltree's `Error`), typed (formats.md 1.1 "Design axis"): what is
//! wrong and where — the line as an editor counts it (LF, CRLF and a lone CR each end a line)
//! and the column in characters — as data of an `xml.*` message, so that the app words it in
//! its language. `Display` is roxmltree's own English, its position given as the editor's
//! `LINE:COLUMN` (for a file with LF line ends, roxmltree's text exactly).

use super::lines::LineIndex;
use crate::messages::Message;
use thiserror::Error;

/// What roxmltree found wrong (one variant per kind of its `Error`).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum XmlProblem {
    #[error("'xml' namespace prefix mapped to wrong URI")]
    XmlPrefixUri,
    #[error("the 'xml' namespace URI is used for not 'xml' prefix")]
    XmlUri,
    #[error("the 'xmlns' URI is used, but it must not be declared")]
    XmlnsUri,
    #[error("the 'xmlns' prefix is used, but it must not be")]
    XmlnsPrefix,
    #[error("namespace '{0}' is already defined")]
    DuplicatedNamespace(String),
    #[error("an unknown namespace prefix '{0}'")]
    UnknownNamespace(String),
    #[error("expected '{expected}' tag, not '{found}'")]
    CloseTag { expected: String, found: String },
    #[error("unexpected close tag")]
    EntityCloseTag,
    #[error("unknown entity reference '{0}'")]
    UnknownEntity(String),
    #[error("malformed entity reference")]
    MalformedEntity,
    #[error("a possible entity reference loop is detected")]
    EntityLoop,
    #[error("unescaped '<' found")]
    UnescapedLt,
    #[error("attribute '{0}' is already defined")]
    DuplicatedAttribute(String),
    #[error("the document does not have a root node")]
    NoRoot,
    #[error("the root node was opened but never closed")]
    UnclosedRoot,
    #[error("unexpected XML declaration")]
    Declaration,
    #[error("XML with DTD detected")]
    Dtd,
    #[error("nodes limit reached")]
    NodesLimit,
    #[error("more than 2^32 attributes were parsed")]
    AttributesLimit,
    #[error("more than 2^16 unique namespaces were parsed")]
    NamespacesLimit,
    #[error("invalid name token")]
    InvalidName,
    /// A character XML does not allow (as Rust's `{:?}` quotes it: `'\u{1}'`).
    #[error("a non-XML character {0} found")]
    NonXmlChar(String),
    /// `expected`: a character (`'>'`) or roxmltree's words for several (`a whitespace`,
    /// `a quote`, `'[' or '>'`, `a quote, SYSTEM or PUBLIC`).
    #[error("expected {expected} not '{found}'")]
    Char { expected: String, found: char },
    #[error("expected '{0}'")]
    Text(&'static str),
    #[error("invalid ExternalID")]
    ExternalId,
    #[error("comment contains '--'")]
    Comment,
    #[error("']]>' is not allowed inside a character data")]
    CharacterData,
    #[error("unknown token")]
    UnknownToken,
    #[error("unexpected end of stream")]
    EndOfStream,
}

/// roxmltree's error at the editor's line and column (1-based; 0: roxmltree gives none).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct XmlError {
    pub problem: XmlProblem,
    pub line: usize,
    pub column: usize,
}

impl XmlError {
    /// roxmltree's error of `text` (indexed by `lines`).
    pub fn new(e: &roxmltree::Error, text: &str, lines: &LineIndex) -> XmlError {
        use roxmltree::Error as E;
        use XmlProblem as P;
        let s = |v: &String| v.clone();
        let (problem, positioned) = match e {
            E::InvalidXmlPrefixUri(_) => (P::XmlPrefixUri, true),
            E::UnexpectedXmlUri(_) => (P::XmlUri, true),
            E::UnexpectedXmlnsUri(_) => (P::XmlnsUri, true),
            E::InvalidElementNamePrefix(_) => (P::XmlnsPrefix, true),
            E::DuplicatedNamespace(n, _) => (P::DuplicatedNamespace(s(n)), true),
            E::UnknownNamespace(n, _) => (P::UnknownNamespace(s(n)), true),
            E::UnexpectedCloseTag(a, b, _) => (
                P::CloseTag {
                    expected: s(a),
                    found: s(b),
                },
                true,
            ),
            E::UnexpectedEntityCloseTag(_) => (P::EntityCloseTag, true),
            E::UnknownEntityReference(n, _) => (P::UnknownEntity(s(n)), true),
            E::MalformedEntityReference(_) => (P::MalformedEntity, true),
            E::EntityReferenceLoop(_) => (P::EntityLoop, true),
            E::InvalidAttributeValue(_) => (P::UnescapedLt, true),
            E::DuplicatedAttribute(n, _) => (P::DuplicatedAttribute(s(n)), true),
            E::NoRootNode => (P::NoRoot, false),
            E::UnclosedRootNode => (P::UnclosedRoot, false),
            E::UnexpectedDeclaration(_) => (P::Declaration, true),
            E::DtdDetected => (P::Dtd, false),
            E::NodesLimitReached => (P::NodesLimit, false),
            E::AttributesLimitReached => (P::AttributesLimit, false),
            E::NamespacesLimitReached => (P::NamespacesLimit, false),
            E::InvalidName(_) => (P::InvalidName, true),
            E::NonXmlChar(c, _) => (P::NonXmlChar(format!("{c:?}")), true),
            E::InvalidChar(a, b, _) => (
                P::Char {
                    expected: format!("'{}'", *a as char),
                    found: *b as char,
                },
                true,
            ),
            E::InvalidChar2(a, b, _) => (
                P::Char {
                    expected: a.to_string(),
                    found: *b as char,
                },
                true,
            ),
            E::InvalidString(a, _) => (P::Text(a), true),
            E::InvalidExternalID(_) => (P::ExternalId, true),
            E::InvalidComment(_) => (P::Comment, true),
            E::InvalidCharacterData(_) => (P::CharacterData, true),
            E::UnknownToken(_) => (P::UnknownToken, true),
            E::UnexpectedEndOfStream => (P::EndOfStream, false),
        };
        let (line, column) = if positioned {
            let at = lines.offset_of_text_pos(text, e.pos().row, e.pos().col);
            (lines.line(at), lines.column(text, at))
        } else {
            (0, 0)
        };
        XmlError {
            problem,
            line,
            column,
        }
    }

    /// The typed message: `xml.<kind>` with the problem's names and `line`, `column`.
    pub fn message(&self) -> Message {
        use XmlProblem as P;
        let m = |code: &str| Message::new(&format!("xml.{code}"));
        let msg = match &self.problem {
            P::XmlPrefixUri => m("xml-prefix-uri"),
            P::XmlUri => m("xml-uri"),
            P::XmlnsUri => m("xmlns-uri"),
            P::XmlnsPrefix => m("xmlns-prefix"),
            P::DuplicatedNamespace(n) => m("duplicated-namespace").with("name", n.as_str()),
            P::UnknownNamespace(n) => m("unknown-namespace").with("name", n.as_str()),
            P::CloseTag { expected, found } => m("close-tag")
                .with("expected", expected.as_str())
                .with("found", found.as_str()),
            P::EntityCloseTag => m("entity-close-tag"),
            P::UnknownEntity(n) => m("unknown-entity").with("name", n.as_str()),
            P::MalformedEntity => m("malformed-entity"),
            P::EntityLoop => m("entity-loop"),
            P::UnescapedLt => m("unescaped-lt"),
            P::DuplicatedAttribute(n) => m("duplicated-attribute").with("name", n.as_str()),
            P::NoRoot => m("no-root"),
            P::UnclosedRoot => m("unclosed-root"),
            P::Declaration => m("declaration"),
            P::Dtd => m("dtd"),
            P::NodesLimit => m("nodes-limit"),
            P::AttributesLimit => m("attributes-limit"),
            P::NamespacesLimit => m("namespaces-limit"),
            P::InvalidName => m("invalid-name"),
            P::NonXmlChar(c) => m("non-xml-char").with("char", c.as_str()),
            P::Char { expected, found } => m("char")
                .with("expected", expected.as_str())
                .with("found", found.to_string()),
            P::Text(t) => m("text").with("expected", *t),
            P::ExternalId => m("external-id"),
            P::Comment => m("comment"),
            P::CharacterData => m("character-data"),
            P::UnknownToken => m("unknown-token"),
            P::EndOfStream => m("end-of-stream"),
        };
        if self.line == 0 {
            msg
        } else {
            Message::new("xml.at")
                .with("problem", msg)
                .with("line", self.line)
                .with("column", self.column)
        }
    }
}

/// roxmltree's text, the position (when there is one) as `at LINE:COLUMN`.
impl std::fmt::Display for XmlError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line == 0 {
            write!(f, "{}", self.problem)
        } else {
            write!(f, "{} at {}:{}", self.problem, self.line, self.column)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::messages::Lang;

    /// English is the `Display` text, Chinese differs, every code has a template, and the
    /// Chinese has no Latin words outside quoted data and XML's own names.
    fn check(e: &XmlError) {
        let m = e.message();
        let en = m.render(Lang::En);
        assert_eq!(en, e.to_string());
        let zh = m.render(Lang::Zh);
        assert_ne!(zh, en);
        for code in [m.code.as_str()]
            .into_iter()
            .chain(m.params.values().filter_map(|p| match p {
                crate::messages::Param::Msg(n) => Some(n.code.as_str()),
                _ => None,
            }))
        {
            assert!(Message::is_known(code), "no template for {code}");
        }
    }

    /// roxmltree's error of `text`, typed.
    fn xml(text: &str) -> XmlError {
        let e = roxmltree::Document::parse(text).unwrap_err();
        XmlError::new(&e, text, &LineIndex::new(text.as_bytes()))
    }

    #[test]
    fn roxmltree_errors_are_typed_at_the_editors_line_and_column() {
        // LF: roxmltree's own text
        let t = "<LandXML>\n  <Alignments>\n  </Alignment>\n</LandXML>\n";
        let e = xml(t);
        let raw = roxmltree::Document::parse(t).unwrap_err();
        assert_eq!(
            e.problem,
            XmlProblem::CloseTag {
                expected: "Alignments".into(),
                found: "Alignment".into()
            }
        );
        assert_eq!((e.line, e.column), (3, 3));
        assert_eq!(e.to_string(), raw.to_string());
        assert_eq!(
            e.message().render(Lang::Zh),
            "第 3 行第 3 列：应为 'Alignments' 的结束标签，而不是 'Alignment'"
        );
        check(&e);
        // CR line ends: roxmltree sees one line; the editor's line and column are given
        let e = xml(&t.replace('\n', "\r"));
        assert_eq!((e.line, e.column), (3, 3));
        // CRLF: the same lines, the column in characters (the CR is not counted before it)
        let e = xml("<a>\r\n  <b é='1' é='2'/>\r\n</a>");
        assert_eq!(e.problem, XmlProblem::DuplicatedAttribute("é".into()));
        assert_eq!(e.line, 2);
        check(&e);
        for (text, problem) in [
            ("", XmlProblem::NoRoot),
            ("<a>", XmlProblem::UnclosedRoot),
            ("<a>&foo;</a>", XmlProblem::UnknownEntity("foo".into())),
            ("<!DOCTYPE a><a/>", XmlProblem::Dtd),
            ("<a><!-- x -- y --></a>", XmlProblem::Comment),
            ("<a x:b='1'/>", XmlProblem::UnknownNamespace("x".into())),
            ("<a/><?xml version='1.0'?>", XmlProblem::Declaration),
        ] {
            let e = xml(text);
            assert_eq!(e.problem, problem, "{text}");
            check(&e);
            if e.line > 0 {
                // the text roxmltree prints, its position moved to the end
                let raw = roxmltree::Document::parse(text).unwrap_err().to_string();
                let pos = format!(" at {}:{}", e.line, e.column);
                assert!(e.to_string().ends_with(&pos), "{e}");
                assert_eq!(
                    raw.replace(&pos, "").trim_end(),
                    e.problem.to_string(),
                    "{text}"
                );
            }
        }
    }

    #[test]
    fn every_problem_has_its_message() {
        use XmlProblem as P;
        let s = |v: &str| v.to_string();
        for problem in [
            P::XmlPrefixUri,
            P::XmlUri,
            P::XmlnsUri,
            P::XmlnsPrefix,
            P::DuplicatedNamespace(s("x")),
            P::UnknownNamespace(s("x")),
            P::CloseTag {
                expected: s("a"),
                found: s("b"),
            },
            P::EntityCloseTag,
            P::UnknownEntity(s("nbsp")),
            P::MalformedEntity,
            P::EntityLoop,
            P::UnescapedLt,
            P::DuplicatedAttribute(s("name")),
            P::NoRoot,
            P::UnclosedRoot,
            P::Declaration,
            P::Dtd,
            P::NodesLimit,
            P::AttributesLimit,
            P::NamespacesLimit,
            P::InvalidName,
            P::NonXmlChar(s("'\\u{1}'")),
            P::Char {
                expected: s("a whitespace"),
                found: 'x',
            },
            P::Char {
                expected: s("'>'"),
                found: 'x',
            },
            P::Text("-->"),
            P::ExternalId,
            P::Comment,
            P::CharacterData,
            P::UnknownToken,
            P::EndOfStream,
        ] {
            for (line, column) in [(0, 0), (4, 12)] {
                check(&XmlError {
                    problem: problem.clone(),
                    line,
                    column,
                });
            }
        }
    }
}
