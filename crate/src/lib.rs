pub mod calibration;
pub mod cycle;
pub mod design_axis;
pub mod error;
pub mod fusion;
pub mod inclinometer;
pub mod pipeline;
pub mod prism_covariance;
pub mod robust;
pub mod rotation;
pub mod stats;
pub mod settings;
pub mod simulate;
pub mod single_cycle;

#[cfg(target_arch = "wasm32")]
pub mod wasm;
