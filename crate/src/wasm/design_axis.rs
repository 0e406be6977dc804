//! The design-axis readers for the app (cold module): `designAxisGeometry(projectJson, fileName,
//! bytes, alignment?)`, the axis read with the project's `design_axis.linear_unit` as the bytes
//! of `design_axis::encoding`, for the hot module's `Pipeline.setDesignAxisGeometry`; and
//! `designAxisRead(…)`, the same read once when the user chooses the file, with what the app
//! shows about it before a run (its unit, the alignment read and the others to pick from, the
//! stations covered, the warnings, typed: [`AxisInfo`]). Both throw `PATH:LINE: REASON` (typed).

in_cold! {
    use super::error::{err, JsError};
    use crate::design_axis::{encoding, AxisInfo, AxisOptions, DesignAxis};
    use wasm_bindgen::prelude::*;

    /// The axis file read as the run reads it: with the project's `design_axis.linear_unit`.
    fn read(
        project_json: &str,
        file_name: &str,
        bytes: &[u8],
        alignment: Option<String>,
    ) -> Result<(DesignAxis, AxisOptions), JsError> {
        let opts = AxisOptions {
            alignment,
            linear_unit: crate::pipeline::linear_unit_of(project_json),
        };
        let axis = DesignAxis::parse_with(bytes, file_name, &opts).map_err(err)?;
        Ok((axis, opts))
    }

    /// The axis file read once for the app, when the user chooses it: `{ info, geometry }`,
    /// what the app shows about it ([`AxisInfo`], a plain object) and the bytes of
    /// `designAxisGeometry` for the run, both of the file read with the project's
    /// `design_axis.linear_unit` as the run reads it.
    #[wasm_bindgen(js_name = designAxisRead)]
    pub fn design_axis_read(
        project_json: &str,
        file_name: &str,
        bytes: &[u8],
        alignment: Option<String>,
    ) -> Result<JsValue, JsError> {
        let (axis, opts) = read(project_json, file_name, bytes, alignment)?;
        let info = AxisInfo::of(&axis, bytes, &opts);
        let info = serde::Serialize::serialize(&info, &serde_wasm_bindgen::Serializer::json_compatible())
            .map_err(|e| JsError::new(&e.to_string()))?;
        let out = js_sys::Object::new();
        let geometry = js_sys::Uint8Array::from(encoding::encode(&axis).as_slice());
        for (k, v) in [("info", info), ("geometry", geometry.into())] {
            js_sys::Reflect::set(&out, &JsValue::from_str(k), &v)
                .map_err(|_| JsError::new("designAxisRead: cannot build its result"))?;
        }
        Ok(out.into())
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
        let (axis, _) = read(project_json, file_name, bytes, alignment)?;
        Ok(encoding::encode(&axis))
    }
}
