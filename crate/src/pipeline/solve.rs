//! One cycle through the core: prism covariances from the project precision, the window's
//! samples, and the flat result that the exports need (the core's solution is then dropped).

use super::project::Project;
use super::results::{
    m2, CycleError, CycleResult, Ellipses, Outcome, Residual, RobustJson, Solved,
};
use super::segment::CycleDef;
use crate::cycle::{solve_cycle, CycleSolution, InclinometerInput};
use crate::error::CoreError;
use crate::fusion::PrismObservation;
use crate::messages::Message;
use crate::reliability::{delta0, ellipse, global_test, ObsReliability};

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
        ring: def.ring.clone(),
        outcome,
    }
}

fn solve_inner(
    project: &Project,
    def: &CycleDef,
    samples: &[[f64; 2]],
    keep: bool,
) -> Result<Solved, CycleError> {
    let obs = prism_observations_typed(project, def)?;
    let sol = solve_cycle(
        &project.setup,
        &obs,
        InclinometerInput::Samples(samples),
        &project.options,
    )
    .map_err(|e| match e {
        // the core's own input message, without the `invalid input:` of the single-cycle API
        CoreError::InvalidInput(m) => CycleError {
            message: Message::new("cycle.input").with("detail", m.as_str()),
            text: m,
        },
        e => CycleError {
            text: e.to_string(),
            message: e.message(),
        },
    })?;
    Ok(flatten(project, &sol, keep.then_some(samples)))
}

/// A cycle's prism observations with their covariance from the project's precision (D2).
pub fn prism_observations(
    project: &Project,
    def: &CycleDef,
) -> Result<Vec<PrismObservation>, String> {
    prism_observations_typed(project, def).map_err(|e| e.text)
}

fn prism_observations_typed(
    project: &Project,
    def: &CycleDef,
) -> Result<Vec<PrismObservation>, CycleError> {
    let mut obs = Vec::with_capacity(def.rows.len());
    for r in &def.rows {
        let station = r.station.as_ref().or(project.station.as_ref());
        let point = &project.setup.frame.prisms[r.prism].name;
        let cov = match &r.polar {
            Some(o) => project.precision.covariance_of(o),
            None => project.precision.covariance(&r.xyz, station),
        }
        .map_err(|e| CycleError {
            text: format!("{point}: {e}"),
            message: Message::new("cycle.prism")
                .with("point", point.as_str())
                .with("error", e.message()),
        })?;
        obs.push(PrismObservation {
            index: r.prism,
            xyz: r.xyz,
            cov,
        });
    }
    Ok(obs)
}

fn flatten(project: &Project, sol: &CycleSolution, keep: Option<&[[f64; 2]]>) -> Solved {
    let f = &sol.fusion;
    let prisms = &project.setup.frame.prisms;
    let c = sol.critical_value;
    let alpha = project.options.outliers.alpha;
    let d0 = delta0(alpha);
    // (mdb, ext_tail_mm, ext_head_mm) of a block's observation; `to_unit` converts the MDB
    // from the observation's own unit as its residual is converted.
    let rel = |r: &Option<ObsReliability>, to_unit: &dyn Fn(f64) -> f64| {
        r.map(|r| {
            (
                to_unit(r.mdb * d0),
                r.ext_tail_m * d0 * 1e3,
                r.ext_head_m * d0 * 1e3,
            )
        })
    };
    let mut residuals = Vec::with_capacity(2 + 3 * (f.prisms.len() + sol.excluded.len()));
    if let Some(p) = &f.prior {
        let cos_alpha = (1.0 - f.sin_alpha_ts * f.sin_alpha_ts).sqrt();
        // The sin-roll pseudo-observation is reported as roll: divided by cos(alpha_ts).
        let pitch = |x: f64| x.to_degrees();
        let roll = |x: f64| (x / cos_alpha).to_degrees();
        let to_deg: [&dyn Fn(f64) -> f64; 2] = [&pitch, &roll];
        let v = [to_deg[0](p.residual[0]), to_deg[1](p.residual[1])];
        for (k, name) in ["incl.pitch", "incl.roll"].into_iter().enumerate() {
            let r = rel(&p.reliability[k], to_deg[k]);
            residuals.push(Residual {
                observation: name.into(),
                unit: "deg",
                residual: v[k],
                w: Some(p.w[k]),
                redundancy: Some(p.redundancy[k]),
                flagged: p.w[k].abs() > c,
                mdb: r.map(|r| r.0),
                ext_tail_mm: r.map(|r| r.1),
                ext_head_mm: r.map(|r| r.2),
            });
        }
    }
    for p in &f.prisms {
        for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
            let r = rel(&p.reliability[k], &|x| x * 1e3);
            residuals.push(Residual {
                observation: format!("{}.{axis}", prisms[p.index].name),
                unit: "mm",
                residual: p.residual[k] * 1e3,
                w: Some(p.w[k]),
                redundancy: Some(p.redundancy[k]),
                flagged: p.w[k].abs() > c,
                mdb: r.map(|r| r.0),
                ext_tail_mm: r.map(|r| r.1),
                ext_head_mm: r.map(|r| r.2),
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
                mdb: None,
                ext_tail_mm: None,
                ext_head_mm: None,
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
        alpha,
        delta0: d0,
        global_test: global_test(f.sigma0_sq, f.redundancy, alpha),
        ellipses: Ellipses {
            tail: ellipse(d[(0, 0)], d[(0, 1)], d[(1, 1)]),
            head: ellipse(d[(3, 3)], d[(3, 4)], d[(4, 4)]),
        },
        incl_rejected: robust.as_ref().map(|r| r.n_rejected),
        robust,
        inclinometer_unusable: sol.inclinometer_unusable.as_ref().map(|e| e.to_string()),
        inclinometer_unusable_message: sol.inclinometer_unusable.as_ref().map(|e| e.message()),
        residuals,
        design_axis: None,
    }
}
