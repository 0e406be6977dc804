//! Solving one observation cycle (formats.md "Solving a cycle"): robust estimate of the
//! inclinometer samples, fusion, outlier exclusion by the w-test, and the cycle's status.
//!
//! Beyond the paper: a cycle with ≥ 3 prisms and no usable inclinometer is solved from the
//! prisms alone (`prisms-only`); the prism holding the largest prism-coordinate |w| above the
//! critical value is excluded and the cycle solved again while enough prisms remain
//! (`prism-excluded`).

use crate::calibration::{ShieldFrame, Survey};
use crate::error::CoreError;
use crate::fusion::{self, Fusion, Prior, PrismObservation};
use crate::inclinometer::{a0, readings_to_tilt, Model, Mounting};
use crate::robust::{robust_estimate, RobustEstimate, RobustOptions};
use crate::stats::normal_quantile;
use nalgebra::{Matrix2, Vector3};

/// The calibration of a project: survey plus inclinometer calibration readings (degrees).
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    pub survey: Survey,
    pub omega_p_deg: f64,
    pub omega_s_deg: f64,
    pub theta_deg: f64,
}

/// Everything derived once from the calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    pub frame: ShieldFrame,
    pub mounting: Mounting,
    pub model: Model,
}

impl Setup {
    /// Shield frame (§1) and mounting (eq. 4) for the chosen model.
    pub fn new(cal: &Calibration, model: Model) -> Result<Self, CoreError> {
        let frame = ShieldFrame::from_survey(&cal.survey)?;
        let mounting = Mounting::new(
            cal.omega_p_deg.to_radians(),
            cal.omega_s_deg.to_radians(),
            cal.theta_deg.to_radians(),
            frame.beta,
            model,
        )?;
        Ok(Setup {
            frame,
            mounting,
            model,
        })
    }
}

/// Outlier handling (formats.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutlierOptions {
    /// Two-sided significance of the w-test, default 0.001.
    pub alpha: f64,
    /// Exclude the worst prism and solve again, default true.
    pub exclude: bool,
}

impl Default for OutlierOptions {
    fn default() -> Self {
        OutlierOptions {
            alpha: 0.001,
            exclude: true,
        }
    }
}

impl OutlierOptions {
    /// Critical value `c = Φ⁻¹(1 − alpha/2)` (3.2905 for 0.001).
    pub fn critical_value(&self) -> f64 {
        normal_quantile(1.0 - self.alpha / 2.0)
    }
}

/// Options of a cycle solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleOptions {
    pub robust: RobustOptions,
    /// Fewest samples for a usable inclinometer, default 5.
    pub min_samples: usize,
    pub outliers: OutlierOptions,
}

impl Default for CycleOptions {
    fn default() -> Self {
        CycleOptions {
            robust: RobustOptions::default(),
            min_samples: 5,
            outliers: OutlierOptions::default(),
        }
    }
}

/// The inclinometer part of a cycle.
#[derive(Debug, Clone, Copy)]
pub enum InclinometerInput<'a> {
    /// The raw samples of the cycle's window, `(omega_p, omega_s)` in degrees.
    Samples(&'a [[f64; 2]]),
    /// An already estimated reading with its covariance `D0` (rad²).
    Reading {
        omega_ps_deg: f64,
        omega_ss_deg: f64,
        d0_rad2: Matrix2<f64>,
    },
}

/// Status of a solved cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    PrismsOnly,
    PrismExcluded,
}

impl Status {
    /// The formats.md spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::PrismsOnly => "prisms-only",
            Status::PrismExcluded => "prism-excluded",
        }
    }
}

/// The inclinometer estimate that entered the fusion.
#[derive(Debug, Clone, PartialEq)]
pub struct InclinometerEstimate {
    /// The robust estimate, when it ran on samples.
    pub robust: Option<RobustEstimate>,
    /// `(omega_ps, omega_ss)`, radians.
    pub omega_rad: [f64; 2],
    /// `D0`, rad².
    pub d0_rad2: Matrix2<f64>,
    /// Eq. (14) Jacobian and `D1 = A0 D0 A0ᵀ`.
    pub a0: Matrix2<f64>,
    pub prior: Prior,
}

/// A solved cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleSolution {
    pub status: Status,
    /// The final fusion (prisms of `excluded` not in it).
    pub fusion: Fusion,
    /// Excluded prisms with their residual against the final solution (m), in exclusion order.
    pub excluded: Vec<(usize, Vector3<f64>)>,
    /// The inclinometer estimate, when usable (`None` for prisms-only).
    pub inclinometer: Option<InclinometerEstimate>,
    /// Why the inclinometer was not used (prisms-only cycles).
    pub inclinometer_unusable: Option<CoreError>,
    /// The w-test's critical value `c`.
    pub critical_value: f64,
    /// Observations of the final solution with |w| > c.
    pub flagged: usize,
}

/// The inclinometer prior from a reading and its covariance (eqs. 2, 14).
pub fn prior_from_reading(
    omega_ps: f64,
    omega_ss: f64,
    d0: Matrix2<f64>,
) -> Result<InclinometerEstimate, CoreError> {
    let (beta_ts, sin_alpha_ts) = readings_to_tilt(omega_ps, omega_ss)?;
    let a = a0(omega_ps, omega_ss);
    Ok(InclinometerEstimate {
        robust: None,
        omega_rad: [omega_ps, omega_ss],
        d0_rad2: d0,
        a0: a,
        prior: Prior {
            beta_ts,
            sin_alpha_ts,
            d1: a * d0 * a.transpose(),
        },
    })
}

/// Robust estimate of samples (degrees) turned into a prior; errors mean "not usable".
pub fn estimate_samples(
    samples: &[[f64; 2]],
    opts: &CycleOptions,
) -> Result<InclinometerEstimate, CoreError> {
    if samples.len() < opts.min_samples {
        return Err(CoreError::DegenerateSamples(format!(
            "{} sample(s), at least {} needed",
            samples.len(),
            opts.min_samples
        )));
    }
    let r = robust_estimate(samples, None, &opts.robust)?;
    let k = (std::f64::consts::PI / 180.0).powi(2);
    let mut e = prior_from_reading(
        r.estimate_deg[0].to_radians(),
        r.estimate_deg[1].to_radians(),
        r.d0_deg2 * k,
    )?;
    e.robust = Some(r);
    Ok(e)
}

/// The solution without one prism that fits best (smallest σ0²), for a cycle whose full
/// solution failed: `(position in prisms, solution)`, or `None` when no such solution exists.
fn best_without_one(
    setup: &Setup,
    prisms: &[PrismObservation],
    prior: Option<&Prior>,
) -> Option<(usize, Fusion)> {
    let mut rest = Vec::with_capacity(prisms.len().saturating_sub(1));
    let mut best: Option<(usize, Fusion)> = None;
    for k in 0..prisms.len() {
        rest.clear();
        rest.extend(
            prisms
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, p)| *p),
        );
        if let Ok(s) = fusion::solve(&setup.frame, &setup.mounting, &rest, prior) {
            if best.as_ref().is_none_or(|(_, b)| s.sigma0_sq < b.sigma0_sq) {
                best = Some((k, s));
            }
        }
    }
    best
}

/// Solves a cycle by the rules of formats.md "Solving a cycle".
pub fn solve_cycle(
    setup: &Setup,
    prisms: &[PrismObservation],
    inclinometer: InclinometerInput<'_>,
    opts: &CycleOptions,
) -> Result<CycleSolution, CoreError> {
    let estimate = match inclinometer {
        InclinometerInput::Samples(s) => estimate_samples(s, opts),
        InclinometerInput::Reading {
            omega_ps_deg,
            omega_ss_deg,
            d0_rad2,
        } => prior_from_reading(
            omega_ps_deg.to_radians(),
            omega_ss_deg.to_radians(),
            d0_rad2,
        ),
    };
    let (estimate, unusable) = match estimate {
        Ok(e) => (Some(e), None),
        Err(e @ (CoreError::DegenerateSamples(_) | CoreError::NonFinite(_))) => (None, Some(e)),
        Err(e) => return Err(e),
    };
    let prior = estimate.as_ref().map(|e| e.prior);
    let needed = if prior.is_some() { 2 } else { 3 };
    if prisms.len() < needed {
        return Err(match &unusable {
            Some(CoreError::DegenerateSamples(why)) => CoreError::NoUsableInclinometer {
                prisms: prisms.len(),
                why: why.clone(),
            },
            Some(why) => CoreError::NoUsableInclinometer {
                prisms: prisms.len(),
                why: why.to_string(),
            },
            None => CoreError::TooFewPrisms {
                found: prisms.len(),
                needed,
            },
        });
    }
    let c = opts.outliers.critical_value();
    let mut active: Vec<PrismObservation> = prisms.to_vec();
    let mut excluded_idx = Vec::new();
    let mut sol = match fusion::solve(&setup.frame, &setup.mounting, &active, prior.as_ref()) {
        Ok(s) => s,
        // A blunder so large that Gauss–Newton fails from its start values goes through the
        // exclusion too: the prism without which the others fit best is excluded.
        Err(e @ (CoreError::NotConverged(_) | CoreError::Singular))
            if opts.outliers.exclude && active.len() > needed =>
        {
            let (k, s) = best_without_one(setup, &active, prior.as_ref()).ok_or(e)?;
            excluded_idx.push(active.remove(k).index);
            s
        }
        Err(e) => return Err(e),
    };
    while opts.outliers.exclude && active.len() > needed {
        let worst = sol
            .prisms
            .iter()
            .enumerate()
            .map(|(k, p)| (k, p.w.amax()))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        match worst {
            Some((k, w)) if w > c => {
                excluded_idx.push(active.remove(k).index);
                sol = fusion::solve(&setup.frame, &setup.mounting, &active, prior.as_ref())?;
            }
            _ => break,
        }
    }
    let excluded = excluded_idx
        .iter()
        .map(|&i| {
            let obs = prisms
                .iter()
                .find(|o| o.index == i)
                .map(|o| o.xyz)
                .unwrap_or_default();
            (i, sol.predict(&setup.frame.prisms[i].xyz) - obs)
        })
        .collect::<Vec<_>>();
    let flagged = sol
        .prisms
        .iter()
        .map(|p| p.w.iter().filter(|w| w.abs() > c).count())
        .sum::<usize>()
        + sol
            .prior
            .map_or(0, |p| p.w.iter().filter(|w| w.abs() > c).count());
    let status = if !excluded.is_empty() {
        Status::PrismExcluded
    } else if prior.is_none() {
        Status::PrismsOnly
    } else {
        Status::Ok
    };
    Ok(CycleSolution {
        status,
        fusion: sol,
        excluded,
        inclinometer: estimate,
        inclinometer_unusable: unusable,
        critical_value: c,
        flagged,
    })
}
