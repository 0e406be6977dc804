//! The project editor's core calls (`pipeline::project_form`) and the message catalogue
//! (`messages`): `projectDefaults()`, `projectParse(text)`, `projectCheck(text)`,
//! `messageText(code, params, lang)`. Typed objects through serde-wasm-bindgen (maps as plain
//! objects); no rule here.

use crate::messages::{Lang, Message, Param};
use crate::pipeline::project_form::{self, FrameView};
use crate::pipeline::{ProjectJson, ProjectProblem};
use serde::Serialize;
use std::collections::BTreeMap;
use wasm_bindgen::prelude::*;

fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::new().serialize_maps_as_objects(true))
        .map_err(|e| JsError::new(&e.to_string()))
}

/// The project types straight to JS objects, `None` as `null` (as the editor reads them). Not
/// through `serde_json::Value` (what the report's settings table shared when it was in this
/// module: −16.6 KB of code in the hot module, docs/performance.md "Round 2 session 4: the first
/// load"); the objects' keys now come in the struct's order, and the empty project's unset
/// coordinates are `NaN` rather than `null` (the editor's NaN either way).
fn to_js_nulls<T: Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(
        &serde_wasm_bindgen::Serializer::new()
            .serialize_maps_as_objects(true)
            .serialize_missing_as_null(true),
    )
    .map_err(|e| JsError::new(&e.to_string()))
}

/// `{empty, inclinometer, outliers, cycles, tolerance_mm, sigma_mm, polar, paper_inclinometer,
/// paper_outliers}` (`project_form::Defaults`; the empty project's unset coordinates are `NaN`).
#[wasm_bindgen(js_name = projectDefaults)]
pub fn project_defaults() -> Result<JsValue, JsError> {
    to_js_nulls(&project_form::defaults())
}

#[derive(Serialize)]
struct Parsed {
    /// The project with every default filled in (absent on a syntax problem).
    project: Option<ProjectJson>,
    problems: Vec<ProjectProblem>,
}

/// A project file's text: `{project, problems}`.
#[wasm_bindgen(js_name = projectParse)]
pub fn project_parse(text: &str) -> Result<JsValue, JsError> {
    let parsed = match project_form::parse(text) {
        Ok(p) => Parsed {
            problems: project_form::problems(&p),
            project: Some(p),
        },
        Err(e) => Parsed {
            project: None,
            problems: vec![e],
        },
    };
    to_js_nulls(&parsed)
}

#[derive(Serialize)]
struct Checked {
    problems: Vec<ProjectProblem>,
    frame: Option<FrameView>,
}

/// The editor's project as JSON text: `{problems: [{key, code, params, message}], frame}`.
#[wasm_bindgen(js_name = projectCheck)]
pub fn project_check(text: &str) -> Result<JsValue, JsError> {
    let checked = match project_form::parse(text) {
        Ok(p) => Checked {
            problems: project_form::problems(&p),
            frame: project_form::frame(&p),
        },
        Err(e) => Checked {
            problems: vec![e],
            frame: None,
        },
    };
    to_js(&checked)
}

/// A typed core message `{code, params}` (as the core serialises it, e.g. a rejected row's
/// `code` and `params`) in `lang` (`en`, `zh`, `zh-CN`…; other languages: English).
#[wasm_bindgen(js_name = messageText)]
pub fn message_text(code: &str, params: JsValue, lang: &str) -> Result<String, JsError> {
    let m = Message {
        code: code.to_string(),
        params: params_of(&params),
    };
    Ok(m.render(lang.parse().unwrap_or(Lang::En)))
}

/// The core's Chinese message texts, given to the web app's hot module, which is built without
/// them (`messages::chinese`): `templates` as `code\ttemplate` lines, `words` as
/// `English\tChinese` lines (web/src/catalogue-zh.json). Call before a Chinese `messageText`;
/// until then it renders Chinese messages in English. The first call counts.
#[cfg(all(feature = "hot", not(feature = "cold")))]
#[wasm_bindgen(js_name = setChineseTexts)]
pub fn set_chinese_texts(templates: &str, words: &str) {
    crate::messages::chinese::set(templates, words);
}

/// A JS `params` object: numbers, strings, nested `{code, params}` (read with js_sys: no serde
/// deserialiser for it in the module); other values are left out.
fn params_of(v: &JsValue) -> BTreeMap<String, Param> {
    let mut out = BTreeMap::new();
    if !v.is_object() {
        return out;
    }
    for entry in js_sys::Object::entries(v.unchecked_ref()).iter() {
        let pair: js_sys::Array = entry.unchecked_into();
        let (Some(k), x) = (pair.get(0).as_string(), pair.get(1)) else {
            continue;
        };
        let p = if let Some(n) = x.as_f64() {
            Param::Num(n)
        } else if let Some(s) = x.as_string() {
            Param::Text(s)
        } else if js_sys::Array::is_array(&x) {
            let items: js_sys::Array = x.unchecked_into();
            Param::List(items.iter().filter_map(|i| message_of(&i)).collect())
        } else if let Some(m) = message_of(&x) {
            Param::Msg(Box::new(m))
        } else {
            continue;
        };
        out.insert(k, p);
    }
    out
}

/// `{code, params}` as a message.
fn message_of(x: &JsValue) -> Option<Message> {
    let code = x
        .is_object()
        .then(|| js_sys::Reflect::get(x, &"code".into()))
        .and_then(Result::ok)
        .and_then(|c| c.as_string())?;
    let inner = js_sys::Reflect::get(x, &"params".into()).unwrap_or(JsValue::UNDEFINED);
    Some(Message {
        code,
        params: params_of(&inner),
    })
}
