//! The CLI with partial and missing profiles (formats.md 1.1 "Design axis", "Results CSV",
//! "What the CLI prints on stderr"), on the shared `design_axis` drive: vdev empty outside the
//! profile, the alarm decided on the deviations present, one warning line per run before the
//! summary lines; the project's `design_axis.linear_unit` is checked.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn drive() -> PathBuf {
    common::shared().join("drives").join("design_axis")
}

/// (header, rows) of a CSV text.
fn table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let head = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (head, rows)
}

fn col(head: &[String], name: &str) -> usize {
    head.iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("{name}"))
}

/// Runs `solve` on the drive with `axis` (and `project`); (status, stderr, results CSV).
fn solve(tmp: &Path, project: &Path, axis: &Path) -> (i32, String, String) {
    let out = tmp.join("results.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_shieldpose"))
        .arg("solve")
        .arg("--project")
        .arg(project)
        .arg("--total-station")
        .arg(drive().join("ts.csv"))
        .arg("--inclinometer")
        .arg(drive().join("incl.csv"))
        .arg("--out")
        .arg(&out)
        .arg("--design-axis")
        .arg(axis)
        .output()
        .expect("run");
    let results = std::fs::read_to_string(&out).unwrap_or_default();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        results,
    )
}

fn tmp_dir(what: &str) -> PathBuf {
    let t = std::env::temp_dir().join(format!("shieldpose-axis-cli-{what}-{}", std::process::id()));
    std::fs::create_dir_all(&t).unwrap();
    t
}

#[test]
fn partial_and_missing_profiles() {
    let xml = std::fs::read_to_string(drive().join("axis.xml")).unwrap();
    let (a, b) = (
        xml.find("<ProfAlign").unwrap(),
        xml.find("</ProfAlign>").unwrap(),
    );
    let expected = std::fs::read_to_string(drive().join("expected.csv")).unwrap();
    let (eh, erows) = table(&expected);
    let tmp = tmp_dir("partial");
    // The profile's first grade only, 2000 to 2100 (the file's parabola starts at 2090).
    let partial = format!(
        "{}<ProfAlign name=\"part\"><PVI>2000 -14.25</PVI><PVI>2100 -13.65</PVI>{}",
        &xml[..a],
        &xml[b..]
    );
    let (p0, p1) = (
        xml.find("<Profile").unwrap(),
        xml.find("</Profile>").unwrap(),
    );
    let plan = format!("{}{}", &xml[..p0], &xml[p1 + "</Profile>".len()..]);
    for (name, text) in [("partial.xml", partial), ("plan.xml", plan)] {
        let axis = tmp.join(name);
        std::fs::write(&axis, text).unwrap();
        let (code, stderr, results) = solve(&tmp, &drive().join("project.json"), &axis);
        assert_eq!(code, 0, "{stderr}");
        let (h, rows) = table(&results);
        assert_eq!(rows.len(), erows.len());
        let mut outside = 0;
        for (r, e) in rows.iter().zip(&erows) {
            let mut any_outside = false;
            let mut devs = Vec::new();
            for w in ["tail", "head"] {
                let ch: f64 = r[col(&h, &format!("chainage_{w}_m"))].parse().unwrap();
                let hd: f64 = r[col(&h, &format!("hdev_{w}_mm"))].parse().unwrap();
                let v = &r[col(&h, &format!("vdev_{w}_mm"))];
                let sv = &r[col(&h, &format!("sd_vdev_{w}_mm"))];
                devs.push(hd);
                let inside = name == "partial.xml" && (2000.0..=2100.0).contains(&ch);
                if inside {
                    let got: f64 = v.parse().unwrap();
                    devs.push(got);
                    if ch <= 2090.0 {
                        let want: f64 = e[col(&eh, &format!("vdev_{w}_mm"))].parse().unwrap();
                        assert!((got - want).abs() < 1e-6, "{name} {w}: {got} vs {want}");
                    }
                } else {
                    any_outside = true;
                    assert!(
                        v.is_empty() && sv.is_empty(),
                        "{name} {w} at {ch}: '{v}' '{sv}'"
                    );
                }
            }
            outside += usize::from(any_outside);
            let alarm = devs.iter().any(|d| d.abs() > 50.0);
            assert_eq!(r[col(&h, "alarm")], if alarm { "1" } else { "0" }, "{name}");
        }
        let lines: Vec<&str> = stderr.lines().collect();
        let summary = lines
            .iter()
            .position(|l| l.contains(" rows read, "))
            .unwrap();
        let warnings: Vec<usize> = (0..lines.len())
            .filter(|&i| lines[i].contains("warning"))
            .collect();
        if name == "partial.xml" {
            assert!(outside > 0 && outside < rows.len());
            assert_eq!(warnings.len(), 1, "{stderr}");
            assert!(warnings[0] < summary);
            assert_eq!(
                lines[warnings[0]],
                format!(
                    "{}: warning: {outside} cycles with a point outside the profile (stations 2000.000 m to 2100.000 m): vdev empty there",
                    axis.display()
                )
            );
        } else {
            assert_eq!(outside, rows.len());
            assert!(warnings.is_empty(), "{stderr}");
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn project_linear_unit_is_checked_and_applied() {
    let tmp = tmp_dir("unit");
    let project: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(drive().join("project.json")).unwrap())
            .unwrap();
    let with = |u: &str| {
        let mut p = project.clone();
        p["design_axis"]["linear_unit"] = serde_json::Value::String(u.into());
        let path = tmp.join(format!("project-{u}.json"));
        std::fs::write(&path, p.to_string()).unwrap();
        path
    };
    let (code, stderr, _) = solve(&tmp, &with("yards"), &drive().join("axis.xml"));
    assert_eq!(code, 2);
    assert!(
        stderr
            .contains("design_axis.linear_unit: must be \"m\", \"ft\" or \"usft\" (got \"yards\")"),
        "{stderr}"
    );
    // "m" on a metre file: the drive's expected deviations.
    let (code, stderr, results) = solve(&tmp, &with("m"), &drive().join("axis.xml"));
    assert_eq!(code, 0, "{stderr}");
    let expected = std::fs::read_to_string(drive().join("expected.csv")).unwrap();
    let ((h, rows), (eh, erows)) = (table(&results), table(&expected));
    for (r, e) in rows.iter().zip(&erows) {
        for c in ["hdev_tail_mm", "vdev_head_mm", "chainage_head_m"] {
            let (g, w): (f64, f64) = (
                r[col(&h, c)].parse().unwrap(),
                e[col(&eh, c)].parse().unwrap(),
            );
            assert!((g - w).abs() < 1e-6, "{c}: {g} vs {w}");
        }
    }
    // "ft": the same numbers read as feet put the axis 0.3048 times as far from the origin:
    // every point is then off the axis's ends or far beside it, never silently in metres.
    let (code, _, results) = solve(&tmp, &with("ft"), &drive().join("axis.xml"));
    assert_eq!(code, 0);
    let (h, rows) = table(&results);
    for r in &rows {
        let hd = &r[col(&h, "hdev_tail_mm")];
        assert!(
            hd.is_empty() || hd.parse::<f64>().unwrap().abs() > 1e6,
            "{hd}"
        );
    }
    let _ = std::fs::remove_dir_all(&tmp);
}
