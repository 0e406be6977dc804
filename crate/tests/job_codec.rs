//! A run split over two workers (`Pipeline::emit_jobs` reads the logs and encodes the cycle
//! jobs, `Pipeline::push_jobs` solves them; `crate/src/pipeline/run/job_codec.rs`) gives
//! byte-identical outputs to the one run that reads and solves: results CSV, residuals CSV,
//! JSON export (with kept samples), stderr text (rejected rows with their lines), HTML report,
//! steering CSV and ring table, on the three shared drives, whatever the chunking and however
//! the jobs are cut into messages.

use shieldpose::design_axis::DesignAxis;
use shieldpose::pipeline::{Pipeline, PipelineError, RunSummary, SteeringCsv, StreamOutputs};
mod common;

use common::{drive_file as drive, Buf};

/// What a run gives (every output as text).
#[derive(Debug, PartialEq)]
struct Outputs {
    results: String,
    residuals: String,
    json: String,
    steering: String,
    stderr: String,
    report: Option<String>,
    rings: String,
    cycles: usize,
}

fn with_ring_column(ts: &[u8]) -> Vec<u8> {
    // Every 7 rows a new ring: the cycles then name rings (the reader's `rings` flag).
    let text = String::from_utf8(ts.to_vec()).unwrap();
    let mut out = String::new();
    let mut data = 0;
    for l in text.lines() {
        if l.starts_with('#') || l.is_empty() {
            out.push_str(l);
        } else if l.starts_with("time,") {
            out.push_str(&format!("{l},ring"));
        } else {
            out.push_str(&format!("{l},R{}", 100 + data / 7));
            data += 1;
        }
        out.push('\n');
    }
    out.into_bytes()
}

struct Run {
    name: &'static str,
    axis: bool,
    rings: bool,
}

impl Run {
    fn ts(&self) -> Vec<u8> {
        let ts = drive(self.name, "ts.csv");
        if self.rings {
            with_ring_column(&ts)
        } else {
            ts
        }
    }

    /// A run set up like the app's solver: streamed outputs, kept samples, steering.
    fn solver(&self) -> (Pipeline, [Buf; 4]) {
        let project = String::from_utf8(drive(self.name, "project.json")).unwrap();
        let mut p = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").unwrap();
        let bufs: [Buf; 4] = Default::default();
        if self.axis {
            let a = DesignAxis::parse(&drive(self.name, "axis.xml"), "axis.xml", None).unwrap();
            p.set_design_axis(a).unwrap();
            let axis = p.design_axis().unwrap();
            let steering = SteeringCsv::new(axis, p.project().steering, Box::new(bufs[3].clone()));
            p.observe(Box::new(steering)).unwrap();
        }
        p.stream(StreamOutputs {
            results: Some(Box::new(bufs[0].clone())),
            residuals: Some(Box::new(bufs[1].clone())),
            json_cycles: Some(Box::new(bufs[2].clone())),
            report: true,
        })
        .unwrap();
        p.keep_samples(5000).unwrap();
        (p, bufs)
    }

    fn outputs(&self, s: RunSummary, bufs: [Buf; 4]) -> Outputs {
        let cycles = bufs[2].0.lock().unwrap().clone();
        let mut json = Vec::new();
        s.write_json(&mut cycles.as_slice(), &mut json).unwrap();
        Outputs {
            results: bufs[0].text(),
            residuals: bufs[1].text(),
            json: String::from_utf8(json).unwrap(),
            steering: bufs[3].text(),
            stderr: s.stderr_text(),
            report: s.report_html(),
            rings: format!("{:?}", s.rings),
            cycles: s.cycles,
        }
    }

    /// One run reading and solving.
    fn whole(&self, chunk: usize) -> Outputs {
        let (mut p, bufs) = self.solver();
        p.solve_on_thread(false);
        for c in self.ts().chunks(chunk) {
            p.push_total_station(c).unwrap();
        }
        p.end_total_station().unwrap();
        for c in drive(self.name, "incl.csv").chunks(chunk) {
            p.push_inclinometer(c).unwrap();
        }
        let s = p.finish_streaming().unwrap();
        self.outputs(s, bufs)
    }

    /// The reader's messages: the jobs taken after every inclinometer chunk, then the end.
    fn reader(&self, chunk: usize) -> Vec<Vec<u8>> {
        let project = String::from_utf8(drive(self.name, "project.json")).unwrap();
        let mut r = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").unwrap();
        r.emit_jobs().unwrap();
        for c in self.ts().chunks(chunk) {
            r.push_total_station(c).unwrap();
        }
        r.end_total_station().unwrap();
        let mut msgs = vec![r.take_jobs()];
        for c in drive(self.name, "incl.csv").chunks(chunk) {
            r.push_inclinometer(c).unwrap();
            msgs.push(r.take_jobs());
        }
        msgs.push(r.finish_jobs().unwrap());
        msgs
    }

    /// Two runs: the reader's messages pushed to the solver (on its thread or here).
    fn split(&self, chunk: usize, thread: bool) -> Outputs {
        let msgs = self.reader(chunk);
        let (mut p, bufs) = self.solver();
        p.solve_on_thread(thread);
        for m in &msgs {
            p.push_jobs(m).unwrap();
        }
        let s = p.finish_streaming().unwrap();
        self.outputs(s, bufs)
    }
}

const RUNS: [Run; 5] = [
    Run {
        name: "paper_example",
        axis: false,
        rings: false,
    },
    Run {
        name: "mixed_formats",
        axis: false,
        rings: false,
    },
    Run {
        name: "design_axis",
        axis: true,
        rings: false,
    },
    Run {
        name: "design_axis",
        axis: true,
        rings: true,
    },
    Run {
        name: "design_axis",
        axis: false,
        rings: false,
    },
];

#[test]
fn two_workers_give_the_outputs_of_one() {
    for run in &RUNS {
        let want = run.whole(1 << 16);
        for (chunk, thread) in [(1 << 16, false), (977, true), (1 << 20, false)] {
            let got = run.split(chunk, thread);
            let at = format!(
                "{} axis={} rings={} chunk={chunk} thread={thread}",
                run.name, run.axis, run.rings
            );
            assert_eq!(got, want, "{at}");
        }
        // The outputs are the run's: cycles solved, rejected rows listed with their lines.
        assert!(want.cycles > 0 && want.results.lines().count() == want.cycles + 1);
        if run.axis {
            assert!(want.steering.lines().count() > want.cycles, "{}", run.name);
        }
        if run.rings {
            assert!(want.rings.contains("R100"), "{}", want.rings);
        }
    }
    let mixed = RUNS[1].whole(1 << 16);
    assert!(
        mixed
            .stderr
            .contains("incl.csv:2504:Roll: missing field roll\n"),
        "{}",
        mixed.stderr
    );
}

#[test]
fn one_message_of_everything_and_messages_of_any_cut_are_the_same() {
    let run = &RUNS[0];
    let want = run.whole(1 << 16);
    let all: Vec<u8> = run.reader(4096).concat();
    let (mut p, bufs) = run.solver();
    p.solve_on_thread(false);
    p.push_jobs(&all).unwrap();
    assert_eq!(run.outputs(p.finish_streaming().unwrap(), bufs), want);
}

#[test]
fn out_of_order_and_cut_messages_are_typed_errors() {
    let run = &RUNS[0];
    let msgs = run.reader(1 << 16);
    // Finishing before the reader's end record, a job before the begin record, a cut message.
    let (mut p, _) = run.solver();
    p.push_jobs(&msgs[0]).unwrap();
    assert!(matches!(p.finish_streaming(), Err(PipelineError::Order(_))));
    let (mut p, _) = run.solver();
    assert!(matches!(
        p.push_jobs(&msgs[1]),
        Err(PipelineError::Order(_))
    ));
    let (mut p, _) = run.solver();
    p.push_jobs(&msgs[0]).unwrap();
    let cut = &msgs[1][..msgs[1].len() - 3];
    assert!(matches!(p.push_jobs(cut), Err(PipelineError::Jobs(_))));
    // The reader cannot be finished as a solving run, nor a solving run fed jobs twice.
    let project = String::from_utf8(drive("paper_example", "project.json")).unwrap();
    let mut r = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").unwrap();
    r.emit_jobs().unwrap();
    r.push_total_station(&drive("paper_example", "ts.csv"))
        .unwrap();
    r.end_total_station().unwrap();
    assert!(matches!(
        r.push_jobs(&msgs[0]),
        Err(PipelineError::Order(_))
    ));
    r.push_inclinometer(&drive("paper_example", "incl.csv"))
        .unwrap();
    assert!(matches!(r.finish(), Err(PipelineError::Order(_))));
}
