//! The steering on request (`docs/steering.md`): instead of every cycle's prognosis and
//! correction curve during the run ([`super::SteeringCollector`]), a run keeps per solved cycle
//! what its steering is made from (tail, head, their covariance and the head's chainage: the
//! inputs of [`steering_of`] and of the trend window) and computes the rows of a cycle when
//! they are looked at (the app's latest and selected cycle). The rows are the collector's, bit
//! for bit: the same [`steering_of`] on the same numbers, the trend from the same
//! `trend_cycles` cycles before it ([`TrendWindow`] depends on its last points only).

use super::observer::{CycleObserver, RunSize};
use super::results::{AxisColumns, CycleResult, Outcome, Solved};
use super::steering::{steering_of, CycleSteering};
use crate::design_axis::DesignAxis;
use crate::steering::{SteeringParams, TrendPoint, TrendWindow};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// What a solved cycle's steering needs.
#[derive(Debug, Clone)]
struct Kept {
    tail_m: [f64; 3],
    head_m: [f64; 3],
    d_tail_head_m2: [[f64; 6]; 6],
    design_axis: Option<AxisColumns>,
}

/// The solved cycles' steering inputs, in cycle order, filled by [`SteeringLogger`].
#[derive(Debug)]
pub struct SteeringLog {
    axis: Arc<DesignAxis>,
    params: SteeringParams,
    /// A solved cycle (its other fields are not read by the steering): the body the kept
    /// numbers are put into.
    template: Option<Solved>,
    kept: Vec<Kept>,
    by_name: HashMap<String, usize>,
}

/// The log shared by the run's observer and whoever asks.
pub type SharedSteeringLog = Arc<Mutex<SteeringLog>>;

impl SteeringLog {
    pub fn new(axis: Arc<DesignAxis>, params: SteeringParams) -> SharedSteeringLog {
        Arc::new(Mutex::new(SteeringLog {
            axis,
            params,
            template: None,
            kept: Vec::new(),
            by_name: HashMap::new(),
        }))
    }

    fn solved(&self, k: &Kept) -> Option<Solved> {
        let mut s = self.template.clone()?;
        s.tail_m = k.tail_m;
        s.head_m = k.head_m;
        s.d_tail_head_m2 = k.d_tail_head_m2;
        s.design_axis = k.design_axis;
        Some(s)
    }

    fn point(k: &Kept, s: &Solved) -> Option<TrendPoint> {
        let ch = k.design_axis.as_ref()?.head.as_ref()?.chainage_m;
        Some(TrendPoint::new(ch, s.tail_m, s.head_m, &s.d_tail_head_m2))
    }

    /// The steering rows of the solved cycle named `cycle` (`None`: no such solved cycle).
    pub fn of(&self, cycle: &str) -> Option<CycleSteering> {
        let &i = self.by_name.get(cycle)?;
        let s = self.solved(&self.kept[i])?;
        let trend = match self.params.trend_cycles {
            None => None,
            Some(n) => {
                // The window as the collector had it at cycle i: the last n cycles up to i
                // whose head is on the axis (only those are pushed).
                let n = n as usize;
                let mut back: Vec<TrendPoint> = Vec::with_capacity(n);
                let mut own = None;
                for (j, k) in self.kept[..=i].iter().enumerate().rev() {
                    if back.len() == n {
                        break;
                    }
                    let sj = if j == i { s.clone() } else { self.solved(k)? };
                    if let Some(p) = Self::point(k, &sj) {
                        if j == i {
                            own = Some(());
                        }
                        back.push(p);
                    }
                }
                // The collector only gives a trend when the cycle's own point was pushed.
                own.and_then(|()| {
                    let mut w = TrendWindow::new(n);
                    let mut t = None;
                    for p in back.into_iter().rev() {
                        t = w.push(p);
                    }
                    t
                })
            }
        };
        Some(CycleSteering {
            cycle: cycle.to_string(),
            rows: steering_of(&s, &self.axis, &self.params, trend.as_ref()),
        })
    }

    /// Solved cycles kept.
    pub fn len(&self) -> usize {
        self.kept.len()
    }

    pub fn is_empty(&self) -> bool {
        self.kept.is_empty()
    }
}

/// Keeps every solved cycle's steering inputs in a [`SteeringLog`] (`Pipeline::observe`).
pub struct SteeringLogger(pub SharedSteeringLog);

impl CycleObserver for SteeringLogger {
    fn begin(&mut self, size: RunSize) {
        let mut log = self.0.lock().unwrap_or_else(|e| e.into_inner());
        let more = size.cycles.saturating_sub(log.kept.len());
        log.kept.reserve(more);
        log.by_name.reserve(more);
    }

    fn cycle(&mut self, c: &CycleResult) -> std::io::Result<()> {
        if let Outcome::Solved(s) = &c.outcome {
            let mut log = self.0.lock().unwrap_or_else(|e| e.into_inner());
            if log.template.is_none() {
                let mut t = s.clone();
                t.residuals = Vec::new();
                t.robust = None;
                log.template = Some(*t);
            }
            let i = log.kept.len();
            log.by_name.insert(c.cycle.clone(), i);
            log.kept.push(Kept {
                tail_m: s.tail_m,
                head_m: s.head_m,
                d_tail_head_m2: s.d_tail_head_m2,
                design_axis: s.design_axis,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    //! On the shared design-axis drive, with and without a trend window: the rows on request
    //! for every cycle are the collector's of the run, bit for bit.
    use super::*;
    use crate::pipeline::{Pipeline, SteeringCollector};

    fn run(project: &str) -> (Vec<CycleSteering>, SharedSteeringLog) {
        let dir = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../shared/drives/design_axis/"
        );
        let read = |f: &str| std::fs::read(format!("{dir}{f}")).unwrap();
        let mut p = Pipeline::from_project_json(project, "ts.csv", "incl.csv").unwrap();
        let axis = DesignAxis::parse(&read("axis.xml"), "axis.xml", None).unwrap();
        p.set_design_axis(axis).unwrap();
        let axis = p.design_axis().unwrap();
        let params = p.project().steering;
        let feed = Arc::new(Mutex::new(Vec::new()));
        p.observe(Box::new(SteeringCollector::new(
            axis.clone(),
            params,
            feed.clone(),
        )))
        .unwrap();
        let log = SteeringLog::new(axis, params);
        p.observe(Box::new(SteeringLogger(log.clone()))).unwrap();
        p.push_total_station(&read("ts.csv")).unwrap();
        p.end_total_station().unwrap();
        p.push_inclinometer(&read("incl.csv")).unwrap();
        p.finish().unwrap();
        let v = feed.lock().unwrap().clone();
        (v, log)
    }

    fn bits(c: &CycleSteering) -> String {
        // Debug prints every f64 exactly (shortest round-trip form): equal text, equal bits.
        format!("{c:?}")
    }

    #[test]
    fn rows_on_request_are_the_collectors() {
        let base = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../shared/drives/design_axis/project.json"
        ))
        .unwrap();
        let mut trend: serde_json::Value = serde_json::from_str(&base).unwrap();
        trend["steering"] = serde_json::json!({"trend_cycles": 4, "ahead_rings": 3});
        for project in [base, trend.to_string()] {
            let (feed, log) = run(&project);
            let log = log.lock().unwrap();
            assert!(feed.len() > 10);
            assert_eq!(log.len(), feed.len());
            for c in &feed {
                assert_eq!(log.of(&c.cycle).map(|x| bits(&x)), Some(bits(c)));
            }
            assert!(log.of("no such cycle").is_none());
            if project.contains("trend_cycles") {
                assert!(feed.iter().any(|c| c.rows[0].trend_kappa_h_per_m.is_some()));
            }
        }
    }
}
