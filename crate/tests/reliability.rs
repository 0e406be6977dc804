//! Geodetic quality figures (formats.md 1.1): MDB, external reliability, global test and
//! standard ellipses, each against a truth computed here — a re-solve with the bias added
//! (finite differences through the non-linear model), the closed form of an uncorrelated
//! observation, the w-test's own normalisation, the χ² closed forms of 1 and 2 degrees of
//! freedom, and an eigen-decomposition of the plan covariance.

mod common;

use nalgebra::{Matrix2, Matrix3, SymmetricEigen, Vector3};
use shieldpose::calibration::{NamedPoint, Survey};
use shieldpose::cycle::{prior_from_reading, Calibration, Setup};
use shieldpose::fusion::{solve, Fusion, Prior, PrismObservation};
use shieldpose::inclinometer::Model;
use shieldpose::pipeline::{Outcome, Pipeline};
use shieldpose::reliability::delta0;

fn p(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}

/// The paper's Table 2 survey (P1–P3) and Table 3 group 1 calibration readings.
fn setup() -> Setup {
    let survey = Survey {
        tail: p(28176.833, 23355.424, -8.670),
        head: p(28176.806, 23362.304, -8.663),
        prisms: vec![
            NamedPoint {
                name: "P1".into(),
                xyz: p(28175.998, 23358.760, -6.178),
            },
            NamedPoint {
                name: "P2".into(),
                xyz: p(28176.991, 23354.863, -6.095),
            },
            NamedPoint {
                name: "P3".into(),
                xyz: p(28177.642, 23358.762, -6.187),
            },
        ],
    };
    let cal = Calibration {
        survey,
        omega_p_deg: 0.1,
        omega_s_deg: 0.1,
        theta_deg: 0.1,
    };
    Setup::new(&cal, Model::Rigorous).expect("setup")
}

/// The paper's construction cycle, with correlated prism covariances (mm², each a different
/// full SPD matrix) and a correlated inclinometer D0.
fn cycle() -> (Vec<PrismObservation>, Prior) {
    let xyz = [
        p(28176.019752, 23359.938058, -6.131792),
        p(28177.013473, 23356.040566, -6.09147),
        p(28177.66361, 23359.940276, -6.155122),
    ];
    let l = [
        Matrix3::new(1.0, 0.0, 0.0, 0.4, 1.2, 0.0, -0.3, 0.2, 0.9),
        Matrix3::new(1.5, 0.0, 0.0, -0.6, 0.8, 0.0, 0.1, 0.5, 1.1),
        Matrix3::new(0.7, 0.0, 0.0, 0.2, 1.3, 0.0, 0.4, -0.4, 1.0),
    ];
    let obs = (0..3)
        .map(|i| PrismObservation {
            index: i,
            xyz: xyz[i],
            cov: l[i] * l[i].transpose() * 1e-6,
        })
        .collect();
    let d0 = Matrix2::new(7.6e-11, 2.5e-11, 2.5e-11, 9.1e-11);
    let e = prior_from_reading(0.6028f64.to_radians(), 0.5972f64.to_radians(), d0).expect("prior");
    (obs, e.prior)
}

fn rel_close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        ((got - want) / want).abs() <= tol,
        "{what}: got {got}, want {want} (rel {:e})",
        ((got - want) / want).abs()
    );
}

/// Re-solves with `bias` added to observation `k` (0, 1: the pseudo-observations; 2 + 3j + c:
/// prism j coordinate c) and returns the tail's and head's shifts.
fn shift(
    s: &Setup,
    obs: &[PrismObservation],
    prior: &Prior,
    base: &Fusion,
    k: usize,
    bias: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let (mut obs, mut prior) = (obs.to_vec(), *prior);
    match k {
        0 => prior.beta_ts += bias,
        1 => prior.sin_alpha_ts += bias,
        _ => obs[(k - 2) / 3].xyz[(k - 2) % 3] += bias,
    }
    let f = solve(&s.frame, &s.mounting, &obs, Some(&prior)).expect("re-solve");
    (f.tail - base.tail, f.head - base.head)
}

#[test]
fn external_reliability_matches_a_resolve_with_the_mdb_added() {
    let s = setup();
    let (obs, prior) = cycle();
    let f = solve(&s.frame, &s.mounting, &obs, Some(&prior)).expect("solve");
    let d0 = delta0(0.001);
    let pr = f.prior.expect("prior stats");
    let mut rel = vec![pr.reliability[0], pr.reliability[1]];
    for ps in &f.prisms {
        rel.extend(ps.reliability);
    }
    assert_eq!(rel.len(), 11);
    for (k, r) in rel.iter().enumerate() {
        let r = r.unwrap_or_else(|| panic!("observation {k} unchecked"));
        let mdb = r.mdb * d0;
        let (tp, hp) = shift(&s, &obs, &prior, &f, k, mdb);
        let (tm, hm) = shift(&s, &obs, &prior, &f, k, -mdb);
        // The model is non-linear: one re-solve agrees with the linear figure to second
        // order (here within 0.2 %) ...
        rel_close(&format!("obs {k} tail"), r.ext_tail_m * d0, tp.norm(), 2e-3);
        rel_close(&format!("obs {k} head"), r.ext_head_m * d0, hp.norm(), 2e-3);
        // ... and the central difference, whose second-order term cancels, to 1e-5.
        let (tc, hc) = ((tp - tm) / 2.0, (hp - hm) / 2.0);
        rel_close(
            &format!("obs {k} tail (central)"),
            r.ext_tail_m * d0,
            tc.norm(),
            1e-5,
        );
        rel_close(
            &format!("obs {k} head (central)"),
            r.ext_head_m * d0,
            hc.norm(),
            1e-5,
        );
    }
}

#[test]
fn mdb_has_the_normalisation_of_the_w_test() {
    // w_i = (P v)_i / √(P Q_v P)_ii, so 1/√(P Q_v P)_ii = w_i / (P v)_i, with P formed here.
    let s = setup();
    let (obs, prior) = cycle();
    let f = solve(&s.frame, &s.mounting, &obs, Some(&prior)).expect("solve");
    let pr = f.prior.expect("prior stats");
    let pv = prior.d1.try_inverse().expect("D1") * pr.residual;
    for k in 0..2 {
        let r = pr.reliability[k].expect("checked");
        rel_close(&format!("prior {k}"), r.mdb, pr.w[k] / pv[k], 1e-9);
    }
    for (o, ps) in obs.iter().zip(&f.prisms) {
        let pv = o.cov.try_inverse().expect("cov") * ps.residual;
        for c in 0..3 {
            let r = ps.reliability[c].expect("checked");
            rel_close(
                &format!("prism {} {c}", o.index),
                r.mdb,
                ps.w[c] / pv[c],
                1e-9,
            );
        }
    }
}

#[test]
fn uncorrelated_prism_mdb_is_sigma_delta0_over_sqrt_r() {
    // paper_example: isotropic prisms of σ = 1 mm, alpha 0.001 (δ0 = 4.1321).
    let d = common::shared().join("drives/paper_example");
    let read = |f: &str| std::fs::read(d.join(f)).expect("drive file");
    let project = String::from_utf8(read("project.json")).expect("utf8");
    let mut pl = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").expect("project");
    pl.push_total_station(&read("ts.csv")).expect("ts");
    pl.end_total_station().expect("end");
    pl.push_inclinometer(&read("incl.csv")).expect("incl");
    let out = pl.finish().expect("finish");
    let d0 = 3.290_526_731_491_926 + 0.841_621_233_572_914_3; // Φ⁻¹(0.9995) + Φ⁻¹(0.80)
    let mut n = 0;
    for line in out.residuals_csv().lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 10, "{line}");
        if f[2] != "mm" || f[5].is_empty() {
            // Excluded prisms: no w, no redundancy, no reliability.
            assert!(
                f[2] != "mm" || f[7..].iter().all(|x| x.is_empty()),
                "{line}"
            );
            continue;
        }
        let r: f64 = f[5].parse().expect("r");
        let mdb: f64 = f[7].parse().expect("mdb");
        rel_close(line, mdb, 1.0 * d0 / r.sqrt(), 1e-12);
        n += 1;
    }
    assert!(n > 500, "{n} prism rows");

    // Global test: r = 2 (cycle 15, two prisms) has the closed form χ²_p(2) = −2 ln(1 − p).
    let mut seen_r2 = false;
    for c in &out.cycles {
        let Outcome::Solved(s) = &c.outcome else {
            continue;
        };
        let g = s.global_test.expect("global test");
        assert_eq!(g.redundancy, s.redundancy);
        assert_eq!(g.passed, g.lower <= g.sigma0_sq && g.sigma0_sq <= g.upper);
        assert!(g.lower < 1.0 && 1.0 < g.upper);
        if s.redundancy == 2 {
            seen_r2 = true;
            rel_close("lower", g.lower, -(1.0f64 - 0.0005).ln(), 1e-11);
            rel_close("upper", g.upper, -(0.0005f64).ln(), 1e-11);
        }
        // Ellipses against an eigen-decomposition of the plan block of D_tail_head.
        for (o, e) in [(0, s.ellipses.tail), (3, s.ellipses.head)] {
            let d = &s.d_tail_head_m2;
            let m = Matrix2::new(d[o][o], d[o][o + 1], d[o + 1][o], d[o + 1][o + 1]);
            let eig = SymmetricEigen::new(m);
            let (i, j) = if eig.eigenvalues[0] >= eig.eigenvalues[1] {
                (0, 1)
            } else {
                (1, 0)
            };
            rel_close("a", e.a_mm, eig.eigenvalues[i].sqrt() * 1e3, 1e-9);
            rel_close("b", e.b_mm, eig.eigenvalues[j].sqrt() * 1e3, 1e-9);
            let v = eig.eigenvectors.column(i);
            let az = v[1].atan2(v[0]).to_degrees().rem_euclid(180.0);
            let diff = (e.azimuth_deg - az).abs();
            assert!(
                diff.min(180.0 - diff) < 1e-6,
                "azimuth {} vs {az}",
                e.azimuth_deg
            );
        }
    }
    assert!(seen_r2);
    // The JSON export carries the figures.
    let v: serde_json::Value = serde_json::from_str(&out.json()).expect("json");
    let c0 = &v["cycles"][0]["solved"];
    assert!(c0["global_test"]["upper"].is_f64() && c0["ellipses"]["head"]["a_mm"].is_f64());
    assert!(c0["residuals"][2]["mdb"].is_f64() && c0["residuals"][2]["ext_head_mm"].is_f64());
}
