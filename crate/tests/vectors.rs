//! Every case of `../shared/vectors/` (attitude, robust, fusion) within the tolerances of its
//! README.

mod common;
use common::*;
use nalgebra::Matrix3;
use serde_json::{json, Value};
use shieldpose::inclinometer::{a0, eq7, readings_to_tilt, roll_exact, Model, Mounting};
use shieldpose::robust::{robust_estimate, Covariance, Covariances, RobustOptions, Start};
use shieldpose::rotation::{rx, ry, rz};
use shieldpose::single_cycle;

fn m3(m: &Matrix3<f64>) -> Value {
    json!((0..3)
        .map(|i| (0..3).map(|j| m[(i, j)]).collect::<Vec<_>>())
        .collect::<Vec<_>>())
}

#[test]
fn attitude_cases() {
    let v = load("vectors/attitude_cases.json");
    let cases = v["cases"].as_array().unwrap();
    assert!(cases.len() >= 20);
    for c in cases {
        let id = c["id"].as_str().unwrap();
        let cal = &c["calibration"];
        let e = &c["expected"];
        let beta = f(&cal["beta_deg"]).to_radians();
        let (wp, ws, th) = (
            f(&cal["omega_p_deg"]).to_radians(),
            f(&cal["omega_s_deg"]).to_radians(),
            f(&cal["theta_deg"]).to_radians(),
        );
        let m = Mounting::new(wp, ws, th, beta, Model::Rigorous).unwrap();
        close(
            &format!("{id} beta_t"),
            m.beta_t,
            f(&e["beta_t_rad"]),
            1e-12,
        );
        close(
            &format!("{id} alpha_t"),
            m.alpha_t,
            f(&e["alpha_t_rad"]),
            1e-12,
        );
        close_json(&format!("{id} Rc"), &m3(&m.rc), &e["Rc"], 1e-13);
        let (wps, wss) = if let Some(t) = c.get("true_attitude") {
            let r = rz(f(&t["yaw_deg"]).to_radians())
                * ry(-f(&t["pitch_deg"]).to_radians())
                * rx(f(&t["roll_deg"]).to_radians());
            let (p, s) = m.forward_readings(&r);
            let fr = &e["forward_readings"];
            close(&format!("{id} forward p"), p, f(&fr["omega_ps_rad"]), 1e-12);
            close(&format!("{id} forward s"), s, f(&fr["omega_ss_rad"]), 1e-12);
            (f(&fr["omega_ps_rad"]), f(&fr["omega_ss_rad"]))
        } else {
            (
                f(&c["readings"]["omega_ps_deg"]).to_radians(),
                f(&c["readings"]["omega_ss_deg"]).to_radians(),
            )
        };
        let (bts, sts) = readings_to_tilt(wps, wss).unwrap();
        close(&format!("{id} beta_ts"), bts, f(&e["beta_ts_rad"]), 1e-12);
        close(
            &format!("{id} sin_alpha_ts"),
            sts,
            f(&e["sin_alpha_ts"]),
            1e-12,
        );
        close(
            &format!("{id} alpha_ts"),
            sts.asin(),
            f(&e["alpha_ts_rad"]),
            1e-12,
        );
        let a = a0(wps, wss);
        close_json(
            &format!("{id} A0"),
            &json!([[a[(0, 0)], a[(0, 1)]], [a[(1, 0)], a[(1, 1)]]]),
            &e["A0"],
            1e-12,
        );
        let rv = m.rv(bts, sts.asin());
        close_json(&format!("{id} Rv"), &m3(&rv), &e["Rv"], 1e-13);
        let (pitch, roll7) = eq7(&rv);
        close(&format!("{id} pitch"), pitch, f(&e["pitch_rad"]), 1e-12);
        close(
            &format!("{id} roll_eq7"),
            roll7,
            f(&e["roll_eq7_rad"]),
            1e-9,
        );
        close(
            &format!("{id} roll_exact"),
            roll_exact(&rv),
            f(&e["roll_exact_rad"]),
            1e-12,
        );
        close(
            &format!("{id} yaw_v"),
            rv[(1, 0)].atan2(rv[(0, 0)]),
            f(&e["yaw_v_rad"]),
            1e-12,
        );
        close(
            &format!("{id} pitch_deg"),
            pitch.to_degrees(),
            f(&e["pitch_deg"]),
            1e-10,
        );
        if let Some(t) = c.get("true_attitude") {
            close(
                &format!("{id} truth pitch"),
                pitch,
                f(&t["pitch_deg"]).to_radians(),
                1e-12,
            );
            close(
                &format!("{id} truth roll"),
                roll_exact(&rv),
                f(&t["roll_deg"]).to_radians(),
                1e-12,
            );
        }
        let m1 = Mounting::new(wp, ws, th, beta, Model::AxesParallel).unwrap();
        let rv1 = m1.rv(bts, sts.asin());
        let (p1, r1) = eq7(&rv1);
        close(
            &format!("{id} model1 pitch"),
            p1,
            f(&e["model1"]["pitch_rad"]),
            1e-12,
        );
        close(
            &format!("{id} model1 roll_eq7"),
            r1,
            f(&e["model1"]["roll_eq7_rad"]),
            1e-9,
        );
        close(
            &format!("{id} model1 roll_exact"),
            roll_exact(&rv1),
            f(&e["model1"]["roll_exact_rad"]),
            1e-12,
        );
        close(
            &format!("{id} delta_beta"),
            (pitch - p1).to_degrees(),
            f(&e["delta_beta_deg"]),
            1e-9,
        );
        close(
            &format!("{id} delta_alpha"),
            (roll7 - r1).to_degrees(),
            f(&e["delta_alpha_deg"]),
            1e-7,
        );
    }
}

#[test]
fn robust_cases() {
    let v = load("vectors/robust_cases.json");
    let cases = v["cases"].as_array().unwrap();
    assert!(cases.len() >= 7);
    for c in cases {
        let id = c["id"].as_str().unwrap();
        let inp = &c["input"];
        let e = &c["expected"];
        let samples: Vec<[f64; 2]> = serde_json::from_value(inp["samples_deg"].clone()).unwrap();
        let prior: Option<Vec<f64>> = serde_json::from_value(inp["prior_weights"].clone()).unwrap();
        assert_eq!(inp["dof"], "n-1");
        let opts = RobustOptions {
            k0: f(&inp["k0"]),
            k1: f(&inp["k1"]),
            start: if inp["start"] == "median" {
                Start::Median
            } else {
                Start::Mean
            },
            covariance: Covariance::Paper,
            tol_deg: f(&inp["tol_deg"]),
            ..RobustOptions::default()
        };
        let r = robust_estimate(&samples, prior.as_deref(), &opts).unwrap();
        close(
            &format!("{id} est p"),
            r.estimate_deg[0],
            f(&e["estimate_deg"][0]),
            1e-11,
        );
        close(
            &format!("{id} est s"),
            r.estimate_deg[1],
            f(&e["estimate_deg"][1]),
            1e-11,
        );
        close_json(
            &format!("{id} weights"),
            &json!(r.weights),
            &e["weights"],
            1e-8,
        );
        close_rel(
            &format!("{id} sigma_d"),
            r.sigma_d_deg,
            f(&e["sigma_d_deg"]),
            1e-8,
        );
        close_json(&format!("{id} v"), &json!(r.v), &e["v"], 1e-7);
        assert_eq!(
            r.converged,
            e["converged"].as_bool().unwrap(),
            "{id} converged"
        );
        assert_eq!(
            r.iterations as u64,
            e["iterations"].as_u64().unwrap(),
            "{id} iterations"
        );
        assert_eq!(
            r.n_rejected as u64,
            e["n_rejected"].as_u64().unwrap(),
            "{id} n_rejected"
        );
        assert_eq!(
            r.n_downweighted as u64,
            e["n_downweighted"].as_u64().unwrap(),
            "{id} n_downweighted"
        );
        let all = Covariances::of(&samples, prior.as_deref(), &r, &opts).unwrap();
        let j = |m: nalgebra::Matrix2<f64>| json!([[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]);
        close_cov(
            &format!("{id} D0_paper"),
            &j(all.paper),
            &e["D0_paper_deg2"],
            1e-8,
        );
        close_cov(
            &format!("{id} D0_alt"),
            &j(all.alt),
            &e["D0_alt_deg2"],
            1e-8,
        );
        close_cov(
            &format!("{id} D0_sandwich"),
            &j(all.sandwich),
            &e["D0_sandwich_deg2"],
            1e-8,
        );
        close_cov(
            &format!("{id} D0_m_sandwich"),
            &j(all.m_sandwich),
            &e["D0_m_sandwich_deg2"],
            1e-8,
        );
        close_cov(
            &format!("{id} D0 chosen"),
            &j(r.d0_deg2),
            &e["D0_paper_deg2"],
            1e-8,
        );
        let k = (std::f64::consts::PI / 180.0).powi(2);
        close_cov(
            &format!("{id} D0_paper_rad2"),
            &j(all.paper * k),
            &e["D0_paper_rad2"],
            1e-8,
        );
    }
}

/// The fusion files, run through the single-cycle interface with the options the oracle used.
pub fn fusion_files() -> Vec<(String, Value)> {
    let dir = shared().join("vectors");
    let mut out: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("fusion_")
        })
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap(),
            )
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    assert_eq!(
        out.len(),
        14,
        "expected 14 fusion vectors in {}",
        dir.display()
    );
    out
}

pub fn with_oracle_options(mut v: Value) -> Value {
    v["options"] = json!({"outliers": {"exclude": false}, "inclinometer": {"start": "mean", "covariance": "paper"}});
    v
}

#[test]
fn fusion_cases() {
    for (name, v) in fusion_files() {
        let e = v["expected"].clone();
        let big = f(&v["calibration"]["tail_m"][1]).abs() > 1e6;
        let tol_m = if big { 1e-8 } else { 1e-9 };
        let input: single_cycle::CycleInputJson =
            serde_json::from_value(with_oracle_options(v)).unwrap();
        let out = serde_json::to_value(single_cycle::solve(&input).unwrap()).unwrap();
        let n = name.as_str();
        close_json(
            &format!("{n} E"),
            &out["shield_frame"]["E_columns_ex_ey_ez"],
            &e["shield_frame"]["E_columns_ex_ey_ez"],
            1e-13,
        );
        close(
            &format!("{n} beta"),
            f(&out["shield_frame"]["beta_rad"]),
            f(&e["shield_frame"]["beta_rad"]),
            1e-12,
        );
        close(
            &format!("{n} gamma0"),
            f(&out["shield_frame"]["gamma0_rad"]),
            f(&e["shield_frame"]["gamma0_rad"]),
            1e-12,
        );
        close(
            &format!("{n} L"),
            f(&out["shield_frame"]["L_m"]),
            f(&e["shield_frame"]["L_m"]),
            1e-9,
        );
        for (a, b) in out["prism_shield_coords_m"]
            .as_array()
            .unwrap()
            .iter()
            .zip(e["prism_shield_coords_m"].as_array().unwrap())
        {
            assert_eq!(a["name"], b["name"]);
            close_json(
                &format!("{n} prism shield coords"),
                &a["xyz_m"],
                &b["xyz_m"],
                1e-9,
            );
        }
        close_json(&format!("{n} Rc"), &out["Rc"], &e["Rc"], 1e-13);
        close(
            &format!("{n} theta"),
            f(&out["theta_used_rad"]),
            f(&e["theta_used_rad"]),
            1e-12,
        );
        close(
            &format!("{n} omega_ps"),
            f(&out["omega_ps_rad"]),
            f(&e["omega_ps_rad"]),
            1e-12,
        );
        close(
            &format!("{n} omega_ss"),
            f(&out["omega_ss_rad"]),
            f(&e["omega_ss_rad"]),
            1e-12,
        );
        close_cov(&format!("{n} D0"), &out["D0_rad2"], &e["D0_rad2"], 1e-8);
        close(
            &format!("{n} prior beta"),
            f(&out["prior"]["beta_ts_rad"]),
            f(&e["prior"]["beta_ts_rad"]),
            1e-12,
        );
        close(
            &format!("{n} prior s"),
            f(&out["prior"]["sin_alpha_ts"]),
            f(&e["prior"]["sin_alpha_ts"]),
            1e-12,
        );
        close_json(&format!("{n} A0"), &out["A0"], &e["A0"], 1e-12);
        close_cov(&format!("{n} D1"), &out["D1"], &e["D1"], 1e-8);
        if let Some(er) = e.get("robust") {
            let r = &out["robust"];
            close_json(
                &format!("{n} robust est"),
                &r["estimate_deg"],
                &er["estimate_deg"],
                1e-11,
            );
            close_json(
                &format!("{n} robust weights"),
                &r["weights"],
                &er["weights"],
                1e-8,
            );
            close_cov(
                &format!("{n} robust D0"),
                &r["D0_deg2"],
                &er["D0_paper_deg2"],
                1e-8,
            );
        }
        let (p, ep) = (&out["params"], &e["params"]);
        close(
            &format!("{n} beta_ts"),
            f(&p["beta_ts_rad"]),
            f(&ep["beta_ts_rad"]),
            1e-12,
        );
        close(
            &format!("{n} sin_alpha_ts"),
            f(&p["sin_alpha_ts"]),
            f(&ep["sin_alpha_ts"]),
            1e-12,
        );
        close(&format!("{n} x0"), f(&p["x0_m"]), f(&ep["x0_m"]), tol_m);
        close(&format!("{n} y0"), f(&p["y0_m"]), f(&ep["y0_m"]), tol_m);
        close(&format!("{n} z0"), f(&p["z0_m"]), f(&ep["z0_m"]), tol_m);
        close(
            &format!("{n} gamma"),
            f(&p["gamma_rad"]),
            f(&ep["gamma_rad"]),
            1e-12,
        );
        close_cov(&format!("{n} Dx"), &out["Dx"], &e["Dx"], 1e-8);
        close_json(
            &format!("{n} R"),
            &out["R_shield_to_project"],
            &e["R_shield_to_project"],
            1e-13,
        );
        close_json(&format!("{n} tail"), &out["tail_m"], &e["tail_m"], tol_m);
        close_json(&format!("{n} head"), &out["head_m"], &e["head_m"], tol_m);
        close_cov(
            &format!("{n} D_tail_head"),
            &out["D_tail_head_m2"],
            &e["D_tail_head_m2"],
            1e-8,
        );
        for k in ["yaw_rad", "pitch_rad", "roll_rad"] {
            close(&format!("{n} {k}"), f(&out[k]), f(&e[k]), 1e-12);
        }
        close(
            &format!("{n} roll_eq7"),
            f(&out["roll_eq7_rad"]),
            f(&e["roll_eq7_rad"]),
            1e-9,
        );
        for k in ["yaw_deg", "pitch_deg", "roll_deg"] {
            close(&format!("{n} {k}"), f(&out[k]), f(&e[k]), 1e-10);
        }
        assert_eq!(
            out["observation_order"], e["observation_order"],
            "{n} observation order"
        );
        close_json(
            &format!("{n} prior residuals"),
            &out["residuals"]["prior"],
            &e["residuals"]["prior"],
            1e-12,
        );
        for (a, b) in out["residuals"]["prisms_m"]
            .as_array()
            .unwrap()
            .iter()
            .zip(e["residuals"]["prisms_m"].as_array().unwrap())
        {
            assert_eq!(a["name"], b["name"]);
            close_json(&format!("{n} prism residual"), &a["v_m"], &b["v_m"], 1e-9);
        }
        close_rel(
            &format!("{n} omega"),
            f(&out["omega"]),
            f(&e["omega"]),
            1e-6,
        );
        assert_eq!(out["redundancy"], e["redundancy"], "{n} redundancy");
        close_rel(
            &format!("{n} sigma0_sq"),
            f(&out["sigma0_sq"]),
            f(&e["sigma0_sq"]),
            1e-6,
        );
        close_json(
            &format!("{n} redundancy numbers"),
            &out["redundancy_numbers"],
            &e["redundancy_numbers"],
            1e-7,
        );
        let rsum: f64 = out["redundancy_numbers"]
            .as_array()
            .unwrap()
            .iter()
            .map(f)
            .sum();
        close(
            &format!("{n} sum of redundancy numbers"),
            rsum,
            f(&e["redundancy"]),
            1e-6,
        );
        for (i, (a, b)) in out["w_test"]
            .as_array()
            .unwrap()
            .iter()
            .zip(e["w_test"].as_array().unwrap())
            .enumerate()
        {
            close(
                &format!("{n} w[{i}]"),
                f(a),
                f(b),
                1e-5 * f(b).abs().max(1e-3),
            );
        }
        assert_eq!(out["status"], "ok", "{n}");
    }
}
