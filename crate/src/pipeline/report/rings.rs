//! The report's per-ring table (`docs/steering.md` "Ring table"): per ring its chainage, its
//! cycles, the median attitude, the tail and head deviations at the ring's end (its last cycle)
//! with those beyond the tolerance marked (rings without a solved cycle are only named, in a
//! short list after the table), the ring's alarm cycles, and the last cycle's head
//! prognosis at `steering.ahead_rings` rings with the correction curve's rejoin distance.
//! Its texts live here (en, zh) so the section is one module.

use super::f;
use super::i18n::Lang;
use crate::pipeline::steering::RingRecord;
use maud::{html, Markup};

struct RingTexts {
    h: &'static str,
    note: &'static str,
    ring: &'static str,
    chainage: &'static str,
    cycles: &'static str,
    median: &'static str,
    at_end: &'static str,
    tail: &'static str,
    head: &'static str,
    alarms: &'static str,
    prognosis: &'static str,
    rejoin: &'static str,
    feasible: &'static str,
    yes: &'static str,
    no: &'static str,
    none: &'static str,
    empty: &'static str,
}

const EN: RingTexts = RingTexts {
    h: "Rings",
    note: "Per ring: its cycles, the median attitude of its cycles, the deviations of tail and head at the ring's end (its last cycle; beyond the tolerance in bold), the cycles with an alarm, and at its last cycle the head's prognosis (shield keeping its course) and the correction curve back to the axis. Deviations in mm: horizontal positive to the right, vertical positive up.",
    ring: "Ring",
    chainage: "Chainage m",
    cycles: "Cycles",
    median: "Median pitch / roll / yaw °",
    at_end: "At the ring's end, mm",
    tail: "Tail H / V",
    head: "Head H / V",
    alarms: "Alarms",
    prognosis: "Head prognosis H / V (σ H), mm",
    rejoin: "Rejoin m",
    feasible: "Within limits",
    yes: "yes",
    no: "no",
    none: "No ring has a solved cycle.",
    empty: "Rings without a solved cycle (not listed)",
};

const ZH: RingTexts = RingTexts {
    h: "管片环",
    note: "每环：所含周期、周期姿态的中位数、环末（最后一个周期）盾尾和盾首的偏差（超限者加粗）、报警周期数，以及最后一个周期的盾首预测（保持当前方向）和回到设计轴线的纠偏曲线。偏差单位 mm：水平以右为正，竖直以上为正。",
    ring: "环号",
    chainage: "里程 m",
    cycles: "周期",
    median: "俯仰 / 横滚 / 方位 中位数 °",
    at_end: "环末偏差 mm",
    tail: "盾尾 水平 / 竖直",
    head: "盾首 水平 / 竖直",
    alarms: "报警",
    prognosis: "盾首预测 水平 / 竖直（σ 水平）mm",
    rejoin: "回归距离 m",
    feasible: "在限值内",
    yes: "是",
    no: "否",
    none: "没有任何环含已解算的周期。",
    empty: "无已解算周期的环（未列出）",
};

fn o(v: Option<f64>, dec: usize) -> String {
    v.map_or_else(|| "–".to_string(), |v| f(v, dec))
}

/// A deviation cell, marked beyond the tolerance.
fn dev(v: Option<f64>, tol: Option<f64>) -> Markup {
    let over = matches!((v, tol), (Some(v), Some(t)) if v.abs() > t);
    html! { td class=[over.then_some("over")] { (o(v, 1)) } }
}

/// The section body.
pub(super) fn rings(lang: Lang, rows: &[RingRecord], tolerance_mm: Option<f64>) -> Markup {
    let t = match lang {
        Lang::En => &EN,
        Lang::Zh => &ZH,
    };
    let any = rows.iter().any(|r| r.cycles > 0);
    let empty: Vec<&str> = rows
        .iter()
        .filter(|r| r.cycles == 0)
        .map(|r| r.ring.as_str())
        .collect();
    html! {
        h2 { (t.h) }
        p.note { (t.note) }
        @if !any {
            p.muted { (t.none) }
        } @else {
            div.wide {
                table.rings {
                    thead {
                        tr {
                            th.l rowspan="2" { (t.ring) }
                            th rowspan="2" { (t.chainage) }
                            th.l rowspan="2" { (t.cycles) }
                            th rowspan="2" { (t.median) }
                            th colspan="4" { (t.at_end) }
                            th rowspan="2" { (t.alarms) }
                            th rowspan="2" { (t.prognosis) }
                            th rowspan="2" { (t.rejoin) }
                            th rowspan="2" { (t.feasible) }
                        }
                        tr { th colspan="2" { (t.tail) } th colspan="2" { (t.head) } }
                    }
                    tbody {
                        @for r in rows.iter().filter(|r| r.cycles > 0) {
                            tr class=[(r.alarms > 0).then_some("alarm")] {
                                td.l { (r.ring) }
                                td { (o(r.chainage_m, 3)) }
                                td.l {
                                    (r.cycles)
                                    @if let (Some(a), Some(b)) = (&r.first_cycle, &r.last_cycle) {
                                        " (" (a) @if a != b { "–" (b) } ")"
                                    }
                                }
                                td { (o(r.pitch_deg, 3)) " / " (o(r.roll_deg, 3)) " / " (o(r.yaw_deg, 3)) }
                                (dev(r.hdev_tail_mm, tolerance_mm))
                                (dev(r.vdev_tail_mm, tolerance_mm))
                                (dev(r.hdev_head_mm, tolerance_mm))
                                (dev(r.vdev_head_mm, tolerance_mm))
                                td { (r.alarms) }
                                td {
                                    @if let Some(a) = r.prog_ahead_m { "+" (f(a, 1)) " m: " }
                                    (o(r.prog_hdev_head_mm, 1)) " / " (o(r.prog_vdev_head_mm, 1))
                                    " (" (o(r.prog_sd_hdev_head_mm, 1)) ")"
                                }
                                td { (o(r.rejoin_m, 1)) }
                                td { @match r.feasible { Some(true) => (t.yes), Some(false) => (t.no), None => "–" } }
                            }
                        }
                    }
                }
            }
        }
        @if !empty.is_empty() {
            p.muted.empty-rings { (t.empty) " (" (empty.len()) "): " (super::id_list(&empty, 40)) }
        }
    }
}
