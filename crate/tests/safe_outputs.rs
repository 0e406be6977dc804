//! formats.md 1.1 "Safe outputs", black-box through the CLI binary (issue 8): an output that
//! names an input or another output is refused before anything is read or written; outputs are
//! renamed into place only when the whole run succeeded; a failing or interrupted run leaves
//! every existing target as it was and no temporary file; FIFOs and links to them are streams,
//! never removed. Everything happens in private temporary folders (never the machine's `/dev`).
// Host only (proptest is a host dev-dependency; `wasm-pack test` builds every test target).
#![cfg(not(target_arch = "wasm32"))]

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

const EXE: &str = env!("CARGO_BIN_EXE_shieldpose");

/// A temporary folder with a simulated drive in it, removed on drop.
struct Drive {
    dir: PathBuf,
}

impl Drop for Drive {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn drive(tag: &str, cycles: usize) -> Drive {
    let dir = std::env::temp_dir().join(format!(
        "shieldpose-safe-{tag}-{}-{}",
        std::process::id(),
        cycles
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(EXE)
        .args(["simulate", "--cycles", &cycles.to_string(), "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Drive { dir }
}

impl Drive {
    fn p(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// `solve` with the drive's inputs and `extra` arguments, run in the drive's folder.
    fn solve(&self, extra: &[&str]) -> Output {
        self.solve_cmd(extra).output().unwrap()
    }

    fn solve_cmd(&self, extra: &[&str]) -> Command {
        self.solve_with("incl.csv", extra)
    }

    fn solve_with(&self, incl: &str, extra: &[&str]) -> Command {
        let mut c = Command::new(EXE);
        c.current_dir(&self.dir).args([
            "solve",
            "--project",
            "project.json",
            "--total-station",
            "ts.csv",
            "--inclinometer",
            incl,
        ]);
        c.args(extra);
        c
    }

    /// Names in the folder that look like temporary files of a run.
    fn temporaries(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect();
        v.sort();
        v
    }
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn an_output_naming_an_input_is_refused_before_anything_is_written() {
    let d = drive("input", 5);
    let inputs = ["ts.csv", "incl.csv", "project.json"];
    let before: Vec<Vec<u8>> = inputs.iter().map(|n| read(&d.p(n))).collect();
    std::os::unix::fs::symlink("ts.csv", d.p("link.csv")).unwrap();
    std::fs::create_dir(d.p("sub")).unwrap();
    for (flag, path) in [
        ("--out", "ts.csv"),
        ("--out", "./sub/../ts.csv"),
        ("--out", "link.csv"),
        ("--residuals", "incl.csv"),
        ("--report", "project.json"),
        ("--json", "incl.csv"),
    ] {
        let mut args = vec![flag, path];
        if flag != "--out" {
            args.extend(["--out", "r.csv"]);
        }
        let o = d.solve(&args);
        assert_eq!(o.status.code(), Some(2), "{flag} {path}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("names the input"),
            "{flag} {path}: {}",
            stderr(&o)
        );
        for (n, b) in inputs.iter().zip(&before) {
            assert_eq!(&read(&d.p(n)), b, "{n} changed by {flag} {path}");
        }
        assert!(!d.p("r.csv").exists(), "r.csv written by a refused run");
    }
    assert!(std::fs::symlink_metadata(d.p("link.csv"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(d.temporaries(), Vec::<String>::new());
}

#[test]
fn two_outputs_naming_one_file_are_refused() {
    let d = drive("twice", 5);
    for args in [
        ["--out", "x.csv", "--residuals", "x.csv"],
        ["--out", "x.csv", "--json", "./x.csv"],
        ["--out", "j.json.cycles.tmp", "--json", "j.json"],
    ] {
        let o = d.solve(&args);
        if args[1] == "j.json.cycles.tmp" {
            // Distinct names: fine, and the JSON is a whole document.
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            let j: serde_json::Value = serde_json::from_slice(&read(&d.p("j.json"))).unwrap();
            assert_eq!(j["cycles"].as_array().map(|a| a.len()), Some(5));
            assert!(read(&d.p("j.json.cycles.tmp")).starts_with(b"cycle,time,status"));
        } else {
            assert_eq!(o.status.code(), Some(2), "{args:?}");
            assert!(stderr(&o).contains("same file"), "{}", stderr(&o));
            assert!(!d.p("x.csv").exists());
        }
    }
}

#[test]
fn a_failing_run_keeps_existing_targets_and_leaves_no_temporaries() {
    let d = drive("fail", 5);
    std::fs::write(d.p("old.csv"), b"old results\n").unwrap();
    std::fs::write(d.p("old.html"), b"<p>old report</p>\n").unwrap();
    let o = d.solve(&[
        "--out",
        "old.csv",
        "--report",
        "old.html",
        "--residuals",
        "nodir/v.csv",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("nodir/v.csv"), "{}", stderr(&o));
    assert_eq!(read(&d.p("old.csv")), b"old results\n");
    assert_eq!(read(&d.p("old.html")), b"<p>old report</p>\n");
    assert_eq!(d.temporaries(), Vec::<String>::new());
    // A run that fails late (an unreadable design axis) the same.
    std::fs::write(d.p("bad.xml"), b"<LandXML><Alignments>").unwrap();
    let o = d.solve(&["--out", "old.csv", "--design-axis", "bad.xml"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(read(&d.p("old.csv")), b"old results\n");
    assert_eq!(d.temporaries(), Vec::<String>::new());
}

#[test]
fn a_successful_run_replaces_targets_and_follows_links_to_regular_files() {
    let d = drive("ok", 5);
    std::fs::write(d.p("real.csv"), b"old\n").unwrap();
    std::os::unix::fs::symlink("real.csv", d.p("via-link.csv")).unwrap();
    let o = d.solve(&["--out", "via-link.csv", "--residuals", "res.csv"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let meta = std::fs::symlink_metadata(d.p("via-link.csv")).unwrap();
    assert!(meta.file_type().is_symlink(), "the link is kept");
    let text = String::from_utf8(read(&d.p("real.csv"))).unwrap();
    assert!(text.starts_with("cycle,time,status"), "{text}");
    assert_eq!(text.lines().count(), 6, "header + 5 cycles");
    assert_eq!(d.temporaries(), Vec::<String>::new());
}

/// Opens `fifo` for reading on a thread and returns what it read.
fn drain(fifo: PathBuf) -> std::thread::JoinHandle<Vec<u8>> {
    std::thread::spawn(move || {
        let mut f = std::fs::File::open(&fifo).unwrap();
        let mut v = Vec::new();
        f.read_to_end(&mut v).unwrap();
        v
    })
}

fn mkfifo(p: &Path) {
    let s = Command::new("mkfifo").arg(p).status().unwrap();
    assert!(s.success());
}

#[test]
fn a_fifo_or_a_link_to_one_is_a_stream_and_is_never_removed() {
    let d = drive("fifo", 5);
    let fifo = d.p("pipe");
    mkfifo(&fifo);
    std::os::unix::fs::symlink("pipe", d.p("pipe-link")).unwrap();
    for target in ["pipe", "pipe-link"] {
        let reader = drain(fifo.clone());
        let o = d.solve(&["--out", target]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let got = String::from_utf8(reader.join().unwrap()).unwrap();
        assert!(got.starts_with("cycle,time,status"), "{got}");
        assert_eq!(got.lines().count(), 6);
        // And when the run fails after opening it, the FIFO stays.
        let reader = drain(fifo.clone());
        let o = d.solve(&["--out", target, "--residuals", "nodir/v.csv"]);
        assert_eq!(o.status.code(), Some(2));
        // The failure comes before the FIFO is opened: unblock the reader.
        if !reader.is_finished() {
            let _ = std::fs::OpenOptions::new().write(true).open(&fifo);
        }
        let _ = reader.join();
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
        assert!(std::fs::symlink_metadata(d.p("pipe-link"))
            .unwrap()
            .file_type()
            .is_symlink());
    }
    assert_eq!(d.temporaries(), Vec::<String>::new());
}

/// Waits until the run has created its temporary output files.
fn wait_for_temporaries(d: &Drive, n: usize) {
    for _ in 0..2000 {
        if d.temporaries().len() >= n {
            return;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("the run created no temporary files: {:?}", d.temporaries());
}

fn kill(pid: u32, sig: &str) {
    let s = Command::new("kill")
        .args([sig, &pid.to_string()])
        .status()
        .unwrap();
    assert!(s.success());
}

#[test]
fn sigint_and_sigterm_remove_temporaries_and_keep_targets() {
    let d = drive("signal", 20);
    // The inclinometer comes through a FIFO that the test holds open: the run is certainly
    // in the middle (outputs open, inclinometer half read) when the signal comes.
    let incl = read(&d.p("incl.csv"));
    mkfifo(&d.p("incl.fifo"));
    for (sig, code) in [("-INT", 130), ("-TERM", 143)] {
        std::fs::write(d.p("old.csv"), b"previous\n").unwrap();
        std::fs::write(d.p("old.json"), b"{}\n").unwrap();
        let mut child = d
            .solve_with("incl.fifo", &["--out", "old.csv", "--json", "old.json"])
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut w = std::fs::OpenOptions::new()
            .write(true)
            .open(d.p("incl.fifo"))
            .unwrap();
        use std::io::Write;
        w.write_all(&incl[..incl.len() / 2]).unwrap();
        wait_for_temporaries(&d, 2);
        kill(child.id(), sig);
        let status = child.wait().unwrap();
        drop(w);
        assert_eq!(status.code(), Some(code), "{sig}");
        assert_eq!(read(&d.p("old.csv")), b"previous\n");
        assert_eq!(read(&d.p("old.json")), b"{}\n");
        assert_eq!(d.temporaries(), Vec::<String>::new(), "{sig}");
    }
}

#[test]
fn closed_pipes_and_full_stderr_end_quietly_with_status_2() {
    let d = drive("pipes", 5);
    // stderr a closed pipe: the summary lines cannot be written.
    let mut child = d
        .solve_cmd(&["--out", "r.csv"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(2));
    assert!(
        read(&d.p("r.csv")).starts_with(b"cycle,"),
        "finished outputs are kept"
    );
    // `cycle` into a closed stdout.
    let vec = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/vectors/fusion_paper_model1_group1_P1P2.json"
    );
    let mut child = Command::new(EXE)
        .args(["cycle", vec])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(!stderr(&out).contains("panicked"), "{}", stderr(&out));
}

#[test]
fn absurd_simulation_sizes_are_usage_errors() {
    let dir = std::env::temp_dir().join(format!("shieldpose-sim-huge-{}", std::process::id()));
    let o = Command::new(EXE)
        .args(["simulate", "--cycles", "18446744073709551615", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--cycles"), "{}", stderr(&o));
    assert!(!dir.exists(), "nothing is created for a refused simulation");
}

#[test]
fn every_project_problem_is_reported_with_its_key_path_before_logs_are_read() {
    let d = drive("project", 5);
    let mut p: serde_json::Value = serde_json::from_slice(&read(&d.p("project.json"))).unwrap();
    p["calibration"]["omega_p_deg"] = serde_json::json!(1e300);
    p["calibration"]["prisms"][1]["name"] = p["calibration"]["prisms"][0]["name"].clone();
    p["total_station"] = serde_json::json!({"sigma_mm": 1e-300});
    p["inclinometer"] = serde_json::json!({"k0": 3.0, "k1": 1.5});
    p["outliers"] = serde_json::json!({"alpha": 1.5});
    std::fs::write(d.p("bad.json"), serde_json::to_vec_pretty(&p).unwrap()).unwrap();
    let o = Command::new(EXE)
        .current_dir(&d.dir)
        .args([
            "solve",
            "--project",
            "bad.json",
            "--total-station",
            "missing-ts.csv",
            "--inclinometer",
            "missing-incl.csv",
            "--out",
            "r.csv",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    for key in [
        "bad.json: calibration.omega_p_deg: ",
        "bad.json: calibration.prisms[1].name: ",
        "bad.json: total_station.sigma_mm: ",
        "bad.json: inclinometer.k1: ",
        "bad.json: outliers.alpha: ",
    ] {
        assert!(e.contains(key), "missing {key:?} in:\n{e}");
    }
    assert!(
        !e.contains("missing-ts.csv"),
        "logs are read after the check:\n{e}"
    );
    // One prism only, and a typo'd key, with its path.
    p = serde_json::from_slice(&read(&d.p("project.json"))).unwrap();
    p["calibration"]["prisms"] = serde_json::json!([p["calibration"]["prisms"][0].clone()]);
    std::fs::write(d.p("one.json"), serde_json::to_vec(&p).unwrap()).unwrap();
    p["outliers"] = serde_json::json!({"alpah": 0.01});
    std::fs::write(d.p("typo.json"), serde_json::to_vec(&p).unwrap()).unwrap();
    for (file, want) in [
        (
            "one.json",
            "one.json: calibration.prisms: needs at least 2 prisms (got 1)",
        ),
        (
            "typo.json",
            "typo.json: outliers.alpah: unknown field `alpah`",
        ),
    ] {
        let o = Command::new(EXE)
            .current_dir(&d.dir)
            .args(["solve", "--project", file, "--total-station", "ts.csv"])
            .args(["--inclinometer", "incl.csv", "--out", "r.csv"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2));
        assert!(stderr(&o).contains(want), "want {want:?} in {}", stderr(&o));
    }
}

mod interrupted {
    use super::*;
    use proptest::prelude::*;
    use std::sync::OnceLock;

    const TARGETS: [&str; 4] = ["r.csv", "v.csv", "j.json", "rep.html"];
    const ARGS: [&str; 8] = [
        "--out",
        "r.csv",
        "--residuals",
        "v.csv",
        "--json",
        "j.json",
        "--report",
        "rep.html",
    ];

    /// One drive and its uninterrupted outputs, shared by the cases (which run in turn).
    fn reference() -> &'static (Drive, Vec<Vec<u8>>) {
        static R: OnceLock<(Drive, Vec<Vec<u8>>)> = OnceLock::new();
        R.get_or_init(|| {
            let d = drive("prop", 150);
            let o = d.solve(&ARGS);
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            let full = TARGETS.iter().map(|t| read(&d.p(t))).collect();
            (d, full)
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 16, .. ProptestConfig::default() })]
        /// A solve interrupted at a random moment leaves each target either byte-identical to its
        /// previous content (interrupted) or complete and equal to an uninterrupted run's (it
        /// finished first), and never a temporary file.
        #[test]
        fn a_random_interrupt_leaves_targets_whole(delay_ms in 0u64..600, term in any::<bool>()) {
            let (d, full) = reference();
            for t in TARGETS {
                std::fs::write(d.p(t), format!("previous {t}\n")).unwrap();
            }
            let mut child = d.solve_cmd(&ARGS).stderr(Stdio::null()).spawn().unwrap();
            std::thread::sleep(Duration::from_millis(delay_ms));
            kill(child.id(), if term { "-TERM" } else { "-INT" });
            let code = child.wait().unwrap().code();
            for (t, whole) in TARGETS.iter().zip(full) {
                let now = read(&d.p(t));
                match code {
                    Some(0) => prop_assert_eq!(&now, whole, "{} after a finished run", t),
                    // None: killed before the handler was installed (nothing was opened yet).
                    Some(130) | Some(143) | None => {
                        prop_assert_eq!(now, format!("previous {t}\n").into_bytes())
                    }
                    other => prop_assert!(false, "exit {:?}", other),
                }
            }
            prop_assert_eq!(d.temporaries(), Vec::<String>::new());
        }
    }
}
