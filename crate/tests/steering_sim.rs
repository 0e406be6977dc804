//! A simulated drive with a known steering manoeuvre (issue 13's test list; `shieldpose
//! simulate --manoeuvre-at-cycle N`): a straight axis of constant grade, the shield parallel to
//! it at (30, −20) mm until the head starts to curve at κ = (2, −1) mm/m per m relative to the
//! axis. On a straight axis of constant grade, chainage and deviations are an affine map of
//! space, so the path is the parabola d(c) = d₀ + ½κ(c − c_m)² and everything has a closed
//! form, computed here from the simulator's truth (never from the code under test):
//!
//! - prognosis straight ahead: the chord extended, d_h + (d_h − d_t)·a/L;
//! - after the manoeuvre it falls short of where the curving head will be by ½κ·a_c(a_c + Λ)
//!   (a_c, Λ the chainage lengths of the advance and of the shield);
//! - the trend (last N cycles) finds κ and its prognosis follows the parabola;
//! - the correction curve's first arc is the root of κ²S² + κ(4d₀ + 2d₀'S) − d₀'² = 0 of the
//!   true d₀, d₀'.
//!
//! The run's estimates differ from the truth by the measurement noise: every comparison allows
//! 5 of the run's own a-priori σ.

use shieldpose::design_axis::DesignAxis;
use shieldpose::pipeline::{steering_csv, Outcome, Pipeline};
use shieldpose::simulate::{
    design_axis, manoeuvre_start_chainage, simulate_to_strings, Manoeuvre, SimConfig,
};

const KAPPA: [f64; 2] = [2e-3, -1e-3];
const OFFSET: [f64; 2] = [0.030, -0.020];

fn config() -> SimConfig {
    SimConfig {
        cycles: 330,
        seed: 13,
        spikes: 0.0,
        manoeuvre: Some(Manoeuvre {
            at_cycle: 101,
            offset_mm: [OFFSET[0] * 1e3, OFFSET[1] * 1e3],
            mm_per_m_per_m: [KAPPA[0] * 1e3, KAPPA[1] * 1e3],
        }),
        ..SimConfig::default()
    }
}

/// The straight axis' affine frame: chainage, hdev, vdev (m) of a point.
struct Frame {
    p0: [f64; 3],
    sta0: f64,
    t: [f64; 2],
    grade: f64,
}

impl Frame {
    fn of(cfg: &SimConfig) -> Frame {
        let ax = design_axis(cfg).expect("axis");
        let sta0 = 2000.0;
        let p = ax.alignment.point_at(sta0);
        let q = ax.alignment.point_at(sta0 + 20.0);
        let pr = ax.profile.as_ref().expect("profile");
        let (z0, z1) = (pr.elevation(sta0), pr.elevation(sta0 + 20.0));
        // The axis is one line: its direction from two of its points.
        let t = [(q.x - p.x) / 20.0, (q.y - p.y) / 20.0];
        assert!((t[0].hypot(t[1]) - 1.0).abs() < 1e-12);
        Frame {
            p0: [p.x, p.y, z0],
            sta0,
            t,
            grade: (z1 - z0) / 20.0,
        }
    }
    fn locate(&self, q: [f64; 3]) -> (f64, f64, f64) {
        let d = [q[0] - self.p0[0], q[1] - self.p0[1]];
        let along = d[0] * self.t[0] + d[1] * self.t[1];
        // Right of the direction (x north, y east): (−t_y, t_x).
        let right = -d[0] * self.t[1] + d[1] * self.t[0];
        let z = self.p0[2] + self.grade * along;
        (self.sta0 + along, right, q[2] - z)
    }
}

fn path(c: f64, c_m: f64) -> [f64; 2] {
    let s = (c - c_m).max(0.0);
    [0, 1].map(|i| OFFSET[i] + 0.5 * KAPPA[i] * s * s)
}

struct Row(Vec<String>);

fn parse(text: &str) -> (Vec<String>, Vec<Row>) {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let head = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| Row(x.unwrap().iter().map(String::from).collect()))
        .collect();
    (head, rows)
}

fn get(head: &[String], r: &Row, name: &str) -> Option<f64> {
    let i = head.iter().position(|h| h == name).expect(name);
    let v = &r.0[i];
    (!v.is_empty()).then(|| v.parse().unwrap())
}

#[test]
fn manoeuvre_prognosis_trend_and_correction_follow_the_closed_forms() {
    let cfg = config();
    let drive = simulate_to_strings(&cfg).unwrap();
    let frame = Frame::of(&cfg);
    let mut project: serde_json::Value = serde_json::from_str(&drive.project).unwrap();
    project["steering"] = serde_json::json!({"trend_cycles": 40});
    let mut p = Pipeline::from_project_json(&project.to_string(), "ts.csv", "incl.csv").unwrap();
    let axis_xml = drive.axis.clone().unwrap();
    p.set_design_axis(DesignAxis::parse(axis_xml.as_bytes(), "axis.xml", None).unwrap())
        .unwrap();
    p.push_total_station(drive.ts.as_bytes()).unwrap();
    p.end_total_station().unwrap();
    p.push_inclinometer(drive.incl.as_bytes()).unwrap();
    let out = p.finish().unwrap();
    let axis = DesignAxis::parse(axis_xml.as_bytes(), "axis.xml", None).unwrap();
    let params = out.project.steering;
    assert_eq!((params.ring_length_m, params.ahead_rings), (1.5, 5));
    let (sh, srows) = parse(&steering_csv(&out.cycles, &axis, &params));
    let (th, trows) = parse(&drive.truth);

    // The truth: the simulator's tail and head lie on the parabola.
    let c_m = manoeuvre_start_chainage(&cfg, 0.0);
    let mut truth = Vec::new();
    for r in &trows {
        let v = |n: &str| get(&th, r, n).unwrap();
        let tail = [v("tail_x"), v("tail_y"), v("tail_z")];
        let head = [v("head_x"), v("head_y"), v("head_z")];
        let len = ((0..3).map(|i| (head[i] - tail[i]).powi(2)).sum::<f64>()).sqrt();
        truth.push((frame.locate(tail), frame.locate(head), len));
    }
    // The head's chainage at the manoeuvre's cycle; the shield is rigid.
    let c_m = c_m + truth[0].2;
    assert!(truth.iter().all(|t| (t.2 - truth[0].2).abs() < 1e-9));
    for ((ct, ht, vt), (ch, hh, vh), _) in &truth {
        for (c, h, v) in [(ct, ht, vt), (ch, hh, vh)] {
            let d = path(*c, c_m);
            assert!(
                (h - d[0]).abs() < 1e-6 && (v - d[1]).abs() < 1e-6,
                "{c}: {h} {v} {d:?}"
            );
        }
    }

    let solved: Vec<(usize, &shieldpose::pipeline::Solved)> = out
        .cycles
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match &c.outcome {
            Outcome::Solved(s) => Some((i, s.as_ref())),
            Outcome::Error(_) => None,
        })
        .collect();
    assert!(solved.len() >= 320, "{} solved", solved.len());
    assert_eq!(srows.len(), 5 * solved.len());

    let (mut n_before, mut n_after, mut n_trend, mut n_corr, mut n_outside) = (0, 0, 0, 0, 0);
    let mut norm_sq = 0.0;
    for (row_k, r) in srows.iter().enumerate() {
        let (i, s) = solved[row_k / 5];
        let ((ct, _, _), (ch, _, _), len) = truth[i];
        let a = get(&sh, r, "ahead_m").unwrap();
        let lam = ch - ct; // the shield's chainage length
        let dt = path(ct, c_m);
        let dh = path(ch, c_m);
        // Prognosis straight ahead: the chord extended (exact on this axis).
        let pred = [0, 1].map(|j| dh[j] + (dh[j] - dt[j]) * a / len);
        let a_c = a * lam / len;
        let Some(hd) = get(&sh, r, "hdev_head_mm") else {
            // Outside the axis: only beyond its end (5 m after the last head).
            assert!(ch + a_c > axis.end_chainage() - 1e-6, "cycle {i} a {a}");
            n_outside += 1;
            continue;
        };
        let got = [hd, get(&sh, r, "vdev_head_mm").unwrap()];
        let sd = [
            get(&sh, r, "sd_hdev_head_mm").unwrap(),
            get(&sh, r, "sd_vdev_head_mm").unwrap(),
        ];
        for j in 0..2 {
            let e = got[j] - pred[j] * 1e3;
            assert!(
                e.abs() < 5.0 * sd[j],
                "cycle {i} a {a}: {} vs {}",
                got[j],
                pred[j] * 1e3
            );
            norm_sq += (e / sd[j]).powi(2);
        }
        if ch + a_c < c_m {
            // Parallel and staying so: the prognosis is the constant offset.
            n_before += 1;
            for j in 0..2 {
                assert!((pred[j] - OFFSET[j]).abs() < 1e-9);
            }
        }
        if ct > c_m {
            // The whole shield on the curve: straight ahead misses the curving head by
            // ½κ·a_c(a_c + Λ).
            n_after += 1;
            let future = path(ch + a_c, c_m);
            for j in 0..2 {
                let miss = 0.5 * KAPPA[j] * a_c * (a_c + lam);
                let e = (future[j] - got[j] * 1e-3) - miss;
                assert!(e.abs() * 1e3 < 5.0 * sd[j], "cycle {i} a {a}: miss {e}");
            }
            // The trend window (40 cycles, 3 m) entirely on the curve: κ and the parabola.
            if ct - 40.0 * 0.075 > c_m {
                n_trend += 1;
                let kh = get(&sh, r, "trend_kappa_h_per_m").unwrap();
                let kv = get(&sh, r, "trend_kappa_v_per_m").unwrap();
                assert!((kh - KAPPA[0]).abs() < 0.15 * KAPPA[0].abs(), "κh {kh}");
                assert!((kv - KAPPA[1]).abs() < 0.3 * KAPPA[1].abs(), "κv {kv}");
                let th = get(&sh, r, "trend_hdev_head_mm").unwrap();
                let sdt = get(&sh, r, "sd_trend_hdev_head_mm").unwrap();
                assert!(
                    (th - future[0] * 1e3).abs() < 5.0 * sdt,
                    "cycle {i} a {a}: trend {th} vs {}",
                    future[0] * 1e3
                );
            }
        }
        // The correction curve (no limits: the gentlest two arcs rejoining in 5 rings).
        if a == 1.5 {
            n_corr += 1;
            let target = 7.5;
            let d0 = dh;
            let d0p = [0, 1].map(|j| (dh[j] - dt[j]) / lam);
            let kappa = |d0: f64, d0p: f64| {
                let (qa, qb, qc) = (target * target, 4.0 * d0 + 2.0 * d0p * target, -d0p * d0p);
                let disc = (qb * qb - 4.0 * qa * qc).sqrt();
                let r1 = (-qb + disc) / (2.0 * qa);
                let r2 = (-qb - disc) / (2.0 * qa);
                if r1.abs() >= r2.abs() {
                    r1
                } else {
                    r2
                }
            };
            let sd_head = s.design_axis.unwrap().head.unwrap();
            let sd_tail = s.design_axis.unwrap().tail.unwrap();
            for (j, (name, sd0, sdt)) in [
                ("kappa_h_per_m", sd_head.sd_hdev_mm, sd_tail.sd_hdev_mm),
                (
                    "kappa_v_per_m",
                    sd_head.sd_vdev_mm.unwrap(),
                    sd_tail.sd_vdev_mm.unwrap(),
                ),
            ]
            .into_iter()
            .enumerate()
            {
                let want = kappa(d0[j], d0p[j]);
                let got = get(&sh, r, name).unwrap();
                // The noise of d₀ and d₀' (σ(d₀') ≤ (σ_h + σ_t)/Λ), through the closed form.
                let (s0, s1) = (sd0 * 1e-3, (sd0 + sdt) * 1e-3 / lam);
                let dk0 = (kappa(d0[j] + s0, d0p[j]) - kappa(d0[j] - s0, d0p[j])).abs() / 2.0;
                let dk1 = (kappa(d0[j], d0p[j] + s1) - kappa(d0[j], d0p[j] - s1)).abs() / 2.0;
                assert!(
                    (got - want).abs() < 5.0 * (dk0 + dk1),
                    "cycle {i} {name}: {got} vs {want} (±{})",
                    dk0 + dk1
                );
            }
        }
    }
    assert!(n_before >= 100 && n_after >= 200 && n_trend >= 100 && n_corr >= 320);
    // The run's σ is the right size: the normalised errors' RMS is near 1.
    assert!(n_outside < 5 * 40, "{n_outside} rows outside the axis");
    let rms = (norm_sq / (2 * (srows.len() - n_outside)) as f64).sqrt();
    assert!((0.3..2.0).contains(&rms), "RMS of normalised errors {rms}");
}

#[test]
fn simulate_cli_writes_the_manoeuvre() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("steering_sim_cli");
    let _ = std::fs::remove_dir_all(&dir);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_shieldpose"))
        .args([
            "simulate", "--cycles", "330", "--seed", "13", "--spikes", "0",
        ])
        .args([
            "--manoeuvre-at-cycle",
            "101",
            "--manoeuvre-offset-mm",
            "30,-20",
        ])
        .args(["--manoeuvre-mm-per-m", "2,-1", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let drive = simulate_to_strings(&config()).unwrap();
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    assert_eq!(read("truth.csv"), drive.truth);
    assert_eq!(read("axis.xml"), drive.axis.unwrap());
    // A manoeuvre at a cycle the drive lacks is refused.
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_shieldpose"))
        .args([
            "simulate",
            "--cycles",
            "50",
            "--manoeuvre-at-cycle",
            "51",
            "--out",
        ])
        .arg(dir.join("bad"))
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--manoeuvre-at-cycle"));
}
