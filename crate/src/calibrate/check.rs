//! The whole calibration check of formats.md 1.1: the adjustment over the eligible cycles, the
//! test of each project value, the weakly determined parameters, the calibration `--write`
//! saves, the effect on tail and head, and the drift check — as one serialisable result.

use super::adjust::{adjust, AdjustOptions, Adjustment, CycleObservation};
use super::drift::{drift, Drift};
use super::model::Installation;
use super::{CalibrateError, CalibrationCycle};
use crate::cycle::{solve_cycle, Calibration, CycleOptions, InclinometerInput, Setup};
use crate::inclinometer::Model;
use crate::stats::normal_quantile;
use serde::Serialize;

/// The parameter names, in the order of the unknowns.
pub const NAMES: [&str; 3] = ["omega_p_deg", "omega_s_deg", "theta_deg"];

/// Options of the check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckOptions {
    /// Significance of the tests (the project's `outliers.alpha`).
    pub alpha: f64,
    /// Critical value of the w-test that excludes cycles (`None`: keep every cycle). The CLI
    /// uses the project's `outliers`: `Φ⁻¹(1 − alpha/2)` when `exclude`.
    pub exclusion: Option<f64>,
    /// A parameter whose sd exceeds this (degrees) is weak (formats.md: 0.05°).
    pub weak_sd_deg: f64,
    /// Cycles per window of the drift check.
    pub drift_window: usize,
    /// How the cycles were solved (for the effect on tail and head).
    pub cycle: CycleOptions,
    /// Compute `effect_mm` (two more solves per cycle; `false` gives zeros — for Monte-Carlo
    /// runs that only need the tests).
    pub effect: bool,
}

/// Default cycles per drift window.
pub const DEFAULT_DRIFT_WINDOW: usize = 100;
/// formats.md: a parameter with sd above 0.05° is weakly determined.
pub const WEAK_SD_DEG: f64 = 0.05;

impl CheckOptions {
    /// The formats.md rules from a project's cycle options.
    pub fn from_cycle_options(cycle: &CycleOptions) -> CheckOptions {
        CheckOptions {
            alpha: cycle.outliers.alpha,
            exclusion: cycle
                .outliers
                .exclude
                .then(|| cycle.outliers.critical_value()),
            weak_sd_deg: WEAK_SD_DEG,
            drift_window: DEFAULT_DRIFT_WINDOW,
            cycle: *cycle,
            effect: true,
        }
    }
}

/// One parameter: formats.md's keys.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ParameterCheck {
    pub project: f64,
    pub estimate: f64,
    pub sd: f64,
    pub w: f64,
    pub consistent: bool,
    pub weak: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Parameters {
    pub omega_p_deg: ParameterCheck,
    pub omega_s_deg: ParameterCheck,
    pub theta_deg: ParameterCheck,
}

impl Parameters {
    pub fn all(&self) -> [&ParameterCheck; 3] {
        [&self.omega_p_deg, &self.omega_s_deg, &self.theta_deg]
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EffectMm {
    pub tail: f64,
    pub head: f64,
}

/// An estimate with its a-posteriori σ, degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EstimateSd {
    pub estimate: f64,
    pub sd: f64,
}

/// Three parameters' estimates (window) or jumps (step).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ParameterSet {
    pub omega_p_deg: EstimateSd,
    pub omega_s_deg: EstimateSd,
    pub theta_deg: EstimateSd,
}

impl ParameterSet {
    fn new(x: &Installation, sd: &nalgebra::Vector3<f64>) -> ParameterSet {
        let e = |j: usize| EstimateSd {
            estimate: x[j].to_degrees(),
            sd: sd[j].to_degrees(),
        };
        ParameterSet {
            omega_p_deg: e(0),
            omega_s_deg: e(1),
            theta_deg: e(2),
        }
    }
    pub fn all(&self) -> [&EstimateSd; 3] {
        [&self.omega_p_deg, &self.omega_s_deg, &self.theta_deg]
    }
}

/// The calibration `--write` saves: weak parameters keep the project's value (`fixed`), the
/// others are estimated with them fixed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Written {
    pub omega_p_deg: f64,
    pub omega_s_deg: f64,
    pub theta_deg: f64,
    pub fixed: Vec<&'static str>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindowJson {
    pub first_cycle: String,
    pub last_cycle: String,
    /// The reference times of those cycles (as in the results CSV), and as seconds (since the
    /// epoch for ISO times; `None` when the text is no time).
    pub first_time: String,
    pub last_time: String,
    pub first_t_s: Option<f64>,
    pub last_t_s: Option<f64>,
    pub cycles: usize,
    /// `None` when the window's adjustment failed.
    pub sigma0: Option<f64>,
    pub parameters: Option<ParameterSet>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepJson {
    /// The last cycle before the split.
    pub after_cycle: String,
    /// Its reference time (as in the results CSV), and as seconds (as the windows').
    pub after_time: String,
    pub after_t_s: Option<f64>,
    pub cycles_before: usize,
    pub cycles_after: usize,
    /// `x_after − x_before` and its σ.
    pub jump: ParameterSet,
    pub t: f64,
    pub critical: f64,
    pub significant: bool,
}

/// The drift check as data (docs/calibration.md "Drift").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriftJson {
    pub window_cycles: usize,
    /// Parameters held at the `written` value in the windows and the step search (the weak ones).
    pub fixed: Vec<&'static str>,
    pub windows: Vec<WindowJson>,
    pub step: Option<StepJson>,
}

/// Pitch and roll ranges (max − min) over the cycles used, degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AttitudeRange {
    pub pitch: f64,
    pub roll: f64,
}

/// The check's result; its JSON is formats.md's (more keys follow the formats.md ones).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CalibrationCheck {
    pub cycles_used: usize,
    pub cycles_rejected: usize,
    pub sigma0: f64,
    pub alpha: f64,
    pub parameters: Parameters,
    pub correlation: [[f64; 3]; 3],
    pub consistent: bool,
    pub effect_mm: EffectMm,
    pub warnings: Vec<String>,
    pub cycles_eligible: usize,
    pub redundancy: usize,
    pub critical_value: f64,
    /// The limit of `weak` (formats.md: 0.05°).
    pub weak_sd_deg: f64,
    pub rejected_cycles: Vec<String>,
    pub attitude_range_deg: AttitudeRange,
    pub written: Written,
    pub drift: DriftJson,
}

fn sd_of(a: &Adjustment) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::from_fn(|j, _| a.sigma0 * a.qxx[(j, j)].max(0.0).sqrt())
}

/// Runs the check over the eligible cycles (in cycle order) of a project with calibration
/// `cal` and its `setup`.
pub fn check(
    cal: &Calibration,
    setup: &Setup,
    cycles: &[CalibrationCycle],
    opts: &CheckOptions,
) -> Result<CalibrationCheck, CalibrateError> {
    if setup.model != Model::Rigorous {
        return Err(CalibrateError::Model1);
    }
    let beta = setup.frame.beta;
    let project = Installation::new(
        cal.omega_p_deg.to_radians(),
        cal.omega_s_deg.to_radians(),
        cal.theta_deg.to_radians(),
    );
    let obs: Vec<CycleObservation> = cycles.iter().map(|c| c.observation).collect();
    let adj = adjust(
        &obs,
        beta,
        &project,
        &AdjustOptions {
            fixed: [false; 3],
            exclusion: opts.exclusion,
        },
    )?;
    let sd = sd_of(&adj);
    let c = normal_quantile(1.0 - opts.alpha / 2.0);
    let param = |j: usize| {
        let (p, e, s) = (
            project[j].to_degrees(),
            adj.x[j].to_degrees(),
            sd[j].to_degrees(),
        );
        let w = (e - p) / s;
        ParameterCheck {
            project: p,
            estimate: e,
            sd: s,
            w,
            consistent: w.abs() <= c,
            weak: !(s <= opts.weak_sd_deg),
        }
    };
    let parameters = Parameters {
        omega_p_deg: param(0),
        omega_s_deg: param(1),
        theta_deg: param(2),
    };
    let q = &adj.qxx;
    let correlation = std::array::from_fn(|i| {
        std::array::from_fn(|j| q[(i, j)] / (q[(i, i)] * q[(j, j)]).sqrt())
    });
    let used: Vec<usize> = (0..obs.len()).filter(|&i| adj.w[i].is_some()).collect();
    let sub: Vec<CycleObservation> = used.iter().map(|&i| obs[i]).collect();
    let range = |k: usize| {
        let v = sub.iter().map(|o| o.attitude[k].to_degrees());
        let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        hi - lo
    };
    let attitude_range_deg = AttitudeRange {
        pitch: range(0),
        roll: range(1),
    };

    // The calibration to write: weak parameters at the project's value, the others again.
    let weak: [bool; 3] = std::array::from_fn(|j| parameters.all()[j].weak);
    let wadj = if weak.iter().any(|w| *w) {
        let fixed_opts = AdjustOptions {
            fixed: weak,
            exclusion: None,
        };
        let mut start = adj.x;
        for j in 0..3 {
            if weak[j] {
                start[j] = project[j];
            }
        }
        adjust(&sub, beta, &start, &fixed_opts)?
    } else {
        adjust(
            &sub,
            beta,
            &adj.x,
            &AdjustOptions {
                fixed: [false; 3],
                exclusion: None,
            },
        )?
    };
    let fixed_names: Vec<&'static str> = (0..3).filter(|&j| weak[j]).map(|j| NAMES[j]).collect();
    let written = Written {
        omega_p_deg: wadj.x[0].to_degrees(),
        omega_s_deg: wadj.x[1].to_degrees(),
        theta_deg: wadj.x[2].to_degrees(),
        fixed: fixed_names.clone(),
    };
    let mut warnings = Vec::new();
    for (j, p) in parameters.all().iter().enumerate() {
        if p.weak {
            warnings.push(format!(
                "{} is weakly determined (sd {:.3}° > {}°): pitch varies by {:.2}° and roll by {:.2}° over the drive; --write keeps the project's value {} and estimates the other parameters with it fixed",
                NAMES[j], p.sd, opts.weak_sd_deg, attitude_range_deg.pitch, attitude_range_deg.roll, (p.project * 1e9).round() / 1e9
            ));
        }
    }

    let effect_mm = if opts.effect {
        effect(cal, setup, &adj.x, cycles, &used, &opts.cycle)?
    } else {
        EffectMm {
            tail: 0.0,
            head: 0.0,
        }
    };
    let d: Drift = drift(
        &sub,
        &used,
        beta,
        &wadj,
        &weak,
        opts.drift_window,
        opts.alpha,
    );
    let id = |k: usize| cycles[used[k]].id.clone();
    let time = |k: usize| cycles[used[k]].time.clone();
    let t_s = |k: usize| {
        crate::pipeline::parse_time_ns(cycles[used[k]].time.trim(), false)
            .map(|(ns, _)| ns as f64 / 1e9)
    };
    let drift_json = DriftJson {
        window_cycles: d.window_cycles,
        fixed: fixed_names,
        windows: d
            .windows
            .iter()
            .map(|w| WindowJson {
                first_cycle: id(w.first),
                last_cycle: id(w.last),
                first_time: time(w.first),
                last_time: time(w.last),
                first_t_s: t_s(w.first),
                last_t_s: t_s(w.last),
                cycles: w.cycles,
                sigma0: w.estimate.map(|e| e.2),
                parameters: w.estimate.map(|(x, sd, _)| ParameterSet::new(&x, &sd)),
            })
            .collect(),
        step: d.step.map(|s| StepJson {
            after_cycle: id(s.after),
            after_time: time(s.after),
            after_t_s: t_s(s.after),
            cycles_before: s.cycles_before,
            cycles_after: s.cycles_after,
            jump: ParameterSet::new(&s.jump, &s.jump_sd),
            t: s.t,
            critical: s.critical,
            significant: s.significant,
        }),
    };
    if let Some(s) = drift_json.step.as_ref().filter(|s| s.significant) {
        warnings.push(format!(
            "the installation changed after cycle {} (drift check: T = {:.1} > {:.1})",
            s.after_cycle, s.t, s.critical
        ));
    }
    Ok(CalibrationCheck {
        cycles_used: used.len(),
        cycles_rejected: adj.rejected.len(),
        sigma0: adj.sigma0,
        alpha: opts.alpha,
        consistent: parameters.all().iter().all(|p| p.consistent),
        parameters,
        correlation,
        effect_mm,
        warnings,
        cycles_eligible: cycles.len(),
        redundancy: adj.redundancy,
        critical_value: c,
        weak_sd_deg: opts.weak_sd_deg,
        rejected_cycles: adj.rejected.iter().map(|&i| cycles[i].id.clone()).collect(),
        attitude_range_deg,
        written,
        drift: drift_json,
    })
}

/// The largest 3-D change of tail and of head (mm) over the cycles used between the project's
/// calibration and the estimate (each cycle solved as the pipeline solves it, with its
/// inclinometer estimate).
fn effect(
    cal: &Calibration,
    setup: &Setup,
    x: &Installation,
    cycles: &[CalibrationCycle],
    used: &[usize],
    opts: &crate::cycle::CycleOptions,
) -> Result<EffectMm, CalibrateError> {
    let est = Calibration {
        omega_p_deg: x[0].to_degrees(),
        omega_s_deg: x[1].to_degrees(),
        theta_deg: x[2].to_degrees(),
        ..cal.clone()
    };
    let est_setup = Setup::new(&est, Model::Rigorous)?;
    let (mut tail, mut head) = (0.0f64, 0.0f64);
    for &i in used {
        let c = &cycles[i];
        let input = InclinometerInput::Reading {
            omega_ps_deg: c.observation.omega[0].to_degrees(),
            omega_ss_deg: c.observation.omega[1].to_degrees(),
            d0_rad2: c.observation.d0,
        };
        let (Ok(a), Ok(b)) = (
            solve_cycle(setup, &c.prisms, input, opts),
            solve_cycle(&est_setup, &c.prisms, input, opts),
        ) else {
            continue;
        };
        tail = tail.max((a.fusion.tail - b.fusion.tail).norm() * 1e3);
        head = head.max((a.fusion.head - b.fusion.head).norm() * 1e3);
    }
    Ok(EffectMm { tail, head })
}
