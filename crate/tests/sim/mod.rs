//! A tiny forward simulator for the tests: a shield with known pose, exact prism coordinates
//! and exact inclinometer readings from the forward sensor model of model.md §2.
#![allow(dead_code)]

use nalgebra::{Matrix2, Matrix3, Vector3};
use shieldpose::calibration::{NamedPoint, Survey};
use shieldpose::cycle::{Calibration, Setup};
use shieldpose::fusion::PrismObservation;
use shieldpose::inclinometer::Model;
use shieldpose::rotation::{ry, rz, Attitude};

#[derive(Debug, Clone)]
pub struct Scene {
    pub cal: Calibration,
    pub setup: Setup,
    /// True construction pose.
    pub truth: Attitude,
    pub tail: Vector3<f64>,
    pub head: Vector3<f64>,
    /// Exact construction prism coordinates, in calibration order.
    pub prisms: Vec<Vector3<f64>>,
    /// Exact readings (degrees).
    pub readings_deg: [f64; 2],
}

/// Builds a scene. `shield_prisms` are shield coordinates; `cal_pose` = (gamma0, beta) of the
/// calibration; `incl` = (omega_p, omega_s, theta) of the calibration, radians.
#[allow(clippy::too_many_arguments)]
pub fn scene(
    length: f64,
    shield_prisms: &[Vector3<f64>],
    cal_tail: Vector3<f64>,
    cal_pose: (f64, f64),
    incl: (f64, f64, f64),
    truth: Attitude,
    tail: Vector3<f64>,
    model: Model,
) -> Scene {
    let e = rz(cal_pose.0) * ry(-cal_pose.1);
    let survey = Survey {
        tail: cal_tail,
        head: cal_tail + e * Vector3::new(length, 0.0, 0.0),
        prisms: shield_prisms
            .iter()
            .enumerate()
            .map(|(i, p)| NamedPoint {
                name: format!("P{}", i + 1),
                xyz: cal_tail + e * p,
            })
            .collect(),
    };
    let cal = Calibration {
        survey,
        omega_p_deg: incl.0.to_degrees(),
        omega_s_deg: incl.1.to_degrees(),
        theta_deg: incl.2.to_degrees(),
    };
    let setup = Setup::new(&cal, model).unwrap();
    let r = truth.rotation();
    // Shield coordinates as the core derives them (equal to shield_prisms up to rounding).
    let prisms = setup
        .frame
        .prisms
        .iter()
        .map(|p| tail + r * p.xyz)
        .collect();
    let (wp, ws) = setup.mounting.forward_readings(&r);
    Scene {
        head: tail + r * Vector3::new(setup.frame.length, 0.0, 0.0),
        cal,
        setup,
        truth,
        tail,
        prisms,
        readings_deg: [wp.to_degrees(), ws.to_degrees()],
    }
}

impl Scene {
    pub fn observations(&self, sigma_m: f64) -> Vec<PrismObservation> {
        self.prisms
            .iter()
            .enumerate()
            .map(|(i, q)| PrismObservation {
                index: i,
                xyz: *q,
                cov: Matrix3::identity() * sigma_m * sigma_m,
            })
            .collect()
    }
}

/// `D0` for a reading sigma in degrees.
pub fn d0(sigma_deg: f64) -> Matrix2<f64> {
    Matrix2::identity() * sigma_deg.to_radians().powi(2)
}

/// Three prisms on the shield's upper half, typical of a TBM.
pub fn three_prisms() -> Vec<Vector3<f64>> {
    vec![
        Vector3::new(3.3, 1.0, 2.5),
        Vector3::new(-0.5, -1.1, 2.6),
        Vector3::new(3.4, -0.9, 2.4),
    ]
}
