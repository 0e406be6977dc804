//! `shieldpose solve --design-axis A --steering S.csv --rings R.csv --ring-table T.csv` on the
//! shared design-axis drive: every steering row recomputed here from the run's own tail, head
//! and covariance (JSON export) by formats.md 1.1 "Steering CSV" (advance along u, locate on
//! the axis, the Jacobian written out by hand); the ring table against an assignment of the
//! results rows done here; usage and input errors.

mod common;

use common::{col, table};

use serde_json::Value;
use shieldpose::design_axis::DesignAxis;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn drive() -> PathBuf {
    common::shared().join("drives").join("design_axis")
}

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("steering_cli_{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn solve(dir: &Path, project: &Path, extra: &[&str]) -> Output {
    let d = drive();
    Command::new(env!("CARGO_BIN_EXE_shieldpose"))
        .arg("solve")
        .arg("--project")
        .arg(project)
        .arg("--total-station")
        .arg(d.join("ts.csv"))
        .arg("--inclinometer")
        .arg(d.join("incl.csv"))
        .arg("--out")
        .arg(dir.join("results.csv"))
        .args(extra)
        .output()
        .expect("run shieldpose")
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: '{s}'"))
}

fn v3(v: &Value) -> [f64; 3] {
    [0, 1, 2].map(|i| v[i].as_f64().unwrap())
}

#[allow(clippy::needless_range_loop)]
/// head' (or tail') = p + a·u and its covariance J D Jᵀ, J = [−(a/L)P, I+(a/L)P] for the head
/// and [I−(a/L)P, (a/L)P] for the tail, P = I − uuᵀ (formats.md), written out with arrays.
fn advanced(
    t: [f64; 3],
    h: [f64; 3],
    d: &[[f64; 6]; 6],
    a: f64,
    head: bool,
) -> ([f64; 3], [[f64; 3]; 3]) {
    let diff = [h[0] - t[0], h[1] - t[1], h[2] - t[2]];
    let l = (diff[0].powi(2) + diff[1].powi(2) + diff[2].powi(2)).sqrt();
    let u = diff.map(|x| x / l);
    let p = |i: usize, j: usize| f64::from(u8::from(i == j)) - u[i] * u[j];
    let id = |i: usize, j: usize| f64::from(u8::from(i == j));
    let f = a / l;
    let mut j = [[0.0; 6]; 3];
    for r in 0..3 {
        for c in 0..3 {
            if head {
                j[r][c] = -f * p(r, c);
                j[r][c + 3] = id(r, c) + f * p(r, c);
            } else {
                j[r][c] = id(r, c) - f * p(r, c);
                j[r][c + 3] = f * p(r, c);
            }
        }
    }
    let mut cov = [[0.0; 3]; 3];
    for r in 0..3 {
        for s in 0..3 {
            for k in 0..6 {
                for m in 0..6 {
                    cov[r][s] += j[r][k] * d[k][m] * j[s][m];
                }
            }
        }
    }
    let from = if head { h } else { t };
    ([0, 1, 2].map(|i| from[i] + a * u[i]), cov)
}

/// The axis' vdev and its gradient as `Option`s, whether the axis gives them as `f64`/arrays
/// or as `Option`s (profile coverage).
trait Opt<T> {
    fn opt(self) -> Option<T>;
}
impl Opt<f64> for f64 {
    fn opt(self) -> Option<f64> {
        Some(self)
    }
}
impl Opt<[f64; 3]> for [f64; 3] {
    fn opt(self) -> Option<[f64; 3]> {
        Some(self)
    }
}
impl<T> Opt<T> for Option<T> {
    fn opt(self) -> Option<T> {
        self
    }
}

fn sigma(g: &[f64; 3], c: &[[f64; 3]; 3]) -> f64 {
    let mut v = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            v += g[i] * c[i][j] * g[j];
        }
    }
    v.sqrt()
}

fn close(what: &str, got: &str, want: Option<f64>, tol: f64) {
    match want {
        None => assert_eq!(got, "", "{what}: must be empty"),
        Some(w) => {
            let g = num(got);
            assert!((g - w).abs() <= tol, "{what}: got {g}, want {w}");
        }
    }
}

#[test]
fn steering_csv_on_the_design_axis_drive() {
    let dir = tmp("drive");
    let d = drive();
    let steer = dir.join("steer.csv");
    let json = dir.join("all.json");
    let out = solve(
        &dir,
        &d.join("project.json"),
        &[
            "--design-axis",
            d.join("axis.xml").to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
            "--steering",
            steer.to_str().unwrap(),
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let axis_bytes = std::fs::read(d.join("axis.xml")).unwrap();
    let axis = DesignAxis::parse(&axis_bytes, "axis.xml", None).unwrap();
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let solved: Vec<&Value> = doc["cycles"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c.get("solved").is_some_and(|s| !s.is_null()))
        .collect();
    assert!(solved.len() >= 50, "{} solved cycles", solved.len());

    let (head, rows) = table(&steer);
    let spec = "cycle,ahead_m,chainage_tail_m,hdev_tail_mm,vdev_tail_mm,chainage_head_m,hdev_head_mm,vdev_head_mm,sd_hdev_head_mm,sd_vdev_head_mm";
    assert_eq!(head[..10].join(","), spec);
    assert_eq!(
        rows.len(),
        5 * solved.len(),
        "a row per solved cycle and ring ahead"
    );
    let c = |n: &str| col(&head, n);
    let mut outside = 0;
    for (i, row) in rows.iter().enumerate() {
        let cyc = solved[i / 5];
        let k = (i % 5 + 1) as f64;
        assert_eq!(row[0], cyc["cycle"].as_str().unwrap());
        let a = 1.5 * k;
        assert!((num(&row[1]) - a).abs() < 1e-12);
        let s = &cyc["solved"];
        let (t, h) = (v3(&s["tail_m"]), v3(&s["head_m"]));
        let dm: [[f64; 6]; 6] = [0, 1, 2, 3, 4, 5]
            .map(|r| [0, 1, 2, 3, 4, 5].map(|q| s["D_tail_head_m2"][r][q].as_f64().unwrap()));
        for (is_head, ch, hd, vd, sdh, sdv) in [
            (
                false,
                "chainage_tail_m",
                "hdev_tail_mm",
                "vdev_tail_mm",
                "sd_hdev_tail_mm",
                "sd_vdev_tail_mm",
            ),
            (
                true,
                "chainage_head_m",
                "hdev_head_mm",
                "vdev_head_mm",
                "sd_hdev_head_mm",
                "sd_vdev_head_mm",
            ),
        ] {
            let (p, cov) = advanced(t, h, &dm, a, is_head);
            let at = axis.project(p);
            outside += usize::from(at.is_none());
            let what = format!("row {i} {ch}");
            close(&what, &row[c(ch)], at.map(|x| x.chainage), 1e-9);
            close(&what, &row[c(hd)], at.map(|x| x.hdev_m * 1e3), 1e-7);
            close(
                &what,
                &row[c(vd)],
                at.and_then(|x| x.vdev_m.opt()).map(|v| v * 1e3),
                1e-7,
            );
            close(
                &what,
                &row[c(sdh)],
                at.map(|x| sigma(&x.grad_hdev, &cov) * 1e3),
                1e-9,
            );
            close(
                &what,
                &row[c(sdv)],
                at.and_then(|x| x.grad_vdev.opt())
                    .map(|g| sigma(&g, &cov) * 1e3),
                1e-9,
            );
        }
        // The correction curve: zero once rejoined, the steering within the curve's curvature.
        let rejoin = num(&row[c("rejoin_m")]);
        if a >= rejoin {
            assert_eq!(num(&row[c("corr_hdev_head_mm")]), 0.0);
        }
        let kh = num(&row[c("kappa_h_per_m")]);
        assert!(num(&row[c("steer_h_mm_per_m")]).abs() <= kh.abs() * 1e3 * (1.0 + 1e-9));
        assert!(["0", "1"].contains(&row[c("feasible")].as_str()));
        // Without limits the curve rejoins within the default 5 rings.
        assert_eq!(row[c("feasible")], "1");
        assert!((rejoin - 7.5).abs() < 1e-12);
    }
    // Every prediction of this drive lies on the axis (the empty case: tests/steering.rs).
    assert_eq!(outside, 0);
}

#[test]
fn project_steering_keys_and_ring_table() {
    let dir = tmp("rings");
    let d = drive();
    let mut project: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("project.json")).unwrap()).unwrap();
    project["steering"] = serde_json::json!({"ring_length_m": 1.2, "ahead_rings": 3, "max_mm_per_m": 2.0, "trend_cycles": 4});
    let pj = dir.join("project.json");
    std::fs::write(&pj, project.to_string()).unwrap();
    // Rings every 1.2 m from 2004.0 m (the first drive cycles' tails are near 2006 m).
    let mut rings = String::from("ring;chainage_m\n# ring numbers as built\n");
    for k in 0..200 {
        rings.push_str(&format!(
            "R{};{}\n",
            100 + k,
            format!("{}", 2004.0 + 1.2 * k as f64).replace('.', ",")
        ));
    }
    let rings_path = dir.join("rings.csv");
    std::fs::write(&rings_path, &rings).unwrap();
    let (steer, ring_table) = (dir.join("steer.csv"), dir.join("rings_out.csv"));
    let out = solve(
        &dir,
        &pj,
        &[
            "--design-axis",
            d.join("axis.xml").to_str().unwrap(),
            "--steering",
            steer.to_str().unwrap(),
            "--rings",
            rings_path.to_str().unwrap(),
            "--ring-table",
            ring_table.to_str().unwrap(),
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (sh, srows) = table(&steer);
    let (rh, rrows) = table(&dir.join("results.csv"));
    let solved: Vec<&Vec<String>> = rrows
        .iter()
        .filter(|r| !r[2].starts_with("error"))
        .collect();
    assert_eq!(srows.len(), 3 * solved.len());
    let ahead: Vec<f64> = srows
        .iter()
        .take(3)
        .map(|r| num(&r[col(&sh, "ahead_m")]))
        .collect();
    assert_eq!(ahead, [1.2, 2.4, 3.6]);
    // The trend: none for the first cycle (one cycle in the window), then present, with a σ
    // at least the no-trend one.
    for (i, r) in srows.iter().enumerate() {
        let tr = r[col(&sh, "trend_hdev_head_mm")].as_str();
        if i < 3 {
            assert_eq!(tr, "", "row {i}");
        } else {
            assert!(!tr.is_empty(), "row {i}");
            let sd = num(&r[col(&sh, "sd_trend_hdev_head_mm")]);
            assert!(sd >= num(&r[col(&sh, "sd_hdev_head_mm")]));
        }
    }
    // max 2 mm/m per m: no steering beyond it.
    for r in &srows {
        for k in ["kappa_h_per_m", "kappa_v_per_m"] {
            let v = r[col(&sh, k)].as_str();
            if !v.is_empty() {
                assert!(num(v).abs() <= 2e-3 * (1.0 + 1e-12), "{k} {v}");
            }
        }
    }

    // The ring table: ring k holds the cycles whose tail chainage is in (c_{k-1}, c_k].
    let (th, trows) = table(&ring_table);
    assert_eq!(trows.len(), 200);
    let ch = col(&rh, "chainage_tail_m");
    let mut total = 0;
    for (k, r) in trows.iter().enumerate() {
        let c_k = 2004.0 + 1.2 * k as f64;
        let lo = c_k - 1.2;
        assert_eq!(r[0], format!("R{}", 100 + k));
        assert!((num(&r[col(&th, "chainage_m")]) - c_k).abs() < 1e-9);
        let mine: Vec<&&Vec<String>> = solved
            .iter()
            .filter(|x| !x[ch].is_empty() && num(&x[ch]) > lo && num(&x[ch]) <= c_k)
            .collect();
        assert_eq!(
            num(&r[col(&th, "cycles")]) as usize,
            mine.len(),
            "ring {}",
            r[0]
        );
        total += mine.len();
        if let Some(last) = mine.last() {
            assert_eq!(r[col(&th, "last_cycle")], last[0]);
            assert_eq!(r[col(&th, "first_cycle")], mine[0][0]);
            for name in ["hdev_tail_mm", "vdev_head_mm", "chainage_head_m"] {
                assert_eq!(r[col(&th, name)], last[col(&rh, name)], "{name}");
            }
            let mut pitch: Vec<f64> = mine
                .iter()
                .map(|x| num(&x[col(&rh, "pitch_deg")]))
                .collect();
            pitch.sort_by(f64::total_cmp);
            let n = pitch.len();
            let med = if n % 2 == 1 {
                pitch[n / 2]
            } else {
                0.5 * (pitch[n / 2 - 1] + pitch[n / 2])
            };
            assert!((num(&r[col(&th, "pitch_deg")]) - med).abs() < 1e-12);
            let alarms = mine.iter().filter(|x| x[col(&rh, "alarm")] == "1").count();
            assert_eq!(num(&r[col(&th, "alarms")]) as usize, alarms);
            // The prognosis at the ring is the last cycle's at the horizon (3 rings).
            let row = srows
                .iter()
                .find(|s| s[0] == last[0] && num(&s[1]) == 3.6)
                .unwrap();
            assert_eq!(
                r[col(&th, "prog_hdev_head_mm")],
                row[col(&sh, "hdev_head_mm")]
            );
            // and its correction curve the last cycle's (computed for that cycle only, when the
            // table is read: the same text as the steering CSV's, computed for every cycle)
            assert_eq!(r[col(&th, "rejoin_m")], row[col(&sh, "rejoin_m")]);
            assert_eq!(
                r[col(&th, "prog_vdev_head_mm")],
                row[col(&sh, "vdev_head_mm")]
            );
        } else {
            assert_eq!(r[col(&th, "pitch_deg")], "");
        }
    }
    assert!(total >= 50, "{total} cycles in rings");
}

#[test]
fn usage_and_input_errors() {
    let dir = tmp("errors");
    let d = drive();
    let steer = dir.join("steer.csv");
    // --steering needs --design-axis: a usage error, nothing written.
    let out = solve(
        &dir,
        &d.join("project.json"),
        &["--steering", steer.to_str().unwrap()],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--design-axis"));
    assert!(!steer.exists() && !dir.join("results.csv").exists());
    // A bad rings file stops the run with PATH:LINE:COLUMN: REASON before anything is written.
    let rings = dir.join("rings.csv");
    std::fs::write(&rings, "ring,chainage_m\n1,2004\n2,abc\n").unwrap();
    let table = dir.join("t.csv");
    let out = solve(
        &dir,
        &d.join("project.json"),
        &[
            "--design-axis",
            d.join("axis.xml").to_str().unwrap(),
            "--rings",
            rings.to_str().unwrap(),
            "--ring-table",
            table.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!(
            "{}:3:chainage_m: unparsable number 'abc'",
            rings.display()
        )),
        "{err}"
    );
    assert!(!table.exists() && !dir.join("results.csv").exists());
    // The steering CSV is one of the run's planned outputs: naming another output is refused.
    let same = dir.join("results.csv");
    let out = solve(
        &dir,
        &d.join("project.json"),
        &[
            "--design-axis",
            d.join("axis.xml").to_str().unwrap(),
            "--steering",
            same.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(!same.exists());
    // A steering key out of range names its key path.
    let mut project: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("project.json")).unwrap()).unwrap();
    project["steering"] = serde_json::json!({"ring_length_m": -1.5});
    let pj = dir.join("project.json");
    std::fs::write(&pj, project.to_string()).unwrap();
    let out = solve(&dir, &pj, &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("steering.ring_length_m"));
}
