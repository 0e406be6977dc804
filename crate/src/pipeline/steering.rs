//! The steering CSV (formats.md 1.1 "Steering CSV", `docs/steering.md`) and the ring table,
//! written as the cycles are solved through a `std::io::Write` the caller gives (the CLI's
//! output files, a buffer in tests).

use super::float_text::push_f64;
use super::observer::CycleObserver;
use super::{text_field, AxisDeviation, CycleResult, Outcome, Solved};
use crate::design_axis::DesignAxis;
use crate::steering::rings::{RingCycle, RingDeviation, RingRow};
use crate::steering::{
    advance_on_trend, correction, prognosis, Correction, Present, Prognosis, SteeringAxis,
    SteeringParams, Trend, TrendPoint, TrendWindow,
};
use serde::Serialize;
use std::io::Write;
use std::sync::{Arc, Mutex};

/// The steering CSV columns: the formats.md ten, then the correction curve's, then the tail's σ.
pub const STEERING_COLUMNS: [&str; 29] = [
    "cycle",
    "ahead_m",
    "chainage_tail_m",
    "hdev_tail_mm",
    "vdev_tail_mm",
    "chainage_head_m",
    "hdev_head_mm",
    "vdev_head_mm",
    "sd_hdev_head_mm",
    "sd_vdev_head_mm",
    "rejoin_m",
    "rejoin_rings",
    "steer_h_mm_per_m",
    "steer_v_mm_per_m",
    "kappa_h_per_m",
    "kappa_v_per_m",
    "switch_h_m",
    "switch_v_m",
    "corr_hdev_head_mm",
    "corr_vdev_head_mm",
    "feasible",
    "sd_hdev_tail_mm",
    "sd_vdev_tail_mm",
    "trend_kappa_h_per_m",
    "trend_kappa_v_per_m",
    "trend_hdev_head_mm",
    "trend_vdev_head_mm",
    "sd_trend_hdev_head_mm",
    "sd_trend_vdev_head_mm",
];

/// The ring table columns (`docs/steering.md` "Ring table").
pub const RING_TABLE_COLUMNS: [&str; 21] = [
    "ring",
    "chainage_m",
    "cycles",
    "first_cycle",
    "last_cycle",
    "pitch_deg",
    "roll_deg",
    "yaw_deg",
    "chainage_tail_m",
    "hdev_tail_mm",
    "vdev_tail_mm",
    "chainage_head_m",
    "hdev_head_mm",
    "vdev_head_mm",
    "alarms",
    "prog_ahead_m",
    "prog_hdev_head_mm",
    "prog_vdev_head_mm",
    "prog_sd_hdev_head_mm",
    "rejoin_m",
    "feasible",
];

fn f(v: Option<f64>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

fn cycle_correction(axis: &DesignAxis, s: &Solved, p: &SteeringParams) -> Option<Correction> {
    correction(axis, s.tail_m, s.head_m, p)
}

fn cycle_prognosis(axis: &DesignAxis, s: &Solved, ahead_m: f64) -> Prognosis {
    prognosis(axis, s.tail_m, s.head_m, &s.d_tail_head_m2, ahead_m)
}

/// Adds a solved cycle to the trend window (when the project asks for a trend and the head is
/// on the axis) and gives the window's trend.
fn trend_of(window: &mut Option<TrendWindow>, s: &Solved) -> Option<Trend> {
    let w = window.as_mut()?;
    let ch = s.design_axis.as_ref()?.head.as_ref()?.chainage_m;
    w.push(TrendPoint::new(ch, s.tail_m, s.head_m, &s.d_tail_head_m2))
}

/// The trend prognosis of the head, mm.
#[derive(Debug, Clone, Copy)]
struct TrendHead {
    hdev_mm: f64,
    vdev_mm: Option<f64>,
    sd_hdev_mm: Option<f64>,
    sd_vdev_mm: Option<f64>,
}

/// The head `a` ahead on the trend's curve: (hdev, vdev, σ hdev, σ vdev) in mm, the σ the
/// no-trend ones (`sd`) and the curvature's in quadrature.
fn trend_head(
    axis: &DesignAxis,
    s: &Solved,
    t: &Trend,
    a: f64,
    sd: (Option<f64>, Option<f64>),
) -> Option<TrendHead> {
    let d = [0, 1, 2].map(|i| s.head_m[i] - s.tail_m[i]);
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if !(l > 0.0) {
        return None;
    }
    let u = d.map(|x| x / l);
    let q = advance_on_trend(s.head_m, u, t, a, 0.5 * l);
    let at = axis.locate(q)?;
    // A curvature error δκ moves the head sideways by δκ·(L/2·σ + σ²/2), σ the plan advance.
    let cos = u[0].hypot(u[1]);
    let plan = a * cos;
    let lever = 0.5 * plan * (l * cos + plan) * 1e3;
    let quad = |sd: Option<f64>, k: f64| sd.map(|x| x.hypot(k * lever));
    Some(TrendHead {
        hdev_mm: at.hdev_m * 1e3,
        vdev_mm: at.vdev_m.map(|v| v * 1e3),
        sd_hdev_mm: quad(sd.0, t.sd_kappa_h),
        sd_vdev_mm: quad(sd.1, t.sd_kappa_v).filter(|_| at.vdev_m.is_some()),
    })
}

/// One row of the steering CSV, typed (the CSV, the app's steering and the tests read the
/// same numbers): the fields of [`STEERING_COLUMNS`] in that order, `None` where the CSV
/// field is empty.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteeringRow {
    pub ahead_m: f64,
    pub chainage_tail_m: Option<f64>,
    pub hdev_tail_mm: Option<f64>,
    pub vdev_tail_mm: Option<f64>,
    pub chainage_head_m: Option<f64>,
    pub hdev_head_mm: Option<f64>,
    pub vdev_head_mm: Option<f64>,
    pub sd_hdev_head_mm: Option<f64>,
    pub sd_vdev_head_mm: Option<f64>,
    pub rejoin_m: Option<f64>,
    pub rejoin_rings: Option<u64>,
    pub steer_h_mm_per_m: Option<f64>,
    pub steer_v_mm_per_m: Option<f64>,
    pub kappa_h_per_m: Option<f64>,
    pub kappa_v_per_m: Option<f64>,
    pub switch_h_m: Option<f64>,
    pub switch_v_m: Option<f64>,
    pub corr_hdev_head_mm: Option<f64>,
    pub corr_vdev_head_mm: Option<f64>,
    pub feasible: Option<bool>,
    pub sd_hdev_tail_mm: Option<f64>,
    pub sd_vdev_tail_mm: Option<f64>,
    pub trend_kappa_h_per_m: Option<f64>,
    pub trend_kappa_v_per_m: Option<f64>,
    pub trend_hdev_head_mm: Option<f64>,
    pub trend_vdev_head_mm: Option<f64>,
    pub sd_trend_hdev_head_mm: Option<f64>,
    pub sd_trend_vdev_head_mm: Option<f64>,
}

/// A solved cycle's steering rows, one per ring ahead; `trend` from the cycle's trend window.
pub fn steering_of(
    s: &Solved,
    axis: &DesignAxis,
    p: &SteeringParams,
    trend: Option<&Trend>,
) -> Vec<SteeringRow> {
    let corr = cycle_correction(axis, s, p);
    (1..=p.ahead_rings)
        .map(|k| {
            let a = p.ahead_m(k);
            let g = cycle_prognosis(axis, s, a);
            let (t, h) = (g.tail.as_ref(), g.head.as_ref());
            let (s0, s1) = (p.ahead_m(k - 1), a);
            let c = corr.as_ref();
            let tr = trend.and_then(|t| {
                trend_head(
                    axis,
                    s,
                    t,
                    a,
                    (h.map(|h| h.sd_hdev_mm), h.and_then(|h| h.sd_vdev_mm)),
                )
            });
            SteeringRow {
                ahead_m: a,
                chainage_tail_m: t.map(|t| t.chainage_m),
                hdev_tail_mm: t.map(|t| t.hdev_mm),
                vdev_tail_mm: t.and_then(|t| t.vdev_mm),
                chainage_head_m: h.map(|h| h.chainage_m),
                hdev_head_mm: h.map(|h| h.hdev_mm),
                vdev_head_mm: h.and_then(|h| h.vdev_mm),
                sd_hdev_head_mm: h.map(|h| h.sd_hdev_mm),
                sd_vdev_head_mm: h.and_then(|h| h.sd_vdev_mm),
                rejoin_m: c.map(|c| c.rejoin_m),
                rejoin_rings: c.map(|c| c.rejoin_rings(p.ring_length_m)),
                steer_h_mm_per_m: c.map(|c| c.h.mean_curvature(s0, s1) * 1e3),
                steer_v_mm_per_m: c.and_then(|c| c.v).map(|v| v.mean_curvature(s0, s1) * 1e3),
                kappa_h_per_m: c.map(|c| c.h.kappa),
                kappa_v_per_m: c.and_then(|c| c.v).map(|v| v.kappa),
                switch_h_m: c.map(|c| c.h.switch_m),
                switch_v_m: c.and_then(|c| c.v).map(|v| v.switch_m),
                corr_hdev_head_mm: c.map(|c| c.h.deviation_at(a) * 1e3),
                corr_vdev_head_mm: c.and_then(|c| c.v).map(|v| v.deviation_at(a) * 1e3),
                feasible: c.map(|c| c.feasible),
                sd_hdev_tail_mm: t.map(|t| t.sd_hdev_mm),
                sd_vdev_tail_mm: t.and_then(|t| t.sd_vdev_mm),
                trend_kappa_h_per_m: trend.map(|t| t.kappa_h),
                trend_kappa_v_per_m: trend.map(|t| t.kappa_v),
                trend_hdev_head_mm: tr.map(|x| x.hdev_mm),
                trend_vdev_head_mm: tr.and_then(|x| x.vdev_mm),
                sd_trend_hdev_head_mm: tr.and_then(|x| x.sd_hdev_mm),
                sd_trend_vdev_head_mm: tr.and_then(|x| x.sd_vdev_mm),
            }
        })
        .collect()
}

/// Appends a solved cycle's steering rows (one per ring ahead) to `out`; `trend` from the
/// cycle's trend window, if any.
pub fn steering_rows(
    cycle: &str,
    s: &Solved,
    axis: &DesignAxis,
    p: &SteeringParams,
    trend: Option<&Trend>,
    out: &mut String,
) {
    let id = text_field(cycle);
    for r in steering_of(s, axis, p, trend) {
        // The fields of STEERING_COLUMNS, each number as `{}` writes it (`push_f64`), an empty
        // field for `None`.
        out.push_str(&id);
        out.push(',');
        push_f64(out, r.ahead_m);
        for v in [
            r.chainage_tail_m,
            r.hdev_tail_mm,
            r.vdev_tail_mm,
            r.chainage_head_m,
            r.hdev_head_mm,
            r.vdev_head_mm,
            r.sd_hdev_head_mm,
            r.sd_vdev_head_mm,
            r.rejoin_m,
        ] {
            push_opt(out, v);
        }
        out.push(',');
        if let Some(n) = r.rejoin_rings {
            out.push_str(&n.to_string());
        }
        for v in [
            r.steer_h_mm_per_m,
            r.steer_v_mm_per_m,
            r.kappa_h_per_m,
            r.kappa_v_per_m,
            r.switch_h_m,
            r.switch_v_m,
            r.corr_hdev_head_mm,
            r.corr_vdev_head_mm,
        ] {
            push_opt(out, v);
        }
        out.push_str(match r.feasible {
            Some(true) => ",1",
            Some(false) => ",0",
            None => ",",
        });
        for v in [
            r.sd_hdev_tail_mm,
            r.sd_vdev_tail_mm,
            r.trend_kappa_h_per_m,
            r.trend_kappa_v_per_m,
            r.trend_hdev_head_mm,
            r.trend_vdev_head_mm,
            r.sd_trend_hdev_head_mm,
            r.sd_trend_vdev_head_mm,
        ] {
            push_opt(out, v);
        }
        out.push('\n');
    }
}

/// `,` and the number, if any.
fn push_opt(out: &mut String, v: Option<f64>) {
    out.push(',');
    if let Some(v) = v {
        push_f64(out, v);
    }
}

/// A solved cycle's steering, as the app gets it ([`SteeringCollector`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleSteering {
    pub cycle: String,
    pub rows: Vec<SteeringRow>,
}

/// Collects every solved cycle's steering rows (with the project's trend window) into a
/// shared list that the caller drains (the wasm binding's `takeSteering`).
pub struct SteeringCollector {
    axis: Arc<DesignAxis>,
    params: SteeringParams,
    window: Option<TrendWindow>,
    out: Arc<Mutex<Vec<CycleSteering>>>,
}

impl SteeringCollector {
    pub fn new(
        axis: Arc<DesignAxis>,
        params: SteeringParams,
        out: Arc<Mutex<Vec<CycleSteering>>>,
    ) -> Self {
        SteeringCollector {
            axis,
            params,
            window: params.trend_cycles.map(|n| TrendWindow::new(n as usize)),
            out,
        }
    }
}

impl CycleObserver for SteeringCollector {
    fn cycle(&mut self, c: &CycleResult) -> std::io::Result<()> {
        if let Outcome::Solved(s) = &c.outcome {
            let t = trend_of(&mut self.window, s);
            let rows = steering_of(s, &self.axis, &self.params, t.as_ref());
            self.out
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .push(CycleSteering {
                    cycle: c.cycle.clone(),
                    rows,
                });
        }
        Ok(())
    }
}

/// The steering CSV of collected cycles (header included).
pub fn steering_csv(cycles: &[CycleResult], axis: &DesignAxis, p: &SteeringParams) -> String {
    let mut out = STEERING_COLUMNS.join(",");
    out.push('\n');
    let mut window = p.trend_cycles.map(|n| TrendWindow::new(n as usize));
    for c in cycles {
        if let Outcome::Solved(s) = &c.outcome {
            let t = trend_of(&mut window, s);
            steering_rows(&c.cycle, s, axis, p, t.as_ref(), &mut out);
        }
    }
    out
}

/// Writes the steering CSV as the cycles come ([`super::Pipeline::observe`]).
pub struct SteeringCsv {
    axis: Arc<DesignAxis>,
    params: SteeringParams,
    out: Box<dyn Write + Send>,
    buf: String,
    header: bool,
    window: Option<TrendWindow>,
}

impl SteeringCsv {
    pub fn new(axis: Arc<DesignAxis>, params: SteeringParams, out: Box<dyn Write + Send>) -> Self {
        SteeringCsv {
            axis,
            params,
            out,
            buf: String::new(),
            header: false,
            window: params.trend_cycles.map(|n| TrendWindow::new(n as usize)),
        }
    }

    fn header(&mut self) -> std::io::Result<()> {
        if !self.header {
            self.header = true;
            let h = STEERING_COLUMNS.join(",") + "\n";
            self.out.write_all(h.as_bytes())?;
        }
        Ok(())
    }
}

impl CycleObserver for SteeringCsv {
    fn cycle(&mut self, c: &CycleResult) -> std::io::Result<()> {
        self.header()?;
        if let Outcome::Solved(s) = &c.outcome {
            self.buf.clear();
            let t = trend_of(&mut self.window, s);
            steering_rows(
                &c.cycle,
                s,
                &self.axis,
                &self.params,
                t.as_ref(),
                &mut self.buf,
            );
            self.out.write_all(self.buf.as_bytes())?;
        }
        Ok(())
    }

    fn finish(&mut self) -> std::io::Result<()> {
        self.header()?;
        self.out.flush()
    }
}

/// What the ring table keeps of a solved cycle (`ring`: the log's `ring` column, if any); its
/// prognosis and correction curve are the ring log's to add, for a ring's last cycle only
/// ([`super::ring_log::RingLog::records`]).
pub fn ring_cycle(cycle: &str, ring: Option<&str>, s: &Solved) -> RingCycle {
    let dev = |d: Option<&AxisDeviation>| {
        d.map(|d| RingDeviation {
            chainage_m: d.chainage_m,
            hdev_mm: d.hdev_mm,
            vdev_mm: d.vdev_mm.present(),
        })
    };
    let a = s.design_axis.as_ref();
    RingCycle {
        cycle: cycle.to_string(),
        ring: ring.map(str::to_string),
        attitude_deg: [s.pitch_deg, s.roll_deg, s.yaw_deg],
        tail: dev(a.and_then(|a| a.tail.as_ref())),
        head: dev(a.and_then(|a| a.head.as_ref())),
        alarm: a.and_then(|a| a.alarm),
        prognosis: None,
        correction: None,
        steering_input: Some(crate::steering::SteeringInput {
            tail_m: s.tail_m,
            head_m: s.head_m,
            d_tail_head_m2: s.d_tail_head_m2,
        }),
    }
}

/// The run's ring table, filled by [`RingCollector`] and read at the end of the run.
pub type SharedRingTable = Arc<Mutex<super::ring_log::RingLog>>;

/// The rows of a shared table (a poisoned lock still has its rows).
pub fn ring_rows(t: &SharedRingTable) -> Vec<RingRecord> {
    t.lock().unwrap_or_else(|e| e.into_inner()).records()
}

/// Adds every solved cycle to the run's ring table ([`super::Pipeline::ring_table`]).
pub(crate) struct RingCollector {
    pub(crate) axis: Arc<DesignAxis>,
    pub(crate) params: SteeringParams,
    pub(crate) table: SharedRingTable,
}

impl CycleObserver for RingCollector {
    fn cycle(&mut self, c: &CycleResult) -> std::io::Result<()> {
        if let Outcome::Solved(s) = &c.outcome {
            self.table.lock().unwrap_or_else(|e| e.into_inner()).push(
                &c.cycle,
                c.ring.as_deref(),
                s,
                &self.axis,
                &self.params,
            );
        }
        Ok(())
    }
}

/// One row of the ring table as the CSV, the JSON export, the report and the app give it
/// (`docs/steering.md` "Ring table": the names are the CSV's columns).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RingRecord {
    pub ring: String,
    pub chainage_m: Option<f64>,
    pub cycles: usize,
    pub first_cycle: Option<String>,
    pub last_cycle: Option<String>,
    pub pitch_deg: Option<f64>,
    pub roll_deg: Option<f64>,
    pub yaw_deg: Option<f64>,
    pub chainage_tail_m: Option<f64>,
    pub hdev_tail_mm: Option<f64>,
    pub vdev_tail_mm: Option<f64>,
    pub chainage_head_m: Option<f64>,
    pub hdev_head_mm: Option<f64>,
    pub vdev_head_mm: Option<f64>,
    pub alarms: usize,
    pub prog_ahead_m: Option<f64>,
    pub prog_hdev_head_mm: Option<f64>,
    pub prog_vdev_head_mm: Option<f64>,
    pub prog_sd_hdev_head_mm: Option<f64>,
    pub rejoin_m: Option<f64>,
    pub feasible: Option<bool>,
}

impl From<&RingRow> for RingRecord {
    fn from(r: &RingRow) -> Self {
        let l = r.last.as_ref();
        let (t, h) = (l.and_then(|l| l.tail), l.and_then(|l| l.head));
        let m = r.median_attitude_deg;
        let g = l.and_then(|l| l.prognosis);
        let c = l.and_then(|l| l.correction);
        RingRecord {
            ring: r.ring.clone(),
            chainage_m: r.chainage_m,
            cycles: r.cycles,
            first_cycle: r.first_cycle.clone(),
            last_cycle: l.map(|l| l.cycle.clone()),
            pitch_deg: m.map(|m| m[0]),
            roll_deg: m.map(|m| m[1]),
            yaw_deg: m.map(|m| m[2]),
            chainage_tail_m: t.map(|t| t.chainage_m),
            hdev_tail_mm: t.map(|t| t.hdev_mm),
            vdev_tail_mm: t.and_then(|t| t.vdev_mm),
            chainage_head_m: h.map(|h| h.chainage_m),
            hdev_head_mm: h.map(|h| h.hdev_mm),
            vdev_head_mm: h.and_then(|h| h.vdev_mm),
            alarms: r.alarms,
            prog_ahead_m: g.map(|g| g.0),
            prog_hdev_head_mm: g.map(|g| g.1.hdev_mm),
            prog_vdev_head_mm: g.and_then(|g| g.1.vdev_mm),
            prog_sd_hdev_head_mm: g.map(|g| g.1.sd_hdev_mm),
            rejoin_m: c.map(|c| c.0),
            feasible: c.map(|c| c.1),
        }
    }
}

/// The ring table as CSV (header included).
pub fn ring_table_csv(rows: &[RingRecord]) -> String {
    let mut out = RING_TABLE_COLUMNS.join(",");
    out.push('\n');
    let t = |v: &Option<String>| v.as_deref().map_or_else(String::new, text_field);
    for r in rows {
        let fields = [
            text_field(&r.ring),
            f(r.chainage_m),
            r.cycles.to_string(),
            t(&r.first_cycle),
            t(&r.last_cycle),
            f(r.pitch_deg),
            f(r.roll_deg),
            f(r.yaw_deg),
            f(r.chainage_tail_m),
            f(r.hdev_tail_mm),
            f(r.vdev_tail_mm),
            f(r.chainage_head_m),
            f(r.hdev_head_mm),
            f(r.vdev_head_mm),
            r.alarms.to_string(),
            f(r.prog_ahead_m),
            f(r.prog_hdev_head_mm),
            f(r.prog_vdev_head_mm),
            f(r.prog_sd_hdev_head_mm),
            f(r.rejoin_m),
            r.feasible
                .map_or_else(String::new, |c| u8::from(c).to_string()),
        ];
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

/// Writes the run's ring table at the end of the run ([`super::Pipeline::observe`]; the
/// table is filled by the run, see [`super::Pipeline::ring_table`]).
pub struct RingTableCsv {
    table: SharedRingTable,
    out: Box<dyn Write + Send>,
}

impl RingTableCsv {
    pub fn new(table: SharedRingTable, out: Box<dyn Write + Send>) -> Self {
        RingTableCsv { table, out }
    }
}

impl CycleObserver for RingTableCsv {
    fn cycle(&mut self, _: &CycleResult) -> std::io::Result<()> {
        Ok(())
    }

    fn finish(&mut self) -> std::io::Result<()> {
        let csv = ring_table_csv(&ring_rows(&self.table));
        self.out.write_all(csv.as_bytes())?;
        self.out.flush()
    }
}
