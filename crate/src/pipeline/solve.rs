//! One cycle through the core: prism covariances from the project precision, the window's
//! samples, and the flat result that the exports need (the core's solution is then dropped).

use super::project::Project;
use super::segment::CycleDef;
use crate::cycle::{solve_cycle, CycleSolution, InclinometerInput};
use crate::design_axis::{deviation_sigma, DesignAxis};
use crate::error::CoreError;
use crate::fusion::PrismObservation;
use serde::Serialize;

/// One residual row (formats.md "Residuals CSV"); `w`/`redundancy` are `None` for excluded prisms.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Residual {
    pub observation: String,
    pub unit: &'static str,
    pub residual: f64,
    pub w: Option<f64>,
    pub redundancy: Option<f64>,
    pub flagged: bool,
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
    /// Samples with weight 0 in the final robust estimate (`None`: no robust estimate).
    pub incl_rejected: Option<usize>,
    pub robust: Option<RobustJson>,
    /// Why the inclinometer was not used (prisms-only).
    pub inclinometer_unusable: Option<String>,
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
    pub vdev_mm: f64,
    pub sd_hdev_mm: f64,
    pub sd_vdev_mm: f64,
}

/// A solved cycle's design-axis fields (formats.md "Results CSV"). A point outside the axis (its
/// closest plan point is an end of the axis) is `None`. `alarm` is taken over the deviations
/// that exist: `None` only when both points are outside.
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
                vdev_mm: a.vdev_m * 1e3,
                sd_hdev_mm: deviation_sigma(&a.grad_hdev, &cov) * 1e3,
                sd_vdev_mm: deviation_sigma(&a.grad_vdev, &cov) * 1e3,
            })
        };
        let (tail, head) = (point(s.tail_m, 0), point(s.head_m, 3));
        let alarm = (tail.is_some() || head.is_some()).then(|| {
            [tail, head]
                .iter()
                .flatten()
                .any(|p| p.hdev_mm.abs() > tolerance_mm || p.vdev_mm.abs() > tolerance_mm)
        });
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
    #[serde(flatten)]
    pub outcome: Outcome,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Solved(Box<Solved>),
    Error(String),
}

impl CycleResult {
    /// The `status` column.
    pub fn status(&self) -> String {
        self.status.clone()
    }
}

/// Solves a cycle with its window's samples (degrees).
pub fn solve(project: &Project, def: &CycleDef, samples: &[[f64; 2]]) -> CycleResult {
    solve_keeping(project, def, samples, false)
}

/// [`solve`]; `keep_samples`: the robust estimate also carries the samples and final weights.
pub fn solve_keeping(
    project: &Project,
    def: &CycleDef,
    samples: &[[f64; 2]],
    keep_samples: bool,
) -> CycleResult {
    let outcome = match solve_inner(project, def, samples, keep_samples) {
        Ok(s) => Outcome::Solved(Box::new(s)),
        Err(e) => Outcome::Error(e),
    };
    let status = match &outcome {
        Outcome::Solved(s) => s.status.to_string(),
        Outcome::Error(e) => format!("error: {e}"),
    };
    CycleResult {
        cycle: def.id.clone(),
        time: def.time.text.clone(),
        status,
        prisms: def.rows.len(),
        incl_samples: samples.len(),
        outcome,
    }
}

fn solve_inner(
    project: &Project,
    def: &CycleDef,
    samples: &[[f64; 2]],
    keep: bool,
) -> Result<Solved, String> {
    let mut obs = Vec::with_capacity(def.rows.len());
    for r in &def.rows {
        let station = r.station.as_ref().or(project.station.as_ref());
        let point = &project.setup.frame.prisms[r.prism].name;
        let cov = match &r.polar {
            Some(o) => project.precision.covariance_of(o),
            None => project.precision.covariance(&r.xyz, station),
        }
        .map_err(|e| format!("{point}: {e}"))?;
        obs.push(PrismObservation {
            index: r.prism,
            xyz: r.xyz,
            cov,
        });
    }
    let sol = solve_cycle(
        &project.setup,
        &obs,
        InclinometerInput::Samples(samples),
        &project.options,
    )
    .map_err(|e| match e {
        CoreError::InvalidInput(m) => m,
        e => e.to_string(),
    })?;
    Ok(flatten(project, &sol, keep.then_some(samples)))
}

fn m2<const N: usize>(m: impl Fn(usize, usize) -> f64) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| m(i, j)))
}

fn flatten(project: &Project, sol: &CycleSolution, keep: Option<&[[f64; 2]]>) -> Solved {
    let f = &sol.fusion;
    let prisms = &project.setup.frame.prisms;
    let c = sol.critical_value;
    let mut residuals = Vec::new();
    if let Some(p) = &f.prior {
        let cos_alpha = (1.0 - f.sin_alpha_ts * f.sin_alpha_ts).sqrt();
        let v = [
            p.residual[0].to_degrees(),
            (p.residual[1] / cos_alpha).to_degrees(),
        ];
        for (k, name) in ["incl.pitch", "incl.roll"].into_iter().enumerate() {
            residuals.push(Residual {
                observation: name.into(),
                unit: "deg",
                residual: v[k],
                w: Some(p.w[k]),
                redundancy: Some(p.redundancy[k]),
                flagged: p.w[k].abs() > c,
            });
        }
    }
    for p in &f.prisms {
        for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
            residuals.push(Residual {
                observation: format!("{}.{axis}", prisms[p.index].name),
                unit: "mm",
                residual: p.residual[k] * 1e3,
                w: Some(p.w[k]),
                redundancy: Some(p.redundancy[k]),
                flagged: p.w[k].abs() > c,
            });
        }
    }
    for (i, v) in &sol.excluded {
        for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
            residuals.push(Residual {
                observation: format!("{}.{axis}", prisms[*i].name),
                unit: "mm",
                residual: v[k] * 1e3,
                w: None,
                redundancy: None,
                flagged: true,
            });
        }
    }
    let robust = sol.inclinometer.as_ref().and_then(|e| {
        e.robust.as_ref().map(|r| RobustJson {
            estimate_deg: r.estimate_deg,
            sigma_d_deg: r.sigma_d_deg,
            d0_deg2: m2(|i, j| r.d0_deg2[(i, j)]),
            d0_rad2: m2(|i, j| e.d0_rad2[(i, j)]),
            iterations: r.iterations,
            converged: r.converged,
            n_rejected: r.n_rejected,
            n_downweighted: r.n_downweighted,
            samples_deg: keep.map(<[_]>::to_vec),
            weights: keep.map(|_| r.weights.clone()),
        })
    });
    let d = &f.d_tail_head;
    Solved {
        status: sol.status.as_str(),
        excluded: sol
            .excluded
            .iter()
            .map(|(i, _)| prisms[*i].name.clone())
            .collect(),
        tail_m: [f.tail.x, f.tail.y, f.tail.z],
        head_m: [f.head.x, f.head.y, f.head.z],
        pitch_deg: f.attitude.pitch.to_degrees(),
        roll_deg: f.attitude.roll.to_degrees(),
        yaw_deg: f.attitude.yaw_0_360_deg(),
        sd_mm: std::array::from_fn(|i| d[(i, i)].sqrt() * 1e3),
        d_tail_head_m2: m2(|i, j| d[(i, j)]),
        sigma0: f.sigma0_sq.sqrt(),
        redundancy: f.redundancy,
        flagged: sol.flagged,
        critical_value: c,
        incl_rejected: robust.as_ref().map(|r| r.n_rejected),
        robust,
        inclinometer_unusable: sol.inclinometer_unusable.as_ref().map(|e| e.to_string()),
        residuals,
        design_axis: None,
    }
}
