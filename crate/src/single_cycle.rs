//! The single-cycle JSON interface (formats.md "Single cycle"): a fusion file of
//! `../shared/vectors/` in, a result object with the field names of the vectors' `expected`
//! object out. Shared by the wasm export `solveCycle` and the CLI's `shieldpose cycle`.

use crate::calibration::{NamedPoint, Survey};
use crate::cycle::{solve_cycle, Calibration, CycleSolution, InclinometerInput, Setup};
use crate::error::CoreError;
use crate::fusion::PrismObservation;
use crate::inclinometer::Model;
use crate::settings::{cycle_options, InclinometerSettings, OutlierSettings};
use nalgebra::{Matrix2, Matrix3, SMatrix, Vector3};
use serde::de::IgnoredAny;
use serde::{Deserialize, Serialize};

/// A prism `{name, xyz_m}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrismJson {
    pub name: String,
    pub xyz_m: [f64; 3],
}

/// The `calibration` object (also the project file's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationJson {
    pub tail_m: [f64; 3],
    pub head_m: [f64; 3],
    pub prisms: Vec<PrismJson>,
    pub omega_p_deg: f64,
    pub omega_s_deg: f64,
    pub theta_deg: f64,
}

impl CalibrationJson {
    /// The core's calibration.
    pub fn to_calibration(&self) -> Calibration {
        Calibration {
            survey: Survey {
                tail: Vector3::from(self.tail_m),
                head: Vector3::from(self.head_m),
                prisms: self
                    .prisms
                    .iter()
                    .map(|p| NamedPoint {
                        name: p.name.clone(),
                        xyz: Vector3::from(p.xyz_m),
                    })
                    .collect(),
            },
            omega_p_deg: self.omega_p_deg,
            omega_s_deg: self.omega_s_deg,
            theta_deg: self.theta_deg,
        }
    }
}

/// Input of one cycle.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CycleInputJson {
    #[serde(default = "default_model")]
    pub model: u8,
    pub calibration: CalibrationJson,
    pub construction: ConstructionJson,
    #[serde(default)]
    pub options: OptionsJson,
    #[serde(default, rename = "schema")]
    _schema: IgnoredAny,
    #[serde(default, rename = "kind")]
    _kind: IgnoredAny,
    #[serde(default, rename = "id")]
    _id: IgnoredAny,
    #[serde(default, rename = "note")]
    _note: IgnoredAny,
    #[serde(default, rename = "truth")]
    _truth: IgnoredAny,
    #[serde(default, rename = "expected")]
    _expected: IgnoredAny,
}

fn default_model() -> u8 {
    2
}

/// `construction`: observed prisms, inclinometer and the prism covariance.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstructionJson {
    pub prisms: Vec<PrismJson>,
    pub inclinometer: Option<InclinometerJson>,
    #[serde(rename = "D2")]
    pub d2: D2Json,
}

/// Either an estimated reading with `D0` or raw samples.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum InclinometerJson {
    Reading {
        omega_ps_deg: f64,
        omega_ss_deg: f64,
        #[serde(rename = "D0_rad2")]
        d0_rad2: [[f64; 2]; 2],
    },
    Samples {
        samples_deg: Vec<[f64; 2]>,
        #[serde(default, rename = "D0_source")]
        _d0_source: IgnoredAny,
    },
}

/// `D2`: its `matrix_m2` is authoritative; the other keys describe how it was made.
#[derive(Debug, Clone, Deserialize)]
pub struct D2Json {
    pub matrix_m2: Vec<Vec<f64>>,
}

/// `options`: the project file's `inclinometer` and `outliers` objects.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptionsJson {
    #[serde(default)]
    pub inclinometer: InclinometerSettings,
    #[serde(default)]
    pub outliers: OutlierSettings,
}

type M = Vec<Vec<f64>>;

fn mat<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> M {
    (0..R)
        .map(|i| (0..C).map(|j| m[(i, j)]).collect())
        .collect()
}

/// The result object.
#[derive(Debug, Clone, Serialize)]
pub struct CycleResultJson {
    pub status: String,
    pub excluded: Vec<String>,
    pub flagged: usize,
    pub critical_value: f64,
    pub model: u8,
    pub shield_frame: ShieldFrameJson,
    pub prism_shield_coords_m: Vec<PrismJson>,
    #[serde(rename = "Rc")]
    pub rc: M,
    pub theta_used_rad: f64,
    pub robust: Option<RobustJson>,
    pub omega_ps_rad: Option<f64>,
    pub omega_ss_rad: Option<f64>,
    #[serde(rename = "D0_rad2")]
    pub d0_rad2: Option<M>,
    pub prior: Option<PriorJson>,
    #[serde(rename = "A0")]
    pub a0: Option<M>,
    #[serde(rename = "D1")]
    pub d1: Option<M>,
    pub params: ParamsJson,
    pub param_order: [&'static str; 6],
    #[serde(rename = "Dx")]
    pub dx: M,
    #[serde(rename = "R_shield_to_project")]
    pub r_shield_to_project: M,
    pub tail_m: [f64; 3],
    pub head_m: [f64; 3],
    #[serde(rename = "D_tail_head_m2")]
    pub d_tail_head_m2: M,
    pub yaw_rad: f64,
    pub pitch_rad: f64,
    pub roll_rad: f64,
    pub roll_eq7_rad: f64,
    pub yaw_deg: f64,
    pub pitch_deg: f64,
    pub roll_deg: f64,
    pub observation_order: Vec<String>,
    pub residuals: ResidualsJson,
    pub omega: f64,
    pub redundancy: usize,
    pub sigma0_sq: f64,
    pub redundancy_numbers: Vec<f64>,
    pub w_test: Vec<f64>,
    /// formats.md 1.1 ([`crate::reliability`]), in `observation_order`: Baarda's MDB in the
    /// observation's own unit (rad, sin, m), and the tail's and head's shift it causes (m);
    /// `null` where the redundancy number is below 1e-6.
    pub delta0: f64,
    pub mdb: Vec<Option<f64>>,
    pub ext_tail_m: Vec<Option<f64>>,
    pub ext_head_m: Vec<Option<f64>>,
    /// The global test of `sigma0_sq` (`null` for redundancy 0).
    pub global_test: Option<crate::reliability::GlobalTest>,
    pub iterations: usize,
}

#[derive(Debug, Clone, Serialize)]
pub struct ShieldFrameJson {
    #[serde(rename = "E_columns_ex_ey_ez")]
    pub e: M,
    pub beta_rad: f64,
    pub gamma0_rad: f64,
    #[serde(rename = "L_m")]
    pub l_m: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct RobustJson {
    pub estimate_deg: [f64; 2],
    pub weights: Vec<f64>,
    pub sigma_d_deg: f64,
    pub v: Vec<f64>,
    #[serde(rename = "D0_deg2")]
    pub d0_deg2: M,
    pub iterations: usize,
    pub converged: bool,
    pub n_rejected: usize,
    pub n_downweighted: usize,
}

#[derive(Debug, Clone, Serialize)]
pub struct PriorJson {
    pub beta_ts_rad: f64,
    pub sin_alpha_ts: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct ParamsJson {
    pub beta_ts_rad: f64,
    pub sin_alpha_ts: f64,
    pub x0_m: f64,
    pub y0_m: f64,
    pub z0_m: f64,
    pub gamma_rad: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct ResidualsJson {
    pub prior: Option<[f64; 2]>,
    pub prisms_m: Vec<PrismResidualJson>,
}

#[derive(Debug, Clone, Serialize)]
pub struct PrismResidualJson {
    pub name: String,
    pub v_m: [f64; 3],
    /// True for an excluded prism (residual against the final solution, not in the statistics).
    pub excluded: bool,
}

/// Solves a single-cycle input.
pub fn solve(input: &CycleInputJson) -> Result<CycleResultJson, CoreError> {
    let model = input.model;
    let alpha = cycle_options(&input.options.inclinometer, &input.options.outliers)?
        .outliers
        .alpha;
    solve_with_setup(input).map(|(setup, sol)| to_json(&setup, &sol, model, alpha))
}

/// Solves a single-cycle input and returns the core's solution (no JSON shaping).
pub fn solve_core(input: &CycleInputJson) -> Result<CycleSolution, CoreError> {
    solve_with_setup(input).map(|(_, sol)| sol)
}

fn solve_with_setup(input: &CycleInputJson) -> Result<(Setup, CycleSolution), CoreError> {
    let model = Model::from_number(input.model).ok_or_else(|| {
        CoreError::InvalidInput(format!("model must be 1 or 2, not {}", input.model))
    })?;
    let setup = Setup::new(&input.calibration.to_calibration(), model)?;
    let opts = cycle_options(&input.options.inclinometer, &input.options.outliers)?;
    let c = &input.construction;
    let m = c.prisms.len();
    if c.d2.matrix_m2.len() != 3 * m || c.d2.matrix_m2.iter().any(|r| r.len() != 3 * m) {
        return Err(CoreError::InvalidInput(format!(
            "D2.matrix_m2 must be {0}×{0} for {m} prisms",
            3 * m
        )));
    }
    let mut obs = Vec::with_capacity(m);
    for (k, p) in c.prisms.iter().enumerate() {
        let index = setup
            .frame
            .prism_index(&p.name)
            .ok_or_else(|| CoreError::UnknownPrism(p.name.clone()))?;
        for (i, row) in c.d2.matrix_m2.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                if i / 3 != j / 3 && *v != 0.0 && (i / 3 == k || j / 3 == k) {
                    return Err(CoreError::InvalidInput(
                        "D2 must be block diagonal (prisms independent)".into(),
                    ));
                }
            }
        }
        let cov = Matrix3::from_fn(|i, j| c.d2.matrix_m2[3 * k + i][3 * k + j]);
        obs.push(PrismObservation {
            index,
            xyz: Vector3::from(p.xyz_m),
            cov,
        });
    }
    let incl = match &c.inclinometer {
        Some(InclinometerJson::Reading {
            omega_ps_deg,
            omega_ss_deg,
            d0_rad2,
        }) => InclinometerInput::Reading {
            omega_ps_deg: *omega_ps_deg,
            omega_ss_deg: *omega_ss_deg,
            d0_rad2: Matrix2::new(d0_rad2[0][0], d0_rad2[0][1], d0_rad2[1][0], d0_rad2[1][1]),
        },
        Some(InclinometerJson::Samples { samples_deg, .. }) => {
            InclinometerInput::Samples(samples_deg)
        }
        None => InclinometerInput::Samples(&[]),
    };
    let sol = solve_cycle(&setup, &obs, incl, &opts)?;
    Ok((setup, sol))
}

/// Parses and solves a JSON text (the CLI's path).
pub fn solve_str(text: &str) -> Result<String, CoreError> {
    let input: CycleInputJson =
        serde_json::from_str(text).map_err(|e| CoreError::InvalidInput(e.to_string()))?;
    let out = solve(&input)?;
    serde_json::to_string_pretty(&out).map_err(|e| CoreError::InvalidInput(e.to_string()))
}

fn to_json(setup: &Setup, sol: &CycleSolution, model: u8, alpha: f64) -> CycleResultJson {
    let f = &sol.fusion;
    let d0 = crate::reliability::delta0(alpha);
    let rel: Vec<_> = f
        .prior
        .iter()
        .flat_map(|p| p.reliability)
        .chain(f.prisms.iter().flat_map(|p| p.reliability))
        .collect();
    let scaled = |g: fn(&crate::reliability::ObsReliability) -> f64| -> Vec<Option<f64>> {
        rel.iter().map(|r| r.as_ref().map(|r| g(r) * d0)).collect()
    };
    let fr = &setup.frame;
    let name = |i: usize| fr.prisms[i].name.clone();
    let mut order = Vec::new();
    let (mut rn, mut w) = (Vec::new(), Vec::new());
    if let Some(p) = &f.prior {
        order.extend([
            "prior_beta_ts".to_string(),
            "prior_sin_alpha_ts".to_string(),
        ]);
        rn.extend(p.redundancy.iter());
        w.extend(p.w.iter());
    }
    for p in &f.prisms {
        for axis in ["x", "y", "z"] {
            order.push(format!("{}.{axis}", name(p.index)));
        }
        rn.extend(p.redundancy.iter());
        w.extend(p.w.iter());
    }
    let mut prisms_m: Vec<PrismResidualJson> = f
        .prisms
        .iter()
        .map(|p| PrismResidualJson {
            name: name(p.index),
            v_m: p.residual.into(),
            excluded: false,
        })
        .collect();
    prisms_m.extend(sol.excluded.iter().map(|(i, v)| PrismResidualJson {
        name: name(*i),
        v_m: (*v).into(),
        excluded: true,
    }));
    let incl = sol.inclinometer.as_ref();
    CycleResultJson {
        status: sol.status.as_str().to_string(),
        excluded: sol.excluded.iter().map(|(i, _)| name(*i)).collect(),
        flagged: sol.flagged,
        critical_value: sol.critical_value,
        model,
        shield_frame: ShieldFrameJson {
            e: mat(&fr.e),
            beta_rad: fr.beta,
            gamma0_rad: fr.gamma0,
            l_m: fr.length,
        },
        prism_shield_coords_m: fr
            .prisms
            .iter()
            .map(|p| PrismJson {
                name: p.name.clone(),
                xyz_m: p.xyz.into(),
            })
            .collect(),
        rc: mat(&setup.mounting.rc),
        theta_used_rad: setup.mounting.theta,
        robust: incl.and_then(|e| e.robust.as_ref()).map(|r| RobustJson {
            estimate_deg: r.estimate_deg,
            weights: r.weights.clone(),
            sigma_d_deg: r.sigma_d_deg,
            v: r.v.clone(),
            d0_deg2: mat(&r.d0_deg2),
            iterations: r.iterations,
            converged: r.converged,
            n_rejected: r.n_rejected,
            n_downweighted: r.n_downweighted,
        }),
        omega_ps_rad: incl.map(|e| e.omega_rad[0]),
        omega_ss_rad: incl.map(|e| e.omega_rad[1]),
        d0_rad2: incl.map(|e| mat(&e.d0_rad2)),
        prior: incl.map(|e| PriorJson {
            beta_ts_rad: e.prior.beta_ts,
            sin_alpha_ts: e.prior.sin_alpha_ts,
        }),
        a0: incl.map(|e| mat(&e.a0)),
        d1: incl.map(|e| mat(&e.prior.d1)),
        params: ParamsJson {
            beta_ts_rad: f.beta_ts,
            sin_alpha_ts: f.sin_alpha_ts,
            x0_m: f.tail.x,
            y0_m: f.tail.y,
            z0_m: f.tail.z,
            gamma_rad: f.gamma,
        },
        param_order: ["beta_ts", "sin_alpha_ts", "x0", "y0", "z0", "gamma"],
        dx: mat(&f.dx),
        r_shield_to_project: mat(&f.r),
        tail_m: f.tail.into(),
        head_m: f.head.into(),
        d_tail_head_m2: mat(&f.d_tail_head),
        yaw_rad: f.attitude.yaw,
        pitch_rad: f.attitude.pitch,
        roll_rad: f.attitude.roll,
        roll_eq7_rad: f.roll_eq7,
        yaw_deg: f.attitude.yaw.to_degrees(),
        pitch_deg: f.attitude.pitch.to_degrees(),
        roll_deg: f.attitude.roll.to_degrees(),
        observation_order: order,
        residuals: ResidualsJson {
            prior: f.prior.map(|p| [p.residual.x, p.residual.y]),
            prisms_m,
        },
        omega: f.omega,
        redundancy: f.redundancy,
        sigma0_sq: f.sigma0_sq,
        redundancy_numbers: rn,
        w_test: w,
        delta0: d0,
        mdb: scaled(|r| r.mdb),
        ext_tail_m: scaled(|r| r.ext_tail_m),
        ext_head_m: scaled(|r| r.ext_head_m),
        global_test: crate::reliability::global_test(f.sigma0_sq, f.redundancy, alpha),
        iterations: f.iterations,
    }
}
