//! The paper's case study (§4) recomputed with the core; shared by the `reproduce_paper`
//! example and the `paper_tables` test.
#![allow(dead_code)]

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use rand::{rngs::StdRng, SeedableRng};
use rand_distr::{Distribution, Normal};
use shieldpose::calibration::{NamedPoint, Survey};
use shieldpose::cycle::{
    solve_cycle, Calibration, CycleOptions, InclinometerInput, OutlierOptions, Setup,
};
use shieldpose::fusion::PrismObservation;
use shieldpose::inclinometer::{eq7, readings_to_tilt, Model, Mounting};
use shieldpose::robust::{robust_estimate, Covariance, Covariances, RobustOptions, Start};
use shieldpose::rotation::Attitude;

/// Table 2: P1, P2, P3, tail, head.
pub const TABLE2: [[f64; 3]; 5] = [
    [28175.998, 23358.760, -6.178],
    [28176.991, 23354.863, -6.095],
    [28177.642, 23358.762, -6.187],
    [28176.833, 23355.424, -8.670],
    [28176.806, 23362.304, -8.663],
];
/// Table 3: (omega_p, omega_s, theta, omega_ps, omega_ss) per group, degrees.
pub const TABLE3: [[f64; 5]; 2] = [
    [0.1, 0.1, 0.1, 0.6028, 0.5972],
    [0.6, 0.6, 0.6, 1.1071, 1.0927],
];
/// Table 4 (model 1) and Table 5 (model 2) as printed, truth − computed in mm:
/// rows group1 P1P2, group2 P1P2, group1 P1P2P3, group2 P1P2P3; tail XYZ then head XYZ.
pub const TABLE4: [[f64; 6]; 4] = [
    [4.55, -2.24, 1.55, 4.31, -2.19, -3.57],
    [26.91, -24.16, 16.02, 25.63, -23.22, -49.64],
    [4.44, -2.43, 1.37, 4.15, -2.39, -3.75],
    [26.89, -24.10, 18.22, 25.17, -23.17, -47.45],
];
pub const TABLE5: [[f64; 6]; 4] = [
    [0.10, -0.43, 0.0, 0.08, -0.43, 0.0],
    [0.10, -0.42, 0.0, 0.08, -0.42, 0.01],
    [-0.02, -0.64, 0.0, -0.03, -0.64, 0.0],
    [-0.02, -0.63, 0.0, -0.04, -0.63, 0.0],
];
/// The construction attitude both Table 3 groups fit (model.md §5), degrees.
pub const CONSTRUCTION_PITCH_DEG: f64 = 0.560227;
pub const CONSTRUCTION_ROLL_DEG: f64 = 0.498096;

pub fn calibration(group: usize) -> Calibration {
    let g = TABLE3[group];
    Calibration {
        survey: Survey {
            tail: Vector3::from(TABLE2[3]),
            head: Vector3::from(TABLE2[4]),
            prisms: (0..3)
                .map(|i| NamedPoint {
                    name: format!("P{}", i + 1),
                    xyz: Vector3::from(TABLE2[i]),
                })
                .collect(),
        },
        omega_p_deg: g[0],
        omega_s_deg: g[1],
        theta_deg: g[2],
    }
}

/// Truth − computed (mm) of tail and head for one row of Tables 4/5: the shield at the
/// construction attitude (yaw = calibration azimuth, tail moved by (0, 1.2, 0.01) m),
/// noise-free prisms rounded to 1e-6 m, the printed readings, D0 = diag((0.0005°)²), σ = 1 mm.
pub fn table45_row(model: Model, group: usize, n_prisms: usize) -> [f64; 6] {
    let cal = calibration(group);
    let setup = Setup::new(&cal, Model::Rigorous).expect("paper geometry");
    let truth = Attitude {
        yaw: setup.frame.gamma0,
        pitch: CONSTRUCTION_PITCH_DEG.to_radians(),
        roll: CONSTRUCTION_ROLL_DEG.to_radians(),
    };
    let tail = cal.survey.tail + Vector3::new(0.0, 1.2, 0.01);
    let r = truth.rotation();
    let head = tail + r * Vector3::new(setup.frame.length, 0.0, 0.0);
    let round = |v: Vector3<f64>| v.map(|x| (x * 1e6).round() / 1e6);
    let obs: Vec<PrismObservation> = (0..n_prisms)
        .map(|i| PrismObservation {
            index: i,
            xyz: round(tail + r * setup.frame.prisms[i].xyz),
            cov: Matrix3::identity() * 1e-6,
        })
        .collect();
    let setup = Setup::new(&cal, model).expect("paper geometry");
    let g = TABLE3[group];
    let incl = InclinometerInput::Reading {
        omega_ps_deg: g[3],
        omega_ss_deg: g[4],
        d0_rad2: Matrix2::identity() * 0.0005f64.to_radians().powi(2),
    };
    let opts = CycleOptions {
        outliers: OutlierOptions {
            exclude: false,
            ..Default::default()
        },
        ..Default::default()
    };
    let sol = solve_cycle(&setup, &obs, incl, &opts).expect("paper cycle");
    let (dt, dh) = (
        (tail - sol.fusion.tail) * 1e3,
        (head - sol.fusion.head) * 1e3,
    );
    [dt.x, dt.y, dt.z, dh.x, dh.y, dh.z]
}

/// Fig. 5: for installation errors delta = (beta_t − beta, theta, omega_s) with beta = 1°, the
/// ranges of Δβ = pitch₂ − pitch₁ and Δα = roll₂ − roll₁ (eq. 7) over readings in [−2°, 2°]
/// by 0.05°. Returns ((min Δβ, max Δβ), (min Δα, max Δα)) in degrees.
pub fn fig5_ranges(delta_deg: f64) -> ((f64, f64), (f64, f64)) {
    let beta = 1f64.to_radians();
    let d = delta_deg.to_radians();
    let m2 = Mounting::new(beta + d, d, d, beta, Model::Rigorous).expect("fig 5 mounting");
    let m1 = Mounting::new(beta + d, d, d, beta, Model::AxesParallel).expect("fig 5 mounting");
    let (mut db, mut da) = ((f64::MAX, f64::MIN), (f64::MAX, f64::MIN));
    for i in 0..=80 {
        for j in 0..=80 {
            let (wp, ws) = (
                (-2.0 + 0.05 * i as f64).to_radians(),
                (-2.0 + 0.05 * j as f64).to_radians(),
            );
            let (b, s) = readings_to_tilt(wp, ws).expect("small readings");
            let (p2, r2) = eq7(&m2.rv(b, s.asin()));
            let (p1, r1) = eq7(&m1.rv(b, s.asin()));
            let (x, y) = ((p2 - p1).to_degrees(), (r2 - r1).to_degrees());
            db = (db.0.min(x), db.1.max(x));
            da = (da.0.min(y), da.1.max(y));
        }
    }
    (db, da)
}

/// Table 1's experiment for one seed: 100 pairs about (0.66850, 1.28430)° with σ = 0.005°,
/// +3σ errors at pairs 26, 49, 73 (both), 17 (pitch), 88 (roll); the paper's estimate (mean
/// start). Returns estimate − truth, degrees.
pub fn table1_draw(seed: u64) -> [f64; 2] {
    let truth = [0.66850, 1.28430];
    let mut rng = StdRng::seed_from_u64(seed);
    let n = Normal::new(0.0, 0.005).expect("sigma > 0");
    let mut x: Vec<[f64; 2]> = (0..100)
        .map(|_| [truth[0] + n.sample(&mut rng), truth[1] + n.sample(&mut rng)])
        .collect();
    for k in [26, 49, 73] {
        x[k - 1][0] += 0.015;
        x[k - 1][1] += 0.015;
    }
    x[16][0] += 0.015;
    x[87][1] += 0.015;
    let opts = RobustOptions {
        start: Start::Mean,
        covariance: Covariance::Paper,
        ..RobustOptions::default()
    };
    let r = robust_estimate(&x, None, &opts).expect("table 1 cloud");
    [r.estimate_deg[0] - truth[0], r.estimate_deg[1] - truth[1]]
}

/// Monte-Carlo calibration check of the robust covariance: `trials` clouds of `n` samples with
/// σ = 0.005° and a fraction `spikes` of 10–50 σ gross errors; returns, for (m-sandwich, paper),
/// the 95 % ellipse coverage and the ratio of mean reported variance to the empirical variance.
pub struct Coverage {
    pub m_sandwich: (f64, f64),
    pub paper: (f64, f64),
    pub trials: usize,
}

pub fn coverage(trials: usize, n: usize, spikes: f64, seed: u64) -> Coverage {
    let chi2_95 = -2.0 * 0.05f64.ln(); // χ²₂ quantile: exactly −2 ln(0.05) = 5.9915
    let sigma = 0.005;
    let mut rng = StdRng::seed_from_u64(seed);
    let noise = Normal::new(0.0, sigma).expect("sigma > 0");
    let (mut hit, mut var_rep, mut errs) = ([0usize; 2], [0.0; 2], Vec::with_capacity(trials));
    let opts = RobustOptions::default();
    for t in 0..trials {
        let x: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let mut p = [noise.sample(&mut rng), noise.sample(&mut rng)];
                if (i as f64) < spikes * n as f64 {
                    let a = (t * 31 + i * 17) as f64;
                    let m = sigma * (10.0 + 40.0 * ((a * 0.618).fract()));
                    p[0] += m * a.cos();
                    p[1] += m * a.sin();
                }
                p
            })
            .collect();
        let r = robust_estimate(&x, None, &opts).expect("simulated cloud");
        let c = Covariances::of(&x, None, &r, &opts).expect("simulated cloud");
        let e = Vector2::new(r.estimate_deg[0], r.estimate_deg[1]);
        for (k, d) in [c.m_sandwich, c.paper].iter().enumerate() {
            let q = (e.transpose() * d.try_inverse().expect("pd") * e)[0];
            hit[k] += (q <= chi2_95) as usize;
            var_rep[k] += d.trace() / 2.0;
        }
        errs.push(e);
    }
    let emp = errs.iter().map(|e| e.norm_squared()).sum::<f64>() / (2.0 * trials as f64);
    let f = |k: usize| {
        (
            hit[k] as f64 / trials as f64,
            var_rep[k] / trials as f64 / emp,
        )
    };
    Coverage {
        m_sandwich: f(0),
        paper: f(1),
        trials,
    }
}
