//! The result of one cycle (formats.md "Results CSV", "Residuals CSV", the JSON export's
//! `cycles`): what `solve.rs` makes of the core's solution and every export reads.

use crate::design_axis::{deviation_sigma, DesignAxis};
use crate::reliability::{Ellipse, GlobalTest};
use serde::Serialize;

/// One residual row (formats.md "Residuals CSV"); `w`/`redundancy` are `None` for excluded prisms.
/// `mdb` (in `unit`), `ext_tail_mm`, `ext_head_mm`: formats.md 1.1, [`crate::reliability`];
/// `None` where the redundancy number is below 1e-6 and for excluded prisms.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Residual {
    pub observation: String,
    pub unit: &'static str,
    pub residual: f64,
    pub w: Option<f64>,
    pub redundancy: Option<f64>,
    pub flagged: bool,
    pub mdb: Option<f64>,
    pub ext_tail_mm: Option<f64>,
    pub ext_head_mm: Option<f64>,
}

/// The standard ellipses of tail and head in plan (formats.md 1.1 "HTML report").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ellipses {
    pub tail: Ellipse,
    pub head: Ellipse,
}

/// The robust estimate of the window's samples, for the JSON export.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustJson {
    pub estimate_deg: [f64; 2],
    pub sigma_d_deg: f64,
    #[serde(rename = "D0_deg2")]
    pub d0_deg2: [[f64; 2]; 2],
    #[serde(rename = "D0_rad2")]
    pub d0_rad2: [[f64; 2]; 2],
    pub iterations: usize,
    pub converged: bool,
    pub n_rejected: usize,
    pub n_downweighted: usize,
    /// The window's samples `[pitch, roll]` (degrees), only with `Pipeline::keep_samples`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples_deg: Option<Vec<[f64; 2]>>,
    /// The final robust weights of those samples, only with `Pipeline::keep_samples`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<f64>>,
}

/// A solved cycle's numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solved {
    pub status: &'static str,
    pub excluded: Vec<String>,
    pub tail_m: [f64; 3],
    pub head_m: [f64; 3],
    pub pitch_deg: f64,
    pub roll_deg: f64,
    pub yaw_deg: f64,
    /// A-priori σ of tail xyz and head xyz, mm.
    pub sd_mm: [f64; 6],
    /// Covariance of (tail xyz, head xyz), m².
    #[serde(rename = "D_tail_head_m2")]
    pub d_tail_head_m2: [[f64; 6]; 6],
    pub sigma0: f64,
    pub redundancy: usize,
    pub flagged: usize,
    pub critical_value: f64,
    /// The significance α of the w-tests and the global test (the project's `outliers.alpha`).
    pub alpha: f64,
    /// `δ0 = Φ⁻¹(1 − α/2) + Φ⁻¹(0.80)` of the MDBs.
    pub delta0: f64,
    /// The global test of σ0² (`None` for redundancy 0).
    pub global_test: Option<GlobalTest>,
    /// The standard ellipses of tail and head in plan, from `D_tail_head`.
    pub ellipses: Ellipses,
    /// Samples with weight 0 in the final robust estimate (`None`: no robust estimate).
    pub incl_rejected: Option<usize>,
    pub robust: Option<RobustJson>,
    /// Why the inclinometer was not used (prisms-only).
    pub inclinometer_unusable: Option<String>,
    /// [`Solved::inclinometer_unusable`] as a typed message (the report translates it).
    #[serde(skip)]
    pub inclinometer_unusable_message: Option<crate::messages::Message>,
    pub residuals: Vec<Residual>,
    /// The design-axis fields (`None` when the run has no design axis).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub design_axis: Option<AxisColumns>,
}

/// One point (tail or head) against the design axis; mm for deviations and their a-priori σ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisDeviation {
    pub chainage_m: f64,
    pub hdev_mm: f64,
    /// `None` where the chainage lies outside the profile (or the axis has none).
    pub vdev_mm: Option<f64>,
    pub sd_hdev_mm: f64,
    pub sd_vdev_mm: Option<f64>,
}

/// A solved cycle's design-axis fields (formats.md "Results CSV"). A point outside the axis (its
/// closest plan point is an end of the axis) is `None`; a vdev outside the profile is `None`.
/// `alarm` is taken over the deviations that exist: `None` when none of the four does
/// (formats.md 1.1 "Results CSV").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisColumns {
    pub tail: Option<AxisDeviation>,
    pub head: Option<AxisDeviation>,
    pub alarm: Option<bool>,
}

impl AxisColumns {
    /// Projects the solved tail and head onto `axis`; σ from the tail/head 3×3 blocks of
    /// `D_tail_head`; `alarm` when any deviation exceeds `tolerance_mm` in absolute value.
    pub fn compute(axis: &DesignAxis, tolerance_mm: f64, s: &Solved) -> AxisColumns {
        let d = &s.d_tail_head_m2;
        let point = |xyz: [f64; 3], o: usize| {
            let a = axis.project(xyz)?;
            let cov: [[f64; 3]; 3] = m2(|i, j| d[o + i][o + j]);
            Some(AxisDeviation {
                chainage_m: a.chainage,
                hdev_mm: a.hdev_m * 1e3,
                vdev_mm: a.vdev_m.map(|v| v * 1e3),
                sd_hdev_mm: deviation_sigma(&a.grad_hdev, &cov) * 1e3,
                sd_vdev_mm: a.grad_vdev.map(|g| deviation_sigma(&g, &cov) * 1e3),
            })
        };
        let (tail, head) = (point(s.tail_m, 0), point(s.head_m, 3));
        let present: Vec<f64> = [tail, head]
            .iter()
            .flatten()
            .flat_map(|p| [Some(p.hdev_mm), p.vdev_mm])
            .flatten()
            .collect();
        let alarm = (!present.is_empty()).then(|| present.iter().any(|d| d.abs() > tolerance_mm));
        AxisColumns { tail, head, alarm }
    }
}

/// A cycle's result: solved, or the error message (status `error: <message>`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleResult {
    pub cycle: String,
    pub time: String,
    /// The `status` column: `ok`, `prisms-only`, `prism-excluded` or `error: <message>`.
    pub status: String,
    pub prisms: usize,
    pub incl_samples: usize,
    /// The ring the cycle belongs to by the log's `ring` column (`docs/steering.md` "Rings");
    /// absent without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ring: Option<String>,
    #[serde(flatten)]
    pub outcome: Outcome,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Solved(Box<Solved>),
    Error(CycleError),
}

/// Why a cycle failed: the English text of the status (`error: <text>`) and the typed message
/// the report and the app translate. Serialised as the text (the JSON export's `"error"`).
#[derive(Debug, Clone, PartialEq)]
pub struct CycleError {
    pub text: String,
    pub message: crate::messages::Message,
}

impl CycleError {
    pub fn as_str(&self) -> &str {
        &self.text
    }
}

impl std::fmt::Display for CycleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

impl Serialize for CycleError {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.text)
    }
}

impl CycleResult {
    /// The `status` column.
    pub fn status(&self) -> String {
        self.status.clone()
    }
}

pub(crate) fn m2<const N: usize>(m: impl Fn(usize, usize) -> f64) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| m(i, j)))
}
