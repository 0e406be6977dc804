//! The observation model of the calibration check: the inclinometer's readings predicted from
//! the shield's attitude and the installation parameters (model.md §2, eqs. 2, 4, 5).
//!
//! Unknowns `x = (omega_p, omega_s, theta)` (radians): the calibration readings and the angle
//! of eq. (4). With the survey's calibration pitch `beta` fixed they give the installation
//! `Rc(x) = Rx(-alpha_t) Ry(omega_p) Rz(-theta) Ry(-beta)`, `sin alpha_t = sin omega_s / cos
//! omega_p` (eq. 2). The shield attitude `a = (pitch, roll)` (the decomposition of model.md §2)
//! enters through the project's up direction in shield coordinates,
//! `u(a) = (sin p, cos p sin r, cos p cos r)` (the third row of `Rz(yaw) Ry(-p) Rx(r)`; the yaw
//! drops out). The forward sensor model then reads
//! `omega_ps = asin (Rc u)_x`, `omega_ss = asin (Rc u)_y` — the same as
//! [`Mounting::forward_readings`](crate::inclinometer::Mounting::forward_readings).

#[allow(unused_imports)]
use crate::fm::Libm;
use crate::rotation::{drx, dry, drz, rx, ry, rz};
use nalgebra::{Matrix2, Matrix3, SMatrix, Vector2, Vector3};

/// 2×3 Jacobian (readings by installation parameters).
pub type Matrix2x3 = SMatrix<f64, 2, 3>;

/// The installation parameters `(omega_p, omega_s, theta)`, radians.
pub type Installation = nalgebra::Vector3<f64>;

/// `Rc(x)` and its partial derivatives by the three parameters.
pub struct InstallationModel {
    pub rc: Matrix3<f64>,
    pub d_rc: [Matrix3<f64>; 3],
}

impl InstallationModel {
    /// Eq. (4) at `x` with the survey's calibration pitch `beta`. `None` when the readings are
    /// no possible tilt (`|sin omega_s / cos omega_p| >= 1`).
    pub fn at(x: &Installation, beta: f64) -> Option<Self> {
        let (wp, ws, theta) = (x[0], x[1], x[2]);
        let (sp, cp) = wp.l_sin_cos();
        let (ss, cs) = ws.l_sin_cos();
        let sa = ss / cp;
        if !(sa.abs() < 1.0) {
            return None;
        }
        let alpha = sa.l_asin();
        let ca = alpha.l_cos();
        // d alpha_t / d omega_p, d alpha_t / d omega_s (the second row of eq. 14's A0 / cos).
        let da_dp = ss * sp / (cp * cp) / ca;
        let da_ds = cs / cp / ca;
        let (xa, dxa) = (rx(-alpha), -drx(-alpha));
        let (yp, dyp) = (ry(wp), dry(wp));
        let (zt, dzt) = (rz(-theta), -drz(-theta));
        let yb = ry(-beta);
        let right = yp * zt * yb;
        Some(InstallationModel {
            rc: xa * right,
            d_rc: [
                dxa * right * da_dp + xa * dyp * zt * yb,
                dxa * right * da_ds,
                xa * yp * dzt * yb,
            ],
        })
    }
}

/// The project's up direction in shield coordinates for `(pitch, roll)`, and its derivatives.
pub fn up(pitch: f64, roll: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let (sp, cp) = pitch.l_sin_cos();
    let (sr, cr) = roll.l_sin_cos();
    (
        Vector3::new(sp, cp * sr, cp * cr),
        Vector3::new(cp, -sp * sr, -sp * cr),
        Vector3::new(0.0, cp * cr, -cp * sr),
    )
}

/// The predicted readings `h(a, x)` with their Jacobians `H_a = dh/da` (2×2) and
/// `H_x = dh/dx` (2×3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    pub readings: Vector2<f64>,
    pub h_a: Matrix2<f64>,
    pub h_x: Matrix2x3,
}

/// Predicts the readings for the attitude `a = (pitch, roll)` under `m`. `None` when a
/// predicted reading would be at ±90°.
pub fn predict(m: &InstallationModel, a: &Vector2<f64>) -> Option<Prediction> {
    let (u, du_p, du_r) = up(a[0], a[1]);
    let s = m.rc * u;
    let k = [1.0 - s[0] * s[0], 1.0 - s[1] * s[1]];
    if !(k[0] > 0.0 && k[1] > 0.0) {
        return None;
    }
    let f = [1.0 / k[0].sqrt(), 1.0 / k[1].sqrt()];
    let (dp, dr) = (m.rc * du_p, m.rc * du_r);
    let mut h_x = Matrix2x3::zeros();
    for (j, d) in m.d_rc.iter().enumerate() {
        let c = d * u;
        h_x[(0, j)] = c[0] * f[0];
        h_x[(1, j)] = c[1] * f[1];
    }
    Some(Prediction {
        readings: Vector2::new(
            s[0].clamp(-1.0, 1.0).l_asin(),
            s[1].clamp(-1.0, 1.0).l_asin(),
        ),
        h_a: Matrix2::new(dp[0] * f[0], dr[0] * f[0], dp[1] * f[1], dr[1] * f[1]),
        h_x,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inclinometer::{Model, Mounting};
    use crate::rotation::Attitude;

    #[test]
    fn prediction_is_the_forward_sensor_model() {
        let x = Installation::new(0.011, -0.007, 0.02);
        let beta = 0.003;
        let m = InstallationModel::at(&x, beta).unwrap();
        let mount = Mounting::new(x[0], x[1], x[2], beta, Model::Rigorous).unwrap();
        assert!((m.rc - mount.rc).amax() < 1e-15);
        let att = Attitude {
            yaw: 1.9,
            pitch: 0.013,
            roll: -0.021,
        };
        let (wp, ws) = mount.forward_readings(&att.rotation());
        let p = predict(&m, &Vector2::new(att.pitch, att.roll)).unwrap();
        assert!((p.readings[0] - wp).abs() < 1e-15 && (p.readings[1] - ws).abs() < 1e-15);
    }
}
