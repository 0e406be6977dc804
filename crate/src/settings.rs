//! The option objects shared by the project file and the single-cycle JSON (formats.md
//! "Project file"): `inclinometer` and `outliers`. Every field is optional and takes the
//! formats.md default; unknown keys are an error.

use crate::cycle::{CycleOptions, OutlierOptions};
use crate::error::CoreError;
use crate::robust::{Covariance, RobustOptions, Start};
use serde::{Deserialize, Serialize};

/// `"inclinometer": {"k0", "k1", "start", "covariance", "min_samples"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InclinometerSettings {
    pub k0: f64,
    pub k1: f64,
    pub start: StartName,
    pub covariance: CovarianceName,
    pub min_samples: usize,
    /// Readings beyond ±`range_deg` are rejected (formats.md "Inclinometer log").
    #[serde(
        default = "default_range_deg",
        skip_serializing_if = "is_default_range"
    )]
    pub range_deg: f64,
}

/// `inclinometer.range_deg` when not given.
pub const DEFAULT_RANGE_DEG: f64 = 90.0;

fn default_range_deg() -> f64 {
    DEFAULT_RANGE_DEG
}

fn is_default_range(r: &f64) -> bool {
    *r == DEFAULT_RANGE_DEG
}

/// The defaults are the core's ([`CycleOptions::default`]), so they are written down once.
impl Default for InclinometerSettings {
    fn default() -> Self {
        let d = CycleOptions::default();
        InclinometerSettings {
            k0: d.robust.k0,
            k1: d.robust.k1,
            start: match d.robust.start {
                Start::Median => StartName::Median,
                Start::Mean => StartName::Mean,
            },
            covariance: match d.robust.covariance {
                Covariance::MSandwich => CovarianceName::MSandwich,
                Covariance::Paper => CovarianceName::Paper,
            },
            min_samples: d.min_samples,
            range_deg: DEFAULT_RANGE_DEG,
        }
    }
}

/// `"start"`: `"median"` (default) or `"mean"` (paper).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StartName {
    Median,
    Mean,
}

/// `"covariance"`: `"m-sandwich"` (default) or `"paper"` (eq. 11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CovarianceName {
    MSandwich,
    Paper,
}

/// `"outliers": {"alpha", "exclude"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutlierSettings {
    pub alpha: f64,
    pub exclude: bool,
}

impl Default for OutlierSettings {
    fn default() -> Self {
        let d = OutlierOptions::default();
        OutlierSettings {
            alpha: d.alpha,
            exclude: d.exclude,
        }
    }
}

impl InclinometerSettings {
    /// Checks ranges and converts to the core's options.
    pub fn to_options(&self) -> Result<RobustOptions, CoreError> {
        if !(self.k0.is_finite() && self.k0 > 0.0 && self.k1.is_finite() && self.k1 > self.k0) {
            return Err(CoreError::InvalidInput(format!(
                "inclinometer.k0 and k1 must satisfy 0 < k0 < k1 (got {} and {})",
                self.k0, self.k1
            )));
        }
        Ok(RobustOptions {
            k0: self.k0,
            k1: self.k1,
            start: match self.start {
                StartName::Median => Start::Median,
                StartName::Mean => Start::Mean,
            },
            covariance: match self.covariance {
                CovarianceName::MSandwich => Covariance::MSandwich,
                CovarianceName::Paper => Covariance::Paper,
            },
            ..RobustOptions::default()
        })
    }
}

/// Builds the cycle options from the two setting objects.
pub fn cycle_options(
    incl: &InclinometerSettings,
    out: &OutlierSettings,
) -> Result<CycleOptions, CoreError> {
    if !(out.alpha > 0.0 && out.alpha < 1.0) {
        return Err(CoreError::InvalidInput(format!(
            "outliers.alpha must be in (0, 1) (got {})",
            out.alpha
        )));
    }
    Ok(CycleOptions {
        robust: incl.to_options()?,
        min_samples: incl.min_samples,
        outliers: OutlierOptions {
            alpha: out.alpha,
            exclude: out.exclude,
        },
    })
}
