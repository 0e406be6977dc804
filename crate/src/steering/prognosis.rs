//! The prognosis without trend (formats.md 1.1 "Steering CSV"): the shield keeps its course.
//! Tail and head are advanced along the shield axis u = (head − tail)/L, L = |head − tail|, by
//! `a` = `ahead_m`, and located on the design axis as in the results CSV.
//!
//! σ: head' = head + a·u has the Jacobian J_h = [−(a/L)P, I + (a/L)P] with respect to
//! (tail, head), P = I − uuᵀ (∂u/∂head = P/L); the tail' = tail + a·u analogously
//! J_t = [I − (a/L)P, (a/L)P]. The 3×3 covariance of each advanced point is J D Jᵀ from the
//! cycle's 6×6 tail/head covariance D, then σ(dev) = √(gᵀ C g) with the deviation's gradient at
//! the predicted point.

use super::{Located, SteeringAxis};
use nalgebra::{Matrix3, SMatrix, Vector3};

/// Tail and head advanced by `a` metres along the shield axis, with their covariances (m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Advanced {
    pub tail: [f64; 3],
    pub head: [f64; 3],
    pub cov_tail: [[f64; 3]; 3],
    pub cov_head: [[f64; 3]; 3],
}

/// Advances tail and head by `a` along u = (head − tail)/|head − tail| and propagates the 6×6
/// covariance `d` of (tail, head). `None` when tail and head coincide (no direction).
pub fn advance(tail: [f64; 3], head: [f64; 3], d: &[[f64; 6]; 6], a: f64) -> Option<Advanced> {
    let (t, h) = (Vector3::from(tail), Vector3::from(head));
    let axis = h - t;
    let l = axis.norm();
    if !(l > 0.0 && l.is_finite() && a.is_finite()) {
        return None;
    }
    let u = axis / l;
    let p = Matrix3::identity() - u * u.transpose();
    let f = a / l;
    let dm = SMatrix::<f64, 6, 6>::from_fn(|i, j| d[i][j]);
    let mut jh = SMatrix::<f64, 3, 6>::zeros();
    jh.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-f * p));
    jh.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(Matrix3::identity() + f * p));
    let mut jt = SMatrix::<f64, 3, 6>::zeros();
    jt.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() - f * p));
    jt.fixed_view_mut::<3, 3>(0, 3).copy_from(&(f * p));
    let cov = |j: &SMatrix<f64, 3, 6>| {
        let c = j * dm * j.transpose();
        let c = 0.5 * (c + c.transpose());
        [0, 1, 2].map(|r| [0, 1, 2].map(|s| c[(r, s)]))
    };
    Some(Advanced {
        tail: (t + a * u).into(),
        head: (h + a * u).into(),
        cov_tail: cov(&jt),
        cov_head: cov(&jh),
    })
}

/// One predicted point against the design axis; mm for deviations and σ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointPrognosis {
    pub chainage_m: f64,
    pub hdev_mm: f64,
    /// `None` where the axis has no profile at that chainage.
    pub vdev_mm: Option<f64>,
    pub sd_hdev_mm: f64,
    pub sd_vdev_mm: Option<f64>,
}

impl PointPrognosis {
    fn new(l: &Located, cov: &[[f64; 3]; 3]) -> Self {
        let (sh, sv) = l.sigmas(cov);
        PointPrognosis {
            chainage_m: l.chainage,
            hdev_mm: l.hdev_m * 1e3,
            vdev_mm: l.vdev_m.map(|v| v * 1e3),
            sd_hdev_mm: sh * 1e3,
            sd_vdev_mm: sv.map(|s| s * 1e3),
        }
    }
}

/// The prognosis `ahead_m` ahead: each point `None` when it is outside the axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prognosis {
    pub ahead_m: f64,
    pub tail: Option<PointPrognosis>,
    pub head: Option<PointPrognosis>,
}

/// The prognosis of a cycle's tail and head (m), covariance `d` (m², (tail, head) order, as the
/// cycle's `D_tail_head`), `ahead_m` ahead on `axis`.
pub fn prognosis(
    axis: &dyn SteeringAxis,
    tail: [f64; 3],
    head: [f64; 3],
    d: &[[f64; 6]; 6],
    ahead_m: f64,
) -> Prognosis {
    let Some(adv) = advance(tail, head, d, ahead_m) else {
        return Prognosis {
            ahead_m,
            tail: None,
            head: None,
        };
    };
    let at =
        |p: [f64; 3], cov: &[[f64; 3]; 3]| axis.locate(p).map(|l| PointPrognosis::new(&l, cov));
    Prognosis {
        ahead_m,
        tail: at(adv.tail, &adv.cov_tail),
        head: at(adv.head, &adv.cov_head),
    }
}
