//! The design-axis readers for the app (cold module): `designAxisInfo(fileName, bytes,
//! alignment?, linearUnit?)`, what the app shows about an axis file before a run (its unit, the
//! alignment read and the others to pick from, the stations covered, the warnings, typed), a
//! plain JS object ([`AxisInfo`]); `designAxisGeometry(projectJson, fileName, bytes, alignment?)`, the axis read
//! with the project's `design_axis.linear_unit` as the bytes of `design_axis::encoding`, for the
//! hot module's `Pipeline.setDesignAxisGeometry`. Both throw `PATH:LINE: REASON` (typed).

in_cold! {
    use super::error::{err, JsError};
    use crate::design_axis::{encoding, AxisInfo, AxisOptions, DesignAxis, LinearUnit};
    use wasm_bindgen::prelude::*;

    /// `linearUnit`: the project's `design_axis.linear_unit` (`"m"`, `"ft"`, `"usft"`), if any.
    #[wasm_bindgen(js_name = designAxisInfo)]
    pub fn design_axis_info(
        file_name: &str,
        bytes: &[u8],
        alignment: Option<String>,
        linear_unit: Option<String>,
    ) -> Result<JsValue, JsError> {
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
        serde::Serialize::serialize(&info, &serde_wasm_bindgen::Serializer::json_compatible())
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// The axis file read as `new Pipeline(projectJson, …).setDesignAxis(fileName, bytes,
    /// alignment)` reads it, as bytes for `setDesignAxisGeometry`.
    #[wasm_bindgen(js_name = designAxisGeometry)]
    pub fn design_axis_geometry(
        project_json: &str,
        file_name: &str,
        bytes: &[u8],
        alignment: Option<String>,
    ) -> Result<Vec<u8>, JsError> {
        let opts = AxisOptions {
            alignment,
            linear_unit: crate::pipeline::linear_unit_of(project_json),
        };
        let axis = DesignAxis::parse_with(bytes, file_name, &opts).map_err(err)?;
        Ok(encoding::encode(&axis))
    }
}
