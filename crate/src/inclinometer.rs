//! The rigorous inclinometer calibration model (paper §1.2–1.4, eqs. 1–7; model.md §2).
//!
//! The dual-axis sensor reads `omega_p` (pitch axis) and `omega_s` (roll axis). They give the
//! sensor tilt `beta = omega_p`, `sin(alpha) = sin(omega_s) / cos(omega_p)` (eq. 2, corrected).
//! The installation of the sensor in the shield is `Rc = Rx(-alpha_t) Ry(beta_t) Rz(-theta)
//! Ry(-beta)` (eq. 4, with theta the right way round per eqs. 4/5), and in construction the shield
//! -> level rotation is `Rv = Rz(theta) Ry(-beta_ts) Rx(alpha_ts) Rc` (eq. 5).

use crate::error::CoreError;
#[allow(unused_imports)]
use crate::fm::Libm;
use crate::rotation::{rx, ry, rz};
use nalgebra::{Matrix2, Matrix3};

/// Which calibration model relates sensor and shield.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Model {
    /// The paper's "model 1": sensor axes assumed parallel to the shield's (`Rc = I`,
    /// `theta = 0`). Kept for comparison only.
    AxesParallel,
    /// The paper's rigorous "model 2" (default).
    #[default]
    Rigorous,
}

impl Model {
    /// The paper's model number, 1 or 2.
    pub fn number(self) -> u8 {
        match self {
            Model::AxesParallel => 1,
            Model::Rigorous => 2,
        }
    }
    /// From the paper's model number.
    pub fn from_number(n: u8) -> Option<Self> {
        match n {
            1 => Some(Model::AxesParallel),
            2 => Some(Model::Rigorous),
            _ => None,
        }
    }
}

/// Readings to tilt (eq. 2, corrected): returns `(beta, sin alpha)`.
pub fn readings_to_tilt(omega_p: f64, omega_s: f64) -> Result<(f64, f64), CoreError> {
    if !omega_p.is_finite() || !omega_s.is_finite() {
        return Err(CoreError::NonFinite("inclinometer readings".into()));
    }
    let s = omega_s.l_sin() / omega_p.l_cos();
    if !(s.abs() < 1.0) {
        return Err(CoreError::InvalidInput(format!(
            "inclinometer readings ({:.4}°, {:.4}°) are not a possible tilt",
            omega_p.to_degrees(),
            omega_s.to_degrees()
        )));
    }
    Ok((omega_p, s))
}

/// Jacobian `A0 = d(beta_ts, sin alpha_ts) / d(omega_ps, omega_ss)` (eq. 14, corrected sign).
pub fn a0(omega_ps: f64, omega_ss: f64) -> Matrix2<f64> {
    let (sp, cp) = omega_ps.l_sin_cos();
    let (ss, cs) = omega_ss.l_sin_cos();
    Matrix2::new(1.0, 0.0, ss * sp / (cp * cp), cs / cp)
}

/// How the inclinometer sits in the shield: `Rc` and the `theta` the model uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mounting {
    /// Shield -> inclinometer rotation (eq. 4); identity for model 1.
    pub rc: Matrix3<f64>,
    /// Horizontal angle between the shield's and the sensor's pitch axes; 0 for model 1.
    pub theta: f64,
    /// Calibration tilt of the sensor `beta_t` (radians).
    pub beta_t: f64,
    /// Calibration tilt of the sensor `alpha_t` (radians).
    pub alpha_t: f64,
}

impl Mounting {
    /// Eq. (4) from the calibration readings `omega_p, omega_s`, the angle `theta` (all radians)
    /// and the shield's calibration pitch `beta` (from the survey).
    pub fn new(
        omega_p: f64,
        omega_s: f64,
        theta: f64,
        beta: f64,
        model: Model,
    ) -> Result<Self, CoreError> {
        if !theta.is_finite() || !beta.is_finite() {
            return Err(CoreError::NonFinite("inclinometer calibration".into()));
        }
        let (beta_t, sin_alpha_t) = readings_to_tilt(omega_p, omega_s)?;
        let alpha_t = sin_alpha_t.l_asin();
        Ok(match model {
            Model::Rigorous => Mounting {
                rc: rx(-alpha_t) * ry(beta_t) * rz(-theta) * ry(-beta),
                theta,
                beta_t,
                alpha_t,
            },
            Model::AxesParallel => Mounting {
                rc: Matrix3::identity(),
                theta: 0.0,
                beta_t,
                alpha_t,
            },
        })
    }

    /// The tilt part of eq. (5)/(13) without the heading: `Rz(theta) Ry(-beta_ts) Rx(alpha_ts) Rc`.
    pub fn rv(&self, beta_ts: f64, alpha_ts: f64) -> Matrix3<f64> {
        rz(self.theta) * ry(-beta_ts) * rx(alpha_ts) * self.rc
    }

    /// Forward sensor model: the readings `(omega_p, omega_s)` that a true shield -> level
    /// rotation produces, `omega = asin` of the vertical components of the X and Y columns of
    /// `R_true Rcᵀ`.
    pub fn forward_readings(&self, r_true: &Matrix3<f64>) -> (f64, f64) {
        let m = r_true * self.rc.transpose();
        (
            m[(2, 0)].clamp(-1.0, 1.0).l_asin(),
            m[(2, 1)].clamp(-1.0, 1.0).l_asin(),
        )
    }
}

/// Pitch and the paper's approximate roll from `Rv` (eq. 7):
/// `pitch = asin Rv[2][0]`, `roll_eq7 = sign(Rv[2][1]) acos(Rv[1][1])`.
pub fn eq7(rv: &Matrix3<f64>) -> (f64, f64) {
    let pitch = rv[(2, 0)].clamp(-1.0, 1.0).l_asin();
    let roll = rv[(1, 1)].clamp(-1.0, 1.0).l_acos();
    (pitch, if rv[(2, 1)] < 0.0 { -roll } else { roll })
}

/// The exact roll of `Rv`: `asin(Rv[2][1] / cos(pitch))`.
pub fn roll_exact(rv: &Matrix3<f64>) -> f64 {
    let pitch = rv[(2, 0)].clamp(-1.0, 1.0).l_asin();
    (rv[(2, 1)] / pitch.l_cos()).clamp(-1.0, 1.0).l_asin()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a0_matches_finite_differences() {
        let (wp, ws) = (0.03, -0.02);
        let f = |p: f64, s: f64| readings_to_tilt(p, s).unwrap();
        let h = 1e-7;
        let a = a0(wp, ws);
        let dp = (
            (f(wp + h, ws).1 - f(wp - h, ws).1) / (2.0 * h),
            (f(wp, ws + h).1 - f(wp, ws - h).1) / (2.0 * h),
        );
        assert!((a[(1, 0)] - dp.0).abs() < 1e-8);
        assert!((a[(1, 1)] - dp.1).abs() < 1e-8);
    }

    #[test]
    fn impossible_readings_are_an_error() {
        assert!(readings_to_tilt(1.5, 1.2).is_err());
        assert!(readings_to_tilt(f64::NAN, 0.0).is_err());
    }
}
