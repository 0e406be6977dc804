//! Fusion of prism coordinates and the inclinometer estimate by least-squares collocation
//! (paper §3, eqs. 12–19; model.md §4).
//!
//! Prism model (eq. 13): `Q_i = t + R p_i` with `R = Rz(gamma) Rz(theta) Ry(-beta_ts)
//! Rx(alpha_ts) Rc`. Unknowns in this order: `beta_ts`, `s = sin(alpha_ts)` (random, with prior
//! pseudo-observations from the inclinometer, eq. 16), `x0, y0, z0, gamma` (eq. 17). Solved by
//! Gauss–Newton on the normal equations of eq. (18); `Dx = N⁻¹` (eq. 19) is a-priori.
//!
//! All arithmetic runs in a local origin (the first observed prism), so project coordinates of
//! any size (5e5 / 3e6 m) lose no precision. Each iteration works on fixed-size matrices only.

use crate::calibration::ShieldFrame;
use crate::error::CoreError;
#[allow(unused_imports)]
use crate::fm::Libm;
use crate::inclinometer::{eq7, Mounting};
use crate::reliability::{block, ObsReliability};
use crate::rotation::{drx, dry, drz, rx, ry, rz, Attitude};
use nalgebra::{Matrix2, Matrix3, Matrix6, SMatrix, Vector2, Vector3, Vector6};

type Matrix3x6 = SMatrix<f64, 3, 6>;

/// One prism observed in a cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrismObservation {
    /// Index into `ShieldFrame::prisms`.
    pub index: usize,
    /// Observed project coordinates, metres.
    pub xyz: Vector3<f64>,
    /// Its 3×3 covariance block of D2, m² (prisms are independent).
    pub cov: Matrix3<f64>,
}

/// The inclinometer's pseudo-observations of `(beta_ts, sin alpha_ts)` with covariance
/// `D1 = A0 D0 A0ᵀ` (eq. 14).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prior {
    pub beta_ts: f64,
    pub sin_alpha_ts: f64,
    pub d1: Matrix2<f64>,
}

/// The six parameters `(beta_ts, sin alpha_ts, x0, y0, z0, gamma)` in the local origin.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Params(Vector6<f64>);

/// The rotation of eq. (13) and its partial derivatives at a parameter vector.
struct Rotation {
    r: Matrix3<f64>,
    d_beta: Matrix3<f64>,
    d_s: Matrix3<f64>,
    d_gamma: Matrix3<f64>,
}

impl Rotation {
    fn at(m: &Mounting, beta: f64, s: f64, gamma: f64) -> Result<Self, CoreError> {
        if !(s.abs() < 1.0) {
            return Err(CoreError::NotConverged(0));
        }
        let alpha = s.l_asin();
        let (zg, zt) = (rz(gamma), rz(m.theta));
        let (yb, xa) = (ry(-beta), rx(alpha));
        let tail = xa * m.rc;
        Ok(Rotation {
            r: zg * zt * yb * tail,
            d_beta: -(zg * zt * dry(-beta) * tail),
            d_s: zg * zt * yb * drx(alpha) * m.rc / alpha.l_cos(),
            d_gamma: drz(gamma) * zt * yb * tail,
        })
    }

    /// Jacobian of `t + R p` with respect to the six parameters.
    fn jacobian(&self, p: &Vector3<f64>) -> Matrix3x6 {
        let mut a = Matrix3x6::zeros();
        a.set_column(0, &(self.d_beta * p));
        a.set_column(1, &(self.d_s * p));
        a.fixed_view_mut::<3, 3>(0, 2)
            .copy_from(&Matrix3::identity());
        a.set_column(5, &(self.d_gamma * p));
        a
    }
}

/// A solved cycle: parameters, covariance, attitude, residuals and test statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct Fusion {
    /// `beta_ts` (rad).
    pub beta_ts: f64,
    /// `sin alpha_ts`.
    pub sin_alpha_ts: f64,
    /// Heading parameter `gamma` (rad, in `(-π, π]`).
    pub gamma: f64,
    /// `Dx = N⁻¹` (eq. 19), parameter order as above, a-priori (not scaled by sigma0²).
    pub dx: Matrix6<f64>,
    /// Shield -> project rotation.
    pub r: Matrix3<f64>,
    /// Tail `t` (= x0, y0, z0) and head `t + R (L,0,0)` in project coordinates.
    pub tail: Vector3<f64>,
    pub head: Vector3<f64>,
    /// Covariance of (tail xyz, head xyz), m².
    pub d_tail_head: Matrix6<f64>,
    /// Yaw / pitch / roll from `R` (model.md §2 decomposition).
    pub attitude: Attitude,
    /// The paper's eq. (7) roll, for comparison.
    pub roll_eq7: f64,
    /// The inclinometer part, when the pseudo-observations were used.
    pub prior: Option<PriorStats>,
    /// Per observed prism, in input order.
    pub prisms: Vec<PrismStats>,
    /// `Ω = V1ᵀ D1⁻¹ V1 + V2ᵀ D2⁻¹ V2`.
    pub omega: f64,
    /// Redundancy `r = 3m + 2 - 6` (or `3m - 6` from prisms alone).
    pub redundancy: usize,
    /// `sigma0² = Ω / r`.
    pub sigma0_sq: f64,
    pub iterations: usize,
    /// Local origin of the solve (first observed prism).
    origin: Vector3<f64>,
    length: f64,
}

/// Residuals `V = adjusted - observed`, redundancy numbers `diag(Qvv P)` and w-tests of the
/// two inclinometer pseudo-observations `(beta_ts, sin alpha_ts)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PriorStats {
    pub residual: Vector2<f64>,
    pub redundancy: Vector2<f64>,
    pub w: Vector2<f64>,
    /// MDB and external reliability per unit δ0 ([`crate::reliability::block`]).
    pub reliability: [Option<ObsReliability>; 2],
}

/// The same for one prism's three coordinates (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrismStats {
    pub index: usize,
    pub residual: Vector3<f64>,
    pub redundancy: Vector3<f64>,
    pub w: Vector3<f64>,
    /// MDB and external reliability per unit δ0 ([`crate::reliability::block`]).
    pub reliability: [Option<ObsReliability>; 3],
}

/// Gauss–Newton stops when every angle update is below this (rad) ...
const TOL_ANGLE: f64 = 1e-12;
/// ... and every coordinate update below this (m).
const TOL_COORD: f64 = 1e-10;
const MAX_ITER: usize = 50;

fn inverse_spd<const D: usize>(
    m: &SMatrix<f64, D, D>,
    what: &str,
) -> Result<SMatrix<f64, D, D>, CoreError>
where
    nalgebra::Const<D>: nalgebra::DimMin<nalgebra::Const<D>, Output = nalgebra::Const<D>>,
{
    m.cholesky()
        .map(|c| c.inverse())
        .ok_or_else(|| CoreError::NotPositiveDefinite(what.to_string()))
}

/// Solves one cycle. `prior = None` solves from the prisms alone (needs ≥ 3 non-collinear
/// prisms); with a prior ≥ 2 prisms suffice.
pub fn solve(
    frame: &ShieldFrame,
    mounting: &Mounting,
    prisms: &[PrismObservation],
    prior: Option<&Prior>,
) -> Result<Fusion, CoreError> {
    let needed = if prior.is_some() { 2 } else { 3 };
    if prisms.len() < needed {
        return Err(CoreError::TooFewPrisms {
            found: prisms.len(),
            needed,
        });
    }
    let shield = |o: &PrismObservation| -> Result<Vector3<f64>, CoreError> {
        frame.prisms.get(o.index).map(|p| p.xyz).ok_or_else(|| {
            CoreError::InvalidInput(format!("prism index {} not in the calibration", o.index))
        })
    };
    let name = |o: &PrismObservation| {
        frame
            .prisms
            .get(o.index)
            .map_or("?", |p| p.name.as_str())
            .to_string()
    };
    for (i, o) in prisms.iter().enumerate() {
        if !o.xyz.iter().all(|v| v.is_finite()) {
            return Err(CoreError::NonFinite(format!("prism {}", name(o))));
        }
        if o.cov.iter().any(|v| !v.is_finite()) {
            return Err(CoreError::NonFinite(format!(
                "covariance of prism {}",
                name(o)
            )));
        }
        for b in &prisms[..i] {
            if b.index == o.index {
                return Err(CoreError::DuplicatePrism(name(o)));
            }
            if (b.xyz - o.xyz).norm() < 1e-6 {
                return Err(CoreError::CoincidentPrisms(name(b), name(o)));
            }
        }
    }
    if let Some(p) = prior {
        if !(p.beta_ts.is_finite()
            && p.sin_alpha_ts.is_finite()
            && p.d1.iter().all(|v| v.is_finite()))
        {
            return Err(CoreError::NonFinite("inclinometer prior".into()));
        }
    }
    let shield_xyz: Vec<Vector3<f64>> = prisms.iter().map(shield).collect::<Result<_, _>>()?;
    if prior.is_none() && collinear(&shield_xyz) {
        let names: Vec<_> = prisms.iter().map(name).collect();
        return Err(CoreError::CollinearPrisms(format!(
            "{} (the roll is not determined without the inclinometer)",
            names.join(", ")
        )));
    }
    let mut weights = Vec::with_capacity(prisms.len());
    for o in prisms {
        let w = o.cov.cholesky().map(|c| c.inverse());
        weights.push(
            w.ok_or_else(|| CoreError::NotPositiveDefinite(format!("D2 of prism {}", name(o))))?,
        );
    }
    let p1 = prior.map(|p| inverse_spd(&p.d1, "D1")).transpose()?;

    let origin = prisms[0].xyz;
    let local: Vec<Vector3<f64>> = prisms.iter().map(|o| o.xyz - origin).collect();
    let mut x = start(mounting, &shield_xyz, &local, prior)?;

    let mut iterations = 0;
    loop {
        iterations += 1;
        // The roll leaving ±90° means the iteration diverged (a gross error in the prisms).
        let rot = Rotation::at(mounting, x.0[0], x.0[1], x.0[5])
            .map_err(|_| CoreError::NotConverged(iterations))?;
        let (mut n, mut u) = (Matrix6::<f64>::zeros(), Vector6::<f64>::zeros());
        for ((p, q), w) in shield_xyz.iter().zip(&local).zip(&weights) {
            let a = rot.jacobian(p);
            let l = q - (x.0.fixed_rows::<3>(2) + rot.r * p);
            let atp = a.transpose() * w;
            n += atp * a;
            u += atp * l;
        }
        if let (Some(pr), Some(p1)) = (prior, &p1) {
            let l = Vector2::new(pr.beta_ts - x.0[0], pr.sin_alpha_ts - x.0[1]);
            n.fixed_view_mut::<2, 2>(0, 0).add_assign(p1);
            u.fixed_rows_mut::<2>(0).add_assign(p1 * l);
        }
        let dx = n.cholesky().ok_or(CoreError::Singular)?.solve(&u);
        x.0 += dx;
        let small = dx[0].abs() < TOL_ANGLE
            && dx[1].abs() < TOL_ANGLE
            && dx[5].abs() < TOL_ANGLE
            && dx.fixed_rows::<3>(2).amax() < TOL_COORD;
        if small {
            break;
        }
        if iterations >= MAX_ITER || !dx.iter().all(|v| v.is_finite()) {
            return Err(CoreError::NotConverged(iterations));
        }
    }
    statistics(
        frame,
        mounting,
        prisms,
        prior,
        &weights,
        p1.as_ref(),
        &shield_xyz,
        &local,
        x,
        origin,
        iterations,
    )
}

use std::ops::AddAssign;

#[allow(clippy::too_many_arguments)]
fn statistics(
    frame: &ShieldFrame,
    mounting: &Mounting,
    prisms: &[PrismObservation],
    prior: Option<&Prior>,
    weights: &[Matrix3<f64>],
    p1: Option<&Matrix2<f64>>,
    shield_xyz: &[Vector3<f64>],
    local: &[Vector3<f64>],
    x: Params,
    origin: Vector3<f64>,
    iterations: usize,
) -> Result<Fusion, CoreError> {
    let rot = Rotation::at(mounting, x.0[0], x.0[1], x.0[5])?;
    let t = Vector3::new(x.0[2], x.0[3], x.0[4]);
    let mut n = Matrix6::<f64>::zeros();
    let jac: Vec<Matrix3x6> = shield_xyz.iter().map(|p| rot.jacobian(p)).collect();
    for (a, w) in jac.iter().zip(weights) {
        n += a.transpose() * w * a;
    }
    if let Some(p1) = p1 {
        n.fixed_view_mut::<2, 2>(0, 0).add_assign(p1);
    }
    let dx = n.cholesky().ok_or(CoreError::Singular)?.inverse();
    let head_shield = Vector3::new(frame.length, 0.0, 0.0);
    let head_jac = rot.jacobian(&head_shield);
    let mut tail_jac = Matrix3x6::zeros();
    tail_jac
        .fixed_view_mut::<3, 3>(0, 2)
        .copy_from(&Matrix3::identity());
    let mut omega = 0.0;
    let prior_stats = match (prior, p1) {
        (Some(pr), Some(p1)) => {
            let v = Vector2::new(x.0[0] - pr.beta_ts, x.0[1] - pr.sin_alpha_ts);
            omega += (v.transpose() * p1 * v)[0];
            let qvv = pr.d1 - dx.fixed_view::<2, 2>(0, 0);
            let mut a = SMatrix::<f64, 2, 6>::zeros();
            a.fixed_view_mut::<2, 2>(0, 0)
                .copy_from(&Matrix2::identity());
            Some(PriorStats {
                residual: v,
                redundancy: (qvv * p1).diagonal(),
                w: w_test(&(p1 * v), &(p1 * qvv * p1)),
                reliability: block(p1, &qvv, &a, &dx, &tail_jac, &head_jac),
            })
        }
        _ => None,
    };
    let mut stats = Vec::with_capacity(prisms.len());
    for (i, o) in prisms.iter().enumerate() {
        let v = t + rot.r * shield_xyz[i] - local[i];
        let w = &weights[i];
        omega += (v.transpose() * w * v)[0];
        let qvv = o.cov - jac[i] * dx * jac[i].transpose();
        stats.push(PrismStats {
            index: o.index,
            residual: v,
            redundancy: (qvv * w).diagonal(),
            w: w_test(&(w * v), &(w * qvv * w)),
            reliability: block(w, &qvv, &jac[i], &dx, &tail_jac, &head_jac),
        });
    }
    let redundancy = 3 * prisms.len() + if prior.is_some() { 2 } else { 0 } - 6;
    let mut jth = SMatrix::<f64, 6, 6>::zeros();
    jth.fixed_view_mut::<3, 6>(0, 0).copy_from(&tail_jac);
    jth.fixed_view_mut::<3, 6>(3, 0).copy_from(&head_jac);
    let alpha = x.0[1].l_asin();
    let gamma = normalize_angle(x.0[5]);
    Ok(Fusion {
        beta_ts: x.0[0],
        sin_alpha_ts: x.0[1],
        gamma,
        dx,
        r: rot.r,
        tail: origin + t,
        head: origin + (t + rot.r * head_shield),
        d_tail_head: jth * dx * jth.transpose(),
        attitude: Attitude::from_rotation(&rot.r),
        roll_eq7: eq7(&mounting.rv(x.0[0], alpha)).1,
        prior: prior_stats,
        prisms: stats,
        omega,
        redundancy,
        sigma0_sq: if redundancy > 0 {
            omega / redundancy as f64
        } else {
            f64::NAN
        },
        iterations,
        origin,
        length: frame.length,
    })
}

impl Fusion {
    /// Adjusted project coordinates of any calibrated prism under this solution (used for the
    /// residual of an excluded prism).
    pub fn predict(&self, shield_xyz: &Vector3<f64>) -> Vector3<f64> {
        let t = self.tail - self.origin;
        self.origin + (t + self.r * shield_xyz)
    }

    /// The shield length used.
    pub fn length(&self) -> f64 {
        self.length
    }
}

fn w_test<const D: usize>(pv: &SMatrix<f64, D, 1>, pqp: &SMatrix<f64, D, D>) -> SMatrix<f64, D, 1> {
    SMatrix::<f64, D, 1>::from_fn(|i, _| {
        let d = pqp[(i, i)];
        if d > 0.0 {
            pv[i] / d.sqrt()
        } else {
            0.0
        }
    })
}

fn normalize_angle(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let mut a = a % t;
    if a > std::f64::consts::PI {
        a -= t;
    } else if a <= -std::f64::consts::PI {
        a += t;
    }
    a
}

/// True when all points lie (within 1 mm² of triangle area) on one line.
fn collinear(p: &[Vector3<f64>]) -> bool {
    let mut best = 0.0f64;
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            for k in j + 1..p.len() {
                best = best.max((p[j] - p[i]).cross(&(p[k] - p[i])).norm());
            }
        }
    }
    best < 1e-6
}

/// Starting values: the prior tilt (or the calibration attitude from prisms alone), gamma from
/// a 2-D Procrustes fit of the horizontal prism components (any quadrant), t from the centroids.
fn start(
    m: &Mounting,
    shield_xyz: &[Vector3<f64>],
    local: &[Vector3<f64>],
    prior: Option<&Prior>,
) -> Result<Params, CoreError> {
    let (beta, s) = match prior {
        Some(p) => (p.beta_ts, p.sin_alpha_ts),
        None => (m.beta_t, m.alpha_t.l_sin()),
    };
    let tilt = Rotation::at(m, beta, s, 0.0)?.r;
    let k = shield_xyz.len() as f64;
    let q: Vec<Vector3<f64>> = shield_xyz.iter().map(|p| tilt * p).collect();
    let qc = q.iter().sum::<Vector3<f64>>() / k;
    let oc = local.iter().sum::<Vector3<f64>>() / k;
    let (mut sin, mut cos) = (0.0, 0.0);
    for (a, b) in q.iter().zip(local) {
        let (a, b) = (a - qc, b - oc);
        sin += a.x * b.y - a.y * b.x;
        cos += a.x * b.x + a.y * b.y;
    }
    if sin.l_hypot(cos) < 1e-12 {
        return Err(CoreError::CollinearPrisms(
            "the prisms are on one vertical line: no heading".into(),
        ));
    }
    let gamma = sin.l_atan2(cos);
    let t = oc - rz(gamma) * qc;
    Ok(Params(Vector6::new(beta, s, t.x, t.y, t.z, gamma)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calibration::{NamedPoint, Survey};
    use crate::inclinometer::Model;

    #[test]
    fn jacobian_matches_finite_differences() {
        let m = Mounting::new(0.01, -0.02, 0.003, 0.001, Model::Rigorous).unwrap();
        let p = Vector3::new(1.2, -0.8, 2.1);
        let x = [0.02, 0.03, 1.3];
        let f = |b: f64, s: f64, g: f64| Rotation::at(&m, b, s, g).unwrap().r * p;
        let a = Rotation::at(&m, x[0], x[1], x[2]).unwrap().jacobian(&p);
        let h = 1e-7;
        let cols = [
            (f(x[0] + h, x[1], x[2]) - f(x[0] - h, x[1], x[2])) / (2.0 * h),
            (f(x[0], x[1] + h, x[2]) - f(x[0], x[1] - h, x[2])) / (2.0 * h),
            (f(x[0], x[1], x[2] + h) - f(x[0], x[1], x[2] - h)) / (2.0 * h),
        ];
        assert!((a.column(0) - cols[0]).amax() < 1e-8);
        assert!((a.column(1) - cols[1]).amax() < 1e-8);
        assert!((a.column(5) - cols[2]).amax() < 1e-8);
        assert_eq!(a.fixed_view::<3, 3>(0, 2).into_owned(), Matrix3::identity());
    }

    fn frame3() -> ShieldFrame {
        ShieldFrame::from_survey(&Survey {
            tail: Vector3::new(0.0, 0.0, 0.0),
            head: Vector3::new(0.0, 7.0, 0.0),
            prisms: vec![
                NamedPoint {
                    name: "P1".into(),
                    xyz: Vector3::new(-1.0, 3.0, 2.5),
                },
                NamedPoint {
                    name: "P2".into(),
                    xyz: Vector3::new(0.0, 3.0, 2.5),
                },
                NamedPoint {
                    name: "P3".into(),
                    xyz: Vector3::new(1.0, 3.0, 2.5),
                },
            ],
        })
        .unwrap()
    }

    #[test]
    fn collinear_prisms_without_prior_are_an_error() {
        let f = frame3();
        let m = Mounting::new(0.0, 0.0, 0.0, f.beta, Model::Rigorous).unwrap();
        let obs: Vec<_> = f
            .prisms
            .iter()
            .enumerate()
            .map(|(i, p)| PrismObservation {
                index: i,
                xyz: p.xyz,
                cov: Matrix3::identity() * 1e-6,
            })
            .collect();
        assert!(matches!(
            solve(&f, &m, &obs, None),
            Err(CoreError::CollinearPrisms(_))
        ));
        assert!(matches!(
            solve(&f, &m, &obs[..1], None),
            Err(CoreError::TooFewPrisms {
                found: 1,
                needed: 3
            })
        ));
        let mut bad = obs.clone();
        bad[1].xyz = bad[0].xyz;
        let pr = Prior {
            beta_ts: 0.0,
            sin_alpha_ts: 0.0,
            d1: Matrix2::identity() * 1e-10,
        };
        assert!(matches!(
            solve(&f, &m, &bad, Some(&pr)),
            Err(CoreError::CoincidentPrisms(..))
        ));
        bad[1].xyz.x = f64::INFINITY;
        assert!(matches!(
            solve(&f, &m, &bad, Some(&pr)),
            Err(CoreError::NonFinite(_))
        ));
        let mut neg = obs.clone();
        neg[0].cov = -Matrix3::identity();
        assert!(matches!(
            solve(&f, &m, &neg, Some(&pr)),
            Err(CoreError::NotPositiveDefinite(_))
        ));
    }
}
