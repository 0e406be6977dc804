//! WebAssembly bindings (wasm-bindgen): a thin layer over the core, one file per export.
//! Compiled only for `wasm32`; errors become a JS `Error` carrying the core's message, typed
//! (`code`, `params`: [`error`]).

#[cfg(feature = "dev-tools")]
mod benchmark;
mod calibrate;
mod design_axis;
mod error;
mod inspect;
mod pipeline;
mod preview;
mod project;
#[cfg(feature = "dev-tools")]
mod simulate;
mod solve_cycle;
mod steering;
mod typed;

#[cfg(feature = "dev-tools")]
pub use benchmark::benchmark_cycle;
pub use calibrate::CalibrationCheck;
pub use design_axis::design_axis_info;
pub use error::JsError;
pub use inspect::inspect_log;
pub use pipeline::Pipeline;
pub use preview::{import_presets, preview_log};
pub use project::{message_text, project_check, project_defaults, project_parse};
#[cfg(feature = "dev-tools")]
pub use simulate::simulate;
pub use solve_cycle::solve_cycle;
pub use steering::SteeringLogJs;
