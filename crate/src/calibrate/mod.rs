//! Beyond the paper: the calibration check (formats.md 1.1 "Calibration check", issue 14,
//! docs/calibration.md). The installation parameters of the project's `calibration`
//! (`omega_p_deg`, `omega_s_deg`, `theta_deg`) are estimated from the drive itself: every cycle
//! with ≥ 3 accepted prisms and a usable inclinometer gives the shield's attitude from the
//! prisms alone and the inclinometer's robust estimate; over many cycles the readings predicted
//! from the attitude through eqs. (2), (4) over-determine the three parameters.
//!
//! | module | what |
//! |---|---|
//! | [`model`] | the readings predicted from attitude and installation, with Jacobians |
//! | [`adjust`] | the Gauss–Helmert adjustment, errors in both, w-test exclusion of cycles |
//! | [`collect`](mod@collect) | the eligible cycles of a log pipeline run |
//! | [`drift`] | the adjustment in windows, and the search for a step |
//! | [`check`](mod@check) | the whole check: tests against the project, effect in mm, `--write` values, JSON |
//! | [`logs`] | the check of two logs fed in chunks (the app's binding) |
//! | [`report`] | the HTML report (table and drift plot) |
//!
//! No I/O: cycles come in as prism observations and samples, the result goes out as a
//! serialisable value.

pub mod adjust;
pub mod check;
pub mod collect;
pub mod drift;
pub mod logs;
pub mod model;
pub mod report;

pub use adjust::{adjust, AdjustOptions, Adjustment, CycleObservation};
pub use check::{check, CalibrationCheck, CheckOptions};
pub use collect::{collect, collect_strings, Collected};
pub use logs::{LogCheck, LogCheckError, LogCheckResult};

use crate::cycle::{solve_cycle, CycleOptions, InclinometerInput, Setup, Status};
use crate::error::CoreError;
#[allow(unused_imports)]
use crate::fm::Libm;
use crate::fusion::PrismObservation;
use nalgebra::{Matrix2, SMatrix, Vector2, Vector3};
use thiserror::Error;

/// Why a calibration check could not run.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CalibrateError {
    #[error("{found} eligible cycle(s) (≥ 3 accepted prisms and a usable inclinometer), at least {needed} needed")]
    TooFewCycles { found: usize, needed: usize },
    #[error("the calibration check needs the rigorous model (\"model\": 2)")]
    Model1,
    #[error("singular normal equations: the drive's attitudes do not determine the installation")]
    Singular,
    #[error("a cycle's covariance of predicted readings is not positive definite")]
    NotPositiveDefinite,
    #[error("the installation parameters give readings that are no possible tilt")]
    ImpossibleReadings,
    #[error("the adjustment did not converge in {0} iterations")]
    NotConverged(usize),
    #[error("{0}")]
    Core(#[from] CoreError),
}

/// One eligible cycle: its id, reference time, observations for the adjustment and the prism
/// observations (for the effect on tail and head).
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationCycle {
    pub id: String,
    pub time: String,
    pub observation: CycleObservation,
    pub prisms: Vec<PrismObservation>,
}

/// A cycle's contribution, or `None` when it is not eligible: fewer than 3 prisms, no usable
/// inclinometer estimate, or no prisms-only solution (its exclusion of prisms by the w-test
/// included, at least 3 prisms remaining).
pub fn observe_cycle(
    setup: &Setup,
    id: &str,
    time: &str,
    prisms: &[PrismObservation],
    samples: &[[f64; 2]],
    opts: &CycleOptions,
) -> Option<CalibrationCycle> {
    if prisms.len() < 3 {
        return None;
    }
    let incl = crate::cycle::estimate_samples(samples, opts).ok()?;
    let sol = solve_cycle(setup, prisms, InclinometerInput::Samples(&[]), opts).ok()?;
    if !matches!(sol.status, Status::PrismsOnly | Status::PrismExcluded)
        || sol.inclinometer.is_some()
    {
        return None;
    }
    let f = &sol.fusion;
    let (att, jac) = attitude_jacobian(&setup.mounting.rc, f.beta_ts, f.sin_alpha_ts)?;
    let dx = f.dx.fixed_view::<2, 2>(0, 0).into_owned();
    Some(CalibrationCycle {
        id: id.to_string(),
        time: time.to_string(),
        observation: CycleObservation {
            omega: Vector2::new(incl.omega_rad[0], incl.omega_rad[1]),
            d0: incl.d0_rad2,
            attitude: att,
            d_attitude: jac * dx * jac.transpose(),
        },
        prisms: prisms.to_vec(),
    })
}

/// `(pitch, roll)` of a fusion's rotation from its tilt parameters `(beta_ts, s = sin
/// alpha_ts)`, and the Jacobian `d(pitch, roll) / d(beta_ts, s)`. The project's up direction in
/// shield coordinates is `u = Rcᵀ (sin β, cos β sin α, cos β cos α)` (the yaw drops out);
/// `pitch = asin u_x`, `roll = atan2(u_y, u_z)`.
pub fn attitude_jacobian(
    rc: &nalgebra::Matrix3<f64>,
    beta: f64,
    s: f64,
) -> Option<(Vector2<f64>, Matrix2<f64>)> {
    if !(s.abs() < 1.0) {
        return None;
    }
    let (sb, cb) = beta.l_sin_cos();
    let ca = (1.0 - s * s).sqrt();
    let t = rc.transpose();
    let u = t * Vector3::new(sb, cb * s, cb * ca);
    let du_b = t * Vector3::new(cb, -sb * s, -sb * ca);
    let du_s = t * Vector3::new(0.0, cb, -cb * s / ca);
    let kp = (1.0 - u.x * u.x).sqrt();
    let h = u.y * u.y + u.z * u.z;
    if !(kp > 0.0 && h > 0.0) {
        return None;
    }
    let row = |du: &Vector3<f64>| [du.x / kp, (u.z * du.y - u.y * du.z) / h];
    let (a, b) = (row(&du_b), row(&du_s));
    let jac = SMatrix::<f64, 2, 2>::new(a[0], b[0], a[1], b[1]);
    Some((
        Vector2::new(u.x.clamp(-1.0, 1.0).l_asin(), u.y.l_atan2(u.z)),
        jac,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inclinometer::{Model, Mounting};
    use crate::rotation::{rx, ry, rz, Attitude};

    #[test]
    fn attitude_and_its_jacobian() {
        let m = Mounting::new(0.004, 0.006, 0.003, 0.001, Model::Rigorous).unwrap();
        let (b, s) = (0.012, -0.009);
        let r = |b: f64, s: f64| rz(0.7) * rz(m.theta) * ry(-b) * rx(s.asin()) * m.rc;
        let att = Attitude::from_rotation(&r(b, s));
        let (a, j) = attitude_jacobian(&m.rc, b, s).unwrap();
        assert!((a[0] - att.pitch).abs() < 1e-15 && (a[1] - att.roll).abs() < 1e-15);
        let h = 1e-7;
        let f = |b: f64, s: f64| {
            let a = Attitude::from_rotation(&r(b, s));
            Vector2::new(a.pitch, a.roll)
        };
        let cb = (f(b + h, s) - f(b - h, s)) / (2.0 * h);
        let cs = (f(b, s + h) - f(b, s - h)) / (2.0 * h);
        assert!((j.column(0) - cb).amax() < 1e-8 && (j.column(1) - cs).amax() < 1e-8);
    }
}
