//! The drift check: the adjustment in windows of consecutive cycles, and a search for one step
//! (a knocked or remounted sensor) between windows (docs/calibration.md "Drift").
//!
//! Each window is adjusted on its own ([`super::adjust::adjust`], no exclusion: the cycles are
//! those the whole drive's adjustment kept). The step search splits the used cycles at every
//! window boundary and compares the parameters before and after: each side is the linearised
//! sub-adjustment at the whole drive's solution, `x_S = x̂ − N_S⁻¹ n_S` from the cycles' parts
//! ([`super::adjust::Part`]), and `T = dᵀ (σ0² (N_b⁻¹ + N_a⁻¹))⁻¹ d` with `d = x_a − x_b` over
//! the free parameters is χ²(u) without a step. The largest `T` is significant when it exceeds
//! the χ²(u) quantile at `1 − alpha / (boundaries)` (Bonferroni over the boundaries tried).

use super::adjust::{adjust, AdjustOptions, Adjustment, CycleObservation, Part};
use super::model::Installation;
use nalgebra::{Matrix3, RowVector3, Vector3};

/// One window's adjustment (`estimate` is `None` when it failed, e.g. too few cycles).
#[derive(Debug, Clone, PartialEq)]
pub struct Window {
    /// Indices (into the observations) of the window's first and last cycle.
    pub first: usize,
    pub last: usize,
    pub cycles: usize,
    /// Estimate (rad), a-posteriori σ (rad) and sigma0 of the window's adjustment.
    pub estimate: Option<(Installation, Vector3<f64>, f64)>,
}

/// The most significant split between windows.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Index of the last cycle before the split.
    pub after: usize,
    pub cycles_before: usize,
    pub cycles_after: usize,
    /// The jump `x_after − x_before` (rad) and its σ (rad).
    pub jump: Vector3<f64>,
    pub jump_sd: Vector3<f64>,
    pub t: f64,
    pub critical: f64,
    pub significant: bool,
}

/// The windows and the step of a drive.
#[derive(Debug, Clone, PartialEq)]
pub struct Drift {
    pub window_cycles: usize,
    pub windows: Vec<Window>,
    pub step: Option<Step>,
}

/// The upper tail `P(X > x)` of χ²(k) for k = 1, 2, 3 (closed forms: `erfc(√(x/2))`,
/// `e^(−x/2)`, `erfc(√(x/2)) + √(2x/π) e^(−x/2)`).
fn chi2_survival(x: f64, k: usize) -> f64 {
    let h = (x / 2.0).sqrt();
    match k {
        1 => libm::erfc(h),
        2 => libm::exp(-x / 2.0),
        _ => libm::erfc(h) + (2.0 * x / std::f64::consts::PI).sqrt() * libm::exp(-x / 2.0),
    }
}

/// The χ²(k) quantile at `p` (k = 1..3), by bisection on the upper tail `1 − p` (exact to
/// 1e-12 relative, also for `p` near 1).
pub fn chi2_quantile(p: f64, k: usize) -> f64 {
    let q = 1.0 - p;
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while chi2_survival(hi, k) > q && hi < 1e4 {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if chi2_survival(mid, k) > q {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-12 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

fn fixed_inverse(n: &Matrix3<f64>, fixed: &[bool; 3]) -> Option<Matrix3<f64>> {
    let mut m = *n;
    for (j, f) in fixed.iter().enumerate() {
        if *f {
            m.set_row(j, &RowVector3::zeros());
            m.set_column(j, &Vector3::zeros());
            m[(j, j)] = 1.0;
        }
    }
    let mut q = m.cholesky()?.inverse();
    for (j, f) in fixed.iter().enumerate() {
        if *f {
            q.set_row(j, &RowVector3::zeros());
            q.set_column(j, &Vector3::zeros());
        }
    }
    Some(q)
}

/// The drift check over the cycles `adj` used (in input order): windows of `window` eligible
/// cycles by their position among the eligible ones (`positions[i]` for observation `i`, so a
/// rejected cycle does not shift the windows; a last window of fewer than `window / 2` joins
/// the one before), the parameters `fixed` held at `adj.x`, significance `alpha` for the step.
pub fn drift(
    obs: &[CycleObservation],
    positions: &[usize],
    beta: f64,
    adj: &Adjustment,
    fixed: &[bool; 3],
    window: usize,
    alpha: f64,
) -> Drift {
    let window = window.max(2);
    let used: Vec<usize> = (0..obs.len()).filter(|&i| adj.w[i].is_some()).collect();
    // Groups of used observations by window number.
    let mut groups: Vec<(usize, Vec<usize>)> = Vec::new();
    for &i in &used {
        let k = positions.get(i).copied().unwrap_or(i) / window;
        match groups.last_mut() {
            Some((g, v)) if *g == k => v.push(i),
            _ => groups.push((k, vec![i])),
        }
    }
    if groups.len() >= 2 && groups[groups.len() - 1].1.len() < window / 2 {
        if let Some((_, last)) = groups.pop() {
            if let Some((_, v)) = groups.last_mut() {
                v.extend(last);
            }
        }
    }
    let bounds: Vec<(usize, usize)> = groups.iter().map(|(_, v)| (v[0], v[v.len() - 1])).collect();
    let counts: Vec<usize> = groups.iter().map(|(_, v)| v.len()).collect();
    let opts = AdjustOptions {
        fixed: *fixed,
        exclusion: None,
    };
    let windows: Vec<Window> = bounds
        .iter()
        .zip(&counts)
        .map(|(&(first, last), &n)| {
            let sub: Vec<CycleObservation> = (first..=last)
                .filter(|&i| adj.w[i].is_some())
                .map(|i| obs[i])
                .collect();
            let estimate = adjust(&sub, beta, &adj.x, &opts).ok().map(|a| {
                let sd = Vector3::from_fn(|j, _| a.sigma0 * a.qxx[(j, j)].max(0.0).sqrt());
                (a.x, sd, a.sigma0)
            });
            Window {
                first,
                last,
                cycles: n,
                estimate,
            }
        })
        .collect();
    let step = step_search(adj, &used, &counts, fixed, alpha);
    Drift {
        window_cycles: window,
        windows,
        step,
    }
}

fn step_search(
    adj: &Adjustment,
    used: &[usize],
    counts: &[usize],
    fixed: &[bool; 3],
    alpha: f64,
) -> Option<Step> {
    if counts.len() < 2 {
        return None;
    }
    let parts: Vec<Part> = used.iter().filter_map(|&i| adj.parts[i]).collect();
    let total = parts
        .iter()
        .fold((Matrix3::zeros(), Vector3::zeros()), |s, p| {
            (s.0 + p.n, s.1 + p.u)
        });
    let free = fixed.iter().filter(|f| !**f).count();
    if free == 0 {
        return None;
    }
    let s0sq = adj.sigma0 * adj.sigma0;
    let mut before = (Matrix3::zeros(), Vector3::zeros());
    let mut k = 0;
    let mut best: Option<Step> = None;
    for &c in &counts[..counts.len() - 1] {
        for p in &parts[k..k + c] {
            before.0 += p.n;
            before.1 += p.u;
        }
        k += c;
        let after = (total.0 - before.0, total.1 - before.1);
        let (Some(qb), Some(qa)) = (
            fixed_inverse(&before.0, fixed),
            fixed_inverse(&after.0, fixed),
        ) else {
            continue;
        };
        let xb = -(qb * before.1);
        let xa = -(qa * after.1);
        let d = xa - xb;
        let cov = (qb + qa) * s0sq;
        let Some(ci) = fixed_inverse(&cov, fixed) else {
            continue;
        };
        let t = (d.transpose() * ci * d)[0];
        if best.as_ref().is_none_or(|b| t > b.t) {
            best = Some(Step {
                after: used[k - 1],
                cycles_before: k,
                cycles_after: used.len() - k,
                jump: d,
                jump_sd: Vector3::from_fn(|j, _| cov[(j, j)].max(0.0).sqrt()),
                t,
                critical: 0.0,
                significant: false,
            });
        }
    }
    let tries = (counts.len() - 1) as f64;
    best.map(|mut b| {
        b.critical = chi2_quantile(1.0 - alpha / tries, free);
        b.significant = b.t > b.critical;
        b
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chi2_quantile_matches_tables() {
        // Tables: χ²(3) 7.8147 at 0.95, 16.2662 at 0.999; χ²(2) 5.9915 at 0.95; χ²(1) at 0.95
        // is 1.95996² = 3.8415.
        assert!((chi2_quantile(0.95, 3) - 7.8147).abs() < 1e-4);
        assert!((chi2_quantile(0.999, 3) - 16.2662).abs() < 1e-4);
        assert!((chi2_quantile(0.95, 2) - 5.9915).abs() < 1e-4);
        assert!((chi2_quantile(0.95, 1) - 3.8415).abs() < 1e-4);
    }
}
