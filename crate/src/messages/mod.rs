//! The core's messages as typed values: a stable `code` and named parameters, rendered in English
//! or Chinese by the one catalogue ([`catalogue`]). Every typed message of the core goes through
//! here: rejected rows (`pipeline::reason::Reason`), project problems
//! (`pipeline::project_check::ProjectProblem`), cycle failures (`error::CoreError`), the
//! calibration's geometry warnings (`calibration::GeometryWarning`) and the design axis's
//! warnings. The English rendering is the text the CLI prints (formats.md "What the CLI prints on
//! stderr"); the app and the report (`--lang zh`) render the same `{code, params}` in their
//! language. Parameters are data (quoted field text, numbers, names) and are kept as they are,
//! except the few enumerated words a template marks for translation.

/// A `(code, English, Chinese)` table of the catalogue ([`catalogue`]). The web app's hot module
/// (`--features hot` alone) is built with the Chinese column empty: the app gives it the Chinese
/// texts from its Chinese chunk ([`chinese`]), so an English first load does not fetch them.
#[cfg(any(feature = "cold", not(feature = "hot")))]
macro_rules! texts {
    ($(($code:expr, $en:expr, $zh:expr $(,)?)),* $(,)?) => { &[$(($code, $en, $zh)),*] };
}
/// The hot module's tables: the Chinese column empty (see above).
#[cfg(all(feature = "hot", not(feature = "cold")))]
macro_rules! texts {
    ($(($code:expr, $en:expr, $zh:expr $(,)?)),* $(,)?) => { &[$(($code, $en, "")),*] };
}

mod catalogue;
mod catalogue_errors;
mod catalogue_project;
mod catalogue_syntax;
#[cfg(all(feature = "hot", not(feature = "cold")))]
pub mod chinese;
mod errors;

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use std::str::FromStr;

/// A language of the messages and the report.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Lang {
    #[default]
    En,
    Zh,
}

impl FromStr for Lang {
    type Err = String;
    /// `en` or `zh` (also `zh-CN`, `zh-Hans`, ... as a browser names its language).
    fn from_str(s: &str) -> Result<Lang, String> {
        let s = s.trim().to_ascii_lowercase();
        if s == "en" || s.starts_with("en-") {
            Ok(Lang::En)
        } else if s == "zh" || s.starts_with("zh-") {
            Ok(Lang::Zh)
        } else {
            Err(format!("unknown report language '{s}' (expected en or zh)"))
        }
    }
}

/// A parameter's value: a number, a text (data, shown as it is), a nested message or a list of
/// messages (rendered one per line).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Param {
    Num(f64),
    Text(String),
    Msg(Box<Message>),
    List(Vec<Message>),
}

impl From<f64> for Param {
    fn from(v: f64) -> Param {
        Param::Num(v)
    }
}
impl From<usize> for Param {
    fn from(v: usize) -> Param {
        Param::Num(v as f64)
    }
}
impl From<u64> for Param {
    fn from(v: u64) -> Param {
        Param::Num(v as f64)
    }
}
impl From<&str> for Param {
    #[inline(never)]
    fn from(v: &str) -> Param {
        Param::Text(v.to_string())
    }
}
impl From<String> for Param {
    fn from(v: String) -> Param {
        Param::Text(v)
    }
}
impl From<Message> for Param {
    #[inline(never)]
    fn from(v: Message) -> Param {
        Param::Msg(Box::new(v))
    }
}

/// A typed message: `{"code": "unparsable-number", "params": {"text": "abc"}}` as JSON (and in
/// the wasm API).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Message {
    pub code: String,
    #[serde(default)]
    pub params: BTreeMap<String, Param>,
}

impl Message {
    #[inline(never)]
    pub fn new(code: &str) -> Message {
        Message {
            code: code.to_string(),
            params: BTreeMap::new(),
        }
    }

    /// Adds a parameter.
    pub fn with(self, name: &str, value: impl Into<Param>) -> Message {
        self.with_param(name, value.into())
    }

    /// One copy of the insertion for every `with` (the typed errors make a few hundred calls:
    /// inlined, the map's insertion would add kilobytes to the wasm).
    #[inline(never)]
    fn with_param(mut self, name: &str, value: Param) -> Message {
        self.params.insert(name.to_string(), value);
        self
    }

    /// The message in `lang`; an unknown code is shown as the code and its parameters.
    pub fn render(&self, lang: Lang) -> String {
        catalogue::render(self, lang)
    }

    /// The message with its data blanked (`…`): the parameters not in `keep` (rows rejected for
    /// the same reason form one group in the report).
    pub fn blanked(&self, keep: &[&str]) -> Message {
        let mut m = self.clone();
        for (k, v) in m.params.iter_mut() {
            if !keep.contains(&k.as_str()) {
                *v = Param::Text("…".into());
            }
        }
        m
    }

    /// Whether the catalogue knows the code.
    pub fn is_known(code: &str) -> bool {
        catalogue::template(code, Lang::En).is_some()
    }
}

/// The English text.
impl fmt::Display for Message {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(Lang::En))
    }
}

/// The code under `prefix` whose English text, without parameters, is `english` (a parser's
/// fixed texts read back as codes: serde_json's syntax problems, `serde.syntax.*`).
pub fn code_of(prefix: &str, english: &str) -> Option<&'static str> {
    catalogue::code_of(prefix, english)
}

/// The text of `{code, params}` in `lang` (the wasm `messageText`).
pub fn text(message: &Message, lang: Lang) -> String {
    message.render(lang)
}
