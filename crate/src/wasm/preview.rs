//! `previewLog(bytes, file, log, projectJson, axes?)`: the core's import preview of one log's
//! head (`file`: its name, as the messages name it) with the project's candidate `import.<log>` mapping (`crate::pipeline::preview`), and
//! `importPresets()`: the mapping presets. Plain JS objects (maps as objects).

use crate::pipeline::import::LogKind;
use crate::pipeline::preview::{axes_of, preview};
use serde::Serialize;
use wasm_bindgen::prelude::*;

fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

/// `log`: `"total_station"` or `"inclinometer"`; `axes`: `"north_east"` (default) or
/// `"east_north"`, how the name guesses read X and Y.
#[wasm_bindgen(js_name = previewLog)]
pub fn preview_log(
    bytes: &[u8],
    file: &str,
    log: &str,
    project_json: &str,
    axes: Option<String>,
) -> Result<JsValue, JsError> {
    let kind = match log {
        "total_station" => LogKind::TotalStation,
        "inclinometer" => LogKind::Inclinometer,
        other => return Err(JsError::new(&format!("unknown log '{other}'"))),
    };
    to_js(&preview(
        bytes,
        file,
        kind,
        project_json,
        axes_of(axes.as_deref()),
    ))
}

#[wasm_bindgen(js_name = importPresets)]
pub fn import_presets() -> Result<JsValue, JsError> {
    to_js(&crate::pipeline::presets::presets())
}
