//! The calibration check (formats.md 1.1 "Calibration check", docs/calibration.md) on
//! simulated drives whose true installation is known: the estimate against the truth, σ against
//! 1/√n, the consistency test's rejection rate over many seeds, the drift check's step, the
//! written calibration against the truth, and the model's Jacobians against finite differences
//! of the model written out again here.

use nalgebra::{Matrix3, Vector2, Vector3};
use shieldpose::calibrate::model::{predict, Installation, InstallationModel};
use shieldpose::calibrate::{
    check, collect_strings, CalibrationCheck, CalibrationCycle, CheckOptions,
};
use shieldpose::pipeline::{Outcome, Pipeline, Project};
use shieldpose::simulate::{simulate_to_strings, Drive, SimConfig};
use shieldpose::stats::normal_quantile;
use std::sync::OnceLock;

const TRUTH: [f64; 3] = [0.15, 0.05, 0.35];

/// A drive with a wide attitude range (theta determined), five prisms, 2 Hz inclinometer.
fn config(cycles: usize, seed: u64) -> SimConfig {
    SimConfig {
        cycles,
        seed,
        prisms: 5,
        rate_hz: 2.0,
        attitude_wander: 12.0,
        true_installation_deg: Some(TRUTH),
        ..SimConfig::default()
    }
}

fn cycles_of(d: &Drive) -> (Project, Vec<CalibrationCycle>) {
    let (project, cycles, _) = collect_strings(&d.project, &d.ts, &d.incl).unwrap();
    (project, cycles)
}

fn check_cycles(
    project: &Project,
    cycles: &[CalibrationCycle],
    opts: impl Fn(CheckOptions) -> CheckOptions,
) -> CalibrationCheck {
    let cal = project.json.calibration.to_calibration();
    let o = opts(CheckOptions::from_cycle_options(&project.options));
    check(&cal, &project.setup, cycles, &o).unwrap()
}

fn run_check(d: &Drive, opts: impl Fn(CheckOptions) -> CheckOptions) -> CalibrationCheck {
    let (project, cycles) = cycles_of(d);
    check_cycles(&project, &cycles, opts)
}

/// Twenty independent 100-cycle drives of [`config`] (the same survey and project), their
/// eligible cycles each.
fn drives() -> &'static (Project, Vec<Vec<CalibrationCycle>>) {
    static D: OnceLock<(Project, Vec<Vec<CalibrationCycle>>)> = OnceLock::new();
    D.get_or_init(|| {
        let all: Vec<(Project, Vec<CalibrationCycle>)> = (0..20)
            .map(|k| cycles_of(&simulate_to_strings(&config(100, 300 + k)).unwrap()))
            .collect();
        let project = all[0].0.clone();
        (project, all.into_iter().map(|d| d.1).collect())
    })
}

/// The check over the first `k` drives together (`effect`: with `effect_mm`).
fn union(k: usize, effect: bool) -> CalibrationCheck {
    let (project, d) = drives();
    let cycles: Vec<CalibrationCycle> = d[..k].iter().flatten().cloned().collect();
    check_cycles(project, &cycles, |o| CheckOptions { effect, ..o })
}

#[test]
fn a_wrong_installation_is_found_within_3_sigma_of_the_truth() {
    let c = union(20, true);
    eprintln!(
        "2000 cycles: {:?}, sigma0 {}, rejected {}, effect {:?}",
        c.parameters, c.sigma0, c.cycles_rejected, c.effect_mm
    );
    assert!(c.cycles_used > 1950, "{}", c.cycles_used);
    assert!((c.sigma0 - 1.0).abs() < 0.1, "sigma0 {}", c.sigma0);
    for (p, t) in c.parameters.all().iter().zip(TRUTH) {
        assert!(
            (p.estimate - t).abs() < 3.0 * p.sd,
            "{p:?} against the truth {t}"
        );
        assert!(!p.weak && !p.consistent, "{p:?}");
        assert_eq!(p.project, 0.1);
        assert!((p.w - (p.estimate - p.project) / p.sd).abs() < 1e-12);
    }
    assert!(!c.consistent);
    assert!(c.warnings.iter().all(|w| !w.contains("weakly")));
    // The offsets are off by 0.05°: about 0.05° · 6.9 m = 6 mm at the head at least.
    assert!(
        c.effect_mm.head > 4.0 && c.effect_mm.tail > 2.0,
        "{:?}",
        c.effect_mm
    );
    assert_eq!(c.written.fixed.len(), 0);
}

#[test]
fn sigma_shrinks_as_one_over_root_n() {
    // 100, 500 and 2000 cycles as every 20th, every 4th and every cycle of the twenty drives:
    // the same attitude design sampled ever more densely, so sd · √n must stay the same (within
    // 15 %). (A single drive is not such a sample: its attitude range is narrower than the
    // twenty drives' together, which determines theta better than 1/√n would by itself.)
    let (project, d) = drives();
    let sample = |stride: usize| {
        let cycles: Vec<CalibrationCycle> = d
            .iter()
            .flat_map(|c| c.iter().step_by(stride).cloned())
            .collect();
        check_cycles(project, &cycles, |o| CheckOptions { effect: false, ..o })
    };
    let checks = [sample(20), sample(4), sample(1)];
    let n: Vec<usize> = checks.iter().map(|c| c.cycles_used).collect();
    assert!(n[0] >= 95 && n[0] <= 100 && n[2] >= 1950, "{n:?}");
    for j in 0..3 {
        let s: Vec<f64> = checks
            .iter()
            .map(|c| c.parameters.all()[j].sd * (c.cycles_used as f64).sqrt())
            .collect();
        eprintln!("parameter {j}: sd·√n = {s:.5?} for n = {n:?}");
        let ratio = checks[0].parameters.all()[j].sd / checks[2].parameters.all()[j].sd;
        let expected = (n[2] as f64 / n[0] as f64).sqrt();
        assert!(
            (ratio / expected - 1.0).abs() < 0.15 && (s[1] / s[2] - 1.0).abs() < 0.15,
            "parameter {j}: sd ratio {ratio} for √(n ratio) {expected}; sd·√n {s:?}"
        );
    }
}

/// Tail and head errors (mm) of every solved cycle against truth.csv, for the drive's logs
/// solved with `project` (a project file text).
fn errors_mm(d: &Drive, project: &str) -> Vec<f64> {
    let mut p = Pipeline::from_project_json(project, "ts.csv", "incl.csv").unwrap();
    p.push_total_station(d.ts.as_bytes()).unwrap();
    p.end_total_station().unwrap();
    p.push_inclinometer(d.incl.as_bytes()).unwrap();
    let out = p.finish().unwrap();
    let mut truth = csv::Reader::from_reader(d.truth.as_bytes());
    let rows: Vec<Vec<f64>> = truth
        .records()
        .map(|r| {
            let r = r.unwrap();
            (3..9).map(|i| r[i].parse().unwrap()).collect()
        })
        .collect();
    let mut e = Vec::new();
    for (c, t) in out.cycles.iter().zip(&rows) {
        if let Outcome::Solved(s) = &c.outcome {
            let tail = Vector3::from(s.tail_m) - Vector3::new(t[0], t[1], t[2]);
            let head = Vector3::from(s.head_m) - Vector3::new(t[3], t[4], t[5]);
            e.push(tail.norm() * 1e3);
            e.push(head.norm() * 1e3);
        }
    }
    e
}

fn with_calibration(project: &str, x: [f64; 3]) -> String {
    let mut v: serde_json::Value = serde_json::from_str(project).unwrap();
    for (k, x) in ["omega_p_deg", "omega_s_deg", "theta_deg"].iter().zip(x) {
        v["calibration"][k] = serde_json::json!(x);
    }
    v.to_string()
}

#[test]
fn the_written_calibration_removes_the_error() {
    // 200 cycles of the long drive's kind: the check's written values, then the drive solved
    // again with them, with the project's values and with the truth.
    let d = simulate_to_strings(&config(200, 21)).unwrap();
    let c = run_check(&d, |o| o);
    let w = &c.written;
    let rms = |e: &[f64]| (e.iter().map(|v| v * v).sum::<f64>() / e.len() as f64).sqrt();
    let project = rms(&errors_mm(&d, &d.project));
    let written = rms(&errors_mm(
        &d,
        &with_calibration(&d.project, [w.omega_p_deg, w.omega_s_deg, w.theta_deg]),
    ));
    let truth = rms(&errors_mm(&d, &with_calibration(&d.project, TRUTH)));
    // The truth's RMS is the noise level of the fusion (≈ 1 mm); the project's is several mm.
    assert!(
        project > 3.0 * truth,
        "project {project} mm, truth {truth} mm"
    );
    assert!(
        written < 1.1 * truth + 0.1,
        "written {written} mm, truth {truth} mm, project {project} mm ({w:?})"
    );
}

#[test]
fn a_correct_project_passes_at_the_nominal_rate() {
    // 200 small drives (40 cycles) whose truth is the project's: each parameter's test at alpha = 0.05
    // (cycles excluded at the default 0.001) must reject about 5 % of them.
    let seeds = 200u64;
    let mut rejections = [0usize; 3];
    for seed in 0..seeds {
        let cfg = SimConfig {
            cycles: 40,
            seed: 1000 + seed,
            rate_hz: 2.0,
            attitude_wander: 12.0,
            ..SimConfig::default()
        };
        let d = simulate_to_strings(&cfg).unwrap();
        let c = run_check(&d, |o| CheckOptions {
            alpha: 0.05,
            exclusion: Some(normal_quantile(1.0 - 0.001 / 2.0)),
            effect: false,
            ..o
        });
        for (k, p) in c.parameters.all().iter().enumerate() {
            rejections[k] += usize::from(!p.consistent);
        }
    }
    let rate = |n: usize| n as f64 / seeds as f64;
    let pooled = rate(rejections.iter().sum::<usize>()) / 3.0;
    eprintln!("rejections per parameter {rejections:?} of {seeds}, pooled rate {pooled}");
    assert!(
        (pooled - 0.05).abs() <= 0.02,
        "pooled rejection rate {pooled}"
    );
    for r in rejections {
        assert!(rate(r) <= 0.1, "{rejections:?}");
    }
}

#[test]
fn a_step_in_the_middle_is_found_by_the_drift_check() {
    let cfg = SimConfig {
        step_at_cycle: Some(301),
        step_deg: [0.02, -0.015, 0.0],
        ..config(600, 8)
    };
    let d = simulate_to_strings(&cfg).unwrap();
    let c = run_check(&d, |o| CheckOptions {
        drift_window: 50,
        ..o
    });
    let s = c.drift.step.as_ref().unwrap();
    assert!(s.significant, "{s:?}");
    assert_eq!(s.after_cycle, "300");
    assert!(c.warnings.iter().any(|w| w.contains("after cycle 300")));
    let jump = s.jump.all();
    assert!(
        (jump[0].estimate - 0.02).abs() < 3.0 * jump[0].sd,
        "{jump:?}"
    );
    assert!(
        (jump[1].estimate + 0.015).abs() < 3.0 * jump[1].sd,
        "{jump:?}"
    );
    // The windows before and after the step estimate omega_p on either side of it.
    assert_eq!(c.drift.windows.len(), 12);
    for (k, w) in c.drift.windows.iter().enumerate() {
        let p = w.parameters.unwrap().omega_p_deg;
        let t = TRUTH[0] + if k >= 6 { 0.02 } else { 0.0 };
        assert!(
            (p.estimate - t).abs() < 4.0 * p.sd,
            "window {k}: {p:?} vs {t}"
        );
    }
}

// The model written out again, independently of the library: rotations, eq. (2), eq. (4), the
// up direction and the readings.
fn r_x(a: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, a.cos(), -a.sin(), 0.0, a.sin(), a.cos())
}
fn r_y(b: f64) -> Matrix3<f64> {
    Matrix3::new(b.cos(), 0.0, b.sin(), 0.0, 1.0, 0.0, -b.sin(), 0.0, b.cos())
}
fn r_z(g: f64) -> Matrix3<f64> {
    Matrix3::new(g.cos(), -g.sin(), 0.0, g.sin(), g.cos(), 0.0, 0.0, 0.0, 1.0)
}
fn readings(x: [f64; 3], beta: f64, a: [f64; 2]) -> [f64; 2] {
    let alpha_t = (x[1].sin() / x[0].cos()).asin();
    let rc = r_x(-alpha_t) * r_y(x[0]) * r_z(-x[2]) * r_y(-beta);
    // The shield -> level rotation for pitch and roll (any yaw): its third row is "up".
    let r = r_z(0.3) * r_y(-a[0]) * r_x(a[1]);
    let m = r * rc.transpose();
    [m[(2, 0)].asin(), m[(2, 1)].asin()]
}

#[test]
fn jacobians_match_finite_differences_of_the_model() {
    let beta = 0.00102;
    let h = 1e-7;
    for (x, a) in [
        ([0.0017, 0.0017, 0.0017], [0.0098, 0.0087]),
        ([0.011, -0.006, 0.05], [-0.02, 0.035]),
        ([-0.03, 0.02, -0.2], [0.04, -0.01]),
    ] {
        let m = InstallationModel::at(&Installation::from(x), beta).unwrap();
        let p = predict(&m, &Vector2::from(a)).unwrap();
        let r = readings(x, beta, a);
        assert!((p.readings[0] - r[0]).abs() < 1e-14 && (p.readings[1] - r[1]).abs() < 1e-14);
        for j in 0..3 {
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let (rp, rm) = (readings(xp, beta, a), readings(xm, beta, a));
            for i in 0..2 {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                assert!(
                    (p.h_x[(i, j)] - fd).abs() < 1e-8,
                    "dh{i}/dx{j}: {} vs {fd}",
                    p.h_x[(i, j)]
                );
            }
        }
        for j in 0..2 {
            let (mut ap, mut am) = (a, a);
            ap[j] += h;
            am[j] -= h;
            let (rp, rm) = (readings(x, beta, ap), readings(x, beta, am));
            for i in 0..2 {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                assert!(
                    (p.h_a[(i, j)] - fd).abs() < 1e-8,
                    "dh{i}/da{j}: {} vs {fd}",
                    p.h_a[(i, j)]
                );
            }
        }
    }
}
