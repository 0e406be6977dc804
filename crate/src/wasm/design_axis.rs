//! `designAxisInfo(fileName, bytes, alignment?, linearUnit?)`: what the app shows about an axis
//! file before a run (its unit, the alignment read and the others to pick from, the stations
//! covered, the warnings), as JSON ([`AxisInfo`]); throws `PATH:LINE: REASON`.

use super::error::{err, JsError};
use crate::design_axis::{AxisInfo, AxisOptions, LinearUnit};
use wasm_bindgen::prelude::*;

/// `linearUnit`: the project's `design_axis.linear_unit` (`"m"`, `"ft"`, `"usft"`), if any.
#[wasm_bindgen(js_name = designAxisInfo)]
pub fn design_axis_info(
    file_name: &str,
    bytes: &[u8],
    alignment: Option<String>,
    linear_unit: Option<String>,
) -> Result<String, JsError> {
    let linear_unit = match linear_unit.as_deref() {
        None => None,
        Some(u) => Some(LinearUnit::from_project(u).ok_or_else(|| {
            JsError::new(&format!(
                "design_axis.linear_unit must be \"m\", \"ft\" or \"usft\" (got \"{u}\")"
            ))
        })?),
    };
    let opts = AxisOptions {
        alignment,
        linear_unit,
    };
    let info = AxisInfo::read(bytes, file_name, &opts).map_err(err)?;
    serde_json::to_string(&info).map_err(|e| JsError::new(&e.to_string()))
}
