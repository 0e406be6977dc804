//! The drift check: the adjustment in windows of consecutive cycles, and a search for one step
//! (a knocked or remounted sensor) between windows (docs/calibration.md "Drift").
//!
//! Each window is adjusted on its own ([`super::adjust::adjust`], no exclusion: the cycles are
//! those the whole drive's adjustment kept). The step search splits the used cycles at every
//! window boundary and compares the parameters before and after: each side is the linearised
//! sub-adjustment at the whole drive's solution, `x_S = x̂ − N_S⁻¹ n_S` from the cycles' parts
//! ([`super::adjust::Part`]), and `T = dᵀ (σ0² (N_b⁻¹ + N_a⁻¹))⁻¹ d` with `d = x_a − x_b` over
//! the free parameters is χ²(u) without a step. The largest `T` is significant when it exceeds
//! the χ²(u) quantile at `1 − alpha / (boundaries)` (Bonferroni over the boundaries tried;
//! Wilson–Hilferty's approximation of the quantile).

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
        b.critical = crate::stats::chi2_quantile(1.0 - alpha / tries, free as f64);
        b.significant = b.t > b.critical;
        b
    })
}
