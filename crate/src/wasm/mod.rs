//! WebAssembly bindings (wasm-bindgen): a thin layer over the core, one file per export.
//! Compiled only for `wasm32`; errors become a JS `Error` carrying the core's message, typed
//! (`code`, `params`: [`error`]).
//!
//! The web app loads two modules built from this crate (docs/performance.md "the lazy
//! module"): `--features hot` has what a run needs (the `Pipeline` with the typed results and
//! the CSVs, a design axis given as the bytes of `design_axis::encoding`, steering, the project
//! editor's calls); `--features cold` has what is loaded on first need (the HTML report and the
//! JSON export as another run of the inputs, the LandXML and point-table readers giving those
//! bytes, the calibration check, the import preview and `inspectLog`). With neither feature
//! (the Node module of the tests) or both, every export is there.

/// The hot module's exports: `hot`, or neither feature.
macro_rules! in_hot {
    ($($i:item)*) => { $(#[cfg(any(feature = "hot", not(feature = "cold")))] $i)* };
}
/// The cold module's exports: `cold`, or neither feature.
macro_rules! in_cold {
    ($($i:item)*) => { $(#[cfg(any(feature = "cold", not(feature = "hot")))] $i)* };
}

#[cfg(feature = "dev-tools")]
mod benchmark;
mod design_axis;
mod error;
mod jobs;
mod pipeline;
mod rings;
#[cfg(feature = "dev-tools")]
mod simulate;

in_hot! {
    mod project;
    mod steering;
    mod typed;
    pub use project::{message_text, project_check, project_defaults, project_parse};
    pub use steering::SteeringLogJs;
}
in_cold! {
    mod calibrate;
    mod text_outputs;
    mod inspect;
    mod preview;
    mod solve_cycle;
    pub use solve_cycle::solve_cycle;
    pub use calibrate::CalibrationCheck;
    pub use inspect::inspect_log;
    pub use preview::{import_presets, preview_log};
}

#[cfg(feature = "dev-tools")]
pub use benchmark::benchmark_cycle;
#[cfg(any(feature = "cold", not(feature = "hot")))]
pub use design_axis::*;
pub use error::JsError;
pub use pipeline::Pipeline;
#[cfg(all(feature = "hot", not(feature = "cold")))]
pub use project::set_chinese_texts;
#[cfg(feature = "dev-tools")]
pub use simulate::simulate;
