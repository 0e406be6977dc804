//! # ShieldPose
//!
//! The attitude of a tunnel-boring machine's shield from the prism coordinates of a robotic
//! total station and the pitch/roll samples of a dual-axis inclinometer, after Pan & Fan,
//! "A rigorous calculating model of inclinometer-data fusion in TBM attitude" (J. Tongji Univ.
//! 2018), with the corrections of `shared/spec/model.md`. Equation numbers are the paper's.
//!
//! The numerical core is pure Rust without I/O, one module per concept of the paper:
//!
//! | module | paper | what |
//! |---|---|---|
//! | [`rotation`] | §1 | `Rx`, `Ry`, `Rz`, yaw/pitch/roll decomposition |
//! | [`calibration`] | §1.1 | the shield frame from the calibration survey |
//! | [`inclinometer`] | §1.2–1.4, eqs. 1–7 | the rigorous calibration model (`Rc`, `Rv`), model 1 |
//! | [`robust`] | §2, eqs. 8–11 | robust estimate of a cycle's samples, its covariance |
//! | [`prism_covariance`] | §3 | D2: isotropic or polar |
//! | [`fusion`] | §3, eqs. 12–19 | least-squares collocation, residuals, w-tests |
//! | [`reliability`] | beyond | global test, MDB, external reliability, error ellipses |
//! | [`cycle`] | beyond | a cycle's status, prisms-only, outlier exclusion |
//! | [`design_axis`] | beyond | design tunnel axis: chainage and deviations |
//!
//! Thin layers over it: [`single_cycle`] (the single-cycle JSON), [`pipeline`] (the logs in,
//! results out, streamed), the `wasm` bindings (only on `wasm32`) and the `shieldpose` CLI.
//!
//! ```
//! use shieldpose::calibration::{NamedPoint, Survey};
//! use shieldpose::cycle::{solve_cycle, Calibration, CycleOptions, InclinometerInput, Setup};
//! use shieldpose::fusion::PrismObservation;
//! use shieldpose::inclinometer::Model;
//! use nalgebra::{Matrix3, Vector3};
//!
//! // The paper's Table 2 survey and Table 3 group 1 calibration readings.
//! let p = |x, y, z| Vector3::new(x, y, z);
//! let cal = Calibration {
//!     survey: Survey {
//!         tail: p(28176.833, 23355.424, -8.670),
//!         head: p(28176.806, 23362.304, -8.663),
//!         prisms: vec![
//!             NamedPoint { name: "P1".into(), xyz: p(28175.998, 23358.760, -6.178) },
//!             NamedPoint { name: "P2".into(), xyz: p(28176.991, 23354.863, -6.095) },
//!         ],
//!     },
//!     omega_p_deg: 0.1, omega_s_deg: 0.1, theta_deg: 0.1,
//! };
//! let setup = Setup::new(&cal, Model::Rigorous)?;
//! assert!((setup.frame.length - 6.88006).abs() < 1e-5);
//!
//! // One construction cycle: two prisms (1 mm) and 100 inclinometer samples (degrees).
//! let cov = Matrix3::identity() * 1e-6;
//! let prisms = [
//!     PrismObservation { index: 0, xyz: p(28175.987563, 23359.960327, -6.132946), cov },
//!     PrismObservation { index: 1, xyz: p(28177.016133, 23356.068185, -6.089417), cov },
//! ];
//! let samples: Vec<[f64; 2]> =
//!     (0..100).map(|i| [0.6028 + 0.004 * (i as f64 * 0.7).sin(), 0.5972 + 0.004 * (i as f64 * 1.3).cos()]).collect();
//! let sol = solve_cycle(&setup, &prisms, InclinometerInput::Samples(&samples), &CycleOptions::default())?;
//! assert_eq!(sol.status.as_str(), "ok");
//! println!("tail {:?}, pitch {:.4}°", sol.fusion.tail, sol.fusion.attitude.pitch.to_degrees());
//! # Ok::<(), shieldpose::error::CoreError>(())
//! ```
// NaN must fail every range check on input-driven values: `!(x > 0.0)` is deliberate.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod calibrate;
pub mod calibration;
pub mod cycle;
pub mod design_axis;
pub mod error;
pub mod fast_hash;
mod fm;
pub mod fusion;
pub mod inclinometer;
pub(crate) mod le_bytes;
pub mod messages;
pub mod order;
pub mod pipeline;
pub mod polar;
pub mod prism_covariance;
pub mod reliability;
pub mod robust;
pub mod rotation;
pub mod settings;
pub mod simulate;
pub mod single_cycle;
pub mod stats;
pub mod steering;

#[cfg(target_arch = "wasm32")]
pub mod wasm;
