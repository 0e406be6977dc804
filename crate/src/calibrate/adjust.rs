//! The rigorous adjustment of the installation parameters: a Gauss–Helmert model with errors
//! in both the inclinometer readings and the prism-derived attitude, iterated to the adjusted
//! observations, with data snooping over cycles (docs/calibration.md).
//!
//! Per cycle `i` the observations are `l_i = (omega_i, a_i)`: the robust inclinometer estimate
//! `omega_i` (covariance `D0_i`, formats.md "Solving a cycle") and the attitude `a_i = (pitch,
//! roll)` of the cycle's prisms-only solution (covariance from its `Dx`, eq. 19). The two
//! condition equations are `f_i = omega_i − h(a_i, x) = 0` ([`super::model::predict`]). With
//! `B_i = [I, −H_a]`, `A_i = −H_x`, `Q_i = diag(D0_i, Da_i)`, `M_i = B_i Q_i B_iᵀ` and the
//! misclosure reduced to the original observations `w_i = f_i(l⁰, x⁰) + B_i (l_i − l⁰_i)`:
//! `N = Σ A_iᵀ M_i⁻¹ A_i`, `dx = −N⁻¹ Σ A_iᵀ M_i⁻¹ w_i`, `k_i = −M_i⁻¹ (A_i dx + w_i)`,
//! `v_i = Q_i B_iᵀ k_i`, new `l⁰ = l + v`, `x⁰ += dx` until the update vanishes. `Ω = Σ k_iᵀ M_i
//! k_i`, redundancy `2n − u`, `Qxx = N⁻¹`. The w-test of a reading (the blunder of one cycle's
//! inclinometer or attitude shows there first): `w = k_ij / √(Q_kk,i)_jj` with
//! `Q_kk,i = M_i⁻¹ − M_i⁻¹ A_i N⁻¹ A_iᵀ M_i⁻¹`.

use super::model::{predict, Installation, InstallationModel};
use super::CalibrateError;
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// One cycle's observations (radians, rad²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleObservation {
    /// The robust inclinometer estimate `(omega_ps, omega_ss)`.
    pub omega: Vector2<f64>,
    /// Its covariance `D0`.
    pub d0: Matrix2<f64>,
    /// `(pitch, roll)` of the prisms-only solution.
    pub attitude: Vector2<f64>,
    /// Its covariance.
    pub d_attitude: Matrix2<f64>,
}

/// How to adjust.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdjustOptions {
    /// Parameters held at their starting value (`omega_p`, `omega_s`, `theta`).
    pub fixed: [bool; 3],
    /// Critical value of the w-test for excluding cycles (`None`: no exclusion).
    pub exclusion: Option<f64>,
}

/// One cycle's contribution to the normal equations at the solution (for the drift check's
/// linearised sub-adjustments): `N_i = A_iᵀ M_i⁻¹ A_i`, `n_i = A_iᵀ M_i⁻¹ w_i`,
/// `c_i = w_iᵀ M_i⁻¹ w_i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Part {
    pub n: Matrix3<f64>,
    pub u: Vector3<f64>,
    pub c: f64,
}

/// The result of an adjustment.
#[derive(Debug, Clone, PartialEq)]
pub struct Adjustment {
    /// Estimated `(omega_p, omega_s, theta)`, radians.
    pub x: Installation,
    /// Cofactor matrix `N⁻¹` (a-priori, rad²); rows and columns of fixed parameters are 0.
    pub qxx: Matrix3<f64>,
    /// `Ω`, the redundancy and `sigma0 = √(Ω / r)`.
    pub omega: f64,
    pub redundancy: usize,
    pub sigma0: f64,
    /// Per input cycle: `None` when rejected, else the w-tests of its two readings.
    pub w: Vec<Option<[f64; 2]>>,
    /// Rejected input cycles, in the order of rejection.
    pub rejected: Vec<usize>,
    /// Per input cycle, its contribution at the solution (`None` when rejected).
    pub parts: Vec<Option<Part>>,
    pub iterations: usize,
}

impl Adjustment {
    /// Number of cycles used.
    pub fn used(&self) -> usize {
        self.w.iter().filter(|w| w.is_some()).count()
    }
}

/// Convergence: every parameter update and adjusted-observation change below this (rad).
const TOL: f64 = 1e-12;
const MAX_ITER: usize = 50;

/// Adjusts `obs` from the start `x0` (the parameters held fixed keep their value there), with
/// the calibration pitch `beta` of the survey, excluding cycles by the w-test when asked.
pub fn adjust(
    obs: &[CycleObservation],
    beta: f64,
    x0: &Installation,
    opts: &AdjustOptions,
) -> Result<Adjustment, CalibrateError> {
    let free = opts.fixed.iter().filter(|f| !**f).count();
    // At least one degree of freedom and three cycles.
    let needed = 3usize.max(free.div_ceil(2) + 1);
    if obs.len() < needed {
        return Err(CalibrateError::TooFewCycles {
            found: obs.len(),
            needed,
        });
    }
    let mut active = vec![true; obs.len()];
    let mut rejected = Vec::new();
    let mut x = *x0;
    loop {
        let mut a = solve(obs, &active, beta, &x, &opts.fixed)?;
        x = a.x;
        let worst =
            a.w.iter()
                .enumerate()
                .filter_map(|(i, w)| w.map(|w| (i, w[0].abs().max(w[1].abs()))))
                .max_by(|p, q| p.1.total_cmp(&q.1));
        let left = obs.len() - rejected.len();
        match (opts.exclusion, worst) {
            (Some(c), Some((i, w))) if w > c && left > needed => {
                active[i] = false;
                rejected.push(i);
            }
            _ => {
                a.rejected = rejected;
                return Ok(a);
            }
        }
    }
}

/// Per-cycle linearisation: `M⁻¹`, `A` and `w`, and `H_a`.
struct Lin {
    mm: Matrix2<f64>,
    m_inv: Matrix2<f64>,
    a: nalgebra::SMatrix<f64, 2, 3>,
    w: Vector2<f64>,
    h_a: Matrix2<f64>,
}

/// One Gauss–Helmert adjustment of the active cycles (no exclusion).
fn solve(
    obs: &[CycleObservation],
    active: &[bool],
    beta: f64,
    x0: &Installation,
    fixed: &[bool; 3],
) -> Result<Adjustment, CalibrateError> {
    let mut x = *x0;
    // Adjusted observations l⁰ = l + v.
    let mut l0: Vec<(Vector2<f64>, Vector2<f64>)> =
        obs.iter().map(|o| (o.omega, o.attitude)).collect();
    let mut lins: Vec<Option<Lin>> = Vec::with_capacity(obs.len());
    let mut iterations = 0;
    let (n_mat, dx) = loop {
        iterations += 1;
        let m = InstallationModel::at(&x, beta).ok_or(CalibrateError::ImpossibleReadings)?;
        lins.clear();
        let (mut n, mut u) = (Matrix3::zeros(), Vector3::zeros());
        for (i, o) in obs.iter().enumerate() {
            if !active[i] {
                lins.push(None);
                continue;
            }
            let (w0, a0) = l0[i];
            let p = predict(&m, &a0).ok_or(CalibrateError::ImpossibleReadings)?;
            let w = (w0 - p.readings) + (o.omega - w0) - p.h_a * (o.attitude - a0);
            let mm = o.d0 + p.h_a * o.d_attitude * p.h_a.transpose();
            let m_inv = mm
                .try_inverse()
                .ok_or(CalibrateError::NotPositiveDefinite)?;
            let mut a = -p.h_x;
            for (j, f) in fixed.iter().enumerate() {
                if *f {
                    a.set_column(j, &Vector2::zeros());
                }
            }
            let atm = a.transpose() * m_inv;
            n += atm * a;
            u += atm * w;
            lins.push(Some(Lin {
                mm,
                m_inv,
                a,
                w,
                h_a: p.h_a,
            }));
        }
        let mut nf = n;
        for (j, f) in fixed.iter().enumerate() {
            if *f {
                nf.set_row(j, &nalgebra::RowVector3::zeros());
                nf.set_column(j, &Vector3::zeros());
                nf[(j, j)] = 1.0;
                u[j] = 0.0;
            }
        }
        let chol = nf.cholesky().ok_or(CalibrateError::Singular)?;
        let dx = -chol.solve(&u);
        let mut change = dx.amax();
        for (i, o) in obs.iter().enumerate() {
            if let Some(l) = &lins[i] {
                let k = -l.m_inv * (l.a * dx + l.w);
                let v_w = o.d0 * k;
                let v_a = o.d_attitude * (-l.h_a.transpose() * k);
                let new = (o.omega + v_w, o.attitude + v_a);
                change = change.max((new.0 - l0[i].0).amax().max((new.1 - l0[i].1).amax()));
                l0[i] = new;
            }
        }
        x += dx;
        if !x.iter().all(|v| v.is_finite()) {
            return Err(CalibrateError::NotConverged(iterations));
        }
        if change < TOL {
            break (nf, dx);
        }
        if iterations >= MAX_ITER {
            return Err(CalibrateError::NotConverged(iterations));
        }
    };
    let mut qxx = n_mat.try_inverse().ok_or(CalibrateError::Singular)?;
    for (j, f) in fixed.iter().enumerate() {
        if *f {
            qxx.set_row(j, &nalgebra::RowVector3::zeros());
            qxx.set_column(j, &Vector3::zeros());
        }
    }
    // Statistics at the solution (the last linearisation, whose update was below TOL).
    let mut omega = 0.0;
    let mut w_tests = Vec::with_capacity(obs.len());
    let mut parts = Vec::with_capacity(obs.len());
    for l in &lins {
        match l {
            None => {
                w_tests.push(None);
                parts.push(None);
            }
            Some(l) => {
                let k = -l.m_inv * (l.a * dx + l.w);
                omega += (k.transpose() * l.mm * k)[0];
                let qkk = l.m_inv - l.m_inv * l.a * qxx * l.a.transpose() * l.m_inv;
                let wt = |j: usize| {
                    let d = qkk[(j, j)];
                    if d > 0.0 {
                        k[j] / d.sqrt()
                    } else {
                        0.0
                    }
                };
                w_tests.push(Some([wt(0), wt(1)]));
                let atm = l.a.transpose() * l.m_inv;
                parts.push(Some(Part {
                    n: atm * l.a,
                    u: atm * l.w,
                    c: (l.w.transpose() * l.m_inv * l.w)[0],
                }));
            }
        }
    }
    let used = active.iter().filter(|a| **a).count();
    let free = fixed.iter().filter(|f| !**f).count();
    let redundancy = 2 * used - free;
    Ok(Adjustment {
        x,
        qxx,
        omega,
        redundancy,
        sigma0: (omega / redundancy as f64).sqrt(),
        w: w_tests,
        rejected: Vec::new(),
        parts,
        iterations,
    })
}
