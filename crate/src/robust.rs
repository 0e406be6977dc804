//! Robust estimate of one cycle's inclinometer samples (paper §2, eqs. 8–11; model.md §3).
//!
//! The samples `x_i = (omega_psi, omega_ssi)` are a plane point cloud. The estimate is the
//! weighted mean (eq. 9) under the equivalent-weight function of eq. (10), iterated. Two
//! deviations from the paper, both optional (see `docs/validation.md`):
//! * `Start::Median` (default): the first pass starts from the coordinate-wise median with the
//!   scale `sigma_d = sqrt(s_p² + s_s²)`, `s = 1.4826 MAD` — the mean start of the paper breaks
//!   down between 20 % and 30 % contamination.
//! * `Covariance::MSandwich` (default): the Huber M-estimator sandwich `B⁻¹ M B⁻¹`; eq. (11)
//!   overstates the variance about 3.8×.

use crate::error::CoreError;
#[allow(unused_imports)]
use crate::fm::Libm;
use nalgebra::{Matrix2, Vector2};

/// Consistency factor of the MAD for a normal distribution, `1 / Φ⁻¹(3/4)`.
pub const MAD_SCALE: f64 = 1.482602218505602;

/// How the first pass is started.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Start {
    /// Coordinate-wise median and MAD scale (default).
    #[default]
    Median,
    /// The paper's prior-weighted mean.
    Mean,
}

/// Which covariance `D0` of the estimate is reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Covariance {
    /// Huber M-estimator sandwich (default; statistically calibrated).
    #[default]
    MSandwich,
    /// The paper's eq. (11), `sigma_d² (AᵀPA)⁻¹`.
    Paper,
}

/// Options of the robust estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustOptions {
    /// Full weight below `k0` (eq. 10), default 1.5.
    pub k0: f64,
    /// Zero weight from `k1` on (eq. 10), default 3.
    pub k1: f64,
    pub start: Start,
    pub covariance: Covariance,
    /// Stop when the estimate moves less than this, degrees.
    pub tol_deg: f64,
    /// Iteration limit.
    pub max_iter: usize,
}

impl Default for RobustOptions {
    fn default() -> Self {
        RobustOptions {
            k0: 1.5,
            k1: 3.0,
            start: Start::Median,
            covariance: Covariance::MSandwich,
            tol_deg: 1e-12,
            max_iter: 200,
        }
    }
}

/// The result of the robust estimate, in degrees.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustEstimate {
    /// `(omega_ps, omega_ss)`, degrees.
    pub estimate_deg: [f64; 2],
    /// Final equivalent weights `p_i` (those that gave the estimate).
    pub weights: Vec<f64>,
    /// `sigma_d` recomputed from the final weights and distances, degrees.
    pub sigma_d_deg: f64,
    /// Standardised distances `v_i = d_i / sigma_d` at the estimate.
    pub v: Vec<f64>,
    /// Covariance of the estimate by the chosen method, deg².
    pub d0_deg2: Matrix2<f64>,
    pub iterations: usize,
    pub converged: bool,
    /// Samples with weight 0.
    pub n_rejected: usize,
    /// Samples with `k0 <= v < k1`.
    pub n_downweighted: usize,
}

/// Equivalent-weight factor of eq. (10).
fn weight_factor(v: f64, k0: f64, k1: f64) -> f64 {
    if v < k0 {
        1.0
    } else if v < k1 {
        k0 / v
    } else {
        0.0
    }
}

fn weighted_mean(x: &[[f64; 2]], p: &[f64]) -> Option<Vector2<f64>> {
    let (mut s, mut sp) = (Vector2::zeros(), 0.0);
    for (xi, &pi) in x.iter().zip(p) {
        s += pi * Vector2::new(xi[0], xi[1]);
        sp += pi;
    }
    (sp > 0.0).then(|| s / sp)
}

/// Median by selection (linear time); the mean of the two middle values for even counts.
/// Reorders `v`.
fn median(v: &mut [f64]) -> f64 {
    let n = v.len();
    let (left, mid, _) = v.select_nth_unstable_by(n / 2, f64::total_cmp);
    let mid = *mid;
    if n % 2 == 1 {
        mid
    } else {
        let below = left.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        0.5 * (below + mid)
    }
}

fn dist2(x: &[f64; 2], est: &Vector2<f64>) -> f64 {
    let (a, b) = (x[0] - est.x, x[1] - est.y);
    a * a + b * b
}

fn dist(x: &[f64; 2], est: &Vector2<f64>) -> f64 {
    dist2(x, est).sqrt()
}

fn sigma_d(x: &[[f64; 2]], p: &[f64], est: &Vector2<f64>) -> f64 {
    let s: f64 = x.iter().zip(p).map(|(xi, &pi)| pi * dist2(xi, est)).sum();
    (s / (x.len() as f64 - 1.0)).sqrt()
}

/// Runs the loop of model.md §3 on `samples` (degrees) with optional prior weights.
pub fn robust_estimate(
    samples: &[[f64; 2]],
    prior: Option<&[f64]>,
    opts: &RobustOptions,
) -> Result<RobustEstimate, CoreError> {
    let n = samples.len();
    if n < 3 {
        return Err(CoreError::DegenerateSamples(format!(
            "{n} sample(s), at least 3 needed"
        )));
    }
    if samples.iter().flatten().any(|v| !v.is_finite()) {
        return Err(CoreError::NonFinite("inclinometer samples".into()));
    }
    let prior: Vec<f64> = match prior {
        Some(q) if q.len() != n => {
            return Err(CoreError::InvalidInput(format!(
                "{} prior weights for {n} samples",
                q.len()
            )))
        }
        Some(q) if q.iter().any(|w| !(w.is_finite() && *w >= 0.0)) => {
            return Err(CoreError::InvalidInput(
                "prior weights must be finite and >= 0".into(),
            ))
        }
        Some(q) => q.to_vec(),
        None => vec![1.0; n],
    };
    let all_equal = samples.iter().all(|x| x == &samples[0]);
    if all_equal {
        return Err(CoreError::DegenerateSamples("all samples are equal".into()));
    }
    let degenerate = || CoreError::DegenerateSamples("all weights are zero".into());
    let mut p = prior.clone();
    let mut est = weighted_mean(samples, &p).ok_or_else(degenerate)?;
    let mut first_scale = None;
    if opts.start == Start::Median {
        // one buffer for the four medians (each filled in sample order, as a fresh one)
        let mut buf = vec![0.0; n];
        let mut median_of = |f: &dyn Fn(&[f64; 2]) -> f64| {
            for (b, x) in buf.iter_mut().zip(samples) {
                *b = f(x);
            }
            median(&mut buf)
        };
        let mp = median_of(&|x| x[0]);
        let ms = median_of(&|x| x[1]);
        let sp = MAD_SCALE * median_of(&|x| (x[0] - mp).abs());
        let ss = MAD_SCALE * median_of(&|x| (x[1] - ms).abs());
        est = Vector2::new(mp, ms);
        // More than half of the samples on one value gives MAD = 0: fall back to the RMS scale
        // about the median (a quantised sensor at rest), which is > 0 as not all are equal.
        let s = sp.l_hypot(ss);
        first_scale = Some(if s > 0.0 {
            s
        } else {
            sigma_d(samples, &p, &est)
        });
    }
    let (mut iterations, mut converged) = (0, false);
    let mut d2 = vec![0.0; n];
    while iterations < opts.max_iter {
        iterations += 1;
        // The distances and, after the first pass, the weighted sum of their squares in one
        // loop: the terms in sample order from −0.0 (the identity of `+`, as `Sum` starts),
        // so the sum is the one of a separate pass bit for bit.
        let sd = match first_scale.take() {
            Some(s) => {
                for (di, xi) in d2.iter_mut().zip(samples) {
                    *di = dist2(xi, &est);
                }
                s
            }
            None => {
                let mut s = -0.0;
                for ((di, xi), w) in d2.iter_mut().zip(samples).zip(&p) {
                    *di = dist2(xi, &est);
                    s += w * *di;
                }
                (s / (n as f64 - 1.0)).sqrt()
            }
        };
        if !(sd > 0.0) {
            return Err(CoreError::DegenerateSamples(
                "zero spread of the weighted samples".into(),
            ));
        }
        // Eq. (10) on squared distances: the square root is only needed between k0 and k1.
        let (lo, hi) = ((opts.k0 * sd).powi(2), (opts.k1 * sd).powi(2));
        let (mut sum, mut sum_p) = (Vector2::zeros(), 0.0);
        for (((pi, qi), di), xi) in p.iter_mut().zip(&prior).zip(&d2).zip(samples) {
            *pi = if *di < lo {
                *qi
            } else if *di < hi {
                qi * weight_factor(di.sqrt() / sd, opts.k0, opts.k1)
            } else {
                0.0
            };
            sum += *pi * Vector2::new(xi[0], xi[1]);
            sum_p += *pi;
        }
        if !(sum_p > 0.0) {
            return Err(degenerate());
        }
        let new = sum / sum_p;
        let step = (new - est).amax();
        est = new;
        if step < opts.tol_deg {
            converged = true;
            break;
        }
    }
    let sd = sigma_d(samples, &p, &est);
    if !(sd > 0.0) {
        return Err(CoreError::DegenerateSamples(
            "zero spread of the weighted samples".into(),
        ));
    }
    let v: Vec<f64> = samples.iter().map(|x| dist(x, &est) / sd).collect();
    let cov = Covariances::compute(
        samples,
        &prior,
        &p,
        &v,
        &est,
        sd,
        opts,
        Some(opts.covariance),
    )?;
    let d0_deg2 = match opts.covariance {
        Covariance::MSandwich => cov.m_sandwich,
        Covariance::Paper => cov.paper,
    };
    // The chosen covariance must be positive definite, or the fusion cannot weight the estimate.
    if d0_deg2.cholesky().is_none() {
        return Err(CoreError::DegenerateSamples(
            "singular covariance of the estimate".into(),
        ));
    }
    Ok(RobustEstimate {
        estimate_deg: [est.x, est.y],
        n_rejected: p.iter().filter(|&&w| w == 0.0).count(),
        n_downweighted: v
            .iter()
            .filter(|&&vi| vi >= opts.k0 && vi < opts.k1)
            .count(),
        weights: p,
        sigma_d_deg: sd,
        v,
        d0_deg2,
        iterations,
        converged,
    })
}

/// The four covariance variants of `../shared/vectors/README.md`, deg².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Covariances {
    /// Eq. (11).
    pub paper: Matrix2<f64>,
    /// Weighted sample covariance of the mean.
    pub alt: Matrix2<f64>,
    /// Weighted-mean sandwich.
    pub sandwich: Matrix2<f64>,
    /// Huber M-estimator sandwich (the default).
    pub m_sandwich: Matrix2<f64>,
}

impl Covariances {
    /// `only`: compute just that variant (the others are NaN): the estimate reports one, and
    /// the sums of the others are a third of its work. Each variant's sums are the same
    /// operations in the same order either way, so its value does not depend on `only`.
    #[allow(clippy::too_many_arguments)]
    fn compute(
        x: &[[f64; 2]],
        prior: &[f64],
        p: &[f64],
        v: &[f64],
        est: &Vector2<f64>,
        sd: f64,
        opts: &RobustOptions,
        only: Option<Covariance>,
    ) -> Result<Self, CoreError> {
        let paper_on = only != Some(Covariance::MSandwich);
        let m_on = only != Some(Covariance::Paper);
        let rest_on = only.is_none();
        let n_eff = p.iter().filter(|&&w| w > 0.0).count() as f64;
        if n_eff < 2.0 {
            return Err(CoreError::DegenerateSamples(
                "fewer than 2 samples keep a weight".into(),
            ));
        }
        let (mut atpa, mut rr, mut rr2, mut b) = (
            Matrix2::zeros(),
            Matrix2::zeros(),
            Matrix2::zeros(),
            Matrix2::zeros(),
        );
        let mut sp = 0.0;
        for i in 0..x.len() {
            let r = Vector2::new(x[i][0] - est.x, x[i][1] - est.y);
            let d = r.norm();
            let rrt = r * r.transpose();
            if rest_on {
                sp += p[i];
                rr += p[i] * rrt;
            }
            if rest_on || m_on {
                rr2 += p[i] * p[i] * rrt;
            }
            if d > 0.0 {
                let u = r / d;
                if paper_on {
                    atpa += p[i] * u * u.transpose();
                }
                if m_on && v[i] >= opts.k0 && v[i] < opts.k1 {
                    b += p[i] * (Matrix2::identity() - u * u.transpose());
                }
            }
            if m_on && v[i] < opts.k0 {
                b += prior[i] * Matrix2::identity();
            }
        }
        let nan = Matrix2::from_element(f64::NAN);
        let paper = if paper_on {
            atpa.try_inverse().map_or(nan, |m| m * (sd * sd))
        } else {
            nan
        };
        let (alt, sandwich) = if rest_on {
            (
                rr / ((n_eff - 1.0) * sp),
                rr2 * (n_eff / (n_eff - 1.0)) / (sp * sp),
            )
        } else {
            (nan, nan)
        };
        let m_sandwich = if m_on {
            b.try_inverse()
                .map_or(nan, |binv| binv * (rr2 * (n_eff / (n_eff - 1.0))) * binv)
        } else {
            nan
        };
        Ok(Covariances {
            paper,
            alt,
            sandwich,
            m_sandwich,
        })
    }

    /// All four variants for the final state of an estimate (for comparisons and tests).
    pub fn of(
        samples: &[[f64; 2]],
        prior: Option<&[f64]>,
        r: &RobustEstimate,
        opts: &RobustOptions,
    ) -> Result<Self, CoreError> {
        let ones = vec![1.0; samples.len()];
        let est = Vector2::new(r.estimate_deg[0], r.estimate_deg[1]);
        Self::compute(
            samples,
            prior.unwrap_or(&ones),
            &r.weights,
            &r.v,
            &est,
            r.sigma_d_deg,
            opts,
            None,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_weighted_samples_equal_is_degenerate() {
        let mut s = vec![[0.5, 0.3]; 10];
        s.push([0.6, 0.3]);
        let r = robust_estimate(&s, None, &RobustOptions::default());
        assert!(matches!(r, Err(CoreError::DegenerateSamples(_))), "{r:?}");
    }

    #[test]
    fn too_few_and_equal_samples_are_errors() {
        let o = RobustOptions::default();
        assert!(matches!(
            robust_estimate(&[[0.1, 0.2], [0.1, 0.3]], None, &o),
            Err(CoreError::DegenerateSamples(_))
        ));
        assert!(matches!(
            robust_estimate(&[[0.1, 0.2]; 5], None, &o),
            Err(CoreError::DegenerateSamples(_))
        ));
        assert!(matches!(
            robust_estimate(&[[0.1, f64::NAN]; 5], None, &o),
            Err(CoreError::NonFinite(_))
        ));
        assert!(robust_estimate(&[[0.1, 0.2]; 5], Some(&[1.0]), &o).is_err());
    }

    #[test]
    fn the_reported_covariance_is_that_variant_of_all_four_bit_for_bit() {
        // a cloud with outliers in both weight zones (some down-weighted, some rejected)
        let mut s: Vec<[f64; 2]> = (0..97)
            .map(|i| {
                let t = i as f64;
                [0.5 + 1e-3 * (t * 0.7).sin(), -0.2 + 1e-3 * (t * 1.3).cos()]
            })
            .collect();
        s.extend([[0.5035, -0.2], [0.5, -0.1], [0.498, -0.2022]]);
        let prior: Vec<f64> = (0..s.len()).map(|i| 1.0 + (i % 3) as f64 * 0.5).collect();
        for cov in [Covariance::MSandwich, Covariance::Paper] {
            let o = RobustOptions {
                covariance: cov,
                ..RobustOptions::default()
            };
            let r = robust_estimate(&s, Some(&prior), &o).unwrap();
            assert!(r.n_rejected > 0 && r.n_downweighted > 0, "{r:?}");
            let all = Covariances::of(&s, Some(&prior), &r, &o).unwrap();
            let want = match cov {
                Covariance::MSandwich => all.m_sandwich,
                Covariance::Paper => all.paper,
            };
            let bits = |m: Matrix2<f64>| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(r.d0_deg2), bits(want), "{cov:?}");
            assert!(all
                .alt
                .iter()
                .chain(all.sandwich.iter())
                .all(|v| v.is_finite()));
        }
    }

    #[test]
    fn quantised_samples_with_zero_mad_still_solve() {
        let mut s = vec![[0.5, 0.3]; 10];
        s.extend([[0.501, 0.3]; 4]);
        s.extend([[0.5, 0.301]; 4]);
        let r = robust_estimate(&s, None, &RobustOptions::default()).unwrap();
        assert!((r.estimate_deg[0] - (0.5 * 14.0 + 0.501 * 4.0) / 18.0).abs() < 1e-12);
        assert!(r.d0_deg2.iter().all(|v| v.is_finite()));
    }
}
