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

/// `{empty, inclinometer, outliers, cycles, tolerance_mm, sigma_mm, polar, paper_inclinometer,
/// paper_outliers}` (`project_form::Defaults`).
#[wasm_bindgen(js_name = projectDefaults)]
pub fn project_defaults() -> Result<JsValue, JsError> {
    to_js(&project_form::defaults())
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
    to_js(&parsed)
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
    let params: BTreeMap<String, Param> = if params.is_undefined() || params.is_null() {
        BTreeMap::new()
    } else {
        serde_wasm_bindgen::from_value(params).map_err(|e| JsError::new(&e.to_string()))?
    };
    let m = Message {
        code: code.to_string(),
        params,
    };
    Ok(m.render(lang.parse().unwrap_or(Lang::En)))
}
