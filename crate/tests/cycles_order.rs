//! Observation cycles without a `cycle` column (formats.md 1.1 "Observation cycles") on
//! simulated drives of known truth: a missing or rejected prism row, or a cycle measured out of
//! order, changes only its own cycle — every other cycle's results row is byte-identical to the
//! undisturbed run's (after the cycle id) — and the changed cycle holds exactly the rows it
//! should (its reference time is its last row's, its prism count) and, when solvable, agrees
//! with the simulation's truth. Also: `cycles.order`, `cycles.split: "repeat"` (version 1's
//! rule, which shifts every later cycle), a self-successor log, and the tie rules for the
//! start of the learned round.

use serde_json::Value;
use shieldpose::pipeline::{Outcome, Output, Pipeline, PipelineError};
use shieldpose::simulate::{simulate_to_strings, Drive, SimConfig, SimTime};

const CYCLES: usize = 50;

fn drive(prisms: usize) -> Drive {
    simulate_to_strings(&SimConfig {
        cycles: CYCLES,
        seed: 29,
        prisms,
        axis: false,
        ..SimConfig::default()
    })
    .unwrap()
}

fn run(project: &str, ts: &str, incl: &str) -> Output {
    let mut p = Pipeline::from_project_json(project, "ts.csv", "incl.csv").unwrap();
    p.push_total_station(ts.as_bytes()).unwrap();
    p.end_total_station().unwrap();
    p.push_inclinometer(incl.as_bytes()).unwrap();
    p.finish().unwrap()
}

/// The project with `cycles.<key>` set.
fn with_cycles(project: &str, key: &str, v: Value) -> String {
    let mut doc: Value = serde_json::from_str(project).unwrap();
    doc["cycles"][key] = v;
    doc.to_string()
}

/// A total-station log as lines: the lines before the data (comment, header) and the data rows
/// split into the time and the rest (`point,x,y,z`). The simulator writes cycle k's prism i
/// (when not missing) as data row `k * prisms + i`.
#[derive(Clone)]
struct Log {
    head: Vec<String>,
    rows: Vec<(String, String)>,
}

impl Log {
    fn parse(ts: &str) -> Log {
        let mut lines = ts.lines();
        let head: Vec<String> = lines.by_ref().take(2).map(str::to_string).collect();
        assert!(head[0].starts_with('#') && head[1].starts_with("time,point"));
        let rows = lines
            .map(|l| {
                let (t, rest) = l.split_once(',').unwrap();
                (t.to_string(), rest.to_string())
            })
            .collect();
        Log { head, rows }
    }

    fn text(&self) -> String {
        let mut s = self.head.join("\n");
        for (t, rest) in &self.rows {
            s.push('\n');
            s.push_str(t);
            s.push(',');
            s.push_str(rest);
        }
        s.push('\n');
        s
    }

    fn point(&self, i: usize) -> &str {
        self.rows[i].1.split(',').next().unwrap()
    }
}

/// Results rows without their cycle id (the first field).
fn rows_after_id(o: &Output) -> Vec<String> {
    let csv = o.results_csv();
    csv.lines()
        .skip(1)
        .map(|l| l.split_once(',').unwrap().1.to_string())
        .collect()
}

/// Asserts that `got` is `base` with baseline cycle `k` (0-based) replaced by `n` cycles, every
/// other cycle byte-identical, and that the ids are 1, 2, ... Returns the replacing cycles.
fn only_cycle_changed<'a>(
    base: &Output,
    got: &'a Output,
    k: usize,
    n: usize,
) -> &'a [shieldpose::pipeline::CycleResult] {
    let (b, g) = (rows_after_id(base), rows_after_id(got));
    assert_eq!(g.len(), b.len() - 1 + n, "cycle count");
    assert_eq!(g[..k], b[..k], "cycles before {}", k + 1);
    assert_eq!(g[k + n..], b[k + 1..], "cycles after {}", k + 1);
    for (i, c) in got.cycles.iter().enumerate() {
        assert_eq!(c.cycle, (i + 1).to_string(), "ids are sequence numbers");
    }
    &got.cycles[k..k + n]
}

/// Tail and head of 1-based cycle `id` from truth.csv.
fn truth(d: &Drive, id: usize) -> [f64; 6] {
    let line = d.truth.lines().nth(id).unwrap();
    let f: Vec<&str> = line.split(',').collect();
    assert_eq!(f[1], id.to_string());
    std::array::from_fn(|i| f[3 + i].parse().unwrap())
}

/// A solved cycle agrees with the truth within 5 of its a-priori σ.
fn near_truth(c: &shieldpose::pipeline::CycleResult, t: [f64; 6]) {
    let Outcome::Solved(s) = &c.outcome else {
        panic!("cycle {}: {}", c.cycle, c.status)
    };
    let got = [s.tail_m, s.head_m].concat();
    for i in 0..6 {
        let z = (got[i] - t[i]) * 1e3 / s.sd_mm[i];
        assert!(z.abs() < 5.0, "cycle {} coordinate {i}: {z} σ", c.cycle);
    }
}

#[test]
fn unreadable_time_on_line_30_changes_only_its_own_cycle() {
    // The issue's example: 50 cycles, line 30 (header on line 2) is data row 27 = cycle 10's P1.
    let d = drive(3);
    let base = run(&d.project, &d.ts, &d.incl);
    assert_eq!(base.cycles.len(), CYCLES);
    for (row, missing) in [(27, "P1"), (28, "P2"), (29, "P3")] {
        let mut log = Log::parse(&d.ts);
        assert_eq!(log.point(row), missing);
        log.rows[row].0 = "2025-09-16T07:5x:13.20Z".into();
        let o = run(&d.project, &log.text(), &d.incl);
        let line = row as u64 + 3;
        assert_eq!(o.total_station.rejected, 1);
        assert_eq!(
            (
                o.total_station.rejections[0].line,
                o.total_station.rejections[0].column.as_str()
            ),
            (line, "time")
        );
        let c = &only_cycle_changed(&base, &o, 9, 1)[0];
        assert_eq!(c.prisms, 2, "line {line}");
        // The reference time is the last remaining row's.
        let last = if missing == "P3" { 28 } else { 29 };
        assert_eq!(c.time, log.rows[last].0);
        near_truth(c, truth(&d, 10));
    }
}

#[test]
fn missing_first_middle_or_last_prism_changes_only_its_own_cycle() {
    let d = drive(4);
    let base = run(&d.project, &d.ts, &d.incl);
    assert_eq!(base.cycles.len(), CYCLES);
    // The first and the last cycle too: nothing before or after to shift.
    for (k, i) in [(20, 0), (21, 1), (22, 2), (23, 3), (0, 0), (49, 3), (49, 0)] {
        let mut log = Log::parse(&d.ts);
        let row = 4 * k + i;
        assert_eq!(log.point(row), format!("P{}", i + 1));
        log.rows.remove(row);
        let o = run(&d.project, &log.text(), &d.incl);
        let c = &only_cycle_changed(&base, &o, k, 1)[0];
        assert_eq!(c.prisms, 3, "cycle {} without P{}", k + 1, i + 1);
        let last = if i == 3 { row - 1 } else { 4 * k + 2 };
        assert_eq!(c.time, log.rows[last].0);
        near_truth(c, truth(&d, k + 1));
    }
}

#[test]
fn a_cycle_measured_out_of_order_is_split_where_the_order_goes_back() {
    let d = drive(3);
    let base = run(&d.project, &d.ts, &d.incl);
    // Cycle 15 measured P1 P3 P2 (times as written): [P1 P3] and [P2].
    let mut log = Log::parse(&d.ts);
    let k = 14;
    let (a, b) = (3 * k + 1, 3 * k + 2);
    let rest = log.rows[a].1.clone();
    log.rows[a].1 = std::mem::replace(&mut log.rows[b].1, rest);
    let o = run(&d.project, &log.text(), &d.incl);
    let c = only_cycle_changed(&base, &o, k, 2);
    assert_eq!(
        (c[0].prisms, c[0].time.as_str()),
        (2, log.rows[a].0.as_str())
    );
    assert_eq!(
        (c[1].prisms, c[1].time.as_str()),
        (1, log.rows[b].0.as_str())
    );
    assert!(c[1].status.starts_with("error: "), "{}", c[1].status);
    // P2 P1 P3: [P2] and [P1 P3].
    let mut log = Log::parse(&d.ts);
    let (a, b) = (3 * k, 3 * k + 1);
    let rest = log.rows[a].1.clone();
    log.rows[a].1 = std::mem::replace(&mut log.rows[b].1, rest);
    let o = run(&d.project, &log.text(), &d.incl);
    let c = only_cycle_changed(&base, &o, k, 2);
    assert_eq!(
        (c[0].prisms, c[0].time.as_str()),
        (1, log.rows[a].0.as_str())
    );
    assert_eq!(
        (c[1].prisms, c[1].time.as_str()),
        (2, log.rows[b + 1].0.as_str())
    );
}

/// Every cycle's rows measured in the order `perm` (indices of the calibration prisms), the
/// times as written.
fn permuted(d: &Drive, prisms: usize, perm: &[usize]) -> Log {
    let mut log = Log::parse(&d.ts);
    let orig = log.clone();
    for k in 0..CYCLES {
        for (j, &i) in perm.iter().enumerate() {
            log.rows[prisms * k + j].1 = orig.rows[prisms * k + i].1.clone();
        }
    }
    log
}

/// The same results up to rounding: the same cycles with the same rows, listed in another
/// order (fields equal, numbers within 1e-9 relative).
fn same_up_to_rounding(a: &Output, b: &Output) {
    let (a, b) = (a.results_csv(), b.results_csv());
    assert_eq!(a.lines().count(), b.lines().count(), "cycle count");
    for (la, lb) in a.lines().zip(b.lines()) {
        for (x, y) in la.split(',').zip(lb.split(',')) {
            match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(u), Ok(v)) => assert!((u - v).abs() <= 1e-9 * u.abs().max(1.0), "{la}\n{lb}"),
                _ => assert_eq!(x, y, "{la}\n{lb}"),
            }
        }
    }
}

#[test]
fn the_measuring_order_is_learned_or_given() {
    let d = drive(3);
    let base = run(&d.project, &d.ts, &d.incl);
    // Measured P3 P1 P2 in every cycle: the same rows per cycle, hence the same results (up to
    // the rounding of the sums in another order).
    let log = permuted(&d, 3, &[2, 0, 1]);
    let mut p = Pipeline::from_project_json(&d.project, "ts.csv", "incl.csv").unwrap();
    p.push_total_station(log.text().as_bytes()).unwrap();
    p.end_total_station().unwrap();
    assert_eq!(p.measuring_order().unwrap(), ["P3", "P1", "P2"]);
    p.push_inclinometer(d.incl.as_bytes()).unwrap();
    same_up_to_rounding(&p.finish().unwrap(), &base);
    // Given in full, or in part (the others follow in order of first appearance).
    for order in [
        serde_json::json!(["P3", "P1", "P2"]),
        serde_json::json!(["P3"]),
    ] {
        let project = with_cycles(&d.project, "order", order);
        same_up_to_rounding(&run(&project, &log.text(), &d.incl), &base);
    }
    // A given order overrides the learned one: with P1 P2 P3 the log P3 P1 P2 P3 P1 P2 ...
    // splits into [P3], then [P1 P2 P3'] (each P3 joins the P1 P2 before it), [P1 P2] last.
    let project = with_cycles(&d.project, "order", serde_json::json!(["P1", "P2", "P3"]));
    let o = run(&project, &log.text(), &d.incl);
    assert_eq!(o.cycles.len(), CYCLES + 1);
    for (j, c) in o.cycles.iter().enumerate() {
        let (prisms, last) = match j {
            0 => (1, 0),
            CYCLES => (2, 3 * CYCLES - 1),
            _ => (3, 3 * j),
        };
        assert_eq!(
            (c.prisms, &c.time),
            (prisms, &log.rows[last].0),
            "cycle {}",
            c.cycle
        );
    }
    // `P1` given, the rest by first appearance: P1 P3 P2, which splits every P3 P1 P2 cycle
    // into [P3] and [P1 P2] as well.
    let project = with_cycles(&d.project, "order", serde_json::json!(["P1"]));
    assert_eq!(run(&project, &log.text(), &d.incl).cycles.len(), 2 * CYCLES);
}

#[test]
fn split_repeat_is_version_1s_rule() {
    let d = drive(3);
    let base = run(&d.project, &d.ts, &d.incl);
    let repeat = with_cycles(&d.project, "split", "repeat".into());
    // Undisturbed: the same cycles.
    assert_eq!(
        run(&repeat, &d.ts, &d.incl).results_csv(),
        base.results_csv()
    );
    // Cycle 10's P1 missing: v1 lets each next P1 join the cycle before it, to the end.
    let mut log = Log::parse(&d.ts);
    log.rows.remove(27);
    let o = run(&repeat, &log.text(), &d.incl);
    assert_eq!(o.cycles.len(), CYCLES);
    assert_eq!(rows_after_id(&o)[..9], rows_after_id(&base)[..9]);
    for (j, c) in o.cycles.iter().enumerate().skip(9) {
        // [P2_k P3_k P1_{k+1}], the last [P2 P3]; the time is the last row's.
        let last_row = if j + 1 < CYCLES {
            3 * (j + 1) - 1
        } else {
            log.rows.len() - 1
        };
        assert_eq!(c.time, log.rows[last_row].0, "cycle {}", c.cycle);
        assert_eq!(c.prisms, if j + 1 < CYCLES { 3 } else { 2 });
    }
    let bad = o.cycles[10..CYCLES - 1]
        .iter()
        .filter(|c| c.status != "ok")
        .count();
    eprintln!("split repeat, cycle 10's P1 missing: {bad} of the 39 mixed cycles after it not ok");
    // The default rule on the same log: only cycle 10 differs.
    only_cycle_changed(&base, &run(&d.project, &log.text(), &d.incl), 9, 1);
}

#[test]
fn a_self_successor_means_no_round_and_version_1s_rule() {
    // Every P2 row written twice (same time): P2 -> P2 ties P2 -> P3 and is seen first, so P2
    // is its own successor: no round; v1 gives [P1 P2], then [P2 P3 P1'] and [P2'] in turn, and
    // [P2 P3] last. (Skipping the self pair would give [P1 P2] [P2 P3] per cycle instead.)
    let d = drive(3);
    let mut log = Log::parse(&d.ts);
    for k in (0..CYCLES).rev() {
        let r = log.rows[3 * k + 1].clone();
        log.rows.insert(3 * k + 1, r);
    }
    let mut p = Pipeline::from_project_json(&d.project, "ts.csv", "incl.csv").unwrap();
    p.push_total_station(log.text().as_bytes()).unwrap();
    p.end_total_station().unwrap();
    assert_eq!(p.measuring_order(), None);
    p.push_inclinometer(d.incl.as_bytes()).unwrap();
    let o = p.finish().unwrap();
    assert_eq!(o.cycles.len(), 2 * CYCLES);
    let row = |k: usize, i: usize| &log.rows[4 * k + i].0; // P1 P2 P2 P3 of cycle k
    assert_eq!((o.cycles[0].prisms, &o.cycles[0].time), (2, row(0, 1)));
    for k in 0..CYCLES - 1 {
        let (a, b) = (&o.cycles[1 + 2 * k], &o.cycles[2 + 2 * k]);
        assert_eq!((a.prisms, &a.time), (3, row(k + 1, 0)), "cycle {}", a.cycle);
        assert_eq!((b.prisms, &b.time), (1, row(k + 1, 1)), "cycle {}", b.cycle);
    }
    let last = o.cycles.last().unwrap();
    assert_eq!((last.prisms, &last.time), (2, row(CYCLES - 1, 3)));
}

/// A numeric-time log of 4 prisms: `head` rows of a partial cycle 0 (its last `head` prisms),
/// then `n` cycles P1 P2 P3 P4 with the step gaps P1→P2 alternating 8/12 s (median 10 s over an
/// even count), P2→P3 2 s, P3→P4 10 s, P4→P1 2 s: P1→P2 and P3→P4 tie for the pause.
fn tie_log(head: usize, n: usize) -> String {
    let log = Log::parse(&drive(4).ts);
    let xyz = |i: usize| log.rows[i].1.split_once(',').unwrap().1.to_string();
    let mut s = String::from("time,point,x,y,z\n");
    let mut t = 0;
    let steps = |k: usize| [if k.is_multiple_of(2) { 8 } else { 12 }, 2, 10, 2];
    for i in 4 - head..4 {
        s += &format!("{t},P{},{}\n", i + 1, xyz(i));
        t += steps(1)[i];
    }
    for k in 0..n {
        for i in 0..4 {
            s += &format!("{t},P{},{}\n", i + 1, xyz(4 * k + i));
            t += steps(k)[i];
        }
    }
    s
}

fn cycles_of(ts: &str) -> (Option<Vec<String>>, Vec<usize>) {
    let project = drive(4).project;
    let mut p = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").unwrap();
    p.push_total_station(ts.as_bytes()).unwrap();
    p.end_total_station().unwrap();
    let order = p.measuring_order().map(<[String]>::to_vec);
    p.push_inclinometer(b"time,pitch,roll\n").unwrap();
    let o = p.finish().unwrap();
    (order, o.cycles.iter().map(|c| c.prisms).collect())
}

#[test]
fn the_round_starts_after_the_first_largest_median_step_counted_from_the_first_point() {
    let names = |v: &[&str]| Some(v.iter().map(|s| s.to_string()).collect::<Vec<_>>());
    // From P1: P1→P2 is counted first, so the round starts at P2: [P1], then [P2 P3 P4 P1].
    // (Taking the lower middle value, 8 s, would start it at P4.)
    let (order, prisms) = cycles_of(&tie_log(0, 6));
    assert_eq!(order, names(&["P2", "P3", "P4", "P1"]));
    assert_eq!(prisms, [1, 4, 4, 4, 4, 4, 3]);
    // From P3 (P1→P2 still 6 times, median 10 s): P3→P4 is counted first; the round starts at
    // P4. (Taking the upper middle value, 12 s, would start it at P2.)
    let (order, prisms) = cycles_of(&tie_log(2, 6));
    assert_eq!(order, names(&["P4", "P1", "P2", "P3"]));
    assert_eq!(prisms, [1, 4, 4, 4, 4, 4, 4, 1]);
}

#[test]
fn project_keys_are_checked() {
    let d = drive(3);
    let err = |key: &str, v: Value| match Pipeline::from_project_json(
        &with_cycles(&d.project, key, v),
        "a",
        "b",
    ) {
        Err(e @ (PipelineError::Project(_) | PipelineError::ProjectSyntax { .. })) => e.to_string(),
        other => panic!("{other:?}"),
    };
    // serde's own words (typed for the app: serde_text.rs), at the key path and the value
    let m = err("split", "repeats".into());
    assert!(
        m.contains("cycles.split: unknown variant `repeats`, expected `order` or `repeat`"),
        "{m}"
    );
    let m = err("split", 1.into());
    assert!(
        m.contains(r#"cycles.split: invalid type: integer `1`, expected "order" or "repeat""#),
        "{m}"
    );
    let m = err("order", serde_json::json!(["P1", 2]));
    assert!(
        m.contains("cycles.order[1]: invalid type: integer `2`, expected a string"),
        "{m}"
    );
    let m = err("order", "P1".into());
    assert!(
        m.contains(r#"cycles.order: invalid type: string "P1", expected a sequence"#),
        "{m}"
    );
    let m = err("order", serde_json::json!(["P1", "P2", "P1"]));
    assert!(m.contains("cycles.order[2]") && m.contains("twice"), "{m}");
    let m = err("order", serde_json::json!(["P1", "P7"]));
    assert!(
        m.contains("cycles.order[1]") && m.contains("P1, P2, P3"),
        "{m}"
    );
    for (key, v) in [
        ("split", Value::from("order")),
        ("split", "repeat".into()),
        ("order", serde_json::json!([])),
        ("order", Value::Null),
    ] {
        assert!(Pipeline::from_project_json(&with_cycles(&d.project, key, v), "a", "b").is_ok());
    }
    // The keys survive the JSON export's project (absent keys stay absent).
    let p = with_cycles(&d.project, "order", serde_json::json!(["P2"]));
    let o = run(&p, &d.ts, &d.incl);
    let cycles = &o.project.json.cycles;
    assert_eq!(cycles.order.as_deref(), Some(&["P2".to_string()][..]));
    assert_eq!(cycles.split, None);
}

#[test]
fn numeric_time_drive_learns_the_same_cycles() {
    // Numeric times and an ISO drive of the same seed form the same cycles.
    let d = simulate_to_strings(&SimConfig {
        cycles: 20,
        seed: 29,
        time: SimTime::Numeric,
        axis: false,
        ..SimConfig::default()
    })
    .unwrap();
    let o = run(&d.project, &d.ts, &d.incl);
    assert_eq!(o.cycles.len(), 20);
    assert!(o.cycles.iter().all(|c| c.prisms == 3));
}
