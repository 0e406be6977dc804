//! The errors the bindings throw: a JS `Error` whose `message` is the core's English text and
//! which carries the typed message as `code` and `params` (and `file`, `line` when the message
//! has them), so that the app renders it in its language with `messageText` (issue 12: "errors
//! are typed enums end to end"). Transport only: the code and parameters come from the core's
//! error enums (`crate::messages::errors`). A binding imports this `JsError` in place of
//! wasm-bindgen's; `JsError::new(text)` (a misuse of the API, no core error) throws an untyped
//! `Error` as before.

use crate::calibrate::LogCheckError;
use crate::design_axis::DesignAxisError;
use crate::messages::{Message, Param};
use crate::pipeline::{PipelineError, RingsError};
use js_sys::Reflect;
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// A JS `Error`, typed when it comes from a core error.
#[derive(Debug)]
pub struct JsError(JsValue);

impl JsError {
    /// An untyped `Error` with `text` as its message.
    pub fn new(text: &str) -> JsError {
        JsError(js_sys::Error::new(text).into())
    }

    /// An `Error` with the English text of `m` as its message and `m`'s `code` and `params`.
    pub fn typed(m: &Message) -> JsError {
        let e = js_sys::Error::new(&m.to_string());
        let ser = serde_wasm_bindgen::Serializer::new().serialize_maps_as_objects(true);
        let set = |k: &str, v: JsValue| {
            // Setting a property of a fresh Error object cannot fail.
            let _ = Reflect::set(&e, &JsValue::from_str(k), &v);
        };
        set("code", JsValue::from_str(&m.code));
        set("params", m.params.serialize(&ser).unwrap_or(JsValue::NULL));
        if let Some(Param::Text(f)) = m.params.get("file") {
            set("file", JsValue::from_str(f));
        }
        if let Some(Param::Num(l)) = m.params.get("line") {
            set("line", JsValue::from_f64(*l));
        }
        JsError(e.into())
    }
}

impl From<JsError> for JsValue {
    fn from(e: JsError) -> JsValue {
        e.0
    }
}

impl From<PipelineError> for JsError {
    fn from(e: PipelineError) -> JsError {
        JsError::typed(&e.message())
    }
}

impl From<RingsError> for JsError {
    fn from(e: RingsError) -> JsError {
        JsError::typed(&e.message())
    }
}

impl From<DesignAxisError> for JsError {
    fn from(e: DesignAxisError) -> JsError {
        JsError::typed(&e.message())
    }
}

impl From<LogCheckError> for JsError {
    fn from(e: LogCheckError) -> JsError {
        JsError::typed(&e.message())
    }
}

impl From<std::io::Error> for JsError {
    fn from(e: std::io::Error) -> JsError {
        JsError::new(&e.to_string())
    }
}

impl From<std::string::FromUtf8Error> for JsError {
    fn from(e: std::string::FromUtf8Error) -> JsError {
        JsError::new(&e.to_string())
    }
}

impl From<serde_wasm_bindgen::Error> for JsError {
    fn from(e: serde_wasm_bindgen::Error) -> JsError {
        JsError::new(&e.to_string())
    }
}

impl From<String> for JsError {
    fn from(e: String) -> JsError {
        JsError::new(&e)
    }
}

/// `map_err(err)`: any error the bindings meet as a [`JsError`].
pub(super) fn err(e: impl Into<JsError>) -> JsError {
    e.into()
}
