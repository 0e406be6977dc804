//! The Chinese message texts of the web app's hot module, which is built without them (`texts!`
//! in `messages/mod.rs`, docs/performance.md "Round 2 session 5: the first load"): the app gives
//! them once, from its Chinese chunk (`web/src/catalogue-zh.json`, made from the catalogue's
//! tables and checked against them by `catalogue::tests::chinese_texts_file_is_current`), before
//! it renders a message in Chinese. Until then a Chinese message is rendered in English.

use std::sync::OnceLock;

/// `(key, Chinese)` pairs: the templates by code, the enumerated words by their English.
struct Texts {
    templates: Vec<(String, String)>,
    words: Vec<(String, String)>,
}

static TEXTS: OnceLock<Texts> = OnceLock::new();

/// `key\ttext` lines as pairs (a line without a tab is left out).
fn pairs(lines: &str) -> Vec<(String, String)> {
    lines
        .lines()
        .filter_map(|l| l.split_once('\t'))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// Takes the Chinese texts: `templates` as `code\ttemplate` lines, `words` as
/// `English\tChinese` lines. The first call counts (the texts are the build's own).
pub fn set(templates: &str, words: &str) {
    let _ = TEXTS.set(Texts {
        templates: pairs(templates),
        words: pairs(words),
    });
}

fn find(table: &'static [(String, String)], key: &str) -> Option<&'static str> {
    table.iter().find(|t| t.0 == key).map(|t| t.1.as_str())
}

/// The Chinese template of `code`, once given.
pub(super) fn template(code: &str) -> Option<&'static str> {
    find(&TEXTS.get()?.templates, code)
}

/// The Chinese of an enumerated word, once given.
pub(super) fn word(w: &str) -> Option<&'static str> {
    find(&TEXTS.get()?.words, w)
}
