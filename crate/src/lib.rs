pub mod calibration;
pub mod error;
pub mod fusion;
pub mod inclinometer;
pub mod robust;
pub mod rotation;
