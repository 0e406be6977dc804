//! Geodetic quality of a cycle's adjustment (formats.md 1.1 "Residuals CSV" and "HTML report"):
//! the global test of σ0², Baarda's minimal detectable bias (internal reliability), its effect
//! on the tail and head (external reliability) and the standard ellipses of tail and head.
//!
//! Notation of the fusion (eqs. 18–19): observations `l` with weight `P = D⁻¹`, design matrix
//! `A`, `Dx = N⁻¹ = (AᵀPA)⁻¹` (a-priori), residual cofactor `Q_v = D − A Dx Aᵀ`.
//! - w-test of observation i: `wᵢ = eᵢᵀ P v / √(eᵢᵀ P Q_v P eᵢ)` (Baarda 1968, the normalisation
//!   the fusion uses; for an uncorrelated observation `vᵢ / (σᵢ √rᵢ)`).
//! - MDB: `∇ᵢ = δ0 / √(eᵢᵀ P Q_v P eᵢ)` with `δ0 = Φ⁻¹(1 − α/2) + Φ⁻¹(β)`, β = 0.80 — the bias the
//!   w-test at level α detects with probability β (Baarda 1968, eq. 3.5.21; Teunissen,
//!   *Testing theory* §4.2). For an uncorrelated observation `σᵢ δ0 / √rᵢ`.
//! - External reliability: the solution's shift caused by that bias alone,
//!   `Δx = Dx Aᵀ P eᵢ ∇ᵢ` (linearised); the 3-D lengths of its tail and head parts.
//! - Global test: `χ²_{α/2}(r)/r ≤ σ0² ≤ χ²_{1−α/2}(r)/r` (two-sided, the w-test's α).
//! - Standard ellipse of a 2×2 plan covariance `[[qxx, qxy], [qxy, qyy]]` (x north, y east):
//!   semi-axes `√λ₁,₂`, `λ₁,₂ = (qxx+qyy)/2 ± √(((qxx−qyy)/2)² + qxy²)`, azimuth of the major
//!   axis `½ atan2(2qxy, qxx − qyy)` from north towards east (Mikhail, *Observations and least
//!   squares*, §6.9).

#[allow(unused_imports)]
use crate::fm::Libm;
use crate::stats::{chi2_quantile, normal_quantile};
use nalgebra::{Matrix6, SMatrix};
use serde::Serialize;

/// The power β of the w-test against a bias of the size of the MDB.
pub const POWER: f64 = 0.80;

/// Redundancy numbers below this leave an observation unchecked: no MDB, no external
/// reliability (formats.md "Residuals CSV").
pub const MIN_REDUNDANCY: f64 = 1e-6;

/// Redundancy numbers below this earn a warning in the report (an almost unchecked observation).
pub const WARN_REDUNDANCY: f64 = 0.01;

/// `δ0 = Φ⁻¹(1 − α/2) + Φ⁻¹(β)` (4.1321 for α = 0.001, β = 0.80).
pub fn delta0(alpha: f64) -> f64 {
    normal_quantile(1.0 - alpha / 2.0) + normal_quantile(POWER)
}

/// The global test of a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GlobalTest {
    /// The redundancy `r` (degrees of freedom).
    pub redundancy: usize,
    pub sigma0_sq: f64,
    /// `χ²_{α/2}(r)/r` and `χ²_{1−α/2}(r)/r`.
    pub lower: f64,
    pub upper: f64,
    pub passed: bool,
}

/// `(χ²_{α/2}(r)/r, χ²_{1−α/2}(r)/r)`. Every cycle of a run asks for one of a few `(r, α)`
/// (its redundancy varies with the prisms seen), and the quantiles' iterations were a twentieth
/// of solving a cycle in the wasm: the last few pairs are remembered per thread. A remembered
/// value is the one the computation gives (the same function of the same inputs).
fn chi2_bounds(r: usize, alpha: f64) -> (f64, f64) {
    use std::cell::RefCell;
    const KEEP: usize = 16;
    /// `r`, the bits of `α`, and the bounds.
    type Known = (usize, u64, (f64, f64));
    thread_local! {
        static LAST: RefCell<Vec<Known>> = const { RefCell::new(Vec::new()) };
    }
    let key = (r, alpha.to_bits());
    let known = LAST.with(|l| l.borrow().iter().find(|e| (e.0, e.1) == key).map(|e| e.2));
    known.unwrap_or_else(|| {
        let k = r as f64;
        let b = (
            chi2_quantile(alpha / 2.0, k) / k,
            chi2_quantile(1.0 - alpha / 2.0, k) / k,
        );
        LAST.with(|l| {
            let mut l = l.borrow_mut();
            if l.len() == KEEP {
                l.remove(0);
            }
            l.push((key.0, key.1, b));
        });
        b
    })
}

/// The global test of `sigma0_sq` with `r` degrees of freedom at `alpha`; `None` for r = 0.
pub fn global_test(sigma0_sq: f64, r: usize, alpha: f64) -> Option<GlobalTest> {
    if r == 0 {
        return None;
    }
    let (lower, upper) = chi2_bounds(r, alpha);
    Some(GlobalTest {
        redundancy: r,
        sigma0_sq,
        lower,
        upper,
        passed: sigma0_sq >= lower && sigma0_sq <= upper,
    })
}

/// Internal and external reliability of one observation, for δ0 = 1 (multiply every field by
/// [`delta0`]); in the observation's own unit (m, rad, or sin for the roll pseudo-observation)
/// and metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObsReliability {
    /// `1 / √(eᵢᵀ P Q_v P eᵢ)`.
    pub mdb: f64,
    /// `|Δtail|`, `|Δhead|` for `Δx = Dx Aᵀ P eᵢ · mdb`, m.
    pub ext_tail_m: f64,
    pub ext_head_m: f64,
}

/// The reliability of a block of `D` observations (one prism's coordinates, or the two
/// inclinometer pseudo-observations) that is uncorrelated with the other blocks: its weight
/// `p = D_b⁻¹`, residual cofactor `qvv`, design rows `a` (D × 6) and the parameters' `dx`.
/// `tail` and `head` map a parameter change to the tail's and head's (3 × 6 Jacobians).
/// `None` where the redundancy number `(Q_v P)ᵢᵢ` is below [`MIN_REDUNDANCY`].
pub fn block<const D: usize>(
    p: &SMatrix<f64, D, D>,
    qvv: &SMatrix<f64, D, D>,
    a: &SMatrix<f64, D, 6>,
    dx: &Matrix6<f64>,
    tail: &SMatrix<f64, 3, 6>,
    head: &SMatrix<f64, 3, 6>,
) -> [Option<ObsReliability>; D] {
    let pqp = p * qvv * p;
    let r = qvv * p;
    let gain = dx * a.transpose() * p;
    std::array::from_fn(|i| {
        if !(r[(i, i)] >= MIN_REDUNDANCY && pqp[(i, i)] > 0.0) {
            return None;
        }
        let mdb = 1.0 / pqp[(i, i)].sqrt();
        let shift = gain.column(i) * mdb;
        Some(ObsReliability {
            mdb,
            ext_tail_m: (tail * shift).norm(),
            ext_head_m: (head * shift).norm(),
        })
    })
}

/// A standard (1σ) error ellipse in plan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ellipse {
    /// Semi-major and semi-minor axis, mm.
    pub a_mm: f64,
    pub b_mm: f64,
    /// Azimuth of the major axis, degrees from north (x) towards east (y), in [0, 180).
    pub azimuth_deg: f64,
}

/// The standard ellipse of the plan covariance `[[qxx, qxy], [qxy, qyy]]` (m², x north, y east).
pub fn ellipse(qxx: f64, qxy: f64, qyy: f64) -> Ellipse {
    let mean = (qxx + qyy) / 2.0;
    let rad = ((qxx - qyy) / 2.0).l_hypot(qxy);
    let l1 = mean + rad;
    let l2 = (mean - rad).max(0.0);
    let az = (0.5 * (2.0 * qxy).l_atan2(qxx - qyy)).to_degrees();
    Ellipse {
        a_mm: l1.max(0.0).sqrt() * 1e3,
        b_mm: l2.sqrt() * 1e3,
        azimuth_deg: az.rem_euclid(180.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remembered_global_test_bounds_are_the_computed_ones() {
        // more (r, α) pairs than are remembered, twice over, in an order that evicts them
        for round in 0..2 {
            for alpha in [0.001, 0.05] {
                for r in (1..=40).rev() {
                    let g = global_test(1.0, r, alpha).unwrap();
                    let k = r as f64;
                    let lo = chi2_quantile(alpha / 2.0, k) / k;
                    let hi = chi2_quantile(1.0 - alpha / 2.0, k) / k;
                    assert_eq!(
                        g.lower.to_bits(),
                        lo.to_bits(),
                        "r {r} α {alpha} round {round}"
                    );
                    assert_eq!(
                        g.upper.to_bits(),
                        hi.to_bits(),
                        "r {r} α {alpha} round {round}"
                    );
                }
            }
        }
        // k = 2: χ²_p(2) = −2 ln(1 − p)
        let g = global_test(1.0, 2, 0.05).unwrap();
        assert!((g.lower - -(1.0f64 - 0.025).ln()).abs() < 1e-12);
        assert!((g.upper - -(0.025f64).ln()).abs() < 1e-12);
        assert!(global_test(1.0, 0, 0.05).is_none());
    }

    #[test]
    fn delta0_for_the_default_alpha() {
        // Φ⁻¹(0.9995) = 3.290527, Φ⁻¹(0.80) = 0.841621 (normal tables).
        assert!((delta0(0.001) - 4.132148).abs() < 1e-6);
    }

    #[test]
    fn ellipse_recovers_a_rotated_diagonal_covariance() {
        // Q = R diag(a², b²) Rᵀ with the major axis at azimuth t (x north, y east).
        for (a, b, t) in [
            (3e-3, 1e-3, 30.0f64),
            (2e-3, 0.5e-3, 135.0),
            (1e-3, 1e-3 * 0.999, 0.0),
        ] {
            let (c, s) = (t.to_radians().cos(), t.to_radians().sin());
            let qxx = a * a * c * c + b * b * s * s;
            let qyy = a * a * s * s + b * b * c * c;
            let qxy = (a * a - b * b) * s * c;
            let e = ellipse(qxx, qxy, qyy);
            assert!((e.a_mm - a * 1e3).abs() < 1e-12 && (e.b_mm - b * 1e3).abs() < 1e-12);
            assert!((e.azimuth_deg - t).abs() < 1e-9, "{e:?}");
        }
    }
}
