//! The run's state machine: calls out of order are typed `Order` errors, setting up the solver
//! is possible exactly while it is not solving, and an observer added after
//! `end_total_station` (solving here) sees every cycle.

use super::{Pipeline, StreamOutputs};
use crate::pipeline::error::PipelineError;
use crate::pipeline::{CycleObserver, CycleResult};
use std::sync::{Arc, Mutex};

const PROJECT: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/drives/paper_example/project.json"
));
const TS: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/drives/paper_example/ts.csv"
));
const INCL: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/drives/paper_example/incl.csv"
));

fn pipeline() -> Pipeline {
    match Pipeline::from_project_json(PROJECT, "ts.csv", "incl.csv") {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    }
}

fn is_order<T: std::fmt::Debug>(r: Result<T, PipelineError>) -> bool {
    matches!(r, Err(PipelineError::Order(_)))
}

struct Count(Arc<Mutex<Vec<String>>>);

impl CycleObserver for Count {
    fn cycle(&mut self, c: &CycleResult) -> std::io::Result<()> {
        self.0.lock().unwrap().push(c.cycle.clone());
        Ok(())
    }
}

#[test]
fn calls_out_of_order_are_order_errors() {
    let mut p = pipeline();
    assert!(is_order(p.push_inclinometer(INCL.as_bytes())));
    p.push_total_station(TS.as_bytes()).unwrap();
    assert_eq!((p.cycle_count(), p.measuring_order()), (0, None));
    p.end_total_station().unwrap();
    // 60 cycles in the paper example's log (expected.csv has one row per cycle).
    let want = include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/drives/paper_example/expected.csv"
    ))
    .lines()
    .count()
        - 1;
    assert_eq!(p.cycle_count(), want);
    assert!(is_order(p.push_total_station(b"x")));
    assert!(is_order(p.end_total_station()));
    assert!(is_order(p.stream(StreamOutputs::default())));
    p.push_inclinometer(INCL.as_bytes()).unwrap();
    assert!(is_order(p.keep_samples(10)));
    assert!(is_order(p.observe(Box::new(Count(Default::default())))));
    let out = p.finish().unwrap();
    assert_eq!(out.cycles.len(), want);

    let mut p = pipeline();
    p.stream(StreamOutputs::default()).unwrap();
    p.push_total_station(TS.as_bytes()).unwrap();
    p.end_total_station().unwrap();
    assert!(is_order(p.finish()));
    let mut p = pipeline();
    p.push_total_station(TS.as_bytes()).unwrap();
    p.end_total_station().unwrap();
    p.push_inclinometer(INCL.as_bytes()).unwrap();
    assert!(is_order(p.finish_streaming()));
}

#[test]
fn the_solver_can_be_set_up_until_it_solves() {
    // Solving here: an observer added after end_total_station, before the inclinometer log,
    // sees every cycle in order.
    let seen = Arc::new(Mutex::new(Vec::new()));
    let mut p = pipeline();
    p.push_total_station(TS.as_bytes()).unwrap();
    p.end_total_station().unwrap();
    p.observe(Box::new(Count(seen.clone()))).unwrap();
    p.push_inclinometer(INCL.as_bytes()).unwrap();
    let out = p.finish().unwrap();
    let ids: Vec<String> = out.cycles.iter().map(|c| c.cycle.clone()).collect();
    assert_eq!(*seen.lock().unwrap(), ids);
    // A native streaming run solves on its own thread from end_total_station on: too late.
    if cfg!(not(target_arch = "wasm32")) {
        let mut p = pipeline();
        p.stream(StreamOutputs::default()).unwrap();
        p.push_total_station(TS.as_bytes()).unwrap();
        p.end_total_station().unwrap();
        assert!(is_order(p.observe(Box::new(Count(Default::default())))));
        assert!(is_order(p.keep_samples(10)));
        p.push_inclinometer(INCL.as_bytes()).unwrap();
        let s = p.finish_streaming().unwrap();
        assert_eq!(s.cycles, ids.len());
        // Not on a thread: still possible after end_total_station.
        let mut p = pipeline();
        p.stream(StreamOutputs::default()).unwrap();
        p.solve_on_thread(false);
        p.push_total_station(TS.as_bytes()).unwrap();
        p.end_total_station().unwrap();
        let seen = Arc::new(Mutex::new(Vec::new()));
        p.observe(Box::new(Count(seen.clone()))).unwrap();
        p.push_inclinometer(INCL.as_bytes()).unwrap();
        p.finish_streaming().unwrap();
        assert_eq!(*seen.lock().unwrap(), ids);
    }
}
