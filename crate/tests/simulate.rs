//! Simulated drives (`shieldpose::simulate`) solved through the library pipeline: the solution
//! agrees with the truth within its a-priori σ, the planted events come out with the right
//! status, and the planted bad rows are rejected with the right column and counted.

use shieldpose::pipeline::{Outcome, Output, Pipeline};
use shieldpose::simulate::{
    simulate_to_strings, BadRow, Drive, Event, SimConfig, SimFile, SimFormat, SimTime,
};
use std::collections::HashMap;

fn solve(d: &Drive, chunk: usize) -> Output {
    let mut p = Pipeline::from_project_json(&d.project, "ts.csv", "incl.csv").expect("project");
    p.push_total_station(d.ts.as_bytes()).unwrap();
    p.end_total_station().unwrap();
    for c in d.incl.as_bytes().chunks(chunk) {
        p.push_inclinometer(c).unwrap();
    }
    p.finish().unwrap()
}

/// truth.csv by cycle id: tail xyz, head xyz.
fn truth(d: &Drive) -> HashMap<String, [f64; 6]> {
    let mut r = csv::Reader::from_reader(d.truth.as_bytes());
    assert_eq!(
        r.headers().unwrap().iter().collect::<Vec<_>>()[..12],
        shieldpose::simulate::TRUTH_COLUMNS[..12]
    );
    r.records()
        .map(|x| {
            let x = x.unwrap();
            (
                x[1].to_string(),
                std::array::from_fn(|i| x[3 + i].parse().unwrap()),
            )
        })
        .collect()
}

fn check(cfg: &SimConfig) {
    let d = simulate_to_strings(cfg).unwrap();
    let out = solve(&d, 64 * 1024 + 7);
    let s = &d.summary;
    let names = &s.prism_names;
    let truth = truth(&d);
    assert_eq!(
        out.cycles.len(),
        cfg.cycles,
        "every simulated cycle is a cycle"
    );
    let events: HashMap<String, Event> =
        s.events.iter().map(|(k, e)| (k.to_string(), *e)).collect();

    // Statistics against the truth over the `ok` cycles.
    let (mut sum2, mut n) = (0.0, 0usize);
    let mut chance_exclusions = 0;
    for c in &out.cycles {
        let ev = events.get(&c.cycle).copied().unwrap_or(Event::None);
        let Outcome::Solved(sol) = &c.outcome else {
            panic!("cycle {}: {}", c.cycle, c.status)
        };
        match ev {
            Event::Blunder { prism } => {
                assert_eq!(sol.status, "prism-excluded", "cycle {}", c.cycle);
                assert_eq!(
                    sol.excluded,
                    vec![names[prism].clone()],
                    "cycle {}: the blundered prism",
                    c.cycle
                );
            }
            Event::NoInclinometer => {
                assert_eq!(
                    (sol.status, c.incl_samples, sol.incl_rejected),
                    ("prisms-only", 0, None),
                    "cycle {}",
                    c.cycle
                );
                assert_eq!(sol.redundancy, 3 * cfg.prisms - 6);
            }
            Event::MissingPrism { prism } => {
                assert_eq!(c.prisms, cfg.prisms - 1, "cycle {}", c.cycle);
                assert!(sol
                    .residuals
                    .iter()
                    .all(|r| !r.observation.starts_with(&format!("{}.", names[prism]))));
                assert!(sol.status == "ok" || sol.status == "prism-excluded");
            }
            Event::None => {
                assert_eq!(c.prisms, cfg.prisms);
                assert!(
                    c.incl_samples >= 50,
                    "cycle {}: {} samples",
                    c.cycle,
                    c.incl_samples
                );
                if sol.status == "prism-excluded" {
                    chance_exclusions += 1;
                } else {
                    assert_eq!(sol.status, "ok", "cycle {}", c.cycle);
                }
            }
        }
        if sol.status == "ok" {
            let t = truth[&c.cycle];
            let got = [sol.tail_m, sol.head_m].concat();
            for i in 0..6 {
                let z = (got[i] - t[i]) * 1e3 / sol.sd_mm[i];
                sum2 += z * z;
                n += 1;
            }
        }
    }
    let rms = (sum2 / n as f64).sqrt();
    eprintln!("{} cycles, {} ok coordinates, RMS (solved - truth)/sd = {rms:.3}, {chance_exclusions} chance exclusions", cfg.cycles, n);
    assert!(rms < 1.5 && rms > 0.5, "RMS of (solved - truth)/sd = {rms}");
    assert!(
        chance_exclusions * 20 <= cfg.cycles,
        "too many chance exclusions: {chance_exclusions}"
    );

    // Bad rows: right file, line and column; counts reconcile.
    let mut want: Vec<(SimFile, u64, &str, BadRow)> = s
        .bad_rows
        .iter()
        .map(|b| (b.kind.file(), b.line, b.kind.column(), b.kind))
        .collect();
    want.sort_by_key(|w| (w.0 == SimFile::Inclinometer, w.1));
    let got: Vec<(SimFile, u64, &str, String)> = [
        (SimFile::TotalStation, &out.total_station),
        (SimFile::Inclinometer, &out.inclinometer),
    ]
    .into_iter()
    .flat_map(|(f, fs)| {
        fs.rejections
            .iter()
            .map(move |r| (f, r.line, r.column.as_str(), r.reason.to_string()))
    })
    .collect();
    assert_eq!(got.len(), want.len(), "rejections: {got:?}");
    for (g, w) in got.iter().zip(&want) {
        assert_eq!((g.0, g.1, g.2), (w.0, w.1, w.2));
        let reason = match w.3 {
            BadRow::UnknownPrism => "unknown prism 'P9'",
            BadRow::NaN => "non-finite value 'NaN'",
            BadRow::TimeBackwards => "is earlier than the previous accepted row",
        };
        assert!(g.3.contains(reason), "{g:?}");
    }
    let (ts, incl) = (&out.total_station, &out.inclinometer);
    assert_eq!((ts.rows_read, incl.rows_read), (s.ts_rows, s.incl_rows));
    assert_eq!(ts.rows_read, ts.accepted + ts.rejected);
    assert_eq!(incl.rows_read, incl.accepted + incl.rejected);
    let bad_ts = s
        .bad_rows
        .iter()
        .filter(|b| b.kind.file() == SimFile::TotalStation)
        .count();
    assert_eq!(
        (ts.rejected, incl.rejected),
        (bad_ts, s.bad_rows.len() - bad_ts)
    );
    assert_eq!(incl.outside_any_cycle, Some(s.incl_outside));
    let in_cycles: usize = out.cycles.iter().map(|c| c.incl_samples).sum();
    assert_eq!(
        in_cycles + s.incl_outside,
        incl.accepted,
        "every accepted sample is in one cycle or outside"
    );
}

#[test]
fn paper_like_drive() {
    check(&SimConfig {
        cycles: 200,
        seed: 7,
        blunders: 6,
        bad_rows: 9,
        dropouts: 0.05,
        ..SimConfig::default()
    });
}

#[test]
fn semicolon_numeric_four_prisms() {
    check(&SimConfig {
        cycles: 120,
        seed: 11,
        prisms: 4,
        rate_hz: 5.0,
        blunders: 4,
        bad_rows: 6,
        dropouts: 0.05,
        format: SimFormat::SemicolonDecimalComma,
        time: SimTime::Numeric,
        ..SimConfig::default()
    });
}

#[test]
fn polar_tab_drive_with_station_moves() {
    // 2500 cycles move the shield 187 m: the station is set up anew at least once.
    let cfg = SimConfig {
        cycles: 2500,
        seed: 3,
        polar: true,
        format: SimFormat::Tab,
        blunders: 10,
        bad_rows: 6,
        dropouts: 0.01,
        ..SimConfig::default()
    };
    let d = simulate_to_strings(&cfg).unwrap();
    let stations: std::collections::HashSet<&str> =
        d.ts.lines()
            .skip(2)
            .map(|l| l.splitn(6, '\t').nth(5).unwrap_or(""))
            .collect();
    assert!(stations.len() >= 2, "station set-ups: {}", stations.len());
    check(&cfg);
}

#[test]
fn same_seed_same_files_and_chunking_does_not_matter() {
    let cfg = SimConfig {
        cycles: 30,
        blunders: 1,
        bad_rows: 3,
        dropouts: 0.1,
        ..SimConfig::default()
    };
    let a = simulate_to_strings(&cfg).unwrap();
    assert_eq!(a.ts, simulate_to_strings(&cfg).unwrap().ts);
    assert_eq!(
        solve(&a, 1 << 20).results_csv(),
        solve(&a, 333).results_csv()
    );
}

#[test]
fn cli_simulate_then_solve() {
    let bin = env!("CARGO_BIN_EXE_shieldpose");
    let dir = std::env::temp_dir().join(format!("shieldpose-sim-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let st = std::process::Command::new(bin)
        .args([
            "simulate",
            "--cycles",
            "25",
            "--seed",
            "9",
            "--blunders",
            "1",
            "--bad-rows",
            "3",
            "--dropouts",
            "0.1",
        ])
        .args([
            "--format",
            "semicolon-decimal-comma",
            "--time",
            "numeric",
            "--polar",
            "--rate-hz",
            "5",
            "--out",
        ])
        .arg(&dir)
        .status()
        .unwrap();
    assert!(st.success());
    for f in ["project.json", "ts.csv", "incl.csv", "truth.csv"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let ts = std::fs::read_to_string(dir.join("ts.csv")).unwrap();
    assert_eq!(
        ts.lines().nth(1),
        Some("time;point;x;y;z;station_x;station_y;station_z")
    );
    assert!(ts.lines().nth(2).unwrap().contains(','), "decimal comma");
    let out = std::process::Command::new(bin)
        .current_dir(&dir)
        .args([
            "solve",
            "--project",
            "project.json",
            "--total-station",
            "ts.csv",
            "--inclinometer",
            "incl.csv",
        ])
        .args(["--out", "results.csv", "--report", "report.html"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        err.lines()
            .filter(|l| l.starts_with("ts.csv:") || l.starts_with("incl.csv:"))
            .count(),
        3 + 2,
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("results.csv"))
            .unwrap()
            .lines()
            .count(),
        26
    );
    assert!(std::fs::read_to_string(dir.join("report.html"))
        .unwrap()
        .contains("<svg "));
    // Bad options are a clear error with exit status 2.
    let st = std::process::Command::new(bin)
        .args(["simulate", "--prisms", "1", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&st.stderr).contains("--prisms"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// truth.csv as rows of named fields, by cycle id.
fn truth_table(d: &Drive) -> HashMap<String, HashMap<String, String>> {
    let mut r = csv::Reader::from_reader(d.truth.as_bytes());
    let head: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|x| {
            let x = x.unwrap();
            (
                x[1].to_string(),
                head.iter()
                    .cloned()
                    .zip(x.iter().map(String::from))
                    .collect(),
            )
        })
        .collect()
}

fn num(row: &HashMap<String, String>, k: &str) -> f64 {
    row[k]
        .parse()
        .unwrap_or_else(|_| panic!("{k}: '{}'", row[k]))
}

#[test]
fn axis_drive_deviations_and_alarms_agree_with_the_truth() {
    use shieldpose::design_axis::DesignAxis;
    let cfg = SimConfig {
        cycles: 400,
        seed: 21,
        blunders: 3,
        dropouts: 0.02,
        ..SimConfig::default()
    };
    assert!(cfg.axis, "the axis is on by default");
    let d = simulate_to_strings(&cfg).unwrap();
    let xml = d.axis.as_deref().expect("axis.xml");
    let project: serde_json::Value = serde_json::from_str(&d.project).unwrap();
    assert_eq!(project["design_axis"]["tolerance_mm"], 50.0);
    let mut want = shieldpose::simulate::TRUTH_COLUMNS[..12].to_vec();
    want.extend(shieldpose::simulate::TRUTH_AXIS_COLUMNS);
    want.push("event");
    assert_eq!(d.truth.lines().next().unwrap(), want.join(","));
    assert!(d.truth.lines().next().unwrap().contains(
        "yaw_deg,true_chainage_tail_m,true_hdev_tail_mm,true_vdev_tail_mm,true_chainage_head_m,true_hdev_head_mm,true_vdev_head_mm,true_alarm"
    ));

    let axis = DesignAxis::parse(xml.as_bytes(), "axis.xml", None).expect("axis.xml parses");
    let truth = truth_table(&d);
    // The truth follows the written axis: its columns are the true tail/head projected onto
    // axis.xml; the tail advances STEP_M a cycle along it; yaw and pitch are the axis azimuth and
    // grade (at the middle of the shield) plus a small wander; the deviations reach about ±60 mm.
    let (mut max_dev, mut max_yaw, mut max_pitch, mut true_alarms) = (0.0f64, 0.0f64, 0.0f64, 0);
    for k in 1..=cfg.cycles {
        let t = &truth[&k.to_string()];
        for w in ["tail", "head"] {
            let xyz: [f64; 3] =
                std::array::from_fn(|i| num(t, &format!("{w}_{}", ["x", "y", "z"][i])));
            let a = axis.project(xyz).expect("inside the axis");
            assert!(
                (a.chainage - num(t, &format!("true_chainage_{w}_m"))).abs() < 1e-8,
                "cycle {k} {w}"
            );
            assert!(
                (a.hdev_m * 1e3 - num(t, &format!("true_hdev_{w}_mm"))).abs() < 1e-6,
                "cycle {k} {w}"
            );
            assert!(
                (a.vdev_m.unwrap() * 1e3 - num(t, &format!("true_vdev_{w}_mm"))).abs() < 1e-6,
                "cycle {k} {w}"
            );
            max_dev = max_dev.max(a.hdev_m.abs()).max(a.vdev_m.unwrap().abs());
        }
        let c = num(t, "true_chainage_tail_m");
        assert!(
            (c - (shieldpose::simulate::AXIS_STA_START
                + shieldpose::simulate::AXIS_MARGIN_M
                + (k - 1) as f64 * shieldpose::simulate::STEP_M))
                .abs()
                < 1e-6
        );
        let (_, _, _, az, g) = axis.evaluate(c + 3.44);
        let dy = (num(t, "yaw_deg") - az.to_degrees() + 180.0).rem_euclid(360.0) - 180.0;
        max_yaw = max_yaw.max(dy.abs());
        max_pitch = max_pitch.max((num(t, "pitch_deg") - g.atan().to_degrees()).abs());
        true_alarms += usize::from(t["true_alarm"] == "1");
    }
    eprintln!("max |dev| {:.1} mm, max |yaw - az| {max_yaw:.3}°, max |pitch - grade| {max_pitch:.3}°, {true_alarms} true alarms", max_dev * 1e3);
    assert!(
        max_dev > 0.045 && max_dev < 0.065,
        "deviations up to about ±60 mm: {max_dev}"
    );
    assert!(
        max_yaw < 0.6 && max_pitch < 0.6,
        "small wander about the axis"
    );
    assert!(
        true_alarms > 10 && true_alarms < cfg.cycles / 2,
        "{true_alarms} true alarms"
    );

    // Solved with the axis through the library pipeline.
    let mut p = Pipeline::from_project_json(&d.project, "ts.csv", "incl.csv").expect("project");
    p.set_design_axis(axis).unwrap();
    p.push_total_station(d.ts.as_bytes()).unwrap();
    p.end_total_station().unwrap();
    p.push_inclinometer(d.incl.as_bytes()).unwrap();
    let out = p.finish().unwrap();
    assert_eq!(out.design_axis.as_ref().map(|a| a.tolerance_mm), Some(50.0));
    let (mut sum2, mut n, mut agree, mut near, mut ok) = (0.0, 0usize, 0, 0, 0);
    for c in &out.cycles {
        let Outcome::Solved(sol) = &c.outcome else {
            panic!("cycle {}: {}", c.cycle, c.status)
        };
        if sol.status != "ok" {
            continue;
        }
        ok += 1;
        let t = &truth[&c.cycle];
        let cols = sol.design_axis.expect("design-axis fields");
        let mut within = false;
        for (w, dev) in [("tail", cols.tail), ("head", cols.head)] {
            let dev = dev.unwrap_or_else(|| panic!("cycle {}: {w} outside the axis", c.cycle));
            assert!(
                (dev.chainage_m - num(t, &format!("true_chainage_{w}_m"))).abs() < 0.01,
                "cycle {} {w} chainage",
                c.cycle
            );
            for (got, sd, tk) in [
                (dev.hdev_mm, dev.sd_hdev_mm, "hdev"),
                (
                    dev.vdev_mm.expect("vdev"),
                    dev.sd_vdev_mm.expect("sd vdev"),
                    "vdev",
                ),
            ] {
                let tv = num(t, &format!("true_{tk}_{w}_mm"));
                let z = (got - tv) / sd;
                sum2 += z * z;
                n += 1;
                within |= (tv.abs() - 50.0).abs() <= 3.0 * sd;
            }
        }
        let alarm = cols.alarm.expect("alarm");
        if alarm == (t["true_alarm"] == "1") {
            agree += 1;
        } else {
            assert!(within, "cycle {}: alarm {alarm} but true_alarm {} with every |true dev| more than 3 sd from 50 mm", c.cycle, t["true_alarm"]);
            near += 1;
        }
    }
    let rms = (sum2 / n as f64).sqrt();
    eprintln!("{ok} ok cycles, RMS (solved - true)/sd of the deviations = {rms:.3}, alarms agree in {agree}, {near} disagree near the tolerance");
    assert!(rms > 0.5 && rms < 1.6, "RMS {rms}");
    assert!(
        ok * 10 >= cfg.cycles * 8 && near * 20 <= ok,
        "{ok} ok, {near} alarm disagreements"
    );
}

#[test]
fn no_axis_writes_the_old_files() {
    let cfg = SimConfig {
        cycles: 20,
        axis: false,
        ..SimConfig::default()
    };
    let d = simulate_to_strings(&cfg).unwrap();
    assert!(d.axis.is_none() && shieldpose::simulate::axis_xml(&cfg).is_none());
    assert!(!d.project.contains("design_axis"));
    assert_eq!(
        d.truth.lines().next().unwrap(),
        shieldpose::simulate::TRUTH_COLUMNS.join(",")
    );
    // The axis changes the trajectory, not the noise nor the events.
    let a = simulate_to_strings(&SimConfig { axis: true, ..cfg }).unwrap();
    assert_ne!(a.ts, d.ts);
    assert_eq!(a.ts.lines().count(), d.ts.lines().count());
}

#[test]
fn cli_simulate_with_axis_then_solve_with_it() {
    let bin = env!("CARGO_BIN_EXE_shieldpose");
    let dir = std::env::temp_dir().join(format!("shieldpose-sim-axis-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let st = std::process::Command::new(bin)
        .args(["simulate", "--cycles", "40", "--seed", "3", "--out"])
        .arg(&dir)
        .status()
        .unwrap();
    assert!(st.success());
    let project = std::fs::read_to_string(dir.join("project.json")).unwrap();
    assert!(project.contains("\"design_axis\""), "{project}");
    let xml = std::fs::read_to_string(dir.join("axis.xml")).unwrap();
    assert!(
        xml.contains("<Spiral ")
            && xml.contains("radiusStart=\"INF\"")
            && xml.contains("<ParaCurve ")
    );
    let out = std::process::Command::new(bin)
        .current_dir(&dir)
        .args([
            "solve",
            "--project",
            "project.json",
            "--total-station",
            "ts.csv",
            "--inclinometer",
            "incl.csv",
        ])
        .args(["--out", "results.csv", "--design-axis", "axis.xml"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let results = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    assert!(results
        .lines()
        .next()
        .unwrap()
        .contains("chainage_tail_m,hdev_tail_mm,vdev_tail_mm"));
    assert_eq!(results.lines().count(), 41);
    // --no-axis: no axis.xml, no design_axis in the project.
    let dir2 = dir.join("no-axis");
    let st = std::process::Command::new(bin)
        .args(["simulate", "--cycles", "5", "--no-axis", "--out"])
        .arg(&dir2)
        .status()
        .unwrap();
    assert!(st.success());
    assert!(!dir2.join("axis.xml").exists());
    assert!(!std::fs::read_to_string(dir2.join("project.json"))
        .unwrap()
        .contains("design_axis"));
    let _ = std::fs::remove_dir_all(&dir);
}
